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
