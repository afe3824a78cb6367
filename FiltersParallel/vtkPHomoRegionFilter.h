// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkPHomoRegionFilter
 * @brief   vtkHomoRegionFilter for image data partitioned over the ranks of a
 *          vtkMultiProcessController: the merged result lists exactly the serial regions.
 *
 * With a controller of more than one process, each rank asks its upstream for its piece only
 * (the extent vtkExtentTranslator gives for the requested UPDATE_PIECE_NUMBER of
 * UPDATE_NUMBER_OF_PIECES, no ghost levels) instead of the whole extent, and then:
 *
 * 1. The ranks exchange their extents (an all-gather of 6 ints) and decide which voxels each
 *    one owns, so that every voxel of the whole extent is counted once: image pieces split by
 *    cells share their boundary point layers, so a piece owns its extent less the upper layer
 *    of each axis that does not end at the whole extent. Point or cell ghost arrays
 *    (vtkGhostType) are honoured first. Pieces with disjoint point extents, and ranks that all
 *    hold the whole extent (then rank 0 alone does the work), are recognised too; extents that
 *    tile the whole extent in no such way are an error on all ranks.
 * 2. Bucketing is global: the finite scalar range of the owned voxels is reduced over all
 *    ranks (min/max all-reduce) and used as the explicit bucket range of every piece, so that
 *    a voxel gets the bucket it gets in the serial filter (8-bit data keeps its value buckets
 *    unless UseBucketRange is on; UseBucketRange's range is used as given).
 * 3. Each rank labels its owned box (vdls::ComputeHomoRegions with a label volume) and sends
 *    to rank 0 its regions (bucket, extent, voxel count, value range, first voxel in
 *    x-fastest order of the whole extent) and the region labels of the faces of its box that
 *    touch other pieces.
 * 4. Rank 0 merges the pieces with vdls::MergeHomoRegionPieces() (Filters/vdlsHomoRegionMerge.h,
 *    the merge vtkHomoRegionFilter's threaded pass applies to its slabs): a union-find over all
 *    ranks' regions unites the regions of every pair of face-adjacent voxels of equal bucket
 *    across two pieces, merges their extents (union), voxel counts (sum) and value ranges
 *    (union), and numbers the merged regions by their first voxel, which is the serial
 *    filter's order.
 *
 * The output of rank 0 is therefore the serial output (same regions, same order, same field
 * data and geometry); the other ranks output empty field data arrays and no geometry, and
 * their GetRegionSet() and ComputeVisibleBoxes() see no regions.
 *
 * Scaling with the number of ranks P: each rank labels only its piece (linear in its voxels)
 * and holds a 4-byte label per owned voxel during the update. Rank 0 receives every region
 * (88 bytes each) and every internal face label (4 bytes per voxel of piece surface), and its
 * merge is linear in those (union-find with path halving) plus an O(P^2) test of which piece
 * boxes touch. The regions must all reach rank 0 anyway because it outputs them; the face
 * traffic grows with the total surface of the pieces, about P^(1/3) times the surface of the
 * volume for block splits. For many ranks, the gather to rank 0 could be replaced by a binary
 * tree of pairwise merges of adjacent pieces that drop the faces that became interior at each
 * level (log P rounds), and the box-contact test by a sort along each axis; neither is needed
 * at the rank counts ParaView runs this on. Counts per message are limited to 2^31 - 1
 * elements (MPI).
 *
 * With one process (or no controller) it is exactly vtkHomoRegionFilter, whole extent
 * included.
 */
#ifndef vtkPHomoRegionFilter_h
#define vtkPHomoRegionFilter_h

#include "VDLSFiltersParallelModule.h" // For export macro
#include "vtkHomoRegionFilter.h"

class vtkMultiProcessController;

class VDLSFILTERSPARALLEL_EXPORT vtkPHomoRegionFilter : public vtkHomoRegionFilter
{
public:
  static vtkPHomoRegionFilter* New();
  vtkTypeMacro(vtkPHomoRegionFilter, vtkHomoRegionFilter);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /**
   * The controller whose ranks hold the pieces (default: the global controller). All of its
   * ranks must update the filter together.
   */
  virtual void SetController(vtkMultiProcessController*);
  vtkGetObjectMacro(Controller, vtkMultiProcessController);
  ///@}

protected:
  vtkPHomoRegionFilter();
  ~vtkPHomoRegionFilter() override;

  int RequestUpdateExtent(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

#if !defined(__VTK_WRAP__)
  std::unique_ptr<vdls::HomoRegionSet> ComputeRegions(vtkImageData* input) override;
#endif

  vtkMultiProcessController* Controller = nullptr;

private:
  vtkPHomoRegionFilter(const vtkPHomoRegionFilter&) = delete;
  void operator=(const vtkPHomoRegionFilter&) = delete;
};

#endif
