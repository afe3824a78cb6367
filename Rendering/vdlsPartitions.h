// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   vdlsPartitions.h
 * @brief  Partitions of a volume too big for one 3D texture, and their visibility order,
 *         without GL.
 *
 * A volume over the context's 3D texture size on an axis, or over the memory budget of the
 * volume texture, is cut into boxes along the axes. Partition j owns the samples whose index
 * position x (on each axis) lies in [Lo, Hi), the outermost ones reaching to infinity, so
 * every sample has exactly one owner; its texture holds the texels [TexLo, TexHi): the owned
 * ones and a border of `border` texels on each side (clamped to the volume), enough for the
 * interpolation, the central-difference gradients and the neighbouring samples that a
 * segment (pre-integration, iso-surfaces) reads across the boundary. Every texel a sample
 * reads is then the same in the partition's texture as in the whole volume's: partitions
 * draw the unpartitioned picture.
 *
 * Boxes along the axes are visited by every ray in one order of increasing distance from the
 * eye's box (a ray crosses each boundary plane at most once), so drawing them in
 * VisibilityOrder (front to back) composites each ray's samples in order.
 */
#ifndef vdlsPartitions_h
#define vdlsPartitions_h

#include <array>  // For boxes
#include <vector> // For the plan

namespace vdls
{

struct Partition
{
  std::array<int, 3> Grid = { { 0, 0, 0 } };  ///< its place in the grid of partitions
  std::array<double, 3> Lo = { { 0, 0, 0 } }; ///< owned index positions [Lo, Hi) per axis
  std::array<double, 3> Hi = { { 0, 0, 0 } }; ///<   (+-infinity on the volume's faces)
  std::array<int, 3> TexLo = { { 0, 0, 0 } }; ///< texels held [TexLo, TexHi)
  std::array<int, 3> TexHi = { { 0, 0, 0 } };

  /** Texels along each axis of its texture. */
  std::array<int, 3> TextureDims() const
  {
    return { { TexHi[0] - TexLo[0], TexHi[1] - TexLo[1], TexHi[2] - TexLo[2] } };
  }
  /** Texels of its texture. */
  double Texels() const
  {
    const std::array<int, 3> d = this->TextureDims();
    return static_cast<double>(d[0]) * d[1] * d[2];
  }
};

/**
 * The fewest partitions (per axis, equal parts; then the longest part halved again while a
 * partition holds more than `maxTexels`) whose textures are at most `maxSize` texels on each
 * axis. `dims`: the texels of the volume; `border`: texels kept on each side of a boundary;
 * `maxTexels` <= 0: no budget. A single partition (the whole volume, no border) when it fits.
 * Empty when no partitioning fits (a border too wide for maxSize, or a budget under one
 * slab of texels).
 */
std::vector<Partition> PlanPartitions(const int dims[3], int maxSize, double maxTexels, int border);

/**
 * The partitions' indices front to back for an eye at index position `eye` (perspective),
 * or along the view direction `direction` (index space) when `parallel`.
 */
std::vector<int> VisibilityOrder(const std::vector<Partition>& partitions, const double eye[3],
  const double direction[3], bool parallel);

} // namespace vdls

#endif
