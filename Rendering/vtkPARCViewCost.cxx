// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
#include "vtkPARCViewCost.h"

#include "vtkSMPTools.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>

namespace vtkparc
{
namespace
{
// 3 x 3 inverse of the linear part of a row-major affine 4 x 4 matrix.
void InvertLinear(const Matrix4& m, double out[9])
{
  const double a = m[0], b = m[1], c = m[2], d = m[4], e = m[5], f = m[6], g = m[8], h = m[9],
               k = m[10];
  const double det = a * (e * k - f * h) - b * (d * k - f * g) + c * (d * h - e * g);
  const double inv = det != 0 ? 1.0 / det : 0.0;
  out[0] = (e * k - f * h) * inv;
  out[1] = (c * h - b * k) * inv;
  out[2] = (b * f - c * e) * inv;
  out[3] = (f * g - d * k) * inv;
  out[4] = (a * k - c * g) * inv;
  out[5] = (c * d - a * f) * inv;
  out[6] = (d * h - e * g) * inv;
  out[7] = (b * g - a * h) * inv;
  out[8] = (a * e - b * d) * inv;
}

double WorldLength(const double worldFromIndex[9], const double v[3])
{
  double s = 0;
  for (int r = 0; r < 3; ++r)
  {
    const double w = worldFromIndex[3 * r] * v[0] + worldFromIndex[3 * r + 1] * v[1] +
      worldFromIndex[3 * r + 2] * v[2];
    s += w * w;
  }
  return std::sqrt(s);
}

// The samples of the box c +- h (index space). Near a perspective eye the projection varies
// too much over a cube for its centre to stand for it, and a cube astride the eye's plane
// cannot be projected at all: those are split in eight, `depth` times.
struct BoxCost
{
  const RayGeometry& G;
  std::array<double, 9> WorldFromIndex;
  std::array<double, 3> Eye, View; // in index space
  double Step;

  /// For the rays of `g` (prepared) sampled every `step` world units.
  static BoxCost For(const RayGeometry& g, double step)
  {
    BoxCost box{ g, {}, {}, {}, step };
    InvertLinear(g.IndexFromWorld, box.WorldFromIndex.data());
    const double eye4[4] = { g.Eye[0], g.Eye[1], g.Eye[2], 1 };
    const double view4[4] = { g.ViewDirection[0], g.ViewDirection[1], g.ViewDirection[2], 0 };
    double eye[4], view[4];
    Transform(g.IndexFromWorld, eye4, eye);
    Transform(g.IndexFromWorld, view4, view);
    box.Eye = { { eye[0], eye[1], eye[2] } };
    box.View = { { view[0], view[1], view[2] } };
    return box;
  }

  double Samples(const double c[3], const double h[3], int depth) const
  {
    // The eight corners: the box's screen footprint is their bounding box (all in front of
    // the eye), and the gradients are their mean differences along each axis.
    double cu[8], cv[8];
    bool projected = true;
    for (int o = 0; o < 8 && projected; ++o)
    {
      const double p[3] = { c[0] + ((o & 1) ? h[0] : -h[0]), c[1] + ((o & 2) ? h[1] : -h[1]),
        c[2] + ((o & 4) ? h[2] : -h[2]) };
      projected = this->G.ProjectIndexPoint(p, cu[o], cv[o]);
    }
    return this->SamplesOf(c, h, depth, cu, cv, projected);
  }

  // Samples() with the corners projected (corner o at c + (+-h) per bit of o); `bounds`, where
  // given, their uMin, uMax, vMin, vMax as the loop below takes them (the caller has them).
  double SamplesOf(const double c[3], const double h[3], int depth, const double cu[8],
    const double cv[8], bool projected, const double* bounds = nullptr) const
  {
    double volume = 8 * h[0] * h[1] * h[2];
    if (!(volume > 0))
    {
      return 0;
    }
    double d[3];
    for (int a = 0; a < 3; ++a)
    {
      d[a] = this->G.Perspective ? c[a] - this->Eye[a] : this->View[a];
    }
    const double halfWorld = WorldLength(this->WorldFromIndex.data(), h);
    bool split = false;
    if (this->G.Perspective)
    {
      const double distance = WorldLength(this->WorldFromIndex.data(), d);
      split = distance < 4 * halfWorld;
      for (double& x : d)
      {
        x = distance > 0 ? x / distance : 0;
      }
    }
    if ((split || !projected) && depth > 0)
    {
      double sum = 0;
      const double half[3] = { 0.5 * h[0], 0.5 * h[1], 0.5 * h[2] };
      for (int o = 0; o < 8; ++o)
      {
        const double sub[3] = { c[0] + ((o & 1) ? half[0] : -half[0]),
          c[1] + ((o & 2) ? half[1] : -half[1]), c[2] + ((o & 4) ? half[2] : -half[2]) };
        sum += this->Samples(sub, half, depth - 1);
      }
      return sum;
    }
    const double pixels = static_cast<double>(this->G.Width) * this->G.Height;
    if (!projected)
    {
      // Small enough and still astride the eye's plane (or behind it): only a box holding
      // the eye is seen, by every ray, over about its half size.
      bool holds = this->G.Perspective;
      for (int a = 0; a < 3 && holds; ++a)
      {
        holds = std::fabs(c[a] - this->Eye[a]) <= h[a];
      }
      return holds ? pixels * halfWorld / std::sqrt(3.0) / this->Step : 0;
    }
    double uMin = cu[0], uMax = cu[0], vMin = cv[0], vMax = cv[0];
    if (bounds)
    {
      uMin = bounds[0];
      uMax = bounds[1];
      vMin = bounds[2];
      vMax = bounds[3];
    }
    else
    {
      for (int o = 1; o < 8; ++o)
      {
        uMin = std::min(uMin, cu[o]);
        uMax = std::max(uMax, cu[o]);
        vMin = std::min(vMin, cv[o]);
        vMax = std::max(vMax, cv[o]);
      }
    }
    const double lu = std::max(uMin, -0.5), hu = std::min(uMax, this->G.Width - 0.5);
    const double lv = std::max(vMin, -0.5), hv = std::min(vMax, this->G.Height - 0.5);
    if (!(hu > lu) || !(hv > lv))
    {
      return 0; // off screen
    }
    const double fraction = (hu - lu) * (hv - lv) / ((uMax - uMin) * (vMax - vMin));
    double gu[3] = { 0, 0, 0 }, gv[3] = { 0, 0, 0 };
    for (int o = 0; o < 8; ++o)
    {
      for (int a = 0; a < 3; ++a)
      {
        const double sign = (o >> a) & 1 ? 1.0 : -1.0;
        gu[a] += sign * cu[o];
        gv[a] += sign * cv[o];
      }
    }
    for (int a = 0; a < 3; ++a)
    {
      gu[a] /= 8 * h[a];
      gv[a] /= 8 * h[a];
    }
    const double n[3] = { gu[1] * gv[2] - gu[2] * gv[1], gu[2] * gv[0] - gu[0] * gv[2],
      gu[0] * gv[1] - gu[1] * gv[0] };
    const double dd = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    double samples = dd > 0
      ? fraction * volume * std::fabs(n[0] * d[0] + n[1] * d[1] + n[2] * d[2]) / (dd * this->Step)
      : 0;
    // No more than every ray across the whole box.
    return std::min(samples, pixels * 2 * halfWorld / this->Step);
  }
};
// The options a view cost needs: a positive, finite sample distance, and the occupancy's slabs
// within the lattice's. Throws std::invalid_argument naming what is wrong.
void CheckViewCostOptions(const Occupancy& occupancy, const ViewCostOptions& options)
{
  if (!(options.SampleDistance > 0) || !std::isfinite(options.SampleDistance))
  {
    throw std::invalid_argument("vtkparc: the sample distance for a view cost is " +
      std::to_string(options.SampleDistance) + "; it must be positive and finite");
  }
  const CubeLattice& L = occupancy.Lattice;
  const int axis = options.Axis;
  if (axis < 0 || axis > 2 || options.FirstSlab < 0 ||
    options.FirstSlab + L.CubeDims[axis] > options.NumberOfSlabs)
  {
    throw std::invalid_argument("vtkparc: the occupancy's " + std::to_string(L.CubeDims[axis]) +
      " slabs from slab " + std::to_string(options.FirstSlab) + " do not fit in " +
      std::to_string(options.NumberOfSlabs) + " slabs");
  }
}

// The centre `c` and half size `h` (the occupancy's index space) of the box of the cubes
// first..last (inclusive along each axis).
void CubeBox(
  const Occupancy& occupancy, const int first[3], const int last[3], double c[3], double h[3])
{
  const CubeLattice& L = occupancy.Lattice;
  for (int a = 0; a < 3; ++a)
  {
    const double lo = occupancy.Origin[a] + L.FirstSample(a, first[a]);
    const double hi = occupancy.Origin[a] + L.LastSample(a, last[a]);
    c[a] = 0.5 * (lo + hi);
    h[a] = 0.5 * (hi - lo);
  }
}

} // anonymous namespace

//------------------------------------------------------------------------------
// A ray through pixel (u, v) samples at t = k step; in the variables (u, v, t) a region's
// samples are its volume over step, so a cube of index volume V holds
//   V |det d(u, v, t)/dx| / step = V |(grad u x grad v) . d| / (|d|^2 step)
// samples, with d the index-space ray direction of unit world length (grad u . d = grad v . d
// = 0, grad t . d = 1). The gradients are central differences over the cube, at its centre;
// the part of its projection outside the viewport is cut off. Free of the aliasing of a coarse
// ray grid, which over- or under-counts whole slabs seen edge-on.
std::vector<double> EstimateSlabSamples(
  const Occupancy& occupancy, const RayGeometry& g, const ViewCostOptions& options)
{
  CheckViewCostOptions(occupancy, options);
  const CubeLattice& L = occupancy.Lattice;
  const int axis = options.Axis;
  std::vector<double> slabs(options.NumberOfSlabs, 0.0);
  if (occupancy.NonEmpty.size() != static_cast<std::size_t>(L.GetNumberOfCubes()) || g.Width < 1 ||
    g.Height < 1)
  {
    return slabs; // nothing classified or no rays: no work
  }
  const BoxCost box = BoxCost::For(g, options.SampleDistance);
  double* local = slabs.data() + options.FirstSlab;
  // Neighbouring cubes share corners, which are lattice vertices (c +- h of integer bounds is
  // exact): each vertex is projected once, for the two vertex planes of a layer of cubes.
  const int vx = L.CubeDims[0] + 1, vy = L.CubeDims[1] + 1;
  struct Vertex
  {
    double U, V;
    int Layer = -1; // the vertex plane it was projected for
    bool Projected;
  };
  std::vector<Vertex> planes[2] = { std::vector<Vertex>(static_cast<std::size_t>(vx) * vy),
    std::vector<Vertex>(static_cast<std::size_t>(vx) * vy) };
  auto vertexAt = [&](int a, int n, int i)
  { return occupancy.Origin[a] + (i < n ? L.FirstSample(a, i) : L.LastSample(a, n - 1)); };
  auto project = [&](int i, int j, int k) -> const Vertex&
  {
    Vertex& v = planes[k & 1][i + static_cast<std::size_t>(vx) * j];
    if (v.Layer != k)
    {
      const double p[3] = { static_cast<double>(vertexAt(0, L.CubeDims[0], i)),
        static_cast<double>(vertexAt(1, L.CubeDims[1], j)),
        static_cast<double>(vertexAt(2, L.CubeDims[2], k)) };
      v.Projected = g.ProjectIndexPoint(p, v.U, v.V);
      v.Layer = k;
    }
    return v;
  };
  // Runs of non-empty, unclipped cubes of one size along an axis that is not the slab axis
  // (so a run lies in one slab) are one box each: the formula is exact for an affine
  // projection, and a run is kept short enough (a few cubes, and small against its distance
  // from a perspective eye, where the box would be split) for the centre's projection to stand
  // for it. Far fewer evaluations on dense occupancies; the cubes' corners are the runs'.
  const int r = axis == 0 ? 1 : 0;
  const int maxRun = 8;
  // One box: the cubes first .. first + length - 1 along r.
  auto evaluate = [&](const int first[3], int length)
  {
    int last[3] = { first[0], first[1], first[2] };
    last[r] += length - 1;
    double c[3], h[3];
    CubeBox(occupancy, first, last, c, h);
    if (length > 1 && g.Perspective)
    {
      // Near a perspective eye the projection varies over a run: its cubes one by one there
      // (as Samples splits what is too near, and drops what lies behind the eye).
      const double d[3] = { c[0] - box.Eye[0], c[1] - box.Eye[1], c[2] - box.Eye[2] };
      if (WorldLength(box.WorldFromIndex.data(), d) < 8 * WorldLength(box.WorldFromIndex.data(), h))
      {
        return false;
      }
    }
    double cu[8], cv[8];
    bool projected = true;
    for (int o = 0; o < 8 && projected; ++o)
    {
      int v[3] = { first[0] + (o & 1), first[1] + ((o >> 1) & 1), first[2] + ((o >> 2) & 1) };
      v[r] = (o >> r) & 1 ? last[r] + 1 : first[r];
      const Vertex& p = project(v[0], v[1], v[2]);
      cu[o] = p.U;
      cv[o] = p.V;
      projected = p.Projected;
    }
    local[first[axis]] += box.SamplesOf(c, h, 4, cu, cv, projected);
    return true;
  };
  auto flush = [&](const int first[3], int length)
  {
    if (!evaluate(first, length))
    {
      for (int n = 0; n < length; ++n)
      {
        int one[3] = { first[0], first[1], first[2] };
        one[r] += n;
        evaluate(one, 1);
      }
    }
  };
  for (int a = 0; a < 3; ++a)
  {
    if (!(L.LastSample(a, 0) > L.FirstSample(a, 0)))
    {
      return slabs; // a flat lattice: no cube has a volume
    }
  }
  // The cubes of one size along r: all but (where the samples do not divide evenly) the last.
  const int fullSize = L.LastSample(r, 0) - L.FirstSample(r, 0);
  const int lastSize = L.LastSample(r, L.CubeDims[r] - 1) - L.FirstSample(r, L.CubeDims[r] - 1);
  // The run axis innermost, z outermost (the vertex planes follow k).
  const int outer = r == 0 ? 1 : 0; // the other axis besides z and r
  const std::int64_t stride = r == 0 ? 1 : L.CubeDims[0];
  for (int k = 0; k < L.CubeDims[2]; ++k)
  {
    for (int m = 0; m < L.CubeDims[outer]; ++m)
    {
      int idx[3] = { 0, 0, k };
      idx[outer] = m;
      const std::uint8_t* row = occupancy.NonEmpty.data() + L.CubeIndex(idx[0], idx[1], idx[2]);
      int start[3] = { 0, 0, k };
      int length = 0;
      for (int n = 0; n < L.CubeDims[r]; ++n)
      {
        bool take = row[n * stride] != 0;
        if (!take && length == 0)
        {
          continue;
        }
        idx[r] = n;
        if (take && !options.ClippingPlanes.empty())
        {
          double c[3];
          for (int a = 0; a < 3; ++a)
          {
            c[a] = occupancy.Origin[a] + 0.5 * (L.FirstSample(a, idx[a]) + L.LastSample(a, idx[a]));
          }
          for (const ClipPlane& q : options.ClippingPlanes)
          {
            take = take && !(q[0] * c[0] + q[1] * c[1] + q[2] * c[2] + q[3] < 0);
          }
        }
        // A run holds cubes of one size along r.
        const bool joins =
          take && length > 0 && length < maxRun && (n < L.CubeDims[r] - 1 || lastSize == fullSize);
        if (length > 0 && !joins)
        {
          flush(start, length);
          length = 0;
        }
        if (take)
        {
          if (length == 0)
          {
            std::copy(idx, idx + 3, start);
          }
          ++length;
        }
      }
      if (length > 0)
      {
        flush(start, length);
      }
    }
  }
  return slabs;
}

//------------------------------------------------------------------------------
// Within one slab, the cubes in an order in which a cube comes before every cube it hides
// (for rays from the eye): along each of the two other axes, away from the eye's cube.
namespace
{
std::vector<int> AwayFromEye(int n, double eye, int cubeSize, bool perspective, double view)
{
  std::vector<int> order;
  order.reserve(n);
  int e = 0;
  if (perspective)
  {
    const double c = std::floor(eye / cubeSize);
    e = c < 0 ? -1 : (c >= n ? n : static_cast<int>(c));
  }
  else
  {
    e = view >= 0 ? -1 : n; // the eye far behind, against the view direction
  }
  for (int i = std::min(e, n - 1); i >= 0; --i)
  {
    order.push_back(i);
  }
  for (int i = std::max(e + 1, 0); i < n; ++i)
  {
    order.push_back(i);
  }
  return order;
}

// The samples of a slab's pixel (its Values) until the rays' optical depth within the slab
// reaches `depth` (below the slab's own optical depth): linear between the levels.
double SamplesToDepth(const float* v, double depth, double stop)
{
  double x0 = 0, y0 = 0;
  for (int k = 1; k <= SlabImages::Knots; ++k)
  {
    double x1 = stop * k / SlabImages::Knots, y1 = v[1 + k];
    if (!(x1 < v[1]))
    {
      x1 = v[1];
      y1 = v[0];
    }
    if (depth <= x1)
    {
      return x1 > x0 ? y0 + (y1 - y0) * (depth - x0) / (x1 - x0) : y1;
    }
    x0 = x1;
    y0 = y1;
  }
  return v[0];
}

// A footprint [Lo, Hi) along one axis of the coarse image and the sub-rays (SubRays per pixel,
// sub-ray i's centre at (i + 0.5) / SubRays) whose centres it holds: [First, End).
struct SubRaySpan
{
  double Lo, Hi;
  int First, End;
  SubRaySpan(double lo, double hi)
    : Lo(lo)
    , Hi(hi)
  {
    // The first centre at or after x is ceil(x SubRays - 0.5) = ceil(x SubRays + 0.5) - 1, a
    // ceiling of a non-negative value (footprints lie in [0, size]).
    auto ceiling = [](double v)
    {
      const int t = static_cast<int>(v);
      return t + (t < v);
    };
    this->First = ceiling(lo * SlabImages::SubRays + 0.5) - 1;
    this->End = ceiling(hi * SlabImages::SubRays + 0.5) - 1;
  }
  // Pixel x's covered sub-rays as bits 0..SubRays-1, or, where the footprint holds none of its
  // centres (narrower than a sub-ray there), the one holding the middle of the footprint's part
  // of the pixel: every pixel a footprint gives samples has a covering sub-ray.
  unsigned Bits(int x) const
  {
    constexpr int n = SlabImages::SubRays;
    const int first = std::max(this->First - n * x, 0), end = std::min(this->End - n * x, n);
    if (end > first)
    {
      return ((1u << end) - 1) & ~((1u << first) - 1);
    }
    const double middle = 0.5 * (std::max(this->Lo, 1.0 * x) + std::min(this->Hi, x + 1.0)) - x;
    return 1u << std::min(n - 1, static_cast<int>(middle * n));
  }
};

// The mask (bit x + SubRays y) of the sub-rays in the given columns and rows: the columns
// repeated in each row present (bit r of the rows moved to bit SubRays r; no carries, as the
// columns are below 2^SubRays).
unsigned SubRayMask(unsigned columns, unsigned rows)
{
  static_assert(SlabImages::SubRays == 4, "the spread of the rows is written for 4 sub-rays");
  return columns * ((rows & 1u) | (rows & 2u) << 3 | (rows & 4u) << 6 | (rows & 8u) << 9);
}

// The number of set bits of a sub-ray mask (below 2^16), by a table of bytes.
struct BitCounts
{
  unsigned char Of[256];
  BitCounts()
  {
    for (int i = 0; i < 256; ++i)
    {
      int n = 0;
      for (int b = i; b; b &= b - 1)
      {
        ++n;
      }
      Of[i] = static_cast<unsigned char>(n);
    }
  }
};
const BitCounts Bits;

int CountBits(unsigned mask)
{
  return Bits.Of[mask & 255u] + Bits.Of[mask >> 8 & 255u];
}

constexpr unsigned AllSubRays = (1u << (SlabImages::SubRays * SlabImages::SubRays)) - 1;

// Per number n of covering sub-rays, all of them over n: a pixel's mean over its rays over the
// mean over the covering ones.
struct SubRayShares
{
  double Of[SlabImages::SubRays * SlabImages::SubRays + 1];
  SubRayShares()
  {
    Of[0] = 0;
    for (int n = 1; n <= SlabImages::SubRays * SlabImages::SubRays; ++n)
    {
      Of[n] = static_cast<double>(SlabImages::SubRays * SlabImages::SubRays) / n;
    }
  }
};
const SubRayShares SubRayShare;

// A non-empty cube's footprint in a slab image: its coarse pixel rectangle [U0, U1) x [V0, V1),
// its samples per coarse pixel area and the optical depth per sample over the pixel's rays.
struct Footprint
{
  double U0, U1, V0, V1;
  double PerArea;
  double DepthPerSample;
};
} // anonymous namespace

SlabImages EstimateSlabImages(const Occupancy& occupancy, const std::vector<float>& density,
  const RayGeometry& g, const ViewCostOptions& options, int coarse, bool termination,
  double terminationOpacity)
{
  SlabImages im;
  EstimateSlabImages(occupancy, density, g, options, coarse, termination, terminationOpacity, im);
  return im;
}

void EstimateSlabImages(const Occupancy& occupancy, const std::vector<float>& density,
  const RayGeometry& g, const ViewCostOptions& options, int coarse, bool termination,
  double terminationOpacity, SlabImages& im)
{
  // The same checks and counting as EstimateSlabSamples.
  CheckViewCostOptions(occupancy, options);
  const CubeLattice& L = occupancy.Lattice;
  const int axis = options.Axis;
  im.NumberOfSlabs = options.NumberOfSlabs;
  im.Width = std::max(1, std::min(coarse, g.Width));
  im.Height = std::max(1, std::min(coarse, g.Height));
  im.Depth = termination && terminationOpacity < 1
    ? -std::log(1 - std::max(terminationOpacity, 1e-6))
    : std::numeric_limits<double>::infinity();
  const std::size_t pixels = static_cast<std::size_t>(im.Width) * im.Height;
  im.Data.assign(static_cast<std::size_t>(im.NumberOfSlabs) * pixels * SlabImages::Values, 0.0f);
  im.Direction.assign(pixels, 1.0f);
  if (g.Width < 1 || g.Height < 1)
  {
    return;
  }
  for (int y = 0; y < im.Height; ++y)
  {
    for (int x = 0; x < im.Width; ++x)
    {
      double o[3], d[3];
      g.IndexRay(std::min(g.Width - 1, static_cast<int>((x + 0.5) * g.Width / im.Width)),
        std::min(g.Height - 1, static_cast<int>((y + 0.5) * g.Height / im.Height)), o, d);
      im.Direction[x + static_cast<std::size_t>(im.Width) * y] = d[axis] < 0 ? -1.0f : 1.0f;
    }
  }
  const bool haveCubes =
    occupancy.NonEmpty.size() == static_cast<std::size_t>(L.GetNumberOfCubes());
  const bool haveDensity = density.size() == occupancy.NonEmpty.size();
  for (int a = 0; a < 3; ++a)
  {
    if (!haveCubes || !(L.LastSample(a, 0) > L.FirstSample(a, 0)))
    {
      return;
    }
  }
  const BoxCost box = BoxCost::For(g, options.SampleDistance);
  const int a1 = axis == 0 ? 1 : 0, a2 = axis == 2 ? 1 : 2;
  const std::vector<int> order1 = AwayFromEye(L.CubeDims[a1], box.Eye[a1] - occupancy.Origin[a1],
    L.CubeSize[a1], g.Perspective, box.View[a1]);
  const std::vector<int> order2 = AwayFromEye(L.CubeDims[a2], box.Eye[a2] - occupancy.Origin[a2],
    L.CubeSize[a2], g.Perspective, box.View[a2]);
  // Coarse pixel coordinates: the viewport [-0.5, size - 0.5] onto [0, coarse size].
  const double su = static_cast<double>(im.Width) / g.Width;
  const double sv = static_cast<double>(im.Height) / g.Height;
  const double raysPerPixel = 1.0 / (su * sv);
  const float unset = -1.0f;
  // Pixel-major (a pixel's slabs together, for the walks of TerminatedSlabCosts).
  const std::size_t pixelStride = static_cast<std::size_t>(im.NumberOfSlabs) * SlabImages::Values;
  // The two vertex planes of a slab, each vertex projected once (cubes share corners, which are
  // lattice vertices: c +- h of integer bounds is exact), and a slab's far plane kept as the
  // next slab's near one: two buffers, by the plane's parity.
  const int n1 = L.CubeDims[a1] + 1, n2 = L.CubeDims[a2] + 1;
  struct Vertex
  {
    double U, V;
    int Plane = -1; // the vertex plane along the axis it was projected for
    bool Projected;
  };
  auto vertexAt = [&](int a, int i)
  {
    const int n = L.CubeDims[a];
    return occupancy.Origin[a] + (i < n ? L.FirstSample(a, i) : L.LastSample(a, n - 1));
  };
  // Corner o of a cube (at c + (+-h) per bit of o, bit a along axis a): its vertex plane past
  // the cube's near one, and its place in the plane past the cube's first vertex (i1, i2), the
  // same for every cube.
  int cornerPlane[8];
  std::size_t cornerOffset[8];
  for (int o = 0; o < 8; ++o)
  {
    cornerPlane[o] = (o >> axis) & 1;
    cornerOffset[o] = static_cast<std::size_t>((o >> a1) & 1) +
      static_cast<std::size_t>(n1) * static_cast<std::size_t>((o >> a2) & 1);
  }
  const std::size_t planeSize = static_cast<std::size_t>(n1) * n2;
  // This rank's slabs of each pixel, in one run per pixel: their levels are first unset.
  const int slabs = L.CubeDims[axis];
  const std::size_t ownFirst = static_cast<std::size_t>(options.FirstSlab) * SlabImages::Values;
  auto eachPixel = [&](auto f)
  {
    vtkSMPTools::For(0, static_cast<vtkIdType>(pixels),
      [&](vtkIdType q0, vtkIdType q1)
      {
        for (vtkIdType q = q0; q < q1; ++q)
        {
          float* v = im.Data.data() + q * pixelStride + ownFirst;
          for (int s = 0; s < slabs; ++s, v += SlabImages::Values)
          {
            f(v);
          }
        }
      });
  };
  eachPixel([unset](float* v) { std::fill(v + 2, v + 2 + SlabImages::Knots, unset); });
  // Slabs in parallel: a slab's values are its own cubes' alone, whatever thread makes them.
  // Each run of slabs keeps its own vertex planes.
  vtkSMPTools::For(0, slabs,
    [&](vtkIdType firstSlab, vtkIdType endSlab)
    {
      std::vector<Vertex> vertices(2 * planeSize);
      std::vector<Footprint> feet; // one slab's, front to back
      for (int sl = static_cast<int>(firstSlab); sl < endSlab; ++sl)
      {
        float* slab =
          im.Data.data() + static_cast<std::size_t>(options.FirstSlab + sl) * SlabImages::Values;
        for (int i2 : order2)
        {
          for (int i1 : order1)
          {
            int idx[3];
            idx[axis] = sl;
            idx[a1] = i1;
            idx[a2] = i2;
            const std::int64_t cube = L.CubeIndex(idx[0], idx[1], idx[2]);
            if (!occupancy.NonEmpty[cube])
            {
              continue;
            }
            double c[3], h[3];
            CubeBox(occupancy, idx, idx, c, h);
            bool take = true;
            for (const ClipPlane& q : options.ClippingPlanes)
            {
              take = take && !(q[0] * c[0] + q[1] * c[1] + q[2] * c[2] + q[3] < 0);
            }
            if (!take)
            {
              continue;
            }
            double cu[8], cv[8];
            bool projected = true;
            const std::size_t first = i1 + static_cast<std::size_t>(n1) * i2;
            // All eight corners, then their bounds: a loop of fixed length the compiler unrolls.
            for (int o = 0; o < 8; ++o)
            {
              const int plane = sl + cornerPlane[o];
              const std::size_t at = first + cornerOffset[o];
              Vertex& x = vertices[(plane & 1) * planeSize + at];
              if (x.Plane != plane)
              {
                double p[3];
                p[axis] = vertexAt(axis, plane);
                p[a1] = vertexAt(a1, i1 + static_cast<int>((o >> a1) & 1));
                p[a2] = vertexAt(a2, i2 + static_cast<int>((o >> a2) & 1));
                x.Projected = g.ProjectIndexPoint(p, x.U, x.V);
                x.Plane = plane;
              }
              cu[o] = x.U;
              cv[o] = x.V;
              projected = projected && x.Projected;
            }
            if (!projected)
            {
              continue; // astride or behind the eye: no footprint to spread over (rare)
            }
            double uMin = cu[0], uMax = cu[0], vMin = cv[0], vMax = cv[0];
            for (int o = 1; o < 8; ++o)
            {
              uMin = std::min(uMin, cu[o]);
              uMax = std::max(uMax, cu[o]);
              vMin = std::min(vMin, cv[o]);
              vMax = std::max(vMax, cv[o]);
            }
            const double bounds[4] = { uMin, uMax, vMin, vMax };
            const double u0 = std::max(0.0, (uMin + 0.5) * su);
            const double u1 = std::min(1.0 * im.Width, (uMax + 0.5) * su);
            const double v0 = std::max(0.0, (vMin + 0.5) * sv);
            const double v1 = std::min(1.0 * im.Height, (vMax + 0.5) * sv);
            if (!(u1 > u0) || !(v1 > v0))
            {
              continue;
            }
            const double samples = box.SamplesOf(c, h, 4, cu, cv, projected, bounds);
            if (!(samples > 0))
            {
              continue;
            }
            feet.push_back({ u0, u1, v0, v1, samples / ((u1 - u0) * (v1 - v0)),
              haveDensity ? density[cube] * options.SampleDistance / raysPerPixel : 0.0 });
            // The coverage first: the optical depth is per covering ray.
            const SubRaySpan across(u0, u1), down(v0, v1);
            for (int y = static_cast<int>(v0); y < im.Height && y < v1; ++y)
            {
              const unsigned rows = down.Bits(y);
              for (int x = static_cast<int>(u0); x < im.Width && x < u1; ++x)
              {
                float* v = slab + (x + static_cast<std::size_t>(im.Width) * y) * pixelStride;
                v[SlabImages::Coverage] =
                  static_cast<float>(static_cast<unsigned>(v[SlabImages::Coverage]) |
                    SubRayMask(across.Bits(x), rows));
              }
            }
          }
        }
        for (const Footprint& f : feet)
        {
          for (int y = static_cast<int>(f.V0); y < im.Height && y < f.V1; ++y)
          {
            const double oy = std::min(f.V1, y + 1.0) - std::max(f.V0, 1.0 * y);
            for (int x = static_cast<int>(f.U0); x < im.Width && x < f.U1; ++x)
            {
              const double ox = std::min(f.U1, x + 1.0) - std::max(f.U0, 1.0 * x);
              const double s = f.PerArea * ox * oy;
              float* v = slab + (x + static_cast<std::size_t>(im.Width) * y) * pixelStride;
              const double tau = s * f.DepthPerSample *
                SubRayShare.Of[CountBits(static_cast<unsigned>(v[SlabImages::Coverage]))];
              for (int k = 1; k <= SlabImages::Knots && tau > 0; ++k)
              {
                const double level = im.Depth * k / SlabImages::Knots;
                if (!(v[1] + tau >= level))
                {
                  break; // the levels rise with k: none further is reached either
                }
                if (v[1 + k] == unset)
                {
                  v[1 + k] = static_cast<float>(v[0] + s * std::max(0.0, level - v[1]) / tau);
                }
              }
              v[0] = static_cast<float>(v[0] + s);
              v[1] = static_cast<float>(v[1] + tau);
            }
          }
        }
        feet.clear();
      }
    });
  // A level a pixel's rays do not reach within the slab: all its samples.
  eachPixel(
    [unset](float* v)
    {
      for (int k = 1; k <= SlabImages::Knots; ++k)
      {
        v[1 + k] = v[1 + k] == unset ? v[0] : v[1 + k];
      }
    });
}

//------------------------------------------------------------------------------
namespace
{
// Pixel share `offset` of `stride`: the pixels q with q % stride == offset, one rank's when the
// ranks split the walk.
void CheckPixelShare(int offset, int stride)
{
  if (stride < 1 || offset < 0 || offset >= stride)
  {
    throw std::invalid_argument("vtkparc: pixel share " + std::to_string(offset) + " of " +
      std::to_string(stride) + " does not exist");
  }
}
} // anonymous namespace

std::vector<double> TerminatedSlabCosts(
  const SlabImages& images, const std::vector<int>& cuts, int offset, int stride)
{
  const int n = images.NumberOfSlabs;
  std::vector<double> costs(n, 0.0);
  const std::size_t pixels = static_cast<std::size_t>(images.Width) * images.Height;
  if (images.Data.size() != static_cast<std::size_t>(n) * pixels * SlabImages::Values ||
    images.Direction.size() != pixels)
  {
    throw std::invalid_argument("vtkparc: slab images of the wrong size");
  }
  CheckPixelShare(offset, stride);
  // Per pixel, its sub-rays in groups that have crossed the same optical depth in the piece so
  // far (disjoint masks; one group while every slab covers the whole pixel), and those stopped.
  struct RayGroup
  {
    unsigned Mask;
    double Depth;
  };
  constexpr int subRays = SlabImages::SubRays * SlabImages::SubRays;
  std::array<RayGroup, subRays> groups;
  for (std::size_t p = 0; p + 1 < cuts.size(); ++p)
  {
    const int a = std::max(0, cuts[p]), b = std::min(n, cuts[p + 1]);
    for (std::size_t q = offset; q < pixels; q += stride)
    {
      const bool up = images.Direction[q] >= 0;
      int count = 1;
      groups[0] = { AllSubRays, 0.0 };
      unsigned stopped = 0;
      for (int t = 0; t < b - a && stopped != AllSubRays; ++t)
      {
        const int s = up ? a + t : b - 1 - t;
        const float* v = images.Data.data() + (q * n + s) * SlabImages::Values;
        if (!(v[0] > 0))
        {
          continue;
        }
        unsigned covered = static_cast<unsigned>(v[SlabImages::Coverage]) & AllSubRays;
        covered = covered ? covered : AllSubRays;
        const double perRay = v[0] / CountBits(covered);
        const int before = count;
        bool emptied = false;
        for (int i = 0; i < before; ++i)
        {
          RayGroup& group = groups[i];
          const unsigned in = group.Mask & covered;
          if (!in)
          {
            continue;
          }
          const double left = images.Depth - group.Depth; // what its rays may still cross
          double after = images.Depth;
          if (!(v[1] > left))
          {
            costs[s] += perRay * CountBits(in);
            after = group.Depth + v[1];
          }
          else
          {
            costs[s] += SamplesToDepth(v, left, images.Depth) / CountBits(covered) * CountBits(in);
          }
          if (!(after < images.Depth))
          {
            stopped |= in;
            group.Mask &= ~in;
            emptied = emptied || !group.Mask;
          }
          else if (in == group.Mask)
          {
            group.Depth = after;
          }
          else
          {
            group.Mask &= ~in;
            groups[count++] = { in, after };
          }
        }
        if (emptied)
        {
          count = static_cast<int>(std::remove_if(groups.begin(), groups.begin() + count,
                                     [](const RayGroup& g) { return !g.Mask; }) -
            groups.begin());
        }
      }
    }
  }
  return costs;
}

//------------------------------------------------------------------------------
namespace
{
// The pixels q < pixels of share `offset` of `stride` (q % stride == offset).
std::size_t PixelsOfShare(std::size_t pixels, int offset, int stride)
{
  CheckPixelShare(offset, stride);
  const std::size_t o = static_cast<std::size_t>(offset), n = static_cast<std::size_t>(stride);
  return o < pixels ? (pixels - o + n - 1) / n : 0;
}

// PixelsOfShare of the images' pixels, after the slabs' and the images' checks.
std::size_t PixelsOfShare(const SlabImages& images, int first, int end, int offset, int stride)
{
  const std::size_t pixels = static_cast<std::size_t>(images.Width) * images.Height;
  const std::size_t share = PixelsOfShare(pixels, offset, stride);
  if (first < 0 || end < first || end > images.NumberOfSlabs ||
    images.Data.size() != pixels * images.NumberOfSlabs * SlabImages::Values ||
    images.Direction.size() != pixels)
  {
    throw std::invalid_argument("vtkparc: slabs [" + std::to_string(first) + ", " +
      std::to_string(end) + ") of slab images of " + std::to_string(images.NumberOfSlabs) +
      " slabs, or images of the wrong size");
  }
  return share;
}
} // anonymous namespace

std::size_t PixelShareLength(std::size_t pixels, int slabs, int offset, int stride)
{
  return PixelsOfShare(pixels, offset, stride) *
    (1 + static_cast<std::size_t>(std::max(0, slabs)) * SlabImages::Values);
}

float* PackPixelShare(
  const SlabImages& images, int first, int end, int offset, int stride, float* out)
{
  const std::size_t share = PixelsOfShare(images, first, end, offset, stride);
  const std::size_t run = static_cast<std::size_t>(end - first) * SlabImages::Values;
  for (std::size_t i = 0, q = offset; i < share; ++i, q += stride)
  {
    *out++ = images.Direction[q];
    // A pixel's slabs are contiguous (pixel-major), so one copy.
    const float* v = images.Data.data() + (q * images.NumberOfSlabs + first) * SlabImages::Values;
    out = std::copy_n(v, run, out);
  }
  return out;
}

const float* UnpackPixelShare(
  const float* in, int first, int end, int offset, int stride, SlabImages& images)
{
  const std::size_t share = PixelsOfShare(images, first, end, offset, stride);
  const std::size_t run = static_cast<std::size_t>(end - first) * SlabImages::Values;
  for (std::size_t i = 0, q = offset; i < share; ++i, q += stride)
  {
    images.Direction[q] = std::max(images.Direction[q], *in++);
    std::copy_n(
      in, run, images.Data.data() + (q * images.NumberOfSlabs + first) * SlabImages::Values);
    in += run;
  }
  return in;
}

//------------------------------------------------------------------------------
namespace
{
// PartitionTerminated with the terminated slab costs of `start` given (`slab`); `bestSlab`
// receives those of the partition returned.
SlabPartition PartitionTerminatedFrom(const TerminatedCostFunction& costs,
  const std::vector<int>& start, std::vector<double> slab, PartitionMethod method, int iterations,
  std::vector<double>& bestSlab)
{
  const int pieces = static_cast<int>(start.size()) - 1;
  if (method == PartitionMethod::Naive)
  {
    SlabPartition out;
    out.Cuts = PartitionSlabs(std::vector<double>(start.back(), 0.0), pieces, method).Cuts;
    bestSlab = costs(out.Cuts);
    out.PieceCosts = PieceCostsOf(bestSlab, out.Cuts);
    return out;
  }
  auto objective = [&](const SlabPartition& p)
  {
    return method == PartitionMethod::MinSquaredDeviation ? p.GetSquaredDeviation()
                                                          : p.GetMaximumCost();
  };
  SlabPartition best;
  best.Cuts = start;
  best.PieceCosts = PieceCostsOf(slab, start);
  bestSlab = slab;
  std::vector<int> cuts = start;
  for (int it = 0; it < iterations; ++it)
  {
    const std::vector<int> next = PartitionSlabs(slab, pieces, method).Cuts;
    if (next == cuts)
    {
      break; // a fixed point: its own costs ask for it again
    }
    slab = costs(next);
    SlabPartition candidate;
    candidate.Cuts = next;
    candidate.PieceCosts = PieceCostsOf(slab, next);
    if (objective(candidate) < objective(best))
    {
      best = std::move(candidate);
      bestSlab = slab;
    }
    cuts = next;
  }
  return best;
}

// The slab images' cost function, after the check that `cuts` cut their slabs.
TerminatedCostFunction CostsOfImages(const SlabImages& images, const std::vector<int>& cuts)
{
  if (cuts.size() < 2 || cuts.front() != 0 || cuts.back() != images.NumberOfSlabs)
  {
    throw std::invalid_argument(
      "vtkparc: the partition does not cut the " + std::to_string(images.NumberOfSlabs) + " slabs");
  }
  return [&images](const std::vector<int>& c) { return TerminatedSlabCosts(images, c); };
}

// The start of a terminated partition and its costs, checked: every slab cut, a cost per slab.
std::vector<double> StartCosts(const TerminatedCostFunction& costs, const std::vector<int>& start)
{
  if (start.size() < 2 || start.front() != 0 || start.back() < 0)
  {
    throw std::invalid_argument("vtkparc: the starting partition does not cut the slabs");
  }
  std::vector<double> slab = costs(start);
  if (slab.size() != static_cast<std::size_t>(start.back()))
  {
    throw std::invalid_argument(
      "vtkparc: the starting partition does not cut the " + std::to_string(slab.size()) + " slabs");
  }
  return slab;
}
} // anonymous namespace

SlabPartition PartitionTerminated(const TerminatedCostFunction& costs,
  const std::vector<int>& start, PartitionMethod method, int iterations)
{
  std::vector<double> bestSlab;
  return PartitionTerminatedFrom(
    costs, start, StartCosts(costs, start), method, iterations, bestSlab);
}

SlabPartition PartitionTerminated(
  const SlabImages& images, const std::vector<int>& start, PartitionMethod method, int iterations)
{
  return PartitionTerminated(CostsOfImages(images, start), start, method, iterations);
}

//------------------------------------------------------------------------------
std::vector<double> ScaleToMeasured(
  const std::vector<double>& estimate, int first, int end, double measured)
{
  std::vector<double> out(estimate.size(), 0.0);
  first = std::max(first, 0);
  end = std::min(end, static_cast<int>(estimate.size()));
  if (first >= end || !(measured > 0))
  {
    return out;
  }
  double sum = 0;
  for (int s = first; s < end; ++s)
  {
    sum += estimate[s];
  }
  for (int s = first; s < end; ++s)
  {
    out[s] = sum > 0 ? estimate[s] * (measured / sum) : measured / (end - first);
  }
  return out;
}

//------------------------------------------------------------------------------
std::vector<int> NewSlabsPerPiece(const std::vector<int>& from, const std::vector<int>& to)
{
  std::vector<int> out;
  for (std::size_t p = 0; p + 1 < to.size(); ++p)
  {
    const int a = to[p], b = to[p + 1];
    int kept = 0;
    if (p + 1 < from.size())
    {
      kept = std::max(0, std::min(b, from[p + 1]) - std::max(a, from[p]));
    }
    out.push_back(std::max(0, b - a) - kept);
  }
  return out;
}

//------------------------------------------------------------------------------
// The hysteresis rule of PlanRebalance, on a plan whose Cuts, CurrentMax and NewMax are set.
static void DecideRebalance(const std::vector<int>& current, double threshold, double msPerCost,
  double msPerSlab, double horizon, RebalancePlan& plan)
{
  const std::vector<int> moved = NewSlabsPerPiece(current, plan.Cuts);
  for (int m : moved)
  {
    plan.MostNewSlabs = std::max(plan.MostNewSlabs, m);
    plan.NewSlabs += m;
  }
  const double gain = plan.CurrentMax - plan.NewMax;
  bool worth = plan.NewSlabs > 0 && gain > threshold * plan.CurrentMax;
  if (worth && msPerCost > 0 && msPerSlab > 0)
  {
    worth = gain * msPerCost * horizon > plan.MostNewSlabs * msPerSlab;
  }
  plan.Rebalance = worth;
}

//------------------------------------------------------------------------------
RebalancePlan PlanRebalance(const std::vector<double>& costs, const std::vector<int>& current,
  PartitionMethod method, double threshold, double msPerCost, double msPerSlab, double horizon)
{
  RebalancePlan plan;
  const int pieces = static_cast<int>(current.size()) - 1;
  if (pieces < 1 || current.back() != static_cast<int>(costs.size()))
  {
    throw std::invalid_argument(
      "vtkparc: the current partition does not cut the " + std::to_string(costs.size()) + " slabs");
  }
  const SlabPartition next = PartitionSlabs(costs, pieces, method);
  plan.Cuts = next.Cuts;
  const std::vector<double> now = PieceCostsOf(costs, current);
  plan.CurrentMax = *std::max_element(now.begin(), now.end());
  plan.NewMax = next.GetMaximumCost();
  DecideRebalance(current, threshold, msPerCost, msPerSlab, horizon, plan);
  return plan;
}

//------------------------------------------------------------------------------
RebalancePlan PlanTerminatedRebalance(const TerminatedCostFunction& costs,
  const std::vector<int>& current, PartitionMethod method, double threshold, double msPerCost,
  double msPerSlab, double horizon)
{
  RebalancePlan plan;
  const std::vector<double> slab = StartCosts(costs, current);
  const std::vector<double> now = PieceCostsOf(slab, current);
  std::vector<double> nextSlab;
  const SlabPartition next = PartitionTerminatedFrom(costs, current, slab, method, 4, nextSlab);
  plan.Cuts = next.Cuts;
  plan.CurrentMax = *std::max_element(now.begin(), now.end());
  plan.NewMax = next.GetMaximumCost();
  DecideRebalance(current, threshold, msPerCost, msPerSlab, horizon, plan);
  plan.SlabCosts = plan.Rebalance ? std::move(nextSlab) : slab;
  return plan;
}

//------------------------------------------------------------------------------
RebalancePlan PlanTerminatedRebalance(const SlabImages& images, const std::vector<int>& current,
  PartitionMethod method, double threshold, double msPerCost, double msPerSlab, double horizon)
{
  return PlanTerminatedRebalance(
    CostsOfImages(images, current), current, method, threshold, msPerCost, msPerSlab, horizon);
}

} // namespace vtkparc
