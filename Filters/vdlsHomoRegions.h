// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   vdlsHomoRegions.h
 * @brief  Homo-region extraction and visible-box queries (View Dependent Layer Sampling, 4.1).
 *
 * This is the toolkit-free algorithm core behind the VDLS homo-region filter. It depends on the
 * C++17 standard library only: no VTK, no OpenGL, no threads. All functions are reentrant (no
 * global state), so different volumes may be processed on different threads.
 *
 * A *homo-region* is a maximal set of voxels that fall into the same scalar bucket (the paper's
 * "iso-value list") and are connected through faces (6-connectivity). ComputeHomoRegions() finds
 * every homo-region of a volume and reports, per region, its bucket, inclusive index bounding box,
 * voxel count and scalar value range. The companion queries decide which regions a transfer
 * function leaves non-transparent (ComputeVisibleRegions(), ComputeVisibleBuckets()) and cover
 * those regions with a small number of disjoint boxes (ComputeVisibleBoxes()) for space leaping.
 *
 * Conventions used throughout:
 * - Volumes are contiguous single-component arrays, x fastest:
 *   `index = i + nx * (j + ny * k)`.
 * - Extents are inclusive and written `{i0, i1, j0, j1, k0, k1}` in the caller's index
 *   coordinates, i.e. voxel (i, j, k) of the array is reported as
 *   (origin[0] + i, origin[1] + j, origin[2] + k). Origins may be zero, positive or negative.
 * - Scalar values (including 64-bit integers) are converted to double for bucketing and for the
 *   reported value ranges; 64-bit integers beyond 2^53 therefore lose precision.
 * - NaN and +/-Inf voxels are *non-finite*: they belong to no region, never join two regions and
 *   are labelled -1 in the optional label output.
 */

#ifndef vdlsHomoRegions_h
#define vdlsHomoRegions_h

#ifndef VDLSFILTERS_EXPORT     // Defined empty by the core's own test, built without VTK.
#include "VDLSFiltersModule.h" // For export macro
#endif

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace vdls
{

/**
 * Scalar type of the volume handed to ComputeHomoRegions(). The enumerators map one to one onto
 * the fixed-width C++ types int8_t, uint8_t, int16_t, uint16_t, int32_t, uint32_t, int64_t,
 * uint64_t, float and double.
 */
enum class ScalarKind
{
  Int8,
  UInt8,
  Int16,
  UInt16,
  Int32,
  UInt32,
  Int64,
  UInt64,
  Float32,
  Float64
};

/** Size in bytes of one value of @p kind. */
VDLSFILTERS_EXPORT std::size_t ScalarKindSize(ScalarKind kind);

/** True for the eight integer kinds, false for Float32 and Float64. */
VDLSFILTERS_EXPORT bool IsIntegerKind(ScalarKind kind);

/** Outcome of ComputeHomoRegions(). */
enum class HomoRegionStatus
{
  Success,     ///< Regions were computed.
  Aborted,     ///< The Abort callback returned true; the result holds no regions.
  InvalidInput ///< Bad arguments; HomoRegionSet::ErrorMessage says why; no regions.
};

/**
 * Options of ComputeHomoRegions(). The defaults give the paper's setting: 256 buckets, 8-bit data
 * bucketed by value, wider data bucketed over its finite scalar range.
 */
struct HomoRegionOptions
{
  /**
   * Number of equal-width buckets for range bucketing, 1..65535. Ignored for 8-bit data unless
   * ForceRangeBuckets is set (8-bit data uses one bucket per value).
   */
  int NumberOfBuckets = 256;

  /**
   * When true, range bucketing spans BucketRange instead of the data's finite scalar range.
   * Values outside the range are clamped into the first or last bucket. BucketRange[1] must not
   * be below BucketRange[0]; equal bounds put every finite voxel into bucket 0. Ignored in 8-bit
   * value-bucket mode.
   */
  bool UseBucketRange = false;
  std::array<double, 2> BucketRange{ { 0.0, 0.0 } };

  /** Use range bucketing (NumberOfBuckets, BucketRange) for int8/uint8 data too. */
  bool ForceRangeBuckets = false;

  /**
   * Optional per-voxel output of nx*ny*nz region ids (index into the HomoRegionSet vectors), -1
   * for non-finite voxels. Written only when non-null, which costs the caller 4 bytes per voxel.
   * Its contents are unspecified unless Status is Success (an abort may leave it half written).
   * A volume with more than 2^31 - 1 regions cannot be labelled and gives InvalidInput.
   */
  std::int32_t* LabelOutput = nullptr;

  /**
   * Optional labels of the first (k = 0) and of the last (k = nz - 1) xy-slice only, nx*ny each,
   * as LabelOutput would hold them there: what a slab labelled on its own needs to be joined to
   * its neighbours (vdlsHomoRegionMerge.h) without a label volume. Written only when non-null;
   * unspecified unless Status is Success.
   */
  std::int32_t* FirstSliceLabelOutput = nullptr;
  std::int32_t* LastSliceLabelOutput = nullptr;

  /**
   * Optional: when non-null, receives one entry per region, the index (x-fastest, into this
   * volume) of the region's first voxel in scan order. Empty unless Status is Success.
   */
  std::vector<std::int64_t>* FirstVoxelOutput = nullptr;

  /**
   * Optional progress callback, called from the computing thread roughly 100 times with a
   * non-decreasing fraction in [0, 1] (and once with 1 on success).
   */
  std::function<void(double)> Progress;

  /**
   * Optional abort check, polled about as often as Progress. Returning true stops the
   * computation; the result then has Status Aborted and no regions.
   */
  std::function<bool()> Abort;
};

/**
 * Homo-regions of one volume (output of ComputeHomoRegions()), or one box per non-empty bucket
 * (output of ComputeBucketBoxes()). Region r is described by entry r of the four per-region
 * vectors, which always have equal length.
 *
 * Region order is deterministic: regions are numbered by their first voxel in x-fastest scan
 * order. Bucket boxes are numbered by increasing bucket.
 */
struct VDLSFILTERS_EXPORT HomoRegionSet
{
  HomoRegionStatus Status = HomoRegionStatus::Success;
  std::string ErrorMessage; ///< Empty unless Status is InvalidInput.

  ScalarKind Kind = ScalarKind::UInt8; ///< Scalar type of the source volume.
  /** Whole extent of the source volume, inclusive, in caller coordinates. */
  std::array<int, 6> VolumeExtent{ { 0, -1, 0, -1, 0, -1 } };

  /**
   * True in 8-bit value-bucket mode: bucket b holds exactly the value BucketLo + b
   * (uint8: value v -> bucket v; int8: value v -> bucket v + 128).
   */
  bool ValueBuckets = false;
  /** Number of buckets (256 in value-bucket mode). */
  int NumberOfBuckets = 0;
  /**
   * Bucketing range. In range mode a finite value v has bucket
   * clamp(floor((v - BucketLo) * NumberOfBuckets / (BucketHi - BucketLo)), 0, NumberOfBuckets-1)
   * (bucket 0 when BucketHi == BucketLo). In value mode BucketLo is the value of bucket 0 and
   * BucketHi = BucketLo + 255.
   */
  double BucketLo = 0.0;
  double BucketHi = 0.0;

  /** Finite scalar range {min, max} of the volume; {0, 0} if it has no finite voxel. */
  std::array<double, 2> DataRange{ { 0.0, 0.0 } };
  std::int64_t NumberOfFiniteVoxels = 0;    ///< Voxels that belong to some region.
  std::int64_t NumberOfNonFiniteVoxels = 0; ///< NaN and +/-Inf voxels.

  std::vector<int> Bucket;                       ///< Bucket of each region.
  std::vector<std::array<int, 6>> Extent;        ///< Inclusive {i0,i1,j0,j1,k0,k1} per region.
  std::vector<std::int64_t> VoxelCount;          ///< Voxels per region.
  std::vector<std::array<double, 2>> ValueRange; ///< {min, max} scalar value per region.

  /** Number of regions (or bucket boxes). */
  std::size_t GetNumberOfRegions() const { return this->Bucket.size(); }

  /**
   * Bucket of a scalar value under this set's bucketing, using exactly the formula of
   * ComputeHomoRegions(); -1 for NaN/Inf and, in value mode, for values that are not one of the
   * 256 bucket values.
   */
  int ComputeBucket(double value) const;

  /**
   * Nominal value interval {lo, hi} of bucket @p b: {BucketLo + b, BucketLo + b} in value mode,
   * else the b-th of NumberOfBuckets equal slices of [BucketLo, BucketHi]. With a BucketRange
   * override, clamped data below/above the range also lands in the first/last bucket; this
   * function does not include that.
   */
  std::array<double, 2> GetBucketInterval(int b) const;
};

/**
 * Finds all homo-regions of a volume.
 *
 * Works in a single thread, in time linear in the voxel count (plus near-constant union-find
 * overhead) with a few sequential passes over the data: a finite-range pass, a run-counting pass,
 * a pass that run-length encodes every x-row into runs of equal bucket and unites each run with
 * overlapping same-bucket runs of the rows (j-1, k) and (j, k-1), and a pass that numbers the
 * regions and accumulates their statistics. Working memory besides the result is 6 bytes per run
 * (a 2-byte start, 4 bytes more when nx > 65536; a 4-byte union-find parent, 8 bytes when the
 * volume has 2^32 or more voxels), i.e. at most 6 bytes per voxel on pure noise and about 2 on
 * typical scans, plus 4 bytes per row and per voxel of one xy-slice. The result takes 52 bytes
 * per region.
 *
 * It does not resample, smooth or threshold the data, does not merge regions of different buckets
 * and does not treat multi-component data (pass one contiguous component).
 *
 * @param kind    scalar type of @p scalars
 * @param scalars nx*ny*nz values, x fastest; may be null only when a dimension is 0
 * @param dims    {nx, ny, nz}, each >= 0 (a zero dimension gives an empty result)
 * @param origin  index of the first voxel in the caller's coordinates (the extent start)
 * @param options bucketing, optional label output, progress and abort callbacks
 * @return the regions; check Status first.
 */
VDLSFILTERS_EXPORT HomoRegionSet ComputeHomoRegions(ScalarKind kind, const void* scalars,
  const int dims[3], const int origin[3], const HomoRegionOptions& options = HomoRegionOptions());

/**
 * Finite range of @p count values of @p kind (NaN and +/-Inf left out), as ComputeHomoRegions()
 * finds its DataRange: the extremes in the scalar type, then converted to double. Returns false
 * (and leaves @p range alone) when no value is finite. Adds the number of non-finite values to
 * @p nonFinite when it is non-null.
 */
VDLSFILTERS_EXPORT bool ComputeFiniteRange(ScalarKind kind, const void* values, std::size_t count,
  std::array<double, 2>& range, std::int64_t* nonFinite = nullptr);

/**
 * One box per non-empty bucket: the bounding box of the union of the bucket's regions, their
 * summed voxel count and joint value range (the paper's 256-box space-leaping contour, tested
 * with 6 comparisons per box). Entries are in increasing bucket order. The result is a
 * HomoRegionSet whose "regions" are these bucket boxes; they are neither connected nor disjoint.
 * It can be passed to the visibility and box queries below like a region set.
 */
VDLSFILTERS_EXPORT HomoRegionSet ComputeBucketBoxes(const HomoRegionSet& regions);

/** Opacity transfer function: scalar value -> opacity; any value > 0 counts as visible. */
using OpacityFunction = std::function<double(double)>;

/**
 * Per-region visibility: entry r is 1 when @p opacity is positive somewhere on
 * [ValueRange[r][0], ValueRange[r][1]] as far as sampling can tell, else 0. Never looks at voxels.
 *
 * Sampling: the opacity is evaluated once per call of this function on a grid over the set's
 * DataRange (values outside it occur in no region); a region tests the grid points that lie in its
 * value range.
 * - Integer data with DataRange[1] - DataRange[0] <= max(65535, G), G = min(NumberOfBuckets *
 *   samplesPerBucket, 2^20), and |values| <= 2^53 (always true for 8- and 16-bit data) is sampled
 *   at every integer of DataRange, which is exact: a region is visible iff the opacity is
 *   positive at some integer of its value range.
 * - Otherwise the grid has G + 1 evenly spaced points,
 *   both ends of DataRange included, and a region none of whose grid points is positive is also
 *   tested at its exact min and max value (so single-valued regions are decided exactly). An
 *   opacity peak narrower than the grid spacing that falls strictly inside a region's value
 *   range, away from its ends, can be missed; raise samplesPerBucket if that matters.
 * An empty (null) @p opacity makes every region visible.
 *
 * @param samplesPerBucket grid intervals per bucket width, clamped to [1, 4096]; default 16
 */
VDLSFILTERS_EXPORT std::vector<std::uint8_t> ComputeVisibleRegions(
  const HomoRegionSet& regions, const OpacityFunction& opacity, int samplesPerBucket = 16);

/**
 * Per-bucket visibility (size NumberOfBuckets): entry b is 1 when @p opacity is positive somewhere
 * on the bucket's value interval as far as the sampling of ComputeVisibleRegions() can tell.
 * The interval is the single value in value mode, else GetBucketInterval(b) extended to the data
 * range for the first and last bucket, and clipped to DataRange. Buckets whose interval lies
 * outside DataRange come out 0 (no voxel can be in them); other buckets may be 1 without data.
 */
VDLSFILTERS_EXPORT std::vector<std::uint8_t> ComputeVisibleBuckets(
  const HomoRegionSet& regions, const OpacityFunction& opacity, int samplesPerBucket = 16);

/**
 * Per-region visibility from per-bucket visibility: region r is visible iff
 * bucketVisible[Bucket[r]] is non-zero. Buckets beyond the vector's end count as visible.
 * Coarser than ComputeVisibleRegions() (a bucket is visible when any part of it is), never less
 * conservative than the bucket vector it is given.
 */
VDLSFILTERS_EXPORT std::vector<std::uint8_t> VisibleRegionsFromBuckets(
  const HomoRegionSet& regions, const std::vector<std::uint8_t>& bucketVisible);

/** Result of ComputeVisibleBoxes(). */
struct VisibleBoxSet
{
  /** Inclusive boxes {i0,i1,j0,j1,k0,k1} in caller coordinates; pairwise disjoint. */
  std::vector<std::array<int, 6>> Boxes;
  /** Voxels inside the boxes: the sum of their volumes (also the union's, as they are disjoint). */
  std::int64_t CoveredVoxels = 0;
  /** Voxels of the visible regions (the part of CoveredVoxels that is not empty space). */
  std::int64_t VisibleVoxels = 0;
  /** Number of visible regions. */
  std::int64_t NumberOfVisibleRegions = 0;
};

/**
 * Covers the bounding boxes of all visible regions with at most @p maxBoxes pairwise disjoint
 * boxes of small total volume. Needs no voxel data: it works on the region boxes only.
 *
 * Guarantee: every voxel of every visible region (in fact every voxel of every visible region's
 * bounding box) lies inside exactly one output box. No box is output when no region is visible.
 *
 * Method: the volume is split into a grid of bricks (about 16 * maxBoxes for budgets up to 1024,
 * fewer per box for larger budgets to bound the cost, never more than 32768, and one voxel per
 * brick when the volume is that small); each brick keeps the bounding box of the visible region
 * boxes clipped to it. If at most maxBoxes bricks are occupied their boxes are the answer.
 * Otherwise a k-d hierarchy over the bricks (split at the middle of the longest side) is solved
 * exactly by a tree knapsack: for every budget it picks, per node, either one box around the
 * node's content or the best split of the budget between its halves, minimising the total box
 * volume (ties go to fewer boxes). Boxes are thus optimal under that hierarchy and brick
 * resolution, not globally.
 * Cost: O(visible regions * bricks each touches) + O(bricks * min(maxBoxes, bricks)), a few
 * milliseconds for a million regions and the default budget.
 *
 * @param regionVisible per-region flags (e.g. from ComputeVisibleRegions()); regions past its end
 *                      count as visible
 * @param maxBoxes      box budget; values below 1 are treated as 1
 */
VDLSFILTERS_EXPORT VisibleBoxSet ComputeVisibleBoxes(
  const HomoRegionSet& regions, const std::vector<std::uint8_t>& regionVisible, int maxBoxes = 512);

/**
 * Homo-regions cut at the faces of bricks of BrickSize^3 voxels, with the pieces of one bucket
 * in one brick joined: per brick, one entry per bucket that occurs in it, holding the bounding
 * box of that bucket's voxels in the brick, their number and (range buckets) their value
 * range. This is what space leaping reads of the regions (the boxes around the voxels a
 * transfer function shows), in a fraction of their memory on noisy data: entries are bounded
 * by the buckets a brick holds, where regions multiply with the noise (52 bytes a region and
 * a region every 3-4 voxels on the noisy CT phantom; here 8 bytes an entry, 16 with range
 * buckets, and an entry per ~100 voxels there). Every box lies inside its brick, so the
 * cover of the visible entries is never coarser than that of the visible regions clipped to
 * the same bricks.
 *
 * Header holds what ComputeHomoRegions() would report besides the regions (status, extent,
 * bucketing, ranges, counts); its per-region vectors stay empty. Entries are numbered brick
 * by brick (x fastest), within a brick by the first voxel of their bucket in scan order.
 */
struct VDLSFILTERS_EXPORT BrickRegionSet
{
  HomoRegionSet Header;
  int BrickSize = 16;                       ///< 2..32
  std::array<int, 3> Bricks{ { 0, 0, 0 } }; ///< bricks per axis
  /** Per brick (x fastest) and one more: brick b's entries are [First[b], First[b + 1]). */
  std::vector<std::uint64_t> First;
  std::vector<std::uint16_t> Bucket; ///< per entry
  std::vector<std::uint32_t> Box; ///< per entry: i0, i1, j0, j1, k0, k1 in the brick, 5 bits each
  std::vector<std::uint16_t> VoxelCount; ///< per entry
  /**
   * Per entry, range buckets only (empty in value-bucket mode, where an entry's value is its
   * bucket's): the smallest and largest value, rounded outwards to float.
   */
  std::vector<float> ValueLo;
  std::vector<float> ValueHi;

  std::size_t GetNumberOfEntries() const { return this->Bucket.size(); }
  /** Inclusive extent {i0,i1,j0,j1,k0,k1} of entry e of brick b, in caller coordinates. */
  std::array<int, 6> GetEntryExtent(std::size_t b, std::size_t e) const;
  /** {min, max} value of entry e (a bucket value's own in value-bucket mode). */
  std::array<double, 2> GetEntryValueRange(std::size_t e) const;
  /** Bytes the set holds (for memory accounting). */
  std::size_t GetMemoryBytes() const;
};

/**
 * The brick-cut homo-regions of a volume (see BrickRegionSet): arguments, bucketing, Status
 * and the Progress and Abort callbacks as for ComputeHomoRegions(); LabelOutput and the other
 * per-voxel outputs of @p options are ignored. One pass over the voxels after the range pass,
 * brick by brick, with no label volume and no union-find: working memory besides the result is
 * a table of one entry per bucket (about 48 bytes each).
 *
 * @param brickSize edge of the bricks in voxels, clamped to [2, 32]
 */
VDLSFILTERS_EXPORT BrickRegionSet ComputeBrickRegions(ScalarKind kind, const void* scalars,
  const int dims[3], const int origin[3], int brickSize = 16,
  const HomoRegionOptions& options = HomoRegionOptions());

/**
 * ComputeVisibleBoxes() for brick-cut regions: the entries whose value range @p opacity leaves
 * non-transparent (sampled as ComputeVisibleRegions() samples it) covered by at most
 * @p maxBoxes disjoint boxes, by the same method. NumberOfVisibleRegions counts visible
 * entries.
 */
VDLSFILTERS_EXPORT VisibleBoxSet ComputeVisibleBoxes(const BrickRegionSet& regions,
  const OpacityFunction& opacity, int maxBoxes = 512, int samplesPerBucket = 16);

} // namespace vdls

#endif
