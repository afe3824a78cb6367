// SPDX-License-Identifier: BSD-3-Clause
#include "vdlsErrorModel.h"

#include <algorithm>

namespace vdls
{

void ErrorModel::Classify(double v, double rgba[4]) const
{
  const size_t n = this->Rgba.size() / 4;
  if (n == 0 || !std::isfinite(v))
  {
    rgba[0] = rgba[1] = rgba[2] = rgba[3] = 0.0;
    return;
  }
  const double x = this->Hi > this->Lo ? (v - this->Lo) / (this->Hi - this->Lo) : 0.0;
  const double t = std::min(1.0, std::max(0.0, x)) * static_cast<double>(n - 1);
  const size_t i = std::min(n - 1, static_cast<size_t>(t));
  const size_t j = std::min(n - 1, i + 1);
  const double w = t - static_cast<double>(i);
  for (int c = 0; c < 4; ++c)
  {
    rgba[c] = (1.0 - w) * this->Rgba[4 * i + c] + w * this->Rgba[4 * j + c];
  }
}

void ErrorModel::ShadeColor(
  const double rgb[3], const double g[3], const Ray& ray, double out[3]) const
{
  const std::array<double, 9>& m = this->GradientToWorld;
  double n[3];
  for (int a = 0; a < 3; ++a)
  {
    n[a] = m[3 * a] * g[0] + m[3 * a + 1] * g[1] + m[3 * a + 2] * g[2];
  }
  // The headlight shines along the ray, world direction l = A dir (A: index -> world), and
  // n = A^-T g, so n . l = g . dir, |l| = WorldPerIndex; both sides lit (VTK's volumes).
  const double nn = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]) * ray.WorldPerIndex;
  const std::array<double, 3>& dir = ray.Dir;
  const double cosine =
    nn > 0.0 ? std::min(1.0, std::abs(g[0] * dir[0] + g[1] * dir[1] + g[2] * dir[2]) / nn) : 0.0;
  const double diffuse = this->Ambient + this->Diffuse * cosine;
  // Phong with the headlight: the reflected light against the eye, r . v = 2 (n . l)^2 - 1.
  const double reflected = 2.0 * cosine * cosine - 1.0;
  const double specular =
    reflected > 0.0 ? this->Specular * std::pow(reflected, this->SpecularPower) : 0.0;
  for (int c = 0; c < 3; ++c)
  {
    out[c] = std::min(1.0, rgb[c] * diffuse + specular);
  }
}

double ErrorModel::PSNR(
  const std::vector<double>& pixels, const std::vector<double>& converged) const
{
  double sum = 0.0;
  const size_t n = std::min(pixels.size(), converged.size());
  for (size_t i = 0; i < n; ++i)
  {
    const double d =
      std::min(1.0, std::max(0.0, pixels[i])) - std::min(1.0, std::max(0.0, converged[i]));
    sum += d * d;
  }
  const double mse =
    (n ? sum / static_cast<double>(n) : 0.0) + std::pow(10.0, -this->FloorPSNR / 10.0);
  return -10.0 * std::log10(mse);
}

}
