#include "vdlsReduction.h"

#include <algorithm>
#include <cmath>

namespace vdls
{

double Reduction::Cost(double fullImageSampleDistance) const
{
  // Rays scale with the pixels per ray squared, samples per ray with the sample distance.
  const double r = fullImageSampleDistance / this->ImageSampleDistance;
  return r * r / this->SampleDistanceFactor;
}

Reduction ChooseReduction(
  double fraction, double imageSampleDistance, double minimumISD, double maximumISD)
{
  Reduction full;
  full.ImageSampleDistance = imageSampleDistance;
  if (!(fraction < 1.0))
  {
    return full;
  }
  const double lo = std::max(imageSampleDistance, minimumISD);
  const double hi = std::max(lo, maximumISD);
  Reduction last = full;
  for (double k : { 1.5, 2.0, 3.0, 4.0, 6.0, 8.0 })
  {
    Reduction step;
    step.ImageSampleDistance = std::min(hi, std::max(lo, k * imageSampleDistance));
    if (step.ImageSampleDistance <= last.ImageSampleDistance)
    {
      continue; // clamped onto the previous step
    }
    last = step;
    if (step.Cost(imageSampleDistance) <= fraction)
    {
      return step;
    }
  }
  for (double f : { 2.0, 4.0 })
  {
    last.SampleDistanceFactor = f;
    if (last.Cost(imageSampleDistance) <= fraction)
    {
      return last;
    }
  }
  return last;
}

double NextReductionFraction(
  double previousFraction, double allocatedTime, double lastTime, double lastCost)
{
  if (!(lastTime > 0.0) || !(allocatedTime > 0.0) || !(lastCost > 0.0))
  {
    return previousFraction;
  }
  const double fullTime = lastTime / lastCost;
  const double wanted = allocatedTime / fullTime;
  return std::min(1.0, 0.5 * (wanted + previousFraction));
}

} // namespace vdls
