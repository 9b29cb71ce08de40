// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   vtkPARCCompositeImage.h
 * @brief  What every compositing schedule does to images and messages, in one place.
 *
 * A message is a header of HeaderSize floats (the pixel rectangle X0, X1, Y0, Y1) and then the
 * rectangle's pixels row by row: RGBA, or RGBA and depth. An empty rectangle is the header
 * alone, so empty slabs cost a few bytes.
 *
 * Every message a schedule sends goes through Exchange or PostMessage, which count it in
 * CompositeStatistics (bytes and messages, once) and time the transport. Scratch space lives in
 * a CompositeBuffers object the caller may keep from frame to frame, so that a frame allocates
 * no pixel buffers once the sizes have settled.
 */
#ifndef vtkPARCCompositeImage_h
#define vtkPARCCompositeImage_h

#include "vtkPARCCompositor.h"      // for Transport, PixelRect, CompositeStatistics
#include "vtkPARCRenderingModule.h" // for export macro

#include <vector>

namespace vtkparc
{
/// Floats in front of a message's pixels: the rectangle.
constexpr int HeaderSize = 4;

/**
 * Scratch vectors the schedules reuse instead of allocating one per message. Keep one per rank
 * (per compositing thread) across frames: its vectors keep their capacity. The contents between
 * two calls mean nothing; a schedule overwrites what it reads. Not for concurrent use.
 */
struct VTKPARCRENDERING_EXPORT CompositeBuffers
{
  /// The message being packed for sending.
  std::vector<float> Outgoing;
  /// The message being received.
  std::vector<float> Incoming;
  /// A whole W x H image being assembled; swapped with the caller's image when done, so the
  /// two storages take turns.
  std::vector<float> Image;
  /// Direct send: the message from every rank, kept until all are blended in order.
  std::vector<std::vector<float>> Received;
};

/**
 * Send `out` to `to` and receive from `from` into `in` (either peer may be -1). Counts the
 * sent message in `stats` (bytes, messages) and adds the time inside the transport.
 */
VTKPARCRENDERING_EXPORT void Exchange(Transport& t, CompositeStatistics& stats, int to,
  const std::vector<float>& out, int from, std::vector<float>& in, int tag);

/// Transport::Post with the same counting and timing as Exchange; the transport takes `out`.
VTKPARCRENDERING_EXPORT void PostMessage(
  Transport& t, CompositeStatistics& stats, int to, std::vector<float>&& out, int tag);

/**
 * Pack rectangle `r` of `rgba` (W = `width`) into `message` (resized, its capacity kept): the
 * header and the RGBA pixels, with the depth after each pixel's RGBA when `depth` is given.
 */
VTKPARCRENDERING_EXPORT void PackRect(const std::vector<float>& rgba,
  const std::vector<float>* depth, int width, const PixelRect& r, std::vector<float>& message);

/// A message's rectangle (empty for a message shorter than the header).
VTKPARCRENDERING_EXPORT PixelRect MessageRect(const std::vector<float>& message);

/**
 * Blend an RGBA message into `rgba`: the message's pixels over `rgba`'s (messageInFront) or
 * under them. Throws std::invalid_argument when the size does not match the rectangle.
 */
VTKPARCRENDERING_EXPORT void BlendMessage(
  std::vector<float>& rgba, int width, const std::vector<float>& message, bool messageInFront);

/**
 * Put `rgba` over a message whose pixels lie behind it; with `depth` the message carries a
 * depth per pixel and `depth` keeps the nearer of the two. Throws std::invalid_argument when
 * the size does not match the rectangle.
 */
VTKPARCRENDERING_EXPORT void BlendMessageBehind(std::vector<float>& rgba, std::vector<float>* depth,
  int width, const std::vector<float>& message);

/// Copy an RGBA message's pixels into `rgba`.
VTKPARCRENDERING_EXPORT void CopyMessage(
  std::vector<float>& rgba, int width, const std::vector<float>& message);

/// Rows [y0, y1) of a `width` wide image.
VTKPARCRENDERING_EXPORT PixelRect Rows(int width, int y0, int y1);

/**
 * Rank owners[k] holds region k of the image, composited: each sends its part inside `box` to
 * `gatherer` under Tags::GatherBands, which assembles all of them into `rgba` (the rest zero).
 */
VTKPARCRENDERING_EXPORT void GatherRegions(Transport& t, const std::vector<int>& owners,
  const std::vector<PixelRect>& regions, int gatherer, const PixelRect& box, int width, int height,
  std::vector<float>& rgba, CompositeStatistics& stats, CompositeBuffers& buffers);

} // namespace vtkparc

#endif
