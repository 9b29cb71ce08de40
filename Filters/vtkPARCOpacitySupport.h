// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   vtkPARCOpacitySupport.h
 * @brief  The set of scalar values a classification makes visible, in plain C++.
 *
 * A cube is non-empty iff its [min, max] meets this set. The set is a sorted list of
 * disjoint intervals whose ends may be open or closed, so that a transfer function that
 * rises from zero at x = a makes (a, ...] visible but not a cube whose samples all equal a.
 * That distinction is what keeps the background of a typical volume (all samples at the
 * first, transparent node) out of the cube set.
 */
#ifndef vtkPARCOpacitySupport_h
#define vtkPARCOpacitySupport_h

#include "vtkPARCFiltersModule.h" // for export macro

#include <vector>

namespace vtkparc
{
/// One interval of scalar values; an infinite end is always treated as open.
struct ValueInterval
{
  double Low;
  double High;
  bool LowClosed;
  bool HighClosed;
};

/// A node of a piecewise opacity function, as vtkPiecewiseFunction stores it.
struct OpacityNode
{
  double X;
  double Y;
  double Midpoint;
  double Sharpness;
};

class VTKPARCFILTERS_EXPORT OpacitySupport
{
public:
  /// Everything a threshold pair [low, high] keeps (inclusive). low > high: nothing.
  static OpacitySupport FromThresholds(double low, double high);

  /**
   * Where a vtkPiecewiseFunction with these nodes (sorted by X) is > 0, following
   * vtkPiecewiseFunction::GetValue: linear (sharpness < 0.01) and Hermite segments are
   * positive on the open segment if either end node is; piecewise-constant segments
   * (sharpness > 0.99) switch at the midpoint; a node with Y > 0 is itself visible; outside
   * the nodes the function is the end node's value when `clamping`, else 0. The result is
   * exact up to the rounding of the midpoint position, which is widened by one ulp so that it
   * is never smaller than the true set. No nodes: nothing is visible.
   */
  static OpacitySupport FromPiecewiseFunction(const std::vector<OpacityNode>& nodes, bool clamping);

  /**
   * Where a sampled table (table[i] at x = x0 + i * dx, linearly interpolated between entries
   * and clamped at the ends, as ray casters look it up) is > 0.
   */
  static OpacitySupport FromTable(const float* table, int size, double x0, double dx);

  /// Does [low, high] (low <= high) meet the set? NaN bounds never do.
  bool Overlaps(double low, double high) const;

  /// Does the set contain x?
  bool Contains(double x) const { return this->Overlaps(x, x); }

  /// Is every value of `other` in this set (other a subset of this)?
  bool Includes(const OpacitySupport& other) const;

  bool IsEmpty() const { return this->Intervals.empty(); }

  /// The disjoint, sorted intervals.
  const std::vector<ValueInterval>& GetIntervals() const { return this->Intervals; }

  /// Build from arbitrary intervals: sorts, drops empty ones, merges overlapping or touching ones.
  static OpacitySupport FromIntervals(std::vector<ValueInterval> intervals);

private:
  std::vector<ValueInterval> Intervals;
};

} // namespace vtkparc

#endif
