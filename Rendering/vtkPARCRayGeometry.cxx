// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
#include "vtkPARCRayGeometry.h"

#include "vtkPARCInstructionSets.h" // for VTKPARC_HAVE_AVX2, HaveAVX2

#include "vtkMatrix4x4.h"
#include "vtkSMPTools.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <vector>

namespace vtkparc
{
namespace
{
Matrix4 Multiply(const Matrix4& a, const Matrix4& b)
{
  Matrix4 r{};
  vtkMatrix4x4::Multiply4x4(a.data(), b.data(), r.data());
  return r;
}

// vtkMatrix4x4's inverse (both are row major), which leaves a singular matrix alone: throw.
Matrix4 Invert(const Matrix4& m)
{
  if (vtkMatrix4x4::Determinant(m.data()) == 0)
  {
    throw std::invalid_argument("vtkparc: singular matrix in the ray geometry");
  }
  Matrix4 r{};
  vtkMatrix4x4::Invert(m.data(), r.data());
  return r;
}

// The direction of the perspective ray through NDC (x, y) of the projection m (row major, to
// clip space): the ray lies on the planes (row0 - x row3) . p = 0 and (row1 - y row3) . p = 0,
// so it runs along the cross product of their normals, oriented to where w = row3 . p grows
// (in front of the eye). Rows 0, 1 and 3 do not involve the near and far planes.
void PerspectiveDirection(const Matrix4& m, double x, double y, double d[3])
{
  double a[3], b[3];
  for (int k = 0; k < 3; ++k)
  {
    a[k] = m[k] - x * m[12 + k];
    b[k] = m[4 + k] - y * m[12 + k];
  }
  d[0] = a[1] * b[2] - a[2] * b[1];
  d[1] = a[2] * b[0] - a[0] * b[2];
  d[2] = a[0] * b[1] - a[1] * b[0];
  if (d[0] * m[12] + d[1] * m[13] + d[2] * m[14] < 0)
  {
    d[0] = -d[0];
    d[1] = -d[1];
    d[2] = -d[2];
  }
}

bool IsZero(const Matrix4& m)
{
  return std::all_of(m.begin(), m.end(), [](double v) { return v == 0; });
}
} // anonymous namespace

namespace
{
// Prepare's rays, one image row at a time, in passes over the row that the compiler turns into
// vector code (4 doubles a step with AVX2). Each pixel's arithmetic is the scalar rule's,
// operation for operation and in the same order (no fused multiply-add: see
// vtkPARCInstructionSets.h), so every instruction set gives the same bits.
struct RowRays
{
  // Per frame.
  const double* NDCFromIndex;   // perspective: rows 0, 1 and 3 of the projection of index space
  const double* IndexFromNDC;   // parallel
  const double* WorldFromIndex; // lengths in world units
  double EyeIndex[3], ViewIndex[3], Eye[3], View[3];
  double X0, ViewportWidth;
  int Width;
  bool Perspective;

  // Per row (Width each): NDC x, the direction before its normalisation, and the origin.
  double* X;
  double* D[3];
  double* O[3];

  template <bool Perspective>
  VTKPARC_SIMD_INLINE void Row(double y, float* origins, float* directions) const
  {
    const int n = this->Width;
    double* x = this->X;
    double *d0 = this->D[0], *d1 = this->D[1], *d2 = this->D[2];
    double *o0 = this->O[0], *o1 = this->O[1], *o2 = this->O[2];
    const double x0 = this->X0, vw = this->ViewportWidth;
    for (int i = 0; i < n; ++i)
    {
      // RayGeometry::PixelToNDC
      x[i] = 2.0 * (x0 + static_cast<double>(i) + 0.5) / vw - 1.0;
    }
    const double* w = this->WorldFromIndex;
    if (Perspective)
    {
      // PerspectiveDirection, with b constant along the row.
      const double* m = this->NDCFromIndex;
      const double b0 = m[4] - y * m[12], b1 = m[5] - y * m[13], b2 = m[6] - y * m[14];
      const double m0 = m[0], m1 = m[1], m2 = m[2], m12 = m[12], m13 = m[13], m14 = m[14];
      for (int i = 0; i < n; ++i)
      {
        const double a0 = m0 - x[i] * m12, a1 = m1 - x[i] * m13, a2 = m2 - x[i] * m14;
        double e0 = a1 * b2 - a2 * b1;
        double e1 = a2 * b0 - a0 * b2;
        double e2 = a0 * b1 - a1 * b0;
        const bool behind = e0 * m12 + e1 * m13 + e2 * m14 < 0;
        d0[i] = behind ? -e0 : e0;
        d1[i] = behind ? -e1 : e1;
        d2[i] = behind ? -e2 : e2;
      }
      for (int i = 0; i < n; ++i)
      {
        o0[i] = this->EyeIndex[0];
        o1[i] = this->EyeIndex[1];
        o2[i] = this->EyeIndex[2];
      }
    }
    else
    {
      // The near and far points of the pixel's ray, and its origin on the eye's plane.
      const double* m = this->IndexFromNDC;
      const double e0 = this->Eye[0], e1 = this->Eye[1], e2 = this->Eye[2];
      const double v0 = this->View[0], v1 = this->View[1], v2 = this->View[2];
      const double vi0 = this->ViewIndex[0], vi1 = this->ViewIndex[1], vi2 = this->ViewIndex[2];
      for (int i = 0; i < n; ++i)
      {
        double nh[4], fh[4];
        for (int r = 0; r < 4; ++r)
        {
          const double base = m[4 * r] * x[i] + m[4 * r + 1] * y + m[4 * r + 3];
          nh[r] = base - m[4 * r + 2];
          fh[r] = base + m[4 * r + 2];
        }
        const double n0 = nh[0] / nh[3], n1 = nh[1] / nh[3], n2 = nh[2] / nh[3];
        d0[i] = fh[0] / fh[3] - n0;
        d1[i] = fh[1] / fh[3] - n1;
        d2[i] = fh[2] / fh[3] - n2;
        // Back along the view direction to the eye's plane: s = (near - eye) . view, in world.
        double s = 0;
        s += (w[0] * n0 + w[1] * n1 + w[2] * n2 + w[3] - e0) * v0;
        s += (w[4] * n0 + w[5] * n1 + w[6] * n2 + w[7] - e1) * v1;
        s += (w[8] * n0 + w[9] * n1 + w[10] * n2 + w[11] - e2) * v2;
        o0[i] = n0 - s * vi0;
        o1[i] = n1 - s * vi1;
        o2[i] = n2 - s * vi2;
      }
    }
    for (int i = 0; i < n; ++i)
    {
      // Unit length in world units.
      double len = 0;
      for (int r = 0; r < 3; ++r)
      {
        const double c = w[4 * r] * d0[i] + w[4 * r + 1] * d1[i] + w[4 * r + 2] * d2[i];
        len += c * c;
      }
      len = std::sqrt(len);
      d0[i] /= len;
      d1[i] /= len;
      d2[i] /= len;
    }
    for (int i = 0; i < n; ++i)
    {
      origins[3 * i] = static_cast<float>(o0[i]);
      origins[3 * i + 1] = static_cast<float>(o1[i]);
      origins[3 * i + 2] = static_cast<float>(o2[i]);
      directions[3 * i] = static_cast<float>(d0[i]);
      directions[3 * i + 1] = static_cast<float>(d1[i]);
      directions[3 * i + 2] = static_cast<float>(d2[i]);
    }
  }

  VTKPARC_SIMD_INLINE void Rows(
    int j0, int j1, double y0, double viewportHeight, float* origins, float* directions) const
  {
    for (int j = j0; j < j1; ++j)
    {
      // RayGeometry::PixelToNDC
      const double y = 2.0 * (y0 + static_cast<double>(j) + 0.5) / viewportHeight - 1.0;
      const std::size_t p = 3 * static_cast<std::size_t>(j) * this->Width;
      if (this->Perspective)
      {
        this->Row<true>(y, origins + p, directions + p);
      }
      else
      {
        this->Row<false>(y, origins + p, directions + p);
      }
    }
  }

  void RowsBaseline(int j0, int j1, double y0, double vh, float* o, float* d) const
  {
    this->Rows(j0, j1, y0, vh, o, d);
  }

#if VTKPARC_HAVE_AVX2
  __attribute__((target("avx2"))) void RowsAVX2(
    int j0, int j1, double y0, double vh, float* o, float* d) const
  {
    this->Rows(j0, j1, y0, vh, o, d);
  }
#endif
};
} // anonymous namespace

//------------------------------------------------------------------------------
void RayGeometry::Prepare()
{
  std::vector<double> inputs;
  inputs.reserve(4 * 16 + 17);
  for (const Matrix4* m :
    { &this->WorldFromNDC, &this->NDCFromWorld, &this->IndexFromWorld, &this->WholeIndexFromWorld })
  {
    inputs.insert(inputs.end(), m->begin(), m->end());
  }
  inputs.insert(inputs.end(), this->PieceOffset.begin(), this->PieceOffset.end());
  inputs.insert(inputs.end(), this->Eye.begin(), this->Eye.end());
  inputs.insert(inputs.end(), this->ViewDirection.begin(), this->ViewDirection.end());
  for (const int v :
    { static_cast<int>(this->Perspective), this->ViewportWidth, this->ViewportHeight, this->X0,
      this->Y0, this->Width, this->Height, static_cast<int>(this->BaselineInstructionsOnly) })
  {
    inputs.push_back(v);
  }
  // Bit for bit (so that -0 and +0, which may give other rays' bits, do not match).
  if (inputs.size() == this->PreparedFor.size() &&
    std::memcmp(inputs.data(), this->PreparedFor.data(), inputs.size() * sizeof(double)) == 0)
  {
    return;
  }
  this->PreparedFor.clear();
  this->Projection = IsZero(this->NDCFromWorld) ? Invert(this->WorldFromNDC) : this->NDCFromWorld;
  const Matrix4& ndcFromWorld = this->Projection;
  this->NDCFromIndex = Multiply(ndcFromWorld, Invert(this->IndexFromWorld));
  // The rays in the whole volume's index space (see WholeIndexFromWorld).
  const bool whole = !IsZero(this->WholeIndexFromWorld);
  const Matrix4& rayIndexFromWorld = whole ? this->WholeIndexFromWorld : this->IndexFromWorld;
  const Matrix4 worldFromIndex = Invert(rayIndexFromWorld);
  const Matrix4 ndcFromRayIndex =
    whole ? Multiply(ndcFromWorld, worldFromIndex) : this->NDCFromIndex;
  // Near and far points of a pixel's ray are linear in its NDC (x, y) in homogeneous index
  // coordinates: the per-pixel work is two divisions and a normalisation in world length.
  const Matrix4 indexFromNDC = Multiply(rayIndexFromWorld, this->WorldFromNDC);
  const double eye4[4] = { this->Eye[0], this->Eye[1], this->Eye[2], 1 };
  const double view4[4] = { this->ViewDirection[0], this->ViewDirection[1], this->ViewDirection[2],
    0 };
  RowRays rows;
  rows.NDCFromIndex = ndcFromRayIndex.data();
  rows.IndexFromNDC = indexFromNDC.data();
  rows.WorldFromIndex = worldFromIndex.data();
  double eyeIndex[4], viewIndex[4];
  Transform(rayIndexFromWorld, eye4, eyeIndex);
  Transform(rayIndexFromWorld, view4, viewIndex);
  for (int a = 0; a < 3; ++a)
  {
    rows.EyeIndex[a] = eyeIndex[a];
    rows.ViewIndex[a] = viewIndex[a];
    rows.Eye[a] = this->Eye[a];
    rows.View[a] = this->ViewDirection[a];
  }
  rows.X0 = this->X0;
  rows.ViewportWidth = this->ViewportWidth;
  rows.Width = this->Width;
  rows.Perspective = this->Perspective;
  const std::size_t n = static_cast<std::size_t>(this->Width) * this->Height;
  this->Origins.resize(3 * n);
  this->Directions.resize(3 * n);
  const bool avx2 = !this->BaselineInstructionsOnly && HaveAVX2();
  vtkSMPTools::For(0, this->Height,
    [&](vtkIdType j0, vtkIdType j1)
    {
      // The row's passes' arrays, 7 doubles a pixel.
      std::vector<double> work(7 * static_cast<std::size_t>(this->Width));
      RowRays r = rows;
      r.X = work.data();
      for (int a = 0; a < 3; ++a)
      {
        r.D[a] = work.data() + (1 + a) * static_cast<std::size_t>(this->Width);
        r.O[a] = work.data() + (4 + a) * static_cast<std::size_t>(this->Width);
      }
      const double y0 = this->Y0, vh = this->ViewportHeight;
      float* o = this->Origins.data();
      float* d = this->Directions.data();
#if VTKPARC_HAVE_AVX2
      if (avx2)
      {
        r.RowsAVX2(static_cast<int>(j0), static_cast<int>(j1), y0, vh, o, d);
        return;
      }
#else
      (void)avx2;
#endif
      r.RowsBaseline(static_cast<int>(j0), static_cast<int>(j1), y0, vh, o, d);
    });
  this->PreparedFor = std::move(inputs);
}

std::array<float, 3> RayGeometry::RayOffset() const
{
  if (IsZero(this->WholeIndexFromWorld))
  {
    return { { 0.0f, 0.0f, 0.0f } };
  }
  return { { static_cast<float>(this->PieceOffset[0]), static_cast<float>(this->PieceOffset[1]),
    static_cast<float>(this->PieceOffset[2]) } };
}

void RayGeometry::WorldRay(int i, int j, double origin[3], double direction[3]) const
{
  double x, y;
  this->PixelToNDC(i, j, x, y);
  if (this->Perspective && !IsZero(this->Projection))
  {
    PerspectiveDirection(this->Projection, x, y, direction);
    const double len = std::sqrt(
      direction[0] * direction[0] + direction[1] * direction[1] + direction[2] * direction[2]);
    for (int a = 0; a < 3; ++a)
    {
      direction[a] /= len;
    }
    std::copy(this->Eye.begin(), this->Eye.end(), origin);
    return;
  }
  const double nearNDC[4] = { x, y, -1, 1 }, farNDC[4] = { x, y, 1, 1 };
  double n[4], f[4];
  Transform(this->WorldFromNDC, nearNDC, n);
  Transform(this->WorldFromNDC, farNDC, f);
  double len = 0;
  for (int a = 0; a < 3; ++a)
  {
    n[a] /= n[3];
    f[a] /= f[3];
    direction[a] = f[a] - n[a];
    len += direction[a] * direction[a];
  }
  len = std::sqrt(len);
  for (int a = 0; a < 3; ++a)
  {
    direction[a] /= len;
  }
  if (this->Perspective)
  {
    std::copy(this->Eye.begin(), this->Eye.end(), origin);
  }
  else
  {
    // The point of this ray on the plane through the eye, perpendicular to the view.
    double s = 0;
    for (int a = 0; a < 3; ++a)
    {
      s += (n[a] - this->Eye[a]) * this->ViewDirection[a];
    }
    for (int a = 0; a < 3; ++a)
    {
      origin[a] = n[a] - s * this->ViewDirection[a];
    }
  }
}

void RayGeometry::IndexRay(int i, int j, double origin[3], double direction[3]) const
{
  double o[3], d[3];
  this->WorldRay(i, j, o, d);
  const double o4[4] = { o[0], o[1], o[2], 1 }, d4[4] = { d[0], d[1], d[2], 0 };
  double oi[4], di[4];
  Transform(this->IndexFromWorld, o4, oi);
  Transform(this->IndexFromWorld, d4, di);
  for (int a = 0; a < 3; ++a)
  {
    origin[a] = oi[a];
    direction[a] = di[a];
  }
}

double RayGeometry::DepthToDistance(int i, int j, double z) const
{
  double x, y;
  this->PixelToNDC(i, j, x, y);
  const double ndc[4] = { x, y, 2 * z - 1, 1 };
  double w[4];
  Transform(this->WorldFromNDC, ndc, w);
  double o[3], d[3];
  this->WorldRay(i, j, o, d);
  double t = 0;
  for (int a = 0; a < 3; ++a)
  {
    t += (w[a] / w[3] - o[a]) * d[a];
  }
  return t;
}

bool RayGeometry::ProjectIndexPoint(const double p[3], double& x, double& y) const
{
  const double p4[4] = { p[0], p[1], p[2], 1 };
  double c[4];
  Transform(this->NDCFromIndex, p4, c);
  if (!(c[3] > 1e-9))
  {
    return false;
  }
  this->NDCToPixel(c[0] / c[3], c[1] / c[3], x, y);
  return true;
}

} // namespace vtkparc
