# SPDX-License-Identifier: BSD-3-Clause
# vtkPHomoRegionFilter with plain VTK pipelines on 1 and 4 ranks: pvbatch --symmetric is the
# MPI-enabled Python at hand (every rank runs the script). Rank layouts that 2 ranks do not
# reach (splits along x and y, empty pieces, ghost arrays, every rank holding the whole
# extent) are covered here; the plugin's tests cover 2 ranks through ParaView.
find_program(VDLS_PVBATCH_EXECUTABLE NAMES pvbatch)
find_program(VDLS_MPIEXEC_EXECUTABLE NAMES mpiexec mpirun)
if (NOT VDLS_PVBATCH_EXECUTABLE OR NOT VDLS_MPIEXEC_EXECUTABLE)
  message(STATUS "VDLS: no pvbatch or mpiexec, the vtkPHomoRegionFilter MPI tests are not registered")
  return ()
endif ()
set(_vdls_oversubscribe)
execute_process(COMMAND "${VDLS_MPIEXEC_EXECUTABLE}" --version
  OUTPUT_VARIABLE _vdls_mpiexec_version ERROR_QUIET)
if (_vdls_mpiexec_version MATCHES "Open MPI|OpenRTE")
  set(_vdls_oversubscribe --oversubscribe)
endif ()
foreach (ranks IN ITEMS 1 4)
  set(name "VDLSFiltersParallel.TestPHomoRegionFilter-${ranks}")
  add_test(NAME "${name}"
    COMMAND "${VDLS_MPIEXEC_EXECUTABLE}" -n ${ranks} ${_vdls_oversubscribe}
      "${VDLS_PVBATCH_EXECUTABLE}" --mpi --symmetric
      "${CMAKE_CURRENT_SOURCE_DIR}/TestPHomoRegionFilter.py")
  set_tests_properties("${name}" PROPERTIES
    TIMEOUT 120
    PROCESSORS ${ranks}
    ENVIRONMENT
      "PYTHONPATH=${VDLS_PYTHONPATH};OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
endforeach ()
