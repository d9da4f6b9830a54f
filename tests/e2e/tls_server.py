#!/usr/bin/python3
"""wheelset-server's TLS end to end, with certificates made by openssl here (tls_certs.py).

usage: tls_server.py WHEELSET_SERVER WHEELSET PROTO_PYTHON_DIR

Server-only TLS: the CLI (--tls-ca), the Python client (tls_ca=) and wheelset_plots.py connect
and compute; a
plaintext client, a client trusting another CA, a wrong --tls-server-name and a server with an
expired certificate are refused, the CLI's message naming TLS (exit 4). Mutual TLS (started from
a --config file, which the command line overrides): no client certificate, or one from another CA, refused; alice's accepted.
At start: a missing certificate file, a certificate without its key and a listen address beyond
loopback without TLS exit 2 naming the flag, a bad config line names FILE:LINE; with --insecure
that address is served.
"""
import json
import os
import re
import subprocess
import sys
import tempfile
import time

SERVER, CLI, STUBS = sys.argv[1:4]
HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "clients", "python"))
os.environ["WHEELSET_PROTO_PYTHON"] = STUBS

from rpc_checks import check, finish, start_server, stop_server  # noqa: E402
from tls_certs import CA  # noqa: E402
from wheelset_client import Client, ServerError  # noqa: E402

STARTUP_TIMEOUT_S = 15.0  # the server logs its port
COMMAND_TIMEOUT_S = 60.0  # one quick CLI call, a refused one included
CALL_TIMEOUT_S = 10.0     # one Python call (a refused handshake fails at once)
SHUTDOWN_TIMEOUT_S = 15.0
BUDGET_S = 30.0           # the whole test: servers start in well under a second each
QUICK = ["params", "--json"]  # a quick call: the parameter set on the server


def cli(address, *tls):
    return subprocess.run([CLI, *QUICK, "--server", address, *tls], capture_output=True, text=True,
                          timeout=COMMAND_TIMEOUT_S)


def check_cli_ok(address, tls, what):
    p = cli(address, *tls)
    check(p.returncode == 0 and p.stdout.lstrip().startswith("{"), f"{what}: exit 0 ({p.returncode}: {p.stderr.strip()[-300:]})")


def check_cli_refused(address, tls, what):
    p = cli(address, *tls)
    check(p.returncode == 4 and "TLS" in p.stderr, f"{what}: exit 4 naming TLS ({p.returncode}: {p.stderr.strip()[-400:]})")


def python_call(address, **tls):
    """'' when GetModelInfo succeeds over a fresh connection, else the error's code."""
    try:
        with Client(address, timeout=CALL_TIMEOUT_S, **tls) as c:
            c.model_info()
        return ""
    except ServerError as e:
        return e.code


def refused_at_start(args, flag_text, what):
    p = subprocess.run([SERVER, *args], capture_output=True, text=True, timeout=STARTUP_TIMEOUT_S)
    check(p.returncode == 2 and flag_text in p.stderr, f"{what}: exit 2 naming {flag_text} ({p.returncode}: "
          f"{p.stderr.splitlines()[0] if p.stderr else ''})")


def logged(log, pattern):
    with open(log) as f:
        return re.search(pattern, f.read()) is not None


def last_event(log, event):
    """The server's last log line of `event`, as a dict."""
    with open(log) as f:
        lines = [json.loads(line) for line in f if line.startswith("{")]
    return next((line for line in reversed(lines) if line.get("event") == event), {})


started = time.monotonic()
work = tempfile.mkdtemp(prefix="wheelset_tls_")
ca, other = CA(work, "ca"), CA(work, "other-ca")
server_cert, server_key = ca.issue("server", "localhost")
expired_cert, expired_key = ca.issue("expired", "localhost", expired=True)
alice_cert, alice_key = ca.issue("alice", "alice", client=True)
mallory_cert, mallory_key = other.issue("mallory", "mallory", client=True)
store = ["--store", os.path.join(work, "jobs.db")]
log = os.path.join(work, "server.log")

# Refused at start, before any store is opened.
refused_at_start([*store, "--tls-cert", os.path.join(work, "absent.pem"), "--tls-key", server_key], "--tls-cert",
                 "a certificate file that does not exist")
refused_at_start([*store, "--tls-cert", server_cert, "--tls-key", server_cert], "--tls-key", "a key file without a key")
refused_at_start([*store, "--tls-cert", server_cert], "--tls-cert needs --tls-key", "a certificate without its key")
refused_at_start([*store, "--tls-client-ca", ca.cert], "--tls-client-ca needs --tls-cert", "a client CA without TLS")
refused_at_start([*store, "--listen", "0.0.0.0:0"], "--listen 0.0.0.0:0", "plaintext beyond loopback")
refused_at_start([*store, "--listen", "127.0.0.1.nip.io:0"], "--listen 127.0.0.1.nip.io:0",
                 "plaintext on a host name that only starts like a loopback address")
p = subprocess.run([SERVER, *store, "--listen", "0.0.0.0:0"], capture_output=True, text=True, timeout=STARTUP_TIMEOUT_S)
check("--insecure" in p.stderr and "TLS" in p.stderr, f"the refusal names the rule: TLS or --insecure ({p.stderr.splitlines()[0] if p.stderr else None})")
# From a config file (a bare flag), its listen address overridden by the command line's.
insecure_config = os.path.join(work, "insecure.conf")
with open(insecure_config, "w") as f:
    f.write(f"store = {store[1]}\nlisten = 127.0.0.1:0\ninsecure   # a trusted network\nopen  # and no users yet\n")
proc, port = start_server([SERVER, "--config", insecure_config, "--listen", "0.0.0.0:0"], log, STARTUP_TIMEOUT_S)
check(last_event(log, "listening").get("address") == "0.0.0.0:0", "the command line overrides the config file's listen")
check(python_call(f"127.0.0.1:{port}") == "", "with --insecure, plaintext beyond loopback is served")
check(logged(log, r'"event":"warning".*plaintext beyond loopback'), "and logged as a warning")
stop_server(proc, SHUTDOWN_TIMEOUT_S)

# Server-only TLS.
proc, port = start_server([SERVER, *store, "--listen", "127.0.0.1:0", "--tls-cert", server_cert, "--tls-key", server_key],
                          log, STARTUP_TIMEOUT_S)
address = f"127.0.0.1:{port}"
listening = last_event(log, "listening")
check(listening.get("tls") is True and listening.get("mtls") is False, f"the listening line logs TLS, not mTLS ({listening})")
check_cli_ok(address, ["--tls-ca", ca.cert], "CLI over TLS (--tls-ca)")
check_cli_ok(f"localhost:{port}", ["--tls-ca", ca.cert], "CLI over TLS by the name localhost")
check_cli_ok(address, ["--tls-ca", ca.cert, "--tls-server-name", "localhost"], "CLI with --tls-server-name localhost")
check(python_call(address, tls_ca=ca.cert) == "", "Python client over TLS (tls_ca=)")
plots = subprocess.run([sys.executable, os.path.join(HERE, "..", "..", "clients", "python", "wheelset_plots.py"),
                        "--server", f"localhost:{port}", "--tls-ca", ca.cert, "--quick", "--out-dir", work, "creep"],
                       capture_output=True, text=True, timeout=COMMAND_TIMEOUT_S, env={**os.environ, "MPLBACKEND": "Agg"})
check(plots.returncode == 0 and os.path.exists(os.path.join(work, "creep_curve.png")),
      f"wheelset_plots.py --tls-ca draws from the TLS server ({plots.returncode}: {plots.stderr.strip()[-300:]})")
p = cli(address)
check(p.returncode == 4 and "--tls-ca" in p.stderr, f"a plaintext CLI is refused, pointed to --tls-ca ({p.returncode}: "
      f"{p.stderr.strip()[-300:]})")
check(python_call(address) == "UNAVAILABLE", "a plaintext Python client is refused")
# Every command with a --server route takes the TLS options (each declared its remote options once).
for command in (["params"], ["forced", "--pads", "elastic"], ["hopf"], ["bifurcation"], ["optimise"], ["pareto"],
                ["study", "--variable", "guidance_stiffness_n_m=1e7:4e7:2"], ["identify"], ["calibrate"], ["compare"],
                ["campbell"], ["start-up"], ["motor"], ["job", "list"], ["job", "get", "x"], ["job", "start", "study"]):
    p = subprocess.run([CLI, *command, "--server", "127.0.0.1:1", "--tls-ca", ca.cert, "--tls-server-name", "localhost"],
                       capture_output=True, text=True, timeout=COMMAND_TIMEOUT_S)
    check("option = '--tls" not in p.stderr, f"wheelset {' '.join(command)} takes --tls-ca and --tls-server-name "
          f"({p.returncode}: {p.stderr.strip()[-200:]})")
check_cli_refused(address, ["--tls-ca", other.cert], "a CLI trusting another CA")
check(python_call(address, tls_ca=other.cert) == "UNAVAILABLE", "a Python client trusting another CA is refused")
check_cli_refused(address, ["--tls-ca", ca.cert, "--tls-server-name", "elsewhere.example"],
                  "a certificate that does not name --tls-server-name")
p = cli(address, "--tls-ca", os.path.join(work, "absent.pem"))
check(p.returncode == 2 and "--tls-ca" in p.stderr, f"CLI: an unreadable --tls-ca exits 2 naming it ({p.stderr.strip()})")
p = cli(address, "--tls-cert", alice_cert)
check(p.returncode == 2 and "--tls-key" in p.stderr, f"CLI: --tls-cert without --tls-key exits 2 ({p.stderr.strip()})")
stop_server(proc, SHUTDOWN_TIMEOUT_S)

# An expired server certificate.
proc, port = start_server([SERVER, *store, "--listen", "127.0.0.1:0", "--tls-cert", expired_cert, "--tls-key",
                           expired_key], log, STARTUP_TIMEOUT_S)
check_cli_refused(f"127.0.0.1:{port}", ["--tls-ca", ca.cert], "an expired server certificate")
check(python_call(f"127.0.0.1:{port}", tls_ca=ca.cert) == "UNAVAILABLE", "Python: an expired server certificate")
stop_server(proc, SHUTDOWN_TIMEOUT_S)

# A config file's bad line or value: exit 2 naming FILE:LINE.
config = os.path.join(work, "server.conf")
for text, line, says in [("store = x\n\nstroe = y\n", 3, "unknown name 'stroe'"),
                         ("# comment\nworkers = 0\n", 2, "--workers is 1..64, got '0'"),
                         ("insecure = yes\n", 1, "'insecure' is a flag without a value")]:
    with open(config, "w") as f:
        f.write(text)
    refused_at_start(["--config", config], f"{config}:{line}: {says}", f"config line {line}: {says}")

# Every option --help lists is accepted in a config file (the file's table of names and the parser
# agree): each with the value 1 (valid for all) or bare, then --help, which ends the parse.
helped = re.findall(r"^ +--([a-z-]+)( [A-Z]+)?", subprocess.run([SERVER, "--help"], capture_output=True, text=True).stdout,
                    re.M)
with open(config, "w") as f:
    f.writelines(f"{name} = 1\n" if meta else f"{name}\n" for name, meta in dict(helped).items()
                 if name not in ("help", "version", "config"))
p = subprocess.run([SERVER, "--config", config, "--help"], capture_output=True, text=True, timeout=STARTUP_TIMEOUT_S)
check(len(helped) > 20 and p.returncode == 0, f"all {len(helped)} options of --help from a config file ({p.returncode}: "
      f"{p.stderr.splitlines()[0] if p.stderr else ''})")

# Mutual TLS, started with a config file only; its store has the user alice (a submitter), whom her
# certificate's common name names.
mtls_store = os.path.join(work, "mtls.db")
subprocess.run([SERVER, "users", "add", "alice", "--role", "submitter", "--store", mtls_store, "--token-out",
                os.path.join(work, "alice.token")], check=True, capture_output=True, timeout=STARTUP_TIMEOUT_S)
with open(config, "w") as f:
    f.write(f"# mutual TLS\nstore = {mtls_store}\nlisten = 127.0.0.1:0\nworkers = 1\n\ntls-cert = {server_cert}\n"
            f"tls-key = {server_key}\ntls-client-ca = {ca.cert}   # clients of our CA\n")
proc, port = start_server([SERVER, "--config", config], log, STARTUP_TIMEOUT_S)
address = f"127.0.0.1:{port}"
check(last_event(log, "listening").get("workers") == 1, "the config file's options are taken (workers = 1)")
check(last_event(log, "listening").get("mtls") is True and
      last_event(log, "tls").get("client_certificates") == "required and verified", "mutual TLS is logged")
check_cli_refused(address, ["--tls-ca", ca.cert], "mTLS: a CLI without a client certificate")
check(python_call(address, tls_ca=ca.cert) == "UNAVAILABLE", "mTLS: a Python client without a certificate is refused")
check_cli_ok(address, ["--tls-ca", ca.cert, "--tls-cert", alice_cert, "--tls-key", alice_key], "mTLS: alice's CLI")
check(python_call(address, tls_ca=ca.cert, tls_cert=alice_cert, tls_key=alice_key) == "",
      "mTLS: alice's Python client")
check(last_event(log, "rpc").get("user") == "alice", f"the call is alice's, by her certificate ({last_event(log, 'rpc')})")
check_cli_refused(address, ["--tls-ca", ca.cert, "--tls-cert", mallory_cert, "--tls-key", mallory_key],
                  "mTLS: a client certificate from another CA")
stop_server(proc, SHUTDOWN_TIMEOUT_S)

sys.exit(finish(work, started, BUDGET_S))
