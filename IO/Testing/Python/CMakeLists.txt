# Plain unittest scripts run by /usr/bin/python3 against the build tree's vtkparc package; they
# write their .vdb files with pyopenvdb (Debian's python3-openvdb) into the temporary directory.
foreach (test IN ITEMS TestPARCOpenVDBReaderPy TestPARCSparseRenderPy)
  add_test(NAME PARC::IOPython-${test}
    COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/${test}.py"
      "${CMAKE_BINARY_DIR}/Testing/Temporary")
  set_tests_properties(PARC::IOPython-${test} PROPERTIES
    ENVIRONMENT "PYTHONPATH=${VTKPARC_PYTHONPATH};VTKPARC_DATA_DIR=${VTKPARC_DATA_DIR}"
    LABELS PARC TIMEOUT 120)
endforeach ()

# N ranks render straight from the reader, sparse: each reads the bricks of its slab and ghost
# layer only (clipped on read); rank 0 compares with a serial render of the whole grid in the
# same run.
foreach (n IN ITEMS 2 4)
  add_test(NAME PARC::IOPython-MPI-vdb-render-N${n}
    COMMAND "${MPIEXEC_EXECUTABLE}" ${MPIEXEC_NUMPROC_FLAG} ${n} ${MPIEXEC_PREFLAGS}
      "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/mpi_vdb_render_check.py"
      "${CMAKE_BINARY_DIR}/Testing/Temporary")
  set_tests_properties(PARC::IOPython-MPI-vdb-render-N${n} PROPERTIES
    ENVIRONMENT "PYTHONPATH=${VTKPARC_PYTHONPATH}" PROCESSORS 2 TIMEOUT 180
    PASS_REGULAR_EXPRESSION "(^|\n)OK" FAIL_REGULAR_EXPRESSION "MISMATCH" LABELS PARC)
endforeach ()
