"""Checks of an installed wheelset, shared by installed_prefix.py (`cmake --install` into a
temporary prefix) and installed_package.py (the .deb installed with dpkg): the programs' --version,
a server started from the installed tree against a temporary store, the health probe, a quick call
through the installed CLI (--server) and a small job through the installed Python client, which
runs in the installed worker (libexec/wheelset: the server finds it from its own directory)."""
import json
import os
import ssl
import subprocess
import sys
import urllib.request

import rpc_checks
from rpc_checks import check, start_server, stop_server

STARTUP_TIMEOUT_S = 15.0   # the installed server logs its port
COMMAND_TIMEOUT_S = 60.0   # one CLI or Python client run, job included
SHUTDOWN_TIMEOUT_S = 15.0  # SIGTERM to exit

# The small job: a two-point design study, run in wheelset-job-worker, through the installed
# client (argv: address, seconds to wait, the Client's connection keywords as JSON).
SMALL_JOB = """
import json, sys, time
from wheelset_client import Client, _stubs
from wheelset_client._stubs import pb
with Client(sys.argv[1], timeout=20, **json.loads(sys.argv[3])) as c:
    job = c._call("StartStudy", pb.StartStudyRequest(outputs=["traction_force_rms_n"], variables=[
        pb.StudyVariable(name="guidance_stiffness_n_m", lower=1e7, upper=4e7, levels=2)])).job
    deadline = time.monotonic() + float(sys.argv[2])
    while time.monotonic() < deadline:
        j = c._call("GetJob", pb.GetJobRequest(job_id=job.job_id)).job
        if j.state in (pb.JOB_STATE_SUCCEEDED, pb.JOB_STATE_FAILED, pb.JOB_STATE_CANCELLED, pb.JOB_STATE_INTERRUPTED):
            break
        time.sleep(0.1)
print(pb.JobState.Name(j.state), j.error_message, _stubs.STUBS_DIR)
"""

# How the checks' clients connect: the Python Client's keywords (token_file, tls_ca, tls_cert,
# tls_key, tls_server_name) and the same as the CLI's and the probe's flags (--token-file ...).
PLAINTEXT = {}


def connection_flags(connection):
    return [a for k, v in connection.items() for a in ("--" + k.replace("_", "-"), v)]


def python_env(site_dir):
    """The environment of /usr/bin/python3 with only the installed client: no stubs from the build."""
    env = {k: v for k, v in os.environ.items() if k not in ("WHEELSET_PROTO_PYTHON", "PYTHONPATH")}
    if site_dir:
        env["PYTHONPATH"] = site_dir
    return env


def check_versions(bin_dir):
    """`wheelset --version` and `wheelset-server --version`: '<program> <version>' first, the same
    version and revision lines. Returns the version."""
    lines = {}
    for program in ("wheelset", "wheelset-server", "wheelset-mpi-study"):
        p = subprocess.run([os.path.join(bin_dir, program), "--version"], capture_output=True, text=True,
                           timeout=COMMAND_TIMEOUT_S)
        out = p.stdout.splitlines()
        ok = p.returncode == 0 and len(out) >= 2 and out[0].startswith(program + " ")
        check(ok, f"installed {program} --version: '{program} <version>' ({p.returncode}: {out[:2]} {p.stderr[-200:]})")
        lines[program] = out[:2] if ok else ["", ""]
    versions = {prog: first.split(" ", 1)[-1] for prog, (first, _) in lines.items()}
    check(versions["wheelset"] == versions["wheelset-server"] and lines["wheelset"][1] == lines["wheelset-server"][1],
          f"wheelset and wheelset-server: the same version and revision ({lines['wheelset']} / {lines['wheelset-server']})")
    return versions["wheelset"]


def check_python_import(site_dir, expected_stubs_prefix):
    """The installed client imports with /usr/bin/python3 from / (not from the checkout), with the
    stubs installed beside it."""
    p = subprocess.run(["/usr/bin/python3", "-c", "import wheelset_client, wheelset_client._stubs as s; "
                        "from wheelset_client import Client; print(wheelset_client.__file__); print(s.STUBS_DIR)"],
                       capture_output=True, text=True, cwd="/", env=python_env(site_dir), timeout=COMMAND_TIMEOUT_S)
    out = p.stdout.splitlines()
    check(p.returncode == 0 and len(out) == 2 and all(line.startswith(expected_stubs_prefix) for line in out),
          f"import wheelset_client from {expected_stubs_prefix}: package and stubs there ({p.returncode}: {out} "
          f"{p.stderr[-300:]})")


def check_local_server(site_dir, bin_dir):
    """The installed client's local_server() starts the installed server (bin_dir's), not the
    build tree's."""
    code = ("from wheelset_client import local_server\n"
            "with local_server() as s:\n"
            "    s.client.model_info()\n"
            "from wheelset_client.server import DEFAULT_SERVER; print(DEFAULT_SERVER)")
    env = {k: v for k, v in python_env(site_dir).items() if k != "WHEELSET_SERVER"}
    p = subprocess.run(["/usr/bin/python3", "-c", code], capture_output=True, text=True, cwd="/", env=env,
                       timeout=COMMAND_TIMEOUT_S)
    expected = os.path.join(bin_dir, "wheelset-server")
    check(p.returncode == 0 and p.stdout.strip() == expected,
          f"the installed client's local_server() runs {expected} ({p.returncode}: {p.stdout.strip()} "
          f"{p.stderr.strip()[-300:]})")


def start_installed_server(server, work, extra=()):
    """The installed server on a free loopback port with a store in `work`; (process, address, log).
    WHEELSET_WORKER_DIR is removed so that it must find its installed workers itself."""
    os.environ.pop("WHEELSET_WORKER_DIR", None)
    log = os.path.join(work, "server.log")
    proc, port = start_server([server, *extra, "--listen", "127.0.0.1:0", "--store", os.path.join(work, "jobs.sqlite")],
                              log, STARTUP_TIMEOUT_S)
    return proc, f"127.0.0.1:{port}", log


def check_health(probe, address, site_dir, connection=PLAINTEXT):
    p = subprocess.run([probe, address, *connection_flags(connection)], capture_output=True, text=True, env=python_env(site_dir),
                       timeout=COMMAND_TIMEOUT_S)
    check(p.returncode == 0 and "SERVING" in p.stdout,
          f"wheelset-health-probe {address}: SERVING ({p.returncode}: {p.stdout.strip()} {p.stderr.strip()[-300:]})")


def check_probe_version(probe, version):
    """The installed probe's --version: the project's version, written in by the install."""
    p = subprocess.run([probe, "--version"], capture_output=True, text=True, timeout=COMMAND_TIMEOUT_S)
    check(p.returncode == 0 and p.stdout.strip() == f"wheelset-health-probe {version}",
          f"wheelset-health-probe --version: 'wheelset-health-probe {version}' ({p.returncode}: {p.stdout.strip()})")


def check_quick_call(cli, address, work, log, connection=PLAINTEXT):
    """One quick evaluation through the installed CLI's --server route, answered by the server."""
    out_dir = os.path.join(work, "receptance")
    p = subprocess.run([cli, "receptance", "--model", "bending", "--points", "50", "--json", "--out-dir", out_dir,
                        "--server", address, *connection_flags(connection)], capture_output=True, text=True, timeout=COMMAND_TIMEOUT_S)
    with open(log) as f:
        rpcs = [json.loads(line) for line in f if line.startswith("{") and '"event":"rpc"' in line]
    answered = [r["rpc"] for r in rpcs if r.get("code") == "OK" and "Health" not in r.get("rpc", "")]
    check(p.returncode == 0 and answered,
          f"installed wheelset receptance --server: exit 0, answered by the server ({p.returncode}: {answered} "
          f"{p.stderr.strip()[-300:]})")


def check_small_job(address, site_dir, worker_dir, connection=PLAINTEXT):
    """A two-point study through the installed Python client: SUCCEEDED, so its worker ran."""
    p = subprocess.run(["/usr/bin/python3", "-c", SMALL_JOB, address, str(COMMAND_TIMEOUT_S), json.dumps(connection)],
                       capture_output=True,
                       text=True, cwd="/", env=python_env(site_dir), timeout=COMMAND_TIMEOUT_S + 10)
    check(p.returncode == 0 and p.stdout.startswith("JOB_STATE_SUCCEEDED"),
          f"a small job (study) through the installed client runs in the workers of {worker_dir}: SUCCEEDED "
          f"({p.returncode}: {p.stdout.strip()} {p.stderr.strip()[-300:]})")


def check_dashboard(bin_dir, log, connection=PLAINTEXT):
    """The dashboard (--http) from the installed site, bin/../share/wheelset/dashboard: its page and
    a vendored library, over HTTPS with the server's certificate when the server has TLS."""
    with open(log) as f:
        lines = [json.loads(line) for line in f if line.startswith("{") and '"http_listening"' in line]
    if not lines:
        check(False, "the installed server logs http_listening with --http")
        return
    site = os.path.realpath(os.path.join(bin_dir, "..", "share", "wheelset", "dashboard"))
    listening = lines[-1]
    check(os.path.realpath(listening.get("dashboard_dir", "")) == site and listening.get("dashboard_present"),
          f"the installed server serves the installed dashboard {site} ({listening})")
    scheme = "https" if listening.get("tls") else "http"
    context = ssl.create_default_context(cafile=connection["tls_ca"]) if "tls_ca" in connection else None
    host = connection.get("tls_server_name", "localhost") if scheme == "https" else "127.0.0.1"
    for path, expect in (("/", b"<title>"), ("/vendor/uPlot.iife.min.js", b"uPlot")):
        url = f"{scheme}://{host}:{listening['port']}{path}"
        try:
            with urllib.request.urlopen(url, timeout=COMMAND_TIMEOUT_S, context=context) as r:
                body = r.read()
                ok = r.status == 200 and expect in body
        except OSError as e:
            ok, body = False, str(e).encode()
        check(ok, f"GET {url}: 200 with {expect.decode()} ({body[:120]!r})")


def check_running_server(bin_dir, probe, site_dir, worker_dir, work, extra=(), connection=PLAINTEXT):
    """The installed server started by hand (its options `extra`, e.g. TLS) with the dashboard on a
    free loopback port: health, the dashboard's page, a quick call, a small job as the clients
    connect with `connection` (e.g. a submitter's token over TLS), SIGTERM."""
    check_probe_version(probe, check_versions(bin_dir))
    proc, address, log = start_installed_server(os.path.join(bin_dir, "wheelset-server"), work,
                                                (*extra, "--http", "127.0.0.1:0"))
    try:
        check_health(probe, address, site_dir, connection)
        check_dashboard(bin_dir, log, connection)
        check_quick_call(os.path.join(bin_dir, "wheelset"), address, work, log, connection)
        check_small_job(address, site_dir, worker_dir, connection)
    finally:
        stop_server(proc, SHUTDOWN_TIMEOUT_S)
    check(proc.returncode == 0, f"the installed server exits 0 on SIGTERM ({proc.returncode})")
    if rpc_checks.failures:
        with open(log) as f:
            sys.stderr.write("the server's log (end):\n" + f.read()[-3000:])
