// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkVDLSPeelPass
 * @brief   VDLS inside VTK's dual depth peeling (vtkDualDepthPeelingPass with
 *          UseDepthPeelingForVolumes): the stage, the rays' depth intervals and the peel
 *          targets' output, as VTK's volume shader computes them.
 *
 * The peeling pass draws volumes three ways (initializing depth, peeling, alpha blending),
 * each time through shader replacements of vtkOpenGLGPUVolumeRayCastMapper's shader that
 * cast a ray over one or two window-depth intervals read from its depth textures and write
 * the results into its targets. This class finds the stage (the pass's own replacements,
 * applied to a probe), renders the intervals into a texture of the rays' grid with VTK's
 * rules (RenderRanges: front in x, y, back in z, w), gives two float targets for the two
 * casts' premultiplied colours (the mapper resolves its layer passes into them), and writes
 * them into the peeling targets as VTK's shader does (Output). The pass's textures reach
 * these programs through its SetShaderParameters. Not wrapped: an implementation detail of
 * the mapper.
 */
#ifndef vtkVDLSPeelPass_h
#define vtkVDLSPeelPass_h

#include "vtkObject.h"
#include "vtkSmartPointer.h" // For members

class vtkAbstractMapper;
class vtkOpenGLFramebufferObject;
class vtkOpenGLQuadHelper;
class vtkOpenGLRenderPass;
class vtkOpenGLRenderWindow;
class vtkProp;
class vtkShaderProgram;
class vtkTextureObject;
class vtkVDLSImageTarget;
class vtkVDLSRaySetupPass;
class vtkWindow;

class vtkVDLSPeelPass : public vtkObject
{
public:
  static vtkVDLSPeelPass* New();
  vtkTypeMacro(vtkVDLSPeelPass, vtkObject);

  enum Stage
  {
    NONE = 0,
    INITIALIZING_DEPTH = 1,
    PEELING = 2,
    ALPHA_BLENDING = 3
  };

  /**
   * The peeling stage `pass` is drawing volumes in (NONE when it is not a dual depth
   * peeling pass drawing volumes, or the stage is unknown).
   */
  static int FindStage(vtkOpenGLRenderPass* pass, vtkAbstractMapper* mapper, vtkProp* prop);

  /** The rays' depth intervals for `stage`, into a `width` x `height` texture (GetRanges()). */
  bool RenderRanges(vtkOpenGLRenderWindow* context, vtkOpenGLRenderPass* pass,
    vtkAbstractMapper* mapper, vtkProp* prop, int stage, int width, int height);
  vtkTextureObject* GetRanges() const { return this->Ranges; }

  /** The float target of the front (0) or back (1) cast. */
  vtkVDLSImageTarget* GetTarget(int half) const { return half ? this->Back : this->Front; }

  /**
   * Writes the two casts into the peeling pass's bound targets with `proxy`'s box, in the
   * current viewport and blending (the pass's).
   */
  bool Output(vtkOpenGLRenderWindow* context, vtkOpenGLRenderPass* pass, vtkAbstractMapper* mapper,
    vtkProp* prop, int stage, vtkVDLSRaySetupPass* proxy);

  void ReleaseGraphicsResources(vtkWindow* window);

protected:
  vtkVDLSPeelPass();
  ~vtkVDLSPeelPass() override;

private:
  vtkVDLSPeelPass(const vtkVDLSPeelPass&) = delete;
  void operator=(const vtkVDLSPeelPass&) = delete;

  vtkOpenGLRenderWindow* Context = nullptr;
  vtkOpenGLQuadHelper* RangeQuad = nullptr;
  int RangeStage = NONE;
  vtkSmartPointer<vtkOpenGLFramebufferObject> RangeFramebuffer;
  vtkSmartPointer<vtkTextureObject> Ranges;
  vtkSmartPointer<vtkVDLSImageTarget> Front;
  vtkSmartPointer<vtkVDLSImageTarget> Back;
  vtkShaderProgram* OutputProgram = nullptr;
  int OutputStage = NONE;
};

#endif
