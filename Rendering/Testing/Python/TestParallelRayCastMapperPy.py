# SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
# SPDX-License-Identifier: BSD-3-Clause
"""vtkParallelRayCastMapper from Python: the CT head (shaded, 16-bit) against the same baseline
as the C++ test, skipping and early termination that never change the picture beyond their
bounds, thread-count independence, counters and the float image.

    python3 TestParallelRayCastMapperPy.py <baseline dir> <temp dir>"""
import os
import sys
import unittest

import numpy as np
from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkSMPTools
from vtkmodules.vtkCommonDataModel import vtkImageData, vtkPiecewiseFunction
from vtkmodules.vtkFiltersSources import vtkSphereSource
from vtkmodules.vtkRenderingCore import (vtkActor, vtkColorTransferFunction, vtkPolyDataMapper,
                                         vtkRenderer, vtkRenderWindow, vtkVolume,
                                         vtkVolumeProperty, vtkWindowToImageFilter)
from vtkmodules.vtkTestingRendering import vtkTesting
import vtkmodules.vtkRenderingOpenGL2  # noqa: F401

import vtkparc

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..")
DATA = os.environ.get("VTKPARC_DATA_DIR", os.path.join(ROOT, "Data"))
sys.path.insert(0, os.path.join(ROOT, "Scripts"))
from parc_datasets import load_image, raw_reader, scene_property, volume_property  # noqa: E402
BASELINES, TEMP = (os.path.abspath(p) for p in sys.argv[1:3])
del sys.argv[1:3]  # the rest is for unittest


def ct_head():
    return load_image("cthead", DATA)


def ct_property():
    # The C++ test's transfer function and shading: both are checked against one baseline.
    return volume_property("cthead")


def neghip():
    r = raw_reader("neghip", os.path.join(DATA, "neghip_64x64x64_uint8.raw"))
    r.Update()
    return r.GetOutput()


def neghip_property():
    return volume_property("neghip")


def scene(data, prop, size=300, height=None):
    mapper = vtkparc.vtkParallelRayCastMapper()
    mapper.SetInputData(data)
    volume = vtkVolume()
    volume.SetMapper(mapper)
    volume.SetProperty(prop)
    ren = vtkRenderer()
    ren.AddVolume(volume)
    rw = vtkRenderWindow()
    rw.SetSize(size, height or size)
    rw.SetMultiSamples(0)
    rw.AddRenderer(ren)
    return mapper, ren, rw


def bilinear_at_pixel_centres(image, width, height):
    """`image` (h, w, c), texel edges on the edges of a width x height viewport, sampled
    bilinearly at the viewport's pixel centres (clamped at the border, as the texture is)."""
    h, w = image.shape[:2]

    def weights(pixels, texels):
        u = np.clip((np.arange(pixels) + 0.5) * texels / pixels - 0.5, 0, texels - 1)
        i0 = np.minimum(np.floor(u).astype(int), texels - 1)
        return i0, np.minimum(i0 + 1, texels - 1), u - i0

    x0, x1, fx = weights(width, w)
    y0, y1, fy = weights(height, h)
    rows = image[y0] * (1 - fy)[:, None, None] + image[y1] * fy[:, None, None]
    return rows[:, x0] * (1 - fx)[None, :, None] + rows[:, x1] * fx[None, :, None]


class TestParallelRayCastMapperPy(unittest.TestCase):
    def test_ct_head_matches_the_cxx_baseline(self):
        mapper, ren, rw = scene(ct_head(), ct_property())
        ren.SetBackground(0.05, 0.05, 0.1)
        cam = ren.GetActiveCamera()
        cam.ParallelProjectionOn()
        cam.SetViewUp(0, 0, -1)
        cam.SetPosition(0, -1, 0)
        cam.SetFocalPoint(0, 0, 0)
        ren.ResetCamera()
        cam.Azimuth(-35)
        cam.Elevation(10)
        cam.Zoom(1.3)
        ren.ResetCameraClippingRange()
        rw.Render()
        t = vtkTesting()
        for arg in ("-V", os.path.join(BASELINES, "TestParallelRayCastMapperCTHead.png"), "-T", TEMP):
            t.AddArgument(arg)
        t.SetRenderWindow(rw)
        # VTK's image comparison with the C++ tests' threshold (10).
        self.assertEqual(t.RegressionTest(10), vtkTesting.PASSED)
        self.assertGreater(mapper.GetNumberOfEarlyTerminatedRays(), 0)
        self.assertGreater(mapper.GetNumberOfNonEmptyCubes(), 0)

    def render_rgba(self, mapper, rw):
        rw.Render()
        image = mapper.GetLastImage()
        return vtk_to_numpy(image.GetPointData().GetArray("RGBA")).copy()

    def test_skipping_and_termination_bounds(self):
        mapper, ren, rw = scene(neghip(), neghip_property(), 160)
        for azimuth, elevation, parallel in ((0, 0, False), (35, 20, True), (120, -40, False), (90, 89, True)):
            cam = ren.GetActiveCamera()
            cam.SetParallelProjection(parallel)
            ren.ResetCamera()
            cam.Azimuth(azimuth)
            cam.Elevation(elevation)
            cam.OrthogonalizeViewUp()
            ren.ResetCameraClippingRange()
            mapper.SkipEmptySpaceOn()
            mapper.EarlyRayTerminationOff()
            skipped = self.render_rgba(mapper, rw)
            samples_skipped = mapper.GetNumberOfSamples()
            mapper.SkipEmptySpaceOff()
            full = self.render_rgba(mapper, rw)
            samples_full = mapper.GetNumberOfSamples()
            self.assertLessEqual(np.abs(skipped - full).max(), 1e-6, (azimuth, elevation, parallel))
            self.assertLess(samples_skipped, samples_full)
            mapper.SkipEmptySpaceOn()
            mapper.EarlyRayTerminationOn()
            terminated = self.render_rgba(mapper, rw)
            self.assertLessEqual(np.abs(terminated - full).max(), 1e-3)
            print(f"view {azimuth},{elevation} {'parallel' if parallel else 'perspective'}: samples "
                  f"{samples_skipped} with skipping, {samples_full} without; "
                  f"{mapper.GetNumberOfEarlyTerminatedRays()} rays terminated early")

    def test_thread_count_does_not_change_the_image(self):
        mapper, ren, rw = scene(neghip(), neghip_property(), 128)
        ren.ResetCamera()
        ren.GetActiveCamera().Azimuth(40)
        images = []
        for threads in (1, 2, 5):
            vtkSMPTools.Initialize(threads)
            images.append(self.render_rgba(mapper, rw))
        vtkSMPTools.Initialize(0)
        self.assertTrue(np.array_equal(images[0], images[1]) and np.array_equal(images[0], images[2]))

    def test_default_gradient_opacity_is_no_gradient_opacity(self):
        # vtkVolumeProperty.GetGradientOpacity() creates a function of 1 everywhere (VTK's own
        # mappers call it): the same picture, bit for bit, without gradients, as no function; a
        # function that is not 1 everywhere (or not clamped) still counts. Curated and seeded
        # random transfer functions.
        data = neghip()
        for seed in (-1, 0, 1, 2):
            prop = scene_property("neghip", seed, data.GetPointData().GetScalars().GetRange())
            prop.ShadeOff()
            mapper, ren, rw = scene(data, prop, 96)
            ren.ResetCamera()
            ren.GetActiveCamera().Azimuth(25 + 40 * seed)
            plain = self.render_rgba(mapper, rw)
            self.assertGreater(plain[:, 3].max(), 0.05)
            default = prop.GetGradientOpacity()
            self.assertEqual(default.GetSize(), 2)  # VTK's default: what the rule has to catch
            self.assertTrue(np.array_equal(plain, self.render_rgba(mapper, rw)), f"seed {seed}")
            self.assertEqual(mapper.GetGradientMemory(), 0)
            default.ClampingOff()
            unclamped = self.render_rgba(mapper, rw)
            self.assertFalse(np.array_equal(plain, unclamped), f"seed {seed}: clamping off ignored")
            default.ClampingOn()
            default.AddPoint(3.0, 0.4)
            self.assertFalse(np.array_equal(plain, self.render_rgba(mapper, rw)),
                             f"seed {seed}: a gradient opacity of 0.4 ignored")
            # Turned off again (or back to 1 everywhere), the last render's function is gone.
            prop.DisableGradientOpacityOn()
            self.assertTrue(np.array_equal(plain, self.render_rgba(mapper, rw)), f"seed {seed}: disabled")
            prop.DisableGradientOpacityOff()
            default.RemovePoint(3.0)
            self.assertTrue(np.array_equal(plain, self.render_rgba(mapper, rw)), f"seed {seed}: back to 1")

    def test_gradients_at_the_samples_give_the_stored_picture(self):
        # Shaded, with gradient opacity: the table kept (default limit) and computed at the
        # samples (limit 0) are the same bits; the limit switches between them both ways.
        prop = ct_property()
        gradient = vtkPiecewiseFunction()
        gradient.AddPoint(0, 0.2)
        gradient.AddPoint(200, 1.0)
        prop.SetGradientOpacity(gradient)
        mapper, ren, rw = scene(ct_head(), prop, 120)
        ren.ResetCamera()
        ren.GetActiveCamera().Azimuth(30)
        stored = self.render_rgba(mapper, rw)
        self.assertGreater(mapper.GetGradientMemory(), 0)
        mapper.SetMaximumGradientMemory(0)
        at_samples = self.render_rgba(mapper, rw)
        self.assertEqual(mapper.GetGradientMemory(), 0)
        self.assertTrue(np.array_equal(stored, at_samples))
        self.assertGreater(stored[:, 3].max(), 0.5)
        mapper.SetMaximumGradientMemory(1024)
        self.assertTrue(np.array_equal(stored, self.render_rgba(mapper, rw)))
        self.assertGreater(mapper.GetGradientMemory(), 0)

    def render_gradient_forms(self, data, prop, none_limit):
        """A 64^3 volume (3 MB of float gradients) rendered with its gradients in the three
        forms the memory limit chooses: floats (the default limit), packed words (2 MB: 3 MB
        of floats do not fit, 1 MB packed does) and at the samples (`none_limit` MB); the
        memory each keeps checked. Their float RGBA images."""
        mapper, ren, rw = scene(data, prop, 160)
        ren.ResetCamera()
        ren.GetActiveCamera().Elevation(25)
        voxels = data.GetNumberOfPoints()
        images = []
        for limit, words in ((None, 3 * voxels + 1), (2.0, voxels + 1), (none_limit, 0)):
            if limit is not None:
                mapper.SetMaximumGradientMemory(limit)
            images.append(self.render_rgba(mapper, rw))
            self.assertEqual(mapper.GetGradientMemory(), 4 * words)
        return images

    def test_packed_gradients_of_8_bit_data(self):
        # 8-bit data keeps 3 floats per voxel while they stay in cache (neghip's 3 MB), one
        # packed word (4 bytes, not 12) where only that fits the memory limit, and none at a
        # limit of 0: the same bits each time; shaded, with gradient opacity.
        data = neghip()
        prop = neghip_property()
        prop.ShadeOn()
        gradient = vtkPiecewiseFunction()
        gradient.AddPoint(0, 0.3)
        gradient.AddPoint(40, 1.0)
        prop.SetGradientOpacity(gradient)
        floats, packed, at_samples = self.render_gradient_forms(data, prop, 0)
        self.assertTrue(np.array_equal(floats, packed))
        self.assertTrue(np.array_equal(floats, at_samples))
        self.assertGreater(floats[:, 3].max(), 0.5)

    def test_packed_gradients_of_16_bit_data(self):
        # 16-bit data (neghip times 200, differences up to about 50000) keeps 3 floats per voxel
        # while they fit the limit, and none at a limit where even packed words do not: the same
        # bits. In between, one packed word per voxel with a shared exponent: close, not equal.
        src = neghip()
        values = vtk_to_numpy(src.GetPointData().GetScalars()).astype(np.uint16) * 200
        data = vtkImageData()
        data.SetDimensions(src.GetDimensions())
        data.SetSpacing(src.GetSpacing())
        array = numpy_to_vtk(values, deep=True)
        array.SetName("scaled")
        data.GetPointData().SetScalars(array)
        curated = neghip_property()
        prop = vtkVolumeProperty()
        opacity, color = vtkPiecewiseFunction(), vtkColorTransferFunction()
        node = [0.0] * 4
        for i in range(curated.GetScalarOpacity().GetSize()):
            curated.GetScalarOpacity().GetNodeValue(i, node)
            opacity.AddPoint(200 * node[0], node[1], node[2], node[3])
        node = [0.0] * 6
        for i in range(curated.GetRGBTransferFunction().GetSize()):
            curated.GetRGBTransferFunction().GetNodeValue(i, node)
            color.AddRGBPoint(200 * node[0], node[1], node[2], node[3], node[4], node[5])
        prop.SetScalarOpacity(opacity)
        prop.SetColor(color)
        prop.SetInterpolationTypeToLinear()
        prop.ShadeOn()
        floats, packed, at_samples = self.render_gradient_forms(data, prop, 0.5)  # neither fits
        self.assertTrue(np.array_equal(floats, at_samples))
        self.assertGreater(floats[:, 3].max(), 0.5)
        diff = np.abs(packed - floats)
        print(f"16-bit packed gradients: max {diff.max():.3g}, RMS {np.sqrt((diff ** 2).mean()):.3g} from floats")
        self.assertGreater(diff.max(), 0)
        self.assertLess(diff.max(), 2e-3)
        self.assertLess(np.sqrt((diff ** 2).mean()), 1e-4)

    def test_screenshot_is_the_float_image_over_what_was_drawn(self):
        # Ray (i, j) goes through pixel (i, j)'s centre and the display draws texel (i, j) on
        # that pixel, premultiplied over what is there: the window is the float image over the
        # window without the volume, rounded (1.5/255 per channel: an 8-bit framebuffer rounds
        # the blend, and Mesa's llvmpipe the fragment's colour and alpha before it). With
        # ImageSampleDistance 2 a pixel shows the bilinear blend of the rays around
        # its centre (texel centres on the rays). A display that stretches or shifts the image
        # by half a pixel is 20-50/255 off at edges. Curated and seeded random transfer
        # functions, wide and tall windows, perspective and parallel, opaque geometry.
        data = neghip()
        for k, seed in enumerate((-1, 4, 9, 23)):
            width, height = ((104, 77), (77, 104))[k % 2]
            mapper, ren, rw = scene(data, scene_property("neghip", seed, (0, 255)), width, height)
            ren.SetBackground(0.1, 0.1, 0.15)
            if k >= 2:
                sphere = vtkSphereSource()
                sphere.SetCenter(40, 30, 32)
                sphere.SetRadius(14)
                actor = vtkActor()
                actor.SetMapper(vtkPolyDataMapper())
                actor.GetMapper().SetInputConnection(sphere.GetOutputPort())
                ren.AddActor(actor)
            cam = ren.GetActiveCamera()
            cam.SetParallelProjection(k % 2 == 1)
            ren.ResetCamera()
            cam.Azimuth(25 + 40 * k)
            cam.Elevation(15)
            cam.Zoom(1.5)
            ren.ResetCameraClippingRange()
            for sample_distance in (1, 2):
                mapper.SetImageSampleDistance(sample_distance)
                rw.Render()
                shot = self.grab(rw)
                out = mapper.GetLastImage()
                w, h, _ = out.GetDimensions()
                rgba = vtk_to_numpy(out.GetPointData().GetArray("RGBA")).reshape(h, w, 4).astype(float)
                ren.GetVolumes().GetItemAsObject(0).VisibilityOff()
                rw.Render()
                under = self.grab(rw)
                ren.GetVolumes().GetItemAsObject(0).VisibilityOn()
                if sample_distance > 1:
                    rgba = bilinear_at_pixel_centres(rgba, width, height)
                expected = 255 * rgba[:, :, :3] + (1 - rgba[:, :, 3:4]) * under
                diff = np.abs(shot - expected).max()
                print(f"seed {seed} {width}x{height} image sample distance {sample_distance}: "
                      f"screenshot - float over background max {diff:.2f}/255")
                self.assertGreater(rgba[:, :, 3].max(), 0.1)
                self.assertLessEqual(diff, 1.5 if sample_distance == 1 else 2.5, (seed, sample_distance))

    def test_one_mapper_in_several_windows(self):
        # The display's texture and shader belong to one window's context: a mapper shown in
        # another window, back in the first, and after its window is gone draws the same.
        import gc
        mapper = vtkparc.vtkParallelRayCastMapper()
        mapper.SetInputData(neghip())
        volume = vtkVolume()
        volume.SetMapper(mapper)
        volume.SetProperty(neghip_property())

        def window():
            ren = vtkRenderer()
            ren.AddVolume(volume)
            rw = vtkRenderWindow()
            rw.SetSize(64, 48)
            rw.SetMultiSamples(0)
            rw.AddRenderer(ren)
            ren.ResetCamera()
            rw.Render()
            return ren, rw

        ren_a, rw_a = window()
        first = self.grab(rw_a)
        ren_b, rw_b = window()
        self.assertTrue(np.array_equal(self.grab(rw_b), first))
        rw_a.Render()
        self.assertTrue(np.array_equal(self.grab(rw_a), first))
        ren_a.RemoveVolume(volume)
        rw_a.Finalize()
        del ren_a, rw_a
        gc.collect()
        rw_b.Render()
        self.assertTrue(np.array_equal(self.grab(rw_b), first))
        self.assertGreater(first.max(), 100)

    @staticmethod
    def grab(rw):
        grabber = vtkWindowToImageFilter()
        grabber.SetInput(rw)
        grabber.SetInputBufferTypeToRGB()
        grabber.ReadFrontBufferOff()
        grabber.Update()
        w, h, _ = grabber.GetOutput().GetDimensions()
        return vtk_to_numpy(grabber.GetOutput().GetPointData().GetScalars()).reshape(h, w, 3).astype(float)

    def test_depth_and_counters(self):
        mapper, ren, rw = scene(neghip(), neghip_property(), 96)
        ren.ResetCamera()
        rw.Render()
        image = mapper.GetLastImage()
        self.assertEqual(image.GetDimensions()[:2], (96, 96))
        depth = vtk_to_numpy(image.GetPointData().GetArray("Depth"))
        alpha = vtk_to_numpy(image.GetPointData().GetArray("RGBA"))[:, 3]
        # Depth is finite exactly where something was visible.
        self.assertTrue(np.array_equal(np.isfinite(depth), alpha > 0))
        self.assertGreater(mapper.GetNumberOfRays(), 0)
        self.assertGreaterEqual(mapper.GetNumberOfSamples(), mapper.GetNumberOfVisibleSamples())
        self.assertIn("SampleDistance", str(mapper))


if __name__ == "__main__":
    unittest.main(argv=[sys.argv[0], "-v"])
