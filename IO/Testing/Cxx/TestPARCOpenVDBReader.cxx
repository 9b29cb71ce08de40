// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
// Grids written by OpenVDB here (a level-set sphere, the fog volume made from it, scattered
// double blobs with active and inactive tiles, generated from a seed) are read back: every
// sample of the whole extent and of sub-extents equals the tree's value, origin and spacing
// follow the transform, background and active-voxel count are the grid's. The sparse cube
// ranges (from the tree) equal the dense reduction's on the densified grid, for several
// levels. Bad input (missing file, not a VDB, truncated files, unknown grid, vector grid,
// empty grid, rotated transform) is an error naming the problem.
#include "vtkPARCOpenVDBReader.h"

#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkExecutive.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPARCCubeGrid.h"
#include "vtkPointData.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkTestErrorObserver.h"

#include "PARCTestCheck.h"

#include <openvdb/io/File.h>
#include <openvdb/openvdb.h>
#include <openvdb/tools/LevelSetSphere.h>
#include <openvdb/tools/LevelSetUtil.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace
{
/// Scattered Gaussian blobs in a double grid: active voxels where the blob is > 1e-3, an
/// active tile of constant value, an inactive tile with a value that is not the background,
/// and inactive voxels with values inside leaves (all are values the reader must keep).
openvdb::DoubleGrid::Ptr MakeBlobs(unsigned seed)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto grid = openvdb::DoubleGrid::create(/*background=*/-0.25);
  grid->setName("blobs");
  auto acc = grid->getAccessor();
  for (int b = 0; b < 4; ++b)
  {
    const double cx = -20 + 50 * u(rng), cy = -10 + 40 * u(rng), cz = 5 + 30 * u(rng);
    const double r = 2 + 3 * u(rng), peak = 0.5 + 2 * u(rng);
    const int R = static_cast<int>(std::ceil(3 * r));
    for (int z = int(cz) - R; z <= int(cz) + R; ++z)
      for (int y = int(cy) - R; y <= int(cy) + R; ++y)
        for (int x = int(cx) - R; x <= int(cx) + R; ++x)
        {
          const double d2 = (x - cx) * (x - cx) + (y - cy) * (y - cy) + (z - cz) * (z - cz);
          const double v = peak * std::exp(-d2 / (2 * r * r));
          if (v > 1e-3)
          {
            acc.setValue(openvdb::Coord(x, y, z), acc.getValue(openvdb::Coord(x, y, z)) + v);
          }
        }
  }
  // An active 16^3 tile (internal-node level) and an inactive 8^3 tile valued 3.5.
  grid->tree().fill(openvdb::CoordBBox(openvdb::Coord(32, 0, 0), openvdb::Coord(47, 15, 15)), 1.75,
    /*active=*/true);
  grid->tree().fill(openvdb::CoordBBox(openvdb::Coord(-24, -16, 8), openvdb::Coord(-17, -9, 15)),
    3.5, /*active=*/false);
  // Inactive voxels with their own values inside a leaf.
  acc.setValueOff(openvdb::Coord(3, 4, 9), 7.0);
  acc.setValueOff(openvdb::Coord(-5, 2, 30), -3.0);
  // A NaN voxel: read as NaN, ignored by the cube ranges (as the dense reduction ignores it).
  acc.setValueOn(openvdb::Coord(12, 9, 21), std::numeric_limits<double>::quiet_NaN());
  // Non-uniform scale and a translation (axis-aligned): origin and spacing must follow.
  openvdb::math::Mat4d m = openvdb::math::Mat4d::identity();
  m.preScale(openvdb::Vec3d(0.5, 0.75, 1.25));
  m.postTranslate(openvdb::Vec3d(1.5, -2.0, 3.25));
  grid->setTransform(openvdb::math::Transform::createLinearTransform(m));
  return grid;
}

template <typename GridT>
int CompareValues(vtkImageData* image, const GridT& grid, const char* what)
{
  int ext[6];
  image->GetExtent(ext);
  vtkDataArray* s = image->GetPointData()->GetScalars();
  if (!s)
  {
    PARC_CHECK(false, "%s: no scalars", what);
    return 1;
  }
  auto acc = grid.getConstAccessor();
  int bad = 0;
  vtkIdType p = 0;
  for (int z = ext[4]; z <= ext[5]; ++z)
    for (int y = ext[2]; y <= ext[3]; ++y)
      for (int x = ext[0]; x <= ext[1]; ++x, ++p)
      {
        const double want = acc.getValue(openvdb::Coord(x, y, z));
        const double got = s->GetComponent(p, 0);
        if (!(got == want || (std::isnan(got) && std::isnan(want))) && bad++ < 3)
        {
          std::printf(
            "FAIL %s: sample (%d, %d, %d) = %g, the tree says %g\n", what, x, y, z, got, want);
        }
      }
  PARC_CHECK(bad == 0, "%s: %d samples differ from the tree", what, bad);
  return bad;
}

/// Read with `reader` and check that an error mentioning `expect` was reported, no crash.
void ExpectError(const std::string& file, const char* grid, const char* expect, const char* what)
{
  vtkNew<vtkPARCOpenVDBReader> reader;
  vtkNew<vtkTest::ErrorObserver> errors;
  reader->AddObserver(vtkCommand::ErrorEvent, errors);
  reader->GetExecutive()->AddObserver(vtkCommand::ErrorEvent, errors);
  reader->SetFileName(file.c_str());
  reader->SetGridName(grid);
  reader->Update();
  const std::string msg = errors->GetErrorMessage();
  PARC_CHECK(errors->GetError() && msg.find(expect) != std::string::npos,
    "%s: expected an error mentioning '%s', got '%s'", what, expect, msg.c_str());
  vtkImageData* out = reader->GetOutput();
  PARC_CHECK(out->GetNumberOfPoints() == 0 || !out->GetPointData()->GetScalars(),
    "%s: the failed read left %lld points", what, static_cast<long long>(out->GetNumberOfPoints()));
}

void CopyPrefix(const std::string& from, const std::string& to, double fraction)
{
  std::ifstream in(from, std::ios::binary);
  std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::ofstream out(to, std::ios::binary | std::ios::trunc);
  out.write(data.data(), static_cast<std::streamsize>(data.size() * fraction));
}
} // anonymous namespace

int TestPARCOpenVDBReader(int argc, char* argv[])
{
  std::string dir = ".";
  for (int i = 1; i + 1 < argc; ++i)
  {
    if (std::string(argv[i]) == "-T")
    {
      dir = argv[i + 1];
    }
  }
  openvdb::initialize();
  const std::string path = dir + "/TestPARCOpenVDBReader.vdb";

  // ---- the grids, written by OpenVDB
  auto sphere = openvdb::tools::createLevelSetSphere<openvdb::FloatGrid>(
    /*radius=*/9.0f, openvdb::Vec3f(1.0f, -2.0f, 0.5f), /*voxelSize=*/0.5f, /*halfWidth=*/3.0f);
  sphere->setName("sphere");
  auto fog = sphere->deepCopy();
  openvdb::tools::sdfToFogVolume(*fog);
  fog->setName("fog");
  auto blobs = MakeBlobs(12);
  auto velocity = openvdb::Vec3SGrid::create();
  velocity->setName("Velocity"); // sorts first: the default must skip it
  velocity->tree().setValue(openvdb::Coord(1, 2, 3), openvdb::Vec3s(1, 0, 0));
  auto empty = openvdb::FloatGrid::create(2.0f);
  empty->setName("empty");
  auto rotated = sphere->deepCopy();
  rotated->setName("rotated");
  rotated->transform().preRotate(0.3, openvdb::math::Z_AXIS);
  {
    openvdb::GridPtrVec grids{ velocity, sphere, fog, blobs, empty, rotated };
    openvdb::io::File file(path);
    file.write(grids);
    file.close();
  }

  // ---- the grid list and the default grid (the first scalar one: not "velocity")
  vtkNew<vtkPARCOpenVDBReader> reader;
  reader->SetFileName(path.c_str());
  reader->UpdateInformation();
  PARC_CHECK(reader->GetNumberOfGrids() == 6, "%d grids listed", reader->GetNumberOfGrids());
  // OpenVDB lists a file's grids by name.
  const char* names[6] = { "Velocity", "blobs", "empty", "fog", "rotated", "sphere" };
  for (int i = 0; i < 6 && i < reader->GetNumberOfGrids(); ++i)
  {
    PARC_CHECK(std::string(reader->GetGridNameByIndex(i)) == names[i], "grid %d is '%s'", i,
      reader->GetGridNameByIndex(i));
  }
  PARC_CHECK(std::string(reader->GetGridTypeByIndex(0)) == "vec3s", "type of grid 0: %s",
    reader->GetGridTypeByIndex(0));
  PARC_CHECK(reader->GetSelectedGridName() && std::string(reader->GetSelectedGridName()) == "blobs",
    "default grid: %s", reader->GetSelectedGridName() ? reader->GetSelectedGridName() : "(none)");

  // ---- every scalar grid, whole extent and sub-extents
  struct Case
  {
    const char* Name;
    openvdb::GridBase::Ptr Grid;
  };
  for (const Case& c : { Case{ "sphere", sphere }, Case{ "fog", fog }, Case{ "blobs", blobs } })
  {
    reader->SetGridName(c.Name);
    reader->Update();
    vtkImageData* out = reader->GetOutput();
    const openvdb::CoordBBox box = c.Grid->evalActiveVoxelBoundingBox();
    int ext[6];
    out->GetExtent(ext);
    for (int a = 0; a < 3; ++a)
    {
      PARC_CHECK(ext[2 * a] == box.min()[a] && ext[2 * a + 1] == box.max()[a],
        "%s: extent axis %d is [%d, %d], active box [%d, %d]", c.Name, a, ext[2 * a],
        ext[2 * a + 1], box.min()[a], box.max()[a]);
    }
    PARC_CHECK(reader->GetActiveVoxelCount() == static_cast<vtkIdType>(c.Grid->activeVoxelCount()),
      "%s: %lld active voxels, the grid has %llu", c.Name,
      static_cast<long long>(reader->GetActiveVoxelCount()),
      static_cast<unsigned long long>(c.Grid->activeVoxelCount()));
    // Origin and spacing: point (i, j, k) of the image is the world position of index (i, j, k).
    double pt[3];
    out->TransformIndexToPhysicalPoint(ext[1], ext[2], ext[5], pt);
    const openvdb::Vec3d w =
      c.Grid->transform().indexToWorld(openvdb::Vec3d(ext[1], ext[2], ext[5]));
    PARC_CHECK(std::abs(pt[0] - w[0]) < 1e-9 && std::abs(pt[1] - w[1]) < 1e-9 &&
        std::abs(pt[2] - w[2]) < 1e-9,
      "%s: corner point (%g, %g, %g), the transform says (%g, %g, %g)", c.Name, pt[0], pt[1], pt[2],
      w[0], w[1], w[2]);
    if (auto f = openvdb::gridPtrCast<openvdb::FloatGrid>(c.Grid))
    {
      PARC_CHECK(out->GetPointData()->GetScalars()->GetDataType() == VTK_FLOAT,
        "%s: scalars are %s", c.Name, out->GetPointData()->GetScalars()->GetClassName());
      PARC_CHECK(reader->GetBackgroundValue() == f->background(), "%s: background %g, grid %g",
        c.Name, reader->GetBackgroundValue(), double(f->background()));
      CompareValues(out, *f, c.Name);
    }
    else
    {
      auto d = openvdb::gridPtrCast<openvdb::DoubleGrid>(c.Grid);
      PARC_CHECK(out->GetPointData()->GetScalars()->GetDataType() == VTK_DOUBLE,
        "%s: scalars are %s", c.Name, out->GetPointData()->GetScalars()->GetClassName());
      PARC_CHECK(reader->GetBackgroundValue() == d->background(), "%s: background %g, grid %g",
        c.Name, reader->GetBackgroundValue(), d->background());
      CompareValues(out, *d, c.Name);
    }

    // Sub-extents (what one MPI rank asks for): only that box is produced, values the same.
    std::mt19937 rng(7);
    for (int trial = 0; trial < 4; ++trial)
    {
      int sub[6];
      for (int a = 0; a < 3; ++a)
      {
        std::uniform_int_distribution<int> d(box.min()[a], box.max()[a]);
        sub[2 * a] = d(rng);
        sub[2 * a + 1] = d(rng);
        if (sub[2 * a] > sub[2 * a + 1])
        {
          std::swap(sub[2 * a], sub[2 * a + 1]);
        }
      }
      // A reader of its own: a reader that already holds a larger extent does not re-execute.
      vtkNew<vtkPARCOpenVDBReader> slab;
      slab->SetFileName(path.c_str());
      slab->SetGridName(c.Name);
      slab->UpdateExtent(sub);
      vtkImageData* part = slab->GetOutput();
      int got[6];
      part->GetExtent(got);
      bool same = true;
      for (int i = 0; i < 6; ++i)
      {
        same = same && got[i] == sub[i];
      }
      PARC_CHECK(same, "%s: asked for [%d %d %d %d %d %d], got [%d %d %d %d %d %d]", c.Name, sub[0],
        sub[1], sub[2], sub[3], sub[4], sub[5], got[0], got[1], got[2], got[3], got[4], got[5]);
      const std::string what = std::string(c.Name) + " sub-extent " + std::to_string(trial);
      if (auto f = openvdb::gridPtrCast<openvdb::FloatGrid>(c.Grid))
        CompareValues(part, *f, what.c_str());
      else
        CompareValues(part, *openvdb::gridPtrCast<openvdb::DoubleGrid>(c.Grid), what.c_str());
    }

    // Sparse cube ranges (from the tree) = the dense reduction over the densified whole extent.
    reader->UpdateWholeExtent();
    vtkImageData* dense = reader->GetOutput();
    int dims[3];
    dense->GetDimensions(dims);
    for (int level = 0; level <= 5; ++level)
    {
      vtkparc::CubeLattice L = vtkparc::CubeLattice::FromLevel(dims, level);
      vtkparc::CubeRanges want;
      want.Reset(L);
      const std::array<int, 3> begin{ { 0, 0, 0 } };
      if (auto f = vtkArrayDownCast<vtkFloatArray>(dense->GetPointData()->GetScalars()))
      {
        vtkparc::SampleBlock<float> block{ f->GetPointer(0), { { 0, 0, 0 } },
          { { dims[0], dims[1], dims[2] } } };
        vtkparc::ComputeCubeRanges(block, begin, L.CubeDims, want);
      }
      else
      {
        auto d = vtkArrayDownCast<vtkDoubleArray>(dense->GetPointData()->GetScalars());
        vtkparc::SampleBlock<double> block{ d->GetPointer(0), { { 0, 0, 0 } },
          { { dims[0], dims[1], dims[2] } } };
        vtkparc::ComputeCubeRanges(block, begin, L.CubeDims, want);
      }
      vtkImageData* sparse = reader->ComputeSparseCubeRanges(level, nullptr);
      PARC_CHECK(sparse != nullptr, "%s level %d: no sparse ranges", c.Name, level);
      if (!sparse)
      {
        continue;
      }
      vtkDataArray* mins = sparse->GetPointData()->GetArray("CubeMinimum");
      vtkDataArray* maxs = sparse->GetPointData()->GetArray("CubeMaximum");
      PARC_CHECK(mins && mins->GetNumberOfTuples() == L.GetNumberOfCubes(),
        "%s level %d: %lld cube minima for %lld cubes", c.Name, level,
        static_cast<long long>(mins ? mins->GetNumberOfTuples() : -1),
        static_cast<long long>(L.GetNumberOfCubes()));
      int differ = 0;
      for (std::int64_t q = 0; mins && maxs && q < L.GetNumberOfCubes(); ++q)
      {
        if (mins->GetComponent(q, 0) != want.Minimum[q] ||
          maxs->GetComponent(q, 0) != want.Maximum[q])
        {
          if (differ++ < 3)
          {
            std::printf("FAIL %s level %d cube %lld: sparse [%g, %g], dense [%g, %g]\n", c.Name,
              level, static_cast<long long>(q), mins->GetComponent(q, 0), maxs->GetComponent(q, 0),
              want.Minimum[q], want.Maximum[q]);
          }
        }
      }
      PARC_CHECK(differ == 0, "%s level %d: %d cube ranges differ", c.Name, level, differ);
    }
  }

  // ---- bad input: a clear error naming the problem, no crash, no output
  ExpectError(dir + "/no-such-file.vdb", nullptr, "no such file", "missing file");
  {
    std::ofstream(dir + "/not-a-vdb.vdb") << "this is a text file, not an OpenVDB file\n";
  }
  ExpectError(dir + "/not-a-vdb.vdb", nullptr, "as an OpenVDB file", "not a VDB");
  ExpectError(dir, nullptr, "not a regular file", "a directory");
  ExpectError(path, "temperature", "no grid named 'temperature'", "unknown grid name");
  ExpectError(path, "Velocity", "holds vec3s values", "vector grid");
  ExpectError(path, "empty", "no active voxels", "empty grid");
  ExpectError(path, "rotated", "not an axis-aligned scale and translation", "rotated transform");
  // Two voxels 2^20 apart: the dense box (2^60 samples) cannot be allocated. An error naming
  // the size, not an abort inside VTK's allocator; the sparse ranges of a coarse lattice work.
  {
    auto far = openvdb::FloatGrid::create(0.0f);
    far->setName("far");
    far->tree().setValue(openvdb::Coord(0, 0, 0), 1.0f);
    far->tree().setValue(openvdb::Coord(1 << 20, 1 << 20, 1 << 20), 2.0f);
    const std::string farPath = dir + "/TestPARCOpenVDBReader-far.vdb";
    openvdb::io::File file(farPath);
    file.write(openvdb::GridPtrVec{ far });
    file.close();
    ExpectError(farPath, nullptr, "Cannot allocate the", "a box too large to densify");
    vtkNew<vtkPARCOpenVDBReader> r;
    r->SetFileName(farPath.c_str());
    vtkImageData* cubes = r->ComputeSparseCubeRanges(2, nullptr);
    vtkDataArray* maxs = cubes ? cubes->GetPointData()->GetArray("CubeMaximum") : nullptr;
    PARC_CHECK(maxs && maxs->GetNumberOfTuples() == 64 && maxs->GetComponent(0, 0) == 1.0 &&
        maxs->GetComponent(63, 0) == 2.0 && maxs->GetComponent(1, 0) == 0.0,
      "far grid: sparse ranges of the 4^3 lattice wrong or missing");
  }
  // A file of one grid, so that a cut lands in its leaf buffers too, not only in the list.
  const std::string single = dir + "/TestPARCOpenVDBReader-fog.vdb";
  {
    openvdb::io::File file(single);
    file.write(openvdb::GridPtrVec{ fog });
    file.close();
  }
  for (const std::string& source : { path, single })
    for (double fraction : { 0.0, 0.01, 0.2, 0.5, 0.9, 0.999 })
    {
      const std::string cut = dir + "/truncated.vdb";
      CopyPrefix(source, cut, fraction);
      vtkNew<vtkPARCOpenVDBReader> r;
      vtkNew<vtkTest::ErrorObserver> errors;
      r->AddObserver(vtkCommand::ErrorEvent, errors);
      r->GetExecutive()->AddObserver(vtkCommand::ErrorEvent, errors);
      r->SetFileName(cut.c_str());
      for (const char* g : { "sphere", "fog", "blobs" })
      {
        r->SetGridName(g);
        r->Update();
        r->ComputeSparseCubeRanges(3, nullptr);
      }
      PARC_CHECK(errors->GetError(), "truncated to %g: no error", fraction);
      const std::string msg = errors->GetErrorMessage();
      // The first error's text (the observer concatenates them all, with VTK's headers).
      const std::size_t at = msg.find("): ");
      const std::string first = at == std::string::npos ? msg : msg.substr(at + 3);
      std::printf(
        "truncated to %g of the file: %s\n", fraction, first.substr(0, first.find('\n')).c_str());
    }
  return parctest::Failures() ? EXIT_FAILURE : EXIT_SUCCESS;
}
