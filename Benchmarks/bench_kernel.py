#!/usr/bin/env python3
# SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
# SPDX-License-Identifier: BSD-3-Clause
"""Where a frame goes, per sample: the casting kernel on curated and seeded random scenes.

    xvfb-run -a -s "-noreset -screen 0 1280x1024x24" \\
      python3 Benchmarks/bench_kernel.py [--build build] [--out Benchmarks/results] [--name kernel]
          [--datasets neghip,hydrogen,engine,cthead] [--random 4] [--size 512] [--step 0.5]
          [--views 3] [--callgrind] [--no-termination]

Per scene (each dataset's curated transfer function and --random seeded random ones from
Scripts/parc_datasets.py: random_transfer_function), one rank and ONE thread, the mapper
renders --views views at --size^2 and the script reports, from the mapper's own counters:
samples, visible samples (opacity > 0), samples per visible sample (the skipping efficiency;
with --no-termination as the issue's target defines it), casting ms and M samples/s on one
core, and the frame's time outside casting beyond an empty frame of the same window.
With --callgrind, each scene runs again under `valgrind --tool=callgrind` collecting only
inside vtkparc::CastRays (the kernel: walk, sampling, classification, shading, compositing
into the float image), and reports instructions per sample, repeatable whatever the load.
Writes <out>/<name>.csv."""
import csv
import json
import os
import re
import statistics
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import bench_common  # noqa: E402

SCENE = r'''
import json, os, statistics, sys, time
sys.path.insert(0, os.path.join(%(root)r, "Scripts"))
from parc_datasets import load_image, scene_property
from vtkmodules.vtkRenderingCore import vtkRenderer, vtkRenderWindow, vtkVolume
import vtkmodules.vtkRenderingOpenGL2
import vtkparc
s = json.loads(sys.argv[1])
image = load_image(s["dataset"], os.path.join(%(root)r, "Data"))
prop = scene_property(s["dataset"], s["seed"], image.GetPointData().GetScalars().GetRange())
mapper = vtkparc.vtkParallelRayCastMapper()
mapper.SetController(None)
mapper.SetInputData(image)
mapper.SetSampleDistance(s["step"] * min(image.GetSpacing()))
mapper.SetEarlyRayTermination(s["termination"])
mapper.SetSkipEmptySpace(s.get("skip", True))
volume = vtkVolume(); volume.SetMapper(mapper); volume.SetProperty(prop)
ren = vtkRenderer(); ren.AddVolume(volume)
rw = vtkRenderWindow(); rw.SetSize(s["size"], s["size"]); rw.SetMultiSamples(0); rw.AddRenderer(ren)
cam = ren.GetActiveCamera()
rows = []
empty = vtkRenderer(); ew = vtkRenderWindow(); ew.SetSize(s["size"], s["size"]); ew.SetMultiSamples(0); ew.AddRenderer(empty)
ew.Render()
et = []
for k in range(5):
    t = time.perf_counter(); ew.Render(); et.append(time.perf_counter() - t)
for v in range(s["views"]):
    cam.SetPosition(0, -1, 0); cam.SetFocalPoint(0, 0, 0); cam.SetViewUp(0, 0, 1)
    ren.ResetCamera(image.GetBounds())
    cam.Azimuth(360.0 * v / s["views"] + 15); cam.Elevation(20); cam.OrthogonalizeViewUp(); cam.Zoom(1.3)
    ren.ResetCameraClippingRange()
    rw.Render()  # warm-up: classification, scan conversion caches
    frames = []
    for r in range(s["repeats"]):
        t = time.perf_counter(); rw.Render(); frame = time.perf_counter() - t
        frames.append((frame, mapper.GetCastingTime()))
    frames.sort()
    frame, cast = frames[len(frames) // 2]
    rows.append(dict(view=v, frame_ms=1e3 * frame, cast_ms=cast, samples=mapper.GetNumberOfSamples(),
                     visible=mapper.GetNumberOfVisibleSamples(), rays=mapper.GetNumberOfRays(), positions=(mapper.GetNumberOfSamplePositions() if hasattr(mapper, "GetNumberOfSamplePositions") else mapper.GetNumberOfSamples()),
                     scan_ms=mapper.GetScanConversionTime(), display_ms=mapper.GetDisplayTime()))
print("EMPTY_MS", 1e3 * statistics.median(et))
print("ROWS", json.dumps(rows))
'''


def parse():
    p = bench_common.parser(__doc__)
    p.add_argument("--name", default="kernel")
    p.add_argument("--datasets", default="neghip,hydrogen,engine,cthead")
    p.add_argument("--random", type=int, default=4, help="random transfer functions per dataset")
    p.add_argument("--size", type=int, default=512)
    p.add_argument("--step", type=float, default=0.5, help="sample distance over the smallest spacing")
    p.add_argument("--views", type=int, default=3)
    p.add_argument("--callgrind", action="store_true")
    p.add_argument("--no-termination", action="store_true")
    bench_common.add_repeats(p, 3)
    return p.parse_args()


def run_scene(args, scene, callgrind):
    env = bench_common.environment(args.build, threads=1)
    env["VTK_SMP_BACKEND_IN_USE"] = "Sequential"
    with tempfile.TemporaryDirectory() as tmp:
        script = os.path.join(tmp, "scene.py")
        with open(script, "w") as f:
            f.write(SCENE % {"root": bench_common.ROOT})
        cmd = ["/usr/bin/python3", script, json.dumps(scene)]
        out = os.path.join(tmp, "cg.out")
        if callgrind:
            cmd = ["valgrind", "--tool=callgrind", f"--callgrind-out-file={out}",
                   "--toggle-collect=*vtkparc::CastRays*"] + cmd
        p = subprocess.run(bench_common.XVFB + cmd, env=env, stdout=subprocess.PIPE,
                           stderr=subprocess.STDOUT, text=True)
        if p.returncode != 0:
            raise RuntimeError(f"{scene}: {p.stdout[-3000:]}")
        rows = json.loads(re.search(r"ROWS (.*)", p.stdout).group(1))
        empty = float(re.search(r"EMPTY_MS (\S+)", p.stdout).group(1))
        instructions = None
        if callgrind:
            with open(out) as f:
                text = f.read()
            instructions = int(re.search(r"^summary: (\d+)", text, re.M).group(1))
        return rows, empty, instructions


def main():
    args = parse()
    os.makedirs(args.out, exist_ok=True)
    results = []
    for name in args.datasets.split(","):
        for seed in [-1] + list(range(args.random)):
            scene = dict(dataset=name, seed=seed, size=args.size, step=args.step, views=args.views,
                         repeats=args.repeats, termination=not args.no_termination)
            rows, empty, _ = run_scene(args, scene, False)
            samples = sum(r["samples"] for r in rows)
            visible = sum(r["visible"] for r in rows)
            cast = statistics.median(r["cast_ms"] for r in rows)
            frame = statistics.median(r["frame_ms"] for r in rows)
            rate = samples / max(1e-9, sum(r["cast_ms"] for r in rows)) / 1e3  # M samples/s
            outside = frame - cast - empty
            ipc = None
            if args.callgrind:
                cg_scene = dict(scene, repeats=1, views=1)
                cg_rows, _, instr = run_scene(args, cg_scene, True)
                # Warm-up + 1 repeat of view 0: two casts of the same frame.
                ipc = instr / max(1, 2 * cg_rows[0]["samples"])
            row = dict(dataset=name, tf="curated" if seed < 0 else f"random {seed}",
                       samples=samples, visible=visible,
                       samples_per_visible=samples / max(1, visible), cast_ms=round(cast, 2),
                       frame_ms=round(frame, 2), empty_frame_ms=round(empty, 2),
                       outside_cast_ms=round(outside, 2),
                       outside_share=round(outside / frame, 4) if frame > 0 else 0,
                       msamples_per_s=round(rate, 2),
                       instructions_per_sample=round(ipc, 1) if ipc else "")
            results.append(row)
            print(", ".join(f"{k}={v}" for k, v in row.items()), flush=True)
    path = os.path.join(args.out, f"{args.name}.csv")
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(results[0].keys()))
        w.writeheader()
        w.writerows(results)
    rates = [r["msamples_per_s"] for r in results]
    print(f"median {statistics.median(rates):.1f} M samples/s/core, worst {min(rates):.1f}; wrote {path}")


if __name__ == "__main__":
    main()
