# SPDX-License-Identifier: BSD-3-Clause
# vdls.TestPythonTargetsFixup: cmake/vdlsParaViewSDK.cmake against a copy of Debian 13's
# layout (a VTK export set naming vtkCommonCore.so, the module installed as
# vtkCommonCore.cpython-313-x86_64-linux-gnu.so), on any machine: loading the export set
# must not stop, and the target must name the installed file. Configured by the test; builds
# nothing.
cmake_minimum_required(VERSION 3.16)
project(VDLSPythonTargetsFixup NONE)

set(prefix "${CMAKE_CURRENT_BINARY_DIR}/usr")
file(REMOVE_RECURSE "${prefix}")
file(COPY "${CMAKE_CURRENT_SOURCE_DIR}/usr" DESTINATION "${CMAKE_CURRENT_BINARY_DIR}")
set(module "${prefix}/lib/python3/dist-packages/vtkmodules/vtkCommonCore.cpython-313-x86_64-linux-gnu.so")
get_filename_component(module_dir "${module}" DIRECTORY)
file(MAKE_DIRECTORY "${module_dir}")
file(TOUCH "${module}")

set(VTK_DIR "${prefix}/lib/x86_64-linux-gnu/cmake/paraview-5.13/vtk")
set(ParaView_DIR "${prefix}/no-paraview")
include("${VDLS_SOURCE_DIR}/cmake/vdlsParaViewSDK.cmake")
# What find_package(VTK) does with it.
include("${VTK_DIR}/VTKPython-targets.cmake")

get_target_property(location VTK::vtkCommonCorePython IMPORTED_LOCATION_DEBUG)
if (NOT location STREQUAL module)
  message(FATAL_ERROR "VTK::vtkCommonCorePython names ${location}, not ${module}")
endif ()
get_target_property(includes VTK::vtkpythonmodules INTERFACE_INCLUDE_DIRECTORIES)
if (NOT includes STREQUAL "${prefix}/include/paraview-5.13/vtkpythonmodules")
  message(FATAL_ERROR "VTK::vtkpythonmodules lost its include directory: ${includes}")
endif ()
message(STATUS "VDLS: the export set loads, naming ${location}")
