// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkPARCCubeFilter
 * @brief   The non-empty PARC cubes of a scalar volume.
 *
 * Polygon assisted ray casting (PARC) cuts a volume into small axis-aligned cubes and
 * renders only those a visible value can lie in. This filter computes them. The lattice is
 * set either by `Level` L (each axis's cells cut into 2^L cubes of ceil(cells / 2^L) cells;
 * cube i spans samples [i c, min((i+1) c, dims-1)], neighbours share their boundary samples,
 * cubes past the end are absent) or by an explicit `CubeSize` in cells.
 *
 * A cube is non-empty iff the [min, max] of its samples meets the visible set: the inclusive
 * range [LowThreshold, HighThreshold], or, with UseOpacityFunction, the set where the scalar
 * opacity function is > 0 (computed exactly from its nodes, not by sampling). Testing the
 * sample range rather than "some sample is inside" is what makes the set conservative for the
 * trilinear interpolant, which takes every value between a cell's extreme samples. NaN
 * samples are ignored; a cube of only NaN is empty; +-inf are ordinary values.
 *
 * The per-cube ranges are computed in one threaded pass over the voxels (vtkSMPTools) and
 * kept: changing the thresholds or the transfer function re-classifies the cubes without
 * reading a voxel again.
 *
 * Output: the non-empty cubes as axis-aligned boxes in world coordinates (outward-facing
 * quads, 8 points per cube; with BoundaryFacesOnly, only faces not shared with another
 * non-empty cube, which is what a depth-buffer scan conversion needs). Cell data "CubeIndex"
 * holds the cube's flat lattice index (x fastest). Field data: "SlabCountsX/Y/Z" (non-empty
 * cubes per cube slab along each axis), "CubeDimensions", "CubeSize", "WholeExtent" and
 * "NumberOfNonEmptyCubes".
 *
 * Pieces: the lattice is anchored to the whole extent, so it is the same on every rank.
 * Piece p of P owns the cube slabs [p m / P, (p+1) m / P) along z (m cube slabs) and asks its
 * input for exactly the samples those cubes cover. Each cube is counted by one piece, so the
 * slab counts of all pieces sum to those of the whole volume.
 *
 * @sa vtkSlabBalancer
 */
#ifndef vtkPARCCubeFilter_h
#define vtkPARCCubeFilter_h

#include "vtkPARCFiltersModule.h" // for export macro
#include "vtkPolyDataAlgorithm.h"

class vtkIdTypeArray;
class vtkImageData;
class vtkPiecewiseFunction;

class VTKPARCFILTERS_EXPORT vtkPARCCubeFilter : public vtkPolyDataAlgorithm
{
public:
  static vtkPARCCubeFilter* New();
  vtkTypeMacro(vtkPARCCubeFilter, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /**
   * Lattice level L >= 0: 2^L cubes of ceil(cells / 2^L) cells along each axis. Default 4.
   * Ignored when CubeSize is set.
   */
  vtkSetClampMacro(Level, int, 0, 30);
  vtkGetMacro(Level, int);
  ///@}

  ///@{
  /**
   * Cells per cube along x, y, z. Default (0, 0, 0): use Level. Set all three >= 1 to use an
   * explicit size (useful when the sides of the volume differ a lot).
   */
  vtkSetVector3Macro(CubeSize, int);
  vtkGetVector3Macro(CubeSize, int);
  ///@}

  ///@{
  /**
   * Lower end of the visible range [LowThreshold, HighThreshold], inclusive. Default: the
   * lowest double, so every cube with a non-NaN sample is non-empty. Used when
   * UseOpacityFunction is off.
   */
  vtkSetMacro(LowThreshold, double);
  vtkGetMacro(LowThreshold, double);
  ///@}

  ///@{
  /// Upper end of the visible range, inclusive. Default: the largest double.
  vtkSetMacro(HighThreshold, double);
  vtkGetMacro(HighThreshold, double);
  ///@}

  ///@{
  /**
   * Classify with the scalar opacity transfer function instead of the thresholds: a cube is
   * non-empty iff the function is > 0 somewhere on its [min, max]. Default off.
   */
  vtkSetMacro(UseOpacityFunction, bool);
  vtkGetMacro(UseOpacityFunction, bool);
  vtkBooleanMacro(UseOpacityFunction, bool);
  ///@}

  ///@{
  /**
   * The scalar opacity function (e.g. vtkVolumeProperty::GetScalarOpacity()). Its changes
   * re-execute the filter (they are part of this filter's MTime) but only re-classify.
   */
  void SetOpacityFunction(vtkPiecewiseFunction* function);
  vtkGetObjectMacro(OpacityFunction, vtkPiecewiseFunction);
  ///@}

  ///@{
  /**
   * Emit only the faces of non-empty cubes that do not touch another non-empty cube.
   * Default off (every non-empty cube is a closed box).
   */
  vtkSetMacro(BoundaryFacesOnly, bool);
  vtkGetMacro(BoundaryFacesOnly, bool);
  vtkBooleanMacro(BoundaryFacesOnly, bool);
  ///@}

  /// Non-empty cubes this piece owns, after the last update.
  vtkIdType GetNumberOfNonEmptyCubes() const { return this->NumberOfNonEmptyCubes; }

  /**
   * Non-empty cubes per cube slab along `axis` (0, 1, 2) after the last update; length =
   * cubes along that axis. nullptr for a bad axis or before an update.
   */
  vtkIdTypeArray* GetSlabCounts(int axis);

  /// Cubes along each axis of the lattice used by the last update.
  void GetCubeDimensions(int dims[3]) const;

  /// Cells per cube along each axis of the lattice used by the last update.
  void GetCubeSizeInUse(int size[3]) const;

  /**
   * The per-cube value ranges as an image at cube resolution (one point per cube, x
   * fastest): point arrays "CubeMinimum", "CubeMaximum" (double; +inf/-inf where the cube
   * holds no value or belongs to another piece) and "NonEmpty" (unsigned char). Origin is
   * the whole extent's first sample, spacing CubeSize times the input spacing. Built on
   * first use after each update from the cached ranges and owned by the filter; nullptr
   * before an update.
   */
  vtkImageData* GetCubeRangeImage();

  vtkMTimeType GetMTime() override;

protected:
  vtkPARCCubeFilter();
  ~vtkPARCCubeFilter() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestUpdateExtent(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  int Level = 4;
  int CubeSize[3] = { 0, 0, 0 };
  double LowThreshold;
  double HighThreshold;
  bool UseOpacityFunction = false;
  bool BoundaryFacesOnly = false;
  vtkPiecewiseFunction* OpacityFunction = nullptr;
  vtkIdType NumberOfNonEmptyCubes = 0;

private:
  vtkPARCCubeFilter(const vtkPARCCubeFilter&) = delete;
  void operator=(const vtkPARCCubeFilter&) = delete;

  class vtkInternals;
  vtkInternals* Internals;
};

#endif
