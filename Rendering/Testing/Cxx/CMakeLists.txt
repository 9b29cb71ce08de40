vtk_add_test_cxx(vtkPARCRenderingCxxTests tests
  TestPARCRayCaster.cxx,NO_VALID,NO_DATA,NO_OUTPUT
  TestPARCRayGeometry.cxx,NO_VALID,NO_DATA,NO_OUTPUT
  TestPARCSparseCast.cxx,NO_VALID,NO_DATA,NO_OUTPUT
  TestPARCPreIntegration.cxx,NO_VALID,NO_DATA,NO_OUTPUT
  TestPARCCompositor.cxx,NO_VALID,NO_DATA,NO_OUTPUT
  TestParallelRayCastMapperErrors.cxx,NO_VALID,NO_DATA,NO_OUTPUT
  TestParallelRayCastMapperNumerics.cxx,NO_VALID,NO_DATA,NO_OUTPUT
  TestParallelRayCastMapperClipping.cxx,NO_VALID,NO_DATA,NO_OUTPUT
  TestPARCTransferTables.cxx,NO_VALID,NO_DATA,NO_OUTPUT
  TestPARCViewCost.cxx,NO_VALID,NO_DATA,NO_OUTPUT
  TestPARCPieceMove.cxx,NO_VALID,NO_DATA,NO_OUTPUT
  TestParallelRayCastMapperNeghip.cxx
  TestParallelRayCastMapperCTHead.cxx
  TestParallelRayCastMapperInside.cxx
  TestParallelRayCastMapperGeometry.cxx)
vtk_test_cxx_executable(vtkPARCRenderingCxxTests tests RENDERING_FACTORY)
target_compile_definitions(vtkPARCRenderingCxxTests PRIVATE "VTKPARC_DATA_DIR=\"${VTKPARC_DATA_DIR}\"")
target_include_directories(vtkPARCRenderingCxxTests PRIVATE "${CMAKE_SOURCE_DIR}/Testing/Include")
