// SPDX-License-Identifier: BSD-3-Clause
#include "vdlsVolumeClip.h"

#include <algorithm>
#include <cmath>

namespace vdls
{

void VolumeClip::AddWorldPlanes(
  const std::vector<WorldPlane>& planes, const glm::dmat4& indexToWorld)
{
  for (const WorldPlane& w : planes)
  {
    const double len = glm::length(w.Normal);
    if (!(len > 0.0) || !std::isfinite(len) || !std::isfinite(glm::dot(w.Origin, w.Origin)))
    {
      ++this->DegeneratePlanes;
      continue;
    }
    const glm::dvec3 n = w.Normal / len;
    // dot(n, x - o) >= 0 with x = M p: the covector (n, -n.o) pulled back by M.
    const glm::dvec4 world(n, -glm::dot(n, w.Origin));
    glm::dvec4 index = glm::transpose(indexToWorld) * world;
    const double scale = glm::length(glm::dvec3(index));
    if (!(scale > 0.0))
    {
      ++this->DegeneratePlanes;
      continue;
    }
    this->Planes.push_back(index / scale);
  }
}

void VolumeClip::AddCropping(
  const double planes[6], const double bounds[6], const glm::dmat4& dataToIndex, int flags)
{
  // VTK: invalid planes (an empty box) draw nothing.
  for (int a = 0; a < 3; ++a)
  {
    if (!(planes[2 * a] < planes[2 * a + 1]))
    {
      this->Empty = true;
      return;
    }
  }
  // Clamped to the bounds (max of the mins, min of the maxes), then taken to index space
  // axis by axis as VTK does: the point with that coordinate on its axis, 0 elsewhere.
  double lo[3], hi[3];
  bool flip[3];
  for (int a = 0; a < 3; ++a)
  {
    const double p0 = std::max(planes[2 * a], bounds[2 * a]);
    const double p1 = std::min(planes[2 * a + 1], bounds[2 * a + 1]);
    glm::dvec4 q0(0.0, 0.0, 0.0, 1.0), q1(0.0, 0.0, 0.0, 1.0);
    q0[a] = p0;
    q1[a] = p1;
    const double i0 = (dataToIndex * q0)[a], i1 = (dataToIndex * q1)[a];
    flip[a] = i1 < i0;
    lo[a] = std::min(i0, i1);
    hi[a] = std::max(i0, i1);
  }
  // Region bits in index order (an axis whose index runs against the data is mirrored).
  int mapped = 0;
  for (int r = 0; r < 27; ++r)
  {
    int c[3] = { r % 3, (r / 3) % 3, r / 9 };
    for (int a = 0; a < 3; ++a)
    {
      if (flip[a])
      {
        c[a] = 2 - c[a];
      }
    }
    if ((flags >> r) & 1)
    {
      mapped |= 1 << (c[0] + 3 * c[1] + 9 * c[2]);
    }
  }
  if (mapped == 0)
  {
    this->Empty = true;
    return;
  }
  // The bounding box of the kept regions, in region coordinates.
  int cmin[3] = { 2, 2, 2 }, cmax[3] = { 0, 0, 0 };
  for (int r = 0; r < 27; ++r)
  {
    if ((mapped >> r) & 1)
    {
      const int c[3] = { r % 3, (r / 3) % 3, r / 9 };
      for (int a = 0; a < 3; ++a)
      {
        cmin[a] = std::min(cmin[a], c[a]);
        cmax[a] = std::max(cmax[a], c[a]);
      }
    }
  }
  bool full = true;
  for (int z = cmin[2]; z <= cmax[2]; ++z)
  {
    for (int y = cmin[1]; y <= cmax[1]; ++y)
    {
      for (int x = cmin[0]; x <= cmax[0]; ++x)
      {
        full = full && ((mapped >> (x + 3 * y + 9 * z)) & 1);
      }
    }
  }
  for (int a = 0; a < 3; ++a)
  {
    const double cut[2] = { lo[a], hi[a] };
    glm::dvec4 plane(0.0);
    if (cmin[a] > 0) // keep p_a >= cut
    {
      plane[a] = 1.0;
      plane.w = -cut[cmin[a] - 1];
      this->Planes.push_back(plane);
    }
    if (cmax[a] < 2) // keep p_a <= cut
    {
      plane = glm::dvec4(0.0);
      plane[a] = -1.0;
      plane.w = cut[cmax[a]];
      this->Planes.push_back(plane);
    }
    this->RegionPlanes[2 * a] = lo[a];
    this->RegionPlanes[2 * a + 1] = hi[a];
  }
  this->RegionFlags = mapped;
  this->NeedsRegionTest = !full;
}

bool VolumeClip::Keeps(const glm::dvec3& p) const
{
  if (this->Empty)
  {
    return false;
  }
  for (const glm::dvec4& q : this->Planes)
  {
    if (glm::dot(glm::dvec3(q), p) + q.w < 0.0)
    {
      return false;
    }
  }
  if (this->NeedsRegionTest)
  {
    int r = 0;
    const int weight[3] = { 1, 3, 9 };
    for (int a = 0; a < 3; ++a)
    {
      const int c = (p[a] >= this->RegionPlanes[2 * a] ? 1 : 0) +
        (p[a] >= this->RegionPlanes[2 * a + 1] ? 1 : 0);
      r += weight[a] * c;
    }
    return ((this->RegionFlags >> r) & 1) != 0;
  }
  return true;
}

}
