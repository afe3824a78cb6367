# SPDX-License-Identifier: BSD-3-Clause
# Test helpers shared by the modules' Testing folders and Testing/.

find_program(VDLS_PYTHON_EXECUTABLE NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if (NOT VDLS_PYTHON_EXECUTABLE)
  find_program(VDLS_PYTHON_EXECUTABLE NAMES python3)
endif ()
set(VDLS_PYTHONPATH
  "${CMAKE_BINARY_DIR}/${VDLS_PYTHON_DESTINATION}:${CMAKE_SOURCE_DIR}/Testing/Python")
set(VDLS_TEST_OUTPUT_DIR "${CMAKE_BINARY_DIR}/Testing/Temporary")
file(MAKE_DIRECTORY "${VDLS_TEST_OUTPUT_DIR}")

# vdls_add_python_test(<name> <script> [BASELINE_DIR <dir>] [ARGS ...])
# Runs <script> with the build tree's vdls on PYTHONPATH. The script finds its baselines in
# BASELINE_DIR and writes failed images to VDLS_TEST_OUTPUT_DIR.
function (vdls_add_python_test name script)
  cmake_parse_arguments(PARSE_ARGV 2 arg "" "BASELINE_DIR;TIMEOUT" "ARGS")
  if (NOT arg_BASELINE_DIR)
    set(arg_BASELINE_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../Data/Baseline")
  endif ()
  if (NOT arg_TIMEOUT)
    set(arg_TIMEOUT 300)
  endif ()
  add_test(NAME "${name}"
    COMMAND "${VDLS_PYTHON_EXECUTABLE}" "${script}" ${arg_ARGS})
  set_tests_properties("${name}" PROPERTIES
    TIMEOUT "${arg_TIMEOUT}"
    ENVIRONMENT
      "PYTHONPATH=${VDLS_PYTHONPATH};VDLS_BASELINE_DIR=${arg_BASELINE_DIR};VDLS_TEST_OUTPUT_DIR=${VDLS_TEST_OUTPUT_DIR}")
endfunction ()
