// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
#include "vtkPARCViewCost.h"

#include <algorithm>
#include <array>
#include <cmath>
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
  const double* WorldFromIndex;
  std::array<double, 3> Eye, View;
  double Step;

  double Samples(const double c[3], const double h[3], int depth) const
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
    const double halfWorld = WorldLength(this->WorldFromIndex, h);
    bool split = false;
    if (this->G.Perspective)
    {
      const double distance = WorldLength(this->WorldFromIndex, d);
      split = distance < 4 * halfWorld;
      for (double& x : d)
      {
        x = distance > 0 ? x / distance : 0;
      }
    }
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
    for (int o = 1; o < 8; ++o)
    {
      uMin = std::min(uMin, cu[o]);
      uMax = std::max(uMax, cu[o]);
      vMin = std::min(vMin, cv[o]);
      vMax = std::max(vMax, cv[o]);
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
        gu[a] += sign * cu[o] / (8 * h[a]);
        gv[a] += sign * cv[o] / (8 * h[a]);
      }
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
  std::vector<double> slabs(options.NumberOfSlabs, 0.0);
  if (occupancy.NonEmpty.size() != static_cast<std::size_t>(L.GetNumberOfCubes()) || g.Width < 1 ||
    g.Height < 1)
  {
    return slabs; // nothing classified or no rays: no work
  }
  double worldFromIndex[9];
  InvertLinear(g.IndexFromWorld, worldFromIndex);
  const double eye4[4] = { g.Eye[0], g.Eye[1], g.Eye[2], 1 };
  const double view4[4] = { g.ViewDirection[0], g.ViewDirection[1], g.ViewDirection[2], 0 };
  double eye[4], view[4];
  Transform(g.IndexFromWorld, eye4, eye);
  Transform(g.IndexFromWorld, view4, view);
  BoxCost box{ g, worldFromIndex, { { eye[0], eye[1], eye[2] } }, { { view[0], view[1], view[2] } },
    options.SampleDistance };
  double* local = slabs.data() + options.FirstSlab;
  for (int k = 0; k < L.CubeDims[2]; ++k)
  {
    for (int j = 0; j < L.CubeDims[1]; ++j)
    {
      for (int i = 0; i < L.CubeDims[0]; ++i)
      {
        if (!occupancy.NonEmpty[L.CubeIndex(i, j, k)])
        {
          continue;
        }
        const int idx[3] = { i, j, k };
        double c[3], h[3], volume = 1;
        for (int a = 0; a < 3; ++a)
        {
          const double lo = occupancy.Origin[a] + L.FirstSample(a, idx[a]);
          const double hi = occupancy.Origin[a] + L.LastSample(a, idx[a]);
          c[a] = 0.5 * (lo + hi);
          h[a] = 0.5 * (hi - lo);
          volume *= hi - lo;
        }
        if (!(volume > 0))
        {
          continue;
        }
        bool clipped = false;
        for (const ClipPlane& q : options.ClippingPlanes)
        {
          clipped = clipped || q[0] * c[0] + q[1] * c[1] + q[2] * c[2] + q[3] < 0;
        }
        if (!clipped)
        {
          local[idx[axis]] += box.Samples(c, h, 4);
        }
      }
    }
  }
  return slabs;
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
  const std::vector<int> moved = NewSlabsPerPiece(current, next.Cuts);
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
  return plan;
}

} // namespace vtkparc
