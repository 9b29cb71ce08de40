#!/usr/bin/env python3
# SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
# SPDX-License-Identifier: BSD-3-Clause
"""Time against error: vtkParallelRayCastMapper vs VTK's own mappers, one rank.

    xvfb-run -a -s "-noreset -screen 0 1280x1024x24" \\
      python3 Benchmarks/bench_render.py [--build build] [--out Benchmarks/results] [--size 512]
                                         [--views 4] [--datasets neghip,cthead,hydrogen,engine]

For every dataset (same transfer functions for every mapper) and an orbit of views at
--size^2, renders with
  - vtkParallelRayCastMapper (2 threads), sweeping the sample distance and the PARC level;
  - vtkFixedPointVolumeRayCastMapper (2 threads), sweeping the sample distance;
  - vtkGPUVolumeRayCastMapper on llvmpipe, sweeping the sample distance;
and compares each final window image with the reference integrator's (double precision, step
1/16 voxel, exact transfer functions, no skipping or termination; cached under --out/cache).
Writes render.csv (one row per mapper, setting and view), render_summary.csv (medians over the
orbit) and a time-vs-error Pareto plot per dataset. Times are medians of 3 renders per view,
after a warm-up render.
"""
import csv
import math
import os
import statistics
import sys
import time

import numpy as np

import bench_common
from bench_common import ROOT


def parse():
    p = bench_common.parser(__doc__)
    p.add_argument("--size", type=int, default=512)
    p.add_argument("--views", type=int, default=4)
    p.add_argument("--datasets", default="neghip,cthead,hydrogen,engine")
    p.add_argument("--no-gpu", action="store_true", help="skip vtkGPUVolumeRayCastMapper")
    p.add_argument("--first", default="",
                   help="per dataset, render only the first K views of the orbit, e.g. cthead:2,engine:1")
    return p.parse_args()


args = parse()
bench_common.setup_sys_path(args.build)  # the build's vtkparc, and Scripts/ (parc_datasets)

from vtkmodules.util.numpy_support import vtk_to_numpy  # noqa: E402
from vtkmodules.vtkRenderingCore import vtkRenderer, vtkRenderWindow, vtkVolume, vtkWindowToImageFilter  # noqa: E402
from vtkmodules.vtkRenderingVolume import vtkFixedPointVolumeRayCastMapper, vtkGPUVolumeRayCastMapper  # noqa: E402
import vtkmodules.vtkRenderingOpenGL2  # noqa: E402,F401
import vtkmodules.vtkRenderingVolumeOpenGL2  # noqa: E402,F401

import vtkparc  # noqa: E402
from parc_datasets import load_image, volume_property  # noqa: E402


def load(name):
    return load_image(name, os.path.join(ROOT, "Data"))


def make_property(name):
    """One transfer function per dataset, used by every mapper."""
    return volume_property(name)


class Bench:
    def __init__(self, data, prop, size):
        self.ren = vtkRenderer()
        self.ren.SetBackground(0, 0, 0)
        self.rw = vtkRenderWindow()
        self.rw.SetSize(size, size)
        self.rw.SetMultiSamples(0)
        self.rw.AddRenderer(self.ren)
        self.volume = vtkVolume()
        self.volume.SetProperty(prop)
        self.ren.AddVolume(self.volume)
        self.data = data
        self.grab = vtkWindowToImageFilter()
        self.grab.SetInput(self.rw)
        self.grab.ReadFrontBufferOff()

    def view(self, k, views):
        cam = self.ren.GetActiveCamera()
        cam.SetPosition(0, -1, 0)
        cam.SetFocalPoint(0, 0, 0)
        cam.SetViewUp(0, 0, 1)
        self.ren.ResetCamera(self.data.GetBounds())
        cam.Azimuth(360.0 * k / views + 15)
        cam.Elevation(20)
        cam.OrthogonalizeViewUp()
        cam.Zoom(1.3)
        self.ren.ResetCameraClippingRange()

    def render(self, mapper, repeats):
        self.volume.SetMapper(mapper)
        self.rw.Render()  # warm-up: uploads, caches, classification
        times = []
        for _ in range(repeats):
            t = time.perf_counter()
            self.rw.Render()
            times.append(time.perf_counter() - t)
        self.grab.Modified()
        self.grab.Update()
        img = vtk_to_numpy(self.grab.GetOutput().GetPointData().GetScalars())
        return statistics.median(times) if times else float("nan"), img[:, :3].astype(np.float64)


def errors(img, ref):
    d = img - ref
    rmse = math.sqrt(float(np.mean(d * d)))
    psnr = 99.0 if rmse == 0 else 20 * math.log10(255.0 / rmse)
    return rmse, psnr, float(np.abs(d).max())


def main():
    os.makedirs(args.out, exist_ok=True)
    cache = os.path.join(args.out, "cache")
    os.makedirs(cache, exist_ok=True)
    rows = []
    for name in args.datasets.split(","):
        data = load(name)
        prop = make_property(name)
        bench = Bench(data, prop, args.size)
        spacing = min(data.GetSpacing())
        configs = []
        for step in (0.25, 0.5, 1.0, 1.5):
            configs.append(("parc", f"step {step}", step, -1))
        for level_shift in (-1, 1):
            configs.append(("parc", f"step 0.5 level{level_shift:+d}", 0.5, level_shift))
        for step in (0.25, 0.5, 1.0):
            configs.append(("fixedpoint", f"step {step}", step, None))
        if not args.no_gpu:
            for step in (0.25, 0.5, 1.0):
                configs.append(("gpu-llvmpipe", f"step {step}", step, None))
        first = dict((kv.split(":")[0], int(kv.split(":")[1])) for kv in args.first.split(",") if kv)
        for k in range(min(args.views, first.get(name, args.views))):
            bench.view(k, args.views)
            ref_path = os.path.join(cache, f"{name}-{args.size}-view{k}of{args.views}.npz")
            if os.path.exists(ref_path):
                saved = np.load(ref_path)
                ref, ref_float = saved["window"], saved["rays"]
            else:
                m = vtkparc.vtkParallelRayCastMapper()
                m.SetInputData(data)
                m.UseReferenceIntegratorOn()
                t0 = time.perf_counter()
                _, ref = bench.render(m, 0)
                ref_float = vtk_to_numpy(m.GetLastImage().GetPointData().GetArray("RGBA")).copy()
                print(f"  reference {name} view {k}: {time.perf_counter() - t0:.1f} s", flush=True)
                np.savez_compressed(ref_path, window=ref, rays=ref_float)
            for kind, label, step, level in configs:
                if kind == "parc":
                    m = vtkparc.vtkParallelRayCastMapper()
                    m.SetSampleDistance(step * spacing)
                    if level is not None and level != -1:
                        dims = data.GetDimensions()
                        auto = 0
                        while math.ceil((max(dims) - 1) / 2 ** auto) > 4:
                            auto += 1
                        m.SetPARCLevel(auto + level)
                elif kind == "fixedpoint":
                    m = vtkFixedPointVolumeRayCastMapper()
                    m.SetNumberOfThreads(2)
                    m.SetSampleDistance(step * spacing)
                    m.SetInteractiveSampleDistance(step * spacing)
                    m.AutoAdjustSampleDistancesOff()
                    m.SetImageSampleDistance(1.0)
                else:
                    m = vtkGPUVolumeRayCastMapper()
                    m.SetSampleDistance(step * spacing)
                    m.AutoAdjustSampleDistancesOff()
                m.SetInputData(data)
                seconds, img = bench.render(m, 3)
                rmse, psnr, maxerr = errors(img, ref)
                row = dict(dataset=name, mapper=kind, setting=label, view=k, ms=1e3 * seconds, rmse=rmse, psnr=psnr,
                           max_error=maxerr)
                if kind == "parc":
                    # The rays themselves (float, before 8-bit display) against the reference's.
                    rays = vtk_to_numpy(m.GetLastImage().GetPointData().GetArray("RGBA"))
                    row["ray_rmse"] = 255 * math.sqrt(float(np.mean((rays - ref_float) ** 2)))
                    row.update(samples=m.GetNumberOfSamples(), visible_samples=m.GetNumberOfVisibleSamples(),
                               rays=m.GetNumberOfRays(), cast_ms=m.GetCastingTime(),
                               scan_ms=m.GetScanConversionTime(), cubes=m.GetNumberOfNonEmptyCubes(),
                               samples_per_s_per_core=m.GetNumberOfSamples() / max(m.GetCastingTime(), 1e-9) * 1e3 / 2)
                    if label == "step 0.5":
                        # Skipping efficiency: samples taken / samples where the opacity is > 0,
                        # both without early termination (which would hide the skipping).
                        m.EarlyRayTerminationOff()
                        bench.render(m, 0)
                        row["skip_efficiency"] = m.GetNumberOfSamples() / max(1, m.GetNumberOfVisibleSamples())
                        m.SkipEmptySpaceOff()
                        bench.render(m, 0)
                        row["samples_without_skipping"] = m.GetNumberOfSamples()
                rows.append(row)
                print(f"{name:9s} view {k} {kind:13s} {label:22s} {row['ms']:8.1f} ms  RMSE {rmse:6.3f}/255 "
                      f"PSNR {psnr:5.1f}  max {maxerr:5.1f}" +
                      (f"  eff {row['skip_efficiency']:.2f}" if 'skip_efficiency' in row else ""), flush=True)

    keys = ["dataset", "mapper", "setting", "view", "ms", "rmse", "psnr", "max_error", "ray_rmse", "rays", "samples",
            "visible_samples", "cubes", "cast_ms", "scan_ms", "samples_per_s_per_core", "skip_efficiency",
            "samples_without_skipping"]
    with open(os.path.join(args.out, "render.csv"), "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=keys)
        w.writeheader()
        for r in rows:
            w.writerow({k: r.get(k, "") for k in keys})
    # Medians over the orbit, and the speed-up over the fixed-point mapper at matched settings.
    summary = {}
    for r in rows:
        summary.setdefault((r["dataset"], r["mapper"], r["setting"]), []).append(r)
    with open(os.path.join(args.out, "render_summary.csv"), "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["dataset", "mapper", "setting", "median_ms", "median_rmse_255", "median_psnr", "max_error_255",
                    "median_ray_rmse_255",
                    "median_samples_per_s_per_core", "median_skip_efficiency"])
        for (ds, mp, st), rs in summary.items():
            med = lambda key: statistics.median([x[key] for x in rs if key in x]) if any(key in x for x in rs) else ""  # noqa: E731
            w.writerow([ds, mp, st, f"{med('ms'):.2f}", f"{med('rmse'):.4f}", f"{med('psnr'):.2f}",
                        f"{max(x['max_error'] for x in rs):.1f}",
                        f"{med('ray_rmse'):.4f}" if mp == "parc" else "",
                        f"{med('samples_per_s_per_core'):.4g}" if mp == "parc" else "",
                        f"{med('skip_efficiency'):.3f}" if mp == "parc" and st == "step 0.5" else ""])

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    colors = {"parc": "#1f77b4", "fixedpoint": "#d62728", "gpu-llvmpipe": "#2ca02c"}
    for ds in dict.fromkeys(r["dataset"] for r in rows):
        fig, ax = plt.subplots(figsize=(6.5, 4.8))
        for mp in colors:
            pts = [(statistics.median([x["ms"] for x in rs]), statistics.median([x["rmse"] for x in rs]), st)
                   for (d, m, st), rs in summary.items() if d == ds and m == mp]
            if not pts:
                continue
            ax.scatter([p[0] for p in pts], [p[1] for p in pts], color=colors[mp], label=mp, s=30)
            for x, y, st in pts:
                ax.annotate(st.replace("step ", "s"), (x, y), fontsize=6, xytext=(3, 3), textcoords="offset points")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel(f"median frame time, ms ({args.size}x{args.size}, {args.views} views)")
        ax.set_ylabel("median RMSE vs reference (of 255)")
        ax.axhline(0.5, color="gray", linestyle=":", lw=1)
        ax.set_title(f"{ds}: time vs error (lower left is better)")
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(os.path.join(args.out, f"pareto_{ds}.png"), dpi=110)
        plt.close(fig)
    print("wrote", os.path.join(args.out, "render.csv"), "and", os.path.join(args.out, "render_summary.csv"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
