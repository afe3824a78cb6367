/**
 * @file   vdlsReduction.h
 * @brief  Interactive reduction (AutoAdjustSampleDistances): how coarse the next frame is
 *         drawn to fit the renderer's time budget, without GL.
 *
 * As VTK's GPU mapper, the time the next frame may take comes from the renderer (the
 * volume's allocated render time), and the fraction of a full-quality frame that fits is
 * averaged with the previous one, so that the quality does not flicker. Unlike VTK's
 * mapper (which only lengthens the sample distance, by 2, 5 or 10), the reduction follows
 * the project's speed/accuracy trade-off study: for the same time, coarsening the image
 * sample distance costs far less accuracy than coarsening the sample distance (study: 1.5
 * pixels 0.44 of the time at -2.6 dB, twice the sample distance 0.79 of the time at
 * -4.8 dB), so the image sample distance grows first, up to MaximumImageSampleDistance,
 * and only then the sample distance.
 */
#ifndef vdlsReduction_h
#define vdlsReduction_h

namespace vdls
{

struct Reduction
{
  double ImageSampleDistance = 1.0;  ///< pixels per ray along x and y
  double SampleDistanceFactor = 1.0; ///< times the full-quality sample distance
  /** Predicted time of this setting relative to the full-quality one. */
  double Cost(double fullImageSampleDistance) const;
};

/**
 * The full-quality setting (`imageSampleDistance`, factor 1) when `fraction` >= 1, else the
 * least reduced step of the ladder whose predicted cost fits `fraction`: image sample
 * distances of 1.5, 2, 3, 4, 6, 8 times the full one while they stay within
 * [minimumISD, maximumISD], then twice and four times the sample distance at the largest.
 * Never coarser than the last step.
 */
Reduction ChooseReduction(
  double fraction, double imageSampleDistance, double minimumISD, double maximumISD);

/**
 * The next fraction of a full-quality frame to aim for: `allocatedTime` over the full
 * frame's time estimated from the last frame (`lastTime`, drawn at cost `lastCost`),
 * averaged with `previousFraction` and capped at 1 (VTK's rule). A first frame
 * (lastTime <= 0) or a budget that is not positive keeps `previousFraction`.
 */
double NextReductionFraction(
  double previousFraction, double allocatedTime, double lastTime, double lastCost);

} // namespace vdls

#endif
