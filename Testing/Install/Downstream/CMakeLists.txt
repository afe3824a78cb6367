# SPDX-License-Identifier: BSD-3-Clause
# A tiny application that uses an installed VDLS, as a user's project would.
cmake_minimum_required(VERSION 3.16)
project(VDLSDownstream LANGUAGES C CXX)
find_package(VDLS REQUIRED)
add_executable(vdls_downstream main.cxx)
target_link_libraries(vdls_downstream PRIVATE VDLS::Filters VDLS::Rendering)
vtk_module_autoinit(TARGETS vdls_downstream MODULES VDLS::Filters VDLS::Rendering)
