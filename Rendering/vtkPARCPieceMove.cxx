// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
#include "vtkPARCPieceMove.h"

#include "vtkPARCSlabLayout.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>

namespace vtkparc
{
//------------------------------------------------------------------------------
PieceMove PieceMove::Between(const SlabLayout& layout, int oldFirst, int oldEnd,
  const int oldInput[2], int newFirst, int newEnd, const int newInput[2])
{
  PieceMove m;
  m.Axis = layout.Axis;
  m.OldFirstSlab = oldFirst;
  m.OldEndSlab = oldEnd;
  m.NewFirstSlab = newFirst;
  m.NewEndSlab = newEnd;
  m.OldFirst = oldInput[0];
  m.OldLast = oldInput[1];
  m.NewFirst = newInput[0];
  m.NewLast = newInput[1];
  int ext[6];
  const int a = layout.Axis;
  layout.SampleExtent(oldFirst, oldEnd, 0, ext);
  m.OldPieceFirst = ext[2 * a];
  m.OldPieceLast = ext[2 * a + 1];
  layout.SampleExtent(newFirst, newEnd, 0, ext);
  m.NewPieceFirst = ext[2 * a];
  m.NewPieceLast = ext[2 * a + 1];
  const std::array<int, 2> kept = m.KeptSlabs();
  if (kept[0] < kept[1])
  {
    layout.SampleExtent(kept[0], kept[1], 0, ext);
    m.KeptFirst = ext[2 * a];
    m.KeptLast = ext[2 * a + 1];
  }
  return m;
}

//------------------------------------------------------------------------------
std::array<int, 2> PieceMove::KeptSlabs() const
{
  return { { std::max(this->OldFirstSlab, this->NewFirstSlab),
    std::min(this->OldEndSlab, this->NewEndSlab) } };
}

//------------------------------------------------------------------------------
std::array<int, 2> PieceMove::SameSamples(int radius) const
{
  // A sample whose stencil, clamped, stays inside both inputs reads the same samples in both;
  // where the inputs end alike, the clamp is the same too.
  int lo = std::max(this->OldFirst, this->NewFirst);
  int hi = std::min(this->OldLast, this->NewLast);
  if (this->OldFirst != this->NewFirst)
  {
    lo += radius;
  }
  if (this->OldLast != this->NewLast)
  {
    hi -= radius;
  }
  return { { lo, hi } };
}

//------------------------------------------------------------------------------
std::array<int, 2> PieceMove::SameCellPlanes() const
{
  if (this->KeptFirst > this->KeptLast)
  {
    return { { 1, 0 } };
  }
  // Cubes outside the kept slabs end at or start from the kept samples' ends: their boxes reach
  // the cell planes up to KeptFirst (from below) and from KeptLast - 1 (from above).
  int lo = this->KeptFirst + 1, hi = this->KeptLast - 2;
  if (this->OldFirst == this->NewFirst && this->OldPieceFirst == this->NewPieceFirst)
  {
    lo = this->NewFirst; // no cube below the kept ones in either piece, the same clamp
  }
  if (this->OldLast == this->NewLast && this->OldPieceLast == this->NewPieceLast)
  {
    hi = this->NewLast - 1; // the last cell plane of both inputs
  }
  return { { lo, hi } };
}

//------------------------------------------------------------------------------
std::vector<std::array<int, 2>> PieceMove::NewOutside(const std::array<int, 2>& same) const
{
  std::vector<std::array<int, 2>> out;
  if (same[0] > same[1])
  {
    if (this->NewFirst <= this->NewLast)
    {
      out.push_back({ { this->NewFirst, this->NewLast } });
    }
    return out;
  }
  if (this->NewFirst < same[0])
  {
    out.push_back({ { this->NewFirst, std::min(same[0] - 1, this->NewLast) } });
  }
  if (same[1] < this->NewLast)
  {
    out.push_back({ { std::max(same[1] + 1, this->NewFirst), this->NewLast } });
  }
  return out;
}

//------------------------------------------------------------------------------
void CopySlices(const void* from, const std::array<int, 3>& fromDims, int fromOrigin, void* to,
  const std::array<int, 3>& toDims, int toOrigin, int axis, int first, int last,
  std::size_t elementSize)
{
  if (first > last)
  {
    return;
  }
  bool fits = axis >= 0 && axis <= 2 && first >= fromOrigin && first >= toOrigin &&
    last < fromOrigin + fromDims[axis] && last < toOrigin + toDims[axis];
  for (int a = 0; fits && a < 3; ++a)
  {
    fits = a == axis || fromDims[a] == toDims[a];
  }
  if (!fits)
  {
    throw std::invalid_argument("vtkparc::CopySlices: slices " + std::to_string(first) + ".." +
      std::to_string(last) + " along axis " + std::to_string(axis) +
      " do not lie inside both blocks, or the blocks differ off the axis");
  }
  // Below the axis, whole contiguous runs; above it, one run per outer index.
  std::size_t inner = elementSize;
  for (int a = 0; a < axis; ++a)
  {
    inner *= static_cast<std::size_t>(fromDims[a]);
  }
  std::size_t outer = 1;
  for (int a = axis + 1; a < 3; ++a)
  {
    outer *= static_cast<std::size_t>(fromDims[a]);
  }
  const std::size_t count = static_cast<std::size_t>(last - first + 1) * inner;
  const auto* src = static_cast<const unsigned char*>(from);
  auto* dst = static_cast<unsigned char*>(to);
  for (std::size_t o = 0; o < outer; ++o)
  {
    unsigned char* d = dst + (o * toDims[axis] + (first - toOrigin)) * inner;
    const unsigned char* c = src + (o * fromDims[axis] + (first - fromOrigin)) * inner;
    if (d != c)
    {
      std::memmove(d, c, count);
    }
  }
}

//------------------------------------------------------------------------------
namespace
{
// The new piece's per-cube values: where both lattices are the pieces' (the old one's slabs,
// the same cubes across the axis) and the pieces share slabs, copy(first, last) copies the
// kept cube slabs [first, last] (whole-lattice indices); compute(begin, end) fills the others
// (the new lattice's cube slabs [begin, end)). `fromFilled`: whether the old values are there.
void CarryCubeSlabs(const PieceMove& move, const CubeLattice& from, bool fromFilled,
  const CubeLattice& to, const std::function<void(int, int)>& copy,
  const std::function<void(int, int)>& compute)
{
  const int a = move.Axis;
  const int slabs = move.NewEndSlab - move.NewFirstSlab;
  std::array<int, 2> kept = move.KeptSlabs();
  bool fits = fromFilled && from.CubeDims[a] == move.OldEndSlab - move.OldFirstSlab &&
    to.CubeDims[a] == slabs;
  for (int b = 0; fits && b < 3; ++b)
  {
    fits = b == a || from.CubeDims[b] == to.CubeDims[b];
  }
  if (!fits || kept[0] >= kept[1])
  {
    if (slabs > 0)
    {
      compute(0, slabs);
    }
    return;
  }
  copy(kept[0], kept[1] - 1);
  if (kept[0] > move.NewFirstSlab)
  {
    compute(0, kept[0] - move.NewFirstSlab);
  }
  if (kept[1] < move.NewEndSlab)
  {
    compute(kept[1] - move.NewFirstSlab, slabs);
  }
}
} // anonymous namespace

void CarryCubeRanges(const PieceMove& move, const CubeRanges& from, CubeRanges& to,
  const std::function<void(int, int)>& compute)
{
  const bool filled =
    from.Minimum.size() == static_cast<std::size_t>(from.Lattice.GetNumberOfCubes()) &&
    to.Minimum.size() == static_cast<std::size_t>(to.Lattice.GetNumberOfCubes());
  CarryCubeSlabs(
    move, from.Lattice, filled, to.Lattice,
    [&](int first, int last)
    {
      CopySlices(from.Minimum.data(), from.Lattice.CubeDims, move.OldFirstSlab, to.Minimum.data(),
        to.Lattice.CubeDims, move.NewFirstSlab, move.Axis, first, last, sizeof(double));
      CopySlices(from.Maximum.data(), from.Lattice.CubeDims, move.OldFirstSlab, to.Maximum.data(),
        to.Lattice.CubeDims, move.NewFirstSlab, move.Axis, first, last, sizeof(double));
    },
    compute);
}

//------------------------------------------------------------------------------
void CarryCubeValues(const PieceMove& move, const CubeLattice& fromLattice,
  const std::vector<float>& from, const CubeLattice& toLattice, std::vector<float>& to,
  const std::function<void(int, int)>& compute)
{
  to.assign(static_cast<std::size_t>(toLattice.GetNumberOfCubes()), 0.0f);
  const bool filled = from.size() == static_cast<std::size_t>(fromLattice.GetNumberOfCubes());
  CarryCubeSlabs(
    move, fromLattice, filled, toLattice,
    [&](int first, int last)
    {
      CopySlices(from.data(), fromLattice.CubeDims, move.OldFirstSlab, to.data(),
        toLattice.CubeDims, move.NewFirstSlab, move.Axis, first, last, sizeof(float));
    },
    compute);
}

//------------------------------------------------------------------------------
void CarryGradients(const PieceMove& move, const float* from,
  const std::vector<double>& fromSliceMax, const std::array<int, 3>& fromDims, float* to,
  std::vector<double>& toSliceMax, const std::array<int, 3>& toDims, std::size_t voxelBytes,
  const std::function<void(int, int)>& compute)
{
  const int a = move.Axis;
  std::array<int, 2> same = move.SameSamples(1);
  if (fromDims[a] != move.OldLast - move.OldFirst + 1 ||
    toDims[a] != move.NewLast - move.NewFirst + 1 ||
    fromSliceMax.size() != static_cast<std::size_t>(fromDims[a]) ||
    toSliceMax.size() != static_cast<std::size_t>(toDims[a]) || (to && !from))
  {
    same = { { 1, 0 } }; // nothing that fits to copy from: compute it all
  }
  if (same[0] <= same[1])
  {
    if (to)
    {
      CopySlices(
        from, fromDims, move.OldFirst, to, toDims, move.NewFirst, a, same[0], same[1], voxelBytes);
    }
    std::array<int, 3> fromLine{ { 1, 1, 1 } }, toLine{ { 1, 1, 1 } };
    fromLine[a] = fromDims[a];
    toLine[a] = toDims[a];
    CopySlices(fromSliceMax.data(), fromLine, move.OldFirst, toSliceMax.data(), toLine,
      move.NewFirst, a, same[0], same[1], sizeof(double));
  }
  for (const std::array<int, 2>& r : move.NewOutside(same))
  {
    compute(r[0] - move.NewFirst, r[1] - move.NewFirst);
  }
}

//------------------------------------------------------------------------------
bool CarryCellMask(const PieceMove& move, const Occupancy& cubes, const CellMask& from,
  CellMask& to, const std::function<void(Occupancy&, int, int)>& build)
{
  const int a = move.Axis;
  const std::array<int, 2> same = move.SameCellPlanes();
  const int samples = move.NewLast - move.NewFirst + 1;
  if (same[0] > same[1] || from.IsEmpty() || from.Dims[a] != move.OldLast - move.OldFirst + 1 ||
    cubes.NonEmpty.size() != static_cast<std::size_t>(cubes.Lattice.GetNumberOfCubes()) ||
    samples < 2)
  {
    return false;
  }
  // The cell planes that are not copied (whole-extent indices; the last sample has none).
  std::vector<std::array<int, 2>> rebuild;
  if (move.NewFirst < same[0])
  {
    rebuild.push_back({ { move.NewFirst, same[0] - 1 } });
  }
  if (same[1] < move.NewLast - 1)
  {
    rebuild.push_back({ { same[1] + 1, move.NewLast - 1 } });
  }
  CellMask mask;
  if (a == 2)
  {
    // Each run of planes from its own block of sample planes (one more than its cell planes),
    // every cube placed in it: a box outside it is clamped away, one across its ends is
    // clamped to it, so its cells are examined as in the whole input.
    mask.Dims = from.Dims;
    mask.Dims[2] = samples;
    mask.WordsPerRow = from.WordsPerRow;
    const std::size_t plane = static_cast<std::size_t>(mask.Dims[1]) * mask.WordsPerRow;
    mask.Words.assign(plane * samples, 0);
    for (const std::array<int, 2>& r : rebuild)
    {
      const int first = r[0] - move.NewFirst, last = r[1] + 1 - move.NewFirst;
      Occupancy part;
      part.Lattice = cubes.Lattice;
      part.Origin = cubes.Origin;
      part.Origin[2] -= first;
      part.NonEmpty = cubes.NonEmpty;
      build(part, first, last);
      if (part.Cells.IsEmpty())
      {
        to = CellMask(); // the whole build is empty too: it fails for the same tables alike
        return true;
      }
      if (part.Cells.WordsPerRow != mask.WordsPerRow || part.Cells.Dims[2] != last - first + 1)
      {
        return false;
      }
      std::copy(part.Cells.Words.begin(), part.Cells.Words.begin() + plane * (last - first),
        mask.Words.begin() + plane * first);
    }
  }
  else
  {
    // Only the cubes whose boxes (one cell plane beyond the cube on either side, in the new
    // input's indices from cubes.Origin) reach a plane that is not copied take part.
    const CubeLattice& L = cubes.Lattice;
    std::vector<std::uint8_t> reaches(static_cast<std::size_t>(L.CubeDims[a]), 0);
    for (int k = 0; k < L.CubeDims[a]; ++k)
    {
      const int lo = move.NewFirst + cubes.Origin[a] + L.FirstSample(a, k) - 1;
      const int hi = move.NewFirst + cubes.Origin[a] + L.LastSample(a, k);
      reaches[k] = lo < same[0] || hi > same[1];
    }
    Occupancy part;
    part.Lattice = L;
    part.Origin = cubes.Origin;
    part.NonEmpty = cubes.NonEmpty;
    for (int k = 0; k < L.CubeDims[2]; ++k)
    {
      for (int j = 0; j < L.CubeDims[1]; ++j)
      {
        for (int i = 0; i < L.CubeDims[0]; ++i)
        {
          const int c[3] = { i, j, k };
          if (!reaches[c[a]])
          {
            part.NonEmpty[L.CubeIndex(i, j, k)] = 0;
          }
        }
      }
    }
    build(part, 0, samples - 1);
    mask = std::move(part.Cells);
    if (mask.IsEmpty())
    {
      to = mask; // the whole build is empty too: it fails for the same tables and data alike
      return true;
    }
  }
  bool fits = mask.Dims[a] == samples;
  for (int b = 0; fits && b < 3; ++b)
  {
    fits = b == a || mask.Dims[b] == from.Dims[b];
  }
  if (!fits)
  {
    return false;
  }
  if (a > 0)
  {
    // Rows (y, z) of WordsPerRow words: whole rows move.
    const std::array<int, 3> fromRows{ { 1, from.Dims[1], from.Dims[2] } };
    const std::array<int, 3> toRows{ { 1, mask.Dims[1], mask.Dims[2] } };
    CopySlices(from.Words.data(), fromRows, move.OldFirst, mask.Words.data(), toRows, move.NewFirst,
      a, same[0], same[1], sizeof(std::uint64_t) * mask.WordsPerRow);
  }
  else
  {
    // Along x the bits of each row shift.
    for (int z = 0; z < mask.Dims[2]; ++z)
    {
      for (int y = 0; y < mask.Dims[1]; ++y)
      {
        const std::size_t row = y + static_cast<std::size_t>(mask.Dims[1]) * z;
        std::uint64_t* dst = mask.Words.data() + row * mask.WordsPerRow;
        for (int x = same[0]; x <= same[1]; ++x)
        {
          const int xn = x - move.NewFirst;
          const std::uint64_t bit = std::uint64_t(1) << (xn & 63);
          if (from.Get(x - move.OldFirst, y, z))
          {
            dst[xn >> 6] |= bit;
          }
          else
          {
            dst[xn >> 6] &= ~bit;
          }
        }
      }
    }
  }
  to = std::move(mask);
  return true;
}

} // namespace vtkparc
