vtk_add_test_cxx(vtkPARCIOCxxTests tests
  TestPARCEXRWriter.cxx,NO_VALID,NO_DATA)
vtk_test_cxx_executable(vtkPARCIOCxxTests tests)
target_link_libraries(vtkPARCIOCxxTests PRIVATE OpenEXR::OpenEXR)
