# SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
# SPDX-License-Identifier: BSD-3-Clause
"""mpirun -np 3 python3 mpi_bad_cases.py

The distributed mapper's bad cases, each ending in a clear error or a correct image and never
in a hang (ctest's timeout would catch one):
- more ranks than slabs: a volume of 2 cube slabs on 3 ranks renders, equal to serial;
- ranks that disagree on the input's whole extent: every rank reports an error, none waits;
- a rank whose input has no scalars: every rank reports an error;
- ranks that disagree on the camera, or on the compositing method: every rank reports an
  error (the frame key every rank posts first), for binary swap and the pipeline;
- the pipeline with more ranks than slabs over two frames: the empty rank is left out of the
  chain, and the second frame runs without collectives;
- the composited image shown on every rank (DisplayOnAllRanks);
- a controller that is not MPI (vtkDummyController): renders serially.
Prints OK on rank 0."""
from mpi4py import MPI
import numpy as np
from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkCommand
from vtkmodules.vtkCommonDataModel import vtkImageData, vtkPiecewiseFunction
from vtkmodules.vtkParallelCore import vtkDummyController
from vtkmodules.vtkParallelMPI import vtkMPIController
from vtkmodules.vtkRenderingCore import vtkColorTransferFunction, vtkVolumeProperty

import vtkparc
from parc_test_scene import offscreen_scene

controller = vtkMPIController()
controller.Initialize()
rank = controller.GetLocalProcessId()


def blob(n, scalars=True):
    image = vtkImageData()
    image.SetDimensions(n, n, n)
    if scalars:
        x, y, z = np.meshgrid(*[np.arange(n)] * 3, indexing="ij")
        v = (200 * np.exp(-((x - n / 2) ** 2 + (y - n / 3) ** 2 + (z - n / 2) ** 2) / n)).astype(np.uint8)
        a = numpy_to_vtk(np.ascontiguousarray(v.transpose(2, 1, 0).reshape(-1)), deep=True)
        a.SetName("v")
        image.GetPointData().SetScalars(a)
    return image


def render(data, ctrl, level=-1, method=0, eye=(3, 2, 4), frames=1, everywhere=False):
    color = vtkColorTransferFunction()
    color.AddRGBPoint(0, 1, 1, 1)
    opacity = vtkPiecewiseFunction()
    opacity.AddPoint(10, 0)
    opacity.AddPoint(200, 0.8)
    prop = vtkVolumeProperty()
    prop.SetColor(color)
    prop.SetScalarOpacity(opacity)
    mapper = vtkparc.vtkParallelRayCastMapper()
    mapper.SetController(ctrl)
    mapper.SetPARCLevel(level)
    mapper.SetCompositeMethod(method)
    mapper.SetDisplayOnAllRanks(everywhere)
    mapper.EarlyRayTerminationOff()
    mapper.SetInputData(data)
    errors = []
    mapper.AddObserver(vtkCommand.ErrorEvent, lambda o, e: errors.append(e))
    ren, rw = offscreen_scene(mapper, prop, 48, 48)
    cam = ren.GetActiveCamera()
    n = data.GetDimensions()[0]
    cam.SetFocalPoint(n / 2, n / 2, n / 2)
    cam.SetClippingRange(0.1, 100 * n)
    for f in range(frames):
        cam.SetPosition((eye[0] + f) * n, eye[1] * n, eye[2] * n)
        rw.Render()
    render.pipelined = mapper.GetLastFramePipelined()
    image = mapper.GetLastImage()
    rgba = vtk_to_numpy(image.GetPointData().GetArray("RGBA")).copy() if image else None
    return rgba, errors


ok = True
# More ranks (3) than slabs (level 1: 2 cube slabs): one rank has nothing and still composites.
parallel, errors = render(blob(9), controller, level=1)
if rank == 0:
    serial, _ = render(blob(9), vtkDummyController(), level=1)
    err = float(np.abs(parallel - serial).max())
    print(f"more ranks than slabs: max |parallel - serial| = {err:.2e}, errors {len(errors)}", flush=True)
    ok &= err <= 1e-5 and not errors and serial[:, 3].max() > 0
# Disagreeing whole extents: rank 1 has a bigger volume.
_, errors = render(blob(12 if rank == 1 else 9), controller)
print(f"rank {rank} disagreeing extents: {len(errors)} error(s)", flush=True)
ok &= len(errors) == 1
# A rank without scalars.
_, errors = render(blob(9, scalars=rank != 2), controller)
print(f"rank {rank} missing scalars: {len(errors)} error(s)", flush=True)
ok &= len(errors) == 1
# Disagreeing cameras, then disagreeing compositing methods.
for method in (0, 2):
    _, errors = render(blob(9), controller, method=method, eye=(3, 2, 5) if rank == 1 else (3, 2, 4))
    print(f"rank {rank} disagreeing cameras, method {method}: {len(errors)} error(s)", flush=True)
    ok &= len(errors) == 1
_, errors = render(blob(9), controller, method=2 if rank == 2 else 0)
print(f"rank {rank} disagreeing methods: {len(errors)} error(s)", flush=True)
ok &= len(errors) == 1
# The pipeline with an empty rank, two frames (the second without collectives).
parallel, errors = render(blob(9), controller, level=1, method=2, frames=2)
pipelined = render.pipelined
if rank == 0:
    serial, _ = render(blob(9), vtkDummyController(), level=1, frames=2)
    err = float(np.abs(parallel - serial).max())
    print(f"pipeline, more ranks than slabs: max |parallel - serial| = {err:.2e}, errors {len(errors)}, "
          f"second frame pipelined {pipelined}", flush=True)
    ok &= err <= 1e-5 and not errors and serial[:, 3].max() > 0
ok &= bool(pipelined) and not errors
# The composited image on every rank.
image, errors = render(blob(9), controller, method=2, frames=2, everywhere=True)
reference = MPI.COMM_WORLD.bcast(image if rank == 0 else None, root=0)
same = image is not None and bool(np.array_equal(image, reference)) and image[:, 3].max() > 0
print(f"rank {rank} display on all ranks: same image as rank 0 {same}, errors {len(errors)}", flush=True)
ok &= same and not errors
# A controller that is not MPI: serial.
image, errors = render(blob(9), vtkDummyController())
ok &= image is not None and not errors and image[:, 3].max() > 0
allok = MPI.COMM_WORLD.allreduce(bool(ok), op=MPI.LAND)
if rank == 0:
    print("OK" if allok else "MISMATCH", flush=True)
controller.Finalize(1)
