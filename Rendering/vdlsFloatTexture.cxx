// SPDX-License-Identifier: BSD-3-Clause
#include "vdlsFloatTexture.h"

#include "vtkOpenGLFramebufferObject.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkTextureObject.h"
#include "vtk_glew.h"

namespace vdls
{
vtkSmartPointer<vtkTextureObject> MakeFloatTexture(vtkOpenGLRenderWindow* context, int width,
  int height, int components, bool half, bool linear, const float* data)
{
  auto t = vtkSmartPointer<vtkTextureObject>::New();
  t->SetContext(context);
  const bool rgba = components == 4;
  t->SetInternalFormat(rgba ? (half ? GL_RGBA16F : GL_RGBA32F) : (half ? GL_R16F : GL_R32F));
  t->SetFormat(rgba ? GL_RGBA : GL_RED);
  t->SetDataType(GL_FLOAT);
  const int filter = linear ? vtkTextureObject::Linear : vtkTextureObject::Nearest;
  t->SetMinificationFilter(filter);
  t->SetMagnificationFilter(filter);
  t->SetWrapS(vtkTextureObject::ClampToEdge);
  t->SetWrapT(vtkTextureObject::ClampToEdge);
  const int n = rgba ? 4 : 1;
  const bool ok = data ? t->Create2DFromRaw(width, height, n, VTK_FLOAT, const_cast<float*>(data))
                       : t->Allocate2D(width, height, n, VTK_FLOAT);
  return ok ? t : nullptr;
}

vtkSmartPointer<vtkTextureObject> MakeFloatTexture3D(
  vtkOpenGLRenderWindow* context, const int dims[3], int components, const float* data)
{
  auto t = vtkSmartPointer<vtkTextureObject>::New();
  t->SetContext(context);
  const bool two = components == 2;
  t->SetInternalFormat(two ? GL_RG32F : GL_R32F);
  t->SetFormat(two ? GL_RG : GL_RED);
  t->SetDataType(GL_FLOAT);
  t->SetMinificationFilter(vtkTextureObject::Nearest);
  t->SetMagnificationFilter(vtkTextureObject::Nearest);
  t->SetWrapS(vtkTextureObject::ClampToEdge);
  t->SetWrapT(vtkTextureObject::ClampToEdge);
  t->SetWrapR(vtkTextureObject::ClampToEdge);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  const bool ok =
    t->Create3DFromRaw(dims[0], dims[1], dims[2], two ? 2 : 1, VTK_FLOAT, const_cast<float*>(data));
  return ok ? t : nullptr;
}

void ActivateDrawBuffers(vtkOpenGLFramebufferObject* framebuffer, int count, int first)
{
  if (count == 1)
  {
    framebuffer->ActivateDrawBuffer(first);
  }
  else
  {
    framebuffer->ActivateDrawBuffers(count);
  }
  GLenum buffers[8];
  for (int i = 0; i < count && i < 8; ++i)
  {
    buffers[i] = GL_COLOR_ATTACHMENT0 + first + i;
  }
  glDrawBuffers(count, buffers);
}
}
