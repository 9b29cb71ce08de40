// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
#include "vtkPARCSparseCubes.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace vtkparc
{
namespace
{
/// Apply [lo, hi] to every cube whose sample box meets the lattice-local box [b0, b1].
struct CubeUpdater
{
  const CubeLattice& L;
  CubeRanges& R;

  // Cubes along `axis` whose samples [i*c, min((i+1)*c, last)] meet [lo, hi] (lo <= hi, both
  // inside the lattice): i*c <= hi and (i+1)*c >= lo (the last cube always reaches the end).
  void CubeSpan(int axis, int lo, int hi, int& first, int& last) const
  {
    const int c = L.CubeSize[axis];
    first = std::max(0, (lo + c - 1) / c - 1);
    last = std::min(L.CubeDims[axis] - 1, hi / c);
  }

  void Apply(const std::array<int, 3>& b0, const std::array<int, 3>& b1, double lo, double hi)
  {
    int first[3], last[3];
    for (int a = 0; a < 3; ++a)
    {
      this->CubeSpan(a, b0[a], b1[a], first[a], last[a]);
    }
    for (int k = first[2]; k <= last[2]; ++k)
    {
      for (int j = first[1]; j <= last[1]; ++j)
      {
        for (int i = first[0]; i <= last[0]; ++i)
        {
          const std::int64_t c = L.CubeIndex(i, j, k);
          R.Minimum[c] = std::min(R.Minimum[c], lo);
          R.Maximum[c] = std::max(R.Maximum[c], hi);
        }
      }
    }
  }

  /// Clip the index-space box `box` to `samples` and apply it; false if nothing is left.
  bool ApplyBox(const openvdb::CoordBBox& samples, openvdb::CoordBBox box, double lo, double hi)
  {
    box.intersect(samples);
    if (box.empty())
    {
      return false;
    }
    std::array<int, 3> b0, b1;
    for (int a = 0; a < 3; ++a)
    {
      b0[a] = box.min()[a] - samples.min()[a];
      b1[a] = box.max()[a] - samples.min()[a];
    }
    this->Apply(b0, b1, lo, hi);
    return true;
  }
};
} // anonymous namespace

template <typename TreeT>
void ComputeSparseCubeRanges(const TreeT& tree, const openvdb::CoordBBox& samples,
  const CubeLattice& lattice, CubeRanges& ranges)
{
  using ValueT = typename TreeT::ValueType;
  for (int a = 0; a < 3; ++a)
  {
    if (samples.dim()[a] != lattice.SampleDims[a])
    {
      throw std::invalid_argument("ComputeSparseCubeRanges: the lattice's sample dimensions "
                                  "differ from the sample box");
    }
  }
  ranges.Reset(lattice);
  CubeUpdater update{ lattice, ranges };

  // 1. Space outside every root entry is the background: visit the root-aligned blocks over
  //    the box (a handful: a root child spans 4096^3 voxels) and apply it where no entry is.
  using RootChildT = typename TreeT::RootNodeType::ChildNodeType;
  const int rootDim = static_cast<int>(RootChildT::DIM);
  const double background = static_cast<double>(tree.background());
  auto blockOrigin = [rootDim](int x) { return x & ~(rootDim - 1); };
  if (!std::isnan(background))
  {
    for (int z = blockOrigin(samples.min().z()); z <= samples.max().z(); z += rootDim)
    {
      for (int y = blockOrigin(samples.min().y()); y <= samples.max().y(); y += rootDim)
      {
        for (int x = blockOrigin(samples.min().x()); x <= samples.max().x(); x += rootDim)
        {
          const openvdb::Coord o(x, y, z);
          if (tree.getValueDepth(o) < 0)
          {
            update.ApplyBox(
              samples, openvdb::CoordBBox::createCube(o, rootDim), background, background);
          }
        }
      }
    }
  }

  // 2. Tiles, active or not, at every level above the leaves: one update per tile.
  typename TreeT::ValueAllCIter tile = tree.cbeginValueAll();
  tile.setMaxDepth(tree.treeDepth() - 2);
  for (; tile; ++tile)
  {
    const double v = static_cast<double>(*tile);
    if (std::isnan(v))
    {
      continue;
    }
    openvdb::CoordBBox box;
    tile.getBoundingBox(box);
    update.ApplyBox(samples, box, v, v);
  }

  // 3. Leaves: every voxel, active or not (an inactive voxel holds a value too).
  using LeafT = typename TreeT::LeafNodeType;
  const int n = static_cast<int>(LeafT::DIM);
  for (auto leaf = tree.cbeginLeaf(); leaf; ++leaf)
  {
    openvdb::CoordBBox lbox = leaf->getNodeBoundingBox();
    lbox.intersect(samples);
    if (lbox.empty())
    {
      continue;
    }
    const openvdb::Coord o = leaf->origin();
    const ValueT* data = leaf->buffer().data();
    for (int x = lbox.min().x(); x <= lbox.max().x(); ++x)
    {
      for (int y = lbox.min().y(); y <= lbox.max().y(); ++y)
      {
        for (int z = lbox.min().z(); z <= lbox.max().z(); ++z)
        {
          // The leaf's values are z fastest: offset = (x * n + y) * n + z, local coordinates.
          const double v =
            static_cast<double>(data[((x - o.x()) * n + (y - o.y())) * n + (z - o.z())]);
          if (std::isnan(v))
          {
            continue;
          }
          const std::array<int, 3> s{ { x - samples.min().x(), y - samples.min().y(),
            z - samples.min().z() } };
          update.Apply(s, s, v, v);
        }
      }
    }
  }
}

template void ComputeSparseCubeRanges<openvdb::FloatTree>(
  const openvdb::FloatTree&, const openvdb::CoordBBox&, const CubeLattice&, CubeRanges&);
template void ComputeSparseCubeRanges<openvdb::DoubleTree>(
  const openvdb::DoubleTree&, const openvdb::CoordBBox&, const CubeLattice&, CubeRanges&);
} // namespace vtkparc
