# SPDX-License-Identifier: BSD-3-Clause
cmake_minimum_required(VERSION 3.16)
project(VDLS VERSION 0.1.0 LANGUAGES C CXX)

# VDLS: View Dependent Layer Sampling volume ray casting for VTK and ParaView.
# The modules build against any VTK found by find_package(VTK); by default the VTK that
# ships inside Debian's ParaView SDK (5.11 on Debian 12, 5.13 on Debian 13).

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if (NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif ()

include(GNUInstallDirs)
include(CTest)

include("${CMAKE_CURRENT_SOURCE_DIR}/cmake/vdlsParaViewSDK.cmake")

option(VDLS_WRAP_PYTHON "Build the Python package vdls" ON)
option(VDLS_ENABLE_MPI
  "Build VDLS::FiltersParallel (vtkPHomoRegionFilter, needs VTK::ParallelCore and VTK::mpi)" ON)

# What the libraries need; the rest is asked for only when something uses it: MPI for
# FiltersParallel, the test-only components for the module tests (vtk_module_scan needs
# every TEST_DEPENDS module found, or the tests off).
set(vdls_vtk_components
  CommonCore CommonDataModel CommonExecutionModel CommonMath
  RenderingCore RenderingOpenGL2 RenderingVolume)
set(vdls_vtk_build_components)
set(vdls_vtk_optional_components)
if (VDLS_WRAP_PYTHON)
  list(APPEND vdls_vtk_build_components WrappingPythonCore)
  list(APPEND vdls_vtk_optional_components Python)
endif ()
if (VDLS_ENABLE_MPI)
  list(APPEND vdls_vtk_optional_components ParallelCore mpi)
endif ()
set(vdls_vtk_test_components
  CommonTransforms FiltersCore FiltersSources ImagingCore IOImage InteractionStyle
  RenderingVolumeOpenGL2 TestingCore TestingRendering)
if (BUILD_TESTING)
  list(APPEND vdls_vtk_optional_components ${vdls_vtk_test_components})
endif ()
find_package(VTK 9.1 REQUIRED COMPONENTS ${vdls_vtk_components} ${vdls_vtk_build_components}
  OPTIONAL_COMPONENTS ${vdls_vtk_optional_components})
find_package(glm REQUIRED)
message(STATUS "VDLS: VTK ${VTK_VERSION} from ${VTK_DIR}")

set(vdls_modules_requested VDLS::Filters VDLS::Rendering)
set(vdls_module_dirs Filters Rendering)
set(VDLS_HAVE_FILTERS_PARALLEL OFF)
if (NOT VDLS_ENABLE_MPI)
  message(STATUS "VDLS: VDLS_ENABLE_MPI is OFF: VDLS::FiltersParallel is not built")
elseif (NOT TARGET VTK::ParallelCore OR NOT TARGET VTK::mpi)
  message(STATUS "VDLS: this VTK has no VTK::ParallelCore or VTK::mpi (MPI not found?): "
    "VDLS::FiltersParallel is not built")
else ()
  set(VDLS_HAVE_FILTERS_PARALLEL ON)
  list(APPEND vdls_modules_requested VDLS::FiltersParallel)
  list(APPEND vdls_module_dirs FiltersParallel)
  # The installed package config (cmake/VDLSConfig.cmake.in) asks for vdls_vtk_components:
  # what the installed libraries link.
  list(APPEND vdls_vtk_components ParallelCore)
endif ()

set(vdls_module_tests "${BUILD_TESTING}")
if (BUILD_TESTING)
  set(_vdls_missing)
  foreach (_vdls_component IN LISTS vdls_vtk_test_components)
    if (NOT TARGET "VTK::${_vdls_component}")
      list(APPEND _vdls_missing "${_vdls_component}")
    endif ()
  endforeach ()
  if (_vdls_missing)
    message(WARNING "VDLS: VTK lacks ${_vdls_missing}: the modules' tests are not built")
    set(vdls_module_tests OFF)
  endif ()
endif ()

set(_vdls_has_paraview OFF)
find_package(ParaView QUIET COMPONENTS RemotingCore RemotingServerManager RemotingViews)
if (ParaView_FOUND AND VDLS_HAVE_FILTERS_PARALLEL)
  set(_vdls_has_paraview ON)
endif ()
option(VDLS_BUILD_PLUGIN "Build the ParaView plugin (needs VDLS::FiltersParallel)"
  ${_vdls_has_paraview})
if (VDLS_BUILD_PLUGIN AND NOT VDLS_HAVE_FILTERS_PARALLEL)
  message(FATAL_ERROR "VDLS: the ParaView plugin's filter is vtkPHomoRegionFilter: "
    "VDLS_BUILD_PLUGIN needs VDLS::FiltersParallel (see above), or set it OFF")
endif ()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_BINDIR}")
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
# Installed binaries find the installed libraries (and VTK's) without LD_LIBRARY_PATH.
set(CMAKE_INSTALL_RPATH "${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR}")
set(CMAKE_INSTALL_RPATH_USE_LINK_PATH ON)

set(vdls_cmake_destination "${CMAKE_INSTALL_LIBDIR}/cmake/vdls")
# Debian's layout (the same on Debian 12 and 13): the build tree's and /usr's
# lib/python3/dist-packages, whatever the multiarch libdir. Only a default: a value the user
# gives (-DVDLS_PYTHON_DESTINATION=lib/python3.11/dist-packages for /usr/local) is kept.
set(_vdls_python_destination "${CMAKE_INSTALL_LIBDIR}/python3/dist-packages")
if (CMAKE_INSTALL_LIBDIR MATCHES "^lib/")
  set(_vdls_python_destination "lib/python3/dist-packages")
endif ()
set(VDLS_PYTHON_DESTINATION "${_vdls_python_destination}"
  CACHE STRING "Where the Python package vdls goes, relative to the prefix")

set(BUILD_SHARED_LIBS ON)
include("${CMAKE_CURRENT_SOURCE_DIR}/cmake/vdlsTesting.cmake")

list(TRANSFORM vdls_module_dirs PREPEND "${CMAKE_CURRENT_SOURCE_DIR}/")
vtk_module_find_modules(vdls_module_files ${vdls_module_dirs})
vtk_module_scan(
  MODULE_FILES        ${vdls_module_files}
  REQUEST_MODULES     ${vdls_modules_requested}
  PROVIDES_MODULES    vdls_modules
  ENABLE_TESTS        "${vdls_module_tests}")

vtk_module_build(
  MODULES             ${vdls_modules}
  INSTALL_EXPORT      VDLS
  PACKAGE             VDLS
  CMAKE_DESTINATION   "${vdls_cmake_destination}"
  HEADERS_DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/vdls"
  VERSION             "${PROJECT_VERSION}"
  SOVERSION           "1"
  TEST_DIRECTORY_NAME "Testing")
# The libraries export their public classes only (the headers' VDLS*_EXPORT macros); the
# shader strings, the GL helpers and the pure geometry stay inside.
foreach (_vdls_module IN LISTS vdls_modules)
  vtk_module_set_properties("${_vdls_module}"
    CXX_VISIBILITY_PRESET    hidden
    VISIBILITY_INLINES_HIDDEN ON)
endforeach ()

if (VDLS_WRAP_PYTHON)
  vtk_module_wrap_python(
    MODULES             ${vdls_modules}
    PYTHON_PACKAGE      vdls
    MODULE_DESTINATION  "${VDLS_PYTHON_DESTINATION}"
    CMAKE_DESTINATION   "${vdls_cmake_destination}"
    LIBRARY_DESTINATION "${CMAKE_INSTALL_LIBDIR}"
    INSTALL_HEADERS     OFF
    INSTALL_EXPORT      VDLSPython
    TARGET              VDLS::Python
    BUILD_STATIC        OFF)
  add_subdirectory(Python)
endif ()

add_subdirectory(Testing)

if (VDLS_BUILD_PLUGIN)
  paraview_plugin_scan(
    PLUGIN_FILES      "${CMAKE_CURRENT_SOURCE_DIR}/Plugin/paraview.plugin"
    PROVIDES_PLUGINS  vdls_plugins
    ENABLE_BY_DEFAULT ON)
  paraview_plugin_build(
    PLUGINS               ${vdls_plugins}
    RUNTIME_DESTINATION   "${CMAKE_INSTALL_BINDIR}"
    LIBRARY_DESTINATION   "${CMAKE_INSTALL_LIBDIR}"
    LIBRARY_SUBDIRECTORY  "paraview-${ParaView_VERSION_MAJOR}.${ParaView_VERSION_MINOR}/plugins"
    TARGET                vdls_plugin_targets)
endif ()

# A package config so downstream projects can find_package(VDLS) and link VDLS::Filters,
# VDLS::Rendering.
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/VDLSConfig.cmake.in
  "${CMAKE_BINARY_DIR}/${vdls_cmake_destination}/VDLSConfig.cmake"
  INSTALL_DESTINATION "${vdls_cmake_destination}")
write_basic_package_version_file(
  "${CMAKE_BINARY_DIR}/${vdls_cmake_destination}/VDLSConfigVersion.cmake"
  VERSION "${PROJECT_VERSION}" COMPATIBILITY SameMajorVersion)
configure_file(cmake/vdlsParaViewSDK.cmake
  "${CMAKE_BINARY_DIR}/${vdls_cmake_destination}/vdlsParaViewSDK.cmake" COPYONLY)
install(FILES
  "${CMAKE_BINARY_DIR}/${vdls_cmake_destination}/vdlsParaViewSDK.cmake"
  "${CMAKE_BINARY_DIR}/${vdls_cmake_destination}/VDLSConfig.cmake"
  "${CMAKE_BINARY_DIR}/${vdls_cmake_destination}/VDLSConfigVersion.cmake"
  DESTINATION "${vdls_cmake_destination}")
vtk_module_export_find_packages(
  CMAKE_DESTINATION "${vdls_cmake_destination}"
  FILE_NAME         "VDLS-vtk-module-find-packages.cmake"
  MODULES           ${vdls_modules})
