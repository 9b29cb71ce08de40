# SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
# SPDX-License-Identifier: BSD-3-Clause
"""pvbatch [under mpirun] pv_parc_filters.py PARCPlugin.so neghip.raw

Loads the plugin, runs "PARC Cubes" and "Slab Balancer" on neghip, and checks them against
the standalone vtkparc package run serially in this process: the cube count over all ranks,
and the balanced table (one row per piece, with the serial partition's costs even though
each rank only holds its own cubes)."""
import sys

from paraview import servermanager as sm
from paraview.simple import *  # noqa: F401,F403

import vtkparc
from vtkmodules.vtkIOImage import vtkImageReader2

plugin, raw = sys.argv[1:3]
LoadPlugin(plugin, remote=False, ns=globals())
ranks = sm.vtkProcessModule.GetProcessModule().GetNumberOfLocalPartitions()

reader = ImageReader(FileNames=[raw], DataScalarType="unsigned char", DataExtent=[0, 63, 0, 63, 0, 63],
                     FileLowerLeft=1)
cubes = PARCCubes(Input=reader, Scalars=["POINTS", "ImageFile"], Level=4, LowThreshold=40, HighThreshold=255)
balancer = SlabBalancer(Input=cubes, NumberOfPieces=4, Method="MinMax", SlabAxis="Z")
balancer.UpdatePipeline()

# The same computation, serial and standalone.
ref_reader = vtkImageReader2()
ref_reader.SetFileName(raw)
ref_reader.SetFileDimensionality(3)
ref_reader.SetDataScalarTypeToUnsignedChar()
ref_reader.SetDataExtent(0, 63, 0, 63, 0, 63)
ref_reader.FileLowerLeftOn()
ref = vtkparc.vtkPARCCubeFilter()
ref.SetInputConnection(ref_reader.GetOutputPort())
ref.SetLevel(4)
ref.SetLowThreshold(40)
ref.SetHighThreshold(255)
ref_balancer = vtkparc.vtkSlabBalancer()
ref_balancer.SetInputConnection(ref.GetOutputPort())
ref_balancer.SetNumberOfPieces(4)
ref_balancer.Update()

cells = cubes.GetDataInformation().GetNumberOfCells()
expected_cells = 6 * ref.GetNumberOfNonEmptyCubes()
table = sm.Fetch(balancer)
costs = [table.GetValueByName(r, "Cost").ToDouble() for r in range(table.GetNumberOfRows())]
expected_costs = [ref_balancer.GetPieceCost(p) for p in range(4)]
print(f"ranks={ranks} cube faces={cells} (expected {expected_cells}) "
      f"piece costs={costs} (expected {expected_costs})", flush=True)
ok = cells == expected_cells and costs == expected_costs
print("OK" if ok else "MISMATCH", flush=True)
if not ok:
    sys.exit(1)  # on success let pvbatch finalize MPI itself: sys.exit(0) here kills the satellites
