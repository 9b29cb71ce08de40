# SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
# SPDX-License-Identifier: BSD-3-Clause
"""Load balance of the cost models over an orbit (issue 10).

    python3 Benchmarks/bench_balance.py [--build build] [--out Benchmarks/results]
        [--datasets neghip,neghip:6,cthead,engine] [--ranks 4,8] [--frames 16] [--size 256]
        [--baseline BUILD] [--slab-axis 2] [--seed S]

For each dataset and number of ranks N (one mpirun, one thread per rank, binary swap, early
termination on): an orbit of --frames views rendered with each cost model, naive (equal slab
counts), CUBES (MinMax of the non-empty cubes, the seed's), VIEW and MEASURED (MinMax of the
view's estimated or measured samples, re-balanced across frames with the mapper's hysteresis),
and both re-balanced for any predicted gain ("-every-frame": what they give when moving is
allowed whatever it costs, and what moving costs). Per frame: per-rank samples max/mean (deterministic), per-rank casting time max/mean (noisy on a
shared machine), the predicted against the actual samples, whether the frame re-balanced, the
slices and bytes it read and the milliseconds that took, and the frame's time on rank 0.
A dataset is name[:level] (the PARC level, so its number of slabs; without it the mapper's
choice). --seed S renders every dataset with seeded random transfer function S
(parc_datasets.random_transfer_function over the data's scalar range) instead of its curated
one. With --baseline, each dataset and N is run with that build too, right after (rows
tagged "baseline"; the others "current"), so that times are compared within the same minutes
of a shared machine. Writes balance.csv (one row per frame, model, N, dataset, build),
balance_summary.csv (median and worst over the orbit; a move's milliseconds: the stage on
frames that moved, less its median on frames that did not) and balance_<dataset>.png (samples
max/mean per frame, per model and N, current build)."""
import csv
import lzma
import math
import os
import statistics
import subprocess
import sys
import time

import bench_common

MODELS = [("naive", 0, 0, None), ("cubes", 1, 0, None), ("view", 1, 1, None), ("measured", 1, 2, None),
          ("view-horizon16", 1, 1, (0.05, 16.0)), ("measured-horizon16", 1, 2, (0.05, 16.0)),
          ("view-every-frame", 1, 1, (0.0, 1e6)), ("measured-every-frame", 1, 2, (0.0, 1e6)),
          ("termination", 1, 3, None), ("termination-horizon16", 1, 3, (0.05, 16.0)),
          ("termination-every-frame", 1, 3, (0.0, 1e6)), ("measured-termination", 1, 4, None),
          ("measured-termination-horizon16", 1, 4, (0.05, 16.0)), ("measured-termination-every-frame", 1, 4, (0.0, 1e6))]
"""(name, PartitionMethod, CostModel, (RebalanceThreshold, RebalanceHorizon) or None for the
mapper's defaults). The "horizon16" variants weigh a move against 16 frames of gain (the
default: 4); the "every-frame" variants move the slabs for any predicted gain: what the cost
model could give if moving slabs were free, and what moving them costs now. "termination" is
the TERMINATION cost model (VIEW with early ray termination), "measured-termination"
MEASURED_TERMINATION (TERMINATION with MEASURED's per-rank correction). Builds without them skip
them."""

PLOTTED = ("naive", "cubes", "view", "measured", "measured-every-frame", "termination", "termination-every-frame",
           "measured-termination", "measured-termination-every-frame")
"""The models drawn in the plots (the others are in the CSV files)."""

FIELDS = ["build", "dataset", "level", "slabs", "ranks", "model", "frame", "samples_max_over_mean",
          "time_max_over_mean", "predicted_max_over_mean", "prediction_error", "busiest_error", "rebalanced", "slices_read",
          "bytes_read", "whole_piece_bytes", "rebalance_ms", "rebalance_own_ms", "frame_ms", "samples_max",
          "samples_total"]


def worker(args):
    from mpi4py import MPI  # initialises MPI before vtkMPIController
    from vtkmodules.vtkParallelMPI import vtkMPIController
    from vtkmodules.vtkRenderingCore import vtkRenderer, vtkRenderWindow, vtkVolume
    import vtkmodules.vtkRenderingOpenGL2  # noqa: F401
    import vtkparc
    from parc_datasets import DATASETS, raw_reader, scene_property

    controller = vtkMPIController()
    controller.Initialize()
    rank, ranks = controller.GetLocalProcessId(), controller.GetNumberOfProcesses()
    ds = DATASETS[args.dataset]
    path = os.path.join(bench_common.DATA, ds.file)
    if path.endswith(".xz"):
        # Decompress once (rank 0) so the reader can read single slices from a raw file.
        raw = os.path.join(args.scratch, os.path.basename(path)[:-3])
        if rank == 0 and not os.path.exists(raw):
            os.makedirs(args.scratch, exist_ok=True)
            with lzma.open(path) as src, open(raw + ".part", "wb") as dst:
                dst.write(src.read())
            os.replace(raw + ".part", raw)
        controller.Barrier()
        path = raw
    scalar_range = None  # a random transfer function's (rank 0 reads the file once)
    if args.seed >= 0:
        if rank == 0:
            import numpy as np
            dtype = np.dtype(">u2" if ds.big_endian else "<u2") if ds.scalar_type == "ushort" else np.uint8
            values = np.fromfile(path, dtype=dtype)
            scalar_range = (float(values.min()), float(values.max()))
        scalar_range = MPI.COMM_WORLD.bcast(scalar_range, root=0)
    rows = []
    centre = [0.5 * (d - 1) * s for d, s in zip(ds.dims, ds.spacing)]
    radius = 1.2 * max((d - 1) * s for d, s in zip(ds.dims, ds.spacing))
    for name, method, model, hysteresis in MODELS:
        if args.models and name not in args.models.split(","):
            continue
        if model >= 3 and not hasattr(vtkparc.vtkParallelRayCastMapper, "SetCostModelToTermination"):
            continue  # a build before the TERMINATION cost model
        # A fresh mapper per model: each orbit starts from the same state (the naive split).
        reader = raw_reader(args.dataset, path)
        mapper = vtkparc.vtkParallelRayCastMapper()
        mapper.SetController(controller)
        mapper.SetInputConnection(reader.GetOutputPort())
        mapper.SetCompositeMethodToBinarySwap()
        mapper.SetPARCLevel(args.level)
        mapper.SetSlabAxis(args.slab_axis)
        mapper.SetPartitionMethod(method)
        mapper.SetCostModel(model)
        if model >= 3 and args.termination_size > 0:
            mapper.SetTerminationImageSize(args.termination_size)
        if hysteresis:
            mapper.SetRebalanceThreshold(hysteresis[0])
            mapper.SetRebalanceHorizon(hysteresis[1])
        volume = vtkVolume()
        volume.SetMapper(mapper)
        volume.SetProperty(scene_property(args.dataset, args.seed, scalar_range))
        ren = vtkRenderer()
        ren.AddVolume(volume)
        rw = vtkRenderWindow()
        rw.SetSize(args.size, args.size)
        rw.SetOffScreenRendering(1)
        rw.AddRenderer(ren)
        cam = ren.GetActiveCamera()
        last_cuts = None
        for k in range(args.frames):
            cam.SetFocalPoint(*centre)
            cam.SetViewUp(0, 0, 1)
            cam.SetPosition(centre[0], centre[1] - 2.5 * radius, centre[2])
            cam.Azimuth(360.0 * k / args.frames + 10)
            cam.Elevation(35 * math.sin(2 * math.pi * k / args.frames))
            cam.OrthogonalizeViewUp()
            cam.SetViewAngle(30)
            ren.ResetCameraClippingRange()
            t = time.perf_counter()
            rw.Render()
            frame_ms = 1e3 * (time.perf_counter() - t)
            # Each rank's own work in the view-cost stage: its time less what it spent in the
            # stage's collectives (waiting for the others; on an oversubscribed machine that is
            # mostly the scheduler). Builds before RebalanceWaitTime report the whole stage.
            wait = mapper.GetRebalanceWaitTime() if hasattr(mapper, "GetRebalanceWaitTime") else 0.0
            own = MPI.COMM_WORLD.gather(mapper.GetRebalanceTime() - wait, root=0)
            if rank == 0:
                st = mapper.GetRankStatistics()

                def col(c):
                    return [st.GetValueByName(r, c).ToDouble() for r in range(ranks)]
                samples, render, predicted = col("Samples"), col("RenderMs"), col("PredictedCost")
                # What reading every moved piece whole takes (what a move did before it kept the
                # slices it held): its slabs' samples and a ghost layer on each side.
                cuts = list(zip(col("FirstSlab"), col("EndSlab")))
                whole_bytes = 0
                if last_cuts is not None and int(max(col("Rebalanced"))):
                    a = args.slab_axis
                    slab_width = math.ceil((ds.dims[a] - 1) / max(1, mapper.GetSlabCosts().GetNumberOfTuples()))
                    slice_voxels = ds.dims[0] * ds.dims[1] * ds.dims[2] // ds.dims[a]
                    for now, before in zip(cuts, last_cuts):
                        if now != before and now[1] > now[0]:
                            slices = min(ds.dims[a], int(now[1] - now[0]) * slab_width + 3)
                            whole_bytes += slices * slice_voxels * (2 if ds.scalar_type == "ushort" else 1)
                last_cuts = cuts
                mean = statistics.mean(samples)
                pmean = statistics.mean(predicted)
                total_p = sum(predicted)
                # How far the prediction is from the work done, as a share of the frame's work.
                err = sum(abs(p * (sum(samples) / total_p) - s) for p, s in zip(predicted, samples)) / sum(samples) \
                    if total_p > 0 and sum(samples) > 0 else float("nan")
                # The busiest rank's predicted share of the frame's work over its real share, less 1
                # (what the balance of the frame's slowest rank rests on).
                busiest = max(range(ranks), key=lambda r: samples[r])
                busiest_err = (predicted[busiest] / total_p) / (samples[busiest] / sum(samples)) - 1 \
                    if total_p > 0 and samples[busiest] > 0 else float("nan")
                rows.append({
                    "build": args.label, "dataset": args.dataset, "level": args.level,
                    "slabs": mapper.GetSlabCosts().GetNumberOfTuples(), "ranks": ranks, "model": name, "frame": k,
                    "samples_max_over_mean": max(samples) / mean if mean > 0 else 1.0,
                    "time_max_over_mean": max(render) / statistics.mean(render) if statistics.mean(render) > 0 else 1,
                    "predicted_max_over_mean": max(predicted) / pmean if pmean > 0 else 1.0,
                    "prediction_error": err, "busiest_error": busiest_err,
                    "rebalanced": int(max(col("Rebalanced"))), "slices_read": int(sum(col("SlicesRead"))),
                    "bytes_read": int(sum(col("BytesRead"))), "whole_piece_bytes": whole_bytes,
                    "rebalance_ms": max(col("RebalanceMs")), "rebalance_own_ms": max(own),
                    "frame_ms": frame_ms, "samples_max": max(samples), "samples_total": sum(samples)})
    if rank == 0:
        with open(args.rows, "w", newline="") as fh:
            w = csv.DictWriter(fh, fieldnames=FIELDS)
            w.writeheader()
            w.writerows(rows)
    controller.Finalize(1)


def config_name(dataset, level):
    """A dataset at a level as it is named on the command line and in the plots' file names."""
    return dataset if level < 0 else f"{dataset}:{level}"


def plot(rows, configs, out):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    for dataset, level in configs:
        mine = [r for r in rows if r["dataset"] == dataset and int(r["level"]) == level and r["build"] == "current"]
        if not mine:
            continue
        ranks = sorted({int(r["ranks"]) for r in mine})
        fig, axes = plt.subplots(1, len(ranks), figsize=(5.5 * len(ranks), 3.8), squeeze=False)
        for ax, n in zip(axes[0], ranks):
            marked = False
            for name, _, _, _ in MODELS:
                if name not in PLOTTED:
                    continue
                fr = [r for r in mine if int(r["ranks"]) == n and r["model"] == name]
                if not fr:
                    continue
                ax.plot([int(r["frame"]) for r in fr], [float(r["samples_max_over_mean"]) for r in fr],
                        marker="o", ms=3, label=name, ls="--" if "every-frame" in name else "-",
                        color=f"C{PLOTTED.index(name)}")
                moved = [r for r in fr if int(r["rebalanced"])]
                if moved:
                    ax.plot([int(r["frame"]) for r in moved], [float(r["samples_max_over_mean"]) for r in moved],
                            "k^", ms=4, label=None if marked else "re-balanced")
                    marked = True
            ax.axhline(1.10, color="r", ls=":", lw=1)
            slabs = next(r["slabs"] for r in mine if int(r["ranks"]) == n)  # the automatic level's depend on N
            ax.set_title(f"{dataset}{'' if level < 0 else f' level {level}'} ({slabs} slabs), N = {n}")
            ax.set_xlabel("orbit frame")
            ax.set_ylabel("per-rank samples max/mean")
            ax.legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(os.path.join(out, f"balance_{config_name(dataset, level).replace(':', '_')}.png"), dpi=100)
        plt.close(fig)


def summarize(rows, configs):
    """Median and worst over the orbit per build, dataset, level, N and model."""
    summary = []
    keys = sorted({(r["build"], r["dataset"], int(r["level"]), int(r["ranks"])) for r in rows},
                  key=lambda k: (configs.index((k[1], k[2])) if (k[1], k[2]) in configs else 99, k[3], k[0] != "baseline"))
    for build, dataset, level, n in keys:
        same = [r for r in rows if r["build"] == build and r["dataset"] == dataset and int(r["level"]) == level
                and int(r["ranks"]) == n]
        # The view-cost stage on frames that did not move: the estimate and the decision.
        still = [float(r["rebalance_ms"]) for r in same if r["model"] not in ("naive", "cubes")
                 and not int(r["rebalanced"])]
        still_ms = statistics.median(still) if still else 0.0
        for name, _, _, _ in MODELS:
            fr = [r for r in same if r["model"] == name]
            if not fr:
                continue
            s = [float(r["samples_max_over_mean"]) for r in fr]
            tm = [float(r["time_max_over_mean"]) for r in fr]
            err = [float(r["prediction_error"]) for r in fr if r["prediction_error"] not in ("nan", "")]
            busy = [float(r["busiest_error"]) for r in fr if r.get("busiest_error") not in (None, "nan", "")]
            frame = [float(r["frame_ms"]) for r in fr]
            moved = [r for r in fr if int(r["rebalanced"])]
            summary.append({
                "build": build, "dataset": dataset, "level": level, "slabs": fr[0]["slabs"], "ranks": n, "model": name,
                "samples_max_over_mean_median": round(statistics.median(s), 4),
                "samples_max_over_mean_worst": round(max(s), 4),
                "time_max_over_mean_median": round(statistics.median(tm), 4),
                "prediction_error_median": round(statistics.median(err), 4) if err else "",
                "busiest_error_median": round(statistics.median(abs(x) for x in busy), 4) if busy else "",
                "busiest_error_worst": round(max(abs(x) for x in busy), 4) if busy else "",
                "rebalanced_frames": len(moved),
                "slices_read": sum(int(r["slices_read"]) for r in fr),
                "bytes_read": sum(int(r["bytes_read"]) for r in fr),
                "mb_per_move": round(sum(int(r["bytes_read"]) for r in moved) / len(moved) / 2**20, 3) if moved else "",
                "whole_piece_mb_per_move": round(sum(int(r["whole_piece_bytes"]) for r in moved) / len(moved) / 2**20, 3)
                if moved else "",
                "move_ms_median": round(statistics.median(float(r["rebalance_ms"]) for r in moved) - still_ms, 1)
                if moved else "",
                "stage_ms_still_median": round(still_ms, 1) if name not in ("naive", "cubes") else "",
                "rebalance_ms_total": round(sum(float(r["rebalance_ms"]) for r in fr), 1),
                "orbit_ms": round(sum(frame), 1),
                "orbit_ms_after_first": round(sum(frame[1:]), 1),
                "rebalance_share_of_orbit": round(sum(float(r["rebalance_ms"]) for r in fr) / sum(frame), 4),
                "rebalance_own_share_of_orbit": round(sum(float(r["rebalance_own_ms"]) for r in fr) / sum(frame), 4),
                "samples_max_sum": int(sum(float(r["samples_max"]) for r in fr))})
    return summary


def main():
    p = bench_common.parser(__doc__)
    p.add_argument("--datasets", default="neghip,neghip:6,cthead,engine")
    p.add_argument("--ranks", default="4,8")
    p.add_argument("--frames", type=int, default=16)
    p.add_argument("--termination-size", type=int, default=0,
                   help="TERMINATION's coarse image size (default: the mapper's)")
    p.add_argument("--models", default="", help="the models to run (comma-separated names); default: all")
    p.add_argument("--size", type=int, default=256)
    p.add_argument("--baseline", default="", help="another build tree, run right after each dataset and N")
    p.add_argument("--baseline-datasets", default="",
                   help="the datasets (name[:level]) the baseline runs for; default: all of --datasets")
    p.add_argument("--slab-axis", type=int, default=2, choices=(0, 1, 2), help="the mappers' SlabAxis (default 2, z)")
    p.add_argument("--seed", type=int, default=-1,
                   help="a seeded random transfer function for every dataset (default: the curated ones)")
    p.add_argument("--level", type=int, default=-1, help=argparse_hidden())
    p.add_argument("--worker", action="store_true", help=argparse_hidden())
    p.add_argument("--dataset", default="neghip", help=argparse_hidden())
    p.add_argument("--label", default="current", help=argparse_hidden())
    p.add_argument("--rows", default="", help=argparse_hidden())
    p.add_argument("--scratch", default="", help=argparse_hidden())
    args = p.parse_args()
    if args.worker:
        bench_common.setup_sys_path(args.build)
        return worker(args)
    os.makedirs(args.out, exist_ok=True)
    scratch = os.path.join(args.build, "bench-balance")
    os.makedirs(scratch, exist_ok=True)
    rows = []
    configs = []
    for item in (x for x in args.datasets.split(",") if x):
        name, _, level = item.partition(":")
        configs.append((name, int(level) if level else -1))
    builds = [("current", args.build)] + ([("baseline", args.baseline)] if args.baseline else [])
    with_baseline = [x for x in args.baseline_datasets.split(",") if x] or None
    for dataset, level in configs:
        for n in [int(x) for x in args.ranks.split(",") if x]:
            for label, build in builds:
                if label == "baseline" and with_baseline and config_name(dataset, level) not in with_baseline:
                    continue
                env = bench_common.environment(build, threads=1)
                part = os.path.join(scratch, f"{dataset}-{level}-{n}-{label}.csv")
                cmd = bench_common.XVFB + bench_common.mpirun(n) + [
                    sys.executable, os.path.abspath(__file__), "--worker", "--build", build, "--dataset", dataset,
                    "--rows", part, "--scratch", scratch, "--frames", str(args.frames), "--size", str(args.size),
                    "--level", str(level), "--label", label, "--slab-axis", str(args.slab_axis),
                    "--seed", str(args.seed)] + (["--models", args.models] if args.models else []) + [
                    "--termination-size", str(args.termination_size)]
                t = time.perf_counter()
                subprocess.run(cmd, env=env, check=True)
                print(f"{config_name(dataset, level)} N={n} {label}: {time.perf_counter() - t:.0f} s", flush=True)
                with open(part) as fh:
                    rows += list(csv.DictReader(fh))
    with open(os.path.join(args.out, "balance.csv"), "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=FIELDS)
        w.writeheader()
        w.writerows(rows)
    summary = summarize(rows, configs)
    with open(os.path.join(args.out, "balance_summary.csv"), "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(summary[0]))
        w.writeheader()
        w.writerows(summary)
    for r in summary:
        print(r)
    plot(rows, configs, args.out)
    return 0


def argparse_hidden():
    import argparse
    return argparse.SUPPRESS


if __name__ == "__main__":
    sys.exit(main())
