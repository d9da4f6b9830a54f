#!/usr/bin/python3
"""`wheelset start-up`: the train's start-up on the converter locally and as a server job, its bad
input, its cancellation and its plot.

usage: cli_start_up.py WHEELSET WHEELSET_SERVER PROTO_PYTHON_DIR

Locally: a short start-up (5 to 14.4 km/h) writes start_up_history.csv (output-rate samples per
second of the run) and start_up_events.csv (ending in target-reached) and prints JSON whose
outputs say the target was reached; on the wet rail with 1.4 C_n and no anti-slip control the
wheels spin (the run stops with wheel-spin, a warning, "WHEEL SPIN" in the text). With --server (a
wheelset-server on a free loopback port, fresh store): a StartAnalysis job, watched to the end,
whose JSON, text and CSVs are byte-identical to the local run's. Bad --anti-slip, --from-speed,
--to-speed, --duration and --speed exit 2 naming the option, both ways. A long start-up on the
server is cancelled (`job cancel` while `start-up --server` watches it: exit 3, job cancelled).
wheelset_plots.py start-up draws its PNGs from the server.
"""
import json
import os
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from rpc_checks import (cancel_while_watched, check, csv_table, finish, logged_calls, plot_pngs, run_command,  # noqa: E402
                        start_store_server, stop_server)

CLI, SERVER, PROTO = (os.path.abspath(p) for p in sys.argv[1:4])
PLOTS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "clients", "python", "wheelset_plots.py")
STARTUP_TIMEOUT_S = 10.0   # the server logs its port
COMMAND_TIMEOUT_S = 60.0   # a short start-up: well under a second of work
CANCEL_TIMEOUT_S = 20.0    # a cancelled job stops within a cancellation stride; the watcher then exits
PLOT_TIMEOUT_S = 120.0     # matplotlib's import, two quick start-ups and their figures
SHUTDOWN_TIMEOUT_S = 15.0  # SIGTERM to exit
TEST_BUDGET_S = 60.0       # the whole test (about 10 s here, most of it the plot)
SHORT = ["--to-speed", "4", "--max-duration", "10", "--output-rate", "100"]
WET_OVERLOAD = ["--condition", "wet", "--mu-s", "0.30", "--set", "control.start_torque_ratio=1.4"]
# Ten times the trailing load and a low output rate: a run of minutes simulated (seconds of work),
# long enough to be cancelled while it runs.
LONG = ["--set", "train.trailing_mass=2e7", "--max-duration", "3600", "--output-rate", "4", "--rough-rails", "off"]


def start_up(args, cwd, server=None):
    return run_command(CLI, "start-up", [*args], cwd, server, COMMAND_TIMEOUT_S)



started = time.monotonic()
tmp = tempfile.mkdtemp(prefix="cli_start_up_")
local_dir, remote_dir = os.path.join(tmp, "local"), os.path.join(tmp, "remote")
os.makedirs(local_dir)
os.makedirs(remote_dir)

local = start_up([*SHORT, "--json", "--out-dir", "out"], local_dir)
check(local.returncode == 0, f"start-up --json: exit 0 ({local.stderr.strip()[-300:]})")
doc = json.loads(local.stdout or "{}")
out = doc.get("outputs", {})
history, events = (os.path.join(local_dir, "out", n) for n in ("start_up_history.csv", "start_up_events.csv"))
check(doc.get("history_csv") == os.path.join("out", "start_up_history.csv") and os.path.exists(history) and
      doc.get("events_csv") == os.path.join("out", "start_up_events.csv") and os.path.exists(events),
      f"the JSON names the CSVs it wrote ({doc.get('history_csv')}, {doc.get('events_csv')})")
check(out.get("target_reached") is True and not out.get("wheel_spin") and out.get("final_speed_m_s", 0) >= 4.0 and
      0 < out.get("time_to_target_s", 0) <= 10,
      f"the target 4 m/s reached within 10 s ({out.get('final_speed_m_s')} m/s at {out.get('time_to_target_s')} s)")
check(doc.get("options", {}).get("to_speed_m_s") == 4.0 and doc.get("event_counts", {}).get("target-reached") == 1,
      f"the options and the event counts ({doc.get('options')}, {doc.get('event_counts')})")
if os.path.exists(history):
    header, rows = csv_table(history)
    need = ["time_s", "speed_m_s", "speed_kmh", "supply_frequency_hz", "demand_wheelset_torque_nm", "torque_factor",
            "creepage_wheel1", "measured_creepage", "adhesion_limit_creepage", "traction_force_n",
            "coupling_torque_wheelset_nm"]
    samples = out.get("duration_s", 0) * 100
    check(all(n in header for n in need) and abs(len(rows) - samples) <= 2,
          f"start_up_history.csv: its columns, 100 samples per second of the run ({len(rows)} rows, {samples:.0f})")
if os.path.exists(events):
    header, rows = csv_table(events)
    check(header == ["time_s", "speed_kmh", "event", "duration_s", "frequency_hz", "amplitude_n"] and rows and
          rows[-1][2] == "target-reached", f"start_up_events.csv ends in target-reached ({rows[-1:] if rows else rows})")

spin = start_up([*SHORT, *WET_OVERLOAD, "--anti-slip", "off", "--out-dir", "spin"], local_dir)
check(spin.returncode == 0 and "WHEEL SPIN" in spin.stdout and "wheels spin" in spin.stderr and
      "--anti-slip off" in spin.stderr,
      f"wet rail, 1.4 C_n, no anti-slip: wheel spin in the text and a warning ({spin.returncode}: "
      f"{spin.stdout.strip()[-300:]} {spin.stderr.strip()[-300:]})")

proc, address, log = start_store_server(SERVER, tmp, STARTUP_TIMEOUT_S)
try:
    remote = start_up([*SHORT, "--json", "--out-dir", "out"], remote_dir, address)
    check(remote.returncode == 0 and remote.stdout == local.stdout and "start-up: job job-" in remote.stderr,
          f"start-up --json --server: a job, byte-identical JSON ({remote.returncode}: {remote.stderr.strip()[-300:]})")
    for name in ("start_up_history.csv", "start_up_events.csv"):
        with open(os.path.join(local_dir, "out", name), "rb") as a, open(os.path.join(remote_dir, "out", name), "rb") as b:
            check(a.read() == b.read(), f"start-up --server: byte-identical {name}")
    text_args = [*SHORT, *WET_OVERLOAD, "--out-dir", "text"]
    text_local, text_remote = start_up(text_args, local_dir), start_up(text_args, remote_dir, address)
    check(text_local.returncode == 0 and text_local.stdout == text_remote.stdout and "reached" in text_local.stdout and
          "events:" in text_local.stdout and "critical speeds passed" in text_local.stdout,
          f"the text print (outcome, outputs, events, critical speeds): the same both ways "
          f"({text_local.stderr.strip()[-200:]})")
    starts = logged_calls(log, "StartAnalysis")
    check(starts == 2, f"--server: StartAnalysis jobs ({starts})")

    for server in (None, address):
        where = "on the server" if server else "locally"
        for option, value in (("--anti-slip", "maybe"), ("--harmonics", "1"), ("--from-speed", "0.5"),
                              ("--to-speed", "1"), ("--max-duration", "0"), ("--output-rate", "5000")):
            given = dict(zip(SHORT[::2], SHORT[1::2]), **{option: value})  # each option once
            r = start_up([x for kv in given.items() for x in kv], local_dir, server)
            check(r.returncode == 2 and option.lstrip("-") in r.stderr,
                  f"{option} {value} {where}: exit 2 naming the option ({r.returncode}: {r.stderr.strip()})")
        for option in ("--duration", "--speed"):
            r = start_up([option, "5"], local_dir, server)
            check(r.returncode == 2 and option in r.stderr,
                  f"{option} {where}: exit 2, refused ({r.returncode}: {r.stderr.strip()})")

    # Cancelled while `start-up --server` watches it: the watcher exits 3 and the job is cancelled.
    cancel_while_watched(CLI, "start-up", [*LONG, "--out-dir", "long"], remote_dir, address, "long start-up",
                         COMMAND_TIMEOUT_S, CANCEL_TIMEOUT_S)

    ok, what = plot_pngs(PLOTS, address, PROTO, os.path.join(tmp, "plots"), "start-up",
                         ["start_up", "start_up_no_anti_slip"], PLOT_TIMEOUT_S)
    check(ok, f"wheelset_plots.py start-up: two PNGs ({what})")
finally:
    stop_server(proc, SHUTDOWN_TIMEOUT_S)

sys.exit(finish(tmp, started, TEST_BUDGET_S))
