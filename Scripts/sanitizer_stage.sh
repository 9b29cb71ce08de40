#!/usr/bin/env bash
# SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
# SPDX-License-Identifier: BSD-3-Clause
#
#   Scripts/sanitizer_stage.sh     the sanitizer stage of `Scripts/run.sh test`
#
# An AddressSanitizer + UndefinedBehaviorSanitizer build of the modules and their tests in a
# build folder of its own ($VTKPARC_ASAN_BUILD_DIR, default ./build-asan), then: every C++ test,
# and the stress suite (Testing/Python/stress_suite.py) with the sanitizer runtime preloaded
# into Python. Any report fails the stage (UBSan halts on its first error).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${VTKPARC_ASAN_BUILD_DIR:-$root/build-asan}
mpi_flags="--oversubscribe"
[ "$(id -u)" -eq 0 ] && mpi_flags="--allow-run-as-root;--oversubscribe"
# -fno-sanitize=vptr: the vptr check needs the dynamic type's RTTI to come from instrumented
# code; VTK's own libraries are not built with sanitizers, so every object that crosses into
# them (all of the pipeline) would be reported falsely.
flags="-fsanitize=address,undefined -fno-sanitize=vptr -fno-omit-frame-pointer -fno-sanitize-recover=undefined"
mkdir -p "$build"
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPython3_EXECUTABLE=/usr/bin/python3 \
  "-DMPIEXEC_PREFLAGS=$mpi_flags" -DVTKPARC_BUILD_PLUGIN=OFF -DVTKPARC_BUILD_BENCHMARKS=OFF \
  "-DCMAKE_CXX_FLAGS=$flags" "-DCMAKE_EXE_LINKER_FLAGS=-fsanitize=address,undefined" \
  "-DCMAKE_SHARED_LINKER_FLAGS=-fsanitize=address,undefined" >"$build/configure.log" 2>&1 \
  || { cat "$build/configure.log"; exit 1; }
ninja -C "$build"

xvfb=(xvfb-run -a -s "-noreset -screen 0 1280x1024x24")
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
cd "$build"
# Tests that open a render window draw through Mesa's llvmpipe, whose JIT-compiled shader code
# allocates blocks it never frees, in code LeakSanitizer sees as "<unknown module>" (no library
# a suppression could name): leak checking is off for them; address and undefined-behaviour
# checks stay on. The plain C++ algorithm tests below open no window and are leak-checked.
algorithms="TestPARCCubeGrid|TestPARCSlabPartition|TestPARCSlabLayout|TestPARCCubeFilter|TestSlabBalancer"
algorithms="$algorithms|TestPARCEXRWriter|TestPARCEXRRoundTrip|TestPARCBrickStore|TestPARCRayCaster|TestPARCPreIntegration"
algorithms="$algorithms|TestPARCCompositor|TestPARCPieceMove|TestPARCRayGeometry|TestPARCSparseCast"
echo "== sanitizers: C++ algorithm tests (leaks checked too)"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 "${xvfb[@]}" ctest --output-on-failure -j2 -R "$algorithms"
echo "== sanitizers: C++ tests that draw (leak checking off, see above)"
ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 "${xvfb[@]}" ctest --output-on-failure -j2 -R "Cxx" -E "$algorithms"
# The stress suite in Python: /usr/bin/python3 is not instrumented, so the runtime is preloaded;
# Python's own allocations at exit are not ours to check (leaks off).
echo "== sanitizers: the stress suite"
pythonpath="$build/$(sed -n 's/^VTKPARC_PYTHON_DESTINATION:[A-Z]*=//p' "$build/CMakeCache.txt")"
LD_PRELOAD="$(g++ -print-file-name=libasan.so):$(g++ -print-file-name=libubsan.so)" \
  ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 PYTHONPATH="$pythonpath" \
  "${xvfb[@]}" /usr/bin/python3 "$root/Testing/Python/stress_suite.py" --jobs 2 --timeout 300
