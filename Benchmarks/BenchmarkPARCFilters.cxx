// SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
// SPDX-License-Identifier: BSD-3-Clause
// Throughput of the PARC cube pass and speed of the slab partitions.
//
//   BenchmarkPARCFilters <out.csv> [CThead_256x256x113_uint16be.raw]
//
// Cube pass: voxels/s of the one-pass min/max (the core) and of a whole vtkPARCCubeFilter
// update (ranges + classification + box output), on the CT head (if given) and on 512^3
// synthetic volumes of 8 and 16 bits, with 1 and 2 threads. Partitions: n = 4096 slabs,
// P = 1024 pieces, MinMax and MinSquaredDeviation. Median of repeated runs.
#include "vtkPARCCubeFilter.h"
#include "vtkPARCCubeGrid.h"
#include "vtkPARCSlabPartition.h"

#include "vtkDataArray.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkSMPTools.h"
#include "vtkSmartPointer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <functional>
#include <random>
#include <string>
#include <vector>

namespace
{
double MedianSeconds(int runs, const std::function<void()>& work)
{
  std::vector<double> t;
  for (int r = 0; r < runs; ++r)
  {
    const auto a = std::chrono::steady_clock::now();
    work();
    t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count());
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

// Marschner-Lobb-like smooth field with 16-bit or 8-bit range, mostly below the threshold
// band so that, as in real data, a minority of cubes is visible.
template <typename T>
vtkSmartPointer<vtkImageData> Synthetic(int n, int type)
{
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(n, n, n);
  image->AllocateScalars(type, 1);
  T* p = static_cast<T*>(image->GetPointData()->GetScalars()->GetVoidPointer(0));
  const double maxValue = type == VTK_UNSIGNED_CHAR ? 255.0 : 4095.0;
  vtkSMPTools::For(0, n,
    [&](vtkIdType z0, vtkIdType z1)
    {
      for (vtkIdType z = z0; z < z1; ++z)
      {
        for (int y = 0; y < n; ++y)
        {
          for (int x = 0; x < n; ++x)
          {
            const double u = 2.0 * x / (n - 1) - 1, v = 2.0 * y / (n - 1) - 1,
                         w = 2.0 * z / (n - 1) - 1;
            const double r = std::sqrt(u * u + v * v);
            const double ml = (1 - std::sin(M_PI * w / 2) +
                                0.25 * (1 + std::cos(2 * M_PI * 6 * std::cos(M_PI * r / 2)))) /
              2.5;
            p[x + static_cast<std::size_t>(n) * (y + static_cast<std::size_t>(n) * z)] =
              static_cast<T>(std::min(maxValue, std::max(0.0, ml * maxValue)));
          }
        }
      }
    });
  return image;
}

vtkSmartPointer<vtkImageData> ReadCTHead(const std::string& path)
{
  std::ifstream in(path, std::ios::binary);
  if (!in)
  {
    return nullptr;
  }
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(256, 256, 113);
  image->SetSpacing(1, 1, 2);
  image->AllocateScalars(VTK_UNSIGNED_SHORT, 1);
  auto* p = static_cast<std::uint16_t*>(image->GetPointData()->GetScalars()->GetVoidPointer(0));
  const std::size_t n = 256u * 256u * 113u;
  in.read(reinterpret_cast<char*>(p), static_cast<std::streamsize>(n * 2));
  if (static_cast<std::size_t>(in.gcount()) != n * 2)
  {
    return nullptr;
  }
  for (std::size_t i = 0; i < n; ++i)
  {
    p[i] = static_cast<std::uint16_t>((p[i] >> 8) | (p[i] << 8)); // big-endian file
  }
  return image;
}

struct Row
{
  std::string What, Dataset, Detail;
  int Threads;
  double Seconds, Rate;
};

template <typename T>
void BenchCubes(const char* name, vtkImageData* image, double lo, double hi, std::vector<Row>& rows)
{
  int dims[3];
  image->GetDimensions(dims);
  const double voxels = static_cast<double>(dims[0]) * dims[1] * dims[2];
  const int runs = voxels > 5e7 ? 5 : 11;
  for (int threads : { 1, 2 })
  {
    vtkSMPTools::Initialize(threads);
    for (int level : { 4, 6 })
    {
      const auto lattice = vtkparc::CubeLattice::FromLevel(dims, level);
      vtkparc::CubeRanges ranges;
      ranges.Reset(lattice);
      vtkparc::SampleBlock<T> block;
      block.Data = static_cast<const T*>(image->GetPointData()->GetScalars()->GetVoidPointer(0));
      block.Dims = { { dims[0], dims[1], dims[2] } };
      const double core = MedianSeconds(runs,
        [&] {
          vtkparc::ComputeCubeRanges(block, { { 0, 0, 0 } }, lattice.CubeDims, ranges);
        });
      rows.push_back({ "cube-ranges", name, "level " + std::to_string(level), threads, core,
        voxels / core / 1e6 });

      vtkNew<vtkPARCCubeFilter> f;
      f->SetInputData(image);
      f->SetLevel(level);
      f->SetLowThreshold(lo);
      f->SetHighThreshold(hi);
      const double filter = MedianSeconds(runs,
        [&]
        {
          image->GetPointData()->GetScalars()->Modified(); // force the voxel pass every run
          f->Update();
        });
      rows.push_back({ "cube-filter", name,
        "level " + std::to_string(level) + ", " + std::to_string(f->GetNumberOfNonEmptyCubes()) +
          " cubes",
        threads, filter, voxels / filter / 1e6 });
      // Re-classification only (threshold change): no voxel is read.
      double step = 0;
      const double reclassify = MedianSeconds(runs,
        [&]
        {
          step += 1;
          f->SetLowThreshold(lo + step);
          f->Update();
        });
      rows.push_back(
        { "cube-reclassify", name, "level " + std::to_string(level), threads, reclassify, 0 });
    }
  }
}

void BenchPartitions(std::vector<Row>& rows)
{
  std::mt19937 rng(42);
  const int n = 4096, pieces = 1024;
  std::vector<double> uniform(n), profile(n);
  std::uniform_int_distribution<int> d(0, 4096);
  for (int i = 0; i < n; ++i)
  {
    uniform[i] = d(rng);
    // A volume-like profile: empty borders, two lobes.
    const double x = (i + 0.5) / n;
    profile[i] = std::floor(4096 *
      (std::exp(-std::pow((x - 0.35) / 0.08, 2)) + std::exp(-std::pow((x - 0.65) / 0.1, 2))));
  }
  vtkSMPTools::Initialize(1);
  for (const auto& input :
    { std::make_pair("uniform-random", &uniform), std::make_pair("two-lobes", &profile) })
  {
    for (auto method : { vtkparc::PartitionMethod::Naive, vtkparc::PartitionMethod::MinMax,
           vtkparc::PartitionMethod::MinSquaredDeviation })
    {
      vtkparc::SlabPartition result;
      const double t =
        MedianSeconds(7, [&] { result = vtkparc::PartitionSlabs(*input.second, pieces, method); });
      const char* names[] = { "naive", "minmax", "minsqdev" };
      char detail[128];
      std::snprintf(
        detail, sizeof(detail), "n=%d P=%d max/mean %.4f", n, pieces, result.GetImbalance());
      rows.push_back({ std::string("partition-") + names[static_cast<int>(method)], input.first,
        detail, 1, t, 0 });
      if (method == vtkparc::PartitionMethod::MinSquaredDeviation)
      {
        // The dense DP the pruned one replaced: same cuts, and how much slower.
        std::vector<int> dense;
        const double td = MedianSeconds(
          7, [&] { dense = vtkparc::DenseMinSquaredDeviationCuts(*input.second, pieces); });
        std::snprintf(detail, sizeof(detail), "n=%d P=%d dense DP, cuts %s", n, pieces,
          dense == result.Cuts ? "equal" : "DIFFER");
        rows.push_back({ "partition-minsqdev-dense", input.first, detail, 1, td, 0 });
      }
    }
  }
}
} // anonymous namespace

int main(int argc, char* argv[])
{
  if (argc < 2)
  {
    std::fprintf(stderr, "usage: %s out.csv [CThead_256x256x113_uint16be.raw]\n", argv[0]);
    return 2;
  }
  vtkparc::EnsureThreadedSMPBackend();
  std::vector<Row> rows;
  BenchPartitions(rows);
  if (argc > 2)
  {
    auto ct = ReadCTHead(argv[2]);
    if (!ct)
    {
      std::fprintf(stderr, "cannot read the CT head from %s\n", argv[2]);
      return 1;
    }
    BenchCubes<std::uint16_t>("cthead-256x256x113-u16", ct, 1000, 4095, rows);
  }
  {
    auto u8 = Synthetic<std::uint8_t>(512, VTK_UNSIGNED_CHAR);
    BenchCubes<std::uint8_t>("ml-512^3-u8", u8, 160, 255, rows);
  }
  {
    auto u16 = Synthetic<std::uint16_t>(512, VTK_UNSIGNED_SHORT);
    BenchCubes<std::uint16_t>("ml-512^3-u16", u16, 2600, 4095, rows);
  }

  std::ofstream csv(argv[1]);
  csv << "benchmark,dataset,detail,threads,median_seconds,mvoxels_per_second\n";
  std::printf("%-16s %-24s %-34s %7s %12s %10s\n", "benchmark", "dataset", "detail", "threads",
    "median ms", "Mvox/s");
  for (const auto& r : rows)
  {
    csv << r.What << "," << r.Dataset << ",\"" << r.Detail << "\"," << r.Threads << "," << r.Seconds
        << "," << r.Rate << "\n";
    std::printf("%-16s %-24s %-34s %7d %12.3f %10.0f\n", r.What.c_str(), r.Dataset.c_str(),
      r.Detail.c_str(), r.Threads, 1e3 * r.Seconds, r.Rate);
  }
  return 0;
}
