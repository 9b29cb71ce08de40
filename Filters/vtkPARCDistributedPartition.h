// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   vtkPARCDistributedPartition.h
 * @brief  The one place where per-rank slab costs become the partition every rank uses.
 *
 * vtkSlabBalancer (in a distributed pipeline) and vtkParallelRayCastMapper (every parallel
 * frame that re-balances) both call it, so the partition a balancer reports is the partition
 * the renderer would use for the same costs.
 */
#ifndef vtkPARCDistributedPartition_h
#define vtkPARCDistributedPartition_h

#include "vtkPARCFiltersModule.h" // for export macro

#include "vtkPARCSlabPartition.h" // for SlabPartition, PartitionMethod

#include <string>
#include <vector>

class vtkMultiProcessController;

namespace vtkparc
{
/**
 * Sum `costs` (each rank's own slabs, zero elsewhere) over the ranks of `controller`, then
 * partition the sums into `pieces` with `method`; on return `costs` holds the sums. A
 * collective that every rank must reach, whatever happened locally: a rank passing `ok` false
 * (its own error already reported), ranks disagreeing on the number of slabs, or costs the
 * partition refuses (negative, NaN, infinite) make every rank return false, and `problem` then
 * says why on the ranks that had no error of their own. A null controller or one process:
 * the local partition.
 */
VTKPARCFILTERS_EXPORT bool PartitionSlabsOverRanks(vtkMultiProcessController* controller, bool ok,
  std::vector<double>& costs, int pieces, PartitionMethod method, SlabPartition& partition,
  std::string& problem);

} // namespace vtkparc

#endif
