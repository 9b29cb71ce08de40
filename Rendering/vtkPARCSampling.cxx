// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
#include "vtkPARCSampling.h"

#include "vtkPARCScalarTypes.h"
#include "vtkSMPTools.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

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
template <typename T>
void ComputeGradients(const VolumeSamples<T>& volume, std::vector<float>& gradient,
  double& maxMagnitude, double& unit, const int* maxBox, bool store)
{
  const int nx = volume.Dims[0], ny = volume.Dims[1], nz = volume.Dims[2];
  int box[6] = { 0, nx - 1, 0, ny - 1, 0, nz - 1 };
  if (maxBox)
  {
    std::copy(maxBox, maxBox + 6, box);
  }
  const std::size_t n = static_cast<std::size_t>(nx) * ny * nz;
  if (store)
  {
    gradient.resize(3 * n);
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
  double inverseSpacing = 0;
  for (int a = 0; a < 3; ++a)
  {
    if (volume.Dims[a] > 1 && volume.Spacing[a] > 0)
    {
      inverseSpacing = std::max(inverseSpacing, 1.0 / volume.Spacing[a]);
    }
  }
  // Half the range, so that the range of data near the ends of double's range is finite.
  const double bound = (0.5 * hi - 0.5 * lo) * inverseSpacing * std::sqrt(3.0);
  unit = 1;
  if (bound > 0 && std::isfinite(bound))
  {
    int e = 0;
    std::frexp(bound, &e);
    unit = std::ldexp(1.0, e + 1); // >= 2 * bound
  }
  const double perUnit = 1.0 / unit; // a power of two: exact
  std::vector<double> rowMax(nz, 0.0);
  vtkSMPTools::For(0, nz,
    [&](vtkIdType z0, vtkIdType z1)
    {
      for (vtkIdType z = z0; z < z1; ++z)
      {
        for (int y = 0; y < ny; ++y)
        {
          for (int x = 0; x < nx; ++x)
          {
            float g[3];
            VoxelGradient(volume, x, y, static_cast<int>(z), perUnit, g);
            if (store)
            {
              const std::size_t p = 3 * (x + nx * (y + static_cast<std::size_t>(ny) * z));
              gradient[p] = g[0];
              gradient[p + 1] = g[1];
              gradient[p + 2] = g[2];
            }
            const double g0 = g[0], g1 = g[1], g2 = g[2];
            if (x >= box[0] && x <= box[1] && y >= box[2] && y <= box[3] && z >= box[4] &&
              z <= box[5])
            {
              rowMax[z] = std::max(rowMax[z], std::sqrt(g0 * g0 + g1 * g1 + g2 * g2));
            }
          }
        }
      }
    });
  maxMagnitude = 0;
  for (double m : rowMax)
  {
    maxMagnitude = std::max(maxMagnitude, m);
  }
  maxMagnitude *= unit;
}

#define VTKPARC_INSTANTIATE(T)                                                                     \
  template VTKPARCRENDERING_EXPORT void ComputeGradients<T>(                                       \
    const VolumeSamples<T>&, std::vector<float>&, double&, double&, const int*, bool)
VTKPARC_FOR_EACH_SCALAR_TYPE(VTKPARC_INSTANTIATE);
#undef VTKPARC_INSTANTIATE

} // namespace vtkparc
