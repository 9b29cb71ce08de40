// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   vtkPARCRayCaster.h
 * @brief  The PARC ray caster in plain C++: ray geometry, scan-converted ray bounds, the fast
 *         front-to-back integrator, and an independent reference integrator.
 *
 * Everything works in the volume's continuous index space (sample (i, j, k) at (i, j, k)),
 * while ray parameters t are world distances from the ray origin: the eye for perspective
 * cameras, the plane through the eye perpendicular to the view direction for parallel ones.
 * Samples are taken at t = k * SampleDistance for integer k, so every ray's samples form a
 * lattice fixed in world space: a ray entering the volume (or a piece of it) anywhere hits the
 * same sample positions, and skipping empty space never moves a sample.
 *
 * Skipping is exact: a cube is empty only when its sample range misses the support of the
 * opacity table as it is looked up (vtkparc::OpacitySupport::FromTable), and a trilinear (or
 * nearest) sample inside a cube never leaves that range, so every skipped sample has zero
 * opacity. Rays are bounded first by the front/back depth of the scan-converted boundary faces
 * of the non-empty cubes, then walk the cube lattice (3D DDA) inside those bounds, sampling only
 * in non-empty cubes.
 *
 * Nothing here includes VTK except vtkSMPTools (threads over image rows; every pixel is
 * computed by one thread alone, so images are bitwise identical for any thread count).
 */
#ifndef vtkPARCRayCaster_h
#define vtkPARCRayCaster_h

#include "vtkPARCRenderingModule.h" // for export macro

#include "vtkPARCCubeGrid.h" // for CubeLattice

#include <array>
#include <cstdint>
#include <functional>
#include <vector>

namespace vtkparc
{
/// Row-major 4x4 matrix.
using Matrix4 = std::array<double, 16>;

/**
 * How pixels become rays. Pixel (i, j) of a Width x Height image is the ray through normalized
 * device coordinates (2 (X0 + i + 0.5) / ViewportWidth - 1, 2 (Y0 + j + 0.5) / ViewportHeight - 1)
 * (pixel centres; the image may be a sub-rectangle at (X0, Y0) of a larger viewport), or, with
 * EdgeToEdge, through (2 i / (ViewportWidth - 1) - 1, ...): the first and last pixels on the
 * viewport's edges. The latter is where vtkRayCastImageDisplayHelper draws texel centres when it
 * stretches an image over the viewport, so a displayed image shows each ray where it was cast.
 */
struct VTKPARCRENDERING_EXPORT RayGeometry
{
  Matrix4 WorldFromNDC{};  ///< inverse of the camera's composite projection
  Matrix4 IndexFromWorld{}; ///< world -> continuous sample index (affine)
  std::array<double, 3> Eye{ { 0, 0, 0 } };
  std::array<double, 3> ViewDirection{ { 0, 0, -1 } };
  bool Perspective = true;
  bool EdgeToEdge = false;
  int ViewportWidth = 1, ViewportHeight = 1;
  int X0 = 0, Y0 = 0, Width = 1, Height = 1;

  /// Normalized device coordinates of pixel (i, j), and back (continuous pixel coordinates).
  void PixelToNDC(double i, double j, double& x, double& y) const;
  void NDCToPixel(double x, double y, double& i, double& j) const;
  /// World-space ray through pixel (i, j): origin and unit direction (double precision).
  void WorldRay(int i, int j, double origin[3], double direction[3]) const;
  /// The same ray in index space: position(t) = origin + t * direction, t in world units.
  void IndexRay(int i, int j, double origin[3], double direction[3]) const;
  /// World distance along pixel (i, j)'s ray to window depth z in [0, 1] (z-buffer value).
  double DepthToDistance(int i, int j, double z) const;
  /// Project a continuous index point to image pixel coordinates; false if behind the eye.
  bool ProjectIndexPoint(const double p[3], double& x, double& y) const;

  /// Derived by Prepare(): the projection of index space, and every pixel's index-space ray
  /// (origin and direction, 3 floats each), which scan conversion and casting share.
  Matrix4 NDCFromIndex{};
  std::vector<float> Origins, Directions;
  void Prepare();
};

/// Transfer functions as tables over [ScalarMin, ScalarMax], looked up with linear interpolation.
struct VTKPARCRENDERING_EXPORT ClassificationTables
{
  double ScalarMin = 0, ScalarMax = 1;
  int Size = 0;
  std::vector<float> Opacity;       ///< raw scalar opacity, Size entries
  std::vector<float> CorrectedOpacity; ///< 1 - (1 - a)^(dt / unit), for the current step
  std::vector<float> Color;         ///< RGB, 3 * Size entries
  // Gradient opacity over [0, GradientMax]; empty = off.
  std::vector<float> GradientOpacity;
  double GradientMax = 1;

  /// Fill CorrectedOpacity for a step of `step` world units and a unit distance `unit`.
  void CorrectForStep(double step, double unit);
};

/**
 * Phong shading of the gradient normal, two-sided: colour * (ambient + diffuse |N.L|) +
 * specular |N.H|^power, with N the normalised gradient, L the direction to the (first)
 * light and H the half vector between L and the direction to the eye, all in the data frame
 * (index axes scaled by the spacing). Where the gradient vanishes there is no normal and the
 * sample gets colour * (ambient + diffuse), no highlight.
 */
struct VTKPARCRENDERING_EXPORT ShadingParameters
{
  bool Enabled = false;
  double Ambient = 0.1, Diffuse = 0.7, Specular = 0.2, SpecularPower = 10;
  std::array<double, 3> LightDirection{ { 0, 0, 1 } }; ///< unit, data frame, towards the light
  std::array<double, 3> LightColor{ { 1, 1, 1 } };     ///< colour times intensity
};

/// A volume of samples in memory (VTK layout, x fastest) and how to read it.
template <typename T>
struct VolumeSamples
{
  const T* Data = nullptr;
  std::array<int, 3> Dims{ { 1, 1, 1 } };
  std::array<double, 3> Spacing{ { 1, 1, 1 } };
  /// Per-voxel gradient in the data frame (3 floats, world units), or null: needed for
  /// shading and gradient opacity.
  const float* Gradient = nullptr;
  bool Linear = true; ///< trilinear, else nearest
};

struct VTKPARCRENDERING_EXPORT CastOptions
{
  double SampleDistance = 1.0; ///< world units
  /// Stop a ray once its opacity reaches this; 1 - this bounds the error per channel.
  double EarlyTerminationOpacity = 0.999;
  bool SkipEmptySpace = true;  ///< use the PARC bounds and the cube walk
  bool EarlyTermination = true;
  /// Index-space box to sample in (inclusive); defaults to the whole volume when empty.
  std::array<double, 6> Bounds{ { 0, -1, 0, -1, 0, -1 } };
  /**
   * Optional, 2 per pixel: the sample indices [first, end) this caster owns along each ray.
   * Pieces of a volume that share a plane compute these from the same world rays and plane,
   * so every sample on the plane is taken by exactly one of them.
   */
  const std::int64_t* SampleWindow = nullptr;
};

struct VTKPARCRENDERING_EXPORT CastStatistics
{
  std::int64_t Rays = 0;        ///< rays that reached the volume
  std::int64_t Samples = 0;     ///< samples interpolated
  std::int64_t VisibleSamples = 0; ///< samples with opacity > 0
  std::int64_t EarlyTerminated = 0;
};

/// Per-pixel [front, back] world distances from the scan-converted non-empty cubes.
struct VTKPARCRENDERING_EXPORT RayBounds
{
  int Width = 0, Height = 0;
  std::vector<float> Front, Back; ///< Front > Back: the ray meets no non-empty cube
  /// Bounding rectangle of pixels with a non-empty span: [x0, x1) x [y0, y1).
  int X0 = 0, X1 = 0, Y0 = 0, Y1 = 0;
};

/// The occupancy of the cube lattice: what the ray walk consults.
struct VTKPARCRENDERING_EXPORT Occupancy
{
  CubeLattice Lattice;
  std::vector<std::uint8_t> NonEmpty;
  /// Boundary faces of the non-empty cubes: (cube index, face 0..5 as -x,+x,-y,+y,-z,+z).
  std::vector<std::pair<std::int64_t, int>> Faces;
  /// Recompute Faces from NonEmpty.
  void BuildFaces();
};

/**
 * Scan-convert the boundary faces into per-pixel front/back distances. Pixels are covered
 * conservatively (edges widened by a small epsilon), and the distance at a covered pixel is the
 * exact intersection of its ray with the face's plane, so no ray is ever clipped short. Faces
 * are clipped to the half space in front of a perspective eye; an eye in or next to a
 * non-empty cube starts every ray at distance 0.
 */
VTKPARCRENDERING_EXPORT void ScanConvert(const Occupancy& occupancy, const RayGeometry& geometry, RayBounds& bounds);

/**
 * Cast every ray of `geometry` front to back. `rgba` gets premultiplied float colour (4 per
 * pixel), `depth` the distance of the first sample with opacity > 0 (+inf where none).
 * `maxDistance` (optional, per pixel) ends rays at opaque geometry. `bounds` may be null when
 * skipping is off.
 */
template <typename T>
void CastRays(const VolumeSamples<T>& volume, const ClassificationTables& tables,
  const ShadingParameters& shading, const Occupancy& occupancy, const RayBounds* bounds,
  const RayGeometry& geometry, const CastOptions& options, const float* maxDistance,
  std::vector<float>& rgba, std::vector<float>& depth, CastStatistics& statistics);

/**
 * The reference integrator, independent of the fast path: double precision, a fixed step of
 * `step` world units from each ray's origin, exact transfer functions (the callbacks evaluate
 * the user's functions themselves), trilinear interpolation of samples and of central
 * difference gradients, no skipping and no early termination. Slow and plain on purpose.
 */
struct ReferenceFunctions
{
  std::function<double(double)> Opacity;
  std::function<void(double, double[3])> Color;
  std::function<double(double)> GradientOpacity; ///< empty: off
  double OpacityUnitDistance = 1;
};

template <typename T>
void ReferenceCast(const VolumeSamples<T>& volume, const ReferenceFunctions& functions,
  const ShadingParameters& shading, const RayGeometry& geometry, double step, const float* maxDistance,
  std::vector<float>& rgba);

/// Per-voxel gradient in the data frame (central differences, one-sided at the border).
template <typename T>
void ComputeGradients(const VolumeSamples<T>& volume, std::vector<float>& gradient, double& maxMagnitude);

} // namespace vtkparc

#endif
