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

void ComputeBrickGradientSlices(const BrickStore& store, const std::array<int, 3>& origin,
  const std::array<int, 3>& dims, const std::array<double, 3>& spacing, double lo, double hi,
  int axis, int first, int last, const int* maxBox, std::vector<double>& sliceMax, double& unit)
{
  if (store.Apron < 1)
  {
    throw std::invalid_argument("ComputeBrickGradientSlices: the bricks need an apron of 1");
  }
  if (axis < 0 || axis > 2 || first < 0 || last >= dims[axis % 3])
  {
    throw std::invalid_argument("ComputeBrickGradientSlices: slices " + std::to_string(first) +
      ".." + std::to_string(last) + " along axis " + std::to_string(axis) + " do not fit the box");
  }
  VolumeSamples<float> v;
  v.Dims = dims;
  v.Spacing = spacing;
  std::vector<double> none;
  ComputeGradientSlices(v, lo, hi, 2, 0, -1, nullptr, none, unit); // the unit only
  sliceMax.assign(static_cast<std::size_t>(std::max(last - first + 1, 0)), 0.0);
  if (first > last)
  {
    return;
  }
  // The samples measured: those of maxBox (or all) on the slices asked for.
  int box[6] = { 0, dims[0] - 1, 0, dims[1] - 1, 0, dims[2] - 1 };
  if (maxBox)
  {
    std::copy(maxBox, maxBox + 6, box);
  }
  box[2 * axis] = std::max(box[2 * axis], first);
  box[2 * axis + 1] = std::min(box[2 * axis + 1], last);
  const double perUnit = 1.0 / unit;
  BrickSampling b;
  b.Prepare(store, origin, dims, true);
  const std::array<std::int64_t, 3>& stride = b.GetStrides();
  const CubeLattice& L = store.Lattice;
  const std::size_t brickSize = store.BrickSize();
  for (std::size_t c = 0; c < store.BrickOf.size(); ++c)
  {
    const std::int32_t brick = store.BrickOf[c];
    if (brick < 0)
    {
      continue; // uniform (its differences are 0), or not loaded (see the declaration)
    }
    const int cube[3] = { static_cast<int>(c % L.CubeDims[0]),
      static_cast<int>((c / L.CubeDims[0]) % L.CubeDims[1]),
      static_cast<int>(c / (static_cast<std::size_t>(L.CubeDims[0]) * L.CubeDims[1])) };
    // The cube's samples within the measured box (box coordinates).
    int s0[3], s1[3];
    bool inside = true;
    for (int a = 0; a < 3; ++a)
    {
      s0[a] = std::max(L.FirstSample(a, cube[a]) - origin[a], box[2 * a]);
      s1[a] = std::min(L.LastSample(a, cube[a]) - origin[a], box[2 * a + 1]);
      inside = inside && s0[a] <= s1[a];
    }
    if (!inside)
    {
      continue;
    }
    const float* data = store.Bricks.data() + static_cast<std::size_t>(brick) * brickSize;
    for (int z = s0[2]; z <= s1[2]; ++z)
    {
      for (int y = s0[1]; y <= s1[1]; ++y)
      {
        for (int x = s0[0]; x <= s1[0]; ++x)
        {
          const int p[3] = { x, y, z };
          std::int64_t at = 0;
          for (int a = 0; a < 3; ++a)
          {
            at += (p[a] + origin[a] - L.FirstSample(a, cube[a]) + store.Apron) * stride[a];
          }
          // VoxelGradient in the brick (one-sided at the box's faces).
          double g[3];
          for (int a = 0; a < 3; ++a)
          {
            const int l = std::max(p[a] - 1, 0), h = std::min(p[a] + 1, dims[a] - 1);
            g[a] = GradientComponent(
              Difference(data[at + (h - p[a]) * stride[a]], data[at + (l - p[a]) * stride[a]]),
              GradientFactor((h - l) * spacing[a], perUnit));
          }
          double& slot = sliceMax[p[axis] - first];
          slot = std::max(slot, std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]));
        }
      }
    }
  }
  for (double& m : sliceMax)
  {
    m *= unit; // a power of two: exact, as the dense rule scales its maxima
  }
}

void ComputeBrickGradientMaximum(const BrickStore& store, const std::array<int, 3>& origin,
  const std::array<int, 3>& dims, const std::array<double, 3>& spacing, double lo, double hi,
  double& maxMagnitude, double& unit)
{
  std::vector<double> sliceMax;
  ComputeBrickGradientSlices(
    store, origin, dims, spacing, lo, hi, 2, 0, dims[2] - 1, nullptr, sliceMax, unit);
  maxMagnitude = 0;
  for (double m : sliceMax)
  {
    maxMagnitude = std::max(maxMagnitude, m);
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
