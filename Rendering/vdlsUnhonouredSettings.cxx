// SPDX-License-Identifier: BSD-3-Clause
#include "vdlsUnhonouredSettings.h"

#include "vtkGPUVolumeRayCastMapper.h"
#include "vtkImageData.h"
#include "vtkPlaneCollection.h"
#include "vtkRenderer.h"
#include "vtkShaderProperty.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

namespace vdls
{

std::vector<UnhonouredSetting> FindUnhonouredSettings(
  vtkGPUVolumeRayCastMapper* mapper, vtkRenderer* ren, vtkVolume* vol)
{
  std::vector<UnhonouredSetting> out;
  vtkVolumeProperty* prop = vol->GetProperty();
  if (mapper->GetUseDepthPass())
  {
    out.push_back({ "UseDepthPass",
      "UseDepthPass is not supported: the volume is drawn without the depth pass (its depth "
      "pass contour values are not used)." });
  }
  if (prop->GetShade(0) &&
    (mapper->GetGlobalIlluminationReach() != 0.0f ||
      mapper->GetVolumetricScatteringBlending() != 0.0f || prop->GetScatteringAnisotropy() != 0.0f))
  {
    out.push_back({ "GlobalIllumination",
      "GlobalIlluminationReach/VolumetricScatteringBlending/ScatteringAnisotropy are not "
      "supported: the volume is shaded by local gradients only." });
  }
  if (mapper->GetComputeNormalFromOpacity())
  {
    out.push_back({ "ComputeNormalFromOpacity",
      "ComputeNormalFromOpacity is not supported: normals are the gradients of the scalars." });
  }
  if (prop->GetUseClippedVoxelIntensity() && mapper->GetClippingPlanes() &&
    mapper->GetClippingPlanes()->GetNumberOfItems() > 0)
  {
    out.push_back({ "UseClippedVoxelIntensity",
      "UseClippedVoxelIntensity is not supported: gradients next to clipping planes use the "
      "voxels' own values." });
  }
  vtkShaderProperty* shaders = vol->GetShaderProperty();
  if (shaders &&
    (shaders->HasVertexShaderCode() || shaders->HasFragmentShaderCode() ||
      shaders->HasGeometryShaderCode() || shaders->GetNumberOfShaderReplacements() > 0))
  {
    out.push_back({ "ShaderProperty",
      "Shader code and shader replacements (vtkVolume::GetShaderProperty) are not supported: "
      "they edit VTK's volume shader, which VDLS does not use; the volume is drawn without "
      "them." });
  }
  vtkImageData* input = vtkImageData::SafeDownCast(mapper->GetInput());
  if (input && (input->HasAnyBlankCells() || input->HasAnyBlankPoints()))
  {
    out.push_back({ "Blanking",
      "Blanking (hidden points or cells in the vtkGhostType arrays, vtkUniformGrid blanking) "
      "is not supported: hidden points and cells are drawn." });
  }
  return out;
}
}
