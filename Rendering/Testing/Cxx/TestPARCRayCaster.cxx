// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
// The ray caster without a window: skipping never changes the picture, the image does not
// depend on the thread count, the sample lattice is fixed in world space, scan conversion
// never clips a ray that meets a non-empty cube, and the fast path agrees with the reference;
// the same rules with pre-integrated classification.
#include "PARCTestCheck.h"
#include "PARCTestGeometry.h"
#include "vtkPARCCubeGrid.h"
#include "vtkPARCCubeWalk.h"
#include "vtkPARCOpacitySupport.h"
#include "vtkPARCRayCaster.h"
#include "vtkPARCSampleWindow.h"

#include "vtkSMPTools.h"

#include <algorithm>
#include <cmath>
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

// Two blobs in a 48 x 40 x 36 volume of 16-bit samples: lots of empty space around and
// between them, a thin shell, and a plateau.
std::vector<unsigned short> MakeVolume(const int dims[3])
{
  std::vector<unsigned short> v(static_cast<std::size_t>(dims[0]) * dims[1] * dims[2]);
  for (int z = 0; z < dims[2]; ++z)
  {
    for (int y = 0; y < dims[1]; ++y)
    {
      for (int x = 0; x < dims[0]; ++x)
      {
        const double r1 =
          std::sqrt(std::pow(x - 14.0, 2) + std::pow(y - 20.0, 2) + std::pow(z - 17.0, 2));
        const double r2 =
          std::sqrt(std::pow(x - 35.0, 2) + std::pow(y - 18.0, 2) + std::pow(z - 20.0, 2));
        double f = 1000 * std::exp(-r1 * r1 / 40) + 800 * std::exp(-r2 * r2 / 20);
        f += (std::fabs(r1 - 11) < 0.8) ? 300 : 0; // a thin shell
        v[x + dims[0] * (y + static_cast<std::size_t>(dims[1]) * z)] =
          static_cast<unsigned short>(f);
      }
    }
  }
  return v;
}

using parctest::MakeGeometry; // PARCTestGeometry.h

struct Setup
{
  int Dims[3] = { 48, 40, 36 };
  std::vector<unsigned short> Samples;
  VolumeSamples<unsigned short> Volume;
  ClassificationTables Tables;
  CubeRanges Ranges;
  Occupancy Occ;
  ShadingParameters Shading;

  Setup(int level, double step, bool dense = false)
  {
    this->Samples = MakeVolume(this->Dims);
    this->Volume.Data = this->Samples.data();
    this->Volume.Dims = { { this->Dims[0], this->Dims[1], this->Dims[2] } };
    Tables.ScalarMin = 0;
    Tables.ScalarMax = 1300;
    Tables.Size = 1301;
    Tables.Opacity.assign(Tables.Size, 0.0f);
    Tables.Color.assign(3 * Tables.Size, 0.0f);
    for (int i = 0; i < Tables.Size; ++i)
    {
      // Transparent below 250, a narrow band at 300 (the shell), a ramp above 600.
      float a = 0;
      if (i >= 280 && i <= 320)
      {
        a = 0.3f;
      }
      if (i > 600)
      {
        a = std::min(1.0f, (i - 600) / (dense ? 60.0f : 800.0f));
      }
      Tables.Opacity[i] = a;
      Tables.Color[3 * i] = i / 1300.0f;
      Tables.Color[3 * i + 1] = 0.5f;
      Tables.Color[3 * i + 2] = 1 - i / 1300.0f;
    }
    Tables.CorrectForStep(step, 1.0);
    Ranges.Reset(CubeLattice::FromLevel(this->Dims, level));
    SampleBlock<unsigned short> block;
    block.Data = this->Samples.data();
    block.Dims = this->Volume.Dims;
    ComputeCubeRanges(block, { { 0, 0, 0 } }, Ranges.Lattice.CubeDims, Ranges);
    this->Classify();
  }

  /// The cubes the opacity table makes visible.
  void Classify()
  {
    Occ.Lattice = Ranges.Lattice;
    ClassifyCubes(
      Ranges, OpacitySupport::FromTable(Tables.Opacity.data(), Tables.Size, 0, 1), Occ.NonEmpty);
    Occ.BuildFaces();
  }
};

double MaxDifference(const std::vector<float>& a, const std::vector<float>& b)
{
  double m = a.size() == b.size() ? 0 : INFINITY;
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i)
  {
    m = std::max(m, static_cast<double>(std::fabs(a[i] - b[i])));
  }
  return m;
}

// The cube walk on its own: along random rays clipped to the volume it visits exactly the
// cubes a brute-force ray/box test finds, front to back, each from where it left the last.
void TestCubeWalk()
{
  const int dims[3] = { 48, 40, 36 };
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> position(-40, 90), inVolume(0, 35);
  const double eps = 1e-9;
  const double lo[3] = { 0, 0, 0 }, hi[3] = { dims[0] - 1.0, dims[1] - 1.0, dims[2] - 1.0 };
  int rays = 0;
  std::int64_t cubes = 0;
  for (int level : { 0, 2, 3, 4 })
  {
    const CubeLattice L = CubeLattice::FromLevel(dims, level);
    for (int r = 0; r < 400; ++r)
    {
      // From anywhere around the volume towards a point inside it.
      double o[3], d[3];
      for (int a = 0; a < 3; ++a)
      {
        o[a] = position(rng);
        d[a] = inVolume(rng) - o[a];
      }
      if (r % 10 == 0)
      {
        d[r / 10 % 3] = 0; // rays parallel to a lattice plane (never on one: o is random)
      }
      const double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
      for (double& c : d)
      {
        c /= len;
      }
      double t0 = 0, t1 = INFINITY;
      if (!ClipToBox(o, d, lo, hi, t0, t1))
      {
        continue;
      }
      ++rays;
      // Brute force: every cube's box [i c, (i + 1) c] against the clipped ray, front to back.
      struct Visit
      {
        std::int64_t Cube;
        double Entry, Exit;
      };
      std::vector<Visit> brute;
      for (int k = 0; k < L.CubeDims[2]; ++k)
      {
        for (int j = 0; j < L.CubeDims[1]; ++j)
        {
          for (int i = 0; i < L.CubeDims[0]; ++i)
          {
            const int ijk[3] = { i, j, k };
            double blo[3], bhi[3];
            for (int a = 0; a < 3; ++a)
            {
              blo[a] = ijk[a] * static_cast<double>(L.CubeSize[a]);
              bhi[a] = (ijk[a] + 1) * static_cast<double>(L.CubeSize[a]);
            }
            double e = t0, x = t1;
            if (ClipToBox(o, d, blo, bhi, e, x) && x - e > eps)
            {
              brute.push_back({ L.CubeIndex(i, j, k), e, x });
            }
          }
        }
      }
      std::sort(brute.begin(), brute.end(),
        [](const Visit& a, const Visit& b) { return a.Entry < b.Entry; });

      std::vector<Visit> walked;
      // Where the ray leaves the volume through a face on the lattice's boundary, rounding may
      // put that crossing a hair before t1: the walk then ends in a cube outside the lattice,
      // entered at t1 (up to rounding), which holds nothing.
      const double tol = eps * (1 + std::fabs(t1));
      CubeWalk walk(L, o, d, t0, t1);
      bool leftEarly = false;
      for (int guard = 0; walk.InRange() && guard < 10000; ++guard)
      {
        if (walk.InLattice())
        {
          walked.push_back({ walk.GetCubeIndex(), walk.GetEntry(), walk.GetExit() });
        }
        else
        {
          leftEarly = !walk.IsLast() || std::fabs(walk.GetEntry() - t1) > tol;
        }
        if (walk.IsLast())
        {
          break;
        }
        walk.Advance();
      }
      PARC_CHECK(
        !leftEarly, "level %d ray %d: the walk left the lattice inside the volume", level, r);
      PARC_CHECK(
        !walked.empty() && walked.front().Entry == t0 && std::fabs(walked.back().Exit - t1) <= tol,
        "level %d ray %d: the walk does not span [t0, t1]", level, r);
      bool continuous = true;
      for (std::size_t n = 1; n < walked.size(); ++n)
      {
        continuous =
          continuous && walked[n].Entry == walked[n - 1].Exit && walked[n].Exit >= walked[n].Entry;
      }
      PARC_CHECK(
        continuous, "level %d ray %d: a cube does not start where the last one ended", level, r);
      std::vector<std::int64_t> walkedCubes, bruteCubes;
      for (const Visit& v : walked)
      {
        if (v.Exit - v.Entry > eps) // corners crossed in passing have no length
        {
          walkedCubes.push_back(v.Cube);
        }
      }
      for (const Visit& v : brute)
      {
        bruteCubes.push_back(v.Cube);
      }
      cubes += static_cast<std::int64_t>(walkedCubes.size());
      PARC_CHECK(walkedCubes == bruteCubes,
        "level %d ray %d: walked %zu cubes, brute force finds %zu", level, r, walkedCubes.size(),
        bruteCubes.size());
    }
  }
  std::printf(
    "cube walk: %d random rays, %lld cubes visited\n", rays, static_cast<long long>(cubes));
  PARC_CHECK(rays > 1000, "only %d random rays met the volume", rays);
}

// Scan conversion against a brute-force ray/box test of every non-empty cube, on seeded random
// occupancies and views (parallel and perspective, far, near and inside): every ray that crosses
// a non-empty cube gets bounds around that crossing (conservative), and a pixel whose ray meets
// none is covered only next to one that does (the edges are widened by a hundredth of a pixel,
// not by the face's bounding box).
// RayBounds' rectangle is the smallest holding every pixel whose bounds meet (front <= back),
// or empty (all 0) when none does: checked pixel by pixel.
void CheckBoundingRectangle(const RayBounds& b, int round)
{
  int x0 = b.Width, x1 = 0, y0 = b.Height, y1 = 0;
  for (int y = 0; y < b.Height; ++y)
  {
    for (int x = 0; x < b.Width; ++x)
    {
      const std::size_t p = static_cast<std::size_t>(y) * b.Width + x;
      if (b.Front[p] <= b.Back[p])
      {
        x0 = std::min(x0, x);
        x1 = std::max(x1, x + 1);
        y0 = std::min(y0, y);
        y1 = std::max(y1, y + 1);
      }
    }
  }
  if (x0 >= x1)
  {
    x0 = x1 = y0 = y1 = 0;
  }
  PARC_CHECK(b.X0 == x0 && b.X1 == x1 && b.Y0 == y0 && b.Y1 == y1,
    "round %d: bounding rectangle [%d, %d) x [%d, %d), the pixels' is [%d, %d) x [%d, %d)", round,
    b.X0, b.X1, b.Y0, b.Y1, x0, x1, y0, y1);
}

void TestScanConversionBounds()
{
  std::mt19937 rng(1613);
  const int dims[3] = { 41, 34, 29 };
  long long crossing = 0, widened = 0;
  for (int round = 0; round < 24; ++round)
  {
    Occupancy occ;
    occ.Lattice = CubeLattice::FromLevel(dims, 2 + round % 3);
    occ.Origin = { { static_cast<int>(rng() % 3) - 1, 0, static_cast<int>(rng() % 2) } };
    const CubeLattice& L = occ.Lattice;
    const double density = std::uniform_real_distribution<double>(0.05, 0.6)(rng);
    occ.NonEmpty.assign(static_cast<std::size_t>(L.GetNumberOfCubes()), 0);
    for (auto& c : occ.NonEmpty)
    {
      c = std::uniform_real_distribution<double>(0, 1)(rng) < density;
    }
    occ.BuildFaces();
    // The strips tile the boundary faces (BoundaryFaces) exactly once, in (cube, side) order.
    {
      std::vector<int> covered(6 * static_cast<std::size_t>(L.GetNumberOfCubes()), 0);
      bool inside = true, ordered = true;
      for (std::size_t f = 0; f < occ.Faces.size(); ++f)
      {
        const FaceStrip& strip = occ.Faces[f];
        const int u = (strip.Side / 2 + 1) % 3, v = (strip.Side / 2 + 2) % 3;
        int c[3] = { static_cast<int>(strip.Cube % L.CubeDims[0]),
          static_cast<int>(strip.Cube / L.CubeDims[0] % L.CubeDims[1]),
          static_cast<int>(strip.Cube / L.CubeDims[0] / L.CubeDims[1]) };
        for (int r = 0; r < strip.Rows; ++r)
        {
          for (int q = 0; q < strip.Count; ++q)
          {
            int at[3] = { c[0], c[1], c[2] };
            at[u] += q;
            at[v] += r;
            inside = inside && at[u] < L.CubeDims[u] && at[v] < L.CubeDims[v];
            if (inside)
            {
              ++covered[6 * L.CubeIndex(at[0], at[1], at[2]) + strip.Side];
            }
          }
        }
        ordered = ordered &&
          (f == 0 ||
            std::make_pair(occ.Faces[f - 1].Cube, occ.Faces[f - 1].Side) <
              std::make_pair(strip.Cube, strip.Side));
      }
      std::vector<int> expected(covered.size(), 0);
      for (const auto& face : BoundaryFaces(L, occ.NonEmpty))
      {
        expected[6 * face.first + face.second] = 1;
      }
      PARC_CHECK(inside && ordered && covered == expected,
        "round %d: the face strips do not tile the boundary faces once each, in order", round);
    }
    std::uniform_real_distribution<double> unit(-1, 1);
    const double target[3] = { 20 + 8 * unit(rng), 17 + 6 * unit(rng), 14 + 5 * unit(rng) };
    double dir[3] = { unit(rng), unit(rng), unit(rng) };
    const double len = std::sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
    const double distance = round % 4 == 3 ? 0.0 : (round % 4 == 2 ? 30.0 : 90.0);
    const double eye[3] = { target[0] + distance * dir[0] / len,
      target[1] + distance * dir[1] / len, target[2] + distance * dir[2] / len };
    const bool perspective = round % 2 == 1 || distance == 0;
    const double lookAt[3] = { target[0] + (distance == 0 ? dir[0] : 0),
      target[1] + (distance == 0 ? dir[1] : 0), target[2] + (distance == 0 ? dir[2] : 0) };
    const RayGeometry g = MakeGeometry(perspective, eye, distance == 0 ? lookAt : target, 72);
    RayBounds bounds;
    ScanConvert(occ, g, bounds);
    CheckBoundingRectangle(bounds, round);
    const int W = g.Width, H = g.Height;
    std::vector<std::uint8_t> hit(static_cast<std::size_t>(W) * H, 0);
    for (int p = 0; p < W * H; ++p)
    {
      const float* o = &g.Origins[3 * p];
      const float* d = &g.Directions[3 * p];
      double first = INFINITY, last = -INFINITY;
      for (std::int64_t c = 0; c < L.GetNumberOfCubes(); ++c)
      {
        if (!occ.NonEmpty[c])
        {
          continue;
        }
        const int ijk[3] = { static_cast<int>(c % L.CubeDims[0]),
          static_cast<int>((c / L.CubeDims[0]) % L.CubeDims[1]),
          static_cast<int>(c / (static_cast<std::int64_t>(L.CubeDims[0]) * L.CubeDims[1])) };
        double t0 = perspective ? 0.0 : -INFINITY, t1 = INFINITY;
        for (int a = 0; a < 3 && t0 <= t1; ++a)
        {
          const double lo = occ.Origin[a] + L.FirstSample(a, ijk[a]);
          const double hi = occ.Origin[a] + L.LastSample(a, ijk[a]);
          if (d[a] == 0)
          {
            t1 = (o[a] < lo || o[a] > hi) ? -INFINITY : t1;
            continue;
          }
          const double ta = (lo - o[a]) / d[a], tb = (hi - o[a]) / d[a];
          t0 = std::max(t0, std::min(ta, tb));
          t1 = std::min(t1, std::max(ta, tb));
        }
        if (t1 > t0 + 1e-3) // a real crossing, not a graze along an edge
        {
          first = std::min(first, t0);
          last = std::max(last, t1);
        }
      }
      if (first <= last)
      {
        hit[p] = 1;
        ++crossing;
        const double tol = 1e-4 * (1 + std::fabs(first) + std::fabs(last));
        PARC_CHECK(bounds.Front[p] <= first + tol && bounds.Back[p] >= last - tol,
          "round %d pixel %d: bounds [%g, %g] clip the crossing [%g, %g]", round, p,
          bounds.Front[p], bounds.Back[p], first, last);
      }
    }
    for (int y = 0; y < H; ++y)
    {
      for (int x = 0; x < W; ++x)
      {
        const int p = y * W + x;
        if (hit[p] || bounds.Front[p] > bounds.Back[p])
        {
          continue;
        }
        ++widened;
        bool nextToHit = false;
        for (int dy = -1; dy <= 1; ++dy)
        {
          for (int dx = -1; dx <= 1; ++dx)
          {
            const int xx = x + dx, yy = y + dy;
            nextToHit = nextToHit || (xx >= 0 && yy >= 0 && xx < W && yy < H && hit[yy * W + xx]);
          }
        }
        PARC_CHECK(nextToHit, "round %d pixel (%d, %d): covered, but no ray near it meets a cube",
          round, x, y);
      }
    }
  }
  std::printf("scan conversion: %lld rays cross non-empty cubes, %lld more covered at edges\n",
    crossing, widened);
  PARC_CHECK(crossing > 20000, "only %lld rays met a non-empty cube", crossing);
}

void TestSkippingIsExact()
{
  const double eyes[][3] = { { 24, 20, -80 }, { 24, -70, 18 }, { -60, 70, 90 }, { 130, 20, 18 },
    { 20, 21, 17 } };
  for (int level : { 2, 3, 4 })
  {
    Setup s(level, 0.5);
    for (const auto& eye : eyes)
    {
      for (bool perspective : { false, true })
      {
        const double target[3] = { 24, 20, 18 };
        if (!perspective && eye[0] == 20)
        {
          continue; // the inside view only makes sense for a perspective camera
        }
        const RayGeometry g = MakeGeometry(perspective, eye, target, 96);
        RayBounds bounds;
        ScanConvert(s.Occ, g, bounds);
        CastOptions on, off;
        on.SampleDistance = off.SampleDistance = 0.5;
        off.SkipEmptySpace = false;
        on.EarlyTermination = off.EarlyTermination = false;
        std::vector<float> a, b, da, db;
        CastStatistics sa, sb;
        CastRays(s.Volume, s.Tables, s.Shading, s.Occ, &bounds, g, on, nullptr, a, da, sa);
        CastRays(s.Volume, s.Tables, s.Shading, s.Occ, nullptr, g, off, nullptr, b, db, sb);
        const double diff = MaxDifference(a, b);
        PARC_CHECK(diff <= 1e-6, "level %d eye (%g %g %g) %s: skipping changed the image by %g",
          level, eye[0], eye[1], eye[2], perspective ? "perspective" : "parallel", diff);
        PARC_CHECK(sa.VisibleSamples == sb.VisibleSamples, "visible samples %lld vs %lld",
          static_cast<long long>(sa.VisibleSamples), static_cast<long long>(sb.VisibleSamples));
        PARC_CHECK(sa.Samples <= sb.Samples, "skipping took more samples");
        if (level == 3 && eye[2] == -80 && perspective)
        {
          std::printf(
            "level 3 front view: %lld samples with skipping, %lld without (%.1f%%); %lld visible\n",
            static_cast<long long>(sa.Samples), static_cast<long long>(sb.Samples),
            100.0 * sa.Samples / sb.Samples, static_cast<long long>(sa.VisibleSamples));
          PARC_CHECK(sa.Samples < sb.Samples / 2, "skipping saved too little");
        }
      }
    }
  }
}

void TestThreadsAndTermination()
{
  Setup s(3, 0.5, true);
  const double eye[3] = { -40, 60, -70 }, target[3] = { 24, 20, 18 };
  const RayGeometry g = MakeGeometry(true, eye, target, 80);
  RayBounds bounds;
  ScanConvert(s.Occ, g, bounds);
  CastOptions o;
  o.SampleDistance = 0.5;
  std::vector<float> ref, refDepth;
  CastStatistics stats;
  vtkSMPTools::SetBackend("Sequential");
  CastRays(s.Volume, s.Tables, s.Shading, s.Occ, &bounds, g, o, nullptr, ref, refDepth, stats);
  vtkSMPTools::SetBackend("STDThread");
  for (int threads : { 2, 3, 7 })
  {
    vtkSMPTools::Initialize(threads);
    std::vector<float> img, depth;
    CastRays(s.Volume, s.Tables, s.Shading, s.Occ, &bounds, g, o, nullptr, img, depth, stats);
    PARC_CHECK(img == ref && depth == refDepth,
      "%d threads: image differs from sequential (max %g)", threads, MaxDifference(img, ref));
  }
  // Early termination drops at most 1 - opacity threshold per channel.
  CastOptions full = o;
  full.EarlyTermination = false;
  std::vector<float> all, d2;
  CastStatistics fullStats;
  CastRays(s.Volume, s.Tables, s.Shading, s.Occ, &bounds, g, full, nullptr, all, d2, fullStats);
  PARC_CHECK(MaxDifference(all, ref) <= 1.0 - o.EarlyTerminationOpacity + 1e-6,
    "termination error %g", MaxDifference(all, ref));
  PARC_CHECK(stats.EarlyTerminated > 0 && fullStats.EarlyTerminated == 0,
    "termination counters %lld / %lld", static_cast<long long>(stats.EarlyTerminated),
    static_cast<long long>(fullStats.EarlyTerminated));
}

// Samples sit at t = k * step from the ray origin whatever box the ray is clipped to: the
// front and back halves of the volume, composited, equal the whole.
void TestWorldFixedLattice()
{
  Setup s(3, 0.5);
  const double eye[3] = { 24, 20, -60 }, target[3] = { 24, 20, 18 };
  const RayGeometry g = MakeGeometry(true, eye, target, 64);
  CastOptions whole, front, back;
  whole.SampleDistance = front.SampleDistance = back.SampleDistance = 0.5;
  whole.EarlyTermination = front.EarlyTermination = back.EarlyTermination = false;
  whole.SkipEmptySpace = front.SkipEmptySpace = back.SkipEmptySpace = false;
  // Split at z = 17.3: a plane between samples along the rays, never exactly on one.
  front.Bounds = { { 0, 47, 0, 39, 0, 17.3 } };
  back.Bounds = { { 0, 47, 0, 39, std::nextafter(17.3, 100.0), 35 } };
  std::vector<float> w, f, b, d;
  CastStatistics sw, sf, sb;
  CastRays(s.Volume, s.Tables, s.Shading, s.Occ, nullptr, g, whole, nullptr, w, d, sw);
  CastRays(s.Volume, s.Tables, s.Shading, s.Occ, nullptr, g, front, nullptr, f, d, sf);
  CastRays(s.Volume, s.Tables, s.Shading, s.Occ, nullptr, g, back, nullptr, b, d, sb);
  std::vector<float> over(w.size());
  for (std::size_t p = 0; p < w.size(); p += 4)
  {
    for (int c = 0; c < 4; ++c)
    {
      over[p + c] = f[p + c] + (1 - f[p + 3]) * b[p + c];
    }
  }
  PARC_CHECK(MaxDifference(over, w) <= 1e-5, "front over back differs from the whole by %g",
    MaxDifference(over, w));
  PARC_CHECK(sf.Samples + sb.Samples == sw.Samples, "samples %lld + %lld vs %lld",
    static_cast<long long>(sf.Samples), static_cast<long long>(sb.Samples),
    static_cast<long long>(sw.Samples));
}

// The functions `s`'s tables sample (as they are now), evaluated exactly: linear between the
// integer nodes, for the reference integrator.
ReferenceFunctions TableFunctions(const Setup& s)
{
  auto lerp = [](const std::vector<float>& t, int stride, int c, double v)
  {
    v = std::min(std::max(v, 0.0), 1300.0);
    const int i = std::min(static_cast<int>(v), 1299);
    const double f = v - i;
    return t[stride * i + c] * (1 - f) + t[stride * (i + 1) + c] * f;
  };
  const std::vector<float> opacity = s.Tables.Opacity, color = s.Tables.Color;
  ReferenceFunctions fn;
  fn.Opacity = [lerp, opacity](double v) { return lerp(opacity, 1, 0, v); };
  fn.Color = [lerp, color](double v, double c[3])
  {
    for (int k = 0; k < 3; ++k)
    {
      c[k] = lerp(color, 3, k, v);
    }
  };
  return fn;
}

// Fast path against the independent reference on the same scene.
void TestAgainstReference()
{
  Setup s(3, 0.25);
  const double eye[3] = { -30, 50, -60 }, target[3] = { 24, 20, 18 };
  const RayGeometry g = MakeGeometry(false, eye, target, 48);
  const ReferenceFunctions fn = TableFunctions(s);
  std::vector<float> ref;
  ReferenceCast(s.Volume, fn, s.Shading, g, 1.0 / 16, nullptr, ref);
  RayBounds bounds;
  ScanConvert(s.Occ, g, bounds);
  for (double step : { 0.25, 1.0 / 16 })
  {
    // The tables must be corrected for the step the casting uses.
    s.Tables.CorrectForStep(step, 1.0);
    CastOptions o;
    o.SampleDistance = step;
    std::vector<float> img, d;
    CastStatistics stats;
    CastRays(s.Volume, s.Tables, s.Shading, s.Occ, &bounds, g, o, nullptr, img, d, stats);
    double se = 0;
    for (std::size_t i = 0; i < ref.size(); ++i)
    {
      se += (ref[i] - img[i]) * (ref[i] - img[i]);
    }
    const double rmse = std::sqrt(se / ref.size());
    std::printf("fast (step %g) vs reference (step 1/16): RMSE %.5f (%.2f/255), max %.4f\n", step,
      rmse, rmse * 255, MaxDifference(ref, img));
    // At the reference's own step only float precision and early termination separate them.
    if (step < 0.1)
    {
      PARC_CHECK(rmse < 0.5 / 255 && MaxDifference(ref, img) < 2.0 / 255, "RMSE %g", rmse);
    }
  }
}

// Integer data far from zero against its range (the randomised differential test's finding:
// int32 in [1420008249, 1420008260] lost its values in float): the volume plus a large integer,
// with the tables moved by the same amount, renders the same picture, bit for bit.
template <typename T>
void CheckIntegerOffset(const Setup& s, const std::vector<float>& base, const RayBounds& bounds,
  const RayGeometry& g, const CastOptions& o, T offset, const char* name)
{
  std::vector<T> samples(s.Samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i)
  {
    samples[i] = static_cast<T>(offset + static_cast<T>(s.Samples[i]));
  }
  VolumeSamples<T> volume;
  volume.Data = samples.data();
  volume.Dims = s.Volume.Dims;
  ClassificationTables tables = s.Tables;
  tables.ScalarMin = static_cast<double>(offset); // exact: the offsets below are doubles,
  // and so is ScalarMax
  tables.ScalarMax = tables.ScalarMin + 1300;
  std::vector<float> img, d;
  CastStatistics stats;
  CastRays(volume, tables, s.Shading, s.Occ, &bounds, g, o, nullptr, img, d, stats);
  const double diff = MaxDifference(base, img);
  std::printf("%s offset by %.17g: max difference %g\n", name, static_cast<double>(offset), diff);
  PARC_CHECK(diff == 0, "%s offset by %.17g: the picture changed by %g", name,
    static_cast<double>(offset), diff);
}

void TestIntegerOffsets()
{
  Setup s(3, 0.5);
  const double eye[3] = { -30, 50, -60 }, target[3] = { 24, 20, 18 };
  const RayGeometry g = MakeGeometry(true, eye, target, 40);
  RayBounds bounds;
  ScanConvert(s.Occ, g, bounds);
  CastOptions o;
  o.SampleDistance = 0.5;
  std::vector<float> base, d;
  CastStatistics stats;
  CastRays(s.Volume, s.Tables, s.Shading, s.Occ, &bounds, g, o, nullptr, base, d, stats);
  PARC_CHECK(stats.VisibleSamples > 500, "only %lld visible samples",
    static_cast<long long>(stats.VisibleSamples));
  CheckIntegerOffset<unsigned short>(s, base, bounds, g, o, 64000, "uint16");
  CheckIntegerOffset<int>(s, base, bounds, g, o, 1420008249, "int32");
  CheckIntegerOffset<int>(s, base, bounds, g, o, -2147480000, "int32");
  CheckIntegerOffset<unsigned int>(s, base, bounds, g, o, 4294960000u, "uint32");
  // 64 bits: offsets whose ends (offset + 1300) doubles hold exactly (the tables' range is in
  // double), far beyond float's 24 bits.
  CheckIntegerOffset<long long>(s, base, bounds, g, o, (1LL << 54) + 4 * 12345LL, "int64");
  CheckIntegerOffset<long long>(s, base, bounds, g, o, -(1LL << 54) - 4000, "int64");
  CheckIntegerOffset<unsigned long long>(
    s, base, bounds, g, o, (1ULL << 54) + 4 * 777ULL, "uint64");
}
// The caster writes every pixel of its output (nothing clears it first): casting into the
// image of another view, whose PARC bounds cover other pixels, gives the image of casting into
// an empty one, bit for bit. Seeded random views, both projections, both integrators' paths.
void TestImageReuse()
{
  Setup s(3, 0.5);
  std::mt19937 rng(1717);
  std::uniform_real_distribution<double> angle(0.0, 6.283185307179586), unit(0.0, 1.0);
  std::vector<float> reused, reusedDepth;
  for (int round = 0; round < 8; ++round)
  {
    const double a = angle(rng), e = 0.3 + 0.8 * unit(rng), r = 60 + 80 * unit(rng);
    const double target[3] = { 24 + 10 * (unit(rng) - 0.5), 20, 18 };
    const double eye[3] = { target[0] + r * std::cos(a) * std::cos(e),
      target[1] + r * std::sin(a) * std::cos(e), target[2] + r * std::sin(e) };
    const RayGeometry g = MakeGeometry(round % 2 == 0, eye, target, 24 + 8 * (round % 3));
    RayBounds bounds;
    ScanConvert(s.Occ, g, bounds);
    CastOptions o;
    o.SampleDistance = 0.5 + 0.25 * (round % 3);
    o.SkipEmptySpace = round % 4 != 3;
    std::vector<float> fresh, freshDepth;
    CastStatistics a1, a2;
    CastRays(s.Volume, s.Tables, s.Shading, s.Occ, &bounds, g, o, nullptr, fresh, freshDepth, a1);
    CastRays(s.Volume, s.Tables, s.Shading, s.Occ, &bounds, g, o, nullptr, reused, reusedDepth, a2);
    PARC_CHECK(reused == fresh && reusedDepth == freshDepth,
      "round %d: casting into the previous view's image changed the picture (max %g)", round,
      MaxDifference(reused, fresh));
    // The next round casts into an image full of this one's colours, and of NaN in one pixel.
    if (!reused.empty())
    {
      reused[rng() % reused.size()] = NAN;
    }
  }
}

// The cell mask (the second skipping level) on random volumes and tables of several types: a
// clear cell never holds a sample with opacity > 0 (checked at random points in it, in the
// sampler's own arithmetic), and casting with the mask gives the image of casting without it,
// bit for bit, with fewer samples interpolated.
template <typename T, bool Offset>
int CountOpaqueInClearCells(const VolumeSamples<T>& volume, const ClassificationTables& tables,
  const CellMask& mask, const SampleOffset& offset, std::mt19937& rng)
{
  const Sampler<T, Offset> sampler(volume, offset.Bits);
  const TableCoordinate<T> coordinate(tables, offset.Value);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  int wrong = 0;
  const int* d = volume.Dims.data();
  for (int z = 0; z < std::max(d[2] - 1, 1); ++z)
  {
    for (int y = 0; y < std::max(d[1] - 1, 1); ++y)
    {
      for (int x = 0; x < std::max(d[0] - 1, 1); ++x)
      {
        if (mask.Get(x, y, z))
        {
          continue;
        }
        for (int k = 0; k < 12; ++k)
        {
          // Corners and faces too: fractions 0 and 1 are where rounding bites.
          const float f[3] = { k < 2 ? float(k) : unit(rng), k < 4 ? float(k & 1) : unit(rng),
            unit(rng) };
          const float p[3] = { x + f[0], y + f[1], z + f[2] };
          const float u = coordinate(sampler.Value(sampler.Locate(p)));
          wrong += Lookup(tables.Opacity.data(), tables.Size, u) > 0 ? 1 : 0;
        }
      }
    }
  }
  return wrong;
}

// The casting loop is compiled for the baseline instruction set and for AVX2 (picked by the
// CPU): both must give the same bits. `image` and `depth` were cast with the CPU's choice.
template <typename T>
void CheckInstructionSets(const char* name, const VolumeSamples<T>& volume,
  const ClassificationTables& tables, const ShadingParameters& shading, const Occupancy& occ,
  const RayBounds* bounds, const RayGeometry& g, const CastOptions& options,
  const std::vector<float>& image, const std::vector<float>& depth)
{
  CastOptions baseline = options;
  baseline.BaselineInstructionsOnly = true;
  std::vector<float> b, db;
  CastStatistics sb;
  CastRays(volume, tables, shading, occ, bounds, g, baseline, nullptr, b, db, sb);
  PARC_CHECK(b == image && db == depth,
    "%s: the baseline instruction set's image differs from the CPU's choice (max %g)", name,
    MaxDifference(b, image));
}

// CellMask::FullCubes against its meaning: every sample position in a full cube (random points
// of its box in the lattice, moved to the caster's index space by the occupancy's Origin and
// clamped as the samplers clamp) falls in a cell whose bit is set; and a cube that is not full
// has a clear cell among those its positions fall in.
void CheckFullCubes(const char* name, const Occupancy& occ, std::mt19937& rng)
{
  const CellMask& mask = occ.Cells;
  const CubeLattice& L = occ.Lattice;
  PARC_CHECK(mask.FullCubes.size() == occ.NonEmpty.size(), "%s: %zu full-cube flags for %zu cubes",
    name, mask.FullCubes.size(), occ.NonEmpty.size());
  if (mask.FullCubes.size() != occ.NonEmpty.size())
  {
    return;
  }
  const SampleGrid grid(mask.Dims);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int full = 0, notFull = 0, wrong = 0;
  for (int k = 0; k < L.CubeDims[2]; ++k)
  {
    for (int j = 0; j < L.CubeDims[1]; ++j)
    {
      for (int i = 0; i < L.CubeDims[0]; ++i)
      {
        const int c[3] = { i, j, k };
        const bool isFull = mask.FullCubes[L.CubeIndex(i, j, k)] != 0;
        // The cells of the cube's positions, found by visiting positions on a fine grid plus
        // random ones (every cell of a cube of a few cells is met).
        bool allSet = true, any = false;
        for (int r = 0; r < 400; ++r)
        {
          int cell[3];
          bool inside = true;
          for (int a = 0; a < 3; ++a)
          {
            const double f = r < 343 ? ((r /
                                          (a == 0      ? 1
                                              : a == 1 ? 7
                                                       : 49)) %
                                           7 +
                                         0.5) /
                7
                                     : unit(rng);
            const double x = (c[a] + f) * L.CubeSize[a] + occ.Origin[a];
            inside = inside && x >= 0 && x <= grid.Max[a];
            cell[a] =
              grid.Corner(static_cast<float>(std::min<double>(std::max(x, 0.0), grid.Max[a])), a);
          }
          if (!inside)
          {
            continue;
          }
          any = true;
          allSet = allSet && mask.Get(cell[0], cell[1], cell[2]);
        }
        wrong += isFull && !(any && allSet) ? 1 : 0;
        wrong += !isFull && any && allSet && occ.NonEmpty[L.CubeIndex(i, j, k)] ? 1 : 0;
        full += isFull ? 1 : 0;
        notFull += isFull ? 0 : 1;
      }
    }
  }
  PARC_CHECK(wrong == 0, "%s: %d cubes flagged full (or not) wrongly (%d full, %d not)", name,
    wrong, full, notFull);
}

template <typename T>
void CheckCellMask(const char* name, const std::vector<T>& samples, const int dims[3], double lo,
  double hi, std::mt19937& rng)
{
  VolumeSamples<T> volume;
  volume.Data = samples.data();
  volume.Dims = { { dims[0], dims[1], dims[2] } };
  ClassificationTables tables;
  tables.ScalarMin = lo;
  tables.ScalarMax = hi;
  tables.Size = 64 + static_cast<int>(rng() % 400);
  tables.Opacity.assign(tables.Size, 0.0f);
  tables.Color.assign(3 * tables.Size, 0.5f);
  // A few random bands of opacity, some one entry wide, over a transparent table.
  std::uniform_int_distribution<int> at(0, tables.Size - 1);
  const int bands = 1 + static_cast<int>(rng() % 3);
  for (int b = 0; b < bands; ++b)
  {
    const int e0 = at(rng), width = static_cast<int>(rng() % 6);
    for (int e = e0; e <= std::min(e0 + width, tables.Size - 1); ++e)
    {
      tables.Opacity[e] = 0.05f + 0.9f * static_cast<float>(rng() % 100) / 100;
    }
  }
  tables.CorrectForStep(0.7, 1.0);
  Occupancy occ;
  occ.Lattice = CubeLattice::FromLevel(dims, 2);
  occ.NonEmpty.assign(static_cast<std::size_t>(occ.Lattice.GetNumberOfCubes()), 1);
  occ.BuildFaces();
  const std::int64_t set = BuildCellMask(volume, tables, occ, occ.Cells);
  const SampleOffset offset = ChooseSampleOffset<T>(tables);
  const int wrong = std::is_integral<T>::value && offset.Bits != 0
    ? CountOpaqueInClearCells<T, std::is_integral<T>::value>(volume, tables, occ.Cells, offset, rng)
    : CountOpaqueInClearCells<T, false>(volume, tables, occ.Cells, SampleOffset(), rng);
  PARC_CHECK(wrong == 0, "%s: %d samples with opacity > 0 in cells the mask clears", name, wrong);
  PARC_CHECK(set == occ.Cells.CountSet(), "%s: %lld cells reported set, %lld are", name,
    static_cast<long long>(set), static_cast<long long>(occ.Cells.CountSet()));
  CheckFullCubes(name, occ, rng);
  {
    // A piece's lattice placed off the caster's sample 0, as a rank's is.
    Occupancy shifted = occ;
    shifted.Origin = { { -1, 2, -3 } };
    BuildCellMask(volume, tables, shifted, shifted.Cells);
    CheckFullCubes(name, shifted, rng);
  }
  if (std::is_integral<T>::value && sizeof(T) <= 2)
  {
    // Exact for 8- and 16-bit samples (no widening): a cell is set when a table entry with
    // opacity > 0 lies between its corners' lowest and highest table coordinates.
    const TableCoordinate<T> coordinate(tables, offset.Value);
    const SampleGrid grid(volume.Dims);
    int wrongBits = 0;
    for (int z = 0; z <= grid.Last[2]; ++z)
    {
      for (int y = 0; y <= grid.Last[1]; ++y)
      {
        for (int x = 0; x <= grid.Last[0]; ++x)
        {
          double mn = INFINITY, mx = -INFINITY;
          for (int k = 0; k < 8; ++k)
          {
            const std::int64_t i = x + (k & 1 ? grid.Dx : 0) + grid.Sy * y + (k & 2 ? grid.Dy : 0) +
              grid.Sz * z + (k & 4 ? grid.Dz : 0);
            const double u = coordinate(offset.Bits ? LoadSample<T, true>(samples[i], offset.Bits)
                                                    : LoadSample<T, false>(samples[i], 0));
            mn = std::min(mn, u);
            mx = std::max(mx, u);
          }
          const int e0 =
            static_cast<int>(std::floor(std::min(std::max(mn, 0.0), tables.Size - 1.0)));
          const int e1 =
            static_cast<int>(std::ceil(std::min(std::max(mx, 0.0), tables.Size - 1.0)));
          bool visible = false;
          for (int e = e0; e <= e1; ++e)
          {
            visible = visible || tables.Opacity[e] > 0;
          }
          wrongBits += visible != occ.Cells.Get(x, y, z) ? 1 : 0;
        }
      }
    }
    PARC_CHECK(
      wrongBits == 0, "%s: %d cells set (or clear) against their corners' range", name, wrongBits);
  }
  {
    // Only some cubes non-empty: a cell of a non-empty cube, or one cell beside it, has the
    // bit it has with every cube non-empty; every other cell is clear.
    Occupancy some = occ;
    for (auto& c : some.NonEmpty)
    {
      c = rng() % 2;
    }
    some.Origin = { { static_cast<int>(rng() % 3) - 1, 0, 1 } };
    BuildCellMask(volume, tables, some, some.Cells);
    Occupancy all = occ;
    all.Origin = some.Origin;
    BuildCellMask(volume, tables, all, all.Cells);
    const CubeLattice& L = some.Lattice;
    int wrongBits = 0;
    for (int z = 0; z < some.Cells.Dims[2]; ++z)
    {
      for (int y = 0; y < some.Cells.Dims[1]; ++y)
      {
        for (int x = 0; x < some.Cells.Dims[0]; ++x)
        {
          bool inBox = false;
          for (std::int64_t c = 0; c < L.GetNumberOfCubes() && !inBox; ++c)
          {
            const int ijk[3] = { static_cast<int>(c % L.CubeDims[0]),
              static_cast<int>((c / L.CubeDims[0]) % L.CubeDims[1]),
              static_cast<int>(c / (static_cast<std::int64_t>(L.CubeDims[0]) * L.CubeDims[1])) };
            const int p[3] = { x, y, z };
            bool in = some.NonEmpty[c] != 0;
            for (int a = 0; a < 3 && in; ++a)
            {
              in = p[a] >= L.FirstSample(a, ijk[a]) + some.Origin[a] - 1 &&
                p[a] <= L.LastSample(a, ijk[a]) + some.Origin[a];
            }
            inBox = in;
          }
          const bool expected = inBox && all.Cells.Get(x, y, z);
          wrongBits += expected != some.Cells.Get(x, y, z) ? 1 : 0;
        }
      }
    }
    PARC_CHECK(wrongBits == 0 && some.Cells.CountSet() > 0,
      "%s, some cubes non-empty: %d cells wrong (%lld set)", name, wrongBits,
      static_cast<long long>(some.Cells.CountSet()));
  }

  const double eye[3] = { dims[0] * 0.5 + 7, dims[1] * 0.5 - 40, dims[2] * 0.5 - 60 };
  const double target[3] = { dims[0] * 0.5, dims[1] * 0.5, dims[2] * 0.5 };
  const RayGeometry g = MakeGeometry(true, eye, target, 64);
  RayBounds bounds;
  ScanConvert(occ, g, bounds);
  CastOptions options;
  options.SampleDistance = 0.7;
  std::vector<float> a, b, da, db;
  CastStatistics sa, sb;
  ShadingParameters shading;
  CastRays(volume, tables, shading, occ, &bounds, g, options, nullptr, a, da, sa);
  CheckInstructionSets(name, volume, tables, shading, occ, &bounds, g, options, a, da);
  Occupancy noMask = occ;
  noMask.Cells = CellMask();
  CastRays(volume, tables, shading, noMask, &bounds, g, options, nullptr, b, db, sb);
  PARC_CHECK(
    a == b && da == db, "%s: the cell mask changed the image (max %g)", name, MaxDifference(a, b));
  PARC_CHECK(sa.VisibleSamples == sb.VisibleSamples && sa.Samples <= sb.Samples &&
      sa.SamplePositions == sb.SamplePositions,
    "%s: visible %lld vs %lld, interpolated %lld vs %lld", name,
    static_cast<long long>(sa.VisibleSamples), static_cast<long long>(sb.VisibleSamples),
    static_cast<long long>(sa.Samples), static_cast<long long>(sb.Samples));
}

void TestCellMask()
{
  std::mt19937 rng(2026);
  const int dims[3] = { 23, 17, 19 };
  const std::size_t n = static_cast<std::size_t>(dims[0]) * dims[1] * dims[2];
  for (int round = 0; round < 6; ++round)
  {
    // Smooth blobs plus noise, so that cells hold both narrow and wide value ranges.
    std::vector<double> field(n);
    std::normal_distribution<double> noise(0.0, 0.05);
    const double cx = rng() % dims[0], cy = rng() % dims[1], cz = rng() % dims[2];
    for (int z = 0; z < dims[2]; ++z)
    {
      for (int y = 0; y < dims[1]; ++y)
      {
        for (int x = 0; x < dims[0]; ++x)
        {
          const double r2 = (x - cx) * (x - cx) + (y - cy) * (y - cy) + (z - cz) * (z - cz);
          field[x + dims[0] * (y + static_cast<std::size_t>(dims[1]) * z)] =
            std::min(1.0, std::max(0.0, std::exp(-r2 / 60.0) + noise(rng)));
        }
      }
    }
    std::vector<unsigned char> u8(n);
    std::vector<unsigned short> u16(n); // 12 bits, as CT scanners store them
    std::vector<short> i16(n);          // far from zero against its range: the offset path
    std::vector<float> f32(n);
    std::vector<double> f64(n);
    for (std::size_t i = 0; i < n; ++i)
    {
      u8[i] = static_cast<unsigned char>(255 * field[i]);
      u16[i] = static_cast<unsigned short>(4095 * field[i]);
      i16[i] = static_cast<short>(30000 + 300 * field[i]);
      f32[i] = static_cast<float>(1e6 + 3 * field[i]); // float far from zero, rounded
      f64[i] = -2e-3 * field[i];
    }
    // NaN and infinite voxels in the float volume.
    for (int k = 0; k < 12; ++k)
    {
      f32[rng() % n] = k % 3 == 0 ? NAN : (k % 3 == 1 ? INFINITY : -INFINITY);
    }
    CheckCellMask("uint8", u8, dims, 0, 255, rng);
    CheckCellMask("uint16", u16, dims, 0, 4095, rng);
    CheckCellMask("int16 offset", i16, dims, 30000, 30300, rng);
    CheckCellMask("float far from zero", f32, dims, 1e6, 1e6 + 3, rng);
    CheckCellMask("double", f64, dims, -2e-3, 0, rng);
  }
}

// Shaded casts of `v` through `s`'s cubes, tables and shading, in one perspective view: with
// the stored gradients `stored` and with gradients at the samples, each in both instruction
// sets (CheckInstructionSets).
struct StoredAndAtSamples
{
  std::vector<float> Stored, AtSamples, StoredDepth, AtSamplesDepth;
  std::int64_t Visible = 0; // visible samples of the stored cast
  bool Same() const { return Stored == AtSamples && StoredDepth == AtSamplesDepth; }
};

template <typename T>
StoredAndAtSamples CastStoredAndAtSamples(
  VolumeSamples<T> v, const std::vector<float>& stored, const Setup& s)
{
  const double eye[3] = { -40, 60, -70 }, target[3] = { 24, 20, 18 };
  const RayGeometry g = MakeGeometry(true, eye, target, 72);
  RayBounds bounds;
  ScanConvert(s.Occ, g, bounds);
  CastOptions o;
  o.SampleDistance = 0.5;
  StoredAndAtSamples c;
  CastStatistics sa, sb;
  v.Gradient = stored.data();
  CastRays(v, s.Tables, s.Shading, s.Occ, &bounds, g, o, nullptr, c.Stored, c.StoredDepth, sa);
  CheckInstructionSets("shaded, stored gradients", v, s.Tables, s.Shading, s.Occ, &bounds, g, o,
    c.Stored, c.StoredDepth);
  v.Gradient = nullptr;
  v.GradientAtSamples = true;
  CastRays(
    v, s.Tables, s.Shading, s.Occ, &bounds, g, o, nullptr, c.AtSamples, c.AtSamplesDepth, sb);
  CheckInstructionSets("shaded, gradients at the samples", v, s.Tables, s.Shading, s.Occ, &bounds,
    g, o, c.AtSamples, c.AtSamplesDepth);
  c.Visible = sa.VisibleSamples;
  return c;
}

// Gradients computed at the samples are the stored ones, bit for bit: shaded and with gradient
// opacity, trilinear and nearest, on the blobs (whose shell reaches the border planes) with
// flat and anisotropic spacing.
void TestGradientsAtSamples()
{
  for (bool linear : { true, false })
  {
    for (int variant = 0; variant < 2; ++variant)
    {
      Setup s(3, 0.5, true);
      s.Volume.Linear = linear;
      s.Volume.Spacing =
        variant ? std::array<double, 3>{ { 0.7, 1.3, 2.0 } } : std::array<double, 3>{ { 1, 1, 1 } };
      s.Shading.Enabled = true;
      s.Tables.GradientOpacity.assign(64, 0.0f);
      for (int i = 0; i < 64; ++i)
      {
        s.Tables.GradientOpacity[i] = std::min(1.0f, 0.2f + i / 40.0f);
      }
      std::vector<float> stored;
      double maxMagnitude = 0, unit = 1;
      ComputeGradients(s.Volume, stored, maxMagnitude, unit);
      s.Tables.GradientMax = maxMagnitude;
      s.Volume.GradientUnit = unit;
      std::vector<float> none;
      double maxWithout = 0, unitWithout = 1;
      ComputeGradients(s.Volume, none, maxWithout, unitWithout, nullptr, false);
      PARC_CHECK(none.empty() && maxWithout == maxMagnitude && unitWithout == unit,
        "without storing: %zu gradients kept, max %g vs %g, unit %g vs %g", none.size(), maxWithout,
        maxMagnitude, unitWithout, unit);
      const StoredAndAtSamples c = CastStoredAndAtSamples(s.Volume, stored, s);
      PARC_CHECK(c.Same() && c.Visible > 0,
        "%s spacing %d: gradients at the samples differ from the stored ones (max %g)",
        linear ? "trilinear" : "nearest", variant, MaxDifference(c.Stored, c.AtSamples));
    }
  }
}

// Packed stored gradients (8-bit data, PackedGradients: one word per voxel) give the float rule's
// bits: a sampler reading them equals one computing the gradients at the samples, at random
// positions of random 8-bit volumes (full-range noise, flat and two-sample axes, spacings of
// powers of two, decoded in float, and spacings that are not, decoded in double; a foreign unit
// as a piece of a larger range gets), trilinear and nearest; and so do whole shaded casts, in
// both instruction sets.
template <typename T>
struct PackedCase
{
  VolumeSamples<T> V;
  std::vector<T> Data;
  std::vector<float> Stored;
  double Unit = 1;
  bool Powers = false;

  // 1 to 6 samples per axis (flat and two-sample axes), spacings of powers of two where
  // n % 4 < 2 (decoded in float), others otherwise; values full-range noise with 20% at the
  // type's extremes or (`small`) below 120; trilinear or nearest; the packed store computed.
  PackedCase(std::mt19937& rng, int n, bool small = false)
  {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    this->Powers = n % 4 < 2;
    for (int a = 0; a < 3; ++a)
    {
      this->V.Dims[a] = 1 + static_cast<int>(rng() % 6);
      this->V.Spacing[a] =
        this->Powers ? std::ldexp(1.0, static_cast<int>(rng() % 5) - 2) : 0.3 + 3.4 * u(rng);
    }
    this->Data.resize(
      static_cast<std::size_t>(this->V.Dims[0]) * this->V.Dims[1] * this->V.Dims[2]);
    for (T& x : this->Data)
    {
      const int r = static_cast<int>(rng() % 10);
      x = small  ? static_cast<T>(rng() % 120)
        : r == 0 ? std::numeric_limits<T>::min()
        : r == 1 ? std::numeric_limits<T>::max()
                 : static_cast<T>(rng());
    }
    this->V.Data = this->Data.data();
    this->V.Linear = rng() % 3 != 0;
    this->V.PackedGradient = true;
    double maxMagnitude = 0;
    ComputeGradients(this->V, this->Stored, maxMagnitude, this->Unit);
    PARC_CHECK(this->Stored.size() == this->Data.size() + 1, "case %d: %zu words for %zu voxels", n,
      this->Stored.size(), this->Data.size());
  }
  PackedCase(const PackedCase&) = delete; // V points into Data
};

// Position i of a packed check's random positions in `v`: every fourth on the voxels (and the
// border), the rest anywhere in the volume.
template <typename T>
void RandomPosition(std::mt19937& rng, const VolumeSamples<T>& v, int i, float p[3])
{
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int a = 0; a < 3; ++a)
  {
    const double x = i % 4 == 0 ? std::floor(u(rng) * v.Dims[a]) : u(rng) * (v.Dims[a] - 1);
    p[a] = static_cast<float>(std::min(x, v.Dims[a] - 1.0));
  }
}

template <typename T>
void CheckPackedSampler(std::mt19937& rng, int n, int& inFloat)
{
  PackedCase<T> pc(rng, n);
  VolumeSamples<T> v = pc.V;
  const bool powers = pc.Powers;
  VolumeSamples<T> atSamples = v;
  v.Gradient = pc.Stored.data();
  v.GradientUnit = atSamples.GradientUnit = std::ldexp(pc.Unit, static_cast<int>(rng() % 3));
  atSamples.GradientAtSamples = true;
  const Sampler<T> packed(v), computed(atSamples);
  double factor[3];
  for (int a = 0; a < 3; ++a)
  {
    factor[a] = v.Dims[a] > 1 ? GradientFactor(2 * v.Spacing[a], 1.0 / v.GradientUnit) : 0.0;
  }
  const bool fast = PackedDecodesInFloat<T>(factor);
  inFloat += fast;
  PARC_CHECK(fast || !powers, "case %d: power-of-two factors not decoded in float", n);
  int differ = 0;
  for (int i = 0; i < 300; ++i)
  {
    float p[3];
    RandomPosition(rng, v, i, p);
    const Cell c = packed.Locate(p);
    float a[3], b[3];
    packed.Gradient(c, a);
    computed.Gradient(c, b);
    differ += std::memcmp(a, b, sizeof(a)) != 0;
  }
  PARC_CHECK(differ == 0,
    "case %d (%d x %d x %d, %s): %d of 300 packed gradients differ from the rule", n, v.Dims[0],
    v.Dims[1], v.Dims[2], v.Linear ? "trilinear" : "nearest", differ);
}

// 16-bit packed gradients (a shared exponent per voxel: PackedWord) on random volumes (full-range
// noise, or values within a few hundred, where every difference packs as it is; flat and
// two-sample axes; power-of-two and other spacings): each decoded difference is the exact one
// where it is small, else within half the exponent's step, under 1/255 of the voxel's largest,
// with the smallest exponent that holds the fields; a sampler reading the words equals one
// reading their decoded floats bit for bit (trilinear and nearest), and is within that bound of
// the gradients at the samples. Returns how many of the volume's voxels decode exactly.
template <typename T>
double CheckSharedExponentSampler(std::mt19937& rng, int n, int& inFloat)
{
  const bool small = n % 3 == 0;
  PackedCase<T> pc(rng, n, small);
  VolumeSamples<T> v = pc.V;
  const bool powers = pc.Powers;
  const std::vector<T>& data = pc.Data;
  const std::vector<float>& stored = pc.Stored;
  const std::size_t voxels = data.size();
  v.GradientUnit = std::ldexp(pc.Unit, static_cast<int>(rng() % 3));
  double factor[3];
  for (int a = 0; a < 3; ++a)
  {
    factor[a] = v.Dims[a] > 1 ? GradientFactor(2 * v.Spacing[a], 1.0 / v.GradientUnit) : 0.0;
  }
  // The words against the exact differences (in interior units, as PackedVoxelGradient takes
  // them), and decoded into a float store.
  std::vector<float> decoded(3 * voxels + 1, 0.0f);
  std::size_t exact = 0;
  int wrong = 0;
  for (int z = 0; z < v.Dims[2]; ++z)
  {
    for (int y = 0; y < v.Dims[1]; ++y)
    {
      for (int x = 0; x < v.Dims[0]; ++x)
      {
        const int c[3] = { x, y, z };
        const std::size_t p = x + v.Dims[0] * (y + static_cast<std::size_t>(v.Dims[1]) * z);
        std::int64_t d[3], largest = 0;
        for (int a = 0; a < 3; ++a)
        {
          int lo[3] = { x, y, z }, hi[3] = { x, y, z };
          lo[a] = std::max(c[a] - 1, 0);
          hi[a] = std::min(c[a] + 1, v.Dims[a] - 1);
          const auto at = [&](const int* i)
          { return static_cast<std::int64_t>(data[i[0] + v.Dims[0] * (i[1] + v.Dims[1] * i[2])]); };
          d[a] = (at(hi) - at(lo)) * (hi[a] - lo[a] == 1 ? 2 : 1);
          largest = std::max<std::int64_t>(largest, d[a] < 0 ? -d[a] : d[a]);
        }
        std::uint32_t word;
        std::memcpy(&word, stored.data() + p, sizeof(word));
        const int e = static_cast<int>(word >> 27);
        const std::int64_t step = std::int64_t(1) << e;
        bool same = true;
        for (int a = 0; a < 3; ++a)
        {
          const std::int64_t off = PackedDifference<T>(word, a) - d[a];
          same = same && off == 0;
          // Half a step at most, and under 1/255 of the largest difference.
          wrong += 2 * std::abs(off) > step || 255 * std::abs(off) > largest;
        }
        // The smallest exponent: at e - 1 the largest field would not fit 9 bits.
        wrong += e > 0 && (largest + step / 4) / (step / 2) <= 255;
        wrong += e == 0 && !same;
        exact += same;
        UnpackGradient<T>(word, factor, decoded.data() + 3 * p);
      }
    }
  }
  PARC_CHECK(wrong == 0, "16-bit case %d: %d packed differences off their bound", n, wrong);
  PARC_CHECK(
    !small || exact == voxels, "16-bit case %d: %zu of %zu small voxels exact", n, exact, voxels);
  const bool fast = PackedDecodesInFloat<T>(factor);
  inFloat += fast;
  PARC_CHECK(fast || !powers, "16-bit case %d: power-of-two factors not decoded in float", n);
  VolumeSamples<T> floats = v, atSamples = v;
  v.Gradient = stored.data();
  floats.PackedGradient = atSamples.PackedGradient = false;
  floats.Gradient = decoded.data();
  atSamples.GradientAtSamples = true;
  const Sampler<T> packed(v), unpacked(floats), computed(atSamples);
  int differ = 0, far = 0;
  for (int i = 0; i < 300; ++i)
  {
    float p[3];
    RandomPosition(rng, v, i, p);
    const Cell c = packed.Locate(p);
    float a[3], b[3], r[3];
    packed.Gradient(c, a);
    unpacked.Gradient(c, b);
    computed.Gradient(c, r);
    differ += std::memcmp(a, b, sizeof(a)) != 0;
    // Each corner off by under 1/255 of its largest difference; the weights sum to 1.
    const double most = 65535.0 * 2 * std::max({ factor[0], factor[1], factor[2] });
    for (int k = 0; k < 3; ++k)
    {
      far += !(std::fabs(a[k] - r[k]) <= most / 255 * (1 + 1e-5) + 1e-30);
    }
  }
  PARC_CHECK(differ == 0,
    "16-bit case %d (%d x %d x %d, %s): %d of 300 packed gradients differ from their decoded "
    "floats",
    n, v.Dims[0], v.Dims[1], v.Dims[2], v.Linear ? "trilinear" : "nearest", differ);
  PARC_CHECK(far == 0, "16-bit case %d: %d components beyond the packing's bound", n, far);
  return static_cast<double>(exact) / voxels;
}

// The shaded blobs with their samples mapped by `convert` to T (the same cubes; the tables over
// [0, scalarMax]), unit or (variant 1) anisotropic spacing, cast with packed gradients and with
// gradients at the samples (CastStoredAndAtSamples).
template <typename T, typename Convert>
StoredAndAtSamples CastPackedBlobs(int variant, Convert convert, double scalarMax)
{
  Setup s(3, 0.5, true);
  std::vector<T> data(s.Samples.size());
  std::transform(s.Samples.begin(), s.Samples.end(), data.begin(), convert);
  VolumeSamples<T> v;
  v.Data = data.data();
  v.Dims = s.Volume.Dims;
  v.Spacing =
    variant ? std::array<double, 3>{ { 0.7, 1.3, 2.0 } } : std::array<double, 3>{ { 1, 1, 1 } };
  v.PackedGradient = true;
  s.Tables.ScalarMax = scalarMax;
  s.Shading.Enabled = true;
  std::vector<float> stored;
  double maxMagnitude = 0, unit = 1;
  ComputeGradients(v, stored, maxMagnitude, unit);
  v.GradientUnit = unit;
  return CastStoredAndAtSamples(v, stored, s);
}

void TestPackedGradients()
{
  std::mt19937 rng(20261217);
  int inFloat = 0;
  for (int n = 0; n < 80; ++n)
  {
    if (n % 2)
    {
      CheckPackedSampler<unsigned char>(rng, n, inFloat);
    }
    else
    {
      CheckPackedSampler<signed char>(rng, n, inFloat);
    }
  }
  // Both decodings were taken (half the cases have power-of-two spacings).
  std::printf("packed gradients: %d of 80 random volumes decoded in float\n", inFloat);
  PARC_CHECK(inFloat >= 40 && inFloat < 80, "%d of 80 volumes decoded in float", inFloat);
  // 16-bit data: a shared exponent per voxel.
  int inFloat16 = 0;
  double exactShare = 0;
  for (int n = 0; n < 80; ++n)
  {
    exactShare += n % 2 ? CheckSharedExponentSampler<unsigned short>(rng, n, inFloat16)
                        : CheckSharedExponentSampler<short>(rng, n, inFloat16);
  }
  std::printf("16-bit packed gradients: %d of 80 random volumes decoded in float, %.0f%% of "
              "voxels exact\n",
    inFloat16, 100 * exactShare / 80);
  PARC_CHECK(
    inFloat16 >= 40 && inFloat16 < 80, "%d of 80 16-bit volumes decoded in float", inFloat16);
  // Packed gradients of wider or floating-point data are refused, not written as garbage.
  {
    std::vector<float> data(27, 1.0f);
    VolumeSamples<float> v;
    v.Data = data.data();
    v.Dims = { { 3, 3, 3 } };
    v.PackedGradient = true;
    std::vector<float> g;
    double maxMagnitude = 0, unit = 1;
    bool threw = false;
    try
    {
      ComputeGradients(v, g, maxMagnitude, unit);
    }
    catch (const std::invalid_argument&)
    {
      threw = true;
    }
    PARC_CHECK(threw && g.empty(), "packed gradients of float data were not refused");
  }
  // Whole shaded casts of the blobs brought to 8 bits (the same cubes and tables).
  for (int variant = 0; variant < 2; ++variant)
  {
    const StoredAndAtSamples c = CastPackedBlobs<unsigned char>(
      variant, [](unsigned short x) { return static_cast<unsigned char>(std::min(255, x / 5)); },
      260);
    PARC_CHECK(c.Same() && c.Visible > 1000,
      "spacing %d: packed gradients' cast differs from the one at the samples (max %g, %lld "
      "visible samples)",
      variant, MaxDifference(c.Stored, c.AtSamples), static_cast<long long>(c.Visible));
  }
  // And of the blobs scaled by 40 (16-bit, differences of up to about 9000: most of the
  // shell's voxels pack with an exponent), close to the exact cast but not its bits.
  for (int variant = 0; variant < 2; ++variant)
  {
    const StoredAndAtSamples c = CastPackedBlobs<unsigned short>(
      variant, [](unsigned short x) { return static_cast<unsigned short>(40 * x); }, 40 * 1300);
    const double most = MaxDifference(c.Stored, c.AtSamples);
    double sum = 0;
    for (std::size_t i = 0; i < c.Stored.size(); ++i)
    {
      sum += (c.Stored[i] - c.AtSamples[i]) * (c.Stored[i] - c.AtSamples[i]);
    }
    const double rms = std::sqrt(sum / c.Stored.size());
    std::printf("16-bit packed gradients, spacing %d: cast within %.3g (RMS %.3g) of the exact "
                "one\n",
      variant, most, rms);
    PARC_CHECK(c.Visible > 1000 && most > 0 && most < 2e-3 && rms < 1e-4,
      "spacing %d: 16-bit packed gradients' cast %g (RMS %g) from the one at the samples (%lld "
      "visible samples)",
      variant, most, rms, static_cast<long long>(c.Visible));
  }
}

// Pre-integrated classification (vtkPARCPreIntegration.h) keeps the plain integrator's rules,
// on seeded random transfer functions over the blobs: skipping on = off, any thread count
// bitwise, termination bounded, pieces split by sample windows = the whole (the segment that
// crosses the cut integrated once, by the piece its back sample is in, which does not know the
// other piece's cubes), integer offsets and non-finite voxels as before; and at a coarse step
// it is closer to the reference than the plain integrator.

// Transparent below 150, then 1-4 random bands (boxes or triangles, some 1 entry wide; the
// first where most of the blobs' values are), with `dense` a ramp to opaque above 650, random
// colour ramps; the cubes classified anew.
void RandomizeTables(Setup& s, std::mt19937& rng, double step, bool dense = false)
{
  ClassificationTables& t = s.Tables;
  std::uniform_real_distribution<double> u(0, 1);
  t.Opacity.assign(t.Size, 0.0f);
  for (int i = 650; dense && i < t.Size; ++i)
  {
    t.Opacity[i] = std::min(1.0f, (i - 650) / 60.0f);
  }
  const int bands = 1 + static_cast<int>(rng() % 4);
  for (int b = 0; b < bands; ++b)
  {
    const int c = 150 + static_cast<int>(u(rng) * (b == 0 ? 600 : 1100));
    const int w = u(rng) < 0.3 ? 0 : 1 + static_cast<int>(u(rng) * 80);
    const double peak = 0.05 + 0.9 * u(rng);
    const bool box = u(rng) < 0.4;
    for (int i = std::max(0, c - w); i <= std::min(t.Size - 1, c + w); ++i)
    {
      const double a = box || w == 0 ? peak : peak * (1.0 - std::abs(i - c) / (w + 1.0));
      t.Opacity[i] = std::max(t.Opacity[i], static_cast<float>(a));
    }
  }
  for (int ch = 0; ch < 3; ++ch)
  {
    const double c0 = u(rng), c1 = u(rng);
    for (int i = 0; i < t.Size; ++i)
    {
      t.Color[3 * i + ch] = static_cast<float>(c0 + (c1 - c0) * i / (t.Size - 1.0));
    }
  }
  t.CorrectForStep(step, 1.0);
  s.Classify();
}

// Shading and gradient opacity on `s` (the gradients kept in `gradient`).
void AddGradients(Setup& s, std::vector<float>& gradient)
{
  s.Shading.Enabled = true;
  s.Tables.GradientOpacity.assign(64, 0.0f);
  for (int i = 0; i < 64; ++i)
  {
    s.Tables.GradientOpacity[i] = std::min(1.0f, 0.1f + i / 20.0f);
  }
  double maxMagnitude = 0, unit = 1;
  ComputeGradients(s.Volume, gradient, maxMagnitude, unit);
  s.Tables.GradientMax = maxMagnitude;
  s.Volume.GradientUnit = unit;
  s.Volume.Gradient = gradient.data();
}

// A ray that marches through non-empty cubes and lets the cell mask drop the positions in empty
// cells (CastOptions::MarchRuns) takes the same samples as one that walks every cube: the same
// picture bit for bit, on seeded random scenes (levels, steps from finer to coarser than a
// cube, transfer functions, views outside and inside, parallel and perspective, termination on
// and off). A ray that walks hands its runs over a chunk at a time (the walk goes no further
// than what may stop the ray), so the walk is also checked against casting without skipping.
void TestMarchEqualsWalk()
{
  std::mt19937 rng(1917);
  std::uniform_real_distribution<double> u(0, 1);
  const double steps[] = { 0.35, 0.7, 1.3, 2.6, 5.0 };
  int marched = 0;
  for (int round = 0; round < 16; ++round)
  {
    const int level = 2 + static_cast<int>(rng() % 3);
    const double step = steps[rng() % 5];
    Setup s(level, step);
    RandomizeTables(s, rng, step);
    BuildCellMask(s.Volume, s.Tables, s.Occ, s.Occ.Cells);
    const bool inside = round % 4 == 3;
    const bool perspective = inside || u(rng) < 0.5;
    const double target[3] = { 24, 20, 18 };
    double eye[3];
    for (int a = 0; a < 3; ++a)
    {
      eye[a] = inside ? target[a] + (u(rng) - 0.5) * 10 : target[a] + (u(rng) - 0.5) * 240;
    }
    const RayGeometry g = MakeGeometry(perspective, eye, target, 72);
    RayBounds bounds;
    ScanConvert(s.Occ, g, bounds);
    CastOptions walk, march, plain;
    walk.SampleDistance = march.SampleDistance = plain.SampleDistance = step;
    walk.EarlyTermination = march.EarlyTermination = plain.EarlyTermination = round % 2 == 0;
    walk.MarchRuns = false;
    plain.SkipEmptySpace = false;
    std::vector<float> a, b, c, da, db, dc;
    CastStatistics sa, sb, sc;
    CastRays(s.Volume, s.Tables, s.Shading, s.Occ, &bounds, g, walk, nullptr, a, da, sa);
    CastRays(s.Volume, s.Tables, s.Shading, s.Occ, &bounds, g, march, nullptr, b, db, sb);
    CastRays(s.Volume, s.Tables, s.Shading, s.Occ, nullptr, g, plain, nullptr, c, dc, sc);
    PARC_CHECK(a == b && da == db, "round %d (level %d, step %g): marching changed the image by %g",
      round, level, step, MaxDifference(a, b));
    PARC_CHECK(MaxDifference(a, c) <= 1e-6,
      "round %d (level %d, step %g): the walk changed the image by %g from no skipping", round,
      level, step, MaxDifference(a, c));
    // The same visible samples; where a run is full the walk takes the positions a hair past
    // it untested (transparent), so it may interpolate a few more.
    PARC_CHECK(sa.VisibleSamples == sb.VisibleSamples && sa.Rays == sb.Rays &&
        sa.EarlyTerminated == sb.EarlyTerminated && sb.Samples <= sa.Samples &&
        sa.VisibleSamples == sc.VisibleSamples,
      "round %d: visible %lld / %lld / %lld, interpolated %lld / %lld, stopped %lld / %lld", round,
      static_cast<long long>(sa.VisibleSamples), static_cast<long long>(sb.VisibleSamples),
      static_cast<long long>(sc.VisibleSamples), static_cast<long long>(sa.Samples),
      static_cast<long long>(sb.Samples), static_cast<long long>(sa.EarlyTerminated),
      static_cast<long long>(sb.EarlyTerminated));
    marched += sb.SamplePositions > sa.SamplePositions ? 1 : 0;
  }
  // Else the two ways were not both taken.
  PARC_CHECK(
    marched >= 8, "marching visited more positions than the walk in %d of 16 scenes", marched);
}

// Pre-integrated casts of `s` through `g` with skipping on (the scan-converted bounds) and off,
// termination off: the images, depths and statistics.
// A cast at `step`, pre-integrated with `table` (or not: null), without early termination (its
// cut-off would hide what the tests compare).
CastOptions StepOptions(double step, const PreIntegrationTable* table)
{
  CastOptions o;
  o.SampleDistance = step;
  o.PreIntegration = table;
  o.EarlyTermination = false;
  return o;
}

struct SkippingOnOff
{
  std::vector<float> On, Off, DepthOn, DepthOff;
  CastStatistics StatsOn, StatsOff;

  SkippingOnOff(const Setup& s, const PreIntegrationTable& table, const RayGeometry& g, double step)
  {
    RayBounds bounds;
    ScanConvert(s.Occ, g, bounds);
    const CastOptions on = StepOptions(step, &table);
    CastOptions off = on;
    off.SkipEmptySpace = false;
    CastRays(s.Volume, s.Tables, s.Shading, s.Occ, &bounds, g, on, nullptr, this->On, this->DepthOn,
      this->StatsOn);
    CastRays(s.Volume, s.Tables, s.Shading, s.Occ, nullptr, g, off, nullptr, this->Off,
      this->DepthOff, this->StatsOff);
  }
};

// Also at random steps longer than a cube, from random eyes: a run of non-empty cubes can then
// lie between the ray's last sample and where it leaves the box, with no sample in it, and only
// the exit segment crosses it.
void TestPreIntegratedSkipping()
{
  std::mt19937 rng(4242);
  const double eyes[][3] = { { 24, 20, -80 }, { -60, 70, 90 }, { 20, 21, 17 } };
  int round = 0;
  for (int level : { 2, 4 })
  {
    for (double step : { 0.5, 2.0 })
    {
      for (int variant = 0; variant < 3; ++variant, ++round)
      {
        // 0: plain, 1: shaded with gradient opacity, 2: nearest.
        Setup s(level, step);
        RandomizeTables(s, rng, step);
        std::vector<float> gradient;
        if (variant == 1)
        {
          AddGradients(s, gradient);
        }
        s.Volume.Linear = variant != 2;
        PreIntegrationTable table;
        table.Build(s.Tables, 0.5 * step, 1.0);
        for (const auto& eye : eyes)
        {
          const double target[3] = { 24, 20, 18 };
          const SkippingOnOff c(s, table, MakeGeometry(true, eye, target, 48), step);
          const CastStatistics &sa = c.StatsOn, &sb = c.StatsOff;
          const double diff = MaxDifference(c.On, c.Off);
          PARC_CHECK(
            diff <= 1e-6 && sa.VisibleSamples == sb.VisibleSamples && sb.VisibleSamples > 0,
            "pre-integration, round %d (level %d, step %g, variant %d), eye (%g %g %g): skipping "
            "changed the image by %g, visible segments %lld vs %lld",
            round, level, step, variant, eye[0], eye[1], eye[2], diff,
            static_cast<long long>(sa.VisibleSamples), static_cast<long long>(sb.VisibleSamples));
          PARC_CHECK(sa.Samples < sb.Samples, "pre-integration: skipping took %lld samples of %lld",
            static_cast<long long>(sa.Samples), static_cast<long long>(sb.Samples));
          PARC_CHECK(c.DepthOn == c.DepthOff, "pre-integration: skipping changed the depth");
        }
      }
    }
  }
  std::uniform_real_distribution<double> u(0, 1);
  int visibleRounds = 0;
  for (int random = 0; random < 40; ++random, ++round)
  {
    const int level = 2 + static_cast<int>(rng() % 3);
    const double step = 1.5 + 4.5 * u(rng);
    Setup s(level, step);
    RandomizeTables(s, rng, step);
    if (random % 2 == 0)
    {
      // Visible patches on the box's faces (a value the table makes visible, in the outermost
      // sample plane), so that rays leave through non-empty cubes.
      std::vector<unsigned short> visible;
      for (int i = 1; i < s.Tables.Size; ++i)
      {
        if (s.Tables.Opacity[i] > 0)
        {
          visible.push_back(static_cast<unsigned short>(i));
        }
      }
      const unsigned short value = visible[rng() % visible.size()];
      const int* d = s.Dims;
      for (int z = 0; z < d[2]; ++z)
      {
        for (int y = 0; y < d[1]; ++y)
        {
          for (int x = 0; x < d[0]; ++x)
          {
            const bool face =
              x == 0 || y == 0 || z == 0 || x == d[0] - 1 || y == d[1] - 1 || z == d[2] - 1;
            if (face && ((x / 6 + y / 6 + z / 6) % 3 == 0))
            {
              s.Samples[x +
                static_cast<std::size_t>(d[0]) * (y + static_cast<std::size_t>(d[1]) * z)] = value;
            }
          }
        }
      }
      SampleBlock<unsigned short> block;
      block.Data = s.Samples.data();
      block.Dims = s.Volume.Dims;
      ComputeCubeRanges(block, { { 0, 0, 0 } }, s.Ranges.Lattice.CubeDims, s.Ranges);
      s.Classify();
    }
    PreIntegrationTable table;
    table.Build(s.Tables, 0.5 * step, 1.0);
    const double target[3] = { 24, 20, 18 };
    const double eye[3] = { target[0] + (u(rng) - 0.5) * 240, target[1] + (u(rng) - 0.5) * 240,
      target[2] + (u(rng) - 0.5) * 240 };
    const SkippingOnOff c(s, table, MakeGeometry(u(rng) < 0.5, eye, target, 64), step);
    const CastStatistics &sa = c.StatsOn, &sb = c.StatsOff;
    const double diff = MaxDifference(c.On, c.Off);
    PARC_CHECK(diff <= 1e-6 && sa.VisibleSamples == sb.VisibleSamples && c.DepthOn == c.DepthOff,
      "pre-integration, random round %d (level %d, step %g), eye (%g %g %g): skipping changed "
      "the image by %g, visible segments %lld vs %lld",
      random, level, step, eye[0], eye[1], eye[2], diff, static_cast<long long>(sa.VisibleSamples),
      static_cast<long long>(sb.VisibleSamples));
    visibleRounds += sb.VisibleSamples > 0 ? 1 : 0;
  }
  PARC_CHECK(visibleRounds >= 30, "pre-integration: only %d of 40 random rounds show anything",
    visibleRounds);
}

void TestPreIntegratedThreads()
{
  std::mt19937 rng(77);
  for (double step : { 0.5, 2.0 })
  {
    Setup s(3, step);
    RandomizeTables(s, rng, step, true);
    std::vector<float> gradient;
    AddGradients(s, gradient);
    PreIntegrationTable table;
    table.Build(s.Tables, 0.5 * step, 1.0);
    const double eye[3] = { -40, 60, -70 }, target[3] = { 24, 20, 18 };
    const RayGeometry g = MakeGeometry(true, eye, target, 64);
    RayBounds bounds;
    ScanConvert(s.Occ, g, bounds);
    CastOptions o;
    o.SampleDistance = step;
    o.PreIntegration = &table;
    std::vector<float> ref, refDepth, img, depth;
    CastStatistics stats, fullStats;
    vtkSMPTools::SetBackend("Sequential");
    CastRays(s.Volume, s.Tables, s.Shading, s.Occ, &bounds, g, o, nullptr, ref, refDepth, stats);
    vtkSMPTools::SetBackend("STDThread");
    for (int threads : { 2, 3 })
    {
      vtkSMPTools::Initialize(threads);
      CastRays(s.Volume, s.Tables, s.Shading, s.Occ, &bounds, g, o, nullptr, img, depth, stats);
      PARC_CHECK(img == ref && depth == refDepth,
        "pre-integration, step %g, %d threads: image differs from sequential (max %g)", step,
        threads, MaxDifference(img, ref));
    }
    CastOptions full = o;
    full.EarlyTermination = false;
    CastRays(
      s.Volume, s.Tables, s.Shading, s.Occ, &bounds, g, full, nullptr, img, depth, fullStats);
    PARC_CHECK(MaxDifference(img, ref) <= 1.0 - o.EarlyTerminationOpacity + 1e-6 &&
        stats.EarlyTerminated > 0 && fullStats.EarlyTerminated == 0,
      "pre-integration, step %g: termination error %g, %lld terminated rays", step,
      MaxDifference(img, ref), static_cast<long long>(stats.EarlyTerminated));
  }
}

// Two pieces of the volume split at a cube plane along z, each with its own input (the slab
// plus a ghost layer two steps deep), its own cubes and bounds, and a sample window from the same
// world rays and plane (vtkPARCSampleWindow.h), composited front over back: the whole volume's
// picture, with pre-integration and with the plain integrator. Each piece's rays are made in the
// whole volume's index space and moved into its own (RayGeometry::PieceOffset), so its sample
// positions are the whole's bits and only the compositing's rounding is left. In half the rounds
// the volume is cut off at the plane (zero behind it): the back piece then has no non-empty cube,
// and the segments into it are all it has to take. The first four rounds look along +z from below;
// the rest from random eyes on either side, oblique enough that many rays enter the box through a
// side face next to the plane (where the ray's first segment starts in one piece and ends in the
// other), at random cube planes and steps.
void TestPiecesEqualWhole()
{
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int round = 0; round < 40; ++round)
  {
    const bool fixedView = round < 4;
    const double step =
      fixedView ? (round < 2 ? 2.0 : 0.7) : std::uniform_real_distribution<double>(0.6, 2.5)(rng);
    const bool cutOff = fixedView ? round == 0 || round == 2 : round % 4 < 2;
    const bool gradients = fixedView ? round == 1 || round == 2 : round % 2 == 0;
    Setup s(3, step);
    const int cubes = s.Occ.Lattice.CubeDims[2];
    const int cut = (fixedView ? 3 : 1 + static_cast<int>(rng() % (cubes - 1))) *
      s.Occ.Lattice.CubeSize[2]; // a cube plane
    RandomizeTables(s, rng, step);
    // In odd random rounds a visible floor (a value the table makes visible, under the blobs)
    // makes the box's faces visible, so the first segments of rays that enter through a side
    // face just before the plane, in front of a piece without non-empty cubes on them, count.
    const bool floor = !fixedView && round % 2 == 1;
    if (floor)
    {
      std::vector<unsigned short> visible;
      for (int i = 1; i < s.Tables.Size; ++i)
      {
        if (s.Tables.Opacity[i] > 0)
        {
          visible.push_back(static_cast<unsigned short>(i));
        }
      }
      const unsigned short value = visible[rng() % visible.size()];
      for (unsigned short& v : s.Samples)
      {
        v = std::max(v, value);
      }
    }
    if (cutOff)
    {
      const std::size_t slice = static_cast<std::size_t>(s.Dims[0]) * s.Dims[1];
      std::fill(s.Samples.begin() + slice * cut, s.Samples.end(), 0);
    }
    if (floor || cutOff)
    {
      s.Ranges.Reset(s.Ranges.Lattice);
      SampleBlock<unsigned short> block;
      block.Data = s.Samples.data();
      block.Dims = s.Volume.Dims;
      ComputeCubeRanges(block, { { 0, 0, 0 } }, s.Ranges.Lattice.CubeDims, s.Ranges);
      s.Classify();
    }
    std::vector<float> gradient;
    if (gradients)
    {
      AddGradients(s, gradient);
    }
    PreIntegrationTable table;
    table.Build(s.Tables, 0.5 * step, 1.0);
    // Every ray that meets the volume runs along +z (up) or along -z: the eye is below or above.
    const double target[3] = { 24, 20, 18 };
    double eye[3] = { 30, 14, -70 };
    bool up = true, perspective = true;
    if (!fixedView)
    {
      double dir[3] = { 1.5 * unit(rng), 1.5 * unit(rng), 0 };
      up = rng() % 2 == 0;
      dir[2] = (up ? -1 : 1) * std::uniform_real_distribution<double>(0.45, 1.0)(rng);
      const double len = std::sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
      for (int a = 0; a < 3; ++a)
      {
        eye[a] = target[a] + 80 * dir[a] / len;
      }
      perspective = rng() % 2 == 0;
    }
    // Random rounds: the samples at a random origin and spacing in world, as a vtkImageData's,
    // so that the pieces' index spaces (index 0 at their own first sample) round otherwise than
    // the whole's.
    double origin[3] = { 0, 0, 0 }, spacing[3] = { 1, 1, 1 };
    if (!fixedView)
    {
      for (int a = 0; a < 3; ++a)
      {
        origin[a] = 40 * unit(rng);
        spacing[a] = std::uniform_real_distribution<double>(0.7, 1.3)(rng);
      }
    }
    double eyeWorld[3], targetWorld[3];
    for (int a = 0; a < 3; ++a)
    {
      eyeWorld[a] = origin[a] + spacing[a] * eye[a];
      targetWorld[a] = origin[a] + spacing[a] * target[a];
    }
    RayGeometry g = MakeGeometry(perspective, eyeWorld, targetWorld, 56);
    // Index from world of samples that start at `first` along z (vtkPARCSceneBridge's
    // WorldFromIndex inverted).
    const auto indexFromWorld = [&](int first)
    {
      Matrix4 m{};
      for (int a = 0; a < 3; ++a)
      {
        const double o = origin[a] + spacing[a] * (a == 2 ? first : 0);
        m[5 * a] = 1 / spacing[a];
        m[4 * a + 3] = -o / spacing[a];
      }
      m[15] = 1;
      return m;
    };
    g.IndexFromWorld = indexFromWorld(0);
    g.Prepare();
    RayBounds bounds;
    ScanConvert(s.Occ, g, bounds);
    for (const bool preIntegrated : { true, false })
    {
      const CastOptions whole = StepOptions(step, preIntegrated ? &table : nullptr);
      std::vector<float> ref, refDepth;
      CastStatistics stats;
      CastRays(
        s.Volume, s.Tables, s.Shading, s.Occ, &bounds, g, whole, nullptr, ref, refDepth, stats);

      const int ghost = static_cast<int>(std::ceil(2 * step)) + 1; // |dz| <= 1 per unit distance
      const double row[4] = { 0, 0, g.IndexFromWorld[10], g.IndexFromWorld[11] }; // whole z
      std::vector<float> piece[2];
      for (int k = 0; k < 2; ++k)
      {
        // Piece k's samples: z in [z0, z1] of the whole volume, its own z in [o0, o1] of them.
        const int z0 = k == 0 ? 0 : cut, z1 = k == 0 ? cut : s.Dims[2] - 1;
        const int i0 = std::max(0, z0 - ghost), i1 = std::min(s.Dims[2] - 1, z1 + ghost);
        const std::size_t slice = static_cast<std::size_t>(s.Dims[0]) * s.Dims[1];
        std::vector<unsigned short> samples(
          s.Samples.begin() + slice * i0, s.Samples.begin() + slice * (i1 + 1));
        VolumeSamples<unsigned short> volume = s.Volume;
        volume.Data = samples.data();
        volume.Dims[2] = i1 - i0 + 1;
        std::vector<float> pieceGradient;
        if (gradients)
        {
          double maxMagnitude = 0, unit = 1;
          ComputeGradients(volume, pieceGradient, maxMagnitude, unit);
          volume.Gradient = pieceGradient.data();
          volume.GradientUnit = unit;
        }
        // The piece's cubes: its slab's, in the whole lattice (as a rank holds them).
        Occupancy occ;
        const int pieceDims[3] = { s.Dims[0], s.Dims[1], z1 - z0 + 1 };
        CubeRanges ranges;
        ranges.Reset(CubeLattice::FromCubeSize(pieceDims, s.Occ.Lattice.CubeSize.data()));
        SampleBlock<unsigned short> block;
        block.Data = samples.data();
        block.Dims = volume.Dims;
        block.Offset = { { 0, 0, i0 - z0 } };
        ComputeCubeRanges(block, { { 0, 0, 0 } }, ranges.Lattice.CubeDims, ranges);
        occ.Lattice = ranges.Lattice;
        occ.Origin = { { 0, 0, z0 - i0 } };
        ClassifyCubes(ranges,
          OpacitySupport::FromTable(s.Tables.Opacity.data(), s.Tables.Size, 0, 1), occ.NonEmpty);
        occ.BuildFaces();
        RayGeometry local = g;
        local.IndexFromWorld = indexFromWorld(i0); // the piece's index space
        local.WholeIndexFromWorld = g.IndexFromWorld;
        local.PieceOffset = { { 0, 0, i0 } };
        local.Prepare();
        RayBounds pieceBounds;
        ScanConvert(occ, local, pieceBounds);
        std::vector<std::int64_t> window;
        ComputeSampleWindow(
          g, row, k == 0 ? -INFINITY : cut, k == 0 ? cut : INFINITY, step, window);
        CastOptions o = whole;
        o.SampleWindow = window.data();
        std::vector<float> d;
        CastRays(
          volume, s.Tables, s.Shading, occ, &pieceBounds, local, o, nullptr, piece[k], d, stats);
      }
      const std::vector<float>& front = piece[up ? 0 : 1];
      const std::vector<float>& back = piece[up ? 1 : 0];
      std::vector<float> over(ref.size());
      for (std::size_t p = 0; p < ref.size(); p += 4)
      {
        for (int c = 0; c < 4; ++c)
        {
          over[p + c] = front[p + c] + (1 - front[p + 3]) * back[p + c];
        }
      }
      // (Before the rays were made in the whole volume's index space, each piece's origins were
      // rounded to float in its own, its sample positions differed from the whole's by a few 1e-6
      // of a voxel, and one-entry spikes in the random tables turned that into up to 2.3e-5; a
      // lost segment costs 2e-2. What is left is the rounding of front over back.)
      PARC_CHECK(MaxDifference(over, ref) <= 1e-6,
        "%s, round %d (step %g, cut %d, %s): two pieces differ from the whole by %g",
        preIntegrated ? "pre-integration" : "plain integrator", round, step, cut,
        up ? "up" : "down", MaxDifference(over, ref));
    }
  }
}

// Closer to the reference than the plain integrator at the same coarse step, on narrow bands.
void TestPreIntegratedAccuracy()
{
  std::mt19937 rng(5);
  Setup s(3, 0.5);
  RandomizeTables(s, rng, 0.5);
  const double eye[3] = { -30, 50, -60 }, target[3] = { 24, 20, 18 };
  const RayGeometry g = MakeGeometry(false, eye, target, 48);
  const ReferenceFunctions fn = TableFunctions(s);
  std::vector<float> ref;
  ReferenceCast(s.Volume, fn, s.Shading, g, 1.0 / 16, nullptr, ref);
  RayBounds bounds;
  ScanConvert(s.Occ, g, bounds);
  auto rmse = [&](double step, bool pre)
  {
    s.Tables.CorrectForStep(step, 1.0);
    PreIntegrationTable table;
    table.Build(s.Tables, 0.5 * step, 1.0);
    const CastOptions o = StepOptions(step, pre ? &table : nullptr);
    std::vector<float> img, d;
    CastStatistics stats;
    CastRays(s.Volume, s.Tables, s.Shading, s.Occ, &bounds, g, o, nullptr, img, d, stats);
    double se = 0;
    for (std::size_t i = 0; i < ref.size(); ++i)
    {
      se += (ref[i] - img[i]) * (ref[i] - img[i]);
    }
    return std::sqrt(se / ref.size());
  };
  const double plain2 = rmse(2.0, false), pre2 = rmse(2.0, true), plainHalf = rmse(0.5, false),
               preHalf = rmse(0.5, true), preFine = rmse(1.0 / 16, true);
  std::printf("vs reference: plain step 2 %.2f/255, 0.5 %.2f/255; pre-integrated step 2 "
              "%.2f/255, 0.5 %.2f/255, 1/16 %.2f/255\n",
    plain2 * 255, plainHalf * 255, pre2 * 255, preHalf * 255, preFine * 255);
  // (The blobs' shell is a step 1.6 voxels wide: data a coarse step does not resolve.)
  PARC_CHECK(pre2 < 0.7 * plain2, "pre-integration at step 2: RMSE %g, plain %g", pre2, plain2);
  PARC_CHECK(preFine < 0.5 / 255 && preHalf < pre2, "pre-integration does not converge: %g, %g, %g",
    pre2, preHalf, preFine);
}

// Integer data far from zero (the offset path) renders the same picture with pre-integration;
// float data with NaN and infinite voxels gives a valid image, the same with skipping on and off.
void TestPreIntegratedNumerics()
{
  std::mt19937 rng(13);
  Setup s(3, 1.5);
  RandomizeTables(s, rng, 1.5);
  PreIntegrationTable table;
  table.Build(s.Tables, 0.75, 1.0);
  const double eye[3] = { -30, 50, -60 }, target[3] = { 24, 20, 18 };
  const RayGeometry g = MakeGeometry(true, eye, target, 40);
  RayBounds bounds;
  ScanConvert(s.Occ, g, bounds);
  CastOptions o;
  o.SampleDistance = 1.5;
  o.PreIntegration = &table;
  std::vector<float> base, d;
  CastStatistics stats;
  CastRays(s.Volume, s.Tables, s.Shading, s.Occ, &bounds, g, o, nullptr, base, d, stats);
  PARC_CHECK(stats.VisibleSamples > 100, "pre-integration: only %lld visible segments",
    static_cast<long long>(stats.VisibleSamples));
  CheckIntegerOffset<int>(s, base, bounds, g, o, 1420008249, "pre-integrated int32");
  CheckIntegerOffset<long long>(
    s, base, bounds, g, o, (1LL << 54) + 4 * 12345LL, "pre-integrated int64");

  std::vector<float> f32(s.Samples.begin(), s.Samples.end());
  for (int k = 0; k < 300; ++k)
  {
    f32[rng() % f32.size()] = k % 3 == 0 ? NAN : (k % 3 == 1 ? INFINITY : -INFINITY);
  }
  VolumeSamples<float> volume;
  volume.Data = f32.data();
  volume.Dims = s.Volume.Dims;
  CubeRanges ranges;
  ranges.Reset(s.Ranges.Lattice);
  SampleBlock<float> block;
  block.Data = f32.data();
  block.Dims = volume.Dims;
  ComputeCubeRanges(block, { { 0, 0, 0 } }, ranges.Lattice.CubeDims, ranges);
  Occupancy occ;
  occ.Lattice = ranges.Lattice;
  ClassifyCubes(
    ranges, OpacitySupport::FromTable(s.Tables.Opacity.data(), s.Tables.Size, 0, 1), occ.NonEmpty);
  occ.BuildFaces();
  ScanConvert(occ, g, bounds);
  for (bool linear : { true, false })
  {
    volume.Linear = linear;
    CastOptions on = o, off = o;
    on.EarlyTermination = off.EarlyTermination = false;
    off.SkipEmptySpace = false;
    std::vector<float> a, b;
    CastRays(volume, s.Tables, s.Shading, occ, &bounds, g, on, nullptr, a, d, stats);
    CastRays(volume, s.Tables, s.Shading, occ, nullptr, g, off, nullptr, b, d, stats);
    bool finite = true;
    for (float v : a)
    {
      finite = finite && std::isfinite(v) && v >= 0 && v <= 1 + 1e-6f;
    }
    PARC_CHECK(finite && MaxDifference(a, b) <= 1e-6,
      "pre-integration, float with NaN/Inf (%s): finite %d, skipping changed it by %g",
      linear ? "trilinear" : "nearest", finite, MaxDifference(a, b));
  }
}

} // anonymous namespace

// Shader::Factors8 (the fast integrator's shading of eight samples in vector registers) gives
// Factors()'s bits in every lane, and Shader::Lengths8 std::sqrt's: seeded random lights, materials
// and gradients, with the special ones mixed in (zero, -0, below MinLength, denormal, huge,
// infinite, NaN, along the light and the half vector).
void TestShadingFactors()
{
  std::mt19937 rng(20261217);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const float inf = std::numeric_limits<float>::infinity();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  int failures = 0;
  for (int round = 0; round < 64; ++round)
  {
    ShadingParameters p;
    p.Enabled = true;
    p.Ambient = unit(rng) * 0.4;
    p.Diffuse = unit(rng);
    p.Specular = unit(rng);
    p.SpecularPower = 1 + unit(rng) * 100;
    double l[3], n = 0;
    for (double& c : l)
    {
      c = unit(rng) * 2 - 1;
      n += c * c;
    }
    for (int a = 0; a < 3; ++a)
    {
      p.LightDirection[a] = l[a] / std::sqrt(n);
      p.LightColor[a] = 0.2 + unit(rng);
    }
    Shader shader(p);
    shader.MinLength = static_cast<float>(unit(rng) * 1e-3);
    float view[3] = { static_cast<float>(unit(rng)), static_cast<float>(unit(rng)), 1.0f };
    const float vl = std::sqrt(view[0] * view[0] + view[1] * view[1] + view[2] * view[2]);
    for (float& c : view)
    {
      c /= vl;
    }
    float half[3];
    shader.HalfVector(view, half);
    const float special[] = { 0.0f, -0.0f, shader.MinLength * 0.5f, 1e-40f, 3e38f, inf, -inf, nan,
      shader.L[0], half[0] };
    for (int block = 0; block < 16; ++block)
    {
      float g[3][8], len[8];
      for (int k = 0; k < 8; ++k)
      {
        for (int a = 0; a < 3; ++a)
        {
          const double r = unit(rng);
          g[a][k] = r < 0.15
            ? special[static_cast<int>(unit(rng) * 10) % 10]
            : static_cast<float>((unit(rng) * 2 - 1) * std::pow(10.0, unit(rng) * 6 - 3));
        }
        if (unit(rng) < 0.1) // exactly along the light or the half vector
        {
          const float* d = unit(rng) < 0.5 ? shader.L : half;
          for (int a = 0; a < 3; ++a)
          {
            g[a][k] = d[a] * 3.0f;
          }
        }
        len[k] = std::sqrt(g[0][k] * g[0][k] + g[1][k] * g[1][k] + g[2][k] * g[2][k]);
      }
      float diffuse8[8], specular8[8];
      shader.Factors8(g[0], g[1], g[2], len, half, diffuse8, specular8);
      float len8[8];
      Shader::Lengths8(g[0], g[1], g[2], len8);
      for (int k = 0; k < 8; ++k)
      {
        const bool same = std::memcmp(&len[k], &len8[k], sizeof(float)) == 0 ||
          (std::isnan(len[k]) && std::isnan(len8[k]));
        if (!same && ++failures <= 5)
        {
          std::printf("round %d block %d lane %d: length %.9g, Lengths8 %.9g\n", round, block, k,
            len[k], len8[k]);
        }
      }
      for (int k = 0; k < 8; ++k)
      {
        const float gk[3] = { g[0][k], g[1][k], g[2][k] };
        float diffuse, specular;
        shader.Factors(gk, len[k], half, diffuse, specular);
        if (std::memcmp(&diffuse, &diffuse8[k], sizeof(float)) != 0 ||
          std::memcmp(&specular, &specular8[k], sizeof(float)) != 0)
        {
          if (++failures <= 5)
          {
            std::printf("round %d block %d lane %d: g (%g %g %g) factors %.9g %.9g, vector %.9g "
                        "%.9g\n",
              round, block, k, gk[0], gk[1], gk[2], diffuse, specular, diffuse8[k], specular8[k]);
          }
        }
      }
    }
  }
  PARC_CHECK(
    failures == 0, "Factors8 or Lengths8 differs from one at a time in %d lanes", failures);
}

int TestPARCRayCaster(int, char*[])
{
  vtkSMPTools::SetBackend("STDThread");
  TestCubeWalk();
  TestScanConversionBounds();
  TestSkippingIsExact();
  TestThreadsAndTermination();
  TestWorldFixedLattice();
  TestAgainstReference();
  TestIntegerOffsets();
  TestImageReuse();
  TestCellMask();
  TestMarchEqualsWalk();
  TestGradientsAtSamples();
  TestPackedGradients();
  TestShadingFactors();
  TestPreIntegratedSkipping();
  TestPreIntegratedThreads();
  TestPiecesEqualWhole();
  TestPreIntegratedAccuracy();
  TestPreIntegratedNumerics();
  std::printf("%d failures\n", parctest::Failures());
  return parctest::Failures() == 0 ? 0 : 1;
}
