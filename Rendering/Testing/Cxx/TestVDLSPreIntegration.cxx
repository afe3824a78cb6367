// SPDX-License-Identifier: BSD-3-Clause
// The pre-integration table (vdlsPreIntegration, no GL): constant functions give the
// opacity-corrected point sample everywhere, the diagonal is the point sample, entries match
// a brute-force integral of the emission-absorption model along a linear segment, two
// half-length segments composite into the whole one, and front and back are not symmetric.
#include "vdlsPreIntegration.h"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <vector>

namespace
{
int Fail(const char* what)
{
  std::cerr << "FAILED: " << what << "\n";
  return 1;
}

// A piecewise-linear RGBA function of the normalised value: a narrow opaque red spike at 0.5
// over a faint blue ramp.
void Function(double t, double rgba[4])
{
  const double spike = std::max(0.0, 1.0 - std::abs(t - 0.5) / 0.02);
  rgba[0] = spike;
  rgba[1] = 0.2;
  rgba[2] = 1.0 - spike;
  rgba[3] = std::min(1.0, 0.05 * t + 0.95 * spike);
}

std::vector<double> Sample(const vdls::PreIntegration& p)
{
  std::vector<double> rgba(4 * static_cast<size_t>(p.FunctionSamples()));
  for (int k = 0; k < p.FunctionSamples(); ++k)
  {
    Function(p.SamplePosition(k), &rgba[4 * k]);
  }
  return rgba;
}

// The segment from value f to b over `length`, by fine point sampling (VTK's model).
void BruteForce(double f, double b, double length, double unit, double out[4])
{
  const int steps = 200000;
  const double h = length / steps;
  double transmit = 1.0;
  out[0] = out[1] = out[2] = 0.0;
  for (int s = 0; s < steps; ++s)
  {
    double rgba[4];
    Function(f + (b - f) * (s + 0.5) / steps, rgba);
    const double a = 1.0 - std::pow(1.0 - std::min(rgba[3], 1.0), h / unit);
    for (int c = 0; c < 3; ++c)
    {
      out[c] += transmit * a * rgba[c];
    }
    transmit *= 1.0 - a;
  }
  out[3] = 1.0 - transmit;
}

const float* Entry(const std::vector<float>& t, int n, int front, int back)
{
  return &t[4 * (static_cast<size_t>(back) * n + front)];
}
}

int TestVDLSPreIntegration(int, char*[])
{
  // Constant functions: every segment is the opacity-corrected point sample.
  {
    vdls::PreIntegration p;
    p.Entries = 32;
    p.Length = 0.7;
    p.UnitDistance = 2.0;
    std::vector<double> rgba(4 * static_cast<size_t>(p.FunctionSamples()));
    for (size_t k = 0; k < rgba.size(); k += 4)
    {
      rgba[k] = 0.3, rgba[k + 1] = 0.6, rgba[k + 2] = 0.9, rgba[k + 3] = 0.4;
    }
    std::vector<float> table;
    if (!p.Build(rgba, table))
    {
      return Fail("build");
    }
    const double alpha = 1.0 - std::pow(0.6, 0.35);
    for (int i = 0; i < p.Entries; ++i)
    {
      for (int j = 0; j < p.Entries; ++j)
      {
        const float* e = Entry(table, p.Entries, i, j);
        if (std::abs(e[3] - alpha) > 1e-6 || std::abs(e[0] - 0.3 * alpha) > 1e-6 ||
          std::abs(e[2] - 0.9 * alpha) > 1e-6)
        {
          return Fail("constant functions: not the corrected point sample");
        }
      }
    }
  }
  // A sharp function: against the brute-force integral, the diagonal against the point.
  vdls::PreIntegration p;
  p.Entries = 128;
  p.Oversampling = 8;
  p.Length = 1.0;
  p.UnitDistance = 1.0;
  std::vector<float> table;
  if (!p.Build(Sample(p), table))
  {
    return Fail("build");
  }
  double worst = 0.0;
  const int n = p.Entries;
  for (int i : { 0, 40, 63, 64, 65, 70, 127 })
  {
    for (int j : { 0, 30, 62, 64, 66, 90, 127 })
    {
      double exact[4];
      BruteForce(i / (n - 1.0), j / (n - 1.0), p.Length, p.UnitDistance, exact);
      const float* e = Entry(table, n, i, j);
      for (int c = 0; c < 4; ++c)
      {
        worst = std::max(worst, std::abs(e[c] - exact[c]));
      }
    }
  }
  std::cout << "pre-integration: largest error against brute force " << worst << "\n";
  if (!(worst < 3e-3)) // the midpoint rule: h^2 of the sub-cells
  {
    return Fail("pre-integration against the brute-force integral");
  }
  double point[4];
  Function(64 / (n - 1.0), point);
  if (std::abs(Entry(table, n, 64, 64)[3] - point[3]) > 1e-6)
  {
    return Fail("the diagonal is not the point sample");
  }
  // The spike crossed between two samples that both miss it: redder and over three times as opaque
  // as the faint ramp point sampling sees at both ends.
  const float* crossing = Entry(table, n, 40, 90);
  std::cout << "pre-integration: segment across the spike " << crossing[0] << " " << crossing[1]
            << " " << crossing[2] << " " << crossing[3] << "\n";
  const double ends = std::max(Entry(table, n, 40, 40)[3], Entry(table, n, 90, 90)[3]);
  if (!(crossing[3] > 0.1) || !(crossing[3] > 3.0 * ends) || !(crossing[0] > crossing[2]))
  {
    return Fail("a segment across the spike does not show it");
  }
  // Front and back: the same opacity either way, but the spike in front is seen unveiled by
  // the blue behind it, so starting on it is redder than ending on it.
  const float* ending = Entry(table, n, 40, 64);
  const float* starting = Entry(table, n, 64, 40);
  if (std::abs(ending[3] - starting[3]) > 1e-6 || !(starting[0] > ending[0]) ||
    !(starting[2] < ending[2]))
  {
    return Fail("front and back: not the order of emission and absorption");
  }
  // Composition: the segment (i, k) over 2 d is (i, j) over d then (j, k) over d.
  vdls::PreIntegration twice = p;
  twice.Length = 2.0 * p.Length;
  std::vector<float> table2;
  twice.Build(Sample(twice), table2);
  double compose = 0.0;
  for (int i : { 10, 50, 60 })
  {
    for (int k : { 70, 80, 110 })
    {
      const int j = (i + k) / 2;
      if ((i + k) % 2)
      {
        continue;
      }
      const float* a = Entry(table, n, i, j);
      const float* b = Entry(table, n, j, k);
      const float* whole = Entry(table2, n, i, k);
      for (int c = 0; c < 4; ++c)
      {
        compose = std::max(compose, std::abs(a[c] + (1.0 - a[3]) * b[c] - whole[c]));
      }
    }
  }
  std::cout << "pre-integration: largest composition error " << compose << "\n";
  if (!(compose < 1e-5))
  {
    return Fail("two half segments do not composite into the whole one");
  }
  std::cout << "TestVDLSPreIntegration passed\n";
  return 0;
}
