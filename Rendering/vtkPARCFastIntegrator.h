// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   vtkPARCFastIntegrator.h
 * @brief  The fast front-to-back integrator: rays bounded by the scan-converted ray bounds,
 *         walking the cube lattice and sampling only the non-empty cubes, in float, with early
 *         termination.
 *
 * This is what the mapper calls every frame; vtkPARCReferenceIntegrator.h is the slow,
 * independent integrator the tests hold it against.
 */
#ifndef vtkPARCFastIntegrator_h
#define vtkPARCFastIntegrator_h

#include "vtkPARCRenderingModule.h" // for export macro

#include "vtkPARCRayGeometry.h"    // for RayGeometry
#include "vtkPARCSampling.h"       // for VolumeSamples, ClassificationTables, ShadingParameters
#include "vtkPARCScanConversion.h" // for Occupancy, RayBounds

#include <array>
#include <cstdint>
#include <vector>

namespace vtkparc
{
struct PreIntegrationTable;

struct VTKPARCRENDERING_EXPORT CastOptions
{
  double SampleDistance = 1.0; ///< world units
  /// Stop a ray once its opacity reaches this; 1 - this bounds the error per channel.
  double EarlyTerminationOpacity = 0.999;
  bool SkipEmptySpace = true; ///< use the PARC bounds and the cube walk
  bool EarlyTermination = true;
  /// Index-space box to sample in (inclusive); defaults to the whole volume when empty.
  std::array<double, 6> Bounds{ { 0, -1, 0, -1, 0, -1 } };
  /**
   * Optional, 2 per pixel: the sample indices [first, end) this caster owns along each ray.
   * Pieces of a volume that share a plane compute these from the same world rays and plane,
   * so every sample on the plane is taken by exactly one of them.
   */
  const std::int64_t* SampleWindow = nullptr;
  /**
   * Clipping planes (and cropping), in index space: only samples inside every plane are
   * taken. Each ray's interval is clipped against them once, before its samples.
   */
  std::vector<ClipPlane> ClippingPlanes;
  /**
   * Cast with the baseline instruction set even where the CPU has AVX2 (the casting loop is
   * compiled for both and picked by the CPU). The pictures are the same bit for bit; this is
   * for the test that shows it, and for measuring what AVX2 buys.
   */
  bool BaselineInstructionsOnly = false;
  /**
   * Where the cell mask is used (see vtkPARCCellMask.h), rays march through non-empty cubes
   * a chunk of sample positions at a time, the mask dropping the positions in empty cells, and
   * use the cube walk only to pass empty cubes (from where each chunk ends): a cube visit cost
   * more than the positions it let the ray skip (with the change, callgrind at 256^2 on curated
   * and seeded random scenes: 4-12% fewer instructions at step 0.5, 21-32% at step 2; a hollow
   * shell is why empty cubes are still walked at fine steps). The samples taken are the same
   * (a cell of an empty cube has a clear bit), so the picture is the same bit for bit; only
   * the positions visited (and the time) differ. False: the walk visits every cube (for the
   * test that compares both).
   */
  bool MarchRuns = true;
  /**
   * Optional: pre-integrated classification (vtkPARCPreIntegration.h) with this table, built
   * from the same ClassificationTables for half of SampleDistance (each segment is composited
   * in two halves: vtkPARCPreIntegratedRay.h); null: the plain integrator. Each segment between
   * consecutive samples is composited, owned by its back sample, and reads the two samples
   * before it (so under a SampleWindow the segment that crosses the window's first plane is
   * this caster's, and those samples must lie in the volume it is given: a ghost layer at
   * least two steps deep).
   * The cell mask is not used: its bits hold per sample, not along a segment.
   */
  const PreIntegrationTable* PreIntegration = nullptr;
};

struct VTKPARCRENDERING_EXPORT CastStatistics
{
  std::int64_t Rays = 0;           ///< rays that reached the volume
  std::int64_t Samples = 0;        ///< samples interpolated (and classified)
  std::int64_t VisibleSamples = 0; ///< samples with opacity > 0
  std::int64_t EarlyTerminated = 0;
  /// Sample positions the rays visited: Samples plus those the cell mask dropped unread.
  std::int64_t SamplePositions = 0;
};

/**
 * Cast every ray of `geometry` front to back. `rgba` gets premultiplied float colour (4 per
 * pixel), `depth` the distance of the first sample with opacity > 0 (+inf where none).
 * `maxDistance` (optional, per pixel) ends rays at opaque geometry. `bounds` may be null when
 * skipping is off.
 */
template <typename T>
void CastRays(const VolumeSamples<T>& volume, const ClassificationTables& tables,
  const ShadingParameters& shading, const Occupancy& occupancy, const RayBounds* bounds,
  const RayGeometry& geometry, const CastOptions& options, const float* maxDistance,
  std::vector<float>& rgba, std::vector<float>& depth, CastStatistics& statistics);

class BrickSampling;

/**
 * CastRays of the float samples a sparse brick store holds (vtkPARCBrickSampling.h) without a
 * dense copy: the same picture, bit for bit, and the same counts, as CastRays of the dense
 * samples over the same box with the plain integrator and gradients at the samples.
 * `volume` gives the box's index space (Dims must be bricks.GetDims()), Spacing, Linear and
 * GradientUnit; its Data and Gradient are not used (gradients are computed at the samples,
 * from the bricks). The occupancy's cell mask is not used (it is built from dense samples).
 * Pre-integration is not available here (std::invalid_argument): PreIntegratedRay samples
 * through the dense Sampler.
 */
VTKPARCRENDERING_EXPORT void CastRaysSparse(const BrickSampling& bricks,
  const VolumeSamples<float>& volume, const ClassificationTables& tables,
  const ShadingParameters& shading, const Occupancy& occupancy, const RayBounds* bounds,
  const RayGeometry& geometry, const CastOptions& options, const float* maxDistance,
  std::vector<float>& rgba, std::vector<float>& depth, CastStatistics& statistics);

} // namespace vtkparc

#endif
