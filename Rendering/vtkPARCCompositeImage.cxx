// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
#include "vtkPARCCompositeImage.h"

#include "vtkPARCCompositeTags.h"

#include <algorithm>
#include <chrono>
#include <stdexcept>

namespace vtkparc
{
namespace
{
// The one place where a sent message is counted.
void CountSent(CompositeStatistics& stats, const std::vector<float>& out)
{
  stats.BytesSent += static_cast<std::int64_t>(out.size() * sizeof(float));
  ++stats.Messages;
}

double SecondsSince(std::chrono::steady_clock::time_point start)
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}
} // anonymous namespace

// Every message goes through here or PostMessage: the time spent in the transport (waiting for
// the peer, and the copy) is counted apart from the blending.
void Exchange(Transport& t, CompositeStatistics& stats, int to, const std::vector<float>& out,
  int from, std::vector<float>& in, int tag)
{
  if (to >= 0)
  {
    CountSent(stats, out);
  }
  const auto start = std::chrono::steady_clock::now();
  t.SendReceive(to, out, from, in, tag);
  stats.TransportSeconds += SecondsSince(start);
}

void PostMessage(
  Transport& t, CompositeStatistics& stats, int to, std::vector<float>&& out, int tag)
{
  CountSent(stats, out);
  const auto start = std::chrono::steady_clock::now();
  t.Post(to, std::move(out), tag);
  stats.TransportSeconds += SecondsSince(start);
}

PixelRect MessageRect(const std::vector<float>& m)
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
void BlendMessage(
  std::vector<float>& rgba, int width, const std::vector<float>& m, bool messageInFront)
{
  const PixelRect r = MessageRect(m);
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

void CopyMessage(std::vector<float>& rgba, int width, const std::vector<float>& m)
{
  const PixelRect r = MessageRect(m);
  const float* src = m.data() + HeaderSize;
  for (int y = r.Y0; y < r.Y1; ++y)
  {
    std::copy(
      src, src + 4 * (r.X1 - r.X0), &rgba[4 * (static_cast<std::size_t>(y) * width + r.X0)]);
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
void GatherRegions(Transport& t, const std::vector<int>& owners,
  const std::vector<PixelRect>& regions, int gatherer, const PixelRect& box, int width, int height,
  std::vector<float>& rgba, CompositeStatistics& stats, CompositeBuffers& buffers)
{
  const int rank = t.GetRank();
  std::vector<float>& in = buffers.Incoming;
  std::vector<float>& out = buffers.Outgoing;
  if (rank == gatherer)
  {
    std::vector<float>& image = buffers.Image;
    image.assign(4 * static_cast<std::size_t>(width) * height, 0.0f);
    for (std::size_t k = 0; k < owners.size(); ++k)
    {
      if (owners[k] == rank)
      {
        PackRect(rgba, nullptr, width, box.Intersect(regions[k]), out);
        CopyMessage(image, width, out);
        continue;
      }
      Exchange(t, stats, -1, {}, owners[k], in, Tags::GatherBands);
      CopyMessage(image, width, in);
    }
    rgba.swap(image);
    return;
  }
  for (std::size_t k = 0; k < owners.size(); ++k)
  {
    if (owners[k] == rank)
    {
      PackRect(rgba, nullptr, width, box.Intersect(regions[k]), out);
      Exchange(t, stats, gatherer, out, -1, in, Tags::GatherBands);
    }
  }
}

// The rectangle, then per pixel RGBA (and the depth when it travels too).
void PackRect(const std::vector<float>& rgba, const std::vector<float>* depth, int width,
  const PixelRect& r, std::vector<float>& m)
{
  m.assign(HeaderSize, 0.0f);
  if (r.IsEmpty())
  {
    return;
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
}

// This rank's pixels over the message's (which lie behind them); depth: the nearer one.
void BlendMessageBehind(
  std::vector<float>& rgba, std::vector<float>* depth, int width, const std::vector<float>& m)
{
  const PixelRect r = MessageRect(m);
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

} // namespace vtkparc
