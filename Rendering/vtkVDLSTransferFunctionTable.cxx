// SPDX-License-Identifier: BSD-3-Clause
#include "vtkVDLSTransferFunctionTable.h"

#include "vdlsVTKCompat.h"

#include "vtkColorTransferFunction.h"
#include "vtkObjectFactory.h"
#include "vtkPiecewiseFunction.h"

#include <algorithm>
#include <cmath>

vtkStandardNewMacro(vtkVDLSTransferFunctionTable);

vtkVDLSTransferFunctionTable::vtkVDLSTransferFunctionTable() = default;
vtkVDLSTransferFunctionTable::~vtkVDLSTransferFunctionTable() = default;

double vtkVDLSTransferFunctionTable::CorrectOpacity(
  double alpha, double sampleDistance, double unitDistance)
{
  alpha = std::min(1.0, std::max(0.0, alpha));
  if (!(sampleDistance > 0.0) || !(unitDistance > 0.0) || alpha >= 1.0)
  {
    return alpha;
  }
  return 1.0 - std::pow(1.0 - alpha, sampleDistance / unitDistance);
}

double vtkVDLSTransferFunctionTable::GetEntryValue(int e) const
{
  return this->Range[0] + e * (this->Range[1] - this->Range[0]) / (this->NumberOfEntries - 1);
}

bool vtkVDLSTransferFunctionTable::Build(vtkColorTransferFunction* color,
  vtkPiecewiseFunction* opacity, double sampleDistance, double unitDistance, int correction)
{
  if (!std::isfinite(this->Range[0]) || !std::isfinite(this->Range[1]) ||
    !(this->Range[1] >= this->Range[0]))
  {
    vtkErrorMacro("Table range [" << this->Range[0] << ", " << this->Range[1]
                                  << "] is not a finite, ordered interval.");
    return false;
  }
  const int n = this->NumberOfEntries;
  this->Table.assign(static_cast<size_t>(n) * 4, 1.0f);
  // NATIVE range types: the functions read within their own ranges.
  double colorRange[2] = { -VTK_DOUBLE_MAX, VTK_DOUBLE_MAX };
  double opacityRange[2] = { -VTK_DOUBLE_MAX, VTK_DOUBLE_MAX };
  if (color && this->NativeColorRange && color->GetSize() > 0)
  {
    color->GetRange(colorRange);
  }
  if (opacity && this->NativeOpacityRange && opacity->GetSize() > 0)
  {
    opacity->GetRange(opacityRange);
  }
  for (int e = 0; e < n; ++e)
  {
    const double v = this->GetEntryValue(e);
    double rgb[3] = { 1.0, 1.0, 1.0 };
    if (color)
    {
      color->GetColor(std::min(colorRange[1], std::max(colorRange[0], v)), rgb);
    }
    double a = opacity
      ? vdls::PiecewiseValue(opacity, std::min(opacityRange[1], std::max(opacityRange[0], v)))
      : 1.0;
    if (correction == Exponential)
    {
      a = CorrectOpacity(a, sampleDistance, unitDistance);
    }
    else if (correction == Linear && sampleDistance > 0.0 && unitDistance > 0.0)
    {
      a = std::min(1.0, std::max(0.0, a * sampleDistance / unitDistance));
    }
    float* entry = &this->Table[static_cast<size_t>(e) * 4];
    for (int c = 0; c < 3; ++c)
    {
      entry[c] = static_cast<float>(std::min(1.0, std::max(0.0, rgb[c])));
    }
    entry[3] = static_cast<float>(a);
  }
  return true;
}

void vtkVDLSTransferFunctionTable::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "NumberOfEntries: " << this->NumberOfEntries << "\n";
  os << indent << "Range: " << this->Range[0] << ", " << this->Range[1] << "\n";
  os << indent << "NativeColorRange: " << this->NativeColorRange << "\n";
  os << indent << "NativeOpacityRange: " << this->NativeOpacityRange << "\n";
  os << indent << "Table size: " << this->Table.size() << "\n";
}
