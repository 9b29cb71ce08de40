// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   vtkPARCCubeGrid.h
 * @brief  The PARC cube lattice and its per-cube value ranges, in plain C++.
 *
 * A volume of `SampleDims` samples has `SampleDims - 1` cells along each axis. PARC cuts
 * those cells into axis-aligned cubes of `CubeSize` cells; cube `i` along an axis spans the
 * samples `[i*c, min((i+1)*c, dims-1)]`, so neighbouring cubes share their boundary samples
 * (the samples a trilinear interpolant inside either cube reads). Cubes past the end are
 * absent, so a level-L lattice can have fewer than 2^L cubes along a short axis.
 *
 * Nothing here includes VTK: the lattice, the one-pass min/max reduction and the
 * classification are unit-tested without a pipeline or a window, and shared by the cube
 * filter and the renderer.
 */
#ifndef vtkPARCCubeGrid_h
#define vtkPARCCubeGrid_h

#include "vtkPARCFiltersModule.h" // for export macro

#include <array>
#include <cstdint>
#include <utility>
#include <vector>

namespace vtkparc
{
class OpacitySupport;

/**
 * Geometry of the cube lattice over a sample grid. Indices are lattice-local: sample 0 is
 * the first sample of the whole extent.
 */
struct VTKPARCFILTERS_EXPORT CubeLattice
{
  std::array<int, 3> SampleDims{ { 1, 1, 1 } }; ///< samples along x, y, z (>= 1)
  std::array<int, 3> CubeSize{ { 1, 1, 1 } };   ///< cells per cube along each axis (>= 1)
  std::array<int, 3> CubeDims{ { 1, 1, 1 } };   ///< cubes along each axis (>= 1)

  /**
   * Level L: each axis's cells are cut into 2^L cubes of ceil(cells / 2^L) cells.
   * Throws std::invalid_argument for L outside [0, 30] or a dimension < 1.
   */
  static CubeLattice FromLevel(const int sampleDims[3], int level);

  /**
   * Explicit cells per cube along each axis, for volumes whose sides differ a lot.
   * Throws std::invalid_argument for a cube size < 1 or a dimension < 1.
   */
  static CubeLattice FromCubeSize(const int sampleDims[3], const int cubeSize[3]);

  /// First sample of cube `i` along `axis`.
  int FirstSample(int axis, int i) const { return i * this->CubeSize[axis]; }

  /// Last sample (inclusive) of cube `i` along `axis`; shared with cube `i + 1`.
  int LastSample(int axis, int i) const
  {
    const int end = (i + 1) * this->CubeSize[axis];
    const int lastCell = this->SampleDims[axis] > 1 ? this->SampleDims[axis] - 1 : 0;
    return end < lastCell ? end : lastCell;
  }

  /// Total number of cubes.
  std::int64_t GetNumberOfCubes() const
  {
    return static_cast<std::int64_t>(this->CubeDims[0]) * this->CubeDims[1] * this->CubeDims[2];
  }

  /// Flat index of cube (i, j, k), x fastest.
  std::int64_t CubeIndex(int i, int j, int k) const
  {
    return i +
      static_cast<std::int64_t>(this->CubeDims[0]) *
      (j + static_cast<std::int64_t>(this->CubeDims[1]) * k);
  }

  bool operator==(const CubeLattice& o) const
  {
    return this->SampleDims == o.SampleDims && this->CubeSize == o.CubeSize;
  }
  bool operator!=(const CubeLattice& o) const { return !(*this == o); }
};

/**
 * A block of samples in memory: `Data` points at the sample with lattice index `Offset`, the
 * block holds `Dims` samples per axis, x fastest, contiguous (VTK image layout).
 */
template <typename T>
struct SampleBlock
{
  const T* Data = nullptr;
  std::array<int, 3> Offset{ { 0, 0, 0 } };
  std::array<int, 3> Dims{ { 0, 0, 0 } };
};

/**
 * Per-cube [min, max] of the samples, stored as double. NaN samples are ignored; a cube whose
 * samples are all NaN (or that was not computed) has min = +inf, max = -inf and so is empty
 * for every classification. Integer types wider than 53 bits lose exactness in double; the
 * rounding is to nearest, so such a range can be off by one unit in the last place.
 */
struct VTKPARCFILTERS_EXPORT CubeRanges
{
  CubeLattice Lattice;
  std::vector<double> Minimum; ///< one per cube, CubeLattice::CubeIndex order
  std::vector<double> Maximum;

  /// Reset to `lattice` with every cube empty (not computed).
  void Reset(const CubeLattice& lattice);
};

/**
 * Compute the ranges of the cubes `[cubeBegin, cubeEnd)` (per axis) from `block`, in one pass
 * over the samples, threaded over cube slabs along z with vtkSMPTools. Every cube in the
 * range must lie inside the block; throws std::invalid_argument otherwise. Results do not
 * depend on the thread count (each cube's min/max is exact).
 */
template <typename T>
void ComputeCubeRanges(const SampleBlock<T>& block, const std::array<int, 3>& cubeBegin,
  const std::array<int, 3>& cubeEnd, CubeRanges& ranges);

/**
 * Classify every cube: `nonEmpty[c]` = 1 iff the cube's [min, max] meets `support`.
 * Cubes that were not computed (empty ranges) are always empty. Returns the number of
 * non-empty cubes.
 */
VTKPARCFILTERS_EXPORT std::int64_t ClassifyCubes(
  const CubeRanges& ranges, const OpacitySupport& support, std::vector<std::uint8_t>& nonEmpty);

/// Per-slab counts of non-empty cubes along `axis` (length CubeDims[axis]).
VTKPARCFILTERS_EXPORT std::vector<std::int64_t> CountSlabs(
  const CubeLattice& lattice, const std::vector<std::uint8_t>& nonEmpty, int axis);

/**
 * The one rule for which faces of the non-empty cubes bound empty space: face f of cube
 * (i, j, k), f = 0..5 for -x, +x, -y, +y, -z, +z, is a boundary face when the neighbour across
 * it is empty or outside the lattice. The renderer scan-converts exactly these faces to bound
 * its rays, and the cube filter's box output (BoundaryFacesOnly) draws them, so what a user
 * sees of the boxes is what the renderer skips to.
 *
 * Returns bit f set for each boundary face of cube (i, j, k); 0 for an empty cube. Inline: the
 * cube filter calls it for every cube, from threads.
 */
inline std::uint8_t BoundaryFaceMask(
  const CubeLattice& lattice, const std::vector<std::uint8_t>& nonEmpty, int i, int j, int k)
{
  const CubeLattice& L = lattice;
  const std::uint8_t* cube = nonEmpty.data() + L.CubeIndex(i, j, k);
  if (!*cube)
  {
    return 0;
  }
  // The neighbours by their index strides (CubeIndex), each tested inside the lattice first.
  const std::int64_t sy = L.CubeDims[0], sz = sy * L.CubeDims[1];
  const bool open[6] = { i == 0 || !cube[-1], i + 1 >= L.CubeDims[0] || !cube[1],
    j == 0 || !cube[-sy], j + 1 >= L.CubeDims[1] || !cube[sy], k == 0 || !cube[-sz],
    k + 1 >= L.CubeDims[2] || !cube[sz] };
  return static_cast<std::uint8_t>(
    open[0] | (open[1] << 1) | (open[2] << 2) | (open[3] << 3) | (open[4] << 4) | (open[5] << 5));
}

/**
 * Every boundary face (BoundaryFaceMask) as (cube index, face 0..5): cubes in CubeIndex order
 * (x fastest), faces in increasing order within a cube. (The renderer merges the same faces
 * into strips from BoundaryFaceMask itself: vtkparc::Occupancy::BuildFaces.)
 */
VTKPARCFILTERS_EXPORT std::vector<std::pair<std::int64_t, int>> BoundaryFaces(
  const CubeLattice& lattice, const std::vector<std::uint8_t>& nonEmpty);

/**
 * vtkSMPTools starts on its Sequential backend in ParaView's VTK unless the user chose one
 * with VTK_SMP_BACKEND_IN_USE. When they did not, switch to STDThread (once) so the filters
 * and the renderer actually use the cores; an explicit choice is always respected.
 */
VTKPARCFILTERS_EXPORT void EnsureThreadedSMPBackend();

} // namespace vtkparc

#endif
