# SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
# SPDX-License-Identifier: BSD-3-Clause
"""vtkparc from Python: the PARC counts of neghip against an independent numpy computation
over the raw file, the balancer against itertools brute force, and bad input."""
import itertools
import math
import os
import sys
import unittest

import numpy as np
from vtkmodules.vtkCommonDataModel import vtkPiecewiseFunction
from vtkmodules.vtkIOImage import vtkImageReader2

import vtkparc

DATA = os.environ.get("VTKPARC_DATA_DIR", os.path.join(os.path.dirname(__file__), "..", "..", "..", "Data"))
NEGHIP = os.path.join(DATA, "neghip_64x64x64_uint8.raw")


def read_neghip():
    reader = vtkImageReader2()
    reader.SetFileName(NEGHIP)
    reader.SetFileDimensionality(3)
    reader.SetDataScalarTypeToUnsignedChar()
    reader.SetDataExtent(0, 63, 0, 63, 0, 63)
    reader.FileLowerLeftOn()  # the raw file is x fastest, y up: no flip
    return reader


def numpy_cube_ranges(vol, level):
    """Per-cube (min, max) straight from the definition: cube i spans samples
    [i c, min((i+1) c, dims-1)] with c = ceil((dims-1) / 2^L)."""
    nz, ny, nx = vol.shape
    sizes = [max(1, math.ceil((d - 1) / 2 ** level)) for d in (nx, ny, nz)]
    counts = [math.ceil((d - 1) / c) for d, c in zip((nx, ny, nz), sizes)]
    mins = np.empty(counts[::-1])
    maxs = np.empty(counts[::-1])
    cx, cy, cz = sizes
    for k in range(counts[2]):
        for j in range(counts[1]):
            for i in range(counts[0]):
                block = vol[k * cz: min((k + 1) * cz, nz - 1) + 1,
                            j * cy: min((j + 1) * cy, ny - 1) + 1,
                            i * cx: min((i + 1) * cx, nx - 1) + 1]
                mins[k, j, i] = block.min()
                maxs[k, j, i] = block.max()
    return mins, maxs


class TestPARCCubes(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.volume = np.fromfile(NEGHIP, dtype=np.uint8).reshape(64, 64, 64)  # z, y, x
        cls.reader = read_neghip()

    def test_counts_match_numpy(self):
        for level in (2, 3, 4, 5):
            mins, maxs = numpy_cube_ranges(self.volume, level)
            for lo, hi in ((40, 255), (0, 10), (100, 120), (200, 255)):
                f = vtkparc.vtkPARCCubeFilter()
                f.SetInputConnection(self.reader.GetOutputPort())
                f.SetLevel(level)
                f.SetLowThreshold(lo)
                f.SetHighThreshold(hi)
                f.Update()
                nonempty = (maxs >= lo) & (mins <= hi)
                self.assertEqual(f.GetNumberOfNonEmptyCubes(), int(nonempty.sum()), (level, lo, hi))
                for axis, np_axes in ((0, (0, 1)), (1, (0, 2)), (2, (1, 2))):
                    counts = f.GetSlabCounts(axis)
                    expected = nonempty.sum(axis=np_axes)
                    got = [counts.GetValue(i) for i in range(counts.GetNumberOfValues())]
                    self.assertEqual(got, expected.tolist(), (level, lo, hi, axis))
                self.assertEqual(f.GetOutput().GetNumberOfCells(), 6 * int(nonempty.sum()))

    def test_opacity_function(self):
        mins, maxs = numpy_cube_ranges(self.volume, 4)
        otf = vtkPiecewiseFunction()
        otf.AddPoint(0, 0)
        otf.AddPoint(40, 0)
        otf.AddPoint(255, 1)
        f = vtkparc.vtkPARCCubeFilter()
        f.SetInputConnection(self.reader.GetOutputPort())
        f.SetLevel(4)
        f.SetOpacityFunction(otf)
        f.UseOpacityFunctionOn()
        f.Update()
        # > 0 exactly on (40, inf): a cube is visible iff its max exceeds 40.
        self.assertEqual(f.GetNumberOfNonEmptyCubes(), int((maxs > 40).sum()))
        # Editing the function alone re-classifies: with a zero node at 200 the function is
        # zero on [0, 200] and positive on (200, inf).
        otf.AddPoint(200, 0)
        f.Update()
        self.assertEqual(f.GetNumberOfNonEmptyCubes(), int((maxs > 200).sum()))

    def test_balancer_matches_brute_force(self):
        f = vtkparc.vtkPARCCubeFilter()
        f.SetInputConnection(self.reader.GetOutputPort())
        f.SetLevel(4)
        f.SetLowThreshold(40)
        f.SetHighThreshold(255)
        f.Update()
        counts = f.GetSlabCounts(2)
        costs = [counts.GetValue(i) for i in range(counts.GetNumberOfValues())]
        n, pieces = len(costs), 4
        prefix = np.concatenate([[0], np.cumsum(costs)])
        best_max, best_sq = math.inf, math.inf
        mean = prefix[-1] / pieces
        for inner in itertools.combinations_with_replacement(range(n + 1), pieces - 1):
            cuts = (0,) + inner + (n,)
            piece_costs = [prefix[cuts[p + 1]] - prefix[cuts[p]] for p in range(pieces)]
            best_max = min(best_max, max(piece_costs))
            best_sq = min(best_sq, sum((c - mean) ** 2 for c in piece_costs))
        b = vtkparc.vtkSlabBalancer()
        b.SetInputConnection(f.GetOutputPort())
        b.SetNumberOfPieces(pieces)
        b.SetMethodToNaive()
        b.Update()
        naive = b.GetImbalance()
        b.SetMethodToMinMax()
        b.Update()
        self.assertEqual(b.GetMaximumPieceCost(), best_max)
        balanced = b.GetImbalance()
        b.SetMethodToMinSquaredDeviation()
        b.Update()
        self.assertAlmostEqual(b.GetSquaredDeviation(), best_sq, places=6)
        self.assertLess(balanced, naive)
        table = b.GetOutput()
        self.assertEqual(table.GetNumberOfRows(), pieces)
        print(f"neghip level 4, {pieces} pieces: naive max/mean {naive:.3f}, MinMax {balanced:.3f}")

    def test_bad_input_reports_errors(self):
        errors = []
        b = vtkparc.vtkSlabBalancer()
        b.AddObserver("ErrorEvent", lambda obj, ev: errors.append(ev))
        b.GetExecutive().AddObserver("ErrorEvent", lambda obj, ev: None)
        b.SetNumberOfPieces(0)
        b.Update()
        self.assertTrue(errors)
        self.assertEqual(b.GetOutput().GetNumberOfRows(), 0)
        self.assertIn("NumberOfPieces", str(b))


if __name__ == "__main__":
    unittest.main(argv=[sys.argv[0], "-v"])
