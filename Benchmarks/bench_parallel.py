#!/usr/bin/env python3
# SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
# SPDX-License-Identifier: BSD-3-Clause
"""Distributed rendering: ranks, partitions and compositing.

    python3 Benchmarks/bench_parallel.py [--build build] [--out Benchmarks/results]
        [--datasets neghip,cthead] [--ranks 1,2,4,8] [--size 512] [--frames 8] [--repeats 3]

Runs Scripts/parc_render.py under mpirun (oversubscribed: on a 2-core machine N > 2 ranks
share the cores, so their times are not speed-ups; the per-rank sample counts are the work
measure) for every dataset, rank count and partition (naive, MinMax, MinSquaredDeviation),
with binary swap; the pipeline (MinMax) at every N > 1, and direct send at the largest N.
Frames follow each other with no barrier, so the orbit's wall time per frame (median of
--repeats orbits) is the throughput each compositor reaches. Writes parallel.csv (medians
over the orbit per configuration) and plots: per-rank samples for naive vs balanced, max/mean
load over the number of ranks, and throughput per compositor over the number of ranks.
"""
import csv
import os
import statistics
import subprocess
import sys

import bench_common
from bench_common import HERE, ROOT


def main():
    p = bench_common.parser(__doc__)
    p.add_argument("--datasets", default="neghip,cthead")
    p.add_argument("--ranks", default="1,2,4,8")
    p.add_argument("--size", type=int, default=512)
    p.add_argument("--frames", type=int, default=8)
    bench_common.add_repeats(p, 3)
    args = p.parse_args()
    os.makedirs(args.out, exist_ok=True)
    env = bench_common.environment(args.build)
    bench_common.setup_sys_path(args.build)
    from parc_datasets import DATASETS
    mpi = bench_common.mpirun()
    xvfb = bench_common.XVFB
    ranks_list = [int(n) for n in args.ranks.split(",")]
    summary = []
    per_rank = {}
    for dataset in args.datasets.split(","):
        for n in ranks_list:
            runs = [("binary-swap", "naive,minmax,minsqdev")]
            if n > 1:
                runs.append(("pipeline", "minmax"))
            if n == max(ranks_list) and n > 1:
                runs.append(("direct-send", "minmax"))
            for compositor, methods in runs:
                work = os.path.join(args.out, "work", f"{dataset}-{n}-{compositor}")
                cmd = xvfb + mpi + ["-np", str(n), sys.executable, os.path.join(ROOT, "Scripts", "parc_render.py"),
                                    "--dataset", dataset, "--methods", methods, "--compositor", compositor,
                                    "--size", str(args.size), "--frames", str(args.frames),
                                    "--repeats", str(args.repeats), "--out", work]
                print(" ".join(cmd[4:]), flush=True)
                subprocess.run(cmd, env=env, check=True, stdout=subprocess.DEVNULL)
                rows = list(csv.DictReader(open(os.path.join(work, "parc_render_report.csv"))))
                paraview_ms = float("nan")
                if compositor == "binary-swap":
                    # ParaView's own volume rendering of the same scene, same ranks, same orbit.
                    name = DATASETS[dataset].file
                    raw = os.path.join(ROOT, "Data", name) if not name.endswith(".xz") else os.path.join(work, name[:-3])
                    pv = subprocess.run(xvfb + mpi + ["-np", str(n), "pvbatch", os.path.join(HERE, "pv_volume_orbit.py"),
                                                      dataset, raw, str(args.size), str(args.frames)],
                                        capture_output=True, text=True)
                    for line in pv.stdout.splitlines():
                        if line.startswith("PVFRAME"):
                            paraview_ms = float(line.split()[1])
                    print(f"  ParaView (pvbatch) N={n}: median frame {paraview_ms:.1f} ms", flush=True)
                for method in methods.split(","):
                    mine = [r for r in rows if r["method"] == method]
                    frames = sorted({int(r["frame"]) for r in mine})
                    load, timing, comp, blend, frame_ms, bytes_ = [], [], [], [], [], []
                    for k in frames:
                        fr = [r for r in mine if int(r["frame"]) == k]
                        s = [float(r["samples"]) for r in fr]
                        t = [float(r["render_ms"]) for r in fr]
                        load.append(max(s) / max(1e-9, statistics.mean(s)))
                        timing.append(max(t) / max(1e-9, statistics.mean(t)))
                        comp.append(max(float(r["composite_ms"]) for r in fr))
                        blend.append(max(float(r["composite_ms"]) - float(r["composite_wait_ms"]) for r in fr))
                        frame_ms.append(float(fr[0]["frame_ms"]))
                        bytes_.append(sum(float(r["bytes_sent"]) for r in fr))
                    row = dict(dataset=dataset, ranks=n, compositor=compositor, method=method,
                               frame_ms=statistics.median(frame_ms),
                               orbit_ms_per_frame=float(mine[0]["orbit_ms_per_frame"]),
                               composite_ms=statistics.median(comp),
                               composite_share=statistics.median([c / f for c, f in zip(comp, frame_ms)]),
                               composite_without_wait_ms=statistics.median(blend),
                               bytes=statistics.median(bytes_), samples_max_over_mean=statistics.median(load),
                               samples_max_over_mean_worst=max(load), time_max_over_mean=statistics.median(timing),
                               paraview_frame_ms=paraview_ms)
                    summary.append(row)
                    per_rank[(dataset, n, compositor, method)] = [
                        statistics.median(float(r["samples"]) for r in mine if int(r["rank"]) == q) for q in range(n)]
                    print(f"  {dataset} N={n} {compositor:11s} {method:9s} frame {row['frame_ms']:7.1f} ms, "
                          f"throughput {row['orbit_ms_per_frame']:7.1f} ms/frame, "
                          f"composite {row['composite_ms']:5.1f} ms ({100 * row['composite_share']:.1f}%), "
                          f"{row['bytes'] / 1e6:.2f} MB, samples max/mean {row['samples_max_over_mean']:.3f}", flush=True)

    keys = list(summary[0].keys())
    with open(os.path.join(args.out, "parallel.csv"), "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=keys)
        w.writeheader()
        w.writerows(summary)

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    colors = {"naive": "#d62728", "minmax": "#1f77b4", "minsqdev": "#2ca02c"}
    for dataset in args.datasets.split(","):
        fig, (ax0, ax1) = plt.subplots(1, 2, figsize=(12, 4.5))
        xs = [n for n in ranks_list if n > 1]
        for method, color in colors.items():
            ys = [next(r["samples_max_over_mean"] for r in summary if r["dataset"] == dataset and r["ranks"] == n
                       and r["compositor"] == "binary-swap" and r["method"] == method) for n in xs]
            ax0.plot(xs, ys, "o-", color=color, label=method)
        ax0.axhline(1.1, color="gray", linestyle=":", lw=1)
        ax0.set_xscale("log", base=2)
        ax0.set_xlabel("ranks")
        ax0.set_ylabel("max/mean samples per rank (median over orbit)")
        ax0.set_title(f"{dataset}: load imbalance")
        ax0.legend()
        n = max(ranks_list)
        width = 0.27
        for i, (method, color) in enumerate(colors.items()):
            vals = per_rank[(dataset, n, "binary-swap", method)]
            ax1.bar([q + (i - 1) * width for q in range(n)], vals, width, color=color, label=method)
        ax1.set_xlabel("rank")
        ax1.set_ylabel("samples (median over orbit)")
        ax1.set_title(f"{dataset}: per-rank work, {n} ranks")
        ax1.legend()
        fig.tight_layout()
        fig.savefig(os.path.join(args.out, f"parallel_{dataset}.png"), dpi=110)
        plt.close(fig)
    # Throughput per compositor (MinMax slabs): orbit wall time per frame over the ranks.
    fig, axes = plt.subplots(1, len(args.datasets.split(",")), figsize=(6 * len(args.datasets.split(",")), 4.5))
    axes = axes if hasattr(axes, "__len__") else [axes]
    for ax, dataset in zip(axes, args.datasets.split(",")):
        for compositor, style in (("binary-swap", "o-"), ("pipeline", "s-"), ("direct-send", "^")):
            pts = [(r["ranks"], r["orbit_ms_per_frame"]) for r in summary
                   if r["dataset"] == dataset and r["method"] == "minmax" and
                   (r["compositor"] == compositor or (r["ranks"] == 1 and compositor == "binary-swap"))]
            if pts:
                ax.plot(*zip(*sorted(pts)), style, label=compositor if compositor != "binary-swap" else
                        "binary swap (N = 1: serial)")
        ax.set_xscale("log", base=2)
        ax.set_xlabel("ranks (2 cores: N > 2 oversubscribed)")
        ax.set_ylabel("orbit wall time per frame (ms)")
        ax.set_title(f"{dataset}: throughput, MinMax slabs, {args.size}²")
        ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(args.out, "parallel_throughput.png"), dpi=110)
    plt.close(fig)
    print("wrote", os.path.join(args.out, "parallel.csv"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
