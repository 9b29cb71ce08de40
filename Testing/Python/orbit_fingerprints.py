# SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
# SPDX-License-Identifier: BSD-3-Clause
"""[mpirun -np N] python3 orbit_fingerprints.py DATA_DIR FINGERPRINTS.json [--record]

Renders a fixed 8-view orbit of neghip (read slice by slice from its raw file) and of the CT
head (in memory, shaded) with vtkParallelRayCastMapper and fingerprints every frame's
GetLastImage() on rank 0: SHA-256 of the float RGBA bytes and of the float depth bytes. One
process renders serially; N > 1 renders over MPI with each compositing method (binary swap,
direct send, pipeline: the orbit's later frames are pipelined). The fingerprints are compared
bit for bit with FINGERPRINTS.json, so a change meant to move code and nothing else (issue
"One frame, one path") shows any pixel it changes.

--record writes this N's entries into the file instead. Recording is for a change that is
meant to change pictures (a fix measured against the reference integrator, said in its
commit), never to make this test pass. Prints OK on rank 0, or MISMATCH with the frames that
differ."""
import hashlib
import json
import os
import sys

from mpi4py import MPI  # noqa: F401  (initialises MPI before vtkMPIController)
import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkParallelMPI import vtkMPIController

import vtkparc
from parc_test_scene import offscreen_scene, raw_reader, volume_property

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "Scripts"))
from parc_datasets import load_image  # noqa: E402

data_dir, fingerprint_file = sys.argv[1], sys.argv[2]
record = "--record" in sys.argv[3:]
controller = vtkMPIController()
controller.Initialize()
rank, size = controller.GetLocalProcessId(), controller.GetNumberOfProcesses()
methods = ["serial"] if size == 1 else ["binary-swap", "direct-send", "pipeline"]
METHOD_IDS = {"serial": 0, "binary-swap": 0, "direct-send": 1, "pipeline": 2}
WIDTH, HEIGHT = 96, 80


def orbit(centre, radius):
    """Eight (position, view up, parallel projection) views around `centre`: oblique,
    along and across the slab axis, two parallel projections, one eye inside the volume."""
    views = []
    for k in range(8):
        a = 2 * np.pi * k / 8
        position = (centre[0] + radius * np.cos(a), centre[1] + radius * np.sin(a),
                    centre[2] + 0.4 * radius * np.sin(3 * a))
        views.append((position, (0, 0, 1), k in (2, 5)))
    views[3] = ((centre[0], centre[1], centre[2] + radius), (0, 1, 0), False)   # along the slab axis
    views[6] = ((centre[0] + 0.1 * radius, centre[1], centre[2]), (0, 0, 1), False)  # eye inside
    return views


def scenes():
    """(name, source, centre, radius, PARC level). neghip at level 4, its automatic level's
    lattice (16 slabs), which its frames were recorded on: over 3 and 4 ranks the automatic
    lattice now has thinner slabs (MinimumSlabsPerRank), which moves the pieces' cuts and so
    the compositing's rounding, not the picture (MPI-render-N* checks it against serial).
    The CT head's automatic lattice (56 slabs) is the same at N <= 4."""
    neghip = raw_reader("neghip", os.path.join(data_dir, "neghip_64x64x64_uint8.raw"))
    yield "neghip", neghip, (31.5, 31.5, 31.5), 150, 4
    cthead = load_image("cthead", data_dir)
    yield "cthead", cthead, (127.5, 127.5, 112), 500, -1


def fingerprint(mapper):
    pd = mapper.GetLastImage().GetPointData()
    rgba = np.ascontiguousarray(vtk_to_numpy(pd.GetArray("RGBA")), dtype=np.float32)
    depth = np.ascontiguousarray(vtk_to_numpy(pd.GetArray("Depth")), dtype=np.float32)
    return hashlib.sha256(rgba.tobytes()).hexdigest()[:24] + ":" + hashlib.sha256(depth.tobytes()).hexdigest()[:24]


found = {}
for name, source, centre, radius, level in scenes():
    for method in methods:
        mapper = vtkparc.vtkParallelRayCastMapper()
        mapper.SetController(controller if size > 1 else None)
        mapper.SetPARCLevel(level)
        if hasattr(source, "GetOutputPort"):
            mapper.SetInputConnection(source.GetOutputPort())
        else:
            mapper.SetInputData(source)
        mapper.SetCompositeMethod(METHOD_IDS[method])
        ren, rw = offscreen_scene(mapper, volume_property(name), WIDTH, HEIGHT)
        frames = []
        for position, up, parallel in orbit(centre, radius):
            cam = ren.GetActiveCamera()
            cam.SetFocalPoint(*centre)
            cam.SetPosition(*position)
            cam.SetViewUp(*up)
            cam.SetParallelProjection(parallel)
            cam.SetParallelScale(0.35 * radius)
            cam.SetViewAngle(40)
            cam.SetClippingRange(0.01, 4 * radius)
            rw.Render()
            if rank == 0:
                frames.append(fingerprint(mapper))
        found[f"N{size}/{method}/{name}"] = frames
        del ren, rw, mapper

if rank == 0:
    known = {}
    if os.path.exists(fingerprint_file):
        with open(fingerprint_file) as f:
            known = json.load(f)
    if record:
        known.update(found)
        with open(fingerprint_file, "w") as f:
            json.dump(dict(sorted(known.items())), f, indent=1)
            f.write("\n")
        print(f"recorded {len(found)} orbits into {fingerprint_file}\nOK", flush=True)
    else:
        bad = []
        for key, frames in found.items():
            if key not in known:
                bad.append(f"{key}: no recorded fingerprints")
                continue
            differ = [k for k, (a, b) in enumerate(zip(frames, known[key])) if a != b]
            if differ or len(frames) != len(known[key]):
                bad.append(f"{key}: frames {differ} differ")
            print(f"{key}: {len(frames) - len(differ)}/{len(frames)} frames bitwise equal", flush=True)
        print("OK" if not bad else "MISMATCH " + "; ".join(bad), flush=True)
controller.Finalize(1)
