// SPDX-License-Identifier: BSD-3-Clause
// vtkHomoRegionFilter on volumes with known regions: field data, geometry, Buckets mode,
// progress, the visible-box query, and clear errors for bad input.
#include "vtkCallbackCommand.h"
#include "vtkCellData.h"
#include "vtkCommand.h"
#include "vtkDoubleArray.h"
#include "vtkExecutive.h"
#include "vtkFieldData.h"
#include "vtkHomoRegionFilter.h"
#include "vtkIdTypeArray.h"
#include "vtkImageData.h"
#include "vtkIntArray.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"
#include "vtkTestErrorObserver.h"

#include <iostream>
#include <set>

namespace
{
int Fail(const char* what)
{
  std::cerr << "FAILED: " << what << "\n";
  return 1;
}

// 6x4x3 voxels, extent starting at (-2, 5, 1), spacing (0.5, 2, 3): value 10 for i < 3,
// value 200 for i >= 3 except one voxel of value 30 inside the 200 half.
vtkNew<vtkImageData> MakeImage()
{
  vtkNew<vtkImageData> image;
  image->SetExtent(-2, 3, 5, 8, 1, 3);
  image->SetSpacing(0.5, 2.0, 3.0);
  image->SetOrigin(1.0, 0.0, -1.0);
  image->AllocateScalars(VTK_UNSIGNED_CHAR, 1);
  for (int k = 1; k <= 3; ++k)
  {
    for (int j = 5; j <= 8; ++j)
    {
      for (int i = -2; i <= 3; ++i)
      {
        auto* v = static_cast<unsigned char*>(image->GetScalarPointer(i, j, k));
        *v = (i < 1) ? 10 : 200;
        if (i == 2 && j == 6 && k == 2)
        {
          *v = 30;
        }
      }
    }
  }
  return image;
}
}

int TestHomoRegionFilter(int, char*[])
{
  auto image = MakeImage();
  vtkNew<vtkHomoRegionFilter> filter;
  filter->SetInputData(image);
  int progressEvents = 0;
  vtkNew<vtkCallbackCommand> progress;
  progress->SetClientData(&progressEvents);
  progress->SetCallback(
    [](vtkObject*, unsigned long, void* cd, void*) { ++*static_cast<int*>(cd); });
  filter->AddObserver(vtkCommand::ProgressEvent, progress);
  filter->Update();
  if (filter->GetNumberOfRegions() != 3)
  {
    std::cerr << filter->GetNumberOfRegions() << " regions\n";
    return Fail("expected 3 regions");
  }
  if (progressEvents < 2)
  {
    return Fail("no progress events");
  }
  vtkPolyData* out = filter->GetOutput();
  vtkFieldData* fd = out->GetFieldData();
  auto* ext = vtkIntArray::SafeDownCast(fd->GetArray("RegionExtent"));
  auto* bucket = vtkIntArray::SafeDownCast(fd->GetArray("RegionBucket"));
  auto* count = vtkIdTypeArray::SafeDownCast(fd->GetArray("RegionVoxelCount"));
  auto* bounds = vtkDoubleArray::SafeDownCast(fd->GetArray("RegionBounds"));
  auto* range = vtkDoubleArray::SafeDownCast(fd->GetArray("RegionValueRange"));
  if (!ext || !bucket || !count || !bounds || !range || ext->GetNumberOfTuples() != 3)
  {
    return Fail("field data arrays missing");
  }
  bool saw10 = false, saw200 = false, saw30 = false;
  for (vtkIdType r = 0; r < 3; ++r)
  {
    int e[6];
    for (int c = 0; c < 6; ++c)
    {
      e[c] = ext->GetTypedComponent(r, c);
    }
    const int b = bucket->GetValue(r);
    const vtkIdType n = count->GetValue(r);
    if (b == 10 && n == 3 * 4 * 3 && e[0] == -2 && e[1] == 0 && e[2] == 5 && e[3] == 8 &&
      e[4] == 1 && e[5] == 3)
    {
      saw10 = true;
      // World bounds: x = 1 + 0.5 i, y = 2 j, z = -1 + 3 k.
      double wb[6];
      bounds->GetTypedTuple(r, wb);
      if (wb[0] != 0.0 || wb[1] != 1.0 || wb[2] != 10.0 || wb[3] != 16.0 || wb[4] != 2.0 ||
        wb[5] != 8.0)
      {
        return Fail("world bounds");
      }
    }
    if (b == 200 && n == 3 * 4 * 3 - 1 && e[0] == 1 && e[1] == 3)
    {
      saw200 = true;
    }
    if (b == 30 && n == 1 && e[0] == 2 && e[1] == 2 && e[2] == 6 && e[3] == 6 && e[4] == 2 &&
      e[5] == 2 && range->GetTypedComponent(r, 0) == 30.0)
    {
      saw30 = true;
    }
  }
  if (!saw10 || !saw200 || !saw30)
  {
    return Fail("regions differ from the expected ones");
  }
  if (out->GetNumberOfPolys() != 18 || out->GetNumberOfPoints() != 24 ||
    !out->GetCellData()->GetArray("RegionId"))
  {
    return Fail("box geometry");
  }

  // Geometry only for regions of >= 2 voxels; field data still lists all three.
  filter->SetMinimumGeometryVoxelCount(2);
  filter->Update();
  if (out->GetNumberOfPolys() != 12 || fd->GetArray("RegionExtent")->GetNumberOfTuples() != 3)
  {
    return Fail("MinimumGeometryVoxelCount");
  }

  // Without field data the region set stays for the query.
  filter->GenerateFieldDataOff();
  filter->Update();
  if (filter->GetOutput()->GetFieldData()->GetArray("RegionExtent") ||
    filter->GetNumberOfRegions() != 3)
  {
    return Fail("GenerateFieldDataOff");
  }
  filter->GenerateFieldDataOn();
  filter->Update();

  // The query: only 30..200 visible -> the 30 voxel and the 200 region, one box covering them.
  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->AddPoint(0, 0.0);
  opacity->AddPoint(20, 0.0);
  opacity->AddPoint(25, 1.0);
  vtkNew<vtkIntArray> boxes;
  const int nb = filter->ComputeVisibleBoxes(opacity, 8, boxes);
  if (nb < 1 || filter->GetLastVisibleVoxels() != 36 || filter->GetLastCoveredVoxels() < 36)
  {
    return Fail("visible boxes");
  }
  for (int b = 0; b < nb; ++b)
  {
    if (boxes->GetTypedComponent(b, 0) < 1)
    {
      return Fail("a visible box reaches into the transparent half");
    }
  }

  // Buckets mode: one box per bucket.
  filter->SetOutputModeToBuckets();
  filter->Update();
  if (filter->GetNumberOfRegions() != 3)
  {
    return Fail("Buckets mode");
  }

  // Bad input: a clear error and no output.
  vtkNew<vtkTest::ErrorObserver> errors;
  filter->AddObserver(vtkCommand::ErrorEvent, errors);
  filter->GetExecutive()->AddObserver(vtkCommand::ErrorEvent, errors);
  vtkNew<vtkImageData> twoComponents;
  twoComponents->SetDimensions(3, 3, 3);
  twoComponents->AllocateScalars(VTK_FLOAT, 2);
  filter->SetInputData(twoComponents);
  filter->Update();
  if (errors->CheckErrorMessage("components") || filter->GetNumberOfRegions() != 0)
  {
    return Fail("two-component input accepted");
  }
  vtkNew<vtkImageData> empty;
  filter->SetInputData(empty);
  filter->Update();
  if (errors->CheckErrorMessage("empty"))
  {
    return Fail("empty input accepted");
  }
  vtkNew<vtkImageData> noScalars;
  noScalars->SetDimensions(3, 3, 3);
  filter->SetInputData(noScalars);
  filter->Update();
  if (errors->CheckErrorMessage("no point scalars"))
  {
    return Fail("input without scalars accepted");
  }
  if (filter->ComputeVisibleBoxes(opacity, 8, boxes) != -1 ||
    errors->CheckErrorMessage("successful Update"))
  {
    return Fail("query after a failed update");
  }
  std::cout << "TestHomoRegionFilter passed\n";
  // The threaded pass (slabs on several threads, merged) gives exactly the single-threaded
  // regions, in the same order, with progress events.
  {
    vtkNew<vtkImageData> big;
    big->SetExtent(3, 98, -4, 75, 0, 69);
    big->AllocateScalars(VTK_SHORT, 1);
    auto* v = static_cast<short*>(big->GetScalarPointer());
    unsigned int seed = 12345;
    const vtkIdType n = big->GetNumberOfPoints();
    for (vtkIdType p = 0; p < n; ++p)
    {
      seed = seed * 1664525u + 1013904223u;
      const int i = static_cast<int>(p % 96), k = static_cast<int>(p / (96 * 80));
      v[p] = static_cast<short>(((i + 2 * k) / 9) % 3 * 400 + static_cast<int>(seed >> 30) * 90);
    }
    vtkNew<vtkHomoRegionFilter> serial;
    serial->SetInputData(big);
    serial->GenerateGeometryOff();
    serial->SetNumberOfBuckets(40);
    serial->SetNumberOfThreads(1);
    serial->Update();
    vtkNew<vtkHomoRegionFilter> threaded;
    threaded->SetInputData(big);
    threaded->GenerateGeometryOff();
    threaded->SetNumberOfBuckets(40);
    threaded->SetNumberOfThreads(3);
    int threadedEvents = 0;
    vtkNew<vtkCallbackCommand> counter;
    counter->SetClientData(&threadedEvents);
    counter->SetCallback(
      [](vtkObject*, unsigned long, void* data, void*) { ++*static_cast<int*>(data); });
    threaded->AddObserver(vtkCommand::ProgressEvent, counter);
    threaded->Update();
    if (serial->GetNumberOfRegions() < 1000 ||
      serial->GetNumberOfRegions() != threaded->GetNumberOfRegions())
    {
      std::cerr << serial->GetNumberOfRegions() << " vs " << threaded->GetNumberOfRegions()
                << " regions\n";
      return Fail("threaded pass: number of regions");
    }
    for (const char* name :
      { "RegionExtent", "RegionBucket", "RegionVoxelCount", "RegionValueRange" })
    {
      vtkDataArray* a = serial->GetOutput()->GetFieldData()->GetArray(name);
      vtkDataArray* b = threaded->GetOutput()->GetFieldData()->GetArray(name);
      if (!a || !b || a->GetNumberOfValues() != b->GetNumberOfValues())
      {
        return Fail("threaded pass: field data sizes");
      }
      for (vtkIdType i = 0; i < a->GetNumberOfValues(); ++i)
      {
        if (a->GetVariantValue(i) != b->GetVariantValue(i))
        {
          std::cerr << name << "[" << i << "]\n";
          return Fail("threaded pass: field data differ");
        }
      }
    }
    if (threadedEvents < 2)
    {
      return Fail("threaded pass: no progress events");
    }
  }
  return 0;
}
