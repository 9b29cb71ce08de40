// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
#include "vtkPARCSampling.h"

#include "vtkPARCScalarTypes.h"
#include "vtkSMPTools.h"

#include <algorithm>
#include <cmath>

namespace vtkparc
{
//------------------------------------------------------------------------------
void ClassificationTables::CorrectForStep(double step, double unit)
{
  this->CorrectedOpacity.resize(this->Opacity.size());
  const double exponent = unit > 0 ? step / unit : 1.0;
  for (std::size_t i = 0; i < this->Opacity.size(); ++i)
  {
    const double a = std::min(std::max(static_cast<double>(this->Opacity[i]), 0.0), 1.0);
    this->CorrectedOpacity[i] = static_cast<float>(1.0 - std::pow(1.0 - a, exponent));
  }
}

//------------------------------------------------------------------------------
template <typename T>
void ComputeGradients(
  const VolumeSamples<T>& volume, std::vector<float>& gradient, double& maxMagnitude)
{
  const int nx = volume.Dims[0], ny = volume.Dims[1], nz = volume.Dims[2];
  gradient.resize(3 * static_cast<std::size_t>(nx) * ny * nz);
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
            const int c[3] = { x, y, static_cast<int>(z) };
            float g[3];
            for (int a = 0; a < 3; ++a)
            {
              int lo[3] = { c[0], c[1], c[2] }, hi[3] = { c[0], c[1], c[2] };
              lo[a] = std::max(c[a] - 1, 0);
              hi[a] = std::min(c[a] + 1, volume.Dims[a] - 1);
              const double span = (hi[a] - lo[a]) * volume.Spacing[a];
              const double vl = static_cast<double>(
                volume.Data[lo[0] + nx * (lo[1] + static_cast<std::int64_t>(ny) * lo[2])]);
              const double vh = static_cast<double>(
                volume.Data[hi[0] + nx * (hi[1] + static_cast<std::int64_t>(ny) * hi[2])]);
              g[a] = span > 0 ? static_cast<float>((vh - vl) / span) : 0.0f;
            }
            const std::size_t p = 3 * (x + nx * (y + static_cast<std::size_t>(ny) * z));
            gradient[p] = g[0];
            gradient[p + 1] = g[1];
            gradient[p + 2] = g[2];
            rowMax[z] = std::max(
              rowMax[z], std::sqrt(static_cast<double>(g[0]) * g[0] + g[1] * g[1] + g[2] * g[2]));
          }
        }
      }
    });
  maxMagnitude = 0;
  for (double m : rowMax)
  {
    maxMagnitude = std::max(maxMagnitude, m);
  }
}

#define VTKPARC_INSTANTIATE(T)                                                                     \
  template VTKPARCRENDERING_EXPORT void ComputeGradients<T>(                                       \
    const VolumeSamples<T>&, std::vector<float>&, double&)
VTKPARC_FOR_EACH_SCALAR_TYPE(VTKPARC_INSTANTIATE);
#undef VTKPARC_INSTANTIATE

} // namespace vtkparc
