// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
// The sparse brick store (Filters/vtkPARCBrickStore.h) built from OpenVDB trees
// (BuildBrickStore): for a level-set sphere, a grid of active and inactive tiles and seeded
// random blobs, cube sizes 8 (leaf-aligned) and 5 (not), aprons 0, 1 and 2, every sample of
// every cube and of its apron reads back as the tree's value; a uniform cube really is constant
// over its box; the bricks are fewer than the cubes; the memory is the bricks' and the cubes'
// and, for sparse grids (tiles, a thin shell in a large box), smaller than the dense box (for
// small grids whose band fills most cubes it is not: an apron brick is 2.6x a cube at c = 8);
// with load flags only the flagged varying cubes get bricks; releasing the tree's leaves while
// building gives the same store.
#include "vtkPARCBrickStore.h"
#include "vtkPARCSparseCubes.h"

#include "PARCTestCheck.h"

#include <openvdb/openvdb.h>
#include <openvdb/tools/LevelSetSphere.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>

namespace
{
bool Same(float a, float b)
{
  return a == b || (std::isnan(a) && std::isnan(b));
}

void Check(const openvdb::FloatGrid& grid, const char* name, int cubeSize, int apron,
  const std::vector<std::uint8_t>* load, bool sparse = false)
{
  const openvdb::CoordBBox box = grid.evalActiveVoxelBoundingBox();
  const int dims[3] = { box.dim().x(), box.dim().y(), box.dim().z() };
  const int sizes[3] = { cubeSize, cubeSize, cubeSize };
  const vtkparc::CubeLattice L = vtkparc::CubeLattice::FromCubeSize(dims, sizes);
  vtkparc::BrickStore store;
  vtkparc::BuildBrickStore(grid.tree(), box, L, apron, load, store);
  {
    // Releasing the leaves of a copy as the bricks are built: the same store, bit for bit,
    // and no leaf left.
    auto copy = grid.deepCopy();
    vtkparc::BrickStore released;
    vtkparc::BuildBrickStore(copy->tree(), box, L, apron, load, released, &copy->tree());
    const auto sameBits = [](const std::vector<float>& a, const std::vector<float>& b) {
      return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
    };
    PARC_CHECK(released.BrickOf == store.BrickOf &&
        sameBits(released.UniformValue, store.UniformValue) &&
        sameBits(released.Bricks, store.Bricks),
      "%s c=%d apron %d: the store built releasing the leaves differs", name, cubeSize, apron);
    PARC_CHECK(copy->tree().leafCount() == 0, "%s c=%d apron %d: %zu leaves not released", name,
      cubeSize, apron, static_cast<std::size_t>(copy->tree().leafCount()));
  }
  auto acc = grid.getConstAccessor();
  int wrong = 0, falseUniform = 0, uniform = 0, notLoaded = 0;
  for (int k = 0; k < L.CubeDims[2]; ++k)
    for (int j = 0; j < L.CubeDims[1]; ++j)
      for (int i = 0; i < L.CubeDims[0]; ++i)
      {
        const std::int64_t c = L.CubeIndex(i, j, k);
        const std::int32_t b = store.BrickOf[c];
        uniform += b == vtkparc::BrickStore::Uniform;
        notLoaded += b == vtkparc::BrickStore::NotLoaded;
        PARC_CHECK(b != vtkparc::BrickStore::NotLoaded || (load && !(*load)[c]),
          "%s: cube %lld not loaded though flagged", name, static_cast<long long>(c));
        if (b == vtkparc::BrickStore::NotLoaded)
        {
          continue;
        }
        bool constant = true;
        const int cube[3] = { i, j, k };
        int lo[3], hi[3];
        for (int a = 0; a < 3; ++a)
        {
          lo[a] = L.FirstSample(a, cube[a]) - apron;
          hi[a] = L.LastSample(a, cube[a]) + apron;
        }
        for (int z = lo[2]; z <= hi[2]; ++z)
          for (int y = lo[1]; y <= hi[1]; ++y)
            for (int x = lo[0]; x <= hi[0]; ++x)
            {
              auto clampTo = [&](int a, int v) { return std::max(0, std::min(v, dims[a] - 1)); };
              const float want = acc.getValue(openvdb::Coord(box.min().x() + clampTo(0, x),
                box.min().y() + clampTo(1, y), box.min().z() + clampTo(2, z)));
              const float got = store.Sample(i, j, k, x, y, z);
              if (!Same(got, want) && wrong++ < 3)
              {
                std::printf("FAIL %s c=%d apron %d: cube (%d,%d,%d) sample (%d,%d,%d) = %g, tree "
                            "%g\n",
                  name, cubeSize, apron, i, j, k, x, y, z, got, want);
              }
              if (b == vtkparc::BrickStore::Uniform && !Same(want, store.UniformValue[c]))
              {
                constant = false;
              }
            }
        falseUniform += !constant;
      }
  PARC_CHECK(
    wrong == 0, "%s c=%d apron %d: %d samples differ from the tree", name, cubeSize, apron, wrong);
  PARC_CHECK(falseUniform == 0, "%s c=%d apron %d: %d uniform cubes are not constant", name,
    cubeSize, apron, falseUniform);
  const std::int64_t cubes = L.GetNumberOfCubes();
  const double dense = static_cast<double>(dims[0]) * dims[1] * dims[2] * sizeof(float);
  PARC_CHECK(
    !sparse || (uniform > 0 && static_cast<std::int64_t>(store.GetNumberOfBricks()) < cubes),
    "%s c=%d: %zu bricks for %lld cubes, %d uniform", name, cubeSize, store.GetNumberOfBricks(),
    static_cast<long long>(cubes), uniform);
  std::printf("%s c=%d apron %d: %lld cubes, %d uniform, %zu bricks, %d not loaded; %.0f KiB "
              "(dense %.0f KiB)\n",
    name, cubeSize, apron, static_cast<long long>(cubes), uniform, store.GetNumberOfBricks(),
    notLoaded, store.GetMemoryBytes() / 1024.0, dense / 1024.0);
  // The accounting: one brick of (c + 1 + 2 apron)^3 floats per loaded varying cube, plus one
  // index and one value per cube.
  PARC_CHECK(store.GetMemoryBytes() ==
      store.GetNumberOfBricks() * store.BrickSize() * sizeof(float) +
        static_cast<std::size_t>(cubes) * (sizeof(std::int32_t) + sizeof(float)),
    "%s: memory %zu B is not the bricks' and the cubes'", name, store.GetMemoryBytes());
  if (sparse)
  {
    // Where most of the box is tiles or background, the store is smaller than the dense box.
    PARC_CHECK(store.GetMemoryBytes() < dense, "%s: the store (%zu B) is not smaller than dense",
      name, store.GetMemoryBytes());
  }
}
} // anonymous namespace

int TestPARCBrickStore(int, char*[])
{
  openvdb::initialize();
  auto sphere = openvdb::tools::createLevelSetSphere<openvdb::FloatGrid>(
    20.0f, openvdb::Vec3f(3.0f, -4.0f, 1.0f), 1.0f, 3.0f);
  auto tiles = openvdb::FloatGrid::create(-1.0f);
  tiles->tree().fill(openvdb::CoordBBox(openvdb::Coord(0), openvdb::Coord(63)), 2.0f, true);
  tiles->tree().fill(
    openvdb::CoordBBox(openvdb::Coord(64, 0, 0), openvdb::Coord(71, 7, 7)), 5.0f, false);
  tiles->tree().setValue(openvdb::Coord(40, 40, 40), 9.0f);
  tiles->tree().setValue(openvdb::Coord(-20, 30, 10), 1.0f);
  auto blobs = openvdb::FloatGrid::create(0.0f);
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> u(-30, 30);
  auto acc = blobs->getAccessor();
  for (int n = 0; n < 400; ++n)
  {
    acc.setValue(openvdb::Coord(u(rng), u(rng), u(rng)), 0.01f * (n % 97));
  }
  acc.setValue(openvdb::Coord(1, 2, 3), std::nanf(""));
  for (int cubeSize : { 8, 5 })
    for (int apron : { 0, 1, 2 })
    {
      Check(*sphere, "sphere", cubeSize, apron, nullptr);
      Check(*tiles, "tiles", cubeSize, apron, nullptr, apron <= 1);
      Check(*blobs, "blobs", cubeSize, apron, nullptr);
    }
  // A thin shell in a large box (radius 150, 1.5-voxel half width): most cubes are uniform, and
  // the store is smaller than the dense box (at radius 60 it is not yet: 1.5x).
  auto shell = openvdb::tools::createLevelSetSphere<openvdb::FloatGrid>(
    150.0f, openvdb::Vec3f(0.0f), 1.0f, 1.5f);
  Check(*shell, "shell", 8, 1, nullptr, true);
  // Load flags: every other cube.
  {
    const openvdb::CoordBBox box = sphere->evalActiveVoxelBoundingBox();
    const int dims[3] = { box.dim().x(), box.dim().y(), box.dim().z() };
    const int sizes[3] = { 8, 8, 8 };
    const vtkparc::CubeLattice L = vtkparc::CubeLattice::FromCubeSize(dims, sizes);
    std::vector<std::uint8_t> load(static_cast<std::size_t>(L.GetNumberOfCubes()));
    for (std::size_t c = 0; c < load.size(); ++c)
    {
      load[c] = c % 2;
    }
    Check(*sphere, "sphere, odd cubes loaded", 8, 1, &load);
  }
  return parctest::Failures() ? 1 : 0;
}
