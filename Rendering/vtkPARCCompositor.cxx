// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
#include "vtkPARCCompositor.h"

#include "vtkPARCBinarySwap.h"
#include "vtkPARCCompositeImage.h"
#include "vtkPARCDirectSend.h"
#include "vtkPARCPipelineCompositing.h"

#include <stdexcept>

namespace vtkparc
{
namespace
{
// One row per method: what it supports, how it runs, which tags it uses.
using ScheduleFunction = void (*)(Transport&, const std::vector<bool>& lowerInFront,
  const std::vector<bool>& emptyPieces, int width, int height, std::vector<float>& rgba, int root,
  CompositeStatistics&, CompositeBuffers&);
using TagsFunction = std::vector<int> (*)(int ranks);

struct CompositeMethodEntry
{
  CompositeMethodTraits Traits;
  ScheduleFunction Run;
  TagsFunction Tags;
};

void RunBinarySwap(Transport& t, const std::vector<bool>& lowerInFront, const std::vector<bool>&,
  int width, int height, std::vector<float>& rgba, int root, CompositeStatistics& stats,
  CompositeBuffers& buffers)
{
  BinarySwap(t, lowerInFront, width, height, rgba, root, stats, buffers);
}

void RunDirectSend(Transport& t, const std::vector<bool>& lowerInFront, const std::vector<bool>&,
  int width, int height, std::vector<float>& rgba, int root, CompositeStatistics& stats,
  CompositeBuffers& buffers)
{
  DirectSend(t, lowerInFront, width, height, rgba, root, stats, buffers);
}

// Indexed by CompositeMethod. Depth and pipelined frames: only through PipelineStep (the
// mapper's pipelined frames); Composite itself composites colours.
constexpr CompositeMethodEntry Methods[] = {
  // Method, name, carries depth, skips empty pieces, any N, pipelines frames.
  { { CompositeMethod::BinarySwap, "binary swap", false, false, true, false }, RunBinarySwap,
    BinarySwapTags },
  { { CompositeMethod::DirectSend, "direct send", false, false, true, false }, RunDirectSend,
    DirectSendTags },
  { { CompositeMethod::Pipeline, "pipeline", true, true, true, true }, PipelineComposite,
    PipelineCompositeTags },
};
static_assert(Methods[static_cast<int>(CompositeMethod::BinarySwap)].Traits.Method ==
      CompositeMethod::BinarySwap &&
    Methods[static_cast<int>(CompositeMethod::DirectSend)].Traits.Method ==
      CompositeMethod::DirectSend &&
    Methods[static_cast<int>(CompositeMethod::Pipeline)].Traits.Method == CompositeMethod::Pipeline,
  "the table is indexed by CompositeMethod");

const CompositeMethodEntry& EntryOf(CompositeMethod method)
{
  const int index = static_cast<int>(method);
  const int count = static_cast<int>(sizeof(Methods) / sizeof(Methods[0]));
  // An unknown value runs direct send, as it always has.
  return index >= 0 && index < count ? Methods[index]
                                     : Methods[static_cast<int>(CompositeMethod::DirectSend)];
}
} // anonymous namespace

//------------------------------------------------------------------------------
const CompositeMethodTraits& GetCompositeMethodTraits(CompositeMethod method)
{
  return EntryOf(method).Traits;
}

std::vector<int> CompositeMessageTags(CompositeMethod method, int ranks)
{
  return EntryOf(method).Tags(ranks);
}

//------------------------------------------------------------------------------
std::vector<int> VisibilityOrder(const std::vector<bool>& lowerInFront)
{
  const int n = static_cast<int>(lowerInFront.size()) + 1;
  // The eye's piece: below every plane with the lower side in front. Planes below the eye
  // have the upper side in front.
  int eye = 0;
  while (eye < n - 1 && !lowerInFront[eye])
  {
    ++eye;
  }
  std::vector<int> order;
  for (int q = eye; q >= 0; --q)
  {
    order.push_back(q);
  }
  for (int q = eye + 1; q < n; ++q)
  {
    order.push_back(q);
  }
  return order;
}

//------------------------------------------------------------------------------
void Composite(Transport& transport, CompositeMethod method, const std::vector<bool>& lowerInFront,
  int width, int height, std::vector<float>& rgba, int root, CompositeStatistics& statistics,
  const std::vector<bool>& emptyPieces)
{
  CompositeBuffers buffers;
  Composite(
    transport, method, lowerInFront, width, height, rgba, root, statistics, emptyPieces, buffers);
}

void Composite(Transport& transport, CompositeMethod method, const std::vector<bool>& lowerInFront,
  int width, int height, std::vector<float>& rgba, int root, CompositeStatistics& statistics,
  const std::vector<bool>& emptyPieces, CompositeBuffers& buffers)
{
  const int n = transport.GetSize();
  statistics = CompositeStatistics();
  if (static_cast<int>(lowerInFront.size()) != n - 1)
  {
    throw std::invalid_argument(
      "vtkparc: compositing needs one visibility flag per plane between pieces");
  }
  if (rgba.size() != 4 * static_cast<std::size_t>(width) * height || root < 0 || root >= n)
  {
    throw std::invalid_argument("vtkparc: bad image size or root for compositing");
  }
  if (n == 1)
  {
    return;
  }
  EntryOf(method).Run(
    transport, lowerInFront, emptyPieces, width, height, rgba, root, statistics, buffers);
}

} // namespace vtkparc
