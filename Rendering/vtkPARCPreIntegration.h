// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file   vtkPARCPreIntegration.h
 * @brief  Pre-integrated classification (Engel, Kraus, Ertl 2001): the colour and opacity of a
 *         whole ray segment between two samples, from a table over (front, back) values.
 *
 * The plain integrator classifies each sample and treats it as constant over one step, so a
 * transfer function feature narrower than what the scalar crosses in a step is missed or hit
 * by chance: its error grows with the step long before the data's own sampling error does.
 * Pre-integration assumes instead that the scalar varies linearly between two consecutive
 * samples and integrates the transfer functions exactly along that ramp, so that the sample
 * distance only has to resolve the data, not the transfer function.
 *
 * The table holds, for a segment of the current step whose scalar runs linearly from table
 * coordinate `front` to `back`, the premultiplied colour and the opacity of the emission-
 * absorption integral with self-attenuation inside the segment, in the plain integrator's
 * model: extinction -ln(1 - a(s)) / unit distance and emission colour c(s) per unit opacity,
 * with a and c the 1D tables (ClassificationTables::Opacity, Color) looked up as the plain
 * integrator does (linear between entries). A constant segment (front == back on an entry)
 * therefore gets exactly the plain sample's corrected opacity and colour.
 *
 * Construction (Build): a segment from grid value I to J over the step crosses |J - I| grid
 * intervals, each in step / |J - I|; per length d = |J - I| every interval's rising and falling
 * ramp is integrated once by sub-sampling the 1D tables (midpoint rule, at least 8 sub-samples
 * per interval and 4 per 1D entry it covers), and each table entry is the front-to-back
 * composite of the d interval ramps it runs through: O(N^2) exponentials and O(N^3 / 3)
 * multiply-adds for N entries per axis (256: ~20 ms). N is the 1D table size, capped at
 * MaximumSize (512): float data (4096 1D entries) and wide integer ranges get a coarser 2D
 * grid, looked up bilinearly like the 1D tables.
 *
 * Exact zeros: where the 1D opacity is zero at every value the ramp takes (as looked up:
 * linear between entries), the segment is transparent, whatever the 2D grid's resolution
 * (IsTransparent: the first visible 1D entry at or after the ramp's low end lies beyond its
 * high end). That is what keeps empty-space skipping exact with pre-integration: a segment
 * whose line runs only through empty PARC cubes takes values in the union of their ranges
 * (neighbouring cubes share their boundary samples, so the union is one interval), which
 * misses every visible entry.
 */
#ifndef vtkPARCPreIntegration_h
#define vtkPARCPreIntegration_h

#include "vtkPARCRenderingModule.h" // for export macro

#include "vtkPARCSampling.h" // for ClassificationTables

#include <algorithm>
#include <vector>

namespace vtkparc
{
struct VTKPARCRENDERING_EXPORT PreIntegrationTable
{
  /// The largest number of entries per axis Build makes.
  static constexpr int MaximumSize = 512;

  int Size = 0;      ///< entries per axis (0: not built)
  int TableSize = 0; ///< entries of the 1D tables it was built from
  /// 2D grid coordinate per 1D table coordinate: (Size - 1) / (TableSize - 1).
  float Scale = 1;
  double Step = 0;     ///< the segment length (world units) it was built for
  double Exponent = 1; ///< step / unit distance: ClassificationTables::CorrectionExponent
  /**
   * Per (front, back) grid pair, entry front + Size * back, 4 floats: premultiplied colour and
   * opacity of the whole segment, corrected for the step.
   */
  std::vector<float> RGBA;
  /**
   * The same segments' opacity per unit distance, 1 - (1 - opacity)^(1 / Exponent): what
   * gradient opacity multiplies before the step correction is applied again, as the plain
   * integrator does per sample.
   */
  std::vector<float> UnitOpacity;
  /**
   * Per 1D entry e, the first entry at or after e whose opacity is > 0 (TableSize where none),
   * plus one entry for TableSize: IsTransparent's lookup.
   */
  std::vector<int> NextVisible;

  bool IsEmpty() const { return this->Size == 0; }

  /**
   * Build the table for the 1D tables `tables` (Opacity raw, Color; Size >= 2) and segments
   * of `step` world units with opacity unit distance `unit` (the exponent step / unit as
   * ClassificationTables::CorrectForStep computes it), at most `maximumSize` entries per axis.
   */
  void Build(
    const ClassificationTables& tables, double step, double unit, int maximumSize = MaximumSize);

  /**
   * Whether the 1D opacity is zero at every value between table coordinates `front` and `back`
   * (in [0, TableSize - 1], not NaN) as Lookup interpolates it: then the segment contributes
   * exactly nothing.
   */
  inline bool IsTransparent(float front, float back) const
  {
    const float lo = std::min(front, back), hi = std::max(front, back);
    // The entries the lookups of [lo, hi] read with a non-zero weight lie in
    // [min(floor(lo), TableSize - 2), ceil(hi)].
    const int first = std::min(static_cast<int>(lo), this->TableSize - 2);
    const int floorHi = static_cast<int>(hi);
    const int top = floorHi + (hi > static_cast<float>(floorHi) ? 1 : 0);
    return this->NextVisible[first] > top;
  }

  /// The segment from table coordinate `front` to `back` (in [0, TableSize - 1], not NaN):
  /// premultiplied colour and opacity, bilinear between grid entries; `entry` and the
  /// fractions are left for UnitOpacityAt.
  inline void Lookup(float front, float back, float rgba[4], int& entry, float& ff, float& fb) const
  {
    const float x = front * this->Scale, y = back * this->Scale;
    const int i = std::min(static_cast<int>(x), this->Size - 2);
    const int j = std::min(static_cast<int>(y), this->Size - 2);
    ff = x - static_cast<float>(i);
    fb = y - static_cast<float>(j);
    entry = i + this->Size * j;
    const float* e00 = this->RGBA.data() + 4 * static_cast<std::size_t>(entry);
    const float* e01 = e00 + 4 * static_cast<std::size_t>(this->Size);
    // As weights of the four entries: one 4-wide multiply-add per entry.
    const float w00 = (1 - ff) * (1 - fb), w10 = ff * (1 - fb), w01 = (1 - ff) * fb, w11 = ff * fb;
    for (int c = 0; c < 4; ++c)
    {
      rgba[c] = w00 * e00[c] + w10 * e00[c + 4] + w01 * e01[c] + w11 * e01[c + 4];
    }
  }

  /// UnitOpacity, bilinear, at what Lookup returned in `entry`, `ff`, `fb`.
  inline float UnitOpacityAt(int entry, float ff, float fb) const
  {
    const float* e00 = this->UnitOpacity.data() + entry;
    const float* e01 = e00 + this->Size;
    return (1 - ff) * (1 - fb) * e00[0] + ff * (1 - fb) * e00[1] + (1 - ff) * fb * e01[0] +
      ff * fb * e01[1];
  }
};

} // namespace vtkparc

#endif
