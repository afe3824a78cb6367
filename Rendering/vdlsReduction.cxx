// SPDX-License-Identifier: BSD-3-Clause
#include "vdlsReduction.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace vdls
{

double Reduction::Work(double full) const
{
  // Rays scale with the pixels per ray squared, samples per ray with the sample distance.
  const double r = full / this->ImageSampleDistance;
  return r * r / this->SampleDistanceFactor;
}

void ReductionModel::Update(double seconds, const Reduction& drawn, double full)
{
  if (!(seconds > 0.0) || !std::isfinite(seconds))
  {
    return;
  }
  const double work = drawn.Work(full);
  if (work >= 1.0)
  {
    this->FullTime = seconds;
    this->FullMeasured = true;
    this->FixedTime = std::min(this->FixedTime, seconds);
    return;
  }
  if (!this->FullMeasured)
  {
    // No full frame yet: the whole time scales with the work (an upper bound of the full).
    this->FullTime = std::max(this->FullTime, seconds / work);
    return;
  }
  // seconds = fixed + (full - fixed) work: the fixed part this frame implies, averaged with
  // the last estimate (frame times are noisy), within [0, full].
  const double fixed = (seconds - this->FullTime * work) / (1.0 - work);
  const double estimate = std::min(this->FullTime, std::max(0.0, fixed));
  this->FixedTime = 0.5 * (this->FixedTime + estimate);
  if (seconds > this->FullTime)
  {
    this->FullTime = seconds; // a reduced frame slower than the full one: the full is stale
  }
}

double ReductionModel::Predict(const Reduction& r, double full) const
{
  return this->FixedTime + (this->FullTime - this->FixedTime) * std::min(1.0, r.Work(full));
}

Reduction ChooseReduction(const ReductionModel& model, double budget, double imageSampleDistance,
  double minimumISD, double maximumISD)
{
  Reduction full;
  full.ImageSampleDistance = imageSampleDistance;
  if (!(model.GetFullTime() > 0.0) || !(budget < model.Predict(full, imageSampleDistance)))
  {
    return full;
  }
  const double lo = std::max(imageSampleDistance, minimumISD);
  const double hi = std::max(lo, maximumISD);
  std::vector<Reduction> ladder;
  for (double k : { 1.5, 2.0, 3.0, 4.0, 6.0, 8.0 })
  {
    Reduction step;
    step.ImageSampleDistance = std::min(hi, std::max(lo, k * imageSampleDistance));
    if (step.ImageSampleDistance >
      (ladder.empty() ? imageSampleDistance : ladder.back().ImageSampleDistance))
    {
      ladder.push_back(step);
    }
  }
  Reduction last = ladder.empty() ? full : ladder.back();
  for (double f : { 2.0, 4.0 })
  {
    last.SampleDistanceFactor = f;
    ladder.push_back(last);
  }
  for (const Reduction& step : ladder)
  {
    if (model.Predict(step, imageSampleDistance) <= budget)
    {
      return step;
    }
  }
  return ladder.back();
}

} // namespace vdls
