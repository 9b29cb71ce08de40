// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
// Write a float RGBA + depth image, read it back with OpenEXR itself, compare every channel
// (and the row order); bad input is an error and leaves no file.
#include "vtkPARCEXRWriter.h"

#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkTestErrorObserver.h"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

int TestPARCEXRWriter(int argc, char* argv[])
{
  std::string dir = ".";
  for (int i = 1; i + 1 < argc; ++i)
  {
    if (std::string(argv[i]) == "-T")
    {
      dir = argv[i + 1];
    }
  }
  const std::string path = dir + "/TestPARCEXRWriter.exr";
  const int w = 7, h = 5;
  vtkNew<vtkImageData> image;
  image->SetDimensions(w, h, 1);
  vtkNew<vtkFloatArray> rgba, depth;
  rgba->SetName("RGBA");
  rgba->SetNumberOfComponents(4);
  rgba->SetNumberOfTuples(w * h);
  depth->SetName("Depth");
  depth->SetNumberOfTuples(w * h);
  for (int y = 0; y < h; ++y)
  {
    for (int x = 0; x < w; ++x)
    {
      const int p = x + w * y;
      const float v[4] = { 0.1f * x, 0.01f * y, 0.5f, 1.0f / (1 + p) };
      rgba->SetTypedTuple(p, v);
      depth->SetValue(p, p == 0 ? INFINITY : 3.5f * p);
    }
  }
  image->GetPointData()->AddArray(rgba);
  image->GetPointData()->AddArray(depth);
  vtkNew<vtkPARCEXRWriter> writer;
  writer->SetInputData(image);
  writer->SetFileName(path.c_str());
  writer->Write();

  int failures = 0;
  try
  {
    Imf::InputFile file(path.c_str());
    const auto box = file.header().dataWindow();
    const int fw = box.max.x - box.min.x + 1, fh = box.max.y - box.min.y + 1;
    if (fw != w || fh != h || !file.header().channels().findChannel("Z"))
    {
      std::printf("FAIL size %d x %d or no Z channel\n", fw, fh);
      return 1;
    }
    std::vector<float> c[5];
    Imf::FrameBuffer frame;
    const char* names[5] = { "R", "G", "B", "A", "Z" };
    for (int k = 0; k < 5; ++k)
    {
      c[k].resize(w * h);
      frame.insert(names[k],
        Imf::Slice(
          Imf::FLOAT, reinterpret_cast<char*>(c[k].data()), sizeof(float), sizeof(float) * w));
    }
    file.setFrameBuffer(frame);
    file.readPixels(box.min.y, box.max.y);
    for (int y = 0; y < h; ++y)
    {
      for (int x = 0; x < w; ++x)
      {
        const int vtkPixel = x + w * (h - 1 - y); // EXR row 0 is the top
        float expected[4];
        rgba->GetTypedTuple(vtkPixel, expected);
        for (int k = 0; k < 4; ++k)
        {
          failures += c[k][x + w * y] != expected[k];
        }
        failures += c[4][x + w * y] != depth->GetValue(vtkPixel);
      }
    }
  }
  catch (const std::exception& e)
  {
    std::printf("FAIL cannot read back: %s\n", e.what());
    return 1;
  }

  // Bad input: a 3D image, and no colour array.
  vtkNew<vtkTest::ErrorObserver> errors;
  writer->AddObserver(vtkCommand::ErrorEvent, errors);
  vtkNew<vtkImageData> volume;
  volume->SetDimensions(2, 2, 2);
  writer->SetInputData(volume);
  writer->SetFileName((dir + "/TestPARCEXRWriterBad.exr").c_str());
  writer->Write();
  FILE* f = std::fopen((dir + "/TestPARCEXRWriterBad.exr").c_str(), "rb");
  if (!errors->GetError() || f)
  {
    std::printf("FAIL bad input wrote a file or raised no error\n");
    ++failures;
  }
  if (f)
  {
    std::fclose(f);
  }
  std::printf("%d mismatches\n", failures);
  return failures == 0 ? 0 : 1;
}
