// SPDX-License-Identifier: BSD-3-Clause
#include "vdlsGradientAtlas.h"

#include <cmath> // For cbrt

namespace vdls
{

bool GradientAtlas::Layout(
  const int dims[3], int brickSize, const std::vector<unsigned char>& occupancy, int maxSize)
{
  this->BrickSize = std::max(1, brickSize);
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
  const int want = m + m / 16 + 8;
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
  this->Pages.assign(4 * n, -1.0f);
  this->Slots.assign(n, -1);
  int slot = 0;
  for (size_t c = 0; c < n; ++c)
  {
    if (occupancy[c])
    {
      this->Slots[c] = slot;
      this->Pages[4 * c] = static_cast<float>(slot++);
    }
  }
  return true;
}

void GradientAtlas::Place(int slot, const float* texels, const unsigned char* bytes)
{
  const int e = this->BrickSize + 1;
  const std::array<int, 3> origin = this->SlotOrigin(slot);
  size_t t = 0;
  for (int z = 0; z < e; ++z)
  {
    for (int y = 0; y < e; ++y, t += e)
    {
      const size_t out =
        (static_cast<size_t>(origin[2] + z) * this->Dims[1] + (origin[1] + y)) * this->Dims[0] +
        origin[0];
      if (this->Format == Byte8)
      {
        std::copy(bytes + 4 * t, bytes + 4 * (t + e), &this->Bytes[4 * out]);
      }
      else
      {
        std::copy(texels + 4 * t, texels + 4 * (t + e), &this->Texels[4 * out]);
      }
    }
  }
}

} // namespace vdls
