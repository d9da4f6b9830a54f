"""Shared by the end-to-end tests (server_smoke.py, server_store.py, cli_*.py): named checks that
collect their failures, a check of a call's gRPC status code, and a server started on a free
loopback port; a CSV as the program writes it, the calls a server logged and the plot script's PNGs;
a watched job cancelled."""
import csv
import json
import os
import re
import signal
import shutil
import subprocess
import sys
import time

import grpc

failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what, flush=True)
    if not ok:
        failures.append(what)


def expect_code(code, what, fn):
    """Calls fn, which must fail with `code`; returns the status details."""
    try:
        fn()
    except grpc.RpcError as e:
        check(e.code() == code, f"{what}: {code.name} (got {e.code().name}: {e.details()})")
        return e.details() or ""
    check(False, f"{what}: {code.name} (the call succeeded)")
    return ""


def start_server(args, log, timeout_s):
    """Starts `args` (a wheelset-server command line with --listen 127.0.0.1:0), its stderr
    appended to `log`; returns (process, port) once it logs its port. Exits the test when it
    does not start within timeout_s."""
    offset = os.path.getsize(log) if os.path.exists(log) else 0  # earlier runs' lines
    proc = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=open(log, "ab"))
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline and proc.poll() is None:
        with open(log, "rb") as f:
            f.seek(offset)
            for line in f.read().decode(errors="replace").splitlines():
                if line.startswith("{") and json.loads(line).get("event") == "listening":
                    return proc, json.loads(line)["port"]
        time.sleep(0.05)
    sys.exit(f"the server did not start: {open(log).read()[-2000:]}")


def start_store_server(server, tmp, timeout_s):
    """A wheelset-server on a free loopback port with a store in `tmp`; returns (process, address,
    log path)."""
    log = os.path.join(tmp, "server.log")
    proc, port = start_server([server, "--listen", "127.0.0.1:0", "--store", os.path.join(tmp, "jobs.db")], log,
                              timeout_s)
    return proc, f"127.0.0.1:{port}", log


def run_command(cli, command, args, cwd, server, timeout_s):
    """`wheelset COMMAND ARGS` in `cwd` (with --server when `server` is given), its output captured."""
    extra = ["--server", server] if server else []
    return subprocess.run([cli, command, *args, *extra], capture_output=True, text=True, cwd=cwd, timeout=timeout_s)


def stop_server(proc, timeout_s):
    """SIGTERM, then SIGKILL if it has not exited within timeout_s."""
    proc.send_signal(signal.SIGTERM)
    try:
        proc.wait(timeout=timeout_s)
    except subprocess.TimeoutExpired:
        proc.kill()


def finish(work, started, budget_s):
    """The time check and the summary; removes `work` when every check passed (kept for a look
    otherwise). Returns the exit status."""
    elapsed = time.monotonic() - started
    check(elapsed < budget_s, f"within {budget_s:.0f} s ({elapsed:.1f} s)")
    print(f"{len(failures)} failures")
    if not failures:
        shutil.rmtree(work, ignore_errors=True)
    return 1 if failures else 0


PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def csv_table(path):
    """A CSV the program wrote: (header, rows of text), its '#' comment lines left out."""
    with open(path) as f:
        rows = [r for r in csv.reader(f) if r and not r[0].startswith("#")]
    return rows[0], rows[1:]


def plot_pngs(plots_script, address, proto_dir, out_dir, plot, names, timeout_s):
    """Runs `wheelset_plots.py --server ADDRESS --quick PLOT` into out_dir; (ok, what): ok when it
    exits 0 and writes each of names (without .png) as a PNG."""
    env = {**os.environ, "MPLBACKEND": "Agg", "WHEELSET_PROTO_PYTHON": proto_dir}
    p = subprocess.run([sys.executable, plots_script, "--server", address, "--quick", "--out-dir", out_dir, plot],
                       capture_output=True, text=True, env=env, timeout=timeout_s)
    ok = p.returncode == 0
    for name in names:
        path = os.path.join(out_dir, name + ".png")
        if not (ok and os.path.exists(path)):
            return False, f"{name}.png missing ({p.returncode}: {p.stderr.strip()[-300:]})"
        with open(path, "rb") as f:
            ok = f.read(8) == PNG_SIGNATURE
    return ok, f"{p.returncode}: {p.stderr.strip()[-300:]}"


def logged_calls(log, rpc):
    """How many calls of `rpc` the server's log records as OK."""
    with open(log) as f:
        return sum(1 for line in f if f'"rpc":"{rpc}"' in line and '"code":"OK"' in line)


def cancel_while_watched(cli, command, args, cwd, address, what, command_timeout_s, cancel_timeout_s):
    """`wheelset COMMAND ARGS --server ADDRESS` (a job the command watches) cancelled with `job
    cancel` once it runs: checks that it is a job, that it runs, that the cancel succeeds and that
    the watcher exits 3 naming the state (`what` names the work in the checks)."""
    watcher = subprocess.Popen([cli, command, *args, "--server", address], cwd=cwd, stdout=subprocess.PIPE,
                               stderr=subprocess.PIPE, text=True)
    line = watcher.stderr.readline()
    job = re.search(r"job (job-[0-9a-f]+)", line)
    check(job is not None, f"the {what} is a job ({line.strip()})")
    if job:
        deadline, state = time.monotonic() + cancel_timeout_s, ""
        while time.monotonic() < deadline and state != "running":
            g = subprocess.run([cli, "job", "get", job.group(1), "--server", address, "--json"], capture_output=True,
                               text=True, timeout=command_timeout_s)
            state = json.loads(g.stdout or "{}").get("state", "") if g.returncode == 0 else state
            time.sleep(0.05)
        check(state == "running", f"the job runs ({state})")
        c = subprocess.run([cli, "job", "cancel", job.group(1), "--server", address], capture_output=True, text=True,
                           timeout=command_timeout_s)
        check(c.returncode == 0, f"job cancel: exit 0 ({c.stderr.strip()})")
    try:
        _, err = watcher.communicate(timeout=cancel_timeout_s)
    except subprocess.TimeoutExpired:
        watcher.kill()
        _, err = watcher.communicate()
    check(watcher.returncode == 3 and "cancelled" in err,
          f"{command} --server cancelled: exit 3 naming the state ({watcher.returncode}: {err.strip()[-300:]})")
