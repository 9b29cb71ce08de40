// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
#include "vtkPARCScanConversion.h"

#include "vtkSMPTools.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace vtkparc
{
namespace
{
constexpr double Inf = std::numeric_limits<double>::infinity();
constexpr float InfF = std::numeric_limits<float>::infinity();

} // anonymous namespace

//------------------------------------------------------------------------------
void Occupancy::BuildFaces()
{
  const CubeLattice& L = this->Lattice;
  const std::int64_t n = L.GetNumberOfCubes();
  std::vector<std::uint8_t> masks(static_cast<std::size_t>(n), 0);
  for (int k = 0; k < L.CubeDims[2]; ++k)
  {
    for (int j = 0; j < L.CubeDims[1]; ++j)
    {
      for (int i = 0; i < L.CubeDims[0]; ++i)
      {
        masks[L.CubeIndex(i, j, k)] = BoundaryFaceMask(L, this->NonEmpty, i, j, k);
      }
    }
  }
  // Walk each line of cubes along a side's first in-plane axis u and merge its runs into
  // strips; a strip with the same start and length as one of the line before (along v) grows
  // that one's rectangle instead.
  this->Faces.clear();
  struct Open
  {
    int Start, Count;
    std::size_t Face;
  };
  std::vector<Open> before, now;
  for (int side = 0; side < 6; ++side)
  {
    const int u = (side / 2 + 1) % 3, v = (u + 1) % 3, w = (u + 2) % 3;
    int c[3];
    for (c[w] = 0; c[w] < L.CubeDims[w]; ++c[w])
    {
      before.clear();
      for (c[v] = 0; c[v] < L.CubeDims[v]; ++c[v])
      {
        now.clear();
        std::size_t match = 0; // `before` is ordered by Start
        for (c[u] = 0; c[u] < L.CubeDims[u];)
        {
          if (!((masks[L.CubeIndex(c[0], c[1], c[2])] >> side) & 1))
          {
            ++c[u];
            continue;
          }
          const int start = c[u];
          const std::int64_t first = L.CubeIndex(c[0], c[1], c[2]);
          int count = 0;
          while (c[u] < L.CubeDims[u] && ((masks[L.CubeIndex(c[0], c[1], c[2])] >> side) & 1))
          {
            ++count;
            ++c[u];
          }
          while (match < before.size() && before[match].Start < start)
          {
            ++match;
          }
          if (match < before.size() && before[match].Start == start && before[match].Count == count)
          {
            ++this->Faces[before[match].Face].Rows;
            now.push_back(before[match]);
          }
          else
          {
            this->Faces.push_back({ first, side, count, 1 });
            now.push_back({ start, count, this->Faces.size() - 1 });
          }
        }
        before.swap(now);
      }
    }
  }
  std::sort(this->Faces.begin(), this->Faces.end(),
    [](const FaceStrip& a, const FaceStrip& b)
    { return a.Cube != b.Cube ? a.Cube < b.Cube : a.Side < b.Side; });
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
      cell[a] = static_cast<int>(std::floor((ei[a] - occupancy.Origin[a]) / L.CubeSize[a]));
    }
    for (int dz = -1; dz <= 1 && !eyeInside; ++dz)
    {
      for (int dy = -1; dy <= 1 && !eyeInside; ++dy)
      {
        for (int dx = -1; dx <= 1 && !eyeInside; ++dx)
        {
          const int i = cell[0] + dx, j = cell[1] + dy, k = cell[2] + dz;
          eyeInside = i >= 0 && j >= 0 && k >= 0 && i < L.CubeDims[0] && j < L.CubeDims[1] &&
            k < L.CubeDims[2] && occupancy.NonEmpty[L.CubeIndex(i, j, k)];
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
    int N; // vertices after clipping (0: entirely behind the eye)
    double X[5], Y[5];
    int Box[4];        // pixel bounding box, inclusive
    double Edge[5][3]; // inward edge functions a x + b y + c, unit normals, widened
    // Where each edge crosses row y, x = Cross[k][0] + Cross[k][1] y, and which side is
    // inside: +1 right of it (a > 0), -1 left of it, 0 for an edge too near horizontal to
    // divide by (it bounds rows, not x).
    double Cross[5][2];
    int Side[5];
  };
  std::vector<Face> faces(nf);
  const double wMin = 1e-6;
  vtkSMPTools::For(0, static_cast<vtkIdType>(nf),
    [&](vtkIdType f0, vtkIdType f1)
    {
      for (vtkIdType f = f0; f < f1; ++f)
      {
        const std::int64_t c = occupancy.Faces[f].Cube;
        const int side = occupancy.Faces[f].Side;
        const int ijk[3] = { static_cast<int>(c % L.CubeDims[0]),
          static_cast<int>((c / L.CubeDims[0]) % L.CubeDims[1]),
          static_cast<int>(c / (static_cast<std::int64_t>(L.CubeDims[0]) * L.CubeDims[1])) };
        double lo[3], hi[3];
        for (int a = 0; a < 3; ++a)
        {
          lo[a] = occupancy.Origin[a] + L.FirstSample(a, ijk[a]);
          hi[a] = occupancy.Origin[a] + L.LastSample(a, ijk[a]);
        }
        Face& F = faces[f];
        F.Axis = side / 2;
        F.Plane = static_cast<float>(side % 2 ? hi[F.Axis] : lo[F.Axis]);
        const int u = (F.Axis + 1) % 3, v = (F.Axis + 2) % 3;
        // A rectangle: to the last cube along u and along v.
        hi[u] = occupancy.Origin[u] + L.LastSample(u, ijk[u] + occupancy.Faces[f].Count - 1);
        hi[v] = occupancy.Origin[v] + L.LastSample(v, ijk[v] + occupancy.Faces[f].Rows - 1);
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
          // |a| >= 1e-4 keeps the crossing's rounding (about 1e-16 (|b y| + |c|) / |a|) far
          // below the 0.01 pixel the edge is widened by, for vertices up to ~1e9 pixels away.
          const double a = F.Edge[k][0];
          F.Side[k] = a >= 1e-4 ? 1 : (a <= -1e-4 ? -1 : 0);
          F.Cross[k][0] = F.Side[k] ? -F.Edge[k][2] / a : 0;
          F.Cross[k][1] = F.Side[k] ? -F.Edge[k][1] / a : 0;
        }
        // One pixel of margin around the bounding box (clamped: far-away vertices of a face
        // clipped close to the eye can lie far outside the image).
        auto clampToInt = [](double v, int lo2, int hi2)
        {
          return static_cast<int>(
            std::min(std::max(v, static_cast<double>(lo2)), static_cast<double>(hi2)));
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

  // Rasterize by bands of rows, so each pixel is written by one thread only; each band visits
  // only the faces whose box meets it.
  const int band = 8;
  const int bands = (H + band - 1) / band;
  std::vector<std::vector<int>> bandFaces(static_cast<std::size_t>(bands));
  for (std::size_t f = 0; f < faces.size(); ++f)
  {
    const Face& F = faces[f];
    if (F.N == 0 || F.Box[0] > F.Box[1] || F.Box[2] > F.Box[3])
    {
      continue;
    }
    for (int b = F.Box[2] / band; b <= F.Box[3] / band; ++b)
    {
      bandFaces[b].push_back(static_cast<int>(f));
    }
  }
  vtkSMPTools::For(0, bands,
    [&](vtkIdType b0, vtkIdType b1)
    {
      for (vtkIdType b = b0; b < b1; ++b)
      {
        const int r0 = static_cast<int>(b) * band, r1 = std::min(H, r0 + band);
        for (const int f : bandFaces[b])
        {
          const Face& F = faces[f];
          const int y0 = std::max(F.Box[2], r0), y1 = std::min(F.Box[3], r1 - 1);
          for (int y = y0; y <= y1; ++y)
          {
            // The face is convex: the covered pixels of a row are one run, between where its
            // edges cross the row. The run is computed, not searched for, so a row costs a few
            // operations an edge whatever the face's box (the faces are small: a few pixels a
            // row). It is conservative as the edge test is: an edge's crossing is exact to far
            // less than the hundredth of a pixel it is widened by.
            double lo = F.Box[0], hi = F.Box[1];
            bool empty = false;
            for (int k = 0; k < F.N; ++k)
            {
              const double x = F.Cross[k][0] + F.Cross[k][1] * y;
              if (F.Side[k] > 0)
              {
                lo = std::max(lo, x);
              }
              else if (F.Side[k] < 0)
              {
                hi = std::min(hi, x);
              }
              else
              {
                // Linear in x: outside at both ends of the box is outside along all of it.
                const double r = F.Edge[k][1] * y + F.Edge[k][2];
                empty =
                  empty || (F.Edge[k][0] * F.Box[0] + r < 0 && F.Edge[k][0] * F.Box[1] + r < 0);
              }
            }
            if (empty || !(lo <= hi)) // also false for NaN
            {
              continue;
            }
            // lo, hi lie in [Box[0], Box[1]], so they convert to int; both are >= 0, so the
            // conversion truncates as floor does.
            const int xa = static_cast<int>(lo) + (static_cast<int>(lo) < lo ? 1 : 0);
            const int xb = static_cast<int>(hi);
            for (int x = xa; x <= xb; ++x)
            {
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

  // Bounding rectangle of the pixels that meet anything: per row its first and last such
  // pixel, searched from both ends (the middle of a row is not visited), in locals (stores
  // into `bounds` could alias the bounds arrays and be repeated for every pixel).
  int x0 = W, x1 = 0, y0 = H, y1 = 0;
  for (int y = 0; y < H; ++y)
  {
    const float* front = bounds.Front.data() + static_cast<std::size_t>(y) * W;
    const float* back = bounds.Back.data() + static_cast<std::size_t>(y) * W;
    int first = 0;
    while (first < W && !(front[first] <= back[first]))
    {
      ++first;
    }
    if (first == W)
    {
      continue;
    }
    int last = W - 1;
    while (!(front[last] <= back[last]))
    {
      --last;
    }
    x0 = std::min(x0, first);
    x1 = std::max(x1, last + 1);
    y0 = std::min(y0, y);
    y1 = y + 1;
  }
  if (x0 >= x1)
  {
    x0 = x1 = y0 = y1 = 0;
  }
  bounds.X0 = x0;
  bounds.X1 = x1;
  bounds.Y0 = y0;
  bounds.Y1 = y1;
}

} // namespace vtkparc
