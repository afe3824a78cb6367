// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   vdlsIndexBox.h
 * @brief  Inclusive index boxes {i0, i1, j0, j1, k0, k1} (no VTK): emptiness, voxel count,
 *         containment, overlap, and whether boxes tile a box.
 *
 * Shared by the homo-region merge (vdlsHomoRegionMerge) and vtkPHomoRegionFilter's checks of
 * the ranks' extents.
 */
#ifndef vdlsIndexBox_h
#define vdlsIndexBox_h

#include <algorithm> // For min, max
#include <array>     // For boxes
#include <cstdint>   // For int64_t
#include <vector>    // For box lists

namespace vdls
{
using IndexBox = std::array<int, 6>;

/** A box holding no voxel on some axis (i1 < i0). */
inline bool IsEmptyBox(const IndexBox& b)
{
  return b[1] < b[0] || b[3] < b[2] || b[5] < b[4];
}

/** The voxels of a box (0 for an empty one). */
inline std::int64_t BoxVoxels(const IndexBox& b)
{
  return IsEmptyBox(b)
    ? 0
    : static_cast<std::int64_t>(b[1] - b[0] + 1) * (b[3] - b[2] + 1) * (b[5] - b[4] + 1);
}

/** `inner` lies in `outer`. */
inline bool BoxInside(const IndexBox& inner, const IndexBox& outer)
{
  for (int a = 0; a < 3; ++a)
  {
    if (inner[2 * a] < outer[2 * a] || inner[2 * a + 1] > outer[2 * a + 1])
    {
      return false;
    }
  }
  return true;
}

/** The two boxes share a voxel. */
inline bool BoxesOverlap(const IndexBox& x, const IndexBox& y)
{
  for (int a = 0; a < 3; ++a)
  {
    if (std::max(x[2 * a], y[2 * a]) > std::min(x[2 * a + 1], y[2 * a + 1]))
    {
      return false;
    }
  }
  return true;
}

/** The non-empty boxes lie in `whole`, are pairwise disjoint and cover it. */
inline bool BoxesTile(const std::vector<IndexBox>& boxes, const IndexBox& whole)
{
  std::int64_t total = 0;
  for (const IndexBox& b : boxes)
  {
    if (IsEmptyBox(b))
    {
      continue;
    }
    if (!BoxInside(b, whole))
    {
      return false;
    }
    total += BoxVoxels(b);
  }
  if (total != BoxVoxels(whole))
  {
    return false;
  }
  for (size_t p = 0; p < boxes.size(); ++p)
  {
    for (size_t q = p + 1; q < boxes.size(); ++q)
    {
      if (!IsEmptyBox(boxes[p]) && !IsEmptyBox(boxes[q]) && BoxesOverlap(boxes[p], boxes[q]))
      {
        return false;
      }
    }
  }
  return true;
}
} // namespace vdls

#endif
