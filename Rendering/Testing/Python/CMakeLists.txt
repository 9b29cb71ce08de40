add_test(NAME PARC::RenderingPython-TestParallelRayCastMapperPy
  COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/TestParallelRayCastMapperPy.py"
    "${CMAKE_CURRENT_SOURCE_DIR}/../Data/Baseline" "${CMAKE_BINARY_DIR}/Testing/Temporary")
set_tests_properties(PARC::RenderingPython-TestParallelRayCastMapperPy PROPERTIES
  ENVIRONMENT "PYTHONPATH=${VTKPARC_PYTHONPATH};VTKPARC_DATA_DIR=${VTKPARC_DATA_DIR}"
  LABELS PARC TIMEOUT 300)
