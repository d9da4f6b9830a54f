#!/usr/bin/python3
"""The users'-CI one-liner (scripts/ci_smoke.sh) passes a design within its limit and fails one
above it, through a server it starts and stops itself; and against a running server over TLS
(--server, --tls-ca) with a submitter's token (--token-file), while a viewer's token is refused.

usage: ci_smoke.py BUILD_DIR
"""
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from rpc_checks import start_server, stop_server  # noqa: E402
from tls_certs import CA  # noqa: E402

BUILD = sys.argv[1]
SCRIPT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts", "ci_smoke.sh")
TIMEOUT_S = 120.0  # server start, one linearised forced response, server stop
# The reference design's traction-force RMS at the adhesion limit, elastic pads, is 926 N
# (README); limits on either side of it.
LIMIT_ABOVE_N, LIMIT_BELOW_N = 1000, 900
SERVER = os.path.join(BUILD, "server", "wheelset-server")
STARTUP_TIMEOUT_S = 15.0
SHUTDOWN_TIMEOUT_S = 15.0


def smoke(limit, out, *remote):
    return subprocess.run([SCRIPT, "--max-traction-rms", str(limit), "--out-dir", out, *remote], capture_output=True,
                          text=True, timeout=TIMEOUT_S, env={**os.environ, "WHEELSET_BUILD_DIR": BUILD})


def add_user(store, name, role, token_file):
    subprocess.run([SERVER, "users", "add", name, "--role", role, "--store", store, "--token-out", token_file],
                   check=True, capture_output=True, timeout=STARTUP_TIMEOUT_S)


failures = []
with tempfile.TemporaryDirectory() as tmp:
    ok = smoke(LIMIT_ABOVE_N, os.path.join(tmp, "a"))
    if ok.returncode != 0 or "pass" not in ok.stdout:
        failures.append(f"within the limit: exit {ok.returncode}: {ok.stdout} {ok.stderr}")
    bad = smoke(LIMIT_BELOW_N, os.path.join(tmp, "b"))
    if bad.returncode != 1 or "FAIL" not in bad.stdout:
        failures.append(f"above the limit: exit {bad.returncode} (expected 1): {bad.stdout} {bad.stderr}")
    if not os.path.exists(os.path.join(tmp, "a", "smoke.json")):
        failures.append("the result smoke.json was not kept")

    # A running server over TLS with users, as installed.
    ca = CA(tmp, "ca")
    cert, key = ca.issue("server", "localhost")
    store = os.path.join(tmp, "shared.db")
    submitter, viewer = os.path.join(tmp, "submitter.token"), os.path.join(tmp, "viewer.token")
    add_user(store, "ci", "submitter", submitter)
    add_user(store, "reader", "viewer", viewer)
    proc, port = start_server([SERVER, "--store", store, "--listen", "127.0.0.1:0", "--tls-cert", cert, "--tls-key", key],
                              os.path.join(tmp, "shared.log"), STARTUP_TIMEOUT_S)
    remote = ["--server", f"localhost:{port}", "--tls-ca", ca.cert]
    tls = smoke(LIMIT_ABOVE_N, os.path.join(tmp, "c"), *remote, "--token-file", submitter)
    if tls.returncode != 0 or "pass" not in tls.stdout:
        failures.append(f"over TLS with a submitter's token: exit {tls.returncode}: {tls.stdout} {tls.stderr}")
    denied = smoke(LIMIT_ABOVE_N, os.path.join(tmp, "d"), *remote, "--token-file", viewer)
    if denied.returncode != 2 or "reader" not in denied.stderr:
        failures.append(f"a viewer's token: exit {denied.returncode} (expected 2, naming the user): {denied.stderr}")
    plain = smoke(LIMIT_ABOVE_N, os.path.join(tmp, "e"), "--server", f"localhost:{port}", "--token-file", submitter)
    if plain.returncode != 4 or "TLS" not in plain.stderr:
        failures.append(f"plaintext to the TLS server: exit {plain.returncode} (expected 4, naming TLS): {plain.stderr}")
    stop_server(proc, SHUTDOWN_TIMEOUT_S)
for f in failures:
    print("FAIL", f)
print(f"{len(failures)} failure(s)")
sys.exit(1 if failures else 0)
