# SPDX-License-Identifier: BSD-3-Clause
# Plugin tests: pvpython (one rank) and `mpiexec -n 2 pvbatch --mpi` (two ranks) load VDLS.so
# and check the "HomoRegions" filter against vdls.vtkHomoRegionFilter and the "VDLS Volume"
# representation against its baseline and against the serial picture. Each test runs under
# scripts/xvfb.sh (the current DISPLAY when it works, else a private Xvfb).

if (NOT VDLS_WRAP_PYTHON)
  return ()
endif ()

find_program(VDLS_PVPYTHON_EXECUTABLE NAMES pvpython)
find_program(VDLS_PVBATCH_EXECUTABLE NAMES pvbatch)
find_program(VDLS_MPIEXEC_EXECUTABLE NAMES mpiexec mpirun)
find_program(VDLS_BASH_EXECUTABLE NAMES bash)
if (NOT VDLS_PVPYTHON_EXECUTABLE OR NOT VDLS_BASH_EXECUTABLE)
  message(STATUS "VDLS: no pvpython or bash, the plugin tests are not registered")
  return ()
endif ()

set(_vdls_plugin_file "$<TARGET_FILE:VDLS>")
set(_vdls_plugin_py "${CMAKE_CURRENT_SOURCE_DIR}/Python")
set(_vdls_xvfb "${CMAKE_SOURCE_DIR}/scripts/xvfb.sh")
set(_vdls_plugin_out "${VDLS_TEST_OUTPUT_DIR}/Plugin")
set(_vdls_plugin_env
  "PYTHONPATH=${VDLS_PYTHONPATH}:${_vdls_plugin_py}"
  "VDLS_BASELINE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/Data/Baseline"
  "VDLS_TEST_OUTPUT_DIR=${_vdls_plugin_out}"
  # Open MPI refuses root without these (containers, CI).
  "OMPI_ALLOW_RUN_AS_ROOT=1"
  "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
file(MAKE_DIRECTORY "${_vdls_plugin_out}")

# Two ranks on a machine with fewer cores: Open MPI needs to be told.
set(_vdls_mpiexec_flags)
if (VDLS_MPIEXEC_EXECUTABLE)
  execute_process(COMMAND "${VDLS_MPIEXEC_EXECUTABLE}" --version
    OUTPUT_VARIABLE _vdls_mpiexec_version ERROR_QUIET)
  if (_vdls_mpiexec_version MATCHES "Open MPI|OpenRTE")
    list(APPEND _vdls_mpiexec_flags --oversubscribe)
  endif ()
endif ()

# vdls_add_plugin_test(<name> <ranks> <script> [args...]): ranks 1 runs pvpython, more runs
# mpiexec -n <ranks> pvbatch --mpi.
function (vdls_add_plugin_test name ranks script)
  if (ranks EQUAL 1)
    set(_command "${VDLS_PVPYTHON_EXECUTABLE}")
  elseif (VDLS_PVBATCH_EXECUTABLE AND VDLS_MPIEXEC_EXECUTABLE)
    set(_command "${VDLS_MPIEXEC_EXECUTABLE}" -n ${ranks} ${_vdls_mpiexec_flags}
      "${VDLS_PVBATCH_EXECUTABLE}" --mpi)
  else ()
    message(STATUS "VDLS: no pvbatch or mpiexec, ${name} is not registered")
    return ()
  endif ()
  add_test(NAME "${name}"
    COMMAND "${VDLS_BASH_EXECUTABLE}" "${_vdls_xvfb}" ${_command}
      "${_vdls_plugin_py}/${script}" "${_vdls_plugin_file}" ${ARGN})
  set_tests_properties("${name}" PROPERTIES
    TIMEOUT 120
    PROCESSORS ${ranks}
    ENVIRONMENT "${_vdls_plugin_env}")
endfunction ()

vdls_add_plugin_test(VDLSPlugin.HomoRegions 1 TestPluginHomoRegions.py
  "${_vdls_plugin_out}/HomoRegions")
vdls_add_plugin_test(VDLSPlugin.HomoRegionsMPI 2 TestPluginHomoRegions.py
  "${_vdls_plugin_out}/HomoRegionsMPI")

vdls_add_plugin_test(VDLSPlugin.VolumeRepresentation 1 TestVDLSVolumeRepresentation.py)
vdls_add_plugin_test(VDLSPlugin.VolumeRepresentationMPI 2 TestVDLSVolumeRepresentation.py
  --serial "${_vdls_plugin_out}/TestVDLSVolumeRepresentation.serial.png")
if (TEST VDLSPlugin.VolumeRepresentationMPI)
  # The parallel picture is compared with the serial test's.
  set_tests_properties(VDLSPlugin.VolumeRepresentation PROPERTIES
    FIXTURES_SETUP VDLSPluginSerialPicture)
  set_tests_properties(VDLSPlugin.VolumeRepresentationMPI PROPERTIES
    FIXTURES_REQUIRED VDLSPluginSerialPicture)
endif ()

vdls_add_plugin_test(VDLSPlugin.ParaViewDropIn 1 TestVDLSParaViewDropIn.py)
vdls_add_plugin_test(VDLSPlugin.Vectors 1 TestVDLSParaViewVectors.py)

# ParaView's "Volume Rendering" group shown for "VDLS Volume" (the panel's decorators,
# evaluated on the proxies) and its settings reaching vtkVDLSVolumeMapper.
vdls_add_plugin_test(VDLSPlugin.VolumeRenderingGroup 1 TestVDLSVolumeRenderingGroup.py)
