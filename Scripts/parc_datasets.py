# SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
# SPDX-License-Identifier: BSD-3-Clause
"""The volumes in Data/ and the one transfer function each is shown with, shared by the main
job, the benchmarks and the ParaView comparison (so every renderer gets the same scene)."""

from typing import NamedTuple, Tuple


class Dataset(NamedTuple):
    """One volume in Data/ and the transfer function it is shown with."""

    file: str
    """File name in Data/: raw voxels, x fastest, or the same xz-compressed (".xz")."""
    dims: Tuple[int, int, int]
    """Points along x, y and z."""
    spacing: Tuple[float, float, float]
    """Point spacing along x, y and z."""
    scalar_type: str
    """Voxel type in the file: "uchar" (8-bit) or "ushort" (16-bit)."""
    big_endian: bool
    """Byte order of 16-bit voxels in the file (True: big endian)."""
    opacity: Tuple[Tuple[float, float], ...]
    """Scalar opacity nodes (scalar, opacity), piecewise linear."""
    color: Tuple[Tuple[float, float, float, float], ...]
    """Colour nodes (scalar, r, g, b), linear in RGB."""
    shade: bool
    """Whether the volume is shaded (ambient 0.2, diffuse 0.8, specular 0.3, power 20)."""


DATASETS = {
    "neghip": Dataset(
        file="neghip_64x64x64_uint8.raw", dims=(64, 64, 64), spacing=(1, 1, 1),
        scalar_type="uchar", big_endian=False,
        opacity=((0, 0), (40, 0), (255, .6)),
        color=((0, 0, 0, 0), (40, .9, .3, .1), (120, 1, .9, .4), (255, 1, 1, 1)),
        shade=False),
    "hydrogen": Dataset(
        file="hydrogen_atom_128x128x128_uint8.raw.xz", dims=(128, 128, 128), spacing=(1, 1, 1),
        scalar_type="uchar", big_endian=False,
        opacity=((0, 0), (8, 0), (40, .08), (255, .4)),
        color=((0, 0, 0, 0), (10, .2, .4, 1), (60, .4, 1, .6), (255, 1, 1, .3)),
        shade=False),
    "engine": Dataset(
        file="engine_256x256x128_uint8.raw.xz", dims=(256, 256, 128), spacing=(1, 1, 1),
        scalar_type="uchar", big_endian=False,
        opacity=((0, 0), (70, 0), (100, .03), (170, .05), (200, .6), (255, .8)),
        color=((0, 0, 0, 0), (80, .6, .6, .7), (180, .9, .7, .4), (255, 1, 1, 1)),
        shade=False),
    "cthead": Dataset(
        file="CThead_256x256x113_uint16be.raw.xz", dims=(256, 256, 113), spacing=(1, 1, 2),
        scalar_type="ushort", big_endian=True,
        opacity=((0, 0), (500, 0), (700, .03), (1050, .03), (1250, .8), (3300, .9)),
        color=((0, 0, 0, 0), (600, .75, .45, .35), (1100, .95, .85, .75), (2000, 1, 1, .95)),
        shade=True),
}
"""Dataset name -> Dataset."""


def volume_property(name):
    """The vtkVolumeProperty dataset `name` is shown with (linear interpolation; shading where
    the table says so)."""
    ds = DATASETS[name]
    return volume_property_from({"opacity": ds.opacity, "color": ds.color, "shade": ds.shade})


def random_transfer_function(seed, scalar_range):
    """A seeded random transfer function over `scalar_range` (lo, hi), as plain numbers:
    {"opacity": [(x, a)...], "color": [(x, r, g, b)...], "shade": bool}. 2-6 opacity nodes with
    the first transparent (a background stays empty, as in most scripts), colour nodes that need
    not span the range (the usual way a colour map is written), 40% shaded. The benchmarks'
    "random scenes" are these, so a figure is not only a figure of the curated functions."""
    import random
    rng = random.Random(seed)
    lo, hi = float(scalar_range[0]), float(scalar_range[1])
    span = hi - lo
    n = rng.randint(2, 6)
    xs = sorted(rng.uniform(0.05, 1.0) for _ in range(n - 1))
    start = rng.uniform(0.0, 0.6) * xs[0]
    opacity = [(lo + start * span, 0.0)] + [(lo + x * span, rng.uniform(0.02, 0.9) ** 1.5) for x in xs]
    m = rng.randint(2, 5)
    color = [(lo + rng.uniform(0.0, 1.0) * span, rng.random(), rng.random(), rng.random()) for _ in range(m)]
    color.sort()
    return {"opacity": opacity, "color": color, "shade": rng.random() < 0.4}


def volume_property_from(tf):
    """The vtkVolumeProperty of a transfer function given as plain numbers (as
    random_transfer_function returns it): linear interpolation, shading where "shade" says so."""
    from vtkmodules.vtkCommonDataModel import vtkPiecewiseFunction
    from vtkmodules.vtkRenderingCore import vtkColorTransferFunction, vtkVolumeProperty
    color = vtkColorTransferFunction()
    for x, r, g, b in tf["color"]:
        color.AddRGBPoint(x, r, g, b)
    opacity = vtkPiecewiseFunction()
    for x, a in tf["opacity"]:
        opacity.AddPoint(x, a)
    prop = vtkVolumeProperty()
    prop.SetColor(color)
    prop.SetScalarOpacity(opacity)
    prop.SetInterpolationTypeToLinear()
    if tf["shade"]:
        prop.ShadeOn()
        prop.SetAmbient(0.2)
        prop.SetDiffuse(0.8)
        prop.SetSpecular(0.3)
        prop.SetSpecularPower(20)
    return prop


def scene_property(name, seed, scalar_range):
    """A benchmark scene's vtkVolumeProperty: dataset `name`'s curated transfer function for
    seed < 0, else the seeded random one over `scalar_range` (random_transfer_function)."""
    if seed < 0:
        return volume_property(name)
    return volume_property_from(random_transfer_function(seed, scalar_range))


def raw_reader(name, path):
    """A vtkImageReader2 over the uncompressed raw file `path` of dataset `name`; it reads only
    the slices a request asks for."""
    from vtkmodules.vtkIOImage import vtkImageReader2
    ds = DATASETS[name]
    dims = ds.dims
    reader = vtkImageReader2()
    reader.SetFileName(path)
    reader.SetFileDimensionality(3)
    if ds.scalar_type == "ushort":
        reader.SetDataScalarTypeToUnsignedShort()
    else:
        reader.SetDataScalarTypeToUnsignedChar()
    reader.SetDataByteOrderToBigEndian() if ds.big_endian else reader.SetDataByteOrderToLittleEndian()
    reader.SetDataExtent(0, dims[0] - 1, 0, dims[1] - 1, 0, dims[2] - 1)
    # The files have no header. Said explicitly: otherwise vtkImageReader2 works it out from the
    # file's size, with a stat() of the file for every row it seeks to (2% of a re-balancing
    # orbit's time at 8 ranks).
    reader.SetHeaderSize(0)
    reader.SetDataSpacing(*ds.spacing)
    reader.FileLowerLeftOn()  # the files store the first row at the bottom
    return reader


def load_image(name, data_dir):
    """Dataset `name` from `data_dir` (raw or .xz) as vtkImageData with point scalars."""
    import lzma
    import os
    import numpy as np
    from vtkmodules.util.numpy_support import numpy_to_vtk
    from vtkmodules.vtkCommonDataModel import vtkImageData
    ds = DATASETS[name]
    path = os.path.join(data_dir, ds.file)
    raw = lzma.open(path).read() if path.endswith(".xz") else open(path, "rb").read()
    dtype = np.dtype(np.uint16 if ds.scalar_type == "ushort" else np.uint8).newbyteorder(">" if ds.big_endian else "<")
    values = np.frombuffer(raw, dtype=dtype).astype(dtype.newbyteorder("="))
    image = vtkImageData()
    image.SetDimensions(*ds.dims)
    image.SetSpacing(*ds.spacing)
    array = numpy_to_vtk(values, deep=True)
    array.SetName(name)
    image.GetPointData().SetScalars(array)
    return image


def offscreen_scene(mapper, prop, width, height):
    """(renderer, window) with one volume of `mapper` and `prop`, rendering off screen."""
    from vtkmodules.vtkRenderingCore import vtkRenderer, vtkRenderWindow, vtkVolume
    import vtkmodules.vtkRenderingOpenGL2  # noqa: F401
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
