// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
// Regression image: neghip, perspective camera outside the volume, composite with opacity
// correction, PARC skipping on.
#include "PARCTestScenes.h"

#include "vtkCamera.h"

int TestParallelRayCastMapperNeghip(int argc, char* argv[])
{
  vtkNew<vtkParallelRayCastMapper> mapper;
  mapper->SetInputData(parctest::ReadNeghip());
  vtkNew<vtkVolume> volume;
  volume->SetMapper(mapper);
  volume->SetProperty(parctest::NeghipProperty());
  parctest::Window window(volume, 0.1, 0.1, 0.15);
  vtkRenderer* ren = window.Renderer;
  ren->ResetCamera();
  ren->GetActiveCamera()->Azimuth(30);
  ren->GetActiveCamera()->Elevation(20);
  ren->GetActiveCamera()->Zoom(1.6);
  ren->ResetCameraClippingRange();
  return parctest::RenderAndCompare(window, mapper, argc, argv);
}
