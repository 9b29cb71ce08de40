// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
#include "vtkPARCCompositor.h"

#include <algorithm>
#include <chrono>
#include <limits>
#include <stdexcept>

namespace vtkparc
{
namespace
{
constexpr int HeaderSize = 4;

// Every message goes through here: the time spent in the transport (waiting for the peer,
// and the copy) is counted apart from the blending.
void Exchange(Transport& t, CompositeStatistics& stats, int to, const std::vector<float>& out, int from,
  std::vector<float>& in, int tag)
{
  const auto start = std::chrono::steady_clock::now();
  t.SendReceive(to, out, from, in, tag);
  stats.TransportSeconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Declared here, defined with the pipeline below.
std::vector<float> PackPixels(
  const std::vector<float>& rgba, const std::vector<float>* depth, int width, const PixelRect& r);

// A message: the rectangle, then its RGBA pixels row by row.
std::vector<float> Pack(const std::vector<float>& rgba, int width, const PixelRect& r)
{
  return PackPixels(rgba, nullptr, width, r);
}

PixelRect RectOf(const std::vector<float>& m)
{
  PixelRect r;
  if (m.size() >= HeaderSize)
  {
    r.X0 = static_cast<int>(m[0]);
    r.X1 = static_cast<int>(m[1]);
    r.Y0 = static_cast<int>(m[2]);
    r.Y1 = static_cast<int>(m[3]);
  }
  return r;
}

// dst = front over back, where the message is `front` (messageInFront) or `back`.
void Blend(std::vector<float>& rgba, int width, const std::vector<float>& m, bool messageInFront)
{
  const PixelRect r = RectOf(m);
  if (r.IsEmpty())
  {
    return;
  }
  if (m.size() != HeaderSize + 4 * static_cast<std::size_t>(r.X1 - r.X0) * (r.Y1 - r.Y0))
  {
    throw std::invalid_argument("vtkparc: composite message has the wrong size");
  }
  const float* src = m.data() + HeaderSize;
  for (int y = r.Y0; y < r.Y1; ++y)
  {
    float* dst = &rgba[4 * (static_cast<std::size_t>(y) * width + r.X0)];
    for (int x = r.X0; x < r.X1; ++x, dst += 4, src += 4)
    {
      if (messageInFront)
      {
        const float t = 1.0f - src[3];
        for (int c = 0; c < 4; ++c)
        {
          dst[c] = src[c] + t * dst[c];
        }
      }
      else
      {
        const float t = 1.0f - dst[3];
        for (int c = 0; c < 4; ++c)
        {
          dst[c] += t * src[c];
        }
      }
    }
  }
}

void Copy(std::vector<float>& rgba, int width, const std::vector<float>& m)
{
  const PixelRect r = RectOf(m);
  const float* src = m.data() + HeaderSize;
  for (int y = r.Y0; y < r.Y1; ++y)
  {
    std::copy(src, src + 4 * (r.X1 - r.X0), &rgba[4 * (static_cast<std::size_t>(y) * width + r.X0)]);
    src += 4 * (r.X1 - r.X0);
  }
}

PixelRect Rows(int width, int y0, int y1)
{
  PixelRect r;
  r.X0 = 0;
  r.X1 = width;
  r.Y0 = y0;
  r.Y1 = y1;
  return r;
}

// Send this rank's region to `gatherer`, or (on the gatherer) assemble everyone's regions.
void Gather(Transport& t, const std::vector<int>& owners, const std::vector<PixelRect>& regions, int gatherer,
  const PixelRect& box, int width, int height, std::vector<float>& rgba, CompositeStatistics& stats)
{
  const int rank = t.GetRank();
  std::vector<float> in;
  if (rank == gatherer)
  {
    std::vector<float> image(4 * static_cast<std::size_t>(width) * height, 0.0f);
    for (std::size_t k = 0; k < owners.size(); ++k)
    {
      if (owners[k] == rank)
      {
        Copy(image, width, Pack(rgba, width, box.Intersect(regions[k])));
        continue;
      }
      Exchange(t, stats, -1, {}, owners[k], in, 301);
      Copy(image, width, in);
    }
    rgba.swap(image);
    return;
  }
  for (std::size_t k = 0; k < owners.size(); ++k)
  {
    if (owners[k] == rank)
    {
      const std::vector<float> out = Pack(rgba, width, box.Intersect(regions[k]));
      stats.BytesSent += static_cast<std::int64_t>(out.size() * sizeof(float));
      ++stats.Messages;
      Exchange(t, stats, gatherer, out, -1, in, 301);
    }
  }
}

void BinarySwap(Transport& t, const std::vector<bool>& lowerInFront, int width, int height, std::vector<float>& rgba,
  int root, CompositeStatistics& stats)
{
  const int n = t.GetSize(), rank = t.GetRank();
  int p2 = 1;
  while (2 * p2 <= n)
  {
    p2 *= 2;
  }
  const int extra = n - p2;
  PixelRect box = NonEmptyRect(rgba, width, height);
  std::vector<float> in;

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
      const std::vector<float> out = Pack(rgba, width, box);
      stats.BytesSent += static_cast<std::int64_t>(out.size() * sizeof(float));
      ++stats.Messages;
      Exchange(t, stats, rank - 1, out, -1, in, 101);
    }
    else
    {
      Exchange(t, stats, -1, {}, rank + 1, in, 101);
      // The plane between pieces rank and rank + 1: is this (lower) rank in front?
      Blend(rgba, width, in, !lowerInFront[rank]);
      box = box.Union(RectOf(in));
    }
  }

  const auto it = std::find(active.begin(), active.end(), rank);
  const int me = it == active.end() ? -1 : static_cast<int>(it - active.begin());
  PixelRect region = Rows(width, 0, height);
  if (me >= 0)
  {
    for (int bit = 1; bit < p2; bit <<= 1)
    {
      const int partner = active[me ^ bit];
      const bool lowerHalf = (me & bit) == 0;
      const int mid = region.Y0 + (region.Y1 - region.Y0) / 2;
      const PixelRect keep = lowerHalf ? Rows(width, region.Y0, mid) : Rows(width, mid, region.Y1);
      const PixelRect give = lowerHalf ? Rows(width, mid, region.Y1) : Rows(width, region.Y0, mid);
      const std::vector<float> out = Pack(rgba, width, box.Intersect(give));
      stats.BytesSent += static_cast<std::int64_t>(out.size() * sizeof(float));
      ++stats.Messages;
      Exchange(t, stats, partner, out, partner, in, 200 + bit);
      // The two halves of this block of 2 * bit active ranks meet after the lower half's last piece.
      const int lowerEnd = (me & ~(2 * bit - 1)) + bit - 1;
      const bool lowerFront = lowerInFront[pieceHi[lowerEnd]];
      Blend(rgba, width, in, lowerHalf != lowerFront);
      box = box.Intersect(keep).Union(RectOf(in));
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
    Gather(t, active, regions, gatherer, box, width, height, rgba, stats);
  }
  if (!rootActive)
  {
    // Hand the assembled image on to the root (a folded-away rank).
    if (rank == gatherer)
    {
      const std::vector<float> out = Pack(rgba, width, Rows(width, 0, height));
      stats.BytesSent += static_cast<std::int64_t>(out.size() * sizeof(float));
      ++stats.Messages;
      Exchange(t, stats, root, out, -1, in, 401);
    }
    else if (rank == root)
    {
      Exchange(t, stats, -1, {}, gatherer, in, 401);
      std::fill(rgba.begin(), rgba.end(), 0.0f);
      Copy(rgba, width, in);
    }
  }
}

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

// Pipeline messages: the rectangle, then per pixel RGBA (and the depth when it travels too).
std::vector<float> PackPixels(
  const std::vector<float>& rgba, const std::vector<float>* depth, int width, const PixelRect& r)
{
  std::vector<float> m(HeaderSize, 0.0f);
  if (r.IsEmpty())
  {
    return m;
  }
  m[0] = static_cast<float>(r.X0);
  m[1] = static_cast<float>(r.X1);
  m[2] = static_cast<float>(r.Y0);
  m[3] = static_cast<float>(r.Y1);
  const std::size_t channels = depth ? 5 : 4;
  m.resize(HeaderSize + channels * static_cast<std::size_t>(r.X1 - r.X0) * (r.Y1 - r.Y0));
  float* out = m.data() + HeaderSize;
  for (int y = r.Y0; y < r.Y1; ++y)
  {
    for (int x = r.X0; x < r.X1; ++x)
    {
      const std::size_t p = static_cast<std::size_t>(y) * width + x;
      std::copy(&rgba[4 * p], &rgba[4 * p] + 4, out);
      if (depth)
      {
        out[4] = (*depth)[p];
      }
      out += channels;
    }
  }
  return m;
}

// This rank's pixels over the message's (which lie behind them); depth: the nearer one.
void UnderPixels(std::vector<float>& rgba, std::vector<float>* depth, int width, const std::vector<float>& m)
{
  const PixelRect r = RectOf(m);
  if (r.IsEmpty())
  {
    return;
  }
  const std::size_t channels = depth ? 5 : 4;
  if (m.size() != HeaderSize + channels * static_cast<std::size_t>(r.X1 - r.X0) * (r.Y1 - r.Y0))
  {
    throw std::invalid_argument("vtkparc: pipeline message has the wrong size");
  }
  const float* src = m.data() + HeaderSize;
  for (int y = r.Y0; y < r.Y1; ++y)
  {
    for (int x = r.X0; x < r.X1; ++x, src += channels)
    {
      const std::size_t p = static_cast<std::size_t>(y) * width + x;
      float* dst = &rgba[4 * p];
      const float t = 1.0f - dst[3];
      for (int c = 0; c < 4; ++c)
      {
        dst[c] += t * src[c];
      }
      if (depth)
      {
        (*depth)[p] = std::min((*depth)[p], src[4]);
      }
    }
  }
}

void Pipeline(Transport& t, const std::vector<bool>& lowerInFront, const std::vector<bool>& emptyPieces, int width,
  int height, std::vector<float>& rgba, int root, CompositeStatistics& stats)
{
  const PipelineSchedule schedule = MakePipelineSchedule(lowerInFront, emptyPieces, root);
  PipelineStep(t, schedule, width, height, rgba, nullptr, 600, stats);
  PipelineFinish(t, schedule, width, height, rgba, nullptr, 600, &stats);
}
} // anonymous namespace

//------------------------------------------------------------------------------
int PipelineSchedule::Previous(int rank) const
{
  const auto it = std::find(this->BackToFront.begin(), this->BackToFront.end(), rank);
  return it == this->BackToFront.end() || it == this->BackToFront.begin() ? -1 : *(it - 1);
}

int PipelineSchedule::Next(int rank) const
{
  const auto it = std::find(this->BackToFront.begin(), this->BackToFront.end(), rank);
  if (it == this->BackToFront.end())
  {
    return -1;
  }
  if (it + 1 != this->BackToFront.end())
  {
    return *(it + 1);
  }
  return rank == this->Root ? -1 : this->Root;
}

int PipelineSchedule::FinalSender() const
{
  return this->BackToFront.empty() || this->BackToFront.back() == this->Root ? -1 : this->BackToFront.back();
}

PipelineSchedule MakePipelineSchedule(
  const std::vector<bool>& lowerInFront, const std::vector<bool>& emptyPieces, int root)
{
  PipelineSchedule schedule;
  schedule.Root = root;
  const std::vector<int> order = VisibilityOrder(lowerInFront);
  for (auto it = order.rbegin(); it != order.rend(); ++it)
  {
    if (static_cast<std::size_t>(*it) >= emptyPieces.size() || !emptyPieces[*it])
    {
      schedule.BackToFront.push_back(*it);
    }
  }
  return schedule;
}

void PipelineStep(Transport& t, const PipelineSchedule& schedule, int width, int height, std::vector<float>& rgba,
  std::vector<float>* depth, int tag, CompositeStatistics& stats)
{
  const int rank = t.GetRank();
  const int next = schedule.Next(rank);
  if (next < 0 && std::find(schedule.BackToFront.begin(), schedule.BackToFront.end(), rank) == schedule.BackToFront.end())
  {
    return;
  }
  if (rgba.size() != 4 * static_cast<std::size_t>(width) * height ||
    (depth && depth->size() != static_cast<std::size_t>(width) * height))
  {
    throw std::invalid_argument("vtkparc: bad image size for the pipeline");
  }
  PixelRect box = NonEmptyRect(rgba, width, height);
  const int previous = schedule.Previous(rank);
  if (previous >= 0)
  {
    std::vector<float> in;
    Exchange(t, stats, -1, {}, previous, in, tag);
    UnderPixels(rgba, depth, width, in);
    box = box.Union(RectOf(in));
  }
  if (next >= 0)
  {
    std::vector<float> out = PackPixels(rgba, depth, width, box);
    stats.BytesSent += static_cast<std::int64_t>(out.size() * sizeof(float));
    ++stats.Messages;
    // The result goes to the root under its own tag: the root may also be a link of the chain.
    const bool final = !schedule.BackToFront.empty() && schedule.BackToFront.back() == rank;
    t.Post(next, std::move(out), final ? tag + 1 : tag);
  }
}

void PipelineFinish(Transport& t, const PipelineSchedule& schedule, int width, int height, std::vector<float>& rgba,
  std::vector<float>* depth, int tag, CompositeStatistics* statistics)
{
  CompositeStatistics unused;
  CompositeStatistics& stats = statistics ? *statistics : unused;
  if (t.GetRank() != schedule.Root)
  {
    return;
  }
  const int from = schedule.FinalSender();
  if (from < 0 && !schedule.BackToFront.empty())
  {
    return; // the root is the front piece and holds the result
  }
  std::fill(rgba.begin(), rgba.end(), 0.0f);
  if (depth)
  {
    std::fill(depth->begin(), depth->end(), std::numeric_limits<float>::infinity());
  }
  if (from >= 0)
  {
    std::vector<float> in;
    Exchange(t, stats, -1, {}, from, in, tag + 1);
    UnderPixels(rgba, depth, width, in);
  }
}

//------------------------------------------------------------------------------
PixelRect PixelRect::Intersect(const PixelRect& o) const
{
  PixelRect r;
  r.X0 = std::max(this->X0, o.X0);
  r.X1 = std::min(this->X1, o.X1);
  r.Y0 = std::max(this->Y0, o.Y0);
  r.Y1 = std::min(this->Y1, o.Y1);
  return r.IsEmpty() ? PixelRect() : r;
}

PixelRect PixelRect::Union(const PixelRect& o) const
{
  if (this->IsEmpty())
  {
    return o;
  }
  if (o.IsEmpty())
  {
    return *this;
  }
  PixelRect r;
  r.X0 = std::min(this->X0, o.X0);
  r.X1 = std::max(this->X1, o.X1);
  r.Y0 = std::min(this->Y0, o.Y0);
  r.Y1 = std::max(this->Y1, o.Y1);
  return r;
}

//------------------------------------------------------------------------------
PixelRect NonEmptyRect(const std::vector<float>& rgba, int width, int height)
{
  PixelRect r;
  r.X0 = width;
  r.Y0 = height;
  for (int y = 0; y < height; ++y)
  {
    const float* row = &rgba[4 * static_cast<std::size_t>(y) * width];
    for (int x = 0; x < width; ++x)
    {
      const float* p = row + 4 * x;
      if (p[0] != 0 || p[1] != 0 || p[2] != 0 || p[3] != 0)
      {
        r.X0 = std::min(r.X0, x);
        r.X1 = std::max(r.X1, x + 1);
        r.Y0 = std::min(r.Y0, y);
        r.Y1 = std::max(r.Y1, y + 1);
      }
    }
  }
  return r.IsEmpty() ? PixelRect() : r;
}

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
    Pipeline(transport, lowerInFront, emptyPieces, width, height, rgba, root, statistics);
  }
  else
  {
    DirectSend(transport, lowerInFront, width, height, rgba, root, statistics);
  }
}

} // namespace vtkparc
