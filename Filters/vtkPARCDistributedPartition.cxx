// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
#include "vtkPARCDistributedPartition.h"

#include "vtkCommunicator.h"
#include "vtkMultiProcessController.h"

#include <exception>

namespace vtkparc
{
bool PartitionSlabsOverRanks(vtkMultiProcessController* controller, bool ok,
  std::vector<double>& costs, int pieces, PartitionMethod method, SlabPartition& partition,
  std::string& problem)
{
  if (controller && controller->GetNumberOfProcesses() > 1)
  {
    // Agree on the slab count first (-1 marks a rank with an error): min n and min -n.
    const long long n = static_cast<long long>(costs.size());
    long long local[2] = { ok ? n : -1, ok ? -n : 1 }, global[2];
    controller->AllReduce(local, global, 2, vtkCommunicator::MIN_OP);
    if (global[0] < 0 || global[0] != -global[1])
    {
      if (ok)
      {
        problem = global[0] < 0 ? "Another rank cannot balance (see its error)."
                                : "The ranks disagree on the number of slabs.";
      }
      return false;
    }
    std::vector<double> summed(costs.size());
    controller->AllReduce(
      costs.data(), summed.data(), static_cast<vtkIdType>(costs.size()), vtkCommunicator::SUM_OP);
    costs.swap(summed);
  }
  else if (!ok)
  {
    return false;
  }
  try
  {
    // Every rank holds the same sums, so every rank throws alike.
    partition = PartitionSlabs(costs, pieces, method);
  }
  catch (const std::exception& e)
  {
    problem = e.what();
    return false;
  }
  return true;
}

} // namespace vtkparc
