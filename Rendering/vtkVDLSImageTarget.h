// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkVDLSImageTarget
 * @brief   RenderToImage: the colour and depth images the mapper draws instead of the
 *          render window.
 *
 * As VTK's GPU mapper: an RGBA 8-bit colour image, cleared to transparent white, and a
 * one-channel depth image of DepthImageScalarType (float, unsigned short or unsigned char),
 * cleared to 1, both of the size of the rays' grid. Begin() binds them for the resolve, End()
 * gives the previous framebuffer back; GetColorImage / GetDepthImage copy them into image
 * data. Depth peeling uses it too, as a float colour target without depth image, cleared to
 * transparent black. Not wrapped: an implementation detail of the mapper.
 */
#ifndef vtkVDLSImageTarget_h
#define vtkVDLSImageTarget_h

#include "vtkObject.h"
#include "vtkSmartPointer.h" // For members

class vtkImageData;
class vtkOpenGLFramebufferObject;
class vtkOpenGLRenderWindow;
class vtkTextureObject;
class vtkWindow;

class vtkVDLSImageTarget : public vtkObject
{
public:
  static vtkVDLSImageTarget* New();
  vtkTypeMacro(vtkVDLSImageTarget, vtkObject);

  /**
   * Makes (or keeps) the images at `width` x `height` with a depth image of `depthType`,
   * clears them and binds them as the draw framebuffer (two targets). With `depthType` 0:
   * one float colour target (RGBA 32-bit), cleared to 0. False when the context cannot make
   * them.
   */
  bool Begin(vtkOpenGLRenderWindow* context, int width, int height, int depthType);

  /** The colour target (after Begin()). */
  vtkTextureObject* GetColorTexture() const { return this->Color; }
  /** Binds the framebuffer that was bound before Begin(). */
  void End();

  /** Copies the images of the last render into `output` (nothing before the first). */
  void GetColorImage(vtkImageData* output);
  void GetDepthImage(vtkImageData* output);

  void ReleaseGraphicsResources(vtkWindow* window);

protected:
  vtkVDLSImageTarget();
  ~vtkVDLSImageTarget() override;

private:
  vtkVDLSImageTarget(const vtkVDLSImageTarget&) = delete;
  void operator=(const vtkVDLSImageTarget&) = delete;

  void Copy(vtkTextureObject* texture, vtkImageData* output);

  vtkOpenGLRenderWindow* Context = nullptr;
  vtkSmartPointer<vtkOpenGLFramebufferObject> Framebuffer;
  vtkSmartPointer<vtkTextureObject> Color;
  vtkSmartPointer<vtkTextureObject> Depth;
  int DepthType = 0;
};

#endif
