// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkVDLSVolumeRepresentation
 * @brief   ParaView's image volume representation drawn by vtkVDLSVolumeMapper.
 *
 * The "VDLS Volume" representation type of image data in ParaView. It is
 * vtkImageVolumeRepresentation (what "Volume" uses for vtkImageData) with the volume mapper
 * replaced by vtkVDLSVolumeMapper, so everything else is ParaView's: the volume property
 * gets the representation's colour map (LookupTable, a vtkColorTransferFunction) and opacity
 * map (ScalarOpacityFunction, a vtkPiecewiseFunction), scalar opacity unit distance,
 * interpolation, shading and blend mode; the image stays on the ranks that hold it (outline
 * LOD elsewhere); and in parallel each rank renders its own piece and the view composites
 * the pieces in visibility order (the representation asks for ordered compositing with its
 * piece bounds as the partition). Piece boundaries are exact: the mapper's proxy box is the
 * piece's point extent, and pieces split by cells share their boundary layer, so adjacent
 * boxes touch without overlapping.
 *
 * Translucent geometry: ParaView peels volumes together with translucent surfaces
 * (vtkDualDepthPeelingPass, the view's DepthPeelingForVolumes); vtkVDLSVolumeMapper takes
 * part in it as VTK's GPU ray caster does (see vtkVDLSPeelPass).
 *
 * Point and cell arrays of one to four components are drawn as "Volume" draws them: the
 * colour map's vector mode (Magnitude or a component) goes to the mapper as the base class
 * gives it to ParaView's own mappers, Map Scalars off draws 2 or 4 components as LA or RGBA,
 * the separate opacity array arrives as LA, and the 2D transfer function with its Y-axis
 * array. The rest of ParaView's "Volume
 * Rendering" settings reach the mapper as they reach VTK's for "Volume": blend mode, iso
 * values, shading, scalar opacity unit distance, the crop box (Cropping, CroppingOrigin,
 * CroppingScale; the mapper crops as VTK's does) and the slice function (on the volume
 * property, where vtkGPUVolumeRayCastMapper reads it). The base class gives the global
 * illumination settings and the 2D transfer function's Y-axis array only to ParaView's own
 * mappers; this class gives them to vtkVDLSVolumeMapper (which warns once that it does not
 * draw the global illumination). The render mode has no effect (there is one mapper): a mode other than Smart or
 * GPU Based gets a one-time warning.
 */
#ifndef vtkVDLSVolumeRepresentation_h
#define vtkVDLSVolumeRepresentation_h

#include "VDLSVolumeRepresentationModule.h" // For export macro
#include "vtkImageVolumeRepresentation.h"

class vtkVDLSVolumeMapper;

class VDLSVOLUMEREPRESENTATION_EXPORT vtkVDLSVolumeRepresentation
  : public vtkImageVolumeRepresentation
{
public:
  static vtkVDLSVolumeRepresentation* New();
  vtkTypeMacro(vtkVDLSVolumeRepresentation, vtkImageVolumeRepresentation);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /**
   * Forwarded to vtkVDLSVolumeMapper (see there): layers per layer pass, pixels per ray,
   * front-to-back (0) or back-to-front (1) traversal, precomputed and compact gradients and
   * the memory they may take, the texture size and memory budget past which the volume is
   * drawn by partitions.
   */
  void SetLayersPerPass(int layers);
  void SetImageSampleDistance(double distance);
  void SetTraversalOrder(int order);
  void SetPrecomputedGradients(int on);
  void SetCompactGradients(int on);
  void SetMaximumExtraVolumeBytesPerVoxel(double bytes);
  void SetMaximumTextureSize(int texels);
  void SetMaximumVolumeTextureBytes(double bytes);
  ///@}

  ///@{
  /**
   * ParaView's settings that vtkImageVolumeRepresentation forwards only to
   * vtkSmartVolumeMapper and vtkMultiBlockVolumeMapper: GlobalIlluminationReach and
   * VolumetricScatteringBlending go to vtkVDLSVolumeMapper (which names them in a warning when
   * it draws a shaded volume without them); VolumeRenderingMode (0 Smart, 1 Ray Cast Only,
   * 2 GPU Based, 3 OSPRay Based) chooses nothing, and a mode other than 0 or 2 is reported
   * once.
   */
  void SetGlobalIlluminationReach(float reach);
  void SetVolumetricScatteringBlending(float blending);
  void SetRequestedRenderMode(int mode);
  ///@}

  /**
   * The mapper, for its statistics (samples, passes, time of the last render).
   */
  vtkVDLSVolumeMapper* GetVDLSMapper();

protected:
  vtkVDLSVolumeRepresentation();
  ~vtkVDLSVolumeRepresentation() override;

  /**
   * The base class's, and with UseTransfer2D the 2D transfer function's Y-axis array (the
   * second colour array) for vtkVDLSVolumeMapper, as the base class does for its own mapper.
   */
  void UpdateMapperParameters() override;

  int RequestedRenderMode = 0;
  bool RenderModeWarned = false;

private:
  vtkVDLSVolumeRepresentation(const vtkVDLSVolumeRepresentation&) = delete;
  void operator=(const vtkVDLSVolumeRepresentation&) = delete;
};

#endif
