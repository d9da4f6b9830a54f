#!/usr/bin/python3
"""`wheelset bifurcation`: the drive's bifurcation diagram by continuation locally and with
--server, `hopf --method continuation`, bad input, and the plots.

usage: cli_bifurcation.py WHEELSET WHEELSET_SERVER PROTO_PYTHON_DIR

The regime at 2 x the adhesion-limit creepage (the `hopf` command's), continued in the coupling
damping degree from 0.05 to 0 with 30 points per branch: bifurcation_equilibria.csv and
bifurcation_cycles.csv with their columns; one Hopf point, supercritical (l1 < 0: the stable cycles
the sweep's free motions find below it), located where `wheelset hopf`'s sweep puts it; the cycle
branch born there ("hopf 1") starts at amplitude 0 and grows as the damping falls. `hopf --method
continuation` gives the same point on the same regime. With a second parameter (the creepage ratio)
the Hopf curve passes through the one-parameter Hopf point. With --server (a wheelset-server on a
free loopback port, fresh store): the JSON, the text and the CSVs are byte-identical, through a
StartAnalysis job; `job start bifurcation` and `job get` print the same text; a long diagram is
cancelled while `bifurcation --server` watches it (exit 3). Bad options exit 2 naming the option,
both ways. wheelset_plots.py draws the
diagram from the server (bifurcation --quick) and from the local files (--from-dir DIR bifurcation).
"""
import json
import os
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from rpc_checks import (PNG_SIGNATURE, cancel_while_watched, check, csv_table, finish, logged_calls, plot_pngs, run_command,  # noqa: E402
                        start_store_server, stop_server)

CLI, SERVER, PROTO = (os.path.abspath(p) for p in sys.argv[1:4])
PLOTS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "clients", "python", "wheelset_plots.py")
STARTUP_TIMEOUT_S = 10.0   # the server logs its port
COMMAND_TIMEOUT_S = 60.0   # one diagram of 30 points: under a second here
CANCEL_TIMEOUT_S = 20.0    # a cancelled job stops within a cancellation stride; the watcher then exits
PLOT_TIMEOUT_S = 120.0     # matplotlib's import and one figure
SHUTDOWN_TIMEOUT_S = 15.0  # SIGTERM to exit
TEST_BUDGET_S = 30.0       # the whole test (some 10 s here, most of it the plots)
# A diagram of minutes' work (2000 points per branch, 20000 RK4 steps per period), cancelled while it runs.
LONG = ["--points", "2000", "--steps-per-period", "20000"]
POINTS = 30
DIAGRAM = ["--parameter", "coupling_damping_degree", "--from", "0.05", "--to", "0", "--creepage-ratio", "2",
           "--points", str(POINTS)]
# `wheelset hopf`'s sweep locates the Hopf point by linear interpolation of the largest real part
# between two damping degrees (0.010 and 0.015 here); that real part is nearly linear in the degree
# (slope -67 1/s, curvature about 35 1/s over the range 0.012..0.037 the continuation shows), so
# the interpolation is off by about h^2/8 |f''/f'| = 2e-6 at h = 0.005. The continuation locates
# the point to round-off. Ten times the interpolation error:
HOPF_TOL = 2e-5
SWEEP_DEGREES = "0.01,0.015"
EQ_COLUMNS = ["parameter", "second", "stable", "unstable", "max_real_part_per_s", "max_real_part_frequency_hz",
              "event", "first_lyapunov", "traction_force_n", "coupling_torque_nm", "creepage_wheel1"]
CYCLE_COLUMNS = ["branch", "origin", "parameter", "second", "period_s", "frequency_hz", "traction_force_amplitude_n",
                 "coupling_torque_amplitude_nm", "creepage_wheel1_amplitude", "rebound_amplitude_m",
                 "wheel_twist_amplitude_rad", "max_multiplier_modulus", "unstable", "stable", "event"]


def wheelset(command, args, cwd, server=None):
    return run_command(CLI, command, args, cwd, server, COMMAND_TIMEOUT_S)


def diagram_with(name, value=None, drop=False):
    """DIAGRAM with option `name` replaced by `value` (appended when absent), or dropped."""
    args, out, k = list(DIAGRAM), [], 0
    while k < len(args):
        if args[k] == name:
            k += 2
            continue
        out.append(args[k])
        k += 1
    return out if drop else [*out, name, value]


def column(header, rows, name):
    return [r[header.index(name)] for r in rows]


started = time.monotonic()
tmp = tempfile.mkdtemp(prefix="cli_bifurcation_")
local_dir, remote_dir = os.path.join(tmp, "local"), os.path.join(tmp, "remote")
os.makedirs(local_dir)
os.makedirs(remote_dir)

# The sweep's Hopf point, and the continuation's through `hopf --method continuation` (the same
# regime: kappa 2, mu_s of the reference case, which its JSON case carries).
sweep = wheelset("hopf", ["--degrees", SWEEP_DEGREES, "--duration", "0.5", "--json", "--out-dir", "sweep"], local_dir)
check(sweep.returncode == 0, f"hopf sweep: exit 0 ({sweep.stderr.strip()[-300:]})")
sweep_point = json.loads(sweep.stdout or "{}").get("hopf_point", -1)
check(0.01 < sweep_point < 0.015, f"the sweep's Hopf point between its degrees ({sweep_point})")
cont = wheelset("hopf", ["--method", "continuation", "--degrees", "0,0.05", "--points", str(POINTS), "--json",
                         "--out-dir", "hopf"], local_dir)
check(cont.returncode == 0, f"hopf --method continuation: exit 0 ({cont.stderr.strip()[-300:]})")
cont_doc = json.loads(cont.stdout or "{}")
cont_point = (cont_doc.get("first_hopf") or {}).get("parameter", -1)
check(cont_doc.get("method") == "continuation" and abs(cont_point - sweep_point) <= HOPF_TOL,
      f"hopf --method continuation: the Hopf point {cont_point:.7f} at the sweep's {sweep_point:.7f} (+-{HOPF_TOL:g})")
mu = str(cont_doc.get("case", {}).get("static_friction", 0.2958))
RAIL = ["--mu-s", mu]

local = wheelset("bifurcation", [*DIAGRAM, *RAIL, "--json", "--out-dir", "out"], local_dir)
check(local.returncode == 0, f"bifurcation --json: exit 0 ({local.stderr.strip()[-300:]})")
doc = json.loads(local.stdout or "{}")
eq_csv, cy_csv = (os.path.join(local_dir, "out", n) for n in ("bifurcation_equilibria.csv", "bifurcation_cycles.csv"))
check(doc.get("equilibria_csv") == os.path.join("out", "bifurcation_equilibria.csv") and os.path.exists(eq_csv) and
      doc.get("cycles_csv") == os.path.join("out", "bifurcation_cycles.csv") and os.path.exists(cy_csv),
      f"the JSON names the CSVs it wrote ({doc.get('equilibria_csv')}, {doc.get('cycles_csv')})")
check(doc.get("request", {}).get("parameter") == "coupling_damping_degree" and doc.get("request", {}).get("points") == POINTS
      and doc.get("case", {}).get("creepage_ratio") == 2 and doc.get("speed_m_s", 0) > 0,
      f"the result carries its inputs: the case and the request ({doc.get('request')})")
hopfs = [s for s in doc.get("special_points", []) if s.get("kind") == "Hopf"]
check(len(hopfs) == 1 and abs(hopfs[0]["parameter"] - sweep_point) <= HOPF_TOL and hopfs[0]["first_lyapunov"] < 0
      and hopfs[0]["criticality"] == "supercritical" and 50 < hopfs[0]["frequency_hz"] < 60,
      f"one supercritical Hopf point of the first torsion mode at the sweep's {sweep_point:.5f} (+-{HOPF_TOL:g}): "
      f"{[(round(h['parameter'], 7), round(h['frequency_hz'], 2), h['first_lyapunov']) for h in hopfs]}")
check(abs(((doc.get("first_hopf") or {}).get("parameter", -1)) - cont_point) <= 1e-12,
      "bifurcation and hopf --method continuation: the same point on the same regime")
if os.path.exists(eq_csv):
    header, rows = csv_table(eq_csv)
    check(header == EQ_COLUMNS and 2 <= len(rows) <= POINTS + 4, f"bifurcation_equilibria.csv: its columns, {len(rows)} rows")
    events = column(header, rows, "event")
    at = events.index("Hopf") if "Hopf" in events else -1
    stable = [float(v) for v in column(header, rows, "stable")]
    check(at > 0 and all(stable[k] == 1 for k in range(at + 1)) and all(stable[k] == 0 for k in range(at + 1, len(rows))),
          f"the regime stable down to the Hopf row, unstable below ({events.count('Hopf')} Hopf rows)")
if os.path.exists(cy_csv):
    header, rows = csv_table(cy_csv)
    amplitude = [float(v) for v in column(header, rows, "traction_force_amplitude_n")]
    check(header == CYCLE_COLUMNS and len(rows) >= 2 and set(column(header, rows, "origin")) == {"hopf 1"},
          f"bifurcation_cycles.csv: its columns, one branch from hopf 1 ({len(rows)} rows)")
    check(len(amplitude) >= 2 and amplitude[0] < 1e-6 * max(amplitude) + 1e-9 and amplitude[-1] > 1.0 and
          all(float(v) == 1 for v in column(header, rows, "stable")),
          f"its cycles start at amplitude 0 at the Hopf point and grow, stable (supercritical): "
          f"{amplitude[0]:.3g} .. {amplitude[-1]:.3g} N" if amplitude else "no cycles")

# A second parameter: the Hopf curve in (coupling damping degree, creepage ratio) through the point.
two = wheelset("bifurcation", [*diagram_with("--points", "20"), *RAIL, "--second", "creepage_ratio", "--second-range", "2:2.4",
                               "--json", "--out-dir", "two"], local_dir)
check(two.returncode == 0, f"bifurcation --second: exit 0 ({two.stderr.strip()[-300:]})")
hopf_curve = os.path.join(local_dir, "two", "bifurcation_hopf_curve.csv")
if os.path.exists(hopf_curve) and os.path.exists(os.path.join(local_dir, "two", "bifurcation_fold_curve.csv")):
    header, rows = csv_table(hopf_curve)
    near = [abs(float(r[1]) - sweep_point) for r in rows if abs(float(r[2]) - 2.0) < 1e-6]
    check(header[:4] == ["curve", "p1", "p2", "frequency_hz"] and len(rows) >= 2 and near and min(near) <= HOPF_TOL,
          f"bifurcation_hopf_curve.csv: through the one-parameter Hopf point at creepage ratio 2 ({len(rows)} rows)")
else:
    check(False, "bifurcation --second writes bifurcation_hopf_curve.csv and bifurcation_fold_curve.csv")

proc, address, log = start_store_server(SERVER, tmp, STARTUP_TIMEOUT_S)
try:
    remote = wheelset("bifurcation", [*DIAGRAM, *RAIL, "--json", "--out-dir", "out"], remote_dir, address)
    check(remote.returncode == 0 and remote.stdout == local.stdout,
          f"bifurcation --json --server: byte-identical JSON ({remote.returncode}: {remote.stderr.strip()[-300:]})")
    check("job" in remote.stderr, f"--server: a job, its progress on stderr ({remote.stderr.strip()[-200:]})")
    for name in ("bifurcation_equilibria.csv", "bifurcation_cycles.csv"):
        with open(os.path.join(local_dir, "out", name), "rb") as a, open(os.path.join(remote_dir, "out", name), "rb") as b:
            check(a.read() == b.read(), f"bifurcation --server: byte-identical {name}")
    text_local = wheelset("bifurcation", [*DIAGRAM, *RAIL, "--out-dir", "text"], local_dir)
    text_remote = wheelset("bifurcation", [*DIAGRAM, *RAIL, "--out-dir", "text"], remote_dir, address)
    check(text_local.returncode == 0 and text_local.stdout == text_remote.stdout and "Hopf 1 at" in text_local.stdout,
          f"the text print names the Hopf point: the same both ways ({text_local.stderr.strip()[-200:]})")
    calls = logged_calls(log, "StartAnalysis")
    check(calls == 2, f"--server: as StartAnalysis jobs ({calls} calls)")

    bad_cases = [
        (diagram_with("--parameter", drop=True), "parameter"),
        (diagram_with("--parameter", "no_such_field"), "parameter"),
        (diagram_with("--parameter", "seed"), "parameter"),
        (diagram_with("--from", drop=True), "from"),
        (diagram_with("--to", "0.05"), "to"),
        (diagram_with("--from", "2"), "from"),
        (diagram_with("--to", "x"), "to"),
        (diagram_with("--points", "1"), "points"),
        (diagram_with("--points", "5000"), "points"),
        (diagram_with("--steps-per-period", "30000"), "steps-per-period"),
        (diagram_with("--steps-per-period", "401"), "steps-per-period"),
        (diagram_with("--segments", "0"), "segments"),
        (diagram_with("--second", "static_friction"), "second-range"),
        ([*diagram_with("--second", "static_friction"), "--second-range", "0.3"], "second-range"),
        ([*diagram_with("--second", "coupling_damping_degree"), "--second-range", "0:0.1"], "second"),
        (diagram_with("--perturbation", "0"), "perturbation"),
    ]
    for server in (None, address):
        where = "on the server" if server else "locally"
        for args, option in bad_cases:
            r = wheelset("bifurcation", args, local_dir, server)
            check(r.returncode == 2 and option in r.stderr,
                  f"{' '.join(args[-4:])} {where}: exit 2 naming {option} ({r.returncode}: {r.stderr.strip()[-240:]})")
    # `job start` prints the job's id; `job get` prints its result as the command does.
    j = wheelset("job", ["start", "bifurcation", *DIAGRAM, *RAIL], local_dir, address)
    job_id = j.stdout.strip()
    deadline, state, got = time.monotonic() + CANCEL_TIMEOUT_S, "", None
    while j.returncode == 0 and time.monotonic() < deadline and state not in ("succeeded", "failed", "cancelled"):
        got = wheelset("job", ["get", job_id, "--out-dir", "text"], remote_dir, address)
        words = got.stdout.split()  # "<id>  analysis bifurcation   <state>  created ..."
        state = words[3] if got.returncode == 0 and len(words) > 3 else state
        time.sleep(0.05)
    check(state == "succeeded" and got is not None and got.stdout.split("\n", 1)[-1] == text_local.stdout,
          f"job start bifurcation, job get: the command's text ({state}: {j.stderr.strip()[-200:]})")

    cancel_while_watched(CLI, "bifurcation", [*diagram_with("--points", LONG[1]), *LONG[2:], *RAIL, "--out-dir", "long"],
                         remote_dir, address, "long diagram", COMMAND_TIMEOUT_S, CANCEL_TIMEOUT_S)

    r = wheelset("hopf", ["--method", "newton"], local_dir)
    check(r.returncode == 2 and "--method" in r.stderr, f"hopf --method newton: exit 2 naming --method ({r.stderr.strip()})")

    ok, what = plot_pngs(PLOTS, address, PROTO, os.path.join(tmp, "plots"), "bifurcation", ["bifurcation"], PLOT_TIMEOUT_S)
    check(ok, f"wheelset_plots.py bifurcation: a PNG from the server ({what})")
finally:
    stop_server(proc, SHUTDOWN_TIMEOUT_S)

# The plots from the CLI's files (the JSON saved beside them for the titles).
with open(os.path.join(local_dir, "two", "bifurcation.json"), "w") as f:
    f.write(two.stdout)
p = subprocess.run([sys.executable, PLOTS, "--from-dir", os.path.join(local_dir, "two"), "--out-dir",
                    os.path.join(tmp, "file_plots"), "bifurcation"], capture_output=True, text=True,
                   env={**os.environ, "MPLBACKEND": "Agg"}, timeout=PLOT_TIMEOUT_S)
pngs = [os.path.join(tmp, "file_plots", n + ".png") for n in ("bifurcation", "bifurcation_two_parameter")]
check(p.returncode == 0 and all(os.path.exists(x) and open(x, "rb").read(8) == PNG_SIGNATURE for x in pngs),
      f"wheelset_plots.py --from-dir DIR bifurcation: the diagram and the two-parameter PNGs ({p.returncode}: "
      f"{p.stderr.strip()[-300:]})")
# Without --out-dir the PNGs go next to the files they are drawn from, not into the current directory.
p = subprocess.run([sys.executable, PLOTS, "--from-dir", os.path.join(local_dir, "two"), "bifurcation"],
                   capture_output=True, text=True, env={**os.environ, "MPLBACKEND": "Agg"}, timeout=PLOT_TIMEOUT_S,
                   cwd=tmp)
beside = os.path.join(local_dir, "two", "bifurcation.png")
check(p.returncode == 0 and os.path.exists(beside) and not os.path.exists(os.path.join(tmp, "bifurcation.png")),
      f"wheelset_plots.py --from-dir DIR without --out-dir: the PNGs in DIR ({p.returncode}: {p.stderr.strip()[-200:]})")

sys.exit(finish(tmp, started, TEST_BUDGET_S))
