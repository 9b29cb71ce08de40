# SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
# SPDX-License-Identifier: BSD-3-Clause
"""mpirun -np N python3 mpi_render_check.py neghip.raw [--method binary-swap|direct-send]

Every rank renders its balanced slab of neghip (read by a vtkImageReader2 that reads only the
requested slices) and the pieces are composited onto rank 0, which also renders the whole
volume serially in the same process and compares the float images: they must agree to 1e-5
per channel for parallel and perspective cameras, views along the slab axis (both ways),
across it, oblique, and with shading (ghost layers). Prints OK on rank 0."""
import sys

from mpi4py import MPI  # noqa: F401  (initialises MPI before vtkMPIController)
import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkParallelMPI import vtkMPIController

import vtkparc
from parc_test_scene import neghip_reader, offscreen_scene, volume_property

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
parallel_mapper.SetCompositeMethod(1 if method == "direct-send" else 0)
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
worst = 0.0
for k, (offset, up, parallel, shade) in enumerate(views):
    prop.SetShade(shade)
    images = []
    for ren, rw, mapper in ((pren, prw, parallel_mapper),) + (((sren, srw, serial_mapper),) if rank == 0 else ()):
        cam = ren.GetActiveCamera()
        cam.SetFocalPoint(31.5, 31.5, 31.5)
        cam.SetPosition(31.5 + offset[0], 31.5 + offset[1], 31.5 + offset[2])
        cam.SetViewUp(*up)
        cam.SetParallelProjection(parallel)
        cam.SetParallelScale(40)
        cam.SetViewAngle(60 if k == 5 else 30)
        cam.SetClippingRange(0.01, 1000)
        rw.Render()
        if rank == 0:
            images.append(vtk_to_numpy(mapper.GetLastImage().GetPointData().GetArray("RGBA")).copy())
    if rank == 0:
        err = float(np.abs(images[0] - images[1]).max())
        worst = max(worst, err)
        ext = [0] * 6
        stats = parallel_mapper.GetRankStatistics()
        samples = [stats.GetValueByName(r, "Samples").ToDouble() for r in range(size)]
        print(f"N={size} {method} view {k}: max |parallel - serial| = {err:.2e}; per-rank samples "
              f"{[int(s) for s in samples]}, bytes {parallel_mapper.GetBytesSent()}", flush=True)

if rank == 0:
    print("OK" if worst <= 1e-5 else f"MISMATCH {worst}", flush=True)
controller.Finalize(1)
