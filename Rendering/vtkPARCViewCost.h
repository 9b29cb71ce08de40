// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   vtkPARCViewCost.h
 * @brief  The work of a view per slab, estimated before casting, in plain C++.
 *
 * Cube counts balance cubes, not the work of a frame: a slab seen edge-on costs more samples
 * than one seen face-on, a slab off screen costs nothing. The work of the fast integrator is,
 * to first order, its samples: every ray samples at t = k SampleDistance inside the non-empty
 * cubes it crosses. In the variables (pixel u, pixel v, t) a region's samples are its volume
 * over the sample distance, so a non-empty cube of index volume V holds about
 * V |det d(u, v, t)/dx| / SampleDistance samples: the projected area times the depth, per
 * cube, from the camera's projection at the cube's centre, cut to the viewport. One pass over
 * the non-empty cubes, no rays, and no aliasing (a coarse grid of rays over- or under-counts
 * whole slabs seen edge-on). Early termination is left out: it depends on the opacity in front
 * of a slab, which a rank does not hold, and on the partition itself (every piece starts its
 * rays transparent); the MEASURED cost model corrects for it from the last frame
 * (ScaleToMeasured). Opaque geometry that ends rays early is not seen either.
 *
 * A rank estimates its own slabs only (its occupancy); the sum over the ranks is the whole
 * volume's estimate, as for the cube counts.
 */
#ifndef vtkPARCViewCost_h
#define vtkPARCViewCost_h

#include "vtkPARCRenderingModule.h" // for export macro

#include "vtkPARCRayGeometry.h"    // for RayGeometry, ClipPlane
#include "vtkPARCScanConversion.h" // for Occupancy
#include "vtkPARCSlabPartition.h"  // for PartitionMethod

#include <vector>

namespace vtkparc
{
struct VTKPARCRENDERING_EXPORT ViewCostOptions
{
  double SampleDistance = 1; ///< world units between samples along a ray
  int Axis = 2;              ///< the slab axis
  int FirstSlab = 0;         ///< the whole lattice's slab of the occupancy's first cube slab
  int NumberOfSlabs = 0;     ///< of the whole lattice: the length of the result
  std::vector<ClipPlane> ClippingPlanes; ///< index space, as the cast uses them
};

/**
 * Estimated samples per slab of the whole lattice (zero outside the occupancy's slabs) for
 * the rays of `geometry` (prepared). `occupancy`
 * lives in the geometry's index space (its Origin says where). Throws std::invalid_argument
 * for a sample distance that is not positive and finite or slabs that do not fit.
 */
VTKPARCRENDERING_EXPORT std::vector<double> EstimateSlabSamples(
  const Occupancy& occupancy, const RayGeometry& geometry, const ViewCostOptions& options);

/**
 * The MEASURED correction: `estimate` (per slab, this rank's slabs [first, end) non-zero)
 * scaled so that its sum over [first, end) equals `measured`, the samples this rank's cast
 * really took. Where the estimate is zero but work was measured, it is spread evenly over the
 * slabs. Other slabs are left at zero.
 */
VTKPARCRENDERING_EXPORT std::vector<double> ScaleToMeasured(
  const std::vector<double>& estimate, int first, int end, double measured);

/// Per piece, how many slabs of `to` it did not hold in `from` (what it must read to move).
VTKPARCRENDERING_EXPORT std::vector<int> NewSlabsPerPiece(
  const std::vector<int>& from, const std::vector<int>& to);

/// Whether to move from one partition to another, and what it would gain and cost.
struct VTKPARCRENDERING_EXPORT RebalancePlan
{
  bool Rebalance = false;
  std::vector<int> Cuts; ///< the partition the costs ask for
  double CurrentMax = 0; ///< the largest piece cost of the current partition
  double NewMax = 0;     ///< that of the new one
  int MostNewSlabs = 0;  ///< the largest number of slabs one piece must read
  int NewSlabs = 0;      ///< slabs read over all pieces
};

/**
 * Hysteresis for re-balancing across frames. `costs` are the summed per-slab costs every rank
 * holds (so every rank decides alike), `current` the partition in use. Move only when the new
 * partition's largest piece is at least `threshold` (relative) below the current one's, and,
 * when the rates are known (> 0), when the time it saves over `horizon` frames,
 * (CurrentMax - NewMax) msPerCost horizon, beats the time of the move, MostNewSlabs msPerSlab
 * (the pieces read in parallel; the slowest sets the time).
 */
VTKPARCRENDERING_EXPORT RebalancePlan PlanRebalance(const std::vector<double>& costs,
  const std::vector<int>& current, PartitionMethod method, double threshold, double msPerCost,
  double msPerSlab, double horizon);

} // namespace vtkparc

#endif
