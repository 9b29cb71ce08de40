// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   vtkPARCBrickSampling.h
 * @brief  How the fast integrator reads a sparse volume (vtkparc::BrickStore) instead of a dense
 *         array: one pointer per cube and per-axis offset tables, so that a sample's cell is
 *         found with three table reads and the hot loop keeps one code path.
 *
 * The caster's index space is a box of `Dims` samples whose sample 0 is the store lattice's
 * sample `Origin` (a rank's slab and ghost layer, or the whole lattice). A cell (low corner
 * x, y, z in that space, x <= Dims - 2) lies in one PARC cube of the store's lattice, and the
 * cube's brick (with its apron) holds the cell's 8 corners and, with an apron of 1, every
 * neighbour its central differences read: the cell's corner is
 * Cubes[CubeOf[0][x] + CubeOf[1][y] + CubeOf[2][z]] + Local[0][x] + Local[1][y] + Local[2][z],
 * and the corner at +x, +y, +z is Stride[0], Stride[1], Stride[2] floats further (every brick has
 * the same dimensions, so the strides are the same for all).
 *
 * Uniform cubes (the background, or a tile) point at a shared constant brick, one per distinct
 * value (bit pattern): trilinear interpolation of 8 equal values is that value exactly, and
 * central differences of equal values are 0, what the dense samples give. Cubes the store did
 * not load (NotLoaded: empty under the classification the store was built for) point at a NaN
 * brick: a NaN sample is transparent (see Lookup), so a sample the walk takes there (the hair
 * past a non-empty cube) adds nothing, as its zero opacity did in the dense volume. Sampling
 * such a cube where the dense samples would be visible is a caller error (the store must be
 * built for the classification being rendered); the NaN makes it transparent, never garbage.
 *
 * Memory: one pointer per cube of the box, 3 * Dims entries of tables, one brick per distinct
 * uniform value. The store is not copied: it must outlive this object.
 */
#ifndef vtkPARCBrickSampling_h
#define vtkPARCBrickSampling_h

#include "vtkPARCRenderingModule.h" // for export macro

#include "vtkPARCBrickStore.h" // for BrickStore
#include "vtkPARCSampling.h"   // for Difference, VolumeSamples

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace vtkparc
{
class VTKPARCRENDERING_EXPORT BrickSampling
{
public:
  /**
   * Address `store` over a box of `dims` samples starting at its lattice sample `origin`.
   * Throws std::invalid_argument when the box does not lie in the store's lattice, or when
   * its apron is 0 and `gradients` is set (central differences read one sample past a cube).
   */
  void Prepare(const BrickStore& store, const std::array<int, 3>& origin,
    const std::array<int, 3>& dims, bool gradients);

  /// The cell with low corner (x, y, z): its corner's sample in its cube's brick.
  const float* Cell(int x, int y, int z) const
  {
    return this->Cubes[this->CubeOf[0][x] + this->CubeOf[1][y] + this->CubeOf[2][z]] +
      (this->Local[0][x] + this->Local[1][y] + this->Local[2][z]);
  }

  /// The box's samples per axis.
  const std::array<int, 3>& GetDims() const { return this->Dims; }
  /// Floats from a sample to the next along x, y, z in every brick.
  const std::array<std::int64_t, 3>& GetStrides() const { return this->Stride; }
  /// Distinct constant bricks made (uniform values, and the NaN brick where cubes are not loaded).
  std::size_t GetNumberOfConstantBricks() const { return this->Constant.size(); }
  /// Bytes held here (the store's own not counted).
  std::size_t GetMemoryBytes() const;

  /**
   * The gradient at a sample of the cell at `p` (Cell(corner)), fractions `f`: the rule of
   * Sampler::Gradient without stored gradients (VoxelGradient at the cell's corners, one-sided
   * at the box's faces, weighted in the same order), so the same bits as the dense samples give.
   */
  inline void Gradient(const VolumeSamples<float>& v, const float* p, const int corner[3],
    const float f[3], float g[3]) const;

private:
  inline void CornerGradient(const VolumeSamples<float>& v, const float* p, const int c[3],
    double perUnit, float g[3]) const;

  std::array<int, 3> Dims{ { 1, 1, 1 } };
  std::array<std::int64_t, 3> Stride{ { 1, 1, 1 } };
  std::vector<std::int64_t> CubeOf[3]; ///< per sample: its cell's cube (box-local) times its stride
  std::vector<std::int64_t>
    Local[3];                      ///< per sample: its place in the cube's brick times the stride
  std::vector<const float*> Cubes; ///< per cube of the box: its brick's first float
  std::vector<std::vector<float>> Constant; ///< the shared constant bricks
};

/**
 * ComputeGradients' `maxMagnitude` and `unit` (store off) for the samples of the box `dims` at
 * lattice sample `origin` of `store`, from its bricks, whose samples are finite within [lo, hi]
 * (the box's finite range): the same numbers as ComputeGradients on the dense box. A sample
 * whose central difference is not 0 has a neighbour of another value within one sample, so it
 * lies in a cube that is not uniform: a brick. Cubes not loaded count as uniform: their
 * gradients are not known, so with such cubes the maximum is over the loaded bricks only (what
 * the shading needs: the unit; a gradient opacity needs the true maximum, so a consumer that
 * uses one loads every brick). Throws std::invalid_argument for an apron below 1.
 */
VTKPARCRENDERING_EXPORT void ComputeBrickGradientMaximum(const BrickStore& store,
  const std::array<int, 3>& origin, const std::array<int, 3>& dims,
  const std::array<double, 3>& spacing, double lo, double hi, double& maxMagnitude, double& unit);

/**
 * ComputeGradientSlices' maxima (no store) from the bricks: in the unit ComputeGradients picks
 * for finite data within [lo, hi] (given, so that every rank's piece takes the whole volume's),
 * per slice [first, last] along `axis` of the box, the largest magnitude (world units) over the
 * box's samples in `maxBox` (inclusive box-local ranges x0 x1 y0 y1 z0 z1; null: all) — a
 * rank's owned samples, not its ghost layers, whose one-sided differences the whole volume
 * does not have. The same numbers as ComputeGradientSlices on the dense box. Throws as
 * ComputeBrickGradientMaximum, and for slices that do not fit the box.
 */
VTKPARCRENDERING_EXPORT void ComputeBrickGradientSlices(const BrickStore& store,
  const std::array<int, 3>& origin, const std::array<int, 3>& dims,
  const std::array<double, 3>& spacing, double lo, double hi, int axis, int first, int last,
  const int* maxBox, std::vector<double>& sliceMax, double& unit);

inline void BrickSampling::CornerGradient(
  const VolumeSamples<float>& v, const float* p, const int c[3], double perUnit, float g[3]) const
{
  // VoxelGradient (vtkPARCSampling.h), its neighbours read in the brick (the apron holds them).
  for (int a = 0; a < 3; ++a)
  {
    const int lo = c[a] - 1 < 0 ? 0 : c[a] - 1;
    const int hi = c[a] + 1 > v.Dims[a] - 1 ? v.Dims[a] - 1 : c[a] + 1;
    const float vl = p[(lo - c[a]) * this->Stride[a]];
    const float vh = p[(hi - c[a]) * this->Stride[a]];
    g[a] = GradientComponent(Difference(vh, vl), GradientFactor((hi - lo) * v.Spacing[a], perUnit));
  }
}

inline void BrickSampling::Gradient(const VolumeSamples<float>& v, const float* p,
  const int corner[3], const float f[3], float g[3]) const
{
  const double perUnit = 1.0 / v.GradientUnit; // a power of two: exact
  int step[3];
  for (int a = 0; a < 3; ++a)
  {
    step[a] = v.Dims[a] > 1 ? 1 : 0;
  }
  if (!v.Linear)
  {
    const int n[3] = { corner[0] + (f[0] >= 0.5f ? step[0] : 0),
      corner[1] + (f[1] >= 0.5f ? step[1] : 0), corner[2] + (f[2] >= 0.5f ? step[2] : 0) };
    const float* q = p + (n[0] - corner[0]) * this->Stride[0] +
      (n[1] - corner[1]) * this->Stride[1] + (n[2] - corner[2]) * this->Stride[2];
    this->CornerGradient(v, q, n, perUnit, g);
    return;
  }
  // Sampler::GradientAtSample's weights and order.
  const float w[8] = { (1 - f[0]) * (1 - f[1]) * (1 - f[2]), f[0] * (1 - f[1]) * (1 - f[2]),
    (1 - f[0]) * f[1] * (1 - f[2]), f[0] * f[1] * (1 - f[2]), (1 - f[0]) * (1 - f[1]) * f[2],
    f[0] * (1 - f[1]) * f[2], (1 - f[0]) * f[1] * f[2], f[0] * f[1] * f[2] };
  float gk[8][3];
  // Away from the box's faces, two loads and one difference per axis (the dense sampler's
  // interior case, the same operations); at a face, the one-sided rule corner by corner.
  bool interior = true;
  for (int a = 0; a < 3; ++a)
  {
    interior = interior && (v.Dims[a] == 1 || (corner[a] >= 1 && corner[a] + 2 <= v.Dims[a] - 1));
  }
  if (interior)
  {
    const std::int64_t s[3] = { this->Stride[0] * step[0], this->Stride[1] * step[1],
      this->Stride[2] * step[2] };
    const double factor[3] = { s[0] != 0 ? GradientFactor(2 * v.Spacing[0], perUnit) : 0.0,
      s[1] != 0 ? GradientFactor(2 * v.Spacing[1], perUnit) : 0.0,
      s[2] != 0 ? GradientFactor(2 * v.Spacing[2], perUnit) : 0.0 };
    for (int k = 0; k < 8; ++k)
    {
      const float* d =
        p + ((k & 1) ? s[0] : 0) + (((k >> 1) & 1) ? s[1] : 0) + (((k >> 2) & 1) ? s[2] : 0);
      for (int a = 0; a < 3; ++a)
      {
        gk[k][a] = GradientComponent(Difference(d[s[a]], d[-s[a]]), factor[a]);
      }
    }
  }
  else
  {
    for (int k = 0; k < 8; ++k)
    {
      const int d[3] = { (k & 1) * step[0], ((k >> 1) & 1) * step[1], ((k >> 2) & 1) * step[2] };
      const int c[3] = { corner[0] + d[0], corner[1] + d[1], corner[2] + d[2] };
      this->CornerGradient(v,
        p + d[0] * this->Stride[0] + d[1] * this->Stride[1] + d[2] * this->Stride[2], c, perUnit,
        gk[k]);
    }
  }
  g[0] = g[1] = g[2] = 0;
  for (int k = 0; k < 8; ++k)
  {
    g[0] += w[k] * gk[k][0];
    g[1] += w[k] * gk[k][1];
    g[2] += w[k] * gk[k][2];
  }
}
} // namespace vtkparc

#endif
