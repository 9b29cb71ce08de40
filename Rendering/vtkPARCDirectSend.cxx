// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
#include "vtkPARCDirectSend.h"

#include "vtkPARCCompositeImage.h"

namespace vtkparc
{
void DirectSend(Transport& t, const std::vector<bool>& lowerInFront, int width, int height, std::vector<float>& rgba,
  int root, CompositeStatistics& stats)
{
  const int n = t.GetSize(), rank = t.GetRank();
  auto band = [&](int q) {
    return Rows(width, static_cast<int>(static_cast<long long>(q) * height / n),
      static_cast<int>(static_cast<long long>(q + 1) * height / n));
  };
  const PixelRect box = NonEmptyRect(rgba, width, height);
  std::vector<std::vector<float>> received(n);
  for (int d = 1; d < n; ++d)
  {
    const int to = (rank + d) % n, from = (rank - d + n) % n;
    const std::vector<float> out = Pack(rgba, width, box.Intersect(band(to)));
    stats.BytesSent += static_cast<std::int64_t>(out.size() * sizeof(float));
    ++stats.Messages;
    Exchange(t, stats, to, out, from, received[from], 500 + d);
  }
  received[rank] = Pack(rgba, width, box.Intersect(band(rank)));
  // Front to back over this band.
  std::vector<float> result(rgba.size(), 0.0f);
  for (int q : VisibilityOrder(lowerInFront))
  {
    Blend(result, width, received[q], false);
  }
  rgba.swap(result);
  std::vector<int> owners(n);
  std::vector<PixelRect> regions(n);
  for (int q = 0; q < n; ++q)
  {
    owners[q] = q;
    regions[q] = band(q);
  }
  Gather(t, owners, regions, root, NonEmptyRect(rgba, width, height), width, height, rgba, stats);
}

} // namespace vtkparc
