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
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <dirent.h>
#include <sys/stat.h>
#include <unistd.h>

namespace
{
std::string Contents(const std::string& path)
{
  std::ifstream in(path, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return in ? os.str() : std::string("(missing)");
}

// Files in `dir` whose names start with "." and end with ".tmp" (the writer's temporaries).
// This process's temporaries (".<pid>-XXXXXX.tmp"): other tests write in the same directory
// at the same time under ctest -j, and their temporaries are theirs.
int Temporaries(const std::string& dir)
{
  int n = 0;
  const std::string ours = "." + std::to_string(static_cast<long>(getpid())) + "-";
  if (DIR* d = opendir(dir.c_str()))
  {
    while (dirent* e = readdir(d))
    {
      const std::string name = e->d_name;
      n += name.size() > ours.size() + 4 && name.compare(0, ours.size(), ours) == 0 &&
        name.compare(name.size() - 4, 4, ".tmp") == 0;
    }
    closedir(d);
  }
  return n;
}
} // anonymous namespace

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

  // The temporary: a legal 255-byte name works (no suffix appended to it), a user's own
  // "X.exr.part" is left alone, two writers to one target do not collide, and no temporary
  // is left behind, also after a failure.
  vtkNew<vtkTest::ErrorObserver> fileErrors;
  auto writeTo = [&](vtkPARCEXRWriter* wr, const std::string& target)
  {
    wr->SetInputData(image);
    wr->SetFileName(target.c_str());
    wr->Write();
  };
  vtkNew<vtkPARCEXRWriter> named;
  named->AddObserver(vtkCommand::ErrorEvent, fileErrors);
  const std::string longName = dir + "/" + std::string(251, 'n') + ".exr"; // 255 bytes
  std::remove(longName.c_str());
  writeTo(named, longName);
  struct stat st;
  if (fileErrors->GetError() || stat(longName.c_str(), &st) != 0 || st.st_size == 0)
  {
    std::printf("FAIL a 255-byte file name: error %d, %s\n", fileErrors->GetError(),
      fileErrors->GetErrorMessage().c_str());
    ++failures;
  }
  std::remove(longName.c_str());
  const std::string part = path + ".part";
  {
    std::ofstream mine(part, std::ios::binary);
    mine << "the user's own file";
  }
  fileErrors->Clear();
  writeTo(named, path);
  if (fileErrors->GetError() || Contents(part) != "the user's own file")
  {
    std::printf("FAIL the user's %s was overwritten or removed (now: %s)\n", part.c_str(),
      Contents(part).c_str());
    ++failures;
  }
  std::remove(part.c_str());
  // Two writers, two threads, one target: every write succeeds and the file stays whole.
  vtkNew<vtkImageData> copy;
  copy->DeepCopy(image);
  vtkNew<vtkPARCEXRWriter> first, second;
  vtkNew<vtkTest::ErrorObserver> firstErrors, secondErrors;
  first->AddObserver(vtkCommand::ErrorEvent, firstErrors);
  second->AddObserver(vtkCommand::ErrorEvent, secondErrors);
  first->SetInputData(image);
  second->SetInputData(copy);
  first->SetFileName(path.c_str());
  second->SetFileName(path.c_str());
  first->Update();
  second->Update();
  auto repeat = [](vtkPARCEXRWriter* wr)
  {
    for (int k = 0; k < 40; ++k)
    {
      wr->Write();
    }
  };
  std::thread a(repeat, first.GetPointer()), b(repeat, second.GetPointer());
  a.join();
  b.join();
  if (firstErrors->GetError() || secondErrors->GetError())
  {
    std::printf("FAIL two writers to one target: %s%s\n", firstErrors->GetErrorMessage().c_str(),
      secondErrors->GetErrorMessage().c_str());
    ++failures;
  }
  try
  {
    Imf::InputFile check(path.c_str());
    if (check.header().dataWindow().max.x != w - 1)
    {
      std::printf("FAIL two writers to one target: a broken file\n");
      ++failures;
    }
  }
  catch (const std::exception& e)
  {
    std::printf("FAIL two writers to one target: cannot read the file back: %s\n", e.what());
    ++failures;
  }
  // A target that cannot be replaced (a directory): an error, and only our temporary goes.
  const std::string directoryTarget = dir + "/TestPARCEXRWriterDirectory.exr";
  mkdir(directoryTarget.c_str(), 0755);
  fileErrors->Clear();
  writeTo(named, directoryTarget);
  if (!fileErrors->GetError())
  {
    std::printf("FAIL writing over a directory raised no error\n");
    ++failures;
  }
  rmdir(directoryTarget.c_str());
  if (Temporaries(dir) != 0)
  {
    std::printf("FAIL %d temporary file(s) left in %s\n", Temporaries(dir), dir.c_str());
    ++failures;
  }
  std::printf("%d mismatches\n", failures);
  return failures == 0 ? 0 : 1;
}
