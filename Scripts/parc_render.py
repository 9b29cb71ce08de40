#!/usr/bin/env python3
# SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
# SPDX-License-Identifier: BSD-3-Clause
"""The main job: a balanced parallel PARC render of a real volume, with a load report.

    mpirun -np 4 python3 Scripts/parc_render.py [--dataset neghip|hydrogen|cthead|engine]
        [--method minmax|minsqdev|naive] [--cost-model cubes|view|measured|termination|measured-termination]
        [--compositor binary-swap|direct-send|pipeline] [--size 512] [--frames 8] [--repeats 1] [--out parc-output]

Every rank reads only its slab of the volume (a vtkImageReader2 over the raw file, which reads
just the requested slices), renders it with vtkParallelRayCastMapper and the images are
composited onto rank 0. An orbit of --frames views is rendered twice: with the naive split
(equal slab counts) and with the chosen balanced method (each --repeats times, back to back
with no barrier between frames, so that the pipeline compositor can overlap them; the orbit's
wall time over its frames is the throughput), and rank 0 writes
  <out>/parc_render.png           the first frame, balanced
  <out>/parc_render.exr           the same as float premultiplied RGBA + depth (OpenEXR)
  <out>/parc_render_report.txt    per-rank cubes, rays, samples (predicted and actual), times
                                  and bytes; max/mean
  <out>/parc_render_report.csv    the same, one row per method, frame and rank
  <out>/parc_render_slabs.csv     the per-slab costs each balance used (for parc_report.py)
and prints where they are."""
import argparse
import csv
import lzma
import os
import statistics
import sys
import time

from mpi4py import MPI  # noqa: F401  (initialises MPI before vtkMPIController)
from vtkmodules.vtkIOImage import vtkPNGWriter
from vtkmodules.vtkParallelMPI import vtkMPIController
from vtkmodules.vtkRenderingCore import vtkRenderer, vtkRenderWindow, vtkVolume, vtkWindowToImageFilter
import vtkmodules.vtkRenderingOpenGL2  # noqa: F401

import vtkparc

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
HERE = os.path.dirname(os.path.abspath(__file__))
DATA = os.path.join(HERE, "..", "Data")
from parc_datasets import DATASETS, raw_reader, volume_property  # noqa: E402  (next to this script)

METHODS = {"naive": 0, "minmax": 1, "minsqdev": 2}
COST_MODELS = {"cubes": 0, "view": 1, "measured": 2, "termination": 3, "measured-termination": 4}


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--dataset", choices=sorted(DATASETS), default="neghip")
    p.add_argument("--method", choices=["minmax", "minsqdev", "naive"], default="minmax")
    p.add_argument("--cost-model", choices=sorted(COST_MODELS), default="cubes",
                   help="what a slab costs for the balanced method (naive ignores it)")
    p.add_argument("--compositor", choices=["binary-swap", "direct-send", "pipeline"], default="binary-swap")
    p.add_argument("--repeats", type=int, default=1, help="orbits per method (the throughput is their median)")
    p.add_argument("--size", type=int, default=512)
    p.add_argument("--frames", type=int, default=8)
    p.add_argument("--level", type=int, default=5, help="PARC level: 2^L cube slabs to balance (-1: the mapper's choice)")
    p.add_argument("--methods", default="", help="comma list of partitions to run (default: naive and --method)")
    p.add_argument("--out", default="parc-output")
    args = p.parse_args()
    methods = [m for m in args.methods.split(",") if m] or ["naive", args.method]

    controller = vtkMPIController()
    controller.Initialize()
    rank, ranks = controller.GetLocalProcessId(), controller.GetNumberOfProcesses()
    ds = DATASETS[args.dataset]
    name, dims, spacing = ds.file, ds.dims, ds.spacing
    path = os.path.join(DATA, name)
    if path.endswith(".xz"):
        # Decompress once (rank 0) so the reader can read single slices from a raw file.
        os.makedirs(args.out, exist_ok=True)
        raw = os.path.join(args.out, os.path.basename(path)[:-3])
        if rank == 0 and not os.path.exists(raw):
            with lzma.open(path) as src, open(raw + ".part", "wb") as dst:
                dst.write(src.read())
            os.replace(raw + ".part", raw)
        controller.Barrier()
        path = raw

    reader = raw_reader(args.dataset, path)
    prop = volume_property(args.dataset)

    mapper = vtkparc.vtkParallelRayCastMapper()
    mapper.SetController(controller)
    mapper.SetInputConnection(reader.GetOutputPort())
    mapper.SetCompositeMethod({"binary-swap": 0, "direct-send": 1, "pipeline": 2}[args.compositor])
    mapper.SetPARCLevel(args.level)
    volume = vtkVolume()
    volume.SetMapper(mapper)
    volume.SetProperty(prop)
    ren = vtkRenderer()
    ren.AddVolume(volume)
    ren.SetBackground(0.1, 0.1, 0.15)
    rw = vtkRenderWindow()
    rw.SetSize(args.size, args.size)
    rw.SetOffScreenRendering(1)
    rw.SetMultiSamples(0)
    rw.AddRenderer(ren)
    centre = [0.5 * (d - 1) * s for d, s in zip(dims, spacing)]
    radius = 1.2 * max((d - 1) * s for d, s in zip(dims, spacing))

    def camera(k):
        cam = ren.GetActiveCamera()
        cam.SetFocalPoint(*centre)
        cam.SetViewUp(0, 0, -1 if args.dataset == "cthead" else 1)
        cam.SetPosition(centre[0], centre[1] - 2.5 * radius, centre[2])
        cam.Azimuth(360.0 * k / args.frames + 20)
        cam.Elevation(20)
        cam.OrthogonalizeViewUp()
        cam.SetViewAngle(30)
        ren.ResetCameraClippingRange()

    rows = []
    slab_costs = {}  # method -> the per-slab costs the renderer balanced with
    summary = {}
    throughput = {}
    for method in methods:
        mapper.SetPartitionMethod(METHODS[method])
        mapper.SetCostModel(COST_MODELS[args.cost_model] if method != "naive" else 0)
        camera(0)
        rw.Render()  # warm-up: reads the piece, balances, classifies
        costs = mapper.GetSlabCosts()
        slab_costs[method] = [costs.GetValue(s) for s in range(costs.GetNumberOfValues())]
        frame_ms, orbit_ms = [], []
        for repeat in range(args.repeats):
            controller.Barrier()
            start = time.perf_counter()
            for k in range(args.frames):
                camera(k)
                t = time.perf_counter()
                rw.Render()
                # Rank 0's frame: it waits for the composited image, whatever the schedule.
                frame_ms.append(1e3 * (time.perf_counter() - t))
                if rank == 0 and repeat == 0:
                    if ranks > 1:
                        stats = mapper.GetRankStatistics()
                        cols = ["FirstSlab", "EndSlab", "Cubes", "Rays", "Samples", "RenderMs", "CompositeMs",
                                "BytesSent", "CompositeWaitMs"]
                        for r in range(ranks):
                            rows.append([method, k, r] + [stats.GetValueByName(r, c).ToDouble() for c in cols] +
                                        [frame_ms[-1]] + [stats.GetValueByName(r, c).ToDouble()
                                                          for c in ("PredictedCost", "Rebalanced")])
                    else:
                        rows.append([method, k, 0, 0, 2 ** max(args.level, 0), mapper.GetNumberOfNonEmptyCubes(),
                                     mapper.GetNumberOfRays(), mapper.GetNumberOfSamples(),
                                     mapper.GetScanConversionTime() + mapper.GetCastingTime(), 0.0, 0, 0.0,
                                     frame_ms[-1], 0.0, 0.0])
                if k == 0 and repeat == 0 and method == methods[-1] and rank == 0:
                    grab = vtkWindowToImageFilter()
                    grab.SetInput(rw)
                    # A re-render here would be rank 0's alone, and the others would never join it.
                    grab.ShouldRerenderOff()
                    grab.Update()
                    writer = vtkPNGWriter()
                    os.makedirs(args.out, exist_ok=True)
                    writer.SetFileName(os.path.join(args.out, "parc_render.png"))
                    writer.SetInputConnection(grab.GetOutputPort())
                    writer.Write()
                    exr = vtkparc.vtkPARCEXRWriter()  # float premultiplied RGBA + depth (Z)
                    exr.SetInputData(mapper.GetLastImage())
                    exr.SetFileName(os.path.join(args.out, "parc_render.exr"))
                    exr.Write()
            controller.Barrier()
            orbit_ms.append(1e3 * (time.perf_counter() - start) / args.frames)
        throughput[method] = statistics.median(orbit_ms)
        summary[method] = frame_ms

    if rank == 0:
        lines = [f"vtkPARC parallel render: {args.dataset} {dims[0]}x{dims[1]}x{dims[2]}, {ranks} ranks, "
                 f"{args.compositor}, {args.size}x{args.size}, orbit of {args.frames} frames, cost model "
                 f"{args.cost_model}", ""]
        for method in methods:
            mine = [r for r in rows if r[0] == method]
            first = [r for r in mine if r[1] == 0]
            lines.append(f"{method}: median frame {statistics.median(summary[method]):.1f} ms on rank 0; orbit "
                         f"throughput {throughput[method]:.1f} ms per frame (median of {args.repeats})")
            # The cost the balance predicted for each rank (cubes, or estimated samples with the
            # view and measured cost models) next to the samples it took.
            unit = "cubes" if method == "naive" or args.cost_model == "cubes" else "samples"
            lines.append(f"  {'rank':>4} {'slabs':>9} {'cubes':>7} {'rays':>8} {'samples':>10} "
                         f"{'predicted':>10} {'render ms':>9} {'compos. ms':>10} {'(waiting)':>9} {'bytes':>9}"
                         f"   (frame 0; predicted in {unit})")
            for r in first:
                lines.append(f"  {r[2]:>4} {f'[{int(r[3])},{int(r[4])})':>9} {int(r[5]):>7} {int(r[6]):>8} "
                             f"{int(r[7]):>10} {int(r[13]):>10} {r[8]:>9.1f} {r[9]:>10.1f} {r[11]:>9.1f} "
                             f"{int(r[10]):>9}")
            per_frame_samples, per_frame_time, composite_share, blend_share = [], [], [], []
            for k in range(args.frames):
                fr = [r for r in mine if r[1] == k]
                samples = [r[7] for r in fr]
                times = [r[8] for r in fr]
                per_frame_samples.append(max(samples) / max(1e-9, statistics.mean(samples)))
                per_frame_time.append(max(times) / max(1e-9, statistics.mean(times)))
                composite_share.append(max(r[9] for r in fr) / max(1e-9, fr[0][12]))
                blend_share.append(max(r[9] - r[11] for r in fr) / max(1e-9, fr[0][12]))
            moved = sum(1 for k in range(args.frames) if any(r[14] for r in mine if r[1] == k))
            shares = []  # per frame: prediction off by this share of the frame's work
            for k in range(args.frames):
                fr = [r for r in mine if r[1] == k]
                tp, ts = sum(r[13] for r in fr), sum(r[7] for r in fr)
                if tp > 0 and ts > 0:
                    shares.append(sum(abs(r[13] * ts / tp - r[7]) for r in fr) / ts)
            if shares:
                lines.append(f"  prediction against the samples taken: off by {100 * statistics.median(shares):.1f}% "
                             f"of the frame's work (median over the orbit); re-balanced in {moved} frames")
            lines.append(f"  load balance over the orbit: max/mean samples per rank median "
                         f"{statistics.median(per_frame_samples):.3f} (worst {max(per_frame_samples):.3f}), "
                         f"max/mean render time median {statistics.median(per_frame_time):.3f}; "
                         f"compositing {100 * statistics.median(composite_share):.1f}% of the frame "
                         f"({100 * statistics.median(blend_share):.1f}% without waiting for messages)")
            lines.append("")
        report = "\n".join(lines)
        print(report)
        with open(os.path.join(args.out, "parc_render_report.txt"), "w") as fh:
            fh.write(report + "\n")
        with open(os.path.join(args.out, "parc_render_report.csv"), "w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(["method", "frame", "rank", "first_slab", "end_slab", "cubes", "rays", "samples", "render_ms",
                        "composite_ms", "bytes_sent", "composite_wait_ms", "frame_ms", "predicted_cost",
                        "rebalanced", "orbit_ms_per_frame"])
            w.writerows([r + [throughput[r[0]]] for r in rows])
        with open(os.path.join(args.out, "parc_render_slabs.csv"), "w", newline="") as fh:
            # What the renderer balanced: the per-slab costs and each rank's slabs, per method
            # (Scripts/parc_report.py turns them into the balance report).
            w = csv.writer(fh)
            w.writerow(["dataset", "ranks", "method", "slab", "cost"])
            w.writerows([[args.dataset, ranks, m, s, c] for m in methods for s, c in enumerate(slab_costs[m])])
        for f in ("parc_render.png", "parc_render.exr", "parc_render_report.txt", "parc_render_report.csv",
                  "parc_render_slabs.csv"):
            print("wrote", os.path.abspath(os.path.join(args.out, f)))
    controller.Finalize(1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
