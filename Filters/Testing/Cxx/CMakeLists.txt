# SPDX-License-Identifier: BSD-3-Clause
vtk_add_test_cxx(VDLSFiltersCxxTests tests
  NO_VALID
  TestHomoRegionFilter.cxx)
vtk_test_cxx_executable(VDLSFiltersCxxTests tests)

# The algorithm core's own test: built from the core's sources alone, without VTK.
add_executable(vdlsHomoRegionsCoreTest
  vdlsHomoRegionsCoreTest.cxx
  "${CMAKE_CURRENT_SOURCE_DIR}/../../vdlsHomoRegions.cxx")
target_include_directories(vdlsHomoRegionsCoreTest PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/../..")
target_compile_definitions(vdlsHomoRegionsCoreTest PRIVATE VDLSFILTERS_EXPORT=)
add_test(NAME VDLSFilters-vdlsHomoRegionsCoreTest COMMAND vdlsHomoRegionsCoreTest)
set_tests_properties(VDLSFilters-vdlsHomoRegionsCoreTest PROPERTIES TIMEOUT 300)

# The piece merge and the threaded slab labelling against the serial core, without VTK or MPI.
find_package(Threads REQUIRED)
add_executable(vdlsHomoRegionMergeTest
  vdlsHomoRegionMergeTest.cxx
  "${CMAKE_CURRENT_SOURCE_DIR}/../../vdlsHomoRegions.cxx"
  "${CMAKE_CURRENT_SOURCE_DIR}/../../vdlsHomoRegionMerge.cxx"
  "${CMAKE_CURRENT_SOURCE_DIR}/../../vdlsHomoRegionSlabs.cxx")
target_include_directories(vdlsHomoRegionMergeTest PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/../..")
target_link_libraries(vdlsHomoRegionMergeTest PRIVATE Threads::Threads)
target_compile_definitions(vdlsHomoRegionMergeTest PRIVATE VDLSFILTERS_EXPORT=)
add_test(NAME VDLSFilters-vdlsHomoRegionMergeTest COMMAND vdlsHomoRegionMergeTest)
set_tests_properties(VDLSFilters-vdlsHomoRegionMergeTest PROPERTIES TIMEOUT 300)
