#!/usr/bin/env python3
"""End-to-end: a design study on 2 MPI ranks (1 thread each) gives the same rows and the same
CSV as the single-process `wheelset study` (issue 10); so does a study job of a server started
with --mpi-study "mpirun -np 2 wheelset-mpi-study", and cancelling such a job stops its ranks.
Usage: mpi_study.py PATH/TO/wheelset PATH/TO/wheelset-mpi-study PATH/TO/wheelset-server"""
import json
import os
import re
import signal
import subprocess
import sys
import tempfile
import time

CLI, MPI_STUDY, SERVER = sys.argv[1], sys.argv[2], sys.argv[3]
STARTUP_TIMEOUT_S = 10.0  # the server logs its port
CANCEL_TIMEOUT_S = 15.0   # a cancelled MPI job: SIGTERM to the launcher's group, SIGKILL after 3 s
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

    # The server hands its study jobs to the MPI launch command.
    log = os.path.join(multi, "server.log")
    server = subprocess.Popen([SERVER, "--listen", "127.0.0.1:0", "--store", os.path.join(multi, "jobs.db"),
                               "--threads", "1", "--mpi-study", f"mpirun -np {RANKS} {MPI_STUDY}"],
                              stdout=subprocess.DEVNULL, stderr=open(log, "wb"), env=ENV)
    try:
        port, deadline = None, time.monotonic() + STARTUP_TIMEOUT_S
        while port is None and time.monotonic() < deadline:
            m = re.search(r'"event":"listening".*"port":(\d+)', open(log).read())
            port = m.group(1) if m else time.sleep(0.05)
        check(port is not None, "the server did not report its port")
        address = f"127.0.0.1:{port}"
        remote_dir = os.path.join(multi, "remote")
        r4 = subprocess.run([CLI, "study", *STUDY, "--out-dir", remote_dir, "--server", address], capture_output=True,
                            text=True, timeout=TIMEOUT_S)
        check(r4.returncode == 0, f"study --server on MPI: exit {r4.returncode}: {r4.stderr[-500:]}")
        if r1.returncode == 0 and r4.returncode == 0:
            check(json.loads(r4.stdout)["rows"] == json.loads(r1.stdout)["rows"],
                  "rows differ between the single-process study and the server's MPI job")
            check('"event":"mpi_study"' in open(log).read(), "the server logged no MPI study (it ran in process?)")
        # A long study job cancelled while its ranks run: CANCELLED, and no rank left behind.
        started = subprocess.run([CLI, "job", "start", "study", "--variable", "guidance_stiffness_n_m=5e6:60e6:400",
                                  "--outputs", "traction_force_rms_time_n", "--server", address],
                                 capture_output=True, text=True, timeout=TIMEOUT_S)
        job = started.stdout.strip()
        check(job.startswith("job-"), f"job start study: {started.stderr[-300:]}")
        time.sleep(2.0)  # mpirun has started its ranks
        ranks_before = subprocess.run(["pgrep", "-f", "wheelset-mpi-study --case"], capture_output=True, text=True).stdout.split()
        subprocess.run([CLI, "job", "cancel", job, "--server", address], capture_output=True, timeout=TIMEOUT_S)
        deadline, ranks = time.monotonic() + CANCEL_TIMEOUT_S, ranks_before
        while ranks and time.monotonic() < deadline:
            time.sleep(0.2)
            ranks = subprocess.run(["pgrep", "-f", "wheelset-mpi-study --case"], capture_output=True, text=True).stdout.split()
        check(len(ranks_before) >= 2, f"the ranks were running ({len(ranks_before)} processes)")
        check(not ranks, f"ranks left after the cancel: {ranks}")
        watched = subprocess.run([CLI, "job", "watch", job, "--server", address], capture_output=True, text=True,
                                 timeout=TIMEOUT_S)
        check(watched.returncode == 3, f"job watch of the cancelled MPI study: exit {watched.returncode}")
    finally:
        server.send_signal(signal.SIGTERM)
        server.wait(timeout=STARTUP_TIMEOUT_S)

for f in failures:
    print("FAIL:", f)
print(f"{checks - len(failures)} passed, {len(failures)} failed")
sys.exit(1 if failures else 0)
