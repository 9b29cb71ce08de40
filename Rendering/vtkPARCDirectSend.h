// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   vtkPARCDirectSend.h
 * @brief  Direct-send compositing: the simple baseline.
 *
 * Each rank owns a band of rows, receives every other rank's part of it and composites them
 * front to back; then the bands are gathered to the root. Call it through vtkparc::Composite,
 * which checks the arguments.
 */
#ifndef vtkPARCDirectSend_h
#define vtkPARCDirectSend_h

#include "vtkPARCCompositeImage.h"  // for CompositeBuffers
#include "vtkPARCCompositor.h"      // for Transport, CompositeStatistics
#include "vtkPARCRenderingModule.h" // for export macro

#include <vector>

namespace vtkparc
{
/// Direct send of the ranks' W x H images; the result in the root's `rgba`.
VTKPARCRENDERING_EXPORT void DirectSend(Transport& t, const std::vector<bool>& lowerInFront,
  int width, int height, std::vector<float>& rgba, int root, CompositeStatistics& stats,
  CompositeBuffers& buffers);

/// The float-message tags (vtkPARCCompositeTags.h) it may use with `ranks` ranks.
VTKPARCRENDERING_EXPORT std::vector<int> DirectSendTags(int ranks);

} // namespace vtkparc

#endif
