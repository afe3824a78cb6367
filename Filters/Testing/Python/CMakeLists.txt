# SPDX-License-Identifier: BSD-3-Clause
vdls_add_python_test(VDLSFilters.TestHomoRegionBruteForce
  "${CMAKE_CURRENT_SOURCE_DIR}/TestHomoRegionBruteForce.py")
vdls_add_python_test(VDLSFilters.TestHomoRegionBadInput
  "${CMAKE_CURRENT_SOURCE_DIR}/TestHomoRegionBadInput.py")
