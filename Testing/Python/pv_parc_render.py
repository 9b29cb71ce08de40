# SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
# SPDX-License-Identifier: BSD-3-Clause
"""[mpirun -np N] pvbatch --symmetric pv_parc_render.py neghip.raw

vtkParallelRayCastMapper inside pvbatch: with --symmetric every rank runs this script, the
mapper picks up pvbatch's global (MPI) controller by itself, renders its balanced slab and
composites onto rank 0, which checks the image against a serial render. Prints OK on rank 0."""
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


def scene(ctrl):
    r = neghip_reader(raw)
    readers.append(r)  # keep the producer alive: an output port does not
    mapper = vtkparc.vtkParallelRayCastMapper()
    mapper.SetController(ctrl)
    mapper.SetInputConnection(r.GetOutputPort())
    mapper.EarlyRayTerminationOff()
    ren, rw = offscreen_scene(mapper, volume_property("neghip"), 96, 96)
    cam = ren.GetActiveCamera()
    cam.SetFocalPoint(31.5, 31.5, 31.5)
    cam.SetPosition(100, 80, 140)
    cam.SetClippingRange(1, 1000)
    rw.Render()
    return mapper, rw


mapper, rw = scene(controller)  # the default controller is pvbatch's; set here for clarity
if rank == 0:
    parallel = vtk_to_numpy(mapper.GetLastImage().GetPointData().GetArray("RGBA")).copy()
    serial_mapper, serial_rw = scene(None)
    serial = vtk_to_numpy(serial_mapper.GetLastImage().GetPointData().GetArray("RGBA"))
    err = float(np.abs(parallel - serial).max())
    print(f"pvbatch ranks={size}: max |parallel - serial| = {err:.2e}", flush=True)
    print("OK" if err <= 1e-5 and parallel[:, 3].max() > 0 else "MISMATCH", flush=True)
