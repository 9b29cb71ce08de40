// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   vtkPARCSparseCubes.h
 * @brief  PARC cube ranges straight from an OpenVDB tree, without densifying it; plain C++.
 *
 * A VDB tree already partitions space: leaf nodes (8^3 voxels, each voxel active or not),
 * tiles at the internal levels and at the root (one value for a whole 8^3 .. 4096^3 block,
 * active or not), and, outside every root entry, the background value. Each of those is
 * applied to the cubes of the lattice it touches, so a cube's [min, max] is exactly the
 * [min, max] of the samples the dense grid would hold over the same box (the one-pass dense
 * reduction, vtkparc::ComputeCubeRanges, gives the same numbers). Inactive space is not
 * assumed empty: it holds the background (or an inactive tile's value, e.g. the -background
 * inside a level set) and is classified like any value, so a transfer function that makes the
 * background visible makes those cubes non-empty.
 *
 * The work grows with the number of leaves and tiles, not with the bounding box: a tile of
 * 128^3 voxels is one update of the cubes it covers. Private to PARC::IO (it includes
 * OpenVDB): not wrapped, not installed.
 */
#ifndef vtkPARCSparseCubes_h
#define vtkPARCSparseCubes_h

#include "vtkPARCBrickStore.h"
#include "vtkPARCCubeGrid.h"

#include <openvdb/openvdb.h>

namespace vtkparc
{
/**
 * Per-cube [min, max] over the samples of `samples` (an inclusive index-space box; lattice
 * sample 0 is samples.min(), and lattice.SampleDims must equal samples.dim()) of `tree`.
 * NaN values are ignored, as in the dense reduction. Instantiated for openvdb::FloatTree and
 * openvdb::DoubleTree. Throws std::invalid_argument when the lattice does not match the box.
 */
template <typename TreeT>
void ComputeSparseCubeRanges(const TreeT& tree, const openvdb::CoordBBox& samples,
  const CubeLattice& lattice, CubeRanges& ranges);

/**
 * Build the sparse brick store of `tree` over `samples` (as ComputeSparseCubeRanges: lattice
 * sample 0 is samples.min()). A cube whose samples and apron all lie outside leaf nodes and
 * share one value (one tile, or the background) is uniform; any other cube is varying and gets
 * a brick, densified from the tree through an accessor, if `load` is null or load[cube] != 0
 * (e.g. the NonEmpty flags of a classification: empty cubes are never sampled), else it is
 * NotLoaded. Values are stored as float (a double grid is rounded to float). Instantiated for
 * openvdb::FloatTree and openvdb::DoubleTree. Throws std::invalid_argument when the lattice
 * does not match the box, std::bad_alloc when the bricks do not fit.
 *
 * `release` (the same tree as `tree`, which the caller no longer needs, or null): each leaf
 * node is replaced by a background tile as soon as every brick that reads it is built (the
 * bricks are built plane of cubes by plane), and the freed memory is returned to the system, so
 * that at the peak the bricks are not held beside the whole tree. The tree's values then are
 * not the grid's any more.
 */
template <typename TreeT>
void BuildBrickStore(const TreeT& tree, const openvdb::CoordBBox& samples,
  const CubeLattice& lattice, int apron, const std::vector<std::uint8_t>* load, BrickStore& store,
  TreeT* release = nullptr);
} // namespace vtkparc

#endif
