// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
// Regression image: the 16-bit CT head (anisotropic spacing 1:1:2) with shading, parallel
// projection, and the gradient opacity left off.
#include "PARCTestScenes.h"
#include "vtkParallelRayCastMapper.h"

#include "vtkCamera.h"
#include "vtkRegressionTestImage.h"
#include "vtkRenderWindow.h"
#include "vtkRenderWindowInteractor.h"
#include "vtkRenderer.h"
#include "vtkVolume.h"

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
  vtkNew<vtkRenderer> ren;
  ren->AddVolume(volume);
  ren->SetBackground(0.05, 0.05, 0.1);
  vtkNew<vtkRenderWindow> rw;
  rw->SetSize(300, 300);
  rw->SetMultiSamples(0);
  rw->AddRenderer(ren);
  vtkNew<vtkRenderWindowInteractor> iren;
  iren->SetRenderWindow(rw);
  ren->GetActiveCamera()->ParallelProjectionOn();
  ren->GetActiveCamera()->SetViewUp(0, 0, -1); // slice 0 is the top of the head
  ren->GetActiveCamera()->SetPosition(0, -1, 0);
  ren->GetActiveCamera()->SetFocalPoint(0, 0, 0);
  ren->ResetCamera();
  ren->GetActiveCamera()->Azimuth(-35);
  ren->GetActiveCamera()->Elevation(10);
  ren->GetActiveCamera()->Zoom(1.3);
  ren->ResetCameraClippingRange();
  rw->Render();
  mapper->Print(std::cout);
  const int retVal = vtkRegressionTestImage(rw);
  if (retVal == vtkRegressionTester::DO_INTERACTOR)
  {
    iren->Start();
  }
  return !retVal;
}
