#include "vtkVDLSRaySetupPass.h"

#include "vtkObjectFactory.h"
#include "vtkOpenGLBufferObject.h"
#include "vtkOpenGLFramebufferObject.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkOpenGLShaderCache.h"
#include "vtkOpenGLState.h"
#include "vtkOpenGLVertexArrayObject.h"
#include "vtkShaderProgram.h"
#include "vtkTextureObject.h"
#include "vtk_glew.h"

#include "vdlsProxyVS.h"
#include "vdlsRaySetupFS.h"

#include <glm/gtc/type_ptr.hpp>

vtkStandardNewMacro(vtkVDLSRaySetupPass);

vtkVDLSRaySetupPass::vtkVDLSRaySetupPass() = default;
vtkVDLSRaySetupPass::~vtkVDLSRaySetupPass() = default;

namespace
{
vtkSmartPointer<vtkTextureObject> MakeTarget(vtkOpenGLRenderWindow* context, int w, int h)
{
  auto t = vtkSmartPointer<vtkTextureObject>::New();
  t->SetContext(context);
  t->SetInternalFormat(GL_RGBA32F);
  t->SetFormat(GL_RGBA);
  t->SetDataType(GL_FLOAT);
  t->SetMinificationFilter(vtkTextureObject::Nearest);
  t->SetMagnificationFilter(vtkTextureObject::Nearest);
  t->SetWrapS(vtkTextureObject::ClampToEdge);
  t->SetWrapT(vtkTextureObject::ClampToEdge);
  t->Allocate2D(w, h, 4, VTK_FLOAT);
  return t;
}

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
  int width, int height, double sampleDistance, int maxSamples, vtkTextureObject* depth)
{
  vtkOpenGLState* state = context->GetState();
  if (!this->Framebuffer || width != this->Width || height != this->Height ||
    this->Entry->GetContext() != context)
  {
    this->Framebuffer = vtkSmartPointer<vtkOpenGLFramebufferObject>::New();
    this->Framebuffer->SetContext(context);
    this->Entry = MakeTarget(context, width, height);
    this->Delta = MakeTarget(context, width, height);
    this->Width = width;
    this->Height = height;
    state->PushFramebufferBindings();
    this->Framebuffer->Bind();
    this->Framebuffer->AddColorAttachment(0, this->Entry);
    this->Framebuffer->AddColorAttachment(1, this->Delta);
    state->PopFramebufferBindings();
  }

  vtkShaderProgram* program =
    context->GetShaderCache()->ReadyShaderProgram(vdlsProxyVS, vdlsRaySetupFS, "");
  if (!program)
  {
    return false;
  }

  const vdls::Box& b = frame.IndexBox;
  if (!this->VAO)
  {
    this->VAO = vtkSmartPointer<vtkOpenGLVertexArrayObject>::New();
    this->Vertices = vtkSmartPointer<vtkOpenGLBufferObject>::New();
    this->Vertices->SetType(vtkOpenGLBufferObject::ArrayBuffer);
    this->Indices = vtkSmartPointer<vtkOpenGLBufferObject>::New();
    this->Indices->SetType(vtkOpenGLBufferObject::ElementArrayBuffer);
  }
  float corners[24];
  for (int c = 0; c < 8; ++c)
  {
    corners[3 * c + 0] = static_cast<float>(b[c & 1]);
    corners[3 * c + 1] = static_cast<float>(b[2 + ((c >> 1) & 1)]);
    corners[3 * c + 2] = static_cast<float>(b[4 + (c >> 2)]);
  }
  // Corner c: bit 0 = x hi, bit 1 = y hi, bit 2 = z hi. Twelve triangles, outward facing.
  static const unsigned int faces[36] = { 0, 4, 6, 0, 6, 2, 1, 3, 7, 1, 7, 5, 0, 1, 5, 0, 5, 4, 2,
    6, 7, 2, 7, 3, 0, 2, 3, 0, 3, 1, 4, 5, 7, 4, 7, 6 };
  this->Vertices->Upload(corners, 24, vtkOpenGLBufferObject::ArrayBuffer);
  this->Indices->Upload(faces, 36, vtkOpenGLBufferObject::ElementArrayBuffer);
  this->IndexToClip = frame.IndexToClip;

  float m[16];
  ToFloat(frame.ClipToIndex, m);
  program->SetUniformMatrix4x4("u_clipToIndex", m);
  float lin[9];
  const double* l = glm::value_ptr(frame.IndexToWorldLinear);
  for (int i = 0; i < 9; ++i)
  {
    lin[i] = static_cast<float>(l[i]);
  }
  program->SetUniformMatrix3x3("u_indexToWorld", lin);
  const float lo[3] = { float(b[0]), float(b[2]), float(b[4]) };
  const float hi[3] = { float(b[1]), float(b[3]), float(b[5]) };
  program->SetUniform3f("u_boxLo", lo);
  program->SetUniform3f("u_boxHi", hi);
  program->SetUniformf("u_sampleDistance", static_cast<float>(sampleDistance));
  const float size[2] = { float(width), float(height) };
  program->SetUniform2f("u_targetSize", size);
  program->SetUniformi("u_maxSamples", maxSamples);
  program->SetUniformi("u_useDepth", depth ? 1 : 0);
  if (depth)
  {
    depth->Activate();
    program->SetUniformi("u_depth", depth->GetTextureUnit());
  }

  state->PushFramebufferBindings();
  this->Framebuffer->Bind();
  this->Framebuffer->ActivateDrawBuffers(2);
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
  if (depth)
  {
    depth->Deactivate();
  }
  return true;
}

void vtkVDLSRaySetupPass::DrawProxy(vtkShaderProgram* program)
{
  vtkOpenGLState* state =
    static_cast<vtkOpenGLRenderWindow*>(this->Entry->GetContext())->GetState();
  float m[16];
  ToFloat(this->IndexToClip, m);
  program->SetUniformMatrix4x4("u_indexToClip", m);
  // The set-up and resolve programs share this VAO: rebind its attributes per program.
  this->VAO->ShaderProgramChanged();
  this->VAO->Bind();
  this->VAO->AddAttributeArray(
    program, this->Vertices, "vertexMC", 0, 3 * sizeof(float), VTK_FLOAT, 3, false);
  this->Indices->Bind();
  // Back faces: every ray through the box has exactly one, even with the eye inside.
  vtkOpenGLState::ScopedglEnableDisable cull(state, GL_CULL_FACE);
  state->vtkglEnable(GL_CULL_FACE);
  state->vtkglCullFace(GL_FRONT);
  glDrawElements(GL_TRIANGLES, 36, GL_UNSIGNED_INT, nullptr);
  state->vtkglCullFace(GL_BACK);
  this->VAO->Release();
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
    static_cast<vtkOpenGLRenderWindow*>(this->Delta->GetContext())->GetState();
  state->PushReadFramebufferBinding();
  this->Framebuffer->Bind(GL_READ_FRAMEBUFFER);
  glReadBuffer(GL_COLOR_ATTACHMENT1);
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
    total += rgba[4 * i + 3];
    if (perRay)
    {
      (*perRay)[i] = rgba[4 * i + 3];
    }
  }
  return total;
}

size_t vtkVDLSRaySetupPass::GetTargetBytes() const
{
  return static_cast<size_t>(this->Width) * this->Height * 16 * 2;
}

void vtkVDLSRaySetupPass::ReleaseGraphicsResources(vtkWindow* window)
{
  if (this->Entry)
  {
    this->Entry->ReleaseGraphicsResources(window);
    this->Delta->ReleaseGraphicsResources(window);
  }
  if (this->Framebuffer)
  {
    this->Framebuffer->ReleaseGraphicsResources(window);
  }
  if (this->VAO)
  {
    this->VAO->ReleaseGraphicsResources();
    this->Vertices->ReleaseGraphicsResources();
    this->Indices->ReleaseGraphicsResources();
  }
  this->Framebuffer = nullptr;
  this->Entry = nullptr;
  this->Delta = nullptr;
  this->VAO = nullptr;
  this->Width = this->Height = 0;
}
