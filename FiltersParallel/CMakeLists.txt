# SPDX-License-Identifier: BSD-3-Clause
set(classes
  vtkPHomoRegionFilter)

vtk_module_add_module(VDLS::FiltersParallel
  CLASSES ${classes})
