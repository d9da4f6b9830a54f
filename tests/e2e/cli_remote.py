#!/usr/bin/python3
"""The `wheelset` program's --server route gives the same results as the local run.

usage: cli_remote.py WHEELSET WHEELSET_SERVER

Starts wheelset-server on a free loopback port with a fresh store, runs every analysis command
locally and with --server into separate output directories, and requires the same JSON on
stdout (output paths aside) and byte-identical CSV files; `forced --method time` goes through a
server job, and so do identify (its measurement file travels as text) and calibrate. Also: exit
code 2 for bad input on the server (the message names the field), 4 for an unreachable server.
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
    ["params", "--set", "drive.guidance_stiffness=3e7"],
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
    ["free-motion", "--creepage-ratio", "2", "--duration", "2"],
    ["hopf", "--degrees", "0,0.02", "--duration", "2"],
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


def without_seconds(doc):
    """The JSON without the fits' run times ("seconds"), which differ between two runs."""
    if isinstance(doc, dict):
        return {k: without_seconds(v) for k, v in doc.items() if k != "seconds"}
    if isinstance(doc, list):
        return [without_seconds(v) for v in doc]
    return doc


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
            check(files == remote_files and (files or args[0] in ("params", "modes", "stability")), f"{name}: the same CSV files {files}")
            for f in files:
                with open(os.path.join(local_dir, f), "rb") as a, open(os.path.join(remote_dir, f), "rb") as b:
                    check(a.read() == b.read(), f"{name}: {f} byte-identical")
        # The design optimisation as a server job: the same optimum, objective and counts.
        quick = ["optimise", "--df", "0.5", "--max-iterations", "3", "--no-time-check"]
        local, remote = run(quick, os.path.join(tmp, "opt_l")), run(quick, os.path.join(tmp, "opt_r"), address)
        # 3 iterations end on max-iterations: exit 3 both ways, with the result printed.
        if local.returncode == remote.returncode and local.stdout and remote.stdout:
            lj, rj = json.loads(local.stdout), json.loads(remote.stdout)
            for key in ("status", "variables", "objective", "reference", "iterations", "evaluations", "scenarios"):
                check(lj[key] == rj[key], f"optimise: the same {key} locally and on the server")
            check(len(rj["history"]) == len(lj["history"]), "optimise: the job's events give the same history length")
        else:
            check(False, f"optimise: exit {local.returncode} / {remote.returncode}: {remote.stderr.strip()}")
        # A design study as a server job: the same rows and a byte-identical CSV.
        study = ["study", "--variable", "guidance_stiffness_n_m=1e7:3e7:3", "--variable", "coupling_damping_degree=0.05:0.2:2",
                 "--outputs", "traction_force_rms_n,stability_margin_per_s", "--df", "0.5"]
        local, remote = run(study, os.path.join(tmp, "study_l")), run(study, os.path.join(tmp, "study_r"), address)
        if local.returncode == 0 and remote.returncode == 0:
            lj, rj = (without_paths(json.loads(p.stdout), d) for p, d in
                      ((local, os.path.join(tmp, "study_l")), (remote, os.path.join(tmp, "study_r"))))
            for key in ("case", "design", "cases", "failed", "csv", "rows"):
                check(lj[key] == rj[key], f"study: the same {key} locally and on the server")
            with open(os.path.join(tmp, "study_l", "study.csv"), "rb") as a, \
                    open(os.path.join(tmp, "study_r", "study.csv"), "rb") as b:
                check(a.read() == b.read(), "study: study.csv byte-identical")
        else:
            check(False, f"study: exit {local.returncode} / {remote.returncode}: {remote.stderr.strip()}")
        # identify and calibrate as server jobs: the measurement files travel as text; the same
        # JSON (run times aside) and byte-identical fitted parameter files and residual tables.
        measurement = os.path.join(tmp, "track_frequencies.csv")
        with open(measurement, "w") as f:
            f.write("# closed-form track frequencies\nquantity,value_hz,sigma_hz\n"
                    "sleeper_antiresonance_elastic,120,2\nrail_cut_on_lower_elastic,160,3\n")
        fits = {
            "identify": lambda d: ["identify", "--measurement", f"frequencies={measurement}", "--free",
                                   "track.ballast_stiffness=1e7:1e9", "--free", "track.pad_stiffness_elastic",
                                   "--out", os.path.join(d, "fitted.csv"), "--residuals", os.path.join(d, "residuals.csv")],
            "calibrate": lambda d: ["calibrate", "--out-dir", d],
        }
        for name, args in fits.items():
            runs = []
            for side, extra in (("local", []), ("remote", ["--server", address])):
                d = os.path.join(tmp, f"{name}_{side}")
                os.makedirs(d)
                runs.append((d, subprocess.run([CLI, *args(d), "--json", *extra], capture_output=True, text=True,
                                               timeout=COMMAND_TIMEOUT_S)))
            (ld, local), (rd, remote) = runs
            if local.returncode != 0 or remote.returncode != 0:
                check(False, f"{name}: exit {local.returncode} / {remote.returncode}: {remote.stderr.strip()[-300:]}")
                continue
            check(without_seconds(without_paths(json.loads(local.stdout), ld)) ==
                  without_seconds(without_paths(json.loads(remote.stdout), rd)),
                  f"{name}: the same JSON locally and on the server")
            files = sorted(os.listdir(ld))
            check(files == sorted(os.listdir(rd)) and len(files) == 2, f"{name}: the same files {files}")
            for f in files:
                with open(os.path.join(ld, f), "rb") as a, open(os.path.join(rd, f), "rb") as b:
                    check(a.read() == b.read(), f"{name}: {f} byte-identical")
            check("job" in remote.stderr, f"{name}: ran as a server job ({remote.stderr.strip()[-200:]})")
        fit_job = subprocess.run([CLI, "job", "start", *fits["identify"](tmp)[:-4], "--server", address],
                                 capture_output=True, text=True, timeout=COMMAND_TIMEOUT_S)
        fit_dir = os.path.join(tmp, "fit_watched")
        fit_watch = subprocess.run([CLI, "job", "watch", fit_job.stdout.strip(), "--server", address, "--json",
                                    "--out-dir", fit_dir], capture_output=True, text=True, timeout=COMMAND_TIMEOUT_S)
        check(fit_watch.returncode == 0 and json.loads(fit_watch.stdout or "{}").get("status") == "converged" and
              sorted(os.listdir(fit_dir)) == ["fitted_parameters.csv", "residuals.csv"],
              f"job start identify, job watch: the fit's summary and files ({fit_watch.stderr.strip()[-200:]})")
        bad_file = os.path.join(tmp, "bad_frequencies.csv")
        with open(bad_file, "w") as f:
            f.write("quantity,value_hz,sigma_hz\nsleeper_antiresonance_elastic,abc,2\n")
        bad_fit = subprocess.run([CLI, "identify", "--measurement", f"frequencies={bad_file}", "--free",
                                  "track.ballast_stiffness", "--server", address], capture_output=True, text=True,
                                 timeout=COMMAND_TIMEOUT_S)
        check(bad_fit.returncode == 2 and f"{bad_file}:2 value_hz" in bad_fit.stderr,
              f"a bad measurement file on the server: exit 2 naming file:line (exit {bad_fit.returncode}: "
              f"{bad_fit.stderr.strip()})")
        # job start / watch / get / list / cancel.
        job = lambda *a: subprocess.run([CLI, "job", *a, "--server", address], capture_output=True, text=True,
                                        timeout=COMMAND_TIMEOUT_S)
        started = subprocess.run([CLI, "job", "start", "forced", "--pads", "rigid", "--method", "time", "--df", "0.5",
                                  "--duration", "6", "--transient", "2", "--server", address, "--json"],
                                 capture_output=True, text=True, timeout=COMMAND_TIMEOUT_S)
        job_id = json.loads(started.stdout)["job_id"] if started.returncode == 0 else ""
        check(job_id.startswith("job-"), f"job start: a job id ({started.stderr.strip()})")
        watched = job("watch", job_id, "--json", "--out-dir", os.path.join(tmp, "watched"))
        watched_doc = json.loads(watched.stdout or "{}")
        check(watched.returncode == 0 and "time" in watched_doc.get("presets", {}).get("rigid", {}),
              f"job watch: the forced JSON, as `forced --pads rigid --json` prints it ({watched.stderr.strip()[-200:]})")
        check(sorted(os.listdir(os.path.join(tmp, "watched"))) == ["drive_history_rigid.csv", "drive_spectra_time_rigid.csv"],
              "job watch: the job's tables written")
        got = job("get", job_id, "--json", "--out-dir", os.path.join(tmp, "got"))
        check(got.returncode == 0 and without_paths(json.loads(got.stdout), os.path.join(tmp, "got")) ==
              without_paths(watched_doc, os.path.join(tmp, "watched")), "job get: the same JSON as job watch")
        listed = job("list", "--json")
        check(listed.returncode == 0 and job_id in [j["job_id"] for j in json.loads(listed.stdout)["jobs"]],
              "job list --json: prints `jobs` with the job")
        again = job("cancel", job_id)
        check(again.returncode == 2 and "cancel" in again.stderr, "job cancel of a finished job: exit 2 (FAILED_PRECONDITION)")
        both = subprocess.run([CLI, "job", "start", "spectra", "--server", address], capture_output=True, text=True,
                              timeout=COMMAND_TIMEOUT_S)
        check(both.returncode == 2 and "--pads" in both.stderr,
              f"job start with both pad presets: refused naming --pads (exit {both.returncode}: {both.stderr.strip()})")
        long_opt = subprocess.run([CLI, "job", "start", "optimise", "--server", address], capture_output=True,
                                  text=True, timeout=COMMAND_TIMEOUT_S)
        long_id = long_opt.stdout.strip()
        cancelled = job("cancel", long_id)
        check(cancelled.returncode == 0, f"job cancel of a queued or running job: exit 0 ({cancelled.stderr.strip()})")
        after = job("watch", long_id)
        check(after.returncode == 3, f"job watch of a cancelled job: exit 3 (exit {after.returncode})")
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
