// SPDX-License-Identifier: BSD-3-Clause
#include "vtkVDLSRaySetupPass.h"

#include "vdlsFloatTexture.h"

#include "vtkObjectFactory.h"
#include "vtkOpenGLBufferObject.h"
#include "vtkOpenGLFramebufferObject.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkOpenGLShaderCache.h"
#include "vtkOpenGLState.h"
#include "vtkOpenGLVertexArrayObject.h"
#include "vtkShaderProgram.h"
#include "vtkTextureObject.h"
#include "vtkTextureUnitManager.h"
#include "vtk_glew.h"

#include "vdlsHullFS.h"
#include "vdlsProxyVS.h"
#include "vdlsRaySetupFS.h"
#include "vdlsRayStep.h"

#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <cmath>
#include <string>

vtkStandardNewMacro(vtkVDLSRaySetupPass);

vtkVDLSRaySetupPass::vtkVDLSRaySetupPass() = default;
vtkVDLSRaySetupPass::~vtkVDLSRaySetupPass() = default;

namespace
{
void ToFloat(const glm::dmat4& m, float out[16])
{
  const double* p = glm::value_ptr(m);
  for (int i = 0; i < 16; ++i)
  {
    out[i] = static_cast<float>(p[i]);
  }
}
}

bool vtkVDLSRaySetupPass::Render(vtkOpenGLRenderWindow* context, const vdls::RayFrame& frame,
  int width, int height, double sampleDistance, int maxSamples, vtkTextureObject* depth,
  double nearNdc)
{
  vtkOpenGLState* state = context->GetState();
  if (!this->Framebuffer || width != this->Width || height != this->Height ||
    this->Entry->GetContext() != context)
  {
    this->Framebuffer = vtkSmartPointer<vtkOpenGLFramebufferObject>::New();
    this->Framebuffer->SetContext(context);
    this->Entry = vdls::MakeFloatTexture(context, width, height, 4);
    this->Width = width;
    this->Height = height;
    state->PushFramebufferBindings();
    this->Framebuffer->Bind();
    this->Framebuffer->AddColorAttachment(0, this->Entry);
    state->PopFramebufferBindings();
  }

  std::string fs = vdlsRaySetupFS;
  const std::string defines = std::string("#define VDLS_DEPTH_MS ") +
    (this->MultisampleDepth ? "1" : "0") + "\n#define VDLS_CLIP_PLANES " +
    std::to_string(this->ClipPlanes.size()) + "\n";
  vtkShaderProgram::Substitute(fs, "//VDLS::Defines", defines);
  vtkShaderProgram::Substitute(fs, "//VDLS::RayStep", vdlsRayStep);
  vtkShaderProgram* program =
    context->GetShaderCache()->ReadyShaderProgram(vdlsProxyVS, fs.c_str(), "");
  if (!program)
  {
    return false;
  }

  const vdls::Box& b = frame.IndexBox;
  if (!this->Proxy.VAO || b != this->ProxyBox)
  {
    Upload(this->Proxy, { b });
    this->ProxyBox = b;
  }
  this->IndexToClip = frame.IndexToClip;
  const bool hull = !this->HullBoxes.empty();
  if (hull && !this->RenderHull(context, width, height))
  {
    return false;
  }
  // RenderHull used another program: make the set-up program current again.
  context->GetShaderCache()->ReadyShaderProgram(program);
  program->SetUniformi("u_useHull", hull ? 1 : 0);
  program->SetUniformi("u_hullFromNear", this->EyeInside ? 1 : 0);
  if (hull)
  {
    this->HullEntry->Activate();
    this->HullExit->Activate();
    program->SetUniformi("u_hullEntry", this->HullEntry->GetTextureUnit());
    program->SetUniformi("u_hullExit", this->HullExit->GetTextureUnit());
  }

  ToFloat(frame.ClipToIndex, this->ClipToIndex);
  const double* l = glm::value_ptr(frame.IndexToWorldLinear);
  for (int i = 0; i < 9; ++i)
  {
    this->IndexToWorld[i] = static_cast<float>(l[i]);
  }
  this->SampleDistance = static_cast<float>(sampleDistance);
  this->NearNdc = static_cast<float>(nearNdc);
  this->SetRayUniforms(program, nullptr);
  const float lo[3] = { float(b[0]), float(b[2]), float(b[4]) };
  const float hi[3] = { float(b[1]), float(b[3]), float(b[5]) };
  program->SetUniform3f("u_boxLo", lo);
  program->SetUniform3f("u_boxHi", hi);
  program->SetUniformi("u_maxSamples", maxSamples);
  program->SetUniformi("u_jitter", this->Jittering ? 1 : 0);
  if (!this->ClipPlanes.empty())
  {
    std::vector<float> planes;
    for (const glm::dvec4& q : this->ClipPlanes)
    {
      planes.insert(planes.end(), { float(q.x), float(q.y), float(q.z), float(q.w) });
    }
    program->SetUniform4fv(
      "u_clipPlanes", static_cast<int>(this->ClipPlanes.size()), planes.data());
  }
  program->SetUniformi("u_useRange", this->Range ? 1 : 0);
  if (this->Range)
  {
    this->Range->Activate();
    program->SetUniformi("u_range", this->Range->GetTextureUnit());
    program->SetUniformi("u_rangeHalf", this->RangeHalf);
  }
  program->SetUniformi("u_useDepth", depth || this->MultisampleDepth ? 1 : 0);
  if (depth)
  {
    depth->Activate();
    program->SetUniformi("u_depth", depth->GetTextureUnit());
  }
  int msUnit = -1;
  if (this->MultisampleDepth)
  {
    msUnit = context->GetTextureUnitManager()->Allocate();
    state->vtkglActiveTexture(GL_TEXTURE0 + msUnit);
    glBindTexture(GL_TEXTURE_2D_MULTISAMPLE, this->MultisampleDepth);
    program->SetUniformi("u_depthMS", msUnit);
    const float dv[4] = { float(this->DepthViewport[0]), float(this->DepthViewport[1]),
      float(this->DepthViewport[2]), float(this->DepthViewport[3]) };
    program->SetUniform4f("u_depthViewport", dv);
  }

  state->PushFramebufferBindings();
  this->Framebuffer->Bind();
  vdls::ActivateDrawBuffers(this->Framebuffer, 1);
  vtkOpenGLState::ScopedglViewport viewport(state);
  vtkOpenGLState::ScopedglEnableDisable depthTest(state, GL_DEPTH_TEST);
  vtkOpenGLState::ScopedglEnableDisable blend(state, GL_BLEND);
  vtkOpenGLState::ScopedglEnableDisable scissor(state, GL_SCISSOR_TEST);
  state->vtkglViewport(0, 0, width, height);
  state->vtkglDisable(GL_SCISSOR_TEST);
  state->vtkglDisable(GL_DEPTH_TEST);
  state->vtkglDisable(GL_BLEND);
  state->vtkglClearColor(0.f, 0.f, 0.f, 0.f);
  state->vtkglClear(GL_COLOR_BUFFER_BIT);
  this->DrawProxy(program);
  state->PopFramebufferBindings();
  if (this->Range)
  {
    this->Range->Deactivate();
  }
  if (depth)
  {
    depth->Deactivate();
  }
  if (hull)
  {
    this->HullEntry->Deactivate();
    this->HullExit->Deactivate();
  }
  if (msUnit >= 0)
  {
    state->vtkglActiveTexture(GL_TEXTURE0 + msUnit);
    glBindTexture(GL_TEXTURE_2D_MULTISAMPLE, 0);
    context->GetTextureUnitManager()->Free(msUnit);
  }
  return true;
}

void vtkVDLSRaySetupPass::SetMultisampleDepth(unsigned int texture, const int viewport[4])
{
  this->MultisampleDepth = texture;
  std::copy(viewport, viewport + 4, this->DepthViewport);
}

void vtkVDLSRaySetupPass::SetHullBoxes(const std::vector<vdls::Box>& boxes, bool eyeInside)
{
  if (boxes != this->HullBoxes)
  {
    this->HullBoxes = boxes;
    this->HullChanged = true;
  }
  this->EyeInside = eyeInside;
}

void vtkVDLSRaySetupPass::Upload(Geometry& g, const std::vector<vdls::Box>& boxes)
{
  if (!g.VAO)
  {
    g.VAO = vtkSmartPointer<vtkOpenGLVertexArrayObject>::New();
    g.Vertices = vtkSmartPointer<vtkOpenGLBufferObject>::New();
    g.Vertices->SetType(vtkOpenGLBufferObject::ArrayBuffer);
    g.Indices = vtkSmartPointer<vtkOpenGLBufferObject>::New();
    g.Indices->SetType(vtkOpenGLBufferObject::ElementArrayBuffer);
  }
  // Corner c: bit 0 = x hi, bit 1 = y hi, bit 2 = z hi. Twelve triangles, outward facing.
  static const unsigned int faces[36] = { 0, 4, 6, 0, 6, 2, 1, 3, 7, 1, 7, 5, 0, 1, 5, 0, 5, 4, 2,
    6, 7, 2, 7, 3, 0, 2, 3, 0, 3, 1, 4, 5, 7, 4, 7, 6 };
  std::vector<float> corners;
  std::vector<unsigned int> indices;
  corners.reserve(24 * boxes.size());
  indices.reserve(36 * boxes.size());
  for (size_t i = 0; i < boxes.size(); ++i)
  {
    const vdls::Box& b = boxes[i];
    for (int c = 0; c < 8; ++c)
    {
      corners.push_back(static_cast<float>(b[c & 1]));
      corners.push_back(static_cast<float>(b[2 + ((c >> 1) & 1)]));
      corners.push_back(static_cast<float>(b[4 + (c >> 2)]));
    }
    for (unsigned int f : faces)
    {
      indices.push_back(static_cast<unsigned int>(8 * i) + f);
    }
  }
  g.Vertices->Upload(corners, vtkOpenGLBufferObject::ArrayBuffer);
  g.Indices->Upload(indices, vtkOpenGLBufferObject::ElementArrayBuffer);
  g.NumberOfIndices = static_cast<int>(indices.size());
}

void vtkVDLSRaySetupPass::Draw(Geometry& g, vtkShaderProgram* program, bool backFaces)
{
  vtkOpenGLState* state =
    static_cast<vtkOpenGLRenderWindow*>(this->Entry->GetContext())->GetState();
  float m[16];
  ToFloat(this->IndexToClip, m);
  program->SetUniformMatrix4x4("u_indexToClip", m);
  // Programs share the VAOs: rebind the attributes for this one.
  g.VAO->ShaderProgramChanged();
  g.VAO->Bind();
  g.VAO->AddAttributeArray(
    program, g.Vertices, "vertexMC", 0, 3 * sizeof(float), VTK_FLOAT, 3, false);
  g.Indices->Bind();
  vtkOpenGLState::ScopedglEnableDisable cull(state, GL_CULL_FACE);
  state->vtkglEnable(GL_CULL_FACE);
  state->vtkglCullFace(backFaces != this->Mirrored ? GL_FRONT : GL_BACK);
  glDrawElements(GL_TRIANGLES, g.NumberOfIndices, GL_UNSIGNED_INT, nullptr);
  state->vtkglCullFace(GL_BACK);
  g.VAO->Release();
}

bool vtkVDLSRaySetupPass::RenderHull(vtkOpenGLRenderWindow* context, int width, int height)
{
  vtkOpenGLState* state = context->GetState();
  if (!this->HullFramebuffer || static_cast<int>(this->HullExit->GetWidth()) != width ||
    static_cast<int>(this->HullExit->GetHeight()) != height ||
    this->HullExit->GetContext() != context)
  {
    this->HullEntry = vdls::MakeFloatTexture(context, width, height, 1);
    this->HullExit = vdls::MakeFloatTexture(context, width, height, 1);
    this->HullFramebuffer = vtkSmartPointer<vtkOpenGLFramebufferObject>::New();
    this->HullFramebuffer->SetContext(context);
    state->PushFramebufferBindings();
    this->HullFramebuffer->Bind();
    this->HullFramebuffer->AddColorAttachment(0, this->HullEntry);
    this->HullFramebuffer->AddColorAttachment(1, this->HullExit);
    state->PopFramebufferBindings();
  }
  if (this->HullChanged || !this->Hull.VAO)
  {
    Upload(this->Hull, this->HullBoxes);
    this->HullChanged = false;
  }
  vtkShaderProgram* program =
    context->GetShaderCache()->ReadyShaderProgram(vdlsProxyVS, vdlsHullFS, "");
  if (!program)
  {
    return false;
  }
  state->PushFramebufferBindings();
  this->HullFramebuffer->Bind();
  vtkOpenGLState::ScopedglViewport viewport(state);
  vtkOpenGLState::ScopedglEnableDisable depthTest(state, GL_DEPTH_TEST);
  vtkOpenGLState::ScopedglEnableDisable blend(state, GL_BLEND);
  vtkOpenGLState::ScopedglEnableDisable scissor(state, GL_SCISSOR_TEST);
  vtkOpenGLState::ScopedglBlendFuncSeparate blendFunc(state);
  state->vtkglViewport(0, 0, width, height);
  state->vtkglDisable(GL_DEPTH_TEST);
  state->vtkglDisable(GL_SCISSOR_TEST);
  state->vtkglEnable(GL_BLEND);
  state->vtkglBlendFunc(GL_ONE, GL_ONE);
  const float one[4] = { 1, 1, 1, 1 }, zero[4] = { 0, 0, 0, 0 };
  vdls::ActivateDrawBuffers(this->HullFramebuffer, 2);
  glClearBufferfv(GL_COLOR, 0, one);
  glClearBufferfv(GL_COLOR, 1, zero);
  if (!this->EyeInside)
  {
    vdls::ActivateDrawBuffers(this->HullFramebuffer, 1, 0);
    state->vtkglBlendEquation(GL_MIN);
    this->Draw(this->Hull, program, false); // front faces: nearest entry
  }
  vdls::ActivateDrawBuffers(this->HullFramebuffer, 1, 1);
  state->vtkglBlendEquation(GL_MAX);
  this->Draw(this->Hull, program, true); // back faces: farthest exit
  state->vtkglBlendEquation(GL_FUNC_ADD);
  state->PopFramebufferBindings();
  return true;
}

void vtkVDLSRaySetupPass::DrawProxy(vtkShaderProgram* program)
{
  // Back faces: every ray through the box has exactly one, even with the eye inside.
  this->Draw(this->Proxy, program, true);
}

const char* vtkVDLSRaySetupPass::RayStepSource()
{
  return vdlsRayStep;
}

void vtkVDLSRaySetupPass::SetRayUniforms(vtkShaderProgram* program, const char* entryUniform)
{
  program->SetUniformMatrix4x4("u_clipToIndex", this->ClipToIndex);
  program->SetUniformMatrix3x3("u_indexToWorld", this->IndexToWorld);
  program->SetUniformf("u_sampleDistance", this->SampleDistance);
  const float size[2] = { float(this->Width), float(this->Height) };
  program->SetUniform2f("u_targetSize", size);
  program->SetUniformf("u_nearNdc", this->NearNdc);
  if (entryUniform && this->Entry)
  {
    this->Entry->Activate();
    program->SetUniformi(entryUniform, this->Entry->GetTextureUnit());
  }
}

double vtkVDLSRaySetupPass::CountSamples(const int rect[4], std::vector<float>* perRay)
{
  const int w = rect[2] - rect[0], h = rect[3] - rect[1];
  if (w <= 0 || h <= 0 || !this->Framebuffer)
  {
    return 0.0;
  }
  std::vector<float> rgba(static_cast<size_t>(w) * h * 4);
  vtkOpenGLState* state =
    static_cast<vtkOpenGLRenderWindow*>(this->Entry->GetContext())->GetState();
  state->PushReadFramebufferBinding();
  this->Framebuffer->Bind(GL_READ_FRAMEBUFFER);
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(rect[0], rect[1], w, h, GL_RGBA, GL_FLOAT, rgba.data());
  state->PopReadFramebufferBinding();
  double total = 0.0;
  if (perRay)
  {
    perRay->resize(static_cast<size_t>(w) * h);
  }
  for (size_t i = 0; i < static_cast<size_t>(w) * h; ++i)
  {
    const float n = std::floor(rgba[4 * i + 3]); // rayPack(): n + tail / 2
    total += n;
    if (perRay)
    {
      (*perRay)[i] = n;
    }
  }
  return total;
}

size_t vtkVDLSRaySetupPass::GetTargetBytes() const
{
  return static_cast<size_t>(this->Width) * this->Height * (16 + (this->HullFramebuffer ? 8 : 0));
}

void vtkVDLSRaySetupPass::ReleaseGraphicsResources(vtkWindow* window)
{
  if (this->Entry)
  {
    this->Entry->ReleaseGraphicsResources(window);
  }
  if (this->Framebuffer)
  {
    this->Framebuffer->ReleaseGraphicsResources(window);
  }
  this->ReleaseGeometry(this->Proxy);
  this->ReleaseGeometry(this->Hull);
  if (this->HullFramebuffer)
  {
    this->HullFramebuffer->ReleaseGraphicsResources(window);
    this->HullEntry->ReleaseGraphicsResources(window);
    this->HullExit->ReleaseGraphicsResources(window);
  }
  this->HullFramebuffer = nullptr;
  this->HullEntry = nullptr;
  this->HullExit = nullptr;
  this->HullChanged = true;
  this->Framebuffer = nullptr;
  this->Entry = nullptr;
  this->Width = this->Height = 0;
}

void vtkVDLSRaySetupPass::ReleaseGeometry(Geometry& g)
{
  if (g.VAO)
  {
    g.VAO->ReleaseGraphicsResources();
    g.Vertices->ReleaseGraphicsResources();
    g.Indices->ReleaseGraphicsResources();
  }
  g = Geometry();
}
