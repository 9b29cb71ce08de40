#!/usr/bin/env python3
# SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
# SPDX-License-Identifier: BSD-3-Clause
"""The main job's balance report: the partition the renderer used, naive against balanced.

    python3 Scripts/parc_report.py [--out parc-output]

Reads what Scripts/parc_render.py wrote into --out (run it first: `Scripts/run.sh main` does
both): the per-slab costs every balance of the renderer partitioned (parc_render_slabs.csv) and
each rank's slabs and non-empty cubes in the first frame (parc_render_report.csv). Nothing is
recomputed: the report shows exactly the partitions vtkParallelRayCastMapper rendered with.
Prints a per-rank table and the max/mean imbalance of each method, writes
parc_balance_report.csv and parc_balance_report.png, and prints where they are."""
import argparse
import csv
import os
import sys
from collections import defaultdict


def read_render(out):
    slabs_path = os.path.join(out, "parc_render_slabs.csv")
    ranks_path = os.path.join(out, "parc_render_report.csv")
    for path in (slabs_path, ranks_path):
        if not os.path.exists(path):
            sys.exit(f"error: {path} is missing; run Scripts/parc_render.py --out {out} first")
    costs, dataset, ranks = defaultdict(list), None, 0
    with open(slabs_path) as fh:
        for row in csv.DictReader(fh):
            dataset, ranks = row["dataset"], int(row["ranks"])
            costs[row["method"]].append(float(row["cost"]))
    pieces = defaultdict(list)  # method -> [(rank, first, end, cubes)] of frame 0
    work = defaultdict(list)  # method -> [(rank, predicted, samples)] of frame 0
    with open(ranks_path) as fh:
        for row in csv.DictReader(fh):
            if int(row["frame"]) == 0:
                pieces[row["method"]].append((int(row["rank"]), int(float(row["first_slab"])),
                                              int(float(row["end_slab"])), int(float(row["cubes"]))))
                work[row["method"]].append((int(row["rank"]), float(row.get("predicted_cost") or 0),
                                            float(row["samples"])))
    return dataset, ranks, dict(costs), {m: sorted(p) for m, p in pieces.items()}, \
        {m: sorted(w) for m, w in work.items()}


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--out", default="parc-output")
    args = p.parse_args()
    dataset, ranks, costs, pieces, work = read_render(args.out)
    methods = [m for m in ("naive", "minmax", "minsqdev") if m in pieces]
    if not methods or ranks < 2:
        sys.exit("error: the render has no parallel partition to report (run it on 2 or more ranks)")
    total = sum(costs[methods[0]])
    mean = total / ranks
    print(f"{dataset}: {len(costs[methods[0]])} slabs, {total:.0f} non-empty cubes, {ranks} ranks "
          f"(the renderer's partitions)")
    print(f"\nper-rank cubes (mean {mean:.1f}):")
    print(f"{'rank':>4} | " + " | ".join(f"{m:>22}" for m in methods))
    for r in range(ranks):
        cells = [f"{f'[{pieces[m][r][1]},{pieces[m][r][2]})':>12} {pieces[m][r][3]:>9}" for m in methods]
        print(f"{r:>4} | " + " | ".join(cells))
    imbalance = {m: max(c for *_, c in pieces[m]) / max(mean, 1e-12) for m in methods}
    print(f"{'imb':>4} | " + " | ".join(f"{imbalance[m]:>22.3f}" for m in methods))
    balanced = methods[-1]
    if "naive" in imbalance and balanced != "naive":
        busiest = {m: max(c for *_, c in pieces[m]) for m in methods}
        name = {"minmax": "MinMax", "minsqdev": "MinSqDev"}[balanced]
        print(f"\nmax/mean: naive {imbalance['naive']:.3f} -> {name} {imbalance[balanced]:.3f} "
              f"({100 * (1 - busiest[balanced] / max(busiest['naive'], 1)):.1f}% less work on the busiest rank)")

    # What each balance predicted a rank's work to be, against the samples it took (frame 0),
    # both as shares of the frame: how good the prediction was.
    print("\npredicted against actual work per rank, frame 0 (shares of the frame; predicted: "
          "the cost the balance used)")
    print(f"{'rank':>4} | " + " | ".join(f"{m + ' pred/actual':>22}" for m in methods))
    for r in range(ranks):
        cells = []
        for m in methods:
            tp = sum(p for _, p, _ in work[m]) or 1.0
            ts = sum(s for _, _, s in work[m]) or 1.0
            cells.append(f"{100 * work[m][r][1] / tp:>10.1f}% {100 * work[m][r][2] / ts:>10.1f}%")
        print(f"{r:>4} | " + " | ".join(cells))

    csv_path = os.path.join(args.out, "parc_balance_report.csv")
    with open(csv_path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["method", "rank", "first_slab", "end_slab", "slabs", "cubes", "predicted_cost", "samples"])
        for m in methods:
            for (r, first, end, cubes), (_, predicted, samples) in zip(pieces[m], work[m]):
                w.writerow([m, r, first, end, end - first, cubes, predicted, int(samples)])

    png_path = os.path.join(args.out, "parc_balance_report.png")
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (ax0, ax1) = plt.subplots(1, 2, figsize=(11, 4.2))
    slab_costs = costs[balanced]
    ax0.bar(range(len(slab_costs)), slab_costs, color="#888")
    colors = {"naive": "#d62728", "minmax": "#1f77b4", "minsqdev": "#2ca02c"}
    for m, style in (("naive", "--"), (balanced, "-")):
        for r, first, end, cubes in pieces.get(m, [])[1:]:
            ax0.axvline(first - 0.5, color=colors[m], linestyle=style, lw=1.5)
    ax0.set_xlabel("cube slab along the slab axis")
    ax0.set_ylabel("non-empty cubes")
    ax0.set_title(f"per-slab PARC cubes; cuts: naive (dashed), {balanced} (solid)")
    width = 0.8 / len(methods)
    for i, m in enumerate(methods):
        ax1.bar([r + (i - (len(methods) - 1) / 2) * width for r in range(ranks)], [c for *_, c in pieces[m]],
                width, label=f"{m} (max/mean {imbalance[m]:.2f})", color=colors[m])
    ax1.axhline(mean, color="k", lw=1, linestyle=":")
    ax1.set_xlabel("rank")
    ax1.set_ylabel("non-empty cubes the rank renders")
    ax1.set_xticks(range(ranks))
    ax1.set_title(f"per-rank work as rendered, {ranks} ranks")
    ax1.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(png_path, dpi=110)
    print(f"\nwrote {os.path.abspath(csv_path)}\nwrote {os.path.abspath(png_path)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
