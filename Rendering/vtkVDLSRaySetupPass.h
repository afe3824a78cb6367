// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkVDLSRaySetupPass
 * @brief   VDLS ray set-up: rasterizes the proxy box into the two view-dependent buffers.
 *
 * Draws the back faces of the proxy box (given in index space) into two RGBA32F targets:
 * the layer sample texture (entry point) and the delta vector texture (step vector and the
 * ray's number of samples). Redone only when the view, the proxy, the sample distance or the
 * opaque depth changes; the layer passes read the two textures.
 *
 * It holds GL resources only; the geometry comes from vdls::RayFrame.
 */
#ifndef vtkVDLSRaySetupPass_h
#define vtkVDLSRaySetupPass_h

#include "vdlsRayFrame.h" // For the frame
#include "vtkObject.h"
#include "vtkSmartPointer.h" // For members

#include <vector> // For the readback

class vtkOpenGLFramebufferObject;
class vtkOpenGLRenderWindow;
class vtkOpenGLVertexArrayObject;
class vtkOpenGLBufferObject;
class vtkShaderProgram;
class vtkTextureObject;
class vtkWindow;

class vtkVDLSRaySetupPass : public vtkObject
{
public:
  static vtkVDLSRaySetupPass* New();
  vtkTypeMacro(vtkVDLSRaySetupPass, vtkObject);

  /**
   * Fills the two buffers for a target of `width` x `height` rays. `depth` is the opaque
   * geometry's depth (window depth in [0, 1]) or null. Returns false on a GL failure.
   */
  bool Render(vtkOpenGLRenderWindow* context, const vdls::RayFrame& frame, int width, int height,
    double sampleDistance, int maxSamples, vtkTextureObject* depth, double nearNdc = -1.0);

  /**
   * Draws the proxy box of the last Render() (back faces) with `program`, which must take
   * `vertexMC` and `u_indexToClip` as vdlsProxyVS.glsl does.
   */
  void DrawProxy(vtkShaderProgram* program);

  /** The index-to-world map mirrors (negative determinant): front and back faces swap. */
  void SetMirrored(bool on) { this->Mirrored = on; }

  /**
   * Clipping planes and box-shaped cropping (vdls::VolumeClip::Planes): index-space
   * half-spaces dot(xyz, p) + w >= 0 that cut every ray of the next Render() on its own
   * sample lattice.
   */
  void SetClipPlanes(const std::vector<glm::dvec4>& planes) { this->ClipPlanes = planes; }

  /**
   * Depth peeling: the next Render() casts each ray only over the window depths
   * [start, end) of `range` (a texture of the rays' grid: front interval in x, y, back
   * interval in z, w), the front one (`half` 0) or the back one (1); null: the whole ray.
   */
  void SetDepthRange(vtkTextureObject* range, int half)
  {
    this->Range = range;
    this->RangeHalf = half;
  }

  /** Jittered first samples (VTK's UseJittering). */
  void SetJittering(bool on) { this->Jittering = on; }

  /**
   * Opaque depth from a multisampled window: the GL name of its depth texture (a
   * GL_TEXTURE_2D_MULTISAMPLE; 0: none) and the renderer's viewport {x, y, w, h} in it. The
   * next Render() reads sample 0 of each pixel.
   */
  void SetMultisampleDepth(unsigned int texture, const int viewport[4]);

  /**
   * Space leaping: the visible homo-region boxes (index space) whose hull clips the rays in
   * the next Render(); empty turns space leaping off. `eyeInside` says the eye (near plane)
   * is inside a box: rays then start at the near plane.
   */
  void SetHullBoxes(const std::vector<vdls::Box>& boxes, bool eyeInside);

  /** The rays: each one's first sample (index space) and its packed count and tail. */
  vtkTextureObject* GetEntryTexture() const { return this->Entry; }

  /**
   * Sets what a program that includes vdlsRayStep.glsl (substituted for "//VDLS::RayStep",
   * RayStepSource()) needs to recompute the rays' step, and binds the entry texture to
   * `entryUniform`: the last Render()'s camera, sample distance and ray grid.
   */
  void SetRayUniforms(vtkShaderProgram* program, const char* entryUniform = "u_entry");

  /** vdlsRayStep.glsl, for "//VDLS::RayStep" in the shaders that read the rays. */
  static const char* RayStepSource();

  /**
   * Reads back the sample count of every ray in `rect` {x0, y0, x1, y1} and returns their sum
   * (the samples a full traversal evaluates); `perRay` receives the counts row by row.
   */
  double CountSamples(const int rect[4], std::vector<float>* perRay = nullptr);

  /** Bytes of the float targets (the rays, the hull's depths). */
  size_t GetTargetBytes() const;

  void ReleaseGraphicsResources(vtkWindow* window);

protected:
  vtkVDLSRaySetupPass();
  ~vtkVDLSRaySetupPass() override;

private:
  vtkVDLSRaySetupPass(const vtkVDLSRaySetupPass&) = delete;
  void operator=(const vtkVDLSRaySetupPass&) = delete;

  vtkSmartPointer<vtkOpenGLFramebufferObject> Framebuffer;
  vtkTextureObject* Range = nullptr;
  int RangeHalf = 0;
  vtkSmartPointer<vtkTextureObject> Entry;
  float ClipToIndex[16] = { 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1 };
  float IndexToWorld[9] = { 1, 0, 0, 0, 1, 0, 0, 0, 1 };
  float SampleDistance = 1.0f;
  float NearNdc = -1.0f;
  vdls::Box ProxyBox{ { 0, 0, 0, 0, 0, 0 } };
  vtkSmartPointer<vtkOpenGLVertexArrayObject> VAO;
  vtkSmartPointer<vtkOpenGLBufferObject> Vertices;
  vtkSmartPointer<vtkOpenGLBufferObject> Indices;
  struct Geometry
  {
    vtkSmartPointer<vtkOpenGLVertexArrayObject> VAO;
    vtkSmartPointer<vtkOpenGLBufferObject> Vertices;
    vtkSmartPointer<vtkOpenGLBufferObject> Indices;
    int NumberOfIndices = 0;
  };
  static void Upload(Geometry& g, const std::vector<vdls::Box>& boxes);
  void Draw(Geometry& g, vtkShaderProgram* program, bool backFaces);
  void ReleaseGeometry(Geometry& g);
  bool RenderHull(vtkOpenGLRenderWindow* context, int width, int height);

  Geometry Proxy;
  Geometry Hull;
  std::vector<vdls::Box> HullBoxes;
  bool HullChanged = false;
  bool EyeInside = false;
  vtkSmartPointer<vtkOpenGLFramebufferObject> HullFramebuffer;
  vtkSmartPointer<vtkTextureObject> HullEntry;
  vtkSmartPointer<vtkTextureObject> HullExit;
  std::vector<glm::dvec4> ClipPlanes;
  unsigned int MultisampleDepth = 0;
  bool Jittering = false;
  bool Mirrored = false;
  int DepthViewport[4] = { 0, 0, 1, 1 };
  glm::dmat4 IndexToClip{ 1.0 };
  int Width = 0;
  int Height = 0;
};

#endif
