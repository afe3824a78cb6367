// SPDX-License-Identifier: BSD-3-Clause
#include "vtkVDLSLayerPass.h"

#include "vdlsFloatTexture.h"

#include "vtkCommand.h"
#include "vtkObjectFactory.h"
#include "vtkOpenGLBufferObject.h"
#include "vtkOpenGLFramebufferObject.h"
#include "vtkOpenGLQuadHelper.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkOpenGLShaderCache.h"
#include "vtkOpenGLState.h"
#include "vtkOpenGLVertexArrayObject.h"
#include "vtkShaderProgram.h"
#include "vtkTextureObject.h"
#include "vtk_glew.h"

#include "vdlsLayerPassFS.h"
#include "vdlsProxyVS.h"
#include "vdlsResolveFS.h"
#include "vtkVDLSClassification.h"
#include "vtkVDLSRaySetupPass.h"

#include <algorithm>
#include <iomanip>
#include <sstream>
#include <utility>

vtkStandardNewMacro(vtkVDLSLayerPass);

vtkVDLSLayerPass::vtkVDLSLayerPass() = default;

vtkVDLSLayerPass::~vtkVDLSLayerPass()
{
  delete this->LayerQuad;
}

namespace
{
// The blend modes, pick modes and limits the shaders name, from their C++ definitions.
std::string Constants()
{
  using P = vtkVDLSLayerPass;
  std::ostringstream d;
  d << std::scientific << std::setprecision(9);
  const std::pair<const char*, int> names[] = { { "BLEND_COMPOSITE", P::COMPOSITE },
    { "BLEND_MAXIMUM", P::MAXIMUM }, { "BLEND_MINIMUM", P::MINIMUM },
    { "BLEND_AVERAGE", P::AVERAGE }, { "BLEND_ADDITIVE", P::ADDITIVE },
    { "BLEND_ISOSURFACE", P::ISOSURFACE }, { "BLEND_SLICE", P::SLICE },
    { "PICK_COLOR", P::PICK_COLOR }, { "PICK_CELL_LOW", P::PICK_CELL_LOW },
    { "PICK_CELL_HIGH", P::PICK_CELL_HIGH } };
  for (const auto& n : names)
  {
    d << "#define VDLS_" << n.first << " " << n.second << "\n";
  }
  d << "#define VDLS_DIRECTIONAL_LIGHT " << P::DIRECTIONAL_LIGHT << "\n"
    << "#define VDLS_HEADLIGHT " << P::HEADLIGHT << "\n"
    << "#define VDLS_POSITIONAL_LIGHT " << P::POSITIONAL_LIGHT << "\n";
  d << "#define VDLS_MASK_BINARY " << P::MASK_BINARY << "\n"
    << "#define VDLS_MASK_LABEL " << P::MASK_LABEL << "\n"
    << "#define VDLS_TF2D_GRADIENT " << P::TF2D_GRADIENT << "\n"
    << "#define VDLS_TF2D_ARRAY " << P::TF2D_ARRAY << "\n"
    << "#define VDLS_INDEPENDENT " << vtkVDLSClassification::INDEPENDENT << "\n"
    << "#define VDLS_LA " << vtkVDLSClassification::LA << "\n"
    << "#define VDLS_RGBA " << vtkVDLSClassification::RGBA << "\n";
  d << "#define VDLS_COARSE_STRIDE " << P::CoarseStride << "\n";
  d << "#define VDLS_PICK_ALPHA " << P::PickAlpha << "\n"
    << "#define VDLS_NO_VALUE " << P::NoValue << "\n";
  return d.str();
}

// The lights' kinds as a GLSL array constructor (compile-time: the light loop unrolls).
std::string LightKinds(const std::vector<int>& kinds)
{
  std::ostringstream d;
  d << "int[VDLS_LIGHT_SLOTS](";
  for (size_t l = 0; l < std::max<size_t>(1, kinds.size()); ++l)
  {
    d << (l ? ", " : "") << (l < kinds.size() ? kinds[l] : 0);
  }
  d << ")";
  return d.str();
}

std::string MakeDefines(const vtkVDLSLayerPass::Settings& s)
{
  const bool pick = s.PickMode != vtkVDLSLayerPass::PICK_NONE;
  std::ostringstream d;
  d << Constants() << "#define VDLS_BLEND " << s.BlendMode
    << "\n"
    // (Back to front orders composite only: the other blends sum or take extremes, their
    // loops and brick skips run front to back whatever the setting.)
    << "#define VDLS_BACK_TO_FRONT "
    << (s.BackToFront && s.BlendMode == vtkVDLSLayerPass::COMPOSITE ? 1 : 0) << "\n"
    << "#define VDLS_SHADE " << (s.Shade ? 1 : 0) << "\n"
    << "#define VDLS_GRADIENT_OPACITY " << (s.GradientOpacity ? 1 : 0) << "\n"
    << "#define VDLS_PLAIN_MEAN " << (s.PlainMean ? 1 : 0) << "\n"
    << "#define VDLS_TERMINATION " << (s.EarlyRayTermination ? 1 : 0) << "\n"
    << "#define VDLS_COUNT 1\n"
    << "#define VDLS_BRICKS " << (s.Occupancy ? 1 : 0) << "\n"
    << "#define VDLS_EXTREMES " << (s.Extremes ? 1 : 0) << "\n"
    << "#define VDLS_ATLAS " << (s.Atlas ? 1 : 0) << "\n"
    << "#define VDLS_ATLAS_PACKED " << (s.AtlasPacked ? 1 : 0) << "\n"
    << "#define VDLS_ATLAS_SPLIT " << (s.Atlas && s.AtlasValues ? 1 : 0) << "\n"
    << "#define VDLS_LIGHTS " << s.NumberOfLights << "\n"
    << "#define VDLS_LIGHT_SLOTS " << std::max(1, s.NumberOfLights) << "\n"
    << "#define VDLS_ISO_SLOTS " << std::max(1, s.NumberOfIsoValues) << "\n"
    << "#define VDLS_REGION_TEST " << (s.RegionTest ? 1 : 0) << "\n"
    << "#define VDLS_CELL_DATA " << (s.CellData ? 1 : 0) << "\n"
    << "#define VDLS_COMPONENTS " << s.Components << "\n"
    << "#define VDLS_COMPONENT_MODE " << s.ComponentMode << "\n"
    << "#define VDLS_TABLE_ROWS " << s.TableRows << "\n"
    << "#define VDLS_GRADIENT_ROWS " << s.GradientRows << "\n"
    << "#define VDLS_MASK " << s.MaskMode << "\n"
    << "#define VDLS_LABEL_GRADIENT_OPACITY " << (s.LabelGradientTable ? 1 : 0) << "\n"
    << "#define VDLS_TF2D " << s.Transfer2DMode << "\n"
    << "#define VDLS_PREINTEGRATE "
    << (s.PreIntegrated && s.BlendMode == vtkVDLSLayerPass::COMPOSITE && s.Components == 1 ? 1 : 0)
    << "\n"
    << "#define VDLS_PARTITIONS " << (s.Partitioned ? 1 : 0) << "\n"
    << "#define VDLS_POSITIONAL " << (s.Positional ? 1 : 0) << "\n"
    << "#define VDLS_LIGHT_KINDS " << LightKinds(s.LightKinds) << "\n"
    << "#define VDLS_SPECULAR " << (s.Specular ? 1 : 0) << "\n"
    << "#define VDLS_TWO_SIDED " << (s.TwoSided ? 1 : 0) << "\n"
    << "#define VDLS_PICK " << (pick ? 1 : 0) << "\n"
    << "#define VDLS_DEPTH_IMAGE " << (s.DepthImage && !pick ? 1 : 0) << "\n"
    << "#define VDLS_RECORD " << (pick || s.DepthImage ? 1 : 0) << "\n"
    << "#define VDLS_RECORD_ALPHA " << std::scientific << std::setprecision(9)
    << (pick ? vtkVDLSLayerPass::PickAlpha : 0.0f) << "\n";
  return d.str();
}

std::string WithDefines(const char* source, const std::string& defines)
{
  std::string s = source;
  vtkShaderProgram::Substitute(s, "//VDLS::Defines", defines);
  vtkShaderProgram::Substitute(s, "//VDLS::RayStep", vtkVDLSRaySetupPass::RayStepSource());
  return s;
}
}

bool vtkVDLSLayerPass::Prepare(
  vtkOpenGLRenderWindow* context, int width, int height, const Settings& settings)
{
  if (context != this->Context)
  {
    this->ReleaseGraphicsResources(this->Context);
    this->Context = context;
  }
  this->Current = settings;
  const std::string defines = MakeDefines(settings);
  if (defines != this->Defines || !this->LayerQuad)
  {
    delete this->LayerQuad;
    const std::string layerFS = WithDefines(vdlsLayerPassFS, defines);
    this->LayerQuad = new vtkOpenGLQuadHelper(context, nullptr, layerFS.c_str(), "");
    this->ResolveSource = WithDefines(vdlsResolveFS, defines);
    this->Defines = defines;
  }
  this->ResolveProgram =
    context->GetShaderCache()->ReadyShaderProgram(vdlsProxyVS, this->ResolveSource.c_str(), "");
  if (!this->LayerQuad->Program || !this->ResolveProgram)
  {
    return false;
  }
  const bool half = settings.HalfFloat;
  if (!this->Framebuffer || width != this->Width || height != this->Height ||
    half != this->TargetHalf)
  {
    if (this->Accumulation)
    {
      this->Accumulation->ReleaseGraphicsResources(context);
    }
    this->Accumulation = vdls::MakeFloatTexture(context, width, height, 4, half, true);
    if (!this->Accumulation)
    {
      return false;
    }
    // Per-ray evaluated-sample counts, blended additively beside the accumulation: needs
    // per-target blend functions (OpenGL 4.0).
    this->CanCount = GLEW_VERSION_4_0 || GLEW_ARB_draw_buffers_blend;
    if (this->Counts)
    {
      this->Counts->ReleaseGraphicsResources(context);
    }
    this->Counts = vdls::MakeFloatTexture(context, width, height, 1);
    this->Framebuffer = vtkSmartPointer<vtkOpenGLFramebufferObject>::New();
    this->Framebuffer->SetContext(context);
    context->GetState()->PushFramebufferBindings();
    this->Framebuffer->Bind();
    this->Framebuffer->AddColorAttachment(0, this->Accumulation);
    this->Framebuffer->AddColorAttachment(1, this->Counts);
    context->GetState()->PopFramebufferBindings();
    this->Width = width;
    this->Height = height;
    this->TargetHalf = half;
    if (this->OpacitySoFar)
    {
      this->OpacitySoFar->ReleaseGraphicsResources(context);
      this->OpacitySoFar = nullptr;
    }
  }
  if (settings.EarlyRayTermination && !this->OpacitySoFar)
  {
    std::vector<float> zeros(static_cast<size_t>(width) * height, 0.0f);
    this->OpacitySoFar =
      vdls::MakeFloatTexture(context, width, height, 1, false, false, zeros.data());
    if (!this->OpacitySoFar)
    {
      return false;
    }
  }
  return true;
}

void vtkVDLSLayerPass::ReadAlpha(const int rect[4], std::vector<float>& alpha)
{
  const int w = rect[2] - rect[0], h = rect[3] - rect[1];
  std::vector<float> rgba(static_cast<size_t>(w) * h * 4);
  vtkOpenGLState* state = this->Context->GetState();
  state->PushReadFramebufferBinding();
  this->Framebuffer->Bind(GL_READ_FRAMEBUFFER);
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(rect[0], rect[1], w, h, GL_RGBA, GL_FLOAT, rgba.data());
  state->PopReadFramebufferBinding();
  alpha.resize(static_cast<size_t>(w) * h);
  for (size_t i = 0; i < alpha.size(); ++i)
  {
    alpha[i] = rgba[4 * i + 3];
  }
}

void vtkVDLSLayerPass::SetOpacitySoFar(const int rect[4], const std::vector<float>& alpha)
{
  if (!this->OpacitySoFar)
  {
    return;
  }
  this->OpacitySoFar->Bind();
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexSubImage2D(GL_TEXTURE_2D, 0, rect[0], rect[1], rect[2] - rect[0], rect[3] - rect[1], GL_RED,
    GL_FLOAT, alpha.data());
  this->OpacitySoFar->Deactivate();
}

double vtkVDLSLayerPass::CountEvaluatedSamples(const int rect[4])
{
  if (!this->CanCount || !this->Framebuffer)
  {
    return -1.0;
  }
  const int w = rect[2] - rect[0], h = rect[3] - rect[1];
  std::vector<float> counts(static_cast<size_t>(std::max(0, w)) * std::max(0, h));
  if (counts.empty())
  {
    return 0.0;
  }
  vtkOpenGLState* state = this->Context->GetState();
  state->PushReadFramebufferBinding();
  this->Framebuffer->Bind(GL_READ_FRAMEBUFFER);
  glReadBuffer(GL_COLOR_ATTACHMENT1);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(rect[0], rect[1], w, h, GL_RED, GL_FLOAT, counts.data());
  state->PopReadFramebufferBinding();
  double total = 0.0;
  for (float c : counts)
  {
    total += c;
  }
  return total;
}

void vtkVDLSLayerPass::Clear()
{
  vtkOpenGLState* state = this->Context->GetState();
  state->PushFramebufferBindings();
  this->Framebuffer->Bind();
  vdls::ActivateDrawBuffers(this->Framebuffer, 1);
  vtkOpenGLState::ScopedglEnableDisable scissor(state, GL_SCISSOR_TEST);
  state->vtkglDisable(GL_SCISSOR_TEST);
  const float big = this->Current.HalfFloat ? 6.0e4f : NoValue;
  const int mode = this->Current.BlendMode;
  const float v = mode == MAXIMUM ? -big : (mode == MINIMUM ? big : 0.0f);
  vdls::ActivateDrawBuffers(this->Framebuffer, 2);
  const float neutral[4] = { v, v, v, v }, zero[4] = { 0, 0, 0, 0 };
  glClearBufferfv(GL_COLOR, 0, neutral);
  glClearBufferfv(GL_COLOR, 1, zero);
  state->PopFramebufferBindings();
  if (this->OpacitySoFar)
  {
    const int all[4] = { 0, 0, this->Width, this->Height };
    this->SetOpacitySoFar(
      all, std::vector<float>(static_cast<size_t>(this->Width) * this->Height, 0.0f));
  }
}

void vtkVDLSLayerPass::SetLayerUniforms(vtkShaderProgram* p)
{
  const Settings& s = this->Current;
  if (s.Volume)
  {
    s.Volume->Activate();
    p->SetUniformi("u_volume", s.Volume->GetTextureUnit());
  }
  if (s.ColorTable)
  {
    s.ColorTable->Activate();
    p->SetUniformi("u_colorTable", s.ColorTable->GetTextureUnit());
  }
  if (s.GradientOpacity && s.GradientOpacityTable)
  {
    s.GradientOpacityTable->Activate();
    p->SetUniformi("u_gradientOpacityTable", s.GradientOpacityTable->GetTextureUnit());
  }
  if (s.PreIntegrated)
  {
    s.PreIntegrated->Activate();
    p->SetUniformi("u_preIntegrated", s.PreIntegrated->GetTextureUnit());
    p->SetUniform2f("u_preIntegratedMap", s.PreIntegratedMap);
    if (s.PreIntegratedCentroids)
    {
      s.PreIntegratedCentroids->Activate();
      p->SetUniformi("u_preIntegratedCentroids", s.PreIntegratedCentroids->GetTextureUnit());
    }
  }
  p->SetUniform3f("u_invDims", s.InvDims);
  if (s.Partitioned)
  {
    p->SetUniform3f("u_partitionOrigin", s.PartitionOrigin);
    p->SetUniform3f("u_partitionLo", s.PartitionLo);
    p->SetUniform3f("u_partitionHi", s.PartitionHi);
  }
  p->SetUniform2f("u_valueToTable", s.ValueToTable);
  p->SetUniform2f("u_valueToData", s.ValueToData);
  p->SetUniform2f("u_gradientRange", s.GradientRange);
  p->SetUniformMatrix3x3("u_gradientToView", const_cast<float*>(s.GradientToView));
  p->SetUniformMatrix3x3("u_indexToView", const_cast<float*>(s.IndexToView));
  p->SetUniformMatrix3x3("u_gradientToPhysical", const_cast<float*>(s.GradientToPhysical));
  p->SetUniform3f("u_indexToViewOrigin", s.IndexToViewOrigin);
  p->SetUniform3f("u_ambient", s.Ambient);
  p->SetUniform4fv("u_shading", s.Components, s.Shading);
  if (s.Components > 1)
  {
    p->SetUniform4f("u_toTableScale", s.ToTableScale);
    p->SetUniform4f("u_toTableBias", s.ToTableBias);
    p->SetUniform4f("u_toDataScale", s.ToDataScale);
    p->SetUniform4f("u_gradientScale", s.GradientScale);
    p->SetUniform4f("u_gradientOffset", s.GradientOffset);
    p->SetUniform4f("u_weights", s.Weights);
  }
  if (s.MaskMode != MASK_NONE && s.MaskVolume)
  {
    s.MaskVolume->Activate();
    p->SetUniformi("u_mask", s.MaskVolume->GetTextureUnit());
    p->SetUniform2f("u_maskToData", s.MaskToData);
  }
  if (s.MaskMode == MASK_LABEL && s.LabelTable)
  {
    s.LabelTable->Activate();
    p->SetUniformi("u_labelTable", s.LabelTable->GetTextureUnit());
    p->SetUniformf("u_labelRows", s.LabelRows);
    p->SetUniformf("u_maskBlend", s.MaskBlend);
    if (s.LabelGradientTable)
    {
      s.LabelGradientTable->Activate();
      p->SetUniformi("u_labelGradientTable", s.LabelGradientTable->GetTextureUnit());
      p->SetUniformf("u_labelGradientScale", s.LabelGradientScale);
    }
  }
  if (s.Transfer2DMode != TF2D_NONE && s.Transfer2DTable)
  {
    s.Transfer2DTable->Activate();
    p->SetUniformi("u_transfer2D", s.Transfer2DTable->GetTextureUnit());
  }
  if (s.Transfer2DMode == TF2D_ARRAY && s.YAxis)
  {
    s.YAxis->Activate();
    p->SetUniformi("u_yAxis", s.YAxis->GetTextureUnit());
    p->SetUniform2f("u_yToUnit", s.YToUnit);
  }
  if (s.NumberOfLights > 0)
  {
    p->SetUniform3fv("u_lightDirection", s.NumberOfLights, s.LightDirection.data());
    p->SetUniform3fv("u_lightDiffuse", s.NumberOfLights, s.LightDiffuse.data());
    p->SetUniform3fv("u_lightSpecular", s.NumberOfLights, s.LightSpecular.data());
    if (s.Positional)
    {
      p->SetUniform3fv("u_lightPosition", s.NumberOfLights, s.LightPosition.data());
      p->SetUniform3fv("u_lightSpotAxis", s.NumberOfLights, s.LightSpotAxis.data());
      p->SetUniform3fv("u_lightAttenuation", s.NumberOfLights, s.LightAttenuation.data());
      p->SetUniform1fv("u_lightConeCos", s.NumberOfLights, s.LightConeCos.data());
      p->SetUniform1fv("u_lightExponent", s.NumberOfLights, s.LightExponent.data());
    }
  }
  p->SetUniformi("u_numberOfIsoValues", s.NumberOfIsoValues);
  if (s.NumberOfIsoValues > 0)
  {
    p->SetUniform1fv("u_isoValues", s.NumberOfIsoValues, s.IsoValues.data());
  }
  if (s.RegionTest)
  {
    const float lo[3] = { s.RegionPlanes[0], s.RegionPlanes[2], s.RegionPlanes[4] };
    const float hi[3] = { s.RegionPlanes[1], s.RegionPlanes[3], s.RegionPlanes[5] };
    p->SetUniform3f("u_regionLo", lo);
    p->SetUniform3f("u_regionHi", hi);
    p->SetUniformi("u_regionFlags", s.RegionFlags);
  }
  p->SetUniform1fv("u_averageRange", 2, s.AverageRange);
  p->SetUniform3f("u_maxIndex", s.MaxIndex);
  if (s.BlendMode == SLICE)
  {
    p->SetUniform4f("u_slicePlane", s.SlicePlane);
  }
  if (s.Occupancy)
  {
    s.Occupancy->Activate();
    p->SetUniformi("u_occupancy", s.Occupancy->GetTextureUnit());
  }
  if (s.Atlas && s.Pages)
  {
    s.Pages->Activate();
    s.Atlas->Activate();
    p->SetUniformi("u_pages", s.Pages->GetTextureUnit());
    p->SetUniformi("u_atlas", s.Atlas->GetTextureUnit());
    if (s.AtlasValues)
    {
      s.AtlasValues->Activate();
      p->SetUniformi("u_atlasValues", s.AtlasValues->GetTextureUnit());
    }
    p->SetUniform3f("u_invAtlasDims", s.InvAtlasDims);
    p->SetUniformf("u_atlasValueScale", s.AtlasValueScale);
    p->SetUniform2f("u_atlasGrid", s.AtlasGrid);
  }
  if (s.Extremes)
  {
    s.Extremes->Activate();
    p->SetUniformi("u_extremes", s.Extremes->GetTextureUnit());
    p->SetUniformf("u_globalExtreme", s.GlobalExtreme);
  }
  if (s.Occupancy || s.Atlas || s.Extremes)
  {
    p->SetUniformf("u_brickSize", s.BrickSize);
  }
  if (s.EarlyRayTermination && this->OpacitySoFar)
  {
    this->OpacitySoFar->Activate();
    p->SetUniformi("u_opacitySoFar", this->OpacitySoFar->GetTextureUnit());
    p->SetUniformf("u_terminationAlpha", s.TerminationAlpha);
  }
}

void vtkVDLSLayerPass::SetPartition(vtkTextureObject* volume, const float invDims[3],
  const float origin[3], const float lo[3], const float hi[3])
{
  Settings& s = this->Current;
  s.Volume = volume;
  std::copy(invDims, invDims + 3, s.InvDims);
  std::copy(origin, origin + 3, s.PartitionOrigin);
  std::copy(lo, lo + 3, s.PartitionLo);
  std::copy(hi, hi + 3, s.PartitionHi);
}

void vtkVDLSLayerPass::DrawLayers(
  int first, int count, const int* rects, int numberOfRects, vtkVDLSRaySetupPass* rays)
{
  vtkOpenGLState* state = this->Context->GetState();
  this->Context->GetShaderCache()->ReadyShaderProgram(this->LayerQuad->Program);
  vtkShaderProgram* p = this->LayerQuad->Program;
  this->SetLayerUniforms(p);
  // Users' own uniforms (as VTK's mapper: the program in the call data), after ours.
  this->InvokeEvent(vtkCommand::UpdateShaderEvent, p);
  rays->SetRayUniforms(p);
  p->SetUniformi("u_firstLayer", first);
  p->SetUniformi("u_layerCount", count);

  state->PushFramebufferBindings();
  this->Framebuffer->Bind();
  vdls::ActivateDrawBuffers(this->Framebuffer, this->CanCount ? 2 : 1);
  vtkOpenGLState::ScopedglViewport viewport(state);
  vtkOpenGLState::ScopedglEnableDisable blend(state, GL_BLEND);
  vtkOpenGLState::ScopedglEnableDisable depthTest(state, GL_DEPTH_TEST);
  vtkOpenGLState::ScopedglEnableDisable scissor(state, GL_SCISSOR_TEST);
  vtkOpenGLState::ScopedglBlendFuncSeparate blendFunc(state);
  state->vtkglViewport(0, 0, this->Width, this->Height);
  state->vtkglDisable(GL_DEPTH_TEST);
  state->vtkglEnable(GL_BLEND);
  state->vtkglEnable(GL_SCISSOR_TEST);
  switch (this->Current.BlendMode)
  {
    case MAXIMUM:
      state->vtkglBlendEquation(GL_MAX);
      state->vtkglBlendFunc(GL_ONE, GL_ONE);
      break;
    case MINIMUM:
      state->vtkglBlendEquation(GL_MIN);
      state->vtkglBlendFunc(GL_ONE, GL_ONE);
      break;
    case AVERAGE:
    case ADDITIVE:
      state->vtkglBlendEquation(GL_FUNC_ADD);
      state->vtkglBlendFunc(GL_ONE, GL_ONE);
      break;
    default:
      state->vtkglBlendEquation(GL_FUNC_ADD);
      if (this->Current.BackToFront && this->Current.BlendMode == COMPOSITE)
      {
        state->vtkglBlendFunc(GL_ONE, GL_ONE_MINUS_SRC_ALPHA); // over
      }
      else
      {
        state->vtkglBlendFunc(GL_ONE_MINUS_DST_ALPHA, GL_ONE); // under
      }
      break;
  }
  GLint equation = GL_FUNC_ADD, srcRGB = GL_ONE, dstRGB = GL_ZERO, srcA = GL_ONE, dstA = GL_ZERO;
  if (this->CanCount)
  {
    // The sample counts add up, whatever the image's blending (reset afterwards: blend
    // state per target is global, and the state cache only knows the common one).
    glGetIntegerv(GL_BLEND_EQUATION_RGB, &equation);
    glGetIntegerv(GL_BLEND_SRC_RGB, &srcRGB);
    glGetIntegerv(GL_BLEND_DST_RGB, &dstRGB);
    glGetIntegerv(GL_BLEND_SRC_ALPHA, &srcA);
    glGetIntegerv(GL_BLEND_DST_ALPHA, &dstA);
    glBlendEquationi(1, GL_FUNC_ADD);
    glBlendFunci(1, GL_ONE, GL_ONE);
  }
  // Every rectangle (quadtree node) of the pass as two triangles of one draw: the
  // rasterization rules cover each pixel of adjacent nodes exactly once.
  std::vector<float> verts;
  verts.reserve(static_cast<size_t>(numberOfRects) * 24);
  const float sx = 2.0f / this->Width, sy = 2.0f / this->Height;
  for (int r = 0; r < numberOfRects; ++r)
  {
    const int* rect = rects + 4 * r;
    const float x0 = rect[0] * sx - 1.0f, x1 = rect[2] * sx - 1.0f;
    const float y0 = rect[1] * sy - 1.0f, y1 = rect[3] * sy - 1.0f;
    const float quad[6][2] = { { x0, y0 }, { x1, y0 }, { x1, y1 }, { x0, y0 }, { x1, y1 },
      { x0, y1 } };
    for (const auto& v : quad)
    {
      verts.insert(verts.end(), { v[0], v[1], 0.5f * (v[0] + 1.0f), 0.5f * (v[1] + 1.0f) });
    }
  }
  if (!this->RectsVAO)
  {
    this->RectsVAO = vtkSmartPointer<vtkOpenGLVertexArrayObject>::New();
    this->RectsVBO = vtkSmartPointer<vtkOpenGLBufferObject>::New();
    this->RectsVBO->SetType(vtkOpenGLBufferObject::ArrayBuffer);
  }
  this->RectsVBO->Upload(verts, vtkOpenGLBufferObject::ArrayBuffer);
  this->RectsVAO->ShaderProgramChanged();
  this->RectsVAO->Bind();
  this->RectsVAO->AddAttributeArray(
    p, this->RectsVBO, "ndCoordIn", 0, 4 * sizeof(float), VTK_FLOAT, 2, false);
  this->RectsVAO->AddAttributeArray(
    p, this->RectsVBO, "texCoordIn", 2 * sizeof(float), 4 * sizeof(float), VTK_FLOAT, 2, false);
  state->vtkglDisable(GL_SCISSOR_TEST);
  glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(verts.size() / 4));
  this->RectsVAO->Release();
  if (this->CanCount)
  {
    glBlendEquationi(1, static_cast<GLenum>(equation));
    glBlendFuncSeparatei(1, static_cast<GLenum>(srcRGB), static_cast<GLenum>(dstRGB),
      static_cast<GLenum>(srcA), static_cast<GLenum>(dstA));
  }
  state->vtkglBlendEquation(GL_FUNC_ADD);
  state->PopFramebufferBindings();
  rays->GetEntryTexture()->Deactivate();
  if (this->Current.GradientOpacity && this->Current.GradientOpacityTable)
  {
    this->Current.GradientOpacityTable->Deactivate();
  }
  if (this->Current.EarlyRayTermination && this->OpacitySoFar)
  {
    this->OpacitySoFar->Deactivate();
  }
  const Settings& c = this->Current;
  for (vtkTextureObject* t : { c.Volume, c.ColorTable, c.Occupancy, c.Extremes, c.Pages, c.Atlas,
         c.AtlasValues, c.MaskVolume, c.LabelTable, c.LabelGradientTable, c.Transfer2DTable,
         c.YAxis, c.PreIntegrated, c.PreIntegratedCentroids })
  {
    if (t)
    {
      t->Deactivate();
    }
  }
}

void vtkVDLSLayerPass::Resolve(const int viewport[4], vtkVDLSRaySetupPass* proxy)
{
  vtkOpenGLState* state = this->Context->GetState();
  this->Context->GetShaderCache()->ReadyShaderProgram(this->ResolveProgram);
  vtkShaderProgram* p = this->ResolveProgram;
  const float vp[4] = { float(viewport[0]), float(viewport[1]), float(viewport[2]),
    float(viewport[3]) };
  p->SetUniform4f("u_viewport", vp);
  this->Accumulation->Activate();
  p->SetUniformi("u_accumulation", this->Accumulation->GetTextureUnit());
  if (this->Current.ColorTable)
  {
    this->Current.ColorTable->Activate();
    p->SetUniformi("u_colorTable", this->Current.ColorTable->GetTextureUnit());
  }
  p->SetUniform2f("u_valueToTable", this->Current.ValueToTable);
  p->SetUniform2f("u_finalColor", this->Current.FinalColor);
  if (this->Current.Components > 1)
  {
    p->SetUniform4f("u_toTableScale", this->Current.ToTableScale);
    p->SetUniform4f("u_toTableBias", this->Current.ToTableBias);
    p->SetUniform4f("u_weights", this->Current.Weights);
  }
  const int pick = this->Current.PickMode;
  const bool depthImage = this->Current.DepthImage && pick == PICK_NONE;
  const bool picked = pick != PICK_NONE || depthImage; // reads the picked samples
  if (pick != PICK_NONE)
  {
    p->SetUniformi("u_pickMode", pick);
    p->SetUniform3f("u_pickColor", this->Current.PickColor);
    p->SetUniform3f("u_cellDims", this->Current.CellDims);
  }
  if (depthImage)
  {
    p->SetUniformMatrix4x4("u_indexToClip", const_cast<float*>(this->Current.IndexToClip));
    p->SetUniformi("u_clampDepthToBackface", this->Current.ClampDepthToBackface ? 1 : 0);
  }
  if (picked)
  {
    this->Counts->Activate();
    p->SetUniformi("u_pickLayers", this->Counts->GetTextureUnit());
    proxy->SetRayUniforms(p);
  }

  vtkOpenGLState::ScopedglViewport savedViewport(state);
  vtkOpenGLState::ScopedglScissor savedScissor(state); // the renderer's box, for the passes after
  vtkOpenGLState::ScopedglEnableDisable blend(state, GL_BLEND);
  vtkOpenGLState::ScopedglEnableDisable depthTest(state, GL_DEPTH_TEST);
  vtkOpenGLState::ScopedglEnableDisable scissor(state, GL_SCISSOR_TEST);
  vtkOpenGLState::ScopedglBlendFuncSeparate blendFunc(state);
  vtkOpenGLState::ScopedglDepthMask depthMask(state);
  state->vtkglViewport(viewport[0], viewport[1], viewport[2], viewport[3]);
  state->vtkglScissor(viewport[0], viewport[1], viewport[2], viewport[3]);
  state->vtkglEnable(GL_SCISSOR_TEST);
  state->vtkglDisable(GL_DEPTH_TEST);
  state->vtkglDepthMask(GL_FALSE);
  state->vtkglEnable(GL_BLEND);
  state->vtkglBlendEquation(GL_FUNC_ADD);
  // Premultiplied colour over the image; the window's alpha accumulates coverage.
  state->vtkglBlendFuncSeparate(GL_ONE, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  if (depthImage)
  {
    // RenderToImage, as VTK's mapper: the premultiplied colour and the depth written as they
    // are over the volume's box (transparent white outside it), not blended.
    state->vtkglDisable(GL_BLEND);
  }
  proxy->DrawProxy(p);
  this->Accumulation->Deactivate();
  if (this->Current.ColorTable)
  {
    this->Current.ColorTable->Deactivate();
  }
  if (picked)
  {
    for (vtkTextureObject* t : { this->Counts.Get(), proxy->GetEntryTexture() })
    {
      t->Deactivate();
    }
  }
}

size_t vtkVDLSLayerPass::GetTargetBytes() const
{
  return static_cast<size_t>(this->Width) * this->Height *
    ((this->TargetHalf ? 8 : 16) + (this->Counts ? 4 : 0) + (this->OpacitySoFar ? 4 : 0));
}

void vtkVDLSLayerPass::ReleaseGraphicsResources(vtkWindow* window)
{
  if (this->LayerQuad && window)
  {
    this->LayerQuad->ReleaseGraphicsResources(window);
  }
  delete this->LayerQuad;
  this->LayerQuad = nullptr;
  this->ResolveProgram = nullptr;
  if (this->RectsVAO)
  {
    this->RectsVAO->ReleaseGraphicsResources();
    this->RectsVBO->ReleaseGraphicsResources();
  }
  this->RectsVAO = nullptr;
  this->RectsVBO = nullptr;
  this->Defines.clear();
  if (this->Accumulation && window)
  {
    this->Accumulation->ReleaseGraphicsResources(window);
  }
  if (this->Framebuffer && window)
  {
    this->Framebuffer->ReleaseGraphicsResources(window);
  }
  for (auto* t : { &this->OpacitySoFar, &this->Counts })
  {
    if (*t && window)
    {
      (*t)->ReleaseGraphicsResources(window);
    }
    *t = nullptr;
  }
  this->Accumulation = nullptr;
  this->Framebuffer = nullptr;
  this->Width = this->Height = 0;
}
