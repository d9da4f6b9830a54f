"""local_server(): wheelset-server on a free loopback port with a temporary store."""
import contextlib
import json
import os
import shutil
import signal
import subprocess
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

from ._stubs import INSTALLED_STUBS_DIR, REPO
from .client import Client

# The build tree's server; installed (`cmake --install`, the .deb), the one in the prefix's bin/:
# <prefix>/lib/python3/dist-packages/wheelset_client/server.py -> <prefix>/bin/wheelset-server.
DEFAULT_SERVER = (Path(__file__).resolve().parents[4] / "bin" / "wheelset-server" if INSTALLED_STUBS_DIR.is_dir()
                  else REPO / "build" / "server" / "wheelset-server")
STARTUP_TIMEOUT_S = 15.0   # the server logs its port (a loaded machine included)
SHUTDOWN_TIMEOUT_S = 15.0  # SIGTERM drains in-flight calls for 5 s, then exits


@dataclass
class LocalServer:
    address: str
    port: int
    process: subprocess.Popen
    log_path: str
    client: Client
    token_file: str = None  # local_server(role=...): the user's token file


def _port_from_log(path):
    with open(path, "rb") as f:
        for line in f.read().decode(errors="replace").splitlines():
            if line.startswith("{") and '"listening"' in line:
                return json.loads(line)["port"]
    return None


@contextlib.contextmanager
def local_server(binary=None, workers=2, threads=0, role=None, keep_dir=False):
    """Starts `binary` ($WHEELSET_SERVER, default <repo>/build/server/wheelset-server, or
    <prefix>/bin/wheelset-server when the client is installed) on
    127.0.0.1:<free port> with a store in a temporary directory; yields a LocalServer whose
    `client` is connected; on exit stops it with SIGTERM and removes the directory (unless
    keep_dir, or the server did not exit cleanly: then its log is kept there). `role` (viewer,
    submitter, admin): the store gets one user "local" of that role, whose token file the client
    uses (LocalServer.token_file); without it the store has no users and the server is open."""
    binary = str(binary or os.environ.get("WHEELSET_SERVER") or DEFAULT_SERVER)
    work = tempfile.mkdtemp(prefix="wheelset_local_")
    log = os.path.join(work, "server.log")
    args = [binary, "--listen", "127.0.0.1:0", "--store", os.path.join(work, "jobs.db"),
            "--workers", str(workers), "--threads", str(threads)]
    token_file = None
    if role:
        token_file = os.path.join(work, "token")
        subprocess.run([binary, "users", "add", "local", "--role", role, "--store", os.path.join(work, "jobs.db"),
                        "--token-out", token_file], check=True, stdout=subprocess.DEVNULL)
    with open(log, "wb") as err:
        proc = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=err)
    client = None
    try:
        deadline, port = time.monotonic() + STARTUP_TIMEOUT_S, None
        while port is None and proc.poll() is None and time.monotonic() < deadline:
            time.sleep(0.05)
            port = _port_from_log(log)
        if port is None:
            raise RuntimeError(f"{binary} did not start; its log ({log}):\n{open(log).read()[-2000:]}")
        client = Client(f"127.0.0.1:{port}", token_file=token_file)
        client.wait_ready(STARTUP_TIMEOUT_S)
        yield LocalServer(client.address, port, proc, log, client, token_file)
    finally:
        if client:
            client.close()
        if proc.poll() is None:
            proc.send_signal(signal.SIGTERM)
            try:
                proc.wait(timeout=SHUTDOWN_TIMEOUT_S)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait()
        if proc.returncode == 0 and not keep_dir:
            shutil.rmtree(work, ignore_errors=True)
