// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   vdlsGradientAtlas.h
 * @brief  The visible bricks of a volume, value and gradient per texel, packed (no GL).
 *
 * Shading needs the gradient at every sample; by central differences on the fly that is six
 * more filtered volume reads per sample. Central differences are linear and shift
 * invariant, so the trilinear interpolation of per-voxel central differences *is* the
 * central difference of the trilinear interpolant (also at the clamped edges): storing them
 * per voxel gives the same gradient in one read. To hold only what the transfer function
 * shows, only the visible bricks (the min-max bricks of vdlsBrickMap.h) are stored: each
 * brick's BrickSize^3 voxels plus the one-voxel overlap on its upper faces that trilinear
 * reads need, (BrickSize + 1)^3 texels, in an atlas; a page per brick says where its texels
 * are, or that it is empty (a sample there is transparent).
 *
 * Texels are (value, gradient x, y, z), in one of three encodings:
 * - Float32 (data other than 8-bit): texture units (those of the plain volume texture,
 *   vtkVDLSVolumeTexture), RGBA32F, 16 bytes a texel, exact.
 * - Half16 (8-bit data): byte units, which half floats hold exactly (values 0..255,
 *   gradients -127.5..127.5 in halves), RGBA16F, 8 bytes a texel, exact.
 * - Byte8 (8-bit data): RGBA8, 4 bytes a texel: the value byte exact; each gradient
 *   component d = f(i + 1) - f(i - 1) (an integer in -255..255) as a byte on a per-brick
 *   scale spanning the brick's range of d, with zero on a byte (so that flat regions keep
 *   no normal): d = (byte - z) * k / 255, z and k per brick and component (k about the
 *   range). The full byte range per brick matters on llvmpipe, which interpolates 8-bit
 *   textures to whole bytes: integer steps of d measured 48.6 dB against the float64
 *   reference where this scale gives 52+ (on-the-fly 52.7, exact 57.8).
 * The atlas has room for m / 16 + 8 bricks beyond the m visible ones, for later edits.
 * Decoded in texture units: value = texel.r * ValueScale(), gradient component
 * = texel * a + b with (a, b) = GradientDecode(page channel).
 *
 * The gradient per index step is 0.5 * (f(i + 1) - f(i - 1)), neighbours clamped to the
 * volume, NaN where a neighbour is NaN: what the layer pass computes on the fly.
 */
#ifndef vdlsGradientAtlas_h
#define vdlsGradientAtlas_h

#include <algorithm> // For min/max
#include <array>     // For sizes
#include <cmath>     // For fabs
#include <cstddef>   // For size_t
#include <vector>    // For texels

namespace vdls
{

struct GradientAtlas
{
  int BrickSize = 8;
  std::array<int, 3> Bricks{ { 0, 0, 0 } }; ///< bricks per axis of the volume
  std::array<int, 3> Grid{ { 1, 1, 1 } };   ///< atlas slots per axis
  std::array<int, 3> Dims{ { 1, 1, 1 } };   ///< atlas texels per axis
  int NumberOfStoredBricks = 0;
  enum Encoding
  {
    Float32,
    Half16,
    Byte8
  };
  Encoding Format = Float32;
  /**
   * Four floats per brick (x fastest): its atlas slot (slot s sits at texel
   * (BrickSize + 1) * (s % Grid[0], s / Grid[0] % Grid[1], s / (Grid[0] Grid[1]))), -1 for
   * an empty brick, and for Byte8 the scale of each gradient component (GradientDecode).
   */
  std::vector<float> Pages;
  std::vector<float> Texels;        ///< Float32 and Half16: four per texel, x fastest
  std::vector<unsigned char> Bytes; ///< Byte8: four per texel, x fastest
  std::vector<int> Slots;           ///< per brick: its slot, or -1 when it is not stored

  /**
   * The bricks a Refresh() wrote: slot and (BrickSize + 1)^3 texels each, x fastest, four
   * values a texel (in BlockTexels or BlockBytes, one block after the other), to be copied
   * into the atlas at SlotOrigin(slot).
   */
  std::vector<int> BlockSlots;
  std::vector<float> BlockTexels;
  std::vector<unsigned char> BlockBytes;

  /** Texture units per texel unit of the value (and, but for Byte8, of the gradient). */
  float ValueScale() const { return this->Format == Half16 ? 1.0f / 255.0f : 1.0f; }
  /**
   * (a, b) of a page's gradient channel: component = texel * a + b, texel as read (in
   * [0, 1] for Byte8). Byte8 packs the zero byte z and the scale k as z + 256 k; the other
   * encodings scale every brick alike (ValueScale()).
   */
  std::array<float, 2> GradientDecode(float channel) const
  {
    if (this->Format != Byte8)
    {
      return { { this->ValueScale(), 0.0f } };
    }
    const float k = std::floor(channel / 256.0f);
    const float z = channel - 256.0f * k;
    return { { k / 510.0f, -z * k / (255.0f * 510.0f) } };
  }
  int BytesPerTexel() const
  {
    return this->Format == Float32 ? 16 : (this->Format == Half16 ? 8 : 4);
  }

  /** Bytes of texture the pages and the atlas take. */
  size_t TextureBytes() const
  {
    const size_t texels = static_cast<size_t>(this->Dims[0]) * this->Dims[1] * this->Dims[2];
    return this->Pages.size() * sizeof(float) + texels * this->BytesPerTexel();
  }

  /** The first atlas texel of slot `s`. */
  std::array<int, 3> SlotOrigin(int s) const
  {
    const int e = this->BrickSize + 1;
    return { { (s % this->Grid[0]) * e, (s / this->Grid[0] % this->Grid[1]) * e,
      (s / (this->Grid[0] * this->Grid[1])) * e } };
  }

  /**
   * Lays out the bricks that `occupancy` (one byte per brick, non-zero: visible) marks in an
   * atlas of at most `maxSize` texels per axis and fills it from `values` (dims[0] x dims[1]
   * x dims[2], x fastest: the bytes of 8-bit data, or floats in texture units), encoded as
   * Half16 or Byte8 (`compact`) for bytes, Float32 otherwise. False when the visible bricks
   * do not fit.
   */
  template <typename T>
  bool Build(const T* values, const int dims[3], int brickSize,
    const std::vector<unsigned char>& occupancy, int maxSize, bool compact = false)
  {
    return this->BuildFrom([values](size_t i) { return static_cast<float>(values[i]); },
      sizeof(T) == 1, dims, brickSize, occupancy, maxSize, compact);
  }

  /**
   * Build() with the values read through `value(i)` (voxel index i, x fastest, returning
   * float texture units, or bytes when `bytes`), so that only visible bricks are read.
   */
  template <typename Get>
  bool BuildFrom(Get value, bool bytes, const int dims[3], int brickSize,
    const std::vector<unsigned char>& occupancy, int maxSize, bool compact);

  /**
   * After a transfer-function edit: the same volume and brick size, a new `occupancy`.
   * Bricks that stay stored keep their slot (a brick that is no longer visible keeps its
   * texels, its page says empty), newly visible ones take free slots and are encoded into
   * the Block* arrays (and into Texels or Bytes when those are still held). False when the
   * free slots do not suffice or stored invisible bricks would outnumber half the visible
   * ones: then Build again.
   */
  template <typename Get>
  bool RefreshFrom(Get value, const int dims[3], const std::vector<unsigned char>& occupancy);

private:
  bool Layout(
    const int dims[3], int brickSize, const std::vector<unsigned char>& occupancy, int maxSize);
  template <typename Get>
  void Encode(Get value, const int dims[3], size_t brick, float* texels, unsigned char* bytes);
  void Place(int slot, const float* texels, const unsigned char* bytes);
};

template <typename Get>
void GradientAtlas::Encode(
  Get value, const int dims[3], size_t c, float* texels, unsigned char* bytes)
{
  const int b = this->BrickSize, e = b + 1;
  const size_t sx = 1, sy = static_cast<size_t>(dims[0]), sz = sy * dims[1];
  const size_t step[3] = { sx, sy, sz };
  const int bi = static_cast<int>(c % this->Bricks[0]);
  const int bj = static_cast<int>((c / this->Bricks[0]) % this->Bricks[1]);
  const int bk = static_cast<int>(c / (static_cast<size_t>(this->Bricks[0]) * this->Bricks[1]));
  // The brick's texels, clamped to the volume, and the range of each gradient component.
  std::vector<float> brick(4 * static_cast<size_t>(e) * e * e);
  float lo[3] = { 1e30f, 1e30f, 1e30f }, hi[3] = { -1e30f, -1e30f, -1e30f };
  size_t t = 0;
  for (int z = 0; z < e; ++z)
  {
    const int k = std::min(bk * b + z, dims[2] - 1);
    for (int y = 0; y < e; ++y)
    {
      const int j = std::min(bj * b + y, dims[1] - 1);
      for (int x = 0; x < e; ++x, ++t)
      {
        const int i = std::min(bi * b + x, dims[0] - 1);
        const int ijk[3] = { i, j, k };
        const size_t at = i * sx + j * sy + k * sz;
        const float here = value(at);
        brick[4 * t] = here;
        for (int a = 0; a < 3; ++a)
        {
          const float up = ijk[a] + 1 < dims[a] ? value(at + step[a]) : here;
          const float down = ijk[a] > 0 ? value(at - step[a]) : here;
          const float g = 0.5f * (up - down);
          brick[4 * t + 1 + a] = g;
          lo[a] = g < lo[a] ? g : lo[a]; // NaN: neither
          hi[a] = g > hi[a] ? g : hi[a];
        }
      }
    }
  }
  float* page = &this->Pages[4 * c];
  if (this->Format != Byte8)
  {
    std::copy(brick.begin(), brick.end(), texels);
    return;
  }
  // Byte8: d = 2 g (integers for 8-bit data) on the brick's own scale, zero on a byte.
  float zero[3], scale[3];
  for (int a = 0; a < 3; ++a)
  {
    const float dmin = hi[a] >= lo[a] ? 2.0f * lo[a] : 0.0f;
    const float dmax = hi[a] >= lo[a] ? 2.0f * hi[a] : 0.0f;
    zero[a] = dmin >= 0.0f
      ? 0.0f
      : (dmax <= 0.0f ? 255.0f : std::floor(255.0f * -dmin / (dmax - dmin) + 0.5f));
    float k = 1.0f;
    if (zero[a] > 0.0f)
    {
      k = std::max(k, std::ceil(255.0f * -dmin / zero[a]));
    }
    if (zero[a] < 255.0f)
    {
      k = std::max(k, std::ceil(255.0f * dmax / (255.0f - zero[a])));
    }
    scale[a] = k;
    page[1 + a] = zero[a] + 256.0f * k;
  }
  for (size_t u = 0; u < brick.size() / 4; ++u)
  {
    unsigned char* o = bytes + 4 * u;
    o[0] = static_cast<unsigned char>(brick[4 * u]);
    for (int a = 0; a < 3; ++a)
    {
      const float q = std::floor(zero[a] + 2.0f * brick[4 * u + 1 + a] * 255.0f / scale[a] + 0.5f);
      o[1 + a] = static_cast<unsigned char>(std::min(255.0f, std::max(0.0f, q)));
    }
  }
}

template <typename Get>
bool GradientAtlas::BuildFrom(Get value, bool bytes, const int dims[3], int brickSize,
  const std::vector<unsigned char>& occupancy, int maxSize, bool compact)
{
  if (!this->Layout(dims, brickSize, occupancy, maxSize))
  {
    return false;
  }
  this->Format = !bytes ? Float32 : (compact ? Byte8 : Half16);
  const size_t texels = static_cast<size_t>(this->Dims[0]) * this->Dims[1] * this->Dims[2];
  this->Texels.assign(this->Format == Byte8 ? 0 : 4 * texels, 0.0f);
  this->Bytes.assign(this->Format == Byte8 ? 4 * texels : 0, 0);
  const int e = this->BrickSize + 1;
  std::vector<float> blockTexels(this->Format == Byte8 ? 0 : 4 * static_cast<size_t>(e) * e * e);
  std::vector<unsigned char> blockBytes(
    this->Format == Byte8 ? 4 * static_cast<size_t>(e) * e * e : 0);
  for (size_t c = 0; c < occupancy.size(); ++c)
  {
    if (this->Slots[c] >= 0)
    {
      this->Encode(value, dims, c, blockTexels.data(), blockBytes.data());
      this->Place(this->Slots[c], blockTexels.data(), blockBytes.data());
    }
  }
  this->BlockSlots.clear();
  this->BlockTexels.clear();
  this->BlockBytes.clear();
  return true;
}

template <typename Get>
bool GradientAtlas::RefreshFrom(
  Get value, const int dims[3], const std::vector<unsigned char>& occupancy)
{
  if (occupancy.size() != this->Slots.size())
  {
    return false;
  }
  std::vector<char> used(static_cast<size_t>(this->Grid[0]) * this->Grid[1] * this->Grid[2], 0);
  int visible = 0, stored = 0, needed = 0;
  for (size_t c = 0; c < occupancy.size(); ++c)
  {
    visible += occupancy[c] ? 1 : 0;
    if (this->Slots[c] >= 0)
    {
      used[this->Slots[c]] = 1;
      ++stored;
    }
    else if (occupancy[c])
    {
      ++needed;
    }
  }
  if (stored + needed > static_cast<int>(used.size()) ||
    2 * (stored + needed - visible) > visible + 16)
  {
    return false;
  }
  const size_t block =
    4 * static_cast<size_t>(this->BrickSize + 1) * (this->BrickSize + 1) * (this->BrickSize + 1);
  this->BlockSlots.clear();
  this->BlockTexels.assign(this->Format == Byte8 ? 0 : block * needed, 0.0f);
  this->BlockBytes.assign(this->Format == Byte8 ? block * needed : 0, 0);
  int free = 0;
  for (size_t c = 0; c < occupancy.size(); ++c)
  {
    float* page = &this->Pages[4 * c];
    if (occupancy[c] && this->Slots[c] < 0)
    {
      while (used[free])
      {
        ++free;
      }
      used[free] = 1;
      this->Slots[c] = free;
      const size_t at = block * this->BlockSlots.size();
      this->BlockSlots.push_back(free);
      float* t = this->Format == Byte8 ? nullptr : &this->BlockTexels[at];
      unsigned char* b = this->Format == Byte8 ? &this->BlockBytes[at] : nullptr;
      this->Encode(value, dims, c, t, b);
      if (!this->Texels.empty() || !this->Bytes.empty())
      {
        this->Place(free, t, b);
      }
    }
    page[0] = occupancy[c] ? static_cast<float>(this->Slots[c]) : -1.0f;
  }
  this->NumberOfStoredBricks = stored + needed;
  return true;
}

} // namespace vdls

#endif
