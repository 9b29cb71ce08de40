// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
// A piece that moves keeps what it holds (vtkPARCPieceMove.h): on seeded random volumes
// (unsigned short and float with NaNs), lattices, slab axes, ghost layers (one sample, and
// pre-integration's deeper ones, deeper or thinner than the held piece's) and moves (one end,
// both ends, shrinking, growing, disjoint), the cube ranges, gradients, per-slice gradient
// maxima and cell mask carried from the old piece equal, bit for bit, those computed afresh
// for the new piece; ComputeGradientSlices over all slices is ComputeGradients; and copying
// the whole overlap instead (ignoring the neighbourhoods) would differ, so the cases reach the
// neighbourhood rules.
#include "PARCTestCheck.h"
#include "vtkPARCCellMask.h"
#include "vtkPARCCubeGrid.h"
#include "vtkPARCOpacitySupport.h"
#include "vtkPARCPieceMove.h"
#include "vtkPARCSampling.h"
#include "vtkPARCSlabLayout.h"
#include "vtkPARCViewCost.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>
#include <stdexcept>
#include <type_traits>
#include <vector>

namespace
{
using namespace vtkparc;

template <typename T>
std::vector<T> RandomVolume(std::mt19937& rng, const std::array<int, 3>& dims)
{
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<T> v(static_cast<std::size_t>(dims[0]) * dims[1] * dims[2]);
  // 8-bit data: the blobs scaled into its range.
  const double scale = std::min(1.0, static_cast<double>(std::numeric_limits<T>::max()) / 3400);
  double c[3][3], r[3];
  for (int b = 0; b < 3; ++b)
  {
    for (int a = 0; a < 3; ++a)
    {
      c[b][a] = u(rng) * dims[a];
    }
    r[b] = 1 + u(rng) * 0.4 * std::max({ dims[0], dims[1], dims[2] });
  }
  for (int z = 0; z < dims[2]; ++z)
  {
    for (int y = 0; y < dims[1]; ++y)
    {
      for (int x = 0; x < dims[0]; ++x)
      {
        double s = 200 * u(rng);
        for (int b = 0; b < 3; ++b)
        {
          const double d = std::hypot(x - c[b][0], y - c[b][1], z - c[b][2]) / r[b];
          s += 3000 * std::exp(-d * d);
        }
        v[x + static_cast<std::size_t>(dims[0]) * (y + static_cast<std::size_t>(dims[1]) * z)] =
          static_cast<T>(s * scale);
      }
    }
  }
  if (std::numeric_limits<T>::has_quiet_NaN && rng() % 2)
  {
    v[rng() % v.size()] = std::numeric_limits<T>::quiet_NaN();
  }
  return v;
}

// A piece's input and what it derives from it, afresh.
template <typename T>
struct Piece
{
  int First = 0, End = 0;
  int Input[2] = { 0, -1 };
  std::array<int, 3> Dims{ { 1, 1, 1 } };
  std::vector<T> Data;
  CubeRanges Ranges;
  Occupancy Cubes;
  std::vector<float> Gradient;
  std::vector<double> SliceMax;
  double Unit = 0;
  CellMask Mask;
  bool Packed = false; // gradients stored packed (8- and 16-bit data)

  VolumeSamples<T> Volume() const
  {
    VolumeSamples<T> v;
    v.Data = this->Data.data();
    v.Dims = this->Dims;
    v.PackedGradient = this->Packed;
    return v;
  }
  std::size_t GradientBytes() const { return GradientWordsPerVoxel(this->Packed) * sizeof(float); }
  SampleBlock<T> Block() const
  {
    SampleBlock<T> b;
    b.Data = this->Data.data();
    b.Dims = this->Dims;
    b.Offset = { { -this->Cubes.Origin[0], -this->Cubes.Origin[1], -this->Cubes.Origin[2] } };
    return b;
  }
};

// The piece of slabs [first, end) with `ghost` samples, cut from the whole volume; its lattice
// and origin as the mapper places them; nothing derived yet.
template <typename T>
Piece<T> Cut(const SlabLayout& layout, const std::vector<T>& whole,
  const std::array<int, 3>& wholeDims, int first, int end, int ghost)
{
  Piece<T> p;
  p.First = first;
  p.End = end;
  const int a = layout.Axis;
  int input[6], own[6];
  layout.SampleExtent(first, end, ghost, input);
  layout.SampleExtent(first, end, 0, own);
  p.Input[0] = input[2 * a];
  p.Input[1] = input[2 * a + 1];
  int pieceDims[3];
  for (int b = 0; b < 3; ++b)
  {
    p.Dims[b] = input[2 * b + 1] - input[2 * b] + 1;
    pieceDims[b] = own[2 * b + 1] - own[2 * b] + 1;
    p.Cubes.Origin[b] = own[2 * b] - input[2 * b];
  }
  p.Data.resize(static_cast<std::size_t>(p.Dims[0]) * p.Dims[1] * p.Dims[2]);
  for (int z = 0; z < p.Dims[2]; ++z)
  {
    for (int y = 0; y < p.Dims[1]; ++y)
    {
      for (int x = 0; x < p.Dims[0]; ++x)
      {
        const int w[3] = { x + input[0] - layout.WholeExtent[0],
          y + input[2] - layout.WholeExtent[2], z + input[4] - layout.WholeExtent[4] };
        p.Data[x +
          static_cast<std::size_t>(p.Dims[0]) * (y + static_cast<std::size_t>(p.Dims[1]) * z)] =
          whole[w[0] +
            static_cast<std::size_t>(wholeDims[0]) *
              (w[1] + static_cast<std::size_t>(wholeDims[1]) * w[2])];
      }
    }
  }
  p.Cubes.Lattice = CubeLattice::FromCubeSize(pieceDims, layout.Lattice.CubeSize.data());
  p.Ranges.Reset(p.Cubes.Lattice);
  return p;
}

template <typename T>
void Derive(Piece<T>& p, const ClassificationTables& tables, const OpacitySupport& support,
  double lo, double hi, int axis, bool store)
{
  ComputeCubeRanges(p.Block(), { { 0, 0, 0 } }, p.Cubes.Lattice.CubeDims, p.Ranges);
  ClassifyCubes(p.Ranges, support, p.Cubes.NonEmpty);
  p.Gradient.assign(store ? GradientWordsPerVoxel(p.Packed) * p.Data.size() : 0, 0.0f);
  ComputeGradientSlices(p.Volume(), lo, hi, axis, 0, p.Dims[axis] - 1,
    store ? p.Gradient.data() : nullptr, p.SliceMax, p.Unit);
  BuildCellMask(p.Volume(), tables, p.Cubes, p.Mask);
}

template <typename T>
void TestMoves(std::mt19937& rng, int cases, int& naiveGradientDiffers, int& naiveMaskDiffers)
{
  for (int n = 0; n < cases; ++n)
  {
    const std::array<int, 3> dims{ { 5 + static_cast<int>(rng() % 14),
      5 + static_cast<int>(rng() % 14), 5 + static_cast<int>(rng() % 14) } };
    const int axis = static_cast<int>(rng() % 3);
    const int cubeSize[3] = { 1 + static_cast<int>(rng() % 4), 1 + static_cast<int>(rng() % 4),
      1 + static_cast<int>(rng() % 4) };
    const int whole[6] = { 3, 3 + dims[0] - 1, -2, -2 + dims[1] - 1, 7, 7 + dims[2] - 1 };
    const SlabLayout layout = SlabLayout::FromCubeSize(whole, cubeSize, axis);
    const int slabs = layout.GetNumberOfSlabs();
    if (slabs < 2)
    {
      continue;
    }
    const std::vector<T> data = RandomVolume<T>(rng, dims);
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const T v : data)
    {
      if (std::isfinite(static_cast<double>(v)))
      {
        lo = std::min(lo, static_cast<double>(v));
        hi = std::max(hi, static_cast<double>(v));
      }
    }
    ClassificationTables tables;
    tables.ScalarMin = lo;
    tables.ScalarMax = hi;
    tables.Size = 64;
    tables.Opacity.assign(tables.Size, 0.0f);
    const int from = static_cast<int>(rng() % 48), width = 4 + static_cast<int>(rng() % 20);
    for (int i = from; i < std::min(from + width, tables.Size); ++i)
    {
      tables.Opacity[i] = 0.5f;
    }
    const OpacitySupport support = OpacitySupport::FromTable(tables.Opacity.data(), tables.Size,
      tables.ScalarMin, (tables.ScalarMax - tables.ScalarMin) / (tables.Size - 1));

    // The old piece, then a move: one cut or both by a few slabs, or anywhere.
    int f = static_cast<int>(rng() % slabs);
    int e = f + 1 + static_cast<int>(rng() % (slabs - f));
    int f2 = f, e2 = e;
    switch (rng() % 4)
    {
      case 0:
        f2 = std::max(0, std::min(e - 1, f + static_cast<int>(rng() % 5) - 2));
        break;
      case 1:
        e2 = std::min(slabs, std::max(f + 1, e + static_cast<int>(rng() % 5) - 2));
        break;
      case 2:
        f2 = std::max(0, std::min(slabs - 1, f + static_cast<int>(rng() % 5) - 2));
        e2 = std::min(slabs, std::max(f2 + 1, e + static_cast<int>(rng() % 5) - 2));
        break;
      default:
        f2 = static_cast<int>(rng() % slabs);
        e2 = f2 + 1 + static_cast<int>(rng() % (slabs - f2));
        break;
    }
    int ghost = rng() % 4 ? 1 : 0;
    int ghost2 = rng() % 8 ? ghost : 1 - ghost;
    // Pre-integration reads ghost layers two steps deep (PreIntegrationGhost), so a held piece's
    // may be thinner or deeper than the new one's. Drawn from n, not rng: the draws above and
    // below stay those of the cases without it.
    if (n % 3 == 0)
    {
      ghost2 += 1 + n / 3 % 5;
    }
    if (n % 7 == 0)
    {
      ghost += 1 + n / 7 % 4;
    }
    const bool store = rng() % 5 != 0;

    Piece<T> before = Cut(layout, data, dims, f, e, ghost);
    Piece<T> fresh = Cut(layout, data, dims, f2, e2, ghost2);
    // 8- and 16-bit data: packed or float gradients, the same form for all three pieces.
    const bool packed = PackedGradients<T>::value && rng() % 2 == 0;
    before.Packed = fresh.Packed = packed;
    Derive(before, tables, support, lo, hi, axis, store);
    Derive(fresh, tables, support, lo, hi, axis, store);
    const PieceMove move = PieceMove::Between(layout, f, e, before.Input, f2, e2, fresh.Input);

    // Carried: start from the new input's samples only.
    Piece<T> moved = Cut(layout, data, dims, f2, e2, ghost2);
    int computedSlabs = 0;
    CarryCubeRanges(move, before.Ranges, moved.Ranges,
      [&](int b, int end)
      {
        std::array<int, 3> begin{ { 0, 0, 0 } }, stop = moved.Cubes.Lattice.CubeDims;
        begin[axis] = b;
        stop[axis] = end;
        computedSlabs += end - b;
        ComputeCubeRanges(moved.Block(), begin, stop, moved.Ranges);
      });
    PARC_CHECK(
      moved.Ranges.Minimum == fresh.Ranges.Minimum && moved.Ranges.Maximum == fresh.Ranges.Maximum,
      "case %d: carried cube ranges differ (axis %d, slabs [%d,%d) -> [%d,%d))", n, axis, f, e, f2,
      e2);
    const std::array<int, 2> kept = move.KeptSlabs();
    PARC_CHECK(computedSlabs == (e2 - f2) - std::max(0, kept[1] - kept[0]),
      "case %d: %d slabs computed, not the %d new ones", n, computedSlabs,
      (e2 - f2) - std::max(0, kept[1] - kept[0]));
    ClassifyCubes(moved.Ranges, support, moved.Cubes.NonEmpty);

    // TERMINATION's cube densities: the kept cubes' carried, the new slabs' computed, as the
    // new piece's own (a per-voxel depth from the value; NaN and infinite voxels count 0).
    const auto density = [](const Piece<T>& p, int axis, int b, int end, std::vector<float>& out)
    {
      const auto depth = [&p](std::int64_t i)
      {
        const double v = static_cast<double>(p.Data[i]);
        return std::isfinite(v) ? std::fabs(v) * 1e-3 : 0.0;
      };
      CubeOpticalDensity(p.Cubes, p.Dims.data(), depth, axis, b, end, out);
    };
    std::vector<float> beforeDensity(before.Cubes.NonEmpty.size()),
      freshDensity(fresh.Cubes.NonEmpty.size()), movedDensity;
    density(before, axis, 0, before.Cubes.Lattice.CubeDims[axis], beforeDensity);
    density(fresh, axis, 0, fresh.Cubes.Lattice.CubeDims[axis], freshDensity);
    int densitySlabs = 0;
    CarryCubeValues(move, before.Cubes.Lattice, beforeDensity, moved.Cubes.Lattice, movedDensity,
      [&](int b, int end)
      {
        densitySlabs += end - b;
        density(moved, axis, b, end, movedDensity);
      });
    PARC_CHECK(movedDensity == freshDensity && densitySlabs == computedSlabs,
      "case %d: carried cube densities differ (or %d slabs computed, not %d)", n, densitySlabs,
      computedSlabs);

    moved.Packed = packed;
    moved.Gradient.assign(store ? GradientWordsPerVoxel(packed) * moved.Data.size() : 0, 0.0f);
    moved.SliceMax.assign(moved.Dims[axis], -1.0);
    CarryGradients(move, store ? before.Gradient.data() : nullptr, before.SliceMax, before.Dims,
      store ? moved.Gradient.data() : nullptr, moved.SliceMax, moved.Dims, moved.GradientBytes(),
      [&](int s0, int s1)
      {
        std::vector<double> part;
        ComputeGradientSlices(moved.Volume(), lo, hi, axis, s0, s1,
          store ? moved.Gradient.data() : nullptr, part, moved.Unit);
        std::copy(part.begin(), part.end(), moved.SliceMax.begin() + s0);
      });
    PARC_CHECK(moved.Gradient.size() == fresh.Gradient.size() &&
        (fresh.Gradient.empty() ||
          std::memcmp(moved.Gradient.data(), fresh.Gradient.data(),
            sizeof(float) * fresh.Gradient.size()) == 0),
      "case %d: carried gradients differ (axis %d, slabs [%d,%d) -> [%d,%d), ghost %d -> %d)", n,
      axis, f, e, f2, e2, ghost, ghost2);
    PARC_CHECK(moved.SliceMax == fresh.SliceMax, "case %d: carried gradient maxima differ", n);

    CellMask carried;
    const bool carriedMask = CarryCellMask(move, moved.Cubes, before.Mask, carried,
      [&](Occupancy& part, int first, int last)
      {
        VolumeSamples<T> block = moved.Volume();
        std::size_t plane = 1;
        for (int b = 0; b < axis; ++b)
        {
          plane *= moved.Dims[b];
        }
        PARC_CHECK(axis == 2 || (first == 0 && last == moved.Dims[axis] - 1),
          "case %d: a block of planes %d..%d along axis %d", n, first, last, axis);
        block.Data += plane * first;
        block.Dims[axis] = last - first + 1;
        BuildCellMask(block, tables, part, part.Cells);
      });
    if (!carriedMask)
    {
      PARC_CHECK(move.SameCellPlanes()[0] > move.SameCellPlanes()[1],
        "case %d: the mask was not carried though planes %d..%d could be", n,
        move.SameCellPlanes()[0], move.SameCellPlanes()[1]);
      BuildCellMask(moved.Volume(), tables, moved.Cubes, carried);
    }
    PARC_CHECK(carried.Dims == fresh.Mask.Dims && carried.Words == fresh.Mask.Words,
      "case %d: carried cell mask differs (axis %d, cube size %d, slabs [%d,%d) -> [%d,%d), "
      "ghost %d -> %d)",
      n, axis, cubeSize[axis], f, e, f2, e2, ghost, ghost2);

    // The whole overlap copied, regardless of the neighbourhoods.
    const int o0 = std::max(move.OldFirst, move.NewFirst),
              o1 = std::min(move.OldLast, move.NewLast);
    if (store && o0 <= o1)
    {
      std::vector<float> naive = fresh.Gradient;
      CopySlices(before.Gradient.data(), before.Dims, move.OldFirst, naive.data(), fresh.Dims,
        move.NewFirst, axis, o0, o1, fresh.GradientBytes());
      naiveGradientDiffers += naive != fresh.Gradient;
    }
    if (carriedMask && !fresh.Mask.IsEmpty() && o0 < o1)
    {
      CellMask naive = fresh.Mask;
      const std::array<int, 3> fromRows{ { 1, before.Mask.Dims[1], before.Mask.Dims[2] } };
      const std::array<int, 3> toRows{ { 1, naive.Dims[1], naive.Dims[2] } };
      if (axis > 0)
      {
        CopySlices(before.Mask.Words.data(), fromRows, move.OldFirst, naive.Words.data(), toRows,
          move.NewFirst, axis, o0, o1 - 1, sizeof(std::uint64_t) * naive.WordsPerRow);
        naiveMaskDiffers += naive.Words != fresh.Mask.Words;
      }
    }
  }
}

// ComputeGradientSlices over every slice, in the unit of the piece's own range, is
// ComputeGradients bit for bit (the one rule), and its maxima over a box are that box's; for
// packed stores (8-bit data) too.
template <typename T>
void TestSlicesAreTheRule(std::mt19937& rng)
{
  for (int n = 0; n < 40; ++n)
  {
    // 1 to 10 samples an axis: flat and two-sample axes too (no interior along them).
    const std::array<int, 3> dims{ { 1 + static_cast<int>(rng() % 10),
      1 + static_cast<int>(rng() % 10), 1 + static_cast<int>(rng() % 10) } };
    std::vector<T> data = RandomVolume<T>(rng, dims);
    if (std::is_floating_point<T>::value)
    {
      // Non-finite voxels: their differences are not finite, their components 0.
      const T odd[3] = { std::numeric_limits<T>::quiet_NaN(), std::numeric_limits<T>::infinity(),
        -std::numeric_limits<T>::infinity() };
      for (int k = 0; k < 3; ++k)
      {
        data[rng() % data.size()] = odd[rng() % 3];
      }
    }
    VolumeSamples<T> v;
    v.Data = data.data();
    v.Dims = dims;
    v.PackedGradient = PackedGradients<T>::value && n % 2 == 0;
    v.Spacing = { { 0.5 + rng() % 3, 1.0, 0.25 * (1 + rng() % 4) } };
    int box[6];
    for (int a = 0; a < 3; ++a)
    {
      box[2 * a] = static_cast<int>(rng() % dims[a]);
      box[2 * a + 1] = box[2 * a] + static_cast<int>(rng() % (dims[a] - box[2 * a]));
    }
    std::vector<float> g;
    double maxMagnitude = 0, unit = 0;
    ComputeGradients(v, g, maxMagnitude, unit, box);
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const T x : data)
    {
      if (std::isfinite(static_cast<double>(x)))
      {
        lo = std::min(lo, static_cast<double>(x));
        hi = std::max(hi, static_cast<double>(x));
      }
    }
    // The rule itself, voxel by voxel (VoxelGradient; packed, PackedVoxelGradient), and the
    // largest magnitude over the box per slice along each axis, in the unit ComputeGradients
    // picked.
    const int words = GradientWordsPerVoxel(v.PackedGradient);
    const double perUnit = 1.0 / unit;
    std::vector<float> rule(g.size(), 0.0f);
    std::array<std::vector<double>, 3> ruleMax;
    for (int a = 0; a < 3; ++a)
    {
      ruleMax[a].assign(dims[a], 0.0);
    }
    for (int z = 0; z < dims[2]; ++z)
    {
      for (int y = 0; y < dims[1]; ++y)
      {
        for (int x = 0; x < dims[0]; ++x)
        {
          const std::size_t p = x + dims[0] * (y + static_cast<std::size_t>(dims[1]) * z);
          float gv[3];
          VoxelGradient(v, x, y, z, perUnit, gv);
          if (v.PackedGradient)
          {
            const std::uint32_t word = PackedVoxelGradient(v, x, y, z);
            std::memcpy(rule.data() + p, &word, sizeof(word));
          }
          else
          {
            std::copy(gv, gv + 3, rule.data() + 3 * p);
          }
          const int c[3] = { x, y, z };
          if (x >= box[0] && x <= box[1] && y >= box[2] && y <= box[3] && z >= box[4] &&
            z <= box[5])
          {
            const double g0 = gv[0], g1 = gv[1], g2 = gv[2];
            for (int a = 0; a < 3; ++a)
            {
              ruleMax[a][c[a]] =
                std::max(ruleMax[a][c[a]], std::sqrt(g0 * g0 + g1 * g1 + g2 * g2) * unit);
            }
          }
        }
      }
    }
    // Bytes, not floats: packed words need not be numbers, and -0 is not +0.
    const auto same = [](const float* x, const float* y, std::size_t count)
    { return std::memcmp(x, y, count * sizeof(float)) == 0; };
    PARC_CHECK(g.size() == rule.size() && same(g.data(), rule.data(), g.size()),
      "case %d: ComputeGradients' store is not the rule's", n);
    const double m = *std::max_element(ruleMax[2].begin(), ruleMax[2].end());
    PARC_CHECK(maxMagnitude == m, "case %d: ComputeGradients' maximum %g, the rule's %g", n,
      maxMagnitude, m);
    for (int axis = 0; axis < 3; ++axis)
    {
      // Random slices along the axis: only theirs are written.
      const int first = static_cast<int>(rng() % dims[axis]);
      const int last = first + static_cast<int>(rng() % (dims[axis] - first));
      std::vector<float> s(g.size(), 0.0f);
      std::vector<double> sliceMax;
      double u = 0;
      ComputeGradientSlices(v, lo, hi, axis, first, last, s.data(), sliceMax, u, box);
      PARC_CHECK(u == unit, "case %d axis %d: unit %g, ComputeGradients' %g", n, axis, u, unit);
      bool bits = true;
      for (int z = 0; z < dims[2]; ++z)
      {
        for (int y = 0; y < dims[1]; ++y)
        {
          for (int x = 0; x < dims[0]; ++x)
          {
            const int c[3] = { x, y, z };
            const std::size_t p =
              words * (x + dims[0] * (y + static_cast<std::size_t>(dims[1]) * z));
            const bool inside = c[axis] >= first && c[axis] <= last;
            const float zero[3] = { 0, 0, 0 };
            bits = bits && same(s.data() + p, inside ? rule.data() + p : zero, words);
          }
        }
      }
      PARC_CHECK(bits, "case %d axis %d slices %d..%d: not the rule's bits, or beyond them", n,
        axis, first, last);
      bool maxima = sliceMax.size() == static_cast<std::size_t>(last - first + 1);
      for (int k = 0; maxima && k <= last - first; ++k)
      {
        maxima = sliceMax[k] == ruleMax[axis][first + k];
      }
      PARC_CHECK(
        maxima, "case %d axis %d slices %d..%d: not the rule's maxima", n, axis, first, last);
    }
  }
  // Slices that do not fit are refused.
  const std::array<int, 3> dims{ { 3, 3, 3 } };
  const std::vector<float> data(27, 1.0f);
  VolumeSamples<float> v;
  v.Data = data.data();
  v.Dims = dims;
  std::vector<double> m;
  double u = 0;
  bool threw = false;
  try
  {
    ComputeGradientSlices(v, 0.0, 1.0, 2, 1, 3, nullptr, m, u);
  }
  catch (const std::invalid_argument&)
  {
    threw = true;
  }
  PARC_CHECK(threw, "slices beyond the volume were not refused");
  threw = false;
  try
  {
    const std::array<int, 3> other{ { 3, 4, 3 } };
    std::vector<float> to(36);
    CopySlices(data.data(), dims, 0, to.data(), other, 0, 2, 0, 1, sizeof(float));
  }
  catch (const std::invalid_argument&)
  {
    threw = true;
  }
  PARC_CHECK(threw, "CopySlices between blocks that differ off the axis was not refused");
}
} // anonymous namespace

int TestPARCPieceMove(int, char*[])
{
  std::mt19937 rng(20240611);
  TestSlicesAreTheRule<float>(rng);
  TestSlicesAreTheRule<unsigned char>(rng);
  TestSlicesAreTheRule<unsigned short>(rng);
  int naiveGradient = 0, naiveMask = 0;
  TestMoves<unsigned short>(rng, 300, naiveGradient, naiveMask);
  TestMoves<unsigned char>(rng, 150, naiveGradient, naiveMask);
  TestMoves<float>(rng, 150, naiveGradient, naiveMask);
  std::printf(
    "whole-overlap copies that would differ: gradients %d, masks %d\n", naiveGradient, naiveMask);
  PARC_CHECK(naiveGradient > 0 && naiveMask > 0,
    "no case reaches the neighbourhood rules (gradients %d, masks %d)", naiveGradient, naiveMask);
  std::printf("%d failures\n", parctest::Failures());
  return parctest::Failures() == 0 ? 0 : 1;
}
