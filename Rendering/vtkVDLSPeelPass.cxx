// SPDX-License-Identifier: BSD-3-Clause
#include "vtkVDLSPeelPass.h"

#include "vdlsFloatTexture.h"
#include "vtkVDLSImageTarget.h"
#include "vtkVDLSRaySetupPass.h"

#include "vtkObjectFactory.h"
#include "vtkOpenGLFramebufferObject.h"
#include "vtkOpenGLQuadHelper.h"
#include "vtkOpenGLRenderPass.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkOpenGLShaderCache.h"
#include "vtkOpenGLState.h"
#include "vtkShaderProgram.h"
#include "vtkTextureObject.h"
#include "vtk_glew.h"

#include "vdlsPeelFS.h"
#include "vdlsPeelRangeFS.h"
#include "vdlsProxyVS.h"

#include <string>

vtkStandardNewMacro(vtkVDLSPeelPass);

vtkVDLSPeelPass::vtkVDLSPeelPass()
  : Front(vtkSmartPointer<vtkVDLSImageTarget>::New())
  , Back(vtkSmartPointer<vtkVDLSImageTarget>::New())
{
}

vtkVDLSPeelPass::~vtkVDLSPeelPass()
{
  delete this->RangeQuad;
}

namespace
{
std::string WithStage(const char* source, int stage)
{
  std::string s = source;
  vtkShaderProgram::Substitute(
    s, "//VDLS::Defines", "#define VDLS_PEEL_STAGE " + std::to_string(stage) + "\n");
  return s;
}
}

int vtkVDLSPeelPass::FindStage(vtkOpenGLRenderPass* pass, vtkAbstractMapper* mapper, vtkProp* prop)
{
  if (!pass || !pass->IsA("vtkDualDepthPeelingPass"))
  {
    return NONE;
  }
  // The pass's replacements of VTK's volume shader name the textures of its stage.
  std::string vs, gs;
  std::string fs = "//VTK::DepthPeeling::Dec\n//VTK::CallWorker::Impl\n"
                   "//VTK::DepthPeeling::Ray::Init\n//VTK::DepthPeeling::Ray::PathCheck\n"
                   "//VTK::Termination::Init\n";
  if (!pass->PreReplaceShaderValues(vs, gs, fs, mapper, prop))
  {
    return NONE;
  }
  if (fs.find("lastFrontColorTex") != std::string::npos)
  {
    return PEELING;
  }
  if (fs.find("depthRangeTex") != std::string::npos)
  {
    return ALPHA_BLENDING;
  }
  if (fs.find("innerDepthTex") != std::string::npos)
  {
    return INITIALIZING_DEPTH;
  }
  return NONE;
}

bool vtkVDLSPeelPass::RenderRanges(vtkOpenGLRenderWindow* context, vtkOpenGLRenderPass* pass,
  vtkAbstractMapper* mapper, vtkProp* prop, int stage, int width, int height)
{
  if (context != this->Context)
  {
    this->ReleaseGraphicsResources(this->Context);
    this->Context = context;
  }
  if (!this->RangeQuad || stage != this->RangeStage)
  {
    delete this->RangeQuad;
    const std::string fs = WithStage(vdlsPeelRangeFS, stage);
    this->RangeQuad = new vtkOpenGLQuadHelper(context, nullptr, fs.c_str(), "");
    this->RangeStage = stage;
  }
  if (!this->RangeQuad->Program)
  {
    return false;
  }
  if (!this->Ranges || static_cast<int>(this->Ranges->GetWidth()) != width ||
    static_cast<int>(this->Ranges->GetHeight()) != height)
  {
    this->Ranges = vdls::MakeFloatTexture(context, width, height, 4);
    if (!this->Ranges)
    {
      return false;
    }
    this->RangeFramebuffer = vtkSmartPointer<vtkOpenGLFramebufferObject>::New();
    this->RangeFramebuffer->SetContext(context);
    context->GetState()->PushFramebufferBindings();
    this->RangeFramebuffer->Bind();
    this->RangeFramebuffer->AddColorAttachment(0, this->Ranges);
    context->GetState()->PopFramebufferBindings();
  }
  vtkOpenGLState* state = context->GetState();
  context->GetShaderCache()->ReadyShaderProgram(this->RangeQuad->Program);
  vtkShaderProgram* p = this->RangeQuad->Program;
  pass->SetShaderParameters(p, mapper, prop, nullptr); // the pass's depth textures
  const float size[2] = { float(width), float(height) };
  p->SetUniform2f("u_size", size);
  state->PushFramebufferBindings();
  this->RangeFramebuffer->Bind();
  vdls::ActivateDrawBuffers(this->RangeFramebuffer, 1);
  vtkOpenGLState::ScopedglViewport viewport(state);
  vtkOpenGLState::ScopedglEnableDisable blend(state, GL_BLEND);
  vtkOpenGLState::ScopedglEnableDisable depthTest(state, GL_DEPTH_TEST);
  vtkOpenGLState::ScopedglEnableDisable scissor(state, GL_SCISSOR_TEST);
  vtkOpenGLState::ScopedglEnableDisable cull(state, GL_CULL_FACE);
  state->vtkglViewport(0, 0, width, height);
  state->vtkglDisable(GL_BLEND);
  state->vtkglDisable(GL_DEPTH_TEST);
  state->vtkglDisable(GL_SCISSOR_TEST);
  state->vtkglDisable(GL_CULL_FACE);
  this->RangeQuad->Render();
  state->PopFramebufferBindings();
  return true;
}

bool vtkVDLSPeelPass::Output(vtkOpenGLRenderWindow* context, vtkOpenGLRenderPass* pass,
  vtkAbstractMapper* mapper, vtkProp* prop, int stage, vtkVDLSRaySetupPass* proxy)
{
  if (!this->OutputProgram || stage != this->OutputStage)
  {
    const std::string fs = WithStage(vdlsPeelFS, stage);
    this->OutputProgram =
      context->GetShaderCache()->ReadyShaderProgram(vdlsProxyVS, fs.c_str(), "");
    this->OutputStage = stage;
  }
  else
  {
    context->GetShaderCache()->ReadyShaderProgram(this->OutputProgram);
  }
  vtkShaderProgram* p = this->OutputProgram;
  if (!p)
  {
    return false;
  }
  pass->SetShaderParameters(p, mapper, prop, nullptr);
  vtkTextureObject* front = this->Front->GetColorTexture();
  vtkTextureObject* back = this->Back->GetColorTexture();
  front->Activate();
  back->Activate();
  p->SetUniformi("u_front", front->GetTextureUnit());
  p->SetUniformi("u_back", back->GetTextureUnit());
  GLint vp[4] = { 0, 0, 1, 1 };
  glGetIntegerv(GL_VIEWPORT, vp);
  const float viewport[4] = { float(vp[0]), float(vp[1]), float(vp[2]), float(vp[3]) };
  p->SetUniform4f("u_viewport", viewport);
  vtkOpenGLState* state = context->GetState();
  vtkOpenGLState::ScopedglEnableDisable depthTest(state, GL_DEPTH_TEST);
  vtkOpenGLState::ScopedglDepthMask depthMask(state);
  state->vtkglDisable(GL_DEPTH_TEST);
  state->vtkglDepthMask(GL_FALSE);
  proxy->DrawProxy(p);
  front->Deactivate();
  back->Deactivate();
  return true;
}

void vtkVDLSPeelPass::ReleaseGraphicsResources(vtkWindow* window)
{
  if (this->RangeQuad && window)
  {
    this->RangeQuad->ReleaseGraphicsResources(window);
  }
  delete this->RangeQuad;
  this->RangeQuad = nullptr;
  this->RangeStage = NONE;
  this->OutputProgram = nullptr;
  this->OutputStage = NONE;
  if (this->Ranges && window)
  {
    this->Ranges->ReleaseGraphicsResources(window);
  }
  if (this->RangeFramebuffer && window)
  {
    this->RangeFramebuffer->ReleaseGraphicsResources(window);
  }
  this->Ranges = nullptr;
  this->RangeFramebuffer = nullptr;
  this->Front->ReleaseGraphicsResources(window);
  this->Back->ReleaseGraphicsResources(window);
}
