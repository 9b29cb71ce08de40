// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   vtkPARCFrameProtocol.h
 * @brief  How the ranks agree on a parallel frame, and when a frame may be pipelined.
 *
 * Every parallel frame under MPI starts with each rank posting a small key to every other
 * rank: a hash of what all ranks must agree on (image size, camera, volume matrix, settings),
 * a digest of the picture (the transfer functions and the volume property), and whether this rank
 * is ready to pipeline (nothing but the camera changed since the last synchronized frame). The keys
 * are posted before a ready rank casts and checked after, so a rank near the back of the pipeline
 * casts frame k + 1 while frame k still travels forward. Ranks whose keys differ all see the same
 * difference and stop with the same error; if any rank is not ready, every rank takes the
 * synchronous path.
 */
#ifndef vtkPARCFrameProtocol_h
#define vtkPARCFrameProtocol_h

#include "vtkPARCRenderingModule.h" // for export macro

#include "vtkType.h" // for vtkMTimeType

#include <cstddef>
#include <cstdint>
#include <vector>

class vtkVolumeProperty;

namespace vtkparc
{
class ControllerTransport;

/// FNV-1a over the bytes of what every rank must agree on for a frame.
class VTKPARCRENDERING_EXPORT FrameKey
{
public:
  template <typename T>
  void Add(const T* values, std::size_t count)
  {
    const auto* bytes = reinterpret_cast<const unsigned char*>(values);
    for (std::size_t k = 0; k < count * sizeof(T); ++k)
    {
      this->Hash = (this->Hash ^ bytes[k]) * 1099511628211ULL;
    }
  }
  template <typename T>
  void Add(T value)
  {
    this->Add(&value, 1);
  }
  /**
   * A digest of what in `property` shapes the picture: every node of its transfer functions
   * (with midpoint and sharpness), their ranges and options, shading, interpolation and unit
   * distance. Computed locally, so a frame that only moves the camera still opens no collective.
   */
  void AddVolumeProperty(vtkVolumeProperty* property);
  std::uint64_t Hash = 14695981039346656037ULL;
};

class VTKPARCRENDERING_EXPORT FrameProtocol
{
public:
  /// Post this rank's key, picture digest (optional) and readiness to every other rank (needs
  /// non-blocking messages).
  void Post(ControllerTransport& transport, const FrameKey& key, bool ready,
    const FrameKey* picture = nullptr);

  struct Agreement
  {
    bool Agree = false;       ///< every rank posted the same key and picture digest
    bool PictureAgree = true; ///< every rank posted the same picture digest
    bool AllReady = false;    ///< and every rank is ready to pipeline
  };
  /// Wait for every other rank's key.
  Agreement Wait(ControllerTransport& transport);

  /// The last frame left a synchronized set-up, built from `stamp`, that frames may reuse.
  void MarkSynchronized(const std::vector<vtkMTimeType>& stamp);
  /// The next frame cannot reuse the set-up (it changed, or a frame failed).
  void Invalidate() { this->Synchronized = false; }
  /// Whether the set-up is there and was built from `stamp`.
  bool IsSynchronized() const { return this->Synchronized; }
  bool Reusable(const std::vector<vtkMTimeType>& stamp) const
  {
    return this->Synchronized && stamp == this->Stamp;
  }

private:
  int Mine[4] = { 0, 0, 0, 0 };
  std::vector<int> All;
  bool Synchronized = false;
  std::vector<vtkMTimeType> Stamp;
};

} // namespace vtkparc

#endif
