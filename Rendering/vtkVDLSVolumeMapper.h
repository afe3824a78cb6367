// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkVDLSVolumeMapper
 * @brief   Volume ray casting by View Dependent Layer Sampling (Chen, Peng, Bao 2006).
 *
 * A vtkGPUVolumeRayCastMapper (so code typed on that class, vtkSmartVolumeMapper through the
 * object-factory override, and ParaView take it) that is its own ray caster: no VTK volume
 * shader. Input: vtkImageData point or cell scalars of 1 to 4 components (8-, 16-, 32-bit
 * integers, float, double): independent components (each with its own functions, weights and
 * shading coefficients, combined as VTK's mapper does), or dependent LA and RGBA; a mask
 * (MaskInput: binary, or a label map with the property's label functions); 2D transfer
 * functions over gradient magnitude or a second array (vtkVDLSClassification). Every ray's samples are organised in layers: a ray set-up pass rasterizes
 * the proxy box into two float buffers, the layer sample texture (entry point) and the
 * delta vector texture (step and sample count); layer passes then evaluate LayersPerPass
 * layers of every ray per draw (segmented ray traversal), with an early outside-volume test
 * against each ray's sample count, and blending folds the segments into the image
 * (front-to-back by default).
 *
 * Blend modes: composite (the paper's arbitrary filter), maximum, minimum, average (VTK's
 * opacity-weighted mean, or the paper's plain mean with PlainMean on), additive,
 * iso-surface and slice (a vtkPlane as the property's SliceFunction). Classification, opacity correction, shading (ambient, diffuse, specular with
 * the renderer's lights), gradient opacity, interpolation type, sample placement, clipping
 * planes and cropping follow vtkGPUVolumeRayCastMapper so that swapping the class keeps the
 * picture. Clipping planes and box-shaped cropping cut each ray on its own sample lattice
 * (a plane moves no sample); other cropping flags add a per-sample region test.
 *
 * What it models is only what a scene needs: the volume is uploaded once per change, a
 * transfer-function edit rebuilds only the tables (and refreshes the gradient atlas in
 * place), a camera move redoes only the ray set-up. Gradients are precomputed only for the
 * visible bricks, and only when shading or gradient opacity needs them
 * (PrecomputedGradients); otherwise they are computed on the fly.
 *
 * As VTK's mapper it takes part in hardware selection (prop, composite, process and cell
 * passes: vtkPropPicker, vtkHardwareSelector, ParaView's selection), in VTK's dual depth
 * peeling with translucent geometry (composite and iso-surface; see vtkVDLSPeelPass), renders
 * to images (RenderToImage, GetColorImage, GetDepthImage), follows the renderer's time
 * budget while interacting (AutoAdjustSampleDistances: image sample distance first, then
 * sample distance, within Minimum/MaximumImageSampleDistance), and sends the render start
 * and end events and UpdateShaderEvent (with the layer-pass program).
 *
 * Settings of VTK's mapper, volume and property that it does not honour are reported once
 * per mapper and setting with a warning that names the setting and says what is drawn
 * instead (see the README's drop-in table); vtkMultiVolume is an error (nothing drawn).
 * Point and cell scalars are drawn, as the scalar mode selects them.
 */
#ifndef vtkVDLSVolumeMapper_h
#define vtkVDLSVolumeMapper_h

#include "VDLSRenderingModule.h" // For export macro
#include "vtkGPUVolumeRayCastMapper.h"
#include "vtkSmartPointer.h" // For members

#include <array>  // For boxes
#include <memory> // For the bricks and the timing model
#include <set>    // For the warnings given
#include <string> // For the warnings given
#include <vector> // For boxes

class vtkColorTransferFunction;
class vtkHardwareSelector;
class vtkPiecewiseFunction;
namespace vdls
{
struct BrickMap;
class ReductionModel;
class TimeSeriesPolicy;
}
class vtkImageData;
class vtkOpenGLRenderWindow;
class vtkTextureObject;
class vtkVDLSAccuracyTarget;
class vtkVDLSBackgroundRegions;
class vtkVDLSClassification;
class vtkVDLSLayerPass;
class vtkVDLSGradientAtlasTexture;
class vtkVDLSImageTarget;
class vtkVDLSPeelPass;
class vtkVDLSPartitionedVolume;
class vtkVDLSPeelingFallback;
class vtkVDLSRaySetupPass;
class vtkVDLSTransferFunctionTable;
class vtkVDLSVolumeTexture;

class VDLSRENDERING_EXPORT vtkVDLSVolumeMapper : public vtkGPUVolumeRayCastMapper
{
public:
  static vtkVDLSVolumeMapper* New();
  vtkTypeMacro(vtkVDLSVolumeMapper, vtkGPUVolumeRayCastMapper);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /**
   * Object-factory override, opt-in: after OverrideGPUVolumeRayCastMapper(true),
   * vtkGPUVolumeRayCastMapper::New() returns a vtkVDLSVolumeMapper in this process (so
   * vtkSmartVolumeMapper and ParaView's "Volume" representation render through VDLS);
   * OverrideGPUVolumeRayCastMapper(false) restores VTK's mapper. Mappers made before the
   * call keep their class. Setting the environment variable VDLS_OVERRIDE_GPU_MAPPER=1 turns
   * it on when the library loads (the ParaView plugin's option).
   */
  static void OverrideGPUVolumeRayCastMapper(bool on);
  static bool GetGPUVolumeRayCastMapperOverridden();
  ///@}

  /**
   * 1 when `window` is an OpenGL window that can run the VDLS passes (float render
   * targets, 3D textures: OpenGL 3.2), as vtkSmartVolumeMapper asks.
   */
  int IsRenderSupported(vtkRenderWindow* window, vtkVolumeProperty* property) override;

  /**
   * Always (1, 1, 1): the volume is never resampled to fit a memory budget (VTK's meaning:
   * vtkSmartVolumeMapper resamples the data when it is not 1). The interactive reduction is
   * in ImageSampleDistanceLastRender and SampleDistanceLastRender.
   */
  void GetReductionRatio(double ratio[3]) override;

  ///@{
  /**
   * RenderToImage (as VTK's mapper): the last render's colour (RGBA, unsigned char, over
   * transparent white) and depth (DepthImageScalarType; 1 where no sample shows, or with
   * ClampDepthToBackface where the ray leaves the volume) images, of the rays' grid size.
   */
  void GetDepthImage(vtkImageData*) override;
  void GetColorImage(vtkImageData*) override;
  ///@}


  /** vtkSmartVolumeMapper's vector modes (ParaView colours vectors by them). */
  enum VectorModes
  {
    DISABLED = -1, ///< the components as they are (independent, LA or RGBA)
    MAGNITUDE = 0, ///< the vectors' magnitude, one component
    COMPONENT = 1  ///< one component of the vectors, VectorComponent
  };

  ///@{
  /**
   * As vtkSmartVolumeMapper (default DISABLED): with independent components, draw the
   * magnitude of the input's vectors or one of their components instead of the components
   * (computed once per change of the data, on the CPU).
   */
  vtkSetClampMacro(VectorMode, int, DISABLED, COMPONENT);
  vtkGetMacro(VectorMode, int);
  vtkSetClampMacro(VectorComponent, int, 0, 3);
  vtkGetMacro(VectorComponent, int);
  ///@}

  ///@{
  /**
   * Layers evaluated per layer pass (segmented ray traversal; default 128, chosen by the
   * trade-off study and the benchmark scenes: fewer passes cost less fixed work per ray,
   * while rays stop inside their segment at the termination threshold). Maximum and
   * minimum intensity with BrickSkipping draw each ray as one segment (their coarse bound
   * covers it) and warn when this is set.
   */
  vtkSetClampMacro(LayersPerPass, int, 1, 4096);
  vtkGetMacro(LayersPerPass, int);
  ///@}

  enum TraversalOrders
  {
    FRONT_TO_BACK = 0,
    BACK_TO_FRONT = 1
  };

  ///@{
  /**
   * Order in which composite passes fold into the image: front to back ("under", default)
   * or back to front ("over"). The image is the same up to rounding.
   */
  vtkSetClampMacro(TraversalOrder, int, FRONT_TO_BACK, BACK_TO_FRONT);
  vtkGetMacro(TraversalOrder, int);
  void SetTraversalOrderToFrontToBack() { this->SetTraversalOrder(FRONT_TO_BACK); }
  void SetTraversalOrderToBackToFront() { this->SetTraversalOrder(BACK_TO_FRONT); }
  ///@}

  ///@{
  /**
   * Average blend: off (default) gives VTK's meaning, the mean of opacity x normalised value
   * over the samples inside AverageIPScalarRange; on gives the paper's plain mean of the
   * normalised values, sum(D) / N.
   */
  vtkSetMacro(PlainMean, bool);
  vtkGetMacro(PlainMean, bool);
  vtkBooleanMacro(PlainMean, bool);
  ///@}

  ///@{
  /**
   * Precision of the accumulation target: 32-bit float (default) or 16-bit float. The ray
   * buffers stay 32-bit: positions need it.
   */
  vtkSetMacro(HalfFloatAccumulation, bool);
  vtkGetMacro(HalfFloatAccumulation, bool);
  vtkBooleanMacro(HalfFloatAccumulation, bool);
  ///@}

  ///@{
  /**
   * Classify 8- and 16-bit integer data the way vtkGPUVolumeRayCastMapper does (default on):
   * VTK reads an 8-bit texel as v/256 where GL gives v/255, which scales values by 256/255.
   * Off classifies the exact values.
   */
  vtkSetMacro(VTKCompatibleIntegerScaling, bool);
  vtkGetMacro(VTKCompatibleIntegerScaling, bool);
  vtkBooleanMacro(VTKCompatibleIntegerScaling, bool);
  ///@}

  ///@{
  /**
   * Homo-region space leaping (the paper's §4.1; default on, composite blending only):
   * the volume's homo-regions are found once per change of the data; the transfer function
   * decides which are visible, their boxes (padded by one voxel for interpolation) are merged
   * into at most SpaceLeapingBoxBudget boxes (default 512), and rays are clipped to the hull
   * of those boxes, on the same sample lattice. A transfer-function edit re-queries the
   * regions; it does not rescan the voxels.
   */
  vtkSetMacro(SpaceLeaping, bool);
  vtkGetMacro(SpaceLeaping, bool);
  vtkBooleanMacro(SpaceLeaping, bool);
  vtkSetClampMacro(SpaceLeapingBoxBudget, int, 1, 65536);
  vtkGetMacro(SpaceLeapingBoxBudget, int);
  /**
   * Whether the homo-region pass runs on a worker thread (default on): the first frames of
   * new data clip rays to the hull of the visible min-max bricks (exactly, only looser)
   * until the regions are ready, so that the first picture does not wait for them. Off: the
   * pass runs in the first render of the data.
   */
  vtkSetMacro(BackgroundSpaceLeaping, bool);
  vtkGetMacro(BackgroundSpaceLeaping, bool);
  vtkBooleanMacro(BackgroundSpaceLeaping, bool);
  /** Boxes of the last render's proxy (0 without space leaping). */
  vtkGetMacro(NumberOfProxyBoxesLastRender, int);
  enum HullKinds
  {
    HULL_NONE = 0,   ///< no hull: rays span the volume's box
    HULL_BRICKS = 1, ///< the visible min-max bricks (before or without the regions)
    HULL_REGIONS = 2 ///< the visible homo-region boxes (and the bricks they leave out)
  };
  /** Which hull the last render clipped rays to (HullKinds). */
  vtkGetMacro(HullLastRender, int);
  /** Number of homo-region passes over the voxels so far. */
  vtkGetMacro(NumberOfRegionScans, int);
  ///@}

  ///@{
  /**
   * Time series (default on): a playback, data that changes every frame or two (a new scalar
   * array, or the array modified, while the one before was drawn fewer than
   * TimeSeriesSettleFrames frames, default 3; see vdlsTimeSeries.h), is drawn without the
   * preprocessing that cannot pay back before the next step: the frames of such a step leave
   * out the homo-region pass of space leaping (a running pass is stopped) and clip rays to
   * the hull of the visible min-max bricks instead (HullLastRender). Once a step stays for
   * TimeSeriesSettleFrames frames, every acceleration comes back (the regions computed in
   * the background, the bricks' hull used until they are ready). The min-max bricks and the
   * gradient atlas are built for every step: they pay back within the frame (README, "Time
   * series"). Exact: the picture is the one every acceleration gives. A single edit of still
   * data is drawn with every acceleration from its first frame. 1 frame, or off: every frame
   * as new data. TimeSeriesPlaybackLastRender: the last render was such a frame of a playback.
   */
  vtkSetMacro(TimeSeriesAdaptive, bool);
  vtkGetMacro(TimeSeriesAdaptive, bool);
  vtkBooleanMacro(TimeSeriesAdaptive, bool);
  vtkSetClampMacro(TimeSeriesSettleFrames, int, 1, 1000);
  vtkGetMacro(TimeSeriesSettleFrames, int);
  vtkGetMacro(TimeSeriesPlaybackLastRender, bool);
  ///@}

  ///@{
  /**
   * In-ray empty-space skipping (default on, composite blending): min-max bricks of
   * BrickSize^3 voxels (default 8) are computed once per change of the data; the transfer
   * function marks the bricks that hold nothing visible, and a ray jumps over such a brick
   * to its far face. Exact: a sample in an empty brick is transparent. Complements the
   * homo-region hull, which only clips where rays start and end. Skipped for a frame when
   * over 90% of the bricks are visible (nothing to gain but lookups).
   */
  vtkSetMacro(BrickSkipping, bool);
  vtkGetMacro(BrickSkipping, bool);
  vtkBooleanMacro(BrickSkipping, bool);
  vtkSetClampMacro(BrickSize, int, 2, 64);
  vtkGetMacro(BrickSize, int);
  ///@}

  ///@{
  /**
   * Precomputed gradients for shaded composite rendering (default on): the visible bricks
   * (those BrickSkipping keeps; all of them when it is off) hold value and central-
   * difference gradient per voxel in one atlas texture, so that a sample is one filtered
   * read instead of seven. The same gradient as on the fly (trilinear interpolation commutes
   * with central differences); with CompactGradients value and gradient are quantised to a
   * byte on scales of each brick's own. Only the visible bricks are stored: 4 bytes per
   * stored voxel for 8-bit data and 6 for other data (plus the one-voxel overlap per brick)
   * with CompactGradients, else 8 (8-bit data) or 16. Used only while it fits MaximumExtraVolumeBytesPerVoxel; otherwise, and
   * off, gradients on the fly from the plain volume texture (the same picture, within the
   * quality tolerance; about half the shaded speed on llvmpipe).
   * GetGradientAtlasUsedLastRender() says which the last render took.
   */
  vtkSetMacro(PrecomputedGradients, bool);
  vtkGetMacro(PrecomputedGradients, bool);
  vtkBooleanMacro(PrecomputedGradients, bool);
  vtkGetMacro(GradientAtlasUsedLastRender, bool);
  ///@}

  ///@{
  /**
   * Memory against speed: the most bytes per voxel of volume texture
   * (GetVolumeTextureBytes()) that accelerations may hold above the plain volume texture
   * (VTK's own: 1, 2 or 4 bytes per voxel and component for 8-bit, 16-bit and other data).
   * Default 1: shaded volumes take at most VTK's bytes per voxel + 1. The gradient atlas of
   * PrecomputedGradients replaces the plain texture and is used only when it fits (the
   * CompactGradients atlas fits where the visible bricks hold under about a third of an 8-bit
   * or 16-bit volume, 5/9 of a float one; with PreIntegration, which keeps the plain texture
   * beside it, the atlas alone must fit the extra bytes); a large value (VTK_FLOAT_MAX)
   * always allows it, 0 only where it is no larger than the plain texture.
   */
  vtkSetClampMacro(MaximumExtraVolumeBytesPerVoxel, double, 0.0, VTK_FLOAT_MAX);
  vtkGetMacro(MaximumExtraVolumeBytesPerVoxel, double);
  ///@}

  ///@{
  /**
   * Volumes too big for one texture are drawn by partitions (boxes of the volume, each its
   * own texture with a border of a few texels, drawn one after the other in visibility
   * order; the same picture as one texture). MaximumTextureSize: the most texels per axis
   * of a volume texture; 0 (default) is the context's GL_MAX_3D_TEXTURE_SIZE, a smaller
   * value partitions earlier (a larger one is capped at the context's).
   * MaximumVolumeTextureBytes: the budget of the volume texture; over it the partitions
   * share one texture, uploaded partition by partition in every frame (streaming: slower,
   * but within the budget). 0 (default) takes MaxMemoryFraction of the video memory the
   * context reports (NVIDIA's and AMD's drivers), no budget where it reports none (Mesa).
   * GetNumberOfPartitionsLastRender(): 1 when the volume fit one texture (0 when no volume
   * texture was drawn from, as with the gradient atlas alone).
   */
  vtkSetClampMacro(MaximumTextureSize, int, 0, VTK_INT_MAX);
  vtkGetMacro(MaximumTextureSize, int);
  vtkSetClampMacro(MaximumVolumeTextureBytes, double, 0.0, VTK_DOUBLE_MAX);
  vtkGetMacro(MaximumVolumeTextureBytes, double);
  vtkGetMacro(NumberOfPartitionsLastRender, int);
  ///@}

  ///@{
  /**
   * Pre-integrated classification (Engel et al. 2001) for composite blending of one
   * component with 1D transfer functions, shaded or not (default off): each ray segment
   * between two consecutive samples is classified by the exact emission-absorption integral
   * for a value varying linearly from the front sample's to the back sample's, from a
   * 256 x 256 table built in double from the functions (rebuilt when they or the sample
   * distance change; VTK's unit distance, so that on and off converge to the same picture).
   * A segment is shaded (and weighted by gradient opacity) with the mean of its two ends'
   * gradients; the ray's tail, from its last sample to where it ends, is one more, shorter
   * segment; a segment with one end in a skipped brick, atlas page or outside the hull reads
   * that end from the volume texture (kept while pre-integrating), so that every
   * acceleration leaves the picture as it is. A segment whose front is cropped, masked or NaN
   * is the point sample. Sharp functions (spikes, narrow bands) then need a far longer sample
   * distance for the same accuracy; see README's trade-off study. Ignored, with a warning,
   * for several components, label maps and 2D transfer functions, and for the maximum,
   * minimum, average and additive blends (which classify samples, not segments). The
   * iso-surface blend needs no table: it finds each iso-surface on the segment between two
   * samples exactly (the band filter's pre-integration), with or without this setting.
   * TargetError, when set, decides it instead.
   */
  vtkSetMacro(PreIntegration, bool);
  vtkGetMacro(PreIntegration, bool);
  vtkBooleanMacro(PreIntegration, bool);
  ///@}

  ///@{
  /**
   * An accuracy target instead of a sample distance: the PSNR (dB) that the still picture
   * should reach against the converged image (the float64 reference's); 0, the default, for
   * none. With a target, frames of composite, one-component point data with 1D functions use
   * the sample distance (1/8 to 64 voxel spacings) and pre-integration that an error model
   * chooses (vtkVDLSAccuracyTarget: the view's rays on a sparse grid, integrated on the CPU in
   * double at the candidate settings and converged): the cheapest whose estimated PSNR
   * reaches the target, drawn at image sample distance 1. SampleDistance, PreIntegration and
   * ImageSampleDistance are then not read;
   * AutoAdjustSampleDistances still coarsens interactive frames. The choice is made again
   * when the data, the volume property or the target change, for the view of that frame.
   * Other scenes warn once and use SampleDistance. GetEstimatedErrorLastRender(): the
   * model's PSNR estimate (dB) of the last render's choice (0 without a target);
   * GetPreIntegrationLastRender(): whether the last render pre-integrated.
   */
  vtkSetClampMacro(TargetError, double, 0.0, 200.0);
  vtkGetMacro(TargetError, double);
  vtkGetMacro(EstimatedErrorLastRender, double);
  vtkGetMacro(PreIntegrationLastRender, bool);
  ///@}

  ///@{
  /**
   * With PrecomputedGradients: value and gradient quantised on per-brick scales, as bytes
   * for 8-bit data (4 bytes per stored voxel), for other data as a 16-bit value and 10-bit
   * gradient components (6 bytes) (default on: within 1 dB of gradients on the fly against a
   * float64 reference, see README), or off: exact, 8 bytes for
   * 8-bit data (0.3-0.9 dB closer to the fine reference than VTK on llvmpipe, where 8-bit
   * textures are filtered to whole bytes) and 16 for the others. Bricks with a NaN cannot be
   * quantised: such data takes the exact atlas.
   */
  vtkSetMacro(CompactGradients, bool);
  vtkGetMacro(CompactGradients, bool);
  vtkBooleanMacro(CompactGradients, bool);
  ///@}

  ///@{
  /**
   * Dynamic screen quadtree (the paper's §4.2; default on): leaf tiles of QuadtreeLeafSize
   * pixels (default 64) keep their rays' largest sample count (LMSP); siblings whose LMSPs
   * differ by less than QuadtreeMergeThreshold layers (default 64) merge; each node is drawn
   * only for its own number of layers. Off: every pass covers the volume's whole projection.
   * A tree that would save under 30% of the fragment work is not used for that pass
   * (measured: on llvmpipe small quads cost more than their early-discarded fragments, so
   * the defaults are coarse: 64-pixel leaves merged within 64 layers).
   */
  vtkSetMacro(ScreenQuadtree, bool);
  vtkGetMacro(ScreenQuadtree, bool);
  vtkBooleanMacro(ScreenQuadtree, bool);
  vtkSetClampMacro(QuadtreeLeafSize, int, 1, 1024);
  vtkGetMacro(QuadtreeLeafSize, int);
  vtkSetClampMacro(QuadtreeMergeThreshold, int, 0, VTK_INT_MAX);
  vtkGetMacro(QuadtreeMergeThreshold, int);
  ///@}

  ///@{
  /**
   * Early ray termination (the paper's future work; default on, front-to-back composite and
   * iso-surface only): every TerminationCheckInterval passes (default 1) the accumulated
   * opacity is read back; rays past EarlyRayTerminationThreshold (default 1 - 1/255, VTK's)
   * are masked out of later passes and dropped from the quadtree, and the others stop inside
   * their segment as soon as they pass it.
   */
  vtkSetMacro(EarlyRayTermination, bool);
  vtkGetMacro(EarlyRayTermination, bool);
  vtkBooleanMacro(EarlyRayTermination, bool);
  vtkSetClampMacro(EarlyRayTerminationThreshold, double, 0.0, 1.0);
  vtkGetMacro(EarlyRayTerminationThreshold, double);
  vtkSetClampMacro(TerminationCheckInterval, int, 1, 1024);
  vtkGetMacro(TerminationCheckInterval, int);
  ///@}

  ///@{
  /**
   * Ray fragments of the last render: the fragment invocations of all layer passes (each
   * costs at least the early outside-volume test), and the number of quadtree nodes drawn.
   */
  vtkGetMacro(NumberOfRayFragmentsLastRender, double);
  vtkGetMacro(NumberOfQuadtreeNodesLastRender, int);
  ///@}

  ///@{
  /**
   * Statistics of the last render: samples evaluated, layer passes drawn, layers (the
   * largest sample count of any ray), seconds spent, and bytes of GPU memory held by the
   * volume texture, the tables and the render targets.
   */
  vtkGetMacro(NumberOfSamplesLastRender, double);
  vtkGetMacro(NumberOfPassesLastRender, int);
  vtkGetMacro(NumberOfLayersLastRender, int);
  vtkGetMacro(SampleDistanceLastRender, double);
  ///@}

  ///@{
  /**
   * The image sample distance of the last render: ImageSampleDistance, or with
   * AutoAdjustSampleDistances on the coarser one that the renderer's time budget asked for
   * (between MinimumImageSampleDistance and MaximumImageSampleDistance; past the largest, the
   * sample distance grows too: see SampleDistanceLastRender).
   */
  vtkGetMacro(ImageSampleDistanceLastRender, double);
  double GetTextureBytes() const;
  /**
   * Bytes of the textures that hold the volume itself (scalar texture, gradient atlas and
   * its pages, brick occupancy and extremes, mask, second array), without tables and
   * per-pixel targets.
   */
  double GetVolumeTextureBytes() const;
  ///@}

  /**
   * Number of times the volume was uploaded, and the tables rebuilt (for tests of what is
   * redone when).
   */
  int GetNumberOfVolumeUploads() const;
  /**
   * Number of gradient atlas builds so far (data changes, and visible-brick changes that do
   * not fit the atlas's free slots), and of in-place refreshes (the other visible-brick
   * changes: only newly visible bricks are uploaded).
   */
  int GetNumberOfGradientAtlasBuilds() const;
  int GetNumberOfGradientAtlasRefreshes() const;
  int GetNumberOfTableBuilds() const;

  void Render(vtkRenderer* ren, vtkVolume* vol) override;
  void ReleaseGraphicsResources(vtkWindow* window) override;

protected:
  vtkVDLSVolumeMapper();
  ~vtkVDLSVolumeMapper() override;

  // vtkGPUVolumeRayCastMapper's block-rendering hooks: Render() does all of it.
  void PreRender(vtkRenderer*, vtkVolume*, double[6], double[2], int, unsigned int) override {}
  void RenderBlock(vtkRenderer*, vtkVolume*, unsigned int) override {}
  void PostRender(vtkRenderer*, int) override {}

  /**
   * Checks the input; returns the scalars to render (`cells`: they are cell data), or null
   * after an error.
   */
  vtkDataArray* ValidateScalars(vtkImageData* input, bool& cells);


  /**
   * With VectorMode MAGNITUDE or COMPONENT and independent components of `scalars`: the
   * one-component array to draw (kept while the input is unchanged); otherwise `scalars`.
   */
  vtkDataArray* ReduceComponents(vtkDataArray* scalars, vtkVolume* vol);

  /** A vtkWarningMacro naming `setting`, once per mapper and setting. */
  void WarnOnce(const std::string& setting, const std::string& message);

  /** A vtkErrorMacro, once until the input, the mapper, the volume or its property change. */
  void ErrorOnce(const std::string& message);

  /** The world sample distance of this frame (VTK's rules), or <= 0 after an error. */
  double ComputeSampleDistance(vtkImageData* input, vtkVolume* vol);

  /** What one frame computes once and its steps share (defined in the .cxx). */
  struct Frame;

  /**
   * Rebuilds the classification tables when the property, the data's ranges or the sample
   * distance changed.
   */
  bool UpdateTables(vtkVolume* vol, Frame& f);
  /** TargetError: sets f's sample distance and pre-integration from the error model. */
  void ChooseForTarget(vtkRenderer* ren, vtkVolume* vol, Frame& f);

  /**
   * The kind of data of this frame: several components (independent, LA, RGBA), the mask
   * (binary or label map) and the 2D transfer function, checked against what can be drawn.
   */
  bool SetUpData(vtkVolume* vol, Frame& f);

  /** The mask's and the 2D transfer function's second array's textures. */
  bool SetUpMaskAndSecondArray(Frame& f);

  /**
   * Space leaping: the visible homo-region boxes for the current data and opacity, in index
   * space (voxel (0,0,0) of the extent at 0). Returns false after an error.
   */
  bool UpdateVisibleBoxes(vtkVolume* vol, const Frame& f, bool& ready);

  /**
   * In-ray skipping: the occupancy texture of the min-max bricks for the current data and
   * classification table, or null after an error.
   */
  vtkTextureObject* UpdateOccupancy(const Frame& f);

  /** Whether this frame is one of a playback (TimeSeriesAdaptive), into `f`. */
  void UpdateTimeSeries(vtkRenderer* ren, Frame& f);

  /** The min-max bricks of the current data (per component); false after an error. */
  bool UpdateBricks(const Frame& f);

  /**
   * Maximum and minimum intensity: the per-brick maximum (minimum) in texture units, and the
   * data's (`global`), or null after an error.
   */
  vtkTextureObject* UpdateExtremes(const Frame& f, float& global);

  /** Copies the opaque geometry's depth of the renderer's viewport, when there is any. */
  vtkTextureObject* CaptureDepth(
    vtkRenderer* ren, vtkOpenGLRenderWindow* context, const int viewport[4]);

  /**
   * Warns once per setting of the mapper, volume, property and renderer that is not
   * honoured; returns false (after an error) where drawing anyway would mislead. Inside
   * VTK's dual depth peeling it finds the peeling stage (into `f`), or draws the volume
   * after the translucent geometry where it cannot take part.
   */
  bool CheckSettings(vtkRenderer* ren, vtkVolume* vol, Frame& f);

  ///@{
  /** The steps of Render(), in order. Each returns false when nothing is to be drawn. */
  bool SetUpFrame(vtkRenderer* ren, vtkVolume* vol, Frame& f);
  bool SetUpClipping(Frame& f);
  bool SetUpHull(vtkVolume* vol, Frame& f);
  bool SetUpRays(vtkRenderer* ren, Frame& f);
  bool SetUpAccelerations(Frame& f);
  bool SetUpVolumeTexture(Frame& f);
  void SetUpShading(vtkRenderer* ren, Frame& f);
  void ForwardShaderEvent(vtkObject* caller, unsigned long event, void* program);
  void DrawPeelStage(vtkRenderer* ren, vtkVolume* vol, Frame& f);
  void SetUpOutput(vtkHardwareSelector* selector, Frame& f);
  void DrawLayerPasses(Frame& f);
  ///@}

  double SampleDistanceLastRender = 0;
  double ImageSampleDistanceLastRender = 1;
  std::unique_ptr<vdls::ReductionModel> Timing; ///< frame times, for the interactive reduction
  static constexpr int DefaultLayersPerPass = 128;
  int LayersPerPass = DefaultLayersPerPass;
  int VectorMode = DISABLED;
  int VectorComponent = 0;
  int TraversalOrder = FRONT_TO_BACK;
  bool PlainMean = false;
  bool HalfFloatAccumulation = false;
  bool VTKCompatibleIntegerScaling = true;

  bool SpaceLeaping = true;
  bool BackgroundSpaceLeaping = true;
  int SpaceLeapingBoxBudget = 512;
  int NumberOfProxyBoxesLastRender = 0;
  int HullLastRender = HULL_NONE;
  int NumberOfRegionScans = 0;
  bool TimeSeriesAdaptive = true;
  int TimeSeriesSettleFrames = 3;
  bool TimeSeriesPlaybackLastRender = false;
  bool BrickSkipping = true;
  bool PrecomputedGradients = true;
  bool CompactGradients = true;
  bool GradientAtlasUsedLastRender = false;
  double MaximumExtraVolumeBytesPerVoxel = 1.0;
  int MaximumTextureSize = 0;
  double MaximumVolumeTextureBytes = 0.0;
  int NumberOfPartitionsLastRender = 0;
  bool PreIntegration = false;
  double TargetError = 0.0;
  double EstimatedErrorLastRender = 0.0;
  bool PreIntegrationLastRender = false;
  int BrickSize = 8;
  bool EarlyRayTermination = true;
  double EarlyRayTerminationThreshold = 1.0 - 1.0 / 255.0;
  int TerminationCheckInterval = 1;
  bool ScreenQuadtree = true;
  int QuadtreeLeafSize = 64;
  int QuadtreeMergeThreshold = 64;
  double NumberOfRayFragmentsLastRender = 0;
  int NumberOfQuadtreeNodesLastRender = 0;
  double NumberOfSamplesLastRender = 0;
  int NumberOfPassesLastRender = 0;
  int NumberOfLayersLastRender = 0;

private:
  vtkVDLSVolumeMapper(const vtkVDLSVolumeMapper&) = delete;
  void operator=(const vtkVDLSVolumeMapper&) = delete;

  /** What the visible homo-region boxes were merged for. */
  struct BoxesKey
  {
    int Budget = 0;
    double ValueScale[2] = { 0, 0 };
    bool NativeOpacity = false; ///< ScalarOpacityRangeType NATIVE
    int TableBuild = -1;        ///< 2D transfer functions: the table build classified
    bool operator==(const BoxesKey& o) const;
  };
  /** What the brick occupancy texture was classified for. */
  struct OccupancyKey
  {
    int TableBuild = -1;
    int BrickSize = 0;
    int MaskMode = 0;
    bool MaskBlend = false;   ///< a label map's blend factor is not 0
    vtkMTimeType Weights = 0; ///< the property's time (component weights)
    bool operator==(const OccupancyKey& o) const;
  };

  vtkSmartPointer<vtkVDLSVolumeTexture> Volume;
  vtkSmartPointer<vtkVDLSPartitionedVolume> Partitions; ///< a volume too big for one texture
  vtkSmartPointer<vtkVDLSRaySetupPass> RaySetup;
  vtkSmartPointer<vtkVDLSLayerPass> Layers;
  vtkSmartPointer<vtkVDLSPeelingFallback> PeelingFallback;
  vtkSmartPointer<vtkVDLSImageTarget> ImageTarget;
  vtkSmartPointer<vtkVDLSPeelPass> Peel;
  vtkSmartPointer<vtkVDLSClassification> Classification;
  vtkSmartPointer<vtkDataArray> Reduced; ///< VectorMode's one-component array
  vtkDataArray* ReducedFrom = nullptr;   // compared, never dereferenced
  vtkMTimeType ReducedTime = 0;
  int ReducedMode[2] = { DISABLED, 0 };
  vtkSmartPointer<vtkVDLSVolumeTexture> MaskVolume;
  vtkSmartPointer<vtkVDLSVolumeTexture> YAxisVolume;
  vtkSmartPointer<vtkTextureObject> Depth;
  std::set<std::string> Warned;      // settings already reported
  std::set<std::string> ErrorsGiven; // errors reported since ErrorKey last changed
  std::array<vtkMTimeType, 4> ErrorKey{ { 0, 0, 0, 0 } };
  vtkSmartPointer<vtkVDLSBackgroundRegions> Regions;
  vtkMTimeType BoxesTime = 0;
  BoxesKey VisibleBoxesKey;
  std::vector<std::array<double, 6>> VisibleBoxes;
  int VisibleBoxesBuilds = 0;
  vtkSmartPointer<vtkVDLSAccuracyTarget> AccuracyTarget;
  std::array<vtkMTimeType, 6> TargetKey{ { 0, 0, 0, 0, 0, 0 } }; ///< what the choice is for
  double TargetFor = 0.0;
  double TargetDistance = 1.0; ///< the choice, in mean voxel spacings
  bool TargetPreIntegration = false;
  double TargetEstimate = 0.0;
  // The visible bricks the boxes leave out (vdls::BrickMap::Uncovered), for the builds of
  // VisibleBoxes and of the occupancy they were computed from.
  std::vector<std::array<double, 6>> HullBricks;
  std::array<int, 2> HullBricksFor{ { -1, -1 } };
  int OccupancyBuilds = 0;
  std::unique_ptr<vdls::TimeSeriesPolicy> TimeSeries;
  std::vector<std::array<double, 6>> BrickHull;  ///< a playback's hull, of the occupancy build
  std::array<int, 2> BrickHullFor{ { -1, -1 } }; ///< occupancy build, box budget
  std::vector<std::unique_ptr<vdls::BrickMap>> Bricks; ///< per component
  vtkDataArray* BricksArray = nullptr;
  vtkMTimeType BricksTime = 0;
  std::unique_ptr<vdls::BrickMap> MaskBricks;
  vtkDataArray* MaskBricksArray = nullptr;
  vtkMTimeType MaskBricksTime = 0;
  OccupancyKey OccupancyBuiltFor;
  vtkSmartPointer<vtkTextureObject> Occupancy;
  vtkSmartPointer<vtkTextureObject> Extremes; ///< per-brick maximum or minimum
  bool ExtremesBuilt = false;                 ///< for the current bricks (min and max)
  std::vector<unsigned char> OccupancyBytes;  // per brick, 255: visible
  double OccupiedBrickFraction = 1.0;
  vtkSmartPointer<vtkVDLSGradientAtlasTexture> GradientAtlas;
};

#endif
