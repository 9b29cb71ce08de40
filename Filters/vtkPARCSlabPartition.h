// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   vtkPARCSlabPartition.h
 * @brief  Contiguous partitions of a row of slab costs into pieces, in plain C++.
 *
 * Piece p gets slabs [Cuts[p], Cuts[p+1]). A piece's cost is S[b] - S[a] with S the prefix
 * sums of the costs in double; every method and every reported figure uses that one
 * definition, so comparisons between partitions are consistent even for non-integer costs.
 * Pieces may be empty (more pieces than slabs, or zero-cost slabs).
 *
 * Methods:
 * - Naive: equal slab counts, piece p gets [floor(p n / P), floor((p+1) n / P)).
 * - MinMax: the least possible largest piece cost, found exactly by a bisection whose probe
 *   is the greedy packing and whose lower bound jumps to the next value at which the greedy
 *   packing changes (so it ends on the optimum, not near it). Many partitions share that
 *   optimum; the one returned places each cut, left to right, where the prefix cost is
 *   closest to its ideal share k T / P among the positions that keep the optimum reachable
 *   (ties: the smaller slab index).
 * - MinSquaredDeviation: the least sum over pieces of (cost - T / P)^2, by dynamic
 *   programming with Knuth's monotone cut positions (the cost is a convex function of a
 *   range sum, so it satisfies the quadrangle inequality). Among equal optima the DP keeps,
 *   from the last cut backwards, the smallest cut position. The DP only visits the states that
 *   can lie on an optimal path: the squared deviation U of the MinMax partition bounds the
 *   optimum, and a state whose exact prefix cost plus a lower bound on what its remaining
 *   pieces must add (Cauchy-Schwarz) exceeds U is dropped; the bound is consistent, so the
 *   states kept get the same values and argmins as in the dense DP (same optimum, same ties).
 * When every cost is zero all partitions are optimal and every method returns the naive one.
 */
#ifndef vtkPARCSlabPartition_h
#define vtkPARCSlabPartition_h

#include "vtkPARCFiltersModule.h" // for export macro

#include <vector>

namespace vtkparc
{
enum class PartitionMethod
{
  Naive = 0,
  MinMax = 1,
  MinSquaredDeviation = 2
};

struct VTKPARCFILTERS_EXPORT SlabPartition
{
  std::vector<int> Cuts;          ///< P + 1 entries, Cuts[0] = 0, Cuts[P] = n
  std::vector<double> PieceCosts; ///< P entries

  int GetNumberOfPieces() const { return static_cast<int>(this->PieceCosts.size()); }
  double GetMaximumCost() const;
  double GetTotalCost() const;
  /// Largest piece cost over the mean; 1 when every cost is zero.
  double GetImbalance() const;
  /// Sum over pieces of (cost - mean)^2.
  double GetSquaredDeviation() const;
};

/**
 * Partition `costs` into `pieces` contiguous runs. Throws std::invalid_argument when
 * pieces < 1 or a cost is negative, NaN or infinite; an empty cost list gives P empty pieces.
 */
VTKPARCFILTERS_EXPORT SlabPartition PartitionSlabs(
  const std::vector<double>& costs, int pieces, PartitionMethod method);

/// Costs of the pieces that `cuts` defines, by the prefix-sum rule above.
VTKPARCFILTERS_EXPORT std::vector<double> PieceCostsOf(
  const std::vector<double>& costs, const std::vector<int>& cuts);

/**
 * The dense Knuth DP for MinSquaredDeviation, without the pruning: the reference the pruned
 * one must equal cut for cut (tests and benchmarks only; O(n^2)).
 */
VTKPARCFILTERS_EXPORT std::vector<int> DenseMinSquaredDeviationCuts(
  const std::vector<double>& costs, int pieces);

} // namespace vtkparc

#endif
