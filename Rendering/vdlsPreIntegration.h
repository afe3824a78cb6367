// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   vdlsPreIntegration.h
 * @brief  Pre-integrated classification (Engel et al. 2001): the colour and opacity of a ray
 *         segment over (front value, back value), without GL.
 *
 * The emission-absorption model in VTK's convention: a point sample of opacity a over the
 * sample distance d has opacity 1 - (1 - a)^(d / u) (u: the property's unit distance), so
 * the extinction per unit length is sigma(s) = -ln(1 - a(s)) / u and the emission is
 * c(s) sigma(s). A segment of length d along which the value goes linearly from the front
 * value f to the back value b then has
 *
 *   opacity 1 - exp(-integral of sigma), premultiplied colour the integral over the segment
 *   of c sigma exp(-extinction in front of it).
 *
 * Entry (i, j) of the table is the segment from value i to value j (Entries values evenly
 * over the table range, entry e at lo + e (hi - lo) / (Entries - 1)). The integral is taken
 * by the midpoint rule over `Oversampling` sub-cells between consecutive entries, the
 * functions read at each sub-cell's centre, each sub-cell integrated exactly for constant
 * colour and extinction; on the diagonal (f = b) it is the point sample itself, equal to the
 * 1D table of opacity-corrected point classification. All in double; the result is float.
 *
 * Beside each entry, its centroid: where along the segment (0: front, 1: back) its opacity
 * is taken, the mean position weighted by each sub-cell's share of the segment's opacity
 * (what it absorbs of the light that reaches it). A segment is shaded once, with the
 * gradient there: where it crosses an opacity spike, not at its middle. On the diagonal the
 * value is constant and the centroid that of exponential absorption, 1/x - 1/(e^x - 1) for
 * x = -ln(1 - alpha) (1/2 for a transparent entry, 0 for an opaque one).
 *
 * It does not read VTK's functions: the caller samples them (FunctionSamples()).
 */
#ifndef vdlsPreIntegration_h
#define vdlsPreIntegration_h

#include <vector> // For the tables

namespace vdls
{

struct PreIntegration
{
  int Entries = 256;    ///< values along each axis of the table
  int Oversampling = 8; ///< sub-cells between two entries
  double Length = 1.0;  ///< the segment's length (the sample distance)
  double UnitDistance = 1.0;

  /** Values at which the caller samples the functions: the entries, then the sub-cell centres. */
  int FunctionSamples() const { return Entries + (Entries - 1) * Oversampling; }
  /**
   * Normalised position in [0, 1] of function sample k (k < Entries: entry k; else sub-cell
   * m = k - Entries, between entries m / Oversampling and the next, at its centre).
   */
  double SamplePosition(int k) const;

  /**
   * The table: `rgba` holds FunctionSamples() non-premultiplied RGBA quadruples (in [0, 1])
   * at SamplePosition(k). Writes Entries x Entries premultiplied RGBA quadruples, row j
   * (back value) by column i (front value): table[4 (j Entries + i) + c], and when
   * `centroid` is given, Entries x Entries centroids in the same order. Returns false when
   * the sizes do not fit.
   */
  bool Build(const std::vector<double>& rgba, std::vector<float>& table,
    std::vector<float>* centroid = nullptr) const;

  /** The centroid of a constant segment of opacity `alpha` (see the file comment). */
  static double ConstantCentroid(double alpha);

  /** The texture coordinate of normalised value t along an axis of the table (texel centres). */
  double TableCoordinate(double t) const { return (t * (Entries - 1) + 0.5) / Entries; }
};

}

#endif
