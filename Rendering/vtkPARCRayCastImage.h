// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   vtkPARCRayCastImage.h
 * @brief  The mapper's image: float RGBA and depth per ray, the opaque geometry's depth the
 *         rays end at, drawing through vtkRayCastImageDisplayHelper, and GetLastImage().
 */
#ifndef vtkPARCRayCastImage_h
#define vtkPARCRayCastImage_h

#include "vtkPARCRenderingModule.h" // for export macro

#include "vtkSmartPointer.h" // for members

#include <vector>

class vtkImageData;
class vtkRayCastImageDisplayHelper;
class vtkRenderer;
class vtkVolume;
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

  /// Whether a display helper override is registered (VTK::RenderingVolumeOpenGL2).
  bool CanDisplay() const { return this->Display != nullptr; }
  /// Draw RGBA over the renderer's viewport, in front of its opaque geometry.
  void DisplayOn(vtkRenderer* renderer, vtkVolume* volume);
  void ReleaseGraphicsResources(vtkWindow* window);

  /// RGBA and Depth changed: the next GetImage() copies them again.
  void Modified() { this->Stale = true; }
  /// Point arrays "RGBA" (4 components) and "Depth"; nullptr before the first image.
  vtkImageData* GetImage();

private:
  RayCastImage(const RayCastImage&) = delete;
  RayCastImage& operator=(const RayCastImage&) = delete;

  std::vector<float> MaxDistance;
  std::vector<unsigned char> Bytes;
  vtkSmartPointer<vtkImageData> Image;
  bool Stale = true;
  vtkSmartPointer<vtkRayCastImageDisplayHelper> Display;
};

} // namespace vtkparc

#endif
