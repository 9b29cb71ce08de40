// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkParallelRayCastMapper
 * @brief   Software volume ray caster with PARC empty-space skipping.
 *
 * Used like VTK's other volume mappers: a vtkVolume with a vtkVolumeProperty (colour or gray
 * transfer function, scalar opacity, unit distance, gradient opacity, shading with
 * ambient/diffuse/specular, linear or nearest interpolation) in a vtkRenderer, parallel or
 * perspective cameras, the camera outside or inside the volume, any spacing, origin,
 * direction matrix and volume transform, one-component point scalars of any type.
 *
 * Per render it (1) scan-converts the boundary faces of the non-empty PARC cubes into a
 * front and a back distance per ray, (2) casts the rays between those bounds, sampling only
 * inside non-empty cubes (the cube lattice walked past empty ones, the cell mask dropping
 * transparent cells), front to back with opacity
 * correction and early termination, threaded with vtkSMPTools, and (3) draws the image into
 * the renderer's viewport, one texel per pixel (each ray goes through its pixel's centre), so
 * Render(), vtkWindowToImageFilter and regression tests work as with
 * vtkFixedPointVolumeRayCastMapper and a screenshot is the float image over what was drawn
 * before, rounded once. Opaque geometry already in the renderer ends the rays at its depth.
 *
 * Cubes are classified by the opacity table the casting looks up, so skipping never changes
 * the picture; the voxel pass (cube min/max) runs only when the input changes, the
 * classification only when the transfer function does, and nothing but the scan conversion
 * and the casting when only the camera moves.
 *
 * Clipping planes (AddClippingPlane, world coordinates; the side a normal points to is kept)
 * and cropping (CroppingOn with CroppingRegionPlanes in data coordinates) are honoured: each
 * ray's interval is clipped against them, exactly, before it is sampled. Cropping supports the
 * single subvolume (VTK_CROP_SUBVOLUME); other CroppingRegionFlags are refused with an error.
 *
 * Samples lie at t = k SampleDistance along each ray from its origin (the eye, or the eye's
 * plane for parallel projection): a lattice fixed in world space. See vtkPARCRayCaster.h for
 * the shading model.
 *
 * Parallel: with a vtkMultiProcessController of N > 1 processes (the global controller by
 * default, e.g. vtkMPIController under mpirun), every rank calls Render() on the same scene and
 * renders only its slab: the volume is cut into cube slabs along SlabAxis, the per-slab
 * non-empty cube counts are summed over the ranks and balanced with vtkSlabBalancer's
 * PartitionMethod, and each rank asks its input pipeline only for its slab's extent (plus one
 * sample of ghost overlap when gradients are needed), so a reader upstream reads only those
 * slices; a sparse source (vtkPARCOpenVDBReader) is asked for the bricks of that extent and
 * the cube ranges of the slab (vtkPARCSparseVolume), so a rank holds its slab's active data
 * only. The partial images are composited in visibility order (BinarySwap for any N,
 * DirectSend, or Pipeline, which overlaps frames of an orbit) onto rank 0, which draws the
 * result; the other ranks draw nothing. All ranks must render the same view and the same
 * picture (checked: camera, image size, volume matrix, mapper settings, clipping and cropping,
 * and a digest of the property and its transfer functions' nodes). All ranks
 * must agree on the input's whole extent; if any rank fails (bad input), all report an error
 * and none waits for the others.
 *
 * @sa vtkPARCCubeFilter vtkSlabBalancer vtkFixedPointVolumeRayCastMapper
 */
#ifndef vtkParallelRayCastMapper_h
#define vtkParallelRayCastMapper_h

#include "vtkPARCRenderingModule.h" // for export macro
#include "vtkVolumeMapper.h"

class vtkDoubleArray;
class vtkImageData;
class vtkMultiProcessController;
class vtkRenderer;
class vtkTable;
class vtkVolume;

class VTKPARCRENDERING_EXPORT vtkParallelRayCastMapper : public vtkVolumeMapper
{
public:
  static vtkParallelRayCastMapper* New();
  vtkTypeMacro(vtkParallelRayCastMapper, vtkVolumeMapper);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /**
   * Distance between samples along a ray, in world units. <= 0 (the default): half the
   * smallest voxel spacing in world units.
   */
  vtkSetMacro(SampleDistance, double);
  vtkGetMacro(SampleDistance, double);
  ///@}

  ///@{
  /**
   * Screen pixels per ray-cast pixel along each axis (1 = full resolution, 2 = a quarter of
   * the rays). Default 1.
   */
  /// Clamped to [0.1, 100], with a warning when the value is outside.
  virtual void SetImageSampleDistance(double value);
  vtkGetMacro(ImageSampleDistance, double);
  ///@}

  ///@{
  /// The smallest ImageSampleDistance AutoAdjustSampleDistances may choose. Default 1.
  /// Clamped to [0.1, 100], with a warning when the value is outside.
  virtual void SetMinimumImageSampleDistance(double value);
  vtkGetMacro(MinimumImageSampleDistance, double);
  ///@}

  ///@{
  /// The largest ImageSampleDistance AutoAdjustSampleDistances may choose. Default 10.
  /// Clamped to [0.1, 100], with a warning when the value is outside.
  virtual void SetMaximumImageSampleDistance(double value);
  vtkGetMacro(MaximumImageSampleDistance, double);
  ///@}

  ///@{
  /**
   * Vary ImageSampleDistance within [Minimum, Maximum] to meet the volume's allocated render
   * time (as VTK's ray-cast mappers do). Default off. Serial only: ranks adjusting from their
   * own times would disagree on the image size, so with several ranks it is ignored.
   */
  vtkSetMacro(AutoAdjustSampleDistances, bool);
  vtkGetMacro(AutoAdjustSampleDistances, bool);
  vtkBooleanMacro(AutoAdjustSampleDistances, bool);
  ///@}

  ///@{
  /**
   * Derive SampleDistance from the input spacing as vtkGPUVolumeRayCastMapper does: about
   * 1/200 of the average spacing for 8 voxels, growing with the cube root of the voxel count.
   * Default off.
   */
  vtkSetMacro(LockSampleDistanceToInputSpacing, bool);
  vtkGetMacro(LockSampleDistanceToInputSpacing, bool);
  vtkBooleanMacro(LockSampleDistanceToInputSpacing, bool);
  ///@}

  ///@{
  /// Invoke VolumeMapperRenderProgressEvent between stages. Default off.
  vtkSetMacro(ReportProgress, bool);
  vtkGetMacro(ReportProgress, bool);
  vtkBooleanMacro(ReportProgress, bool);
  ///@}

  ///@{
  /**
   * PARC lattice level (2^L cubes per axis); -1 (default) picks cubes of about 4 cells along
   * the longest axis. Over several ranks the default also thins the cubes along SlabAxis until
   * every rank has at least vtkparc::MinimumSlabsPerRank (8) slabs, where the axis has the
   * cells (a rank's work moves by whole slabs); a source that answers sparse keeps its cubes.
   */
  vtkSetClampMacro(PARCLevel, int, -1, 12);
  vtkGetMacro(PARCLevel, int);
  ///@}

  ///@{
  /// Skip empty space with the PARC bounds and the cube walk. Default on.
  vtkSetMacro(SkipEmptySpace, bool);
  vtkGetMacro(SkipEmptySpace, bool);
  vtkBooleanMacro(SkipEmptySpace, bool);
  ///@}

  ///@{
  /// Stop a ray once its accumulated opacity reaches EarlyTerminationOpacity. Default on.
  vtkSetMacro(EarlyRayTermination, bool);
  vtkGetMacro(EarlyRayTermination, bool);
  vtkBooleanMacro(EarlyRayTermination, bool);
  ///@}

  ///@{
  /**
   * The opacity at which EarlyRayTermination stops a ray. The default 0.999 bounds the colour
   * that termination drops to 1/1000 per channel.
   */
  vtkSetClampMacro(EarlyTerminationOpacity, double, 0.0, 1.0);
  vtkGetMacro(EarlyTerminationOpacity, double);
  ///@}

  ///@{
  /**
   * Pre-integrated classification (Engel, Kraus, Ertl 2001). Off (the default), each sample
   * is classified and holds for one step. On, each segment between consecutive samples gets
   * the colour and opacity of the scalar's path between them integrated through the transfer
   * functions, with the step's opacity correction and self-attenuation: two linear ramps
   * through a midpoint estimated from the last three samples, looked up in a table over
   * (front, back) scalar pairs that is rebuilt when the transfer functions or the step change
   * (at most 512 x 512 entries, bilinear; 15 ms for 8-bit data, up to 0.15 s for float data).
   * Thin features of the transfer function (narrow peaks, steep ramps) then no longer fall
   * between samples, so with such functions a coarse SampleDistance stays accurate; where the
   * functions are smooth, the error at a coarse step is the data's own (how the scalar varies
   * between samples), which pre-integration does not remove (Benchmarks/bench_preintegration.py
   * has the figures). Shading: a segment's colour is shaded with the mean of the gradients at
   * its two ends, and gradient opacity scales its opacity per unit distance by the gradient
   * opacity of that mean before the step correction, as for a sample. Skipping stays exact;
   * under MPI each segment is integrated by the rank of its back sample, which reads a ghost
   * layer two steps deep for the samples before it. The cell mask (the second skipping level)
   * is not used: it clears cells per sample, not along a segment. Default off.
   */
  vtkSetMacro(PreIntegration, bool);
  vtkGetMacro(PreIntegration, bool);
  vtkBooleanMacro(PreIntegration, bool);
  ///@}

  ///@{
  /**
   * Shading and gradient opacity need the gradient at each visible sample. Up to this many
   * megabytes (per rank) the mapper keeps a per-voxel gradient table of the input piece: 12
   * bytes per voxel, or for 8-bit data 4 (its differences packed into one word) where 12
   * would exceed 32 MB (beyond a cache, where packed words sample faster) or this limit.
   * Beyond the limit (and at 0) it computes the gradients at the samples from the voxels:
   * no memory per voxel, and about 2.3 times the casting work per shaded sample (CT head,
   * 512^2). All three give the same bits. 16-bit integer data whose whole volume would take
   * more than the limit at 12 bytes per voxel and not at 4 is stored packed too (4 bytes per
   * voxel), each voxel's three differences sharing an exponent: exact where they are small
   * (up to 255), elsewhere within 1/255 of the voxel's largest (CT head: normals within 0.35
   * degrees), so close to the other forms' pictures but not their bits. That choice is made
   * on the whole volume, so every rank and a serial render make the same. Default 1024.
   */
  vtkSetClampMacro(MaximumGradientMemory, double, 0.0, VTK_DOUBLE_MAX);
  vtkGetMacro(MaximumGradientMemory, double);
  ///@}

  /// Bytes of per-voxel gradients the last render kept (0: computed at the samples, or none).
  vtkGetMacro(GradientMemory, vtkIdType);

  ///@{
  /**
   * Render with the reference integrator instead (double precision, steps of ReferenceStep
   * voxels, exact transfer functions, no skipping or termination): for accuracy studies;
   * orders of magnitude slower. Default off.
   */
  vtkSetMacro(UseReferenceIntegrator, bool);
  vtkGetMacro(UseReferenceIntegrator, bool);
  vtkBooleanMacro(UseReferenceIntegrator, bool);
  ///@}

  ///@{
  /// The reference integrator's step, in units of the smallest voxel spacing. Default 1/16.
  vtkSetClampMacro(ReferenceStep, double, 1e-3, 1.0);
  vtkGetMacro(ReferenceStep, double);
  ///@}

  ///@{
  /// Controller of the ranks; default: the global controller. Serial with one process or none.
  void SetController(vtkMultiProcessController* controller);
  vtkGetObjectMacro(Controller, vtkMultiProcessController);
  ///@}

  enum CompositeMethods
  {
    BINARY_SWAP = 0,
    DIRECT_SEND = 1,
    PIPELINE = 2
  };

  ///@{
  /**
   * How partial images are composited across ranks. Default BINARY_SWAP.
   *
   * PIPELINE passes the image from the back piece to the front one and on to rank 0. Over a
   * sequence of frames in which only the camera moves (an orbit), the ranks then skip every
   * collective: each frame starts with an exchange of a small key (camera, image size,
   * settings) posted before the rank casts and checked after, so a rank near the back of the
   * chain goes on to cast frame k + 1 while frame k is still being composited in front of it.
   * Any change to the data, transfer functions or mapper, opaque geometry in the scene, or a
   * controller that is not a vtkMPIController makes that frame synchronous again (the same
   * chain, after the usual checks). Rank 0 always shows the frame it was asked for.
   */
  vtkSetClampMacro(CompositeMethod, int, BINARY_SWAP, PIPELINE);
  vtkGetMacro(CompositeMethod, int);
  void SetCompositeMethodToBinarySwap() { this->SetCompositeMethod(BINARY_SWAP); }
  void SetCompositeMethodToDirectSend() { this->SetCompositeMethod(DIRECT_SEND); }
  void SetCompositeMethodToPipeline() { this->SetCompositeMethod(PIPELINE); }
  const char* GetCompositeMethodAsString() const;
  ///@}

  /// Whether the last frame went through the pipeline without any collective (see PIPELINE).
  vtkGetMacro(LastFramePipelined, bool);

  ///@{
  /**
   * With several ranks, send the composited image (and depth) from rank 0 to every rank, and
   * draw it in every rank's window. Default off: only rank 0 draws. A collective: pipelined
   * frames are synchronous while it is on.
   */
  vtkSetMacro(DisplayOnAllRanks, bool);
  vtkGetMacro(DisplayOnAllRanks, bool);
  vtkBooleanMacro(DisplayOnAllRanks, bool);
  ///@}

  /// The slab partitions, as vtkSlabBalancer's methods (the same values).
  enum PartitionMethods
  {
    NAIVE = 0,
    MIN_MAX = 1,
    MIN_SQUARED_DEVIATION = 2
  };

  ///@{
  /**
   * How slabs are assigned to ranks: NAIVE (equal slab counts), MIN_MAX (default: the least
   * largest per-rank count of non-empty cubes) or MIN_SQUARED_DEVIATION.
   */
  vtkSetClampMacro(PartitionMethod, int, NAIVE, MIN_SQUARED_DEVIATION);
  vtkGetMacro(PartitionMethod, int);
  void SetPartitionMethodToNaive() { this->SetPartitionMethod(NAIVE); }
  void SetPartitionMethodToMinMax() { this->SetPartitionMethod(MIN_MAX); }
  void SetPartitionMethodToMinSquaredDeviation()
  {
    this->SetPartitionMethod(MIN_SQUARED_DEVIATION);
  }
  const char* GetPartitionMethodAsString() const;
  ///@}

  /// What a slab costs when the slabs are balanced over the ranks.
  enum CostModels
  {
    CUBES = 0,
    VIEW = 1,
    MEASURED = 2,
    TERMINATION = 3,
    MEASURED_TERMINATION = 4
  };

  ///@{
  /**
   * The per-slab cost the partition balances. CUBES (default): non-empty PARC cubes, balanced
   * when the data, transfer function or partition method change. VIEW: the samples the
   * current view takes in each slab, estimated before casting from the projected area and
   * depth of each rank's non-empty cubes (vtkPARCViewCost.h), summed over the ranks. MEASURED: the
   * samples each rank really took in the last frame (early termination included), carried to
   * the current view by the estimate (each rank's slabs scaled by its measured over its
   * estimated samples); the first frame uses VIEW. Where the cubes are balanced anew (the first
   * frame, a transfer function change), VIEW and MEASURED partition the estimated samples of
   * the frame's view instead; after that they are evaluated every frame, and the slabs move
   * only as RebalanceThreshold and RebalanceHorizon allow. Such frames are never pipelined
   * (the check is a collective). TERMINATION: VIEW with early ray termination: per slab and
   * coarse pixel the estimated samples and the optical depth of each rank's cubes (from the
   * scalar opacity of their voxels, computed when they are classified), exchanged among the
   * ranks, and every piece's rays started transparent at its front and stopped at
   * EarlyTerminationOpacity (vtkPARCViewCost.h: SlabImages); the partition is chosen for those
   * costs, which depend on it (PartitionTerminated; the ranks share its walks, each walking
   * every N-th coarse pixel, and is sent only those pixels' values; the per-slab sums are
   * added up in rank order). MEASURED_TERMINATION:
   * TERMINATION with MEASURED's correction, each rank's slabs scaled by the samples its cast took
   * in the last frame over the estimate of the piece it cast, also when that frame moved the slabs
   * (the piece's estimate is taken after the move). The first balance of a transfer function is
   * VIEW's for both.
   */
  vtkSetClampMacro(CostModel, int, CUBES, MEASURED_TERMINATION);
  vtkGetMacro(CostModel, int);
  void SetCostModelToCubes() { this->SetCostModel(CUBES); }
  void SetCostModelToView() { this->SetCostModel(VIEW); }
  void SetCostModelToMeasured() { this->SetCostModel(MEASURED); }
  void SetCostModelToTermination() { this->SetCostModel(TERMINATION); }
  void SetCostModelToMeasuredTermination() { this->SetCostModel(MEASURED_TERMINATION); }
  const char* GetCostModelAsString() const;
  ///@}

  ///@{
  /**
   * With TERMINATION, the width and height of the coarse image the slabs' samples and optical
   * depths are estimated over (default 32; at most the image's): finer follows the opacity
   * better, at the price of a larger exchange per frame (slabs x size^2 x 7 floats).
   */
  vtkSetClampMacro(TerminationImageSize, int, 1, 1024);
  vtkGetMacro(TerminationImageSize, int);
  ///@}

  ///@{
  /**
   * With VIEW or MEASURED, hysteresis: re-partition only when the largest piece cost would
   * drop by more than this fraction (default 0.05), and when the casting time that saves over
   * RebalanceHorizon frames (default 4) exceeds the time of reading the new slices (both
   * rates measured on earlier frames, the largest over the ranks; before they are known the
   * threshold alone decides).
   */
  vtkSetClampMacro(RebalanceThreshold, double, 0.0, 1.0);
  vtkGetMacro(RebalanceThreshold, double);
  vtkSetClampMacro(RebalanceHorizon, double, 0.0, 1e6);
  vtkGetMacro(RebalanceHorizon, double);
  ///@}

  ///@{
  /**
   * When a rank's slab range changes (a re-balance), keep what it holds (default on): the
   * slices both ranges share are copied, only the others are read from the input (one extent
   * request per end that grew), and the cube ranges, gradients and cell mask of the shared
   * slabs carry over; the result is bitwise that of reading the piece anew. Off: the new piece
   * is read whole and everything derived from it computed again (for an input whose every
   * extent request costs a whole execution upstream). A sparse input (vtkPARCSparseVolume,
   * e.g. vtkPARCOpenVDBReader's) is always read whole: its bricks and cube ranges are the
   * source's, per piece.
   */
  vtkSetMacro(KeepHeldSlices, bool);
  vtkGetMacro(KeepHeldSlices, bool);
  vtkBooleanMacro(KeepHeldSlices, bool);
  ///@}

  ///@{
  /**
   * Of a sparse input (vtkPARCOpenVDBReader's bricks), load the bricks of every varying cube
   * (on), or only of the cubes the classification makes visible (off, the default): memory then
   * grows with the visible active data, and a transfer-function edit that makes other cubes
   * visible reads the input again, asking for those cubes and the ones it holds (narrowing edits,
   * going back to an earlier function, or a second mapper of the same reader with another
   * function then read nothing). The first frame
   * reads the cube ranges, classifies and then asks for its bricks (the reader keeps the tree
   * between the two, so the file is read once). A gradient opacity needs the largest gradient of
   * the whole volume, so with one every brick is loaded whatever this says. Either way the bricks
   * have an apron of one sample only when gradients are computed (shading or a gradient
   * opacity): switching shading on reads the input again. Dense inputs ignore it.
   */
  vtkSetMacro(LoadAllSparseBricks, bool);
  vtkGetMacro(LoadAllSparseBricks, bool);
  vtkBooleanMacro(LoadAllSparseBricks, bool);
  ///@}

  /// Whether the last parallel frame moved slabs for its view cost (VIEW or MEASURED).
  vtkGetMacro(LastFrameRebalanced, bool);
  /// Slices (sample planes along SlabAxis) this rank read in the last frame's re-balance.
  vtkGetMacro(RebalanceSlicesRead, vtkIdType);
  /// Bytes of those slices.
  vtkGetMacro(RebalanceBytesRead, vtkIdType);
  /// Milliseconds of the last frame's view-cost stage: estimate, decision and data movement.
  vtkGetMacro(RebalanceTime, double);
  /**
   * The part of RebalanceTime this rank spent in the stage's collectives (its one reduction,
   * and a move's agreement), waiting for the other ranks included: RebalanceTime less this is
   * its own work (the estimate, the decision and moving its piece).
   */
  vtkGetMacro(RebalanceWaitTime, double);
  /// This rank's predicted cost (its slabs' summed cost under CostModel) in the last frame.
  vtkGetMacro(PredictedCost, double);

  ///@{
  /// Axis the volume is cut into slabs along (0, 1, 2). Default 2 (z).
  vtkSetClampMacro(SlabAxis, int, 0, 2);
  vtkGetMacro(SlabAxis, int);
  ///@}

  /// This rank's slab piece (samples, whole-extent indices) in the last parallel render.
  void GetPieceExtent(int extent[6]) const;

  /**
   * On rank 0 after a parallel render: one row per rank with "Rank", "FirstSlab", "EndSlab",
   * "Cubes", "Rays", "Samples", "RenderMs", "CompositeMs", "BytesSent", "CompositeWaitMs"
   * (the part of CompositeMs spent waiting for other ranks' messages), "PredictedCost" (its
   * slabs' cost under CostModel: cubes, or estimated samples, to set against "Samples"),
   * "Rebalanced", "SlicesRead", "BytesRead", "RebalanceMs". Empty elsewhere.
   */
  vtkTable* GetRankStatistics();

  /**
   * After a parallel render, on every rank: the cost of each slab along SlabAxis that the
   * last balance partitioned (non-empty PARC cubes of the whole-extent lattice, summed over
   * the ranks; with VIEW or MEASURED the last frame's view costs), one value per slab; a
   * vtkSlabBalancer given them (SetSlabCosts) computes the same partition. Each rank's "Cubes" in
   * GetRankStatistics() is the sum over its slabs [FirstSlab, EndSlab): the cubes it skips with are
   * the cubes it was balanced on. Empty before the first balance and serially.
   */
  vtkDoubleArray* GetSlabCosts();

  /**
   * The float image of the last render: point arrays "RGBA" (premultiplied, 4 components) and
   * "Depth" (world distance to the first visible sample along each ray; +inf where none), at
   * ray-cast resolution. Owned by the mapper; nullptr before the first render. In parallel,
   * rank 0's is the composited image (depth: the nearest over all pieces).
   */
  vtkImageData* GetLastImage();

  /// Rays of the last render that reached the volume (this rank's piece in parallel).
  vtkGetMacro(NumberOfRays, vtkIdType);
  /// Samples the last render interpolated.
  vtkGetMacro(NumberOfSamples, vtkIdType);
  /**
   * Sample positions the last render's rays visited inside non-empty PARC cubes: the samples
   * it interpolated plus those the cell mask (the second skipping level, inside each
   * non-empty cube) dropped without reading the volume.
   */
  vtkGetMacro(NumberOfSamplePositions, vtkIdType);
  /// Samples of the last render with opacity > 0.
  vtkGetMacro(NumberOfVisibleSamples, vtkIdType);
  /// Rays of the last render stopped by EarlyRayTermination.
  vtkGetMacro(NumberOfEarlyTerminatedRays, vtkIdType);
  /// Non-empty PARC cubes the last classification found (this rank's piece in parallel).
  vtkGetMacro(NumberOfNonEmptyCubes, vtkIdType);
  /// Milliseconds the last render spent on cube ranges, gradients and classification.
  vtkGetMacro(ClassificationTime, double);
  /// Milliseconds the last render spent on scan conversion (and the sample window).
  vtkGetMacro(ScanConversionTime, double);
  /// Milliseconds the last render spent casting rays.
  vtkGetMacro(CastingTime, double);
  /// Milliseconds the last render spent drawing the image.
  vtkGetMacro(DisplayTime, double);
  /// Milliseconds the last render spent compositing across ranks.
  vtkGetMacro(CompositeTime, double);
  /// The part of CompositeTime spent in message exchanges (waiting for other ranks, copying).
  vtkGetMacro(CompositeWaitTime, double);
  /// Bytes this rank's compositing sent in the last render.
  vtkGetMacro(BytesSent, vtkIdType);
  /// The sample distance the last render used (world units).
  vtkGetMacro(SampleDistanceInUse, double);

  void Render(vtkRenderer* ren, vtkVolume* vol) override;
  void ReleaseGraphicsResources(vtkWindow*) override;

  ///@{
  /**
   * With several ranks, the bounds of the whole volume (from the pipeline's whole extent), not
   * of this rank's piece: every rank then culls, resets cameras and clipping ranges alike, and
   * reaches Render() together.
   */
  double* GetBounds() VTK_SIZEHINT(6) override;
  void GetBounds(double bounds[6]) override { this->vtkAbstractMapper3D::GetBounds(bounds); }
  ///@}

protected:
  vtkParallelRayCastMapper();
  ~vtkParallelRayCastMapper() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  /// In parallel, asks the input for this rank's piece (plus ghosts) as one exact extent.
  vtkTypeBool ProcessRequest(
    vtkInformation* request, vtkInformationVector** inInfo, vtkInformationVector* outInfo) override;

  double SampleDistance = -1;
  double ImageSampleDistance = 1;
  double MinimumImageSampleDistance = 1;
  double MaximumImageSampleDistance = 10;
  bool AutoAdjustSampleDistances = false;
  bool LockSampleDistanceToInputSpacing = false;
  bool ReportProgress = false;
  int PARCLevel = -1;
  bool SkipEmptySpace = true;
  bool EarlyRayTermination = true;
  double EarlyTerminationOpacity = 0.999;
  int TerminationImageSize = 32;
  bool PreIntegration = false;
  double MaximumGradientMemory = 1024;
  vtkIdType GradientMemory = 0;
  bool UseReferenceIntegrator = false;
  double ReferenceStep = 1.0 / 16;
  vtkMultiProcessController* Controller = nullptr;
  int CompositeMethod = BINARY_SWAP;
  int PartitionMethod = MIN_MAX;
  int CostModel = CUBES;
  double RebalanceThreshold = 0.05;
  double RebalanceHorizon = 4;
  bool KeepHeldSlices = true;
  bool LoadAllSparseBricks = false;
  bool LastFrameRebalanced = false;
  vtkIdType RebalanceSlicesRead = 0;
  vtkIdType RebalanceBytesRead = 0;
  double RebalanceTime = 0;
  double RebalanceWaitTime = 0;
  double PredictedCost = 0;
  int SlabAxis = 2;

  vtkIdType NumberOfRays = 0;
  vtkIdType NumberOfSamples = 0;
  vtkIdType NumberOfVisibleSamples = 0;
  vtkIdType NumberOfSamplePositions = 0;
  vtkIdType NumberOfEarlyTerminatedRays = 0;
  vtkIdType NumberOfNonEmptyCubes = 0;
  double ClassificationTime = 0;
  double ScanConversionTime = 0;
  double CastingTime = 0;
  double DisplayTime = 0;
  double CompositeTime = 0;
  double CompositeWaitTime = 0;
  vtkIdType BytesSent = 0;
  double SampleDistanceInUse = 0;
  bool LastFramePipelined = false;
  bool DisplayOnAllRanks = false;

private:
  vtkParallelRayCastMapper(const vtkParallelRayCastMapper&) = delete;
  void operator=(const vtkParallelRayCastMapper&) = delete;

  // The state a render keeps between frames, and Render()'s stages (vtkParallelRayCastMapper.cxx).
  class vtkInternals;
  vtkInternals* Internals;
};

#endif
