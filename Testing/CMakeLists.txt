# Cross-module tests: pvbatch with the plugin (serial and under MPI), the installed Python
# package, and the main job. Run ctest under Xvfb (pvbatch renders through GLX).
set(_pvbatch "$<TARGET_FILE:ParaView::pvbatch>")
set(_mpi "${MPIEXEC_EXECUTABLE}" ${MPIEXEC_NUMPROC_FLAG} 2 ${MPIEXEC_PREFLAGS})
set(_py "${CMAKE_CURRENT_SOURCE_DIR}/Python")
set(_neghip "${VTKPARC_DATA_DIR}/neghip_64x64x64_uint8.raw")
set(_env "PYTHONPATH=${VTKPARC_PYTHONPATH}")

if (VTKPARC_BUILD_PLUGIN)
  add_test(NAME PARC::PV-filters-serial
    COMMAND ${_pvbatch} "${_py}/pv_parc_filters.py" "${VTKPARC_PLUGIN}" "${_neghip}")
  add_test(NAME PARC::PV-filters-MPI2
    COMMAND ${_mpi} ${_pvbatch} "${_py}/pv_parc_filters.py" "${VTKPARC_PLUGIN}" "${_neghip}")
  set_tests_properties(PARC::PV-filters-serial PARC::PV-filters-MPI2 PROPERTIES
    ENVIRONMENT "${_env}" PASS_REGULAR_EXPRESSION "(^|\n)OK" FAIL_REGULAR_EXPRESSION "MISMATCH"
    TIMEOUT 120 LABELS PARC)
  set_tests_properties(PARC::PV-filters-MPI2 PROPERTIES PROCESSORS 2)
  # The OpenVDB reader through the reader factory, serial and on 2 ranks (grids from pyopenvdb).
  add_test(NAME PARC::PV-vdb-reader-serial
    COMMAND ${_pvbatch} "${_py}/pv_parc_vdb_reader.py" "${VTKPARC_PLUGIN}" "${CMAKE_BINARY_DIR}/Testing/Temporary")
  add_test(NAME PARC::PV-vdb-reader-MPI2
    COMMAND ${_mpi} ${_pvbatch} "${_py}/pv_parc_vdb_reader.py" "${VTKPARC_PLUGIN}" "${CMAKE_BINARY_DIR}/Testing/Temporary")
  set_tests_properties(PARC::PV-vdb-reader-serial PARC::PV-vdb-reader-MPI2 PROPERTIES
    ENVIRONMENT "${_env}" PASS_REGULAR_EXPRESSION "(^|\n)OK" FAIL_REGULAR_EXPRESSION "MISMATCH"
    TIMEOUT 120 LABELS PARC)
  set_tests_properties(PARC::PV-vdb-reader-MPI2 PROPERTIES PROCESSORS 2)
  # The mapper in pvbatch --symmetric under MPI: it takes pvbatch's controller by itself.
  add_test(NAME PARC::PV-render-MPI2
    COMMAND ${_mpi} ${_pvbatch} --symmetric "${_py}/pv_parc_render.py" "${_neghip}")
  set_tests_properties(PARC::PV-render-MPI2 PROPERTIES ENVIRONMENT "${_env}" PROCESSORS 2 TIMEOUT 180
    PASS_REGULAR_EXPRESSION "(^|\n)OK" FAIL_REGULAR_EXPRESSION "MISMATCH" LABELS PARC)
  # The "PARC Ray Cast" representation in pvbatch: the same picture serially and on 2 and 4
  # ranks (baseline PNG, the standalone mapper's window, its float image), and a transfer
  # function edit the picture follows. vti: each rank reads its balanced slab (PARC Slabs);
  # raw: ParaView's collective ImageReader, so ParaView's own pieces and compositing.
  set(_rep "${_py}/pv_parc_representation.py" "${VTKPARC_PLUGIN}" "${_neghip}"
    "${CMAKE_CURRENT_SOURCE_DIR}/Data/pv_parc_ray_cast.png")
  add_test(NAME PARC::PV-representation-serial COMMAND ${_pvbatch} ${_rep} --source raw)
  add_test(NAME PARC::PV-representation-MPI2-slabs
    COMMAND ${_mpi} ${_pvbatch} ${_rep} --source vti)
  add_test(NAME PARC::PV-representation-MPI4-slabs
    COMMAND "${MPIEXEC_EXECUTABLE}" ${MPIEXEC_NUMPROC_FLAG} 4 ${MPIEXEC_PREFLAGS} ${_pvbatch} ${_rep} --source vti)
  add_test(NAME PARC::PV-representation-MPI4-pieces
    COMMAND "${MPIEXEC_EXECUTABLE}" ${MPIEXEC_NUMPROC_FLAG} 4 ${MPIEXEC_PREFLAGS} ${_pvbatch} ${_rep} --source raw)
  set_tests_properties(PARC::PV-representation-serial PARC::PV-representation-MPI2-slabs
    PARC::PV-representation-MPI4-slabs PARC::PV-representation-MPI4-pieces PROPERTIES
    ENVIRONMENT "${_env}" TIMEOUT 180 PASS_REGULAR_EXPRESSION "(^|\n)OK"
    FAIL_REGULAR_EXPRESSION "MISMATCH" LABELS PARC)
  set_tests_properties(PARC::PV-representation-MPI2-slabs PARC::PV-representation-MPI4-slabs
    PARC::PV-representation-MPI4-pieces PROPERTIES PROCESSORS 2)
  # The "PARC Ray Cast" representation: bad input through pvbatch ends in a clear error.
  add_test(NAME PARC::PV-representation-bad-input
    COMMAND ${_pvbatch} "${_py}/pv_parc_bad_input.py" "${VTKPARC_PLUGIN}")
  set_tests_properties(PARC::PV-representation-bad-input PROPERTIES ENVIRONMENT "${_env}" TIMEOUT 120
    PASS_REGULAR_EXPRESSION "(^|\n)OK" FAIL_REGULAR_EXPRESSION "MISMATCH" LABELS PARC)
endif ()

# The package works after `cmake --install`, not only from the build tree.
add_test(NAME PARC::Python-installed
  COMMAND "${CMAKE_COMMAND}"
    "-DBUILD_DIR=${CMAKE_BINARY_DIR}" "-DPREFIX=${CMAKE_BINARY_DIR}/test-install"
    "-DPYTHON=${Python3_EXECUTABLE}" "-DPYDEST=${VTKPARC_PYTHON_DESTINATION}"
    -P "${CMAKE_CURRENT_SOURCE_DIR}/InstallAndImport.cmake")
set_tests_properties(PARC::Python-installed PROPERTIES PASS_REGULAR_EXPRESSION "vtkparc installed OK" LABELS PARC)

# Distributed rendering: N ranks (oversubscribed on small machines) against a serial render
# in the same run, to 1e-5 per channel, for several cameras; binary swap for N = 2..8 and
# direct send. A timeout guards against a hang.
foreach (n IN ITEMS 2 3 4 5 8)
  add_test(NAME PARC::MPI-render-N${n}
    COMMAND "${MPIEXEC_EXECUTABLE}" ${MPIEXEC_NUMPROC_FLAG} ${n} ${MPIEXEC_PREFLAGS}
      "${Python3_EXECUTABLE}" "${_py}/mpi_render_check.py" "${_neghip}")
  set_tests_properties(PARC::MPI-render-N${n} PROPERTIES ENVIRONMENT "${_env}" PROCESSORS 2 TIMEOUT 240
    PASS_REGULAR_EXPRESSION "(^|\n)OK" FAIL_REGULAR_EXPRESSION "MISMATCH" LABELS PARC)
endforeach ()
add_test(NAME PARC::MPI-bad-cases-N3
  COMMAND "${MPIEXEC_EXECUTABLE}" ${MPIEXEC_NUMPROC_FLAG} 3 ${MPIEXEC_PREFLAGS}
    "${Python3_EXECUTABLE}" "${_py}/mpi_bad_cases.py")
set_tests_properties(PARC::MPI-bad-cases-N3 PROPERTIES ENVIRONMENT "${_env}" PROCESSORS 2 TIMEOUT 120
  PASS_REGULAR_EXPRESSION "(^|\n)OK" FAIL_REGULAR_EXPRESSION "MISMATCH" LABELS PARC)
foreach (n 2 5)
  add_test(NAME PARC::MPI-render-N${n}-pipeline
    COMMAND "${MPIEXEC_EXECUTABLE}" ${MPIEXEC_NUMPROC_FLAG} ${n} ${MPIEXEC_PREFLAGS}
      "${Python3_EXECUTABLE}" "${_py}/mpi_render_check.py" "${_neghip}" --method pipeline)
  set_tests_properties(PARC::MPI-render-N${n}-pipeline PROPERTIES ENVIRONMENT "${_env}" PROCESSORS 2 TIMEOUT 240
    PASS_REGULAR_EXPRESSION "(^|\n)OK" FAIL_REGULAR_EXPRESSION "MISMATCH" LABELS PARC)
endforeach ()
add_test(NAME PARC::MPI-render-N3-direct-send
  COMMAND "${MPIEXEC_EXECUTABLE}" ${MPIEXEC_NUMPROC_FLAG} 3 ${MPIEXEC_PREFLAGS}
    "${Python3_EXECUTABLE}" "${_py}/mpi_render_check.py" "${_neghip}" --method direct-send)
set_tests_properties(PARC::MPI-render-N3-direct-send PROPERTIES ENVIRONMENT "${_env}" PROCESSORS 2 TIMEOUT 240
  PASS_REGULAR_EXPRESSION "(^|\n)OK" FAIL_REGULAR_EXPRESSION "MISMATCH" LABELS PARC)

# The README's main job, small: 4 ranks, 2 frames; then its balance report, which reads the
# partitions the renderer used from the render's output (a fixture: the report needs it).
add_test(NAME PARC::MainJob-render-MPI4
  COMMAND "${MPIEXEC_EXECUTABLE}" ${MPIEXEC_NUMPROC_FLAG} 4 ${MPIEXEC_PREFLAGS}
    "${Python3_EXECUTABLE}" "${CMAKE_SOURCE_DIR}/Scripts/parc_render.py" --frames 2 --size 128
    --out "${CMAKE_BINARY_DIR}/Testing/Temporary/main-job-render")
set_tests_properties(PARC::MainJob-render-MPI4 PROPERTIES ENVIRONMENT "${_env}" PROCESSORS 2 TIMEOUT 240
  PASS_REGULAR_EXPRESSION "wrote .*parc_render_slabs.csv" FIXTURES_SETUP main-job LABELS PARC)
add_test(NAME PARC::MainJob-report
  COMMAND "${Python3_EXECUTABLE}" "${CMAKE_SOURCE_DIR}/Scripts/parc_report.py"
    --out "${CMAKE_BINARY_DIR}/Testing/Temporary/main-job-render")
set_tests_properties(PARC::MainJob-report PROPERTIES ENVIRONMENT "${_env}" FIXTURES_REQUIRED main-job
  PASS_REGULAR_EXPRESSION "max/mean: naive [0-9.]+ -> MinMax 1\\.0[0-9]+" LABELS PARC)
add_test(NAME PARC::MainJob-render-MPI3-pipeline
  COMMAND "${MPIEXEC_EXECUTABLE}" ${MPIEXEC_NUMPROC_FLAG} 3 ${MPIEXEC_PREFLAGS}
    "${Python3_EXECUTABLE}" "${CMAKE_SOURCE_DIR}/Scripts/parc_render.py" --frames 3 --size 128
    --compositor pipeline --repeats 2 --out "${CMAKE_BINARY_DIR}/Testing/Temporary/main-job-pipeline")
set_tests_properties(PARC::MainJob-render-MPI3-pipeline PROPERTIES ENVIRONMENT "${_env}" PROCESSORS 2 TIMEOUT 240
  PASS_REGULAR_EXPRESSION "wrote .*parc_render_report.csv" LABELS PARC)

# Bitwise fingerprints of an 8-view orbit (neghip, CT head) serially and over N = 2, 3, 4 ranks
# with every compositing method, against Testing/Data/orbit_fingerprints.json: a change that
# only moves code must leave every pixel of GetLastImage() (RGBA and depth) as it was.
foreach (n IN ITEMS 1 2 3 4)
  add_test(NAME PARC::Orbit-fingerprints-N${n}
    COMMAND "${MPIEXEC_EXECUTABLE}" ${MPIEXEC_NUMPROC_FLAG} ${n} ${MPIEXEC_PREFLAGS}
      "${Python3_EXECUTABLE}" "${_py}/orbit_fingerprints.py" "${VTKPARC_DATA_DIR}"
      "${CMAKE_CURRENT_SOURCE_DIR}/Data/orbit_fingerprints.json")
  set_tests_properties(PARC::Orbit-fingerprints-N${n} PROPERTIES ENVIRONMENT "${_env}" PROCESSORS 2
    TIMEOUT 300 PASS_REGULAR_EXPRESSION "(^|\n)OK" FAIL_REGULAR_EXPRESSION "MISMATCH" LABELS PARC)
endforeach ()

# The C++ tree stays in VTK's format (.clang-format at the root).
find_program(VTKPARC_CLANG_FORMAT NAMES clang-format clang-format-14)
if (VTKPARC_CLANG_FORMAT)
  file(GLOB_RECURSE _cxx_sources CONFIGURE_DEPENDS
    "${CMAKE_SOURCE_DIR}/Filters/*.h" "${CMAKE_SOURCE_DIR}/Filters/*.cxx"
    "${CMAKE_SOURCE_DIR}/Rendering/*.h" "${CMAKE_SOURCE_DIR}/Rendering/*.cxx"
    "${CMAKE_SOURCE_DIR}/IO/*.h" "${CMAKE_SOURCE_DIR}/IO/*.cxx"
    "${CMAKE_SOURCE_DIR}/Testing/*.h" "${CMAKE_SOURCE_DIR}/Benchmarks/*.cxx")
  add_test(NAME PARC::Format
    COMMAND "${VTKPARC_CLANG_FORMAT}" --dry-run --Werror ${_cxx_sources})
  set_tests_properties(PARC::Format PROPERTIES LABELS PARC)
endif ()

# The stress suite: bad input and extreme scenes, each case in its own process under a timeout
# (Testing/README.md lists them; the list test keeps that table in step with the suite).
add_test(NAME PARC::Stress-list
  COMMAND "${CMAKE_COMMAND}" "-DPYTHON=${Python3_EXECUTABLE}" "-DSUITE=${_py}/stress_suite.py"
    "-DREADME=${CMAKE_CURRENT_SOURCE_DIR}/README.md" -P "${CMAKE_CURRENT_SOURCE_DIR}/StressList.cmake")
set_tests_properties(PARC::Stress-list PROPERTIES ENVIRONMENT "${_env}" LABELS PARC)
add_test(NAME PARC::Stress
  COMMAND "${Python3_EXECUTABLE}" "${_py}/stress_suite.py" --jobs 2 --timeout 120)
set_tests_properties(PARC::Stress PROPERTIES ENVIRONMENT "${_env}" PROCESSORS 2 TIMEOUT 900
  PASS_REGULAR_EXPRESSION "(^|\n)[0-9]+ passed, 0 failed" LABELS PARC)

# The randomised differential test (Python/differential.py): fixed-seed random small scenes
# against the renderer's rules, serially (skipping on = off, 1 thread = 2 threads bitwise, fast
# integrator converging to the reference, valid images) and N = 3 ranks = serial for every
# compositing method (48 scenes: seeds 1018 and 1041 among them, which differed from serial by
# more than 1e-5 before the ranks' sample positions were computed in the whole volume's frame).
# The long runs are benchmark-side (Benchmarks/README.md).
add_test(NAME PARC::Differential
  COMMAND "${Python3_EXECUTABLE}" "${_py}/differential.py" --scenes 30 --seed 1)
set_tests_properties(PARC::Differential PROPERTIES ENVIRONMENT "${_env}" PROCESSORS 2 TIMEOUT 300
  PASS_REGULAR_EXPRESSION "(^|\n)[0-9]+ passed, 0 failed" LABELS PARC)
add_test(NAME PARC::Differential-MPI3
  COMMAND "${MPIEXEC_EXECUTABLE}" ${MPIEXEC_NUMPROC_FLAG} 3 ${MPIEXEC_PREFLAGS}
    "${Python3_EXECUTABLE}" "${_py}/differential.py" --scenes 48 --seed 1000)
set_tests_properties(PARC::Differential-MPI3 PROPERTIES ENVIRONMENT "${_env}" PROCESSORS 2 TIMEOUT 240
  PASS_REGULAR_EXPRESSION "(^|\n)[0-9]+ passed, 0 failed" LABELS PARC)
# The seeds of the long runs' findings (Benchmarks/results/differential.md), outside the ranges
# above, strictly: each failed before its fix. Serial: 7 (gradient opacity's correction), 61, 236
# and 452 (integer precision), 5077 (a pre-integrated exit segment), 7219 and 7322 (+-Inf
# corners), 154 and 8514 (tables of narrow integer ranges); 3 ranks: 1111 and 1139 (sample
# positions per piece), 1161 and 1183 (gradient opacity's maximum per piece).
add_test(NAME PARC::Differential-Findings
  COMMAND "${Python3_EXECUTABLE}" "${_py}/differential.py" --strict
    --seeds 7,61,154,236,452,5077,7219,7322,8514)
set_tests_properties(PARC::Differential-Findings PROPERTIES ENVIRONMENT "${_env}" PROCESSORS 2
  TIMEOUT 300 PASS_REGULAR_EXPRESSION "(^|\n)[0-9]+ passed, 0 failed" LABELS PARC)
add_test(NAME PARC::Differential-MPI3-Findings
  COMMAND "${MPIEXEC_EXECUTABLE}" ${MPIEXEC_NUMPROC_FLAG} 3 ${MPIEXEC_PREFLAGS}
    "${Python3_EXECUTABLE}" "${_py}/differential.py" --strict --seeds 1111,1139,1161,1183)
set_tests_properties(PARC::Differential-MPI3-Findings PROPERTIES ENVIRONMENT "${_env}"
  PROCESSORS 2 TIMEOUT 240 PASS_REGULAR_EXPRESSION "(^|\n)[0-9]+ passed, 0 failed" LABELS PARC)

# A pass pattern makes ctest ignore the exit code: a rank that crashes after printing OK (at
# exit, in a destructor) must still fail the test.
get_property(_tests DIRECTORY PROPERTY TESTS)
foreach (_test IN LISTS _tests)
  get_test_property(${_test} FAIL_REGULAR_EXPRESSION _fail)
  if (NOT _fail)
    set(_fail "")
  endif ()
  list(APPEND _fail "exited on signal" "Segmentation fault" "core dumped" "Abort(ed)? \\(" "AddressSanitizer")
  set_tests_properties(${_test} PROPERTIES FAIL_REGULAR_EXPRESSION "${_fail}")
endforeach ()
