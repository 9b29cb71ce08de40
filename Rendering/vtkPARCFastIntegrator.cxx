// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
#include "vtkPARCFastIntegrator.h"

#include "vtkPARCCubeWalk.h"
#include "vtkPARCScalarTypes.h"
#include "vtkSMPTools.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <type_traits>

namespace vtkparc
{
namespace
{
constexpr double Inf = std::numeric_limits<double>::infinity();
constexpr float InfF = std::numeric_limits<float>::infinity();

} // anonymous namespace

//------------------------------------------------------------------------------
namespace
{
// Front-to-back integration of one ray over the sample indices [kBegin, kEnd).
template <typename T, bool Offset>
struct RayIntegrator
{
  // Integer samples are never NaN: their lookups skip the NaN guard.
  static constexpr bool MayBeNaN = std::is_floating_point<T>::value;
  const Sampler<T, Offset>& S;
  const ClassificationTables& Tables;
  const ShadingParameters& Shading;
  const Shader& Lighting;
  const VolumeSamples<T>& Volume;
  bool NeedGradient;
  TableCoordinate<T> Coordinate; // a sample value's table coordinate
  float GradientScale;           // gradient opacity table coordinate per stored gradient unit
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
  bool Run(const float* o, const float* d, double step, std::int64_t kBegin, std::int64_t kEnd,
    bool terminate)
  {
    // Everything the loop touches in locals: stores to the accumulators could otherwise alias
    // the float tables and members, and the compiler would reload them on every sample.
    const float* gradientOpacity = this->Tables.GradientOpacity.data();
    const int gradientSize = static_cast<int>(this->Tables.GradientOpacity.size());
    // With gradient opacity the step correction is for the sample's whole opacity (scalar
    // times gradient opacity, as the reference integrator does): the raw table, corrected per
    // sample below. Without it, the table corrected once.
    const float* opacity = gradientSize > 1 && this->NeedGradient
      ? this->Tables.Opacity.data()
      : this->Tables.CorrectedOpacity.data();
    const float exponent = static_cast<float>(this->Tables.CorrectionExponent);
    const float* color = this->Tables.Color.data();
    const int size = this->Tables.Size;
    const TableCoordinate<T> coordinate = this->Coordinate;
    const float gradientScale = this->GradientScale;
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
      // NaN (a NaN voxel, or an infinite one in a trilinear cell) gives a = NaN: dropped here.
      const float u = coordinate(this->S.Value(cell));
      float a = Lookup<MayBeNaN>(opacity, size, u);
      if (!(a > 0))
      {
        continue;
      }
      float rgb[3];
      LookupColor<false>(color, size, u, rgb); // a > 0: u is not NaN
      if (needGradient)
      {
        float g[3];
        this->S.Gradient(cell, g);
        if (gradientSize > 1)
        {
          const float m = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
          a = std::min(a * Lookup(gradientOpacity, gradientSize, m * gradientScale), 1.0f);
          if (!(a > 0))
          {
            continue;
          }
          a = a < 1.0f ? 1.0f - std::pow(1.0f - a, exponent) : 1.0f;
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

// CastRays with integer samples taken relative to `offset` (Offset) or as they are.
template <typename T, bool Offset>
void CastRaysWith(const VolumeSamples<T>& volume, const ClassificationTables& tables,
  const ShadingParameters& shading, const Occupancy& occupancy, const RayBounds* bounds,
  const RayGeometry& g, const CastOptions& options, const float* maxDistance,
  std::vector<float>& rgba, std::vector<float>& depth, CastStatistics& statistics,
  const SampleOffset& offset)
{
  const int W = g.Width, H = g.Height;
  const bool skip = options.SkipEmptySpace && bounds && bounds->Width == W && bounds->Height == H;
  const Sampler<T, Offset> sampler(volume, offset.Bits);
  double lo[3], hi[3];
  for (int a = 0; a < 3; ++a)
  {
    const bool set = options.Bounds[2 * a] <= options.Bounds[2 * a + 1];
    lo[a] = set ? options.Bounds[2 * a] : 0.0;
    hi[a] = set ? options.Bounds[2 * a + 1] : volume.Dims[a] - 1.0;
  }
  const double step = options.SampleDistance;
  const TableCoordinate<T> coordinate(tables, offset.Value);
  const bool needGradient = volume.Gradient && (shading.Enabled || !tables.GradientOpacity.empty());
  // Stored gradients are in units of volume.GradientUnit (a power of two: exact); dividing
  // GradientMax by it first keeps the scale finite for any finite data (1e-310 doubles).
  const float gradientScale =
    static_cast<float>(tables.GradientOpacity.size() > 1 && tables.GradientMax > 0
        ? (tables.GradientOpacity.size() - 1) / (tables.GradientMax / volume.GradientUnit)
        : 0.0);
  const CubeLattice& L = occupancy.Lattice;
  const bool walk = skip && !occupancy.NonEmpty.empty();

  const int rx0 = skip ? bounds->X0 : 0, rx1 = skip ? bounds->X1 : W;
  const int ry0 = skip ? bounds->Y0 : 0, ry1 = skip ? bounds->Y1 : H;
  std::vector<std::array<std::int64_t, 4>> rowStats(
    static_cast<std::size_t>(H), { { 0, 0, 0, 0 } });
  Shader shader(shading);
  shader.MinLength =
    static_cast<float>(MinimumNormalGradient(tables.ScalarMin, tables.ScalarMax, volume.Spacing) /
      volume.GradientUnit);
  const Shader& lighting = shader;

  vtkSMPTools::For(ry0, ry1, 1,
    [&](vtkIdType j0, vtkIdType j1)
    {
      RayIntegrator<T, Offset> ray{ sampler, tables, shading, lighting, volume, needGradient,
        coordinate, gradientScale, static_cast<float>(options.EarlyTerminationOpacity), {}, 0, {},
        {}, 0, 0 };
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
          if (!ClipToBox(od, dd, lo, hi, t0, t1) ||
            (!options.ClippingPlanes.empty() &&
              !ClipToPlanes(od, dd, options.ClippingPlanes, t0, t1)))
          {
            continue;
          }
          // The sample indices this ray may take: the clipped interval, within the window.
          std::int64_t kLo = FirstSampleAt(t0, step),
                       kHi = static_cast<std::int64_t>(std::floor(t1 / step)) + 1;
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
            // Walk the cube lattice from t0 to t1, sampling runs of non-empty cubes (each
            // widened by the hair).
            // (in the lattice's own index space: t is the same in both)
            const double latticeOrigin[3] = { od[0] - occupancy.Origin[0],
              od[1] - occupancy.Origin[1], od[2] - occupancy.Origin[2] };
            CubeWalk cubes(L, latticeOrigin, dd, t0, t1);
            double runStart = -1;
            std::int64_t nextK = kLo; // never sample an index twice
            const std::int64_t lastK = kHi - 1;
            while (cubes.InRange() && !done)
            {
              const double tExit = cubes.GetExit();
              const bool inside = cubes.InLattice();
              const bool filled = inside && occupancy.NonEmpty[cubes.GetCubeIndex()];
              if (filled && runStart < 0)
              {
                runStart = cubes.GetEntry();
              }
              const bool last = cubes.IsLast();
              if (runStart >= 0 && (!filled || last))
              {
                const double runEnd = filled ? tExit : cubes.GetEntry();
                const std::int64_t k0 = std::max(nextK, FirstSampleAt(runStart - hair, step));
                const std::int64_t k1 = std::min(
                  lastK + 1, static_cast<std::int64_t>(std::floor((runEnd + hair) / step)) + 1);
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
              cubes.Advance();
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
} // anonymous namespace

template <typename T>
void CastRays(const VolumeSamples<T>& volume, const ClassificationTables& tables,
  const ShadingParameters& shading, const Occupancy& occupancy, const RayBounds* bounds,
  const RayGeometry& g, const CastOptions& options, const float* maxDistance,
  std::vector<float>& rgba, std::vector<float>& depth, CastStatistics& statistics)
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
  constexpr bool integral = std::is_integral<T>::value;
  const SampleOffset offset = ChooseSampleOffset<T>(tables);
  if (integral && offset.Bits != 0)
  {
    CastRaysWith<T, integral>(volume, tables, shading, occupancy, bounds, g, options, maxDistance,
      rgba, depth, statistics, offset);
  }
  else
  {
    CastRaysWith<T, false>(volume, tables, shading, occupancy, bounds, g, options, maxDistance,
      rgba, depth, statistics, SampleOffset());
  }
}

#define VTKPARC_INSTANTIATE(T)                                                                     \
  template VTKPARCRENDERING_EXPORT void CastRays<T>(const VolumeSamples<T>&,                       \
    const ClassificationTables&, const ShadingParameters&, const Occupancy&, const RayBounds*,     \
    const RayGeometry&, const CastOptions&, const float*, std::vector<float>&,                     \
    std::vector<float>&, CastStatistics&);
VTKPARC_FOR_EACH_SCALAR_TYPE(VTKPARC_INSTANTIATE);
#undef VTKPARC_INSTANTIATE

} // namespace vtkparc
