# SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
# SPDX-License-Identifier: BSD-3-Clause
"""[mpirun -np N] pvbatch Benchmarks/pv_volume_orbit.py <dataset> <raw file> <size> <frames>

ParaView's own volume rendering of the same scene as Scripts/parc_render.py (same data, same
transfer function, same orbit), for comparison. Prints "PVFRAME <median ms>"."""
import os
import statistics
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "Scripts"))
from parc_datasets import DATASETS  # noqa: E402
from paraview.simple import *  # noqa: E402,F401,F403

dataset, raw, size, frames = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4])
ds = DATASETS[dataset]
dims, spacing = ds.dims, ds.spacing
reader = ImageReader(FileNames=[raw], DataScalarType="unsigned short" if ds.scalar_type == "ushort" else "unsigned char",
                     DataByteOrder="BigEndian" if ds.big_endian else "LittleEndian",
                     DataExtent=[0, dims[0] - 1, 0, dims[1] - 1, 0, dims[2] - 1], DataSpacing=list(spacing),
                     FileLowerLeft=1)
view = CreateView("RenderView")
view.ViewSize = [size, size]
view.OrientationAxesVisibility = 0
view.Background = [0.1, 0.1, 0.15]
display = Show(reader, view)
display.SetRepresentationType("Volume")
ColorBy(display, ("POINTS", "ImageFile"))
ctf = GetColorTransferFunction("ImageFile")
ctf.RGBPoints = [v for node in ds.color for v in node]
otf = GetOpacityTransferFunction("ImageFile")
otf.Points = [v for x, a in ds.opacity for v in (x, a, 0.5, 0.0)]
display.Shade = 1 if ds.shade else 0
centre = [0.5 * (d - 1) * s for d, s in zip(dims, spacing)]
radius = 1.2 * max((d - 1) * s for d, s in zip(dims, spacing))
times = []
for k in range(frames + 1):
    cam = view.GetActiveCamera()
    cam.SetFocalPoint(*centre)
    cam.SetViewUp(0, 0, -1 if dataset == "cthead" else 1)
    cam.SetPosition(centre[0], centre[1] - 2.5 * radius, centre[2])
    cam.Azimuth(360.0 * max(k - 1, 0) / frames + 20)
    cam.Elevation(20)
    cam.OrthogonalizeViewUp()
    cam.SetViewAngle(30)
    view.ResetCameraClippingRange() if hasattr(view, "ResetCameraClippingRange") else None
    t = time.perf_counter()
    Render(view)
    if k > 0:  # the first render is the warm-up
        times.append(1e3 * (time.perf_counter() - t))
print(f"PVFRAME {statistics.median(times):.2f}", flush=True)
Delete(view)
del view, display
