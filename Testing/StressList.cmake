# cmake -DPYTHON=... -DSUITE=stress_suite.py -DREADME=Testing/README.md -P StressList.cmake
# Every case of the stress suite is listed in the README's table, and nothing else is.
execute_process(COMMAND "${PYTHON}" "${SUITE}" --markdown OUTPUT_VARIABLE table RESULT_VARIABLE rc)
if (rc)
  message(FATAL_ERROR "stress_suite.py --markdown failed: ${rc}")
endif ()
file(READ "${README}" readme)
string(FIND "${readme}" "${table}" at)
if (at LESS 0)
  message(FATAL_ERROR "Testing/README.md does not hold the stress suite's current table; regenerate it with "
                      "`python3 Testing/Python/stress_suite.py --markdown`.")
endif ()
message("the README lists the stress suite's cases")
