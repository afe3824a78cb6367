# SPDX-License-Identifier: BSD-3-Clause
# Fixture: Debian 13's per-configuration file, naming the module by its plain name.
set(CMAKE_IMPORT_FILE_VERSION 1)
set_property(TARGET VTK::vtkCommonCorePython APPEND PROPERTY IMPORTED_CONFIGURATIONS DEBUG)
set_target_properties(VTK::vtkCommonCorePython PROPERTIES
  IMPORTED_COMMON_LANGUAGE_RUNTIME_DEBUG ""
  IMPORTED_LOCATION_DEBUG "${_IMPORT_PREFIX}/lib/python3/dist-packages/vtkmodules/vtkCommonCore.so"
  IMPORTED_NO_SONAME_DEBUG "TRUE"
  )
list(APPEND _cmake_import_check_targets VTK::vtkCommonCorePython )
list(APPEND _cmake_import_check_files_for_VTK::vtkCommonCorePython "${_IMPORT_PREFIX}/lib/python3/dist-packages/vtkmodules/vtkCommonCore.so" )
set(CMAKE_IMPORT_FILE_VERSION)
