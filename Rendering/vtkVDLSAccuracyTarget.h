// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkVDLSAccuracyTarget
 * @brief   Chooses the sample distance and pre-integration that reach a requested PSNR
 *          (vtkVDLSVolumeMapper::SetTargetError), from vdls::ErrorModel.
 *
 * Casts a sparse grid of the view's rays (20 x 20 over the viewport) through the volume on
 * the CPU, in double, with the volume property's first-component functions and shading
 * coefficients under a headlight, and finds for point and for pre-integrated classification
 * the largest sample distance (1/8 to 64 voxel spacings) whose estimated PSNR against the
 * converged integral reaches the target; the cheaper of the two wins (a pre-integrated
 * sample costs 1.3 point samples, the trade-off study's ratio); when neither reaches it,
 * the more accurate at the finest distance. The image sample distance stays 1: estimating
 * the upsampling error on a sparse set of pixels was measured too unreliable (+-6 dB: the
 * error sits in a few silhouette pixels). Composite, one component of point data, 1D
 * functions; the caller checks that.
 */
#ifndef vtkVDLSAccuracyTarget_h
#define vtkVDLSAccuracyTarget_h

#include "vtkObject.h"

#include "vdlsRayFrame.h" // For the view

class vtkDataArray;
class vtkVolumeProperty;

class vtkVDLSAccuracyTarget : public vtkObject
{
public:
  static vtkVDLSAccuracyTarget* New();
  vtkTypeMacro(vtkVDLSAccuracyTarget, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /** What a choice is made for. */
  struct Scene
  {
    vtkDataArray* Scalars = nullptr; ///< one component, point data
    const int* Dims = nullptr;
    double ValueScale[2] = { 1.0, 0.0 }; ///< data value = raw * [0] + [1]
    vtkVolumeProperty* Property = nullptr;
    const vdls::RayFrame* Rays = nullptr;
    vdls::Box Box{ { 0, 0, 0, 0, 0, 0 } };
    double Background[3] = { 0, 0, 0 };
    double MeanSpacing = 1.0;  ///< world units per voxel, the distances' scale
    int Width = 1, Height = 1; ///< the viewport's pixels
  };

  /** The choice: world sample distance, pre-integration, the estimated PSNR (dB). */
  struct Choice
  {
    double SampleDistance = 1.0;
    bool PreIntegration = false;
    double EstimatedPSNR = 0.0;
    bool Reached = false; ///< the estimate reaches the target
  };

  /** Chooses for `target` dB; false when the scene cannot be modelled (unknown type). */
  bool Choose(const Scene& scene, double target, Choice& choice);

protected:
  vtkVDLSAccuracyTarget() = default;
  ~vtkVDLSAccuracyTarget() override = default;

private:
  vtkVDLSAccuracyTarget(const vtkVDLSAccuracyTarget&) = delete;
  void operator=(const vtkVDLSAccuracyTarget&) = delete;
};

#endif
