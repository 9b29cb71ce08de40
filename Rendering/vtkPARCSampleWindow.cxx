// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
#include "vtkPARCSampleWindow.h"

#include "vtkSMPTools.h"

#include <cmath>
#include <limits>

namespace vtkparc
{
void ComputeSampleWindow(const RayGeometry& g, const double planeRow[4], double firstPlane,
  double upperPlane, double step, std::vector<std::int64_t>& windows)
{
  const int W = g.Width, H = g.Height;
  windows.resize(2 * static_cast<std::size_t>(W) * H);
  const double* row = planeRow;
  std::int64_t* window = windows.data();
  vtkSMPTools::For(0, H,
    [&](vtkIdType j0, vtkIdType j1)
    {
      for (vtkIdType j = j0; j < j1; ++j)
      {
        for (int i = 0; i < W; ++i)
        {
          double o[3], d[3];
          g.WorldRay(i, static_cast<int>(j), o, d);
          const double oz = row[0] * o[0] + row[1] * o[1] + row[2] * o[2] + row[3];
          const double dz = row[0] * d[0] + row[1] * d[1] + row[2] * d[2];
          std::int64_t first = std::numeric_limits<std::int64_t>::min() / 2;
          std::int64_t end = std::numeric_limits<std::int64_t>::max() / 2;
          // Owned: firstPlane <= z(t) < upperPlane, with z(t) = oz + t dz.
          auto at = [&](double plane) { return (plane - oz) / dz; };
          if (dz > 0)
          {
            if (std::isfinite(firstPlane))
            {
              first = static_cast<std::int64_t>(std::ceil(at(firstPlane) / step));
            }
            if (std::isfinite(upperPlane))
            {
              end = static_cast<std::int64_t>(std::ceil(at(upperPlane) / step));
            }
          }
          else if (dz < 0)
          {
            if (std::isfinite(upperPlane))
            {
              first = static_cast<std::int64_t>(std::floor(at(upperPlane) / step)) + 1;
            }
            if (std::isfinite(firstPlane))
            {
              end = static_cast<std::int64_t>(std::floor(at(firstPlane) / step)) + 1;
            }
          }
          else if (!(oz >= firstPlane && oz < upperPlane))
          {
            end = first; // the ray runs inside another piece's slab
          }
          const std::size_t p = static_cast<std::size_t>(j) * W + i;
          window[2 * p] = first;
          window[2 * p + 1] = end;
        }
      }
    });
}

} // namespace vtkparc
