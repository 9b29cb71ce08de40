// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
// The slab partitions against brute-force enumeration of every cut vector (n <= 14, P <= 6),
// including their documented tie rules, plus the edge cases and bad input.
#include "PARCTestCheck.h"
#include "vtkPARCSlabPartition.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace
{
using vtkparc::PartitionMethod;
using vtkparc::PartitionSlabs;

// Every non-decreasing cut vector 0 = c0 <= c1 <= ... <= c(P-1) <= cP = n.
void ForEachCuts(int n, int pieces, const std::function<void(const std::vector<int>&)>& visit)
{
  std::vector<int> cuts(pieces + 1, 0);
  cuts[pieces] = n;
  std::function<void(int)> rec = [&](int k)
  {
    if (k == pieces)
    {
      visit(cuts);
      return;
    }
    for (int c = cuts[k - 1]; c <= n; ++c)
    {
      cuts[k] = c;
      rec(k + 1);
    }
  };
  if (pieces == 1)
  {
    visit(cuts);
  }
  else
  {
    rec(1);
  }
}

// The objective exactly as the documentation defines it: piece costs from prefix sums,
// summed left to right.
double MaxCost(const std::vector<double>& S, const std::vector<int>& cuts)
{
  double m = 0;
  for (std::size_t p = 0; p + 1 < cuts.size(); ++p)
  {
    m = std::max(m, S[cuts[p + 1]] - S[cuts[p]]);
  }
  return m;
}

double SquaredDeviation(const std::vector<double>& S, const std::vector<int>& cuts)
{
  const int pieces = static_cast<int>(cuts.size()) - 1;
  const double mean = S.back() / pieces;
  double s = 0;
  for (int p = 0; p < pieces; ++p)
  {
    const double d = (S[cuts[p + 1]] - S[cuts[p]]) - mean;
    s += d * d;
  }
  return s;
}

std::vector<double> Prefix(const std::vector<double>& c)
{
  std::vector<double> S(c.size() + 1, 0);
  for (std::size_t i = 0; i < c.size(); ++i)
  {
    S[i + 1] = S[i] + c[i];
  }
  return S;
}

// MinMax tie rule, stated independently: among optimal cut vectors, minimise
// (|S[c1] - T/P|, c1, |S[c2] - 2T/P|, c2, ...) lexicographically.
bool MinMaxTieLess(
  const std::vector<double>& S, int pieces, const std::vector<int>& a, const std::vector<int>& b)
{
  const double total = S.back();
  for (int k = 1; k < pieces; ++k)
  {
    const double target = total * (static_cast<double>(k) / pieces);
    const double da = std::fabs(S[a[k]] - target), db = std::fabs(S[b[k]] - target);
    if (da != db)
    {
      return da < db;
    }
    if (a[k] != b[k])
    {
      return a[k] < b[k];
    }
  }
  return false;
}

// MinSquaredDeviation tie rule: compare cut vectors from the last cut backwards.
bool ReverseLexLess(const std::vector<int>& a, const std::vector<int>& b)
{
  for (int k = static_cast<int>(a.size()) - 2; k >= 1; --k)
  {
    if (a[k] != b[k])
    {
      return a[k] < b[k];
    }
  }
  return false;
}

void CheckAgainstBruteForce(
  const std::vector<double>& costs, int pieces, bool exactTies, int& differing)
{
  const int n = static_cast<int>(costs.size());
  const std::vector<double> S = Prefix(costs);
  double bestMax = INFINITY, bestSq = INFINITY;
  ForEachCuts(n, pieces,
    [&](const std::vector<int>& cuts)
    {
      bestMax = std::min(bestMax, MaxCost(S, cuts));
      bestSq = std::min(bestSq, SquaredDeviation(S, cuts));
    });
  std::vector<int> tieMax, tieSq;
  ForEachCuts(n, pieces,
    [&](const std::vector<int>& cuts)
    {
      if (MaxCost(S, cuts) == bestMax && (tieMax.empty() || MinMaxTieLess(S, pieces, cuts, tieMax)))
      {
        tieMax = cuts;
      }
      if (SquaredDeviation(S, cuts) == bestSq && (tieSq.empty() || ReverseLexLess(cuts, tieSq)))
      {
        tieSq = cuts;
      }
    });

  if (S.back() == 0)
  {
    // Nothing to balance: documented to return the naive split.
    tieMax = tieSq = PartitionSlabs(costs, pieces, PartitionMethod::Naive).Cuts;
  }
  const auto mm = PartitionSlabs(costs, pieces, PartitionMethod::MinMax);
  const auto sq = PartitionSlabs(costs, pieces, PartitionMethod::MinSquaredDeviation);
  PARC_CHECK(mm.Cuts.size() == static_cast<std::size_t>(pieces + 1) && mm.Cuts.front() == 0 &&
      mm.Cuts.back() == n,
    "n=%d P=%d", n, pieces);
  PARC_CHECK(
    std::is_sorted(mm.Cuts.begin(), mm.Cuts.end()), "MinMax cuts not sorted n=%d P=%d", n, pieces);
  PARC_CHECK(
    std::is_sorted(sq.Cuts.begin(), sq.Cuts.end()), "MinSq cuts not sorted n=%d P=%d", n, pieces);
  PARC_CHECK(MaxCost(S, mm.Cuts) == bestMax, "MinMax max %.17g, brute force %.17g (n=%d P=%d)",
    MaxCost(S, mm.Cuts), bestMax, n, pieces);
  PARC_CHECK(
    mm.GetMaximumCost() == bestMax, "reported max %.17g vs %.17g", mm.GetMaximumCost(), bestMax);
  const double sqValue = SquaredDeviation(S, sq.Cuts);
  PARC_CHECK(std::fabs(sqValue - bestSq) <= 1e-9 * std::max(1.0, bestSq),
    "MinSq value %.17g, brute force %.17g (n=%d P=%d)", sqValue, bestSq, n, pieces);
  if (exactTies)
  {
    auto show = [](const std::vector<int>& v)
    {
      std::string s;
      for (int x : v)
      {
        s += std::to_string(x) + " ";
      }
      return s;
    };
    std::string list;
    for (double c : costs)
    {
      list += std::to_string(c) + " ";
    }
    PARC_CHECK(mm.Cuts == tieMax, "MinMax tie rule: cuts %s, brute force %s (costs %s P=%d)",
      show(mm.Cuts).c_str(), show(tieMax).c_str(), list.c_str(), pieces);
    PARC_CHECK(sq.Cuts == tieSq, "MinSq tie rule: cuts %s, brute force %s (costs %s P=%d)",
      show(sq.Cuts).c_str(), show(tieSq).c_str(), list.c_str(), pieces);
  }
  // Lists where the objectives disagree: each method must be strictly better at its own.
  if (SquaredDeviation(S, mm.Cuts) > bestSq * (1 + 1e-9) + 1e-12 && MaxCost(S, sq.Cuts) > bestMax)
  {
    ++differing;
  }
}

void TestBruteForce()
{
  std::mt19937 rng(20261213);
  int differing = 0, cases = 0;
  for (int n = 1; n <= 14; ++n)
  {
    for (int pieces = 1; pieces <= 6; ++pieces)
    {
      const int trials = n <= 10 ? 12 : 4;
      for (int t = 0; t < trials; ++t)
      {
        // Integer costs with zeros (empty slabs are common at a volume's border); the last
        // cost is adjusted so P divides the total, which makes every objective value exact
        // in double and the tie rules checkable bit for bit.
        std::vector<double> costs(n);
        std::uniform_int_distribution<int> d(0, t % 3 == 0 ? 3 : 40);
        for (auto& c : costs)
        {
          c = d(rng);
        }
        double total = 0;
        for (double c : costs)
        {
          total += c;
        }
        costs.back() += std::fmod(pieces - std::fmod(total, pieces), pieces);
        CheckAgainstBruteForce(costs, pieces, true, differing);

        // Real-valued costs: optimal values only (ties are not exact in floating point).
        std::uniform_real_distribution<double> r(0.0, 10.0);
        for (auto& c : costs)
        {
          c = r(rng);
        }
        CheckAgainstBruteForce(costs, pieces, false, differing);
        cases += 2;
        if (parctest::Failures())
        {
          return;
        }
      }
    }
  }
  std::printf(
    "brute force: %d cases, %d where MinMax and MinSquaredDeviation differ\n", cases, differing);
  PARC_CHECK(differing > 10, "expected lists where the objectives give different answers, got %d",
    differing);

  // A hand-made one: MinMax = 7 ({3,4}{5}{2,5}) forces a piece of 7; MinSq prefers 6,5,7 or so.
  const std::vector<double> costs = { 3, 4, 5, 2, 5 };
  const auto mm = PartitionSlabs(costs, 3, PartitionMethod::MinMax);
  const auto sq = PartitionSlabs(costs, 3, PartitionMethod::MinSquaredDeviation);
  PARC_CHECK(mm.GetMaximumCost() == 7, "max %g", mm.GetMaximumCost());
  PARC_CHECK(sq.GetSquaredDeviation() <= mm.GetSquaredDeviation(), "%g vs %g",
    sq.GetSquaredDeviation(), mm.GetSquaredDeviation());
}

// The pruned MinSquaredDeviation DP against the dense one on lists too long to enumerate:
// integer costs (exact in double) must give the same cuts, real costs the same optimum.
void TestPrunedAgainstDense()
{
  std::mt19937 rng(20261216);
  int cases = 0;
  for (int t = 0; t < 160; ++t)
  {
    const int n = 1 + static_cast<int>(rng() % 300);
    const int pieces = 1 + static_cast<int>(rng() % (t % 4 == 0 ? 2 * n : std::min(n, 96)));
    std::vector<double> costs(n);
    const int shape = t % 5;
    for (int i = 0; i < n; ++i)
    {
      const double x = (i + 0.5) / n;
      switch (shape)
      {
        case 0: // uniform random, many zeros
          costs[i] = static_cast<double>(rng() % 4) == 0 ? 0 : static_cast<double>(rng() % 50);
          break;
        case 1: // two lobes with empty borders, like a volume's slab profile
          costs[i] = std::floor(500 *
            (std::exp(-std::pow((x - 0.35) / 0.08, 2)) + std::exp(-std::pow((x - 0.7) / 0.1, 2))));
          break;
        case 2: // rare spikes on a flat floor: the optimum is far from the ideal shares
          costs[i] = (rng() % 17 == 0) ? 1000 + static_cast<double>(rng() % 1000) : rng() % 3;
          break;
        case 3: // a constant run: many exact ties
          costs[i] = 7;
          break;
        default: // one heavy block
          costs[i] = (x > 0.4 && x < 0.5) ? 300 : static_cast<double>(rng() % 5);
          break;
      }
    }
    // P divides the total: every value exact in double, so ties are real ties.
    double total = 0;
    for (double c : costs)
    {
      total += c;
    }
    costs.back() += std::fmod(pieces - std::fmod(total, pieces), pieces);
    const auto fast = PartitionSlabs(costs, pieces, PartitionMethod::MinSquaredDeviation);
    const auto dense = vtkparc::DenseMinSquaredDeviationCuts(costs, pieces);
    PARC_CHECK(
      fast.Cuts == dense, "pruned and dense cuts differ (shape %d n=%d P=%d)", shape, n, pieces);
    std::vector<double> real(costs);
    std::uniform_real_distribution<double> jitter(0.0, 1.0);
    for (auto& c : real)
    {
      c = c * jitter(rng) + jitter(rng);
    }
    const std::vector<double> S = Prefix(real);
    const double a =
      SquaredDeviation(S, PartitionSlabs(real, pieces, PartitionMethod::MinSquaredDeviation).Cuts);
    const double b = SquaredDeviation(S, vtkparc::DenseMinSquaredDeviationCuts(real, pieces));
    PARC_CHECK(std::fabs(a - b) <= 1e-9 * std::max(1.0, b),
      "pruned optimum %.17g, dense %.17g (shape %d n=%d P=%d)", a, b, shape, n, pieces);
    cases += 2;
    if (parctest::Failures())
    {
      return;
    }
  }
  std::printf("pruned against dense: %d cases\n", cases);
}

void TestNaiveAndEdges()
{
  const std::vector<double> ten(10, 1.0);
  auto naive = PartitionSlabs(ten, 4, PartitionMethod::Naive);
  PARC_CHECK((naive.Cuts == std::vector<int>{ 0, 2, 5, 7, 10 }), "naive cuts");
  PARC_CHECK(naive.GetMaximumCost() == 3 && std::fabs(naive.GetImbalance() - 3 / 2.5) < 1e-12,
    "naive costs");

  // More pieces than slabs: valid, some pieces empty, max is the largest slab.
  const std::vector<double> three = { 5, 1, 2 };
  for (auto m :
    { PartitionMethod::Naive, PartitionMethod::MinMax, PartitionMethod::MinSquaredDeviation })
  {
    const auto p = PartitionSlabs(three, 7, m);
    PARC_CHECK(p.GetNumberOfPieces() == 7 && p.Cuts.back() == 3 && p.GetTotalCost() == 8,
      "P > n method %d", static_cast<int>(m));
    if (m != PartitionMethod::Naive)
    {
      PARC_CHECK(p.GetMaximumCost() == 5, "P > n max %g", p.GetMaximumCost());
    }
  }
  // All zero: every partition is optimal; the naive one is returned, imbalance 1.
  const auto zeros = PartitionSlabs(std::vector<double>(6, 0.0), 3, PartitionMethod::MinMax);
  PARC_CHECK(
    (zeros.Cuts == std::vector<int>{ 0, 2, 4, 6 }) && zeros.GetImbalance() == 1.0, "all zero");
  // One slab.
  const auto one = PartitionSlabs({ 4.0 }, 3, PartitionMethod::MinSquaredDeviation);
  PARC_CHECK(one.GetMaximumCost() == 4 && one.Cuts.back() == 1, "one slab");
  // No slabs.
  const auto none = PartitionSlabs({}, 2, PartitionMethod::MinMax);
  PARC_CHECK(none.GetNumberOfPieces() == 2 && none.GetMaximumCost() == 0, "no slabs");
  // A spike: MinMax isolates it.
  const auto spike = PartitionSlabs({ 1, 1, 1, 100, 1, 1, 1 }, 3, PartitionMethod::MinMax);
  PARC_CHECK(spike.GetMaximumCost() == 100, "spike %g", spike.GetMaximumCost());

  // Bad input throws, naming the problem.
  auto throws = [](const std::vector<double>& c, int pieces)
  {
    try
    {
      PartitionSlabs(c, pieces, PartitionMethod::MinMax);
    }
    catch (const std::invalid_argument&)
    {
      return true;
    }
    return false;
  };
  PARC_CHECK(throws({ 1, 2 }, 0), "P = 0 accepted");
  PARC_CHECK(throws({ 1, -2 }, 2), "negative cost accepted");
  PARC_CHECK(throws({ 1, NAN }, 2), "NaN cost accepted");
  PARC_CHECK(throws({ 1, INFINITY }, 2), "infinite cost accepted");
}
} // anonymous namespace

int TestPARCSlabPartition(int, char*[])
{
  TestBruteForce();
  TestPrunedAgainstDense();
  TestNaiveAndEdges();
  std::printf("%d failures\n", parctest::Failures());
  return parctest::Failures() == 0 ? 0 : 1;
}
