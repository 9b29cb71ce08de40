#!/usr/bin/env python3
# SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
# SPDX-License-Identifier: BSD-3-Clause
"""Convergence study: the fast integrator's error against the reference integrator as the
sample distance halves.

    xvfb-run -a -s "-noreset -screen 0 1280x1024x24" \\
      python3 Benchmarks/bench_convergence.py [--build build] [--out Benchmarks/results]
          [--size 128] [--views 3] [--datasets neghip,hydrogen,cthead] [--random 2]
          [--random-per cthead:1] [--seed 20240]
          [--steps 2,1,0.5,0.25,0.125] [--reference 128] [--check 64]

For every dataset, its curated transfer function (Scripts/parc_datasets.py) and --random seeded
random transfer functions (random_transfer_function below: opacity and colour nodes at random
quantiles of the data, random opacities and colours; reproducible from --seed), and --views
views of an orbit at --size^2, vtkParallelRayCastMapper renders with its fast integrator at
SampleDistance = h * (smallest spacing) for every h in --steps, early termination off, and its
float RGBA image (premultiplied, GetLastImage) is compared with the reference integrator's
(double precision, exact transfer functions) at ReferenceStep = 1/--reference. The reference
is itself checked against ReferenceStep = 1/--check: their difference bounds how much of the
measured error is the reference's own. References are cached under --out/cache (keyed by the
scene, the view and the step).

Errors are in units of 1/255 over all four channels of every pixel of every view: RMSE and the
largest absolute error. The observed order between successive steps is
p = log2(err(h) / err(h/2)); a least-squares fit of log err against log h gives the order over
the whole range and over h <= 0.5.

Writes convergence.csv (one row per dataset, transfer function, view or "all", and h),
convergence_summary.csv (fitted orders and the reference check per dataset and transfer
function) and convergence.png (log-log error against h, with slopes 1 and 2).
"""
import csv
import hashlib
import math
import os
import sys
import time
import zlib

import numpy as np

import bench_common
from bench_common import ROOT


def parse():
    p = bench_common.parser(__doc__)
    p.add_argument("--size", type=int, default=128)
    p.add_argument("--views", type=int, default=3)
    p.add_argument("--datasets", default="neghip,hydrogen,cthead")
    p.add_argument("--random", type=int, default=2, help="seeded random transfer functions per dataset")
    p.add_argument("--random-per", default="",
                   help="per dataset, a different number of random transfer functions, e.g. cthead:1")
    p.add_argument("--seed", type=int, default=20240)
    p.add_argument("--steps", default="2,1,0.5,0.25,0.125", help="sample distances h, in voxels (min spacing)")
    p.add_argument("--reference", type=int, default=128, help="reference step 1/N voxel")
    p.add_argument("--check", type=int, default=64, help="second reference step 1/N voxel, for its own check")
    return p.parse_args()


args = parse()
bench_common.setup_sys_path(args.build)  # the build's vtkparc, and Scripts/ (parc_datasets)

from vtkmodules.util.numpy_support import vtk_to_numpy  # noqa: E402
from vtkmodules.vtkCommonDataModel import vtkPiecewiseFunction  # noqa: E402
from vtkmodules.vtkRenderingCore import (vtkColorTransferFunction, vtkRenderer, vtkRenderWindow,  # noqa: E402
                                         vtkVolume)
import vtkmodules.vtkRenderingOpenGL2  # noqa: E402,F401
import vtkmodules.vtkRenderingVolumeOpenGL2  # noqa: E402,F401

import vtkparc  # noqa: E402
from parc_datasets import DATASETS, load_image, volume_property  # noqa: E402


# ---------------------------------------------------------------------------------------------
# Transfer functions


def random_transfer_function(values, rng):
    """A random transfer function for the scalar `values` (numpy array), drawn from `rng`.

    Opacity: zero up to a threshold at a random quantile (40-90 %) of the non-background
    values, then 2-4 nodes at random increasing quantiles above it with opacities uniform in
    [0, amax] (amax uniform in [0.15, 0.8]; the last node may be 0 again, closing a band), and
    the table's end held at the last node's opacity. Colour: 3-5 nodes at random quantiles with
    uniform random RGB. Node positions are floats (not on the integer table entries), ramps as
    steep as the quantiles make them: kinks and steep ramps are as likely as gentle ones."""
    lo, hi = float(values.min()), float(values.max())
    fg = values[values > lo]
    if fg.size == 0:
        fg = values
    q0 = rng.uniform(0.4, 0.9)
    nq = int(rng.integers(2, 5))
    qs = np.sort(rng.uniform(q0, 0.999, nq))
    xs = np.quantile(fg, np.concatenate([[q0], qs]))
    xs = np.maximum.accumulate(xs + np.arange(xs.size) * 1e-3 * (hi - lo))  # strictly increasing
    amax = rng.uniform(0.15, 0.8)
    alphas = rng.uniform(0, amax, nq)
    if rng.uniform() < 0.5:
        alphas[-1] = 0.0  # a band
    opacity = [(lo, 0.0), (float(xs[0]), 0.0)] + [(float(x), float(a)) for x, a in zip(xs[1:], alphas)]
    if opacity[-1][0] < hi:
        opacity.append((hi, opacity[-1][1]))
    nc = int(rng.integers(3, 6))
    cx = np.sort(np.quantile(fg, rng.uniform(0, 1, nc)))
    color = [(float(x),) + tuple(float(c) for c in rng.uniform(0, 1, 3)) for x in cx]
    return tuple(opacity), tuple(color)


def make_property(name, opacity, color):
    """The dataset's volume property (interpolation, shading) with the given nodes."""
    prop = volume_property(name)
    otf = vtkPiecewiseFunction()
    for x, a in opacity:
        otf.AddPoint(x, a)
    ctf = vtkColorTransferFunction()
    for x, r, g, b in color:
        ctf.AddRGBPoint(x, r, g, b)
    prop.SetScalarOpacity(otf)
    prop.SetColor(ctf)
    return prop


def scenes(name, values):
    """(label, opacity nodes, colour nodes) for dataset `name`: the curated one, then the
    random ones (seeded by --seed, the dataset's name and the index)."""
    ds = DATASETS[name]
    out = [("curated", tuple(ds.opacity), tuple(ds.color))]
    per = dict((kv.split(":")[0], int(kv.split(":")[1])) for kv in args.random_per.split(",") if kv)
    for i in range(per.get(name, args.random)):
        rng = np.random.default_rng([args.seed, zlib.crc32(name.encode()), i])
        opacity, color = random_transfer_function(values, rng)
        out.append((f"random{i}", opacity, color))
    return out


def nodes_text(nodes):
    return " ".join("(" + ",".join(f"{v:.4g}" for v in n) + ")" for n in nodes)


# ---------------------------------------------------------------------------------------------
# Rendering


class Scene:
    def __init__(self, data, size):
        self.data = data
        self.ren = vtkRenderer()
        self.ren.SetBackground(0, 0, 0)
        self.rw = vtkRenderWindow()
        self.rw.SetSize(size, size)
        self.rw.SetMultiSamples(0)
        self.rw.AddRenderer(self.ren)
        self.volume = vtkVolume()
        self.ren.AddVolume(self.volume)

    def view(self, k, views):
        cam = self.ren.GetActiveCamera()
        cam.SetPosition(0, -1, 0)
        cam.SetFocalPoint(0, 0, 0)
        cam.SetViewUp(0, 0, 1)
        self.ren.ResetCamera(self.data.GetBounds())
        cam.Azimuth(360.0 * k / views + 15)
        cam.Elevation(20 + 15 * k)
        cam.OrthogonalizeViewUp()
        cam.Zoom(1.3)
        self.ren.ResetCameraClippingRange()

    def render(self, reference_step=None, h=None):
        """Float RGBA (premultiplied), pixels x 4, of the reference integrator at step
        `reference_step` voxels or of the fast one at sample distance `h` voxels."""
        m = vtkparc.vtkParallelRayCastMapper()
        m.SetInputData(self.data)
        m.EarlyRayTerminationOff()
        if reference_step is not None:
            m.UseReferenceIntegratorOn()
            m.SetReferenceStep(reference_step)
        else:
            m.SetSampleDistance(h * min(self.data.GetSpacing()))
        self.volume.SetMapper(m)
        self.rw.Render()
        img = vtk_to_numpy(m.GetLastImage().GetPointData().GetArray("RGBA")).astype(np.float64)
        self.volume.SetMapper(None)
        return img


def reference(scene, cache, key, denom):
    path = os.path.join(cache, f"convergence-{key}-ref{denom}.npz")
    if os.path.exists(path):
        return np.load(path)["rgba"]
    t = time.perf_counter()
    img = scene.render(reference_step=1.0 / denom)
    print(f"    reference 1/{denom}: {time.perf_counter() - t:.1f} s", flush=True)
    np.savez_compressed(path, rgba=img.astype(np.float32))  # the integrator returns float
    return img


# ---------------------------------------------------------------------------------------------
# Analysis


def orders(hs, errs):
    """p between successive steps (len - 1 values) for errors at decreasing steps `hs`."""
    return [math.log2(a / b) if a > 0 and b > 0 else float("nan") for a, b in zip(errs, errs[1:])]


def fit(hs, errs):
    """Least-squares slope of log err against log h (nan with fewer than 2 usable points)."""
    pts = [(math.log(h), math.log(e)) for h, e in zip(hs, errs) if e > 0]
    if len(pts) < 2:
        return float("nan")
    x = np.array([p[0] for p in pts])
    y = np.array([p[1] for p in pts])
    return float(np.polyfit(x, y, 1)[0])


def fmt(v, spec=".4g"):
    return "" if v is None or (isinstance(v, float) and math.isnan(v)) else format(v, spec)


def main():
    hs = [float(s) for s in args.steps.split(",")]
    os.makedirs(args.out, exist_ok=True)
    cache = os.path.join(args.out, "cache")
    os.makedirs(cache, exist_ok=True)
    rows, summary = [], []
    t_start = time.perf_counter()
    for name in args.datasets.split(","):
        data = load_image(name, os.path.join(ROOT, "Data"))
        values = vtk_to_numpy(data.GetPointData().GetScalars())
        scene = Scene(data, args.size)
        for label, opacity, color in scenes(name, values):
            print(f"{name} {label}: opacity {nodes_text(opacity)}  colour {nodes_text(color)}", flush=True)
            scene.volume.SetProperty(make_property(name, opacity, color))
            digest = hashlib.sha1(repr((opacity, color, DATASETS[name].shade)).encode()).hexdigest()[:10]
            sq = {h: [] for h in hs}      # per view: sum of squared errors
            mx = {h: [] for h in hs}      # per view: max abs error
            sq_a = {h: [] for h in hs}    # alpha channel only
            ref_sq, ref_mx, npix = [], [], []
            coverage = []
            for k in range(args.views):
                scene.view(k, args.views)
                key = f"{name}-{digest}-{args.size}-view{k}of{args.views}"
                ref = reference(scene, cache, key, args.reference)
                chk = reference(scene, cache, key, args.check)
                d = 255 * (chk - ref)
                ref_sq.append(float(np.sum(d * d)))
                ref_mx.append(float(np.abs(d).max()))
                npix.append(ref.size)
                coverage.append(float(np.mean(ref[:, 3] > 1e-3)))
                for h in hs:
                    d = 255 * (scene.render(h=h) - ref)
                    sq[h].append(float(np.sum(d * d)))
                    mx[h].append(float(np.abs(d).max()))
                    sq_a[h].append(float(np.sum(d[:, 3] ** 2)))
                    rows.append(dict(dataset=name, transfer_function=label, view=k, h=h,
                                     rmse=math.sqrt(sq[h][-1] / ref.size), max_error=mx[h][-1],
                                     rmse_alpha=math.sqrt(sq_a[h][-1] / (ref.size // 4))))
                view_rmse = [math.sqrt(sq[h][-1] / ref.size) for h in hs]
                print(f"  view {k}: coverage {coverage[-1]:.2f}  RMSE " +
                      " ".join(f"{e:.3g}" for e in view_rmse) +
                      f"  p {' '.join(fmt(p, '.2f') for p in orders(hs, view_rmse))}"
                      f"  ref check RMSE {math.sqrt(ref_sq[-1] / ref.size):.2g}", flush=True)
            # All views pooled.
            n = sum(npix)
            rmse = [math.sqrt(sum(sq[h]) / n) for h in hs]
            maxe = [max(mx[h]) for h in hs]
            rmse_a = [math.sqrt(sum(sq_a[h]) / (n // 4)) for h in hs]
            p_rmse, p_max, p_alpha = orders(hs, rmse), orders(hs, maxe), orders(hs, rmse_a)
            for i, h in enumerate(hs):
                rows.append(dict(dataset=name, transfer_function=label, view="all", h=h, rmse=rmse[i],
                                 max_error=maxe[i], rmse_alpha=rmse_a[i],
                                 p_rmse=p_rmse[i] if i < len(p_rmse) else None,
                                 p_max=p_max[i] if i < len(p_max) else None,
                                 p_alpha=p_alpha[i] if i < len(p_alpha) else None))
            fine = [i for i, h in enumerate(hs) if h <= 0.5]
            ref_rmse = math.sqrt(sum(ref_sq) / n)
            summary.append(dict(
                dataset=name, transfer_function=label,
                order_rmse_fit=fit(hs, rmse),
                order_rmse_fit_h_le_0_5=fit([hs[i] for i in fine], [rmse[i] for i in fine]),
                order_max_fit=fit(hs, maxe),
                order_alpha_fit=fit(hs, rmse_a),
                p_rmse_successive=" ".join(fmt(p, ".2f") for p in p_rmse),
                rmse_decreases_every_halving=all(b < a for a, b in zip(rmse, rmse[1:])),
                rmse_h_max=rmse[0], rmse_h_min=rmse[-1], max_error_h_min=maxe[-1],
                reference_step=f"1/{args.reference}", check_step=f"1/{args.check}",
                reference_check_rmse=ref_rmse, reference_check_max=max(ref_mx),
                reference_check_over_rmse_h_min=ref_rmse / rmse[-1] if rmse[-1] > 0 else float("nan"),
                coverage=sum(coverage) / len(coverage),
                opacity_nodes=nodes_text(opacity), color_nodes=nodes_text(color)))
            s = summary[-1]
            print(f"  all: RMSE {' '.join(f'{e:.3g}' for e in rmse)}  p {s['p_rmse_successive']}  "
                  f"fit {s['order_rmse_fit']:.2f} (h<=0.5: {s['order_rmse_fit_h_le_0_5']:.2f})  "
                  f"max {' '.join(f'{e:.3g}' for e in maxe)} fit {s['order_max_fit']:.2f}  "
                  f"ref check {ref_rmse:.2g} = {s['reference_check_over_rmse_h_min']:.1%} of RMSE(h_min)  "
                  f"[{time.perf_counter() - t_start:.0f} s]", flush=True)

    keys = ["dataset", "transfer_function", "view", "h", "rmse", "max_error", "rmse_alpha", "p_rmse", "p_max",
            "p_alpha"]
    with open(os.path.join(args.out, "convergence.csv"), "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=keys)
        w.writeheader()
        for r in rows:
            w.writerow({k: (fmt(r[k], ".5g") if isinstance(r.get(k), float) else r.get(k, ""))
                        if r.get(k) is not None else "" for k in keys})
    skeys = list(summary[0].keys())
    with open(os.path.join(args.out, "convergence_summary.csv"), "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=skeys)
        w.writeheader()
        for s in summary:
            w.writerow({k: fmt(v, ".4g") if isinstance(v, float) else v for k, v in s.items()})
    plot(hs, rows, summary)
    print("wrote", os.path.join(args.out, "convergence.csv"), os.path.join(args.out, "convergence_summary.csv"),
          os.path.join(args.out, "convergence.png"), f"in {time.perf_counter() - t_start:.0f} s")
    return 0


def plot(hs, rows, summary):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    colors = {"neghip": "#1f77b4", "hydrogen": "#2ca02c", "cthead": "#d62728", "engine": "#9467bd"}
    styles = ["-", "--", ":", "-."]
    markers = ["o", "s", "^", "D"]
    fig, axes = plt.subplots(1, 2, figsize=(14, 5.4))
    for ax, metric, title in ((axes[0], "rmse", "RMSE"), (axes[1], "max_error", "max |error|")):
        allv = []
        for s in summary:
            ds, tf = s["dataset"], s["transfer_function"]
            i = 0 if tf == "curated" else 1 + int(tf.replace("random", ""))
            ys = [r[metric] for r in rows if r["dataset"] == ds and r["transfer_function"] == tf and r["view"] == "all"]
            allv += ys
            order = s["order_rmse_fit"] if metric == "rmse" else s["order_max_fit"]
            ax.plot(hs, ys, styles[i % 4], marker=markers[i % 4], color=colors.get(ds, "k"), ms=5, lw=1.6,
                    label=f"{ds} {tf} (p = {order:.2f})")
        # Reference slopes 1 and 2 through the geometric middle of the data at the largest h.
        pos = [v for v in allv if v > 0]
        y0 = math.exp(np.mean(np.log(pos))) if pos else 1.0
        h0 = hs[0]
        for slope, ls in ((1, (0, (6, 3))), (2, (0, (2, 2)))):
            ax.plot(hs, [y0 * (h / h0) ** slope for h in hs], color="0.45", lw=1.3, linestyle=ls,
                    label=f"slope {slope}")
        ax.set_xscale("log", base=2)
        ax.set_yscale("log")
        ax.set_xticks(hs)
        ax.set_xticklabels([f"{h:g}" for h in hs])
        ax.invert_xaxis()
        ax.set_xlabel("sample distance h (voxels), halving to the right")
        ax.set_ylabel(f"{title} vs reference (of 255, RGBA, {args.views} views)")
        ax.set_title(f"{title}; reference step 1/{args.reference}, {args.size}$^2$")
        ax.grid(True, which="both", lw=0.4, alpha=0.5)
    # One legend outside the axes (p in the labels: the RMSE fit; the right panel's own fits are
    # in convergence_summary.csv).
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, fontsize=8, loc="center right", title="dataset, transfer function\n(p: RMSE fit)",
               title_fontsize=8)
    fig.suptitle("vtkParallelRayCastMapper fast integrator: convergence as the sample distance halves "
                 "(p: least-squares order)", fontsize=11)
    fig.tight_layout(rect=(0, 0, 0.82, 1))
    fig.savefig(os.path.join(args.out, "convergence.png"), dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    sys.exit(main())
