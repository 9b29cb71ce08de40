// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   vtkPARCReferenceIntegrator.h
 * @brief  The reference integrator the tests compare the fast path against.
 *
 * It shares nothing with the fast integrator but the ray geometry and the volume's layout:
 * no tables, no skipping, no float, so an error in either shows up as a difference.
 */
#ifndef vtkPARCReferenceIntegrator_h
#define vtkPARCReferenceIntegrator_h

#include "vtkPARCRenderingModule.h" // for export macro

#include "vtkPARCRayGeometry.h" // for RayGeometry
#include "vtkPARCSampling.h"    // for VolumeSamples, ShadingParameters

#include <cmath>
#include <functional>
#include <vector>

namespace vtkparc
{
/**
 * The reference integrator, independent of the fast path: double precision, a fixed step of
 * `step` world units from each ray's origin, exact transfer functions (the callbacks evaluate
 * the user's functions themselves), trilinear interpolation of samples and of central
 * difference gradients, no skipping and no early termination. Slow and plain on purpose.
 *
 * Non-finite voxels, as the fast path treats them: a trilinear sample of a cell with a NaN or
 * infinite corner, or a nearest sample of a NaN voxel, has no value and is transparent; a
 * nearest sample of an infinite voxel is clamped into [ScalarMin, ScalarMax]. A gradient
 * component that is not finite is 0. Shaded colour is clamped to [0, 1].
 */
struct ReferenceFunctions
{
  std::function<double(double)> Opacity;
  std::function<void(double, double[3])> Color;
  std::function<double(double)> GradientOpacity; ///< empty: off
  double OpacityUnitDistance = 1;
  /// Sample values are clamped into [ScalarMin, ScalarMax] before the functions see them (the
  /// fast path's table range: only an infinite sample lies outside it).
  double ScalarMin = -HUGE_VAL, ScalarMax = HUGE_VAL;
  /// Gradients no longer than this (world units) have no normal (see MinimumNormalGradient).
  double MinimumNormalGradient = 0;
};

/// `clippingPlanes` (index space, see CastOptions::ClippingPlanes): only samples inside all.
template <typename T>
void ReferenceCast(const VolumeSamples<T>& volume, const ReferenceFunctions& functions,
  const ShadingParameters& shading, const RayGeometry& geometry, double step,
  const float* maxDistance, std::vector<float>& rgba,
  const std::vector<ClipPlane>& clippingPlanes = std::vector<ClipPlane>());

} // namespace vtkparc

#endif
