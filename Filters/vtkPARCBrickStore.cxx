// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
#include "vtkPARCBrickStore.h"

#include <limits>
#include <stdexcept>

namespace vtkparc
{
void BrickStore::Reset(const CubeLattice& lattice, int apron, float value)
{
  if (apron < 0)
  {
    throw std::invalid_argument("BrickStore: the apron must be >= 0");
  }
  this->Lattice = lattice;
  this->Apron = apron;
  const std::size_t n = static_cast<std::size_t>(lattice.GetNumberOfCubes());
  this->BrickOf.assign(n, Uniform);
  this->UniformValue.assign(n, value);
  this->Bricks.clear();
}

float BrickStore::Sample(int i, int j, int k, int x, int y, int z) const
{
  const std::int64_t c = this->Lattice.CubeIndex(i, j, k);
  const std::int32_t b = this->BrickOf[c];
  if (b == Uniform)
  {
    return this->UniformValue[c];
  }
  if (b == NotLoaded)
  {
    return std::numeric_limits<float>::quiet_NaN();
  }
  const int s[3] = { x, y, z };
  const int cube[3] = { i, j, k };
  int local[3];
  for (int a = 0; a < 3; ++a)
  {
    // Clamped to the volume, as the builder filled the apron.
    const int last = this->Lattice.SampleDims[a] - 1;
    const int v = s[a] < 0 ? 0 : (s[a] > last ? last : s[a]);
    local[a] = v - this->Lattice.FirstSample(a, cube[a]) + this->Apron;
    if (local[a] < 0 || local[a] >= this->BrickDim(a))
    {
      throw std::out_of_range("BrickStore::Sample: the sample is outside the cube's brick");
    }
  }
  const float* brick = this->GetBrick(c);
  return brick[local[0] +
    static_cast<std::size_t>(this->BrickDim(0)) *
      (local[1] + static_cast<std::size_t>(this->BrickDim(1)) * local[2])];
}
} // namespace vtkparc
