// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
#include "vtkPARCRankStatistics.h"

#include "vtkDoubleArray.h"
#include "vtkIntArray.h"
#include "vtkNew.h"
#include "vtkTable.h"

namespace vtkparc
{
std::array<double, RankStatistics::RowSize> RankStatistics::ToRow() const
{
  return { { static_cast<double>(this->FirstSlab), static_cast<double>(this->EndSlab), this->Cubes,
    this->Rays, this->Samples, this->RenderMs, this->CompositeMs, this->BytesSent,
    this->CompositeWaitMs, this->Failed ? 1.0 : 0.0, this->PredictedCost,
    this->Rebalanced ? 1.0 : 0.0, this->SlicesRead, this->BytesRead, this->RebalanceMs } };
}

RankStatistics RankStatistics::FromRow(const double* row)
{
  RankStatistics s;
  s.FirstSlab = static_cast<int>(row[0]);
  s.EndSlab = static_cast<int>(row[1]);
  s.Cubes = row[2];
  s.Rays = row[3];
  s.Samples = row[4];
  s.RenderMs = row[5];
  s.CompositeMs = row[6];
  s.BytesSent = row[7];
  s.CompositeWaitMs = row[8];
  s.Failed = row[9] != 0;
  s.PredictedCost = row[10];
  s.Rebalanced = row[11] != 0;
  s.SlicesRead = row[12];
  s.BytesRead = row[13];
  s.RebalanceMs = row[14];
  return s;
}

vtkSmartPointer<vtkTable> RankStatistics::MakeTable(const std::vector<RankStatistics>& ranks)
{
  auto table = vtkSmartPointer<vtkTable>::New();
  vtkNew<vtkIntArray> rankColumn;
  rankColumn->SetName("Rank");
  for (std::size_t r = 0; r < ranks.size(); ++r)
  {
    rankColumn->InsertNextValue(static_cast<int>(r));
  }
  table->AddColumn(rankColumn);
  // The row's values in the order of ToRow(), but for "Failed" (index 9).
  const char* names[RowSize] = { "FirstSlab", "EndSlab", "Cubes", "Rays", "Samples", "RenderMs",
    "CompositeMs", "BytesSent", "CompositeWaitMs", nullptr, "PredictedCost", "Rebalanced",
    "SlicesRead", "BytesRead", "RebalanceMs" };
  for (int k = 0; k < RowSize; ++k)
  {
    if (!names[k])
    {
      continue;
    }
    vtkNew<vtkDoubleArray> column;
    column->SetName(names[k]);
    for (const RankStatistics& s : ranks)
    {
      column->InsertNextValue(s.ToRow()[k]);
    }
    table->AddColumn(column);
  }
  return table;
}

} // namespace vtkparc
