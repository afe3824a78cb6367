// A small CT-like phantom for the C++ tests: an ellipsoidal "skull" shell around soft tissue
// with two dense inclusions, as unsigned char. Generated, so tests need no data files.
#ifndef vdlsTestPhantom_h
#define vdlsTestPhantom_h

#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkSmartPointer.h"

#include <cmath>

inline vtkSmartPointer<vtkImageData> vdlsMakeTestPhantom(int n, double spacing = 1.0)
{
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(n, n, n);
  image->SetSpacing(spacing, spacing, spacing);
  image->AllocateScalars(VTK_UNSIGNED_CHAR, 1);
  auto* p = static_cast<unsigned char*>(image->GetScalarPointer());
  const double c = 0.5 * (n - 1);
  for (int k = 0; k < n; ++k)
  {
    for (int j = 0; j < n; ++j)
    {
      for (int i = 0; i < n; ++i)
      {
        const double x = (i - c) / c, y = (j - c) / c, z = (k - c) / c;
        const double r = std::sqrt(x * x / 0.81 + y * y / 0.64 + z * z / 0.72);
        double v = 0.0;
        if (r < 1.0)
        {
          v = r > 0.85 ? 220.0 : 70.0 + 20.0 * std::sin(6.0 * x) * std::cos(5.0 * y);
        }
        const double d1 = (x - 0.3) * (x - 0.3) + y * y + (z + 0.2) * (z + 0.2);
        const double d2 = (x + 0.35) * (x + 0.35) + (y - 0.25) * (y - 0.25) + z * z;
        if (d1 < 0.04 || d2 < 0.025)
        {
          v = 160.0;
        }
        *p++ = static_cast<unsigned char>(v);
      }
    }
  }
  return image;
}

#endif
