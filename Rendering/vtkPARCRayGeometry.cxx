// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
#include "vtkPARCRayGeometry.h"

#include "vtkMatrix4x4.h"
#include "vtkSMPTools.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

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

//------------------------------------------------------------------------------
void RayGeometry::Prepare()
{
  this->Projection = IsZero(this->NDCFromWorld) ? Invert(this->WorldFromNDC) : this->NDCFromWorld;
  const Matrix4& ndcFromWorld = this->Projection;
  const Matrix4 worldFromIndex = Invert(this->IndexFromWorld);
  this->NDCFromIndex = Multiply(ndcFromWorld, worldFromIndex);
  // Near and far points of a pixel's ray are linear in its NDC (x, y) in homogeneous index
  // coordinates: the per-pixel work is two divisions and a normalisation in world length.
  const Matrix4 indexFromNDC = Multiply(this->IndexFromWorld, this->WorldFromNDC);
  const double eye4[4] = { this->Eye[0], this->Eye[1], this->Eye[2], 1 };
  const double view4[4] = { this->ViewDirection[0], this->ViewDirection[1], this->ViewDirection[2],
    0 };
  double eyeIndex[4], viewIndex[4];
  Transform(this->IndexFromWorld, eye4, eyeIndex);
  Transform(this->IndexFromWorld, view4, viewIndex);
  const std::size_t n = static_cast<std::size_t>(this->Width) * this->Height;
  this->Origins.resize(3 * n);
  this->Directions.resize(3 * n);
  vtkSMPTools::For(0, this->Height,
    [&](vtkIdType j0, vtkIdType j1)
    {
      for (vtkIdType j = j0; j < j1; ++j)
      {
        for (int i = 0; i < this->Width; ++i)
        {
          double x, y;
          this->PixelToNDC(i, static_cast<double>(j), x, y);
          double nearI[3], farI[3], d[3];
          double nw = 0, fw = 0;
          if (this->Perspective)
          {
            PerspectiveDirection(this->NDCFromIndex, x, y, d);
          }
          else
          {
            double nh[4], fh[4];
            for (int r = 0; r < 4; ++r)
            {
              const double* m = &indexFromNDC[4 * r];
              const double base = m[0] * x + m[1] * y + m[3];
              nh[r] = base - m[2];
              fh[r] = base + m[2];
            }
            nw = nh[3];
            fw = fh[3];
            for (int a = 0; a < 3; ++a)
            {
              nearI[a] = nh[a] / nw;
              farI[a] = fh[a] / fw;
              d[a] = farI[a] - nearI[a];
            }
          }
          // Unit length in world units.
          double len = 0;
          for (int r = 0; r < 3; ++r)
          {
            const double w = worldFromIndex[4 * r] * d[0] + worldFromIndex[4 * r + 1] * d[1] +
              worldFromIndex[4 * r + 2] * d[2];
            len += w * w;
          }
          len = std::sqrt(len);
          double o[3];
          if (this->Perspective)
          {
            o[0] = eyeIndex[0];
            o[1] = eyeIndex[1];
            o[2] = eyeIndex[2];
          }
          else
          {
            // Back along the view direction to the eye's plane: s = (near - eye) . view, in world.
            double s = 0;
            for (int r = 0; r < 3; ++r)
            {
              const double w = worldFromIndex[4 * r] * nearI[0] +
                worldFromIndex[4 * r + 1] * nearI[1] + worldFromIndex[4 * r + 2] * nearI[2] +
                worldFromIndex[4 * r + 3];
              s += (w - this->Eye[r]) * this->ViewDirection[r];
            }
            for (int a = 0; a < 3; ++a)
            {
              o[a] = nearI[a] - s * viewIndex[a];
            }
          }
          const std::size_t p = 3 * (static_cast<std::size_t>(j) * this->Width + i);
          for (int a = 0; a < 3; ++a)
          {
            this->Origins[p + a] = static_cast<float>(o[a]);
            this->Directions[p + a] = static_cast<float>(d[a] / len);
          }
        }
      }
    });
}

void RayGeometry::PixelToNDC(double i, double j, double& x, double& y) const
{
  x = 2.0 * (this->X0 + i + 0.5) / this->ViewportWidth - 1.0;
  y = 2.0 * (this->Y0 + j + 0.5) / this->ViewportHeight - 1.0;
}

void RayGeometry::NDCToPixel(double x, double y, double& i, double& j) const
{
  i = (x + 1) * 0.5 * this->ViewportWidth - this->X0 - 0.5;
  j = (y + 1) * 0.5 * this->ViewportHeight - this->Y0 - 0.5;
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
