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

// Largest i in [0, b] with S[b] - S[i] >= bound, or -1 (S[b] - S[i] is non-increasing in i).
int LastBefore(const std::vector<double>& S, int b, double bound)
{
  int lo = -1, hi = b;
  while (lo < hi)
  {
    const int mid = lo + (hi - lo + 1) / 2;
    if (S[b] - S[mid] >= bound)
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

std::vector<int> DenseCuts(const std::vector<double>& S, int pieces)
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

double SquaredDeviationOf(const std::vector<double>& S, const std::vector<int>& cuts, double mean)
{
  double s = 0.0;
  for (std::size_t p = 0; p + 1 < cuts.size(); ++p)
  {
    const double d = (S[cuts[p + 1]] - S[cuts[p]]) - mean;
    s += d * d;
  }
  return s;
}

// The same DP, value for value and tie for tie, restricted to the states that can lie on an
// optimal path. A state (p, j) -- p + 1 pieces covering [0, j) -- costs F(p, j) exactly; the
// m = P - p - 1 pieces left must sum to T - S[j], so by Cauchy-Schwarz they add at least
// L(p, j) = ((T - S[j]) - m mean)^2 / m. With U the squared deviation of any real partition
// (the MinMax one, which is near-optimal), a state with F + L > U cannot be on an optimal path
// and is dropped; the same bound, with F >= ((S[j] - (p+1) mean)^2 / (p+1)), gives each layer
// a window of j found by binary search before anything is computed. L is consistent
// (L(p-1, i) <= cost(i, j) + L(p, j), Cauchy-Schwarz again), so the smallest argmin of a kept
// state is itself kept: the kept states get the values and argmins the dense DP gives them.
// A small slack on U keeps ties and rounding on the safe side; if rounding ever drops the
// optimum the caller falls back to the dense DP.
bool PrunedMinSquaredDeviationCuts(
  const std::vector<double>& S, int pieces, const std::vector<int>& start, std::vector<int>& cuts)
{
  const int n = static_cast<int>(S.size()) - 1;
  const double total = S[n];
  const double mean = total / pieces;
  auto cost = [&](int i, int j)
  {
    const double d = (S[j] - S[i]) - mean;
    return d * d;
  };
  const double found = SquaredDeviationOf(S, start, mean);
  const double bound = found + 1e-9 * found + 1e-12 * mean * mean;

  // Per layer: F and the argmin for j from base[p] on (F = Inf: dropped), and the range
  // [lo, hi] of the kept states, the only candidates of the next layer.
  std::vector<int> base(pieces), lo(pieces), hi(pieces);
  std::vector<std::size_t> offset(pieces + 1, 0);
  std::vector<double> values;
  std::vector<int> args;
  // The windows first (they depend on S only), to allocate once.
  std::vector<int> windowLo(pieces, n), windowHi(pieces, n);
  std::size_t states = 0;
  for (int p = 0; p + 1 < pieces; ++p)
  {
    const int m = pieces - p - 1;
    const double r =
      std::sqrt(bound / (1.0 / (p + 1) + 1.0 / m)) * (1 + 1e-9) + 1e-12 * std::fabs(mean);
    const double centre = (p + 1) * mean;
    windowLo[p] = static_cast<int>(std::lower_bound(S.begin(), S.end(), centre - r) - S.begin());
    windowHi[p] =
      static_cast<int>(std::upper_bound(S.begin(), S.end(), centre + r) - S.begin()) - 1;
    states += static_cast<std::size_t>(std::max(0, windowHi[p] - windowLo[p] + 1));
  }
  values.reserve(states + 1);
  args.reserve(states + 1);
  for (int p = 0; p < pieces; ++p)
  {
    const int a = p > 0 ? std::max(windowLo[p], lo[p - 1]) : windowLo[p];
    const int b = windowHi[p];
    if (a > b)
    {
      return false;
    }
    base[p] = a;
    offset[p + 1] = offset[p] + static_cast<std::size_t>(b - a + 1);
    values.resize(offset[p + 1]);
    args.resize(offset[p + 1]);
    double* F = values.data() + offset[p];
    int* opt = args.data() + offset[p];
    const int m = pieces - p - 1;
    const double perRest = m > 0 ? 1.0 / m : 0.0;
    const double restMean = m * mean;
    auto dropped = [&](int j, double f) // F + L(p, j) > bound
    {
      const double d = (total - S[j]) - restMean;
      return m > 0 && f + d * d * perRest > bound;
    };
    int keptLo = b + 1, keptHi = a - 1;
    auto keep = [&](int j, double f, int arg)
    {
      if (f < Inf && dropped(j, f))
      {
        f = Inf;
      }
      F[j - a] = f;
      opt[j - a] = arg;
      if (f < Inf)
      {
        keptLo = std::min(keptLo, j);
        keptHi = std::max(keptHi, j);
      }
    };
    if (p == 0)
    {
      for (int j = a; j <= b; ++j)
      {
        keep(j, cost(0, j), 0);
      }
      lo[p] = keptLo;
      hi[p] = keptHi;
      if (keptLo > keptHi)
      {
        return false;
      }
      continue;
    }
    const int pa = lo[p - 1], pb = hi[p - 1];
    const double* G = values.data() + offset[p - 1] + (pa - base[p - 1]);
    const int* optPrev = args.data() + offset[p - 1] + (pa - base[p - 1]);
    // Knuth's bounds. Below: the argmin of the nearest kept state at or before j in the layer
    // before (kept states have the true smallest argmins, and those are monotone). Above: the
    // argmin found for j + 1, kept or not. The smallest argmin over the kept candidates is
    // monotone in j for any values G (the quadrangle inequality), and what the search finds
    // for j + 1 is never below it, so it bounds j's from above even where j + 1 was dropped;
    // where the chain is never broken, each state costs O(1) amortized, as in the dense DP.
    int keptBelow = pb; // scans down with j: the largest kept state <= j of layer p - 1
    int aboveArg = pb;  // the argmin found for j + 1
    for (int j = b; j >= a; --j)
    {
      while (keptBelow >= pa && (keptBelow > j || !(G[keptBelow - pa] < Inf)))
      {
        --keptBelow;
      }
      int first = keptBelow >= pa ? optPrev[keptBelow - pa] : pa;
      int last = std::min(j, pb);
      if (j < b)
      {
        last = std::min(last, aboveArg);
      }
      first = std::max(first, pa);
      double best = Inf;
      int arg = first;
      for (int i = first; i <= last; ++i)
      {
        const double g = G[i - pa];
        if (g < Inf)
        {
          const double v = g + cost(i, j);
          if (v < best)
          {
            best = v;
            arg = i;
          }
        }
      }
      keep(j, best, arg);
      aboveArg = arg;
    }
    lo[p] = keptLo;
    hi[p] = keptHi;
    if (keptLo > keptHi)
    {
      return false;
    }
  }
  cuts.assign(pieces + 1, 0);
  cuts[pieces] = n;
  for (int p = pieces - 1; p >= 1; --p)
  {
    const int j = cuts[p + 1];
    if (j < lo[p] || j > hi[p] || !(values[offset[p] + (j - base[p])] < Inf))
    {
      return false;
    }
    cuts[p] = args[offset[p] + (j - base[p])];
  }
  return true;
}

std::vector<int> MinSquaredDeviationCuts(const std::vector<double>& S, int pieces)
{
  std::vector<int> cuts;
  if (PrunedMinSquaredDeviationCuts(S, pieces, MinMaxCuts(S, pieces), cuts))
  {
    return cuts;
  }
  return DenseCuts(S, pieces);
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
std::vector<int> DenseMinSquaredDeviationCuts(const std::vector<double>& costs, int pieces)
{
  const std::vector<double> S = PrefixSums(costs);
  if (costs.empty() || S.back() == 0.0)
  {
    return NaiveCuts(static_cast<int>(costs.size()), pieces);
  }
  return DenseCuts(S, pieces);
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
