#!/usr/bin/python3
"""`wheelset --version` and `wheelset-server --version` agree (issue 19's acceptance).

usage: version_match.py WHEELSET WHEELSET_SERVER WHEELSET_OPTIMISE

The first line is "<program> <version>" with the same version, the second "git revision: <describe>"
the same for all three, the third the same model version, "wheelset-solver <version>+<12 hex
digits of the model hash>" (solver/model_hash.cmake). A client and a server built from one tree
identify themselves alike; cli_jobs.py checks every program's libraries line. Then `wheelset
server-info --server` against that server: its versions as its --version says, and the same model
as the client's.
"""
import json
import os
import re
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from rpc_checks import check, finish, start_server, stop_server  # noqa: E402

COMMAND_TIMEOUT_S = 30.0
TEST_BUDGET_S = 15.0  # three --version runs, a server started and asked once
STARTUP_TIMEOUT_S = 15.0  # the server logs its port
MODEL = re.compile(r"model: wheelset-solver ([0-9]+\.[0-9]+\.[0-9]+)\+[0-9a-f]{12}")


def version_lines(binary):
    r = subprocess.run([binary, "--version"], capture_output=True, text=True, timeout=COMMAND_TIMEOUT_S)
    lines = r.stdout.splitlines()
    check(r.returncode == 0 and len(lines) >= 3, f"{os.path.basename(binary)} --version: exit 0, at least 3 lines "
                                                 f"(exit {r.returncode}: {r.stdout!r})")
    return (lines + ["", "", ""])[:3]


def main():
    started = time.monotonic()
    names = ("wheelset", "wheelset-server", "wheelset-optimise")
    texts = {name: version_lines(binary) for name, binary in zip(names, sys.argv[1:4])}
    versions = {}
    for name, (first, revision, model) in texts.items():
        m = re.fullmatch(re.escape(name) + r" ([0-9]+\.[0-9]+\.[0-9]+)", first)
        check(m is not None, f"{name}: first line '<program> <version>' ({first!r})")
        versions[name] = m.group(1) if m else None
        check(revision.startswith("git revision: ") and len(revision) > len("git revision: "),
              f"{name}: second line 'git revision: ...' ({revision!r})")
        mm = MODEL.fullmatch(model)
        check(mm is not None and mm.group(1) == versions[name],
              f"{name}: third line the model version with its hash ({model!r})")
    check(len(set(versions.values())) == 1, f"one version for all ({versions})")
    for line, what in ((1, "git revision"), (2, "model version")):
        values = {name: t[line] for name, t in texts.items()}
        check(len(set(values.values())) == 1, f"one {what} for all ({values})")
    work = tempfile.mkdtemp(prefix="wheelset_versions_")
    proc, port = start_server([sys.argv[2], "--listen", "127.0.0.1:0", "--store", os.path.join(work, "jobs.db")],
                              os.path.join(work, "server.log"), STARTUP_TIMEOUT_S)
    try:
        r = subprocess.run([sys.argv[1], "server-info", "--server", f"127.0.0.1:{port}", "--json"], capture_output=True,
                           text=True, timeout=COMMAND_TIMEOUT_S)
    finally:
        stop_server(proc, STARTUP_TIMEOUT_S)
    info = json.loads(r.stdout) if r.returncode == 0 else {}
    server = info.get("server", {})
    check(server.get("server_version") == texts["wheelset-server"][0]
          and "git revision: " + server.get("git_revision", "") == texts["wheelset-server"][1]
          and "model: " + server.get("model_version", "") == texts["wheelset-server"][2],
          f"wheelset server-info: the server's version, revision and model as its --version prints them ({server})")
    check(info.get("same_model") is True and info.get("client", {}).get("model_version") == server.get("model_version"),
          f"server-info: the same model as this client's ({info.get('client')}, same_model {info.get('same_model')})")
    return finish(work, started, TEST_BUDGET_S)


if __name__ == "__main__":
    sys.exit(main())
