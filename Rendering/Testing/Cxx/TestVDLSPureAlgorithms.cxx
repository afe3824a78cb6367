// SPDX-License-Identifier: BSD-3-Clause
// The GL-free algorithms of the mapper: the screen quadtree, the ray frame geometry and the
// gradient atlas.
#include "vdlsBrickMap.h"
#include "vdlsErrorModel.h"
#include "vdlsGradientAtlas.h"
#include "vdlsPartitions.h"
#include "vdlsRayFrame.h"
#include "vdlsReduction.h"
#include "vdlsScreenQuadtree.h"
#include "vdlsTimeSeries.h"
#include "vdlsVolumeClip.h"

#include <glm/gtc/matrix_transform.hpp>

#include <array>
#include <cmath>
#include <iostream>
#include <limits>
#include <random>
#include <vector>

namespace
{
int Fail(const char* what)
{
  std::cerr << "FAILED: " << what << "\n";
  return 1;
}

// Partitions: textures within the limit and the budget, every sample owned once with every
// texel it reads in its owner's texture, and an order in which every ray meets them.
int TestPartitions()
{
  const int border = 4;
  // Fits: one partition, the whole volume, no border.
  const int small[3] = { 64, 40, 3 };
  std::vector<vdls::Partition> plan = vdls::PlanPartitions(small, 2048, 0.0, border);
  if (plan.size() != 1 || plan[0].TexLo != std::array<int, 3>{ { 0, 0, 0 } } ||
    plan[0].TexHi != std::array<int, 3>{ { 64, 40, 3 } } || std::isfinite(plan[0].Lo[0]))
  {
    return Fail("a volume that fits is not one partition");
  }
  // Too narrow for the border: no plan.
  if (!vdls::PlanPartitions(small, 9, 0.0, border).empty())
  {
    return Fail("a limit under the borders gave a plan");
  }
  struct Case
  {
    std::array<int, 3> Dims;
    int MaxSize;
    double MaxTexels;
    size_t Expected; // 0: not checked
  };
  const Case cases[] = { { { { 2200, 40, 40 } }, 2048, 0.0, 2 },
    { { { 64, 64, 64 } }, 24, 0.0, 125 }, { { { 64, 64, 64 } }, 2048, 20000.0, 0 },
    { { { 37, 5, 90 } }, 16, 0.0, 0 }, { { { 300, 200, 9 } }, 2048, 60000.0, 0 } };
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (const Case& c : cases)
  {
    const int* d = c.Dims.data();
    plan = vdls::PlanPartitions(d, c.MaxSize, c.MaxTexels, border);
    if (plan.empty() || (c.Expected && plan.size() != c.Expected))
    {
      std::cerr << plan.size() << " partitions of " << d[0] << "x" << d[1] << "x" << d[2] << "\n";
      return Fail("wrong number of partitions");
    }
    for (const vdls::Partition& p : plan)
    {
      for (int a = 0; a < 3; ++a)
      {
        if (p.TextureDims()[a] > c.MaxSize || p.TexLo[a] < 0 || p.TexHi[a] > d[a])
        {
          return Fail("a partition's texture is over the limit or outside the volume");
        }
      }
      if (c.MaxTexels > 0.0 && p.Texels() > c.MaxTexels)
      {
        return Fail("a partition's texture is over the budget");
      }
    }
    // Samples anywhere in (and just outside) the volume: one owner, whose texture holds the
    // texels of the sample's interpolation and gradient and of a neighbour up to
    // border - 3 texels away.
    for (int s = 0; s < 2000; ++s)
    {
      std::array<double, 3> x;
      for (int a = 0; a < 3; ++a)
      {
        x[a] = -0.5 + unit(rng) * d[a];
      }
      if (s < 16)
      {
        x[s % 3] = std::floor(x[s % 3]); // on texel centres, where boundaries lie
      }
      int owners = 0;
      for (const vdls::Partition& p : plan)
      {
        bool inside = true;
        for (int a = 0; a < 3; ++a)
        {
          inside = inside && x[a] >= p.Lo[a] && x[a] < p.Hi[a];
        }
        if (!inside)
        {
          continue;
        }
        ++owners;
        for (int a = 0; a < 3; ++a)
        {
          const int lo = std::max(0, static_cast<int>(std::floor(x[a])) - (border - 2));
          const int hi = std::min(d[a] - 1, static_cast<int>(std::floor(x[a])) + border - 1);
          if (lo < p.TexLo[a] || hi >= p.TexHi[a])
          {
            return Fail("a sample reads a texel outside its partition's texture");
          }
        }
      }
      if (owners != 1)
      {
        return Fail("a sample has no owner or two");
      }
    }
    // Visibility: along random rays (perspective from eyes inside and outside, parallel),
    // the partitions met come in the order's sequence.
    for (int parallel = 0; parallel < 2; ++parallel)
    {
      for (int r = 0; r < 200; ++r)
      {
        double eye[3], dir[3];
        for (int a = 0; a < 3; ++a)
        {
          eye[a] = (unit(rng) * 3.0 - 1.0) * d[a];
          dir[a] = unit(rng) * 2.0 - 1.0;
        }
        if (r % 5 == 0)
        {
          dir[r % 3] = 0.0; // along a boundary plane
        }
        const std::vector<int> order = vdls::VisibilityOrder(plan, eye, dir, parallel != 0);
        std::vector<int> rank(plan.size());
        for (size_t i = 0; i < order.size(); ++i)
        {
          rank[order[i]] = static_cast<int>(i);
        }
        // Perspective: a ray from the eye; parallel: a ray along dir through a random point.
        double origin[3], rayDir[3];
        for (int a = 0; a < 3; ++a)
        {
          rayDir[a] = parallel ? dir[a] : unit(rng) * 2.0 - 1.0;
          origin[a] = parallel ? unit(rng) * d[a] - 4.0 * d[a] * dir[a] : eye[a];
        }
        int last = -1;
        for (int step = 0; step < 4000; ++step)
        {
          double x[3];
          for (int a = 0; a < 3; ++a)
          {
            x[a] = origin[a] + step * 0.01 * rayDir[a] * (d[0] + d[1] + d[2]) / 16.0;
          }
          for (size_t i = 0; i < plan.size(); ++i)
          {
            const vdls::Partition& p = plan[i];
            if (x[0] >= p.Lo[0] && x[0] < p.Hi[0] && x[1] >= p.Lo[1] && x[1] < p.Hi[1] &&
              x[2] >= p.Lo[2] && x[2] < p.Hi[2])
            {
              if (rank[i] < last)
              {
                return Fail("a ray meets the partitions out of visibility order");
              }
              last = rank[i];
            }
          }
        }
      }
    }
  }
  return 0;
}

// Every pixel with samples lies in exactly one node whose LMSP is at least its count.
bool Covers(
  const std::vector<vdls::QuadtreeNode>& nodes, const std::vector<float>& counts, int w, int h)
{
  std::vector<int> hits(counts.size(), 0);
  for (const auto& n : nodes)
  {
    for (int y = n.Rect[1]; y < n.Rect[3]; ++y)
    {
      for (int x = n.Rect[0]; x < n.Rect[2]; ++x)
      {
        if (x < 0 || y < 0 || x >= w || y >= h)
        {
          return false;
        }
        ++hits[y * w + x];
        if (counts[y * w + x] > n.LMSP)
        {
          return false;
        }
      }
    }
  }
  for (size_t i = 0; i < counts.size(); ++i)
  {
    if (hits[i] > 1 || (counts[i] > 0 && hits[i] != 1))
    {
      return false;
    }
  }
  return true;
}

// Trilinear interpolation of a 4-channel grid at continuous index p (clamped to the grid),
// as a linearly filtered, edge-clamped texture reads it.
template <typename Get>
double Trilinear(Get get, const int dims[3], const double p[3])
{
  int i0[3];
  double f[3];
  for (int a = 0; a < 3; ++a)
  {
    const double q = std::min<double>(dims[a] - 1, std::max(0.0, p[a]));
    i0[a] = std::min(dims[a] - 2 < 0 ? 0 : dims[a] - 2, static_cast<int>(std::floor(q)));
    f[a] = q - i0[a];
  }
  double sum = 0;
  for (int c = 0; c < 8; ++c)
  {
    int ijk[3];
    double w = 1;
    for (int a = 0; a < 3; ++a)
    {
      const int up = (c >> a) & 1;
      ijk[a] = std::min(dims[a] - 1, i0[a] + up);
      w *= up ? f[a] : 1 - f[a];
    }
    sum += w * get(ijk[0], ijk[1], ijk[2]);
  }
  return sum;
}

// The atlas's value and gradient at p against the on-the-fly ones: central differences
// (one index step) of the trilinear interpolant. Returns the largest difference.
// With `refresh`, the atlas is built for one set of visible bricks and refreshed (as after a
// transfer-function edit) for another: some bricks dropped, one new in a free slot.
template <typename T>
double AtlasError(const std::vector<T>& volume, const int dims[3], int brick, double unit,
  bool compact, bool refresh = false)
{
  const int bricks[3] = { (dims[0] + brick - 1) / brick, (dims[1] + brick - 1) / brick,
    (dims[2] + brick - 1) / brick };
  std::vector<unsigned char> occupancy(static_cast<size_t>(bricks[0]) * bricks[1] * bricks[2]);
  for (size_t c = 0; c < occupancy.size(); ++c)
  {
    occupancy[c] = (c * 7) % 3 ? 255 : 0;
  }
  vdls::GradientAtlas atlas;
  if (!atlas.Build(volume.data(), dims, brick, occupancy, 256, compact))
  {
    return 1e30;
  }
  if (refresh)
  {
    // Drop the first two visible bricks, show the first hidden one.
    int dropped = 0;
    bool shown = false;
    for (size_t c = 0; c < occupancy.size(); ++c)
    {
      if (occupancy[c] && dropped < 2)
      {
        occupancy[c] = 0;
        ++dropped;
      }
      else if (!occupancy[c] && !shown && atlas.Slots[c] < 0)
      {
        occupancy[c] = 255;
        shown = true;
      }
    }
    const int stored = atlas.NumberOfStoredBricks;
    auto get = [&](size_t i) { return static_cast<float>(volume[i]); };
    if (!atlas.RefreshFrom(get, dims, occupancy) || atlas.BlockSlots.size() != 1 ||
      atlas.NumberOfStoredBricks != stored + 1)
    {
      return 1e30;
    }
  }
  auto value = [&](int i, int j, int k)
  { return static_cast<double>(volume[(static_cast<size_t>(k) * dims[1] + j) * dims[0] + i]); };
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double worst = 0;
  int tested = 0;
  for (int n = 0; n < 4000; ++n)
  {
    const double p[3] = { u(rng) * (dims[0] - 1), u(rng) * (dims[1] - 1), u(rng) * (dims[2] - 1) };
    int b[3];
    for (int a = 0; a < 3; ++a)
    {
      b[a] = static_cast<int>(std::floor(p[a] / brick));
    }
    const size_t c = (static_cast<size_t>(b[2]) * bricks[1] + b[1]) * bricks[0] + b[0];
    const float* page = &atlas.Pages[atlas.PageFloats() * c];
    if ((page[0] < 0) != (occupancy[c] == 0))
    {
      return 1e30;
    }
    if (page[0] < 0)
    {
      continue;
    }
    ++tested;
    const std::array<int, 3> origin = atlas.SlotOrigin(static_cast<int>(page[0]));
    double local[3];
    for (int a = 0; a < 3; ++a)
    {
      local[a] = origin[a] + (p[a] - b[a] * brick);
    }
    for (int ch = 0; ch < 4; ++ch)
    {
      auto texel = [&](int i, int j, int k)
      {
        const size_t at = (static_cast<size_t>(k) * atlas.Dims[1] + j) * atlas.Dims[0] + i;
        return static_cast<double>(atlas.ReadTexel(atlas.Main.data(), atlas.Values.data(), at, ch));
      };
      const double read = Trilinear(texel, atlas.Dims.data(), local);
      const std::array<float, 2> ab =
        ch == 0 ? atlas.ValueDecode(c) : atlas.GradientDecode(c, ch - 1);
      const double got = read * ab[0] + ab[1];
      double want = Trilinear(value, dims, p);
      if (ch > 0)
      {
        double hi[3] = { p[0], p[1], p[2] }, lo[3] = { p[0], p[1], p[2] };
        hi[ch - 1] += 1;
        lo[ch - 1] -= 1;
        want = 0.5 * (Trilinear(value, dims, hi) - Trilinear(value, dims, lo));
      }
      worst = std::max(worst, std::fabs(got - want * unit));
    }
  }
  return tested > 100 ? worst : 1e30;
}
}

namespace
{
// VTK's cropping rule on a point in data coordinates, written directly: region coordinate 0
// below the (clamped) lower plane, 1 between, 2 at or above the upper; bit r of the flags.
bool CropKeepsData(const glm::dvec3& x, const double planes[6], const double bounds[6], int flags)
{
  int r = 0;
  const int weight[3] = { 1, 3, 9 };
  for (int a = 0; a < 3; ++a)
  {
    const double lo = std::max(planes[2 * a], bounds[2 * a]);
    const double hi = std::min(planes[2 * a + 1], bounds[2 * a + 1]);
    r += weight[a] * (x[a] < lo ? 0 : (x[a] < hi ? 1 : 2));
  }
  return ((flags >> r) & 1) != 0;
}

int TestVolumeClip()
{
  // Index -> world: spacing (2, -1, 0.5) (y mirrored), origin (10, 40, -3), a rotation.
  const glm::dmat4 indexToData = glm::translate(glm::dmat4(1.0), glm::dvec3(10, 40, -3)) *
    glm::scale(glm::dmat4(1.0), glm::dvec3(2.0, -1.0, 0.5));
  const glm::dmat4 volume = glm::rotate(glm::dmat4(1.0), 0.4, glm::dvec3(0.3, 1.0, 0.2));
  const glm::dmat4 indexToWorld = volume * indexToData;
  // World planes: a point on each maps to 0, the kept side to >= 0, any normal length.
  vdls::VolumeClip clip;
  const std::vector<vdls::WorldPlane> planes = { { glm::dvec3(12, 30, 0), glm::dvec3(3, 0, 1) },
    { glm::dvec3(0, 0, 0), glm::dvec3(0, 0, 0) } };
  clip.AddWorldPlanes(planes, indexToWorld);
  if (clip.Planes.size() != 1 || clip.DegeneratePlanes != 1)
  {
    return Fail("VolumeClip: the zero normal is not left out");
  }
  const glm::dmat4 worldToIndex = glm::inverse(indexToWorld);
  const glm::dvec3 on = glm::dvec3(worldToIndex * glm::dvec4(planes[0].Origin, 1.0));
  const glm::dvec3 kept =
    glm::dvec3(worldToIndex * glm::dvec4(planes[0].Origin + planes[0].Normal, 1.0));
  const glm::dvec4& q = clip.Planes[0];
  if (std::abs(glm::dot(glm::dvec3(q), on) + q.w) > 1e-9 || !clip.Keeps(kept) ||
    std::abs(glm::length(glm::dvec3(q)) - 1.0) > 1e-12)
  {
    return Fail("VolumeClip: world plane in index space");
  }
  // Cropping on a 20x30x10 image: every flag set of VTK against the rule in data
  // coordinates, at random index points (the y axis runs against the data).
  const glm::dmat4 dataToIndex = glm::inverse(indexToData);
  double bounds[6];
  for (int a = 0; a < 3; ++a)
  {
    const double e0 = indexToData[3][a];
    const double e1 = (indexToData * glm::dvec4(19, 29, 9, 1))[a];
    bounds[2 * a] = std::min(e0, e1);
    bounds[2 * a + 1] = std::max(e0, e1);
  }
  const double crop[6] = { 16, 30, 20, 28, -10, -1 }; // x lower, z upper beyond the bounds
  std::mt19937 rng(5);
  const int named[] = { 0x0002000, 0x2ebfeba, 0x5140145, 0x0417410, 0x7be8bef, 0x7ffffff };
  std::vector<int> flagSets(std::begin(named), std::end(named));
  for (int i = 0; i < 20; ++i)
  {
    flagSets.push_back(static_cast<int>(rng() % 0x8000000));
  }
  for (int flags : flagSets)
  {
    vdls::VolumeClip c;
    c.AddCropping(crop, bounds, dataToIndex, flags);
    if (c.Empty)
    {
      return Fail("VolumeClip: a valid crop is empty");
    }
    for (int i = 0; i < 2000; ++i)
    {
      const glm::dvec3 p(std::uniform_real_distribution<double>(-1, 20)(rng),
        std::uniform_real_distribution<double>(-1, 30)(rng),
        std::uniform_real_distribution<double>(-1, 10)(rng));
      const glm::dvec3 x = glm::dvec3(indexToData * glm::dvec4(p, 1.0));
      // Points within 1e-9 of a plane may fall either side by rounding.
      bool nearPlane = false;
      for (int a = 0; a < 3; ++a)
      {
        for (double v :
          { std::max(crop[2 * a], bounds[2 * a]), std::min(crop[2 * a + 1], bounds[2 * a + 1]) })
        {
          nearPlane = nearPlane || std::abs(x[a] - v) < 1e-9;
        }
      }
      if (!nearPlane && c.Keeps(p) != CropKeepsData(x, crop, bounds, flags))
      {
        return Fail("VolumeClip: cropping disagrees with VTK's rule in data coordinates");
      }
    }
  }
  // The sub-volume is a box clip (six half-spaces at most, no region test); the fence is not.
  vdls::VolumeClip sub, fence;
  sub.AddCropping(crop, bounds, dataToIndex, 0x0002000);
  fence.AddCropping(crop, bounds, dataToIndex, 0x2ebfeba);
  if (sub.NeedsRegionTest || sub.Planes.size() != 6 || !fence.NeedsRegionTest)
  {
    return Fail("VolumeClip: box-shaped flags are not a box clip");
  }
  // Nine regions of one x slab are a box too (one half-space).
  vdls::VolumeClip slab;
  slab.AddCropping(crop, bounds, dataToIndex, 0x1249249);
  if (slab.NeedsRegionTest || slab.Planes.size() != 1)
  {
    return Fail("VolumeClip: a slab of regions is not one half-space");
  }
  // Invalid planes, and no region, draw nothing.
  const double invalid[6] = { 30, 16, 20, 28, -10, -1 };
  vdls::VolumeClip bad, none;
  bad.AddCropping(invalid, bounds, dataToIndex, 0x0002000);
  none.AddCropping(crop, bounds, dataToIndex, 0);
  if (!bad.Empty || !none.Empty || bad.Keeps(glm::dvec3(5, 5, 5)))
  {
    return Fail("VolumeClip: invalid cropping draws");
  }
  return 0;
}
}

// The interactive reduction against a machine whose frames take fixed + scale x work
// seconds: it learns both, fits the budget without drifting coarser than needed, and is
// full quality again when the budget allows it.
int TestReduction()
{
  for (const double fixed : { 0.0, 0.02, 0.2 })
  {
    const double scale = 0.9 - fixed;
    vdls::ReductionModel model;
    auto draw = [&](const vdls::Reduction& r)
    { model.Update(fixed + scale * r.Work(1.0), r, 1.0); };
    vdls::Reduction r = vdls::ChooseReduction(model, 0.1, 1.0, 1.0, 10.0);
    if (r.ImageSampleDistance != 1.0)
    {
      return Fail("reduction: the first frame is not full quality");
    }
    draw(r);                                // at rest
    for (int frame = 0; frame < 8; ++frame) // interacting, budget 0.1 s
    {
      r = vdls::ChooseReduction(model, 0.1, 1.0, 1.0, 10.0);
      draw(r);
    }
    // The best step: the least reduced one whose true time fits.
    double best = 0.0;
    for (double k : { 1.5, 2.0, 3.0, 4.0, 6.0, 8.0 })
    {
      if (fixed + scale / (k * k) <= 0.1)
      {
        best = k;
        break;
      }
    }
    const double time = fixed + scale * r.Work(1.0);
    if (fixed < 0.1 &&
      (r.ImageSampleDistance != best || r.SampleDistanceFactor != 1.0 || time > 0.1))
    {
      std::cerr << "fixed " << fixed << ": ISD " << r.ImageSampleDistance << " SD x"
                << r.SampleDistanceFactor << " (" << time << " s), best ISD " << best << "\n";
      return Fail("reduction: not the least reduced step that fits the budget");
    }
    if (fixed >= 0.1 && (r.ImageSampleDistance != 8.0 || r.SampleDistanceFactor != 4.0))
    {
      return Fail("reduction: a budget below the fixed cost does not give the coarsest step");
    }
    if (vdls::ChooseReduction(model, 10.0, 1.0, 1.0, 10.0).ImageSampleDistance != 1.0)
    {
      return Fail("reduction: not full quality at rest");
    }
    // Maximum image sample distance 2, then the sample distance.
    r = vdls::ChooseReduction(model, 0.05, 1.0, 1.0, 2.0);
    if (r.ImageSampleDistance != 2.0 || !(r.SampleDistanceFactor > 1.0))
    {
      return Fail("reduction: MaximumImageSampleDistance not honoured");
    }
  }
  return 0;
}

// The bricks that complete the hull: a thin visible value between two voxels no region box
// holds, found by the bricks, and nothing added where the boxes cover every visible brick.
int TestUncoveredBricks()
{
  const int dims[3] = { 20, 12, 9 };
  std::vector<float> data(static_cast<size_t>(dims[0]) * dims[1] * dims[2], 0.0f);
  // A step from 0 to 1 between x = 9 and x = 10: only the cells across it reach 0.5.
  for (size_t v = 0; v < data.size(); ++v)
  {
    data[v] = static_cast<int>(v % dims[0]) >= 10 ? 1.0f : 0.0f;
  }
  vdls::BrickMap bricks;
  bricks.Compute(data.data(), dims, 4);
  const auto occupancy =
    bricks.Occupancy([](double lo, double hi) { return lo <= 0.5 && 0.5 <= hi; });
  // Bricks across the step: x brick 2 ([8, 12]) only, every y and z brick.
  const auto uncovered = bricks.Uncovered(occupancy, dims, {});
  if (uncovered.size() != 3 * 3 || uncovered[0] != std::array<double, 6>{ { 8, 12, 0, 4, 0, 4 } } ||
    uncovered.back() != std::array<double, 6>{ { 8, 12, 8, 11, 8, 8 } })
  {
    return Fail("Uncovered: the bricks across the step");
  }
  // A box over the step's bricks covers them; one short of a brick's end does not.
  if (!bricks.Uncovered(occupancy, dims, { { { 7, 13, 0, 11, 0, 8 } } }).empty() ||
    bricks.Uncovered(occupancy, dims, { { { 8, 11.5, 0, 11, 0, 8 } } }).size() != 9)
  {
    return Fail("Uncovered: covering boxes");
  }
  // Runs along x are one box.
  const std::vector<unsigned char> all(occupancy.size(), 255);
  if (bricks.Uncovered(all, dims, {}).size() != 3 * 3 ||
    bricks.Uncovered(all, dims, {})[0] != std::array<double, 6>{ { 0, 19, 0, 4, 0, 4 } })
  {
    return Fail("Uncovered: a run along x");
  }
  return 0;
}

// The min-max bricks against the definition, brick by brick (every voxel of [i b, (i + 1) b]
// on each axis, non-finite values left out), for integers and floats with NaN and infinities,
// one component of interleaved tuples, and dimensions that are not multiples of the brick.
template <typename T>
int CheckBricks(const std::vector<T>& data, const int dims[3], int b, int stride, int c)
{
  vdls::BrickMap bricks;
  bricks.Compute(data.data() + c, dims, b, stride);
  for (int bk = 0; bk < bricks.Bricks[2]; ++bk)
  {
    for (int bj = 0; bj < bricks.Bricks[1]; ++bj)
    {
      for (int bi = 0; bi < bricks.Bricks[0]; ++bi)
      {
        double lo = std::numeric_limits<double>::infinity(), hi = -lo;
        for (int k = bk * b; k <= std::min((bk + 1) * b, dims[2] - 1); ++k)
        {
          for (int j = bj * b; j <= std::min((bj + 1) * b, dims[1] - 1); ++j)
          {
            for (int i = bi * b; i <= std::min((bi + 1) * b, dims[0] - 1); ++i)
            {
              const double v = static_cast<double>(
                data[((static_cast<size_t>(k) * dims[1] + j) * dims[0] + i) * stride + c]);
              if (std::isfinite(v))
              {
                lo = std::min(lo, v);
                hi = std::max(hi, v);
              }
            }
          }
        }
        const size_t n = (static_cast<size_t>(bk) * bricks.Bricks[1] + bj) * bricks.Bricks[0] + bi;
        if (bricks.Min[n] != lo || bricks.Max[n] != hi)
        {
          std::cerr << "brick " << bi << " " << bj << " " << bk << ": " << bricks.Min[n] << " "
                    << bricks.Max[n] << " instead of " << lo << " " << hi << "\n";
          return Fail("bricks: min-max against the definition");
        }
      }
    }
  }
  return 0;
}

int TestBricks()
{
  std::mt19937 random(7);
  const int dims[3] = { 21, 10, 17 };
  const size_t n = static_cast<size_t>(dims[0]) * dims[1] * dims[2];
  std::vector<short> shorts(2 * n);
  for (short& v : shorts)
  {
    v = static_cast<short>(static_cast<int>(random() % 2001) - 1000);
  }
  std::vector<float> floats(n);
  for (float& v : floats)
  {
    v = static_cast<float>(random() % 1000) * 0.01f;
  }
  // A brick with no finite voxel at all, and scattered NaN and infinities.
  for (int k = 0; k <= 4; ++k)
  {
    for (int j = 0; j <= 4; ++j)
    {
      for (int i = 0; i <= 4; ++i)
      {
        floats[(static_cast<size_t>(k) * dims[1] + j) * dims[0] + i] =
          std::numeric_limits<float>::quiet_NaN();
      }
    }
  }
  for (size_t v = 0; v < n; v += 37)
  {
    floats[v] =
      v % 2 ? std::numeric_limits<float>::infinity() : std::numeric_limits<float>::quiet_NaN();
  }
  std::vector<unsigned char> bytes(n);
  for (unsigned char& v : bytes)
  {
    v = static_cast<unsigned char>(random() % 256);
  }
  for (int b : { 4, 8 })
  {
    if (CheckBricks(shorts, dims, b, 2, 1) || CheckBricks(floats, dims, b, 1, 0) ||
      CheckBricks(bytes, dims, b, 1, 0))
    {
      return 1;
    }
  }
  vdls::BrickMap bricks;
  bricks.Compute(floats.data(), dims, 4);
  if (!(bricks.Min[0] > bricks.Max[0]))
  {
    return Fail("bricks: a brick without a finite voxel is not empty");
  }
  return 0;
}

// The bricks' hull: every visible brick inside a box, nothing but visible bricks' cells
// covered, within the budget by coarser cells when the fine ones make too many boxes.
int TestBrickHull()
{
  const int dims[3] = { 40, 33, 24 }; // bricks of 4: 10 x 9 x 6
  std::vector<float> data(static_cast<size_t>(dims[0]) * dims[1] * dims[2], 0.0f);
  // A ball of 1 in a field of 0.
  for (int k = 0; k < dims[2]; ++k)
  {
    for (int j = 0; j < dims[1]; ++j)
    {
      for (int i = 0; i < dims[0]; ++i)
      {
        const double x = i - 20.0, y = j - 15.0, z = k - 11.0;
        data[(static_cast<size_t>(k) * dims[1] + j) * dims[0] + i] =
          x * x + y * y + z * z < 81.0 ? 1.0f : 0.0f;
      }
    }
  }
  vdls::BrickMap bricks;
  bricks.Compute(data.data(), dims, 4);
  const auto occupancy = bricks.Occupancy([](double, double hi) { return hi > 0.5; });
  auto inside = [](const std::array<double, 6>& box, const double p[3])
  {
    return box[0] <= p[0] && p[0] <= box[1] && box[2] <= p[1] && p[1] <= box[3] && box[4] <= p[2] &&
      p[2] <= box[5];
  };
  for (int budget : { 1000, 20, 1 })
  {
    const auto hull = bricks.Hull(occupancy, dims, budget);
    if (hull.empty() || (budget > 1 && static_cast<int>(hull.size()) > budget))
    {
      return Fail("brick hull: no boxes, or over the budget");
    }
    // Every visible brick's span (its corners and centre) lies in one box.
    for (int bk = 0; bk < bricks.Bricks[2]; ++bk)
    {
      for (int bj = 0; bj < bricks.Bricks[1]; ++bj)
      {
        for (int bi = 0; bi < bricks.Bricks[0]; ++bi)
        {
          const size_t b =
            (static_cast<size_t>(bk) * bricks.Bricks[1] + bj) * bricks.Bricks[0] + bi;
          if (!occupancy[b])
          {
            continue;
          }
          const double lo[3] = { 4.0 * bi, 4.0 * bj, 4.0 * bk };
          const double hi[3] = { std::min(4.0 * bi + 4, dims[0] - 1.0),
            std::min(4.0 * bj + 4, dims[1] - 1.0), std::min(4.0 * bk + 4, dims[2] - 1.0) };
          for (int corner = 0; corner < 8; ++corner)
          {
            const double p[3] = { corner & 1 ? hi[0] : lo[0], corner & 2 ? hi[1] : lo[1],
              corner & 4 ? hi[2] : lo[2] };
            bool in = false;
            for (const auto& box : hull)
            {
              in = in || inside(box, p);
            }
            if (!in)
            {
              return Fail("brick hull: a visible brick outside every box");
            }
          }
        }
      }
    }
    // The finest hull leaves the empty corners out: a point in an empty corner brick is in
    // no box.
    const double corner[3] = { 1.0, 1.0, 1.0 };
    for (const auto& box : hull)
    {
      if (budget == 1000 && inside(box, corner))
      {
        return Fail("brick hull: an empty corner covered by the finest hull");
      }
    }
    if (budget == 1 && hull.size() != 1)
    {
      return Fail("brick hull: budget 1 is one box");
    }
  }
  if (!bricks.Hull(std::vector<unsigned char>(occupancy.size(), 0), dims, 10).empty())
  {
    return Fail("brick hull: boxes where nothing is visible");
  }
  // A line of voxels: flat axes get half a voxel either side, so that the box has faces.
  const int line[3] = { 1, 1, 20 };
  const std::vector<float> ones(20, 1.0f);
  bricks.Compute(ones.data(), line, 8);
  const auto lineHull =
    bricks.Hull(bricks.Occupancy([](double, double hi) { return hi > 0.5; }), line, 10);
  if (lineHull.size() != 3 ||
    lineHull[0] != std::array<double, 6>{ { -0.5, 0.5, -0.5, 0.5, 0, 8 } } ||
    lineHull[2] != std::array<double, 6>{ { -0.5, 0.5, -0.5, 0.5, 16, 19 } })
  {
    return Fail("brick hull: a line of voxels");
  }
  return 0;
}

// The time-series policy: still data drawn in full, a playback light until a step settles,
// the next edit after a still step in full again; extra passes of a frame not counted.
int TestTimeSeriesPolicy()
{
  vdls::TimeSeriesPolicy policy;
  policy.SetSettleFrames(3);
  std::uint64_t time = 10;
  auto version = [&](std::uint64_t t) { return vdls::TimeSeriesPolicy::Version{ &policy, t }; };
  // The first data, several frames: full.
  for (int f = 0; f < 5; ++f)
  {
    if (policy.Frame(version(time)))
    {
      return Fail("time series: the first data drawn light");
    }
  }
  // One edit after still data: full from its first frame.
  if (policy.Frame(version(++time)) || policy.GetPlayback())
  {
    return Fail("time series: a single edit taken for a playback");
  }
  // A step every frame (the edit above was the first): light.
  int light = 0;
  for (int step = 0; step < 10; ++step)
  {
    light += policy.Frame(version(++time)) ? 1 : 0;
  }
  if (light != 10 || !policy.GetPlayback() || policy.GetNumberOfLightFrames() != 10)
  {
    return Fail("time series: a step every frame is not drawn light");
  }
  // A selection pass of the same frame: light, not counted.
  if (!policy.Frame(version(time), false) || policy.GetFramesOfVersion() != 1)
  {
    return Fail("time series: a further pass counted as a frame");
  }
  // Two frames a step: still light.
  for (int step = 0; step < 4; ++step)
  {
    ++time;
    if (!policy.Frame(version(time)) || !policy.Frame(version(time)))
    {
      return Fail("time series: two frames a step not drawn light");
    }
  }
  // The data stays: the third frame is full, and so are the next ones.
  if (policy.Frame(version(time)) || policy.Frame(version(time)))
  {
    return Fail("time series: still data not drawn in full after SettleFrames frames");
  }
  // The next step after a settled one: full from its first frame.
  if (policy.Frame(version(++time)))
  {
    return Fail("time series: the step after still data drawn light");
  }
  // Another array with the same time is another version.
  policy.Frame(vdls::TimeSeriesPolicy::Version{ &light, time });
  if (policy.GetNumberOfVersions() != 1 + 1 + 10 + 4 + 1 + 1)
  {
    return Fail("time series: versions miscounted");
  }
  // Settle frames 1: never light.
  policy.SetSettleFrames(1);
  policy.Reset();
  for (int step = 0; step < 5; ++step)
  {
    if (policy.Frame(version(++time)))
    {
      return Fail("time series: SettleFrames 1 drew a frame light");
    }
  }
  return 0;
}

// The error model on analytic volumes: a constant is integrated exactly with pre-integration
// (its tail included) and not by point samples (which leave the tail out); a ramp through an
// opacity spike converges with the sample distance, pre-integration ahead; Largest() keeps
// the target.
struct RampSampler
{
  double Slope = 0.0, Offset = 0.5;
  double Value(const double p[3]) const { return this->Offset + this->Slope * p[2]; }
  void Gradient(const double*, double g[3]) const
  {
    g[0] = g[1] = 0.0;
    g[2] = this->Slope;
  }
};

int TestErrorModel()
{
  vdls::ErrorModel model;
  const int entries = 201;
  for (int e = 0; e < entries; ++e)
  {
    const double x = e / (entries - 1.0);
    const double a = std::abs(x - 0.5) < 0.02 ? 0.8 : 0.02;
    model.Rgba.insert(model.Rgba.end(), { 1.0, x, 0.2, a });
  }
  model.Shade = true;
  for (int r = 0; r < 16; ++r)
  {
    vdls::ErrorModel::Ray ray;
    ray.Entry = { { 0.0, 0.0, 0.0 } };
    ray.Length = 10.0 + 0.37 * r; // tails of every length
    model.Rays.push_back(ray);
  }
  model.Rays.emplace_back(); // a background pixel
  model.FloorPSNR = 200.0;
  RampSampler constant;
  constant.Offset = 0.3; // faint: the tail shows
  model.Converge(constant);
  const double pointConstant = model.Estimate(constant, 1.0, false);
  const double preConstant = model.Estimate(constant, 1.0, true);
  if (!(preConstant > 90.0) || !(pointConstant < preConstant - 20.0))
  {
    std::cerr << "constant: point " << pointConstant << " dB, pre-integrated " << preConstant
              << " dB\n";
    return Fail("error model: a constant volume");
  }
  RampSampler ramp;
  ramp.Slope = 0.1;
  ramp.Offset = 0.02;
  model.Converge(ramp);
  double previous = 0.0;
  for (double d : { 2.0, 1.0, 0.5, 0.25 })
  {
    const double point = model.Estimate(ramp, d, false), pre = model.Estimate(ramp, d, true);
    if (!(point > previous) || !(pre > point + 3.0))
    {
      std::cerr << "ramp at " << d << ": point " << point << " dB, pre-integrated " << pre
                << " dB\n";
      return Fail("error model: the ramp does not converge, or pre-integration is not ahead");
    }
    previous = point;
  }
  double estimate = 0.0;
  const double d = vdls::ErrorModel::Largest(
    [&](double x) { return model.Estimate(ramp, x, false); }, 30.0, 0.05, 4.0, estimate);
  if (!(estimate >= 30.0) || !(model.Estimate(ramp, 1.2 * d, false) < 30.0 + 1.0))
  {
    return Fail("error model: Largest() does not keep the target");
  }
  return 0;
}

int TestVDLSPureAlgorithms(int, char*[])
{
  if (TestErrorModel())
  {
    return 1;
  }
  if (TestVolumeClip() || TestReduction() || TestUncoveredBricks() || TestBricks() ||
    TestBrickHull() || TestTimeSeriesPolicy() || TestPartitions())
  {
    return 1;
  }
  // Quadtree: a uniform 64x64 screen with leaves of 8 merges into one root.
  std::vector<float> flat(64 * 64, 10.0f);
  auto nodes = vdls::BuildScreenQuadtree(flat, 64, 64, { { 0, 0 } }, 8, 4);
  if (nodes.size() != 1 || nodes[0].LMSP != 10 || nodes[0].Rect[2] != 64)
  {
    return Fail("uniform screen did not merge into one node");
  }
  // Threshold 0 never merges: 64 leaves.
  nodes = vdls::BuildScreenQuadtree(flat, 64, 64, { { 0, 0 } }, 8, 0);
  if (nodes.size() != 64)
  {
    return Fail("threshold 0 merged");
  }
  // Random counts, odd sizes, an origin: exact cover, LMSP bounds, fewer fragment-layers than
  // drawing the whole screen for the global maximum.
  std::mt19937 rng(3);
  for (int trial = 0; trial < 20; ++trial)
  {
    const int w = 1 + rng() % 150, h = 1 + rng() % 90;
    std::vector<float> counts(w * h);
    float maxCount = 0;
    for (int y = 0; y < h; ++y)
    {
      for (int x = 0; x < w; ++x)
      {
        const double r = std::hypot(x - w / 2.0, y - h / 2.0);
        counts[y * w + x] = r < w / 3.0 ? std::floor(100 - r + rng() % 3) : 0.0f;
        maxCount = std::max(maxCount, counts[y * w + x]);
      }
    }
    for (int leaf : { 1, 4, 16, 32 })
    {
      for (int threshold : { 0, 5, 1000 })
      {
        nodes = vdls::BuildScreenQuadtree(counts, w, h, { { 0, 0 } }, leaf, threshold);
        if (!Covers(nodes, counts, w, h))
        {
          return Fail("quadtree does not cover the rays exactly");
        }
        if (vdls::QuadtreeFragmentLayers(nodes) > double(w) * h * maxCount + 1e-9)
        {
          return Fail("quadtree costs more than the bounding screen");
        }
      }
    }
    // Active rectangles shrink with the layer.
    nodes = vdls::BuildScreenQuadtree(counts, w, h, { { 0, 0 } }, 8, 5);
    if (vdls::ActiveRects(nodes, 0).size() < vdls::ActiveRects(nodes, 90).size() ||
      !vdls::ActiveRects(nodes, static_cast<int>(maxCount)).empty())
    {
      return Fail("active rectangles");
    }
  }
  // An origin shifts the rectangles.
  nodes = vdls::BuildScreenQuadtree(flat, 64, 64, { { 10, 20 } }, 8, 4);
  if (nodes[0].Rect[0] != 10 || nodes[0].Rect[1] != 20 || nodes[0].Rect[3] != 84)
  {
    return Fail("origin");
  }

  // Ray frame: a 10x20x30 box, spacing (1, 2, 0.5), seen from +z.
  const int extent[6] = { 0, 9, 0, 19, 0, 29 };
  vdls::Box box = vdls::PaddedIndexBox(extent);
  const int slab[6] = { 0, 9, 0, 0, 0, 29 };
  vdls::Box padded = vdls::PaddedIndexBox(slab);
  if (padded[2] != -0.5 || padded[3] != 0.5 || box[1] != 9.0)
  {
    return Fail("padded box");
  }
  const glm::dmat4 indexToWorld = glm::scale(glm::dmat4(1.0), glm::dvec3(1.0, 2.0, 0.5));
  const glm::dmat4 view =
    glm::lookAt(glm::dvec3(4.5, 19, 60), glm::dvec3(4.5, 19, 7.25), glm::dvec3(0, 1, 0));
  const glm::dmat4 proj = glm::perspective(glm::radians(30.0), 1.0, 1.0, 200.0);
  vdls::RayFrame frame;
  if (!frame.Set(indexToWorld, view, proj, box))
  {
    return Fail("frame");
  }
  const double diag = std::sqrt(9.0 * 9 + 38.0 * 38 + 14.5 * 14.5);
  if (std::abs(frame.WorldDiagonal(box) - diag) > 1e-9)
  {
    return Fail("world diagonal");
  }
  if (frame.MaximumSamples(box, 0.5, 1 << 20) != static_cast<int>(std::floor(diag / 0.5)) + 1)
  {
    return Fail("maximum samples");
  }
  auto rect = frame.ProjectBox(box, 200, 200);
  if (!(rect[0] > 0 && rect[2] < 200 && rect[0] < 100 && rect[2] > 100))
  {
    return Fail("projected box");
  }
  // Far origin: the same frame translated by 1e7 projects identically.
  const glm::dvec3 far(1e7, -3e6, 5e6);
  vdls::RayFrame farFrame;
  farFrame.Set(glm::translate(glm::dmat4(1.0), far) * indexToWorld,
    view * glm::translate(glm::dmat4(1.0), -far), proj, box);
  if (farFrame.ProjectBox(box, 200, 200) != rect)
  {
    return Fail("far origin changes the projection");
  }
  const glm::dmat4 d = farFrame.IndexToClip - frame.IndexToClip;
  for (int c = 0; c < 4; ++c)
  {
    for (int r = 0; r < 4; ++r)
    {
      if (std::abs(d[c][r]) > 1e-6)
      {
        return Fail("far origin: composed matrix differs");
      }
    }
  }
  // Eye inside: the whole viewport.
  vdls::RayFrame inside;
  inside.Set(indexToWorld,
    glm::lookAt(glm::dvec3(4.5, 19, 7), glm::dvec3(4.5, 19, 0), glm::dvec3(0, 1, 0)), proj, box);
  if (inside.ProjectBox(box, 50, 40) != std::array<int, 4>{ { 0, 0, 50, 40 } })
  {
    return Fail("eye inside the box");
  }
  // Samples on a segment and incremental drift (the reason positions are direct).
  if (vdls::SamplesOnSegment(0, 10, 1) != 11 || vdls::SamplesOnSegment(5, 4, 1) != 0)
  {
    return Fail("samples on segment");
  }
  const double drift = vdls::IncrementalDrift(
    glm::dvec3(100.3, 200.7, 50.1), glm::dvec3(0.0013, 0.0021, 0.0007), 5000);
  std::cout << "incremental drift after 5000 float steps: " << drift << " voxels\n";
  if (!(drift > 1e-4) || vdls::IncrementalDrift(glm::dvec3(1), glm::dvec3(0.5), 4) != 0.0)
  {
    return Fail("incremental drift");
  }
  // Gradient atlas: exact value and central-difference gradient, by trilinear reads, in
  // every visible brick (partial bricks at the far faces included), for floats in texture
  // units and for bytes (byte units as Half16; quantised per brick as Short10).
  {
    const int dims[3] = { 13, 10, 9 };
    std::mt19937 rng(11);
    std::vector<float> f(13 * 10 * 9);
    std::vector<unsigned char> bytes(f.size());
    for (size_t i = 0; i < f.size(); ++i)
    {
      f[i] = std::uniform_real_distribution<float>(0.0f, 1.0f)(rng);
      bytes[i] = static_cast<unsigned char>(rng() % 256);
    }
    const double ef = AtlasError(f, dims, 4, 1.0, false);
    const double eb = AtlasError(bytes, dims, 4, 1.0 / 255.0, false);
    const double ec = AtlasError(bytes, dims, 4, 1.0 / 255.0, true);
    // Short10 for floats (16-bit and float data, in texture units): 65535 levels of the
    // value, 1023 of each gradient component over the brick's ranges (about 1 and 1).
    const double efc = AtlasError(f, dims, 4, 1.0, true);
    const double efcr = AtlasError(f, dims, 4, 1.0, true, true);
    std::cout << "gradient atlas: largest error " << efc << " (Short10, floats in [0, 1]), " << efcr
              << " refreshed\n";
    if (!(efc <= 0.51 / 1023.0) || !(efc > 1e-6) || !(efcr <= 0.51 / 1023.0))
    {
      return Fail("gradient atlas: Short10 of floats");
    }
    // A NaN cannot be quantised: that atlas is exact (Float32) instead; without it, Short10.
    {
      std::vector<unsigned char> all(4 * 3 * 3, 255);
      vdls::GradientAtlas atlas;
      std::vector<float> g = f;
      if (!atlas.Build(g.data(), dims, 4, all, 256, true) ||
        atlas.Format != vdls::GradientAtlas::Short10 || atlas.PageFloats() != 8 ||
        atlas.BytesPerTexel() != 6)
      {
        return Fail("gradient atlas: Short10 of finite floats");
      }
      g[5 * 13 * 10 + 4 * 13 + 6] = std::numeric_limits<float>::quiet_NaN();
      if (!atlas.Build(g.data(), dims, 4, all, 256, true) ||
        atlas.Format != vdls::GradientAtlas::Float32 || atlas.PageFloats() != 4)
      {
        return Fail("gradient atlas: a NaN does not give the exact atlas");
      }
    }
    // Smooth bytes (small ranges of differences per brick): finer Short10 scales.
    std::vector<unsigned char> smooth(bytes.size());
    for (size_t i = 0; i < smooth.size(); ++i)
    {
      smooth[i] = static_cast<unsigned char>(100 + bytes[i] / 5);
    }
    const double es = AtlasError(smooth, dims, 4, 1.0 / 255.0, true);
    const double er = AtlasError(f, dims, 4, 1.0, false, true);
    const double erc = AtlasError(smooth, dims, 4, 1.0 / 255.0, true, true);
    std::cout << "gradient atlas refreshed after a visibility change: largest error " << er
              << " (Float32), " << erc << " (Short10, smooth bytes)\n";
    // Smooth bytes: 100 .. 151, each gradient component over at most 51 bytes (0.2 in
    // texture units): half a level of 0.2 / 1023 off at most.
    const double smoothBound = 0.51 * 0.2 / 1023.0;
    if (!(er < 1e-5) || !(erc <= smoothBound))
    {
      return Fail("gradient atlas refresh");
    }
    std::cout << "gradient atlas: largest error " << ef << " (Float32), " << eb << " (Half16), "
              << ec << " (Short10, random bytes), " << es << " (Short10, smooth bytes)\n";
    // Short10: half a level of the brick's gradient range over 1023 levels off at most, the
    // range at most 255 bytes (1 in texture units) for random bytes.
    if (!(ef < 1e-5) || !(eb < 1e-5) || !(ec <= 0.51 / 1023.0) || !(ec > 1e-5) ||
      !(es <= smoothBound))
    {
      return Fail("gradient atlas against on-the-fly central differences");
    }
    vdls::GradientAtlas tooBig;
    const std::vector<unsigned char> all(4 * 3 * 3, 255);
    if (tooBig.Build(f.data(), dims, 4, all, 8))
    {
      return Fail("gradient atlas beyond the texture size limit");
    }
  }
  std::cout << "TestVDLSPureAlgorithms passed\n";
  return 0;
}
