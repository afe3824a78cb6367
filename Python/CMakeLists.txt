# The pure-Python part of the package vdls, beside the wrapped modules.
set(vdls_python_files
  __init__.py
  demo.py
  phantoms.py
  scenes.py)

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
