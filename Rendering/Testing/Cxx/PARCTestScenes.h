// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
// Shared scenes for the renderer's tests: the volumes from Data/ and their transfer functions.
#ifndef PARCTestScenes_h
#define PARCTestScenes_h

#include "vtkColorTransferFunction.h"
#include "vtkImageData.h"
#include "vtkImageReader2.h"
#include "vtkLZMADataCompressor.h"
#include "vtkNew.h"
#include "vtkParallelRayCastMapper.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkRegressionTestImage.h"
#include "vtkRenderWindow.h"
#include "vtkRenderWindowInteractor.h"
#include "vtkRenderer.h"
#include "vtkSmartPointer.h"
#include "vtkUnsignedShortArray.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <iterator>
#include <vector>

namespace parctest
{
inline vtkSmartPointer<vtkImageData> ReadNeghip()
{
  vtkNew<vtkImageReader2> reader;
  reader->SetFileName(VTKPARC_DATA_DIR "/neghip_64x64x64_uint8.raw");
  reader->SetFileDimensionality(3);
  reader->SetDataScalarTypeToUnsignedChar();
  reader->SetDataExtent(0, 63, 0, 63, 0, 63);
  reader->FileLowerLeftOn();
  reader->Update();
  return reader->GetOutput();
}

// The CT head (256 x 256 x 113, 16-bit big-endian, spacing 1:1:2) from its xz file.
inline vtkSmartPointer<vtkImageData> ReadCTHead()
{
  std::ifstream in(VTKPARC_DATA_DIR "/CThead_256x256x113_uint16be.raw.xz", std::ios::binary);
  std::vector<unsigned char> packed(
    (std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t n = 256u * 256u * 113u;
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(256, 256, 113);
  image->SetSpacing(1, 1, 2);
  image->AllocateScalars(VTK_UNSIGNED_SHORT, 1);
  auto* p = static_cast<std::uint16_t*>(image->GetPointData()->GetScalars()->GetVoidPointer(0));
  vtkNew<vtkLZMADataCompressor> xz;
  const std::size_t got =
    xz->Uncompress(packed.data(), packed.size(), reinterpret_cast<unsigned char*>(p), 2 * n);
  if (got != 2 * n)
  {
    std::printf("cannot decompress the CT head (%zu of %zu bytes)\n", got, 2 * n);
    return nullptr;
  }
  for (std::size_t i = 0; i < n; ++i)
  {
    p[i] = static_cast<std::uint16_t>((p[i] >> 8) | (p[i] << 8));
  }
  return image;
}

inline vtkSmartPointer<vtkVolumeProperty> NeghipProperty()
{
  vtkNew<vtkColorTransferFunction> color;
  color->AddRGBPoint(0, 0, 0, 0);
  color->AddRGBPoint(40, 0.9, 0.3, 0.1);
  color->AddRGBPoint(120, 1, 0.9, 0.4);
  color->AddRGBPoint(255, 1, 1, 1);
  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->AddPoint(0, 0);
  opacity->AddPoint(40, 0);
  opacity->AddPoint(255, 0.6);
  auto property = vtkSmartPointer<vtkVolumeProperty>::New();
  property->SetColor(color);
  property->SetScalarOpacity(opacity);
  property->SetInterpolationTypeToLinear();
  return property;
}

// Skin faint and bone solid, shaded.
inline vtkSmartPointer<vtkVolumeProperty> CTHeadProperty()
{
  vtkNew<vtkColorTransferFunction> color;
  color->AddRGBPoint(0, 0, 0, 0);
  color->AddRGBPoint(600, 0.75, 0.45, 0.35);
  color->AddRGBPoint(1100, 0.95, 0.85, 0.75);
  color->AddRGBPoint(2000, 1, 1, 0.95);
  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->AddPoint(0, 0);
  opacity->AddPoint(500, 0);
  opacity->AddPoint(700, 0.03);
  opacity->AddPoint(1050, 0.03);
  opacity->AddPoint(1250, 0.8);
  opacity->AddPoint(3300, 0.9);
  auto property = vtkSmartPointer<vtkVolumeProperty>::New();
  property->SetColor(color);
  property->SetScalarOpacity(opacity);
  property->SetInterpolationTypeToLinear();
  property->ShadeOn();
  property->SetAmbient(0.2);
  property->SetDiffuse(0.8);
  property->SetSpecular(0.3);
  property->SetSpecularPower(20);
  return property;
}
// A 300 x 300 window with one renderer holding `volume` (mapper and property set).
struct Window
{
  vtkNew<vtkRenderer> Renderer;
  vtkNew<vtkRenderWindow> RenderWindow;
  vtkNew<vtkRenderWindowInteractor> Interactor;

  Window(vtkVolume* volume, double r, double g, double b)
  {
    this->Renderer->AddVolume(volume);
    this->Renderer->SetBackground(r, g, b);
    this->RenderWindow->SetSize(300, 300);
    this->RenderWindow->SetMultiSamples(0);
    this->RenderWindow->AddRenderer(this->Renderer);
    this->Interactor->SetRenderWindow(this->RenderWindow);
  }
};

// Render, print the mapper's counters, compare with the baseline: the test's return value.
inline int RenderAndCompare(Window& w, vtkParallelRayCastMapper* mapper, int argc, char* argv[])
{
  w.RenderWindow->Render();
  mapper->Print(std::cout);
  const int retVal = vtkRegressionTestImage(w.RenderWindow);
  if (retVal == vtkRegressionTester::DO_INTERACTOR)
  {
    w.Interactor->Start();
  }
  return !retVal;
}
} // namespace parctest

#endif
