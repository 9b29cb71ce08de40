# cmake -DBUILD_DIR=... -DPREFIX=... -DPYTHON=... -DPYDEST=... -P InstallAndImport.cmake
file(REMOVE_RECURSE "${PREFIX}")
execute_process(COMMAND "${CMAKE_COMMAND}" --install "${BUILD_DIR}" --prefix "${PREFIX}"
  RESULT_VARIABLE rc OUTPUT_QUIET)
if (rc)
  message(FATAL_ERROR "cmake --install failed: ${rc}")
endif ()
# Only the installed tree on the path: the build tree must not leak in. One class of each
# wrapped module (Filters, Rendering, IO) is constructed, all loaded from the installed tree.
set(_check [[
import sys
import vtkparc
objects = [vtkparc.vtkPARCCubeFilter(), vtkparc.vtkSlabBalancer(),
           vtkparc.vtkParallelRayCastMapper(), vtkparc.vtkPARCEXRWriter()]
for module in ["vtkparc"] + ["vtkparc." + m for m in ("vtkPARCFilters", "vtkPARCRendering", "vtkPARCIO")]:
    path = sys.modules[module].__file__
    assert path.startswith(sys.argv[1]), path
# The C++ libraries behind them too (found through the installed RPATH).
with open("/proc/self/maps") as maps:
    libraries = {line.split()[-1] for line in maps if "libvtkPARC" in line}
assert libraries and all(path.startswith(sys.argv[1]) for path in libraries), libraries
print("vtkparc installed OK", vtkparc.__file__, " ".join(o.GetClassName() for o in objects))
]])
execute_process(
  COMMAND "${CMAKE_COMMAND}" -E env "PYTHONPATH=${PREFIX}/${PYDEST}"
    "${PYTHON}" -c "${_check}" "${PREFIX}"
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}${err}")
if (rc)
  message(FATAL_ERROR "import from the install tree failed: ${rc}")
endif ()
