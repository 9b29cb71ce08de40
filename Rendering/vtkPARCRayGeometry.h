// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   vtkPARCRayGeometry.h
 * @brief  How pixels become rays: the camera's matrices, every pixel's ray in world and in the
 *         volume's index space, and the ray/box clip that casting starts from.
 *
 * Kept apart from sampling and integration because scan conversion, the fast integrator and
 * the reference integrator all cast the same rays: one definition of a pixel's ray keeps
 * their images comparable sample for sample.
 */
#ifndef vtkPARCRayGeometry_h
#define vtkPARCRayGeometry_h

#include "vtkPARCRenderingModule.h" // for export macro

#include <algorithm>
#include <array>
#include <utility>
#include <vector>

namespace vtkparc
{
/// Row-major 4x4 matrix.
using Matrix4 = std::array<double, 16>;

/// out = m * in for a homogeneous point or direction (row-major m). Inline: scan conversion
/// transforms every face corner with it.
inline void Transform(const Matrix4& m, const double in[4], double out[4])
{
  for (int i = 0; i < 4; ++i)
  {
    out[i] = m[4 * i] * in[0] + m[4 * i + 1] * in[1] + m[4 * i + 2] * in[2] + m[4 * i + 3] * in[3];
  }
}

/// Entry/exit distances of the ray o + t d through the box [lo, hi] (inclusive), slab method:
/// narrows [t0, t1] and returns whether anything is left. Inline: called once per ray.
inline bool ClipToBox(const double o[3], const double d[3], const double lo[3], const double hi[3],
  double& t0, double& t1)
{
  for (int a = 0; a < 3; ++a)
  {
    if (d[a] == 0)
    {
      if (o[a] < lo[a] || o[a] > hi[a])
      {
        return false;
      }
      continue;
    }
    double ta = (lo[a] - o[a]) / d[a];
    double tb = (hi[a] - o[a]) / d[a];
    if (ta > tb)
    {
      std::swap(ta, tb);
    }
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  return t0 <= t1;
}

/// A half-space n . x + c >= 0 (index space; the normal points into the kept side).
using ClipPlane = std::array<double, 4>;

/// Narrow [t0, t1] of the ray o + t d to the samples inside every plane (exact for planes:
/// no per-sample test); returns whether anything is left. Inline: called once per ray.
inline bool ClipToPlanes(const double o[3], const double d[3], const std::vector<ClipPlane>& planes,
  double& t0, double& t1)
{
  for (const ClipPlane& q : planes)
  {
    const double s0 = q[0] * o[0] + q[1] * o[1] + q[2] * o[2] + q[3]; // at t = 0
    const double ds = q[0] * d[0] + q[1] * d[1] + q[2] * d[2];
    if (ds == 0)
    {
      if (!(s0 >= 0))
      {
        return false;
      }
      continue;
    }
    const double t = -s0 / ds;
    if (ds > 0)
    {
      t0 = std::max(t0, t);
    }
    else
    {
      t1 = std::min(t1, t);
    }
  }
  return t0 <= t1;
}

/**
 * How pixels become rays. Pixel (i, j) of a Width x Height image is the ray through normalized
 * device coordinates (2 (X0 + i + 0.5) / ViewportWidth - 1, 2 (Y0 + j + 0.5) / ViewportHeight - 1):
 * its pixel's centre (the image may be a sub-rectangle at (X0, Y0) of a larger viewport), where
 * OpenGL samples a pixel and where a texture drawn texel edge to viewport edge has the texel's
 * centre, so the displayed image shows each ray exactly where it was cast.
 */
struct VTKPARCRENDERING_EXPORT RayGeometry
{
  Matrix4 WorldFromNDC{}; ///< inverse of the camera's composite projection
  /**
   * The camera's composite projection itself (world -> clip). Perspective rays are taken from
   * its rows 0, 1 and 3, which do not depend on the near and far planes, so they are exact for
   * any near/far (the inverse loses the far plane's w to cancellation when near/far is tiny).
   * Left all zero, the inverse of WorldFromNDC is used.
   */
  Matrix4 NDCFromWorld{};
  Matrix4 IndexFromWorld{}; ///< world -> continuous sample index (affine)
  /**
   * Where the samples are a piece of a larger volume (a rank's slab): world -> the whole
   * volume's continuous sample index, computed as a render of the whole volume computes it, and
   * the piece's first sample in it (IndexFromWorld's index 0; integers). The rays (Origins,
   * Directions) are then made in the whole volume's index space, so every piece's rays are the
   * whole render's bit for bit, and a sampler that computes a position o + t d there and only
   * then subtracts the offset (exact: an integer, below 2^24) gets the whole render's positions,
   * not ones rounded in the piece's frame. Left all zero (one volume): IndexFromWorld's space.
   */
  Matrix4 WholeIndexFromWorld{};
  std::array<int, 3> PieceOffset{ { 0, 0, 0 } };
  /// What to subtract from Origins for the piece's index space: PieceOffset where
  /// WholeIndexFromWorld is set, else 0 (in double, the difference of a float is exact).
  std::array<float, 3> RayOffset() const;
  std::array<double, 3> Eye{ { 0, 0, 0 } };
  std::array<double, 3> ViewDirection{ { 0, 0, -1 } };
  bool Perspective = true;
  int ViewportWidth = 1, ViewportHeight = 1;
  int X0 = 0, Y0 = 0, Width = 1, Height = 1;

  /// Normalized device coordinates of pixel (i, j), and back (continuous pixel coordinates).
  /// (Inline: scan conversion projects four corners of every face per frame.)
  void PixelToNDC(double i, double j, double& x, double& y) const
  {
    x = 2.0 * (this->X0 + i + 0.5) / this->ViewportWidth - 1.0;
    y = 2.0 * (this->Y0 + j + 0.5) / this->ViewportHeight - 1.0;
  }
  void NDCToPixel(double x, double y, double& i, double& j) const
  {
    i = (x + 1) * 0.5 * this->ViewportWidth - this->X0 - 0.5;
    j = (y + 1) * 0.5 * this->ViewportHeight - this->Y0 - 0.5;
  }
  /// World-space ray through pixel (i, j): origin and unit direction (double precision).
  void WorldRay(int i, int j, double origin[3], double direction[3]) const;
  /// The same ray in IndexFromWorld's index space: position(t) = origin + t * direction, t in
  /// world units (double precision, from the world ray).
  void IndexRay(int i, int j, double origin[3], double direction[3]) const;
  /// World distance along pixel (i, j)'s ray to window depth z in [0, 1] (z-buffer value).
  double DepthToDistance(int i, int j, double z) const;
  /// Project a continuous index point to image pixel coordinates; false if behind the eye.
  bool ProjectIndexPoint(const double p[3], double& x, double& y) const;

  /// Derived by Prepare(): the projection in use (NDCFromWorld, or the inverse of
  /// WorldFromNDC), the projection of index space (IndexFromWorld's), and every pixel's ray in
  /// the rays' index space (WholeIndexFromWorld's where it is set: see RayOffset; origin and
  /// direction, 3 floats each), which scan conversion and casting share.
  Matrix4 Projection{};
  Matrix4 NDCFromIndex{};
  std::vector<float> Origins, Directions;
  void Prepare();

  /// Prepare() with the baseline instruction set even where the CPU has AVX2 (the rays are
  /// the same bits either way; tests compare them).
  bool BaselineInstructionsOnly = false;

  /// The inputs (camera, transform, viewport) the derived members were last computed for:
  /// Prepare() leaves them as they are while these are unchanged, as when a still camera
  /// renders again (a changed transfer function, a window expose).
  std::vector<double> PreparedFor;
};

} // namespace vtkparc

#endif
