# Benchmarks are built with the project but never run by ctest: timings belong here, not in
# tests. Run them with Benchmarks/run_benchmarks.py (writes CSV and plots).
add_executable(BenchmarkPARCFilters BenchmarkPARCFilters.cxx)
target_link_libraries(BenchmarkPARCFilters PRIVATE PARC::Filters VTK::CommonCore VTK::CommonDataModel)
vtk_module_autoinit(TARGETS BenchmarkPARCFilters MODULES PARC::Filters VTK::CommonDataModel)
