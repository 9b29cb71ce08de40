// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   vtkPARCPreIntegratedRay.h
 * @brief  The fast integrator's ray with pre-integrated classification: it composites the
 *         segments between consecutive samples (vtkPARCPreIntegration.h) instead of the
 *         samples themselves.
 *
 * The cube walk of CastRays drives it as it drives the plain ray (Begin, Add, Finish), with
 * one difference it states through RayTraits: Add(k0, k1) hands it the segments whose back
 * samples are k0 .. k1 - 1, segment k running from sample k - 1 to sample k. Where k0 does not
 * follow the last segment (the start of a run of non-empty cubes), the ray takes sample k0 - 1
 * as the front too; for the ray's first sample, the front is the point where the ray enters its
 * box (Enter), so that the first segment lies on the ray inside the volume, whatever skipping
 * decided.
 *
 * Shading and gradient opacity use the gradient at the back sample: the segment's colour
 * (its premultiplied colour over its opacity) is shaded as the plain integrator shades a
 * sample's, and gradient opacity multiplies the segment's opacity per unit distance before
 * the step correction, as the plain integrator does per sample. A segment with a NaN end is
 * transparent; so is one whose ramp meets no visible 1D entry (exactly: nothing is added).
 *
 * Internal to vtkPARCFastIntegrator.cxx (header-only, so that its loop is inlined there).
 */
#ifndef vtkPARCPreIntegratedRay_h
#define vtkPARCPreIntegratedRay_h

#include "vtkPARCPreIntegration.h" // for PreIntegrationTable
#include "vtkPARCSampling.h"       // for Sampler, Shader, tables, TableCoordinate

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>

namespace vtkparc
{
/// How the cube walk feeds a ray integrator: samples (the default), or segments between them.
template <typename Ray>
struct RayTraits
{
  /// Add(k0, k1) takes segments ending at samples k0 .. k1 - 1, which need their front sample.
  static constexpr bool Segments = false;
  /// The ray enters its box at distance `t`; `k` is its first sample there.
  static void Enter(Ray&, double, std::int64_t) {}
};

template <typename T, bool Offset>
struct PreIntegratedRay
{
  // Integer samples are never NaN: their segments skip the NaN test.
  static constexpr bool MayBeNaN = std::is_floating_point<T>::value;

  PreIntegratedRay(const Sampler<T, Offset>& sampler, const ClassificationTables& tables,
    const PreIntegrationTable& table, const ShadingParameters& shading, const Shader& lighting,
    const VolumeSamples<T>& volume, bool needGradient, const TableCoordinate<T>& coordinate,
    float gradientScale, float terminate)
    : S(sampler)
    , Tables(tables)
    , Table(table)
    , Shading(shading)
    , Lighting(lighting)
    , Volume(volume)
    , NeedGradient(needGradient)
    , Coordinate(coordinate)
    , GradientScale(gradientScale)
    , Terminate(terminate)
  {
  }

  // Per cast.
  const Sampler<T, Offset>& S;
  const ClassificationTables& Tables;
  const PreIntegrationTable& Table;
  const ShadingParameters& Shading;
  const Shader& Lighting;
  const VolumeSamples<T>& Volume;
  bool NeedGradient;
  TableCoordinate<T> Coordinate;
  float GradientScale;
  float Terminate;

  // Per ray.
  float O[3], D[3];
  double Step = 1;
  float Stop = 2;
  float C[4];
  float Depth;
  float Half[3];
  std::int64_t Positions, Samples, Visible;
  bool Done;
  double EntryT = 0;
  std::int64_t EntryK = 0;
  std::int64_t Last;    // back sample of the last segment taken (none: below every k)
  float FrontU, FrontT; // table coordinate and distance of the next segment's front

  void Begin(const float* o, const float* d, double step, bool terminate)
  {
    for (int a = 0; a < 3; ++a)
    {
      this->O[a] = o[a];
      this->D[a] = d[a];
    }
    this->Step = step;
    this->Stop = terminate ? this->Terminate : 2.0f;
    this->C[0] = this->C[1] = this->C[2] = this->C[3] = 0;
    this->Depth = std::numeric_limits<float>::infinity();
    this->Positions = this->Samples = this->Visible = 0;
    this->Done = false;
    this->Last = std::numeric_limits<std::int64_t>::min();
    this->EntryK = std::numeric_limits<std::int64_t>::min();
    if (this->Shading.Enabled)
    {
      // Towards the eye, in the data frame (RayIntegrator::Begin's).
      float v[3], view[3];
      float len = 0;
      for (int a = 0; a < 3; ++a)
      {
        v[a] = -d[a] * static_cast<float>(this->Volume.Spacing[a]);
        len += v[a] * v[a];
      }
      len = std::sqrt(len);
      for (int a = 0; a < 3; ++a)
      {
        view[a] = len > 0 ? v[a] / len : 0;
      }
      this->Lighting.HalfVector(view, this->Half);
    }
  }

  void Enter(double t, std::int64_t k)
  {
    this->EntryT = t;
    this->EntryK = k;
  }

  // The segments ending at samples [k0, k1); true once the ray is opaque enough to stop.
  bool Add(std::int64_t k0, std::int64_t k1)
  {
    Cell cell;
    for (std::int64_t k = k0; k < k1 && !this->Done; ++k)
    {
      if (k != this->Last + 1)
      {
        // A new run: its first segment's front, on the ray inside the box.
        this->FrontT = k == this->EntryK ? static_cast<float>(this->EntryT) : this->Distance(k - 1);
        this->FrontU = this->At(this->FrontT, cell);
      }
      const float t = this->Distance(k);
      const float u = this->At(t, cell);
      this->Segment(u, cell);
      this->FrontU = u;
      this->FrontT = t;
      this->Last = k;
    }
    return this->Done;
  }

  bool Finish() { return this->Done; }

private:
  float Distance(std::int64_t k) const
  {
    return static_cast<float>(static_cast<double>(k) * this->Step);
  }

  // The table coordinate of the sample at distance t (NaN for no value), its cell in `cell`.
  float At(float t, Cell& cell)
  {
    const float p[3] = { this->O[0] + t * this->D[0], this->O[1] + t * this->D[1],
      this->O[2] + t * this->D[2] };
    cell = this->S.Locate(p);
    ++this->Samples;
    ++this->Positions;
    const float last = static_cast<float>(this->Tables.Size - 1);
    return std::min(std::max(this->Coordinate(this->S.Value(cell)), 0.0f), last); // NaN stays
  }

  // The segment from FrontU to `back`, whose back sample lies in `cell`.
  void Segment(float back, const Cell& cell)
  {
    const float front = this->FrontU;
    if ((MayBeNaN && !(front == front && back == back)) || this->Table.IsTransparent(front, back))
    {
      return;
    }
    float s[4];
    int entry;
    float ff, fb;
    this->Table.Lookup(front, back, s, entry, ff, fb);
    float a = s[3];
    if (!(a > 0))
    {
      return;
    }
    if (this->NeedGradient)
    {
      float g[3];
      this->S.Gradient(cell, g);
      // The segment's colour per unit opacity, clamped (rounding may leave it just above 1).
      float rgb[3];
      for (int c = 0; c < 3; ++c)
      {
        rgb[c] = std::min(s[c] / a, 1.0f);
      }
      const int gradientSize = static_cast<int>(this->Tables.GradientOpacity.size());
      if (gradientSize > 1)
      {
        const float m = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
        float unit = std::min(this->Table.UnitOpacityAt(entry, ff, fb) *
            Lookup(this->Tables.GradientOpacity.data(), gradientSize, m * this->GradientScale),
          1.0f);
        if (!(unit > 0))
        {
          return;
        }
        a = unit < 1.0f ? 1.0f - std::pow(1.0f - unit, static_cast<float>(this->Table.Exponent))
                        : 1.0f;
      }
      if (this->Shading.Enabled)
      {
        this->Lighting.Shade(g, this->Half, rgb);
      }
      for (int c = 0; c < 3; ++c)
      {
        s[c] = rgb[c] * a;
      }
    }
    ++this->Visible;
    this->Depth =
      this->Depth == std::numeric_limits<float>::infinity() ? this->FrontT : this->Depth;
    const float w = 1.0f - this->C[3];
    this->C[0] += w * s[0];
    this->C[1] += w * s[1];
    this->C[2] += w * s[2];
    this->C[3] += w * a;
    this->Done = this->C[3] >= this->Stop;
  }
};

template <typename T, bool Offset>
struct RayTraits<PreIntegratedRay<T, Offset>>
{
  static constexpr bool Segments = true;
  static void Enter(PreIntegratedRay<T, Offset>& ray, double t, std::int64_t k) { ray.Enter(t, k); }
};

} // namespace vtkparc

#endif
