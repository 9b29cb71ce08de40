#!/usr/bin/env python3
# SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
# SPDX-License-Identifier: BSD-3-Clause
"""Pre-integrated classification: error against the reference integrator and time per frame,
vtkParallelRayCastMapper with and without SetPreIntegration, at sample distances 0.5, 1 and 2
voxels.

    xvfb-run -a -s "-noreset -screen 0 1280x1024x24" \\
      python3 Benchmarks/bench_preintegration.py [--build build] [--out Benchmarks/results]
          [--size 256] [--random 10] [--datasets neghip,hydrogen] [--repeats 3]

Per dataset, the curated transfer function (Scripts/parc_datasets.py), --random seeded random
ones (random_transfer_function, seeds 0..N-1, 40% shaded) and --narrow seeded ones of narrow
peaks (narrow_transfer_function below: the kind of transfer function pre-integration is for),
each in one view of bench_render.py's orbit (curated: view 0, seed s: view s % 4) at --size^2,
against the
reference integrator at --reference-step voxels (cached under --out/cache, shared with
bench_render.py's random scenes at the same size and step). Errors as bench_render.py measures
them: RMSE of the window's 8-bit RGB (of 255), and of the float rays (premultiplied RGBA, of
255). Times: median of --repeats renders after a warm-up (2 threads, the machine's load
included: compare the modes within a run); the warm-up's classification time holds the
pre-integration table's construction.

The issue's target (13): with pre-integration, the RMSE at sample distance 2 is at most the
plain integrator's at 0.5, on neghip and hydrogen. Writes preintegration.csv (one row per scene,
mode and step), preintegration_summary.csv (per scene: the plain RMSE at 0.5, the pre-integrated
at 2, whether the target holds, the frame-time ratio; then per dataset the scenes that meet it)
and preintegration.png (RMSE against step per scene, and against frame time).
"""
import csv
import math
import os
import statistics
import sys

import numpy as np

import bench_common

STEPS = (0.5, 1.0, 2.0)


def parse():
    p = bench_common.parser(__doc__)
    p.add_argument("--size", type=int, default=256)
    p.add_argument("--random", type=int, default=10, help="random transfer functions per dataset")
    p.add_argument("--narrow", type=int, default=5, help="narrow-peak transfer functions per dataset")
    p.add_argument("--datasets", default="neghip,hydrogen")
    p.add_argument("--reference-step", type=float, default=1.0 / 16)
    p.add_argument("--views", type=int, default=4, help="the orbit the views are taken from")
    bench_common.add_repeats(p, 3)
    return p.parse_args()


args = parse()
# bench_render.py's scene (camera, window grab, error measure, cached reference): imported with
# only --build on its command line, so that its own options take their defaults.
sys.argv = [sys.argv[0], "--build", args.build]
import bench_render  # noqa: E402
from bench_render import Bench, errors, load, reference_image  # noqa: E402
from parc_datasets import random_transfer_function, volume_property, volume_property_from  # noqa: E402
from vtkmodules.util.numpy_support import vtk_to_numpy  # noqa: E402

import vtkparc  # noqa: E402


def narrow_transfer_function(seed, scalar_range):
    """random_transfer_function(seed)'s colours and shading with 1-3 narrow triangular opacity
    peaks instead (half width 0.5-2% of the range, centres in 15-85% of it, peaks 0.3-0.9): thin
    layers, as an isosurface-like transfer function draws them, which samples a step apart
    miss or hit by chance."""
    import random
    tf = random_transfer_function(seed, scalar_range)
    rng = random.Random(1000 + seed)
    lo, hi = float(scalar_range[0]), float(scalar_range[1])
    nodes = [(lo, 0.0)]
    for c in sorted(rng.uniform(0.15, 0.85) for _ in range(rng.randint(1, 3))):
        w = rng.uniform(0.005, 0.02)
        if lo + (c - w) * (hi - lo) > nodes[-1][0]:
            nodes += [(lo + (c - w) * (hi - lo), 0.0), (lo + c * (hi - lo), rng.uniform(0.3, 0.9)),
                      (lo + (c + w) * (hi - lo), 0.0)]
    tf["opacity"] = nodes + [(hi, 0.0)]
    return tf


def measure(bench, data, step, pre, ref, ref_float):
    m = vtkparc.vtkParallelRayCastMapper()
    m.SetInputData(data)
    m.SetSampleDistance(step * min(data.GetSpacing()))
    m.SetPreIntegration(pre)
    bench.volume.SetMapper(m)
    bench.rw.Render()  # warm-up: classification (and the pre-integration table)
    classify_ms = m.GetClassificationTime()
    seconds, img = bench.render(m, args.repeats)
    rmse, psnr, max_error = errors(img, ref)
    rays = vtk_to_numpy(m.GetLastImage().GetPointData().GetArray("RGBA"))
    return dict(step=step, preintegration=int(pre), ms=1e3 * seconds, cast_ms=m.GetCastingTime(),
                classify_ms=classify_ms, samples=m.GetNumberOfSamples(),
                visible=m.GetNumberOfVisibleSamples(), rmse=rmse, psnr=psnr, max_error=max_error,
                ray_rmse=255 * math.sqrt(float(np.mean((rays - ref_float) ** 2))))


def main():
    os.makedirs(os.path.join(args.out, "cache"), exist_ok=True)
    rows, scenes = [], []
    for name in args.datasets.split(","):
        data = load(name)
        scalar_range = data.GetPointData().GetScalars().GetRange()
        kinds = [("curated", -1)] + [("random", s) for s in range(args.random)] + \
            [("narrow", s) for s in range(args.narrow)]
        for kind, seed in kinds:
            if seed < 0:
                prop, shade, view = volume_property(name), int(volume_property(name).GetShade()), 0
                ref_name = f"{name}-{args.size}-view0of{args.views}-ref{args.reference_step:g}.npz"
            else:
                make = random_transfer_function if kind == "random" else narrow_transfer_function
                tf = make(seed, scalar_range)
                prop, shade, view = volume_property_from(tf), int(tf["shade"]), seed % args.views
                ref_name = (f"{name}-{args.size}-{kind}{seed}-view{view}of{args.views}-"
                            f"ref{args.reference_step:g}.npz")
            bench = Bench(data, prop, args.size)
            bench.view(view, args.views)
            ref, ref_float = reference_image(bench, data, os.path.join(args.out, "cache", ref_name),
                                             args.reference_step)
            tf_label = "curated" if seed < 0 else f"{kind} {seed}"
            got = {}
            for pre in (False, True):
                for step in STEPS:
                    r = measure(bench, data, step, pre, ref, ref_float)
                    r.update(dataset=name, tf=tf_label, shade=shade)
                    rows.append(r)
                    got[(pre, step)] = r
            plain, pre2 = got[(False, 0.5)], got[(True, 2.0)]
            scene = dict(dataset=name, tf=tf_label, shade=shade, plain_rmse_0_5=plain["rmse"],
                         pre_rmse_2=pre2["rmse"], plain_rmse_2=got[(False, 2.0)]["rmse"],
                         pre_rmse_0_5=got[(True, 0.5)]["rmse"], target_met=int(pre2["rmse"] <= plain["rmse"]),
                         plain_ray_rmse_0_5=plain["ray_rmse"], pre_ray_rmse_2=pre2["ray_rmse"],
                         plain_ms_0_5=plain["ms"], pre_ms_2=pre2["ms"], speedup=plain["ms"] / pre2["ms"],
                         pre_over_plain_ms_same_step=statistics.median(
                             got[(True, s)]["ms"] / got[(False, s)]["ms"] for s in STEPS),
                         table_ms=pre2["classify_ms"] - got[(False, 2.0)]["classify_ms"])
            scenes.append(scene)
            print(f"{name:9s} {tf_label:10s} shade {shade}: RMSE plain " +
                  " ".join(f"{got[(False, s)]['rmse']:6.3f}" for s in STEPS) + "  pre " +
                  " ".join(f"{got[(True, s)]['rmse']:6.3f}" for s in STEPS) +
                  f"  (steps {STEPS}); ms plain 0.5 {plain['ms']:6.1f}, pre 2 {pre2['ms']:6.1f}; target "
                  f"{'met' if scene['target_met'] else 'NOT met'}", flush=True)

    def write(path, table):
        keys = list(dict.fromkeys(k for r in table for k in r))
        with open(path, "w", newline="") as fh:
            w = csv.DictWriter(fh, fieldnames=keys)
            w.writeheader()
            for r in table:
                w.writerow({k: (f"{v:.4g}" if isinstance(v, float) else v) for k, v in r.items()})
    write(os.path.join(args.out, "preintegration.csv"), rows)
    per_dataset = []
    groups = [(ds, fam) for ds in list(dict.fromkeys(s["dataset"] for s in scenes)) + ["all"]
              for fam in ("curated+random", "narrow", "all")]
    for ds, fam in groups:
        ss = [s for s in scenes if ds in ("all", s["dataset"]) and
              (fam == "all" or (s["tf"].startswith("narrow") == (fam == "narrow")))]
        if not ss:
            continue
        per_dataset.append(dict(dataset=ds, tf=f"(summary: {fam})", scenes=len(ss),
                                target_met=sum(s["target_met"] for s in ss),
                                median_plain_rmse_0_5=statistics.median(s["plain_rmse_0_5"] for s in ss),
                                median_pre_rmse_2=statistics.median(s["pre_rmse_2"] for s in ss),
                                worst_pre_over_plain=max(s["pre_rmse_2"] / max(s["plain_rmse_0_5"], 1e-9)
                                                         for s in ss),
                                median_speedup=statistics.median(s["speedup"] for s in ss),
                                median_pre_over_plain_ms_same_step=statistics.median(
                                    s["pre_over_plain_ms_same_step"] for s in ss)))
    write(os.path.join(args.out, "preintegration_summary.csv"), scenes + per_dataset)
    for d in per_dataset:
        print(f"{d['dataset']:9s} {d['tf']:26s}: target met on {d['target_met']} of {d['scenes']} scenes; median RMSE plain 0.5 "
              f"{d['median_plain_rmse_0_5']:.3f}, pre-integrated 2 {d['median_pre_rmse_2']:.3f} (worst ratio "
              f"{d['worst_pre_over_plain']:.2f}); frame time plain 0.5 / pre 2: median {d['median_speedup']:.2f}x; "
              f"pre / plain at the same step {d['median_pre_over_plain_ms_same_step']:.2f}x")

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    datasets = list(dict.fromkeys(s["dataset"] for s in scenes))
    fig, axes = plt.subplots(2, len(datasets), figsize=(5.5 * len(datasets), 8.5), squeeze=False)
    for col, ds in enumerate(datasets):
        ax = axes[0][col]
        for s in (s for s in scenes if s["dataset"] == ds):
            for pre, style in ((False, "--"), (True, "-")):
                rs = [r for r in rows if r["dataset"] == ds and r["tf"] == s["tf"] and r["preintegration"] == pre]
                narrow = s["tf"].startswith("narrow")
                color = ("#9467bd" if narrow else "#1f77b4") if pre else ("#ff7f0e" if narrow else "#d62728")
                ax.plot([r["step"] for r in rs], [r["rmse"] for r in rs], style, lw=1.6 if s["tf"] == "curated" else 0.8,
                        color=color, alpha=1.0 if s["tf"] == "curated" else 0.5)
        ax.plot([], [], "--", color="#d62728", label="plain")
        ax.plot([], [], "-", color="#1f77b4", label="pre-integrated")
        ax.plot([], [], "--", color="#ff7f0e", label="plain, narrow peaks")
        ax.plot([], [], "-", color="#9467bd", label="pre-integrated, narrow peaks")
        ax.set_xscale("log", base=2)
        ax.set_yscale("log")
        ax.set_xticks(STEPS)
        ax.set_xticklabels([f"{s:g}" for s in STEPS])
        ax.set_xlabel("sample distance (voxels)")
        ax.set_ylabel("RMSE vs reference (of 255)")
        ax.set_title(f"{ds}: curated (thick), {args.random} random, {args.narrow} narrow; {args.size}^2", fontsize=9)
        ax.legend(fontsize=8)
        ax = axes[1][col]
        ss = [s for s in scenes if s["dataset"] == ds]
        ax.scatter([s["plain_rmse_0_5"] for s in ss], [s["pre_rmse_2"] for s in ss],
                   c=["#2ca02c" if s["target_met"] else "#d62728" for s in ss],
                   s=25)
        for s in ss:
            ax.annotate(s["tf"].replace("random ", "r").replace("narrow ", "n").replace("curated", "c"),
                        (s["plain_rmse_0_5"], s["pre_rmse_2"]), fontsize=6, xytext=(3, 2), textcoords="offset points")
        lim = [min(min(s["plain_rmse_0_5"], s["pre_rmse_2"]) for s in ss) * 0.8,
               max(max(s["plain_rmse_0_5"], s["pre_rmse_2"]) for s in ss) * 1.2]
        ax.plot(lim, lim, ":", color="gray")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("plain, step 0.5: RMSE (of 255)")
        ax.set_ylabel("pre-integrated, step 2: RMSE (of 255)")
        ax.set_title(f"{ds}: target met on/below the diagonal: {sum(s['target_met'] for s in ss)}/{len(ss)}\n"
                     "(c curated, r random, n narrow peaks)", fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(args.out, "preintegration.png"), dpi=100)
    print("wrote", os.path.join(args.out, "preintegration.csv"), "preintegration_summary.csv and preintegration.png")
    return 0


if __name__ == "__main__":
    sys.exit(main())
