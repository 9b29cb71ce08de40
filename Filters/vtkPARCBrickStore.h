// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   vtkPARCBrickStore.h
 * @brief  A sparse volume as PARC cubes: packed dense bricks where the data varies, one value
 *         elsewhere; plain C++, no VTK, no OpenVDB.
 *
 * The store a ray caster can sample without a dense copy of the bounding box. Its cubes are
 * the PARC lattice's (vtkparc::CubeLattice over the whole extent: cube i spans samples
 * [i*c, min((i+1)*c, last)] along each axis). Each cube is one of:
 *  - uniform (BrickOf[c] == Uniform): every sample of the cube and of its apron has the value
 *    UniformValue[c] (the background, or one tile's value) — no memory but one float;
 *  - a brick (BrickOf[c] >= 0): the samples of the cube plus an apron of `Apron` samples on
 *    every side, dense, x fastest, in Bricks at BrickOf[c] * BrickSize(); the apron holds the
 *    neighbours' samples (clamped to the volume at its faces), so trilinear interpolation and
 *    central-difference gradients anywhere in the cube read this brick only;
 *  - not loaded (BrickOf[c] == NotLoaded): a varying cube the builder was told to skip (its
 *    classification made it empty); sampling it is a caller error.
 * Memory is one int32 and one float per cube plus one brick per varying cube that was loaded:
 * it grows with the varying (active) regions, not with the bounding box.
 *
 * Every brick has the same dimensions (CubeSize + 1 + 2 * Apron per axis); the last cube along
 * an axis, which can be shorter, fills the rest of its brick with clamped samples, so a kernel
 * can use one stride for all bricks. The builder from an OpenVDB tree is
 * vtkparc::BuildBrickStore (IO/vtkPARCSparseCubes.h).
 */
#ifndef vtkPARCBrickStore_h
#define vtkPARCBrickStore_h

#include "vtkPARCCubeGrid.h"
#include "vtkPARCFiltersModule.h" // for export macro

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace vtkparc
{
struct VTKPARCFILTERS_EXPORT BrickStore
{
  static constexpr std::int32_t Uniform = -1;
  static constexpr std::int32_t NotLoaded = -2;

  CubeLattice Lattice;
  int Apron = 1;                     ///< samples of apron on each side of a cube
  std::vector<std::int32_t> BrickOf; ///< per cube (CubeIndex order): brick, Uniform, NotLoaded
  std::vector<float> UniformValue;   ///< per cube: its value where BrickOf is Uniform
  std::vector<float> Bricks;         ///< the packed bricks, BrickSize() floats each

  /// Samples of a brick along `axis`: CubeSize + 1 + 2 * Apron.
  int BrickDim(int axis) const { return this->Lattice.CubeSize[axis] + 1 + 2 * this->Apron; }

  /// Floats per brick.
  std::size_t BrickSize() const
  {
    return static_cast<std::size_t>(this->BrickDim(0)) * this->BrickDim(1) * this->BrickDim(2);
  }

  /// Number of bricks held.
  std::size_t GetNumberOfBricks() const
  {
    const std::size_t n = this->BrickSize();
    return n ? this->Bricks.size() / n : 0;
  }

  /// Bytes held (bricks, per-cube index and value).
  std::size_t GetMemoryBytes() const
  {
    return this->Bricks.size() * sizeof(float) + this->BrickOf.size() * sizeof(std::int32_t) +
      this->UniformValue.size() * sizeof(float);
  }

  /**
   * The brick of cube `cube`: its sample (first sample of the cube - Apron) along each axis is
   * element 0; null for a uniform or not-loaded cube.
   */
  const float* GetBrick(std::int64_t cube) const
  {
    const std::int32_t b = this->BrickOf[cube];
    return b >= 0 ? this->Bricks.data() + static_cast<std::size_t>(b) * this->BrickSize() : nullptr;
  }

  /**
   * The value of lattice-local sample (x, y, z) as cube (i, j, k) stores it (the sample must
   * lie in that cube or its apron, clamped to the volume). The reference for tests and for a
   * kernel's own indexing; a kernel reads GetBrick directly.
   */
  float Sample(int i, int j, int k, int x, int y, int z) const;

  /// Reset to `lattice` with every cube uniform at `value` and no bricks.
  void Reset(const CubeLattice& lattice, int apron, float value);
};
} // namespace vtkparc

#endif
