// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
// A camera for the plain C++ tests of the ray caster and the view cost: index space is world
// space, a 40 degree perspective frustum or a 60 x 60 orthographic window.
#ifndef PARCTestGeometry_h
#define PARCTestGeometry_h

#include "vtkPARCRayGeometry.h"

#include <cmath>

namespace parctest
{
using vtkparc::Matrix4;
using vtkparc::RayGeometry;

// An orthographic or perspective view of the index box, looking along `dir` from `eye`.
inline RayGeometry MakeGeometry(
  bool perspective, const double eye[3], const double target[3], int size)
{
  RayGeometry g;
  double f[3] = { target[0] - eye[0], target[1] - eye[1], target[2] - eye[2] };
  const double fl = std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
  for (double& c : f)
  {
    c /= fl;
  }
  double up[3] = { 0, 1, 0 };
  if (std::fabs(f[1]) > 0.9)
  {
    up[0] = 1;
    up[1] = 0;
  }
  double r[3] = { f[1] * up[2] - f[2] * up[1], f[2] * up[0] - f[0] * up[2],
    f[0] * up[1] - f[1] * up[0] };
  const double rl = std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
  for (double& c : r)
  {
    c /= rl;
  }
  const double u[3] = { r[1] * f[2] - r[2] * f[1], r[2] * f[0] - r[0] * f[2],
    r[0] * f[1] - r[1] * f[0] };
  // World from NDC: x, y span a window; z in [-1, 1] maps to distances [near, far] (perspective:
  // the frustum with a 40 degree opening; orthographic: a 60 x 60 window).
  const double nearD = 1, farD = 200;
  Matrix4 m{};
  if (!perspective)
  {
    const double half = 30;
    for (int a = 0; a < 3; ++a)
    {
      m[4 * a + 0] = r[a] * half;
      m[4 * a + 1] = u[a] * half;
      m[4 * a + 2] = f[a] * (farD - nearD) / 2;
      m[4 * a + 3] = eye[a] + f[a] * (farD + nearD) / 2;
    }
    m[15] = 1;
  }
  else
  {
    // Inverse of the standard perspective projection, written out: a point (x, y, z) in NDC
    // lies at distance d(z) = 2 n f / (f + n - z (f - n)) along the view axis.
    const double tanHalf = std::tan(20.0 * M_PI / 180);
    // Homogeneous form: world = (eye * w' + (r x tanHalf + u y tanHalf + f) * d), with w' = 1/d.
    const double A = (farD - nearD) / (2 * farD * nearD), B = (farD + nearD) / (2 * farD * nearD);
    for (int a = 0; a < 3; ++a)
    {
      m[4 * a + 0] = r[a] * tanHalf;
      m[4 * a + 1] = u[a] * tanHalf;
      m[4 * a + 2] = -eye[a] * A;
      m[4 * a + 3] = f[a] + eye[a] * B;
    }
    m[12] = 0;
    m[13] = 0;
    m[14] = -A;
    m[15] = B;
  }
  g.WorldFromNDC = m;
  g.IndexFromWorld = { 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1 };
  g.Eye = { { eye[0], eye[1], eye[2] } };
  g.ViewDirection = { { f[0], f[1], f[2] } };
  g.Perspective = perspective;
  g.ViewportWidth = g.ViewportHeight = g.Width = g.Height = size;
  g.Prepare();
  return g;
}

} // namespace parctest

#endif
