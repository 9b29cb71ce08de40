// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
#include "vtkPARCChunkPasses.h"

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
  const std::int32_t* words = reinterpret_cast<const std::int32_t*>(data);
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
    const auto p0 = hn::GatherOffset(di, words, at);
    const auto p1 = hn::GatherOffset(di, words, hn::Add(at, toY));
    const auto p2 = hn::GatherOffset(di, words, hn::Add(at, toZ));
    const auto p3 = hn::GatherOffset(di, words, hn::Add(hn::Add(at, toY), toZ));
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
    hn::StoreU(
      lerp(hn::GatherIndex(df, lookup.Opacity, e), hn::GatherIndex(df, lookup.Opacity + 1, e), f),
      df, opacity + j);
  }
  return j;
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

} // namespace vtkparc
#endif
