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
 * follow the last segment (the start of a run of non-empty cubes), the ray takes samples k0 - 1
 * (the front) and k0 - 2 too. The ray's first segment runs from the point where it enters its
 * box (Enter) to its first sample, its last from its last sample to where it leaves (Leave):
 * parts of a step, their opacity corrected to their length, so that the integral covers the
 * box and no more (the plain integrator's samples cover it on average; a whole step at each end
 * would bias both ends by half a step, visible where the volume's faces are). Every value a
 * segment uses is the one the same sample position gives with skipping off, so skipping
 * changes nothing.
 *
 * The scalar between two samples is not taken as one linear ramp but as two, through a midpoint
 * value from the quadratic through samples k - 2, k - 1 and k (-1/8, 3/4, 3/8), and the two
 * halves are looked up in a table built for half the step. One ramp is the trapezoidal rule in
 * the scalar: on smooth transfer functions it has twice the plain integrator's (midpoint) error,
 * of the opposite sign (neghip, curated: 0.32 vs 0.15 of 255 at step 0.5 in a 1D study of 3000
 * rays); the curved ramp has about the plain integrator's (0.14), and pre-integration's gain on
 * narrow features grows (a transfer function of spikes: 2.6 vs 3.3 with one ramp and 24
 * plain at step 0.5; 10 vs 14 and 56 at step 2). Where the back sample's PARC cube is empty,
 * the midpoint is clamped into the range of the segment's ends (2.6 -> 2.9 and 10 -> 12 in that
 * study, were it everywhere): skipping's exactness needs a segment in empty cubes to take only
 * values between its ends (see vtkPARCPreIntegration.h), and a segment whose back sample lies
 * in a non-empty cube is taken with skipping on and off alike. A segment without sample k - 2
 * on the ray (the ray's first two) or with a NaN there uses the straight midpoint.
 *
 * Shading and gradient opacity use the segment's gradient, the mean of the gradients at its two
 * ends (each sample's computed once, where a visible segment needs it): the segment's colour
 * (its premultiplied colour over its opacity) is shaded as the plain integrator shades a
 * sample's, and gradient opacity multiplies the segment's opacity per unit distance before the
 * step correction, as the plain integrator does per sample. (The gradient at the back sample
 * alone, the simpler rule, shades half a step late: on the shaded random scenes of
 * bench_preintegration.py it doubles to quadruples the error, e.g. neghip random 5 at step
 * 0.5: 1.26 against 0.30 of 255, the plain integrator 0.70.) A segment with a NaN end is
 * transparent; so is one whose ramp meets no visible 1D entry (exactly: nothing is added).
 *
 * Internal to vtkPARCFastIntegrator.cxx (header-only, so that its loop is inlined there).
 */
#ifndef vtkPARCPreIntegratedRay_h
#define vtkPARCPreIntegratedRay_h

#include "vtkPARCPreIntegration.h" // for PreIntegrationTable
#include "vtkPARCSampling.h"       // for Sampler, Shader, tables, TableCoordinate
#include "vtkPARCScanConversion.h" // for Occupancy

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
  /// The ray leaves its box at distance `t`, after sample k - 1.
  static void Leave(Ray&, double, std::int64_t) {}
};

/**
 * Whether the PARC cube holding a sample's cell is non-empty: per axis, the cube of every cell
 * corner of the caster's volume (-1 outside this caster's lattice, as in a piece's ghost
 * layers), and the occupancy's flags.
 */
struct CubeOfCell
{
  std::vector<int> Axis[3];
  const std::uint8_t* NonEmpty = nullptr;
  std::int64_t Dims0 = 0, Dims01 = 0;

  CubeOfCell(const Occupancy& occupancy, const std::array<int, 3>& volumeDims)
  {
    const CubeLattice& L = occupancy.Lattice;
    const bool have = occupancy.NonEmpty.size() == static_cast<std::size_t>(L.GetNumberOfCubes());
    this->NonEmpty = have ? occupancy.NonEmpty.data() : nullptr;
    this->Dims0 = L.CubeDims[0];
    this->Dims01 = static_cast<std::int64_t>(L.CubeDims[0]) * L.CubeDims[1];
    for (int a = 0; a < 3; ++a)
    {
      this->Axis[a].assign(std::max(volumeDims[a], 1), -1);
      const int cells = std::max(L.SampleDims[a] - 1, 1);
      for (int x = 0; x < volumeDims[a]; ++x)
      {
        const int l = x - occupancy.Origin[a];
        this->Axis[a][x] =
          l >= 0 && l < cells ? std::min(l / L.CubeSize[a], L.CubeDims[a] - 1) : -1;
      }
    }
  }

  bool At(const Cell& c) const
  {
    const int i = this->Axis[0][c.Corner[0]], j = this->Axis[1][c.Corner[1]],
              k = this->Axis[2][c.Corner[2]];
    return this->NonEmpty && i >= 0 && j >= 0 && k >= 0 &&
      this->NonEmpty[i + this->Dims0 * j + this->Dims01 * k];
  }
};

template <typename T, bool Offset>
struct PreIntegratedRay
{
  // Integer samples are never NaN: their segments skip the NaN test.
  static constexpr bool MayBeNaN = std::is_floating_point<T>::value;

  PreIntegratedRay(const Sampler<T, Offset>& sampler, const ClassificationTables& tables,
    const PreIntegrationTable& table, const ShadingParameters& shading, const Shader& lighting,
    const VolumeSamples<T>& volume, bool needGradient, const TableCoordinate<T>& coordinate,
    float gradientScale, float terminate, const CubeOfCell& cubes)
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
    , Cubes(cubes)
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
  const CubeOfCell& Cubes;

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
  float BeforeU;        // table coordinate of the sample before the front
  bool HaveBefore;      // whether that sample lies on the ray (k - 2 >= EntryK)
  Cell FrontCell;       // the front's cell
  float FrontG[3];      // the gradient there, where FrontGradient says it is known
  bool FrontGradient;
  float BackG[3]; // the back sample's gradient, where the last segment needed it
  bool BackGradient;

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
        // A new run: its first segment's front, on the ray inside the box, and the sample
        // before it.
        this->FrontT = k == this->EntryK ? static_cast<float>(this->EntryT) : this->Distance(k - 1);
        this->FrontU = this->At(this->FrontT, this->FrontCell);
        this->FrontGradient = false;
        this->HaveBefore = k - 2 >= this->EntryK;
        this->BeforeU = this->HaveBefore ? this->At(this->Distance(k - 2), cell) : 0.0f;
      }
      const float t = this->Distance(k);
      const float u = this->At(t, cell);
      // The first segment runs from where the ray enters: the part of a step before sample k.
      this->Segment(
        u, cell, k == this->EntryK ? static_cast<float>((t - this->EntryT) / this->Step) : 1.0f);
      this->BeforeU = this->FrontU;
      this->HaveBefore = k - 1 >= this->EntryK;
      this->FrontU = u;
      this->FrontT = t;
      this->FrontCell = cell;
      this->FrontGradient = this->BackGradient;
      std::copy(this->BackG, this->BackG + 3, this->FrontG);
      this->Last = k;
    }
    return this->Done;
  }

  /**
   * The ray leaves its box at distance `t`, after sample k - 1: where that sample's segment
   * was taken (skipping took the run up to it, or took everything), the part of a step after
   * it, to the exit. Elsewhere that part lies in empty cubes and is transparent.
   */
  void Leave(double t, std::int64_t k)
  {
    if (this->Done || this->Last != k - 1)
    {
      return;
    }
    Cell cell;
    const float u = this->At(static_cast<float>(t), cell);
    this->Segment(u, cell, static_cast<float>((t - this->FrontT) / this->Step));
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

  // The segment from FrontU to `back`, whose back sample lies in `cell`: a whole step, or
  // (`fraction` < 1, where the ray enters or leaves its box) that part of one.
  void Segment(float back, const Cell& cell, float fraction = 1.0f)
  {
    this->BackGradient = false;
    const float front = this->FrontU;
    if ((MayBeNaN && !(front == front && back == back)) || this->Table.IsTransparent(front, back))
    {
      return;
    }
    float s[4], h[4];
    int entry[2];
    float ff[2], fb[2];
    // The segment's opacity per unit distance (for gradient opacity) and its length in units of
    // the table's (half a step).
    float unitOpacity = 0, halves = 2;
    if (fraction < 1.0f)
    {
      // One straight ramp, its half-step opacity corrected to the part's length (exact for a
      // constant segment; the part is at most a step long, and there is one at each end).
      this->Table.Lookup(front, back, s, entry[0], ff[0], fb[0]);
      halves = 2 * fraction;
      const float alpha = s[3] < 1.0f ? 1.0f - std::pow(1.0f - s[3], halves) : 1.0f;
      const float scale = s[3] > 0 ? alpha / s[3] : 0.0f;
      for (int c = 0; c < 3; ++c)
      {
        s[c] *= scale;
      }
      s[3] = alpha;
      if (this->NeedGradient)
      {
        unitOpacity = this->Table.UnitOpacityAt(entry[0], ff[0], fb[0]);
      }
    }
    else
    {
      // The midpoint: the quadratic through the last three samples; within [front, back]
      // unless the back sample's cube is non-empty (see the file's comment).
      float mid = 0.5f * (front + back);
      if (this->HaveBefore)
      {
        const float q = -0.125f * this->BeforeU + 0.75f * front + 0.375f * back;
        const float last = static_cast<float>(this->Tables.Size - 1);
        mid = !(q == q)
          ? mid
          : (this->Cubes.At(cell)
                ? std::min(std::max(q, 0.0f), last)
                : std::min(std::max(q, std::min(front, back)), std::max(front, back)));
      }
      this->Table.Lookup(front, mid, s, entry[0], ff[0], fb[0]);
      this->Table.Lookup(mid, back, h, entry[1], ff[1], fb[1]);
      const float through = 1.0f - s[3];
      for (int c = 0; c < 4; ++c)
      {
        s[c] += through * h[c];
      }
      if (this->NeedGradient)
      {
        // The whole segment's, from its halves'.
        const float clear = (1.0f - this->Table.UnitOpacityAt(entry[0], ff[0], fb[0])) *
          (1.0f - this->Table.UnitOpacityAt(entry[1], ff[1], fb[1]));
        unitOpacity = 1.0f - std::sqrt(std::max(clear, 0.0f));
      }
    }
    float a = s[3];
    if (!(a > 0))
    {
      return;
    }
    if (this->NeedGradient)
    {
      // The segment's gradient: the mean of its ends' (each computed once per sample).
      this->S.Gradient(cell, this->BackG);
      this->BackGradient = true;
      if (!this->FrontGradient)
      {
        this->S.Gradient(this->FrontCell, this->FrontG);
        this->FrontGradient = true;
      }
      float g[3];
      for (int c = 0; c < 3; ++c)
      {
        g[c] = 0.5f * (this->FrontG[c] + this->BackG[c]);
      }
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
        const float unit = std::min(unitOpacity *
            Lookup(this->Tables.GradientOpacity.data(), gradientSize, m * this->GradientScale),
          1.0f);
        if (!(unit > 0))
        {
          return;
        }
        a = unit < 1.0f
          ? 1.0f - std::pow(1.0f - unit, static_cast<float>(halves * this->Table.Exponent))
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
  static void Leave(PreIntegratedRay<T, Offset>& ray, double t, std::int64_t k) { ray.Leave(t, k); }
};

} // namespace vtkparc

#endif
