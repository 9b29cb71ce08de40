// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
#include "vtkParallelRayCastMapper.h"

#include "vtkPARCCubeGrid.h"
#include "vtkPARCOpacitySupport.h"
#include "vtkPARCRayCaster.h"

#include "vtkAlgorithm.h"
#include "vtkCamera.h"
#include "vtkColorTransferFunction.h"
#include "vtkCommand.h"
#include "vtkDataArray.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkLight.h"
#include "vtkLightCollection.h"
#include "vtkMatrix3x3.h"
#include "vtkMatrix4x4.h"
#include "vtkObjectFactory.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkRayCastImageDisplayHelper.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkSmartPointer.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <vector>

vtkStandardNewMacro(vtkParallelRayCastMapper);

namespace
{
using Clock = std::chrono::steady_clock;
double Milliseconds(Clock::time_point a)
{
  return std::chrono::duration<double, std::milli>(Clock::now() - a).count();
}

vtkparc::Matrix4 ToMatrix4(vtkMatrix4x4* m)
{
  vtkparc::Matrix4 r{};
  for (int i = 0; i < 4; ++i)
  {
    for (int j = 0; j < 4; ++j)
    {
      r[4 * i + j] = m->GetElement(i, j);
    }
  }
  return r;
}
} // anonymous namespace

//------------------------------------------------------------------------------
class vtkParallelRayCastMapper::vtkInternals
{
public:
  // What the cached voxel-derived state (cube ranges, gradients) was built from.
  vtkDataArray* Scalars = nullptr; // compared, never dereferenced
  vtkMTimeType ScalarsMTime = 0;
  vtkMTimeType InputMTime = 0;
  int LevelInUse = -2;
  std::array<int, 3> Dims{ { 0, 0, 0 } };
  vtkparc::CubeRanges Ranges;
  double ScalarRange[2] = { 0, 1 };
  std::vector<float> Gradient;
  double GradientMax = 0;
  bool HaveGradient = false;

  // Classification, rebuilt when the transfer functions or the step change.
  vtkMTimeType ClassifiedTime = 0;
  double ClassifiedStep = -1;
  bool ClassifiedRanges = false;
  vtkparc::ClassificationTables Tables;
  vtkparc::Occupancy Occupancy;

  // Per frame.
  vtkparc::RayGeometry Geometry;
  vtkparc::RayBounds Bounds;
  std::vector<float> RGBA, Depth, MaxDistance;
  std::vector<unsigned char> Bytes;
  vtkSmartPointer<vtkImageData> LastImage;
  bool LastImageStale = true;
  vtkSmartPointer<vtkRayCastImageDisplayHelper> Display;
  double LastCastSeconds = 0;
};

//------------------------------------------------------------------------------
vtkParallelRayCastMapper::vtkParallelRayCastMapper()
  : Internals(new vtkInternals)
{
  vtkparc::EnsureThreadedSMPBackend();
  this->Internals->Display = vtkSmartPointer<vtkRayCastImageDisplayHelper>::Take(vtkRayCastImageDisplayHelper::New());
  if (this->Internals->Display)
  {
    this->Internals->Display->PreMultipliedColorsOn();
    this->Internals->Display->SetPixelScale(1.0);
  }
}

//------------------------------------------------------------------------------
vtkParallelRayCastMapper::~vtkParallelRayCastMapper()
{
  delete this->Internals;
}

//------------------------------------------------------------------------------
int vtkParallelRayCastMapper::FillInputPortInformation(int port, vtkInformation* info)
{
  this->Superclass::FillInputPortInformation(port, info);
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkImageData");
  return 1;
}

//------------------------------------------------------------------------------
void vtkParallelRayCastMapper::ReleaseGraphicsResources(vtkWindow* window)
{
  if (this->Internals->Display)
  {
    this->Internals->Display->ReleaseGraphicsResources(window);
  }
}

//------------------------------------------------------------------------------
namespace
{
// Everything Render() needs from the scene, gathered and validated first.
struct Scene
{
  vtkImageData* Input = nullptr;
  vtkDataArray* Scalars = nullptr;
  vtkVolumeProperty* Property = nullptr;
  vtkPiecewiseFunction* Opacity = nullptr;
  vtkColorTransferFunction* Color = nullptr;
  vtkPiecewiseFunction* Gray = nullptr;
  vtkPiecewiseFunction* GradientOpacity = nullptr;
  int Dims[3] = { 0, 0, 0 };
  double Spacing[3] = { 1, 1, 1 };
  double WorldSpacing[3] = { 1, 1, 1 };
  vtkparc::Matrix4 WorldFromIndex{};
};

template <typename T>
void CastTyped(vtkParallelRayCastMapper* self, const Scene& scene, const vtkparc::ClassificationTables& tables,
  const vtkparc::ShadingParameters& shading, const vtkparc::Occupancy& occupancy, const vtkparc::RayBounds* bounds,
  const vtkparc::RayGeometry& geometry, const vtkparc::CastOptions& options, const float* maxDistance,
  const float* gradient, bool reference, double referenceStep, std::vector<float>& rgba, std::vector<float>& depth,
  vtkparc::CastStatistics& stats)
{
  vtkparc::VolumeSamples<T> volume;
  volume.Data = static_cast<const T*>(scene.Scalars->GetVoidPointer(0));
  volume.Dims = { { scene.Dims[0], scene.Dims[1], scene.Dims[2] } };
  volume.Spacing = { { scene.Spacing[0], scene.Spacing[1], scene.Spacing[2] } };
  volume.Gradient = gradient;
  volume.Linear = scene.Property->GetInterpolationType() != VTK_NEAREST_INTERPOLATION;
  if (!reference)
  {
    vtkparc::CastRays(volume, tables, shading, occupancy, bounds, geometry, options, maxDistance, rgba, depth, stats);
    return;
  }
  vtkparc::ReferenceFunctions fn;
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
  const double minSpacing = std::min({ scene.WorldSpacing[0], scene.WorldSpacing[1], scene.WorldSpacing[2] });
  vtkparc::ReferenceCast(volume, fn, shading, geometry, referenceStep * minSpacing, maxDistance, rgba);
  depth.assign(rgba.size() / 4, std::numeric_limits<float>::infinity());
  stats = vtkparc::CastStatistics();
  (void)self;
}

template <typename T>
void RangesTyped(vtkDataArray* scalars, const int dims[3], vtkparc::CubeRanges& ranges)
{
  vtkparc::SampleBlock<T> block;
  block.Data = static_cast<const T*>(scalars->GetVoidPointer(0));
  block.Dims = { { dims[0], dims[1], dims[2] } };
  vtkparc::ComputeCubeRanges(block, { { 0, 0, 0 } }, ranges.Lattice.CubeDims, ranges);
}

template <typename T>
void GradientsTyped(vtkDataArray* scalars, const int dims[3], const double spacing[3], std::vector<float>& g, double& gmax)
{
  vtkparc::VolumeSamples<T> volume;
  volume.Data = static_cast<const T*>(scalars->GetVoidPointer(0));
  volume.Dims = { { dims[0], dims[1], dims[2] } };
  volume.Spacing = { { spacing[0], spacing[1], spacing[2] } };
  vtkparc::ComputeGradients(volume, g, gmax);
}
} // anonymous namespace

//------------------------------------------------------------------------------
void vtkParallelRayCastMapper::Render(vtkRenderer* ren, vtkVolume* vol)
{
  vtkInternals& in = *this->Internals;
  const auto frameStart = Clock::now();
  this->NumberOfRays = this->NumberOfSamples = this->NumberOfVisibleSamples = 0;
  this->NumberOfEarlyTerminatedRays = 0;
  this->ClassificationTime = this->ScanConversionTime = this->CastingTime = this->DisplayTime = 0;
  if (!ren || !vol)
  {
    vtkErrorMacro(<< "Render needs a renderer and a volume.");
    return;
  }

  // ---- the scene, validated: any problem is an error and nothing is drawn
  Scene scene;
  if (this->GetInputAlgorithm())
  {
    this->GetInputAlgorithm()->Update();
  }
  scene.Input = vtkImageData::SafeDownCast(this->GetInput());
  if (!scene.Input)
  {
    vtkErrorMacro(<< "No input image.");
    return;
  }
  scene.Input->GetDimensions(scene.Dims);
  const int* ext = scene.Input->GetExtent();
  if (ext[0] > ext[1] || ext[2] > ext[3] || ext[4] > ext[5])
  {
    vtkErrorMacro(<< "The input has an empty extent.");
    return;
  }
  int cellFlag = 0;
  scene.Scalars = vtkAbstractMapper::GetScalars(
    scene.Input, this->ScalarMode, this->ArrayAccessMode, this->ArrayId, this->ArrayName, cellFlag);
  if (!scene.Scalars)
  {
    vtkErrorMacro(<< "The input has no scalars to render.");
    return;
  }
  if (cellFlag)
  {
    vtkErrorMacro(<< "Cell scalars are not supported; the ray caster interpolates point scalars.");
    return;
  }
  if (scene.Scalars->GetNumberOfComponents() != 1)
  {
    vtkErrorMacro(<< "The scalars have " << scene.Scalars->GetNumberOfComponents()
                  << " components; only one-component scalars are supported.");
    return;
  }
  if (scene.Scalars->GetNumberOfTuples() != scene.Input->GetNumberOfPoints())
  {
    vtkErrorMacro(<< "The scalars have " << scene.Scalars->GetNumberOfTuples() << " tuples for "
                  << scene.Input->GetNumberOfPoints() << " points.");
    return;
  }
  scene.Input->GetSpacing(scene.Spacing);
  if (!(scene.Spacing[0] > 0 && scene.Spacing[1] > 0 && scene.Spacing[2] > 0))
  {
    vtkErrorMacro(<< "The input's spacing (" << scene.Spacing[0] << ", " << scene.Spacing[1] << ", "
                  << scene.Spacing[2] << ") must be positive.");
    return;
  }
  if (this->BlendMode != vtkVolumeMapper::COMPOSITE_BLEND)
  {
    vtkErrorMacro(<< "Only composite blending is supported (blend mode " << this->BlendMode << ").");
    return;
  }
  scene.Property = vol->GetProperty();
  if (!scene.Property)
  {
    vtkErrorMacro(<< "The volume has no vtkVolumeProperty.");
    return;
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
    vtkErrorMacro(<< "The scalar opacity transfer function is missing or has no points.");
    return;
  }
  if ((scene.Color && scene.Color->GetSize() == 0) || (scene.Gray && scene.Gray->GetSize() == 0) ||
    (!scene.Color && !scene.Gray))
  {
    vtkErrorMacro(<< "The colour transfer function is missing or has no points.");
    return;
  }
  if (!scene.Property->GetDisableGradientOpacity() && scene.Property->HasGradientOpacity())
  {
    scene.GradientOpacity = scene.Property->GetGradientOpacity();
  }
  if (!in.Display)
  {
    vtkErrorMacro(<< "No vtkRayCastImageDisplayHelper override is registered; link or import "
                     "VTK::RenderingVolumeOpenGL2.");
    return;
  }

  // World <- index: the volume's matrix times the image's index-to-physical map.
  vtkNew<vtkMatrix4x4> worldFromIndex;
  {
    vtkNew<vtkMatrix4x4> dataFromIndex;
    vtkMatrix3x3* dir = scene.Input->GetDirectionMatrix();
    const double* origin = scene.Input->GetOrigin();
    for (int r = 0; r < 3; ++r)
    {
      for (int c = 0; c < 3; ++c)
      {
        dataFromIndex->SetElement(r, c, dir->GetElement(r, c) * scene.Spacing[c]);
      }
      // Index (0,0,0) of the array is the extent's first sample.
      double o = origin[r];
      for (int c = 0; c < 3; ++c)
      {
        o += dir->GetElement(r, c) * scene.Spacing[c] * ext[2 * c];
      }
      dataFromIndex->SetElement(r, 3, o);
    }
    vtkMatrix4x4::Multiply4x4(vol->GetMatrix(), dataFromIndex, worldFromIndex);
  }
  scene.WorldFromIndex = ToMatrix4(worldFromIndex);
  for (int c = 0; c < 3; ++c)
  {
    scene.WorldSpacing[c] = std::sqrt(worldFromIndex->GetElement(0, c) * worldFromIndex->GetElement(0, c) +
      worldFromIndex->GetElement(1, c) * worldFromIndex->GetElement(1, c) +
      worldFromIndex->GetElement(2, c) * worldFromIndex->GetElement(2, c));
  }
  if (this->ReportProgress)
  {
    double progress = 0;
    this->InvokeEvent(vtkCommand::VolumeMapperRenderProgressEvent, &progress);
  }

  // ---- voxel-derived state: cube ranges (and gradients when shading needs them)
  auto stageStart = Clock::now();
  int level = this->PARCLevel;
  if (level < 0)
  {
    const int cells = std::max({ scene.Dims[0], scene.Dims[1], scene.Dims[2] }) - 1;
    level = 0;
    while (level < 12 && std::ceil(cells / std::ldexp(1.0, level)) > 4)
    {
      ++level;
    }
  }
  const bool inputChanged = in.Scalars != scene.Scalars || in.ScalarsMTime != scene.Scalars->GetMTime() ||
    in.InputMTime != scene.Input->GetMTime() ||
    in.Dims != std::array<int, 3>{ { scene.Dims[0], scene.Dims[1], scene.Dims[2] } };
  try
  {
    if (inputChanged || in.LevelInUse != level)
    {
      in.Ranges.Reset(vtkparc::CubeLattice::FromLevel(scene.Dims, level));
      switch (scene.Scalars->GetDataType())
      {
        vtkTemplateMacro(RangesTyped<VTK_TT>(scene.Scalars, scene.Dims, in.Ranges));
        default:
          vtkErrorMacro(<< "Unsupported scalar type " << scene.Scalars->GetDataTypeAsString() << ".");
          return;
      }
      in.LevelInUse = level;
      in.ClassifiedRanges = false;
    }
    if (inputChanged)
    {
      scene.Scalars->GetRange(in.ScalarRange, 0);
      in.HaveGradient = false;
      in.Gradient.clear();
      in.ClassifiedTime = 0;
    }
    const bool needGradient = scene.Property->GetShade() || scene.GradientOpacity;
    if (needGradient && !in.HaveGradient)
    {
      switch (scene.Scalars->GetDataType())
      {
        vtkTemplateMacro(GradientsTyped<VTK_TT>(scene.Scalars, scene.Dims, scene.Spacing, in.Gradient, in.GradientMax));
      }
      in.HaveGradient = true;
    }
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< "Cannot prepare the volume: " << e.what());
    return;
  }
  in.Scalars = scene.Scalars;
  in.ScalarsMTime = scene.Scalars->GetMTime();
  in.InputMTime = scene.Input->GetMTime();
  in.Dims = { { scene.Dims[0], scene.Dims[1], scene.Dims[2] } };

  // ---- sample distance
  const double minSpacing = std::min({ scene.WorldSpacing[0], scene.WorldSpacing[1], scene.WorldSpacing[2] });
  double step = this->SampleDistance > 0 ? this->SampleDistance : 0.5 * minSpacing;
  if (this->LockSampleDistanceToInputSpacing)
  {
    const double average = (scene.WorldSpacing[0] + scene.WorldSpacing[1] + scene.WorldSpacing[2]) / 3;
    const double voxels = static_cast<double>(scene.Dims[0]) * scene.Dims[1] * scene.Dims[2];
    step = average / 200.0 * std::cbrt(voxels / 8.0);
  }
  this->SampleDistanceInUse = step;

  // ---- classification: tables as the casting looks them up, and the cubes they make visible
  vtkMTimeType tfTime = std::max(scene.Property->GetMTime(), scene.Opacity->GetMTime());
  tfTime = std::max(tfTime, scene.Color ? scene.Color->GetMTime() : scene.Gray->GetMTime());
  if (scene.GradientOpacity)
  {
    tfTime = std::max(tfTime, scene.GradientOpacity->GetMTime());
  }
  if (tfTime != in.ClassifiedTime || step != in.ClassifiedStep || !in.ClassifiedRanges)
  {
    vtkparc::ClassificationTables& t = in.Tables;
    t.ScalarMin = in.ScalarRange[0];
    t.ScalarMax = in.ScalarRange[1];
    // Integer data: one entry per integer value, so the entries sit exactly on the values the
    // voxels hold and lookups of voxel values are exact; otherwise 4096 entries.
    const int type = scene.Scalars->GetDataType();
    const bool integral = type != VTK_FLOAT && type != VTK_DOUBLE;
    const double range = t.ScalarMax - t.ScalarMin;
    t.Size = integral && range >= 1 && range < 65536 ? static_cast<int>(range) + 1 : 4096;
    if (t.ScalarMax <= t.ScalarMin)
    {
      t.ScalarMax = t.ScalarMin + 1; // constant volume
      t.Size = 2;
    }
    t.Opacity.resize(t.Size);
    t.Color.resize(3 * static_cast<std::size_t>(t.Size));
    scene.Opacity->GetTable(t.ScalarMin, t.ScalarMax, t.Size, t.Opacity.data());
    if (scene.Color)
    {
      scene.Color->GetTable(t.ScalarMin, t.ScalarMax, t.Size, t.Color.data());
    }
    else
    {
      std::vector<float> gray(t.Size);
      scene.Gray->GetTable(t.ScalarMin, t.ScalarMax, t.Size, gray.data());
      for (int i = 0; i < t.Size; ++i)
      {
        t.Color[3 * i] = t.Color[3 * i + 1] = t.Color[3 * i + 2] = gray[i];
      }
    }
    t.CorrectForStep(step, scene.Property->GetScalarOpacityUnitDistance());
    t.GradientOpacity.clear();
    if (scene.GradientOpacity)
    {
      t.GradientMax = in.GradientMax > 0 ? in.GradientMax : 1;
      t.GradientOpacity.resize(1024);
      scene.GradientOpacity->GetTable(0, t.GradientMax, 1024, t.GradientOpacity.data());
    }
    const auto support = vtkparc::OpacitySupport::FromTable(
      t.Opacity.data(), t.Size, t.ScalarMin, (t.ScalarMax - t.ScalarMin) / (t.Size - 1));
    in.Occupancy.Lattice = in.Ranges.Lattice;
    this->NumberOfNonEmptyCubes = vtkparc::ClassifyCubes(in.Ranges, support, in.Occupancy.NonEmpty);
    in.Occupancy.BuildFaces();
    in.ClassifiedTime = tfTime;
    in.ClassifiedStep = step;
    in.ClassifiedRanges = true;
  }
  this->ClassificationTime = Milliseconds(stageStart);

  // ---- image size and ray geometry
  const int* size = ren->GetSize();
  const int* origin = ren->GetOrigin();
  if (size[0] < 1 || size[1] < 1)
  {
    return;
  }
  if (this->AutoAdjustSampleDistances)
  {
    const double allocated = vol->GetAllocatedRenderTime();
    if (in.LastCastSeconds > 0 && allocated > 0 && allocated < 1e6)
    {
      const double scale = std::sqrt(in.LastCastSeconds / allocated);
      this->ImageSampleDistance = std::min(std::max(this->ImageSampleDistance * scale,
        this->MinimumImageSampleDistance), this->MaximumImageSampleDistance);
    }
  }
  const int W = std::max(1, static_cast<int>(std::ceil(size[0] / this->ImageSampleDistance)));
  const int H = std::max(1, static_cast<int>(std::ceil(size[1] / this->ImageSampleDistance)));
  vtkparc::RayGeometry& g = in.Geometry;
  vtkCamera* camera = ren->GetActiveCamera();
  vtkMatrix4x4* projection = camera->GetCompositeProjectionTransformMatrix(ren->GetTiledAspectRatio(), -1, 1);
  vtkNew<vtkMatrix4x4> worldFromNDC, indexFromWorld;
  vtkMatrix4x4::Invert(projection, worldFromNDC);
  vtkMatrix4x4::Invert(worldFromIndex, indexFromWorld);
  g.WorldFromNDC = ToMatrix4(worldFromNDC);
  g.IndexFromWorld = ToMatrix4(indexFromWorld);
  camera->GetPosition(g.Eye.data());
  camera->GetDirectionOfProjection(g.ViewDirection.data());
  g.Perspective = !camera->GetParallelProjection();
  // Rays where the display helper shows texel centres: edge to edge over the viewport.
  g.EdgeToEdge = true;
  g.ViewportWidth = W;
  g.ViewportHeight = H;
  g.X0 = g.Y0 = 0;
  g.Width = W;
  g.Height = H;
  stageStart = Clock::now();
  try
  {
    g.Prepare();
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< "Bad camera or volume transform: " << e.what());
    return;
  }

  // ---- opaque geometry already drawn ends the rays at its depth
  const float* maxDistance = nullptr;
  if (ren->GetNumberOfPropsRendered() > 0 && ren->GetRenderWindow())
  {
    std::vector<float> z(static_cast<std::size_t>(size[0]) * size[1]);
    if (ren->GetRenderWindow()->GetZbufferData(
          origin[0], origin[1], origin[0] + size[0] - 1, origin[1] + size[1] - 1, z.data()))
    {
      in.MaxDistance.assign(static_cast<std::size_t>(W) * H, std::numeric_limits<float>::infinity());
      for (int j = 0; j < H; ++j)
      {
        const int wy = std::min(size[1] - 1, static_cast<int>((j + 0.5) * this->ImageSampleDistance));
        for (int i = 0; i < W; ++i)
        {
          const int wx = std::min(size[0] - 1, static_cast<int>((i + 0.5) * this->ImageSampleDistance));
          const float zv = z[static_cast<std::size_t>(wy) * size[0] + wx];
          if (zv < 1.0f)
          {
            in.MaxDistance[static_cast<std::size_t>(j) * W + i] = static_cast<float>(g.DepthToDistance(i, j, zv));
          }
        }
      }
      maxDistance = in.MaxDistance.data();
    }
  }

  // ---- shading: the first switched-on light, in the data frame
  vtkparc::ShadingParameters shading;
  shading.Enabled = scene.Property->GetShade() != 0;
  if (shading.Enabled)
  {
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
    // World direction -> data frame (index axes scaled by spacing): rotate by the inverse of
    // the linear part's rotation; with a pure rotation this is the transpose.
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
  }

  // ---- PARC bounds and casting
  vtkparc::CastOptions options;
  options.SampleDistance = step;
  options.SkipEmptySpace = this->SkipEmptySpace;
  options.EarlyTermination = this->EarlyRayTermination;
  options.EarlyTerminationOpacity = this->EarlyTerminationOpacity;
  const bool skip = this->SkipEmptySpace && !this->UseReferenceIntegrator;
  if (skip)
  {
    vtkparc::ScanConvert(in.Occupancy, g, in.Bounds);
  }
  this->ScanConversionTime = Milliseconds(stageStart);
  if (this->ReportProgress)
  {
    double progress = 0.1;
    this->InvokeEvent(vtkCommand::VolumeMapperRenderProgressEvent, &progress);
  }
  stageStart = Clock::now();
  vtkparc::CastStatistics stats;
  try
  {
    const float* gradient = in.HaveGradient ? in.Gradient.data() : nullptr;
    switch (scene.Scalars->GetDataType())
    {
      vtkTemplateMacro(CastTyped<VTK_TT>(this, scene, in.Tables, shading, in.Occupancy, skip ? &in.Bounds : nullptr, g,
        options, maxDistance, gradient, this->UseReferenceIntegrator, this->ReferenceStep, in.RGBA, in.Depth, stats));
    }
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< "Ray casting failed: " << e.what());
    return;
  }
  this->CastingTime = Milliseconds(stageStart);
  in.LastCastSeconds = Milliseconds(frameStart) / 1000.0;
  this->NumberOfRays = stats.Rays;
  this->NumberOfSamples = stats.Samples;
  this->NumberOfVisibleSamples = stats.VisibleSamples;
  this->NumberOfEarlyTerminatedRays = stats.EarlyTerminated;
  in.LastImageStale = true;
  if (this->ReportProgress)
  {
    double progress = 0.9;
    this->InvokeEvent(vtkCommand::VolumeMapperRenderProgressEvent, &progress);
  }

  // ---- display: the whole image (the helper maps its first and last texel centres to the
  // viewport's edges, which is where the rays were cast), as premultiplied 8-bit RGBA
  stageStart = Clock::now();
  {
    in.Bytes.resize(4 * static_cast<std::size_t>(W) * H);
    const std::size_t n = in.Bytes.size();
    for (std::size_t k = 0; k < n; ++k)
    {
      in.Bytes[k] = static_cast<unsigned char>(std::min(std::max(in.RGBA[k], 0.0f), 1.0f) * 255.0f + 0.5f);
    }
    int memory[2] = { W, H };
    int imageOrigin[2] = { 0, 0 };
    // Rays already end at opaque geometry: draw the image in front of it (near plane).
    in.Display->RenderTexture(vol, ren, memory, memory, memory, imageOrigin, 1e-6f, in.Bytes.data());
  }
  this->DisplayTime = Milliseconds(stageStart);
  if (this->ReportProgress)
  {
    double progress = 1.0;
    this->InvokeEvent(vtkCommand::VolumeMapperRenderProgressEvent, &progress);
  }
}

//------------------------------------------------------------------------------
vtkImageData* vtkParallelRayCastMapper::GetLastImage()
{
  vtkInternals& in = *this->Internals;
  if (in.RGBA.empty())
  {
    return nullptr;
  }
  if (in.LastImageStale || !in.LastImage)
  {
    auto image = vtkSmartPointer<vtkImageData>::New();
    image->SetDimensions(in.Geometry.Width, in.Geometry.Height, 1);
    vtkNew<vtkFloatArray> rgba, depth;
    rgba->SetName("RGBA");
    rgba->SetNumberOfComponents(4);
    rgba->SetNumberOfTuples(static_cast<vtkIdType>(in.Depth.size()));
    std::copy(in.RGBA.begin(), in.RGBA.end(), rgba->GetPointer(0));
    depth->SetName("Depth");
    depth->SetNumberOfTuples(static_cast<vtkIdType>(in.Depth.size()));
    std::copy(in.Depth.begin(), in.Depth.end(), depth->GetPointer(0));
    image->GetPointData()->SetScalars(rgba);
    image->GetPointData()->AddArray(depth);
    in.LastImage = image;
    in.LastImageStale = false;
  }
  return in.LastImage;
}

//------------------------------------------------------------------------------
void vtkParallelRayCastMapper::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "SampleDistance: " << this->SampleDistance << "\n";
  os << indent << "ImageSampleDistance: " << this->ImageSampleDistance << "\n";
  os << indent << "MinimumImageSampleDistance: " << this->MinimumImageSampleDistance << "\n";
  os << indent << "MaximumImageSampleDistance: " << this->MaximumImageSampleDistance << "\n";
  os << indent << "AutoAdjustSampleDistances: " << this->AutoAdjustSampleDistances << "\n";
  os << indent << "LockSampleDistanceToInputSpacing: " << this->LockSampleDistanceToInputSpacing << "\n";
  os << indent << "ReportProgress: " << this->ReportProgress << "\n";
  os << indent << "PARCLevel: " << this->PARCLevel << "\n";
  os << indent << "SkipEmptySpace: " << this->SkipEmptySpace << "\n";
  os << indent << "EarlyRayTermination: " << this->EarlyRayTermination << "\n";
  os << indent << "EarlyTerminationOpacity: " << this->EarlyTerminationOpacity << "\n";
  os << indent << "UseReferenceIntegrator: " << this->UseReferenceIntegrator << "\n";
  os << indent << "ReferenceStep: " << this->ReferenceStep << "\n";
  os << indent << "Last render: " << this->NumberOfRays << " rays, " << this->NumberOfSamples << " samples ("
     << this->NumberOfVisibleSamples << " visible), " << this->NumberOfEarlyTerminatedRays
     << " terminated early, " << this->NumberOfNonEmptyCubes << " non-empty cubes; ms: classify "
     << this->ClassificationTime << ", scan " << this->ScanConversionTime << ", cast " << this->CastingTime
     << ", display " << this->DisplayTime << "\n";
}
