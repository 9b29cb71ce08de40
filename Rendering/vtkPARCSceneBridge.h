// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   vtkPARCSceneBridge.h
 * @brief  From VTK's objects (volume, property, image, renderer) to the plain C++ ray caster.
 *
 * What a render needs from the scene is gathered and validated into a Scene; the ray
 * caster's templates are dispatched over the scalar type here, so the mapper never switches
 * on a type itself. Index space is the input image's: index 0 is its extent's first sample.
 */
#ifndef vtkPARCSceneBridge_h
#define vtkPARCSceneBridge_h

#include "vtkPARCRenderingModule.h" // for export macro

#include "vtkPARCOpacitySupport.h" // for OpacitySupport
#include "vtkPARCRayCaster.h"      // for the ray caster's types
#include "vtkType.h"               // for vtkMTimeType

#include <array>
#include <memory>
#include <string>
#include <vector>

class vtkAbstractVolumeMapper;
class vtkAlgorithm;
class vtkInformation;
class vtkPARCSparseVolume;
class vtkColorTransferFunction;
class vtkDataArray;
class vtkImageData;
class vtkMatrix4x4;
class vtkPiecewiseFunction;
class vtkRenderer;
class vtkVolume;
class vtkVolumeProperty;

namespace vtkparc
{
class BrickSampling;

/// Everything a render needs from the volume and its input, gathered and validated first.
struct Scene
{
  vtkImageData* Input = nullptr;
  /// The scalars; for a sparse input, the sparse volume's stand-in (an empty float array).
  vtkDataArray* Scalars = nullptr;
  /**
   * The input's sparse volume (vtkPARCSparseVolume.h), or null: then the scene's functions
   * below read its bricks instead of Scalars (the cube ranges it carries, gradient maxima from
   * its bricks, no cell mask, CastRaysSparse), for the same numbers and picture.
   */
  vtkPARCSparseVolume* Sparse = nullptr;
  /// CastScene's addressing of the sparse bricks, kept while the sparse volume and box last.
  mutable std::shared_ptr<BrickSampling> Bricks;
  mutable const void* BricksOf = nullptr;
  mutable vtkMTimeType BricksTime = 0;
  vtkVolumeProperty* Property = nullptr;
  vtkPiecewiseFunction* Opacity = nullptr;
  vtkColorTransferFunction* Color = nullptr;
  vtkPiecewiseFunction* Gray = nullptr;
  vtkPiecewiseFunction* GradientOpacity = nullptr;
  int Dims[3] = { 0, 0, 0 };
  double Spacing[3] = { 1, 1, 1 };
  double WorldSpacing[3] = { 1, 1, 1 };
};

/**
 * Ask the producer's output information `info` for a sparse volume on the lattice
 * vtkParallelRayCastMapper uses at `level` along `axis` (vtkPARCSparseVolume's
 * REQUEST_CUBE_SIZE, from the WHOLE_EXTENT it holds), with cube ranges over `cubeExtent`
 * (REQUEST_CUBE_EXTENT: a rank's slab, whose update extent adds a ghost layer; null: the
 * update extent, as serially) and bricks for the cubes that meet `load`
 * (REQUEST_LOAD_SUPPORT; null: every varying cube) with an apron of `apron` samples
 * (REQUEST_BRICK_APRON: 1 for gradients, 0 without). A producer that does not answer it
 * outputs dense scalars as before. Nothing is asked without a whole extent.
 */
VTKPARCRENDERING_EXPORT void RequestSparseInput(vtkInformation* info, int level, int axis,
  const int* cubeExtent = nullptr, const OpacitySupport* load = nullptr, int apron = 1);
/**
 * Update `producer` (its whole extent, or `updateExtent`) asking its output `port` for a
 * sparse volume (RequestSparseInput, cube ranges over `cubeExtent`, bricks for `load` with
 * `apron`); producer->Modified() first when its current sparse output has other cubes than
 * asked (the level, the axis or the cube extent changed), lacks bricks `load` needs or has a
 * smaller apron. The request is withdrawn afterwards, so that consumers that do not ask get
 * dense scalars from the next execution on.
 */
VTKPARCRENDERING_EXPORT void UpdateSparseInput(vtkAlgorithm* producer, int port, int level,
  int axis, const int* updateExtent = nullptr, const int* cubeExtent = nullptr,
  const OpacitySupport* load = nullptr, int apron = 1);

/// The property's transfer functions into `scene`; an empty string, or what is wrong.
VTKPARCRENDERING_EXPORT std::string GatherProperty(vtkVolume* volume, int blendMode, Scene& scene);
/// The input and its scalars (chosen by `mapper`'s scalar mode and array) into `scene`.
VTKPARCRENDERING_EXPORT std::string GatherInput(
  vtkImageData* input, vtkAbstractVolumeMapper* mapper, Scene& scene);

/// World <- continuous index of `input`: the volume's matrix times the image's index-to-physical
/// map.
VTKPARCRENDERING_EXPORT void WorldFromIndex(
  vtkVolume* volume, vtkImageData* input, vtkMatrix4x4* out);
/// Spacing and the lengths of the index axes in world units (the volume's matrix scales them).
VTKPARCRENDERING_EXPORT void SetWorldSpacing(vtkVolume* volume, Scene& scene);
/// The latest modification of the property or any of its transfer functions.
VTKPARCRENDERING_EXPORT vtkMTimeType TransferFunctionTime(const Scene& scene);
/**
 * The least and greatest finite value of `component` of `scalars` (what
 * vtkDataArray::GetFiniteRange gives), by one typed pass over the values: VTK 9.2's takes about
 * 100 ns a value, a quarter of a second for a rank's slab, paid again at every read of a new
 * piece. False (range untouched) for an empty array, a bad component, a layout other than the
 * standard one, or no finite value; the caller then asks VTK.
 */
VTKPARCRENDERING_EXPORT bool FiniteScalarRange(
  vtkDataArray* scalars, int component, double range[2]);
/// The property's shading with the renderer's first switched-on light, in the data frame.
VTKPARCRENDERING_EXPORT ShadingParameters MakeShading(vtkRenderer* renderer, const Scene& scene,
  vtkMatrix4x4* worldFromIndex, const RayGeometry& geometry);
/// The transfer functions as tables over [scalarMin, scalarMax] (see ClassificationTables).
VTKPARCRENDERING_EXPORT void BuildTables(
  const Scene& scene, double scalarMin, double scalarMax, ClassificationTables& tables);
/// The scalar values `tables`' opacity table makes visible, as the casting looks it up
/// (OpacitySupport::FromTable over its entries): what a cube's range must meet to be non-empty.
VTKPARCRENDERING_EXPORT OpacitySupport VisibleValues(const ClassificationTables& tables);
/// The gradient opacity table over [0, gradientMax] (1024 entries; cleared without one).
VTKPARCRENDERING_EXPORT void BuildGradientOpacityTable(
  const Scene& scene, double gradientMax, ClassificationTables& tables);
/**
 * `function` at x0 + i dx for i in [0, size): every entry equals GetValue (SampleFunction) or
 * GetColor (SampleColors, RGB per entry) there, unlike VTK 9.2's GetTable (see the .cxx); a
 * plain linear-scale function is sampled segment by segment, not with a node scan per entry.
 */
VTKPARCRENDERING_EXPORT void SampleFunction(
  vtkPiecewiseFunction* function, double x0, double dx, int size, float* table);
VTKPARCRENDERING_EXPORT void SampleColors(
  vtkColorTransferFunction* function, double x0, double dx, int size, float* table);

/// CastRays (or, with `reference`, ReferenceCast at `referenceStep` voxels) of the scene's scalars;
/// `gradient` (or null) is in units of `gradientUnit` (see VolumeSamples::GradientUnit), packed
/// or not as `packedGradient` says (VolumeSamples::PackedGradient); null with a unit > 0:
/// gradients computed at the samples; a unit of 0: no gradients.
VTKPARCRENDERING_EXPORT void CastScene(const Scene& scene, const ClassificationTables& tables,
  const ShadingParameters& shading, const Occupancy& occupancy, const RayBounds* bounds,
  const RayGeometry& geometry, const CastOptions& options, const float* maxDistance,
  const float* gradient, bool packedGradient, double gradientUnit, bool reference,
  double referenceStep, std::vector<float>& rgba, std::vector<float>& depth,
  CastStatistics& statistics);
/**
 * A sparse input's own cube ranges (the source computed them from its tree), checked to be
 * those of `lattice` at sample `origin` of the input: what the mapper classifies, without a
 * copy (a 2048^3 box has 16M cubes of 16 B). Throws std::invalid_argument, naming both
 * lattices, when they are not (or the scene is not sparse).
 */
VTKPARCRENDERING_EXPORT const CubeRanges& SparseCubeRanges(
  const Scene& scene, const std::array<int, 3>& origin, const CubeLattice& lattice);
/**
 * Ranges of every cube of `ranges.Lattice`, a lattice whose sample 0 is the input's sample
 * `origin` (index space: the input's first sample is 0).
 */
VTKPARCRENDERING_EXPORT void ComputeSceneCubeRanges(
  const Scene& scene, const std::array<int, 3>& origin, CubeRanges& ranges);
/// Ranges of the whole-extent lattice's cubes [begin, end) from the scene's input block.
VTKPARCRENDERING_EXPORT void ComputeBlockCubeRanges(const Scene& scene, const int wholeExtent[6],
  const std::array<int, 3>& begin, const std::array<int, 3>& end, CubeRanges& ranges);
/// The cell mask (vtkPARCCellMask.h) of the scene's scalars for `tables` inside the non-empty
/// cubes of `occupancy`, into occupancy.Cells; returns the cells set. With firstPlane <=
/// lastPlane, of the block of sample planes [firstPlane, lastPlane] along z only (occupancy
/// placed in that block).
VTKPARCRENDERING_EXPORT std::int64_t BuildSceneCellMask(const Scene& scene,
  const ClassificationTables& tables, Occupancy& occupancy, int firstPlane = 0, int lastPlane = -1);
/**
 * Per cube of `occupancy` (non-empty ones; placed in the scene's index space by its Origin) the
 * optical depth per world unit of its voxels under the scalar opacity of `tables` (raw, for
 * the property's unit distance): CubeOpticalDensity (vtkPARCViewCost.h). Empty for a sparse
 * input (its bricks are not read here: the estimate then leaves termination out).
 */
VTKPARCRENDERING_EXPORT std::vector<float> ComputeSceneCubeOpticalDensity(
  const Scene& scene, const ClassificationTables& tables, const Occupancy& occupancy);
/// The same for the cube slabs [firstSlab, endSlab) along `axis` only, into `density` (one value
/// per cube of `occupancy`'s lattice); false (nothing written) where it would be empty.
VTKPARCRENDERING_EXPORT bool ComputeSceneCubeOpticalDensity(const Scene& scene,
  const ClassificationTables& tables, const Occupancy& occupancy, int axis, int firstSlab,
  int endSlab, std::vector<float>& density);
/// Per-voxel gradients of the scene's scalars, in units of `unit`, and their largest magnitude
/// over `maxBox` (the samples a piece owns; null: all); without `store` only the magnitude and
/// the unit (see ComputeGradients); `packed`: one packed word per voxel
/// (VolumeSamples::PackedGradient; SceneGradientsPack), else 3 floats.
VTKPARCRENDERING_EXPORT void ComputeSceneGradients(const Scene& scene, std::vector<float>& gradient,
  double& maxMagnitude, double& unit, const int* maxBox = nullptr, bool store = true,
  bool packed = false);
/// Whether the scene's gradients can be stored packed (dense integer data of at most 16 bits:
/// PackedGradients).
VTKPARCRENDERING_EXPORT bool SceneGradientsPack(const Scene& scene);
/// Whether they pack to the float store's bits (dense data of 8 bits: ExactPackedGradients);
/// 16-bit data packs to within 1/255 of each voxel's largest difference.
VTKPARCRENDERING_EXPORT bool SceneGradientsPackExactly(const Scene& scene);
/// ComputeGradientSlices of the scene's scalars (see vtkPARCSampling.h): the slices
/// [first, last] along `axis` in the unit of finite data within [lo, hi], packed or not as
/// `packed` says.
VTKPARCRENDERING_EXPORT void ComputeSceneGradientSlices(const Scene& scene, double lo, double hi,
  int axis, int first, int last, float* gradient, bool packed, std::vector<double>& sliceMax,
  double& unit, const int* maxBox = nullptr);

} // namespace vtkparc

#endif
