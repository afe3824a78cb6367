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
  const size_t n = static_cast<size_t>(this->Bricks[0]) * this->Bricks[1] * this->Bricks[2];
  this->Min.assign(n, std::numeric_limits<double>::infinity());
  this->Max.assign(n, -std::numeric_limits<double>::infinity());
  for (int k = 0; k < dims[2]; ++k)
  {
    // A voxel on a brick's lower face also belongs to the brick below (its overlap).
    const int bk1 = k / b, bk0 = (k % b == 0 && k > 0) ? bk1 - 1 : bk1;
    for (int j = 0; j < dims[1]; ++j)
    {
      const int bj1 = j / b, bj0 = (j % b == 0 && j > 0) ? bj1 - 1 : bj1;
      const T* row = data + (static_cast<size_t>(k) * dims[1] + j) * dims[0] * stride;
      for (int i = 0; i < dims[0]; ++i)
      {
        const double v = static_cast<double>(row[static_cast<size_t>(i) * stride]);
        if (!std::isfinite(v))
        {
          continue;
        }
        const int bi1 = i / b, bi0 = (i % b == 0 && i > 0) ? bi1 - 1 : bi1;
        for (int bk = bk0; bk <= std::min(bk1, this->Bricks[2] - 1); ++bk)
        {
          for (int bj = bj0; bj <= std::min(bj1, this->Bricks[1] - 1); ++bj)
          {
            for (int bi = bi0; bi <= std::min(bi1, this->Bricks[0] - 1); ++bi)
            {
              const size_t c =
                (static_cast<size_t>(bk) * this->Bricks[1] + bj) * this->Bricks[0] + bi;
              this->Min[c] = std::min(this->Min[c], v);
              this->Max[c] = std::max(this->Max[c], v);
            }
          }
        }
      }
    }
  }
}

} // namespace vdls

#endif
