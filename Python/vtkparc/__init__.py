"""vtkPARC: polygon assisted ray casting for VTK.

    import vtkparc
    cubes = vtkparc.vtkPARCCubeFilter()
    balancer = vtkparc.vtkSlabBalancer()

The classes are ordinary VTK algorithms and work with python3-paraview's `vtkmodules`.
"""
from .vtkPARCFilters import *  # noqa: F401,F403
