// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkPARCOpenVDBReader
 * @brief   Reads a float or double scalar grid of an OpenVDB (.vdb) file as vtkImageData.
 *
 * RequestInformation opens the file and reads its grid descriptors and metadata, and of the
 * chosen grid the tree topology and one voxel (for its background value; a grid written without
 * OpenVDB's statistics is read whole, to count): the grid names and value types are then listed
 * (GetNumberOfGrids, GetGridNameByIndex, GetGridTypeByIndex; OpenVDB lists them by name), the
 * grid is chosen (GridName, default the first float or double grid), and WHOLE_EXTENT is the
 * grid's active-voxel bounding box in index space (index (i, j, k) is the VTK point (i, j, k) of
 * the extent). The grid's transform must be a scale and a translation along the axes (any linear
 * map without rotation or shear, positive scales): it becomes origin (the world position of
 * index 0) and spacing; any other transform is an error naming the map.
 *
 * RequestData honours UPDATE_EXTENT: only the requested sub-box is read from the file (OpenVDB
 * clips on read: leaves outside the box are skipped, not loaded) and densified, so under MPI
 * each rank holds only its slab. Inactive voxels inside the box get the value the tree gives
 * them (the background, or an inactive tile's value such as -background inside a level set).
 * The point scalars are a float or double array named after the grid.
 *
 * ComputeSparseCubeRanges is the sparse path's first step: the PARC cube ranges of the whole
 * grid straight from its tree (leaves, tiles, background), without densifying it.
 *
 * Bad input (no file name, a missing or unreadable file, not a VDB file, a truncated file, an
 * unknown grid name, a grid that is not float or double, a grid with no active voxels, a
 * transform that is not axis-aligned scale + translate, a box too large to allocate) is a
 * vtkErrorMacro naming the problem and the request fails. Files up to 64 MiB are parsed once
 * through a stream that stops at its end before OpenVDB reads them (OpenVDB 10's reader can
 * loop for hours on a damaged tile count). OpenVDB 10.0.1 itself is not safe on crafted files
 * (Benchmarks/results/fuzz_vdb.md): open only trusted ones.
 */
#ifndef vtkPARCOpenVDBReader_h
#define vtkPARCOpenVDBReader_h

#include "vtkImageAlgorithm.h"
#include "vtkPARCIOModule.h" // for export macro

#include <memory> // for std::unique_ptr

class vtkImageData;
class vtkPiecewiseFunction;
class vtkStringArray;
namespace vtkparc
{
class OpacitySupport;
}

class VTKPARCIO_EXPORT vtkPARCOpenVDBReader : public vtkImageAlgorithm
{
public:
  static vtkPARCOpenVDBReader* New();
  vtkTypeMacro(vtkPARCOpenVDBReader, vtkImageAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// The .vdb file to read.
  vtkSetStringMacro(FileName);
  vtkGetStringMacro(FileName);
  ///@}

  ///@{
  /// The grid to read, by name. Empty or null (the default): the first float or double grid.
  vtkSetStringMacro(GridName);
  vtkGetStringMacro(GridName);
  ///@}

  /// Number of grids in the file (valid after UpdateInformation; 0 when the file was bad).
  int GetNumberOfGrids() const;

  /// Name of grid `i` in file order (valid after UpdateInformation); null out of range.
  const char* GetGridNameByIndex(int i) const;

  /// Value type of grid `i` as OpenVDB names it ("float", "double", "vec3s", ...).
  const char* GetGridTypeByIndex(int i) const;

  /**
   * The names of the float and double grids, in GetGridNameByIndex order (the grids this reader
   * can read; ParaView's grid list). Valid after UpdateInformation; owned by the reader.
   */
  vtkStringArray* GetScalarGridNames();

  /// The grid read (GridName, or the default one), after UpdateInformation; null when none.
  const char* GetSelectedGridName() const;

  /// The selected grid's background value (the value of all inactive space outside its tiles).
  vtkGetMacro(BackgroundValue, double);

  /// The selected grid's number of active voxels (leaf voxels and tiles' voxels).
  vtkGetMacro(ActiveVoxelCount, vtkIdType);

  /// The selected grid's active-voxel bounding box in index space (= WHOLE_EXTENT).
  vtkGetVector6Macro(ActiveBoundingBox, int);

  /**
   * PARC cube ranges of the selected grid's whole extent, computed from its tree (not from a
   * dense copy), on a level-`level` lattice anchored at the whole extent's first sample; when
   * `opacity` is given the cubes are classified with it as vtkPARCCubeFilter does
   * (UseOpacityFunction). The result has the layout of vtkPARCCubeFilter::GetCubeRangeImage()
   * (cell-less image with point arrays CubeMinimum, CubeMaximum and, with `opacity`, NonEmpty,
   * one point per cube) and is owned by the reader (valid until the next call). Null, with an
   * error, when the file or grid is bad. Reads the whole grid.
   */
  vtkImageData* ComputeSparseCubeRanges(int level, vtkPiecewiseFunction* opacity);

  /**
   * Whether a consumer that asks for a sparse volume (vtkPARCSparseVolume::REQUEST_CUBE_SIZE,
   * as vtkParallelRayCastMapper does, serially and per rank) gets one: an image with the
   * requested extent (clipped on read: only the leaves of that box are loaded), no point scalars,
   * and the cube bricks of the float grid in its information (vtkPARCSparseVolume), so memory grows
   * with the varying cubes, not with the box. On by default; off, or for a double grid (bricks hold
   * float), every consumer gets the dense samples. Consumers that do not ask always get dense
   * samples.
   *
   * A consumer that also names the values its classification makes visible
   * (vtkPARCSparseVolume::REQUEST_LOAD_SUPPORT) gets bricks only for the cubes whose samples meet
   * them. One that names none (it has not classified yet: the mapper's first frame) gets the
   * cube ranges alone, and the reader keeps that read's tree for the next sparse request of the
   * same file, grid and box (the bricks the consumer asks for once it has classified), so the
   * file is read once; the tree is released by that request. A consumer that computes no
   * gradients (vtkPARCSparseVolume::REQUEST_BRICK_APRON 0) gets bricks without an apron.
   */
  vtkSetMacro(SparseOutput, bool);
  vtkGetMacro(SparseOutput, bool);
  vtkBooleanMacro(SparseOutput, bool);

  /**
   * Cells per cube of the sparse output's bricks (at least 1; default 8, a VDB leaf): a brick
   * holds its cube's (c + 1)^3 samples and an apron of one sample around them, (c + 3)^3 floats,
   * so small cubes multiply the memory of each varying sample ((c + 3)^3 / c^3: 2.6 at 8, 1.6
   * at 16) while large ones hold more samples that do not vary.
   */
  vtkSetClampMacro(BrickCubeSize, int, 1, 1024);
  vtkGetMacro(BrickCubeSize, int);

protected:
  vtkPARCOpenVDBReader();
  ~vtkPARCOpenVDBReader() override;

  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  char* FileName = nullptr;
  char* GridName = nullptr;
  double BackgroundValue = 0.0;
  vtkIdType ActiveVoxelCount = 0;
  int ActiveBoundingBox[6] = { 0, -1, 0, -1, 0, -1 };
  bool SparseOutput = true;
  int BrickCubeSize = 8;

  /// RequestData's sparse answer (see SparseOutput) for the box `ext`, cube ranges over
  /// `cubeExt` (within `ext`), bricks for the cubes that meet `load` (null: every varying cube).
  int RequestSparseData(vtkInformation* outInfo, const int ext[6], const int cubeSize[3],
    const int cubeExt[6], const vtkparc::OpacitySupport* load, int apron);

private:
  vtkPARCOpenVDBReader(const vtkPARCOpenVDBReader&) = delete;
  void operator=(const vtkPARCOpenVDBReader&) = delete;

  struct Internals;
  std::unique_ptr<Internals> Internal;
};

#endif
