// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
#include "vtkPARCBrickSampling.h"

#include <algorithm>
#include <cstring>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>

namespace vtkparc
{
void BrickSampling::Prepare(const BrickStore& store, const std::array<int, 3>& origin,
  const std::array<int, 3>& dims, bool gradients)
{
  const CubeLattice& L = store.Lattice;
  for (int a = 0; a < 3; ++a)
  {
    if (dims[a] < 1 || origin[a] < 0 || origin[a] + dims[a] > L.SampleDims[a])
    {
      throw std::invalid_argument("BrickSampling: the box of " + std::to_string(dims[a]) +
        " samples from " + std::to_string(origin[a]) + " along axis " + std::to_string(a) +
        " is not inside the store's " + std::to_string(L.SampleDims[a]) + " samples");
    }
  }
  if (gradients && store.Apron < 1)
  {
    throw std::invalid_argument(
      "BrickSampling: gradients need bricks with an apron of at least 1 sample");
  }
  if (store.BrickOf.size() != static_cast<std::size_t>(L.GetNumberOfCubes()) ||
    store.UniformValue.size() != store.BrickOf.size() ||
    store.Bricks.size() % std::max<std::size_t>(store.BrickSize(), 1) != 0)
  {
    throw std::invalid_argument(
      "BrickSampling: the store's per-cube arrays do not fit its lattice");
  }
  this->Dims = dims;
  this->Stride = { { 1, store.BrickDim(0),
    static_cast<std::int64_t>(store.BrickDim(0)) * store.BrickDim(1) } };
  // The box's cubes: those of its cells (a one-sample axis: the cube of its sample).
  int first[3], count[3];
  for (int a = 0; a < 3; ++a)
  {
    const auto cubeOf = [&](int x) { return std::min(x / L.CubeSize[a], L.CubeDims[a] - 1); };
    const int lastCell = origin[a] + std::max(dims[a] - 2, 0);
    first[a] = cubeOf(origin[a]);
    count[a] = cubeOf(lastCell) - first[a] + 1;
  }
  const std::int64_t cubeStride[3] = { 1, count[0],
    static_cast<std::int64_t>(count[0]) * count[1] };
  for (int a = 0; a < 3; ++a)
  {
    this->CubeOf[a].assign(dims[a], 0);
    this->Local[a].assign(dims[a], 0);
    for (int x = 0; x < dims[a]; ++x)
    {
      // A sample as the low corner of a cell (the last sample is a corner only of the cell
      // below it, whose cube the samplers use).
      const int cell = origin[a] + std::min(x, std::max(dims[a] - 2, 0));
      const int cube = std::min(cell / L.CubeSize[a], L.CubeDims[a] - 1);
      this->CubeOf[a][x] = (cube - first[a]) * cubeStride[a];
      const int local = origin[a] + x - L.FirstSample(a, cube) + store.Apron;
      this->Local[a][x] = local * this->Stride[a];
    }
  }
  // One pointer per cube; a constant brick per distinct uniform value (by bits: -0 and 0, or
  // two NaNs, stay apart, as the dense samples keep them) and one NaN brick for cubes not loaded.
  const std::size_t brickSize = store.BrickSize();
  this->Constant.clear();
  std::map<std::uint32_t, const float*> constants;
  const auto constant = [&](float value) -> const float*
  {
    std::uint32_t bits;
    std::memcpy(&bits, &value, sizeof bits);
    auto it = constants.find(bits);
    if (it == constants.end())
    {
      this->Constant.emplace_back(brickSize, value);
      it = constants.emplace(bits, this->Constant.back().data()).first;
    }
    return it->second;
  };
  const float* notLoaded = nullptr;
  this->Cubes.assign(static_cast<std::size_t>(count[0]) * count[1] * count[2], nullptr);
  std::uint32_t lastBits = 0;
  const float* lastConstant = nullptr;
  std::size_t i = 0;
  for (int k = 0; k < count[2]; ++k)
  {
    for (int j = 0; j < count[1]; ++j)
    {
      for (int c = 0; c < count[0]; ++c, ++i)
      {
        const std::int64_t cube = L.CubeIndex(first[0] + c, first[1] + j, first[2] + k);
        const std::int32_t b = store.BrickOf[cube];
        if (b >= 0)
        {
          this->Cubes[i] = store.Bricks.data() + static_cast<std::size_t>(b) * brickSize;
        }
        else if (b == BrickStore::Uniform)
        {
          // Most uniform cubes share the background: the last value is looked up once.
          const float value = store.UniformValue[cube];
          std::uint32_t bits;
          std::memcpy(&bits, &value, sizeof bits);
          if (!lastConstant || bits != lastBits)
          {
            lastConstant = constant(value);
            lastBits = bits;
          }
          this->Cubes[i] = lastConstant;
        }
        else
        {
          if (!notLoaded)
          {
            this->Constant.emplace_back(brickSize, std::numeric_limits<float>::quiet_NaN());
            notLoaded = this->Constant.back().data();
          }
          this->Cubes[i] = notLoaded;
        }
      }
    }
  }
}

std::size_t BrickSampling::GetMemoryBytes() const
{
  std::size_t n = this->Cubes.size() * sizeof(const float*);
  for (int a = 0; a < 3; ++a)
  {
    n += (this->CubeOf[a].size() + this->Local[a].size()) * sizeof(std::int64_t);
  }
  for (const auto& c : this->Constant)
  {
    n += c.size() * sizeof(float);
  }
  return n;
}
} // namespace vtkparc
