// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   vdlsBrickMap.h
 * @brief  Min-max bricks for skipping empty space inside a ray (no GL).
 *
 * The volume is cut into bricks of BrickSize^3 voxels; each keeps the finite minimum and
 * maximum of the voxels it covers plus one voxel of overlap on its upper faces, which is
 * every voxel a trilinear sample inside the brick can read. Given a test "is anything in
 * [lo, hi] visible", the occupancy says which bricks a ray may skip: a sample in an empty
 * brick is exactly transparent. Computed once per change of the data; the occupancy once
 * per change of the transfer function, without reading the voxels again.
 *
 * Complements the homo-region hull: the hull clips where rays start and end, bricks skip
 * the empty stretches in between.
 */
#ifndef vdlsBrickMap_h
#define vdlsBrickMap_h

#include <algorithm>  // For min/max
#include <array>      // For sizes
#include <cmath>      // For isfinite
#include <functional> // For the visibility test
#include <limits>     // For infinity
#include <vector>     // For bricks

namespace vdls
{

struct BrickMap
{
  int BrickSize = 8;
  std::array<int, 3> Bricks{ { 0, 0, 0 } };
  std::vector<double> Min; ///< per brick, x fastest; +inf for a brick without finite voxel
  std::vector<double> Max; ///< per brick; -inf for a brick without finite voxel

  /**
   * Fills Min and Max from `data` (dims[0] x dims[1] x dims[2], x fastest), reading every
   * `stride`-th value (one component of interleaved tuples: pass data + component).
   */
  template <typename T>
  void Compute(const T* data, const int dims[3], int brickSize, int stride = 1);

  /**
   * One byte per brick (x fastest): 255 where `visible(min, max)` is true, 0 where the brick
   * is empty (no finite voxel) or invisible.
   */
  std::vector<unsigned char> Occupancy(const std::function<bool(double, double)>& visible) const;

  /**
   * Boxes in index space ({lo, hi} per axis, x first, as the homo-region hull's) that cover
   * every visible brick of `occupancy` (255) that none of `boxes` contains whole; bricks in
   * a run along x are one box. A brick spans voxels [i b, min((i + 1) b, dims - 1)].
   * Completes the hull: a sample between voxels of invisible regions can be visible (an
   * opacity peak between two values), and only the bricks, whose ranges hold every voxel a
   * sample inside them reads, see it.
   */
  std::vector<std::array<double, 6>> Uncovered(const std::vector<unsigned char>& occupancy,
    const int dims[3], const std::vector<std::array<double, 6>>& boxes) const;

  /**
   * Boxes in index space (as Uncovered()'s) whose union holds every visible brick of
   * `occupancy` (255), at most `maxBoxes` of them where the volume allows: the visible cells
   * of g^3 bricks, g = 1, 2, 4, ... the finest that fits, as runs along x, runs of the same
   * extent in consecutive rows joined along y. Space leaping's hull without the homo-regions
   * (a time step's frames before or without their pass): a sample outside every visible
   * brick lies in an empty one, so clipping rays to these boxes is exact. Empty when nothing
   * is visible. A flat extent gets half a voxel either side (as vdls::PaddedIndexBox).
   */
  std::vector<std::array<double, 6>> Hull(
    const std::vector<unsigned char>& occupancy, const int dims[3], int maxBoxes) const;
};

template <typename T>
void BrickMap::Compute(const T* data, const int dims[3], int brickSize, int stride)
{
  this->BrickSize = std::max(1, brickSize);
  const int b = this->BrickSize;
  for (int a = 0; a < 3; ++a)
  {
    this->Bricks[a] = std::max(1, (dims[a] + b - 1) / b);
  }
  const int nx = this->Bricks[0];
  const size_t n = static_cast<size_t>(nx) * this->Bricks[1] * this->Bricks[2];
  this->Min.assign(n, std::numeric_limits<double>::infinity());
  this->Max.assign(n, -std::numeric_limits<double>::infinity());
  // Row by row, in T: each x brick's span of the row [i b, (i + 1) b] (its upper overlap
  // included) in one tight loop, then into the bricks the row belongs to (a row on a brick's
  // lower face also belongs to the brick below). A time step pays this again, so it is one
  // pass with a few comparisons a voxel (10x the per-voxel brick loop it replaces).
  std::vector<T> rowMin(nx), rowMax(nx);
  std::vector<unsigned char> rowAny(nx);
  for (int k = 0; k < dims[2]; ++k)
  {
    const int bk1 = std::min(k / b, this->Bricks[2] - 1);
    const int bk0 = (k % b == 0 && k > 0) ? bk1 - 1 : bk1;
    for (int j = 0; j < dims[1]; ++j)
    {
      const int bj1 = std::min(j / b, this->Bricks[1] - 1);
      const int bj0 = (j % b == 0 && j > 0) ? bj1 - 1 : bj1;
      const T* row = data + (static_cast<size_t>(k) * dims[1] + j) * dims[0] * stride;
      for (int bi = 0; bi < nx; ++bi)
      {
        const int i0 = bi * b, i1 = std::min((bi + 1) * b, dims[0] - 1);
        T lo = std::numeric_limits<T>::max(), hi = std::numeric_limits<T>::lowest();
        bool any = false;
        for (int i = i0; i <= i1; ++i)
        {
          const T v = row[static_cast<size_t>(i) * stride];
          if (!std::numeric_limits<T>::is_integer && !std::isfinite(static_cast<double>(v)))
          {
            continue;
          }
          lo = v < lo ? v : lo;
          hi = v > hi ? v : hi;
          any = true;
        }
        rowMin[bi] = lo;
        rowMax[bi] = hi;
        rowAny[bi] = any;
      }
      for (int bk = bk0; bk <= bk1; ++bk)
      {
        for (int bj = bj0; bj <= bj1; ++bj)
        {
          double* mn = &this->Min[(static_cast<size_t>(bk) * this->Bricks[1] + bj) * nx];
          double* mx = &this->Max[(static_cast<size_t>(bk) * this->Bricks[1] + bj) * nx];
          for (int bi = 0; bi < nx; ++bi)
          {
            if (rowAny[bi])
            {
              mn[bi] = std::min(mn[bi], static_cast<double>(rowMin[bi]));
              mx[bi] = std::max(mx[bi], static_cast<double>(rowMax[bi]));
            }
          }
        }
      }
    }
  }
}

} // namespace vdls

#endif
