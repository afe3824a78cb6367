# SPDX-License-Identifier: BSD-3-Clause
vtk_add_test_cxx(VDLSRenderingCxxTests tests
  TestVTKVolumeBaseline.cxx
  TestVDLSTransferFunctionTable.cxx,NO_VALID
  TestVDLSPureAlgorithms.cxx,NO_VALID
  TestVDLSPreIntegration.cxx,NO_VALID
  TestVDLSVTKCompat.cxx,NO_VALID)
vtk_test_cxx_executable(VDLSRenderingCxxTests tests
  RENDERING_FACTORY)
# The pure geometry is private to the library (hidden symbols): its test builds it from
# its own sources.
set(_vdls_pure_sources)
foreach (_vdls_pure IN ITEMS vdlsBrickMap vdlsErrorModel vdlsGradientAtlas vdlsRayFrame vdlsReduction
    vdlsScreenQuadtree vdlsVolumeClip vdlsPreIntegration vdlsTimeSeries vdlsPartitions)
  list(APPEND _vdls_pure_sources "${CMAKE_CURRENT_SOURCE_DIR}/../../${_vdls_pure}.cxx")
endforeach ()
target_sources(VDLSRenderingCxxTests PRIVATE ${_vdls_pure_sources})
target_link_libraries(VDLSRenderingCxxTests PRIVATE vdls_glm)

# TestVDLSOSMesa: the VDLS mapper rendered in an OSMesa context with no X server must match
# the same scene rendered under X. VTK 9.2 loads GL through GLEW's GLX build, so the OSMesa
# run preloads a shim that answers glXGetProcAddress(ARB) from OSMesa and lets glewInit pass
# without a GLX display, and libOSMesa itself (see vdlsOSMesaShim.c, TestVDLSOSMesa.cxx).
# The executable links no GL library; the shim links OSMesa.
find_path(VDLS_OSMESA_INCLUDE_DIR NAMES GL/osmesa.h)
find_library(VDLS_OSMESA_LIBRARY NAMES OSMesa)
if (VDLS_OSMESA_INCLUDE_DIR AND VDLS_OSMESA_LIBRARY)
  add_library(vdlsOSMesaShim MODULE vdlsOSMesaShim.c)
  target_include_directories(vdlsOSMesaShim PRIVATE "${VDLS_OSMESA_INCLUDE_DIR}")
  target_link_libraries(vdlsOSMesaShim PRIVATE "${VDLS_OSMESA_LIBRARY}" ${CMAKE_DL_LIBS})
  set_target_properties(vdlsOSMesaShim PROPERTIES C_VISIBILITY_PRESET hidden)

  add_executable(TestVDLSOSMesa TestVDLSOSMesa.cxx)
  target_include_directories(TestVDLSOSMesa PRIVATE "${VDLS_OSMESA_INCLUDE_DIR}")
  target_link_libraries(TestVDLSOSMesa PRIVATE
    VDLS::Rendering VTK::CommonCore VTK::CommonDataModel VTK::IOImage VTK::RenderingCore
    VTK::RenderingOpenGL2 VTK::RenderingVolume VTK::RenderingVolumeOpenGL2 ${CMAKE_DL_LIBS})
  vtk_module_autoinit(TARGETS TestVDLSOSMesa
    MODULES VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2)
  add_dependencies(TestVDLSOSMesa vdlsOSMesaShim)

  get_filename_component(_vdls_osmesa_library "${VDLS_OSMESA_LIBRARY}" REALPATH)
  add_test(NAME VDLSRendering-TestVDLSOSMesa
    COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/TestVDLSOSMesa.sh"
      "$<TARGET_FILE:TestVDLSOSMesa>" "$<TARGET_FILE:vdlsOSMesaShim>"
      "${_vdls_osmesa_library}" "${VDLS_SOURCE_DIR}/scripts/xvfb.sh"
      "${VDLS_TEST_OUTPUT_DIR}" 0.5)
  set_tests_properties(VDLSRendering-TestVDLSOSMesa PROPERTIES TIMEOUT 120)
else ()
  message(STATUS "VDLS: OSMesa not found; VDLSRendering-TestVDLSOSMesa will be skipped")
  add_test(NAME VDLSRendering-TestVDLSOSMesa
    COMMAND sh -c "echo 'OSMesa (GL/osmesa.h, libOSMesa) not found at configure time'; exit 77")
  set_tests_properties(VDLSRendering-TestVDLSOSMesa PROPERTIES SKIP_RETURN_CODE 77)
endif ()
