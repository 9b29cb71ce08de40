# OpenEXR 3 (Debian's libopenexr-dev) ships a CMake config package.
vtk_module_find_package(PACKAGE OpenEXR VERSION 3 CONFIG_MODE)
vtk_module_add_module(PARC::IO
  CLASSES vtkPARCEXRWriter)
vtk_module_link(PARC::IO PRIVATE OpenEXR::OpenEXR)
vtk_module_compile_features(PARC::IO PUBLIC cxx_std_14)
