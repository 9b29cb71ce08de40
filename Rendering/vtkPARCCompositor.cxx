// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
#include "vtkPARCCompositor.h"

#include "vtkPARCBinarySwap.h"
#include "vtkPARCDirectSend.h"

#include <stdexcept>

namespace vtkparc
{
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
void Composite(Transport& transport, CompositeMethod method, const std::vector<bool>& lowerInFront, int width,
  int height, std::vector<float>& rgba, int root, CompositeStatistics& statistics,
  const std::vector<bool>& emptyPieces)
{
  const int n = transport.GetSize();
  statistics = CompositeStatistics();
  if (static_cast<int>(lowerInFront.size()) != n - 1)
  {
    throw std::invalid_argument("vtkparc: compositing needs one visibility flag per plane between pieces");
  }
  if (rgba.size() != 4 * static_cast<std::size_t>(width) * height || root < 0 || root >= n)
  {
    throw std::invalid_argument("vtkparc: bad image size or root for compositing");
  }
  if (n == 1)
  {
    return;
  }
  if (method == CompositeMethod::BinarySwap)
  {
    BinarySwap(transport, lowerInFront, width, height, rgba, root, statistics);
  }
  else if (method == CompositeMethod::Pipeline)
  {
    PipelineComposite(transport, lowerInFront, emptyPieces, width, height, rgba, root, statistics);
  }
  else
  {
    DirectSend(transport, lowerInFront, width, height, rgba, root, statistics);
  }
}

} // namespace vtkparc
