// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
// Bad input gives a clear error and draws nothing; no crash, no hang.
#include "vtkParallelRayCastMapper.h"

#include "PARCTestCheck.h"

#include "vtkColorTransferFunction.h"
#include "vtkDataArray.h"
#include "vtkExecutive.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkTestErrorObserver.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include <cstdio>
#include <functional>
#include <string>

namespace
{
int Failures = 0;
}

int TestParallelRayCastMapperErrors(int, char*[])
{
  vtkNew<vtkRenderWindow> rw;
  rw->SetSize(64, 64);
  rw->OffScreenRenderingOn();
  vtkNew<vtkRenderer> ren;
  rw->AddRenderer(ren);

  auto good = []
  {
    auto image = vtkSmartPointer<vtkImageData>::New();
    image->SetDimensions(8, 8, 8);
    image->AllocateScalars(VTK_UNSIGNED_CHAR, 1);
    auto* p = static_cast<unsigned char*>(image->GetScalarPointer());
    for (int i = 0; i < 512; ++i)
    {
      p[i] = static_cast<unsigned char>(i % 200);
    }
    return image;
  };
  auto run = [&](const char* what,
               const std::function<void(vtkParallelRayCastMapper*, vtkVolume*)>& setup,
               bool expectError)
  {
    vtkNew<vtkParallelRayCastMapper> mapper;
    vtkNew<vtkVolume> volume;
    vtkNew<vtkVolumeProperty> property;
    vtkNew<vtkPiecewiseFunction> opacity;
    opacity->AddPoint(0, 0);
    opacity->AddPoint(255, 1);
    vtkNew<vtkColorTransferFunction> color;
    color->AddRGBPoint(0, 1, 1, 1);
    property->SetScalarOpacity(opacity);
    property->SetColor(color);
    volume->SetProperty(property);
    volume->SetMapper(mapper);
    setup(mapper, volume);
    ren->RemoveAllViewProps();
    ren->AddVolume(volume);
    ren->ResetCamera();
    vtkNew<vtkTest::ErrorObserver> errors;
    mapper->AddObserver(vtkCommand::ErrorEvent, errors);
    vtkNew<vtkTest::ErrorObserver> pipelineErrors; // "no input" also upsets the executive
    mapper->GetExecutive()->AddObserver(vtkCommand::ErrorEvent, pipelineErrors);
    rw->Render();
    if (std::string(what) == "no input")
    {
      // A volume without input has no bounds, so the renderer culls it: call the mapper
      // directly, as a render pass that does not cull would.
      mapper->Render(ren, volume);
    }
    const bool drew = mapper->GetNumberOfRays() > 0;
    if (errors->GetError() != expectError || drew == expectError)
    {
      std::printf("FAIL %s: error %d (expected %d), rays %lld\n", what, errors->GetError(),
        expectError, static_cast<long long>(mapper->GetNumberOfRays()));
      ++Failures;
    }
    else if (expectError)
    {
      const std::string msg = errors->GetErrorMessage();
      const std::size_t eol = msg.find('\n');
      std::printf("expected error for %s: %s\n", what,
        msg.substr(eol == std::string::npos ? 0 : eol + 1, msg.find('\n', eol + 1) - eol - 1)
          .c_str());
    }
  };

  run(
    "valid input", [&](vtkParallelRayCastMapper* m, vtkVolume*) { m->SetInputData(good()); },
    false);
  run(
    "no input", [](vtkParallelRayCastMapper*, vtkVolume*) {}, true);
  run(
    "no scalars",
    [](vtkParallelRayCastMapper* m, vtkVolume*)
    {
      vtkNew<vtkImageData> image;
      image->SetDimensions(8, 8, 8);
      m->SetInputData(image);
    },
    true);
  run(
    "three components",
    [](vtkParallelRayCastMapper* m, vtkVolume*)
    {
      vtkNew<vtkImageData> image;
      image->SetDimensions(8, 8, 8);
      image->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
      m->SetInputData(image);
    },
    true);
  run(
    "zero spacing",
    [&](vtkParallelRayCastMapper* m, vtkVolume*)
    {
      auto image = good();
      image->SetSpacing(1, 0, 1);
      m->SetInputData(image);
    },
    true);
  run(
    "negative spacing",
    [&](vtkParallelRayCastMapper* m, vtkVolume*)
    {
      auto image = good();
      image->SetSpacing(1, 1, -2);
      m->SetInputData(image);
    },
    true);
  run(
    "empty extent",
    [](vtkParallelRayCastMapper* m, vtkVolume*)
    {
      vtkNew<vtkImageData> image;
      m->SetInputData(image);
    },
    true);
  run(
    "empty opacity function",
    [&](vtkParallelRayCastMapper* m, vtkVolume* v)
    {
      m->SetInputData(good());
      v->GetProperty()->GetScalarOpacity()->RemoveAllPoints();
    },
    true);
  run(
    "empty colour function",
    [&](vtkParallelRayCastMapper* m, vtkVolume* v)
    {
      m->SetInputData(good());
      v->GetProperty()->GetRGBTransferFunction()->RemoveAllPoints();
    },
    true);
  run(
    "maximum intensity blend",
    [&](vtkParallelRayCastMapper* m, vtkVolume*)
    {
      m->SetInputData(good());
      m->SetBlendModeToMaximumIntensity();
    },
    true);
  run(
    "nearest interpolation, gray transfer function",
    [&](vtkParallelRayCastMapper* m, vtkVolume* v)
    {
      m->SetInputData(good());
      vtkNew<vtkPiecewiseFunction> gray;
      gray->AddPoint(0, 0.2);
      gray->AddPoint(255, 1);
      v->GetProperty()->SetColor(gray);
      v->GetProperty()->SetInterpolationTypeToNearest();
    },
    false);
  run(
    "constant volume",
    [](vtkParallelRayCastMapper* m, vtkVolume*)
    {
      auto image = vtkSmartPointer<vtkImageData>::New();
      image->SetDimensions(4, 4, 4);
      image->AllocateScalars(VTK_FLOAT, 1);
      image->GetPointData()->GetScalars()->Fill(7);
      m->SetInputData(image);
    },
    false);

  // Messages that name the problem: errors (nothing drawn) and warnings (drawn or not).
  auto expect = [&](const char* what,
                  const std::function<void(vtkParallelRayCastMapper*, vtkVolume*)>& setup,
                  const char* error, const char* warning)
  {
    vtkNew<vtkParallelRayCastMapper> mapper;
    vtkNew<vtkVolume> volume;
    vtkNew<vtkVolumeProperty> property;
    vtkNew<vtkPiecewiseFunction> opacity;
    opacity->AddPoint(0, 0);
    opacity->AddPoint(255, 1);
    vtkNew<vtkColorTransferFunction> color;
    color->AddRGBPoint(0, 1, 1, 1);
    property->SetScalarOpacity(opacity);
    property->SetColor(color);
    volume->SetProperty(property);
    volume->SetMapper(mapper);
    mapper->SetInputData(good());
    vtkNew<vtkTest::ErrorObserver> messages;
    mapper->AddObserver(vtkCommand::ErrorEvent, messages);
    mapper->AddObserver(vtkCommand::WarningEvent, messages);
    setup(mapper, volume);
    ren->RemoveAllViewProps();
    ren->AddVolume(volume);
    ren->ResetCamera();
    rw->Render();
    // A volume the renderer culls (no bounds) still reaches the mapper this way.
    mapper->Render(ren, volume);
    const std::string e = messages->GetError() ? messages->GetErrorMessage() : "";
    const std::string w = messages->GetWarning() ? messages->GetWarningMessage() : "";
    const bool errorOk = error ? e.find(error) != std::string::npos : e.empty();
    const bool warningOk = warning ? w.find(warning) != std::string::npos : w.empty();
    const bool drewOk = !error || mapper->GetNumberOfRays() == 0;
    if (!errorOk || !warningOk || !drewOk)
    {
      std::printf("FAIL %s: error '%s' (expected '%s'), warning '%s' (expected '%s'), rays %lld\n",
        what, e.c_str(), error ? error : "", w.c_str(), warning ? warning : "",
        static_cast<long long>(mapper->GetNumberOfRays()));
      ++Failures;
    }
    else
    {
      std::printf("expected message for %s: %s%s\n", what, error ? "error naming " : "",
        error ? error : (warning ? warning : "none"));
    }
  };
  expect(
    "singular volume matrix", [](vtkParallelRayCastMapper*, vtkVolume* v) { v->SetScale(1, 0, 1); },
    "volume's matrix is singular", nullptr);
  expect(
    "singular direction matrix",
    [&](vtkParallelRayCastMapper* m, vtkVolume*)
    {
      auto image = good();
      image->SetDirectionMatrix(1, 0, 0, 0, 0, 0, 0, 0, 1);
      m->SetInputData(image);
    },
    "direction matrix is singular", nullptr);
  expect(
    "flat volume 1 x 8 x 8",
    [](vtkParallelRayCastMapper* m, vtkVolume*)
    {
      auto image = vtkSmartPointer<vtkImageData>::New();
      image->SetDimensions(1, 8, 8);
      image->AllocateScalars(VTK_UNSIGNED_CHAR, 1);
      image->GetPointData()->GetScalars()->Fill(150);
      m->SetInputData(image);
    },
    nullptr, "one sample thick along x");
  expect(
    "flat volume 8 x 1 x 1",
    [](vtkParallelRayCastMapper* m, vtkVolume*)
    {
      auto image = vtkSmartPointer<vtkImageData>::New();
      image->SetDimensions(8, 1, 1);
      image->AllocateScalars(VTK_UNSIGNED_CHAR, 1);
      image->GetPointData()->GetScalars()->Fill(150);
      m->SetInputData(image);
    },
    nullptr, "one sample thick along y, z");
  expect(
    "ImageSampleDistance 0",
    [](vtkParallelRayCastMapper* m, vtkVolume*)
    {
      m->SetImageSampleDistance(0);
      PARC_CHECK(m->GetImageSampleDistance() == 0.1, "ImageSampleDistance 0 gives %g",
        m->GetImageSampleDistance());
      m->SetImageSampleDistance(2); // back to a cheap render
    },
    nullptr, "ImageSampleDistance 0 is outside");
  expect(
    "SampleDistance 1e-3 voxel",
    [](vtkParallelRayCastMapper* m, vtkVolume*)
    {
      m->SetSampleDistance(1e-3);
      m->SetImageSampleDistance(8); // few rays
    },
    nullptr, "SampleDistance 0.001 is 1000 times finer");
  expect(
    "SampleDistance 1e-6 voxel",
    [](vtkParallelRayCastMapper* m, vtkVolume*) { m->SetSampleDistance(1e-6); },
    "SampleDistance 1e-06 would take", nullptr);
  expect(
    "cropping fence",
    [](vtkParallelRayCastMapper* m, vtkVolume*)
    {
      m->CroppingOn();
      m->SetCroppingRegionPlanes(2, 5, 2, 5, 2, 5);
      m->SetCroppingRegionFlagsToFence();
    },
    "Cropping supports only the single subvolume", nullptr);
  expect(
    "cropping planes not a box",
    [](vtkParallelRayCastMapper* m, vtkVolume*)
    {
      m->CroppingOn();
      m->SetCroppingRegionPlanes(5, 2, 2, 5, 2, 5);
      m->SetCroppingRegionFlagsToSubVolume();
    },
    "CroppingRegionPlanes (5, 2, 2, 5, 2, 5) are not a box", nullptr);
  std::printf("%d failures\n", Failures + parctest::Failures());
  return Failures + parctest::Failures() == 0 ? 0 : 1;
}
