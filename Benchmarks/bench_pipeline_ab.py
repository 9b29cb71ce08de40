#!/usr/bin/env python3
# SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
# SPDX-License-Identifier: BSD-3-Clause
"""Pipeline vs binary swap throughput, A/B in one session.

    python3 Benchmarks/bench_pipeline_ab.py [--build build] [--out Benchmarks/results]
        [--datasets neghip,cthead] [--ranks 2,4] [--threads 1] [--rounds 5] [--frames 8]

For every dataset and rank count, runs the main job's orbit (MinMax slabs, 512², frames back to
back) with binary swap and with the pipeline, alternating the two --rounds times so that both
see the same machine load, with VTK_SMP_MAX_THREADS=--threads per rank (1: N = 2 ranks fill the
2 cores without oversubscription). Writes pipeline_ab.csv (every run) and
pipeline_ab_summary.csv (medians and the pipeline / binary swap ratio of orbit wall time per
frame; < 1: the pipeline is faster).
"""
import csv
import os
import statistics
import subprocess
import sys

import bench_common
from bench_common import ROOT


def main():
    p = bench_common.parser(__doc__)
    p.add_argument("--datasets", default="neghip,cthead")
    p.add_argument("--ranks", default="2,4")
    p.add_argument("--threads", type=int, default=1)
    p.add_argument("--rounds", type=int, default=5)
    p.add_argument("--frames", type=int, default=8)
    p.add_argument("--size", type=int, default=512)
    args = p.parse_args()
    env = bench_common.environment(args.build, threads=args.threads)
    mpi = bench_common.mpirun()
    xvfb = bench_common.XVFB
    runs = []
    for dataset in args.datasets.split(","):
        for n in [int(x) for x in args.ranks.split(",")]:
            for k in range(args.rounds):
                for compositor in ("binary-swap", "pipeline") if k % 2 == 0 else ("pipeline", "binary-swap"):
                    work = os.path.join(args.out, "work", f"ab-{dataset}-{n}-{compositor}")
                    cmd = xvfb + mpi + ["-np", str(n), sys.executable, os.path.join(ROOT, "Scripts", "parc_render.py"),
                                        "--dataset", dataset, "--methods", "minmax", "--compositor", compositor,
                                        "--size", str(args.size), "--frames", str(args.frames), "--out", work]
                    subprocess.run(cmd, env=env, check=True, stdout=subprocess.DEVNULL)
                    rows = list(csv.DictReader(open(os.path.join(work, "parc_render_report.csv"))))
                    orbit = float(rows[0]["orbit_ms_per_frame"])
                    frames = sorted({int(r["frame"]) for r in rows})
                    blend = statistics.median(max(float(r["composite_ms"]) - float(r["composite_wait_ms"])
                                                  for r in rows if int(r["frame"]) == f) for f in frames)
                    runs.append(dict(dataset=dataset, ranks=n, threads=args.threads, round=k, compositor=compositor,
                                     orbit_ms_per_frame=orbit, composite_without_wait_ms=blend,
                                     bytes=statistics.median(sum(float(r["bytes_sent"]) for r in rows
                                                                 if int(r["frame"]) == f) for f in frames)))
                    print(f"{dataset} N={n} round {k} {compositor:11s} {orbit:7.1f} ms/frame", flush=True)
    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, "pipeline_ab.csv"), "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(runs[0].keys()))
        w.writeheader()
        w.writerows(runs)
    summary = []
    for dataset in args.datasets.split(","):
        for n in [int(x) for x in args.ranks.split(",")]:
            med = {c: statistics.median(r["orbit_ms_per_frame"] for r in runs if r["dataset"] == dataset and
                                        r["ranks"] == n and r["compositor"] == c)
                   for c in ("binary-swap", "pipeline")}
            # Ratio per round (the two runs of a round saw the same load), then the median.
            ratios = []
            for k in range(args.rounds):
                pair = {r["compositor"]: r["orbit_ms_per_frame"] for r in runs if r["dataset"] == dataset and
                        r["ranks"] == n and r["round"] == k}
                ratios.append(pair["pipeline"] / pair["binary-swap"])
            summary.append(dict(dataset=dataset, ranks=n, threads=args.threads, rounds=args.rounds,
                                binary_swap_ms_per_frame=med["binary-swap"], pipeline_ms_per_frame=med["pipeline"],
                                pipeline_over_binary_swap=statistics.median(ratios),
                                ratio_min=min(ratios), ratio_max=max(ratios)))
            print(f"{dataset} N={n}: binary swap {med['binary-swap']:.1f}, pipeline {med['pipeline']:.1f} ms/frame, "
                  f"ratio {summary[-1]['pipeline_over_binary_swap']:.3f} [{min(ratios):.3f}, {max(ratios):.3f}]")
    with open(os.path.join(args.out, "pipeline_ab_summary.csv"), "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(summary[0].keys()))
        w.writeheader()
        w.writerows(summary)
    return 0


if __name__ == "__main__":
    sys.exit(main())
