vtk_add_test_cxx(vtkPARCIOCxxTests tests
  TestPARCEXRWriter.cxx,NO_VALID,NO_DATA
  TestPARCEXRRoundTrip.cxx,NO_VALID,NO_DATA
  TestPARCOpenVDBReader.cxx,NO_VALID,NO_DATA
  TestPARCBrickStore.cxx,NO_VALID,NO_DATA)
vtk_test_cxx_executable(vtkPARCIOCxxTests tests)
target_link_libraries(vtkPARCIOCxxTests PRIVATE OpenEXR::OpenEXR OpenVDB::openvdb PARC::Filters)
# OpenVDB 10 needs C++17; vtkPARCSparseCubes.h (private to PARC::IO) is tested directly.
target_compile_features(vtkPARCIOCxxTests PRIVATE cxx_std_17)
target_include_directories(vtkPARCIOCxxTests PRIVATE "${CMAKE_SOURCE_DIR}/IO"
  "${CMAKE_SOURCE_DIR}/Testing/Include")
# The plain-C++ sparse functions are not exported from vtkPARCIO: compiled into the tests too.
target_sources(vtkPARCIOCxxTests PRIVATE "${CMAKE_SOURCE_DIR}/IO/vtkPARCSparseCubes.cxx")
