// SPDX-License-Identifier: BSD-3-Clause
#include "vdlsGradientAtlas.h"

#include <cmath>   // For cbrt
#include <cstdint> // For the packed words

namespace vdls
{

bool GradientAtlas::Plan(const int dims[3], int brickSize,
  const std::vector<unsigned char>& occupancy, int maxSize, Encoding format, float inputUnit,
  bool spare)
{
  this->BrickSize = std::max(1, brickSize);
  this->Format = format;
  this->InputUnit = inputUnit;
  const int b = this->BrickSize, e = b + 1;
  for (int a = 0; a < 3; ++a)
  {
    this->Bricks[a] = std::max(1, (dims[a] + b - 1) / b);
  }
  const size_t n = static_cast<size_t>(this->Bricks[0]) * this->Bricks[1] * this->Bricks[2];
  if (occupancy.size() != n)
  {
    return false;
  }
  int m = 0;
  for (unsigned char o : occupancy)
  {
    m += o ? 1 : 0;
  }
  this->NumberOfStoredBricks = m;
  // Slots in a near-cubic grid, with room for m / 16 + 8 more bricks, so that a transfer-
  // function edit that shows a few more bricks refreshes in place (RefreshFrom).
  const int most = std::max(1, maxSize / e);
  const int want = std::max(1, spare ? m + m / 16 + 8 : m);
  this->Grid[0] = std::min(most, static_cast<int>(std::ceil(std::cbrt(double(want)))));
  this->Grid[1] =
    std::min(most, static_cast<int>(std::ceil(std::sqrt(double(want) / this->Grid[0]))));
  this->Grid[2] = (want + this->Grid[0] * this->Grid[1] - 1) / (this->Grid[0] * this->Grid[1]);
  if (this->Grid[2] > most)
  {
    return false;
  }
  for (int a = 0; a < 3; ++a)
  {
    this->Dims[a] = this->Grid[a] * e;
  }
  const int pf = this->PageFloats();
  this->Pages.assign(pf * n, 0.0f);
  this->Slots.assign(n, -1);
  this->SlotBricks.assign(static_cast<size_t>(this->Grid[0]) * this->Grid[1] * this->Grid[2], -1);
  int slot = 0;
  for (size_t c = 0; c < n; ++c)
  {
    this->Pages[pf * c] = -1.0f;
    if (occupancy[c])
    {
      this->Slots[c] = slot;
      this->SlotBricks[slot] = static_cast<int>(c);
      this->Pages[pf * c] = static_cast<float>(slot++);
    }
  }
  this->Main.clear();
  this->Values.clear();
  return true;
}

namespace
{
// The level of x on the scale (z, s) of `levels` levels: z + x / s, rounded and clamped.
float Level(float x, float z, float s, float levels)
{
  const float q = s > 0.0f ? std::floor(z + x / s + 0.5f) : z;
  return std::min(levels, std::max(0.0f, q));
}
}

void GradientAtlas::Quantise(const float* brick, size_t texels, const float lo[4],
  const float hi[4], size_t c, unsigned char* main, unsigned char* values)
{
  // In texture units: the value from the brick's smallest to its largest, each gradient
  // component over its range with zero on a level.
  const float u = this->InputUnit;
  const float vl = this->ValueLevels(), gl = this->GradientLevels();
  float* page = &this->Pages[8 * c];
  const float valueStep = (hi[0] - lo[0]) / vl;
  page[1] = vl * valueStep * u;
  page[2] = lo[0] * u;
  float zero[3], steps[3];
  for (int a = 0; a < 3; ++a)
  {
    const float gmin = lo[1 + a], gmax = hi[1 + a];
    zero[a] =
      gmin >= 0.0f ? 0.0f : (gmax <= 0.0f ? gl : std::floor(gl * -gmin / (gmax - gmin) + 0.5f));
    float s = 0.0f;
    if (zero[a] > 0.0f)
    {
      s = std::max(s, -gmin / zero[a]);
    }
    if (zero[a] < gl)
    {
      s = std::max(s, gmax / (gl - zero[a]));
    }
    steps[a] = s;
    page[4 + a] = s * u;
  }
  page[3] = zero[0] + 1024.0f * zero[1];
  page[7] = zero[2];
  for (size_t t = 0; t < texels; ++t)
  {
    const float* in = brick + 4 * t;
    const float v = Level(in[0] - lo[0], 0.0f, valueStep, vl);
    float g[3];
    for (int a = 0; a < 3; ++a)
    {
      g[a] = Level(in[1 + a], zero[a], steps[a], gl);
    }
    const std::uint16_t word = static_cast<std::uint16_t>(v);
    const std::uint32_t packed = static_cast<std::uint32_t>(g[0]) |
      (static_cast<std::uint32_t>(g[1]) << 10) | (static_cast<std::uint32_t>(g[2]) << 20);
    std::memcpy(values + 2 * t, &word, 2);
    std::memcpy(main + 4 * t, &packed, 4);
  }
}

float GradientAtlas::ReadTexel(
  const unsigned char* main, const unsigned char* values, size_t t, int ch) const
{
  switch (this->Format)
  {
    case Short10:
    {
      if (ch == 0)
      {
        std::uint16_t word;
        std::memcpy(&word, values + 2 * t, 2);
        return word / 65535.0f;
      }
      std::uint32_t packed;
      std::memcpy(&packed, main + 4 * t, 4);
      return ((packed >> (10 * (ch - 1))) & 1023u) / 1023.0f;
    }
    default:
    {
      float f;
      std::memcpy(&f, main + 16 * t + 4 * ch, 4);
      return f;
    }
  }
}

void GradientAtlas::Place(int slot, int z0, const unsigned char* blockMain,
  const unsigned char* blockValues, unsigned char* main, unsigned char* values) const
{
  const int e = this->BrickSize + 1;
  const std::array<int, 3> origin = this->SlotOrigin(slot);
  const size_t mb = this->MainBytes(), vb = this->ValueBytes();
  size_t t = 0;
  for (int z = 0; z < e; ++z)
  {
    for (int y = 0; y < e; ++y, t += e)
    {
      const size_t out =
        (static_cast<size_t>(origin[2] - z0 + z) * this->Dims[1] + (origin[1] + y)) *
          this->Dims[0] +
        origin[0];
      std::memcpy(main + mb * out, blockMain + mb * t, mb * e);
      if (vb)
      {
        std::memcpy(values + vb * out, blockValues + vb * t, vb * e);
      }
    }
  }
}

} // namespace vdls
