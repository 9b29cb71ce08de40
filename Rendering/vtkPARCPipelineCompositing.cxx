// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
#include "vtkPARCPipelineCompositing.h"

#include "vtkPARCCompositeImage.h"
#include "vtkPARCCompositeTags.h"

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace vtkparc
{
void PipelineComposite(Transport& t, const std::vector<bool>& lowerInFront,
  const std::vector<bool>& emptyPieces, int width, int height, std::vector<float>& rgba, int root,
  CompositeStatistics& stats, CompositeBuffers& buffers)
{
  const PipelineSchedule schedule = MakePipelineSchedule(lowerInFront, emptyPieces, root);
  PipelineStep(t, schedule, width, height, rgba, nullptr, Tags::CompositePipeline, stats, buffers);
  PipelineFinish(
    t, schedule, width, height, rgba, nullptr, Tags::CompositePipeline, &stats, buffers);
}

std::vector<int> PipelineCompositeTags(int ranks)
{
  return ranks > 1
    ? std::vector<int>{ Tags::CompositePipeline, Tags::PipelineResult(Tags::CompositePipeline) }
    : std::vector<int>();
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
  return this->BackToFront.empty() || this->BackToFront.back() == this->Root
    ? -1
    : this->BackToFront.back();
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

void PipelineStep(Transport& t, const PipelineSchedule& schedule, int width, int height,
  std::vector<float>& rgba, std::vector<float>* depth, int tag, CompositeStatistics& stats)
{
  CompositeBuffers buffers;
  PipelineStep(t, schedule, width, height, rgba, depth, tag, stats, buffers);
}

void PipelineStep(Transport& t, const PipelineSchedule& schedule, int width, int height,
  std::vector<float>& rgba, std::vector<float>* depth, int tag, CompositeStatistics& stats,
  CompositeBuffers& buffers)
{
  const int rank = t.GetRank();
  const int next = schedule.Next(rank);
  if (next < 0 &&
    std::find(schedule.BackToFront.begin(), schedule.BackToFront.end(), rank) ==
      schedule.BackToFront.end())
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
    std::vector<float>& in = buffers.Incoming;
    Exchange(t, stats, -1, {}, previous, in, tag);
    BlendMessageBehind(rgba, depth, width, in);
    box = box.Union(MessageRect(in));
  }
  if (next >= 0)
  {
    PackRect(rgba, depth, width, box, buffers.Outgoing);
    // The result goes to the root under its own tag: the root may also be a link of the chain.
    const bool final = !schedule.BackToFront.empty() && schedule.BackToFront.back() == rank;
    // Post keeps the message until it has left (the rank goes on rendering meanwhile), so
    // this one buffer is handed over rather than reused.
    PostMessage(
      t, stats, next, std::move(buffers.Outgoing), final ? Tags::PipelineResult(tag) : tag);
    buffers.Outgoing.clear();
  }
}

void PipelineFinish(Transport& t, const PipelineSchedule& schedule, int width, int height,
  std::vector<float>& rgba, std::vector<float>* depth, int tag, CompositeStatistics* statistics)
{
  CompositeBuffers buffers;
  PipelineFinish(t, schedule, width, height, rgba, depth, tag, statistics, buffers);
}

void PipelineFinish(Transport& t, const PipelineSchedule& schedule, int width, int height,
  std::vector<float>& rgba, std::vector<float>* depth, int tag, CompositeStatistics* statistics,
  CompositeBuffers& buffers)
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
    std::vector<float>& in = buffers.Incoming;
    Exchange(t, stats, -1, {}, from, in, Tags::PipelineResult(tag));
    BlendMessageBehind(rgba, depth, width, in);
  }
}

} // namespace vtkparc
