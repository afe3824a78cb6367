// SPDX-License-Identifier: BSD-3-Clause
// The pre-integration table (vdlsPreIntegration, no GL): constant functions give the
// opacity-corrected point sample everywhere, the diagonal is the point sample, entries match
// a brute-force integral of the emission-absorption model along a linear segment, two
// half-length segments composite into the whole one, front and back are not symmetric, and
// the centroids (where along a segment its opacity is taken) match the brute force's.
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

// The segment from value f to b over `length`, by fine point sampling (VTK's model), and
// its centroid: the mean position (0 front, 1 back) weighted by each step's share of the
// opacity.
void BruteForce(
  double f, double b, double length, double unit, double out[4], double* centroid = nullptr)
{
  double moment = 0.0;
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
    moment += transmit * a * (s + 0.5) / steps;
    transmit *= 1.0 - a;
  }
  out[3] = 1.0 - transmit;
  if (centroid)
  {
    *centroid = transmit < 1.0 ? moment / (1.0 - transmit) : 0.5;
  }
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
  std::vector<float> table, centroids;
  if (!p.Build(Sample(p), table, &centroids))
  {
    return Fail("build");
  }
  double worst = 0.0, worstCentroid = 0.0;
  const int n = p.Entries;
  for (int i : { 0, 40, 63, 64, 65, 70, 127 })
  {
    for (int j : { 0, 30, 62, 64, 66, 90, 127 })
    {
      double exact[4], centroid;
      BruteForce(i / (n - 1.0), j / (n - 1.0), p.Length, p.UnitDistance, exact, &centroid);
      const float* e = Entry(table, n, i, j);
      for (int c = 0; c < 4; ++c)
      {
        worst = std::max(worst, std::abs(e[c] - exact[c]));
      }
      worstCentroid =
        std::max(worstCentroid, std::abs(centroids[static_cast<size_t>(j) * n + i] - centroid));
    }
  }
  std::cout << "pre-integration: largest error against brute force " << worst << "\n";
  if (!(worst < 3e-3)) // the midpoint rule: h^2 of the sub-cells
  {
    return Fail("pre-integration against the brute-force integral");
  }
  std::cout << "pre-integration: largest centroid error against brute force " << worstCentroid
            << "\n";
  if (!(worstCentroid < 1e-2)) // a sub-cell is 1 / (8 |j - i|) of the segment
  {
    return Fail("centroids against the brute-force integral");
  }
  // Across the spike (entries 40 -> 90, spike at 63.5), its opacity is taken where the value
  // crosses it: 0.47 of the way, not at the middle; coming back (90 -> 40), at 0.53.
  const float across = centroids[static_cast<size_t>(90) * n + 40];
  const float back = centroids[static_cast<size_t>(40) * n + 90];
  std::cout << "pre-integration: centroids across the spike " << across << " " << back << "\n";
  if (!(std::abs(across - 23.5 / 50.0) < 0.03) || !(std::abs(back - 26.5 / 50.0) < 0.03))
  {
    return Fail("the centroid of a segment across the spike is not at the spike");
  }
  // A constant opaque-ish segment takes its opacity near its front.
  for (double alpha : { 0.0, 1e-9, 0.3, 0.95, 1.0 })
  {
    // Brute force of a constant segment: opacity alpha over the whole length.
    const int steps = 100000;
    double transmit = 1.0, moment = 0.0;
    const double a = 1.0 - std::pow(1.0 - alpha, 1.0 / steps);
    for (int s = 0; s < steps && alpha < 1.0; ++s)
    {
      moment += transmit * a * (s + 0.5) / steps;
      transmit *= 1.0 - a;
    }
    const double centroid = alpha >= 1.0 ? 0.0 : (transmit < 1.0 ? moment / (1.0 - transmit) : 0.5);
    if (std::abs(vdls::PreIntegration::ConstantCentroid(alpha) - centroid) > 1e-4)
    {
      return Fail("the centroid of a constant segment");
    }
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
