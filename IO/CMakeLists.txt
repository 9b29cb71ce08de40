# OpenEXR 3 (Debian's libopenexr-dev) ships a CMake config package.
vtk_module_find_package(PACKAGE OpenEXR VERSION 3 CONFIG_MODE)
# OpenVDB: Debian's libopenvdb-dev ships FindOpenVDB.cmake (found by the top-level CMakeLists,
# which puts its directory on CMAKE_MODULE_PATH).
vtk_module_find_package(PACKAGE OpenVDB)
vtk_module_add_module(PARC::IO
  CLASSES vtkPARCEXRWriter vtkPARCOpenVDBReader
  SOURCES vtkPARCSparseCubes.cxx
  PRIVATE_HEADERS vtkPARCSparseCubes.h)
vtk_module_link(PARC::IO PRIVATE OpenEXR::OpenEXR OpenVDB::openvdb)
vtk_module_compile_features(PARC::IO PUBLIC cxx_std_14)
# OpenVDB 10 needs C++17 (only the implementation includes it).
vtk_module_compile_features(PARC::IO PRIVATE cxx_std_17)
