// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
// The plain-C++ PARC core: lattice geometry, the one-pass cube ranges against a brute-force
// scan (all scalar types, NaN, +-inf, sub-blocks, any thread count), and the visible-value
// set against vtkPiecewiseFunction itself, and its inclusion test.
#include "PARCTestCheck.h"
#include "vtkPARCCubeGrid.h"
#include "vtkPARCOpacitySupport.h"
#include "vtkPARCSparseVolume.h"

#include "vtkInformation.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkSMPTools.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

namespace
{

using vtkparc::CubeLattice;

void TestLattice()
{
  const int dims[3] = { 64, 11, 1 };
  const CubeLattice L = CubeLattice::FromLevel(dims, 3);
  // 63 cells / 8 -> 8 cells per cube, 8 cubes; 10 cells / 8 -> 2 cells, 5 cubes (not 8);
  // a flat axis holds one cube spanning its sample.
  PARC_CHECK(L.CubeSize[0] == 8 && L.CubeDims[0] == 8, "x: %d cells, %d cubes", L.CubeSize[0],
    L.CubeDims[0]);
  PARC_CHECK(L.CubeSize[1] == 2 && L.CubeDims[1] == 5, "y: %d cells, %d cubes", L.CubeSize[1],
    L.CubeDims[1]);
  PARC_CHECK(L.CubeDims[2] == 1 && L.FirstSample(2, 0) == 0 && L.LastSample(2, 0) == 0, "flat z");
  PARC_CHECK(L.FirstSample(0, 7) == 56 && L.LastSample(0, 7) == 63, "last x cube [%d, %d]",
    L.FirstSample(0, 7), L.LastSample(0, 7));
  PARC_CHECK(L.LastSample(0, 2) == L.FirstSample(0, 3), "neighbours share their boundary sample");
  const CubeLattice L0 = CubeLattice::FromLevel(dims, 0);
  PARC_CHECK(L0.CubeDims[0] == 1 && L0.CubeSize[0] == 63, "level 0");
  const CubeLattice L9 = CubeLattice::FromLevel(dims, 9); // more cubes asked than cells
  PARC_CHECK(L9.CubeDims[0] == 63 && L9.CubeSize[0] == 1, "level 9: %d cubes", L9.CubeDims[0]);
  const int size[3] = { 5, 5, 5 };
  const CubeLattice Ls = CubeLattice::FromCubeSize(dims, size);
  PARC_CHECK(
    Ls.CubeDims[0] == 13 && Ls.LastSample(0, 12) == 63, "cube size 5: %d cubes", Ls.CubeDims[0]);
  bool threw = false;
  try
  {
    CubeLattice::FromLevel(dims, -1);
  }
  catch (const std::invalid_argument&)
  {
    threw = true;
  }
  PARC_CHECK(threw, "negative level accepted");
  threw = false;
  try
  {
    const int bad[3] = { 4, 0, 4 };
    CubeLattice::FromLevel(bad, 1);
  }
  catch (const std::invalid_argument&)
  {
    threw = true;
  }
  PARC_CHECK(threw, "zero dimension accepted");
}

template <typename T>
std::vector<T> RandomVolume(const int dims[3], std::mt19937& rng, bool specials)
{
  std::vector<T> v(static_cast<std::size_t>(dims[0]) * dims[1] * dims[2]);
  std::uniform_int_distribution<int> d(0, 100);
  for (auto& x : v)
  {
    const int r = d(rng);
    x = static_cast<T>(r);
    if (std::numeric_limits<T>::is_signed && r % 7 == 0)
    {
      x = static_cast<T>(-r);
    }
    if (specials && std::numeric_limits<T>::has_quiet_NaN)
    {
      if (r < 8)
      {
        x = std::numeric_limits<T>::quiet_NaN();
      }
      else if (r == 99)
      {
        x = std::numeric_limits<T>::infinity();
      }
      else if (r == 98)
      {
        x = -std::numeric_limits<T>::infinity();
      }
    }
  }
  return v;
}

// Brute force over one cube's samples; NaN ignored.
template <typename T>
void BruteRange(const std::vector<T>& v, const int dims[3], const CubeLattice& L, int i, int j,
  int k, double& mn, double& mx)
{
  mn = INFINITY;
  mx = -INFINITY;
  for (int z = L.FirstSample(2, k); z <= L.LastSample(2, k); ++z)
  {
    for (int y = L.FirstSample(1, j); y <= L.LastSample(1, j); ++y)
    {
      for (int x = L.FirstSample(0, i); x <= L.LastSample(0, i); ++x)
      {
        const double s =
          static_cast<double>(v[x + dims[0] * (y + static_cast<std::size_t>(dims[1]) * z)]);
        if (std::isnan(s))
        {
          continue;
        }
        mn = std::min(mn, s);
        mx = std::max(mx, s);
      }
    }
  }
}

template <typename T>
void TestRangesOfType(const char* name, std::mt19937& rng)
{
  const int dimsList[3][3] = { { 13, 7, 10 }, { 5, 9, 2 }, { 17, 17, 17 } };
  for (const auto& dims : dimsList)
  {
    const std::vector<T> v = RandomVolume<T>(dims, rng, true);
    for (int level = 0; level <= 4; ++level)
    {
      const CubeLattice L = CubeLattice::FromLevel(dims, level);
      vtkparc::CubeRanges ranges;
      ranges.Reset(L);
      vtkparc::SampleBlock<T> block;
      block.Data = v.data();
      block.Dims = { { dims[0], dims[1], dims[2] } };
      vtkparc::ComputeCubeRanges(block, { { 0, 0, 0 } }, L.CubeDims, ranges);
      for (int k = 0; k < L.CubeDims[2]; ++k)
      {
        for (int j = 0; j < L.CubeDims[1]; ++j)
        {
          for (int i = 0; i < L.CubeDims[0]; ++i)
          {
            double mn, mx;
            BruteRange(v, dims, L, i, j, k, mn, mx);
            const auto c = L.CubeIndex(i, j, k);
            PARC_CHECK(ranges.Minimum[c] == mn && ranges.Maximum[c] == mx,
              "%s dims %dx%dx%d level %d cube (%d,%d,%d): [%g, %g] vs brute [%g, %g]", name,
              dims[0], dims[1], dims[2], level, i, j, k, ranges.Minimum[c], ranges.Maximum[c], mn,
              mx);
          }
        }
      }
    }
  }
}

void TestRanges()
{
  std::mt19937 rng(7);
  TestRangesOfType<char>("char", rng);
  TestRangesOfType<signed char>("signed char", rng);
  TestRangesOfType<unsigned char>("unsigned char", rng);
  TestRangesOfType<short>("short", rng);
  TestRangesOfType<unsigned short>("unsigned short", rng);
  TestRangesOfType<int>("int", rng);
  TestRangesOfType<unsigned int>("unsigned int", rng);
  TestRangesOfType<long long>("long long", rng);
  TestRangesOfType<unsigned long long>("unsigned long long", rng);
  TestRangesOfType<float>("float", rng);
  TestRangesOfType<double>("double", rng);

  // A cube of only NaN is empty; one NaN does not poison a cube.
  const int dims[3] = { 3, 3, 3 };
  std::vector<float> nan(27, std::numeric_limits<float>::quiet_NaN());
  const CubeLattice L = CubeLattice::FromLevel(dims, 1);
  vtkparc::CubeRanges ranges;
  ranges.Reset(L);
  vtkparc::SampleBlock<float> block;
  block.Data = nan.data();
  block.Dims = { { 3, 3, 3 } };
  vtkparc::ComputeCubeRanges(block, { { 0, 0, 0 } }, L.CubeDims, ranges);
  std::vector<std::uint8_t> flags;
  const auto all = vtkparc::OpacitySupport::FromThresholds(-INFINITY, INFINITY);
  PARC_CHECK(vtkparc::ClassifyCubes(ranges, all, flags) == 0, "all-NaN cubes must be empty");
  nan[0] = 5.0f;
  vtkparc::ComputeCubeRanges(block, { { 0, 0, 0 } }, L.CubeDims, ranges);
  PARC_CHECK(vtkparc::ClassifyCubes(ranges, all, flags) == 1 && ranges.Minimum[0] == 5 &&
      ranges.Maximum[0] == 5,
    "one value among NaN");
  // +inf is a value: thresholds reaching it keep the cube.
  nan[0] = INFINITY;
  vtkparc::ComputeCubeRanges(block, { { 0, 0, 0 } }, L.CubeDims, ranges);
  PARC_CHECK(vtkparc::ClassifyCubes(
               ranges, vtkparc::OpacitySupport::FromThresholds(10, INFINITY), flags) == 1,
    "+inf sample against [10, inf]");
  PARC_CHECK(
    vtkparc::ClassifyCubes(ranges, vtkparc::OpacitySupport::FromThresholds(10, 1e30), flags) == 0,
    "+inf sample against [10, 1e30]");
}

// A sub-block (a piece) gives the same ranges as the whole volume for the cubes it holds,
// and the result does not depend on the thread count.
void TestBlocksAndThreads()
{
  std::mt19937 rng(11);
  const int dims[3] = { 33, 21, 40 };
  const std::vector<unsigned short> v = RandomVolume<unsigned short>(dims, rng, false);
  const CubeLattice L = CubeLattice::FromLevel(dims, 3);
  vtkparc::SampleBlock<unsigned short> whole;
  whole.Data = v.data();
  whole.Dims = { { dims[0], dims[1], dims[2] } };

  vtkSMPTools::SetBackend("Sequential");
  vtkparc::CubeRanges serial;
  serial.Reset(L);
  vtkparc::ComputeCubeRanges(whole, { { 0, 0, 0 } }, L.CubeDims, serial);
  vtkSMPTools::SetBackend("STDThread");
  vtkSMPTools::Initialize(4);
  vtkparc::CubeRanges threaded;
  threaded.Reset(L);
  vtkparc::ComputeCubeRanges(whole, { { 0, 0, 0 } }, L.CubeDims, threaded);
  PARC_CHECK(serial.Minimum == threaded.Minimum && serial.Maximum == threaded.Maximum,
    "threaded ranges differ from sequential");

  // Cube slabs 2..5 along z from a block holding exactly their samples.
  const int z0 = L.FirstSample(2, 2), z1 = L.LastSample(2, 4);
  vtkparc::SampleBlock<unsigned short> piece;
  piece.Data = v.data() + static_cast<std::size_t>(z0) * dims[0] * dims[1];
  piece.Offset = { { 0, 0, z0 } };
  piece.Dims = { { dims[0], dims[1], z1 - z0 + 1 } };
  vtkparc::CubeRanges partial;
  partial.Reset(L);
  vtkparc::ComputeCubeRanges(
    piece, { { 0, 0, 2 } }, { { L.CubeDims[0], L.CubeDims[1], 5 } }, partial);
  for (int k = 0; k < L.CubeDims[2]; ++k)
  {
    const auto c = L.CubeIndex(1, 1, k);
    if (k >= 2 && k < 5)
    {
      PARC_CHECK(partial.Minimum[c] == serial.Minimum[c] && partial.Maximum[c] == serial.Maximum[c],
        "slab %d", k);
    }
    else
    {
      PARC_CHECK(
        partial.Minimum[c] == INFINITY && partial.Maximum[c] == -INFINITY, "uncomputed slab %d", k);
    }
  }
  // Asking for cubes the block does not hold is an error, not a read out of bounds.
  bool threw = false;
  try
  {
    vtkparc::ComputeCubeRanges(
      piece, { { 0, 0, 1 } }, { { L.CubeDims[0], L.CubeDims[1], 5 } }, partial);
  }
  catch (const std::invalid_argument&)
  {
    threw = true;
  }
  PARC_CHECK(threw, "cubes outside the block accepted");
}

void TestSupport()
{
  using vtkparc::OpacitySupport;
  const auto t = OpacitySupport::FromThresholds(10, 20);
  PARC_CHECK(
    t.Overlaps(20, 30) && t.Overlaps(0, 10) && !t.Overlaps(20.5, 30) && !t.Overlaps(0, 9.99),
    "thresholds are inclusive");
  PARC_CHECK(!t.Overlaps(NAN, 15) && !OpacitySupport::FromThresholds(5, 1).Overlaps(-1e9, 1e9),
    "NaN / empty");

  // The exact rules, case by case, with the function itself as the witness.
  vtkNew<vtkPiecewiseFunction> f;
  auto supportOf = [&](vtkPiecewiseFunction* fn)
  {
    std::vector<vtkparc::OpacityNode> nodes(fn->GetSize());
    for (int i = 0; i < fn->GetSize(); ++i)
    {
      double v[4];
      fn->GetNodeValue(i, v);
      nodes[i] = { v[0], v[1], v[2], v[3] };
    }
    return OpacitySupport::FromPiecewiseFunction(nodes, fn->GetClamping() != 0);
  };
  f->AddPoint(0, 0);
  f->AddPoint(100, 1);
  auto s = supportOf(f);
  PARC_CHECK(
    !s.Overlaps(0, 0) && s.Overlaps(0, 1e-9) && s.Overlaps(150, 200) && !s.Overlaps(-5, -1),
    "ramp from zero: background at 0 stays empty");
  f->RemoveAllPoints();
  f->AddPoint(50, 0);
  f->AddPoint(60, 0.5);
  f->AddPoint(70, 0);
  f->AddPoint(80, 0.5);
  s = supportOf(f);
  PARC_CHECK(s.Contains(60) && !s.Contains(70) && s.Overlaps(69.9, 70) && !s.Contains(50) &&
      s.Contains(80) && s.Overlaps(80, 1000),
    "tent functions (clamped right end at 80 stays visible)");
  f->ClampingOff();
  s = supportOf(f);
  PARC_CHECK(!s.Overlaps(80.5, 1000) && s.Contains(80), "no clamping: nothing past the last node");
  f->ClampingOn();
  f->RemoveAllPoints();
  f->AddPoint(0, 0, 0.5, 1.0); // piecewise constant: 0 below the midpoint (5), 1 from it
  f->AddPoint(10, 1);
  s = supportOf(f);
  PARC_CHECK(
    !s.Overlaps(1, 4.9) && s.Overlaps(4.9, 5.0) && f->GetValue(4.9) == 0 && f->GetValue(5.0) > 0,
    "step at the midpoint");

  // Randomised: the set must contain every x where GetValue(x) > 0 (never miss a visible
  // value), and every x it contains must be visible at x or within a relative 1e-12.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> ux(-10, 110), uy(0, 1), u01(0, 1);
  for (int trial = 0; trial < 200; ++trial)
  {
    f->RemoveAllPoints();
    f->SetClamping(trial % 2);
    const int nodes = 2 + trial % 5;
    for (int i = 0; i < nodes; ++i)
    {
      const double y = (u01(rng) < 0.4) ? 0.0 : uy(rng);
      f->AddPoint(i * 100.0 / (nodes - 1), y, u01(rng),
        trial % 3 == 0 ? 1.0 : (trial % 3 == 1 ? 0.0 : u01(rng)));
    }
    s = supportOf(f);
    for (int q = 0; q < 400; ++q)
    {
      const double x = ux(rng);
      const bool visible = f->GetValue(x) > 0;
      const bool contained = s.Contains(x);
      PARC_CHECK(!visible || contained, "trial %d: GetValue(%.17g) = %g but not in the set", trial,
        x, f->GetValue(x));
      if (contained && !visible)
      {
        // Allowed only where GetValue's own rounding flushes a positive curve to zero (the
        // Hermite tail next to a zero node: values below ~1e-16 come out as exactly 0) or at
        // a measure-zero boundary: the segment around x must be visible somewhere.
        double lo = -1e300, hi = 1e300;
        for (int i = 0; i < f->GetSize(); ++i)
        {
          double v[4];
          f->GetNodeValue(i, v);
          if (v[0] <= x)
          {
            lo = v[0];
          }
          if (v[0] >= x && hi == 1e300)
          {
            hi = v[0];
          }
        }
        lo = std::max(lo, x - 200.0);
        hi = std::min(hi, x + 200.0);
        bool segmentVisible = false;
        for (int q2 = 0; q2 <= 2000 && !segmentVisible; ++q2)
        {
          segmentVisible = f->GetValue(lo + (hi - lo) * q2 / 2000.0) > 0;
        }
        PARC_CHECK(segmentVisible,
          "trial %d: %.17g in the set but its segment [%g, %g] is invisible", trial, x, lo, hi);
      }
    }
  }

  // The table form a ray caster looks up: linear between entries, clamped at the ends.
  const float table[5] = { 0, 0, 0.5f, 0, 0 };
  const auto tab = OpacitySupport::FromTable(table, 5, 0.0, 10.0);
  PARC_CHECK(
    !tab.Overlaps(0, 10) && tab.Overlaps(10, 10.001) && !tab.Overlaps(30, 50) && tab.Contains(29.9),
    "table support");
}

// Includes (what the sparse path asks bricks for against what a store was built for) against
// its definition, on seeded random sets whose ends are small integers or infinite, open or
// closed: such a set is known by its membership at the half-integers and the infinities, so
// C is in A iff every one of those points in C is in A. With the load request's round trip
// through vtkInformation (vtkPARCSparseVolume), which must give the same set.
void TestSupportIncludes()
{
  using vtkparc::OpacitySupport;
  std::mt19937 rng(31);
  const auto randomSet = [&rng]()
  {
    std::vector<vtkparc::ValueInterval> parts;
    const int n = static_cast<int>(rng() % 4);
    for (int i = 0; i < n; ++i)
    {
      const auto end = [&rng](double inf)
      { return rng() % 8 == 0 ? inf : static_cast<double>(rng() % 11); };
      double a = end(-INFINITY), b = end(INFINITY);
      if (a > b)
      {
        std::swap(a, b);
      }
      parts.push_back({ a, b, rng() % 2 == 0, rng() % 2 == 0 });
    }
    return OpacitySupport::FromIntervals(parts);
  };
  std::vector<double> points{ -INFINITY, INFINITY, -1e300, 1e300 };
  for (int k = -2; k <= 24; ++k)
  {
    points.push_back(0.5 * k);
  }
  int included = 0, wrong = 0, trips = 0;
  for (int trial = 0; trial < 4000; ++trial)
  {
    const OpacitySupport a = randomSet(), c = randomSet();
    bool expected = true;
    for (double x : points)
    {
      expected = expected && (!c.Contains(x) || a.Contains(x));
    }
    included += expected;
    if (a.Includes(c) != expected || !a.Includes(a) || !a.Includes(OpacitySupport()))
    {
      if (++wrong <= 5)
      {
        std::printf("trial %d: Includes gives %d, the points %d\n", trial, a.Includes(c), expected);
      }
    }
    vtkNew<vtkInformation> info;
    vtkPARCSparseVolume::SetLoadRequest(info, &a);
    OpacitySupport back = OpacitySupport::FromThresholds(1, 0);
    const bool asked = vtkPARCSparseVolume::GetLoadRequest(info, back);
    trips += asked && back.Includes(a) && a.Includes(back) &&
      back.GetIntervals().size() == a.GetIntervals().size();
  }
  PARC_CHECK(wrong == 0, "Includes disagrees with the points on %d of 4000 pairs", wrong);
  PARC_CHECK(
    included > 200 && included < 3800, "only %d of 4000 pairs included: a weak test", included);
  PARC_CHECK(trips == 4000, "the load request gave another set back %d times", 4000 - trips);
  vtkNew<vtkInformation> none;
  OpacitySupport untouched = OpacitySupport::FromThresholds(1, 2);
  PARC_CHECK(!vtkPARCSparseVolume::GetLoadRequest(none, untouched) && untouched.Contains(1.5),
    "no load request must read as 'every brick' and leave the set alone");
  vtkPARCSparseVolume::SetLoadRequest(none, &untouched);
  vtkPARCSparseVolume::SetLoadRequest(none, nullptr);
  PARC_CHECK(
    !vtkPARCSparseVolume::GetLoadRequest(none, untouched), "a null request must remove it");
  std::printf("Includes: %d of 4000 random pairs included\n", included);
}

// The set against GetValue sampled densely (issue "Fast on any scene": the tables' fault class,
// a value at a node or a step that the function and its summary disagree on): random nodes
// anywhere (duplicates allowed, steep ramps, end nodes at zero), clamping on and off, midpoint
// and sharpness including their extremes; sampled at every node, one ulp either side of it,
// at every step's switch point and one ulp either side, and on a fine grid. A visible x must be
// in the set; an x in the set that GetValue gives 0 must be a node (a closed point) or lie in a
// segment that is visible somewhere (GetValue's own underflow next to a zero node).
void TestSupportDense()
{
  using vtkparc::OpacitySupport;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u01(0, 1);
  const double specialMid[] = { 0, 1e-9, 0.5, 1 - 1e-9, 1 };
  const double specialSharp[] = { 0, 0.0099, 0.01, 0.5, 0.99, 0.9901, 1 };
  long long samples = 0, extra = 0, missed = 0;
  for (int trial = 0; trial < 400; ++trial)
  {
    vtkNew<vtkPiecewiseFunction> f;
    f->SetClamping(trial % 2);
    f->SetAllowDuplicateScalars(trial % 3 == 0);
    const int n = 2 + static_cast<int>(rng() % 9);
    double x = 0;
    for (int i = 0; i < n; ++i)
    {
      const int kind = static_cast<int>(rng() % 6);
      x = kind == 0 ? x + std::pow(10.0, -3 - 6 * u01(rng)) // steep
        : kind == 1 ? x                                     // duplicate (if allowed)
                    : std::floor(200 * u01(rng)) - 50 + (kind == 2 ? 0.5 : 0);
      const double y = rng() % 3 == 0 ? 0.0 : u01(rng);
      const double mid = rng() % 2 ? u01(rng) : specialMid[rng() % 5];
      const double sharp = rng() % 2 ? u01(rng) : specialSharp[rng() % 7];
      f->AddPoint(x, y, mid, sharp);
    }
    std::vector<vtkparc::OpacityNode> nodes(f->GetSize());
    std::vector<double> xs;
    for (int i = 0; i < f->GetSize(); ++i)
    {
      double v[4];
      f->GetNodeValue(i, v);
      nodes[i] = { v[0], v[1], v[2], v[3] };
      for (double q : { v[0], std::nextafter(v[0], -HUGE_VAL), std::nextafter(v[0], HUGE_VAL) })
      {
        xs.push_back(q);
      }
      if (i + 1 < f->GetSize())
      {
        double w[4];
        f->GetNodeValue(i + 1, w);
        const double m = std::min(std::max(v[2], 0.00001), 0.99999);
        const double xm = v[0] + m * (w[0] - v[0]);
        for (double q : { xm, std::nextafter(xm, -HUGE_VAL), std::nextafter(xm, HUGE_VAL) })
        {
          xs.push_back(q);
        }
        for (int k = 1; k < 64; ++k)
        {
          xs.push_back(v[0] + (w[0] - v[0]) * k / 64.0);
        }
      }
    }
    for (int k = 0; k <= 4000; ++k)
    {
      xs.push_back(-80 + 300.0 * k / 4000);
    }
    const auto s = OpacitySupport::FromPiecewiseFunction(nodes, f->GetClamping() != 0);
    for (double q : xs)
    {
      ++samples;
      const double value = f->GetValue(q);
      const bool contained = s.Contains(q);
      if (value > 0 && !contained)
      {
        if (missed++ < 10)
        {
          PARC_CHECK(false, "trial %d: GetValue(%.17g) = %g but not in the set", trial, q, value);
        }
        continue;
      }
      if (!contained || value > 0)
      {
        continue;
      }
      ++extra;
      bool onNode = false, segmentVisible = false;
      double lo = -HUGE_VAL, hi = HUGE_VAL;
      for (const auto& node : nodes)
      {
        onNode = onNode || node.X == q;
        lo = node.X <= q ? node.X : lo;
        hi = node.X >= q && hi == HUGE_VAL ? node.X : hi;
      }
      lo = std::max(lo, q - 400.0);
      hi = std::min(hi, q + 400.0);
      for (int k = 0; k <= 2000 && !onNode && !segmentVisible; ++k)
      {
        segmentVisible = f->GetValue(lo + (hi - lo) * k / 2000.0) > 0;
      }
      PARC_CHECK(onNode || segmentVisible,
        "trial %d: %.17g in the set, GetValue 0 there and in its segment [%g, %g]", trial, q, lo,
        hi);
    }
  }
  PARC_CHECK(missed == 0, "%lld visible samples missing from the set", missed);
  std::printf("opacity support against GetValue: %lld samples, %lld visible ones missed, %lld "
              "invisible ones in the set (nodes or underflow)\n",
    samples, missed, extra);
}

// The boundary-face rule against a brute-force count of the interfaces between a non-empty
// cube and empty space (or the outside), on random occupancy: the same faces, in the order
// of the contract (cube index, then face), and BoundaryFaceMask agreeing cube by cube.
void TestBoundaryFaces()
{
  std::mt19937 rng(11);
  const int shapes[][3] = { { 7, 5, 4 }, { 1, 1, 1 }, { 9, 1, 3 }, { 1, 6, 1 }, { 16, 16, 16 } };
  for (const auto& shape : shapes)
  {
    for (double density : { 0.0, 0.3, 0.7, 1.0 })
    {
      const int sampleDims[3] = { shape[0] + 1, shape[1] + 1, shape[2] + 1 };
      const int one[3] = { 1, 1, 1 };
      const CubeLattice L = CubeLattice::FromCubeSize(sampleDims, one);
      std::bernoulli_distribution fill(density);
      std::vector<std::uint8_t> nonEmpty(static_cast<std::size_t>(L.GetNumberOfCubes()));
      for (auto& n : nonEmpty)
      {
        n = fill(rng) ? 1 : 0;
      }
      auto filled = [&](const int c[3])
      {
        for (int a = 0; a < 3; ++a)
        {
          if (c[a] < 0 || c[a] >= L.CubeDims[a])
          {
            return false;
          }
        }
        return nonEmpty[L.CubeIndex(c[0], c[1], c[2])] != 0;
      };
      // Every interface between lattice positions p and p + e_a, outside positions included:
      // exactly one filled side makes one boundary face, on that side.
      std::vector<std::pair<std::int64_t, int>> expected;
      for (int a = 0; a < 3; ++a)
      {
        const int u = (a + 1) % 3, v = (a + 2) % 3;
        for (int pu = 0; pu < L.CubeDims[u]; ++pu)
        {
          for (int pv = 0; pv < L.CubeDims[v]; ++pv)
          {
            for (int p = -1; p < L.CubeDims[a]; ++p)
            {
              int lo[3], hi[3];
              lo[a] = p;
              hi[a] = p + 1;
              lo[u] = hi[u] = pu;
              lo[v] = hi[v] = pv;
              if (filled(lo) && !filled(hi))
              {
                expected.emplace_back(L.CubeIndex(lo[0], lo[1], lo[2]), 2 * a + 1);
              }
              else if (!filled(lo) && filled(hi))
              {
                expected.emplace_back(L.CubeIndex(hi[0], hi[1], hi[2]), 2 * a);
              }
            }
          }
        }
      }
      std::sort(expected.begin(), expected.end());
      const auto faces = vtkparc::BoundaryFaces(L, nonEmpty);
      PARC_CHECK(faces == expected,
        "%dx%dx%d cubes, density %g: %zu boundary faces, brute force counts %zu", L.CubeDims[0],
        L.CubeDims[1], L.CubeDims[2], density, faces.size(), expected.size());
      std::vector<std::uint8_t> masks(nonEmpty.size(), 0);
      for (const auto& f : expected)
      {
        masks[f.first] |= static_cast<std::uint8_t>(1 << f.second);
      }
      int wrong = 0;
      for (int k = 0; k < L.CubeDims[2]; ++k)
      {
        for (int j = 0; j < L.CubeDims[1]; ++j)
        {
          for (int i = 0; i < L.CubeDims[0]; ++i)
          {
            wrong += vtkparc::BoundaryFaceMask(L, nonEmpty, i, j, k) != masks[L.CubeIndex(i, j, k)];
          }
        }
      }
      PARC_CHECK(wrong == 0, "%dx%dx%d cubes, density %g: %d face masks differ", L.CubeDims[0],
        L.CubeDims[1], L.CubeDims[2], density, wrong);
    }
  }
}
} // anonymous namespace

int TestPARCCubeGrid(int, char*[])
{
  TestLattice();
  TestRanges();
  TestBlocksAndThreads();
  TestSupport();
  TestSupportDense();
  TestSupportIncludes();
  TestBoundaryFaces();
  std::printf("%d failures\n", parctest::Failures());
  return parctest::Failures() == 0 ? 0 : 1;
}
