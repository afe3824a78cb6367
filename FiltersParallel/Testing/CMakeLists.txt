# SPDX-License-Identifier: BSD-3-Clause
if (VDLS_WRAP_PYTHON)
  add_subdirectory(Python)
endif ()
