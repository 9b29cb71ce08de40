// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
// The fast integrator on a sparse brick store (CastRaysSparse, vtkPARCBrickSampling.h) gives
// the picture, depth and counts of CastRays on the dense samples, bit for bit: seeded random
// sparse grids (a few blobs, a constant tile, a background that some transfer functions make
// visible), random tables, shaded and unshaded, trilinear and nearest, skipping on, random
// cameras, cube sizes that do and do not divide the volume, stores with every varying cube
// loaded or only the non-empty ones, and boxes that are a slab of the lattice (a rank's piece).
#include "PARCTestCheck.h"
#include "PARCTestGeometry.h"
#include "vtkPARCBrickSampling.h"
#include "vtkPARCBrickStore.h"
#include "vtkPARCCubeGrid.h"
#include "vtkPARCOpacitySupport.h"
#include "vtkPARCRayCaster.h"

#include "vtkSMPTools.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <vector>

namespace
{
using namespace vtkparc;
using parctest::MakeGeometry;

std::size_t At(const std::array<int, 3>& d, int x, int y, int z)
{
  return x + static_cast<std::size_t>(d[0]) * (y + static_cast<std::size_t>(d[1]) * z);
}

// A sparse grid: `background` everywhere but in a few Gaussian blobs (cut off to the exact
// background beyond 3 sigma, so far cubes are uniform) and one box of a constant tile value.
std::vector<float> MakeSparseGrid(
  const std::array<int, 3>& d, float background, float tile, std::mt19937& rng)
{
  std::vector<float> v(static_cast<std::size_t>(d[0]) * d[1] * d[2], background);
  std::uniform_real_distribution<double> u(0, 1);
  int t0[3], t1[3];
  for (int a = 0; a < 3; ++a)
  {
    t0[a] = static_cast<int>(u(rng) * d[a] * 0.7);
    t1[a] = std::min(d[a] - 1, t0[a] + 4 + static_cast<int>(u(rng) * d[a] * 0.3));
  }
  for (int z = t0[2]; z <= t1[2]; ++z)
  {
    for (int y = t0[1]; y <= t1[1]; ++y)
    {
      for (int x = t0[0]; x <= t1[0]; ++x)
      {
        v[At(d, x, y, z)] = tile;
      }
    }
  }
  const int blobs = 2 + static_cast<int>(rng() % 3);
  for (int b = 0; b < blobs; ++b)
  {
    const double c[3] = { u(rng) * d[0], u(rng) * d[1], u(rng) * d[2] };
    const double sigma = 1.5 + 3 * u(rng), peak = 0.3 + 0.7 * u(rng);
    const int r = static_cast<int>(std::ceil(3 * sigma));
    for (int z = std::max(0, static_cast<int>(c[2]) - r);
         z <= std::min(d[2] - 1, static_cast<int>(c[2]) + r); ++z)
    {
      for (int y = std::max(0, static_cast<int>(c[1]) - r);
           y <= std::min(d[1] - 1, static_cast<int>(c[1]) + r); ++y)
      {
        for (int x = std::max(0, static_cast<int>(c[0]) - r);
             x <= std::min(d[0] - 1, static_cast<int>(c[0]) + r); ++x)
        {
          const double r2 =
            (x - c[0]) * (x - c[0]) + (y - c[1]) * (y - c[1]) + (z - c[2]) * (z - c[2]);
          if (r2 < 9 * sigma * sigma)
          {
            float& s = v[At(d, x, y, z)];
            s = static_cast<float>(s + peak * std::exp(-r2 / (2 * sigma * sigma)));
          }
        }
      }
    }
  }
  return v;
}

// The brick store of dense samples: a cube whose samples and apron (clamped to the volume) all
// have one bit pattern is uniform, any other a brick, unless `load` says it is not needed.
void StoreFromDense(const std::vector<float>& v, const CubeLattice& L, int apron,
  const std::vector<std::uint8_t>* load, BrickStore& store)
{
  store.Reset(L, apron, 0.0f);
  const std::array<int, 3>& d = L.SampleDims;
  const int bd[3] = { store.BrickDim(0), store.BrickDim(1), store.BrickDim(2) };
  std::vector<float> brick(store.BrickSize());
  for (int k = 0; k < L.CubeDims[2]; ++k)
  {
    for (int j = 0; j < L.CubeDims[1]; ++j)
    {
      for (int i = 0; i < L.CubeDims[0]; ++i)
      {
        const int cube[3] = { i, j, k };
        std::size_t n = 0;
        for (int z = 0; z < bd[2]; ++z)
        {
          for (int y = 0; y < bd[1]; ++y)
          {
            for (int x = 0; x < bd[0]; ++x)
            {
              const int l[3] = { x, y, z };
              int s[3];
              for (int a = 0; a < 3; ++a)
              {
                s[a] = std::min(std::max(L.FirstSample(a, cube[a]) + l[a] - apron, 0), d[a] - 1);
              }
              brick[n++] = v[At(d, s[0], s[1], s[2])];
            }
          }
        }
        const std::int64_t c = L.CubeIndex(i, j, k);
        const bool uniform = std::all_of(brick.begin(), brick.end(),
          [&](float x) { return std::memcmp(&x, &brick[0], sizeof x) == 0; });
        if (uniform)
        {
          store.UniformValue[c] = brick[0];
        }
        else if (load && !(*load)[c])
        {
          store.BrickOf[c] = BrickStore::NotLoaded;
        }
        else
        {
          store.BrickOf[c] = static_cast<std::int32_t>(store.GetNumberOfBricks());
          store.Bricks.insert(store.Bricks.end(), brick.begin(), brick.end());
        }
      }
    }
  }
}

// Random tables over [lo, hi]: 1-4 bands, some one entry wide; with `showBackground` an
// opacity at the background's entry, so the uniform background cubes are non-empty.
void RandomTables(ClassificationTables& t, double lo, double hi, float background, float tile,
  bool showBackground, std::mt19937& rng, double step)
{
  std::uniform_real_distribution<double> u(0, 1);
  t.ScalarMin = lo;
  t.ScalarMax = hi;
  t.Size = 128 + static_cast<int>(rng() % 300);
  t.Opacity.assign(t.Size, 0.0f);
  t.Color.assign(3 * t.Size, 0.0f);
  const auto entry = [&](double v)
  { return static_cast<int>(std::lround((v - lo) / (hi - lo) * (t.Size - 1))); };
  const int bands = 1 + static_cast<int>(rng() % 4);
  for (int b = 0; b < bands; ++b)
  {
    // The first band on the tile's value or in the blobs' values, so something is visible.
    const int above = entry(background) + 2;
    const int c = b == 0 && u(rng) < 0.4
      ? entry(tile)
      : above + static_cast<int>(u(rng) * (b == 0 ? t.Size / 3 : t.Size - above));
    const int w = u(rng) < 0.3 ? 0 : 1 + static_cast<int>(u(rng) * t.Size / 8);
    const double peak = 0.05 + 0.9 * u(rng);
    for (int i = std::max(0, c - w); i <= std::min(t.Size - 1, c + w); ++i)
    {
      t.Opacity[i] = std::max(t.Opacity[i], static_cast<float>(peak));
    }
  }
  if (showBackground)
  {
    t.Opacity[entry(background)] = static_cast<float>(0.01 + 0.05 * u(rng));
  }
  for (int ch = 0; ch < 3; ++ch)
  {
    const double c0 = u(rng), c1 = u(rng);
    for (int i = 0; i < t.Size; ++i)
    {
      t.Color[3 * i + ch] = static_cast<float>(c0 + (c1 - c0) * i / (t.Size - 1.0));
    }
  }
  t.GradientOpacity.clear();
  t.CorrectForStep(step, 1.0);
}

double MaxDifference(const std::vector<float>& a, const std::vector<float>& b)
{
  double m = a.size() == b.size() ? 0 : INFINITY;
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i)
  {
    m = std::max(m, static_cast<double>(std::fabs(a[i] - b[i])));
  }
  return m;
}

bool Same(const CastStatistics& a, const CastStatistics& b)
{
  return a.Rays == b.Rays && a.Samples == b.Samples && a.VisibleSamples == b.VisibleSamples &&
    a.EarlyTerminated == b.EarlyTerminated && a.SamplePositions == b.SamplePositions;
}

void TestSparseEqualsDense()
{
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> u(0, 1);
  int cases = 0, visibleCases = 0, visibleBackground = 0, loadedOnly = 0, slabs = 0, shaded = 0,
      nearest = 0;
  for (int round = 0; round < 12; ++round)
  {
    const std::array<int, 3> d = { { 30 + static_cast<int>(rng() % 15),
      26 + static_cast<int>(rng() % 15), 28 + static_cast<int>(rng() % 15) } };
    const float background = static_cast<float>(u(rng) * 0.2);
    const float tile = static_cast<float>(0.3 + 0.5 * u(rng));
    const std::vector<float> grid = MakeSparseGrid(d, background, tile, rng);
    const int sizes[3] = { 4, 5, 8 };
    const int c = sizes[round % 3];
    const int cubeSize[3] = { c, c, c };
    const CubeLattice L = CubeLattice::FromCubeSize(d.data(), cubeSize);
    const double step = 0.4 + 0.5 * u(rng);

    ClassificationTables tables;
    const bool showBackground = round % 3 == 1;
    RandomTables(tables, 0.0, 2.0, background, tile, showBackground, rng, step);
    CubeRanges ranges;
    ranges.Reset(L);
    SampleBlock<float> block;
    block.Data = grid.data();
    block.Dims = d;
    ComputeCubeRanges(block, { { 0, 0, 0 } }, L.CubeDims, ranges);
    Occupancy occ;
    occ.Lattice = L;
    ClassifyCubes(ranges,
      OpacitySupport::FromTable(tables.Opacity.data(), tables.Size, tables.ScalarMin,
        (tables.ScalarMax - tables.ScalarMin) / (tables.Size - 1)),
      occ.NonEmpty);
    occ.BuildFaces();
    const bool onlyNonEmpty = round % 2 == 1;
    BrickStore store;
    StoreFromDense(grid, L, 1, onlyNonEmpty ? &occ.NonEmpty : nullptr, store);
    std::int64_t roundVisible = 0;
    const std::size_t uniformCubes = static_cast<std::size_t>(
      std::count(store.BrickOf.begin(), store.BrickOf.end(), BrickStore::Uniform));
    PARC_CHECK(uniformCubes > 0 && store.GetNumberOfBricks() > 0,
      "round %d: the grid should have uniform and varying cubes (%zu uniform, %zu bricks)", round,
      uniformCubes, store.GetNumberOfBricks());

    // The whole lattice, and a slab of it as a rank holds it (its own planes and a ghost layer).
    for (int piece = 0; piece < 2; ++piece)
    {
      std::array<int, 3> origin = { { 0, 0, 0 } }, dims = d;
      if (piece == 1)
      {
        origin[2] = 1 + static_cast<int>(rng() % (d[2] / 3));
        dims[2] = d[2] / 2;
      }
      std::vector<float> dense(static_cast<std::size_t>(dims[0]) * dims[1] * dims[2]);
      for (int z = 0; z < dims[2]; ++z)
      {
        for (int y = 0; y < dims[1]; ++y)
        {
          for (int x = 0; x < dims[0]; ++x)
          {
            dense[At(dims, x, y, z)] = grid[At(d, x + origin[0], y + origin[1], z + origin[2])];
          }
        }
      }
      Occupancy pieceOcc = occ;
      for (int a = 0; a < 3; ++a)
      {
        pieceOcc.Origin[a] = -origin[a];
      }
      BrickSampling bricks;
      bricks.Prepare(store, origin, dims, true);
      slabs += piece;
      for (int variant = 0; variant < 4; ++variant)
      {
        const bool shade = variant & 1, linear = !(variant & 2);
        VolumeSamples<float> volume;
        volume.Data = dense.data();
        volume.Dims = dims;
        volume.Linear = linear;
        volume.Spacing = { { 0.8 + 0.4 * u(rng), 0.8 + 0.4 * u(rng), 0.8 + 0.4 * u(rng) } };
        ShadingParameters shading;
        ClassificationTables t = tables;
        if (shade)
        {
          shading.Enabled = true;
          double l[3] = { u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5 };
          const double n = std::sqrt(l[0] * l[0] + l[1] * l[1] + l[2] * l[2]);
          shading.LightDirection = { { l[0] / n, l[1] / n, l[2] / n } };
          std::vector<float> none;
          double maxMagnitude = 0, unit = 1;
          ComputeGradients(volume, none, maxMagnitude, unit, nullptr, false);
          volume.GradientUnit = unit;
          volume.GradientAtSamples = true;
          if (round % 2 == 0)
          {
            t.GradientOpacity.assign(64, 0.0f);
            for (int i = 0; i < 64; ++i)
            {
              t.GradientOpacity[i] = std::min(1.0f, 0.2f + i / 30.0f);
            }
            t.GradientMax = maxMagnitude;
          }
        }
        for (int view = 0; view < 3; ++view)
        {
          const double target[3] = { dims[0] * (0.3 + 0.4 * u(rng)), dims[1] * (0.3 + 0.4 * u(rng)),
            dims[2] * (0.3 + 0.4 * u(rng)) };
          const double theta = 2 * M_PI * u(rng), phi = M_PI * (u(rng) - 0.5);
          const double r = 70 + 30 * u(rng);
          const double eye[3] = { target[0] + r * std::cos(theta) * std::cos(phi),
            target[1] + r * std::sin(phi), target[2] + r * std::sin(theta) * std::cos(phi) };
          const RayGeometry g = MakeGeometry(u(rng) < 0.6, eye, target, 40);
          RayBounds bounds;
          ScanConvert(pieceOcc, g, bounds);
          CastOptions options;
          options.SampleDistance = step;
          std::vector<float> a, b, da, db;
          CastStatistics sa, sb;
          CastRays(volume, t, shading, pieceOcc, &bounds, g, options, nullptr, a, da, sa);
          CastRaysSparse(
            bricks, volume, t, shading, pieceOcc, &bounds, g, options, nullptr, b, db, sb);
          ++cases;
          PARC_CHECK(a == b && da == db && Same(sa, sb),
            "round %d piece %d %s %s view %d: sparse differs from dense (max %g; visible %lld vs "
            "%lld, samples %lld vs %lld)",
            round, piece, shade ? "shaded" : "unshaded", linear ? "trilinear" : "nearest", view,
            MaxDifference(a, b), static_cast<long long>(sa.VisibleSamples),
            static_cast<long long>(sb.VisibleSamples), static_cast<long long>(sa.Samples),
            static_cast<long long>(sb.Samples));
          visibleCases += sa.VisibleSamples > 0 ? 1 : 0;
          roundVisible += piece == 0 ? sa.VisibleSamples : 0;
          // The baseline instruction set's copy of the passes gives the same bits.
          options.BaselineInstructionsOnly = true;
          std::vector<float> c0, dc;
          CastStatistics sc;
          CastRaysSparse(
            bricks, volume, t, shading, pieceOcc, &bounds, g, options, nullptr, c0, dc, sc);
          PARC_CHECK(c0 == b && dc == db, "round %d: baseline and AVX2 sparse casts differ (%g)",
            round, MaxDifference(c0, b));
          shaded += shade;
          nearest += !linear;
          visibleBackground += showBackground;
          loadedOnly += onlyNonEmpty;
        }
      }
    }
    PARC_CHECK(roundVisible > 0, "round %d: nothing visible in the whole volume", round);
    // A visible background makes the uniform background cubes non-empty: the sparse path
    // must render them (not assume inactive space empty).
    if (showBackground)
    {
      const std::int64_t bgCube = [&]
      {
        for (std::size_t i = 0; i < store.BrickOf.size(); ++i)
        {
          if (store.BrickOf[i] == BrickStore::Uniform && store.UniformValue[i] == background)
          {
            return static_cast<std::int64_t>(i);
          }
        }
        return static_cast<std::int64_t>(-1);
      }();
      PARC_CHECK(bgCube >= 0 && occ.NonEmpty[bgCube],
        "round %d: the visible background's cubes are not classified non-empty", round);
    }
  }
  // Most casts must see something, or equality would be cheap.
  PARC_CHECK(
    4 * visibleCases >= 3 * cases, "only %d of %d casts see anything", visibleCases, cases);
  std::printf("%d sparse casts (%d shaded, %d nearest, %d with a visible background, %d with only "
              "the non-empty cubes loaded, %d of slabs) compared with the dense ones\n",
    cases, shaded, nearest, visibleBackground, loadedOnly, 12 * slabs);
}

// Bad input is an exception naming the problem, not a crash.
void TestSparseErrors()
{
  const int dims[3] = { 10, 10, 10 }, c[3] = { 4, 4, 4 };
  BrickStore store;
  store.Reset(CubeLattice::FromCubeSize(dims, c), 0, 1.0f);
  BrickSampling bricks;
  int thrown = 0;
  try
  {
    bricks.Prepare(store, { { 0, 0, 0 } }, { { 10, 10, 10 } }, true); // gradients, apron 0
  }
  catch (const std::invalid_argument&)
  {
    ++thrown;
  }
  try
  {
    bricks.Prepare(store, { { 2, 0, 0 } }, { { 10, 10, 10 } }, false); // past the lattice
  }
  catch (const std::invalid_argument&)
  {
    ++thrown;
  }
  PARC_CHECK(thrown == 2, "%d of 2 bad boxes refused", thrown);
  bricks.Prepare(store, { { 0, 0, 0 } }, { { 10, 10, 10 } }, false);
  PARC_CHECK(bricks.GetNumberOfConstantBricks() == 1,
    "a store of one value needs one constant brick, got %zu", bricks.GetNumberOfConstantBricks());
}
// ComputeBrickGradientSlices (a rank's gradient maxima from its bricks) equals the dense
// ComputeGradientSlices of the same box, bit for bit: per slice along each axis, over a random
// box of owned samples (a slab without its ghost layers, or any box), in the unit of a given
// range, on boxes that are the whole lattice or a slab of it with ghost layers.
void TestBrickGradientSlices()
{
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> u(0, 1);
  int cases = 0;
  for (int round = 0; round < 24; ++round)
  {
    const std::array<int, 3> d = { { 20 + static_cast<int>(rng() % 12),
      18 + static_cast<int>(rng() % 12), 19 + static_cast<int>(rng() % 12) } };
    const float background = static_cast<float>(u(rng) * 0.2);
    const std::vector<float> grid = MakeSparseGrid(d, background, 0.5f, rng);
    const int c = 3 + round % 6;
    const int cubeSize[3] = { c, c, c };
    BrickStore store;
    StoreFromDense(grid, CubeLattice::FromCubeSize(d.data(), cubeSize), 1, nullptr, store);
    const int axis = round % 3;
    std::array<int, 3> origin = { { 0, 0, 0 } }, dims = d;
    if (round % 2)
    {
      origin[axis] = static_cast<int>(rng() % (d[axis] / 3));
      dims[axis] = d[axis] / 2;
    }
    std::vector<float> dense(static_cast<std::size_t>(dims[0]) * dims[1] * dims[2]);
    for (int z = 0; z < dims[2]; ++z)
      for (int y = 0; y < dims[1]; ++y)
        for (int x = 0; x < dims[0]; ++x)
        {
          dense[At(dims, x, y, z)] = grid[At(d, x + origin[0], y + origin[1], z + origin[2])];
        }
    VolumeSamples<float> volume;
    volume.Data = dense.data();
    volume.Dims = dims;
    volume.Spacing = { { 0.7 + 0.6 * u(rng), 0.7 + 0.6 * u(rng), 0.7 + 0.6 * u(rng) } };
    // The range of the whole volume, wider than the box's: the unit every rank takes.
    const double lo = background - u(rng), hi = 2.0 + 3 * u(rng);
    int box[6];
    for (int a = 0; a < 3; ++a)
    {
      box[2 * a] = a == axis ? 1 : static_cast<int>(rng() % 3);
      box[2 * a + 1] = dims[a] - 1 - (a == axis ? 1 : static_cast<int>(rng() % 3));
    }
    const int first = static_cast<int>(rng() % 3),
              last = dims[axis] - 1 - static_cast<int>(rng() % 3);
    for (int withBox = 0; withBox < 2; ++withBox)
    {
      std::vector<double> want, got;
      double unitWant = 0, unitGot = 0;
      ComputeGradientSlices(
        volume, lo, hi, axis, first, last, nullptr, want, unitWant, withBox ? box : nullptr);
      ComputeBrickGradientSlices(store, origin, dims, volume.Spacing, lo, hi, axis, first, last,
        withBox ? box : nullptr, got, unitGot);
      double most = 0;
      for (double m : want)
      {
        most = std::max(most, m);
      }
      PARC_CHECK(want == got && unitWant == unitGot && most > 0,
        "round %d (axis %d, box %d): brick gradient slices differ from the dense ones (unit %g vs "
        "%g, %zu vs %zu slices, largest %g)",
        round, axis, withBox, unitGot, unitWant, got.size(), want.size(), most);
      ++cases;
    }
  }
  std::printf("%d brick gradient slice cases compared with the dense ones\n", cases);
}
} // anonymous namespace

int TestPARCSparseCast(int, char*[])
{
  vtkSMPTools::SetBackend("STDThread");
  TestSparseEqualsDense();
  TestSparseErrors();
  TestBrickGradientSlices();
  std::printf("%d failures\n", parctest::Failures());
  return parctest::Failures() == 0 ? 0 : 1;
}
