vtk_module_add_module(PARC::PVRendering
  CLASSES vtkPARCVolumeRepresentation)
