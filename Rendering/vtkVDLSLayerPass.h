// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkVDLSLayerPass
 * @brief   VDLS layer passes and the resolve into the render window.
 *
 * Owns the accumulation target and the two programs of a blend mode: the layer pass (each
 * fragment one ray, LayersPerPass layers per draw, early outside-volume test against the
 * ray's sample count, blended into the accumulation target: "under" for front-to-back
 * composite, "over" for back-to-front, max / min / add for the other modes) and the resolve
 * pass that classifies where needed and blends the result over the window's image.
 *
 * It does not decide what to draw: the mapper gives it the layers, the rectangle and the
 * uniforms (Settings).
 */
#ifndef vtkVDLSLayerPass_h
#define vtkVDLSLayerPass_h

#include "vtkObject.h"
#include "vtkSmartPointer.h" // For members

#include <array>  // For settings
#include <string> // For defines
#include <vector> // For read-backs

class vtkOpenGLBufferObject;
class vtkOpenGLFramebufferObject;
class vtkOpenGLVertexArrayObject;
class vtkOpenGLQuadHelper;
class vtkOpenGLRenderWindow;
class vtkShaderProgram;
class vtkTextureObject;
class vtkVDLSRaySetupPass;
class vtkWindow;

class vtkVDLSLayerPass : public vtkObject
{
public:
  static vtkVDLSLayerPass* New();
  vtkTypeMacro(vtkVDLSLayerPass, vtkObject);

  enum Blend
  {
    COMPOSITE = 0,
    MAXIMUM = 1,
    MINIMUM = 2,
    AVERAGE = 3,
    ADDITIVE = 4,
    ISOSURFACE = 5,
    SLICE = 6
  };

  /** Hardware-selection passes: what the resolve writes where the volume shows. */
  enum Pick
  {
    PICK_NONE = 0,     ///< the picture
    PICK_COLOR = 1,    ///< the selector's colour (prop, composite and process passes)
    PICK_CELL_LOW = 2, ///< the picked cell's id + 1, low 24 bits
    PICK_CELL_HIGH = 3 ///< its high 24 bits
  };

  /** How a light shines: along the ray, from a direction, or from a position. */
  enum LightKind
  {
    DIRECTIONAL_LIGHT = 0,
    HEADLIGHT = 1,
    POSITIONAL_LIGHT = 2
  };

  /** Masks: none, binary (MaskTypeToBinary), label map (MaskTypeToLabelMap). */
  enum Mask
  {
    MASK_NONE = 0,
    MASK_BINARY = 1,
    MASK_LABEL = 2
  };
  /** 2D transfer functions: none, over gradient magnitude, over a second array. */
  enum Transfer2D
  {
    TF2D_NONE = 0,
    TF2D_GRADIENT = 1,
    TF2D_ARRAY = 2
  };
  /** The opacity past which a ray picks the volume (VTK's: 3 / 255). */
  static constexpr float PickAlpha = 3.0f / 255.0f;
  /** The "no value" marker of the maximum and minimum targets. */
  static constexpr float NoValue = 1e30f;
  /**
   * Maximum and minimum intensity with the bricks' extremes: the stride, in samples, of the
   * coarse pass that bounds a ray's extreme before its bricks are skipped (16: the fastest of
   * 4, 8, 16 and 32 on the benchmark's CT phantom, half-voxel steps, llvmpipe).
   */
  static constexpr int CoarseStride = 16;

  /** Everything the layer shader needs besides the two ray buffers. */
  struct Settings
  {
    int BlendMode = COMPOSITE;
    bool BackToFront = false;
    bool Shade = false;
    bool GradientOpacity = false;
    bool PlainMean = false;
    bool HalfFloat = false;
    bool EarlyRayTermination = false;
    float TerminationAlpha = 1.0f;
    vtkTextureObject* Occupancy = nullptr;   ///< min-max bricks (composite, additive), or null
    vtkTextureObject* Extremes = nullptr;    ///< per-brick maximum / minimum (those modes)
    float GlobalExtreme = 0.0f;              ///< the data's maximum / minimum, texture units
    vtkTextureObject* Pages = nullptr;       ///< gradient atlas pages (shaded composite), or null
    vtkTextureObject* Atlas = nullptr;       ///< gradient atlas texels, with Pages
    vtkTextureObject* AtlasValues = nullptr; ///< its values when split (Short10), or null
    float InvAtlasDims[3] = { 1, 1, 1 };
    float AtlasValueScale = 1.0f;  ///< texture units per atlas value unit
    bool AtlasPacked = false;      ///< bytes on per-brick scales (two page texels a brick)
    float AtlasGrid[2] = { 1, 1 }; ///< atlas slots along x and y
    float BrickSize = 8.0f;
    float MaxIndex[3] = { 0, 0, 0 };
    vtkTextureObject* Volume = nullptr;
    vtkTextureObject* ColorTable = nullptr;
    vtkTextureObject* GradientOpacityTable = nullptr;
    /**
     * Pre-integrated classification (composite, one component, 1D functions): the segment
     * table over (front value, back value), and the map from the normalised value (the 1D
     * table's coordinate) to its texture coordinate, and the segments' centroids beside it
     * (where gradients are read). Null: point classification.
     */
    vtkTextureObject* PreIntegrated = nullptr;
    vtkTextureObject* PreIntegratedCentroids = nullptr;
    float PreIntegratedMap[2] = { 1, 0 };
    float InvDims[3] = { 1, 1, 1 };
    float ValueToTable[2] = { 1, 0 };
    float ValueToData[2] = { 1, 0 };
    float GradientRange[2] = { 1, 0 };
    float GradientToView[9] = { 1, 0, 0, 0, 1, 0, 0, 0, 1 };
    float IndexToView[9] = { 1, 0, 0, 0, 1, 0, 0, 0, 1 };
    float GradientToPhysical[9] = { 1, 0, 0, 0, 1, 0, 0, 0, 1 };
    float IndexToViewOrigin[3] = { 0, 0, 0 };
    float Ambient[3] = { 1, 1, 1 };
    /** Per component: ambient, diffuse, specular coefficients and specular power. */
    float Shading[4][4] = { { 0, 1, 0, 1 }, { 0, 1, 0, 1 }, { 0, 1, 0, 1 }, { 0, 1, 0, 1 } };
    int NumberOfLights = 0;
    bool Specular = false; ///< some light adds a specular term (Ks and its colour nonzero)
    std::vector<float> LightDirection; ///< 3 per light
    std::vector<float> LightDiffuse;
    std::vector<float> LightSpecular;
    std::vector<int> LightKinds;         ///< per light: a LightKind
    bool Positional = false;             ///< some light is positional (the five below are used)
    std::vector<float> LightPosition;    ///< 3 per light, view space
    std::vector<float> LightSpotAxis;    ///< 3 per light, view space
    std::vector<float> LightAttenuation; ///< 3 per light
    std::vector<float> LightConeCos;     ///< 1 per light; < -1: no cone
    std::vector<float> LightExponent;    ///< 1 per light
    int TwoSided = 1;
    int NumberOfIsoValues = 0;
    std::vector<float> IsoValues;
    /**
     * Cropping that is not a box (vdls::VolumeClip::NeedsRegionTest): samples outside the
     * kept regions of the index-space planes {x0, x1, y0, y1, z0, z1} are skipped.
     */
    /** Several components (vtkVDLSClassification::ComponentMode), composite only. */
    int Components = 1;
    int ComponentMode = 0;
    int TableRows = 1;                      ///< rows of ColorTable
    int GradientRows = 1;                   ///< rows of GradientOpacityTable
    float ToTableScale[4] = { 1, 1, 1, 1 }; ///< per component: value -> table coordinate
    float ToTableBias[4] = { 0, 0, 0, 0 };
    float ToDataScale[4] = { 1, 1, 1, 1 };   ///< per component: data units per texture unit
    float GradientScale[4] = { 1, 1, 1, 1 }; ///< per component: |g| -> gradient table
    float GradientOffset[4] = { 0, 0, 0, 0 };
    float Weights[4] = { 1, 1, 1, 1 }; ///< ComponentWeight
    /** A mask (Mask), its texture, and its texel -> mask value mapping. */
    int MaskMode = MASK_NONE;
    vtkTextureObject* MaskVolume = nullptr;
    float MaskToData[2] = { 1, 0 };
    vtkTextureObject* LabelTable = nullptr;
    vtkTextureObject* LabelGradientTable = nullptr;
    float LabelRows = 1;
    float MaskBlend = 1;
    float LabelGradientScale = 1;
    /** A 2D transfer function (Transfer2D), its table and the second array. */
    int Transfer2DMode = TF2D_NONE;
    vtkTextureObject* Transfer2DTable = nullptr;
    vtkTextureObject* YAxis = nullptr;
    float YToUnit[2] = { 1, 0 };
    bool RegionTest = false;
    bool CellData = false; ///< the volume texture holds one value per cell (at its centre)
    float RegionPlanes[6] = { 0, 0, 0, 0, 0, 0 };
    int RegionFlags = 0;
    float AverageRange[2] = { -1e30f, 1e30f };
    float FinalColor[2] = { 1.0f, 0.5f }; // window, level
    float SlicePlane[4] = { 0, 0, 1, 0 }; ///< slice mode: index space, n.p + w = 0
    int PickMode = PICK_NONE;
    float PickColor[3] = { 0, 0, 0 };
    float CellDims[3] = { 1, 1, 1 }; ///< cells per axis (at least 1), for PICK_CELL_*
    /**
     * RenderToImage: the resolve also writes the window depth of each ray's first visible
     * sample to a second target (1 where none, or with ClampDepthToBackface its last
     * sample's), through IndexToClip (column-major).
     */
    bool DepthImage = false;
    bool ClampDepthToBackface = false;
    /**
     * A partitioned volume (vdlsPartitions.h): Volume holds the texels from PartitionOrigin
     * on (InvDims: one over its texels per axis), and a pass draws only the samples at index
     * positions in [PartitionLo, PartitionHi) (SetPartition()).
     */
    bool Partitioned = false;
    float PartitionOrigin[3] = { 0, 0, 0 };
    float PartitionLo[3] = { -1e30f, -1e30f, -1e30f };
    float PartitionHi[3] = { 1e30f, 1e30f, 1e30f };
    float IndexToClip[16] = { 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1 };
  };

  /**
   * Allocates the accumulation target and readies the programs for `settings`. Returns false
   * when a program does not compile or a target cannot be made.
   */
  bool Prepare(vtkOpenGLRenderWindow* context, int width, int height, const Settings& settings);

  /** Clears the accumulation target to the blend mode's neutral value. */
  void Clear();

  /**
   * The partition that the next DrawLayers draws (Settings::Partitioned): its texture, one
   * over its texels per axis, the index of its first texel and the index positions [lo, hi)
   * whose samples it owns.
   */
  void SetPartition(vtkTextureObject* volume, const float invDims[3], const float origin[3],
    const float lo[3], const float hi[3]);

  /**
   * Draws layers [first, first + count) for the rays of `rects` (pixel rectangles of the
   * target, {x0, y0, x1, y1} each), reading the rays of `rays` (its entry texture; the step
   * recomputed from its camera). Invokes vtkCommand::UpdateShaderEvent with the layer-pass
   * vtkShaderProgram after setting its uniforms.
   */
  void DrawLayers(
    int first, int count, const int* rects, int numberOfRects, vtkVDLSRaySetupPass* rays);

  /**
   * Blends the result over the currently bound framebuffer, into the viewport {x, y, w, h},
   * drawing the proxy box of `proxy` (its ray buffers give the picked cells in PICK_CELL_*).
   */
  void Resolve(const int viewport[4], vtkVDLSRaySetupPass* proxy);

  /**
   * Early ray termination: reads the accumulated opacity of the rays in `rect` (row by row)
   * into `alpha`.
   */
  void ReadAlpha(const int rect[4], std::vector<float>& alpha);

  /**
   * Early ray termination: the accumulated opacity of the rays of `rect` (row by row) as of
   * now. Later layer passes discard the rays past the threshold first thing, and stop the
   * others inside their segment as soon as they pass it. Clear() resets it to 0.
   */
  void SetOpacitySoFar(const int rect[4], const std::vector<float>& alpha);

  /**
   * Samples the layer passes evaluated since Clear(), counted per ray in a second target
   * (exact, whatever stopped the rays), over `rect`. -1 when the context cannot blend two
   * targets differently (OpenGL < 4.0): the caller then estimates.
   */
  double CountEvaluatedSamples(const int rect[4]);

  vtkTextureObject* GetAccumulation() const { return this->Accumulation; }
  size_t GetTargetBytes() const;

  void ReleaseGraphicsResources(vtkWindow* window);

protected:
  vtkVDLSLayerPass();
  ~vtkVDLSLayerPass() override;

private:
  vtkVDLSLayerPass(const vtkVDLSLayerPass&) = delete;
  void operator=(const vtkVDLSLayerPass&) = delete;

  void SetLayerUniforms(vtkShaderProgram* program);

  vtkOpenGLRenderWindow* Context = nullptr;
  vtkSmartPointer<vtkOpenGLFramebufferObject> Framebuffer;
  vtkSmartPointer<vtkTextureObject> Accumulation;
  vtkSmartPointer<vtkOpenGLVertexArrayObject> RectsVAO; // all of a pass's rectangles
  vtkSmartPointer<vtkOpenGLBufferObject> RectsVBO;      // in one draw
  vtkSmartPointer<vtkTextureObject> OpacitySoFar;
  vtkSmartPointer<vtkTextureObject> Counts;
  bool CanCount = false;
  vtkOpenGLQuadHelper* LayerQuad = nullptr;
  vtkShaderProgram* ResolveProgram = nullptr;
  std::string ResolveSource;
  std::string Defines;
  Settings Current;
  int Width = 0;
  int Height = 0;
  bool TargetHalf = false;
};

#endif
