// SPDX-License-Identifier: BSD-3-Clause
#include "vdlsBrickMap.h"

#include <algorithm>
#include <cmath>

namespace vdls
{

std::vector<unsigned char> BrickMap::Occupancy(
  const std::function<bool(double, double)>& visible) const
{
  std::vector<unsigned char> out(this->Min.size(), 0);
  for (size_t c = 0; c < out.size(); ++c)
  {
    if (this->Min[c] <= this->Max[c] && visible(this->Min[c], this->Max[c]))
    {
      out[c] = 255;
    }
  }
  return out;
}

std::vector<std::array<double, 6>> BrickMap::Uncovered(const std::vector<unsigned char>& occupancy,
  const int dims[3], const std::vector<std::array<double, 6>>& boxes) const
{
  const int b = this->BrickSize;
  const std::array<int, 3>& n = this->Bricks;
  const size_t count = static_cast<size_t>(n[0]) * n[1] * n[2];
  std::vector<std::array<double, 6>> out;
  if (occupancy.size() != count)
  {
    return out;
  }
  auto lo = [b](int i) { return static_cast<double>(i) * b; };
  auto hi = [&](int a, int i) { return static_cast<double>(std::min((i + 1) * b, dims[a] - 1)); };
  std::vector<unsigned char> covered(count, 0);
  for (const auto& box : boxes)
  {
    // The bricks inside the box on every axis: [first, last].
    int first[3], last[3];
    bool any = true;
    for (int a = 0; a < 3; ++a)
    {
      first[a] = std::max(0, static_cast<int>(std::ceil(box[2 * a] / b)));
      last[a] = n[a] - 1;
      while (last[a] >= first[a] && hi(a, last[a]) > box[2 * a + 1])
      {
        --last[a];
      }
      any = any && last[a] >= first[a];
    }
    for (int k = first[2]; any && k <= last[2]; ++k)
    {
      for (int j = first[1]; j <= last[1]; ++j)
      {
        const size_t row = (static_cast<size_t>(k) * n[1] + j) * n[0];
        std::fill(covered.begin() + row + first[0], covered.begin() + row + last[0] + 1, 1);
      }
    }
  }
  for (int k = 0; k < n[2]; ++k)
  {
    for (int j = 0; j < n[1]; ++j)
    {
      const size_t row = (static_cast<size_t>(k) * n[1] + j) * n[0];
      for (int i = 0; i < n[0]; ++i)
      {
        if (occupancy[row + i] == 0 || covered[row + i])
        {
          continue;
        }
        int end = i;
        while (end + 1 < n[0] && occupancy[row + end + 1] != 0 && !covered[row + end + 1])
        {
          ++end;
        }
        out.push_back({ lo(i), hi(0, end), lo(j), hi(1, j), lo(k), hi(2, k) });
        i = end;
      }
    }
  }
  return out;
}

std::vector<std::array<double, 6>> BrickMap::Hull(
  const std::vector<unsigned char>& occupancy, const int dims[3], int maxBoxes) const
{
  const std::array<int, 3>& n = this->Bricks;
  std::vector<std::array<double, 6>> out;
  if (occupancy.size() != static_cast<size_t>(n[0]) * n[1] * n[2])
  {
    return out;
  }
  const int most = std::max(n[0], std::max(n[1], n[2]));
  for (int g = 1;; g *= 2)
  {
    // Cells of g^3 bricks, visible where one of their bricks is.
    const int c[3] = { (n[0] + g - 1) / g, (n[1] + g - 1) / g, (n[2] + g - 1) / g };
    std::vector<unsigned char> cells(static_cast<size_t>(c[0]) * c[1] * c[2], 0);
    for (int k = 0; k < n[2]; ++k)
    {
      for (int j = 0; j < n[1]; ++j)
      {
        const size_t row = (static_cast<size_t>(k) * n[1] + j) * n[0];
        const size_t cellRow = (static_cast<size_t>(k / g) * c[1] + j / g) * c[0];
        for (int i = 0; i < n[0]; ++i)
        {
          cells[cellRow + i / g] |= occupancy[row + i];
        }
      }
    }
    // Runs along x; a run continues the box of the row below when its x extent is the same.
    const double edge = static_cast<double>(g) * this->BrickSize;
    auto lo = [&](int i) { return i * edge; };
    auto hi = [&](int a, int i) { return std::min((i + 1) * edge, dims[a] - 1.0); };
    out.clear();
    bool over = false;
    for (int k = 0; k < c[2] && !over; ++k)
    {
      std::vector<std::array<int, 3>> open, next; // i0, i1, box of the row below
      for (int j = 0; j < c[1] && !over; ++j)
      {
        next.clear();
        const size_t row = (static_cast<size_t>(k) * c[1] + j) * c[0];
        for (int i = 0; i < c[0]; ++i)
        {
          if (!cells[row + i])
          {
            continue;
          }
          int end = i;
          while (end + 1 < c[0] && cells[row + end + 1])
          {
            ++end;
          }
          int box = -1;
          for (const auto& o : open)
          {
            if (o[0] == i && o[1] == end)
            {
              box = o[2];
              break;
            }
          }
          if (box >= 0)
          {
            out[box][3] = hi(1, j);
          }
          else
          {
            box = static_cast<int>(out.size());
            out.push_back({ lo(i), hi(0, end), lo(j), hi(1, j), lo(k), hi(2, k) });
          }
          next.push_back({ { i, end, box } });
          i = end;
        }
        open.swap(next);
        over = g<most&& static_cast<int>(out.size())> maxBoxes;
      }
    }
    if (!over)
    {
      // A flat extent (an axis of one voxel, or a last brick of one layer) gets half a voxel
      // either side, as the volume's own box: a box must have faces to draw.
      for (auto& box : out)
      {
        for (int a = 0; a < 3; ++a)
        {
          if (box[2 * a + 1] <= box[2 * a])
          {
            box[2 * a] -= 0.5;
            box[2 * a + 1] = box[2 * a] + 1.0;
          }
        }
      }
      return out;
    }
  }
}

} // namespace vdls
