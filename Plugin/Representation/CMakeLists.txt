# SPDX-License-Identifier: BSD-3-Clause
set(classes
  vtkVDLSVolumeRepresentation)

# Built into VDLS.so (as ParaView's plugin examples do): the class is only used through the
# plugin's server-manager XML.
vtk_module_add_module(VDLS::VolumeRepresentation
  FORCE_STATIC
  CLASSES ${classes})
