// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   vtkPARCRayCastImage.h
 * @brief  The mapper's image: float RGBA and depth per ray, the opaque geometry's depth the
 *         rays end at, drawing it into the renderer's viewport, and GetLastImage().
 *
 * Ray (i, j) goes through the centre of pixel (i, j) (vtkPARCRayGeometry.h), and the image is
 * drawn as a texture whose texel edges lie on the viewport's edges, so that each texel covers
 * exactly its own pixel: nearest filtering when there is a ray per pixel (the pixel shows its
 * ray, nothing blended in), bilinear between ray centres when ImageSampleDistance casts fewer.
 * The float RGBA goes to the GPU as it is (no 8-bit texture on the way) and is blended with
 * ONE, ONE_MINUS_SRC_ALPHA (premultiplied colour), so the framebuffer rounds once.
 */
#ifndef vtkPARCRayCastImage_h
#define vtkPARCRayCastImage_h

#include "vtkPARCRenderingModule.h" // for export macro

#include "vtkSmartPointer.h" // for members
#include "vtkWeakPointer.h"  // for members

#include <memory> // for std::unique_ptr
#include <vector>

class vtkImageData;
class vtkOpenGLQuadHelper;
class vtkRenderer;
class vtkTextureObject;
class vtkWindow;

namespace vtkparc
{
struct RayGeometry;

class VTKPARCRENDERING_EXPORT RayCastImage
{
public:
  RayCastImage();
  ~RayCastImage();

  int Width = 0, Height = 0;
  std::vector<float> RGBA;  ///< premultiplied, 4 per ray, row by row
  std::vector<float> Depth; ///< world distance to the first visible sample; +inf where none

  /// Transparent and without depth, Width x Height.
  void Clear(int width, int height);

  /**
   * The opaque geometry already drawn in `renderer`'s window, as the world distance along
   * each ray of `geometry` at which it ends (+inf where there is none). Returns nullptr when
   * the renderer drew nothing or its z-buffer cannot be read.
   */
  const float* CaptureOpaqueDepth(vtkRenderer* renderer, const RayGeometry& geometry);
  /// The per-ray end distances (resized to Width x Height) that ranks share by broadcast.
  std::vector<float>& GetOpaqueDepth() { return this->MaxDistance; }

  /// Whether `renderer` draws into an OpenGL window (vtkOpenGLRenderWindow), where DisplayOn
  /// can draw.
  static bool CanDisplay(vtkRenderer* renderer);
  /**
   * Draw RGBA over the renderer's viewport, in front of its opaque geometry (the rays already
   * end at it, so no depth test) and without writing depth, as VTK's ray-cast display helper
   * does; the GL state it changes is restored.
   */
  void DisplayOn(vtkRenderer* renderer);
  void ReleaseGraphicsResources(vtkWindow* window);

  /// RGBA and Depth changed: the next GetImage() copies them again.
  void Modified() { this->Stale = true; }
  /// Point arrays "RGBA" (4 components) and "Depth"; nullptr before the first image.
  vtkImageData* GetImage();

private:
  RayCastImage(const RayCastImage&) = delete;
  RayCastImage& operator=(const RayCastImage&) = delete;

  std::vector<float> MaxDistance;
  vtkSmartPointer<vtkImageData> Image;
  bool Stale = true;
  vtkSmartPointer<vtkTextureObject> Texture;
  std::unique_ptr<vtkOpenGLQuadHelper> Quad;
  vtkWeakPointer<vtkWindow> DisplayWindow; ///< the window Texture and Quad were made for
};

} // namespace vtkparc

#endif
