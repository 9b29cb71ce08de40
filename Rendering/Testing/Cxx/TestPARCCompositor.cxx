// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
// The compositing schedules with simulated ranks (one thread each, messages through
// mailboxes): binary swap for every N from 1 to 9 (powers of two and not), direct send and
// the pipeline, against a serial "over" in visibility order, for parallel and perspective
// orders, with empty slabs (the pipeline also with them left out of the chain) and any root;
// the pipeline's depth channel against the nearest depth; the pipeline's schedule.
#include "vtkPARCCompositor.h"

#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <limits>
#include <map>
#include <mutex>
#include <random>
#include <thread>
#include <tuple>
#include <vector>

namespace
{
int Failures = 0;

class Mailboxes
{
public:
  void Post(int from, int to, int tag, const std::vector<float>& m)
  {
    std::lock_guard<std::mutex> lock(this->Mutex);
    this->Boxes[std::make_tuple(from, to, tag)].push_back(m);
    this->Changed.notify_all();
  }
  std::vector<float> Take(int from, int to, int tag)
  {
    std::unique_lock<std::mutex> lock(this->Mutex);
    auto& q = this->Boxes[std::make_tuple(from, to, tag)];
    this->Changed.wait(lock, [&] { return !q.empty(); });
    std::vector<float> m = std::move(q.front());
    q.pop_front();
    return m;
  }

private:
  std::mutex Mutex;
  std::condition_variable Changed;
  std::map<std::tuple<int, int, int>, std::deque<std::vector<float>>> Boxes;
};

class ThreadTransport : public vtkparc::Transport
{
public:
  ThreadTransport(Mailboxes& boxes, int rank, int size)
    : Boxes(boxes)
    , Rank(rank)
    , Size(size)
  {
  }
  int GetRank() const override { return this->Rank; }
  int GetSize() const override { return this->Size; }
  void SendReceive(int to, const std::vector<float>& out, int from, std::vector<float>& in, int tag) override
  {
    if (to >= 0)
    {
      this->Boxes.Post(this->Rank, to, tag, out);
    }
    if (from >= 0)
    {
      in = this->Boxes.Take(from, this->Rank, tag);
    }
  }

private:
  Mailboxes& Boxes;
  int Rank, Size;
};

// Piece q's image: premultiplied blobs in its own part of the screen (the perspective case
// needs pieces on either side of the eye's piece to cover disjoint pixels, as real slabs do).
std::vector<float> PieceImage(int q, int eye, int w, int h, bool empty, std::mt19937& rng)
{
  std::vector<float> img(4 * static_cast<std::size_t>(w) * h, 0.0f);
  if (empty)
  {
    return img;
  }
  std::uniform_real_distribution<float> u(0, 1);
  const int x0 = q < eye ? 0 : (q > eye ? w / 2 : 0), x1 = q < eye ? w / 2 : w;
  const int cx = x0 + static_cast<int>(u(rng) * (x1 - x0)), cy = static_cast<int>(u(rng) * h);
  const float r = 3 + 10 * u(rng);
  const float color[3] = { u(rng), u(rng), u(rng) };
  for (int y = 0; y < h; ++y)
  {
    for (int x = x0; x < x1; ++x)
    {
      const float d = std::sqrt(static_cast<float>((x - cx) * (x - cx) + (y - cy) * (y - cy)));
      const float a = d < r ? 0.7f * (1 - d / r) : 0.0f;
      float* p = &img[4 * (static_cast<std::size_t>(y) * w + x)];
      for (int c = 0; c < 3; ++c)
      {
        p[c] = a * color[c];
      }
      p[3] = a;
    }
  }
  return img;
}

void Check(vtkparc::CompositeMethod method, int n, int eye, bool parallelUp, int root, std::mt19937& rng)
{
  const int w = 37, h = 29;
  // The planes: below the eye's piece the upper side is in front, above it the lower side.
  std::vector<bool> lowerInFront(n - 1);
  for (int b = 0; b < n - 1; ++b)
  {
    lowerInFront[b] = eye < 0 ? parallelUp : b >= eye;
  }
  const int eyePiece = eye < 0 ? (parallelUp ? 0 : n - 1) : eye;
  std::vector<std::vector<float>> images(n);
  std::uniform_int_distribution<int> coin(0, 3);
  std::vector<bool> empty(n);
  const bool flagEmpty = coin(rng) < 2;
  for (int q = 0; q < n; ++q)
  {
    const bool e = coin(rng) == 0;
    images[q] = PieceImage(q, eye < 0 ? -1 : eyePiece, w, h, e, rng);
    empty[q] = e && flagEmpty;
  }
  // Serial reference: front to back in visibility order.
  std::vector<float> expected(images[0].size(), 0.0f);
  for (int q : vtkparc::VisibilityOrder(lowerInFront))
  {
    for (std::size_t p = 0; p < expected.size(); p += 4)
    {
      const float t = 1 - expected[p + 3];
      for (int c = 0; c < 4; ++c)
      {
        expected[p + c] += t * images[q][p + c];
      }
    }
  }
  Mailboxes boxes;
  std::vector<std::vector<float>> results = images;
  std::vector<std::thread> ranks;
  for (int r = 0; r < n; ++r)
  {
    ranks.emplace_back([&, r] {
      ThreadTransport t(boxes, r, n);
      vtkparc::CompositeStatistics stats;
      vtkparc::Composite(t, method, lowerInFront, w, h, results[r], root, stats, empty);
    });
  }
  for (auto& t : ranks)
  {
    t.join();
  }
  double err = 0;
  for (std::size_t p = 0; p < expected.size(); ++p)
  {
    err = std::max(err, static_cast<double>(std::fabs(expected[p] - results[root][p])));
  }
  if (err > 1e-5)
  {
    std::printf("FAIL %s n=%d eye=%d up=%d root=%d: max error %g\n",
      method == vtkparc::CompositeMethod::BinarySwap ? "binary swap"
        : method == vtkparc::CompositeMethod::DirectSend ? "direct send" : "pipeline",
      n, eye, parallelUp, root, err);
    ++Failures;
  }
}
} // anonymous namespace

int TestPARCCompositor(int, char*[])
{
  std::mt19937 rng(5);
  for (auto method : { vtkparc::CompositeMethod::BinarySwap, vtkparc::CompositeMethod::DirectSend,
         vtkparc::CompositeMethod::Pipeline })
  {
    for (int n = 1; n <= 9; ++n)
    {
      for (int trial = 0; trial < 4; ++trial)
      {
        const int root = trial == 3 ? n - 1 : 0;
        Check(method, n, -1, true, root, rng);                 // parallel, looking up the axis
        Check(method, n, -1, false, root, rng);                // parallel, looking down
        Check(method, n, static_cast<int>(rng() % n), true, root, rng); // perspective eye in a piece
      }
    }
  }
  // Empty images cost a header only.
  Mailboxes boxes;
  std::vector<std::thread> ranks;
  std::vector<vtkparc::CompositeStatistics> stats(4);
  for (int r = 0; r < 4; ++r)
  {
    ranks.emplace_back([&, r] {
      ThreadTransport t(boxes, r, 4);
      std::vector<float> img(4 * 64 * 64, 0.0f);
      vtkparc::Composite(t, vtkparc::CompositeMethod::BinarySwap, { true, true, true }, 64, 64, img, 0, stats[r]);
    });
  }
  for (auto& t : ranks)
  {
    t.join();
  }
  long long bytes = 0;
  for (const auto& s : stats)
  {
    bytes += s.BytesSent;
  }
  if (bytes > 4 * 16 * 8)
  {
    std::printf("FAIL empty images sent %lld bytes\n", bytes);
    ++Failures;
  }

  // The pipeline's schedule: back to front, empty pieces left out, the result to the root.
  {
    // Perspective eye in piece 2 of 5: front to back 2 1 0 3 4; piece 3 empty.
    const auto s = vtkparc::MakePipelineSchedule({ false, false, true, true }, { false, false, false, true, false }, 1);
    const std::vector<int> expected = { 4, 0, 1, 2 };
    if (s.BackToFront != expected || s.Previous(4) != -1 || s.Next(4) != 0 || s.Previous(0) != 4 ||
      s.Next(2) != 1 || s.FinalSender() != 2 || s.Next(3) != -1 || s.Previous(3) != -1 || s.Next(1) != 2)
    {
      std::printf("FAIL pipeline schedule\n");
      ++Failures;
    }
    const auto front = vtkparc::MakePipelineSchedule({ true, true }, {}, 0); // front to back 0 1 2
    if (front.FinalSender() != -1 || front.Next(0) != -1 || front.Previous(0) != 1)
    {
      std::printf("FAIL pipeline schedule with the root in front\n");
      ++Failures;
    }
  }

  // The pipeline carries the depth: the nearest over the pieces, +inf where none drew; the
  // rank behind everything sends one message and returns before anyone receives it.
  for (int n = 2; n <= 6; ++n)
  {
    const int w = 23, h = 17;
    std::vector<bool> lowerInFront(n - 1, true);
    std::vector<std::vector<float>> rgba(n), depth(n);
    std::vector<float> nearest(static_cast<std::size_t>(w) * h, std::numeric_limits<float>::infinity());
    for (int q = 0; q < n; ++q)
    {
      rgba[q] = PieceImage(q, -1, w, h, q == 1, rng);
      depth[q].assign(static_cast<std::size_t>(w) * h, std::numeric_limits<float>::infinity());
      for (std::size_t p = 0; p < depth[q].size(); ++p)
      {
        if (rgba[q][4 * p + 3] > 0)
        {
          depth[q][p] = static_cast<float>(10 + q) + 0.01f * static_cast<float>(p % 7);
          nearest[p] = std::min(nearest[p], depth[q][p]);
        }
      }
    }
    Mailboxes boxes;
    std::vector<std::thread> ranks;
    const int root = n / 2;
    for (int r = 0; r < n; ++r)
    {
      ranks.emplace_back([&, r] {
        ThreadTransport t(boxes, r, n);
        vtkparc::CompositeStatistics stats;
        const auto s = vtkparc::MakePipelineSchedule(lowerInFront, {}, root);
        vtkparc::PipelineStep(t, s, w, h, rgba[r], &depth[r], 700, stats);
        vtkparc::PipelineFinish(t, s, w, h, rgba[r], &depth[r], 700);
        if (r == n - 1 && stats.Messages != 1)
        {
          std::printf("FAIL the back rank sent %d messages\n", stats.Messages);
          ++Failures;
        }
      });
    }
    for (auto& t : ranks)
    {
      t.join();
    }
    for (std::size_t p = 0; p < nearest.size(); ++p)
    {
      if (depth[root][p] != nearest[p])
      {
        std::printf("FAIL pipeline depth n=%d pixel %zu: %g, expected %g\n", n, p, depth[root][p], nearest[p]);
        ++Failures;
        break;
      }
    }
  }
  std::printf("%d failures\n", Failures);
  return Failures == 0 ? 0 : 1;
}
