# SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
# SPDX-License-Identifier: BSD-3-Clause
"""vtkParallelRayCastMapper renders a vtkPARCOpenVDBReader's output sparse (the reader answers
the mapper's request with cube bricks, no dense scalars: vtkPARCSparseVolume) and the picture
and PARC counts equal the dense path's (the same reader with SparseOutput off) bit for bit, on
grids pyopenvdb writes here (a narrow-band level set in a larger box, blobs plus a constant
tile, a fog volume), seeded random transfer functions (parc_datasets), shaded and unshaded,
trilinear and nearest, with gradient opacity; a transfer function that makes the background
visible renders it sparse too; the sparse volume is smaller than the dense samples; what the
sparse path cannot do (pre-integration, the reference integrator) is an error, not a picture.

    python3 TestPARCSparseRenderPy.py <temp dir>"""
import math
import os
import random
import sys
import unittest

import numpy as np
import pyopenvdb as vdb
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkCommand
from vtkmodules.vtkCommonDataModel import vtkPiecewiseFunction
import vtkmodules.vtkRenderingOpenGL2  # noqa: F401

import vtkparc

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..")
sys.path.insert(0, os.path.join(ROOT, "Scripts"))
from parc_datasets import random_transfer_function, volume_property_from  # noqa: E402
sys.path.insert(0, os.path.join(ROOT, "Testing", "Python"))
from parc_test_scene import offscreen_scene  # noqa: E402
from parc_test_vdb import add_gaussian_blobs  # noqa: E402
TEMP = os.path.abspath(sys.argv[1])
del sys.argv[1]  # the rest is for unittest
PATH = os.path.join(TEMP, "TestPARCSparseRenderPy.vdb")


def make_grids(seed=12):
    shell = vdb.createLevelSetSphere(radius=26.0, center=(1.5, -2.0, 0.5), voxelSize=1.0,
                                     halfWidth=2.0)
    shell.name = "shell"
    rng = random.Random(seed)
    blobs = vdb.FloatGrid(0.05)
    blobs.name = "blobs"
    # A constant active tile (a uniform cube value other than the background) ...
    blobs.fill((-20, -20, -20), (-9, -12, -5), 0.6, True)
    add_gaussian_blobs(blobs, rng, 4, 18, (2.0, 4.0), (0.5, 1.5))
    blobs.transform = vdb.createLinearTransform(voxelSize=0.75)
    fog = vdb.FloatGrid(0.0)
    fog.name = "fog"
    facc = fog.getAccessor()
    for z in range(-12, 13):
        for y in range(-12, 13):
            for x in range(-12, 13):
                d = math.sqrt(x * x + y * y + z * z)
                if d < 11:
                    facc.setValueOn((x, y, z), min(1.0, (11 - d) / 4))
    return {"shell": shell, "blobs": blobs, "fog": fog}


GRIDS = make_grids()
# The memory test's band, alone and with one active voxel far away (a box 8 times larger).
NEAR = vdb.createLevelSetSphere(radius=40.0, center=(0.5, 0.5, 0.5), voxelSize=1.0, halfWidth=1.5)
NEAR.name = "near"
FAR = NEAR.deepCopy()
FAR.name = "far"
FAR.getAccessor().setValueOn((125, 125, 125), NEAR.background)
vdb.write(PATH, grids=list(GRIDS.values()) + [NEAR, FAR])


def reader_of(name, sparse=True):
    r = vtkparc.vtkPARCOpenVDBReader()
    r.SetFileName(PATH)
    r.SetGridName(name)
    r.SetSparseOutput(sparse)
    return r


def render(reader, prop, size=80, azimuth=30.0, elevation=20.0, mapper_setup=None, errors=None):
    mapper = vtkparc.vtkParallelRayCastMapper()
    mapper.SetInputConnection(reader.GetOutputPort())
    if mapper_setup:
        mapper_setup(mapper)
    if errors is not None:
        mapper.AddObserver(vtkCommand.ErrorEvent, lambda o, e: errors.append(e))
    ren, rw = offscreen_scene(mapper, prop, size, size)
    ren.ResetCamera()
    cam = ren.GetActiveCamera()
    cam.Azimuth(azimuth)
    cam.Elevation(elevation)
    cam.OrthogonalizeViewUp()
    ren.ResetCameraClippingRange()
    rw.Render()
    image = mapper.GetLastImage()
    w, h, _ = image.GetDimensions()
    rgba = vtk_to_numpy(image.GetPointData().GetArray("RGBA")).reshape(h, w, 4).copy()
    counts = (mapper.GetNumberOfNonEmptyCubes(), mapper.GetNumberOfRays(),
              mapper.GetNumberOfVisibleSamples(), mapper.GetNumberOfSamplePositions(),
              mapper.GetNumberOfEarlyTerminatedRays())
    return rgba, counts


def is_sparse(reader):
    out = reader.GetOutput()
    return (vtkparc.vtkPARCSparseVolume.GetData(out) is not None
            and out.GetPointData().GetScalars() is None)


class TestPARCSparseRenderPy(unittest.TestCase):
    def test_sparse_equals_dense(self):
        compared = shaded = nearest = gradient_opacity = visible_background = 0
        for name in GRIDS:
            lo, hi = GRIDS[name].evalMinMax()
            for seed in range(4):
                tf = random_transfer_function(1000 + 10 * seed + len(name), (lo, hi))
                for variant in range(2):
                    prop = volume_property_from(tf)
                    prop.SetShade(variant == 0 or tf["shade"])
                    if variant == 1:
                        prop.SetInterpolationTypeToNearest()
                    if seed % 2:
                        go = vtkPiecewiseFunction()
                        go.AddPoint(0.0, 0.2)
                        go.AddPoint(0.3 * (hi - lo), 1.0)
                        prop.SetGradientOpacity(go)
                        gradient_opacity += 1
                    sparse, dense = reader_of(name), reader_of(name, sparse=False)
                    view = dict(azimuth=25.0 + 70 * seed, elevation=-30.0 + 20 * variant)
                    a, ca = render(sparse, prop, **view)
                    b, cb = render(dense, prop, **view)
                    what = f"{name} seed {seed} variant {variant}"
                    self.assertTrue(is_sparse(sparse), what)
                    self.assertFalse(is_sparse(dense), what)
                    np.testing.assert_array_equal(a, b, err_msg=what)
                    # The same work but for the positions visited: the dense path marches
                    # through non-empty cubes with its cell mask (CastOptions::MarchRuns),
                    # the sparse one walks every cube, and visits no position the dense one
                    # does not.
                    self.assertEqual(ca[:3] + ca[4:], cb[:3] + cb[4:], what)
                    self.assertLessEqual(ca[3], cb[3], what)
                    compared += 1
                    shaded += prop.GetShade()
                    nearest += variant == 1
                    background = GRIDS[name].background
                    visible_background += prop.GetScalarOpacity().GetValue(background) > 0
                    self.assertGreater(float(a[..., 3].max()) + (variant == 1), 0.0, what)
        self.assertEqual(compared, 24)
        self.assertGreater(shaded, 0)
        self.assertGreater(nearest, 0)
        self.assertGreater(gradient_opacity, 0)
        print(f"{compared} sparse renders equal dense ({shaded} shaded, {nearest} nearest, "
              f"{gradient_opacity} with gradient opacity, {visible_background} with a visible "
              "background)")

    def test_visible_background_renders_sparse(self):
        """The fog's background 0 made visible: the bounding box's square is covered, sparse as
        dense; transparent at 0, only the disc."""
        def prop(background_alpha):
            return volume_property_from({
                "opacity": [(0.0, background_alpha), (0.5, 0.0), (1.0, 0.8)],
                "color": [(0.0, 0.2, 0.4, 1.0), (1.0, 1.0, 0.8, 0.2)], "shade": False})
        view = dict(size=64, azimuth=0.0, elevation=0.0)
        clear, _ = render(reader_of("fog"), prop(0.0), **view)
        r = reader_of("fog")
        seen, counts = render(r, prop(0.3), **view)
        self.assertTrue(is_sparse(r))
        dense, dense_counts = render(reader_of("fog", sparse=False), prop(0.3), **view)
        np.testing.assert_array_equal(seen, dense)
        self.assertEqual(counts, dense_counts)
        covered = seen[..., 3] > 0.01
        ys, xs = np.nonzero(covered)
        square = (ys.max() - ys.min() + 1) * (xs.max() - xs.min() + 1)
        self.assertGreater(int(covered.sum()), 0.95 * square)
        self.assertLess(int((clear[..., 3] > 0.01).sum()), 0.85 * square)
        self.assertLess(float(clear[ys.min() + 2, xs.min() + 2, 3]), 1e-6)
        self.assertGreater(float(seen[ys.min() + 2, xs.min() + 2, 3]), 0.1)

    def test_memory_grows_with_the_varying_cubes(self):
        """One voxel far away makes the box 8 times larger: the dense samples grow 8 times, the
        sparse volume by the cubes' index and value (8 bytes a cube) and the voxel's bricks."""
        lo, hi = NEAR.evalMinMax()
        tf = random_transfer_function(5, (lo, hi))
        sizes = {}
        for name in ("near", "far"):
            r = reader_of(name)
            rgba, _ = render(r, volume_property_from(tf))
            volume = vtkparc.vtkPARCSparseVolume.GetData(r.GetOutput())
            self.assertIsNotNone(volume, name)
            brick = 4 * (volume.GetBrickCubeSize(0) + 1 + 2 * volume.GetBrickApron()) ** 3
            ranges = volume.GetMemoryBytes() - volume.GetNumberOfBricks() * brick
            sizes[name] = (volume.GetMemoryBytes(), volume.GetNumberOfBricks(),
                           volume.GetNumberOfCubes(), 4 * r.GetOutput().GetNumberOfPoints(), brick,
                           ranges)
            print(f"{name}: sparse {volume.GetMemoryBytes() / 2**20:.2f} MiB "
                  f"({volume.GetNumberOfBricks()} bricks of {volume.GetNumberOfCubes()} cubes of "
                  f"{volume.GetBrickCubeSize(0)}), dense {sizes[name][3] / 2**20:.2f} MiB")
        near, far = sizes["near"], sizes["far"]
        self.assertGreater(far[3], 7 * near[3])  # the box grew
        self.assertLessEqual(far[1], near[1] + 8)  # the far voxel's cubes (a corner: up to 8)
        self.assertLess(far[0], near[0] + 8 * far[4] + 2 * far[5])
        self.assertLess(far[0], 0.5 * far[3])  # smaller than dense there

    def test_bricks_for_the_visible_cubes_only(self):
        """By default the reader builds bricks only for the cubes the classification makes
        visible: fewer bricks than LoadAllSparseBricks (and than with a gradient opacity, which
        needs every brick), the same picture as the dense path. Editing the transfer function
        on the same mapper, through seeded random ones, the picture stays the dense path's: an
        edit that makes other cubes visible reads the grid again for their bricks, one that
        does not reads nothing."""
        lo, hi = GRIDS["shell"].evalMinMax()

        def narrow(width):
            return volume_property_from({
                "opacity": [(lo, 0.0), (-width, 0.0), (0.0, 0.9), (width, 0.0), (hi, 0.0)],
                "color": [(lo, 0.9, 0.3, 0.1), (hi, 0.2, 0.6, 1.0)], "shade": True})

        def scene(reader, prop, setup=None):
            mapper = vtkparc.vtkParallelRayCastMapper()
            mapper.SetInputConnection(reader.GetOutputPort())
            if setup:
                setup(mapper)
            ren, rw = offscreen_scene(mapper, prop, 72, 72)
            ren.ResetCamera()
            ren.GetActiveCamera().Azimuth(35.0)
            ren.GetActiveCamera().Elevation(15.0)
            ren.GetActiveCamera().OrthogonalizeViewUp()
            ren.ResetCameraClippingRange()
            return mapper, ren, rw

        def picture(mapper, rw):
            rw.Render()
            image = mapper.GetLastImage()
            w, h, _ = image.GetDimensions()
            return vtk_to_numpy(image.GetPointData().GetArray("RGBA")).reshape(h, w, 4).copy()

        def dense_picture(prop):
            mapper, _, rw = scene(reader_of("shell", sparse=False), prop)
            return picture(mapper, rw)

        def bricks(reader):
            return vtkparc.vtkPARCSparseVolume.GetData(reader.GetOutput()).GetNumberOfBricks()

        counts = {}
        for what, setup in (("visible", None), ("all", lambda m: m.LoadAllSparseBricksOn())):
            r = reader_of("shell")
            mapper, _, rw = scene(r, narrow(0.4), setup)
            np.testing.assert_array_equal(picture(mapper, rw), dense_picture(narrow(0.4)),
                                          err_msg=what)
            counts[what] = bricks(r)
        prop = narrow(0.4)
        go = vtkPiecewiseFunction()
        go.AddPoint(0.0, 0.3)
        go.AddPoint(1.0, 1.0)
        prop.SetGradientOpacity(go)
        r = reader_of("shell")
        mapper, _, rw = scene(r, prop)
        np.testing.assert_array_equal(picture(mapper, rw), dense_picture(prop))
        counts["gradient opacity"] = bricks(r)
        print("bricks:", counts)
        self.assertLess(counts["visible"], 0.8 * counts["all"])
        self.assertEqual(counts["gradient opacity"], counts["all"])

        # Edits on one mapper: narrow to wide and back, then seeded random transfer functions.
        r = reader_of("shell")
        executions = []
        r.AddObserver(vtkCommand.EndEvent, lambda o, e: executions.append(bricks(o)))
        mapper, ren, rw = scene(r, narrow(0.2))
        volume = ren.GetVolumes().GetItemAsObject(0)
        edits = [narrow(0.2), narrow(1.2), narrow(0.6)]
        edits += [volume_property_from(random_transfer_function(2000 + s, (lo, hi)))
                  for s in range(6)]
        reads = []
        for n, prop in enumerate(edits):
            volume.SetProperty(prop)
            before = len(executions) if n else 0  # the first counts ResetCamera's update
            np.testing.assert_array_equal(picture(mapper, rw), dense_picture(prop),
                                          err_msg=f"edit {n}")
            reads.append(len(executions) - before)
        print("reader executions per edit:", reads, "bricks after each read:", executions)
        self.assertEqual(reads[0], 2)  # cube ranges first, then the bricks they make visible
        self.assertEqual(reads[1], 1)  # wider: more bricks
        self.assertEqual(reads[2], 0)  # narrower: what it holds serves
        self.assertGreater(executions[2], executions[1])
        self.assertGreater(sum(reads[3:]), 0)

    def test_two_mappers_of_one_reader(self):
        """Two mappers on one reader, their transfer functions showing disjoint values: each
        read asks for what the other's bricks need too (the held set grows), so they do not
        read the grid again at every frame; each picture the dense path's."""
        lo, hi = GRIDS["shell"].evalMinMax()

        def band(at):
            return volume_property_from({
                "opacity": [(lo, 0.0), (at - 0.3, 0.0), (at, 0.9), (at + 0.3, 0.0), (hi, 0.0)],
                "color": [(lo, 0.9, 0.3, 0.1), (hi, 0.2, 0.6, 1.0)], "shade": True})
        r = reader_of("shell")
        reads = []
        r.AddObserver(vtkCommand.EndEvent, lambda o, e: reads.append(1))
        scenes = []
        for at in (-1.2, 1.2):
            mapper = vtkparc.vtkParallelRayCastMapper()
            mapper.SetInputConnection(r.GetOutputPort())
            ren, rw = offscreen_scene(mapper, band(at), 64, 64)
            ren.ResetCamera()
            scenes.append((mapper, rw, at))
        per_render = []
        for mapper, rw, at in scenes + scenes:
            before = len(reads)
            rw.Render()
            per_render.append(len(reads) - before)
            image = mapper.GetLastImage()
            w, h, _ = image.GetDimensions()
            got = vtk_to_numpy(image.GetPointData().GetArray("RGBA")).reshape(h, w, 4)
            want, _ = render(reader_of("shell", sparse=False), band(at), size=64, azimuth=0.0,
                             elevation=0.0)
            np.testing.assert_array_equal(got, want, err_msg=f"band at {at}")
            self.assertGreater(float(got[..., 3].max()), 0.0)
        print("reads per render (A, B, A, B):", per_render)
        self.assertEqual(per_render[1:], [1, 0, 0])  # B adds its bricks once; then neither reads

    def test_no_apron_without_gradients(self):
        """Unshaded (no gradients) the bricks have no apron, (c + 1)^3 floats instead of
        (c + 3)^3; switching shading on for the same mapper reads them again with one; both
        pictures the dense path's, bit for bit."""
        lo, hi = GRIDS["blobs"].evalMinMax()
        tf = random_transfer_function(41, (lo, hi))
        r = reader_of("blobs")
        mapper = vtkparc.vtkParallelRayCastMapper()
        mapper.SetInputConnection(r.GetOutputPort())
        prop = volume_property_from(tf)
        prop.SetShade(False)
        ren, rw = offscreen_scene(mapper, prop, 64, 64)
        ren.ResetCamera()  # as render() sets its camera
        ren.GetActiveCamera().Azimuth(40.0)
        ren.GetActiveCamera().Elevation(0.0)
        ren.GetActiveCamera().OrthogonalizeViewUp()
        ren.ResetCameraClippingRange()
        aprons = []
        for shade in (False, True, False):
            prop.SetShade(shade)
            rw.Render()
            image = mapper.GetLastImage()
            w, h, _ = image.GetDimensions()
            got = vtk_to_numpy(image.GetPointData().GetArray("RGBA")).reshape(h, w, 4)
            want, _ = render(reader_of("blobs", sparse=False), prop, size=64, azimuth=40.0,
                             elevation=0.0)
            np.testing.assert_array_equal(got, want, err_msg=f"shade {shade}")
            volume = vtkparc.vtkPARCSparseVolume.GetData(r.GetOutput())
            aprons.append(volume.GetBrickApron())
            self.assertGreater(volume.GetNumberOfBricks(), 0)
            self.assertGreater(float(got[..., 3].max()), 0.0)
        print("brick aprons (unshaded, shaded, unshaded):", aprons)
        self.assertEqual(aprons, [0, 1, 1])  # switching shading off again keeps what it has

    def test_what_sparse_cannot_do_is_an_error(self):
        lo, hi = GRIDS["blobs"].evalMinMax()
        prop = volume_property_from(random_transfer_function(7, (lo, hi)))
        for setup in (lambda m: m.PreIntegrationOn(), lambda m: m.UseReferenceIntegratorOn()):
            errors = []
            r = reader_of("blobs")
            rgba, _ = render(r, prop, mapper_setup=setup, errors=errors)
            self.assertTrue(errors)
            self.assertEqual(float(rgba[..., 3].max()), 0.0)

    def test_consumers_that_do_not_ask_get_dense_samples(self):
        r = reader_of("blobs")
        lo, hi = GRIDS["blobs"].evalMinMax()
        render(r, volume_property_from(random_transfer_function(3, (lo, hi))))
        self.assertTrue(is_sparse(r))
        r.Modified()
        r.Update()  # no one asks for bricks now
        self.assertFalse(is_sparse(r))
        self.assertEqual(r.GetOutput().GetPointData().GetScalars().GetNumberOfTuples(),
                         r.GetOutput().GetNumberOfPoints())


if __name__ == "__main__":
    unittest.main(verbosity=2)
