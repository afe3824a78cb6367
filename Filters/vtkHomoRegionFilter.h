// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkHomoRegionFilter
 * @brief   Finds the homo-regions of a scalar volume and emits their bounding boxes.
 *
 * The view-independent structure of View Dependent Layer Sampling (Chen, Peng, Bao 2006,
 * §4.1). Voxels are sorted into buckets ("iso-value lists"): for 8-bit integer data the
 * bucket is the value itself (256 buckets, signed char offset by 128); for other types
 * NumberOfBuckets equal intervals over the finite scalar range (or BucketRange), bucket =
 * clamp(floor((v - lo) N / (hi - lo)), 0, N - 1). A homo-region is a maximal set of
 * face-connected (6-connected) voxels of one bucket. NaN and infinite voxels belong to no
 * region.
 *
 * Output (vtkPolyData): one box per region (or per bucket in Buckets mode) as six quads in
 * world coordinates, with cell data `RegionId`, and field data with one tuple per region:
 * `RegionExtent` (6 ints, inclusive index extent), `RegionBounds` (6 doubles, world),
 * `RegionBucket` (int), `RegionVoxelCount` (id type), `RegionValueRange` (2 doubles). The
 * field data (unless GenerateFieldData is off) lists every region;
 * geometry can be limited to regions of at least
 * MinimumGeometryVoxelCount voxels and to the MaximumNumberOfGeometryBoxes largest ones, so
 * that noisy data with millions of regions does not explode the output.
 *
 * After an update, ComputeVisibleBoxes() answers the mapper's question, which boxes an
 * opacity function leaves non-transparent, merged into a box budget, without touching the
 * voxels again.
 *
 * The filter needs the whole extent of a one-component image; it does not follow the
 * image's direction matrix (boxes are axis aligned in index space mapped by origin and
 * spacing).
 */
#ifndef vtkHomoRegionFilter_h
#define vtkHomoRegionFilter_h

#include "VDLSFiltersModule.h" // For export macro
#include "vtkImageAlgorithm.h"

#include <memory> // For the region set

class vtkIntArray;
class vtkPiecewiseFunction;
class vtkPolyData;

namespace vdls
{
struct HomoRegionOptions;
struct HomoRegionSet;
struct BrickRegionSet;
enum class ScalarKind;
}

class VDLSFILTERS_EXPORT vtkHomoRegionFilter : public vtkImageAlgorithm
{
public:
  static vtkHomoRegionFilter* New();
  vtkTypeMacro(vtkHomoRegionFilter, vtkImageAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /**
   * The output is vtkPolyData (boxes and field data), not an image.
   */
  vtkPolyData* GetOutput() { return this->GetOutput(0); }
  vtkPolyData* GetOutput(int port);
  ///@}

  enum OutputModes
  {
    REGIONS = 0, ///< one box per homo-region
    BUCKETS = 1  ///< one box per bucket: the union of its regions
  };

  ///@{
  /**
   * Regions (default) or Buckets.
   */
  vtkSetClampMacro(OutputMode, int, REGIONS, BUCKETS);
  vtkGetMacro(OutputMode, int);
  void SetOutputModeToRegions() { this->SetOutputMode(REGIONS); }
  void SetOutputModeToBuckets() { this->SetOutputMode(BUCKETS); }
  ///@}

  ///@{
  /**
   * Number of equal-width buckets for data that is not 8-bit integer (default 256).
   */
  vtkSetClampMacro(NumberOfBuckets, int, 1, 65535);
  vtkGetMacro(NumberOfBuckets, int);
  ///@}

  ///@{
  /**
   * When UseBucketRange is on, buckets span BucketRange instead of the data's finite range
   * (values outside clamp into the end buckets). For 8-bit data it switches from value
   * buckets to NumberOfBuckets range buckets.
   */
  vtkSetVector2Macro(BucketRange, double);
  vtkGetVector2Macro(BucketRange, double);
  vtkSetMacro(UseBucketRange, bool);
  vtkGetMacro(UseBucketRange, bool);
  vtkBooleanMacro(UseBucketRange, bool);
  ///@}

  ///@{
  /**
   * Whether to emit box geometry at all (default on). Field data is always produced.
   */
  vtkSetMacro(GenerateGeometry, bool);
  vtkGetMacro(GenerateGeometry, bool);
  vtkBooleanMacro(GenerateGeometry, bool);
  ///@}

  ///@{
  /**
   * Whether to emit the per-region field data arrays (default on). Off keeps only the
   * region set for ComputeVisibleBoxes() and GetRegionSet(): what the mapper needs, at about
   * half the memory on noisy data.
   */
  vtkSetMacro(GenerateFieldData, bool);
  vtkGetMacro(GenerateFieldData, bool);
  vtkBooleanMacro(GenerateFieldData, bool);
  ///@}

  ///@{
  /**
   * Geometry only for regions of at least this many voxels (default 1: all).
   */
  vtkSetClampMacro(MinimumGeometryVoxelCount, vtkIdType, 1, VTK_ID_MAX);
  vtkGetMacro(MinimumGeometryVoxelCount, vtkIdType);
  ///@}

  ///@{
  /**
   * At most this many boxes of geometry, the regions with most voxels first (default
   * 100000; 0 = no limit). A warning says when boxes were left out.
   */
  vtkSetClampMacro(MaximumNumberOfGeometryBoxes, vtkIdType, 0, VTK_ID_MAX);
  vtkGetMacro(MaximumNumberOfGeometryBoxes, vtkIdType);
  ///@}

  ///@{
  /**
   * Threads of the homo-region pass (default 1; 0: vtkSMPTools' estimate when a threaded SMP
   * backend is in use, e.g. VTK_SMP_BACKEND_IN_USE=STDThread with VTK_SMP_MAX_THREADS; with
   * VTK's default Sequential backend one thread per core). The volume is labelled in z-slabs on
   * these threads and the slabs' regions are merged (vdls::ComputeHomoRegionsInSlabs); the
   * result is identical to the single-threaded pass (1). The default is 1 because the merge
   * does not pay yet: 2 threads took 0.47 s against 0.28 s for one on the 256^3 CT phantom on
   * this 2-core machine (it copies every region once more).
   */
  vtkSetClampMacro(NumberOfThreads, int, 0, 1024);
  vtkGetMacro(NumberOfThreads, int);
  ///@}

  /**
   * Number of regions (or buckets in Buckets mode) found by the last update.
   */
  vtkIdType GetNumberOfRegions() const { return this->NumberOfOutputRegions; }

  /**
   * The boxes of the regions that `opacity` leaves non-transparent (opacity > 0 somewhere
   * in the region's value range), merged into at most `budget` boxes that cover every
   * such voxel with as little extra volume as possible. Fills `extents` with one 6-int
   * tuple per box (inclusive index extents) and returns the number of boxes, or -1 (with
   * an error) before a successful update. The voxels are not read again.
   */
  int ComputeVisibleBoxes(vtkPiecewiseFunction* opacity, int budget, vtkIntArray* extents);

  /**
   * Voxels covered by the boxes of the last ComputeVisibleBoxes() call, and voxels of the
   * non-transparent regions inside them: their ratio is the query's efficiency.
   */
  vtkGetMacro(LastCoveredVoxels, vtkIdType);
  vtkGetMacro(LastVisibleVoxels, vtkIdType);

  /**
   * The regions of the last update (for C++ users such as the mapper).
   */
#if !defined(__VTK_WRAP__)
  const vdls::HomoRegionSet* GetRegionSet() const
  {
    return this->Regions.get();
  }

  /**
   * The brick-cut homo-regions of `input` (vdls::ComputeBrickRegions(): one box per bucket
   * per brick of `brickSize`^3 voxels) with this filter's bucketing, progress and abort
   * (SetAbortExecute), outside the pipeline: what the mapper's space leaping keeps, a few
   * percent of the region set's memory on noisy data. Null (and an error) for input the
   * filter would refuse. Touches none of the filter's outputs.
   */
  std::unique_ptr<vdls::BrickRegionSet> ComputeBrickRegions(vtkImageData* input, int brickSize);
#endif

protected:
  vtkHomoRegionFilter();
  ~vtkHomoRegionFilter() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int FillOutputPortInformation(int port, vtkInformation* info) override;
  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestUpdateExtent(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

#if !defined(__VTK_WRAP__)
  /**
   * Subclass hook: the regions that RequestData() turns into the output (field data,
   * geometry, GetRegionSet()). The default checks the input with CheckRegionInput() and runs
   * vdls::ComputeHomoRegionsInSlabs() on the whole image with GetRegionOptions() on
   * NumberOfThreads threads. Return null after
   * reporting an error to fail the update; a set with Status Aborted gives an empty output.
   * Extents must be in the input's index space (they are mapped to world coordinates with
   * the input's origin, spacing and direction). vtkPHomoRegionFilter overrides it to label
   * only its piece, with a bucket range reduced over all ranks, and to merge the regions that
   * cross pieces.
   */
  virtual std::unique_ptr<vdls::HomoRegionSet> ComputeRegions(vtkImageData* input);

  /**
   * The input checks of the default ComputeRegions(): a non-empty image with one-component
   * point scalars of a supported type, in standard memory layout. Fills `scalars` and `kind`
   * and returns true, or reports the error and returns false.
   */
  bool CheckRegionInput(vtkImageData* input, vtkDataArray*& scalars, vdls::ScalarKind& kind);

  /**
   * vdls::ComputeHomoRegions() options from this filter's settings (NumberOfBuckets,
   * UseBucketRange, BucketRange) with progress (up to 0.9) and abort callbacks.
   */
  vdls::HomoRegionOptions GetRegionOptions();
#endif

  int OutputMode = REGIONS;
  int NumberOfBuckets = 256;
  int NumberOfThreads = 1;
  double BucketRange[2] = { 0.0, 1.0 };
  bool UseBucketRange = false;
  bool GenerateGeometry = true;
  bool GenerateFieldData = true;
  vtkIdType MinimumGeometryVoxelCount = 1;
  vtkIdType MaximumNumberOfGeometryBoxes = 100000;
  vtkIdType LastCoveredVoxels = 0;
  vtkIdType LastVisibleVoxels = 0;
  vtkIdType NumberOfOutputRegions = 0;

private:
  vtkHomoRegionFilter(const vtkHomoRegionFilter&) = delete;
  void operator=(const vtkHomoRegionFilter&) = delete;

  std::unique_ptr<vdls::HomoRegionSet> Regions;
  double Origin[3] = { 0, 0, 0 };
  double Spacing[3] = { 1, 1, 1 };
};

#endif
