# SPDX-License-Identifier: BSD-3-Clause
set(classes
  vtkHomoRegionFilter)

# The pure algorithm core: plain C++, no VTK, no GL; unit-tested on its own.
set(nowrap_classes
  vdlsHomoRegions)

vtk_module_add_module(VDLS::Filters
  CLASSES        ${classes}
  NOWRAP_CLASSES ${nowrap_classes})
