set(classes
  vtkPARCCubeFilter
  vtkPARCSparseVolume
  vtkSlabBalancer)

# The algorithms in plain C++ (no VTK object model): the cube lattice and its min/max pass,
# the visible-value set, the slab layout and the slab partitions (local and over ranks). Not wrapped; tested directly in C++.
set(nowrap_classes
  vtkPARCBrickStore
  vtkPARCCubeGrid
  vtkPARCDistributedPartition
  vtkPARCOpacitySupport
  vtkPARCSlabLayout
  vtkPARCSlabPartition)

vtk_module_add_module(PARC::Filters
  CLASSES ${classes}
  NOWRAP_CLASSES ${nowrap_classes}
  NOWRAP_HEADERS vtkPARCScalarTypes.h)
vtk_module_compile_features(PARC::Filters PUBLIC cxx_std_14)
