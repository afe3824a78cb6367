// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   vdlsReduction.h
 * @brief  Interactive reduction (AutoAdjustSampleDistances): how coarse the next frame is
 *         drawn to fit the renderer's time budget, without GL.
 *
 * As VTK's GPU mapper, the time the next frame may take comes from the renderer (the
 * volume's allocated render time). Unlike VTK's mapper (which only lengthens the sample
 * distance, by 2, 5 or 10), the reduction follows the project's speed/accuracy trade-off
 * study: for the same time, coarsening the image sample distance costs far less accuracy
 * than coarsening the sample distance (study: 1.5 pixels 0.44 of the time at -2.6 dB, twice
 * the sample distance 0.79 of the time at -4.8 dB), so the image sample distance grows
 * first, up to MaximumImageSampleDistance, and only then the sample distance.
 *
 * The time of a frame is modelled as a fixed part plus a part proportional to the rays
 * times the samples per ray; both are learnt from the frames drawn (a full-quality frame
 * gives the whole, a reduced one the fixed part), so that the choice neither overshoots the
 * budget nor drifts coarser than it needs.
 */
#ifndef vdlsReduction_h
#define vdlsReduction_h

namespace vdls
{

struct Reduction
{
  double ImageSampleDistance = 1.0;  ///< pixels per ray along x and y
  double SampleDistanceFactor = 1.0; ///< times the full-quality sample distance
  /** Rays times samples relative to the full-quality frame (image sample distance `full`). */
  double Work(double full) const;
};

/** What a frame costs, learnt from the frames drawn. */
class ReductionModel
{
public:
  /** Learns from a frame drawn with `drawn` in `seconds` (full image sample distance `full`). */
  void Update(double seconds, const Reduction& drawn, double full);
  /** The predicted seconds of a frame drawn with `r`; 0 before the first frame. */
  double Predict(const Reduction& r, double full) const;
  double GetFullTime() const { return this->FullTime; }
  double GetFixedTime() const { return this->FixedTime; }

private:
  double FullTime = 0.0;  ///< seconds of a full-quality frame
  double FixedTime = 0.0; ///< the part of it that does not scale with the work
  bool FullMeasured = false;
};

/**
 * The full-quality setting (`imageSampleDistance`, factor 1) when its predicted time fits
 * `budget` (or nothing is known yet), else the least reduced step of the ladder that fits:
 * image sample distances of 1.5, 2, 3, 4, 6, 8 times the full one while they stay within
 * [minimumISD, maximumISD], then twice and four times the sample distance at the largest.
 * Never coarser than the last step.
 */
Reduction ChooseReduction(const ReductionModel& model, double budget, double imageSampleDistance,
  double minimumISD, double maximumISD);

} // namespace vdls

#endif
