// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
#include "vtkParallelRayCastMapper.h"

#include "vtkAlgorithmOutput.h"
#include "vtkPARCCompositeImage.h"
#include "vtkPARCCompositeTags.h"
#include "vtkPARCCompositor.h"
#include "vtkPARCControllerTransport.h"
#include "vtkPARCCubeGrid.h"
#include "vtkPARCDistributedPartition.h"
#include "vtkPARCFrameProtocol.h"
#include "vtkPARCOpacitySupport.h"
#include "vtkPARCPieceMove.h"
#include "vtkPARCRankStatistics.h"
#include "vtkPARCRayCastImage.h"
#include "vtkPARCRayCaster.h"
#include "vtkPARCSampleWindow.h"
#include "vtkPARCSceneBridge.h"
#include "vtkPARCSlabLayout.h"
#include "vtkPARCSlabPartition.h"
#include "vtkPARCSparseVolume.h"
#include "vtkPARCViewCost.h"

#include "vtkAlgorithm.h"
#include "vtkCallbackCommand.h"
#include "vtkCamera.h"
#include "vtkColorTransferFunction.h"
#include "vtkCommand.h"
#include "vtkCommunicator.h"
#include "vtkDataArray.h"
#include "vtkDataObject.h"
#include "vtkDemandDrivenPipeline.h"
#include "vtkDoubleArray.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkMatrix4x4.h"
#include "vtkMultiProcessController.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPlane.h"
#include "vtkPlaneCollection.h"
#include "vtkPointData.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkSMPTools.h"
#include "vtkSmartPointer.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkTable.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"
#include "vtkWeakPointer.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

vtkStandardNewMacro(vtkParallelRayCastMapper);
vtkCxxSetObjectMacro(vtkParallelRayCastMapper, Controller, vtkMultiProcessController);

namespace
{
using Clock = std::chrono::steady_clock;

// Float gradient stores of 8-bit data larger than this are packed (see PrepareVoxels): about
// where packed words stop costing time. Packed over float frame time, shaded random scenes,
// one thread, 384^2: engine (100 MB of floats) 0.91 and 0.95 (two seeds, separate processes);
// hydrogen (25 MB) 0.85-1.08, median 1.01 over six seeds, and neghip (3 MB) 1.05-1.21 over
// four (both forms in one process, frames alternating).
constexpr double PackGradientsAbove = 32.0 * 1024 * 1024;

// The fewest slabs the slab layout of a render over `ranks` ranks holds (SlabLayout::FromLevel
// thins an automatic lattice's slabs to reach it): MinimumSlabsPerRank per rank, except for a
// source that answers sparse (its cubes are its bricks) and serially (nothing to balance).
// `input`: the producer's output information, the same on every rank.
int MinimumSlabs(vtkInformation* input, int ranks)
{
  const bool sparse = input && input->Has(vtkPARCSparseVolume::SPARSE_SOURCE()) &&
    input->Get(vtkPARCSparseVolume::SPARSE_SOURCE()) != 0;
  return ranks > 1 && !sparse ? vtkparc::MinimumSlabsPerRank * ranks : 0;
}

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

// The samples a rank asks its input for: its slabs with `ghost` samples on each side; a rank
// without slabs still asks for one slice (an empty request is not one every reader honours).
void RequestExtentOf(
  const vtkparc::SlabLayout& layout, int first, int end, int ghost, int request[6])
{
  layout.SampleExtent(first, end, ghost, request);
  if (first >= end)
  {
    const int a = layout.Axis;
    request[2 * a] = request[2 * a + 1] = layout.WholeExtent[2 * a];
  }
}

// A plane n . x + c >= 0 in frame A, in frame B where x_A = M x_B.
vtkparc::ClipPlane PlaneIn(const vtkparc::ClipPlane& q, vtkMatrix4x4* m)
{
  vtkparc::ClipPlane r{ { 0, 0, 0, q[3] } };
  for (int c = 0; c < 3; ++c)
  {
    for (int k = 0; k < 3; ++k)
    {
      r[c] += q[k] * m->GetElement(k, c);
    }
  }
  for (int k = 0; k < 3; ++k)
  {
    r[3] += q[k] * m->GetElement(k, 3);
  }
  return r;
}

// The errors the input's producer reported in its latest execution. A reader that cannot read
// its file reports an error and still hands on an image of the right extent (uninitialised
// samples); without this, such a rank would render garbage, silently. The producer may have
// executed before Render() (the renderer asks for bounds first), so the watch is kept on it:
// StartEvent clears the record, ErrorEvent keeps the first message (an observer keeps VTK from
// printing it; the mapper's error relays it).
class ProducerWatch
{
public:
  ProducerWatch()
  {
    this->OnStart->SetClientData(this);
    this->OnStart->SetCallback(&ProducerWatch::Started);
    this->OnError->SetClientData(this);
    this->OnError->SetCallback(&ProducerWatch::Failed);
  }
  ~ProducerWatch() { this->Watch(nullptr); }
  ProducerWatch(const ProducerWatch&) = delete;
  ProducerWatch& operator=(const ProducerWatch&) = delete;

  /**
   * Watch `producer` from now on. A producer not watched before is marked modified, so that
   * its next update (the one about to be asked for) runs under the watch.
   */
  void Watch(vtkAlgorithm* producer)
  {
    if (producer == this->Producer.GetPointer())
    {
      return;
    }
    if (this->Producer)
    {
      this->Producer->RemoveObserver(this->StartTag);
      this->Producer->RemoveObserver(this->ErrorTag);
    }
    this->Producer = producer;
    this->Message.clear();
    if (producer)
    {
      this->StartTag = producer->AddObserver(vtkCommand::StartEvent, this->OnStart);
      this->ErrorTag = producer->AddObserver(vtkCommand::ErrorEvent, this->OnError);
      producer->Modified();
    }
  }

  /// An empty string, or how the producer's latest execution failed.
  std::string Problem() const
  {
    if (this->Message.empty() || !this->Producer)
    {
      return std::string();
    }
    return std::string("The input's producer (") + this->Producer->GetClassName() +
      ") failed: " + this->Message;
  }

private:
  static void Started(vtkObject*, unsigned long, void* self, void*)
  {
    static_cast<ProducerWatch*>(self)->Message.clear();
  }
  static void Failed(vtkObject*, unsigned long, void* self, void* message)
  {
    auto* watch = static_cast<ProducerWatch*>(self);
    if (!watch->Message.empty())
    {
      return;
    }
    watch->Message = message ? static_cast<const char*>(message) : "(no message)";
    // The message starts with VTK's "ERROR: In file, line N\nclass (address): ".
    const std::size_t at = watch->Message.find("): ");
    if (at != std::string::npos)
    {
      watch->Message = watch->Message.substr(at + 3);
    }
    while (
      !watch->Message.empty() && std::isspace(static_cast<unsigned char>(watch->Message.back())))
    {
      watch->Message.pop_back();
    }
  }

  vtkWeakPointer<vtkAlgorithm> Producer;
  vtkNew<vtkCallbackCommand> OnStart, OnError;
  unsigned long StartTag = 0, ErrorTag = 0;
  std::string Message;
};

vtkparc::CompositeMethod CompositeMethodOf(int method)
{
  switch (method)
  {
    case vtkParallelRayCastMapper::DIRECT_SEND:
      return vtkparc::CompositeMethod::DirectSend;
    case vtkParallelRayCastMapper::PIPELINE:
      return vtkparc::CompositeMethod::Pipeline;
    default:
      return vtkparc::CompositeMethod::BinarySwap;
  }
}

// What every rank says when the collective check of a view's costs (VIEW's or TERMINATION's)
// fails: this rank's own problem, another rank's, or costs no partition takes.
std::string ViewCostFailure(const std::string& problem, bool valid)
{
  if (!problem.empty())
  {
    return problem;
  }
  return valid ? "Another rank cannot estimate the view's cost (see its error); nothing drawn."
               : "The view's cost estimate is negative or not finite; nothing drawn.";
}
} // anonymous namespace

//------------------------------------------------------------------------------
// The state a render keeps between frames, and Render()'s stages. Every stage that talks to
// other ranks is reached by all of them, whatever happened locally, so that no rank waits
// forever on another; a stage that fails has reported why and returns false everywhere.
class vtkParallelRayCastMapper::vtkInternals
{
public:
  explicit vtkInternals(vtkParallelRayCastMapper* self)
    : Self(self)
  {
  }

  vtkParallelRayCastMapper* Self;

  // ---- the frame being rendered
  vtkparc::Scene Scene;
  int Width = 1, Height = 1; // ray-cast resolution
  bool Parallel = false;
  int Rank = 0, Ranks = 1;
  Clock::time_point FrameStart;
  const float* MaxDistance = nullptr; // per ray, where opaque geometry ends it

  // ---- what the cached voxel-derived state (cube ranges, gradients) was built from
  vtkDataArray* Scalars = nullptr; // compared, never dereferenced
  vtkMTimeType ScalarsMTime = 0;
  vtkMTimeType InputMTime = 0;
  std::array<int, 3> Dims{ { 0, 0, 0 } };
  vtkparc::CubeRanges Ranges;
  vtkDataArray* RangeScalars = nullptr; // the finite scalar range's array (compared only)
  vtkMTimeType RangeMTime = 0;
  double RangeCache[2] = { 0, 0 };
  std::array<int, 3> RangesOrigin{ { 0, 0, 0 } }; // the lattice's sample 0 in the input
  // Per-voxel gradients: this rank's input's voxel 0 is at GradientOffset floats in, the store's
  // first slice along the slab axis at GradientStoreFirst (whole-extent index; parallel).
  std::vector<float> Gradient;
  std::size_t GradientOffset = 0;
  int GradientStoreFirst = 0;
  double GradientMax = 0;
  double GradientUnit = 1; // world gradient of one stored unit (a power of two)
  bool HaveGradient = false;
  bool GradientPacked = false; // Gradient holds packed words (VolumeSamples::PackedGradient)

  // ---- classification, rebuilt when the transfer functions, the step or the range change
  vtkMTimeType ClassifiedTime = 0;
  double ClassifiedStep = -1;
  bool ClassifiedRanges = false;
  double ClassifiedRange[2] = { 0, 0 };
  vtkparc::ClassificationTables Tables;
  vtkparc::Occupancy Occupancy;
  vtkparc::PreIntegrationTable PreIntegrationTable; // for Tables, when PreIntegration is on
  bool PreIntegrationCurrent = false;

  // ---- per view
  vtkparc::RayGeometry Geometry;
  vtkparc::RayBounds Bounds;
  std::vector<std::int64_t> SampleWindow;
  vtkNew<vtkMatrix4x4> WorldFromIndex;
  vtkparc::RayCastImage Image;
  double LastCastSeconds = 0;

  // ---- this rank's piece: the slab extent it renders (whole-extent indices), the sample box
  // it owns, and whether the plane after it is its own (the last piece only)
  int PieceExtent[6] = { 0, -1, 0, -1, 0, -1 };
  double LocalBounds[6] = { 0, -1, 0, -1, 0, -1 };
  bool LastPiece = true;
  int RequestExtent[6] = { 0, -1, 0, -1, 0, -1 };
  int RequestCubeExtent[6] = { 0, -1, 0, -1, 0, -1 }; // its slab, without the ghost layer
  int ProducerExtent[6] = { 0, -1, 0, -1, 0, -1 };    // what the producer was last asked for
  bool HaveRequest = false;
  // ---- which bricks of a sparse input to ask for: the scalar values the classification makes
  // visible (SparseLoad), or every varying cube (SparseLoadAll); before the first
  // classification, none (SparseLoadKnown false: the cube ranges come first)
  bool SparseLoadKnown = false;
  bool SparseLoadAll = false;
  int SparseApron = 1; // 0 once the mapper knows it computes no gradients
  vtkparc::OpacitySupport SparseLoad;
  vtkMTimeType SparseLoadTime = 0;
  double SparseLoadRange[2] = { 0, -1 };
  const vtkparc::OpacitySupport* SparseLoadRequest() const
  {
    static const vtkparc::OpacitySupport none;
    return this->Self->LoadAllSparseBricks || (this->SparseLoadKnown && this->SparseLoadAll)
      ? nullptr
      : (this->SparseLoadKnown ? &this->SparseLoad : &none);
  }
  std::string EnsureSparseBricks(const std::vector<double>& range);

  // ---- (parallel) the piece this rank holds: the image it rendered last (the producer's
  // output, or one the mapper assembled from what it held and the slices it read), its slabs,
  // and what it was read under (the data is still the producer's while these are unchanged)
  vtkSmartPointer<vtkImageData> Held;
  vtkSmartPointer<vtkDataArray> HeldScalars; // the array the mapper selected in it
  bool HeldAssembled = false;
  int HeldSlabs[2] = { 0, 0 };
  vtkAlgorithm* HeldProducer = nullptr; // compared only
  vtkMTimeType HeldPipelineTime = 0, HeldOutputTime = 0;
  std::string HeldSelection;
  // ---- this frame's move of the piece, if it kept what it held: what the voxel-derived
  // state carries over (vtkPARCPieceMove.h), and the slices read from the producer
  bool HaveMove = false;
  bool MoveCarries = false; // the derived state is the held piece's, classified
  vtkparc::PieceMove Move;
  vtkIdType SlicesRead = 0;
  std::vector<double> GradientSliceMax; // per input slice along the slab axis (parallel)
  double ClassifiedGradientMax = -1;

  // ---- the slab partition over the ranks, and what it was balanced for
  vtkparc::SlabLayout Layout;
  bool HaveLayout = false;
  std::vector<int> Cuts;
  vtkMTimeType BalancedTime = 0;
  int BalancedMethod = -1;
  std::vector<double> SlabCounts; // non-empty cubes per slab (what EmptyPieces trusts)

  // ---- the view-dependent balance (CostModel VIEW or MEASURED): this rank's estimate for its
  // slabs and the cuts of the last frame, what its cast took, the rates the hysteresis weighs
  // (ms per sample cast, ms per slab read), and the summed costs last partitioned
  std::vector<double> ViewEstimate;
  std::vector<int> EstimateCuts;
  double LastCastSamples = -1;
  // (MEASURED_TERMINATION) the cuts and this rank's terminated estimate of the last frame
  std::vector<int> TerminatedCuts;
  double LastOwnEstimate = -1;
  double MsPerSample = 0, MsPerSlab = 0;
  std::vector<double> ViewCosts;
  // (TERMINATION) the optical depth per world unit of this piece's cubes, for the occupancy it
  // was computed for (cleared when the cubes are classified again)
  std::vector<float> CubeDensity;
  // (TERMINATION) the frame's slab images and the exchange's buffers, kept so that their
  // megabytes are not taken from the system again, page by page, every frame
  vtkparc::SlabImages SlabImageBuffer;
  std::vector<float> ExchangeSend, ExchangeReceived;
  vtkNew<vtkDoubleArray> SlabCostArray;
  vtkSmartPointer<vtkTable> RankStatistics;

  // ---- messages: the transport whose sends outlive a frame, the frame-key protocol
  std::unique_ptr<vtkparc::ControllerTransport> Transport;
  vtkparc::FrameProtocol Protocol;
  ProducerWatch Producer; // whether the input's producer failed in its latest execution
  vtkparc::CompositeBuffers CompositeScratch; // reused from frame to frame

  vtkparc::ControllerTransport& TransportFor(vtkMultiProcessController* controller)
  {
    if (!this->Transport || this->Transport->GetController() != controller)
    {
      this->Transport.reset(new vtkparc::ControllerTransport(controller));
    }
    return *this->Transport;
  }

  // Stages, in the order Render() calls them.
  bool BeginFrame(vtkRenderer* ren, vtkVolume* vol);
  enum class Sync
  {
    Synchronous, // go on with the synchronous stages
    Finished,    // pipelined: the frame is done
    Failed       // ranks disagree: reported, nothing drawn
  };
  Sync SynchronizeFrame(vtkRenderer* ren, vtkVolume* vol);
  bool PerVolumeInitialization(vtkVolume* vol);
  bool PerImageInitialization(vtkRenderer* ren, vtkVolume* vol);
  bool CastPiece(vtkRenderer* ren, vtkVolume* vol);
  std::string CastImage(vtkRenderer* ren, vtkVolume* vol);
  bool CompositePieces(vtkVolume* vol);
  void DisplayRenderedImage(vtkRenderer* ren, vtkVolume* vol);
  bool RebalanceForView(vtkRenderer* ren, vtkVolume* vol);
  bool RebalanceTerminated(vtkRenderer* ren, vtkVolume* vol);
  void ExchangeSlabImages(vtkparc::SlabImages& images, int first, int end, bool valid,
    std::size_t pixels, double agreed[3], double scale = 1, std::vector<double>* scales = nullptr);
  bool TerminatedPartitionFromFlags(const std::vector<std::uint8_t>& flags,
    const std::vector<float>& density, int first, int end, std::string& problem,
    vtkparc::SlabPartition& partition);
  /// The terminated slab costs of exchanged `images` as a cost function whose every call walks
  /// this rank's share of the coarse pixels and sums the shares over the ranks. Collective.
  vtkparc::TerminatedCostFunction SharedTerminatedCosts(const vtkparc::SlabImages& images);
  bool ApplyRebalance(vtkRenderer* ren, vtkVolume* vol, const vtkparc::RebalancePlan& plan);
  std::vector<double> EstimateOwnSlabs(vtkVolume* vol);
  /// The cubes the casting samples, whose costs the view estimates: the classified ones, or
  /// (`all`, filled here) every cube where every cube is sampled.
  const vtkparc::Occupancy& DensityCubes(vtkparc::Occupancy& all) const;
  /// TERMINATION's estimate of `cubes` for the prepared view, and its coarse image's pixels
  /// (the same on every rank: the same image and options).
  void EstimateImages(const vtkparc::Occupancy& cubes, const std::vector<float>& density,
    const vtkparc::ViewCostOptions& options, vtkparc::SlabImages& images) const;
  std::size_t CoarsePixels() const;
  /// The whole lattice's occupancy from cube `flags` (NonEmpty), placed in the input's index
  /// space as the caster's is.
  vtkparc::Occupancy OccupancyFromFlags(
    const vtkparc::CubeLattice& lattice, const std::vector<std::uint8_t>& flags) const;
  void RecordCast();

  // Parts of the stages.
  std::string GatherProperty(vtkVolume* vol);
  std::string GatherInput();
  bool ReadWholeExtent(std::string& problem);
  bool UpdatePiece(int ghost, std::string& problem);
  void ReadPiece(int first, int end, int ghost, std::string& problem);
  void UpdateProducer(vtkAlgorithm* producer, const int request[6]);
  bool MovePiece(vtkRenderer* ren, vtkVolume* vol);
  bool HeldIsCurrent(vtkAlgorithm* producer);
  bool TakeHeldPiece(const int request[6], int first, int end, std::string& problem);
  void HoldInput(vtkAlgorithm* producer, int first, int end);
  void GatherHeld();
  std::string ArraySelection() const;
  std::vector<double> CountSlabCubes(const vtkparc::CubeLattice& lattice, int first, int end,
    std::string& problem, std::vector<std::uint8_t>* flags = nullptr,
    std::vector<float>* density = nullptr);
  std::vector<double> ViewCostsFromFlags(
    const std::vector<std::uint8_t>& flags, std::string& problem);
  vtkRenderer* Renderer = nullptr; // of the frame being rendered
  vtkVolume* Volume = nullptr;
  bool UpdateClassification(vtkVolume* vol, bool needGradient);
  std::string PrepareVoxels(
    vtkVolume* vol, bool needGradient, const std::vector<double>& range, bool carry);
  void ClassifyVoxels(
    const std::vector<double>& range, double step, double gradientMax, bool carryMask);
  std::vector<double> FrameRange; // the range every rank agreed on in this frame
  double StepFor(const double worldSpacing[3], const int* extent) const;
  int PreIntegrationGhost(vtkVolume* vol);
  int GhostSamples(vtkVolume* vol);
  std::vector<double> GlobalScalarRange();
  std::string PrepareView(vtkRenderer* ren, vtkVolume* vol);
  void ComputeSampleWindow(vtkVolume* vol);
  // World -> the whole extent's continuous sample index (index 0: its first sample), with the
  // input's origin, spacing and direction, as a serial render of the whole volume computes it.
  void WholeIndexFromWorld(vtkVolume* vol, vtkMatrix4x4* out) const;
  std::vector<bool> LowerInFront() const;
  std::vector<bool> EmptyPieces() const;
  std::vector<vtkMTimeType> PipelineStamp(vtkVolume* vol) const;
  void BuildFrameKeys(
    vtkRenderer* ren, vtkVolume* vol, vtkparc::FrameKey& view, vtkparc::FrameKey& picture);
  std::vector<vtkparc::ClipPlane> IndexClippingPlanes(vtkVolume* vol);
  std::string CheckSampling(double step, double minSpacing, double length);
  double WarnedSampleDistance = -1; // the sample distance last warned about
  std::array<int, 6> WarnedFlatExtent{ { 0, -1, 0, -1, 0, -1 } }; // the flat extent warned about
  bool PipelineReady(vtkRenderer* ren, vtkVolume* vol);
  void FinishPipelinedFrame(vtkRenderer* ren, vtkVolume* vol, const std::string& castProblem);
  vtkparc::RankStatistics Statistics() const;
  void SetRankStatistics(const std::vector<vtkparc::RankStatistics>& ranks);
  bool EveryRank(bool ok) const
  {
    return !this->Parallel || vtkparc::AllRanksOk(this->Self->Controller, ok);
  }
};

//------------------------------------------------------------------------------
vtkParallelRayCastMapper::vtkParallelRayCastMapper()
  : Internals(new vtkInternals(this))
{
  vtkparc::EnsureThreadedSMPBackend();
  this->SetController(vtkMultiProcessController::GetGlobalController());
}

//------------------------------------------------------------------------------
vtkParallelRayCastMapper::~vtkParallelRayCastMapper()
{
  // The transport in the internals finishes its messages first, while the controller lives.
  delete this->Internals;
  this->SetController(nullptr);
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
  if (request->Has(vtkStreamingDemandDrivenPipeline::REQUEST_UPDATE_EXTENT()))
  {
    // Watch the producer before its first execution (the renderer's bounds update, before
    // Render()): a watch begun in Render() marks it modified, and the first frame would read
    // the input twice (a whole slab of a large VDB grid, per rank).
    if (vtkAlgorithm* producer = this->GetInputAlgorithm())
    {
      in.Producer.Watch(producer);
    }
  }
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
        const int ranks = this->Controller->GetNumberOfProcesses();
        const auto layout = vtkparc::SlabLayout::FromLevel(
          whole, this->PARCLevel, this->SlabAxis, MinimumSlabs(info, ranks));
        int first, end;
        layout.EvenSlabs(this->Controller->GetLocalProcessId(), ranks, first, end);
        RequestExtentOf(layout, first, end, 1, in.RequestExtent);
        layout.SampleExtent(first, end, 0, in.RequestCubeExtent);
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
    // Exactly the piece: no split by piece number, and no larger cached extent kept. A piece
    // the mapper assembled holds the data: the producer is asked for what it last read, which
    // it still has (an upstream change is seen in Render()).
    vtkInformation* info = inInfo[0]->GetInformationObject(0);
    info->Set(vtkStreamingDemandDrivenPipeline::UPDATE_EXTENT(),
      in.HeldAssembled ? in.ProducerExtent : in.RequestExtent, 6);
    info->Set(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER(), 0);
    info->Set(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES(), 1);
    info->Set(vtkStreamingDemandDrivenPipeline::EXACT_EXTENT(), 1);
    // A sparse source may answer with the cube bricks of the piece (ghost layer included) and
    // the cube ranges of its slab; an assembled piece is dense (moves of sparse pieces read
    // the piece whole: TakeHeldPiece).
    const int* cubes = in.RequestCubeExtent;
    if (!in.HeldAssembled && cubes[0] <= cubes[1] && cubes[2] <= cubes[3] && cubes[4] <= cubes[5])
    {
      vtkparc::RequestSparseInput(
        info, this->PARCLevel, this->SlabAxis, cubes, in.SparseLoadRequest(), in.SparseApron);
    }
    return 1;
  }
  if (request->Has(vtkStreamingDemandDrivenPipeline::REQUEST_UPDATE_EXTENT()) &&
    !(this->Controller && this->Controller->GetNumberOfProcesses() > 1) &&
    inInfo[0]->GetNumberOfInformationObjects() > 0)
  {
    // Serially, a sparse source may answer with its cube bricks instead of dense samples.
    vtkparc::RequestSparseInput(inInfo[0]->GetInformationObject(0), this->PARCLevel, this->SlabAxis,
      nullptr, in.SparseLoadRequest(), in.SparseApron);
  }
  return this->Superclass::ProcessRequest(request, inInfo, outInfo);
}

//------------------------------------------------------------------------------
void vtkParallelRayCastMapper::ReleaseGraphicsResources(vtkWindow* window)
{
  this->Internals->Image.ReleaseGraphicsResources(window);
}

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

vtkDoubleArray* vtkParallelRayCastMapper::GetSlabCosts()
{
  vtkInternals& in = *this->Internals;
  const std::vector<double>& costs =
    this->CostModel != CUBES && !in.ViewCosts.empty() ? in.ViewCosts : in.SlabCounts;
  const vtkIdType n = in.Parallel ? static_cast<vtkIdType>(costs.size()) : 0;
  in.SlabCostArray->SetName("SlabCosts");
  in.SlabCostArray->SetNumberOfTuples(n);
  for (vtkIdType s = 0; s < n; ++s)
  {
    in.SlabCostArray->SetValue(s, costs[s]);
  }
  return in.SlabCostArray;
}

vtkImageData* vtkParallelRayCastMapper::GetLastImage()
{
  return this->Internals->Image.GetImage();
}

//------------------------------------------------------------------------------
// A frame, in the manner of vtkFixedPointVolumeRayCastMapper: named stages, and (serially,
// where no other rank could be left waiting) an abort check between them.
void vtkParallelRayCastMapper::Render(vtkRenderer* ren, vtkVolume* vol)
{
  vtkInternals& in = *this->Internals;
  if (!in.BeginFrame(ren, vol))
  {
    return;
  }
  switch (in.SynchronizeFrame(ren, vol))
  {
    case vtkInternals::Sync::Synchronous:
      break;
    case vtkInternals::Sync::Finished:
    case vtkInternals::Sync::Failed:
      return;
  }
  auto aborted = [&]()
  { return !in.Parallel && ren->GetRenderWindow() && ren->GetRenderWindow()->CheckAbortStatus(); };
  if (!in.PerVolumeInitialization(vol) || aborted())
  {
    return;
  }
  if (!in.PerImageInitialization(ren, vol) || aborted())
  {
    return;
  }
  if (!in.RebalanceForView(ren, vol))
  {
    return;
  }
  if (!in.CastPiece(ren, vol) || aborted())
  {
    return;
  }
  in.RecordCast();
  if (!in.CompositePieces(vol))
  {
    return; // on ranks that do not draw, too
  }
  in.DisplayRenderedImage(ren, vol);
}

//------------------------------------------------------------------------------
// The counters, the ranks, and the image size (ray-cast resolution).
bool vtkParallelRayCastMapper::vtkInternals::BeginFrame(vtkRenderer* ren, vtkVolume* vol)
{
  vtkParallelRayCastMapper* self = this->Self;
  this->FrameStart = Clock::now();
  self->NumberOfRays = self->NumberOfSamples = self->NumberOfVisibleSamples = 0;
  self->NumberOfSamplePositions = 0;
  self->NumberOfEarlyTerminatedRays = 0;
  self->ClassificationTime = self->ScanConversionTime = self->CastingTime = self->DisplayTime = 0;
  self->CompositeTime = self->CompositeWaitTime = 0;
  self->BytesSent = 0;
  self->LastFramePipelined = false;
  self->LastFrameRebalanced = false;
  this->Renderer = ren;
  this->Volume = vol;
  self->RebalanceSlicesRead = self->RebalanceBytesRead = 0;
  this->SlicesRead = 0;
  this->HaveMove = false;
  self->RebalanceTime = self->RebalanceWaitTime = self->PredictedCost = 0;
  if (!ren || !vol)
  {
    vtkErrorWithObjectMacro(self, << "Render needs a renderer and a volume.");
    return false;
  }
  vtkMultiProcessController* controller = self->Controller;
  this->Ranks = controller ? controller->GetNumberOfProcesses() : 1;
  this->Parallel = this->Ranks > 1;
  this->Rank = this->Parallel ? controller->GetLocalProcessId() : 0;
  this->MaxDistance = nullptr;
  const int* size = ren->GetSize();
  if (!this->Parallel && (size[0] < 1 || size[1] < 1))
  {
    return false; // nothing to draw; with several ranks every rank still takes part (a 1 x 1 image)
  }
  if (self->AutoAdjustSampleDistances && !this->Parallel)
  {
    // Serial only: ranks adjusting on their own times would disagree on the image size.
    const double allocated = vol->GetAllocatedRenderTime();
    if (this->LastCastSeconds > 0 && allocated > 0 && allocated < 1e6)
    {
      const double scale = std::sqrt(this->LastCastSeconds / allocated);
      self->ImageSampleDistance =
        std::min(std::max(self->ImageSampleDistance * scale, self->MinimumImageSampleDistance),
          self->MaximumImageSampleDistance);
    }
  }
  this->Width =
    std::max(1, static_cast<int>(std::ceil(std::max(size[0], 1) / self->ImageSampleDistance)));
  this->Height =
    std::max(1, static_cast<int>(std::ceil(std::max(size[1], 1) / self->ImageSampleDistance)));
  this->Scene = vtkparc::Scene();
  return true;
}

//------------------------------------------------------------------------------
// (MPI) Agree on the frame before anything else. A rank whose scene has not changed since the
// last synchronized frame casts at once, while the frame before may still be travelling
// through the pipeline; if every rank was ready, the frame ends here.
vtkParallelRayCastMapper::vtkInternals::Sync
vtkParallelRayCastMapper::vtkInternals::SynchronizeFrame(vtkRenderer* ren, vtkVolume* vol)
{
  vtkParallelRayCastMapper* self = this->Self;
  if (!this->Parallel)
  {
    this->Protocol.Invalidate();
    return Sync::Synchronous;
  }
  vtkparc::FrameKey key, picture;
  this->BuildFrameKeys(ren, vol, key, picture);
  const char* viewProblem =
    "The ranks disagree on the camera, image size, volume matrix or mapper settings (sample "
    "distance, skipping, termination, clipping planes, cropping, integrator; every rank must "
    "render the same view); nothing drawn.";
  const char* pictureProblem =
    "The ranks disagree on the transfer function or the volume property (colour, scalar and "
    "gradient opacity nodes and ranges, shading, interpolation, unit distance; every rank must "
    "render the same picture); nothing drawn.";
  if (!this->TransportFor(self->Controller).IsNonBlocking())
  {
    // Not MPI: no key to post, so compare the keys in a collective (never pipelined).
    this->Protocol.Invalidate();
    const std::uint64_t hashes[2] = { key.Hash, picture.Hash };
    int mine[8], lo[8];
    for (int h = 0; h < 2; ++h)
    {
      const int low = static_cast<int>(hashes[h] & 0xffffffffu);
      const int high = static_cast<int>(hashes[h] >> 32);
      const int part[4] = { low, high, -1 - low, -1 - high }; // min of both: min and max
      std::copy(part, part + 4, mine + 4 * h);
    }
    self->Controller->AllReduce(mine, lo, 8, vtkCommunicator::MIN_OP);
    for (int h = 1; h >= 0; --h)
    {
      if (lo[4 * h] != -1 - lo[4 * h + 2] || lo[4 * h + 1] != -1 - lo[4 * h + 3])
      {
        vtkErrorWithObjectMacro(self, << (h == 1 ? pictureProblem : viewProblem));
        return Sync::Failed;
      }
    }
    return Sync::Synchronous;
  }
  vtkparc::ControllerTransport& transport = this->TransportFor(self->Controller);
  const bool ready = self->CompositeMethod == PIPELINE && this->PipelineReady(ren, vol);
  this->Protocol.Post(transport, key, ready, &picture);
  const std::string castProblem = ready ? this->CastImage(ren, vol) : std::string();
  const vtkparc::FrameProtocol::Agreement agreement = this->Protocol.Wait(transport);
  if (!agreement.Agree)
  {
    this->Protocol.Invalidate();
    vtkErrorWithObjectMacro(self, << (agreement.PictureAgree ? viewProblem : pictureProblem));
    return Sync::Failed;
  }
  if (agreement.AllReady)
  {
    this->LastCastSeconds = Milliseconds(this->FrameStart) / 1000.0;
    this->FinishPipelinedFrame(ren, vol, castProblem);
    return Sync::Finished;
  }
  // A frame that is not pipelined is the pipeline's next synchronized frame if it succeeds.
  this->Protocol.Invalidate();
  this->Scene = vtkparc::Scene();
  return Sync::Synchronous;
}

//------------------------------------------------------------------------------
// What every rank must agree on: the view and the mapper's settings (`view`), and the
// property with its transfer functions (`picture`). Local and cheap (a hash of the nodes),
// so the pipelined path still opens no collective.
void vtkParallelRayCastMapper::vtkInternals::BuildFrameKeys(
  vtkRenderer* ren, vtkVolume* vol, vtkparc::FrameKey& key, vtkparc::FrameKey& picture)
{
  vtkParallelRayCastMapper* self = this->Self;
  key.Add(this->Width);
  key.Add(this->Height);
  key.Add(self->CompositeMethod);
  key.Add(self->PartitionMethod);
  key.Add(self->CostModel);
  const double rebalance[2] = { self->RebalanceThreshold, self->RebalanceHorizon };
  key.Add(rebalance, 2);
  key.Add(self->SlabAxis);
  key.Add(self->PARCLevel);
  key.Add(self->DisplayOnAllRanks);
  vtkMatrix4x4* projection = ren->GetActiveCamera()->GetCompositeProjectionTransformMatrix(
    ren->GetTiledAspectRatio(), -1, 1);
  key.Add(projection->GetData(), 16);
  key.Add(vol->GetMatrix()->GetData(), 16);
  const double sampling[4] = { self->SampleDistance, self->EarlyTerminationOpacity,
    self->ReferenceStep, self->ImageSampleDistance };
  key.Add(sampling, 4);
  const int flags[8] = { self->LockSampleDistanceToInputSpacing ? 1 : 0,
    self->SkipEmptySpace ? 1 : 0, self->EarlyRayTermination ? 1 : 0,
    self->UseReferenceIntegrator ? 1 : 0, self->BlendMode, static_cast<int>(self->Cropping),
    self->CroppingRegionFlags, self->PreIntegration ? 1 : 0 };
  key.Add(flags, 8);
  if (self->Cropping)
  {
    key.Add(self->CroppingRegionPlanes, 6);
  }
  const int planes = self->ClippingPlanes ? self->ClippingPlanes->GetNumberOfItems() : 0;
  key.Add(planes);
  for (int i = 0; i < planes; ++i)
  {
    vtkPlane* plane = self->ClippingPlanes->GetItem(i);
    key.Add(plane->GetNormal(), 3);
    key.Add(plane->GetOrigin(), 3);
  }
  picture.AddVolumeProperty(vol->GetProperty());
}

//------------------------------------------------------------------------------
// The clipping planes (world) and the cropping subvolume (data coordinates) as half-spaces
// in the input's index space.
std::vector<vtkparc::ClipPlane> vtkParallelRayCastMapper::vtkInternals::IndexClippingPlanes(
  vtkVolume* vol)
{
  vtkParallelRayCastMapper* self = this->Self;
  std::vector<vtkparc::ClipPlane> planes;
  const int count = self->ClippingPlanes ? self->ClippingPlanes->GetNumberOfItems() : 0;
  for (int i = 0; i < count; ++i)
  {
    vtkPlane* plane = self->ClippingPlanes->GetItem(i);
    const double* n = plane->GetNormal();
    const double* o = plane->GetOrigin();
    const vtkparc::ClipPlane world{ { n[0], n[1], n[2],
      -(n[0] * o[0] + n[1] * o[1] + n[2] * o[2]) } };
    planes.push_back(PlaneIn(world, this->WorldFromIndex));
  }
  if (self->Cropping)
  {
    // Data coordinates = the volume's matrix undone: data <- index = V^-1 world <- index.
    vtkNew<vtkMatrix4x4> dataFromWorld, dataFromIndex;
    vtkMatrix4x4::Invert(vol->GetMatrix(), dataFromWorld);
    vtkMatrix4x4::Multiply4x4(dataFromWorld, this->WorldFromIndex, dataFromIndex);
    const double* b = self->CroppingRegionPlanes;
    for (int a = 0; a < 3; ++a)
    {
      vtkparc::ClipPlane lower{ { 0, 0, 0, -b[2 * a] } }, upper{ { 0, 0, 0, b[2 * a + 1] } };
      lower[a] = 1;
      upper[a] = -1;
      planes.push_back(PlaneIn(lower, dataFromIndex));
      planes.push_back(PlaneIn(upper, dataFromIndex));
    }
  }
  return planes;
}

//------------------------------------------------------------------------------
// The property, the input (in parallel: this rank's balanced piece of the whole extent every
// rank agrees on), the voxel-derived state and the classification.
bool vtkParallelRayCastMapper::vtkInternals::PerVolumeInitialization(vtkVolume* vol)
{
  vtkParallelRayCastMapper* self = this->Self;
  std::string problem = this->GatherProperty(vol);
  if (this->Parallel)
  {
    const bool haveExtent = this->ReadWholeExtent(problem);
    if (!this->EveryRank(haveExtent && problem.empty()))
    {
      vtkErrorWithObjectMacro(
        self, << (problem.empty() ? "Another rank cannot render (see its error); nothing drawn."
                                  : problem));
      return false;
    }
  }
  else if (!problem.empty())
  {
    vtkErrorWithObjectMacro(self, << problem);
    return false;
  }

  const bool needGradient = this->Scene.Property->GetShade() || this->Scene.GradientOpacity;
  if (this->Parallel)
  {
    const bool ok = this->UpdatePiece(this->GhostSamples(vol), problem);
    if (!this->EveryRank(ok))
    {
      vtkErrorWithObjectMacro(
        self, << (ok ? "Another rank cannot render (see its error); nothing drawn." : problem));
      return false;
    }
  }
  else
  {
    if (vtkAlgorithm* producer = self->GetInputAlgorithm())
    {
      this->Producer.Watch(producer);
      vtkparc::UpdateSparseInput(producer, self->GetInputConnection(0, 0)->GetIndex(),
        self->PARCLevel, self->SlabAxis, nullptr, nullptr, this->SparseLoadRequest(),
        this->SparseApron);
      problem = this->Producer.Problem();
    }
    if (problem.empty())
    {
      problem = this->GatherInput();
    }
    if (!problem.empty())
    {
      vtkErrorWithObjectMacro(self, << problem);
      return false;
    }
    this->Scene.Input->GetExtent(this->PieceExtent);
    std::copy(this->PieceExtent, this->PieceExtent + 6, this->LocalBounds);
    this->LastPiece = true;
  }

  // A volume one sample thick along an axis has no thickness: no ray spends any distance in it.
  std::array<int, 6> whole;
  std::copy(this->Parallel ? this->Layout.WholeExtent.data() : this->PieceExtent,
    (this->Parallel ? this->Layout.WholeExtent.data() : this->PieceExtent) + 6, whole.begin());
  std::string flatAxes;
  for (int a = 0; a < 3; ++a)
  {
    if (whole[2 * a] == whole[2 * a + 1])
    {
      flatAxes += std::string(flatAxes.empty() ? "" : ", ") + "xyz"[a];
    }
  }
  if (flatAxes.empty())
  {
    this->WarnedFlatExtent = { { 0, -1, 0, -1, 0, -1 } };
  }
  else if (whole != this->WarnedFlatExtent)
  {
    this->WarnedFlatExtent = whole;
    vtkWarningWithObjectMacro(self, << "The volume is one sample thick along " << flatAxes
                                    << " (extent " << whole[0] << " " << whole[1] << " " << whole[2]
                                    << " " << whole[3] << " " << whole[4] << " " << whole[5]
                                    << "): a slab of zero thickness, which no ray "
                                    << "crosses over any distance, so it draws nothing. Give "
                                    << "the volume at least two samples along every axis.");
  }

  const auto stageStart = Clock::now();
  if (!this->UpdateClassification(vol, needGradient))
  {
    return false;
  }
  self->ClassificationTime = Milliseconds(stageStart);
  return true;
}

//------------------------------------------------------------------------------
// The rays of this view, and where opaque geometry already drawn ends them (rank 0's window
// holds it; every rank ends its rays at the same depths).
bool vtkParallelRayCastMapper::vtkInternals::PerImageInitialization(
  vtkRenderer* ren, vtkVolume* vol)
{
  vtkParallelRayCastMapper* self = this->Self;
  const std::string problem = this->PrepareView(ren, vol);
  if (!this->EveryRank(problem.empty()))
  {
    vtkErrorWithObjectMacro(
      self, << (problem.empty() ? "Another rank cannot render; nothing drawn." : problem));
    return false;
  }
  this->MaxDistance =
    this->Rank == 0 ? this->Image.CaptureOpaqueDepth(ren, this->Geometry) : nullptr;
  if (this->Parallel)
  {
    vtkMultiProcessController* controller = self->Controller;
    int have = this->MaxDistance ? 1 : 0;
    controller->Broadcast(&have, 1, 0);
    if (have)
    {
      std::vector<float>& depths = this->Image.GetOpaqueDepth();
      depths.resize(static_cast<std::size_t>(this->Width) * this->Height);
      controller->Broadcast(depths.data(), static_cast<vtkIdType>(depths.size()), 0);
      this->MaxDistance = depths.data();
    }
  }
  return true;
}

//------------------------------------------------------------------------------
// Cast this rank's piece (serially: the volume); every rank learns whether all succeeded.
bool vtkParallelRayCastMapper::vtkInternals::CastPiece(vtkRenderer* ren, vtkVolume* vol)
{
  const std::string problem = this->CastImage(ren, vol);
  if (!this->EveryRank(problem.empty()) || !problem.empty())
  {
    vtkErrorWithObjectMacro(
      this->Self, << (problem.empty() ? "Another rank failed to cast; nothing drawn." : problem));
    return false;
  }
  this->LastCastSeconds = Milliseconds(this->FrameStart) / 1000.0;
  return true;
}

//------------------------------------------------------------------------------
// PARC bounds and casting into the image: an empty string, or what went wrong.
std::string vtkParallelRayCastMapper::vtkInternals::CastImage(vtkRenderer* ren, vtkVolume* vol)
{
  vtkParallelRayCastMapper* self = this->Self;
  const vtkparc::RayGeometry& g = this->Geometry;
  const vtkparc::Scene& scene = this->Scene;
  auto stageStart = Clock::now();
  const vtkparc::ShadingParameters shading =
    vtkparc::MakeShading(ren, scene, this->WorldFromIndex, g);
  vtkparc::CastOptions options;
  options.SampleDistance = self->SampleDistanceInUse;
  options.SkipEmptySpace = self->SkipEmptySpace;
  options.EarlyTermination = self->EarlyRayTermination;
  options.EarlyTerminationOpacity = self->EarlyTerminationOpacity;
  options.ClippingPlanes = this->IndexClippingPlanes(vol);
  options.PreIntegration =
    self->PreIntegration && !self->UseReferenceIntegrator ? &this->PreIntegrationTable : nullptr;
  for (int a = 0; a < 6; ++a)
  {
    options.Bounds[a] = this->LocalBounds[a] - scene.Input->GetExtent()[2 * (a / 2)];
  }
  if (this->Parallel)
  {
    // The sampling box keeps the ghost layers, so samples next to a plane see their
    // neighbours; the sample window says which samples along each ray are this rank's.
    const int a = self->SlabAxis;
    const int* ext = scene.Input->GetExtent();
    options.Bounds[2 * a] = 0;
    options.Bounds[2 * a + 1] = ext[2 * a + 1] - ext[2 * a];
    this->ComputeSampleWindow(vol);
    options.SampleWindow = this->SampleWindow.data();
  }
  const bool emptyPiece =
    this->PieceExtent[2 * self->SlabAxis] > this->PieceExtent[2 * self->SlabAxis + 1];
  const bool skip = self->SkipEmptySpace && !self->UseReferenceIntegrator;
  if (skip && !emptyPiece)
  {
    vtkparc::ScanConvert(this->Occupancy, g, this->Bounds);
  }
  self->ScanConversionTime = Milliseconds(stageStart);
  if (self->ReportProgress)
  {
    double progress = 0.1;
    self->InvokeEvent(vtkCommand::VolumeMapperRenderProgressEvent, &progress);
  }
  stageStart = Clock::now();
  vtkparc::CastStatistics stats;
  std::string problem;
  vtkparc::RayCastImage& image = this->Image;
  image.Width = g.Width;
  image.Height = g.Height;
  if (emptyPiece)
  {
    image.Clear(g.Width, g.Height);
  }
  else
  {
    try
    {
      vtkparc::CastScene(scene, this->Tables, shading, this->Occupancy,
        skip ? &this->Bounds : nullptr, g, options, this->MaxDistance,
        this->Gradient.empty() ? nullptr : this->Gradient.data() + this->GradientOffset,
        this->GradientPacked, this->HaveGradient ? this->GradientUnit : 0.0,
        self->UseReferenceIntegrator, self->ReferenceStep, image.RGBA, image.Depth, stats);
    }
    catch (const std::exception& e)
    {
      problem = std::string("Ray casting failed: ") + e.what();
      image.Clear(g.Width, g.Height);
    }
  }
  self->CastingTime = Milliseconds(stageStart);
  self->NumberOfRays = stats.Rays;
  self->NumberOfSamples = stats.Samples;
  self->NumberOfVisibleSamples = stats.VisibleSamples;
  self->NumberOfSamplePositions = stats.SamplePositions;
  self->NumberOfEarlyTerminatedRays = stats.EarlyTerminated;
  image.Modified();
  if (self->ReportProgress)
  {
    double progress = 0.9;
    self->InvokeEvent(vtkCommand::VolumeMapperRenderProgressEvent, &progress);
  }
  return problem;
}

//------------------------------------------------------------------------------
// (Parallel, CostModel VIEW or MEASURED) The costs of this view, summed over the ranks; move
// the slabs when PlanRebalance finds it worth it, reading the new piece and preparing it and
// the view again. Collective: every rank decides from the same sums and agreed rates.
bool vtkParallelRayCastMapper::vtkInternals::RebalanceForView(vtkRenderer* ren, vtkVolume* vol)
{
  vtkParallelRayCastMapper* self = this->Self;
  if (!this->Parallel)
  {
    return true;
  }
  const int first = this->Cuts[this->Rank], end = this->Cuts[this->Rank + 1];
  if (self->CostModel == CUBES)
  {
    for (int s = first; s < end && s < static_cast<int>(this->SlabCounts.size()); ++s)
    {
      self->PredictedCost += this->SlabCounts[s];
    }
    return true;
  }
  if (self->CostModel == TERMINATION || self->CostModel == MEASURED_TERMINATION)
  {
    return this->RebalanceTerminated(ren, vol);
  }
  const auto start = Clock::now();
  vtkMultiProcessController* controller = self->Controller;
  std::string problem;
  std::vector<double> estimate;
  try
  {
    estimate = this->EstimateOwnSlabs(vol);
  }
  catch (const std::exception& e)
  {
    problem = std::string("Cannot estimate the view's cost: ") + e.what();
  }
  std::vector<double> costs = estimate;
  if (self->CostModel == MEASURED && this->LastCastSamples >= 0 &&
    this->EstimateCuts == this->Cuts && this->ViewEstimate.size() == estimate.size())
  {
    // The last frame's work as the kernel counted it (early termination included), carried to
    // this view by the estimate: this rank's slabs scaled by measured over estimated.
    double lastSum = 0, nowSum = 0;
    for (int s = first; s < end; ++s)
    {
      lastSum += this->ViewEstimate[s];
      nowSum += estimate[s];
    }
    costs = vtkparc::ScaleToMeasured(estimate, first, end,
      lastSum > 0 ? this->LastCastSamples * (nowSum / lastSum) : this->LastCastSamples);
  }
  // One reduction a frame. Each rank's costs and estimates are zero outside its own slabs, so
  // their largest over the ranks is their sum, exactly (the costs: what vtkSlabBalancer
  // partitions; the estimates: what a rank that takes over a slab estimates for it); with them
  // the rates each rank measured, the largest everywhere (every rank weighs alike), and whether
  // a rank failed or holds costs no partition takes (negative, NaN, infinite).
  const std::size_t n = static_cast<std::size_t>(this->Layout.GetNumberOfSlabs());
  std::vector<double> mine(2 * n + 3, 0.0), all(2 * n + 3, 0.0);
  bool valid = problem.empty() && estimate.size() == n && costs.size() == n;
  for (std::size_t s = 0; s < n && valid; ++s)
  {
    valid =
      std::isfinite(costs[s]) && costs[s] >= 0 && std::isfinite(estimate[s]) && estimate[s] >= 0;
    mine[s] = costs[s];
    mine[n + s] = estimate[s];
  }
  if (!valid)
  {
    std::fill(mine.begin(), mine.end(), 0.0);
  }
  mine[2 * n] = this->MsPerSample;
  mine[2 * n + 1] = this->MsPerSlab;
  mine[2 * n + 2] = valid ? 0.0 : 1.0;
  const auto waitStart = Clock::now();
  controller->AllReduce(
    mine.data(), all.data(), static_cast<vtkIdType>(mine.size()), vtkCommunicator::MAX_OP);
  self->RebalanceWaitTime += Milliseconds(waitStart);
  if (all[2 * n + 2] != 0)
  {
    vtkErrorWithObjectMacro(self, << ViewCostFailure(problem, valid));
    return false;
  }
  costs.assign(all.begin(), all.begin() + n);
  estimate.resize(n);
  const auto method = static_cast<vtkparc::PartitionMethod>(self->PartitionMethod);
  vtkparc::RebalancePlan plan;
  try
  {
    // Every rank holds the same sums and rates, so every rank decides (or throws) alike.
    plan = vtkparc::PlanRebalance(costs, this->Cuts, method, self->RebalanceThreshold, all[2 * n],
      all[2 * n + 1], self->RebalanceHorizon);
  }
  catch (const std::exception& e)
  {
    vtkErrorWithObjectMacro(self, << "Cannot re-balance: " << e.what());
    return false;
  }
  this->ViewCosts = costs;
  if (plan.Rebalance)
  {
    if (!this->ApplyRebalance(ren, vol, plan))
    {
      return false;
    }
    // This view's estimate of the slabs it owns now, as their owners made it.
    std::fill(estimate.begin(), estimate.end(), 0.0);
    for (int s = this->Cuts[this->Rank]; s < this->Cuts[this->Rank + 1]; ++s)
    {
      estimate[s] = all[n + s];
    }
  }
  this->ViewEstimate = estimate;
  this->EstimateCuts = this->Cuts;
  for (int s = this->Cuts[this->Rank]; s < this->Cuts[this->Rank + 1]; ++s)
  {
    self->PredictedCost += costs[s];
  }
  self->RebalanceTime = Milliseconds(start);
  return true;
}

//------------------------------------------------------------------------------
// (A re-balance the plan asks for) The plan's partition: this rank's new piece read and
// prepared (MovePiece), the move's rate and what it read. Collective.
bool vtkParallelRayCastMapper::vtkInternals::ApplyRebalance(
  vtkRenderer* ren, vtkVolume* vol, const vtkparc::RebalancePlan& plan)
{
  vtkParallelRayCastMapper* self = this->Self;
  this->Cuts = plan.Cuts;
  this->SlicesRead = 0;
  const auto moveStart = Clock::now();
  // The new piece, its classification, and the view in its index space.
  if (!this->MovePiece(ren, vol))
  {
    return false;
  }
  // The move ends in an agreement, so every rank's time is the slowest one's: per slab of
  // the piece that took over the most (what PlanRebalance multiplies the rate by).
  if (plan.MostNewSlabs > 0)
  {
    this->MsPerSlab = Milliseconds(moveStart) / plan.MostNewSlabs;
  }
  const int a = this->Layout.Axis;
  const int* whole = this->Layout.WholeExtent.data();
  const double slice = (whole[2 * ((a + 1) % 3) + 1] - whole[2 * ((a + 1) % 3)] + 1.0) *
    (whole[2 * ((a + 2) % 3) + 1] - whole[2 * ((a + 2) % 3)] + 1.0);
  // The slices this rank read from the producer for its new piece (it keeps the others).
  const vtkIdType slices = this->SlicesRead;
  self->RebalanceSlicesRead = slices;
  self->RebalanceBytesRead = static_cast<vtkIdType>(
    slices * slice * (this->Scene.Scalars ? this->Scene.Scalars->GetDataTypeSize() : 0));
  self->LastFrameRebalanced = true;
  return true;
}

//------------------------------------------------------------------------------
void vtkParallelRayCastMapper::vtkInternals::EstimateImages(const vtkparc::Occupancy& cubes,
  const std::vector<float>& density, const vtkparc::ViewCostOptions& options,
  vtkparc::SlabImages& images) const
{
  const vtkParallelRayCastMapper* self = this->Self;
  images.Data.clear(); // nothing of the last frame's, should the estimate throw
  images.Direction.clear();
  vtkparc::EstimateSlabImages(cubes, density, this->Geometry, options, self->TerminationImageSize,
    self->EarlyRayTermination && !self->UseReferenceIntegrator, self->EarlyTerminationOpacity,
    images);
}

//------------------------------------------------------------------------------
const vtkparc::Occupancy& vtkParallelRayCastMapper::vtkInternals::DensityCubes(
  vtkparc::Occupancy& all) const
{
  const vtkParallelRayCastMapper* self = this->Self;
  if (self->SkipEmptySpace && !self->UseReferenceIntegrator)
  {
    return this->Occupancy;
  }
  all = this->Occupancy;
  std::fill(all.NonEmpty.begin(), all.NonEmpty.end(), 1);
  return all;
}

//------------------------------------------------------------------------------
vtkparc::Occupancy vtkParallelRayCastMapper::vtkInternals::OccupancyFromFlags(
  const vtkparc::CubeLattice& lattice, const std::vector<std::uint8_t>& flags) const
{
  vtkparc::Occupancy occupancy;
  occupancy.Lattice = lattice;
  const int* ext = this->Scene.Input->GetExtent();
  for (int a = 0; a < 3; ++a)
  {
    occupancy.Origin[a] = this->Layout.WholeExtent[2 * a] - ext[2 * a];
  }
  occupancy.NonEmpty = flags;
  return occupancy;
}

//------------------------------------------------------------------------------
std::size_t vtkParallelRayCastMapper::vtkInternals::CoarsePixels() const
{
  // EstimateSlabImages' size: at most the image's.
  const int size = this->Self->TerminationImageSize;
  return static_cast<std::size_t>(std::max(1, std::min(size, this->Geometry.Width))) *
    static_cast<std::size_t>(std::max(1, std::min(size, this->Geometry.Height)));
}

//------------------------------------------------------------------------------
// (TERMINATION) One exchange: the slab images of every rank's own slabs [first, end) of the
// current cuts (each rank's `images` hold only those), with its rates, whether it is `valid`
// and its rays' directions; on return every rank's `images` hold every slab of the coarse
// pixels it walks (every Ranks-th from its rank, SharedTerminatedCosts' share; the others'
// values are stale) and their directions as every rank takes them, and `agreed` the largest
// rates and failure flag. `scale`: what this rank scaled its slabs' samples by
// (MEASURED_TERMINATION), every rank's in `scales` where given. Collective.
//
// A pixel's walk needs only its own values, so a rank is sent only the pixels it walks: an
// all-to-all, as one scatter from each rank in turn (vtkMultiProcessController has no
// all-to-all). Every rank receives a Ranks-th of what a gather of every image to every rank
// would move, and copies a Ranks-th of it into place.
void vtkParallelRayCastMapper::vtkInternals::ExchangeSlabImages(vtkparc::SlabImages& images,
  int first, int end, bool valid, std::size_t pixels, double agreed[3], double scale,
  std::vector<double>* scales)
{
  vtkParallelRayCastMapper* self = this->Self;
  vtkMultiProcessController* controller = self->Controller;
  const int ranks = this->Ranks;
  // From a rank owning `count` slabs to rank t: its rates, whether it failed and its scale,
  // then the slab values of t's pixel share (vtkparc::PackPixelShare).
  constexpr std::size_t head = 4;
  auto lengthTo = [pixels, ranks](int t, int count)
  { return head + vtkparc::PixelShareLength(pixels, count, t, ranks); };
  // A sender's messages, one after the other in rank order: their lengths and offsets.
  std::vector<vtkIdType> lengths(ranks), offsets(ranks);
  auto layoutFor = [&](int count)
  {
    for (int t = 0; t < ranks; ++t)
    {
      lengths[t] = static_cast<vtkIdType>(lengthTo(t, count));
      offsets[t] = t == 0 ? 0 : offsets[t - 1] + lengths[t - 1];
    }
    return static_cast<std::size_t>(offsets[ranks - 1] + lengths[ranks - 1]);
  };
  std::vector<float>& send = this->ExchangeSend;
  send.assign(layoutFor(end - first), 0.0f);
  for (int t = 0; t < ranks; ++t)
  {
    float* out = send.data() + offsets[t];
    out[0] = static_cast<float>(this->MsPerSample);
    out[1] = static_cast<float>(this->MsPerSlab);
    out[2] = valid ? 0.0f : 1.0f;
    out[3] = static_cast<float>(scale);
    if (valid)
    {
      vtkparc::PackPixelShare(images, first, end, t, ranks, out + head);
    }
  }
  // Round r: rank r scatters; every rank receives its part into its own run of `received`.
  std::vector<float>& received = this->ExchangeReceived;
  std::vector<std::size_t> from(ranks + 1, 0);
  for (int r = 0; r < ranks; ++r)
  {
    from[r + 1] = from[r] + lengthTo(this->Rank, this->Cuts[r + 1] - this->Cuts[r]);
  }
  received.resize(from[ranks]);
  const auto waitStart = Clock::now();
  for (int r = 0; r < ranks; ++r)
  {
    layoutFor(this->Cuts[r + 1] - this->Cuts[r]); // the root's (only the root reads them)
    controller->ScatterV(send.data(), received.data() + from[r], lengths.data(), offsets.data(),
      static_cast<vtkIdType>(from[r + 1] - from[r]), r);
  }
  self->RebalanceWaitTime += Milliseconds(waitStart);
  agreed[0] = agreed[1] = agreed[2] = 0;
  if (scales)
  {
    scales->assign(ranks, 1.0);
  }
  for (int r = 0; r < ranks; ++r)
  {
    const float* in = received.data() + from[r];
    for (int i = 0; i < 3; ++i)
    {
      agreed[i] = std::max(agreed[i], static_cast<double>(in[i]));
    }
    if (scales)
    {
      (*scales)[r] = in[3];
    }
  }
  if (agreed[2] != 0)
  {
    return;
  }
  for (std::size_t q = this->Rank; q < pixels; q += ranks)
  {
    images.Direction[q] = -1;
  }
  for (int r = 0; r < ranks; ++r)
  {
    vtkparc::UnpackPixelShare(received.data() + from[r] + head, this->Cuts[r], this->Cuts[r + 1],
      this->Rank, ranks, images);
  }
}

//------------------------------------------------------------------------------
// A pixel's walk needs only its own slab values, so the ranks split the walk: every Ranks-th
// pixel from this rank's (interleaved, so that the image's busy middle is shared too; the
// pixels ExchangeSlabImages gave it), then one gather of the per-slab sums, added up in rank
// order on every rank, so that every rank holds the same bits and plans alike. The shares'
// sizes are the same on every rank (the exchanged images' sizes are), so a call throws on
// every rank or on none.
vtkparc::TerminatedCostFunction vtkParallelRayCastMapper::vtkInternals::SharedTerminatedCosts(
  const vtkparc::SlabImages& images)
{
  return [this, &images](const std::vector<int>& cuts)
  {
    vtkParallelRayCastMapper* self = this->Self;
    std::vector<double> own = vtkparc::TerminatedSlabCosts(images, cuts, this->Rank, this->Ranks);
    if (this->Ranks < 2)
    {
      return own;
    }
    const std::size_t n = own.size();
    std::vector<double> shares(n * this->Ranks);
    const auto waitStart = Clock::now();
    self->Controller->AllGather(own.data(), shares.data(), static_cast<vtkIdType>(n));
    self->RebalanceWaitTime += Milliseconds(waitStart);
    std::fill(own.begin(), own.end(), 0.0);
    for (int r = 0; r < this->Ranks; ++r)
    {
      for (std::size_t s = 0; s < n; ++s)
      {
        own[s] += shares[r * n + s];
      }
    }
    return own;
  };
}

//------------------------------------------------------------------------------
// (Parallel, CostModel TERMINATION or MEASURED_TERMINATION) RebalanceForView with early
// termination: the rates, whether a rank failed, the rays' directions and the slab images of its
// own slabs exchanged between the ranks (each gets the pixels it walks); then on every rank the
// same plan from the same numbers, and the terminated slab costs of the partition in use.
// Collective.
bool vtkParallelRayCastMapper::vtkInternals::RebalanceTerminated(vtkRenderer* ren, vtkVolume* vol)
{
  vtkParallelRayCastMapper* self = this->Self;
  const auto start = Clock::now();
  vtkMultiProcessController* controller = self->Controller;
  const int slabs = this->Layout.GetNumberOfSlabs();
  const int first = this->Cuts[this->Rank], end = this->Cuts[this->Rank + 1];
  std::string problem;
  vtkparc::SlabImages& images = this->SlabImageBuffer;
  vtkparc::ViewCostOptions options;
  options.SampleDistance = self->SampleDistanceInUse;
  options.Axis = this->Layout.Axis;
  options.NumberOfSlabs = slabs;
  try
  {
    vtkparc::Occupancy none; // a piece with no slabs: zero images of the same size
    const vtkparc::Occupancy* cubes = &none;
    vtkparc::Occupancy all;
    if (first < end && this->Occupancy.Lattice.CubeDims[this->Layout.Axis] == end - first)
    {
      options.FirstSlab = first;
      options.ClippingPlanes = this->IndexClippingPlanes(vol);
      cubes = &this->DensityCubes(all);
      if (this->CubeDensity.size() != cubes->NonEmpty.size())
      {
        this->CubeDensity =
          vtkparc::ComputeSceneCubeOpticalDensity(this->Scene, this->Tables, *cubes);
      }
    }
    this->EstimateImages(*cubes, this->CubeDensity, options, images);
  }
  catch (const std::exception& e)
  {
    problem = std::string("Cannot estimate the view's cost: ") + e.what();
  }
  const std::size_t pixels = this->CoarsePixels();
  const std::size_t values = vtkparc::SlabImages::Values;
  bool valid = problem.empty() && images.Direction.size() == pixels &&
    images.Data.size() == pixels * slabs * values;
  for (std::size_t q = 0; q < pixels && valid; ++q)
  {
    // Only this rank's slabs hold anything.
    const float* v = images.Data.data() + (q * slabs + std::max(first, 0)) * values;
    for (std::size_t i = 0; i < std::max(0, end - first) * values; ++i)
    {
      valid = valid && std::isfinite(v[i]) && v[i] >= 0;
    }
  }
  // MEASURED_TERMINATION: this rank's slabs scaled by what its cast took in the last frame over
  // what the estimate gave its piece then, where the partition is still the one it cast (the
  // piece's own estimate needs only its own slabs: every piece's rays start at its front).
  double scale = 1;
  if (valid && self->CostModel == MEASURED_TERMINATION && first < end &&
    this->LastCastSamples >= 0 && this->TerminatedCuts == this->Cuts && this->LastOwnEstimate > 0)
  {
    scale = this->LastCastSamples / this->LastOwnEstimate;
    const std::size_t pixels = static_cast<std::size_t>(images.Width) * images.Height;
    for (std::size_t q = 0; q < pixels; ++q)
    {
      for (int s = first; s < end; ++s)
      {
        // The samples and the samples at each depth level; the optical depth and the
        // coverage stay.
        float* v = images.Data.data() + (q * slabs + s) * vtkparc::SlabImages::Values;
        v[0] = static_cast<float>(v[0] * scale);
        for (int k = 2; k < 2 + vtkparc::SlabImages::Knots; ++k)
        {
          v[k] = static_cast<float>(v[k] * scale);
        }
      }
    }
  }
  double agreed[3] = { 0, 0, 0 };
  std::vector<double> scales;
  this->ExchangeSlabImages(images, first, end, valid, pixels, agreed, scale, &scales);
  const std::vector<int> gatheredCuts = this->Cuts;
  if (agreed[2] != 0)
  {
    vtkErrorWithObjectMacro(self, << ViewCostFailure(problem, valid));
    return false;
  }
  vtkparc::RebalancePlan plan;
  try
  {
    plan = vtkparc::PlanTerminatedRebalance(this->SharedTerminatedCosts(images), this->Cuts,
      static_cast<vtkparc::PartitionMethod>(self->PartitionMethod), self->RebalanceThreshold,
      agreed[0], agreed[1], self->RebalanceHorizon);
  }
  catch (const std::exception& e)
  {
    vtkErrorWithObjectMacro(self, << "Cannot re-balance: " << e.what());
    return false;
  }
  if (plan.Rebalance && !this->ApplyRebalance(ren, vol, plan))
  {
    return false;
  }
  this->ViewEstimate.clear(); // MEASURED's, should the model change
  // The costs of the partition in use (the piece fronts are its own), which the plan walked.
  this->ViewCosts = std::move(plan.SlabCosts);
  for (int s = this->Cuts[this->Rank]; s < this->Cuts[this->Rank + 1]; ++s)
  {
    self->PredictedCost += this->ViewCosts[s];
  }
  // (MEASURED_TERMINATION) What the estimate gives the piece this rank casts now, moved or not:
  // its slabs' costs each over the scale its owner at the gather applied (a slab's terminated
  // samples are linear in it: its samples and levels scale, its optical depth does not).
  this->TerminatedCuts = this->Cuts;
  this->LastOwnEstimate = 0;
  for (int s = this->Cuts[this->Rank]; s < this->Cuts[this->Rank + 1]; ++s)
  {
    const int owner = static_cast<int>(
      std::upper_bound(gatheredCuts.begin(), gatheredCuts.end(), s) - gatheredCuts.begin() - 1);
    const double f = owner >= 0 && owner < this->Ranks ? scales[owner] : 0.0;
    if (f > 0)
    {
      this->LastOwnEstimate += this->ViewCosts[s] / f;
    }
    else if (this->ViewCosts[s] > 0)
    {
      this->LastOwnEstimate = -1; // scaled by nothing: not known, the next frame not corrected
      break;
    }
  }
  self->RebalanceTime = Milliseconds(start);
  return true;
}

//------------------------------------------------------------------------------
// (A re-balance) This rank's new piece, kept from what it holds where it can, its voxels and
// classification, and the view in its index space: local work (the range, the step and the
// gradient range are those every rank agreed on earlier in this frame, over pieces that still
// cover the volume, whose data cannot change within a frame; the opaque depths stay), then one
// agreement. Collective.
bool vtkParallelRayCastMapper::vtkInternals::MovePiece(vtkRenderer* ren, vtkVolume* vol)
{
  vtkParallelRayCastMapper* self = this->Self;
  const bool needGradient = this->Scene.Property->GetShade() || this->Scene.GradientOpacity;
  std::string problem;
  this->ReadPiece(
    this->Cuts[this->Rank], this->Cuts[this->Rank + 1], this->GhostSamples(vol), problem);
  const bool emptyPiece =
    this->PieceExtent[2 * self->SlabAxis] > this->PieceExtent[2 * self->SlabAxis + 1];
  const bool carry = this->HaveMove && this->MoveCarries && !emptyPiece;
  this->HaveMove = false;
  if (problem.empty())
  {
    problem = this->PrepareVoxels(vol, needGradient, this->FrameRange, carry);
  }
  if (problem.empty())
  {
    this->ClassifyVoxels(
      this->FrameRange, self->SampleDistanceInUse, this->ClassifiedGradientMax, carry);
    problem = this->PrepareView(ren, vol);
  }
  const auto waitStart = Clock::now();
  const bool agreed = this->EveryRank(problem.empty());
  self->RebalanceWaitTime += Milliseconds(waitStart);
  if (!agreed || !problem.empty())
  {
    vtkErrorWithObjectMacro(
      self, << (problem.empty() ? "Another rank cannot move its piece; nothing drawn." : problem));
    this->ClassifiedRanges = false;
    return false;
  }
  return true;
}

//------------------------------------------------------------------------------
// (Balancing with VIEW or MEASURED) This rank's slabs' samples for the frame's view from the
// whole lattice's cube flags of its slabs, in the index space of the input it holds now. The
// sample distance is not known yet; it scales every slab alike, so one unit stands for it.
std::vector<double> vtkParallelRayCastMapper::vtkInternals::ViewCostsFromFlags(
  const std::vector<std::uint8_t>& flags, std::string& problem)
{
  vtkParallelRayCastMapper* self = this->Self;
  const int slabs = this->Layout.GetNumberOfSlabs();
  if (!problem.empty() || !this->Renderer || !this->Volume || !this->Scene.Input)
  {
    return std::vector<double>(slabs, 0.0);
  }
  problem = this->PrepareView(this->Renderer, this->Volume);
  vtkparc::Occupancy occupancy = this->OccupancyFromFlags(this->Layout.Lattice, flags);
  if (!self->SkipEmptySpace || self->UseReferenceIntegrator)
  {
    std::fill(occupancy.NonEmpty.begin(), occupancy.NonEmpty.end(), 1);
  }
  vtkparc::ViewCostOptions options;
  options.SampleDistance = 1;
  options.Axis = this->Layout.Axis;
  options.NumberOfSlabs = slabs;
  options.ClippingPlanes = this->IndexClippingPlanes(this->Volume);
  std::vector<double> costs(slabs, 0.0);
  if (!problem.empty())
  {
    return costs;
  }
  try
  {
    costs = vtkparc::EstimateSlabSamples(occupancy, this->Geometry, options);
  }
  catch (const std::exception& e)
  {
    problem = std::string("Cannot estimate the view's cost: ") + e.what();
  }
  return costs;
}

//------------------------------------------------------------------------------
// (Balancing with TERMINATION) The partition for the frame's view from the whole lattice's cube
// flags and optical depths of this rank's slabs [first, end) (CountSlabCubes), in the index
// space of the input it holds now: its slab images, exchanged, partitioned (PartitionTerminated)
// from the cuts in use. The sample distance is not known yet; it scales every sample alike,
// and the optical depths not at all, so one unit stands for it. Collective.
bool vtkParallelRayCastMapper::vtkInternals::TerminatedPartitionFromFlags(
  const std::vector<std::uint8_t>& flags, const std::vector<float>& density, int first, int end,
  std::string& problem, vtkparc::SlabPartition& partition)
{
  vtkParallelRayCastMapper* self = this->Self;
  const int slabs = this->Layout.GetNumberOfSlabs();
  vtkparc::SlabImages& images = this->SlabImageBuffer;
  images.Data.clear();
  images.Direction.clear();
  if (problem.empty() && this->Renderer && this->Volume && this->Scene.Input)
  {
    problem = this->PrepareView(this->Renderer, this->Volume);
  }
  if (problem.empty())
  {
    try
    {
      vtkparc::Occupancy occupancy = this->OccupancyFromFlags(this->Layout.Lattice, flags);
      vtkparc::ViewCostOptions options;
      options.SampleDistance = 1;
      options.Axis = this->Layout.Axis;
      options.NumberOfSlabs = slabs;
      options.ClippingPlanes = this->IndexClippingPlanes(this->Volume);
      this->EstimateImages(occupancy, density, options, images);
    }
    catch (const std::exception& e)
    {
      problem = std::string("Cannot estimate the view's cost: ") + e.what();
    }
  }
  const std::size_t pixels = this->CoarsePixels();
  bool valid = problem.empty() && images.Direction.size() == pixels &&
    images.Data.size() == pixels * slabs * vtkparc::SlabImages::Values;
  for (std::size_t i = 0; i < images.Data.size() && valid; ++i)
  {
    valid = std::isfinite(images.Data[i]) && images.Data[i] >= 0;
  }
  double agreed[3];
  // Not the view-cost stage's wait (that stage follows, and reports its own).
  const double wait = self->RebalanceWaitTime;
  this->ExchangeSlabImages(images, first, end, valid, pixels, agreed);
  self->RebalanceWaitTime = wait;
  if (agreed[2] != 0)
  {
    if (problem.empty())
    {
      problem = valid
        ? "Another rank cannot estimate the view's cost (see its error); nothing drawn."
        : "The view's cost estimate is negative or not finite; nothing drawn.";
    }
    return false;
  }
  try
  {
    partition = vtkparc::PartitionTerminated(this->SharedTerminatedCosts(images), this->Cuts,
      static_cast<vtkparc::PartitionMethod>(self->PartitionMethod));
  }
  catch (const std::exception& e)
  {
    self->RebalanceWaitTime = wait;
    problem = std::string("Cannot balance: ") + e.what();
    return false;
  }
  self->RebalanceWaitTime = wait;
  return true;
}

//------------------------------------------------------------------------------
// This rank's slabs' samples for the prepared view (zero elsewhere, and for an empty piece).
std::vector<double> vtkParallelRayCastMapper::vtkInternals::EstimateOwnSlabs(vtkVolume* vol)
{
  vtkParallelRayCastMapper* self = this->Self;
  const int slabs = this->Layout.GetNumberOfSlabs();
  const int first = this->Cuts[this->Rank], end = this->Cuts[this->Rank + 1];
  if (first >= end || this->Occupancy.Lattice.CubeDims[this->Layout.Axis] != end - first)
  {
    return std::vector<double>(slabs, 0.0);
  }
  vtkparc::ViewCostOptions options;
  options.SampleDistance = self->SampleDistanceInUse;
  options.Axis = this->Layout.Axis;
  options.FirstSlab = first;
  options.NumberOfSlabs = slabs;
  options.ClippingPlanes = this->IndexClippingPlanes(vol);
  if (!self->SkipEmptySpace || self->UseReferenceIntegrator)
  {
    // Every cube is sampled then.
    vtkparc::Occupancy all = this->Occupancy;
    std::fill(all.NonEmpty.begin(), all.NonEmpty.end(), 1);
    return vtkparc::EstimateSlabSamples(all, this->Geometry, options);
  }
  return vtkparc::EstimateSlabSamples(this->Occupancy, this->Geometry, options);
}

//------------------------------------------------------------------------------
// What the cast took, for MEASURED and the hysteresis's rate.
void vtkParallelRayCastMapper::vtkInternals::RecordCast()
{
  vtkParallelRayCastMapper* self = this->Self;
  this->LastCastSamples = static_cast<double>(self->NumberOfSamples);
  if (self->NumberOfSamples > 0)
  {
    this->MsPerSample = self->CastingTime / static_cast<double>(self->NumberOfSamples);
  }
}

//------------------------------------------------------------------------------
// (Parallel) Composite onto rank 0 in visibility order. False on ranks that do not draw.
bool vtkParallelRayCastMapper::vtkInternals::CompositePieces(vtkVolume* vol)
{
  vtkParallelRayCastMapper* self = this->Self;
  if (!this->Parallel)
  {
    return true;
  }
  vtkMultiProcessController* controller = self->Controller;
  const auto stageStart = Clock::now();
  // Decided on rank 0 and broadcast, so every rank uses the same order.
  std::vector<int> front(this->Ranks - 1, 0);
  if (this->Rank == 0)
  {
    const std::vector<bool> lower = this->LowerInFront();
    std::copy(lower.begin(), lower.end(), front.begin());
  }
  controller->Broadcast(front.data(), this->Ranks - 1, 0);
  const std::vector<bool> lowerInFront(front.begin(), front.end());
  vtkparc::ControllerTransport& transport = this->TransportFor(controller);
  vtkparc::CompositeStatistics cstats;
  std::vector<float>& rgba = this->Image.RGBA;
  std::vector<float>& depth = this->Image.Depth;
  vtkparc::Composite(transport, CompositeMethodOf(self->CompositeMethod), lowerInFront, this->Width,
    this->Height, rgba, 0, cstats, this->EmptyPieces(), this->CompositeScratch);
  // The depth of the composited image: the nearest visible sample over all pieces.
  std::vector<float> nearest(depth.size());
  controller->Reduce(
    depth.data(), nearest.data(), static_cast<vtkIdType>(depth.size()), vtkCommunicator::MIN_OP, 0);
  if (this->Rank == 0)
  {
    depth.swap(nearest);
  }
  this->Image.Modified();
  self->CompositeTime = Milliseconds(stageStart);
  self->CompositeWaitTime = 1e3 * cstats.TransportSeconds;
  self->BytesSent = cstats.BytesSent;
  // Every rank's statistics to rank 0.
  const std::array<double, vtkparc::RankStatistics::RowSize> mine = this->Statistics().ToRow();
  std::vector<double> rows(mine.size() * static_cast<std::size_t>(this->Ranks));
  controller->Gather(mine.data(), rows.data(), static_cast<vtkIdType>(mine.size()), 0);
  std::vector<vtkparc::RankStatistics> ranks;
  for (int r = 0; r < this->Ranks; ++r)
  {
    ranks.push_back(vtkparc::RankStatistics::FromRow(&rows[mine.size() * r]));
  }
  this->SetRankStatistics(ranks);
  if (transport.IsNonBlocking() && self->CompositeMethod == PIPELINE)
  {
    // The next frames may skip every stage above while this state holds.
    this->Protocol.MarkSynchronized(this->PipelineStamp(vol));
  }
  if (self->DisplayOnAllRanks)
  {
    controller->Broadcast(rgba.data(), static_cast<vtkIdType>(rgba.size()), 0);
    controller->Broadcast(depth.data(), static_cast<vtkIdType>(depth.size()), 0);
    return true;
  }
  return this->Rank == 0; // only rank 0 draws
}

//------------------------------------------------------------------------------
void vtkParallelRayCastMapper::vtkInternals::DisplayRenderedImage(vtkRenderer* ren, vtkVolume* vol)
{
  vtkParallelRayCastMapper* self = this->Self;
  const auto stageStart = Clock::now();
  this->Image.DisplayOn(ren);
  self->DisplayTime = Milliseconds(stageStart);
  if (self->ReportProgress)
  {
    double progress = 1.0;
    self->InvokeEvent(vtkCommand::VolumeMapperRenderProgressEvent, &progress);
  }
}

//------------------------------------------------------------------------------
std::string vtkParallelRayCastMapper::vtkInternals::GatherProperty(vtkVolume* vol)
{
  vtkParallelRayCastMapper* self = this->Self;
  std::string problem = vtkparc::GatherProperty(vol, self->BlendMode, this->Scene);
  vtkMatrix4x4* matrix = vol->GetMatrix();
  const double det = matrix->Determinant();
  if (problem.empty() && (!(std::fabs(det) > 1e-12) || !std::isfinite(det)))
  {
    std::ostringstream os;
    os << "The volume's matrix is singular (determinant " << det
       << "): it maps the volume onto a plane, a line or a point; nothing drawn.";
    problem = os.str();
  }
  if (problem.empty() && self->Cropping && self->CroppingRegionFlags != VTK_CROP_SUBVOLUME)
  {
    std::ostringstream os;
    os << "Cropping supports only the single subvolume (CroppingRegionFlags VTK_CROP_SUBVOLUME, "
          "0x2000), not region flags 0x"
       << std::hex << self->CroppingRegionFlags << "; nothing drawn.";
    problem = os.str();
  }
  const double* crop = self->CroppingRegionPlanes;
  if (problem.empty() && self->Cropping &&
    !(crop[0] <= crop[1] && crop[2] <= crop[3] && crop[4] <= crop[5]))
  {
    std::ostringstream os;
    os << "The CroppingRegionPlanes (" << crop[0] << ", " << crop[1] << ", " << crop[2] << ", "
       << crop[3] << ", " << crop[4] << ", " << crop[5]
       << ") are not a box (each minimum must not exceed its maximum); nothing drawn.";
    problem = os.str();
  }
  if (problem.empty() && !vtkparc::RayCastImage::CanDisplay(this->Renderer))
  {
    problem = "The renderer's window is not an OpenGL render window (vtkOpenGLRenderWindow, "
              "VTK::RenderingOpenGL2), which the mapper draws its image into; nothing drawn.";
  }
  return problem;
}

std::string vtkParallelRayCastMapper::vtkInternals::GatherInput()
{
  return vtkparc::GatherInput(
    vtkImageData::SafeDownCast(this->Self->GetInput()), this->Self, this->Scene);
}

//------------------------------------------------------------------------------
// The pipeline's whole extent, which every rank must agree on (a collective).
bool vtkParallelRayCastMapper::vtkInternals::ReadWholeExtent(std::string& problem)
{
  vtkParallelRayCastMapper* self = this->Self;
  int wholeExtent[6] = { 0, -1, 0, -1, 0, -1 };
  if (vtkAlgorithm* producer = self->GetInputAlgorithm())
  {
    producer->UpdateInformation();
    vtkInformation* info = self->GetInputInformation();
    if (info && info->Has(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()))
    {
      info->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), wholeExtent);
    }
  }
  if (problem.empty() &&
    (wholeExtent[0] > wholeExtent[1] || wholeExtent[2] > wholeExtent[3] ||
      wholeExtent[4] > wholeExtent[5]))
  {
    problem = "No input, or its whole extent is empty.";
  }
  int lo[6], hi[6], mine[6];
  for (int i = 0; i < 6; ++i)
  {
    mine[i] = i % 2 ? -wholeExtent[i] : wholeExtent[i];
  }
  self->Controller->AllReduce(mine, lo, 6, vtkCommunicator::MIN_OP);
  self->Controller->AllReduce(mine, hi, 6, vtkCommunicator::MAX_OP);
  if (problem.empty() && !std::equal(lo, lo + 6, hi))
  {
    problem = "The ranks disagree on the input's whole extent.";
  }
  if (!problem.empty())
  {
    return false;
  }
  try
  {
    const auto layout = vtkparc::SlabLayout::FromLevel(wholeExtent, self->PARCLevel, self->SlabAxis,
      MinimumSlabs(self->GetInputInformation(), this->Ranks));
    if (!this->HaveLayout || layout != this->Layout ||
      this->Cuts.size() != static_cast<std::size_t>(this->Ranks + 1))
    {
      // A new layout starts from the naive split; the first balance moves it. What this rank
      // holds is read again: its slabs were the old layout's.
      this->Layout = layout;
      this->HaveLayout = true;
      this->Held = nullptr;
      this->HeldAssembled = false;
      this->Cuts = vtkparc::PartitionSlabs(std::vector<double>(layout.GetNumberOfSlabs(), 0.0),
        this->Ranks, vtkparc::PartitionMethod::Naive)
                     .Cuts;
      this->BalancedTime = 0;
    }
  }
  catch (const std::exception& e)
  {
    problem = std::string("Bad PARC lattice: ") + e.what();
    return false;
  }
  return true;
}

//------------------------------------------------------------------------------
// This rank's slab piece, balanced from the summed cube counts: read the naive (or last)
// piece, count its non-empty cubes per slab, balance over the ranks, and read the new piece
// if it moved. Collective.
bool vtkParallelRayCastMapper::vtkInternals::UpdatePiece(int ghost, std::string& problem)
{
  vtkParallelRayCastMapper* self = this->Self;
  vtkMultiProcessController* controller = self->Controller;
  const vtkparc::SlabLayout& layout = this->Layout;
  const int slabs = layout.GetNumberOfSlabs();
  const vtkMTimeType tfTime = vtkparc::TransferFunctionTime(this->Scene);
  // Whether to re-balance must be the same decision everywhere: it opens collectives.
  int localBalance =
    this->BalancedTime != tfTime || this->BalancedMethod != self->PartitionMethod ? 1 : 0;
  int anyBalance = 0;
  controller->AllReduce(&localBalance, &anyBalance, 1, vtkCommunicator::MAX_OP);
  const bool balance = anyBalance != 0;

  for (int pass = 0; pass < 2; ++pass)
  {
    const int first = this->Cuts[this->Rank], end = this->Cuts[this->Rank + 1];
    // No slabs (first >= end): nothing to cast; still in every collective below.
    this->ReadPiece(first, end, ghost, problem);
    if (!this->EveryRank(problem.empty()))
    {
      if (problem.empty())
      {
        problem = "Another rank cannot read its piece (see its error); nothing drawn.";
      }
      return false;
    }
    if (!balance || pass == 1)
    {
      break;
    }

    // Sum every rank's non-empty cubes per slab (each counts only its own slabs), then balance.
    std::vector<std::uint8_t> flags;
    std::vector<float> density;
    const bool terminated =
      self->CostModel == TERMINATION || self->CostModel == MEASURED_TERMINATION;
    std::vector<double> counts = this->CountSlabCubes(
      layout.Lattice, first, end, problem, &flags, terminated ? &density : nullptr);
    // With a view-dependent cost model, balance for the view at once, from the cubes just
    // classified (a second read and classification saved); the cube counts are still summed,
    // for the pieces that draw nothing.
    std::vector<double> costs;
    if (self->CostModel != CUBES)
    {
      if (!terminated)
      {
        costs = this->ViewCostsFromFlags(flags, problem);
      }
      std::vector<double> summed(counts.size());
      controller->AllReduce(counts.data(), summed.data(), static_cast<vtkIdType>(counts.size()),
        vtkCommunicator::SUM_OP);
      counts.swap(summed);
    }
    vtkparc::SlabPartition partition;
    std::string balanceProblem;
    if (terminated)
    {
      if (!this->TerminatedPartitionFromFlags(flags, density, first, end, problem, partition))
      {
        return false;
      }
    }
    else if (!vtkparc::PartitionSlabsOverRanks(controller, problem.empty(),
               self->CostModel != CUBES ? costs : counts, this->Ranks,
               static_cast<vtkparc::PartitionMethod>(self->PartitionMethod), partition,
               balanceProblem))
    {
      if (problem.empty())
      {
        problem = balanceProblem;
      }
      return false;
    }
    this->SlabCounts = counts;
    this->BalancedTime = tfTime;
    this->BalancedMethod = self->PartitionMethod;
    const bool moved = partition.Cuts[this->Rank] != this->Cuts[this->Rank] ||
      partition.Cuts[this->Rank + 1] != this->Cuts[this->Rank + 1];
    this->Cuts = partition.Cuts;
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
// This rank's piece of slabs [first, end) (with `ghost` samples either side): what it holds
// kept where it can (a held piece with a thinner ghost layer reads the slices it lacks), the
// rest read from the producer. Local: the caller agrees with the other ranks.
void vtkParallelRayCastMapper::vtkInternals::ReadPiece(
  int first, int end, int ghost, std::string& problem)
{
  vtkParallelRayCastMapper* self = this->Self;
  const vtkparc::SlabLayout& layout = this->Layout;
  const int slabs = layout.GetNumberOfSlabs();
  layout.SampleExtent(first, end, 0, this->PieceExtent);
  int request[6];
  RequestExtentOf(layout, first, end, ghost, request);
  this->LastPiece = end == slabs;
  std::copy(this->PieceExtent, this->PieceExtent + 6, this->LocalBounds);
  problem.clear();
  std::copy(request, request + 6, this->RequestExtent);
  std::copy(this->PieceExtent, this->PieceExtent + 6, this->RequestCubeExtent);
  this->HaveRequest = true;
  vtkAlgorithm* producer = self->GetInputAlgorithm();
  // Keep what this rank holds and read only the slices it lacks, where it can; else read the
  // piece whole.
  if (!this->TakeHeldPiece(request, first, end, problem))
  {
    if (producer)
    {
      // A producer whose data already holds the new piece would not re-execute, and this
      // rank would keep more slices than it needs: only when the piece moved, read again.
      vtkImageData* current = vtkImageData::SafeDownCast(self->GetInput());
      if (current && !std::equal(request, request + 6, current->GetExtent()))
      {
        producer->Modified();
      }
      const vtkMTimeType before = current ? current->GetMTime() : 0;
      this->Producer.Watch(producer);
      std::copy(request, request + 6, this->ProducerExtent);
      this->UpdateProducer(producer, request);
      problem = this->Producer.Problem();
      current = vtkImageData::SafeDownCast(self->GetInput());
      if (current && current->GetMTime() != before)
      {
        this->SlicesRead += request[2 * layout.Axis + 1] - request[2 * layout.Axis] + 1;
      }
    }
    if (problem.empty())
    {
      problem = this->GatherInput();
    }
    if (problem.empty())
    {
      this->HoldInput(producer, first, end);
    }
  }
}

//------------------------------------------------------------------------------
// A sparse input holds bricks for the cubes the classification makes visible (or for every
// varying cube where LoadAllSparseBricks or a gradient opacity asks), with an apron where
// gradients are computed: when the input gathered lacks some (the first frame has only the
// cube ranges; an edit made other values visible; shading was switched on), it is read again
// for them. The set is the opacity table's support before the step's correction
// (which turns no zero into a non-zero), over the agreed `range`: the same set on every rank.
// Local (a rank reads its own piece again). An empty string, or what is wrong.
std::string vtkParallelRayCastMapper::vtkInternals::EnsureSparseBricks(
  const std::vector<double>& range)
{
  vtkParallelRayCastMapper* self = this->Self;
  vtkparc::Scene& scene = this->Scene;
  if (!scene.Sparse)
  {
    return std::string();
  }
  const vtkMTimeType tfTime = vtkparc::TransferFunctionTime(scene);
  if (!this->SparseLoadKnown || tfTime != this->SparseLoadTime ||
    range[0] != this->SparseLoadRange[0] || range[1] != this->SparseLoadRange[1])
  {
    vtkparc::ClassificationTables tables;
    vtkparc::BuildTables(scene, range[0], range[1], tables);
    this->SparseLoad = vtkparc::VisibleValues(tables);
    this->SparseLoadTime = tfTime;
    this->SparseLoadRange[0] = range[0];
    this->SparseLoadRange[1] = range[1];
    this->SparseLoadKnown = true;
  }
  this->SparseLoadAll = scene.GradientOpacity != nullptr;
  // Without gradients (no shading, no gradient opacity) the bricks need no apron.
  this->SparseApron = scene.Property->GetShade() || scene.GradientOpacity ? 1 : 0;
  vtkPARCSparseVolume* sparse = scene.Sparse;
  const vtkparc::OpacitySupport* load = this->SparseLoadRequest();
  vtkAlgorithm* producer = self->GetInputAlgorithm();
  if (!producer ||
    ((load ? sparse->HasBricksFor(*load) : sparse->GetLoadedAll()) &&
      sparse->GetBrickApron() >= this->SparseApron))
  {
    return std::string();
  }
  // What the input holds is asked for again with what is missing: back-and-forth edits, or
  // two mappers of one reader with other transfer functions, do not read it at every frame.
  vtkparc::OpacitySupport grown;
  if (load && !sparse->GetLoadedAll())
  {
    std::vector<vtkparc::ValueInterval> parts = load->GetIntervals();
    const auto& held = sparse->GetLoadedSupport().GetIntervals();
    parts.insert(parts.end(), held.begin(), held.end());
    grown = vtkparc::OpacitySupport::FromIntervals(std::move(parts));
    this->SparseLoad = grown;
    load = &grown;
  }
  this->Producer.Watch(producer);
  if (this->Parallel)
  {
    this->UpdateProducer(producer, this->ProducerExtent);
  }
  else
  {
    vtkparc::UpdateSparseInput(producer, self->GetInputConnection(0, 0)->GetIndex(),
      self->PARCLevel, self->SlabAxis, nullptr, nullptr, load, this->SparseApron);
  }
  std::string problem = this->Producer.Problem();
  if (problem.empty())
  {
    problem = this->GatherInput();
  }
  if (problem.empty() && this->Parallel)
  {
    this->HoldInput(producer, this->HeldSlabs[0], this->HeldSlabs[1]);
  }
  return problem;
}

//------------------------------------------------------------------------------
// (Parallel) Update the producer for this rank's piece `request` (its slab, RequestCubeExtent,
// and ghost layer), asking a sparse source for the piece's bricks and the slab's cube ranges
// (vtkPARCSparseVolume): a rank then holds the active data of its piece only. A rank without
// slabs reads its one-slice request dense.
void vtkParallelRayCastMapper::vtkInternals::UpdateProducer(
  vtkAlgorithm* producer, const int request[6])
{
  vtkParallelRayCastMapper* self = this->Self;
  const int* cubes = this->RequestCubeExtent;
  if (cubes[0] <= cubes[1] && cubes[2] <= cubes[3] && cubes[4] <= cubes[5])
  {
    vtkparc::UpdateSparseInput(producer, self->GetInputConnection(0, 0)->GetIndex(),
      self->PARCLevel, self->SlabAxis, request, cubes, this->SparseLoadRequest(),
      this->SparseApron);
  }
  else
  {
    producer->UpdateExtent(request);
  }
}

//------------------------------------------------------------------------------
// The scalar array the mapper selects: what the held piece holds, while this stays the same.
std::string vtkParallelRayCastMapper::vtkInternals::ArraySelection() const
{
  vtkParallelRayCastMapper* self = this->Self;
  return std::to_string(self->GetScalarMode()) + " " + std::to_string(self->GetArrayAccessMode()) +
    " " + std::to_string(self->GetArrayId()) + " " +
    (self->GetArrayName() ? self->GetArrayName() : "");
}

//------------------------------------------------------------------------------
// (Parallel) The input just gathered is what this rank holds now.
void vtkParallelRayCastMapper::vtkInternals::HoldInput(vtkAlgorithm* producer, int first, int end)
{
  this->Held = this->Scene.Input;
  this->HeldScalars = this->Scene.Scalars;
  this->HeldAssembled = false;
  this->HeldSlabs[0] = first;
  this->HeldSlabs[1] = end;
  this->HeldProducer = producer;
  vtkDemandDrivenPipeline* exec =
    producer ? vtkDemandDrivenPipeline::SafeDownCast(producer->GetExecutive()) : nullptr;
  this->HeldPipelineTime = exec ? exec->GetPipelineMTime() : 0;
  vtkDataObject* output = this->Self->GetInputDataObject(0, 0);
  this->HeldOutputTime = output ? output->GetMTime() : 0;
  this->HeldSelection = this->ArraySelection();
}

//------------------------------------------------------------------------------
// Whether the held piece is still the producer's data: nothing upstream changed (its pipeline
// time), its output was not re-executed or modified since this rank read from it, and the
// mapper selects the same array.
bool vtkParallelRayCastMapper::vtkInternals::HeldIsCurrent(vtkAlgorithm* producer)
{
  if (!this->Held || !producer || producer != this->HeldProducer)
  {
    return false;
  }
  vtkDemandDrivenPipeline* exec = vtkDemandDrivenPipeline::SafeDownCast(producer->GetExecutive());
  vtkDataObject* output = this->Self->GetInputDataObject(0, 0);
  if (!exec || !output)
  {
    return false;
  }
  exec->UpdatePipelineMTime();
  return exec->GetPipelineMTime() == this->HeldPipelineTime &&
    output->GetMTime() == this->HeldOutputTime && this->ArraySelection() == this->HeldSelection;
}

//------------------------------------------------------------------------------
// The held piece into the scene (it was gathered and checked when it was read).
void vtkParallelRayCastMapper::vtkInternals::GatherHeld()
{
  vtkparc::Scene& scene = this->Scene;
  scene.Input = this->Held;
  scene.Scalars = this->HeldScalars;
  scene.Input->GetDimensions(scene.Dims);
  scene.Input->GetSpacing(scene.Spacing);
}

//------------------------------------------------------------------------------
// (Parallel) The piece of `request` (slabs [first, end)) from what this rank holds: as it is,
// or moved, its shared slices copied and only the others read from the producer through extent
// requests. False when it holds nothing current that overlaps: the caller reads the piece
// whole. True with `problem` set when a read failed.
bool vtkParallelRayCastMapper::vtkInternals::TakeHeldPiece(
  const int request[6], int first, int end, std::string& problem)
{
  vtkParallelRayCastMapper* self = this->Self;
  vtkAlgorithm* producer = self->GetInputAlgorithm();
  if (!this->HeldIsCurrent(producer))
  {
    this->Held = nullptr;
    this->HeldScalars = nullptr;
    this->HeldAssembled = false;
    return false;
  }
  const int* held = this->Held->GetExtent();
  if (!self->KeepHeldSlices && !std::equal(request, request + 6, held))
  {
    return false;
  }
  if (std::equal(request, request + 6, held))
  {
    if (!this->HeldAssembled)
    {
      return false; // the producer's own output: its update is a no-op
    }
    this->GatherHeld();
    return true;
  }
  const int a = this->Layout.Axis;
  bool overlaps =
    first < end && request[2 * a] <= held[2 * a + 1] && held[2 * a] <= request[2 * a + 1];
  for (int b = 0; overlaps && b < 3; ++b)
  {
    overlaps = b == a || (request[2 * b] == held[2 * b] && request[2 * b + 1] == held[2 * b + 1]);
  }
  vtkDataArray* heldScalars = this->HeldScalars;
  // A sparse piece (its scalars a stand-in without samples) is not moved in place: the new
  // piece is read whole, clipped on read to its box (the bricks and cube ranges are the
  // source's, per piece).
  if (!overlaps || !heldScalars || vtkPARCSparseVolume::GetData(this->Held) ||
    heldScalars->GetNumberOfTuples() != this->Held->GetNumberOfPoints() ||
    heldScalars->GetNumberOfComponents() != 1 || !heldScalars->HasStandardMemoryLayout())
  {
    return false;
  }
  // Whether the voxel-derived state (cube ranges, gradients, cell mask) is the held piece's,
  // classified: then it carries over too.
  this->MoveCarries = this->Scalars == heldScalars &&
    this->ScalarsMTime == heldScalars->GetMTime() && this->InputMTime == this->Held->GetMTime() &&
    this->ClassifiedRanges;
  const int heldAxis[2] = { held[2 * a], held[2 * a + 1] };
  const int newAxis[2] = { request[2 * a], request[2 * a + 1] };
  const vtkparc::PieceMove move = vtkparc::PieceMove::Between(
    this->Layout, this->HeldSlabs[0], this->HeldSlabs[1], heldAxis, first, end, newAxis);

  vtkNew<vtkImageData> piece;
  piece->SetExtent(const_cast<int*>(request));
  piece->SetOrigin(this->Held->GetOrigin());
  piece->SetSpacing(this->Held->GetSpacing());
  piece->SetDirectionMatrix(this->Held->GetDirectionMatrix());
  vtkSmartPointer<vtkDataArray> scalars =
    vtkSmartPointer<vtkDataArray>::Take(heldScalars->NewInstance());
  scalars->SetName(heldScalars->GetName());
  scalars->SetNumberOfComponents(1);
  scalars->SetNumberOfTuples(piece->GetNumberOfPoints());
  std::array<int, 3> pieceDims, heldDims;
  piece->GetDimensions(pieceDims.data());
  this->Held->GetDimensions(heldDims.data());
  const std::size_t size = static_cast<std::size_t>(heldScalars->GetDataTypeSize());
  double readRange[2] = { std::numeric_limits<double>::infinity(),
    -std::numeric_limits<double>::infinity() };
  try
  {
    // What it holds first: the producer's output (which Held may be) changes with each read.
    vtkparc::CopySlices(heldScalars->GetVoidPointer(0), heldDims, held[2 * a],
      scalars->GetVoidPointer(0), pieceDims, request[2 * a], a,
      std::max(held[2 * a], request[2 * a]), std::min(held[2 * a + 1], request[2 * a + 1]), size);
    for (const std::array<int, 2>& r : move.NewOutside({ { std::max(held[2 * a], request[2 * a]),
           std::min(held[2 * a + 1], request[2 * a + 1]) } }))
    {
      int slices[6];
      std::copy(request, request + 6, slices);
      slices[2 * a] = r[0];
      slices[2 * a + 1] = r[1];
      this->Producer.Watch(producer);
      std::copy(slices, slices + 6, this->ProducerExtent);
      producer->UpdateExtent(slices);
      problem = this->Producer.Problem();
      if (!problem.empty())
      {
        return true;
      }
      vtkparc::Scene read;
      problem = vtkparc::GatherInput(vtkImageData::SafeDownCast(self->GetInput()), self, read);
      if (!problem.empty())
      {
        return true;
      }
      const int* got = read.Input->GetExtent();
      bool fits = read.Scalars->GetDataType() == heldScalars->GetDataType() &&
        read.Scalars->HasStandardMemoryLayout() && got[2 * a] <= r[0] && r[1] <= got[2 * a + 1];
      for (int b = 0; fits && b < 3; ++b)
      {
        fits = b == a || (got[2 * b] == request[2 * b] && got[2 * b + 1] == request[2 * b + 1]);
      }
      if (!fits)
      {
        this->Held = nullptr; // the producer gives something else: read the piece whole
        this->HeldScalars = nullptr;
        return false;
      }
      const std::array<int, 3> gotDims{ { read.Dims[0], read.Dims[1], read.Dims[2] } };
      vtkparc::CopySlices(read.Scalars->GetVoidPointer(0), gotDims, got[2 * a],
        scalars->GetVoidPointer(0), pieceDims, request[2 * a], a, r[0], r[1], size);
      this->SlicesRead += r[1] - r[0] + 1;
      double got2[2];
      if (!vtkparc::FiniteScalarRange(read.Scalars, 0, got2))
      {
        read.Scalars->GetFiniteRange(got2, 0);
      }
      readRange[0] = std::min(readRange[0], got2[0]);
      readRange[1] = std::max(readRange[1], got2[1]);
    }
  }
  catch (const std::exception& e)
  {
    problem = std::string("Cannot move this rank's piece: ") + e.what();
    return true;
  }
  piece->GetPointData()->SetScalars(scalars);
  // Its finite range for GlobalScalarRange: what the held piece's was, widened by the slices
  // read. That may cover more than the piece, never more than the volume; the ranks' pieces
  // cover the volume, so the range over the ranks stays the volume's.
  if (this->RangeScalars == heldScalars && this->RangeMTime == heldScalars->GetMTime())
  {
    this->RangeCache[0] = std::min(this->RangeCache[0], readRange[0]);
    this->RangeCache[1] = std::max(this->RangeCache[1], readRange[1]);
    this->RangeScalars = scalars;
    this->RangeMTime = scalars->GetMTime();
  }
  this->HoldInput(producer, first, end);
  this->Held = piece;
  this->HeldScalars = scalars;
  this->HeldAssembled = true;
  this->HaveMove = true;
  this->Move = move;
  this->GatherHeld();
  return true;
}

//------------------------------------------------------------------------------
// Non-empty cubes per slab of this rank's slabs [first, end) of the whole-extent lattice,
// classified by the opacity table as the casting looks it up (zero for the other slabs).
std::vector<double> vtkParallelRayCastMapper::vtkInternals::CountSlabCubes(
  const vtkparc::CubeLattice& lattice, int first, int end, std::string& problem,
  std::vector<std::uint8_t>* flagsOut, std::vector<float>* densityOut)
{
  vtkParallelRayCastMapper* self = this->Self;
  const int axis = this->Layout.Axis;
  const std::vector<double> range = this->GlobalScalarRange();
  vtkparc::ClassificationTables tables;
  vtkparc::BuildTables(this->Scene, range[0], range[1], tables);
  const auto support = vtkparc::VisibleValues(tables);
  std::vector<double> counts(lattice.CubeDims[axis], 0.0);
  if (first >= end)
  {
    return counts;
  }
  vtkparc::CubeRanges ranges;
  ranges.Reset(lattice);
  std::array<int, 3> begin{ { 0, 0, 0 } }, stop = lattice.CubeDims;
  begin[axis] = first;
  stop[axis] = end;
  try
  {
    vtkparc::ComputeBlockCubeRanges(
      this->Scene, this->Layout.WholeExtent.data(), begin, stop, ranges);
  }
  catch (const std::exception& e)
  {
    problem = std::string("The input does not hold this rank's slabs: ") + e.what();
  }
  std::vector<std::uint8_t> flags;
  vtkparc::ClassifyCubes(ranges, support, flags);
  const std::vector<std::int64_t> slabCounts = vtkparc::CountSlabs(lattice, flags, axis);
  for (std::size_t s = 0; s < counts.size(); ++s)
  {
    counts[s] = static_cast<double>(slabCounts[s]);
  }
  if (densityOut && problem.empty())
  {
    // (TERMINATION) the optical depth of this rank's non-empty cubes, in the whole lattice.
    vtkparc::Occupancy occupancy = this->OccupancyFromFlags(lattice, flags);
    if (!self->SkipEmptySpace || self->UseReferenceIntegrator)
    {
      // Every cube of this rank's slabs is sampled then.
      for (int s = first; s < end; ++s)
      {
        for (int j = 0; j < lattice.CubeDims[axis == 2 ? 1 : 2]; ++j)
        {
          for (int i = 0; i < lattice.CubeDims[axis == 0 ? 1 : 0]; ++i)
          {
            int idx[3];
            idx[axis] = s;
            idx[axis == 0 ? 1 : 0] = i;
            idx[axis == 2 ? 1 : 2] = j;
            occupancy.NonEmpty[lattice.CubeIndex(idx[0], idx[1], idx[2])] = 1;
          }
        }
      }
    }
    *densityOut = vtkparc::ComputeSceneCubeOpticalDensity(this->Scene, tables, occupancy);
    densityOut->resize(occupancy.NonEmpty.size(), 0.0f);
    flags = occupancy.NonEmpty;
  }
  if (flagsOut)
  {
    flagsOut->swap(flags);
  }
  return counts;
}

//------------------------------------------------------------------------------
std::vector<double> vtkParallelRayCastMapper::vtkInternals::GlobalScalarRange()
{
  double range[2] = { std::numeric_limits<double>::infinity(),
    -std::numeric_limits<double>::infinity() };
  if (this->Scene.Sparse)
  {
    range[0] = this->Scene.Sparse->GetScalarRange()[0];
    range[1] = this->Scene.Sparse->GetScalarRange()[1];
  }
  else if (this->Scene.Scalars && this->Scene.Scalars->GetNumberOfTuples() > 0)
  {
    // Finite values only: one NaN or infinite voxel must not collapse the tables' range.
    // Computed once per array and modification (VTK caches its own the same way); a piece a
    // move assembled comes with its range (TakeHeldPiece).
    vtkDataArray* scalars = this->Scene.Scalars;
    if (scalars != this->RangeScalars || scalars->GetMTime() != this->RangeMTime)
    {
      if (!vtkparc::FiniteScalarRange(scalars, 0, this->RangeCache))
      {
        scalars->GetFiniteRange(this->RangeCache, 0);
      }
      this->RangeScalars = scalars;
      this->RangeMTime = scalars->GetMTime();
    }
    range[0] = this->RangeCache[0];
    range[1] = this->RangeCache[1];
  }
  if (this->Parallel)
  {
    double mine[2] = { range[0], -range[1] }, all[2];
    this->Self->Controller->AllReduce(mine, all, 2, vtkCommunicator::MIN_OP);
    range[0] = all[0];
    range[1] = -all[1];
  }
  return { range[0], range[1] };
}

//------------------------------------------------------------------------------
// Cube ranges and gradients when the voxels changed (local). A move that kept what it held
// carries the state derived from it (`carry`; vtkPARCPieceMove.h): the kept slabs' cube
// ranges, the gradients away from where the pieces differ. An empty string, or what is wrong.
std::string vtkParallelRayCastMapper::vtkInternals::PrepareVoxels(
  vtkVolume* vol, bool needGradient, const std::vector<double>& range, bool carry)
{
  vtkParallelRayCastMapper* self = this->Self;
  vtkparc::Scene& scene = this->Scene;
  const bool emptyPiece =
    this->PieceExtent[2 * self->SlabAxis] > this->PieceExtent[2 * self->SlabAxis + 1];
  std::string problem;
  if (!emptyPiece)
  {
    vtkparc::SetWorldSpacing(vol, scene);
    const bool inputChanged = this->Scalars != scene.Scalars ||
      this->ScalarsMTime != scene.Scalars->GetMTime() ||
      this->InputMTime != scene.Input->GetMTime() ||
      this->Dims != std::array<int, 3>{ { scene.Dims[0], scene.Dims[1], scene.Dims[2] } };
    try
    {
      // Serial: the level's lattice over the input. Parallel: the whole extent's lattice, on
      // this rank's slabs: the cubes it skips with are the cubes it was balanced on (the
      // input's ghost layer lies outside them).
      vtkparc::CubeLattice lattice;
      std::array<int, 3> origin{ { 0, 0, 0 } };
      if (this->Parallel)
      {
        const int* ext = scene.Input->GetExtent();
        int pieceDims[3];
        for (int a = 0; a < 3; ++a)
        {
          pieceDims[a] = this->PieceExtent[2 * a + 1] - this->PieceExtent[2 * a] + 1;
          origin[a] = this->PieceExtent[2 * a] - ext[2 * a];
        }
        lattice =
          vtkparc::CubeLattice::FromCubeSize(pieceDims, this->Layout.Lattice.CubeSize.data());
      }
      else
      {
        lattice =
          vtkparc::SlabLayout::FromLevel(scene.Input->GetExtent(), self->PARCLevel, self->SlabAxis)
            .Lattice;
      }
      if (scene.Sparse &&
        (inputChanged || this->Ranges.Lattice != lattice || this->RangesOrigin != origin))
      {
        // The source's own ranges, checked here and classified where they are (ClassifyVoxels):
        // a copy would double the largest per-cube array. Ranges keeps the lattice only.
        vtkparc::SparseCubeRanges(scene, origin, lattice);
        this->Ranges = vtkparc::CubeRanges();
        this->Ranges.Lattice = lattice;
        this->RangesOrigin = origin;
        this->ClassifiedRanges = false;
      }
      else if (inputChanged || this->Ranges.Lattice != lattice || this->RangesOrigin != origin)
      {
        vtkparc::CubeRanges ranges;
        ranges.Reset(lattice);
        if (carry)
        {
          // The cube slabs [begin, end) of the new lattice, anchored at the piece's first sample.
          vtkparc::CarryCubeRanges(this->Move, this->Ranges, ranges,
            [&](int begin, int end)
            {
              std::array<int, 3> b{ { 0, 0, 0 } }, e = lattice.CubeDims;
              b[this->Layout.Axis] = begin;
              e[this->Layout.Axis] = end;
              vtkparc::ComputeBlockCubeRanges(scene, this->PieceExtent, b, e, ranges);
            });
        }
        else
        {
          vtkparc::ComputeSceneCubeRanges(scene, origin, ranges);
        }
        this->Ranges = std::move(ranges);
        this->RangesOrigin = origin;
        this->ClassifiedRanges = false;
      }
      if (inputChanged && !carry)
      {
        this->ClassifiedTime = 0;
      }
      // Stored within the memory limit; beyond it the caster computes them at the shaded
      // samples by the same rule (the same picture; see VolumeSamples::GradientAtSamples).
      // 8-bit data stores them packed (a third of the memory, the same bits) where 3 floats
      // a voxel would not stay in cache, and where only packed ones fit the limit: packed
      // words take more arithmetic per sample and fewer cache misses. Measured, bench_ab.py,
      // shaded random scenes, 384^2, one thread: engine (100 MB of floats) 0.94-0.96x the
      // float store's frame time packed, neghip (3 MB) 1.14-1.29x. 16-bit data packs to
      // within 1/255 of each voxel's largest difference, not to the bits (PackedGradients),
      // so only where floats would not fit the limit: there the other choice is computing
      // them at the samples, exact but about 2.3 times the casting work per shaded sample.
      // Because it changes the picture, that choice is the whole volume's, the same on every
      // rank and in a serial render (N ranks = serial): packed where the whole volume's floats
      // exceed the limit and its packed words do not (then every piece's fit).
      const double voxels = static_cast<double>(scene.Dims[0]) * scene.Dims[1] * scene.Dims[2];
      const double limit = self->MaximumGradientMemory * 1024 * 1024;
      const double floatBytes = 3 * sizeof(float) * voxels;
      const int* whole =
        this->Parallel ? this->Layout.WholeExtent.data() : scene.Input->GetExtent();
      const double wholeVoxels =
        (whole[1] - whole[0] + 1.0) * (whole[3] - whole[2] + 1.0) * (whole[5] - whole[4] + 1.0);
      const bool pack = vtkparc::SceneGradientsPackExactly(scene)
        ? floatBytes > PackGradientsAbove || floatBytes > limit
        : vtkparc::SceneGradientsPack(scene) && 3 * sizeof(float) * wholeVoxels > limit &&
          sizeof(float) * wholeVoxels <= limit;
      const int words = vtkparc::GradientWordsPerVoxel(pack);
      const bool store = !scene.Sparse && words * sizeof(float) * voxels <= limit;
      if (needGradient &&
        (inputChanged || !this->HaveGradient || store != !this->Gradient.empty() ||
          (store && pack != this->GradientPacked)))
      {
        int owned[6];
        const int* ext = scene.Input->GetExtent();
        for (int a = 0; a < 6; ++a)
        {
          owned[a] = this->PieceExtent[a] - ext[2 * (a / 2)];
        }
        if (this->Parallel)
        {
          // Per slice along the slab axis (so that a move keeps the slices it shares), the
          // largest gradient over the slice; this rank's is the largest over the samples it
          // owns (its piece extent), not its ghost layers, whose one-sided differences the
          // serial volume does not have: reduced over the ranks it is the serial
          // GradientMax, and so are the tables.
          const int axis = this->Layout.Axis;
          int box[6];
          std::copy(owned, owned + 6, box);
          box[2 * axis] = 0;
          box[2 * axis + 1] = scene.Dims[axis] - 1;
          const std::array<int, 3> dims{ { scene.Dims[0], scene.Dims[1], scene.Dims[2] } };
          std::vector<double> sliceMax(dims[axis], 0.0), none;
          double unit = 1;
          vtkparc::ComputeSceneGradientSlices(
            scene, range[0], range[1], axis, 0, -1, nullptr, false, none, unit); // the unit only
          const bool keep = carry && this->HaveGradient && unit == this->GradientUnit &&
            store == !this->Gradient.empty() && pack == this->GradientPacked;
          const float* from =
            this->Gradient.empty() ? nullptr : this->Gradient.data() + this->GradientOffset;
          // Along z the store holds whole planes with room on either side: a move within it
          // leaves every shared slice in place. Otherwise (or when it does not fit) a new store.
          const std::size_t slice =
            words * static_cast<std::size_t>(dims[(axis + 1) % 3]) * dims[(axis + 2) % 3];
          std::vector<float> next;
          float* to = nullptr;
          int storeFirst = ext[2 * axis];
          if (store)
          {
            const std::size_t held = slice ? this->Gradient.size() / slice : 0;
            if (axis == 2 && keep && ext[4] >= this->GradientStoreFirst &&
              static_cast<std::size_t>(ext[5] - this->GradientStoreFirst) < held)
            {
              storeFirst = this->GradientStoreFirst;
              to = this->Gradient.data() + (ext[4] - storeFirst) * slice;
            }
            else
            {
              int storeLast = ext[2 * axis + 1];
              if (axis == 2 && self->CostModel != CUBES)
              {
                // Room for the moves a view-dependent cost model makes.
                const int room = (ext[5] - ext[4] + 4) / 4;
                const int lo = std::max(this->Layout.WholeExtent[4], ext[4] - room);
                const int hi = std::min(this->Layout.WholeExtent[5], ext[5] + room);
                if ((hi - lo + 1.0) * slice * sizeof(float) <=
                  self->MaximumGradientMemory * 1024 * 1024)
                {
                  storeFirst = lo;
                  storeLast = hi;
                }
              }
              next.resize((storeLast - storeFirst + 1) * slice + 1); // + 1: see Sampler::Gradient
              to = next.data() + (ext[2 * axis] - storeFirst) * slice;
            }
          }
          auto compute = [&](int first, int last)
          {
            std::vector<double> part;
            vtkparc::ComputeSceneGradientSlices(
              scene, range[0], range[1], axis, first, last, to, pack, part, unit, box);
            std::copy(part.begin(), part.end(), sliceMax.begin() + first);
          };
          if (keep)
          {
            vtkparc::CarryGradients(this->Move, from, this->GradientSliceMax, this->Dims, to,
              sliceMax, dims, words * sizeof(float), compute);
          }
          else
          {
            compute(0, dims[axis] - 1);
          }
          if (!store || !next.empty())
          {
            this->Gradient.swap(next); // the buffer `to` points into moves with it
          }
          this->GradientOffset = to ? static_cast<std::size_t>(to - this->Gradient.data()) : 0;
          this->GradientStoreFirst = storeFirst;
          this->GradientSliceMax.swap(sliceMax);
          this->GradientUnit = unit;
          this->GradientMax = 0;
          for (int s = owned[2 * axis]; s <= owned[2 * axis + 1]; ++s)
          {
            this->GradientMax = std::max(this->GradientMax, this->GradientSliceMax[s]);
          }
        }
        else
        {
          vtkparc::ComputeSceneGradients(
            scene, this->Gradient, this->GradientMax, this->GradientUnit, nullptr, store, pack);
          this->GradientOffset = 0;
        }
        this->HaveGradient = true;
        this->GradientPacked = store && pack;
        self->GradientMemory = static_cast<vtkIdType>(this->Gradient.size() * sizeof(float));
      }
      else if (inputChanged)
      {
        this->HaveGradient = false;
        this->GradientPacked = false;
        this->Gradient = std::vector<float>();
        this->GradientOffset = 0;
        this->GradientSliceMax.clear();
        self->GradientMemory = 0;
      }
    }
    catch (const std::exception& e)
    {
      problem = std::string("Cannot prepare the volume: ") + e.what();
    }
    this->Scalars = scene.Scalars;
    this->ScalarsMTime = scene.Scalars->GetMTime();
    this->InputMTime = scene.Input->GetMTime();
    this->Dims = { { scene.Dims[0], scene.Dims[1], scene.Dims[2] } };
  }
  return problem;
}

//------------------------------------------------------------------------------
// The tables as the casting looks them up (with PreIntegration, its table too), the cubes they
// make visible and the cell mask, for the agreed range, step and gradient range (local).
// `carryMask`: a move may keep the old piece's cell mask where nothing else reaches it.
void vtkParallelRayCastMapper::vtkInternals::ClassifyVoxels(
  const std::vector<double>& range, double step, double gradientMax, bool carryMask)
{
  vtkParallelRayCastMapper* self = this->Self;
  vtkparc::Scene& scene = this->Scene;
  const bool emptyPiece =
    this->PieceExtent[2 * self->SlabAxis] > this->PieceExtent[2 * self->SlabAxis + 1];
  // The tables follow the transfer functions, the step, the scalar range and the gradient
  // range; the cubes and the cell mask also the cube ranges.
  const vtkMTimeType tfTime = vtkparc::TransferFunctionTime(scene);
  const bool tablesStale = tfTime != this->ClassifiedTime || step != this->ClassifiedStep ||
    range[0] != this->ClassifiedRange[0] || range[1] != this->ClassifiedRange[1] ||
    gradientMax != this->ClassifiedGradientMax;
  if (tablesStale || !this->ClassifiedRanges)
  {
    vtkparc::ClassificationTables& t = this->Tables;
    if (tablesStale)
    {
      vtkparc::BuildTables(scene, range[0], range[1], t);
      t.CorrectForStep(step, scene.Property->GetScalarOpacityUnitDistance());
      vtkparc::BuildGradientOpacityTable(scene, gradientMax, t);
      this->PreIntegrationCurrent = false;
    }
    if (!emptyPiece)
    {
      const auto support = vtkparc::VisibleValues(t);
      vtkparc::CellMask heldMask = std::move(this->Occupancy.Cells);
      this->Occupancy.Cells = vtkparc::CellMask();
      const vtkparc::CubeLattice heldLattice = this->Occupancy.Lattice;
      std::vector<float> heldDensity = std::move(this->CubeDensity);
      this->CubeDensity.clear();
      this->Occupancy.Lattice = this->Ranges.Lattice;
      this->Occupancy.Origin = this->RangesOrigin;
      self->NumberOfNonEmptyCubes = vtkparc::ClassifyCubes(
        scene.Sparse ? scene.Sparse->Ranges : this->Ranges, support, this->Occupancy.NonEmpty);
      // TERMINATION's cube densities (RebalanceTerminated computes what is missing): a move
      // keeps those of the cubes it keeps, which read the same voxels under the same tables.
      if (carryMask && !tablesStale && !heldDensity.empty())
      {
        vtkparc::Occupancy all;
        const vtkparc::Occupancy& cubes = this->DensityCubes(all);
        vtkparc::CarryCubeValues(this->Move, heldLattice, heldDensity, cubes.Lattice,
          this->CubeDensity,
          [&](int begin, int end)
          {
            vtkparc::ComputeSceneCubeOpticalDensity(
              scene, t, cubes, this->Layout.Axis, begin, end, this->CubeDensity);
          });
      }
      this->Occupancy.BuildFaces();
      // A move keeps the old mask's planes that nothing but kept cubes reaches.
      auto build = [&](vtkparc::Occupancy& cubes, int first, int last)
      {
        if (this->Layout.Axis == 2)
        {
          vtkparc::BuildSceneCellMask(scene, t, cubes, first, last);
        }
        else
        {
          vtkparc::BuildSceneCellMask(scene, t, cubes);
        }
      };
      if (!(carryMask && !tablesStale &&
            vtkparc::CarryCellMask(
              this->Move, this->Occupancy, heldMask, this->Occupancy.Cells, build)))
      {
        vtkparc::BuildSceneCellMask(scene, t, this->Occupancy);
      }
    }
    else
    {
      self->NumberOfNonEmptyCubes = 0;
    }
    this->ClassifiedTime = tfTime;
    this->ClassifiedStep = step;
    this->ClassifiedRanges = true;
    this->ClassifiedRange[0] = range[0];
    this->ClassifiedRange[1] = range[1];
    this->ClassifiedGradientMax = gradientMax;
  }
  // Only from the tables and the step: a move (new cube ranges, the same tables) keeps it.
  if (self->PreIntegration && !self->UseReferenceIntegrator && !this->PreIntegrationCurrent)
  {
    // Every rank builds it from the same tables: the same table everywhere.
    // (for half the step: CastOptions::PreIntegration)
    this->PreIntegrationTable.Build(
      this->Tables, 0.5 * step, scene.Property->GetScalarOpacityUnitDistance());
    this->PreIntegrationCurrent = true;
  }
}

//------------------------------------------------------------------------------
// Cube ranges and gradients when the voxels changed; the sample distance, scalar range and
// gradient range every rank uses; then the tables as the casting looks them up and the cubes
// they make visible, when any of those changed. Collective.
bool vtkParallelRayCastMapper::vtkInternals::UpdateClassification(vtkVolume* vol, bool needGradient)
{
  vtkParallelRayCastMapper* self = this->Self;
  vtkparc::Scene& scene = this->Scene;
  const bool emptyPiece =
    this->PieceExtent[2 * self->SlabAxis] > this->PieceExtent[2 * self->SlabAxis + 1];
  const bool carry = this->Parallel && this->HaveMove && this->MoveCarries && !emptyPiece;
  this->HaveMove = false;
  // Every rank's range (a collective): the tables span it, and in parallel the stored
  // gradients take the unit of the whole volume's range, the serial one.
  const std::vector<double> range = this->GlobalScalarRange();
  std::string problem = this->EnsureSparseBricks(range);
  if (problem.empty())
  {
    problem = this->PrepareVoxels(vol, needGradient, range, carry);
  }
  if (!this->EveryRank(problem.empty()) || !problem.empty())
  {
    vtkErrorWithObjectMacro(
      self, << (problem.empty() ? "Another rank cannot prepare its piece; nothing drawn."
                                : problem));
    this->ClassifiedRanges = false;
    return false;
  }

  const double minSpacing = emptyPiece
    ? std::numeric_limits<double>::infinity()
    : std::min({ scene.WorldSpacing[0], scene.WorldSpacing[1], scene.WorldSpacing[2] });
  double step = emptyPiece
    ? (self->SampleDistance > 0 ? self->SampleDistance : 0.5 * minSpacing)
    : this->StepFor(scene.WorldSpacing,
        this->Parallel ? this->Layout.WholeExtent.data() : scene.Input->GetExtent());
  double gradientMax = emptyPiece ? 0.0 : this->GradientMax;
  // The longest a ray can run through the whole volume: the sum of its edges in world units.
  double spacing = minSpacing, length = 0;
  if (!emptyPiece)
  {
    const int* e = this->Parallel ? this->Layout.WholeExtent.data() : scene.Input->GetExtent();
    for (int a = 0; a < 3; ++a)
    {
      length += (e[2 * a + 1] - e[2 * a]) * scene.WorldSpacing[a];
    }
  }
  if (this->Parallel)
  {
    double mine[4] = { step, -gradientMax, spacing, -length }, all[4];
    self->Controller->AllReduce(mine, all, 4, vtkCommunicator::MIN_OP);
    step = all[0];
    gradientMax = -all[1];
    spacing = all[2];
    length = -all[3];
  }
  self->SampleDistanceInUse = step;
  // The same values on every rank: every rank reports alike.
  problem = this->CheckSampling(step, spacing, length);
  if (!problem.empty())
  {
    vtkErrorWithObjectMacro(self, << problem);
    return false;
  }

  this->FrameRange = range;
  this->ClassifyVoxels(range, step, gradientMax, carry);
  return true;
}

//------------------------------------------------------------------------------
// The sample distance before ranks agree on it: SampleDistance, or half the smallest world
// spacing, or (LockSampleDistanceToInputSpacing) from the average spacing and the voxels of
// `extent` (the whole extent).
double vtkParallelRayCastMapper::vtkInternals::StepFor(
  const double worldSpacing[3], const int* e) const
{
  vtkParallelRayCastMapper* self = this->Self;
  const double minSpacing = std::min({ worldSpacing[0], worldSpacing[1], worldSpacing[2] });
  if (self->LockSampleDistanceToInputSpacing)
  {
    const double average = (worldSpacing[0] + worldSpacing[1] + worldSpacing[2]) / 3;
    const double voxels = (e[1] - e[0] + 1.0) * (e[3] - e[2] + 1.0) * (e[5] - e[4] + 1.0);
    return average / 200.0 * std::cbrt(voxels / 8.0);
  }
  return self->SampleDistance > 0 ? self->SampleDistance : 0.5 * minSpacing;
}

//------------------------------------------------------------------------------
// (Parallel) With PreIntegration, the ghost samples a piece needs along the slab axis: the
// segment into its window starts up to one step before its first plane and reads the sample a
// step before that too, from the piece's own input (see CastOptions::PreIntegration). One step
// is at most step x |slab-axis row of index-from-world| samples; two of them, plus one for the
// samples' cells. Spacing,
// direction and the volume's matrix come from the input already there (the naive piece the
// first frame reads); without one, 0 (reading the piece reports the problem).
int vtkParallelRayCastMapper::vtkInternals::PreIntegrationGhost(vtkVolume* vol)
{
  vtkParallelRayCastMapper* self = this->Self;
  vtkImageData* input = vtkImageData::SafeDownCast(self->GetInput());
  if (!self->PreIntegration || self->UseReferenceIntegrator || !input || !this->HaveLayout)
  {
    return 0;
  }
  vtkNew<vtkMatrix4x4> worldFromIndex, indexFromWorld;
  vtkparc::WorldFromIndex(vol, input, worldFromIndex);
  vtkMatrix4x4::Invert(worldFromIndex, indexFromWorld);
  double worldSpacing[3], row = 0;
  for (int c = 0; c < 3; ++c)
  {
    double sq = 0;
    for (int r = 0; r < 3; ++r)
    {
      sq += worldFromIndex->GetElement(r, c) * worldFromIndex->GetElement(r, c);
    }
    worldSpacing[c] = std::sqrt(sq);
    const double e = indexFromWorld->GetElement(self->SlabAxis, c);
    row += e * e;
  }
  const int* whole = this->Layout.WholeExtent.data();
  const double samples = 2 * this->StepFor(worldSpacing, whole) * std::sqrt(row);
  const int a = self->SlabAxis;
  const double most = whole[2 * a + 1] - whole[2 * a] + 1.0; // the whole axis
  return std::isfinite(samples) ? static_cast<int>(std::min(std::ceil(samples) + 1, most))
                                : static_cast<int>(most);
}

//------------------------------------------------------------------------------
// (Parallel) The ghost samples a piece reads on either side along the slab axis: one for the
// gradients' central differences, PreIntegrationGhost for pre-integrated segments. The same
// for the frame's first read and for its moves.
int vtkParallelRayCastMapper::vtkInternals::GhostSamples(vtkVolume* vol)
{
  const bool needGradient = this->Scene.Property->GetShade() || this->Scene.GradientOpacity;
  return std::max(needGradient ? 1 : 0, this->PreIntegrationGhost(vol));
}

//------------------------------------------------------------------------------
// A sample distance that would take more than a bounded number of samples per ray is refused;
// one far below the voxel spacing (set by the user) is taken, with a warning.
std::string vtkParallelRayCastMapper::vtkInternals::CheckSampling(
  double step, double minSpacing, double length)
{
  vtkParallelRayCastMapper* self = this->Self;
  constexpr double MaximumSamplesPerRay = 1 << 22;
  std::ostringstream os;
  if (!(step > 0) || !std::isfinite(step))
  {
    os << "The sample distance in use (" << step << ") is not a positive finite number; nothing "
       << "drawn.";
    return os.str();
  }
  if (length / step > MaximumSamplesPerRay)
  {
    os << "SampleDistance " << step << " would take up to " << length / step
       << " samples per ray through this volume (longest path " << length << "), more than "
       << MaximumSamplesPerRay << "; choose a larger SampleDistance (e.g. " << 0.5 * minSpacing
       << ", half the smallest voxel spacing). Nothing drawn.";
    return os.str();
  }
  const bool userSet = self->SampleDistance > 0 && !self->LockSampleDistanceToInputSpacing;
  if (userSet && std::isfinite(minSpacing) && step < 0.01 * minSpacing &&
    step != this->WarnedSampleDistance)
  {
    this->WarnedSampleDistance = step;
    vtkWarningWithObjectMacro(self, << "SampleDistance " << step << " is " << minSpacing / step
                                    << " times finer than the smallest voxel "
                                    << "spacing (" << minSpacing << "): up to " << length / step
                                    << " samples per ray, slow and no more accurate.");
  }
  return std::string();
}

//------------------------------------------------------------------------------
std::string vtkParallelRayCastMapper::vtkInternals::PrepareView(vtkRenderer* ren, vtkVolume* vol)
{
  vtkparc::RayGeometry& g = this->Geometry;
  vtkCamera* camera = ren->GetActiveCamera();
  vtkMatrix4x4* projection =
    camera->GetCompositeProjectionTransformMatrix(ren->GetTiledAspectRatio(), -1, 1);
  vtkNew<vtkMatrix4x4> worldFromNDC, indexFromWorld;
  vtkMatrix4x4::Invert(projection, worldFromNDC);
  vtkparc::WorldFromIndex(vol, this->Scene.Input, this->WorldFromIndex);
  vtkMatrix4x4::Invert(this->WorldFromIndex, indexFromWorld);
  g.WorldFromNDC = ToMatrix4(worldFromNDC);
  g.NDCFromWorld = ToMatrix4(projection); // rays from the forward projection: exact for any near
  g.IndexFromWorld = ToMatrix4(indexFromWorld);
  // A rank's rays are made in the whole volume's index space, and its samples' positions are
  // computed there before they are moved into its piece's, so that they are the serial
  // render's bits (RayGeometry::WholeIndexFromWorld).
  g.WholeIndexFromWorld = vtkparc::Matrix4{};
  g.PieceOffset = { { 0, 0, 0 } };
  if (this->Parallel && this->HaveLayout)
  {
    vtkNew<vtkMatrix4x4> wholeFromWorld;
    this->WholeIndexFromWorld(vol, wholeFromWorld);
    g.WholeIndexFromWorld = ToMatrix4(wholeFromWorld);
    for (int a = 0; a < 3; ++a)
    {
      g.PieceOffset[a] = this->Scene.Input->GetExtent()[2 * a] - this->Layout.WholeExtent[2 * a];
    }
  }
  camera->GetPosition(g.Eye.data());
  camera->GetDirectionOfProjection(g.ViewDirection.data());
  g.Perspective = !camera->GetParallelProjection();
  // Ray (i, j) through the centre of pixel (i, j), the texel RayCastImage draws over it.
  g.ViewportWidth = this->Width;
  g.ViewportHeight = this->Height;
  g.X0 = g.Y0 = 0;
  g.Width = this->Width;
  g.Height = this->Height;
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
void vtkParallelRayCastMapper::vtkInternals::WholeIndexFromWorld(
  vtkVolume* vol, vtkMatrix4x4* out) const
{
  vtkNew<vtkImageData> wholeGeometry;
  wholeGeometry->SetOrigin(this->Scene.Input->GetOrigin());
  wholeGeometry->SetSpacing(this->Scene.Input->GetSpacing());
  wholeGeometry->SetDirectionMatrix(this->Scene.Input->GetDirectionMatrix());
  wholeGeometry->SetExtent(const_cast<int*>(this->Layout.WholeExtent.data()));
  vtkNew<vtkMatrix4x4> worldFromWhole;
  vtkparc::WorldFromIndex(vol, wholeGeometry, worldFromWhole);
  vtkMatrix4x4::Invert(worldFromWhole, out);
}

//------------------------------------------------------------------------------
// Which samples along each ray are this rank's: those between its two planes, the lower
// plane included, decided from the world rays and the planes in whole-extent index space,
// which every rank computes alike, so each sample on a shared plane is taken exactly once.
void vtkParallelRayCastMapper::vtkInternals::ComputeSampleWindow(vtkVolume* vol)
{
  vtkParallelRayCastMapper* self = this->Self;
  const vtkparc::RayGeometry& g = this->Geometry;
  const int a = self->SlabAxis;
  const int* wholeExtent = this->Layout.WholeExtent.data();
  vtkNew<vtkMatrix4x4> wholeFromWorld;
  this->WholeIndexFromWorld(vol, wholeFromWorld);
  const double lowerPlane = static_cast<double>(this->PieceExtent[2 * a] - wholeExtent[2 * a]);
  const double upperPlane = this->LastPiece
    ? std::numeric_limits<double>::infinity()
    : static_cast<double>(this->PieceExtent[2 * a + 1] - wholeExtent[2 * a]);
  const double firstPlane = this->PieceExtent[2 * a] == wholeExtent[2 * a]
    ? -std::numeric_limits<double>::infinity()
    : lowerPlane;
  vtkparc::ComputeSampleWindow(g, wholeFromWorld->GetData() + 4 * a, firstPlane, upperPlane,
    self->SampleDistanceInUse, this->SampleWindow);
}

//------------------------------------------------------------------------------
std::vector<bool> vtkParallelRayCastMapper::vtkInternals::LowerInFront() const
{
  // Is the lower piece in front at the plane between pieces p and p + 1? In whole-extent
  // index space, from the eye (perspective) or the view direction (parallel).
  const vtkparc::RayGeometry& g = this->Geometry;
  const int ranks = static_cast<int>(this->Cuts.size()) - 1;
  const int a = this->Layout.Axis;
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
  // Index 0 of the geometry's index space: the input this rank renders.
  const double localOrigin = this->Scene.Input->GetExtent()[2 * a];
  std::vector<bool> lowerInFront(std::max(ranks - 1, 0));
  for (int p = 0; p + 1 < ranks; ++p)
  {
    const double plane = this->Layout.WholeExtent[2 * a] +
      this->Cuts[p + 1] * static_cast<double>(this->Layout.GetSlabWidth()) - localOrigin;
    lowerInFront[p] = g.Perspective ? (eyeIndex[a] < plane) : (viewIndex[a] > 0);
  }
  return lowerInFront;
}

//------------------------------------------------------------------------------
std::vector<bool> vtkParallelRayCastMapper::vtkInternals::EmptyPieces() const
{
  // Pieces without slabs, or whose slabs hold no visible cube (the summed counts every rank
  // balanced with), draw nothing in any view.
  const int ranks = static_cast<int>(this->Cuts.size()) - 1;
  std::vector<bool> empty(std::max(ranks, 0), false);
  const bool known =
    this->SlabCounts.size() == static_cast<std::size_t>(this->Layout.GetNumberOfSlabs());
  for (int r = 0; r < ranks; ++r)
  {
    double cubes = 0;
    for (int s = this->Cuts[r]; known && s < this->Cuts[r + 1]; ++s)
    {
      cubes += this->SlabCounts[s];
    }
    empty[r] = this->Cuts[r] >= this->Cuts[r + 1] || (known && cubes == 0);
  }
  return empty;
}

//------------------------------------------------------------------------------
std::vector<vtkMTimeType> vtkParallelRayCastMapper::vtkInternals::PipelineStamp(
  vtkVolume* vol) const
{
  // Everything a synchronized frame set up from: while it is unchanged (and the pipeline's
  // whole extent, which PipelineReady checks), the slabs, tables and classification stay valid.
  const vtkparc::Scene& scene = this->Scene;
  return { this->Self->GetMTime(), vol->GetMTime(), vtkparc::TransferFunctionTime(scene),
    scene.Input ? scene.Input->GetMTime() : 0, scene.Scalars ? scene.Scalars->GetMTime() : 0,
    static_cast<vtkMTimeType>(reinterpret_cast<std::uintptr_t>(scene.Scalars)) };
}

//------------------------------------------------------------------------------
bool vtkParallelRayCastMapper::vtkInternals::PipelineReady(vtkRenderer* ren, vtkVolume* vol)
{
  vtkParallelRayCastMapper* self = this->Self;
  // A view-dependent cost model checks every frame whether to move slabs: a collective.
  if (!this->Protocol.IsSynchronized() || self->DisplayOnAllRanks || self->CostModel != CUBES ||
    !this->GatherProperty(vol).empty())
  {
    return false;
  }
  // Opaque geometry (rank 0 reads it) goes the synchronous way, which shares its depths.
  if (this->Rank == 0 && ren->GetNumberOfPropsRendered() > 0)
  {
    return false;
  }
  vtkAlgorithm* producer = self->GetInputAlgorithm();
  if (!producer)
  {
    return false;
  }
  // An upstream change re-executes here, and then the stamp differs. A piece the mapper
  // assembled is the producer's data while the producer is unchanged.
  if (this->HeldAssembled)
  {
    if (!this->HeldIsCurrent(producer))
    {
      return false;
    }
  }
  else
  {
    this->Producer.Watch(producer);
    this->UpdateProducer(producer, this->RequestExtent);
    if (!this->Producer.Problem().empty())
    {
      return false; // the synchronous path reads again, and every rank hears of the failure
    }
  }
  int whole[6] = { 0, -1, 0, -1, 0, -1 };
  vtkInformation* info = self->GetInputInformation();
  if (info && info->Has(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()))
  {
    info->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), whole);
  }
  if (this->HeldAssembled)
  {
    this->GatherHeld();
  }
  if (!std::equal(whole, whole + 6, this->Layout.WholeExtent.begin()) ||
    (!this->HeldAssembled && !this->GatherInput().empty()) ||
    !this->Protocol.Reusable(this->PipelineStamp(vol)))
  {
    return false;
  }
  vtkparc::SetWorldSpacing(vol, this->Scene);
  return this->PrepareView(ren, vol).empty();
}

//------------------------------------------------------------------------------
void vtkParallelRayCastMapper::vtkInternals::FinishPipelinedFrame(
  vtkRenderer* ren, vtkVolume* vol, const std::string& castProblem)
{
  vtkParallelRayCastMapper* self = this->Self;
  vtkparc::ControllerTransport& transport = this->TransportFor(self->Controller);
  self->LastFramePipelined = true;
  const auto stageStart = Clock::now();
  // Every rank is past the previous frame (they all sent this frame's key): its messages have
  // been received, and their buffers can go.
  transport.CompleteSends();
  const vtkparc::PipelineSchedule schedule =
    vtkparc::MakePipelineSchedule(this->LowerInFront(), this->EmptyPieces(), 0);
  vtkparc::CompositeStatistics cstats;
  std::string problem = castProblem;
  std::vector<float>& rgba = this->Image.RGBA;
  std::vector<float>& depth = this->Image.Depth;
  try
  {
    vtkparc::PipelineStep(transport, schedule, this->Width, this->Height, rgba, &depth,
      vtkparc::Tags::PipelineImage, cstats, this->CompositeScratch);
  }
  catch (const std::exception& e)
  {
    problem = std::string("Pipeline compositing failed: ") + e.what();
  }
  if (!problem.empty())
  {
    vtkErrorWithObjectMacro(self, << problem);
  }
  self->CompositeTime = Milliseconds(stageStart);
  self->CompositeWaitTime = 1e3 * cstats.TransportSeconds;
  self->BytesSent = cstats.BytesSent;
  vtkparc::RankStatistics mine = this->Statistics();
  mine.Failed = !problem.empty();
  if (this->Rank != 0)
  {
    const auto row = mine.ToRow();
    transport.PostDoubles(
      0, std::vector<double>(row.begin(), row.end()), vtkparc::Tags::PipelineStatistics);
    return; // on to the next frame; the image travels on without this rank
  }
  const auto finishStart = Clock::now();
  try
  {
    vtkparc::PipelineFinish(transport, schedule, this->Width, this->Height, rgba, &depth,
      vtkparc::Tags::PipelineImage, &cstats, this->CompositeScratch);
  }
  catch (const std::exception& e)
  {
    problem = std::string("Pipeline compositing failed: ") + e.what();
    mine.Failed = true;
    vtkErrorWithObjectMacro(self, << problem);
  }
  self->CompositeTime += Milliseconds(finishStart);
  self->CompositeWaitTime = 1e3 * cstats.TransportSeconds;
  mine.CompositeMs = self->CompositeTime;
  mine.CompositeWaitMs = self->CompositeWaitTime;
  std::vector<vtkparc::RankStatistics> ranks{ mine };
  bool failed = mine.Failed;
  for (int r = 1; r < this->Ranks; ++r)
  {
    double row[vtkparc::RankStatistics::RowSize];
    transport.ReceiveDoubles(
      r, row, vtkparc::RankStatistics::RowSize, vtkparc::Tags::PipelineStatistics);
    ranks.push_back(vtkparc::RankStatistics::FromRow(row));
    failed = failed || ranks.back().Failed;
  }
  this->SetRankStatistics(ranks);
  this->Image.Modified();
  if (failed)
  {
    this->Protocol.Invalidate();
    vtkErrorWithObjectMacro(
      self, << "A rank failed in the pipelined frame (see its error); nothing drawn.");
    return;
  }
  this->DisplayRenderedImage(ren, vol);
}

//------------------------------------------------------------------------------
vtkparc::RankStatistics vtkParallelRayCastMapper::vtkInternals::Statistics() const
{
  const vtkParallelRayCastMapper* self = this->Self;
  vtkparc::RankStatistics s;
  s.FirstSlab = this->Cuts[this->Rank];
  s.EndSlab = this->Cuts[this->Rank + 1];
  s.Cubes = static_cast<double>(self->NumberOfNonEmptyCubes);
  s.Rays = static_cast<double>(self->NumberOfRays);
  s.Samples = static_cast<double>(self->NumberOfSamples);
  s.RenderMs = self->ScanConversionTime + self->CastingTime;
  s.CompositeMs = self->CompositeTime;
  s.BytesSent = static_cast<double>(self->BytesSent);
  s.CompositeWaitMs = self->CompositeWaitTime;
  s.PredictedCost = self->PredictedCost;
  s.Rebalanced = self->LastFrameRebalanced;
  s.SlicesRead = static_cast<double>(self->RebalanceSlicesRead);
  s.BytesRead = static_cast<double>(self->RebalanceBytesRead);
  s.RebalanceMs = self->RebalanceTime;
  return s;
}

void vtkParallelRayCastMapper::vtkInternals::SetRankStatistics(
  const std::vector<vtkparc::RankStatistics>& ranks)
{
  // Only rank 0 holds the rows; elsewhere the table is empty.
  this->RankStatistics =
    this->Rank == 0 ? vtkparc::RankStatistics::MakeTable(ranks) : vtkSmartPointer<vtkTable>::New();
}

//------------------------------------------------------------------------------
// The image sample distances are clamped to [0.1, 100], with a warning when a value is.
namespace
{
double ClampImageSampleDistance(vtkObject* self, const char* name, double value)
{
  const double clamped = std::min(std::max(value, 0.1), 100.0);
  if (!(clamped == value))
  {
    vtkWarningWithObjectMacro(self, << name << " " << value << " is outside [0.1, 100]; using "
                                    << clamped
                                    << (value < 0.1 ? " (at most 100 rays per pixel)." : "."));
  }
  return clamped;
}
} // anonymous namespace

void vtkParallelRayCastMapper::SetImageSampleDistance(double value)
{
  value = ClampImageSampleDistance(this, "ImageSampleDistance", value);
  if (this->ImageSampleDistance != value)
  {
    this->ImageSampleDistance = value;
    this->Modified();
  }
}

void vtkParallelRayCastMapper::SetMinimumImageSampleDistance(double value)
{
  value = ClampImageSampleDistance(this, "MinimumImageSampleDistance", value);
  if (this->MinimumImageSampleDistance != value)
  {
    this->MinimumImageSampleDistance = value;
    this->Modified();
  }
}

void vtkParallelRayCastMapper::SetMaximumImageSampleDistance(double value)
{
  value = ClampImageSampleDistance(this, "MaximumImageSampleDistance", value);
  if (this->MaximumImageSampleDistance != value)
  {
    this->MaximumImageSampleDistance = value;
    this->Modified();
  }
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
  os << indent << "LockSampleDistanceToInputSpacing: " << this->LockSampleDistanceToInputSpacing
     << "\n";
  os << indent << "ReportProgress: " << this->ReportProgress << "\n";
  os << indent << "PARCLevel: " << this->PARCLevel << "\n";
  os << indent << "SkipEmptySpace: " << this->SkipEmptySpace << "\n";
  os << indent << "EarlyRayTermination: " << this->EarlyRayTermination << "\n";
  os << indent << "EarlyTerminationOpacity: " << this->EarlyTerminationOpacity << "\n";
  os << indent << "PreIntegration: " << this->PreIntegration << "\n";
  os << indent << "MaximumGradientMemory: " << this->MaximumGradientMemory << " MB (in use "
     << this->GradientMemory << " bytes)\n";
  os << indent << "UseReferenceIntegrator: " << this->UseReferenceIntegrator << "\n";
  os << indent << "ReferenceStep: " << this->ReferenceStep << "\n";
  os << indent << "Controller: " << this->Controller << "\n";
  os << indent << "CompositeMethod: " << this->GetCompositeMethodAsString() << "\n";
  os << indent << "PartitionMethod: " << this->GetPartitionMethodAsString() << "\n";
  os << indent << "CostModel: " << this->GetCostModelAsString() << "\n";
  os << indent << "TerminationImageSize: " << this->TerminationImageSize << "\n";
  os << indent << "RebalanceThreshold: " << this->RebalanceThreshold << "\n";
  os << indent << "RebalanceHorizon: " << this->RebalanceHorizon << "\n";
  os << indent << "RebalanceTime: " << this->RebalanceTime << " ms (waiting "
     << this->RebalanceWaitTime << " ms)\n";
  os << indent << "KeepHeldSlices: " << (this->KeepHeldSlices ? "On" : "Off") << "\n";
  os << indent << "LoadAllSparseBricks: " << (this->LoadAllSparseBricks ? "On" : "Off") << "\n";
  os << indent << "SlabAxis: " << this->SlabAxis << "\n";
  os << indent << "DisplayOnAllRanks: " << this->DisplayOnAllRanks << "\n";
  os << indent << "LastFramePipelined: " << this->LastFramePipelined << "\n";
  os << indent << "Last render: " << this->NumberOfRays << " rays, " << this->NumberOfSamples
     << " samples (" << this->NumberOfVisibleSamples << " visible), "
     << this->NumberOfEarlyTerminatedRays << " terminated early, " << this->NumberOfNonEmptyCubes
     << " non-empty cubes; ms: classify " << this->ClassificationTime << ", scan "
     << this->ScanConversionTime << ", cast " << this->CastingTime << ", display "
     << this->DisplayTime << ", composite " << this->CompositeTime << " (" << this->BytesSent
     << " bytes sent)\n";
}

//------------------------------------------------------------------------------
const char* vtkParallelRayCastMapper::GetCompositeMethodAsString() const
{
  switch (this->CompositeMethod)
  {
    case DIRECT_SEND:
      return "DirectSend";
    case PIPELINE:
      return "Pipeline";
    default:
      return "BinarySwap";
  }
}

const char* vtkParallelRayCastMapper::GetPartitionMethodAsString() const
{
  switch (this->PartitionMethod)
  {
    case NAIVE:
      return "Naive";
    case MIN_SQUARED_DEVIATION:
      return "MinSquaredDeviation";
    default:
      return "MinMax";
  }
}

const char* vtkParallelRayCastMapper::GetCostModelAsString() const
{
  switch (this->CostModel)
  {
    case VIEW:
      return "View";
    case MEASURED:
      return "Measured";
    case TERMINATION:
      return "Termination";
    case MEASURED_TERMINATION:
      return "MeasuredTermination";
    default:
      return "Cubes";
  }
}
