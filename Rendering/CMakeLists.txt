# SPDX-License-Identifier: BSD-3-Clause
set(classes
  vtkVDLSTransferFunctionTable
  vtkVDLSVolumeMapper)

# GL helpers of the mapper: not wrapped, not installed, not exported.
set(private_classes
  vdlsFloatTexture
  vdlsUnhonouredSettings
  vtkVDLSAccuracyTarget
  vtkVDLSBackgroundRegions
  vtkVDLSClassification
  vtkVDLSObjectFactory
  vtkVDLSPartitionedVolume
  vtkVDLSPeelPass
  vtkVDLSPeelingFallback
  vtkVDLSGradientAtlasTexture
  vtkVDLSImageTarget
  vtkVDLSLayerPass
  vtkVDLSRaySetupPass
  vtkVDLSVolumeTexture)

# Pure geometry (GLM, no GL): private like the GL helpers; its test compiles these sources
# itself (Testing/Cxx).
set(pure_classes
  vdlsBrickMap
  vdlsErrorModel
  vdlsGradientAtlas
  vdlsPartitions
  vdlsPreIntegration
  vdlsRayFrame
  vdlsReduction
  vdlsScreenQuadtree
  vdlsTimeSeries
  vdlsVolumeClip)

set(shader_files
  shaders/vdlsHullFS.glsl
  shaders/vdlsLayerPassFS.glsl
  shaders/vdlsPeelFS.glsl
  shaders/vdlsPeelRangeFS.glsl
  shaders/vdlsProxyVS.glsl
  shaders/vdlsRaySetupFS.glsl
  shaders/vdlsRayStep.glsl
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
  PRIVATE_CLASSES ${private_classes} ${pure_classes}
  SOURCES         ${shader_sources}
  PRIVATE_HEADERS ${shader_headers} vdlsVTKCompat.h)

# GLM as the pure geometry expects it (value-initialised vectors and matrices), for the
# library and for the tests that compile the pure sources.
add_library(vdls_glm INTERFACE)
target_link_libraries(vdls_glm INTERFACE glm::glm)
target_compile_definitions(vdls_glm INTERFACE GLM_FORCE_CTOR_INIT)
vtk_module_link(VDLS::Rendering PRIVATE vdls_glm)
