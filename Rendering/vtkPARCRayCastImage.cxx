// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
#include "vtkPARCRayCastImage.h"

#include "vtkPARCRayGeometry.h"

#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkRayCastImageDisplayHelper.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace vtkparc
{
RayCastImage::RayCastImage()
{
  this->Display =
    vtkSmartPointer<vtkRayCastImageDisplayHelper>::Take(vtkRayCastImageDisplayHelper::New());
  if (this->Display)
  {
    this->Display->PreMultipliedColorsOn();
    this->Display->SetPixelScale(1.0);
  }
}

RayCastImage::~RayCastImage() = default;

void RayCastImage::Clear(int width, int height)
{
  this->Width = width;
  this->Height = height;
  this->RGBA.assign(4 * static_cast<std::size_t>(width) * height, 0.0f);
  this->Depth.assign(
    static_cast<std::size_t>(width) * height, std::numeric_limits<float>::infinity());
}

//------------------------------------------------------------------------------
const float* RayCastImage::CaptureOpaqueDepth(vtkRenderer* ren, const RayGeometry& g)
{
  const int* size = ren->GetSize();
  const int W = g.Width, H = g.Height;
  if (ren->GetNumberOfPropsRendered() <= 0 || !ren->GetRenderWindow() || size[0] <= 0 ||
    size[1] <= 0)
  {
    return nullptr;
  }
  const int* origin = ren->GetOrigin();
  std::vector<float> z(static_cast<std::size_t>(size[0]) * size[1]);
  if (!ren->GetRenderWindow()->GetZbufferData(
        origin[0], origin[1], origin[0] + size[0] - 1, origin[1] + size[1] - 1, z.data()))
  {
    return nullptr;
  }
  this->MaxDistance.assign(static_cast<std::size_t>(W) * H, std::numeric_limits<float>::infinity());
  for (int j = 0; j < H; ++j)
  {
    const int wy = std::min(
      size[1] - 1, static_cast<int>(std::lround(j * (size[1] - 1.0) / std::max(H - 1, 1))));
    for (int i = 0; i < W; ++i)
    {
      const int wx = std::min(
        size[0] - 1, static_cast<int>(std::lround(i * (size[0] - 1.0) / std::max(W - 1, 1))));
      const float zv = z[static_cast<std::size_t>(wy) * size[0] + wx];
      if (zv < 1.0f)
      {
        this->MaxDistance[static_cast<std::size_t>(j) * W + i] =
          static_cast<float>(g.DepthToDistance(i, j, zv));
      }
    }
  }
  return this->MaxDistance.data();
}

//------------------------------------------------------------------------------
void RayCastImage::DisplayOn(vtkRenderer* ren, vtkVolume* vol)
{
  // The whole image (the helper maps its first and last texel centres to the viewport's
  // edges, which is where the rays were cast), as premultiplied 8-bit RGBA.
  const int W = this->Width, H = this->Height;
  this->Bytes.resize(4 * static_cast<std::size_t>(W) * H);
  // Select-style clamps and plain pointers, so that the compiler vectorises the conversion
  // (with -fno-trapping-math for this file, see CMakeLists.txt); the same bytes as clamping
  // with std::min/max for every value the caster writes.
  const std::size_t n = this->Bytes.size();
  const float* rgba = this->RGBA.data();
  unsigned char* bytes = this->Bytes.data();
  for (std::size_t k = 0; k < n; ++k)
  {
    float v = rgba[k];
    v = v > 0.0f ? v : 0.0f;
    v = v < 1.0f ? v : 1.0f;
    bytes[k] = static_cast<unsigned char>(static_cast<int>(v * 255.0f + 0.5f));
  }
  int memory[2] = { W, H };
  int imageOrigin[2] = { 0, 0 };
  // Rays already end at opaque geometry: draw the image in front of it (near plane).
  this->Display->RenderTexture(
    vol, ren, memory, memory, memory, imageOrigin, 1e-6f, this->Bytes.data());
}

void RayCastImage::ReleaseGraphicsResources(vtkWindow* window)
{
  if (this->Display)
  {
    this->Display->ReleaseGraphicsResources(window);
  }
}

//------------------------------------------------------------------------------
vtkImageData* RayCastImage::GetImage()
{
  if (this->RGBA.empty())
  {
    return nullptr;
  }
  if (this->Stale || !this->Image)
  {
    auto image = vtkSmartPointer<vtkImageData>::New();
    image->SetDimensions(this->Width, this->Height, 1);
    vtkNew<vtkFloatArray> rgba, depth;
    rgba->SetName("RGBA");
    rgba->SetNumberOfComponents(4);
    rgba->SetNumberOfTuples(static_cast<vtkIdType>(this->Depth.size()));
    std::copy(this->RGBA.begin(), this->RGBA.end(), rgba->GetPointer(0));
    depth->SetName("Depth");
    depth->SetNumberOfTuples(static_cast<vtkIdType>(this->Depth.size()));
    std::copy(this->Depth.begin(), this->Depth.end(), depth->GetPointer(0));
    image->GetPointData()->SetScalars(rgba);
    image->GetPointData()->AddArray(depth);
    this->Image = image;
    this->Stale = false;
  }
  return this->Image;
}

} // namespace vtkparc
