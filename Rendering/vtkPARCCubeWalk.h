// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   vtkPARCCubeWalk.h
 * @brief  The 3D DDA over the cube lattice: the cubes a ray crosses, front to back, each with
 *         the ray distances where the ray enters and leaves it.
 *
 * The fast integrator walks every ray through the lattice and samples only the runs of
 * non-empty cubes it meets. A piece of its own so that the walk can be tested against a
 * brute-force ray/box test without casting anything. Header-only and inline on purpose: the fast
 * integrator runs it for every ray inside its hot loop, and the compiler must see through it (no
 * virtual calls, no std::function, state in plain members it can keep in registers).
 *
 * Cube (i, j, k) of the walk spans [i c, (i + 1) c] along each axis in index space (c the
 * cube size in cells), so the last cube of an axis may reach past the volume's last sample;
 * rays are clipped to the volume before they walk, so nothing past it is ever entered.
 */
#ifndef vtkPARCCubeWalk_h
#define vtkPARCCubeWalk_h

#include "vtkPARCCubeGrid.h" // for CubeLattice

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace vtkparc
{
/**
 * The cubes along the ray origin + t direction (index space) from t0 to t1, front to back.
 * The walk starts in the cube that holds the point at t0 (clamped into the lattice); each
 * Advance() steps into the neighbour across the face the ray leaves by. The cube at hand is
 * the last when the ray ends in it (its exit is at or past t1) or it lies outside the lattice.
 */
class CubeWalk
{
public:
  CubeWalk(const CubeLattice& lattice, const double origin[3], const double direction[3], double t0,
    double t1)
    : Lattice(lattice)
    , T(t0)
    , T1(t1)
  {
    const double inf = std::numeric_limits<double>::infinity();
    for (int a = 0; a < 3; ++a)
    {
      const double c = lattice.CubeSize[a];
      const double x = origin[a] + t0 * direction[a];
      this->Cube[a] =
        std::min(std::max(static_cast<int>(std::floor(x / c)), 0), lattice.CubeDims[a] - 1);
      if (direction[a] > 0)
      {
        this->Step[a] = 1;
        this->TNext[a] = ((this->Cube[a] + 1) * c - origin[a]) / direction[a];
        this->TDelta[a] = c / direction[a];
      }
      else if (direction[a] < 0)
      {
        this->Step[a] = -1;
        this->TNext[a] = (this->Cube[a] * c - origin[a]) / direction[a];
        this->TDelta[a] = -c / direction[a];
      }
      else
      {
        this->Step[a] = 0;
        this->TNext[a] = inf;
        this->TDelta[a] = inf;
      }
      // Steps along a before the walk leaves the lattice (never, along a flat direction).
      this->Left[a] = this->Step[a] > 0 ? lattice.CubeDims[a] - 1 - this->Cube[a]
        : this->Step[a] < 0             ? this->Cube[a]
                                        : std::numeric_limits<int>::max();
    }
    const std::int64_t strides[3] = { 1, lattice.CubeDims[0],
      static_cast<std::int64_t>(lattice.CubeDims[0]) * lattice.CubeDims[1] };
    for (int a = 0; a < 3; ++a)
    {
      this->Stride[a] = this->Step[a] * strides[a];
    }
    this->Index = lattice.CubeIndex(this->Cube[0], this->Cube[1], this->Cube[2]);
    this->ChooseExitAxis();
  }

  /// Cube coordinates (i, j, k) of the cube at hand; outside the lattice once the ray leaves it.
  const int* GetCube() const { return this->Cube; }

  /// Whether the cube at hand is a cube of the lattice.
  bool InLattice() const { return !this->Outside; }

  /// Flat index (CubeLattice::CubeIndex) of the cube at hand; only valid InLattice().
  std::int64_t GetCubeIndex() const { return this->Index; }

  /// Ray distance where the walk entered the cube at hand (t0 for the first).
  double GetEntry() const { return this->T; }

  /// Ray distance where the ray leaves the cube at hand, or t1 where it ends inside it.
  double GetExit() const { return std::min(this->TNext[this->ExitAxis], this->T1); }

  /// Whether the walk ends here: the ray ends in the cube at hand or has left the lattice.
  bool IsLast() const { return this->TNext[this->ExitAxis] >= this->T1 || !this->InLattice(); }

  /// Whether the walk has not run past t1 (false only for an empty [t0, t1] or NaN).
  bool InRange() const { return this->T <= this->T1; }

  /// Step into the next cube along the ray.
  void Advance()
  {
    const int a = this->ExitAxis;
    this->T = this->TNext[a];
    this->Cube[a] += this->Step[a];
    this->Index += this->Stride[a];
    this->Outside = this->Outside || this->Left[a] == 0;
    --this->Left[a];
    this->TNext[a] += this->TDelta[a];
    this->ChooseExitAxis();
  }

private:
  // The axis whose face the ray crosses first (ties go to the higher axis, z before y before x).
  void ChooseExitAxis()
  {
    const double* n = this->TNext;
    this->ExitAxis = n[0] < n[1] ? (n[0] < n[2] ? 0 : 2) : (n[1] < n[2] ? 1 : 2);
  }

  const CubeLattice& Lattice;
  double T, T1;     // entry of the cube at hand, end of the ray
  int Cube[3];      // cube coordinates
  int Step[3];      // -1, 0, +1 per axis
  double TNext[3];  // ray distance to the next face crossing along each axis
  double TDelta[3]; // ray distance between face crossings along each axis
  int ExitAxis;     // argmin of TNext
  // The walk keeps the flat index and the steps left to the lattice's faces as it goes, so a
  // step costs an add and a count, not an index product and six bounds tests.
  std::int64_t Index;     // CubeLattice::CubeIndex of Cube
  std::int64_t Stride[3]; // flat index change of a step along each axis
  int Left[3];            // steps along each axis before the walk leaves the lattice
  bool Outside = false;   // whether it has left
};

} // namespace vtkparc

#endif
