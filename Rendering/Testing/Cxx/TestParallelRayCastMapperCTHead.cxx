// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
// Regression image: the 16-bit CT head (anisotropic spacing 1:1:2) with shading, parallel
// projection, and the gradient opacity left off.
#include "PARCTestScenes.h"

#include "vtkCamera.h"

int TestParallelRayCastMapperCTHead(int argc, char* argv[])
{
  auto head = parctest::ReadCTHead();
  if (!head)
  {
    return 1;
  }
  vtkNew<vtkParallelRayCastMapper> mapper;
  mapper->SetInputData(head);
  vtkNew<vtkVolume> volume;
  volume->SetMapper(mapper);
  volume->SetProperty(parctest::CTHeadProperty());
  parctest::Window window(volume, 0.05, 0.05, 0.1);
  vtkRenderer* ren = window.Renderer;
  ren->GetActiveCamera()->ParallelProjectionOn();
  ren->GetActiveCamera()->SetViewUp(0, 0, -1); // slice 0 is the top of the head
  ren->GetActiveCamera()->SetPosition(0, -1, 0);
  ren->GetActiveCamera()->SetFocalPoint(0, 0, 0);
  ren->ResetCamera();
  ren->GetActiveCamera()->Azimuth(-35);
  ren->GetActiveCamera()->Elevation(10);
  ren->GetActiveCamera()->Zoom(1.3);
  ren->ResetCameraClippingRange();
  return parctest::RenderAndCompare(window, mapper, argc, argv);
}
