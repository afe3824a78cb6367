# SPDX-License-Identifier: BSD-3-Clause
# The pure-Python part of the package vdls, beside the wrapped modules.
set(vdls_python_files
  __init__.py
  demo.py
  phantoms.py
  pictures.py
  render.py
  scenes.py
  volumefiles.py)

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

# The command-line launcher vdls-render (python3 -m vdls.render). The build tree's one
# points at the build tree's package; the installed one finds the installed package
# relative to its own directory, so that `cmake --install --prefix <any>` works.
set(_vdls_exec_permissions
  OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
set(VDLS_LAUNCHER_PYTHONPATH "${CMAKE_BINARY_DIR}/${VDLS_PYTHON_DESTINATION}")
configure_file(vdls-render.in "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_BINDIR}/vdls-render" @ONLY
  FILE_PERMISSIONS ${_vdls_exec_permissions})

if (IS_ABSOLUTE "${VDLS_PYTHON_DESTINATION}" OR IS_ABSOLUTE "${CMAKE_INSTALL_BINDIR}")
  set(VDLS_LAUNCHER_PYTHONPATH "${VDLS_PYTHON_DESTINATION}")
  if (NOT IS_ABSOLUTE "${VDLS_LAUNCHER_PYTHONPATH}")
    set(VDLS_LAUNCHER_PYTHONPATH "${CMAKE_INSTALL_PREFIX}/${VDLS_PYTHON_DESTINATION}")
  endif ()
else ()
  file(RELATIVE_PATH _vdls_bin_to_py "/prefix/${CMAKE_INSTALL_BINDIR}"
    "/prefix/${VDLS_PYTHON_DESTINATION}")
  set(VDLS_LAUNCHER_PYTHONPATH "$(dirname \"$(readlink -f \"$0\")\")/${_vdls_bin_to_py}")
endif ()
configure_file(vdls-render.in "${CMAKE_CURRENT_BINARY_DIR}/install/vdls-render" @ONLY)
install(PROGRAMS "${CMAKE_CURRENT_BINARY_DIR}/install/vdls-render"
  DESTINATION "${CMAKE_INSTALL_BINDIR}")
