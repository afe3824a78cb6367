# SPDX-License-Identifier: BSD-3-Clause
# Fails when any of the project's C++ sources differs from what clang-format makes of it.
file(GLOB_RECURSE sources
  "${SOURCE_DIR}/Filters/*.h" "${SOURCE_DIR}/Filters/*.cxx"
  "${SOURCE_DIR}/FiltersParallel/*.h" "${SOURCE_DIR}/FiltersParallel/*.cxx"
  "${SOURCE_DIR}/Rendering/*.h" "${SOURCE_DIR}/Rendering/*.cxx"
  "${SOURCE_DIR}/Plugin/*.h" "${SOURCE_DIR}/Plugin/*.cxx"
  "${SOURCE_DIR}/Testing/*.h" "${SOURCE_DIR}/Testing/*.cxx")
list(FILTER sources EXCLUDE REGEX "/build[^/]*/")
execute_process(
  COMMAND "${CLANG_FORMAT}" --style=file --dry-run --Werror ${sources}
  WORKING_DIRECTORY "${SOURCE_DIR}"
  RESULT_VARIABLE rc
  ERROR_VARIABLE err)
if (NOT rc EQUAL 0)
  message(FATAL_ERROR "clang-format found unformatted files (run scripts/format.sh):\n${err}")
endif ()
list(LENGTH sources n)
message(STATUS "clang-format: ${n} files clean")
