// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
// The pre-integration table on its own (vtkPARCPreIntegration.h), without a window: a constant
// transfer function gives the plain corrected opacity everywhere, a constant segment the plain
// sample, seeded random transfer functions the brute-force integral of the segment (fine
// sub-steps of the 1D tables, with self-attenuation), and a segment is transparent exactly
// where the 1D opacity is zero along its ramp.
#include "PARCTestCheck.h"
#include "vtkPARCPreIntegration.h"

#include "vtkSMPTools.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

namespace
{
using namespace vtkparc;

// The 1D tables at table coordinate s, as the integrators look them up, in double.
double OpacityAt(const ClassificationTables& t, double s, double rgb[3])
{
  const int i = std::min(std::max(static_cast<int>(std::floor(s)), 0), t.Size - 2);
  const double f = s - i;
  for (int k = 0; k < 3; ++k)
  {
    rgb[k] = t.Color[3 * i + k] + f * (t.Color[3 * (i + 1) + k] - t.Color[3 * i + k]);
  }
  return std::min(1.0, std::max(0.0, t.Opacity[i] + f * (t.Opacity[i + 1] - t.Opacity[i])));
}

// The segment from `front` to `back` by brute force: `steps` sub-steps, each a plain sample
// corrected for its share of the step, composited front to back.
void BruteForce(const ClassificationTables& t, double exponent, double front, double back,
  int steps, double out[4])
{
  double C[3] = { 0, 0, 0 }, T = 1;
  for (int m = 0; m < steps; ++m)
  {
    double c[3];
    const double a = OpacityAt(t, front + (m + 0.5) / steps * (back - front), c);
    const double alpha = 1 - std::pow(1 - a, exponent / steps);
    for (int k = 0; k < 3; ++k)
    {
      C[k] += T * alpha * c[k];
    }
    T *= 1 - alpha;
  }
  out[0] = C[0];
  out[1] = C[1];
  out[2] = C[2];
  out[3] = 1 - T;
}

// A random piecewise-linear transfer function over `size` entries: 2-8 opacity nodes (some
// steep, some opaque, a transparent stretch), 2-5 colour nodes.
ClassificationTables RandomTables(int size, std::mt19937& rng)
{
  ClassificationTables t;
  t.ScalarMin = 0;
  t.ScalarMax = size - 1;
  t.Size = size;
  std::uniform_real_distribution<double> u(0, 1);
  auto piecewise = [&](int nodes, float* out, int stride, bool opacity)
  {
    std::vector<std::pair<double, double>> xy;
    for (int k = 0; k < nodes; ++k)
    {
      const double v = opacity ? (u(rng) < 0.3 ? 0.0 : (u(rng) < 0.15 ? 1.0 : u(rng))) : u(rng);
      xy.emplace_back(u(rng) * (size - 1), v);
    }
    if (opacity && u(rng) < 0.5)
    {
      const double x = u(rng) * (size - 3);
      xy.emplace_back(x, 0.0); // a steep ramp: two nodes one entry apart
      xy.emplace_back(x + 1, 0.5 + 0.5 * u(rng));
    }
    std::sort(xy.begin(), xy.end());
    for (int i = 0; i < size; ++i)
    {
      double v = xy.front().second;
      for (std::size_t k = 0; k + 1 < xy.size(); ++k)
      {
        if (i >= xy[k].first && i <= xy[k + 1].first && xy[k + 1].first > xy[k].first)
        {
          v = xy[k].second +
            (i - xy[k].first) / (xy[k + 1].first - xy[k].first) * (xy[k + 1].second - xy[k].second);
        }
      }
      v = i > xy.back().first ? xy.back().second : v;
      out[stride * i] = static_cast<float>(v);
    }
  };
  t.Opacity.resize(size);
  t.Color.resize(3 * size);
  piecewise(2 + static_cast<int>(rng() % 7), t.Opacity.data(), 1, true);
  for (int c = 0; c < 3; ++c)
  {
    piecewise(2 + static_cast<int>(rng() % 4), t.Color.data() + c, 3, false);
  }
  return t;
}

double MaxChannelError(const float a[4], const double b[4])
{
  double m = 0;
  for (int c = 0; c < 4; ++c)
  {
    m = std::max(m, std::fabs(a[c] - b[c]));
  }
  return m;
}

void TestConstant()
{
  ClassificationTables t;
  t.Size = 300;
  t.Opacity.assign(t.Size, 0.37f);
  t.Color.resize(3 * t.Size);
  for (int i = 0; i < t.Size; ++i)
  {
    t.Color[3 * i] = 0.2f;
    t.Color[3 * i + 1] = 0.5f;
    t.Color[3 * i + 2] = 0.9f;
  }
  for (double step : { 0.25, 1.0, 3.0 })
  {
    PreIntegrationTable p;
    p.Build(t, step, 0.8);
    const double alpha = 1 - std::pow(1 - 0.37, step / 0.8);
    double worst = 0;
    for (std::size_t e = 0; e < p.RGBA.size() / 4; ++e)
    {
      const double want[4] = { 0.2 * alpha, 0.5 * alpha, 0.9 * alpha, alpha };
      worst = std::max(worst, MaxChannelError(&p.RGBA[4 * e], want));
      worst = std::max(worst, std::fabs(p.UnitOpacity[e] - 0.37));
    }
    PARC_CHECK(
      worst <= 1e-6, "constant transfer function, step %g: entries off by %g", step, worst);
  }
}

// front == back on an entry: the plain sample, corrected for the step.
void TestConstantSegments()
{
  std::mt19937 rng(7);
  for (int size : { 256, 500 })
  {
    ClassificationTables t = RandomTables(size, rng);
    t.CorrectForStep(1.7, 0.9);
    PreIntegrationTable p;
    p.Build(t, 1.7, 0.9);
    double worst = 0;
    for (int i = 0; i < size; ++i)
    {
      float s[4];
      int entry;
      float ff, fb;
      p.Lookup(static_cast<float>(i), static_cast<float>(i), s, entry, ff, fb);
      const double a = t.CorrectedOpacity[i];
      const double want[4] = { t.Color[3 * i] * a, t.Color[3 * i + 1] * a, t.Color[3 * i + 2] * a,
        a };
      worst = std::max(worst, MaxChannelError(s, want));
      worst = std::max(
        worst, static_cast<double>(std::fabs(p.UnitOpacityAt(entry, ff, fb) - t.Opacity[i])));
    }
    PARC_CHECK(
      worst <= 1e-6, "size %d: constant segments differ from the plain sample by %g", size, worst);
  }
}

// Random transfer functions against the brute-force integral: on the grid (the entries
// themselves) and between grid entries (bilinear).
void TestAgainstBruteForce()
{
  std::mt19937 rng(2026);
  std::uniform_real_distribution<double> u(0, 1);
  double worstGrid = 0, sumOff = 0, worstNoSelf = 0;
  int offCount = 0;
  for (int round = 0; round < 12; ++round)
  {
    const int size = round % 3 == 0 ? 4096 : (round % 3 == 1 ? 256 : 1301);
    const ClassificationTables t = RandomTables(size, rng);
    const double step = 0.3 + 2.7 * u(rng), unit = 0.5 + u(rng);
    const double exponent = step / unit;
    PreIntegrationTable p;
    const auto start = std::chrono::steady_clock::now();
    p.Build(t, step, unit);
    const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    if (round < 3)
    {
      std::printf("size %d: %d x %d table built in %.1f ms\n", size, p.Size, p.Size, ms);
    }
    PARC_CHECK(
      p.Size == std::min(size, PreIntegrationTable::MaximumSize), "size %d: grid %d", size, p.Size);
    const double spacing = static_cast<double>(size - 1) / (p.Size - 1);
    for (int k = 0; k < 80; ++k)
    {
      const int i = static_cast<int>(rng() % p.Size), j = static_cast<int>(rng() % p.Size);
      double want[4];
      BruteForce(t, exponent, i * spacing, j * spacing, 8000, want);
      const float* e = &p.RGBA[4 * (i + static_cast<std::size_t>(p.Size) * j)];
      worstGrid = std::max(worstGrid, MaxChannelError(e, want));
      // The same segment without self-attenuation inside it (Engel's fast approximation): the
      // check below must be able to tell the two apart.
      double noSelf[4] = { 0, 0, 0, 0 };
      double depth = 0;
      const int m = 2000;
      for (int q = 0; q < m; ++q)
      {
        double c[3];
        const double a = OpacityAt(t, (i + (q + 0.5) / m * (j - i)) * spacing, c);
        const double tau = a < 1 ? -std::log1p(-a) * exponent / m : 1e30;
        depth += tau;
        for (int ch = 0; ch < 3; ++ch)
        {
          noSelf[ch] += c[ch] * tau;
        }
      }
      noSelf[3] = 1 - std::exp(-depth);
      for (int ch = 0; ch < 3; ++ch)
      {
        noSelf[ch] = depth > 0 ? std::min(noSelf[ch] / depth, 1.0) * noSelf[3] : 0.0;
      }
      worstNoSelf = std::max(worstNoSelf, MaxChannelError(e, noSelf));
      // Between entries.
      const float uf = static_cast<float>(u(rng) * (size - 1)),
                  ub = static_cast<float>(u(rng) * (size - 1));
      BruteForce(t, exponent, uf, ub, 8000, want);
      float s[4];
      int entry;
      float ff, fb;
      p.Lookup(uf, ub, s, entry, ff, fb);
      sumOff += std::pow(MaxChannelError(s, want), 2);
      ++offCount;
    }
  }
  const double rmsOff = std::sqrt(sumOff / offCount);
  std::printf("random transfer functions: grid entries within %.2e of the brute-force integral "
              "(without self-attenuation: %.2e); between entries RMS %.2e\n",
    worstGrid, worstNoSelf, rmsOff);
  PARC_CHECK(worstGrid <= 2e-3, "grid entries off the brute-force integral by %g", worstGrid);
  PARC_CHECK(worstNoSelf > 10 * worstGrid, "no better than ignoring self-attenuation (%g vs %g)",
    worstGrid, worstNoSelf);
  PARC_CHECK(rmsOff <= 2e-2, "between entries: RMS error %g", rmsOff);
}

// IsTransparent is true exactly when every entry the lookups of the ramp read with a non-zero
// weight is zero, and then the table says 0 too; on narrow bands, at entries and between.
void TestTransparency()
{
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  int transparent = 0, wrong = 0, leak = 0;
  for (int round = 0; round < 8; ++round)
  {
    const int size = round % 2 ? 1024 : 200;
    ClassificationTables t;
    t.Size = size;
    t.Opacity.assign(size, 0.0f);
    t.Color.assign(3 * size, 0.6f);
    for (int b = 0; b < 3; ++b)
    {
      const int e0 = static_cast<int>(rng() % size), width = static_cast<int>(rng() % 4);
      for (int e = e0; e <= std::min(e0 + width, size - 1); ++e)
      {
        t.Opacity[e] = 0.1f + 0.8f * static_cast<float>(u(rng));
      }
    }
    PreIntegrationTable p;
    p.Build(t, 1.0, 1.0);
    for (int k = 0; k < 4000; ++k)
    {
      // Ends on entries, just off them, or anywhere.
      auto end = [&]()
      {
        const double r = u(rng);
        const float e = static_cast<float>(rng() % size);
        return r < 0.4 ? e
                       : (r < 0.6 ? std::min(std::nextafter(e, 1e9f), static_cast<float>(size - 1))
                                  : static_cast<float>(u(rng) * (size - 1)));
      };
      const float a = end(), b = end();
      const float lo = std::min(a, b), hi = std::max(a, b);
      bool zero = true;
      for (int e = 0; e < size; ++e)
      {
        // Entry e is read with a non-zero weight by a lookup of some value in [lo, hi].
        const bool read = (e >= std::floor(lo) && e <= hi) || (e > hi && e - 1 < hi) ||
          (e == size - 2 && lo == size - 1);
        zero = zero && !(read && t.Opacity[e] > 0);
      }
      const bool says = p.IsTransparent(a, b);
      transparent += says ? 1 : 0;
      wrong += says != zero ? 1 : 0;
      if (says)
      {
        float s[4];
        int entry;
        float ff, fb;
        p.Lookup(a, b, s, entry, ff, fb);
        leak += s[3] != 0 && p.Size == size ? 1 : 0; // a coarser grid blends neighbours
      }
    }
  }
  std::printf("transparency: %d of 32000 segments transparent, %d misjudged\n", transparent, wrong);
  PARC_CHECK(wrong == 0, "%d segments misjudged as transparent or not", wrong);
  PARC_CHECK(transparent > 1000, "only %d transparent segments tried", transparent);
  PARC_CHECK(leak == 0, "%d transparent segments with opacity in the table", leak);
}

} // anonymous namespace

int TestPARCPreIntegration(int, char*[])
{
  vtkSMPTools::SetBackend("STDThread");
  TestConstant();
  TestConstantSegments();
  TestAgainstBruteForce();
  TestTransparency();
  std::printf("%d failures\n", parctest::Failures());
  return parctest::Failures() == 0 ? 0 : 1;
}
