// SPDX-License-Identifier: BSD-3-Clause
#include "vdlsPartitions.h"

#include <algorithm>
#include <cstdlib>
#include <limits>
#include <numeric>

namespace vdls
{
namespace
{
// Boundaries of n equal parts of d texels: b[0] = 0 < ... < b[n] = d.
std::vector<int> Boundaries(int d, int n)
{
  std::vector<int> b(n + 1);
  for (int j = 0; j <= n; ++j)
  {
    b[j] = static_cast<int>(static_cast<long long>(j) * d / n);
  }
  return b;
}

// The largest part of d texels in n parts, with its borders: its texture's size.
int PartTexels(int d, int n, int border)
{
  return n == 1 ? d : std::min(d, (d + n - 1) / n + 1 + 2 * border);
}
}

std::vector<Partition> PlanPartitions(const int dims[3], int maxSize, double maxTexels, int border)
{
  std::vector<Partition> plan;
  std::array<int, 3> n = { { 1, 1, 1 } };
  for (int a = 0; a < 3; ++a)
  {
    if (dims[a] < 1)
    {
      return plan;
    }
    while (PartTexels(dims[a], n[a], border) > maxSize)
    {
      if (n[a] >= dims[a] || 2 * border + 2 > maxSize)
      {
        return plan; // no part fits: the border alone is too wide
      }
      ++n[a];
    }
  }
  auto largest = [&]()
  {
    double t = 1.0;
    for (int a = 0; a < 3; ++a)
    {
      t *= PartTexels(dims[a], n[a], border);
    }
    return t;
  };
  while (maxTexels > 0.0 && largest() > maxTexels)
  {
    // Cut the axis whose parts are longest (a cut adds border texels: the longest part gains
    // the most).
    int a = 0;
    for (int b = 1; b < 3; ++b)
    {
      if ((dims[b] + n[b] - 1) / n[b] > (dims[a] + n[a] - 1) / n[a])
      {
        a = b;
      }
    }
    const int before = PartTexels(dims[a], n[a], border);
    if (n[a] >= dims[a])
    {
      return plan;
    }
    ++n[a];
    // Parts so short that the borders make them no smaller: the budget cannot be met.
    while (n[a] < dims[a] && PartTexels(dims[a], n[a], border) >= before)
    {
      ++n[a];
    }
    if (PartTexels(dims[a], n[a], border) >= before)
    {
      return plan;
    }
  }
  const std::vector<int> bx = Boundaries(dims[0], n[0]);
  const std::vector<int> by = Boundaries(dims[1], n[1]);
  const std::vector<int> bz = Boundaries(dims[2], n[2]);
  const std::array<const std::vector<int>*, 3> bounds = { { &bx, &by, &bz } };
  const double inf = std::numeric_limits<double>::infinity();
  for (int k = 0; k < n[2]; ++k)
  {
    for (int j = 0; j < n[1]; ++j)
    {
      for (int i = 0; i < n[0]; ++i)
      {
        Partition p;
        p.Grid = { { i, j, k } };
        for (int a = 0; a < 3; ++a)
        {
          const std::vector<int>& b = *bounds[a];
          const int g = p.Grid[a];
          p.Lo[a] = g == 0 ? -inf : b[g];
          p.Hi[a] = g == n[a] - 1 ? inf : b[g + 1];
          const bool whole = n[a] == 1;
          p.TexLo[a] = whole ? 0 : std::max(0, b[g] - border);
          p.TexHi[a] = whole ? dims[a] : std::min(dims[a], b[g + 1] + 1 + border);
        }
        plan.push_back(p);
      }
    }
  }
  return plan;
}

std::vector<int> VisibilityOrder(const std::vector<Partition>& partitions, const double eye[3],
  const double direction[3], bool parallel)
{
  // Each crossing of a boundary plane moves a ray one step away from the eye's partition
  // (perspective: grid distance from it; parallel: one step along the view direction), so
  // the key grows along every ray.
  std::array<int, 3> eyeCell = { { 0, 0, 0 } };
  for (const Partition& p : partitions)
  {
    for (int a = 0; a < 3; ++a)
    {
      if (eye[a] >= p.Lo[a] && eye[a] < p.Hi[a])
      {
        eyeCell[a] = p.Grid[a];
      }
    }
  }
  std::vector<long long> key(partitions.size());
  for (size_t i = 0; i < partitions.size(); ++i)
  {
    long long k = 0;
    for (int a = 0; a < 3; ++a)
    {
      const int g = partitions[i].Grid[a];
      if (parallel)
      {
        k += direction[a] > 0.0 ? g : (direction[a] < 0.0 ? -g : 0);
      }
      else
      {
        k += std::abs(g - eyeCell[a]);
      }
    }
    key[i] = k;
  }
  std::vector<int> order(partitions.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return key[a] < key[b]; });
  return order;
}

} // namespace vdls
