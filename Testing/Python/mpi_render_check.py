# SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
# SPDX-License-Identifier: BSD-3-Clause
"""mpirun -np N python3 mpi_render_check.py neghip.raw [--method binary-swap|direct-send|pipeline]

Every rank renders its balanced slab of neghip (read by a vtkImageReader2 that reads only the
requested slices) and the pieces are composited onto rank 0, which also renders the whole
volume serially in the same process and compares the float images: they must agree to 1e-5
per channel for parallel and perspective cameras, views along the slab axis (both ways),
across it, oblique, and with shading (ghost layers); then over an orbit in which only the
camera moves, where the pipeline must run every frame after the first without collectives,
and the depth must match too. Then with pre-integration at a sample distance of 2 voxels (each
segment between samples integrated by the rank of its back sample, its front read from a ghost
layer a step deep), along, across and oblique to the slab axis, shaded too: the serial image. Each rank's non-empty cubes must be the balanced slab costs of
its slabs (the lattice it skips with is the one it was balanced on). Then with the VIEW,
MEASURED, TERMINATION and MEASURED_TERMINATION cost models over views far apart, re-balancing between frames: the same image, and
one partition of all the slabs; then moves that keep what a rank holds, on seeded random
transfer functions behind a filter whose output changes: the serial image, bitwise that of a
mapper that reads every new piece whole, with fewer slices read, pre-integrated too (the held
pieces' ghost layers deepened). Prints OK on rank 0."""
import sys

from mpi4py import MPI  # noqa: F401  (initialises MPI before vtkMPIController)
import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkImagingCore import vtkImageShiftScale
from vtkmodules.vtkParallelMPI import vtkMPIController

import vtkparc
from parc_test_scene import neghip_reader, offscreen_scene, volume_property
from parc_datasets import random_transfer_function, volume_property_from  # noqa: E402 (path set above)

raw = sys.argv[1]
method = sys.argv[3] if len(sys.argv) > 3 and sys.argv[2] == "--method" else "binary-swap"
controller = vtkMPIController()
controller.Initialize()
rank, size = controller.GetLocalProcessId(), controller.GetNumberOfProcesses()


prop = volume_property("neghip")


def setup(mapper):
    # Early termination ends each piece's rays on its own (within 1/1000 of the serial image);
    # off, the parallel image must match the serial one to rounding.
    mapper.EarlyRayTerminationOff()
    return offscreen_scene(mapper, prop, 120, 100)


parallel_mapper = vtkparc.vtkParallelRayCastMapper()
parallel_mapper.SetController(controller)
parallel_reader = neghip_reader(raw)  # keep the producers alive: an output port does not
parallel_mapper.SetInputConnection(parallel_reader.GetOutputPort())
parallel_mapper.SetCompositeMethod({"binary-swap": 0, "direct-send": 1, "pipeline": 2}[method])
pren, prw = setup(parallel_mapper)
if rank == 0:
    serial_mapper = vtkparc.vtkParallelRayCastMapper()
    serial_mapper.SetController(None)
    serial_reader = neghip_reader(raw)
    serial_mapper.SetInputConnection(serial_reader.GetOutputPort())
    sren, srw = setup(serial_mapper)

# (position relative to the centre, view up, parallel projection, shading)
views = [((0, 0, 150), (0, 1, 0), False, False),    # along the slab axis, looking down
         ((0, 0, -150), (0, 1, 0), True, False),    # along it, looking up, parallel
         ((150, 0, 0), (0, 0, 1), False, False),    # across
         ((90, 70, 110), (0, 0, 1), False, True),   # oblique, shaded
         ((-60, 80, -90), (0, 0, 1), True, True),   # oblique, parallel, shaded
         ((0, 4, 6), (0, 1, 0), False, False)]      # perspective eye inside the volume


def render_both(offset, up, parallel, angle):
    """Render the view in parallel (all ranks) and serially (rank 0): rank 0's RGBA and depth."""
    images = []
    for ren, rw, mapper in ((pren, prw, parallel_mapper),) + (((sren, srw, serial_mapper),) if rank == 0 else ()):
        cam = ren.GetActiveCamera()
        cam.SetFocalPoint(31.5, 31.5, 31.5)
        cam.SetPosition(31.5 + offset[0], 31.5 + offset[1], 31.5 + offset[2])
        cam.SetViewUp(*up)
        cam.SetParallelProjection(parallel)
        cam.SetParallelScale(40)
        cam.SetViewAngle(angle)
        cam.SetClippingRange(0.01, 1000)
        rw.Render()
        if rank == 0:
            pd = mapper.GetLastImage().GetPointData()
            images.append((vtk_to_numpy(pd.GetArray("RGBA")).copy(), vtk_to_numpy(pd.GetArray("Depth")).copy()))
    return images


worst = 0.0
for k, (offset, up, parallel, shade) in enumerate(views):
    prop.SetShade(shade)
    images = []
    images = render_both(offset, up, parallel, 60 if k == 5 else 30)
    if rank == 0:
        err = float(np.abs(images[0][0] - images[1][0]).max())
        worst = max(worst, err)
        ext = [0] * 6
        stats = parallel_mapper.GetRankStatistics()
        samples = [stats.GetValueByName(r, "Samples").ToDouble() for r in range(size)]
        # The cubes each rank skips with are the cubes it was balanced on.
        costs = vtk_to_numpy(parallel_mapper.GetSlabCosts())
        for r in range(size):
            first, end = (int(stats.GetValueByName(r, c).ToDouble()) for c in ("FirstSlab", "EndSlab"))
            cubes = stats.GetValueByName(r, "Cubes").ToDouble()
            if cubes != costs[first:end].sum():
                print(f"MISMATCH rank {r}: skips with {cubes:.0f} cubes, balanced on {costs[first:end].sum():.0f}",
                      flush=True)
                worst = 1.0
        print(f"N={size} {method} view {k}: max |parallel - serial| = {err:.2e}; per-rank samples "
              f"{[int(s) for s in samples]}, bytes {parallel_mapper.GetBytesSent()}", flush=True)

# An orbit: only the camera moves (one frame to set up, then the steady state).
prop.SetShade(False)
pipelined = []
for k in range(7):
    a = 2 * np.pi * k / 7
    offset = (150 * np.cos(a), 150 * np.sin(a), 60 * np.sin(3 * a))
    images = render_both(offset, (0, 0, 1), k % 3 == 2, 30)
    pipelined.append(parallel_mapper.GetLastFramePipelined())
    if rank == 0:
        err = float(np.abs(images[0][0] - images[1][0]).max())
        d0, d1 = images[0][1], images[1][1]
        finite = np.isfinite(d1)
        depth_ok = bool(np.array_equal(np.isfinite(d0), finite)) and \
            float(np.abs(d0[finite] - d1[finite]).max(initial=0)) <= 1e-3
        worst = max(worst, err if depth_ok else 1.0)
        print(f"N={size} {method} orbit {k}: max |parallel - serial| = {err:.2e}, depth "
              f"{'ok' if depth_ok else 'MISMATCH'}, pipelined {pipelined[-1]}", flush=True)
if method == "pipeline" and not all(pipelined[1:]):
    print(f"MISMATCH rank {rank}: orbit frames pipelined {pipelined} (expected all but the first)", flush=True)

# Pre-integration: segments that cross a slab cut are integrated once, by the rank of their back
# sample, from its ghost layer.
mappers = (parallel_mapper,) + ((serial_mapper,) if rank == 0 else ())
for mapper in mappers:
    mapper.PreIntegrationOn()
    mapper.SetSampleDistance(2.0)
for k, (offset, up, parallel, shade) in enumerate([((0, 0, 150), (0, 1, 0), False, False),
                                                  ((150, 0, 0), (0, 0, 1), True, False),
                                                  ((90, 70, 110), (0, 0, 1), False, True),
                                                  ((-60, 80, -90), (0, 0, 1), False, False)]):
    prop.SetShade(shade)
    images = render_both(offset, up, parallel, 30)
    if rank == 0:
        err = float(np.abs(images[0][0] - images[1][0]).max())
        worst = max(worst, err)
        print(f"N={size} {method} pre-integrated view {k}: max |parallel - serial| = {err:.2e}, "
              f"alpha max {float(images[1][0][:, 3].max()):.2f}", flush=True)
prop.SetShade(False)
for mapper in mappers:
    mapper.PreIntegrationOff()
    mapper.SetSampleDistance(-1)

# View-dependent costs (issue 10): VIEW, MEASURED, TERMINATION and MEASURED_TERMINATION, over views
# far apart, with a hysteresis that lets every gain through, so the slabs move between frames; the
# image must still be the serial one, and every rank must hold its part of one partition of all
# the slabs.
moves = 0
for model, label in ((1, "view"), (2, "measured"), (3, "termination"), (4, "measured-termination")):
    parallel_mapper.SetCostModel(model)
    parallel_mapper.SetRebalanceThreshold(0.0)
    parallel_mapper.SetRebalanceHorizon(1e6)
    if model >= 3:
        # A transfer function edit (values unchanged) balances anew: TERMINATION's first balance
        # (from the cubes just classified, before the view-cost stage) is taken too.
        prop.GetScalarOpacity().Modified()
    # Across, along, oblique, across the other way, and the eye inside the volume.
    for k, offset in enumerate([(150, 0, 0), (0, 0, 150), (90, 70, 110), (0, 150, 10), (0, 4, 6)]):
        images = render_both(offset, (0, 0, 1) if k != 1 else (0, 1, 0), False, 60 if k == 4 else 30)
        if rank == 0:
            err = float(np.abs(images[0][0] - images[1][0]).max())
            stats = parallel_mapper.GetRankStatistics()
            cuts = [(int(stats.GetValueByName(r, "FirstSlab").ToDouble()),
                     int(stats.GetValueByName(r, "EndSlab").ToDouble())) for r in range(size)]
            slabs = len(vtk_to_numpy(parallel_mapper.GetSlabCosts()))
            chained = cuts[0][0] == 0 and cuts[-1][1] == slabs and all(
                cuts[r][1] == cuts[r + 1][0] for r in range(size - 1))
            moved = int(max(stats.GetValueByName(r, "Rebalanced").ToDouble() for r in range(size)))
            moves += moved
            if moved and model < 3:
                # The costs the mapper partitioned give a vtkSlabBalancer the same partition.
                # (Not TERMINATION's: its costs are those of the partition chosen, each piece's
                # rays starting transparent at its front; partitioned again they may ask for
                # another one, which PartitionTerminated weighed and found no better.)
                balancer = vtkparc.vtkSlabBalancer()
                balancer.SetController(None)
                balancer.SetSlabCosts(parallel_mapper.GetSlabCosts())
                balancer.SetNumberOfPieces(size)
                balancer.SetMethodToMinMax()
                balancer.Update()
                ranges = []
                for r in range(size):
                    rng = [0, 0]
                    balancer.GetPieceSlabRange(r, rng)
                    ranges.append(tuple(rng))
                if ranges != cuts:
                    print(f"MISMATCH: vtkSlabBalancer on the mapper's costs gives {ranges}, the mapper {cuts}",
                          flush=True)
                    chained = False
            worst = max(worst, err if chained else 1.0)
            print(f"N={size} {method} {label} {k}: max |parallel - serial| = {err:.2e}, slabs {cuts}"
                  f"{' (re-balanced)' if moved else ''}{'' if chained else ' MISMATCH: not one partition'}",
                  flush=True)
if rank == 0 and moves == 0:
    print("MISMATCH: no frame re-balanced for its view", flush=True)

# Moves that keep what a rank holds (KeepHeldSlices, the default) on seeded random transfer
# functions, shaded and not, one pre-integrated, behind a filter whose output changes in the
# last frame: the image is the serial one, bitwise the one of a mapper that reads every new
# piece whole (wherever both hold the same slabs), with fewer slices read; after the change
# nothing kept is stale.
shift = vtkImageShiftScale()
shift.SetInputConnection(parallel_reader.GetOutputPort())
shift.SetOutputScalarTypeToFloat()
whole_mapper = vtkparc.vtkParallelRayCastMapper()
whole_mapper.SetController(controller)
whole_mapper.KeepHeldSlicesOff()
whole_mapper.SetCompositeMethod(parallel_mapper.GetCompositeMethod())
whole_reader = neghip_reader(raw)
whole_shift = vtkImageShiftScale()
whole_shift.SetInputConnection(whole_reader.GetOutputPort())
whole_shift.SetOutputScalarTypeToFloat()
whole_mapper.SetInputConnection(whole_shift.GetOutputPort())
wren, wrw = setup(whole_mapper)
parallel_mapper.SetInputConnection(shift.GetOutputPort())
if rank == 0:
    serial_shift = vtkImageShiftScale()
    serial_shift.SetInputConnection(serial_reader.GetOutputPort())
    serial_shift.SetOutputScalarTypeToFloat()
    serial_mapper.SetInputConnection(serial_shift.GetOutputPort())
for mapper in (parallel_mapper, whole_mapper):
    mapper.SetCostModel(2)
    mapper.SetRebalanceThreshold(0.0)
    mapper.SetRebalanceHorizon(1e6)
kept_moves, slices = 0, [0, 0]
kept_mappers = (parallel_mapper, whole_mapper) + ((serial_mapper,) if rank == 0 else ())
for seed in (3, 5, 8):
    tf = random_transfer_function(seed, (0, 275))
    tf["shade"] = seed != 3
    prop.DeepCopy(volume_property_from(tf))
    offsets = [(150, 0, 0), (90, 70, 110), (0, 0, 150), (-60, 80, -90), (0, 150, 10)]
    for k, offset in enumerate(offsets):
        changed = k == len(offsets) - 1
        # Seed 5 pre-integrated (step 2 voxels) from its second frame: the pieces held with a
        # one-sample ghost layer read the deeper one pre-integration needs, and its moves too.
        preint = seed == 5 and k >= 1
        for m in kept_mappers:
            m.SetPreIntegration(preint)
            m.SetSampleDistance(2.0 if preint else -1)
        # A finer lattice in the second seed's last frames: the slabs held were the old one's.
        for m in (parallel_mapper, whole_mapper):
            m.SetPARCLevel(5 if seed == 8 and k >= 3 else -1)
        for f in (shift, whole_shift) + ((serial_shift,) if rank == 0 else ()):
            f.SetShift(20.0 if changed else 0.0)
        images = render_both(offset, (0, 0, 1) if k != 2 else (0, 1, 0), False, 30)
        cam = wren.GetActiveCamera()
        cam.DeepCopy(pren.GetActiveCamera())
        wrw.Render()
        if rank == 0:
            err = float(np.abs(images[0][0] - images[1][0]).max())
            stats, wstats = parallel_mapper.GetRankStatistics(), whole_mapper.GetRankStatistics()

            def column(st, name):
                return [int(st.GetValueByName(r, name).ToDouble()) for r in range(size)]
            cuts = list(zip(column(stats, "FirstSlab"), column(stats, "EndSlab")))
            wcuts = list(zip(column(wstats, "FirstSlab"), column(wstats, "EndSlab")))
            moved = max(column(stats, "Rebalanced"))
            kept_moves += moved
            slices[0] += sum(column(stats, "SlicesRead"))
            slices[1] += sum(column(wstats, "SlicesRead"))
            same = ""
            if cuts == wcuts:
                whole = vtk_to_numpy(whole_mapper.GetLastImage().GetPointData().GetArray("RGBA"))
                same = ", bitwise the whole-read mapper's" if np.array_equal(images[0][0], whole) else \
                    " MISMATCH: not the whole-read mapper's image"
            worst = max(worst, err if "MISMATCH" not in same else 1.0)
            print(f"N={size} {method} kept seed {seed} {k}: max |parallel - serial| = {err:.2e}, slabs {cuts}"
                  f"{' (re-balanced)' if moved else ''}{' (data changed)' if changed else ''}"
                  f"{' (pre-integrated)' if preint else ''}{same}", flush=True)
if rank == 0:
    print(f"N={size} {method} kept: slices read in moves {slices[0]}, reading whole pieces {slices[1]}",
          flush=True)
    if kept_moves == 0 or slices[0] >= slices[1]:
        print(f"MISMATCH: {kept_moves} kept moves, {slices[0]} slices read against {slices[1]}", flush=True)

if rank == 0:
    print("OK" if worst <= 1e-5 else f"MISMATCH {worst}", flush=True)
controller.Finalize(1)
