# The plugin reuses the module targets the top level built (MODULES without MODULE_FILES),
# adding only client-server wrapping and the server-manager XML. The representation module
# needs ParaView's RemotingViews, so it is built here and not in the standalone package.
vtk_module_scan(
  MODULE_FILES     "${CMAKE_CURRENT_SOURCE_DIR}/Representation/vtk.module"
  REQUEST_MODULES  PARC::PVRendering
  PROVIDES_MODULES vtkparc_pv_modules)
vtk_module_build(
  MODULES ${vtkparc_pv_modules}
  INSTALL_EXPORT vtkPARCPV
  PACKAGE vtkPARCPV)

paraview_add_plugin(PARCPlugin
  REQUIRED_ON_SERVER
  VERSION "${PROJECT_VERSION}"
  MODULES PARC::Filters PARC::Rendering PARC::IO ${vtkparc_pv_modules}
  SERVER_MANAGER_XML PARCFilters.xml PARCRepresentation.xml PARCReaders.xml
  XML_DOCUMENTATION OFF) # ON needs Qt5 Help at configure time
