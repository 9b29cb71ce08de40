// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   vtkPARCRankStatistics.h
 * @brief  What one rank did in a parallel frame, as named fields, and the table of all ranks.
 *
 * Ranks send their statistics to rank 0 as a flat row of doubles (a gather, or a posted
 * message in a pipelined frame); the row's layout is defined here and only here.
 */
#ifndef vtkPARCRankStatistics_h
#define vtkPARCRankStatistics_h

#include "vtkPARCRenderingModule.h" // for export macro

#include "vtkSmartPointer.h" // for the table

#include <array>
#include <vector>

class vtkTable;

namespace vtkparc
{
struct VTKPARCRENDERING_EXPORT RankStatistics
{
  int FirstSlab = 0, EndSlab = 0; ///< the rank's slabs [FirstSlab, EndSlab)
  double Cubes = 0;               ///< non-empty cubes it classified
  double Rays = 0, Samples = 0;   ///< of its cast
  double RenderMs = 0;            ///< scan conversion + casting
  double CompositeMs = 0;         ///< compositing, waits included
  double BytesSent = 0;           ///< by the compositing schedule
  double CompositeWaitMs = 0;     ///< the part of CompositeMs inside message exchanges
  bool Failed = false;            ///< the rank could not cast or composite (pipelined frames)
  double PredictedCost = 0;       ///< its slabs' cost under the mapper's cost model
  bool Rebalanced = false;        ///< the frame moved slabs for its view cost
  double SlicesRead = 0;          ///< slices the rank read for that move
  double BytesRead = 0;           ///< their bytes
  double RebalanceMs = 0;         ///< view cost, decision and data movement

  /// The flat row sent between ranks.
  static constexpr int RowSize = 15;
  std::array<double, RowSize> ToRow() const;
  static RankStatistics FromRow(const double* row);

  /**
   * The table GetRankStatistics() returns: one row per rank, columns "Rank", "FirstSlab",
   * "EndSlab", "Cubes", "Rays", "Samples", "RenderMs", "CompositeMs", "BytesSent",
   * "CompositeWaitMs", "PredictedCost", "Rebalanced", "SlicesRead", "BytesRead", "RebalanceMs".
   */
  static vtkSmartPointer<vtkTable> MakeTable(const std::vector<RankStatistics>& ranks);
};

} // namespace vtkparc

#endif
