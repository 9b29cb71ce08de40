# SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
# SPDX-License-Identifier: BSD-3-Clause
"""The scene the MPI and pvbatch render checks share: neghip from its raw file and its transfer
function (both from Scripts/parc_datasets.py), and an off-screen window around a volume."""
import os
import sys

import vtkmodules.vtkRenderingOpenGL2  # noqa: F401

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "Scripts"))
from parc_datasets import offscreen_scene, raw_reader, volume_property  # noqa: E402, F401  (re-exported)


def neghip_reader(raw):
    """A reader of neghip's raw file that reads only the slices it is asked for."""
    return raw_reader("neghip", raw)


def last_image(mapper):
    """The mapper's last float image as numpy arrays: RGBA (H, W, 4) and depth (H, W), or
    (None, None) before the first one."""
    from vtkmodules.util.numpy_support import vtk_to_numpy
    out = mapper.GetLastImage()
    if out is None:
        return None, None
    w, h, _ = out.GetDimensions()
    pd = out.GetPointData()
    rgba = vtk_to_numpy(pd.GetArray("RGBA")).reshape(h, w, 4).copy()
    depth = vtk_to_numpy(pd.GetArray("Depth")).reshape(h, w).copy()
    return rgba, depth

