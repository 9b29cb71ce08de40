#!/usr/bin/env python3
# SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
# SPDX-License-Identifier: BSD-3-Clause
"""The three forms of the shading gradients on 16-bit data: speed, memory and error.

    xvfb-run -a -s "-noreset -screen 0 1280x1024x24" \\
      python3 Benchmarks/bench_gradient_store.py [--build build] [--out Benchmarks/results]
          [--size 256] [--random 26] [--repeats 2] [--no-reference]

CT head (16-bit), its curated transfer function and the shaded ones among seeded random
transfer functions 0..--random-1 (Scripts/parc_datasets.py), one view each, one rank and ONE
thread, sample distance 0.5 voxels. Per scene, in one process with the three forms
alternating (--repeats rounds of 3 frames each, medians): MaximumGradientMemory 1024 (3 floats
per voxel), 50 MB (the whole volume's 89 MB of floats do not fit and its 30 MB of packed words
do: one word per voxel, the three differences sharing an exponent) and 0 (gradients computed
at the samples); casting ms, gradient bytes per voxel, the packed picture's RMSE and largest
difference from the float one (float RGBA, in 1/255), whether the samples' gradients give the
float store's bits, and each form's RMSE against the reference integrator. Writes
<out>/gradient_store.csv."""
import csv
import os
import statistics

import bench_common

FORMS = (("floats", 1024.0), ("packed", 50.0), ("at-samples", 0.0))


def main():
    p = bench_common.parser(__doc__)
    p.add_argument("--size", type=int, default=256)
    p.add_argument("--random", type=int, default=26)
    p.add_argument("--no-reference", action="store_true")
    bench_common.add_repeats(p, 2)
    args = p.parse_args()
    os.environ["VTK_SMP_MAX_THREADS"] = "1"
    bench_common.setup_sys_path(args.build)
    import numpy as np
    from parc_datasets import load_image, offscreen_scene, scene_property
    from vtkmodules.util.numpy_support import vtk_to_numpy
    import vtkparc

    image = load_image("cthead", bench_common.DATA)
    scalar_range = image.GetPointData().GetScalars().GetRange()
    voxels = image.GetNumberOfPoints()
    rows = []
    for seed in [-1] + list(range(args.random)):
        prop = scene_property("cthead", seed, scalar_range)
        if not prop.GetShade():
            continue
        mapper = vtkparc.vtkParallelRayCastMapper()
        mapper.SetController(None)
        mapper.SetInputData(image)
        mapper.SetSampleDistance(0.5 * min(image.GetSpacing()))
        ren, rw = offscreen_scene(mapper, prop, args.size, args.size)
        cam = ren.GetActiveCamera()
        cam.SetPosition(0, -1, 0)
        cam.SetFocalPoint(0, 0, 0)
        cam.SetViewUp(0, 0, 1)
        ren.ResetCamera(image.GetBounds())
        cam.Azimuth(15 + 40 * (seed % 4))
        cam.Elevation(20)
        cam.OrthogonalizeViewUp()
        cam.Zoom(1.3)
        ren.ResetCameraClippingRange()

        def rgba():
            a = mapper.GetLastImage().GetPointData().GetArray("RGBA")
            return vtk_to_numpy(a).astype(np.float64).copy()

        times = {name: [] for name, _ in FORMS}
        pictures, memory = {}, {}
        for _ in range(args.repeats):
            for name, limit in FORMS:
                mapper.SetMaximumGradientMemory(limit)
                rw.Render()
                memory[name] = mapper.GetGradientMemory()
                for _ in range(3):
                    rw.Render()
                    times[name].append(mapper.GetCastingTime())
                pictures[name] = rgba()
        row = {"scene": "curated" if seed < 0 else f"random {seed}"}
        for name, _ in FORMS:
            row[f"{name}_cast_ms"] = round(statistics.median(times[name]), 2)
            row[f"{name}_bytes_per_voxel"] = round(memory[name] / voxels, 3)
        d = pictures["packed"] - pictures["floats"]
        row["packed_vs_floats_rmse"] = round(float(np.sqrt((d ** 2).mean()) * 255), 4)
        row["packed_vs_floats_max"] = round(float(np.abs(d).max() * 255), 3)
        row["at_samples_bits_equal_floats"] = bool(np.array_equal(pictures["at-samples"], pictures["floats"]))
        if not args.no_reference:
            mapper.SetMaximumGradientMemory(1024)
            mapper.SetUseReferenceIntegrator(True)
            rw.Render()
            ref = rgba()
            mapper.SetUseReferenceIntegrator(False)
            for name in ("floats", "packed"):
                e = pictures[name] - ref
                row[f"{name}_vs_reference_rmse"] = round(float(np.sqrt((e ** 2).mean()) * 255), 4)
        print(row, flush=True)
        rows.append(row)
    os.makedirs(args.out, exist_ok=True)
    path = os.path.join(args.out, "gradient_store.csv")
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    ratio = [r["packed_cast_ms"] / r["floats_cast_ms"] for r in rows]
    faster = [r["at-samples_cast_ms"] / r["packed_cast_ms"] for r in rows]
    print(f"{len(rows)} shaded scenes: packed / floats casting time median {statistics.median(ratio):.3f} "
          f"({min(ratio):.3f}-{max(ratio):.3f}); at the samples / packed {statistics.median(faster):.3f} "
          f"({min(faster):.3f}-{max(faster):.3f}); wrote {path}")


if __name__ == "__main__":
    main()
