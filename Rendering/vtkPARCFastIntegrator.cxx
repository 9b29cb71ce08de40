// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
#include "vtkPARCFastIntegrator.h"

#include "vtkPARCBrickSampling.h"
#include "vtkPARCCellMask.h"
#include "vtkPARCChunkPasses.h"
#include "vtkPARCCubeWalk.h"
#include "vtkPARCInstructionSets.h"
#include "vtkPARCPreIntegratedRay.h"
#include "vtkPARCScalarTypes.h"
#include "vtkSMPTools.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <stdexcept>
#include <type_traits>

namespace vtkparc
{
namespace
{
constexpr double Inf = std::numeric_limits<double>::infinity();
constexpr float InfF = std::numeric_limits<float>::infinity();

// The sample passes are compiled twice, for the baseline instruction set and for AVX2, and
// picked per cast by the CPU (vtkPARCInstructionSets.h: the same bits either way;
// TestPARCRayCaster casts random scenes both ways and compares them). The walk is the same
// scalar code either way.
bool UseAVX2(const CastOptions& options)
{
  return !options.BaselineInstructionsOnly && HaveAVX2();
}

} // anonymous namespace

//------------------------------------------------------------------------------
namespace
{
// Front-to-back integration of one ray. The walk hands it the runs of sample indices to take
// (Add); it takes them a chunk at a time, in passes over arrays: where the samples are
// (independent per sample, so the compiler vectorises it), which of them the cell mask keeps,
// their corner values, their interpolation and opacity (vectorised again), and last, in order,
// the compositing, which alone carries a dependence from sample to sample and stops the ray.
// Chunks fill across runs, so short runs between empty cubes cost no more than long ones; they
// are short enough that little is computed past the sample that makes a ray opaque.
//
// The arithmetic is the Sampler's and the lookups', operation for operation (Sampler::Locate,
// Sampler::Value, Lookup, LookupColor), so the picture is the same bit for bit as sampling one
// by one, whatever the chunking.
//
// Sparse (float only): the corners are read from a brick store through BrickSampling instead of
// the dense array: the same values, so the same bits; gradients at the samples only.
template <typename T>
inline const T* BrickCell(const BrickSampling*, int, int, int)
{
  return nullptr;
}
template <>
inline const float* BrickCell<float>(const BrickSampling* bricks, int x, int y, int z)
{
  return bricks->Cell(x, y, z);
}

template <typename T>
inline void SparseGradient(
  const BrickSampling*, const VolumeSamples<T>&, const T*, const int*, const float*, float g[3])
{
  g[0] = g[1] = g[2] = 0;
}
template <>
inline void SparseGradient<float>(const BrickSampling* bricks, const VolumeSamples<float>& volume,
  const float* p, const int* corner, const float* f, float g[3])
{
  bricks->Gradient(volume, p, corner, f, g);
}

// Two neighbours along x of 8- or 16-bit integer data read as one integer: four loads per
// trilinear cell instead of eight. Little-endian: the lower address is in the low bits.
template <typename T, bool = std::is_integral<T>::value && sizeof(T) <= 2>
struct XPair
{
  static constexpr bool Enabled = false;
  using Type = std::uint32_t;
  static T Low(Type) { return T(); }
  static T High(Type) { return T(); }
};
template <typename T>
struct XPair<T, true>
{
  static constexpr bool Enabled = __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__;
  using Type = typename std::conditional<sizeof(T) == 1, std::uint16_t, std::uint32_t>::type;
  static constexpr unsigned Bits = 8 * sizeof(T);
  static T Low(Type p) { return static_cast<T>(p & ((1u << Bits) - 1)); }
  static T High(Type p) { return static_cast<T>(p >> Bits); }
};

// vtkPARCChunkPasses' gathering pass for the data type it has (8-bit unsigned); none for the
// others, whose chunks the scalar passes take whole.
template <typename T, typename Coordinate>
inline int ClassifyPairedGathered(const T*, int, int, const int*, const float*, const float*,
  const float*, int, const Coordinate&, float, const float*, int*, float*, float*)
{
  return 0;
}
template <typename Coordinate>
inline int ClassifyPairedGathered(const std::uint8_t* data, int dy, int dz, const int* base,
  const float* fx, const float* fy, const float* fz, int n, const Coordinate& coordinate,
  float sizeLast, const float* opacity, int* entry, float* fraction, float* sampleOpacity)
{
  const PairedLookup lookup{ coordinate.Scale, coordinate.Shift, sizeLast, opacity };
  return ClassifyPairedAVX2(
    data, dy, dz, base, fx, fy, fz, n, lookup, entry, fraction, sampleOpacity);
}
template <typename T, bool Offset, bool Sparse = false>
struct RayIntegrator
{
  // Integer samples are never NaN: their lookups skip the NaN guard.
  static constexpr bool MayBeNaN = std::is_floating_point<T>::value;
  static constexpr int Chunk = 32;
  using ValueType = typename SampleValue<T>::Type;

  RayIntegrator(const Sampler<T, Offset>& sampler, const ClassificationTables& tables,
    const ShadingParameters& shading, const Shader& lighting, const VolumeSamples<T>& volume,
    bool needGradient, const TableCoordinate<T>& coordinate, float gradientScale, float terminate,
    std::uint64_t offsetBits, const CellMask* cells, bool avx2, const BrickSampling* bricks,
    const float* colorRGB1)
    : S(sampler)
    , Tables(tables)
    , Shading(shading)
    , Lighting(lighting)
    , Volume(volume)
    , NeedGradient(needGradient)
    , Coordinate(coordinate)
    , GradientScale(gradientScale)
    , Terminate(terminate)
    , OffsetBits(offsetBits)
    , Cells(cells)
    , AVX2(avx2)
    , Bricks(bricks)
    , ColorRGB1(colorRGB1)
  {
    // The gathering pass (the AVX2 copy, 8-bit data sampled trilinearly from memory).
    this->GatherPairs = avx2 && HaveChunkPassesAVX2() && std::is_same<T, std::uint8_t>::value &&
      !Offset && !Sparse && volume.Linear;
    // The packing pass (the AVX2 copy, the cell mask read as 32-bit halves with 32-bit indices).
    this->PackKept = avx2 && HaveChunkPassesAVX2() && !Sparse && cells &&
      cells->Words.size() < (std::size_t{ 1 } << 30);
  }

  // Per cast.
  const Sampler<T, Offset>& S;
  const ClassificationTables& Tables;
  const ShadingParameters& Shading;
  const Shader& Lighting;
  const VolumeSamples<T>& Volume;
  bool NeedGradient;
  TableCoordinate<T> Coordinate; // a sample value's table coordinate
  float GradientScale;           // gradient opacity table coordinate per stored gradient unit
  float Terminate;
  std::uint64_t OffsetBits;    // Offset: what integer samples are taken relative to
  const CellMask* Cells;       // the second skipping level, or null
  bool AVX2;                   // take chunks with the AVX2 copy of the passes
  const BrickSampling* Bricks; // Sparse: where the samples are
  const float* ColorRGB1;      // the colour table as (r, g, b, 1) per entry (PadColors)
  bool GatherPairs;            // the AVX2 copy classifies x pairs with ClassifyPairedAVX2
  bool PackKept;               // the AVX2 copy tests the cell mask with KeepSetCellsAVX2
  // RayGeometry::RayOffset: positions are computed in the rays' index space (the whole
  // volume's), then moved into the piece's (exact), so that each piece's are the whole
  // render's bits.
  float PieceOffset[3] = { 0, 0, 0 };
  bool Moved = false; // whether PieceOffset is not 0

  // Per ray.
  float O[3], D[3]; // O in the rays' index space (the whole volume's)
  double Step = 1;
  float Stop = 2;
  float C[4];
  float Depth;
  float View[3];
  float Half[3];
  std::int64_t Positions, Samples, Visible;
  bool Done;
  int Pending;
  bool Tested; // whether a sample queued is to be tested against the cell mask
  // The sample indices queued, as doubles (exact below 2^53; converted once, where they are
  // queued, so that the pass over positions has no 64-bit conversion to hold it scalar).
  double K[Chunk];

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
    this->Depth = InfF;
    this->Positions = this->Samples = this->Visible = 0;
    this->Done = false;
    this->Pending = 0;
    this->Tested = false;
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

  // Queue the samples [k0, k1); true once the ray is opaque enough to stop. `tested`: whether
  // their cell mask bits are to be tested (not where every cell they fall in is set).
  bool Add(std::int64_t k0, std::int64_t k1, bool tested = true)
  {
    while (k0 < k1 && !this->Done)
    {
      this->Tested = this->Tested || tested;
      const int n = static_cast<int>(std::min<std::int64_t>(Chunk - this->Pending, k1 - k0));
      // k0 + i as k0's double plus i's: the same exact value (below 2^53), in a loop of
      // 32-bit conversions and adds that vectorises (64-bit conversions do not before AVX-512).
      const double first = static_cast<double>(k0);
      double* queue = this->K + this->Pending;
      for (int i = 0; i < n; ++i)
      {
        queue[i] = first + static_cast<double>(i);
      }
      this->Pending += n;
      k0 += n;
      if (this->Pending == Chunk)
      {
        this->Take();
      }
    }
    return this->Done;
  }

  // Take what is queued; true when the ray is opaque enough to stop.
  bool Finish()
  {
    if (this->Pending > 0 && !this->Done)
    {
      this->Take();
    }
    return this->Done;
  }

private:
  // Form where T packs (PackedGradients); elsewhere there is only the float store, so every
  // form is the float loop (no copies of the loop that could never run).
  static constexpr GradientStoreForm Packable(GradientStoreForm form)
  {
    return PackedGradients<T>::value ? form : GradientStoreForm::Floats;
  }

  void Take()
  {
    const bool masked = this->Cells && this->Tested;
    if (this->NeedGradient)
    {
      switch (this->S.GetGradientStoreForm())
      {
        case GradientStoreForm::PackedFloatDecode:
          this->TakeWithGradients<Packable(GradientStoreForm::PackedFloatDecode)>(masked);
          break;
        case GradientStoreForm::PackedDoubleDecode:
          this->TakeWithGradients<Packable(GradientStoreForm::PackedDoubleDecode)>(masked);
          break;
        default:
          this->TakeWithGradients<GradientStoreForm::Floats>(masked);
      }
    }
    else
    {
      masked ? this->TakeChunkFor<false, true, GradientStoreForm::Floats>()
             : this->TakeChunkFor<false, false, GradientStoreForm::Floats>();
    }
    this->Pending = 0;
    this->Tested = false;
  }

  template <GradientStoreForm Form>
  void TakeWithGradients(bool masked)
  {
    masked ? this->TakeChunkFor<true, true, Form>() : this->TakeChunkFor<true, false, Form>();
  }

  // One copy per (gradient needed, cell mask present, gradient store form), so that none of
  // these tests is in a loop. Everything the loops read is in locals: stores to the arrays and
  // accumulators could otherwise alias the tables and members, and the compiler would reload
  // them every sample. The chunk's passes in the copy for the CPU's instruction set (see
  // UseAVX2).
  template <bool Gradient, bool Masked, GradientStoreForm Form>
  void TakeChunkFor()
  {
#if VTKPARC_HAVE_AVX2
    if (this->AVX2)
    {
      this->TakeChunkAVX2<Gradient, Masked, Form>();
      return;
    }
#endif
    this->TakeChunkBaseline<Gradient, Masked, Form>();
  }

  template <bool Gradient, bool Masked, GradientStoreForm Form>
  void TakeChunkBaseline()
  {
    this->TakeChunk<Gradient, Masked, false, Form>();
  }

#if VTKPARC_HAVE_AVX2
  template <bool Gradient, bool Masked, GradientStoreForm Form>
  __attribute__((target("avx2"))) void TakeChunkAVX2()
  {
    this->TakeChunk<Gradient, Masked, true, Form>();
  }
#endif

  // Gathers: the AVX2 copy, which hands the classification of 8-bit x pairs to the gathering
  // pass (vtkPARCChunkPasses) where it applies; the same bits.
  template <bool Gradient, bool Masked, bool Gathers, GradientStoreForm Form>
  VTKPARC_SIMD_INLINE void TakeChunk()
  {
    const int n = this->Pending;
    const float* gradientOpacity = this->Tables.GradientOpacity.data();
    const int gradientSize = static_cast<int>(this->Tables.GradientOpacity.size());
    // With gradient opacity the step correction is for the sample's whole opacity (scalar
    // times gradient opacity, as the reference integrator does): the raw table, corrected per
    // sample below. Without it, the table corrected once.
    const float* opacity = gradientSize > 1 && Gradient ? this->Tables.Opacity.data()
                                                        : this->Tables.CorrectedOpacity.data();
    const float exponent = static_cast<float>(this->Tables.CorrectionExponent);
    const float* color = this->ColorRGB1;
    const int size = this->Tables.Size;
    const float sizeLast = static_cast<float>(size - 1);
    const TableCoordinate<T> coordinate = this->Coordinate;
    const float gradientScale = this->GradientScale;
    const float stop = this->Stop;
    const bool shade = this->Shading.Enabled;
    const double step = this->Step;
    // The sampler's addressing (Sampler::Locate): clamp into the volume, the cell below the
    // last sample, corner offsets of 0 along a flat axis.
    const VolumeSamples<T>& V = this->Volume;
    const SampleGrid& grid = this->S.GetGrid();
    const T* data = V.Data;
    const bool linear = V.Linear;
    const std::int64_t sy = grid.Sy, sz = grid.Sz;
    // Sparse: the corners' offsets in a brick (0 along a flat axis, as the grid's).
    const std::int64_t dx = Sparse ? this->Bricks->GetStrides()[0] * grid.Step[0] : grid.Dx;
    const std::int64_t dy = Sparse ? this->Bricks->GetStrides()[1] * grid.Step[1] : grid.Dy;
    const std::int64_t dz = Sparse ? this->Bricks->GetStrides()[2] * grid.Step[2] : grid.Dz;
    const BrickSampling* bricks = this->Bricks;
    // Stored gradients sampled trilinearly: Sampler::Gradient's interpolation inline.
    const float* storedGradient = V.Gradient;
    const bool storedLinear = !Sparse && storedGradient && linear;
    const int last0 = grid.Last[0], last1 = grid.Last[1], last2 = grid.Last[2];
    const std::uint64_t* maskWords = Masked ? this->Cells->Words.data() : nullptr;
    // 32-bit word indices (CastRaysWith uses the mask only below 2^31 words), so that the
    // pass over positions computes them in vector registers.
    const int maskRow = Masked ? this->Cells->WordsPerRow : 0;
    const int maskPlane = Masked ? maskRow * V.Dims[1] : 0;
    // Voxel offsets in 32 bits where the volume has fewer than 2^31 voxels, so that the pass
    // over positions computes them in vector registers too.
    const bool narrow = !Sparse && sz * V.Dims[2] <= std::numeric_limits<int>::max();
    const int sy32 = narrow ? static_cast<int>(sy) : 0, sz32 = narrow ? static_cast<int>(sz) : 0;
    const std::uint64_t offsetBits = this->OffsetBits;
    const auto load = [offsetBits](T v) { return LoadSample<T, Offset>(v, offsetBits); };

    float X[Chunk], Y[Chunk], Z[Chunk], Tk[Chunk]; // positions, then fractions
    int Xi[Chunk], Yi[Chunk], Zi[Chunk], Kept[Chunk], Word[Chunk];
    float Fx[Chunk], Fy[Chunk], Fz[Chunk], Fr[Chunk], A[Chunk];
    int Entry[Chunk];
    std::int64_t Base[Chunk];
    int Base32[Chunk], Packed32[Chunk];
    const T* Corner[Sparse ? Chunk : 1]; // Sparse: each kept sample's cell corner in its brick
    T Raw[8][Chunk];
    // The corners along x in pairs (XPair), where x is not flat.
    using Pair = typename XPair<T>::Type;
    constexpr bool Pairs = XPair<T>::Enabled && !Sparse;
    const bool paired = Pairs && linear && dx == 1;
    Pair P[4][Pairs ? Chunk : 1];

    // Where: positions, in the rays' index space, moved into the piece's and clamped into it.
    for (int i = 0; i < n; ++i)
    {
      Tk[i] = static_cast<float>(this->K[i] * step);
    }
    if (this->Moved)
    {
      PlaceSamples<true>(n, Tk, this->O, this->D, this->PieceOffset, grid.Max, X, Y, Z);
    }
    else
    {
      PlaceSamples<false>(n, Tk, this->O, this->D, this->PieceOffset, grid.Max, X, Y, Z);
    }
    for (int i = 0; i < n; ++i)
    {
      // int(x) is the cell's low corner; at the last sample, the cell below (f = 1).
      Xi[i] = std::min(static_cast<int>(X[i]), last0);
      Yi[i] = std::min(static_cast<int>(Y[i]), last1);
      Zi[i] = std::min(static_cast<int>(Z[i]), last2);
      X[i] -= static_cast<float>(Xi[i]); // now the fraction past the corner
      Y[i] -= static_cast<float>(Yi[i]);
      Z[i] -= static_cast<float>(Zi[i]);
      if (Masked)
      {
        Word[i] = Zi[i] * maskPlane + Yi[i] * maskRow + (Xi[i] >> 6);
      }
    }
    if (narrow)
    {
      for (int i = 0; i < n; ++i)
      {
        Base32[i] = Xi[i] + sy32 * Yi[i] + sz32 * Zi[i];
      }
    }
    // Which: a clear bit means every value of the cell is transparent. The packing pass tests
    // and packs whole blocks of 8 (AVX2, narrow offsets); the loop below tests the rest (the
    // kept indices are written unconditionally and advanced when kept: no branch), and the
    // packing loop after it packs what the pass did not.
    int kept = 0;
    int tested = 0;
    if (Gathers && Masked && narrow && this->PackKept)
    {
      tested = KeepSetCellsAVX2(
        maskWords, Word, Xi, X, Y, Z, Base32, n, Kept, Fx, Fy, Fz, Packed32, &kept);
    }
    const int packed = kept;
    for (int i = tested; i < n; ++i)
    {
      const bool keep = !Masked || ((maskWords[Word[i]] >> (Xi[i] & 63)) & 1u);
      Kept[kept] = i;
      kept += keep ? 1 : 0;
    }
    // The kept samples packed to the front: their cells and fractions. Where every position
    // is kept (a chunk inside visible matter, most of them on dense scenes) they are already
    // in place.
    const bool inPlace = narrow && kept == n;
    const float* fx = inPlace ? X : Fx;
    const float* fy = inPlace ? Y : Fy;
    const float* fz = inPlace ? Z : Fz;
    const int* base32 = inPlace ? Base32 : Packed32;
    if (!inPlace)
    {
      for (int j = packed; j < kept; ++j)
      {
        const int i = Kept[j];
        Fx[j] = X[i];
        Fy[j] = Y[i];
        Fz[j] = Z[i];
        if (Sparse)
        {
          Corner[j] = BrickCell<T>(bricks, Xi[i], Yi[i], Zi[i]);
        }
        else if (narrow)
        {
          Packed32[j] = Base32[i];
        }
        else
        {
          Base[j] = Xi[i] + sy * Yi[i] + sz * Zi[i];
        }
      }
    }
    // The kept sample j's low corner, as a voxel offset.
    const auto base = [narrow, base32, &Base](int j)
    { return narrow ? static_cast<std::int64_t>(base32[j]) : Base[j]; };
    // The kept samples [0, gathered) classified by the gathering pass (whole blocks of 8, 8-bit
    // data): their entry, fraction and opacity; the passes below take the rest.
    int gathered = 0;
    if (Gathers && paired && narrow && this->GatherPairs)
    {
      gathered = ClassifyPairedGathered(data, static_cast<int>(dy), static_cast<int>(dz), base32,
        fx, fy, fz, kept, coordinate, sizeLast, opacity, Entry, Fr, A);
    }
    if (paired)
    {
      for (int j = gathered; j < kept; ++j)
      {
        const T* q = data + base(j);
        std::memcpy(&P[0][j], q, sizeof(Pair));
        std::memcpy(&P[1][j], q + dy, sizeof(Pair));
        std::memcpy(&P[2][j], q + dz, sizeof(Pair));
        std::memcpy(&P[3][j], q + dy + dz, sizeof(Pair));
      }
    }
    else if (linear)
    {
      for (int j = 0; j < kept; ++j)
      {
        const T* q = Sparse ? Corner[j] : data + base(j);
        Raw[0][j] = q[0];
        Raw[1][j] = q[dx];
        Raw[2][j] = q[dy];
        Raw[3][j] = q[dx + dy];
        Raw[4][j] = q[dz];
        Raw[5][j] = q[dx + dz];
        Raw[6][j] = q[dy + dz];
        Raw[7][j] = q[dx + dy + dz];
      }
    }
    else
    {
      for (int j = 0; j < kept; ++j)
      {
        if (Sparse)
        {
          Raw[0][j] = Corner[j][(fx[j] >= 0.5f ? dx : 0) + (fy[j] >= 0.5f ? dy : 0) +
            (fz[j] >= 0.5f ? dz : 0)];
        }
        else
        {
          Raw[0][j] = data[base(j) + (fx[j] >= 0.5f ? dx : 0) + (fy[j] >= 0.5f ? dy : 0) +
            (fz[j] >= 0.5f ? dz : 0)];
        }
      }
    }
    // What: the value, its table entry and the fraction past it (Lookup's). NaN (a NaN voxel,
    // or an infinite one in a trilinear cell: FiniteOrNaN) stays NaN: entry 0, and a = NaN,
    // dropped below.
    const auto entry = [&](int j, ValueType value)
    {
      const float u = std::min(std::max(coordinate(value), 0.0f), sizeLast);
      const int e = std::min(static_cast<int>(MayBeNaN ? std::max(0.0f, u) : u), size - 2);
      Entry[j] = e;
      Fr[j] = u - static_cast<float>(e);
    };
    if (paired)
    {
      using X = XPair<T>;
      for (int j = gathered; j < kept; ++j)
      {
        entry(j,
          Trilinear(load(X::Low(P[0][j])), load(X::High(P[0][j])), load(X::Low(P[1][j])),
            load(X::High(P[1][j])), load(X::Low(P[2][j])), load(X::High(P[2][j])),
            load(X::Low(P[3][j])), load(X::High(P[3][j])), fx[j], fy[j], fz[j]));
      }
    }
    else if (linear)
    {
      for (int j = 0; j < kept; ++j)
      {
        entry(j,
          FiniteOrNaN<T>(Trilinear(load(Raw[0][j]), load(Raw[1][j]), load(Raw[2][j]),
            load(Raw[3][j]), load(Raw[4][j]), load(Raw[5][j]), load(Raw[6][j]), load(Raw[7][j]),
            fx[j], fy[j], fz[j])));
      }
    }
    else
    {
      for (int j = 0; j < kept; ++j)
      {
        entry(j, load(Raw[0][j]));
      }
    }
    for (int j = gathered; j < kept; ++j)
    {
      const float* a = opacity + Entry[j];
      A[j] = a[0] + Fr[j] * (a[1] - a[0]);
    }
    // In order: shading, compositing, termination. The colour and the accumulated colour are
    // four lanes (r, g, b and 1 or alpha): one lerp and one update per sample, each lane the
    // same operations as LookupColor and the compositing written out per channel (the entries'
    // 1s lerp to exactly 1, so alpha += w * 1 is alpha += w): the same bits.
    using Float4 = float __attribute__((vector_size(16)));
    Float4 c = { this->C[0], this->C[1], this->C[2], this->C[3] };
    float alpha = this->C[3];
    float depth = this->Depth;
    std::int64_t visible = 0;
    bool done = false;
    // With gradients the kept samples go in blocks of 8: first the block's gradients, their
    // lengths and shading factors (Shader::Factors8, in vector registers), then the block
    // composited sample by sample. A ray that stops inside a block has computed the gradients
    // of at most 7 samples it does not take.
    constexpr int Block = Gradient ? 8 : Chunk;
    static_assert(Chunk % Block == 0, "a block's lanes lie inside the chunk's arrays");
    float Gx[Block], Gy[Block], Gz[Block], Length[Block], Diffuse[Block], Specular[Block];
    const Float4 light = this->Lighting.LightColor4();
    int j = 0;
    for (int j0 = 0; j0 < kept && !done; j0 += Block)
    {
      const int j1 = std::min(j0 + Block, kept);
      if (Gradient)
      {
        float Weights[64]; // storedLinear: the block's corner weights (StoredGradientWeights8)
        if (storedLinear)
        {
          // A chunk's last block may be partial; the fraction arrays hold Chunk lanes (blocks
          // start at multiples of 8), so all 8 are readable.
          Sampler<T, Offset>::StoredGradientWeights8(fx + j0, fy + j0, fz + j0, j1 - j0, Weights);
        }
        for (int k = 0; k < Block; ++k)
        {
          const int jk = j0 + k;
          float g[3] = { 0.0f, 0.0f, 0.0f };
          if (jk < j1 && A[jk] > 0)
          {
            if (Sparse)
            {
              const int corner[3] = { Xi[Kept[jk]], Yi[Kept[jk]], Zi[Kept[jk]] };
              const float fraction[3] = { fx[jk], fy[jk], fz[jk] };
              SparseGradient(bricks, V, Corner[jk], corner, fraction, g);
            }
            else if (storedLinear)
            {
              this->S.template WeightedGradient<Form>(
                storedGradient, base(jk), dx, dy, dz, Weights + k, 8, g);
            }
            else
            {
              Cell cell;
              cell.Base = base(jk);
              cell.F[0] = fx[jk];
              cell.F[1] = fy[jk];
              cell.F[2] = fz[jk];
              cell.Corner[0] = Xi[Kept[jk]];
              cell.Corner[1] = Yi[Kept[jk]];
              cell.Corner[2] = Zi[Kept[jk]];
              this->S.Gradient(cell, g);
            }
          }
          Gx[k] = g[0];
          Gy[k] = g[1];
          Gz[k] = g[2];
        }
        Shader::Lengths8(Gx, Gy, Gz, Length);
        if (shade)
        {
          this->Lighting.Factors8(Gx, Gy, Gz, Length, this->Half, Diffuse, Specular);
        }
      }
      for (j = j0; j < j1; ++j)
      {
        float a = A[j];
        if (!(a > 0))
        {
          continue;
        }
        // LookupColor at the same entry and fraction (a > 0: the value is not NaN).
        Float4 e0, e1;
        std::memcpy(&e0, color + 4 * Entry[j], sizeof(e0));
        std::memcpy(&e1, color + 4 * Entry[j] + 4, sizeof(e1));
        Float4 rgb = e0 + Fr[j] * (e1 - e0);
        if (Gradient)
        {
          const int k = j - j0;
          if (gradientSize > 1)
          {
            a =
              std::min(a * Lookup(gradientOpacity, gradientSize, Length[k] * gradientScale), 1.0f);
            if (!(a > 0))
            {
              continue;
            }
            a = a < 1.0f ? 1.0f - std::pow(1.0f - a, exponent) : 1.0f;
          }
          if (shade)
          {
            rgb = Shader::Apply(rgb, Diffuse[k], Specular[k], light);
          }
        }
        ++visible;
        if (__builtin_expect(depth == InfF, 0)) // the ray's first visible sample only
        {
          depth = Tk[Kept[j]];
        }
        // alpha is c's last lane, kept as a scalar too (the same add), so that the loop does not
        // take it out of the vector twice per sample.
        const float w = (1.0f - alpha) * a;
        c += w * rgb;
        alpha += w;
        if (alpha >= stop)
        {
          done = true;
          break;
        }
      }
    }
    this->C[0] = c[0];
    this->C[1] = c[1];
    this->C[2] = c[2];
    this->C[3] = alpha;
    this->Depth = depth;
    this->Done = done;
    // Counted up to the sample that stopped the ray, as if the samples were taken one by one.
    this->Positions += done ? Kept[j] + 1 : n;
    this->Samples += done ? j + 1 : kept;
    this->Visible += visible;
  }
};

// The colour table as (r, g, b, 1) per entry, for RayIntegrator's four-lane lerp and
// compositing (4 floats per table entry: up to 1 MiB for 16-bit data; made once per cast).
void PadColors(const ClassificationTables& tables, std::vector<float>& rgb1)
{
  const std::size_t n = static_cast<std::size_t>(tables.Size);
  rgb1.resize(4 * n);
  for (std::size_t i = 0; i < n; ++i)
  {
    rgb1[4 * i] = tables.Color[3 * i];
    rgb1[4 * i + 1] = tables.Color[3 * i + 1];
    rgb1[4 * i + 2] = tables.Color[3 * i + 2];
    rgb1[4 * i + 3] = 1.0f;
  }
}

// First sample index at or after t (samples at k * step).
inline std::int64_t FirstSampleAt(double t, double step)
{
  return static_cast<std::int64_t>(std::ceil(t / step));
}

// One thread's integrator, from the per-cast state (each kind takes what it needs).
template <typename T, bool Offset, bool Sparse>
RayIntegrator<T, Offset, Sparse> MakeRay(RayIntegrator<T, Offset, Sparse>*,
  const Sampler<T, Offset>& sampler, const ClassificationTables& tables, const CastOptions& options,
  const ShadingParameters& shading, const Shader& lighting, const VolumeSamples<T>& volume,
  bool needGradient, const TableCoordinate<T>& coordinate, float gradientScale, float terminate,
  std::uint64_t offsetBits, const CellMask* cells, const CubeOfCell*, const BrickSampling* bricks,
  const float* colorRGB1)
{
  return RayIntegrator<T, Offset, Sparse>(sampler, tables, shading, lighting, volume, needGradient,
    coordinate, gradientScale, terminate, offsetBits, cells, UseAVX2(options), bricks, colorRGB1);
}

template <typename T, bool Offset>
PreIntegratedRay<T, Offset> MakeRay(PreIntegratedRay<T, Offset>*, const Sampler<T, Offset>& sampler,
  const ClassificationTables& tables, const CastOptions& options, const ShadingParameters& shading,
  const Shader& lighting, const VolumeSamples<T>& volume, bool needGradient,
  const TableCoordinate<T>& coordinate, float gradientScale, float terminate,
  std::uint64_t offsetBits, const CellMask*, const CubeOfCell* cubes, const BrickSampling*,
  const float*)
{
  return PreIntegratedRay<T, Offset>(sampler, tables, *options.PreIntegration, shading, lighting,
    volume, needGradient, coordinate, gradientScale, terminate, offsetBits, *cubes);
}

// CastRays with integer samples taken relative to `offset` (Offset) or as they are, by the
// integrator Ray (samples, or segments between them: RayTraits).
template <typename T, bool Offset, typename Ray>
void CastRaysWith(const VolumeSamples<T>& volume, const ClassificationTables& tables,
  const ShadingParameters& shading, const Occupancy& occupancy, const RayBounds* bounds,
  const RayGeometry& g, const CastOptions& options, const float* maxDistance,
  std::vector<float>& rgba, std::vector<float>& depth, CastStatistics& statistics,
  const SampleOffset& offset, const BrickSampling* bricks = nullptr)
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
  const bool needGradient = (volume.Gradient || volume.GradientAtSamples) &&
    (shading.Enabled || !tables.GradientOpacity.empty());
  // Stored gradients are in units of volume.GradientUnit (a power of two: exact); dividing
  // GradientMax by it first keeps the scale finite for any finite data (1e-310 doubles).
  const float gradientScale =
    static_cast<float>(tables.GradientOpacity.size() > 1 && tables.GradientMax > 0
        ? (tables.GradientOpacity.size() - 1) / (tables.GradientMax / volume.GradientUnit)
        : 0.0);
  const CubeLattice& L = occupancy.Lattice;
  const bool walk = skip && !occupancy.NonEmpty.empty();
  constexpr bool segments = RayTraits<Ray>::Segments;
  // The second level, where it was built for this volume (see vtkPARCCellMask.h), for samples
  // only: a clear bit says nothing about the line between two samples.
  // (below 2^31 words: the sample loop indexes it with ints)
  // Not on bricks: the mask is built from dense samples (and a brick store has its own first
  // level: uniform cubes).
  const CellMask* cells = !segments && !bricks && walk && occupancy.Cells.Fits(volume.Dims) &&
      occupancy.Cells.Words.size() < static_cast<std::size_t>(std::numeric_limits<int>::max())
    ? &occupancy.Cells
    : nullptr;

  // Where every cell of a cube is set, its samples need no test (CellMask::FullCubes).
  const std::uint8_t* fullCubes = cells && cells->FullCubes.size() == occupancy.NonEmpty.size()
    ? cells->FullCubes.data()
    : nullptr;

  // Segments under a sample window: the segment that crosses into the window has its front in
  // the piece before, whose non-empty cubes this piece does not know; every ray that enters the
  // window from there takes it, whatever this piece's own bounds say.
  const bool crossing = segments && options.SampleWindow;
  const bool bounded = skip && !crossing;
  const double perCube[3] = { 1.0 / L.CubeSize[0], 1.0 / L.CubeSize[1], 1.0 / L.CubeSize[2] };
  const int rx0 = bounded ? bounds->X0 : 0, rx1 = bounded ? bounds->X1 : W;
  const int ry0 = bounded ? bounds->Y0 : 0, ry1 = bounded ? bounds->Y1 : H;
  std::vector<std::array<std::int64_t, 5>> rowStats(
    static_cast<std::size_t>(H), { { 0, 0, 0, 0, 0 } });
  Shader shader(shading);
  shader.MinLength =
    static_cast<float>(MinimumNormalGradient(tables.ScalarMin, tables.ScalarMax, volume.Spacing) /
      volume.GradientUnit);
  const Shader& lighting = shader;
  // Segments: which cube each cell lies in (PreIntegratedRay's midpoint rule).
  std::unique_ptr<CubeOfCell> cubeOfCell(
    segments ? new CubeOfCell(occupancy, volume.Dims) : nullptr);
  // Samples: the colour table in four lanes (RayIntegrator's compositing).
  std::vector<float> colorRGB1;
  if (!segments)
  {
    PadColors(tables, colorRGB1);
  }

  const std::array<float, 3> rayOffset = g.RayOffset();

  // Every pixel is written here, BeginCast does not clear the image: the rows and columns
  // outside the bounds' rectangle, and each ray before it is cast (it may meet nothing), get
  // zero colour and +inf depth, in the threads and in cache rather than in a pass over the
  // whole image before the cast.
  vtkSMPTools::For(0, H, 1,
    [&](vtkIdType j0, vtkIdType j1)
    {
      Ray ray = MakeRay(static_cast<Ray*>(nullptr), sampler, tables, options, shading, lighting,
        volume, needGradient, coordinate, gradientScale,
        static_cast<float>(options.EarlyTerminationOpacity), offset.Bits, cells, cubeOfCell.get(),
        bricks, colorRGB1.data());
      std::copy(rayOffset.begin(), rayOffset.end(), ray.PieceOffset);
      ray.Moved = rayOffset != std::array<float, 3>{ { 0.0f, 0.0f, 0.0f } };
      for (vtkIdType j = j0; j < j1; ++j)
      {
        const std::size_t row = static_cast<std::size_t>(j) * W;
        const bool inRows = j >= ry0 && j < ry1;
        const int i0 = inRows ? std::max(rx0, 0) : W, i1 = inRows ? std::min(rx1, W) : W;
        std::fill(rgba.begin() + 4 * row, rgba.begin() + 4 * (row + i0), 0.0f);
        std::fill(depth.begin() + row, depth.begin() + row + i0, InfF);
        std::fill(rgba.begin() + 4 * (row + std::max(i0, i1)), rgba.begin() + 4 * (row + W), 0.0f);
        std::fill(depth.begin() + row + std::max(i0, i1), depth.begin() + row + W, InfF);
        auto& stats = rowStats[j];
        for (int i = i0; i < i1; ++i)
        {
          const std::size_t p = row + i;
          float* out = &rgba[4 * p];
          out[0] = out[1] = out[2] = out[3] = 0.0f;
          depth[p] = InfF;
          const float* o = &g.Origins[3 * p];
          const float* d = &g.Directions[3 * p];
          // The origin in the piece's index space (exact in double).
          double od[3] = { o[0] - static_cast<double>(rayOffset[0]),
            o[1] - static_cast<double>(rayOffset[1]), o[2] - static_cast<double>(rayOffset[2]) },
                 dd[3] = { d[0], d[1], d[2] };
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
          // Segments: the ray's samples, and the front of its first segment (where it enters),
          // come from the clipped box without the PARC bounds, the same with skipping on or off.
          double e0 = t0, e1 = t1;
          if (segments &&
            !(ClipToBox(od, dd, lo, hi, e0, e1) &&
              (options.ClippingPlanes.empty() ||
                ClipToPlanes(od, dd, options.ClippingPlanes, e0, e1))))
          {
            continue;
          }
          bool meets = true; // whether the ray meets this piece's non-empty cubes
          if (skip)
          {
            if (!(bounds->Front[p] <= bounds->Back[p]))
            {
              if (!crossing)
              {
                continue;
              }
              meets = false;
            }
            t0 = std::max(t0, static_cast<double>(bounds->Front[p]) - hair);
            t1 = std::min(t1, static_cast<double>(bounds->Back[p]) + hair);
          }
          if (meets &&
            (!ClipToBox(od, dd, lo, hi, t0, t1) ||
              (!options.ClippingPlanes.empty() &&
                !ClipToPlanes(od, dd, options.ClippingPlanes, t0, t1))))
          {
            if (!crossing)
            {
              continue;
            }
            meets = false;
          }
          // The sample indices this ray may take: the clipped interval, within the window.
          std::int64_t kLo = FirstSampleAt(segments ? e0 : t0, step),
                       kHi = static_cast<std::int64_t>(std::floor((segments ? e1 : t1) / step)) + 1;
          const std::int64_t kEntry = kLo, kExit = kHi;
          // Segments: whether the window's first segment may start in the piece before, which
          // then takes it whatever this piece's cubes say (see `crossing`). Its front is the
          // sample before the window, or, where the window starts at the ray's first sample,
          // the point where the ray enters the box, which may lie on either side of the plane.
          // (Taken where it lies in empty cubes too, it adds nothing: its ramp stays within
          // the values of the cubes it crosses.)
          // Likewise the segment from the ray's last sample to where it leaves the box, where
          // the window ends there: the exit may lie past the plane, in the next piece, and the
          // segment cross that piece's non-empty cubes (RayTraits::Leave).
          bool crossesIn = false, crossesOut = false;
          if (options.SampleWindow)
          {
            crossesIn = crossing && options.SampleWindow[2 * p] >= kEntry;
            crossesOut = crossing && options.SampleWindow[2 * p + 1] == kExit;
            kLo = std::max(kLo, options.SampleWindow[2 * p]);
            kHi = std::min(kHi, options.SampleWindow[2 * p + 1]);
            if (kLo >= kHi || (!meets && !crossesIn && !crossesOut))
            {
              continue;
            }
          }
          ++stats[0];
          ray.Begin(o, d, step, options.EarlyTermination);
          RayTraits<Ray>::Enter(ray, e0, kEntry);
          bool done = false;
          if (!walk)
          {
            ray.Add(kLo, kHi);
            if (kHi == kExit)
            {
              RayTraits<Ray>::Leave(ray, e1, kExit, true);
            }
            done = ray.Finish();
          }
          else if (cells && options.MarchRuns)
          {
            // Through non-empty cubes a chunk of positions at a time, the cell mask testing
            // each; past empty ones by the walk, started afresh where each chunk ends (from a
            // hair before it, so that rounding never drops a position of a non-empty cube).
            // Where the step is long against the cubes (half a cube crossing per position or
            // more), through empty cubes too: the mask drops a position for less than the walk
            // pays to pass the cube it lies in (measured). See CastOptions::MarchRuns.
            const double latticeOrigin[3] = { od[0] - occupancy.Origin[0],
              od[1] - occupancy.Origin[1], od[2] - occupancy.Origin[2] };
            const std::uint8_t* nonEmpty = occupancy.NonEmpty.data();
            const bool throughEmpty = step *
                (std::fabs(dd[0]) / L.CubeSize[0] + std::fabs(dd[1]) / L.CubeSize[1] +
                  std::fabs(dd[2]) / L.CubeSize[2]) >=
              0.5;
            // Whether the cube at ray distance t is a non-empty cube of the lattice (the cube
            // the walk would start in, found at once). It only picks between marching on and
            // walking, which take the same samples (a position in an empty cube lies in a clear
            // cell), so a point on a cube face may go either way: a multiply by the cubes'
            // reciprocal sizes instead of CubeWalk's division, and truncation for the floor
            // (the coordinate is checked to be non-negative first).
            const auto inNonEmptyCube = [&](double t)
            {
              std::int64_t cube = 0, stride = 1;
              for (int a = 0; a < 3; ++a)
              {
                const double c = (latticeOrigin[a] + t * dd[a]) * perCube[a];
                if (!(c >= 0 && c < L.CubeDims[a]))
                {
                  return false;
                }
                cube += static_cast<std::int64_t>(c) * stride;
                stride *= L.CubeDims[a];
              }
              return nonEmpty[cube] != 0;
            };
            std::int64_t k = kLo;
            while (k < kHi && !done)
            {
              const double tk = static_cast<double>(k) * step - hair;
              if (throughEmpty || inNonEmptyCube(tk))
              {
                const std::int64_t k1 = std::min(kHi, k + RayTraits<Ray>::Room(ray));
                done = ray.Add(k, k1);
                k = k1;
                continue;
              }
              CubeWalk cubes(L, latticeOrigin, dd, tk, t1);
              const auto filled = [&cubes, nonEmpty]
              { return cubes.InLattice() && nonEmpty[cubes.GetCubeIndex()]; };
              while (!filled() && !cubes.IsLast())
              {
                cubes.Advance();
              }
              if (!cubes.InRange() || !filled())
              {
                break;
              }
              k = std::max(k, FirstSampleAt(cubes.GetEntry() - hair, step));
              const std::int64_t k1 = std::min(kHi, k + RayTraits<Ray>::Room(ray));
              if (k < k1)
              {
                done = ray.Add(k, k1);
              }
              k = k1;
            }
            if (kHi == kExit)
            {
              RayTraits<Ray>::Leave(ray, e1, kExit, true);
            }
            done = ray.Finish();
          }
          else
          {
            // Walk the cube lattice from t0 to t1, sampling runs of non-empty cubes (each
            // widened by the hair).
            // (in the lattice's own index space: t is the same in both)
            const double latticeOrigin[3] = { od[0] - occupancy.Origin[0],
              od[1] - occupancy.Origin[1], od[2] - occupancy.Origin[2] };
            std::int64_t nextK = kLo; // never sample an index twice
            if (crossesIn)
            {
              done = ray.Add(kLo, kLo + 1); // the segment into the window (see `crossesIn`)
              nextK = kLo + 1;
            }
            CubeWalk cubes(L, latticeOrigin, dd, t0, t1);
            const std::uint8_t* nonEmpty = occupancy.NonEmpty.data();
            const auto filled = [&cubes, nonEmpty]
            { return cubes.InLattice() && nonEmpty[cubes.GetCubeIndex()]; };
            const std::int64_t lastK = kHi - 1;
            // Segments: whether a run reaches past the box's last sample, so that the segment
            // from it to the exit crosses non-empty cubes (RayTraits::Leave).
            bool pastLastSample = false;
            bool more = meets && cubes.InRange();
            while (more && !done)
            {
              // Past the empty cubes (most of a ray's cubes: a tight loop)...
              while (!filled() && !cubes.IsLast())
              {
                cubes.Advance();
              }
              if (!filled())
              {
                break;
              }
              // ... then through a run of non-empty ones, to the first empty cube or the end,
              // noting whether every one of them is full (CellMask::FullCubes).
              // A run is handed over once it holds what the ray's queue has room for, so that
              // the walk goes no further than the chunk that may stop the ray: the rest of the
              // run is the next one, starting at the cube at hand (the same samples: a run's
              // end and the next one's start meet at nextK).
              const double runStart = cubes.GetEntry();
              const double runSpan = RayTraits<Ray>::Room(ray) * step;
              std::uint8_t full = fullCubes ? fullCubes[cubes.GetCubeIndex()] : 0;
              bool split = false;
              while (!cubes.IsLast())
              {
                cubes.Advance();
                if (!filled())
                {
                  break;
                }
                if (cubes.GetEntry() - runStart >= runSpan)
                {
                  split = true;
                  break;
                }
                full &= full ? fullCubes[cubes.GetCubeIndex()] : 0;
              }
              const bool endsInside = !split && filled(); // the run reached the ray's last cube
              const double runEnd = endsInside ? cubes.GetExit() : cubes.GetEntry();
              // Segments: also the one from the run's last sample to the next, which crosses
              // the run's end.
              const std::int64_t k0 = std::max(nextK, FirstSampleAt(runStart - hair, step));
              const std::int64_t k1 = std::min(lastK + 1,
                static_cast<std::int64_t>(std::floor((runEnd + hair) / step)) + 1 +
                  (segments ? 1 : 0));
              if (k0 < k1)
              {
                done = ray.Add(k0, k1, !full);
                nextK = k1;
              }
              pastLastSample =
                pastLastSample || runEnd + hair >= static_cast<double>(kExit - 1) * step - hair;
              // Past the empty cube that ended the run (a split run goes on from the cube at
              // hand).
              more = split || (!endsInside && !cubes.IsLast());
              if (more && !split)
              {
                cubes.Advance();
              }
            }
            if (kHi == kExit)
            {
              RayTraits<Ray>::Leave(ray, e1, kExit, pastLastSample || crossesOut);
            }
            done = ray.Finish();
          }
          stats[1] += ray.Samples;
          stats[2] += ray.Visible;
          stats[3] += done ? 1 : 0;
          stats[4] += ray.Positions;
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
    statistics.SamplePositions += r[4];
  }
}

// CastRaysWith by the integrator the options ask for.
template <typename T, bool Offset>
void CastRaysFor(const VolumeSamples<T>& volume, const ClassificationTables& tables,
  const ShadingParameters& shading, const Occupancy& occupancy, const RayBounds* bounds,
  const RayGeometry& g, const CastOptions& options, const float* maxDistance,
  std::vector<float>& rgba, std::vector<float>& depth, CastStatistics& statistics,
  const SampleOffset& offset)
{
  if (options.PreIntegration)
  {
    CastRaysWith<T, Offset, PreIntegratedRay<T, Offset>>(volume, tables, shading, occupancy, bounds,
      g, options, maxDistance, rgba, depth, statistics, offset);
  }
  else
  {
    CastRaysWith<T, Offset, RayIntegrator<T, Offset>>(volume, tables, shading, occupancy, bounds, g,
      options, maxDistance, rgba, depth, statistics, offset);
  }
}

// The inputs every cast needs checked, and the outputs sized (not cleared: CastRaysWith writes
// every pixel).
void BeginCast(const ClassificationTables& tables, const RayGeometry& g, const CastOptions& options,
  std::vector<float>& rgba, std::vector<float>& depth, CastStatistics& statistics)
{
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
  const PreIntegrationTable* pre = options.PreIntegration;
  if (pre &&
    (pre->IsEmpty() || pre->TableSize != tables.Size ||
      pre->RGBA.size() != 4 * static_cast<std::size_t>(pre->Size) * pre->Size ||
      pre->Step != 0.5 * options.SampleDistance))
  {
    throw std::invalid_argument(
      "vtkparc: the pre-integration table is not built for these tables and this step");
  }
  const std::size_t pixels = static_cast<std::size_t>(g.Width) * g.Height;
  rgba.resize(4 * pixels);
  depth.resize(pixels);
}
} // anonymous namespace

template <typename T>
void CastRays(const VolumeSamples<T>& volume, const ClassificationTables& tables,
  const ShadingParameters& shading, const Occupancy& occupancy, const RayBounds* bounds,
  const RayGeometry& g, const CastOptions& options, const float* maxDistance,
  std::vector<float>& rgba, std::vector<float>& depth, CastStatistics& statistics)
{
  BeginCast(tables, g, options, rgba, depth, statistics);
  constexpr bool integral = std::is_integral<T>::value;
  const SampleOffset offset = ChooseSampleOffset<T>(tables);
  if (integral && offset.Bits != 0)
  {
    CastRaysFor<T, integral>(volume, tables, shading, occupancy, bounds, g, options, maxDistance,
      rgba, depth, statistics, offset);
  }
  else
  {
    CastRaysFor<T, false>(volume, tables, shading, occupancy, bounds, g, options, maxDistance, rgba,
      depth, statistics, SampleOffset());
  }
}

#define VTKPARC_INSTANTIATE(T)                                                                     \
  template VTKPARCRENDERING_EXPORT void CastRays<T>(const VolumeSamples<T>&,                       \
    const ClassificationTables&, const ShadingParameters&, const Occupancy&, const RayBounds*,     \
    const RayGeometry&, const CastOptions&, const float*, std::vector<float>&,                     \
    std::vector<float>&, CastStatistics&);
VTKPARC_FOR_EACH_SCALAR_TYPE(VTKPARC_INSTANTIATE);
#undef VTKPARC_INSTANTIATE

void CastRaysSparse(const BrickSampling& bricks, const VolumeSamples<float>& volume,
  const ClassificationTables& tables, const ShadingParameters& shading, const Occupancy& occupancy,
  const RayBounds* bounds, const RayGeometry& g, const CastOptions& options,
  const float* maxDistance, std::vector<float>& rgba, std::vector<float>& depth,
  CastStatistics& statistics)
{
  if (options.PreIntegration)
  {
    // PreIntegratedRay reads the samples through the dense Sampler (and a segment's front
    // sample may lie in the cube before its back sample's).
    throw std::invalid_argument("vtkparc: pre-integration is not available on the sparse path "
                                "(bricks): cast the dense samples, or the plain integrator");
  }
  if (volume.Dims != bricks.GetDims())
  {
    throw std::invalid_argument(
      "vtkparc: the sparse volume's dimensions differ from the bricks' box");
  }
  BeginCast(tables, g, options, rgba, depth, statistics);
  // Gradients at the samples, from the bricks (stored gradients are per voxel of a dense box).
  VolumeSamples<float> v = volume;
  v.Data = nullptr;
  v.Gradient = nullptr;
  v.GradientAtSamples = true;
  CastRaysWith<float, false, RayIntegrator<float, false, true>>(v, tables, shading, occupancy,
    bounds, g, options, maxDistance, rgba, depth, statistics, SampleOffset(), &bricks);
}

} // namespace vtkparc
