// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   vtkPARCBinarySwap.h
 * @brief  Binary-swap compositing for any number of ranks.
 *
 * The N - 2^k extra ranks are folded into their neighbour first, then log2(2^k) rounds of
 * swapping image halves with partners; then the bands are gathered to the root. Call it
 * through vtkparc::Composite, which checks the arguments.
 */
#ifndef vtkPARCBinarySwap_h
#define vtkPARCBinarySwap_h

#include "vtkPARCCompositeImage.h"  // for CompositeBuffers
#include "vtkPARCCompositor.h"      // for Transport, CompositeStatistics
#include "vtkPARCRenderingModule.h" // for export macro

#include <vector>

namespace vtkparc
{
/// Binary swap of the ranks' W x H images; the result in the root's `rgba`.
VTKPARCRENDERING_EXPORT void BinarySwap(Transport& t, const std::vector<bool>& lowerInFront,
  int width, int height, std::vector<float>& rgba, int root, CompositeStatistics& stats,
  CompositeBuffers& buffers);

/// The float-message tags (vtkPARCCompositeTags.h) it may use with `ranks` ranks.
VTKPARCRENDERING_EXPORT std::vector<int> BinarySwapTags(int ranks);

} // namespace vtkparc

#endif
