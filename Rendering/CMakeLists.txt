# SPDX-License-Identifier: BSD-3-Clause
set(classes
  vtkVDLSTransferFunctionTable
  vtkVDLSVolumeMapper)

# GL helpers of the mapper: not wrapped, not installed.
set(private_classes
  vdlsFloatTexture
  vdlsUnhonouredSettings
  vtkVDLSBackgroundRegions
  vtkVDLSClassification
  vtkVDLSObjectFactory
  vtkVDLSPeelPass
  vtkVDLSPeelingFallback
  vtkVDLSGradientAtlasTexture
  vtkVDLSImageTarget
  vtkVDLSLayerPass
  vtkVDLSRaySetupPass
  vtkVDLSVolumeTexture)

# Pure geometry (GLM, no GL), unit-tested on its own.
set(nowrap_classes
  vdlsBrickMap
  vdlsGradientAtlas
  vdlsPreIntegration
  vdlsRayFrame
  vdlsReduction
  vdlsScreenQuadtree
  vdlsVolumeClip)

set(shader_files
  shaders/vdlsHullFS.glsl
  shaders/vdlsLayerPassFS.glsl
  shaders/vdlsPeelFS.glsl
  shaders/vdlsPeelRangeFS.glsl
  shaders/vdlsProxyVS.glsl
  shaders/vdlsRaySetupFS.glsl
  shaders/vdlsResolveFS.glsl)
set(shader_sources)
set(shader_headers)
foreach (shader IN LISTS shader_files)
  vtk_encode_string(
    INPUT         "${shader}"
    HEADER_OUTPUT header
    SOURCE_OUTPUT source)
  list(APPEND shader_sources "${source}")
  list(APPEND shader_headers "${header}")
endforeach ()

vtk_module_add_module(VDLS::Rendering
  CLASSES         ${classes}
  PRIVATE_CLASSES ${private_classes}
  NOWRAP_CLASSES  ${nowrap_classes}
  SOURCES         ${shader_sources}
  PRIVATE_HEADERS ${shader_headers})
vtk_module_link(VDLS::Rendering PRIVATE glm::glm)
