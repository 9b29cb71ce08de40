// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
// Regression image: a perspective camera inside neghip (the boundary faces reach behind the
// eye, so the PARC bounds start at the eye), with non-unit spacing and origin.
#include "PARCTestScenes.h"

#include "vtkCamera.h"

int TestParallelRayCastMapperInside(int argc, char* argv[])
{
  auto data = parctest::ReadNeghip();
  data->SetSpacing(0.5, 0.5, 0.75);
  data->SetOrigin(-10, 5, 2);
  vtkNew<vtkParallelRayCastMapper> mapper;
  mapper->SetInputData(data);
  vtkNew<vtkVolume> volume;
  volume->SetMapper(mapper);
  volume->SetProperty(parctest::NeghipProperty());
  parctest::Window window(volume, 0.1, 0.1, 0.15);
  vtkRenderer* ren = window.Renderer;
  // Eye inside the volume's box, looking through the lobes.
  vtkCamera* camera = ren->GetActiveCamera();
  camera->SetPosition(-10 + 0.5 * 32, 5 + 0.5 * 12, 2 + 0.75 * 32);
  camera->SetFocalPoint(-10 + 0.5 * 32, 5 + 0.5 * 63, 2 + 0.75 * 32);
  camera->SetViewUp(0, 0, 1);
  camera->SetViewAngle(70);
  camera->SetClippingRange(0.01, 200);
  return parctest::RenderAndCompare(window, mapper, argc, argv);
}
