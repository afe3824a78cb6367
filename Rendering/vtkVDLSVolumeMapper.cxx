// SPDX-License-Identifier: BSD-3-Clause
#include "vtkVDLSVolumeMapper.h"

#include "vdlsBrickMap.h"
#include "vdlsFloatTexture.h"
#include "vdlsHomoRegions.h"
#include "vdlsRayFrame.h"
#include "vdlsReduction.h"
#include "vdlsScreenQuadtree.h"
#include "vdlsTimeSeries.h"
#include "vdlsUnhonouredSettings.h"
#include "vdlsVTKCompat.h"
#include "vdlsVolumeClip.h"
#include "vtkVDLSAccuracyTarget.h"
#include "vtkVDLSBackgroundRegions.h"
#include "vtkVDLSClassification.h"
#include "vtkVDLSGradientAtlasTexture.h"
#include "vtkVDLSImageTarget.h"
#include "vtkVDLSLayerPass.h"
#include "vtkVDLSObjectFactory.h"
#include "vtkVDLSPartitionedVolume.h"
#include "vtkVDLSPeelPass.h"
#include "vtkVDLSPeelingFallback.h"
#include "vtkVDLSRaySetupPass.h"
#include "vtkVDLSTransferFunctionTable.h"
#include "vtkVDLSVolumeTexture.h"

#include "vtkCamera.h"
#include "vtkCellData.h"
#include "vtkColorTransferFunction.h"
#include "vtkCommand.h"
#include "vtkContourValues.h"
#include "vtkDataArray.h"
#include "vtkDataObject.h"
#include "vtkHardwareSelector.h"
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
#include <iomanip>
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

// VTK's reading of 8- and 16-bit integers (v/256 where GL gives v/255): the factor to apply
// to data values for its classification.
double IntegerScale(int type)
{
  if (type == VTK_UNSIGNED_CHAR || (type == VTK_CHAR && !VTK_TYPE_CHAR_IS_SIGNED))
  {
    return 256.0 / 255.0;
  }
  if (type == VTK_SIGNED_CHAR || type == VTK_CHAR)
  {
    return 128.0 / 127.0;
  }
  if (type == VTK_UNSIGNED_SHORT)
  {
    return 65536.0 / 65535.0;
  }
  if (type == VTK_SHORT)
  {
    return 32768.0 / 32767.0;
  }
  return 1.0;
}

// An [lo, hi] range with hi > lo.
std::array<double, 2> OrderedRange(const double* r)
{
  return { { r[0], r[1] > r[0] ? r[1] : r[0] + 1e-6 } };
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
  bool PreIntegration = false; ///< this frame's: PreIntegration, or TargetError's choice
  bool Target = false;         ///< TargetError chose the sample distance (image sample distance 1)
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
  int Components = 1;    ///< of the scalars
  int ComponentMode = vtkVDLSClassification::SINGLE;
  int MaskMode = vtkVDLSLayerPass::MASK_NONE;
  vtkDataArray* MaskScalars = nullptr;
  int Transfer2DMode = vtkVDLSLayerPass::TF2D_NONE;
  vtkDataArray* YAxisScalars = nullptr;        ///< the 2D transfer function's second array
  double FullImageSampleDistance = 1.0;        ///< ImageSampleDistance (1 if not positive)
  vdls::Reduction Reduction;                   ///< this frame's interactive reduction
  int PeelStage = 0;                           ///< vtkVDLSPeelPass::Stage, inside depth peeling
  vtkOpenGLRenderPass* PeelingPass = nullptr;  ///< the dual depth peeling pass
  vtkVDLSImageTarget* ResolveTarget = nullptr; ///< resolve here instead of the framebuffer
  bool PlaybackLight = false; ///< a playback's step, not still yet: no homo-region pass
  int HullKind = 0;           ///< HULL_NONE, HULL_BRICKS or HULL_REGIONS
  int VolumeFilter = 0;       ///< the volume textures' filter (the property's interpolation)
};


vtkVDLSVolumeMapper::vtkVDLSVolumeMapper()
  : Volume(vtkSmartPointer<vtkVDLSVolumeTexture>::New())
  , Partitions(vtkSmartPointer<vtkVDLSPartitionedVolume>::New())
  , RaySetup(vtkSmartPointer<vtkVDLSRaySetupPass>::New())
  , Layers(vtkSmartPointer<vtkVDLSLayerPass>::New())
  , PeelingFallback(vtkSmartPointer<vtkVDLSPeelingFallback>::New())
  , ImageTarget(vtkSmartPointer<vtkVDLSImageTarget>::New())
  , Peel(vtkSmartPointer<vtkVDLSPeelPass>::New())
  , Timing(new vdls::ReductionModel)
  , TimeSeries(new vdls::TimeSeriesPolicy)
  , Classification(vtkSmartPointer<vtkVDLSClassification>::New())
  , Regions(vtkSmartPointer<vtkVDLSBackgroundRegions>::New())
  , MaskVolume(vtkSmartPointer<vtkVDLSVolumeTexture>::New())
  , YAxisVolume(vtkSmartPointer<vtkVDLSVolumeTexture>::New())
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
  return this->Volume->GetNumberOfUploads() + this->Partitions->GetNumberOfUploads();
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
  double bricks = 0; // occupancy, one byte per brick; extremes, two floats
  for (vtkTextureObject* t : { this->Occupancy.Get(), this->Extremes.Get() })
  {
    if (t)
    {
      bricks += static_cast<double>(t->GetWidth()) * t->GetHeight() * t->GetDepth() *
        (t == this->Extremes ? 8.0 : 1.0);
    }
  }
  return static_cast<double>(this->Volume->GetTextureBytes()) +
    static_cast<double>(this->Partitions->GetTextureBytes()) +
    static_cast<double>(this->GradientAtlas->GetTextureBytes()) + bricks +
    static_cast<double>(this->MaskVolume->GetTextureBytes()) +
    static_cast<double>(this->YAxisVolume->GetTextureBytes());
}

int vtkVDLSVolumeMapper::GetNumberOfTableBuilds() const
{
  return this->Classification->GetNumberOfBuilds();
}

double vtkVDLSVolumeMapper::GetTextureBytes() const
{
  double tables = this->Classification->GetTextureBytes();
  if (this->Depth)
  {
    tables += 4.0 * this->Depth->GetWidth() * this->Depth->GetHeight(); // the depth copy
  }
  return static_cast<double>(this->Volume->GetTextureBytes()) +
    static_cast<double>(this->Partitions->GetTextureBytes()) + tables +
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
  const int components = scalars->GetNumberOfComponents();
  if (components < 1 || components > 4)
  {
    vdlsErrorOnce(
      "Scalars with " << components
                      << " components are not supported; 1 to 4 are (as VTK's mapper).");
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
    scalars->GetNumberOfValues() != scalars->GetNumberOfTuples() * components ||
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

vtkDataArray* vtkVDLSVolumeMapper::ReduceComponents(vtkDataArray* scalars, vtkVolume* vol)
{
  const int n = scalars->GetNumberOfComponents();
  if (this->VectorMode == DISABLED || n < 2 || !vol->GetProperty() ||
    !vol->GetProperty()->GetIndependentComponents())
  {
    return scalars;
  }
  const int component = std::min(this->VectorComponent, n - 1);
  if (this->Reduced && this->ReducedFrom == scalars && this->ReducedTime == scalars->GetMTime() &&
    this->ReducedMode[0] == this->VectorMode && this->ReducedMode[1] == component)
  {
    return this->Reduced;
  }
  const vtkIdType tuples = scalars->GetNumberOfTuples();
  if (this->VectorMode == COMPONENT)
  {
    this->Reduced = vtkSmartPointer<vtkDataArray>::Take(scalars->NewInstance());
    this->Reduced->SetNumberOfComponents(1);
    this->Reduced->SetNumberOfTuples(tuples);
    this->Reduced->CopyComponent(0, scalars, component);
  }
  else
  {
    // The magnitude in double, stored as float (double data: as double).
    this->Reduced = vtkSmartPointer<vtkDataArray>::Take(
      vtkDataArray::CreateDataArray(scalars->GetDataType() == VTK_DOUBLE ? VTK_DOUBLE : VTK_FLOAT));
    this->Reduced->SetNumberOfTuples(tuples);
    std::vector<double> t(static_cast<size_t>(n));
    for (vtkIdType i = 0; i < tuples; ++i)
    {
      scalars->GetTuple(i, t.data());
      double sum = 0.0;
      for (double v : t)
      {
        sum += v * v;
      }
      this->Reduced->SetComponent(i, 0, std::sqrt(sum));
    }
  }
  this->Reduced->SetName(scalars->GetName());
  this->ReducedFrom = scalars;
  this->ReducedTime = scalars->GetMTime();
  this->ReducedMode[0] = this->VectorMode;
  this->ReducedMode[1] = component;
  return this->Reduced;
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

bool vtkVDLSVolumeMapper::UpdateTables(vtkVolume* vol, Frame& f)
{
  vtkVDLSClassification::Request r;
  r.Property = vol->GetProperty();
  r.Mode = f.ComponentMode;
  r.Components = f.Components;
  for (int c = 0; c < f.Components; ++c)
  {
    const double* range = this->Volume->GetDataRange(c);
    r.Ranges[c][0] = range[0];
    r.Ranges[c][1] = range[1];
  }
  r.SampleDistance = f.SampleDistance;
  r.Correction = vtkVDLSTransferFunctionTable::None;
  if (this->BlendMode == vtkVolumeMapper::COMPOSITE_BLEND)
  {
    r.Correction = vtkVDLSTransferFunctionTable::Exponential;
  }
  else if (this->BlendMode == vtkVolumeMapper::ADDITIVE_BLEND)
  {
    r.Correction = vtkVDLSTransferFunctionTable::Linear;
  }
  r.NativeColor = this->ColorRangeType == NATIVE;
  r.NativeOpacity = this->ScalarOpacityRangeType == NATIVE;
  r.NativeGradient = this->GradientOpacityRangeType == NATIVE;
  r.Linear = r.Property->GetInterpolationType() == VTK_LINEAR_INTERPOLATION;
  // Average and additive blending read only the opacity.
  r.OpacityOnly = this->BlendMode == vtkVolumeMapper::AVERAGE_INTENSITY_BLEND ||
    this->BlendMode == vtkVolumeMapper::ADDITIVE_BLEND;
  r.LabelMap = f.MaskMode == vtkVDLSLayerPass::MASK_LABEL;
  r.Transfer2D = f.Transfer2DMode != vtkVDLSLayerPass::TF2D_NONE;
  r.PreIntegrated = f.PreIntegration && this->BlendMode == vtkVolumeMapper::COMPOSITE_BLEND &&
    f.ComponentMode == vtkVDLSClassification::SINGLE && !r.Transfer2D && !r.LabelMap;
  this->PreIntegrationLastRender = r.PreIntegrated;
  if (f.PreIntegration && this->BlendMode != vtkVolumeMapper::COMPOSITE_BLEND &&
    this->BlendMode != vtkVolumeMapper::ISOSURFACE_BLEND)
  {
    // (The iso-surface blend finds each surface on the segment between two samples
    // exactly already: pre-integration is what it does.)
    this->WarnOnce("PreIntegration",
      "PreIntegration applies to composite blending (and the iso-surface blend, which "
      "integrates every segment exactly already): this blend mode classifies samples.");
  }
  if (f.PreIntegration && this->BlendMode == vtkVolumeMapper::COMPOSITE_BLEND && !r.PreIntegrated)
  {
    this->WarnOnce("PreIntegration",
      "PreIntegration is for one component with 1D transfer functions (no label map): "
      "point classification is used.");
  }
  if (!this->Classification->Update(f.Context, r))
  {
    vdlsErrorOnce("Cannot classify: " << this->Classification->GetError() << "; nothing is drawn.");
    return false;
  }
  return true;
}

bool vtkVDLSVolumeMapper::SetUpData(vtkVolume* vol, Frame& f)
{
  vtkVolumeProperty* prop = f.Property;
  f.Components = f.Scalars->GetNumberOfComponents();
  if (f.Components > 1)
  {
    if (prop->GetIndependentComponents())
    {
      f.ComponentMode = vtkVDLSClassification::INDEPENDENT;
    }
    else if (f.Components == 2 || f.Components == 4)
    {
      f.ComponentMode = f.Components == 2 ? vtkVDLSClassification::LA : vtkVDLSClassification::RGBA;
    }
    else
    {
      vdlsErrorOnce("Dependent components (IndependentComponents off) need 2 (luminance, "
                    "alpha) or 4 (RGBA) components, not "
        << f.Components << "; nothing is drawn.");
      return false;
    }
    // Independent components in every blend mode but iso-surface and slice (as VTK's
    // mapper); dependent ones composite only. Average: over the whole AverageIPScalarRange
    // (each component's mean over the same samples).
    const bool independent = f.ComponentMode == vtkVDLSClassification::INDEPENDENT;
    bool wholeRange = true; // every component's values lie in the range
    for (int c = 0; c < f.Components; ++c)
    {
      const double* r = f.Scalars->GetRange(c);
      wholeRange = wholeRange && this->AverageIPScalarRange[0] <= r[0] &&
        this->AverageIPScalarRange[1] >= r[1];
    }
    const bool drawn = f.Blend == vtkVDLSLayerPass::COMPOSITE ||
      (independent &&
        (f.Blend == vtkVDLSLayerPass::MAXIMUM || f.Blend == vtkVDLSLayerPass::MINIMUM ||
          f.Blend == vtkVDLSLayerPass::ADDITIVE ||
          (f.Blend == vtkVDLSLayerPass::AVERAGE && wholeRange)));
    if (!drawn)
    {
      vdlsErrorOnce("Scalars with "
        << f.Components << " " << (independent ? "independent" : "dependent")
        << " components are drawn with "
        << (independent ? "composite, maximum, minimum, additive and average (with every value "
                          "inside AverageIPScalarRange) blending"
                        : "composite blending")
        << ", not blend mode " << this->BlendMode << "; nothing is drawn.");
      return false;
    }
  }
  // 2D transfer functions: over gradient magnitude, or over Transfer2DYAxisArray.
  if (prop->GetTransferFunctionMode() == vtkVolumeProperty::TF_2D)
  {
    if (f.Components > 1 || f.Blend != vtkVDLSLayerPass::COMPOSITE)
    {
      vdlsErrorOnce("TransferFunctionMode 2D is drawn for one component with composite "
                    "blending only; nothing is drawn.");
      return false;
    }
    f.Transfer2DMode = vtkVDLSLayerPass::TF2D_GRADIENT;
    const char* name = this->GetTransfer2DYAxisArray();
    if (name && name[0])
    {
      vtkDataArray* y = f.CellData ? f.Input->GetCellData()->GetArray(name)
                                   : f.Input->GetPointData()->GetArray(name);
      if (!y || y->GetNumberOfComponents() != 1 ||
        y->GetNumberOfTuples() != f.Scalars->GetNumberOfTuples() || !y->HasStandardMemoryLayout())
      {
        vdlsErrorOnce("Transfer2DYAxisArray " << name << ": the input has no one-component "
                                              << (f.CellData ? "cell" : "point")
                                              << " array of that name matching the scalars; "
                                                 "nothing is drawn.");
        return false;
      }
      f.Transfer2DMode = vtkVDLSLayerPass::TF2D_ARRAY;
      f.YAxisScalars = y;
    }
  }
  if (!this->MaskInput)
  {
    return true;
  }
  int cellFlag = 0;
  vtkDataArray* mask = vtkAbstractMapper::GetScalars(this->MaskInput, this->ScalarMode,
    this->ArrayAccessMode, this->ArrayId, this->ArrayName, cellFlag);
  if (!mask || cellFlag != 0)
  {
    mask = this->MaskInput->GetPointData()->GetScalars();
  }
  int dims[3], maskDims[3];
  f.Input->GetDimensions(dims);
  this->MaskInput->GetDimensions(maskDims);
  if (!mask || mask->GetNumberOfComponents() != 1 || f.CellData || maskDims[0] != dims[0] ||
    maskDims[1] != dims[1] || maskDims[2] != dims[2] ||
    mask->GetNumberOfTuples() != f.Input->GetNumberOfPoints() || !mask->HasStandardMemoryLayout() ||
    mask->GetDataTypeSize() > 8)
  {
    vdlsErrorOnce("MaskInput: the mask needs one-component point scalars on the input's "
                  "points (the same dimensions, "
      << dims[0] << "x" << dims[1] << "x" << dims[2] << ", point data); nothing is drawn.");
    return false;
  }
  f.MaskScalars = mask;
  f.MaskMode = vtkVDLSLayerPass::MASK_BINARY;
  if (this->MaskType == LabelMapMaskType)
  {
    if (f.Components > 1 || f.Blend != vtkVDLSLayerPass::COMPOSITE)
    {
      // As VTK's mapper: label maps colour one-component composite rendering only.
      this->WarnOnce("MaskType",
        "MaskTypeToLabelMap: a label map colours one-component composite rendering only (as "
        "with VTK's mapper); this volume is drawn without its mask.");
      f.MaskMode = vtkVDLSLayerPass::MASK_NONE;
      f.MaskScalars = nullptr;
    }
    else
    {
      f.MaskMode = vtkVDLSLayerPass::MASK_LABEL;
    }
  }
  (void)vol;
  return true;
}

bool vtkVDLSVolumeMapper::UpdateVisibleBoxes(vtkVolume* vol, const Frame& f, bool& ready)
{
  vtkImageData* input = f.Input;
  const double* valueScale = f.ValueScale;
  const bool transfer2D = f.Transfer2DMode != vtkVDLSLayerPass::TF2D_NONE;
  ready = false;
  const vdls::BrickRegionSet* regions = this->Regions->Get(input, this->BackgroundSpaceLeaping);
  this->NumberOfRegionScans = this->Regions->GetNumberOfScans();
  if (!regions)
  {
    if (this->Regions->GetFailed())
    {
      vdlsErrorOnce("Space leaping: the homo-region pass failed.");
      return false;
    }
    return true; // being computed: this frame goes without the hull
  }
  ready = true;
  vtkPiecewiseFunction* opacity = vol->GetProperty()->GetScalarOpacity(0);
  const vtkMTimeType mtime =
    std::max(this->Regions->GetRegionsTime(), opacity ? opacity->GetMTime() : 0);
  BoxesKey key;
  key.Budget = this->SpaceLeapingBoxBudget;
  key.ValueScale[0] = valueScale[0];
  key.ValueScale[1] = valueScale[1];
  key.NativeOpacity = this->ScalarOpacityRangeType == NATIVE;
  // (A 2D function's opacity is its table's: re-queried with each table build.)
  key.TableBuild = transfer2D ? this->Classification->GetNumberOfBuilds() : -1;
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
  const vdls::VisibleBoxSet boxes = vdls::ComputeVisibleBoxes(
    *regions,
    [&](double v)
    {
      if (transfer2D)
      {
        // The largest opacity along the second axis.
        return this->Classification->MaxOpacity(0, v * valueScale[0] + valueScale[1]);
      }
      const double x = std::min(range[1], std::max(range[0], v * valueScale[0] + valueScale[1]));
      return opacity ? vdls::PiecewiseValue(opacity, x) : 1.0;
    },
    this->SpaceLeapingBoxBudget);
  const int* e = regions->Header.VolumeExtent.data();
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
  ++this->VisibleBoxesBuilds;
  return true;
}

namespace
{
// Min-max bricks of component `c` of `scalars` (interleaved), or of the mask.
std::unique_ptr<vdls::BrickMap> ComputeBricks(
  vtkDataArray* scalars, int c, const int dims[3], int brickSize)
{
  auto bricks = std::make_unique<vdls::BrickMap>();
  void* raw = scalars->GetVoidPointer(0);
  const int stride = scalars->GetNumberOfComponents();
  switch (scalars->GetDataType())
  {
    vtkTemplateMacro(bricks->Compute(static_cast<const VTK_TT*>(raw) + c, dims, brickSize, stride));
    default:
      return nullptr;
  }
  return bricks;
}
}

bool vtkVDLSVolumeMapper::UpdateBricks(const Frame& f)
{
  vtkDataArray* scalars = f.Scalars;
  const int* dims = f.Dims;
  if (this->Bricks.empty() || this->BricksArray != scalars ||
    this->BricksTime != scalars->GetMTime() || this->Bricks[0]->BrickSize != this->BrickSize ||
    static_cast<int>(this->Bricks.size()) != f.Components)
  {
    this->Bricks.clear();
    for (int c = 0; c < f.Components; ++c)
    {
      this->Bricks.push_back(ComputeBricks(scalars, c, dims, this->BrickSize));
      if (!this->Bricks.back())
      {
        this->Bricks.clear();
        return false;
      }
    }
    this->BricksArray = scalars;
    this->BricksTime = scalars->GetMTime();
    this->OccupancyBuiltFor = OccupancyKey();
    this->ExtremesBuilt = false;
  }
  return true;
}

vtkTextureObject* vtkVDLSVolumeMapper::UpdateExtremes(const Frame& f, float& global)
{
  if (!this->UpdateBricks(f))
  {
    return nullptr;
  }
  const vdls::BrickMap& bricks = *this->Bricks[0];
  const bool maximum = f.Blend == vtkVDLSLayerPass::MAXIMUM;
  // (Smallest, largest) per brick in texture units, as the shader compares them; a brick
  // without a finite voxel can neither win nor bound (an empty range).
  const double* vd = this->Volume->GetValueToData(0);
  double lo = VTK_DOUBLE_MAX, hi = -VTK_DOUBLE_MAX;
  std::vector<float> extremes(2 * bricks.Min.size());
  for (size_t b = 0; b < bricks.Min.size(); ++b)
  {
    const bool finite = bricks.Max[b] >= bricks.Min[b];
    const double a = finite ? (bricks.Min[b] - vd[1]) / vd[0] : 1e30;
    const double z = finite ? (bricks.Max[b] - vd[1]) / vd[0] : -1e30;
    extremes[2 * b] = static_cast<float>(a);
    extremes[2 * b + 1] = static_cast<float>(z);
    if (finite)
    {
      lo = std::min(lo, a);
      hi = std::max(hi, z);
    }
  }
  global = static_cast<float>(maximum ? hi : lo);
  if (this->Extremes && this->Extremes->GetContext() == f.Context && this->ExtremesBuilt)
  {
    return this->Extremes;
  }
  this->Extremes = vdls::MakeFloatTexture3D(f.Context, bricks.Bricks.data(), 2, extremes.data());
  this->ExtremesBuilt = this->Extremes != nullptr;
  return this->Extremes;
}

vtkTextureObject* vtkVDLSVolumeMapper::UpdateOccupancy(const Frame& f)
{
  const int* dims = f.Dims;
  const double* valueScale = f.ValueScale;
  if (!this->UpdateBricks(f))
  {
    return nullptr;
  }
  vtkDataArray* mask = f.MaskScalars;
  if (mask &&
    (!this->MaskBricks || this->MaskBricksArray != mask ||
      this->MaskBricksTime != mask->GetMTime() || this->MaskBricks->BrickSize != this->BrickSize))
  {
    this->MaskBricks = ComputeBricks(mask, 0, dims, this->BrickSize);
    if (!this->MaskBricks)
    {
      return nullptr;
    }
    this->MaskBricksArray = mask;
    this->MaskBricksTime = mask->GetMTime();
    this->OccupancyBuiltFor = OccupancyKey();
  }
  OccupancyKey key;
  key.TableBuild = this->Classification->GetNumberOfBuilds();
  key.BrickSize = this->BrickSize;
  key.MaskMode = f.MaskMode;
  key.MaskBlend = this->MaskBlendFactor > 0.0f;
  key.Weights = f.Property->GetMTime(); // the component weights
  if (this->Occupancy && this->Occupancy->GetContext() == f.Context &&
    key == this->OccupancyBuiltFor)
  {
    return this->Occupancy;
  }
  // A brick is visible when any table entry the value range of a component that shows can
  // reach (linear filtering reads two neighbours) has opacity; a binary mask with nothing
  // above 0 in a brick empties it, a label map adds its labels' rows where it labels.
  vtkVDLSClassification* table = this->Classification;
  const vdls::BrickMap& first = *this->Bricks[0];
  const size_t n = first.Min.size();
  std::vector<unsigned char> occupancy(n, 0);
  auto visible = [&](int c, int row, size_t b)
  {
    const vdls::BrickMap& bricks = *this->Bricks[c];
    if (!(bricks.Max[b] >= bricks.Min[b]))
    {
      return false; // no finite voxel
    }
    return table->AnyVisible(row, bricks.Min[b] * valueScale[0] + valueScale[1],
      bricks.Max[b] * valueScale[0] + valueScale[1]);
  };
  for (size_t b = 0; b < n; ++b)
  {
    bool shows = false;
    switch (f.ComponentMode)
    {
      case vtkVDLSClassification::INDEPENDENT:
        for (int c = 0; c < f.Components && !shows; ++c)
        {
          shows = f.Property->GetComponentWeight(c) > 0.0 && visible(c, c, b);
        }
        break;
      case vtkVDLSClassification::LA:
      case vtkVDLSClassification::RGBA:
        shows = visible(f.Components - 1, 1, b);
        break;
      default:
        shows = visible(0, 0, b);
        if (!shows && f.MaskMode == vtkVDLSLayerPass::MASK_LABEL && this->MaskBlendFactor > 0.0f &&
          this->MaskBricks->Max[b] >= 1.0 && first.Max[b] >= first.Min[b])
        {
          shows = table->AnyLabelVisible(first.Min[b] * valueScale[0] + valueScale[1],
            first.Max[b] * valueScale[0] + valueScale[1]);
        }
        break;
    }
    if (shows && f.MaskMode == vtkVDLSLayerPass::MASK_BINARY)
    {
      shows = this->MaskBricks->Max[b] > 0.0;
    }
    occupancy[b] = shows ? 255 : 0;
  }
  if (!this->Occupancy)
  {
    this->Occupancy = vtkSmartPointer<vtkTextureObject>::New();
  }
  this->Occupancy->SetContext(f.Context);
  this->Occupancy->ReleaseGraphicsResources(f.Context);
  this->Occupancy->SetInternalFormat(GL_R8);
  this->Occupancy->SetFormat(GL_RED);
  this->Occupancy->SetDataType(GL_UNSIGNED_BYTE);
  this->Occupancy->SetMinificationFilter(vtkTextureObject::Nearest);
  this->Occupancy->SetMagnificationFilter(vtkTextureObject::Nearest);
  this->Occupancy->SetWrapS(vtkTextureObject::ClampToEdge);
  this->Occupancy->SetWrapT(vtkTextureObject::ClampToEdge);
  this->Occupancy->SetWrapR(vtkTextureObject::ClampToEdge);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  const auto& nb = first.Bricks;
  if (!this->Occupancy->Create3DFromRaw(
        nb[0], nb[1], nb[2], 1, VTK_UNSIGNED_CHAR, const_cast<unsigned char*>(occupancy.data())))
  {
    return nullptr;
  }
  this->OccupancyBuiltFor = key;
  this->OccupancyBytes = occupancy;
  ++this->OccupancyBuilds;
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


bool vtkVDLSVolumeMapper::BoxesKey::operator==(const BoxesKey& o) const
{
  return Budget == o.Budget && ValueScale[0] == o.ValueScale[0] &&
    ValueScale[1] == o.ValueScale[1] && NativeOpacity == o.NativeOpacity &&
    TableBuild == o.TableBuild;
}

bool vtkVDLSVolumeMapper::OccupancyKey::operator==(const OccupancyKey& o) const
{
  return TableBuild == o.TableBuild && BrickSize == o.BrickSize && MaskMode == o.MaskMode &&
    MaskBlend == o.MaskBlend && Weights == o.Weights;
}

void vtkVDLSVolumeMapper::Render(vtkRenderer* ren, vtkVolume* vol)
{
  this->InvokeEvent(vtkCommand::VolumeMapperRenderStartEvent, nullptr);
  const auto start = std::chrono::steady_clock::now();
  this->NumberOfSamplesLastRender = 0;
  this->NumberOfPassesLastRender = 0;
  this->NumberOfLayersLastRender = 0;
  this->NumberOfProxyBoxesLastRender = 0;
  this->HullLastRender = HULL_NONE;
  this->NumberOfRayFragmentsLastRender = 0;
  this->NumberOfQuadtreeNodesLastRender = 0;
  this->NumberOfPartitionsLastRender = 0;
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

void vtkVDLSVolumeMapper::ChooseForTarget(vtkRenderer* ren, vtkVolume* vol, Frame& f)
{
  if (f.Blend != vtkVDLSLayerPass::COMPOSITE || f.Components != 1 || f.CellData ||
    f.Transfer2DMode != vtkVDLSLayerPass::TF2D_NONE || f.MaskMode == vtkVDLSLayerPass::MASK_LABEL)
  {
    this->WarnOnce("TargetError",
      "TargetError is for composite blending of one component of point data with 1D "
      "transfer functions (no label map): SampleDistance and PreIntegration are used.");
    return;
  }
  // Distances in the smallest world spacing (VTK's automatic sample distance).
  double spacing = VTK_DOUBLE_MAX;
  for (int a = 0; a < 3; ++a)
  {
    spacing = std::min(spacing, glm::length(f.Rays.IndexToWorldLinear[a]));
  }
  const std::array<vtkMTimeType, 6> key{ { f.Scalars->GetMTime(), f.Property->GetMTime(),
    f.Input->GetMTime(), vol->GetMatrix()->GetMTime(), static_cast<vtkMTimeType>(f.Blend),
    static_cast<vtkMTimeType>(f.Viewport[2]) << 32 | static_cast<vtkMTimeType>(f.Viewport[3]) } };
  if (key != this->TargetKey || this->TargetFor != this->TargetError)
  {
    if (!this->AccuracyTarget)
    {
      this->AccuracyTarget = vtkSmartPointer<vtkVDLSAccuracyTarget>::New();
    }
    vtkVDLSAccuracyTarget::Scene scene;
    scene.Scalars = f.Scalars;
    scene.Dims = f.Dims;
    scene.ValueScale[0] = f.ValueScale[0];
    scene.ValueScale[1] = f.ValueScale[1];
    scene.Property = f.Property;
    scene.Rays = &f.Rays;
    scene.Box = f.Box;
    ren->GetBackground(scene.Background);
    scene.MeanSpacing = spacing;
    scene.Width = f.Viewport[2];
    scene.Height = f.Viewport[3];
    vtkVDLSAccuracyTarget::Choice choice;
    if (!this->AccuracyTarget->Choose(scene, this->TargetError, choice))
    {
      this->WarnOnce(
        "TargetError", "TargetError: this scalar type cannot be modelled; SampleDistance is used.");
      return;
    }
    if (!choice.Reached)
    {
      std::ostringstream text;
      text << std::fixed << std::setprecision(1) << "TargetError " << this->TargetError
           << " dB is beyond this scene's reach: the finest setting is estimated at "
           << choice.EstimatedPSNR << " dB.";
      this->WarnOnce("TargetError", text.str());
    }
    this->TargetKey = key;
    this->TargetFor = this->TargetError;
    this->TargetDistance = choice.SampleDistance / spacing;
    this->TargetPreIntegration = choice.PreIntegration;
    this->TargetEstimate = choice.EstimatedPSNR;
  }
  f.SampleDistance = this->TargetDistance * spacing;
  f.PreIntegration = this->TargetPreIntegration;
  f.Target = true;
  this->EstimatedErrorLastRender = this->TargetEstimate;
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
  f.Scalars = this->ReduceComponents(f.Scalars, vol);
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
  if (!this->CheckSettings(ren, vol, f) || !this->SetUpData(vol, f))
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
  f.PreIntegration = this->PreIntegration;
  this->EstimatedErrorLastRender = 0.0;
  if (this->TargetError > 0.0)
  {
    this->ChooseForTarget(ren, vol, f);
  }
  // Interaction: the renderer's time budget for the volume decides how coarse this frame is.
  const double isd = f.Target          ? 1.0
    : this->ImageSampleDistance > 0.0f ? this->ImageSampleDistance
                                       : 1.0;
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
  if (!this->UpdateTables(vol, f))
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
  if (this->VTKCompatibleIntegerScaling)
  {
    f.ValueScale[0] = IntegerScale(f.Scalars->GetDataType());
  }
  this->UpdateTimeSeries(ren, f);
  return true;
}

void vtkVDLSVolumeMapper::UpdateTimeSeries(vtkRenderer* ren, Frame& f)
{
  // (A selection pass and the later stages of depth peeling draw the same frame again.)
  const bool counts = !ren->GetSelector() && f.PeelStage <= vtkVDLSPeelPass::INITIALIZING_DEPTH;
  this->TimeSeries->SetSettleFrames(this->TimeSeriesSettleFrames);
  const bool light = this->TimeSeries->Frame({ f.Scalars, f.Scalars->GetMTime() }, counts);
  f.PlaybackLight = this->TimeSeriesAdaptive && light;
  this->TimeSeriesPlaybackLastRender = f.PlaybackLight;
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
  // The regions are of one component; a label map can show what the opacity hides (a
  // binary mask only hides: the scalars' hull stays a bound).
  if (!this->SpaceLeaping || f.Scalars != f.Input->GetPointData()->GetScalars() ||
    f.Blend != vtkVDLSLayerPass::COMPOSITE || f.Components > 1 ||
    f.MaskMode == vtkVDLSLayerPass::MASK_LABEL)
  {
    return true;
  }
  bool ready = false;
  if (f.PlaybackLight)
  {
    this->Regions->Abort(); // regions of a step would come too late to pay back
  }
  else if (!this->UpdateVisibleBoxes(vol, f, ready))
  {
    return false;
  }
  // Interpolation can make a sample between voxels of invisible regions visible (an opacity
  // peak between two values): the visible bricks that no box holds whole join the hull.
  if (!this->UpdateOccupancy(f))
  {
    return true; // without the bricks the boxes are no bound: no hull
  }
  if (!ready)
  {
    // Regions being computed in the background, or left out for a playback's step: the hull
    // of the visible bricks.
    const std::array<int, 2> built{ { this->OccupancyBuilds, this->SpaceLeapingBoxBudget } };
    if (built != this->BrickHullFor)
    {
      this->BrickHull =
        this->Bricks[0]->Hull(this->OccupancyBytes, f.Dims, this->SpaceLeapingBoxBudget);
      this->BrickHullFor = built;
    }
    f.Hull.assign(this->BrickHull.begin(), this->BrickHull.end());
    f.HullKind = HULL_BRICKS;
  }
  else
  {
    const std::array<int, 2> built{ { this->VisibleBoxesBuilds, this->OccupancyBuilds } };
    if (built != this->HullBricksFor)
    {
      this->HullBricks =
        this->Bricks[0]->Uncovered(this->OccupancyBytes, f.Dims, this->VisibleBoxes);
      this->HullBricksFor = built;
    }
    f.Hull.assign(this->VisibleBoxes.begin(), this->VisibleBoxes.end());
    f.Hull.insert(f.Hull.end(), this->HullBricks.begin(), this->HullBricks.end());
    f.HullKind = HULL_REGIONS;
  }
  if (f.Hull.empty())
  {
    return false; // the transfer function leaves nothing visible
  }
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
  this->HullLastRender = f.Hull.empty() ? HULL_NONE : f.HullKind;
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

bool vtkVDLSVolumeMapper::SetUpMaskAndSecondArray(Frame& f)
{
  vtkVDLSLayerPass::Settings& s = f.Settings;
  s.MaskVolume = nullptr;
  s.YAxis = nullptr;
  std::string error;
  if (f.MaskScalars)
  {
    // Read at the nearest voxel (as VTK's mapper loads masks).
    if (!this->MaskVolume->Update(f.Context, this->MaskInput, f.MaskScalars, error))
    {
      vdlsErrorOnce("MaskInput: " << error << ".");
      return false;
    }
    s.MaskVolume = this->MaskVolume->GetTexture();
    s.MaskVolume->SetMinificationFilter(vtkTextureObject::Nearest);
    s.MaskVolume->SetMagnificationFilter(vtkTextureObject::Nearest);
    const double* md = this->MaskVolume->GetValueToData();
    s.MaskToData[0] = static_cast<float>(md[0]);
    s.MaskToData[1] = static_cast<float>(md[1]);
  }
  else
  {
    this->MaskVolume->ReleaseGraphicsResources(f.Context);
  }
  if (f.YAxisScalars)
  {
    if (!this->YAxisVolume->Update(f.Context, f.Input, f.YAxisScalars, error, true, f.CellData))
    {
      vdlsErrorOnce("Transfer2DYAxisArray: " << error << ".");
      return false;
    }
    s.YAxis = this->YAxisVolume->GetTexture();
    // The second coordinate: the array normalised over its range (VTK's integer scaling).
    const double scale =
      this->VTKCompatibleIntegerScaling ? IntegerScale(f.YAxisScalars->GetDataType()) : 1.0;
    const double* yd = this->YAxisVolume->GetValueToData();
    const std::array<double, 2> r = OrderedRange(this->YAxisVolume->GetDataRange());
    s.YToUnit[0] = static_cast<float>(yd[0] * scale / (r[1] - r[0]));
    s.YToUnit[1] = static_cast<float>((yd[1] * scale - r[0]) / (r[1] - r[0]));
  }
  else
  {
    this->YAxisVolume->ReleaseGraphicsResources(f.Context);
  }
  return true;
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
  vtkVDLSClassification* table = this->Classification;
  s.GradientOpacity = table->GetGradientOpacityTable() != nullptr &&
    f.Transfer2DMode == vtkVDLSLayerPass::TF2D_NONE &&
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
  s.Components = f.Components;
  s.ComponentMode = f.ComponentMode;
  s.TableRows = table->GetNumberOfRows();
  s.GradientRows = std::max(1, table->GetNumberOfGradientRows());
  s.MaskMode = f.MaskMode;
  s.Transfer2DMode = f.Transfer2DMode;
  if (!this->SetUpMaskAndSecondArray(f))
  {
    return false;
  }
  // (Over point scalars of one component: maximum and minimum skip the bricks that cannot
  // beat the ray's extreme, additive the transparent ones, without a region test or mask,
  // whose skipped samples it would count.)
  if (this->BrickSkipping && !f.CellData && f.Components == 1 &&
    (blend == vtkVDLSLayerPass::MAXIMUM || blend == vtkVDLSLayerPass::MINIMUM))
  {
    s.Extremes = this->UpdateExtremes(f, s.GlobalExtreme);
    s.BrickSize = static_cast<float>(this->BrickSize);
  }
  // Average (VTK's: opacity x value over the samples in AverageIPScalarRange) too, when that
  // range holds every value, so that a transparent brick's samples each add 0 and count 1;
  // not the plain mean, which adds the transparent samples' values.
  // (The range is tested on the data values as the shader sees them: VTK's integer scaling.)
  const double* dataRange = this->Volume->GetDataRange(0);
  const std::array<double, 2> scaled = OrderedRange(std::array<double, 2>{
    { dataRange[0] * f.ValueScale[0] + f.ValueScale[1],
      dataRange[1] * f.ValueScale[0] +
        f.ValueScale[1] } }.data());
  const bool averageCounts = blend == vtkVDLSLayerPass::AVERAGE && !this->PlainMean &&
    this->AverageIPScalarRange[0] <= scaled[0] && this->AverageIPScalarRange[1] >= scaled[1];
  const bool additiveBricks = (blend == vtkVDLSLayerPass::ADDITIVE || averageCounts) &&
    f.Components == 1 && !f.Clip.NeedsRegionTest && f.MaskMode == vtkVDLSLayerPass::MASK_NONE;
  if (this->BrickSkipping && (blend == vtkVDLSLayerPass::COMPOSITE || additiveBricks) &&
    !f.CellData)
  {
    s.Occupancy = this->UpdateOccupancy(f);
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
  const bool preIntegrated =
    blend == vtkVDLSLayerPass::COMPOSITE && table->GetPreIntegrated() != nullptr;
  // (One component: the atlas holds one value and gradient per voxel.)
  if (this->PrecomputedGradients && blend == vtkVDLSLayerPass::COMPOSITE &&
    (s.Shade || s.GradientOpacity || f.Transfer2DMode == vtkVDLSLayerPass::TF2D_GRADIENT) &&
    !f.CellData && f.Components == 1)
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
    // Within the memory budget: the plain texture's bytes (unless pre-integration keeps it
    // beside the atlas) and the extra allowed, less the brick textures held beside it.
    const double voxels = static_cast<double>(d[0]) * d[1] * d[2];
    const double plain =
      preIntegrated ? 0.0 : vtkVDLSVolumeTexture::BytesPerValue(f.Scalars->GetDataType());
    const double budget = voxels * (plain + this->MaximumExtraVolumeBytesPerVoxel) -
      (this->Occupancy ? static_cast<double>(visible.size()) : 0.0);
    std::string error;
    bool overBudget = false;
    if (this->GradientAtlas->Update(f.Context, f.Scalars, d, this->Volume->GetValueToData(), b,
          visible, this->CompactGradients, budget, overBudget, error))
    {
      const vdls::GradientAtlas& layout = this->GradientAtlas->GetLayout();
      s.Pages = this->GradientAtlas->GetPages();
      s.Atlas = this->GradientAtlas->GetAtlas();
      s.AtlasValues = this->GradientAtlas->GetValues();
      s.Occupancy = nullptr; // the pages say which bricks are empty
      s.AtlasValueScale = layout.ValueScale();
      s.AtlasPacked = layout.Quantised();
      s.AtlasGrid[0] = static_cast<float>(layout.Grid[0]);
      s.AtlasGrid[1] = static_cast<float>(layout.Grid[1]);
      s.BrickSize = static_cast<float>(b);
      for (int a = 0; a < 3; ++a)
      {
        s.InvAtlasDims[a] = 1.0f / static_cast<float>(layout.Dims[a]);
        s.MaxIndex[a] = static_cast<float>(d[a] - 1);
      }
    }
    else if (!overBudget)
    {
      this->WarnOnce("PrecomputedGradients", "Gradients computed on the fly: " + error + ".");
    }
  }
  this->GradientAtlasUsedLastRender = s.Atlas != nullptr;
  // Each volume texture only while the passes read it (pre-integration reads the segment
  // ends in skipped bricks from the volume texture).
  if (!s.Atlas)
  {
    this->GradientAtlas->ReleaseGraphicsResources(f.Context);
  }
  if (s.Atlas && !preIntegrated)
  {
    this->Volume->ReleaseTexture();
    this->Partitions->ReleaseGraphicsResources(f.Context);
  }
  else if (!this->SetUpVolumeTexture(f))
  {
    return false;
  }
  s.ColorTable = table->GetColorTable();
  s.GradientOpacityTable = table->GetGradientOpacityTable();
  s.LabelTable = f.MaskMode == vtkVDLSLayerPass::MASK_LABEL ? table->GetLabelTable() : nullptr;
  s.LabelGradientTable =
    f.MaskMode == vtkVDLSLayerPass::MASK_LABEL ? table->GetLabelGradientOpacityTable() : nullptr;
  s.LabelRows = static_cast<float>(table->GetNumberOfLabelRows());
  s.MaskBlend = static_cast<float>(std::min(1.0f, std::max(0.0f, this->MaskBlendFactor)));
  s.Transfer2DTable = table->GetTransfer2D();
  s.PreIntegrated = preIntegrated ? table->GetPreIntegrated() : nullptr;
  s.PreIntegratedCentroids =
    preIntegrated && (s.Shade || s.GradientOpacity) ? table->GetPreIntegratedCentroids() : nullptr;
  if (s.PreIntegrated)
  {
    // The 1D table's coordinate (the normalised value) -> the segment table's texel centres.
    const double n = table->GetPreIntegratedEntries();
    s.PreIntegratedMap[0] = static_cast<float>((n - 1.0) / n);
    s.PreIntegratedMap[1] = static_cast<float>(0.5 / n);
  }
  f.VolumeFilter = prop->GetInterpolationType() == VTK_LINEAR_INTERPOLATION
    ? vtkTextureObject::Linear
    : vtkTextureObject::Nearest;
  for (vtkTextureObject* t : { s.Volume, s.Atlas, s.AtlasValues, s.YAxis })
  {
    if (t)
    {
      t->SetMinificationFilter(f.VolumeFilter);
      t->SetMagnificationFilter(f.VolumeFilter);
    }
  }
  // One texel per point, or per cell (a cell spans one index unit).
  int texels[3];
  vtkVDLSVolumeTexture::TexelDims(f.Dims, f.CellData, texels);
  for (int a = 0; a < 3; ++a)
  {
    s.InvDims[a] = static_cast<float>(1.0 / texels[a]);
  }
  // Texture value -> data value -> table coordinate (the normalised value, as VTK).
  // Per component: over the range of the row it is classified by (RGBA's colours over
  // their own ranges).
  for (int c = 0; c < f.Components; ++c)
  {
    const double* vd = this->Volume->GetValueToData(c);
    const double v0 = vd[0] * f.ValueScale[0], v1 = vd[1] * f.ValueScale[0] + f.ValueScale[1];
    const bool direct = f.ComponentMode == vtkVDLSClassification::RGBA && c < 3;
    const int row = c == f.Components - 1 ? table->GetOpacityRow(c) : table->GetColorRow(c);
    const std::array<double, 2> range =
      OrderedRange(direct ? this->Volume->GetDataRange(c) : table->GetRowRange(row));
    const double lo = range[0], hi = range[1];
    s.ToDataScale[c] = static_cast<float>(v0);
    s.ToTableScale[c] = static_cast<float>(v0 / (hi - lo));
    s.ToTableBias[c] = static_cast<float>((v1 - lo) / (hi - lo));
    s.Weights[c] = static_cast<float>(prop->GetComponentWeight(c));
    if (c == 0)
    {
      s.ValueToData[0] = static_cast<float>(v0);
      s.ValueToData[1] = static_cast<float>(v1);
      s.ValueToTable[0] = s.ToTableScale[0];
      s.ValueToTable[1] = s.ToTableBias[0];
    }
  }
  return true;
}

bool vtkVDLSVolumeMapper::SetUpVolumeTexture(Frame& f)
{
  vtkVDLSLayerPass::Settings& s = f.Settings;
  int dims[3];
  vtkVDLSVolumeTexture::TexelDims(f.Dims, f.CellData, dims);
  const int contextSize = vtkTextureObject::GetMaximumTextureSize3D(f.Context);
  int maxSize = contextSize > 0 ? contextSize : VTK_INT_MAX;
  if (this->MaximumTextureSize > 0)
  {
    maxSize = std::min(maxSize, this->MaximumTextureSize);
  }
  const double budget = this->MaximumVolumeTextureBytes > 0.0
    ? this->MaximumVolumeTextureBytes
    : this->MaxMemoryFraction * vtkVDLSPartitionedVolume::ContextTextureMemory();
  const int bytes = vtkVDLSVolumeTexture::BytesPerValue(f.Scalars->GetDataType()) * f.Components;
  // Borders: interpolation and central differences (2 texels) and the neighbouring sample a
  // segment reads across a boundary (a step in texels: the sample distance through the
  // inverse of index -> world, bounded by its Frobenius norm).
  const glm::dmat3 toIndex = glm::inverse(glm::dmat3(f.IndexToWorld));
  double norm = 0.0;
  for (int c = 0; c < 3; ++c)
  {
    norm += glm::dot(toIndex[c], toIndex[c]);
  }
  const double step = f.SampleDistance * std::sqrt(norm);
  const int border = 3 + static_cast<int>(std::ceil(std::min(step, 1e6)));
  std::string error;
  const int n = this->Partitions->Plan(dims, bytes, maxSize, budget, border, error);
  this->NumberOfPartitionsLastRender = n;
  if (n == 0)
  {
    vdlsErrorOnce("Cannot render: " << error << ".");
    return false;
  }
  if (n == 1)
  {
    this->Partitions->ReleaseGraphicsResources(f.Context);
    if (!this->Volume->Update(f.Context, f.Input, f.Scalars, error, true, f.CellData))
    {
      vdlsErrorOnce("Cannot render: " << error << ".");
      return false;
    }
    s.Volume = this->Volume->GetTexture();
    return true;
  }
  // Partitions: each pass's texture is set partition by partition (DrawLayerPasses).
  this->Volume->ReleaseTexture();
  if (f.YAxisScalars)
  {
    vdlsErrorOnce("Cannot render: Transfer2DYAxisArray with a volume drawn by partitions ("
      << n << ", over the texture size or memory budget) is not supported.");
    return false;
  }
  s.Partitioned = true;
  s.Volume = nullptr;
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
  // Table coordinate (|g| mean spacing - r0) / (r1 - r0) = (|g| - y) x, per gradient row.
  vtkVDLSClassification* table = this->Classification;
  for (int c = 0; c < f.Components && table->GetNumberOfGradientRows() > 0; ++c)
  {
    const int row = f.ComponentMode == vtkVDLSClassification::INDEPENDENT ? c : 0;
    const double* gr = table->GetGradientRange(row);
    double x = meanSpacing / (gr[1] - gr[0]);
    if ((f.ComponentMode == vtkVDLSClassification::LA ||
          f.ComponentMode == vtkVDLSClassification::RGBA) &&
      this->GradientOpacityRangeType != NATIVE)
    {
      // VTK's: the first component's gradient over a quarter of its own range, read in a
      // table over a quarter of the last component's.
      const std::array<double, 2> first = OrderedRange(this->Volume->GetDataRange(0));
      const std::array<double, 2> last = OrderedRange(this->Volume->GetDataRange(f.Components - 1));
      x *= (last[1] - last[0]) / (first[1] - first[0]);
    }
    s.GradientScale[c] = static_cast<float>(x);
    s.GradientOffset[c] = static_cast<float>(gr[0] / meanSpacing);
    if (c == 0)
    {
      s.GradientRange[0] = s.GradientScale[0];
      s.GradientRange[1] = s.GradientOffset[0];
    }
  }
  if (f.MaskMode == vtkVDLSLayerPass::MASK_LABEL)
  {
    // The label gradient-opacity rows span [0, a quarter of the first row's range].
    const double* r = table->GetRowRange(0);
    s.LabelGradientScale = static_cast<float>(meanSpacing / (0.25 * (r[1] - r[0])));
  }
  ToFloat3x3(f.Rays.GradientIndexToView, s.GradientToView);
  ToFloat3x3(f.Rays.IndexToViewLinear, s.IndexToView);
  const glm::dvec4 origin = f.Rays.WorldToView * f.Rays.IndexToWorld * glm::dvec4(0, 0, 0, 1);
  for (int c = 0; c < 3; ++c)
  {
    s.IndexToViewOrigin[c] = static_cast<float>(origin[c]);
  }
  s.FinalColor[0] = this->FinalColorWindow != 0.0f ? this->FinalColorWindow : 1.0f;
  s.FinalColor[1] = this->FinalColorLevel;
  bool specular = false;
  for (int c = 0; c < 4; ++c)
  {
    // Independent components shade with their own coefficients; the others with the first's.
    const int k = f.ComponentMode == vtkVDLSClassification::INDEPENDENT ? c : 0;
    s.Shading[c][0] = static_cast<float>(prop->GetAmbient(k));
    s.Shading[c][1] = static_cast<float>(prop->GetDiffuse(k));
    s.Shading[c][2] = static_cast<float>(prop->GetSpecular(k));
    s.Shading[c][3] = static_cast<float>(prop->GetSpecularPower(k));
    specular = specular || (c < f.Components && s.Shading[c][2] > 0.0f);
  }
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
      s.Specular = s.Specular || (specular && s.LightSpecular.back() != 0.0f);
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
  // Maximum and minimum intensity with the bricks' extremes are one segment too: their
  // coarse bound then covers the whole ray, and nothing (no early termination) needs passes.
  const bool oneSegment = s.PickMode != vtkVDLSLayerPass::PICK_NONE || s.DepthImage ||
    f.Blend == vtkVDLSLayerPass::SLICE || s.Extremes;
  if (s.Extremes && this->LayersPerPass != DefaultLayersPerPass)
  {
    this->WarnOnce("LayersPerPass",
      "LayersPerPass is not used by maximum and minimum intensity with BrickSkipping: each ray "
      "is drawn as one segment.");
  }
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
  // A volume drawn by partitions: every pass of each partition in turn, front to back (back
  // to front when compositing so), each ray's samples thus in order.
  std::vector<int> order{ -1 };
  if (s.Partitioned)
  {
    const glm::dmat4 viewToIndex = glm::inverse(f.IndexToWorld) * glm::inverse(f.WorldToView);
    const glm::dvec4 eye = viewToIndex * glm::dvec4(0.0, 0.0, 0.0, 1.0);
    const glm::dvec4 dir = viewToIndex * glm::dvec4(0.0, 0.0, -1.0, 0.0);
    const double e[3] = { eye.x / eye.w, eye.y / eye.w, eye.z / eye.w };
    const double d[3] = { dir.x, dir.y, dir.z };
    const bool parallel = f.ViewToClip[2][3] == 0.0;
    order = vdls::VisibilityOrder(this->Partitions->GetPartitions(), e, d, parallel);
    if (s.BackToFront && f.Blend == vtkVDLSLayerPass::COMPOSITE)
    {
      std::reverse(order.begin(), order.end());
    }
    if (s.PickMode >= vtkVDLSLayerPass::PICK_CELL_LOW || s.DepthImage)
    {
      this->WarnOnce("Partitions",
        "Picking cells and RenderToImage's depth image of a volume drawn by partitions: each "
        "partition records its own first visible sample, and the last one drawn wins.");
    }
  }
  for (int part : order)
  {
    if (part >= 0)
    {
      std::string error;
      vtkTextureObject* t =
        this->Partitions->Activate(part, f.Context, f.Input, f.Scalars, f.CellData, error);
      if (!t)
      {
        vdlsErrorOnce("Cannot render partition " << part << ": " << error << ".");
        return;
      }
      t->SetMinificationFilter(f.VolumeFilter); // as the one texture's (SetUpAccelerations)
      t->SetMagnificationFilter(f.VolumeFilter);
      const vdls::Partition& pt = this->Partitions->GetPartition(part);
      const std::array<int, 3> size = pt.TextureDims();
      float inv[3], origin[3], lo[3], hi[3];
      for (int a = 0; a < 3; ++a)
      {
        inv[a] = 1.0f / static_cast<float>(size[a]);
        origin[a] = static_cast<float>(pt.TexLo[a]);
        lo[a] = static_cast<float>(std::max(pt.Lo[a], -1e30));
        hi[a] = static_cast<float>(std::min(pt.Hi[a], 1e30));
      }
      this->Layers->SetPartition(t, inv, origin, lo, hi);
    }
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
      if (part == order.front()) // every partition's passes hold the same layers: once
      {
        for (float c : live)
        {
          scheduled += std::min<double>(lpp, std::max<double>(0.0, c - first));
        }
      }
      this->Layers->DrawLayers(
        first, lpp, rects.data(), static_cast<int>(rects.size() / 4), this->RaySetup);
      ++this->NumberOfPassesLastRender;
    }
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
  this->Partitions->ReleaseGraphicsResources(window);
  this->GradientAtlas->ReleaseGraphicsResources(window);
  this->RaySetup->ReleaseGraphicsResources(window);
  this->Layers->ReleaseGraphicsResources(window);
  this->ImageTarget->ReleaseGraphicsResources(window);
  this->Peel->ReleaseGraphicsResources(window);
  this->Classification->ReleaseGraphicsResources(window);
  this->MaskVolume->ReleaseGraphicsResources(window);
  this->YAxisVolume->ReleaseGraphicsResources(window);
  for (auto* t : { &this->Depth, &this->Occupancy, &this->Extremes })
  {
    if (*t)
    {
      (*t)->ReleaseGraphicsResources(window);
    }
    *t = nullptr;
  }
  this->Superclass::ReleaseGraphicsResources(window);
}

void vtkVDLSVolumeMapper::PrintSelf(ostream& os, vtkIndent indent)
{
  // The base class prints VTK's settings (sample distances, jittering, final colour...).
  this->Superclass::PrintSelf(os, indent);
  os << indent << "GPUVolumeRayCastMapperOverridden: "
     << vtkVDLSVolumeMapper::GetGPUVolumeRayCastMapperOverridden() << "\n";
  os << indent << "LayersPerPass: " << this->LayersPerPass << "\n";
  os << indent << "VectorMode: " << this->VectorMode << "\n";
  os << indent << "VectorComponent: " << this->VectorComponent << "\n";
  os << indent << "TraversalOrder: "
     << (this->TraversalOrder == BACK_TO_FRONT ? "BackToFront" : "FrontToBack") << "\n";
  os << indent << "PlainMean: " << this->PlainMean << "\n";
  os << indent << "HalfFloatAccumulation: " << this->HalfFloatAccumulation << "\n";
  os << indent << "VTKCompatibleIntegerScaling: " << this->VTKCompatibleIntegerScaling << "\n";
  os << indent << "SpaceLeaping: " << this->SpaceLeaping << "\n";
  os << indent << "SpaceLeapingBoxBudget: " << this->SpaceLeapingBoxBudget << "\n";
  os << indent << "BackgroundSpaceLeaping: " << this->BackgroundSpaceLeaping << "\n";
  os << indent << "TimeSeriesAdaptive: " << this->TimeSeriesAdaptive << "\n";
  os << indent << "TimeSeriesSettleFrames: " << this->TimeSeriesSettleFrames << "\n";
  os << indent << "TimeSeriesPlaybackLastRender: " << this->TimeSeriesPlaybackLastRender << "\n";
  os << indent << "BrickSkipping: " << this->BrickSkipping << "\n";
  os << indent << "BrickSize: " << this->BrickSize << "\n";
  os << indent << "PrecomputedGradients: " << this->PrecomputedGradients << "\n";
  os << indent << "CompactGradients: " << this->CompactGradients << "\n";
  os << indent << "MaximumExtraVolumeBytesPerVoxel: " << this->MaximumExtraVolumeBytesPerVoxel
     << "\n";
  os << indent << "GradientAtlasUsedLastRender: " << this->GradientAtlasUsedLastRender << "\n";
  os << indent << "PreIntegration: " << this->PreIntegration << "\n";
  os << indent << "TargetError: " << this->TargetError << "\n";
  os << indent << "EstimatedErrorLastRender: " << this->EstimatedErrorLastRender << "\n";
  os << indent << "PreIntegrationLastRender: " << this->PreIntegrationLastRender << "\n";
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
  os << indent << "HullLastRender: " << this->HullLastRender << "\n";
  os << indent << "NumberOfRayFragmentsLastRender: " << this->NumberOfRayFragmentsLastRender
     << "\n";
  os << indent << "NumberOfQuadtreeNodesLastRender: " << this->NumberOfQuadtreeNodesLastRender
     << "\n";
  os << indent << "NumberOfRegionScans: " << this->NumberOfRegionScans << "\n";
  os << indent << "NumberOfTableBuilds: " << this->GetNumberOfTableBuilds() << "\n";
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
