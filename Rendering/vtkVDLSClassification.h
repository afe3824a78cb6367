// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkVDLSClassification
 * @brief   The classification tables of one volume property, as the layer passes read them.
 *
 * Builds, from a vtkVolumeProperty, the textures that turn sample values into colour and
 * opacity, for every kind of data vtkGPUVolumeRayCastMapper draws:
 *
 * - the colour table: one RGBA row per row of classification (one component: 1 row;
 *   independent components: one row per component, each over its own range, with its own
 *   functions and unit distance; dependent components, LA and RGBA: row 0 the colour
 *   function over the first component's range, row 1 the opacity function over the last
 *   component's range, as VTK's mapper reads them);
 * - the gradient-opacity table: one row per independent component (otherwise one), over
 *   [0, a quarter of the component's range] (or the function's range with NATIVE);
 * - label maps (MaskTypeToLabelMap): a table with one row per label 0..largest label, row L
 *   built from SetLabelColor(L) / SetLabelScalarOpacity(L) (the property's colour and opacity
 *   where a label has none), and a label gradient-opacity table when some label has one;
 * - 2D transfer functions (TransferFunctionMode 2D): the property's RGBA image over value x
 *   gradient magnitude (or x the second array).
 *
 * Opacity is corrected for the sample distance (VTK's exponential correction, composite
 * blending) in every table, label and 2D tables included (VTK's mapper corrects only the 1D
 * tables; the float64 reference corrects all, so that the picture does not depend on the
 * sample distance). With pre-integration, the segment table is built in double from the
 * same functions (vdlsPreIntegration). Everything is rebuilt only when the property, its
 * functions, the ranges or the sample distance change.
 *
 * It also answers what space leaping and brick skipping need without GL: whether any value
 * of a data interval can be visible through a row (with 2D functions, through the largest
 * opacity along the second axis; with label maps, through any label's row).
 */
#ifndef vtkVDLSClassification_h
#define vtkVDLSClassification_h

#include "vtkObject.h"
#include "vtkSmartPointer.h" // For members

#include <array>  // For ranges
#include <string> // For the error text
#include <vector> // For the tables

class vtkColorTransferFunction;
class vtkOpenGLRenderWindow;
class vtkPiecewiseFunction;
class vtkTextureObject;
class vtkVDLSTransferFunctionTable;
class vtkVolumeProperty;
class vtkWindow;

class vtkVDLSClassification : public vtkObject
{
public:
  static vtkVDLSClassification* New();
  vtkTypeMacro(vtkVDLSClassification, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /** How the components of the data are classified (vtkVolumeProperty's meanings). */
  enum ComponentMode
  {
    SINGLE = 0,      ///< one component
    INDEPENDENT = 1, ///< IndependentComponents on, 2-4 components
    LA = 2,          ///< dependent, 2 components: colour from the first, opacity the second
    RGBA = 3         ///< dependent, 4 components: colour direct, opacity from the fourth
  };

  /** What to build the tables for. */
  struct Request
  {
    vtkVolumeProperty* Property = nullptr;
    int Mode = SINGLE;
    int Components = 1;
    double Ranges[4][2] = { { 0, 1 }, { 0, 1 }, { 0, 1 }, { 0, 1 } }; ///< data range per component
    double SampleDistance = 1.0;
    int Correction = 0; ///< vtkVDLSTransferFunctionTable::Correction for the opacities
    bool NativeColor = false, NativeOpacity = false, NativeGradient = false;
    bool Linear = true;         ///< linear interpolation (else nearest)
    bool OpacityOnly = false;   ///< one component, only the opacity is read (one channel)
    bool LabelMap = false;      ///< the label tables are read
    bool Transfer2D = false;    ///< the property's 2D transfer function replaces the 1D ones
    bool PreIntegrated = false; ///< one component, composite: the pre-integration table too
    bool operator==(const Request& o) const;
  };

  /**
   * Builds the tables for `r` unless they are up to date. Returns false after an error
   * (GetError() says what).
   */
  bool Update(vtkOpenGLRenderWindow* context, const Request& r);
  const std::string& GetError() const { return this->Error; }

  vtkTextureObject* GetColorTable() const { return this->ColorTable; }
  vtkTextureObject* GetGradientOpacityTable() const { return this->GradientOpacityTable; }
  vtkTextureObject* GetLabelTable() const { return this->LabelTable; }
  vtkTextureObject* GetLabelGradientOpacityTable() const { return this->LabelGradientTable; }
  vtkTextureObject* GetTransfer2D() const { return this->Transfer2DTable; }
  /**
   * Pre-integrated classification (Request::PreIntegrated, one component): RGBA over
   * (front value, back value) of a segment one sample distance long (vdlsPreIntegration),
   * premultiplied, GetPreIntegratedEntries() texels along each axis over row 0's range.
   */
  vtkTextureObject* GetPreIntegrated() const { return this->PreIntegratedTable; }
  /**
   * Beside it, each segment's centroid (where along it, 0 front to 1 back, its opacity is
   * taken, where shading and gradient opacity read its gradient) times its opacity (R32F).
   */
  vtkTextureObject* GetPreIntegratedCentroids() const { return this->PreIntegratedCentroids; }
  int GetPreIntegratedEntries() const { return this->PreIntegratedEntries; }

  /** Rows of the colour table. */
  int GetNumberOfRows() const { return static_cast<int>(this->RowRanges.size()); }
  /** The colour-table row whose colour (or opacity) component `c` is classified by. */
  int GetColorRow(int c) const;
  int GetOpacityRow(int c) const;
  /** The data range row `row` spans. */
  const double* GetRowRange(int row) const { return this->RowRanges[row].data(); }
  /** Rows of the gradient-opacity table (0: no gradient opacity). */
  int GetNumberOfGradientRows() const { return static_cast<int>(this->GradientRanges.size()); }
  /** The gradient magnitudes (data units x mean spacing) gradient row `row` spans. */
  const double* GetGradientRange(int row) const { return this->GradientRanges[row].data(); }
  /** Rows of the label tables (the largest label + 1; 0 without a label map). */
  int GetNumberOfLabelRows() const { return this->LabelRows; }

  /**
   * Whether a sample of a value in [lo, hi] (data units) can be visible through `row`
   * (entries reached by linear filtering included). With a 2D transfer function, along
   * any gradient magnitude.
   */
  bool AnyVisible(int row, double lo, double hi) const;
  /** The same through any label's row (label maps). */
  bool AnyLabelVisible(double lo, double hi) const;
  /** The largest opacity of value `v` through `row` (space leaping's query). */
  double MaxOpacity(int row, double v) const;

  /** Number of builds so far (tests check what an edit rebuilds). */
  int GetNumberOfBuilds() const { return this->NumberOfBuilds; }
  /** Bytes of the table textures. */
  double GetTextureBytes() const;
  void ReleaseGraphicsResources(vtkWindow* window);

protected:
  vtkVDLSClassification();
  ~vtkVDLSClassification() override;

private:
  vtkVDLSClassification(const vtkVDLSClassification&) = delete;
  void operator=(const vtkVDLSClassification&) = delete;

  /** The property's colour function of component `c` (grey functions as grey colours). */
  vtkColorTransferFunction* ColorFunction(vtkVolumeProperty* p, int c);
  bool BuildRows(vtkOpenGLRenderWindow* context, const Request& r);
  bool BuildLabels(vtkOpenGLRenderWindow* context, const Request& r);
  bool Build2D(vtkOpenGLRenderWindow* context, const Request& r);
  bool BuildPreIntegrated(vtkOpenGLRenderWindow* context, const Request& r);
  /** One row into the builder's table: Entries entries over `range`. */
  bool BuildRow(vtkColorTransferFunction* color, vtkPiecewiseFunction* opacity,
    const double range[2], double unitDistance, const Request& r);
  /** Per row: prefix counts of the entries with opacity, for AnyVisible. */
  void CountVisible(std::vector<int>& prefix, const std::vector<float>& alpha) const;
  vtkMTimeType FunctionsTime(vtkVolumeProperty* p, int components) const;

  vtkSmartPointer<vtkVDLSTransferFunctionTable> Builder;
  std::vector<vtkSmartPointer<vtkColorTransferFunction>> Grays; // grey functions as colours
  vtkSmartPointer<vtkTextureObject> ColorTable;
  vtkSmartPointer<vtkTextureObject> GradientOpacityTable;
  vtkSmartPointer<vtkTextureObject> LabelTable;
  vtkSmartPointer<vtkTextureObject> LabelGradientTable;
  vtkSmartPointer<vtkTextureObject> Transfer2DTable;
  vtkSmartPointer<vtkTextureObject> PreIntegratedTable;
  vtkSmartPointer<vtkTextureObject> PreIntegratedCentroids;
  int PreIntegratedEntries = 0;
  std::vector<std::array<double, 2>> RowRanges;
  std::vector<std::array<double, 2>> GradientRanges;
  int Entries = 1024;
  int LabelRows = 0;
  std::vector<std::vector<int>> VisiblePrefix; ///< per row: prefix counts over entries
  std::vector<int> LabelVisiblePrefix;         ///< over entries, any label row
  std::vector<std::vector<float>> RowAlpha;    ///< per row: largest opacity per entry
  Request Built;
  vtkMTimeType BuiltTime = 0;
  vtkOpenGLRenderWindow* BuiltContext = nullptr;
  int NumberOfBuilds = 0;
  std::string Error;
};

#endif
