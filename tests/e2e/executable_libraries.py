#!/usr/bin/python3
"""No distributed executable links both Ipopt and SuiteSparse (issue 19, README Licence).

usage: executable_libraries.py BUILD_DIR NAME=PATH...   (every installed program, by name)

Debian's Ipopt is CPL/EPL, incompatible with the GPL; Debian's Ceres (static) links the GPL-2+
parts of SuiteSparse (CHOLMOD). Checks, with ldd (what runs with the binary, transitively) and nm
(Ceres and Ipopt symbols compiled in):
- no program links both a SuiteSparse library and libipopt, and no ELF executable of the build
  tree outside tests/ (the test and benchmark programs are never distributed) does;
- each program is on its side: wheelset, wheelset-server and wheelset-job-worker have Ceres and
  no Ipopt; wheelset-optimise and wheelset-optimise-worker Ipopt and neither SuiteSparse nor Ceres
  code; wheelset-mpi-study neither.
"""
import os
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from rpc_checks import check, finish  # noqa: E402

COMMAND_TIMEOUT_S = 60.0
TEST_BUDGET_S = 30.0  # about 2 s here: ldd and nm of a few dozen binaries
# Every SuiteSparse library Debian ships (libsuitesparse*, CHOLMOD and its orderings, the rest).
SUITESPARSE = ("libsuitesparseconfig", "libcholmod", "libspqr", "libcxsparse", "libamd", "libcamd", "libcolamd",
               "libccolamd", "libklu", "libumfpack", "libldl", "libbtf", "librbio", "libmongoose", "libgraphblas")
IPOPT = ("libipopt",)
# name -> (must link or contain, must not): "ceres"/"ipopt" stand for the symbols, the rest for ldd.
SIDES = {
    "wheelset": ({"ceres", "libcholmod"}, {"ipopt", "libipopt"}),
    "wheelset-server": ({"ceres", "libcholmod"}, {"ipopt", "libipopt"}),
    "wheelset-job-worker": ({"ceres", "libcholmod"}, {"ipopt", "libipopt"}),
    "wheelset-optimise": ({"ipopt", "libipopt"}, {"ceres", "libcholmod", "libsuitesparseconfig"}),
    "wheelset-optimise-worker": ({"ipopt", "libipopt"}, {"ceres", "libcholmod", "libsuitesparseconfig"}),
    "wheelset-mpi-study": (set(), {"ceres", "ipopt", "libcholmod", "libipopt"}),
}


def run(*args):
    return subprocess.run([*args], capture_output=True, text=True, timeout=COMMAND_TIMEOUT_S)


def shared_libraries(binary):
    """The sonames ldd lists, without their versions ("libcholmod" for libcholmod.so.3)."""
    r = run("ldd", binary)
    return {line.split()[0].split(".so")[0] for line in r.stdout.splitlines() if "=>" in line}


def compiled_in(binary):
    """Which of Ceres and Ipopt has code in the binary itself (Debian's Ceres is a static library)."""
    symbols = run("nm", "-C", "--defined-only", binary).stdout
    return {name for name, marker in (("ceres", " ceres::"), ("ipopt", " Ipopt::")) if marker in symbols}


def both(libraries):
    return any(lib.startswith(SUITESPARSE) for lib in libraries) and any(lib.startswith(IPOPT) for lib in libraries)


def elf_executables(build_dir):
    """ELF executables of the build tree outside tests/ and CMake's own scratch directories."""
    for root, dirs, files in os.walk(build_dir):
        rel = os.path.relpath(root, build_dir)
        dirs[:] = [d for d in dirs if d != "CMakeFiles" and not (rel == "." and d in ("tests", "Testing", "_CPack_Packages"))]
        for f in files:
            path = os.path.join(root, f)
            if os.access(path, os.X_OK) and not os.path.islink(path):
                with open(path, "rb") as fh:
                    if fh.read(4) == b"\x7fELF" and not f.endswith(".so"):
                        yield path


def main():
    started = time.monotonic()
    build_dir = sys.argv[1]
    programs = dict(arg.split("=", 1) for arg in sys.argv[2:])
    check(set(programs) == set(SIDES), f"every installed program given ({sorted(programs)})")
    for name, path in sorted(programs.items()):
        libraries = shared_libraries(path)
        check(bool(libraries), f"ldd {name}: lists its libraries")
        check(not both(libraries), f"{name}: not both SuiteSparse and Ipopt "
                                   f"({sorted(l for l in libraries if l.startswith(SUITESPARSE + IPOPT))})")
        has = libraries | compiled_in(path)
        needed, forbidden = SIDES.get(name, (set(), set()))
        check(needed <= has and not (forbidden & has),
              f"{name}: has {sorted(needed)}, not {sorted(forbidden)} (has {sorted(has & (needed | forbidden))})")
    others = sorted({os.path.realpath(p) for p in elf_executables(build_dir)} - {os.path.realpath(p) for p in programs.values()})
    check(len(others) < 100, f"the build tree's other executables: {len(others)}")
    for path in others:
        libraries = shared_libraries(path)
        check(not both(libraries), f"{os.path.relpath(path, build_dir)}: not both SuiteSparse and Ipopt")
    return finish(tempfile.mkdtemp(prefix="wheelset_libraries_"), started, TEST_BUDGET_S)  # nothing to keep


if __name__ == "__main__":
    sys.exit(main())
