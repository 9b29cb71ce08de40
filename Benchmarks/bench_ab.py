#!/usr/bin/env python3
# SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
# SPDX-License-Identifier: BSD-3-Clause
"""Same-run A/B of two builds of the renderer: instruction counts and wall time per scene.

    xvfb-run -a python3 Benchmarks/bench_ab.py --a BUILD_A --b BUILD_B [--label-a old --label-b new]
        [--size 256] [--random 4] [--repeats 5] [--out Benchmarks/results] [--name ab]
        [--datasets neghip,cthead] [--seeds -1,16]

For each scene — the curated transfer function of each of --datasets (neghip and CT head,
shaded, by default) and --random seeded random ones (Scripts/parc_datasets.py:
random_transfer_function) on each of them, or exactly --seeds (-1: the curated one) — both builds
render the same frames in separate processes:
- instructions per camera-only frame: the whole process under `valgrind --tool=callgrind` with
  12 frames minus the same with 2 frames, over 10 (start-up, loading and the first frame's
  classification cancel out; the SMP worker threads are counted too), repeatable to the
  instruction whatever the machine's load;
- wall time: --repeats alternating A, B runs of 10 frames each, the median frame of each run,
  then the median over runs (A and B see the same load because they alternate).
Writes <out>/<name>.csv (one row per scene) and prints the ratios B/A."""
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
import json, os, sys, time
sys.path.insert(0, os.path.join(%(root)r, "Scripts"))
from parc_datasets import load_image, scene_property
from vtkmodules.vtkRenderingCore import vtkRenderer, vtkRenderWindow, vtkVolume
import vtkmodules.vtkRenderingOpenGL2
import vtkparc
scene = json.loads(sys.argv[1])
image = load_image(scene["dataset"], os.path.join(%(root)r, "Data"))
prop = scene_property(scene["dataset"], scene["seed"], image.GetPointData().GetScalars().GetRange())
mapper = vtkparc.vtkParallelRayCastMapper()
mapper.SetController(None)
mapper.SetInputData(image)
volume = vtkVolume(); volume.SetMapper(mapper); volume.SetProperty(prop)
ren = vtkRenderer(); ren.AddVolume(volume)
rw = vtkRenderWindow(); rw.SetSize(scene["size"], scene["size"]); rw.SetOffScreenRendering(1); rw.AddRenderer(ren)
cam = ren.GetActiveCamera(); ren.ResetCamera(); cam.Azimuth(30); cam.Elevation(20); ren.ResetCameraClippingRange()
times = []
for k in range(scene["frames"]):
    cam.Azimuth(36)
    t = time.perf_counter(); rw.Render(); times.append(time.perf_counter() - t)
print("SAMPLES", mapper.GetNumberOfSamples())
print("FRAMES_MS", json.dumps([1e3 * t for t in times]))
'''


def run(build, scene, callgrind=False):
    env = bench_common.environment(build, threads=1 if callgrind else None)
    root = os.path.dirname(HERE)
    with tempfile.TemporaryDirectory() as tmp:
        script = os.path.join(tmp, "render.py")
        with open(script, "w") as f:
            f.write(RENDER % {"root": root})
        cmd = ["/usr/bin/python3", script, json.dumps(scene)]
        out_file = os.path.join(tmp, "callgrind.out")
        if callgrind:
            cmd = ["valgrind", "--tool=callgrind", f"--callgrind-out-file={out_file}"] + cmd
        p = subprocess.run(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        if p.returncode != 0:
            raise RuntimeError(f"{build}: {scene}: {p.stdout[-2000:]}")
        frames = json.loads(re.search(r"FRAMES_MS (.*)", p.stdout).group(1))
        samples = int(re.search(r"SAMPLES (\d+)", p.stdout).group(1))
        instructions = None
        if callgrind:
            with open(out_file) as f:
                for line in f:
                    if line.startswith(("summary:", "totals:")):
                        instructions = int(line.split()[1])
        return frames, samples, instructions


def main():
    p = bench_common.parser(__doc__)
    p.add_argument("--a", required=True, help="build folder A")
    p.add_argument("--b", required=True, help="build folder B")
    p.add_argument("--label-a", default="A")
    p.add_argument("--label-b", default="B")
    p.add_argument("--size", type=int, default=256)
    p.add_argument("--random", type=int, default=4, help="random transfer functions per dataset")
    p.add_argument("--datasets", default="neghip,cthead")
    p.add_argument("--seeds", default="", help="comma-separated seeds instead of --random (-1: curated)")
    p.add_argument("--name", default="ab")
    p.add_argument("--callgrind-size", type=int, default=128, help="image size of the instruction counts")
    bench_common.add_repeats(p, 5)
    args = p.parse_args()
    out = args.out or os.path.join(HERE, "results")
    os.makedirs(out, exist_ok=True)
    scenes = []
    for dataset in args.datasets.split(","):
        if args.seeds:
            scenes += [{"dataset": dataset, "seed": int(k)} for k in args.seeds.split(",")]
            continue
        scenes.append({"dataset": dataset, "seed": -1})
        scenes += [{"dataset": dataset, "seed": 100 + k} for k in range(args.random)]
    rows = []
    for scene in scenes:
        scene = dict(scene, size=args.size)
        counts = {}
        for label, build in ((args.label_a, args.a), (args.label_b, args.b)):
            small = dict(scene, size=args.callgrind_size)
            _, samples, few = run(build, dict(small, frames=2), callgrind=True)
            _, _, many = run(build, dict(small, frames=12), callgrind=True)
            counts[label] = ((many - few) / 10, samples)
        walls = {args.label_a: [], args.label_b: []}
        for r in range(args.repeats):
            for label, build in ((args.label_a, args.a), (args.label_b, args.b)):
                frames, _, _ = run(build, dict(scene, frames=10))
                walls[label].append(statistics.median(frames[1:]))
        wa, wb = statistics.median(walls[args.label_a]), statistics.median(walls[args.label_b])
        ia, ib = counts[args.label_a][0], counts[args.label_b][0]
        name = scene["dataset"] + ("" if scene["seed"] < 0 else f"-random{scene['seed']}")
        rows.append([name, ia, ib, ib / ia, counts[args.label_a][1], counts[args.label_b][1], wa, wb, wb / wa])
        print(f"{name:>18}: instructions {args.label_a} {ia / 1e6:.1f}M {args.label_b} {ib / 1e6:.1f}M "
              f"(x{ib / ia:.4f}); frame {args.label_a} {wa:.1f} ms {args.label_b} {wb:.1f} ms (x{wb / wa:.3f})",
              flush=True)
    path = os.path.join(out, f"{args.name}.csv")
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["scene", f"frame_instructions_{args.label_a}", f"frame_instructions_{args.label_b}",
                    "instruction_ratio",
                    f"samples_{args.label_a}", f"samples_{args.label_b}", f"frame_ms_{args.label_a}",
                    f"frame_ms_{args.label_b}", "time_ratio"])
        w.writerows(rows)
    ratios = [r[3] for r in rows]
    times = [r[8] for r in rows]
    print(f"instruction ratio {args.label_b}/{args.label_a}: median {statistics.median(ratios):.4f}, "
          f"range {min(ratios):.4f}-{max(ratios):.4f}; time ratio median {statistics.median(times):.3f}, "
          f"range {min(times):.3f}-{max(times):.3f}")
    print("wrote", path)


if __name__ == "__main__":
    main()
