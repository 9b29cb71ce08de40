# SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
# SPDX-License-Identifier: BSD-3-Clause
"""OpenVDB input: what a narrow-band sphere shell in a 2048^3 index box costs through
vtkPARCOpenVDBReader, and the same shell at 256^3 rendered through the dense (per-slab) path.

    python3 Benchmarks/bench_vdb.py [--build build] [--out Benchmarks/results] [--work /tmp/vdb]

Every measurement runs in a fresh child process, so its peak resident memory (ru_maxrss) is its
own; "baseline" is a child that only imports vtkparc and VTK's rendering (what every figure
includes). 2048^3:
  info        reader.UpdateInformation(): grid list, transform, metadata, topology (lazily)
  sparse      ComputeSparseCubeRanges(level 7) from the tree: cube ranges without densifying
  slab-k      UpdateExtent of one z slab of k index planes (clip-on-read + densify): what one
              rank of the dense path holds; the whole box dense is 32 GiB of float, more than
              this machine has, so the dense path over 2048^3 does not fit on 1 or 4 ranks
256^3 (the dense comparison):
  render-N    the mapper on the reader's output at 512^2 on N ranks (each reads its slab):
              load (first frame from ResetCamera on, reading included) and median frame time of
              the next frames;
              dense (SparseOutput off) on 1 and 4 ranks, sparse on 1 and 4 ranks
2048^3 sparse: render-1 and render-4 through the bricks (PARC level 8); under MPI each rank's
              reader clips on read to its slab and ghost layer and builds only its bricks;
              render-1 unshaded too (bricks without an apron).
Per rank (render rows): peak resident memory, the reader's executions and their seconds (a
re-balance that moves a rank's slab reads it again), the sparse volume's MiB and bricks.
Writes vdb.csv (one row per measurement) and prints a table."""
import csv
import json
import os
import resource
import statistics
import subprocess
import sys
import time

import bench_common

HERE = os.path.dirname(os.path.abspath(__file__))


def rss_mib():
    """This process's peak resident memory (VmHWM): per address space, so unlike ru_maxrss it
    does not inherit the high-water mark of the parent that forked it."""
    with open("/proc/self/status") as fh:
        for line in fh:
            if line.startswith("VmHWM:"):
                return int(line.split()[1]) / 1024.0
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def shell_file(work, n):
    """A level-set sphere (half width 3 voxels: a 6-voxel band) filling an n^3 index box."""
    path = os.path.join(work, f"shell_{n}.vdb")
    if not os.path.exists(path):
        import pyopenvdb as vdb
        t = time.perf_counter()
        g = vdb.createLevelSetSphere(radius=0.49 * n, center=(n / 2, n / 2, n / 2), voxelSize=1.0, halfWidth=3.0)
        g.name = "shell"
        vdb.write(path, grids=[g])
        print(f"wrote {path}: {g.activeVoxelCount()} active voxels, {g.leafCount()} leaves, "
              f"{os.path.getsize(path) / 2**20:.0f} MiB, {time.perf_counter() - t:.1f} s", flush=True)
    return path


def worker(kind, path, arg):
    """One measurement in this (child) process; prints one JSON line."""
    t0 = time.perf_counter()
    import vtkparc
    from vtkmodules.vtkCommonDataModel import vtkPiecewiseFunction
    out = {"kind": kind, "file": os.path.basename(path)}
    if kind == "baseline":
        import vtkmodules.vtkRenderingOpenGL2  # noqa: F401
    elif kind == "info":
        r = vtkparc.vtkPARCOpenVDBReader()
        r.SetFileName(path)
        t = time.perf_counter()
        r.UpdateInformation()
        out.update(seconds=time.perf_counter() - t, active=r.GetActiveVoxelCount(), box=list(r.GetActiveBoundingBox()))
    elif kind == "sparse":
        r = vtkparc.vtkPARCOpenVDBReader()
        r.SetFileName(path)
        r.UpdateInformation()
        opacity = vtkPiecewiseFunction()  # the band's inside half visible, the background not
        for x, a in ((-3.0, 0.0), (-1.0, 0.6), (0.0, 0.0), (3.0, 0.0)):
            opacity.AddPoint(x, a)
        t = time.perf_counter()
        image = r.ComputeSparseCubeRanges(int(arg), opacity)
        from vtkmodules.util.numpy_support import vtk_to_numpy
        flags = vtk_to_numpy(image.GetPointData().GetArray("NonEmpty"))
        out.update(seconds=time.perf_counter() - t, level=int(arg), cubes=int(flags.size), nonempty=int(flags.sum()))
    elif kind == "slab":
        r = vtkparc.vtkPARCOpenVDBReader()
        r.SetFileName(path)
        r.UpdateInformation()
        b = list(r.GetActiveBoundingBox())
        mid = (b[4] + b[5]) // 2
        ext = b[:4] + [mid, mid + int(arg) - 1]
        t = time.perf_counter()
        r.UpdateExtent(ext)
        e = r.GetOutput().GetExtent()
        out.update(seconds=time.perf_counter() - t, planes=int(arg), samples=r.GetOutput().GetNumberOfPoints(),
                   extent=list(e))
    elif kind == "render":
        from mpi4py import MPI
        from vtkmodules.vtkParallelMPI import vtkMPIController
        from vtkmodules.vtkRenderingCore import vtkRenderer, vtkRenderWindow, vtkVolume
        import vtkmodules.vtkRenderingOpenGL2  # noqa: F401
        sys.path.insert(0, bench_common.SCRIPTS)
        from parc_datasets import volume_property_from
        controller = vtkMPIController()
        controller.Initialize()
        rank = controller.GetLocalProcessId()
        frames, mode, level, *shading = arg.split(",")
        shade = not shading or shading[0] != "unshaded"
        r = vtkparc.vtkPARCOpenVDBReader()
        r.SetFileName(path)
        r.SetSparseOutput(mode == "sparse")
        m = vtkparc.vtkParallelRayCastMapper()
        m.SetController(controller)
        m.SetPARCLevel(int(level))
        m.SetInputConnection(r.GetOutputPort())
        vol = vtkVolume()
        vol.SetMapper(m)
        vol.SetProperty(volume_property_from({"opacity": [(-3.0, 0.0), (-1.0, 0.6), (0.0, 0.0)],
                                              "color": [(-3.0, 0.9, 0.5, 0.2), (0.0, 1.0, 1.0, 0.8)],
                                              "shade": shade}))
        ren = vtkRenderer()
        ren.AddVolume(vol)
        rw = vtkRenderWindow()
        rw.SetSize(512, 512)
        rw.SetOffScreenRendering(1)
        rw.AddRenderer(ren)
        reads = []  # the reader's executions on this rank: (start, seconds)
        r.AddObserver("StartEvent", lambda o, e: reads.append([time.perf_counter(), None]))
        r.AddObserver("EndEvent", lambda o, e: reads[-1].__setitem__(1, time.perf_counter() - reads[-1][0]))
        times = []
        for k in range(int(frames)):
            # Timed from ResetCamera: serially its bounds update reads the input (the load).
            t = time.perf_counter()
            ren.ResetCamera()
            ren.GetActiveCamera().Azimuth(20 + 7 * k)
            ren.GetActiveCamera().Elevation(15)
            ren.ResetCameraClippingRange()
            rw.Render()
            times.append(time.perf_counter() - t)
        peaks = MPI.COMM_WORLD.gather(rss_mib(), root=0)
        sparse = vtkparc.vtkPARCSparseVolume.GetData(r.GetOutput())
        scalars = r.GetOutput().GetPointData().GetScalars()
        held = MPI.COMM_WORLD.gather(scalars.GetNumberOfTuples() if scalars else 0, root=0)
        mine = {"reads": len(reads), "read_s": round(sum(x[1] or 0 for x in reads), 2),
                "sparse_mib": round(sparse.GetMemoryBytes() / 2**20, 1) if sparse else 0,
                "bricks": sparse.GetNumberOfBricks() if sparse else 0,
                "extent": list(r.GetOutput().GetExtent())}
        ranks_info = MPI.COMM_WORLD.gather(mine, root=0)
        if sparse:
            out.update(sparse_mib=round(sparse.GetMemoryBytes() / 2**20, 1), bricks=sparse.GetNumberOfBricks(),
                       brick_cubes=sparse.GetNumberOfCubes(), brick_cube_size=sparse.GetBrickCubeSize(0))
        out.update(mode="sparse" if sparse else "dense", parc_level=int(level), shade=shade,
                   brick_apron=sparse.GetBrickApron() if sparse else None,
                   box_samples=r.GetOutput().GetNumberOfPoints(),
                   nonempty_cubes=m.GetNumberOfNonEmptyCubes(), samples=m.GetNumberOfSamples())
        if rank != 0:
            controller.Finalize(1)
            return
        out.update(ranks=controller.GetNumberOfProcesses(), load_seconds=times[0],
                   frame_seconds=statistics.median(times[1:]), frames=len(times) - 1,
                   rank_rss_mib=[round(p, 1) for p in peaks], rank_samples=held,
                   rank_reads=[x["reads"] for x in ranks_info], rank_read_seconds=[x["read_s"] for x in ranks_info],
                   rank_sparse_mib=[x["sparse_mib"] for x in ranks_info],
                   rank_bricks=[x["bricks"] for x in ranks_info],
                   rank_z=[x["extent"][4:6] for x in ranks_info])
        controller.Finalize(1)
    out["rss_mib"] = round(rss_mib(), 1)
    out["process_seconds"] = time.perf_counter() - t0
    print("RESULT " + json.dumps(out), flush=True)


def run(cmd, env):
    p = subprocess.run(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    for line in p.stdout.splitlines():
        if line.startswith("RESULT "):
            return json.loads(line[7:])
    raise RuntimeError(f"{cmd} failed ({p.returncode}):\n{p.stdout[-3000:]}")


def main():
    p = bench_common.parser(__doc__)
    p.add_argument("--work", default="/tmp/vtkparc-bench-vdb", help="where the .vdb files go (large)")
    p.add_argument("--big", type=int, default=2048)
    p.add_argument("--small", type=int, default=256)
    args = p.parse_args()
    os.makedirs(args.work, exist_ok=True)
    os.makedirs(args.out, exist_ok=True)
    env = bench_common.environment(args.build)
    me = os.path.abspath(__file__)
    py = [sys.executable, me, "--worker"]
    # The files are written by a child too: this process stays small.
    for n in (args.big, args.small):
        subprocess.run([sys.executable, "-c", f"import sys; sys.path.insert(0, {HERE!r}); import bench_vdb; "
                        f"bench_vdb.shell_file({args.work!r}, {n})"], env=env, check=True)
    big, small = shell_file(args.work, args.big), shell_file(args.work, args.small)
    rows = [run(py + ["baseline", small, "0"], env)]
    rows.append(run(py + ["info", big, "0"], env))
    rows.append(run(py + ["sparse", big, "7"], env))
    for planes in (8, 32):
        rows.append(run(py + ["slab", big, str(planes)], env))
    rows.append(run(py + ["info", small, "0"], env))
    rows.append(run(py + ["sparse", small, "5"], env))
    # The dense path (per-slab dense samples) and the sparse path (bricks of each rank's slab),
    # 1 and 4 ranks, on the same 256^3 shell.
    for ranks, mode in ((1, "dense"), (4, "dense"), (1, "sparse"), (4, "sparse")):
        rows.append(run(bench_common.XVFB + bench_common.mpirun(ranks) + py
                        + ["render", small, f"6,{mode},-1"], env))
    # 2048^3 sparse on one rank, cubes of 8 (level 8; the automatic level's cubes of 4 would
    # make 127M cube ranges, 2 GB of doubles each in the reader and the mapper).
    # 4 ranks: each holds the bricks of its slab and ghost layer only.
    for ranks in (1, 4):
        rows.append(run(bench_common.XVFB + bench_common.mpirun(ranks) + py + ["render", big, "4,sparse,8"], env))
    # Unshaded: no gradients, so bricks without an apron ((c + 1)^3 floats, not (c + 3)^3).
    rows.append(run(bench_common.XVFB + bench_common.mpirun(1) + py + ["render", big, "4,sparse,8,unshaded"], env))
    keys = sorted({k for r in rows for k in r})
    with open(os.path.join(args.out, "vdb.csv"), "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=keys)
        w.writeheader()
        for r in rows:
            w.writerow({k: json.dumps(v) if isinstance(v, list) else v for k, v in r.items()})
    for r in rows:
        print(json.dumps(r), flush=True)


if __name__ == "__main__":
    if len(sys.argv) > 1 and sys.argv[1] == "--worker":
        worker(*sys.argv[2:5])
    else:
        main()
