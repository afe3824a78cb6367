// SPDX-License-Identifier: BSD-3-Clause
// A small CT-like phantom for the C++ tests: an ellipsoidal "skull" shell around soft tissue
// with two dense inclusions, as unsigned char. Generated, so tests need no data files. And
// the shaded transfer functions the tests show it with.
#ifndef vdlsTestPhantom_h
#define vdlsTestPhantom_h

#include "vtkColorTransferFunction.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkSmartPointer.h"
#include "vtkVolumeProperty.h"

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

// Linear interpolation, shading (ambient 0.3, diffuse 0.7, specular 0.2), a warm colour ramp
// and the opacity of soft tissue, inclusions and shell.
inline vtkSmartPointer<vtkVolumeProperty> vdlsMakeTestPhantomProperty()
{
  vtkNew<vtkColorTransferFunction> color;
  color->AddRGBPoint(0, 0, 0, 0);
  color->AddRGBPoint(70, 0.8, 0.4, 0.3);
  color->AddRGBPoint(160, 1.0, 0.9, 0.2);
  color->AddRGBPoint(220, 1.0, 1.0, 1.0);
  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->AddPoint(0, 0.0);
  opacity->AddPoint(50, 0.0);
  opacity->AddPoint(70, 0.02);
  opacity->AddPoint(150, 0.3);
  opacity->AddPoint(220, 0.6);
  auto property = vtkSmartPointer<vtkVolumeProperty>::New();
  property->SetColor(color);
  property->SetScalarOpacity(opacity);
  property->SetInterpolationTypeToLinear();
  property->ShadeOn();
  property->SetAmbient(0.3);
  property->SetDiffuse(0.7);
  property->SetSpecular(0.2);
  return property;
}

#endif
