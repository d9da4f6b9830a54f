#!/usr/bin/python3
"""Results that explain themselves (issue 16): --version, `wheelset outputs`, and the server's jobs
printed as their commands print them.

usage: cli_jobs.py WHEELSET WHEELSET_SERVER WHEELSET_JOB_WORKER WHEELSET_OPTIMISE_WORKER WHEELSET_MPI_STUDY
                   SOURCE_DIR PROTO_PYTHON_DIR

- `--version` of every program (and of wheelset-optimise, the helper next to `wheelset`) alone exits
  0 and names the project version (CMakeLists.txt), the git revision, the model version with its
  source hash and exactly the libraries the binary links (readelf NEEDED for the shared ones, the
  symbol table for Ceres, which Debian ships static); GetModelInfo's project version and libraries
  are the server's --version ones;
- `wheelset outputs [--json]`: every output GetModelInfo lists, with its unit and cost class;
- over a real server on loopback: `job watch` / `job get` of a study print the JSON and write the
  study.csv that `wheelset study` prints and writes locally, of an analysis the text its command
  prints; `job rerun` starts the same request again; `job list` shows times and durations; no
  protobuf enum name (JOB_STATE_..., JOB_KIND_...) reaches the user; bad input exits 2 naming the
  option, its value and the rule.
"""
import json
import os
import re
import signal
import subprocess
import sys
import tempfile
import time

CLI, SERVER, JOB_WORKER, OPTIMISE_WORKER, MPI_STUDY, SOURCE_DIR, PROTO_DIR = sys.argv[1:8]
sys.path.insert(0, PROTO_DIR)
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import grpc  # noqa: E402
from rpc_checks import check, finish, start_server  # noqa: E402
from wheelset.v1 import wheelset_pb2 as pb, wheelset_pb2_grpc as pb_grpc  # noqa: E402

STARTUP_TIMEOUT_S = 10.0   # the server logs its port
COMMAND_TIMEOUT_S = 120.0  # one command
RPC_TIMEOUT_S = 30.0
SHUTDOWN_TIMEOUT_S = 15.0  # SIGTERM to exit
TEST_BUDGET_S = 60.0       # about 3 s here: a dozen quick jobs and a few dozen program runs
ENUM_NAME = re.compile(r"\b(JOB_STATE|JOB_KIND|STUDY_DESIGN|AGGREGATION)_[A-Z_]+")

def run(*args):
    return subprocess.run([*args], capture_output=True, text=True, timeout=COMMAND_TIMEOUT_S)


def project_version():
    with open(os.path.join(SOURCE_DIR, "CMakeLists.txt")) as f:
        return re.search(r"project\([^)]*VERSION\s+([0-9.]+)", f.read()).group(1)


def linked_libraries(binary):
    """The libraries --version must name, from the binary itself."""
    needed = run("readelf", "-d", binary).stdout
    symbols = run("nm", "-C", binary).stdout
    found = {"Eigen", "nlohmann-json"}  # header-only: every program has the solver
    for lib, name in (("libgrpc++.so", "gRPC"), ("libprotobuf.so", "protobuf"), ("libsqlite3.so", "SQLite"),
                      ("libipopt.so", "Ipopt"), ("libmpi.so", "Open MPI")):
        if f"[{lib}" in needed:
            found.add(name)
    if " ceres::" in symbols:
        found.add("Ceres")
    return found


def check_versions():
    version = project_version()
    programs = {"wheelset": CLI, "wheelset-server": SERVER, "wheelset-job-worker": JOB_WORKER,
                "wheelset-optimise-worker": OPTIMISE_WORKER, "wheelset-mpi-study": MPI_STUDY,
                "wheelset-optimise": os.path.join(os.path.dirname(CLI), "wheelset-optimise")}  # wheelset's helper
    revisions, libraries = {}, {}
    for name, binary in programs.items():
        r = run(binary, "--version")
        lines = r.stdout.splitlines()
        check(r.returncode == 0 and len(lines) == 4, f"{name} --version: exit 0, four lines (exit {r.returncode}: "
                                                     f"{r.stdout!r} {r.stderr.strip()[-200:]})")
        if len(lines) != 4:
            continue
        check(lines[0] == f"{name} {version}", f"{name} --version: name and project version {version} ({lines[0]})")
        revision = lines[1].removeprefix("git revision: ")
        check(lines[1].startswith("git revision: ") and
              (revision == "unknown" or re.fullmatch(r"[\w.\-]+", revision) is not None),
              f"{name} --version: a git revision ({lines[1]})")
        revisions[name] = revision
        check(re.fullmatch(rf"model: wheelset-solver {re.escape(version)}\+[0-9a-f]{{12}}", lines[2]) is not None,
              f"{name} --version: the model version and its hash ({lines[2]})")
        libraries[name] = dict(lib.rsplit(" ", 1) for lib in lines[3].removeprefix("libraries: ").split(", "))
        listed = {re.sub(r" [0-9][0-9.]*$", "", lib) for lib in lines[3].removeprefix("libraries: ").split(", ")}
        expected = linked_libraries(binary)
        check(listed == expected, f"{name} --version: exactly the libraries it links ({sorted(listed)}, "
                                  f"linked {sorted(expected)})")
    # (Binaries relinked after different configures of one build tree may name different
    # revisions: each names the one it was built from.)
    return version, revisions.get("wheelset-server"), libraries.get("wheelset-server")


def check_outputs(stub):
    r = run(CLI, "outputs", "--json")
    doc = json.loads(r.stdout) if r.returncode == 0 else {}
    outputs = doc.get("outputs", [])
    costs = [c["cost"] for c in doc.get("costs", [])]
    check(len(outputs) == 32 and [o["name"] for o in outputs[-3:]] ==
          ["coexistence_margin", "coexistence_margin_coupling", "coexistence_margin_guidance"],
          f"outputs --json: 32 outputs ({len(outputs)})")
    check(costs == ["stationary regime", "linear eigenvalues", "vertical loads", "linearised forced response",
                    "Campbell diagram", "time-domain integration", "bifurcation (continuation)"] and
          all(c["typical_seconds"] > 0 for c in doc["costs"]),
          f"outputs --json: the seven cost classes, cheapest first, each with a time ({costs})")
    check(all(o["cost"] in costs and o["unit"] and o["meaning"] for o in outputs),
          "outputs --json: each output's unit, meaning and cost class")
    info = stub.GetModelInfo(pb.GetModelInfoRequest(), timeout=RPC_TIMEOUT_S)
    check([(o.name, o.unit, o.meaning, o.cost) for o in info.outputs] ==
          [(o["name"], o["unit"], o["meaning"], o["cost"]) for o in outputs],
          "GetModelInfo lists the same outputs, units, meanings and costs")
    text = run(CLI, "outputs")
    check(text.returncode == 0 and "static_guidance_deflection_m" in text.stdout and "time-domain integration" in text.stdout,
          "outputs: the table as text")
    bad = run(CLI, "outputs", "--bogus")
    check(bad.returncode == 2 and "--bogus" in bad.stderr, f"outputs --bogus: exit 2 naming it ({bad.stderr.strip()})")
    helped = run(CLI, "outputs", "--help")
    check(helped.returncode == 0 and "--json" in helped.stdout and "time-domain integration" in helped.stdout,
          f"outputs --help ({helped.stdout[:100]!r})")
    return info


def without(doc, *keys):
    return {k: v for k, v in doc.items() if k not in keys}


def check_jobs(tmp, address):
    job = lambda *a: run(CLI, "job", *a, "--server", address)  # noqa: E731
    # Levels 0.1325 .. 0.55: the CSV prints them shortest (no 0.13250000000000001).
    study = ["study", "--variable", "coupling_damping_degree=0.1325:0.55:4",
             "--outputs", "stationary_creepage,stability_margin_per_s"]
    local_dir = os.path.join(tmp, "study_local")
    local = run(CLI, *study, "--json", "--out-dir", local_dir)
    started = job("start", *study)
    job_id = started.stdout.strip()
    check(started.returncode == 0 and job_id.startswith("job-"), f"job start study: its id ({started.stderr.strip()})")
    watched_dir = os.path.join(tmp, "study_watched")
    watched = job("watch", job_id, "--json", "--out-dir", watched_dir)
    if local.returncode != 0 or watched.returncode != 0:
        check(False, f"study locally and watched: exit {local.returncode} / {watched.returncode}: "
                     f"{local.stderr.strip()[-200:]} | {watched.stderr.strip()[-200:]}")
        return
    lj, wj = json.loads(local.stdout), json.loads(watched.stdout)
    check(without(lj, "csv", "wall_time_s") == without(wj, "csv", "wall_time_s") and
          wj["csv"] == os.path.join(watched_dir, "study.csv"),
          "job watch --json: the JSON `wheelset study --json` prints (paths and time aside)")
    with open(os.path.join(local_dir, "study.csv"), "rb") as a, open(os.path.join(watched_dir, "study.csv"), "rb") as b:
        local_csv = a.read()
        check(local_csv == b.read(), "job watch --out-dir: the study.csv the command writes, byte-identical")
    check(b"0.1325," in local_csv and b"0.55," in local_csv and b"0000000" not in local_csv,
          "study.csv: numbers in the shortest round-trip form (0.1325, 0.55)")
    got_dir = os.path.join(tmp, "study_got")
    got = job("get", job_id, "--out-dir", got_dir)
    check(got.returncode == 0 and "study (grid): 4 cases, 0 failed" in got.stdout and
          os.path.exists(os.path.join(got_dir, "study.csv")),
          f"job get: the study's line as the command prints it, study.csv written ({got.stdout.strip()[-300:]})")
    got_json = job("get", job_id, "--json", "--out-dir", got_dir)
    check(got_json.returncode == 0 and json.loads(got_json.stdout)["rows"] == lj["rows"], "job get --json: the rows")

    rerun = job("rerun", job_id)
    rerun_id = rerun.stdout.strip()
    check(rerun.returncode == 0 and rerun_id.startswith("job-") and rerun_id != job_id,
          f"job rerun: a new job ({rerun.stdout.strip()} {rerun.stderr.strip()})")
    again = job("watch", rerun_id, "--json", "--out-dir", os.path.join(tmp, "study_rerun"))
    check(again.returncode == 0 and json.loads(again.stdout or "{}").get("rows") == lj["rows"],
          "job rerun: the same request, the same rows")

    # An analysis job prints what its command prints (a job line first in text).
    stability = ["stability", "--creepage-ratio", "1"]
    local_text = run(CLI, *stability)
    started = job("start", *stability)
    analysis_id = started.stdout.strip()
    watched = job("watch", analysis_id)
    lines = watched.stdout.splitlines()
    check(watched.returncode == 0 and lines and lines[0].startswith(analysis_id) and
          "\n".join(lines[1:]) + "\n" == local_text.stdout,
          f"job watch of a stability job: the text `wheelset stability` prints ({watched.stdout[:300]!r})")

    # An optimisation job: the JSON and text `wheelset optimise` prints (one Ipopt iteration).
    optimise = ["optimise", "--df", "0.5", "--max-iterations", "1", "--no-time-check"]
    local_opt = run(CLI, *optimise, "--json")
    started = job("start", *optimise)
    opt_id = started.stdout.strip()
    watched_opt = job("watch", opt_id, "--json")
    got_opt = job("get", opt_id)
    if local_opt.stdout and watched_opt.returncode == 0:
        lj, wj = json.loads(local_opt.stdout), json.loads(watched_opt.stdout)
        same = [k for k in ("status", "variables", "objective", "reference", "iterations", "evaluations", "scenarios",
                            "constraints", "outputs") if lj.get(k) == wj.get(k)]
        check(len(same) == 9 and len(wj["history"]) == len(lj["history"]),
              f"job watch --json of an optimisation: the JSON `wheelset optimise --json` prints (the same {same}, "
              f"history {len(wj['history'])} / {len(lj['history'])})")
    else:
        check(False, f"optimise locally and watched: {local_opt.stderr.strip()[-200:]} | {watched_opt.stderr.strip()[-200:]}")
    check(got_opt.returncode == 0 and "optimum" in got_opt.stdout and "reference" in got_opt.stdout and
          "constraints" in got_opt.stdout, f"job get of an optimisation: the command's text ({got_opt.stdout[:200]!r})")

    listed = job("list")
    rows = {line.split()[0]: line for line in listed.stdout.splitlines() if line.startswith("job-")}
    check(listed.returncode == 0 and {job_id, rerun_id, analysis_id} <= set(rows),
          f"job list: every job ({listed.stdout.strip()[-400:]})")
    line = rows.get(rerun_id, "")
    check(re.search(r" study +succeeded +created \d{4}-\d\d-\d\d \d\d:\d\d:\d\d UTC, waited [0-9.]+ s, ran [0-9.]+ s", line)
          is not None and f"rerun of {job_id}" in line, f"job list: kind, state, created, waited, ran in words ({line})")
    check("analysis stability" in rows.get(analysis_id, "") or " analysis " in rows.get(analysis_id, ""),
          f"job list: the analysis job ({rows.get(analysis_id)})")
    listed_json = job("list", "--json")
    jobs = json.loads(listed_json.stdout).get("jobs", []) if listed_json.returncode == 0 else []
    mine = [j for j in jobs if j["job_id"] == rerun_id]
    check(mine and mine[0]["state"] == "succeeded" and mine[0]["kind"] == "study" and mine[0]["ran_s"] >= 0 and
          mine[0]["created"].endswith("UTC") and mine[0]["rerun_of"] == job_id,
          f"job list --json: words and times ({mine[:1]})")
    shown = "".join(p.stdout + p.stderr for p in (listed, listed_json, got, got_json, watched, rerun))
    check(ENUM_NAME.search(shown) is None, f"no protobuf enum name shown ({ENUM_NAME.findall(shown)[:3]})")

    # Bad input: the option, its value and the rule.
    for args, words in ((["list", "--page-size", "0"], ["--page-size", "0", "1 <= --page-size <= 500"]),
                        (["list", "--state", "done"], ["--state", "done", "queued, running"]),
                        (["get", job_id, "--state", "queued"], ["--state", "queued", "applies to job list"]),
                        (["rerun", job_id, "--out-dir", tmp], ["--out-dir", "applies to job get and job watch"]),
                        (["frobnicate", job_id], ["'frobnicate'", "job takes start, watch, get, rerun"]),
                        (["get"], ["job get", "takes a job id"])):
        r = job(*args)
        check(r.returncode == 2 and all(w in r.stderr for w in words),
              f"job {' '.join(args)}: exit 2 naming {words} (exit {r.returncode}: {r.stderr.strip()})")
    unknown = job("get", "job-0000000000000000")
    check(unknown.returncode == 2, f"job get of an unknown job: exit 2 (exit {unknown.returncode})")


def main():
    started = time.monotonic()
    version, revision, server_libraries = check_versions()
    tmp = tempfile.mkdtemp(prefix="wheelset_cli_jobs_")
    proc, port = start_server([SERVER, "--listen", "127.0.0.1:0", "--store", os.path.join(tmp, "jobs.db")],
                              os.path.join(tmp, "server.log"), STARTUP_TIMEOUT_S)
    address = f"127.0.0.1:{port}"
    try:
        with grpc.insecure_channel(address) as channel:
            stub = pb_grpc.WheelsetServiceStub(channel)
            info = check_outputs(stub)
            check(info.server_version == f"wheelset-server {version}" and info.git_revision == revision,
                  f"GetModelInfo: server version and git revision ({info.server_version}, {info.git_revision})")
            check(info.project_version == version and dict(info.library_versions) == server_libraries,
                  f"GetModelInfo: project version and libraries as `wheelset-server --version` "
                  f"({info.project_version}, {dict(info.library_versions)}, --version {server_libraries})")
        check_jobs(tmp, address)
    finally:
        proc.send_signal(signal.SIGTERM)
        try:
            proc.wait(timeout=SHUTDOWN_TIMEOUT_S)
        except subprocess.TimeoutExpired:
            proc.kill()
    return finish(tmp, started, TEST_BUDGET_S)


if __name__ == "__main__":
    sys.exit(main())
