// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
// Never crash, never silently wrong: the renderer on numerically hard input.
//  1. NaN voxels (and denormal or beyond-float ranges) never crash, and a NaN sample is
//     transparent: NaN where the volume is transparent changes nothing.
//  2. One ±Inf voxel changes the picture only near that voxel (the tables use the finite range);
//     trilinear, it is transparent as a NaN voxel is (in the cells of which it is any corner,
//     also the +x+y+z one, where the lerps alone keep it infinite), plain and pre-integrated.
//  3. Shading does not depend on the data's magnitude (data and transfer functions scaled by
//     1e25, 1e-15; doubles by 1e160, 1e-160), in the fast and in the reference integrator.
//  4. A perspective near plane of 1e-12 gives the picture of a near plane of 1e-9.
//  5. The float image satisfies 0 <= colour <= alpha <= 1 (bright specular highlights).
//  6. Seeded random volumes with NaN/Inf/denormal sprinkles, random transfer functions and
//     cameras: no crash, RGBA finite, 0 <= c <= a <= 1.
// PARC_NUMERICS_CASE=N (environment) runs case N only.
#include "PARCTestCheck.h"
#include "PARCTestScenes.h"

#include "vtkCamera.h"
#include "vtkDoubleArray.h"
#include "vtkFloatArray.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <random>
#include <string>
#include <type_traits>
#include <vector>

namespace
{
using Image = std::vector<float>;
const double Centre[3] = { 31.5, 31.5, 31.5 };

struct View
{
  bool Parallel = false;
  double Position[3] = { 31.5 + 90, 31.5 - 110, 31.5 + 60 };
  double Up[3] = { 0, 0, 1 };
  double Near = 0, Far = 0; // 0: ResetCameraClippingRange
};

struct Options
{
  bool Reference = false;
  bool PreIntegration = false;
  double SampleDistance = 0; // 0: the mapper's default
  int Size = 64;
  int* Width = nullptr; // out: image size
};

// Render `image` with `property` and return GetLastImage()'s RGBA.
Image Render(vtkImageData* image, vtkVolumeProperty* property, const View& view,
  const Options& options = Options())
{
  vtkNew<vtkParallelRayCastMapper> mapper;
  mapper->SetInputData(image);
  mapper->SetController(nullptr);
  mapper->SetUseReferenceIntegrator(options.Reference);
  mapper->SetPreIntegration(options.PreIntegration);
  if (options.SampleDistance > 0)
  {
    mapper->SetSampleDistance(options.SampleDistance);
  }
  mapper->SetReferenceStep(0.25);
  vtkNew<vtkVolume> volume;
  volume->SetMapper(mapper);
  volume->SetProperty(property);
  vtkNew<vtkRenderer> ren;
  ren->AddVolume(volume);
  vtkNew<vtkRenderWindow> rw;
  rw->SetOffScreenRendering(1);
  rw->SetMultiSamples(0);
  rw->SetSize(options.Size, options.Size);
  rw->AddRenderer(ren);
  vtkCamera* camera = ren->GetActiveCamera();
  camera->SetFocalPoint(Centre);
  camera->SetPosition(view.Position);
  camera->SetViewUp(view.Up);
  camera->SetViewAngle(40);
  camera->SetParallelProjection(view.Parallel);
  camera->SetParallelScale(45);
  if (view.Near > 0)
  {
    camera->SetClippingRange(view.Near, view.Far);
  }
  else
  {
    ren->ResetCameraClippingRange();
  }
  rw->Render();
  vtkImageData* last = mapper->GetLastImage();
  vtkDataArray* rgba = last ? last->GetPointData()->GetArray("RGBA") : nullptr;
  Image out(4 * static_cast<std::size_t>(rgba ? rgba->GetNumberOfTuples() : 0));
  for (std::size_t k = 0; k < out.size(); ++k)
  {
    out[k] = static_cast<float>(rgba->GetComponent(k / 4, k % 4));
  }
  if (options.Width && last)
  {
    *options.Width = last->GetDimensions()[0];
  }
  return out;
}

double MaxDifference(const Image& a, const Image& b)
{
  if (a.size() != b.size() || a.empty())
  {
    return HUGE_VAL;
  }
  double m = 0;
  for (std::size_t k = 0; k < a.size(); ++k)
  {
    const double d = std::fabs(static_cast<double>(a[k]) - b[k]);
    m = std::isnan(d) ? HUGE_VAL : std::max(m, d);
  }
  return m;
}

double TotalAlpha(const Image& a)
{
  double s = 0;
  for (std::size_t k = 3; k < a.size(); k += 4)
  {
    s += a[k];
  }
  return s;
}

// Pixels that break 0 <= colour <= alpha <= 1 or are not finite.
int BadPixels(const Image& a)
{
  int bad = 0;
  for (std::size_t p = 0; p + 3 < a.size(); p += 4)
  {
    const float alpha = a[p + 3];
    bool ok = std::isfinite(alpha) && alpha >= 0 && alpha <= 1;
    for (int c = 0; c < 3; ++c)
    {
      ok = ok && std::isfinite(a[p + c]) && a[p + c] >= 0 && a[p + c] <= alpha;
    }
    bad += ok ? 0 : 1;
  }
  return bad;
}

// Neghip's samples as T, times `scale`.
template <typename T>
vtkSmartPointer<vtkImageData> Neghip(double scale)
{
  vtkSmartPointer<vtkImageData> source = parctest::ReadNeghip();
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(source->GetDimensions());
  image->AllocateScalars(std::is_same<T, double>::value ? VTK_DOUBLE : VTK_FLOAT, 1);
  vtkDataArray* in = source->GetPointData()->GetScalars();
  T* out = static_cast<T*>(image->GetPointData()->GetScalars()->GetVoidPointer(0));
  for (vtkIdType i = 0; i < in->GetNumberOfTuples(); ++i)
  {
    out[i] = static_cast<T>(in->GetComponent(i, 0) * scale);
  }
  return image;
}

template <typename T>
T* Samples(vtkImageData* image)
{
  return static_cast<T*>(image->GetPointData()->GetScalars()->GetVoidPointer(0));
}

// Neghip's transfer functions with every scalar (and gradient magnitude) times `scale`;
// shaded with a gradient opacity, or not.
vtkSmartPointer<vtkVolumeProperty> Property(double scale, bool shade)
{
  vtkNew<vtkColorTransferFunction> color;
  color->AddRGBPoint(0 * scale, 0, 0, 0);
  color->AddRGBPoint(40 * scale, 0.9, 0.3, 0.1);
  color->AddRGBPoint(120 * scale, 1, 0.9, 0.4);
  color->AddRGBPoint(255 * scale, 1, 1, 1);
  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->AddPoint(0 * scale, 0);
  opacity->AddPoint(40 * scale, 0);
  opacity->AddPoint(255 * scale, 0.6);
  auto property = vtkSmartPointer<vtkVolumeProperty>::New();
  property->SetColor(color);
  property->SetScalarOpacity(opacity);
  property->SetInterpolationTypeToLinear();
  if (shade)
  {
    property->ShadeOn();
    property->SetAmbient(0.2);
    property->SetDiffuse(0.7);
    property->SetSpecular(0.2);
    property->SetSpecularPower(20);
    vtkNew<vtkPiecewiseFunction> gradient;
    gradient->AddPoint(0 * scale, 0.3);
    gradient->AddPoint(20 * scale, 1);
    property->SetGradientOpacity(gradient);
  }
  return property;
}

const char* TypeName(bool isDouble)
{
  return isDouble ? "double" : "float";
}

//------------------------------------------------------------------------------
// 1. NaN voxels: no crash; NaN where everything within two voxels is transparent changes
// nothing; NaN everywhere only removes samples (alpha never grows), the image stays valid.
// Denormal (range 2.6e-38) floats and 1e45 doubles render as the unscaled data.
template <typename T>
void CaseNaN()
{
  const bool isDouble = std::is_same<T, double>::value;
  for (bool shade : { false, true })
  {
    auto clean = Neghip<T>(1);
    auto sparse = Neghip<T>(1);
    auto dense = Neghip<T>(1);
    const int* dims = clean->GetDimensions();
    const T* v = Samples<T>(clean);
    T* s = Samples<T>(sparse);
    T* d = Samples<T>(dense);
    const T nan = std::numeric_limits<T>::quiet_NaN();
    std::mt19937 rng(7);
    int sprinkled = 0;
    for (int z = 2; z < dims[2] - 2; ++z)
    {
      for (int y = 2; y < dims[1] - 2; ++y)
      {
        for (int x = 2; x < dims[0] - 2; ++x)
        {
          const std::size_t i = x + dims[0] * (y + static_cast<std::size_t>(dims[1]) * z);
          if (rng() % 100 == 0)
          {
            d[i] = nan;
          }
          if (rng() % 50 != 0)
          {
            continue;
          }
          bool transparent = true; // everything within two voxels below the opacity ramp
          for (int c = -2; c <= 2 && transparent; ++c)
          {
            for (int b = -2; b <= 2 && transparent; ++b)
            {
              for (int a = -2; a <= 2 && transparent; ++a)
              {
                transparent = v[i + a + dims[0] * (b + static_cast<std::size_t>(dims[1]) * c)] < 35;
              }
            }
          }
          if (transparent && v[i] > 0)
          {
            s[i] = nan;
            ++sprinkled;
          }
        }
      }
    }
    auto property = Property(1, shade);
    const Image reference = Render(clean, property, View());
    const Image a = Render(sparse, property, View());
    const Image b = Render(dense, property, View());
    std::printf("NaN %s shade %d: %d transparent NaN voxels, |sparse - clean| %g, dense alpha %g "
                "of %g\n",
      TypeName(isDouble), shade, sprinkled, MaxDifference(a, reference), TotalAlpha(b),
      TotalAlpha(reference));
    PARC_CHECK(sprinkled > 100, "%d", sprinkled);
    PARC_CHECK(TotalAlpha(reference) > 10, "%g", TotalAlpha(reference));
    PARC_CHECK(MaxDifference(a, reference) <= 1e-6,
      "%s shade %d: NaN in transparent space "
      "changes the picture by %g",
      TypeName(isDouble), shade, MaxDifference(a, reference));
    PARC_CHECK(BadPixels(a) == 0 && BadPixels(b) == 0, "%d %d", BadPixels(a), BadPixels(b));
    int grown = 0;
    float growth = 0;
    for (std::size_t p = 3; p < b.size() && b.size() == reference.size(); p += 4)
    {
      // (Early termination stops a ray within 1e-3 of opaque: a sparser ray may end later.)
      grown += b[p] > reference[p] + 1.001e-3f ? 1 : 0;
      growth = std::max(growth, b[p] - reference[p]);
    }
    PARC_CHECK(grown == 0 && b.size() == reference.size() && TotalAlpha(b) > 1,
      "%s shade %d: NaN samples add opacity at %d pixels (by up to %g; alpha %g)",
      TypeName(isDouble), shade, grown, growth, TotalAlpha(b));
  }
  // The same volume at a magnitude float (or a float scale) cannot hold.
  const double scale = isDouble ? 1e45 : 1e-40;
  const Image unscaled = Render(Neghip<T>(1), Property(1, false), View());
  const Image scaled = Render(Neghip<T>(scale), Property(scale, false), View());
  std::printf("%s data scaled by %g: |scaled - unscaled| %g\n", TypeName(isDouble), scale,
    MaxDifference(scaled, unscaled));
  PARC_CHECK(MaxDifference(scaled, unscaled) <= 2e-5 && BadPixels(scaled) == 0,
    "%s data scaled by %g differ by %g", TypeName(isDouble), scale,
    MaxDifference(scaled, unscaled));
}

//------------------------------------------------------------------------------
// 2. One ±Inf voxel: the picture differs from the clean one only near that voxel.
template <typename T>
void CaseInf()
{
  const bool isDouble = std::is_same<T, double>::value;
  const int voxel[3] = { 40, 22, 31 };
  for (bool nearest : { false, true })
  {
    for (double sign : { 1.0, -1.0 })
    {
      auto clean = Neghip<T>(1);
      auto one = Neghip<T>(1);
      const int* dims = clean->GetDimensions();
      Samples<T>(one)[voxel[0] + dims[0] * (voxel[1] + dims[1] * voxel[2])] =
        static_cast<T>(sign * std::numeric_limits<T>::infinity());
      auto property = Property(1, false);
      if (nearest)
      {
        property->SetInterpolationTypeToNearest();
      }
      // Parallel view along -z: the voxel covers pixels near its (x, y).
      View view;
      view.Parallel = true;
      view.Position[0] = Centre[0];
      view.Position[1] = Centre[1];
      view.Position[2] = Centre[2] + 200;
      view.Up[0] = 0;
      view.Up[1] = 1;
      view.Up[2] = 0;
      int width = 0;
      Options options;
      options.Size = 90;
      options.Width = &width;
      const Image a = Render(clean, property, view, options);
      const Image b = Render(one, property, view, options);
      // Pixel of world (x, y): the image spans the parallel scale (45) around the centre,
      // its rays through the pixels' centres.
      const double perPixel = 90.0 / width;
      const double px = (voxel[0] - Centre[0] + 45) / perPixel - 0.5;
      const double py = (voxel[1] - Centre[1] + 45) / perPixel - 0.5;
      const double radius = 2.5 / perPixel + 2;
      double far = 0, nearDiff = 0;
      for (int j = 0; j < width && a.size() == b.size(); ++j)
      {
        for (int i = 0; i < width; ++i)
        {
          const std::size_t p = 4 * (static_cast<std::size_t>(j) * width + i);
          double diff = 0;
          for (int c = 0; c < 4; ++c)
          {
            const double dc = std::fabs(static_cast<double>(a[p + c]) - b[p + c]);
            diff = std::isnan(dc) ? HUGE_VAL : std::max(diff, dc);
          }
          if (std::fabs(i - px) > radius || std::fabs(j - py) > radius)
          {
            far = std::max(far, diff);
          }
          else
          {
            nearDiff = std::max(nearDiff, diff);
          }
        }
      }
      std::printf("%s %s %cInf voxel: away from it %g, near it %g, alpha %g vs %g\n",
        TypeName(isDouble), nearest ? "nearest" : "linear", sign > 0 ? '+' : '-', far, nearDiff,
        TotalAlpha(b), TotalAlpha(a));
      PARC_CHECK(a.size() == b.size() && far <= 1e-6 && TotalAlpha(a) > 10,
        "%s %s %cInf voxel changes the picture away from it by %g", TypeName(isDouble),
        nearest ? "nearest" : "linear", sign > 0 ? '+' : '-', far);
      PARC_CHECK(BadPixels(b) == 0, "%d", BadPixels(b));
    }
  }
}

// Trilinear, a +-Inf voxel is transparent in each cell it is a corner of, as a NaN voxel is,
// bit for bit, plain and pre-integrated: 40 random voxels of neghip set to +-Inf against the same
// voxels set to NaN, seen obliquely at a quarter-voxel step, so that many samples fall in the
// cells where the infinite voxel is the +x+y+z corner (all three fractions above 0, where the
// lerps alone keep it infinite and the lookups clamped it to a table end). The property's top
// end is opaque (0.6) and neghip's 0s make its bottom transparent, so +Inf would show.
template <typename T>
void CaseInfTransparent()
{
  const bool isDouble = std::is_same<T, double>::value;
  auto property = Property(1, false);
  std::mt19937 rng(20261218);
  for (double sign : { 1.0, -1.0 })
  {
    auto inf = Neghip<T>(1);
    auto nan = Neghip<T>(1);
    const int* dims = inf->GetDimensions();
    for (int k = 0; k < 40; ++k)
    {
      const std::size_t p =
        static_cast<std::size_t>(rng() % (static_cast<std::size_t>(dims[0]) * dims[1] * dims[2]));
      Samples<T>(inf)[p] = static_cast<T>(sign * std::numeric_limits<T>::infinity());
      Samples<T>(nan)[p] = std::numeric_limits<T>::quiet_NaN();
    }
    for (bool pre : { false, true })
    {
      Options options;
      options.Size = 96;
      options.PreIntegration = pre;
      options.SampleDistance = 0.25;
      const Image a = Render(inf, property, View(), options);
      const Image b = Render(nan, property, View(), options);
      std::printf("%s%s: 40 %cInf voxels against NaN ones: max difference %g, alpha %g\n",
        TypeName(isDouble), pre ? " pre-integrated" : "", sign > 0 ? '+' : '-', MaxDifference(a, b),
        TotalAlpha(b));
      PARC_CHECK(a == b && TotalAlpha(b) > 10,
        "%s%s: %cInf voxels are not transparent as NaN voxels are (max difference %g)",
        TypeName(isDouble), pre ? " pre-integrated" : "", sign > 0 ? '+' : '-',
        MaxDifference(a, b));
    }
  }
}

//------------------------------------------------------------------------------
// 3. Shading (with gradient opacity) is the same for the data and transfer functions scaled.
template <typename T>
void CaseShading(bool reference)
{
  const bool isDouble = std::is_same<T, double>::value;
  Options options;
  options.Reference = reference;
  options.Size = reference ? 40 : 64;
  const Image unscaled = Render(Neghip<T>(1), Property(1, true), View(), options);
  std::vector<double> scales = { 1e25, 1e-15 };
  if (isDouble)
  {
    scales.push_back(1e160);
    scales.push_back(1e-160);
  }
  for (double scale : scales)
  {
    const Image scaled = Render(Neghip<T>(scale), Property(scale, true), View(), options);
    const double diff = MaxDifference(scaled, unscaled);
    std::printf("%s %s shaded, scaled by %g: |scaled - unscaled| %g\n", TypeName(isDouble),
      reference ? "reference" : "fast", scale, diff);
    PARC_CHECK(diff <= 2e-5 && TotalAlpha(unscaled) > 5,
      "%s %s: data scaled by %g shade "
      "differently (%g)",
      TypeName(isDouble), reference ? "reference" : "fast", scale, diff);
  }
}

//------------------------------------------------------------------------------
// 4. Perspective near planes of 1e-12 and 1e-9 (far 1e4) give the same picture.
template <typename T>
void CaseNearPlane(bool reference)
{
  const bool isDouble = std::is_same<T, double>::value;
  auto image = Neghip<T>(1);
  auto property = Property(1, true);
  Options options;
  options.Reference = reference;
  options.Size = reference ? 40 : 96;
  View tiny, small, ordinary;
  tiny.Near = 1e-12;
  small.Near = 1e-9;
  ordinary.Near = 1;
  tiny.Far = small.Far = ordinary.Far = 1e4;
  const Image a = Render(image, property, tiny, options);
  const Image b = Render(image, property, small, options);
  const Image c = Render(image, property, ordinary, options);
  int off = 0;
  for (std::size_t k = 0; k < a.size() && a.size() == b.size(); ++k)
  {
    off += std::fabs(a[k] - b[k]) > 16.0 / 255 ? 1 : 0;
  }
  std::printf("%s %s near 1e-12 vs 1e-9: %g (%d channels > 16/255), 1e-9 vs 1: %g\n",
    TypeName(isDouble), reference ? "reference" : "fast", MaxDifference(a, b), off,
    MaxDifference(b, c));
  PARC_CHECK(MaxDifference(a, b) <= 1e-6 && MaxDifference(b, c) <= 1e-6 && TotalAlpha(a) > 5,
    "%s %s: near plane 1e-12 vs 1e-9 %g, 1e-9 vs 1 %g", TypeName(isDouble),
    reference ? "reference" : "fast", MaxDifference(a, b), MaxDifference(b, c));
}

//------------------------------------------------------------------------------
// 5. Bright highlights: premultiplied colour stays within alpha.
void CaseColourBound(bool reference)
{
  auto image = Neghip<float>(1);
  auto property = Property(1, true);
  property->SetAmbient(0.6);
  property->SetDiffuse(1.0);
  property->SetSpecular(1.0);
  property->SetSpecularPower(4);
  Options options;
  options.Reference = reference;
  options.Size = reference ? 40 : 64;
  const Image a = Render(image, property, View(), options);
  float excess = 0;
  for (std::size_t p = 0; p + 3 < a.size(); p += 4)
  {
    for (int c = 0; c < 3; ++c)
    {
      excess = std::max(excess, a[p + c] - a[p + 3]);
    }
  }
  std::printf("%s: bad pixels %d, largest colour - alpha %g\n", reference ? "reference" : "fast",
    BadPixels(a), excess);
  PARC_CHECK(BadPixels(a) == 0 && TotalAlpha(a) > 5,
    "%s: %d pixels with colour above alpha "
    "(by up to %g)",
    reference ? "reference" : "fast", BadPixels(a), excess);
}

//------------------------------------------------------------------------------
// 6. Random volumes, transfer functions and cameras.
// Returns whether the volume was drawn (a random near/far may leave it outside the frustum,
// where the renderer culls it).
template <typename T>
bool CaseRandom(std::mt19937& rng, int iteration)
{
  const bool isDouble = std::is_same<T, double>::value;
  std::uniform_real_distribution<double> unit(0, 1);
  const int n = 12 + static_cast<int>(rng() % 14);
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(n, n + static_cast<int>(rng() % 5), n - static_cast<int>(rng() % 5));
  image->SetSpacing(0.5 + unit(rng), 0.5 + unit(rng), 0.5 + unit(rng));
  image->SetOrigin(0, 0, 0);
  image->AllocateScalars(isDouble ? VTK_DOUBLE : VTK_FLOAT, 1);
  // Magnitude and offset: anything the type holds (floats down to denormals).
  const double maxExponent = isDouble ? 300 : 36;
  const int kind = static_cast<int>(rng() % 4);
  double scale = std::pow(10.0, (2 * unit(rng) - 1) * maxExponent);
  if (kind == 0)
  {
    scale = isDouble ? 1e-310 : 1e-42; // denormal range
  }
  const double offset = kind == 1 ? scale * 1000 * unit(rng) : 0.0;
  T* v = Samples<T>(image);
  const int* dims = image->GetDimensions();
  const double f0 = 0.2 + unit(rng), f1 = 0.2 + unit(rng);
  const std::size_t count = static_cast<std::size_t>(dims[0]) * dims[1] * dims[2];
  for (std::size_t i = 0; i < count; ++i)
  {
    const int x = static_cast<int>(i % dims[0]), y = static_cast<int>((i / dims[0]) % dims[1]),
              z = static_cast<int>(i / (static_cast<std::size_t>(dims[0]) * dims[1]));
    const double f = 0.5 + 0.5 * std::sin(f0 * x + 0.3 * y) * std::cos(f1 * z - 0.2 * x);
    v[i] = static_cast<T>(offset + scale * f);
    const unsigned r = rng() % 1000;
    if (r < 8)
    {
      v[i] = std::numeric_limits<T>::quiet_NaN();
    }
    else if (r < 11)
    {
      v[i] = (r % 2 ? 1 : -1) * std::numeric_limits<T>::infinity();
    }
    else if (r < 16)
    {
      v[i] = static_cast<T>((r % 2 ? 1 : -1) * std::numeric_limits<T>::denorm_min() * (r + 1));
    }
    else if (r < 18)
    {
      v[i] = static_cast<T>((r % 2 ? 1 : -1) * std::numeric_limits<T>::max() * unit(rng));
    }
  }
  double range[2];
  image->GetPointData()->GetScalars()->GetFiniteRange(range, 0);
  const double lo = kind == 3 ? range[0] : offset, hi = kind == 3 ? range[1] : offset + scale;
  auto property = vtkSmartPointer<vtkVolumeProperty>::New();
  vtkNew<vtkColorTransferFunction> color;
  vtkNew<vtkPiecewiseFunction> opacity;
  const int nodes = 1 + static_cast<int>(rng() % 5);
  for (int k = 0; k < nodes; ++k)
  {
    const double x = lo + (hi - lo) * unit(rng);
    color->AddRGBPoint(x, unit(rng), unit(rng), unit(rng));
    opacity->AddPoint(x, unit(rng));
  }
  property->SetColor(color);
  property->SetScalarOpacity(opacity);
  property->SetInterpolationType(rng() % 2 ? VTK_LINEAR_INTERPOLATION : VTK_NEAREST_INTERPOLATION);
  property->SetShade(static_cast<int>(rng() % 2));
  property->SetAmbient(unit(rng));
  property->SetDiffuse(unit(rng));
  property->SetSpecular(2 * unit(rng));
  property->SetSpecularPower(1 + 50 * unit(rng));
  property->SetScalarOpacityUnitDistance(0.1 + 3 * unit(rng));
  if (rng() % 3 == 0)
  {
    vtkNew<vtkPiecewiseFunction> gradient;
    gradient->AddPoint(0, unit(rng));
    gradient->AddPoint((hi - lo) * unit(rng), unit(rng));
    property->SetGradientOpacity(gradient);
  }
  View view;
  view.Parallel = rng() % 4 == 0;
  const double distance = std::pow(10.0, 4 * unit(rng) - 1.5); // inside and far outside
  const double theta = 2 * M_PI * unit(rng), phi = M_PI * (unit(rng) - 0.5);
  const double c[3] = { dims[0] * 0.5, dims[1] * 0.5, dims[2] * 0.5 };
  view.Position[0] = c[0] + 40 * distance * std::cos(theta) * std::cos(phi);
  view.Position[1] = c[1] + 40 * distance * std::sin(theta) * std::cos(phi);
  view.Position[2] = c[2] + 40 * distance * std::sin(phi);
  view.Up[0] = std::cos(phi + 1);
  view.Up[1] = std::sin(theta);
  view.Up[2] = 1;
  if (rng() % 2)
  {
    view.Near = std::pow(10.0, -14 * unit(rng));
    view.Far = view.Near + std::pow(10.0, 1 + 5 * unit(rng));
  }
  Options options;
  options.Size = 24 + static_cast<int>(rng() % 24);
  options.Reference = rng() % 6 == 0;
  // (The camera looks at neghip's centre: put this volume there.)
  image->SetOrigin(Centre[0] - c[0], Centre[1] - c[1], Centre[2] - c[2]);
  const Image a = Render(image, property, view, options);
  const int bad = BadPixels(a);
  PARC_CHECK(bad == 0, "random %d (%s, kind %d, scale %g, %s%s): %d bad pixels of %zu", iteration,
    TypeName(isDouble), kind, scale, view.Parallel ? "parallel" : "perspective",
    options.Reference ? ", reference" : "", bad, a.size() / 4);
  return !a.empty();
}

bool Run(int which, int selected)
{
  return selected == 0 || which == selected;
}
} // anonymous namespace

int TestParallelRayCastMapperNumerics(int, char*[])
{
  std::setvbuf(stdout, nullptr, _IONBF, 0);
  const char* env = std::getenv("PARC_NUMERICS_CASE");
  const int selected = env ? std::atoi(env) : 0;
  if (Run(1, selected))
  {
    CaseNaN<float>();
    CaseNaN<double>();
  }
  if (Run(2, selected))
  {
    CaseInf<float>();
    CaseInf<double>();
    CaseInfTransparent<float>();
    CaseInfTransparent<double>();
  }
  if (Run(3, selected))
  {
    for (bool reference : { false, true })
    {
      CaseShading<float>(reference);
      CaseShading<double>(reference);
    }
  }
  if (Run(4, selected))
  {
    for (bool reference : { false, true })
    {
      CaseNearPlane<float>(reference);
    }
    CaseNearPlane<double>(false);
  }
  if (Run(5, selected))
  {
    CaseColourBound(false);
    CaseColourBound(true);
  }
  if (Run(6, selected))
  {
    std::mt19937 rng(20240611);
    int drawn = 0;
    for (int k = 0; k < 40; ++k)
    {
      drawn += (k % 2 ? CaseRandom<double>(rng, k) : CaseRandom<float>(rng, k)) ? 1 : 0;
    }
    std::printf("random: %d of 40 drawn\n", drawn);
    PARC_CHECK(drawn >= 25, "only %d of 40 random scenes drawn", drawn);
  }
  std::printf("%d failure(s)\n", parctest::Failures());
  return parctest::Failures() == 0 ? 0 : 1;
}
