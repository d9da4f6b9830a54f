#!/usr/bin/python3
"""`cmake --install` into a temporary prefix, and the installed programs run from there.

usage: installed_prefix.py BUILD_DIR

Installs the build into a fresh prefix and checks the layout (server/packaging/install.cmake):
programs in bin/, workers and helpers in libexec/wheelset/, the Python client with its stubs in
lib/python3/dist-packages, data, documentation, gzipped man pages, the conffile and the unit under
the prefix and nothing outside it (install_manifest.txt). Then runs the installed programs:
--version of each, the installed client imported from / with /usr/bin/python3, and the installed
server started by hand against a temporary store: the health probe, one quick evaluation through
the installed CLI (--server) and one small job through the installed client, run in the installed
worker (there is none next to bin/wheelset-server: it is found in libexec/wheelset).
"""
import gzip
import os
import re
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from installed_checks import (COMMAND_TIMEOUT_S, SHUTDOWN_TIMEOUT_S, SMALL_JOB, check_local_server,  # noqa: E402
                              check_python_import, check_running_server, check_versions, python_env,
                              start_installed_server)
from rpc_checks import check, finish, stop_server  # noqa: E402

BUILD = os.path.abspath(sys.argv[1])
INSTALL_TIMEOUT_S = 60.0  # cmake --install copies ~100 MB
TOTAL_BUDGET_S = 45.0     # the install, the checks and the server's job

# Options of `wheelset-server --help` that the conffile does not list: the command line's own, and
# a test hook (it says so in a comment).
NOT_IN_CONFFILE = {"help", "version", "config", "store-max-pages"}
# Relative to the prefix: what the install must put there.
EXPECTED = [
    "bin/wheelset", "bin/wheelset-server", "bin/wheelset-mpi-study",
    "libexec/wheelset/wheelset-job-worker", "libexec/wheelset/wheelset-optimise-worker",
    "libexec/wheelset/wheelset-health-probe",
    "lib/python3/dist-packages/wheelset_client/__init__.py", "lib/python3/dist-packages/wheelset_client/client.py",
    "lib/python3/dist-packages/wheelset_client/_generated/wheelset/v1/wheelset_pb2.py",
    "lib/python3/dist-packages/wheelset_client/_generated/wheelset/v1/wheelset_pb2_grpc.py",
    "lib/python3/dist-packages/wheelset_client/_generated/grpc_health/v1/health_pb2.py",
    "share/wheelset/data/lema_reference.csv", "share/wheelset/python/wheelset_plots.py",
    "share/wheelset/python/main_job_plots.py",
    "share/doc/wheelset/README.md", "share/doc/wheelset/CHANGELOG.md", "share/doc/wheelset/LICENSE",
    "share/doc/wheelset/NOTICE", "share/doc/wheelset/copyright", "share/doc/wheelset/server/README.md",
    "share/doc/wheelset/python/README.md",
    "share/man/man1/wheelset.1.gz", "share/man/man1/wheelset-server.1.gz", "share/man/man1/wheelset-mpi-study.1.gz",
    "etc/wheelset/server.conf", "lib/systemd/system/wheelset-server.service",
]
# Installed executable (mode +x): the programs, the workers and the plot script.
EXECUTABLE = ["bin/wheelset", "bin/wheelset-server", "bin/wheelset-mpi-study", "libexec/wheelset/wheelset-job-worker",
              "libexec/wheelset/wheelset-optimise-worker", "libexec/wheelset/wheelset-health-probe",
              "share/wheelset/python/wheelset_plots.py"]


def check_conffile_lists_every_option(server, conffile):
    """The installed server.conf names every option `wheelset-server --help` lists (set, or
    commented with its default), so that a new flag reaches the conffile too."""
    p = subprocess.run([server, "--help"], capture_output=True, text=True, timeout=COMMAND_TIMEOUT_S)
    options = set(re.findall(r"^  --([a-z][a-z-]*)", p.stdout, re.M)) - NOT_IN_CONFFILE
    with open(conffile) as f:
        named = set(re.findall(r"^#? ?([a-z][a-z-]*)(?: = |$)", f.read(), re.M))
    check(p.returncode == 0 and options and not options - named,
          f"server.conf names every server option (missing: {sorted(options - named)})")


def check_worker_lookup(prefix, work):
    """The control: without the installed job worker the same job fails naming the libexec path
    (so the job above ran there, and not in a worker found some other way)."""
    worker = os.path.join(prefix, "libexec/wheelset/wheelset-job-worker")
    os.rename(worker, worker + ".away")
    server_work = os.path.join(work, "server-no-worker")
    os.makedirs(server_work)
    proc, address, _ = start_installed_server(os.path.join(prefix, "bin/wheelset-server"), server_work)
    try:
        p = subprocess.run(["/usr/bin/python3", "-c", SMALL_JOB, address, str(COMMAND_TIMEOUT_S), "{}"], capture_output=True,
                           text=True, cwd="/", env=python_env(os.path.join(prefix, "lib/python3/dist-packages")),
                           timeout=COMMAND_TIMEOUT_S + 10)
    finally:
        stop_server(proc, SHUTDOWN_TIMEOUT_S)
        os.rename(worker + ".away", worker)
    check(p.stdout.startswith("JOB_STATE_FAILED") and worker in p.stdout,
          f"without libexec/wheelset/wheelset-job-worker the job fails naming it ({p.stdout.strip()[:300]})")


def main():
    started = time.monotonic()
    work = tempfile.mkdtemp(prefix="wheelset-prefix-")
    prefix = os.path.join(work, "prefix")
    p = subprocess.run(["cmake", "--install", BUILD, "--prefix", prefix], capture_output=True, text=True,
                       timeout=INSTALL_TIMEOUT_S)
    check(p.returncode == 0, f"cmake --install --prefix {prefix}: exit 0 ({p.stderr.strip()[-500:]})")
    if p.returncode != 0:
        return finish(work, started, TOTAL_BUDGET_S)

    missing = [e for e in EXPECTED if not os.path.isfile(os.path.join(prefix, e))]
    check(not missing, f"the install layout: every expected file (missing: {missing})")
    not_exec = [e for e in EXECUTABLE if not os.access(os.path.join(prefix, e), os.X_OK)]
    check(not not_exec, f"programs executable (not: {not_exec})")
    if os.path.exists(os.path.join(BUILD, "clients", "cli", "wheelset-optimise")):
        check(os.access(os.path.join(prefix, "libexec/wheelset/wheelset-optimise"), os.X_OK),
              "wheelset-optimise (the CLI's Ipopt helper) in libexec/wheelset")
    check(not os.path.exists(os.path.join(prefix, "bin", "wheelset-job-worker")), "no worker in bin/")
    with open(os.path.join(BUILD, "install_manifest.txt")) as f:
        outside = [line.strip() for line in f if line.strip() and not line.startswith(prefix + "/")]
    check(not outside, f"nothing installed outside the prefix (install_manifest.txt: {outside[:5]})")
    for page in ("wheelset", "wheelset-server", "wheelset-mpi-study"):
        path = os.path.join(prefix, "share/man/man1", page + ".1.gz")
        if os.path.isfile(path):
            with gzip.open(path, "rt") as f:
                text = f.read()
            check(f'.TH {page.upper()} "1"' in text and f"\n{page} \\- " in text,
                  f"man page {page}(1): a roff page with its NAME line")
    with open(os.path.join(prefix, "lib/systemd/system/wheelset-server.service")) as f:
        check("ExecStart=/usr/bin/wheelset-server --config /etc/wheelset/server.conf" in f.read(),
              "the unit starts /usr/bin/wheelset-server --config /etc/wheelset/server.conf")

    bin_dir = os.path.join(prefix, "bin")
    site = os.path.join(prefix, "lib/python3/dist-packages")
    check_conffile_lists_every_option(os.path.join(bin_dir, "wheelset-server"),
                                      os.path.join(prefix, "etc/wheelset/server.conf"))
    check_versions(bin_dir)
    check_python_import(site, site)
    check_local_server(site, bin_dir)
    server_work = os.path.join(work, "server")
    os.makedirs(server_work)
    check_running_server(bin_dir, os.path.join(prefix, "libexec/wheelset/wheelset-health-probe"), site,
                         os.path.join(prefix, "libexec/wheelset"), server_work)
    check_worker_lookup(prefix, work)
    return finish(work, started, TOTAL_BUDGET_S)


if __name__ == "__main__":
    sys.exit(main())
