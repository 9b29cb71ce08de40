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

Random scenes (--random N, default 20; 0 leaves them out; --random-only skips the sweep above):
per dataset, N seeded random transfer functions (Scripts/parc_datasets.py:
random_transfer_function, seeds 0..N-1), one view each (the orbit's view `seed % views`), the
same property for both mappers. Per scene: vtkParallelRayCastMapper at steps 0.25, 0.5, 1, 2
and the fixed-point mapper at 0.5, both with 2 threads, against the reference integrator at
--random-reference-step voxels; the ratio at the same sample distance (fixed point's time over
ours at 0.5) and the ratio at equal error (fixed point's time over the fastest of our settings
whose RMSE is at most the fixed-point mapper's). Writes render_scenes.csv (one row per scene)
and render_scenes_summary.csv (median and worst ratio per dataset and over all scenes, curated
included where the sweep ran).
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
    p.add_argument("--random", type=int, default=20, help="random transfer functions per dataset")
    p.add_argument("--random-only", action="store_true", help="only the random scenes")
    p.add_argument("--random-reference-step", type=float, default=1.0 / 16)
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
from parc_datasets import load_image, random_transfer_function, volume_property, volume_property_from  # noqa: E402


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


def reference_cache():
    """Where reference windows are cached. A folder per ray placement: references rendered by
    builds before the issue-11 display fix (rays edge to edge, shown through VTK's ray-cast
    image helper) are other pictures and must not be reused."""
    return os.path.join(args.out, "cache", "pixel-centre-rays")


def reference_image(bench, data, path, step=None):
    """The reference integrator's window and float ray image for the bench's view (cached)."""
    if os.path.exists(path):
        saved = np.load(path)
        return saved["window"], saved["rays"]
    m = vtkparc.vtkParallelRayCastMapper()
    m.SetInputData(data)
    m.UseReferenceIntegratorOn()
    if step is not None:
        m.SetReferenceStep(step)
    t0 = time.perf_counter()
    _, ref = bench.render(m, 0)
    ref_float = vtk_to_numpy(m.GetLastImage().GetPointData().GetArray("RGBA")).copy()
    print(f"  reference {os.path.basename(path)}: {time.perf_counter() - t0:.1f} s", flush=True)
    np.savez_compressed(path, window=ref, rays=ref_float)
    return ref, ref_float


def parc_mapper(data, step, spacing):
    m = vtkparc.vtkParallelRayCastMapper()
    m.SetSampleDistance(step * spacing)
    m.SetInputData(data)
    return m


def fixed_point_mapper(data, step, spacing):
    m = vtkFixedPointVolumeRayCastMapper()
    m.SetNumberOfThreads(2)
    m.SetSampleDistance(step * spacing)
    m.SetInteractiveSampleDistance(step * spacing)
    m.AutoAdjustSampleDistancesOff()
    m.SetImageSampleDistance(1.0)
    m.SetInputData(data)
    return m


def scene_ratios(parc, fixed):
    """(ratio at the same step, ratio at equal error, the setting that gave the latter) from
    {step: (ms, rmse)} of ours and (ms, rmse) of the fixed-point mapper at step 0.5."""
    same = fixed[0] / parc[0.5][0]
    good = [(ms, st) for st, (ms, rmse) in parc.items() if rmse <= fixed[1]]
    if not good:
        return same, float("nan"), ""
    ms, st = min(good)
    return same, fixed[0] / ms, f"step {st}"


def random_scenes(curated):
    """The random-transfer-function scenes (see the module's docstring); `curated` holds the
    sweep's per-dataset (parc {step: (ms, rmse)}, fixed (ms, rmse)) where it ran."""
    cache = reference_cache()
    rows = []
    for name in args.datasets.split(","):
        data = load(name)
        spacing = min(data.GetSpacing())
        rng = data.GetPointData().GetScalars().GetRange()
        if name in curated:
            same, equal, best = scene_ratios(*curated[name])
            rows.append(dict(dataset=name, tf="curated", shade="", same_step_ratio=same,
                             equal_error_ratio=equal, equal_error_setting=best))
        for seed in range(args.random):
            tf = random_transfer_function(seed, rng)
            bench = Bench(data, volume_property_from(tf), args.size)
            view = seed % args.views
            bench.view(view, args.views)
            ref_path = os.path.join(cache, f"{name}-{args.size}-random{seed}-view{view}of{args.views}-"
                                           f"ref{args.random_reference_step:g}.npz")
            ref, _ = reference_image(bench, data, ref_path, args.random_reference_step)
            parc = {}
            row = dict(dataset=name, tf=f"random {seed}", shade=int(tf["shade"]))
            seconds, img = bench.render(fixed_point_mapper(data, 0.5, spacing), 3)
            fixed = (1e3 * seconds, errors(img, ref)[0])
            # 0.25 only where no coarser step reaches the fixed-point mapper's error.
            for step in (0.5, 1.0, 2.0, 0.25):
                if step == 0.25 and any(rmse <= fixed[1] for _, rmse in parc.values()):
                    continue
                m = parc_mapper(data, step, spacing)
                seconds, img = bench.render(m, 3)
                parc[step] = (1e3 * seconds, errors(img, ref)[0])
                row[f"parc_ms_{step}"] = parc[step][0]
                row[f"parc_rmse_{step}"] = parc[step][1]
                if step == 0.5:
                    row["samples_per_s_per_core"] = m.GetNumberOfSamples() / max(m.GetCastingTime(), 1e-9) * 1e3 / 2
                    row["cast_share"] = m.GetCastingTime() / max(1e-9, 1e3 * seconds)
            row["fixedpoint_ms_0.5"], row["fixedpoint_rmse_0.5"] = fixed
            row["same_step_ratio"], row["equal_error_ratio"], row["equal_error_setting"] = scene_ratios(parc, fixed)
            rows.append(row)
            print(f"{name:9s} random {seed:2d} shade {int(tf['shade'])}: fixed {fixed[0]:7.1f} ms RMSE {fixed[1]:.3f}; "
                  f"ours 0.5 {parc[0.5][0]:7.1f} ms RMSE {parc[0.5][1]:.3f}; ratio {row['same_step_ratio']:.2f} "
                  f"same step, {row['equal_error_ratio']:.2f} equal error ({row['equal_error_setting']})", flush=True)
    keys = list(dict.fromkeys(k for r in rows for k in r))
    with open(os.path.join(args.out, "render_scenes.csv"), "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=keys)
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{v:.4g}" if isinstance(v, float) else v) for k, v in ((k, r.get(k, "")) for k in keys)})
    with open(os.path.join(args.out, "render_scenes_summary.csv"), "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["dataset", "scenes", "same_step_median", "same_step_worst", "equal_error_median",
                    "equal_error_worst", "no_setting_at_equal_error"])
        for ds in list(dict.fromkeys(r["dataset"] for r in rows)) + ["all"]:
            rs = [r for r in rows if ds in ("all", r["dataset"])]
            same = [r["same_step_ratio"] for r in rs]
            equal = [r["equal_error_ratio"] for r in rs if r["equal_error_ratio"] == r["equal_error_ratio"]]
            w.writerow([ds, len(rs), f"{statistics.median(same):.2f}", f"{min(same):.2f}",
                        f"{statistics.median(equal):.2f}" if equal else "", f"{min(equal):.2f}" if equal else "",
                        len(rs) - len(equal)])
    print("wrote", os.path.join(args.out, "render_scenes.csv"), "and render_scenes_summary.csv")


def main():
    os.makedirs(args.out, exist_ok=True)
    cache = reference_cache()
    os.makedirs(cache, exist_ok=True)
    if args.random_only:
        random_scenes({})
        return 0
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
            ref, ref_float = reference_image(bench, data, ref_path)
            for kind, label, step, level in configs:
                if kind == "parc":
                    m = parc_mapper(data, step, spacing)
                    if level is not None and level != -1:
                        dims = data.GetDimensions()
                        auto = 0
                        while math.ceil((max(dims) - 1) / 2 ** auto) > 4:
                            auto += 1
                        m.SetPARCLevel(auto + level)
                elif kind == "fixedpoint":
                    m = fixed_point_mapper(data, step, spacing)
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
    if args.random > 0:
        # The curated scenes' ratios from the sweep: medians over the orbit per setting.
        curated = {}
        for ds in dict.fromkeys(r["dataset"] for r in rows):
            parc = {}
            for st in (0.25, 0.5, 1.0, 1.5):
                rs = summary.get((ds, "parc", f"step {st}"))
                if rs:
                    parc[st] = (statistics.median(x["ms"] for x in rs), statistics.median(x["rmse"] for x in rs))
            fx = summary.get((ds, "fixedpoint", "step 0.5"))
            if fx and 0.5 in parc:
                curated[ds] = (parc, (statistics.median(x["ms"] for x in fx), statistics.median(x["rmse"] for x in fx)))
        random_scenes(curated)
    return 0


if __name__ == "__main__":
    sys.exit(main())
