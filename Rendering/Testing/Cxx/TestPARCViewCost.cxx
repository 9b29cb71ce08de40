// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
// The view cost estimate against the samples the kernel's rule takes (every pixel's ray
// sampled at t = k SampleDistance inside the non-empty cubes, counted per slab), on seeded
// random occupancies and views from outside, inside, along and across the slab axis, and with
// part of the volume off screen; and the partition the estimate gives against the best one.
// The slab images are the same bits whatever the number of threads.
#include "PARCTestCheck.h"
#include "PARCTestGeometry.h"
#include "vtkPARCSlabPartition.h"
#include "vtkPARCViewCost.h"
#include "vtkSMPTools.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

namespace
{
using namespace vtkparc;

// Blobs of non-empty cubes (a few spheres in cube space), seeded; cubes of `size` samples.
Occupancy RandomOccupancy(std::mt19937& rng, const int cubeDims[3], const int size[3])
{
  Occupancy occ;
  int samples[3];
  for (int a = 0; a < 3; ++a)
  {
    samples[a] = cubeDims[a] * size[a] + 1;
  }
  occ.Lattice = CubeLattice::FromCubeSize(samples, size);
  occ.NonEmpty.assign(static_cast<std::size_t>(occ.Lattice.GetNumberOfCubes()), 0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int blobs = 2 + static_cast<int>(rng() % 3);
  for (int b = 0; b < blobs; ++b)
  {
    const double c[3] = { u(rng) * cubeDims[0], u(rng) * cubeDims[1], u(rng) * cubeDims[2] };
    const double r = 1.5 + u(rng) * 0.3 * cubeDims[2];
    for (int k = 0; k < cubeDims[2]; ++k)
    {
      for (int j = 0; j < cubeDims[1]; ++j)
      {
        for (int i = 0; i < cubeDims[0]; ++i)
        {
          const double d = std::hypot(i + 0.5 - c[0], j + 0.5 - c[1], k + 0.5 - c[2]);
          if (d < r)
          {
            occ.NonEmpty[occ.Lattice.CubeIndex(i, j, k)] = 1;
          }
        }
      }
    }
  }
  return occ;
}

Occupancy RandomOccupancy(std::mt19937& rng, const int cubeDims[3], int cubeSize)
{
  const int size[3] = { cubeSize, cubeSize, cubeSize };
  return RandomOccupancy(rng, cubeDims, size);
}

// Every pixel's samples at t = k step inside the lattice box and a non-empty cube, per slab.
std::vector<double> CountSamples(
  const Occupancy& occ, const RayGeometry& g, double step, int axis, int first, int slabs)
{
  const CubeLattice& L = occ.Lattice;
  std::vector<double> out(slabs, 0.0);
  double lo[3], hi[3];
  for (int a = 0; a < 3; ++a)
  {
    lo[a] = occ.Origin[a];
    hi[a] = occ.Origin[a] + L.SampleDims[a] - 1;
  }
  for (int p = 0; p < g.Width * g.Height; ++p)
  {
    const double o[3] = { g.Origins[3 * p], g.Origins[3 * p + 1], g.Origins[3 * p + 2] };
    const double d[3] = { g.Directions[3 * p], g.Directions[3 * p + 1], g.Directions[3 * p + 2] };
    double t0 = 0, t1 = 1e300;
    if (!ClipToBox(o, d, lo, hi, t0, t1))
    {
      continue;
    }
    for (double k = std::ceil(t0 / step); k * step <= t1; k += 1)
    {
      int c[3];
      for (int a = 0; a < 3; ++a)
      {
        const double x = o[a] + k * step * d[a] - occ.Origin[a];
        c[a] =
          std::min(std::max(static_cast<int>(std::floor(x / L.CubeSize[a])), 0), L.CubeDims[a] - 1);
      }
      if (occ.NonEmpty[L.CubeIndex(c[0], c[1], c[2])])
      {
        out[first + c[axis]] += 1;
      }
    }
  }
  return out;
}

double Sum(const std::vector<double>& v)
{
  double s = 0;
  for (double x : v)
  {
    s += x;
  }
  return s;
}

// The largest piece of `cuts` under `truth`, over the mean.
double TrueImbalance(const std::vector<double>& truth, const std::vector<int>& cuts)
{
  const std::vector<double> pieces = PieceCostsOf(truth, cuts);
  const double mean = Sum(pieces) / pieces.size();
  return mean > 0 ? *std::max_element(pieces.begin(), pieces.end()) / mean : 1.0;
}

void TestAgainstCounts()
{
  std::mt19937 rng(20261216);
  int cases = 0;
  double worstTotal = 0, worstSlabs = 0, worstBalance = 0;
  for (int t = 0; t < 12; ++t)
  {
    const int cubeDims[3] = { 10 + static_cast<int>(rng() % 6), 8 + static_cast<int>(rng() % 6),
      14 + static_cast<int>(rng() % 8) };
    const int axis = static_cast<int>(rng() % 3);
    Occupancy occ = RandomOccupancy(rng, cubeDims, 3);
    if (t % 4 == 3)
    {
      // Inside: scattered cubes everywhere too, so that some are in front of the eye.
      for (auto& c : occ.NonEmpty)
      {
        c = c || rng() % 3 == 0;
      }
    }
    const double centre[3] = { 1.5 * cubeDims[0], 1.5 * cubeDims[1], 1.5 * cubeDims[2] };
    // Outside (oblique, perspective or parallel), along and across the axis, and inside.
    const int view = t % 4;
    double eye[3];
    const double dist = view == 3 ? 0.0 : 90.0;
    const double angle = 0.7 + 0.4 * t;
    const double dirs[4][3] = { { std::cos(angle), 0.4, std::sin(angle) }, { 0, 0, 1 },
      { 1, 0.05, 0 }, { 0.3, 0.2, 1 } };
    double dir[3] = { dirs[view][0], dirs[view][1], dirs[view][2] };
    if (view == 1 || view == 2)
    {
      // Along the slab axis, then across it.
      dir[0] = dir[1] = dir[2] = 0;
      dir[view == 1 ? axis : (axis + 1) % 3] = 1;
      dir[(axis + 2) % 3] = 0.05;
    }
    for (int a = 0; a < 3; ++a)
    {
      eye[a] = centre[a] + dist * dir[a];
    }
    const bool perspective = view == 3 || view != 2 || t % 8 < 4;
    // Inside: the eye at the centre, looking away along `dir`.
    double target[3];
    for (int a = 0; a < 3; ++a)
    {
      target[a] = view == 3 ? centre[a] + 10 * dir[a] : centre[a];
    }
    const RayGeometry g = parctest::MakeGeometry(perspective, eye, target, 128);
    const double step = 0.5;
    const int slabs = cubeDims[axis];
    ViewCostOptions options;
    options.SampleDistance = step;
    options.Axis = axis;
    options.NumberOfSlabs = slabs;
    const std::vector<double> estimate = EstimateSlabSamples(occ, g, options);
    const std::vector<double> truth = CountSamples(occ, g, step, axis, 0, slabs);
    const double total = Sum(truth);
    double slabError = 0;
    for (int s = 0; s < slabs; ++s)
    {
      slabError += std::fabs(estimate[s] - truth[s]);
    }
    const double totalError = std::fabs(Sum(estimate) - total) / total;
    slabError /= total;
    // The partition from the estimate, judged by the true samples, against the best one.
    const int pieces = 4;
    const auto fromEstimate = PartitionSlabs(estimate, pieces, PartitionMethod::MinMax);
    const auto best = PartitionSlabs(truth, pieces, PartitionMethod::MinMax);
    const double balance =
      TrueImbalance(truth, fromEstimate.Cuts) / TrueImbalance(truth, best.Cuts) - 1;
    worstTotal = std::max(worstTotal, totalError);
    worstSlabs = std::max(worstSlabs, slabError);
    worstBalance = std::max(worstBalance, balance);
    // The centre of each cube stands for it: a few percent near the silhouette and the eye.
    PARC_CHECK(totalError < 0.06 && slabError < 0.1 && balance < 0.02,
      "case %d (view %d, axis %d): total off by %.4f, per-slab L1 %.4f, partition %.4f worse", t,
      view, axis, totalError, slabError, balance);
    ++cases;
  }
  std::printf("view cost: %d cases; worst total error %.4f, per-slab L1 %.4f, MinMax partition "
              "%.4f above the best\n",
    cases, worstTotal, worstSlabs, worstBalance);
}

// CountSamples with early termination over the pieces `cuts`: every piece's rays start
// transparent where they enter it, each sample in a non-empty cube is taken while the ray's
// transmittance in the piece is above 1 - opacity, then lowers it by exp(-density step).
std::vector<double> CountTerminatedSamples(const Occupancy& occ, const std::vector<float>& density,
  const RayGeometry& g, double step, int axis, const std::vector<int>& cuts, double opacity)
{
  const CubeLattice& L = occ.Lattice;
  std::vector<double> out(L.CubeDims[axis], 0.0);
  std::vector<int> pieceOf(L.CubeDims[axis], 0);
  for (std::size_t p = 0; p + 1 < cuts.size(); ++p)
  {
    for (int s = cuts[p]; s < cuts[p + 1]; ++s)
    {
      pieceOf[s] = static_cast<int>(p);
    }
  }
  double lo[3], hi[3];
  for (int a = 0; a < 3; ++a)
  {
    lo[a] = occ.Origin[a];
    hi[a] = occ.Origin[a] + L.SampleDims[a] - 1;
  }
  std::vector<double> transmittance(cuts.size());
  for (int p = 0; p < g.Width * g.Height; ++p)
  {
    const double o[3] = { g.Origins[3 * p], g.Origins[3 * p + 1], g.Origins[3 * p + 2] };
    const double d[3] = { g.Directions[3 * p], g.Directions[3 * p + 1], g.Directions[3 * p + 2] };
    double t0 = 0, t1 = 1e300;
    if (!ClipToBox(o, d, lo, hi, t0, t1))
    {
      continue;
    }
    std::fill(transmittance.begin(), transmittance.end(), 1.0);
    for (double k = std::ceil(t0 / step); k * step <= t1; k += 1)
    {
      int c[3];
      for (int a = 0; a < 3; ++a)
      {
        const double x = o[a] + k * step * d[a] - occ.Origin[a];
        c[a] =
          std::min(std::max(static_cast<int>(std::floor(x / L.CubeSize[a])), 0), L.CubeDims[a] - 1);
      }
      const std::int64_t cube = L.CubeIndex(c[0], c[1], c[2]);
      double& t = transmittance[pieceOf[c[axis]]];
      if (occ.NonEmpty[cube] && t > 1 - opacity)
      {
        out[c[axis]] += 1;
        t *= std::exp(-density[cube] * step);
      }
    }
  }
  return out;
}

// The terminated estimate against CountTerminatedSamples on seeded random occupancies and
// opacities (thin and opaque media, shells), views from outside along, across and oblique to
// the slab axis: the pieces' costs for random partitions, and the partition it chooses; the
// estimate without termination (EstimateSlabSamples) is measured alike, and must be worse.
// `edgeOn`: slabs one sample thin, seen edge-on (the view across the slab axis, tilted by at
// most 0.02) at 256 x 256 rays, 8 x 8 per coarse pixel: there a coarse pixel's rays cross
// different slabs, each starting transparent, which the coverage keeps apart.
void TestTermination(bool edgeOn)
{
  std::mt19937 rng(edgeOn ? 20261218 : 20261217);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double worstPiece = 0, worstPieceView = 0, sumPiece = 0, sumPieceView = 0;
  double worstImbalance = 0, sumImbalance = 0, sumImbalanceView = 0;
  const int cases = 16;
  for (int t = 0; t < cases; ++t)
  {
    int cubeDims[3] = { 10 + static_cast<int>(rng() % 6), 8 + static_cast<int>(rng() % 6),
      14 + static_cast<int>(rng() % 8) };
    const int axis = static_cast<int>(rng() % 3);
    int cubeSize[3] = { 3, 3, 3 };
    if (edgeOn)
    {
      cubeDims[axis] = 24 + static_cast<int>(rng() % 17);
      cubeSize[axis] = 1;
    }
    Occupancy occ = RandomOccupancy(rng, cubeDims, cubeSize);
    // Per cube: thin (0.002 .. 0.05 per unit) or opaque (0.5 .. 5): opaque on one side of a
    // seeded plane (a wall some rays meet first and others last) and in a seeded share of the
    // other cubes, all scaled so that some scenes let many rays through.
    const double opaqueShare = 0.3 * u(rng), scale = std::exp(std::log(0.3) * u(rng));
    const double normal[3] = { u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5 };
    const double offset = (u(rng) - 0.5) * 4;
    std::vector<float> density(occ.NonEmpty.size(), 0.0f);
    for (int k = 0; k < cubeDims[2]; ++k)
    {
      for (int j = 0; j < cubeDims[1]; ++j)
      {
        for (int i = 0; i < cubeDims[0]; ++i)
        {
          const std::int64_t c = occ.Lattice.CubeIndex(i, j, k);
          const double side = normal[0] * (i - 0.5 * cubeDims[0]) +
            normal[1] * (j - 0.5 * cubeDims[1]) + normal[2] * (k - 0.5 * cubeDims[2]);
          const bool opaque = side > offset || u(rng) < opaqueShare;
          density[c] = occ.NonEmpty[c]
            ? static_cast<float>(
                scale * (opaque ? 0.5 * std::pow(10.0, u(rng)) : 0.002 * std::pow(25.0, u(rng))))
            : 0.0f;
        }
      }
    }
    double centre[3];
    for (int a = 0; a < 3; ++a)
    {
      centre[a] = 0.5 * cubeDims[a] * cubeSize[a];
    }
    const int view = edgeOn ? 2 : t % 3;
    const double angle = 0.7 + 0.4 * t;
    double dir[3] = { std::cos(angle), 0.4, std::sin(angle) };
    if (edgeOn)
    {
      dir[axis] = 0.02 * (2 * u(rng) - 1);
      dir[(axis + 1) % 3] = std::cos(angle);
      dir[(axis + 2) % 3] = std::sin(angle);
    }
    else if (view > 0)
    {
      dir[0] = dir[1] = dir[2] = 0;
      dir[view == 1 ? axis : (axis + 1) % 3] = t % 2 ? 1 : -1;
      dir[(axis + 2) % 3] = 0.05;
    }
    double eye[3];
    for (int a = 0; a < 3; ++a)
    {
      eye[a] = centre[a] + 90.0 * dir[a];
    }
    const RayGeometry g = parctest::MakeGeometry(t % 4 != 1, eye, centre, edgeOn ? 256 : 128);
    const double step = 0.5, opacity = 0.999;
    const int slabs = cubeDims[axis];
    ViewCostOptions options;
    options.SampleDistance = step;
    options.Axis = axis;
    options.NumberOfSlabs = slabs;
    vtkSMPTools::SetBackend("Sequential");
    const SlabImages images = EstimateSlabImages(occ, density, g, options, 32, true, opacity);
    // Slabs in threads: the same images, bit for bit.
    vtkSMPTools::SetBackend("STDThread");
    for (int threads : { 2, 5 })
    {
      vtkSMPTools::Initialize(threads);
      const SlabImages threaded = EstimateSlabImages(occ, density, g, options, 32, true, opacity);
      PARC_CHECK(threaded.Data == images.Data && threaded.Direction == images.Direction,
        "case %d: slab images with %d threads differ from one thread's", t, threads);
    }
    const std::vector<double> plain = EstimateSlabSamples(occ, g, options);
    const int pieces = 4;
    // Random partitions: the largest piece error, relative to the largest true piece.
    for (int r = 0; r < 2; ++r)
    {
      std::vector<int> cuts(pieces + 1, 0);
      for (int p = 1; p < pieces; ++p)
      {
        cuts[p] = static_cast<int>(rng() % (slabs + 1));
      }
      cuts[pieces] = slabs;
      std::sort(cuts.begin(), cuts.end());
      const std::vector<double> truth =
        PieceCostsOf(CountTerminatedSamples(occ, density, g, step, axis, cuts, opacity), cuts);
      const std::vector<double> estimate = PieceCostsOf(TerminatedSlabCosts(images, cuts), cuts);
      const std::vector<double> view0 = PieceCostsOf(plain, cuts);
      const double most = *std::max_element(truth.begin(), truth.end());
      double e = 0, ev = 0;
      for (int p = 0; p < pieces; ++p)
      {
        e = std::max(e, std::fabs(estimate[p] - truth[p]) / most);
        ev = std::max(ev, std::fabs(view0[p] - truth[p]) / most);
      }
      worstPiece = std::max(worstPiece, e);
      worstPieceView = std::max(worstPieceView, ev);
      sumPiece += e;
      sumPieceView += ev;
      PARC_CHECK(e < 0.15, "case %d (view %d, axis %d): a piece off by %.3f of the largest", t,
        view, axis, e);
    }
    // The partitions each estimate chooses, judged by the true terminated samples.
    const std::vector<int> naive =
      PartitionSlabs(std::vector<double>(slabs, 0.0), pieces, PartitionMethod::Naive).Cuts;
    const SlabPartition chosen = PartitionTerminated(images, naive, PartitionMethod::MinMax);
    // Its costs are its own, and no worse than where it started; the plan moves only for a
    // gain past the threshold, measured on the costs each partition gives itself.
    const std::vector<double> ownCosts =
      PieceCostsOf(TerminatedSlabCosts(images, chosen.Cuts), chosen.Cuts);
    const std::vector<double> naiveCosts = PieceCostsOf(TerminatedSlabCosts(images, naive), naive);
    PARC_CHECK(ownCosts == chosen.PieceCosts &&
        chosen.GetMaximumCost() <= *std::max_element(naiveCosts.begin(), naiveCosts.end()),
      "case %d: the terminated partition's costs are not its own or worse than the start's", t);
    const RebalancePlan plan =
      PlanTerminatedRebalance(images, naive, PartitionMethod::MinMax, 0.05, 0, 0, 4);
    PARC_CHECK(plan.CurrentMax == *std::max_element(naiveCosts.begin(), naiveCosts.end()) &&
        plan.NewMax == chosen.GetMaximumCost() &&
        plan.Rebalance == (plan.NewSlabs > 0 && plan.NewMax < 0.95 * plan.CurrentMax),
      "case %d: plan %d for %g -> %g", t, plan.Rebalance, plan.CurrentMax, plan.NewMax);
    PARC_CHECK(plan.SlabCosts == TerminatedSlabCosts(images, plan.Rebalance ? plan.Cuts : naive),
      "case %d: the plan's slab costs are not those of the partition it leaves in use", t);
    // The walk split over ranks: every stride-th pixel per share, the shares summed in order
    // (as the mapper's ranks do) give the whole walk, and the partition made from them is the
    // one made from the whole walk.
    const int stride = 1 + t % 7;
    auto shared = [&](const std::vector<int>& cuts)
    {
      std::vector<double> sum(slabs, 0.0);
      for (int r = 0; r < stride; ++r)
      {
        const std::vector<double> share = TerminatedSlabCosts(images, cuts, r, stride);
        for (int s = 0; s < slabs; ++s)
        {
          sum[s] += share[s];
        }
      }
      return sum;
    };
    const std::vector<double> whole = TerminatedSlabCosts(images, naive), split = shared(naive);
    double splitError = 0;
    for (int s = 0; s < slabs; ++s)
    {
      splitError = std::max(splitError, std::fabs(split[s] - whole[s]) / std::max(1.0, whole[s]));
    }
    const SlabPartition sharedChosen = PartitionTerminated(shared, naive, PartitionMethod::MinMax);
    PARC_CHECK(splitError < 1e-12 && sharedChosen.Cuts == chosen.Cuts,
      "case %d: %d pixel shares sum to the whole walk within %g, partition %s", t, stride,
      splitError, sharedChosen.Cuts == chosen.Cuts ? "the same" : "another");
    for (const std::array<int, 2>& share :
      { std::array<int, 2>{ 0, 0 }, std::array<int, 2>{ -1, 3 }, std::array<int, 2>{ 3, 3 } })
    {
      bool threw = false;
      try
      {
        TerminatedSlabCosts(images, naive, share[0], share[1]);
      }
      catch (const std::invalid_argument&)
      {
        threw = true;
      }
      PARC_CHECK(threw, "pixel share %d of %d accepted", share[0], share[1]);
    }
    // The ranks' exchange (as the mapper's): `stride` ranks own the slabs of a random
    // partition, each holding only its own slabs' values (the others stale: NaN here) and its
    // rays' directions; each packs every rank's pixel share, and each unpacks the messages
    // for its own share from every rank. Then each rank's walk of its share is the walk of the
    // whole images', bit for bit.
    std::vector<int> owned(stride + 1, 0);
    std::mt19937 cutsRng(7 * t + (edgeOn ? 1 : 0)); // not the case's: its later draws stay
    for (int r = 1; r < stride; ++r)
    {
      owned[r] = static_cast<int>(cutsRng() % (slabs + 1));
    }
    owned[stride] = slabs;
    std::sort(owned.begin(), owned.end());
    const std::size_t pixels = images.Direction.size();
    std::vector<SlabImages> held(stride, images);
    std::vector<std::vector<float>> sent(stride); // sent[r]: rank r's messages, to 0 .. stride - 1
    for (int r = 0; r < stride; ++r)
    {
      for (std::size_t q = 0; q < pixels; ++q)
      {
        for (int s = 0; s < slabs; ++s)
        {
          if (s < owned[r] || s >= owned[r + 1])
          {
            std::fill_n(held[r].Data.data() + (q * slabs + s) * SlabImages::Values,
              SlabImages::Values, std::numeric_limits<float>::quiet_NaN());
          }
        }
      }
      if (r == stride - 1 && stride > 1)
      {
        // The last rank's rays go the other way at some pixels (its rounding): every rank
        // takes the larger direction, whichever rank's message comes last.
        for (std::size_t q = 0; q < pixels; q += 3)
        {
          held[r].Direction[q] = -1;
        }
      }
      for (int to = 0; to < stride; ++to)
      {
        const std::size_t at = sent[r].size();
        sent[r].resize(at + PixelShareLength(pixels, owned[r + 1] - owned[r], to, stride));
        float* end = PackPixelShare(held[r], owned[r], owned[r + 1], to, stride, &sent[r][at]);
        PARC_CHECK(end == sent[r].data() + sent[r].size(),
          "case %d: rank %d's message to %d is not PixelShareLength long", t, r, to);
      }
    }
    for (int to = 0; to < stride; ++to)
    {
      for (std::size_t q = to; q < pixels; q += stride)
      {
        held[to].Direction[q] = -1;
      }
      for (int r = 0; r < stride; ++r)
      {
        const float* in = sent[r].data();
        for (int before = 0; before < to; ++before)
        {
          in += PixelShareLength(pixels, owned[r + 1] - owned[r], before, stride);
        }
        const float* end = UnpackPixelShare(in, owned[r], owned[r + 1], to, stride, held[to]);
        PARC_CHECK(end == in + PixelShareLength(pixels, owned[r + 1] - owned[r], to, stride),
          "case %d: rank %d read past its message from %d", t, to, r);
      }
      const std::vector<double> mine = TerminatedSlabCosts(held[to], naive, to, stride);
      PARC_CHECK(mine == TerminatedSlabCosts(images, naive, to, stride),
        "case %d: rank %d of %d walks other costs after the exchange", t, to, stride);
    }
    for (const std::array<int, 4>& bad :
      { std::array<int, 4>{ 0, 0, 0, 0 }, std::array<int, 4>{ 0, 0, 2, 2 },
        std::array<int, 4>{ 1, 0, 0, 1 }, std::array<int, 4>{ 0, slabs + 1, 0, 1 } })
    {
      bool threw = false;
      std::vector<float> out(PixelShareLength(pixels, slabs + 1, 0, 1));
      try
      {
        PackPixelShare(images, bad[0], bad[1], bad[2], bad[3], out.data());
      }
      catch (const std::invalid_argument&)
      {
        threw = true;
      }
      PARC_CHECK(
        threw, "slabs [%d, %d), pixel share %d of %d packed", bad[0], bad[1], bad[2], bad[3]);
    }
    const std::vector<int> fromView = PartitionSlabs(plain, pieces, PartitionMethod::MinMax).Cuts;
    auto imbalance = [&](const std::vector<int>& cuts)
    {
      const std::vector<double> truth =
        PieceCostsOf(CountTerminatedSamples(occ, density, g, step, axis, cuts, opacity), cuts);
      const double mean = Sum(truth) / pieces;
      return mean > 0 ? *std::max_element(truth.begin(), truth.end()) / mean : 1.0;
    };
    const double mine = imbalance(chosen.Cuts), theirs = imbalance(fromView);
    worstImbalance = std::max(worstImbalance, mine);
    sumImbalance += mine;
    sumImbalanceView += theirs;
    // Never worse than the partition without termination (a few slabs of 4 pieces: the
    // granularity alone leaves some scenes at 1.3 or more whatever the estimate).
    PARC_CHECK(mine < 1.02 * theirs,
      "case %d (view %d, axis %d): the terminated partition's "
      "samples max/mean %.3f, the view estimate's %.3f",
      t, view, axis, mine, theirs);
  }
  PARC_CHECK(sumPiece < 0.5 * sumPieceView,
    "termination does not improve the pieces' costs: mean error %.3f vs %.3f without",
    sumPiece / (2 * cases), sumPieceView / (2 * cases));
  // Edge-on, without the coverage (a coarse pixel's rays taken as one ray through all its
  // slabs) the mean was 0.053.
  PARC_CHECK(!edgeOn || sumPiece / (2 * cases) < 0.045,
    "thin slabs edge-on: the pieces' mean error %.3f of the largest", sumPiece / (2 * cases));
  PARC_CHECK(sumImbalance < sumImbalanceView - 0.02 * cases,
    "termination does not improve the partition: mean "
    "max/mean %.3f vs %.3f without",
    sumImbalance / cases, sumImbalanceView / cases);
  std::printf("termination%s: %d cases; largest piece error mean %.4f worst %.4f (without "
              "termination %.4f, %.4f); partition samples max/mean mean %.4f worst %.4f (from the "
              "estimate without termination: mean %.4f)\n",
    edgeOn ? " (thin slabs edge-on)" : "", cases, sumPiece / (2 * cases), worstPiece,
    sumPieceView / (2 * cases), worstPieceView, sumImbalance / cases, worstImbalance,
    sumImbalanceView / cases);
}

void TestOffScreenAndOffsets()
{
  std::mt19937 rng(7);
  const int cubeDims[3] = { 12, 12, 16 };
  Occupancy occ = RandomOccupancy(rng, cubeDims, 3);
  std::fill(occ.NonEmpty.begin(), occ.NonEmpty.end(), 1);
  // Orthographic (60 x 60 window) along x, centred low in z: slabs above z = 30 + 24 are off
  // screen; with 48 samples along z... move the centre so that the upper slabs are outside.
  const double centre[3] = { 18, 18, 0 };
  const double eye[3] = { 118, 18, 0 };
  const RayGeometry g = parctest::MakeGeometry(false, eye, centre, 96);
  ViewCostOptions options;
  options.SampleDistance = 0.5;
  options.Axis = 2;
  options.NumberOfSlabs = 16;
  const std::vector<double> estimate = EstimateSlabSamples(occ, g, options);
  const std::vector<double> truth = CountSamples(occ, g, 0.5, 2, 0, 16);
  int offScreen = 0;
  for (int s = 0; s < 16; ++s)
  {
    if (truth[s] == 0)
    {
      ++offScreen;
      PARC_CHECK(estimate[s] == 0, "slab %d is off screen but costs %g", s, estimate[s]);
    }
  }
  PARC_CHECK(offScreen >= 4, "expected slabs off screen, got %d", offScreen);

  // A rank's occupancy of slabs [5, 11) of 16, its lattice shifted by a ghost sample.
  Occupancy part;
  const int samples[3] = { 37, 37, 6 * 3 + 1 }, size[3] = { 3, 3, 3 };
  part.Lattice = CubeLattice::FromCubeSize(samples, size);
  part.Origin = { { 0, 0, 1 } };
  part.NonEmpty.assign(static_cast<std::size_t>(part.Lattice.GetNumberOfCubes()), 1);
  options.FirstSlab = 5;
  const double c2[3] = { 18, 18, 10 }, e2[3] = { 80, 60, 40 };
  const RayGeometry g2 = parctest::MakeGeometry(true, e2, c2, 64);
  const std::vector<double> mine = EstimateSlabSamples(part, g2, options);
  const std::vector<double> own = CountSamples(part, g2, 0.5, 2, 5, 16);
  for (int s = 0; s < 16; ++s)
  {
    PARC_CHECK((s >= 5 && s < 11) == (mine[s] > 0), "slab %d: estimate %g", s, mine[s]);
    PARC_CHECK((s >= 5 && s < 11) || own[s] == 0, "slab %d counted outside the piece", s);
  }
  PARC_CHECK(std::fabs(Sum(mine) - Sum(own)) < 0.03 * Sum(own), "offset piece: %g vs %g", Sum(mine),
    Sum(own));

  // Bad input.
  bool threw = false;
  try
  {
    options.FirstSlab = 12; // 6 slabs from 12 do not fit in 16
    EstimateSlabSamples(part, g2, options);
  }
  catch (const std::invalid_argument&)
  {
    threw = true;
  }
  PARC_CHECK(threw, "slabs outside the lattice accepted");
  threw = false;
  try
  {
    options.FirstSlab = 5;
    options.SampleDistance = 0;
    EstimateSlabSamples(part, g2, options);
  }
  catch (const std::invalid_argument&)
  {
    threw = true;
  }
  PARC_CHECK(threw, "sample distance 0 accepted");
}

void TestScaleToMeasured()
{
  const std::vector<double> estimate = { 0, 2, 6, 0, 9 };
  const std::vector<double> scaled = ScaleToMeasured(estimate, 1, 3, 100);
  PARC_CHECK(scaled[0] == 0 && scaled[3] == 0 && scaled[4] == 0, "outside the piece");
  PARC_CHECK(std::fabs(scaled[1] - 25) < 1e-12 && std::fabs(scaled[2] - 75) < 1e-12, "scaled %g %g",
    scaled[1], scaled[2]);
  const std::vector<double> spread = ScaleToMeasured({ 0, 0, 0 }, 0, 3, 30);
  PARC_CHECK(spread[0] == 10 && spread[1] == 10 && spread[2] == 10, "spread evenly");
  const std::vector<double> none = ScaleToMeasured(estimate, 2, 2, 30);
  PARC_CHECK(Sum(none) == 0, "an empty piece");
}
// Hysteresis: move only for a real gain that pays for the slabs read.
void TestPlanRebalance()
{
  const std::vector<double> flat(16, 10.0);
  const std::vector<int> even = { 0, 4, 8, 12, 16 };
  PARC_CHECK(!PlanRebalance(flat, even, PartitionMethod::MinMax, 0.05, 0, 0, 4).Rebalance,
    "balanced costs moved");
  std::vector<double> skew(flat);
  for (int s = 0; s < 4; ++s)
  {
    skew[s] = 40; // piece 0 costs 160 of 280
  }
  const RebalancePlan cheap = PlanRebalance(skew, even, PartitionMethod::MinMax, 0.05, 0.1, 1, 4);
  PARC_CHECK(cheap.Rebalance && cheap.NewMax < cheap.CurrentMax && cheap.MostNewSlabs > 0,
    "a large gain, cheap to move: rebalance %d, max %g -> %g", cheap.Rebalance, cheap.CurrentMax,
    cheap.NewMax);
  const RebalancePlan dear = PlanRebalance(skew, even, PartitionMethod::MinMax, 0.05, 0.1, 1e3, 4);
  PARC_CHECK(!dear.Rebalance, "a move that costs more than it saves was taken");
  const RebalancePlan high = PlanRebalance(skew, even, PartitionMethod::MinMax, 0.9, 0, 0, 4);
  PARC_CHECK(!high.Rebalance, "a gain under the threshold was taken");
  PARC_CHECK((NewSlabsPerPiece({ 0, 4, 8 }, { 0, 6, 8 }) == std::vector<int>{ 2, 0 }),
    "new slabs per piece");

  std::mt19937 rng(99);
  for (int t = 0; t < 200; ++t)
  {
    const int n = 1 + static_cast<int>(rng() % 40), pieces = 1 + static_cast<int>(rng() % 6);
    std::vector<double> costs(n);
    for (auto& c : costs)
    {
      c = static_cast<double>(rng() % 20);
    }
    std::vector<int> cuts(pieces + 1, 0);
    for (int p = 1; p < pieces; ++p)
    {
      cuts[p] = static_cast<int>(rng() % (n + 1));
    }
    cuts[pieces] = n;
    std::sort(cuts.begin(), cuts.end());
    const double threshold = 0.02 * (rng() % 10);
    const RebalancePlan plan =
      PlanRebalance(costs, cuts, PartitionMethod::MinMax, threshold, 0, 0, 1);
    PARC_CHECK(!plan.Rebalance || plan.NewMax < plan.CurrentMax * (1 - threshold) + 1e-12,
      "case %d moved for %g -> %g (threshold %g)", t, plan.CurrentMax, plan.NewMax, threshold);
    PARC_CHECK(plan.Rebalance || plan.Cuts == cuts ||
        plan.NewMax >= plan.CurrentMax * (1 - threshold) - 1e-12,
      "case %d stayed despite %g -> %g", t, plan.CurrentMax, plan.NewMax);
  }
}
} // anonymous namespace

int TestPARCViewCost(int, char*[])
{
  TestAgainstCounts();
  TestTermination(false);
  TestTermination(true);
  TestOffScreenAndOffsets();
  TestScaleToMeasured();
  TestPlanRebalance();
  std::printf("%d failures\n", parctest::Failures());
  return parctest::Failures() == 0 ? 0 : 1;
}
