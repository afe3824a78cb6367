vtk_add_test_cxx(VDLSRenderingCxxTests tests
  TestVTKVolumeBaseline.cxx
  TestVDLSTransferFunctionTable.cxx,NO_VALID
  TestVDLSPureAlgorithms.cxx,NO_VALID)
vtk_test_cxx_executable(VDLSRenderingCxxTests tests
  RENDERING_FACTORY)
target_link_libraries(VDLSRenderingCxxTests PRIVATE glm::glm)
