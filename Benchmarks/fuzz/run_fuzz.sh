#!/usr/bin/env bash
# SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
# SPDX-License-Identifier: BSD-3-Clause
#
#   Benchmarks/fuzz/run_fuzz.sh <build dir> [seconds=300] [work dir=/tmp/vtkparc-fuzz-vdb]
#
# Fuzz vtkPARCOpenVDBReader with libFuzzer (Debian 12: clang-14, libfuzzer-14-dev; not in
# CI). The reader's sources are compiled into the target with ASan + UBSan and coverage; VTK,
# OpenVDB and vtkPARCFilters are the build's and the system's libraries (uninstrumented: their
# crashes are still caught, their branches do not guide the fuzzer). Seeds are small grids
# written by pyopenvdb. Findings go to <work dir>/crash-*, oom-*, timeout-*; the log to
# <work dir>/fuzz.log.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
build=$(cd "${1:?usage: run_fuzz.sh <build dir> [seconds] [work dir]}" && pwd)
seconds=${2:-300}
work=${3:-/tmp/vtkparc-fuzz-vdb}
mkdir -p "$work/corpus"
vtkinc=/usr/include/paraview-5.11
clang++-14 -std=c++17 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined \
  -I"$root/IO" -I"$build/IO" -I"$root/Filters" -I"$build/Filters" -I"$vtkinc" \
  "$here/FuzzPARCOpenVDBReader.cxx" "$root/IO/vtkPARCOpenVDBReader.cxx" "$root/IO/vtkPARCSparseCubes.cxx" \
  -L"$build/lib" -Wl,-rpath,"$build/lib" -lvtkPARCFilters \
  -lvtkCommonExecutionModel-pv5.11 -lvtkCommonDataModel-pv5.11 -lvtkCommonCore-pv5.11 -lvtksys-pv5.11 \
  -lopenvdb -lImath-3_1 -ltbb -lpthread -o "$work/FuzzPARCOpenVDBReader"
/usr/bin/python3 - "$work/corpus" <<'PY'
import os, sys
import pyopenvdb as vdb
out = sys.argv[1]
s = vdb.createLevelSetSphere(radius=3.0, center=(0, 0, 0), voxelSize=1.0, halfWidth=2.0)
s.name = "sphere"
vdb.write(os.path.join(out, "sphere.vdb"), grids=[s])
h = s.deepCopy()
h.saveFloatAsHalf = True
vdb.write(os.path.join(out, "sphere-half.vdb"), grids=[h])
g = vdb.FloatGrid(0.5)
g.name = "few"
a = g.getAccessor()
for c in ((0, 0, 0), (9, -3, 4), (17, 17, 17)):
    a.setValueOn(c, 1.0)
g.fill((24, 0, 0), (31, 7, 7), 2.0, True)
g.transform = vdb.createLinearTransform(voxelSize=0.25)
v = vdb.Vec3SGrid()
v.name = "vec"
v.getAccessor().setValueOn((1, 2, 3), (1, 0, 0))
vdb.write(os.path.join(out, "few-and-vector.vdb"), grids=[g, v])
e = vdb.FloatGrid(2.0)
e.name = "empty"
vdb.write(os.path.join(out, "empty.vdb"), grids=[e])
PY
cd "$work"
# Fork mode with the ignore flags: a finding is written out and the run goes on, so one run of
# a few minutes lists every kind of finding, not only the first.
ASAN_OPTIONS=detect_leaks=0:alloc_dealloc_mismatch=0 "$work/FuzzPARCOpenVDBReader" -max_total_time="$seconds" -timeout=10 \
  -fork=1 -ignore_crashes=1 -ignore_ooms=1 -ignore_timeouts=1 \
  -rss_limit_mb=6144 -malloc_limit_mb=4096 -max_len=65536 -print_final_stats=1 "$work/corpus" 2>&1 \
  | tee "$work/fuzz.log" | grep -E "INITED|DONE|ERROR|SUMMARY|Test unit written|stat::|crash|oom|timeout" || true
ls "$work" | grep -E "^(crash|oom|timeout|leak)-" || echo "no findings"
