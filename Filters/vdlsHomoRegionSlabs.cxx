// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   vdlsHomoRegionSlabs.cxx
 * @brief  Implementation of the threaded slab labelling (see vdlsHomoRegionSlabs.h).
 */

#include "vdlsHomoRegionSlabs.h"

#include "vdlsHomoRegionMerge.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <functional>
#include <limits>
#include <memory>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

namespace vdls
{
namespace
{

/**
 * Runs tasks 0..n-1 on a few threads, the calling thread among them, and forwards progress and
 * abort polling to the options' callbacks from the calling thread only.
 */
class SlabRunner
{
public:
  SlabRunner(int threads, const HomoRegionOptions& options)
    : Threads(std::max(1, threads))
    , Options(options)
    , Caller(std::this_thread::get_id())
  {
  }

  /**
   * Runs the tasks; progress goes from base to base + span as the tasks' fractions (Fraction)
   * grow. Returns false when aborted. Rethrows a task's exception.
   */
  bool Run(int n, const std::function<void(int)>& task, double base, double span)
  {
    this->Fraction = std::make_unique<std::atomic<double>[]>(static_cast<std::size_t>(n));
    for (int s = 0; s < n; ++s)
    {
      this->Fraction[s] = 0.0;
    }
    this->Tasks = n;
    this->Base = base;
    this->Span = span;
    std::atomic<int> next{ 0 };
    std::atomic<int> done{ 0 };
    std::exception_ptr failure;
    std::mutex mutex;
    std::condition_variable finished;
    auto worker = [&]()
    {
      for (int s; !this->Aborted && (s = next++) < n;)
      {
        try
        {
          task(s);
        }
        catch (...)
        {
          std::lock_guard<std::mutex> lock(mutex);
          if (!failure)
          {
            failure = std::current_exception();
          }
          this->Aborted = true;
        }
        this->Fraction[s] = 1.0;
        std::lock_guard<std::mutex> lock(mutex);
        ++done;
        finished.notify_all();
      }
    };
    std::vector<std::thread> pool;
    for (int t = 1; t < std::min(this->Threads, n); ++t)
    {
      pool.emplace_back(worker);
    }
    worker();
    {
      std::unique_lock<std::mutex> lock(mutex);
      while (done < std::min(n, static_cast<int>(next)))
      {
        finished.wait_for(lock, std::chrono::milliseconds(20));
        lock.unlock();
        this->Report();
        this->PollAbort();
        lock.lock();
      }
    }
    for (std::thread& t : pool)
    {
      t.join();
    }
    if (failure)
    {
      std::rethrow_exception(failure);
    }
    this->Report();
    return !this->Aborted;
  }

  /** The Progress callback of task s's ComputeHomoRegions(). */
  std::function<void(double)> ProgressOf(int s)
  {
    return [this, s](double f)
    {
      this->Fraction[s] = f;
      if (std::this_thread::get_id() == this->Caller)
      {
        this->Report();
      }
    };
  }

  /** The Abort callback of the tasks' ComputeHomoRegions(). */
  std::function<bool()> AbortCheck()
  {
    return [this]()
    {
      if (std::this_thread::get_id() == this->Caller)
      {
        this->PollAbort();
      }
      return static_cast<bool>(this->Aborted);
    };
  }

  /** Overall progress, forwarded when it grew by a percent (or reached the end). */
  void Report(double value = -1.0)
  {
    if (!this->Options.Progress)
    {
      return;
    }
    if (value < 0.0)
    {
      double sum = 0.0;
      for (int s = 0; s < this->Tasks; ++s)
      {
        sum += this->Fraction[s];
      }
      value = this->Base + this->Span * (this->Tasks > 0 ? sum / this->Tasks : 1.0);
    }
    value = std::min(1.0, value);
    if (value >= this->Reported + 0.01 || (value >= 1.0 && this->Reported < 1.0))
    {
      this->Reported = value;
      this->Options.Progress(value);
    }
  }

  void PollAbort()
  {
    if (this->Options.Abort && this->Options.Abort())
    {
      this->Aborted = true;
    }
  }

  std::atomic<bool> Aborted{ false };

private:
  int Threads;
  const HomoRegionOptions& Options;
  std::thread::id Caller;
  std::unique_ptr<std::atomic<double>[]> Fraction;
  int Tasks = 0;
  double Base = 0.0;
  double Span = 1.0;
  double Reported = -1.0;
};

/** Share of the progress of the range pass and of the labelling (the merge has the rest). */
constexpr double RangeShare = 0.1;
constexpr double LabelShare = 0.85;

HomoRegionSet AbortedResult(HomoRegionSet header)
{
  header.Status = HomoRegionStatus::Aborted;
  return header;
}

} // anonymous namespace

//------------------------------------------------------------------------------
HomoRegionSet ComputeHomoRegionsInSlabs(ScalarKind kind, const void* scalars, const int dims[3],
  const int origin[3], const HomoRegionOptions& options, int numberOfThreads, int numberOfSlabs)
{
  const int threads = std::max(1, numberOfThreads);
  int slabs = numberOfSlabs > 0 ? numberOfSlabs : threads;
  bool valid = dims && origin && scalars;
  for (int a = 0; valid && a < 3; ++a)
  {
    valid = dims[a] > 0 &&
      static_cast<std::int64_t>(origin[a]) + dims[a] - 1 <= std::numeric_limits<int>::max();
  }
  const std::size_t nx = valid ? static_cast<std::size_t>(dims[0]) : 0;
  const std::size_t ny = valid ? static_cast<std::size_t>(dims[1]) : 0;
  const std::size_t nz = valid ? static_cast<std::size_t>(dims[2]) : 0;
  const std::size_t slice = nx * ny;
  if (valid)
  {
    slabs = static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(slabs), nz));
    if (numberOfSlabs <= 0 && slice * nz < (std::size_t(1) << 16))
    {
      slabs = 1;
    }
  }
  // The options as given, without callbacks and outputs: bad settings, and the header of a
  // volume without voxels.
  HomoRegionOptions shared = options;
  shared.Progress = nullptr;
  shared.Abort = nullptr;
  shared.LabelOutput = nullptr;
  shared.FirstSliceLabelOutput = nullptr;
  shared.LastSliceLabelOutput = nullptr;
  shared.FirstVoxelOutput = nullptr;
  const int none[3] = { 0, 0, 0 };
  HomoRegionSet header =
    valid ? ComputeHomoRegions(kind, nullptr, none, origin, shared) : HomoRegionSet();
  if (!valid || slabs <= 1 || header.Status != HomoRegionStatus::Success)
  {
    return ComputeHomoRegions(kind, scalars, dims, origin, options);
  }

  const std::size_t valueSize = ScalarKindSize(kind);
  const auto* bytes = static_cast<const unsigned char*>(scalars);
  std::vector<std::size_t> k0(static_cast<std::size_t>(slabs) + 1);
  for (int s = 0; s <= slabs; ++s)
  {
    k0[s] = nz * static_cast<std::size_t>(s) / static_cast<std::size_t>(slabs);
  }
  SlabRunner runner(threads, options);

  // 1. The finite range of the whole volume, slab by slab.
  std::vector<std::array<double, 2>> ranges(static_cast<std::size_t>(slabs));
  std::vector<std::int64_t> nonFinite(static_cast<std::size_t>(slabs), 0);
  std::vector<char> anyFinite(static_cast<std::size_t>(slabs), 0);
  auto rangeTask = [&](int s)
  {
    anyFinite[s] = ComputeFiniteRange(kind, bytes + valueSize * slice * k0[s],
      slice * (k0[s + 1] - k0[s]), ranges[s], &nonFinite[s]);
  };
  if (!runner.Run(slabs, rangeTask, 0.0, RangeShare))
  {
    return AbortedResult(std::move(header));
  }
  std::array<double, 2> range{ { 0.0, 0.0 } };
  bool any = false;
  std::int64_t nonFiniteTotal = 0;
  for (int s = 0; s < slabs; ++s)
  {
    nonFiniteTotal += nonFinite[s];
    if (anyFinite[s])
    {
      range[0] = any ? std::min(range[0], ranges[s][0]) : ranges[s][0];
      range[1] = any ? std::max(range[1], ranges[s][1]) : ranges[s][1];
      any = true;
    }
  }

  // 2. Every slab buckets as the whole volume: range buckets over the whole finite range.
  if (!header.ValueBuckets && !options.UseBucketRange)
  {
    shared.UseBucketRange = true;
    shared.BucketRange = range;
  }
  header = ComputeHomoRegions(kind, nullptr, none, origin, shared);
  for (int a = 0; a < 3; ++a)
  {
    header.VolumeExtent[2 * a + 1] = origin[a] + dims[a] - 1;
  }
  header.DataRange = range;
  header.NumberOfNonFiniteVoxels = nonFiniteTotal;
  header.NumberOfFiniteVoxels = static_cast<std::int64_t>(slice * nz) - nonFiniteTotal;

  // 3. Label the slabs, keeping the labels of the slices that face another slab.
  std::vector<HomoRegionPiece> pieces(static_cast<std::size_t>(slabs));
  const std::array<int, 6> whole = header.VolumeExtent;
  auto labelTask = [&](int s)
  {
    HomoRegionPiece& piece = pieces[s];
    piece.Box = whole;
    piece.Box[4] = origin[2] + static_cast<int>(k0[s]);
    piece.Box[5] = origin[2] + static_cast<int>(k0[s + 1]) - 1;
    const bool low = s > 0;
    const bool high = s + 1 < slabs;
    piece.FaceLabels.resize(slice * ((low ? 1 : 0) + (high ? 1 : 0)));
    HomoRegionOptions own = shared;
    own.FirstSliceLabelOutput = low ? piece.FaceLabels.data() : nullptr;
    own.LastSliceLabelOutput = high ? piece.FaceLabels.data() + (low ? slice : 0) : nullptr;
    own.FirstVoxelOutput = &piece.FirstVoxel;
    own.LabelOutput = options.LabelOutput ? options.LabelOutput + slice * k0[s] : nullptr;
    own.Progress = runner.ProgressOf(s);
    own.Abort = runner.AbortCheck();
    const int slabDims[3] = { dims[0], dims[1], static_cast<int>(k0[s + 1] - k0[s]) };
    const int slabOrigin[3] = { origin[0], origin[1], piece.Box[4] };
    piece.Regions =
      ComputeHomoRegions(kind, bytes + valueSize * slice * k0[s], slabDims, slabOrigin, own);
    const std::int64_t offset = static_cast<std::int64_t>(slice * k0[s]);
    for (std::int64_t& v : piece.FirstVoxel)
    {
      v += offset;
    }
  };
  if (!runner.Run(slabs, labelTask, RangeShare, LabelShare))
  {
    return AbortedResult(std::move(header));
  }
  std::vector<std::int64_t> firstRegion(static_cast<std::size_t>(slabs) + 1, 0);
  for (int s = 0; s < slabs; ++s)
  {
    const HomoRegionSet& r = pieces[s].Regions;
    if (r.Status != HomoRegionStatus::Success)
    {
      header.Status = r.Status;
      header.ErrorMessage = r.ErrorMessage;
      return header;
    }
    firstRegion[s + 1] = firstRegion[s] + static_cast<std::int64_t>(r.GetNumberOfRegions());
  }

  // 4. Merge across the slab faces; 5. give the label volume the merged ids.
  std::vector<std::int64_t> ids;
  HomoRegionSet out = MergeHomoRegionPieces(
    std::move(pieces), std::move(header), options.LabelOutput ? &ids : nullptr);
  runner.Report(RangeShare + LabelShare + 0.5 * (1.0 - RangeShare - LabelShare));
  if (out.Status == HomoRegionStatus::Success && options.LabelOutput &&
    out.GetNumberOfRegions() > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
  {
    out.Status = HomoRegionStatus::InvalidInput;
    out.ErrorMessage = "too many regions for 32-bit voxel labels";
  }
  if (out.Status == HomoRegionStatus::Success && options.LabelOutput)
  {
    auto relabelTask = [&](int s)
    {
      std::int32_t* labels = options.LabelOutput + slice * k0[s];
      const std::int64_t* map = ids.data() + firstRegion[s];
      const std::size_t n = slice * (k0[s + 1] - k0[s]);
      for (std::size_t v = 0; v < n; ++v)
      {
        if (labels[v] >= 0)
        {
          labels[v] = static_cast<std::int32_t>(map[labels[v]]);
        }
      }
    };
    if (!runner.Run(slabs, relabelTask, RangeShare + LabelShare, 1.0 - RangeShare - LabelShare))
    {
      out.Status = HomoRegionStatus::Aborted;
    }
  }
  if (out.Status != HomoRegionStatus::Success)
  {
    out.Bucket.clear();
    out.Extent.clear();
    out.VoxelCount.clear();
    out.ValueRange.clear();
    return out;
  }
  runner.Report(1.0);
  return out;
}

} // namespace vdls
