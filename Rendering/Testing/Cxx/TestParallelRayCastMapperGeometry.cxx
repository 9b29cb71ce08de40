// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
// Regression image: the volume next to, and through, opaque geometry: a sphere crossing the
// volume and a plane behind it. Rays end at the depth buffer the geometry left.
#include "PARCTestScenes.h"

#include "vtkActor.h"
#include "vtkCamera.h"
#include "vtkPlaneSource.h"
#include "vtkPolyDataMapper.h"
#include "vtkProperty.h"
#include "vtkSphereSource.h"

int TestParallelRayCastMapperGeometry(int argc, char* argv[])
{
  vtkNew<vtkParallelRayCastMapper> mapper;
  mapper->SetInputData(parctest::ReadNeghip());
  vtkNew<vtkVolume> volume;
  volume->SetMapper(mapper);
  volume->SetProperty(parctest::NeghipProperty());

  vtkNew<vtkSphereSource> sphere;
  sphere->SetCenter(40, 30, 32);
  sphere->SetRadius(14);
  sphere->SetThetaResolution(48);
  sphere->SetPhiResolution(48);
  vtkNew<vtkPolyDataMapper> sphereMapper;
  sphereMapper->SetInputConnection(sphere->GetOutputPort());
  vtkNew<vtkActor> sphereActor;
  sphereActor->SetMapper(sphereMapper);
  sphereActor->GetProperty()->SetColor(0.3, 0.6, 1.0);

  vtkNew<vtkPlaneSource> plane;
  plane->SetOrigin(-20, -20, -10);
  plane->SetPoint1(90, -20, -10);
  plane->SetPoint2(-20, 90, -10);
  vtkNew<vtkPolyDataMapper> planeMapper;
  planeMapper->SetInputConnection(plane->GetOutputPort());
  vtkNew<vtkActor> planeActor;
  planeActor->SetMapper(planeMapper);
  planeActor->GetProperty()->SetColor(0.35, 0.35, 0.35);

  parctest::Window window(volume, 0.1, 0.1, 0.15);
  vtkRenderer* ren = window.Renderer;
  ren->AddActor(sphereActor);
  ren->AddActor(planeActor);
  ren->ResetCamera();
  ren->GetActiveCamera()->Azimuth(20);
  ren->GetActiveCamera()->Elevation(30);
  ren->GetActiveCamera()->Zoom(1.2);
  ren->ResetCameraClippingRange();
  return parctest::RenderAndCompare(window, mapper, argc, argv);
}
