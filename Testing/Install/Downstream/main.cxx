// SPDX-License-Identifier: BSD-3-Clause
// Links both VDLS libraries from an installed tree and runs the homo-region filter.
#include "vtkHomoRegionFilter.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPolyData.h"
#include "vtkVDLSTransferFunctionTable.h"

#include <iostream>

int main()
{
  vtkNew<vtkImageData> image;
  image->SetDimensions(8, 8, 8);
  image->AllocateScalars(VTK_UNSIGNED_CHAR, 1);
  auto* p = static_cast<unsigned char*>(image->GetScalarPointer());
  for (int n = 0; n < 512; ++n)
  {
    p[n] = static_cast<unsigned char>((n % 8) < 4 ? 10 : 200);
  }
  vtkNew<vtkHomoRegionFilter> filter;
  filter->SetInputData(image);
  filter->Update();
  vtkNew<vtkVDLSTransferFunctionTable> table;
  std::cout << "regions=" << filter->GetNumberOfRegions()
            << " entries=" << table->GetNumberOfEntries() << std::endl;
  return filter->GetNumberOfRegions() == 2 ? 0 : 1;
}
