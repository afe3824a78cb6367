// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   vdlsHomoRegionMerge.h
 * @brief  Joins the homo-regions of the pieces of a volume into the regions of the whole.
 *
 * A volume split into boxes that tile its extent can be labelled piece by piece (on threads, as
 * vdlsHomoRegionSlabs.h does, or on MPI ranks, as vtkPHomoRegionFilter does) with one bucketing
 * shared by all pieces. Two regions of adjacent pieces then belong to one region of the whole
 * exactly when two face-adjacent voxels across the pieces' common face carry their labels and
 * fall into the same bucket. MergeHomoRegionPieces() unites them (a union-find over all pieces'
 * regions), merges their statistics (extent: union of the boxes; voxel count: sum; value range:
 * union) and numbers the merged regions by their first voxel in the whole volume's x-fastest scan
 * order. The result is what ComputeHomoRegions() gives for the whole volume: the same regions in
 * the same order, with the same statistics (the unit test vdlsHomoRegionMergeTest checks it).
 *
 * What a piece must provide (HomoRegionPiece): its box, its regions, the first voxel of each
 * region as an index into the whole extent, and the region labels of the voxels on each face of
 * its box that is not on the whole extent's boundary (HomoRegionFaceLayout()).
 * MakeHomoRegionPiece() fills the last two from a piece's label volume.
 *
 * Plain C++17: no VTK, no MPI, no threads, no global state.
 */

#ifndef vdlsHomoRegionMerge_h
#define vdlsHomoRegionMerge_h

#include "vdlsHomoRegions.h" // For HomoRegionSet

#include <array>   // For boxes
#include <cstdint> // For label and index types
#include <vector>  // For the pieces

namespace vdls
{

/** One labelled piece of a volume. Boxes are inclusive {i0, i1, j0, j1, k0, k1}. */
struct HomoRegionPiece
{
  /** The voxels this piece holds, in the whole volume's index coordinates. */
  std::array<int, 6> Box{ { 0, -1, 0, -1, 0, -1 } };

  /**
   * The piece's regions: ComputeHomoRegions() of the box (extents in the whole volume's index
   * coordinates, so with the box's start as the origin), bucketed as every other piece. Only the
   * four per-region vectors are read.
   */
  HomoRegionSet Regions;

  /** Per region, its first voxel in scan order as an x-fastest index into the whole extent. */
  std::vector<std::int64_t> FirstVoxel;

  /**
   * Region label (an index into Regions, -1 for a non-finite voxel) of every voxel on the box's
   * internal faces, in the order of HomoRegionFaceLayout(). May be empty when the piece has no
   * region.
   */
  std::vector<std::int32_t> FaceLabels;
};

/**
 * Layout of a piece's face labels: the six faces of @p box in the order (low x, high x, low y,
 * high y, low z, high z); a face on the boundary of @p whole holds no labels. Face f normal to
 * axis a spans the two other axes b < c, b varying fastest (for the z faces: an xy-slice of the
 * box, x fastest). Fills the offset and the number of labels of each face and returns the total.
 */
VDLSFILTERS_EXPORT std::int64_t HomoRegionFaceLayout(const std::array<int, 6>& box,
  const std::array<int, 6>& whole, std::int64_t offset[6], std::int64_t size[6]);

/**
 * Fills FirstVoxel and FaceLabels of @p piece from @p labels, the label volume of its box (its
 * LabelOutput of ComputeHomoRegions(): x fastest over the box, -1 for non-finite voxels).
 * Box and Regions must be set.
 */
VDLSFILTERS_EXPORT void MakeHomoRegionPiece(
  HomoRegionPiece& piece, const std::array<int, 6>& whole, const std::int32_t* labels);

/**
 * The regions of the whole volume from its pieces.
 *
 * @param pieces     boxes that tile header.VolumeExtent (pairwise disjoint, covering it), in any
 *                   order, with their regions; consumed (their vectors are freed as they are read)
 * @param header     the result's header: Kind, VolumeExtent (the whole extent), the bucketing
 *                   shared by the pieces, DataRange and the voxel counts of the whole volume; its
 *                   region vectors are replaced
 * @param mergedIds  optional: receives, for the regions of all pieces concatenated in piece order,
 *                   the index of the merged region each belongs to (to relabel label volumes)
 * @return header with the merged regions; Status InvalidInput (with ErrorMessage) and no regions
 *         when the pieces do not tile the extent or their vectors do not match their boxes.
 *
 * Cost: linear in the number of regions and of face labels (union-find with path halving),
 * O(pieces^2) to find the touching faces, and a sort by first voxel only where the pieces' order
 * does not already give it (z-slabs in increasing z need none).
 */
VDLSFILTERS_EXPORT HomoRegionSet MergeHomoRegionPieces(std::vector<HomoRegionPiece> pieces,
  HomoRegionSet header, std::vector<std::int64_t>* mergedIds = nullptr);

} // namespace vdls

#endif
