#!/usr/bin/python3
"""End-to-end test of wheelset-server's store: results of any size, deletion, one owner per
store, a full store.

usage: server_store.py WHEELSET_SERVER WHEELSET_CLI PYTHON_STUBS_DIR

Checks, on loopback servers with fresh stores:
- a job whose result is larger than the 16 MiB message limit (a time-domain forced response
  with 86 s of time histories): GetJob leaves it out and says its size; GetJobResult streams it
  in chunks of at most the asked size, in order, adding up; `wheelset job get --json` and the
  Python client's get_job both come back with the whole result; ListJobs carries no payloads by
  default and leaves the large result out with them; `wheelset spectra --df 0.005 --server`
  (a ~35 MB report) runs as a job and writes the local run's CSV;
- DeleteJob: FAILED_PRECONDITION naming the state for a running and a queued job, NOT_FOUND for
  an unknown one; `wheelset job delete` (exit 0, then 2) and Client.delete_job; the store file
  shrinks once the large job is gone;
- a second server on the same store exits 1 naming the first one's pid and the lock file; after
  the first is killed with SIGKILL the store opens again;
- a full store (the --store-max-pages test hook): a job whose result does not fit ends FAILED
  with the reason, its events kept; with no room left new jobs are refused (UNAVAILABLE naming
  the store) while health, GetModelInfo, Evaluate, GetJob and ListJobs still answer; after a
  restart without the limit every job has its last state.
"""
import json
import os
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

SERVER, CLI, STUBS = sys.argv[1], sys.argv[2], sys.argv[3]
REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, STUBS)
sys.path.insert(0, str(REPO / "clients" / "python"))
os.environ["WHEELSET_PROTO_PYTHON"] = STUBS

import grpc  # noqa: E402
from grpc_health.v1 import health_pb2, health_pb2_grpc  # noqa: E402
from wheelset.v1 import wheelset_pb2 as pb  # noqa: E402
from wheelset.v1 import wheelset_pb2_grpc as pb_grpc  # noqa: E402

from wheelset_client import Client, ServerError  # noqa: E402
from rpc_checks import check, expect_code, finish, start_server  # noqa: E402

STARTUP_TIMEOUT_S = 10.0   # a server logs its port; a refused second server exits
RPC_TIMEOUT_S = 20.0       # a quick call
JOB_TIMEOUT_S = 60.0       # a watched job ends (the large one computes in about a second)
CLI_TIMEOUT_S = 60.0       # `wheelset job get --json` of the large result prints ~90 MB of JSON
SHUTDOWN_TIMEOUT_S = 15.0  # SIGTERM to exit
MESSAGE_LIMIT_BYTES = 16 << 20   # the clients' receive limit: the large result must exceed it
DEFAULT_CLIENT_LIMIT_BYTES = 4 << 20  # every reply stays below a default gRPC client's limit
DEFAULT_CHUNK_BYTES = 1 << 20    # GetJobResult's chunk when none is asked for
MAX_CHUNK_BYTES = 2 << 20        # the largest chunk a request may ask for
PAGE_BYTES = 4096                # SQLite's page size, which the store keeps
# The large job: 86 s of time histories (6 columns at 4 kHz) and the spectra of the 86 s record
# serialise to ~20.7 MB.
LARGE_DURATION_S, LARGE_HISTORY_S, RECORD_RATE_HZ = 90, 86, 4000
# Load lines 0.005 Hz apart up to 1000 Hz: a spectra report of ~35 MB, over the message limit.
FINE_LINE_SPACING_HZ = 0.005
# The full store: room for a job (over the 4 MiB a job needs) but not for the large result.
ROOM_FOR_A_JOB_PAGES = 1300
# The whole test on 2 busy cores.
TOTAL_BUDGET_S = 60.0

class Server:
    def __init__(self, store, log, extra=()):
        self.proc, self.port = start_server([SERVER, "--listen", "127.0.0.1:0", "--store", store, "--workers", "1",
                                             *extra], log, STARTUP_TIMEOUT_S)
        self.address = f"127.0.0.1:{self.port}"
        # The large result comes in chunks: the default 4 MiB receive limit is enough.
        self.channel = grpc.insecure_channel(self.address)
        grpc.channel_ready_future(self.channel).result(timeout=STARTUP_TIMEOUT_S)
        self.stub = pb_grpc.WheelsetServiceStub(self.channel)

    def stop(self):
        self.channel.close()
        self.proc.send_signal(signal.SIGTERM)
        return self.proc.wait(timeout=SHUTDOWN_TIMEOUT_S)


def large_job_request():
    return pb.StartAnalysisRequest(analysis="forced", request=pb.AnalysisRequest(
        case=pb.AnalysisCase(duration_s=LARGE_DURATION_S, pads=pb.PADS_ELASTIC),
        options={"method": "time", "history": str(LARGE_HISTORY_S)}))


def watch(stub, job_id):
    return list(stub.WatchJob(pb.WatchJobRequest(job_id=job_id), timeout=JOB_TIMEOUT_S))


def cli(*args):
    return subprocess.run([CLI, *args], capture_output=True, text=True, timeout=CLI_TIMEOUT_S)


def history_rows(analysis_report_tables):
    """Rows of the drive_history_elastic table, from the message or its JSON form."""
    for t in analysis_report_tables:
        name = t["name"] if isinstance(t, dict) else t.name
        if name == "drive_history_elastic":
            cols = t["columns"] if isinstance(t, dict) else t.columns
            return len(cols[0]["values"] if isinstance(cols[0], dict) else cols[0].values)
    return None


def large_results(work):
    store, log = os.path.join(work, "a.db"), os.path.join(work, "a.log")
    srv = Server(store, log)
    s = srv.stub
    job = s.StartAnalysis(large_job_request(), timeout=RPC_TIMEOUT_S).job
    events = watch(s, job.job_id)
    check(events and events[-1].state == pb.JOB_STATE_SUCCEEDED, "the large job SUCCEEDED")
    expected_rows = LARGE_HISTORY_S * RECORD_RATE_HZ

    got = s.GetJob(pb.GetJobRequest(job_id=job.job_id), timeout=RPC_TIMEOUT_S)
    size = got.job.result_bytes
    check(size > MESSAGE_LIMIT_BYTES, f"the result is larger than the message limit ({size} bytes)")
    check(not got.job.HasField("result") and got.ByteSize() < DEFAULT_CLIENT_LIMIT_BYTES,
          f"GetJob leaves it out ({got.ByteSize()} bytes) and says its size")

    chunks = list(s.GetJobResult(pb.GetJobResultRequest(job_id=job.job_id), timeout=JOB_TIMEOUT_S))
    offsets = [c.offset for c in chunks]
    data = b"".join(c.data for c in chunks)
    check(all(len(c.data) <= DEFAULT_CHUNK_BYTES for c in chunks) and len(chunks) == -(-size // DEFAULT_CHUNK_BYTES),
          f"GetJobResult: {len(chunks)} chunks of at most 1 MiB")
    check(offsets == [sum(len(c.data) for c in chunks[:i]) for i in range(len(chunks))] and
          [c.last for c in chunks] == [False] * (len(chunks) - 1) + [True] and
          all(c.total_bytes == size for c in chunks) and len(data) == size,
          "GetJobResult: contiguous offsets, the last flagged, adding up to result_bytes")
    result = pb.JobResult()
    result.ParseFromString(data)
    check(history_rows(result.analysis.tables) == expected_rows,
          f"the reassembled result has its {expected_rows} rows of history")
    # The largest chunk allowed reaches a client with gRPC's default 4 MiB receive limit (this one).
    big = list(s.GetJobResult(pb.GetJobResultRequest(job_id=job.job_id, max_chunk_bytes=MAX_CHUNK_BYTES),
                              timeout=JOB_TIMEOUT_S))
    check(len(big) == -(-size // MAX_CHUNK_BYTES) and b"".join(c.data for c in big) == data,
          f"GetJobResult max_chunk_bytes 2 MiB: {len(big)} chunks, the same bytes")
    d = expect_code(grpc.StatusCode.INVALID_ARGUMENT, "GetJobResult max_chunk_bytes 1000",
                    lambda: list(s.GetJobResult(pb.GetJobResultRequest(job_id=job.job_id, max_chunk_bytes=1000),
                                                timeout=RPC_TIMEOUT_S)))
    check("max_chunk_bytes = 1000" in d, f"the message names the field and value ({d})")
    expect_code(grpc.StatusCode.NOT_FOUND, "GetJobResult of an unknown job",
                lambda: list(s.GetJobResult(pb.GetJobResultRequest(job_id="job-0000000000000000"), timeout=RPC_TIMEOUT_S)))

    listed = s.ListJobs(pb.ListJobsRequest(), timeout=RPC_TIMEOUT_S).jobs
    check(len(listed) == 1 and not listed[0].HasField("request") and not listed[0].HasField("result") and
          listed[0].result_bytes == size, "ListJobs: summaries by default, result_bytes set")
    full = s.ListJobs(pb.ListJobsRequest(with_payload=True), timeout=RPC_TIMEOUT_S).jobs
    check(full[0].HasField("request") and not full[0].HasField("result"),
          "ListJobs with_payload: the request, but not the result over 2 MiB")

    # job get prints the result as `forced` does and writes its tables: the whole history.
    out_dir = os.path.join(work, "job_get")
    r = cli("job", "get", job.job_id, "--server", srv.address, "--json", "--out-dir", out_dir)
    doc = json.loads(r.stdout) if r.returncode == 0 else {}
    history = os.path.join(out_dir, "drive_history_elastic.csv")
    rows = None
    if os.path.exists(history):
        with open(history) as f:
            rows = sum(1 for line in f if line.strip() and not line.startswith("#")) - 1  # less the header
    check(r.returncode == 0 and "elastic" in doc.get("presets", {}) and rows == expected_rows,
          f"wheelset job get --json --out-dir: the forced JSON and the whole history (exit {r.returncode}, "
          f"{rows} rows) {r.stderr[-300:]}")
    with Client(srv.address) as c:
        report = c.get_job(job.job_id)["result"]
        check(len(report.tables["drive_history_elastic"]["time_s"]) == expected_rows,
              "Python Client.get_job: the whole result, streamed")
        check(c.get_job_result(job.job_id).SerializeToString() == data, "Python Client.get_job_result: the same bytes")

    # DeleteJob.
    long_study = pb.StartStudyRequest(base_case=pb.AnalysisCase(), outputs=["traction_force_rms_time_n"],
                                      variables=[pb.StudyVariable(name="guidance_stiffness_n_m", lower=1e7, upper=4e7,
                                                                  levels=400)])
    running = s.StartStudy(long_study, timeout=RPC_TIMEOUT_S).job
    for e in s.WatchJob(pb.WatchJobRequest(job_id=running.job_id), timeout=JOB_TIMEOUT_S):
        if e.state == pb.JOB_STATE_RUNNING:
            break
    queued = s.StartStudy(long_study, timeout=RPC_TIMEOUT_S).job  # one worker: it waits
    d = expect_code(grpc.StatusCode.FAILED_PRECONDITION, "DeleteJob of a running job",
                    lambda: s.DeleteJob(pb.DeleteJobRequest(job_id=running.job_id), timeout=RPC_TIMEOUT_S))
    check("RUNNING" in d, f"the message names the state ({d})")
    d = expect_code(grpc.StatusCode.FAILED_PRECONDITION, "DeleteJob of a queued job",
                    lambda: s.DeleteJob(pb.DeleteJobRequest(job_id=queued.job_id), timeout=RPC_TIMEOUT_S))
    check("QUEUED" in d, f"the message names the state ({d})")
    r = cli("job", "delete", running.job_id, "--server", srv.address)
    check(r.returncode == 2 and "RUNNING" in r.stderr, f"wheelset job delete of a running job: exit 2 ({r.returncode})")
    expect_code(grpc.StatusCode.NOT_FOUND, "DeleteJob of an unknown job",
                lambda: s.DeleteJob(pb.DeleteJobRequest(job_id="job-0000000000000000"), timeout=RPC_TIMEOUT_S))
    for j in (queued, running):
        s.CancelJob(pb.CancelJobRequest(job_id=j.job_id), timeout=RPC_TIMEOUT_S)
    r = cli("job", "delete", job.job_id, "--server", srv.address)
    check(r.returncode == 0 and "deleted" in r.stdout, f"wheelset job delete: exit 0 ({r.returncode}: {r.stdout.strip()})")
    r = cli("job", "delete", job.job_id, "--server", srv.address)
    check(r.returncode == 2, f"wheelset job delete again: exit 2, not found ({r.returncode}: {r.stderr.strip()})")
    check(os.path.getsize(store) < size, f"the store gave the space back ({os.path.getsize(store)} bytes)")
    with Client(srv.address) as c:
        gone = c.delete_job(queued.job_id)
        check(gone["state"] == "cancelled" and gone["events_deleted"] >= 2, f"Client.delete_job: {gone['state']}, "
                                                                            f"{gone['events_deleted']} events")
        try:
            c.delete_job(queued.job_id)
            check(False, "Client.delete_job of a deleted job: NOT_FOUND")
        except ServerError as e:
            check(e.code == "NOT_FOUND", f"Client.delete_job of a deleted job: {e.code}")
    check(wait_state(s, running.job_id) == pb.JOB_STATE_CANCELLED, "the running study stopped (CANCELLED)")

    # A quick analysis whose report exceeds the message limit runs as a job (its estimate says
    # so) and comes back whole: the same CSV as the local run.
    local, remote = os.path.join(work, "spectra_local"), os.path.join(work, "spectra_remote")
    fine = ["spectra", "--df", str(FINE_LINE_SPACING_HZ), "--pads", "elastic", "--json"]
    r_local = cli(*fine, "--out-dir", local)
    r_remote = cli(*fine, "--out-dir", remote, "--server", srv.address)
    csv = "vertical_spectra_elastic.csv"
    same = (r_local.returncode == 0 and r_remote.returncode == 0 and
            open(os.path.join(local, csv), "rb").read() == open(os.path.join(remote, csv), "rb").read())
    check(same and os.path.getsize(os.path.join(remote, csv)) > MESSAGE_LIMIT_BYTES,
          f"spectra --df {FINE_LINE_SPACING_HZ} --server: exit {r_remote.returncode}, the local run's CSV "
          f"{r_remote.stderr.strip()[-200:]}")

    # One owner per store.
    second = subprocess.run([SERVER, "--listen", "127.0.0.1:0", "--store", store], capture_output=True, text=True,
                            timeout=STARTUP_TIMEOUT_S)
    check(second.returncode == 1 and f"pid {srv.proc.pid}" in second.stderr and store + ".lock" in second.stderr,
          f"a second server on the store: exit 1 naming pid and lock file ({second.returncode}: {second.stderr.strip()})")
    srv.channel.close()
    srv.proc.send_signal(signal.SIGKILL)
    srv.proc.wait(timeout=SHUTDOWN_TIMEOUT_S)
    again = Server(store, log)  # the kernel dropped the killed server's lock
    kept = {j.job_id for j in again.stub.ListJobs(pb.ListJobsRequest(), timeout=RPC_TIMEOUT_S).jobs}
    check(running.job_id in kept and job.job_id not in kept and queued.job_id not in kept,
          f"after SIGKILL the store opens again with its jobs, the deleted ones gone ({len(kept)})")
    check(again.stop() == 0, "SIGTERM: exit 0")


def wait_state(stub, job_id):
    end, state = time.monotonic() + JOB_TIMEOUT_S, None
    while time.monotonic() < end:
        state = stub.GetJob(pb.GetJobRequest(job_id=job_id), timeout=RPC_TIMEOUT_S).job.state
        if state not in (pb.JOB_STATE_QUEUED, pb.JOB_STATE_RUNNING):
            break
        time.sleep(0.1)
    return state


def full_store(work):
    store, log = os.path.join(work, "b.db"), os.path.join(work, "b.log")
    check(Server(store, log).stop() == 0, "a fresh store created")
    pages = os.path.getsize(store) // PAGE_BYTES  # closed cleanly: no WAL left
    srv = Server(store, log, ("--store-max-pages", str(pages + ROOM_FOR_A_JOB_PAGES)))
    s = srv.stub
    job = s.StartAnalysis(large_job_request(), timeout=RPC_TIMEOUT_S).job
    events = watch(s, job.job_id)
    final = s.GetJob(pb.GetJobRequest(job_id=job.job_id), timeout=RPC_TIMEOUT_S).job
    check(final.state == pb.JOB_STATE_FAILED and "could not be stored" in final.error_message and
          "full" in final.error_message, f"a result that does not fit: FAILED with the reason ({final.error_message})")
    check(not final.HasField("result") and final.result_bytes == 0, "... without the result")
    check([e.sequence for e in events] == list(range(1, len(events) + 1)) and events[-1].state == pb.JOB_STATE_FAILED,
          "... its events kept, the last FAILED")
    check(srv.stop() == 0, "SIGTERM: exit 0")

    pages = os.path.getsize(store) // PAGE_BYTES
    srv = Server(store, log, ("--store-max-pages", str(pages)))  # no room left at all
    s = srv.stub
    d = expect_code(grpc.StatusCode.UNAVAILABLE, "a new job in a full store",
                    lambda: s.StartForced(pb.StartForcedRequest(case=pb.AnalysisCase(line_spacing_hz=0.5)),
                                          timeout=RPC_TIMEOUT_S))
    check(store in d and "full" in d, f"the message names the store and the reason ({d})")
    health = health_pb2_grpc.HealthStub(srv.channel)
    check(health.Check(health_pb2.HealthCheckRequest(), timeout=RPC_TIMEOUT_S).status ==
          health_pb2.HealthCheckResponse.SERVING, "full store: health SERVING")
    check(s.GetModelInfo(pb.GetModelInfoRequest(), timeout=RPC_TIMEOUT_S).model_version != "", "full store: GetModelInfo")
    ev = s.Evaluate(pb.EvaluateRequest(case=pb.AnalysisCase(line_spacing_hz=0.5, seed=7),
                                       outputs=["traction_force_rms_n"]), timeout=RPC_TIMEOUT_S)
    check(ev.values["traction_force_rms_n"] > 0, "full store: Evaluate answers (its cache write best effort)")
    check(s.GetJob(pb.GetJobRequest(job_id=job.job_id), timeout=RPC_TIMEOUT_S).job.state == pb.JOB_STATE_FAILED and
          len(s.ListJobs(pb.ListJobsRequest(), timeout=RPC_TIMEOUT_S).jobs) == 1, "full store: GetJob and ListJobs")
    check(srv.stop() == 0, "SIGTERM: exit 0")

    srv = Server(store, log)
    after = srv.stub.GetJob(pb.GetJobRequest(job_id=job.job_id), timeout=RPC_TIMEOUT_S).job
    check(after.state == pb.JOB_STATE_FAILED and after.last_sequence == final.last_sequence,
          "after a restart the job has its last state")
    check(srv.stop() == 0, "SIGTERM: exit 0")


def main():
    t0 = time.monotonic()
    work = tempfile.mkdtemp(prefix="wheelset_server_store_")
    large_results(work)
    full_store(work)
    return finish(work, t0, TOTAL_BUDGET_S)


if __name__ == "__main__":
    sys.exit(main())
