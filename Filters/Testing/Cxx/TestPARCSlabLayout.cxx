// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
// The slab layout against the lattice it is made of: for random whole extents, levels, axes
// and slab runs, the sample extent covers exactly the samples the run's cubes read (plus the
// ghost layer, clamped), runs that meet share one plane, even slabs match the naive
// partition, a fewest number of slabs thins only the automatic lattice's slab axis, and bad
// layouts are refused.
#include "PARCTestCheck.h"
#include "vtkPARCSlabLayout.h"
#include "vtkPARCSlabPartition.h"

#include <algorithm>
#include <cstdio>
#include <random>
#include <stdexcept>
#include <vector>

namespace
{
void TestAgainstLattice()
{
  std::mt19937 rng(7);
  for (int trial = 0; trial < 400; ++trial)
  {
    int whole[6];
    for (int a = 0; a < 3; ++a)
    {
      whole[2 * a] = static_cast<int>(rng() % 21) - 10;
      whole[2 * a + 1] = whole[2 * a] + static_cast<int>(rng() % 40);
    }
    const int axis = static_cast<int>(rng() % 3);
    const int level = static_cast<int>(rng() % 7) - 1;
    // Half the layouts with a fewest number of slabs (thinner slabs at the automatic level).
    const int minimumSlabs = rng() % 2 ? static_cast<int>(rng() % 48) : 0;
    const auto layout = vtkparc::SlabLayout::FromLevel(whole, level, axis, minimumSlabs);
    const int n = layout.GetNumberOfSlabs();
    const int lo = whole[2 * axis], hi = whole[2 * axis + 1];
    for (int k = 0; k < 8; ++k)
    {
      const int first = static_cast<int>(rng() % (n + 1));
      const int end = first + static_cast<int>(rng() % (n - first + 1));
      const int ghost = static_cast<int>(rng() % 3);
      int extent[6];
      layout.SampleExtent(first, end, ghost, extent);
      for (int a = 0; a < 3; ++a)
      {
        if (a != axis)
        {
          PARC_CHECK(extent[2 * a] == whole[2 * a] && extent[2 * a + 1] == whole[2 * a + 1],
            "trial %d: axis %d not whole", trial, a);
        }
      }
      if (first >= end)
      {
        PARC_CHECK(
          extent[2 * axis + 1] == extent[2 * axis] - 1, "trial %d: empty run not empty", trial);
        continue;
      }
      // Brute force: the samples the cubes of the run span, then the ghosts, clamped.
      int low = hi + 1, high = lo - 1;
      for (int s = first; s < end; ++s)
      {
        low = std::min(low, lo + layout.Lattice.FirstSample(axis, s));
        high = std::max(high, lo + layout.Lattice.LastSample(axis, s));
      }
      PARC_CHECK(extent[2 * axis] == std::max(lo, low - ghost) &&
          extent[2 * axis + 1] == std::min(hi, high + ghost),
        "trial %d: slabs [%d, %d) ghost %d -> [%d, %d], expected [%d, %d]", trial, first, end,
        ghost, extent[2 * axis], extent[2 * axis + 1], std::max(lo, low - ghost),
        std::min(hi, high + ghost));
      if (end < n)
      {
        int next[6];
        layout.SampleExtent(end, n, 0, next);
        int self[6];
        layout.SampleExtent(first, end, 0, self);
        PARC_CHECK(
          next[2 * axis] == self[2 * axis + 1], "trial %d: neighbours do not share a plane", trial);
      }
    }
    // Even slabs are the naive partition.
    const int pieces = 1 + static_cast<int>(rng() % 9);
    const auto naive =
      vtkparc::PartitionSlabs(std::vector<double>(n, 1.0), pieces, vtkparc::PartitionMethod::Naive)
        .Cuts;
    for (int p = 0; p < pieces; ++p)
    {
      int first, end;
      layout.EvenSlabs(p, pieces, first, end);
      PARC_CHECK(
        first == naive[p] && end == naive[p + 1], "trial %d: even slabs of piece %d", trial, p);
    }
  }
}

void TestAutomaticLevel()
{
  // Cubes of at most four cells along the longest axis, at the coarsest such level.
  for (int cells = 0; cells < 300; ++cells)
  {
    const int dims[3] = { 1, cells + 1, 2 };
    const int level = vtkparc::AutomaticLevel(dims);
    const auto lattice = vtkparc::CubeLattice::FromLevel(dims, level);
    PARC_CHECK(lattice.CubeSize[1] <= 4 || level == 12, "%d cells: cube size %d", cells,
      lattice.CubeSize[1]);
    if (level > 0)
    {
      const auto coarser = vtkparc::CubeLattice::FromLevel(dims, level - 1);
      PARC_CHECK(coarser.CubeSize[1] > 4, "%d cells: level %d is not the coarsest", cells, level);
    }
  }
}

void TestMinimumSlabs()
{
  // An automatic lattice thinned along the slab axis only, to the widest slabs that make the
  // fewest asked for (one per cell at most); explicit levels and enough slabs left as they are.
  std::mt19937 rng(11);
  int thinned = 0;
  for (int trial = 0; trial < 2000; ++trial)
  {
    int whole[6];
    for (int a = 0; a < 3; ++a)
    {
      whole[2 * a] = static_cast<int>(rng() % 9) - 4;
      whole[2 * a + 1] = whole[2 * a] + static_cast<int>(rng() % (trial % 2 ? 300 : 40));
    }
    const int axis = static_cast<int>(rng() % 3);
    const int level = rng() % 4 ? -1 : static_cast<int>(rng() % 8);
    const int minimumSlabs = static_cast<int>(rng() % 130);
    const auto plain = vtkparc::SlabLayout::FromLevel(whole, level, axis);
    const auto layout = vtkparc::SlabLayout::FromLevel(whole, level, axis, minimumSlabs);
    const int cells = whole[2 * axis + 1] - whole[2 * axis];
    if (level >= 0 || plain.GetNumberOfSlabs() >= minimumSlabs || cells < 1)
    {
      PARC_CHECK(layout == plain, "trial %d: a layout that needs no thinning changed", trial);
      continue;
    }
    ++thinned;
    for (int a = 0; a < 3; ++a)
    {
      PARC_CHECK(a == axis || layout.Lattice.CubeSize[a] == plain.Lattice.CubeSize[a],
        "trial %d: axis %d is not the slab axis but its cubes changed", trial, a);
    }
    const int width = layout.GetSlabWidth(), slabs = layout.GetNumberOfSlabs();
    PARC_CHECK(width >= 1 && slabs >= std::min(minimumSlabs, cells),
      "trial %d: %d slabs of %d cells for at least %d over %d cells", trial, slabs, width,
      minimumSlabs, cells);
    // The widest such slabs: one more cell each would make too few.
    const int wider = (cells + width) / (width + 1);
    PARC_CHECK(
      width == 1 || wider < minimumSlabs, "trial %d: %d-cell slabs were enough", trial, width + 1);
  }
  PARC_CHECK(thinned > 200, "only %d of the layouts were thinned", thinned);
}

void TestBadLayouts()
{
  const int empty[6] = { 0, 4, 0, -1, 0, 4 };
  const int whole[6] = { 0, 4, 0, 4, 0, 4 };
  const int badSize[3] = { 1, 0, 1 };
  int refused = 0;
  for (int k = 0; k < 4; ++k)
  {
    try
    {
      switch (k)
      {
        case 0:
          vtkparc::SlabLayout::FromLevel(empty, 2, 2);
          break;
        case 1:
          vtkparc::SlabLayout::FromLevel(whole, 2, 3);
          break;
        case 2:
          vtkparc::SlabLayout::FromLevel(whole, 31, 0);
          break;
        default:
          vtkparc::SlabLayout::FromCubeSize(whole, badSize, 0);
      }
    }
    catch (const std::invalid_argument&)
    {
      ++refused;
    }
  }
  PARC_CHECK(refused == 4, "%d of 4 bad layouts refused", refused);
}
} // anonymous namespace

int TestPARCSlabLayout(int, char*[])
{
  TestAgainstLattice();
  TestAutomaticLevel();
  TestMinimumSlabs();
  TestBadLayouts();
  std::printf("%d failures\n", parctest::Failures());
  return parctest::Failures() == 0 ? 0 : 1;
}
