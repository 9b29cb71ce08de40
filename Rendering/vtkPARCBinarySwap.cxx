// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
#include "vtkPARCBinarySwap.h"

#include "vtkPARCCompositeImage.h"
#include "vtkPARCCompositeTags.h"

#include <algorithm>

namespace vtkparc
{
void BinarySwap(Transport& t, const std::vector<bool>& lowerInFront, int width, int height,
  std::vector<float>& rgba, int root, CompositeStatistics& stats, CompositeBuffers& buffers)
{
  const int n = t.GetSize(), rank = t.GetRank();
  int p2 = 1;
  while (2 * p2 <= n)
  {
    p2 *= 2;
  }
  const int extra = n - p2;
  PixelRect box = NonEmptyRect(rgba, width, height);
  std::vector<float>& in = buffers.Incoming;
  std::vector<float>& out = buffers.Outgoing;

  // Fold: rank 2k + 1 hands its image to 2k (k < extra), leaving 2^k ranks, still contiguous.
  std::vector<int> active, pieceHi;
  for (int r = 0; r < n; ++r)
  {
    if (r < 2 * extra && r % 2 == 1)
    {
      continue;
    }
    active.push_back(r);
    pieceHi.push_back(r < 2 * extra ? r + 1 : r);
  }
  if (rank < 2 * extra)
  {
    if (rank % 2 == 1)
    {
      PackRect(rgba, nullptr, width, box, out);
      Exchange(t, stats, rank - 1, out, -1, in, Tags::BinarySwapFold);
    }
    else
    {
      Exchange(t, stats, -1, {}, rank + 1, in, Tags::BinarySwapFold);
      // The plane between pieces rank and rank + 1: is this (lower) rank in front?
      BlendMessage(rgba, width, in, !lowerInFront[rank]);
      box = box.Union(MessageRect(in));
    }
  }

  const auto it = std::find(active.begin(), active.end(), rank);
  const int me = it == active.end() ? -1 : static_cast<int>(it - active.begin());
  PixelRect region = Rows(width, 0, height);
  if (me >= 0)
  {
    // Each pair of partners meets in one round only; the round's tag is for reading traces.
    int round = 0;
    for (int bit = 1; bit < p2; bit <<= 1, ++round)
    {
      const int partner = active[me ^ bit];
      const bool lowerHalf = (me & bit) == 0;
      const int mid = region.Y0 + (region.Y1 - region.Y0) / 2;
      const PixelRect keep = lowerHalf ? Rows(width, region.Y0, mid) : Rows(width, mid, region.Y1);
      const PixelRect give = lowerHalf ? Rows(width, mid, region.Y1) : Rows(width, region.Y0, mid);
      PackRect(rgba, nullptr, width, box.Intersect(give), out);
      Exchange(t, stats, partner, out, partner, in, Tags::BinarySwapRound(round));
      // The two halves of this block of 2 * bit active ranks meet after the lower half's last
      // piece.
      const int lowerEnd = (me & ~(2 * bit - 1)) + bit - 1;
      const bool lowerFront = lowerInFront[pieceHi[lowerEnd]];
      BlendMessage(rgba, width, in, lowerHalf != lowerFront);
      box = box.Intersect(keep).Union(MessageRect(in));
      region = keep;
    }
  }

  // Every active rank now owns one band, fully composited: gather them. The gatherer is the
  // root if it is active, else the active rank folded into from the root's side.
  std::vector<PixelRect> regions(active.size());
  for (std::size_t k = 0; k < active.size(); ++k)
  {
    PixelRect r = Rows(width, 0, height);
    for (int bit = 1; bit < p2; bit <<= 1)
    {
      const int mid = r.Y0 + (r.Y1 - r.Y0) / 2;
      r = (static_cast<int>(k) & bit) == 0 ? Rows(width, r.Y0, mid) : Rows(width, mid, r.Y1);
    }
    regions[k] = r;
  }
  const bool rootActive = std::find(active.begin(), active.end(), root) != active.end();
  const int gatherer = rootActive ? root : root - 1;
  if (me >= 0)
  {
    GatherRegions(t, active, regions, gatherer, box, width, height, rgba, stats, buffers);
  }
  if (!rootActive)
  {
    // Hand the assembled image on to the root (a folded-away rank).
    if (rank == gatherer)
    {
      PackRect(rgba, nullptr, width, Rows(width, 0, height), out);
      Exchange(t, stats, root, out, -1, in, Tags::BinarySwapToRoot);
    }
    else if (rank == root)
    {
      Exchange(t, stats, -1, {}, gatherer, in, Tags::BinarySwapToRoot);
      std::fill(rgba.begin(), rgba.end(), 0.0f);
      CopyMessage(rgba, width, in);
    }
  }
}

//------------------------------------------------------------------------------
std::vector<int> BinarySwapTags(int ranks)
{
  std::vector<int> tags;
  int p2 = 1, rounds = 0;
  while (2 * p2 <= ranks)
  {
    p2 *= 2;
    ++rounds;
  }
  if (p2 < ranks)
  {
    tags.push_back(Tags::BinarySwapFold);
  }
  for (int round = 0; round < rounds; ++round)
  {
    tags.push_back(Tags::BinarySwapRound(round));
  }
  if (ranks > 1)
  {
    tags.push_back(Tags::GatherBands);
  }
  if (p2 < ranks)
  {
    tags.push_back(Tags::BinarySwapToRoot);
  }
  return tags;
}

} // namespace vtkparc
