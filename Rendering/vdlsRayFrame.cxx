// SPDX-License-Identifier: BSD-3-Clause
#include "vdlsRayFrame.h"

#include <algorithm>
#include <cmath>

namespace vdls
{

Box PaddedIndexBox(const int extent[6])
{
  Box box;
  for (int a = 0; a < 3; ++a)
  {
    double lo = extent[2 * a], hi = extent[2 * a + 1];
    if (hi <= lo)
    {
      lo -= 0.5;
      hi = lo + 1.0;
    }
    box[2 * a] = lo;
    box[2 * a + 1] = hi;
  }
  return box;
}

glm::dmat4 FromRowMajor(const double m[16])
{
  glm::dmat4 r(1.0);
  for (int row = 0; row < 4; ++row)
  {
    for (int col = 0; col < 4; ++col)
    {
      r[col][row] = m[4 * row + col];
    }
  }
  return r;
}

bool RayFrame::Set(const glm::dmat4& indexToWorld, const glm::dmat4& worldToView,
  const glm::dmat4& viewToClip, const Box& box)
{
  const glm::dmat3 linear(indexToWorld);
  const double det = glm::determinant(linear);
  if (!std::isfinite(det) || det == 0.0)
  {
    return false;
  }
  this->IndexToWorld = indexToWorld;
  this->WorldToView = worldToView;
  this->ViewToClip = viewToClip;
  // Compose the camera-relative part first: world -> view translation cancels the volume's
  // far origin before anything is rounded to float.
  const glm::dmat4 indexToView = worldToView * indexToWorld;
  this->IndexToClip = viewToClip * indexToView;
  this->ClipToIndex = glm::inverse(this->IndexToClip);
  this->IndexToWorldLinear = linear;
  this->IndexToViewLinear = glm::dmat3(indexToView);
  this->GradientIndexToView = glm::transpose(glm::inverse(this->IndexToViewLinear));
  this->IndexBox = box;
  return true;
}

std::array<int, 4> RayFrame::ProjectBox(const Box& box, int width, int height) const
{
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  for (int c = 0; c < 8; ++c)
  {
    const glm::dvec4 p(box[c & 1], box[2 + ((c >> 1) & 1)], box[4 + (c >> 2)], 1.0);
    const glm::dvec4 q = this->IndexToClip * p;
    if (!(q.w > 1e-12 * (std::abs(q.x) + std::abs(q.y) + std::abs(q.z) + 1.0)))
    {
      return { { 0, 0, width, height } };
    }
    const double sx = (q.x / q.w * 0.5 + 0.5) * width;
    const double sy = (q.y / q.w * 0.5 + 0.5) * height;
    x0 = std::min(x0, sx);
    x1 = std::max(x1, sx);
    y0 = std::min(y0, sy);
    y1 = std::max(y1, sy);
  }
  auto clampi = [](double v, int hi)
  { return static_cast<int>(std::min<double>(hi, std::max<double>(0.0, v))); };
  std::array<int, 4> r = { { clampi(std::floor(x0) - 1, width), clampi(std::floor(y0) - 1, height),
    clampi(std::ceil(x1) + 1, width), clampi(std::ceil(y1) + 1, height) } };
  if (r[2] <= r[0] || r[3] <= r[1])
  {
    return { { 0, 0, 0, 0 } };
  }
  return r;
}

double RayFrame::WorldDiagonal(const Box& box) const
{
  const glm::dvec3 d(box[1] - box[0], box[3] - box[2], box[5] - box[4]);
  // The longest world segment inside a parallelepiped is one of its four diagonals.
  double best = 0.0;
  for (int s = 0; s < 4; ++s)
  {
    const glm::dvec3 v(d.x, (s & 1) ? -d.y : d.y, (s & 2) ? -d.z : d.z);
    best = std::max(best, glm::length(this->IndexToWorldLinear * v));
  }
  return best;
}

int RayFrame::MaximumSamples(const Box& box, double d, int limit) const
{
  if (!(d > 0.0))
  {
    return 1;
  }
  const double n = std::floor(this->WorldDiagonal(box) / d) + 1.0;
  return static_cast<int>(std::max(1.0, std::min<double>(limit, n)));
}

int SamplesOnSegment(double t0, double t1, double d)
{
  if (!(t1 >= t0) || !(d > 0.0))
  {
    return 0;
  }
  return static_cast<int>(std::floor((t1 - t0) / d)) + 1;
}

double IncrementalDrift(const glm::dvec3& entry, const glm::dvec3& dv, int n)
{
  glm::vec3 p(entry);
  const glm::vec3 step(dv);
  double worst = 0.0;
  for (int k = 0; k < n; ++k)
  {
    const glm::dvec3 exact = entry + double(k) * dv;
    worst = std::max(worst, glm::length(glm::dvec3(p) - exact));
    p += step;
  }
  return worst;
}

} // namespace vdls
