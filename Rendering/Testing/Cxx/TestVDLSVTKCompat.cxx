// SPDX-License-Identifier: BSD-3-Clause
// The helpers of vdlsVTKCompat.h give VTK 9.2's answers on the VTK this is built with (run on
// Debian 12's VTK 9.2 and Debian 13's VTK 9.3 alike), and print what the VTK itself answers.
#include "vdlsVTKCompat.h"

#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkVersion.h"

#include <iostream>

namespace
{
int failures = 0;

void Check(bool ok, const char* what, double got, double expected)
{
  std::cout << (ok ? "  ok      " : "  FAILED  ") << what << ": " << got
            << " (VTK 9.2: " << expected << ")\n";
  failures += ok ? 0 : 1;
}
}

int TestVDLSVTKCompat(int, char*[])
{
  std::cout << "VTK " << vtkVersion::GetVTKVersion() << "\n";
  vtkNew<vtkPiecewiseFunction> ramp; // (60, 0) .. (120, 0.3), no clamping
  ramp->AddPoint(60.0, 0.0);
  ramp->AddPoint(120.0, 0.3);
  ramp->ClampingOff();
  std::cout << "  this VTK's GetValue at the last node without clamping: " << ramp->GetValue(120.0)
            << "\n";
  Check(vdls::PiecewiseValue(ramp, 120.0) == 0.3, "the last node without clamping",
    vdls::PiecewiseValue(ramp, 120.0), 0.3);
  Check(vdls::PiecewiseValue(ramp, 90.0) == ramp->GetValue(90.0), "between the nodes",
    vdls::PiecewiseValue(ramp, 90.0), ramp->GetValue(90.0));
  Check(vdls::PiecewiseValue(ramp, 60.0) == 0.0, "the first node", vdls::PiecewiseValue(ramp, 60.0),
    0.0);
  Check(vdls::PiecewiseValue(ramp, 130.0) == 0.0, "beyond the last node, no clamping",
    vdls::PiecewiseValue(ramp, 130.0), 0.0);
  ramp->ClampingOn();
  Check(vdls::PiecewiseValue(ramp, 120.0) == 0.3, "the last node with clamping",
    vdls::PiecewiseValue(ramp, 120.0), 0.3);
  Check(vdls::PiecewiseValue(ramp, 130.0) == 0.3, "beyond the last node, clamping",
    vdls::PiecewiseValue(ramp, 130.0), 0.3);

  vtkNew<vtkPiecewiseFunction> step; // a step at the end: two nodes at 10
  step->AllowDuplicateScalarsOn();
  step->AddPoint(0.0, 0.0);
  step->AddPoint(10.0, 0.2);
  step->AddPoint(10.0, 0.9);
  step->ClampingOff();
  Check(vdls::PiecewiseValue(step, 10.0) == 0.2, "two nodes at the end: the first",
    vdls::PiecewiseValue(step, 10.0), 0.2);

  vtkNew<vtkPiecewiseFunction> single; // one node
  single->AddPoint(5.0, 0.7);
  single->ClampingOff();
  Check(vdls::PiecewiseValue(single, 5.0) == 0.0, "one node, no clamping",
    vdls::PiecewiseValue(single, 5.0), 0.0);
  single->ClampingOn();
  Check(vdls::PiecewiseValue(single, 5.0) == 0.7, "one node, clamping",
    vdls::PiecewiseValue(single, 5.0), 0.7);

  if (failures)
  {
    std::cout << "FAILED: " << failures << " check(s)\n";
  }
  return failures ? 1 : 0;
}
