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
 * - Float32: texture units (those of the plain volume texture, vtkVDLSVolumeTexture),
 *   RGBA32F, 16 bytes a texel, exact.
 * - Half16 (8-bit data): byte units, which half floats hold exactly (values 0..255,
 *   gradients -127.5..127.5 in halves), RGBA16F, 8 bytes a texel, exact.
 * - Short10 (compact, every type): levels on scales of the brick's own, in two textures of
 *   one layout: the value as R16 (65536 levels) from the brick's smallest to its largest
 *   value, each gradient component as RGB10_A2 (1024 levels) over the brick's range of it
 *   with zero on a level (so that flat regions keep no normal), component = (level - z) s;
 *   6 bytes a texel. (Bytes, a 4-byte RGBA8 encoding on the same scales, were removed:
 *   a brick's small gradients beside steep ones quantised to zero, dark rims where values
 *   saturate, 15 dB lost on clipped blobs; on the 64^3 CT phantom in int16 54.2 dB against
 *   the float64 reference where gradients on the fly give 61.2.)
 * A brick with a NaN (value or gradient) cannot be quantised: Short10 then gives way to the
 * exact encoding.
 * Pages: four floats per brick (Float32, Half16: the slot) or eight (Short10: slot, value
 * step and offset, then the zero levels and gradient steps, see ZeroLevels()).
 * Decoded in texture units: ValueDecode() and GradientDecode() give (a, b) with value or
 * component = texel * a + b, texel as the GPU reads it (in [0, 1] for Short10).
 * The atlas has room for m / 16 + 8 bricks beyond the m visible ones, for later edits, when
 * its budget allows.
 *
 * Built whole (Build(), for tests) or one layer of slots at a time (Plan(), then
 * EncodeLayer() per layer), so that the caller can upload each layer and hold one. Host
 * texels are bytes in the layout of the upload: MainBytes() per texel (four floats, four
 * bytes, or one packed 2_10_10_10 word), and for Short10 two more per texel in a second
 * plane (the value, an unsigned short).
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
#include <cstring>   // For memcpy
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
    Short10
  };
  Encoding Format = Float32;
  /** Texture units per input unit: 1 / 255 for bytes, 1 for floats (texture units). */
  float InputUnit = 1.0f;
  /**
   * PageFloats() floats per brick (x fastest): its atlas slot (slot s sits at texel
   * (BrickSize + 1) * (s % Grid[0], s / Grid[0] % Grid[1], s / (Grid[0] Grid[1]))), -1 for
   * an empty brick, and for Short10 its scales (see the file comment).
   */
  std::vector<float> Pages;
  std::vector<unsigned char> Main;   ///< Build(): MainBytes() per texel, x fastest
  std::vector<unsigned char> Values; ///< Build(), Short10: ValueBytes() per texel
  std::vector<int> Slots;            ///< per brick: its slot, or -1 when it is not stored
  std::vector<int> SlotBricks;       ///< per slot: its brick, or -1 when it is free

  /**
   * The bricks a Refresh() wrote: slot and (BrickSize + 1)^3 texels each, x fastest (in
   * BlockMain and BlockValues, one block after the other), to be copied into the atlas at
   * SlotOrigin(slot).
   */
  std::vector<int> BlockSlots;
  std::vector<unsigned char> BlockMain;
  std::vector<unsigned char> BlockValues;

  bool Quantised() const { return this->Format == Short10; }
  int PageFloats() const { return this->Quantised() ? 8 : 4; }
  /** Host bytes per texel of the main plane, and of the value plane (Short10). */
  int MainBytes() const { return this->Quantised() ? 4 : 16; }
  int ValueBytes() const { return this->Format == Short10 ? 2 : 0; }
  /** Levels of the value and of a gradient component (Short10). */
  float ValueLevels() const { return 65535.0f; }
  float GradientLevels() const { return 1023.0f; }
  /** Texture units per texel unit of the value and the gradient, for Float32 and Half16. */
  float ValueScale() const { return this->Format == Half16 ? 1.0f / 255.0f : 1.0f; }

  /**
   * Brick c's zero levels of the three gradient components (Short10): z0 + 1024 z1 in page
   * float 3, z2 in 7.
   */
  std::array<float, 3> ZeroLevels(size_t c) const
  {
    const float* page = &this->Pages[8 * c];
    const float z1 = std::floor(page[3] / 1024.0f);
    return { { page[3] - 1024.0f * z1, z1, page[7] } };
  }
  /** (a, b) of brick c's value: value = texel * a + b (texture units). */
  std::array<float, 2> ValueDecode(size_t c) const
  {
    if (!this->Quantised())
    {
      return { { this->ValueScale(), 0.0f } };
    }
    return { { this->Pages[8 * c + 1], this->Pages[8 * c + 2] } };
  }
  /** (a, b) of brick c's gradient component `axis`: component = texel * a + b. */
  std::array<float, 2> GradientDecode(size_t c, int axis) const
  {
    if (!this->Quantised())
    {
      return { { this->ValueScale(), 0.0f } };
    }
    const float s = this->Pages[8 * c + 4 + axis];
    return { { this->GradientLevels() * s, -this->ZeroLevels(c)[axis] * s } };
  }
  /** GPU bytes per texel: 16, 8, 4 and 6. */
  int BytesPerTexel() const
  {
    switch (this->Format)
    {
      case Float32:
        return 16;
      case Half16:
        return 8;
      default:
        return 6;
    }
  }

  /** Bytes of texture the pages and the atlas take. */
  size_t TextureBytes() const
  {
    const size_t texels = static_cast<size_t>(this->Dims[0]) * this->Dims[1] * this->Dims[2];
    return this->Pages.size() * sizeof(float) + texels * this->BytesPerTexel();
  }

  /**
   * Channel `ch` (0: value, 1-3: gradient) of host texel `t` of `main` and `values` (planes in
   * this atlas's format) as the GPU reads it: floats as they are, levels in [0, 1].
   */
  float ReadTexel(const unsigned char* main, const unsigned char* values, size_t t, int ch) const;

  /** The first atlas texel of slot `s`. */
  std::array<int, 3> SlotOrigin(int s) const
  {
    const int e = this->BrickSize + 1;
    return { { (s % this->Grid[0]) * e, (s / this->Grid[0] % this->Grid[1]) * e,
      (s / (this->Grid[0] * this->Grid[1])) * e } };
  }

  /** Layers of slots (Grid[2]), and the texels of one (Dims[0] x Dims[1] x (BrickSize + 1)). */
  int NumberOfLayers() const { return this->Grid[2]; }
  size_t LayerTexels() const
  {
    return static_cast<size_t>(this->Dims[0]) * this->Dims[1] * (this->BrickSize + 1);
  }

  /**
   * Lays out the bricks that `occupancy` (one byte per brick, non-zero: visible) marks in an
   * atlas of at most `maxSize` texels per axis, in `format`, for values in input units of
   * `inputUnit` texture units, with room for more bricks when `spare`. The pages are filled as
   * the layers are encoded. False when the visible bricks do not fit.
   */
  bool Plan(const int dims[3], int brickSize, const std::vector<unsigned char>& occupancy,
    int maxSize, Encoding format, float inputUnit, bool spare = true);

  /**
   * Encodes the stored bricks of slot layer `layer` into `main` and `values` (LayerTexels()
   * texels of each plane; free slots left alone) from value(i) (voxel i, x fastest, in input
   * units). False when a quantised brick meets a NaN.
   */
  template <typename Get>
  bool EncodeLayer(
    Get value, const int dims[3], int layer, unsigned char* main, unsigned char* values);

  /**
   * Plan() and every layer into Main and Values, from `values` (dims[0] x dims[1] x dims[2],
   * x fastest: the bytes of 8-bit data, or floats in texture units): when `compact` Short10
   * (as the mapper), else (and when a NaN forbids quantising) Half16 for bytes and Float32
   * otherwise. False when the visible bricks do not fit.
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
   * the Block* arrays (and into Main and Values when those are still held). False when the
   * free slots do not suffice, stored invisible bricks would outnumber half the visible
   * ones, or a new brick cannot be encoded (a NaN in a quantised atlas): then Build again.
   */
  template <typename Get>
  bool RefreshFrom(Get value, const int dims[3], const std::vector<unsigned char>& occupancy);

private:
  template <typename Get>
  bool Encode(
    Get value, const int dims[3], size_t brick, unsigned char* main, unsigned char* values);
  void Quantise(const float* brick, size_t texels, const float lo[4], const float hi[4], size_t c,
    unsigned char* main, unsigned char* values);
  /**
   * Copies a brick's block (both planes) to slot `slot` of the planes that begin at atlas
   * layer `z0`.
   */
  void Place(int slot, int z0, const unsigned char* blockMain, const unsigned char* blockValues,
    unsigned char* main, unsigned char* values) const;
};

template <typename Get>
bool GradientAtlas::Encode(
  Get value, const int dims[3], size_t c, unsigned char* main, unsigned char* values)
{
  const int b = this->BrickSize, e = b + 1;
  const size_t sx = 1, sy = static_cast<size_t>(dims[0]), sz = sy * dims[1];
  const size_t step[3] = { sx, sy, sz };
  const int bi = static_cast<int>(c % this->Bricks[0]);
  const int bj = static_cast<int>((c / this->Bricks[0]) % this->Bricks[1]);
  const int bk = static_cast<int>(c / (static_cast<size_t>(this->Bricks[0]) * this->Bricks[1]));
  // The brick's texels as floats, clamped to the volume, and the range of each channel.
  const size_t texels = static_cast<size_t>(e) * e * e;
  std::vector<float> brick(4 * texels);
  float lo[4] = { 1e30f, 1e30f, 1e30f, 1e30f }, hi[4] = { -1e30f, -1e30f, -1e30f, -1e30f };
  bool finite = true;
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
        float* out = &brick[4 * t];
        out[0] = here;
        for (int a = 0; a < 3; ++a)
        {
          const float up = ijk[a] + 1 < dims[a] ? value(at + step[a]) : here;
          const float down = ijk[a] > 0 ? value(at - step[a]) : here;
          out[1 + a] = 0.5f * (up - down);
        }
        for (int ch = 0; ch < 4; ++ch)
        {
          finite = finite && std::isfinite(out[ch]);
          lo[ch] = std::min(lo[ch], out[ch]);
          hi[ch] = std::max(hi[ch], out[ch]);
        }
      }
    }
  }
  if (!this->Quantised())
  {
    std::memcpy(main, brick.data(), brick.size() * sizeof(float));
    return true;
  }
  if (!finite)
  {
    return false;
  }
  this->Quantise(brick.data(), texels, lo, hi, c, main, values);
  return true;
}

template <typename Get>
bool GradientAtlas::EncodeLayer(
  Get value, const int dims[3], int layer, unsigned char* main, unsigned char* values)
{
  const int e = this->BrickSize + 1;
  const size_t texels = static_cast<size_t>(e) * e * e;
  std::vector<unsigned char> blockMain(texels * this->MainBytes());
  std::vector<unsigned char> blockValues(texels * this->ValueBytes());
  const int perLayer = this->Grid[0] * this->Grid[1];
  for (int s = layer * perLayer; s < (layer + 1) * perLayer; ++s)
  {
    const int c = this->SlotBricks[s];
    if (c < 0)
    {
      continue;
    }
    if (!this->Encode(value, dims, static_cast<size_t>(c), blockMain.data(), blockValues.data()))
    {
      return false;
    }
    this->Place(s, layer * e, blockMain.data(), blockValues.data(), main, values);
  }
  return true;
}

template <typename Get>
bool GradientAtlas::BuildFrom(Get value, bool bytes, const int dims[3], int brickSize,
  const std::vector<unsigned char>& occupancy, int maxSize, bool compact)
{
  const Encoding exact = bytes ? Half16 : Float32;
  Encoding format = compact ? Short10 : exact;
  const float unit = bytes ? 1.0f / 255.0f : 1.0f;
  for (;;)
  {
    if (!this->Plan(dims, brickSize, occupancy, maxSize, format, unit))
    {
      return false;
    }
    const size_t layer = this->LayerTexels();
    const size_t layers = static_cast<size_t>(this->NumberOfLayers());
    this->Main.assign(layer * layers * this->MainBytes(), 0);
    this->Values.assign(layer * layers * this->ValueBytes(), 0);
    bool ok = true;
    for (size_t z = 0; z < layers && ok; ++z)
    {
      ok = this->EncodeLayer(value, dims, static_cast<int>(z),
        this->Main.data() + layer * z * this->MainBytes(),
        this->Values.data() + layer * z * this->ValueBytes());
    }
    if (ok)
    {
      break;
    }
    format = exact; // a NaN: exact instead
  }
  this->BlockSlots.clear();
  this->BlockMain.clear();
  this->BlockValues.clear();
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
  const size_t slots = this->SlotBricks.size();
  int visible = 0, stored = 0, needed = 0;
  for (size_t c = 0; c < occupancy.size(); ++c)
  {
    visible += occupancy[c] ? 1 : 0;
    if (this->Slots[c] >= 0)
    {
      ++stored;
    }
    else if (occupancy[c])
    {
      ++needed;
    }
  }
  if (stored + needed > static_cast<int>(slots) || 2 * (stored + needed - visible) > visible + 16)
  {
    return false;
  }
  const int e = this->BrickSize + 1;
  const size_t texels = static_cast<size_t>(e) * e * e;
  const size_t mainBlock = texels * this->MainBytes(), valueBlock = texels * this->ValueBytes();
  std::vector<int> slotsBefore = this->Slots, bricksBefore = this->SlotBricks;
  std::vector<float> pagesBefore = this->Pages;
  this->BlockSlots.clear();
  this->BlockMain.assign(mainBlock * needed, 0);
  this->BlockValues.assign(valueBlock * needed, 0);
  const int pf = this->PageFloats();
  const bool held = !this->Main.empty();
  int free = 0;
  for (size_t c = 0; c < occupancy.size(); ++c)
  {
    float* page = &this->Pages[pf * c];
    if (occupancy[c] && this->Slots[c] < 0)
    {
      while (this->SlotBricks[free] >= 0)
      {
        ++free;
      }
      this->SlotBricks[free] = static_cast<int>(c);
      this->Slots[c] = free;
      const size_t n = this->BlockSlots.size();
      this->BlockSlots.push_back(free);
      unsigned char* m = this->BlockMain.data() + mainBlock * n;
      unsigned char* v = this->BlockValues.data() + valueBlock * n;
      if (!this->Encode(value, dims, c, m, v))
      {
        // Undone: the caller builds again.
        this->Slots.swap(slotsBefore);
        this->SlotBricks.swap(bricksBefore);
        this->Pages.swap(pagesBefore);
        this->BlockSlots.clear();
        return false;
      }
      if (held)
      {
        this->Place(free, 0, m, v, this->Main.data(), this->Values.data());
      }
    }
    page[0] = occupancy[c] ? static_cast<float>(this->Slots[c]) : -1.0f;
  }
  this->NumberOfStoredBricks = stored + needed;
  return true;
}

} // namespace vdls

#endif
