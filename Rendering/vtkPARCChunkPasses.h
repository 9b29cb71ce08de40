// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   vtkPARCChunkPasses.h
 * @brief  Fast integrator passes written with explicit SIMD (Google Highway), for the AVX2 copy
 *         of a chunk's passes.
 *
 * The compiler vectorises most of a chunk's passes by itself, but not the classification of
 * 8-bit data: it has no 16-bit gather for the cells' x pairs, so the trilinear value, the table
 * entry and the opacity stay scalar there. ClassifyPairedAVX2 is that pass, 8 samples at a time.
 * Measured against the compiler's scalar loop in the same process (single-threaded cast time,
 * 384^2, curated and seeded random scenes, with AVX2 gathers then): 2-7% faster on the 8-bit
 * datasets unshaded, 0-1.3% shaded. The same gathers lost 6% on 16-bit data (whose pairs the
 * compiler already reads with element inserts), so 16-bit data stays the compiler's.
 *
 * The cell-mask test packs the positions it keeps to the front of the chunk's arrays, a store
 * whose address depends on the previous position's bit, so the compiler leaves it scalar (about
 * 17 instructions per position with the packing). KeepSetCellsAVX2 tests 8 positions with one
 * gather and packs them with one permutation per array: neghip curated, 512^2, one thread,
 * 959 M -> 886 M instructions in the cast (callgrind; half of its 10.7 M positions are dropped
 * by the mask). Gathering the bits alone, with the packing left scalar, had been neutral.
 *
 * Both passes read their lanes with one load per lane (LoadLanes), not with AVX2's gather
 * instructions, which are the slower way on many CPUs in use (Intel's Gather Data Sampling
 * mitigation, in microcode since 2023): on the 2.0 GHz Xeon measured, an 8-lane gather of floats
 * took 14 ns against 7.5 ns for 8 loads, and the cast time (one thread, 512^2, the least of 9
 * casts per view, two views, same run) fell by 4-26% on 8 curated and seeded random scenes of
 * all four datasets, 8- and 16-bit, with the loads by lane instead of the gathers.
 *
 * It does the scalar loop's arithmetic operation for operation, in the same order and without
 * fused multiply-adds (the file is compiled with -ffp-contract=off), so the picture is the same
 * bit for bit as with the scalar passes: TestPARCRayCaster compares the baseline and AVX2 copies
 * on random 8-bit scenes. Without Highway at build time, or on a CPU without AVX2, the scalar
 * passes take every sample.
 */
#ifndef vtkPARCChunkPasses_h
#define vtkPARCChunkPasses_h

#include <cstdint>

namespace vtkparc
{
/// Whether this build has the Highway AVX2 passes (the CPU is checked by HaveAVX2()).
bool HaveChunkPassesAVX2();

/// What ClassifyPairedAVX2 looks samples up in: the table coordinate (value * Scale + Shift),
/// clamped into [0, SizeLast], the entry below it (at most SizeLast - 1) and the opacity table.
struct PairedLookup
{
  float Scale, Shift, SizeLast;
  const float* Opacity;
};

/**
 * Samples j < n of 8-bit data at the cells whose low corner is voxel `base[j]` (corners +y and
 * +z at `dy`, `dz`; x neighbours adjacent), fractions fx, fy, fz: Trilinear's value, then the
 * table entry, the fraction past it and the opacity lerped there, as the fast integrator's
 * scalar passes compute them. Handles blocks of 8 from j = 0 and returns how many samples it
 * handled; the caller takes the rest. A block with a cell corner below voxel 2 ends the pass
 * (the pair is read as the 32 bits that end with it).
 */
int ClassifyPairedAVX2(const std::uint8_t* data, int dy, int dz, const int* base, const float* fx,
  const float* fy, const float* fz, int n, const PairedLookup& lookup, int* entry, float* fraction,
  float* opacity);

/**
 * The cell-mask test of positions i < n and their packing: position i is kept when bit
 * `xi[i] & 63` of `maskWords[word[i]]` is set, and the kept positions' index i, fractions x, y,
 * z and corner offset `base` are written to the front of `kept`, `fx`, `fy`, `fz`, `keptBase`
 * in order, as the fast integrator's scalar passes write them. Handles blocks of 8 from i = 0,
 * sets `keptCount` to the positions it kept and returns how many it tested; the caller takes
 * the rest. Every array holds at least n entries (a block's packing writes 8 lanes); the mask
 * has fewer than 2^30 words (it is read as 32-bit halves with 32-bit indices).
 */
int KeepSetCellsAVX2(const std::uint64_t* maskWords, const int* word, const int* xi, const float* x,
  const float* y, const float* z, const int* base, int n, int* kept, float* fx, float* fy,
  float* fz, int* keptBase, int* keptCount);
} // namespace vtkparc

#endif
