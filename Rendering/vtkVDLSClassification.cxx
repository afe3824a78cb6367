// SPDX-License-Identifier: BSD-3-Clause
#include "vtkVDLSClassification.h"

#include "vdlsFloatTexture.h"
#include "vdlsPreIntegration.h"
#include "vdlsVTKCompat.h"
#include "vtkVDLSTransferFunctionTable.h"

#include "vtkColorTransferFunction.h"
#include "vtkDataArray.h"
#include "vtkImageData.h"
#include "vtkObjectFactory.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkTextureObject.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <cmath>
#include <set>

vtkStandardNewMacro(vtkVDLSClassification);

vtkVDLSClassification::vtkVDLSClassification()
  : Builder(vtkSmartPointer<vtkVDLSTransferFunctionTable>::New())
{
}

vtkVDLSClassification::~vtkVDLSClassification() = default;

namespace
{
// Smallest distance between two nodes of the functions, or +inf.
double SmallestNodeSpacing(vtkPiecewiseFunction* f, vtkColorTransferFunction* c)
{
  std::vector<double> xs;
  double node[6];
  for (int i = 0; f && i < f->GetSize(); ++i)
  {
    f->GetNodeValue(i, node);
    xs.push_back(node[0]);
  }
  for (int i = 0; c && i < c->GetSize(); ++i)
  {
    c->GetNodeValue(i, node);
    xs.push_back(node[0]);
  }
  std::sort(xs.begin(), xs.end());
  double best = VTK_DOUBLE_MAX;
  for (size_t i = 1; i < xs.size(); ++i)
  {
    if (xs[i] > xs[i - 1])
    {
      best = std::min(best, xs[i] - xs[i - 1]);
    }
  }
  return best;
}

// A float texture of `rows` rows of `width` texels of `channels` channels, or of only
// channel `only` (one-channel rows, cheaper to filter).
vtkSmartPointer<vtkTextureObject> Upload(vtkOpenGLRenderWindow* context,
  const std::vector<float>& rgba, int width, int rows, bool linear, int only = -1)
{
  if (only < 0)
  {
    return vdls::MakeFloatTexture(context, width, rows, 4, false, linear, rgba.data());
  }
  std::vector<float> one(rgba.size() / 4);
  for (size_t e = 0; e < one.size(); ++e)
  {
    one[e] = rgba[4 * e + only];
  }
  return vdls::MakeFloatTexture(context, width, rows, 1, false, linear, one.data());
}

void Release(vtkSmartPointer<vtkTextureObject>& t, vtkWindow* w)
{
  if (t)
  {
    t->ReleaseGraphicsResources(w);
    t = nullptr;
  }
}

std::array<double, 2> Ordered(const double r[2])
{
  std::array<double, 2> o{ { r[0], r[1] } };
  if (!(o[1] > o[0]))
  {
    o[1] = o[0] + 1e-6;
  }
  return o;
}
}

bool vtkVDLSClassification::Request::operator==(const Request& o) const
{
  for (int c = 0; c < 4; ++c)
  {
    if (Ranges[c][0] != o.Ranges[c][0] || Ranges[c][1] != o.Ranges[c][1])
    {
      return false;
    }
  }
  return Property == o.Property && Mode == o.Mode && Components == o.Components &&
    SampleDistance == o.SampleDistance && Correction == o.Correction &&
    NativeColor == o.NativeColor && NativeOpacity == o.NativeOpacity &&
    NativeGradient == o.NativeGradient && Linear == o.Linear && OpacityOnly == o.OpacityOnly &&
    LabelMap == o.LabelMap && Transfer2D == o.Transfer2D && PreIntegrated == o.PreIntegrated;
}

int vtkVDLSClassification::GetColorRow(int c) const
{
  return this->Built.Mode == INDEPENDENT ? c : 0;
}

int vtkVDLSClassification::GetOpacityRow(int c) const
{
  switch (this->Built.Mode)
  {
    case INDEPENDENT:
      return c;
    case LA:
    case RGBA:
      return 1;
    default:
      return 0;
  }
}

vtkColorTransferFunction* vtkVDLSClassification::ColorFunction(vtkVolumeProperty* p, int c)
{
  if (p->GetColorChannels(c) != 1)
  {
    return p->GetRGBTransferFunction(c);
  }
  // A grey function is drawn grey (VTK's GPU mapper draws its default RGB ramp instead):
  // the same nodes (value, midpoint, sharpness) as a grey colour function.
  if (static_cast<int>(this->Grays.size()) <= c)
  {
    this->Grays.resize(c + 1);
  }
  if (!this->Grays[c])
  {
    this->Grays[c] = vtkSmartPointer<vtkColorTransferFunction>::New();
  }
  vtkPiecewiseFunction* gray = p->GetGrayTransferFunction(c);
  vtkColorTransferFunction* color = this->Grays[c];
  color->RemoveAllPoints();
  color->SetClamping(gray->GetClamping());
  double node[4];
  for (int i = 0; i < gray->GetSize(); ++i)
  {
    gray->GetNodeValue(i, node);
    color->AddRGBPoint(node[0], node[1], node[1], node[1], node[2], node[3]);
  }
  return color;
}

vtkMTimeType vtkVDLSClassification::FunctionsTime(vtkVolumeProperty* p, int components) const
{
  vtkMTimeType t = p->GetMTime();
  for (int c = 0; c < components; ++c)
  {
    // (GetGradientOpacity() would create a default function: only when there is one.)
    for (vtkObject* o : { static_cast<vtkObject*>(p->GetScalarOpacity(c)),
           p->HasGradientOpacity(c) ? static_cast<vtkObject*>(p->GetGradientOpacity(c)) : nullptr,
           p->GetColorChannels(c) == 1 ? static_cast<vtkObject*>(p->GetGrayTransferFunction(c))
                                       : static_cast<vtkObject*>(p->GetRGBTransferFunction(c)) })
    {
      t = std::max(t, o ? o->GetMTime() : 0);
    }
  }
  for (int label : p->GetLabelMapLabels())
  {
    for (vtkObject* o : { static_cast<vtkObject*>(p->GetLabelColor(label)),
           static_cast<vtkObject*>(p->GetLabelScalarOpacity(label)),
           static_cast<vtkObject*>(p->GetLabelGradientOpacity(label)) })
    {
      t = std::max(t, o ? o->GetMTime() : 0);
    }
  }
  if (vtkImageData* tf = p->GetTransferFunction2D())
  {
    t = std::max(t, tf->GetMTime());
    if (vtkDataArray* a = tf->GetPointData()->GetScalars())
    {
      t = std::max(t, a->GetMTime());
    }
  }
  return t;
}

bool vtkVDLSClassification::Update(vtkOpenGLRenderWindow* context, const Request& r)
{
  this->Error.clear();
  vtkVolumeProperty* p = r.Property;
  const vtkMTimeType mtime = this->FunctionsTime(p, r.Components);
  if (this->BuiltContext && context == this->BuiltContext && r == this->Built &&
    mtime <= this->BuiltTime)
  {
    return true;
  }
  this->ReleaseGraphicsResources(context);
  this->Built = r;
  this->LabelRows = 0;
  this->PreIntegratedEntries = 0;
  const bool ok = (r.Transfer2D ? this->Build2D(context, r) : this->BuildRows(context, r)) &&
    (!r.LabelMap || this->BuildLabels(context, r)) &&
    (!r.PreIntegrated || r.Transfer2D || this->BuildPreIntegrated(context, r));
  if (!ok)
  {
    this->ReleaseGraphicsResources(context);
    this->Built = Request();
    return false;
  }
  // (Reading the functions may have created default ones: the time is taken after.)
  this->BuiltTime = std::max(mtime, this->FunctionsTime(p, r.Components));
  this->BuiltContext = context;
  ++this->NumberOfBuilds;
  return true;
}

bool vtkVDLSClassification::BuildRow(vtkColorTransferFunction* color, vtkPiecewiseFunction* opacity,
  const double range[2], double unitDistance, const Request& r)
{
  this->Builder->SetNumberOfEntries(this->Entries);
  this->Builder->SetRange(range[0], range[1]);
  this->Builder->SetNativeColorRange(r.NativeColor);
  this->Builder->SetNativeOpacityRange(r.NativeOpacity);
  if (!this->Builder->Build(color, opacity, r.SampleDistance, unitDistance, r.Correction))
  {
    this->Error = "the scalar range is not finite";
    return false;
  }
  return true;
}

bool vtkVDLSClassification::BuildRows(vtkOpenGLRenderWindow* context, const Request& r)
{
  vtkVolumeProperty* p = r.Property;
  // Rows: the functions of component `Function` over the range of component `RangeOf`.
  struct Row
  {
    int Function;
    int RangeOf;
  };
  std::vector<Row> rows;
  if (r.Mode == INDEPENDENT)
  {
    for (int c = 0; c < r.Components; ++c)
    {
      rows.push_back({ c, c });
    }
  }
  else if (r.Mode == LA || r.Mode == RGBA)
  {
    rows.push_back({ 0, 0 });
    rows.push_back({ 0, r.Components - 1 });
  }
  else
  {
    rows.push_back({ 0, 0 });
  }
  // Entries: enough that the closest nodes of any function are apart.
  int entries = 1024;
  for (const Row& row : rows)
  {
    const std::array<double, 2> range = Ordered(r.Ranges[row.RangeOf]);
    const double spacing =
      SmallestNodeSpacing(p->GetScalarOpacity(row.Function), this->ColorFunction(p, row.Function));
    if (spacing < VTK_DOUBLE_MAX)
    {
      const double needed = std::ceil((range[1] - range[0]) / spacing);
      while (entries < needed && entries < 16384)
      {
        entries *= 2;
      }
    }
  }
  this->Entries = entries;
  const size_t w = static_cast<size_t>(entries);
  std::vector<float> table(4 * w * rows.size());
  this->RowRanges.clear();
  this->RowAlpha.assign(rows.size(), std::vector<float>(w));
  this->VisiblePrefix.assign(rows.size(), std::vector<int>());
  for (size_t i = 0; i < rows.size(); ++i)
  {
    const Row& row = rows[i];
    const std::array<double, 2> range = Ordered(r.Ranges[row.RangeOf]);
    if (!this->BuildRow(this->ColorFunction(p, row.Function), p->GetScalarOpacity(row.Function),
          range.data(), p->GetScalarOpacityUnitDistance(row.RangeOf), r))
    {
      return false;
    }
    // The table's range is the one it was built over.
    const double* built = this->Builder->GetRange();
    this->RowRanges.push_back({ { built[0], built[1] } });
    const std::vector<float>& t = this->Builder->GetTable();
    std::copy(t.begin(), t.end(), table.begin() + 4 * w * i);
    for (size_t e = 0; e < w; ++e)
    {
      this->RowAlpha[i][e] = t[4 * e + 3];
    }
    this->CountVisible(this->VisiblePrefix[i], this->RowAlpha[i]);
  }
  this->ColorTable = Upload(context, table, entries, static_cast<int>(rows.size()), r.Linear,
    r.OpacityOnly && rows.size() == 1 ? 3 : -1);
  if (!this->ColorTable)
  {
    this->Error = "cannot create the colour table (float textures)";
    return false;
  }

  // Gradient opacity: a row per independent component, else the opacity row's function.
  this->GradientRanges.clear();
  bool any = false;
  std::vector<int> functions;
  for (size_t i = 0; i < rows.size(); ++i)
  {
    if (r.Mode == INDEPENDENT || i + 1 == rows.size())
    {
      functions.push_back(rows[i].Function);
      any = any || p->HasGradientOpacity(rows[i].Function);
    }
  }
  if (!any)
  {
    return true;
  }
  const int gw = 1024;
  std::vector<float> go(4 * static_cast<size_t>(gw) * functions.size(), 1.0f);
  for (size_t i = 0; i < functions.size(); ++i)
  {
    const int c = r.Mode == INDEPENDENT ? static_cast<int>(i) : rows.back().RangeOf;
    // VTK's gradient opacity table spans [0, a quarter of the scalar range] (SCALAR), or
    // the function's own range (NATIVE).
    const std::array<double, 2> range = Ordered(r.Ranges[c]);
    std::array<double, 2> gr{ { 0.0, 0.25 * (range[1] - range[0]) } };
    vtkPiecewiseFunction* f =
      p->HasGradientOpacity(functions[i]) ? p->GetGradientOpacity(functions[i]) : nullptr;
    if (f && r.NativeGradient && f->GetSize() > 0)
    {
      f->GetRange(gr.data());
      gr = Ordered(gr.data());
    }
    this->GradientRanges.push_back(gr);
    for (int e = 0; f && e < gw; ++e)
    {
      go[4 * (i * gw + e)] =
        static_cast<float>(vdls::PiecewiseValue(f, gr[0] + (gr[1] - gr[0]) * e / (gw - 1.0)));
    }
  }
  this->GradientOpacityTable =
    Upload(context, go, gw, static_cast<int>(functions.size()), r.Linear, 0);
  if (!this->GradientOpacityTable)
  {
    this->Error = "cannot create the gradient opacity table (float textures)";
    return false;
  }
  return true;
}

void vtkVDLSClassification::CountVisible(
  std::vector<int>& prefix, const std::vector<float>& alpha) const
{
  prefix.assign(alpha.size() + 1, 0);
  for (size_t e = 0; e < alpha.size(); ++e)
  {
    prefix[e + 1] = prefix[e] + (alpha[e] > 0.0f ? 1 : 0);
  }
}

bool vtkVDLSClassification::BuildLabels(vtkOpenGLRenderWindow* context, const Request& r)
{
  vtkVolumeProperty* p = r.Property;
  const std::set<int> labels = p->GetLabelMapLabels();
  const int largest = labels.empty() ? 0 : std::max(0, *labels.rbegin());
  if (largest > 4095)
  {
    this->Error =
      "label " + std::to_string(largest) + " has functions; labels up to 4095 are supported";
    return false;
  }
  this->LabelRows = largest + 1;
  const size_t w = static_cast<size_t>(this->Entries);
  const double* range = this->RowRanges[0].data();
  std::vector<float> table(4 * w * this->LabelRows, 0.0f);
  std::vector<float> anyAlpha(w, 0.0f);
  for (int label = 1; label <= largest; ++label)
  {
    vtkColorTransferFunction* color = p->GetLabelColor(label);
    vtkPiecewiseFunction* opacity = p->GetLabelScalarOpacity(label);
    if (!this->BuildRow(color ? color : this->ColorFunction(p, 0),
          opacity ? opacity : p->GetScalarOpacity(0), range, p->GetScalarOpacityUnitDistance(0), r))
    {
      return false;
    }
    const std::vector<float>& t = this->Builder->GetTable();
    std::copy(t.begin(), t.end(), table.begin() + 4 * w * label);
    for (size_t e = 0; e < w; ++e)
    {
      anyAlpha[e] = std::max(anyAlpha[e], t[4 * e + 3]);
    }
  }
  this->CountVisible(this->LabelVisiblePrefix, anyAlpha);
  // Labels are read at the voxel's own label: rows are never filtered into each other.
  this->LabelTable =
    vdls::MakeFloatTexture(context, this->Entries, this->LabelRows, 4, false, false, table.data());
  if (!this->LabelTable)
  {
    this->Error = "cannot create the label table (float textures)";
    return false;
  }
  if (r.Linear)
  {
    // Linear along the values, nearest across labels: the shader reads row centres.
    this->LabelTable->SetMinificationFilter(vtkTextureObject::Linear);
    this->LabelTable->SetMagnificationFilter(vtkTextureObject::Linear);
  }
  if (!p->HasLabelGradientOpacity())
  {
    return true;
  }
  const int gw = 1024;
  std::vector<float> go(static_cast<size_t>(gw) * this->LabelRows, 1.0f);
  const double top = 0.25 * (range[1] - range[0]);
  for (int label = 1; label <= largest; ++label)
  {
    vtkPiecewiseFunction* f = p->GetLabelGradientOpacity(label);
    for (int e = 0; f && e < gw; ++e)
    {
      go[static_cast<size_t>(label) * gw + e] =
        static_cast<float>(vdls::PiecewiseValue(f, top * e / (gw - 1.0)));
    }
  }
  this->LabelGradientTable =
    vdls::MakeFloatTexture(context, gw, this->LabelRows, 1, false, r.Linear, go.data());
  if (!this->LabelGradientTable)
  {
    this->Error = "cannot create the label gradient opacity table (float textures)";
    return false;
  }
  return true;
}

bool vtkVDLSClassification::Build2D(vtkOpenGLRenderWindow* context, const Request& r)
{
  vtkVolumeProperty* p = r.Property;
  vtkImageData* image = p->GetTransferFunction2D();
  vtkDataArray* rgba = image ? image->GetPointData()->GetScalars() : nullptr;
  int dims[3] = { 0, 0, 0 };
  if (image)
  {
    image->GetDimensions(dims);
  }
  if (!rgba || rgba->GetNumberOfComponents() != 4 || dims[2] != 1 || dims[0] < 1 || dims[1] < 1 ||
    rgba->GetNumberOfTuples() != static_cast<vtkIdType>(dims[0]) * dims[1] ||
    (rgba->GetDataType() != VTK_FLOAT && rgba->GetDataType() != VTK_DOUBLE))
  {
    this->Error = "TransferFunctionMode 2D needs the property's TransferFunction2D: a 2D "
                  "vtkImageData of 4-component float RGBA scalars";
    return false;
  }
  const int maxSize = vtkTextureObject::GetMaximumTextureSize(context);
  if (maxSize > 0 && (dims[0] > maxSize || dims[1] > maxSize))
  {
    this->Error = "the 2D transfer function is larger than this context's texture size limit";
    return false;
  }
  const size_t w = static_cast<size_t>(dims[0]), h = static_cast<size_t>(dims[1]);
  std::vector<float> table(4 * w * h);
  const double d = r.SampleDistance, u = p->GetScalarOpacityUnitDistance(0);
  const bool correct = r.Correction == vtkVDLSTransferFunctionTable::Exponential && d > 0 && u > 0;
  this->RowAlpha.assign(1, std::vector<float>(w, 0.0f));
  for (size_t y = 0; y < h; ++y)
  {
    for (size_t x = 0; x < w; ++x)
    {
      double t[4];
      rgba->GetTuple(static_cast<vtkIdType>(y * w + x), t);
      float* out = &table[4 * (y * w + x)];
      for (int c = 0; c < 4; ++c)
      {
        out[c] = static_cast<float>(std::min(1.0, std::max(0.0, std::isfinite(t[c]) ? t[c] : 0.0)));
      }
      if (correct)
      {
        out[3] = static_cast<float>(vtkVDLSTransferFunctionTable::CorrectOpacity(out[3], d, u));
      }
      this->RowAlpha[0][x] = std::max(this->RowAlpha[0][x], out[3]);
    }
  }
  this->Entries = dims[0];
  this->RowRanges.assign(1, Ordered(r.Ranges[0]));
  this->VisiblePrefix.assign(1, std::vector<int>());
  this->CountVisible(this->VisiblePrefix[0], this->RowAlpha[0]);
  const std::array<double, 2> range = Ordered(r.Ranges[0]);
  this->GradientRanges.assign(1, { { 0.0, 0.25 * (range[1] - range[0]) } });
  this->Transfer2DTable =
    vdls::MakeFloatTexture(context, dims[0], dims[1], 4, false, r.Linear, table.data());
  if (!this->Transfer2DTable)
  {
    this->Error = "cannot create the 2D transfer function texture (float textures)";
    return false;
  }
  return true;
}

bool vtkVDLSClassification::BuildPreIntegrated(vtkOpenGLRenderWindow* context, const Request& r)
{
  if (r.Mode != SINGLE || r.OpacityOnly || this->RowRanges.size() != 1)
  {
    return true; // one component only: the mapper does not ask otherwise
  }
  vtkVolumeProperty* p = r.Property;
  vtkColorTransferFunction* color = this->ColorFunction(p, 0);
  vtkPiecewiseFunction* opacity = p->GetScalarOpacity(0);
  vdls::PreIntegration pre;
  // 256 values along each axis (1 MB of RGBA32F), 2040 function samples between them.
  pre.Entries = 256;
  pre.Oversampling = 8;
  pre.Length = r.SampleDistance;
  pre.UnitDistance = p->GetScalarOpacityUnitDistance(0);
  if (!(pre.Length > 0.0) || !(pre.UnitDistance > 0.0))
  {
    pre.Length = pre.UnitDistance = 1.0;
  }
  // The functions in double, read as the 1D table reads them (NATIVE ranges clamp).
  double colorRange[2] = { -VTK_DOUBLE_MAX, VTK_DOUBLE_MAX };
  double opacityRange[2] = { -VTK_DOUBLE_MAX, VTK_DOUBLE_MAX };
  if (color && r.NativeColor && color->GetSize() > 0)
  {
    color->GetRange(colorRange);
  }
  if (opacity && r.NativeOpacity && opacity->GetSize() > 0)
  {
    opacity->GetRange(opacityRange);
  }
  const double* range = this->RowRanges[0].data();
  std::vector<double> rgba(4 * static_cast<size_t>(pre.FunctionSamples()));
  for (int k = 0; k < pre.FunctionSamples(); ++k)
  {
    const double v = range[0] + pre.SamplePosition(k) * (range[1] - range[0]);
    double* out = &rgba[4 * static_cast<size_t>(k)];
    out[0] = out[1] = out[2] = 1.0;
    if (color)
    {
      color->GetColor(std::min(colorRange[1], std::max(colorRange[0], v)), out);
    }
    out[3] = opacity
      ? vdls::PiecewiseValue(opacity, std::min(opacityRange[1], std::max(opacityRange[0], v)))
      : 1.0;
  }
  std::vector<float> table, centroids;
  if (!pre.Build(rgba, table, &centroids))
  {
    this->Error = "cannot build the pre-integration table";
    return false;
  }
  this->PreIntegratedEntries = pre.Entries;
  this->PreIntegratedTable =
    vdls::MakeFloatTexture(context, pre.Entries, pre.Entries, 4, false, r.Linear, table.data());
  // Where each segment is shaded (a quarter of the table's bytes, computed in the same
  // loop; kept unshaded too, so that turning shading on needs no rebuild), times its
  // opacity: interpolated as the table's opacity is, their ratio is the centroid of the
  // opacity the lookup reads, not pulled towards the 1/2 of transparent neighbours.
  for (size_t e = 0; e < centroids.size(); ++e)
  {
    centroids[e] *= table[4 * e + 3];
  }
  this->PreIntegratedCentroids =
    vdls::MakeFloatTexture(context, pre.Entries, pre.Entries, 1, false, r.Linear, centroids.data());
  if (!this->PreIntegratedTable || !this->PreIntegratedCentroids)
  {
    this->Error = "cannot create the pre-integration table (float textures)";
    return false;
  }
  return true;
}

namespace
{
// Whether prefix counts over a table spanning `range` have an entry with opacity among the
// entries [lo, hi] reaches (linear filtering reads one neighbour each side).
bool AnyCounted(const std::vector<int>& prefix, const double range[2], double lo, double hi)
{
  // The entries that a linear lookup of a value in [lo, hi] reads: x = entry coordinate
  // (entry centres on integers), from floor(x_lo) to ceil(x_hi), clamped to the table (a
  // value at or beyond an end entry's centre reads that entry alone). A margin of 1/64 of an
  // entry on each side absorbs the float rounding of the shader's table coordinate and
  // filtering weights (8-bit on llvmpipe: a weight under 1/512 rounds to 0, never the
  // reverse). With a whole entry of margin (as before), a brick of the lowest value alone,
  // air in a CT, read the next entry's opacity and counted as visible.
  const int w = static_cast<int>(prefix.size()) - 1;
  const double margin = 1.0 / 64.0;
  auto coordinate = [&](double v) { return (v - range[0]) / (range[1] - range[0]) * w - 0.5; };
  const double x0 = std::floor(coordinate(lo) - margin), x1 = std::ceil(coordinate(hi) + margin);
  const int e0 = static_cast<int>(std::max(0.0, std::min<double>(w - 1, x0)));
  const int e1 = static_cast<int>(std::max(0.0, std::min<double>(w - 1, x1)));
  return prefix[e1 + 1] - prefix[e0] > 0;
}
}

bool vtkVDLSClassification::AnyVisible(int row, double lo, double hi) const
{
  if (row < 0 || row >= static_cast<int>(this->VisiblePrefix.size()))
  {
    return true;
  }
  return AnyCounted(this->VisiblePrefix[row], this->RowRanges[row].data(), lo, hi);
}

bool vtkVDLSClassification::AnyLabelVisible(double lo, double hi) const
{
  if (this->LabelRows < 2 || this->LabelVisiblePrefix.empty())
  {
    return false;
  }
  return AnyCounted(this->LabelVisiblePrefix, this->RowRanges[0].data(), lo, hi);
}

double vtkVDLSClassification::MaxOpacity(int row, double v) const
{
  if (row < 0 || row >= static_cast<int>(this->RowAlpha.size()))
  {
    return 1.0;
  }
  const std::vector<float>& alpha = this->RowAlpha[row];
  const int w = static_cast<int>(alpha.size());
  const double* range = this->RowRanges[row].data();
  const double x = (v - range[0]) / (range[1] - range[0]) * w - 0.5;
  const int e0 = static_cast<int>(std::max(0.0, std::min<double>(w - 1, std::floor(x))));
  const int e1 = std::min(w - 1, e0 + 1);
  return std::max(alpha[e0], alpha[e1]);
}

double vtkVDLSClassification::GetTextureBytes() const
{
  double bytes = 0.0;
  for (vtkTextureObject* t : { this->ColorTable.Get(), this->GradientOpacityTable.Get(),
         this->LabelTable.Get(), this->LabelGradientTable.Get(), this->Transfer2DTable.Get(),
         this->PreIntegratedTable.Get(), this->PreIntegratedCentroids.Get() })
  {
    if (t)
    {
      bytes += 4.0 * t->GetComponents() * t->GetWidth() * t->GetHeight();
    }
  }
  return bytes;
}

void vtkVDLSClassification::ReleaseGraphicsResources(vtkWindow* window)
{
  Release(this->ColorTable, window);
  Release(this->GradientOpacityTable, window);
  Release(this->LabelTable, window);
  Release(this->LabelGradientTable, window);
  Release(this->Transfer2DTable, window);
  Release(this->PreIntegratedTable, window);
  Release(this->PreIntegratedCentroids, window);
  this->BuiltContext = nullptr;
}

void vtkVDLSClassification::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Rows: " << this->GetNumberOfRows() << "\n";
  os << indent << "LabelRows: " << this->LabelRows << "\n";
  os << indent << "PreIntegratedEntries: " << this->PreIntegratedEntries << "\n";
  os << indent << "NumberOfBuilds: " << this->NumberOfBuilds << "\n";
}
