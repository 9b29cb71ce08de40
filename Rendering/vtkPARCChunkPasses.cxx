// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
#include "vtkPARCChunkPasses.h"

#include <cstring>

#if VTKPARC_HAVE_HIGHWAY
// Highway compiles the pass below once per target (foreach_target.h includes this file again
// per target); only the AVX2 copy is called, from the fast integrator's AVX2 copy of a chunk.
// AVX-512 and SSE4 are not built: the integrator's dispatch has two copies, baseline and AVX2,
// and the tests compare those two.
#define HWY_DISABLED_TARGETS (HWY_AVX3 | HWY_AVX3_DL | HWY_SSE4 | HWY_SSSE3)
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "vtkPARCChunkPasses.cxx"
#include <hwy/foreach_target.h> // IWYU pragma: keep
#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace vtkparc
{
namespace HWY_NAMESPACE
{
namespace hn = hwy::HWY_NAMESPACE;

#if HWY_TARGET == HWY_AVX2
// LoadEachLane's 8 lanes, element(at[k]) set one by one in registers: 8 scalar stores read back
// as one vector would not be forwarded from the store buffer.
template <class Element>
__m256 SetLanes(float, const std::int32_t* at, Element element)
{
  return _mm256_setr_ps(element(at[0]), element(at[1]), element(at[2]), element(at[3]),
    element(at[4]), element(at[5]), element(at[6]), element(at[7]));
}
template <class Element>
__m256i SetLanes(std::int32_t, const std::int32_t* at, Element element)
{
  return _mm256_setr_epi32(element(at[0]), element(at[1]), element(at[2]), element(at[3]),
    element(at[4]), element(at[5]), element(at[6]), element(at[7]));
}
#endif

// A gather by one load per lane: element(index[k]) into lane k. The hardware gathers are the
// slower way on many CPUs in use: with the Gather Data Sampling mitigation (Intel's microcode
// since 2023) an 8-lane vgatherdps took 14 ns on the 2.0 GHz Xeon this was measured on, 8 loads
// 7.5 ns (the same results).
template <class D, class VI, class Element>
hn::Vec<D> LoadEachLane(D d, VI index, Element element)
{
  const hn::RebindToSigned<D> di;
  HWY_ALIGN std::int32_t at[hn::MaxLanes(di)];
  hn::Store(index, di, at);
#if HWY_TARGET == HWY_AVX2
  (void)d;
  return hn::Vec<D>{ SetLanes(hn::TFromD<D>(), at, element) };
#else
  HWY_ALIGN hn::TFromD<D> lanes[hn::MaxLanes(d)];
  for (std::size_t k = 0; k < hn::Lanes(d); ++k)
  {
    lanes[k] = element(at[k]);
  }
  return hn::Load(d, lanes);
#endif
}

// Element index[k] of `array` into lane k.
template <class D, class VI>
hn::Vec<D> LoadLanes(D d, const hn::TFromD<D>* array, VI index)
{
  return LoadEachLane(d, index, [array](std::int32_t i) { return array[i]; });
}

// The 32 bits at byte offset[k] of `bytes` into lane k.
template <class DI, class VI>
VI LoadLanesAtBytes(DI di, const std::uint8_t* bytes, VI offset)
{
  return LoadEachLane(di, offset,
    [bytes](std::int32_t i)
    {
      std::int32_t w;
      std::memcpy(&w, bytes + i, sizeof(w));
      return w;
    });
}

// Samples of 8-bit data in blocks of lanes: each cell's four x pairs gathered as the 32 bits
// that end with the pair (the bytes at corner - 2 .. corner + 1; reading from the pair on would
// pass the end of the array at its last cell), so a block with a corner below voxel 2 ends the
// pass. Then the scalar passes' arithmetic, operation for operation.
int ClassifyPaired8(const std::uint8_t* data, int dy, int dz, const int* base, const float* fx,
  const float* fy, const float* fz, int n, const PairedLookup& lookup, int* entry, float* fraction,
  float* opacity)
{
  const hn::ScalableTag<float> df;
  const hn::RebindToSigned<decltype(df)> di;
  const hn::RebindToUnsigned<decltype(df)> du;
  using VF = hn::Vec<decltype(df)>;
  using VI = hn::Vec<decltype(di)>;
  const int lanes = static_cast<int>(hn::Lanes(df));
  const auto byte = hn::Set(du, 0xff);
  const auto low = [&](VI p)
  {
    return hn::ConvertTo(
      df, hn::BitCast(di, hn::And(hn::ShiftRight<16>(hn::BitCast(du, p)), byte)));
  };
  const auto high = [&](VI p)
  { return hn::ConvertTo(df, hn::BitCast(di, hn::ShiftRight<24>(hn::BitCast(du, p)))); };
  const auto lerp = [](VF v0, VF v1, VF f) { return hn::Add(v0, hn::Mul(f, hn::Sub(v1, v0))); };
  const auto scale = hn::Set(df, lookup.Scale);
  const auto shift = hn::Set(df, lookup.Shift);
  const auto zero = hn::Zero(df);
  const auto sizeLast = hn::Set(df, lookup.SizeLast);
  const auto entryLast = hn::Set(di, static_cast<std::int32_t>(lookup.SizeLast) - 1);
  const auto lead = hn::Set(di, 2);
  const auto toY = hn::Set(di, dy);
  const auto toZ = hn::Set(di, dz);
  int j = 0;
  for (; j + lanes <= n; j += lanes)
  {
    const auto b = hn::LoadU(di, base + j);
    if (!hn::AllFalse(di, hn::Lt(b, lead)))
    {
      break;
    }
    const auto at = hn::Sub(b, lead);
    const auto p0 = LoadLanesAtBytes(di, data, at);
    const auto p1 = LoadLanesAtBytes(di, data, hn::Add(at, toY));
    const auto p2 = LoadLanesAtBytes(di, data, hn::Add(at, toZ));
    const auto p3 = LoadLanesAtBytes(di, data, hn::Add(hn::Add(at, toY), toZ));
    // Trilinear: x first, then y, then z.
    const auto x = hn::LoadU(df, fx + j);
    const auto x00 = lerp(low(p0), high(p0), x), x10 = lerp(low(p1), high(p1), x);
    const auto x01 = lerp(low(p2), high(p2), x), x11 = lerp(low(p3), high(p3), x);
    const auto y = hn::LoadU(df, fy + j);
    const auto value = lerp(lerp(x00, x10, y), lerp(x01, x11, y), hn::LoadU(df, fz + j));
    // The table coordinate, clamped as std::max(u, 0.0f) then std::min(u, last) clamp it.
    auto u = hn::Add(hn::Mul(value, scale), shift);
    u = hn::IfThenElse(hn::Lt(u, zero), zero, u);
    u = hn::IfThenElse(hn::Lt(sizeLast, u), sizeLast, u);
    const auto e = hn::Min(hn::ConvertTo(di, u), entryLast);
    const auto f = hn::Sub(u, hn::ConvertTo(df, e));
    hn::StoreU(e, di, entry + j);
    hn::StoreU(f, df, fraction + j);
    hn::StoreU(lerp(LoadLanes(df, lookup.Opacity, e), LoadLanes(df, lookup.Opacity + 1, e), f), df,
      opacity + j);
  }
  return j;
}

// For each 8-bit mask of kept lanes, the kept lanes' numbers in order, 4 bits each from the
// low end: the permutation that packs them to the front. A static table, built once (Highway's
// own CompressStore copies its table onto the stack at each call under GCC 12: 1 KiB per store).
struct PackOrder
{
  std::uint32_t Lanes[256];
  constexpr PackOrder()
    : Lanes()
  {
    for (int m = 0; m < 256; ++m)
    {
      std::uint32_t order = 0;
      int k = 0;
      for (int lane = 0; lane < 8; ++lane)
      {
        if (m & (1 << lane))
        {
          order |= static_cast<std::uint32_t>(lane) << (4 * k++);
        }
      }
      Lanes[m] = order;
    }
  }
};

// The positions whose cell is set in the cell mask, packed to the front in blocks of 8: each
// position's bit read from the mask as 32-bit words (the 64-bit word's low half first, as the
// mask is laid out on a little-endian CPU), then the kept lanes' index, fractions and corner
// offset permuted to the front and stored whole (a block's 8 lanes, the kept ones first).
int KeepSetCells8(const std::uint64_t* maskWords, const int* word, const int* xi, const float* x,
  const float* y, const float* z, const int* base, int n, int* kept, float* fx, float* fy,
  float* fz, int* keptBase, int* keptCount)
{
  const hn::ScalableTag<float> df;
  const hn::RebindToSigned<decltype(df)> di;
  if (hn::Lanes(df) != 8)
  {
    *keptCount = 0;
    return 0;
  }
  static constexpr PackOrder order{};
  const std::int32_t* halves = reinterpret_cast<const std::int32_t*>(maskWords);
  const auto one = hn::Set(di, 1);
  const auto low5 = hn::Set(di, 31);
  const auto lane = hn::Iota(di, 0);
  const auto nibble = hn::ShiftLeft<2>(lane); // 0, 4, ..., 28
  const auto seven = hn::Set(di, 7);
  int count = 0;
  int i = 0;
  for (; i + 8 <= n; i += 8)
  {
    const auto cx = hn::LoadU(di, xi + i);
    const auto half =
      hn::Add(hn::ShiftLeft<1>(hn::LoadU(di, word + i)), hn::And(hn::ShiftRight<5>(cx), one));
    const auto bits = LoadLanes(di, halves, half);
    const auto keep = hn::Ne(hn::And(hn::Shr(bits, hn::And(cx, low5)), one), hn::Zero(di));
    std::uint8_t m = 0;
    hn::StoreMaskBits(di, keep, &m);
    const auto lanes =
      hn::And(hn::Shr(hn::Set(di, static_cast<std::int32_t>(order.Lanes[m])), nibble), seven);
    const auto toFront = hn::IndicesFromVec(di, lanes);
    const auto toFrontF = hn::IndicesFromVec(df, lanes);
    hn::StoreU(hn::TableLookupLanes(hn::Add(lane, hn::Set(di, i)), toFront), di, kept + count);
    hn::StoreU(hn::TableLookupLanes(hn::LoadU(df, x + i), toFrontF), df, fx + count);
    hn::StoreU(hn::TableLookupLanes(hn::LoadU(df, y + i), toFrontF), df, fy + count);
    hn::StoreU(hn::TableLookupLanes(hn::LoadU(df, z + i), toFrontF), df, fz + count);
    hn::StoreU(hn::TableLookupLanes(hn::LoadU(di, base + i), toFront), di, keptBase + count);
    count += __builtin_popcount(m);
  }
  *keptCount = count;
  return i;
}
} // namespace HWY_NAMESPACE
} // namespace vtkparc
HWY_AFTER_NAMESPACE();
#endif // VTKPARC_HAVE_HIGHWAY

#if !VTKPARC_HAVE_HIGHWAY || HWY_ONCE
namespace vtkparc
{
#if VTKPARC_HAVE_HIGHWAY && (HWY_TARGETS & HWY_AVX2)
#define VTKPARC_CHUNK_PASSES_AVX2 1
#else
#define VTKPARC_CHUNK_PASSES_AVX2 0
#endif

bool HaveChunkPassesAVX2()
{
  return VTKPARC_CHUNK_PASSES_AVX2;
}

int ClassifyPairedAVX2(const std::uint8_t* data, int dy, int dz, const int* base, const float* fx,
  const float* fy, const float* fz, int n, const PairedLookup& lookup, int* entry, float* fraction,
  float* opacity)
{
#if VTKPARC_CHUNK_PASSES_AVX2
  return N_AVX2::ClassifyPaired8(
    data, dy, dz, base, fx, fy, fz, n, lookup, entry, fraction, opacity);
#else
  (void)data, (void)dy, (void)dz, (void)base, (void)fx, (void)fy, (void)fz, (void)n;
  (void)lookup, (void)entry, (void)fraction, (void)opacity;
  return 0;
#endif
}

int KeepSetCellsAVX2(const std::uint64_t* maskWords, const int* word, const int* xi, const float* x,
  const float* y, const float* z, const int* base, int n, int* kept, float* fx, float* fy,
  float* fz, int* keptBase, int* keptCount)
{
#if VTKPARC_CHUNK_PASSES_AVX2 && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
  return N_AVX2::KeepSetCells8(
    maskWords, word, xi, x, y, z, base, n, kept, fx, fy, fz, keptBase, keptCount);
#else
  (void)maskWords, (void)word, (void)xi, (void)x, (void)y, (void)z, (void)base, (void)n;
  (void)kept, (void)fx, (void)fy, (void)fz, (void)keptBase;
  *keptCount = 0;
  return 0;
#endif
}

} // namespace vtkparc
#endif
