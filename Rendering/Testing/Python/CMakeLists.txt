# SPDX-License-Identifier: BSD-3-Clause
vdls_add_python_test(VDLSRendering.TestVDLSScenes
  "${CMAKE_CURRENT_SOURCE_DIR}/TestVDLSScenes.py" TIMEOUT 600)
vdls_add_python_test(VDLSRendering.TestVDLSDropIn
  "${CMAKE_CURRENT_SOURCE_DIR}/TestVDLSDropIn.py")
vdls_add_python_test(VDLSRendering.TestVDLSBadInput
  "${CMAKE_CURRENT_SOURCE_DIR}/TestVDLSBadInput.py")
vdls_add_python_test(VDLSRendering.TestVDLSState
  "${CMAKE_CURRENT_SOURCE_DIR}/TestVDLSState.py")
vdls_add_python_test(VDLSRendering.TestVDLSAccelerations
  "${CMAKE_CURRENT_SOURCE_DIR}/TestVDLSAccelerations.py")
vdls_add_python_test(VDLSRendering.TestVDLSGradientMemory
  "${CMAKE_CURRENT_SOURCE_DIR}/TestVDLSGradientMemory.py" TIMEOUT 300)
vdls_add_python_test(VDLSRendering.TestVDLSExtremes
  "${CMAKE_CURRENT_SOURCE_DIR}/TestVDLSExtremes.py" TIMEOUT 300)
vdls_add_python_test(VDLSRendering.TestVDLSClipping
  "${CMAKE_CURRENT_SOURCE_DIR}/TestVDLSClipping.py" TIMEOUT 300)
vdls_add_python_test(VDLSRendering.TestVDLSOverride
  "${CMAKE_CURRENT_SOURCE_DIR}/TestVDLSOverride.py")
vdls_add_python_test(VDLSRendering.TestVDLSSettings
  "${CMAKE_CURRENT_SOURCE_DIR}/TestVDLSSettings.py")
vdls_add_python_test(VDLSRendering.TestVDLSLights
  "${CMAKE_CURRENT_SOURCE_DIR}/TestVDLSLights.py")
vdls_add_python_test(VDLSRendering.TestVDLSPicking
  "${CMAKE_CURRENT_SOURCE_DIR}/TestVDLSPicking.py")
vdls_add_python_test(VDLSRendering.TestVDLSImages
  "${CMAKE_CURRENT_SOURCE_DIR}/TestVDLSImages.py")
vdls_add_python_test(VDLSRendering.TestVDLSTranslucent
  "${CMAKE_CURRENT_SOURCE_DIR}/TestVDLSTranslucent.py")
vdls_add_python_test(VDLSRendering.TestVDLSDataKinds
  "${CMAKE_CURRENT_SOURCE_DIR}/TestVDLSDataKinds.py")
vdls_add_python_test(VDLSRendering.TestVDLSCellData
  "${CMAKE_CURRENT_SOURCE_DIR}/TestVDLSCellData.py")
vdls_add_python_test(VDLSRendering.TestVDLSPreIntegrationRender
  "${CMAKE_CURRENT_SOURCE_DIR}/TestVDLSPreIntegrationRender.py" TIMEOUT 300)
vdls_add_python_test(VDLSRendering.TestVDLSAccuracyTarget
  "${CMAKE_CURRENT_SOURCE_DIR}/TestVDLSAccuracyTarget.py" TIMEOUT 300)
vdls_add_python_test(VDLSRendering.TestVDLSTimeSeries
  "${CMAKE_CURRENT_SOURCE_DIR}/TestVDLSTimeSeries.py")
vdls_add_python_test(VDLSRendering.TestVDLSPartitions
  "${CMAKE_CURRENT_SOURCE_DIR}/TestVDLSPartitions.py" TIMEOUT 300)
