"""Shared by the server's end-to-end tests (server_smoke.py, server_store.py): named checks that
collect their failures, a check of a call's gRPC status code, and a server started on a free
loopback port."""
import json
import os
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
