# SPDX-License-Identifier: BSD-3-Clause
# The pure-Python part of the package vdls, beside the wrapped modules.
set(vdls_python_files
  __init__.py
  datasets.py
  demo.py
  errors.py
  phantoms.py
  pictures.py
  presets.py
  progress.py
  readers.py
  render.py
  view.py
  scenes.py
  volumefiles.py
  vtidecoder.py)

set(VDLS_PYTHON_HAS_FILTERS_PARALLEL False)
if (VDLS_HAVE_FILTERS_PARALLEL)
  set(VDLS_PYTHON_HAS_FILTERS_PARALLEL True)
endif ()
set(_vdls_py_dir "${CMAKE_BINARY_DIR}/${VDLS_PYTHON_DESTINATION}/vdls")
set(_vdls_py_outputs)
foreach (f IN LISTS vdls_python_files)
  if (f STREQUAL "__init__.py")
    configure_file(vdls/__init__.py.in "${_vdls_py_dir}/__init__.py" @ONLY)
  else ()
    configure_file("vdls/${f}" "${_vdls_py_dir}/${f}" COPYONLY)
  endif ()
  list(APPEND _vdls_py_outputs "${_vdls_py_dir}/${f}")
endforeach ()
install(FILES ${_vdls_py_outputs} DESTINATION "${VDLS_PYTHON_DESTINATION}/vdls")

# The command-line launchers vdls-render (python3 -m vdls.render) and vdls-view (python3 -m
# vdls.view). The build tree's ones point at the build tree's package; the installed ones
# find the installed package relative to their own directory, so that `cmake --install
# --prefix <any>` works.
set(_vdls_exec_permissions
  OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
set(_vdls_launchers
  "vdls-render|vdls.render|renders a volume file (.vti .mha .mhd .nii .nii.gz .nrrd .nhdr .slc .vtk) offscreen into a PNG with vtkVDLSVolumeMapper."
  "vdls-view|vdls.view|an interactive window on a volume file with vtkVDLSVolumeMapper.")
if (IS_ABSOLUTE "${VDLS_PYTHON_DESTINATION}" OR IS_ABSOLUTE "${CMAKE_INSTALL_BINDIR}")
  set(_vdls_installed_pythonpath "${VDLS_PYTHON_DESTINATION}")
  if (NOT IS_ABSOLUTE "${_vdls_installed_pythonpath}")
    set(_vdls_installed_pythonpath "${CMAKE_INSTALL_PREFIX}/${VDLS_PYTHON_DESTINATION}")
  endif ()
else ()
  file(RELATIVE_PATH _vdls_bin_to_py "/prefix/${CMAKE_INSTALL_BINDIR}"
    "/prefix/${VDLS_PYTHON_DESTINATION}")
  set(_vdls_installed_pythonpath "$(dirname \"$(readlink -f \"$0\")\")/${_vdls_bin_to_py}")
endif ()
foreach (_vdls_launcher IN LISTS _vdls_launchers)
  string(REPLACE "|" ";" _vdls_launcher "${_vdls_launcher}")
  list(GET _vdls_launcher 0 VDLS_LAUNCHER_NAME)
  list(GET _vdls_launcher 1 VDLS_LAUNCHER_MODULE)
  list(GET _vdls_launcher 2 VDLS_LAUNCHER_SUMMARY)
  set(VDLS_LAUNCHER_PYTHONPATH "${CMAKE_BINARY_DIR}/${VDLS_PYTHON_DESTINATION}")
  configure_file(vdls-launcher.in "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_BINDIR}/${VDLS_LAUNCHER_NAME}"
    @ONLY FILE_PERMISSIONS ${_vdls_exec_permissions})
  set(VDLS_LAUNCHER_PYTHONPATH "${_vdls_installed_pythonpath}")
  configure_file(vdls-launcher.in "${CMAKE_CURRENT_BINARY_DIR}/install/${VDLS_LAUNCHER_NAME}" @ONLY)
  install(PROGRAMS "${CMAKE_CURRENT_BINARY_DIR}/install/${VDLS_LAUNCHER_NAME}"
    DESTINATION "${CMAKE_INSTALL_BINDIR}")
endforeach ()
