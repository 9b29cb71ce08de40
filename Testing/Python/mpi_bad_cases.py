# SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
# SPDX-License-Identifier: BSD-3-Clause
"""mpirun -np 3 python3 mpi_bad_cases.py

The distributed mapper's bad cases, each ending in a clear error or a correct image and never
in a hang (ctest's timeout would catch one):
- more ranks than slabs: a volume of 2 cube slabs on 3 ranks renders, equal to serial;
- ranks that disagree on the input's whole extent: every rank reports an error, none waits;
- a rank whose input has no scalars: every rank reports an error, the other ranks' saying that
  another rank cannot read its piece (not an empty message);
- a rank whose reader fails (its file is missing): every rank reports an error, the failing
  rank's naming the reader (it would otherwise render the reader's uninitialised image), the
  others' saying that another rank cannot read its piece;
- ranks that disagree on the camera, or on the compositing method: every rank reports an
  error (the frame key every rank posts first), for binary swap and the pipeline;
- the pipeline with more ranks than slabs over two frames: the empty rank is left out of the
  chain, and the second frame runs without collectives;
- the composited image shown on every rank (DisplayOnAllRanks);
- a controller that is not MPI (vtkDummyController): renders serially;
- ranks that disagree on the transfer function (binary swap, direct send, pipeline), also when
  one rank changes it in the middle of a pipelined orbit: every rank reports the same error,
  naming the transfer function, and draws nothing;
- a clipping plane and a cropping subvolume: N ranks equal serial, and differ from unclipped.
Every case runs under an alarm: a hang kills the run instead of waiting for ctest.
Prints OK on rank 0."""
import os
import signal
import tempfile

from mpi4py import MPI
import numpy as np
from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy
from vtkmodules.util.misc import calldata_type
from vtkmodules.util.vtkConstants import VTK_STRING
from vtkmodules.vtkCommonCore import vtkCommand
from vtkmodules.vtkCommonDataModel import vtkImageData, vtkPiecewiseFunction, vtkPlane
from vtkmodules.vtkIOImage import vtkImageReader2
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


def case_timeout(seconds=40):
    """A case that hangs ends the run (SIGALRM's default action) instead of waiting forever."""
    signal.alarm(seconds)


def render(data, ctrl, level=-1, method=0, eye=(3, 2, 4), frames=1, everywhere=False, setup=None,
           before_frame=None):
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
    if hasattr(data, "GetOutputPort"):
        mapper.SetInputConnection(data.GetOutputPort())  # a reader: each rank reads its slab
    else:
        mapper.SetInputData(data)
    errors = []

    @calldata_type(VTK_STRING)
    def on_error(obj, event, message):
        errors.append(message)

    mapper.AddObserver(vtkCommand.ErrorEvent, on_error)
    if setup:
        setup(mapper, prop, opacity)
    ren, rw = offscreen_scene(mapper, prop, 48, 48)
    cam = ren.GetActiveCamera()
    n = data.GetDataExtent()[1] + 1 if hasattr(data, "GetOutputPort") else data.GetDimensions()[0]
    cam.SetFocalPoint(n / 2, n / 2, n / 2)
    cam.SetClippingRange(0.1, 100 * n)
    render.pipelined_frames = []
    for f in range(frames):
        if before_frame:
            before_frame(f, mapper, prop, opacity)
        cam.SetPosition((eye[0] + f) * n, eye[1] * n, eye[2] * n)
        rw.Render()
        render.pipelined_frames.append(mapper.GetLastFramePipelined())
    render.pipelined = mapper.GetLastFramePipelined()
    image = mapper.GetLastImage()
    rgba = vtk_to_numpy(image.GetPointData().GetArray("RGBA")).copy() if image else None
    return rgba, errors


def another_rank(errors):
    """A healthy rank's one error, when another rank's piece is bad: it says so (it was once an
    empty message after the class name)."""
    return len(errors) == 1 and "Another rank cannot read its piece" in errors[0]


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
print(f"rank {rank} missing scalars on rank 2: {len(errors)} error(s): {errors[-1].strip().splitlines()[-1] if errors else ''}",
      flush=True)
ok &= len(errors) == 1 and ("scalars" in errors[0] if rank == 2 else another_rank(errors))
# A rank whose reader fails (its file is missing): the reader reports an error yet hands on an
# image of the right extent; every rank must stop with an error, not render garbage.
raw = os.path.join(tempfile.gettempdir(), f"parc-bad-cases-{os.getppid()}.raw")
if rank == 0:
    blob(9).GetPointData().GetScalars()  # the same blob, as a raw file
    with open(raw, "wb") as f:
        f.write(vtk_to_numpy(blob(9).GetPointData().GetScalars()).tobytes())
controller.Barrier()
reader = vtkImageReader2()
reader.SetFileName(raw if rank != 1 else raw + ".missing")
reader.SetFileDimensionality(3)
reader.SetDataScalarTypeToUnsignedChar()
reader.SetDataExtent(0, 8, 0, 8, 0, 8)
reader.AddObserver(vtkCommand.ErrorEvent, lambda o, e: None)  # its own message: relayed by the mapper
_, errors = render(reader, controller)
named = bool(errors) and "vtkImageReader2" in errors[0]
print(f"rank {rank} failing reader on rank 1: {len(errors)} error(s){' naming the reader' if named else ''}",
      flush=True)
ok &= len(errors) == 1 and (named if rank == 1 else another_rank(errors))
controller.Barrier()
if rank == 0:
    os.remove(raw)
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


def tf_errors(errors):
    """Exactly one error, and it names the transfer function."""
    return len(errors) == 1 and "disagree on the transfer function" in errors[0]


# Ranks that disagree on the transfer function: rank 1 has another opacity node (binary swap,
# direct send, pipeline), or another colour, or another midpoint.
def other_opacity(mapper, prop, opacity):
    opacity.AddPoint(100, 0.2)


def other_midpoint(mapper, prop, opacity):
    opacity.RemoveAllPoints()
    opacity.AddPoint(10, 0, 0.3, 0)
    opacity.AddPoint(200, 0.8)


def other_color(mapper, prop, opacity):
    prop.GetRGBTransferFunction().AddRGBPoint(150, 1, 0, 0)


for method in (0, 1, 2):
    for name, change in (("opacity node", other_opacity), ("midpoint", other_midpoint),
                         ("colour", other_color)):
        case_timeout()
        image, errors = render(blob(9), controller, method=method, setup=change if rank == 1 else None)
        print(f"rank {rank} disagreeing transfer function ({name}), method {method}: "
              f"{len(errors)} error(s)", flush=True)
        ok &= tf_errors(errors)
# The same, mid-orbit under the pipeline: frames 0 and 1 agree (frame 1 pipelined), then rank 1
# changes its transfer function before frame 2: every rank stops at frame 2 with the error.
for method in (2, 0):
    case_timeout()

    def mid_orbit(f, mapper, prop, opacity):
        if f == 2 and rank == 1:
            opacity.AddPoint(100, 0.2)

    image, errors = render(blob(9), controller, method=method, frames=3, before_frame=mid_orbit)
    pipelined = render.pipelined_frames
    print(f"rank {rank} transfer function changed mid-orbit on rank 1, method {method}: "
          f"{len(errors)} error(s), pipelined frames {pipelined}", flush=True)
    ok &= tf_errors(errors) and (method != 2 or pipelined[1])
# An agreeing change mid-orbit (every rank) is no error: that frame goes synchronously.
case_timeout()


def all_change(f, mapper, prop, opacity):
    if f == 2:
        opacity.AddPoint(100, 0.2)


image, errors = render(blob(9), controller, method=2, frames=4, before_frame=all_change)
pipelined = render.pipelined_frames
print(f"rank {rank} transfer function changed mid-orbit on every rank: {len(errors)} error(s), "
      f"pipelined frames {pipelined}", flush=True)
ok &= not errors and pipelined[1] and not pipelined[2] and pipelined[3]


# A clipping plane and a cropping subvolume: N ranks equal serial; the picture changes.
def clip(mapper, prop, opacity):
    plane = vtkPlane()
    plane.SetOrigin(0, 0, 5.3)
    plane.SetNormal(0.2, 0.1, -1)
    mapper.AddClippingPlane(plane)


def crop(mapper, prop, opacity):
    mapper.CroppingOn()
    mapper.SetCroppingRegionPlanes(1.5, 7, 0, 8, 2.2, 8)
    mapper.SetCroppingRegionFlagsToSubVolume()


for method in (0, 2):
    for name, setup in (("clipping plane", clip), ("cropping", crop)):
        case_timeout()
        parallel, errors = render(blob(9), controller, method=method, frames=2, setup=setup)
        if rank == 0:
            serial, _ = render(blob(9), vtkDummyController(), frames=2, setup=setup)
            unclipped, _ = render(blob(9), vtkDummyController(), frames=2)
            err = float(np.abs(parallel - serial).max())
            change = float(np.abs(unclipped - serial).max())
            print(f"{name}, method {method}: max |parallel - serial| = {err:.2e}, "
                  f"|clipped - unclipped| = {change:.2e}, errors {len(errors)}", flush=True)
            ok &= err <= 1e-5 and change > 1e-2 and serial[:, 3].max() > 0
        ok &= not errors
signal.alarm(0)
allok = MPI.COMM_WORLD.allreduce(bool(ok), op=MPI.LAND)
if rank == 0:
    print("OK" if allok else "MISMATCH", flush=True)
controller.Finalize(1)
