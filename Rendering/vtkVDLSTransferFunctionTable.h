// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkVDLSTransferFunctionTable
 * @brief   Samples a volume property's colour and opacity functions into an RGBA table.
 *
 * The table is what the layer passes classify with: entry e holds the colour and the
 * opacity of the scalar value lo + e (hi - lo) / (N - 1), where [lo, hi] is the table range
 * (the same layout as VTK's own volume tables, so that images match theirs). When a sample distance d and a unit distance u are given, opacities get VTK's
 * opacity correction for composite blending, alpha' = 1 - (1 - alpha)^(d / u), so that an
 * image does not depend on the sample distance.
 *
 * The class holds no GL state: it only computes. It does not evaluate gradient opacity and
 * it does not know blend modes; the mapper decides whether correction applies.
 */
#ifndef vtkVDLSTransferFunctionTable_h
#define vtkVDLSTransferFunctionTable_h

#include "VDLSRenderingModule.h" // For export macro
#include "vtkObject.h"

#include <vector> // For the table

class vtkColorTransferFunction;
class vtkPiecewiseFunction;

class VDLSRENDERING_EXPORT vtkVDLSTransferFunctionTable : public vtkObject
{
public:
  static vtkVDLSTransferFunctionTable* New();
  vtkTypeMacro(vtkVDLSTransferFunctionTable, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /**
   * Number of table entries (default 1024, clamped to [2, 65536]).
   */
  vtkSetClampMacro(NumberOfEntries, int, 2, 65536);
  vtkGetMacro(NumberOfEntries, int);
  ///@}

  ///@{
  /**
   * Scalar range the table spans. Values outside it clamp to the end entries.
   */
  vtkSetVector2Macro(Range, double);
  vtkGetVector2Macro(Range, double);
  ///@}

  ///@{
  /**
   * vtkGPUVolumeRayCastMapper's NATIVE range types: the colour (or opacity) function is
   * read at the value clamped to the function's own range, as a table over that range reads
   * it (off, SCALAR: at the value itself, so a function without clamping is zero beyond its
   * range).
   */
  vtkSetMacro(NativeColorRange, bool);
  vtkGetMacro(NativeColorRange, bool);
  vtkSetMacro(NativeOpacityRange, bool);
  vtkGetMacro(NativeOpacityRange, bool);
  ///@}

  /**
   * Samples the functions into the table. `color` may be null (white); `opacity` may be
   * null (opaque). When `sampleDistance` and `unitDistance` are both positive, opacity is
   * corrected as `correction` says (Exponential by default); otherwise the raw opacity is
   * stored. Returns false (and reports an error) when the range is not finite and ordered.
   */
  enum Correction
  {
    None = 0,
    Exponential = 1,
    Linear = 2
  };
  bool Build(vtkColorTransferFunction* color, vtkPiecewiseFunction* opacity,
    double sampleDistance = 0.0, double unitDistance = 0.0, int correction = Exponential);

  /**
   * The table: NumberOfEntries RGBA quadruples, each component in [0, 1].
   */
  const std::vector<float>& GetTable() const { return this->Table; }

  /**
   * VTK's opacity correction for one value.
   */
  static double CorrectOpacity(double alpha, double sampleDistance, double unitDistance);

  /**
   * The scalar value of entry e.
   */
  double GetEntryValue(int e) const;

protected:
  vtkVDLSTransferFunctionTable();
  ~vtkVDLSTransferFunctionTable() override;

  int NumberOfEntries = 1024;
  double Range[2] = { 0.0, 1.0 };
  bool NativeColorRange = false;
  bool NativeOpacityRange = false;
  std::vector<float> Table;

private:
  vtkVDLSTransferFunctionTable(const vtkVDLSTransferFunctionTable&) = delete;
  void operator=(const vtkVDLSTransferFunctionTable&) = delete;
};

#endif
