# vtkPARC: polygon assisted ray casting for VTK and ParaView.
#
# One configure against ParaView 5.11's bundled VTK 9.2 (the only VTK) builds
#   1. the VTK modules (Filters/, later Rendering/ and IO/), once;
#   2. the standalone Python package `vtkparc` for /usr/bin/python3 next to vtkmodules;
#   3. the ParaView plugin (Plugin/) over the same module targets;
#   4. tests (ctest) and benchmarks (Benchmarks/).
cmake_minimum_required(VERSION 3.16)
project(vtkPARC VERSION 0.1.0 LANGUAGES C CXX) # C: VTK::mpi links MPI::MPI_C

option(BUILD_SHARED_LIBS "Build shared libraries" ON)
option(BUILD_TESTING "Build the tests" ON)
option(VTKPARC_BUILD_PLUGIN "Build the ParaView plugin" ON)
option(VTKPARC_BUILD_BENCHMARKS "Build the benchmarks" ON)

include(GNUInstallDirs)
if (NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  # Debug builds make VTK's test driver trap FP exceptions, which llvmpipe raises in GLX.
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif ()
set(DISABLE_FLOATING_POINT_EXCEPTIONS ON CACHE BOOL "read by vtkTestingRenderingDriver.cmake")
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_BINDIR}")
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
# Installed libraries, Python modules and the plugin find each other relative to themselves.
set(CMAKE_INSTALL_RPATH "$ORIGIN;$ORIGIN/../..;$ORIGIN/../../..")
set(CMAKE_INSTALL_RPATH_USE_LINK_PATH ON)

# ParaView first, with named components: without them its config asks VTK for every
# component, GUISupportQt included, which needs Qt5 development files.
find_package(ParaView 5.11 REQUIRED COMPONENTS RemotingCore RemotingServerManager)
find_package(VTK REQUIRED CONFIG
  PATHS "${ParaView_DIR}/vtk" NO_DEFAULT_PATH
  COMPONENTS CommonCore CommonDataModel CommonExecutionModel CommonSystem
             FiltersCore FiltersSources FiltersModeling
             IOImage IOXML ImagingCore InteractionStyle
             ParallelCore ParallelMPI
             RenderingCore RenderingOpenGL2 RenderingVolume RenderingVolumeOpenGL2
             TestingCore TestingRendering
             WrappingPythonCore Python)
if (NOT VTK_VERSION VERSION_GREATER_EQUAL 9.2)
  message(FATAL_ERROR "vtkPARC needs ParaView's VTK >= 9.2, found ${VTK_VERSION} in ${VTK_DIR}")
endif ()
message(STATUS "vtkPARC: ParaView ${ParaView_VERSION}, VTK ${VTK_VERSION}, Python ${Python3_EXECUTABLE}")
if (NOT Python3_EXECUTABLE MATCHES "^/usr/bin/")
  message(WARNING "python3-paraview's modules are built for /usr/bin/python3; got ${Python3_EXECUTABLE}. "
                  "Pass -DPython3_EXECUTABLE=/usr/bin/python3 (a pyenv shim may shadow it on PATH).")
endif ()

set(VTKPARC_PYTHON_DESTINATION
  "${CMAKE_INSTALL_LIBDIR}/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages"
  CACHE STRING "Where the vtkparc Python package is installed, relative to the prefix")
set(VTKPARC_PYTHONPATH "${CMAKE_BINARY_DIR}/${VTKPARC_PYTHON_DESTINATION}")
set(VTKPARC_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/Data")

if (BUILD_TESTING)
  include(CTest)
  # vtk_add_test_* resolve baselines through ExternalData, which insists on a store.
  set(ExternalData_OBJECT_STORES "${CMAKE_BINARY_DIR}/ExternalData/Objects" CACHE STRING "")
  # ParaView's VTK has no vtkpython; vtk_add_test_python passes vtkpython's --enable-bt,
  # which python3 rejects: a shim drops it.
  file(WRITE "${CMAKE_BINARY_DIR}/vtkpython-shim"
    "#!/bin/sh\n[ \"$1\" = --enable-bt ] && shift\nexec \"${Python3_EXECUTABLE}\" \"$@\"\n")
  file(CHMOD "${CMAKE_BINARY_DIR}/vtkpython-shim"
    PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
  set(_vtk_testing_python_exe "${CMAKE_BINARY_DIR}/vtkpython-shim")
  set(VTK_MPI_NUMPROCS 2)
endif ()

# OpenEXR 3 (IO/): found here too so its imported target is visible to the IO tests.
find_package(OpenEXR 3 REQUIRED CONFIG)
# Google Highway (Rendering/, libhwy-dev): the fast integrator's gathering pass in AVX2
# (vtkPARCChunkPasses). Optional: without it that pass stays the compiler's scalar loop,
# the same pictures bit for bit, slower.
find_package(hwy 1.0 CONFIG QUIET)
if (NOT hwy_FOUND)
  message(STATUS "vtkPARC: Google Highway (libhwy-dev) not found; the AVX2 gathering pass is off")
endif ()
# OpenVDB (IO/): Debian's libopenvdb-dev ships FindOpenVDB.cmake in its own directory.
list(APPEND CMAKE_MODULE_PATH "/usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/OpenVDB")
find_package(OpenVDB REQUIRED)

# ---- the modules, built once
vtk_module_scan(
  MODULE_FILES     "${CMAKE_CURRENT_SOURCE_DIR}/Filters/vtk.module"
                   "${CMAKE_CURRENT_SOURCE_DIR}/Rendering/vtk.module"
                   "${CMAKE_CURRENT_SOURCE_DIR}/IO/vtk.module"
  REQUEST_MODULES  PARC::Filters PARC::Rendering PARC::IO
  PROVIDES_MODULES vtkparc_modules
  ENABLE_TESTS     "${BUILD_TESTING}")
vtk_module_build(
  MODULES ${vtkparc_modules}
  INSTALL_EXPORT vtkPARC
  PACKAGE vtkPARC
  TEST_INPUT_DATA_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}/Filters/Testing/Data")

# ---- the standalone Python package: `import vtkparc`
vtk_module_wrap_python(
  MODULES             ${vtkparc_modules}
  TARGET              PARC::Python
  WRAPPED_MODULES     vtkparc_wrapped_modules
  INSTALL_EXPORT      vtkPARCPython
  PYTHON_PACKAGE      "vtkparc"
  MODULE_DESTINATION  "${VTKPARC_PYTHON_DESTINATION}"
  CMAKE_DESTINATION   "${CMAKE_INSTALL_LIBDIR}/cmake/vtkparc"
  LIBRARY_DESTINATION "${CMAKE_INSTALL_LIBDIR}"
  BUILD_STATIC        OFF
  INSTALL_HEADERS     OFF)
configure_file("${CMAKE_CURRENT_SOURCE_DIR}/Python/vtkparc/__init__.py"
  "${VTKPARC_PYTHONPATH}/vtkparc/__init__.py" COPYONLY)
install(FILES "${VTKPARC_PYTHONPATH}/vtkparc/__init__.py" DESTINATION "${VTKPARC_PYTHON_DESTINATION}/vtkparc")

# ---- the ParaView plugin over the same module targets (no MODULE_FILES: not built twice)
if (VTKPARC_BUILD_PLUGIN)
  paraview_plugin_scan(
    PLUGIN_FILES      "${CMAKE_CURRENT_SOURCE_DIR}/Plugin/paraview.plugin"
    PROVIDES_PLUGINS  vtkparc_plugins
    ENABLE_BY_DEFAULT ON)
  paraview_plugin_build(
    PLUGINS ${vtkparc_plugins}
    RUNTIME_DESTINATION "${CMAKE_INSTALL_BINDIR}"
    LIBRARY_DESTINATION "${CMAKE_INSTALL_LIBDIR}"
    LIBRARY_SUBDIRECTORY "paraview-plugins")
  set(VTKPARC_PLUGIN "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}/paraview-plugins/PARCPlugin/PARCPlugin.so")
endif ()

if (VTKPARC_BUILD_BENCHMARKS)
  add_subdirectory(Benchmarks)
endif ()

if (BUILD_TESTING)
  ExternalData_add_target(vtkPARC-data)
  add_subdirectory(Testing)
endif ()
