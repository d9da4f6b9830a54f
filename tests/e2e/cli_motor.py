#!/usr/bin/python3
"""`wheelset motor`: the converter-fed motor's torque-speed family locally and with --server,
its bad input, and its plot.

usage: cli_motor.py WHEELSET WHEELSET_SERVER PROTO_PYTHON_DIR

Locally: the default family (Fig. 47's 25, 45, 48, 50 Hz and the nominal supply) writes
motor_torque_speed.csv and prints JSON whose curves share one breakdown torque and slip
frequency (R1 = 0, U/f constant); each curve runs from standstill past synchronism into
generating. With --server (a wheelset-server on a free loopback port, fresh store): the JSON, the
text and the CSV are byte-identical, through the MotorCharacteristic RPC. Bad --supply-frequency
exits 2 naming the option, both ways; a family over the server's report limit exits 2 naming
points. wheelset_plots.py motor draws a PNG from the server.
"""
import csv
import json
import os
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from rpc_checks import check, finish, logged_calls, run_command, start_store_server, stop_server  # noqa: E402

CLI, SERVER, PROTO = (os.path.abspath(p) for p in sys.argv[1:4])
PLOTS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "clients", "python", "wheelset_plots.py")
STARTUP_TIMEOUT_S = 10.0   # the server logs its port
COMMAND_TIMEOUT_S = 60.0   # one family: milliseconds of work
PLOT_TIMEOUT_S = 120.0     # matplotlib's import and one figure
SHUTDOWN_TIMEOUT_S = 15.0  # SIGTERM to exit
TEST_BUDGET_S = 90.0       # the whole test (about 5 s here, most of it the plot)
# R1 = 0, U/f constant: the breakdown is the same closed form at every f1, equal to round-off.
BREAKDOWN_REL_TOL = 1e-12
DEFAULT_FREQUENCIES_HZ = [25.0, 45.0, 48.0, 50.0]  # thesis §6.2 Fig. 47, then the nominal supply
DEFAULT_POINTS = 201
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def motor(args, cwd, server=None):
    return run_command(CLI, "motor", [*args], cwd, server, COMMAND_TIMEOUT_S)


def read_csv(path):
    with open(path) as f:
        rows = [r for r in csv.reader(f) if r and not r[0].startswith("#")]
    return rows[0], [[float(x) for x in r] for r in rows[1:]]


started = time.monotonic()
tmp = tempfile.mkdtemp(prefix="cli_motor_")
local_dir, remote_dir = os.path.join(tmp, "local"), os.path.join(tmp, "remote")
os.makedirs(local_dir)
os.makedirs(remote_dir)

local = motor(["--json", "--out-dir", "out"], local_dir)
check(local.returncode == 0, f"motor --json: exit 0 ({local.stderr.strip()[-300:]})")
doc = json.loads(local.stdout or "{}")
csv_path = os.path.join(local_dir, "out", "motor_torque_speed.csv")
check(doc.get("csv") == os.path.join("out", "motor_torque_speed.csv") and os.path.exists(csv_path),
      f"the JSON names the CSV it wrote ({doc.get('csv')})")
curves = doc.get("curves", [])
freqs = [c["supply_frequency_hz"] for c in curves]
nominal = doc.get("supply_law", {}).get("nominal_supply_frequency_hz")
check(freqs == DEFAULT_FREQUENCIES_HZ + [nominal], f"default: Fig. 47's frequencies and the nominal ({freqs})")
check("Fig. 47" in doc.get("figure", ""), "the summary names the thesis figure")
if curves:
    ck = curves[0]["breakdown"]["torque_wheelset_nm"]
    fk = curves[0]["breakdown"]["slip_frequency_hz"]
    check(all(abs(c["breakdown"]["torque_wheelset_nm"] - ck) <= BREAKDOWN_REL_TOL * ck and
              abs(c["breakdown"]["slip_frequency_hz"] - fk) <= BREAKDOWN_REL_TOL * fk for c in curves),
          f"U/f constant, R1 = 0: one breakdown torque ({ck:.6g} N m) and slip frequency ({fk:.6g} Hz) at every f1")
if os.path.exists(csv_path):
    header, rows = read_csv(csv_path)
    check(header == ["supply_frequency_hz", "supply_voltage_v", "rotor_speed_rad_s", "rotor_speed_rpm", "train_speed_kmh",
                     "slip", "torque_motor_nm", "torque_wheelset_nm"], f"the CSV's columns ({header})")
    check(len(rows) == len(curves) * DEFAULT_POINTS, f"{DEFAULT_POINTS} speeds per curve ({len(rows)} rows)")
    for c in curves:
        mine = [r for r in rows if r[0] == c["supply_frequency_hz"]]
        check(bool(mine) and mine[0][2] == 0.0 and mine[-1][5] < 0 and mine[-1][7] < 0 and
              mine[-1][3] > c["synchronous_speed_rpm"],
              f"{c['supply_frequency_hz']:g} Hz: from standstill past synchronism into generating")

proc, address, log = start_store_server(SERVER, tmp, STARTUP_TIMEOUT_S)
try:
    remote = motor(["--json", "--out-dir", "out"], remote_dir, address)
    check(remote.returncode == 0 and remote.stdout == local.stdout,
          f"motor --json --server: byte-identical JSON ({remote.returncode}: {remote.stderr.strip()[-300:]})")
    with open(csv_path, "rb") as a, open(os.path.join(remote_dir, "out", "motor_torque_speed.csv"), "rb") as b:
        check(a.read() == b.read(), "motor --server: byte-identical CSV")
    args = ["--supply-frequency", "10,25,50,80", "--points", "51", "--motor", "circuit", "--stator-resistance-ratio",
            "0.2", "--out-dir", "text"]
    text_local, text_remote = motor(args, local_dir), motor(args, remote_dir, address)
    check(text_local.returncode == 0 and text_local.stdout == text_remote.stdout and
          text_local.stdout.count(" f1 ") == 4 and "breakdown" in text_local.stdout,
          f"the text print, one line per frequency: the same both ways ({text_local.stderr.strip()[-200:]})")
    calls = logged_calls(log, "MotorCharacteristic")
    check(calls == 2, f"--server: through MotorCharacteristic ({calls} calls)")

    for server in (None, address):
        where = "on the server" if server else "locally"
        for bad in ("25,abc", "0", "500", "25,,50", "25,"):
            r = motor(["--supply-frequency", bad], local_dir, server)
            check(r.returncode == 2 and "supply-frequency" in r.stderr,
                  f"--supply-frequency {bad} {where}: exit 2 naming the option ({r.returncode}: {r.stderr.strip()})")
    many = ",".join(str(10 + k) for k in range(20))
    over = motor(["--supply-frequency", many, "--points", "10000"], local_dir, address)
    check(over.returncode == 2 and "points" in over.stderr and "size limit" in over.stderr,
          f"20 x 10000 rows on the server: exit 2 naming points ({over.returncode}: {over.stderr.strip()[-300:]})")

    plots_dir = os.path.join(tmp, "plots")
    env = {**os.environ, "MPLBACKEND": "Agg", "WHEELSET_PROTO_PYTHON": PROTO}
    plot = subprocess.run([sys.executable, PLOTS, "--server", address, "--quick", "--out-dir", plots_dir, "motor"],
                          capture_output=True, text=True, env=env, timeout=PLOT_TIMEOUT_S)
    png = os.path.join(plots_dir, "motor_torque_speed.png")
    ok = plot.returncode == 0 and os.path.exists(png)
    if ok:
        with open(png, "rb") as f:
            ok = f.read(8) == PNG_SIGNATURE
    check(ok, f"wheelset_plots.py motor: a PNG ({plot.returncode}: {plot.stderr.strip()[-300:]})")
finally:
    stop_server(proc, SHUTDOWN_TIMEOUT_S)

sys.exit(finish(tmp, started, TEST_BUDGET_S))
