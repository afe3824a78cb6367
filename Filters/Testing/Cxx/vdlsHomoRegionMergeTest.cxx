// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   vdlsHomoRegionMergeTest.cxx
 * @brief  Standalone test of the piece merge (vdlsHomoRegionMerge.h) and of the threaded slab
 *         labelling (vdlsHomoRegionSlabs.h) against ComputeHomoRegions(); no VTK, no MPI.
 *
 * The serial ComputeHomoRegions() of the whole volume is the contract: the same regions in the
 * same order (by first voxel), with the same bucket, extent, voxel count and value range, and the
 * same header (bucketing, data range, voxel counts); with a label volume, the same labels.
 *
 * 1. Pieces: volumes (random noise of few values, layers, spheres, a constant, 16-bit and float
 *    data with range buckets, NaN and Inf) are cut into blocks along one, two or three axes at
 *    random positions; each block is labelled on its own (a copy of its voxels, the bucket range
 *    of the whole volume, as vtkPHomoRegionFilter's ranks do), MakeHomoRegionPiece() takes its
 *    first voxels and face labels, the pieces are merged in shuffled order, and the result (and
 *    the pieces' labels mapped through the merged ids) is compared with the serial one.
 * 2. Slabs: ComputeHomoRegionsInSlabs() with 1 to 4 threads and 2 to nz slabs, with and without a
 *    label volume, compared likewise; progress is non-decreasing, ends at 1 and comes from the
 *    calling thread only; an abort gives Status Aborted and no regions.
 * 3. Bad input: overlapping or missing pieces, wrong face-label counts and bad options are errors.
 *
 * Returns 0 when every check passed, 1 otherwise; each failure is printed.
 */

#include "vdlsHomoRegionMerge.h"
#include "vdlsHomoRegionSlabs.h"
#include "vdlsHomoRegions.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <thread>
#include <type_traits>
#include <vector>

namespace
{
using vdls::HomoRegionOptions;
using vdls::HomoRegionSet;
using vdls::HomoRegionStatus;
using vdls::ScalarKind;
using Box = std::array<int, 6>;

int Failures = 0;
int Checks = 0;

void Fail(const std::string& context, const std::string& what)
{
  ++Failures;
  if (Failures <= 40)
  {
    std::printf("FAIL [%s]: %s\n", context.c_str(), what.c_str());
  }
}

void Check(bool ok, const std::string& context, const std::string& what)
{
  ++Checks;
  if (!ok)
  {
    Fail(context, what);
  }
}

template <typename T>
ScalarKind KindOf()
{
  if constexpr (std::is_same<T, std::uint8_t>::value)
    return ScalarKind::UInt8;
  else if constexpr (std::is_same<T, std::int8_t>::value)
    return ScalarKind::Int8;
  else if constexpr (std::is_same<T, std::int16_t>::value)
    return ScalarKind::Int16;
  else if constexpr (std::is_same<T, std::uint16_t>::value)
    return ScalarKind::UInt16;
  else if constexpr (std::is_same<T, float>::value)
    return ScalarKind::Float32;
  else
    return ScalarKind::Float64;
}

/** Every field of two results equal (NaN-free doubles compared exactly). */
void CompareSets(const std::string& ctx, const HomoRegionSet& got, const HomoRegionSet& want)
{
  Check(got.Status == want.Status, ctx, "status");
  Check(got.ErrorMessage == want.ErrorMessage, ctx, "error message '" + got.ErrorMessage + "'");
  Check(got.Kind == want.Kind, ctx, "kind");
  Check(got.VolumeExtent == want.VolumeExtent, ctx, "volume extent");
  Check(got.ValueBuckets == want.ValueBuckets, ctx, "value buckets");
  Check(got.NumberOfBuckets == want.NumberOfBuckets, ctx, "number of buckets");
  Check(got.BucketLo == want.BucketLo && got.BucketHi == want.BucketHi, ctx, "bucket range");
  Check(got.DataRange == want.DataRange, ctx, "data range");
  Check(got.NumberOfFiniteVoxels == want.NumberOfFiniteVoxels &&
      got.NumberOfNonFiniteVoxels == want.NumberOfNonFiniteVoxels,
    ctx, "voxel counts");
  if (got.GetNumberOfRegions() != want.GetNumberOfRegions())
  {
    Fail(ctx,
      std::to_string(got.GetNumberOfRegions()) + " regions, " +
        std::to_string(want.GetNumberOfRegions()) + " expected");
    return;
  }
  ++Checks;
  for (std::size_t r = 0; r < want.GetNumberOfRegions(); ++r)
  {
    if (got.Bucket[r] != want.Bucket[r] || got.Extent[r] != want.Extent[r] ||
      got.VoxelCount[r] != want.VoxelCount[r] || got.ValueRange[r] != want.ValueRange[r])
    {
      Fail(ctx, "region " + std::to_string(r) + " differs");
      return;
    }
  }
}

/** The serial result without its regions: the header a merge is given. */
HomoRegionSet HeaderOf(const HomoRegionSet& s)
{
  HomoRegionSet h = s;
  h.Bucket.clear();
  h.Extent.clear();
  h.VoxelCount.clear();
  h.ValueRange.clear();
  return h;
}

struct Volume
{
  int Dims[3];
  int Origin[3];
};

std::mt19937_64 Rng(20240917);

enum class Pattern
{
  Noise,    // few values: many small regions that cross every cut
  Layers,   // slanted layers: long regions across cuts
  Spheres,  // nested shells: concave regions that meet again across cuts
  Constant, // one region
  Wide      // many values: mostly one-voxel regions
};

template <typename T>
std::vector<T> Generate(const Volume& vol, Pattern p, bool nonFinite)
{
  const int nx = vol.Dims[0], ny = vol.Dims[1], nz = vol.Dims[2];
  std::vector<T> v(static_cast<std::size_t>(nx) * ny * nz);
  std::uniform_int_distribution<int> few(0, 3);
  std::uniform_int_distribution<int> many(0, 200);
  std::size_t n = 0;
  for (int k = 0; k < nz; ++k)
  {
    for (int j = 0; j < ny; ++j)
    {
      for (int i = 0; i < nx; ++i, ++n)
      {
        double x = 0.0;
        switch (p)
        {
          case Pattern::Noise:
            x = few(Rng);
            break;
          case Pattern::Layers:
            x = ((i + 2 * j + 3 * k) / 5) % 4;
            break;
          case Pattern::Spheres:
          {
            const double dx = i - 0.5 * nx, dy = j - 0.5 * ny, dz = k - 0.3 * nz;
            x = static_cast<int>(std::sqrt(dx * dx + dy * dy + dz * dz) / 2.5) % 3;
            break;
          }
          case Pattern::Constant:
            x = 7.0;
            break;
          case Pattern::Wide:
            x = many(Rng);
            break;
        }
        if constexpr (std::is_floating_point<T>::value)
        {
          v[n] = static_cast<T>(x * 10.0 + 0.25 * (few(Rng) - 1.5));
        }
        else if constexpr (sizeof(T) == 2)
        {
          v[n] = static_cast<T>(x * 150.0 - (std::is_signed<T>::value ? 500.0 : 0.0));
        }
        else
        {
          v[n] = static_cast<T>(x);
        }
      }
    }
  }
  if constexpr (std::is_floating_point<T>::value)
  {
    if (nonFinite)
    {
      std::uniform_real_distribution<double> u(0.0, 1.0);
      for (T& x : v)
      {
        const double r = u(Rng);
        if (r < 0.03)
        {
          x = std::numeric_limits<T>::quiet_NaN();
        }
        else if (r < 0.04)
        {
          x = std::numeric_limits<T>::infinity();
        }
      }
    }
  }
  return v;
}

/** Random cut positions: `cuts` distinct interior cuts of [0, n). */
std::vector<int> Cuts(int n, int cuts)
{
  std::vector<int> at;
  for (int c = 1; c < n; ++c)
  {
    at.push_back(c);
  }
  std::shuffle(at.begin(), at.end(), Rng);
  at.resize(std::min<std::size_t>(at.size(), static_cast<std::size_t>(cuts)));
  at.push_back(0);
  at.push_back(n);
  std::sort(at.begin(), at.end());
  return at;
}

/** Split into blocks, label each, merge, compare. */
template <typename T>
void PieceCase(const std::string& name, const std::vector<T>& v, const Volume& vol,
  const HomoRegionOptions& base, const int cuts[3])
{
  const ScalarKind kind = KindOf<T>();
  std::vector<std::int32_t> serialLabels(v.size());
  HomoRegionOptions serialOptions = base;
  serialOptions.LabelOutput = serialLabels.data();
  const HomoRegionSet serial =
    vdls::ComputeHomoRegions(kind, v.data(), vol.Dims, vol.Origin, serialOptions);
  if (serial.Status != HomoRegionStatus::Success)
  {
    Fail(name, "serial labelling failed: " + serial.ErrorMessage);
    return;
  }
  const std::string ctx = name + " cuts " + std::to_string(cuts[0]) + "," +
    std::to_string(cuts[1]) + "," + std::to_string(cuts[2]);

  // As vtkPHomoRegionFilter: every piece buckets over the whole volume's range.
  HomoRegionOptions shared = base;
  if (!serial.ValueBuckets && !base.UseBucketRange)
  {
    shared.UseBucketRange = true;
    shared.BucketRange = serial.DataRange;
  }
  const std::vector<int> at[3] = { Cuts(vol.Dims[0], cuts[0]), Cuts(vol.Dims[1], cuts[1]),
    Cuts(vol.Dims[2], cuts[2]) };
  const Box whole = serial.VolumeExtent;
  std::vector<vdls::HomoRegionPiece> pieces;
  std::vector<std::vector<std::int32_t>> labels;
  for (std::size_t c = 0; c + 1 < at[2].size(); ++c)
  {
    for (std::size_t b = 0; b + 1 < at[1].size(); ++b)
    {
      for (std::size_t a = 0; a + 1 < at[0].size(); ++a)
      {
        const int lo[3] = { at[0][a], at[1][b], at[2][c] };
        const int hi[3] = { at[0][a + 1], at[1][b + 1], at[2][c + 1] };
        const int dims[3] = { hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2] };
        std::vector<T> copy;
        for (int k = lo[2]; k < hi[2]; ++k)
        {
          for (int j = lo[1]; j < hi[1]; ++j)
          {
            const std::size_t row =
              (static_cast<std::size_t>(k) * vol.Dims[1] + j) * vol.Dims[0] + lo[0];
            copy.insert(copy.end(), v.begin() + row, v.begin() + row + dims[0]);
          }
        }
        vdls::HomoRegionPiece piece;
        const int origin[3] = { vol.Origin[0] + lo[0], vol.Origin[1] + lo[1],
          vol.Origin[2] + lo[2] };
        piece.Box = { { origin[0], origin[0] + dims[0] - 1, origin[1], origin[1] + dims[1] - 1,
          origin[2], origin[2] + dims[2] - 1 } };
        labels.emplace_back(copy.size());
        HomoRegionOptions own = shared;
        own.LabelOutput = labels.back().data();
        piece.Regions = vdls::ComputeHomoRegions(kind, copy.data(), dims, origin, own);
        if (piece.Regions.Status != HomoRegionStatus::Success)
        {
          Fail(ctx, "piece labelling failed");
          return;
        }
        vdls::MakeHomoRegionPiece(piece, whole, labels.back().data());
        pieces.push_back(std::move(piece));
      }
    }
  }
  // Any order of the pieces: the merge sorts by first voxel where it must.
  std::vector<std::size_t> order(pieces.size());
  for (std::size_t p = 0; p < order.size(); ++p)
  {
    order[p] = p;
  }
  std::shuffle(order.begin(), order.end(), Rng);
  std::vector<vdls::HomoRegionPiece> shuffled;
  std::vector<std::size_t> regionOffset(pieces.size());
  std::size_t total = 0;
  for (std::size_t p : order)
  {
    regionOffset[p] = total;
    total += pieces[p].Regions.GetNumberOfRegions();
    shuffled.push_back(pieces[p]);
  }
  std::vector<std::int64_t> ids;
  const HomoRegionSet merged =
    vdls::MergeHomoRegionPieces(std::move(shuffled), HeaderOf(serial), &ids);
  CompareSets(ctx, merged, serial);
  Check(ids.size() == total, ctx, "merged ids size");
  if (ids.size() != total)
  {
    return;
  }
  // The pieces' labels mapped through the merged ids are the serial labels.
  std::size_t p = 0;
  bool same = true;
  for (std::size_t c = 0; c + 1 < at[2].size() && same; ++c)
  {
    for (std::size_t b = 0; b + 1 < at[1].size() && same; ++b)
    {
      for (std::size_t a = 0; a + 1 < at[0].size() && same; ++a, ++p)
      {
        std::size_t n = 0;
        for (int k = at[2][c]; k < at[2][c + 1] && same; ++k)
        {
          for (int j = at[1][b]; j < at[1][b + 1] && same; ++j)
          {
            for (int i = at[0][a]; i < at[0][a + 1]; ++i, ++n)
            {
              const std::int32_t l = labels[p][n];
              const std::int64_t want =
                serialLabels[(static_cast<std::size_t>(k) * vol.Dims[1] + j) * vol.Dims[0] + i];
              const std::int64_t got = l < 0 ? -1 : ids[regionOffset[p] + l];
              if (got != want)
              {
                same = false;
                break;
              }
            }
          }
        }
      }
    }
  }
  Check(same, ctx, "labels through the merged ids");
}

/** ComputeHomoRegionsInSlabs() against the serial result. */
template <typename T>
void SlabCase(const std::string& name, const std::vector<T>& v, const Volume& vol,
  const HomoRegionOptions& base, int threads, int slabs, bool withLabels)
{
  const ScalarKind kind = KindOf<T>();
  const std::string ctx = name + " threads " + std::to_string(threads) + " slabs " +
    std::to_string(slabs) + (withLabels ? " labels" : "");
  std::vector<std::int32_t> serialLabels(withLabels ? v.size() : 0);
  std::vector<std::int32_t> slabLabels(withLabels ? v.size() : 0, -7);
  HomoRegionOptions serialOptions = base;
  serialOptions.LabelOutput = withLabels ? serialLabels.data() : nullptr;
  const HomoRegionSet serial =
    vdls::ComputeHomoRegions(kind, v.data(), vol.Dims, vol.Origin, serialOptions);

  HomoRegionOptions options = base;
  options.LabelOutput = withLabels ? slabLabels.data() : nullptr;
  const std::thread::id caller = std::this_thread::get_id();
  double last = -1.0;
  bool monotone = true;
  bool fromCaller = true;
  options.Progress = [&](double f)
  {
    monotone = monotone && f >= last && f <= 1.0;
    fromCaller = fromCaller && std::this_thread::get_id() == caller;
    last = f;
  };
  const HomoRegionSet got =
    vdls::ComputeHomoRegionsInSlabs(kind, v.data(), vol.Dims, vol.Origin, options, threads, slabs);
  CompareSets(ctx, got, serial);
  Check(monotone && last == 1.0, ctx, "progress non-decreasing up to 1");
  Check(fromCaller, ctx, "progress from the calling thread only");
  if (withLabels)
  {
    Check(slabLabels == serialLabels, ctx, "labels");
  }
}

template <typename T>
void TestType(const char* type)
{
  const Volume shapes[] = {
    { { 23, 17, 19 }, { 0, 0, 0 } },
    { { 9, 31, 14 }, { -5, 3, 11 } },
    { { 40, 6, 25 }, { 2, -7, -3 } },
    { { 1, 12, 30 }, { 0, 0, 0 } },
    { { 16, 16, 2 }, { 4, 4, 4 } },
  };
  const Pattern patterns[] = { Pattern::Noise, Pattern::Layers, Pattern::Spheres, Pattern::Constant,
    Pattern::Wide };
  const char* patternNames[] = { "noise", "layers", "spheres", "constant", "wide" };
  const int cutSets[][3] = { { 0, 0, 1 }, { 0, 0, 3 }, { 2, 0, 0 }, { 0, 3, 0 }, { 1, 1, 1 },
    { 2, 3, 2 }, { 4, 1, 5 } };
  int shape = 0;
  for (const Volume& vol : shapes)
  {
    for (int p = 0; p < 5; ++p)
    {
      const bool nonFinite = std::is_floating_point<T>::value && (p + shape) % 2 == 0;
      const std::vector<T> v = Generate<T>(vol, patterns[p], nonFinite);
      HomoRegionOptions base;
      base.NumberOfBuckets = sizeof(T) == 1 ? 256 : 7 + p;
      if (shape == 2 && sizeof(T) > 1)
      {
        base.UseBucketRange = true; // a given range, narrower than the data: clamped end buckets
        base.BucketRange = { { 50.0, 600.0 } };
      }
      if (shape == 3 && sizeof(T) == 1)
      {
        base.ForceRangeBuckets = true; // 8-bit data in range buckets
        base.NumberOfBuckets = 3;
      }
      const std::string name = std::string(type) + " " + patternNames[p] + " " +
        std::to_string(vol.Dims[0]) + "x" + std::to_string(vol.Dims[1]) + "x" +
        std::to_string(vol.Dims[2]) + (nonFinite ? " nan/inf" : "");
      for (const auto& cuts : cutSets)
      {
        PieceCase(name, v, vol, base, cuts);
      }
      for (int threads : { 1, 2, 4 })
      {
        for (int slabs : { 2, 3, 7, vol.Dims[2] })
        {
          SlabCase(name, v, vol, base, threads, slabs, (slabs + threads) % 2 == 1);
        }
      }
      SlabCase(name, v, vol, base, 3, 0, true);
    }
    ++shape;
  }
}

void TestAbortAndErrors()
{
  const Volume vol = { { 64, 64, 64 }, { 0, 0, 0 } };
  const std::vector<std::uint8_t> v = Generate<std::uint8_t>(vol, Pattern::Noise, false);
  // Abort after a few polls: no regions, Status Aborted, on any thread count.
  for (int threads : { 1, 2 })
  {
    HomoRegionOptions options;
    int polls = 0;
    options.Abort = [&polls]() { return ++polls > 3; };
    const HomoRegionSet got = vdls::ComputeHomoRegionsInSlabs(
      ScalarKind::UInt8, v.data(), vol.Dims, vol.Origin, options, threads, 4);
    Check(got.Status == HomoRegionStatus::Aborted && got.GetNumberOfRegions() == 0,
      "abort threads " + std::to_string(threads), "Status Aborted without regions");
  }
  // Bad options: the serial function's error.
  {
    const std::vector<float> f(1000, 1.0f);
    const int dims[3] = { 10, 10, 10 };
    HomoRegionOptions options;
    options.NumberOfBuckets = 0;
    const HomoRegionSet got = vdls::ComputeHomoRegionsInSlabs(
      ScalarKind::Float32, f.data(), dims, vol.Origin, options, 2, 4);
    const HomoRegionSet want =
      vdls::ComputeHomoRegions(ScalarKind::Float32, f.data(), dims, vol.Origin, options);
    CompareSets("bad options", got, want);
    Check(got.Status == HomoRegionStatus::InvalidInput, "bad options", "InvalidInput");
  }
  // Pieces that do not tile the extent, or whose face labels do not fit their box.
  {
    const Volume small = { { 8, 8, 8 }, { 0, 0, 0 } };
    const std::vector<std::uint8_t> s = Generate<std::uint8_t>(small, Pattern::Layers, false);
    const HomoRegionSet serial =
      vdls::ComputeHomoRegions(ScalarKind::UInt8, s.data(), small.Dims, small.Origin);
    auto piece = [&](int k0, int k1)
    {
      vdls::HomoRegionPiece p;
      p.Box = { { 0, 7, 0, 7, k0, k1 } };
      std::vector<std::int32_t> labels(static_cast<std::size_t>(64) * (k1 - k0 + 1));
      HomoRegionOptions options;
      options.LabelOutput = labels.data();
      const int dims[3] = { 8, 8, k1 - k0 + 1 };
      const int origin[3] = { 0, 0, k0 };
      p.Regions =
        vdls::ComputeHomoRegions(ScalarKind::UInt8, s.data() + 64 * k0, dims, origin, options);
      vdls::MakeHomoRegionPiece(p, serial.VolumeExtent, labels.data());
      return p;
    };
    const HomoRegionSet good =
      vdls::MergeHomoRegionPieces({ piece(0, 3), piece(4, 7) }, HeaderOf(serial));
    CompareSets("two halves", good, serial);
    const HomoRegionSet overlap =
      vdls::MergeHomoRegionPieces({ piece(0, 4), piece(4, 7) }, HeaderOf(serial));
    Check(overlap.Status == HomoRegionStatus::InvalidInput && overlap.GetNumberOfRegions() == 0,
      "overlapping pieces", "InvalidInput: " + overlap.ErrorMessage);
    const HomoRegionSet gap =
      vdls::MergeHomoRegionPieces({ piece(0, 2), piece(4, 7) }, HeaderOf(serial));
    Check(gap.Status == HomoRegionStatus::InvalidInput, "a missing slice",
      "InvalidInput: " + gap.ErrorMessage);
    vdls::HomoRegionPiece cut = piece(0, 3);
    cut.FaceLabels.pop_back();
    const HomoRegionSet faces = vdls::MergeHomoRegionPieces({ cut, piece(4, 7) }, HeaderOf(serial));
    Check(faces.Status == HomoRegionStatus::InvalidInput, "short face labels",
      "InvalidInput: " + faces.ErrorMessage);
    vdls::HomoRegionPiece wild = piece(0, 3);
    wild.FaceLabels[0] = 1 << 30;
    const HomoRegionSet labels =
      vdls::MergeHomoRegionPieces({ wild, piece(4, 7) }, HeaderOf(serial));
    Check(labels.Status == HomoRegionStatus::InvalidInput, "a face label out of range",
      "InvalidInput: " + labels.ErrorMessage);
  }
}

} // anonymous namespace

int main()
{
  TestType<std::uint8_t>("uint8");
  TestType<std::int8_t>("int8");
  TestType<std::int16_t>("int16");
  TestType<std::uint16_t>("uint16");
  TestType<float>("float");
  TestType<double>("double");
  TestAbortAndErrors();
  std::printf("%d checks, %d failures\n", Checks, Failures);
  return Failures == 0 ? 0 : 1;
}
