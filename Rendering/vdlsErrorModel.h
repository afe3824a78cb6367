// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   vdlsErrorModel.h
 * @brief  The image error of a sample distance, with and without pre-integration, estimated
 *         on a sparse set of the view's rays in double, without GL (SetTargetError()).
 *
 * For each ray (index space, clipped to the volume) it integrates the emission-absorption
 * model three ways, all in VTK's convention (opacity a over a segment of length d is
 * 1 - (1 - a)^(d / UnitDistance)), shaded with a headlight:
 *
 * - the converged integral: pre-integrated segments (below) Fine index steps long (1/8
 *   voxel by default), each classified at SubSegments points;
 * - point classification at sample distance d, as the mapper samples: sample k one step
 *   past the entry, k = 1 .. floor(L / d), each a full step;
 * - pre-integration at d, as the mapper integrates: the segment from sample k - 1 (the
 *   entry for k = 1) to sample k, and the tail from the last sample to the exit, the value
 *   linear along each, shaded with the gradient at its centroid (vdlsPreIntegration.h).
 *
 * The pixel is the ray's premultiplied colour over the background; the estimate is the
 * PSNR of the candidate's pixels against the converged ones over every ray (rays that miss
 * the volume count, with no error), with the mapper's own error floor added in squares
 * (FloorPSNR: float tables, 8-bit output, calibrated by the trade-off study).
 *
 * The volume is read through a sampler: `double Value(const double p[3])` (trilinear, index
 * space) and `void Gradient(const double p[3], double g[3])` (index space, per index step).
 */
#ifndef vdlsErrorModel_h
#define vdlsErrorModel_h

#include <algorithm>  // For min, max
#include <array>      // For vectors
#include <cmath>      // For the integrals
#include <functional> // For the view's rays
#include <vector>     // For rays and tables

namespace vdls
{

struct ErrorModel
{
  /** One ray: from Entry along the unit index-space direction Dir, Length index units. */
  struct Ray
  {
    std::array<double, 3> Entry{ { 0, 0, 0 } };
    std::array<double, 3> Dir{ { 0, 0, 1 } };
    double Length = 0.0;        ///< 0: the ray misses the volume (a background pixel)
    double WorldPerIndex = 1.0; ///< world length of one index unit along Dir
  };

  // Classification: non-premultiplied RGBA at Entries values evenly over [Lo, Hi] (data
  // units, clamped outside), read with linear interpolation.
  std::vector<double> Rgba;
  double Lo = 0.0, Hi = 1.0;
  double UnitDistance = 1.0; ///< world units
  // Shading (a headlight along each ray): VTK's coefficients; Shade false: colour only.
  bool Shade = false;
  double Ambient = 0.1, Diffuse = 0.7, Specular = 0.2, SpecularPower = 10.0;
  /** Index-space gradient -> world normal direction (the inverse transpose of index -> world). */
  std::array<double, 9> GradientToWorld{ { 1, 0, 0, 0, 1, 0, 0, 0, 1 } };
  std::array<double, 3> Background{ { 0, 0, 0 } };
  double Fine = 0.125;     ///< index step of the converged integral
  double FloorPSNR = 46.0; ///< the mapper's error at convergence
  int SubSegments = 8;     ///< sub-steps of a pre-integrated segment, at least

  std::vector<Ray> Rays;

  /** The converged pixels (RGB per ray; the converged integral: pre-integrated segments
   * Fine long): compute once, before Estimate(). */
  template <typename Sampler>
  void Converge(const Sampler& volume);

  /** The PSNR (dB) of world sample distance `distance`, pre-integrated or not, on Rays. */
  template <typename Sampler>
  double Estimate(const Sampler& volume, double distance, bool preIntegrated) const;

  /** The view's ray through pixel (x, y) (its centre at x + 0.5, y + 0.5). */
  std::function<Ray(double x, double y)> RayAt;

  /**
   * The largest x in [lo, hi] (bisection over its logarithm, `steps` halvings) where
   * psnr(x), taken to fall as x grows, reaches `target` dB; lo when none does. `estimate`
   * receives psnr at the result.
   */
  template <typename Estimator>
  static double Largest(
    const Estimator& psnr, double target, double lo, double hi, double& estimate, int steps = 7);

  // The pieces (ErrorModel.cxx).
  /** RGBA (not premultiplied) of data value v. */
  void Classify(double v, double rgba[4]) const;
  /** Shaded colour of rgb with index-space gradient g on `ray` (its headlight). */
  void ShadeColor(const double rgb[3], const double g[3], const Ray& ray, double out[3]) const;
  /** The PSNR of pixels against `converged`, the floor included. */
  double PSNR(const std::vector<double>& pixels, const std::vector<double>& converged) const;

  std::vector<double> Converged; ///< RGB per ray

private:
  struct Accumulator
  {
    double Rgb[3] = { 0, 0, 0 };
    double Alpha = 0.0;
    // A piece of constant colour and opacity `a` (already corrected for its length).
    void Under(const double rgb[3], double a)
    {
      const double w = (1.0 - this->Alpha) * a;
      for (int c = 0; c < 3; ++c)
      {
        this->Rgb[c] += w * rgb[c];
      }
      this->Alpha += w;
    }
  };
  void Pixel(const Accumulator& acc, double* out) const
  {
    for (int c = 0; c < 3; ++c)
    {
      out[c] = acc.Rgb[c] + (1.0 - acc.Alpha) * this->Background[c];
    }
  }
  /** Opacity a of a point over `length` world units. */
  double Corrected(double a, double length) const
  {
    return a >= 1.0 ? 1.0 : -std::expm1(length / this->UnitDistance * std::log1p(-a));
  }
  template <typename Sampler>
  void Point(const Sampler& volume, const Ray& ray, const double p[3], double length,
    Accumulator& acc) const;
  template <typename Sampler>
  void Integrate(
    const Sampler& volume, const Ray& ray, double step, bool preIntegrated, double* pixel) const;
  /** One pixel: at world sample distance `distance`, or converged (distance < 0). */
  template <typename Sampler>
  void Trace(
    const Sampler& volume, const Ray& ray, double distance, bool preIntegrated, double* pixel) const
  {
    if (!(ray.Length > 0.0))
    {
      for (int c = 0; c < 3; ++c)
      {
        pixel[c] = this->Background[c];
      }
      return;
    }
    this->Integrate(volume, ray, distance < 0.0 ? this->Fine : distance / ray.WorldPerIndex,
      distance < 0.0 || preIntegrated, pixel);
  }
};

template <typename Sampler>
void ErrorModel::Point(
  const Sampler& volume, const Ray& ray, const double p[3], double length, Accumulator& acc) const
{
  double rgba[4];
  this->Classify(volume.Value(p), rgba);
  if (rgba[3] <= 0.0)
  {
    return;
  }
  double rgb[3] = { rgba[0], rgba[1], rgba[2] };
  if (this->Shade)
  {
    double g[3];
    volume.Gradient(p, g);
    this->ShadeColor(rgba, g, ray, rgb);
  }
  acc.Under(rgb, this->Corrected(rgba[3], length));
}

template <typename Sampler>
void ErrorModel::Integrate(
  const Sampler& volume, const Ray& ray, double step, bool preIntegrated, double* pixel) const
{
  Accumulator acc;
  const double world = step * ray.WorldPerIndex;
  auto at = [&](double t, double p[3])
  {
    for (int a = 0; a < 3; ++a)
    {
      p[a] = ray.Entry[a] + t * ray.Dir[a];
    }
  };
  const int n = std::max(1, static_cast<int>(std::floor(ray.Length / step)));
  if (!preIntegrated)
  {
    for (int k = 1; k <= n && acc.Alpha < 0.999; ++k)
    {
      double p[3];
      at(k * step, p);
      this->Point(volume, ray, p, world, acc);
    }
    this->Pixel(acc, pixel);
    return;
  }
  // Segments [k - 1, k] and the tail [n, L]: the value linear between the ends, shaded with
  // the gradient at the segment's centroid (where its opacity is taken), as the mapper does.
  double front[3];
  at(0.0, front);
  double frontValue = volume.Value(front);
  const double tail = std::max(0.0, ray.Length - n * step);
  for (int k = 1; k <= n + 1 && acc.Alpha < 0.999; ++k)
  {
    const double length = k <= n ? step : tail;
    if (length <= 0.0)
    {
      break;
    }
    double back[3];
    at((k - 1) * step + length, back);
    const double backValue = volume.Value(back);
    // The segment's table entry: its pieces composited front to back, then shaded as one.
    // As many pieces as table entries the value crosses (at least SubSegments), so that the
    // segment resolves the functions as the mapper's table does.
    Accumulator segment;
    double moment = 0.0;
    const double entries = static_cast<double>(this->Rgba.size() / 4);
    const double span = this->Hi > this->Lo
      ? std::abs(backValue - frontValue) / (this->Hi - this->Lo) * entries
      : 0.0;
    const int m = std::max(this->SubSegments, static_cast<int>(std::min(4096.0, std::ceil(span))));
    const double piece = length * ray.WorldPerIndex / m;
    for (int q = 0; q < m; ++q)
    {
      const double v = frontValue + (backValue - frontValue) * (q + 0.5) / m;
      double rgba[4];
      this->Classify(v, rgba);
      if (rgba[3] > 0.0)
      {
        const double before = segment.Alpha;
        segment.Under(rgba, this->Corrected(rgba[3], piece));
        moment += (segment.Alpha - before) * (q + 0.5) / m;
      }
    }
    if (segment.Alpha > 0.0)
    {
      double rgb[3] = { segment.Rgb[0] / segment.Alpha, segment.Rgb[1] / segment.Alpha,
        segment.Rgb[2] / segment.Alpha };
      if (this->Shade)
      {
        const double t = moment / segment.Alpha;
        double p[3], g[3], shaded[3];
        for (int a = 0; a < 3; ++a)
        {
          p[a] = front[a] + t * (back[a] - front[a]);
        }
        volume.Gradient(p, g);
        this->ShadeColor(rgb, g, ray, shaded);
        rgb[0] = shaded[0];
        rgb[1] = shaded[1];
        rgb[2] = shaded[2];
      }
      acc.Under(rgb, segment.Alpha);
    }
    for (int a = 0; a < 3; ++a)
    {
      front[a] = back[a];
    }
    frontValue = backValue;
  }
  this->Pixel(acc, pixel);
}

template <typename Sampler>
void ErrorModel::Converge(const Sampler& volume)
{
  this->Converged.assign(3 * this->Rays.size(), 0.0);
  for (size_t r = 0; r < this->Rays.size(); ++r)
  {
    this->Trace(volume, this->Rays[r], -1.0, true, &this->Converged[3 * r]);
  }
}

template <typename Sampler>
double ErrorModel::Estimate(const Sampler& volume, double distance, bool preIntegrated) const
{
  std::vector<double> pixels(3 * this->Rays.size(), 0.0);
  for (size_t r = 0; r < this->Rays.size(); ++r)
  {
    this->Trace(volume, this->Rays[r], distance, preIntegrated, &pixels[3 * r]);
  }
  return this->PSNR(pixels, this->Converged);
}

template <typename Estimator>
double ErrorModel::Largest(
  const Estimator& psnr, double target, double lo, double hi, double& estimate, int steps)
{
  estimate = psnr(hi);
  if (estimate >= target)
  {
    return hi;
  }
  estimate = psnr(lo);
  if (estimate < target)
  {
    return lo;
  }
  double low = std::log(lo), high = std::log(hi);
  double best = lo, bestEstimate = estimate;
  for (int s = 0; s < steps; ++s)
  {
    const double mid = 0.5 * (low + high);
    const double e = psnr(std::exp(mid));
    if (e >= target)
    {
      low = mid;
      best = std::exp(mid);
      bestEstimate = e;
    }
    else
    {
      high = mid;
    }
  }
  estimate = bestEstimate;
  return best;
}

}

#endif
