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
 * changes nothing. The depth (CastRays) is the front of the first segment with opacity > 0.
 *
 * The scalar between two samples is not taken as one linear ramp but as two, through a midpoint
 * value from the quadratic through samples k - 2, k - 1 and k (-1/8, 3/4, 3/8), and the two
 * halves are looked up in a table built for half the step. One ramp is the trapezoidal rule in
 * the scalar: on smooth transfer functions it has twice the plain integrator's (midpoint) error,
 * of the opposite sign (neghip, curated: 0.32 vs 0.15 of 255 at step 0.5 in a 1D study of 3000
 * rays); the curved ramp has about the plain integrator's (0.14), and pre-integration's gain on
 * narrow features grows (a transfer function of spikes: 2.9 vs 3.3 with one ramp and 24
 * plain at step 0.5; 11 vs 14 and 56 at step 2). Where the back sample's PARC cube is empty,
 * the midpoint is clamped into the range of the segment's ends (0.14 -> 0.16, 2.9 -> 3.0 and
 * 11 -> 12 in that study, were it everywhere): skipping's exactness needs a segment in empty
 * cubes to take only values between its ends (see vtkPARCPreIntegration.h), and a segment whose
 * back sample lies in a non-empty cube is taken with skipping on and off alike. A segment
 * without sample k - 2 on the ray (the ray's first two) or with a NaN there uses the straight
 * midpoint. (In the 1D study a Catmull-Rom curve through four samples gives 0.09 and 2.3 at
 * step 0.5, 1.9 and 10 at step 2, but needs a look-ahead and several lookups a segment.)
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
  /// The ray leaves its box at distance `t`, after sample k - 1; `crossed`: whether a run of
  /// non-empty cubes reaches past that sample.
  static void Leave(Ray&, double, std::int64_t, bool) {}
  /// Samples the ray's queue takes before it next composites (and may stop).
  static int Room(const Ray& ray) { return Ray::Chunk - ray.Pending; }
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

  /// For the cell with low corner (x, y, z).
  bool At(int x, int y, int z) const
  {
    const int i = this->Axis[0][x], j = this->Axis[1][y], k = this->Axis[2][z];
    return this->NonEmpty && i >= 0 && j >= 0 && k >= 0 &&
      this->NonEmpty[i + this->Dims0 * j + this->Dims01 * k];
  }
};

template <typename T, bool Offset>
struct PreIntegratedRay
{
  // Integer samples are never NaN: their segments skip the NaN test.
  static constexpr bool MayBeNaN = std::is_floating_point<T>::value;

  // What a queued sample is for.
  enum Role : unsigned char
  {
    Before,    // the sample before a run's first front (its midpoint's quadratic)
    Front,     // a run's first front
    Back,      // a segment's back sample
    FirstBack, // the back of the ray's first segment, whose front is where the ray enters
  };

  PreIntegratedRay(const Sampler<T, Offset>& sampler, const ClassificationTables& tables,
    const PreIntegrationTable& table, const ShadingParameters& shading, const Shader& lighting,
    const VolumeSamples<T>& volume, bool needGradient, const TableCoordinate<T>& coordinate,
    float gradientScale, float terminate, std::uint64_t offsetBits, const CubeOfCell& cubes)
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
    , OffsetBits(offsetBits)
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
  std::uint64_t OffsetBits; // Offset: what integer samples are taken relative to
  const CubeOfCell& Cubes;

  // RayGeometry::RayOffset, as RayIntegrator's.
  float PieceOffset[3] = { 0, 0, 0 };
  bool Moved = false;

  // Per ray.
  float O[3], D[3]; // O in the rays' index space (the whole volume's)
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

  bool BeforePending; // a Before was taken and its Front not yet

  // The queue (Queue, Take): distances, roles, segment fractions, then cells and values.
  static constexpr int Chunk = 32;
  int Pending;
  Role Roles[Chunk];
  float Fraction[Chunk];
  float Tk[Chunk], U[Chunk], Fx[Chunk], Fy[Chunk], Fz[Chunk];
  int Xi[Chunk], Yi[Chunk], Zi[Chunk];
  std::int64_t Base[Chunk];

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
    this->Pending = 0;
    this->BeforePending = false;
    this->HaveBefore = false;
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
  // They are queued (with the samples before a run that its first segment needs) and taken a
  // chunk at a time, chunks filling across runs, as RayIntegrator does with samples.
  // (the cell mask is for samples: `tested` is not used here)
  bool Add(std::int64_t k0, std::int64_t k1, bool /*tested*/ = true)
  {
    for (std::int64_t k = k0; k < k1 && !this->Done; ++k)
    {
      if (k != this->Last + 1)
      {
        // A new run: the sample before its first segment's front, and the front, on the ray
        // inside the box (the point where the ray enters, for its first sample).
        if (k - 2 >= this->EntryK)
        {
          this->Queue(this->Distance(k - 2), Before, 1.0f);
        }
        this->Queue(k == this->EntryK ? static_cast<float>(this->EntryT) : this->Distance(k - 1),
          Front, 1.0f);
      }
      const float t = this->Distance(k);
      // The first segment runs from where the ray enters: the part of a step before sample k.
      this->Queue(t, k == this->EntryK ? FirstBack : Back,
        k == this->EntryK ? static_cast<float>((t - this->EntryT) / this->Step) : 1.0f);
      this->Last = k;
    }
    return this->Done;
  }

  /**
   * The ray leaves its box at distance `t`, after sample k - 1: the part of a step after that
   * sample, to the exit, where that sample's segment was taken (skipping took the run up to it,
   * or took everything) or where a run of non-empty cubes reaches past it (`crossed`: a run
   * between the last sample and the exit holds no sample, so no segment of Add's crosses it).
   * Elsewhere that part lies in empty cubes and is transparent. (A ray with no sample in its
   * box takes nothing, with skipping on and off alike.)
   */
  void Leave(double t, std::int64_t k, bool crossed)
  {
    if (this->Done || k - 1 < this->EntryK || (this->Last != k - 1 && !crossed))
    {
      return;
    }
    if (this->Last != k - 1)
    {
      // A new run, as Add starts one: the sample before the front, and the front.
      if (k - 2 >= this->EntryK)
      {
        this->Queue(this->Distance(k - 2), Before, 1.0f);
      }
      this->Queue(this->Distance(k - 1), Front, 1.0f);
    }
    this->Queue(
      static_cast<float>(t), Back, static_cast<float>((t - this->Distance(k - 1)) / this->Step));
    this->Last = k; // (past every sample: nothing more follows)
  }

  bool Finish()
  {
    if (this->Pending > 0 && !this->Done)
    {
      this->Take();
    }
    this->Pending = 0;
    return this->Done;
  }

private:
  float Distance(std::int64_t k) const
  {
    return static_cast<float>(static_cast<double>(k) * this->Step);
  }

  void Queue(float t, Role role, float fraction)
  {
    this->Tk[this->Pending] = t;
    this->Roles[this->Pending] = role;
    this->Fraction[this->Pending] = fraction;
    if (++this->Pending == Chunk)
    {
      this->Take();
      this->Pending = 0;
    }
  }

  // The queued samples' values, then, in order, what each is for.
  void Take()
  {
    const int n = this->Pending;
    this->Values(n);
    const bool gradient = this->NeedGradient;
    int i = 0;
    while (i < n && !this->Done)
    {
      const float u = this->U[i];
      switch (this->Roles[i])
      {
        case Before:
          this->BeforeU = u;
          this->BeforePending = true;
          break;
        case Front:
          this->FrontU = u;
          this->FrontT = this->Tk[i];
          if (gradient)
          {
            this->FrontCell = this->CellAt(i);
          }
          this->FrontGradient = false;
          this->HaveBefore = this->BeforePending; // (queued right ahead of it, if at all)
          this->BeforePending = false;
          break;
        default:
          this->Segment(u, i, this->Fraction[i]);
          // The next segment's before is this one's front: a sample unless it was the entry.
          this->HaveBefore = this->Roles[i] == Back;
          this->BeforeU = this->FrontU;
          this->FrontU = u;
          this->FrontT = this->Tk[i];
          if (gradient)
          {
            this->FrontCell = this->CellAt(i);
            this->FrontGradient = this->BackGradient;
            std::copy(this->BackG, this->BackG + 3, this->FrontG);
          }
      }
      ++i;
    }
    // Counted up to the sample that stopped the ray.
    this->Samples += i;
    this->Positions += i;
  }

  // The cell of queued sample i.
  Cell CellAt(int i) const
  {
    Cell c;
    c.Base = this->Base[i];
    c.F[0] = this->Fx[i];
    c.F[1] = this->Fy[i];
    c.F[2] = this->Fz[i];
    c.Corner[0] = this->Xi[i];
    c.Corner[1] = this->Yi[i];
    c.Corner[2] = this->Zi[i];
    return c;
  }

  // Values() for the n queued samples: their cells and table coordinates into the cell arrays
  // and U (NaN for no value). The Sampler's arithmetic (Locate, Value) operation for
  // operation, in passes over arrays, with what the loops read in locals (stores to the arrays
  // could otherwise alias the members).
  void Values(int n)
  {
    const SampleGrid& grid = this->S.GetGrid();
    const std::int64_t sy = grid.Sy, sz = grid.Sz, dx = grid.Dx, dy = grid.Dy, dz = grid.Dz;
    const int last0 = grid.Last[0], last1 = grid.Last[1], last2 = grid.Last[2];
    const T* data = this->Volume.Data;
    const std::uint64_t offsetBits = this->OffsetBits;
    const auto load = [offsetBits](T v) { return LoadSample<T, Offset>(v, offsetBits); };
    const TableCoordinate<T> coordinate = this->Coordinate;
    const float top = static_cast<float>(this->Tables.Size - 1);
    const float* tk = this->Tk;
    float *fx = this->Fx, *fy = this->Fy, *fz = this->Fz, *u = this->U;
    int *xi = this->Xi, *yi = this->Yi, *zi = this->Zi;
    std::int64_t* base = this->Base;
    if (this->Moved)
    {
      PlaceSamples<true>(n, tk, this->O, this->D, this->PieceOffset, grid.Max, fx, fy, fz);
    }
    else
    {
      PlaceSamples<false>(n, tk, this->O, this->D, this->PieceOffset, grid.Max, fx, fy, fz);
    }
    for (int i = 0; i < n; ++i)
    {
      xi[i] = std::min(static_cast<int>(fx[i]), last0);
      yi[i] = std::min(static_cast<int>(fy[i]), last1);
      zi[i] = std::min(static_cast<int>(fz[i]), last2);
      fx[i] -= static_cast<float>(xi[i]);
      fy[i] -= static_cast<float>(yi[i]);
      fz[i] -= static_cast<float>(zi[i]);
    }
    for (int i = 0; i < n; ++i)
    {
      base[i] = xi[i] + sy * yi[i] + sz * zi[i];
    }
    if (this->Volume.Linear)
    {
      for (int i = 0; i < n; ++i)
      {
        const T* q = data + base[i];
        const auto value = FiniteOrNaN<T>(
          Trilinear(load(q[0]), load(q[dx]), load(q[dy]), load(q[dx + dy]), load(q[dz]),
            load(q[dx + dz]), load(q[dy + dz]), load(q[dx + dy + dz]), fx[i], fy[i], fz[i]));
        u[i] = std::min(std::max(coordinate(value), 0.0f), top); // NaN stays
      }
    }
    else
    {
      for (int i = 0; i < n; ++i)
      {
        const T v = data[base[i] + (fx[i] >= 0.5f ? dx : 0) + (fy[i] >= 0.5f ? dy : 0) +
          (fz[i] >= 0.5f ? dz : 0)];
        u[i] = std::min(std::max(coordinate(load(v)), 0.0f), top);
      }
    }
  }

  // The segment from FrontU to `back`, whose back sample is queued sample i: a whole step, or
  // (`fraction` < 1, where the ray enters or leaves its box) that part of one.
  void Segment(float back, int i, float fraction)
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
      if (!(fraction > 0.0f))
      {
        return; // no length (rounding may put the entry or the exit a hair past the sample)
      }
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
          : (this->Cubes.At(this->Xi[i], this->Yi[i], this->Zi[i])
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
      this->S.Gradient(this->CellAt(i), this->BackG);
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
  static void Leave(PreIntegratedRay<T, Offset>& ray, double t, std::int64_t k, bool crossed)
  {
    ray.Leave(t, k, crossed);
  }
  /// Runs are not split: a segment run's end takes one segment more than its samples.
  static int Room(const PreIntegratedRay<T, Offset>&) { return std::numeric_limits<int>::max(); }
};

} // namespace vtkparc

#endif
