# SPDX-FileCopyrightText: Copyright (c) vtkPARC developers
# SPDX-License-Identifier: BSD-3-Clause
"""What the benchmark drivers share: the common options, the build's `vtkparc` package (for
child processes and for in-process imports), and the mpirun and Xvfb prefixes.

    import bench_common
    p = bench_common.parser(__doc__)          # --build, --out
    p.add_argument("--size", ...)             # the script's own options
    bench_common.add_repeats(p, 3)            # --repeats, where a script has it
    args = p.parse_args()
    env = bench_common.environment(args.build, threads=1)
    cmd = bench_common.XVFB + bench_common.mpirun(4) + [sys.executable, ...]

The package directory is found from the build tree (the CMake cache's
VTKPARC_PYTHON_DESTINATION, else lib*/python3*/site-packages/vtkparc), never assumed to be one
Python version's."""
import argparse
import glob
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
SCRIPTS = os.path.join(ROOT, "Scripts")
DATA = os.path.join(ROOT, "Data")
XVFB = ["xvfb-run", "-a", "-s", "-noreset -screen 0 1280x1024x24"]
"""Run a command under a fresh Xvfb display (the mappers render through GLX)."""


def parser(doc):
    """An ArgumentParser showing `doc`, with the options every benchmark has: --build (the
    build tree, default ./build) and --out (where CSV files and plots go, default
    Benchmarks/results)."""
    p = argparse.ArgumentParser(description=doc, formatter_class=argparse.RawDescriptionHelpFormatter)
    add_common_options(p)
    return p


def add_common_options(p):
    """Add --build and --out to the ArgumentParser `p`."""
    p.add_argument("--build", default=os.path.join(ROOT, "build"))
    p.add_argument("--out", default=os.path.join(HERE, "results"))
    return p


def add_repeats(p, default):
    """Add --repeats (how many times each measurement is repeated) to `p`."""
    p.add_argument("--repeats", type=int, default=default)
    return p


def _cached(build, key):
    """The value of `key` in the build's CMakeCache.txt, or None."""
    try:
        with open(os.path.join(build, "CMakeCache.txt")) as fh:
            for line in fh:
                name, sep, value = line.rstrip("\n").partition("=")
                if sep and name.split(":")[0] == key:
                    return value
    except OSError:
        pass
    return None


def python_dir(build):
    """The directory holding the build's `vtkparc` package (what goes on PYTHONPATH)."""
    dest = _cached(build, "VTKPARC_PYTHON_DESTINATION")
    if dest:
        path = os.path.join(build, dest)
        if os.path.isdir(os.path.join(path, "vtkparc")):
            return path
    found = sorted(os.path.dirname(p) for p in glob.glob(os.path.join(build, "lib*", "python3*", "site-packages",
                                                                     "vtkparc")))
    # Several (a build reconfigured for another Python): the one for this interpreter.
    mine = f"python{sys.version_info.major}.{sys.version_info.minor}"
    for path in found:
        if os.path.basename(os.path.dirname(path)) == mine:
            return path
    if found:
        return found[-1]
    sys.exit(f"no vtkparc Python package in the build tree {build} (build it first, or pass --build)")


def environment(build, threads=None):
    """os.environ with PYTHONPATH set to the build's package directory and, where `threads`
    is given, VTK_SMP_MAX_THREADS=threads (threads per rank)."""
    env = dict(os.environ, PYTHONPATH=python_dir(build))
    if threads is not None:
        env["VTK_SMP_MAX_THREADS"] = str(threads)
    return env


def setup_sys_path(build):
    """Make the build's `vtkparc` and Scripts/ (parc_datasets) importable in this process."""
    for path in (python_dir(build), SCRIPTS):
        if path not in sys.path:
            sys.path.insert(0, path)


def mpirun(ranks=None):
    """The mpirun prefix: oversubscribed (more ranks than cores is fine), allowed as root when
    run as root, and `-np ranks` where given."""
    cmd = ["mpirun", "--oversubscribe"] + (["--allow-run-as-root"] if os.geteuid() == 0 else [])
    return cmd + (["-np", str(ranks)] if ranks is not None else [])
