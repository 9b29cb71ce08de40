// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   vtkPARCSlabLayout.h
 * @brief  The PARC lattice of a whole extent cut into slabs along one axis, in plain C++.
 *
 * Everything that turns slabs into samples is computed here and nowhere else: the cube filter
 * (which piece owns which slabs, which samples it asks upstream for), the balancer (each
 * piece's extent in its table) and the ray-cast mapper (each rank's piece, the extent it
 * requests with its ghost layer, the lattice its cubes are counted and skipped on).
 *
 * The lattice is anchored at the whole extent: slab s spans the samples
 * [s c, min((s + 1) c, n - 1)] (whole-extent indices from the first sample, c the slab width
 * = the cube size along the axis, n the samples along it), so neighbouring slabs share a
 * plane of samples and a run of slabs [first, end) covers [first c, last sample of end - 1].
 */
#ifndef vtkPARCSlabLayout_h
#define vtkPARCSlabLayout_h

#include "vtkPARCFiltersModule.h" // for export macro

#include "vtkPARCCubeGrid.h" // for CubeLattice

#include <array>

namespace vtkparc
{
/**
 * The level at which the longest axis's cells form cubes of at most `cellsPerCube` cells
 * (at most 12): what "automatic" means for a level.
 */
VTKPARCFILTERS_EXPORT int AutomaticLevel(const int sampleDims[3], int cellsPerCube = 4);

/**
 * The fewest slabs per rank a parallel render's automatic lattice holds (SlabLayout::FromLevel's
 * `minimumSlabs`): a rank's cost moves by whole slabs, so with a few slabs per rank the balance
 * stays coarse whatever the cost model. Measured (bench_balance.py, 16 views, samples max/mean,
 * median): neghip's automatic 16 slabs at 8 ranks 1.66 (CUBES) and 1.55 (TERMINATION re-balanced
 * every frame); at 32 slabs 1.28 and 1.26; at 63 slabs 1.19 and 1.11. Beyond 8 per rank the
 * gains are small (CT head at 4 ranks, 14 to 28 per rank: 1.29 to 1.28, 1.12 to 1.10).
 */
constexpr int MinimumSlabsPerRank = 8;

struct VTKPARCFILTERS_EXPORT SlabLayout
{
  CubeLattice Lattice;
  std::array<int, 6> WholeExtent{ { 0, -1, 0, -1, 0, -1 } };
  int Axis = 2;

  /**
   * The layout of `wholeExtent` at `level` (< 0: AutomaticLevel) along `axis`. With an
   * automatic level, `minimumSlabs` thins the cubes along the axis (to no less than one cell)
   * until the axis holds at least that many slabs, or one per cell; the other axes keep the
   * automatic cube size. Throws std::invalid_argument for an empty extent, a bad level or an
   * axis outside 0..2.
   */
  static SlabLayout FromLevel(const int wholeExtent[6], int level, int axis, int minimumSlabs = 0);

  /// The same with explicit cells per cube (each >= 1).
  static SlabLayout FromCubeSize(const int wholeExtent[6], const int cubeSize[3], int axis);

  int GetNumberOfSlabs() const { return this->Lattice.CubeDims[this->Axis]; }
  int GetSlabWidth() const { return this->Lattice.CubeSize[this->Axis]; }

  /**
   * The samples of slabs [first, end) in whole-extent indices, widened by `ghost` samples on
   * each side along the axis and clamped to the whole extent. No slabs (first >= end): an
   * empty extent along the axis that starts where slab `first` would (clamped to the last
   * sample).
   */
  void SampleExtent(int first, int end, int ghost, int extent[6]) const;

  /**
   * The slabs [first, end) of piece `piece` of `pieces` when every piece gets as many slabs as
   * the others, to within one: [floor(p n / P), floor((p + 1) n / P)). Out of range: none.
   */
  void EvenSlabs(int piece, int pieces, int& first, int& end) const;

  bool operator==(const SlabLayout& o) const
  {
    return this->Lattice == o.Lattice && this->WholeExtent == o.WholeExtent && this->Axis == o.Axis;
  }
  bool operator!=(const SlabLayout& o) const { return !(*this == o); }
};

} // namespace vtkparc

#endif
