# SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
# SPDX-License-Identifier: BSD-3-Clause
"""mpirun -np N python3 mpi_vdb_render_check.py <temp dir>

vtkParallelRayCastMapper on N ranks renders straight from vtkPARCOpenVDBReader, sparse: every
rank's reader answers the rank's piece request with the cube bricks of its slab plus ghost
layer only (clipped on read), never the whole grid and never dense samples. Rank 0's composited
image equals the serial (sparse) render of the whole grid in the same run (early termination
off: to 1e-5 per channel) on grids pyopenvdb writes here (a narrow-band level set whose inside
is an inactive tile, blobs with a constant active tile and a non-unit voxel size), several views
with seeded random transfer functions (parc_datasets; some shaded, one with gradient opacity),
a transfer function that makes the background visible, the dense path (SparseOutput off) once
(its slabs thinned to 8 per rank; a moved dense piece keeps its slices and reads the rest),
and the view-dependent cost model (slabs move with the camera: a sparse piece that moves is
read again). Checked on every rank, every case: its sparse volume covers its slab plus at most
one ghost sample, with cube ranges over its slab alone, it holds fewer bricks than the serial
volume and the ranks together under 3/4 of N times as many (a rank that read the whole grid
fails), and the sparse cases' non-empty cubes summed over the ranks are the serial count (a sparse
source keeps its cubes). Prints OK on rank 0."""
import os
import random
import sys

from mpi4py import MPI
import numpy as np
import pyopenvdb as vdb
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkCommonDataModel import vtkPiecewiseFunction
from vtkmodules.vtkParallelMPI import vtkMPIController
from vtkmodules.vtkRenderingCore import vtkRenderer, vtkRenderWindow, vtkVolume
import vtkmodules.vtkRenderingOpenGL2  # noqa: F401

import vtkparc

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..")
sys.path.insert(0, os.path.join(ROOT, "Scripts"))
from parc_datasets import random_transfer_function, volume_property_from  # noqa: E402
sys.path.insert(0, os.path.join(ROOT, "Testing", "Python"))
from parc_test_vdb import add_gaussian_blobs  # noqa: E402

comm = MPI.COMM_WORLD
controller = vtkMPIController()
controller.Initialize()
rank, size = controller.GetLocalProcessId(), controller.GetNumberOfProcesses()
path = os.path.join(os.path.abspath(sys.argv[1]), f"mpi_vdb_render_check_{size}.vdb")
# name: (world centre, scalar range of the random transfer functions, background)
GRIDS = {"shell": ((1.0, 2.0, -3.0), (-3.0, 3.0), 3.0),
         "blobs": ((0.0, 0.0, 0.0), (0.0, 1.6), 0.05)}
if rank == 0:
    sphere = vdb.createLevelSetSphere(radius=14.0, center=GRIDS["shell"][0], voxelSize=1.0,
                                      halfWidth=3.0)
    sphere.name = "shell"
    blobs = vdb.FloatGrid(GRIDS["blobs"][2])
    blobs.name = "blobs"
    blobs.fill((-18, -16, -14), (-9, -8, -3), 0.6, True)  # a constant active tile
    add_gaussian_blobs(blobs, random.Random(7), 4, 14, (2.0, 3.5), (0.5, 1.0))
    blobs.transform = vdb.createLinearTransform(voxelSize=0.75)
    vdb.write(path, grids=[sphere, blobs])
comm.Barrier()


def scene(controller, grid, sparse, cost):
    reader = vtkparc.vtkPARCOpenVDBReader()
    reader.SetFileName(path)
    reader.SetGridName(grid)
    reader.SetSparseOutput(sparse)
    mapper = vtkparc.vtkParallelRayCastMapper()
    mapper.SetController(controller)
    mapper.SetInputConnection(reader.GetOutputPort())
    mapper.EarlyRayTerminationOff()
    mapper.SetCostModel(cost)
    volume = vtkVolume()
    volume.SetMapper(mapper)
    ren = vtkRenderer()
    ren.AddVolume(volume)
    rw = vtkRenderWindow()
    rw.SetSize(96, 80)
    rw.SetOffScreenRendering(1)
    rw.AddRenderer(ren)
    return reader, mapper, volume, ren, rw


def background_visible(lo, hi, background):
    """Unshaded; the background (inactive space) gets a little opacity, so it must render."""
    return {"opacity": [(lo, 0.0), (0.5 * (lo + hi), 0.35), (background, 0.02), (hi, 0.02)],
            "color": [(lo, 0.9, 0.2, 0.1), (hi, 0.1, 0.4, 0.9)], "shade": False}


views = [(0, 0, 1), (1, 0, 0), (0.6, 0.5, 0.7), (-0.3, 0.8, -0.5)]
CUBES, VIEW = vtkparc.vtkParallelRayCastMapper.CUBES, vtkparc.vtkParallelRayCastMapper.VIEW
cases = []  # (grid, sparse, view, transfer function, cost model)
for g, (grid, (centre, trange, background)) in enumerate(GRIDS.items()):
    for k, direction in enumerate(views):
        cases.append((grid, True, direction, random_transfer_function(40 + 10 * g + k, trange), CUBES))
    tf = background_visible(trange[0], trange[1], background)
    if grid == "blobs":
        tf["opacity"] = [(trange[0], 0.03), (trange[1], 0.5)]
    cases.append((grid, True, views[2], tf, CUBES))
cases.append(("shell", False, views[2], random_transfer_function(44, GRIDS["shell"][1]), CUBES))
# Shaded with gradient opacity: its table spans [0, the largest gradient], which the ranks
# reduce from the samples they own (their ghost layers' one-sided differences left out).
tf = dict(random_transfer_function(62, GRIDS["shell"][1]), shade=True, gradient=[(0.0, 0.1), (0.6, 1.0)])
cases.append(("shell", True, views[2], tf, CUBES))
# Balanced for the view: slabs move with the camera, and a sparse piece is read again whole.
tf = random_transfer_function(61, GRIDS["blobs"][1])
cases += [("blobs", True, direction, tf, VIEW) for direction in views[:3]]

scenes = {}
worst = 0.0
failures = []
for n, (grid, sparse, direction, tf, cost) in enumerate(cases):
    key = (grid, sparse, cost)
    if key not in scenes:
        scenes[key] = (scene(controller, grid, sparse, cost),
                       scene(None, grid, sparse, cost) if rank == 0 else None)
    images, counts = [], []
    for s in [scenes[key][0]] + ([scenes[key][1]] if rank == 0 else []):
        reader, mapper, volume, ren, rw = s
        prop = volume_property_from(tf)
        if "gradient" in tf:
            gradient = vtkPiecewiseFunction()
            for x, a in tf["gradient"]:
                gradient.AddPoint(x, a)
            prop.SetGradientOpacity(gradient)
        volume.SetProperty(prop)
        cam = ren.GetActiveCamera()
        centre = GRIDS[grid][0]
        cam.SetFocalPoint(*centre)
        cam.SetPosition(*(c + 80 * d for c, d in zip(centre, direction)))
        cam.SetViewUp(*((0, 1, 0) if abs(direction[1]) < 0.7 else (0, 0, 1)))
        cam.SetClippingRange(0.1, 500)
        rw.Render()
        if rank == 0:
            images.append(vtk_to_numpy(mapper.GetLastImage().GetPointData().GetArray("RGBA")).copy())
        counts.append(mapper.GetNumberOfNonEmptyCubes())
    # What this rank's reader produced: its slab and ghost layer, sparse, not the whole grid.
    preader, pmapper = scenes[key][0][0], scenes[key][0][1]
    out = preader.GetOutput()
    piece = [0] * 6
    pmapper.GetPieceExtent(piece)
    axis = pmapper.GetSlabAxis()
    volume = vtkparc.vtkPARCSparseVolume.GetData(out)
    ext = list(out.GetExtent())
    mine = {"piece": piece, "extent": ext, "arrays": out.GetPointData().GetNumberOfArrays(),
            "sparse": volume is not None,
            "bricks": volume.GetNumberOfBricks() if volume is not None else 0,
            "cube extent": list(volume.GetCubeExtent()) if volume is not None else None,
            "cubes": counts[0], "slabs": pmapper.GetSlabCosts().GetNumberOfTuples()}
    ranks = comm.gather(mine, root=0)
    if rank == 0:
        err = float(np.abs(images[0] - images[1]).max())
        worst = max(worst, err)
        serial = vtkparc.vtkPARCSparseVolume.GetData(scenes[key][1][0].GetOutput())
        serial_bricks = serial.GetNumberOfBricks() if serial is not None else 0
        problems = []
        # A sparse source keeps its cubes, so the ranks count the serial render's; a dense
        # input's slabs are thinned to MinimumSlabsPerRank (8) per rank, or one per cell.
        if sparse and sum(r["cubes"] for r in ranks) != counts[1]:
            problems.append(f"non-empty cubes {[r['cubes'] for r in ranks]} sum to "
                            f"{sum(r['cubes'] for r in ranks)}, serial {counts[1]}")
        box = preader.GetActiveBoundingBox()
        whole_cells = box[2 * axis + 1] - box[2 * axis]
        if not sparse and ranks[0]["slabs"] < min(8 * size, whole_cells):
            problems.append(f"{ranks[0]['slabs']} slabs of the dense input over {whole_cells} cells "
                            f"for {size} ranks")
        for i, r in enumerate(ranks):
            p, e = r["piece"], r["extent"]
            if p[2 * axis] > p[2 * axis + 1]:
                continue  # a rank without slabs reads one slice
            if sparse != r["sparse"] or (sparse and r["arrays"] != 0) or (sparse and serial is None):
                problems.append(f"rank {i}: sparse {r['sparse']} (asked {sparse}), "
                                f"{r['arrays']} point arrays")
            if sparse and not (p[2 * axis] - 1 <= e[2 * axis] <= p[2 * axis] and
                               p[2 * axis + 1] <= e[2 * axis + 1] <= p[2 * axis + 1] + 1):
                problems.append(f"rank {i}: read {e} for its piece {p}")
            # A dense piece that moved keeps the slices it held and reads only those it lacks
            # (KeepHeldSlices): the last read meets the piece and its ghost layer and is no more
            # than twice an even share of the grid, never the whole grid.
            share = 2 * (whole_cells + 1) // size + 2
            if not sparse and not (e[2 * axis] <= p[2 * axis + 1] + 1 and p[2 * axis] - 1 <= e[2 * axis + 1]
                                   and e[2 * axis + 1] - e[2 * axis] + 1 <= share):
                problems.append(f"rank {i}: read {e} for its piece {p}")
            if sparse and r["cube extent"] != p:
                problems.append(f"rank {i}: cube ranges over {r['cube extent']}, piece {p}")
            if sparse and size > 1 and r["bricks"] >= serial_bricks:
                problems.append(f"rank {i}: {r['bricks']} bricks, the whole grid has {serial_bricks}")
        # A rank that read the whole grid holds all its bricks: N times them together. A ghost
        # layer (shaded) adds a layer of bricks at each inner plane (up to 2x on these thin slabs).
        total = sum(r["bricks"] for r in ranks)
        if sparse and size > 1 and total >= 0.75 * size * serial_bricks:
            problems.append(f"the ranks hold {total} bricks together, the whole grid {serial_bricks}")
        if problems:
            failures.append(f"case {n}: " + "; ".join(problems))
        print(f"N={size} case {n} ({grid}, {'sparse' if sparse else 'dense'}, shade {tf['shade']}, "
              f"cost model {cost}):"
              f" max |parallel - serial| = {err:.2e}, max alpha {float(images[1][:, 3].max()):.3f};"
              f" bricks per rank {[r['bricks'] for r in ranks]} of {serial_bricks}; slabs "
              f"{[r['piece'][2 * axis:2 * axis + 2] for r in ranks]} read "
              f"{[r['extent'][2 * axis:2 * axis + 2] for r in ranks]}", flush=True)
if rank == 0:
    for f in failures:
        print("MISMATCH", f, flush=True)
    print("OK" if worst <= 1e-5 and not failures else f"MISMATCH worst {worst}", flush=True)
controller.Finalize(1)
