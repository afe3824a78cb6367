// SPDX-License-Identifier: BSD-3-Clause
#include "vtkVDLSImageTarget.h"

#include "vdlsFloatTexture.h"
#include "vtkDataArray.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkOpenGLFramebufferObject.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkOpenGLState.h"
#include "vtkPixelBufferObject.h"
#include "vtkPointData.h"
#include "vtkTextureObject.h"
#include "vtk_glew.h"

#include <cstring>

vtkStandardNewMacro(vtkVDLSImageTarget);

vtkVDLSImageTarget::vtkVDLSImageTarget() = default;

vtkVDLSImageTarget::~vtkVDLSImageTarget() = default;

namespace
{
vtkSmartPointer<vtkTextureObject> MakeTarget(
  vtkOpenGLRenderWindow* context, int width, int height, int components, int type)
{
  auto t = vtkSmartPointer<vtkTextureObject>::New();
  t->SetContext(context);
  if (!t->Create2D(width, height, components, type, false))
  {
    return nullptr;
  }
  t->SetMinificationFilter(vtkTextureObject::Nearest);
  t->SetMagnificationFilter(vtkTextureObject::Nearest);
  t->SetWrapS(vtkTextureObject::ClampToEdge);
  t->SetWrapT(vtkTextureObject::ClampToEdge);
  return t;
}
}

bool vtkVDLSImageTarget::Begin(vtkOpenGLRenderWindow* context, int width, int height, int depthType)
{
  if (context != this->Context)
  {
    this->ReleaseGraphicsResources(this->Context);
    this->Context = context;
  }
  if (!this->Framebuffer || !this->Color || this->Color->GetWidth() != unsigned(width) ||
    this->Color->GetHeight() != unsigned(height) || depthType != this->DepthType)
  {
    this->ReleaseGraphicsResources(context);
    this->Context = context;
    this->Color = MakeTarget(context, width, height, 4, depthType ? VTK_UNSIGNED_CHAR : VTK_FLOAT);
    this->Depth = depthType ? MakeTarget(context, width, height, 1, depthType) : nullptr;
    if (!this->Color || (depthType && !this->Depth))
    {
      this->ReleaseGraphicsResources(context);
      return false;
    }
    this->DepthType = depthType;
    this->Framebuffer = vtkSmartPointer<vtkOpenGLFramebufferObject>::New();
    this->Framebuffer->SetContext(context);
    context->GetState()->PushFramebufferBindings();
    this->Framebuffer->Bind();
    this->Framebuffer->AddColorAttachment(0, this->Color);
    if (this->Depth)
    {
      this->Framebuffer->AddColorAttachment(1, this->Depth);
    }
    context->GetState()->PopFramebufferBindings();
  }
  vtkOpenGLState* state = context->GetState();
  state->PushFramebufferBindings();
  this->Framebuffer->Bind();
  vdls::ActivateDrawBuffers(this->Framebuffer, this->Depth ? 2 : 1);
  vtkOpenGLState::ScopedglEnableDisable scissor(state, GL_SCISSOR_TEST);
  state->vtkglDisable(GL_SCISSOR_TEST);
  const float white[4] = { 1, 1, 1, 0 }, far[4] = { 1, 1, 1, 1 }, none[4] = { 0, 0, 0, 0 };
  glClearBufferfv(GL_COLOR, 0, this->Depth ? white : none);
  if (this->Depth)
  {
    glClearBufferfv(GL_COLOR, 1, far);
  }
  return true;
}

void vtkVDLSImageTarget::End()
{
  this->Context->GetState()->PopFramebufferBindings();
}

void vtkVDLSImageTarget::Copy(vtkTextureObject* texture, vtkImageData* output)
{
  if (!texture || !output || !this->Context)
  {
    return;
  }
  this->Context->MakeCurrent();
  const int w = static_cast<int>(texture->GetWidth());
  const int h = static_cast<int>(texture->GetHeight());
  const int components = texture->GetComponents();
  vtkNew<vtkImageData> image;
  image->SetDimensions(w, h, 1);
  image->AllocateScalars(texture->GetVTKDataType(), components);
  vtkPixelBufferObject* pbo = texture->Download();
  if (pbo)
  {
    const size_t bytes = static_cast<size_t>(w) * h * components *
      image->GetPointData()->GetScalars()->GetDataTypeSize();
    std::memcpy(image->GetScalarPointer(), pbo->MapPackedBuffer(), bytes);
    pbo->UnmapPackedBuffer();
    pbo->Delete();
  }
  output->DeepCopy(image);
}

void vtkVDLSImageTarget::GetColorImage(vtkImageData* output)
{
  this->Copy(this->Color, output);
}

void vtkVDLSImageTarget::GetDepthImage(vtkImageData* output)
{
  this->Copy(this->Depth, output);
}

void vtkVDLSImageTarget::ReleaseGraphicsResources(vtkWindow* window)
{
  for (auto* t : { &this->Color, &this->Depth })
  {
    if (*t && window)
    {
      (*t)->ReleaseGraphicsResources(window);
    }
    *t = nullptr;
  }
  if (this->Framebuffer && window)
  {
    this->Framebuffer->ReleaseGraphicsResources(window);
  }
  this->Framebuffer = nullptr;
}
