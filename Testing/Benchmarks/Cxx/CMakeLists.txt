# SPDX-License-Identifier: BSD-3-Clause
# vdls-bench-gpu: the mapper benchmark's scenes in one C++ executable (no Python, no
# ParaView at run time), VDLS beside VTK's OpenGL GPU mapper; scripts/pack-gpu-bench.sh packs
# it with its libraries and Xvfb for a machine with a GPU. Built in the build tree only.
add_executable(vdls-bench-gpu
  VDLSBenchGPU.cxx
  vdlsBenchScenes.cxx
  vdlsNumpyRandom.cxx)
target_link_libraries(vdls-bench-gpu PRIVATE
  VDLS::Rendering VTK::CommonCore VTK::CommonDataModel VTK::RenderingCore
  VTK::RenderingOpenGL2 VTK::RenderingVolume VTK::RenderingVolumeOpenGL2)
vtk_module_autoinit(TARGETS vdls-bench-gpu
  MODULES VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2)

# Preloaded into the packed Xvfb: points the server's XkbBinDirectory at the packed xkbcomp.
add_library(vdlsXvfbShim MODULE vdlsXvfbShim.c)
set_target_properties(vdlsXvfbShim PROPERTIES C_VISIBILITY_PRESET hidden)
add_dependencies(vdls-bench-gpu vdlsXvfbShim)

# A short run under the suite's Xvfb (or a private one): the table is printed, both mappers
# draw, and every PSNR between them is above a floor.
add_test(NAME vdls.TestVDLSBenchGPU
  COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/TestVDLSBenchGPU.sh"
    "$<TARGET_FILE:vdls-bench-gpu>" "${CMAKE_SOURCE_DIR}/scripts/xvfb.sh")
set_tests_properties(vdls.TestVDLSBenchGPU PROPERTIES TIMEOUT 120)

# The generated volumes against vdls.phantoms and BenchMappers.py's (numpy) arrays.
if (VDLS_WRAP_PYTHON)
  vdls_add_python_test(vdlsPython.TestVDLSBenchGPUScenes
    "${CMAKE_CURRENT_SOURCE_DIR}/TestVDLSBenchGPUScenes.py"
    ARGS "$<TARGET_FILE:vdls-bench-gpu>" "${VDLS_TEST_OUTPUT_DIR}/BenchGPUScenes"
      "${CMAKE_SOURCE_DIR}/Testing/Benchmarks" TIMEOUT 120)
endif ()
