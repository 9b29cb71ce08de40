// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   vtkPARCCompositeImage.h
 * @brief  What every compositing schedule does to images and messages, in one place.
 *
 * A message is a header of HeaderSize floats (the pixel rectangle X0, X1, Y0, Y1) and then the
 * rectangle's pixels row by row: RGBA, or RGBA and depth. An empty rectangle is the header
 * alone, so empty slabs cost a few bytes.
 */
#ifndef vtkPARCCompositeImage_h
#define vtkPARCCompositeImage_h

#include "vtkPARCCompositor.h" // for Transport, PixelRect, CompositeStatistics
#include "vtkPARCRenderingModule.h" // for export macro

#include <vector>

namespace vtkparc
{
/// Floats in front of a message's pixels: the rectangle.
constexpr int HeaderSize = 4;

/// Send `out` to `to` and receive from `from` (either may be -1), timing the transport.
VTKPARCRENDERING_EXPORT void Exchange(Transport& t, CompositeStatistics& stats, int to,
  const std::vector<float>& out, int from, std::vector<float>& in, int tag);

/// The rectangle of `rgba` (W = `width`) as a message, with the depth per pixel if given.
VTKPARCRENDERING_EXPORT std::vector<float> PackPixels(
  const std::vector<float>& rgba, const std::vector<float>* depth, int width, const PixelRect& r);

/// The rectangle of `rgba` as an RGBA message.
VTKPARCRENDERING_EXPORT std::vector<float> Pack(
  const std::vector<float>& rgba, int width, const PixelRect& r);

/// A message's rectangle (empty for a message shorter than the header).
VTKPARCRENDERING_EXPORT PixelRect RectOf(const std::vector<float>& m);

/// `rgba` = front over back, where the RGBA message is the front (messageInFront) or the back.
VTKPARCRENDERING_EXPORT void Blend(
  std::vector<float>& rgba, int width, const std::vector<float>& m, bool messageInFront);

/// Copy an RGBA message's pixels into `rgba`.
VTKPARCRENDERING_EXPORT void Copy(std::vector<float>& rgba, int width, const std::vector<float>& m);

/// Rows [y0, y1) of a `width` wide image.
VTKPARCRENDERING_EXPORT PixelRect Rows(int width, int y0, int y1);

/**
 * Rank owners[k] holds region k of the image, composited: each sends it to `gatherer` (only
 * its part inside `box`), which assembles all of them into `rgba`.
 */
VTKPARCRENDERING_EXPORT void Gather(Transport& t, const std::vector<int>& owners,
  const std::vector<PixelRect>& regions, int gatherer, const PixelRect& box, int width, int height,
  std::vector<float>& rgba, CompositeStatistics& stats);

/// `rgba` over the message's pixels (which lie behind them); `depth`: the nearer of the two.
VTKPARCRENDERING_EXPORT void UnderPixels(
  std::vector<float>& rgba, std::vector<float>* depth, int width, const std::vector<float>& m);

} // namespace vtkparc

#endif
