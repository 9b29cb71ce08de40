// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
// vtkPARCEXRWriter's pixel type and compression: for every lossless compression, a float image
// of seeded random bit patterns (plus NaN, infinities, -0, denormals, the largest floats) reads
// back bit for bit, and with HalfFloat its RGBA reads back as OpenEXR's half rounding of each
// value (depth stays float, bit for bit); the header says the compression and the channel types
// that were asked for.
#include "vtkPARCEXRWriter.h"

#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPointData.h"

#include "PARCTestCheck.h"

#include <Imath/half.h>
#include <ImfChannelList.h>
#include <ImfCompression.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace
{
/// The test helper that reads an EXR back: each named channel as float, in VTK's row order
/// (bottom row first), plus the header's compression and channel types.
struct EXRImage
{
  int Width = 0, Height = 0;
  Imf::Compression Compression = Imf::NO_COMPRESSION;
  std::vector<std::vector<float>> Channels;
  std::vector<Imf::PixelType> Types;
};

EXRImage ReadEXR(const std::string& path, const std::vector<const char*>& names)
{
  EXRImage image;
  Imf::InputFile file(path.c_str());
  const auto box = file.header().dataWindow();
  image.Width = box.max.x - box.min.x + 1;
  image.Height = box.max.y - box.min.y + 1;
  image.Compression = file.header().compression();
  std::vector<std::vector<float>> top(names.size());
  Imf::FrameBuffer frame;
  for (std::size_t k = 0; k < names.size(); ++k)
  {
    const Imf::Channel* channel = file.header().channels().findChannel(names[k]);
    image.Types.push_back(channel ? channel->type : Imf::NUM_PIXELTYPES);
    top[k].assign(static_cast<std::size_t>(image.Width) * image.Height, -12345.0f);
    frame.insert(names[k],
      Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(top[k].data()), sizeof(float),
        sizeof(float) * image.Width));
  }
  file.setFrameBuffer(frame);
  file.readPixels(box.min.y, box.max.y);
  for (auto& t : top)
  {
    std::vector<float> flipped(t.size());
    for (int y = 0; y < image.Height; ++y)
    {
      std::memcpy(flipped.data() + static_cast<std::size_t>(y) * image.Width,
        t.data() + static_cast<std::size_t>(image.Height - 1 - y) * image.Width,
        sizeof(float) * image.Width);
    }
    image.Channels.push_back(std::move(flipped));
  }
  return image;
}

std::uint32_t Bits(float f)
{
  std::uint32_t u;
  std::memcpy(&u, &f, sizeof u);
  return u;
}
} // anonymous namespace

int TestPARCEXRRoundTrip(int argc, char* argv[])
{
  std::string dir = ".";
  for (int i = 1; i + 1 < argc; ++i)
  {
    if (std::string(argv[i]) == "-T")
    {
      dir = argv[i + 1];
    }
  }
  const int w = 37, h = 23;
  vtkNew<vtkImageData> image;
  image->SetDimensions(w, h, 1);
  vtkNew<vtkFloatArray> rgba, depth;
  rgba->SetName("RGBA");
  rgba->SetNumberOfComponents(4);
  rgba->SetNumberOfTuples(w * h);
  depth->SetName("Depth");
  depth->SetNumberOfTuples(w * h);
  std::mt19937 rng(2026);
  const float special[] = { std::numeric_limits<float>::quiet_NaN(),
    std::numeric_limits<float>::infinity(), -std::numeric_limits<float>::infinity(), -0.0f, 0.0f,
    std::numeric_limits<float>::denorm_min(), std::numeric_limits<float>::min(),
    std::numeric_limits<float>::max(), -std::numeric_limits<float>::max(), 65504.0f, 1e-8f };
  const int nSpecial = static_cast<int>(sizeof(special) / sizeof(special[0]));
  for (vtkIdType p = 0; p < w * h; ++p)
  {
    for (int c = 0; c < 5; ++c)
    {
      float v;
      if (p < nSpecial)
      {
        v = special[(p + c) % nSpecial];
      }
      else if (p % 3 == 0)
      {
        // A random bit pattern (any float, NaNs with payloads included).
        const std::uint32_t u = rng();
        std::memcpy(&v, &u, sizeof v);
      }
      else
      {
        v = std::uniform_real_distribution<float>(0.0f, 1.0f)(rng); // what images hold
      }
      if (c < 4)
      {
        rgba->SetTypedComponent(p, c, v); // not through double: keeps NaN payloads
      }
      else
      {
        depth->SetValue(p, v);
      }
    }
  }
  image->GetPointData()->AddArray(rgba);
  image->GetPointData()->AddArray(depth);

  const Imf::Compression expected[] = { Imf::NO_COMPRESSION, Imf::RLE_COMPRESSION,
    Imf::ZIPS_COMPRESSION, Imf::ZIP_COMPRESSION, Imf::PIZ_COMPRESSION };
  for (int method = vtkPARCEXRWriter::NO_COMPRESSION; method <= vtkPARCEXRWriter::PIZ; ++method)
  {
    for (bool half : { false, true })
    {
      const std::string path = dir + "/TestPARCEXRRoundTrip-" + std::to_string(method) +
        (half ? "-half" : "-float") + ".exr";
      vtkNew<vtkPARCEXRWriter> writer;
      writer->SetInputData(image);
      writer->SetFileName(path.c_str());
      writer->SetCompression(method);
      writer->SetHalfFloat(half);
      writer->Write();
      EXRImage back;
      try
      {
        back = ReadEXR(path, { "R", "G", "B", "A", "Z" });
      }
      catch (const std::exception& e)
      {
        PARC_CHECK(false, "method %d half %d: cannot read back: %s", method, half, e.what());
        continue;
      }
      PARC_CHECK(
        back.Width == w && back.Height == h, "method %d: %d x %d", method, back.Width, back.Height);
      PARC_CHECK(back.Compression == expected[method], "method %d: the file says compression %d",
        method, static_cast<int>(back.Compression));
      for (int c = 0; c < 5; ++c)
      {
        const Imf::PixelType want = c < 4 && half ? Imf::HALF : Imf::FLOAT;
        PARC_CHECK(back.Types[c] == want, "method %d half %d channel %d: pixel type %d", method,
          half, c, static_cast<int>(back.Types[c]));
      }
      if (back.Width != w || back.Height != h)
      {
        continue;
      }
      int differ = 0;
      for (vtkIdType p = 0; p < w * h; ++p)
      {
        for (int c = 0; c < 5; ++c)
        {
          const float v = c < 4 ? rgba->GetTypedComponent(p, c) : depth->GetValue(p);
          const float got = back.Channels[c][p];
          bool same;
          if (c < 4 && half)
          {
            // The writer rounds with Imath's half(float), to nearest even;
            // a NaN stays a NaN (its payload need not survive 16 bits).
            const float want = static_cast<float>(Imath::half(v));
            same = std::isnan(want) ? std::isnan(got) : Bits(got) == Bits(want);
          }
          else
          {
            same = Bits(got) == Bits(v); // bit for bit, NaN payloads and -0 included
          }
          if (!same && differ++ < 3)
          {
            std::printf("FAIL method %d half %d pixel %lld channel %d: wrote %a (0x%08x), read "
                        "%a (0x%08x)\n",
              method, half, static_cast<long long>(p), c, v, Bits(v), got, Bits(got));
          }
        }
      }
      PARC_CHECK(differ == 0, "method %d half %d: %d values differ", method, half, differ);
      std::remove(path.c_str());
    }
  }
  return parctest::Failures() ? 1 : 0;
}
