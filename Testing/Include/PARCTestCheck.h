// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
// The check macro of the C++ unit tests: report a failed condition with a formatted message
// and count it, without stopping the test (every failure of a run is listed).
#ifndef PARCTestCheck_h
#define PARCTestCheck_h

#include <cstdio>

namespace parctest
{
inline int& Failures()
{
  static int failures = 0;
  return failures;
}
} // namespace parctest

#define PARC_CHECK(cond, ...)                                                                      \
  do                                                                                               \
  {                                                                                                \
    if (!(cond))                                                                                   \
    {                                                                                              \
      std::printf("FAIL %s:%d: %s: ", __FILE__, __LINE__, #cond);                                  \
      std::printf(__VA_ARGS__);                                                                    \
      std::printf("\n");                                                                           \
      ++parctest::Failures();                                                                      \
    }                                                                                              \
  } while (0)

#endif
