set(classes
  vtkParallelRayCastMapper)

# Ray geometry, scan conversion and the integrators in plain C++ (tested without a window).
set(nowrap_classes
  vtkPARCCompositor
  vtkPARCRayCaster)

vtk_module_add_module(PARC::Rendering
  CLASSES ${classes}
  NOWRAP_CLASSES ${nowrap_classes})
vtk_module_compile_features(PARC::Rendering PUBLIC cxx_std_14)
