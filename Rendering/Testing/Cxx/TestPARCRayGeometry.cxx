// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
// RayGeometry::Prepare on seeded random cameras (perspective and parallel, from the inverse
// projection or the forward one), sub-rectangles of the viewport and index transforms with
// anisotropic spacing, shear and translation: every pixel's prepared ray is the ray IndexRay
// computes by its own (double precision, per pixel) path, to float rounding, and the AVX2 and
// baseline copies of Prepare's row passes give the same bits; a geometry prepared again after
// one of its inputs changed has the changed rays.
#include "PARCTestCheck.h"
#include "PARCTestGeometry.h"
#include "vtkPARCInstructionSets.h"
#include "vtkPARCRayGeometry.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <vector>

namespace
{
using namespace vtkparc;

int Run()
{
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double worstDirection = 0, worstOrigin = 0;
  int differentBits = 0, stale = 0;
  for (int round = 0; round < 48; ++round)
  {
    const bool perspective = round % 2 == 0;
    const double eye[3] = { 80 * u(rng), 80 * u(rng), 80 * u(rng) };
    const double target[3] = { 10 * u(rng), 10 * u(rng), 10 * u(rng) };
    RayGeometry g = parctest::MakeGeometry(perspective, eye, target, 8);
    // Index from world: spacing 0.3 .. 3.3 per axis, a shear, a translation.
    Matrix4 m{};
    for (int a = 0; a < 3; ++a)
    {
      m[5 * a] = 1.0 / (1.8 + 1.5 * u(rng));
      m[4 * a + 3] = 40 * u(rng);
    }
    m[1] = 0.2 * u(rng);
    m[6] = 0.2 * u(rng);
    m[15] = 1;
    g.IndexFromWorld = m;
    if (round % 4 < 2)
    {
      // The forward projection (what the mapper passes): the inverse of WorldFromNDC.
      RayGeometry inverse = g;
      inverse.Prepare();
      g.NDCFromWorld = inverse.Projection;
    }
    g.ViewportWidth = 40 + static_cast<int>(rng() % 200);
    g.ViewportHeight = 40 + static_cast<int>(rng() % 200);
    g.X0 = static_cast<int>(rng() % 30);
    g.Y0 = static_cast<int>(rng() % 30);
    g.Width = 1 + static_cast<int>(rng() % (g.ViewportWidth - g.X0));
    g.Height = 1 + static_cast<int>(rng() % (g.ViewportHeight - g.Y0));
    g.BaselineInstructionsOnly = true;
    g.Prepare();
    RayGeometry fast = g;
    fast.BaselineInstructionsOnly = false;
    fast.Prepare();
    if (std::memcmp(g.Origins.data(), fast.Origins.data(), g.Origins.size() * sizeof(float)) ||
      std::memcmp(g.Directions.data(), fast.Directions.data(), g.Directions.size() * sizeof(float)))
    {
      ++differentBits;
    }
    // Prepared again after a change of one input: the rays of a fresh geometry, not the last.
    {
      RayGeometry moved = g;
      const int which = round % 3;
      (which == 0      ? moved.IndexFromWorld[3]
          : which == 1 ? moved.Eye[1]
                       : moved.WorldFromNDC[5]) += 0.25;
      moved.Prepare();
      RayGeometry fresh = moved;
      fresh.PreparedFor.clear();
      fresh.Prepare();
      stale += moved.Origins != fresh.Origins || moved.Directions != fresh.Directions ? 1 : 0;
    }
    for (int j = 0; j < g.Height; ++j)
    {
      for (int i = 0; i < g.Width; ++i)
      {
        double o[3], d[3];
        g.IndexRay(i, j, o, d);
        const std::size_t p = 3 * (static_cast<std::size_t>(j) * g.Width + i);
        double scale = 1;
        for (int a = 0; a < 3; ++a)
        {
          scale = std::max(scale, std::fabs(o[a]));
        }
        for (int a = 0; a < 3; ++a)
        {
          worstDirection = std::max(worstDirection, std::fabs(g.Directions[p + a] - d[a]));
          worstOrigin = std::max(worstOrigin, std::fabs(g.Origins[p + a] - o[a]) / scale);
        }
      }
    }
  }
  std::printf("rays vs IndexRay: direction %.3g, origin %.3g (relative); %d of 48 cameras with "
              "different bits AVX2 / baseline (AVX2 %s)\n",
    worstDirection, worstOrigin, differentBits, HaveAVX2() ? "used" : "not available");
  PARC_CHECK(
    worstDirection <= 1e-5, "prepared directions differ from IndexRay's by %g", worstDirection);
  PARC_CHECK(worstOrigin <= 1e-5, "prepared origins differ from IndexRay's by %g", worstOrigin);
  PARC_CHECK(
    differentBits == 0, "%d cameras' rays differ between AVX2 and baseline", differentBits);
  PARC_CHECK(stale == 0, "%d cameras kept their rays after an input changed", stale);
  return parctest::Failures();
}
} // namespace

int TestPARCRayGeometry(int, char*[])
{
  const int failures = Run();
  std::printf("%d failures\n", failures);
  return failures == 0 ? 0 : 1;
}
