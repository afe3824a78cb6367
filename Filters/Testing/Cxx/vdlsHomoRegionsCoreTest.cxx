// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   vdlsHomoRegionsCoreTest.cxx
 * @brief  Standalone test of the homo-region core (vdlsHomoRegions.h); no test framework.
 *
 * Checks ComputeHomoRegions() against an independent brute force (bucketing written out from the
 * documented formula, then a BFS flood fill with 6-connectivity per unvisited voxel) on random
 * volumes of all ten scalar kinds, many shapes and extent origins, noisy / layered / blobby /
 * constant data, NaN and Inf; checks bucket boxes, the visibility helpers and the box query
 * (budget, disjointness, conservative coverage, covered-voxel count); checks the brick-cut
 * regions (ComputeBrickRegions()) brick by brick against the same bucketing and their box
 * query's coverage; then prints timings and peak extra memory of both on a 197x233x189 volume
 * (informational, not asserted).
 *
 * Returns 0 when every check passed, 1 otherwise; each failure is printed.
 */

#include "vdlsHomoRegions.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <new>
#include <random>
#include <string>
#include <type_traits>
#include <vector>

//------------------------------------------------------------------------------
// Heap tracking (global operator new/delete replacement) for the peak-memory report.
namespace
{
std::size_t LiveBytes = 0;
std::size_t PeakBytes = 0;
constexpr std::size_t HeaderBytes = 16;

void* TrackedAlloc(std::size_t n)
{
  void* p = std::malloc(n + HeaderBytes);
  if (!p)
  {
    throw std::bad_alloc();
  }
  *static_cast<std::size_t*>(p) = n;
  LiveBytes += n;
  PeakBytes = std::max(PeakBytes, LiveBytes);
  return static_cast<char*>(p) + HeaderBytes;
}

void TrackedFree(void* p) noexcept
{
  if (!p)
  {
    return;
  }
  char* base = static_cast<char*>(p) - HeaderBytes;
  LiveBytes -= *reinterpret_cast<std::size_t*>(base);
  std::free(base);
}
} // namespace

void* operator new(std::size_t n)
{
  return TrackedAlloc(n);
}
void* operator new[](std::size_t n)
{
  return TrackedAlloc(n);
}
void operator delete(void* p) noexcept
{
  TrackedFree(p);
}
void operator delete[](void* p) noexcept
{
  TrackedFree(p);
}
void operator delete(void* p, std::size_t) noexcept
{
  TrackedFree(p);
}
void operator delete[](void* p, std::size_t) noexcept
{
  TrackedFree(p);
}

namespace
{

using vdls::HomoRegionOptions;
using vdls::HomoRegionSet;
using vdls::HomoRegionStatus;
using vdls::ScalarKind;

//------------------------------------------------------------------------------
int Failures = 0;
long long Checks = 0;

void Fail(const std::string& context, const std::string& what)
{
  ++Failures;
  if (Failures <= 60)
  {
    std::printf("FAIL [%s] %s\n", context.c_str(), what.c_str());
  }
}

#define EXPECT(ctx, cond)                                                                          \
  do                                                                                               \
  {                                                                                                \
    ++Checks;                                                                                      \
    if (!(cond))                                                                                   \
    {                                                                                              \
      Fail(ctx, std::string(#cond) + " (line " + std::to_string(__LINE__) + ")");                  \
    }                                                                                              \
  } while (0)

//------------------------------------------------------------------------------
template <typename T>
struct Traits;
#define VDLS_TEST_TRAITS(type, kind, label)                                                        \
  template <>                                                                                      \
  struct Traits<type>                                                                              \
  {                                                                                                \
    static constexpr ScalarKind Kind = ScalarKind::kind;                                           \
    static const char* Name() { return label; }                                                    \
  }
VDLS_TEST_TRAITS(std::int8_t, Int8, "int8");
VDLS_TEST_TRAITS(std::uint8_t, UInt8, "uint8");
VDLS_TEST_TRAITS(std::int16_t, Int16, "int16");
VDLS_TEST_TRAITS(std::uint16_t, UInt16, "uint16");
VDLS_TEST_TRAITS(std::int32_t, Int32, "int32");
VDLS_TEST_TRAITS(std::uint32_t, UInt32, "uint32");
VDLS_TEST_TRAITS(std::int64_t, Int64, "int64");
VDLS_TEST_TRAITS(std::uint64_t, UInt64, "uint64");
VDLS_TEST_TRAITS(float, Float32, "float");
VDLS_TEST_TRAITS(double, Float64, "double");

struct Volume
{
  int Dims[3];
  int Origin[3];
  std::size_t Size() const { return static_cast<std::size_t>(Dims[0]) * Dims[1] * Dims[2]; }
};

//------------------------------------------------------------------------------
// Independent reference.
struct RefRegion
{
  int Bucket = 0;
  std::array<int, 6> Extent{};
  std::int64_t Count = 0;
  double Min = 0.0;
  double Max = 0.0;

  bool operator==(const RefRegion& o) const
  {
    return Bucket == o.Bucket && Extent == o.Extent && Count == o.Count && Min == o.Min &&
      Max == o.Max;
  }
  bool operator<(const RefRegion& o) const
  {
    if (Bucket != o.Bucket)
      return Bucket < o.Bucket;
    if (Extent != o.Extent)
      return Extent < o.Extent;
    if (Count != o.Count)
      return Count < o.Count;
    if (Min != o.Min)
      return Min < o.Min;
    return Max < o.Max;
  }
};

struct RefResult
{
  bool ValueMode = false;
  int N = 0;
  double Lo = 0.0;
  double Hi = 0.0;
  std::vector<int> Buckets; // per voxel, -1 non-finite
  std::vector<RefRegion> Regions;
  std::vector<std::int32_t> Labels;
};

template <typename T>
RefResult Reference(const std::vector<T>& v, const Volume& vol, const HomoRegionOptions& opt)
{
  RefResult ref;
  const std::size_t n = vol.Size();
  ref.ValueMode = std::is_integral<T>::value && sizeof(T) == 1 && !opt.ForceRangeBuckets;
  ref.Buckets.assign(n, -1);
  if (ref.ValueMode)
  {
    ref.N = 256;
    ref.Lo = static_cast<double>(std::numeric_limits<T>::min());
    ref.Hi = ref.Lo + 255;
    for (std::size_t i = 0; i < n; ++i)
    {
      ref.Buckets[i] = static_cast<int>(v[i]) - static_cast<int>(std::numeric_limits<T>::min());
    }
  }
  else
  {
    bool any = false;
    double lo = 0.0;
    double hi = 0.0;
    for (std::size_t i = 0; i < n; ++i)
    {
      const double x = static_cast<double>(v[i]);
      if (std::isfinite(x))
      {
        lo = any ? std::min(lo, x) : x;
        hi = any ? std::max(hi, x) : x;
        any = true;
      }
    }
    if (opt.UseBucketRange)
    {
      lo = opt.BucketRange[0];
      hi = opt.BucketRange[1];
    }
    ref.N = opt.NumberOfBuckets;
    ref.Lo = lo;
    ref.Hi = hi;
    for (std::size_t i = 0; i < n; ++i)
    {
      const double x = static_cast<double>(v[i]);
      if (!std::isfinite(x))
      {
        continue;
      }
      if (hi == lo)
      {
        ref.Buckets[i] = 0;
        continue;
      }
      double t = std::floor((x - lo) * ref.N / (hi - lo));
      t = std::max(0.0, std::min(static_cast<double>(ref.N - 1), t));
      ref.Buckets[i] = static_cast<int>(t);
    }
  }

  // BFS flood fill, 6-connectivity, seeds in scan order.
  const int nx = vol.Dims[0];
  const int ny = vol.Dims[1];
  const int nz = vol.Dims[2];
  ref.Labels.assign(n, -1);
  std::vector<std::size_t> queue;
  for (std::size_t seed = 0; seed < n; ++seed)
  {
    if (ref.Buckets[seed] < 0 || ref.Labels[seed] >= 0)
    {
      continue;
    }
    const int id = static_cast<int>(ref.Regions.size());
    const int b = ref.Buckets[seed];
    RefRegion r;
    r.Bucket = b;
    r.Extent = { { nx, -1, ny, -1, nz, -1 } };
    r.Min = std::numeric_limits<double>::infinity();
    r.Max = -r.Min;
    queue.clear();
    queue.push_back(seed);
    ref.Labels[seed] = id;
    for (std::size_t head = 0; head < queue.size(); ++head)
    {
      const std::size_t idx = queue[head];
      const int i = static_cast<int>(idx % nx);
      const int j = static_cast<int>((idx / nx) % ny);
      const int k = static_cast<int>(idx / (static_cast<std::size_t>(nx) * ny));
      r.Extent[0] = std::min(r.Extent[0], i);
      r.Extent[1] = std::max(r.Extent[1], i);
      r.Extent[2] = std::min(r.Extent[2], j);
      r.Extent[3] = std::max(r.Extent[3], j);
      r.Extent[4] = std::min(r.Extent[4], k);
      r.Extent[5] = std::max(r.Extent[5], k);
      ++r.Count;
      r.Min = std::min(r.Min, static_cast<double>(v[idx]));
      r.Max = std::max(r.Max, static_cast<double>(v[idx]));
      const int nb[6][3] = { { -1, 0, 0 }, { 1, 0, 0 }, { 0, -1, 0 }, { 0, 1, 0 }, { 0, 0, -1 },
        { 0, 0, 1 } };
      for (const auto& d : nb)
      {
        const int a = i + d[0];
        const int c = j + d[1];
        const int e = k + d[2];
        if (a < 0 || c < 0 || e < 0 || a >= nx || c >= ny || e >= nz)
        {
          continue;
        }
        const std::size_t q = static_cast<std::size_t>(a) +
          static_cast<std::size_t>(nx) *
            (static_cast<std::size_t>(c) + static_cast<std::size_t>(ny) * e);
        if (ref.Labels[q] < 0 && ref.Buckets[q] == b)
        {
          ref.Labels[q] = id;
          queue.push_back(q);
        }
      }
    }
    for (int a = 0; a < 3; ++a)
    {
      r.Extent[2 * a] += vol.Origin[a];
      r.Extent[2 * a + 1] += vol.Origin[a];
    }
    ref.Regions.push_back(r);
  }
  return ref;
}

std::vector<RefRegion> ToRef(const HomoRegionSet& s)
{
  std::vector<RefRegion> out(s.GetNumberOfRegions());
  for (std::size_t r = 0; r < out.size(); ++r)
  {
    out[r].Bucket = s.Bucket[r];
    out[r].Extent = s.Extent[r];
    out[r].Count = s.VoxelCount[r];
    out[r].Min = s.ValueRange[r][0];
    out[r].Max = s.ValueRange[r][1];
  }
  return out;
}

std::string Describe(const RefRegion& r)
{
  char buf[256];
  std::snprintf(buf, sizeof(buf), "b=%d ext=[%d %d %d %d %d %d] n=%lld range=[%.17g %.17g]",
    r.Bucket, r.Extent[0], r.Extent[1], r.Extent[2], r.Extent[3], r.Extent[4], r.Extent[5],
    static_cast<long long>(r.Count), r.Min, r.Max);
  return buf;
}

//------------------------------------------------------------------------------
// Box query checks.
/**
 * Checks budget, disjointness, extent containment, covered count and that every voxel for which
 * mustCover() holds lies in a box. mustCover(voxelIndex).
 */
template <typename MustCover>
void CheckBoxes(const std::string& ctx, const Volume& vol, const vdls::VisibleBoxSet& boxes,
  int budget, MustCover mustCover)
{
  EXPECT(ctx, static_cast<int>(boxes.Boxes.size()) <= std::max(1, budget));
  const std::size_t n = vol.Size();
  std::vector<std::uint8_t> cover(n, 0);
  std::int64_t sum = 0;
  for (const auto& b : boxes.Boxes)
  {
    EXPECT(ctx, b[0] <= b[1] && b[2] <= b[3] && b[4] <= b[5]);
    EXPECT(ctx, b[0] >= vol.Origin[0] && b[1] < vol.Origin[0] + vol.Dims[0]);
    EXPECT(ctx, b[2] >= vol.Origin[1] && b[3] < vol.Origin[1] + vol.Dims[1]);
    EXPECT(ctx, b[4] >= vol.Origin[2] && b[5] < vol.Origin[2] + vol.Dims[2]);
    for (int k = std::max(b[4], vol.Origin[2]);
         k <= std::min(b[5], vol.Origin[2] + vol.Dims[2] - 1); ++k)
    {
      for (int j = std::max(b[2], vol.Origin[1]);
           j <= std::min(b[3], vol.Origin[1] + vol.Dims[1] - 1); ++j)
      {
        for (int i = std::max(b[0], vol.Origin[0]);
             i <= std::min(b[1], vol.Origin[0] + vol.Dims[0] - 1); ++i)
        {
          const std::size_t idx = static_cast<std::size_t>(i - vol.Origin[0]) +
            static_cast<std::size_t>(vol.Dims[0]) *
              (static_cast<std::size_t>(j - vol.Origin[1]) +
                static_cast<std::size_t>(vol.Dims[1]) * (k - vol.Origin[2]));
          if (cover[idx] < 255)
          {
            ++cover[idx];
          }
          ++sum;
        }
      }
    }
  }
  EXPECT(ctx, sum == boxes.CoveredVoxels);
  bool disjoint = true;
  bool covered = true;
  for (std::size_t idx = 0; idx < n; ++idx)
  {
    disjoint = disjoint && cover[idx] <= 1;
    if (mustCover(idx) && cover[idx] == 0)
    {
      covered = false;
    }
  }
  EXPECT(ctx, disjoint);
  EXPECT(ctx, covered);
  EXPECT(ctx, boxes.CoveredVoxels >= boxes.VisibleVoxels);
}

/** Runs visibility and box queries for several transfer functions on one labelled volume. */
template <typename T>
void CheckQueries(const std::string& ctx, const std::vector<T>& v, const Volume& vol,
  const HomoRegionSet& set, const std::vector<std::int32_t>& labels)
{
  const std::size_t n = vol.Size();
  const double lo = set.DataRange[0];
  const double hi = set.DataRange[1];
  const double w = hi - lo;
  const double mid = lo + 0.5 * w;
  struct Tf
  {
    const char* Name;
    vdls::OpacityFunction F;
  };
  const Tf functions[] = {
    { "zero", [](double) { return 0.0; } },
    { "one", [](double) { return 1.0; } },
    { "step", [=](double x) { return x >= lo + 0.6 * w ? 0.7 : 0.0; } },
    { "band", [=](double x) { return std::fabs(x - mid) <= 0.15 * w ? 1.0 : 0.0; } },
  };
  const std::size_t regions = set.GetNumberOfRegions();
  const bool exact = vdls::IsIntegerKind(set.Kind) && w <= 65535.0;

  for (const Tf& tf : functions)
  {
    const std::string c = ctx + " tf=" + tf.Name;
    const std::vector<std::uint8_t> vis = vdls::ComputeVisibleRegions(set, tf.F);
    EXPECT(c, vis.size() == regions);
    if (vis.size() != regions)
    {
      continue;
    }
    // Voxel-level truth: a region must be visible when one of its voxels has positive opacity.
    std::vector<std::uint8_t> truth(regions, 0);
    for (std::size_t i = 0; i < n; ++i)
    {
      if (labels[i] >= 0 && tf.F(static_cast<double>(v[i])) > 0.0)
      {
        truth[labels[i]] = 1;
      }
    }
    bool conservative = true;
    for (std::size_t r = 0; r < regions; ++r)
    {
      conservative = conservative && (!truth[r] || vis[r]);
    }
    EXPECT(c, conservative);
    if (exact && regions > 0)
    {
      // Exact mode: visible iff some integer of [min, max] has positive opacity.
      const std::int64_t span = static_cast<std::int64_t>(w) + 1;
      std::vector<std::int64_t> prefix(span + 1, 0);
      for (std::int64_t x = 0; x < span; ++x)
      {
        prefix[x + 1] = prefix[x] + (tf.F(lo + static_cast<double>(x)) > 0.0 ? 1 : 0);
      }
      bool same = true;
      for (std::size_t r = 0; r < regions; ++r)
      {
        const std::int64_t a = static_cast<std::int64_t>(set.ValueRange[r][0] - lo);
        const std::int64_t b = static_cast<std::int64_t>(set.ValueRange[r][1] - lo);
        same = same && ((prefix[b + 1] > prefix[a]) == (vis[r] != 0));
      }
      EXPECT(c, same);
    }
    if (std::string(tf.Name) == "zero")
    {
      EXPECT(c, std::count(vis.begin(), vis.end(), 1) == 0);
    }
    if (std::string(tf.Name) == "one")
    {
      EXPECT(c, std::count(vis.begin(), vis.end(), 1) == static_cast<long>(regions));
    }
    // Single-valued regions are always decided exactly.
    bool singles = true;
    for (std::size_t r = 0; r < regions; ++r)
    {
      if (set.ValueRange[r][0] == set.ValueRange[r][1])
      {
        singles = singles && ((tf.F(set.ValueRange[r][0]) > 0.0) == (vis[r] != 0));
      }
    }
    EXPECT(c, singles);

    // Bucket-level visibility is conservative too.
    const std::vector<std::uint8_t> vb = vdls::ComputeVisibleBuckets(set, tf.F);
    EXPECT(c, static_cast<int>(vb.size()) == set.NumberOfBuckets);
    const std::vector<std::uint8_t> vr = vdls::VisibleRegionsFromBuckets(set, vb);
    bool bucketConservative = vr.size() == regions;
    for (std::size_t r = 0; r < regions && bucketConservative; ++r)
    {
      bucketConservative = !truth[r] || vr[r];
    }
    EXPECT(c, bucketConservative);
    if (set.ValueBuckets)
    {
      bool exactBuckets = true;
      for (int b = 0; b < set.NumberOfBuckets; ++b)
      {
        const double x = set.BucketLo + b;
        const bool expected = x >= lo && x <= hi && tf.F(x) > 0.0;
        exactBuckets = exactBuckets && (expected == (vb[b] != 0));
      }
      EXPECT(c, exactBuckets);
    }

    std::int64_t visibleVoxels = 0;
    std::int64_t visibleRegions = 0;
    for (std::size_t r = 0; r < regions; ++r)
    {
      if (vis[r])
      {
        visibleVoxels += set.VoxelCount[r];
        ++visibleRegions;
      }
    }
    for (int budget : { 1, 2, 7, 64, 512, 100000 })
    {
      const std::string cb = c + " budget=" + std::to_string(budget);
      const vdls::VisibleBoxSet boxes = vdls::ComputeVisibleBoxes(set, vis, budget);
      EXPECT(cb, boxes.VisibleVoxels == visibleVoxels);
      EXPECT(cb, boxes.NumberOfVisibleRegions == visibleRegions);
      EXPECT(cb, (visibleRegions == 0) == boxes.Boxes.empty());
      CheckBoxes(cb, vol, boxes, budget,
        [&](std::size_t idx) { return labels[idx] >= 0 && vis[labels[idx]] != 0; });
      if (std::string(tf.Name) == "one")
      {
        EXPECT(cb, boxes.VisibleVoxels == set.NumberOfFiniteVoxels);
      }
      if (budget == 1 && visibleRegions > 0)
      {
        EXPECT(cb, boxes.Boxes.size() == 1);
      }
    }
    // The same query on bucket boxes stays conservative.
    const HomoRegionSet bucketBoxes = vdls::ComputeBucketBoxes(set);
    const std::vector<std::uint8_t> visBuckets = vdls::ComputeVisibleRegions(bucketBoxes, tf.F);
    const vdls::VisibleBoxSet boxes = vdls::ComputeVisibleBoxes(bucketBoxes, visBuckets, 16);
    CheckBoxes(c + " bucket-boxes", vol, boxes, 16,
      [&](std::size_t idx) { return labels[idx] >= 0 && tf.F(static_cast<double>(v[idx])) > 0.0; });
  }
}

//------------------------------------------------------------------------------
/**
 * Brick-cut regions against the reference bucketing: per brick and bucket the box, count and
 * value range of its voxels, the same header as the regions', and box queries that cover every
 * voxel of positive opacity.
 */
template <typename T>
void CheckBrickRegions(const std::string& ctx0, const std::vector<T>& v, const Volume& vol,
  const HomoRegionOptions& options, const HomoRegionSet& set, const RefResult& ref, int brickSize,
  bool queries)
{
  const std::string ctx = ctx0 + " bricks=" + std::to_string(brickSize);
  std::vector<double> progress;
  HomoRegionOptions opt = options;
  opt.Progress = [&](double f) { progress.push_back(f); };
  const vdls::BrickRegionSet bs =
    vdls::ComputeBrickRegions(Traits<T>::Kind, v.data(), vol.Dims, vol.Origin, brickSize, opt);
  const HomoRegionSet& h = bs.Header;
  EXPECT(ctx, h.Status == HomoRegionStatus::Success);
  EXPECT(ctx, h.ValueBuckets == set.ValueBuckets && h.NumberOfBuckets == set.NumberOfBuckets);
  EXPECT(ctx, h.BucketLo == set.BucketLo && h.BucketHi == set.BucketHi);
  EXPECT(ctx, h.DataRange == set.DataRange && h.VolumeExtent == set.VolumeExtent);
  EXPECT(ctx, h.NumberOfFiniteVoxels == set.NumberOfFiniteVoxels);
  EXPECT(ctx, h.NumberOfNonFiniteVoxels == set.NumberOfNonFiniteVoxels);
  EXPECT(ctx, h.GetNumberOfRegions() == 0);
  EXPECT(ctx, !progress.empty() && progress.size() <= 102 && progress.back() == 1.0);
  EXPECT(ctx, std::is_sorted(progress.begin(), progress.end()));
  const int b = std::max(2, std::min(32, brickSize));
  EXPECT(ctx, bs.BrickSize == b);
  std::size_t bricks = 1;
  for (int a = 0; a < 3; ++a)
  {
    EXPECT(ctx, bs.Bricks[a] == (vol.Dims[a] + b - 1) / b);
    bricks *= static_cast<std::size_t>(bs.Bricks[a]);
  }
  EXPECT(ctx, bs.First.size() == bricks + 1 && bs.First.back() == bs.GetNumberOfEntries());
  EXPECT(ctx, bs.Box.size() == bs.GetNumberOfEntries());
  EXPECT(ctx, bs.VoxelCount.size() == bs.GetNumberOfEntries());
  EXPECT(ctx, bs.ValueLo.size() == (h.ValueBuckets ? 0 : bs.GetNumberOfEntries()));
  if (bs.First.size() != bricks + 1)
  {
    return;
  }
  // Brute force: per brick, its buckets in order of first voxel, with box, count and range.
  bool same = true;
  for (std::size_t c = 0; c < bricks && same; ++c)
  {
    const int at[3] = { static_cast<int>(c % bs.Bricks[0]),
      static_cast<int>(c / bs.Bricks[0] % bs.Bricks[1]),
      static_cast<int>(c / (static_cast<std::size_t>(bs.Bricks[0]) * bs.Bricks[1])) };
    std::vector<int> order;
    std::vector<RefRegion> per(static_cast<std::size_t>(std::max(ref.N, 1)));
    std::vector<bool> used(per.size(), false);
    for (int k = at[2] * b; k < std::min(vol.Dims[2], at[2] * b + b); ++k)
    {
      for (int j = at[1] * b; j < std::min(vol.Dims[1], at[1] * b + b); ++j)
      {
        for (int i = at[0] * b; i < std::min(vol.Dims[0], at[0] * b + b); ++i)
        {
          const std::size_t idx = static_cast<std::size_t>(i) +
            vol.Dims[0] * (static_cast<std::size_t>(j) + static_cast<std::size_t>(vol.Dims[1]) * k);
          const int bucket = ref.Buckets[idx];
          if (bucket < 0)
          {
            continue;
          }
          const int x[3] = { i + vol.Origin[0], j + vol.Origin[1], k + vol.Origin[2] };
          const double value = static_cast<double>(v[idx]);
          RefRegion& r = per[bucket];
          if (!used[bucket])
          {
            used[bucket] = true;
            order.push_back(bucket);
            r.Bucket = bucket;
            r.Extent = { { x[0], x[0], x[1], x[1], x[2], x[2] } };
            r.Min = r.Max = value;
          }
          for (int a = 0; a < 3; ++a)
          {
            r.Extent[2 * a] = std::min(r.Extent[2 * a], x[a]);
            r.Extent[2 * a + 1] = std::max(r.Extent[2 * a + 1], x[a]);
          }
          ++r.Count;
          r.Min = std::min(r.Min, value);
          r.Max = std::max(r.Max, value);
        }
      }
    }
    same = bs.First[c + 1] - bs.First[c] == order.size();
    for (std::size_t e = 0; e < order.size() && same; ++e)
    {
      const std::size_t entry = bs.First[c] + e;
      const RefRegion& r = per[order[e]];
      const std::array<double, 2> range = bs.GetEntryValueRange(entry);
      same = bs.Bucket[entry] == r.Bucket && bs.GetEntryExtent(c, entry) == r.Extent &&
        bs.VoxelCount[entry] == r.Count && range[0] <= r.Min && range[1] >= r.Max &&
        (!(range[0] < r.Min) || static_cast<float>(range[0]) == static_cast<float>(r.Min) ||
          std::nextafter(static_cast<float>(r.Min), -INFINITY) == static_cast<float>(range[0])) &&
        (!h.ValueBuckets || (range[0] == r.Min && range[1] == r.Max));
    }
  }
  EXPECT(ctx, same);
  if (!queries)
  {
    return;
  }
  const double lo = set.DataRange[0], w = set.DataRange[1] - set.DataRange[0];
  const double mid = lo + 0.5 * w;
  const vdls::OpacityFunction functions[] = {
    [](double) { return 0.0; },
    [](double) { return 1.0; },
    [=](double x) { return x >= lo + 0.6 * w ? 0.7 : 0.0; },
    [=](double x) { return std::fabs(x - mid) <= 0.15 * w ? 1.0 : 0.0; },
  };
  int f = 0;
  for (const auto& tf : functions)
  {
    for (int budget : { 1, 7, 512, 100000 })
    {
      const std::string cb = ctx + " tf=" + std::to_string(f) + " budget=" + std::to_string(budget);
      const vdls::VisibleBoxSet boxes = vdls::ComputeVisibleBoxes(bs, tf, budget);
      CheckBoxes(cb, vol, boxes, budget,
        [&](std::size_t idx)
        { return ref.Buckets[idx] >= 0 && tf(static_cast<double>(v[idx])) > 0.0; });
      if (f == 0)
      {
        EXPECT(cb, boxes.Boxes.empty() && boxes.VisibleVoxels == 0);
      }
      if (f == 1)
      {
        EXPECT(cb, boxes.VisibleVoxels == set.NumberOfFiniteVoxels);
        EXPECT(
          cb, boxes.NumberOfVisibleRegions == static_cast<std::int64_t>(bs.GetNumberOfEntries()));
      }
    }
    ++f;
  }
}

//------------------------------------------------------------------------------
/** Runs one labelling case against the reference; optionally the queries. */
template <typename T>
void RunCase(const std::string& name, const std::vector<T>& v, const Volume& vol,
  const HomoRegionOptions& options, bool queries)
{
  const std::string ctx = std::string(Traits<T>::Name()) + " " + name + " " +
    std::to_string(vol.Dims[0]) + "x" + std::to_string(vol.Dims[1]) + "x" +
    std::to_string(vol.Dims[2]) + " @" + std::to_string(vol.Origin[0]) + "," +
    std::to_string(vol.Origin[1]) + "," + std::to_string(vol.Origin[2]);
  const std::size_t n = vol.Size();
  HomoRegionOptions opt = options;
  std::vector<std::int32_t> labels(n, -7);
  opt.LabelOutput = n ? labels.data() : nullptr;
  std::vector<double> progress;
  opt.Progress = [&](double f) { progress.push_back(f); };

  const HomoRegionSet set =
    vdls::ComputeHomoRegions(Traits<T>::Kind, v.data(), vol.Dims, vol.Origin, opt);
  const RefResult ref = Reference(v, vol, options);

  EXPECT(ctx, set.Status == HomoRegionStatus::Success);
  EXPECT(ctx, set.ErrorMessage.empty());
  EXPECT(ctx, set.Kind == Traits<T>::Kind);
  EXPECT(ctx, set.ValueBuckets == ref.ValueMode);
  EXPECT(ctx, set.NumberOfBuckets == ref.N);
  EXPECT(ctx, set.BucketLo == ref.Lo);
  EXPECT(ctx, set.BucketHi == ref.Hi);
  std::int64_t finite = 0;
  for (int b : ref.Buckets)
  {
    finite += (b >= 0);
  }
  EXPECT(ctx, set.NumberOfFiniteVoxels == finite);
  EXPECT(ctx, set.NumberOfNonFiniteVoxels == static_cast<std::int64_t>(n) - finite);
  for (int a = 0; a < 3; ++a)
  {
    EXPECT(ctx, set.VolumeExtent[2 * a] == vol.Origin[a]);
    EXPECT(ctx, set.VolumeExtent[2 * a + 1] == vol.Origin[a] + vol.Dims[a] - 1);
  }
  EXPECT(ctx, set.Bucket.size() == set.Extent.size());
  EXPECT(ctx, set.Bucket.size() == set.VoxelCount.size());
  EXPECT(ctx, set.Bucket.size() == set.ValueRange.size());

  // Progress: at most ~100 calls, non-decreasing, in [0, 1], ending at 1.
  EXPECT(ctx, !progress.empty() && progress.size() <= 102);
  EXPECT(ctx, std::is_sorted(progress.begin(), progress.end()));
  EXPECT(ctx, progress.empty() || (progress.front() >= 0.0 && progress.back() == 1.0));

  // Region by region: same multiset, and (stronger) the same scan order.
  std::vector<RefRegion> got = ToRef(set);
  EXPECT(ctx, got.size() == ref.Regions.size());
  std::vector<RefRegion> sortedGot = got;
  std::vector<RefRegion> sortedRef = ref.Regions;
  std::sort(sortedGot.begin(), sortedGot.end());
  std::sort(sortedRef.begin(), sortedRef.end());
  EXPECT(ctx, sortedGot == sortedRef);
  if (got != ref.Regions)
  {
    const std::size_t m = std::min(got.size(), ref.Regions.size());
    for (std::size_t r = 0; r < m; ++r)
    {
      if (!(got[r] == ref.Regions[r]))
      {
        Fail(ctx,
          "region " + std::to_string(r) + ": got " + Describe(got[r]) + " expected " +
            Describe(ref.Regions[r]));
        break;
      }
    }
    if (got.size() != ref.Regions.size())
    {
      Fail(ctx,
        "region count " + std::to_string(got.size()) + " expected " +
          std::to_string(ref.Regions.size()));
    }
  }
  EXPECT(ctx, labels == ref.Labels);

  // ComputeBucket() reproduces the bucketing.
  bool bucketsOk = true;
  for (std::size_t i = 0; i < n; ++i)
  {
    bucketsOk = bucketsOk && set.ComputeBucket(static_cast<double>(v[i])) == ref.Buckets[i];
  }
  EXPECT(ctx, bucketsOk);

  // Bucket boxes: one per non-empty bucket, union of its regions.
  const HomoRegionSet bb = vdls::ComputeBucketBoxes(set);
  std::vector<RefRegion> expectBuckets;
  {
    std::vector<RefRegion> per(static_cast<std::size_t>(std::max(ref.N, 1)));
    std::vector<bool> used(per.size(), false);
    for (const RefRegion& r : ref.Regions)
    {
      RefRegion& p = per[r.Bucket];
      if (!used[r.Bucket])
      {
        p = r;
        used[r.Bucket] = true;
        continue;
      }
      for (int a = 0; a < 3; ++a)
      {
        p.Extent[2 * a] = std::min(p.Extent[2 * a], r.Extent[2 * a]);
        p.Extent[2 * a + 1] = std::max(p.Extent[2 * a + 1], r.Extent[2 * a + 1]);
      }
      p.Count += r.Count;
      p.Min = std::min(p.Min, r.Min);
      p.Max = std::max(p.Max, r.Max);
    }
    for (std::size_t b = 0; b < per.size(); ++b)
    {
      if (used[b])
      {
        expectBuckets.push_back(per[b]);
      }
    }
  }
  EXPECT(ctx, ToRef(bb) == expectBuckets);
  EXPECT(ctx, bb.NumberOfBuckets == set.NumberOfBuckets && bb.ValueBuckets == set.ValueBuckets);

  if (queries)
  {
    CheckQueries(ctx, v, vol, set, labels);
  }
  for (int brickSize : { 2, 5, 16, 40 })
  {
    CheckBrickRegions(ctx, v, vol, options, set, ref, brickSize, queries && brickSize != 40);
  }
}

//------------------------------------------------------------------------------
// Data generators.
std::mt19937_64 Rng(20240611);

template <typename T>
T RandomIn(double lo, double hi)
{
  if constexpr (std::is_integral<T>::value)
  {
    if (hi - lo > 4.0e18)
    {
      return static_cast<T>(Rng()); // full range of a 64-bit type
    }
    const std::int64_t a = static_cast<std::int64_t>(lo);
    const std::uint64_t span = static_cast<std::uint64_t>(static_cast<std::int64_t>(hi) - a) + 1;
    return static_cast<T>(a + static_cast<std::int64_t>(Rng() % span));
  }
  else
  {
    const double u = static_cast<double>(Rng() >> 11) * (1.0 / 9007199254740992.0);
    return static_cast<T>(lo + (hi - lo) * u);
  }
}

/** A value range that suits the type (wide but safe to convert). */
template <typename T>
std::array<double, 2> WideRange()
{
  if constexpr (std::is_floating_point<T>::value)
  {
    return { { -1000.0, 1000.0 } };
  }
  else if constexpr (sizeof(T) <= 4)
  {
    return { { static_cast<double>(std::numeric_limits<T>::min()),
      static_cast<double>(std::numeric_limits<T>::max()) } };
  }
  else
  {
    return { { std::is_signed<T>::value ? -1.0e15 : 0.0, 1.0e15 } };
  }
}

enum class Pattern
{
  Noise,     // uniform over the wide range
  Levels,    // few distinct values: big, intricate regions
  Blobby,    // smooth field, a few quantisation levels + small noise
  Constant,  // one value
  FullRange, // 64-bit types: raw random bits (extreme magnitudes)
};

template <typename T>
std::vector<T> Generate(const Volume& vol, Pattern p)
{
  const std::size_t n = vol.Size();
  std::vector<T> v(n);
  const std::array<double, 2> r = WideRange<T>();
  const double lo = r[0];
  const double hi = r[1];
  const int levels = 2 + static_cast<int>(Rng() % 4);
  const double fx = 0.15 + 0.1 * static_cast<double>(Rng() % 8);
  const double fy = 0.1 + 0.1 * static_cast<double>(Rng() % 8);
  const double fz = 0.2 + 0.1 * static_cast<double>(Rng() % 8);
  const T constant = RandomIn<T>(lo, hi);
  std::vector<T> palette(static_cast<std::size_t>(levels));
  for (auto& c : palette)
  {
    c = RandomIn<T>(lo, hi);
  }
  std::size_t idx = 0;
  for (int k = 0; k < vol.Dims[2]; ++k)
  {
    for (int j = 0; j < vol.Dims[1]; ++j)
    {
      for (int i = 0; i < vol.Dims[0]; ++i, ++idx)
      {
        switch (p)
        {
          case Pattern::Noise:
            v[idx] = RandomIn<T>(lo, hi);
            break;
          case Pattern::FullRange:
            if constexpr (std::is_integral<T>::value)
            {
              v[idx] = static_cast<T>(Rng());
            }
            else
            {
              v[idx] = static_cast<T>(RandomIn<double>(-1e30, 1e30));
            }
            break;
          case Pattern::Levels:
            v[idx] = palette[Rng() % palette.size()];
            break;
          case Pattern::Blobby:
          {
            const double f = 0.5 + 0.25 * std::sin(fx * i + 0.3 * j) +
              0.2 * std::cos(fy * j - fz * k) + 0.04 * (static_cast<double>(Rng() % 1000) / 1000.0);
            const int q = std::max(0, std::min(levels - 1, static_cast<int>(f * levels)));
            v[idx] = palette[q];
            break;
          }
          case Pattern::Constant:
            v[idx] = constant;
            break;
        }
      }
    }
  }
  return v;
}

template <typename T>
void InjectNonFinite(std::vector<T>& v, double fraction, bool withInf)
{
  if constexpr (std::is_floating_point<T>::value)
  {
    for (auto& x : v)
    {
      const double u = static_cast<double>(Rng() % 1000000) / 1000000.0;
      if (u < fraction)
      {
        const int which = withInf ? static_cast<int>(Rng() % 3) : 0;
        x = which == 0
          ? std::numeric_limits<T>::quiet_NaN()
          : (which == 1 ? std::numeric_limits<T>::infinity() : -std::numeric_limits<T>::infinity());
      }
    }
  }
  else
  {
    (void)v;
    (void)fraction;
    (void)withInf;
  }
}

//------------------------------------------------------------------------------
template <typename T>
void TestType()
{
  const Volume shapes[] = {
    { { 1, 1, 1 }, { 0, 0, 0 } },
    { { 1, 9, 1 }, { -4, 2, 7 } },
    { { 11, 1, 1 }, { 3, -1, 0 } },
    { { 1, 1, 10 }, { 0, 0, -10 } },
    { { 19, 13, 1 }, { -100, -200, -300 } },
    { { 1, 14, 17 }, { 5, 6, 7 } },
    { { 23, 1, 9 }, { 0, 0, 0 } },
    { { 12, 11, 10 }, { std::numeric_limits<int>::min(), 0, 2147483600 } },
    { { 33, 17, 5 }, { 1, -1, 1 } },
    { { 3, 40, 21 }, { 0, 0, 0 } },
  };
  const std::array<double, 2> wide = WideRange<T>();
  for (const Volume& vol : shapes)
  {
    for (Pattern p : { Pattern::Noise, Pattern::Levels, Pattern::Blobby, Pattern::Constant })
    {
      std::vector<T> v = Generate<T>(vol, p);
      const std::string pname = p == Pattern::Noise ? "noise"
        : p == Pattern::Levels                      ? "levels"
        : p == Pattern::Blobby                      ? "blobby"
                                                    : "constant";
      HomoRegionOptions opt;
      RunCase(pname, v, vol, opt, true);

      HomoRegionOptions few;
      few.NumberOfBuckets = 7;
      few.ForceRangeBuckets = (p == Pattern::Noise);
      RunCase(pname + "/7buckets", v, vol, few, false);

      HomoRegionOptions clamped;
      clamped.NumberOfBuckets = 5;
      clamped.UseBucketRange = true;
      clamped.ForceRangeBuckets = true;
      clamped.BucketRange = { { wide[0] + 0.3 * (wide[1] - wide[0]),
        wide[0] + 0.6 * (wide[1] - wide[0]) } };
      RunCase(pname + "/clampedRange", v, vol, clamped, p == Pattern::Blobby);

      if (p == Pattern::Levels)
      {
        HomoRegionOptions single;
        single.NumberOfBuckets = 1;
        single.ForceRangeBuckets = true;
        RunCase(pname + "/1bucket", v, vol, single, false);
        HomoRegionOptions degenerate;
        degenerate.UseBucketRange = true;
        degenerate.ForceRangeBuckets = true;
        degenerate.BucketRange = { { 3.0, 3.0 } };
        RunCase(pname + "/emptyRange", v, vol, degenerate, false);
      }
      if (std::is_floating_point<T>::value && p != Pattern::Constant)
      {
        std::vector<T> nan = v;
        InjectNonFinite(nan, 0.2, false);
        RunCase(pname + "/NaN", nan, vol, opt, true);
        std::vector<T> inf = v;
        InjectNonFinite(inf, 0.3, true);
        RunCase(pname + "/NaN+Inf", inf, vol, few, p == Pattern::Blobby);
      }
    }
    if (sizeof(T) == 8)
    {
      std::vector<T> v = Generate<T>(vol, Pattern::FullRange);
      RunCase("fullrange", v, vol, HomoRegionOptions(), true);
    }
  }
  // All non-finite.
  if constexpr (std::is_floating_point<T>::value)
  {
    const Volume vol{ { 4, 3, 2 }, { -1, -1, -1 } };
    std::vector<T> v(vol.Size(), std::numeric_limits<T>::quiet_NaN());
    v[5] = std::numeric_limits<T>::infinity();
    RunCase("allNaN", v, vol, HomoRegionOptions(), true);
  }
  // A larger volume with many bricks and long union chains.
  {
    const Volume vol{ { 64, 48, 40 }, { -32, 10, -7 } };
    std::vector<T> v = Generate<T>(vol, Pattern::Blobby);
    RunCase("large-blobby", v, vol, HomoRegionOptions(), true);
    std::vector<T> w = Generate<T>(vol, Pattern::Levels);
    RunCase("large-levels", w, vol, HomoRegionOptions(), false);
  }
}

//------------------------------------------------------------------------------
void TestApiEdges()
{
  const std::string ctx = "api";
  std::vector<std::uint8_t> v(60, 3);
  int dims[3] = { 5, 4, 3 };
  int origin[3] = { 0, 0, 0 };

  // Invalid arguments.
  {
    int bad[3] = { 5, -1, 3 };
    EXPECT(ctx,
      vdls::ComputeHomoRegions(ScalarKind::UInt8, v.data(), bad, origin).Status ==
        HomoRegionStatus::InvalidInput);
    EXPECT(ctx,
      vdls::ComputeHomoRegions(ScalarKind::UInt8, nullptr, dims, origin).Status ==
        HomoRegionStatus::InvalidInput);
    HomoRegionOptions o;
    o.NumberOfBuckets = 0;
    std::vector<float> f(60, 1.0f);
    const HomoRegionSet s =
      vdls::ComputeHomoRegions(ScalarKind::Float32, f.data(), dims, origin, o);
    EXPECT(ctx, s.Status == HomoRegionStatus::InvalidInput && !s.ErrorMessage.empty());
    o.NumberOfBuckets = 65536;
    EXPECT(ctx,
      vdls::ComputeHomoRegions(ScalarKind::Float32, f.data(), dims, origin, o).Status ==
        HomoRegionStatus::InvalidInput);
    o.NumberOfBuckets = 65535;
    EXPECT(ctx,
      vdls::ComputeHomoRegions(ScalarKind::Float32, f.data(), dims, origin, o).Status ==
        HomoRegionStatus::Success);
    o.UseBucketRange = true;
    o.BucketRange = { { 2.0, 1.0 } };
    EXPECT(ctx,
      vdls::ComputeHomoRegions(ScalarKind::Float32, f.data(), dims, origin, o).Status ==
        HomoRegionStatus::InvalidInput);
    int farOrigin[3] = { 0, std::numeric_limits<int>::max() - 2, 0 };
    EXPECT(ctx,
      vdls::ComputeHomoRegions(ScalarKind::UInt8, v.data(), dims, farOrigin).Status ==
        HomoRegionStatus::InvalidInput);
  }
  // Empty volume.
  {
    int zero[3] = { 0, 4, 3 };
    const HomoRegionSet s = vdls::ComputeHomoRegions(ScalarKind::UInt8, nullptr, zero, origin);
    EXPECT(ctx, s.Status == HomoRegionStatus::Success && s.GetNumberOfRegions() == 0);
    EXPECT(ctx, vdls::ComputeVisibleBoxes(s, {}, 10).Boxes.empty());
  }
  // Abort after the first progress event.
  {
    std::vector<std::uint8_t> big(40 * 40 * 40);
    for (auto& x : big)
    {
      x = static_cast<std::uint8_t>(Rng());
    }
    int d[3] = { 40, 40, 40 };
    int calls = 0;
    HomoRegionOptions o;
    o.Progress = [&](double) { ++calls; };
    o.Abort = [&]() { return calls >= 1; };
    const HomoRegionSet s = vdls::ComputeHomoRegions(ScalarKind::UInt8, big.data(), d, origin, o);
    EXPECT(ctx, s.Status == HomoRegionStatus::Aborted);
    EXPECT(ctx, s.GetNumberOfRegions() == 0 && calls == 1);
  }
  // Bucket helpers.
  {
    std::vector<double> d(60);
    for (std::size_t i = 0; i < d.size(); ++i)
    {
      d[i] = static_cast<double>(i);
    }
    HomoRegionOptions o;
    o.NumberOfBuckets = 4;
    const HomoRegionSet s =
      vdls::ComputeHomoRegions(ScalarKind::Float64, d.data(), dims, origin, o);
    EXPECT(ctx, s.BucketLo == 0.0 && s.BucketHi == 59.0);
    const std::array<double, 2> b1 = s.GetBucketInterval(1);
    EXPECT(ctx, b1[0] == 14.75 && b1[1] == 29.5);
    EXPECT(ctx, s.ComputeBucket(std::nan("")) == -1);
    EXPECT(ctx, s.ComputeBucket(1e9) == 3 && s.ComputeBucket(-1e9) == 0);
    // The empty opacity function counts as "everything visible".
    const std::vector<std::uint8_t> all = vdls::ComputeVisibleRegions(s, vdls::OpacityFunction());
    EXPECT(ctx, std::count(all.begin(), all.end(), 1) == static_cast<long>(s.GetNumberOfRegions()));
    // Missing visibility entries count as visible.
    const vdls::VisibleBoxSet boxes = vdls::ComputeVisibleBoxes(s, {}, 512);
    EXPECT(ctx, boxes.VisibleVoxels == 60);
    const HomoRegionSet u8 = vdls::ComputeHomoRegions(ScalarKind::UInt8, v.data(), dims, origin);
    EXPECT(ctx, u8.ValueBuckets && u8.ComputeBucket(3.0) == 3 && u8.ComputeBucket(3.5) == -1);
    EXPECT(ctx, u8.GetNumberOfRegions() == 1 && u8.VoxelCount[0] == 60);
  }
  EXPECT(ctx,
    vdls::ScalarKindSize(ScalarKind::UInt16) == 2 &&
      vdls::ScalarKindSize(ScalarKind::Float64) == 8);
}

//------------------------------------------------------------------------------
// Timing (printed, not asserted).
double Seconds(std::chrono::steady_clock::time_point t0)
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::size_t ResultBytes(const HomoRegionSet& s)
{
  return s.Bucket.capacity() * sizeof(int) + s.Extent.capacity() * sizeof(std::array<int, 6>) +
    s.VoxelCount.capacity() * sizeof(std::int64_t) +
    s.ValueRange.capacity() * sizeof(std::array<double, 2>);
}

template <typename T>
HomoRegionSet TimeOne(const char* name, const std::vector<T>& v, const int dims[3], int repeats)
{
  const int origin[3] = { 0, 0, 0 };
  const double voxels = static_cast<double>(v.size());
  HomoRegionSet best;
  double bestTime = 1e30;
  std::size_t peak = 0;
  for (int rep = 0; rep < repeats; ++rep)
  {
    const std::size_t before = LiveBytes;
    PeakBytes = LiveBytes;
    const auto t0 = std::chrono::steady_clock::now();
    HomoRegionSet s = vdls::ComputeHomoRegions(Traits<T>::Kind, v.data(), dims, origin);
    const double t = Seconds(t0);
    peak = PeakBytes - before;
    if (t < bestTime)
    {
      bestTime = t;
    }
    best = std::move(s);
  }
  const double out = static_cast<double>(ResultBytes(best));
  std::printf("  %-28s %9zu regions  %.3f s  peak extra %.2f B/voxel (result %.2f, working %.2f)\n",
    name, best.GetNumberOfRegions(), bestTime, peak / voxels, out / voxels, (peak - out) / voxels);
  // The brick-cut regions space leaping keeps, for comparison.
  const std::size_t before = LiveBytes;
  PeakBytes = LiveBytes;
  const auto t0 = std::chrono::steady_clock::now();
  const vdls::BrickRegionSet bricks =
    vdls::ComputeBrickRegions(Traits<T>::Kind, v.data(), dims, origin, 16);
  const double t = Seconds(t0);
  std::printf("  %-28s %9zu entries  %.3f s  peak extra %.2f B/voxel (result %.2f)\n",
    "  brick-cut (16^3)", bricks.GetNumberOfEntries(), t, (PeakBytes - before) / voxels,
    bricks.GetMemoryBytes() / voxels);
  return best;
}

void Timing()
{
#ifdef __OPTIMIZE__
  const int repeats = 2;
#else
  const int repeats = 1;
#endif
  const int dims[3] = { 197, 233, 189 };
  const std::size_t n = static_cast<std::size_t>(dims[0]) * dims[1] * dims[2];
  std::printf("Timing on %dx%dx%d (%zu voxels), single thread:\n", dims[0], dims[1], dims[2], n);

  // MNI-like: zero background around a head-sized ellipsoid holding a smooth field with +-1
  // noise; about 1.3 million regions, like the MNI152 1 mm T1 template.
  std::vector<std::uint8_t> smooth(n);
  {
    std::size_t idx = 0;
    for (int k = 0; k < dims[2]; ++k)
    {
      for (int j = 0; j < dims[1]; ++j)
      {
        for (int i = 0; i < dims[0]; ++i, ++idx)
        {
          const double x = (i - 98.0) / 85.0;
          const double y = (j - 116.0) / 105.0;
          const double z = (k - 94.0) / 85.0;
          int value = 0;
          if (x * x + y * y + z * z < 1.0)
          {
            const double f = 110.0 + 60.0 * std::sin(i * 0.045 + 0.3) * std::cos(j * 0.037) +
              40.0 * std::sin(k * 0.052 + i * 0.013);
            value = static_cast<int>(std::lround(f)) + static_cast<int>(Rng() % 3) - 1;
          }
          smooth[idx] = static_cast<std::uint8_t>(std::max(0, std::min(255, value)));
        }
      }
    }
  }
  const HomoRegionSet set = TimeOne("uint8 MNI-like", smooth, dims, repeats);

  std::vector<std::uint8_t> noise(n);
  for (auto& x : noise)
  {
    x = static_cast<std::uint8_t>(Rng() >> 7);
  }
  TimeOne("uint8 pure noise (worst)", noise, dims, 1);

  std::vector<std::int16_t> ct(n);
  for (std::size_t i = 0; i < n; ++i)
  {
    ct[i] = static_cast<std::int16_t>(
      static_cast<int>(smooth[i]) * 12 - 1000 + static_cast<int>(Rng() % 16));
  }
  TimeOne("int16 (range buckets, LUT)", ct, dims, 1);

  std::vector<float> fl(n);
  for (std::size_t i = 0; i < n; ++i)
  {
    fl[i] = static_cast<float>(smooth[i]) * 0.01f + static_cast<float>(Rng() % 100) * 1e-5f;
  }
  const HomoRegionSet fset = TimeOne("float32 (range buckets)", fl, dims, 1);
  std::vector<float>().swap(fl);

  // Query timing on the smooth+noise set.
  const vdls::OpacityFunction tf = [](double x) { return x >= 128.0 ? 0.4 : 0.0; };
  auto t0 = std::chrono::steady_clock::now();
  const std::vector<std::uint8_t> vis = vdls::ComputeVisibleRegions(set, tf);
  const double tVis = Seconds(t0);
  t0 = std::chrono::steady_clock::now();
  const vdls::VisibleBoxSet boxes = vdls::ComputeVisibleBoxes(set, vis, 512);
  const double tBoxes = Seconds(t0);
  t0 = std::chrono::steady_clock::now();
  const HomoRegionSet bucketBoxes = vdls::ComputeBucketBoxes(set);
  const double tBuckets = Seconds(t0);
  std::printf("  query: visibility %.2f ms, boxes %.2f ms (%zu boxes, %lld of %zu regions "
              "visible), bucket boxes %.2f ms\n",
    1e3 * tVis, 1e3 * tBoxes, boxes.Boxes.size(),
    static_cast<long long>(boxes.NumberOfVisibleRegions), set.GetNumberOfRegions(), 1e3 * tBuckets);
  std::printf("  query: covered %lld voxels for %lld visible (%.1f%% of the box volume is "
              "visible data, boxes cover %.1f%% of the volume)\n",
    static_cast<long long>(boxes.CoveredVoxels), static_cast<long long>(boxes.VisibleVoxels),
    100.0 * boxes.VisibleVoxels / std::max<std::int64_t>(1, boxes.CoveredVoxels),
    100.0 * boxes.CoveredVoxels / static_cast<double>(n));
  {
    const int zero[3] = { 0, 0, 0 };
    const vdls::BrickRegionSet bricks =
      vdls::ComputeBrickRegions(ScalarKind::UInt8, smooth.data(), dims, zero, 16);
    t0 = std::chrono::steady_clock::now();
    const vdls::VisibleBoxSet bb = vdls::ComputeVisibleBoxes(bricks, tf, 512);
    std::printf("  query on the brick-cut regions: %.2f ms, covered %lld voxels (%.1f%% of the "
                "volume)\n",
      1e3 * Seconds(t0), static_cast<long long>(bb.CoveredVoxels),
      100.0 * bb.CoveredVoxels / static_cast<double>(n));
  }
  const vdls::VisibleBoxSet b64 = vdls::ComputeVisibleBoxes(set, vis, 64);
  std::printf("  query: 64 boxes cover %.1f%% of the volume; 256 bucket boxes: %zu\n",
    100.0 * b64.CoveredVoxels / static_cast<double>(n), bucketBoxes.GetNumberOfRegions());
  t0 = std::chrono::steady_clock::now();
  const std::vector<std::uint8_t> fvis =
    vdls::ComputeVisibleRegions(fset, [](double x) { return x >= 1.5 ? 0.4 : 0.0; });
  std::printf("  query: float visibility (sampled + endpoints) %.2f ms for %zu regions\n",
    1e3 * Seconds(t0), fset.GetNumberOfRegions());

  // Coverage on the big volume (asserted).
  HomoRegionOptions o;
  std::vector<std::int32_t> labels(n);
  o.LabelOutput = labels.data();
  const int origin[3] = { 0, 0, 0 };
  const HomoRegionSet again =
    vdls::ComputeHomoRegions(ScalarKind::UInt8, smooth.data(), dims, origin, o);
  EXPECT("timing", again.GetNumberOfRegions() == set.GetNumberOfRegions());
  const Volume vol{ { dims[0], dims[1], dims[2] }, { 0, 0, 0 } };
  CheckBoxes(
    "timing boxes", vol, boxes, 512, [&](std::size_t idx) { return vis[labels[idx]] != 0; });
}

} // namespace

//------------------------------------------------------------------------------
int main(int argc, char* argv[])
{
  const bool skipTiming = argc > 1 && std::string(argv[1]) == "--no-timing";
  const auto t0 = std::chrono::steady_clock::now();
  TestApiEdges();
  TestType<std::int8_t>();
  TestType<std::uint8_t>();
  TestType<std::int16_t>();
  TestType<std::uint16_t>();
  TestType<std::int32_t>();
  TestType<std::uint32_t>();
  TestType<std::int64_t>();
  TestType<std::uint64_t>();
  TestType<float>();
  TestType<double>();
  std::printf("correctness: %lld checks, %d failures (%.2f s)\n", Checks, Failures, Seconds(t0));
  if (!skipTiming)
  {
    Timing();
  }
  if (Failures)
  {
    std::printf("vdlsHomoRegionsCoreTest: FAILED (%d failures)\n", Failures);
    return 1;
  }
  std::printf("vdlsHomoRegionsCoreTest: passed\n");
  return 0;
}
