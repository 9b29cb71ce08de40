// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
#include "vtkPARCSceneBridge.h"

#include "vtkAbstractVolumeMapper.h"
#include "vtkAlgorithm.h"
#include "vtkCollection.h"
#include "vtkColorTransferFunction.h"
#include "vtkDataArray.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationIntegerVectorKey.h"
#include "vtkLight.h"
#include "vtkLightCollection.h"
#include "vtkMatrix3x3.h"
#include "vtkMatrix4x4.h"
#include "vtkNew.h"
#include "vtkPARCBrickSampling.h"
#include "vtkPARCSlabLayout.h"
#include "vtkPARCSparseVolume.h"
#include "vtkPARCViewCost.h"
#include "vtkPiecewiseFunction.h"
#include "vtkRenderer.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkVolume.h"
#include "vtkVolumeMapper.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace vtkparc
{
namespace
{
// A transfer function sampled at x0 + i dx, each entry equal to the function's own evaluation
// there (GetColor / GetValue). VTK 9.2's GetTable is not: vtkColorTransferFunction::GetTable
// gives black for an entry exactly on the first node unless it is the table's first entry (the
// "at the first node" case compares x with the table's start), and both GetTable compute an
// entry's scalar as x0 + (i / (n - 1)) (x1 - x0), an ulp away from the scalar the lookup maps
// to the entry, which moves the entry across a step (clamping off at the last node, duplicate
// scalars, sharpness > 0.99). Evaluating the function per entry is exact but scans the nodes
// each time (entries x nodes); so an entry strictly between two nodes is evaluated on a copy of
// those two nodes alone (the same arithmetic on the same numbers: inside a segment the function
// depends on its two nodes only), an entry on a node on the function itself, and the entries
// beyond the first or the last node once per side (constant there: the end node's value with
// clamping, else 0). Functions whose evaluation might depend on more (a subclass, indexed
// lookup, a log scale) are evaluated per entry.
template <typename Function>
struct Segments;

template <>
struct Segments<vtkColorTransferFunction>
{
  static constexpr int Components = 3;
  static constexpr int NodeSize = 6;
  static bool Splittable(vtkColorTransferFunction* f)
  {
    return std::strcmp(f->GetClassName(), "vtkColorTransferFunction") == 0 &&
      !f->GetIndexedLookup() && f->GetScale() == VTK_CTF_LINEAR;
  }
  static void Evaluate(vtkColorTransferFunction* f, double x, double* out) { f->GetColor(x, out); }
  static void Copy(
    vtkColorTransferFunction* from, vtkColorTransferFunction* to, double a[6], double b[6])
  {
    to->RemoveAllPoints();
    to->SetColorSpace(from->GetColorSpace());
    to->SetHSVWrap(from->GetHSVWrap());
    to->SetClamping(from->GetClamping());
    to->AddRGBPoint(a[0], a[1], a[2], a[3]);
    to->AddRGBPoint(b[0], b[1], b[2], b[3]);
    to->SetNodeValue(0, a); // midpoint and sharpness as they are, unchecked
    to->SetNodeValue(1, b);
  }
};

template <>
struct Segments<vtkPiecewiseFunction>
{
  static constexpr int Components = 1;
  static constexpr int NodeSize = 4;
  static bool Splittable(vtkPiecewiseFunction* f)
  {
    return std::strcmp(f->GetClassName(), "vtkPiecewiseFunction") == 0 && !f->GetUseLogScale();
  }
  static void Evaluate(vtkPiecewiseFunction* f, double x, double* out) { out[0] = f->GetValue(x); }
  static void Copy(vtkPiecewiseFunction* from, vtkPiecewiseFunction* to, double a[4], double b[4])
  {
    to->RemoveAllPoints();
    to->SetClamping(from->GetClamping());
    to->AddPoint(a[0], a[1]);
    to->AddPoint(b[0], b[1]);
    to->SetNodeValue(0, a);
    to->SetNodeValue(1, b);
  }
};

template <typename Function>
void SampleExactly(Function* f, double x0, double dx, int size, float* table)
{
  using S = Segments<Function>;
  constexpr int C = S::Components;
  const int n = f->GetSize();
  std::vector<std::array<double, S::NodeSize>> nodes(static_cast<std::size_t>(std::max(n, 0)));
  for (int k = 0; k < n; ++k)
  {
    f->GetNodeValue(k, nodes[k].data());
  }
  const bool split = S::Splittable(f) && n >= 2 &&
    std::is_sorted(nodes.begin(), nodes.end(),
      [](const std::array<double, S::NodeSize>& a, const std::array<double, S::NodeSize>& b)
      { return a[0] < b[0]; });
  vtkNew<Function> segment;
  int copied = -1; // the segment `segment` holds
  double below[C], above[C], v[C];
  bool haveBelow = false, haveAbove = false;
  int k = 0; // the first node at or above x
  for (int i = 0; i < size; ++i)
  {
    const double x = x0 + i * dx;
    float* out = table + static_cast<std::size_t>(C) * i;
    const double* value = v;
    if (!split || !std::isfinite(x))
    {
      S::Evaluate(f, x, v);
    }
    else
    {
      while (k < n && nodes[k][0] < x)
      {
        ++k;
      }
      if (k == 0 && x < nodes[0][0])
      {
        if (!haveBelow)
        {
          S::Evaluate(f, x, below);
          haveBelow = true;
        }
        value = below;
      }
      else if (k == n)
      {
        if (!haveAbove)
        {
          S::Evaluate(f, x, above);
          haveAbove = true;
        }
        value = above;
      }
      else if (nodes[k][0] == x)
      {
        S::Evaluate(f, x, v);
      }
      else
      {
        if (copied != k - 1)
        {
          S::Copy(f, segment, nodes[k - 1].data(), nodes[k].data());
          copied = k - 1;
        }
        S::Evaluate(segment, x, v);
      }
    }
    for (int c = 0; c < C; ++c)
    {
      out[c] = static_cast<float>(value[c]);
    }
  }
}

template <typename T>
void CastTyped(const Scene& scene, const ClassificationTables& tables,
  const ShadingParameters& shading, const Occupancy& occupancy, const RayBounds* bounds,
  const RayGeometry& geometry, const CastOptions& options, const float* maxDistance,
  const float* gradient, bool packedGradient, double gradientUnit, bool reference,
  double referenceStep, std::vector<float>& rgba, std::vector<float>& depth, CastStatistics& stats)
{
  VolumeSamples<T> volume;
  volume.Data = static_cast<const T*>(scene.Scalars->GetVoidPointer(0));
  volume.Dims = { { scene.Dims[0], scene.Dims[1], scene.Dims[2] } };
  volume.Spacing = { { scene.Spacing[0], scene.Spacing[1], scene.Spacing[2] } };
  volume.Gradient = gradient;
  if (gradient && packedGradient && !PackedGradients<T>::value)
  {
    throw std::invalid_argument("packed gradients are for integer data of at most 16 bits");
  }
  volume.PackedGradient = gradient && packedGradient;
  // No stored gradients but a unit: computed at the samples (see VolumeSamples).
  volume.GradientAtSamples = !gradient && gradientUnit > 0;
  volume.GradientUnit = gradientUnit > 0 ? gradientUnit : 1.0;
  volume.Linear = scene.Property->GetInterpolationType() != VTK_NEAREST_INTERPOLATION;
  if (!reference)
  {
    CastRays(volume, tables, shading, occupancy, bounds, geometry, options, maxDistance, rgba,
      depth, stats);
    return;
  }
  ReferenceFunctions fn;
  vtkPiecewiseFunction* opacity = scene.Opacity;
  fn.Opacity = [opacity](double v) { return opacity->GetValue(v); };
  if (scene.Color)
  {
    vtkColorTransferFunction* color = scene.Color;
    fn.Color = [color](double v, double c[3]) { color->GetColor(v, c); };
  }
  else
  {
    vtkPiecewiseFunction* gray = scene.Gray;
    fn.Color = [gray](double v, double c[3]) { c[0] = c[1] = c[2] = gray->GetValue(v); };
  }
  if (scene.GradientOpacity)
  {
    vtkPiecewiseFunction* go = scene.GradientOpacity;
    fn.GradientOpacity = [go](double m) { return go->GetValue(m); };
  }
  fn.OpacityUnitDistance = scene.Property->GetScalarOpacityUnitDistance();
  fn.ScalarMin = tables.ScalarMin;
  fn.ScalarMax = tables.ScalarMax;
  fn.MinimumNormalGradient =
    MinimumNormalGradient(tables.ScalarMin, tables.ScalarMax, volume.Spacing);
  const double minSpacing =
    std::min({ scene.WorldSpacing[0], scene.WorldSpacing[1], scene.WorldSpacing[2] });
  ReferenceCast(volume, fn, shading, geometry, referenceStep * minSpacing, maxDistance, rgba,
    options.ClippingPlanes);
  depth.assign(rgba.size() / 4, std::numeric_limits<float>::infinity());
  stats = CastStatistics();
}

template <typename T>
void RangesTyped(
  vtkDataArray* scalars, const int dims[3], const std::array<int, 3>& origin, CubeRanges& ranges)
{
  SampleBlock<T> block;
  block.Data = static_cast<const T*>(scalars->GetVoidPointer(0));
  block.Dims = { { dims[0], dims[1], dims[2] } };
  // The block's first sample, in the lattice's indices.
  block.Offset = { { -origin[0], -origin[1], -origin[2] } };
  ComputeCubeRanges(block, { { 0, 0, 0 } }, ranges.Lattice.CubeDims, ranges);
}

// Ranges of the whole lattice's cubes [begin, end) from a block with extent `ext` in `wext`.
template <typename T>
void BlockRangesTyped(vtkDataArray* scalars, const int ext[6], const int wext[6],
  const std::array<int, 3>& begin, const std::array<int, 3>& end, CubeRanges& ranges)
{
  SampleBlock<T> block;
  block.Data = static_cast<const T*>(scalars->GetVoidPointer(0));
  for (int a = 0; a < 3; ++a)
  {
    block.Offset[a] = ext[2 * a] - wext[2 * a];
    block.Dims[a] = ext[2 * a + 1] - ext[2 * a] + 1;
  }
  ComputeCubeRanges(block, begin, end, ranges);
}

template <typename T>
std::int64_t CellMaskTyped(const Scene& scene, const ClassificationTables& tables,
  Occupancy& occupancy, int firstPlane, int lastPlane)
{
  VolumeSamples<T> volume;
  volume.Data = static_cast<const T*>(scene.Scalars->GetVoidPointer(0));
  volume.Dims = { { scene.Dims[0], scene.Dims[1], scene.Dims[2] } };
  if (firstPlane <= lastPlane)
  {
    if (firstPlane < 0 || lastPlane >= volume.Dims[2])
    {
      throw std::invalid_argument("vtkparc: sample planes " + std::to_string(firstPlane) + ".." +
        std::to_string(lastPlane) + " do not lie in the volume");
    }
    volume.Data += static_cast<std::size_t>(volume.Dims[0]) * volume.Dims[1] * firstPlane;
    volume.Dims[2] = lastPlane - firstPlane + 1;
  }
  return BuildCellMask(volume, tables, occupancy, occupancy.Cells);
}

template <typename T>
void CubeDensityTyped(const Scene& scene, const ClassificationTables& t, const Occupancy& occupancy,
  int axis, int firstSlab, int endSlab, std::vector<float>& out)
{
  const T* data = static_cast<const T*>(scene.Scalars->GetVoidPointer(0));
  // -ln(1 - alpha) per table entry, looked up as the opacity is; alpha clamped below 1, where
  // one opaque voxel would make its whole cube's mean infinite.
  std::vector<float> depth(t.Size);
  for (int i = 0; i < t.Size; ++i)
  {
    depth[i] =
      static_cast<float>(-std::log1p(-std::min(static_cast<double>(t.Opacity[i]), 0.9999)));
  }
  const double unit = scene.Property->GetScalarOpacityUnitDistance();
  const double perUnit = unit > 0 ? 1.0 / unit : 1.0;
  const double range = t.ScalarMax - t.ScalarMin;
  const double scale = range > 0 ? (t.Size - 1) / range : 0.0;
  const double offset = t.ScalarMin;
  CubeOpticalDensity(
    occupancy, scene.Dims,
    [&](std::int64_t i)
    {
      const float d = Lookup(depth.data(), t.Size, static_cast<float>((data[i] - offset) * scale));
      return d > 0 ? d * perUnit : 0.0; // NaN samples are transparent
    },
    axis, firstSlab, endSlab, out);
}

template <typename T>
void GradientsTyped(vtkDataArray* scalars, const int dims[3], const double spacing[3],
  std::vector<float>& g, double& gmax, double& unit, const int* maxBox, bool store, bool packed)
{
  VolumeSamples<T> volume;
  volume.Data = static_cast<const T*>(scalars->GetVoidPointer(0));
  volume.Dims = { { dims[0], dims[1], dims[2] } };
  volume.Spacing = { { spacing[0], spacing[1], spacing[2] } };
  volume.PackedGradient = packed;
  ComputeGradients(volume, g, gmax, unit, maxBox, store);
}

template <typename T>
void GradientSlicesTyped(vtkDataArray* scalars, const int dims[3], const double spacing[3],
  double lo, double hi, int axis, int first, int last, float* g, bool packed,
  std::vector<double>& sliceMax, double& unit, const int* maxBox)
{
  VolumeSamples<T> volume;
  volume.Data = static_cast<const T*>(scalars->GetVoidPointer(0));
  volume.Dims = { { dims[0], dims[1], dims[2] } };
  volume.Spacing = { { spacing[0], spacing[1], spacing[2] } };
  volume.PackedGradient = packed;
  ComputeGradientSlices(volume, lo, hi, axis, first, last, g, sliceMax, unit, maxBox);
}
} // anonymous namespace

//------------------------------------------------------------------------------
// World <- continuous index of `input` (index 0 = the extent's first sample): the volume's
// matrix times the image's index-to-physical map.
void WorldFromIndex(vtkVolume* vol, vtkImageData* input, vtkMatrix4x4* out)
{
  vtkNew<vtkMatrix4x4> dataFromIndex;
  vtkMatrix3x3* dir = input->GetDirectionMatrix();
  const double* origin = input->GetOrigin();
  const double* spacing = input->GetSpacing();
  const int* ext = input->GetExtent();
  for (int r = 0; r < 3; ++r)
  {
    double o = origin[r];
    for (int c = 0; c < 3; ++c)
    {
      dataFromIndex->SetElement(r, c, dir->GetElement(r, c) * spacing[c]);
      o += dir->GetElement(r, c) * spacing[c] * ext[2 * c];
    }
    dataFromIndex->SetElement(r, 3, o);
  }
  vtkMatrix4x4::Multiply4x4(vol->GetMatrix(), dataFromIndex, out);
}

// Lengths of the index axes in world units: the volume's matrix scales the spacing.
void SetWorldSpacing(vtkVolume* vol, Scene& scene)
{
  scene.Input->GetSpacing(scene.Spacing);
  vtkNew<vtkMatrix4x4> worldFromIndex;
  WorldFromIndex(vol, scene.Input, worldFromIndex);
  for (int c = 0; c < 3; ++c)
  {
    scene.WorldSpacing[c] =
      std::sqrt(worldFromIndex->GetElement(0, c) * worldFromIndex->GetElement(0, c) +
        worldFromIndex->GetElement(1, c) * worldFromIndex->GetElement(1, c) +
        worldFromIndex->GetElement(2, c) * worldFromIndex->GetElement(2, c));
  }
}

namespace
{
template <typename T>
bool FiniteRangeTyped(const T* values, vtkIdType count, int stride, double range[2])
{
  bool any = false;
  T lo = T(), hi = T();
  for (vtkIdType i = 0; i < count; ++i)
  {
    const T v = values[i * stride];
    if (std::is_floating_point<T>::value && !std::isfinite(static_cast<double>(v)))
    {
      continue;
    }
    if (!any)
    {
      lo = hi = v;
      any = true;
    }
    else
    {
      lo = v < lo ? v : lo;
      hi = v > hi ? v : hi;
    }
  }
  if (any)
  {
    range[0] = static_cast<double>(lo);
    range[1] = static_cast<double>(hi);
  }
  return any;
}
} // anonymous namespace

bool FiniteScalarRange(vtkDataArray* scalars, int component, double range[2])
{
  if (!scalars || scalars->GetNumberOfTuples() < 1 || component < 0 ||
    component >= scalars->GetNumberOfComponents() || !scalars->HasStandardMemoryLayout())
  {
    return false;
  }
  const int stride = scalars->GetNumberOfComponents();
  switch (scalars->GetDataType())
  {
    vtkTemplateMacro(
      return FiniteRangeTyped(static_cast<const VTK_TT*>(scalars->GetVoidPointer(0)) + component,
        scalars->GetNumberOfTuples(), stride, range));
  }
  return false;
}

vtkMTimeType TransferFunctionTime(const Scene& scene)
{
  vtkMTimeType t = std::max(scene.Property->GetMTime(), scene.Opacity->GetMTime());
  t = std::max(t, scene.Color ? scene.Color->GetMTime() : scene.Gray->GetMTime());
  if (scene.GradientOpacity)
  {
    t = std::max(t, scene.GradientOpacity->GetMTime());
  }
  return t;
}

// The first switched-on light, in the data frame.
ShadingParameters MakeShading(
  vtkRenderer* ren, const Scene& scene, vtkMatrix4x4* worldFromIndex, const RayGeometry& g)
{
  ShadingParameters shading;
  shading.Enabled = scene.Property->GetShade() != 0;
  if (!shading.Enabled)
  {
    return shading;
  }
  shading.Ambient = scene.Property->GetAmbient();
  shading.Diffuse = scene.Property->GetDiffuse();
  shading.Specular = scene.Property->GetSpecular();
  shading.SpecularPower = scene.Property->GetSpecularPower();
  double toLight[3] = { -g.ViewDirection[0], -g.ViewDirection[1], -g.ViewDirection[2] };
  double lightColor[3] = { 1, 1, 1 };
  vtkLightCollection* lights = ren->GetLights();
  vtkCollectionSimpleIterator it;
  lights->InitTraversal(it);
  while (vtkLight* light = lights->GetNextLight(it))
  {
    if (!light->GetSwitch())
    {
      continue;
    }
    double p[3], f[3];
    light->GetTransformedPosition(p);
    light->GetTransformedFocalPoint(f);
    double len = 0;
    for (int a = 0; a < 3; ++a)
    {
      toLight[a] = p[a] - f[a];
      len += toLight[a] * toLight[a];
    }
    len = std::sqrt(len);
    for (double& v : toLight)
    {
      v = len > 0 ? v / len : 0;
    }
    light->GetDiffuseColor(lightColor);
    for (double& c : lightColor)
    {
      c *= light->GetIntensity();
    }
    break;
  }
  // World direction -> data frame (index axes scaled by spacing): the transpose of the
  // rotation part of the linear map.
  double dl[3] = { 0, 0, 0 };
  for (int c = 0; c < 3; ++c)
  {
    for (int r = 0; r < 3; ++r)
    {
      dl[c] += worldFromIndex->GetElement(r, c) / scene.WorldSpacing[c] * toLight[r];
    }
  }
  const double len = std::sqrt(dl[0] * dl[0] + dl[1] * dl[1] + dl[2] * dl[2]);
  for (int a = 0; a < 3; ++a)
  {
    shading.LightDirection[a] = len > 0 ? dl[a] / len : 0;
    shading.LightColor[a] = lightColor[a];
  }
  return shading;
}

//------------------------------------------------------------------------------
void CastScene(const Scene& scene, const ClassificationTables& tables,
  const ShadingParameters& shading, const Occupancy& occupancy, const RayBounds* bounds,
  const RayGeometry& geometry, const CastOptions& options, const float* maxDistance,
  const float* gradient, bool packedGradient, double gradientUnit, bool reference,
  double referenceStep, std::vector<float>& rgba, std::vector<float>& depth, CastStatistics& stats)
{
  if (scene.Sparse)
  {
    if (reference)
    {
      throw std::invalid_argument("the reference integrator samples dense scalars; a sparse "
                                  "input (vtkPARCSparseVolume) renders with the fast one only");
    }
    if (scene.BricksOf != scene.Sparse || scene.BricksTime != scene.Sparse->GetMTime() ||
      !scene.Bricks ||
      scene.Bricks->GetDims() !=
        std::array<int, 3>{ { scene.Dims[0], scene.Dims[1], scene.Dims[2] } })
    {
      scene.Bricks = std::make_shared<BrickSampling>();
      scene.Bricks->Prepare(scene.Sparse->Store, { { 0, 0, 0 } },
        { { scene.Dims[0], scene.Dims[1], scene.Dims[2] } }, false);
      scene.BricksOf = scene.Sparse;
      scene.BricksTime = scene.Sparse->GetMTime();
    }
    if (gradientUnit > 0 && scene.Sparse->Store.Apron < 1)
    {
      // The mapper asks for an apron whenever it computes gradients (REQUEST_BRICK_APRON).
      throw std::invalid_argument("the sparse input's bricks have no apron, and gradients at "
                                  "the samples read one sample past each cube");
    }
    VolumeSamples<float> volume;
    volume.Dims = { { scene.Dims[0], scene.Dims[1], scene.Dims[2] } };
    volume.Spacing = { { scene.Spacing[0], scene.Spacing[1], scene.Spacing[2] } };
    volume.GradientUnit = gradientUnit > 0 ? gradientUnit : 1.0;
    volume.GradientAtSamples = gradientUnit > 0;
    volume.Linear = scene.Property->GetInterpolationType() != VTK_NEAREST_INTERPOLATION;
    CastRaysSparse(*scene.Bricks, volume, tables, shading, occupancy, bounds, geometry, options,
      maxDistance, rgba, depth, stats);
    return;
  }
  switch (scene.Scalars->GetDataType())
  {
    vtkTemplateMacro(
      CastTyped<VTK_TT>(scene, tables, shading, occupancy, bounds, geometry, options, maxDistance,
        gradient, packedGradient, gradientUnit, reference, referenceStep, rgba, depth, stats));
  }
}

const CubeRanges& SparseCubeRanges(
  const Scene& scene, const std::array<int, 3>& origin, const CubeLattice& lattice)
{
  if (!scene.Sparse)
  {
    throw std::invalid_argument("the input is not sparse: it has no cube ranges of its own");
  }
  // The ranges the source computed from its tree, on the lattice it was asked for (over its
  // cube extent: a rank's slab, without the ghost layer the bricks hold).
  const CubeRanges& r = scene.Sparse->Ranges;
  const int* ext = scene.Sparse->GetExtent();
  const int* cubes = scene.Sparse->GetCubeExtent();
  const std::array<int, 3> at{ { cubes[0] - ext[0], cubes[2] - ext[2], cubes[4] - ext[4] } };
  if (origin != at || r.Lattice != lattice || r.Lattice.CubeDims != lattice.CubeDims)
  {
    throw std::invalid_argument("the sparse input's cubes (" +
      std::to_string(r.Lattice.CubeSize[0]) + " cells, from sample " + std::to_string(at[0]) + " " +
      std::to_string(at[1]) + " " + std::to_string(at[2]) + ") are not the lattice asked for (" +
      std::to_string(lattice.CubeSize[0]) + " cells, from sample " + std::to_string(origin[0]) +
      " " + std::to_string(origin[1]) + " " + std::to_string(origin[2]) + "): update the source");
  }
  return r;
}

void ComputeSceneCubeRanges(
  const Scene& scene, const std::array<int, 3>& origin, CubeRanges& ranges)
{
  if (scene.Sparse)
  {
    ranges = SparseCubeRanges(scene, origin, ranges.Lattice);
    return;
  }
  switch (scene.Scalars->GetDataType())
  {
    vtkTemplateMacro(RangesTyped<VTK_TT>(scene.Scalars, scene.Dims, origin, ranges));
  }
}

void ComputeBlockCubeRanges(const Scene& scene, const int wholeExtent[6],
  const std::array<int, 3>& begin, const std::array<int, 3>& end, CubeRanges& ranges)
{
  if (scene.Sparse)
  {
    // The block must be the cubes the source computed (a rank's slabs of the whole lattice):
    // copied, with the cube index offset of the cube extent in the whole extent.
    const CubeRanges& r = scene.Sparse->Ranges;
    const int* cubes = scene.Sparse->GetCubeExtent();
    const CubeLattice& L = ranges.Lattice;
    bool same = L.CubeSize == r.Lattice.CubeSize;
    for (int a = 0; same && a < 3; ++a)
    {
      same = begin[a] < end[a] && cubes[2 * a] - wholeExtent[2 * a] == L.FirstSample(a, begin[a]) &&
        cubes[2 * a + 1] - wholeExtent[2 * a] == L.LastSample(a, end[a] - 1) &&
        r.Lattice.CubeDims[a] == end[a] - begin[a];
    }
    if (!same)
    {
      throw std::invalid_argument("the sparse input's cubes are not the block of the lattice "
                                  "asked for (a piece of a sparse input cannot move in place)");
    }
    for (int k = begin[2]; k < end[2]; ++k)
    {
      for (int j = begin[1]; j < end[1]; ++j)
      {
        for (int i = begin[0]; i < end[0]; ++i)
        {
          const std::int64_t from = r.Lattice.CubeIndex(i - begin[0], j - begin[1], k - begin[2]);
          const std::int64_t to = L.CubeIndex(i, j, k);
          ranges.Minimum[to] = r.Minimum[from];
          ranges.Maximum[to] = r.Maximum[from];
        }
      }
    }
    return;
  }
  switch (scene.Scalars->GetDataType())
  {
    vtkTemplateMacro(BlockRangesTyped<VTK_TT>(
      scene.Scalars, scene.Input->GetExtent(), wholeExtent, begin, end, ranges));
  }
}

std::int64_t BuildSceneCellMask(const Scene& scene, const ClassificationTables& tables,
  Occupancy& occupancy, int firstPlane, int lastPlane)
{
  if (scene.Sparse)
  {
    // The mask is one bit per cell of dense samples; a sparse volume keeps its first level
    // only (CastRaysSparse does not use a mask: the picture is the same).
    occupancy.Cells = CellMask();
    return 0;
  }
  switch (scene.Scalars->GetDataType())
  {
    vtkTemplateMacro(return CellMaskTyped<VTK_TT>(scene, tables, occupancy, firstPlane, lastPlane));
  }
  return 0;
}

bool ComputeSceneCubeOpticalDensity(const Scene& scene, const ClassificationTables& tables,
  const Occupancy& occupancy, int axis, int firstSlab, int endSlab, std::vector<float>& density)
{
  if (scene.Sparse || !scene.Scalars || !scene.Property || tables.Size < 2 ||
    density.size() != occupancy.NonEmpty.size() ||
    occupancy.NonEmpty.size() != static_cast<std::size_t>(occupancy.Lattice.GetNumberOfCubes()))
  {
    return false;
  }
  switch (scene.Scalars->GetDataType())
  {
    vtkTemplateMacro(
      CubeDensityTyped<VTK_TT>(scene, tables, occupancy, axis, firstSlab, endSlab, density));
    default:
      return false;
  }
  return true;
}

std::vector<float> ComputeSceneCubeOpticalDensity(
  const Scene& scene, const ClassificationTables& tables, const Occupancy& occupancy)
{
  std::vector<float> density(occupancy.NonEmpty.size(), 0.0f);
  if (!ComputeSceneCubeOpticalDensity(
        scene, tables, occupancy, 2, 0, occupancy.Lattice.CubeDims[2], density))
  {
    return {};
  }
  return density;
}

bool SceneGradientsPack(const Scene& scene)
{
  if (!scene.Sparse && scene.Scalars)
  {
    switch (scene.Scalars->GetDataType())
    {
      vtkTemplateMacro(return PackedGradients<VTK_TT>::value);
    }
  }
  return false;
}

bool SceneGradientsPackExactly(const Scene& scene)
{
  if (!scene.Sparse && scene.Scalars)
  {
    switch (scene.Scalars->GetDataType())
    {
      vtkTemplateMacro(return ExactPackedGradients<VTK_TT>::value);
    }
  }
  return false;
}

void ComputeSceneGradientSlices(const Scene& scene, double lo, double hi, int axis, int first,
  int last, float* gradient, bool packed, std::vector<double>& sliceMax, double& unit,
  const int* maxBox)
{
  if (scene.Sparse)
  {
    if (gradient)
    {
      throw std::invalid_argument("the gradients of a sparse input are computed at the samples, "
                                  "never stored");
    }
    ComputeBrickGradientSlices(scene.Sparse->Store, { { 0, 0, 0 } },
      { { scene.Dims[0], scene.Dims[1], scene.Dims[2] } },
      { { scene.Spacing[0], scene.Spacing[1], scene.Spacing[2] } }, lo, hi, axis, first, last,
      maxBox, sliceMax, unit);
    return;
  }
  switch (scene.Scalars->GetDataType())
  {
    vtkTemplateMacro(GradientSlicesTyped<VTK_TT>(scene.Scalars, scene.Dims, scene.Spacing, lo, hi,
      axis, first, last, gradient, packed, sliceMax, unit, maxBox));
  }
}

void ComputeSceneGradients(const Scene& scene, std::vector<float>& gradient, double& maxMagnitude,
  double& unit, const int* maxBox, bool store, bool packed)
{
  if (scene.Sparse)
  {
    if (maxBox)
    {
      throw std::invalid_argument("gradient maxima over a box of a sparse input are not available");
    }
    // Never stored: computed at the samples from the bricks (the same bits).
    gradient = std::vector<float>();
    const double* range = scene.Sparse->GetScalarRange();
    ComputeBrickGradientMaximum(scene.Sparse->Store, { { 0, 0, 0 } },
      { { scene.Dims[0], scene.Dims[1], scene.Dims[2] } },
      { { scene.Spacing[0], scene.Spacing[1], scene.Spacing[2] } }, range[0], range[1],
      maxMagnitude, unit);
    return;
  }
  switch (scene.Scalars->GetDataType())
  {
    vtkTemplateMacro(GradientsTyped<VTK_TT>(scene.Scalars, scene.Dims, scene.Spacing, gradient,
      maxMagnitude, unit, maxBox, store, packed));
  }
}

//------------------------------------------------------------------------------
namespace
{
// Whether `f` is 1 at every gradient magnitude: clamped, with every node at 1 (between two
// nodes of 1 the curve is 1 whatever its midpoint and sharpness). That is VTK's default gradient
// opacity, which vtkVolumeProperty::GetGradientOpacity() creates whenever anyone asks for it (VTK's
// fixed-point mapper does): it changes no opacity, and taking it would cost a gradient and
// an opacity correction per sample (3x the casting time of an unshaded scene), so it is taken
// as none.
bool IsOneEverywhere(vtkPiecewiseFunction* f)
{
  if (!f || !f->GetClamping() || f->GetSize() < 1)
  {
    return false;
  }
  double node[4];
  for (int i = 0; i < f->GetSize(); ++i)
  {
    f->GetNodeValue(i, node);
    if (node[1] != 1.0)
    {
      return false;
    }
  }
  return true;
}
} // anonymous namespace

std::string GatherProperty(vtkVolume* vol, int blendMode, Scene& scene)
{
  if (blendMode != vtkVolumeMapper::COMPOSITE_BLEND)
  {
    return "Only composite blending is supported (blend mode " + std::to_string(blendMode) + ").";
  }
  scene.Property = vol->GetProperty();
  if (!scene.Property)
  {
    return "The volume has no vtkVolumeProperty.";
  }
  scene.Opacity = scene.Property->GetScalarOpacity();
  if (scene.Property->GetColorChannels() == 3)
  {
    scene.Color = scene.Property->GetRGBTransferFunction();
  }
  else
  {
    scene.Gray = scene.Property->GetGrayTransferFunction();
  }
  if (!scene.Opacity || scene.Opacity->GetSize() == 0)
  {
    return "The scalar opacity transfer function is missing or has no points.";
  }
  if ((scene.Color && scene.Color->GetSize() == 0) || (scene.Gray && scene.Gray->GetSize() == 0) ||
    (!scene.Color && !scene.Gray))
  {
    return "The colour transfer function is missing or has no points.";
  }
  if (!scene.Property->GetDisableGradientOpacity() && scene.Property->HasGradientOpacity() &&
    !IsOneEverywhere(scene.Property->GetGradientOpacity()))
  {
    scene.GradientOpacity = scene.Property->GetGradientOpacity();
  }
  return std::string();
}

std::string GatherInput(vtkImageData* input, vtkAbstractVolumeMapper* mapper, Scene& scene)
{
  scene.Input = input;
  if (!scene.Input)
  {
    return "No input image.";
  }
  scene.Input->GetDimensions(scene.Dims);
  const int* ext = scene.Input->GetExtent();
  if (ext[0] > ext[1] || ext[2] > ext[3] || ext[4] > ext[5])
  {
    return "The input has an empty extent.";
  }
  scene.Sparse = vtkPARCSparseVolume::GetData(scene.Input);
  if (scene.Sparse)
  {
    const int* box = scene.Sparse->GetExtent();
    if (!std::equal(ext, ext + 6, box))
    {
      return "The input's sparse volume does not cover its extent.";
    }
    scene.Scalars = scene.Sparse->GetScalarsStandIn();
    scene.Input->GetSpacing(scene.Spacing);
    if (!(scene.Spacing[0] > 0 && scene.Spacing[1] > 0 && scene.Spacing[2] > 0))
    {
      return "The input's spacing must be positive.";
    }
    return std::string();
  }
  int cellFlag = 0;
  scene.Scalars = vtkAbstractMapper::GetScalars(scene.Input, mapper->GetScalarMode(),
    mapper->GetArrayAccessMode(), mapper->GetArrayId(), mapper->GetArrayName(), cellFlag);
  if (!scene.Scalars)
  {
    return "The input has no scalars to render.";
  }
  if (cellFlag)
  {
    return "Cell scalars are not supported; the ray caster interpolates point scalars.";
  }
  if (scene.Scalars->GetNumberOfComponents() != 1)
  {
    return "The scalars have " + std::to_string(scene.Scalars->GetNumberOfComponents()) +
      " components; only one-component scalars are supported.";
  }
  if (scene.Scalars->GetNumberOfTuples() != scene.Input->GetNumberOfPoints())
  {
    return "The scalars have " + std::to_string(scene.Scalars->GetNumberOfTuples()) +
      " tuples for " + std::to_string(scene.Input->GetNumberOfPoints()) + " points.";
  }
  scene.Input->GetSpacing(scene.Spacing);
  if (!(scene.Spacing[0] > 0 && scene.Spacing[1] > 0 && scene.Spacing[2] > 0))
  {
    std::ostringstream os;
    os << "The input's spacing (" << scene.Spacing[0] << ", " << scene.Spacing[1] << ", "
       << scene.Spacing[2] << ") must be positive.";
    return os.str();
  }
  const double det = scene.Input->GetDirectionMatrix()->Determinant();
  if (!(std::fabs(det) > 1e-12) || !std::isfinite(det))
  {
    std::ostringstream os;
    os << "The input's direction matrix is singular (determinant " << det
       << "); it must be invertible.";
    return os.str();
  }
  return std::string();
}

void RequestSparseInput(vtkInformation* info, int level, int axis, const int* cubeExtent,
  const OpacitySupport* load, int apron)
{
  if (info)
  {
    info->Remove(vtkPARCSparseVolume::REQUEST_CUBE_EXTENT());
    info->Remove(vtkPARCSparseVolume::REQUEST_BRICK_APRON());
    vtkPARCSparseVolume::SetLoadRequest(info, nullptr);
  }
  if (!info || !info->Has(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()))
  {
    return;
  }
  int whole[6];
  info->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), whole);
  try
  {
    const CubeLattice lattice = SlabLayout::FromLevel(whole, level, axis).Lattice;
    info->Set(vtkPARCSparseVolume::REQUEST_CUBE_SIZE(), lattice.CubeSize.data(), 3);
    if (cubeExtent)
    {
      info->Set(vtkPARCSparseVolume::REQUEST_CUBE_EXTENT(), cubeExtent, 6);
    }
    vtkPARCSparseVolume::SetLoadRequest(info, load);
    info->Set(vtkPARCSparseVolume::REQUEST_BRICK_APRON(), apron);
  }
  catch (const std::exception&)
  {
    // An empty whole extent: nothing to ask (rendering reports it).
  }
}

void UpdateSparseInput(vtkAlgorithm* producer, int port, int level, int axis,
  const int* updateExtent, const int* cubeExtent, const OpacitySupport* load, int apron)
{
  if (!producer)
  {
    return;
  }
  producer->UpdateInformation();
  vtkInformation* info = producer->GetOutputInformation(port);
  RequestSparseInput(info, level, axis, cubeExtent, load, apron);
  vtkPARCSparseVolume* sparse = vtkPARCSparseVolume::GetData(producer->GetOutputDataObject(port));
  if (sparse && info->Has(vtkPARCSparseVolume::REQUEST_CUBE_SIZE()))
  {
    // Other cubes than it holds (the level, the axis or the piece changed): read again.
    const int* c = info->Get(vtkPARCSparseVolume::REQUEST_CUBE_SIZE());
    const int* held = sparse->GetCubeExtent();
    // Or it lacks bricks the classification needs: read again for them.
    if (c[0] != sparse->GetCubeSize(0) || c[1] != sparse->GetCubeSize(1) ||
      c[2] != sparse->GetCubeSize(2) ||
      (cubeExtent && !std::equal(cubeExtent, cubeExtent + 6, held)) ||
      !(load ? sparse->HasBricksFor(*load) : sparse->GetLoadedAll()) ||
      sparse->GetBrickApron() < apron)
    {
      producer->Modified();
    }
  }
  if (updateExtent)
  {
    producer->UpdateExtent(updateExtent);
  }
  else
  {
    producer->Update();
  }
  info->Remove(vtkPARCSparseVolume::REQUEST_CUBE_SIZE());
  info->Remove(vtkPARCSparseVolume::REQUEST_CUBE_EXTENT());
  info->Remove(vtkPARCSparseVolume::REQUEST_BRICK_APRON());
  vtkPARCSparseVolume::SetLoadRequest(info, nullptr);
}

void BuildTables(const Scene& scene, double scalarMin, double scalarMax, ClassificationTables& t)
{
  t.ScalarMin = scalarMin;
  t.ScalarMax = scalarMax;
  // Integer data: k entries per integer value, so that every k-th entry sits exactly on a value
  // the voxels hold and lookups of voxel values are exact; otherwise 4096 entries. k is 1 where
  // the range exceeds 128 (8-bit data over most of its range: as many entries as values), else
  // floor(256 / range), the most that keep the table within 257 entries: interpolated samples fall
  // between the integers, and with one entry per integer a transfer function's detail there
  // (a node at 68.7 on data in [60, 72]) was interpolated away, an error that compounds along
  // a ray (differential seed 8514: RMSE 0.037 against the reference at every step).
  const int type = scene.Scalars ? scene.Scalars->GetDataType() : VTK_FLOAT;
  const bool integral = type != VTK_FLOAT && type != VTK_DOUBLE;
  const double range = t.ScalarMax - t.ScalarMin;
  const int perInteger = range >= 1 && range < 256 ? std::max(1, static_cast<int>(256 / range)) : 1;
  t.Size =
    integral && range >= 1 && range < 65536 ? static_cast<int>(range) * perInteger + 1 : 4096;
  if (!(t.ScalarMax > t.ScalarMin))
  {
    // Constant volume (or no data); a step that 1e45 + 1 would not make.
    t.ScalarMax = t.ScalarMin + std::max(1.0, std::ldexp(std::fabs(t.ScalarMin), -20));
    t.Size = 2;
  }
  if (!std::isfinite(t.ScalarMin) || !std::isfinite(t.ScalarMax))
  {
    t.ScalarMin = 0;
    t.ScalarMax = 1;
  }
  t.Opacity.resize(t.Size);
  t.Color.resize(3 * static_cast<std::size_t>(t.Size));
  // Entry i at ScalarMin + i * dx, the scalar the lookup maps to it (and OpacitySupport::FromTable
  // gives it), equal to GetValue / GetColor there (see SampleExactly).
  const double dx = (t.ScalarMax - t.ScalarMin) / (t.Size - 1);
  SampleFunction(scene.Opacity, t.ScalarMin, dx, t.Size, t.Opacity.data());
  if (scene.Color)
  {
    SampleColors(scene.Color, t.ScalarMin, dx, t.Size, t.Color.data());
  }
  else
  {
    std::vector<float> gray(t.Size);
    SampleFunction(scene.Gray, t.ScalarMin, dx, t.Size, gray.data());
    for (int i = 0; i < t.Size; ++i)
    {
      t.Color[3 * i] = t.Color[3 * i + 1] = t.Color[3 * i + 2] = gray[i];
    }
  }
  // Colour in [0, 1] (NaN to 0): premultiplied, it never exceeds the opacity.
  for (float& c : t.Color)
  {
    c = std::min(1.0f, std::max(0.0f, c));
  }
}

OpacitySupport VisibleValues(const ClassificationTables& t)
{
  return OpacitySupport::FromTable(
    t.Opacity.data(), t.Size, t.ScalarMin, (t.ScalarMax - t.ScalarMin) / (t.Size - 1));
}

void BuildGradientOpacityTable(const Scene& scene, double gradientMax, ClassificationTables& t)
{
  t.GradientOpacity.clear();
  if (!scene.GradientOpacity)
  {
    return;
  }
  // Entry j at j * GradientMax / 1023, the magnitude the lookup maps to it.
  t.GradientMax = gradientMax > 0 ? gradientMax : 1;
  t.GradientOpacity.resize(1024);
  SampleFunction(scene.GradientOpacity, 0.0, t.GradientMax / 1023, 1024, t.GradientOpacity.data());
}

void SampleFunction(vtkPiecewiseFunction* function, double x0, double dx, int size, float* table)
{
  SampleExactly(function, x0, dx, size, table);
}

void SampleColors(vtkColorTransferFunction* function, double x0, double dx, int size, float* table)
{
  SampleExactly(function, x0, dx, size, table);
}

} // namespace vtkparc
