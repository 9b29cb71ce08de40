// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
#include "vtkPARCSlabLayout.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace vtkparc
{
namespace
{
void Dimensions(const int wholeExtent[6], int axis, int dims[3])
{
  if (axis < 0 || axis > 2)
  {
    throw std::invalid_argument("slab axis " + std::to_string(axis) + " is not 0, 1 or 2");
  }
  for (int a = 0; a < 3; ++a)
  {
    dims[a] = wholeExtent[2 * a + 1] - wholeExtent[2 * a] + 1;
    if (dims[a] < 1)
    {
      throw std::invalid_argument("the whole extent is empty");
    }
  }
}

SlabLayout Make(const int wholeExtent[6], int axis, const CubeLattice& lattice)
{
  SlabLayout layout;
  layout.Lattice = lattice;
  std::copy(wholeExtent, wholeExtent + 6, layout.WholeExtent.begin());
  layout.Axis = axis;
  return layout;
}
} // anonymous namespace

//------------------------------------------------------------------------------
int AutomaticLevel(const int sampleDims[3], int cellsPerCube)
{
  const int cells = std::max({ sampleDims[0], sampleDims[1], sampleDims[2] }) - 1;
  int level = 0;
  while (level < 12 && std::ceil(cells / std::ldexp(1.0, level)) > cellsPerCube)
  {
    ++level;
  }
  return level;
}

//------------------------------------------------------------------------------
SlabLayout SlabLayout::FromLevel(const int wholeExtent[6], int level, int axis, int minimumSlabs)
{
  int dims[3];
  Dimensions(wholeExtent, axis, dims);
  const CubeLattice lattice =
    CubeLattice::FromLevel(dims, level < 0 ? AutomaticLevel(dims) : level);
  const int cells = dims[axis] - 1;
  if (level >= 0 || lattice.CubeDims[axis] >= minimumSlabs || cells < 1)
  {
    return Make(wholeExtent, axis, lattice);
  }
  // The widest slabs that still make minimumSlabs (>= 2 here, as the lattice has a slab):
  // ceil(cells / w) >= m holds for w <= (cells - 1) / (m - 1).
  int size[3] = { lattice.CubeSize[0], lattice.CubeSize[1], lattice.CubeSize[2] };
  size[axis] = std::max(1, (cells - 1) / (minimumSlabs - 1));
  return Make(wholeExtent, axis, CubeLattice::FromCubeSize(dims, size));
}

SlabLayout SlabLayout::FromCubeSize(const int wholeExtent[6], const int cubeSize[3], int axis)
{
  int dims[3];
  Dimensions(wholeExtent, axis, dims);
  return Make(wholeExtent, axis, CubeLattice::FromCubeSize(dims, cubeSize));
}

//------------------------------------------------------------------------------
void SlabLayout::SampleExtent(int first, int end, int ghost, int extent[6]) const
{
  const int a = this->Axis;
  std::copy(this->WholeExtent.begin(), this->WholeExtent.end(), extent);
  const int lo = this->WholeExtent[2 * a], hi = this->WholeExtent[2 * a + 1];
  if (first >= end)
  {
    const long long start = static_cast<long long>(std::max(first, 0)) * this->GetSlabWidth();
    extent[2 * a] = static_cast<int>(std::min<long long>(lo + start, hi));
    extent[2 * a + 1] = extent[2 * a] - 1;
    return;
  }
  extent[2 * a] = std::min(hi, std::max(lo, lo + this->Lattice.FirstSample(a, first) - ghost));
  extent[2 * a + 1] = std::min(hi, lo + this->Lattice.LastSample(a, end - 1) + ghost);
}

//------------------------------------------------------------------------------
void SlabLayout::EvenSlabs(int piece, int pieces, int& first, int& end) const
{
  const long long n = this->GetNumberOfSlabs();
  if (pieces < 1 || piece < 0 || piece >= pieces)
  {
    first = end = 0;
    return;
  }
  first = static_cast<int>(n * piece / pieces);
  end = static_cast<int>(n * (piece + 1) / pieces);
}

} // namespace vtkparc
