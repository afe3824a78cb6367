// SPDX-License-Identifier: BSD-3-Clause
/**
 * @brief   numpy's default random generator in C++: `numpy.random.default_rng(seed)`.
 *
 * The generated phantoms of `vdls.phantoms` draw their noise and blob positions from
 * `np.random.default_rng(seed)`; the C++ benchmark builds the same volumes, so it draws the
 * same numbers: PCG64 (128-bit LCG, XSL-RR output) seeded through numpy's SeedSequence, and
 * the three draws the phantoms use: `random()` (53-bit doubles), `uniform(low, high)` and
 * `normal(loc, scale)` (numpy's 256-layer ziggurat, its tables computed as numpy's
 * `ziggurat_constants.py` computes them). Checked against numpy by
 * TestVDLSBenchGPUScenes.py. Plain C++, no VTK.
 */
#ifndef vdlsNumpyRandom_h
#define vdlsNumpyRandom_h

#include <cstdint>

namespace vdls
{
namespace bench
{

class NumpyGenerator
{
public:
  /** `np.random.default_rng(seed)` for a non-negative integer seed below 2^32. */
  explicit NumpyGenerator(std::uint32_t seed);

  /** The next raw 64-bit output of PCG64. */
  std::uint64_t NextUInt64();
  /** `random()`: a double in [0, 1) from the top 53 bits. */
  double NextDouble();
  /** `uniform(low, high)`: low + (high - low) * random(). */
  double Uniform(double low, double high);
  /** `standard_normal()`: numpy's ziggurat. */
  double StandardNormal();
  /** `normal(loc, scale)`: loc + scale * standard_normal(). */
  double Normal(double loc, double scale);

private:
  unsigned __int128 State = 0;
  unsigned __int128 Increment = 0;
};

}
}

#endif
