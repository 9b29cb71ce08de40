// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   vtkPARCCompositeTags.h
 * @brief  Every message tag of the project, in one place, collision-free for any number of ranks.
 *
 * Two kinds of tags share MPI's tag space:
 * - Float-message tags go through vtkparc::Transport. The mapper's MPI transport sends a
 *   message under tag t as two MPI messages, the length under 2t and the floats under 2t + 1,
 *   so such a tag occupies MPI tags 2t and 2t + 1.
 * - Raw MPI tags are used by the mapper directly on the controller (a fixed-length message
 *   under the tag itself).
 *
 * No tag grows with the number of ranks N: a schedule uses one tag per phase (or per binary-swap
 * round, and there are at most 31 rounds for any int N), because MPI delivers the messages
 * between one pair of ranks under one tag in the order they were sent, and within a phase each
 * ordered pair of ranks exchanges at most one message. So the whole set below is fixed, and
 * the static_asserts prove that
 * - every float-message tag's two MPI tags lie in [2 * 101, 2 * 801 + 1] = [202, 1603], above
 *   the tags VTK's controllers use themselves (RMI 1-4, vtkCommunicator's collectives 10-16),
 * - the ranges of the schedules are disjoint, and the raw tags lie above all of them,
 * - everything stays below 32767, the smallest MPI_TAG_UB the MPI standard allows.
 *
 * Changing a value here needs no other change, as long as the static_asserts hold.
 */
#ifndef vtkPARCCompositeTags_h
#define vtkPARCCompositeTags_h

#include <vector>

namespace vtkparc
{
namespace Tags
{
//------------------------------------------------------------------------------
// Float-message tags (through Transport; MPI tags 2t and 2t + 1).

/// Binary swap: the N - 2^k extra ranks hand their image to their neighbour.
constexpr int BinarySwapFold = 101;
/// Binary swap: round r swaps half images under BinarySwapRound(r), r < BinarySwapMaxRounds.
constexpr int BinarySwapRoundBase = 200;
/// More rounds than any int N needs (N < 2^31, so at most 30 rounds).
constexpr int BinarySwapMaxRounds = 31;
constexpr int BinarySwapRound(int round)
{
  return BinarySwapRoundBase + round;
}
/// Binary swap and direct send: the composited bands gathered to one rank.
constexpr int GatherBands = 301;
/// Binary swap: the gathered image handed on to a root that was folded away.
constexpr int BinarySwapToRoot = 401;
/// Direct send: every rank's part of every other rank's band (one message per ordered pair).
constexpr int DirectSendBands = 501;
/// Composite()'s one-frame pipeline; its result to the root under PipelineResult().
constexpr int CompositePipeline = 600;
/// The mapper's pipelined frames (PipelineStep / PipelineFinish); result under PipelineResult().
constexpr int PipelineImage = 800;
/// A pipeline under `pipelineTag` sends the finished image to the root under this tag.
constexpr int PipelineResult(int pipelineTag)
{
  return pipelineTag + 1;
}

//------------------------------------------------------------------------------
// Raw MPI tags (sent by the mapper on the controller as they are).

/// The mapper's frame key, exchanged by every rank before a pipelined frame.
constexpr int FrameKey = 2500;
/// The mapper's per-rank statistics of a pipelined frame, sent to rank 0.
constexpr int PipelineStatistics = 2600;

//------------------------------------------------------------------------------
/// The smallest MPI_TAG_UB an MPI implementation may have.
constexpr int MPITagUpperBound = 32767;
/// The largest tag VTK's controllers use for their own messages.
constexpr int VTKReservedTagMax = 16;

/// The MPI tags of a float message under `tag`: the length, then the floats.
constexpr int MPILengthTag(int tag)
{
  return 2 * tag;
}
constexpr int MPIDataTag(int tag)
{
  return 2 * tag + 1;
}

// The float-message tags in increasing order, each schedule's range ending below the next one.
static_assert(MPILengthTag(BinarySwapFold) > VTKReservedTagMax, "VTK's own tags are below ours");
static_assert(BinarySwapFold < BinarySwapRound(0), "fold and rounds are disjoint");
static_assert(
  BinarySwapRound(BinarySwapMaxRounds - 1) < GatherBands, "rounds end below the gather");
static_assert(GatherBands < BinarySwapToRoot, "gather and hand-on are disjoint");
static_assert(BinarySwapToRoot < DirectSendBands, "binary swap ends below direct send");
static_assert(DirectSendBands < CompositePipeline, "direct send ends below the pipeline");
static_assert(PipelineResult(CompositePipeline) < PipelineImage, "the two pipelines are disjoint");
// Float tags occupy MPI tags up to MPIDataTag(PipelineResult(PipelineImage)); the raw ones lie
// above.
static_assert(MPIDataTag(PipelineResult(PipelineImage)) < FrameKey, "raw tags above float tags");
static_assert(FrameKey < PipelineStatistics, "raw tags are distinct");
static_assert(PipelineStatistics < MPITagUpperBound, "within the guaranteed MPI_TAG_UB");
static_assert(MPIDataTag(PipelineResult(PipelineImage)) < MPITagUpperBound, "within MPI_TAG_UB");

/// Every float-message tag that any schedule or the mapper may use, for any N.
inline std::vector<int> FloatMessageTags()
{
  std::vector<int> tags = { BinarySwapFold };
  for (int round = 0; round < BinarySwapMaxRounds; ++round)
  {
    tags.push_back(BinarySwapRound(round));
  }
  tags.insert(tags.end(),
    { GatherBands, BinarySwapToRoot, DirectSendBands, CompositePipeline,
      PipelineResult(CompositePipeline), PipelineImage, PipelineResult(PipelineImage) });
  return tags;
}

/// Every MPI tag the project may use, for any N: the float messages' pairs and the raw tags.
inline std::vector<int> MPITags()
{
  std::vector<int> tags;
  for (int tag : FloatMessageTags())
  {
    tags.push_back(MPILengthTag(tag));
    tags.push_back(MPIDataTag(tag));
  }
  tags.push_back(FrameKey);
  tags.push_back(PipelineStatistics);
  return tags;
}

} // namespace Tags
} // namespace vtkparc

#endif
