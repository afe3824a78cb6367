// SPDX-License-Identifier: BSD-3-Clause
#include "vdlsPreIntegration.h"

#include <algorithm>
#include <cmath>

namespace vdls
{

double PreIntegration::SamplePosition(int k) const
{
  if (k < this->Entries)
  {
    return static_cast<double>(k) / (this->Entries - 1);
  }
  const int m = k - this->Entries;
  return (m + 0.5) / (static_cast<double>(this->Oversampling) * (this->Entries - 1));
}

double PreIntegration::ConstantCentroid(double alpha)
{
  if (!(alpha > 0.0))
  {
    return 0.5;
  }
  if (alpha >= 1.0)
  {
    return 0.0;
  }
  const double x = -std::log1p(-alpha);
  // 1/x - 1/(e^x - 1) = 1/2 - x/12 + x^3/720 - ...: the series where the difference cancels.
  return x < 1e-3 ? 0.5 - x / 12.0 : 1.0 / x - 1.0 / std::expm1(x);
}

bool PreIntegration::Build(
  const std::vector<double>& rgba, std::vector<float>& table, std::vector<float>* centroid) const
{
  const int n = this->Entries;
  const int r = this->Oversampling;
  if (n < 2 || r < 1 || rgba.size() != 4 * static_cast<size_t>(this->FunctionSamples()) ||
    !(this->Length > 0.0) || !(this->UnitDistance > 0.0))
  {
    return false;
  }
  const size_t cells = static_cast<size_t>(n - 1) * r;
  table.assign(4 * static_cast<size_t>(n) * n, 0.0f);
  if (centroid)
  {
    centroid->assign(static_cast<size_t>(n) * n, 0.5f);
  }
  auto clamp01 = [](double x) { return std::min(1.0, std::max(0.0, x)); };
  // ln(transmittance) of each sub-cell per unit of length / u, and its colour.
  std::vector<double> logT(cells), color(3 * cells);
  for (size_t m = 0; m < cells; ++m)
  {
    const double* s = &rgba[4 * (n + m)];
    const double a = clamp01(s[3]);
    logT[m] = a >= 1.0 ? -HUGE_VAL : std::log1p(-a);
    for (int c = 0; c < 3; ++c)
    {
      color[3 * m + c] = clamp01(s[c]);
    }
  }
  const double ratio = this->Length / this->UnitDistance;
  // The diagonal: the point sample, opacity-corrected for the whole segment.
  for (int i = 0; i < n; ++i)
  {
    const double* s = &rgba[4 * i];
    const double a = clamp01(s[3]);
    const double alpha = a >= 1.0 ? 1.0 : -std::expm1(ratio * std::log1p(-a));
    float* out = &table[4 * (static_cast<size_t>(i) * n + i)];
    for (int c = 0; c < 3; ++c)
    {
      out[c] = static_cast<float>(clamp01(s[c]) * alpha);
    }
    out[3] = static_cast<float>(alpha);
    if (centroid)
    {
      (*centroid)[static_cast<size_t>(i) * n + i] = static_cast<float>(ConstantCentroid(alpha));
    }
  }
  // Off the diagonal: |j - i| entries apart, every sub-cell is the same length, so the
  // sub-cells' transmittances are computed once per distance.
  std::vector<double> t(cells), emit(3 * cells);
  for (int delta = 1; delta < n; ++delta)
  {
    const double h = ratio / (static_cast<double>(delta) * r); // sub-cell length / u
    for (size_t m = 0; m < cells; ++m)
    {
      t[m] = std::exp(logT[m] * h);
      for (int c = 0; c < 3; ++c)
      {
        emit[3 * m + c] = color[3 * m + c] * (1.0 - t[m]);
      }
    }
    for (int lo = 0; lo + delta < n; ++lo)
    {
      const size_t first = static_cast<size_t>(lo) * r,
                   end = first + static_cast<size_t>(delta) * r;
      // Front to back, rising values (lo -> hi) and falling (hi -> lo).
      for (int dir = 0; dir < 2; ++dir)
      {
        double transmit = 1.0, rgb[3] = { 0.0, 0.0, 0.0 }, moment = 0.0;
        const size_t cellsHere = end - first;
        for (size_t q = 0; q < cellsHere && transmit > 1e-300; ++q)
        {
          const size_t m = dir == 0 ? first + q : end - 1 - q;
          rgb[0] += transmit * emit[3 * m];
          rgb[1] += transmit * emit[3 * m + 1];
          rgb[2] += transmit * emit[3 * m + 2];
          // This sub-cell's share of the opacity, at its centre.
          moment += transmit * (1.0 - t[m]) * (q + 0.5);
          transmit *= t[m];
        }
        const int front = dir == 0 ? lo : lo + delta, back = dir == 0 ? lo + delta : lo;
        float* out = &table[4 * (static_cast<size_t>(back) * n + front)];
        for (int c = 0; c < 3; ++c)
        {
          out[c] = static_cast<float>(rgb[c]);
        }
        out[3] = static_cast<float>(1.0 - transmit);
        if (centroid && transmit < 1.0)
        {
          (*centroid)[static_cast<size_t>(back) * n + front] =
            static_cast<float>(moment / ((1.0 - transmit) * static_cast<double>(cellsHere)));
        }
      }
    }
  }
  return true;
}

}
