# SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
# SPDX-License-Identifier: BSD-3-Clause
"""Synthetic sparse data for the OpenVDB tests, written by the tests themselves (pyopenvdb)."""
import math


def add_gaussian_blobs(grid, rng, count, centre, radius, peak):
    """Add `count` Gaussian blobs to the active values of the float grid `grid`: centres uniform
    in [-centre, centre]^3 (index space), standard deviations uniform in radius = (lo, hi),
    peaks uniform in peak = (lo, hi), drawn from the random.Random `rng` in that order; every
    voxel within three standard deviations whose blob value exceeds 1e-3 gains it (and is
    active). Overlapping blobs add up."""
    acc = grid.getAccessor()
    for _ in range(count):
        c = [rng.uniform(-centre, centre) for _ in range(3)]
        r = rng.uniform(*radius)
        p = rng.uniform(*peak)
        reach = int(math.ceil(3 * r))
        for z in range(int(c[2]) - reach, int(c[2]) + reach + 1):
            for y in range(int(c[1]) - reach, int(c[1]) + reach + 1):
                for x in range(int(c[0]) - reach, int(c[0]) + reach + 1):
                    d2 = (x - c[0]) ** 2 + (y - c[1]) ** 2 + (z - c[2]) ** 2
                    v = p * math.exp(-d2 / (2 * r * r))
                    if v > 1e-3:
                        acc.setValueOn((x, y, z), acc.getValue((x, y, z)) + v)
