# SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
# SPDX-License-Identifier: BSD-3-Clause
"""mpirun -np N python3 mpi_vdb_render_check.py <temp dir>

A fog shell (from a pyopenvdb level-set sphere, written by rank 0) rendered by
vtkParallelRayCastMapper straight from vtkPARCOpenVDBReader on N ranks: every rank's reader
densifies only the slab (plus ghost layer) its piece asks for, never the whole bounding box,
and rank 0's composited image equals the serial render of the whole grid in the same run
(early termination off: to 1e-5 per channel) for several views, with a seeded random transfer
function. Prints OK on rank 0."""
import os
import sys

from mpi4py import MPI
import numpy as np
import pyopenvdb as vdb
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkParallelMPI import vtkMPIController
from vtkmodules.vtkRenderingCore import vtkRenderer, vtkRenderWindow, vtkVolume
import vtkmodules.vtkRenderingOpenGL2  # noqa: F401

import vtkparc

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..")
sys.path.insert(0, os.path.join(ROOT, "Scripts"))
from parc_datasets import random_transfer_function, volume_property_from  # noqa: E402

comm = MPI.COMM_WORLD
controller = vtkMPIController()
controller.Initialize()
rank, size = controller.GetLocalProcessId(), controller.GetNumberOfProcesses()
path = os.path.join(os.path.abspath(sys.argv[1]), f"mpi_vdb_render_check_{size}.vdb")
if rank == 0:
    sphere = vdb.createLevelSetSphere(radius=14.0, center=(1.0, 2.0, -3.0), voxelSize=1.0, halfWidth=3.0)
    sphere.name = "sphere"
    vdb.write(path, grids=[sphere])
comm.Barrier()


def scene(controller):
    reader = vtkparc.vtkPARCOpenVDBReader()
    reader.SetFileName(path)
    mapper = vtkparc.vtkParallelRayCastMapper()
    mapper.SetController(controller)
    mapper.SetInputConnection(reader.GetOutputPort())
    mapper.EarlyRayTerminationOff()
    volume = vtkVolume()
    volume.SetMapper(mapper)
    ren = vtkRenderer()
    ren.AddVolume(volume)
    rw = vtkRenderWindow()
    rw.SetSize(96, 80)
    rw.SetOffScreenRendering(1)
    rw.AddRenderer(ren)
    return reader, mapper, volume, ren, rw


preader, pmapper, pvolume, pren, prw = scene(controller)
if rank == 0:
    sreader, smapper, svolume, sren, srw = scene(None)

worst = 0.0
views = [(0, 0, 1), (1, 0, 0), (0.6, 0.5, 0.7), (-0.3, 0.8, -0.5)]
for k, direction in enumerate(views):
    tf = random_transfer_function(40 + k, (-3.0, 3.0))
    scenes = [(preader, pmapper, pvolume, pren, prw)] + ([(sreader, smapper, svolume, sren, srw)] if rank == 0 else [])
    images = []
    for reader, mapper, volume, ren, rw in scenes:
        volume.SetProperty(volume_property_from(tf))
        cam = ren.GetActiveCamera()
        centre = (1.0, 2.0, -3.0)
        cam.SetFocalPoint(*centre)
        cam.SetPosition(*(c + 80 * d for c, d in zip(centre, direction)))
        cam.SetViewUp(*((0, 1, 0) if abs(direction[1]) < 0.7 else (0, 0, 1)))
        cam.SetClippingRange(0.1, 500)
        rw.Render()
        images.append(vtk_to_numpy(mapper.GetLastImage().GetPointData().GetArray("RGBA")).copy() if rank == 0 else None)
    # What each rank's reader produced: its slab, not the whole box.
    ext = preader.GetOutput().GetExtent()
    whole = preader.GetActiveBoundingBox()
    extents = comm.gather(ext, root=0)
    if rank == 0:
        err = float(np.abs(images[0] - images[1]).max())
        worst = max(worst, err)
        points = [(e[1] - e[0] + 1) * (e[3] - e[2] + 1) * (e[5] - e[4] + 1) for e in extents]
        box = (whole[1] - whole[0] + 1) * (whole[3] - whole[2] + 1) * (whole[5] - whole[4] + 1)
        if size > 1 and max(points) >= box:
            print(f"MISMATCH view {k}: a rank densified the whole box: extents {extents}", flush=True)
            worst = 1.0
        print(f"N={size} view {k}: max |parallel - serial| = {err:.2e}, max alpha "
              f"{float(images[1][:, 3].max()):.3f}; samples per rank {points} of {box}", flush=True)
if rank == 0:
    print("OK" if worst <= 1e-5 else f"MISMATCH {worst}", flush=True)
controller.Finalize(1)
