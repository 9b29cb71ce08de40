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
 * front and a back distance per ray, (2) casts the rays between those bounds, walking the
 * cube lattice and sampling only inside non-empty cubes, front to back with opacity
 * correction and early termination, threaded with vtkSMPTools, and (3) draws the image through
 * vtkRayCastImageDisplayHelper, so Render(), vtkWindowToImageFilter and regression tests work
 * as with vtkFixedPointVolumeRayCastMapper. Opaque geometry already in the renderer ends the
 * rays at its depth.
 *
 * Cubes are classified by the opacity table the casting looks up, so skipping never changes
 * the picture; the voxel pass (cube min/max) runs only when the input changes, the
 * classification only when the transfer function does, and nothing but the scan conversion
 * and the casting when only the camera moves.
 *
 * Samples lie at t = k SampleDistance along each ray from its origin (the eye, or the eye's
 * plane for parallel projection): a lattice fixed in world space. See vtkPARCRayCaster.h for
 * the shading model.
 *
 * @sa vtkPARCCubeFilter vtkFixedPointVolumeRayCastMapper
 */
#ifndef vtkParallelRayCastMapper_h
#define vtkParallelRayCastMapper_h

#include "vtkPARCRenderingModule.h" // for export macro
#include "vtkVolumeMapper.h"

class vtkImageData;
class vtkRenderer;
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
   * Ray-cast image pixels per screen pixel along each axis (1 = full resolution). Default 1.
   */
  vtkSetClampMacro(ImageSampleDistance, double, 0.1, 100.0);
  vtkGetMacro(ImageSampleDistance, double);
  vtkSetClampMacro(MinimumImageSampleDistance, double, 0.1, 100.0);
  vtkGetMacro(MinimumImageSampleDistance, double);
  vtkSetClampMacro(MaximumImageSampleDistance, double, 0.1, 100.0);
  vtkGetMacro(MaximumImageSampleDistance, double);
  ///@}

  ///@{
  /**
   * Vary ImageSampleDistance within [Minimum, Maximum] to meet the volume's allocated render
   * time (as VTK's ray-cast mappers do). Default off.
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
   * the longest axis.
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
  /**
   * Stop a ray once its accumulated opacity reaches EarlyTerminationOpacity. The default
   * 0.999 bounds the colour that termination drops to 1/1000 per channel.
   */
  vtkSetMacro(EarlyRayTermination, bool);
  vtkGetMacro(EarlyRayTermination, bool);
  vtkBooleanMacro(EarlyRayTermination, bool);
  vtkSetClampMacro(EarlyTerminationOpacity, double, 0.0, 1.0);
  vtkGetMacro(EarlyTerminationOpacity, double);
  ///@}

  ///@{
  /**
   * Render with the reference integrator instead (double precision, steps of
   * ReferenceStep voxels, exact transfer functions, no skipping or termination): for
   * accuracy studies; orders of magnitude slower. Default off, step 1/16.
   */
  vtkSetMacro(UseReferenceIntegrator, bool);
  vtkGetMacro(UseReferenceIntegrator, bool);
  vtkBooleanMacro(UseReferenceIntegrator, bool);
  vtkSetClampMacro(ReferenceStep, double, 1e-3, 1.0);
  vtkGetMacro(ReferenceStep, double);
  ///@}

  /**
   * The float image of the last render: point arrays "RGBA" (premultiplied, 4 components) and
   * "Depth" (world distance to the first visible sample along each ray; +inf where none), at
   * ray-cast resolution. Owned by the mapper; nullptr before the first render.
   */
  vtkImageData* GetLastImage();

  ///@{
  /// Counters of the last render.
  vtkGetMacro(NumberOfRays, vtkIdType);
  vtkGetMacro(NumberOfSamples, vtkIdType);
  vtkGetMacro(NumberOfVisibleSamples, vtkIdType);
  vtkGetMacro(NumberOfEarlyTerminatedRays, vtkIdType);
  vtkGetMacro(NumberOfNonEmptyCubes, vtkIdType);
  /// Milliseconds of the last render's stages.
  vtkGetMacro(ClassificationTime, double);
  vtkGetMacro(ScanConversionTime, double);
  vtkGetMacro(CastingTime, double);
  vtkGetMacro(DisplayTime, double);
  /// The sample distance the last render used (world units).
  vtkGetMacro(SampleDistanceInUse, double);
  ///@}

  void Render(vtkRenderer* ren, vtkVolume* vol) override;
  void ReleaseGraphicsResources(vtkWindow*) override;

protected:
  vtkParallelRayCastMapper();
  ~vtkParallelRayCastMapper() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;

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
  bool UseReferenceIntegrator = false;
  double ReferenceStep = 1.0 / 16;

  vtkIdType NumberOfRays = 0;
  vtkIdType NumberOfSamples = 0;
  vtkIdType NumberOfVisibleSamples = 0;
  vtkIdType NumberOfEarlyTerminatedRays = 0;
  vtkIdType NumberOfNonEmptyCubes = 0;
  double ClassificationTime = 0;
  double ScanConversionTime = 0;
  double CastingTime = 0;
  double DisplayTime = 0;
  double SampleDistanceInUse = 0;

private:
  vtkParallelRayCastMapper(const vtkParallelRayCastMapper&) = delete;
  void operator=(const vtkParallelRayCastMapper&) = delete;

  class vtkInternals;
  vtkInternals* Internals;
};

#endif
