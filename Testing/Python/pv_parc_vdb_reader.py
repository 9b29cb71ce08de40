# SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
# SPDX-License-Identifier: BSD-3-Clause
"""pvbatch [under mpirun] pv_parc_vdb_reader.py PARCPlugin.so <temp dir>

Loads the plugin, writes a .vdb with pyopenvdb (a level-set sphere and a vector grid), opens
it through ParaView's reader factory (OpenDataFile picks "PARC OpenVDB Reader" for .vdb) and
checks it against the standalone vtkparc reader run serially in this process: the grid list
offers only the scalar grid, the point count and scalar range over all ranks, background and
active-voxel count. Prints OK."""
import os
import sys

from paraview import servermanager as sm
from paraview.simple import *  # noqa: F401,F403
import pyopenvdb as vdb

import vtkparc

plugin, temp = sys.argv[1:3]
LoadPlugin(plugin, remote=False, ns=globals())
pm = sm.vtkProcessModule.GetProcessModule()
ranks = pm.GetNumberOfLocalPartitions()
path = os.path.join(os.path.abspath(temp), f"pv_parc_vdb_reader_{ranks}.vdb")
# pvbatch runs this script on the first rank only (not --symmetric): it writes the file before
# any rank's reader opens it.
sphere = vdb.createLevelSetSphere(radius=9.0, center=(0.0, 1.0, 2.0), voxelSize=0.5, halfWidth=3.0)
sphere.name = "sphere"
velocity = vdb.Vec3SGrid()
velocity.name = "A_velocity"  # sorts first: the list must skip it
velocity.getAccessor().setValueOn((0, 0, 0), (1, 0, 0))
vdb.write(path, grids=[sphere, velocity])

reader = OpenDataFile(path)
ok = reader is not None and reader.GetXMLName() == "PARCOpenVDBReader"
reader.UpdatePipeline()
names = list(reader.GetProperty("ScalarGridNamesInfo"))
info = reader.GetDataInformation()
points = info.GetNumberOfPoints()
lo, hi = info.GetPointDataInformation().GetArrayInformation("sphere").GetComponentRange(0)
reader.UpdatePipelineInformation()
background = reader.GetProperty("BackgroundValue")[0]
active = reader.GetProperty("ActiveVoxelCount")[0]

ref = vtkparc.vtkPARCOpenVDBReader()
ref.SetFileName(path)
ref.Update()
out = ref.GetOutput()
rlo, rhi = out.GetScalarRange()
expected = (["sphere"], out.GetNumberOfPoints(), (rlo, rhi), ref.GetBackgroundValue(), ref.GetActiveVoxelCount())
got = (names, points, (lo, hi), background, active)
print(f"ranks={ranks} reader={reader.GetXMLName() if reader else None} got={got} expected={expected}", flush=True)
print("OK" if ok and got == expected else "MISMATCH", flush=True)
