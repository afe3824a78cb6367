// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   vdlsHomoRegionSlabs.h
 * @brief  ComputeHomoRegions() on several threads: z-slabs labelled at once, then merged.
 *
 * The volume is cut into slabs of whole xy-slices. The slabs' finite ranges are found in
 * parallel and reduced, so that every slab buckets its voxels exactly as the whole volume is
 * bucketed; each slab is then labelled by ComputeHomoRegions() on a thread of its own (keeping
 * only its first and last slice of labels), and MergeHomoRegionPieces() joins the regions across
 * the slab faces, the merge vtkPHomoRegionFilter applies across MPI ranks. The result is
 * identical to ComputeHomoRegions() on the whole volume: same regions, same order, same header
 * (the unit test vdlsHomoRegionMergeTest compares every field).
 *
 * Plain C++17 with std::thread: no VTK. The calling thread labels slabs too; it alone calls the
 * options' Progress and Abort callbacks (while it waits for the other threads, about every 20 ms).
 * An exception in a worker (std::bad_alloc) is rethrown in the calling thread.
 *
 * Memory besides ComputeHomoRegions()'s working memory (which is per slab, so about the same in
 * total): 8 bytes per voxel of two xy-slices per slab and, during the merge, 16 bytes per region
 * (a union-find over the slabs' regions while they and the result are both held: at most twice
 * the result's size).
 */

#ifndef vdlsHomoRegionSlabs_h
#define vdlsHomoRegionSlabs_h

#include "vdlsHomoRegions.h" // For HomoRegionSet, HomoRegionOptions

namespace vdls
{

/**
 * The homo-regions of a volume, as ComputeHomoRegions() with the same arguments gives them,
 * computed on @p numberOfThreads threads.
 *
 * @param numberOfThreads threads to use, the calling thread included; 1 or less labels the slabs
 *                        one after the other on the calling thread
 * @param numberOfSlabs   slabs to cut the volume into (at most nz); 0 or less gives one per
 *                        thread. One slab (or a volume too small to be worth splitting: under
 *                        2^16 voxels when numberOfSlabs is 0) is ComputeHomoRegions() itself.
 */
VDLSFILTERS_EXPORT HomoRegionSet ComputeHomoRegionsInSlabs(ScalarKind kind, const void* scalars,
  const int dims[3], const int origin[3], const HomoRegionOptions& options, int numberOfThreads,
  int numberOfSlabs = 0);

} // namespace vdls

#endif
