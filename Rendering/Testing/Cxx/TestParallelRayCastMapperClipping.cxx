// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
// Clipping planes and cropping are honoured, not ignored: a render with a clipping plane at
// x = c (or a cropping subvolume from x = c) equals the render of the volume cut to the
// samples x >= c (the same samples at the same world positions; skipping tolerance), with the
// fast and with the reference integrator, and under a volume transform; the picture differs
// from the unclipped one. Planes keep the side their normal points to (as VTK's mappers).
#include "vtkParallelRayCastMapper.h"

#include "PARCTestCheck.h"

#include "vtkCamera.h"
#include "vtkColorTransferFunction.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPlane.h"
#include "vtkPointData.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkSmartPointer.h"
#include "vtkTestErrorObserver.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <vector>

namespace
{
constexpr int N = 24;
constexpr int Cut = 11; // the first sample kept along x

// A blob over the extent [x0, N-1] x [0, N-1]^2, with the values 0 and 255 both in the part
// every render keeps, so every render has the same scalar range and the same tables.
vtkSmartPointer<vtkImageData> Blob(int x0)
{
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetExtent(x0, N - 1, 0, N - 1, 0, N - 1);
  image->AllocateScalars(VTK_UNSIGNED_CHAR, 1);
  for (int z = 0; z < N; ++z)
  {
    for (int y = 0; y < N; ++y)
    {
      for (int x = x0; x < N; ++x)
      {
        const double r2 =
          (x - 10.5) * (x - 10.5) + (y - 12.0) * (y - 12.0) + 0.6 * (z - 11.0) * (z - 11.0);
        double v = 230 * std::exp(-r2 / 40.0) + 20 * std::sin(0.7 * x + 0.3 * y);
        v = std::min(std::max(v, 1.0), 254.0);
        if (x == N - 1 && y == N - 1)
        {
          v = z == N - 1 ? 255 : (z == N - 2 ? 0 : v);
        }
        *static_cast<unsigned char*>(image->GetScalarPointer(x, y, z)) =
          static_cast<unsigned char>(v);
      }
    }
  }
  return image;
}

struct Frame
{
  std::vector<float> RGBA;
  bool Error = false;
  long long Rays = 0;
};

Frame Render(vtkImageData* data,
  const std::function<void(vtkParallelRayCastMapper*, vtkVolume*)>& setup, bool reference)
{
  vtkNew<vtkRenderWindow> rw;
  rw->SetSize(40, 36);
  rw->OffScreenRenderingOn();
  vtkNew<vtkRenderer> ren;
  rw->AddRenderer(ren);
  vtkNew<vtkParallelRayCastMapper> mapper;
  mapper->SetInputData(data);
  mapper->SetSampleDistance(0.37);
  mapper->EarlyRayTerminationOff();
  mapper->SetUseReferenceIntegrator(reference);
  mapper->SetReferenceStep(1.0 / 4);
  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->AddPoint(0, 0);
  opacity->AddPoint(60, 0);
  opacity->AddPoint(255, 0.6);
  vtkNew<vtkColorTransferFunction> color;
  color->AddRGBPoint(0, 0.2, 0.4, 1);
  color->AddRGBPoint(255, 1, 0.8, 0.3);
  vtkNew<vtkVolumeProperty> property;
  property->SetScalarOpacity(opacity);
  property->SetColor(color);
  vtkNew<vtkVolume> volume;
  volume->SetMapper(mapper);
  volume->SetProperty(property);
  setup(mapper, volume);
  ren->AddVolume(volume);
  vtkCamera* cam = ren->GetActiveCamera();
  const double* p = volume->GetPosition();
  cam->SetFocalPoint(p[0] + 11.5, p[1] + 11.5, p[2] + 11.5);
  cam->SetPosition(p[0] + 11.5 - 40, p[1] + 11.5 + 25, p[2] + 11.5 + 55);
  cam->SetViewUp(0, 1, 0);
  cam->SetClippingRange(1, 500);
  vtkNew<vtkTest::ErrorObserver> errors;
  mapper->AddObserver(vtkCommand::ErrorEvent, errors);
  rw->Render();
  Frame f;
  f.Error = errors->GetError();
  f.Rays = mapper->GetNumberOfRays();
  vtkFloatArray* rgba =
    vtkFloatArray::SafeDownCast(mapper->GetLastImage()->GetPointData()->GetArray("RGBA"));
  if (rgba)
  {
    f.RGBA.assign(rgba->GetPointer(0), rgba->GetPointer(0) + rgba->GetNumberOfValues());
  }
  return f;
}

// Largest difference, and how many pixels differ by more than 1e-4 (a sample exactly on the
// plane may round to either side).
void Compare(const Frame& a, const Frame& b, double& maxDiff, int& pixels)
{
  maxDiff = a.RGBA.size() == b.RGBA.size() && !a.RGBA.empty() ? 0.0 : 1e9;
  pixels = 0;
  for (std::size_t p = 0; maxDiff < 1e9 && 4 * p < a.RGBA.size(); ++p)
  {
    double d = 0;
    for (int c = 0; c < 4; ++c)
    {
      d = std::max(d, static_cast<double>(std::fabs(a.RGBA[4 * p + c] - b.RGBA[4 * p + c])));
    }
    maxDiff = std::max(maxDiff, d);
    pixels += d > 1e-4;
  }
}
} // anonymous namespace

int TestParallelRayCastMapperClipping(int, char*[])
{
  const auto whole = Blob(0), cut = Blob(Cut);
  auto none = [](vtkParallelRayCastMapper*, vtkVolume*) {};
  for (int reference = 0; reference < 2; ++reference)
  {
    for (int moved = 0; moved < 2; ++moved)
    {
      // The volume moved (and the plane with it, in world coordinates); cropping is in data
      // coordinates, so it does not move.
      const double shift = moved ? 7.25 : 0.0;
      auto place = [&](vtkVolume* v) { v->SetPosition(shift, -3 * shift, 0.5 * shift); };
      const Frame expected = Render(
        cut, [&](vtkParallelRayCastMapper*, vtkVolume* v) { place(v); }, reference);
      const Frame unclipped = Render(
        whole, [&](vtkParallelRayCastMapper*, vtkVolume* v) { place(v); }, reference);
      const Frame clipped = Render(
        whole,
        [&](vtkParallelRayCastMapper* m, vtkVolume* v)
        {
          place(v);
          vtkNew<vtkPlane> plane;
          plane->SetOrigin(Cut + shift, 0, 0);
          plane->SetNormal(1, 0, 0);
          m->AddClippingPlane(plane);
          // A plane that keeps everything changes nothing.
          vtkNew<vtkPlane> far;
          far->SetOrigin(0, 0, -100);
          far->SetNormal(0, 0.01, 1);
          m->AddClippingPlane(far);
        },
        reference);
      const Frame cropped = Render(
        whole,
        [&](vtkParallelRayCastMapper* m, vtkVolume* v)
        {
          place(v);
          m->CroppingOn();
          m->SetCroppingRegionPlanes(Cut, 1000, -5, 1000, -1000, 1000);
          m->SetCroppingRegionFlagsToSubVolume();
        },
        reference);
      const char* kind = reference ? "reference" : "fast";
      double shown = 0;
      for (std::size_t p = 0; 4 * p < expected.RGBA.size(); ++p)
      {
        shown = std::max(shown, static_cast<double>(expected.RGBA[4 * p + 3]));
      }
      PARC_CHECK(
        shown > 0.2, "%s, moved %d: the cut volume shows nothing (alpha %g)", kind, moved, shown);
      double change, diff;
      int pixels;
      Compare(unclipped, expected, change, pixels);
      PARC_CHECK(!unclipped.Error && !expected.Error && change > 0.05,
        "%s, moved %d: the cut volume does not change the picture (%g)", kind, moved, change);
      for (const auto& test :
        { std::make_pair("clipping plane", &clipped), std::make_pair("cropping", &cropped) })
      {
        Compare(*test.second, expected, diff, pixels);
        std::printf("%s integrator, moved %d, %s: max |render - cut volume| = %.3g (%d pixels "
                    "> 1e-4), unclipped differs by %.3g\n",
          kind, moved, test.first, diff, pixels, change);
        PARC_CHECK(!test.second->Error && diff <= 2e-2 && pixels <= 4,
          "%s, moved %d: %s differs from the cut volume by %g (%d pixels)", kind, moved, test.first,
          diff, pixels);
      }
    }
  }
  // Everything clipped away: nothing drawn, no error.
  const Frame gone = Render(
    whole,
    [](vtkParallelRayCastMapper* m, vtkVolume*)
    {
      vtkNew<vtkPlane> plane;
      plane->SetOrigin(100, 0, 0);
      plane->SetNormal(1, 0, 0);
      m->AddClippingPlane(plane);
    },
    false);
  double alpha = 0;
  for (std::size_t p = 0; 4 * p < gone.RGBA.size(); ++p)
  {
    alpha = std::max(alpha, static_cast<double>(gone.RGBA[4 * p + 3]));
  }
  PARC_CHECK(
    !gone.Error && alpha == 0, "everything clipped away: alpha %g, error %d", alpha, gone.Error);
  std::printf("%d failures\n", parctest::Failures());
  return parctest::Failures() == 0 ? 0 : 1;
}
