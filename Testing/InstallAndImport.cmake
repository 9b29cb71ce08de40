# cmake -DBUILD_DIR=... -DPREFIX=... -DPYTHON=... -DPYDEST=... -P InstallAndImport.cmake
file(REMOVE_RECURSE "${PREFIX}")
execute_process(COMMAND "${CMAKE_COMMAND}" --install "${BUILD_DIR}" --prefix "${PREFIX}"
  RESULT_VARIABLE rc OUTPUT_QUIET)
if (rc)
  message(FATAL_ERROR "cmake --install failed: ${rc}")
endif ()
# Only the installed tree on the path: the build tree must not leak in.
execute_process(
  COMMAND "${CMAKE_COMMAND}" -E env "PYTHONPATH=${PREFIX}/${PYDEST}"
    "${PYTHON}" -c "import vtkparc, sys; f = vtkparc.vtkPARCCubeFilter(); b = vtkparc.vtkSlabBalancer(); assert vtkparc.__file__.startswith(sys.argv[1]), vtkparc.__file__; print('vtkparc installed OK', vtkparc.__file__)" "${PREFIX}"
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}${err}")
if (rc)
  message(FATAL_ERROR "import from the install tree failed: ${rc}")
endif ()
