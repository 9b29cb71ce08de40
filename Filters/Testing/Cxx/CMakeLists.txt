vtk_add_test_cxx(vtkPARCFiltersCxxTests tests
  TestPARCCubeGrid.cxx,NO_VALID,NO_DATA,NO_OUTPUT
  TestPARCSlabPartition.cxx,NO_VALID,NO_DATA,NO_OUTPUT
  TestPARCSlabLayout.cxx,NO_VALID,NO_DATA,NO_OUTPUT
  TestPARCCubeFilter.cxx,NO_VALID,NO_DATA,NO_OUTPUT
  TestSlabBalancer.cxx,NO_VALID,NO_DATA,NO_OUTPUT
  TestPARCCubesRender.cxx)
vtk_test_cxx_executable(vtkPARCFiltersCxxTests tests RENDERING_FACTORY)
target_compile_definitions(vtkPARCFiltersCxxTests PRIVATE "VTKPARC_DATA_DIR=\"${VTKPARC_DATA_DIR}\"")
target_include_directories(vtkPARCFiltersCxxTests PRIVATE "${CMAKE_SOURCE_DIR}/Testing/Include")
