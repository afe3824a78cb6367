// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   vdlsHomoRegions.cxx
 * @brief  Implementation of the homo-region core (see vdlsHomoRegions.h).
 *
 * Labelling outline (ComputeHomoRegions):
 *  1. finite scalar range pass (DataRange, non-finite count);
 *  2. counting pass: number of runs (maximal x-intervals of one bucket) per row, giving the exact
 *     run storage and the first run index of every row;
 *  3. run pass: per xy-slice, bucket the slice into a 16-bit buffer, write the runs of each row
 *     (start i and union-find parent only; a run ends where the next run of the row starts) and
 *     unite every run with the overlapping runs of the same bucket in row (j-1, k) and in row
 *     (j, k-1) by a two-pointer sweep. Union links the larger root to the smaller one, so every
 *     parent index is <= its child's index and each root is the first run of its region in scan
 *     order;
 *  4. final pass in scan order: because parents precede children, one sweep relabels every run to
 *     a compact region id (a root gets the next id, any other run takes its parent's id, which is
 *     already final) and accumulates the per-region statistics and the optional voxel labels.
 */

#include "vdlsHomoRegions.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>
#include <utility>

namespace vdls
{
namespace
{

/** Bucket code of NaN/Inf voxels in the 16-bit slice buffers. */
constexpr std::uint16_t NonFiniteBucket = 0xFFFF;
/** Largest NumberOfBuckets that leaves NonFiniteBucket free. */
constexpr int MaxNumberOfBuckets = 0xFFFF;

//------------------------------------------------------------------------------
/**
 * Range bucketing of finite values:
 * clamp(floor((v - lo) * n / (hi - lo)), 0, n - 1), or 0 when hi == lo.
 * For enormous ranges (|bound| or width >= 1e300, where the formula would overflow) all operands
 * are scaled by 2^-64 first, which is exact for normal numbers and so keeps the formula's result.
 */
class RangeBucketing
{
public:
  RangeBucketing(double lo, double hi, int n)
    : Lo(lo)
    , Hi(hi)
    , N(n)
  {
    this->Constant = !(hi > lo);
    const double big = 1e300;
    if (!this->Constant && !(std::fabs(lo) < big && std::fabs(hi) < big && hi - lo < big))
    {
      this->Scale = 0x1p-64;
    }
  }

  int operator()(double v) const
  {
    if (this->Constant)
    {
      return 0;
    }
    const double s = this->Scale;
    const double t = (v * s - this->Lo * s) * this->N / (this->Hi * s - this->Lo * s);
    if (!(t >= 0.0))
    {
      return 0;
    }
    if (t >= this->N)
    {
      return this->N - 1;
    }
    return static_cast<int>(t);
  }

private:
  double Lo;
  double Hi;
  int N;
  double Scale = 1.0;
  bool Constant = true;
};

//------------------------------------------------------------------------------
/**
 * Maps values of T to 16-bit bucket codes (NonFiniteBucket for NaN/Inf). 8- and 16-bit integer
 * types use a lookup table over all their values; wider types evaluate RangeBucketing.
 */
template <typename T>
class Bucketer
{
public:
  static constexpr bool UseTable = std::is_integral<T>::value && sizeof(T) <= 2;

  Bucketer(bool valueBuckets, const RangeBucketing& range)
    : Range(range)
  {
    if constexpr (UseTable)
    {
      const std::int64_t tmin = std::numeric_limits<T>::min();
      const std::int64_t tmax = std::numeric_limits<T>::max();
      this->Table.resize(static_cast<std::size_t>(tmax - tmin + 1));
      for (std::int64_t x = tmin; x <= tmax; ++x)
      {
        const T v = static_cast<T>(x);
        this->Table[TableIndex(v)] = static_cast<std::uint16_t>(
          valueBuckets ? (x - tmin) : this->Range(static_cast<double>(v)));
      }
    }
    else
    {
      (void)valueBuckets;
    }
  }

  std::uint16_t operator()(T v) const
  {
    if constexpr (UseTable)
    {
      return this->Table[TableIndex(v)];
    }
    else if constexpr (std::is_floating_point<T>::value)
    {
      if (!std::isfinite(v))
      {
        return NonFiniteBucket;
      }
      return static_cast<std::uint16_t>(this->Range(static_cast<double>(v)));
    }
    else
    {
      return static_cast<std::uint16_t>(this->Range(static_cast<double>(v)));
    }
  }

  void Fill(const T* src, std::size_t n, std::uint16_t* dst) const
  {
    for (std::size_t i = 0; i < n; ++i)
    {
      dst[i] = (*this)(src[i]);
    }
  }

private:
  static std::size_t TableIndex(T v)
  {
    return static_cast<std::size_t>(static_cast<typename std::make_unsigned<T>::type>(v));
  }

  RangeBucketing Range;
  std::vector<std::uint16_t> Table;
};

//------------------------------------------------------------------------------
/** Forwards progress about 100 times over a known amount of work and polls the abort flag. */
class Ticker
{
public:
  Ticker(const HomoRegionOptions& options, double totalWork)
    : Options(options)
    , Total(totalWork > 0.0 ? totalWork : 1.0)
  {
    this->Next = this->Total / 100.0;
  }

  /** Adds work done; returns false once aborted. */
  bool Advance(double work)
  {
    this->Done += work;
    if (this->Done < this->Next)
    {
      return true;
    }
    const double fraction = std::min(1.0, this->Done / this->Total);
    // (The epsilon: Done / Total * 100 may fall just short of the percent Done reached.)
    this->Next = (std::floor(fraction * 100.0 + 1e-9) + 1.0) * this->Total / 100.0;
    if (this->Options.Progress)
    {
      this->Options.Progress(fraction);
    }
    if (this->Options.Abort && this->Options.Abort())
    {
      this->Aborted = true;
      return false;
    }
    return true;
  }

  void Finish()
  {
    if (this->Options.Progress)
    {
      this->Options.Progress(1.0);
    }
  }

  bool Aborted = false;

private:
  const HomoRegionOptions& Options;
  double Total;
  double Done = 0.0;
  double Next = 0.0;
};

/** Relative work of the passes, per row. */
constexpr double RangeWork = 0.5;
constexpr double CountWork = 0.75;
constexpr double RunWork = 2.0;
constexpr double FinalWork = 1.0;

//------------------------------------------------------------------------------
struct Geometry
{
  std::size_t Nx = 0;
  std::size_t Ny = 0;
  std::size_t Nz = 0;
  int Origin[3] = { 0, 0, 0 };
};

//------------------------------------------------------------------------------
/** Widens [lo, hi] by the finite values of p[0, n) and counts the non-finite ones. */
template <typename T>
void AccumulateFiniteRange(const T* p, std::size_t n, T& lo, T& hi, std::int64_t& nonFinite)
{
  if constexpr (std::is_floating_point<T>::value)
  {
    for (std::size_t i = 0; i < n; ++i)
    {
      const T v = p[i];
      if (!std::isfinite(v))
      {
        ++nonFinite;
        continue;
      }
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  }
  else
  {
    for (std::size_t i = 0; i < n; ++i)
    {
      lo = std::min(lo, p[i]);
      hi = std::max(hi, p[i]);
    }
  }
}

//------------------------------------------------------------------------------
template <typename T>
bool FiniteRangeTyped(const T* p, std::size_t n, std::array<double, 2>& range, std::int64_t* count)
{
  T lo = std::numeric_limits<T>::max();
  T hi = std::numeric_limits<T>::lowest();
  std::int64_t nonFinite = 0;
  AccumulateFiniteRange(p, n, lo, hi, nonFinite);
  if (count)
  {
    *count += nonFinite;
  }
  if (static_cast<std::size_t>(nonFinite) == n)
  {
    return false;
  }
  range = { { static_cast<double>(lo), static_cast<double>(hi) } };
  return true;
}

//------------------------------------------------------------------------------
/** Finite min/max and non-finite count of the whole volume. Returns false when aborted. */
template <typename T>
bool ScanRange(const T* data, const Geometry& g, Ticker& ticker, HomoRegionSet& out)
{
  const std::size_t rows = g.Ny * g.Nz;
  T lo = std::numeric_limits<T>::max();
  T hi = std::numeric_limits<T>::lowest();
  std::int64_t nonFinite = 0;
  for (std::size_t row = 0; row < rows; ++row)
  {
    AccumulateFiniteRange(data + row * g.Nx, g.Nx, lo, hi, nonFinite);
    if (!ticker.Advance(RangeWork))
    {
      return false;
    }
  }
  const std::int64_t voxels = static_cast<std::int64_t>(rows * g.Nx);
  out.NumberOfNonFiniteVoxels = nonFinite;
  out.NumberOfFiniteVoxels = voxels - nonFinite;
  if (out.NumberOfFiniteVoxels > 0)
  {
    out.DataRange = { { static_cast<double>(lo), static_cast<double>(hi) } };
  }
  else
  {
    out.DataRange = { { 0.0, 0.0 } };
  }
  return true;
}

//------------------------------------------------------------------------------
/**
 * Run-length union-find labelling. SIdx stores a run's start i (uint16 when nx <= 65536), RIdx a
 * run index / union-find parent (uint32 when the voxel count allows).
 */
template <typename T, typename SIdx, typename RIdx>
class RunLabeler
{
public:
  RunLabeler(const T* data, const Geometry& g, const Bucketer<T>& bucketer, bool valueBuckets,
    Ticker& ticker)
    : Data(data)
    , G(g)
    , Buckets(bucketer)
    , ValueBuckets(valueBuckets)
    , Tick(ticker)
  {
  }

  HomoRegionStatus Execute(const HomoRegionOptions& options, HomoRegionSet& out)
  {
    std::int32_t* labels = options.LabelOutput;
    this->FirstSlice = options.FirstSliceLabelOutput;
    this->LastSlice = options.LastSliceLabelOutput;
    this->FirstVoxel = options.FirstVoxelOutput;
    const std::size_t slice = this->G.Nx * this->G.Ny;
    std::vector<std::uint16_t> bucketsA(slice);
    std::vector<std::uint16_t> bucketsB(slice);

    if (!this->CountRuns(bucketsA.data()))
    {
      return HomoRegionStatus::Aborted;
    }
    const std::size_t runs = static_cast<std::size_t>(this->RowStart.back());
    // One spare slot: the run writer stores a tentative next run at [last + 1].
    this->Start.resize(runs + 1);
    this->Parent.resize(runs + 1);
    if (!this->BuildRuns(bucketsA.data(), bucketsB.data()))
    {
      return HomoRegionStatus::Aborted;
    }
    std::vector<std::uint16_t>().swap(bucketsA);
    std::vector<std::uint16_t>().swap(bucketsB);

    std::size_t regions = 0;
    for (std::size_t r = 0; r < runs; ++r)
    {
      regions += (this->Parent[r] == static_cast<RIdx>(r));
    }
    const bool anyLabels = labels || this->FirstSlice || this->LastSlice;
    if (anyLabels && regions > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
    {
      out.ErrorMessage = "too many regions for 32-bit voxel labels";
      return HomoRegionStatus::InvalidInput;
    }
    // Regions are created in id order, so the vectors grow by push_back within this capacity.
    out.Bucket.reserve(regions);
    out.Extent.reserve(regions);
    out.VoxelCount.reserve(regions);
    out.ValueRange.reserve(regions);
    if (this->FirstVoxel)
    {
      this->FirstVoxel->clear();
      this->FirstVoxel->reserve(regions);
    }
    if (!this->Finalize(labels, out))
    {
      return HomoRegionStatus::Aborted;
    }
    for (auto& e : out.Extent)
    {
      for (int a = 0; a < 3; ++a)
      {
        e[2 * a] += this->G.Origin[a];
        e[2 * a + 1] += this->G.Origin[a];
      }
    }
    return HomoRegionStatus::Success;
  }

private:
  static constexpr RIdx NoParent = std::numeric_limits<RIdx>::max();

  /** Exclusive end of run r in a row whose runs end before rowEnd. */
  std::size_t RunEnd(RIdx r, RIdx rowEnd) const
  {
    return (r + 1 < rowEnd) ? static_cast<std::size_t>(this->Start[r + 1]) : this->G.Nx;
  }

  bool CountRuns(std::uint16_t* buckets)
  {
    const std::size_t nx = this->G.Nx;
    const std::size_t ny = this->G.Ny;
    const std::size_t slice = nx * ny;
    this->RowStart.resize(ny * this->G.Nz + 1);
    std::size_t count = 0;
    for (std::size_t k = 0; k < this->G.Nz; ++k)
    {
      this->Buckets.Fill(this->Data + k * slice, slice, buckets);
      for (std::size_t j = 0; j < ny; ++j)
      {
        this->RowStart[k * ny + j] = static_cast<RIdx>(count);
        const std::uint16_t* b = buckets + j * nx;
        std::size_t n = 1;
        for (std::size_t i = 1; i < nx; ++i)
        {
          n += (b[i] != b[i - 1]);
        }
        count += n;
        if (!this->Tick.Advance(CountWork))
        {
          return false;
        }
      }
    }
    this->RowStart.back() = static_cast<RIdx>(count);
    return true;
  }

  bool BuildRuns(std::uint16_t* current, std::uint16_t* previous)
  {
    const std::size_t nx = this->G.Nx;
    const std::size_t ny = this->G.Ny;
    const std::size_t slice = nx * ny;
    SIdx* start = this->Start.data();
    RIdx* parent = this->Parent.data();
    for (std::size_t k = 0; k < this->G.Nz; ++k)
    {
      this->Buckets.Fill(this->Data + k * slice, slice, current);
      for (std::size_t j = 0; j < ny; ++j)
      {
        const std::size_t row = k * ny + j;
        const std::uint16_t* b = current + j * nx;
        const RIdx first = this->RowStart[row];
        const RIdx end = this->RowStart[row + 1];
        // Branch-free run writer: slot r + 1 always receives a tentative run starting at i; it
        // becomes real when the bucket changes. Stray writes land on the next row's first slot
        // (rewritten when that row starts) or on the spare slot at the end.
        RIdx r = first;
        start[r] = 0;
        parent[r] = (b[0] == NonFiniteBucket) ? NoParent : r;
        for (std::size_t i = 1; i < nx; ++i)
        {
          const RIdx q = r + 1;
          start[q] = static_cast<SIdx>(i);
          parent[q] = (b[i] == NonFiniteBucket) ? NoParent : q;
          r += static_cast<RIdx>(b[i] != b[i - 1]);
        }
        if (j > 0)
        {
          this->Sweep(this->RowStart[row - 1], first, current + (j - 1) * nx, first, end, b);
        }
        if (k > 0)
        {
          this->Sweep(this->RowStart[row - ny], this->RowStart[row - ny + 1], previous + j * nx,
            first, end, b);
        }
        if (!this->Tick.Advance(RunWork))
        {
          return false;
        }
      }
      std::swap(current, previous);
    }
    return true;
  }

  /**
   * Unites the overlapping same-bucket runs of row A (runs [a, aEnd), buckets ab) and row B
   * (runs [b, bEnd), buckets bb). Both rows tile [0, nx), so the sweep visits each overlapping
   * pair exactly once.
   */
  void Sweep(RIdx a, RIdx aEnd, const std::uint16_t* ab, RIdx b, RIdx bEnd, const std::uint16_t* bb)
  {
    const std::size_t nx = this->G.Nx;
    std::size_t ae = this->RunEnd(a, aEnd);
    std::size_t be = this->RunEnd(b, bEnd);
    std::uint16_t ka = ab[0];
    std::uint16_t kb = bb[0];
    for (;;)
    {
      if (ka == kb && ka != NonFiniteBucket)
      {
        this->Unite(a, b);
      }
      if (ae < be)
      {
        ++a;
        ka = ab[ae];
        ae = this->RunEnd(a, aEnd);
      }
      else if (be < ae)
      {
        ++b;
        kb = bb[be];
        be = this->RunEnd(b, bEnd);
      }
      else
      {
        if (ae == nx)
        {
          break;
        }
        ++a;
        ++b;
        ka = ab[ae];
        kb = bb[be];
        ae = this->RunEnd(a, aEnd);
        be = this->RunEnd(b, bEnd);
      }
    }
  }

  /** Root of x, with path halving (keeps parent <= child). */
  RIdx Find(RIdx x)
  {
    RIdx* parent = this->Parent.data();
    RIdx p;
    while ((p = parent[x]) != x)
    {
      const RIdx gp = parent[p];
      parent[x] = gp;
      x = gp;
    }
    return x;
  }

  /** Links the larger of the two roots below the smaller one. */
  void Unite(RIdx a, RIdx b)
  {
    const RIdx ra = this->Find(a);
    const RIdx rb = this->Find(b);
    if (ra < rb)
    {
      this->Parent[rb] = ra;
    }
    else if (rb < ra)
    {
      this->Parent[ra] = rb;
    }
  }

  bool Finalize(std::int32_t* labels, HomoRegionSet& out)
  {
    const std::size_t nx = this->G.Nx;
    const std::size_t ny = this->G.Ny;
    const SIdx* start = this->Start.data();
    RIdx* parent = this->Parent.data();
    // Stable: the vectors never outgrow the capacity reserved by Execute().
    std::array<int, 6>* extentOut = out.Extent.data();
    std::int64_t* countOut = out.VoxelCount.data();
    std::array<double, 2>* rangeOut = out.ValueRange.data();
    RIdx nextId = 0;
    for (std::size_t k = 0; k < this->G.Nz; ++k)
    {
      for (std::size_t j = 0; j < ny; ++j)
      {
        const std::size_t row = k * ny + j;
        const T* values = this->Data + row * nx;
        std::int32_t* rowLabels = labels ? labels + row * nx : nullptr;
        std::int32_t* firstLabels =
          (k == 0 && this->FirstSlice) ? this->FirstSlice + j * nx : nullptr;
        std::int32_t* lastLabels =
          (k + 1 == this->G.Nz && this->LastSlice) ? this->LastSlice + j * nx : nullptr;
        const RIdx end = this->RowStart[row + 1];
        for (RIdx r = this->RowStart[row]; r < end; ++r)
        {
          const std::size_t s = start[r];
          const std::size_t e = this->RunEnd(r, end);
          const RIdx p = parent[r];
          if (p == NoParent)
          {
            this->WriteLabels(rowLabels, firstLabels, lastLabels, s, e, -1);
            continue;
          }
          // Parents precede children, so parent[p] already holds p's final region id.
          RIdx id;
          double vmin;
          double vmax;
          if (this->ValueBuckets)
          {
            vmin = vmax = static_cast<double>(values[s]);
          }
          else
          {
            T lo = values[s];
            T hi = values[s];
            for (std::size_t i = s + 1; i < e; ++i)
            {
              lo = std::min(lo, values[i]);
              hi = std::max(hi, values[i]);
            }
            vmin = static_cast<double>(lo);
            vmax = static_cast<double>(hi);
          }
          if (p == r)
          {
            id = nextId++;
            out.Bucket.push_back(this->Buckets(values[s]));
            out.Extent.push_back(
              { { static_cast<int>(s), static_cast<int>(e - 1), static_cast<int>(j),
                static_cast<int>(j), static_cast<int>(k), static_cast<int>(k) } });
            out.VoxelCount.push_back(static_cast<std::int64_t>(e - s));
            out.ValueRange.push_back({ { vmin, vmax } });
            if (this->FirstVoxel)
            {
              this->FirstVoxel->push_back(static_cast<std::int64_t>(row * nx + s));
            }
          }
          else
          {
            id = parent[p];
            std::array<int, 6>& ext = extentOut[id];
            ext[0] = std::min(ext[0], static_cast<int>(s));
            ext[1] = std::max(ext[1], static_cast<int>(e - 1));
            ext[2] = std::min(ext[2], static_cast<int>(j));
            ext[3] = std::max(ext[3], static_cast<int>(j));
            ext[5] = static_cast<int>(k);
            countOut[id] += static_cast<std::int64_t>(e - s);
            std::array<double, 2>& range = rangeOut[id];
            range[0] = std::min(range[0], vmin);
            range[1] = std::max(range[1], vmax);
          }
          parent[r] = id;
          this->WriteLabels(
            rowLabels, firstLabels, lastLabels, s, e, static_cast<std::int32_t>(id));
        }
        if (!this->Tick.Advance(FinalWork))
        {
          return false;
        }
      }
    }
    return true;
  }

  /** Label value over [s, e) of the row in every label output that holds this row. */
  static void WriteLabels(std::int32_t* row, std::int32_t* first, std::int32_t* last, std::size_t s,
    std::size_t e, std::int32_t value)
  {
    for (std::int32_t* out : { row, first, last })
    {
      if (out)
      {
        std::fill(out + s, out + e, value);
      }
    }
  }

  std::int32_t* FirstSlice = nullptr;
  std::int32_t* LastSlice = nullptr;
  std::vector<std::int64_t>* FirstVoxel = nullptr;
  const T* Data;
  Geometry G;
  const Bucketer<T>& Buckets;
  bool ValueBuckets;
  Ticker& Tick;
  std::vector<RIdx> RowStart;
  std::vector<SIdx> Start;
  std::vector<RIdx> Parent;
};

//------------------------------------------------------------------------------
HomoRegionSet Invalid(HomoRegionSet out, const char* message)
{
  out.Status = HomoRegionStatus::InvalidInput;
  out.ErrorMessage = message;
  return out;
}

/** One bucket per value: 8-bit integer data, unless range buckets are forced. */
template <typename T>
bool ValueBucketsFor(const HomoRegionOptions& options)
{
  return std::is_integral<T>::value && sizeof(T) == 1 && !options.ForceRangeBuckets;
}

//------------------------------------------------------------------------------
/**
 * The argument checks of ComputeHomoRegions(): fills out's Kind and VolumeExtent and `g`, or
 * makes `out` an InvalidInput result and returns false.
 */
template <typename T>
bool Validate(ScalarKind kind, const T* data, const int dims[3], const int origin[3],
  const HomoRegionOptions& options, HomoRegionSet& out, Geometry& g)
{
  out.Kind = kind;
  if (!dims || !origin)
  {
    out = Invalid(out, "null dims or origin");
    return false;
  }
  for (int a = 0; a < 3; ++a)
  {
    if (dims[a] < 0)
    {
      out = Invalid(out, "negative dimension");
      return false;
    }
    const std::int64_t last = static_cast<std::int64_t>(origin[a]) + dims[a] - 1;
    if (last > std::numeric_limits<int>::max())
    {
      out = Invalid(out, "extent does not fit in int");
      return false;
    }
    out.VolumeExtent[2 * a] = origin[a];
    out.VolumeExtent[2 * a + 1] = static_cast<int>(last);
    g.Origin[a] = origin[a];
  }
  g.Nx = static_cast<std::size_t>(dims[0]);
  g.Ny = static_cast<std::size_t>(dims[1]);
  g.Nz = static_cast<std::size_t>(dims[2]);
  if (!ValueBucketsFor<T>(options))
  {
    if (options.NumberOfBuckets < 1 || options.NumberOfBuckets > MaxNumberOfBuckets)
    {
      out = Invalid(out, "NumberOfBuckets must be in [1, 65535]");
      return false;
    }
    if (options.UseBucketRange &&
      !(std::isfinite(options.BucketRange[0]) && std::isfinite(options.BucketRange[1]) &&
        options.BucketRange[0] <= options.BucketRange[1]))
    {
      out = Invalid(out, "BucketRange must be finite with BucketRange[0] <= BucketRange[1]");
      return false;
    }
  }
  if (g.Nx * g.Ny * g.Nz > 0 && !data)
  {
    out = Invalid(out, "null scalar pointer");
    return false;
  }
  return true;
}

//------------------------------------------------------------------------------
/**
 * The finite range pass and the bucketing of ComputeHomoRegions() (DataRange, the finite and
 * non-finite counts, ValueBuckets, NumberOfBuckets, BucketLo and BucketHi). False when aborted
 * (Status Aborted).
 */
template <typename T>
bool ScanAndBucket(const T* data, const Geometry& g, const HomoRegionOptions& options,
  Ticker& ticker, HomoRegionSet& out)
{
  if (g.Nx * g.Ny * g.Nz > 0 && !ScanRange(data, g, ticker, out))
  {
    out.Status = HomoRegionStatus::Aborted;
    return false;
  }
  const bool valueBuckets = ValueBucketsFor<T>(options);
  out.ValueBuckets = valueBuckets;
  if (valueBuckets)
  {
    out.NumberOfBuckets = 256;
    out.BucketLo = static_cast<double>(std::numeric_limits<T>::min());
    out.BucketHi = out.BucketLo + 255.0;
  }
  else
  {
    out.NumberOfBuckets = options.NumberOfBuckets;
    if (options.UseBucketRange)
    {
      out.BucketLo = options.BucketRange[0];
      out.BucketHi = options.BucketRange[1];
    }
    else
    {
      out.BucketLo = out.DataRange[0];
      out.BucketHi = out.DataRange[1];
    }
  }
  return true;
}

//------------------------------------------------------------------------------
template <typename T>
HomoRegionSet ComputeTyped(ScalarKind kind, const T* data, const int dims[3], const int origin[3],
  const HomoRegionOptions& options)
{
  HomoRegionSet out;
  Geometry g;
  if (!Validate(kind, data, dims, origin, options, out, g))
  {
    return out;
  }
  const bool valueBuckets = ValueBucketsFor<T>(options);
  const std::size_t voxels = g.Nx * g.Ny * g.Nz;
  const std::size_t rows = g.Ny * g.Nz;
  Ticker ticker(options, static_cast<double>(rows) * (RangeWork + CountWork + RunWork + FinalWork));
  if (!ScanAndBucket(data, g, options, ticker, out))
  {
    return out;
  }
  if (voxels == 0)
  {
    if (options.FirstVoxelOutput)
    {
      options.FirstVoxelOutput->clear();
    }
    ticker.Finish();
    return out;
  }

  const Bucketer<T> bucketer(
    valueBuckets, RangeBucketing(out.BucketLo, out.BucketHi, out.NumberOfBuckets));
  HomoRegionStatus status;
  const bool smallRuns = voxels + 1 < static_cast<std::size_t>(0xFFFFFFFFu);
  const bool shortRows = g.Nx <= 65536;
  if (smallRuns && shortRows)
  {
    RunLabeler<T, std::uint16_t, std::uint32_t> labeler(data, g, bucketer, valueBuckets, ticker);
    status = labeler.Execute(options, out);
  }
  else if (smallRuns)
  {
    RunLabeler<T, std::uint32_t, std::uint32_t> labeler(data, g, bucketer, valueBuckets, ticker);
    status = labeler.Execute(options, out);
  }
  else if (shortRows)
  {
    RunLabeler<T, std::uint16_t, std::uint64_t> labeler(data, g, bucketer, valueBuckets, ticker);
    status = labeler.Execute(options, out);
  }
  else
  {
    RunLabeler<T, std::uint32_t, std::uint64_t> labeler(data, g, bucketer, valueBuckets, ticker);
    status = labeler.Execute(options, out);
  }
  out.Status = status;
  if (status != HomoRegionStatus::Success)
  {
    // Drop partial results (and their memory).
    std::vector<int>().swap(out.Bucket);
    std::vector<std::array<int, 6>>().swap(out.Extent);
    std::vector<std::int64_t>().swap(out.VoxelCount);
    std::vector<std::array<double, 2>>().swap(out.ValueRange);
    if (options.FirstVoxelOutput)
    {
      std::vector<std::int64_t>().swap(*options.FirstVoxelOutput);
    }
    return out;
  }
  ticker.Finish();
  return out;
}

//------------------------------------------------------------------------------
/** Float bounds of a double interval, rounded outwards. */
float FloatBelow(double v)
{
  float f = static_cast<float>(v);
  return static_cast<double>(f) > v ? std::nextafter(f, -std::numeric_limits<float>::infinity())
                                    : f;
}

float FloatAbove(double v)
{
  float f = static_cast<float>(v);
  return static_cast<double>(f) < v ? std::nextafter(f, std::numeric_limits<float>::infinity()) : f;
}

//------------------------------------------------------------------------------
template <typename T>
BrickRegionSet ComputeBrickTyped(ScalarKind kind, const T* data, const int dims[3],
  const int origin[3], int brickSize, const HomoRegionOptions& options)
{
  BrickRegionSet out;
  HomoRegionSet& h = out.Header;
  Geometry g;
  if (!Validate(kind, data, dims, origin, options, h, g))
  {
    return out;
  }
  const int bs = std::max(2, std::min(32, brickSize));
  out.BrickSize = bs;
  const std::size_t n[3] = { g.Nx, g.Ny, g.Nz };
  std::size_t bricks = 1;
  for (int a = 0; a < 3; ++a)
  {
    out.Bricks[a] = static_cast<int>((n[a] + bs - 1) / bs);
    bricks *= static_cast<std::size_t>(out.Bricks[a]);
  }
  const std::size_t rows = g.Ny * g.Nz;
  // Range pass, then each row once per brick along x.
  Ticker ticker(options, static_cast<double>(rows) * (RangeWork + std::max(1, out.Bricks[0])));
  if (!ScanAndBucket(data, g, options, ticker, h))
  {
    return out;
  }
  if (bricks == 0 || g.Nx * g.Ny * g.Nz == 0)
  {
    out.First.assign(bricks + 1, 0);
    ticker.Finish();
    return out;
  }
  const bool valueBuckets = h.ValueBuckets;
  const Bucketer<T> bucketer(
    valueBuckets, RangeBucketing(h.BucketLo, h.BucketHi, h.NumberOfBuckets));
  // One slot per bucket, valid for the brick whose stamp it carries.
  struct Slot
  {
    std::uint64_t Stamp = 0;
    int Lo[3];
    int Hi[3];
    std::uint32_t Count;
    double ValueLo;
    double ValueHi;
  };
  std::vector<Slot> table(static_cast<std::size_t>(h.NumberOfBuckets));
  std::vector<std::uint16_t> touched;
  std::vector<std::uint16_t> codes(static_cast<std::size_t>(bs));
  out.First.reserve(bricks + 1);
  out.First.push_back(0);
  std::uint64_t stamp = 0;
  for (int bk = 0; bk < out.Bricks[2]; ++bk)
  {
    const int k0 = bk * bs, k1 = std::min(static_cast<int>(g.Nz), k0 + bs);
    for (int bj = 0; bj < out.Bricks[1]; ++bj)
    {
      const int j0 = bj * bs, j1 = std::min(static_cast<int>(g.Ny), j0 + bs);
      for (int bi = 0; bi < out.Bricks[0]; ++bi)
      {
        const int i0 = bi * bs, i1 = std::min(static_cast<int>(g.Nx), i0 + bs);
        const int w = i1 - i0;
        ++stamp;
        touched.clear();
        for (int k = k0; k < k1; ++k)
        {
          for (int j = j0; j < j1; ++j)
          {
            const T* row = data + (static_cast<std::size_t>(k) * g.Ny + j) * g.Nx + i0;
            bucketer.Fill(row, static_cast<std::size_t>(w), codes.data());
            for (int x = 0; x < w; ++x)
            {
              const std::uint16_t b = codes[x];
              if (b == NonFiniteBucket)
              {
                continue;
              }
              Slot& slot = table[b];
              const int at[3] = { x, j - j0, k - k0 };
              const double v = static_cast<double>(row[x]);
              if (slot.Stamp != stamp)
              {
                slot.Stamp = stamp;
                for (int a = 0; a < 3; ++a)
                {
                  slot.Lo[a] = slot.Hi[a] = at[a];
                }
                slot.Count = 0;
                slot.ValueLo = slot.ValueHi = v;
                touched.push_back(b);
              }
              for (int a = 0; a < 3; ++a)
              {
                slot.Lo[a] = std::min(slot.Lo[a], at[a]);
                slot.Hi[a] = std::max(slot.Hi[a], at[a]);
              }
              ++slot.Count;
              if (!valueBuckets)
              {
                slot.ValueLo = std::min(slot.ValueLo, v);
                slot.ValueHi = std::max(slot.ValueHi, v);
              }
            }
          }
        }
        for (std::uint16_t b : touched)
        {
          const Slot& slot = table[b];
          out.Bucket.push_back(b);
          std::uint32_t box = 0;
          for (int a = 0; a < 3; ++a)
          {
            box |= static_cast<std::uint32_t>(slot.Lo[a]) << (10 * a);
            box |= static_cast<std::uint32_t>(slot.Hi[a]) << (10 * a + 5);
          }
          out.Box.push_back(box);
          out.VoxelCount.push_back(static_cast<std::uint16_t>(slot.Count));
          if (!valueBuckets)
          {
            out.ValueLo.push_back(FloatBelow(slot.ValueLo));
            out.ValueHi.push_back(FloatAbove(slot.ValueHi));
          }
        }
        out.First.push_back(out.Bucket.size());
        if (!ticker.Advance(static_cast<double>((k1 - k0) * (j1 - j0))))
        {
          BrickRegionSet aborted;
          aborted.Header = h;
          aborted.Header.Status = HomoRegionStatus::Aborted;
          return aborted;
        }
      }
    }
  }
  out.Bucket.shrink_to_fit();
  out.Box.shrink_to_fit();
  out.VoxelCount.shrink_to_fit();
  out.ValueLo.shrink_to_fit();
  out.ValueHi.shrink_to_fit();
  ticker.Finish();
  return out;
}

//------------------------------------------------------------------------------
void CopyHeader(const HomoRegionSet& in, HomoRegionSet& out)
{
  out.Status = in.Status;
  out.ErrorMessage = in.ErrorMessage;
  out.Kind = in.Kind;
  out.VolumeExtent = in.VolumeExtent;
  out.ValueBuckets = in.ValueBuckets;
  out.NumberOfBuckets = in.NumberOfBuckets;
  out.BucketLo = in.BucketLo;
  out.BucketHi = in.BucketHi;
  out.DataRange = in.DataRange;
  out.NumberOfFiniteVoxels = in.NumberOfFiniteVoxels;
  out.NumberOfNonFiniteVoxels = in.NumberOfNonFiniteVoxels;
}

//------------------------------------------------------------------------------
/**
 * Opacity sampled once on a grid over the data range, with a prefix count of positive samples so
 * that "is the opacity positive at some sample of [a, b]" costs O(1).
 */
class OpacitySampler
{
public:
  OpacitySampler(const HomoRegionSet& set, const OpacityFunction& opacity, int samplesPerBucket)
    : Opacity(opacity)
  {
    if (!opacity)
    {
      this->Everything = true; // no transfer function: conservatively everything is visible
      return;
    }
    if (set.NumberOfFiniteVoxels <= 0)
    {
      return; // nothing to sample; no region exists
    }
    this->Lo = set.DataRange[0];
    this->Hi = set.DataRange[1];
    const int spb = std::max(1, std::min(4096, samplesPerBucket));
    const double intervals =
      std::min(static_cast<double>(std::max(1, set.NumberOfBuckets)) * spb, 1048576.0);
    const double exactLimit = 9007199254740992.0; // 2^53
    if (IsIntegerKind(set.Kind) && this->Hi - this->Lo <= std::max(65535.0, intervals) &&
      std::fabs(this->Lo) <= exactLimit && std::fabs(this->Hi) <= exactLimit)
    {
      this->Exact = true;
      this->M = static_cast<std::int64_t>(this->Hi - this->Lo) + 1;
    }
    else if (this->Hi > this->Lo)
    {
      this->M = static_cast<std::int64_t>(intervals) + 1;
      this->HalfStep = (0.5 * this->Hi - 0.5 * this->Lo) / static_cast<double>(this->M - 1);
    }
    else
    {
      this->M = 1;
    }
    this->Prefix.resize(static_cast<std::size_t>(this->M) + 1);
    this->Prefix[0] = 0;
    for (std::int64_t i = 0; i < this->M; ++i)
    {
      const bool positive = opacity(this->SampleValue(i)) > 0.0;
      this->Prefix[i + 1] = this->Prefix[i] + (positive ? 1u : 0u);
    }
  }

  /** Whether the opacity is (as far as sampled) positive somewhere on [a, b]. */
  bool Any(double a, double b) const
  {
    if (this->Everything)
    {
      return true;
    }
    if (this->M == 0)
    {
      return false;
    }
    a = std::max(a, this->Lo);
    b = std::min(b, this->Hi);
    if (!(a <= b))
    {
      return false;
    }
    // Grid points inside [a, b] (in exact mode a and b are grid points themselves).
    const std::int64_t i0 = static_cast<std::int64_t>(std::ceil(this->Pos(a)));
    const std::int64_t i1 = static_cast<std::int64_t>(std::floor(this->Pos(b)));
    if (i0 <= i1 && this->Prefix[i1 + 1] > this->Prefix[i0])
    {
      return true;
    }
    if (this->Exact)
    {
      return false;
    }
    // Plus the exact end points, so that single-valued ranges are decided exactly.
    return this->Opacity(a) > 0.0 || (b > a && this->Opacity(b) > 0.0);
  }

private:
  double SampleValue(std::int64_t i) const
  {
    if (this->Exact)
    {
      return this->Lo + static_cast<double>(i);
    }
    if (i >= this->M - 1)
    {
      return this->Hi;
    }
    return 2.0 * (0.5 * this->Lo + static_cast<double>(i) * this->HalfStep);
  }

  double Pos(double v) const
  {
    if (this->Exact)
    {
      return v - this->Lo;
    }
    if (this->M <= 1)
    {
      return 0.0;
    }
    const double p = (0.5 * v - 0.5 * this->Lo) / this->HalfStep;
    return std::max(0.0, std::min(static_cast<double>(this->M - 1), p));
  }

  const OpacityFunction& Opacity;
  bool Everything = false;
  bool Exact = false;
  double Lo = 0.0;
  double Hi = 0.0;
  double HalfStep = 1.0;
  std::int64_t M = 0;
  std::vector<std::uint32_t> Prefix;
};

//------------------------------------------------------------------------------
using Box = std::array<int, 6>;

inline bool IsEmptyBox(const Box& b)
{
  return b[0] > b[1];
}

inline Box EmptyBox()
{
  const int hi = std::numeric_limits<int>::max();
  const int lo = std::numeric_limits<int>::min();
  return { { hi, lo, hi, lo, hi, lo } };
}

inline void MergeBox(Box& into, const Box& b)
{
  into[0] = std::min(into[0], b[0]);
  into[1] = std::max(into[1], b[1]);
  into[2] = std::min(into[2], b[2]);
  into[3] = std::max(into[3], b[3]);
  into[4] = std::min(into[4], b[4]);
  into[5] = std::max(into[5], b[5]);
}

inline std::int64_t BoxVolume(const Box& b)
{
  return static_cast<std::int64_t>(b[1] - b[0] + 1) * (b[3] - b[2] + 1) * (b[5] - b[4] + 1);
}

/**
 * k-d hierarchy over a brick grid with a tree-knapsack table per node: Cost[k] = least total
 * volume of at most k disjoint boxes covering the node's content.
 */
class BoxPacker
{
public:
  BoxPacker(const std::vector<Box>& leaves, const int grid[3], int budget)
    : Leaves(leaves)
    , Budget(budget)
  {
    for (int a = 0; a < 3; ++a)
    {
      this->Grid[a] = grid[a];
    }
  }

  /** Builds the hierarchy; returns the root node or -1 when all bricks are empty. */
  int Build()
  {
    const std::array<int, 3> lo{ { 0, 0, 0 } };
    const std::array<int, 3> hi{ { this->Grid[0], this->Grid[1], this->Grid[2] } };
    return this->BuildNode(lo, hi);
  }

  /** Appends the boxes of the best solution for node with at most k boxes. */
  void Emit(int node, int k, std::vector<Box>& boxes) const
  {
    const Node& n = this->Nodes[node];
    const std::int64_t* f = this->Pool.data() + n.Offset;
    k = std::min(k, n.K);
    while (k > 1 && f[k - 1] == f[k])
    {
      --k; // fewest boxes for the same volume
    }
    if (k <= 1 || n.Left < 0)
    {
      boxes.push_back(n.Bounds);
      return;
    }
    const Node& l = this->Nodes[n.Left];
    const Node& r = this->Nodes[n.Right];
    const std::int64_t* fl = this->Pool.data() + l.Offset;
    const std::int64_t* fr = this->Pool.data() + r.Offset;
    for (int i = std::max(1, k - r.K); i <= std::min(l.K, k - 1); ++i)
    {
      if (fl[i] + fr[k - i] == f[k])
      {
        this->Emit(n.Left, i, boxes);
        this->Emit(n.Right, k - i, boxes);
        return;
      }
    }
    boxes.push_back(n.Bounds); // not reached: f[k] is always realised by some split
  }

  int RootBudget(int root) const { return this->Nodes[root].K; }

private:
  struct Node
  {
    Box Bounds;
    int Left;
    int Right;
    int K;              ///< largest useful budget, min(non-empty leaves below, Budget)
    std::size_t Offset; ///< Pool[Offset + k] = cost with at most k boxes, k = 0..K
  };

  static constexpr std::int64_t Infinite = std::numeric_limits<std::int64_t>::max() / 4;

  int BuildNode(const std::array<int, 3>& lo, const std::array<int, 3>& hi)
  {
    int axis = 0;
    for (int a = 1; a < 3; ++a)
    {
      if (hi[a] - lo[a] > hi[axis] - lo[axis])
      {
        axis = a;
      }
    }
    if (hi[axis] - lo[axis] <= 1)
    {
      const Box& leaf = this->Leaves[static_cast<std::size_t>(lo[0]) +
        static_cast<std::size_t>(this->Grid[0]) *
          (static_cast<std::size_t>(lo[1]) + static_cast<std::size_t>(this->Grid[1]) * lo[2])];
      if (IsEmptyBox(leaf))
      {
        return -1;
      }
      const std::size_t offset = this->Pool.size();
      this->Pool.push_back(Infinite);
      this->Pool.push_back(BoxVolume(leaf));
      this->Nodes.push_back(Node{ leaf, -1, -1, 1, offset });
      return static_cast<int>(this->Nodes.size() - 1);
    }
    const int mid = lo[axis] + (hi[axis] - lo[axis]) / 2;
    std::array<int, 3> leftHi = hi;
    std::array<int, 3> rightLo = lo;
    leftHi[axis] = mid;
    rightLo[axis] = mid;
    const int left = this->BuildNode(lo, leftHi);
    const int right = this->BuildNode(rightLo, hi);
    if (left < 0)
    {
      return right;
    }
    if (right < 0)
    {
      return left;
    }
    const Node& l = this->Nodes[left];
    const Node& r = this->Nodes[right];
    Box bounds = l.Bounds;
    MergeBox(bounds, r.Bounds);
    const int kl = l.K;
    const int kr = r.K;
    const int k = std::min(this->Budget, kl + kr);
    const std::size_t lOffset = l.Offset;
    const std::size_t rOffset = r.Offset;
    const std::size_t offset = this->Pool.size();
    this->Pool.resize(offset + static_cast<std::size_t>(k) + 1, Infinite);
    std::int64_t* f = this->Pool.data() + offset;
    const std::int64_t* fl = this->Pool.data() + lOffset;
    const std::int64_t* fr = this->Pool.data() + rOffset;
    f[1] = BoxVolume(bounds);
    for (int i = 1; i <= kl && i + 1 <= k; ++i)
    {
      const std::int64_t ci = fl[i];
      const int jmax = std::min(kr, k - i);
      for (int j = 1; j <= jmax; ++j)
      {
        const std::int64_t c = ci + fr[j];
        if (c < f[i + j])
        {
          f[i + j] = c;
        }
      }
    }
    for (int i = 2; i <= k; ++i)
    {
      f[i] = std::min(f[i], f[i - 1]);
    }
    this->Nodes.push_back(Node{ bounds, left, right, k, offset });
    return static_cast<int>(this->Nodes.size() - 1);
  }

  const std::vector<Box>& Leaves;
  int Grid[3];
  int Budget;
  std::vector<Node> Nodes;
  std::vector<std::int64_t> Pool;
};

//------------------------------------------------------------------------------
/**
 * ComputeVisibleBoxes()'s method over the visible boxes that forEach(add) hands to
 * add(extent, voxels) (inclusive extents in caller coordinates).
 */
template <typename ForEach>
VisibleBoxSet CoverBoxes(const std::array<int, 6>& whole, int maxBoxes, ForEach forEach)
{
  VisibleBoxSet result;
  const int budget = std::max(1, maxBoxes);
  int dims[3];
  for (int a = 0; a < 3; ++a)
  {
    dims[a] = whole[2 * a + 1] - whole[2 * a] + 1;
    if (dims[a] <= 0)
    {
      return result;
    }
  }

  // Brick grid of at most 'target' bricks, as close to cubic bricks as the dims allow. The tree
  // knapsack costs about bricks * min(budget, bricks) steps, so the brick count per box shrinks
  // for large budgets: 16 per box up to 1024 boxes, then 2^24 / budget bricks, and from 4096
  // boxes on as many bricks as boxes (then every brick box is output, no knapsack needed).
  const std::int64_t total = static_cast<std::int64_t>(dims[0]) * dims[1] * dims[2];
  std::int64_t target;
  if (budget <= 1024)
  {
    target = 16 * static_cast<std::int64_t>(budget);
  }
  else if (budget < 4096)
  {
    target = (std::int64_t(1) << 24) / budget;
  }
  else
  {
    target = budget;
  }
  target = std::max<std::int64_t>(64, std::min<std::int64_t>(32768, target));
  int brick[3] = { 1, 1, 1 };
  int grid[3] = { dims[0], dims[1], dims[2] };
  if (total > target)
  {
    double s = std::cbrt(static_cast<double>(total) / static_cast<double>(target));
    for (;;)
    {
      std::int64_t count = 1;
      for (int a = 0; a < 3; ++a)
      {
        brick[a] = std::max(1, std::min(dims[a], static_cast<int>(std::lround(s))));
        grid[a] = (dims[a] + brick[a] - 1) / brick[a];
        count *= grid[a];
      }
      if (count <= target)
      {
        break;
      }
      s *= 1.05;
    }
  }

  // Each brick keeps the bounding box of the visible boxes clipped to it (local coords).
  std::vector<Box> leaves(static_cast<std::size_t>(grid[0]) * grid[1] * grid[2], EmptyBox());
  forEach(
    [&](const std::array<int, 6>& extent, std::int64_t voxels)
    {
      ++result.NumberOfVisibleRegions;
      result.VisibleVoxels += voxels;
      Box b;
      int b0[3];
      int b1[3];
      for (int a = 0; a < 3; ++a)
      {
        b[2 * a] = std::max(0, extent[2 * a] - whole[2 * a]);
        b[2 * a + 1] = std::min(dims[a] - 1, extent[2 * a + 1] - whole[2 * a]);
        b0[a] = b[2 * a] / brick[a];
        b1[a] = b[2 * a + 1] / brick[a];
      }
      if (IsEmptyBox(b) || b[2] > b[3] || b[4] > b[5])
      {
        return;
      }
      for (int bz = b0[2]; bz <= b1[2]; ++bz)
      {
        for (int by = b0[1]; by <= b1[1]; ++by)
        {
          for (int bx = b0[0]; bx <= b1[0]; ++bx)
          {
            const int cell[3] = { bx, by, bz };
            Box clipped;
            for (int a = 0; a < 3; ++a)
            {
              clipped[2 * a] = std::max(b[2 * a], cell[a] * brick[a]);
              clipped[2 * a + 1] = std::min(b[2 * a + 1], cell[a] * brick[a] + brick[a] - 1);
            }
            MergeBox(leaves[static_cast<std::size_t>(bx) +
                       static_cast<std::size_t>(grid[0]) *
                         (static_cast<std::size_t>(by) + static_cast<std::size_t>(grid[1]) * bz)],
              clipped);
          }
        }
      }
    });
  if (result.NumberOfVisibleRegions == 0)
  {
    return result;
  }

  std::int64_t occupied = 0;
  for (const Box& leaf : leaves)
  {
    occupied += IsEmptyBox(leaf) ? 0 : 1;
  }
  if (occupied <= budget)
  {
    // Every brick box fits the budget; merging could only add volume.
    for (const Box& leaf : leaves)
    {
      if (!IsEmptyBox(leaf))
      {
        result.Boxes.push_back(leaf);
      }
    }
  }
  else
  {
    BoxPacker packer(leaves, grid, budget);
    const int root = packer.Build();
    packer.Emit(root, std::min(budget, packer.RootBudget(root)), result.Boxes);
  }
  for (Box& b : result.Boxes)
  {
    for (int a = 0; a < 3; ++a)
    {
      b[2 * a] += whole[2 * a];
      b[2 * a + 1] += whole[2 * a];
    }
    result.CoveredVoxels += BoxVolume(b);
  }
  return result;
}

} // anonymous namespace

//------------------------------------------------------------------------------
std::size_t ScalarKindSize(ScalarKind kind)
{
  switch (kind)
  {
    case ScalarKind::Int8:
    case ScalarKind::UInt8:
      return 1;
    case ScalarKind::Int16:
    case ScalarKind::UInt16:
      return 2;
    case ScalarKind::Int32:
    case ScalarKind::UInt32:
    case ScalarKind::Float32:
      return 4;
    case ScalarKind::Int64:
    case ScalarKind::UInt64:
    case ScalarKind::Float64:
      return 8;
  }
  return 0;
}

//------------------------------------------------------------------------------
bool IsIntegerKind(ScalarKind kind)
{
  return kind != ScalarKind::Float32 && kind != ScalarKind::Float64;
}

//------------------------------------------------------------------------------
int HomoRegionSet::ComputeBucket(double value) const
{
  if (!std::isfinite(value) || this->NumberOfBuckets < 1)
  {
    return -1;
  }
  if (this->ValueBuckets)
  {
    const double b = value - this->BucketLo;
    if (b != std::floor(b) || b < 0.0 || b > 255.0)
    {
      return -1;
    }
    return static_cast<int>(b);
  }
  return RangeBucketing(this->BucketLo, this->BucketHi, this->NumberOfBuckets)(value);
}

//------------------------------------------------------------------------------
std::array<double, 2> HomoRegionSet::GetBucketInterval(int b) const
{
  if (this->ValueBuckets)
  {
    const double v = this->BucketLo + b;
    return { { v, v } };
  }
  const double n = std::max(1, this->NumberOfBuckets);
  const double w = this->BucketHi - this->BucketLo;
  return { { this->BucketLo + w * (b / n), this->BucketLo + w * ((b + 1) / n) } };
}

//------------------------------------------------------------------------------
HomoRegionSet ComputeHomoRegions(ScalarKind kind, const void* scalars, const int dims[3],
  const int origin[3], const HomoRegionOptions& options)
{
  switch (kind)
  {
    case ScalarKind::Int8:
      return ComputeTyped(kind, static_cast<const std::int8_t*>(scalars), dims, origin, options);
    case ScalarKind::UInt8:
      return ComputeTyped(kind, static_cast<const std::uint8_t*>(scalars), dims, origin, options);
    case ScalarKind::Int16:
      return ComputeTyped(kind, static_cast<const std::int16_t*>(scalars), dims, origin, options);
    case ScalarKind::UInt16:
      return ComputeTyped(kind, static_cast<const std::uint16_t*>(scalars), dims, origin, options);
    case ScalarKind::Int32:
      return ComputeTyped(kind, static_cast<const std::int32_t*>(scalars), dims, origin, options);
    case ScalarKind::UInt32:
      return ComputeTyped(kind, static_cast<const std::uint32_t*>(scalars), dims, origin, options);
    case ScalarKind::Int64:
      return ComputeTyped(kind, static_cast<const std::int64_t*>(scalars), dims, origin, options);
    case ScalarKind::UInt64:
      return ComputeTyped(kind, static_cast<const std::uint64_t*>(scalars), dims, origin, options);
    case ScalarKind::Float32:
      return ComputeTyped(kind, static_cast<const float*>(scalars), dims, origin, options);
    case ScalarKind::Float64:
      return ComputeTyped(kind, static_cast<const double*>(scalars), dims, origin, options);
  }
  HomoRegionSet out;
  return Invalid(out, "unknown scalar kind");
}

//------------------------------------------------------------------------------
bool ComputeFiniteRange(ScalarKind kind, const void* values, std::size_t count,
  std::array<double, 2>& range, std::int64_t* nonFinite)
{
  if (count == 0 || !values)
  {
    return false;
  }
  switch (kind)
  {
    case ScalarKind::Int8:
      return FiniteRangeTyped(static_cast<const std::int8_t*>(values), count, range, nonFinite);
    case ScalarKind::UInt8:
      return FiniteRangeTyped(static_cast<const std::uint8_t*>(values), count, range, nonFinite);
    case ScalarKind::Int16:
      return FiniteRangeTyped(static_cast<const std::int16_t*>(values), count, range, nonFinite);
    case ScalarKind::UInt16:
      return FiniteRangeTyped(static_cast<const std::uint16_t*>(values), count, range, nonFinite);
    case ScalarKind::Int32:
      return FiniteRangeTyped(static_cast<const std::int32_t*>(values), count, range, nonFinite);
    case ScalarKind::UInt32:
      return FiniteRangeTyped(static_cast<const std::uint32_t*>(values), count, range, nonFinite);
    case ScalarKind::Int64:
      return FiniteRangeTyped(static_cast<const std::int64_t*>(values), count, range, nonFinite);
    case ScalarKind::UInt64:
      return FiniteRangeTyped(static_cast<const std::uint64_t*>(values), count, range, nonFinite);
    case ScalarKind::Float32:
      return FiniteRangeTyped(static_cast<const float*>(values), count, range, nonFinite);
    case ScalarKind::Float64:
      return FiniteRangeTyped(static_cast<const double*>(values), count, range, nonFinite);
  }
  return false;
}

//------------------------------------------------------------------------------
HomoRegionSet ComputeBucketBoxes(const HomoRegionSet& regions)
{
  HomoRegionSet out;
  CopyHeader(regions, out);
  const std::size_t n = regions.GetNumberOfRegions();
  int slots = std::max(0, regions.NumberOfBuckets);
  for (std::size_t r = 0; r < n; ++r)
  {
    slots = std::max(slots, regions.Bucket[r] + 1);
  }
  std::vector<int> slot(static_cast<std::size_t>(slots), -1);
  for (std::size_t r = 0; r < n; ++r)
  {
    if (regions.Bucket[r] >= 0)
    {
      slot[regions.Bucket[r]] = 0;
    }
  }
  int used = 0;
  for (int b = 0; b < slots; ++b)
  {
    if (slot[b] == 0)
    {
      slot[b] = used++;
      out.Bucket.push_back(b);
    }
  }
  out.Extent.assign(used, EmptyBox());
  out.VoxelCount.assign(used, 0);
  const double inf = std::numeric_limits<double>::infinity();
  out.ValueRange.assign(used, { { inf, -inf } });
  for (std::size_t r = 0; r < n; ++r)
  {
    if (regions.Bucket[r] < 0)
    {
      continue;
    }
    const int s = slot[regions.Bucket[r]];
    MergeBox(out.Extent[s], regions.Extent[r]);
    out.VoxelCount[s] += regions.VoxelCount[r];
    out.ValueRange[s][0] = std::min(out.ValueRange[s][0], regions.ValueRange[r][0]);
    out.ValueRange[s][1] = std::max(out.ValueRange[s][1], regions.ValueRange[r][1]);
  }
  return out;
}

//------------------------------------------------------------------------------
std::vector<std::uint8_t> ComputeVisibleRegions(
  const HomoRegionSet& regions, const OpacityFunction& opacity, int samplesPerBucket)
{
  const OpacitySampler sampler(regions, opacity, samplesPerBucket);
  const std::size_t n = regions.GetNumberOfRegions();
  std::vector<std::uint8_t> visible(n);
  for (std::size_t r = 0; r < n; ++r)
  {
    visible[r] = sampler.Any(regions.ValueRange[r][0], regions.ValueRange[r][1]) ? 1 : 0;
  }
  return visible;
}

//------------------------------------------------------------------------------
std::vector<std::uint8_t> ComputeVisibleBuckets(
  const HomoRegionSet& regions, const OpacityFunction& opacity, int samplesPerBucket)
{
  const OpacitySampler sampler(regions, opacity, samplesPerBucket);
  const int n = std::max(0, regions.NumberOfBuckets);
  std::vector<std::uint8_t> visible(static_cast<std::size_t>(n), 0);
  if (regions.NumberOfFiniteVoxels <= 0)
  {
    return visible;
  }
  for (int b = 0; b < n; ++b)
  {
    std::array<double, 2> range = regions.GetBucketInterval(b);
    if (!regions.ValueBuckets)
    {
      if (b == 0)
      {
        range[0] = regions.DataRange[0];
      }
      if (b == n - 1)
      {
        range[1] = regions.DataRange[1];
      }
    }
    range[0] = std::max(range[0], regions.DataRange[0]);
    range[1] = std::min(range[1], regions.DataRange[1]);
    if (range[0] <= range[1])
    {
      visible[b] = sampler.Any(range[0], range[1]) ? 1 : 0;
    }
  }
  return visible;
}

//------------------------------------------------------------------------------
std::vector<std::uint8_t> VisibleRegionsFromBuckets(
  const HomoRegionSet& regions, const std::vector<std::uint8_t>& bucketVisible)
{
  const std::size_t n = regions.GetNumberOfRegions();
  std::vector<std::uint8_t> visible(n);
  for (std::size_t r = 0; r < n; ++r)
  {
    const int b = regions.Bucket[r];
    visible[r] =
      (b < 0 || static_cast<std::size_t>(b) >= bucketVisible.size() || bucketVisible[b]) ? 1 : 0;
  }
  return visible;
}

//------------------------------------------------------------------------------
VisibleBoxSet ComputeVisibleBoxes(
  const HomoRegionSet& regions, const std::vector<std::uint8_t>& regionVisible, int maxBoxes)
{
  return CoverBoxes(regions.VolumeExtent, maxBoxes,
    [&](auto&& add)
    {
      const std::size_t n = regions.GetNumberOfRegions();
      for (std::size_t r = 0; r < n; ++r)
      {
        if (r >= regionVisible.size() || regionVisible[r])
        {
          add(regions.Extent[r], regions.VoxelCount[r]);
        }
      }
    });
}

//------------------------------------------------------------------------------
BrickRegionSet ComputeBrickRegions(ScalarKind kind, const void* scalars, const int dims[3],
  const int origin[3], int brickSize, const HomoRegionOptions& options)
{
  switch (kind)
  {
    case ScalarKind::Int8:
      return ComputeBrickTyped(
        kind, static_cast<const std::int8_t*>(scalars), dims, origin, brickSize, options);
    case ScalarKind::UInt8:
      return ComputeBrickTyped(
        kind, static_cast<const std::uint8_t*>(scalars), dims, origin, brickSize, options);
    case ScalarKind::Int16:
      return ComputeBrickTyped(
        kind, static_cast<const std::int16_t*>(scalars), dims, origin, brickSize, options);
    case ScalarKind::UInt16:
      return ComputeBrickTyped(
        kind, static_cast<const std::uint16_t*>(scalars), dims, origin, brickSize, options);
    case ScalarKind::Int32:
      return ComputeBrickTyped(
        kind, static_cast<const std::int32_t*>(scalars), dims, origin, brickSize, options);
    case ScalarKind::UInt32:
      return ComputeBrickTyped(
        kind, static_cast<const std::uint32_t*>(scalars), dims, origin, brickSize, options);
    case ScalarKind::Int64:
      return ComputeBrickTyped(
        kind, static_cast<const std::int64_t*>(scalars), dims, origin, brickSize, options);
    case ScalarKind::UInt64:
      return ComputeBrickTyped(
        kind, static_cast<const std::uint64_t*>(scalars), dims, origin, brickSize, options);
    case ScalarKind::Float32:
      return ComputeBrickTyped(
        kind, static_cast<const float*>(scalars), dims, origin, brickSize, options);
    case ScalarKind::Float64:
      return ComputeBrickTyped(
        kind, static_cast<const double*>(scalars), dims, origin, brickSize, options);
  }
  BrickRegionSet out;
  out.Header = Invalid(out.Header, "unknown scalar kind");
  return out;
}

//------------------------------------------------------------------------------
std::array<int, 6> BrickRegionSet::GetEntryExtent(std::size_t b, std::size_t e) const
{
  const std::size_t bx = b % this->Bricks[0];
  const std::size_t by = (b / this->Bricks[0]) % this->Bricks[1];
  const std::size_t bz = b / (static_cast<std::size_t>(this->Bricks[0]) * this->Bricks[1]);
  const std::size_t at[3] = { bx, by, bz };
  const std::uint32_t box = this->Box[e];
  std::array<int, 6> extent;
  for (int a = 0; a < 3; ++a)
  {
    const int base = this->Header.VolumeExtent[2 * a] + static_cast<int>(at[a]) * this->BrickSize;
    extent[2 * a] = base + static_cast<int>((box >> (10 * a)) & 31u);
    extent[2 * a + 1] = base + static_cast<int>((box >> (10 * a + 5)) & 31u);
  }
  return extent;
}

//------------------------------------------------------------------------------
std::array<double, 2> BrickRegionSet::GetEntryValueRange(std::size_t e) const
{
  if (this->Header.ValueBuckets)
  {
    const double v = this->Header.BucketLo + this->Bucket[e];
    return { { v, v } };
  }
  return { { static_cast<double>(this->ValueLo[e]), static_cast<double>(this->ValueHi[e]) } };
}

//------------------------------------------------------------------------------
std::size_t BrickRegionSet::GetMemoryBytes() const
{
  return this->First.capacity() * sizeof(std::uint64_t) +
    this->Bucket.capacity() * sizeof(std::uint16_t) + this->Box.capacity() * sizeof(std::uint32_t) +
    this->VoxelCount.capacity() * sizeof(std::uint16_t) +
    (this->ValueLo.capacity() + this->ValueHi.capacity()) * sizeof(float);
}

//------------------------------------------------------------------------------
VisibleBoxSet ComputeVisibleBoxes(
  const BrickRegionSet& regions, const OpacityFunction& opacity, int maxBoxes, int samplesPerBucket)
{
  const OpacitySampler sampler(regions.Header, opacity, samplesPerBucket);
  // Value buckets: one test per bucket.
  std::vector<std::uint8_t> bucketVisible;
  if (regions.Header.ValueBuckets)
  {
    bucketVisible.resize(256);
    for (int b = 0; b < 256; ++b)
    {
      const double v = regions.Header.BucketLo + b;
      bucketVisible[b] = sampler.Any(v, v) ? 1 : 0;
    }
  }
  return CoverBoxes(regions.Header.VolumeExtent, maxBoxes,
    [&](auto&& add)
    {
      const std::size_t bricks = regions.First.empty() ? 0 : regions.First.size() - 1;
      for (std::size_t b = 0; b < bricks; ++b)
      {
        for (std::uint64_t e = regions.First[b]; e < regions.First[b + 1]; ++e)
        {
          const bool visible = regions.Header.ValueBuckets
            ? bucketVisible[regions.Bucket[e]] != 0
            : sampler.Any(regions.ValueLo[e], regions.ValueHi[e]);
          if (visible)
          {
            add(regions.GetEntryExtent(b, e), regions.VoxelCount[e]);
          }
        }
      }
    });
}

} // namespace vdls
