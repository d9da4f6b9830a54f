#!/usr/bin/python3
"""The `wheelset` program's --server route gives the same results as the local run.

usage: cli_remote.py WHEELSET WHEELSET_SERVER

Starts wheelset-server on a free loopback port with a fresh store, runs every analysis command
locally and with --server into separate output directories, and requires the same JSON on
stdout (output paths aside) and byte-identical CSV files; `forced --method time` goes through a
server job. Also: exit code 2 for bad input on the server (the message names the field), 4 for
an unreachable server.
"""
import json
import os
import re
import signal
import subprocess
import sys
import tempfile
import time

CLI, SERVER = sys.argv[1], sys.argv[2]
STARTUP_TIMEOUT_S = 10.0   # the server logs its port
COMMAND_TIMEOUT_S = 120.0  # one command, local or remote
SHUTDOWN_TIMEOUT_S = 15.0  # SIGTERM to exit

# Small grids and coarse load lines: the comparison is exact, so size does not matter.
COMMANDS = [
    ["modes", "--modes", "4", "--axle-boxes"],
    ["receptance", "--model", "bending", "--points", "200"],
    ["receptance", "--model", "torsion", "--method", "exact", "--points", "100", "--crown-position", "0.8"],
    ["track", "--points", "200", "--damping", "viscous"],
    ["frf", "--points", "100", "--pads", "elastic"],
    ["spectra", "--df", "0.5", "--seed", "7"],
    ["forces", "--df", "0.5", "--duration", "1", "--sample-rate", "2048", "--pads", "rigid"],
    ["creep", "--condition", "wet"],
    ["stationary"],
    ["stability", "--creepage-ratio", "1"],
    ["forced", "--method", "linear", "--df", "0.5", "--set", "drive.guidance_stiffness=3e7"],
    ["forced", "--method", "time", "--pads", "rigid", "--df", "0.5", "--duration", "6", "--transient", "2"],
]

failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what, flush=True)
    if not ok:
        failures.append(what)


def run(args, out_dir, server=None):
    extra = ["--server", server] if server else []
    return subprocess.run([CLI, *args, "--json", "--out-dir", out_dir, *extra], capture_output=True, text=True,
                          timeout=COMMAND_TIMEOUT_S)


def without_paths(doc, out_dir):
    """The JSON with the output directory replaced, so that two runs into two directories compare."""
    return json.loads(json.dumps(doc).replace(out_dir, "OUT"))


def start_server(store, log):
    proc = subprocess.Popen([SERVER, "--listen", "127.0.0.1:0", "--store", store], stdout=subprocess.DEVNULL,
                            stderr=open(log, "wb"))
    deadline = time.monotonic() + STARTUP_TIMEOUT_S
    while time.monotonic() < deadline:
        with open(log) as f:
            for line in f:
                m = re.search(r'"event":"listening".*"port":(\d+)', line)
                if m:
                    return proc, int(m.group(1))
        time.sleep(0.05)
    proc.kill()
    raise SystemExit("the server did not report its port")


with tempfile.TemporaryDirectory() as tmp:
    proc, port = start_server(os.path.join(tmp, "jobs.db"), os.path.join(tmp, "server.log"))
    address = f"127.0.0.1:{port}"
    try:
        for i, args in enumerate(COMMANDS):
            local_dir, remote_dir = os.path.join(tmp, f"local{i}"), os.path.join(tmp, f"remote{i}")
            local, remote = run(args, local_dir), run(args, remote_dir, address)
            name = " ".join(args)
            if local.returncode != 0 or remote.returncode != 0:
                check(False, f"{name}: exit {local.returncode} local, {remote.returncode} remote: "
                             f"{local.stderr.strip()} | {remote.stderr.strip()}")
                continue
            same_json = without_paths(json.loads(local.stdout), local_dir) == \
                without_paths(json.loads(remote.stdout), remote_dir)
            check(same_json, f"{name}: the same JSON locally and on the server")
            files = sorted(os.listdir(local_dir)) if os.path.isdir(local_dir) else []
            remote_files = sorted(os.listdir(remote_dir)) if os.path.isdir(remote_dir) else []
            check(files == remote_files and (files or args[0] in ("modes", "stability")), f"{name}: the same CSV files {files}")
            for f in files:
                with open(os.path.join(local_dir, f), "rb") as a, open(os.path.join(remote_dir, f), "rb") as b:
                    check(a.read() == b.read(), f"{name}: {f} byte-identical")
        # Bad input is refused by the server with exit code 2, naming the field and the rule.
        bad = run(["frf", "--points", "1"], os.path.join(tmp, "bad"), address)
        check(bad.returncode == 2 and "points" in bad.stderr and "<=" in bad.stderr,
              f"a bad option on the server: exit 2 naming it (exit {bad.returncode}: {bad.stderr.strip()})")
        bad_case = run(["stability", "--speed", "0.5"], os.path.join(tmp, "bad"), address)
        check(bad_case.returncode == 2 and "speed_m_s" in bad_case.stderr,
              f"a bad case field: exit 2 naming it (exit {bad_case.returncode}: {bad_case.stderr.strip()})")
    finally:
        proc.send_signal(signal.SIGTERM)
        proc.wait(timeout=SHUTDOWN_TIMEOUT_S)
    # Nothing listens on the port any more: the server is unavailable, exit code 4.
    gone = run(["modes"], os.path.join(tmp, "gone"), address)
    check(gone.returncode == 4 and "unavailable" in gone.stderr,
          f"no server: exit 4 (exit {gone.returncode}: {gone.stderr.strip()})")

print(f"{len(failures)} failure(s)")
sys.exit(1 if failures else 0)
