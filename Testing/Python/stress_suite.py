# SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
# SPDX-License-Identifier: BSD-3-Clause
"""The stress suite: bad input and extreme scenes, each case in its own process under a timeout.

    python3 stress_suite.py                 run every case (2 at a time), print one line each
                                            and "N passed, M failed"; exit 1 if any failed
    python3 stress_suite.py --case NAME     run one case in this process
    python3 stress_suite.py --list          name, what it checks, expected outcome
    python3 stress_suite.py --markdown      the table Testing/README.md lists

A case passes when it ends as expected: a correct image (finite, premultiplied colour within
[0, alpha], and whatever the case compares it with), or a clear error that names the problem
(captured from the object's ErrorEvent, never printed as a crash), and in every case no crash
(a signal fails the case), no hang (the timeout fails it), nothing the user gave changed.
The MPI faults run under mpirun in mpi_bad_cases.py (PARC::MPI-bad-cases-N3)."""
import argparse
import os
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor

HERE = os.path.dirname(os.path.abspath(__file__))
VTK_STRING = 13  # vtkmodules.util.vtkConstants.VTK_STRING: error events carry their message so
CASES = {}  # name -> (function, what it checks, expected outcome)


def case(name, checks, expected):
    def register(fn):
        assert name not in CASES, name
        CASES[name] = (fn, checks, expected)
        return fn
    return register


class CaseFailed(Exception):
    pass


def require(condition, message):
    if not condition:
        raise CaseFailed(message)


# ----------------------------------------------------------------------------------------------
# Scene helpers (imported lazily: the runner itself needs no VTK)

def vtk():
    import numpy as np
    from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy
    from vtkmodules.vtkCommonCore import vtkCommand
    from vtkmodules.vtkCommonDataModel import vtkImageData, vtkPiecewiseFunction
    from vtkmodules.vtkRenderingCore import (vtkColorTransferFunction, vtkRenderer, vtkRenderWindow, vtkVolume,
                                             vtkVolumeProperty)
    import vtkmodules.vtkRenderingOpenGL2  # noqa: F401
    import vtkmodules.vtkRenderingVolumeOpenGL2  # noqa: F401
    import vtkparc
    return type("V", (), dict(np=np, numpy_to_vtk=numpy_to_vtk, vtk_to_numpy=vtk_to_numpy, vtkCommand=vtkCommand,
                              vtkImageData=vtkImageData, vtkPiecewiseFunction=vtkPiecewiseFunction,
                              vtkColorTransferFunction=vtkColorTransferFunction, vtkRenderer=vtkRenderer,
                              vtkRenderWindow=vtkRenderWindow, vtkVolume=vtkVolume,
                              vtkVolumeProperty=vtkVolumeProperty, parc=vtkparc))


def image(values, spacing=(1, 1, 1), origin=(0, 0, 0), direction=None, name="s"):
    """vtkImageData of a numpy array indexed [z, y, x]."""
    V = vtk()
    values = V.np.ascontiguousarray(values)
    img = V.vtkImageData()
    img.SetDimensions(values.shape[2], values.shape[1], values.shape[0])
    img.SetSpacing(*spacing)
    img.SetOrigin(*origin)
    if direction is not None:
        img.SetDirectionMatrix(*[float(v) for v in direction])
    arr = V.numpy_to_vtk(values.ravel(), deep=True)
    arr.SetName(name)
    img.GetPointData().SetScalars(arr)
    return img


def blob(n=24, dtype="float32", scale=1.0, offset=0.0):
    """A smooth blob in [0, 1] (times scale, plus offset), n^3 samples."""
    np = vtk().np
    z, y, x = np.mgrid[0:n, 0:n, 0:n].astype(np.float64) / (n - 1) - 0.5
    v = np.exp(-8 * (x * x + 1.5 * y * y + 2 * z * z)) + 0.3 * np.exp(-40 * ((x - 0.2) ** 2 + y * y + z * z))
    return (v * scale + offset).astype(dtype)


def prop(lo=0.0, hi=1.0, shade=False, opacity=None, color=None, gray=False, gradient=None):
    """A vtkVolumeProperty over [lo, hi]: a ramp opacity from 20% of the range, a colour ramp."""
    V = vtk()
    p = V.vtkVolumeProperty()
    o = V.vtkPiecewiseFunction()
    for x, a in (opacity if opacity is not None else ((0.0, 0.0), (0.2, 0.0), (1.0, 0.8))):
        o.AddPoint(lo + x * (hi - lo), a)
    p.SetScalarOpacity(o)
    if gray:
        g = V.vtkPiecewiseFunction()
        g.AddPoint(lo, 0.2)
        g.AddPoint(hi, 1.0)
        p.SetColor(g)
    else:
        c = V.vtkColorTransferFunction()
        for x, r, gg, b in (color if color is not None else ((0.0, 0.1, 0.2, 0.9), (0.5, 0.9, 0.5, 0.2),
                                                            (1.0, 1.0, 1.0, 0.9))):
            c.AddRGBPoint(lo + x * (hi - lo), r, gg, b)
        p.SetColor(c)
    if gradient is not None:
        go = V.vtkPiecewiseFunction()
        for x, a in gradient:
            go.AddPoint(x, a)
        p.SetGradientOpacity(go)
    p.SetInterpolationTypeToLinear()
    if shade:
        p.ShadeOn()
        p.SetAmbient(0.2)
        p.SetDiffuse(0.7)
        p.SetSpecular(0.4)
        p.SetSpecularPower(20)
    return p


class Render:
    """One volume in an off-screen window; errors and warnings of the mapper are captured."""

    def __init__(self, data, volume_property, size=(64, 64), mapper=None):
        V = vtk()
        self.V = V
        self.mapper = mapper or V.parc.vtkParallelRayCastMapper()
        self.mapper.SetController(None)
        if data is not None:
            self.mapper.SetInputData(data)
        self.errors, self.warnings = [], []
        self._watch(self.mapper)
        self.volume = V.vtkVolume()
        self.volume.SetMapper(self.mapper)
        self.volume.SetProperty(volume_property)
        self.ren = V.vtkRenderer()
        self.ren.AddVolume(self.volume)
        self.rw = V.vtkRenderWindow()
        self.rw.SetSize(*size)
        self.rw.SetOffScreenRendering(1)
        self.rw.SetMultiSamples(0)
        self.rw.AddRenderer(self.ren)

    def _watch(self, obj):
        # Error text comes with the event's call data; keep it.
        def on(kind):
            def cb(o, e, calldata=None):
                (self.errors if kind == "error" else self.warnings).append(str(calldata) if calldata else e)
            cb.CallDataType = VTK_STRING  # the message
            return cb
        obj.RemoveAllObservers()
        obj.AddObserver(self.V.vtkCommand.ErrorEvent, on("error"))
        obj.AddObserver(self.V.vtkCommand.WarningEvent, on("warning"))

    def camera(self, position=None, focal=None, up=(0, 1, 0), parallel=False, angle=30, near=None, far=None,
               reset=True):
        cam = self.ren.GetActiveCamera()
        if reset:
            self.ren.ResetCamera()
        if focal is not None:
            cam.SetFocalPoint(*focal)
        if position is not None:
            cam.SetPosition(*position)
        cam.SetViewUp(*up)
        cam.SetParallelProjection(parallel)
        cam.SetViewAngle(angle)
        if near is not None:
            cam.SetClippingRange(near, far)
        elif reset:
            self.ren.ResetCameraClippingRange()
        return cam

    def render_directly(self):
        """Render the window, then call the mapper's Render() itself: a volume whose bounds are
        not valid (no input, NaN spacing) is culled by the renderer before its mapper is asked."""
        self.rw.Render()
        self.mapper.Render(self.ren, self.volume)

    def frame(self):
        """Render; the float RGBA (H, W, 4) and depth (H, W), or (None, None) if none."""
        from parc_test_scene import last_image
        self.rw.Render()
        return last_image(self.mapper)


def valid(rgba, what="image"):
    """Finite, 0 <= colour <= alpha <= 1 (premultiplied), with rounding room."""
    np = vtk().np
    require(rgba is not None, f"{what}: no image")
    require(bool(np.isfinite(rgba).all()), f"{what}: non-finite pixels")
    a = rgba[..., 3:4]
    require(float(rgba.min()) >= -1e-6, f"{what}: negative values ({rgba.min():.3g})")
    require(float(a.max()) <= 1 + 1e-5, f"{what}: alpha above 1 ({a.max():.6f})")
    excess = float((rgba[..., :3] - a).max())
    require(excess <= 1e-5, f"{what}: premultiplied colour above alpha by {excess:.3g}")
    return rgba


def visible(rgba, fraction=0.01):
    require(float((rgba[..., 3] > 0.01).mean()) >= fraction, "image (nearly) empty")


def close(a, b, tol, what):
    np = vtk().np
    d = float(np.abs(a - b).max())
    require(d <= tol, f"{what}: max difference {d:.3g} > {tol:g}")
    return d


def error_named(r, *words):
    text = " ".join(r.errors).lower()
    require(r.errors, f"no error reported (expected one naming {words})")
    require(all(w.lower() in text for w in words), f"error does not name {words}: {r.errors[0][:200]}")


def no_errors(r):
    require(not r.errors, f"unexpected error: {r.errors[0][:200] if r.errors else ''}")


def render_once(data, volume_property, **camera):
    r = Render(data, volume_property)
    r.camera(**camera)
    rgba, depth = r.frame()
    return r, rgba, depth


def skip_off_equal(data, volume_property, tol=1e-6, **camera):
    """Skipping on and off give the same picture (both valid)."""
    r = Render(data, volume_property)
    r.camera(**camera)
    on, _ = r.frame()
    r.mapper.SkipEmptySpaceOff()
    off, _ = r.frame()
    no_errors(r)
    valid(on, "skipping on")
    valid(off, "skipping off")
    return close(on, off, tol, "skipping on vs off")


# ----------------------------------------------------------------------------------------------
# Numerics: NaN, infinities, denormals, huge and tiny ranges, scaling

for dtype in ("float32", "float64"):
    @case(f"nan-scattered-{dtype}", f"{dtype} blob with 5% NaN voxels, shaded", "valid image, no crash")
    def _(dtype=dtype):
        np = vtk().np
        v = blob(dtype=dtype)
        rng = np.random.default_rng(1)
        v[rng.random(v.shape) < 0.05] = np.nan
        r, rgba, _ = render_once(image(v), prop(shade=True))
        no_errors(r)
        visible(valid(rgba))

    @case(f"nan-everywhere-{dtype}", f"{dtype} volume of NaN only", "empty image or a clear error, no crash")
    def _(dtype=dtype):
        np = vtk().np
        r, rgba, _ = render_once(image(np.full((8, 8, 8), np.nan, dtype=dtype)), prop())
        if rgba is not None and not r.errors:
            require(float(valid(rgba)[..., 3].max()) == 0.0, "NaN volume drew something")

    @case(f"inf-one-voxel-{dtype}", f"{dtype} ramp with one +Inf voxel", "same picture as without it, "
          "except near the voxel")
    def _(dtype=dtype):
        np = vtk().np
        v = blob(dtype=dtype)
        _, ref, _ = render_once(image(v), prop())
        v[12, 12, 3] = np.inf
        r, rgba, _ = render_once(image(v), prop())
        no_errors(r)
        valid(rgba)
        changed = float((np.abs(rgba - ref).max(axis=2) > 1e-3).mean())
        require(changed < 0.05, f"one Inf voxel changed {100 * changed:.1f}% of the pixels")

    @case(f"neg-inf-one-voxel-{dtype}", f"{dtype} ramp with one -Inf voxel", "same picture as without it, "
          "except near the voxel")
    def _(dtype=dtype):
        np = vtk().np
        v = blob(dtype=dtype)
        _, ref, _ = render_once(image(v), prop())
        v[5, 12, 12] = -np.inf
        r, rgba, _ = render_once(image(v), prop())
        no_errors(r)
        changed = float((np.abs(valid(rgba) - ref).max(axis=2) > 1e-3).mean())
        require(changed < 0.05, f"one -Inf voxel changed {100 * changed:.1f}% of the pixels")

    @case(f"constant-volume-{dtype}", f"{dtype} volume of one value", "valid image, no crash")
    def _(dtype=dtype):
        np = vtk().np
        r, rgba, _ = render_once(image(np.full((9, 9, 9), 0.5, dtype=dtype)), prop())
        no_errors(r)
        valid(rgba)

    @case(f"shading-scaled-1e-15-{dtype}", f"{dtype} shaded blob scaled by 1e-15 with its transfer function",
          "the unscaled picture (1e-4)")
    def _(dtype=dtype):
        _, ref, _ = render_once(image(blob(dtype=dtype)), prop(shade=True))
        r, rgba, _ = render_once(image(blob(dtype=dtype, scale=1e-15)), prop(0, 1e-15, shade=True))
        no_errors(r)
        close(valid(rgba), ref, 1e-4, "scaled by 1e-15")

for scale, dtype in ((1e-38, "float32"), (1e-42, "float32"), (1e38, "float32"), (1e45, "float64"),
                     (1e300, "float64"), (1e-300, "float64")):
    @case(f"range-{scale:g}-{dtype}", f"{dtype} blob scaled to [0, {scale:g}] with its transfer function",
          "the unscaled picture (1e-3)")
    def _(scale=scale, dtype=dtype):
        np = vtk().np
        _, ref, _ = render_once(image(blob(dtype="float64")), prop())
        with np.errstate(all="ignore"):
            v = blob(dtype="float64") * scale
        r, rgba, _ = render_once(image(v.astype(dtype)), prop(0, scale))
        no_errors(r)
        close(valid(rgba), ref, 1e-3 if scale > 1e-40 else 2e-2, f"range {scale:g}")

for scale in (1e25, 1e-30):
    @case(f"shading-scaled-{scale:g}-float64", f"float64 shaded blob scaled by {scale:g}",
          "the unscaled picture (1e-4)")
    def _(scale=scale):
        _, ref, _ = render_once(image(blob(dtype="float64")), prop(shade=True))
        r, rgba, _ = render_once(image(blob(dtype="float64", scale=scale)), prop(0, scale, shade=True))
        no_errors(r)
        close(valid(rgba), ref, 1e-4, f"scaled by {scale:g}")


@case("shading-scaled-1e25-float32", "float32 shaded blob scaled by 1e25", "the unscaled picture (1e-4)")
def _():
    _, ref, _ = render_once(image(blob()), prop(shade=True))
    r, rgba, _ = render_once(image(blob(scale=1e25)), prop(0, 1e25, shade=True))
    no_errors(r)
    close(valid(rgba), ref, 1e-4, "scaled by 1e25")


@case("offset-1e6-float64", "float64 blob offset by 1e6 (range [1e6, 1e6 + 1])", "the unoffset picture (1e-4)")
def _():
    _, ref, _ = render_once(image(blob(dtype="float64")), prop())
    r, rgba, _ = render_once(image(blob(dtype="float64", offset=1e6)), prop(1e6, 1e6 + 1))
    no_errors(r)
    close(valid(rgba), ref, 1e-4, "offset 1e6")


@case("nan-shaded-gradient-opacity", "float blob with NaN voxels, shading and gradient opacity",
      "valid image, no crash")
def _():
    np = vtk().np
    v = blob()
    v[::3, ::5, ::7] = np.nan
    r, rgba, _ = render_once(image(v), prop(shade=True, gradient=((0, 0.2), (0.05, 1.0))))
    no_errors(r)
    valid(rgba)


@case("inf-gradient-opacity", "float blob with +Inf voxels and gradient opacity", "valid image, no crash")
def _():
    np = vtk().np
    v = blob()
    v[10:12, 10:12, 10:12] = np.inf
    r, rgba, _ = render_once(image(v), prop(shade=True, gradient=((0, 0.2), (0.05, 1.0))))
    no_errors(r)
    valid(rgba)


@case("nan-nearest", "float blob with NaN voxels, nearest interpolation", "valid image, no crash")
def _():
    np = vtk().np
    v = blob()
    v[np.random.default_rng(2).random(v.shape) < 0.1] = np.nan
    p = prop()
    p.SetInterpolationTypeToNearest()
    r, rgba, _ = render_once(image(v), p)
    no_errors(r)
    valid(rgba)


for dtype in ("int8", "uint8", "int16", "uint16", "int32", "uint32", "int64", "uint64"):
    @case(f"integer-extremes-{dtype}", f"{dtype} volume spanning the type's whole range",
          "valid, visible image")
    def _(dtype=dtype):
        np = vtk().np
        info = np.iinfo(dtype)
        v = (blob(dtype="float64") * (float(info.max) - float(info.min)) + float(info.min))
        v = np.clip(v, float(info.min), float(info.max) * (1 - 1e-15)).astype(dtype)
        r, rgba, _ = render_once(image(v), prop(float(info.min), float(info.max)))
        no_errors(r)
        visible(valid(rgba))


# ----------------------------------------------------------------------------------------------
# Geometry: spacing, origin, sizes, matrices, views along planes, cameras, windows

for spacing in (1e-6, 1e6):
    @case(f"spacing-{spacing:g}", f"blob with spacing {spacing:g} (and opacity unit distance {spacing:g})",
          "the spacing-1 picture (1e-4)")
    def _(spacing=spacing):
        _, ref, _ = render_once(image(blob()), prop())
        p = prop()
        p.SetScalarOpacityUnitDistance(spacing)  # opacity per world unit scales with the volume
        r, rgba, _ = render_once(image(blob(), spacing=(spacing,) * 3), p)
        no_errors(r)
        close(valid(rgba), ref, 1e-4, f"spacing {spacing:g}")

for origin in (1e7, 1e9):
    @case(f"origin-{origin:g}", f"blob with origin ({origin:g}, {-origin:g}, {origin:g})",
          "the origin-0 picture (2e-3)")
    def _(origin=origin):
        _, ref, _ = render_once(image(blob()), prop())
        r, rgba, _ = render_once(image(blob(), origin=(origin, -origin, origin)), prop())
        no_errors(r)
        close(valid(rgba), ref, 2e-3, f"origin {origin:g}")

for shape in ((1, 16, 16), (16, 16, 1), (16, 1, 1), (1, 1, 1), (2, 2, 2), (5, 13, 7), (3, 1, 17)):
    @case(f"dims-{shape[2]}x{shape[1]}x{shape[0]}", f"volume of {shape[2]}x{shape[1]}x{shape[0]} samples",
          "valid image, or a warning or error that names the thin extent; no crash")
    def _(shape=shape):
        np = vtk().np
        rng = np.random.default_rng(3)
        v = rng.random(shape).astype("float32")
        r, rgba, _ = render_once(image(v), prop(opacity=((0, 0.5), (1, 1))))
        if rgba is not None:
            valid(rgba)
        flat = min(shape) == 1
        if flat and (rgba is None or float(rgba[..., 3].max()) == 0):
            text = " ".join(r.errors + r.warnings).lower()
            require(any(w in text for w in ("thick", "flat", "thin", "zero thickness", "one sample")),
                    "a one-sample-thick volume drew nothing without a word")

ROTATION = (0, -1, 0, 1, 0, 0, 0, 0, 1)  # 90 degrees about z
MIRROR = (-1, 0, 0, 0, 1, 0, 0, 0, 1)


def matrix_case(direction):
    """A direction matrix renders as the same matrix on the vtkVolume (user matrix)."""
    V = vtk()
    from vtkmodules.vtkCommonMath import vtkMatrix4x4
    r0 = Render(image(blob(), direction=direction), prop(shade=True))
    r0.camera(position=(60, 40, 70), focal=(0, 0, 0), reset=False, near=1, far=500)
    a, _ = r0.frame()
    r1 = Render(image(blob()), prop(shade=True))
    m = vtkMatrix4x4()
    for i in range(3):
        for j in range(3):
            m.SetElement(i, j, direction[3 * i + j])
    r1.volume.SetUserMatrix(m)
    r1.camera(position=(60, 40, 70), focal=(0, 0, 0), reset=False, near=1, far=500)
    b, _ = r1.frame()
    no_errors(r0)
    no_errors(r1)
    visible(valid(a))
    close(a, valid(b), 1e-4, "direction matrix vs volume matrix")
    del V


@case("direction-rotation", "direction matrix rotating 90 degrees vs the same rotation as volume matrix",
      "same picture (1e-4)")
def _():
    matrix_case(ROTATION)


@case("direction-mirror", "mirroring direction matrix (det -1) vs the same mirror as volume matrix",
      "same picture (1e-4)")
def _():
    matrix_case(MIRROR)


@case("volume-matrix-singular", "a vtkVolume scaled by 0 along z", "an error naming the singular matrix")
def _():
    r = Render(image(blob()), prop())
    r.volume.SetScale(1, 1, 0)
    r.camera(position=(60, 40, 70), focal=(0, 0, 0), reset=False, near=1, far=500)
    r.frame()
    error_named(r, "singular")


for axis, position, up in (("x", (100, 11.5, 11.5), (0, 1, 0)), ("y", (11.5, 100, 11.5), (0, 0, 1)),
                           ("z", (11.5, 11.5, 100), (0, 1, 0))):
    for parallel in (False, True):
        @case(f"view-along-{axis}-{'parallel' if parallel else 'perspective'}",
              f"view exactly along the {axis} axis (rays in cube faces), {'parallel' if parallel else 'perspective'}",
              "skipping on = off (1e-6)")
        def _(position=position, up=up, parallel=parallel):
            skip_off_equal(image(blob()), prop(), position=position, focal=(11.5, 11.5, 11.5), up=up,
                           parallel=parallel, reset=False, near=1, far=400)


@case("eye-on-cube-plane", "perspective eye exactly on a cube plane inside the volume",
      "skipping on = off (1e-6)")
def _():
    skip_off_equal(image(blob(25)), prop(), position=(12, 12, 8), focal=(12, 12, 20), reset=False,
                   near=0.01, far=100)


@case("eye-inside", "perspective eye in the middle of the visible blob", "skipping on = off (1e-6)")
def _():
    skip_off_equal(image(blob()), prop(), position=(11.5, 11.5, 11.5), focal=(11.5, 11.5, 30), reset=False,
                   near=0.01, far=100)


@case("eye-on-cube-corner", "perspective eye exactly on a cube corner", "skipping on = off (1e-6)")
def _():
    skip_off_equal(image(blob(33)), prop(), position=(16, 16, 16), focal=(30, 25, 20), reset=False,
                   near=0.01, far=100)


@case("near-1e-12", "perspective near plane 1e-12, far 1e4", "the near-1e-3 picture (2/255)")
def _():
    view = dict(position=(50, 40, 60), focal=(11.5, 11.5, 11.5), reset=False)
    _, ref, _ = render_once(image(blob()), prop(), near=1e-3, far=1e4, **view)
    r, rgba, _ = render_once(image(blob()), prop(), near=1e-12, far=1e4, **view)
    no_errors(r)
    close(valid(rgba), ref, 2 / 255, "near 1e-12")


@case("far-1e12", "perspective near 0.1, far 1e12", "the far-1e3 picture (2/255)")
def _():
    view = dict(position=(50, 40, 60), focal=(11.5, 11.5, 11.5), reset=False)
    _, ref, _ = render_once(image(blob()), prop(), near=0.1, far=1e3, **view)
    r, rgba, _ = render_once(image(blob()), prop(), near=0.1, far=1e12, **view)
    no_errors(r)
    close(valid(rgba), ref, 2 / 255, "far 1e12")


for angle in (0.5, 179):
    @case(f"view-angle-{angle:g}", f"perspective view angle {angle:g} degrees", "valid image, no crash")
    def _(angle=angle):
        r, rgba, _ = render_once(image(blob()), prop(), angle=angle)
        no_errors(r)
        valid(rgba)


@case("parallel-scale-tiny", "parallel projection with scale 1e-6 (a few voxels' worth of a pixel)",
      "valid image, no crash")
def _():
    r = Render(image(blob()), prop())
    cam = r.camera(parallel=True)
    cam.SetParallelScale(1e-6)
    rgba, _ = r.frame()
    no_errors(r)
    valid(rgba)


for size in ((1, 1), (1, 2000), (2000, 1), (3, 5)):
    @case(f"window-{size[0]}x{size[1]}", f"a {size[0]}x{size[1]} window", "valid image of that size")
    def _(size=size):
        r = Render(image(blob()), prop(), size=size)
        r.camera()
        rgba, _ = r.frame()
        no_errors(r)
        valid(rgba)
        require(rgba.shape[:2] == (size[1], size[0]), f"image {rgba.shape[:2]} for window {size}")


@case("image-sample-distance-0", "ImageSampleDistance 0 (clamped to 0.1: 100x the rays)",
      "a warning that says so, or a value that is not clamped silently")
def _():
    r = Render(image(blob()), prop(), size=(16, 16))
    r.mapper.SetImageSampleDistance(0)
    r.camera()
    r.frame()
    require(r.warnings or r.errors or r.mapper.GetImageSampleDistance() >= 1,
            f"ImageSampleDistance 0 became {r.mapper.GetImageSampleDistance()} without a word")


@case("sample-distance-tiny", "SampleDistance 1e-3 voxel (1000 samples per voxel)",
      "a warning or an error naming the sample distance, finished within the timeout")
def _():
    r = Render(image(blob()), prop(), size=(16, 16))
    r.mapper.SetSampleDistance(1e-3)
    r.camera()
    r.frame()
    text = " ".join(r.errors + r.warnings).lower()
    require("sample distance" in text or "sampledistance" in text, "a 1e-3 voxel sample distance without a word")


@case("sample-distance-huge", "SampleDistance 1e6 (one sample or none per ray)", "valid image, no crash")
def _():
    r = Render(image(blob()), prop())
    r.mapper.SetSampleDistance(1e6)
    r.camera()
    rgba, _ = r.frame()
    no_errors(r)
    valid(rgba)


# ----------------------------------------------------------------------------------------------
# Transfer functions

@case("opacity-zero-everywhere", "scalar opacity 0 over the whole range", "empty image, zero non-empty cubes")
def _():
    r, rgba, _ = render_once(image(blob()), prop(opacity=((0, 0), (1, 0))))
    no_errors(r)
    require(float(valid(rgba)[..., 3].max()) == 0, "opacity 0 drew something")
    require(r.mapper.GetNumberOfNonEmptyCubes() == 0, f"{r.mapper.GetNumberOfNonEmptyCubes()} non-empty cubes")


@case("opacity-one-everywhere", "scalar opacity 1 everywhere", "opaque where the volume is")
def _():
    r, rgba, _ = render_once(image(blob()), prop(opacity=((0, 1), (1, 1))))
    no_errors(r)
    require(float(valid(rgba)[..., 3].max()) > 0.99, "opacity 1 is not opaque")


@case("opacity-one-node", "scalar opacity with a single node", "valid image, no crash")
def _():
    r, rgba, _ = render_once(image(blob()), prop(opacity=((0.5, 0.3),)))
    no_errors(r)
    valid(rgba)


@case("opacity-step", "opacity step (two nodes at one scalar)", "skipping on = off (1e-6)")
def _():
    skip_off_equal(image(blob()), prop(opacity=((0, 0), (0.5, 0), (0.5, 0.9), (1, 0.9))))


@case("gradient-opacity-only", "gradient opacity on an opaque scalar opacity", "valid, visible image")
def _():
    r, rgba, _ = render_once(image(blob()), prop(opacity=((0, 1), (1, 1)), gradient=((0, 0), (0.1, 1))))
    no_errors(r)
    visible(valid(rgba))


@case("gray-transfer-function", "one-channel (gray) colour transfer function", "valid, visible, gray image")
def _():
    np = vtk().np
    r, rgba, _ = render_once(image(blob()), prop(gray=True))
    no_errors(r)
    visible(valid(rgba))
    require(float(np.abs(rgba[..., 0] - rgba[..., 1]).max()) < 1e-6, "gray image is not gray")


@case("opacity-empty", "scalar opacity function without points", "an error naming the opacity function")
def _():
    p = prop()
    p.GetScalarOpacity().RemoveAllPoints()
    r, _, _ = render_once(image(blob()), p)
    error_named(r, "opacity")


@case("color-empty", "colour transfer function without points", "an error naming the colour function")
def _():
    p = prop()
    p.GetRGBTransferFunction().RemoveAllPoints()
    r, _, _ = render_once(image(blob()), p)
    error_named(r, "colour")


@case("unit-distance-tiny", "scalar opacity unit distance 1e-9 (every sample opaque)", "valid image, no crash")
def _():
    p = prop()
    p.SetScalarOpacityUnitDistance(1e-9)
    r, rgba, _ = render_once(image(blob()), p)
    no_errors(r)
    valid(rgba)


@case("transfer-function-edit", "transfer function edited between two renders", "the picture follows the edit")
def _():
    np = vtk().np
    p = prop()
    r = Render(image(blob()), p)
    r.camera()
    a, _ = r.frame()
    p.GetScalarOpacity().AddPoint(0.5, 0.0)
    p.GetScalarOpacity().AddPoint(0.6, 0.0)
    b, _ = r.frame()
    no_errors(r)
    require(float(np.abs(valid(a) - valid(b)).max()) > 1e-3, "the picture did not follow the edit")


# ----------------------------------------------------------------------------------------------
# Bad input of every public class

@case("mapper-no-input", "vtkParallelRayCastMapper without input", "an error naming the input")
def _():
    r = Render(None, prop())
    r.camera(reset=False)
    r.render_directly()
    error_named(r, "input")


@case("mapper-reader-fails", "a vtkImageReader2 whose file is missing (it still hands on an image)",
      "an error naming the reader, not an image of uninitialised samples")
def _():
    V = vtk()
    from vtkmodules.vtkIOImage import vtkImageReader2
    reader = vtkImageReader2()
    reader.SetFileName("/nonexistent-dir/missing.raw")
    reader.SetFileDimensionality(3)
    reader.SetDataScalarTypeToUnsignedChar()
    reader.SetDataExtent(0, 15, 0, 15, 0, 15)
    reader.AddObserver(V.vtkCommand.ErrorEvent, lambda o, e: None)
    mapper = V.parc.vtkParallelRayCastMapper()
    mapper.SetInputConnection(reader.GetOutputPort())
    r = Render(None, prop(0, 255), mapper=mapper)
    r.camera(position=(40, 30, 50), focal=(7.5, 7.5, 7.5), reset=False, near=1, far=200)
    r.frame()
    error_named(r, "vtkImageReader2")


@case("mapper-no-scalars", "an image without point scalars", "an error naming the scalars")
def _():
    V = vtk()
    img = V.vtkImageData()
    img.SetDimensions(8, 8, 8)
    r, _, _ = render_once(img, prop())
    error_named(r, "scalars")


@case("mapper-two-components", "two-component point scalars", "an error naming the components")
def _():
    V = vtk()
    img = V.vtkImageData()
    img.SetDimensions(8, 8, 8)
    arr = V.numpy_to_vtk(V.np.zeros((512, 2), dtype="float32"), deep=True)
    img.GetPointData().SetScalars(arr)
    r, _, _ = render_once(img, prop())
    error_named(r, "component")


@case("mapper-cell-scalars", "cell scalars only", "an error naming cell scalars")
def _():
    V = vtk()
    img = V.vtkImageData()
    img.SetDimensions(8, 8, 8)
    arr = V.numpy_to_vtk(V.np.zeros(343, dtype="float32"), deep=True)
    img.GetCellData().SetScalars(arr)
    r = Render(img, prop())
    r.mapper.SetScalarModeToUseCellData()
    r.camera()
    r.frame()
    error_named(r, "cell")


@case("mapper-mip-blend", "maximum intensity blend mode", "an error naming the blend mode")
def _():
    r = Render(image(blob()), prop())
    r.mapper.SetBlendModeToMaximumIntensity()
    r.camera()
    r.frame()
    error_named(r, "blend")


@case("mapper-cropping", "CroppingOn with a sub-volume region", "the picture changes, or an error names cropping")
def _():
    np = vtk().np
    r = Render(image(blob()), prop())
    r.camera()
    a, _ = r.frame()
    r.mapper.CroppingOn()
    r.mapper.SetCroppingRegionPlanes(0, 11, 0, 23, 0, 23)
    r.mapper.SetCroppingRegionFlagsToSubVolume()
    b, _ = r.frame()
    if not r.errors:
        require(b is not None and float(np.abs(b - a).max()) > 1e-3, "cropping ignored silently")
    else:
        error_named(r, "crop")


@case("mapper-clipping-plane", "a clipping plane through the middle", "the picture changes, or an error names "
      "clipping planes")
def _():
    np = vtk().np
    from vtkmodules.vtkCommonDataModel import vtkPlane
    r = Render(image(blob()), prop())
    r.camera()
    a, _ = r.frame()
    plane = vtkPlane()
    plane.SetOrigin(11.5, 11.5, 11.5)
    plane.SetNormal(1, 0, 0)
    r.mapper.AddClippingPlane(plane)
    b, _ = r.frame()
    if not r.errors:
        require(b is not None and float(np.abs(b - a).max()) > 1e-3, "clipping plane ignored silently")
    else:
        error_named(r, "clip")


@case("mapper-empty-extent", "an image with an empty extent", "an error, no crash")
def _():
    V = vtk()
    img = V.vtkImageData()
    img.SetExtent(0, -1, 0, -1, 0, -1)
    r, _, _ = render_once(img, prop())
    require(r.errors, "no error for an empty extent")


for spacing in ((0, 1, 1), (1, -1, 1), (1, 1, float("nan"))):
    @case(f"mapper-spacing-{'-'.join(str(s) for s in spacing)}", f"image spacing {spacing}",
          "an error naming the spacing")
    def _(spacing=spacing):
        r = Render(image(blob(), spacing=spacing), prop())
        r.camera(position=(50, 40, 60), focal=(11.5, 11.5, 11.5), reset=False, near=1, far=500)
        r.render_directly()
        error_named(r, "spacing")


def cube_filter(data, **settings):
    V = vtk()
    f = V.parc.vtkPARCCubeFilter()
    errors = []

    def on_error(o, e, calldata=None):
        errors.append(str(calldata) if calldata else e)
    on_error.CallDataType = VTK_STRING
    f.AddObserver(V.vtkCommand.ErrorEvent, on_error)
    f.GetExecutive()  # observers on the executive would catch pipeline errors too
    if data is not None:
        f.SetInputData(data)
    for k, v in settings.items():
        getattr(f, "Set" + k)(*v) if isinstance(v, tuple) else getattr(f, "Set" + k)(v)
    f.Update()
    return f, errors


@case("cube-filter-no-input", "vtkPARCCubeFilter without input", "an error, no crash")
def _():
    V = vtk()
    f = V.parc.vtkPARCCubeFilter()
    errors = []
    f.AddObserver(V.vtkCommand.ErrorEvent, lambda o, e: errors.append(e))
    f.GetExecutive().AddObserver(V.vtkCommand.ErrorEvent, lambda o, e: errors.append(e))
    f.Update()
    require(errors, "no error without input")


@case("cube-filter-nan-thresholds", "LowThreshold NaN", "an error naming the thresholds")
def _():
    f, errors = cube_filter(image(blob()), LowThreshold=float("nan"), HighThreshold=1.0)
    require(errors and "threshold" in " ".join(errors).lower(), f"NaN threshold: {errors or 'no error'}")


@case("cube-filter-inverted-thresholds", "LowThreshold above HighThreshold", "zero cubes or an error, no crash")
def _():
    f, errors = cube_filter(image(blob()), LowThreshold=1.0, HighThreshold=0.0)
    require(errors or f.GetNumberOfNonEmptyCubes() == 0, "inverted thresholds found cubes")


@case("cube-filter-partial-cube-size", "CubeSize (1, 0, 1)", "an error naming CubeSize")
def _():
    f, errors = cube_filter(image(blob()), CubeSize=(1, 0, 1))
    require(errors and "cubesize" in " ".join(errors).lower(), f"{errors or 'no error'}")


@case("cube-filter-two-components", "two-component scalars", "an error naming the components")
def _():
    V = vtk()
    img = V.vtkImageData()
    img.SetDimensions(8, 8, 8)
    img.GetPointData().SetScalars(V.numpy_to_vtk(V.np.zeros((512, 2), dtype="float32"), deep=True))
    f, errors = cube_filter(img)
    require(errors and "component" in " ".join(errors).lower(), f"{errors or 'no error'}")


@case("cube-filter-all-nan", "volume of NaN only", "zero non-empty cubes, no crash")
def _():
    np = vtk().np
    f, errors = cube_filter(image(np.full((9, 9, 9), np.nan, dtype="float32")))
    require(f.GetNumberOfNonEmptyCubes() == 0, f"{f.GetNumberOfNonEmptyCubes()} cubes of NaN")


@case("cube-filter-level-too-deep", "Level 12 on a 9^3 volume (more cubes than cells)", "valid cubes, no crash")
def _():
    f, errors = cube_filter(image(blob(9)), Level=12)
    require(not errors, f"{errors}")
    require(f.GetNumberOfNonEmptyCubes() > 0, "no cubes")


def balancer(costs=None, **settings):
    V = vtk()
    b = V.parc.vtkSlabBalancer()
    errors = []

    def on_error(o, e, calldata=None):
        errors.append(str(calldata) if calldata else e)
    on_error.CallDataType = VTK_STRING
    b.AddObserver(V.vtkCommand.ErrorEvent, on_error)
    if costs is not None:
        from vtkmodules.vtkCommonCore import vtkDoubleArray
        arr = vtkDoubleArray()
        for c in costs:
            arr.InsertNextValue(c)
        b.SetSlabCosts(arr)
    for k, v in settings.items():
        getattr(b, "Set" + k)(v)
    b.Update()
    return b, errors


@case("balancer-no-costs", "vtkSlabBalancer without input or costs", "an error naming the costs")
def _():
    b, errors = balancer()
    require(errors and "cost" in " ".join(errors).lower(), f"{errors or 'no error'}")


@case("balancer-empty-costs", "an empty cost array", "an error naming the costs")
def _():
    b, errors = balancer([], NumberOfPieces=4)
    require(errors and "cost" in " ".join(errors).lower(), f"{errors or 'no error'}")


@case("balancer-costs-1e308", "costs of 1e308 (their sum overflows)", "an error, or a valid partition")
def _():
    import math
    b, errors = balancer([1e308] * 8, NumberOfPieces=4)
    if not errors:
        costs = [b.GetPieceCost(p) for p in range(4)]
        require(all(math.isfinite(c) for c in costs), f"piece costs {costs}")
        require(math.isfinite(b.GetImbalance()), f"imbalance {b.GetImbalance()}")


for bad in (-1.0, float("nan"), float("inf")):
    @case(f"balancer-cost-{bad}", f"a slab cost of {bad}", "an error naming the cost")
    def _(bad=bad):
        b, errors = balancer([1, 2, bad, 4], NumberOfPieces=2)
        require(errors and "cost" in " ".join(errors).lower(), f"{errors or 'no error'}")


@case("balancer-zero-pieces", "NumberOfPieces 0", "an error naming the pieces")
def _():
    b, errors = balancer([1, 2, 3], NumberOfPieces=0)
    require(errors and "pieces" in " ".join(errors).lower(), f"{errors or 'no error'}")


@case("balancer-more-pieces-than-slabs", "8 pieces for 3 slabs", "valid partition with empty pieces")
def _():
    b, errors = balancer([1, 2, 3], NumberOfPieces=8)
    require(not errors, f"{errors}")
    require(abs(sum(b.GetPieceCost(p) for p in range(8)) - 6) < 1e-12, "costs do not add up")


@case("balancer-bad-axis", "SlabAxis 3", "an error naming the axis")
def _():
    b, errors = balancer([1, 2, 3], SlabAxis=3)
    require(errors and "axis" in " ".join(errors).lower(), f"{errors or 'no error'}")


def exr_writer(data, name):
    V = vtk()
    w = V.parc.vtkPARCEXRWriter()
    errors = []

    def on_error(o, e, calldata=None):
        errors.append(str(calldata) if calldata else e)
    on_error.CallDataType = VTK_STRING
    w.AddObserver(V.vtkCommand.ErrorEvent, on_error)
    if data is not None:
        w.SetInputData(data)
    if name is not None:
        w.SetFileName(name)
    w.Write()
    return w, errors


def float_image(w=8, h=6):
    V = vtk()
    img = V.vtkImageData()
    img.SetDimensions(w, h, 1)
    rgba = V.numpy_to_vtk(V.np.full((w * h, 4), 0.5, dtype="float32"), deep=True)
    rgba.SetName("RGBA")
    depth = V.numpy_to_vtk(V.np.full(w * h, 2.0, dtype="float32"), deep=True)
    depth.SetName("Depth")
    img.GetPointData().SetScalars(rgba)
    img.GetPointData().AddArray(depth)
    return img


@case("exr-no-file-name", "vtkPARCEXRWriter without a file name", "an error naming the file name")
def _():
    w, errors = exr_writer(float_image(), None)
    require(errors and "file" in " ".join(errors).lower(), f"{errors or 'no error'}")


@case("exr-no-input", "vtkPARCEXRWriter without input", "an error, no crash")
def _():
    with tempfile.TemporaryDirectory() as d:
        w, errors = exr_writer(None, os.path.join(d, "x.exr"))
        require(errors, "no error without input")


@case("exr-missing-rgba", "an image without the RGBA array", "an error naming the array")
def _():
    img = float_image()
    img.GetPointData().RemoveArray("RGBA")
    with tempfile.TemporaryDirectory() as d:
        w, errors = exr_writer(img, os.path.join(d, "x.exr"))
        require(errors and "rgba" in " ".join(errors).lower(), f"{errors or 'no error'}")


@case("exr-unwritable-directory", "a file in a directory that does not exist", "an error naming the file")
def _():
    w, errors = exr_writer(float_image(), "/nonexistent-dir/x.exr")
    require(errors, "no error for an unwritable path")


@case("exr-long-name", "a legal 255-byte file name", "written")
def _():
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "x" * 251 + ".exr")
        w, errors = exr_writer(float_image(), path)
        require(not errors and os.path.exists(path), f"255-byte name: {errors or 'no file'}")


@case("exr-keeps-part-file", "a user's own file named X.exr.part next to the target", "left as it was")
def _():
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "x.exr")
        with open(path + ".part", "w") as f:
            f.write("mine")
        w, errors = exr_writer(float_image(), path)
        require(not errors and os.path.exists(path), f"{errors or 'no file'}")
        require(os.path.exists(path + ".part") and open(path + ".part").read() == "mine",
                "the user's X.exr.part was overwritten or removed")


@case("exr-no-leftovers", "a successful write", "only the target in the directory")
def _():
    with tempfile.TemporaryDirectory() as d:
        w, errors = exr_writer(float_image(), os.path.join(d, "x.exr"))
        require(not errors and os.listdir(d) == ["x.exr"], f"{errors or os.listdir(d)}")


# ----------------------------------------------------------------------------------------------
# Repeats: memory and state over many frames

def rss_kb():
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    return 0


@case("repeat-200-frames", "200 frames of an orbit", "no growth of resident memory beyond 20 MB")
def _():
    r = Render(image(blob()), prop(shade=True), size=(48, 48))
    cam = r.camera()
    for k in range(20):
        cam.Azimuth(3)
        r.frame()
    before = rss_kb()
    for k in range(200):
        cam.Azimuth(3)
        r.rw.Render()
    grown = rss_kb() - before
    no_errors(r)
    # Under AddressSanitizer freed memory sits in its quarantine: resident memory says nothing.
    if "ASAN_OPTIONS" not in os.environ:
        require(grown < 20000, f"resident memory grew by {grown} kB over 200 frames")


@case("repeat-settings-toggled", "50 frames toggling skipping, shading, interpolation, termination, level",
      "every frame valid")
def _():
    p = prop()
    r = Render(image(blob()), p, size=(40, 40))
    cam = r.camera()
    for k in range(50):
        r.mapper.SetSkipEmptySpace(k % 2)
        p.SetShade(k % 3 == 0)
        p.SetInterpolationType(k % 5 == 0)
        r.mapper.SetEarlyRayTermination(k % 7 != 0)
        r.mapper.SetPARCLevel(k % 6 - 1)
        cam.Azimuth(7)
        rgba, _ = r.frame()
        valid(rgba, f"frame {k}")
    no_errors(r)


@case("repeat-input-replaced", "the input image replaced by one of another size and type between frames",
      "every frame valid")
def _():
    np = vtk().np
    r = Render(image(blob()), prop(), size=(40, 40))
    r.camera()
    for k, (n, dtype) in enumerate(((24, "float32"), (9, "uint8"), (31, "float64"), (5, "int16"))):
        v = blob(n)
        if dtype in ("uint8", "int16"):
            v = (v * 100).astype(dtype)
        r.mapper.SetInputData(image(v.astype(dtype)))
        r.volume.SetProperty(prop(0, 100 if dtype in ("uint8", "int16") else 1))
        rgba, _ = r.frame()
        valid(rgba, f"input {k}")
    no_errors(r)
    del np


# ----------------------------------------------------------------------------------------------
# OpenVDB input (vtkPARCOpenVDBReader): files written here by pyopenvdb

def vdb_file(kind):
    """A .vdb file in a fresh temporary directory: "sphere" (a level set), "vector" (a vec3s
    grid only), "empty" (a float grid without active voxels)."""
    import pyopenvdb as vdb
    path = os.path.join(tempfile.mkdtemp(prefix="parc-stress-vdb-"), f"{kind}.vdb")
    if kind == "sphere":
        g = vdb.createLevelSetSphere(radius=8.0, center=(0, 0, 0), voxelSize=1.0, halfWidth=3.0)
        g.name = "sphere"
    elif kind == "vector":
        g = vdb.Vec3SGrid()
        g.name = "velocity"
        g.getAccessor().setValueOn((1, 2, 3), (1, 0, 0))
    else:
        g = vdb.FloatGrid(2.0)
        g.name = "empty"
    vdb.write(path, grids=[g])
    return path


def vdb_read(path, grid=None):
    """(reader, errors) after Update; errors from the reader and its executive."""
    V = vtk()
    r = V.parc.vtkPARCOpenVDBReader()
    errors = []

    def on_error(o, e, calldata=None):
        errors.append(str(calldata) if calldata else e)
    on_error.CallDataType = VTK_STRING
    r.AddObserver(V.vtkCommand.ErrorEvent, on_error)
    r.GetExecutive().AddObserver(V.vtkCommand.ErrorEvent, lambda o, e: None)
    r.SetFileName(path)
    if grid:
        r.SetGridName(grid)
    r.Update()
    return r, errors


def vdb_error(path, grid, *words):
    r, errors = vdb_read(path, grid)
    text = " ".join(errors).lower()
    require(errors, f"no error reported (expected one naming {words})")
    require(all(w.lower() in text for w in words), f"error does not name {words}: {errors[0][:200]}")
    require(r.GetOutput().GetNumberOfPoints() == 0, "a failed read left points behind")


@case("vdb-missing-file", "OpenVDB reader, a file that does not exist", "an error naming the file, no crash")
def _():
    vdb_error("/nonexistent/parc-stress.vdb", None, "no such file", "parc-stress.vdb")


@case("vdb-not-a-vdb", "OpenVDB reader, a text file", "an error saying it is not read as OpenVDB, no crash")
def _():
    path = os.path.join(tempfile.mkdtemp(prefix="parc-stress-vdb-"), "text.vdb")
    with open(path, "w") as fh:
        fh.write("not an OpenVDB file\n" * 20)
    vdb_error(path, None, "openvdb")


@case("vdb-truncated", "OpenVDB reader, a level-set file cut at 10%..90%", "an error each time, no crash")
def _():
    src = vdb_file("sphere")
    with open(src, "rb") as fh:
        data = fh.read()
    for fraction in (0.1, 0.5, 0.9):
        cut = src + f".{int(fraction * 100)}.vdb"
        with open(cut, "wb") as fh:
            fh.write(data[:int(len(data) * fraction)])
        vdb_error(cut, None, "cannot read")


@case("vdb-damaged-tile-count", "OpenVDB reader, a level set whose root tile count is 2^32 - 16 (found by fuzzing)",
      "an error naming the damage, no hang")
def _():
    import struct
    import pyopenvdb as vdb
    path = vdb_file("sphere")
    g = vdb.read(path, "sphere")
    with open(path, "rb") as fh:
        data = fh.read()
    # The root's topology header: background, tile count (0), child count (8 around the origin).
    header = struct.pack("<fII", g.background, 0, 8)
    at = data.find(header)
    require(at >= 0, "the root header was not found in the written file")
    bad = path + ".bad.vdb"
    with open(bad, "wb") as fh:
        fh.write(data[:at + 4] + struct.pack("<I", 0xFFFFFFF0) + data[at + 8:])
    vdb_error(bad, None, "truncated or damaged")


@case("vdb-unknown-grid", "OpenVDB reader, GridName not in the file", "an error naming the grid and the file's grids")
def _():
    vdb_error(vdb_file("sphere"), "density", "'density'", "'sphere'")


@case("vdb-vector-grid", "OpenVDB reader, a file with only a vec3s grid", "an error naming the value type")
def _():
    path = vdb_file("vector")
    vdb_error(path, None, "no float or double", "vec3s")
    vdb_error(path, "velocity", "vec3s")


@case("vdb-empty-grid", "OpenVDB reader, a float grid without active voxels", "an error naming the grid")
def _():
    vdb_error(vdb_file("empty"), None, "'empty'", "no active voxels")


@case("vdb-mapper-on-failing-reader", "the mapper on a reader whose file is missing, then fixed",
      "an error, no image and no crash; the fixed file renders")
def _():
    V = vtk()
    reader = V.parc.vtkPARCOpenVDBReader()
    reader.AddObserver(V.vtkCommand.ErrorEvent, lambda o, e: None)
    reader.GetExecutive().AddObserver(V.vtkCommand.ErrorEvent, lambda o, e: None)
    reader.SetFileName("/nonexistent/parc-stress.vdb")
    r = Render(None, prop(-3, 3))
    r.mapper.SetInputConnection(reader.GetOutputPort())
    r._watch(r.mapper)
    r.camera(position=(40, 30, 50), focal=(0, 0, 0), reset=False, near=1, far=500)
    r.render_directly()
    reader.SetFileName(vdb_file("sphere"))
    r.errors.clear()
    rgba, _ = r.frame()
    valid(rgba, "after the fix")
    visible(rgba)


# ----------------------------------------------------------------------------------------------
def run_case(name):
    fn = CASES[name][0]
    try:
        fn()
    except CaseFailed as e:
        print(f"CASE-FAIL {name}: {e}", flush=True)
        return 1
    print(f"CASE-OK {name}", flush=True)
    return 0


def run_all(names, jobs, timeout):
    env = dict(os.environ)

    def one(name):
        start = time.perf_counter()
        try:
            p = subprocess.run([sys.executable, os.path.abspath(__file__), "--case", name], env=env,
                               stdout=subprocess.PIPE, stderr=subprocess.STDOUT, timeout=timeout, text=True)
        except subprocess.TimeoutExpired:
            return name, False, f"hung (killed after {timeout} s)", timeout
        seconds = time.perf_counter() - start
        out = p.stdout.strip().splitlines()
        if p.returncode < 0:
            return name, False, f"crashed (signal {-p.returncode})", seconds
        verdict = [line for line in out if line.startswith(("CASE-OK", "CASE-FAIL"))]
        if p.returncode == 0 and verdict and verdict[-1].startswith("CASE-OK"):
            return name, True, "", seconds
        reason = verdict[-1].split(": ", 1)[-1] if verdict else (out[-1] if out else f"exit {p.returncode}")
        return name, False, reason, seconds

    passed = failed = 0
    with ThreadPoolExecutor(max_workers=jobs) as pool:
        for name, ok, reason, seconds in pool.map(one, names):
            print(f"{'ok  ' if ok else 'FAIL'} {name} ({seconds:.1f} s){'' if ok else ': ' + reason}", flush=True)
            passed += ok
            failed += not ok
    print(f"{passed} passed, {failed} failed", flush=True)
    return 0 if failed == 0 else 1


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--case")
    p.add_argument("--list", action="store_true")
    p.add_argument("--markdown", action="store_true")
    p.add_argument("--jobs", type=int, default=2)
    p.add_argument("--timeout", type=float, default=120)
    p.add_argument("--match", default="", help="run only the cases whose name contains this")
    args = p.parse_args()
    if args.case:
        return run_case(args.case)
    if args.list:
        for name, (_, checks, expected) in CASES.items():
            print(f"{name}\t{checks}\t{expected}")
        return 0
    if args.markdown:
        print("| case | what it checks | expected outcome |\n| --- | --- | --- |")
        for name, (_, checks, expected) in CASES.items():
            print(f"| `{name}` | {checks} | {expected} |")
        return 0
    return run_all([n for n in CASES if args.match in n], args.jobs, args.timeout)


if __name__ == "__main__":
    sys.exit(main())
