#!/usr/bin/env python3
# SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
# SPDX-License-Identifier: BSD-3-Clause
"""The frame after a transfer-function edit, two builds in the same run.

    xvfb-run -a -s "-noreset -screen 0 1280x1024x24" \\
      python3 Benchmarks/bench_tf_edit.py --a BUILD_A --b BUILD_B [--label-a old --label-b new]
                                          [--size 512] [--random 4] [--repeats 3] [--out Benchmarks/results]

Editing a transfer function (a user dragging a node in ParaView's editor) reclassifies the
cubes and rebuilds the cell mask before the next cast, so that frame costs more than a frame
that only moves the camera. Per scene (the curated transfer function and --random seeded random
ones, Scripts/parc_datasets.py, of neghip, CT head, engine and hydrogen), each build renders in
a process of its own, 2 threads: the first frame, then 5 frames that each move one opacity node
slightly (every one reclassifies), then 5 still frames. --repeats alternating A, B processes;
per build the median edit frame and still frame over its runs. Writes <out>/tf_edit.csv (one row
per scene) and prints the ratios B/A (below 1: B is faster)."""
import argparse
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

RENDER = r'''
import json, os, statistics, sys, time
sys.path.insert(0, os.path.join(%(root)r, "Scripts"))
from parc_datasets import load_image, scene_property
from vtkmodules.vtkRenderingCore import vtkRenderer, vtkRenderWindow, vtkVolume
import vtkmodules.vtkRenderingOpenGL2
import vtkparc
scene = json.loads(sys.argv[1])
image = load_image(scene["dataset"], os.path.join(%(root)r, "Data"))
lo, hi = image.GetPointData().GetScalars().GetRange()
prop = scene_property(scene["dataset"], scene["seed"], (lo, hi))
mapper = vtkparc.vtkParallelRayCastMapper()
mapper.SetController(None)
mapper.SetInputData(image)
mapper.SetSampleDistance(0.5 * min(image.GetSpacing()))
volume = vtkVolume(); volume.SetMapper(mapper); volume.SetProperty(prop)
ren = vtkRenderer(); ren.AddVolume(volume)
rw = vtkRenderWindow(); rw.SetSize(scene["size"], scene["size"]); rw.SetMultiSamples(0); rw.AddRenderer(ren)
cam = ren.GetActiveCamera(); ren.ResetCamera(); cam.Azimuth(30); cam.Elevation(20); ren.ResetCameraClippingRange()
rw.Render()
edits, still = [], []
opacity = prop.GetScalarOpacity()
for k in range(5):
    # A transparent node just above the range's bottom, moved a little each time: the
    # function's object changes (every table and the classification are rebuilt), the
    # picture barely does.
    opacity.AddPoint(lo + (hi - lo) * (0.001 + 0.0001 * k), 0.0)
    t = time.perf_counter(); rw.Render(); edits.append(1e3 * (time.perf_counter() - t))
for k in range(5):
    t = time.perf_counter(); rw.Render(); still.append(1e3 * (time.perf_counter() - t))
print("RESULT", json.dumps(dict(edit=statistics.median(edits), still=statistics.median(still))))
'''


def run(build, scene):
    env = bench_common.environment(build)
    env["VTK_SMP_BACKEND_IN_USE"] = "STDThread"
    env["VTK_SMP_MAX_THREADS"] = "2"
    with tempfile.TemporaryDirectory() as tmp:
        script = os.path.join(tmp, "render.py")
        with open(script, "w") as f:
            f.write(RENDER % {"root": os.path.dirname(HERE)})
        p = subprocess.run(["/usr/bin/python3", script, json.dumps(scene)], env=env,
                           stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        if p.returncode != 0:
            raise RuntimeError(f"{build}: {scene}: {p.stdout[-2000:]}")
        return json.loads(re.search(r"RESULT (.*)", p.stdout).group(1))


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--a", required=True, help="build folder A")
    p.add_argument("--b", required=True, help="build folder B")
    p.add_argument("--label-a", default="A")
    p.add_argument("--label-b", default="B")
    p.add_argument("--size", type=int, default=512)
    p.add_argument("--random", type=int, default=4, help="random transfer functions per dataset")
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--datasets", default="neghip,cthead,engine,hydrogen")
    p.add_argument("--out", default=os.path.join(HERE, "results"))
    args = p.parse_args()
    rows = []
    for name in args.datasets.split(","):
        for seed in [-1] + list(range(args.random)):
            scene = dict(dataset=name, seed=seed, size=args.size)
            runs = {args.label_a: [], args.label_b: []}
            for _ in range(args.repeats):  # alternating, so both see the same load
                runs[args.label_a].append(run(args.a, scene))
                runs[args.label_b].append(run(args.b, scene))
            row = dict(dataset=name, tf="curated" if seed < 0 else f"random {seed}")
            for label, results in runs.items():
                row[f"edit_ms_{label}"] = statistics.median(r["edit"] for r in results)
                row[f"still_ms_{label}"] = statistics.median(r["still"] for r in results)
            row["edit_ratio"] = row[f"edit_ms_{args.label_b}"] / row[f"edit_ms_{args.label_a}"]
            row["still_ratio"] = row[f"still_ms_{args.label_b}"] / row[f"still_ms_{args.label_a}"]
            rows.append(row)
            print(f"{name:9s} {row['tf']:9s} edit {row[f'edit_ms_{args.label_a}']:7.1f} -> "
                  f"{row[f'edit_ms_{args.label_b}']:7.1f} ms ({row['edit_ratio']:.2f}), still "
                  f"{row[f'still_ms_{args.label_a}']:7.1f} -> {row[f'still_ms_{args.label_b}']:7.1f} ms "
                  f"({row['still_ratio']:.2f})", flush=True)
    os.makedirs(args.out, exist_ok=True)
    path = os.path.join(args.out, "tf_edit.csv")
    with open(path, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{v:.4g}" if isinstance(v, float) else v) for k, v in r.items()})
    for ds in list(dict.fromkeys(r["dataset"] for r in rows)) + ["all"]:
        rs = [r for r in rows if ds in ("all", r["dataset"])]
        print(f"{ds:9s} edit frame {args.label_b}/{args.label_a} median "
              f"{statistics.median(r['edit_ratio'] for r in rs):.2f}, still "
              f"{statistics.median(r['still_ratio'] for r in rs):.2f}")
    print("wrote", path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
