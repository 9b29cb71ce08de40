# SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
# SPDX-License-Identifier: BSD-3-Clause
"""[mpirun -np N] pvbatch --symmetric pv_parc_render.py neghip.raw

vtkParallelRayCastMapper inside pvbatch: with --symmetric every rank runs this script, the
mapper picks up pvbatch's global (MPI) controller by itself, renders its balanced slab and
composites onto rank 0, which checks the image against a serial render; then the same with
the pipeline compositor over three more frames of an orbit (the last ones pipelined on every
rank). Prints OK on rank 0."""
import sys

import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkParallelCore import vtkMultiProcessController

import vtkparc
from parc_test_scene import neghip_reader, offscreen_scene, volume_property

raw = sys.argv[1]
controller = vtkMultiProcessController.GetGlobalController()
rank, size = controller.GetLocalProcessId(), controller.GetNumberOfProcesses()
readers = []


def scene(ctrl, position=(100, 80, 140)):
    r = neghip_reader(raw)
    readers.append(r)  # keep the producer alive: an output port does not
    mapper = vtkparc.vtkParallelRayCastMapper()
    mapper.SetController(ctrl)
    mapper.SetInputConnection(r.GetOutputPort())
    mapper.EarlyRayTerminationOff()
    ren, rw = offscreen_scene(mapper, volume_property("neghip"), 96, 96)
    cam = ren.GetActiveCamera()
    cam.SetFocalPoint(31.5, 31.5, 31.5)
    cam.SetPosition(*position)
    cam.SetClippingRange(1, 1000)
    rw.Render()
    return mapper, ren, rw


def compare(label, position):
    """Rank 0: the parallel image against a serial render from `position`."""
    parallel = vtk_to_numpy(mapper.GetLastImage().GetPointData().GetArray("RGBA")).copy()
    serial_mapper, _, _ = scene(None, position)
    serial = vtk_to_numpy(serial_mapper.GetLastImage().GetPointData().GetArray("RGBA"))
    err = float(np.abs(parallel - serial).max())
    print(f"pvbatch ranks={size} {label}: max |parallel - serial| = {err:.2e}", flush=True)
    return err <= 1e-5 and parallel[:, 3].max() > 0


mapper, ren, rw = scene(controller)  # the default controller is pvbatch's; set here for clarity
ok = compare("binary swap", (100, 80, 140)) if rank == 0 else True
mapper.SetCompositeMethodToPipeline()
for position in ((120, 60, 140), (140, 40, 120), (150, 20, 100)):
    ren.GetActiveCamera().SetPosition(*position)
    rw.Render()
if not mapper.GetLastFramePipelined():
    print(f"MISMATCH rank {rank}: the last orbit frame was not pipelined", flush=True)
if rank == 0:
    ok = compare("pipeline", position) and ok
    print("OK" if ok else "MISMATCH", flush=True)
