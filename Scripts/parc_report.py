#!/usr/bin/env python3
# SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
# SPDX-License-Identifier: BSD-3-Clause
"""The main job: PARC cubes of a real volume, balanced over N ranks, naive vs balanced.

    python3 Scripts/parc_report.py [--ranks 4] [--level 5] [--axis z] [--out parc-output]

Reads neghip from Data/, classifies its cubes with the opacity transfer function, balances
the per-slab cube counts for N ranks with every method, prints a per-rank report and writes
it as CSV and a plot PNG. Prints where the files are."""
import argparse
import csv
import os
import sys

from vtkmodules.vtkCommonDataModel import vtkPiecewiseFunction
from vtkmodules.vtkIOImage import vtkImageReader2

import vtkparc

HERE = os.path.dirname(os.path.abspath(__file__))
DATA = os.path.join(HERE, "..", "Data")
METHODS = (("naive", "SetMethodToNaive"), ("minmax", "SetMethodToMinMax"),
           ("minsqdev", "SetMethodToMinSquaredDeviation"))


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--ranks", type=int, default=4)
    p.add_argument("--level", type=int, default=5)
    p.add_argument("--axis", choices="xyz", default="z")
    p.add_argument("--out", default="parc-output")
    args = p.parse_args()
    if args.ranks < 1:
        p.error("--ranks must be at least 1")
    os.makedirs(args.out, exist_ok=True)

    reader = vtkImageReader2()
    reader.SetFileName(os.path.join(DATA, "neghip_64x64x64_uint8.raw"))
    reader.SetFileDimensionality(3)
    reader.SetDataScalarTypeToUnsignedChar()
    reader.SetDataExtent(0, 63, 0, 63, 0, 63)
    reader.FileLowerLeftOn()
    opacity = vtkPiecewiseFunction()  # the transfer function the renderer uses for neghip
    opacity.AddPoint(0, 0.0)
    opacity.AddPoint(40, 0.0)
    opacity.AddPoint(255, 0.6)

    cubes = vtkparc.vtkPARCCubeFilter()
    cubes.SetInputConnection(reader.GetOutputPort())
    cubes.SetLevel(args.level)
    cubes.SetOpacityFunction(opacity)
    cubes.UseOpacityFunctionOn()
    cubes.Update()
    axis = "xyz".index(args.axis)
    counts = cubes.GetSlabCounts(axis)
    slab_counts = [counts.GetValue(i) for i in range(counts.GetNumberOfValues())]
    dims = [0, 0, 0]
    cubes.GetCubeDimensions(dims)
    print(f"neghip 64^3, level {args.level}: {dims[0]}x{dims[1]}x{dims[2]} cubes, "
          f"{cubes.GetNumberOfNonEmptyCubes()} non-empty; {len(slab_counts)} slabs along {args.axis}")

    balancer = vtkparc.vtkSlabBalancer()
    balancer.SetInputConnection(cubes.GetOutputPort())
    balancer.SetNumberOfPieces(args.ranks)
    balancer.SetSlabAxis(axis)
    results = {}
    for name, setter in METHODS:
        getattr(balancer, setter)()
        balancer.Update()
        rows = []
        for r in range(args.ranks):
            rng, ext = [0, 0], [0] * 6
            balancer.GetPieceSlabRange(r, rng)
            balancer.GetPieceExtent(r, ext)
            rows.append((r, rng[0], rng[1], rng[1] - rng[0], int(balancer.GetPieceCost(r)), ext))
        results[name] = (rows, balancer.GetMaximumPieceCost(), balancer.GetImbalance(),
                         balancer.GetSquaredDeviation())

    mean = cubes.GetNumberOfNonEmptyCubes() / args.ranks
    print(f"\nper-rank cubes (mean {mean:.1f}):")
    print(f"{'rank':>4} | " + " | ".join(f"{n:>22}" for n, _ in METHODS))
    print(f"{'':>4} | " + " | ".join(f"{'slabs':>12} {'cubes':>9}" for _ in METHODS))
    for r in range(args.ranks):
        cells = []
        for name, _ in METHODS:
            row = results[name][0][r]
            cells.append(f"{f'[{row[1]},{row[2]})':>12} {row[4]:>9}")
        print(f"{r:>4} | " + " | ".join(cells))
    print(f"{'max':>4} | " + " | ".join(f"{int(results[n][1]):>22}" for n, _ in METHODS))
    print(f"{'imb':>4} | " + " | ".join(f"{results[n][2]:>22.3f}" for n, _ in METHODS))
    naive_imb, mm_imb = results["naive"][2], results["minmax"][2]
    print(f"\nmax/mean: naive {naive_imb:.3f} -> MinMax {mm_imb:.3f} "
          f"({100 * (1 - results['minmax'][1] / results['naive'][1]):.1f}% less work on the busiest rank)")

    csv_path = os.path.join(args.out, "parc_balance_report.csv")
    with open(csv_path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["method", "rank", "first_slab", "end_slab", "slabs", "cubes",
                    "ext_xmin", "ext_xmax", "ext_ymin", "ext_ymax", "ext_zmin", "ext_zmax"])
        for name, _ in METHODS:
            for row in results[name][0]:
                w.writerow([name, *row[:5], *row[5]])

    png_path = os.path.join(args.out, "parc_balance_report.png")
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (ax0, ax1) = plt.subplots(1, 2, figsize=(11, 4.2))
    ax0.bar(range(len(slab_counts)), slab_counts, color="#888")
    colors = {"naive": "#d62728", "minmax": "#1f77b4", "minsqdev": "#2ca02c"}
    for name, style in (("naive", "--"), ("minmax", "-")):
        for row in results[name][0][1:]:
            ax0.axvline(row[1] - 0.5, color=colors[name], linestyle=style, lw=1.5)
    ax0.set_xlabel(f"cube slab along {args.axis}")
    ax0.set_ylabel("non-empty cubes")
    ax0.set_title("per-slab PARC cubes; cuts: naive (dashed), MinMax (solid)")
    width = 0.27
    for i, (name, _) in enumerate(METHODS):
        ax1.bar([r + (i - 1) * width for r in range(args.ranks)], [row[4] for row in results[name][0]],
                width, label=f"{name} (max/mean {results[name][2]:.2f})", color=colors[name])
    ax1.axhline(mean, color="k", lw=1, linestyle=":")
    ax1.set_xlabel("rank")
    ax1.set_ylabel("cubes")
    ax1.set_xticks(range(args.ranks))
    ax1.set_title(f"per-rank work, {args.ranks} ranks")
    ax1.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(png_path, dpi=110)
    print(f"\nwrote {os.path.abspath(csv_path)}\nwrote {os.path.abspath(png_path)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
