// SPDX-License-Identifier: BSD-3-Clause
// Checks the classification table against independent evaluations of the functions and of
// VTK's opacity correction formula.
#include "vtkColorTransferFunction.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkTestErrorObserver.h"
#include "vtkVDLSTransferFunctionTable.h"

#include <cmath>
#include <iostream>

namespace
{
int Fail(const char* what)
{
  std::cerr << "FAILED: " << what << "\n";
  return 1;
}
}

int TestVDLSTransferFunctionTable(int, char*[])
{
  vtkNew<vtkColorTransferFunction> color;
  color->AddRGBPoint(0.0, 0.0, 0.0, 1.0);
  color->AddRGBPoint(100.0, 1.0, 0.5, 0.0);
  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->AddPoint(0.0, 0.0);
  opacity->AddPoint(100.0, 0.8);

  vtkNew<vtkVDLSTransferFunctionTable> table;
  table->SetNumberOfEntries(101);
  table->SetRange(0.0, 100.0); // entries at the integers 0..100
  if (!table->Build(color, opacity))
  {
    return Fail("Build without correction");
  }
  const auto& t = table->GetTable();
  if (t.size() != 101 * 4)
  {
    return Fail("table size");
  }
  // Entry 50 is scalar 50: colour halfway, opacity 0.4.
  if (std::abs(table->GetEntryValue(50) - 50.0) > 1e-12 || std::abs(t[200] - 0.5f) > 1e-6 ||
    std::abs(t[201] - 0.25f) > 1e-6 || std::abs(t[202] - 0.5f) > 1e-6 ||
    std::abs(t[203] - 0.4f) > 1e-6)
  {
    return Fail("uncorrected entry 50");
  }

  // Correction with d = 0.5, u = 2: alpha' = 1 - (1 - 0.4)^(1/4).
  if (!table->Build(color, opacity, 0.5, 2.0))
  {
    return Fail("Build with correction");
  }
  const double expected = 1.0 - std::pow(0.6, 0.25);
  if (std::abs(table->GetTable()[203] - expected) > 1e-6)
  {
    return Fail("corrected opacity");
  }
  // Correction must not change colours, and a fully opaque value stays opaque.
  if (std::abs(table->GetTable()[200] - 0.5f) > 1e-6 ||
    vtkVDLSTransferFunctionTable::CorrectOpacity(1.0, 3.0, 1.0) != 1.0 ||
    vtkVDLSTransferFunctionTable::CorrectOpacity(0.0, 3.0, 1.0) != 0.0)
  {
    return Fail("correction side effects");
  }
  // Linear correction (additive blending): alpha d / u.
  table->Build(color, opacity, 0.5, 2.0, vtkVDLSTransferFunctionTable::Linear);
  if (std::abs(table->GetTable()[203] - 0.1) > 1e-6)
  {
    return Fail("linear correction");
  }
  // Two half steps compose to one full step.
  const double a = 0.3;
  const double half = vtkVDLSTransferFunctionTable::CorrectOpacity(a, 0.5, 1.0);
  if (std::abs((1.0 - (1.0 - half) * (1.0 - half)) - a) > 1e-12)
  {
    return Fail("half steps do not compose");
  }

  // A reversed or non-finite range is an error, not a table.
  vtkNew<vtkTest::ErrorObserver> errors;
  table->AddObserver(vtkCommand::ErrorEvent, errors);
  table->SetRange(10.0, 0.0);
  if (table->Build(color, opacity) || errors->CheckErrorMessage("not a finite, ordered"))
  {
    return Fail("reversed range accepted");
  }
  errors->Clear();
  table->SetRange(0.0, NAN);
  if (table->Build(color, opacity) || errors->CheckErrorMessage("not a finite, ordered"))
  {
    return Fail("NaN range accepted");
  }
  std::cout << "TestVDLSTransferFunctionTable passed\n";
  return 0;
}
