// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
#include "vtkPARCCellMask.h"

#include "vtkPARCScalarTypes.h"
#include "vtkPARCScanConversion.h"
#include "vtkSMPTools.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

namespace vtkparc
{
//------------------------------------------------------------------------------
std::int64_t CellMask::CountSet() const
{
  std::int64_t n = 0;
  for (const std::uint64_t w : this->Words)
  {
    std::uint64_t b = w;
    for (; b; b &= b - 1)
    {
      ++n;
    }
  }
  return n;
}

namespace
{
template <typename T, bool Offset>
std::int64_t Build(const VolumeSamples<T>& volume, const ClassificationTables& tables,
  const Occupancy& cubes, CellMask& mask, const SampleOffset& offset)
{
  using V = typename SampleValue<T>::Type;
  const std::array<int, 3>& dims = volume.Dims;
  // The samplers' addressing: the last cell's low corner per axis (a flat axis has its one
  // "cell" at 0), corner offsets of 0 along a flat axis.
  const SampleGrid grid(dims);
  const int* last = grid.Last;
  mask.Dims = dims;
  mask.WordsPerRow = (last[0] + 1 + 63) / 64;
  mask.Words.assign(
    static_cast<std::size_t>(dims[1]) * dims[2] * static_cast<std::size_t>(mask.WordsPerRow), 0);

  // Table entries with opacity > 0 before entry j: an interval of entries is visible when
  // the count grows over it.
  const int size = tables.Size;
  std::vector<int> before(static_cast<std::size_t>(size) + 1, 0);
  for (int j = 0; j < size; ++j)
  {
    before[j + 1] = before[j] + (tables.Opacity[j] > 0 ? 1 : 0);
  }
  if (before[size] == 0)
  {
    return 0; // nothing is visible anywhere
  }
  const TableCoordinate<T> coordinate(tables, offset.Value);
  // Interpolation in the sampler's arithmetic stays inside the hull of the corners when every
  // difference is exact: integer samples below 2^24 (in float). Otherwise (float and double
  // data, wide integers) each of the seven lerps may round past the hull by about an ulp:
  // the hull is widened by eight ulps of the largest corner and one table entry.
  constexpr bool integral = std::is_integral<T>::value;
  const double exactLimit = std::is_same<V, float>::value ? 16777216.0 : 9007199254740992.0;
  const double ulps = 8.0 * std::numeric_limits<V>::epsilon() * std::fabs(coordinate.Scale);

  // The cells to examine: those of the non-empty cubes and one more on every side (a sample
  // within rounding of a cube face may locate into the neighbouring cell). Per row of cubes
  // (j, k), a bit per cell x of the cells its non-empty cubes' boxes cover; a row of cells
  // (y, z) ORs the cube rows whose boxes hold it, so every cell is examined once, however
  // many boxes overlap it.
  const CubeLattice& L = cubes.Lattice;
  const int words = mask.WordsPerRow;
  std::vector<std::uint64_t> cubeRowCells(
    static_cast<std::size_t>(L.CubeDims[1]) * L.CubeDims[2] * words, 0);
  for (int kc = 0; kc < L.CubeDims[2]; ++kc)
  {
    for (int jc = 0; jc < L.CubeDims[1]; ++jc)
    {
      std::uint64_t* bitsOfRow =
        &cubeRowCells[(jc + static_cast<std::size_t>(L.CubeDims[1]) * kc) * words];
      for (int ic = 0; ic < L.CubeDims[0]; ++ic)
      {
        if (!cubes.NonEmpty[L.CubeIndex(ic, jc, kc)])
        {
          continue;
        }
        const int x0 = std::max(L.FirstSample(0, ic) + cubes.Origin[0] - 1, 0);
        const int x1 = std::min(L.LastSample(0, ic) + cubes.Origin[0], last[0]);
        for (int x = x0; x <= x1; ++x)
        {
          bitsOfRow[x >> 6] |= std::uint64_t(1) << (x & 63);
        }
      }
    }
  }
  // Per cell coordinate along y and z, the cubes whose boxes hold it: [first, last].
  auto cubesHolding = [&](int axis)
  {
    std::vector<std::array<int, 2>> holding(
      static_cast<std::size_t>(last[axis]) + 1, { { L.CubeDims[axis], -1 } });
    for (int c = 0; c < L.CubeDims[axis]; ++c)
    {
      const int lo = std::max(L.FirstSample(axis, c) + cubes.Origin[axis] - 1, 0);
      const int hi = std::min(L.LastSample(axis, c) + cubes.Origin[axis], last[axis]);
      for (int x = lo; x <= hi; ++x)
      {
        holding[x][0] = std::min(holding[x][0], c);
        holding[x][1] = std::max(holding[x][1], c);
      }
    }
    return holding;
  };
  const std::vector<std::array<int, 2>> holdingY = cubesHolding(1), holdingZ = cubesHolding(2);

  // 8- and 16-bit samples: whether a cell is visible depends only on its lowest and highest
  // raw value (the conversion to the sampler's values is increasing), so the test below is
  // tabulated per raw value: visible when VisibleAbove[highest] > VisibleBelow[lowest]. The
  // same numbers as the test, which for these types never widens (every value is exact).
  constexpr bool tabulated = integral && sizeof(T) <= 2;
  const std::int64_t rawMin =
    tabulated ? static_cast<std::int64_t>(std::numeric_limits<T>::min()) : 0;
  std::vector<int> visibleBelow, visibleAbove;
  if (tabulated)
  {
    const std::size_t count = static_cast<std::size_t>(
      static_cast<std::int64_t>(std::numeric_limits<T>::max()) - rawMin + 1);
    visibleBelow.resize(count);
    visibleAbove.resize(count);
    for (std::size_t r = 0; r < count; ++r)
    {
      const T raw = static_cast<T>(static_cast<std::int64_t>(r) + rawMin);
      const double u = static_cast<double>(coordinate(LoadSample<T, Offset>(raw, offset.Bits)));
      if (u == u)
      {
        const double clamped = std::min(std::max(u, 0.0), size - 1.0);
        visibleBelow[r] = before[static_cast<int>(std::floor(clamped))];
        visibleAbove[r] = before[static_cast<int>(std::ceil(clamped)) + 1];
      }
      else // NaN coordinates: kept
      {
        visibleBelow[r] = std::numeric_limits<int>::min();
        visibleAbove[r] = std::numeric_limits<int>::max();
      }
    }
  }

  const std::int64_t sy = grid.Sy, sz = grid.Sz, dx = grid.Dx, dy = grid.Dy, dz = grid.Dz;
  const std::uint64_t bits = offset.Bits;
  std::vector<std::int64_t> setPerPlane(static_cast<std::size_t>(last[2]) + 1, 0);
  // Each plane z of cell corners is one thread's: its rows, and so its words, are its own.
  vtkSMPTools::For(0, last[2] + 1, 1,
    [&](vtkIdType z0, vtkIdType z1)
    {
      std::vector<V> lowest(last[0] + 2), highest(last[0] + 2); // per column: its 4 corners
      std::vector<T> rawLowest(tabulated ? last[0] + 2 : 0), rawHighest(rawLowest.size());
      std::vector<std::uint64_t> need(words);
      for (vtkIdType z = z0; z < z1; ++z)
      {
        std::int64_t set = 0;
        const std::array<int, 2>& kz = holdingZ[z];
        for (int y = 0; y <= last[1]; ++y)
        {
          const std::array<int, 2>& jy = holdingY[y];
          std::fill(need.begin(), need.end(), 0);
          bool any = false;
          for (int kc = kz[0]; kc <= kz[1]; ++kc)
          {
            for (int jc = jy[0]; jc <= jy[1]; ++jc)
            {
              const std::uint64_t* bitsOfRow =
                &cubeRowCells[(jc + static_cast<std::size_t>(L.CubeDims[1]) * kc) * words];
              for (int w = 0; w < words; ++w)
              {
                need[w] |= bitsOfRow[w];
                any = any || bitsOfRow[w];
              }
            }
          }
          if (!any)
          {
            continue;
          }
          const T* r = volume.Data + y * sy + z * sz;
          std::uint64_t* row =
            &mask.Words[(y + static_cast<std::size_t>(dims[1]) * z) * mask.WordsPerRow];
          // Each run of needed cells [xa, xb]: its columns xa .. xb + 1, then its cells.
          for (int xa = 0; xa <= last[0];)
          {
            if (!((need[xa >> 6] >> (xa & 63)) & 1))
            {
              ++xa;
              continue;
            }
            int xb = xa;
            while (xb + 1 <= last[0] && ((need[(xb + 1) >> 6] >> ((xb + 1) & 63)) & 1))
            {
              ++xb;
            }
            for (int c = xa; c <= xb + 1; ++c)
            {
              const std::int64_t x = std::min<std::int64_t>(c, dims[0] - 1);
              if (tabulated)
              {
                const T v[4] = { r[x], r[x + dy], r[x + dz], r[x + dy + dz] };
                rawLowest[c] = std::min(std::min(v[0], v[1]), std::min(v[2], v[3]));
                rawHighest[c] = std::max(std::max(v[0], v[1]), std::max(v[2], v[3]));
                continue;
              }
              const V v[4] = { LoadSample<T, Offset>(r[x], bits),
                LoadSample<T, Offset>(r[x + dy], bits), LoadSample<T, Offset>(r[x + dz], bits),
                LoadSample<T, Offset>(r[x + dy + dz], bits) };
              // NaN corners are left out (comparisons with NaN are false): conservative, as
              // a NaN corner makes a trilinear sample NaN and so transparent anyway.
              V mn = std::numeric_limits<V>::infinity(), mx = -mn;
              for (const V w : v)
              {
                mn = w < mn ? w : mn;
                mx = w > mx ? w : mx;
              }
              lowest[c] = mn;
              highest[c] = mx;
            }
            for (int x = xa; x <= xb; ++x)
            {
              bool visible = true;
              if (tabulated)
              {
                const T mn = std::min(rawLowest[x], rawLowest[x + dx]);
                const T mx = std::max(rawHighest[x], rawHighest[x + dx]);
                visible = visibleAbove[static_cast<std::size_t>(mx - rawMin)] >
                  visibleBelow[static_cast<std::size_t>(mn - rawMin)];
              }
              else
              {
                const V mn = std::min(lowest[x], lowest[x + dx]);
                const V mx = std::max(highest[x], highest[x + dx]);
                if (!(mn <= mx))
                {
                  continue; // every corner NaN
                }
                const double extent =
                  std::max(std::fabs(static_cast<double>(mn)), std::fabs(static_cast<double>(mx)));
                const double widen = integral && extent < exactLimit ? 0.0 : 1.0 + ulps * extent;
                const double u0 = static_cast<double>(coordinate(mn)) - widen;
                const double u1 = static_cast<double>(coordinate(mx)) + widen;
                if (u0 == u0 && u1 == u1) // NaN coordinates: kept
                {
                  const int e0 =
                    static_cast<int>(std::floor(std::min(std::max(u0, 0.0), size - 1.0)));
                  const int e1 =
                    static_cast<int>(std::ceil(std::min(std::max(u1, 0.0), size - 1.0)));
                  visible = before[e1 + 1] > before[e0];
                }
              }
              if (visible)
              {
                row[x >> 6] |= std::uint64_t(1) << (x & 63);
                ++set;
              }
            }
            xa = xb + 1;
          }
        }
        setPerPlane[z] = set;
      }
    });
  std::int64_t total = 0;
  for (const std::int64_t n : setPerPlane)
  {
    total += n;
  }
  return total;
}
} // anonymous namespace

namespace
{
// Whether the bits x0..x1 (inclusive) of a row are all set.
bool AllSet(const std::uint64_t* row, int x0, int x1)
{
  for (int x = x0; x <= x1;)
  {
    const int last = std::min(x1, x | 63); // the last bit in x's word
    const int length = last - x + 1;
    const std::uint64_t bits = (length == 64 ? ~std::uint64_t(0) : (std::uint64_t(1) << length) - 1)
      << (x & 63);
    if ((row[x >> 6] & bits) != bits)
    {
      return false;
    }
    x = last + 1;
  }
  return true;
}

// CellMask::FullCubes: cube (i, j, k) holds the cells with low corners i c + Origin ..
// (i + 1) c - 1 + Origin in the caster's index space, clipped to the cells samples fall in
// (0 .. max(dims - 2, 0), the samplers' clamp); a cube with none of them is not full.
void FindFullCubes(const Occupancy& cubes, CellMask& mask)
{
  const CubeLattice& L = cubes.Lattice;
  mask.FullCubes.assign(static_cast<std::size_t>(L.GetNumberOfCubes()), 0);
  int last[3];
  for (int a = 0; a < 3; ++a)
  {
    last[a] = std::max(mask.Dims[a] - 2, 0);
  }
  vtkSMPTools::For(0, L.CubeDims[2],
    [&](vtkIdType k0, vtkIdType k1)
    {
      for (int k = static_cast<int>(k0); k < k1; ++k)
      {
        for (int j = 0; j < L.CubeDims[1]; ++j)
        {
          for (int i = 0; i < L.CubeDims[0]; ++i)
          {
            const std::int64_t cube = L.CubeIndex(i, j, k);
            if (!cubes.NonEmpty[cube])
            {
              continue;
            }
            const int c[3] = { i, j, k };
            int lo[3], hi[3];
            bool some = true;
            for (int a = 0; a < 3; ++a)
            {
              lo[a] = std::max(c[a] * L.CubeSize[a] + cubes.Origin[a], 0);
              hi[a] = std::min((c[a] + 1) * L.CubeSize[a] - 1 + cubes.Origin[a], last[a]);
              some = some && lo[a] <= hi[a];
            }
            bool full = some;
            for (int z = lo[2]; full && z <= hi[2]; ++z)
            {
              for (int y = lo[1]; full && y <= hi[1]; ++y)
              {
                const std::int64_t row = y + static_cast<std::int64_t>(mask.Dims[1]) * z;
                full = AllSet(mask.Words.data() + row * mask.WordsPerRow, lo[0], hi[0]);
              }
            }
            mask.FullCubes[cube] = full ? 1 : 0;
          }
        }
      }
    });
}
} // anonymous namespace

//------------------------------------------------------------------------------
template <typename T>
std::int64_t BuildCellMask(const VolumeSamples<T>& volume, const ClassificationTables& tables,
  const Occupancy& cubes, CellMask& mask)
{
  mask = CellMask();
  if (!volume.Data || tables.Size < 2 ||
    tables.Opacity.size() != static_cast<std::size_t>(tables.Size) ||
    cubes.NonEmpty.size() != static_cast<std::size_t>(cubes.Lattice.GetNumberOfCubes()))
  {
    return 0;
  }
  const SampleOffset offset = ChooseSampleOffset<T>(tables);
  const std::int64_t set = std::is_integral<T>::value && offset.Bits != 0
    ? Build<T, std::is_integral<T>::value>(volume, tables, cubes, mask, offset)
    : Build<T, false>(volume, tables, cubes, mask, SampleOffset());
  if (!mask.IsEmpty())
  {
    FindFullCubes(cubes, mask);
  }
  return set;
}

#define VTKPARC_INSTANTIATE(T)                                                                     \
  template VTKPARCRENDERING_EXPORT std::int64_t BuildCellMask<T>(                                  \
    const VolumeSamples<T>&, const ClassificationTables&, const Occupancy&, CellMask&);
VTKPARC_FOR_EACH_SCALAR_TYPE(VTKPARC_INSTANTIATE);
#undef VTKPARC_INSTANTIATE

} // namespace vtkparc
