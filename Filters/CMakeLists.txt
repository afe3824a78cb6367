# SPDX-License-Identifier: BSD-3-Clause
set(classes
  vtkHomoRegionFilter)

# The pure algorithm core: plain C++, no VTK, no GL; unit-tested on its own.
set(nowrap_classes
  vdlsHomoRegionMerge
  vdlsHomoRegionSlabs
  vdlsHomoRegions)

vtk_module_add_module(VDLS::Filters
  CLASSES        ${classes}
  NOWRAP_CLASSES ${nowrap_classes}
  HEADERS        vdlsIndexBox.h)

# vdlsHomoRegionSlabs labels slabs on std::threads.
find_package(Threads REQUIRED)
vtk_module_link(VDLS::Filters PRIVATE Threads::Threads)
