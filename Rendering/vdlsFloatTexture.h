// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   vdlsFloatTexture.h
 * @brief  Float textures as the mapper's passes use them: render targets and lookup tables.
 *
 * One place for the 1- or 4-channel, 16- or 32-bit float 2D textures of the ray set-up,
 * layer and resolve passes, clamped to the edge, with nearest or linear filtering.
 */
#ifndef vdlsFloatTexture_h
#define vdlsFloatTexture_h

#include "vtkSmartPointer.h" // For the result

class vtkOpenGLFramebufferObject;
class vtkOpenGLRenderWindow;
class vtkTextureObject;

namespace vdls
{
/**
 * A `width` x `height` float texture with `components` (1 or 4) channels, 32-bit (or 16-bit
 * when `half`), filtered linearly or nearest, holding `data` (row by row) or undefined
 * contents when `data` is null. Null when the context cannot make it.
 */
vtkSmartPointer<vtkTextureObject> MakeFloatTexture(vtkOpenGLRenderWindow* context, int width,
  int height, int components, bool half = false, bool linear = false, const float* data = nullptr);

/**
 * A 3D 32-bit float texture of `dims` texels (x fastest) of `components` (1 or 2) channels,
 * nearest, clamped to its edge, holding `data`; null when the context cannot make it.
 */
vtkSmartPointer<vtkTextureObject> MakeFloatTexture3D(
  vtkOpenGLRenderWindow* context, const int dims[3], int components, const float* data);

/**
 * Draws into the color attachments `first` .. `first + count - 1` of the bound `framebuffer`.
 * vtkOpenGLFramebufferObject::ActivateDrawBuffers alone can leave a newly bound framebuffer
 * drawing into its first attachment only: VTK 9.2's state cache refreshes only the first
 * draw buffer on a bind, keeping the others of the framebuffer bound before (VTK's dual
 * depth peeling leaves two), and then skips the call as unchanged. This also sets them in
 * GL, which then matches the cache.
 */
void ActivateDrawBuffers(vtkOpenGLFramebufferObject* framebuffer, int count, int first = 0);
}

#endif
