#!/usr/bin/python3
"""End-to-end test of wheelset-server's work budgets and cancellation (issue 15), over loopback:

- over budget is refused before any work, naming the budget and the field to change: a
  time-domain forced job of 1e5 s (`wheelset forced --server`: exit 2; StartForced:
  RESOURCE_EXHAUSTED), an optimisation with 2147483647 starts, a quick analysis whose reply
  would exceed one message (`spectra` at df 0.005 Hz); GetModelInfo reports the limits given;
- a BatchEvaluate of time-domain cases past its deadline stops computing: DEADLINE_EXCEEDED, and
  the server's log line of the call ends within kStopAfterDeadline of the deadline;
- CancelJob stops a running time-domain job inside its integration: CANCELLED within
  kCancelWithin;
- SIGTERM with a long Evaluate in flight exits within the grace + 1 s, the call UNAVAILABLE;
- WatchJob streams beyond --max-watchers are refused; --queue 0 still runs a job.

usage: server_limits.py WHEELSET_SERVER WHEELSET_CLI PYTHON_STUBS_DIR
"""
import json
import os
import signal
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

SERVER, CLI, STUBS = sys.argv[1], sys.argv[2], sys.argv[3]
REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, STUBS)
sys.path.insert(0, str(REPO / "clients" / "python"))

import grpc  # noqa: E402
from wheelset.v1 import wheelset_pb2 as pb  # noqa: E402
from wheelset.v1 import wheelset_pb2_grpc as pb_grpc  # noqa: E402

from rpc_checks import check, expect_code, finish, start_server  # noqa: E402

STARTUP_TIMEOUT_S = 10.0
RPC_TIMEOUT_S = 20.0
# The bounds: a call past its deadline stops within 100 ms, a cancel within 0.5 s, SIGTERM
# within the 5 s grace + 1 s. Each gets this much more on a shared 2-core machine (a log line,
# a scheduling delay), well below the seconds the work would otherwise take.
STOP_AFTER_DEADLINE_S = 0.1
CANCEL_WITHIN_S = 0.5
SHUTDOWN_WITHIN_S = 5.0 + 1.0
SCHEDULING_SLACK_S = 0.25
# Work long enough that finishing it is not mistaken for stopping it: a 2000 s time-domain
# forced response is 8e6 RK4 steps, some 4 s of one core.
LONG_DURATION_S = 2000.0
BATCH_CASES, BATCH_DEADLINE_S = 60, 1.0   # 60 time-domain cases ~ 5 s of work
# The Evaluate in flight at SIGTERM must outlast the 5 s grace by far: 6000 s of time domain is
# 2.4e7 RK4 steps, some 13 s of one core (within the 30 s call budget, about 1 GB).
EVALUATE_DURATION_S = 6000.0
MAX_WATCHERS = 2
TEST_BUDGET_S = 90.0


def long_case(duration_s=LONG_DURATION_S):
    return pb.AnalysisCase(duration_s=duration_s, pads=pb.PADS_ELASTIC)


def rpc_lines(log, rpc):
    out = []
    for line in open(log).read().splitlines():
        if line.startswith("{"):
            j = json.loads(line)
            if j.get("event") == "rpc" and j.get("rpc") == rpc:
                out.append(j)
    return out


def wait_state(stub, job_id, states, timeout_s):
    until = time.monotonic() + timeout_s
    while time.monotonic() < until:
        j = stub.GetJob(pb.GetJobRequest(job_id=job_id), timeout=RPC_TIMEOUT_S).job
        if j.state in states:
            return j
        time.sleep(0.02)
    return stub.GetJob(pb.GetJobRequest(job_id=job_id), timeout=RPC_TIMEOUT_S).job


def main():
    started = time.monotonic()
    work = tempfile.mkdtemp(prefix="wheelset-limits-")
    log = os.path.join(work, "server.log")
    proc, port = start_server([SERVER, "--store", os.path.join(work, "jobs.db"), "--listen", "127.0.0.1:0",
                               "--max-watchers", str(MAX_WATCHERS), "--max-job-seconds", "600"], log, STARTUP_TIMEOUT_S)
    address = f"127.0.0.1:{port}"
    stub = pb_grpc.WheelsetServiceStub(grpc.insecure_channel(address))
    try:
        info = stub.GetModelInfo(pb.GetModelInfoRequest(), timeout=RPC_TIMEOUT_S)
        check(info.limits.max_job_cpu_seconds == 600 and info.limits.max_call_cpu_seconds == 30,
              f"GetModelInfo reports the limits ({info.limits.max_job_cpu_seconds}, {info.limits.max_call_cpu_seconds})")

        # Over budget, refused before any work.
        r = subprocess.run([CLI, "forced", "--method", "time", "--duration", "1e5", "--pads", "elastic",
                            "--server", address], capture_output=True, text=True, timeout=RPC_TIMEOUT_S)
        check(r.returncode == 2 and "Over budget" in r.stderr and "duration_s" in r.stderr,
              f"forced --duration 1e5 --server: exit 2 naming the duration ({r.returncode}: {r.stderr.strip()[:200]})")
        details = expect_code(grpc.StatusCode.RESOURCE_EXHAUSTED, "StartForced of 1e5 s",
                              lambda: stub.StartForced(pb.StartForcedRequest(case=long_case(1e5),
                                                       outputs=["traction_force_rms_time_n"]), timeout=RPC_TIMEOUT_S))
        check("case.duration_s" in details, f"... naming case.duration_s ({details[:160]})")
        details = expect_code(grpc.StatusCode.RESOURCE_EXHAUSTED, "StartOptimisation with 2147483647 starts",
                              lambda: stub.StartOptimisation(pb.StartOptimisationRequest(starts=2147483647),
                                                             timeout=RPC_TIMEOUT_S))
        check("starts" in details, f"... naming starts ({details[:160]})")
        details = expect_code(grpc.StatusCode.RESOURCE_EXHAUSTED, "VerticalSpectra at df 0.005 Hz (a 40 MB reply)",
                              lambda: stub.VerticalSpectra(pb.AnalysisRequest(case=pb.AnalysisCase(line_spacing_hz=0.005)),
                                                           timeout=RPC_TIMEOUT_S))
        check("line_spacing_hz" in details and "job" in details, f"... naming the field and the job route ({details[:200]})")

        # A batch past its deadline stops computing.
        cases = [pb.AnalysisCase(guidance_stiffness_n_m=5e6 + 1e5 * k) for k in range(BATCH_CASES)]
        expect_code(grpc.StatusCode.DEADLINE_EXCEEDED, f"BatchEvaluate of {BATCH_CASES} time-domain cases, {BATCH_DEADLINE_S} s",
                    lambda: stub.BatchEvaluate(pb.BatchEvaluateRequest(cases=cases, outputs=["traction_force_rms_time_n"]),
                                               timeout=BATCH_DEADLINE_S))
        time.sleep(0.5)
        lines = rpc_lines(log, "BatchEvaluate")
        took = lines[-1]["duration_ms"] / 1000 if lines else float("inf")
        # The server sees either its deadline pass or the client give up at it (CANCELLED).
        check(lines and lines[-1]["code"] in ("DEADLINE_EXCEEDED", "CANCELLED") and
              took <= BATCH_DEADLINE_S + STOP_AFTER_DEADLINE_S + SCHEDULING_SLACK_S,
              f"... the server stopped computing {took - BATCH_DEADLINE_S:.3f} s after the deadline")

        # CancelJob stops a running time-domain job inside its integration.
        job = stub.StartForced(pb.StartForcedRequest(case=long_case(), outputs=["traction_force_rms_time_n"]),
                               timeout=RPC_TIMEOUT_S).job
        running = wait_state(stub, job.job_id, {pb.JOB_STATE_RUNNING}, RPC_TIMEOUT_S)
        check(running.state == pb.JOB_STATE_RUNNING, "the long forced job runs")
        time.sleep(0.3)  # inside its integration
        t0 = time.monotonic()
        after = stub.CancelJob(pb.CancelJobRequest(job_id=job.job_id), timeout=RPC_TIMEOUT_S).job
        took = time.monotonic() - t0
        check(after.state == pb.JOB_STATE_CANCELLED and took <= CANCEL_WITHIN_S + SCHEDULING_SLACK_S,
              f"CancelJob of a running time-domain job: CANCELLED in {took:.3f} s ({pb.JobState.Name(after.state)})")

        # WatchJob beyond --max-watchers.
        job = stub.StartForced(pb.StartForcedRequest(case=long_case(), outputs=["traction_force_rms_time_n"]),
                               timeout=RPC_TIMEOUT_S).job
        streams = [stub.WatchJob(pb.WatchJobRequest(job_id=job.job_id), timeout=RPC_TIMEOUT_S) for _ in range(MAX_WATCHERS)]
        for s in streams:
            next(s)  # each is streaming
        expect_code(grpc.StatusCode.RESOURCE_EXHAUSTED, f"a watch beyond --max-watchers {MAX_WATCHERS}",
                    lambda: next(stub.WatchJob(pb.WatchJobRequest(job_id=job.job_id), timeout=RPC_TIMEOUT_S)))
        for s in streams:
            s.cancel()
        stub.CancelJob(pb.CancelJobRequest(job_id=job.job_id), timeout=RPC_TIMEOUT_S)

        # SIGTERM with a long Evaluate in flight.
        outcome = {}

        def evaluate():
            try:
                stub.Evaluate(pb.EvaluateRequest(case=long_case(EVALUATE_DURATION_S), outputs=["traction_force_rms_time_n"]),
                              timeout=60)
                outcome["code"] = grpc.StatusCode.OK
            except grpc.RpcError as e:
                outcome["code"] = e.code()

        caller = threading.Thread(target=evaluate)
        caller.start()
        time.sleep(0.5)
        t0 = time.monotonic()
        proc.send_signal(signal.SIGTERM)
        proc.wait(timeout=SHUTDOWN_WITHIN_S + 10)
        took = time.monotonic() - t0
        caller.join(timeout=10)
        check(took <= SHUTDOWN_WITHIN_S + SCHEDULING_SLACK_S and proc.returncode == 0,
              f"SIGTERM with a long Evaluate in flight: exit {proc.returncode} in {took:.2f} s")
        check(outcome.get("code") == grpc.StatusCode.UNAVAILABLE,
              f"... the Evaluate answered UNAVAILABLE ({outcome.get('code')})")
    finally:
        if proc.poll() is None:
            proc.kill()

    # --queue 0: a job still runs on an idle worker.
    proc, port = start_server([SERVER, "--store", os.path.join(work, "q0.db"), "--listen", "127.0.0.1:0", "--queue", "0"],
                              log, STARTUP_TIMEOUT_S)
    try:
        stub = pb_grpc.WheelsetServiceStub(grpc.insecure_channel(f"127.0.0.1:{port}"))
        job = stub.StartForced(pb.StartForcedRequest(case=pb.AnalysisCase(), outputs=["traction_force_rms_time_n"]),
                               timeout=RPC_TIMEOUT_S).job
        done = wait_state(stub, job.job_id, {pb.JOB_STATE_SUCCEEDED, pb.JOB_STATE_FAILED}, RPC_TIMEOUT_S)
        check(done.state == pb.JOB_STATE_SUCCEEDED, f"--queue 0 runs a job on an idle worker ({pb.JobState.Name(done.state)})")
    finally:
        proc.send_signal(signal.SIGTERM)
        proc.wait(timeout=SHUTDOWN_WITHIN_S + 10)
    return finish(work, started, TEST_BUDGET_S)


if __name__ == "__main__":
    sys.exit(main())
