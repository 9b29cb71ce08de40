// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
// The compositing schedules with simulated ranks (one thread each, messages through
// mailboxes): binary swap for every N from 1 to 9 (powers of two and not), direct send and
// the pipeline, against a serial "over" in visibility order, for parallel and perspective
// orders, with empty slabs (the pipeline also with them left out of the chain) and any root;
// the pipeline's depth channel against the nearest depth; the pipeline's schedule. The message
// tags: distinct, within MPI's guaranteed tag range for any N, and the ones the schedules really
// use are the ones they declare. Buffers kept across frames give bitwise the fresh result.
#include "vtkPARCCompositeImage.h"
#include "vtkPARCCompositeTags.h"
#include "vtkPARCCompositor.h"

#include <algorithm>

#include <cmath>
#include <condition_variable>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <deque>
#include <limits>
#include <map>
#include <mutex>
#include <random>
#include <set>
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
    this->Tags.insert(tag);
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
  /// Every tag a message was sent under.
  std::set<int> UsedTags()
  {
    std::lock_guard<std::mutex> lock(this->Mutex);
    return this->Tags;
  }

private:
  std::mutex Mutex;
  std::condition_variable Changed;
  std::map<std::tuple<int, int, int>, std::deque<std::vector<float>>> Boxes;
  std::set<int> Tags;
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
  void SendReceive(
    int to, const std::vector<float>& out, int from, std::vector<float>& in, int tag) override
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

const char* NameOf(vtkparc::CompositeMethod method)
{
  return vtkparc::GetCompositeMethodTraits(method).Name;
}

// The tags sent under are among those the method declares for n ranks.
void CheckUsedTags(Mailboxes& boxes, vtkparc::CompositeMethod method, int n)
{
  const std::vector<int> declared = vtkparc::CompositeMessageTags(method, n);
  for (int tag : boxes.UsedTags())
  {
    if (std::find(declared.begin(), declared.end(), tag) == declared.end())
    {
      std::printf(
        "FAIL %s n=%d sent under tag %d, which it does not declare\n", NameOf(method), n, tag);
      ++Failures;
    }
  }
}

void Check(
  vtkparc::CompositeMethod method, int n, int eye, bool parallelUp, int root, std::mt19937& rng)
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
    ranks.emplace_back(
      [&, r]
      {
        ThreadTransport t(boxes, r, n);
        vtkparc::CompositeStatistics stats;
        vtkparc::Composite(t, method, lowerInFront, w, h, results[r], root, stats, empty);
      });
  }
  for (auto& t : ranks)
  {
    t.join();
  }
  CheckUsedTags(boxes, method, n);
  double err = 0;
  for (std::size_t p = 0; p < expected.size(); ++p)
  {
    err = std::max(err, static_cast<double>(std::fabs(expected[p] - results[root][p])));
  }
  if (err > 1e-5)
  {
    std::printf("FAIL %s n=%d eye=%d up=%d root=%d: max error %g\n", NameOf(method), n, eye,
      parallelUp, root, err);
    ++Failures;
  }
}
const vtkparc::CompositeMethod AllMethods[] = { vtkparc::CompositeMethod::BinarySwap,
  vtkparc::CompositeMethod::DirectSend, vtkparc::CompositeMethod::Pipeline };

// Every tag distinct (as MPI sees them: float-message tag t is 2t and 2t + 1), above VTK's own,
// and below the guaranteed MPI_TAG_UB for every method and every N up to 4096.
void CheckTags()
{
  const std::vector<int> floatTags = vtkparc::Tags::FloatMessageTags();
  const std::vector<int> mpiTags = vtkparc::Tags::MPITags();
  const std::set<int> distinctFloat(floatTags.begin(), floatTags.end());
  const std::set<int> distinctMPI(mpiTags.begin(), mpiTags.end());
  if (distinctFloat.size() != floatTags.size() || distinctMPI.size() != mpiTags.size())
  {
    std::printf("FAIL message tags collide\n");
    ++Failures;
  }
  for (int tag : mpiTags)
  {
    if (tag <= vtkparc::Tags::VTKReservedTagMax || tag >= vtkparc::Tags::MPITagUpperBound)
    {
      std::printf("FAIL MPI tag %d outside (%d, %d)\n", tag, vtkparc::Tags::VTKReservedTagMax,
        vtkparc::Tags::MPITagUpperBound);
      ++Failures;
    }
  }
  // The mapper's own tags are in the lists.
  for (int tag :
    { vtkparc::Tags::PipelineImage, vtkparc::Tags::PipelineResult(vtkparc::Tags::PipelineImage) })
  {
    if (!distinctFloat.count(tag))
    {
      std::printf("FAIL the mapper's pipeline tag %d is not listed\n", tag);
      ++Failures;
    }
  }
  for (int tag : { vtkparc::Tags::FrameKey, vtkparc::Tags::PipelineStatistics })
  {
    if (!distinctMPI.count(tag))
    {
      std::printf("FAIL the mapper's tag %d is not listed\n", tag);
      ++Failures;
    }
  }
  int largest = 0;
  for (auto method : AllMethods)
  {
    for (int n = 1; n <= 4096; ++n)
    {
      for (int tag : vtkparc::CompositeMessageTags(method, n))
      {
        largest = std::max(largest, tag);
        if (!distinctFloat.count(tag) || 2 * tag + 1 >= vtkparc::Tags::MPITagUpperBound)
        {
          std::printf("FAIL %s n=%d uses tag %d (unlisted, or 2t + 1 >= %d)\n", NameOf(method), n,
            tag, vtkparc::Tags::MPITagUpperBound);
          ++Failures;
          n = 4096;
          break;
        }
      }
    }
  }
  if (2 * largest + 1 >= vtkparc::Tags::MPITagUpperBound || largest <= 0)
  {
    std::printf("FAIL largest compositing tag %d\n", largest);
    ++Failures;
  }
}

struct FrameResult
{
  std::vector<float> RGBA;
  std::int64_t BytesSent = 0;
  int Messages = 0;
};

// One Composite on n thread ranks; `buffers` (one per rank) or fresh ones.
FrameResult RunFrame(vtkparc::CompositeMethod method, const std::vector<bool>& lowerInFront, int w,
  int h, std::vector<std::vector<float>> images, int root, const std::vector<bool>& empty,
  std::vector<vtkparc::CompositeBuffers>* buffers)
{
  const int n = static_cast<int>(images.size());
  Mailboxes boxes;
  std::vector<vtkparc::CompositeStatistics> stats(n);
  std::vector<std::thread> ranks;
  for (int r = 0; r < n; ++r)
  {
    ranks.emplace_back(
      [&, r]
      {
        ThreadTransport t(boxes, r, n);
        if (buffers)
        {
          vtkparc::Composite(
            t, method, lowerInFront, w, h, images[r], root, stats[r], empty, (*buffers)[r]);
        }
        else
        {
          vtkparc::Composite(t, method, lowerInFront, w, h, images[r], root, stats[r], empty);
        }
      });
  }
  for (auto& t : ranks)
  {
    t.join();
  }
  FrameResult result;
  result.RGBA = images[root];
  for (const auto& s : stats)
  {
    result.BytesSent += s.BytesSent;
    result.Messages += s.Messages;
  }
  return result;
}

// Buffers that went through one frame (another size, other images) give the second frame
// bitwise the result, and the statistics, of fresh buffers.
void CheckReusedBuffers(std::mt19937& rng)
{
  for (auto method : AllMethods)
  {
    for (int n : { 2, 3, 5, 8 })
    {
      std::vector<vtkparc::CompositeBuffers> buffers(n);
      std::vector<bool> empty(n, false);
      empty[n / 2] = true;
      FrameResult reused, fresh;
      int w = 0, h = 0;
      for (int frame = 0; frame < 2; ++frame)
      {
        w = frame == 0 ? 45 : 37;
        h = frame == 0 ? 33 : 29;
        const int eye = static_cast<int>(rng() % n);
        std::vector<bool> lowerInFront(n - 1);
        for (int b = 0; b < n - 1; ++b)
        {
          lowerInFront[b] = b >= eye;
        }
        std::vector<std::vector<float>> images(n);
        for (int q = 0; q < n; ++q)
        {
          images[q] = PieceImage(q, eye, w, h, empty[q], rng);
        }
        const int root = frame == 0 ? 0 : n - 1;
        reused = RunFrame(method, lowerInFront, w, h, images, root, empty, &buffers);
        if (frame == 1)
        {
          fresh = RunFrame(method, lowerInFront, w, h, images, root, empty, nullptr);
        }
      }
      if (reused.RGBA.size() != fresh.RGBA.size() ||
        !std::equal(reused.RGBA.begin(), reused.RGBA.end(), fresh.RGBA.begin(),
          [](float a, float b) { return std::memcmp(&a, &b, sizeof(float)) == 0; }) ||
        reused.BytesSent != fresh.BytesSent || reused.Messages != fresh.Messages)
      {
        std::printf(
          "FAIL %s n=%d: reused buffers differ from fresh ones (%dx%d)\n", NameOf(method), n, w, h);
        ++Failures;
      }
    }
  }
}
} // anonymous namespace

int TestPARCCompositor(int, char*[])
{
  std::mt19937 rng(5);
  for (auto method : AllMethods)
  {
    for (int n = 1; n <= 9; ++n)
    {
      for (int trial = 0; trial < 4; ++trial)
      {
        const int root = trial == 3 ? n - 1 : 0;
        Check(method, n, -1, true, root, rng);  // parallel, looking up the axis
        Check(method, n, -1, false, root, rng); // parallel, looking down
        Check(
          method, n, static_cast<int>(rng() % n), true, root, rng); // perspective eye in a piece
      }
    }
  }
  // Larger N: the tags stay those declared (direct send's do not grow with N).
  Check(vtkparc::CompositeMethod::DirectSend, 64, -1, true, 0, rng);
  Check(vtkparc::CompositeMethod::DirectSend, 33, 7, true, 32, rng);
  Check(vtkparc::CompositeMethod::BinarySwap, 37, 5, true, 36, rng);
  Check(vtkparc::CompositeMethod::BinarySwap, 64, -1, false, 1, rng);
  Check(vtkparc::CompositeMethod::Pipeline, 40, 11, true, 3, rng);
  CheckTags();
  CheckReusedBuffers(rng);

  // Empty images cost a header only.
  Mailboxes boxes;
  std::vector<std::thread> ranks;
  std::vector<vtkparc::CompositeStatistics> stats(4);
  for (int r = 0; r < 4; ++r)
  {
    ranks.emplace_back(
      [&, r]
      {
        ThreadTransport t(boxes, r, 4);
        std::vector<float> img(4 * 64 * 64, 0.0f);
        vtkparc::Composite(
          t, vtkparc::CompositeMethod::BinarySwap, { true, true, true }, 64, 64, img, 0, stats[r]);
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
    const auto s = vtkparc::MakePipelineSchedule(
      { false, false, true, true }, { false, false, false, true, false }, 1);
    const std::vector<int> expected = { 4, 0, 1, 2 };
    if (s.BackToFront != expected || s.Previous(4) != -1 || s.Next(4) != 0 || s.Previous(0) != 4 ||
      s.Next(2) != 1 || s.FinalSender() != 2 || s.Next(3) != -1 || s.Previous(3) != -1 ||
      s.Next(1) != 2)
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
    std::vector<float> nearest(
      static_cast<std::size_t>(w) * h, std::numeric_limits<float>::infinity());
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
    // With buffers kept over two frames (the first one on other images) as well.
    std::vector<std::vector<float>> rgbaReused = rgba, depthReused = depth;
    for (int r = 0; r < n; ++r)
    {
      ranks.emplace_back(
        [&, r]
        {
          ThreadTransport t(boxes, r, n);
          vtkparc::CompositeStatistics stats;
          const auto s = vtkparc::MakePipelineSchedule(lowerInFront, {}, root);
          vtkparc::PipelineStep(
            t, s, w, h, rgba[r], &depth[r], vtkparc::Tags::PipelineImage, stats);
          vtkparc::PipelineFinish(t, s, w, h, rgba[r], &depth[r], vtkparc::Tags::PipelineImage);
          if (r == n - 1 && stats.Messages != 1)
          {
            std::printf("FAIL the back rank sent %d messages\n", stats.Messages);
            ++Failures;
          }
          vtkparc::CompositeBuffers buffers;
          for (int frame = 0; frame < 2; ++frame)
          {
            std::vector<float> image = rgbaReused[r], distance = depthReused[r];
            if (frame == 0)
            {
              std::reverse(image.begin(), image.end());
              std::reverse(distance.begin(), distance.end());
            }
            vtkparc::CompositeStatistics reusedStats;
            vtkparc::PipelineStep(
              t, s, w, h, image, &distance, vtkparc::Tags::PipelineImage, reusedStats, buffers);
            vtkparc::PipelineFinish(
              t, s, w, h, image, &distance, vtkparc::Tags::PipelineImage, &reusedStats, buffers);
            if (frame == 1)
            {
              rgbaReused[r].swap(image);
              depthReused[r].swap(distance);
            }
          }
        });
    }
    for (auto& t : ranks)
    {
      t.join();
    }
    if (std::memcmp(
          rgbaReused[root].data(), rgba[root].data(), rgba[root].size() * sizeof(float)) != 0 ||
      std::memcmp(
        depthReused[root].data(), depth[root].data(), depth[root].size() * sizeof(float)) != 0)
    {
      std::printf("FAIL pipeline n=%d: buffers reused over two frames differ from fresh ones\n", n);
      ++Failures;
    }
    for (std::size_t p = 0; p < nearest.size(); ++p)
    {
      if (depth[root][p] != nearest[p])
      {
        std::printf("FAIL pipeline depth n=%d pixel %zu: %g, expected %g\n", n, p, depth[root][p],
          nearest[p]);
        ++Failures;
        break;
      }
    }
  }
  std::printf("%d failures\n", Failures);
  return Failures == 0 ? 0 : 1;
}
