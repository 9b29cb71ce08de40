// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
#include "vtkPARCScanConversion.h"

#include "vtkSMPTools.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

namespace vtkparc
{
namespace
{
constexpr double Inf = std::numeric_limits<double>::infinity();
constexpr float InfF = std::numeric_limits<float>::infinity();

// Whether a perspective eye lies in (or right next to) a non-empty cube: its rays start inside
// the visible set, where no face in front of it bounds them from the front, so they start at 0.
bool EyeInNonEmptyCube(const Occupancy& occupancy, const RayGeometry& g)
{
  if (!g.Perspective)
  {
    return false;
  }
  const CubeLattice& L = occupancy.Lattice;
  const double e4[4] = { g.Eye[0], g.Eye[1], g.Eye[2], 1 };
  double ei[4];
  Transform(g.IndexFromWorld, e4, ei);
  int cell[3];
  for (int a = 0; a < 3; ++a)
  {
    cell[a] = static_cast<int>(std::floor((ei[a] - occupancy.Origin[a]) / L.CubeSize[a]));
  }
  for (int dz = -1; dz <= 1; ++dz)
  {
    for (int dy = -1; dy <= 1; ++dy)
    {
      for (int dx = -1; dx <= 1; ++dx)
      {
        const int i = cell[0] + dx, j = cell[1] + dy, k = cell[2] + dz;
        if (i >= 0 && j >= 0 && k >= 0 && i < L.CubeDims[0] && j < L.CubeDims[1] &&
          k < L.CubeDims[2] && occupancy.NonEmpty[L.CubeIndex(i, j, k)])
        {
          return true;
        }
      }
    }
  }
  return false;
}

// A face strip as scan conversion draws it: its plane, and its projection clipped to the half
// space in front of the eye (up to 5 vertices), as the edges that bound each pixel row's run.
struct ProjectedFace
{
  int Axis;
  float Plane; // in the rays' index space (RayGeometry::RayOffset)
  int
    Box[4]; // pixel bounding box, inclusive; empty (Box[0] > Box[1] or Box[2] > Box[3]): not drawn
  // An edge crosses row y at x = c0 + c1 y. The run of covered pixels starts at or after each
  // of the `Lefts` edges' crossings and ends at or before each of the `Rights` edges'.
  int Lefts, Rights, Flats;
  double Left[5][2], Right[5][2];
  // Edges too near horizontal to divide by (they bound rows, not x): inward edge functions
  // a x + b y + c, inside where >= 0.
  double Flat[5][3];
};

// Clip the face's corners (clip coordinates, in order around it) to w >= wMin and set up its
// edges in pixel coordinates.
void ProjectFace(
  const double quad[4][4], int axis, float plane, const RayGeometry& g, ProjectedFace& F)
{
  const int W = g.Width, H = g.Height;
  const double wMin = 1e-6;
  F.Axis = axis;
  F.Plane = plane;
  F.Lefts = F.Rights = F.Flats = 0;
  F.Box[0] = F.Box[2] = 1;
  F.Box[1] = F.Box[3] = 0;
  // Sutherland-Hodgman against w = wMin; a face wholly in front of the eye (all of them, but
  // for an eye among the cubes) is its quad as it is.
  double poly[5][4];
  const double(*corner)[4] = quad;
  int n = 4;
  if (!(quad[0][3] >= wMin && quad[1][3] >= wMin && quad[2][3] >= wMin && quad[3][3] >= wMin))
  {
    n = 0;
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
    corner = poly;
  }
  if (n < 3)
  {
    return;
  }
  double X[5], Y[5];
  double x0 = Inf, x1 = -Inf, y0 = Inf, y1 = -Inf;
  for (int k = 0; k < n; ++k)
  {
    g.NDCToPixel(corner[k][0] / corner[k][3], corner[k][1] / corner[k][3], X[k], Y[k]);
    x0 = std::min(x0, X[k]);
    x1 = std::max(x1, X[k]);
    y0 = std::min(y0, Y[k]);
    y1 = std::max(y1, Y[k]);
  }
  // Edge functions with unit normals pointing inside (the sign of the area gives the
  // orientation), shifted outward by 0.01 pixel so coverage is conservative.
  double area = 0;
  for (int k = 0; k < n; ++k)
  {
    area += X[k] * Y[(k + 1) % n] - X[(k + 1) % n] * Y[k];
  }
  const double orient = area >= 0 ? 1.0 : -1.0;
  for (int k = 0; k < n; ++k)
  {
    const double ex = X[(k + 1) % n] - X[k], ey = Y[(k + 1) % n] - Y[k];
    const double len = std::sqrt(ex * ex + ey * ey);
    const double inv = len > 0 ? orient / len : 0;
    const double a = -ey * inv, b = ex * inv;
    const double c = -(a * X[k] + b * Y[k]) + 0.01;
    // |a| >= 1e-4 keeps the crossing's rounding (about 1e-16 (|b y| + |c|) / |a|) far below
    // the 0.01 pixel the edge is widened by, for vertices up to ~1e9 pixels away. Inside is
    // right of the crossing where a > 0.
    if (a >= 1e-4)
    {
      F.Left[F.Lefts][0] = -c / a;
      F.Left[F.Lefts++][1] = -b / a;
    }
    else if (a <= -1e-4)
    {
      F.Right[F.Rights][0] = -c / a;
      F.Right[F.Rights++][1] = -b / a;
    }
    else
    {
      F.Flat[F.Flats][0] = a;
      F.Flat[F.Flats][1] = b;
      F.Flat[F.Flats++][2] = c;
    }
  }
  // One pixel of margin around the bounding box (clamped: far-away vertices of a face
  // clipped close to the eye can lie far outside the image).
  const auto clampToInt = [](double value, int lo, int hi)
  {
    return static_cast<int>(
      std::min(std::max(value, static_cast<double>(lo)), static_cast<double>(hi)));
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

// Rows [y0, y1] of a face into the bounds: each covered pixel's ray meets the face's plane at
// t, which widens the pixel's [front, back] to it.
void RasterizeFace(
  const ProjectedFace& F, int y0, int y1, const RayGeometry& g, float* front, float* back)
{
  const int W = g.Width;
  const float* origins = g.Origins.data() + F.Axis;
  const float* directions = g.Directions.data() + F.Axis;
  const float plane = F.Plane; // a local: the stores below could alias F's float
  const double boxLo = F.Box[0], boxHi = F.Box[1];
  for (int y = y0; y <= y1; ++y)
  {
    // The face is convex: the covered pixels of a row are one run, between where its edges
    // cross the row. The run is computed, not searched for, so a row costs a few operations
    // an edge whatever the face's box (the faces are small: a few pixels a row). It is
    // conservative as the edge test is: an edge's crossing is exact to far less than the
    // hundredth of a pixel it is widened by.
    double lo = boxLo, hi = boxHi;
    for (int k = 0; k < F.Lefts; ++k)
    {
      lo = std::max(lo, F.Left[k][0] + F.Left[k][1] * y);
    }
    for (int k = 0; k < F.Rights; ++k)
    {
      hi = std::min(hi, F.Right[k][0] + F.Right[k][1] * y);
    }
    bool empty = false;
    for (int k = 0; k < F.Flats; ++k)
    {
      // Linear in x: outside at both ends of the box is outside along all of it.
      const double r = F.Flat[k][1] * y + F.Flat[k][2];
      empty = empty || (F.Flat[k][0] * boxLo + r < 0 && F.Flat[k][0] * boxHi + r < 0);
    }
    if (empty || !(lo <= hi)) // also false for NaN
    {
      continue;
    }
    // lo, hi lie in [Box[0], Box[1]], so they convert to int; both are >= 0, so the
    // conversion truncates as floor does.
    const int xa = static_cast<int>(lo) + (static_cast<int>(lo) < lo ? 1 : 0);
    const int xb = static_cast<int>(hi);
    const std::size_t row = static_cast<std::size_t>(y) * W;
    for (std::size_t p = row + xa; p <= row + xb; ++p)
    {
      const float o = origins[3 * p], d = directions[3 * p];
      if (std::fabs(d) < 1e-20f)
      {
        continue; // edge-on: the cube's other faces bound this ray
      }
      const float t = (plane - o) / d;
      front[p] = std::min(front[p], t);
      back[p] = std::max(back[p], t);
    }
  }
}

// The bounding rectangle of the pixels that meet anything: per row its first and last such
// pixel, searched from both ends (the middle of a row is not visited), in locals (stores into
// `bounds` could alias the bounds arrays and be repeated for every pixel).
void FindBoundingRectangle(RayBounds& bounds)
{
  const int W = bounds.Width, H = bounds.Height;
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

} // anonymous namespace

//------------------------------------------------------------------------------
void Occupancy::BuildFaces()
{
  const CubeLattice& L = this->Lattice;
  const std::int64_t n = L.GetNumberOfCubes();
  std::vector<std::uint8_t> masks(static_cast<std::size_t>(n), 0);
  std::size_t cube = 0; // CubeIndex order: x fastest
  for (int k = 0; k < L.CubeDims[2]; ++k)
  {
    for (int j = 0; j < L.CubeDims[1]; ++j)
    {
      for (int i = 0; i < L.CubeDims[0]; ++i, ++cube)
      {
        masks[cube] = BoundaryFaceMask(L, this->NonEmpty, i, j, k);
      }
    }
  }
  // Walk each line of cubes along a side's first in-plane axis u and merge its runs into
  // strips; a strip with the same start and length as one of the line before (along v) grows
  // that one's rectangle instead. Cube indices step by the axes' strides (CubeIndex).
  const std::int64_t stride[3] = { 1, L.CubeDims[0],
    static_cast<std::int64_t>(L.CubeDims[0]) * L.CubeDims[1] };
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
    const std::uint8_t bit = static_cast<std::uint8_t>(1u << side);
    const std::int64_t su = stride[u];
    const int nu = L.CubeDims[u];
    for (int cw = 0; cw < L.CubeDims[w]; ++cw)
    {
      before.clear();
      for (int cv = 0; cv < L.CubeDims[v]; ++cv)
      {
        now.clear();
        const std::uint8_t* line = masks.data() + cw * stride[w] + cv * stride[v];
        std::size_t match = 0; // `before` is ordered by Start
        for (int cu = 0; cu < nu;)
        {
          if (!(line[cu * su] & bit))
          {
            ++cu;
            continue;
          }
          const int start = cu;
          const std::int64_t first = (line - masks.data()) + cu * su;
          int count = 0;
          while (cu < nu && (line[cu * su] & bit))
          {
            ++count;
            ++cu;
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
  const bool eyeInside = EyeInNonEmptyCube(occupancy, g);
  // The rays' origins are in their own index space (the whole volume's, for a piece): the
  // faces' planes are moved there for the distances along them.
  const std::array<float, 3> rayOffset = g.RayOffset();

  // A face's corners lie on the lattice's planes, and a corner's clip coordinates are a sum
  // of one product per axis, m[4 r + a] p[a], plus m[4 r + 3] (Transform with p[3] = 1, whose
  // product is exact): so the products are computed once per plane and frame, and a corner
  // costs adds only, in Transform's order (the same bits). Per axis and cube, the planes at
  // its first and at its last sample.
  const Matrix4& m = g.NDCFromIndex;
  std::array<std::vector<std::array<double, 4>>, 3> firstPlane, lastPlane;
  for (int a = 0; a < 3; ++a)
  {
    const int n = L.CubeDims[a];
    firstPlane[a].resize(static_cast<std::size_t>(n));
    lastPlane[a].resize(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i)
    {
      const double lo = occupancy.Origin[a] + L.FirstSample(a, i);
      const double hi = occupancy.Origin[a] + L.LastSample(a, i);
      for (int r = 0; r < 4; ++r)
      {
        firstPlane[a][i][r] = m[4 * r + a] * lo;
        lastPlane[a][i][r] = m[4 * r + a] * hi;
      }
    }
  }

  // Project every face once (ProjectFace): default-initialised, as every face's members are
  // written there.
  std::unique_ptr<ProjectedFace[]> faces(new ProjectedFace[nf]);
  const std::int64_t rowCubes = L.CubeDims[0];
  const std::int64_t planeCubes = rowCubes * L.CubeDims[1];
  vtkSMPTools::For(0, static_cast<vtkIdType>(nf),
    [&](vtkIdType f0, vtkIdType f1)
    {
      for (vtkIdType f = f0; f < f1; ++f)
      {
        const FaceStrip& strip = occupancy.Faces[f];
        const std::int64_t c = strip.Cube;
        const int ijk[3] = { static_cast<int>(c % rowCubes),
          static_cast<int>((c / rowCubes) % L.CubeDims[1]), static_cast<int>(c / planeCubes) };
        const int axis = strip.Side / 2, u = (axis + 1) % 3, v = (axis + 2) % 3;
        // Per axis, the products of the corners' low and high coordinates.
        const double* low[3];
        const double* high[3];
        low[axis] = high[axis] =
          strip.Side % 2 ? lastPlane[axis][ijk[axis]].data() : firstPlane[axis][ijk[axis]].data();
        low[u] = firstPlane[u][ijk[u]].data();
        high[u] = lastPlane[u][ijk[u] + strip.Count - 1].data();
        low[v] = firstPlane[v][ijk[v]].data();
        high[v] = lastPlane[v][ijk[v] + strip.Rows - 1].data();
        double quad[4][4];
        for (int k = 0; k < 4; ++k)
        {
          const bool hu = k == 1 || k == 2, hv = k >= 2;
          const double* p[3];
          p[axis] = low[axis];
          p[u] = hu ? high[u] : low[u];
          p[v] = hv ? high[v] : low[v];
          for (int r = 0; r < 4; ++r)
          {
            quad[k][r] = p[0][r] + p[1][r] + p[2][r] + m[4 * r + 3];
          }
        }
        const double plane = strip.Side % 2
          ? occupancy.Origin[axis] + L.LastSample(axis, ijk[axis])
          : occupancy.Origin[axis] + L.FirstSample(axis, ijk[axis]);
        ProjectFace(quad, axis, static_cast<float>(plane + rayOffset[axis]), g, faces[f]);
      }
    });

  // Rasterize by bands of rows, so each pixel is written by one thread only; each band visits
  // only the faces whose box meets it.
  const int band = 8;
  const int bands = (H + band - 1) / band;
  std::vector<std::vector<int>> bandFaces(static_cast<std::size_t>(bands));
  for (std::size_t f = 0; f < nf; ++f)
  {
    const ProjectedFace& F = faces[f];
    if (F.Box[0] > F.Box[1] || F.Box[2] > F.Box[3])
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
      float* front = bounds.Front.data();
      float* back = bounds.Back.data();
      for (vtkIdType b = b0; b < b1; ++b)
      {
        const int r0 = static_cast<int>(b) * band, r1 = std::min(H, r0 + band);
        for (const int f : bandFaces[b])
        {
          RasterizeFace(faces[f], std::max(faces[f].Box[2], r0), std::min(faces[f].Box[3], r1 - 1),
            g, front, back);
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
  FindBoundingRectangle(bounds);
}

} // namespace vtkparc
