# SPDX-License-Identifier: BSD-3-Clause
# Where Debian's ParaView SDK is: ParaView 5.11 with its VTK 9.2 on Debian 12, ParaView 5.13
# with its VTK 9.3 on Debian 13. The one CMake file that knows which releases exist.
# Included before find_package(VTK), by the build and by the installed VDLSConfig.cmake.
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
  if (NOT DEFINED ParaView_DIR AND EXISTS "${_vdls_paraview_root}/paraview-config.cmake")
    set(ParaView_DIR "${_vdls_paraview_root}" CACHE PATH "ParaView's CMake package directory")
  endif ()
endif ()

# Debian 13's paraview-dev (5.13.2+dfsg-3) exports VTK's and ParaView's Python extension
# modules under their plain names (vtkmodules/vtkCommonCore.so) while python3-paraview
# installs them under their ABI-tagged names (vtkCommonCore.cpython-313-x86_64-linux-gnu.so),
# so find_package(VTK) stops with "The imported target ... references the file ... but this
# file does not exist". Debian 12's names match. Where every missing file has one
# ABI-tagged twin, this loads a copy of the export set that names the twins, before
# find_package: the export file itself then finds its targets defined and returns. Otherwise
# (a fixed Debian, another VTK) it does nothing.
function (_vdls_import_renamed_python_modules targets_file)
  get_filename_component(dir "${targets_file}" DIRECTORY)
  get_filename_component(name "${targets_file}" NAME_WE)
  string(REGEX REPLACE "/lib/.*$" "" prefix "${dir}")
  set(out "${CMAKE_BINARY_DIR}/CMakeFiles/vdls-python-targets/${name}")
  file(REMOVE_RECURSE "${out}")
  set(renamed OFF)
  file(GLOB configs "${dir}/${name}-*.cmake")
  foreach (config IN LISTS configs)
    file(READ "${config}" text)
    string(REGEX MATCHALL "\\\${_IMPORT_PREFIX}/[^\"]*\\.so\"" paths "${text}")
    list(REMOVE_DUPLICATES paths)
    foreach (path IN LISTS paths)
      string(REGEX REPLACE "^\\\${_IMPORT_PREFIX}(.*)\"$" "${prefix}\\1" file "${path}")
      if (NOT EXISTS "${file}")
        string(REGEX REPLACE "\\.so$" "" stem "${file}")
        file(GLOB twin "${stem}.cpython-*.so")
        list(LENGTH twin count)
        if (NOT count EQUAL 1)
          return () # not the rename this works around
        endif ()
        string(LENGTH "${prefix}" prefix_length)
        string(SUBSTRING "${twin}" ${prefix_length} -1 twin_relative)
        string(REPLACE "${path}" "\${_IMPORT_PREFIX}${twin_relative}\"" text "${text}")
        set(renamed ON)
      endif ()
    endforeach ()
    get_filename_component(config_name "${config}" NAME)
    file(WRITE "${out}/${config_name}" "${text}")
  endforeach ()
  if (NOT renamed)
    return ()
  endif ()
  message(STATUS "VDLS: ${name}.cmake names Python modules by names they are not installed "
    "under (Debian 13's paraview-dev): loading it with the installed names")
  file(READ "${targets_file}" main)
  string(REPLACE "\"\${CMAKE_CURRENT_LIST_FILE}\" PATH" "\"${targets_file}\" PATH" main "${main}")
  string(REPLACE "\"\${CMAKE_CURRENT_LIST_DIR}/${name}-*.cmake\""
    "\"${out}/${name}-*.cmake\"" main "${main}")
  file(WRITE "${out}/${name}.cmake" "${main}")
  include("${out}/${name}.cmake")
endfunction ()

foreach (_vdls_targets IN ITEMS "${VTK_DIR}/VTKPython-targets.cmake"
    "${ParaView_DIR}/ParaViewPython-targets.cmake"
    "${ParaView_DIR}/ParaViewPythonIncubator-targets.cmake")
  if (IS_ABSOLUTE "${_vdls_targets}" AND EXISTS "${_vdls_targets}")
    _vdls_import_renamed_python_modules("${_vdls_targets}")
  endif ()
endforeach ()
