# SPDX-License-Identifier: BSD-3-Clause
# Where Debian's ParaView SDK is: ParaView 5.11 with its VTK 9.2 on Debian 12, ParaView 5.13
# with its VTK 9.3 on Debian 13. The one CMake file that knows which releases exist; the C++
# side of the differences is Rendering/vdlsVTKCompat.h. Included before find_package(VTK).
#
# Sets VTK_DIR and ParaView_DIR (cache) to the newest Debian ParaView SDK found, unless the
# user set them (another VTK: -DVTK_DIR=...). Debian's VTK is ParaView's own one: its
# stand-alone libvtk9-dev conflicts with paraview-dev.
set(_vdls_arch "${CMAKE_LIBRARY_ARCHITECTURE}")
if (NOT _vdls_arch)
  set(_vdls_arch "x86_64-linux-gnu")
endif ()
set(_vdls_paraview_root)
foreach (_vdls_version IN ITEMS 5.13 5.11)
  set(_vdls_candidate "/usr/lib/${_vdls_arch}/cmake/paraview-${_vdls_version}")
  if (EXISTS "${_vdls_candidate}/vtk/vtk-config.cmake")
    set(_vdls_paraview_root "${_vdls_candidate}")
    break ()
  endif ()
endforeach ()
if (_vdls_paraview_root)
  if (NOT DEFINED VTK_DIR)
    set(VTK_DIR "${_vdls_paraview_root}/vtk" CACHE PATH "VTK's CMake package directory")
  endif ()
  if (NOT DEFINED ParaView_DIR AND EXISTS "${_vdls_paraview_root}/ParaViewConfig.cmake")
    set(ParaView_DIR "${_vdls_paraview_root}" CACHE PATH "ParaView's CMake package directory")
  endif ()
endif ()
