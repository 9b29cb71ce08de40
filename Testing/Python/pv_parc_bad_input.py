# SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
# SPDX-License-Identifier: BSD-3-Clause
"""[mpirun -np N] pvbatch pv_parc_bad_input.py PARCPlugin.so

Bad input to the "PARC Ray Cast" representation through pvbatch: each case must end in an
error that names the problem (caught from VTK's output window, or the Python exception) and
nothing drawn, and the script must go on to the next case (no crash, no hang). Then a good
render in the same view, to show the cases left nothing broken. Prints OK on rank 0."""
import sys

from paraview.simple import *  # noqa: F401,F403
from vtkmodules.vtkCommonCore import vtkOutputWindow, vtkStringOutputWindow

import vtkparc  # noqa: F401  wraps the representation's mapper for Python

LoadPlugin(sys.argv[1], remote=False, ns=globals())
view = CreateView("RenderView")
view.ViewSize = [64, 64]
failures = []

original = vtkOutputWindow.GetInstance()
original.Register(None)  # kept alive while the capturing window is installed


def say(*args):
    # pvbatch routes Python's print through the output window: print through the original.
    vtkOutputWindow.SetInstance(original)
    print(*args, flush=True)


def case(name, expected, action):
    """Runs `action` with VTK's messages captured; passes if its messages or its exception
    contain `expected` (and nothing crashed)."""
    captured = vtkStringOutputWindow()
    vtkOutputWindow.SetInstance(captured)
    try:
        action()
        text = captured.GetOutput()
    except Exception as e:  # noqa: BLE001  a clear Python error is a pass too
        text = f"{type(e).__name__}: {e}"
    vtkOutputWindow.SetInstance(original)
    ok = expected in text
    message = next((line for line in text.splitlines() if expected in line), text.strip()[:200])
    say(f"{'pass' if ok else 'MISMATCH'} {name}: {message}")
    if not ok:
        failures.append(name)


def show_as_parc(source, array=None):
    display = Show(source, view)
    display.Representation = "PARC Ray Cast"  # ValueError where the type is not offered
    if array:
        ColorBy(display, array)
    Render(view)
    Hide(source, view)
    return display


wavelet = Wavelet(WholeExtent=[0, 15, 0, 15, 0, 15])

# Polygonal data: the type is not offered, and asking for it says so.
sphere = Sphere()
if "PARC Ray Cast" in Show(sphere, view).Representation.Available:
    failures.append("polydata-available")
    say("MISMATCH polydata: PARC Ray Cast offered for polygonal data")
Hide(sphere, view)
case("polydata", "No representation was found with Name: PARC Ray Cast", lambda: show_as_parc(sphere))
# Image-like but not image data (UniformGridRepresentation also takes rectilinear grids).
grid = ProgrammableSource(OutputDataSetType="vtkRectilinearGrid", Script="""
from vtkmodules.vtkCommonCore import vtkDoubleArray
out = self.GetOutput()
out.SetDimensions(4, 4, 4)
for setter in (out.SetXCoordinates, out.SetYCoordinates, out.SetZCoordinates):
    c = vtkDoubleArray()
    for v in (0.0, 1.0, 3.0, 6.0):
        c.InsertNextValue(v)
    setter(c)
s = vtkDoubleArray()
s.SetName("s")
for i in range(64):
    s.InsertNextValue(float(i))
out.GetPointData().SetScalars(s)
""")
case("rectilinear-grid", "the input is a vtkRectilinearGrid", lambda: show_as_parc(grid, ("POINTS", "s")))
# Several components: a 3-component point array.
vectors = Calculator(Input=wavelet, ResultArrayName="vec", Function="coordsX*iHat+coordsY*jHat+RTData*kHat")
case("multi-component", "3 components", lambda: show_as_parc(vectors, ("POINTS", "vec", "Magnitude")))
# Cell data.
cells = PointDatatoCellData(Input=wavelet)
case("cell-data", "Cell scalars are not supported", lambda: show_as_parc(cells, ("CELLS", "RTData")))


# Unknown method names.
def set_property(name, value):
    display = Show(wavelet, view)
    display.Representation = "PARC Ray Cast"
    setattr(display, name, value)


for prop in ("PartitionMethod", "CompositeMethod", "ParallelMode"):
    case(f"unknown-{prop}", f"Bogus is not a valid value for attribute {prop}",
         lambda prop=prop: set_property(prop, "Bogus"))

# After all that, a good render still works.
display = Show(wavelet, view)
display.Representation = "PARC Ray Cast"
ColorBy(display, ("POINTS", "RTData"))
Render(view)
mapper = display.GetClientSideObject().GetActiveRepresentation().GetActor().GetMapper()
image = mapper.GetLastImage()
if image is None or image.GetPointData().GetArray("RGBA").GetRange(3)[1] <= 0:
    failures.append("good-render")
    say("MISMATCH good-render: nothing drawn after the bad cases")
say("OK" if not failures else "MISMATCH " + " ".join(failures))
