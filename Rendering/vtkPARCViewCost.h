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
 * whole slabs seen edge-on). EstimateSlabSamples leaves early termination out: it depends on
 * the opacity in front of a slab, which a rank does not hold, and on the partition itself
 * (every piece starts its rays transparent); the MEASURED cost model corrects for it from the
 * last frame (ScaleToMeasured), and the TERMINATION cost model estimates it (SlabImages: per
 * slab and coarse pixel what any partition's walk needs, exchanged among the ranks). Opaque
 * geometry that ends rays early is not seen either.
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

#include <algorithm>
#include <cstdint>
#include <functional>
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
 * Early ray termination in the estimate (the TERMINATION cost model). A rank's rays start
 * transparent at the front of its piece and stop once their opacity reaches the termination
 * opacity: the samples a piece takes depend on the opacity in front of each sample within the
 * piece, so on the partition itself. What the estimate keeps per slab and coarse pixel is
 * enough to evaluate any partition: the samples of the slab's non-empty cubes there, which of
 * the pixel's SubRays x SubRays sub-rays cross them (the coverage: a sub-ray's centre in a
 * cube's footprint), their optical depth along those rays (mean per covering ray) and, for
 * Knots levels of optical depth, the samples taken until the covering rays' optical depth
 * within the slab reaches it (the cubes splatted front to back within the slab). A piece's
 * cost is then, per coarse pixel, a walk over its slabs front to back, each slab's covering
 * sub-rays entering it with the optical depth the piece's earlier slabs left on them
 * (TerminatedSlabCosts). The coverage is what keeps slabs seen edge-on apart: there a coarse
 * pixel's rays cross different slabs, and each starts transparent. Within a slab, pixel and
 * sub-ray the rays are taken alike, and the samples between two levels linear in optical
 * depth.
 */
struct VTKPARCRENDERING_EXPORT SlabImages
{
  static constexpr int Knots = 4;            ///< levels of optical depth, Depth k / Knots, k >= 1
  static constexpr int SubRays = 4;          ///< sub-rays per coarse pixel along each image axis
  static constexpr int Coverage = 2 + Knots; ///< the index of the sub-ray mask in Values
  static constexpr int Values = 3 + Knots;   ///< per slab and pixel: samples, depth, knots, mask
  int NumberOfSlabs = 0;
  int Width = 0, Height = 0; ///< the coarse image
  /// The optical depth at which a ray stops: -ln(1 - termination opacity) (infinite: never).
  double Depth = 0;
  /// Values per pixel (pixel-major), then slab: samples, optical depth per covering ray,
  /// samples at each level (the slab's samples where the level is not reached), and the
  /// sub-rays that cross the slab's cubes (bit x + SubRays y, an integer below 2^16 held
  /// exactly; 0 where the slab has no samples in the pixel).
  std::vector<float> Data;
  /// Per pixel, +1 where its rays cross the slabs in increasing order, -1 in decreasing order.
  std::vector<float> Direction;
};

/**
 * Per non-empty cube the mean over its samples of -ln(1 - alpha) / unitDistance, alpha the
 * scalar opacity at the sample's value (alpha clamped below 1): the optical depth per world
 * unit of the cube's voxels, written into `out` (one value per cube of the lattice, sized by
 * the caller) for the cube slabs [firstSlab, endSlab) along `axis`; zero for their empty cubes.
 * `depth(i)` gives that of the voxel at linear index i of a volume of `dims`; `occupancy`'s
 * lattice and origin place the cubes. Every other sample along each axis (and the last) stands
 * for the cube: a quarter to an eighth of the voxels, for an estimate whose pixels are coarser
 * than a cube anyway. A cube's value reads only its own samples, so a piece that keeps cubes
 * keeps their values (CarryCubeValues).
 */
template <typename Depth>
void CubeOpticalDensity(const Occupancy& occupancy, const int dims[3], Depth depth, int axis,
  int firstSlab, int endSlab, std::vector<float>& out)
{
  const CubeLattice& L = occupancy.Lattice;
  if (occupancy.NonEmpty.size() != static_cast<std::size_t>(L.GetNumberOfCubes()) ||
    out.size() != occupancy.NonEmpty.size())
  {
    return;
  }
  int begin[3] = { 0, 0, 0 }, end[3] = { L.CubeDims[0], L.CubeDims[1], L.CubeDims[2] };
  begin[axis] = std::max(0, firstSlab);
  end[axis] = std::min(end[axis], endSlab);
  for (int k = begin[2]; k < end[2]; ++k)
  {
    for (int j = begin[1]; j < end[1]; ++j)
    {
      for (int i = begin[0]; i < end[0]; ++i)
      {
        const std::int64_t c = L.CubeIndex(i, j, k);
        if (!occupancy.NonEmpty[c])
        {
          out[c] = 0.0f;
          continue;
        }
        int lo[3], hi[3];
        const int idx[3] = { i, j, k };
        for (int a = 0; a < 3; ++a)
        {
          lo[a] = std::max(0, occupancy.Origin[a] + L.FirstSample(a, idx[a]));
          hi[a] = std::min(dims[a] - 1, occupancy.Origin[a] + L.LastSample(a, idx[a]));
        }
        double sum = 0;
        std::int64_t n = 0;
        auto next = [](int v, int last) { return v < last && v + 2 > last ? last : v + 2; };
        for (int z = lo[2]; z <= hi[2]; z = next(z, hi[2]))
        {
          for (int y = lo[1]; y <= hi[1]; y = next(y, hi[1]))
          {
            for (int x = lo[0]; x <= hi[0]; x = next(x, hi[0]), ++n)
            {
              sum += depth(x +
                static_cast<std::int64_t>(dims[0]) * (y + static_cast<std::int64_t>(dims[1]) * z));
            }
          }
        }
        out[c] = n > 0 ? static_cast<float>(sum / n) : 0.0f;
      }
    }
  }
}

/**
 * The slab images (SlabImages) of this rank's slabs for the rays of `geometry`: each
 * non-empty cube's samples (as EstimateSlabSamples counts them) spread over the coarse pixels
 * its projection covers (and its sub-rays), its optical depth `density` (per world unit, per
 * cube: from CubeOpticalDensity) times the samples per covering ray times the sample
 * distance. `coarse`: the coarse image's width and height (at most the image's).
 * `terminationOpacity` >= 1 or `termination` false: rays never stop.
 */
VTKPARCRENDERING_EXPORT SlabImages EstimateSlabImages(const Occupancy& occupancy,
  const std::vector<float>& density, const RayGeometry& geometry, const ViewCostOptions& options,
  int coarse, bool termination, double terminationOpacity);

/// EstimateSlabImages into `images`, whose storage is reused (a frame's images are megabytes,
/// which a fresh allocation would take from the system, page by page, every frame).
VTKPARCRENDERING_EXPORT void EstimateSlabImages(const Occupancy& occupancy,
  const std::vector<float>& density, const RayGeometry& geometry, const ViewCostOptions& options,
  int coarse, bool termination, double terminationOpacity, SlabImages& images);

/**
 * Per slab, the samples the slab's rays take when the slabs are cut into pieces at `cuts`
 * (every piece's rays start transparent at its front and stop at the images' Depth). Their sum
 * over a piece is its estimated cost. With `stride` > 1, only the coarse pixels q with
 * q % stride == `offset` are walked: one rank's share when the ranks split the walk (a pixel's
 * walk needs only that pixel's values); the shares of offsets 0 .. stride - 1 sum to the whole
 * (up to the order of the additions).
 */
VTKPARCRENDERING_EXPORT std::vector<double> TerminatedSlabCosts(
  const SlabImages& images, const std::vector<int>& cuts, int offset = 0, int stride = 1);

/**
 * The ranks' exchange of slab images (each rank estimates its own slabs [first, end); the walk
 * of pixel share `offset` of `stride`, as TerminatedSlabCosts takes it, needs that share's
 * values of every slab). A message from the owner of slabs [first, end) to the walker of
 * share `offset`: per pixel q of the share (q % stride == offset, in order), its ray direction
 * and its values of those slabs. PixelShareLength: the message's floats, for `pixels` coarse
 * pixels and `slabs` slabs (end - first); PackPixelShare writes it and returns the end of what
 * it wrote; UnpackPixelShare puts one into `images` (sized for every slab) and returns the end
 * of what it read: the values into the slabs [first, end) of the share's pixels, each
 * direction the larger of the one held and the one sent (so that every rank takes the same
 * from the same messages, whatever their rounding; set a share's directions to -1 before the
 * first message). Throws std::invalid_argument for a share that does not exist or slabs that
 * are not the images'.
 */
VTKPARCRENDERING_EXPORT std::size_t PixelShareLength(
  std::size_t pixels, int slabs, int offset, int stride);
VTKPARCRENDERING_EXPORT float* PackPixelShare(
  const SlabImages& images, int first, int end, int offset, int stride, float* out);
VTKPARCRENDERING_EXPORT const float* UnpackPixelShare(
  const float* in, int first, int end, int offset, int stride, SlabImages& images);

/**
 * The terminated slab costs of a partition, given its cuts: TerminatedSlabCosts of one set of
 * slab images, or the sum over ranks of each rank's share. The partitioning below calls it in
 * the same order on every rank that reaches it with the same costs, so it may be collective.
 */
using TerminatedCostFunction = std::function<std::vector<double>(const std::vector<int>& cuts)>;

/**
 * A partition for the terminated costs, which depend on the partition: starting from
 * `start`, partition (`method`) the slab costs that the last partition gives, a few times,
 * and keep the partition whose largest terminated piece cost is least (ties: the earlier).
 * Returns that partition with its terminated piece costs.
 */
VTKPARCRENDERING_EXPORT SlabPartition PartitionTerminated(const TerminatedCostFunction& costs,
  const std::vector<int>& start, PartitionMethod method, int iterations = 4);

/// PartitionTerminated over the slab costs of `images` (TerminatedSlabCosts).
VTKPARCRENDERING_EXPORT SlabPartition PartitionTerminated(const SlabImages& images,
  const std::vector<int>& start, PartitionMethod method, int iterations = 4);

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
  /// (PlanTerminatedRebalance) The terminated slab costs of the partition the plan leaves in
  /// use: Cuts where it re-balances, the current partition where it does not.
  std::vector<double> SlabCosts;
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

/// PlanRebalance for the terminated costs `costs` (PartitionTerminated from `current`).
VTKPARCRENDERING_EXPORT RebalancePlan PlanTerminatedRebalance(const TerminatedCostFunction& costs,
  const std::vector<int>& current, PartitionMethod method, double threshold, double msPerCost,
  double msPerSlab, double horizon);

/// PlanTerminatedRebalance over the slab costs of `images` (TerminatedSlabCosts).
VTKPARCRENDERING_EXPORT RebalancePlan PlanTerminatedRebalance(const SlabImages& images,
  const std::vector<int>& current, PartitionMethod method, double threshold, double msPerCost,
  double msPerSlab, double horizon);

} // namespace vtkparc

#endif
