// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   vtkPARCCellMask.h
 * @brief  Skipping finer than a PARC cube: one bit per interpolation cell, set where a sample
 *         in the cell may have opacity > 0.
 *
 * PARC cubes bound the rays (scan conversion) and are the unit of balancing; inside a
 * non-empty cube most samples of a typical scene still fall where the transfer function is
 * zero (the cube holds the boundary of a structure). The cell mask is the second level: the
 * fast integrator locates every sample's cell anyway (trilinear needs it), so one bit test
 * there decides whether the sample is interpolated, classified and shaded at all.
 *
 * The bit of a cell is a pure function of its eight corner values and the opacity table: it
 * is clear only when every value the sampler can interpolate in the cell (the hull of the
 * corners, in the sampler's own arithmetic: offsets, float or double) maps to table entries
 * that are all zero. A cleared cell therefore only ever drops samples whose opacity is exactly
 * zero, which contribute nothing to colour, opacity or depth: the picture is bitwise the one
 * without the mask, on every rank (a cell's bit does not depend on which piece holds it).
 *
 * Bits are stored per row (y, z) of cells, each row padded to whole 64-bit words, so that
 * threads building different rows never share a word. Memory: (dims_x rounded up to 64) / 8
 * bytes per row, about 1/8 byte per voxel.
 */
#ifndef vtkPARCCellMask_h
#define vtkPARCCellMask_h

#include "vtkPARCRenderingModule.h" // for export macro

#include "vtkPARCSampling.h" // for VolumeSamples, ClassificationTables

#include <array>
#include <cstdint>
#include <vector>

namespace vtkparc
{
struct Occupancy;

struct VTKPARCRENDERING_EXPORT CellMask
{
  /// Samples of the volume the mask was built for (cells are indexed by their low corner).
  std::array<int, 3> Dims{ { 0, 0, 0 } };
  int WordsPerRow = 0;
  std::vector<std::uint64_t> Words;
  /**
   * Per cube of the lattice the mask was built with (in Occupancy::NonEmpty's order): 1 where
   * every cell that a sample in the cube falls in has its bit set. The fast integrator does not
   * test the bits of samples in runs of such cubes (on dense scenes, most non-empty cubes):
   * testing fewer bits never changes the picture, since a clear bit only drops samples of zero
   * opacity. One byte per cube (a 64th of a byte per voxel with cubes of 4^3 cells).
   */
  std::vector<std::uint8_t> FullCubes;

  bool IsEmpty() const { return this->Words.empty(); }

  /// Whether the mask was built for a volume of `dims` samples.
  bool Fits(const std::array<int, 3>& dims) const { return !this->IsEmpty() && this->Dims == dims; }

  /// The bit of the cell with low corner (x, y, z).
  bool Get(int x, int y, int z) const
  {
    const std::int64_t row = y + static_cast<std::int64_t>(this->Dims[1]) * z;
    return (this->Words[row * this->WordsPerRow + (x >> 6)] >> (x & 63)) & 1u;
  }

  /// Cells whose bit is set.
  std::int64_t CountSet() const;

  std::size_t GetMemorySize() const
  {
    return this->Words.size() * sizeof(std::uint64_t) + this->FullCubes.size();
  }
};

/**
 * Build `mask` for `volume` from the opacity table of `tables` (Opacity: raw, so the mask
 * holds for the step-corrected table and for gradient opacity, which only multiply it). Only
 * the cells in and next to the non-empty cubes of `cubes` (their lattice placed at
 * cubes.Origin) are examined; every other cell lies in empty cubes and stays clear, which is
 * exact for it too. Threaded over z with vtkSMPTools; the result does not depend on the
 * thread count. Also finds the mask's FullCubes. Returns the number of cells set.
 */
template <typename T>
std::int64_t BuildCellMask(const VolumeSamples<T>& volume, const ClassificationTables& tables,
  const Occupancy& cubes, CellMask& mask);

} // namespace vtkparc

#endif
