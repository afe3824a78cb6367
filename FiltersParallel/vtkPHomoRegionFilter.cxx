// SPDX-License-Identifier: BSD-3-Clause
#include "vtkPHomoRegionFilter.h"
#include "vdlsIndexBox.h"

#include "vdlsHomoRegionMerge.h"
#include "vdlsHomoRegions.h"

#include "vtkCellData.h"
#include "vtkCommunicator.h"
#include "vtkDataArray.h"
#include "vtkDataSetAttributes.h"
#include "vtkExtentTranslator.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkMultiProcessController.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkStructuredData.h"
#include "vtkUnsignedCharArray.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <limits>
#include <sstream>
#include <utility>
#include <vector>

vtkStandardNewMacro(vtkPHomoRegionFilter);
vtkCxxSetObjectMacro(vtkPHomoRegionFilter, Controller, vtkMultiProcessController);

namespace
{
using Box = std::array<int, 6>; // inclusive {i0, i1, j0, j1, k0, k1}
constexpr Box EmptyBox = { { 0, -1, 0, -1, 0, -1 } };

/**
 * Which voxels each rank owns, from the ranks' (non-ghost) point extents: every voxel of the
 * whole extent must belong to exactly one owned box. Returns false when the extents fit none
 * of the known layouts.
 */
bool ComputeOwnership(const std::vector<Box>& extents, Box& whole, std::vector<Box>& owned)
{
  whole = EmptyBox;
  bool any = false;
  for (const Box& e : extents)
  {
    if (vdls::IsEmptyBox(e))
    {
      continue;
    }
    for (int a = 0; a < 3; ++a)
    {
      whole[2 * a] = any ? std::min(whole[2 * a], e[2 * a]) : e[2 * a];
      whole[2 * a + 1] = any ? std::max(whole[2 * a + 1], e[2 * a + 1]) : e[2 * a + 1];
    }
    any = true;
  }
  owned.assign(extents.size(), EmptyBox);
  if (!any)
  {
    return true;
  }
  // Pieces split by cells (vtkExtentTranslator, ParaView's partitions) share their boundary
  // point layers: the lower piece owns none of its upper layers that are not the whole
  // extent's, i.e. a piece owns its cells' first points.
  for (size_t r = 0; r < extents.size(); ++r)
  {
    owned[r] = extents[r];
    if (vdls::IsEmptyBox(owned[r]))
    {
      continue;
    }
    for (int a = 0; a < 3; ++a)
    {
      if (owned[r][2 * a + 1] < whole[2 * a + 1])
      {
        --owned[r][2 * a + 1];
      }
    }
  }
  if (vdls::BoxesTile(owned, whole))
  {
    return true;
  }
  // Disjoint point extents (pieces split by points, or ghost-marked duplicates removed).
  owned = extents;
  if (vdls::BoxesTile(owned, whole))
  {
    return true;
  }
  // Every rank holds the whole extent (a request for piece 0 of 1 on all ranks): the first
  // rank that has data does the work.
  owned.assign(extents.size(), EmptyBox);
  for (size_t r = 0; r < extents.size(); ++r)
  {
    if (!vdls::IsEmptyBox(extents[r]) && extents[r] != whole)
    {
      return false;
    }
  }
  for (size_t r = 0; r < extents.size(); ++r)
  {
    if (!vdls::IsEmptyBox(extents[r]))
    {
      owned[r] = whole;
      break;
    }
  }
  return true;
}

// The point extent of the voxels this rank holds and no other does according to vtkGhostType
// (point ghosts first, then cell ghosts), or the whole data extent without ghost arrays.
Box NonGhostExtent(vtkImageData* image)
{
  if (image->GetNumberOfPoints() <= 0)
  {
    return EmptyBox;
  }
  Box extent;
  image->GetExtent(extent.data());
  const char* ghostName = vtkDataSetAttributes::GhostArrayName();
  auto* pointGhosts =
    vtkUnsignedCharArray::SafeDownCast(image->GetPointData()->GetArray(ghostName));
  if (pointGhosts && pointGhosts->GetNumberOfTuples() == image->GetNumberOfPoints())
  {
    Box box = EmptyBox;
    bool any = false;
    const int nx = extent[1] - extent[0] + 1, ny = extent[3] - extent[2] + 1;
    const vtkIdType n = image->GetNumberOfPoints();
    for (vtkIdType p = 0; p < n; ++p)
    {
      if (pointGhosts->GetValue(p) & vtkDataSetAttributes::DUPLICATEPOINT)
      {
        continue;
      }
      const int ijk[3] = { extent[0] + static_cast<int>(p % nx),
        extent[2] + static_cast<int>((p / nx) % ny), extent[4] + static_cast<int>(p / nx / ny) };
      for (int a = 0; a < 3; ++a)
      {
        box[2 * a] = any ? std::min(box[2 * a], ijk[a]) : ijk[a];
        box[2 * a + 1] = any ? std::max(box[2 * a + 1], ijk[a]) : ijk[a];
      }
      any = true;
    }
    return box;
  }
  auto* cellGhosts = vtkUnsignedCharArray::SafeDownCast(image->GetCellData()->GetArray(ghostName));
  if (cellGhosts && cellGhosts->GetNumberOfTuples() == image->GetNumberOfCells())
  {
    Box cells = EmptyBox;
    bool any = false;
    const vtkIdType n = cellGhosts->GetNumberOfTuples();
    for (vtkIdType c = 0; c < n; ++c)
    {
      if (cellGhosts->GetValue(c) & vtkDataSetAttributes::DUPLICATECELL)
      {
        continue;
      }
      int ijk[3];
      vtkStructuredData::ComputeCellStructuredCoordsForExtent(c, extent.data(), ijk);
      for (int a = 0; a < 3; ++a)
      {
        const int v = extent[2 * a] + ijk[a];
        cells[2 * a] = any ? std::min(cells[2 * a], v) : v;
        cells[2 * a + 1] = any ? std::max(cells[2 * a + 1], v) : v;
      }
      any = true;
    }
    if (!any)
    {
      return EmptyBox;
    }
    // A cell's points run from its index to its index + 1 (not along a flat axis).
    for (int a = 0; a < 3; ++a)
    {
      cells[2 * a + 1] = std::min(cells[2 * a + 1] + 1, extent[2 * a + 1]);
    }
    return cells;
  }
  return extent;
}

enum LocalStatus
{
  StatusSuccess = 0,
  StatusAborted = 1,
  StatusInvalid = 2
};

// Per region in the gathered integer buffer: bucket, extent (6), voxel count, first voxel.
constexpr int IntsPerRegion = 9;
}

vtkPHomoRegionFilter::vtkPHomoRegionFilter()
{
  this->SetController(vtkMultiProcessController::GetGlobalController());
}

vtkPHomoRegionFilter::~vtkPHomoRegionFilter()
{
  this->SetController(nullptr);
}

int vtkPHomoRegionFilter::RequestUpdateExtent(
  vtkInformation* request, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  const int processes = this->Controller ? this->Controller->GetNumberOfProcesses() : 1;
  vtkInformation* inInfo = inputVector[0]->GetInformationObject(0);
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  if (processes <= 1 || !inInfo->Has(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()))
  {
    return this->Superclass::RequestUpdateExtent(request, inputVector, outputVector);
  }
  using SDDP = vtkStreamingDemandDrivenPipeline;
  const int piece =
    outInfo->Has(SDDP::UPDATE_PIECE_NUMBER()) ? outInfo->Get(SDDP::UPDATE_PIECE_NUMBER()) : 0;
  const int pieces = outInfo->Has(SDDP::UPDATE_NUMBER_OF_PIECES())
    ? outInfo->Get(SDDP::UPDATE_NUMBER_OF_PIECES())
    : 1;
  int whole[6];
  inInfo->Get(SDDP::WHOLE_EXTENT(), whole);
  int extent[6];
  vtkNew<vtkExtentTranslator> translator;
  if (!translator->PieceToExtentThreadSafe(
        piece, std::max(1, pieces), 0, whole, extent, translator->GetSplitMode(), 0))
  {
    // More pieces than cells: this piece is empty.
    for (int a = 0; a < 3; ++a)
    {
      extent[2 * a] = whole[2 * a];
      extent[2 * a + 1] = whole[2 * a] - 1;
    }
  }
  // The piece's extent and no ghost layers (the neighbour faces are matched in the merge).
  // The extent is already this rank's piece: upstream must not split it again by piece.
  inInfo->Set(SDDP::UPDATE_EXTENT(), extent, 6);
  inInfo->Set(SDDP::UPDATE_PIECE_NUMBER(), 0);
  inInfo->Set(SDDP::UPDATE_NUMBER_OF_PIECES(), 1);
  inInfo->Set(SDDP::UPDATE_NUMBER_OF_GHOST_LEVELS(), 0);
  return 1;
}

std::unique_ptr<vdls::HomoRegionSet> vtkPHomoRegionFilter::ComputeRegions(vtkImageData* input)
{
  vtkMultiProcessController* controller = this->Controller;
  const int processes = controller ? controller->GetNumberOfProcesses() : 1;
  if (processes <= 1)
  {
    return this->Superclass::ComputeRegions(input);
  }
  const int rank = controller->GetLocalProcessId();

  // 1. Check the local piece and exchange {ok, kind, non-ghost extent} with all ranks, so that
  // every rank takes the same decisions (no rank may leave a collective step alone).
  const Box extent = NonGhostExtent(input);
  vtkDataArray* scalars = nullptr;
  vdls::ScalarKind kind = vdls::ScalarKind::UInt8;
  bool ok = true;
  if (!vdls::IsEmptyBox(extent))
  {
    ok = this->CheckRegionInput(input, scalars, kind);
  }
  constexpr int HeaderInts = 9;
  const int header[HeaderInts] = { ok ? 1 : 0, vdls::IsEmptyBox(extent) ? 0 : 1,
    static_cast<int>(kind), extent[0], extent[1], extent[2], extent[3], extent[4], extent[5] };
  std::vector<int> headers(static_cast<size_t>(HeaderInts) * processes);
  controller->AllGather(header, headers.data(), HeaderInts);

  std::vector<Box> extents(processes, EmptyBox);
  int kindRank = -1;
  for (int r = 0; r < processes; ++r)
  {
    const int* h = &headers[static_cast<size_t>(HeaderInts) * r];
    if (!h[0])
    {
      if (ok)
      {
        vtkErrorMacro("Homo-regions: the input of rank " << r << " is invalid.");
      }
      return nullptr;
    }
    if (h[1])
    {
      extents[r] = { { h[3], h[4], h[5], h[6], h[7], h[8] } };
      if (kindRank < 0)
      {
        kindRank = r;
        kind = static_cast<vdls::ScalarKind>(h[2]);
      }
      else if (h[2] != headers[static_cast<size_t>(HeaderInts) * kindRank + 2])
      {
        vtkErrorMacro("Homo-regions: ranks " << kindRank << " and " << r
                                             << " hold scalars of different types.");
        return nullptr;
      }
    }
  }
  if (kindRank < 0)
  {
    if (rank == 0)
    {
      vtkErrorMacro("Input image is empty.");
    }
    return nullptr;
  }

  // 2. Who owns which voxels.
  Box whole;
  std::vector<Box> ownedBoxes;
  if (!ComputeOwnership(extents, whole, ownedBoxes))
  {
    if (rank == 0)
    {
      std::ostringstream msg;
      for (int r = 0; r < processes; ++r)
      {
        msg << " [" << extents[r][0] << "," << extents[r][1] << "," << extents[r][2] << ","
            << extents[r][3] << "," << extents[r][4] << "," << extents[r][5] << "]";
      }
      vtkErrorMacro("Homo-regions: the pieces' extents do not tile the whole extent:" << msg.str());
    }
    return nullptr;
  }
  const Box owned = ownedBoxes[rank];

  // The owned voxels as one contiguous x-fastest volume: the piece's own memory when the box
  // spans whole rows and slices of it, else a copy.
  const size_t valueSize = vdls::ScalarKindSize(kind);
  const long long ownedVoxels = vdls::BoxVoxels(owned);
  const void* ownedData = nullptr;
  std::vector<unsigned char> ownedCopy;
  int ownedDims[3] = { 0, 0, 0 };
  if (ownedVoxels > 0)
  {
    int inExtent[6];
    input->GetExtent(inExtent);
    const size_t nx = static_cast<size_t>(inExtent[1] - inExtent[0] + 1);
    const size_t ny = static_cast<size_t>(inExtent[3] - inExtent[2] + 1);
    for (int a = 0; a < 3; ++a)
    {
      ownedDims[a] = owned[2 * a + 1] - owned[2 * a] + 1;
    }
    const auto* base = static_cast<const unsigned char*>(scalars->GetVoidPointer(0));
    if (owned[0] == inExtent[0] && owned[1] == inExtent[1] && owned[2] == inExtent[2] &&
      owned[3] == inExtent[3])
    {
      ownedData = base + valueSize * nx * ny * static_cast<size_t>(owned[4] - inExtent[4]);
    }
    else
    {
      const size_t row = valueSize * static_cast<size_t>(ownedDims[0]);
      ownedCopy.resize(row * static_cast<size_t>(ownedDims[1]) * ownedDims[2]);
      unsigned char* dst = ownedCopy.data();
      for (int k = owned[4]; k <= owned[5]; ++k)
      {
        for (int j = owned[2]; j <= owned[3]; ++j, dst += row)
        {
          const size_t src = (static_cast<size_t>(k - inExtent[4]) * ny + (j - inExtent[2])) * nx +
            (owned[0] - inExtent[0]);
          std::memcpy(dst, base + valueSize * src, row);
        }
      }
      ownedData = ownedCopy.data();
    }
  }

  // 3. Global bucketing: the finite range of all owned voxels.
  std::array<double, 2> localRange = { { std::numeric_limits<double>::infinity(),
    -std::numeric_limits<double>::infinity() } };
  if (ownedVoxels > 0)
  {
    vdls::ComputeFiniteRange(kind, ownedData, static_cast<size_t>(ownedVoxels), localRange);
  }
  double globalRange[2];
  controller->AllReduce(&localRange[0], &globalRange[0], 1, vtkCommunicator::MIN_OP);
  controller->AllReduce(&localRange[1], &globalRange[1], 1, vtkCommunicator::MAX_OP);
  const bool anyFinite = globalRange[0] <= globalRange[1];
  if (!anyFinite)
  {
    globalRange[0] = globalRange[1] = 0.0; // the serial filter's DataRange without finite voxels
  }

  vdls::HomoRegionOptions options = this->GetRegionOptions();
  options.ForceRangeBuckets = this->UseBucketRange;
  if (!this->UseBucketRange)
  {
    options.UseBucketRange = true;
    options.BucketRange = { { globalRange[0], globalRange[1] } };
  }

  // 4. Label the owned box.
  std::vector<std::int32_t> labels(static_cast<size_t>(ownedVoxels));
  const int ownedOrigin[3] = { owned[0], owned[2], owned[4] };
  vdls::HomoRegionPiece piece; // this rank's piece of the merge
  piece.Box = owned;
  vdls::HomoRegionSet& local = piece.Regions;
  if (ownedVoxels > 0)
  {
    options.LabelOutput = labels.data();
    local = vdls::ComputeHomoRegions(kind, ownedData, ownedDims, ownedOrigin, options);
    options.LabelOutput = nullptr;
  }
  else
  {
    const int none[3] = { 0, 0, 0 };
    local = vdls::ComputeHomoRegions(kind, nullptr, none, ownedOrigin, options);
  }
  std::vector<unsigned char>().swap(ownedCopy);
  const long long regions = local.Status == vdls::HomoRegionStatus::Success
    ? static_cast<long long>(local.GetNumberOfRegions())
    : 0;

  // The bucketing header every rank's result shares (the core's, on no voxels).
  auto makeHeader = [&]()
  {
    const int none[3] = { 0, 0, 0 };
    const int origin[3] = { whole[0], whole[2], whole[4] };
    auto set = std::make_unique<vdls::HomoRegionSet>(
      vdls::ComputeHomoRegions(kind, nullptr, none, origin, options));
    set->VolumeExtent = whole;
    set->DataRange = { { globalRange[0], globalRange[1] } };
    return set;
  };

  // 5. The first voxel of each region in the whole extent and the labels of the faces that
  // touch other pieces.
  if (regions > 0)
  {
    vdls::MakeHomoRegionPiece(piece, whole, labels.data());
  }
  const std::vector<std::int64_t>& first = piece.FirstVoxel;
  std::vector<std::int32_t>& faces = piece.FaceLabels;
  const long long faceLabels = static_cast<long long>(faces.size());
  std::vector<std::int32_t>().swap(labels);

  // 6. Status and sizes to everyone; a failure anywhere fails (or aborts) every rank.
  const int status = local.Status == vdls::HomoRegionStatus::Success ? StatusSuccess
    : local.Status == vdls::HomoRegionStatus::Aborted                ? StatusAborted
                                                                     : StatusInvalid;
  constexpr int Counts = 5;
  const long long count[Counts] = { status, regions, faceLabels, local.NumberOfFiniteVoxels,
    local.NumberOfNonFiniteVoxels };
  std::vector<long long> counts(static_cast<size_t>(Counts) * processes);
  controller->AllGather(count, counts.data(), Counts);
  int worst = StatusSuccess;
  for (int r = 0; r < processes; ++r)
  {
    worst = std::max(worst, static_cast<int>(counts[static_cast<size_t>(Counts) * r]));
  }
  if (worst != StatusSuccess)
  {
    auto failed = std::make_unique<vdls::HomoRegionSet>();
    if (worst == StatusAborted)
    {
      failed->Status = vdls::HomoRegionStatus::Aborted;
    }
    else
    {
      failed->Status = vdls::HomoRegionStatus::InvalidInput;
      failed->ErrorMessage =
        status == StatusInvalid ? local.ErrorMessage : "failed on another rank";
    }
    return failed;
  }

  // 7. Everything to rank 0.
  std::vector<long long> ints(static_cast<size_t>(IntsPerRegion * regions) + 1);
  std::vector<double> ranges(static_cast<size_t>(2 * regions) + 1);
  for (long long r = 0; r < regions; ++r)
  {
    long long* p = &ints[static_cast<size_t>(IntsPerRegion * r)];
    p[0] = local.Bucket[r];
    for (int e = 0; e < 6; ++e)
    {
      p[1 + e] = local.Extent[r][e];
    }
    p[7] = local.VoxelCount[r];
    p[8] = first[r];
    ranges[2 * r] = local.ValueRange[r][0];
    ranges[2 * r + 1] = local.ValueRange[r][1];
  }
  faces.push_back(0); // never empty buffers
  std::vector<vtkIdType> intLengths(processes), intOffsets(processes), rangeLengths(processes),
    rangeOffsets(processes), faceLengths(processes), faceOffsets(processes);
  long long totalRegions = 0, totalFaces = 0, finite = 0, nonFinite = 0;
  std::vector<long long> regionOffset(processes);
  for (int r = 0; r < processes; ++r)
  {
    const long long* c = &counts[static_cast<size_t>(Counts) * r];
    regionOffset[r] = totalRegions;
    intLengths[r] = IntsPerRegion * c[1];
    intOffsets[r] = IntsPerRegion * totalRegions;
    rangeLengths[r] = 2 * c[1];
    rangeOffsets[r] = 2 * totalRegions;
    faceLengths[r] = c[2];
    faceOffsets[r] = totalFaces;
    totalRegions += c[1];
    totalFaces += c[2];
    finite += c[3];
    nonFinite += c[4];
  }
  const bool root = rank == 0;
  std::vector<long long> allInts(root ? static_cast<size_t>(IntsPerRegion * totalRegions) + 1 : 1);
  std::vector<double> allRanges(root ? static_cast<size_t>(2 * totalRegions) + 1 : 1);
  std::vector<int> allFaces(root ? static_cast<size_t>(totalFaces) + 1 : 1);
  controller->GatherV(
    ints.data(), allInts.data(), IntsPerRegion * regions, intLengths.data(), intOffsets.data(), 0);
  controller->GatherV(
    ranges.data(), allRanges.data(), 2 * regions, rangeLengths.data(), rangeOffsets.data(), 0);
  controller->GatherV(
    faces.data(), allFaces.data(), faceLabels, faceLengths.data(), faceOffsets.data(), 0);

  std::unique_ptr<vdls::HomoRegionSet> result = makeHeader();
  result->NumberOfFiniteVoxels = finite;
  result->NumberOfNonFiniteVoxels = nonFinite;
  if (!root)
  {
    return result; // regions are output on rank 0 only
  }

  // 8. Rank 0: the pieces' regions merged across their faces (vdls::MergeHomoRegionPieces, the
  // merge the threaded pass of vtkHomoRegionFilter uses across its slabs).
  std::vector<vdls::HomoRegionPiece> pieces(processes);
  for (int r = 0; r < processes; ++r)
  {
    vdls::HomoRegionPiece& q = pieces[r];
    q.Box = ownedBoxes[r];
    const long long n = counts[static_cast<size_t>(Counts) * r + 1];
    vdls::HomoRegionSet& set = q.Regions;
    set.Bucket.resize(static_cast<size_t>(n));
    set.Extent.resize(static_cast<size_t>(n));
    set.VoxelCount.resize(static_cast<size_t>(n));
    set.ValueRange.resize(static_cast<size_t>(n));
    q.FirstVoxel.resize(static_cast<size_t>(n));
    for (long long l = 0; l < n; ++l)
    {
      const long long* v = &allInts[static_cast<size_t>(IntsPerRegion * (regionOffset[r] + l))];
      const double* range = &allRanges[static_cast<size_t>(2 * (regionOffset[r] + l))];
      set.Bucket[l] = static_cast<int>(v[0]);
      for (int e = 0; e < 6; ++e)
      {
        set.Extent[l][e] = static_cast<int>(v[1 + e]);
      }
      set.VoxelCount[l] = v[7];
      q.FirstVoxel[l] = v[8];
      set.ValueRange[l] = { { range[0], range[1] } };
    }
    const int* face = allFaces.data() + faceOffsets[r];
    q.FaceLabels.assign(face, face + faceLengths[r]);
  }
  std::vector<long long>().swap(allInts);
  std::vector<double>().swap(allRanges);
  std::vector<int>().swap(allFaces);
  *result = vdls::MergeHomoRegionPieces(std::move(pieces), std::move(*result));
  return result;
}

void vtkPHomoRegionFilter::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Controller: " << this->Controller << "\n";
}
