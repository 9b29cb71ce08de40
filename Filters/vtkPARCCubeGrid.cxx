// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
#include "vtkPARCCubeGrid.h"

#include "vtkPARCOpacitySupport.h"

#include "vtkPARCScalarTypes.h"
#include "vtkSMPThreadLocal.h"
#include "vtkSMPTools.h"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace vtkparc
{
namespace
{
int CeilDiv(std::int64_t a, std::int64_t b)
{
  return static_cast<int>((a + b - 1) / b);
}

void CheckDims(const int sampleDims[3])
{
  for (int a = 0; a < 3; ++a)
  {
    if (sampleDims[a] < 1)
    {
      throw std::invalid_argument("vtkparc: sample dimension " + std::to_string(a) + " is " +
        std::to_string(sampleDims[a]) + "; it must be at least 1");
    }
  }
}

// Identity elements of min/max for T, chosen so that NaN (float types) never replaces them:
// the folds below are written `v < acc ? v : acc`, which keeps `acc` when `v` is NaN.
template <typename T>
constexpr T MinIdentity()
{
  return std::numeric_limits<T>::has_infinity ? std::numeric_limits<T>::infinity()
                                              : std::numeric_limits<T>::max();
}
template <typename T>
constexpr T MaxIdentity()
{
  return std::numeric_limits<T>::has_infinity ? -std::numeric_limits<T>::infinity()
                                              : std::numeric_limits<T>::lowest();
}

// Elementwise fold of one row of samples into running min/max rows. Written as a plain loop
// over contiguous memory so the compiler turns it into packed min/max instructions.
template <typename T>
inline void FoldRow(const T* __restrict src, T* __restrict mn, T* __restrict mx, int n)
{
  for (int i = 0; i < n; ++i)
  {
    const T v = src[i];
    mn[i] = v < mn[i] ? v : mn[i];
    mx[i] = mx[i] < v ? v : mx[i];
  }
}

template <typename T>
inline void FoldRowPair(
  const T* __restrict srcMin, const T* __restrict srcMax, T* __restrict mn, T* __restrict mx, int n)
{
  for (int i = 0; i < n; ++i)
  {
    mn[i] = srcMin[i] < mn[i] ? srcMin[i] : mn[i];
    mx[i] = mx[i] < srcMax[i] ? srcMax[i] : mx[i];
  }
}

/**
 * One task per cube slab along z. Pass 1 folds the slab's z samples into a plane of per-(x,y)
 * minima and maxima (every sample read once, the shared boundary slice twice); pass 2 folds
 * each cube row's y samples of that plane into a row; pass 3 reduces each cube's x segment.
 * Passes 2 and 3 touch only the plane, which stays in cache.
 */
template <typename T>
class CubeRangeFunctor
{
public:
  CubeRangeFunctor(const SampleBlock<T>& block, const std::array<int, 3>& cubeBegin,
    const std::array<int, 3>& cubeEnd, CubeRanges& ranges)
    : Block(block)
    , CubeBegin(cubeBegin)
    , CubeEnd(cubeEnd)
    , Ranges(ranges)
  {
    const CubeLattice& L = ranges.Lattice;
    // The x/y sample span the computed cubes need, relative to the block.
    this->X0 = L.FirstSample(0, cubeBegin[0]) - block.Offset[0];
    this->X1 = L.LastSample(0, cubeEnd[0] - 1) - block.Offset[0];
    this->Y0 = L.FirstSample(1, cubeBegin[1]) - block.Offset[1];
    this->Y1 = L.LastSample(1, cubeEnd[1] - 1) - block.Offset[1];
  }

  void Initialize()
  {
    const std::size_t nx = static_cast<std::size_t>(this->X1 - this->X0 + 1);
    const std::size_t ny = static_cast<std::size_t>(this->Y1 - this->Y0 + 1);
    Scratch& s = this->Local.Local();
    s.PlaneMin.resize(nx * ny);
    s.PlaneMax.resize(nx * ny);
    s.RowMin.resize(nx);
    s.RowMax.resize(nx);
  }

  void operator()(vtkIdType kcBegin, vtkIdType kcEnd)
  {
    const CubeLattice& L = this->Ranges.Lattice;
    Scratch& s = this->Local.Local();
    const int nx = this->X1 - this->X0 + 1;
    const int ny = this->Y1 - this->Y0 + 1;
    const std::int64_t rowStride = this->Block.Dims[0];
    const std::int64_t sliceStride = rowStride * this->Block.Dims[1];

    for (vtkIdType kc = kcBegin; kc < kcEnd; ++kc)
    {
      const int kc32 = static_cast<int>(kc);
      std::fill(s.PlaneMin.begin(), s.PlaneMin.end(), MinIdentity<T>());
      std::fill(s.PlaneMax.begin(), s.PlaneMax.end(), MaxIdentity<T>());
      const int z0 = L.FirstSample(2, kc32) - this->Block.Offset[2];
      const int z1 = L.LastSample(2, kc32) - this->Block.Offset[2];
      for (int z = z0; z <= z1; ++z)
      {
        const T* slice = this->Block.Data + z * sliceStride + this->X0;
        for (int y = 0; y < ny; ++y)
        {
          FoldRow(slice + (this->Y0 + y) * rowStride, &s.PlaneMin[static_cast<std::size_t>(y) * nx],
            &s.PlaneMax[static_cast<std::size_t>(y) * nx], nx);
        }
      }

      for (int jc = this->CubeBegin[1]; jc < this->CubeEnd[1]; ++jc)
      {
        std::fill(s.RowMin.begin(), s.RowMin.end(), MinIdentity<T>());
        std::fill(s.RowMax.begin(), s.RowMax.end(), MaxIdentity<T>());
        const int y0 = L.FirstSample(1, jc) - this->Block.Offset[1] - this->Y0;
        const int y1 = L.LastSample(1, jc) - this->Block.Offset[1] - this->Y0;
        for (int y = y0; y <= y1; ++y)
        {
          FoldRowPair(&s.PlaneMin[static_cast<std::size_t>(y) * nx],
            &s.PlaneMax[static_cast<std::size_t>(y) * nx], s.RowMin.data(), s.RowMax.data(), nx);
        }

        for (int ic = this->CubeBegin[0]; ic < this->CubeEnd[0]; ++ic)
        {
          const int x0 = L.FirstSample(0, ic) - this->Block.Offset[0] - this->X0;
          const int x1 = L.LastSample(0, ic) - this->Block.Offset[0] - this->X0;
          T mn = MinIdentity<T>();
          T mx = MaxIdentity<T>();
          for (int x = x0; x <= x1; ++x)
          {
            mn = s.RowMin[x] < mn ? s.RowMin[x] : mn;
            mx = mx < s.RowMax[x] ? s.RowMax[x] : mx;
          }
          const std::int64_t c = L.CubeIndex(ic, jc, kc32);
          if (mn <= mx)
          {
            this->Ranges.Minimum[c] = static_cast<double>(mn);
            this->Ranges.Maximum[c] = static_cast<double>(mx);
          }
          else // all NaN: leave the cube empty
          {
            this->Ranges.Minimum[c] = std::numeric_limits<double>::infinity();
            this->Ranges.Maximum[c] = -std::numeric_limits<double>::infinity();
          }
        }
      }
    }
  }

  void Reduce() {}

private:
  struct Scratch
  {
    std::vector<T> PlaneMin, PlaneMax, RowMin, RowMax;
  };
  const SampleBlock<T>& Block;
  std::array<int, 3> CubeBegin, CubeEnd;
  CubeRanges& Ranges;
  int X0 = 0, X1 = 0, Y0 = 0, Y1 = 0;
  vtkSMPThreadLocal<Scratch> Local;
};
} // anonymous namespace

//------------------------------------------------------------------------------
void EnsureThreadedSMPBackend()
{
  static std::once_flag once;
  std::call_once(once,
    []
    {
      const char* chosen = std::getenv("VTK_SMP_BACKEND_IN_USE");
      if ((!chosen || !*chosen) && std::strcmp(vtkSMPTools::GetBackend(), "Sequential") == 0)
      {
        vtkSMPTools::SetBackend("STDThread");
      }
    });
}

//------------------------------------------------------------------------------
CubeLattice CubeLattice::FromLevel(const int sampleDims[3], int level)
{
  CheckDims(sampleDims);
  if (level < 0 || level > 30)
  {
    throw std::invalid_argument("vtkparc: level " + std::to_string(level) + " is outside [0, 30]");
  }
  int cubeSize[3];
  const std::int64_t perAxis = std::int64_t(1) << level;
  for (int a = 0; a < 3; ++a)
  {
    const std::int64_t cells = sampleDims[a] - 1;
    cubeSize[a] = cells > 0 ? CeilDiv(cells, perAxis) : 1;
  }
  return FromCubeSize(sampleDims, cubeSize);
}

//------------------------------------------------------------------------------
CubeLattice CubeLattice::FromCubeSize(const int sampleDims[3], const int cubeSize[3])
{
  CheckDims(sampleDims);
  CubeLattice L;
  for (int a = 0; a < 3; ++a)
  {
    if (cubeSize[a] < 1)
    {
      throw std::invalid_argument("vtkparc: cube size " + std::to_string(cubeSize[a]) +
        " along axis " + std::to_string(a) + " must be at least 1 cell");
    }
    const int cells = sampleDims[a] - 1;
    L.SampleDims[a] = sampleDims[a];
    L.CubeSize[a] = cubeSize[a];
    // A flat axis (one sample) still holds one cube, spanning that sample.
    L.CubeDims[a] = cells > 0 ? CeilDiv(cells, cubeSize[a]) : 1;
  }
  return L;
}

//------------------------------------------------------------------------------
void CubeRanges::Reset(const CubeLattice& lattice)
{
  this->Lattice = lattice;
  const std::size_t n = static_cast<std::size_t>(lattice.GetNumberOfCubes());
  this->Minimum.assign(n, std::numeric_limits<double>::infinity());
  this->Maximum.assign(n, -std::numeric_limits<double>::infinity());
}

//------------------------------------------------------------------------------
template <typename T>
void ComputeCubeRanges(const SampleBlock<T>& block, const std::array<int, 3>& cubeBegin,
  const std::array<int, 3>& cubeEnd, CubeRanges& ranges)
{
  const CubeLattice& L = ranges.Lattice;
  if (ranges.Minimum.size() != static_cast<std::size_t>(L.GetNumberOfCubes()) ||
    ranges.Maximum.size() != ranges.Minimum.size())
  {
    throw std::invalid_argument(
      "vtkparc: cube ranges are not sized for their lattice (call Reset)");
  }
  for (int a = 0; a < 3; ++a)
  {
    if (cubeBegin[a] < 0 || cubeEnd[a] > L.CubeDims[a])
    {
      throw std::invalid_argument(
        "vtkparc: cube range along axis " + std::to_string(a) + " is outside the lattice");
    }
    if (cubeBegin[a] >= cubeEnd[a])
    {
      return; // nothing to compute
    }
    const int first = L.FirstSample(a, cubeBegin[a]);
    const int last = L.LastSample(a, cubeEnd[a] - 1);
    if (!block.Data || first < block.Offset[a] || last >= block.Offset[a] + block.Dims[a])
    {
      throw std::invalid_argument("vtkparc: cubes along axis " + std::to_string(a) +
        " need samples [" + std::to_string(first) + ", " + std::to_string(last) +
        "] but the block holds [" + std::to_string(block.Offset[a]) + ", " +
        std::to_string(block.Offset[a] + block.Dims[a] - 1) + "]");
    }
  }
  CubeRangeFunctor<T> functor(block, cubeBegin, cubeEnd, ranges);
  // Grain 1: a cube slab is already (c+1) * ny * nx samples of work.
  vtkSMPTools::For(cubeBegin[2], cubeEnd[2], 1, functor);
}

#define VTKPARC_INSTANTIATE(T)                                                                     \
  template VTKPARCFILTERS_EXPORT void ComputeCubeRanges<T>(                                        \
    const SampleBlock<T>&, const std::array<int, 3>&, const std::array<int, 3>&, CubeRanges&)
VTKPARC_FOR_EACH_SCALAR_TYPE(VTKPARC_INSTANTIATE);
#undef VTKPARC_INSTANTIATE

//------------------------------------------------------------------------------
std::int64_t ClassifyCubes(
  const CubeRanges& ranges, const OpacitySupport& support, std::vector<std::uint8_t>& nonEmpty)
{
  const std::size_t n = ranges.Minimum.size();
  nonEmpty.assign(n, 0);
  std::int64_t count = 0;
  for (std::size_t c = 0; c < n; ++c)
  {
    const std::uint8_t flag = support.Overlaps(ranges.Minimum[c], ranges.Maximum[c]) ? 1 : 0;
    nonEmpty[c] = flag;
    count += flag;
  }
  return count;
}

//------------------------------------------------------------------------------
std::vector<std::int64_t> CountSlabs(
  const CubeLattice& lattice, const std::vector<std::uint8_t>& nonEmpty, int axis)
{
  if (axis < 0 || axis > 2)
  {
    throw std::invalid_argument("vtkparc: slab axis " + std::to_string(axis) + " is not 0, 1 or 2");
  }
  std::vector<std::int64_t> counts(static_cast<std::size_t>(lattice.CubeDims[axis]), 0);
  std::size_t c = 0;
  for (int k = 0; k < lattice.CubeDims[2]; ++k)
  {
    for (int j = 0; j < lattice.CubeDims[1]; ++j)
    {
      for (int i = 0; i < lattice.CubeDims[0]; ++i, ++c)
      {
        const int slab = axis == 0 ? i : (axis == 1 ? j : k);
        counts[slab] += nonEmpty[c];
      }
    }
  }
  return counts;
}

//------------------------------------------------------------------------------
std::vector<std::pair<std::int64_t, int>> BoundaryFaces(
  const CubeLattice& lattice, const std::vector<std::uint8_t>& nonEmpty)
{
  std::vector<std::pair<std::int64_t, int>> faces;
  for (int k = 0; k < lattice.CubeDims[2]; ++k)
  {
    for (int j = 0; j < lattice.CubeDims[1]; ++j)
    {
      for (int i = 0; i < lattice.CubeDims[0]; ++i)
      {
        const std::uint8_t mask = BoundaryFaceMask(lattice, nonEmpty, i, j, k);
        for (int f = 0; f < 6; ++f)
        {
          if ((mask >> f) & 1)
          {
            faces.emplace_back(lattice.CubeIndex(i, j, k), f);
          }
        }
      }
    }
  }
  return faces;
}

} // namespace vtkparc
