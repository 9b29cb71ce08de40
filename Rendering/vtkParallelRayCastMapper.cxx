// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
#include "vtkParallelRayCastMapper.h"

#include "vtkPARCCubeGrid.h"
#include "vtkPARCOpacitySupport.h"
#include "vtkPARCCompositor.h"
#include "vtkPARCRayCaster.h"
#include "vtkPARCDistributedPartition.h"
#include "vtkPARCSlabLayout.h"
#include "vtkPARCSlabPartition.h"

#include "vtkAlgorithm.h"
#include "vtkAlgorithmOutput.h"
#include "vtkCamera.h"
#include "vtkColorTransferFunction.h"
#include "vtkCommunicator.h"
#include "vtkDataObject.h"
#include "vtkCommand.h"
#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkIntArray.h"
#include "vtkLight.h"
#include "vtkLightCollection.h"
#include "vtkMatrix3x3.h"
#include "vtkMatrix4x4.h"
#include "vtkMPICommunicator.h"
#include "vtkMPIController.h"
#include "vtk_mpi.h"
#include "vtkMultiProcessController.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkRayCastImageDisplayHelper.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkSMPTools.h"
#include "vtkSmartPointer.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkTable.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <list>
#include <memory>
#include <sstream>
#include <string>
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
namespace
{
// vtkparc::Transport over a vtkMultiProcessController. With MPI the sends are non-blocking
// (every exchange pattern is then deadlock-free); otherwise the lower rank of a pair sends
// first, which suffices for the pairwise exchanges and the gathers.
class ControllerTransport : public vtkparc::Transport
{
public:
  explicit ControllerTransport(vtkMultiProcessController* c)
    : Controller(c)
    , MPI(vtkMPIController::SafeDownCast(c))
  {
  }
  ~ControllerTransport() override
  {
    int finalized = 1;
    if (this->MPI)
    {
      MPI_Finalized(&finalized);
    }
    if (!finalized)
    {
      this->CompleteSends();
    }
  }
  vtkMultiProcessController* GetController() const { return this->Controller; }
  int GetRank() const override { return this->Controller->GetLocalProcessId(); }
  int GetSize() const override { return this->Controller->GetNumberOfProcesses(); }
  void SendReceive(int to, const std::vector<float>& out, int from, std::vector<float>& in, int tag) override
  {
    int length = static_cast<int>(out.size());
    if (this->MPI)
    {
      vtkMPICommunicator::Request lengthRequest, dataRequest;
      if (to >= 0)
      {
        this->MPI->NoBlockSend(&length, 1, to, 2 * tag, lengthRequest);
        this->MPI->NoBlockSend(out.data(), length, to, 2 * tag + 1, dataRequest);
      }
      if (from >= 0)
      {
        this->ReceiveFrom(from, in, tag);
      }
      if (to >= 0)
      {
        lengthRequest.Wait();
        dataRequest.Wait();
      }
      return;
    }
    const bool sendFirst = to >= 0 && (from < 0 || this->GetRank() < from);
    if (sendFirst || from < 0)
    {
      this->SendTo(to, out, tag);
    }
    if (from >= 0)
    {
      this->ReceiveFrom(from, in, tag);
    }
    if (!sendFirst && to >= 0 && from >= 0)
    {
      this->SendTo(to, out, tag);
    }
  }

  // With MPI: returns at once; the buffer is kept until CompleteSends().
  void Post(int to, std::vector<float>&& out, int tag) override
  {
    if (!this->MPI)
    {
      this->SendTo(to, out, tag);
      return;
    }
    this->Pending.emplace_back();
    PendingSend& p = this->Pending.back();
    p.Floats = std::move(out);
    p.Length = static_cast<int>(p.Floats.size());
    this->MPI->NoBlockSend(&p.Length, 1, to, 2 * tag, p.LengthRequest);
    this->MPI->NoBlockSend(p.Floats.data(), p.Length, to, 2 * tag + 1, p.DataRequest);
    p.Requests = 2;
  }
  // A fixed-length message of doubles under `tag` itself (MPI only).
  void PostDoubles(int to, std::vector<double>&& out, int tag)
  {
    this->Pending.emplace_back();
    PendingSend& p = this->Pending.back();
    p.Doubles = std::move(out);
    this->MPI->NoBlockSend(p.Doubles.data(), static_cast<int>(p.Doubles.size()), to, tag, p.DataRequest);
    p.Requests = 1;
  }
  void CompleteSends()
  {
    for (PendingSend& p : this->Pending)
    {
      if (p.Requests == 2)
      {
        p.LengthRequest.Wait();
      }
      p.DataRequest.Wait();
    }
    this->Pending.clear();
  }

private:
  struct PendingSend
  {
    int Length = 0;
    std::vector<float> Floats;
    std::vector<double> Doubles;
    vtkMPICommunicator::Request LengthRequest, DataRequest;
    int Requests = 0;
  };

  void SendTo(int to, const std::vector<float>& out, int tag)
  {
    if (to < 0)
    {
      return;
    }
    int length = static_cast<int>(out.size());
    this->Controller->Send(&length, 1, to, 2 * tag);
    this->Controller->Send(out.data(), length, to, 2 * tag + 1);
  }
  void ReceiveFrom(int from, std::vector<float>& in, int tag)
  {
    int length = 0;
    this->Controller->Receive(&length, 1, from, 2 * tag);
    in.resize(static_cast<std::size_t>(std::max(length, 0)));
    this->Controller->Receive(in.data(), length, from, 2 * tag + 1);
  }

  vtkMultiProcessController* Controller;
  vtkMPIController* MPI;
  std::list<PendingSend> Pending; // stable addresses for MPI
};

// Message tags of the mapper's own exchanges (the compositor's tags stay below 1000).
constexpr int PipelineTag = 800;
constexpr int FrameKeyTag = 2500;
constexpr int PipelineStatisticsTag = 2600;

// The samples a rank asks its input for: its slabs with `ghost` samples on each side; a rank
// without slabs still asks for one slice (an empty request is not one every reader honours).
void RequestExtentOf(const vtkparc::SlabLayout& layout, int first, int end, int ghost, int request[6])
{
  layout.SampleExtent(first, end, ghost, request);
  if (first >= end)
  {
    const int a = layout.Axis;
    request[2 * a] = request[2 * a + 1] = layout.WholeExtent[2 * a];
  }
}

// All ranks agree on a flag (logical and).
bool AllOk(vtkMultiProcessController* c, bool ok)
{
  int local = ok ? 1 : 0, global = 0;
  c->AllReduce(&local, &global, 1, vtkCommunicator::MIN_OP);
  return global == 1;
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
  std::vector<std::int64_t> SampleWindow;
  std::vector<unsigned char> Bytes;
  vtkSmartPointer<vtkImageData> LastImage;
  bool LastImageStale = true;
  vtkSmartPointer<vtkRayCastImageDisplayHelper> Display;
  double LastCastSeconds = 0;
  double ClassifiedRange[2] = { 0, 0 };

  // This rank's piece: the slab extent it renders (whole-extent indices), the sample box it
  // owns, and whether the plane after it is its own (the last piece only).
  int PieceExtent[6] = { 0, -1, 0, -1, 0, -1 };
  double LocalBounds[6] = { 0, -1, 0, -1, 0, -1 };
  bool LastPiece = true;
  int RequestExtent[6] = { 0, -1, 0, -1, 0, -1 };
  bool HaveRequest = false;

  // The slab partition over the ranks, and what it was balanced for.
  int WholeExtent[6] = { 0, -1, 0, -1, 0, -1 };
  std::vector<int> Cuts;
  int CutsAxis = -1, SlabWidth = 0, CutsSlabs = 0;
  vtkMTimeType BalancedTime = 0;
  int BalancedMethod = -1;
  std::vector<double> SlabCounts;
  vtkSmartPointer<vtkTable> RankStatistics;

  // The pipeline: whether the last frame left a synchronized set-up the next frames may reuse,
  // and what it was built from; the transport whose sends outlive a frame.
  bool PipelineSynced = false;
  std::vector<vtkMTimeType> SyncedStamp;
  vtkNew<vtkMatrix4x4> WorldFromIndex;
  std::unique_ptr<ControllerTransport> Transport;
  ControllerTransport& TransportFor(vtkMultiProcessController* controller)
  {
    if (!this->Transport || this->Transport->GetController() != controller)
    {
      this->Transport.reset(new ControllerTransport(controller));
    }
    return *this->Transport;
  }

  std::array<int, 6> WholeExtentArray() const
  {
    return { { this->WholeExtent[0], this->WholeExtent[1], this->WholeExtent[2], this->WholeExtent[3],
      this->WholeExtent[4], this->WholeExtent[5] } };
  }
};

//------------------------------------------------------------------------------
vtkParallelRayCastMapper::vtkParallelRayCastMapper()
  : Internals(new vtkInternals)
{
  vtkparc::EnsureThreadedSMPBackend();
  this->SetController(vtkMultiProcessController::GetGlobalController());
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
  this->SetController(nullptr);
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
vtkTypeBool vtkParallelRayCastMapper::ProcessRequest(
  vtkInformation* request, vtkInformationVector** inInfo, vtkInformationVector* outInfo)
{
  vtkInternals& in = *this->Internals;
  if (request->Has(vtkStreamingDemandDrivenPipeline::REQUEST_UPDATE_EXTENT()) && this->Controller &&
    this->Controller->GetNumberOfProcesses() > 1 && inInfo[0]->GetNumberOfInformationObjects() > 0)
  {
    vtkInformation* info = inInfo[0]->GetInformationObject(0);
    if (!in.HaveRequest && info->Has(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()))
    {
      // vtkVolume updates its mapper before Render(): ask already then for this rank's naive
      // piece (with a ghost layer), not the whole volume.
      int whole[6];
      info->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), whole);
      try
      {
        const auto layout = vtkparc::SlabLayout::FromLevel(whole, this->PARCLevel, this->SlabAxis);
        const int ranks = this->Controller->GetNumberOfProcesses(), rank = this->Controller->GetLocalProcessId();
        int first, end;
        layout.EvenSlabs(rank, ranks, first, end);
        RequestExtentOf(layout, first, end, 1, in.RequestExtent);
        in.HaveRequest = true;
      }
      catch (const std::exception&)
      {
        // An empty whole extent: Render() reports it.
      }
    }
  }
  if (request->Has(vtkStreamingDemandDrivenPipeline::REQUEST_UPDATE_EXTENT()) && in.HaveRequest &&
    inInfo[0]->GetNumberOfInformationObjects() > 0)
  {
    // Exactly the piece: no split by piece number, and no larger cached extent kept.
    vtkInformation* info = inInfo[0]->GetInformationObject(0);
    info->Set(vtkStreamingDemandDrivenPipeline::UPDATE_EXTENT(), in.RequestExtent, 6);
    info->Set(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER(), 0);
    info->Set(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES(), 1);
    info->Set(vtkStreamingDemandDrivenPipeline::EXACT_EXTENT(), 1);
    return 1;
  }
  return this->Superclass::ProcessRequest(request, inInfo, outInfo);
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
// Everything Render() needs from the scene, gathered and validated first.
struct vtkParallelRayCastMapper::Scene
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
};

namespace
{
using Scene = vtkParallelRayCastMapper::Scene;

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
    scene.WorldSpacing[c] = std::sqrt(worldFromIndex->GetElement(0, c) * worldFromIndex->GetElement(0, c) +
      worldFromIndex->GetElement(1, c) * worldFromIndex->GetElement(1, c) +
      worldFromIndex->GetElement(2, c) * worldFromIndex->GetElement(2, c));
  }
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
vtkparc::ShadingParameters MakeShading(
  vtkRenderer* ren, const Scene& scene, vtkMatrix4x4* worldFromIndex, const vtkparc::RayGeometry& g)
{
  vtkparc::ShadingParameters shading;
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

template <typename T>
void CastTyped(const Scene& scene, const vtkparc::ClassificationTables& tables,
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
}

template <typename T>
void RangesTyped(vtkDataArray* scalars, const int dims[3], vtkparc::CubeRanges& ranges)
{
  vtkparc::SampleBlock<T> block;
  block.Data = static_cast<const T*>(scalars->GetVoidPointer(0));
  block.Dims = { { dims[0], dims[1], dims[2] } };
  vtkparc::ComputeCubeRanges(block, { { 0, 0, 0 } }, ranges.Lattice.CubeDims, ranges);
}

// Ranges of the whole lattice's cubes [begin, end) from a block with extent `ext` in `wext`.
template <typename T>
void BlockRangesTyped(vtkDataArray* scalars, const int ext[6], const int wext[6], const std::array<int, 3>& begin,
  const std::array<int, 3>& end, vtkparc::CubeRanges& ranges)
{
  vtkparc::SampleBlock<T> block;
  block.Data = static_cast<const T*>(scalars->GetVoidPointer(0));
  for (int a = 0; a < 3; ++a)
  {
    block.Offset[a] = ext[2 * a] - wext[2 * a];
    block.Dims[a] = ext[2 * a + 1] - ext[2 * a] + 1;
  }
  vtkparc::ComputeCubeRanges(block, begin, end, ranges);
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
vtkCxxSetObjectMacro(vtkParallelRayCastMapper, Controller, vtkMultiProcessController);

//------------------------------------------------------------------------------
double* vtkParallelRayCastMapper::GetBounds()
{
  vtkAlgorithm* producer = this->GetInputAlgorithm();
  if (!this->Controller || this->Controller->GetNumberOfProcesses() < 2 || !producer)
  {
    return this->Superclass::GetBounds();
  }
  producer->UpdateInformation();
  vtkInformation* info = this->GetInputInformation();
  int whole[6];
  if (!info || !info->Has(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()))
  {
    return this->Superclass::GetBounds();
  }
  info->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), whole);
  vtkNew<vtkImageData> geometry;
  geometry->SetExtent(whole);
  if (info->Has(vtkDataObject::ORIGIN()))
  {
    geometry->SetOrigin(info->Get(vtkDataObject::ORIGIN()));
  }
  if (info->Has(vtkDataObject::SPACING()))
  {
    geometry->SetSpacing(info->Get(vtkDataObject::SPACING()));
  }
  if (info->Has(vtkDataObject::DIRECTION()))
  {
    geometry->SetDirectionMatrix(info->Get(vtkDataObject::DIRECTION()));
  }
  geometry->GetBounds(this->Bounds);
  return this->Bounds;
}

void vtkParallelRayCastMapper::GetPieceExtent(int extent[6]) const
{
  std::copy(this->Internals->PieceExtent, this->Internals->PieceExtent + 6, extent);
}

vtkTable* vtkParallelRayCastMapper::GetRankStatistics()
{
  return this->Internals->RankStatistics;
}

//------------------------------------------------------------------------------
namespace
{
// FNV-1a over the bytes of what every rank must agree on for a frame.
class FrameKey
{
public:
  template <typename T>
  void Add(const T* values, std::size_t count)
  {
    const auto* bytes = reinterpret_cast<const unsigned char*>(values);
    for (std::size_t k = 0; k < count * sizeof(T); ++k)
    {
      this->Hash = (this->Hash ^ bytes[k]) * 1099511628211ULL;
    }
  }
  template <typename T>
  void Add(T value)
  {
    this->Add(&value, 1);
  }
  std::uint64_t Hash = 14695981039346656037ULL;
};
} // anonymous namespace

//------------------------------------------------------------------------------
void vtkParallelRayCastMapper::Render(vtkRenderer* ren, vtkVolume* vol)
{
  vtkInternals& in = *this->Internals;
  const auto frameStart = Clock::now();
  this->NumberOfRays = this->NumberOfSamples = this->NumberOfVisibleSamples = 0;
  this->NumberOfEarlyTerminatedRays = 0;
  this->ClassificationTime = this->ScanConversionTime = this->CastingTime = this->DisplayTime = 0;
  this->CompositeTime = this->CompositeWaitTime = 0;
  this->BytesSent = 0;
  this->LastFramePipelined = false;
  if (!ren || !vol)
  {
    vtkErrorMacro(<< "Render needs a renderer and a volume.");
    return;
  }
  vtkMultiProcessController* controller = this->Controller;
  const int ranks = controller ? controller->GetNumberOfProcesses() : 1;
  const bool parallel = ranks > 1;
  const int rank = parallel ? controller->GetLocalProcessId() : 0;
  vtkMPIController* mpi = parallel ? vtkMPIController::SafeDownCast(controller) : nullptr;

  // ---- image size (ray-cast resolution)
  const int* size = ren->GetSize();
  if (!parallel && (size[0] < 1 || size[1] < 1))
  {
    return; // nothing to draw; with several ranks every rank still takes part (a 1 x 1 image)
  }
  if (this->AutoAdjustSampleDistances && !parallel)
  {
    // Serial only: ranks adjusting on their own times would disagree on the image size.
    const double allocated = vol->GetAllocatedRenderTime();
    if (in.LastCastSeconds > 0 && allocated > 0 && allocated < 1e6)
    {
      const double scale = std::sqrt(in.LastCastSeconds / allocated);
      this->ImageSampleDistance = std::min(std::max(this->ImageSampleDistance * scale,
        this->MinimumImageSampleDistance), this->MaximumImageSampleDistance);
    }
  }
  const int W = std::max(1, static_cast<int>(std::ceil(std::max(size[0], 1) / this->ImageSampleDistance)));
  const int H = std::max(1, static_cast<int>(std::ceil(std::max(size[1], 1) / this->ImageSampleDistance)));
  Scene scene;

  // ---- (MPI) agree on the frame before anything else; the pipeline's steady state
  if (mpi)
  {
    FrameKey key;
    key.Add(W);
    key.Add(H);
    key.Add(this->CompositeMethod);
    key.Add(this->PartitionMethod);
    key.Add(this->SlabAxis);
    key.Add(this->PARCLevel);
    key.Add(this->DisplayOnAllRanks);
    vtkMatrix4x4* projection =
      ren->GetActiveCamera()->GetCompositeProjectionTransformMatrix(ren->GetTiledAspectRatio(), -1, 1);
    key.Add(projection->GetData(), 16);
    key.Add(vol->GetMatrix()->GetData(), 16);
    // A rank whose scene has not changed since the last synchronized frame renders at once,
    // while the frame before may still be travelling through the pipeline.
    const bool ready = this->CompositeMethod == PIPELINE && this->PipelineReady(ren, vol, scene, W, H);
    int mine[4] = { ready ? 1 : 0, static_cast<int>(key.Hash & 0xffffffffu), static_cast<int>(key.Hash >> 32), 0 };
    std::vector<int> all(4 * static_cast<std::size_t>(ranks));
    {
      std::vector<vtkMPICommunicator::Request> sends(ranks), receives(ranks);
      for (int r = 0; r < ranks; ++r)
      {
        if (r != rank)
        {
          mpi->NoBlockSend(mine, 4, r, FrameKeyTag, sends[r]);
          mpi->NoBlockReceive(&all[4 * r], 4, r, FrameKeyTag, receives[r]);
        }
      }
      std::copy(mine, mine + 4, &all[4 * rank]);
      std::string castProblem;
      if (ready)
      {
        castProblem = this->CastPiece(ren, vol, scene, nullptr);
      }
      for (int r = 0; r < ranks; ++r)
      {
        if (r != rank)
        {
          receives[r].Wait();
          sends[r].Wait();
        }
      }
      bool allReady = true, agree = true;
      for (int r = 0; r < ranks; ++r)
      {
        allReady = allReady && all[4 * r] == 1;
        agree = agree && all[4 * r + 1] == mine[1] && all[4 * r + 2] == mine[2];
      }
      if (!agree)
      {
        in.PipelineSynced = false;
        vtkErrorMacro(<< "The ranks disagree on the camera, image size, volume matrix or mapper settings "
                         "(every rank must render the same view); nothing drawn.");
        return;
      }
      if (allReady)
      {
        in.LastCastSeconds = Milliseconds(frameStart) / 1000.0;
        this->FinishPipelinedFrame(ren, vol, W, H, castProblem);
        return;
      }
    }
  }
  // A frame that is not pipelined is the pipeline's next synchronized frame if it succeeds.
  in.PipelineSynced = false;
  scene = Scene();

  // ---- the property, and (parallel) the whole extent every rank must agree on
  std::string problem = this->CheckProperty(vol, scene);
  int wholeExtent[6] = { 0, -1, 0, -1, 0, -1 };
  vtkAlgorithm* producer = this->GetInputAlgorithm();
  if (parallel)
  {
    if (producer)
    {
      producer->UpdateInformation();
      vtkInformation* info = this->GetInputInformation();
      if (info && info->Has(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()))
      {
        info->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), wholeExtent);
      }
    }
    if (problem.empty() && (wholeExtent[0] > wholeExtent[1] || wholeExtent[2] > wholeExtent[3] ||
                             wholeExtent[4] > wholeExtent[5]))
    {
      problem = "No input, or its whole extent is empty.";
    }
    int lo[6], hi[6], mine[6];
    for (int i = 0; i < 6; ++i)
    {
      mine[i] = i % 2 ? -wholeExtent[i] : wholeExtent[i];
    }
    controller->AllReduce(mine, lo, 6, vtkCommunicator::MIN_OP);
    controller->AllReduce(mine, hi, 6, vtkCommunicator::MAX_OP);
    if (problem.empty() && !std::equal(lo, lo + 6, hi))
    {
      problem = "The ranks disagree on the input's whole extent.";
    }
    if (!AllOk(controller, problem.empty()))
    {
      vtkErrorMacro(<< (problem.empty() ? "Another rank cannot render (see its error); nothing drawn." : problem));
      return;
    }
  }
  else if (!problem.empty())
  {
    vtkErrorMacro(<< problem);
    return;
  }

  // ---- (parallel) this rank's slab piece: balanced from the summed cube counts
  const bool needGradient = scene.Property->GetShade() || scene.GradientOpacity;
  if (parallel)
  {
    const bool ok = this->UpdatePiece(wholeExtent, needGradient, scene, problem);
    if (!AllOk(controller, ok))
    {
      vtkErrorMacro(<< (ok ? "Another rank cannot render (see its error); nothing drawn." : problem));
      return;
    }
  }
  else
  {
    if (producer)
    {
      producer->Update();
    }
    problem = this->CheckInput(scene);
    if (!problem.empty())
    {
      vtkErrorMacro(<< problem);
      return;
    }
    scene.Input->GetExtent(in.PieceExtent);
    std::copy(in.PieceExtent, in.PieceExtent + 6, in.LocalBounds);
    in.LastPiece = true;
  }

  // ---- voxel-derived state and classification (tables agree across ranks)
  auto stageStart = Clock::now();
  if (!this->UpdateClassification(vol, scene, needGradient, parallel))
  {
    return;
  }
  this->ClassificationTime = Milliseconds(stageStart);

  // ---- ray geometry
  problem = this->PrepareView(ren, vol, scene, W, H);
  if (parallel ? !AllOk(controller, problem.empty()) : !problem.empty())
  {
    vtkErrorMacro(<< (problem.empty() ? "Another rank cannot render; nothing drawn." : problem));
    return;
  }
  vtkparc::RayGeometry& g = in.Geometry;

  // ---- opaque geometry already drawn ends the rays at its depth (rank 0's window holds it)
  const float* maxDistance = nullptr;
  if (rank == 0 && ren->GetNumberOfPropsRendered() > 0 && ren->GetRenderWindow() && size[0] > 0 && size[1] > 0)
  {
    const int* origin = ren->GetOrigin();
    std::vector<float> z(static_cast<std::size_t>(size[0]) * size[1]);
    if (ren->GetRenderWindow()->GetZbufferData(
          origin[0], origin[1], origin[0] + size[0] - 1, origin[1] + size[1] - 1, z.data()))
    {
      in.MaxDistance.assign(static_cast<std::size_t>(W) * H, std::numeric_limits<float>::infinity());
      for (int j = 0; j < H; ++j)
      {
        const int wy = std::min(size[1] - 1, static_cast<int>(std::lround(j * (size[1] - 1.0) / std::max(H - 1, 1))));
        for (int i = 0; i < W; ++i)
        {
          const int wx = std::min(size[0] - 1, static_cast<int>(std::lround(i * (size[0] - 1.0) / std::max(W - 1, 1))));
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
  if (parallel)
  {
    // Every rank ends its rays at the same depths.
    int have = maxDistance ? 1 : 0;
    controller->Broadcast(&have, 1, 0);
    if (have)
    {
      in.MaxDistance.resize(static_cast<std::size_t>(W) * H);
      controller->Broadcast(in.MaxDistance.data(), static_cast<vtkIdType>(in.MaxDistance.size()), 0);
      maxDistance = in.MaxDistance.data();
    }
  }

  // ---- PARC bounds and casting of this rank's piece
  problem = this->CastPiece(ren, vol, scene, maxDistance);
  if (parallel ? !AllOk(controller, problem.empty()) : !problem.empty())
  {
    vtkErrorMacro(<< (problem.empty() ? "Another rank failed to cast; nothing drawn." : problem));
    return;
  }
  in.LastCastSeconds = Milliseconds(frameStart) / 1000.0;

  // ---- (parallel) composite onto rank 0 in visibility order
  if (parallel)
  {
    stageStart = Clock::now();
    // Decided on rank 0 and broadcast, so every rank uses the same order.
    std::vector<int> front(ranks - 1, 0);
    if (rank == 0)
    {
      const std::vector<bool> lower = this->LowerInFront(scene.Input);
      std::copy(lower.begin(), lower.end(), front.begin());
    }
    controller->Broadcast(front.data(), ranks - 1, 0);
    const std::vector<bool> lowerInFront(front.begin(), front.end());
    ControllerTransport& transport = in.TransportFor(controller);
    vtkparc::CompositeStatistics cstats;
    const vtkparc::CompositeMethod method = this->CompositeMethod == DIRECT_SEND ? vtkparc::CompositeMethod::DirectSend
      : this->CompositeMethod == PIPELINE                                        ? vtkparc::CompositeMethod::Pipeline
                                                                                 : vtkparc::CompositeMethod::BinarySwap;
    vtkparc::Composite(transport, method, lowerInFront, W, H, in.RGBA, 0, cstats, this->EmptyPieces());
    // The depth of the composited image: the nearest visible sample over all pieces.
    std::vector<float> nearest(in.Depth.size());
    controller->Reduce(in.Depth.data(), nearest.data(), static_cast<vtkIdType>(in.Depth.size()),
      vtkCommunicator::MIN_OP, 0);
    if (rank == 0)
    {
      in.Depth.swap(nearest);
    }
    this->CompositeTime = Milliseconds(stageStart);
    this->CompositeWaitTime = 1e3 * cstats.TransportSeconds;
    this->BytesSent = cstats.BytesSent;
    this->GatherRankStatistics();
    if (mpi && this->CompositeMethod == PIPELINE)
    {
      // The next frames may skip everything above while this state holds.
      in.PipelineSynced = true;
      in.SyncedStamp = this->PipelineStamp(vol, scene);
    }
    if (this->DisplayOnAllRanks)
    {
      controller->Broadcast(in.RGBA.data(), static_cast<vtkIdType>(in.RGBA.size()), 0);
      controller->Broadcast(in.Depth.data(), static_cast<vtkIdType>(in.Depth.size()), 0);
    }
    else if (rank != 0)
    {
      return; // only rank 0 draws
    }
  }
  this->DisplayImage(ren, vol, W, H);
}

//------------------------------------------------------------------------------
std::string vtkParallelRayCastMapper::PrepareView(vtkRenderer* ren, vtkVolume* vol, Scene& scene, int W, int H)
{
  vtkInternals& in = *this->Internals;
  vtkparc::RayGeometry& g = in.Geometry;
  vtkCamera* camera = ren->GetActiveCamera();
  vtkMatrix4x4* projection = camera->GetCompositeProjectionTransformMatrix(ren->GetTiledAspectRatio(), -1, 1);
  vtkNew<vtkMatrix4x4> worldFromNDC, indexFromWorld;
  vtkMatrix4x4::Invert(projection, worldFromNDC);
  WorldFromIndex(vol, scene.Input, in.WorldFromIndex);
  vtkMatrix4x4::Invert(in.WorldFromIndex, indexFromWorld);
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
  try
  {
    g.Prepare();
  }
  catch (const std::exception& e)
  {
    return std::string("Bad camera or volume transform: ") + e.what();
  }
  return std::string();
}

//------------------------------------------------------------------------------
std::string vtkParallelRayCastMapper::CastPiece(
  vtkRenderer* ren, vtkVolume* vol, Scene& scene, const float* maxDistance)
{
  vtkInternals& in = *this->Internals;
  const vtkparc::RayGeometry& g = in.Geometry;
  const int W = g.Width, H = g.Height;
  const bool parallel = this->Controller && this->Controller->GetNumberOfProcesses() > 1;
  auto stageStart = Clock::now();
  const vtkparc::ShadingParameters shading = MakeShading(ren, scene, in.WorldFromIndex, g);
  vtkparc::CastOptions options;
  options.SampleDistance = this->SampleDistanceInUse;
  options.SkipEmptySpace = this->SkipEmptySpace;
  options.EarlyTermination = this->EarlyRayTermination;
  options.EarlyTerminationOpacity = this->EarlyTerminationOpacity;
  for (int a = 0; a < 6; ++a)
  {
    options.Bounds[a] = in.LocalBounds[a] - scene.Input->GetExtent()[2 * (a / 2)];
  }
  if (parallel)
  {
    // Which samples along each ray are this rank's: those between its two planes, the lower
    // plane included, decided from the world rays and the planes in whole-extent index space,
    // which every rank computes alike, so each sample on a shared plane is taken exactly once.
    // The sampling box keeps the ghost layers, so samples next to a plane see their neighbours.
    const int a = this->SlabAxis;
    const int* ext = scene.Input->GetExtent();
    options.Bounds[2 * a] = 0;
    options.Bounds[2 * a + 1] = ext[2 * a + 1] - ext[2 * a];
    vtkNew<vtkMatrix4x4> wholeFromWorld;
    {
      vtkNew<vtkImageData> wholeGeometry;
      wholeGeometry->SetOrigin(scene.Input->GetOrigin());
      wholeGeometry->SetSpacing(scene.Input->GetSpacing());
      wholeGeometry->SetDirectionMatrix(scene.Input->GetDirectionMatrix());
      wholeGeometry->SetExtent(in.WholeExtent);
      vtkNew<vtkMatrix4x4> worldFromWhole;
      WorldFromIndex(vol, wholeGeometry, worldFromWhole);
      vtkMatrix4x4::Invert(worldFromWhole, wholeFromWorld);
    }
    const double lowerPlane = static_cast<double>(in.PieceExtent[2 * a] - in.WholeExtent[2 * a]);
    const double upperPlane = in.LastPiece ? std::numeric_limits<double>::infinity()
                                           : static_cast<double>(in.PieceExtent[2 * a + 1] - in.WholeExtent[2 * a]);
    const double firstPlane = in.PieceExtent[2 * a] == in.WholeExtent[2 * a] ? -std::numeric_limits<double>::infinity()
                                                                             : lowerPlane;
    in.SampleWindow.resize(2 * static_cast<std::size_t>(W) * H);
    const double step = this->SampleDistanceInUse;
    const double* row = wholeFromWorld->GetData() + 4 * a;
    vtkSMPTools::For(0, H, [&](vtkIdType j0, vtkIdType j1) {
      for (vtkIdType j = j0; j < j1; ++j)
      {
        for (int i = 0; i < W; ++i)
        {
          double o[3], d[3];
          g.WorldRay(i, static_cast<int>(j), o, d);
          const double oz = row[0] * o[0] + row[1] * o[1] + row[2] * o[2] + row[3];
          const double dz = row[0] * d[0] + row[1] * d[1] + row[2] * d[2];
          std::int64_t first = std::numeric_limits<std::int64_t>::min() / 2;
          std::int64_t end = std::numeric_limits<std::int64_t>::max() / 2;
          // Owned: firstPlane <= z(t) < upperPlane, with z(t) = oz + t dz.
          auto at = [&](double plane) { return (plane - oz) / dz; };
          if (dz > 0)
          {
            if (std::isfinite(firstPlane))
            {
              first = static_cast<std::int64_t>(std::ceil(at(firstPlane) / step));
            }
            if (std::isfinite(upperPlane))
            {
              end = static_cast<std::int64_t>(std::ceil(at(upperPlane) / step));
            }
          }
          else if (dz < 0)
          {
            if (std::isfinite(upperPlane))
            {
              first = static_cast<std::int64_t>(std::floor(at(upperPlane) / step)) + 1;
            }
            if (std::isfinite(firstPlane))
            {
              end = static_cast<std::int64_t>(std::floor(at(firstPlane) / step)) + 1;
            }
          }
          else if (!(oz >= firstPlane && oz < upperPlane))
          {
            end = first; // the ray runs inside another piece's slab
          }
          const std::size_t p = static_cast<std::size_t>(j) * W + i;
          in.SampleWindow[2 * p] = first;
          in.SampleWindow[2 * p + 1] = end;
        }
      }
    });
    options.SampleWindow = in.SampleWindow.data();
  }
  const bool emptyPiece = in.PieceExtent[2 * this->SlabAxis] > in.PieceExtent[2 * this->SlabAxis + 1];
  const bool skip = this->SkipEmptySpace && !this->UseReferenceIntegrator;
  if (skip && !emptyPiece)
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
  std::string problem;
  if (emptyPiece)
  {
    in.RGBA.assign(4 * static_cast<std::size_t>(W) * H, 0.0f);
    in.Depth.assign(static_cast<std::size_t>(W) * H, std::numeric_limits<float>::infinity());
  }
  else
  {
    try
    {
      const float* gradient = in.HaveGradient ? in.Gradient.data() : nullptr;
      switch (scene.Scalars->GetDataType())
      {
        vtkTemplateMacro(CastTyped<VTK_TT>(scene, in.Tables, shading, in.Occupancy, skip ? &in.Bounds : nullptr, g,
          options, maxDistance, gradient, this->UseReferenceIntegrator, this->ReferenceStep, in.RGBA, in.Depth, stats));
      }
    }
    catch (const std::exception& e)
    {
      problem = std::string("Ray casting failed: ") + e.what();
      in.RGBA.assign(4 * static_cast<std::size_t>(W) * H, 0.0f);
      in.Depth.assign(static_cast<std::size_t>(W) * H, std::numeric_limits<float>::infinity());
    }
  }
  this->CastingTime = Milliseconds(stageStart);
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
  return problem;
}

//------------------------------------------------------------------------------
std::vector<bool> vtkParallelRayCastMapper::LowerInFront(vtkImageData* input)
{
  // Is the lower piece in front at the plane between pieces p and p + 1? In whole-extent
  // index space, from the eye (perspective) or the view direction (parallel).
  vtkInternals& in = *this->Internals;
  const vtkparc::RayGeometry& g = in.Geometry;
  const int ranks = static_cast<int>(in.Cuts.size()) - 1;
  const int a = this->SlabAxis;
  const double eye4[4] = { g.Eye[0], g.Eye[1], g.Eye[2], 1 };
  const double view4[4] = { g.ViewDirection[0], g.ViewDirection[1], g.ViewDirection[2], 0 };
  double eyeIndex[4] = { 0, 0, 0, 0 }, viewIndex[4] = { 0, 0, 0, 0 };
  for (int r = 0; r < 4; ++r)
  {
    for (int c = 0; c < 4; ++c)
    {
      eyeIndex[r] += g.IndexFromWorld[4 * r + c] * eye4[c];
      viewIndex[r] += g.IndexFromWorld[4 * r + c] * view4[c];
    }
  }
  const double localOrigin = input->GetExtent()[2 * a]; // index 0 of the geometry's index space
  std::vector<bool> lowerInFront(std::max(ranks - 1, 0));
  for (int p = 0; p + 1 < ranks; ++p)
  {
    const double plane = in.WholeExtent[2 * a] + in.Cuts[p + 1] * static_cast<double>(in.SlabWidth) - localOrigin;
    lowerInFront[p] = g.Perspective ? (eyeIndex[a] < plane) : (viewIndex[a] > 0);
  }
  return lowerInFront;
}

//------------------------------------------------------------------------------
std::vector<bool> vtkParallelRayCastMapper::EmptyPieces() const
{
  // Pieces without slabs, or whose slabs hold no visible cube (the summed counts every rank
  // balanced with), draw nothing in any view.
  const vtkInternals& in = *this->Internals;
  const int ranks = static_cast<int>(in.Cuts.size()) - 1;
  std::vector<bool> empty(std::max(ranks, 0), false);
  for (int r = 0; r < ranks; ++r)
  {
    double cubes = 0;
    const bool known = in.SlabCounts.size() == static_cast<std::size_t>(in.CutsSlabs);
    for (int s = in.Cuts[r]; known && s < in.Cuts[r + 1]; ++s)
    {
      cubes += in.SlabCounts[s];
    }
    empty[r] = in.Cuts[r] >= in.Cuts[r + 1] || (known && cubes == 0);
  }
  return empty;
}

//------------------------------------------------------------------------------
std::vector<vtkMTimeType> vtkParallelRayCastMapper::PipelineStamp(vtkVolume* vol, Scene& scene)
{
  // Everything a synchronized frame set up from: while it is unchanged (and the pipeline's
  // whole extent, which PipelineReady checks), the slabs, tables and classification stay valid.
  return { this->GetMTime(), vol->GetMTime(), TransferFunctionTime(scene), scene.Input ? scene.Input->GetMTime() : 0,
    scene.Scalars ? scene.Scalars->GetMTime() : 0,
    static_cast<vtkMTimeType>(reinterpret_cast<std::uintptr_t>(scene.Scalars)) };
}

//------------------------------------------------------------------------------
bool vtkParallelRayCastMapper::PipelineReady(vtkRenderer* ren, vtkVolume* vol, Scene& scene, int W, int H)
{
  vtkInternals& in = *this->Internals;
  if (!in.PipelineSynced || this->DisplayOnAllRanks || !this->CheckProperty(vol, scene).empty())
  {
    return false;
  }
  // Opaque geometry (rank 0 reads it) goes the synchronous way, which shares its depths.
  if (this->Controller->GetLocalProcessId() == 0 && ren->GetNumberOfPropsRendered() > 0)
  {
    return false;
  }
  vtkAlgorithm* producer = this->GetInputAlgorithm();
  if (!producer)
  {
    return false;
  }
  // An upstream change re-executes here, and then the stamp differs.
  producer->UpdateExtent(in.RequestExtent);
  int whole[6] = { 0, -1, 0, -1, 0, -1 };
  vtkInformation* info = this->GetInputInformation();
  if (info && info->Has(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()))
  {
    info->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), whole);
  }
  if (!std::equal(whole, whole + 6, in.WholeExtent) || !this->CheckInput(scene).empty() ||
    this->PipelineStamp(vol, scene) != in.SyncedStamp)
  {
    return false;
  }
  SetWorldSpacing(vol, scene);
  return this->PrepareView(ren, vol, scene, W, H).empty();
}

//------------------------------------------------------------------------------
void vtkParallelRayCastMapper::FinishPipelinedFrame(
  vtkRenderer* ren, vtkVolume* vol, int W, int H, const std::string& castProblem)
{
  vtkInternals& in = *this->Internals;
  vtkMultiProcessController* controller = this->Controller;
  const int ranks = controller->GetNumberOfProcesses(), rank = controller->GetLocalProcessId();
  ControllerTransport& transport = in.TransportFor(controller);
  this->LastFramePipelined = true;
  const auto stageStart = Clock::now();
  // Every rank is past the previous frame (they all sent this frame's key): its messages have
  // been received, and their buffers can go.
  transport.CompleteSends();
  const vtkparc::PipelineSchedule schedule = vtkparc::MakePipelineSchedule(
    this->LowerInFront(vtkImageData::SafeDownCast(this->GetInput())), this->EmptyPieces(), 0);
  vtkparc::CompositeStatistics cstats;
  std::string problem = castProblem;
  try
  {
    vtkparc::PipelineStep(transport, schedule, W, H, in.RGBA, &in.Depth, PipelineTag, cstats);
  }
  catch (const std::exception& e)
  {
    problem = std::string("Pipeline compositing failed: ") + e.what();
  }
  this->CompositeTime = Milliseconds(stageStart);
  this->CompositeWaitTime = 1e3 * cstats.TransportSeconds;
  this->BytesSent = cstats.BytesSent;
  std::vector<double> row = this->StatisticsRow();
  row.push_back(problem.empty() ? 0.0 : 1.0);
  if (!problem.empty())
  {
    vtkErrorMacro(<< problem);
  }
  if (rank != 0)
  {
    transport.PostDoubles(0, std::move(row), PipelineStatisticsTag);
    return; // on to the next frame; the image travels on without this rank
  }
  const auto finishStart = Clock::now();
  try
  {
    vtkparc::PipelineFinish(transport, schedule, W, H, in.RGBA, &in.Depth, PipelineTag, &cstats);
  }
  catch (const std::exception& e)
  {
    problem = std::string("Pipeline compositing failed: ") + e.what();
  }
  this->CompositeTime += Milliseconds(finishStart);
  this->CompositeWaitTime = 1e3 * cstats.TransportSeconds;
  row[6] = this->CompositeTime;
  row[8] = this->CompositeWaitTime;
  std::vector<double> all(row.begin(), row.end());
  all.resize(row.size() * ranks);
  bool failed = !problem.empty();
  for (int r = 1; r < ranks; ++r)
  {
    controller->Receive(&all[row.size() * r], static_cast<vtkIdType>(row.size()), r, PipelineStatisticsTag);
    failed = failed || all[row.size() * r + row.size() - 1] != 0;
  }
  this->SetRankStatistics(all, static_cast<int>(row.size()));
  in.LastImageStale = true;
  if (failed)
  {
    in.PipelineSynced = false;
    vtkErrorMacro(<< "A rank failed in the pipelined frame (see its error); nothing drawn.");
    return;
  }
  this->DisplayImage(ren, vol, W, H);
}

//------------------------------------------------------------------------------
void vtkParallelRayCastMapper::DisplayImage(vtkRenderer* ren, vtkVolume* vol, int W, int H)
{
  // The whole image (the helper maps its first and last texel centres to the viewport's
  // edges, which is where the rays were cast), as premultiplied 8-bit RGBA.
  vtkInternals& in = *this->Internals;
  const auto stageStart = Clock::now();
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
  this->DisplayTime = Milliseconds(stageStart);
  if (this->ReportProgress)
  {
    double progress = 1.0;
    this->InvokeEvent(vtkCommand::VolumeMapperRenderProgressEvent, &progress);
  }
}

//------------------------------------------------------------------------------
std::string vtkParallelRayCastMapper::CheckProperty(vtkVolume* vol, Scene& scene)
{
  if (this->BlendMode != vtkVolumeMapper::COMPOSITE_BLEND)
  {
    return "Only composite blending is supported (blend mode " + std::to_string(this->BlendMode) + ").";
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
  if (!scene.Property->GetDisableGradientOpacity() && scene.Property->HasGradientOpacity())
  {
    scene.GradientOpacity = scene.Property->GetGradientOpacity();
  }
  if (!this->Internals->Display)
  {
    return "No vtkRayCastImageDisplayHelper override is registered; link or import VTK::RenderingVolumeOpenGL2.";
  }
  return std::string();
}

//------------------------------------------------------------------------------
std::string vtkParallelRayCastMapper::CheckInput(Scene& scene)
{
  scene.Input = vtkImageData::SafeDownCast(this->GetInput());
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
  int cellFlag = 0;
  scene.Scalars = vtkAbstractMapper::GetScalars(
    scene.Input, this->ScalarMode, this->ArrayAccessMode, this->ArrayId, this->ArrayName, cellFlag);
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
    return "The scalars have " + std::to_string(scene.Scalars->GetNumberOfTuples()) + " tuples for " +
      std::to_string(scene.Input->GetNumberOfPoints()) + " points.";
  }
  scene.Input->GetSpacing(scene.Spacing);
  if (!(scene.Spacing[0] > 0 && scene.Spacing[1] > 0 && scene.Spacing[2] > 0))
  {
    std::ostringstream os;
    os << "The input's spacing (" << scene.Spacing[0] << ", " << scene.Spacing[1] << ", " << scene.Spacing[2]
       << ") must be positive.";
    return os.str();
  }
  return std::string();
}

//------------------------------------------------------------------------------
bool vtkParallelRayCastMapper::UpdatePiece(
  const int wholeExtent[6], bool ghost, Scene& scene, std::string& problem)
{
  vtkInternals& in = *this->Internals;
  vtkMultiProcessController* controller = this->Controller;
  const int ranks = controller->GetNumberOfProcesses();
  const int rank = controller->GetLocalProcessId();
  const int axis = this->SlabAxis;
  const vtkparc::SlabLayout layout = vtkparc::SlabLayout::FromLevel(wholeExtent, this->PARCLevel, axis);
  const vtkparc::CubeLattice& lattice = layout.Lattice;
  const int slabs = layout.GetNumberOfSlabs();
  const vtkMTimeType tfTime = TransferFunctionTime(scene);
  const std::array<int, 6> whole{ { wholeExtent[0], wholeExtent[1], wholeExtent[2], wholeExtent[3], wholeExtent[4],
    wholeExtent[5] } };
  if (whole != in.WholeExtentArray() || in.Cuts.size() != static_cast<std::size_t>(ranks + 1) ||
    in.CutsAxis != axis || in.SlabWidth != lattice.CubeSize[axis] || in.CutsSlabs != slabs)
  {
    in.Cuts = vtkparc::PartitionSlabs(std::vector<double>(slabs, 0.0), ranks, vtkparc::PartitionMethod::Naive).Cuts;
    std::copy(whole.begin(), whole.end(), in.WholeExtent);
    in.CutsAxis = axis;
    in.SlabWidth = lattice.CubeSize[axis];
    in.CutsSlabs = slabs;
    in.BalancedTime = 0;
  }
  // Whether to re-balance must be the same decision everywhere: it opens collectives.
  int localBalance = in.BalancedTime != tfTime || in.BalancedMethod != this->PartitionMethod ? 1 : 0;
  int anyBalance = 0;
  controller->AllReduce(&localBalance, &anyBalance, 1, vtkCommunicator::MAX_OP);
  const bool balance = anyBalance != 0;

  for (int pass = 0; pass < 2; ++pass)
  {
    // This rank's slabs as samples [a c, b c], plus the ghost layer, clamped to the whole extent.
    const int a = in.Cuts[rank], b = in.Cuts[rank + 1];
    // No slabs (a >= b): nothing to cast; still in every collective below.
    layout.SampleExtent(a, b, 0, in.PieceExtent);
    int request[6];
    RequestExtentOf(layout, a, b, ghost ? 1 : 0, request);
    in.LastPiece = b == slabs;
    std::copy(in.PieceExtent, in.PieceExtent + 6, in.LocalBounds);
    problem.clear();
    std::copy(request, request + 6, in.RequestExtent);
    in.HaveRequest = true;
    if (vtkAlgorithm* producer = this->GetInputAlgorithm())
    {
      // A producer whose data already holds the new piece would not re-execute, and this rank
      // would keep more slices than it needs: only when the piece moved, read again.
      vtkImageData* current = vtkImageData::SafeDownCast(this->GetInput());
      if (current && !std::equal(request, request + 6, current->GetExtent()))
      {
        producer->Modified();
      }
      producer->UpdateExtent(request);
    }
    problem = this->CheckInput(scene);
    const bool ok = problem.empty();
    if (!AllOk(controller, ok))
    {
      return false;
    }
    if (!balance || pass == 1)
    {
      break;
    }

    // Sum every rank's non-empty cubes per slab (each counts only its own slabs), then balance.
    const std::vector<double> range = this->GlobalScalarRange(scene, true);
    this->BuildTables(scene, range[0], range[1]);
    const auto support = vtkparc::OpacitySupport::FromTable(in.Tables.Opacity.data(), in.Tables.Size,
      in.Tables.ScalarMin, (in.Tables.ScalarMax - in.Tables.ScalarMin) / (in.Tables.Size - 1));
    std::vector<double> local(slabs, 0.0);
    if (a < b)
    {
      vtkparc::CubeRanges ranges;
      ranges.Reset(lattice);
      std::array<int, 3> begin{ { 0, 0, 0 } }, end = lattice.CubeDims;
      begin[axis] = a;
      end[axis] = b;
      const int* ext = scene.Input->GetExtent();
      try
      {
        switch (scene.Scalars->GetDataType())
        {
          vtkTemplateMacro(BlockRangesTyped<VTK_TT>(scene.Scalars, ext, wholeExtent, begin, end, ranges));
        }
      }
      catch (const std::exception& e)
      {
        problem = std::string("The input does not hold this rank's slabs: ") + e.what();
      }
      std::vector<std::uint8_t> flags;
      vtkparc::ClassifyCubes(ranges, support, flags);
      const std::vector<std::int64_t> counts = vtkparc::CountSlabs(lattice, flags, axis);
      for (int s = 0; s < slabs; ++s)
      {
        local[s] = static_cast<double>(counts[s]);
      }
    }
    vtkparc::SlabPartition partition;
    std::string balanceProblem;
    if (!vtkparc::PartitionSlabsOverRanks(controller, problem.empty(), local, ranks,
          static_cast<vtkparc::PartitionMethod>(this->PartitionMethod), partition, balanceProblem))
    {
      if (problem.empty())
      {
        problem = balanceProblem;
      }
      return false;
    }
    const std::vector<int>& cuts = partition.Cuts;
    in.SlabCounts = local;
    in.BalancedTime = tfTime;
    in.BalancedMethod = this->PartitionMethod;
    const bool moved = cuts[rank] != in.Cuts[rank] || cuts[rank + 1] != in.Cuts[rank + 1];
    in.Cuts = cuts;
    int anyMoved = 0, mine = moved ? 1 : 0;
    controller->AllReduce(&mine, &anyMoved, 1, vtkCommunicator::MAX_OP);
    if (!anyMoved)
    {
      break;
    }
  }
  return true;
}

//------------------------------------------------------------------------------
std::vector<double> vtkParallelRayCastMapper::GlobalScalarRange(Scene& scene, bool parallel)
{
  double range[2] = { std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity() };
  if (scene.Scalars && scene.Scalars->GetNumberOfTuples() > 0)
  {
    scene.Scalars->GetRange(range, 0);
  }
  if (parallel)
  {
    double mine[2] = { range[0], -range[1] }, all[2];
    this->Controller->AllReduce(mine, all, 2, vtkCommunicator::MIN_OP);
    range[0] = all[0];
    range[1] = -all[1];
  }
  return { range[0], range[1] };
}

//------------------------------------------------------------------------------
void vtkParallelRayCastMapper::BuildTables(Scene& scene, double scalarMin, double scalarMax)
{
  vtkparc::ClassificationTables& t = this->Internals->Tables;
  t.ScalarMin = scalarMin;
  t.ScalarMax = scalarMax;
  // Integer data: one entry per integer value, so the entries sit exactly on the values the
  // voxels hold and lookups of voxel values are exact; otherwise 4096 entries.
  const int type = scene.Scalars ? scene.Scalars->GetDataType() : VTK_FLOAT;
  const bool integral = type != VTK_FLOAT && type != VTK_DOUBLE;
  const double range = t.ScalarMax - t.ScalarMin;
  t.Size = integral && range >= 1 && range < 65536 ? static_cast<int>(range) + 1 : 4096;
  if (!(t.ScalarMax > t.ScalarMin))
  {
    t.ScalarMax = t.ScalarMin + 1; // constant volume (or no data)
    t.Size = 2;
  }
  if (!std::isfinite(t.ScalarMin))
  {
    t.ScalarMin = 0;
    t.ScalarMax = 1;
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
}

//------------------------------------------------------------------------------
bool vtkParallelRayCastMapper::UpdateClassification(vtkVolume* vol, Scene& scene, bool needGradient, bool parallel)
{
  vtkInternals& in = *this->Internals;
  const bool emptyPiece = in.PieceExtent[2 * this->SlabAxis] > in.PieceExtent[2 * this->SlabAxis + 1];
  std::string problem;
  bool inputChanged = false;
  if (!emptyPiece)
  {
    SetWorldSpacing(vol, scene);
    inputChanged = in.Scalars != scene.Scalars || in.ScalarsMTime != scene.Scalars->GetMTime() ||
      in.InputMTime != scene.Input->GetMTime() ||
      in.Dims != std::array<int, 3>{ { scene.Dims[0], scene.Dims[1], scene.Dims[2] } };
    try
    {
      // Serial: the level's lattice. Parallel: the whole volume's cube size on this piece.
      vtkparc::CubeLattice lattice;
      if (parallel)
      {
        const auto whole = vtkparc::SlabLayout::FromLevel(in.WholeExtent, this->PARCLevel, this->SlabAxis);
        lattice = vtkparc::CubeLattice::FromCubeSize(scene.Dims, whole.Lattice.CubeSize.data());
      }
      else
      {
        const int* e = scene.Input->GetExtent();
        lattice = vtkparc::SlabLayout::FromLevel(e, this->PARCLevel, this->SlabAxis).Lattice;
      }
      if (inputChanged || in.Ranges.Lattice != lattice)
      {
        in.Ranges.Reset(lattice);
        switch (scene.Scalars->GetDataType())
        {
          vtkTemplateMacro(RangesTyped<VTK_TT>(scene.Scalars, scene.Dims, in.Ranges));
        }
        in.ClassifiedRanges = false;
      }
      if (inputChanged)
      {
        in.HaveGradient = false;
        in.Gradient.clear();
        in.ClassifiedTime = 0;
      }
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
      problem = std::string("Cannot prepare the volume: ") + e.what();
    }
    in.Scalars = scene.Scalars;
    in.ScalarsMTime = scene.Scalars->GetMTime();
    in.InputMTime = scene.Input->GetMTime();
    in.Dims = { { scene.Dims[0], scene.Dims[1], scene.Dims[2] } };
  }
  if (parallel ? !AllOk(this->Controller, problem.empty()) : !problem.empty())
  {
    vtkErrorMacro(<< (problem.empty() ? "Another rank cannot prepare its piece; nothing drawn." : problem));
    return false;
  }

  // The sample distance, scalar range and gradient range every rank uses.
  const double minSpacing = emptyPiece ? std::numeric_limits<double>::infinity()
                                       : std::min({ scene.WorldSpacing[0], scene.WorldSpacing[1], scene.WorldSpacing[2] });
  double step = this->SampleDistance > 0 ? this->SampleDistance : 0.5 * minSpacing;
  if (this->LockSampleDistanceToInputSpacing && !emptyPiece)
  {
    const double average = (scene.WorldSpacing[0] + scene.WorldSpacing[1] + scene.WorldSpacing[2]) / 3;
    const int* e = parallel ? in.WholeExtent : scene.Input->GetExtent();
    const double voxels = (e[1] - e[0] + 1.0) * (e[3] - e[2] + 1.0) * (e[5] - e[4] + 1.0);
    step = average / 200.0 * std::cbrt(voxels / 8.0);
  }
  const std::vector<double> range = this->GlobalScalarRange(scene, parallel);
  double gradientMax = emptyPiece ? 0.0 : in.GradientMax;
  if (parallel)
  {
    double mine[2] = { step, -gradientMax }, all[2];
    this->Controller->AllReduce(mine, all, 2, vtkCommunicator::MIN_OP);
    step = all[0];
    gradientMax = -all[1];
  }
  this->SampleDistanceInUse = step;

  // Tables as the casting looks them up, and the cubes they make visible.
  const vtkMTimeType tfTime = TransferFunctionTime(scene);
  if (tfTime != in.ClassifiedTime || step != in.ClassifiedStep || !in.ClassifiedRanges ||
    range[0] != in.ClassifiedRange[0] || range[1] != in.ClassifiedRange[1])
  {
    this->BuildTables(scene, range[0], range[1]);
    vtkparc::ClassificationTables& t = in.Tables;
    t.CorrectForStep(step, scene.Property->GetScalarOpacityUnitDistance());
    t.GradientOpacity.clear();
    if (scene.GradientOpacity)
    {
      t.GradientMax = gradientMax > 0 ? gradientMax : 1;
      t.GradientOpacity.resize(1024);
      scene.GradientOpacity->GetTable(0, t.GradientMax, 1024, t.GradientOpacity.data());
    }
    if (!emptyPiece)
    {
      const auto support = vtkparc::OpacitySupport::FromTable(
        t.Opacity.data(), t.Size, t.ScalarMin, (t.ScalarMax - t.ScalarMin) / (t.Size - 1));
      in.Occupancy.Lattice = in.Ranges.Lattice;
      this->NumberOfNonEmptyCubes = vtkparc::ClassifyCubes(in.Ranges, support, in.Occupancy.NonEmpty);
      in.Occupancy.BuildFaces();
    }
    else
    {
      this->NumberOfNonEmptyCubes = 0;
    }
    in.ClassifiedTime = tfTime;
    in.ClassifiedStep = step;
    in.ClassifiedRanges = true;
    in.ClassifiedRange[0] = range[0];
    in.ClassifiedRange[1] = range[1];
  }
  return true;
}

//------------------------------------------------------------------------------
std::vector<double> vtkParallelRayCastMapper::StatisticsRow() const
{
  const vtkInternals& in = *this->Internals;
  const int rank = this->Controller->GetLocalProcessId();
  return { static_cast<double>(in.Cuts[rank]), static_cast<double>(in.Cuts[rank + 1]),
    static_cast<double>(this->NumberOfNonEmptyCubes), static_cast<double>(this->NumberOfRays),
    static_cast<double>(this->NumberOfSamples), this->ScanConversionTime + this->CastingTime, this->CompositeTime,
    static_cast<double>(this->BytesSent), this->CompositeWaitTime };
}

void vtkParallelRayCastMapper::GatherRankStatistics()
{
  vtkMultiProcessController* c = this->Controller;
  const std::vector<double> mine = this->StatisticsRow();
  std::vector<double> all(mine.size() * static_cast<std::size_t>(c->GetNumberOfProcesses()));
  c->Gather(mine.data(), all.data(), static_cast<vtkIdType>(mine.size()), 0);
  this->SetRankStatistics(all, static_cast<int>(mine.size()));
}

void vtkParallelRayCastMapper::SetRankStatistics(const std::vector<double>& rows, int stride)
{
  vtkInternals& in = *this->Internals;
  vtkMultiProcessController* c = this->Controller;
  const int ranks = c->GetNumberOfProcesses();
  in.RankStatistics = vtkSmartPointer<vtkTable>::New();
  if (c->GetLocalProcessId() != 0)
  {
    return;
  }
  const char* names[9] = { "FirstSlab", "EndSlab", "Cubes", "Rays", "Samples", "RenderMs", "CompositeMs",
    "BytesSent", "CompositeWaitMs" };
  vtkNew<vtkIntArray> rankColumn;
  rankColumn->SetName("Rank");
  for (int r = 0; r < ranks; ++r)
  {
    rankColumn->InsertNextValue(r);
  }
  in.RankStatistics->AddColumn(rankColumn);
  for (int k = 0; k < 9; ++k)
  {
    vtkNew<vtkDoubleArray> column;
    column->SetName(names[k]);
    for (int r = 0; r < ranks; ++r)
    {
      column->InsertNextValue(rows[static_cast<std::size_t>(stride) * r + k]);
    }
    in.RankStatistics->AddColumn(column);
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
  os << indent << "Controller: " << this->Controller << "\n";
  static const char* composite[] = { "BinarySwap", "DirectSend", "Pipeline" };
  os << indent << "CompositeMethod: " << composite[this->CompositeMethod] << "\n";
  static const char* partition[] = { "Naive", "MinMax", "MinSquaredDeviation" };
  os << indent << "PartitionMethod: " << partition[this->PartitionMethod] << "\n";
  os << indent << "SlabAxis: " << this->SlabAxis << "\n";
  os << indent << "DisplayOnAllRanks: " << this->DisplayOnAllRanks << "\n";
  os << indent << "LastFramePipelined: " << this->LastFramePipelined << "\n";
  os << indent << "Last render: " << this->NumberOfRays << " rays, " << this->NumberOfSamples << " samples ("
     << this->NumberOfVisibleSamples << " visible), " << this->NumberOfEarlyTerminatedRays
     << " terminated early, " << this->NumberOfNonEmptyCubes << " non-empty cubes; ms: classify "
     << this->ClassificationTime << ", scan " << this->ScanConversionTime << ", cast " << this->CastingTime
     << ", display " << this->DisplayTime << ", composite " << this->CompositeTime << " (" << this->BytesSent
     << " bytes sent)\n";
}
