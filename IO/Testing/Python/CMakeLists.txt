# Plain unittest scripts run by /usr/bin/python3 against the build tree's vtkparc package; they
# write their .vdb files with pyopenvdb (Debian's python3-openvdb) into the temporary directory.
foreach (test IN ITEMS TestPARCOpenVDBReaderPy)
  add_test(NAME PARC::IOPython-${test}
    COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/${test}.py"
      "${CMAKE_BINARY_DIR}/Testing/Temporary")
  set_tests_properties(PARC::IOPython-${test} PROPERTIES
    ENVIRONMENT "PYTHONPATH=${VTKPARC_PYTHONPATH};VTKPARC_DATA_DIR=${VTKPARC_DATA_DIR}"
    LABELS PARC TIMEOUT 120)
endforeach ()
