#!/usr/bin/python3
"""`wheelset pareto`: the same front locally and as a server job, job get of it, and bad input.

usage: cli_pareto.py WHEELSET WHEELSET_SERVER

Starts wheelset-server on a free loopback port with a fresh store and computes a 4-point front
of the traction RMS against the stability margin locally and with --server: the JSON (but its
wall time) and pareto.csv must be identical; the front must be monotone with each point within
its bound; `job get ID --json --out-dir` must print and write the same; then a front over the
server's work budget and bad input (one point, the objective as --versus, an unknown scenario) exit 2
both ways, before any solve.
"""
import json
import os
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from rpc_checks import check, finish, start_server, stop_server  # noqa: E402

CLI, SERVER = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
STARTUP_TIMEOUT_S = 10.0   # the server logs its port
COMMAND_TIMEOUT_S = 120.0  # a 4-point front: about 4 s of solves here, slower at nice 10 under load
SHUTDOWN_TIMEOUT_S = 15.0  # SIGTERM to exit
BOUND_TOL = 1e-5           # 1/s: Ipopt's constraint tolerance relative to a bound of a few 1/s
TEST_BUDGET_S = 240.0      # both routes, job get and the bad input on 2 busy cores
POINTS = ["--points", "4"]


def pareto(args, cwd, server=None):
    extra = ["--server", server] if server else []
    return subprocess.run([CLI, "pareto", *args, *extra], capture_output=True, text=True, cwd=cwd,
                          timeout=COMMAND_TIMEOUT_S)


def without_time(doc):
    return {k: v for k, v in doc.items() if k not in ("wall_time_s", "csv")}


started = time.monotonic()
tmp = tempfile.mkdtemp(prefix="cli_pareto_")
local_dir, remote_dir, job_dir = (os.path.join(tmp, d) for d in ("local", "remote", "job"))
for d in (local_dir, remote_dir, job_dir):
    os.makedirs(d)
log = os.path.join(tmp, "server.log")
proc, port = start_server([SERVER, "--listen", "127.0.0.1:0", "--store", os.path.join(tmp, "jobs.db")], log,
                          STARTUP_TIMEOUT_S)
address = f"127.0.0.1:{port}"
try:
    local = pareto([*POINTS, "--json", "--out-dir", "."], local_dir)
    remote = pareto([*POINTS, "--json", "--out-dir", "."], remote_dir, address)
    check(local.returncode == 0 and remote.returncode == 0,
          f"pareto locally and with --server: exit {local.returncode} / {remote.returncode} {remote.stderr.strip()[-300:]}")
    if local.returncode == 0 and remote.returncode == 0:
        lj, rj = json.loads(local.stdout), json.loads(remote.stdout)
        check(without_time(lj) == without_time(rj), "the same JSON locally and from the server job")
        with open(os.path.join(local_dir, "pareto.csv")) as a, open(os.path.join(remote_dir, "pareto.csv")) as b:
            check(a.read() == b.read(), "the same pareto.csv")
        pts = lj["points"]
        check(len(pts) == 4 and lj["monotone"], f"4 points, monotone ({len(pts)}, {lj['monotone']})")
        check(all(p["versus"] <= p["bound"] + BOUND_TOL for p in pts[1:]), "each point within its margin bound")
        check(all(b["objective"] >= a["objective"] * (1 - 1e-5) for a, b in zip(pts, pts[1:])),
              "a tighter margin never lowers the traction RMS")
        jobs = subprocess.run([CLI, "job", "list", "--server", address, "--json"], capture_output=True, text=True,
                              timeout=COMMAND_TIMEOUT_S)
        ids = [j["job_id"] for j in json.loads(jobs.stdout).get("jobs", [])] if jobs.returncode == 0 else []
        check(len(ids) == 1, f"one job on the server ({jobs.stdout.strip()[:200]})")
        if ids:
            got = subprocess.run([CLI, "job", "get", ids[0], "--server", address, "--json", "--out-dir", job_dir],
                                 capture_output=True, text=True, timeout=COMMAND_TIMEOUT_S)
            check(got.returncode == 0 and without_time(json.loads(got.stdout)) == without_time(lj),
                  f"job get --json prints what pareto printed ({got.stderr.strip()[:200]})")
            check(os.path.exists(os.path.join(job_dir, "pareto.csv")), "job get --out-dir writes pareto.csv")
    # Bounded before any work: a front whose solves are over the server's job budget is refused
    # (a local run is bounded by the machine's memory only, as every local command).
    huge = pareto(["--points", "200", "--max-iterations", "100000000"], local_dir, address)
    check(huge.returncode == 2 and "budget" in huge.stderr.lower(),
          f"a front over the server's budget: exit 2 ({huge.stderr.strip()[:200]})")
    for where, server in (("locally", None), ("with --server", address)):
        one = pareto(["--points", "1"], local_dir, server)
        check(one.returncode == 2 and "points" in one.stderr, f"one point {where}: exit 2 naming points")
        same = pareto(["--versus", "traction_force_rms_n"], local_dir, server)
        check(same.returncode == 2 and "versus" in same.stderr, f"the objective as --versus {where}: exit 2")
        nowhere = pareto(["--versus", "stability_margin_per_s@nowhere"], local_dir, server)
        check(nowhere.returncode == 2 and "versus_scenario" in nowhere.stderr,
              f"an unknown scenario {where}: exit 2 naming versus_scenario ({nowhere.stderr.strip()[:200]})")
finally:
    stop_server(proc, SHUTDOWN_TIMEOUT_S)

sys.exit(finish(tmp, started, TEST_BUDGET_S))
