// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   vdlsHomoRegionMerge.cxx
 * @brief  Implementation of the piece merge (see vdlsHomoRegionMerge.h).
 *
 * Outline of MergeHomoRegionPieces():
 *  1. check that the boxes tile the whole extent and that every piece's vectors fit its box;
 *  2. union-find over the regions of all pieces, numbered piece after piece (global index g):
 *     for every high face of a piece and every piece whose low face lies against it, unite the
 *     regions of each pair of facing voxels of equal bucket. Union links the larger root below
 *     the smaller, so every parent index is <= its child's and a root is its set's first g;
 *  3. one sweep in g order gives each set the next id at its root (parents precede children, so
 *     a child's parent already holds the final id) and accumulates the merged statistics;
 *  4. the merged regions are in the order of their roots' g; where that is not the order of
 *     their first voxels (pieces not in scan order), they are sorted by it.
 */

#include "vdlsHomoRegionMerge.h"
#include "vdlsIndexBox.h"

#include <algorithm>
#include <limits>
#include <numeric>
#include <string>
#include <utility>

namespace vdls
{
namespace
{
using Box = std::array<int, 6>;

// The two axes spanning a face normal to axis a, the first varying fastest.
void FaceAxes(int a, int& b, int& c)
{
  b = a == 0 ? 1 : 0;
  c = a == 2 ? 1 : 2;
}

HomoRegionSet Invalid(HomoRegionSet header, const std::string& message)
{
  header.Status = HomoRegionStatus::InvalidInput;
  header.ErrorMessage = message;
  header.Bucket.clear();
  header.Extent.clear();
  header.VoxelCount.clear();
  header.ValueRange.clear();
  return header;
}

/** Union-find with path halving; the smaller index becomes the root. */
class UnionFind
{
public:
  explicit UnionFind(std::int64_t n)
    : Parent(static_cast<std::size_t>(n))
  {
    std::iota(this->Parent.begin(), this->Parent.end(), std::int64_t(0));
  }

  std::int64_t Find(std::int64_t x)
  {
    std::int64_t* parent = this->Parent.data();
    while (parent[x] != x)
    {
      parent[x] = parent[parent[x]];
      x = parent[x];
    }
    return x;
  }

  void Unite(std::int64_t x, std::int64_t y)
  {
    x = this->Find(x);
    y = this->Find(y);
    if (x != y)
    {
      this->Parent[std::max(x, y)] = std::min(x, y);
    }
  }

  std::vector<std::int64_t> Parent;
};

/** Checks the pieces against the whole extent; an empty string when they fit. */
std::string CheckPieces(const std::vector<HomoRegionPiece>& pieces, const Box& whole)
{
  std::int64_t covered = 0;
  for (std::size_t p = 0; p < pieces.size(); ++p)
  {
    const HomoRegionPiece& piece = pieces[p];
    const std::string name = "piece " + std::to_string(p);
    const HomoRegionSet& r = piece.Regions;
    const std::size_t n = r.Bucket.size();
    if (r.Extent.size() != n || r.VoxelCount.size() != n || r.ValueRange.size() != n ||
      piece.FirstVoxel.size() != n)
    {
      return name + ": its region vectors differ in length";
    }
    if (vdls::IsEmptyBox(piece.Box))
    {
      if (n > 0)
      {
        return name + ": regions in an empty box";
      }
      continue;
    }
    if (!vdls::BoxInside(piece.Box, whole))
    {
      return name + ": its box is not inside the whole extent";
    }
    std::int64_t offset[6];
    std::int64_t size[6];
    const std::int64_t faces = HomoRegionFaceLayout(piece.Box, whole, offset, size);
    if (static_cast<std::int64_t>(piece.FaceLabels.size()) != faces &&
      !(n == 0 && piece.FaceLabels.empty()))
    {
      return name + ": " + std::to_string(piece.FaceLabels.size()) + " face labels, " +
        std::to_string(faces) + " expected";
    }
    covered += vdls::BoxVoxels(piece.Box);
  }
  if (covered != vdls::BoxVoxels(whole))
  {
    return "the pieces hold " + std::to_string(covered) + " voxels, the whole extent " +
      std::to_string(vdls::BoxVoxels(whole));
  }
  for (std::size_t p = 0; p < pieces.size(); ++p)
  {
    for (std::size_t q = p + 1; q < pieces.size(); ++q)
    {
      if (!vdls::IsEmptyBox(pieces[p].Box) && !vdls::IsEmptyBox(pieces[q].Box) &&
        vdls::BoxesOverlap(pieces[p].Box, pieces[q].Box))
      {
        return "pieces " + std::to_string(p) + " and " + std::to_string(q) + " overlap";
      }
    }
  }
  return std::string();
}
} // anonymous namespace

//------------------------------------------------------------------------------
std::int64_t HomoRegionFaceLayout(const std::array<int, 6>& box, const std::array<int, 6>& whole,
  std::int64_t offset[6], std::int64_t size[6])
{
  std::int64_t total = 0;
  for (int f = 0; f < 6; ++f)
  {
    const int a = f / 2;
    int b;
    int c;
    FaceAxes(a, b, c);
    const bool internal =
      f % 2 == 0 ? box[2 * a] > whole[2 * a] : box[2 * a + 1] < whole[2 * a + 1];
    offset[f] = total;
    size[f] = vdls::IsEmptyBox(box) || !internal
      ? 0
      : static_cast<std::int64_t>(box[2 * b + 1] - box[2 * b] + 1) *
        (box[2 * c + 1] - box[2 * c] + 1);
    total += size[f];
  }
  return total;
}

//------------------------------------------------------------------------------
void MakeHomoRegionPiece(
  HomoRegionPiece& piece, const std::array<int, 6>& whole, const std::int32_t* labels)
{
  const Box& box = piece.Box;
  const std::size_t regions = piece.Regions.GetNumberOfRegions();
  piece.FirstVoxel.assign(regions, -1);
  piece.FaceLabels.clear();
  if (vdls::IsEmptyBox(box) || regions == 0)
  {
    return;
  }
  const int dims[3] = { box[1] - box[0] + 1, box[3] - box[2] + 1, box[5] - box[4] + 1 };
  const std::int64_t wholeNx = whole[1] - whole[0] + 1;
  const std::int64_t wholeNy = whole[3] - whole[2] + 1;
  std::size_t v = 0;
  std::size_t found = 0;
  for (int k = 0; k < dims[2] && found < regions; ++k)
  {
    for (int j = 0; j < dims[1] && found < regions; ++j)
    {
      const std::int64_t row = (box[0] - whole[0]) +
        wholeNx * ((box[2] + j - whole[2]) + wholeNy * (box[4] + k - whole[4]));
      v = (static_cast<std::size_t>(k) * dims[1] + j) * dims[0];
      for (int i = 0; i < dims[0]; ++i, ++v)
      {
        const std::int32_t l = labels[v];
        if (l >= 0 && piece.FirstVoxel[l] < 0)
        {
          piece.FirstVoxel[l] = row + i;
          ++found;
        }
      }
    }
  }
  std::int64_t offset[6];
  std::int64_t size[6];
  piece.FaceLabels.resize(static_cast<std::size_t>(HomoRegionFaceLayout(box, whole, offset, size)));
  for (int f = 0; f < 6; ++f)
  {
    if (size[f] == 0)
    {
      continue;
    }
    const int a = f / 2;
    int b;
    int c;
    FaceAxes(a, b, c);
    int ijk[3];
    ijk[a] = f % 2 == 0 ? 0 : dims[a] - 1;
    std::int32_t* out = piece.FaceLabels.data() + offset[f];
    for (ijk[c] = 0; ijk[c] < dims[c]; ++ijk[c])
    {
      for (ijk[b] = 0; ijk[b] < dims[b]; ++ijk[b])
      {
        *out++ = labels[static_cast<std::size_t>(ijk[0]) +
          static_cast<std::size_t>(dims[0]) *
            (static_cast<std::size_t>(ijk[1]) + static_cast<std::size_t>(dims[1]) * ijk[2])];
      }
    }
  }
}

//------------------------------------------------------------------------------
HomoRegionSet MergeHomoRegionPieces(
  std::vector<HomoRegionPiece> pieces, HomoRegionSet header, std::vector<std::int64_t>* mergedIds)
{
  header.Status = HomoRegionStatus::Success;
  header.ErrorMessage.clear();
  const Box whole = header.VolumeExtent;
  const std::string problem = CheckPieces(pieces, whole);
  if (!problem.empty())
  {
    return Invalid(std::move(header), "cannot merge the pieces: " + problem);
  }
  const std::size_t count = pieces.size();
  std::vector<std::int64_t> first(count + 1, 0); // global index of each piece's region 0
  for (std::size_t p = 0; p < count; ++p)
  {
    first[p + 1] = first[p] + static_cast<std::int64_t>(pieces[p].Regions.GetNumberOfRegions());
  }
  const std::int64_t total = first[count];

  // 2. Unite across the faces where two pieces touch.
  UnionFind sets(total);
  for (std::size_t pa = 0; pa < count; ++pa)
  {
    const HomoRegionPiece& A = pieces[pa];
    if (A.FaceLabels.empty())
    {
      continue;
    }
    std::int64_t offA[6];
    std::int64_t sizeA[6];
    HomoRegionFaceLayout(A.Box, whole, offA, sizeA);
    const std::int32_t nA = static_cast<std::int32_t>(A.Regions.GetNumberOfRegions());
    for (int a = 0; a < 3; ++a)
    {
      if (sizeA[2 * a + 1] == 0)
      {
        continue; // the high face along a is on the whole extent's boundary
      }
      int b;
      int c;
      FaceAxes(a, b, c);
      const std::int32_t* faceA = A.FaceLabels.data() + offA[2 * a + 1];
      const std::size_t nbA = static_cast<std::size_t>(A.Box[2 * b + 1] - A.Box[2 * b] + 1);
      for (std::size_t pb = 0; pb < count; ++pb)
      {
        const HomoRegionPiece& B = pieces[pb];
        if (pb == pa || B.FaceLabels.empty() || B.Box[2 * a] != A.Box[2 * a + 1] + 1)
        {
          continue;
        }
        const int lb = std::max(A.Box[2 * b], B.Box[2 * b]);
        const int hb = std::min(A.Box[2 * b + 1], B.Box[2 * b + 1]);
        const int lc = std::max(A.Box[2 * c], B.Box[2 * c]);
        const int hc = std::min(A.Box[2 * c + 1], B.Box[2 * c + 1]);
        if (lb > hb || lc > hc)
        {
          continue;
        }
        std::int64_t offB[6];
        std::int64_t sizeB[6];
        HomoRegionFaceLayout(B.Box, whole, offB, sizeB);
        const std::int32_t* faceB = B.FaceLabels.data() + offB[2 * a];
        const std::size_t nbB = static_cast<std::size_t>(B.Box[2 * b + 1] - B.Box[2 * b] + 1);
        const std::int32_t nB = static_cast<std::int32_t>(B.Regions.GetNumberOfRegions());
        const int* bucketA = A.Regions.Bucket.data();
        const int* bucketB = B.Regions.Bucket.data();
        for (int v = lc; v <= hc; ++v)
        {
          const std::int32_t* rowA = faceA + static_cast<std::size_t>(v - A.Box[2 * c]) * nbA;
          const std::int32_t* rowB = faceB + static_cast<std::size_t>(v - B.Box[2 * c]) * nbB;
          std::int32_t lastA = -1;
          std::int32_t lastB = -1;
          for (int u = lb; u <= hb; ++u)
          {
            const std::int32_t la = rowA[u - A.Box[2 * b]];
            const std::int32_t lbl = rowB[u - B.Box[2 * b]];
            if (la < 0 || lbl < 0 || (la == lastA && lbl == lastB))
            {
              continue; // non-finite, or the pair just united (runs along a row)
            }
            if (la >= nA || lbl >= nB)
            {
              return Invalid(
                std::move(header), "cannot merge the pieces: a face label is not a region");
            }
            lastA = la;
            lastB = lbl;
            if (bucketA[la] == bucketB[lbl])
            {
              sets.Unite(first[pa] + la, first[pb] + lbl);
            }
          }
        }
      }
    }
  }
  for (HomoRegionPiece& piece : pieces)
  {
    std::vector<std::int32_t>().swap(piece.FaceLabels);
  }

  // 3. Number the sets at their roots and merge their statistics, piece after piece.
  std::int64_t* parent = sets.Parent.data();
  std::int64_t roots = 0;
  for (std::int64_t g = 0; g < total; ++g)
  {
    roots += parent[g] == g;
  }
  header.Bucket.clear();
  header.Extent.clear();
  header.VoxelCount.clear();
  header.ValueRange.clear();
  header.Bucket.reserve(static_cast<std::size_t>(roots));
  header.Extent.reserve(static_cast<std::size_t>(roots));
  header.VoxelCount.reserve(static_cast<std::size_t>(roots));
  header.ValueRange.reserve(static_cast<std::size_t>(roots));
  std::vector<std::int64_t> firstVoxel;
  firstVoxel.reserve(static_cast<std::size_t>(roots));
  std::int64_t next = 0;
  for (std::size_t p = 0; p < count; ++p)
  {
    HomoRegionPiece& piece = pieces[p];
    const HomoRegionSet& r = piece.Regions;
    const std::int64_t n = first[p + 1] - first[p];
    std::int64_t* own = parent + first[p];
    for (std::int64_t l = 0; l < n; ++l)
    {
      if (own[l] == first[p] + l)
      {
        // A run of roots (most regions touch no other piece) is copied in one go.
        std::int64_t end = l;
        for (; end < n && own[end] == first[p] + end; ++end)
        {
          own[end] = next++;
        }
        header.Bucket.insert(header.Bucket.end(), r.Bucket.begin() + l, r.Bucket.begin() + end);
        header.Extent.insert(header.Extent.end(), r.Extent.begin() + l, r.Extent.begin() + end);
        header.VoxelCount.insert(
          header.VoxelCount.end(), r.VoxelCount.begin() + l, r.VoxelCount.begin() + end);
        header.ValueRange.insert(
          header.ValueRange.end(), r.ValueRange.begin() + l, r.ValueRange.begin() + end);
        firstVoxel.insert(
          firstVoxel.end(), piece.FirstVoxel.begin() + l, piece.FirstVoxel.begin() + end);
        l = end - 1;
        continue;
      }
      const std::int64_t g = first[p] + l;
      const std::int64_t id = parent[parent[g]]; // the parent precedes g: it holds its id
      parent[g] = id;
      std::array<int, 6>& e = header.Extent[id];
      const std::array<int, 6>& s = r.Extent[l];
      for (int a = 0; a < 3; ++a)
      {
        e[2 * a] = std::min(e[2 * a], s[2 * a]);
        e[2 * a + 1] = std::max(e[2 * a + 1], s[2 * a + 1]);
      }
      header.VoxelCount[id] += r.VoxelCount[l];
      std::array<double, 2>& range = header.ValueRange[id];
      range[0] = std::min(range[0], r.ValueRange[l][0]);
      range[1] = std::max(range[1], r.ValueRange[l][1]);
      firstVoxel[id] = std::min(firstVoxel[id], piece.FirstVoxel[l]);
    }
    piece = HomoRegionPiece(); // free its vectors
  }

  // 4. The order of the first voxels, where the pieces' order did not give it.
  if (!std::is_sorted(firstVoxel.begin(), firstVoxel.end()))
  {
    std::vector<std::int64_t> order(static_cast<std::size_t>(roots));
    std::iota(order.begin(), order.end(), std::int64_t(0));
    std::sort(order.begin(), order.end(),
      [&firstVoxel](std::int64_t x, std::int64_t y) { return firstVoxel[x] < firstVoxel[y]; });
    auto permute = [&order](auto& values)
    {
      std::remove_reference_t<decltype(values)> sorted;
      sorted.reserve(values.size());
      for (const std::int64_t o : order)
      {
        sorted.push_back(values[o]);
      }
      values.swap(sorted);
    };
    permute(header.Bucket);
    permute(header.Extent);
    permute(header.VoxelCount);
    permute(header.ValueRange);
    if (mergedIds)
    {
      std::vector<std::int64_t> rank(static_cast<std::size_t>(roots));
      for (std::int64_t i = 0; i < roots; ++i)
      {
        rank[order[i]] = i;
      }
      for (std::int64_t g = 0; g < total; ++g)
      {
        parent[g] = rank[parent[g]];
      }
    }
  }
  if (mergedIds)
  {
    mergedIds->swap(sets.Parent);
  }
  return header;
}

} // namespace vdls
