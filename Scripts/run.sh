#!/usr/bin/env bash
# SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
# SPDX-License-Identifier: BSD-3-Clause
#
#   Scripts/run.sh main [main-job options]   install what is missing, build, run the main job
#   Scripts/run.sh test [ctest options]      install what is missing, build, run every test, then
#                                            the sanitizer stage (Scripts/sanitizer_stage.sh)
#
# Debian 12, as root or with sudo. The build goes to $VTKPARC_BUILD_DIR (default ./build).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${VTKPARC_BUILD_DIR:-$root/build}
mode=${1:-}
case "$mode" in
  main|test) shift ;;
  *) echo "usage: $0 main|test [options]" >&2; exit 2 ;;
esac

# ---- 1. packages (Debian's ParaView 5.11 and its VTK 9.2: the one VTK; never libvtk9-dev)
packages=(paraview paraview-dev python3-paraview libglew-dev libdouble-conversion-dev
  libhwy-dev libopenvdb-dev python3-openvdb libboost-iostreams-dev libopenexr-dev libopenmpi-dev openmpi-bin python3-mpi4py
  xvfb xauth libgl1-mesa-dri ninja-build cmake g++ clang-format python3-dev python3-numpy python3-matplotlib)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo=sudo
  echo "== installing: ${missing[*]}"
  $sudo apt-get update -q
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q "${missing[@]}"
fi

# ---- 2. configure and build (Release; /usr/bin/python3, not a pyenv shim on PATH)
mpi_flags="--oversubscribe"
[ "$(id -u)" -eq 0 ] && mpi_flags="--allow-run-as-root;--oversubscribe"
mkdir -p "$build"
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DPython3_EXECUTABLE=/usr/bin/python3 "-DMPIEXEC_PREFLAGS=$mpi_flags" >"$build/configure.log" 2>&1 \
  || { cat "$build/configure.log"; exit 1; }
ninja -C "$build"

# The package directory as configured (lib/pythonX.Y/site-packages for /usr/bin/python3).
pydest=$(sed -n 's/^VTKPARC_PYTHON_DESTINATION:[A-Z]*=//p' "$build/CMakeCache.txt" 2>/dev/null || true)
[ -n "$pydest" ] || pydest="lib/$(/usr/bin/python3 -c 'import sys; print(f"python{sys.version_info.major}.{sys.version_info.minor}")')/site-packages"
pythonpath="$build/$pydest"
xvfb=(xvfb-run -a -s "-noreset -screen 0 1280x1024x24")
# ---- 3. the job
if [ "$mode" = main ]; then
  # A balanced parallel render of neghip on 4 ranks (binary swap), then its balance report.
  out=${VTKPARC_OUTPUT_DIR:-$root/parc-output}
  mpi=(mpirun --oversubscribe -np "${VTKPARC_RANKS:-4}")
  [ "$(id -u)" -eq 0 ] && mpi=(mpirun --allow-run-as-root --oversubscribe -np "${VTKPARC_RANKS:-4}")
  "${xvfb[@]}" "${mpi[@]}" env PYTHONPATH="$pythonpath" /usr/bin/python3 "$root/Scripts/parc_render.py" --out "$out" "$@"
  PYTHONPATH="$pythonpath" /usr/bin/python3 "$root/Scripts/parc_report.py" --out "$out"
else
  (cd "$build" && "${xvfb[@]}" ctest --output-on-failure -j2 "$@")
  # The sanitizer stage: ASan + UBSan build of its own, C++ tests and the stress suite.
  # (VTKPARC_SKIP_SANITIZERS=1 leaves it out of a quick local run; CI always runs it.)
  if [ "${VTKPARC_SKIP_SANITIZERS:-0}" != 1 ] || [ "${CI:-}" = true ]; then
    bash "$root/Scripts/sanitizer_stage.sh"
  fi
fi
