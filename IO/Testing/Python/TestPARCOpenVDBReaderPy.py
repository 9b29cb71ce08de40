# SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
# SPDX-License-Identifier: BSD-3-Clause
"""vtkPARCOpenVDBReader from Python, on grids pyopenvdb writes here (a level-set sphere, a fog
volume made from it, scattered blobs; seeded): values equal pyopenvdb's own dense copy; the
sparse cube classification (from the tree) equals vtkPARCCubeFilter's on the densified grid for
seeded random transfer functions (parc_datasets.random_transfer_function), cube by cube; the
mapper renders the reader's output exactly as it renders the same samples handed over as a
vtkImageData; a transfer function that makes the background visible renders it.

    python3 TestPARCOpenVDBReaderPy.py <temp dir>"""
import os
import random
import sys
import unittest

import numpy as np
import pyopenvdb as vdb
from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkCommand
from vtkmodules.vtkCommonDataModel import vtkImageData, vtkPiecewiseFunction
from vtkmodules.vtkRenderingCore import vtkRenderer, vtkRenderWindow, vtkVolume
import vtkmodules.vtkRenderingOpenGL2  # noqa: F401

import vtkparc

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..")
sys.path.insert(0, os.path.join(ROOT, "Scripts"))
from parc_datasets import random_transfer_function, volume_property_from  # noqa: E402
sys.path.insert(0, os.path.join(ROOT, "Testing", "Python"))
from parc_test_vdb import add_gaussian_blobs  # noqa: E402
TEMP = os.path.abspath(sys.argv[1])
del sys.argv[1]  # the rest is for unittest
PATH = os.path.join(TEMP, "TestPARCOpenVDBReaderPy.vdb")


def make_grids(seed=3):
    """The sphere (level set: +background outside, -background inside the band), a fog volume
    from it (0 outside, 1 deep inside, a ramp across the band) and seeded Gaussian blobs."""
    sphere = vdb.createLevelSetSphere(radius=11.0, center=(0.5, -1.0, 2.0), voxelSize=1.0, halfWidth=3.0)
    sphere.name = "sphere"
    # The fog as OpenVDB's sdfToFogVolume makes it: background 0, inactive outside; inside the
    # band 0..1; the interior (inactive -background tiles and voxels) active at 1.
    bg = sphere.background
    fog = vdb.FloatGrid(0.0)
    fog.name = "fog"
    facc = fog.getAccessor()
    for item in sphere.citerAllValues():
        if not item.active and item.value > 0:
            continue
        v = 1.0 if not item.active else float(min(1.0, max(0.0, -item.value / bg)))
        if item.count == 1:
            facc.setValueOn(item.min, v)
        else:
            fog.fill(item.min, item.max, v, True)
    rng = random.Random(seed)
    blobs = vdb.FloatGrid(0.0)
    blobs.name = "blobs"
    add_gaussian_blobs(blobs, rng, 4, 15, (2.0, 4.0), (0.5, 2.0))
    blobs.transform = vdb.createLinearTransform(voxelSize=0.75)
    return {"sphere": sphere, "fog": fog, "blobs": blobs}


GRIDS = make_grids()
vdb.write(PATH, grids=list(GRIDS.values()))


def reader_of(name):
    r = vtkparc.vtkPARCOpenVDBReader()
    r.SetFileName(PATH)
    r.SetGridName(name)
    r.Update()
    return r


def dense_numpy(grid, box):
    """pyopenvdb's own dense copy of `box` ((min), (max)), as a (z, y, x) array."""
    (x0, y0, z0), (x1, y1, z1) = box
    a = np.empty((x1 - x0 + 1, y1 - y0 + 1, z1 - z0 + 1), dtype=np.float32)
    grid.copyToArray(a, ijk=(x0, y0, z0))
    return a.transpose(2, 1, 0)


def as_image_data(image):
    """The same samples as a fresh vtkImageData (not the reader's object)."""
    out = vtkImageData()
    out.SetExtent(image.GetExtent())
    out.SetOrigin(image.GetOrigin())
    out.SetSpacing(image.GetSpacing())
    values = vtk_to_numpy(image.GetPointData().GetScalars()).copy()
    array = numpy_to_vtk(values, deep=1)
    array.SetName("copy")
    out.GetPointData().SetScalars(array)
    return out


def render(data_or_port, prop, size=96, azimuth=30.0, elevation=20.0):
    mapper = vtkparc.vtkParallelRayCastMapper()
    if isinstance(data_or_port, vtkImageData):
        mapper.SetInputData(data_or_port)
    else:
        mapper.SetInputConnection(data_or_port)
    volume = vtkVolume()
    volume.SetMapper(mapper)
    volume.SetProperty(prop)
    ren = vtkRenderer()
    ren.AddVolume(volume)
    rw = vtkRenderWindow()
    rw.SetSize(size, size)
    rw.SetMultiSamples(0)
    rw.SetOffScreenRendering(1)
    rw.AddRenderer(ren)
    ren.ResetCamera()
    cam = ren.GetActiveCamera()
    cam.Azimuth(azimuth)
    cam.Elevation(elevation)
    cam.OrthogonalizeViewUp()
    ren.ResetCameraClippingRange()
    rw.Render()
    image = mapper.GetLastImage()
    w, h, _ = image.GetDimensions()
    return vtk_to_numpy(image.GetPointData().GetArray("RGBA")).reshape(h, w, 4).copy()


class TestPARCOpenVDBReaderPy(unittest.TestCase):
    def test_grid_list_and_metadata(self):
        r = vtkparc.vtkPARCOpenVDBReader()
        r.SetFileName(PATH)
        r.UpdateInformation()
        names = sorted(r.GetGridNameByIndex(i) for i in range(r.GetNumberOfGrids()))
        self.assertEqual(names, sorted(GRIDS))
        for name, grid in GRIDS.items():
            r.SetGridName(name)
            r.UpdateInformation()
            self.assertEqual(r.GetSelectedGridName(), name)
            self.assertEqual(r.GetBackgroundValue(), grid.background)
            self.assertEqual(r.GetActiveVoxelCount(), grid.activeVoxelCount())
            (x0, y0, z0), (x1, y1, z1) = grid.evalActiveVoxelBoundingBox()
            self.assertEqual(tuple(r.GetActiveBoundingBox()), (x0, x1, y0, y1, z0, z1))

    def test_values_equal_pyopenvdb(self):
        for name, grid in GRIDS.items():
            r = reader_of(name)
            out = r.GetOutput()
            box = grid.evalActiveVoxelBoundingBox()
            want = dense_numpy(grid, box)
            got = vtk_to_numpy(out.GetPointData().GetScalars()).reshape(want.shape)
            np.testing.assert_array_equal(got, want, err_msg=name)
            # Point (i, j, k) is the world position of index (i, j, k).
            x0, y0, z0 = box[0]
            world = grid.transform.indexToWorld((x0, y0, z0))
            self.assertTrue(np.allclose(out.GetPoint(0), world), (name, out.GetPoint(0), world))

    def test_sparse_classification_equals_the_cube_filter(self):
        """For seeded random transfer functions over each grid's value range (which often makes
        the level set's +background visible: the last node's opacity clamps past it), the cube
        classification from the tree equals vtkPARCCubeFilter's on the dense output."""
        checked = visible_background = 0
        for name in GRIDS:
            r = reader_of(name)
            lo, hi = r.GetOutput().GetScalarRange()
            for seed in range(6):
                tf = random_transfer_function(100 * seed + len(name), (lo, hi))
                opacity = volume_property_from(tf).GetScalarOpacity()
                for level in (2, 4):
                    cubes = vtkparc.vtkPARCCubeFilter()
                    cubes.SetInputConnection(r.GetOutputPort())
                    cubes.SetLevel(level)
                    cubes.UseOpacityFunctionOn()
                    cubes.SetOpacityFunction(opacity)
                    cubes.Update()
                    dense = cubes.GetCubeRangeImage()
                    sparse = r.ComputeSparseCubeRanges(level, opacity)
                    self.assertIsNotNone(sparse)
                    self.assertEqual(dense.GetDimensions(), sparse.GetDimensions())
                    for array in ("CubeMinimum", "CubeMaximum", "NonEmpty"):
                        np.testing.assert_array_equal(
                            vtk_to_numpy(sparse.GetPointData().GetArray(array)),
                            vtk_to_numpy(dense.GetPointData().GetArray(array)),
                            err_msg=f"{name} seed {seed} level {level} {array}")
                    flags = vtk_to_numpy(sparse.GetPointData().GetArray("NonEmpty"))
                    self.assertEqual(int(flags.sum()), cubes.GetNumberOfNonEmptyCubes())
                    checked += 1
                    visible_background += opacity.GetValue(r.GetBackgroundValue()) > 0
        self.assertEqual(checked, 36)
        self.assertGreater(visible_background, 0)  # the case that matters was exercised

    def test_sparse_slab_balance_equals_the_dense_one(self):
        """Slab counts summed from the sparse classification, balanced with SetSlabCosts, give
        the pieces the balancer gives from vtkPARCCubeFilter on the densified grid."""
        from vtkmodules.vtkCommonCore import vtkIdTypeArray
        for name, seed in (("sphere", 7), ("blobs", 8)):
            r = reader_of(name)
            tf = random_transfer_function(seed, r.GetOutput().GetScalarRange())
            opacity = volume_property_from(tf).GetScalarOpacity()
            level = 4
            cubes = vtkparc.vtkPARCCubeFilter()
            cubes.SetInputConnection(r.GetOutputPort())
            cubes.SetLevel(level)
            cubes.UseOpacityFunctionOn()
            cubes.SetOpacityFunction(opacity)
            dense_balancer = vtkparc.vtkSlabBalancer()
            dense_balancer.SetInputConnection(cubes.GetOutputPort())
            dense_balancer.SetNumberOfPieces(3)
            dense_balancer.SetMethodToMinMax()
            dense_balancer.Update()
            sparse = r.ComputeSparseCubeRanges(level, opacity)
            nx, ny, nz = sparse.GetDimensions()
            flags = vtk_to_numpy(sparse.GetPointData().GetArray("NonEmpty")).reshape(nz, ny, nx)
            counts = flags.sum(axis=(1, 2)).astype(np.int64)
            dense_counts = vtk_to_numpy(cubes.GetOutput().GetFieldData().GetArray("SlabCountsZ"))
            np.testing.assert_array_equal(counts, dense_counts, err_msg=name)
            costs = vtkIdTypeArray()
            for c in counts:
                costs.InsertNextValue(int(c))
            size = [0, 0, 0]
            cubes.GetCubeSizeInUse(size)
            sparse_balancer = vtkparc.vtkSlabBalancer()
            sparse_balancer.SetSlabCosts(costs)
            sparse_balancer.SetWholeExtent(r.GetActiveBoundingBox())
            sparse_balancer.SetSlabWidth(size[2])
            sparse_balancer.SetNumberOfPieces(3)
            sparse_balancer.SetMethodToMinMax()
            sparse_balancer.Update()
            for p in range(3):
                a, b = [0] * 6, [0] * 6
                dense_balancer.GetPieceExtent(p, a)
                sparse_balancer.GetPieceExtent(p, b)
                self.assertEqual(a, b, (name, p))
                self.assertEqual(dense_balancer.GetPieceCost(p), sparse_balancer.GetPieceCost(p))

    def test_render_equals_image_data(self):
        for name, seed in (("fog", 1), ("blobs", 2), ("sphere", 3)):
            r = reader_of(name)
            tf = random_transfer_function(seed, r.GetOutput().GetScalarRange())
            a = render(r.GetOutputPort(), volume_property_from(tf))
            # The mapper asked the reader for its sparse volume: the dense samples come from
            # a reader nobody asked (see TestPARCSparseRenderPy for the sparse/dense checks).
            b = render(as_image_data(reader_of(name).GetOutput()), volume_property_from(tf))
            self.assertGreater(float(a[..., 3].max()), 0.05, name)
            np.testing.assert_array_equal(a, b, err_msg=name)

    def test_visible_background_renders(self):
        """The fog's background is 0. Transparent at 0: the corners of the bounding box (outside
        the sphere's footprint) stay clear; opaque at 0: they are covered, as a dense grid of
        the same samples would be."""
        r = reader_of("fog")
        self.assertEqual(r.GetBackgroundValue(), 0.0)

        def prop(background_alpha):
            return volume_property_from({
                "opacity": [(0.0, background_alpha), (0.5, 0.0), (1.0, 0.8)],
                "color": [(0.0, 0.2, 0.4, 1.0), (1.0, 1.0, 0.8, 0.2)], "shade": False})
        # Straight down an axis: the box's image is a square, the sphere's a disc inside it.
        clear = render(r.GetOutputPort(), prop(0.0), size=64, azimuth=0.0, elevation=0.0)
        seen = render(r.GetOutputPort(), prop(0.3), size=64, azimuth=0.0, elevation=0.0)
        alpha_clear, alpha_seen = clear[..., 3], seen[..., 3]
        covered = alpha_seen > 0.01
        ys, xs = np.nonzero(covered)
        self.assertGreater(len(xs), 0)
        y0, y1, x0, x1 = ys.min(), ys.max(), xs.min(), xs.max()
        # A corner of the box's square, outside the disc: background only.
        cy, cx = y0 + 2, x0 + 2
        self.assertLess(float(alpha_clear[cy, cx]), 1e-6)
        self.assertGreater(float(alpha_seen[cy, cx]), 0.1)
        # The square is filled, not only the disc.
        square = (y1 - y0 + 1) * (x1 - x0 + 1)
        self.assertGreater(int(covered.sum()), 0.95 * square)
        self.assertLess(int((alpha_clear > 0.01).sum()), 0.85 * square)

    def test_unknown_grid_is_an_error(self):
        seen = []
        r = vtkparc.vtkPARCOpenVDBReader()
        r.AddObserver(vtkCommand.ErrorEvent, lambda obj, event: seen.append(event))
        r.GetExecutive().AddObserver(vtkCommand.ErrorEvent, lambda obj, event: seen.append(event))
        r.SetFileName(PATH)
        r.SetGridName("nope")
        r.Update()
        self.assertTrue(seen)
        self.assertEqual(r.GetNumberOfGrids(), 3)  # the list is still there, to choose from
        self.assertIsNone(r.GetSelectedGridName())
        self.assertIsNone(r.ComputeSparseCubeRanges(3, None))


if __name__ == "__main__":
    unittest.main()
