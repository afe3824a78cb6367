# SPDX-License-Identifier: BSD-3-Clause
# Installs the build tree into a scratch prefix, then configures, builds and runs a
# downstream project against it, and imports the installed Python package.
set(prefix "${VDLS_BINARY_DIR}/Testing/Temporary/install-prefix")
set(downstream "${VDLS_BINARY_DIR}/Testing/Temporary/downstream-build")
file(REMOVE_RECURSE "${prefix}" "${downstream}")

function (run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if (NOT rc EQUAL 0)
    message(FATAL_ERROR "Failed (${rc}): ${ARGN}\n${out}")
  endif ()
  set(run_output "${out}" PARENT_SCOPE)
endfunction ()

run("${CMAKE_COMMAND}" --install "${VDLS_BINARY_DIR}" --prefix "${prefix}")
if (NOT EXISTS "${prefix}/lib/cmake/vdls/VDLSConfig.cmake")
  message(FATAL_ERROR "No VDLSConfig.cmake installed under ${prefix}")
endif ()
run("${CMAKE_COMMAND}" -S "${VDLS_SOURCE_DIR}/Testing/Install/Downstream" -B "${downstream}"
  -G "${CMAKE_GENERATOR}" "-DVDLS_DIR=${prefix}/lib/cmake/vdls" "-DVTK_DIR=${VTK_DIR}")
run("${CMAKE_COMMAND}" --build "${downstream}")
run("${downstream}/vdls_downstream")
message(STATUS "downstream: ${run_output}")
if (NOT run_output MATCHES "regions=[1-9]")
  message(FATAL_ERROR "Downstream program printed no regions: ${run_output}")
endif ()

if (VDLS_WRAP_PYTHON)
  set(ENV{PYTHONPATH} "${prefix}/${VDLS_PYTHON_DESTINATION}")
  run("${VDLS_PYTHON_EXECUTABLE}" -c
    "import vtk, vdls, os; assert vdls.__file__.startswith(os.environ['PYTHONPATH']), vdls.__file__; f = vdls.vtkHomoRegionFilter(); print('python ok', vdls.__version__)")
  message(STATUS "installed python: ${run_output}")
endif ()
