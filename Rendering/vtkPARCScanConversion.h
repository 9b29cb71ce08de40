// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   vtkPARCScanConversion.h
 * @brief  The first, coarse bound on every ray: the occupancy of the cube lattice, the boundary
 *         faces of its non-empty cubes, and their scan conversion into per-pixel [front, back]
 *         distances.
 *
 * Apart from the integrators because it is a whole-image pass of its own (once per frame,
 * threaded over faces and row bands), and because its result is what the fast integrator
 * trusts never to clip a visible sample.
 */
#ifndef vtkPARCScanConversion_h
#define vtkPARCScanConversion_h

#include "vtkPARCRenderingModule.h" // for export macro

#include "vtkPARCCellMask.h"    // for CellMask
#include "vtkPARCCubeGrid.h"    // for CubeLattice
#include "vtkPARCRayGeometry.h" // for RayGeometry

#include <array>
#include <cstdint>
#include <utility>
#include <vector>

namespace vtkparc
{
/// Per-pixel [front, back] world distances from the scan-converted non-empty cubes.
struct VTKPARCRENDERING_EXPORT RayBounds
{
  int Width = 0, Height = 0;
  std::vector<float> Front, Back; ///< Front > Back: the ray meets no non-empty cube
  /// Bounding rectangle of pixels with a non-empty span: [x0, x1) x [y0, y1).
  int X0 = 0, X1 = 0, Y0 = 0, Y1 = 0;
};

/**
 * Boundary faces (vtkparc::BoundaryFaces) of `Count` x `Rows` neighbouring cubes along the
 * face's in-plane axes ((axis + 1) % 3, then (axis + 2) % 3), merged into one rectangle: the
 * same plane and the same pixels, projected and set up once, and each pixel row of it walked
 * once (the faces are small on screen, so a row's set-up is much of their cost).
 */
struct FaceStrip
{
  std::int64_t Cube; ///< the first cube (CubeLattice::CubeIndex)
  int Side;          ///< 0..5 as -x, +x, -y, +y, -z, +z
  int Count;         ///< cubes along (Side / 2 + 1) % 3
  int Rows = 1;      ///< cubes along (Side / 2 + 2) % 3
};

/// The occupancy of the cube lattice: what the ray walk consults.
struct VTKPARCRENDERING_EXPORT Occupancy
{
  CubeLattice Lattice;
  /**
   * Where the lattice's sample 0 lies in the caster's index space. A rank's piece is
   * anchored at the whole extent's lattice, and its input starts one ghost sample before it.
   */
  std::array<int, 3> Origin{ { 0, 0, 0 } };
  std::vector<std::uint8_t> NonEmpty;
  /// Boundary faces of the non-empty cubes, merged into rectangles, ordered by first cube and
  /// side.
  std::vector<FaceStrip> Faces;
  /**
   * The second level, inside the non-empty cubes (see vtkPARCCellMask.h): one bit per
   * interpolation cell of the caster's input. Empty: no second level (every sample of a
   * non-empty cube is interpolated).
   */
  CellMask Cells;
  /// Recompute Faces from NonEmpty with vtkparc::BoundaryFaceMask, the rule the cube filter's
  /// box output (BoundaryFacesOnly) shares.
  void BuildFaces();
};

/**
 * Scan-convert the boundary faces into per-pixel front/back distances. Pixels are covered
 * conservatively (edges widened by a small epsilon), and the distance at a covered pixel is the
 * exact intersection of its ray with the face's plane, so no ray is ever clipped short. Faces
 * are clipped to the half space in front of a perspective eye; an eye in or next to a
 * non-empty cube starts every ray at distance 0.
 */
VTKPARCRENDERING_EXPORT void ScanConvert(
  const Occupancy& occupancy, const RayGeometry& geometry, RayBounds& bounds);

} // namespace vtkparc

#endif
