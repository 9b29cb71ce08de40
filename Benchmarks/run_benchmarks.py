#!/usr/bin/env python3
# SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
# SPDX-License-Identifier: BSD-3-Clause
"""Run the vtkPARC benchmarks and plot them.

    python3 Benchmarks/run_benchmarks.py [--build build] [--out Benchmarks/results]

Decompresses the CT head from Data/ into the build tree, runs BenchmarkPARCFilters (cube
pass throughput, partition speed) and writes filters.csv and filters.png under --out."""
import csv
import lzma
import os
import subprocess
import sys

import bench_common
from bench_common import ROOT


def main():
    p = bench_common.parser(__doc__)
    args = p.parse_args()
    os.makedirs(args.out, exist_ok=True)
    data_dir = os.path.join(args.build, "Benchmarks", "data")
    os.makedirs(data_dir, exist_ok=True)
    ct = os.path.join(data_dir, "CThead_256x256x113_uint16be.raw")
    if not os.path.exists(ct):
        with lzma.open(os.path.join(ROOT, "Data", "CThead_256x256x113_uint16be.raw.xz")) as src, open(ct, "wb") as dst:
            dst.write(src.read())
    csv_path = os.path.join(args.out, "filters.csv")
    exe = os.path.join(args.build, "bin", "BenchmarkPARCFilters")
    subprocess.run([exe, csv_path, ct], check=True)

    rows = list(csv.DictReader(open(csv_path)))
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (ax0, ax1) = plt.subplots(1, 2, figsize=(12, 4.5))
    cube = [r for r in rows if r["benchmark"] in ("cube-ranges", "cube-filter")]
    labels = [f"{r['dataset']}\n{r['benchmark']} {r['detail'].split(',')[0]}" for r in cube if r["threads"] == "2"]
    for k, threads in enumerate(("1", "2")):
        vals = [float(r["mvoxels_per_second"]) for r in cube if r["threads"] == threads]
        ax0.barh([i + 0.4 * k for i in range(len(vals))], vals, 0.4, label=f"{threads} thread(s)")
    ax0.set_yticks([i + 0.2 for i in range(len(labels))])
    ax0.set_yticklabels(labels, fontsize=6)
    ax0.axvline(500, color="r", linestyle=":", label="target 500 Mvox/s (2 cores)")
    ax0.set_xlabel("Mvoxels / s (median)")
    ax0.legend(fontsize=7)
    part = [r for r in rows if r["benchmark"].startswith("partition")]
    ax1.bar(range(len(part)), [1e3 * float(r["median_seconds"]) for r in part])
    ax1.set_xticks(range(len(part)))
    ax1.set_xticklabels([f"{r['benchmark'][10:]}\n{r['dataset']}" for r in part], fontsize=7)
    ax1.axhline(10, color="r", linestyle=":", label="target 10 ms")
    ax1.set_ylabel("ms (median), n=4096 slabs, P=1024 pieces")
    ax1.legend(fontsize=7)
    fig.tight_layout()
    png = os.path.join(args.out, "filters.png")
    fig.savefig(png, dpi=110)
    print(f"wrote {csv_path}\nwrote {png}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
