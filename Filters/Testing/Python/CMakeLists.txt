# Plain unittest scripts run by /usr/bin/python3 against the build tree's vtkparc package.
foreach (test IN ITEMS TestPARCCubesPy)
  add_test(NAME PARC::FiltersPython-${test}
    COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/${test}.py")
  set_tests_properties(PARC::FiltersPython-${test} PROPERTIES
    ENVIRONMENT "PYTHONPATH=${VTKPARC_PYTHONPATH};VTKPARC_DATA_DIR=${VTKPARC_DATA_DIR}"
    LABELS PARC)
endforeach ()
