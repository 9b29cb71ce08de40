// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
#include "vtkPARCReferenceIntegrator.h"

#include "vtkPARCScalarTypes.h"
#include "vtkSMPTools.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace vtkparc
{
namespace
{
constexpr double Inf = std::numeric_limits<double>::infinity();
} // anonymous namespace

//------------------------------------------------------------------------------
template <typename T>
void ReferenceCast(const VolumeSamples<T>& volume, const ReferenceFunctions& fn,
  const ShadingParameters& shading, const RayGeometry& g, double step, const float* maxDistance,
  std::vector<float>& rgba, const std::vector<ClipPlane>& clippingPlanes)
{
  const int W = g.Width, H = g.Height;
  const int nx = volume.Dims[0], ny = volume.Dims[1], nz = volume.Dims[2];
  rgba.assign(4 * static_cast<std::size_t>(W) * H, 0.0f);
  auto voxel = [&](int x, int y, int z)
  {
    x = std::min(std::max(x, 0), nx - 1);
    y = std::min(std::max(y, 0), ny - 1);
    z = std::min(std::max(z, 0), nz - 1);
    return volume.Data[x + nx * (y + static_cast<std::int64_t>(ny) * z)];
  };
  // Integer data far from zero is interpolated as differences to an integer offset (exact in
  // 64 bits, then rounded once to double), so that 64-bit values keep their digits.
  const SampleOffset offset = ChooseSampleOffset<T>(fn.ScalarMin, fn.ScalarMax);
  const T offsetValue = static_cast<T>(offset.Value);
  auto at = [&](int x, int y, int z) { return Difference(voxel(x, y, z), offsetValue); };
  // Central-difference gradient at a voxel, one-sided at the border, in the data frame.
  auto voxelGradient = [&](int x, int y, int z, double out[3])
  {
    const int c[3] = { x, y, z };
    for (int a = 0; a < 3; ++a)
    {
      int lo[3] = { x, y, z }, hi[3] = { x, y, z };
      lo[a] = std::max(c[a] - 1, 0);
      hi[a] = std::min(c[a] + 1, volume.Dims[a] - 1);
      const double span = (hi[a] - lo[a]) * volume.Spacing[a];
      out[a] =
        span > 0 ? Difference(voxel(hi[0], hi[1], hi[2]), voxel(lo[0], lo[1], lo[2])) / span : 0.0;
      out[a] = std::isfinite(out[a]) ? out[a] : 0.0;
    }
  };
  const double exponent = fn.OpacityUnitDistance > 0 ? step / fn.OpacityUnitDistance : 1.0;
  const double lo[3] = { 0, 0, 0 };
  const double hi[3] = { nx - 1.0, ny - 1.0, nz - 1.0 };
  vtkSMPTools::For(0, H,
    [&](vtkIdType j0, vtkIdType j1)
    {
      for (vtkIdType j = j0; j < j1; ++j)
      {
        for (int i = 0; i < W; ++i)
        {
          double o[3], d[3];
          g.IndexRay(i, static_cast<int>(j), o, d);
          double t0 = 0, t1 = Inf;
          const std::size_t p = static_cast<std::size_t>(j) * W + i;
          if (maxDistance)
          {
            t1 = maxDistance[p];
          }
          if (!ClipToBox(o, d, lo, hi, t0, t1) || !ClipToPlanes(o, d, clippingPlanes, t0, t1))
          {
            continue;
          }
          double view[3] = { -d[0] * volume.Spacing[0], -d[1] * volume.Spacing[1],
            -d[2] * volume.Spacing[2] };
          const double vl = std::sqrt(view[0] * view[0] + view[1] * view[1] + view[2] * view[2]);
          for (double& v : view)
          {
            v /= vl;
          }
          double C[4] = { 0, 0, 0, 0 };
          for (std::int64_t k = static_cast<std::int64_t>(std::ceil(t0 / step)); k * step <= t1;
               ++k)
          {
            const double t = k * step;
            double x[3];
            int b[3];
            double f[3];
            for (int a = 0; a < 3; ++a)
            {
              x[a] = std::min(std::max(o[a] + t * d[a], lo[a]), hi[a]);
              b[a] = std::min(static_cast<int>(std::floor(x[a])), std::max(volume.Dims[a] - 2, 0));
              f[a] = x[a] - b[a];
            }
            double value = 0, grad[3] = { 0, 0, 0 };
            const bool needGradient = shading.Enabled || fn.GradientOpacity;
            bool hasValue = true;
            for (int corner = 0; corner < 8; ++corner)
            {
              const int cx = b[0] + (corner & 1), cy = b[1] + ((corner >> 1) & 1),
                        cz = b[2] + ((corner >> 2) & 1);
              double w = ((corner & 1) ? f[0] : 1 - f[0]) *
                (((corner >> 1) & 1) ? f[1] : 1 - f[1]) * (((corner >> 2) & 1) ? f[2] : 1 - f[2]);
              if (!volume.Linear)
              {
                w = (((corner & 1) != 0) == (f[0] >= 0.5) &&
                      (((corner >> 1) & 1) != 0) == (f[1] >= 0.5) &&
                      (((corner >> 2) & 1) != 0) == (f[2] >= 0.5))
                  ? 1.0
                  : 0.0;
              }
              // (A flat axis repeats its sample: that corner is the same voxel.)
              const double v = at(cx, cy, cz);
              if (!std::isfinite(v) && (volume.Linear || w > 0))
              {
                hasValue = volume.Linear ? false : hasValue && !std::isnan(v);
              }
              if (w == 0)
              {
                continue;
              }
              value += w * v;
              if (needGradient)
              {
                double gv[3];
                voxelGradient(cx, cy, cz, gv);
                for (int a = 0; a < 3; ++a)
                {
                  grad[a] += w * gv[a];
                }
              }
            }
            if (!hasValue)
            {
              continue;
            }
            value = std::min(std::max(value + offset.Value, fn.ScalarMin), fn.ScalarMax);
            // |grad| without overflow or underflow: scaled by its largest component.
            const double gm =
              std::max({ std::fabs(grad[0]), std::fabs(grad[1]), std::fabs(grad[2]) });
            const double len = gm > 0 ? gm *
                std::sqrt((grad[0] / gm) * (grad[0] / gm) + (grad[1] / gm) * (grad[1] / gm) +
                  (grad[2] / gm) * (grad[2] / gm))
                                      : 0.0;
            double alpha = std::min(std::max(fn.Opacity(value), 0.0), 1.0);
            if (fn.GradientOpacity)
            {
              alpha *= std::min(std::max(fn.GradientOpacity(len), 0.0), 1.0);
            }
            if (!(alpha > 0))
            {
              continue;
            }
            alpha = 1 - std::pow(1 - alpha, exponent);
            double c[3];
            fn.Color(value, c);
            for (double& v : c)
            {
              v = std::min(std::max(v, 0.0), 1.0);
            }
            if (shading.Enabled)
            {
              if (len > fn.MinimumNormalGradient)
              {
                const double* L = shading.LightDirection.data();
                double h[3] = { L[0] + view[0], L[1] + view[1], L[2] + view[2] };
                const double hl = std::sqrt(h[0] * h[0] + h[1] * h[1] + h[2] * h[2]);
                double nl = 0, nh = 0;
                for (int a = 0; a < 3; ++a)
                {
                  nl += grad[a] / len * L[a];
                  nh += grad[a] / len * (hl > 0 ? h[a] / hl : 0);
                }
                const double spec =
                  shading.Specular * std::pow(std::fabs(nh), shading.SpecularPower);
                for (int a = 0; a < 3; ++a)
                {
                  c[a] = c[a] * (shading.Ambient + shading.Diffuse * std::fabs(nl)) +
                    spec * shading.LightColor[a];
                }
              }
              else
              {
                for (double& v : c)
                {
                  v *= shading.Ambient + shading.Diffuse;
                }
              }
              // Clamped before it is premultiplied: colour never exceeds alpha.
              for (double& v : c)
              {
                v = std::isnan(v) ? 0.0 : std::min(std::max(v, 0.0), 1.0);
              }
            }
            const double w = (1 - C[3]) * alpha;
            C[0] += w * c[0];
            C[1] += w * c[1];
            C[2] += w * c[2];
            C[3] += w;
          }
          for (int c = 0; c < 4; ++c)
          {
            rgba[4 * p + c] = static_cast<float>(C[c]);
          }
        }
      }
    });
}

#define VTKPARC_INSTANTIATE(T)                                                                     \
  template VTKPARCRENDERING_EXPORT void ReferenceCast<T>(const VolumeSamples<T>&,                  \
    const ReferenceFunctions&, const ShadingParameters&, const RayGeometry&, double, const float*, \
    std::vector<float>&, const std::vector<ClipPlane>&);
VTKPARC_FOR_EACH_SCALAR_TYPE(VTKPARC_INSTANTIATE);
#undef VTKPARC_INSTANTIATE

} // namespace vtkparc
