# SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
# SPDX-License-Identifier: BSD-3-Clause
"""[mpirun -np N] pvbatch pv_parc_representation.py PARCPlugin.so neghip.raw baseline.png
       [--source raw|vti] [--mode "PARC Slabs"|"ParaView Pieces"] [--seed S] [--write-baseline]

The "PARC Ray Cast" representation in pvbatch, as a user would drive it: Show a reader of
neghip, SetRepresentationType, a colour and an opacity map, Render, SaveScreenshot. The reader
is ParaView's raw ImageReader (collective under MPI: PARC Slabs falls back to ParaView's pieces)
or, with --source vti, an XML image data reader of the same volume written here first (reads
each rank's slab on its own: PARC Slabs balances). Rank 0 (the pvbatch client) checks

1. the type is offered for the image (Representation.Available);
2. the screenshot against the baseline PNG (recorded serially: the same picture for every N)
   and against the window of a standalone vtkParallelRayCastMapper rendering the same scene
   (transfer function built here from the same numbers, not taken from ParaView), both to
   the PNG tolerances;
3. with PARC Slabs, the representation's composited float image against the standalone one,
   to FLOAT_TOLERANCE (early termination off, so the parallel image equals the serial one);
4. after an edit of the transfer function to a seeded random one (parc_datasets), that the
   picture follows: it changes, and equals the standalone render of the new function.

Prints OK on rank 0."""
import argparse
import os
import sys

import numpy as np
import paraview.simple
from paraview import servermanager as sm
from paraview.simple import *  # noqa: F401,F403
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkOutputWindow, vtkStringOutputWindow
from vtkmodules.vtkIOImage import vtkPNGReader
from vtkmodules.vtkRenderingCore import vtkWindowToImageFilter

import vtkparc
from parc_test_scene import last_image, neghip_reader, offscreen_scene

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "Scripts"))
from parc_datasets import DATASETS, random_transfer_function, volume_property_from  # noqa: E402

# Per channel of the float image (0..1): parallel = serial to 5e-7 in the mapper's own tests;
# ParaView's colour and opacity functions (vtkPVDiscretizableColorTransferFunction, nodes with
# midpoint and sharpness) tabulate the same nodes as VTK's to ~3e-5.
FLOAT_TOLERANCE = 1e-4
# Per channel of the 8-bit screenshot (0..255). Serially the screenshot equals the standalone
# window exactly. With N ranks ParaView draws through IceT (the ranks' framebuffers composited
# over a transparent background, 8 bits a channel, then put over the background), which moves
# a few hundred channels of semi-transparent pixels by up to ~30 levels even where the float
# images are equal, for ParaView's own "Volume" representation as much as for this one (max
# 31 between 1 and 2 ranks on this scene). Measured here at N = 2, 4: mean 0.18-0.25, 99.5th
# percentile 8-9, max 30-46. So: the mean over the image, and the 99.5th percentile, which a
# seam (a line of wrong pixels across the volume, 0.5% of a 128 x 128 image) would exceed.
PNG_MEAN_TOLERANCE = 0.5
PNG_P995_TOLERANCE = 24.0

parser = argparse.ArgumentParser()
parser.add_argument("plugin")
parser.add_argument("raw")
parser.add_argument("baseline")
parser.add_argument("--source", choices=("raw", "vti"), default="raw")
parser.add_argument("--mode", default="PARC Slabs")
parser.add_argument("--seed", type=int, default=5)  # a shaded one: gradients across rank boundaries
parser.add_argument("--write-baseline", action="store_true")
args = parser.parse_args()
LoadPlugin(args.plugin, remote=False, ns=globals())
paraview.simple._DisableFirstRenderCameraReset()  # the camera below, not a reset one
ranks = sm.vtkProcessModule.GetProcessModule().GetNumberOfLocalPartitions()
SIZE = 128
BACKGROUND = (0.1, 0.1, 0.15)
failures = []


def check(ok, what):
    print(f"{'pass' if ok else 'MISMATCH'} ranks={ranks} {args.source} {args.mode}: {what}", flush=True)
    if not ok:
        failures.append(what)


if args.source == "vti":
    from vtkmodules.vtkIOXML import vtkXMLImageDataWriter
    vti = os.path.join(os.environ.get("TMPDIR", "/tmp"), f"pv_parc_rep_{os.getpid()}.vti")
    raw_source = neghip_reader(args.raw)  # kept alive: an output port does not keep its producer
    writer = vtkXMLImageDataWriter()
    writer.SetInputConnection(raw_source.GetOutputPort())
    writer.SetFileName(vti)
    writer.Write()
    reader = XMLImageDataReader(FileName=[vti])
else:
    reader = ImageReader(FileNames=[args.raw], DataScalarType="unsigned char", DataExtent=[0, 63, 0, 63, 0, 63],
                         FileLowerLeft=1)
view = CreateView("RenderView")
view.ViewSize = [SIZE, SIZE]
view.OrientationAxesVisibility = 0
view.UseColorPaletteForBackground = 0
view.Background = list(BACKGROUND)
view.UseLight = 0  # no light kit: the renderer's own headlight, as in the standalone window
CAMERA = {"Position": (100, 80, 140), "FocalPoint": (31.5, 31.5, 31.5), "ViewUp": (0, 0, 1), "ViewAngle": 30}
for key, value in CAMERA.items():
    setattr(view, "Camera" + key, list(value) if isinstance(value, tuple) else value)

display = Show(reader, view)
check("PARC Ray Cast" in display.Representation.Available, "offered among " + str(display.Representation.Available))
display.SetRepresentationType("PARC Ray Cast")
display.ParallelMode = args.mode
display.EarlyRayTermination = 0
display.ScalarOpacityUnitDistance = 1.0  # what volume_property_from's functions assume
ColorBy(display, ("POINTS", "ImageFile"))
lut = GetColorTransferFunction("ImageFile")
otf = GetOpacityTransferFunction("ImageFile")
lut.AutomaticRescaleRangeMode = "Never"
lut.ColorSpace = "RGB"  # linear in RGB, as vtkColorTransferFunction's default
lut.Discretize = 0


def apply(tf):
    """The transfer function `tf` (plain numbers) on the ParaView display."""
    lut.RGBPoints = [v for node in tf["color"] for v in node]
    otf.Points = [v for x, a in tf["opacity"] for v in (x, a, 0.5, 0.0)]
    display.Shade = 1 if tf["shade"] else 0
    display.Ambient, display.Diffuse, display.Specular, display.SpecularPower = 0.2, 0.8, 0.3, 20.0


def standalone(tf):
    """The standalone mapper's float RGBA (H, W, 4) of the same scene, serial, and its window's
    8-bit picture (H, W, 3) over the same background."""
    mapper = vtkparc.vtkParallelRayCastMapper()
    mapper.SetController(None)
    source = neghip_reader(args.raw)
    mapper.SetInputConnection(source.GetOutputPort())
    mapper.EarlyRayTerminationOff()
    ren, rw = offscreen_scene(mapper, volume_property_from(tf), SIZE, SIZE)
    ren.SetBackground(*BACKGROUND)
    camera = ren.GetActiveCamera()
    for key, value in CAMERA.items():
        getattr(camera, "Set" + key)(*(value if isinstance(value, tuple) else (value,)))
    ren.ResetCameraClippingRange()
    rw.Render()
    grab = vtkWindowToImageFilter()
    grab.SetInput(rw)
    grab.Update()
    picture = vtk_to_numpy(grab.GetOutput().GetPointData().GetScalars()).reshape(SIZE, SIZE, -1)
    return last_image(mapper)[0], picture[:, :, :3].astype(float)


def screenshot(name):
    path = os.path.join(os.environ.get("TMPDIR", "/tmp"), f"pv_parc_rep_{os.getpid()}_{name}.png")
    SaveScreenshot(path, view, ImageResolution=[SIZE, SIZE], TransparentBackground=0)
    return path


def load_png(path):
    r = vtkPNGReader()
    r.SetFileName(path)
    r.Update()
    w, h, _ = r.GetOutput().GetDimensions()
    return vtk_to_numpy(r.GetOutput().GetPointData().GetScalars()).reshape(h, w, -1)[:, :, :3].astype(float)


def png_close(a, b, what):
    d = np.abs(a - b)
    mean, p995 = float(d.mean()), float(np.percentile(d, 99.5))
    check(mean <= PNG_MEAN_TOLERANCE and p995 <= PNG_P995_TOLERANCE,
          f"{what}: mean |diff| {mean:.3f} (<= {PNG_MEAN_TOLERANCE}), 99.5th pct {p995:.1f} "
          f"(<= {PNG_P995_TOLERANCE}), max {d.max():.0f}")


def representation_image():
    mapper = display.GetClientSideObject().GetActiveRepresentation().GetActor().GetMapper()
    return last_image(mapper)[0]


def render_and_check(tf, label, baseline=None):
    apply(tf)
    fallback = args.source == "raw" and args.mode == "PARC Slabs" and ranks > 1 and baseline is not None
    if fallback:
        # ParaView's raw reader is collective under MPI: the representation must say it renders
        # ParaView's pieces instead (rank 0's representation says it here, in this process).
        original = vtkOutputWindow.GetInstance()
        original.Register(None)
        captured = vtkStringOutputWindow()
        vtkOutputWindow.SetInstance(captured)
    Render(view)
    if fallback:
        vtkOutputWindow.SetInstance(original)
        check("Rendering the pieces ParaView distributed instead" in captured.GetOutput(),
              "the collective raw reader made PARC Slabs fall back to ParaView's pieces, with a warning")
    shot = load_png(screenshot(label))
    reference, picture = standalone(tf)
    png_close(shot, picture, f"{label}: screenshot vs standalone mapper's window")
    if baseline is not None:
        png_close(shot, load_png(baseline), f"{label}: screenshot vs baseline {os.path.basename(baseline)}")
    mine = representation_image()
    if ranks == 1 or (args.mode == "PARC Slabs" and args.source == "vti"):
        # Rank 0 holds the composited image of all ranks (not with ParaView's pieces: its own).
        err = float(np.abs(mine - reference).max())
        check(err <= FLOAT_TOLERANCE and reference[:, :, 3].max() > 0.05,
              f"{label}: float image vs standalone max |diff| {err:.2e} (<= {FLOAT_TOLERANCE})")
    return shot


neghip = DATASETS["neghip"]
curated = {"opacity": neghip.opacity, "color": neghip.color, "shade": neghip.shade}
if args.write_baseline:
    apply(curated)
    Render(view)
    SaveScreenshot(args.baseline, view, ImageResolution=[SIZE, SIZE], TransparentBackground=0)
    print(f"wrote {args.baseline}")
else:
    first = render_and_check(curated, "curated", args.baseline)
    edited = random_transfer_function(args.seed, (0, 255))
    second = render_and_check(edited, f"edited (random seed {args.seed}, shade {edited['shade']})")
    change = float(np.abs(first - second).mean())
    check(change > 2.0, f"the transfer function edit changed the picture (mean |diff| {change:.1f} > 2)")
    if ranks == 1:
        # The float render through the plugin's EXR writer proxy: a source holding the
        # representation's last image, saved by extension, read back by its header.
        exr = os.path.join(os.environ.get("TMPDIR", "/tmp"), f"pv_parc_rep_{os.getpid()}.exr")
        holder = PVTrivialProducer()
        holder.GetClientSideObject().SetOutput(
            display.GetClientSideObject().GetActiveRepresentation().GetActor().GetMapper().GetLastImage())
        SaveData(exr, proxy=holder)
        with open(exr, "rb") as fh:
            header = fh.read(4096)
        os.remove(exr)
        check(header[:4] == b"\x76\x2f\x31\x01" and all(c in header for c in (b"R\0", b"A\0", b"Z\0")),
              "SaveData(.exr) through the PARC EXR writer proxy: an OpenEXR file with R, G, B, A, Z")
    if args.source == "vti":
        os.remove(vti)
    print("OK" if not failures else "MISMATCH " + "; ".join(failures), flush=True)
