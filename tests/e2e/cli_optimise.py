#!/usr/bin/env python3
"""End-to-end: `wheelset optimise` and `wheelset study` print the documented JSON keys with
finite values, write their CSV, give the same rows for 1 and 2 threads, and every command
answers --help. Usage: cli_optimise.py PATH/TO/wheelset"""
import csv
import json
import math
import os
import subprocess
import sys
import tempfile

CLI = sys.argv[1]
failures = []
checks = 0
COMMANDS = ["params", "modes", "receptance", "track", "frf", "spectra", "forces", "creep", "stationary",
            "stability", "free-motion", "hopf", "forced", "optimise", "study"]


def check(ok, what):
    global checks
    checks += 1
    if not ok:
        failures.append(what)


def run(*args):
    r = subprocess.run([CLI, *args], capture_output=True, text=True, timeout=600)
    return r


for c in COMMANDS:
    r = run(c, "--help")
    check(r.returncode == 0 and c in r.stdout, f"{c} --help: exit {r.returncode}, output {r.stdout[:60]!r}")

with tempfile.TemporaryDirectory() as out:
    # A short reference optimisation: lines 0.5 Hz apart, a few iterations.
    r = run("optimise", "--df", "0.5", "--max-iterations", "4", "--json")
    check(r.returncode in (0, 3), f"optimise exit {r.returncode}: {r.stderr[-300:]}")
    if r.returncode in (0, 3):
        j = json.loads(r.stdout)
        for key in ("status", "variables", "objective", "reference", "evaluations", "iterations", "history"):
            check(key in j, f"optimise --json lacks {key}")
        for key in ("guidance_stiffness_n_m", "coupling_damping_degree", "crown_position_m"):
            check(key in j.get("variables", {}), f"optimise variables lack {key}")
        lin, tim = j["objective"]["linear"], j["objective"]["time"]
        check(math.isfinite(lin) and math.isfinite(tim), f"optimise objective not finite: {j['objective']}")
        check(lin <= j["reference"]["objective"]["linear"], "optimise: optimum above the reference design")
        # Time domain and linearised agree to the README's 0.3 % at this excitation (plus margin).
        check(abs(tim / lin - 1) < 5e-3, f"optimise: time {tim} vs linear {lin}")
        check(len(j["history"]) >= 1, "optimise: empty history")
        check("progress" not in r.stdout and "optimise:" in r.stderr, "optimise: no live progress on stderr")

    rows = {}
    for threads in ("1", "2"):
        r = run("study", "--df", "0.5", "--variable", "guidance_stiffness_n_m=10e6:30e6:3",
                "--variable", "coupling_damping_degree=0.05:0.2:2", "--outputs",
                "traction_force_rms_n,rebound_frequency_hz", "--threads", threads, "--out-dir", out, "--json")
        check(r.returncode == 0, f"study exit {r.returncode}: {r.stderr[-300:]}")
        if r.returncode == 0:
            j = json.loads(r.stdout)
            rows[threads] = j["rows"]
            check(len(j["rows"]) == 6 and j["failed"] == 0, f"study: {len(j['rows'])} rows, {j['failed']} failed")
            with open(j["csv"]) as f:
                table = [row for row in csv.reader(line for line in f if not line.startswith("#"))]
            check(len(table) == 7 and table[0][:2] == ["guidance_stiffness_n_m", "coupling_damping_degree"],
                  f"study CSV: {len(table)} lines, header {table[0] if table else None}")
    check(rows.get("1") == rows.get("2"), "study: rows differ between 1 and 2 threads")

for f in failures:
    print("FAIL:", f)
print(f"{checks - len(failures)} passed, {len(failures)} failed")
sys.exit(1 if failures else 0)
