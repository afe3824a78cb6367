// SPDX-License-Identifier: BSD-3-Clause
#include "vtkVDLSVolumeRepresentation.h"

#include "vtkColorTransferFunction.h"
#include "vtkInformation.h"
#include "vtkObjectFactory.h"
#include "vtkVDLSVolumeMapper.h"
#include "vtkVolumeProperty.h"

vtkStandardNewMacro(vtkVDLSVolumeRepresentation);

vtkVDLSVolumeRepresentation::vtkVDLSVolumeRepresentation()
{
  // The base class creates a vtkMultiBlockVolumeMapper; the rest of it (data delivery,
  // ordered compositing, the outline LOD, the forwarding of the volume property, the choice
  // of the scalar array in UpdateMapperParameters()) works with any vtkVolumeMapper.
  this->VolumeMapper = vtkSmartPointer<vtkVDLSVolumeMapper>::New();
}

vtkVDLSVolumeRepresentation::~vtkVDLSVolumeRepresentation() = default;

void vtkVDLSVolumeRepresentation::SetGlobalIlluminationReach(float reach)
{
  this->GetVDLSMapper()->SetGlobalIlluminationReach(reach);
  this->Modified();
}

void vtkVDLSVolumeRepresentation::SetVolumetricScatteringBlending(float blending)
{
  this->GetVDLSMapper()->SetVolumetricScatteringBlending(blending);
  this->Modified();
}

void vtkVDLSVolumeRepresentation::SetRequestedRenderMode(int mode)
{
  this->RequestedRenderMode = mode;
  if (mode != 0 && mode != 2 && !this->RenderModeWarned)
  {
    this->RenderModeWarned = true;
    vtkWarningMacro("VolumeRenderingMode " << mode
                                           << " has no effect on \"VDLS Volume\": it is always "
                                              "drawn by vtkVDLSVolumeMapper on the GPU.");
  }
}

void vtkVDLSVolumeRepresentation::UpdateMapperParameters()
{
  this->Superclass::UpdateMapperParameters();
  vtkVDLSVolumeMapper* mapper = this->GetVDLSMapper();
  const bool yArray =
    this->UseTransfer2D && !this->UseGradientForTransfer2D && !this->ColorArray2Name.empty();
  mapper->SetTransfer2DYAxisArray(yArray ? this->ColorArray2Name.c_str() : nullptr);
  // The colour map's vector mode (Magnitude, a component), as the base class gives it to
  // ParaView's own mappers: with independent components only (dependent ones, and the
  // separate opacity array's two components, are drawn as they are).
  vtkColorTransferFunction* ctf =
    this->Property ? this->Property->GetRGBTransferFunction(0) : nullptr;
  if (ctf && !this->UseTransfer2D && this->Property->GetIndependentComponents())
  {
    mapper->SetVectorMode(ctf->GetVectorMode() == vtkScalarsToColors::MAGNITUDE
        ? vtkVDLSVolumeMapper::MAGNITUDE
        : vtkVDLSVolumeMapper::COMPONENT);
    mapper->SetVectorComponent(ctf->GetVectorComponent());
  }
  else
  {
    mapper->SetVectorMode(vtkVDLSVolumeMapper::DISABLED);
  }
}

vtkVDLSVolumeMapper* vtkVDLSVolumeRepresentation::GetVDLSMapper()
{
  return vtkVDLSVolumeMapper::SafeDownCast(this->VolumeMapper);
}

void vtkVDLSVolumeRepresentation::SetLayersPerPass(int layers)
{
  this->GetVDLSMapper()->SetLayersPerPass(layers);
}

void vtkVDLSVolumeRepresentation::SetImageSampleDistance(double distance)
{
  this->GetVDLSMapper()->SetImageSampleDistance(distance);
}

void vtkVDLSVolumeRepresentation::SetTraversalOrder(int order)
{
  this->GetVDLSMapper()->SetTraversalOrder(order);
}

void vtkVDLSVolumeRepresentation::SetPrecomputedGradients(int on)
{
  this->GetVDLSMapper()->SetPrecomputedGradients(on != 0);
}

void vtkVDLSVolumeRepresentation::SetCompactGradients(int on)
{
  this->GetVDLSMapper()->SetCompactGradients(on != 0);
}

void vtkVDLSVolumeRepresentation::SetMaximumExtraVolumeBytesPerVoxel(double bytes)
{
  this->GetVDLSMapper()->SetMaximumExtraVolumeBytesPerVoxel(bytes);
}

void vtkVDLSVolumeRepresentation::SetMaximumTextureSize(int texels)
{
  this->GetVDLSMapper()->SetMaximumTextureSize(texels);
}

void vtkVDLSVolumeRepresentation::SetMaximumVolumeTextureBytes(double bytes)
{
  this->GetVDLSMapper()->SetMaximumVolumeTextureBytes(bytes);
}

void vtkVDLSVolumeRepresentation::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "RequestedRenderMode: " << this->RequestedRenderMode << "\n";
  os << indent << "VDLSMapper: " << this->GetVDLSMapper() << "\n";
}
