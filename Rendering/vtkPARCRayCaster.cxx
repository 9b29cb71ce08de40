// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
#include "vtkPARCRayCaster.h"

#include "vtkMatrix4x4.h"
#include "vtkPARCScalarTypes.h"
#include "vtkSMPTools.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace vtkparc
{
namespace
{
constexpr double Inf = std::numeric_limits<double>::infinity();
constexpr float InfF = std::numeric_limits<float>::infinity();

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

void Transform(const Matrix4& m, const double in[4], double out[4])
{
  for (int i = 0; i < 4; ++i)
  {
    out[i] = m[4 * i] * in[0] + m[4 * i + 1] * in[1] + m[4 * i + 2] * in[2] + m[4 * i + 3] * in[3];
  }
}

// Entry/exit distances of the ray through the box [lo, hi] (inclusive), slab method.
bool ClipToBox(const double o[3], const double d[3], const double lo[3], const double hi[3], double& t0, double& t1)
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

// Linear table lookup, clamped at the ends (the convention OpacitySupport::FromTable assumes).
inline float Lookup(const float* table, int size, float u)
{
  u = std::min(std::max(u, 0.0f), static_cast<float>(size - 1));
  int i = static_cast<int>(u);
  i = std::min(i, size - 2);
  const float f = u - static_cast<float>(i);
  return table[i] + f * (table[i + 1] - table[i]);
}

inline void LookupColor(const float* table, int size, float u, float c[3])
{
  u = std::min(std::max(u, 0.0f), static_cast<float>(size - 1));
  int i = static_cast<int>(u);
  i = std::min(i, size - 2);
  const float f = u - static_cast<float>(i);
  const float* a = table + 3 * i;
  for (int k = 0; k < 3; ++k)
  {
    c[k] = a[k] + f * (a[k + 3] - a[k]);
  }
}

// Trilinear (or nearest) weights and base offset for index-space point p, clamped into the volume.
struct Cell
{
  std::int64_t Base;
  float F[3];
};

template <typename T>
class Sampler
{
public:
  explicit Sampler(const VolumeSamples<T>& v)
    : V(v)
    , Sx(1)
    , Sy(v.Dims[0])
    , Sz(static_cast<std::int64_t>(v.Dims[0]) * v.Dims[1])
  {
    for (int a = 0; a < 3; ++a)
    {
      this->Max[a] = static_cast<float>(v.Dims[a] - 1);
      // A flat axis has no neighbour: step 0 keeps the reads in bounds.
      this->Step[a] = v.Dims[a] > 1;
    }
  }

  inline Cell Locate(const float p[3]) const
  {
    Cell c;
    int i[3];
    for (int a = 0; a < 3; ++a)
    {
      const float x = std::min(std::max(p[a], 0.0f), this->Max[a]);
      int xi = static_cast<int>(x);
      xi -= (xi == this->V.Dims[a] - 1 && xi > 0); // the last sample: use the cell below, f = 1
      i[a] = xi;
      c.F[a] = x - static_cast<float>(xi);
    }
    c.Base = i[0] + this->Sy * i[1] + this->Sz * i[2];
    return c;
  }

  inline float Value(const Cell& c) const
  {
    const T* d = this->V.Data + c.Base;
    if (!this->V.Linear)
    {
      const std::int64_t o = (c.F[0] >= 0.5f ? this->Sx * this->Step[0] : 0) +
        (c.F[1] >= 0.5f ? this->Sy * this->Step[1] : 0) + (c.F[2] >= 0.5f ? this->Sz * this->Step[2] : 0);
      return static_cast<float>(d[o]);
    }
    const std::int64_t dx = this->Sx * this->Step[0], dy = this->Sy * this->Step[1], dz = this->Sz * this->Step[2];
    const float v000 = static_cast<float>(d[0]), v100 = static_cast<float>(d[dx]);
    const float v010 = static_cast<float>(d[dy]), v110 = static_cast<float>(d[dx + dy]);
    const float v001 = static_cast<float>(d[dz]), v101 = static_cast<float>(d[dx + dz]);
    const float v011 = static_cast<float>(d[dy + dz]), v111 = static_cast<float>(d[dx + dy + dz]);
    const float x00 = v000 + c.F[0] * (v100 - v000), x10 = v010 + c.F[0] * (v110 - v010);
    const float x01 = v001 + c.F[0] * (v101 - v001), x11 = v011 + c.F[0] * (v111 - v011);
    const float y0 = x00 + c.F[1] * (x10 - x00), y1 = x01 + c.F[1] * (x11 - x01);
    return y0 + c.F[2] * (y1 - y0);
  }

  inline void Gradient(const Cell& c, float g[3]) const
  {
    const float* G = this->V.Gradient;
    const std::int64_t dx = this->Sx * this->Step[0], dy = this->Sy * this->Step[1], dz = this->Sz * this->Step[2];
    if (!this->V.Linear)
    {
      const std::int64_t o = c.Base + (c.F[0] >= 0.5f ? dx : 0) + (c.F[1] >= 0.5f ? dy : 0) + (c.F[2] >= 0.5f ? dz : 0);
      g[0] = G[3 * o];
      g[1] = G[3 * o + 1];
      g[2] = G[3 * o + 2];
      return;
    }
    const std::int64_t o[8] = { c.Base, c.Base + dx, c.Base + dy, c.Base + dx + dy, c.Base + dz, c.Base + dx + dz,
      c.Base + dy + dz, c.Base + dx + dy + dz };
    const float w[8] = { (1 - c.F[0]) * (1 - c.F[1]) * (1 - c.F[2]), c.F[0] * (1 - c.F[1]) * (1 - c.F[2]),
      (1 - c.F[0]) * c.F[1] * (1 - c.F[2]), c.F[0] * c.F[1] * (1 - c.F[2]), (1 - c.F[0]) * (1 - c.F[1]) * c.F[2],
      c.F[0] * (1 - c.F[1]) * c.F[2], (1 - c.F[0]) * c.F[1] * c.F[2], c.F[0] * c.F[1] * c.F[2] };
    g[0] = g[1] = g[2] = 0;
    for (int k = 0; k < 8; ++k)
    {
      g[0] += w[k] * G[3 * o[k]];
      g[1] += w[k] * G[3 * o[k] + 1];
      g[2] += w[k] * G[3 * o[k] + 2];
    }
  }

private:
  const VolumeSamples<T>& V;
  std::int64_t Sx, Sy, Sz;
  float Max[3];
  int Step[3];
};

// The shading model of ShadingParameters in float, with what is constant along a ray (the
// half vector) set once per ray and the specular power looked up in a table (std::pow per
// sample costs more than the rest of the shading).
struct Shader
{
  float L[3], Ambient, Diffuse, Specular, LightColor[3];
  std::vector<float> Power; // |N.H|^p sampled on [0, 1]
  int PowerLast = 0;

  explicit Shader(const ShadingParameters& s)
  {
    for (int a = 0; a < 3; ++a)
    {
      this->L[a] = static_cast<float>(s.LightDirection[a]);
      this->LightColor[a] = static_cast<float>(s.LightColor[a]);
    }
    this->Ambient = static_cast<float>(s.Ambient);
    this->Diffuse = static_cast<float>(s.Diffuse);
    this->Specular = static_cast<float>(s.Specular);
    if (s.Enabled)
    {
      this->Power.resize(4097);
      this->PowerLast = static_cast<int>(this->Power.size()) - 1;
      for (int i = 0; i <= this->PowerLast; ++i)
      {
        this->Power[i] = static_cast<float>(std::pow(static_cast<double>(i) / this->PowerLast, s.SpecularPower));
      }
    }
  }

  // The half vector for v, the unit direction towards the eye (data frame).
  void HalfVector(const float v[3], float H[3]) const
  {
    float h[3] = { this->L[0] + v[0], this->L[1] + v[1], this->L[2] + v[2] };
    const float hl = std::sqrt(h[0] * h[0] + h[1] * h[1] + h[2] * h[2]);
    for (int a = 0; a < 3; ++a)
    {
      H[a] = hl > 0 ? h[a] / hl : 0.0f;
    }
  }

  inline void Shade(const float g[3], const float H[3], float c[3]) const
  {
    const float len = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
    if (!(len > 1e-12f))
    {
      const float k = this->Ambient + this->Diffuse;
      c[0] *= k;
      c[1] *= k;
      c[2] *= k;
      return;
    }
    const float inv = 1.0f / len;
    const float nl = std::fabs(g[0] * this->L[0] + g[1] * this->L[1] + g[2] * this->L[2]) * inv;
    const float nh = std::min(1.0f, std::fabs(g[0] * H[0] + g[1] * H[1] + g[2] * H[2]) * inv);
    const float u = nh * this->PowerLast;
    const int i = std::min(static_cast<int>(u), this->PowerLast - 1);
    const float f = u - static_cast<float>(i);
    const float power = this->Power[i] + f * (this->Power[i + 1] - this->Power[i]);
    const float diffuse = this->Ambient + this->Diffuse * nl;
    const float specular = this->Specular * power;
    for (int a = 0; a < 3; ++a)
    {
      c[a] = c[a] * diffuse + specular * this->LightColor[a];
    }
  }
};
} // anonymous namespace

//------------------------------------------------------------------------------
void RayGeometry::Prepare()
{
  const Matrix4 ndcFromWorld = Invert(this->WorldFromNDC);
  const Matrix4 worldFromIndex = Invert(this->IndexFromWorld);
  this->NDCFromIndex = Multiply(ndcFromWorld, worldFromIndex);
  // Near and far points of a pixel's ray are linear in its NDC (x, y) in homogeneous index
  // coordinates: the per-pixel work is two divisions and a normalisation in world length.
  const Matrix4 indexFromNDC = Multiply(this->IndexFromWorld, this->WorldFromNDC);
  const double eye4[4] = { this->Eye[0], this->Eye[1], this->Eye[2], 1 };
  const double view4[4] = { this->ViewDirection[0], this->ViewDirection[1], this->ViewDirection[2], 0 };
  double eyeIndex[4], viewIndex[4];
  Transform(this->IndexFromWorld, eye4, eyeIndex);
  Transform(this->IndexFromWorld, view4, viewIndex);
  const std::size_t n = static_cast<std::size_t>(this->Width) * this->Height;
  this->Origins.resize(3 * n);
  this->Directions.resize(3 * n);
  vtkSMPTools::For(0, this->Height, [&](vtkIdType j0, vtkIdType j1) {
    for (vtkIdType j = j0; j < j1; ++j)
    {
      for (int i = 0; i < this->Width; ++i)
      {
        double x, y;
        this->PixelToNDC(i, static_cast<double>(j), x, y);
        double nearI[3], farI[3], d[3];
        double nw = 0, fw = 0;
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
          const double w = worldFromIndex[4 * r] * d[0] + worldFromIndex[4 * r + 1] * d[1] + worldFromIndex[4 * r + 2] * d[2];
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
            const double w = worldFromIndex[4 * r] * nearI[0] + worldFromIndex[4 * r + 1] * nearI[1] +
              worldFromIndex[4 * r + 2] * nearI[2] + worldFromIndex[4 * r + 3];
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
  if (this->EdgeToEdge)
  {
    x = this->ViewportWidth > 1 ? 2.0 * (this->X0 + i) / (this->ViewportWidth - 1) - 1.0 : 0.0;
    y = this->ViewportHeight > 1 ? 2.0 * (this->Y0 + j) / (this->ViewportHeight - 1) - 1.0 : 0.0;
  }
  else
  {
    x = 2.0 * (this->X0 + i + 0.5) / this->ViewportWidth - 1.0;
    y = 2.0 * (this->Y0 + j + 0.5) / this->ViewportHeight - 1.0;
  }
}

void RayGeometry::NDCToPixel(double x, double y, double& i, double& j) const
{
  if (this->EdgeToEdge)
  {
    i = (x + 1) * 0.5 * std::max(this->ViewportWidth - 1, 1) - this->X0;
    j = (y + 1) * 0.5 * std::max(this->ViewportHeight - 1, 1) - this->Y0;
  }
  else
  {
    i = (x + 1) * 0.5 * this->ViewportWidth - this->X0 - 0.5;
    j = (y + 1) * 0.5 * this->ViewportHeight - this->Y0 - 0.5;
  }
}

void RayGeometry::WorldRay(int i, int j, double origin[3], double direction[3]) const
{
  double x, y;
  this->PixelToNDC(i, j, x, y);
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

//------------------------------------------------------------------------------
void ClassificationTables::CorrectForStep(double step, double unit)
{
  this->CorrectedOpacity.resize(this->Opacity.size());
  const double exponent = unit > 0 ? step / unit : 1.0;
  for (std::size_t i = 0; i < this->Opacity.size(); ++i)
  {
    const double a = std::min(std::max(static_cast<double>(this->Opacity[i]), 0.0), 1.0);
    this->CorrectedOpacity[i] = static_cast<float>(1.0 - std::pow(1.0 - a, exponent));
  }
}

//------------------------------------------------------------------------------
void Occupancy::BuildFaces()
{
  const CubeLattice& L = this->Lattice;
  this->Faces.clear();
  auto filled = [&](int i, int j, int k) {
    return i >= 0 && j >= 0 && k >= 0 && i < L.CubeDims[0] && j < L.CubeDims[1] && k < L.CubeDims[2] &&
      this->NonEmpty[L.CubeIndex(i, j, k)] != 0;
  };
  for (int k = 0; k < L.CubeDims[2]; ++k)
  {
    for (int j = 0; j < L.CubeDims[1]; ++j)
    {
      for (int i = 0; i < L.CubeDims[0]; ++i)
      {
        const std::int64_t c = L.CubeIndex(i, j, k);
        if (!this->NonEmpty[c])
        {
          continue;
        }
        const int n[6][3] = { { i - 1, j, k }, { i + 1, j, k }, { i, j - 1, k }, { i, j + 1, k }, { i, j, k - 1 },
          { i, j, k + 1 } };
        for (int f = 0; f < 6; ++f)
        {
          if (!filled(n[f][0], n[f][1], n[f][2]))
          {
            this->Faces.emplace_back(c, f);
          }
        }
      }
    }
  }
}

//------------------------------------------------------------------------------
void ScanConvert(const Occupancy& occupancy, const RayGeometry& g, RayBounds& bounds)
{
  const int W = g.Width, H = g.Height;
  bounds.Width = W;
  bounds.Height = H;
  bounds.Front.assign(static_cast<std::size_t>(W) * H, InfF);
  bounds.Back.assign(static_cast<std::size_t>(W) * H, -InfF);
  const CubeLattice& L = occupancy.Lattice;
  const std::size_t nf = occupancy.Faces.size();

  // A perspective eye in (or right next to) a non-empty cube starts its rays inside the
  // visible set: no face in front of it bounds them from the front, so they start at 0.
  bool eyeInside = false;
  if (g.Perspective)
  {
    const double e4[4] = { g.Eye[0], g.Eye[1], g.Eye[2], 1 };
    double ei[4];
    Transform(g.IndexFromWorld, e4, ei);
    int cell[3];
    for (int a = 0; a < 3; ++a)
    {
      cell[a] = static_cast<int>(std::floor(ei[a] / L.CubeSize[a]));
    }
    for (int dz = -1; dz <= 1 && !eyeInside; ++dz)
    {
      for (int dy = -1; dy <= 1 && !eyeInside; ++dy)
      {
        for (int dx = -1; dx <= 1 && !eyeInside; ++dx)
        {
          const int i = cell[0] + dx, j = cell[1] + dy, k = cell[2] + dz;
          eyeInside = i >= 0 && j >= 0 && k >= 0 && i < L.CubeDims[0] && j < L.CubeDims[1] && k < L.CubeDims[2] &&
            occupancy.NonEmpty[L.CubeIndex(i, j, k)];
        }
      }
    }
  }

  // Project every face once: its plane, and its corners in pixel coordinates after clipping
  // the quad to the half space in front of the eye (w > 0); the clipped quad has up to 5.
  struct Face
  {
    int Axis;
    float Plane;
    int N;             // vertices after clipping (0: entirely behind the eye)
    double X[5], Y[5];
    int Box[4];        // pixel bounding box, inclusive
    double Edge[5][3]; // inward edge functions a x + b y + c, unit normals, widened
  };
  std::vector<Face> faces(nf);
  const double wMin = 1e-6;
  vtkSMPTools::For(0, static_cast<vtkIdType>(nf), [&](vtkIdType f0, vtkIdType f1) {
    for (vtkIdType f = f0; f < f1; ++f)
    {
      const std::int64_t c = occupancy.Faces[f].first;
      const int side = occupancy.Faces[f].second;
      const int ijk[3] = { static_cast<int>(c % L.CubeDims[0]), static_cast<int>((c / L.CubeDims[0]) % L.CubeDims[1]),
        static_cast<int>(c / (static_cast<std::int64_t>(L.CubeDims[0]) * L.CubeDims[1])) };
      double lo[3], hi[3];
      for (int a = 0; a < 3; ++a)
      {
        lo[a] = L.FirstSample(a, ijk[a]);
        hi[a] = L.LastSample(a, ijk[a]);
      }
      Face& F = faces[f];
      F.Axis = side / 2;
      F.Plane = static_cast<float>(side % 2 ? hi[F.Axis] : lo[F.Axis]);
      const int u = (F.Axis + 1) % 3, v = (F.Axis + 2) % 3;
      // Corners in clip space, then Sutherland-Hodgman against w = wMin.
      double quad[4][4];
      for (int k = 0; k < 4; ++k)
      {
        double p[4];
        p[F.Axis] = F.Plane;
        p[u] = (k == 1 || k == 2) ? hi[u] : lo[u];
        p[v] = (k >= 2) ? hi[v] : lo[v];
        p[3] = 1;
        Transform(g.NDCFromIndex, p, quad[k]);
      }
      double poly[5][4];
      int n = 0;
      for (int k = 0; k < 4; ++k)
      {
        const double* a = quad[k];
        const double* b = quad[(k + 1) % 4];
        const bool ina = a[3] >= wMin, inb = b[3] >= wMin;
        if (ina)
        {
          std::copy(a, a + 4, poly[n++]);
        }
        if (ina != inb)
        {
          const double s = (wMin - a[3]) / (b[3] - a[3]);
          for (int r = 0; r < 4; ++r)
          {
            poly[n][r] = a[r] + s * (b[r] - a[r]);
          }
          ++n;
        }
      }
      F.N = n;
      if (n < 3)
      {
        F.N = 0;
        F.Box[0] = 1;
        F.Box[1] = 0;
        continue;
      }
      double x0 = Inf, x1 = -Inf, y0 = Inf, y1 = -Inf;
      for (int k = 0; k < n; ++k)
      {
        g.NDCToPixel(poly[k][0] / poly[k][3], poly[k][1] / poly[k][3], F.X[k], F.Y[k]);
        x0 = std::min(x0, F.X[k]);
        x1 = std::max(x1, F.X[k]);
        y0 = std::min(y0, F.Y[k]);
        y1 = std::max(y1, F.Y[k]);
      }
      // Edge functions with unit normals pointing inside (the sign of the area gives the
      // orientation), shifted outward by 0.01 pixel so coverage is conservative.
      double area = 0;
      for (int k = 0; k < n; ++k)
      {
        area += F.X[k] * F.Y[(k + 1) % n] - F.X[(k + 1) % n] * F.Y[k];
      }
      const double orient = area >= 0 ? 1.0 : -1.0;
      for (int k = 0; k < n; ++k)
      {
        const double ex = F.X[(k + 1) % n] - F.X[k], ey = F.Y[(k + 1) % n] - F.Y[k];
        const double len = std::sqrt(ex * ex + ey * ey);
        const double inv = len > 0 ? orient / len : 0;
        F.Edge[k][0] = -ey * inv;
        F.Edge[k][1] = ex * inv;
        F.Edge[k][2] = -(F.Edge[k][0] * F.X[k] + F.Edge[k][1] * F.Y[k]) + 0.01;
      }
      // One pixel of margin around the bounding box (clamped: far-away vertices of a face
      // clipped close to the eye can lie far outside the image).
      auto clampToInt = [](double v, int lo2, int hi2) {
        return static_cast<int>(std::min(std::max(v, static_cast<double>(lo2)), static_cast<double>(hi2)));
      };
      F.Box[0] = clampToInt(std::floor(x0) - 1, 0, W - 1);
      F.Box[1] = clampToInt(std::ceil(x1) + 1, -1, W - 1);
      F.Box[2] = clampToInt(std::floor(y0) - 1, 0, H - 1);
      F.Box[3] = clampToInt(std::ceil(y1) + 1, -1, H - 1);
      if (x1 < -1 || y1 < -1 || x0 > W || y0 > H)
      {
        F.Box[1] = -1; // off screen
      }
    }
  });

  // Rasterize by bands of rows, so each pixel is written by one thread only.
  const int band = 8;
  vtkSMPTools::For(0, (H + band - 1) / band, [&](vtkIdType b0, vtkIdType b1) {
    for (vtkIdType b = b0; b < b1; ++b)
    {
      const int r0 = static_cast<int>(b) * band, r1 = std::min(H, r0 + band);
      for (const Face& F : faces)
      {
        const int y0 = std::max(F.Box[2], r0), y1 = std::min(F.Box[3], r1 - 1);
        if (y0 > y1 || F.Box[0] > F.Box[1] || F.N == 0)
        {
          continue;
        }
        for (int y = y0; y <= y1; ++y)
        {
          for (int x = F.Box[0]; x <= F.Box[1]; ++x)
          {
            bool inside = true;
            for (int k = 0; k < F.N && inside; ++k)
            {
              inside = F.Edge[k][0] * x + F.Edge[k][1] * y + F.Edge[k][2] >= 0;
            }
            if (!inside)
            {
              continue;
            }
            const std::size_t p = static_cast<std::size_t>(y) * W + x;
            const float o = g.Origins[3 * p + F.Axis], d = g.Directions[3 * p + F.Axis];
            if (std::fabs(d) < 1e-20f)
            {
              continue; // edge-on: the cube's other faces bound this ray
            }
            const float t = (F.Plane - o) / d;
            bounds.Front[p] = std::min(bounds.Front[p], t);
            bounds.Back[p] = std::max(bounds.Back[p], t);
          }
        }
      }
    }
  });
  if (eyeInside)
  {
    for (std::size_t p = 0; p < bounds.Front.size(); ++p)
    {
      if (bounds.Back[p] >= 0)
      {
        bounds.Front[p] = 0;
      }
    }
  }

  // Bounding rectangle of the pixels that meet anything.
  bounds.X0 = W;
  bounds.X1 = 0;
  bounds.Y0 = H;
  bounds.Y1 = 0;
  for (int y = 0; y < H; ++y)
  {
    for (int x = 0; x < W; ++x)
    {
      const std::size_t p = static_cast<std::size_t>(y) * W + x;
      if (bounds.Front[p] <= bounds.Back[p])
      {
        bounds.X0 = std::min(bounds.X0, x);
        bounds.X1 = std::max(bounds.X1, x + 1);
        bounds.Y0 = std::min(bounds.Y0, y);
        bounds.Y1 = std::max(bounds.Y1, y + 1);
      }
    }
  }
  if (bounds.X0 >= bounds.X1)
  {
    bounds.X0 = bounds.X1 = bounds.Y0 = bounds.Y1 = 0;
  }
}

//------------------------------------------------------------------------------
namespace
{
// Front-to-back integration of one ray over the sample indices [kBegin, kEnd).
template <typename T>
struct RayIntegrator
{
  const Sampler<T>& S;
  const ClassificationTables& Tables;
  const ShadingParameters& Shading;
  const Shader& Lighting;
  const VolumeSamples<T>& Volume;
  bool NeedGradient;
  float Scale, Shift; // table coordinate u = v * Scale + Shift
  float GradientScale;
  float Terminate;

  // Accumulators of one ray.
  float C[4];
  float Depth;
  float View[3];
  float Half[3];
  std::int64_t Samples, Visible;

  void Begin(const float* d)
  {
    this->C[0] = this->C[1] = this->C[2] = this->C[3] = 0;
    this->Depth = InfF;
    this->Samples = this->Visible = 0;
    if (this->Shading.Enabled)
    {
      // Towards the eye, in the data frame.
      float v[3];
      float len = 0;
      for (int a = 0; a < 3; ++a)
      {
        v[a] = -d[a] * static_cast<float>(this->Volume.Spacing[a]);
        len += v[a] * v[a];
      }
      len = std::sqrt(len);
      for (int a = 0; a < 3; ++a)
      {
        this->View[a] = len > 0 ? v[a] / len : 0;
      }
      this->Lighting.HalfVector(this->View, this->Half);
    }
  }

  // Returns true when the ray is opaque enough to stop.
  bool Run(const float* o, const float* d, double step, std::int64_t kBegin, std::int64_t kEnd, bool terminate)
  {
    // Everything the loop touches in locals: stores to the accumulators could otherwise alias
    // the float tables and members, and the compiler would reload them on every sample.
    const float* opacity = this->Tables.CorrectedOpacity.data();
    const float* color = this->Tables.Color.data();
    const float* gradientOpacity = this->Tables.GradientOpacity.data();
    const int gradientSize = static_cast<int>(this->Tables.GradientOpacity.size());
    const int size = this->Tables.Size;
    const float scale = this->Scale, shift = this->Shift, gradientScale = this->GradientScale;
    const float stop = terminate ? this->Terminate : 2.0f;
    const bool needGradient = this->NeedGradient, shade = this->Shading.Enabled;
    const float o0 = o[0], o1 = o[1], o2 = o[2], d0 = d[0], d1 = d[1], d2 = d[2];
    float c0 = this->C[0], c1 = this->C[1], c2 = this->C[2], c3 = this->C[3];
    float depth = this->Depth;
    std::int64_t visible = 0;
    bool done = false;
    std::int64_t k = kBegin;
    for (; k < kEnd; ++k)
    {
      const float t = static_cast<float>(static_cast<double>(k) * step);
      const float p[3] = { o0 + t * d0, o1 + t * d1, o2 + t * d2 };
      const Cell cell = this->S.Locate(p);
      const float u = this->S.Value(cell) * scale + shift;
      float a = Lookup(opacity, size, u);
      if (!(a > 0))
      {
        continue;
      }
      float rgb[3];
      LookupColor(color, size, u, rgb);
      if (needGradient)
      {
        float g[3];
        this->S.Gradient(cell, g);
        if (gradientSize > 1)
        {
          const float m = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
          a *= Lookup(gradientOpacity, gradientSize, m * gradientScale);
          if (!(a > 0))
          {
            continue;
          }
        }
        if (shade)
        {
          this->Lighting.Shade(g, this->Half, rgb);
        }
      }
      ++visible;
      depth = depth == InfF ? t : depth;
      const float w = (1.0f - c3) * a;
      c0 += w * rgb[0];
      c1 += w * rgb[1];
      c2 += w * rgb[2];
      c3 += w;
      if (c3 >= stop)
      {
        done = true;
        ++k;
        break;
      }
    }
    this->C[0] = c0;
    this->C[1] = c1;
    this->C[2] = c2;
    this->C[3] = c3;
    this->Depth = depth;
    this->Samples += k - kBegin;
    this->Visible += visible;
    return done;
  }
};

// First sample index at or after t (samples at k * step).
inline std::int64_t FirstSampleAt(double t, double step)
{
  return static_cast<std::int64_t>(std::ceil(t / step));
}
} // anonymous namespace

template <typename T>
void CastRays(const VolumeSamples<T>& volume, const ClassificationTables& tables, const ShadingParameters& shading,
  const Occupancy& occupancy, const RayBounds* bounds, const RayGeometry& g, const CastOptions& options,
  const float* maxDistance, std::vector<float>& rgba, std::vector<float>& depth, CastStatistics& statistics)
{
  const int W = g.Width, H = g.Height;
  rgba.assign(4 * static_cast<std::size_t>(W) * H, 0.0f);
  depth.assign(static_cast<std::size_t>(W) * H, InfF);
  statistics = CastStatistics();
  if (tables.Size < 2 || tables.CorrectedOpacity.size() != static_cast<std::size_t>(tables.Size) ||
    tables.Color.size() != 3 * static_cast<std::size_t>(tables.Size))
  {
    throw std::invalid_argument("vtkparc: classification tables are not prepared");
  }
  if (!(options.SampleDistance > 0))
  {
    throw std::invalid_argument("vtkparc: the sample distance must be positive");
  }
  const bool skip = options.SkipEmptySpace && bounds && bounds->Width == W && bounds->Height == H;
  const Sampler<T> sampler(volume);
  double lo[3], hi[3];
  for (int a = 0; a < 3; ++a)
  {
    const bool set = options.Bounds[2 * a] <= options.Bounds[2 * a + 1];
    lo[a] = set ? options.Bounds[2 * a] : 0.0;
    hi[a] = set ? options.Bounds[2 * a + 1] : volume.Dims[a] - 1.0;
  }
  const double step = options.SampleDistance;
  const double range = tables.ScalarMax - tables.ScalarMin;
  const float scale = static_cast<float>(range > 0 ? (tables.Size - 1) / range : 0.0);
  const float shift = static_cast<float>(-tables.ScalarMin * scale);
  const bool needGradient = volume.Gradient && (shading.Enabled || !tables.GradientOpacity.empty());
  const float gradientScale = static_cast<float>(
    tables.GradientOpacity.size() > 1 && tables.GradientMax > 0 ? (tables.GradientOpacity.size() - 1) / tables.GradientMax
                                                                 : 0.0);
  const CubeLattice& L = occupancy.Lattice;
  const bool walk = skip && !occupancy.NonEmpty.empty();

  const int rx0 = skip ? bounds->X0 : 0, rx1 = skip ? bounds->X1 : W;
  const int ry0 = skip ? bounds->Y0 : 0, ry1 = skip ? bounds->Y1 : H;
  std::vector<std::array<std::int64_t, 4>> rowStats(static_cast<std::size_t>(H), { { 0, 0, 0, 0 } });
  const Shader lighting(shading);

  vtkSMPTools::For(ry0, ry1, 1, [&](vtkIdType j0, vtkIdType j1) {
    RayIntegrator<T> ray{ sampler, tables, shading, lighting, volume, needGradient, scale, shift, gradientScale,
      static_cast<float>(options.EarlyTerminationOpacity), {}, 0, {}, {}, 0, 0 };
    for (vtkIdType j = j0; j < j1; ++j)
    {
      auto& stats = rowStats[j];
      for (int i = rx0; i < rx1; ++i)
      {
        const std::size_t p = static_cast<std::size_t>(j) * W + i;
        const float* o = &g.Origins[3 * p];
        const float* d = &g.Directions[3 * p];
        double od[3] = { o[0], o[1], o[2] }, dd[3] = { d[0], d[1], d[2] };
        double t0 = 0, t1 = Inf;
        if (maxDistance)
        {
          t1 = std::min(t1, static_cast<double>(maxDistance[p]));
        }
        // A hair (1e-4 of a cube) in ray distance: PARC bounds and cube runs are widened by it
        // so that rounding in a boundary distance never drops a sample of a non-empty cube;
        // what the hair adds lies in empty cubes, where the opacity is zero.
        const double hair = 1e-4 * std::min({ L.CubeSize[0], L.CubeSize[1], L.CubeSize[2] }) /
          std::max({ std::fabs(dd[0]), std::fabs(dd[1]), std::fabs(dd[2]), 1e-30 });
        if (skip)
        {
          if (!(bounds->Front[p] <= bounds->Back[p]))
          {
            continue;
          }
          t0 = std::max(t0, static_cast<double>(bounds->Front[p]) - hair);
          t1 = std::min(t1, static_cast<double>(bounds->Back[p]) + hair);
        }
        if (!ClipToBox(od, dd, lo, hi, t0, t1))
        {
          continue;
        }
        // The sample indices this ray may take: the clipped interval, within the window.
        std::int64_t kLo = FirstSampleAt(t0, step), kHi = static_cast<std::int64_t>(std::floor(t1 / step)) + 1;
        if (options.SampleWindow)
        {
          kLo = std::max(kLo, options.SampleWindow[2 * p]);
          kHi = std::min(kHi, options.SampleWindow[2 * p + 1]);
          if (kLo >= kHi)
          {
            continue;
          }
        }
        ++stats[0];
        ray.Begin(d);
        bool done = false;
        if (!walk)
        {
          ray.Run(o, d, step, kLo, kHi, options.EarlyTermination);
          done = ray.C[3] >= ray.Terminate && options.EarlyTermination;
        }
        else
        {
          // 3D DDA over the cube lattice from t0 to t1, sampling runs of non-empty cubes
          // (each widened by the hair).
          const double tMid = t0;
          int cell[3], stepDir[3];
          double tNext[3], tDelta[3];
          for (int a = 0; a < 3; ++a)
          {
            const double c = L.CubeSize[a];
            const double x = od[a] + tMid * dd[a];
            cell[a] = std::min(std::max(static_cast<int>(std::floor(x / c)), 0), L.CubeDims[a] - 1);
            if (dd[a] > 0)
            {
              stepDir[a] = 1;
              tNext[a] = ((cell[a] + 1) * c - od[a]) / dd[a];
              tDelta[a] = c / dd[a];
            }
            else if (dd[a] < 0)
            {
              stepDir[a] = -1;
              tNext[a] = (cell[a] * c - od[a]) / dd[a];
              tDelta[a] = -c / dd[a];
            }
            else
            {
              stepDir[a] = 0;
              tNext[a] = Inf;
              tDelta[a] = Inf;
            }
          }
          double t = t0;
          double runStart = -1;
          std::int64_t nextK = kLo; // never sample an index twice
          const std::int64_t lastK = kHi - 1;
          while (t <= t1 && !done)
          {
            const int a = tNext[0] < tNext[1] ? (tNext[0] < tNext[2] ? 0 : 2) : (tNext[1] < tNext[2] ? 1 : 2);
            const double tExit = std::min(tNext[a], t1);
            const bool inside = cell[0] >= 0 && cell[1] >= 0 && cell[2] >= 0 && cell[0] < L.CubeDims[0] &&
              cell[1] < L.CubeDims[1] && cell[2] < L.CubeDims[2];
            const bool filled = inside && occupancy.NonEmpty[L.CubeIndex(cell[0], cell[1], cell[2])];
            if (filled && runStart < 0)
            {
              runStart = t;
            }
            const bool last = tNext[a] >= t1 || !inside;
            if (runStart >= 0 && (!filled || last))
            {
              const double runEnd = filled ? tExit : t;
              const std::int64_t k0 = std::max(nextK, FirstSampleAt(runStart - hair, step));
              const std::int64_t k1 = std::min(lastK + 1, static_cast<std::int64_t>(std::floor((runEnd + hair) / step)) + 1);
              if (k0 < k1)
              {
                done = ray.Run(o, d, step, k0, k1, options.EarlyTermination);
                nextK = k1;
              }
              runStart = -1;
            }
            if (last)
            {
              break;
            }
            t = tNext[a];
            cell[a] += stepDir[a];
            tNext[a] += tDelta[a];
          }
        }
        stats[1] += ray.Samples;
        stats[2] += ray.Visible;
        stats[3] += done ? 1 : 0;
        float* out = &rgba[4 * p];
        for (int c = 0; c < 4; ++c)
        {
          out[c] = ray.C[c];
        }
        depth[p] = ray.Depth;
      }
    }
  });
  for (const auto& r : rowStats)
  {
    statistics.Rays += r[0];
    statistics.Samples += r[1];
    statistics.VisibleSamples += r[2];
    statistics.EarlyTerminated += r[3];
  }
}

//------------------------------------------------------------------------------
template <typename T>
void ComputeGradients(const VolumeSamples<T>& volume, std::vector<float>& gradient, double& maxMagnitude)
{
  const int nx = volume.Dims[0], ny = volume.Dims[1], nz = volume.Dims[2];
  gradient.resize(3 * static_cast<std::size_t>(nx) * ny * nz);
  std::vector<double> rowMax(nz, 0.0);
  vtkSMPTools::For(0, nz, [&](vtkIdType z0, vtkIdType z1) {
    for (vtkIdType z = z0; z < z1; ++z)
    {
      for (int y = 0; y < ny; ++y)
      {
        for (int x = 0; x < nx; ++x)
        {
          const int c[3] = { x, y, static_cast<int>(z) };
          float g[3];
          for (int a = 0; a < 3; ++a)
          {
            int lo[3] = { c[0], c[1], c[2] }, hi[3] = { c[0], c[1], c[2] };
            lo[a] = std::max(c[a] - 1, 0);
            hi[a] = std::min(c[a] + 1, volume.Dims[a] - 1);
            const double span = (hi[a] - lo[a]) * volume.Spacing[a];
            const double vl = static_cast<double>(volume.Data[lo[0] + nx * (lo[1] + static_cast<std::int64_t>(ny) * lo[2])]);
            const double vh = static_cast<double>(volume.Data[hi[0] + nx * (hi[1] + static_cast<std::int64_t>(ny) * hi[2])]);
            g[a] = span > 0 ? static_cast<float>((vh - vl) / span) : 0.0f;
          }
          const std::size_t p = 3 * (x + nx * (y + static_cast<std::size_t>(ny) * z));
          gradient[p] = g[0];
          gradient[p + 1] = g[1];
          gradient[p + 2] = g[2];
          rowMax[z] = std::max(rowMax[z], std::sqrt(static_cast<double>(g[0]) * g[0] + g[1] * g[1] + g[2] * g[2]));
        }
      }
    }
  });
  maxMagnitude = 0;
  for (double m : rowMax)
  {
    maxMagnitude = std::max(maxMagnitude, m);
  }
}

//------------------------------------------------------------------------------
template <typename T>
void ReferenceCast(const VolumeSamples<T>& volume, const ReferenceFunctions& fn, const ShadingParameters& shading,
  const RayGeometry& g, double step, const float* maxDistance, std::vector<float>& rgba)
{
  const int W = g.Width, H = g.Height;
  const int nx = volume.Dims[0], ny = volume.Dims[1], nz = volume.Dims[2];
  rgba.assign(4 * static_cast<std::size_t>(W) * H, 0.0f);
  auto at = [&](int x, int y, int z) {
    x = std::min(std::max(x, 0), nx - 1);
    y = std::min(std::max(y, 0), ny - 1);
    z = std::min(std::max(z, 0), nz - 1);
    return static_cast<double>(volume.Data[x + nx * (y + static_cast<std::int64_t>(ny) * z)]);
  };
  // Central-difference gradient at a voxel, one-sided at the border, in the data frame.
  auto voxelGradient = [&](int x, int y, int z, double out[3]) {
    const int c[3] = { x, y, z };
    for (int a = 0; a < 3; ++a)
    {
      int lo[3] = { x, y, z }, hi[3] = { x, y, z };
      lo[a] = std::max(c[a] - 1, 0);
      hi[a] = std::min(c[a] + 1, volume.Dims[a] - 1);
      const double span = (hi[a] - lo[a]) * volume.Spacing[a];
      out[a] = span > 0 ? (at(hi[0], hi[1], hi[2]) - at(lo[0], lo[1], lo[2])) / span : 0.0;
    }
  };
  const double exponent = fn.OpacityUnitDistance > 0 ? step / fn.OpacityUnitDistance : 1.0;
  const double lo[3] = { 0, 0, 0 };
  const double hi[3] = { nx - 1.0, ny - 1.0, nz - 1.0 };
  vtkSMPTools::For(0, H, [&](vtkIdType j0, vtkIdType j1) {
    for (vtkIdType j = j0; j < j1; ++j)
    {
      for (int i = 0; i < W; ++i)
      {
        double o[3], d[3];
        g.IndexRay(i, static_cast<int>(j), o, d);
        double t0 = 0, t1 = Inf;
        const std::size_t p = static_cast<std::size_t>(j) * W + i;
        if (maxDistance)
        {
          t1 = maxDistance[p];
        }
        if (!ClipToBox(o, d, lo, hi, t0, t1))
        {
          continue;
        }
        double view[3] = { -d[0] * volume.Spacing[0], -d[1] * volume.Spacing[1], -d[2] * volume.Spacing[2] };
        const double vl = std::sqrt(view[0] * view[0] + view[1] * view[1] + view[2] * view[2]);
        for (double& v : view)
        {
          v /= vl;
        }
        double C[4] = { 0, 0, 0, 0 };
        for (std::int64_t k = static_cast<std::int64_t>(std::ceil(t0 / step)); k * step <= t1; ++k)
        {
          const double t = k * step;
          double x[3];
          int b[3];
          double f[3];
          for (int a = 0; a < 3; ++a)
          {
            x[a] = std::min(std::max(o[a] + t * d[a], lo[a]), hi[a]);
            b[a] = std::min(static_cast<int>(std::floor(x[a])), std::max(volume.Dims[a] - 2, 0));
            f[a] = x[a] - b[a];
          }
          double value = 0, grad[3] = { 0, 0, 0 };
          const bool needGradient = shading.Enabled || fn.GradientOpacity;
          for (int corner = 0; corner < 8; ++corner)
          {
            const int cx = b[0] + (corner & 1), cy = b[1] + ((corner >> 1) & 1), cz = b[2] + ((corner >> 2) & 1);
            double w = ((corner & 1) ? f[0] : 1 - f[0]) * (((corner >> 1) & 1) ? f[1] : 1 - f[1]) *
              (((corner >> 2) & 1) ? f[2] : 1 - f[2]);
            if (!volume.Linear)
            {
              w = (((corner & 1) != 0) == (f[0] >= 0.5) && (((corner >> 1) & 1) != 0) == (f[1] >= 0.5) &&
                    (((corner >> 2) & 1) != 0) == (f[2] >= 0.5))
                ? 1.0
                : 0.0;
            }
            if (w == 0)
            {
              continue;
            }
            value += w * at(cx, cy, cz);
            if (needGradient)
            {
              double gv[3];
              voxelGradient(cx, cy, cz, gv);
              for (int a = 0; a < 3; ++a)
              {
                grad[a] += w * gv[a];
              }
            }
          }
          double alpha = std::min(std::max(fn.Opacity(value), 0.0), 1.0);
          if (fn.GradientOpacity)
          {
            alpha *= fn.GradientOpacity(std::sqrt(grad[0] * grad[0] + grad[1] * grad[1] + grad[2] * grad[2]));
          }
          if (!(alpha > 0))
          {
            continue;
          }
          alpha = 1 - std::pow(1 - alpha, exponent);
          double c[3];
          fn.Color(value, c);
          if (shading.Enabled)
          {
            const double len = std::sqrt(grad[0] * grad[0] + grad[1] * grad[1] + grad[2] * grad[2]);
            if (len > 1e-12)
            {
              const double* L = shading.LightDirection.data();
              double h[3] = { L[0] + view[0], L[1] + view[1], L[2] + view[2] };
              const double hl = std::sqrt(h[0] * h[0] + h[1] * h[1] + h[2] * h[2]);
              double nl = 0, nh = 0;
              for (int a = 0; a < 3; ++a)
              {
                nl += grad[a] / len * L[a];
                nh += grad[a] / len * (hl > 0 ? h[a] / hl : 0);
              }
              const double spec = shading.Specular * std::pow(std::fabs(nh), shading.SpecularPower);
              for (int a = 0; a < 3; ++a)
              {
                c[a] = c[a] * (shading.Ambient + shading.Diffuse * std::fabs(nl)) + spec * shading.LightColor[a];
              }
            }
            else
            {
              for (double& v : c)
              {
                v *= shading.Ambient + shading.Diffuse;
              }
            }
          }
          const double w = (1 - C[3]) * alpha;
          C[0] += w * c[0];
          C[1] += w * c[1];
          C[2] += w * c[2];
          C[3] += w;
        }
        for (int c = 0; c < 4; ++c)
        {
          rgba[4 * p + c] = static_cast<float>(C[c]);
        }
      }
    }
  });
}

#define VTKPARC_INSTANTIATE(T)                                                                     \
  template VTKPARCRENDERING_EXPORT void CastRays<T>(const VolumeSamples<T>&, const ClassificationTables&,      \
    const ShadingParameters&, const Occupancy&, const RayBounds*, const RayGeometry&, const CastOptions&,      \
    const float*, std::vector<float>&, std::vector<float>&, CastStatistics&);                                  \
  template VTKPARCRENDERING_EXPORT void ReferenceCast<T>(const VolumeSamples<T>&, const ReferenceFunctions&,   \
    const ShadingParameters&, const RayGeometry&, double, const float*, std::vector<float>&);                  \
  template VTKPARCRENDERING_EXPORT void ComputeGradients<T>(const VolumeSamples<T>&, std::vector<float>&, double&)
VTKPARC_FOR_EACH_SCALAR_TYPE(VTKPARC_INSTANTIATE);
#undef VTKPARC_INSTANTIATE

} // namespace vtkparc
