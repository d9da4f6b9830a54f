#!/usr/bin/python3
"""`wheelset compare`: the same comparison locally and with --server, and its bad input.

usage: cli_compare.py WHEELSET WHEELSET_SERVER

Starts wheelset-server on a free loopback port with a fresh store and compares three cases
(the nominal-torque reference, the same with an overdamped rebound mode, and a soft guidance
with a parameter override) locally and with --server: the JSON on stdout, the text table and
the CSV file must be byte-identical, the remote run must have gone through BatchEvaluate, and
the figures must say what the cases are (the overdamped rebound frequency n/a with its reason,
the other outputs of that case present; the static guidance deflection 4x at a quarter of the
stiffness). Then: a case with no output at all exits 3 with the table printed, the same both
ways; bad input exits 2 naming --case and the rule; work over the server's call budget exits 2;
an unreachable server exits 4.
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
COMMAND_TIMEOUT_S = 60.0   # one compare: well under a second of evaluations here
SHUTDOWN_TIMEOUT_S = 15.0  # SIGTERM to exit
# k_y of the soft case against the reference set's 20 MN/m: the deflection 2F / (2 k_y) is 4x.
SOFT_STIFFNESS_N_M = 5e6
DEFLECTION_RATIO = 20e6 / SOFT_STIFFNESS_N_M
# The deflection is a quotient of the same traction force (the regime does not depend on k_y):
# equal up to rounding.
RATIO_TOLERANCE = 1e-12

# The whole test, both routes and the bad input (about 3 s on this machine).
TEST_BUDGET_S = 30.0


def compare(args, cwd, server=None):
    extra = ["--server", server] if server else []
    return subprocess.run([CLI, "compare", *args, *extra], capture_output=True, text=True, cwd=cwd,
                          timeout=COMMAND_TIMEOUT_S)


def write_case(path, fields):
    with open(path, "w") as f:
        json.dump(fields, f)
    return path


def output(doc, name):
    return next(o for o in doc["outputs"] if o["name"] == name)


started = time.monotonic()
tmp = tempfile.mkdtemp(prefix="cli_compare_")
ref = write_case(os.path.join(tmp, "ref.json"), {"operating_point": "nominal-torque"})
overdamped = write_case(os.path.join(tmp, "overdamped.json"),
                        {"operating_point": "nominal-torque", "guidance_damping_degree": 0.9})
soft = write_case(os.path.join(tmp, "soft.json"),
                  {"operating_point": "nominal-torque", "guidance_stiffness_n_m": SOFT_STIFFNESS_N_M,
                   "overrides": {"drive.coupling_damping_degree": 0.2}})
fast = write_case(os.path.join(tmp, "fast.json"), {"operating_point": "speed", "speed_m_s": 100.0})
huge = write_case(os.path.join(tmp, "huge.json"), {"duration_s": 1e6})
cases = ["--case", ref, "--case", overdamped, "--case", soft]
local_dir, remote_dir = os.path.join(tmp, "local"), os.path.join(tmp, "remote")
os.makedirs(local_dir)
os.makedirs(remote_dir)
log = os.path.join(tmp, "server.log")
proc, port = start_server([SERVER, "--listen", "127.0.0.1:0", "--store", os.path.join(tmp, "jobs.db")], log,
                          STARTUP_TIMEOUT_S)
address = f"127.0.0.1:{port}"
try:
    # Every output (the default), JSON and CSV; run in two directories with the same --out, so
    # that even the CSV path in the JSON is the same.
    local = compare([*cases, "--json", "--out", "compare.csv"], local_dir)
    remote = compare([*cases, "--json", "--out", "compare.csv"], remote_dir, address)
    check(local.returncode == 0 and remote.returncode == 0,
          f"compare: exit 0 locally and on the server ({local.returncode}, {remote.returncode}: "
          f"{local.stderr.strip()[-300:]} | {remote.stderr.strip()[-300:]})")
    check(local.stdout == remote.stdout and local.stdout, "compare --json: byte-identical JSON locally and on the server")
    with open(os.path.join(local_dir, "compare.csv"), "rb") as a, open(os.path.join(remote_dir, "compare.csv"), "rb") as b:
        check(a.read() == b.read(), "compare --out: byte-identical CSV locally and on the server")
    with open(log) as f:
        batches = sum(1 for line in f if '"rpc":"BatchEvaluate"' in line and '"code":"OK"' in line)
    # One batch of the three cases, then the overdamped case's outputs again in groups.
    check(batches >= 2, f"compare --server: through BatchEvaluate ({batches} calls)")

    doc = json.loads(local.stdout or "{}")
    check(doc.get("reference") == "ref" and [c["label"] for c in doc.get("cases", [])] == ["ref", "overdamped", "soft"],
          "labels: the file stems, the first case the reference")
    check(len(doc.get("outputs", [])) == 32, f"every named output by default ({len(doc.get('outputs', []))})")
    rebound = output(doc, "rebound_frequency_hz")["cases"]
    check(rebound[0]["value"] is not None and rebound[1]["value"] is None and "overdamped" in rebound[1]["error"] and
          rebound[1]["difference"] is None and rebound[2]["value"] is not None,
          f"the overdamped rebound frequency is n/a with its reason ({rebound[1].get('error', '')[:120]})")
    margin = output(doc, "stability_margin_per_s")["cases"][1]
    check(margin["value"] is not None and margin["value"] < 0, "the overdamped case's other outputs have values")
    deflection = output(doc, "static_guidance_deflection_m")["cases"]
    ratio = deflection[2]["value"] / deflection[0]["value"]
    check(abs(ratio - DEFLECTION_RATIO) <= RATIO_TOLERANCE * DEFLECTION_RATIO and
          abs(deflection[2]["difference_percent"] - 100 * (DEFLECTION_RATIO - 1)) <= 1e-9,
          f"static deflection at a quarter of k_y: {ratio:.15g}x, {deflection[2]['difference_percent']:.12g} %")
    fields = {d["field"]: d["values"] for d in doc.get("field_differences", [])}
    check(fields == {"guidance_damping_degree": [None, 0.9, None],
                     "guidance_stiffness_n_m": [None, None, SOFT_STIFFNESS_N_M],
                     "overrides.drive.coupling_damping_degree": [None, None, 0.2]},
          f"the fields that differ: {fields}")
    check(doc.get("csv") == "compare.csv" and [c.get("file") for c in doc["cases"]] == [ref, overdamped, soft],
          "the JSON names the CSV and each case's file")

    # The text table, --label and --no-time: the same both ways.
    text_args = [*cases, "--no-time", "--label", "A", "--label", "B", "--label", "C"]
    local, remote = compare(text_args, local_dir), compare(text_args, remote_dir, address)
    check(local.returncode == 0 and local.stdout == remote.stdout, "compare (text): byte-identical locally and on the server")
    check("_time_" not in local.stdout and "rebound_frequency_hz [Hz]" in local.stdout and "n/a (1)" in local.stdout and
          "(1) B: " in local.stdout, "the text table: units, --no-time, --label, the numbered n/a reason")

    # A case with no output at all: the table, and exit 3, both ways.
    local = compare(["--case", ref, "--case", fast, "--outputs", "speed_m_s,stability_margin_per_s", "--json"], local_dir)
    remote = compare(["--case", ref, "--case", fast, "--outputs", "speed_m_s,stability_margin_per_s", "--json"],
                     remote_dir, address)
    check(local.returncode == 3 and remote.returncode == 3 and local.stdout == remote.stdout and
          json.loads(local.stdout or "{}").get("not_evaluated") == ["fast"] and "could not be evaluated" in local.stderr,
          f"a case without any output: exit 3 with the table ({local.returncode}, {remote.returncode}: {local.stderr.strip()[:200]})")

    # Bad input: exit 2, naming --case and the rule; locally and before any call with --server.
    for server in (None, address):
        where = "on the server" if server else "locally"
        one = compare(["--case", ref], local_dir, server)
        check(one.returncode == 2 and "--case" in one.stderr and "at least 2" in one.stderr,
              f"one case only {where}: exit 2 naming --case and the rule ({one.stderr.strip()})")
        missing = compare(["--case", ref, "--case", os.path.join(tmp, "missing.json")], local_dir, server)
        check(missing.returncode == 2 and "--case" in missing.stderr and "missing.json" in missing.stderr,
              f"a missing case file {where}: exit 2 naming --case and the file ({missing.stderr.strip()})")
        write_case(os.path.join(tmp, "bad.json"), {"guidance_damping_degree": 1.5})
        bad = compare(["--case", ref, "--case", os.path.join(tmp, "bad.json")], local_dir, server)
        check(bad.returncode == 2 and "bad.json" in bad.stderr and "case.guidance_damping_degree" in bad.stderr,
              f"a bad field in a case file {where}: exit 2 naming the file and the field ({bad.stderr.strip()})")
        same = compare(["--case", ref, "--case", ref], local_dir, server)
        check(same.returncode == 2 and "--label" in same.stderr,
              f"two cases with one label {where}: exit 2 naming --label ({same.stderr.strip()})")
        unknown = compare([*cases, "--outputs", "traction_rms"], local_dir, server)
        check(unknown.returncode == 2 and "--outputs" in unknown.stderr, f"an unknown output {where}: exit 2")
    over = compare(["--case", ref, "--case", huge, "--outputs", "traction_force_rms_time_n"], local_dir, address)
    check(over.returncode == 2 and "budget" in over.stderr.lower() and f"case[{huge}].duration_s" in over.stderr,
          f"over the server's call budget: exit 2 naming the file's field ({over.stderr.strip()[:300]})")
    gone = compare([*cases, "--outputs", "speed_m_s"], local_dir, "127.0.0.1:1")
    check(gone.returncode == 4, f"an unreachable server: exit 4 ({gone.returncode})")
finally:
    stop_server(proc, SHUTDOWN_TIMEOUT_S)

sys.exit(finish(tmp, started, TEST_BUDGET_S))
