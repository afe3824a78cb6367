// SPDX-License-Identifier: BSD-3-Clause
#include "vdlsScreenQuadtree.h"

#include <algorithm>

namespace vdls
{

std::vector<QuadtreeNode> BuildScreenQuadtree(const std::vector<float>& counts, int width,
  int height, const std::array<int, 2>& origin, int leafSize, int threshold)
{
  std::vector<QuadtreeNode> out;
  if (width <= 0 || height <= 0 || counts.size() < static_cast<size_t>(width) * height)
  {
    return out;
  }
  leafSize = std::max(1, leafSize);
  // Level 0: leaves. A level is a grid of cells, each -1 (merged away or empty region
  // handled by LMSP 0) or an LMSP; `alive` says whether the cell is still one node.
  int nx = (width + leafSize - 1) / leafSize;
  int ny = (height + leafSize - 1) / leafSize;
  std::vector<int> lmsp(static_cast<size_t>(nx) * ny, 0);
  for (int y = 0; y < height; ++y)
  {
    const float* row = counts.data() + static_cast<size_t>(y) * width;
    int* cells = lmsp.data() + static_cast<size_t>(y / leafSize) * nx;
    for (int x = 0; x < width; ++x)
    {
      const int c = static_cast<int>(row[x]);
      int& cell = cells[x / leafSize];
      cell = std::max(cell, c);
    }
  }
  std::vector<char> whole(lmsp.size(), 1); // the cell is a single node (not split below)
  int size = leafSize;

  auto emit = [&](int cx, int cy, int s, int value)
  {
    if (value <= 0)
    {
      return;
    }
    QuadtreeNode n;
    n.Rect = { { origin[0] + cx * s, origin[1] + cy * s, origin[0] + std::min(width, (cx + 1) * s),
      origin[1] + std::min(height, (cy + 1) * s) } };
    n.LMSP = value;
    out.push_back(n);
  };

  while (nx > 1 || ny > 1)
  {
    const int px = (nx + 1) / 2, py = (ny + 1) / 2;
    std::vector<int> parent(static_cast<size_t>(px) * py, 0);
    std::vector<char> parentWhole(parent.size(), 0);
    for (int cy = 0; cy < py; ++cy)
    {
      for (int cx = 0; cx < px; ++cx)
      {
        int lo = 1 << 30, hi = 0;
        bool all = true;
        for (int k = 0; k < 4; ++k)
        {
          const int x = 2 * cx + (k & 1), y = 2 * cy + (k >> 1);
          if (x >= nx || y >= ny)
          {
            all = false; // a parent on the border lacks children: keep them
            continue;
          }
          const size_t i = static_cast<size_t>(y) * nx + x;
          all = all && whole[i];
          lo = std::min(lo, lmsp[i]);
          hi = std::max(hi, lmsp[i]);
        }
        const bool merge = all && threshold > 0 && hi - lo < threshold;
        if (merge)
        {
          parent[static_cast<size_t>(cy) * px + cx] = hi;
          parentWhole[static_cast<size_t>(cy) * px + cx] = 1;
        }
        else
        {
          for (int k = 0; k < 4; ++k)
          {
            const int x = 2 * cx + (k & 1), y = 2 * cy + (k >> 1);
            if (x < nx && y < ny && whole[static_cast<size_t>(y) * nx + x])
            {
              emit(x, y, size, lmsp[static_cast<size_t>(y) * nx + x]);
            }
          }
        }
      }
    }
    lmsp.swap(parent);
    whole.swap(parentWhole);
    nx = px;
    ny = py;
    size *= 2;
  }
  if (whole[0])
  {
    emit(0, 0, size, lmsp[0]);
  }
  return out;
}

std::vector<int> ActiveRects(const std::vector<QuadtreeNode>& nodes, int layer)
{
  std::vector<int> rects;
  for (const auto& n : nodes)
  {
    if (n.LMSP > layer)
    {
      rects.insert(rects.end(), n.Rect.begin(), n.Rect.end());
    }
  }
  return rects;
}

double QuadtreeFragmentLayers(const std::vector<QuadtreeNode>& nodes)
{
  double total = 0.0;
  for (const auto& n : nodes)
  {
    total += static_cast<double>(n.Rect[2] - n.Rect[0]) * (n.Rect[3] - n.Rect[1]) * n.LMSP;
  }
  return total;
}

} // namespace vdls
