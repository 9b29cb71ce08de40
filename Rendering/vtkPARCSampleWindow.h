// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   vtkPARCSampleWindow.h
 * @brief  Which samples along each ray a rank owns, so that pieces sharing a plane take each
 *         sample on it exactly once.
 */
#ifndef vtkPARCSampleWindow_h
#define vtkPARCSampleWindow_h

#include "vtkPARCRenderingModule.h" // for export macro

#include "vtkPARCRayGeometry.h" // for RayGeometry

#include <cstdint>
#include <vector>

namespace vtkparc
{
/**
 * For every pixel of `geometry`, the sample indices [first, end) (two entries per pixel, row
 * by row) whose samples t = k `step` along the pixel's world ray satisfy
 * firstPlane <= z(t) < upperPlane, where z is the whole-extent index along the slab axis:
 * z(x) = planeRow[0..2] . x + planeRow[3] (that row of whole-index-from-world). A plane at
 * -inf or +inf bounds nothing. Every rank computes its window from the same world rays and the
 * same planes in whole-extent index space, so neighbours split the samples on their shared
 * plane without a gap or an overlap (the lower plane is the upper piece's).
 */
VTKPARCRENDERING_EXPORT void ComputeSampleWindow(const RayGeometry& geometry,
  const double planeRow[4], double firstPlane, double upperPlane, double step,
  std::vector<std::int64_t>& windows);

} // namespace vtkparc

#endif
