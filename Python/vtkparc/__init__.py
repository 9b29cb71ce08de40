"""vtkPARC: polygon assisted ray casting for VTK.

    import vtkparc
    cubes = vtkparc.vtkPARCCubeFilter()
    balancer = vtkparc.vtkSlabBalancer()
    mapper = vtkparc.vtkParallelRayCastMapper()

The classes are ordinary VTK algorithms and work with python3-paraview's `vtkmodules`.
"""
# The mapper draws into OpenGL render windows, whose vtkRenderWindow override lives here.
import vtkmodules.vtkRenderingOpenGL2  # noqa: F401

from .vtkPARCFilters import *  # noqa: F401,F403
from .vtkPARCRendering import *  # noqa: F401,F403
from .vtkPARCIO import *  # noqa: F401,F403
