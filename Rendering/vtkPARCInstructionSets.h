// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   vtkPARCInstructionSets.h
 * @brief  Loops compiled twice, for the baseline instruction set and for AVX2, picked at run
 *         time by the CPU (internal).
 *
 * Where the compiler can (GCC or Clang on x86-64), a hot loop is written once as an
 * always-inline function and called from two thin wrappers, one of them with
 * `__attribute__((target("avx2")))`; HaveAVX2() picks one. AVX2 gives the loops 4-wide double
 * and 8-wide float vectors. Not FMA: a fused multiply-add rounds once where the baseline rounds
 * twice, and the results must not depend on the machine (the tests compare both copies' bits).
 */
#ifndef vtkPARCInstructionSets_h
#define vtkPARCInstructionSets_h

#if (defined(__GNUC__) || defined(__clang__)) && defined(__x86_64__)
#define VTKPARC_HAVE_AVX2 1
#define VTKPARC_SIMD_INLINE __attribute__((always_inline)) inline
#else
#define VTKPARC_HAVE_AVX2 0
#define VTKPARC_SIMD_INLINE inline
#endif

namespace vtkparc
{
/// Whether this CPU runs the AVX2 copies.
inline bool HaveAVX2()
{
#if VTKPARC_HAVE_AVX2
  return __builtin_cpu_supports("avx2");
#else
  return false;
#endif
}
} // namespace vtkparc

#endif
