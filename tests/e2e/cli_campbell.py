#!/usr/bin/python3
"""`wheelset campbell`: the Campbell diagram of the converter-fed drive locally and with --server,
its bad input, and its plot.

usage: cli_campbell.py WHEELSET WHEELSET_SERVER PROTO_PYTHON_DIR

Locally (wet rail, mu_s 0.30): --speeds V1:V2:N writes campbell.csv (N rows, the four mode
frequencies and damping ratios, the orders 6 f1 and 12 f1) and campbell_crossings.csv (one row per
crossing, the same as the JSON's crossings: each at k f1 of its speed, inside the range); the text
prints one line per crossing and the peak. With --server (a wheelset-server on a free loopback
port, fresh store): the JSON, the text and both CSVs are byte-identical, through the Campbell RPC.
Bad --speeds (1:2, below 1 m/s, one point) and --speed exit 2 naming the option, both ways.
wheelset_plots.py campbell draws a PNG from the server.
"""
import json
import os
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from rpc_checks import check, csv_table, finish, logged_calls, plot_pngs, run_command, start_store_server, stop_server  # noqa: E402

CLI, SERVER, PROTO = (os.path.abspath(p) for p in sys.argv[1:4])
PLOTS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "clients", "python", "wheelset_plots.py")
STARTUP_TIMEOUT_S = 10.0   # the server logs its port
COMMAND_TIMEOUT_S = 60.0   # one diagram: some 50 ms of work
PLOT_TIMEOUT_S = 120.0     # matplotlib's import and one figure
SHUTDOWN_TIMEOUT_S = 15.0  # SIGTERM to exit
TEST_BUDGET_S = 60.0       # the whole test (a few seconds here, most of it the plot)
RAIL = ["--condition", "wet", "--mu-s", "0.30"]
SPEEDS, POINTS = "1.1:33.34:120", 120   # 4 to 120 km/h: the 12 f1 and 6 f1 torsion crossings
MODES = ["rotor_shaft", "torsion_1", "torsion_2", "rebound"]
CROSSING_REL_TOL = 1e-6    # a crossing's frequency is k f1 there (bisection to round-off)


def campbell(args, cwd, server=None):
    return run_command(CLI, "campbell", [*RAIL, *args], cwd, server, COMMAND_TIMEOUT_S)



started = time.monotonic()
tmp = tempfile.mkdtemp(prefix="cli_campbell_")
local_dir, remote_dir = os.path.join(tmp, "local"), os.path.join(tmp, "remote")
os.makedirs(local_dir)
os.makedirs(remote_dir)

local = campbell(["--speeds", SPEEDS, "--json", "--out-dir", "out"], local_dir)
check(local.returncode == 0, f"campbell --json: exit 0 ({local.stderr.strip()[-300:]})")
doc = json.loads(local.stdout or "{}")
table, crossings_table = (os.path.join(local_dir, "out", n) for n in ("campbell.csv", "campbell_crossings.csv"))
check(doc.get("csv") == os.path.join("out", "campbell.csv") and os.path.exists(table) and
      doc.get("crossings_csv") == os.path.join("out", "campbell_crossings.csv") and os.path.exists(crossings_table),
      f"the JSON names the CSVs it wrote ({doc.get('csv')}, {doc.get('crossings_csv')})")
crossings = doc.get("crossings", [])
v1, v2 = doc.get("speeds", {}).get("min_m_s"), doc.get("speeds", {}).get("max_m_s")
check((v1, v2, doc.get("speeds", {}).get("count")) == (1.1, 33.34, POINTS), f"the speeds given ({doc.get('speeds')})")
check(len(crossings) >= 2 and all(c["order"] in (6, 12) for c in crossings) and
      all(v1 <= c["speed_m_s"] <= v2 for c in crossings) and
      all(abs(c["frequency_hz"] - c["order"] * c["supply_frequency_hz"]) <= CROSSING_REL_TOL * c["frequency_hz"]
          for c in crossings) and
      [c["speed_m_s"] for c in crossings] == sorted(c["speed_m_s"] for c in crossings),
      f"crossings at k f1, inside the range, by speed ({[(c['order'], c['mode'], round(c['speed_kmh'], 2)) for c in crossings]})")
check(any(c["mode"] == "torsion 1" and c["order"] == 6 for c in crossings), "6 f1 crosses the first torsion mode")
check(set(doc.get("peak", {})) >= {"traction_amplitude_n", "speed_kmh", "order"}, f"the peak ({doc.get('peak')})")
if os.path.exists(table):
    header, rows = csv_table(table)
    need = ["speed_m_s", "speed_kmh", "supply_frequency_hz", "adhesion_limited"] + [m + "_hz" for m in MODES] + \
           [m + "_damping_ratio" for m in MODES] + ["order6_hz", "order12_hz", "order6_traction_amplitude_n",
                                                   "order12_coupling_amplitude_nm"]
    check(all(n in header for n in need) and len(rows) == POINTS, f"campbell.csv: its columns, {POINTS} rows ({len(rows)})")
    limited = sum(float(r[header.index("adhesion_limited")]) for r in rows)
    check(limited == doc.get("adhesion_limited_points") and limited > 0,
          f"wet rail at mu_s 0.30: some speeds adhesion-limited ({limited}, summary {doc.get('adhesion_limited_points')})")
if os.path.exists(crossings_table):
    header, rows = csv_table(crossings_table)
    check(len(rows) == len(crossings) and all(r[header.index("mode")] == c["mode"] for r, c in zip(rows, crossings)),
          f"campbell_crossings.csv: the JSON's crossings ({len(rows)} rows)")

proc, address, log = start_store_server(SERVER, tmp, STARTUP_TIMEOUT_S)
try:
    remote = campbell(["--speeds", SPEEDS, "--json", "--out-dir", "out"], remote_dir, address)
    check(remote.returncode == 0 and remote.stdout == local.stdout,
          f"campbell --json --server: byte-identical JSON ({remote.returncode}: {remote.stderr.strip()[-300:]})")
    for name in ("campbell.csv", "campbell_crossings.csv"):
        with open(os.path.join(local_dir, "out", name), "rb") as a, open(os.path.join(remote_dir, "out", name), "rb") as b:
            check(a.read() == b.read(), f"campbell --server: byte-identical {name}")
    text_local, text_remote = campbell(["--out-dir", "text"], local_dir), campbell(["--out-dir", "text"], remote_dir, address)
    lines = text_local.stdout.splitlines()
    check(text_local.returncode == 0 and text_local.stdout == text_remote.stdout and
          sum(" f1 x " in ln for ln in lines) >= 1 and any(ln.startswith("peak ") for ln in lines),
          f"the text print, one line per crossing and the peak: the same both ways ({text_local.stderr.strip()[-200:]})")
    calls = logged_calls(log, "Campbell")
    check(calls == 2, f"--server: through the Campbell RPC ({calls} calls)")

    for server in (None, address):
        where = "on the server" if server else "locally"
        for bad in ("1:2", "0.5:30:10", "2:30:1", "2:30:x", "30:2:10"):
            r = campbell(["--speeds", bad], local_dir, server)
            check(r.returncode == 2 and "speeds" in r.stderr,
                  f"--speeds {bad} {where}: exit 2 naming the option ({r.returncode}: {r.stderr.strip()})")
        r = campbell(["--speed", "10"], local_dir, server)
        check(r.returncode == 2 and "--speed" in r.stderr and "--speeds" in r.stderr,
              f"--speed {where}: exit 2, the speeds are --speeds ({r.returncode}: {r.stderr.strip()})")

    ok, what = plot_pngs(PLOTS, address, PROTO, os.path.join(tmp, "plots"), "campbell", ["campbell"], PLOT_TIMEOUT_S)
    check(ok, f"wheelset_plots.py campbell: a PNG ({what})")
finally:
    stop_server(proc, SHUTDOWN_TIMEOUT_S)

sys.exit(finish(tmp, started, TEST_BUDGET_S))
