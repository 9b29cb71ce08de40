# SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
# SPDX-License-Identifier: BSD-3-Clause
"""Volume rendering with the "PARC Ray Cast" representation in pvbatch: copy and adapt.

    pvbatch Examples/pvbatch_parc_ray_cast.py                       # serial
    mpirun -np 4 pvbatch Examples/pvbatch_parc_ray_cast.py          # 4 ranks
    # options: --plugin PATH (default build/lib/paraview-plugins/PARCPlugin/PARCPlugin.so),
    #          --out DIR (default .), --exr (also the float render as OpenEXR; needs vtkparc
    #          on PYTHONPATH: PYTHONPATH=build/lib/python3.11/site-packages)

Writes parc_ray_cast.png (and parc_ray_cast.exr). Under mpirun each rank reads and renders its
own part of the volume: with this .vti reader the mapper's balanced slabs ("PARC Slabs");
ParaView's raw ImageReader reads collectively under MPI, and then the representation renders
ParaView's own pieces and lets ParaView composite them (it says so once)."""
import argparse
import os

from paraview.simple import *  # noqa: F401,F403

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
parser = argparse.ArgumentParser()
parser.add_argument("--plugin", default=os.path.join(ROOT, "build", "lib", "paraview-plugins", "PARCPlugin",
                                                     "PARCPlugin.so"))
parser.add_argument("--out", default=".")
parser.add_argument("--exr", action="store_true")
args = parser.parse_args()

# 1. Load the plugin (on every rank: remote=False in pvbatch, where the client is rank 0).
LoadPlugin(args.plugin, remote=False, ns=globals())

# 2. Open a volume. Here the neghip raw file, saved once as .vti (a reader that gives each rank
#    exactly the extent it asks for); any image data reader or source works.
#    (This script runs on rank 0 only, so the file is written here with plain VTK.)
from vtkmodules.vtkIOImage import vtkImageReader2
from vtkmodules.vtkIOXML import vtkXMLImageDataWriter
vti = os.path.join(os.path.abspath(args.out), "neghip.vti")
raw = vtkImageReader2()
raw.SetFileName(os.path.join(ROOT, "Data", "neghip_64x64x64_uint8.raw"))
raw.SetFileDimensionality(3)
raw.SetDataScalarTypeToUnsignedChar()
raw.SetDataExtent(0, 63, 0, 63, 0, 63)
raw.FileLowerLeftOn()
writer = vtkXMLImageDataWriter()
writer.SetInputConnection(raw.GetOutputPort())
writer.SetFileName(vti)
writer.Write()
volume = XMLImageDataReader(FileName=[vti])

# 3. Show it with PARC Ray Cast, coloured by its scalars.
view = CreateView("RenderView")
view.ViewSize = [512, 512]
view.OrientationAxesVisibility = 0
display = Show(volume, view)
display.SetRepresentationType("PARC Ray Cast")
ColorBy(display, ("POINTS", "ImageFile"))
display.PARCLevel = 4                    # 2^4 cubes per axis; -1 picks them
display.PartitionMethod = "MinMax"       # or "Naive", "MinSquaredDeviation"
display.CompositeMethod = "BinarySwap"   # or "DirectSend", "Pipeline"

# 4. A colour map and an opacity map (the colour map editor's functions).
lut = GetColorTransferFunction("ImageFile")
lut.ApplyPreset("Black-Body Radiation", True)
lut.RescaleTransferFunction(0.0, 255.0)
opacity = GetOpacityTransferFunction("ImageFile")
opacity.Points = [0, 0, 0.5, 0, 40, 0, 0.5, 0, 255, 0.6, 0.5, 0]   # (value, opacity, midpoint, sharpness)

# 5. Camera, render, screenshot.
view.CameraPosition = [160, 120, 200]
view.CameraFocalPoint = [31.5, 31.5, 31.5]
view.CameraViewUp = [0, 0, 1]
Render(view)
SaveScreenshot(os.path.join(args.out, "parc_ray_cast.png"), view, ImageResolution=[512, 512])
print("wrote", os.path.join(args.out, "parc_ray_cast.png"))

# 6. Optional: the float render (premultiplied RGBA + depth) as OpenEXR. Rank 0's mapper holds
#    the whole composited picture when it rendered serially or with PARC Slabs; with ParaView's
#    pieces it holds only rank 0's piece, so nothing is written then.
if args.exr:
    import vtkparc  # wraps the mapper and the writer for Python
    from paraview import servermanager as sm
    mapper = display.GetClientSideObject().GetActiveRepresentation().GetActor().GetMapper()
    ranks = sm.vtkProcessModule.GetProcessModule().GetNumberOfLocalPartitions()
    controller = mapper.GetController()
    whole = ranks == 1 or (controller is not None and controller.GetNumberOfProcesses() > 1)
    if whole and mapper.GetLastImage() is not None:
        writer = vtkparc.vtkPARCEXRWriter()
        writer.SetInputData(mapper.GetLastImage())
        writer.SetFileName(os.path.join(args.out, "parc_ray_cast.exr"))
        writer.Write()
        print("wrote", os.path.join(args.out, "parc_ray_cast.exr"))
    else:
        print("no EXR: rank 0 rendered only its own piece (ParaView Pieces); read a .vti or run serially")
