# SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
# SPDX-License-Identifier: BSD-3-Clause
"""The scene the MPI and pvbatch render checks share: neghip from its raw file, its transfer
function (as in Scripts/parc_datasets.py), and an off-screen window around a volume."""
import os
import sys

from vtkmodules.vtkCommonDataModel import vtkPiecewiseFunction
from vtkmodules.vtkIOImage import vtkImageReader2
from vtkmodules.vtkRenderingCore import (vtkColorTransferFunction, vtkRenderer, vtkRenderWindow, vtkVolume,
                                         vtkVolumeProperty)
import vtkmodules.vtkRenderingOpenGL2  # noqa: F401

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "Scripts"))
from parc_datasets import DATASETS  # noqa: E402


def neghip_reader(raw):
    """A reader of the raw file that reads only the slices it is asked for."""
    r = vtkImageReader2()
    r.SetFileName(raw)
    r.SetFileDimensionality(3)
    r.SetDataScalarTypeToUnsignedChar()
    r.SetDataExtent(0, 63, 0, 63, 0, 63)
    r.FileLowerLeftOn()
    return r


def volume_property(dataset="neghip"):
    _, _, _, _, _, onodes, cnodes, _ = DATASETS[dataset]
    color = vtkColorTransferFunction()
    for x, r, g, b in cnodes:
        color.AddRGBPoint(x, r, g, b)
    opacity = vtkPiecewiseFunction()
    for x, a in onodes:
        opacity.AddPoint(x, a)
    prop = vtkVolumeProperty()
    prop.SetColor(color)
    prop.SetScalarOpacity(opacity)
    prop.SetInterpolationTypeToLinear()
    return prop


def offscreen_scene(mapper, prop, width, height):
    """(renderer, window) with one volume of `mapper` and `prop`, rendering off screen."""
    volume = vtkVolume()
    volume.SetMapper(mapper)
    volume.SetProperty(prop)
    ren = vtkRenderer()
    ren.AddVolume(volume)
    rw = vtkRenderWindow()
    rw.SetSize(width, height)
    rw.SetOffScreenRendering(1)
    rw.AddRenderer(ren)
    return ren, rw
