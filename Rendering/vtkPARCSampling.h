// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   vtkPARCSampling.h
 * @brief  What one sample is: the classification tables and their lookup, the volume and its
 *         trilinear (or nearest) interpolation, per-voxel gradients, and Phong shading.
 *
 * The fast integrator's inner loop is made of these pieces, so the lookups, the Sampler and
 * the Shader are inline here (one translation unit sees the whole loop and can keep
 * everything in registers); only the per-volume and per-step preparations live in the .cxx.
 */
#ifndef vtkPARCSampling_h
#define vtkPARCSampling_h

#include "vtkPARCInstructionSets.h" // for VTKPARC_SIMD_INLINE
#include "vtkPARCRenderingModule.h" // for export macro

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <type_traits>
#include <vector>

namespace vtkparc
{
/// Transfer functions as tables over [ScalarMin, ScalarMax], looked up with linear interpolation.
struct VTKPARCRENDERING_EXPORT ClassificationTables
{
  double ScalarMin = 0, ScalarMax = 1;
  int Size = 0;
  std::vector<float> Opacity;          ///< raw scalar opacity, Size entries
  std::vector<float> CorrectedOpacity; ///< 1 - (1 - a)^(dt / unit), for the current step
  double CorrectionExponent = 1;       ///< dt / unit of CorrectedOpacity
  std::vector<float> Color;            ///< RGB, 3 * Size entries
  // Gradient opacity over [0, GradientMax]; empty = off.
  std::vector<float> GradientOpacity;
  double GradientMax = 1;

  /// Fill CorrectedOpacity for a step of `step` world units and a unit distance `unit`.
  void CorrectForStep(double step, double unit);
};

/**
 * Phong shading of the gradient normal, two-sided: colour * (ambient + diffuse |N.L|) +
 * specular |N.H|^power, with N the normalised gradient, L the direction to the (first)
 * light and H the half vector between L and the direction to the eye, all in the data frame
 * (index axes scaled by the spacing). Where the gradient is shorter than
 * MinimumNormalGradient (relative to the data's range, so the picture does not depend on the
 * data's magnitude) there is no normal and the sample gets colour * (ambient + diffuse), no
 * highlight. The shaded colour is clamped to [0, 1] before it is premultiplied by opacity.
 */
struct VTKPARCRENDERING_EXPORT ShadingParameters
{
  bool Enabled = false;
  double Ambient = 0.1, Diffuse = 0.7, Specular = 0.2, SpecularPower = 10;
  std::array<double, 3> LightDirection{ { 0, 0, 1 } }; ///< unit, data frame, towards the light
  std::array<double, 3> LightColor{ { 1, 1, 1 } };     ///< colour times intensity
};

/// A volume of samples in memory (VTK layout, x fastest) and how to read it.
template <typename T>
struct VolumeSamples
{
  const T* Data = nullptr;
  std::array<int, 3> Dims{ { 1, 1, 1 } };
  std::array<double, 3> Spacing{ { 1, 1, 1 } };
  /// Per-voxel gradient in the data frame (in units of GradientUnit world gradients), or null:
  /// needed for shading and gradient opacity. 3 floats a voxel, or with PackedGradient one
  /// packed word.
  const float* Gradient = nullptr;
  /// Whether Gradient holds one packed 32-bit word per voxel (data of at most 8 bits only:
  /// PackedGradients), read and written through memcpy, never as a float, instead of 3 floats.
  /// The same bits, a third of the memory, more arithmetic per sample.
  bool PackedGradient = false;
  /**
   * Without stored gradients, whether the samplers compute them where they are needed, from
   * the voxels, by the same rule (VoxelGradient) and so to the same bits: no memory per voxel,
   * some arithmetic per shaded sample.
   */
  bool GradientAtSamples = false;
  /// World gradient of one stored gradient unit: a power of two (ComputeGradients picks it so
  /// that stored gradients of any finite data neither overflow nor underflow float; scaling by
  /// a power of two changes no rounding, so the picture does not depend on it).
  double GradientUnit = 1;
  bool Linear = true; ///< trilinear, else nearest
};

/**
 * The gradient rule, the one place it is computed: the gradient at voxel (x, y, z) in the data
 * frame by central differences (one-sided at the border), in units of 1 / perUnit world
 * gradients (perUnit a power of two: see VolumeSamples::GradientUnit), each component
 * rounded once to float; a component that is not finite (a NaN or infinite neighbour) is 0.
 */
template <typename T>
inline void VoxelGradient(
  const VolumeSamples<T>& volume, int x, int y, int z, double perUnit, float g[3]);

/**
 * Per-voxel gradient in the data frame (central differences, one-sided at the border), stored
 * in units of `unit` (a power of two at least the largest gradient the finite range of the
 * data allows), in the form volume.PackedGradient says (packed or 3 floats per voxel). A
 * component that is not finite (a NaN or infinite neighbour) is stored as 0. `maxMagnitude` is the
 * largest magnitude in world units, over the samples of `maxBox` (inclusive index ranges x0 x1 y0
 * y1 z0 z1) or all: a piece of a volume measures it over the samples it owns, not over its ghost
 * layers, whose one-sided differences the whole volume does not have (so every rank's gradient
 * opacity table is the serial one). Without `store`, only `maxMagnitude` and `unit` are computed
 * and `gradient` is left empty (the samplers then compute gradients at the samples:
 * VolumeSamples::GradientAtSamples).
 */
template <typename T>
void ComputeGradients(const VolumeSamples<T>& volume, std::vector<float>& gradient,
  double& maxMagnitude, double& unit, const int* maxBox = nullptr, bool store = true);

/**
 * ComputeGradients' rule on the slices [first, last] along `axis` only, for a piece that moves
 * and keeps what it holds: in the unit ComputeGradients picks for finite data within [lo, hi]
 * (given, so that every piece can take the whole volume's, the serial one; returned in
 * `unit`), into `gradient` (GradientWordsPerVoxel(volume.PackedGradient) words per voxel
 * of `volume` from its voxel 0; null: only the maxima), and per slice the largest magnitude (world
 * units) over the samples of `maxBox` in it (`sliceMax`, one per slice; first > last: only the
 * unit). Throws std::invalid_argument for slices that do not fit the volume.
 */
template <typename T>
void ComputeGradientSlices(const VolumeSamples<T>& volume, double lo, double hi, int axis,
  int first, int last, float* gradient, std::vector<double>& sliceMax, double& unit,
  const int* maxBox = nullptr);

/// Shorter gradients (world units) have no normal: 2^-40 of the table's scalar range over the
/// smallest spacing, so the rule scales with the data (the fast and reference paths share it).
inline double MinimumNormalGradient(
  double scalarMin, double scalarMax, const std::array<double, 3>& spacing)
{
  const double range = scalarMax - scalarMin;
  const double s = std::min({ spacing[0], spacing[1], spacing[2] });
  return range > 0 && range < HUGE_VAL && s > 0 ? std::ldexp(range / s, -40) : 0.0;
}

// Linear table lookup, clamped at the ends (the convention OpacitySupport::FromTable assumes).
// A NaN coordinate reads entry 0 and returns NaN, which the integrators' `a > 0` test drops:
// a NaN sample is transparent. (max(0, x) is 0 for NaN x, so the index is always in range.)
// MayBeNaN = false, for coordinates that cannot be NaN (integer data), skips that max.
template <bool MayBeNaN = true>
inline float Lookup(const float* table, int size, float u)
{
  u = std::min(std::max(u, 0.0f), static_cast<float>(size - 1)); // NaN stays NaN
  int i = static_cast<int>(MayBeNaN ? std::max(0.0f, u) : u);
  i = std::min(i, size - 2);
  const float f = u - static_cast<float>(i);
  return table[i] + f * (table[i + 1] - table[i]);
}

template <bool MayBeNaN = true>
inline void LookupColor(const float* table, int size, float u, float c[3])
{
  u = std::min(std::max(u, 0.0f), static_cast<float>(size - 1)); // NaN stays NaN
  int i = static_cast<int>(MayBeNaN ? std::max(0.0f, u) : u);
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
  int Corner[3]; ///< the low corner's voxel indices (Base = Corner . strides)
};

/// The type samples of T are interpolated in: float, but double for double data (values beyond
/// float's range would overflow).
template <typename T>
struct SampleValue
{
  using Type = float;
};
template <>
struct SampleValue<double>
{
  using Type = double;
};

/**
 * The integer that integer samples are taken relative to: voxel values far from zero against
 * the table's range (int32 in [1420008249, 1420008260], uint16 in [64220, 64705]) would lose
 * their digits as floats, so the sampler subtracts this offset exactly, in 64-bit integers,
 * before a value becomes float (Sampler<T, true>), and interpolates differences to it, which
 * for data within the table's range are at most the range (exact below 2^24). Zero (the plain
 * float path, unchanged) where the table's ScalarMin is within its range of zero, and for float
 * and double data. Bits is the offset as T converted to 64 bits (modular), Value the offset.
 */
struct SampleOffset
{
  double Value = 0;
  std::uint64_t Bits = 0;
};

template <typename T>
SampleOffset ChooseSampleOffset(double scalarMin, double scalarMax)
{
  SampleOffset o;
  const double range = scalarMax - scalarMin;
  if (!std::numeric_limits<T>::is_integer || !(std::fabs(scalarMin) > range) ||
    !std::isfinite(scalarMin))
  {
    return o;
  }
  // Within T (ScalarMin is at or below the data, which T holds; double's rounding of a 64-bit
  // minimum may land one step outside).
  const double lowest = static_cast<double>(std::numeric_limits<T>::lowest());
  const double beyond = 2.0 * (static_cast<double>(std::numeric_limits<T>::max() / 2) + 1);
  const double m = std::floor(scalarMin);
  const T v = m <= lowest ? std::numeric_limits<T>::lowest()
                          : (m >= beyond ? std::numeric_limits<T>::max() : static_cast<T>(m));
  o.Value = static_cast<double>(v);
  o.Bits = static_cast<std::uint64_t>(v);
  return o;
}

template <typename T>
SampleOffset ChooseSampleOffset(const ClassificationTables& t)
{
  return ChooseSampleOffset<T>(t.ScalarMin, t.ScalarMax);
}

/// a - b in double, rounded once: exact in 64-bit integers for integer T (converting each to
/// double first would round 64-bit values far from zero, and their gradients with them).
/// Integers of at most 32 bits: their difference in 64 bits, exact, without a branch (the
/// shaded samples take 24 differences each, and a branch on their signs mispredicts).
template <typename T>
inline double Difference(T a, T b)
{
  if (!std::numeric_limits<T>::is_integer)
  {
    return static_cast<double>(a) - static_cast<double>(b);
  }
  if (sizeof(T) <= 4)
  {
    return static_cast<double>(static_cast<std::int64_t>(a) - static_cast<std::int64_t>(b));
  }
  const std::uint64_t ua = static_cast<std::uint64_t>(a), ub = static_cast<std::uint64_t>(b);
  return a >= b ? static_cast<double>(ua - ub) : -static_cast<double>(ub - ua);
}

/**
 * The gradient rule's arithmetic, the one place it is written: a component is the difference
 * of two neighbours times GradientFactor(span, perUnit), the reciprocal of the world distance
 * between them in units of 1 / perUnit (0 where they coincide), rounded once to float; 0 where
 * it is not finite. The factor is computed once per axis and span: a multiply per component
 * where a division by the span cost a shaded sample 24 divisions.
 */
inline double GradientFactor(double span, double perUnit)
{
  return span > 0 ? perUnit / span : 0.0;
}
inline float GradientComponent(double difference, double factor)
{
  const double ga = difference * factor;
  return std::isfinite(ga) ? static_cast<float>(ga) : 0.0f;
}

template <typename T>
inline void VoxelGradient(
  const VolumeSamples<T>& volume, int x, int y, int z, double perUnit, float g[3])
{
  const int c[3] = { x, y, z };
  const std::int64_t nx = volume.Dims[0], ny = volume.Dims[1];
  for (int a = 0; a < 3; ++a)
  {
    int lo[3] = { x, y, z }, hi[3] = { x, y, z };
    lo[a] = std::max(c[a] - 1, 0);
    hi[a] = std::min(c[a] + 1, volume.Dims[a] - 1);
    const T vl = volume.Data[lo[0] + nx * (lo[1] + ny * lo[2])];
    const T vh = volume.Data[hi[0] + nx * (hi[1] + ny * hi[2])];
    g[a] = GradientComponent(
      Difference(vh, vl), GradientFactor((hi[a] - lo[a]) * volume.Spacing[a], perUnit));
  }
}

/**
 * Packed stored gradients, for integer data of at most 16 bits: one 32-bit word a voxel where
 * float gradients take three (4 bytes instead of 12). The word holds the voxel's difference
 * along each axis in units of the interior's span: the central difference as it is, a one-sided
 * difference at the border doubled, 0 along a flat axis. Halving a span doubles its
 * GradientFactor exactly (a power-of-two scale changes no rounding), so GradientComponent(the
 * difference, the interior factor) is VoxelGradient's component to the bit. Two layouts
 * (PackedWord):
 * - 8-bit data (ExactPackedGradients): three 10-bit two's complement fields, x in the low bits,
 *   each difference (within [-510, 510]) as it is. A packed store gives the float store's
 *   pictures.
 * - 16-bit data: differences within [-131070, 131070], which three fields of a word cannot
 *   hold as they are. The three share an exponent: 9-bit fields q (x in the low bits) and in
 *   the top 5 bits the smallest e for which every |q| = |d / 2^e|, rounded half away from 0,
 *   is at most 255; each difference decodes as q 2^e. Exact where every |d| <= 255 (88% of the
 *   CT head's voxels, the smooth ones); elsewhere a difference is off by at most 2^(e-1), under
 *   1/255 of the voxel's largest (CT head: normals within 0.35 degrees, 0.018 on average,
 *   lengths within 0.53%). Close to the float store's pictures, not its bits, so the mapper
 *   takes it only where float gradients would not fit its memory limit.
 */
template <typename T>
struct PackedGradients
  : std::integral_constant<bool, std::numeric_limits<T>::is_integer && sizeof(T) <= 2>
{
};

/// Whether T's packed words (PackedGradients) hold every difference as it is.
template <typename T>
struct ExactPackedGradients
  : std::integral_constant<bool, std::numeric_limits<T>::is_integer && sizeof(T) == 1>
{
};

/// 32-bit words of the gradient store per voxel: 1 packed (PackedGradients), else 3 floats.
inline int GradientWordsPerVoxel(bool packed)
{
  return packed ? 1 : 3;
}

/// The layout of T's packed words (PackedGradients), the one place it is written: Pack() of
/// three differences in interior units, Difference() of a field as the word decodes it.
template <typename T, bool Exact = ExactPackedGradients<T>::value>
struct PackedWord
{
  /// 8-bit data: the differences as they are (each within [-512, 511]).
  static std::uint32_t Pack(const int d[3])
  {
    return (static_cast<std::uint32_t>(d[0]) & 1023u) |
      ((static_cast<std::uint32_t>(d[1]) & 1023u) << 10) |
      ((static_cast<std::uint32_t>(d[2]) & 1023u) << 20);
  }
  /// Field `axis`, sign-extended.
  static int Difference(std::uint32_t word, int axis)
  {
    return static_cast<std::int32_t>(word << (22 - 10 * axis)) >> 22;
  }
  /// The fields of four lanes of `word` (a vector of four copies) shifted left by Up[lane] and
  /// back by Down: sign-extended; lane 3 repeats x (WeightedPackedGradient multiplies it by 0).
  static constexpr int Up[4] = { 22, 12, 2, 22 };
  static constexpr int Down = 22;
  /// The power of two each field is multiplied by: 1.
  static int Exponent(std::uint32_t) { return 0; }
};

template <typename T>
struct PackedWord<T, false>
{
  /// 16-bit data: the differences (each within [-131070, 131070]) with a shared exponent.
  static std::uint32_t Pack(const int d[3])
  {
    const int largest = std::max({ std::abs(d[0]), std::abs(d[1]), std::abs(d[2]) });
    int e = 0;
    while (Rounded(largest, e) > 255)
    {
      ++e;
    }
    std::uint32_t word = static_cast<std::uint32_t>(e) << 27;
    for (int a = 0; a < 3; ++a)
    {
      const int q = d[a] < 0 ? -Rounded(-d[a], e) : Rounded(d[a], e);
      word |= (static_cast<std::uint32_t>(q) & 511u) << (9 * a);
    }
    return word;
  }
  static int Difference(std::uint32_t word, int axis)
  {
    return (static_cast<std::int32_t>(word << (23 - 9 * axis)) >> 23) * (1 << Exponent(word));
  }
  static constexpr int Up[4] = { 23, 14, 5, 23 };
  static constexpr int Down = 23;
  static int Exponent(std::uint32_t word) { return static_cast<int>(word >> 27); }

private:
  // |d| / 2^e rounded half away from 0 (m = |d| >= 0).
  static int Rounded(int m, int e) { return e == 0 ? m : (m + (1 << (e - 1))) >> e; }
};

/// Field `axis` of a packed word of T's layout, decoded (sign-extended, times its exponent).
template <typename T>
inline int PackedDifference(std::uint32_t word, int axis)
{
  return PackedWord<T>::Difference(word, axis);
}

/// VoxelGradient's differences at (x, y, z) packed (PackedGradients; T of at most 16 bits).
template <typename T>
inline std::uint32_t PackedVoxelGradient(const VolumeSamples<T>& volume, int x, int y, int z)
{
  const int c[3] = { x, y, z };
  const std::int64_t nx = volume.Dims[0], ny = volume.Dims[1];
  int e[3];
  for (int a = 0; a < 3; ++a)
  {
    int lo[3] = { x, y, z }, hi[3] = { x, y, z };
    lo[a] = std::max(c[a] - 1, 0);
    hi[a] = std::min(c[a] + 1, volume.Dims[a] - 1);
    const int span = hi[a] - lo[a]; // 2 inside, 1 at the border, 0 along a flat axis
    const int d = static_cast<int>(volume.Data[hi[0] + nx * (hi[1] + ny * hi[2])]) -
      static_cast<int>(volume.Data[lo[0] + nx * (lo[1] + ny * lo[2])]);
    e[a] = span == 2 ? d : 2 * d;
  }
  return PackedWord<T>::Pack(e);
}

/// A packed word decoded: GradientComponent of each field and the interior factors (`factor`:
/// GradientFactor over two spacings, one per axis; 0 along a flat axis).
template <typename T>
inline void UnpackGradient(std::uint32_t word, const double factor[3], float g[3])
{
  for (int a = 0; a < 3; ++a)
  {
    g[a] = GradientComponent(PackedDifference<T>(word, a), factor[a]);
  }
}

/**
 * Whether one float multiply decodes every packed field of T's layout as GradientComponent(d,
 * factor[a]) does: float(d) * float(factor[a]) gives its bits for every difference d a word
 * can hold, on each axis. True for a power-of-two factor (the usual unit spacing: the unit is a
 * power of two); checked exhaustively, so any factor for which it holds qualifies.
 */
template <typename T>
inline bool PackedDecodesInFloat(const double factor[3])
{
  const int exponents = ExactPackedGradients<T>::value ? 1 : 11; // 16 bits: e <= 10
  const int lowest = ExactPackedGradients<T>::value ? -512 : -255;
  const int highest = ExactPackedGradients<T>::value ? 511 : 255;
  for (int a = 0; a < 3; ++a)
  {
    const float f = static_cast<float>(factor[a]);
    for (int x = 0; x < exponents; ++x)
    {
      for (int q = lowest; q <= highest; ++q)
      {
        const int d = q * (1 << x);
        const float fast = static_cast<float>(d) * f, rule = GradientComponent(d, factor[a]);
        if (std::memcmp(&fast, &rule, sizeof(float)) != 0)
        {
          return false;
        }
      }
    }
  }
  return true;
}

/**
 * The form of a gradient store as the sampler reads it, fixed for a cast: 3 floats per voxel,
 * or packed words (PackedGradients) decoded in float (PackedDecodesInFloat) or in double. The
 * fast integrator's sample loop takes it as a template parameter, so that each form has its
 * own loop and no shaded sample tests it.
 */
enum class GradientStoreForm
{
  Floats,
  PackedFloatDecode,
  PackedDoubleDecode
};

/// The four lanes of WeightedPackedGradient's factors, in float or double.
template <typename F>
struct PackedFactorLanes;
template <>
struct PackedFactorLanes<float>
{
  using Type = float __attribute__((vector_size(16)));
};
template <>
struct PackedFactorLanes<double>
{
  using Type = double __attribute__((vector_size(32)));
};

/**
 * A sample value's table coordinate u = (v - ScalarMin) (Size - 1) / (ScalarMax - ScalarMin).
 * Integer data: in float, as w * Scale + Shift of the sampled w = v - offset (see SampleOffset;
 * offset 0: v * Scale + Shift). Float and double data: in double, so that any finite range maps
 * at full precision (a range of 1e-38 or of 1e45 overflows a float scale). NaN stays NaN, ±Inf
 * stays ±Inf (the lookups clamp it to the table ends).
 */
template <typename T>
struct TableCoordinate
{
  float Scale = 0, Shift = 0;
  explicit TableCoordinate(const ClassificationTables& t, double offset = 0)
  {
    const double range = t.ScalarMax - t.ScalarMin;
    this->Scale = static_cast<float>(range > 0 ? (t.Size - 1) / range : 0.0);
    this->Shift = static_cast<float>(
      offset == 0 ? -t.ScalarMin * this->Scale : (offset - t.ScalarMin) * this->Scale);
  }
  inline float operator()(float v) const { return v * this->Scale + this->Shift; }
};

template <typename T>
struct FloatingTableCoordinate
{
  double Min = 0, Scale = 0;
  explicit FloatingTableCoordinate(const ClassificationTables& t, double = 0)
  {
    const double range = t.ScalarMax - t.ScalarMin;
    this->Min = t.ScalarMin;
    this->Scale = range > 0 && range < HUGE_VAL ? (t.Size - 1) / range : 0.0;
  }
  inline float operator()(typename SampleValue<T>::Type v) const
  {
    return static_cast<float>((static_cast<double>(v) - this->Min) * this->Scale);
  }
};
template <>
struct TableCoordinate<float> : FloatingTableCoordinate<float>
{
  using FloatingTableCoordinate<float>::FloatingTableCoordinate;
};
template <>
struct TableCoordinate<double> : FloatingTableCoordinate<double>
{
  using FloatingTableCoordinate<double>::FloatingTableCoordinate;
};

/// One voxel value as the sampler interpolates it: as is, or (Offset, integer T only) its
/// difference to the offset, exact in 64-bit modular arithmetic (the difference of data within
/// the table's range fits in int64).
template <typename T, bool Offset>
inline typename SampleValue<T>::Type LoadSample(T v, std::uint64_t offsetBits)
{
  using ValueType = typename SampleValue<T>::Type;
  return Offset
    ? static_cast<ValueType>(static_cast<std::int64_t>(static_cast<std::uint64_t>(v) - offsetBits))
    : static_cast<ValueType>(v);
}

/**
 * How a volume of `dims` samples (x fastest) is addressed, the one place it is derived: the
 * strides, the offsets of a cell's +x, +y, +z corners (0 along a flat axis, which has no
 * neighbour: the reads stay in bounds), the largest coordinate and the last cell's low corner
 * per axis. The samplers, the fast integrator's sample loop and the cell mask share it.
 */
/**
 * The positions o + t[i] d of samples i < n, computed in the rays' index space, then moved by
 * -offset into the samples' (RayGeometry::RayOffset: exact) and clamped into [0, max] as
 * Sampler::Locate clamps. Moved: whether there is an offset; without one (every serial cast)
 * the move is not computed at all, the same bits for less work in the per-sample pass.
 */
template <bool Moved>
VTKPARC_SIMD_INLINE void PlaceSamples(int n, const float* t, const float o[3], const float d[3],
  const float offset[3], const float max[3], float* x, float* y, float* z)
{
  const float o0 = o[0], o1 = o[1], o2 = o[2], d0 = d[0], d1 = d[1], d2 = d[2];
  const float p0 = offset[0], p1 = offset[1], p2 = offset[2];
  const float m0 = max[0], m1 = max[1], m2 = max[2];
  for (int i = 0; i < n; ++i)
  {
    const float a = o0 + t[i] * d0, b = o1 + t[i] * d1, c = o2 + t[i] * d2;
    x[i] = std::min(std::max(Moved ? a - p0 : a, 0.0f), m0);
    y[i] = std::min(std::max(Moved ? b - p1 : b, 0.0f), m1);
    z[i] = std::min(std::max(Moved ? c - p2 : c, 0.0f), m2);
  }
}

struct SampleGrid
{
  std::int64_t Sy, Sz; ///< strides of y and z (x: 1)
  std::int64_t Dx, Dy, Dz;
  int Step[3];  ///< 1, or 0 along a flat axis
  float Max[3]; ///< dims - 1
  int Last[3];  ///< max(dims - 2, 0)

  explicit SampleGrid(const std::array<int, 3>& dims)
    : Sy(dims[0])
    , Sz(static_cast<std::int64_t>(dims[0]) * dims[1])
  {
    for (int a = 0; a < 3; ++a)
    {
      this->Step[a] = dims[a] > 1;
      this->Max[a] = static_cast<float>(dims[a] - 1);
      this->Last[a] = std::max(dims[a] - 2, 0);
    }
    this->Dx = this->Step[0];
    this->Dy = this->Sy * this->Step[1];
    this->Dz = this->Sz * this->Step[2];
  }

  /// The low corner of the cell holding x (already clamped to [0, Max[a]]) along axis a; at the
  /// last sample, the cell below (fraction 1).
  int Corner(float x, int a) const { return std::min(static_cast<int>(x), this->Last[a]); }
};

/// Trilinear interpolation of a cell's corner values (vXYZ: corner at +X, +Y, +Z) at fractions
/// (fx, fy, fz): x first, then y, then z, the one order every caster uses.
template <typename V>
inline V Trilinear(
  V v000, V v100, V v010, V v110, V v001, V v101, V v011, V v111, float fx, float fy, float fz)
{
  const V x00 = v000 + fx * (v100 - v000), x10 = v010 + fx * (v110 - v010);
  const V x01 = v001 + fx * (v101 - v001), x11 = v011 + fx * (v111 - v011);
  const V y0 = x00 + fy * (x10 - x00), y1 = x01 + fy * (x11 - x01);
  return y0 + fz * (y1 - y0);
}

/**
 * Trilinear's value as a sample of T data: NaN where a corner is infinite, as where one is NaN
 * (a transparent sample, the reference integrator's rule). Trilinear alone gives NaN for most
 * such cells, where the infinite corner meets its own negation in a lerp, but +-Inf where it
 * lies on the upper side of every lerp (the +x+y+z corner with every fraction above 0); the
 * table lookups clamped that to a table end, so an opaque end drew those cells. (v - v) + v is
 * v for finite v and NaN for infinite or NaN v (and +0 for -0, the same table coordinate).
 * Integer data has no infinite values: it is v as it is.
 */
template <typename T, typename V>
inline V FiniteOrNaN(V v)
{
  return std::numeric_limits<T>::is_integer ? v : (v - v) + v;
}

/// Offset = true (integer T only): values are sampled relative to `offsetBits` (SampleOffset).
template <typename T, bool Offset = false>
class Sampler
{
public:
  using ValueType = typename SampleValue<T>::Type;

  explicit Sampler(const VolumeSamples<T>& v, std::uint64_t offsetBits = 0)
    : V(v)
    , G(v.Dims)
    , OffsetBits(offsetBits)
  {
    const double perUnit = 1.0 / v.GradientUnit; // a power of two: exact
    for (int a = 0; a < 3; ++a)
    {
      this->InteriorFactor[a] = this->G.Step[a] ? GradientFactor(2 * v.Spacing[a], perUnit) : 0.0;
      // GradientComponent's "not finite: 0" for the packed fields: with an infinite factor
      // every component is 0 (any difference times it is infinite or NaN), as a factor of 0
      // gives.
      this->PackedFactor[a] =
        std::isfinite(this->InteriorFactor[a]) ? this->InteriorFactor[a] : 0.0;
    }
    this->PackedFactor[3] = 0.0;
    if (PackedGradients<T>::value && v.PackedGradient)
    {
      this->StoreForm = PackedDecodesInFloat<T>(this->PackedFactor)
        ? GradientStoreForm::PackedFloatDecode
        : GradientStoreForm::PackedDoubleDecode;
    }
    for (int a = 0; a < 4; ++a)
    {
      this->PackedFloatFactor[a] = static_cast<float>(this->PackedFactor[a]);
    }
  }

  /// The volume's addressing.
  const SampleGrid& GetGrid() const { return this->G; }

  inline Cell Locate(const float p[3]) const
  {
    Cell c;
    int i[3];
    for (int a = 0; a < 3; ++a)
    {
      const float x = std::min(std::max(p[a], 0.0f), this->G.Max[a]);
      const int xi = this->G.Corner(x, a);
      i[a] = xi;
      c.Corner[a] = xi;
      c.F[a] = x - static_cast<float>(xi);
    }
    c.Base = i[0] + this->G.Sy * i[1] + this->G.Sz * i[2];
    return c;
  }

  inline ValueType Value(const Cell& c) const
  {
    const T* d = this->V.Data + c.Base;
    if (!this->V.Linear)
    {
      const std::int64_t o = (c.F[0] >= 0.5f ? this->G.Dx : 0) + (c.F[1] >= 0.5f ? this->G.Dy : 0) +
        (c.F[2] >= 0.5f ? this->G.Dz : 0);
      return this->Load(d[o]);
    }
    const std::int64_t dx = this->G.Dx, dy = this->G.Dy, dz = this->G.Dz;
    return FiniteOrNaN<T>(Trilinear(this->Load(d[0]), this->Load(d[dx]), this->Load(d[dy]),
      this->Load(d[dx + dy]), this->Load(d[dz]), this->Load(d[dx + dz]), this->Load(d[dy + dz]),
      this->Load(d[dx + dy + dz]), c.F[0], c.F[1], c.F[2]));
  }

  inline void Gradient(const Cell& c, float g[3]) const
  {
    if (!this->V.Gradient)
    {
      this->GradientAtSample(c, g);
      return;
    }
    const float* G = this->V.Gradient;
    const std::int64_t dx = this->G.Dx, dy = this->G.Dy, dz = this->G.Dz;
    if (!this->V.Linear)
    {
      const std::int64_t o =
        c.Base + (c.F[0] >= 0.5f ? dx : 0) + (c.F[1] >= 0.5f ? dy : 0) + (c.F[2] >= 0.5f ? dz : 0);
      if (PackedGradients<T>::value && this->V.PackedGradient)
      {
        std::uint32_t word;
        std::memcpy(&word, G + o, sizeof(word));
        UnpackGradient<T>(word, this->InteriorFactor, g);
        return;
      }
      g[0] = G[3 * o];
      g[1] = G[3 * o + 1];
      g[2] = G[3 * o + 2];
      return;
    }
    const float fx = c.F[0], fy = c.F[1], fz = c.F[2];
    const float w[8] = { (1 - fx) * (1 - fy) * (1 - fz), fx * (1 - fy) * (1 - fz),
      (1 - fx) * fy * (1 - fz), fx * fy * (1 - fz), (1 - fx) * (1 - fy) * fz, fx * (1 - fy) * fz,
      (1 - fx) * fy * fz, fx * fy * fz };
    switch (this->StoreForm)
    {
      case GradientStoreForm::PackedFloatDecode:
        this->WeightedGradient<GradientStoreForm::PackedFloatDecode>(
          G, c.Base, dx, dy, dz, w, 1, g);
        break;
      case GradientStoreForm::PackedDoubleDecode:
        this->WeightedGradient<GradientStoreForm::PackedDoubleDecode>(
          G, c.Base, dx, dy, dz, w, 1, g);
        break;
      default:
        this->WeightedGradient<GradientStoreForm::Floats>(G, c.Base, dx, dy, dz, w, 1, g);
    }
  }

  /// The form of this volume's gradient store (Floats without one).
  GradientStoreForm GetGradientStoreForm() const { return this->StoreForm; }

  /**
   * Gradient()'s trilinear interpolation of the store `G` in the cell at `base`, with the
   * corner weights w[0], w[stride], ..., w[7 * stride] (as Gradient() computes them, or
   * StoredGradientWeights8()). `Form`: this volume's GetGradientStoreForm(), a template
   * parameter for the fast integrator's sample loop, which calls it for every shaded sample of
   * stored gradients.
   */
  template <GradientStoreForm Form>
  inline void WeightedGradient(const float* G, std::int64_t base, std::int64_t dx, std::int64_t dy,
    std::int64_t dz, const float* w, int stride, float g[3]) const
  {
    this->WeightedGradientIn(
      std::integral_constant<GradientStoreForm, Form>(), G, base, dx, dy, dz, w, stride, g);
  }

  /**
   * WeightedGradient()'s corner weights for the fractions fx[k], fy[k], fz[k] of a block's
   * first `count` samples (count <= 8), in vector registers: w[8 * corner + k] is corner's
   * weight for k, the same products in the same order. fx[0..7] (and fy's, fz's) must be
   * readable; the lanes from `count` on may hold anything (stale stack values of a partial
   * block) and are taken as 0, since arithmetic on such values (denormals, say) can be slow.
   */
  static inline void StoredGradientWeights8(
    const float* fx, const float* fy, const float* fz, int count, float w[64])
  {
    using Float8 = float __attribute__((vector_size(32)));
    using Int8 = std::int32_t __attribute__((vector_size(32)));
    const Int8 lane = { 0, 1, 2, 3, 4, 5, 6, 7 };
    const Int8 used = lane < count; // all ones in the block's lanes
    Int8 xi, yi, zi;
    std::memcpy(&xi, fx, sizeof(xi));
    std::memcpy(&yi, fy, sizeof(yi));
    std::memcpy(&zi, fz, sizeof(zi));
    const Float8 x = reinterpret_cast<Float8>(xi & used), y = reinterpret_cast<Float8>(yi & used),
                 z = reinterpret_cast<Float8>(zi & used);
    const Float8 ux = 1 - x, uy = 1 - y, uz = 1 - z;
    const Float8 c[8] = { ux * uy * uz, x * uy * uz, ux * y * uz, x * y * uz, ux * uy * z,
      x * uy * z, ux * y * z, x * y * z };
    std::memcpy(w, c, sizeof(c));
  }

private:
  template <GradientStoreForm Form>
  using FormTag = std::integral_constant<GradientStoreForm, Form>;

  // WeightedGradient() of float gradients (3 floats per voxel, the store padded by one float).
  inline void WeightedGradientIn(FormTag<GradientStoreForm::Floats>, const float* G,
    std::int64_t base, std::int64_t dx, std::int64_t dy, std::int64_t dz, const float* w,
    int stride, float g[3]) const
  {
    const std::int64_t o[8] = { base, base + dx, base + dy, base + dx + dy, base + dz,
      base + dx + dz, base + dy + dz, base + dx + dy + dz };
    // Four lanes, the fourth a neighbour's component (never used; the stores are padded by one
    // float): per component the same multiply-adds in the same order, so the same bits.
    using Float4 = float __attribute__((vector_size(16)));
    Float4 sum = { 0, 0, 0, 0 };
    for (int k = 0; k < 8; ++k)
    {
      Float4 gk;
      std::memcpy(&gk, G + 3 * o[k], sizeof(gk));
      sum += w[k * stride] * gk;
    }
    g[0] = sum[0];
    g[1] = sum[1];
    g[2] = sum[2];
  }

  // WeightedGradient() of packed gradients decoded in float (PackedDecodesInFloat: one float
  // multiply gives the same bits, in about two thirds of the instructions) or in double.
  inline void WeightedGradientIn(FormTag<GradientStoreForm::PackedFloatDecode>, const float* G,
    std::int64_t base, std::int64_t dx, std::int64_t dy, std::int64_t dz, const float* w,
    int stride, float g[3]) const
  {
    WeightedPackedGradient(G, base, dx, dy, dz, w, stride, this->PackedFloatFactor, g);
  }
  inline void WeightedGradientIn(FormTag<GradientStoreForm::PackedDoubleDecode>, const float* G,
    std::int64_t base, std::int64_t dx, std::int64_t dy, std::int64_t dz, const float* w,
    int stride, float g[3]) const
  {
    WeightedPackedGradient(G, base, dx, dy, dz, w, stride, this->PackedFactor, g);
  }

  // Packed gradients (one word per voxel, PackedGradients): each corner decoded as
  // UnpackGradient does, in vector registers (its fields sign-extended by two shifts, times the
  // factors `factor`, rounded to float), then weighted and summed as the float store's are.
  template <typename F>
  static inline void WeightedPackedGradient(const float* G, std::int64_t base, std::int64_t dx,
    std::int64_t dy, std::int64_t dz, const float* w, int stride, const F factor[4], float g[3])
  {
    using Word4 = std::uint32_t __attribute__((vector_size(16)));
    using Int4 = std::int32_t __attribute__((vector_size(16)));
    using Float4 = float __attribute__((vector_size(16)));
    using Lanes = typename PackedFactorLanes<F>::Type;
    const std::int64_t o[8] = { base, base + dx, base + dy, base + dx + dy, base + dz,
      base + dx + dz, base + dy + dz, base + dx + dy + dz };
    using Layout = PackedWord<T>;
    // Lane 3 (never used) decodes x again, times 0.
    const Word4 up = { Layout::Up[0], Layout::Up[1], Layout::Up[2], Layout::Up[3] };
    Lanes f;
    std::memcpy(&f, factor, sizeof(f));
    Float4 sum = { 0, 0, 0, 0 };
    for (int k = 0; k < 8; ++k)
    {
      std::uint32_t word;
      std::memcpy(&word, G + o[k], sizeof(word));
      Int4 d = reinterpret_cast<Int4>(Word4{ word, word, word, word } << up) >> Layout::Down;
      if (!ExactPackedGradients<T>::value)
      {
        // The field times 2^e, in the integers (at most 9 + 10 bits: exact; shifted unsigned,
        // which is defined for negative fields), then converted and times the factor as the
        // exact layout's: one rounding, as GradientComponent(q 2^e, factor) has.
        d = reinterpret_cast<Int4>(reinterpret_cast<Word4>(d) << Layout::Exponent(word));
      }
      const Float4 gk = __builtin_convertvector(__builtin_convertvector(d, Lanes) * f, Float4);
      sum += w[k * stride] * gk;
    }
    g[0] = sum[0];
    g[1] = sum[1];
    g[2] = sum[2];
  }

  // Gradient() without stored gradients: the corners' gradients by the stored rule, weighted
  // and summed in the stored path's order, so both give the same bits.
  inline void GradientAtSample(const Cell& c, float g[3]) const
  {
    const double perUnit = 1.0 / this->V.GradientUnit; // a power of two: exact
    const int* b = c.Corner;
    if (!this->V.Linear)
    {
      VoxelGradient(this->V, b[0] + (c.F[0] >= 0.5f ? this->G.Step[0] : 0),
        b[1] + (c.F[1] >= 0.5f ? this->G.Step[1] : 0),
        b[2] + (c.F[2] >= 0.5f ? this->G.Step[2] : 0), perUnit, g);
      return;
    }
    const float w[8] = { (1 - c.F[0]) * (1 - c.F[1]) * (1 - c.F[2]),
      c.F[0] * (1 - c.F[1]) * (1 - c.F[2]), (1 - c.F[0]) * c.F[1] * (1 - c.F[2]),
      c.F[0] * c.F[1] * (1 - c.F[2]), (1 - c.F[0]) * (1 - c.F[1]) * c.F[2],
      c.F[0] * (1 - c.F[1]) * c.F[2], (1 - c.F[0]) * c.F[1] * c.F[2], c.F[0] * c.F[1] * c.F[2] };
    float gk[8][3];
    // Away from the border (every corner has both neighbours along every axis of more than
    // one sample) the rule is two loads and one difference per axis: VoxelGradient written out
    // for that case, with the same operations.
    bool interior = true;
    for (int a = 0; a < 3; ++a)
    {
      interior =
        interior && (this->V.Dims[a] == 1 || (b[a] >= 1 && b[a] + 2 <= this->V.Dims[a] - 1));
    }
    if (interior)
    {
      const std::int64_t s[3] = { this->G.Dx, this->G.Dy, this->G.Dz };
      for (int k = 0; k < 8; ++k)
      {
        const T* d = this->V.Data + c.Base + ((k & 1) ? s[0] : 0) + (((k >> 1) & 1) ? s[1] : 0) +
          (((k >> 2) & 1) ? s[2] : 0);
        for (int a = 0; a < 3; ++a)
        {
          // A flat axis: the neighbours are the voxel itself (offset 0), factor 0, component 0.
          gk[k][a] = GradientComponent(Difference(d[s[a]], d[-s[a]]), this->InteriorFactor[a]);
        }
      }
    }
    else
    {
      for (int k = 0; k < 8; ++k)
      {
        VoxelGradient(this->V, b[0] + (k & 1) * this->G.Step[0],
          b[1] + ((k >> 1) & 1) * this->G.Step[1], b[2] + ((k >> 2) & 1) * this->G.Step[2], perUnit,
          gk[k]);
      }
    }
    g[0] = g[1] = g[2] = 0;
    for (int k = 0; k < 8; ++k)
    {
      g[0] += w[k] * gk[k][0];
      g[1] += w[k] * gk[k][1];
      g[2] += w[k] * gk[k][2];
    }
  }

  inline ValueType Load(T v) const { return LoadSample<T, Offset>(v, this->OffsetBits); }

  const VolumeSamples<T>& V;
  SampleGrid G;
  std::uint64_t OffsetBits;
  double InteriorFactor[3]; // GradientFactor over two spacings (0 along a flat axis)
  // InteriorFactor, 0 where it is not finite, as WeightedPackedGradient's four lanes (the
  // fourth 0), and rounded to float (for PackedFloatDecode).
  double PackedFactor[4];
  float PackedFloatFactor[4];
  GradientStoreForm StoreForm = GradientStoreForm::Floats;
};

// The shading model of ShadingParameters in float, with what is constant along a ray (the
// half vector) set once per ray and the specular power looked up in a table (std::pow per
// sample costs more than the rest of the shading).
struct Shader
{
  float L[3], Ambient, Diffuse, Specular, LightColor[3];
  /// Gradients no longer than this (in the stored gradient's units) have no normal; set it
  /// from MinimumNormalGradient (over VolumeSamples::GradientUnit).
  float MinLength = 1e-12f;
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
        this->Power[i] =
          static_cast<float>(std::pow(static_cast<double>(i) / this->PowerLast, s.SpecularPower));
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

  /// Shade()'s two factors for the gradient g of length `len`: a colour c becomes
  /// clamp(c * diffuse + specular * LightColor) (Apply()). A gradient no longer than MinLength
  /// (or NaN) has no normal and gets the ambient and diffuse terms only.
  inline void Factors(
    const float g[3], float len, const float H[3], float& diffuse, float& specular) const
  {
    if (!(len > this->MinLength))
    {
      diffuse = this->Ambient + this->Diffuse;
      specular = 0.0f;
      return;
    }
    const float inv = 1.0f / len;
    const float nl = std::fabs(g[0] * this->L[0] + g[1] * this->L[1] + g[2] * this->L[2]) * inv;
    const float nh = std::min(1.0f, std::fabs(g[0] * H[0] + g[1] * H[1] + g[2] * H[2]) * inv);
    const float u = nh * this->PowerLast;
    const int i = std::min(static_cast<int>(u), this->PowerLast - 1);
    const float f = u - static_cast<float>(i);
    const float power = this->Power[i] + f * (this->Power[i + 1] - this->Power[i]);
    diffuse = this->Ambient + this->Diffuse * nl;
    specular = this->Specular * power;
  }

  /// The lengths std::sqrt(g.g) of the eight gradients (gx[k], gy[k], gz[k]), in vector
  /// registers: the same sums in the same order and a correctly rounded square root, so the
  /// same bits as one at a time.
  static inline void Lengths8(const float* gx, const float* gy, const float* gz, float* len)
  {
#if defined(__SSE__)
    using Float4 = float __attribute__((vector_size(16)));
    for (int h = 0; h < 8; h += 4)
    {
      Float4 x, y, z;
      std::memcpy(&x, gx + h, sizeof(x));
      std::memcpy(&y, gy + h, sizeof(y));
      std::memcpy(&z, gz + h, sizeof(z));
      const Float4 l = __builtin_ia32_sqrtps(x * x + y * y + z * z);
      std::memcpy(len + h, &l, sizeof(l));
    }
#else
    for (int k = 0; k < 8; ++k)
    {
      len[k] = std::sqrt(gx[k] * gx[k] + gy[k] * gy[k] + gz[k] * gz[k]);
    }
#endif
  }

  /// Factors() for the eight gradients (gx[k], gy[k], gz[k]) of lengths len[k], in vector
  /// registers: lane k takes Factors()'s operations in the same order, so the same bits (the
  /// light colour is finite: a specular factor of 0 adds nothing).
  inline void Factors8(const float* gx, const float* gy, const float* gz, const float* len,
    const float H[3], float* diffuse, float* specular) const
  {
    using Float8 = float __attribute__((vector_size(32)));
    using Int8 = int __attribute__((vector_size(32)));
    Float8 x, y, z, m;
    std::memcpy(&x, gx, sizeof(x));
    std::memcpy(&y, gy, sizeof(y));
    std::memcpy(&z, gz, sizeof(z));
    std::memcpy(&m, len, sizeof(m));
    const Float8 zero = {}, one = zero + 1.0f;
    const auto normal = m > this->MinLength; // false for NaN
    const Float8 inv = one / m;
    const Float8 dl = x * this->L[0] + y * this->L[1] + z * this->L[2];
    const Float8 dh = x * H[0] + y * H[1] + z * H[2];
    const Int8 magnitudeBits = Int8{} + 0x7fffffff; // std::fabs: the sign bit cleared
    const Float8 nl = (Float8)((Int8)dl & magnitudeBits) * inv;
    const Float8 ah = (Float8)((Int8)dh & magnitudeBits) * inv;
    // std::min(1.0f, ah): ah where ah < 1, else 1 (NaN included); lanes without a normal
    // look up entry 0, so that no lane converts a NaN.
    const Float8 nh = normal ? (ah < one ? ah : one) : zero;
    const Float8 u = nh * static_cast<float>(this->PowerLast);
    const Int8 top = Int8{} + (this->PowerLast - 1);
    Int8 i = __builtin_convertvector(u, Int8);
    i = i < top ? i : top;
    const Float8 f = u - __builtin_convertvector(i, Float8);
    Float8 p0, p1;
    for (int k = 0; k < 8; ++k)
    {
      p0[k] = this->Power[i[k]];
      p1[k] = this->Power[i[k] + 1];
    }
    const Float8 power = p0 + f * (p1 - p0);
    const Float8 d =
      normal ? this->Ambient + this->Diffuse * nl : zero + (this->Ambient + this->Diffuse);
    const Float8 sp = normal ? this->Specular * power : zero;
    std::memcpy(diffuse, &d, sizeof(d));
    std::memcpy(specular, &sp, sizeof(sp));
  }

  using Float4 = float __attribute__((vector_size(16)));

  /// The light colour as four lanes (r, g, b, 0), for Apply().
  Float4 LightColor4() const
  {
    return Float4{ this->LightColor[0], this->LightColor[1], this->LightColor[2], 0.0f };
  }

  /// The shaded colour for the factors of Factors(), of c = (r, g, b, 1) (the fast
  /// integrator's four-lane colours): c * diffuse + specular * light (LightColor4()), clamped
  /// to [0, 1] (NaN to 0) before it is premultiplied, so that colour never exceeds alpha; lane
  /// 3 stays 1. The light is an argument so that a caller's loop keeps it in a register.
  static inline Float4 Apply(Float4 c, float diffuse, float specular, Float4 light)
  {
    const Float4 zero = {}, one = zero + 1.0f;
    Float4 shaded = c * diffuse + specular * light;
    shaded = zero < shaded ? shaded : zero; // std::max(0.0f, x)
    shaded = shaded < one ? shaded : one;   // std::min(1.0f, x)
    shaded[3] = 1.0f;
    return shaded;
  }

  /// Apply() to c = (r, g, b).
  inline void Apply(float c[3], float diffuse, float specular) const
  {
    const Float4 shaded =
      Apply(Float4{ c[0], c[1], c[2], 1.0f }, diffuse, specular, this->LightColor4());
    c[0] = shaded[0];
    c[1] = shaded[1];
    c[2] = shaded[2];
  }

  inline void Shade(const float g[3], const float H[3], float c[3]) const
  {
    float diffuse, specular;
    this->Factors(g, std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]), H, diffuse, specular);
    this->Apply(c, diffuse, specular);
  }
};
} // namespace vtkparc

#endif
