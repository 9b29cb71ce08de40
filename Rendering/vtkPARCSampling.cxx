// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
#include "vtkPARCSampling.h"

#include "vtkPARCScalarTypes.h"
#include "vtkSMPTools.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

namespace vtkparc
{
//------------------------------------------------------------------------------
void ClassificationTables::CorrectForStep(double step, double unit)
{
  this->CorrectedOpacity.resize(this->Opacity.size());
  const double exponent = unit > 0 ? step / unit : 1.0;
  this->CorrectionExponent = exponent;
  for (std::size_t i = 0; i < this->Opacity.size(); ++i)
  {
    const double a = std::min(std::max(static_cast<double>(this->Opacity[i]), 0.0), 1.0);
    this->CorrectedOpacity[i] = static_cast<float>(1.0 - std::pow(1.0 - a, exponent));
  }
}

//------------------------------------------------------------------------------
namespace
{
// The unit of stored gradients for finite data within [lo, hi]: the power of two at or above
// twice the largest gradient magnitude such data allows, range / spacing over the axes of more
// than one sample times sqrt(3) (so stored magnitudes are at most 1/2 and neither overflow nor
// underflow float).
double GradientUnitFor(
  const std::array<int, 3>& dims, const std::array<double, 3>& spacing, double lo, double hi)
{
  double inverseSpacing = 0;
  for (int a = 0; a < 3; ++a)
  {
    if (dims[a] > 1 && spacing[a] > 0)
    {
      inverseSpacing = std::max(inverseSpacing, 1.0 / spacing[a]);
    }
  }
  // Half the range, so that the range of data near the ends of double's range is finite.
  const double bound = (0.5 * hi - 0.5 * lo) * inverseSpacing * std::sqrt(3.0);
  double unit = 1;
  if (bound > 0 && std::isfinite(bound))
  {
    int e = 0;
    std::frexp(bound, &e);
    unit = std::ldexp(1.0, e + 1); // >= 2 * bound
  }
  return unit;
}

// The gradient at voxel (x, y, z), `g` (VoxelGradient's), into the store at voxel index p,
// packed or not (`packed`: StoresPacked(volume), read once per volume, outside the voxel loop).
template <typename T>
inline void StoreGradient(const VolumeSamples<T>& volume, bool packed, int x, int y, int z,
  std::size_t p, const float g[3], float* store)
{
  if (PackedGradients<T>::value && packed)
  {
    const std::uint32_t word = PackedVoxelGradient(volume, x, y, z);
    std::memcpy(store + p, &word, sizeof(word));
  }
  else
  {
    std::copy(g, g + 3, store + 3 * p);
  }
}

// Whether volume.PackedGradient asks for, and T allows, packed words.
template <typename T>
bool StoresPacked(const VolumeSamples<T>& volume)
{
  return PackedGradients<T>::value && volume.PackedGradient;
}

template <typename T>
void CheckGradientForm(const VolumeSamples<T>& volume)
{
  if (volume.PackedGradient && !PackedGradients<T>::value)
  {
    throw std::invalid_argument(
      "vtkparc: packed gradients are for integer data of at most 16 bits, not " +
      std::string(std::numeric_limits<T>::is_integer ? "" : "floating-point ") +
      std::to_string(8 * sizeof(T)) + "-bit data");
  }
}
} // anonymous namespace

//------------------------------------------------------------------------------
template <typename T>
void ComputeGradients(const VolumeSamples<T>& volume, std::vector<float>& gradient,
  double& maxMagnitude, double& unit, const int* maxBox, bool store)
{
  CheckGradientForm(volume);
  const int nx = volume.Dims[0], ny = volume.Dims[1], nz = volume.Dims[2];
  const std::size_t n = static_cast<std::size_t>(nx) * ny * nz;
  if (store)
  {
    // + 1: Sampler::Gradient reads four floats a voxel (of float gradients).
    gradient.resize(GradientWordsPerVoxel(volume.PackedGradient) * n + 1);
  }
  else
  {
    gradient = std::vector<float>();
  }
  // The finite range bounds every finite gradient component by range / spacing: the unit is
  // the power of two at or above that bound over all axes (stored magnitudes are at most 1).
  std::vector<std::array<double, 2>> sliceRange(
    nz, { { std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity() } });
  vtkSMPTools::For(0, nz,
    [&](vtkIdType z0, vtkIdType z1)
    {
      for (vtkIdType z = z0; z < z1; ++z)
      {
        const T* d = volume.Data + static_cast<std::size_t>(nx) * ny * z;
        double lo = sliceRange[z][0], hi = sliceRange[z][1];
        for (std::size_t i = 0; i < static_cast<std::size_t>(nx) * ny; ++i)
        {
          const double v = static_cast<double>(d[i]);
          if (std::isfinite(v))
          {
            lo = std::min(lo, v);
            hi = std::max(hi, v);
          }
        }
        sliceRange[z] = { { lo, hi } };
      }
    });
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const auto& r : sliceRange)
  {
    lo = std::min(lo, r[0]);
    hi = std::max(hi, r[1]);
  }
  // The rule over every slice, with its interior written out (ComputeGradientSlices); the
  // maxima per slice are in the unit already, and scaling by a power of two commutes with max.
  std::vector<double> sliceMax;
  ComputeGradientSlices(
    volume, lo, hi, 2, 0, nz - 1, store ? gradient.data() : nullptr, sliceMax, unit, maxBox);
  maxMagnitude = 0;
  for (double m : sliceMax)
  {
    maxMagnitude = std::max(maxMagnitude, m);
  }
}

//------------------------------------------------------------------------------
template <typename T>
void ComputeGradientSlices(const VolumeSamples<T>& volume, double lo, double hi, int axis,
  int first, int last, float* gradient, std::vector<double>& sliceMax, double& unit,
  const int* maxBox)
{
  CheckGradientForm(volume);
  const bool packed = StoresPacked(volume);
  const int nx = volume.Dims[0], ny = volume.Dims[1], nz = volume.Dims[2];
  if (axis < 0 || axis > 2 || first < 0 || last >= volume.Dims[axis])
  {
    throw std::invalid_argument("vtkparc::ComputeGradientSlices: slices " + std::to_string(first) +
      ".." + std::to_string(last) + " along axis " + std::to_string(axis) +
      " do not fit the volume");
  }
  unit = GradientUnitFor(volume.Dims, volume.Spacing, lo, hi);
  sliceMax.assign(static_cast<std::size_t>(std::max(last - first + 1, 0)), 0.0);
  if (first > last)
  {
    return;
  }
  int box[6] = { 0, nx - 1, 0, ny - 1, 0, nz - 1 };
  if (maxBox)
  {
    std::copy(maxBox, maxBox + 6, box);
  }
  // The slices' sub-box, threaded over its z; each z keeps its own maxima per slice (one, or
  // one per slice when the slices run along x or y), reduced after: no shared writes.
  int sub[6] = { 0, nx - 1, 0, ny - 1, 0, nz - 1 };
  sub[2 * axis] = first;
  sub[2 * axis + 1] = last;
  const int slices = last - first + 1;
  const int perZ = axis == 2 ? 1 : slices;
  std::vector<double> zMax(static_cast<std::size_t>(sub[5] - sub[4] + 1) * perZ, 0.0);
  const double perUnit = 1.0 / unit; // a power of two: exact
  const bool store = gradient != nullptr;
  // Away from the border VoxelGradient is two loads and one difference per axis, over twice the
  // spacing: written out for that case with the same operations (the same bits), and the
  // border through VoxelGradient itself.
  const std::int64_t strides[3] = { 1, nx, static_cast<std::int64_t>(nx) * ny };
  const double factor[3] = { GradientFactor(2 * volume.Spacing[0], perUnit),
    GradientFactor(2 * volume.Spacing[1], perUnit),
    GradientFactor(2 * volume.Spacing[2], perUnit) };
  // Along a flat axis the neighbours are the voxel itself (offset 0): its difference is 0 (or
  // NaN for a non-finite float voxel), and the component +0 as the rule's (no span: 0).
  const std::int64_t offsetY = ny > 1 ? strides[1] : 0, offsetZ = nz > 1 ? strides[2] : 0;
  // The maxima are kept squared (sqrt is monotone and correctly rounded, so the square root of
  // the largest squared magnitude is the largest magnitude): one square root per slice.
  vtkSMPTools::For(sub[4], sub[5] + 1,
    [&](vtkIdType z0, vtkIdType z1)
    {
      for (vtkIdType zz = z0; zz < z1; ++zz)
      {
        const int z = static_cast<int>(zz);
        double* m = zMax.data() + static_cast<std::size_t>(z - sub[4]) * perZ;
        for (int y = sub[2]; y <= sub[3]; ++y)
        {
          const bool rowInBox = y >= box[2] && y <= box[3] && z >= box[4] && z <= box[5];
          // The row's maxima: per x for slices along x, else the row's slice.
          double* slot = axis == 0 ? m - first : m + (axis == 1 ? y - first : 0);
          const int slotStep = axis == 0 ? 1 : 0;
          const std::size_t row = nx * (y + static_cast<std::size_t>(ny) * z);
          // `word`: the voxel's packed word where the caller has it (the interior), else null.
          const auto keep = [&](int x, const float g[3], const std::uint32_t* word = nullptr)
          {
            if (store && word)
            {
              std::memcpy(gradient + row + x, word, sizeof(*word));
            }
            else if (store)
            {
              StoreGradient(volume, packed, x, y, z, row + x, g, gradient);
            }
            if (rowInBox && x >= box[0] && x <= box[1])
            {
              const double g0 = g[0], g1 = g[1], g2 = g[2];
              double& peak = slot[slotStep * x];
              peak = std::max(peak, g0 * g0 + g1 * g1 + g2 * g2);
            }
          };
          // The row's interior [xa, xb]: every neighbour inside the volume (none where the row
          // is on the border along y or z, or x is flat).
          const bool interiorRow =
            (ny == 1 || (y >= 1 && y + 1 < ny)) && (nz == 1 || (z >= 1 && z + 1 < nz));
          const int xa = interiorRow ? std::max(sub[0], 1) : sub[1] + 1;
          const int xb = interiorRow ? std::min(sub[1], nx - 2) : sub[1];
          for (int x = sub[0]; x < std::min(xa, sub[1] + 1); ++x)
          {
            float g[3];
            VoxelGradient(volume, x, y, z, perUnit, g);
            keep(x, g);
          }
          const T* d = volume.Data + row;
          // Packed, the interior's differences are the central ones as they are (span 2, or 0
          // along a flat axis, whose offset is 0): PackedVoxelGradient's word without its
          // bounds per axis, which cost a packed store about twice the float store's time.
          const bool packHere = PackedGradients<T>::value && packed && store;
          for (int x = xa; x <= xb; ++x)
          {
            const float g[3] = { GradientComponent(Difference(d[x + 1], d[x - 1]), factor[0]),
              GradientComponent(Difference(d[x + offsetY], d[x - offsetY]), factor[1]),
              GradientComponent(Difference(d[x + offsetZ], d[x - offsetZ]), factor[2]) };
            if (packHere)
            {
              const int e[3] = { static_cast<int>(d[x + 1]) - static_cast<int>(d[x - 1]),
                static_cast<int>(d[x + offsetY]) - static_cast<int>(d[x - offsetY]),
                static_cast<int>(d[x + offsetZ]) - static_cast<int>(d[x - offsetZ]) };
              const std::uint32_t word = PackedWord<T>::Pack(e);
              keep(x, g, &word);
            }
            else
            {
              keep(x, g);
            }
          }
          for (int x = std::max(xb + 1, xa); x <= sub[1]; ++x)
          {
            float g[3];
            VoxelGradient(volume, x, y, z, perUnit, g);
            keep(x, g);
          }
        }
      }
    });
  for (int z = sub[4]; z <= sub[5]; ++z)
  {
    for (int k = 0; k < perZ; ++k)
    {
      double& slot = sliceMax[axis == 2 ? z - first : k];
      slot = std::max(slot, zMax[static_cast<std::size_t>(z - sub[4]) * perZ + k]);
    }
  }
  for (double& m : sliceMax)
  {
    m = std::sqrt(m) * unit;
  }
}

#define VTKPARC_INSTANTIATE(T)                                                                     \
  template VTKPARCRENDERING_EXPORT void ComputeGradients<T>(                                       \
    const VolumeSamples<T>&, std::vector<float>&, double&, double&, const int*, bool);             \
  template VTKPARCRENDERING_EXPORT void ComputeGradientSlices<T>(const VolumeSamples<T>&, double,  \
    double, int, int, int, float*, std::vector<double>&, double&, const int*)
VTKPARC_FOR_EACH_SCALAR_TYPE(VTKPARC_INSTANTIATE);
#undef VTKPARC_INSTANTIATE

} // namespace vtkparc
