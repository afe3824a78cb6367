// SPDX-License-Identifier: BSD-3-Clause
#include "vtkVDLSVolumeMapper.h"

#include "vdlsBrickMap.h"
#include "vdlsFloatTexture.h"
#include "vdlsHomoRegions.h"
#include "vdlsRayFrame.h"
#include "vdlsReduction.h"
#include "vdlsScreenQuadtree.h"
#include "vdlsUnhonouredSettings.h"
#include "vdlsVTKCompat.h"
#include "vdlsVolumeClip.h"
#include "vtkVDLSGradientAtlasTexture.h"
#include "vtkVDLSImageTarget.h"
#include "vtkVDLSLayerPass.h"
#include "vtkVDLSObjectFactory.h"
#include "vtkVDLSPeelPass.h"
#include "vtkVDLSPeelingFallback.h"
#include "vtkVDLSRaySetupPass.h"
#include "vtkVDLSTransferFunctionTable.h"
#include "vtkVDLSVolumeTexture.h"

#include "vtkCamera.h"
#include "vtkColorTransferFunction.h"
#include "vtkCommand.h"
#include "vtkContourValues.h"
#include "vtkDataArray.h"
#include "vtkDataObject.h"
#include "vtkHardwareSelector.h"
#include "vtkHomoRegionFilter.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationObjectBaseVectorKey.h"
#include "vtkLight.h"
#include "vtkLightCollection.h"
#include "vtkMath.h"
#include "vtkMatrix3x3.h"
#include "vtkMatrix4x4.h"
#include "vtkMultiVolume.h"
#include "vtkObjectFactory.h"
#include "vtkOpenGLRenderPass.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkOpenGLState.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPlane.h"
#include "vtkPlaneCollection.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"
#include "vtkPropCollection.h"
#include "vtkRenderer.h"
#include "vtkTextureObject.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"
#include "vtkWeakPointer.h"
#include "vtk_glew.h"

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <cfloat>
#include <chrono>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

vtkStandardNewMacro(vtkVDLSVolumeMapper);

// An error of the render path, once until the input, the mapper or the volume changes (a
// scene that cannot be drawn is drawn at every frame of an interaction).
#define vdlsErrorOnce(x)                                                                           \
  do                                                                                               \
  {                                                                                                \
    std::ostringstream vdlsMessage;                                                                \
    vdlsMessage << x;                                                                              \
    this->ErrorOnce(vdlsMessage.str());                                                            \
  } while (false)

namespace
{
// Limits of one frame's shader arrays (uniforms). Clipping planes: well inside OpenGL 3.2's
// guaranteed 1024 fragment uniform components (VTK's own mapper takes 8). Lights: as many
// as the context's fragment uniforms hold (VTK's mapper has no limit of its own), each
// light taking at most 32 components, with 256 for the other uniforms.
constexpr int MaximumClippingPlanes = 128;
int MaximumLights()
{
  GLint components = 1024;
  glGetIntegerv(GL_MAX_FRAGMENT_UNIFORM_COMPONENTS, &components);
  return std::max(1, (static_cast<int>(components) - 256) / 32);
}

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
    case vtkVolumeMapper::SLICE_BLEND:
      return vtkVDLSLayerPass::SLICE;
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

struct vtkVDLSVolumeMapper::Frame
{
  vtkImageData* Input = nullptr;
  vtkDataArray* Scalars = nullptr;
  vtkOpenGLRenderWindow* Context = nullptr;
  vtkVolumeProperty* Property = nullptr;
  int Blend = vtkVDLSLayerPass::COMPOSITE;
  int Viewport[4] = { 0, 0, 0, 0 };
  int Extent[6] = { 0, 0, 0, 0, 0, 0 };
  int Dims[3] = { 0, 0, 0 };
  glm::dmat4 VolumeMatrix{ 1.0 };
  glm::dmat4 IndexToPhysical{ 1.0 }; ///< the image's own index -> physical (no extent shift)
  glm::dmat4 IndexToWorld{ 1.0 };    ///< index space (extent start at 0) -> world
  glm::dmat4 WorldToView{ 1.0 };
  glm::dmat4 ViewToClip{ 1.0 };
  vdls::Box Box{ { 0, 0, 0, 0, 0, 0 } };
  vdls::RayFrame Rays;
  double SampleDistance = 1.0;
  double ValueScale[2] = { 1.0, 0.0 }; ///< VTK's integer normalisation, when asked
  int Width = 1;
  int Height = 1;
  std::array<int, 4> Rect{ { 0, 0, 0, 0 } };
  int MaxSamples = 1;
  vdls::VolumeClip Clip;
  std::vector<vdls::Box> Hull;
  bool EyeInside = false;
  std::vector<float> Counts; ///< per ray of Rect, row by row
  int Layers = 0;
  vtkVDLSLayerPass::Settings Settings;
  bool CellData = false; ///< the scalars are cell data: one value per cell, at its centre
  double FullImageSampleDistance = 1.0;        ///< ImageSampleDistance (1 if not positive)
  vdls::Reduction Reduction;                   ///< this frame's interactive reduction
  int PeelStage = 0;                           ///< vtkVDLSPeelPass::Stage, inside depth peeling
  vtkOpenGLRenderPass* PeelingPass = nullptr;  ///< the dual depth peeling pass
  vtkVDLSImageTarget* ResolveTarget = nullptr; ///< resolve here instead of the framebuffer
};


vtkVDLSVolumeMapper::vtkVDLSVolumeMapper()
  : Volume(vtkSmartPointer<vtkVDLSVolumeTexture>::New())
  , RaySetup(vtkSmartPointer<vtkVDLSRaySetupPass>::New())
  , Layers(vtkSmartPointer<vtkVDLSLayerPass>::New())
  , PeelingFallback(vtkSmartPointer<vtkVDLSPeelingFallback>::New())
  , ImageTarget(vtkSmartPointer<vtkVDLSImageTarget>::New())
  , Peel(vtkSmartPointer<vtkVDLSPeelPass>::New())
  , Timing(new vdls::ReductionModel)
  , Table(vtkSmartPointer<vtkVDLSTransferFunctionTable>::New())
  , GradientAtlas(vtkSmartPointer<vtkVDLSGradientAtlasTexture>::New())
{
  // UpdateShaderEvent comes from the mapper, as from VTK's, with the layer-pass program.
  this->Layers->AddObserver(
    vtkCommand::UpdateShaderEvent, this, &vtkVDLSVolumeMapper::ForwardShaderEvent);
}

vtkVDLSVolumeMapper::~vtkVDLSVolumeMapper() = default;

void vtkVDLSVolumeMapper::ForwardShaderEvent(vtkObject*, unsigned long event, void* program)
{
  this->InvokeEvent(event, program);
}

void vtkVDLSVolumeMapper::OverrideGPUVolumeRayCastMapper(bool on)
{
  if (on)
  {
    vtkVDLSObjectFactory::Install();
  }
  else
  {
    vtkVDLSObjectFactory::Uninstall();
  }
}

bool vtkVDLSVolumeMapper::GetGPUVolumeRayCastMapperOverridden()
{
  return vtkVDLSObjectFactory::IsInstalled();
}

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

vtkDataArray* vtkVDLSVolumeMapper::ValidateScalars(vtkImageData* input, bool& cells)
{
  cells = false;
  if (!input)
  {
    vdlsErrorOnce("No input, or the input is not vtkImageData.");
    return nullptr;
  }
  int dims[3];
  input->GetDimensions(dims);
  if (dims[0] < 1 || dims[1] < 1 || dims[2] < 1 || input->GetNumberOfPoints() < 1)
  {
    vdlsErrorOnce("The input image is empty.");
    return nullptr;
  }
  // The extent's number of points in double: vtkIdType's product wraps for absurd extents
  // (a damaged header), and a wrapped count could match a small array; 2^46 points at most.
  const int* extent = input->GetExtent();
  const double points = static_cast<double>(dims[0]) * dims[1] * dims[2];
  if (points != static_cast<double>(input->GetNumberOfPoints()) || points > 70368744177664.0)
  {
    vdlsErrorOnce("The input extent ("
      << extent[0] << " " << extent[1] << " " << extent[2] << " " << extent[3] << " " << extent[4]
      << " " << extent[5] << ") declares " << points << " points, more than an image can hold.");
    return nullptr;
  }
  if (input->GetNumberOfPoints() < 2)
  {
    vdlsErrorOnce("The input image has a single voxel: there is no volume to render.");
    return nullptr;
  }
  int cellFlag = 0;
  vtkDataArray* scalars = vtkAbstractMapper::GetScalars(
    input, this->ScalarMode, this->ArrayAccessMode, this->ArrayId, this->ArrayName, cellFlag);
  if (!scalars)
  {
    vdlsErrorOnce("The input has no point scalars to render.");
    return nullptr;
  }
  if (cellFlag == 2)
  {
    vdlsErrorOnce("Field data scalars are not supported (ScalarMode); point scalars are.");
    return nullptr;
  }
  cells = cellFlag == 1;
  if (scalars->GetNumberOfComponents() != 1)
  {
    vdlsErrorOnce("Scalars with " << scalars->GetNumberOfComponents()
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
      vdlsErrorOnce("Unsupported scalar type " << scalars->GetDataTypeAsString() << ".");
      return nullptr;
  }
  const vtkIdType expected = cells ? input->GetNumberOfCells() : input->GetNumberOfPoints();
  if (scalars->GetNumberOfTuples() != expected)
  {
    vdlsErrorOnce("The scalars do not match the image's "
      << (cells ? "cells" : "points") << ": " << scalars->GetNumberOfTuples() << " tuples for the "
      << expected << (cells ? " cells" : " points") << " of the extent (" << extent[0] << " "
      << extent[1] << " " << extent[2] << " " << extent[3] << " " << extent[4] << " " << extent[5]
      << ").");
    return nullptr;
  }
  if (!scalars->HasStandardMemoryLayout() ||
    scalars->GetNumberOfValues() != scalars->GetNumberOfTuples() ||
    scalars->GetDataTypeSize() < 1 || scalars->GetDataTypeSize() > 8 || !scalars->GetVoidPointer(0))
  {
    vdlsErrorOnce("The scalars do not match the image's points: the array "
      << (scalars->GetName() ? scalars->GetName() : "(unnamed)") << " of "
      << scalars->GetDataTypeAsString() << " does not hold one contiguous value per "
      << (cells ? "cell" : "point") << " (a layout the mapper cannot read).");
    return nullptr;
  }
  return scalars;
}

void vtkVDLSVolumeMapper::ErrorOnce(const std::string& message)
{
  if (this->ErrorsGiven.insert(message).second)
  {
    vtkErrorMacro(<< message);
  }
}

void vtkVDLSVolumeMapper::WarnOnce(const std::string& setting, const std::string& message)
{
  if (this->Warned.insert(setting).second)
  {
    vtkWarningMacro(<< message);
  }
}

bool vtkVDLSVolumeMapper::CheckSettings(vtkRenderer* ren, vtkVolume* vol, Frame& f)
{
  // Errors: drawing anyway would show a different thing than asked for.
  if (this->GetInputCount() > 1 || vtkMultiVolume::SafeDownCast(vol))
  {
    vdlsErrorOnce("Several inputs (vtkMultiVolume) are not supported; nothing is drawn.");
    return false;
  }
  vtkHardwareSelector* selector = ren->GetSelector();
  if (selector && selector->GetFieldAssociation() != vtkDataObject::FIELD_ASSOCIATION_CELLS)
  {
    // VTK's mapper picks volumes by cells only (and draws its colours into point passes).
    this->WarnOnce("HardwareSelection/points",
      "Hardware selection of points: a volume is selected by its cells only (as with VTK's "
      "mapper); it is left out of point selections.");
    return false;
  }
  vtkInformation* keys = vol->GetPropertyKeys();
  if (keys && keys->Has(vtkOpenGLRenderPass::RenderPasses()) &&
    !this->PeelingFallback->InLateDraw())
  {
    // VTK's dual depth peeling draws the volume inside its peeling loop (the only render
    // pass that attaches itself to volumes). Composite and iso-surface take part in it, as
    // VTK's mapper does (vtkVDLSPeelPass); the other blend modes cannot be split into
    // depth intervals, nor selection passes and RenderToImage: drawn after the translucent
    // geometry instead.
    const int blend = ToLayerBlend(this->BlendMode);
    if ((blend == vtkVDLSLayerPass::COMPOSITE || blend == vtkVDLSLayerPass::ISOSURFACE) &&
      !this->RenderToImage && !ren->GetSelector())
    {
      vtkInformationObjectBaseVectorKey* passes = vtkOpenGLRenderPass::RenderPasses();
      for (int i = 0; i < passes->Length(keys); ++i)
      {
        auto* pass = vtkOpenGLRenderPass::SafeDownCast(passes->Get(keys, i));
        const int stage = vtkVDLSPeelPass::FindStage(pass, this, vol);
        if (stage != vtkVDLSPeelPass::NONE)
        {
          f.PeelingPass = pass;
          f.PeelStage = stage;
          break;
        }
      }
      if (f.PeelStage != vtkVDLSPeelPass::NONE)
      {
        for (const vdls::UnhonouredSetting& u : vdls::FindUnhonouredSettings(this, ren, vol))
        {
          this->WarnOnce(u.Setting, u.Message);
        }
        return true;
      }
    }
    this->WarnOnce("UseDepthPeelingForVolumes",
      "UseDepthPeelingForVolumes: this volume cannot take part in VTK's dual depth peeling "
      "(only composite and iso-surface blending do, outside selection and RenderToImage); "
      "it is drawn after the translucent geometry (as with the renderer's "
      "UseDepthPeelingForVolumes off), so translucent surfaces in front of it or inside it "
      "show behind it.");
    vtkWeakPointer<vtkRenderer> r = ren;
    vtkWeakPointer<vtkVolume> v = vol;
    this->PeelingFallback->Attach(ren,
      [this, r, v]()
      {
        if (r && v)
        {
          this->Render(r, v);
        }
      });
    return false;
  }
  // Warnings: what is drawn instead is said, once per setting.
  for (const vdls::UnhonouredSetting& u : vdls::FindUnhonouredSettings(this, ren, vol))
  {
    this->WarnOnce(u.Setting, u.Message);
  }
  return true;
}

int vtkVDLSVolumeMapper::IsRenderSupported(
  vtkRenderWindow* window, vtkVolumeProperty* vtkNotUsed(property))
{
  auto* context = vtkOpenGLRenderWindow::SafeDownCast(window);
  if (!context)
  {
    return 0;
  }
  // The Debian VTK builds are core-profile only (OpenGL 3.2 or later): float targets and
  // 3D textures are then guaranteed.
  context->MakeCurrent();
  int major = 0, minor = 0;
  context->GetOpenGLVersion(major, minor);
  return major > 3 || (major == 3 && minor >= 2) ? 1 : 0;
}

void vtkVDLSVolumeMapper::GetReductionRatio(double ratio[3])
{
  ratio[0] = ratio[1] = ratio[2] = 1.0;
}

void vtkVDLSVolumeMapper::GetDepthImage(vtkImageData* output)
{
  this->ImageTarget->GetDepthImage(output);
}

void vtkVDLSVolumeMapper::GetColorImage(vtkImageData* output)
{
  this->ImageTarget->GetColorImage(output);
}

vtkColorTransferFunction* vtkVDLSVolumeMapper::GrayToColor(vtkPiecewiseFunction* gray)
{
  if (!this->GrayColor)
  {
    this->GrayColor = vtkSmartPointer<vtkColorTransferFunction>::New();
  }
  if (gray != this->GrayBuiltFrom || gray->GetMTime() > this->GrayBuiltTime)
  {
    this->GrayBuiltFrom = gray;
    this->GrayBuiltTime = gray->GetMTime();
    // The same nodes (value, midpoint, sharpness), grey; both classes interpolate nodes
    // alike.
    this->GrayColor->RemoveAllPoints();
    this->GrayColor->SetClamping(gray->GetClamping());
    double node[4];
    for (int i = 0; i < gray->GetSize(); ++i)
    {
      gray->GetNodeValue(i, node);
      this->GrayColor->AddRGBPoint(node[0], node[1], node[1], node[1], node[2], node[3]);
    }
  }
  return this->GrayColor;
}

bool vtkVDLSVolumeMapper::UpdateTables(
  vtkOpenGLRenderWindow* context, vtkVolume* vol, double sampleDistance)
{
  vtkVolumeProperty* prop = vol->GetProperty();
  // A gray transfer function is drawn grey (vtkGPUVolumeRayCastMapper draws its default RGB
  // ramp instead); an unset colour is VTK's default ramp either way.
  vtkColorTransferFunction* color = prop->GetColorChannels(0) == 1
    ? this->GrayToColor(prop->GetGrayTransferFunction(0))
    : prop->GetRGBTransferFunction(0);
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
  TableKey key;
  key.SampleDistance = sampleDistance;
  key.BlendMode = this->BlendMode;
  key.Range[0] = lo;
  key.Range[1] = hi;
  key.Interpolation = prop->GetInterpolationType();
  key.GradientOpacity = gradientOpacity;
  key.RangeTypes = (this->ColorRangeType == NATIVE ? 1 : 0) +
    (this->ScalarOpacityRangeType == NATIVE ? 2 : 0) +
    (this->GradientOpacityRangeType == NATIVE ? 4 : 0);
  if (this->ColorTable && this->ColorTable->GetContext() == context &&
    mtime <= this->TableBuildTime && key == this->TablesBuiltFor)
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
  this->Table->SetNativeColorRange(this->ColorRangeType == NATIVE);
  this->Table->SetNativeOpacityRange(this->ScalarOpacityRangeType == NATIVE);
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
    // VTK's gradient opacity table spans [0, a quarter of the scalar range] (SCALAR), or
    // the function's own range (NATIVE).
    this->GradientTableRange[0] = 0.0;
    this->GradientTableRange[1] = 0.25 * (hi - lo);
    if (this->GradientOpacityRangeType == NATIVE && gradient->GetSize() > 0)
    {
      gradient->GetRange(this->GradientTableRange);
      if (!(this->GradientTableRange[1] > this->GradientTableRange[0]))
      {
        this->GradientTableRange[1] = this->GradientTableRange[0] + 1e-6;
      }
    }
    const double* gr = this->GradientTableRange;
    std::vector<float> go(4 * 1024, 1.0f);
    for (int e = 0; e < 1024; ++e)
    {
      go[4 * e] =
        static_cast<float>(vdls::PiecewiseValue(gradient, gr[0] + (gr[1] - gr[0]) * e / 1023.0));
    }
    UploadTable(this->GradientOpacityTable, context, go, linear, 0);
  }
  else if (this->GradientOpacityTable)
  {
    this->GradientOpacityTable->ReleaseGraphicsResources(context);
    this->GradientOpacityTable = nullptr;
  }
  this->TableBuildTime = mtime;
  this->TablesBuiltFor = key;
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
    vdlsErrorOnce("Space leaping: the homo-region pass failed.");
    return false;
  }
  if (this->Regions->GetOutput()->GetMTime() != before)
  {
    ++this->NumberOfRegionScans;
  }
  vtkPiecewiseFunction* opacity = vol->GetProperty()->GetScalarOpacity(0);
  const vtkMTimeType mtime =
    std::max(this->Regions->GetOutput()->GetMTime(), opacity ? opacity->GetMTime() : 0);
  BoxesKey key;
  key.Budget = this->SpaceLeapingBoxBudget;
  key.ValueScale[0] = valueScale[0];
  key.ValueScale[1] = valueScale[1];
  key.NativeOpacity = this->ScalarOpacityRangeType == NATIVE;
  if (mtime <= this->BoxesTime && key == this->VisibleBoxesKey)
  {
    return true;
  }
  // Visibility as the shader classifies: the data value through the same scaling, and
  // within the function's own range for the NATIVE range type (as the table reads it).
  double range[2] = { -VTK_DOUBLE_MAX, VTK_DOUBLE_MAX };
  if (opacity && key.NativeOpacity && opacity->GetSize() > 0)
  {
    opacity->GetRange(range);
  }
  const std::vector<std::uint8_t> visible = vdls::ComputeVisibleRegions(*regions,
    [&](double v)
    {
      const double x = std::min(range[1], std::max(range[0], v * valueScale[0] + valueScale[1]));
      return opacity ? vdls::PiecewiseValue(opacity, x) : 1.0;
    });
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
  this->VisibleBoxesKey = key;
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
    this->OccupancyBuiltFor = OccupancyKey();
  }
  OccupancyKey key;
  key.TableBuild = this->NumberOfTableBuilds;
  key.BrickSize = this->BrickSize;
  if (this->Occupancy && this->Occupancy->GetContext() == context && key == this->OccupancyBuiltFor)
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
  this->OccupancyBuiltFor = key;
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
      this->WarnOnce("MultiSamples",
        "This multisampled window's depth cannot be read: opaque geometry does not stop the "
        "rays; set MultiSamples to 0 for exact occlusion.");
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


bool vtkVDLSVolumeMapper::TableKey::operator==(const TableKey& o) const
{
  return SampleDistance == o.SampleDistance && BlendMode == o.BlendMode && Range[0] == o.Range[0] &&
    Range[1] == o.Range[1] && Interpolation == o.Interpolation &&
    GradientOpacity == o.GradientOpacity && RangeTypes == o.RangeTypes;
}

bool vtkVDLSVolumeMapper::BoxesKey::operator==(const BoxesKey& o) const
{
  return Budget == o.Budget && ValueScale[0] == o.ValueScale[0] &&
    ValueScale[1] == o.ValueScale[1] && NativeOpacity == o.NativeOpacity;
}

bool vtkVDLSVolumeMapper::OccupancyKey::operator==(const OccupancyKey& o) const
{
  return TableBuild == o.TableBuild && BrickSize == o.BrickSize;
}

void vtkVDLSVolumeMapper::Render(vtkRenderer* ren, vtkVolume* vol)
{
  this->InvokeEvent(vtkCommand::VolumeMapperRenderStartEvent, nullptr);
  const auto start = std::chrono::steady_clock::now();
  this->NumberOfSamplesLastRender = 0;
  this->NumberOfPassesLastRender = 0;
  this->NumberOfLayersLastRender = 0;
  this->NumberOfProxyBoxesLastRender = 0;
  this->NumberOfRayFragmentsLastRender = 0;
  this->NumberOfQuadtreeNodesLastRender = 0;
  this->TimeToDraw = 0;

  // VTK's order of a GPU render: input and settings, sample distance and tables, the cuts
  // (clipping planes, cropping), space leaping, the rays, the accelerations, shading, the
  // layer passes.
  // Errors are repeated once something changed.
  vtkDataObject* input =
    this->GetNumberOfInputConnections(0) > 0 ? this->GetInputDataObject(0, 0) : nullptr;
  const std::array<vtkMTimeType, 4> errorKey{ { input ? input->GetMTime() : 0, this->GetMTime(),
    vol ? vol->GetMTime() : 0, vol && vol->GetProperty() ? vol->GetProperty()->GetMTime() : 0 } };
  if (errorKey != this->ErrorKey)
  {
    this->ErrorsGiven.clear();
    this->ErrorKey = errorKey;
  }
  vtkHardwareSelector* selector = ren ? ren->GetSelector() : nullptr;
  if (selector)
  {
    selector->BeginRenderProp();
  }
  Frame f;
  if (this->SetUpFrame(ren, vol, f) && this->SetUpClipping(f) && this->SetUpHull(vol, f))
  {
    if (f.PeelStage != vtkVDLSPeelPass::NONE)
    {
      this->DrawPeelStage(ren, vol, f);
    }
    else if (this->SetUpRays(ren, f) && this->SetUpAccelerations(f))
    {
      this->SetUpShading(ren, f);
      this->SetUpOutput(selector, f);
      this->DrawLayerPasses(f);
    }
  }
  if (selector)
  {
    if (selector->GetCurrentPass() >= vtkHardwareSelector::POINT_ID_LOW24 && f.Input)
    {
      // The most ids this volume can give (as VTK: its number of points, a bound on cells).
      selector->UpdateMaximumPointId(f.Input->GetNumberOfPoints());
      selector->UpdateMaximumCellId(f.Input->GetNumberOfPoints());
    }
    selector->EndRenderProp();
  }
  this->TimeToDraw =
    std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // As VTK's mapper: the times of the last interactive and still frames.
  (vol && vol->GetAllocatedRenderTime() < 1.0 ? this->SmallTimeToDraw : this->BigTimeToDraw) =
    this->TimeToDraw;
  if (f.Layers > 0 && f.PeelStage == 0 && !selector)
  {
    // What this frame cost, for the next frame's choice (drawn frames only).
    this->Timing->Update(this->TimeToDraw, f.Reduction, f.FullImageSampleDistance);
  }
  this->InvokeEvent(vtkCommand::VolumeMapperRenderEndEvent, nullptr);
}

double vtkVDLSVolumeMapper::ComputeSampleDistance(vtkImageData* input, vtkVolume* vol)
{
  double d = this->SampleDistance;
  int extent[6];
  input->GetExtent(extent);
  if (!this->AutoAdjustSampleDistances && this->LockSampleDistanceToInputSpacing)
  {
    double spacing[3];
    input->GetSpacing(spacing);
    d = this->SpacingAdjustedSampleDistance(spacing, extent);
  }
  else if (this->AutoAdjustSampleDistances)
  {
    // As VTK: the smallest world spacing of the volume.
    const glm::dmat4 volumeMatrix = vdls::FromRowMajor(&vol->GetMatrix()->Element[0][0]);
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
    vdlsErrorOnce("The sample distance " << d << " is not positive and finite.");
    return 0.0;
  }
  return d;
}

bool vtkVDLSVolumeMapper::SetUpFrame(vtkRenderer* ren, vtkVolume* vol, Frame& f)
{
  if (!ren || !vol)
  {
    vdlsErrorOnce("Render needs a renderer and a volume.");
    return false;
  }
  if (this->GetNumberOfInputConnections(0) > 0)
  {
    this->GetInputAlgorithm(0, 0)->Update();
  }
  f.Input = vtkImageData::SafeDownCast(this->GetInput());
  f.Scalars = this->ValidateScalars(f.Input, f.CellData);
  if (!f.Scalars)
  {
    return false;
  }
  f.Blend = ToLayerBlend(this->BlendMode);
  if (f.Blend < 0)
  {
    vdlsErrorOnce("Blend mode " << this->BlendMode << " is not a blend mode; nothing is drawn.");
    return false;
  }
  if (f.Blend == vtkVDLSLayerPass::SLICE &&
    !vtkPlane::SafeDownCast(vol->GetProperty() ? vol->GetProperty()->GetSliceFunction() : nullptr))
  {
    vdlsErrorOnce("The slice blend mode needs a vtkPlane as the volume property's "
                  "SliceFunction (as VTK's mapper); nothing is drawn.");
    return false;
  }
  f.Context = vtkOpenGLRenderWindow::SafeDownCast(ren->GetRenderWindow());
  if (!f.Context || !vol->GetProperty())
  {
    vdlsErrorOnce("vtkVDLSVolumeMapper needs an OpenGL render window and a volume property.");
    return false;
  }
  f.Property = vol->GetProperty();
  if (!this->CheckSettings(ren, vol, f))
  {
    return false;
  }
  int* vp = f.Viewport;
  ren->GetTiledSizeAndOrigin(&vp[2], &vp[3], &vp[0], &vp[1]);
  if (vp[2] < 1 || vp[3] < 1)
  {
    return false;
  }
  std::string error;
  // The value mapping and range now; the texture itself once it is known to be read.
  if (!this->Volume->Update(f.Context, f.Input, f.Scalars, error, false, f.CellData))
  {
    vdlsErrorOnce("Cannot render: " << error << ".");
    return false;
  }

  // Geometry, in double: index space (voxel (0,0,0) of the extent at 0) -> world -> clip.
  f.Input->GetExtent(f.Extent);
  f.Input->GetDimensions(f.Dims);
  const int* e = f.Extent;
  const int zeroExtent[6] = { 0, e[1] - e[0], 0, e[3] - e[2], 0, e[5] - e[4] };
  f.VolumeMatrix = vdls::FromRowMajor(&vol->GetMatrix()->Element[0][0]);
  f.IndexToPhysical = vdls::FromRowMajor(&f.Input->GetIndexToPhysicalMatrix()->Element[0][0]);
  f.IndexToWorld = f.VolumeMatrix * f.IndexToPhysical *
    glm::translate(glm::dmat4(1.0), glm::dvec3(e[0], e[2], e[4]));
  vtkCamera* camera = ren->GetActiveCamera();
  const double aspect = ren->GetTiledAspectRatio();
  f.WorldToView = vdls::FromRowMajor(&camera->GetModelViewTransformMatrix()->Element[0][0]);
  f.ViewToClip =
    vdls::FromRowMajor(&camera->GetProjectionTransformMatrix(aspect, -1, 1)->Element[0][0]);
  f.Box = vdls::PaddedIndexBox(zeroExtent);
  if (!f.Rays.Set(f.IndexToWorld, f.WorldToView, f.ViewToClip, f.Box))
  {
    vdlsErrorOnce("The volume's index-to-world matrix is singular (zero spacing?).");
    return false;
  }

  f.SampleDistance = this->ComputeSampleDistance(f.Input, vol);
  if (!(f.SampleDistance > 0.0))
  {
    return false;
  }
  // Interaction: the renderer's time budget for the volume decides how coarse this frame is.
  const double isd = this->ImageSampleDistance > 0.0f ? this->ImageSampleDistance : 1.0;
  f.FullImageSampleDistance = isd;
  vdls::Reduction& reduction = f.Reduction;
  reduction.ImageSampleDistance = isd;
  if (this->AutoAdjustSampleDistances && f.PeelStage == 0)
  {
    reduction = vdls::ChooseReduction(*this->Timing, vol->GetAllocatedRenderTime(), isd,
      this->MinimumImageSampleDistance, this->MaximumImageSampleDistance);
  }
  this->ImageSampleDistanceLastRender = reduction.ImageSampleDistance;
  f.SampleDistance *= reduction.SampleDistanceFactor;
  this->SampleDistanceLastRender = f.SampleDistance;
  if (!this->UpdateTables(f.Context, vol, f.SampleDistance))
  {
    return false;
  }

  f.Width = std::max(1, static_cast<int>(vp[2] / reduction.ImageSampleDistance + 0.5));
  f.Height = std::max(1, static_cast<int>(vp[3] / reduction.ImageSampleDistance + 0.5));
  f.Rect = f.Rays.ProjectBox(f.Box, f.Width, f.Height);
  if (f.Rect[2] <= f.Rect[0] || f.Rect[3] <= f.Rect[1])
  {
    return false; // off screen
  }
  f.MaxSamples = f.Rays.MaximumSamples(f.Box, f.SampleDistance, 1 << 22);

  // Value scaling of the classification (VTK's integer normalisation when asked).
  const int type = f.Scalars->GetDataType();
  if (this->VTKCompatibleIntegerScaling)
  {
    if (type == VTK_UNSIGNED_CHAR || (type == VTK_CHAR && !VTK_TYPE_CHAR_IS_SIGNED))
    {
      f.ValueScale[0] = 256.0 / 255.0;
    }
    else if (type == VTK_SIGNED_CHAR || type == VTK_CHAR)
    {
      f.ValueScale[0] = 128.0 / 127.0;
    }
    else if (type == VTK_UNSIGNED_SHORT)
    {
      f.ValueScale[0] = 65536.0 / 65535.0;
    }
    else if (type == VTK_SHORT)
    {
      f.ValueScale[0] = 32768.0 / 32767.0;
    }
  }
  return true;
}

bool vtkVDLSVolumeMapper::SetUpClipping(Frame& f)
{
  f.Clip = vdls::VolumeClip();
  if (this->ClippingPlanes)
  {
    std::vector<vdls::WorldPlane> planes;
    vtkCollectionSimpleIterator it;
    this->ClippingPlanes->InitTraversal(it);
    while (vtkPlane* plane = this->ClippingPlanes->GetNextPlane(it))
    {
      vdls::WorldPlane w;
      plane->GetOrigin(&w.Origin[0]);
      plane->GetNormal(&w.Normal[0]);
      planes.push_back(w);
    }
    if (static_cast<int>(planes.size()) > MaximumClippingPlanes)
    {
      vdlsErrorOnce("ClippingPlanes: " << planes.size() << " planes; at most "
                                       << MaximumClippingPlanes
                                       << " are supported. Nothing is drawn.");
      return false;
    }
    f.Clip.AddWorldPlanes(planes, f.IndexToWorld);
    if (f.Clip.DegeneratePlanes > 0)
    {
      this->WarnOnce("ClippingPlanes/zero normal",
        "ClippingPlanes: a plane with a zero (or non-finite) normal or origin clips nothing; "
        "it is left out.");
    }
  }
  if (this->Cropping)
  {
    const glm::dmat4 dataToIndex = glm::inverse(f.IndexToPhysical *
      glm::translate(glm::dmat4(1.0), glm::dvec3(f.Extent[0], f.Extent[2], f.Extent[4])));
    f.Clip.AddCropping(
      this->CroppingRegionPlanes, f.Input->GetBounds(), dataToIndex, this->CroppingRegionFlags);
  }
  if (f.Clip.Empty)
  {
    return false; // as VTK: invalid cropping planes, or no region kept, draw nothing
  }
  this->RaySetup->SetClipPlanes(f.Clip.Planes);
  return true;
}

bool vtkVDLSVolumeMapper::SetUpHull(vtkVolume* vol, Frame& f)
{
  f.Hull.clear();
  f.EyeInside = false;
  // (The regions are of the image's active point scalars: another rendered array skips
  // space leaping.)
  // Composite only: in the other modes every ray through the volume shows, even an empty
  // one (additive and average paint it opaque black; maximum classifies its largest value).
  if (!this->SpaceLeaping || f.Scalars != f.Input->GetPointData()->GetScalars() ||
    f.Blend != vtkVDLSLayerPass::COMPOSITE)
  {
    return true;
  }
  if (!this->UpdateVisibleBoxes(f.Input, vol, f.ValueScale))
  {
    return false;
  }
  if (this->VisibleBoxes.empty())
  {
    return false; // the transfer function leaves nothing visible
  }
  f.Hull.assign(this->VisibleBoxes.begin(), this->VisibleBoxes.end());
  // The near plane inside a box: rays start there.
  for (const auto& b : f.Hull)
  {
    if (NearPlaneMeetsBox(b, f.Rays.ClipToIndex, 1.0))
    {
      f.EyeInside = true;
      break;
    }
  }
  return true;
}

bool vtkVDLSVolumeMapper::SetUpRays(vtkRenderer* ren, Frame& f)
{
  this->RaySetup->SetHullBoxes(f.Hull, f.EyeInside);
  this->NumberOfProxyBoxesLastRender = static_cast<int>(f.Hull.size());
  // (Inside depth peeling the intervals of the peeling pass bound the rays instead.)
  vtkTextureObject* depth =
    f.PeelStage == vtkVDLSPeelPass::NONE ? this->CaptureDepth(ren, f.Context, f.Viewport) : nullptr;
  // Rays of an eye inside the volume start where VTK's start: on the near plane pushed
  // inward by a thousandth of the clipping range (relative, so scale does not matter).
  double range[2];
  ren->GetActiveCamera()->GetClippingRange(range);
  double nearNdc = -1.0;
  if (NearPlaneMeetsBox(f.Box, f.Rays.ClipToIndex))
  {
    const glm::dvec4 nearPoint =
      f.ViewToClip * glm::dvec4(0.0, 0.0, -(range[0] + 0.001 * (range[1] - range[0])), 1.0);
    nearNdc = std::min(1.0, std::max(-1.0, nearPoint.z / nearPoint.w));
  }
  this->RaySetup->SetJittering(this->UseJittering != 0);
  // A mirroring index-to-world map (negative spacing or determinant) swaps front and back
  // faces.
  this->RaySetup->SetMirrored(glm::determinant(f.Rays.IndexToWorldLinear) < 0.0);
  if (!this->RaySetup->Render(
        f.Context, f.Rays, f.Width, f.Height, f.SampleDistance, f.MaxSamples, depth, nearNdc))
  {
    vdlsErrorOnce("The ray set-up pass failed: this context lacks float render targets or "
                  "could not compile the VDLS shaders.");
    return false;
  }
  this->RaySetup->CountSamples(f.Rect.data(), &f.Counts);
  float layers = 0;
  for (float c : f.Counts)
  {
    layers = std::max(layers, c);
  }
  f.Layers = static_cast<int>(layers);
  this->NumberOfLayersLastRender = f.Layers;
  return f.Layers > 0;
}

bool vtkVDLSVolumeMapper::SetUpAccelerations(Frame& f)
{
  vtkVolumeProperty* prop = f.Property;
  vtkVDLSLayerPass::Settings& s = f.Settings;
  const int blend = f.Blend;
  s.BlendMode = blend;
  s.BackToFront = this->TraversalOrder == BACK_TO_FRONT;
  s.Shade = prop->GetShade(0) &&
    (blend == vtkVDLSLayerPass::COMPOSITE || blend == vtkVDLSLayerPass::ISOSURFACE ||
      blend == vtkVDLSLayerPass::SLICE);
  s.GradientOpacity = this->GradientOpacityTable != nullptr &&
    (blend == vtkVDLSLayerPass::COMPOSITE || blend == vtkVDLSLayerPass::ISOSURFACE);
  s.PlainMean = this->PlainMean;
  s.HalfFloat = this->HalfFloatAccumulation;
  s.EarlyRayTermination = this->EarlyRayTermination && !s.BackToFront &&
    (blend == vtkVDLSLayerPass::COMPOSITE || blend == vtkVDLSLayerPass::ISOSURFACE);
  s.TerminationAlpha = static_cast<float>(this->EarlyRayTerminationThreshold);
  s.RegionTest = f.Clip.NeedsRegionTest;
  for (int i = 0; i < 6; ++i)
  {
    s.RegionPlanes[i] = static_cast<float>(f.Clip.RegionPlanes[i]);
  }
  s.RegionFlags = f.Clip.RegionFlags;
  // (The bricks and the atlas are built over point scalars: cell data goes without them.)
  s.CellData = f.CellData;
  if (this->BrickSkipping && blend == vtkVDLSLayerPass::COMPOSITE && !f.CellData)
  {
    s.Occupancy = this->UpdateOccupancy(f.Context, f.Scalars, f.Dims, f.ValueScale);
    // Adaptive: with (nearly) every brick visible there is nothing to skip, only lookups.
    if (this->OccupiedBrickFraction > 0.9)
    {
      s.Occupancy = nullptr;
    }
    s.BrickSize = static_cast<float>(this->BrickSize);
    for (int a = 0; a < 3; ++a)
    {
      s.MaxIndex[a] = static_cast<float>(f.Dims[a] - 1);
    }
  }
  if (this->PrecomputedGradients && blend == vtkVDLSLayerPass::COMPOSITE &&
    (s.Shade || s.GradientOpacity) && !f.CellData)
  {
    // Value and gradient of the visible bricks in one atlas; every brick when brick
    // skipping is off.
    const int b = this->BrickSize;
    const int* d = f.Dims;
    std::vector<unsigned char> visible = this->OccupancyBytes;
    if (!this->BrickSkipping || visible.empty())
    {
      visible.assign(
        static_cast<size_t>((d[0] + b - 1) / b) * ((d[1] + b - 1) / b) * ((d[2] + b - 1) / b), 255);
    }
    std::string error;
    if (this->GradientAtlas->Update(f.Context, f.Scalars, d, this->Volume->GetValueToData(), b,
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
        s.MaxIndex[a] = static_cast<float>(d[a] - 1);
      }
    }
    else
    {
      this->WarnOnce("PrecomputedGradients", "Gradients computed on the fly: " + error + ".");
    }
  }
  // Each volume texture only while the passes read it.
  if (s.Atlas)
  {
    this->Volume->ReleaseTexture();
  }
  else
  {
    this->GradientAtlas->ReleaseGraphicsResources(f.Context);
    std::string error;
    if (!this->Volume->Update(f.Context, f.Input, f.Scalars, error, true, f.CellData))
    {
      vdlsErrorOnce("Cannot render: " << error << ".");
      return false;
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
  for (int a = 0; a < 3; ++a)
  {
    // One texel per point, or per cell (a cell spans one index unit).
    s.InvDims[a] = static_cast<float>(1.0 / (f.CellData ? std::max(f.Dims[a] - 1, 1) : f.Dims[a]));
  }
  // Texture value -> data value -> table coordinate (the normalised value, as VTK).
  const double* vd = this->Volume->GetValueToData();
  const double v0 = vd[0] * f.ValueScale[0], v1 = vd[1] * f.ValueScale[0] + f.ValueScale[1];
  const double lo = this->Table->GetRange()[0], hi = this->Table->GetRange()[1];
  s.ValueToData[0] = static_cast<float>(v0);
  s.ValueToData[1] = static_cast<float>(v1);
  s.ValueToTable[0] = static_cast<float>(v0 / (hi - lo));
  s.ValueToTable[1] = static_cast<float>((v1 - lo) / (hi - lo));
  return true;
}

void vtkVDLSVolumeMapper::SetUpShading(vtkRenderer* ren, Frame& f)
{
  vtkVolumeProperty* prop = f.Property;
  vtkVDLSLayerPass::Settings& s = f.Settings;
  const double* spacing = f.Input->GetSpacing();
  const double meanSpacing =
    (std::abs(spacing[0]) + std::abs(spacing[1]) + std::abs(spacing[2])) / 3.0;
  // Gradient opacity is measured in the image's own physical space (VTK's convention).
  const glm::dmat3 physical(f.IndexToPhysical);
  ToFloat3x3(glm::transpose(glm::inverse(physical)), s.GradientToPhysical);
  // Table coordinate (|g| mean spacing - r0) / (r1 - r0) = (|g| - y) x.
  const double* gr = this->GradientTableRange;
  s.GradientRange[0] = static_cast<float>(meanSpacing / (gr[1] - gr[0]));
  s.GradientRange[1] = static_cast<float>(gr[0] / meanSpacing);
  ToFloat3x3(f.Rays.GradientIndexToView, s.GradientToView);
  ToFloat3x3(f.Rays.IndexToViewLinear, s.IndexToView);
  const glm::dvec4 origin = f.Rays.WorldToView * f.Rays.IndexToWorld * glm::dvec4(0, 0, 0, 1);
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
  // Ambient light: white for VTK's default lighting (one switched-on headlight of intensity
  // 1; VTK ignores its ambient colour), else the sum of the lights' ambient colours x their
  // intensities, reflected by the sample's colour (VTK's mapper adds it uncoloured there).
  {
    std::vector<vtkLight*> on;
    vtkCollectionSimpleIterator it;
    ren->GetLights()->InitTraversal(it);
    while (vtkLight* light = ren->GetLights()->GetNextLight(it))
    {
      if (light->GetSwitch())
      {
        on.push_back(light);
      }
    }
    const bool defaultLighting = on.empty() ||
      (on.size() == 1 && on[0]->LightTypeIsHeadlight() && on[0]->GetIntensity() == 1.0);
    for (int c = 0; c < 3; ++c)
    {
      double sum = 0.0;
      for (vtkLight* light : on)
      {
        sum += light->GetIntensity() * light->GetAmbientColor()[c];
      }
      s.Ambient[c] = static_cast<float>(defaultLighting ? 1.0 : sum);
    }
  }

  // Lights: headlights shine along each ray (their direction is the ray's, set per ray in
  // the shader, marked by a zero vector); other lights are directional, in view space.
  // Positional lights (VTK's model) shine from their view-space position, within their cone.
  for (auto* v : { &s.LightDirection, &s.LightDiffuse, &s.LightSpecular, &s.LightPosition,
         &s.LightSpotAxis, &s.LightAttenuation, &s.LightConeCos, &s.LightExponent })
  {
    v->clear();
  }
  s.LightKinds.clear();
  s.NumberOfLights = 0;
  s.Positional = false;
  const int maximumLights = MaximumLights();
  vtkCollectionSimpleIterator lit;
  ren->GetLights()->InitTraversal(lit);
  while (vtkLight* light = ren->GetLights()->GetNextLight(lit))
  {
    if (!light->GetSwitch())
    {
      continue;
    }
    if (s.NumberOfLights >= maximumLights)
    {
      this->WarnOnce("lights",
        "The renderer has more than " + std::to_string(maximumLights) +
          " lights switched on, more than this context's fragment uniforms hold; the volume "
          "is shaded with the first " +
          std::to_string(maximumLights) + ".");
      break;
    }
    s.NumberOfLights++;
    int kind = vtkVDLSLayerPass::DIRECTIONAL_LIGHT;
    glm::dvec3 dir(0.0);
    if (light->LightTypeIsHeadlight())
    {
      kind = vtkVDLSLayerPass::HEADLIGHT;
    }
    else
    {
      double p[3], fp[3];
      light->GetTransformedPosition(p);
      light->GetTransformedFocalPoint(fp);
      dir = glm::dmat3(f.WorldToView) * glm::dvec3(p[0] - fp[0], p[1] - fp[1], p[2] - fp[2]);
      dir = glm::length(dir) > 0 ? glm::normalize(dir) : glm::dvec3(0, 0, 1);
    }
    glm::dvec3 position(0.0), axis(0.0, 0.0, -1.0);
    if (light->GetPositional())
    {
      kind = vtkVDLSLayerPass::POSITIONAL_LIGHT;
      s.Positional = true;
      double p[3], fp[3];
      light->GetTransformedPosition(p);
      light->GetTransformedFocalPoint(fp);
      position = glm::dvec3(f.WorldToView * glm::dvec4(p[0], p[1], p[2], 1.0));
      axis = glm::dmat3(f.WorldToView) * glm::dvec3(fp[0] - p[0], fp[1] - p[1], fp[2] - p[2]);
      axis = glm::length(axis) > 0 ? glm::normalize(axis) : glm::dvec3(0, 0, -1);
    }
    // As VTK: a cone of 90 degrees or less makes a spot light.
    const double cone = light->GetConeAngle();
    s.LightConeCos.push_back(
      cone <= 90.0 ? static_cast<float>(std::cos(vtkMath::RadiansFromDegrees(cone))) : -2.0f);
    s.LightExponent.push_back(static_cast<float>(light->GetExponent()));
    s.LightKinds.push_back(kind);
    const double* k = light->GetAttenuationValues();
    for (int c = 0; c < 3; ++c)
    {
      s.LightPosition.push_back(static_cast<float>(position[c]));
      s.LightSpotAxis.push_back(static_cast<float>(axis[c]));
      s.LightAttenuation.push_back(static_cast<float>(k[c]));
    }
    const double intensity = light->GetIntensity();
    const double* dc = light->GetDiffuseColor();
    const double* sc = light->GetSpecularColor();
    for (int c = 0; c < 3; ++c)
    {
      s.LightDirection.push_back(static_cast<float>(dir[c]));
      s.LightDiffuse.push_back(static_cast<float>(dc[c] * intensity));
      s.LightSpecular.push_back(static_cast<float>(sc[c] * intensity));
      s.Specular = s.Specular || (s.Ks > 0.0f && s.LightSpecular.back() != 0.0f);
    }
  }
  if (f.Blend == vtkVDLSLayerPass::ISOSURFACE)
  {
    vtkContourValues* iso = prop->GetIsoSurfaceValues();
    s.NumberOfIsoValues = iso->GetNumberOfContours();
    s.IsoValues.clear();
    for (int i = 0; i < s.NumberOfIsoValues; ++i)
    {
      s.IsoValues.push_back(static_cast<float>(iso->GetValue(i)));
    }
  }
  for (int a = 0; a < 3; ++a)
  {
    s.MaxIndex[a] = static_cast<float>(f.Dims[a] - 1);
  }
  if (f.Blend == vtkVDLSLayerPass::SLICE)
  {
    // The plane (world space, as VTK's) in index space: n.x + w = 0 with x = M p gives
    // (M^T (n, w)).(p, 1) = 0; scaled to a unit normal, so far origins keep their precision.
    auto* plane = vtkPlane::SafeDownCast(prop->GetSliceFunction());
    glm::dvec3 origin, normal;
    plane->GetOrigin(&origin[0]);
    plane->GetNormal(&normal[0]);
    glm::dvec4 index =
      glm::transpose(f.IndexToWorld) * glm::dvec4(normal, -glm::dot(normal, origin));
    const double length = glm::length(glm::dvec3(index));
    index = length > 0.0 ? index / length : glm::dvec4(0.0, 0.0, 1.0, 1e30);
    for (int c = 0; c < 4; ++c)
    {
      s.SlicePlane[c] = static_cast<float>(index[c]);
    }
  }
  if (f.Blend == vtkVDLSLayerPass::AVERAGE)
  {
    s.AverageRange[0] = static_cast<float>(std::max(-1e30, this->AverageIPScalarRange[0]));
    s.AverageRange[1] = static_cast<float>(std::min(1e30, this->AverageIPScalarRange[1]));
  }
}

void vtkVDLSVolumeMapper::SetUpOutput(vtkHardwareSelector* selector, Frame& f)
{
  vtkVDLSLayerPass::Settings& s = f.Settings;
  s.PickMode = vtkVDLSLayerPass::PICK_NONE;
  // RenderToImage: into the colour and depth images instead of the window (not while
  // selecting: the selector reads the window).
  s.DepthImage = this->RenderToImage && !selector;
  if (s.DepthImage)
  {
    s.ClampDepthToBackface = this->ClampDepthToBackface != 0;
    const glm::dmat4 indexToClip = f.ViewToClip * f.WorldToView * f.IndexToWorld;
    const double* m = glm::value_ptr(indexToClip);
    for (int i = 0; i < 16; ++i)
    {
      s.IndexToClip[i] = static_cast<float>(m[i]);
    }
  }
  if (!selector)
  {
    return;
  }
  // As VTK's mapper: the selector's colour in the prop, composite and process passes, the
  // cell's id in the cell passes, where the ray's opacity passes 3/255; here the cell is the
  // one of the sample where it does (VTK's is the one where its ray stops).
  switch (selector->GetCurrentPass())
  {
    case vtkHardwareSelector::CELL_ID_LOW24:
      s.PickMode = vtkVDLSLayerPass::PICK_CELL_LOW;
      break;
    case vtkHardwareSelector::CELL_ID_HIGH24:
      s.PickMode = vtkVDLSLayerPass::PICK_CELL_HIGH;
      break;
    default:
      s.PickMode = vtkVDLSLayerPass::PICK_COLOR;
      selector->GetPropColorValue(s.PickColor);
      break;
  }
  for (int a = 0; a < 3; ++a)
  {
    s.CellDims[a] = static_cast<float>(std::max(1, f.Dims[a] - 1));
  }
}

void vtkVDLSVolumeMapper::DrawPeelStage(vtkRenderer* ren, vtkVolume* vol, Frame& f)
{
  // The peeling pass's blending of its targets: the layer passes set their own.
  GLint equation[2] = { GL_FUNC_ADD, GL_FUNC_ADD }, func[4] = { GL_ONE, GL_ZERO, GL_ONE, GL_ZERO };
  glGetIntegerv(GL_BLEND_EQUATION_RGB, &equation[0]);
  glGetIntegerv(GL_BLEND_EQUATION_ALPHA, &equation[1]);
  glGetIntegerv(GL_BLEND_SRC_RGB, &func[0]);
  glGetIntegerv(GL_BLEND_DST_RGB, &func[1]);
  glGetIntegerv(GL_BLEND_SRC_ALPHA, &func[2]);
  glGetIntegerv(GL_BLEND_DST_ALPHA, &func[3]);
  const bool blending = glIsEnabled(GL_BLEND) == GL_TRUE;
  const int stage = f.PeelStage;
  if (!this->Peel->RenderRanges(f.Context, f.PeelingPass, this, vol, stage, f.Width, f.Height))
  {
    vdlsErrorOnce("Depth peeling: the depth-interval pass failed (shader or float target).");
    return;
  }
  // The accelerations, shading and output do not depend on the rays: once for both casts.
  if (!this->SetUpAccelerations(f))
  {
    return;
  }
  this->SetUpShading(ren, f);
  this->SetUpOutput(nullptr, f);
  // VTK's cast over each interval (the back one only before alpha blending).
  for (int half = 0; half < 2; ++half)
  {
    f.ResolveTarget = this->Peel->GetTarget(half);
    this->RaySetup->SetDepthRange(this->Peel->GetRanges(), half);
    const bool cast =
      (stage != vtkVDLSPeelPass::ALPHA_BLENDING || half == 0) && this->SetUpRays(ren, f);
    if (cast)
    {
      this->DrawLayerPasses(f);
    }
    else if (f.ResolveTarget->Begin(f.Context, f.Viewport[2], f.Viewport[3], 0))
    {
      f.ResolveTarget->End(); // nothing on these rays
    }
  }
  this->RaySetup->SetDepthRange(nullptr, 0);
  f.ResolveTarget = nullptr;
  vtkOpenGLState* state = f.Context->GetState();
  state->vtkglBlendEquationSeparate(equation[0], equation[1]);
  state->vtkglBlendFuncSeparate(func[0], func[1], func[2], func[3]);
  if (blending)
  {
    state->vtkglEnable(GL_BLEND);
  }
  else
  {
    state->vtkglDisable(GL_BLEND);
  }
  if (!this->Peel->Output(f.Context, f.PeelingPass, this, vol, stage, this->RaySetup))
  {
    vdlsErrorOnce("Depth peeling: the output pass failed (shader compilation).");
  }
}

void vtkVDLSVolumeMapper::DrawLayerPasses(Frame& f)
{
  const vtkVDLSLayerPass::Settings& s = f.Settings;
  if (!this->Layers->Prepare(f.Context, f.Width, f.Height, s))
  {
    vdlsErrorOnce("Cannot prepare the layer passes (shader compilation or float targets).");
    return;
  }
  this->Layers->Clear();
  const std::array<int, 4>& rect = f.Rect;
  const int total = f.Layers;
  // A selection pass records each ray's picked sample in one segment; a slice is one sample.
  const bool oneSegment =
    s.PickMode != vtkVDLSLayerPass::PICK_NONE || s.DepthImage || f.Blend == vtkVDLSLayerPass::SLICE;
  const int lpp = oneSegment ? std::max(1, total) : this->LayersPerPass;
  const int rw = rect[2] - rect[0], rh = rect[3] - rect[1];
  // Per-ray sample counts still to be evaluated; early ray termination zeroes them.
  std::vector<float> live = f.Counts;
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
    const int pass = s.BackToFront && f.Blend == vtkVDLSLayerPass::COMPOSITE ? passes - 1 - p : p;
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
  const double counted = s.PickMode == vtkVDLSLayerPass::PICK_NONE && !s.DepthImage
    ? this->Layers->CountEvaluatedSamples(rect.data())
    : -1.0; // the second target holds the picked layers
  this->NumberOfSamplesLastRender = counted >= 0.0 ? counted : scheduled;
  // Into an image instead of the framebuffer: a depth-peeling cast's premultiplied colour
  // (for vtkVDLSPeelPass::Output(), the viewport's size), or RenderToImage's images (the
  // rays' grid).
  vtkVDLSImageTarget* target = nullptr;
  int size[2] = { f.Width, f.Height };
  int depthType = 0;
  if (f.ResolveTarget)
  {
    target = f.ResolveTarget;
    size[0] = f.Viewport[2];
    size[1] = f.Viewport[3];
  }
  else if (s.DepthImage)
  {
    target = this->ImageTarget;
    depthType = this->DepthImageScalarType;
    if (depthType != VTK_FLOAT && depthType != VTK_UNSIGNED_SHORT && depthType != VTK_UNSIGNED_CHAR)
    {
      this->WarnOnce("DepthImageScalarType",
        "DepthImageScalarType " + std::to_string(depthType) +
          " is not float, unsigned short or unsigned char: the depth image is float.");
      depthType = VTK_FLOAT;
    }
  }
  if (target)
  {
    if (!target->Begin(f.Context, size[0], size[1], depthType))
    {
      vdlsErrorOnce("Cannot make the " << (depthType ? "colour and depth images of RenderToImage"
                                                     : "float targets of depth peeling")
                                       << ".");
      return;
    }
    const int whole[4] = { 0, 0, size[0], size[1] };
    this->Layers->Resolve(whole, this->RaySetup);
    target->End();
  }
  else
  {
    this->Layers->Resolve(f.Viewport, this->RaySetup);
  }
  glFinish();
}

void vtkVDLSVolumeMapper::ReleaseGraphicsResources(vtkWindow* window)
{
  this->Volume->ReleaseGraphicsResources(window);
  this->GradientAtlas->ReleaseGraphicsResources(window);
  this->RaySetup->ReleaseGraphicsResources(window);
  this->Layers->ReleaseGraphicsResources(window);
  this->ImageTarget->ReleaseGraphicsResources(window);
  this->Peel->ReleaseGraphicsResources(window);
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
  // The base class prints VTK's settings (sample distances, jittering, final colour...).
  this->Superclass::PrintSelf(os, indent);
  os << indent << "GPUVolumeRayCastMapperOverridden: "
     << vtkVDLSVolumeMapper::GetGPUVolumeRayCastMapperOverridden() << "\n";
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
  os << indent << "PrecomputedGradients: " << this->PrecomputedGradients << "\n";
  os << indent << "CompactGradients: " << this->CompactGradients << "\n";
  os << indent << "EarlyRayTermination: " << this->EarlyRayTermination << "\n";
  os << indent << "EarlyRayTerminationThreshold: " << this->EarlyRayTerminationThreshold << "\n";
  os << indent << "TerminationCheckInterval: " << this->TerminationCheckInterval << "\n";
  os << indent << "ScreenQuadtree: " << this->ScreenQuadtree << "\n";
  os << indent << "QuadtreeLeafSize: " << this->QuadtreeLeafSize << "\n";
  os << indent << "QuadtreeMergeThreshold: " << this->QuadtreeMergeThreshold << "\n";
  os << indent << "SampleDistanceLastRender: " << this->SampleDistanceLastRender << "\n";
  os << indent << "ImageSampleDistanceLastRender: " << this->ImageSampleDistanceLastRender << "\n";
  os << indent << "NumberOfSamplesLastRender: " << this->NumberOfSamplesLastRender << "\n";
  os << indent << "NumberOfPassesLastRender: " << this->NumberOfPassesLastRender << "\n";
  os << indent << "NumberOfLayersLastRender: " << this->NumberOfLayersLastRender << "\n";
  os << indent << "NumberOfProxyBoxesLastRender: " << this->NumberOfProxyBoxesLastRender << "\n";
  os << indent << "NumberOfRayFragmentsLastRender: " << this->NumberOfRayFragmentsLastRender
     << "\n";
  os << indent << "NumberOfQuadtreeNodesLastRender: " << this->NumberOfQuadtreeNodesLastRender
     << "\n";
  os << indent << "NumberOfRegionScans: " << this->NumberOfRegionScans << "\n";
  os << indent << "NumberOfTableBuilds: " << this->NumberOfTableBuilds << "\n";
  os << indent << "NumberOfVolumeUploads: " << this->GetNumberOfVolumeUploads() << "\n";
  os << indent << "NumberOfGradientAtlasBuilds: " << this->GetNumberOfGradientAtlasBuilds() << "\n";
  os << indent << "NumberOfGradientAtlasRefreshes: " << this->GetNumberOfGradientAtlasRefreshes()
     << "\n";
  os << indent << "TextureBytes: " << this->GetTextureBytes() << "\n";
  os << indent << "SettingsWarned:";
  for (const std::string& w : this->Warned)
  {
    os << " " << w;
  }
  os << "\n";
}
