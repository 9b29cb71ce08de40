// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
#include "vtkPARCSlabPartition.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace vtkparc
{
namespace
{
constexpr double Inf = std::numeric_limits<double>::infinity();

std::vector<double> PrefixSums(const std::vector<double>& costs)
{
  std::vector<double> s(costs.size() + 1, 0.0);
  for (std::size_t i = 0; i < costs.size(); ++i)
  {
    s[i + 1] = s[i] + costs[i];
  }
  return s;
}

// Largest j in [a, n] with S[j] - S[a] <= bound. S[j] - S[a] is non-decreasing in j (rounding
// is monotone), so a binary search on that very expression is exact.
int LastWithin(const std::vector<double>& S, int a, double bound)
{
  int lo = a, hi = static_cast<int>(S.size()) - 1;
  while (lo < hi)
  {
    const int mid = lo + (hi - lo + 1) / 2;
    if (S[mid] - S[a] <= bound)
    {
      lo = mid;
    }
    else
    {
      hi = mid - 1;
    }
  }
  return lo;
}

// Smallest i in [0, b] with S[b] - S[i] <= bound (non-increasing in i).
int FirstWithin(const std::vector<double>& S, int b, double bound)
{
  int lo = 0, hi = b;
  while (lo < hi)
  {
    const int mid = lo + (hi - lo) / 2;
    if (S[b] - S[mid] <= bound)
    {
      hi = mid;
    }
    else
    {
      lo = mid + 1;
    }
  }
  return lo;
}

struct Probe
{
  bool Feasible;
  double Achieved; // largest piece cost of the greedy packing
  double Next;     // smallest bound at which the greedy packing changes
};

// Greedy packing with pieces of cost <= bound: each piece takes as many slabs as fit.
Probe GreedyProbe(const std::vector<double>& S, int pieces, double bound)
{
  const int n = static_cast<int>(S.size()) - 1;
  Probe r{ false, 0.0, Inf };
  int start = 0;
  for (int p = 0; p < pieces && start < n; ++p)
  {
    const int end = LastWithin(S, start, bound);
    r.Achieved = std::max(r.Achieved, S[end] - S[start]);
    if (end < n)
    {
      r.Next = std::min(r.Next, S[end + 1] - S[start]);
    }
    start = end;
  }
  r.Feasible = start >= n;
  return r;
}

std::vector<int> NaiveCuts(int n, int pieces)
{
  std::vector<int> cuts(pieces + 1);
  for (int p = 0; p <= pieces; ++p)
  {
    cuts[p] = static_cast<int>(static_cast<long long>(p) * n / pieces);
  }
  return cuts;
}

std::vector<int> MinMaxCuts(const std::vector<double>& S, int pieces)
{
  const int n = static_cast<int>(S.size()) - 1;
  // Invariant: every bound below `lo` is infeasible; `hi` is the largest cost of a real
  // partition. A single slab's cost bounds the optimum from below.
  double lo = 0.0;
  for (int i = 0; i < n; ++i)
  {
    lo = std::max(lo, S[i + 1] - S[i]);
  }
  double hi = S[n] - S[0];
  while (lo < hi)
  {
    double mid = lo + 0.5 * (hi - lo);
    if (!(mid < hi))
    {
      mid = lo; // the interval is one ulp wide: probe its low end
    }
    const Probe r = GreedyProbe(S, pieces, mid);
    if (r.Feasible)
    {
      hi = r.Achieved;
    }
    else
    {
      // Every bound in [mid, Next) packs exactly like `mid`, so it is infeasible too.
      lo = r.Next;
    }
  }
  const double best = hi;

  // Earliest start of the suffix that `pieces - k` pieces of cost <= best can still cover
  // (packing greedily from the right is optimal for covering).
  std::vector<int> earliest(pieces + 1, n);
  for (int k = pieces - 1; k >= 0; --k)
  {
    earliest[k] = FirstWithin(S, earliest[k + 1], best);
  }
  const double total = S[n];
  std::vector<int> cuts(pieces + 1, 0);
  cuts[pieces] = n;
  for (int k = 1; k < pieces; ++k)
  {
    const int a = std::max(earliest[k], cuts[k - 1]);
    const int b = LastWithin(S, cuts[k - 1], best);
    // Closest prefix cost to the ideal share; S is sorted, so look at both sides of the
    // first position at or past the target and take the smallest index of the winning value.
    const double target = total * (static_cast<double>(k) / pieces);
    const int up =
      static_cast<int>(std::lower_bound(S.begin() + a, S.begin() + b + 1, target) - S.begin());
    int choice;
    if (up > b)
    {
      choice = b;
    }
    else if (up == a)
    {
      choice = a;
    }
    else
    {
      choice = (target - S[up - 1] <= S[up] - target) ? up - 1 : up;
    }
    // Smallest index in [a, b] holding the same prefix value (zero-cost slabs tie).
    choice = static_cast<int>(
      std::lower_bound(S.begin() + a, S.begin() + choice + 1, S[choice]) - S.begin());
    cuts[k] = choice;
  }
  return cuts;
}

std::vector<int> MinSquaredDeviationCuts(const std::vector<double>& S, int pieces)
{
  const int n = static_cast<int>(S.size()) - 1;
  const double mean = S[n] / pieces;
  auto cost = [&](int i, int j)
  {
    const double d = (S[j] - S[i]) - mean;
    return d * d;
  };
  // opt[p][j]: smallest optimal start of the last of p + 1 pieces covering [0, j).
  std::vector<int> opt(static_cast<std::size_t>(pieces) * (n + 1), 0);
  std::vector<double> prev(n + 1), cur(n + 1);
  for (int j = 0; j <= n; ++j)
  {
    prev[j] = cost(0, j);
  }
  for (int p = 1; p < pieces; ++p)
  {
    int* optPrev = &opt[static_cast<std::size_t>(p - 1) * (n + 1)];
    int* optCur = &opt[static_cast<std::size_t>(p) * (n + 1)];
    for (int j = n; j >= 0; --j)
    {
      // Knuth: opt[p-1][j] <= opt[p][j] <= opt[p][j+1].
      const int lo = optPrev[j];
      const int hi = std::max(lo, j == n ? n : std::min(optCur[j + 1], j));
      double best = Inf;
      int arg = lo;
      for (int i = lo; i <= hi; ++i)
      {
        const double v = prev[i] + cost(i, j);
        if (v < best)
        {
          best = v;
          arg = i;
        }
      }
      cur[j] = best;
      optCur[j] = arg;
    }
    std::swap(prev, cur);
  }
  std::vector<int> cuts(pieces + 1, 0);
  cuts[pieces] = n;
  for (int p = pieces - 1; p >= 1; --p)
  {
    cuts[p] = opt[static_cast<std::size_t>(p) * (n + 1) + cuts[p + 1]];
  }
  return cuts;
}
} // anonymous namespace

//------------------------------------------------------------------------------
double SlabPartition::GetMaximumCost() const
{
  double m = 0.0;
  for (double c : this->PieceCosts)
  {
    m = std::max(m, c);
  }
  return m;
}

double SlabPartition::GetTotalCost() const
{
  double t = 0.0;
  for (double c : this->PieceCosts)
  {
    t += c;
  }
  return t;
}

double SlabPartition::GetImbalance() const
{
  const double total = this->GetTotalCost();
  if (this->PieceCosts.empty() || total <= 0.0)
  {
    return 1.0;
  }
  return this->GetMaximumCost() / (total / this->PieceCosts.size());
}

double SlabPartition::GetSquaredDeviation() const
{
  if (this->PieceCosts.empty())
  {
    return 0.0;
  }
  const double mean = this->GetTotalCost() / this->PieceCosts.size();
  double s = 0.0;
  for (double c : this->PieceCosts)
  {
    s += (c - mean) * (c - mean);
  }
  return s;
}

//------------------------------------------------------------------------------
std::vector<double> PieceCostsOf(const std::vector<double>& costs, const std::vector<int>& cuts)
{
  const std::vector<double> S = PrefixSums(costs);
  std::vector<double> pieceCosts;
  for (std::size_t p = 0; p + 1 < cuts.size(); ++p)
  {
    pieceCosts.push_back(S[cuts[p + 1]] - S[cuts[p]]);
  }
  return pieceCosts;
}

//------------------------------------------------------------------------------
SlabPartition PartitionSlabs(const std::vector<double>& costs, int pieces, PartitionMethod method)
{
  if (pieces < 1)
  {
    throw std::invalid_argument(
      "vtkparc: the number of pieces is " + std::to_string(pieces) + "; it must be at least 1");
  }
  for (std::size_t i = 0; i < costs.size(); ++i)
  {
    if (!std::isfinite(costs[i]) || costs[i] < 0)
    {
      throw std::invalid_argument("vtkparc: slab " + std::to_string(i) + " has cost " +
        std::to_string(costs[i]) + "; costs must be finite and non-negative");
    }
  }
  const int n = static_cast<int>(costs.size());
  const std::vector<double> S = PrefixSums(costs);
  if (!std::isfinite(S[n]))
  {
    throw std::invalid_argument("vtkparc: the " + std::to_string(n) +
      " slab costs add up to more than the largest double (their total is not finite); "
      "scale them down");
  }
  SlabPartition result;
  if (method == PartitionMethod::Naive || n == 0 || S[n] == 0.0)
  {
    // With nothing to balance every partition is optimal: the naive one is the natural choice.
    result.Cuts = NaiveCuts(n, pieces);
  }
  else if (method == PartitionMethod::MinMax)
  {
    result.Cuts = MinMaxCuts(S, pieces);
  }
  else if (method == PartitionMethod::MinSquaredDeviation)
  {
    // Squared deviations of totals above 2^400 could overflow: scale the sums by a power of
    // two, which is exact and leaves the optimum (and its ties) unchanged.
    int exponent = 0;
    std::frexp(S[n], &exponent);
    std::vector<double> scaled = S;
    if (exponent > 400)
    {
      for (double& s : scaled)
      {
        s = std::ldexp(s, 400 - exponent);
      }
    }
    result.Cuts = MinSquaredDeviationCuts(scaled, pieces);
  }
  else
  {
    throw std::invalid_argument("vtkparc: unknown partition method");
  }
  for (int p = 0; p < pieces; ++p)
  {
    result.PieceCosts.push_back(S[result.Cuts[p + 1]] - S[result.Cuts[p]]);
  }
  return result;
}

} // namespace vtkparc
