// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkPARCSparseVolume
 * @brief   A sparse scalar volume travelling with a vtkImageData: PARC cube bricks and cube
 *          ranges instead of a dense point array.
 *
 * How a sparse source (vtkPARCOpenVDBReader) hands vtkParallelRayCastMapper a volume whose
 * bounding box does not fit in memory. The consumer asks for it during the pipeline's
 * REQUEST_UPDATE_EXTENT pass by setting REQUEST_CUBE_SIZE() (the cube size of its lattice) on
 * the producer's output information; a producer that understands the request outputs a
 * vtkImageData with the requested extent, origin and spacing but **no point scalars**, and this
 * object in the image's information under DATA_OBJECT(): the brick store
 * (vtkparc::BrickStore, every varying cube loaded, apron 1, on a lattice of the source's
 * choosing) and the per-cube [min, max] on the lattice asked for (CubeLattice::FromCubeSize
 * over the extent, sample 0 at the extent's first sample; the two lattices need not agree:
 * the ray caster reads bricks by their own lattice),
 * the finite scalar range and the scalar array's name. Producers that do not understand the
 * request ignore it and output dense scalars as usual; consumers that do not ask get dense
 * scalars, so the rest of VTK is unaffected.
 *
 * The cube extent is the update extent unless the consumer also sets REQUEST_CUBE_EXTENT():
 * a rank of vtkParallelRayCastMapper asks for its slab plus a ghost layer (the update extent:
 * the bricks hold it, for the samples and gradients next to its planes) and for cube ranges
 * over its slab alone (the cubes it was balanced on and skips with).
 *
 * The consumer may also say which bricks it needs (REQUEST_LOAD_SUPPORT(): the scalar values its
 * classification makes visible): the producer then builds bricks only for the cubes whose
 * samples meet that set and leaves the other varying cubes NotLoaded (the ray caster reads them
 * as transparent, which they are under that classification). Memory then grows with the
 * visible active data. The volume records what it was built for (HasBricksFor), so the
 * consumer knows when a new classification needs another read. Without the key, every varying
 * cube gets a brick. REQUEST_BRICK_APRON() says whether the consumer computes gradients (1: the
 * bricks hold an apron of one sample, for central differences; 0: no apron, the cube's own
 * samples only, 45% less memory at cubes of 8); absent, 1.
 *
 * The values are float (a brick store holds float).
 */
#ifndef vtkPARCSparseVolume_h
#define vtkPARCSparseVolume_h

#include "vtkObject.h"
#include "vtkPARCFiltersModule.h" // for export macro

#include "vtkPARCBrickStore.h"     // for BrickStore
#include "vtkPARCCubeGrid.h"       // for CubeRanges
#include "vtkPARCOpacitySupport.h" // for OpacitySupport

#include <string>

class vtkDataObject;
class vtkFloatArray;
class vtkInformation;
class vtkInformationDoubleVectorKey;
class vtkInformationIntegerKey;
class vtkInformationIntegerVectorKey;
class vtkInformationObjectBaseKey;

class VTKPARCFILTERS_EXPORT vtkPARCSparseVolume : public vtkObject
{
public:
  static vtkPARCSparseVolume* New();
  vtkTypeMacro(vtkPARCSparseVolume, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /**
   * Information key (an integer, set by a source in RequestInformation on its output
   * information): the source answers REQUEST_CUBE_SIZE with a sparse volume, whose cubes are its
   * bricks. A consumer then keeps the automatic cube size it would ask for (a parallel mapper
   * does not thin its slabs for such a source: thinner bricks would take more memory per voxel).
   */
  static vtkInformationIntegerKey* SPARSE_SOURCE();
  /// Request key (3 ints, on a producer's output information): the consumer's cube size.
  static vtkInformationIntegerVectorKey* REQUEST_CUBE_SIZE();
  /**
   * Request key (6 ints, on a producer's output information, with REQUEST_CUBE_SIZE): the
   * extent, within the update extent, whose cube ranges the consumer wants (its lattice's
   * sample 0 is the extent's first sample). Absent: the update extent.
   */
  static vtkInformationIntegerVectorKey* REQUEST_CUBE_EXTENT();
  /**
   * Request key (doubles, on a producer's output information, with REQUEST_CUBE_SIZE): the
   * scalar values whose cubes need bricks; absent: every varying cube. Written and read by
   * SetLoadRequest and GetLoadRequest (the count of intervals, then low, high and the closed
   * ends' flags of each).
   */
  static vtkInformationDoubleVectorKey* REQUEST_LOAD_SUPPORT();
  /**
   * Request key (an integer, on a producer's output information, with REQUEST_CUBE_SIZE): the
   * apron the consumer's bricks need, 0 (no gradients) or 1 (central differences); absent: 1.
   */
  static vtkInformationIntegerKey* REQUEST_BRICK_APRON();
  /// Ask `info`'s producer for the bricks of the cubes that meet `support` (null: every one).
  static void SetLoadRequest(vtkInformation* info, const vtkparc::OpacitySupport* support);
  /// The set `info` asks bricks for into `support`; false (support untouched) when it asks for all.
  static bool GetLoadRequest(vtkInformation* info, vtkparc::OpacitySupport& support);

  /// Data key (on a vtkImageData's information): the vtkPARCSparseVolume of its samples.
  static vtkInformationObjectBaseKey* DATA_OBJECT();

  /// The sparse volume `data` carries, or null.
  static vtkPARCSparseVolume* GetData(vtkDataObject* data);
  /// Attach `volume` to `data` (null: detach).
  static void SetData(vtkDataObject* data, vtkPARCSparseVolume* volume);

  /// The extent (index space) of the samples the bricks hold (the image's extent).
  vtkSetVector6Macro(Extent, int);
  vtkGetVector6Macro(Extent, int);

  /**
   * The extent (index space, within Extent) the cube ranges' lattice spans: its first sample is
   * the lattice's sample 0. Extent, unless the consumer asked for another (REQUEST_CUBE_EXTENT).
   */
  vtkSetVector6Macro(CubeExtent, int);
  vtkGetVector6Macro(CubeExtent, int);

  /// The least and greatest finite value of the samples of CubeExtent (what the dense array's
  /// finite range over it is).
  vtkSetVector2Macro(ScalarRange, double);
  vtkGetVector2Macro(ScalarRange, double);

  /// Name of the scalars the volume stands for (the grid's).
  vtkSetStdStringFromCharMacro(ScalarName);
  vtkGetCharFromStdStringMacro(ScalarName);

  /// Cells per cube along `axis` of the cube ranges' lattice (the size the consumer asked for).
  int GetCubeSize(int axis) const { return this->Ranges.Lattice.CubeSize[axis % 3]; }
  /// Cells per cube along `axis` of the bricks' lattice (the source's choice: a brick is a cube
  /// and its apron, so small cubes cost more per varying sample).
  int GetBrickCubeSize(int axis) const { return this->Store.Lattice.CubeSize[axis % 3]; }
  /// Bricks held (varying cubes).
  vtkIdType GetNumberOfBricks() const
  {
    return static_cast<vtkIdType>(this->Store.GetNumberOfBricks());
  }
  /// Cubes of the lattice.
  vtkIdType GetNumberOfCubes() const
  {
    return static_cast<vtkIdType>(this->Store.Lattice.GetNumberOfCubes());
  }
  /// Bytes held: bricks, per-cube index and value, cube ranges.
  double GetMemoryBytes() const;

  /**
   * Record what the bricks were built for: every varying cube (null), or the cubes whose samples
   * meet `support` (the others are NotLoaded).
   */
  void SetLoadedFor(const vtkparc::OpacitySupport* support);
  /**
   * Whether the bricks serve a classification whose visible values are `needed`: every cube
   * that meets it has its brick (the store was built for all cubes, or for a superset).
   */
  bool HasBricksFor(const vtkparc::OpacitySupport& needed) const
  {
    return this->LoadedAll || this->LoadedSupport.Includes(needed);
  }
  /// Whether every varying cube has its brick.
  bool GetLoadedAll() const { return this->LoadedAll; }
  /// The values whose cubes have their bricks (meaningful where GetLoadedAll() is false).
  const vtkparc::OpacitySupport& GetLoadedSupport() const { return this->LoadedSupport; }
  /// Samples of apron around each brick's cube (0: no gradients can be computed from them).
  int GetBrickApron() const { return this->Store.Apron; }

  /**
   * An empty float array named like the scalars, standing for them where a consumer compares
   * arrays (its pointer and modification time change when the samples do: Modified()).
   */
  vtkFloatArray* GetScalarsStandIn();

  void Modified() override;

  ///@{
  /// The data (plain C++).
  vtkparc::BrickStore Store;
  vtkparc::CubeRanges Ranges;
  ///@}

protected:
  vtkPARCSparseVolume();
  ~vtkPARCSparseVolume() override;

  int Extent[6] = { 0, -1, 0, -1, 0, -1 };
  int CubeExtent[6] = { 0, -1, 0, -1, 0, -1 };
  double ScalarRange[2] = { 0, -1 };
  std::string ScalarName;
  vtkFloatArray* StandIn = nullptr;
  bool LoadedAll = true;
  vtkparc::OpacitySupport LoadedSupport;

private:
  vtkPARCSparseVolume(const vtkPARCSparseVolume&) = delete;
  void operator=(const vtkPARCSparseVolume&) = delete;
};

#endif
