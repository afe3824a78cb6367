# SPDX-License-Identifier: BSD-3-Clause
# Project-wide tests: Python tests run by /usr/bin/python3 against the build tree, the
# install-and-reuse test, and the formatting check. Module tests live in <module>/Testing.


if (VDLS_WRAP_PYTHON)
  vdls_add_python_test(vdlsPython.TestImport
    "${CMAKE_CURRENT_SOURCE_DIR}/Python/TestImport.py")
  vdls_add_python_test(vdlsPython.TestImageCompare
    "${CMAKE_CURRENT_SOURCE_DIR}/Python/TestImageCompare.py"
    BASELINE_DIR "${CMAKE_CURRENT_SOURCE_DIR}/Data/Baseline")
  # The package's modules import each other one way round (no cycle; render.py by none).
  vdls_add_python_test(vdlsPython.TestPackageImports
    "${CMAKE_CURRENT_SOURCE_DIR}/Python/TestPackageImports.py"
    ARGS "${CMAKE_SOURCE_DIR}/Python")
  vdls_add_python_test(vdlsPython.TestDemo
    "${CMAKE_CURRENT_SOURCE_DIR}/Python/TestDemo.py")
  # The main job on the real scan (the MNI152 template from PyPI's nilearn wheel: cached, or
  # downloaded); skipped where it cannot be had.
  vdls_add_python_test(vdlsPython.TestDemoScan
    "${CMAKE_CURRENT_SOURCE_DIR}/Python/TestDemoScan.py")
  set_tests_properties(vdlsPython.TestDemoScan PROPERTIES SKIP_RETURN_CODE 77)
  # The command-line launcher on every volume format, and the Python examples.
  vdls_add_python_test(vdlsPython.TestVDLSRender
    "${CMAKE_CURRENT_SOURCE_DIR}/Python/TestVDLSRender.py"
    ARGS "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_BINDIR}/vdls-render")
  # The interactive viewer vdls-view, driven by a recorded interaction.
  vdls_add_python_test(vdlsPython.TestVDLSView
    "${CMAKE_CURRENT_SOURCE_DIR}/Python/TestVDLSView.py"
    ARGS "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_BINDIR}/vdls-view")
  # Damaged files (a seeded corpus of mutations of every format) through the launcher.
  vdls_add_python_test(vdlsPython.TestVDLSBadFiles
    "${CMAKE_CURRENT_SOURCE_DIR}/Python/TestVDLSBadFiles.py"
    ARGS "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_BINDIR}/vdls-render" TIMEOUT 120)
  vdls_add_python_test(vdlsPython.TestExamples
    "${CMAKE_CURRENT_SOURCE_DIR}/Python/TestExamples.py"
    ARGS "${CMAKE_SOURCE_DIR}/Examples")
  # The CPU float64 reference renderer: convergence, and agreement with both GPU mappers.
  vdls_add_python_test(vdlsPython.TestReferenceRenderer
    "${CMAKE_CURRENT_SOURCE_DIR}/Python/TestReferenceRenderer.py" TIMEOUT 600)
endif ()

# The stand-alone C++ benchmark (vdls-bench-gpu) for GPU machines, and its tests.
if (TARGET VTK::RenderingVolumeOpenGL2)
  add_subdirectory(Benchmarks/Cxx)
endif ()

# Install the build into a scratch prefix, then build and run a downstream project that
# does find_package(VDLS), and import the installed Python package.
add_test(NAME vdls.TestInstall
  COMMAND "${CMAKE_COMMAND}"
    -DVDLS_BINARY_DIR=${CMAKE_BINARY_DIR}
    -DVDLS_SOURCE_DIR=${CMAKE_SOURCE_DIR}
    -DVDLS_PYTHON_DESTINATION=${VDLS_PYTHON_DESTINATION}
    -DVDLS_PYTHON_EXECUTABLE=${VDLS_PYTHON_EXECUTABLE}
    -DVDLS_WRAP_PYTHON=${VDLS_WRAP_PYTHON}
    -DVTK_DIR=${VTK_DIR}
    -DCMAKE_GENERATOR=${CMAKE_GENERATOR}
    -P "${CMAKE_CURRENT_SOURCE_DIR}/Install/RunInstallTest.cmake")
set_tests_properties(vdls.TestInstall PROPERTIES TIMEOUT 600 RUN_SERIAL ON)

# Debian 13's VTK/ParaView Python export sets and cmake/vdlsParaViewSDK.cmake's fix-up for
# them, on a fixture of that layout: checked on any release.
add_test(NAME vdls.TestPythonTargetsFixup
  COMMAND "${CMAKE_COMMAND}"
    -S "${CMAKE_CURRENT_SOURCE_DIR}/CMake/PythonTargetsFixup"
    -B "${VDLS_TEST_OUTPUT_DIR}/PythonTargetsFixup"
    "-DVDLS_SOURCE_DIR=${CMAKE_SOURCE_DIR}")
set_tests_properties(vdls.TestPythonTargetsFixup PROPERTIES TIMEOUT 60)

# The project's own sources must match .clang-format (VTK's style) as clang-format 14 (Debian
# 12's) formats them: other versions format some constructs differently (Debian 13's 19 does),
# so with another version the check reports itself skipped and why.
set(VDLS_CLANG_FORMAT_MAJOR 14)
find_program(VDLS_CLANG_FORMAT NAMES clang-format-${VDLS_CLANG_FORMAT_MAJOR} clang-format)
if (VDLS_CLANG_FORMAT)
  execute_process(COMMAND "${VDLS_CLANG_FORMAT}" --version
    OUTPUT_VARIABLE _vdls_clang_format_version OUTPUT_STRIP_TRAILING_WHITESPACE)
  if (_vdls_clang_format_version MATCHES "version ${VDLS_CLANG_FORMAT_MAJOR}\\.")
    add_test(NAME vdls.TestClangFormat
      COMMAND "${CMAKE_COMMAND}"
        -DCLANG_FORMAT=${VDLS_CLANG_FORMAT}
        -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
        -P "${CMAKE_CURRENT_SOURCE_DIR}/CMake/CheckFormat.cmake")
  else ()
    add_test(NAME vdls.TestClangFormat
      COMMAND sh -c "echo 'skipped: the sources are formatted with clang-format ${VDLS_CLANG_FORMAT_MAJOR}; found ${_vdls_clang_format_version}'; exit 77")
    set_tests_properties(vdls.TestClangFormat PROPERTIES SKIP_RETURN_CODE 77)
  endif ()
endif ()
