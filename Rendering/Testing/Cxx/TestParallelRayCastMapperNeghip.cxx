// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
// Regression image: neghip, perspective camera outside the volume, composite with opacity
// correction, PARC skipping on.
#include "PARCTestScenes.h"
#include "vtkParallelRayCastMapper.h"

#include "vtkCamera.h"
#include "vtkRegressionTestImage.h"
#include "vtkRenderWindow.h"
#include "vtkRenderWindowInteractor.h"
#include "vtkRenderer.h"
#include "vtkVolume.h"

int TestParallelRayCastMapperNeghip(int argc, char* argv[])
{
  vtkNew<vtkParallelRayCastMapper> mapper;
  mapper->SetInputData(parctest::ReadNeghip());
  vtkNew<vtkVolume> volume;
  volume->SetMapper(mapper);
  volume->SetProperty(parctest::NeghipProperty());
  vtkNew<vtkRenderer> ren;
  ren->AddVolume(volume);
  ren->SetBackground(0.1, 0.1, 0.15);
  vtkNew<vtkRenderWindow> rw;
  rw->SetSize(300, 300);
  rw->SetMultiSamples(0);
  rw->AddRenderer(ren);
  vtkNew<vtkRenderWindowInteractor> iren;
  iren->SetRenderWindow(rw);
  ren->ResetCamera();
  ren->GetActiveCamera()->Azimuth(30);
  ren->GetActiveCamera()->Elevation(20);
  ren->GetActiveCamera()->Zoom(1.6);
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
