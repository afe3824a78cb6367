# SPDX-License-Identifier: BSD-3-Clause
# VDLS.so: the filter "HomoRegions" (vtkPHomoRegionFilter, correct under MPI) and the image
# representation type "VDLS Volume" (vtkVDLSVolumeRepresentation, built here into the plugin).
paraview_add_plugin(VDLS
  REQUIRED_ON_CLIENT
  REQUIRED_ON_SERVER
  VERSION             "${PROJECT_VERSION}"
  MODULES             VDLS::Filters VDLS::FiltersParallel VDLS::Rendering
                      VDLS::VolumeRepresentation
  MODULE_FILES        "${CMAKE_CURRENT_SOURCE_DIR}/Representation/vtk.module"
  # The top-level modules are the package "VDLS" already; the plugin's own module is not
  # part of it.
  MODULE_ARGS         PACKAGE VDLSPlugin
  SERVER_MANAGER_XML  VDLS.xml
  XML_DOCUMENTATION   OFF)

if (BUILD_TESTING)
  add_subdirectory(Testing)
endif ()
