# SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
# SPDX-License-Identifier: BSD-3-Clause
"""The volumes in Data/ and the one transfer function each is shown with, shared by the main
job, the benchmarks and the ParaView comparison (so every renderer gets the same scene)."""

# name: (file, dims, spacing, scalar type, big endian, opacity nodes, colour nodes, shade)
DATASETS = {
    "neghip": ("neghip_64x64x64_uint8.raw", (64, 64, 64), (1, 1, 1), "uchar", False,
               ((0, 0), (40, 0), (255, .6)), ((0, 0, 0, 0), (40, .9, .3, .1), (120, 1, .9, .4), (255, 1, 1, 1)), False),
    "hydrogen": ("hydrogen_atom_128x128x128_uint8.raw.xz", (128, 128, 128), (1, 1, 1), "uchar", False,
                 ((0, 0), (8, 0), (40, .08), (255, .4)), ((0, 0, 0, 0), (10, .2, .4, 1), (60, .4, 1, .6), (255, 1, 1, .3)),
                 False),
    "engine": ("engine_256x256x128_uint8.raw.xz", (256, 256, 128), (1, 1, 1), "uchar", False,
               ((0, 0), (70, 0), (100, .03), (170, .05), (200, .6), (255, .8)),
               ((0, 0, 0, 0), (80, .6, .6, .7), (180, .9, .7, .4), (255, 1, 1, 1)), False),
    "cthead": ("CThead_256x256x113_uint16be.raw.xz", (256, 256, 113), (1, 1, 2), "ushort", True,
               ((0, 0), (500, 0), (700, .03), (1050, .03), (1250, .8), (3300, .9)),
               ((0, 0, 0, 0), (600, .75, .45, .35), (1100, .95, .85, .75), (2000, 1, 1, .95)), True),
}


def volume_property(name):
    """The vtkVolumeProperty dataset `name` is shown with (linear interpolation; shading where
    the table says so)."""
    from vtkmodules.vtkCommonDataModel import vtkPiecewiseFunction
    from vtkmodules.vtkRenderingCore import vtkColorTransferFunction, vtkVolumeProperty
    _, _, _, _, _, onodes, cnodes, shade = DATASETS[name]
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
    if shade:
        prop.ShadeOn()
        prop.SetAmbient(0.2)
        prop.SetDiffuse(0.8)
        prop.SetSpecular(0.3)
        prop.SetSpecularPower(20)
    return prop


def raw_reader(name, path):
    """A vtkImageReader2 over the uncompressed raw file `path` of dataset `name`; it reads only
    the slices a request asks for."""
    from vtkmodules.vtkIOImage import vtkImageReader2
    _, dims, spacing, kind, big, _, _, _ = DATASETS[name]
    reader = vtkImageReader2()
    reader.SetFileName(path)
    reader.SetFileDimensionality(3)
    reader.SetDataScalarTypeToUnsignedShort() if kind == "ushort" else reader.SetDataScalarTypeToUnsignedChar()
    reader.SetDataByteOrderToBigEndian() if big else reader.SetDataByteOrderToLittleEndian()
    reader.SetDataExtent(0, dims[0] - 1, 0, dims[1] - 1, 0, dims[2] - 1)
    reader.SetDataSpacing(*spacing)
    reader.FileLowerLeftOn()  # the files store the first row at the bottom
    return reader


def load_image(name, data_dir):
    """Dataset `name` from `data_dir` (raw or .xz) as vtkImageData with point scalars."""
    import lzma
    import os
    import numpy as np
    from vtkmodules.util.numpy_support import numpy_to_vtk
    from vtkmodules.vtkCommonDataModel import vtkImageData
    file, dims, spacing, kind, big, _, _, _ = DATASETS[name]
    path = os.path.join(data_dir, file)
    raw = lzma.open(path).read() if path.endswith(".xz") else open(path, "rb").read()
    dtype = np.dtype(np.uint16 if kind == "ushort" else np.uint8).newbyteorder(">" if big else "<")
    values = np.frombuffer(raw, dtype=dtype).astype(dtype.newbyteorder("="))
    image = vtkImageData()
    image.SetDimensions(*dims)
    image.SetSpacing(*spacing)
    array = numpy_to_vtk(values, deep=True)
    array.SetName(name)
    image.GetPointData().SetScalars(array)
    return image
