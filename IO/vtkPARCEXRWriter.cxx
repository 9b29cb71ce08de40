// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
#include "vtkPARCEXRWriter.h"

#include "vtkDataArray.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"

#include <Imath/half.h>
#include <ImfChannelList.h>
#include <ImfCompression.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfOutputFile.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

#include <sys/stat.h>
#include <unistd.h>

vtkStandardNewMacro(vtkPARCEXRWriter);

//------------------------------------------------------------------------------
vtkPARCEXRWriter::vtkPARCEXRWriter()
{
  this->SetColorArrayName("RGBA");
  this->SetDepthArrayName("Depth");
}

vtkPARCEXRWriter::~vtkPARCEXRWriter()
{
  this->SetFileName(nullptr);
  this->SetColorArrayName(nullptr);
  this->SetDepthArrayName(nullptr);
}

int vtkPARCEXRWriter::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkImageData");
  return 1;
}

//------------------------------------------------------------------------------
void vtkPARCEXRWriter::WriteData()
{
  vtkImageData* image = vtkImageData::SafeDownCast(this->GetInput());
  if (!image)
  {
    vtkErrorMacro(<< "No input image.");
    return;
  }
  if (!this->FileName || !*this->FileName)
  {
    vtkErrorMacro(<< "No FileName.");
    return;
  }
  int dims[3];
  image->GetDimensions(dims);
  if (dims[0] < 1 || dims[1] < 1 || dims[2] != 1)
  {
    vtkErrorMacro(<< "The input must be a non-empty 2D image; its dimensions are " << dims[0]
                  << " x " << dims[1] << " x " << dims[2] << ".");
    return;
  }
  vtkDataArray* color =
    this->ColorArrayName ? image->GetPointData()->GetArray(this->ColorArrayName) : nullptr;
  if (!color || color->GetNumberOfComponents() != 4)
  {
    vtkErrorMacro(<< "The input has no 4-component array '"
                  << (this->ColorArrayName ? this->ColorArrayName : "") << "'.");
    return;
  }
  vtkDataArray* depth =
    this->DepthArrayName ? image->GetPointData()->GetArray(this->DepthArrayName) : nullptr;
  if (depth && depth->GetNumberOfComponents() != 1)
  {
    vtkErrorMacro(<< "Array '" << this->DepthArrayName << "' must have one component.");
    return;
  }
  const int w = dims[0], h = dims[1];
  // Float copies (any input type), rows flipped: EXR stores the top row first. Float arrays
  // are copied as floats, not through double: a float -> double -> float round trip quiets a
  // signalling NaN, and the file must hold the image's bits.
  auto component = [](vtkDataArray* a, vtkIdType t, int c)
  {
    if (vtkFloatArray* f = vtkFloatArray::FastDownCast(a))
    {
      return f->GetTypedComponent(t, c);
    }
    return static_cast<float>(a->GetComponent(t, c));
  };
  std::vector<float> rgba(4 * static_cast<std::size_t>(w) * h), z;
  if (depth)
  {
    z.resize(static_cast<std::size_t>(w) * h);
  }
  for (int y = 0; y < h; ++y)
  {
    for (int x = 0; x < w; ++x)
    {
      const vtkIdType src = x + static_cast<vtkIdType>(w) * y;
      const std::size_t dst = x + static_cast<std::size_t>(w) * (h - 1 - y);
      for (int c = 0; c < 4; ++c)
      {
        rgba[4 * dst + c] = component(color, src, c);
      }
      if (depth)
      {
        z[dst] = component(depth, src, 0);
      }
    }
  }
  // Half output: OpenEXR does not convert a float frame buffer into half channels on write, so
  // the RGBA is rounded here (Imath::half: round to nearest even, as OpenEXR reads it back).
  std::vector<Imath::half> rgbaHalf;
  if (this->HalfFloat)
  {
    rgbaHalf.assign(rgba.begin(), rgba.end());
  }
  const std::string target = this->FileName;
  // A temporary of our own, unique, with a short name, in the target's directory (so that the
  // rename is atomic and a name as long as the file system allows still works): never a
  // name another file or another writer could hold.
  const std::size_t slash = target.rfind('/');
  std::string pattern = (slash == std::string::npos ? std::string() : target.substr(0, slash + 1)) +
    "." + std::to_string(static_cast<long>(getpid())) + "-XXXXXX.tmp";
  std::vector<char> name(pattern.begin(), pattern.end());
  name.push_back('\0');
  const int fd = mkstemps(name.data(), 4);
  if (fd < 0)
  {
    vtkErrorMacro(<< "Cannot write " << target << ": cannot create a temporary file in its "
                  << "directory (" << std::strerror(errno) << ").");
    return;
  }
  const std::string temporary(name.data());
  // mkstemps makes the file private (0600); give it the mode a new file would get.
  const mode_t mask = umask(0);
  umask(mask);
  fchmod(fd, 0666 & ~mask);
  close(fd);
  try
  {
    Imf::Header header(w, h);
    const Imf::Compression methods[] = { Imf::NO_COMPRESSION, Imf::RLE_COMPRESSION,
      Imf::ZIPS_COMPRESSION, Imf::ZIP_COMPRESSION, Imf::PIZ_COMPRESSION };
    header.compression() = methods[this->Compression];
    const char* names[4] = { "R", "G", "B", "A" };
    Imf::FrameBuffer frame;
    for (int c = 0; c < 4; ++c)
    {
      if (this->HalfFloat)
      {
        header.channels().insert(names[c], Imf::Channel(Imf::HALF));
        frame.insert(names[c],
          Imf::Slice(Imf::HALF, reinterpret_cast<char*>(rgbaHalf.data() + c),
            4 * sizeof(Imath::half), 4 * sizeof(Imath::half) * w));
      }
      else
      {
        header.channels().insert(names[c], Imf::Channel(Imf::FLOAT));
        frame.insert(names[c],
          Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(rgba.data() + c), 4 * sizeof(float),
            4 * sizeof(float) * w));
      }
    }
    if (depth)
    {
      header.channels().insert("Z", Imf::Channel(Imf::FLOAT));
      frame.insert("Z",
        Imf::Slice(
          Imf::FLOAT, reinterpret_cast<char*>(z.data()), sizeof(float), sizeof(float) * w));
    }
    {
      Imf::OutputFile file(temporary.c_str(), header);
      file.setFrameBuffer(frame);
      file.writePixels(h);
    }
    if (std::rename(temporary.c_str(), target.c_str()) != 0)
    {
      const int error = errno;
      std::remove(temporary.c_str());
      vtkErrorMacro(<< "Cannot move the written file to " << target << " (" << std::strerror(error)
                    << ").");
    }
  }
  catch (const std::exception& e)
  {
    std::remove(temporary.c_str());
    vtkErrorMacro(<< "Cannot write " << target << ": " << e.what());
  }
}

//------------------------------------------------------------------------------
void vtkPARCEXRWriter::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << (this->FileName ? this->FileName : "(none)") << "\n";
  os << indent << "ColorArrayName: " << (this->ColorArrayName ? this->ColorArrayName : "(none)")
     << "\n";
  os << indent << "DepthArrayName: " << (this->DepthArrayName ? this->DepthArrayName : "(none)")
     << "\n";
  os << indent << "HalfFloat: " << this->HalfFloat << "\n";
  os << indent << "Compression: " << this->Compression << "\n";
}
