// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
#include "vtkPARCOpacitySupport.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace vtkparc
{
namespace
{
constexpr double Inf = std::numeric_limits<double>::infinity();

// Is `a`'s low end before `b`'s (closed before open at the same value)?
bool StartsBefore(const ValueInterval& a, const ValueInterval& b)
{
  if (a.Low != b.Low)
  {
    return a.Low < b.Low;
  }
  return a.LowClosed && !b.LowClosed;
}

bool IsEmptyInterval(const ValueInterval& v)
{
  if (std::isnan(v.Low) || std::isnan(v.High) || v.Low > v.High)
  {
    return true;
  }
  return v.Low == v.High && !(v.LowClosed && v.HighClosed);
}
} // anonymous namespace

//------------------------------------------------------------------------------
OpacitySupport OpacitySupport::FromIntervals(std::vector<ValueInterval> intervals)
{
  for (auto& v : intervals)
  {
    // An infinite end is never attained by a sample that counts (NaN is ignored, and
    // +-inf samples are values): keep +-inf reachable by treating it as closed.
    if (std::isinf(v.Low))
    {
      v.LowClosed = true;
    }
    if (std::isinf(v.High))
    {
      v.HighClosed = true;
    }
  }
  intervals.erase(
    std::remove_if(intervals.begin(), intervals.end(), IsEmptyInterval), intervals.end());
  std::sort(intervals.begin(), intervals.end(), StartsBefore);

  OpacitySupport result;
  for (const auto& v : intervals)
  {
    if (!result.Intervals.empty())
    {
      ValueInterval& last = result.Intervals.back();
      // Merge if they overlap, or touch at a point one of them contains.
      const bool touches =
        v.Low < last.High || (v.Low == last.High && (v.LowClosed || last.HighClosed));
      if (touches)
      {
        if (v.High > last.High)
        {
          last.High = v.High;
          last.HighClosed = v.HighClosed;
        }
        else if (v.High == last.High)
        {
          last.HighClosed = last.HighClosed || v.HighClosed;
        }
        continue;
      }
    }
    result.Intervals.push_back(v);
  }
  return result;
}

//------------------------------------------------------------------------------
OpacitySupport OpacitySupport::FromThresholds(double low, double high)
{
  return FromIntervals({ { low, high, true, true } });
}

//------------------------------------------------------------------------------
OpacitySupport OpacitySupport::FromPiecewiseFunction(
  const std::vector<OpacityNode>& nodes, bool clamping)
{
  std::vector<ValueInterval> parts;
  if (nodes.empty())
  {
    return OpacitySupport();
  }
  const OpacityNode& first = nodes.front();
  const OpacityNode& last = nodes.back();
  if (clamping && first.Y > 0)
  {
    parts.push_back({ -Inf, first.X, true, true });
  }
  if (clamping && last.Y > 0)
  {
    parts.push_back({ last.X, Inf, true, true });
  }
  for (const auto& n : nodes)
  {
    if (n.Y > 0)
    {
      // GetValue returns Y at an interior node; at the first node without clamping it
      // returns 0, but a closed point there costs at most one needless cube.
      parts.push_back({ n.X, n.X, true, true });
    }
  }
  for (std::size_t i = 0; i + 1 < nodes.size(); ++i)
  {
    const OpacityNode& a = nodes[i];
    const OpacityNode& b = nodes[i + 1];
    if (!(a.X < b.X) || (a.Y <= 0 && b.Y <= 0))
    {
      continue; // zero-width (duplicate scalar) or transparent segment
    }
    if (a.Sharpness > 0.99)
    {
      // Piecewise constant: a.Y below the midpoint, b.Y from it on (vtkPiecewiseFunction
      // clamps the midpoint to [1e-5, 1 - 1e-5]). Widen the switch point by one ulp either
      // way so rounding in s = (x - x1) / (x2 - x1) can never hide a visible value.
      const double mid = std::min(std::max(a.Midpoint, 0.00001), 0.99999);
      const double xm = a.X + mid * (b.X - a.X);
      if (a.Y > 0)
      {
        parts.push_back({ a.X, std::nextafter(xm, Inf), false, true });
      }
      if (b.Y > 0)
      {
        parts.push_back({ std::nextafter(xm, -Inf), b.X, true, true });
      }
    }
    else
    {
      // Linear or Hermite between a zero and a positive end: both stay strictly positive
      // inside the segment (the Hermite curve is clamped to [min(Y), max(Y)] and its slope
      // term never outweighs the rising term), so the whole open segment is visible.
      parts.push_back({ a.X, b.X, false, false });
    }
  }
  return FromIntervals(std::move(parts));
}

//------------------------------------------------------------------------------
bool OpacitySupport::Includes(const OpacitySupport& other) const
{
  // This set's intervals are disjoint and do not touch (FromIntervals merges those), so a
  // connected part of `other` inside the set lies inside one of them.
  for (const ValueInterval& v : other.Intervals)
  {
    const auto holds = [&v](const ValueInterval& u)
    {
      const bool low = u.Low < v.Low || (u.Low == v.Low && (u.LowClosed || !v.LowClosed));
      const bool high = u.High > v.High || (u.High == v.High && (u.HighClosed || !v.HighClosed));
      return low && high;
    };
    if (std::none_of(this->Intervals.begin(), this->Intervals.end(), holds))
    {
      return false;
    }
  }
  return true;
}

//------------------------------------------------------------------------------
OpacitySupport OpacitySupport::FromTable(const float* table, int size, double x0, double dx)
{
  std::vector<ValueInterval> parts;
  if (!table || size <= 0)
  {
    return OpacitySupport();
  }
  if (table[0] > 0)
  {
    parts.push_back({ -Inf, x0, true, true });
  }
  if (table[size - 1] > 0)
  {
    parts.push_back({ x0 + (size - 1) * dx, Inf, true, true });
  }
  for (int i = 0; i < size; ++i)
  {
    const double xi = x0 + i * dx;
    if (table[i] > 0)
    {
      parts.push_back({ xi, xi, true, true });
    }
    if (i + 1 < size && (table[i] > 0 || table[i + 1] > 0))
    {
      parts.push_back({ xi, x0 + (i + 1) * dx, false, false });
    }
  }
  return FromIntervals(std::move(parts));
}

//------------------------------------------------------------------------------
bool OpacitySupport::Overlaps(double low, double high) const
{
  if (!(low <= high)) // also rejects NaN
  {
    return false;
  }
  // First interval whose high end is not entirely below `low`.
  auto it = std::lower_bound(this->Intervals.begin(), this->Intervals.end(), low,
    [](const ValueInterval& v, double x) { return v.High < x || (v.High == x && !v.HighClosed); });
  if (it == this->Intervals.end())
  {
    return false;
  }
  return it->Low < high || (it->Low == high && it->LowClosed);
}

} // namespace vtkparc
