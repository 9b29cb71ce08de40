// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
#include "vtkPARCPipelineCompositing.h"

#include "vtkPARCCompositeImage.h"

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace vtkparc
{
void PipelineComposite(Transport& t, const std::vector<bool>& lowerInFront, const std::vector<bool>& emptyPieces, int width,
  int height, std::vector<float>& rgba, int root, CompositeStatistics& stats)
{
  const PipelineSchedule schedule = MakePipelineSchedule(lowerInFront, emptyPieces, root);
  PipelineStep(t, schedule, width, height, rgba, nullptr, 600, stats);
  PipelineFinish(t, schedule, width, height, rgba, nullptr, 600, &stats);
}

//------------------------------------------------------------------------------
int PipelineSchedule::Previous(int rank) const
{
  const auto it = std::find(this->BackToFront.begin(), this->BackToFront.end(), rank);
  return it == this->BackToFront.end() || it == this->BackToFront.begin() ? -1 : *(it - 1);
}

int PipelineSchedule::Next(int rank) const
{
  const auto it = std::find(this->BackToFront.begin(), this->BackToFront.end(), rank);
  if (it == this->BackToFront.end())
  {
    return -1;
  }
  if (it + 1 != this->BackToFront.end())
  {
    return *(it + 1);
  }
  return rank == this->Root ? -1 : this->Root;
}

int PipelineSchedule::FinalSender() const
{
  return this->BackToFront.empty() || this->BackToFront.back() == this->Root ? -1 : this->BackToFront.back();
}

PipelineSchedule MakePipelineSchedule(
  const std::vector<bool>& lowerInFront, const std::vector<bool>& emptyPieces, int root)
{
  PipelineSchedule schedule;
  schedule.Root = root;
  const std::vector<int> order = VisibilityOrder(lowerInFront);
  for (auto it = order.rbegin(); it != order.rend(); ++it)
  {
    if (static_cast<std::size_t>(*it) >= emptyPieces.size() || !emptyPieces[*it])
    {
      schedule.BackToFront.push_back(*it);
    }
  }
  return schedule;
}

void PipelineStep(Transport& t, const PipelineSchedule& schedule, int width, int height, std::vector<float>& rgba,
  std::vector<float>* depth, int tag, CompositeStatistics& stats)
{
  const int rank = t.GetRank();
  const int next = schedule.Next(rank);
  if (next < 0 && std::find(schedule.BackToFront.begin(), schedule.BackToFront.end(), rank) == schedule.BackToFront.end())
  {
    return;
  }
  if (rgba.size() != 4 * static_cast<std::size_t>(width) * height ||
    (depth && depth->size() != static_cast<std::size_t>(width) * height))
  {
    throw std::invalid_argument("vtkparc: bad image size for the pipeline");
  }
  PixelRect box = NonEmptyRect(rgba, width, height);
  const int previous = schedule.Previous(rank);
  if (previous >= 0)
  {
    std::vector<float> in;
    Exchange(t, stats, -1, {}, previous, in, tag);
    UnderPixels(rgba, depth, width, in);
    box = box.Union(RectOf(in));
  }
  if (next >= 0)
  {
    std::vector<float> out = PackPixels(rgba, depth, width, box);
    stats.BytesSent += static_cast<std::int64_t>(out.size() * sizeof(float));
    ++stats.Messages;
    // The result goes to the root under its own tag: the root may also be a link of the chain.
    const bool final = !schedule.BackToFront.empty() && schedule.BackToFront.back() == rank;
    t.Post(next, std::move(out), final ? tag + 1 : tag);
  }
}

void PipelineFinish(Transport& t, const PipelineSchedule& schedule, int width, int height, std::vector<float>& rgba,
  std::vector<float>* depth, int tag, CompositeStatistics* statistics)
{
  CompositeStatistics unused;
  CompositeStatistics& stats = statistics ? *statistics : unused;
  if (t.GetRank() != schedule.Root)
  {
    return;
  }
  const int from = schedule.FinalSender();
  if (from < 0 && !schedule.BackToFront.empty())
  {
    return; // the root is the front piece and holds the result
  }
  std::fill(rgba.begin(), rgba.end(), 0.0f);
  if (depth)
  {
    std::fill(depth->begin(), depth->end(), std::numeric_limits<float>::infinity());
  }
  if (from >= 0)
  {
    std::vector<float> in;
    Exchange(t, stats, -1, {}, from, in, tag + 1);
    UnderPixels(rgba, depth, width, in);
  }
}

} // namespace vtkparc
