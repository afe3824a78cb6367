set(classes
  vtkVDLSTransferFunctionTable)

vtk_module_add_module(VDLS::Rendering
  CLASSES ${classes})
