// SPDX-License-Identifier: BSD-3-Clause
#include "vdlsNumpyRandom.h"

#include <array>
#include <cmath>
#include <vector>

namespace vdls
{
namespace bench
{
namespace
{
using u128 = unsigned __int128;

// numpy's SeedSequence (numpy/random/bit_generator.pyx): a pool of 4 words.
constexpr std::uint32_t InitA = 0x43b0d7e5;
constexpr std::uint32_t MultA = 0x931e8875;
constexpr std::uint32_t InitB = 0x8b51f9dd;
constexpr std::uint32_t MultB = 0x58f38ded;
constexpr std::uint32_t MixMultL = 0xca01f9dd;
constexpr std::uint32_t MixMultR = 0x4973f715;
constexpr int XShift = 16;
constexpr int PoolSize = 4;

std::uint32_t HashMix(std::uint32_t value, std::uint32_t& hashConst)
{
  value ^= hashConst;
  hashConst *= MultA;
  value *= hashConst;
  value ^= value >> XShift;
  return value;
}

std::uint32_t Mix(std::uint32_t x, std::uint32_t y)
{
  std::uint32_t result = MixMultL * x - MixMultR * y;
  result ^= result >> XShift;
  return result;
}

// SeedSequence(seed).generate_state(4, np.uint64), for an entropy of one 32-bit word.
std::array<std::uint64_t, 4> SeedState(std::uint32_t seed)
{
  std::array<std::uint32_t, PoolSize> pool{};
  std::uint32_t hashConst = InitA;
  for (int i = 0; i < PoolSize; ++i)
  {
    pool[i] = HashMix(i == 0 ? seed : 0u, hashConst);
  }
  for (int src = 0; src < PoolSize; ++src)
  {
    for (int dst = 0; dst < PoolSize; ++dst)
    {
      if (src != dst)
      {
        pool[dst] = Mix(pool[dst], HashMix(pool[src], hashConst));
      }
    }
  }
  std::array<std::uint32_t, 8> words{};
  std::uint32_t stateConst = InitB;
  for (int i = 0; i < 8; ++i)
  {
    std::uint32_t value = pool[i % PoolSize];
    value ^= stateConst;
    stateConst *= MultB;
    value *= stateConst;
    value ^= value >> XShift;
    words[i] = value;
  }
  std::array<std::uint64_t, 4> out{};
  for (int i = 0; i < 4; ++i)
  {
    out[i] = std::uint64_t(words[2 * i]) | (std::uint64_t(words[2 * i + 1]) << 32);
  }
  return out;
}

const u128 PCGMultiplier = (u128(2549297995355413924ULL) << 64) | 4865540595714422341ULL;

// numpy's ziggurat tables for the standard normal (numpy/random/src/distributions/
// ziggurat_constants.py): 256 layers, tail at r.
constexpr double ZigguratR = 3.6541528853610088;
constexpr double ZigguratInvR = 0.27366123732975828;
constexpr double ZigguratArea = 0.0049286732339746519;

struct ZigguratTables
{
  std::array<std::uint64_t, 256> Ki;
  std::array<double, 256> Wi;
  std::array<double, 256> Fi;

  ZigguratTables()
  {
    auto pdf = [](double x) { return std::exp(-0.5 * x * x); };
    std::array<double, 256> x{};
    x[0] = ZigguratR;
    for (int i = 1; i < 255; ++i)
    {
      x[i] = std::sqrt(-2 * std::log(pdf(x[i - 1]) + ZigguratArea / x[i - 1]));
    }
    x[255] = 0.0;
    std::array<double, 256> rev{};
    for (int i = 0; i < 256; ++i)
    {
      rev[i] = x[255 - i];
    }
    const double scale = 4503599627370496.0; // 2^52
    for (int i = 1; i < 256; ++i)
    {
      this->Ki[i] = static_cast<std::uint64_t>(std::nearbyint(rev[i - 1] / rev[i] * scale));
    }
    this->Ki[0] = static_cast<std::uint64_t>(
      std::nearbyint((ZigguratR * pdf(ZigguratR)) / ZigguratArea * scale));
    for (int i = 0; i < 256; ++i)
    {
      this->Wi[i] = rev[i] / scale;
      this->Fi[i] = pdf(rev[i]);
    }
    this->Wi[0] = ZigguratArea / pdf(ZigguratR) / scale;
  }
};

const ZigguratTables& Tables()
{
  static const ZigguratTables tables;
  return tables;
}
}

NumpyGenerator::NumpyGenerator(std::uint32_t seed)
{
  const std::array<std::uint64_t, 4> s = SeedState(seed);
  const u128 initState = (u128(s[0]) << 64) | s[1];
  const u128 initSeq = (u128(s[2]) << 64) | s[3];
  this->State = 0;
  this->Increment = (initSeq << 1) | 1;
  this->State = this->State * PCGMultiplier + this->Increment;
  this->State += initState;
  this->State = this->State * PCGMultiplier + this->Increment;
}

std::uint64_t NumpyGenerator::NextUInt64()
{
  this->State = this->State * PCGMultiplier + this->Increment;
  const std::uint64_t folded =
    static_cast<std::uint64_t>(this->State >> 64) ^ static_cast<std::uint64_t>(this->State);
  const unsigned rot = static_cast<unsigned>(this->State >> 122);
  return (folded >> rot) | (folded << ((64 - rot) & 63));
}

double NumpyGenerator::NextDouble()
{
  return static_cast<double>(this->NextUInt64() >> 11) * (1.0 / 9007199254740992.0);
}

double NumpyGenerator::Uniform(double low, double high)
{
  return low + (high - low) * this->NextDouble();
}

double NumpyGenerator::StandardNormal()
{
  const ZigguratTables& t = Tables();
  for (;;)
  {
    std::uint64_t r = this->NextUInt64();
    const int idx = static_cast<int>(r & 0xff);
    r >>= 8;
    const bool negative = (r & 0x1) != 0;
    const std::uint64_t rabs = (r >> 1) & 0x000fffffffffffffULL;
    double x = static_cast<double>(rabs) * t.Wi[idx];
    if (negative)
    {
      x = -x;
    }
    if (rabs < t.Ki[idx])
    {
      return x;
    }
    if (idx == 0)
    {
      for (;;)
      {
        const double xx = -ZigguratInvR * std::log1p(-this->NextDouble());
        const double yy = -std::log1p(-this->NextDouble());
        if (yy + yy > xx * xx)
        {
          return ((rabs >> 8) & 0x1) ? -(ZigguratR + xx) : ZigguratR + xx;
        }
      }
    }
    if ((t.Fi[idx - 1] - t.Fi[idx]) * this->NextDouble() + t.Fi[idx] < std::exp(-0.5 * x * x))
    {
      return x;
    }
  }
}

double NumpyGenerator::Normal(double loc, double scale)
{
  return loc + scale * this->StandardNormal();
}

}
}
