// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
#include "vtkPARCSparseCubes.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <new>
#include <set>
#include <stdexcept>
#include <vector>

#include <malloc.h> // malloc_trim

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

  // 1. Space outside every root entry is the background. The root-aligned blocks over the box
  //    (a root child spans 4096^3 voxels) are few for real grids: visit them and apply the
  //    background where no entry is. A box of very many blocks (two voxels 2^30 apart) would
  //    make that loop endless; then each cube checks the blocks it spans against the entries
  //    instead (a cube spanning more blocks than there are entries is never covered).
  using RootChildT = typename TreeT::RootNodeType::ChildNodeType;
  const int rootDim = static_cast<int>(RootChildT::DIM);
  const double background = static_cast<double>(tree.background());
  auto blockOrigin = [rootDim](int x) { return x & ~(rootDim - 1); };
  if (!std::isnan(background))
  {
    std::int64_t blocks = 1;
    for (int a = 0; a < 3; ++a)
    {
      blocks *=
        (static_cast<std::int64_t>(samples.max()[a]) - blockOrigin(samples.min()[a])) / rootDim + 1;
    }
    if (blocks <= lattice.GetNumberOfCubes() + 4096)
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
            if (x > samples.max().x() - rootDim)
            {
              break; // the next origin would overflow near the end of the index range
            }
          }
          if (y > samples.max().y() - rootDim)
          {
            break;
          }
        }
        if (z > samples.max().z() - rootDim)
        {
          break;
        }
      }
    }
    else
    {
      std::set<std::array<int, 3>> entries;
      for (auto it = tree.root().cbeginChildAll(); it; ++it)
      {
        const openvdb::Coord c = it.getCoord();
        entries.insert({ { blockOrigin(c.x()), blockOrigin(c.y()), blockOrigin(c.z()) } });
      }
      const std::int64_t nEntries = static_cast<std::int64_t>(entries.size());
      for (int k = 0; k < lattice.CubeDims[2]; ++k)
        for (int j = 0; j < lattice.CubeDims[1]; ++j)
          for (int i = 0; i < lattice.CubeDims[0]; ++i)
          {
            const int cube[3] = { i, j, k };
            int b0[3], b1[3];
            std::int64_t spanned = 1;
            for (int a = 0; a < 3; ++a)
            {
              b0[a] = blockOrigin(samples.min()[a] + lattice.FirstSample(a, cube[a]));
              b1[a] = blockOrigin(samples.min()[a] + lattice.LastSample(a, cube[a]));
              spanned *= (static_cast<std::int64_t>(b1[a]) - b0[a]) / rootDim + 1;
            }
            bool covered = spanned <= nEntries;
            for (std::int64_t z = b0[2]; covered && z <= b1[2]; z += rootDim)
              for (std::int64_t y = b0[1]; covered && y <= b1[1]; y += rootDim)
                for (std::int64_t x = b0[0]; covered && x <= b1[0]; x += rootDim)
                {
                  covered =
                    entries.count(
                      { { static_cast<int>(x), static_cast<int>(y), static_cast<int>(z) } }) != 0;
                }
            if (!covered)
            {
              const std::int64_t c = lattice.CubeIndex(i, j, k);
              ranges.Minimum[c] = std::min(ranges.Minimum[c], background);
              ranges.Maximum[c] = std::max(ranges.Maximum[c], background);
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

  // 3. Leaves: every voxel, active or not (an inactive voxel holds a value too). A leaf meets
  //    a few cubes per axis; its voxels are cut into one run per cube along each axis (a
  //    sample on a cube boundary belongs to both cubes, so runs overlap there) and each
  //    sub-box's min/max is applied once, so a voxel costs a comparison, not a cube update.
  using LeafT = typename TreeT::LeafNodeType;
  const int n = static_cast<int>(LeafT::DIM);
  struct Run
  {
    int Cube, First, Last; // lattice-local samples [First, Last] of cube Cube
  };
  std::vector<Run> runs[3];
  for (auto leaf = tree.cbeginLeaf(); leaf; ++leaf)
  {
    openvdb::CoordBBox lbox = leaf->getNodeBoundingBox();
    lbox.intersect(samples);
    if (lbox.empty())
    {
      continue;
    }
    for (int a = 0; a < 3; ++a)
    {
      runs[a].clear();
      const int lo = lbox.min()[a] - samples.min()[a], hi = lbox.max()[a] - samples.min()[a];
      int first, last;
      update.CubeSpan(a, lo, hi, first, last);
      for (int i = first; i <= last; ++i)
      {
        runs[a].push_back(
          { i, std::max(lo, lattice.FirstSample(a, i)), std::min(hi, lattice.LastSample(a, i)) });
      }
    }
    const openvdb::Coord o = leaf->origin() - samples.min();
    const ValueT* data = leaf->buffer().data();
    for (const Run& rz : runs[2])
      for (const Run& ry : runs[1])
        for (const Run& rx : runs[0])
        {
          double lo = std::numeric_limits<double>::infinity(), hi = -lo;
          for (int x = rx.First; x <= rx.Last; ++x)
          {
            for (int y = ry.First; y <= ry.Last; ++y)
            {
              // The leaf's values are z fastest: offset = (x * n + y) * n + z, local coordinates.
              const ValueT* row = data + ((x - o.x()) * n + (y - o.y())) * n - o.z();
              for (int z = rz.First; z <= rz.Last; ++z)
              {
                const double v = static_cast<double>(row[z]);
                // NaN fails both comparisons: ignored, as in the dense reduction.
                lo = v < lo ? v : lo;
                hi = v > hi ? v : hi;
              }
            }
          }
          if (lo <= hi)
          {
            const std::int64_t c = lattice.CubeIndex(rx.Cube, ry.Cube, rz.Cube);
            ranges.Minimum[c] = std::min(ranges.Minimum[c], lo);
            ranges.Maximum[c] = std::max(ranges.Maximum[c], hi);
          }
        }
  }
}

template <typename TreeT>
void BuildBrickStore(const TreeT& tree, const openvdb::CoordBBox& samples,
  const CubeLattice& lattice, int apron, const std::vector<std::uint8_t>* load, BrickStore& store,
  TreeT* release)
{
  if (release && release != &tree)
  {
    throw std::invalid_argument("BuildBrickStore: the tree to release is not the tree read");
  }
  for (int a = 0; a < 3; ++a)
  {
    if (samples.dim()[a] != lattice.SampleDims[a])
    {
      throw std::invalid_argument(
        "BuildBrickStore: the lattice's sample dimensions differ from the sample box");
    }
  }
  if (load && static_cast<std::int64_t>(load->size()) != lattice.GetNumberOfCubes())
  {
    throw std::invalid_argument("BuildBrickStore: one load flag per cube is needed");
  }
  store.Reset(lattice, apron, static_cast<float>(tree.background()));
  openvdb::tree::ValueAccessor<const TreeT> acc(tree);
  using LeafT = typename TreeT::LeafNodeType;
  const int leafDim = static_cast<int>(LeafT::DIM);
  const openvdb::Coord s0 = samples.min();
  auto clampTo = [&](int a, int v)
  {
    const int last = lattice.SampleDims[a] - 1;
    return v < 0 ? 0 : (v > last ? last : v);
  };
  auto same = [](float a, float b) { return a == b || (std::isnan(a) && std::isnan(b)); };
  const std::size_t brickSize = store.BrickSize();
  // Two passes: which cubes need a brick first, so that the bricks are allocated once, at their
  // size (a growing vector would hold up to twice the bricks while it reallocates).
  constexpr std::int32_t Pending = 0;
  std::size_t pending = 0;
  for (int k = 0; k < lattice.CubeDims[2]; ++k)
    for (int j = 0; j < lattice.CubeDims[1]; ++j)
      for (int i = 0; i < lattice.CubeDims[0]; ++i)
      {
        const int cube[3] = { i, j, k };
        // The cube's samples and apron, clamped to the volume, in index space.
        openvdb::Coord lo, hi;
        for (int a = 0; a < 3; ++a)
        {
          lo[a] = s0[a] + clampTo(a, lattice.FirstSample(a, cube[a]) - apron);
          hi[a] = s0[a] + clampTo(a, lattice.LastSample(a, cube[a]) + apron);
        }
        // Uniform iff no leaf meets the box and every leaf-sized block of it (a tile or the
        // background, so constant over the block) has the same value.
        bool uniform = true;
        float value = 0.0f;
        bool first = true;
        const auto blockOf = [leafDim](int v) { return v & ~(leafDim - 1); };
        for (int z = blockOf(lo.z()); uniform && z <= hi.z(); z += leafDim)
          for (int y = blockOf(lo.y()); uniform && y <= hi.y(); y += leafDim)
            for (int x = blockOf(lo.x()); uniform && x <= hi.x(); x += leafDim)
            {
              const openvdb::Coord o(x, y, z);
              if (acc.probeConstLeaf(o))
              {
                uniform = false;
                break;
              }
              const float v = static_cast<float>(acc.getValue(o));
              uniform = first || same(v, value);
              value = v;
              first = false;
            }
        const std::int64_t c = lattice.CubeIndex(i, j, k);
        if (uniform)
        {
          store.UniformValue[c] = value;
        }
        else if (load && !(*load)[c])
        {
          store.BrickOf[c] = BrickStore::NotLoaded;
        }
        else
        {
          store.BrickOf[c] = Pending;
          ++pending;
        }
      }
  if (pending > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()) ||
    pending > std::numeric_limits<std::size_t>::max() / (brickSize ? brickSize : 1))
  {
    throw std::bad_alloc();
  }
  store.Bricks.reserve(pending * brickSize);
  // The leaves by their z, released (see `release`) once the planes of cubes that read them
  // are built: a plane k reads z from its first sample - apron on.
  std::vector<openvdb::Coord> leaves;
  if (release)
  {
    for (auto it = tree.cbeginLeaf(); it; ++it)
    {
      leaves.push_back(it->origin());
    }
    std::sort(leaves.begin(), leaves.end(),
      [](const openvdb::Coord& a, const openvdb::Coord& b) { return a.z() < b.z(); });
  }
  std::size_t released = 0, sinceTrim = 0;
  const auto releaseBelow = [&](int z)
  {
    for (; released < leaves.size() && leaves[released].z() + leafDim - 1 < z; ++released)
    {
      acc.clear(); // it may cache the leaf
      release->addTile(1, leaves[released], release->background(), false);
      if (++sinceTrim == 4096) // 8 MiB of float leaves: give the free pages back
      {
        malloc_trim(0);
        sinceTrim = 0;
      }
    }
  };
  for (int k = 0; k < lattice.CubeDims[2]; ++k)
  {
    if (release)
    {
      releaseBelow(s0.z() + clampTo(2, lattice.FirstSample(2, k) - apron));
    }
    for (int j = 0; j < lattice.CubeDims[1]; ++j)
      for (int i = 0; i < lattice.CubeDims[0]; ++i)
      {
        const std::int64_t c = lattice.CubeIndex(i, j, k);
        if (store.BrickOf[c] != Pending)
        {
          continue;
        }
        const std::size_t b = store.Bricks.size() / brickSize;
        store.BrickOf[c] = static_cast<std::int32_t>(b);
        store.Bricks.resize(store.Bricks.size() + brickSize); // within the reserve: no copy
        float* out = store.Bricks.data() + b * brickSize;
        const int d0 = store.BrickDim(0), d1 = store.BrickDim(1), d2 = store.BrickDim(2);
        for (int lz = 0; lz < d2; ++lz)
        {
          const int gz = s0.z() + clampTo(2, lattice.FirstSample(2, k) - apron + lz);
          for (int ly = 0; ly < d1; ++ly)
          {
            const int gy = s0.y() + clampTo(1, lattice.FirstSample(1, j) - apron + ly);
            for (int lx = 0; lx < d0; ++lx)
            {
              const int gx = s0.x() + clampTo(0, lattice.FirstSample(0, i) - apron + lx);
              *out++ = static_cast<float>(acc.getValue(openvdb::Coord(gx, gy, gz)));
            }
          }
        }
        // A brick of one value (inside a leaf, e.g. a level set's inactive -background
        // voxels) is uniform after all: one float instead of a brick (the same bits).
        const float* brick = store.Bricks.data() + b * brickSize;
        std::uint32_t bits0;
        std::memcpy(&bits0, brick, sizeof bits0);
        bool constant = true;
        for (std::size_t n = 1; constant && n < brickSize; ++n)
        {
          std::uint32_t bits;
          std::memcpy(&bits, brick + n, sizeof bits);
          constant = bits == bits0;
        }
        if (constant)
        {
          store.UniformValue[c] = brick[0];
          store.BrickOf[c] = BrickStore::Uniform;
          store.Bricks.resize(b * brickSize);
        }
      }
  }
  if (release)
  {
    releaseBelow(std::numeric_limits<int>::max());
    malloc_trim(0);
  }
  // The reserve's end that constant bricks left unused was never written: those pages are not
  // resident (no shrink_to_fit, which would copy every brick).
}

template void BuildBrickStore<openvdb::FloatTree>(const openvdb::FloatTree&,
  const openvdb::CoordBBox&, const CubeLattice&, int, const std::vector<std::uint8_t>*, BrickStore&,
  openvdb::FloatTree*);
template void BuildBrickStore<openvdb::DoubleTree>(const openvdb::DoubleTree&,
  const openvdb::CoordBBox&, const CubeLattice&, int, const std::vector<std::uint8_t>*, BrickStore&,
  openvdb::DoubleTree*);

template void ComputeSparseCubeRanges<openvdb::FloatTree>(
  const openvdb::FloatTree&, const openvdb::CoordBBox&, const CubeLattice&, CubeRanges&);
template void ComputeSparseCubeRanges<openvdb::DoubleTree>(
  const openvdb::DoubleTree&, const openvdb::CoordBBox&, const CubeLattice&, CubeRanges&);
} // namespace vtkparc
