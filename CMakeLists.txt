# SPDX-License-Identifier: BSD-3-Clause
cmake_minimum_required(VERSION 3.16)
project(VDLS VERSION 0.1.0 LANGUAGES C CXX)

# VDLS: View Dependent Layer Sampling volume ray casting for VTK and ParaView.
# The modules build against any VTK found by find_package(VTK); by default the VTK that
# ships inside Debian's ParaView 5.11 SDK.

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if (NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif ()

include(GNUInstallDirs)
include(CTest)

set(_vdls_paraview_root "/usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/paraview-5.11")
if (NOT CMAKE_LIBRARY_ARCHITECTURE)
  set(_vdls_paraview_root "/usr/lib/x86_64-linux-gnu/cmake/paraview-5.11")
endif ()
if (NOT DEFINED VTK_DIR AND EXISTS "${_vdls_paraview_root}/vtk/vtk-config.cmake")
  set(VTK_DIR "${_vdls_paraview_root}/vtk" CACHE PATH "VTK's CMake package directory")
endif ()
if (NOT DEFINED ParaView_DIR AND EXISTS "${_vdls_paraview_root}/ParaViewConfig.cmake")
  set(ParaView_DIR "${_vdls_paraview_root}" CACHE PATH "ParaView's CMake package directory")
endif ()

# The modules' test dependencies must be found here too, or module generation fails.
set(vdls_vtk_components
  CommonCore CommonDataModel CommonExecutionModel CommonMath CommonTransforms
  FiltersCore FiltersSources FiltersGeneral ImagingCore
  IOImage IOLegacy IOXML
  ParallelCore RenderingCore RenderingOpenGL2 RenderingVolume RenderingVolumeOpenGL2
  InteractionStyle TestingCore TestingRendering
  WrappingPythonCore mpi)
find_package(VTK 9.1 REQUIRED COMPONENTS ${vdls_vtk_components} OPTIONAL_COMPONENTS Python)
find_package(glm REQUIRED)
message(STATUS "VDLS: VTK ${VTK_VERSION} from ${VTK_DIR}")

set(_vdls_has_paraview OFF)
find_package(ParaView QUIET COMPONENTS RemotingCore RemotingServerManager RemotingViews)
if (ParaView_FOUND)
  set(_vdls_has_paraview ON)
endif ()
option(VDLS_BUILD_PLUGIN "Build the ParaView plugin" ${_vdls_has_paraview})
option(VDLS_WRAP_PYTHON "Build the Python package vdls" ON)

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_BINDIR}")
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
# Installed binaries find the installed libraries (and VTK's) without LD_LIBRARY_PATH.
set(CMAKE_INSTALL_RPATH "${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR}")
set(CMAKE_INSTALL_RPATH_USE_LINK_PATH ON)

set(vdls_cmake_destination "${CMAKE_INSTALL_LIBDIR}/cmake/vdls")
# Debian's /usr/bin/python3 searches <prefix>/lib/python3/dist-packages for /usr and /usr/local.
set(VDLS_PYTHON_DESTINATION "${CMAKE_INSTALL_LIBDIR}/python3/dist-packages"
  CACHE STRING "Where the Python package vdls goes, relative to the prefix")
if (CMAKE_INSTALL_LIBDIR MATCHES "^lib/")
  set(VDLS_PYTHON_DESTINATION "lib/python3/dist-packages" CACHE STRING "" FORCE)
endif ()

set(BUILD_SHARED_LIBS ON)
include("${CMAKE_CURRENT_SOURCE_DIR}/cmake/vdlsTesting.cmake")

vtk_module_find_modules(vdls_module_files "${CMAKE_CURRENT_SOURCE_DIR}/Filters"
  "${CMAKE_CURRENT_SOURCE_DIR}/FiltersParallel" "${CMAKE_CURRENT_SOURCE_DIR}/Rendering")
vtk_module_scan(
  MODULE_FILES        ${vdls_module_files}
  REQUEST_MODULES     VDLS::Filters VDLS::FiltersParallel VDLS::Rendering
  PROVIDES_MODULES    vdls_modules
  ENABLE_TESTS        "${BUILD_TESTING}")

vtk_module_build(
  MODULES             ${vdls_modules}
  INSTALL_EXPORT      VDLS
  PACKAGE             VDLS
  CMAKE_DESTINATION   "${vdls_cmake_destination}"
  HEADERS_DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/vdls"
  VERSION             "${PROJECT_VERSION}"
  SOVERSION           "1"
  TEST_DIRECTORY_NAME "Testing")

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
    LIBRARY_SUBDIRECTORY  "paraview-5.11/plugins"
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
install(FILES
  "${CMAKE_BINARY_DIR}/${vdls_cmake_destination}/VDLSConfig.cmake"
  "${CMAKE_BINARY_DIR}/${vdls_cmake_destination}/VDLSConfigVersion.cmake"
  DESTINATION "${vdls_cmake_destination}")
vtk_module_export_find_packages(
  CMAKE_DESTINATION "${vdls_cmake_destination}"
  FILE_NAME         "VDLS-vtk-module-find-packages.cmake"
  MODULES           ${vdls_modules})
