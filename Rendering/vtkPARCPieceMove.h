// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   vtkPARCPieceMove.h
 * @brief  What a rank keeps when its slab range changes, in plain C++.
 *
 * A rank that re-balances from slabs [f, e) to [f', e') already holds the samples of the slabs
 * both ranges share, and everything it derived from them: cube ranges, gradients, the cell
 * mask. Each of these is a function of the data in a small neighbourhood: a cube's range of its
 * own samples; a gradient of one sample either side, one-sided at the input's ends; a cell's
 * mask bit of its corners, where the box of a non-empty cube (its cells and one more on every
 * side) reaches it. What lies far enough from where the two pieces differ is therefore the
 * same in both and is copied; the rest is computed as for a fresh piece, by the same functions,
 * so the carried state is bitwise the fresh one (TestPARCPieceMove compares them).
 *
 * Indices along the slab axis are whole-extent sample indices unless said otherwise; a piece's
 * input holds its slabs' samples and a ghost layer (SlabLayout::SampleExtent), and is x fastest.
 */
#ifndef vtkPARCPieceMove_h
#define vtkPARCPieceMove_h

#include "vtkPARCRenderingModule.h" // for export macro

#include "vtkPARCCubeGrid.h"       // for CubeRanges
#include "vtkPARCScanConversion.h" // for Occupancy, CellMask

#include <array>
#include <cstddef>
#include <functional>
#include <vector>

namespace vtkparc
{
class SlabLayout;

/// A piece's move along the slab axis: its slabs and the samples its input holds, before and after.
struct VTKPARCRENDERING_EXPORT PieceMove
{
  int Axis = 2;
  int OldFirstSlab = 0, OldEndSlab = 0; ///< slabs [first, end) of the whole lattice
  int NewFirstSlab = 0, NewEndSlab = 0;
  int OldFirst = 0, OldLast = -1; ///< samples the old input holds (inclusive)
  int NewFirst = 0, NewLast = -1; ///< samples the new input holds
  /// Samples of the slabs both pieces own (inclusive; KeptFirst > KeptLast when none).
  int KeptFirst = 0, KeptLast = -1;
  /// Samples of each piece's own slabs (inclusive).
  int OldPieceFirst = 0, OldPieceLast = -1, NewPieceFirst = 0, NewPieceLast = -1;

  /**
   * The move of a piece from slabs [oldFirst, oldEnd) to [newFirst, newEnd) of `layout`, whose
   * inputs hold the samples [oldInput[0], oldInput[1]] and [newInput[0], newInput[1]] along the
   * layout's axis.
   */
  static PieceMove Between(const SlabLayout& layout, int oldFirst, int oldEnd,
    const int oldInput[2], int newFirst, int newEnd, const int newInput[2]);

  /// Slabs [first, end) both pieces own (first >= end: none).
  std::array<int, 2> KeptSlabs() const;

  /**
   * The samples [first, last] at which a rule reading `radius` samples either side along the
   * axis, clamped to its input (one-sided at the ends), gives the same in both inputs: inside
   * both, and `radius` away from an end the two do not share (first > last: none).
   */
  std::array<int, 2> SameSamples(int radius) const;

  /**
   * The cell planes (cells' low corners along the axis) whose cell-mask bits are the same in
   * both pieces: those only the boxes of kept cubes reach (a box reaches one cell plane beyond
   * its cube on either side), or, at an end where both pieces and inputs start (or stop)
   * alike, up to that end.
   */
  std::array<int, 2> SameCellPlanes() const;

  /// The new input's samples outside [same[0], same[1]]: at most two ranges, inclusive.
  std::vector<std::array<int, 2>> NewOutside(const std::array<int, 2>& same) const;
};

/**
 * Copy the slices [first, last] along `axis` (indices in the frame where slice 0 of `from` is
 * `fromOrigin` and slice 0 of `to` is `toOrigin`) of a block of `fromDims` elements of
 * `elementSize` bytes, x fastest, into `to` of `toDims` (a run already in place, the same
 * address in both, is left). The dimensions off the axis must be equal and the slices inside
 * both; throws std::invalid_argument otherwise.
 */
VTKPARCRENDERING_EXPORT void CopySlices(const void* from, const std::array<int, 3>& fromDims,
  int fromOrigin, void* to, const std::array<int, 3>& toDims, int toOrigin, int axis, int first,
  int last, std::size_t elementSize);

/**
 * The new piece's cube ranges (`to`, already Reset to its lattice): the kept slabs copied from
 * `from` (the old piece's lattice), the others computed by `compute(begin, end)`, which fills
 * the cube slabs [begin, end) of `to`'s lattice along the axis.
 */
VTKPARCRENDERING_EXPORT void CarryCubeRanges(const PieceMove& move, const CubeRanges& from,
  CubeRanges& to, const std::function<void(int, int)>& compute);

/**
 * A per-cube value of the new piece (`to`, sized here to `toLattice`'s cubes, zero where
 * nothing is written): the kept slabs copied from `from` (the old piece's, on `fromLattice`),
 * the others computed by `compute(begin, end)`, which fills the cube slabs [begin, end) of
 * `to`'s lattice along the axis (all of them when `from` does not fit its lattice).
 */
VTKPARCRENDERING_EXPORT void CarryCubeValues(const PieceMove& move, const CubeLattice& fromLattice,
  const std::vector<float>& from, const CubeLattice& toLattice, std::vector<float>& to,
  const std::function<void(int, int)>& compute);

/**
 * Gradients of the new input (`to`: `voxelBytes` per sample from its sample 0, as
 * GradientWordsPerVoxel gives them, or null when they are not stored) and their largest magnitude
 * per slice along the axis (`toSliceMax`, one per slice of the new input, sized by the caller): the
 * slices SameSamples(1) copied from the old input's (`from`, `fromSliceMax`, `fromDims`; `from` and
 * `to` may lie in one buffer, where the shared slices stay in place), the others computed by
 * `compute(first, last)` (slices of the new input, in its own indices from 0), which fills both.
 */
VTKPARCRENDERING_EXPORT void CarryGradients(const PieceMove& move, const float* from,
  const std::vector<double>& fromSliceMax, const std::array<int, 3>& fromDims, float* to,
  std::vector<double>& toSliceMax, const std::array<int, 3>& toDims, std::size_t voxelBytes,
  const std::function<void(int, int)>& compute);

/**
 * The new piece's cell mask into `to` (for the same tables as `from`, the old piece's mask):
 * the cell planes SameCellPlanes() copied from `from`, the others built by `build(cubes,
 * first, last)`, which must fill cubes.Cells with BuildCellMask of the new input's sample
 * planes [first, last] along the axis (its own indices from 0; `cubes`: the new piece's
 * classified cubes, lattice sample 0 at cubes.Origin of that block). Along z the blocks are
 * the planes that are not copied (and one more); along x and y, whose planes are not
 * contiguous, the whole input with only the cubes whose boxes reach those planes. False (and
 * `to` untouched) when `from` does not fit the old input or nothing can be kept: build the
 * whole mask then.
 */
VTKPARCRENDERING_EXPORT bool CarryCellMask(const PieceMove& move, const Occupancy& cubes,
  const CellMask& from, CellMask& to, const std::function<void(Occupancy&, int, int)>& build);

} // namespace vtkparc

#endif
