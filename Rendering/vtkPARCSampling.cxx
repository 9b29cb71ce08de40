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
    throw std::invalid_argument("vtkparc: packed gradients are for data of at most 8 bits, not " +
      std::to_string(8 * sizeof(T)));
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
  vtkSMPTools::For(sub[4], sub[5] + 1,
    [&](vtkIdType z0, vtkIdType z1)
    {
      for (vtkIdType zz = z0; zz < z1; ++zz)
      {
        const int z = static_cast<int>(zz);
        double* m = zMax.data() + static_cast<std::size_t>(z - sub[4]) * perZ;
        for (int y = sub[2]; y <= sub[3]; ++y)
        {
          const bool interiorRow =
            (ny == 1 || (y >= 1 && y + 1 < ny)) && (nz == 1 || (z >= 1 && z + 1 < nz));
          for (int x = sub[0]; x <= sub[1]; ++x)
          {
            float g[3];
            if (interiorRow && x >= 1 && x + 1 < nx)
            {
              const T* d = volume.Data + x + strides[1] * y + strides[2] * z;
              for (int a = 0; a < 3; ++a)
              {
                // A flat axis: no neighbours, span 0, component 0.
                g[a] = volume.Dims[a] > 1
                  ? GradientComponent(Difference(d[strides[a]], d[-strides[a]]), factor[a])
                  : 0.0f;
              }
            }
            else
            {
              VoxelGradient(volume, x, y, z, perUnit, g);
            }
            if (store)
            {
              StoreGradient(volume, packed, x, y, z,
                x + nx * (y + static_cast<std::size_t>(ny) * z), g, gradient);
            }
            if (x >= box[0] && x <= box[1] && y >= box[2] && y <= box[3] && z >= box[4] &&
              z <= box[5])
            {
              const double g0 = g[0], g1 = g[1], g2 = g[2];
              const int c[3] = { x, y, z };
              double& slot = m[axis == 2 ? 0 : c[axis] - first];
              slot = std::max(slot, std::sqrt(g0 * g0 + g1 * g1 + g2 * g2));
            }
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
    m *= unit;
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
