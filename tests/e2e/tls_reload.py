#!/usr/bin/python3
"""wheelset-server re-reads its certificate files while it runs (FileWatcherCertificateProvider):
the certificate and key replaced by ones from a second CA, a client trusting only that CA
connects within the refresh interval without a restart, and one trusting only the first CA no
longer does.

usage: tls_reload.py WHEELSET_SERVER PROTO_PYTHON_DIR
"""
import os
import shutil
import sys
import tempfile
import time

SERVER, STUBS = sys.argv[1:3]
HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "clients", "python"))
os.environ["WHEELSET_PROTO_PYTHON"] = STUBS

from rpc_checks import check, finish, start_server, stop_server  # noqa: E402
from tls_certs import CA  # noqa: E402
from wheelset_client import Client, ServerError  # noqa: E402

STARTUP_TIMEOUT_S = 15.0
CALL_TIMEOUT_S = 5.0
SHUTDOWN_TIMEOUT_S = 15.0
# The server re-reads its files every 5 s (kCertificateRefreshSeconds, tls_credentials.hpp): the
# new certificate is served within that, and a loaded machine gets three times as long.
RELOAD_WAIT_S = 15.0
POLL_S = 0.25
BUDGET_S = 25.0


def call(address, ca):
    """'' when GetModelInfo succeeds over a fresh connection trusting `ca`, else the error's code."""
    try:
        with Client(address, tls_ca=ca, timeout=CALL_TIMEOUT_S) as c:
            c.model_info()
        return ""
    except ServerError as e:
        return e.code


def replace(source, target):
    """Replaces `target` at once (a rename), so the server never reads half a file."""
    shutil.copyfile(source, target + ".new")
    os.replace(target + ".new", target)


started = time.monotonic()
work = tempfile.mkdtemp(prefix="wheelset_tls_reload_")
first, second = CA(work, "first-ca"), CA(work, "second-ca")
first_cert, first_key = first.issue("server", "localhost")
second_cert, second_key = second.issue("server", "localhost")
cert, key = os.path.join(work, "server.pem"), os.path.join(work, "server.key")
shutil.copyfile(first_cert, cert)
shutil.copyfile(first_key, key)

log = os.path.join(work, "server.log")
proc, port = start_server([SERVER, "--store", os.path.join(work, "jobs.db"), "--listen", "127.0.0.1:0",
                           "--tls-cert", cert, "--tls-key", key], log, STARTUP_TIMEOUT_S)
address = f"127.0.0.1:{port}"
check(call(address, first.cert) == "", "a client trusting the first CA connects")
check(call(address, second.cert) == "UNAVAILABLE", "one trusting only the second CA is refused")

# The key first: until the certificate follows, gRPC keeps the pair it has (a key that does not
# match the certificate is not taken).
replace(second_key, key)
replace(second_cert, cert)
replaced = time.monotonic()
result = "not tried"
while time.monotonic() - replaced < RELOAD_WAIT_S:
    result = call(address, second.cert)
    if result == "":
        break
    time.sleep(POLL_S)
waited = time.monotonic() - replaced
check(result == "", f"after the files are replaced, a client trusting the second CA connects ({result or 'OK'} after {waited:.1f} s)")
check(call(address, first.cert) == "UNAVAILABLE", "and one trusting only the first CA no longer does")
check(proc.poll() is None, "without a restart")
stop_server(proc, SHUTDOWN_TIMEOUT_S)
sys.exit(finish(work, started, BUDGET_S))
