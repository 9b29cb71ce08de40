// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
#include "vtkPARCDirectSend.h"

#include "vtkPARCCompositeImage.h"
#include "vtkPARCCompositeTags.h"

namespace vtkparc
{
void DirectSend(Transport& t, const std::vector<bool>& lowerInFront, int width, int height,
  std::vector<float>& rgba, int root, CompositeStatistics& stats, CompositeBuffers& buffers)
{
  const int n = t.GetSize(), rank = t.GetRank();
  auto band = [&](int q)
  {
    return Rows(width, static_cast<int>(static_cast<long long>(q) * height / n),
      static_cast<int>(static_cast<long long>(q + 1) * height / n));
  };
  const PixelRect box = NonEmptyRect(rgba, width, height);
  std::vector<std::vector<float>>& received = buffers.Received;
  received.resize(n);
  // Every ordered pair of ranks exchanges one message here, so one tag for all of them: MPI
  // keeps the messages of a pair in order, and the tag does not grow with N.
  for (int d = 1; d < n; ++d)
  {
    const int to = (rank + d) % n, from = (rank - d + n) % n;
    PackRect(rgba, nullptr, width, box.Intersect(band(to)), buffers.Outgoing);
    Exchange(t, stats, to, buffers.Outgoing, from, received[from], Tags::DirectSendBands);
  }
  PackRect(rgba, nullptr, width, box.Intersect(band(rank)), received[rank]);
  // Front to back over this band.
  std::vector<float>& result = buffers.Image;
  result.assign(rgba.size(), 0.0f);
  for (int q : VisibilityOrder(lowerInFront))
  {
    BlendMessage(result, width, received[q], false);
  }
  rgba.swap(result);
  std::vector<int> owners(n);
  std::vector<PixelRect> regions(n);
  for (int q = 0; q < n; ++q)
  {
    owners[q] = q;
    regions[q] = band(q);
  }
  GatherRegions(t, owners, regions, root, NonEmptyRect(rgba, width, height), width, height, rgba,
    stats, buffers);
}

//------------------------------------------------------------------------------
std::vector<int> DirectSendTags(int ranks)
{
  return ranks > 1 ? std::vector<int>{ Tags::DirectSendBands, Tags::GatherBands }
                   : std::vector<int>();
}

} // namespace vtkparc
