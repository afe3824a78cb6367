// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   vdlsVolumeClip.h
 * @brief  Clipping planes and cropping regions of one frame, in the volume's index space.
 *
 * VTK's two ways of cutting a volume, turned into what the VDLS passes test:
 *
 * - Clipping planes (vtkAbstractMapper::ClippingPlanes, world coordinates, the side the
 *   normal points to is kept) become index-space half-spaces dot(P.xyz, p) + P.w >= 0. Their
 *   intersection with a ray is one interval, so the ray set-up clips each ray to it on the
 *   ray's own sample lattice: a plane moves no sample.
 * - Cropping (vtkVolumeMapper::Cropping, CroppingRegionPlanes in the input's data
 *   coordinates, CroppingRegionFlags over the 27 regions) is checked as VTK checks it
 *   (invalid planes: nothing drawn; planes clamped to the input's bounds). The bounding box
 *   of the kept regions is six more half-spaces (the whole cut for the sub-volume and every
 *   other box-shaped flag set); only when the kept regions do not fill that box does a
 *   per-sample region test remain (NeedsRegionTest), with flags remapped so that the index
 *   space planes are ordered lo < hi on every axis (negative spacings flip an axis).
 *
 * Pure C++ on GLM doubles: no GL, unit-tested on its own.
 */
#ifndef vdlsVolumeClip_h
#define vdlsVolumeClip_h

#include <array>  // For planes
#include <string> // For errors
#include <vector> // For planes

#include <glm/glm.hpp> // For matrices

namespace vdls
{

/** A world-space clipping plane: a point on it and its normal (kept side). */
struct WorldPlane
{
  glm::dvec3 Origin{ 0.0 };
  glm::dvec3 Normal{ 0.0, 0.0, 1.0 };
};

struct VolumeClip
{
  /** Index-space half-spaces (unit normals): p is kept when dot(xyz, p) + w >= 0. */
  std::vector<glm::dvec4> Planes;
  /** Nothing of the volume is drawn (invalid cropping planes, or no kept region). */
  bool Empty = false;
  /** The kept cropping regions do not fill their bounding box: test each sample. */
  bool NeedsRegionTest = false;
  /** Index-space cropping planes, lo < hi per axis ({x0, x1, y0, y1, z0, z1}). */
  std::array<double, 6> RegionPlanes{ { 0, 0, 0, 0, 0, 0 } };
  /** Bit cx + 3 cy + 9 cz set: region (cx, cy, cz) of RegionPlanes is kept. */
  int RegionFlags = 0;
  /** Planes with a zero normal, left out (they clip nothing). */
  int DegeneratePlanes = 0;

  /** Adds the world planes, mapped through index -> world (an invertible affine map). */
  void AddWorldPlanes(const std::vector<WorldPlane>& planes, const glm::dmat4& indexToWorld);

  /**
   * Adds VTK's cropping: `planes` in data coordinates, `bounds` the input's bounds,
   * `dataToIndex` data -> index space, `flags` VTK's 27 region bits (bit r: region r + 1 of
   * VTK, r = cx + 3 cy + 9 cz with c 0 below the lower plane, 1 between, 2 above).
   */
  void AddCropping(
    const double planes[6], const double bounds[6], const glm::dmat4& dataToIndex, int flags);

  /** Whether index-space point p is kept (planes and regions). */
  bool Keeps(const glm::dvec3& p) const;
};

}

#endif
