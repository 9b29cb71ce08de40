# SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
# SPDX-License-Identifier: BSD-3-Clause
"""The randomised differential test: seeded random small scenes against the renderer's promises.

    python3 differential.py --scenes 30 --seed 1          serial rules, scenes 1..30
    mpirun -np 3 python3 differential.py --scenes 48 --seed 1000    the MPI rule
    python3 differential.py --seed S --scenes 1 -v        replay one scene (its parameters printed)

Scene k of a run is made from seed S + k alone (make_scene), so a failure printed with its seed
replays with `--seed SEED --scenes 1`. A scene: a random small volume (5..40 samples per axis) of
one of the ten scalar types VTK's volume mappers take, made of smooth blobs and noise (float types
sometimes with NaN and +-Inf voxels), random spacing, origin, direction matrix (rotation, mirror,
signed permutation) and vtkVolume user matrix; random transfer functions (2..10 opacity and
colour nodes inside, outside and on the scalar range, steep ramps, gradient opacity, gray or RGB,
shading with random ambient/diffuse/specular, linear or nearest, random unit distance); a random
camera (perspective or parallel, outside or inside the volume, random view angle) and window; and
random mapper settings (PARC level -1..5, sample distance 0.2..2 voxels, image sample distance,
early termination, slab axis, pre-integrated classification in 30% of the scenes, the gradient
store's form; under MPI the cost model, half the time a view-dependent one that moves the slabs
between frames).

Rules, serial (each scene in a worker process; a crash or a hang fails that scene, the worker is
restarted after it):
  (a) skipping on == skipping off, within 1e-6 per channel;
  (b) vtkSMPTools with 1 thread and with 2 threads: bitwise the same RGBA and depth;
  (c) fast integrator (early termination off) ~ reference integrator: see check_reference();
  (d) no crash, no error or warning, RGBA finite and 0 <= colour <= alpha <= 1 (premultiplied).
Under mpirun (N > 1 ranks): N ranks == serial on rank 0 (early termination off) within 1e-5 per
channel, with equal depth, for every compositing method (binary swap, direct send, pipeline; one
frame each, the camera turned 50 degrees between them where the cost model is view-dependent,
so that the slabs move), and (d) for every image.

The closing line is "N passed, M failed"; the exit status is 1 when any failed.
`--mutate no-opacity-correction` renders the fast images without opacity correction (the unit
distance set to the sample distance, so the correction's exponent is 1): rule (c) must then
fail, which shows that its bound can."""
import argparse
import json
import math
import os
import queue
import subprocess
import sys
import threading
import time

import numpy as np

HERE = os.path.abspath(__file__)
VTK_STRING = 13  # vtkmodules.util.vtkConstants.VTK_STRING: error events carry their message

COST_MODELS = ("CUBES", "VIEW", "MEASURED", "TERMINATION", "MEASURED_TERMINATION")

DTYPES = ("int8", "uint8", "int16", "uint16", "int32", "uint32", "int64", "uint64", "float32",
          "float64")

# ----------------------------------------------------------------------------------------------
# The scene generator: plain numbers from one seed (no VTK), so a seed is the whole scene.


def _positions(rng, n):
    """n transfer-function node positions in units of the scalar range [0, 1]: inside, outside
    (down to -0.3, up to 1.3) and exactly on its ends; sometimes a steep ramp (two close nodes)."""
    u = []
    for _ in range(n):
        r = rng.random()
        u.append(0.0 if r < 0.12 else 1.0 if r < 0.24 else float(rng.uniform(-0.3, 1.3)))
    return u


OVERRIDES = {}  # --set KEY=JSON: replace a parameter of every scene (to narrow a failure down)


def make_scene(seed, mpi=False):
    """The parameters of scene `seed`: a dict of plain numbers and lists (JSON-printable)."""
    s = _make_scene(seed, mpi)
    s.update(OVERRIDES)
    return s


def _make_scene(seed, mpi):
    rng = np.random.default_rng(seed)
    s = {"seed": int(seed)}
    dtype = DTYPES[int(rng.integers(len(DTYPES)))]
    s["dtype"] = dtype
    s["dims"] = [int(v) for v in rng.integers(5, 41, 3)]
    s["blobs"] = [{"c": [float(v) for v in rng.uniform(0.1, 0.9, 3)],
                   "w": [float(v) for v in rng.uniform(0.08, 0.45, 3)],
                   "a": float(rng.uniform(-0.5, 1.0) if k else rng.uniform(0.5, 1.0))}
                  for k in range(int(rng.integers(1, 5)))]
    s["noise"] = float(rng.uniform(0, 0.08)) if rng.random() < 0.7 else 0.0
    s["noise_seed"] = int(rng.integers(2**31))
    if dtype.startswith("float"):
        s["scale"] = float(10 ** rng.uniform(-3, 4))
        s["offset"] = float(rng.uniform(-1, 1)) * s["scale"] if rng.random() < 0.5 else 0.0
        s["nan_fraction"] = float(10 ** rng.uniform(-3, -1.5)) if rng.random() < 0.3 else 0.0
        s["inf_voxels"] = int(rng.integers(1, 4)) if rng.random() < 0.15 else 0
    else:
        info = np.iinfo(dtype)
        full = float(info.max) - float(info.min)
        # A range from 10 values to most of the type's (uint64/int64: up to ~1e18).
        span = min(10 ** rng.uniform(1, math.log10(full)), 0.98 * full)
        low = float(info.min) + rng.uniform(0, 1) * (full - span)
        s["int_range"] = [low, low + span]
    s["spacing"] = [float(v) for v in rng.uniform(0.3, 3, 3)]
    s["origin"] = [float(v) for v in rng.uniform(-50, 50, 3)]
    s["direction"] = None
    r = rng.random()
    if r < 0.15:
        q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
        if rng.random() < 0.5:
            q[:, 0] = -q[:, 0]  # a mirror (det -1)
        s["direction"] = [float(v) for v in q.ravel()]
    elif r < 0.3:
        p = np.zeros((3, 3))
        p[np.arange(3), rng.permutation(3)] = rng.choice([-1.0, 1.0], 3)  # signed permutation
        s["direction"] = [float(v) for v in p.ravel()]
    s["user_matrix"] = None
    if rng.random() < 0.3:
        q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
        if rng.random() < 0.3:
            q[:, 1] = -q[:, 1]
        m = np.eye(4)
        m[:3, :3] = q * float(rng.uniform(0.5, 2))
        m[:3, 3] = rng.uniform(-20, 20, 3)
        s["user_matrix"] = [float(v) for v in m.ravel()]

    # Transfer functions, in units of the data's finite range.
    n = int(rng.integers(2, 11))
    u = _positions(rng, n)
    amax = float(rng.uniform(0.1, 1.0))
    a = [float(v) for v in rng.uniform(0, amax, n) * (rng.random(n) < 0.8)]
    if rng.random() < 0.7:  # a transparent low end, so there is empty space to skip
        u.append(float(rng.uniform(-0.2, 0.4)))
        a.append(0.0)
    if rng.random() < 0.35:  # a steep ramp
        u0 = float(rng.uniform(0.1, 0.9))
        du = float(10 ** rng.uniform(-4, -2))
        u += [u0, u0 + du]
        a += [0.0, float(rng.uniform(0.3, 1.0))]
    s["opacity"] = sorted(zip(u, a))
    s["gray"] = bool(rng.random() < 0.25)
    n = int(rng.integers(2, 11))
    u = _positions(rng, n)
    if s["gray"]:
        s["color"] = sorted((x, float(rng.uniform(0, 1))) for x in u)
    else:
        s["color"] = sorted([x] + [float(c) for c in rng.uniform(0, 1, 3)] for x in u)
    s["gradient_opacity"] = None
    if rng.random() < 0.25:
        m = int(rng.integers(2, 5))
        g = sorted(float(v) for v in rng.uniform(0, 1, m))
        s["gradient_opacity"] = [(x, float(rng.uniform(0, 1)) if k else float(rng.uniform(0, 0.3)))
                                 for k, x in enumerate(g)]
        s["gradient_scale"] = float(10 ** rng.uniform(-1.5, 0))  # of range / smallest spacing
    s["shade"] = bool(rng.random() < 0.5)
    s["ambient"], s["diffuse"], s["specular"] = (float(v) for v in rng.uniform(0, [0.6, 1, 1]))
    s["specular_power"] = float(rng.uniform(1, 64))
    s["linear"] = bool(rng.random() < 0.75)
    s["unit_distance"] = float(10 ** rng.uniform(-0.5, 1.0)) * float(np.mean(s["spacing"]))

    # Camera, relative to the volume's world bounding sphere.
    s["parallel"] = bool(rng.random() < 0.35)
    s["inside"] = bool(rng.random() < 0.2)
    s["view_angle"] = float(rng.uniform(10, 90))
    s["parallel_scale"] = float(rng.uniform(0.3, 1.2))
    s["view_dir"] = [float(v) for v in _unit(rng)]
    s["view_up"] = [float(v) for v in _unit(rng)]
    s["distance"] = float(rng.uniform(1.3, 4))
    s["eye_index"] = [float(v) for v in rng.uniform(0.2, 0.8, 3)]  # inside: eye in index units
    s["focal_jitter"] = [float(v) for v in rng.uniform(-0.2, 0.2, 3)]
    s["window"] = [int(v) for v in rng.integers(16, 57, 2)]
    s["image_sample_distance"] = float(rng.choice([1.0, 1.0, 1.0, 1.5, 2.0]))

    # Mapper settings.
    s["level"] = int(rng.integers(-1, 6))
    s["sample_voxels"] = float(rng.uniform(0.2, 2.0))
    s["early_termination"] = False if mpi else bool(rng.random() < 0.5)
    s["slab_axis"] = int(rng.integers(3))
    # Drawn last, so that every other parameter of a seed is what it was before it existed.
    s["pre_integration"] = bool(rng.random() < 0.3)
    # Drawn after it, for the same reason: the gradient store's form. None: the default limit
    # (float gradients at these sizes); else MaximumGradientMemory in MB, 8 bytes per voxel of
    # the whole volume (floats do not fit, packed words do: 8- and 16-bit data pack, 16-bit to
    # within 1/255 of each voxel's largest difference) or 0 (gradients at the samples).
    form = rng.random()
    voxels = int(np.prod(s["dims"]))
    s["gradient_memory"] = None if form < 0.5 else (0.0 if form < 0.7 else 8.0 * voxels / 2 ** 20)
    # Drawn after it, for the same reason: the cost model the ranks balance (CUBES half the
    # time; the view-dependent ones move the slabs between the frames of the MPI rule, more so
    # with a RebalanceThreshold of 0 and an endless horizon, drawn half the time: a move for any
    # predicted gain). Serial renders ignore both.
    s["cost_model"] = int(rng.choice([0, 0, 0, 0, 1, 2, 3, 4]))
    s["rebalance_threshold"] = 0.0 if rng.random() < 0.5 else None
    return s


def _unit(rng):
    v = rng.normal(size=3)
    return v / np.linalg.norm(v)


def describe(s):
    """One line a person can read, then the full parameters."""
    extras = []
    if s.get("nan_fraction"):
        extras.append(f"NaN {100 * s['nan_fraction']:.2g}%")
    if s.get("inf_voxels"):
        extras.append(f"{s['inf_voxels']} +-Inf voxels")
    if s["direction"]:
        extras.append("direction matrix")
    if s["user_matrix"]:
        extras.append("user matrix")
    if s["gradient_opacity"]:
        extras.append("gradient opacity")
    extras.append("shaded" if s["shade"] else "unshaded")
    extras.append("gray" if s["gray"] else "RGB")
    extras.append("linear" if s["linear"] else "nearest")
    if s.get("pre_integration"):
        extras.append("pre-integrated")
    if s.get("gradient_memory") is not None:
        extras.append(f"gradient memory {s['gradient_memory']:.3g} MB")
    if s.get("cost_model"):
        extras.append(f"cost model {COST_MODELS[s['cost_model']]} (under MPI)")
        if s.get("rebalance_threshold") is not None:
            extras.append(f"rebalance threshold {s['rebalance_threshold']:g}")
    head = (f"{s['dtype']} {'x'.join(map(str, s['dims']))}, spacing "
            f"{'/'.join(f'{v:.2f}' for v in s['spacing'])}, {', '.join(extras)}, "
            f"{len(s['opacity'])} opacity nodes, {'parallel' if s['parallel'] else 'perspective'} "
            f"camera {'inside' if s['inside'] else 'outside'}, window {s['window'][0]}x{s['window'][1]} "
            f"ISD {s['image_sample_distance']:g}, level {s['level']}, sample distance "
            f"{s['sample_voxels']:.3f} voxels, early termination {'on' if s['early_termination'] else 'off'}, "
            f"slab axis {s['slab_axis']}")
    return head + "\n    parameters: " + json.dumps(s)


def scene_values(s):
    """The volume as a numpy array indexed [z, y, x] of the scene's type."""
    nx, ny, nz = s["dims"]
    z, y, x = np.meshgrid(*(np.linspace(0, 1, n) for n in (nz, ny, nx)), indexing="ij")
    f = np.zeros(z.shape)
    for b in s["blobs"]:
        (cx, cy, cz), (wx, wy, wz) = b["c"], b["w"]
        f += b["a"] * np.exp(-(((x - cx) / wx) ** 2 + ((y - cy) / wy) ** 2 + ((z - cz) / wz) ** 2))
    rng = np.random.default_rng(s["noise_seed"])
    f += s["noise"] * rng.normal(size=f.shape)
    dtype = s["dtype"]
    if dtype.startswith("float"):
        v = (f * s["scale"] + s["offset"]).astype(dtype)
        if s["nan_fraction"]:
            v[rng.random(v.shape) < s["nan_fraction"]] = np.nan
        for _ in range(s["inf_voxels"]):
            v[tuple(int(rng.integers(n)) for n in v.shape)] = np.inf if rng.random() < 0.5 else -np.inf
        return v
    lo, hi = s["int_range"]
    f01 = (f - f.min()) / max(float(f.max() - f.min()), 1e-12)
    info = np.iinfo(dtype)
    w = np.rint(lo + f01 * (hi - lo))
    # float64 -> uint64/int64 near the type's ends: clip below the type's last double first.
    w = np.clip(w, float(info.min), np.nextafter(float(info.max), 0))
    return w.astype(dtype)


# ----------------------------------------------------------------------------------------------
# VTK objects of a scene (imported lazily: the process runner needs no VTK).

def vtk():
    global V
    if "V" in globals():
        return V
    from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy
    from vtkmodules.vtkCommonCore import vtkCommand
    from vtkmodules.vtkCommonDataModel import vtkImageData, vtkPiecewiseFunction
    from vtkmodules.vtkCommonMath import vtkMatrix4x4
    from vtkmodules.vtkCommonCore import vtkSMPTools
    from vtkmodules.vtkRenderingCore import (vtkColorTransferFunction, vtkRenderer, vtkRenderWindow, vtkVolume,
                                             vtkVolumeProperty)
    import vtkmodules.vtkRenderingOpenGL2  # noqa: F401
    import vtkparc
    V = type("V", (), dict(numpy_to_vtk=numpy_to_vtk, vtk_to_numpy=vtk_to_numpy, vtkCommand=vtkCommand,
                           vtkImageData=vtkImageData, vtkPiecewiseFunction=vtkPiecewiseFunction,
                           vtkMatrix4x4=vtkMatrix4x4, vtkSMPTools=vtkSMPTools,
                           vtkColorTransferFunction=vtkColorTransferFunction, vtkRenderer=vtkRenderer,
                           vtkRenderWindow=vtkRenderWindow, vtkVolume=vtkVolume,
                           vtkVolumeProperty=vtkVolumeProperty, parc=vtkparc))
    return V


def finite_range(values):
    f = values[np.isfinite(values)] if values.dtype.kind == "f" else values
    if f.size == 0:
        return 0.0, 1.0
    lo, hi = float(f.min()), float(f.max())
    # A constant volume: the renderer's own step (vtkparc::BuildTables), which 1e18 + 1 would not make.
    return (lo, hi) if hi > lo else (lo, lo + max(1.0, math.ldexp(abs(lo), -20)))


def build_data(s, values):
    img = vtk().vtkImageData()
    img.SetDimensions(*s["dims"])
    img.SetSpacing(*s["spacing"])
    img.SetOrigin(*s["origin"])
    if s["direction"]:
        img.SetDirectionMatrix(*s["direction"])
    arr = vtk().numpy_to_vtk(np.ascontiguousarray(values).ravel(), deep=True)
    arr.SetName("scalars")
    img.GetPointData().SetScalars(arr)
    return img


def build_property(s, lo, hi, unit_distance=None):
    V = vtk()
    p = V.vtkVolumeProperty()
    o = V.vtkPiecewiseFunction()
    for x, a in s["opacity"]:
        o.AddPoint(lo + x * (hi - lo), a)
    p.SetScalarOpacity(o)
    p.SetScalarOpacityUnitDistance(unit_distance or s["unit_distance"])
    if s["gray"]:
        g = V.vtkPiecewiseFunction()
        for x, c in s["color"]:
            g.AddPoint(lo + x * (hi - lo), c)
        p.SetColor(g)
    else:
        c = V.vtkColorTransferFunction()
        for x, r, g, b in s["color"]:
            c.AddRGBPoint(lo + x * (hi - lo), r, g, b)
        p.SetColor(c)
    if s["gradient_opacity"]:
        go = V.vtkPiecewiseFunction()
        top = s["gradient_scale"] * (hi - lo) / min(s["spacing"])
        for x, a in s["gradient_opacity"]:
            go.AddPoint(x * top, a)
        p.SetGradientOpacity(go)
    if s["linear"]:
        p.SetInterpolationTypeToLinear()
    else:
        p.SetInterpolationTypeToNearest()
    p.SetShade(s["shade"])
    p.SetAmbient(s["ambient"])
    p.SetDiffuse(s["diffuse"])
    p.SetSpecular(s["specular"])
    p.SetSpecularPower(s["specular_power"])
    return p


def world_geometry(s):
    """The volume's 8 world corners (direction matrix, then user matrix), its centre, radius and
    smallest world spacing."""
    d = np.array(s["direction"]).reshape(3, 3) if s["direction"] else np.eye(3)
    m = np.array(s["user_matrix"]).reshape(4, 4) if s["user_matrix"] else np.eye(4)
    ext = (np.array(s["dims"]) - 1) * np.array(s["spacing"])
    corners = np.array([[i, j, k] for i in (0, 1) for j in (0, 1) for k in (0, 1)]) * ext
    world = (d @ corners.T).T + np.array(s["origin"])
    world = (m[:3, :3] @ world.T).T + m[:3, 3]
    centre = world.mean(axis=0)
    radius = float(np.linalg.norm(world - centre, axis=1).max())
    scale = float(abs(np.linalg.det(m[:3, :3])) ** (1 / 3))
    return world, centre, radius, min(s["spacing"]) * scale


def eye_point(s):
    """The eye inside the volume: an index-space point mapped to the world."""
    d = np.array(s["direction"]).reshape(3, 3) if s["direction"] else np.eye(3)
    m = np.array(s["user_matrix"]).reshape(4, 4) if s["user_matrix"] else np.eye(4)
    p = d @ (np.array(s["eye_index"]) * (np.array(s["dims"]) - 1) * np.array(s["spacing"])) + s["origin"]
    return m[:3, :3] @ p + m[:3, 3]


class Render:
    """One volume of the scene in an off-screen window, its own mapper; errors and warnings
    of the mapper captured."""

    def __init__(self, s, data, prop, controller=None, serial=True):
        V = vtk()
        self.s = s
        self.mapper = V.parc.vtkParallelRayCastMapper()
        if serial:
            self.mapper.SetController(None)
        else:
            self.mapper.SetController(controller)
        self.mapper.SetInputData(data)
        self.errors, self.warnings = [], []
        for event, sink in ((V.vtkCommand.ErrorEvent, self.errors), (V.vtkCommand.WarningEvent, self.warnings)):
            def cb(o, e, calldata=None, sink=sink):
                sink.append(str(calldata) if calldata else e)
            cb.CallDataType = VTK_STRING
            self.mapper.AddObserver(event, cb)
        self.volume = V.vtkVolume()
        self.volume.SetMapper(self.mapper)
        self.volume.SetProperty(prop)
        if s["user_matrix"]:
            m = V.vtkMatrix4x4()
            m.DeepCopy(s["user_matrix"])
            self.volume.SetUserMatrix(m)
        self.ren = V.vtkRenderer()
        self.ren.AddVolume(self.volume)
        self.rw = V.vtkRenderWindow()
        self.rw.SetSize(*s["window"])
        self.rw.SetOffScreenRendering(1)
        self.rw.SetMultiSamples(0)
        self.rw.AddRenderer(self.ren)
        _, centre, radius, min_spacing = world_geometry(s)
        self.min_spacing = min_spacing
        cam = self.ren.GetActiveCamera()
        if s["inside"]:
            eye = eye_point(s)
            focal = eye + np.array(s["view_dir"]) * radius
        else:
            focal = centre + np.array(s["focal_jitter"]) * radius
            eye = focal + np.array(s["view_dir"]) * radius * s["distance"]
        cam.SetFocalPoint(*focal)
        cam.SetPosition(*eye)
        cam.SetViewUp(*s["view_up"])
        cam.OrthogonalizeViewUp()
        cam.SetParallelProjection(s["parallel"])
        cam.SetViewAngle(s["view_angle"])
        cam.SetParallelScale(s["parallel_scale"] * radius)
        far = float(np.linalg.norm(eye - centre)) + 2 * radius
        cam.SetClippingRange(1e-3 * radius, far)
        m = self.mapper
        m.SetPARCLevel(s["level"])
        m.SetSampleDistance(s["sample_voxels"] * min_spacing)
        m.SetImageSampleDistance(s["image_sample_distance"])
        m.SetEarlyRayTermination(s["early_termination"])
        m.SetSlabAxis(s["slab_axis"])
        m.SetPreIntegration(s.get("pre_integration", False))
        if s.get("gradient_memory") is not None:
            m.SetMaximumGradientMemory(s["gradient_memory"])
        if not serial:
            m.SetCostModel(s.get("cost_model", 0))
            if s.get("rebalance_threshold") is not None:
                # A move for any predicted gain, whatever it costs.
                m.SetRebalanceThreshold(s["rebalance_threshold"])
                m.SetRebalanceHorizon(1e6)

    def frame(self):
        """Render; the float RGBA (H, W, 4) and depth (H, W), or (None, None)."""
        from parc_test_scene import last_image
        self.rw.Render()
        return last_image(self.mapper)


def valid(rgba, what):
    """Rule (d) on one image: a list of problems (empty when it is valid)."""
    if rgba is None:
        return [f"{what}: no image"]
    if rgba.size == 0:
        return []
    if not np.isfinite(rgba).all():
        return [f"{what}: {int((~np.isfinite(rgba)).sum())} non-finite values"]
    out = []
    a = rgba[..., 3:4]
    if float(rgba.min()) < -1e-6:
        out.append(f"{what}: negative values ({float(rgba.min()):.3g})")
    if float(a.max()) > 1 + 1e-5:
        out.append(f"{what}: alpha above 1 ({float(a.max()):.7f})")
    excess = float((rgba[..., :3] - a).max())
    if excess > 1e-5:
        out.append(f"{what}: premultiplied colour above alpha by {excess:.3g}")
    return out


def rmse(x, y):
    return float(np.sqrt(np.mean((x.astype(np.float64) - y.astype(np.float64)) ** 2))) if x.size else 0.0


# Rule (c)'s constants; see check_reference().
CONVERGENCE_RATIO = 0.8
RMSE_FLOOR = 2e-3
SLOPE_C = 0.5


def check_reference(r, s, problems, info, mutate):
    """Rule (c): the fast integrator (early termination off) against the reference integrator.

    Both integrate front to back over samples at k*step with opacity corrected for the step, the
    fast one with tables (4096 entries), float32 and precomputed gradients, the reference one in
    double with the exact transfer functions at a step of h/8 (at most 1/16 voxel). The fast
    integrator's error is a Riemann-sum error, first order in its step h: for a piecewise-linear
    transfer function, err(h) ~ c h + e0, where c grows with the steepest slope of the opacity
    along a ray (the transfer function's slope times the data's gradient: a steep ramp makes c
    large, so no single C*h bound fits every scene without being useless for most), and e0 is
    what does not shrink with h (table quantisation, float32, the reference's own h/8 step).

    So the bound is the observed convergence, which holds whatever c is: halving the step must
    shrink the error, RMSE(h/2) <= CONVERGENCE_RATIO * RMSE(h) + floor. First order gives a ratio
    near (1/2 - 1/8) / (1 - 1/8) = 0.43 against a reference at h/8; the long run's median over
    419 scenes was 0.50. 0.8 leaves room for the phase of the sample lattice against thin
    features and cell boundaries; where h is near 2 voxels (features between samples, not yet
    first order) and the first halving does not converge, the next one (h/4) must, below the
    first error. floor = RMSE_FLOOR + table_error(): RMSE_FLOOR = 2e-3 is e0 with room (float32,
    the reference's own step; in the long run no scene with RMSE(h) < 2e-3 had RMSE(h/2) above
    1.9e-3), and table_error() is the RMS error of the tables against the exact functions over
    the values samples take, which no step removes (large only for integer data over a range
    above 128, one table entry per integer, with transfer-function nodes closer than one
    integer).
    Plus an absolute bound scaled by the scene's steepness, RMSE(h) <= SLOPE_C * h * K + floor,
    K = the steepest opacity slope per voxel along a ray (opacity per unit scalar, times the
    largest finite data step between neighbouring samples, per unit distance in voxels): it
    only catches gross errors on gentle scenes.

    It can fail: with the opacity correction off (--mutate no-opacity-correction) the fast image
    converges to the wrong picture as h shrinks (each sample keeps the opacity of a unit
    distance, so halving the step doubles the opacity of a slab) and err(h/2) > err(h): 86 of
    the first 100 CI-seed scenes fail then (the others: nearly empty or opaque images, or a unit
    distance near h/2)."""
    m = r.mapper
    step = s["sample_voxels"] * r.min_spacing
    m.SetEarlyRayTermination(False)
    m.SetReferenceStep(max(1e-3, min(s["sample_voxels"] / 8, 1 / 16)))
    m.UseReferenceIntegratorOn()
    ref, _ = r.frame()
    m.UseReferenceIntegratorOff()
    problems += valid(ref, "reference")
    prop = r.volume.GetProperty()
    unit = prop.GetScalarOpacityUnitDistance()
    errs = []

    def error_at(h):
        m.SetSampleDistance(h)
        if mutate == "no-opacity-correction":
            prop.SetScalarOpacityUnitDistance(h)
        fast, _ = r.frame()
        prop.SetScalarOpacityUnitDistance(unit)
        problems.extend(valid(fast, f"fast at h={h:.4g}"))
        if fast is None or ref is None or fast.shape != ref.shape:
            problems.append("rule (c): missing or mismatched image")
            return None
        errs.append(rmse(fast, ref))
        return errs[-1]

    floor = RMSE_FLOOR + table_error(s, r)
    info["floor"] = floor
    ok = None
    if error_at(step) is not None and error_at(step / 2) is not None:
        ok = errs[1] <= CONVERGENCE_RATIO * errs[0] + floor
        if not ok and error_at(step / 4) is not None:
            # Not yet in the asymptotic range (h near 2 voxels: thin features between samples):
            # the next halving must converge, and below the first error.
            ok = errs[2] <= CONVERGENCE_RATIO * min(errs[0], errs[1]) + floor
    m.SetSampleDistance(step)
    m.SetEarlyRayTermination(s["early_termination"])
    info["rmse"] = errs
    if ok is False:
        problems.append(f"rule (c): no convergence to the reference: RMSE at h = {s['sample_voxels']:.3f} voxels, "
                        f"h/2{', h/4' if len(errs) > 2 else ''}: {', '.join(f'{e:.3g}' for e in errs)} "
                        f"(must shrink by {CONVERGENCE_RATIO} per halving, give or take {floor:.3g})")
    if errs:
        bound = SLOPE_C * s["sample_voxels"] * steepness(s, r) + floor
        info["slope_bound"] = bound
        if errs[0] > bound:
            problems.append(f"rule (c): RMSE(h) = {errs[0]:.3g} above {SLOPE_C} * h * K + floor = {bound:.3g}")


def table_size(s, lo, hi):
    """The number of table entries the renderer uses (vtkparc::BuildTables): for integer data
    whose range is below 65536, k per integer value (k = 1 for a range above 128, else
    floor(256 / range)), else 4096."""
    span = hi - lo
    k = max(1, int(256 / span)) if 1 <= span < 256 else 1
    return int(span) * k + 1 if not s["dtype"].startswith("float") and 1 <= span < 65536 else 4096


def table_error(s, r):
    """What the tables cannot do better than, whatever the step: the RMS, over the values the
    samples take, of the tables' linear interpolation against the exact transfer functions
    (opacity and colour channels). The values: the volume interpolated (linear or nearest, as
    the scene) at 20000 random points, seeded by the scene. Small for 4096 entries and smooth
    functions; large for integer data over a range above 128, whose tables have one entry
    per integer value (vtkparc::BuildTables), when a function has nodes closer than one
    integer."""
    lo, hi = r.range
    n = table_size(s, lo, hi)
    v = r.values.astype(np.float64)
    rng = np.random.default_rng(s["seed"])
    dims = np.array(v.shape)  # z, y, x
    p = rng.uniform(0, 1, (20000, 3)) * (dims - 1)
    if s["linear"]:
        b = np.minimum(np.floor(p).astype(int), np.maximum(dims - 2, 0))
        f = p - b
        x = np.zeros(len(p))
        for corner in range(8):
            o = np.array([(corner >> k) & 1 for k in range(3)])
            idx = np.minimum(b + o, dims - 1)
            w = np.prod(np.where(o, f, 1 - f), axis=1)
            with np.errstate(invalid="ignore"):
                x += w * v[idx[:, 0], idx[:, 1], idx[:, 2]]
    else:
        idx = np.minimum(np.floor(p + 0.5).astype(int), dims - 1)
        x = v[idx[:, 0], idx[:, 1], idx[:, 2]]
    x = np.clip(x[np.isfinite(x)], lo, hi)
    if x.size == 0:
        return 0.0
    prop = r.volume.GetProperty()
    nodes = np.linspace(lo, hi, n)
    table = [np.array([prop.GetScalarOpacity().GetValue(u) for u in nodes])]
    exact = [np.array([prop.GetScalarOpacity().GetValue(u) for u in x])]
    if s["gray"]:
        g = prop.GetGrayTransferFunction()
        table.append(np.array([g.GetValue(u) for u in nodes]))
        exact.append(np.array([g.GetValue(u) for u in x]))
    else:
        c = prop.GetRGBTransferFunction()
        table += list(np.array([c.GetColor(u) for u in nodes]).T)
        exact += list(np.array([c.GetColor(u) for u in x]).T)
    err = [np.interp(x, nodes, np.clip(tk, 0, 1)) - np.clip(ek, 0, 1) for tk, ek in zip(table, exact)]
    return float(np.sqrt(np.mean(np.square(err))))


def steepness(s, r):
    """K of rule (c): the steepest opacity change per voxel of ray, corrected to a unit
    distance of one voxel (opacity slope per scalar unit times the largest scalar step between
    neighbouring samples), at least 1."""
    if not hasattr(r, "values"):
        return 1.0
    v = r.values.astype(np.float64)
    step = 0.0
    with np.errstate(invalid="ignore"):
        for ax in range(3):
            d = np.abs(np.diff(v, axis=ax))
            d = d[np.isfinite(d)]
            if d.size:
                step = max(step, float(d.max()))
    lo, hi = r.range
    xs = [lo + x * (hi - lo) for x, _ in s["opacity"]]
    ys = [a for _, a in s["opacity"]]
    slope = max((abs(ys[i + 1] - ys[i]) / (xs[i + 1] - xs[i]) for i in range(len(xs) - 1)
                 if xs[i + 1] > xs[i]), default=0.0)
    per_voxel = slope * step * r.min_spacing / s["unit_distance"]
    return max(1.0, per_voxel)


# ----------------------------------------------------------------------------------------------
# Known renderer bugs this test found (Benchmarks/results/differential.md): a scene of such a
# class that fails only the rules the bug breaks is reported as KNOWN with the bug's name, in
# its own line and in the summary, never as a pass; --strict counts it as a failure. Remove an
# entry when its bug is fixed (then --strict and the plain run agree).

KNOWN = []


# Known differences of N ranks from serial (the MPI rule): (name, applies(scene, max RGBA
# difference), what). Only "ranks vs serial" problems are explained by them.
# (Empty since finding 4, the rounding of sample positions in each piece's frame, was fixed.)
KNOWN_MPI = []


def known_issues(s, values, lo, hi, problems):
    """The names of the known bugs that explain every problem of the scene, or [] if some
    problem is not explained by one."""
    names, rules = [], set()
    for name, broken, applies, _ in KNOWN:
        if applies(s, values, lo, hi):
            names.append(name)
            rules |= set(broken)
    for p in problems:
        if not (p.startswith("rule (") and p[6] in rules):
            return []
    return names if problems else []


def run_serial_scene(s, mutate=None, rules="abcd"):
    """Rules (a)-(d) on one scene in this process: (problems, info)."""
    V = vtk()
    problems, info = [], {}
    values = scene_values(s)
    lo, hi = finite_range(values)
    r = Render(s, build_data(s, values), build_property(s, lo, hi))
    r.values, r.range = values, (lo, hi)
    m = r.mapper
    V.vtkSMPTools.Initialize(2)
    on, depth_on = r.frame()
    problems += valid(on, "skipping on")
    if "a" in rules:
        m.SkipEmptySpaceOff()
        off, _ = r.frame()
        m.SkipEmptySpaceOn()
        problems += valid(off, "skipping off")
        if on is not None and off is not None:
            d = float(np.abs(on - off).max(initial=0))
            info["skip_diff"] = d
            if d > 1e-6:
                problems.append(f"rule (a): skipping on vs off differ by {d:.3g} > 1e-6")
    if "b" in rules:
        V.vtkSMPTools.Initialize(1)
        n1 = V.vtkSMPTools.GetEstimatedNumberOfThreads()
        one, depth_one = r.frame()
        V.vtkSMPTools.Initialize(2)
        n2 = V.vtkSMPTools.GetEstimatedNumberOfThreads()
        if (n1, n2) != (1, 2):
            problems.append(f"rule (b): vtkSMPTools threads {n1} and {n2}, not 1 and 2")
        two, depth_two = r.frame()
        problems += valid(one, "1 thread")
        if one is not None and two is not None:
            if not (np.array_equal(one, two) and np.array_equal(depth_one, depth_two)):
                d = float(np.abs(one - two).max(initial=0))
                problems.append(f"rule (b): 1 thread vs 2 threads not bitwise equal (RGBA max diff {d:.3g}, "
                                f"depth equal {np.array_equal(depth_one, depth_two)})")
    if "c" in rules:
        check_reference(r, s, problems, info, mutate)
    if r.errors or r.warnings:
        problems.append("rule (d): " + "; ".join(("error: " + e.strip()[:300]) for e in r.errors) +
                        "; ".join(("warning: " + w.strip()[:300]) for w in r.warnings))
    info["known"] = known_issues(s, values, lo, hi, problems) if not mutate else []
    info["alpha_max"] = float(on[..., 3].max(initial=0)) if on is not None else None
    info["coverage"] = float((on[..., 3] > 0.01).mean()) if on is not None and on.size else None
    return problems, info


# ----------------------------------------------------------------------------------------------
# Serial runner: scenes in a worker process; a crash or a hang fails that scene alone.

def worker(args):
    """Run scenes seed .. seed+scenes-1 in this process, one JSON line per scene."""
    for seed in scene_seeds(args):
        print(json.dumps({"begin": seed}), flush=True)
        t0 = time.time()
        s = make_scene(seed)
        try:
            problems, info = run_serial_scene(s, args.mutate, args.rules)
        except Exception as e:  # a Python-side failure of the test is a failure of the scene too
            problems, info = [f"exception: {type(e).__name__}: {e}"], {}
        print(json.dumps({"seed": seed, "problems": problems, "info": info, "time": time.time() - t0}),
              flush=True)


def scene_seeds(args):
    """The scenes to run: --seeds, else --scenes from --seed."""
    if args.seeds:
        return [int(x) for x in args.seeds.split(",") if x.strip()]
    return list(range(args.seed, args.seed + args.scenes))


def run_serial(args):
    seeds = scene_seeds(args)
    passed, failed, known_seeds = 0, [], []
    results = []
    t_start = time.time()
    while seeds:
        cmd = [sys.executable, HERE, "--worker", "--seeds", ",".join(map(str, seeds)),
               "--rules", args.rules] + (["--strict"] if args.strict else []) + \
            [x for kv in args.set for x in ("--set", kv)] + (["--mutate", args.mutate] if args.mutate else [])
        proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        lines = queue.Queue()
        reader = threading.Thread(target=lambda: [lines.put(x) for x in proc.stdout] + [lines.put(None)],
                                  daemon=True)
        reader.start()
        current, other = None, []
        while True:
            try:
                line = lines.get(timeout=args.timeout)
            except queue.Empty:
                proc.kill()
                reason = f"hang: no result within {args.timeout} s"
                break
            if line is None:
                proc.wait()
                reason = f"crash: worker ended with status {proc.returncode}"
                break
            try:
                msg = json.loads(line)
            except ValueError:
                other.append(line.rstrip())  # VTK's own output (printed errors): kept for the report
                continue
            if "begin" in msg:
                current, other = msg["begin"], []
                continue
            seed = msg["seed"]
            seeds.remove(seed)
            problems = msg["problems"] + [f"printed: {x[:300]}" for x in other if x.strip()]
            results.append(msg)
            known = msg["info"].get("known") if not other else None
            if problems and known and not args.strict:
                report_known(seed, problems, known)
                known_seeds.append(seed)
            else:
                report(seed, problems, msg, args)
                passed += not problems
                if problems:
                    failed.append(seed)
            current = None
        proc.stdout.close()
        if current is None:
            break
        # The scene in progress crashed or hung: report it, go on with the next.
        seeds.remove(current)
        report(current, [reason] + [f"printed: {x[:300]}" for x in other[-5:]], {}, args)
        failed.append(current)
    if args.json:
        with open(args.json, "w") as f:
            json.dump(results, f)
    summary(args, passed, failed, t_start, known_seeds)
    return 0 if not failed else 1


def report(seed, problems, msg, args, mpi=False):
    s = make_scene(seed, mpi)
    t = msg.get("time")
    timing = f" ({t:.2f} s)" if t is not None else ""
    if problems:
        print(f"FAIL seed {seed}{timing}: {s['dtype']}", flush=True)
        for p in problems:
            print(f"    {p}", flush=True)
        print(f"    scene: {describe(s)}", flush=True)
        print(f"    replay: python3 {os.path.relpath(HERE)} --seed {seed} --scenes 1 -v", flush=True)
    elif args.verbose:
        print(f"pass seed {seed}{timing}: {describe(s).splitlines()[0]}\n    {json.dumps(msg.get('info', {}))}",
              flush=True)
    else:
        info = msg.get("info", {})
        extra = ""
        if info.get("rmse"):
            extra = f", reference RMSE {' -> '.join(f'{e:.2g}' for e in info['rmse'])}"
        print(f"pass seed {seed}{timing}: {s['dtype']} {'x'.join(map(str, s['dims']))}{extra}", flush=True)


def report_known(seed, problems, known, mpi=False):
    s = make_scene(seed, mpi)
    print(f"KNOWN seed {seed}: {s['dtype']} {'x'.join(map(str, s['dims']))}: known renderer bug "
          f"{' + '.join(known)}: {problems[0][:200]}", flush=True)


def summary(args, passed, failed, t_start, known=(), listed=False):
    if known and not listed:
        names = {}
        for seed in known:
            s = make_scene(seed)
            values = scene_values(s)
            lo, hi = finite_range(values)
            for name, _, applies, _ in KNOWN:
                if applies(s, values, lo, hi):
                    names.setdefault(name, []).append(seed)
        for name, _, _, what in KNOWN:
            if name in names:
                print(f"known renderer bug {name} ({what}): seeds {' '.join(map(str, names[name]))}", flush=True)
    if failed:
        print(f"failed seeds: {' '.join(map(str, failed))}", flush=True)
    print(f"({time.time() - t_start:.1f} s)", flush=True)
    tail = f", {len(known)} known (not counted as passed; --strict fails them)" if known else ""
    print(f"{passed} passed, {len(failed)} failed{tail}", flush=True)


# ----------------------------------------------------------------------------------------------
# The MPI rule: every rank builds the same scene from its seed; rank 0 also renders serially.

def run_mpi(args):
    from mpi4py import MPI  # noqa: F401  (initialises MPI before vtkMPIController)
    from vtkmodules.vtkParallelMPI import vtkMPIController
    V = vtk()
    controller = vtkMPIController()
    controller.Initialize()
    rank, size = controller.GetLocalProcessId(), controller.GetNumberOfProcesses()
    passed, failed, known_seeds = 0, [], []
    t_start = time.time()
    for seed in scene_seeds(args):
        if rank == 0 and args.verbose:
            print(f"begin seed {seed}: {describe(make_scene(seed, mpi=True))}", flush=True)
        t0 = time.time()
        s = make_scene(seed, mpi=True)
        values = scene_values(s)
        lo, hi = finite_range(values)
        data, prop = build_data(s, values), build_property(s, lo, hi)
        par = Render(s, data, prop, controller, serial=False)
        problems = []
        if rank == 0:
            ser = Render(s, data, prop)
            ref, ref_depth = ser.frame()
            problems += valid(ref, "serial")
        worst = 0.0
        moves = 0  # frames whose slabs moved (a view-dependent cost model's re-balance)
        # With a view-dependent cost model the camera turns 50 degrees between the frames (the
        # serial image rendered anew for each), so that the slabs move and the rule holds
        # across the moves too.
        turn = 50.0 if s.get("cost_model") else 0.0
        for k, method in enumerate((0, 1, 2)):
            if k > 0 and turn:
                for r in [par] + ([ser] if rank == 0 else []):
                    r.ren.GetActiveCamera().Azimuth(turn)
                if rank == 0:
                    ref, ref_depth = ser.frame()
                    problems += valid(ref, f"serial, turned {k * turn:g} degrees")
            par.mapper.SetCompositeMethod(method)
            rgba, depth = par.frame()
            moves += int(par.mapper.GetLastFrameRebalanced())
            if rank != 0:
                continue
            name = par.mapper.GetCompositeMethodAsString()
            problems += valid(rgba, f"{size} ranks, {name}")
            if rgba is None or ref is None or rgba.shape != ref.shape:
                problems.append(f"{name}: missing or mismatched image")
                continue
            d = float(np.abs(rgba - ref).max(initial=0))
            worst = max(worst, d)
            if d > 1e-5:
                problems.append(f"{size} ranks vs serial, {name}: RGBA differs by {d:.3g} > 1e-5")
            fin = np.isfinite(ref_depth)
            if not np.array_equal(np.isfinite(depth), fin):
                problems.append(f"{size} ranks vs serial, {name}: depth finite on "
                                f"{int(np.isfinite(depth).sum())} rays, serial {int(fin.sum())}")
            elif fin.any():
                dd = float((np.abs(depth[fin] - ref_depth[fin]) / np.maximum(1, np.abs(ref_depth[fin]))).max())
                if dd > 1e-5:
                    problems.append(f"{size} ranks vs serial, {name}: depth differs by {dd:.3g} (relative)")
        errors = par.errors + par.warnings + ((ser.errors + ser.warnings) if rank == 0 else [])
        # Every rank's errors count: gather them to rank 0.
        all_errors = MPI.COMM_WORLD.gather(errors, root=0)
        if rank == 0:
            for k, e in enumerate(all_errors):
                if e:
                    problems.append(f"rule (d) on rank {k}: " + "; ".join(x.strip()[:300] for x in e))
            msg = {"time": time.time() - t0, "info": {"max_diff": worst}}
            known = [name for name, applies, _ in KNOWN_MPI if applies(s, worst)]
            if problems and known and not args.strict and all("ranks vs serial" in p for p in problems):
                report_known(seed, problems, known, mpi=True)
                known_seeds.append((seed, known))
            elif problems:
                failed.append(seed)
                report(seed, problems, msg, args, mpi=True)
            else:
                passed += 1
                print(f"pass seed {seed} ({msg['time']:.2f} s): {s['dtype']} {'x'.join(map(str, s['dims']))}, "
                      f"{'shaded' if s['shade'] else 'unshaded'}, {size} ranks vs serial max diff {worst:.2g}, "
                      f"cost model {COST_MODELS[s.get('cost_model', 0)]}, {moves} of 3 frames moved the slabs",
                      flush=True)
        del par
        if rank == 0:
            del ser
    if rank == 0:
        for name, _, what in KNOWN_MPI:
            seeds = [str(k) for k, names in known_seeds if name in names]
            if seeds:
                print(f"known renderer bug {name} ({what}): seeds {' '.join(seeds)}", flush=True)
        summary(args, passed, failed, t_start, [k for k, _ in known_seeds], listed=True)
    controller.Finalize(1)
    return 0 if not failed else 1


def under_mpi():
    for var in ("OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE", "MPI_LOCALNRANKS"):
        if os.environ.get(var, "1") not in ("", "1"):
            return True
    return False


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--seed", type=int, default=1, help="first seed (scene k uses seed + k)")
    ap.add_argument("--scenes", type=int, default=30)
    ap.add_argument("--seeds", help="comma-separated seeds to run instead (e.g. the findings' seeds)")
    ap.add_argument("--rules", default="abcd", help="serial rules to check (default abcd)")
    ap.add_argument("--timeout", type=float, default=120, help="seconds per scene before it is a hang")
    ap.add_argument("--mutate", choices=["no-opacity-correction"], help="break rule (c) on purpose")
    ap.add_argument("--json", help="write every scene's result here (serial)")
    ap.add_argument("--strict", action="store_true", help="count scenes of known renderer bugs as failed")
    ap.add_argument("-v", "--verbose", action="store_true", help="print every scene's parameters")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=JSON",
                    help="replace a scene parameter, e.g. --set gradient_opacity=null (to narrow a failure down)")
    ap.add_argument("--worker", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args()
    for kv in args.set:
        key, value = kv.split("=", 1)
        OVERRIDES[key] = json.loads(value)
    if args.worker:
        worker(args)
        return 0
    if under_mpi():
        return run_mpi(args)
    return run_serial(args)


if __name__ == "__main__":
    sys.exit(main())
