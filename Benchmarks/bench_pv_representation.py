# SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
# SPDX-License-Identifier: BSD-3-Clause
"""ParaView's default "Volume" representation vs "PARC Ray Cast" in pvbatch, 1, 2 and 4 ranks.

    xvfb-run -a -s "-noreset -screen 0 1280x1024x24" \\
      python3 Benchmarks/bench_pv_representation.py --build build [--dataset hydrogen] [--size 256]

The same data (written once as .vti, which each rank reads its own extent of), camera orbit,
transfer function (the dataset's curated one from Scripts/parc_datasets.py, ParaView's colour
map in RGB space, not discretised, scalar opacity unit distance 1), background and lights (the
renderer's headlight, no light kit) for every run. Each run is one `mpirun -np N pvbatch` of
this file with --child: a warm-up frame, then `Render` timed per frame over an orbit of
--frames views (median and the whole list), then screenshots of --error-views of the views.

Representations: "Volume" (ParaView's default: vtkSmartVolumeMapper, GPU ray casting, here on
llvmpipe), "PARC Ray Cast" with ParallelMode "PARC Slabs" (each rank reads its balanced slab,
the mapper composites) and with "ParaView Pieces" (ParaView's pieces and compositing).

Error: RMSE (1/255, RGB) of each screenshot against the reference integrator's float image
(vtkParallelRayCastMapper.UseReferenceIntegrator: double precision, exact transfer functions,
1/16-voxel steps, one ray through each pixel's centre, as OpenGL samples a pixel) of the same
view composited over the background in floating point, i.e. the picture before any 8-bit
display path; serial, in this process. Over the whole image (median_rmse_255: the background's
own rounding, 0.43/255 for this one, is in every representation's figure) and over the pixels
the volume covers (median_volume_rmse_255: reference alpha >= 1/255). For PARC Ray Cast where
rank 0 holds the whole float image (1 rank, PARC Slabs) also the RMSE of that image composited
the same way ("ray" RMSE: the rays, before the display and ParaView's compositing). --keep DIR
keeps the screenshots, float images and references (.npy) for a closer look.

Writes results/pv_representation.csv (one row per representation and rank count) and
results/pv_representation.png (time per frame and RMSE against ranks). The speed-up in the
summary is the ratio of medians measured in this one run."""
import csv
import json
import math
import os
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import bench_common  # noqa: E402

BACKGROUND = (0.1, 0.1, 0.15)
REPRESENTATIONS = (("Volume", None), ("PARC Ray Cast", "PARC Slabs"), ("PARC Ray Cast", "ParaView Pieces"))


def orbit_camera(k, frames, dims, spacing):
    """(position, focal point, view up, view angle) of orbit view k of `frames`: the orbit of
    Benchmarks/pv_volume_orbit.py (2.5 radii away, 20 degrees up, starting at 20 degrees)."""
    centre = [0.5 * (d - 1) * s for d, s in zip(dims, spacing)]
    radius = 1.2 * max((d - 1) * s for d, s in zip(dims, spacing))
    azimuth = math.radians(360.0 * k / frames + 20.0)
    elevation = math.radians(20.0)
    dist = 2.5 * radius
    # Start on -y, azimuth about z (view up), then elevate towards +z.
    x = dist * math.cos(elevation) * math.sin(azimuth)
    y = -dist * math.cos(elevation) * math.cos(azimuth)
    z = dist * math.sin(elevation)
    position = (centre[0] + x, centre[1] + y, centre[2] + z)
    return position, tuple(centre), (0.0, 0.0, 1.0), 30.0


def child(args):
    """Under pvbatch: one representation, one rank count; prints a JSON line."""
    import paraview.simple as pvs
    from paraview import servermanager as sm
    from parc_datasets import DATASETS
    pvs.LoadPlugin(args.plugin, remote=False, ns=globals())
    pvs._DisableFirstRenderCameraReset()
    ds = DATASETS[args.dataset]
    ranks = sm.vtkProcessModule.GetProcessModule().GetNumberOfLocalPartitions()
    reader = pvs.XMLImageDataReader(FileName=[args.vti])
    view = pvs.CreateView("RenderView")
    view.ViewSize = [args.size, args.size]
    view.OrientationAxesVisibility = 0
    view.UseColorPaletteForBackground = 0
    view.Background = list(BACKGROUND)
    view.UseLight = 0
    display = pvs.Show(reader, view)
    display.SetRepresentationType(args.representation)
    if args.mode:
        display.ParallelMode = args.mode
    display.ScalarOpacityUnitDistance = 1.0
    pvs.ColorBy(display, ("POINTS", args.dataset))
    lut = pvs.GetColorTransferFunction(args.dataset)
    otf = pvs.GetOpacityTransferFunction(args.dataset)
    lut.AutomaticRescaleRangeMode = "Never"
    lut.ColorSpace = "RGB"
    lut.Discretize = 0
    lut.RGBPoints = [v for node in ds.color for v in node]
    otf.Points = [v for x, a in ds.opacity for v in (x, a, 0.5, 0.0)]
    display.Shade = 1 if ds.shade else 0
    display.Ambient, display.Diffuse, display.Specular, display.SpecularPower = 0.2, 0.8, 0.3, 20.0

    def look(k):
        position, focal, up, angle = orbit_camera(k, args.frames, ds.dims, ds.spacing)
        view.CameraPosition, view.CameraFocalPoint = list(position), list(focal)
        view.CameraViewUp, view.CameraViewAngle = list(up), angle
        view.CameraParallelProjection = 0

    look(0)
    pvs.Render(view)  # warm-up: reads, balance, classification, shader compilation
    times = []
    for k in range(args.frames):
        look(k)
        t = time.perf_counter()
        pvs.Render(view)
        times.append(1e3 * (time.perf_counter() - t))
    shots = {}
    for k in error_views(args.frames, args.error_views):
        look(k)
        path = os.path.join(args.shots, f"{args.tag}_view{k}.png")
        pvs.SaveScreenshot(path, view, ImageResolution=[args.size, args.size], TransparentBackground=0)
        shots[k] = path
        if args.representation == "PARC Ray Cast" and (ranks == 1 or args.mode == "PARC Slabs"):
            # Rank 0's mapper holds the whole float picture: the rays before the display path.
            import numpy as np
            from vtkmodules.util.numpy_support import vtk_to_numpy
            import vtkparc  # noqa: F401  wraps the mapper
            mapper = display.GetClientSideObject().GetActiveRepresentation().GetActor().GetMapper()
            out = mapper.GetLastImage()
            w, h, _ = out.GetDimensions()
            rgba = vtk_to_numpy(out.GetPointData().GetArray("RGBA")).reshape(h, w, 4)
            np.save(path + ".npy", over_background(rgba))
    print("RESULT " + json.dumps(dict(ranks=ranks, ms=times, shots=shots)), flush=True)


def over_background(rgba):
    """Premultiplied float RGBA (H, W, 4) over the background, in floating point, 0..255 RGB."""
    import numpy as np
    rgba = rgba.astype(float)
    return np.clip(255.0 * (rgba[:, :, :3] + (1.0 - rgba[:, :, 3:4]) * np.array(BACKGROUND)), 0, 255)


def error_views(frames, count):
    """Which orbit views get a screenshot and an error: `count` spread over the orbit."""
    return sorted({int(round(i * frames / count)) % frames for i in range(count)})


def reference(args, image, k):
    """The reference integrator's float picture of view k over the background, 0..255 RGB."""
    import numpy as np
    from parc_datasets import DATASETS, volume_property
    from vtkmodules.vtkRenderingCore import vtkRenderer, vtkRenderWindow, vtkVolume
    import vtkmodules.vtkRenderingOpenGL2  # noqa: F401
    from vtkmodules.util.numpy_support import vtk_to_numpy
    import vtkparc
    ds = DATASETS[args.dataset]
    mapper = vtkparc.vtkParallelRayCastMapper()
    mapper.SetController(None)
    mapper.SetInputData(image)
    mapper.UseReferenceIntegratorOn()
    volume = vtkVolume()
    volume.SetMapper(mapper)
    volume.SetProperty(volume_property(args.dataset))
    ren = vtkRenderer()
    ren.AddVolume(volume)
    ren.SetBackground(*BACKGROUND)
    rw = vtkRenderWindow()
    rw.SetSize(args.size, args.size)
    rw.SetOffScreenRendering(1)
    rw.AddRenderer(ren)
    position, focal, up, angle = orbit_camera(k, args.frames, ds.dims, ds.spacing)
    cam = ren.GetActiveCamera()
    cam.SetPosition(*position)
    cam.SetFocalPoint(*focal)
    cam.SetViewUp(*up)
    cam.SetViewAngle(angle)
    ren.ResetCameraClippingRange()
    rw.Render()
    out = mapper.GetLastImage()
    w, h, _ = out.GetDimensions()
    rgba = vtk_to_numpy(out.GetPointData().GetArray("RGBA")).reshape(h, w, 4)
    return over_background(rgba), rgba[:, :, 3] >= 1.0 / 255


def load_png(path):
    import numpy as np
    from vtkmodules.vtkIOImage import vtkPNGReader
    from vtkmodules.util.numpy_support import vtk_to_numpy
    r = vtkPNGReader()
    r.SetFileName(path)
    r.Update()
    w, h, _ = r.GetOutput().GetDimensions()
    return vtk_to_numpy(r.GetOutput().GetPointData().GetScalars()).reshape(h, w, -1)[:, :, :3].astype(float)


def main():
    p = bench_common.parser(__doc__)
    p.add_argument("--dataset", default="hydrogen")
    p.add_argument("--size", type=int, default=256)
    p.add_argument("--frames", type=int, default=12)
    p.add_argument("--error-views", type=int, default=3)
    p.add_argument("--ranks", default="1,2,4")
    p.add_argument("--timeout", type=int, default=900)
    p.add_argument("--keep", help="directory to keep screenshots, float images and references in")
    # --child: the pvbatch side
    p.add_argument("--child", action="store_true")
    for opt in ("plugin", "vti", "representation", "mode", "shots", "tag"):
        p.add_argument("--" + opt)
    args = p.parse_args()
    if args.child:
        sys.path.insert(0, bench_common.SCRIPTS)
        return child(args)

    bench_common.setup_sys_path(args.build)
    import numpy as np
    from parc_datasets import load_image
    from vtkmodules.vtkIOXML import vtkXMLImageDataWriter
    plugin = os.path.join(args.build, "lib", "paraview-plugins", "PARCPlugin", "PARCPlugin.so")
    env = bench_common.environment(args.build, threads=1)
    env["LP_NUM_THREADS"] = "1"  # llvmpipe too: one core per rank for every representation
    env["PYTHONPATH"] = os.pathsep.join([env["PYTHONPATH"], bench_common.SCRIPTS])
    os.makedirs(args.out, exist_ok=True)
    with tempfile.TemporaryDirectory() as scratch:
        tmp = os.path.abspath(args.keep) if args.keep else scratch
        os.makedirs(tmp, exist_ok=True)
        image = load_image(args.dataset, bench_common.DATA)
        vti = os.path.join(tmp, f"{args.dataset}.vti")
        writer = vtkXMLImageDataWriter()
        writer.SetInputData(image)
        writer.SetFileName(vti)
        writer.Write()
        runs = []
        for n in [int(r) for r in args.ranks.split(",")]:
            for rep, mode in REPRESENTATIONS:
                tag = f"{rep}_{mode}_{n}".replace(" ", "")
                cmd = bench_common.mpirun(n) + ["pvbatch", os.path.abspath(__file__), "--child",
                                               "--plugin", plugin, "--vti", vti, "--representation", rep,
                                               "--shots", tmp, "--tag", tag, "--dataset", args.dataset,
                                               "--size", str(args.size), "--frames", str(args.frames),
                                               "--error-views", str(args.error_views)] + \
                    (["--mode", mode] if mode else [])
                t0 = time.perf_counter()
                proc = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=args.timeout)
                line = next((l for l in proc.stdout.splitlines() if l.startswith("RESULT ")), None)
                if line is None:
                    print(proc.stdout[-3000:], proc.stderr[-3000:])
                    sys.exit(f"{tag}: no result (exit {proc.returncode})")
                result = json.loads(line[len("RESULT "):])
                result.update(representation=rep, mode=mode or "", ranks=n)
                runs.append(result)
                print(f"{rep:14s} {mode or '':16s} N={n}: median {statistics.median(result['ms']):8.1f} ms/frame "
                      f"({time.perf_counter() - t0:.0f} s run)", flush=True)
        # Errors against the reference integrator, one reference per error view.
        refs, covered = {}, {}
        for k in error_views(args.frames, args.error_views):
            t0 = time.perf_counter()
            refs[k], covered[k] = reference(args, image, k)
            if args.keep:
                np.save(os.path.join(tmp, f"reference_view{k}.npy"), refs[k])
                np.save(os.path.join(tmp, f"reference_covered_view{k}.npy"), covered[k])
            print(f"reference view {k}: {time.perf_counter() - t0:.0f} s", flush=True)
        rows = []
        for r in runs:
            rmse = [math.sqrt(float(np.mean((load_png(path) - refs[int(k)]) ** 2))) for k, path in r["shots"].items()]
            volume_rmse = [math.sqrt(float(np.mean((load_png(path) - refs[int(k)])[covered[int(k)]] ** 2)))
                           for k, path in r["shots"].items()]
            rays = [math.sqrt(float(np.mean((np.load(path + ".npy") - refs[int(k)]) ** 2)))
                    for k, path in r["shots"].items() if os.path.exists(path + ".npy")]
            rows.append(dict(dataset=args.dataset, size=args.size, representation=r["representation"], mode=r["mode"],
                             ranks=r["ranks"], median_ms=statistics.median(r["ms"]), min_ms=min(r["ms"]),
                             max_ms=max(r["ms"]), frames=len(r["ms"]), median_rmse_255=statistics.median(rmse),
                             max_rmse_255=max(rmse), median_volume_rmse_255=statistics.median(volume_rmse),
                             median_ray_rmse_255=statistics.median(rays) if rays else "",
                             ms_per_frame=" ".join(f"{t:.1f}" for t in r["ms"])))
    base = {row["ranks"]: row["median_ms"] for row in rows if row["representation"] == "Volume"}
    for row in rows:
        row["speedup_vs_volume"] = base[row["ranks"]] / row["median_ms"]
    path = os.path.join(args.out, "pv_representation.csv")
    with open(path, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
    for row in rows:
        print(f"{row['representation']:14s} {row['mode']:16s} N={row['ranks']}: {row['median_ms']:8.1f} ms/frame "
              f"(x{row['speedup_vs_volume']:.2f} vs Volume)  RMSE {row['median_rmse_255']:.3f}/255 "
              f"(max {row['max_rmse_255']:.3f}, volume pixels {row['median_volume_rmse_255']:.3f})" +
              (f", rays {row['median_ray_rmse_255']:.3f}/255" if row["median_ray_rmse_255"] != "" else ""))
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 4))
        for rep, mode in REPRESENTATIONS:
            sel = [r for r in rows if r["representation"] == rep and r["mode"] == (mode or "")]
            label = rep + (f" ({mode})" if mode else "")
            line, = a1.plot([r["ranks"] for r in sel], [r["median_ms"] for r in sel], "o-", label=label)
            a2.plot([r["ranks"] for r in sel], [r["median_rmse_255"] for r in sel], "o-", color=line.get_color(),
                    label=label + ", whole image")
            a2.plot([r["ranks"] for r in sel], [r["median_volume_rmse_255"] for r in sel], "s--",
                    color=line.get_color(), label=label + ", volume pixels")
        a1.set_xlabel("ranks (pvbatch under mpirun)")
        a1.set_ylabel("median ms per frame over the orbit")
        a1.set_yscale("log")
        a2.set_xlabel("ranks")
        a2.set_ylabel("median RMSE vs reference integrator (of 255)")
        a1.legend(fontsize=8)
        a2.legend(fontsize=6)
        fig.suptitle(f"{args.dataset}, {args.size}², {args.frames}-view orbit")
        fig.tight_layout()
        fig.savefig(os.path.join(args.out, "pv_representation.png"), dpi=100)
    except ImportError:
        pass
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
