// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   vtkPARCScalarTypes.h
 * @brief  The scalar types the PARC templates are instantiated for: those vtkTemplateMacro
 *         dispatches to (char ... double), listed once.
 */
#ifndef vtkPARCScalarTypes_h
#define vtkPARCScalarTypes_h

#define VTKPARC_FOR_EACH_SCALAR_TYPE(macro)                                                        \
  macro(char);                                                                                     \
  macro(signed char);                                                                              \
  macro(unsigned char);                                                                            \
  macro(short);                                                                                    \
  macro(unsigned short);                                                                           \
  macro(int);                                                                                      \
  macro(unsigned int);                                                                             \
  macro(long);                                                                                     \
  macro(unsigned long);                                                                            \
  macro(long long);                                                                                \
  macro(unsigned long long);                                                                       \
  macro(float);                                                                                    \
  macro(double)

#endif
