#!/usr/bin/env python3
"""End-to-end: a design study on 2 MPI ranks (1 thread each) gives the same rows and the same
CSV as the single-process `wheelset study` (issue 10). Usage:
mpi_study.py PATH/TO/wheelset PATH/TO/wheelset-mpi-study"""
import json
import os
import subprocess
import sys
import tempfile

CLI, MPI_STUDY = sys.argv[1], sys.argv[2]
RANKS = "2"
TIMEOUT_S = 300  # the study below takes a few seconds; generous for a loaded machine
STUDY = ["--df", "0.5", "--variable", "guidance_stiffness_n_m=10e6:40e6:3", "--variable",
         "crown_position_m=0.6:1.2:2", "--outputs", "traction_force_rms_n,stability_margin_per_s,rebound_frequency_hz",
         "--json"]
# Open MPI refuses root without these; the machine may have fewer free cores than ranks.
ENV = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1", OMPI_MCA_rmaps_base_oversubscribe="1")
failures = []
checks = 0


def check(ok, what):
    global checks
    checks += 1
    if not ok:
        failures.append(what)


def table(path):
    with open(path) as f:
        return [line for line in f if not line.startswith("# design study")]  # the header line names no run detail


with tempfile.TemporaryDirectory() as single, tempfile.TemporaryDirectory() as multi:
    r1 = subprocess.run([CLI, "study", *STUDY, "--threads", "2", "--out-dir", single], capture_output=True, text=True,
                        timeout=TIMEOUT_S)
    check(r1.returncode == 0, f"wheelset study: exit {r1.returncode}: {r1.stderr[-300:]}")
    r2 = subprocess.run(["mpirun", "-np", RANKS, MPI_STUDY, *STUDY, "--threads", "1", "--out-dir", multi],
                        capture_output=True, text=True, timeout=TIMEOUT_S, env=ENV)
    check(r2.returncode == 0, f"mpirun -np 2: exit {r2.returncode}: {r2.stderr[-500:]}")
    if r1.returncode == 0 and r2.returncode == 0:
        a, b = json.loads(r1.stdout), json.loads(r2.stdout)
        check(len(a["rows"]) == 6 and a["failed"] == 0, f"single: {len(a['rows'])} rows, {a['failed']} failed")
        check(a["rows"] == b["rows"], "rows differ between 1 process x 2 threads and 2 ranks x 1 thread")
        check(b["ranks"] == 2, f"ranks reported {b.get('ranks')}")
        check(table(a["csv"]) == table(b["csv"]), "study CSV differs between the single-process and the MPI run")
    r3 = subprocess.run(["mpirun", "-np", RANKS, MPI_STUDY, "--variable", "nope=1:2"], capture_output=True, text=True,
                        timeout=TIMEOUT_S, env=ENV)
    check(r3.returncode != 0 and "nope" in r3.stderr, f"bad variable on MPI: exit {r3.returncode}: {r3.stderr[-200:]}")

for f in failures:
    print("FAIL:", f)
print(f"{checks - len(failures)} passed, {len(failures)} failed")
sys.exit(1 if failures else 0)
