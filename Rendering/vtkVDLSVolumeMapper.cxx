#include "vtkVDLSVolumeMapper.h"

#include "vdlsBrickMap.h"
#include "vdlsFloatTexture.h"
#include "vdlsHomoRegions.h"
#include "vdlsRayFrame.h"
#include "vdlsScreenQuadtree.h"
#include "vtkVDLSGradientAtlasTexture.h"
#include "vtkVDLSLayerPass.h"
#include "vtkVDLSRaySetupPass.h"
#include "vtkVDLSTransferFunctionTable.h"
#include "vtkVDLSVolumeTexture.h"

#include "vtkCamera.h"
#include "vtkColorTransferFunction.h"
#include "vtkContourValues.h"
#include "vtkDataArray.h"
#include "vtkHomoRegionFilter.h"
#include "vtkImageData.h"
#include "vtkLight.h"
#include "vtkLightCollection.h"
#include "vtkMatrix3x3.h"
#include "vtkMatrix4x4.h"
#include "vtkObjectFactory.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkOpenGLState.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"
#include "vtkPropCollection.h"
#include "vtkRenderer.h"
#include "vtkTextureObject.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"
#include "vtk_glew.h"

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <cfloat>
#include <chrono>
#include <cmath>
#include <string>
#include <vector>

vtkStandardNewMacro(vtkVDLSVolumeMapper);

namespace
{
// Whether the near plane's rectangle (the four corners of NDC z = -1, in index space) meets
// `b`, padded by `pad`: the eye is then inside, or at the face of, the box.
bool NearPlaneMeetsBox(const vdls::Box& b, const glm::dmat4& clipToIndex, double pad = 0.0)
{
  double lo[3] = { VTK_DOUBLE_MAX, VTK_DOUBLE_MAX, VTK_DOUBLE_MAX };
  double hi[3] = { -VTK_DOUBLE_MAX, -VTK_DOUBLE_MAX, -VTK_DOUBLE_MAX };
  for (int c = 0; c < 4; ++c)
  {
    const glm::dvec4 p = clipToIndex * glm::dvec4(c & 1 ? 1 : -1, c & 2 ? 1 : -1, -1, 1);
    for (int a = 0; a < 3; ++a)
    {
      lo[a] = std::min(lo[a], p[a] / p.w);
      hi[a] = std::max(hi[a], p[a] / p.w);
    }
  }
  for (int a = 0; a < 3; ++a)
  {
    if (lo[a] > b[2 * a + 1] + pad || hi[a] < b[2 * a] - pad)
    {
      return false;
    }
  }
  return true;
}

int ToLayerBlend(int vtkBlend)
{
  switch (vtkBlend)
  {
    case vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND:
      return vtkVDLSLayerPass::MAXIMUM;
    case vtkVolumeMapper::MINIMUM_INTENSITY_BLEND:
      return vtkVDLSLayerPass::MINIMUM;
    case vtkVolumeMapper::AVERAGE_INTENSITY_BLEND:
      return vtkVDLSLayerPass::AVERAGE;
    case vtkVolumeMapper::ADDITIVE_BLEND:
      return vtkVDLSLayerPass::ADDITIVE;
    case vtkVolumeMapper::ISOSURFACE_BLEND:
      return vtkVDLSLayerPass::ISOSURFACE;
    case vtkVolumeMapper::COMPOSITE_BLEND:
      return vtkVDLSLayerPass::COMPOSITE;
    default:
      return -1;
  }
}

void ToFloat3x3(const glm::dmat3& m, float out[9])
{
  const double* p = glm::value_ptr(m);
  for (int i = 0; i < 9; ++i)
  {
    out[i] = static_cast<float>(p[i]);
  }
}

// Smallest distance between two nodes of a transfer function, or +inf.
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

// Uploads an RGBA table, or only its first channel (`channel` 0..3) as a one-channel table
// when the passes read nothing else (one filtered channel is cheaper to read).
void UploadTable(vtkSmartPointer<vtkTextureObject>& tex, vtkOpenGLRenderWindow* context,
  const std::vector<float>& rgba, bool linear, int channel = -1)
{
  if (tex)
  {
    tex->ReleaseGraphicsResources(context);
  }
  const int n = static_cast<int>(rgba.size() / 4);
  if (channel < 0)
  {
    tex = vdls::MakeFloatTexture(context, n, 1, 4, false, linear, rgba.data());
    return;
  }
  std::vector<float> one(static_cast<size_t>(n));
  for (int e = 0; e < n; ++e)
  {
    one[e] = rgba[4 * static_cast<size_t>(e) + channel];
  }
  tex = vdls::MakeFloatTexture(context, n, 1, 1, false, linear, one.data());
}
}

vtkVDLSVolumeMapper::vtkVDLSVolumeMapper()
  : Volume(vtkSmartPointer<vtkVDLSVolumeTexture>::New())
  , RaySetup(vtkSmartPointer<vtkVDLSRaySetupPass>::New())
  , Layers(vtkSmartPointer<vtkVDLSLayerPass>::New())
  , Table(vtkSmartPointer<vtkVDLSTransferFunctionTable>::New())
  , GradientAtlas(vtkSmartPointer<vtkVDLSGradientAtlasTexture>::New())
{
}

vtkVDLSVolumeMapper::~vtkVDLSVolumeMapper() = default;

int vtkVDLSVolumeMapper::GetNumberOfVolumeUploads() const
{
  return this->Volume->GetNumberOfUploads();
}

int vtkVDLSVolumeMapper::GetNumberOfGradientAtlasBuilds() const
{
  return this->GradientAtlas->GetNumberOfBuilds();
}

int vtkVDLSVolumeMapper::GetNumberOfGradientAtlasRefreshes() const
{
  return this->GradientAtlas->GetNumberOfRefreshes();
}

double vtkVDLSVolumeMapper::GetVolumeTextureBytes() const
{
  double occupancy = 0;
  if (this->Occupancy)
  {
    occupancy = static_cast<double>(this->Occupancy->GetWidth()) * this->Occupancy->GetHeight() *
      this->Occupancy->GetDepth();
  }
  return static_cast<double>(this->Volume->GetTextureBytes()) +
    static_cast<double>(this->GradientAtlas->GetTextureBytes()) + occupancy;
}

double vtkVDLSVolumeMapper::GetTextureBytes() const
{
  double tables = 0;
  if (this->ColorTable)
  {
    tables += 4.0 * this->ColorTable->GetComponents() * this->ColorTable->GetWidth();
  }
  if (this->GradientOpacityTable)
  {
    tables +=
      4.0 * this->GradientOpacityTable->GetComponents() * this->GradientOpacityTable->GetWidth();
  }
  if (this->Depth)
  {
    tables += 4.0 * this->Depth->GetWidth() * this->Depth->GetHeight(); // the depth copy
  }
  return static_cast<double>(this->Volume->GetTextureBytes()) + tables +
    static_cast<double>(this->GradientAtlas->GetTextureBytes()) +
    static_cast<double>(this->RaySetup->GetTargetBytes() + this->Layers->GetTargetBytes());
}

vtkDataArray* vtkVDLSVolumeMapper::ValidateInput(vtkImageData* input)
{
  if (!input)
  {
    vtkErrorMacro("No input, or the input is not vtkImageData.");
    return nullptr;
  }
  int dims[3];
  input->GetDimensions(dims);
  if (dims[0] < 1 || dims[1] < 1 || dims[2] < 1 || input->GetNumberOfPoints() < 1)
  {
    vtkErrorMacro("The input image is empty.");
    return nullptr;
  }
  if (input->GetNumberOfPoints() < 2)
  {
    vtkErrorMacro("The input image has a single voxel: there is no volume to render.");
    return nullptr;
  }
  int cellFlag = 0;
  vtkDataArray* scalars = vtkAbstractMapper::GetScalars(
    input, this->ScalarMode, this->ArrayAccessMode, this->ArrayId, this->ArrayName, cellFlag);
  if (!scalars)
  {
    vtkErrorMacro("The input has no point scalars to render.");
    return nullptr;
  }
  if (cellFlag)
  {
    vtkErrorMacro("Cell scalars are not supported; convert them to point data first.");
    return nullptr;
  }
  if (scalars->GetNumberOfComponents() != 1)
  {
    vtkErrorMacro("Scalars with " << scalars->GetNumberOfComponents()
                                  << " components are not supported; exactly one is required.");
    return nullptr;
  }
  switch (scalars->GetDataType())
  {
    case VTK_CHAR:
    case VTK_SIGNED_CHAR:
    case VTK_UNSIGNED_CHAR:
    case VTK_SHORT:
    case VTK_UNSIGNED_SHORT:
    case VTK_INT:
    case VTK_UNSIGNED_INT:
    case VTK_LONG:
    case VTK_UNSIGNED_LONG:
    case VTK_LONG_LONG:
    case VTK_UNSIGNED_LONG_LONG:
    case VTK_ID_TYPE:
    case VTK_FLOAT:
    case VTK_DOUBLE:
      break;
    default:
      vtkErrorMacro("Unsupported scalar type " << scalars->GetDataTypeAsString() << ".");
      return nullptr;
  }
  if (scalars->GetNumberOfTuples() != input->GetNumberOfPoints() ||
    !scalars->HasStandardMemoryLayout())
  {
    vtkErrorMacro("The scalars do not match the image's points.");
    return nullptr;
  }
  return scalars;
}

bool vtkVDLSVolumeMapper::UpdateTables(
  vtkOpenGLRenderWindow* context, vtkVolume* vol, double sampleDistance)
{
  vtkVolumeProperty* prop = vol->GetProperty();
  vtkColorTransferFunction* color = prop->GetRGBTransferFunction(0);
  vtkPiecewiseFunction* opacity = prop->GetScalarOpacity(0);
  const bool gradientOpacity = prop->HasGradientOpacity(0);
  vtkPiecewiseFunction* gradient = gradientOpacity ? prop->GetGradientOpacity(0) : nullptr;
  const double* range = this->Volume->GetDataRange();
  double lo = range[0], hi = range[1];
  if (!(hi > lo))
  {
    hi = lo + 1e-6;
  }
  vtkMTimeType mtime = prop->GetMTime();
  mtime = std::max(mtime, color ? color->GetMTime() : 0);
  mtime = std::max(mtime, opacity ? opacity->GetMTime() : 0);
  mtime = std::max(mtime, gradient ? gradient->GetMTime() : 0);
  const double key[6] = { sampleDistance, double(this->BlendMode), lo, hi,
    double(prop->GetInterpolationType()), double(gradientOpacity) };
  if (this->ColorTable && this->ColorTable->GetContext() == context &&
    mtime <= this->TableBuildTime && std::equal(key, key + 6, this->TableKey))
  {
    return true;
  }
  int entries = 1024;
  const double spacing = SmallestNodeSpacing(opacity, color);
  if (spacing < VTK_DOUBLE_MAX)
  {
    const double needed = std::ceil((hi - lo) / spacing);
    while (entries < needed && entries < 16384)
    {
      entries *= 2;
    }
  }
  this->Table->SetNumberOfEntries(entries);
  this->Table->SetRange(lo, hi);
  int correction = vtkVDLSTransferFunctionTable::None;
  if (this->BlendMode == vtkVolumeMapper::COMPOSITE_BLEND)
  {
    correction = vtkVDLSTransferFunctionTable::Exponential;
  }
  else if (this->BlendMode == vtkVolumeMapper::ADDITIVE_BLEND)
  {
    correction = vtkVDLSTransferFunctionTable::Linear;
  }
  if (!this->Table->Build(
        color, opacity, sampleDistance, prop->GetScalarOpacityUnitDistance(0), correction))
  {
    return false;
  }
  const bool linear = prop->GetInterpolationType() == VTK_LINEAR_INTERPOLATION;
  // Average and additive blending read only the opacity.
  const bool opacityOnly = this->BlendMode == vtkVolumeMapper::AVERAGE_INTENSITY_BLEND ||
    this->BlendMode == vtkVolumeMapper::ADDITIVE_BLEND;
  UploadTable(this->ColorTable, context, this->Table->GetTable(), linear, opacityOnly ? 3 : -1);
  if (gradient)
  {
    // VTK's gradient opacity table spans [0, a quarter of the scalar range].
    this->GradientTableRange = 0.25 * (hi - lo);
    std::vector<float> go(4 * 1024, 1.0f);
    for (int e = 0; e < 1024; ++e)
    {
      go[4 * e] = static_cast<float>(gradient->GetValue(this->GradientTableRange * e / 1023.0));
    }
    UploadTable(this->GradientOpacityTable, context, go, linear, 0);
  }
  else if (this->GradientOpacityTable)
  {
    this->GradientOpacityTable->ReleaseGraphicsResources(context);
    this->GradientOpacityTable = nullptr;
  }
  this->TableBuildTime = mtime;
  std::copy(key, key + 6, this->TableKey);
  ++this->NumberOfTableBuilds;
  return true;
}

bool vtkVDLSVolumeMapper::UpdateVisibleBoxes(
  vtkImageData* input, vtkVolume* vol, const double valueScale[2])
{
  if (!this->Regions)
  {
    this->Regions = vtkSmartPointer<vtkHomoRegionFilter>::New();
    this->Regions->GenerateGeometryOff();
    this->Regions->GenerateFieldDataOff(); // the region set is all the mapper reads
  }
  this->Regions->SetInputData(input);
  const vtkMTimeType before = this->Regions->GetOutput()->GetMTime();
  this->Regions->Update();
  const vdls::HomoRegionSet* regions = this->Regions->GetRegionSet();
  if (!regions)
  {
    vtkErrorMacro("Space leaping: the homo-region pass failed.");
    return false;
  }
  if (this->Regions->GetOutput()->GetMTime() != before)
  {
    ++this->NumberOfRegionScans;
  }
  vtkPiecewiseFunction* opacity = vol->GetProperty()->GetScalarOpacity(0);
  const vtkMTimeType mtime =
    std::max(this->Regions->GetOutput()->GetMTime(), opacity ? opacity->GetMTime() : 0);
  const double key[3] = { double(this->SpaceLeapingBoxBudget), valueScale[0], valueScale[1] };
  if (mtime <= this->BoxesTime && std::equal(key, key + 3, this->BoxesKey))
  {
    return true;
  }
  // Visibility as the shader classifies: the data value through the same scaling.
  const std::vector<std::uint8_t> visible = vdls::ComputeVisibleRegions(*regions,
    [&](double v) { return opacity ? opacity->GetValue(v * valueScale[0] + valueScale[1]) : 1.0; });
  const vdls::VisibleBoxSet boxes =
    vdls::ComputeVisibleBoxes(*regions, visible, this->SpaceLeapingBoxBudget);
  const int* e = regions->VolumeExtent.data();
  this->VisibleBoxes.clear();
  for (const auto& b : boxes.Boxes)
  {
    // One voxel of padding: trilinear samples near a region's border read its voxels.
    std::array<double, 6> box;
    for (int a = 0; a < 3; ++a)
    {
      const double lo = std::max(b[2 * a] - 1, e[2 * a]) - e[2 * a];
      const double hi = std::min(b[2 * a + 1] + 1, e[2 * a + 1]) - e[2 * a];
      box[2 * a] = hi > lo ? lo : lo - 0.5;
      box[2 * a + 1] = hi > lo ? hi : lo + 0.5;
    }
    this->VisibleBoxes.push_back(box);
  }
  this->BoxesTime = mtime;
  std::copy(key, key + 3, this->BoxesKey);
  return true;
}

vtkTextureObject* vtkVDLSVolumeMapper::UpdateOccupancy(vtkOpenGLRenderWindow* context,
  vtkDataArray* scalars, const int dims[3], const double valueScale[2])
{
  if (!this->Bricks || this->BricksArray != scalars || this->BricksTime != scalars->GetMTime() ||
    this->Bricks->BrickSize != this->BrickSize)
  {
    this->Bricks = std::make_unique<vdls::BrickMap>();
    void* raw = scalars->GetVoidPointer(0);
    switch (scalars->GetDataType())
    {
      vtkTemplateMacro(
        this->Bricks->Compute(static_cast<const VTK_TT*>(raw), dims, this->BrickSize));
      default:
        return nullptr;
    }
    this->BricksArray = scalars;
    this->BricksTime = scalars->GetMTime();
    this->OccupancyKey[0] = -1;
  }
  const int key[2] = { this->NumberOfTableBuilds, this->BrickSize };
  if (this->Occupancy && this->Occupancy->GetContext() == context &&
    std::equal(key, key + 2, this->OccupancyKey))
  {
    return this->Occupancy;
  }
  // A brick is visible when any table entry its value range can reach (linear filtering
  // reads two neighbours) has opacity: prefix counts over the table answer that in O(1).
  const std::vector<float>& table = this->Table->GetTable();
  const int w = this->Table->GetNumberOfEntries();
  std::vector<int> prefix(static_cast<size_t>(w) + 1, 0);
  for (int e = 0; e < w; ++e)
  {
    prefix[e + 1] = prefix[e] + (table[4 * static_cast<size_t>(e) + 3] > 0.0f ? 1 : 0);
  }
  const double lo = this->Table->GetRange()[0], hi = this->Table->GetRange()[1];
  auto entry = [&](double v)
  {
    const double s = (v * valueScale[0] + valueScale[1] - lo) / (hi - lo);
    const double x = s * w - 0.5;
    return static_cast<int>(std::max(0.0, std::min<double>(w - 1, std::floor(x))));
  };
  const std::vector<unsigned char> occupancy = this->Bricks->Occupancy(
    [&](double a, double b)
    {
      const int e0 = std::max(0, entry(a) - 1), e1 = std::min(w - 1, entry(b) + 1);
      return prefix[e1 + 1] - prefix[e0] > 0;
    });
  if (!this->Occupancy)
  {
    this->Occupancy = vtkSmartPointer<vtkTextureObject>::New();
  }
  this->Occupancy->SetContext(context);
  this->Occupancy->ReleaseGraphicsResources(context);
  this->Occupancy->SetInternalFormat(GL_R8);
  this->Occupancy->SetFormat(GL_RED);
  this->Occupancy->SetDataType(GL_UNSIGNED_BYTE);
  this->Occupancy->SetMinificationFilter(vtkTextureObject::Nearest);
  this->Occupancy->SetMagnificationFilter(vtkTextureObject::Nearest);
  this->Occupancy->SetWrapS(vtkTextureObject::ClampToEdge);
  this->Occupancy->SetWrapT(vtkTextureObject::ClampToEdge);
  this->Occupancy->SetWrapR(vtkTextureObject::ClampToEdge);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  const auto& n = this->Bricks->Bricks;
  if (!this->Occupancy->Create3DFromRaw(
        n[0], n[1], n[2], 1, VTK_UNSIGNED_CHAR, const_cast<unsigned char*>(occupancy.data())))
  {
    return nullptr;
  }
  std::copy(key, key + 2, this->OccupancyKey);
  this->OccupancyBytes = occupancy;
  this->OccupiedBrickFraction = occupancy.empty()
    ? 1.0
    : std::count(occupancy.begin(), occupancy.end(), 255) / static_cast<double>(occupancy.size());
  return this->Occupancy;
}

vtkTextureObject* vtkVDLSVolumeMapper::CaptureDepth(
  vtkRenderer* ren, vtkOpenGLRenderWindow* context, const int viewport[4])
{
  bool opaque = false;
  vtkPropCollection* props = ren->GetViewProps();
  vtkCollectionSimpleIterator it;
  props->InitTraversal(it);
  while (vtkProp* p = props->GetNextProp(it))
  {
    if (p->GetVisibility() && !vtkVolume::SafeDownCast(p) && p->HasOpaqueGeometry())
    {
      opaque = true;
      break;
    }
  }
  if (!opaque)
  {
    return nullptr;
  }
  this->RaySetup->SetMultisampleDepth(0, viewport);
  if (context->GetMultiSamples() > 1)
  {
    // A multisampled framebuffer can be neither copied from nor (on Mesa) blit-resolved
    // reliably: the ray set-up reads its depth texture directly (sample 0 of each pixel).
    GLint samples = 0, type = GL_NONE, name = 0;
    glGetIntegerv(GL_SAMPLES, &samples);
    glGetFramebufferAttachmentParameteriv(
      GL_READ_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_FRAMEBUFFER_ATTACHMENT_OBJECT_TYPE, &type);
    if (type == GL_TEXTURE)
    {
      glGetFramebufferAttachmentParameteriv(
        GL_READ_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_FRAMEBUFFER_ATTACHMENT_OBJECT_NAME, &name);
    }
    if (samples > 0 && type == GL_TEXTURE && name > 0)
    {
      this->RaySetup->SetMultisampleDepth(static_cast<unsigned int>(name), viewport);
      return nullptr;
    }
    if (samples > 0)
    {
      if (!this->WarnedMultisampledDepth)
      {
        vtkWarningMacro("This multisampled window's depth cannot be read: opaque geometry "
                        "does not stop the rays; set MultiSamples to 0 for exact occlusion.");
        this->WarnedMultisampledDepth = true;
      }
      return nullptr;
    }
  }
  if (!this->Depth || this->Depth->GetContext() != context ||
    static_cast<int>(this->Depth->GetWidth()) != viewport[2] ||
    static_cast<int>(this->Depth->GetHeight()) != viewport[3])
  {
    this->Depth = vtkSmartPointer<vtkTextureObject>::New();
    this->Depth->SetContext(context);
    this->Depth->SetMinificationFilter(vtkTextureObject::Nearest);
    this->Depth->SetMagnificationFilter(vtkTextureObject::Nearest);
    this->Depth->SetWrapS(vtkTextureObject::ClampToEdge);
    this->Depth->SetWrapT(vtkTextureObject::ClampToEdge);
    this->Depth->AllocateDepth(viewport[2], viewport[3], vtkTextureObject::Float32);
  }
  this->Depth->CopyFromFrameBuffer(viewport[0], viewport[1], 0, 0, viewport[2], viewport[3]);
  return this->Depth;
}

void vtkVDLSVolumeMapper::Render(vtkRenderer* ren, vtkVolume* vol)
{
  const auto start = std::chrono::steady_clock::now();
  this->NumberOfSamplesLastRender = 0;
  this->NumberOfPassesLastRender = 0;
  this->NumberOfLayersLastRender = 0;
  this->NumberOfProxyBoxesLastRender = 0;
  this->NumberOfRayFragmentsLastRender = 0;
  this->NumberOfQuadtreeNodesLastRender = 0;
  this->TimeToDraw = 0;

  vtkImageData* input = vtkImageData::SafeDownCast(this->GetInput());
  vtkDataArray* scalars = this->ValidateInput(input);
  if (!scalars)
  {
    return;
  }
  const int blend = ToLayerBlend(this->BlendMode);
  if (blend < 0)
  {
    vtkErrorMacro("Blend mode " << this->BlendMode << " is not supported.");
    return;
  }
  auto* context = vtkOpenGLRenderWindow::SafeDownCast(ren->GetRenderWindow());
  if (!context || !vol->GetProperty())
  {
    vtkErrorMacro("vtkVDLSVolumeMapper needs an OpenGL render window and a volume property.");
    return;
  }
  int viewport[4];
  ren->GetTiledSizeAndOrigin(&viewport[2], &viewport[3], &viewport[0], &viewport[1]);
  if (viewport[2] < 1 || viewport[3] < 1)
  {
    return;
  }
  std::string error;
  // The value mapping and range now; the texture itself once it is known to be read.
  if (!this->Volume->Update(context, input, scalars, error, false))
  {
    vtkErrorMacro("Cannot render: " << error << ".");
    return;
  }

  // Geometry, in double: index space (voxel (0,0,0) of the extent at 0) -> world -> clip.
  int extent[6];
  input->GetExtent(extent);
  const int zeroExtent[6] = { 0, extent[1] - extent[0], 0, extent[3] - extent[2], 0,
    extent[5] - extent[4] };
  const glm::dmat4 volumeMatrix = vdls::FromRowMajor(&vol->GetMatrix()->Element[0][0]);
  const glm::dmat4 indexToPhysical =
    vdls::FromRowMajor(&input->GetIndexToPhysicalMatrix()->Element[0][0]);
  const glm::dmat4 indexToWorld = volumeMatrix * indexToPhysical *
    glm::translate(glm::dmat4(1.0), glm::dvec3(extent[0], extent[2], extent[4]));
  vtkCamera* camera = ren->GetActiveCamera();
  const double aspect = ren->GetTiledAspectRatio();
  const glm::dmat4 worldToView =
    vdls::FromRowMajor(&camera->GetModelViewTransformMatrix()->Element[0][0]);
  const glm::dmat4 viewToClip =
    vdls::FromRowMajor(&camera->GetProjectionTransformMatrix(aspect, -1, 1)->Element[0][0]);
  const vdls::Box box = vdls::PaddedIndexBox(zeroExtent);
  vdls::RayFrame frame;
  if (!frame.Set(indexToWorld, worldToView, viewToClip, box))
  {
    vtkErrorMacro("The volume's index-to-world matrix is singular (zero spacing?).");
    return;
  }

  double d = this->SampleDistance;
  if (!this->AutoAdjustSampleDistances && this->LockSampleDistanceToInputSpacing)
  {
    double spacing[3];
    input->GetSpacing(spacing);
    d = this->SpacingAdjustedSampleDistance(spacing, extent);
  }
  else if (this->AutoAdjustSampleDistances)
  {
    // As VTK: the smallest world spacing of the volume.
    const double* spacing = input->GetSpacing();
    d = VTK_DOUBLE_MAX;
    for (int a = 0; a < 3; ++a)
    {
      const glm::dvec3 column(volumeMatrix[a]);
      d = std::min(d, std::abs(spacing[a]) * glm::length(column));
    }
  }
  if (!(d > 0.0) || !std::isfinite(d))
  {
    vtkErrorMacro("The sample distance " << d << " is not positive and finite.");
    return;
  }
  this->SampleDistanceLastRender = d;
  if (!this->UpdateTables(context, vol, d))
  {
    return;
  }

  const int width = std::max(1, static_cast<int>(viewport[2] / this->ImageSampleDistance + 0.5));
  const int height = std::max(1, static_cast<int>(viewport[3] / this->ImageSampleDistance + 0.5));
  const std::array<int, 4> rect = frame.ProjectBox(box, width, height);
  if (rect[2] <= rect[0] || rect[3] <= rect[1])
  {
    return; // off screen
  }
  const int maxSamples = frame.MaximumSamples(box, d, 1 << 22);

  // Value scaling of the classification (VTK's integer normalisation when asked).
  const int type = scalars->GetDataType();
  double valueScale[2] = { 1.0, 0.0 };
  if (this->VTKCompatibleIntegerScaling)
  {
    if (type == VTK_UNSIGNED_CHAR || (type == VTK_CHAR && !VTK_TYPE_CHAR_IS_SIGNED))
    {
      valueScale[0] = 256.0 / 255.0;
    }
    else if (type == VTK_SIGNED_CHAR || type == VTK_CHAR)
    {
      valueScale[0] = 128.0 / 127.0;
    }
    else if (type == VTK_UNSIGNED_SHORT)
    {
      valueScale[0] = 65536.0 / 65535.0;
    }
    else if (type == VTK_SHORT)
    {
      valueScale[0] = 32768.0 / 32767.0;
    }
  }
  std::vector<vdls::Box> hull;
  bool eyeInside = false;
  // (The regions are of the image's active point scalars: another rendered array skips
  // space leaping.)
  // Composite only: in the other modes every ray through the volume shows, even an empty
  // one (additive and average paint it opaque black; maximum classifies its largest value).
  if (this->SpaceLeaping && scalars == input->GetPointData()->GetScalars() &&
    blend == vtkVDLSLayerPass::COMPOSITE)
  {
    if (!this->UpdateVisibleBoxes(input, vol, valueScale))
    {
      return;
    }
    if (this->VisibleBoxes.empty())
    {
      return; // the transfer function leaves nothing visible
    }
    hull.assign(this->VisibleBoxes.begin(), this->VisibleBoxes.end());
    // The near plane inside a box: rays start there.
    for (const auto& b : hull)
    {
      if (NearPlaneMeetsBox(b, frame.ClipToIndex, 1.0))
      {
        eyeInside = true;
        break;
      }
    }
  }
  this->RaySetup->SetHullBoxes(hull, eyeInside);
  this->NumberOfProxyBoxesLastRender = static_cast<int>(hull.size());
  vtkTextureObject* depth = this->CaptureDepth(ren, context, viewport);
  // Rays of an eye inside the volume start where VTK's start: on the near plane pushed
  // inward by a thousandth of the clipping range (relative, so scale does not matter).
  double range[2];
  camera->GetClippingRange(range);
  double nearNdc = -1.0;
  if (NearPlaneMeetsBox(box, frame.ClipToIndex))
  {
    const glm::dvec4 nearPoint =
      viewToClip * glm::dvec4(0.0, 0.0, -(range[0] + 0.001 * (range[1] - range[0])), 1.0);
    nearNdc = std::min(1.0, std::max(-1.0, nearPoint.z / nearPoint.w));
  }
  this->RaySetup->SetJittering(this->UseJittering != 0);
  // A mirroring index-to-world map (negative spacing or determinant) swaps front and back
  // faces.
  this->RaySetup->SetMirrored(glm::determinant(frame.IndexToWorldLinear) < 0.0);
  if (!this->RaySetup->Render(context, frame, width, height, d, maxSamples, depth, nearNdc))
  {
    vtkErrorMacro("The ray set-up pass failed: this context lacks float render targets or "
                  "could not compile the VDLS shaders.");
    return;
  }
  std::vector<float> counts;
  this->RaySetup->CountSamples(rect.data(), &counts);
  float layers = 0;
  for (float c : counts)
  {
    layers = std::max(layers, c);
  }
  this->NumberOfLayersLastRender = static_cast<int>(layers);
  if (layers <= 0)
  {
    return;
  }

  vtkVolumeProperty* prop = vol->GetProperty();
  vtkVDLSLayerPass::Settings s;
  s.BlendMode = blend;
  s.BackToFront = this->TraversalOrder == BACK_TO_FRONT;
  s.Shade = prop->GetShade(0) &&
    (blend == vtkVDLSLayerPass::COMPOSITE || blend == vtkVDLSLayerPass::ISOSURFACE);
  s.GradientOpacity = this->GradientOpacityTable != nullptr &&
    (blend == vtkVDLSLayerPass::COMPOSITE || blend == vtkVDLSLayerPass::ISOSURFACE);
  s.PlainMean = this->PlainMean;
  s.HalfFloat = this->HalfFloatAccumulation;
  s.EarlyRayTermination = this->EarlyRayTermination && !s.BackToFront &&
    (blend == vtkVDLSLayerPass::COMPOSITE || blend == vtkVDLSLayerPass::ISOSURFACE);
  s.TerminationAlpha = static_cast<float>(this->EarlyRayTerminationThreshold);
  if (this->BrickSkipping && blend == vtkVDLSLayerPass::COMPOSITE)
  {
    int bdims[3];
    input->GetDimensions(bdims);
    s.Occupancy = this->UpdateOccupancy(context, scalars, bdims, valueScale);
    // Adaptive: with (nearly) every brick visible there is nothing to skip, only lookups.
    if (this->OccupiedBrickFraction > 0.9)
    {
      s.Occupancy = nullptr;
    }
    s.BrickSize = static_cast<float>(this->BrickSize);
    for (int a = 0; a < 3; ++a)
    {
      s.MaxIndex[a] = static_cast<float>(bdims[a] - 1);
    }
  }
  if (this->PrecomputedGradients && blend == vtkVDLSLayerPass::COMPOSITE &&
    (s.Shade || s.GradientOpacity))
  {
    // Value and gradient of the visible bricks in one atlas; every brick when brick
    // skipping is off.
    int adims[3];
    input->GetDimensions(adims);
    const int b = this->BrickSize;
    std::vector<unsigned char> visible = this->OccupancyBytes;
    if (!this->BrickSkipping || visible.empty())
    {
      visible.assign(static_cast<size_t>((adims[0] + b - 1) / b) * ((adims[1] + b - 1) / b) *
          ((adims[2] + b - 1) / b),
        255);
    }
    std::string error;
    if (this->GradientAtlas->Update(context, scalars, adims, this->Volume->GetValueToData(), b,
          visible, this->CompactGradients, error))
    {
      const vdls::GradientAtlas& layout = this->GradientAtlas->GetLayout();
      s.Pages = this->GradientAtlas->GetPages();
      s.Atlas = this->GradientAtlas->GetAtlas();
      s.Occupancy = nullptr; // the pages say which bricks are empty
      s.AtlasValueScale = layout.ValueScale();
      s.AtlasPacked = layout.Format == vdls::GradientAtlas::Byte8;
      s.AtlasGrid[0] = static_cast<float>(layout.Grid[0]);
      s.AtlasGrid[1] = static_cast<float>(layout.Grid[1]);
      s.BrickSize = static_cast<float>(b);
      for (int a = 0; a < 3; ++a)
      {
        s.InvAtlasDims[a] = 1.0f / static_cast<float>(layout.Dims[a]);
        s.MaxIndex[a] = static_cast<float>(adims[a] - 1);
      }
    }
    else
    {
      vtkWarningMacro("Gradients computed on the fly: " << error << ".");
    }
  }
  // Each volume texture only while the passes read it.
  if (s.Atlas)
  {
    this->Volume->ReleaseTexture();
  }
  else
  {
    this->GradientAtlas->ReleaseGraphicsResources(context);
    if (!this->Volume->Update(context, input, scalars, error))
    {
      vtkErrorMacro("Cannot render: " << error << ".");
      return;
    }
  }
  s.Volume = this->Volume->GetTexture();
  s.ColorTable = this->ColorTable;
  s.GradientOpacityTable = this->GradientOpacityTable;
  const int filter = prop->GetInterpolationType() == VTK_LINEAR_INTERPOLATION
    ? vtkTextureObject::Linear
    : vtkTextureObject::Nearest;
  for (vtkTextureObject* t : { s.Volume, s.Atlas })
  {
    if (t)
    {
      t->SetMinificationFilter(filter);
      t->SetMagnificationFilter(filter);
    }
  }
  int dims[3];
  input->GetDimensions(dims);
  for (int a = 0; a < 3; ++a)
  {
    s.InvDims[a] = static_cast<float>(1.0 / dims[a]);
  }
  // Texture value -> data value -> table coordinate (the normalised value, as VTK).
  const double* vd = this->Volume->GetValueToData();
  const double v0 = vd[0] * valueScale[0], v1 = vd[1] * valueScale[0] + valueScale[1];
  const double lo = this->Table->GetRange()[0], hi = this->Table->GetRange()[1];
  s.ValueToData[0] = static_cast<float>(v0);
  s.ValueToData[1] = static_cast<float>(v1);
  s.ValueToTable[0] = static_cast<float>(v0 / (hi - lo));
  s.ValueToTable[1] = static_cast<float>((v1 - lo) / (hi - lo));
  const double* spacing = input->GetSpacing();
  const double meanSpacing =
    (std::abs(spacing[0]) + std::abs(spacing[1]) + std::abs(spacing[2])) / 3.0;
  // Gradient opacity is measured in the image's own physical space (VTK's convention).
  const glm::dmat3 physical(indexToPhysical);
  ToFloat3x3(glm::transpose(glm::inverse(physical)), s.GradientToPhysical);
  s.GradientRange[0] = static_cast<float>(meanSpacing / this->GradientTableRange);
  s.GradientRange[1] = 0.0f;
  ToFloat3x3(frame.GradientIndexToView, s.GradientToView);
  ToFloat3x3(frame.IndexToViewLinear, s.IndexToView);
  const glm::dvec4 origin = frame.WorldToView * frame.IndexToWorld * glm::dvec4(0, 0, 0, 1);
  for (int c = 0; c < 3; ++c)
  {
    s.IndexToViewOrigin[c] = static_cast<float>(origin[c]);
  }
  s.FinalColor[0] = this->FinalColorWindow != 0.0f ? this->FinalColorWindow : 1.0f;
  s.FinalColor[1] = this->FinalColorLevel;
  s.Ka = static_cast<float>(prop->GetAmbient(0));
  s.Kd = static_cast<float>(prop->GetDiffuse(0));
  s.Ks = static_cast<float>(prop->GetSpecular(0));
  s.SpecularPower = static_cast<float>(prop->GetSpecularPower(0));
  s.TwoSided = ren->GetTwoSidedLighting() ? 1 : 0;

  // Lights: headlights shine along each ray (their direction is the ray's, set per ray in
  // the shader, marked by a zero vector); other lights are directional, in view space.
  vtkCollectionSimpleIterator lit;
  ren->GetLights()->InitTraversal(lit);
  while (vtkLight* light = ren->GetLights()->GetNextLight(lit))
  {
    if (!light->GetSwitch() || s.NumberOfLights >= 6)
    {
      continue;
    }
    const int l = s.NumberOfLights++;
    glm::dvec3 dir(0.0);
    if (light->LightTypeIsHeadlight())
    {
      s.HeadlightMask |= 1 << l;
    }
    else
    {
      double p[3], f[3];
      light->GetTransformedPosition(p);
      light->GetTransformedFocalPoint(f);
      dir = glm::dmat3(worldToView) * glm::dvec3(p[0] - f[0], p[1] - f[1], p[2] - f[2]);
      dir = glm::length(dir) > 0 ? glm::normalize(dir) : glm::dvec3(0, 0, 1);
    }
    const double intensity = light->GetIntensity();
    const double* dc = light->GetDiffuseColor();
    const double* sc = light->GetSpecularColor();
    for (int c = 0; c < 3; ++c)
    {
      s.LightDirection[3 * l + c] = static_cast<float>(dir[c]);
      s.LightDiffuse[3 * l + c] = static_cast<float>(dc[c] * intensity);
      s.LightSpecular[3 * l + c] = static_cast<float>(sc[c] * intensity);
      s.Specular = s.Specular || (s.Ks > 0.0f && s.LightSpecular[3 * l + c] != 0.0f);
    }
  }
  if (blend == vtkVDLSLayerPass::ISOSURFACE)
  {
    vtkContourValues* iso = prop->GetIsoSurfaceValues();
    s.NumberOfIsoValues = std::min(8, iso->GetNumberOfContours());
    for (int i = 0; i < s.NumberOfIsoValues; ++i)
    {
      s.IsoValues[i] = static_cast<float>(iso->GetValue(i));
    }
  }
  if (blend == vtkVDLSLayerPass::AVERAGE)
  {
    s.AverageRange[0] = static_cast<float>(std::max(-1e30, this->AverageIPScalarRange[0]));
    s.AverageRange[1] = static_cast<float>(std::min(1e30, this->AverageIPScalarRange[1]));
  }
  if (!this->Layers->Prepare(context, width, height, s))
  {
    vtkErrorMacro("Cannot prepare the layer passes (shader compilation or float targets).");
    return;
  }
  this->Layers->Clear();
  const int lpp = this->LayersPerPass;
  const int total = static_cast<int>(layers);
  const int rw = rect[2] - rect[0], rh = rect[3] - rect[1];
  // Per-ray sample counts still to be evaluated; early ray termination zeroes them.
  std::vector<float> live = counts;
  auto buildNodes = [&]()
  {
    std::vector<vdls::QuadtreeNode> n;
    const float most = *std::max_element(live.begin(), live.end());
    if (most <= 0)
    {
      return n;
    }
    if (this->ScreenQuadtree)
    {
      n = vdls::BuildScreenQuadtree(live, rw, rh, { { rect[0], rect[1] } }, this->QuadtreeLeafSize,
        this->QuadtreeMergeThreshold);
      // Adaptive: a tree that saves under 30% of the fragment work costs more in
      // bookkeeping than it saves; draw the rectangle whole then.
      if (vdls::QuadtreeFragmentLayers(n) < 0.7 * double(rw) * rh * most)
      {
        return n;
      }
      n.clear();
    }
    n.push_back({ rect, static_cast<int>(most) });
    return n;
  };
  std::vector<vdls::QuadtreeNode> nodes = buildNodes();
  this->NumberOfQuadtreeNodesLastRender = static_cast<int>(nodes.size());
  std::vector<float> alpha;
  double scheduled = 0.0; // samples the drawn layers hold: the estimate without counting
  const int passes = (total + lpp - 1) / lpp;
  for (int p = 0; p < passes; ++p)
  {
    const int pass = s.BackToFront && blend == vtkVDLSLayerPass::COMPOSITE ? passes - 1 - p : p;
    const int first = pass * lpp;
    if (s.EarlyRayTermination && p > 0 && p % this->TerminationCheckInterval == 0)
    {
      // The rays' opacity so far: the shader stops rays at the threshold, and rays past it
      // leave the quadtree.
      this->Layers->ReadAlpha(rect.data(), alpha);
      this->Layers->SetOpacitySoFar(rect.data(), alpha);
      bool changed = false;
      for (size_t i = 0; i < live.size(); ++i)
      {
        if (live[i] > first && alpha[i] >= this->EarlyRayTerminationThreshold)
        {
          live[i] = 0.0f;
          changed = true;
        }
      }
      if (changed)
      {
        nodes = buildNodes();
      }
    }
    const std::vector<int> rects = vdls::ActiveRects(nodes, first);
    if (rects.empty())
    {
      break;
    }
    for (size_t r = 0; r < rects.size(); r += 4)
    {
      this->NumberOfRayFragmentsLastRender +=
        static_cast<double>(rects[r + 2] - rects[r]) * (rects[r + 3] - rects[r + 1]);
    }
    for (float c : live)
    {
      scheduled += std::min<double>(lpp, std::max<double>(0.0, c - first));
    }
    this->Layers->DrawLayers(first, lpp, rects.data(), static_cast<int>(rects.size() / 4),
      this->RaySetup->GetEntryTexture(), this->RaySetup->GetDeltaTexture());
    ++this->NumberOfPassesLastRender;
  }
  // Exact when the context can count per ray (OpenGL 4.0); else the samples scheduled,
  // an upper bound when rays stop inside their segments.
  const double counted = this->Layers->CountEvaluatedSamples(rect.data());
  this->NumberOfSamplesLastRender = counted >= 0.0 ? counted : scheduled;
  this->Layers->Resolve(viewport, this->RaySetup);
  glFinish();
  this->TimeToDraw =
    std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void vtkVDLSVolumeMapper::ReleaseGraphicsResources(vtkWindow* window)
{
  this->Volume->ReleaseGraphicsResources(window);
  this->GradientAtlas->ReleaseGraphicsResources(window);
  this->RaySetup->ReleaseGraphicsResources(window);
  this->Layers->ReleaseGraphicsResources(window);
  for (auto* t : { &this->ColorTable, &this->GradientOpacityTable, &this->Depth, &this->Occupancy })
  {
    if (*t)
    {
      (*t)->ReleaseGraphicsResources(window);
    }
    *t = nullptr;
  }
  this->TableBuildTime = 0;
  this->Superclass::ReleaseGraphicsResources(window);
}

void vtkVDLSVolumeMapper::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "SampleDistance: " << this->SampleDistance << "\n";
  os << indent << "AutoAdjustSampleDistances: " << this->AutoAdjustSampleDistances << "\n";
  os << indent << "LockSampleDistanceToInputSpacing: " << this->LockSampleDistanceToInputSpacing
     << "\n";
  os << indent << "UseJittering: " << this->UseJittering << "\n";
  os << indent << "FinalColorWindow: " << this->FinalColorWindow << "\n";
  os << indent << "FinalColorLevel: " << this->FinalColorLevel << "\n";
  os << indent << "ImageSampleDistance: " << this->ImageSampleDistance << "\n";
  os << indent << "LayersPerPass: " << this->LayersPerPass << "\n";
  os << indent << "TraversalOrder: "
     << (this->TraversalOrder == BACK_TO_FRONT ? "BackToFront" : "FrontToBack") << "\n";
  os << indent << "PlainMean: " << this->PlainMean << "\n";
  os << indent << "HalfFloatAccumulation: " << this->HalfFloatAccumulation << "\n";
  os << indent << "VTKCompatibleIntegerScaling: " << this->VTKCompatibleIntegerScaling << "\n";
  os << indent << "SpaceLeaping: " << this->SpaceLeaping << "\n";
  os << indent << "SpaceLeapingBoxBudget: " << this->SpaceLeapingBoxBudget << "\n";
  os << indent << "BrickSkipping: " << this->BrickSkipping << "\n";
  os << indent << "BrickSize: " << this->BrickSize << "\n";
  os << indent << "EarlyRayTermination: " << this->EarlyRayTermination << "\n";
  os << indent << "EarlyRayTerminationThreshold: " << this->EarlyRayTerminationThreshold << "\n";
  os << indent << "TerminationCheckInterval: " << this->TerminationCheckInterval << "\n";
  os << indent << "ScreenQuadtree: " << this->ScreenQuadtree << "\n";
  os << indent << "QuadtreeLeafSize: " << this->QuadtreeLeafSize << "\n";
  os << indent << "QuadtreeMergeThreshold: " << this->QuadtreeMergeThreshold << "\n";
  os << indent << "NumberOfSamplesLastRender: " << this->NumberOfSamplesLastRender << "\n";
  os << indent << "NumberOfPassesLastRender: " << this->NumberOfPassesLastRender << "\n";
  os << indent << "NumberOfLayersLastRender: " << this->NumberOfLayersLastRender << "\n";
  os << indent << "TimeToDraw: " << this->TimeToDraw << "\n";
}
