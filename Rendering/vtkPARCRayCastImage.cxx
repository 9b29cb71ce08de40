// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
#include "vtkPARCRayCastImage.h"

#include "vtkPARCRayGeometry.h"

#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkOpenGLQuadHelper.h"
#include "vtkOpenGLRenderUtilities.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkOpenGLShaderCache.h"
#include "vtkOpenGLState.h"
#include "vtkPointData.h"
#include "vtkRenderer.h"
#include "vtkShaderProgram.h"
#include "vtkTextureObject.h"
#include "vtk_glew.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace vtkparc
{
RayCastImage::RayCastImage() = default;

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
  // Each ray takes the depth of the window pixel its NDC position falls in (its own pixel
  // with one ray per pixel).
  const auto windowPixel = [](double ndc, int pixels)
  {
    return std::min(
      pixels - 1, std::max(0, static_cast<int>(std::floor((ndc + 1) * 0.5 * pixels))));
  };
  this->MaxDistance.assign(static_cast<std::size_t>(W) * H, std::numeric_limits<float>::infinity());
  for (int j = 0; j < H; ++j)
  {
    for (int i = 0; i < W; ++i)
    {
      double x, y;
      g.PixelToNDC(i, j, x, y);
      const int wx = windowPixel(x, size[0]), wy = windowPixel(y, size[1]);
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
bool RayCastImage::CanDisplay(vtkRenderer* ren)
{
  return ren && vtkOpenGLRenderWindow::SafeDownCast(ren->GetRenderWindow());
}

void RayCastImage::DisplayOn(vtkRenderer* ren)
{
  auto* window = vtkOpenGLRenderWindow::SafeDownCast(ren->GetRenderWindow());
  const int W = this->Width, H = this->Height;
  if (!window || W <= 0 || H <= 0 || this->RGBA.size() != 4 * static_cast<std::size_t>(W) * H)
  {
    return;
  }
  if (window != this->DisplayWindow)
  {
    // Drawn into another window before (which may be gone, with its shader cache): the
    // texture and the program belong to that context.
    if (this->DisplayWindow)
    {
      this->ReleaseGraphicsResources(this->DisplayWindow);
    }
    this->Quad.reset();
    this->DisplayWindow = window;
  }
  if (!this->Texture)
  {
    this->Texture = vtkSmartPointer<vtkTextureObject>::New();
  }
  vtkTextureObject* texture = this->Texture;
  texture->SetContext(window);
  // A ray per pixel: each pixel shows its own texel, exactly. Fewer rays (ImageSampleDistance
  // > 1): bilinear between the ray centres, which lie on the texel centres.
  const int* size = ren->GetSize();
  const int filter =
    size[0] == W && size[1] == H ? vtkTextureObject::Nearest : vtkTextureObject::Linear;
  texture->SetMinificationFilter(filter);
  texture->SetMagnificationFilter(filter);
  texture->SetWrapS(vtkTextureObject::ClampToEdge);
  texture->SetWrapT(vtkTextureObject::ClampToEdge);
  if (!texture->Create2DFromRaw(W, H, 4, VTK_FLOAT, this->RGBA.data()))
  {
    return;
  }

  if (!this->Quad)
  {
    // The full-viewport quad's texture coordinates run from 0 to 1: texel edges on the
    // viewport's edges, texel (i, j) over pixel (i, j).
    std::string fs = vtkOpenGLRenderUtilities::GetFullScreenQuadFragmentShaderTemplate();
    vtkShaderProgram::Substitute(fs, "//VTK::FSQ::Decl", "uniform sampler2D rays;");
    vtkShaderProgram::Substitute(
      fs, "//VTK::FSQ::Impl", "gl_FragData[0] = texture2D(rays, texCoord);");
    this->Quad.reset(new vtkOpenGLQuadHelper(
      window, vtkOpenGLRenderUtilities::GetFullScreenQuadVertexShader().c_str(), fs.c_str(), ""));
  }
  else
  {
    window->GetShaderCache()->ReadyShaderProgram(this->Quad->Program);
  }
  if (!this->Quad->Program || !this->Quad->Program->GetCompiled())
  {
    return; // VTK's shader cache has reported why
  }

  vtkOpenGLState* state = window->GetState();
  vtkOpenGLState::ScopedglEnableDisable depthTest(state, GL_DEPTH_TEST);
  vtkOpenGLState::ScopedglEnableDisable blend(state, GL_BLEND);
  vtkOpenGLState::ScopedglDepthMask depthMask(state);
  vtkOpenGLState::ScopedglBlendFuncSeparate blendFunc(state);
  // The rays already end at the opaque geometry's depth: draw over everything, leave the
  // depth buffer to the geometry (VTK's volumes do not write depth either).
  state->vtkglDisable(GL_DEPTH_TEST);
  state->vtkglDepthMask(GL_FALSE);
  state->vtkglEnable(GL_BLEND);
  // Premultiplied colour over what is there, alpha too (for a transparent background).
  state->vtkglBlendFunc(GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  texture->Activate();
  this->Quad->Program->SetUniformi("rays", texture->GetTextureUnit());
  this->Quad->Render();
  texture->Deactivate();
}

void RayCastImage::ReleaseGraphicsResources(vtkWindow* window)
{
  if (this->Texture)
  {
    this->Texture->ReleaseGraphicsResources(window);
  }
  if (this->Quad)
  {
    // vtkOpenGLQuadHelper is to be destroyed when its resources go.
    this->Quad->ReleaseGraphicsResources(window);
    this->Quad.reset();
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
