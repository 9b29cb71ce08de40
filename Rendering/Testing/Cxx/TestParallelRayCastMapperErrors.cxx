// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
// Bad input gives a clear error and draws nothing; no crash, no hang.
#include "vtkParallelRayCastMapper.h"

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
  std::printf("%d failures\n", Failures);
  return Failures == 0 ? 0 : 1;
}
