// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   vtkPARCCompositor.h
 * @brief  Sort-last compositing of slab images in visibility order, in plain C++.
 *
 * Rank r holds the premultiplied RGBA image of slab piece r (pieces are contiguous runs of
 * slabs along one axis, in rank order). Two neighbouring groups of pieces meet at a plane; the
 * group on the eye's side of it (for a parallel camera: the side the view comes from) is in
 * front for every pixel, so "over" in that order is correct for parallel and perspective
 * cameras alike (a perspective ray never crosses the plane of a slab group it started behind).
 * `LowerInFront[b]` says, for the plane between pieces b and b + 1, whether the lower pieces are
 * in front.
 *
 * Schedules, one entry point (Composite), one file each; GetCompositeMethodTraits says what
 * each one supports:
 * - BinarySwap (vtkPARCBinarySwap.h): for any N, the N - 2^k extra ranks are folded into their
 *   neighbour first, then log2(2^k) rounds of swapping image halves with partners; then the
 *   pieces are gathered to the root.
 * - DirectSend (vtkPARCDirectSend.h): each rank owns a band of rows, receives every other
 *   rank's part of it and composites them front to back; then the bands are gathered. The
 *   simple baseline.
 * - Pipeline (vtkPARCPipelineCompositing.h): the pieces with something to draw form a chain
 *   from the back to the front, each putting its image over the composite of those behind it;
 *   the mapper overlaps it with rendering the next frame (PipelineStep / PipelineFinish).
 * Messages carry only the bounding rectangle of non-zero pixels (a header and nothing else when
 * that rectangle is empty), so empty slabs cost a few bytes (vtkPARCCompositeImage.h); their
 * tags are in vtkPARCCompositeTags.h.
 *
 * The transport is abstract so that schedules are tested with simulated ranks (threads) and run
 * over vtkMultiProcessController in the mapper.
 */
#ifndef vtkPARCCompositor_h
#define vtkPARCCompositor_h

#include "vtkPARCRenderingModule.h" // for export macro

#include <cstdint>
#include <vector>

// The pipeline's schedule, PipelineStep and PipelineFinish (declared there, used with these types).
#include "vtkPARCPipelineCompositing.h"

namespace vtkparc
{
/// Point-to-point messages of floats between ranks.
class VTKPARCRENDERING_EXPORT Transport
{
public:
  virtual ~Transport() = default;
  virtual int GetRank() const = 0;
  virtual int GetSize() const = 0;
  /**
   * Send `out` to rank `to` and receive a message from rank `from` into `in` (resized), in
   * an order that cannot deadlock when two ranks exchange with each other. Either peer may be
   * -1 (no send, or no receive).
   */
  virtual void SendReceive(
    int to, const std::vector<float>& out, int from, std::vector<float>& in, int tag) = 0;

  /**
   * Send `out` to `to` without waiting for it to be received, where the transport can (the
   * transport then owns the buffer until the message has left). Default: a blocking send.
   */
  virtual void Post(int to, std::vector<float>&& out, int tag)
  {
    std::vector<float> none;
    this->SendReceive(to, out, -1, none, tag);
  }
};

enum class CompositeMethod
{
  BinarySwap = 0,
  DirectSend = 1,
  Pipeline = 2
};

/// Pixel rectangle [X0, X1) x [Y0, Y1).
struct VTKPARCRENDERING_EXPORT PixelRect
{
  int X0 = 0, X1 = 0, Y0 = 0, Y1 = 0;
  bool IsEmpty() const { return this->X0 >= this->X1 || this->Y0 >= this->Y1; }
  PixelRect Intersect(const PixelRect& o) const;
  PixelRect Union(const PixelRect& o) const;
};

struct VTKPARCRENDERING_EXPORT CompositeStatistics
{
  std::int64_t BytesSent = 0;
  int Messages = 0;
  /// Seconds inside the transport: waiting for peers and copying, apart from the blending.
  double TransportSeconds = 0;
};

/// Bounding rectangle of the pixels with non-zero alpha (or colour) in a W x H RGBA image.
VTKPARCRENDERING_EXPORT PixelRect NonEmptyRect(
  const std::vector<float>& rgba, int width, int height);

/// What a compositing method supports: one row of the table Composite dispatches from.
struct VTKPARCRENDERING_EXPORT CompositeMethodTraits
{
  CompositeMethod Method;
  const char* Name;
  /// A depth per pixel can travel with the colours (the nearest depth is kept).
  bool CarriesDepth;
  /// Pieces flagged empty send nothing and are waited for by no one.
  bool SkipsEmptyPieces;
  /// Works for any number of ranks, not only powers of two.
  bool AnyRankCount;
  /// A rank can go on to the next frame as soon as its part has left (PipelineStep).
  bool PipelinesFrames;
};

/// The row of `method` (an unknown value gets DirectSend's, as Composite runs it).
VTKPARCRENDERING_EXPORT const CompositeMethodTraits& GetCompositeMethodTraits(
  CompositeMethod method);

/// Scratch space reused across frames (defined in vtkPARCCompositeImage.h).
struct CompositeBuffers;

/**
 * Composite the ranks' images. On entry `rgba` is this rank's W x H premultiplied image; on
 * return the root's `rgba` is the composited image (the other ranks' contents are unspecified).
 * All ranks must call it with the same arguments except `rgba`. `emptyPieces` (optional, one
 * flag per rank) names pieces whose images are known to be empty everywhere; the pipeline
 * leaves them out. Throws std::invalid_argument when `lowerInFront` does not have size - 1
 * entries.
 */
VTKPARCRENDERING_EXPORT void Composite(Transport& transport, CompositeMethod method,
  const std::vector<bool>& lowerInFront, int width, int height, std::vector<float>& rgba, int root,
  CompositeStatistics& statistics, const std::vector<bool>& emptyPieces = std::vector<bool>());

/**
 * Composite with scratch space the caller keeps from frame to frame (one per rank), so that
 * the messages and images of a frame reuse the previous frame's storage. The result is bitwise
 * the same as with fresh buffers. `rgba` may come back in storage swapped with `buffers`'.
 */
VTKPARCRENDERING_EXPORT void Composite(Transport& transport, CompositeMethod method,
  const std::vector<bool>& lowerInFront, int width, int height, std::vector<float>& rgba, int root,
  CompositeStatistics& statistics, const std::vector<bool>& emptyPieces, CompositeBuffers& buffers);

/// The float-message tags (vtkPARCCompositeTags.h) Composite may use with `method` and `ranks`.
VTKPARCRENDERING_EXPORT std::vector<int> CompositeMessageTags(CompositeMethod method, int ranks);

/// Front-to-back order of the pieces implied by `lowerInFront` (any order consistent with it).
VTKPARCRENDERING_EXPORT std::vector<int> VisibilityOrder(const std::vector<bool>& lowerInFront);

} // namespace vtkparc

#endif
