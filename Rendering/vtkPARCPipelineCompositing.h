// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   vtkPARCPipelineCompositing.h
 * @brief  Pipeline compositing: a chain of ranks from the back to the front.
 *
 * The pieces with something to draw form a chain from the back to the front; each receives the
 * composite of the pieces behind it, puts its own image over it and passes it on, and the front
 * one hands the result to the root. Every rank sends one message and waits only for the rank
 * behind it, so a rank near the back is free as soon as its image has left: over a sequence of
 * frames the mapper lets it render frame k + 1 while frame k is still travelling forward
 * (PipelineStep / PipelineFinish are those two halves). Pieces known to be empty are left out
 * of the chain and send nothing.
 */
#ifndef vtkPARCPipelineCompositing_h
#define vtkPARCPipelineCompositing_h

#include "vtkPARCRenderingModule.h" // for export macro

#include <vector>

namespace vtkparc
{
class Transport;
struct CompositeBuffers;
struct CompositeStatistics;

/// One frame's pipeline: the ranks in the chain, back to front, and the rank that gets the image.
struct VTKPARCRENDERING_EXPORT PipelineSchedule
{
  std::vector<int> BackToFront;
  int Root = 0;

  /// The rank this one receives from; -1 for the back one and ranks not in the chain.
  int Previous(int rank) const;
  /// The rank this one passes its composite to (the root after the front one); -1: none.
  int Next(int rank) const;
  /// The rank the root receives the result from; -1 when the root needs no message.
  int FinalSender() const;
};

/// The chain for `lowerInFront` (see VisibilityOrder), without the pieces flagged empty.
VTKPARCRENDERING_EXPORT PipelineSchedule MakePipelineSchedule(
  const std::vector<bool>& lowerInFront, const std::vector<bool>& emptyPieces, int root);

/**
 * This rank's part of a pipelined frame: receive the composite of the pieces behind it, put
 * `rgba` (and the nearest of the two `depth`s, if given: then W x H distances travel with the
 * pixels) over it, and Post() the result to the next rank (under `tag`; the front piece's
 * result to the root under Tags::PipelineResult(tag) = `tag` + 1, see vtkPARCCompositeTags.h:
 * the mapper's frames use Tags::PipelineImage). Ranks not in the chain do nothing.
 * On return `rgba`/`depth` hold the composite up to and including this piece.
 */
VTKPARCRENDERING_EXPORT void PipelineStep(Transport& transport, const PipelineSchedule& schedule,
  int width, int height, std::vector<float>& rgba, std::vector<float>* depth, int tag,
  CompositeStatistics& statistics);

/// PipelineStep with scratch space kept by the caller across frames (vtkPARCCompositeImage.h).
VTKPARCRENDERING_EXPORT void PipelineStep(Transport& transport, const PipelineSchedule& schedule,
  int width, int height, std::vector<float>& rgba, std::vector<float>* depth, int tag,
  CompositeStatistics& statistics, CompositeBuffers& buffers);

/**
 * On the root, after its own PipelineStep: receive the finished image into `rgba`/`depth`
 * (unchanged when the root is the front piece; all empty when the chain is). Others: no-op.
 */
VTKPARCRENDERING_EXPORT void PipelineFinish(Transport& transport, const PipelineSchedule& schedule,
  int width, int height, std::vector<float>& rgba, std::vector<float>* depth, int tag,
  CompositeStatistics* statistics = nullptr);

/// PipelineFinish with scratch space kept by the caller across frames.
VTKPARCRENDERING_EXPORT void PipelineFinish(Transport& transport, const PipelineSchedule& schedule,
  int width, int height, std::vector<float>& rgba, std::vector<float>* depth, int tag,
  CompositeStatistics* statistics, CompositeBuffers& buffers);

/// One pipelined frame for Composite, under Tags::CompositePipeline: PipelineStep and
/// PipelineFinish back to back.
VTKPARCRENDERING_EXPORT void PipelineComposite(Transport& t, const std::vector<bool>& lowerInFront,
  const std::vector<bool>& emptyPieces, int width, int height, std::vector<float>& rgba, int root,
  CompositeStatistics& stats, CompositeBuffers& buffers);

/// The float-message tags Composite's pipeline may use with `ranks` ranks.
VTKPARCRENDERING_EXPORT std::vector<int> PipelineCompositeTags(int ranks);

} // namespace vtkparc

#endif
