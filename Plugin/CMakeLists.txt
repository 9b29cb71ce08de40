# The plugin reuses the module targets the top level built (MODULES without MODULE_FILES),
# adding only client-server wrapping and the server-manager XML.
paraview_add_plugin(PARCPlugin
  REQUIRED_ON_SERVER
  VERSION "${PROJECT_VERSION}"
  MODULES PARC::Filters
  SERVER_MANAGER_XML PARCFilters.xml
  MODULES PARC::IO SERVER_MANAGER_XML PARCReaders.xml # the OpenVDB reader (keywords accumulate)
  XML_DOCUMENTATION OFF) # ON needs Qt5 Help at configure time
