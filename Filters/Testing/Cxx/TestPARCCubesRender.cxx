// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
// Regression image: the non-empty level-4 PARC cubes of neghip (opacity function > 0 above
// 40) as boundary faces with edges, over the volume's outline.
#include "vtkPARCCubeFilter.h"

#include "vtkActor.h"
#include "vtkCamera.h"
#include "vtkImageReader2.h"
#include "vtkNew.h"
#include "vtkOutlineFilter.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPolyDataMapper.h"
#include "vtkProperty.h"
#include "vtkRegressionTestImage.h"
#include "vtkRenderWindow.h"
#include "vtkRenderWindowInteractor.h"
#include "vtkRenderer.h"

#include <cstdio>

int TestPARCCubesRender(int argc, char* argv[])
{
  vtkNew<vtkImageReader2> reader;
  reader->SetFileName(VTKPARC_DATA_DIR "/neghip_64x64x64_uint8.raw");
  reader->SetFileDimensionality(3);
  reader->SetDataScalarTypeToUnsignedChar();
  reader->SetDataExtent(0, 63, 0, 63, 0, 63);
  reader->SetDataSpacing(1, 1, 1);
  reader->FileLowerLeftOn(); // the raw file is x fastest, y up: no flip

  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->AddPoint(0, 0);
  opacity->AddPoint(40, 0);
  opacity->AddPoint(255, 1);
  vtkNew<vtkPARCCubeFilter> cubes;
  cubes->SetInputConnection(reader->GetOutputPort());
  cubes->SetLevel(4);
  cubes->UseOpacityFunctionOn();
  cubes->SetOpacityFunction(opacity);
  cubes->BoundaryFacesOnlyOn();
  cubes->Update();
  std::printf("neghip level 4: %lld non-empty cubes, %lld boundary faces\n",
    static_cast<long long>(cubes->GetNumberOfNonEmptyCubes()),
    static_cast<long long>(cubes->GetOutput()->GetNumberOfCells()));

  vtkNew<vtkPolyDataMapper> cubeMapper;
  cubeMapper->SetInputConnection(cubes->GetOutputPort());
  cubeMapper->ScalarVisibilityOff();
  vtkNew<vtkActor> cubeActor;
  cubeActor->SetMapper(cubeMapper);
  cubeActor->GetProperty()->SetColor(0.95, 0.65, 0.25);
  cubeActor->GetProperty()->EdgeVisibilityOn();
  cubeActor->GetProperty()->SetEdgeColor(0.3, 0.15, 0.05);

  vtkNew<vtkOutlineFilter> outline;
  outline->SetInputConnection(reader->GetOutputPort());
  vtkNew<vtkPolyDataMapper> outlineMapper;
  outlineMapper->SetInputConnection(outline->GetOutputPort());
  vtkNew<vtkActor> outlineActor;
  outlineActor->SetMapper(outlineMapper);
  outlineActor->GetProperty()->SetColor(1, 1, 1);
  outlineActor->GetProperty()->SetLineWidth(2);

  vtkNew<vtkRenderer> ren;
  ren->AddActor(cubeActor);
  ren->AddActor(outlineActor);
  ren->SetBackground(0.1, 0.12, 0.18);
  vtkNew<vtkRenderWindow> rw;
  rw->SetSize(400, 400);
  rw->SetMultiSamples(0);
  rw->AddRenderer(ren);
  vtkNew<vtkRenderWindowInteractor> iren;
  iren->SetRenderWindow(rw);
  ren->ResetCamera();
  ren->GetActiveCamera()->Azimuth(35);
  ren->GetActiveCamera()->Elevation(25);
  ren->ResetCameraClippingRange();
  rw->Render();

  const int retVal = vtkRegressionTestImage(rw);
  if (retVal == vtkRegressionTester::DO_INTERACTOR)
  {
    iren->Start();
  }
  return !retVal;
}
