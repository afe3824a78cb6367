// SPDX-License-Identifier: BSD-3-Clause
/**
 * @brief   The scenes of Testing/Benchmarks/BenchMappers.py, generated in C++.
 *
 * The volumes of `vdls.phantoms` (the CT-like head, Marschner-Lobb, sparse blobs) and
 * BenchMappers.py's harmonic field, with the same formulas, the same evaluation order and
 * numpy's random numbers (vdlsNumpyRandom.h), so that they are the volumes the Python
 * benchmark renders (TestVDLSBenchGPUScenes.py holds them against vdls.phantoms); the
 * transfer functions of BenchMappers.py and `vdls.presets`; the clipping and cropping cuts;
 * and the scene lists of a run. No files: everything is generated.
 */
#ifndef vdlsBenchScenes_h
#define vdlsBenchScenes_h

#include "vtkSmartPointer.h" // For the volumes and properties

#include <functional> // For the scene's makers
#include <string>     // For names
#include <vector>     // For scene lists

class vtkImageData;
class vtkVolumeMapper;
class vtkVolumeProperty;

namespace vdls
{
namespace bench
{

/** vdls.phantoms.ct_head_array((nz, ny, nx), seed, noise) as unsigned char point scalars. */
vtkSmartPointer<vtkImageData> CTHead(int nx, int ny, int nz, unsigned seed = 1, double noise = 4.0);
/**
 * vdls.phantoms.marschner_lobb_array(n, fm, alpha) (float), its z axis along VTK's y (view
 * up) as BenchMappers.py's np.swapaxes(..., 0, 1) lays it.
 */
vtkSmartPointer<vtkImageData> MarschnerLobb(int n = 41, double fm = 6.0, double alpha = 0.25);
/** BenchMappers.harmonic_array(n): sin(2 pi x) sin(3 pi y) cos(2 pi z) on [-1, 1]^3, float. */
vtkSmartPointer<vtkImageData> Harmonic(int n);
/** vdls.phantoms.blobs_array(n, count, seed): Gaussian blobs in empty space, unsigned char. */
vtkSmartPointer<vtkImageData> Blobs(int n, int count = 12, unsigned seed = 3);

/** The blend modes of the sweep, as vdls.scenes names them. */
const std::vector<std::string>& BlendModes();
/** Sets `blend` (a vdls.scenes name) on `mapper`; false for an unknown name. */
bool SetBlendMode(vtkVolumeMapper* mapper, const std::string& blend);

/** A scene: its volume, its volume property over the data range, and an optional cut. */
struct Scene
{
  std::string Name;
  std::string Title;
  std::string Blend = "composite";
  std::function<vtkSmartPointer<vtkImageData>()> Make;
  std::function<vtkSmartPointer<vtkVolumeProperty>(double lo, double hi)> Property;
  /** Clipping planes or cropping, applied to every mapper alike (may be empty). */
  std::function<void(vtkVolumeMapper*, vtkImageData*)> Cut;
  /** Why the picture is empty by design (BenchMappers.py's scene), or empty: it is not. */
  std::string EmptyBecause;
};

/**
 * BenchMappers.py's scenes (shaded composite): ml41, harmonic64, ct128, ct256x225, ct128clip,
 * ct128crop, blobs128; with `quick` its --quick sizes (harmonic48, ct64, ct128x112, ct64clip,
 * ct64crop, blobs64); with `scale` also the 512^3 CT phantom (ct512). Then the blend-mode
 * sweep on the CT phantom (128^3, 64^3 with `quick`), unshaded: blend-composite,
 * blend-maximum, blend-minimum, blend-average, blend-additive, blend-isosurface.
 */
std::vector<Scene> SceneList(bool quick, bool scale);
/**
 * A scene by name beyond the list: ct<N> (the N^3 CT phantom) or ct<N>x<M> (N x N x M), as
 * ct128 is drawn; false for any other name.
 */
bool SceneByName(const std::string& name, Scene& scene);

}
}

#endif
