// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   vdlsRayFrame.h
 * @brief  The view-dependent geometry of one VDLS frame, computed on the CPU in double.
 *
 * Rays march in the volume's continuous index space (voxel i at coordinate i). This file
 * holds the matrices between index space, world and clip space, the proxy box, its
 * projection to the viewport, and the upper bound on samples per ray. All of it is plain
 * C++ on GLM doubles: no GL, unit-tested on its own. Composing the matrices in double here
 * (index -> world -> clip) keeps far origins (1e7) exact to float precision in the shader,
 * because the composed matrix only holds camera-relative quantities.
 */
#ifndef vdlsRayFrame_h
#define vdlsRayFrame_h

#include <array> // For boxes

#include <glm/glm.hpp> // For matrices

namespace vdls
{

/**
 * A proxy box in index space, {lo_x, hi_x, lo_y, hi_y, lo_z, hi_z}. An axis with one voxel
 * (lo == hi) is padded to +-0.5 voxel, so that slabs one voxel thick have volume.
 */
using Box = std::array<double, 6>;
Box PaddedIndexBox(const int extent[6]);

/** Row-major 4x4 doubles (VTK's vtkMatrix4x4 layout) to a GLM matrix. */
glm::dmat4 FromRowMajor(const double m[16]);

struct RayFrame
{
  glm::dmat4 IndexToWorld{ 1.0 };
  glm::dmat4 WorldToView{ 1.0 };
  glm::dmat4 ViewToClip{ 1.0 };
  glm::dmat4 IndexToClip{ 1.0 };
  glm::dmat4 ClipToIndex{ 1.0 };
  glm::dmat3 IndexToViewLinear{ 1.0 };   ///< direction vectors, index -> view
  glm::dmat3 GradientIndexToView{ 1.0 }; ///< gradients (covectors), index -> view
  glm::dmat3 IndexToWorldLinear{ 1.0 };  ///< direction vectors, index -> world
  Box IndexBox{ { 0, 0, 0, 0, 0, 0 } };

  /**
   * Sets every matrix from index -> world (origin, spacing, direction and the volume's
   * matrix), world -> view and view -> clip. Returns false when index -> world is singular.
   */
  bool Set(const glm::dmat4& indexToWorld, const glm::dmat4& worldToView,
    const glm::dmat4& viewToClip, const Box& box);

  /**
   * Pixel rectangle {x0, y0, x1, y1} (x1, y1 exclusive) that the box covers in a viewport of
   * the given size, padded by one pixel and clipped to the viewport; the whole viewport
   * when a corner lies behind the eye. Empty ({0,0,0,0}) when the box is off screen.
   */
  std::array<int, 4> ProjectBox(const Box& box, int width, int height) const;

  /** World length of the box's diagonal. */
  double WorldDiagonal(const Box& box) const;

  /**
   * Upper bound on the samples of any ray through the box at world sample distance d:
   * floor(diagonal / d) + 1. Clamped to [1, limit].
   */
  int MaximumSamples(const Box& box, double d, int limit) const;
};

/**
 * Samples of one ray from entry parameter t0 to exit t1 (world lengths along the ray) at
 * spacing d: floor((t1 - t0) / d) + 1 when t1 >= t0, else 0. The same rule as the ray set-up
 * shader.
 */
int SamplesOnSegment(double t0, double t1, double d);

/**
 * Largest distance between the k-th of n sample positions computed incrementally in float
 * (the paper's Eq. 1, p += dv) and directly (p = entry + k dv, in double), in index units,
 * for a ray from `entry` with step `dv`. Used to choose direct positions and to bound drift.
 */
double IncrementalDrift(const glm::dvec3& entry, const glm::dvec3& dv, int n);

} // namespace vdls

#endif
