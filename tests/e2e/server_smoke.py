#!/usr/bin/python3
"""End-to-end smoke test of wheelset-server through the generated Python stubs.

usage: server_smoke.py WHEELSET_SERVER PYTHON_STUBS_DIR

Starts the server on a free loopback port with a fresh store and checks: health SERVING and
reflection listing the service; every RPC once (GetModelInfo, Evaluate answered again from
the evaluation cache, BatchEvaluate, StartStudy, StartOptimisation, StartForced, GetJob,
ListJobs paged and filtered, CancelJob, WatchJob including a resume, RerunJob); a short
optimisation (3 iterations, load lines 0.5 Hz apart) watched to completion with contiguous
sequence numbers and a better optimum than the reference; bad requests rejected with the right
codes (INVALID_ARGUMENT naming the field, NOT_FOUND, FAILED_PRECONDITION, RESOURCE_EXHAUSTED,
DEADLINE_EXCEEDED); then the server killed with SIGKILL mid-job and restarted on the same
store: no accepted job is lost, the running one is INTERRUPTED, the queued one runs, and the
interrupted one is re-run (then cancelled while running); SIGTERM stops it cleanly; --help and
a bad option; the removed --token refused; a server whose store has a user refuses a call
without its token or with a wrong one (UNAUTHENTICATED).
"""
import os
import signal
import subprocess
import sys
import tempfile
import time

SERVER, STUBS = sys.argv[1], sys.argv[2]
sys.path.insert(0, STUBS)

import grpc  # noqa: E402
from grpc_health.v1 import health_pb2, health_pb2_grpc  # noqa: E402
from grpc_reflection.v1alpha import reflection_pb2, reflection_pb2_grpc  # noqa: E402
from wheelset.v1 import wheelset_pb2 as pb  # noqa: E402
from wheelset.v1 import wheelset_pb2_grpc as pb_grpc  # noqa: E402

from rpc_checks import check, expect_code, finish, start_server  # noqa: E402

# Every timeout of this test, in seconds (the whole test stays well under a minute).
STARTUP_TIMEOUT_S = 10.0      # the server logs its port
RPC_TIMEOUT_S = 20.0          # deadline of a quick call
JOB_TIMEOUT_S = 30.0          # a watched job reaches its final state
# An idle connected client holds no call: the server exits at once (it waited the whole 5 s grace
# for the connection before), well under this.
IDLE_CLIENT_SHUTDOWN_MAX_S = 2.0
CANCEL_TIMEOUT_S = 15.0       # a cancelled running job stops (at the next chunk of study cases)
SHUTDOWN_TIMEOUT_S = 15.0     # SIGTERM to exit
TINY_DEADLINE_S = 0.001       # a deadline no time-domain evaluation can meet
# Relative agreement of a cached value with the computed one: the cache stores 17 digits.
CACHE_REL_TOL = 0.0
# The reference k_y given explicitly versus taken from the parameter set: the same double, the
# same model; only summation order could differ (it does not), so round-off at most.
SAME_CASE_REL_TOL = 1e-12
# The whole test, start to finish (the brief's bound).
TOTAL_BUDGET_S = 60.0
# The quick optimisation: the reference problem, lines 0.5 Hz apart, 3 Ipopt iterations.
QUICK = pb.AnalysisCase(line_spacing_hz=0.5)
OPT_ITERATIONS = 3

class Server:
    def __init__(self, store, log, extra=()):
        self.proc, self.port = start_server([SERVER, "--listen", "127.0.0.1:0", "--store", store,
                                             "--workers", "1", "--queue", "2", *extra], log, STARTUP_TIMEOUT_S)
        self.channel = grpc.insecure_channel(f"127.0.0.1:{self.port}")
        grpc.channel_ready_future(self.channel).result(timeout=STARTUP_TIMEOUT_S)
        self.stub = pb_grpc.WheelsetServiceStub(self.channel)

    def close_channel(self):
        self.channel.close()


def watch(stub, job_id, after=0, until_state=None):
    """Events of a job after `after` until the stream ends (or until one in `until_state`)."""
    events = []
    stream = stub.WatchJob(pb.WatchJobRequest(job_id=job_id, after_sequence=after), timeout=JOB_TIMEOUT_S)
    for e in stream:
        events.append(e)
        if until_state is not None and e.state == until_state:
            stream.cancel()
            break
    return events


def wait_for_event(stub, job_id, predicate):
    stream = stub.WatchJob(pb.WatchJobRequest(job_id=job_id), timeout=JOB_TIMEOUT_S)
    for e in stream:
        if predicate(e):
            stream.cancel()
            return e
    return None


def main():
    t0 = time.monotonic()
    work = tempfile.mkdtemp(prefix="wheelset_server_smoke_")
    store, log = os.path.join(work, "jobs.db"), os.path.join(work, "server.log")
    srv = Server(store, log)
    s = srv.stub

    # Health and reflection.
    health = health_pb2_grpc.HealthStub(srv.channel)
    for name in ("", "wheelset.v1.WheelsetService"):
        st = health.Check(health_pb2.HealthCheckRequest(service=name), timeout=RPC_TIMEOUT_S).status
        check(st == health_pb2.HealthCheckResponse.SERVING, f"health '{name}' SERVING")
    refl = reflection_pb2_grpc.ServerReflectionStub(srv.channel)
    names = []
    for r in refl.ServerReflectionInfo(iter([reflection_pb2.ServerReflectionRequest(list_services="")]),
                                       timeout=RPC_TIMEOUT_S):
        names += [x.name for x in r.list_services_response.service]
    check("wheelset.v1.WheelsetService" in names, f"reflection lists the service ({names})")

    # GetModelInfo.
    info = s.GetModelInfo(pb.GetModelInfoRequest(), timeout=RPC_TIMEOUT_S)
    outputs = {o.name for o in info.outputs}
    # 32 named outputs (case_evaluation.hpp), the coexistence margins the last three.
    check(info.model_version != "" and "coexistence_margin_guidance" in outputs and len(outputs) == 32,
          f"GetModelInfo: {info.model_version}, {len(outputs)} outputs")

    # Evaluate, then the same case again from the evaluation cache.
    req = pb.EvaluateRequest(case=QUICK, outputs=["traction_force_rms_n", "stability_margin_per_s"])
    first = s.Evaluate(req, timeout=RPC_TIMEOUT_S)
    again = s.Evaluate(req, timeout=RPC_TIMEOUT_S)
    check(not first.cached and again.cached, "Evaluate: computed, then answered from the store")
    check(all(abs(again.values[k] - v) <= CACHE_REL_TOL * abs(v) for k, v in first.values.items()),
          "Evaluate: cached values equal the computed ones")
    check(first.values["traction_force_rms_n"] > 0 and '"line_spacing_hz":0.5' in first.case_json,
          "Evaluate: values and the resolved case")

    # Bad requests.
    d = expect_code(grpc.StatusCode.INVALID_ARGUMENT, "Evaluate with line_spacing_hz < 0",
                    lambda: s.Evaluate(pb.EvaluateRequest(case=pb.AnalysisCase(line_spacing_hz=-1),
                                                          outputs=["traction_force_rms_n"]), timeout=RPC_TIMEOUT_S))
    check("case.line_spacing_hz = -1" in d, f"the message names field and value ({d})")
    d = expect_code(grpc.StatusCode.INVALID_ARGUMENT, "Evaluate with an unknown output",
                    lambda: s.Evaluate(pb.EvaluateRequest(case=QUICK, outputs=["nope"]), timeout=RPC_TIMEOUT_S))
    check("outputs[0] = 'nope'" in d, f"the message names the output ({d})")
    expect_code(grpc.StatusCode.INVALID_ARGUMENT, "Evaluate with NaN guidance stiffness",
                lambda: s.Evaluate(pb.EvaluateRequest(case=pb.AnalysisCase(guidance_stiffness_n_m=float("nan")),
                                                      outputs=["traction_force_rms_n"]), timeout=RPC_TIMEOUT_S))
    expect_code(grpc.StatusCode.DEADLINE_EXCEEDED, "Evaluate of a time-domain output with a 1 ms deadline",
                lambda: s.Evaluate(pb.EvaluateRequest(case=pb.AnalysisCase(seed=99),
                                                      outputs=["traction_force_rms_time_n"]), timeout=TINY_DEADLINE_S))
    expect_code(grpc.StatusCode.NOT_FOUND, "GetJob of an unknown id",
                lambda: s.GetJob(pb.GetJobRequest(job_id="job-0000000000000000"), timeout=RPC_TIMEOUT_S))
    expect_code(grpc.StatusCode.NOT_FOUND, "CancelJob of an unknown id",
                lambda: s.CancelJob(pb.CancelJobRequest(job_id="job-0000000000000000"), timeout=RPC_TIMEOUT_S))

    # BatchEvaluate, and a bad case named by its place.
    cases = [pb.AnalysisCase(line_spacing_hz=0.5, guidance_stiffness_n_m=k) for k in (1e7, 2e7, 3e7)]
    b = s.BatchEvaluate(pb.BatchEvaluateRequest(cases=cases, outputs=["traction_force_rms_n"]), timeout=RPC_TIMEOUT_S)
    check(len(b.results) == 3 and b.failed == 0 and all(r.ok for r in b.results), "BatchEvaluate: 3 cases")
    check(abs(b.results[1].values["traction_force_rms_n"] - first.values["traction_force_rms_n"]) <=
          SAME_CASE_REL_TOL * first.values["traction_force_rms_n"],
          "BatchEvaluate: the reference stiffness agrees with Evaluate")
    bad = [pb.AnalysisCase(), pb.AnalysisCase(elastic_modes=11)]
    d = expect_code(grpc.StatusCode.INVALID_ARGUMENT, "BatchEvaluate with a bad second case",
                    lambda: s.BatchEvaluate(pb.BatchEvaluateRequest(cases=bad, outputs=["traction_force_rms_n"]),
                                            timeout=RPC_TIMEOUT_S))
    check("cases[1].elastic_modes = 11" in d, f"the message names cases[1] ({d})")

    # A short optimisation, watched to completion.
    opt = s.StartOptimisation(pb.StartOptimisationRequest(reference_case_changes=QUICK, max_iterations=OPT_ITERATIONS,
                                                          time_recheck=False), timeout=RPC_TIMEOUT_S).job
    check(opt.state == pb.JOB_STATE_QUEUED and opt.kind == pb.JOB_KIND_OPTIMISATION, "StartOptimisation: queued")
    events = watch(s, opt.job_id)
    seqs = [e.sequence for e in events]
    check(seqs == list(range(1, len(seqs) + 1)), f"WatchJob: contiguous sequence numbers from 1 ({seqs})")
    check(events and events[-1].state == pb.JOB_STATE_SUCCEEDED, "optimisation: the stream ends SUCCEEDED")
    iters = [e for e in events if e.current_point]
    check(len(iters) >= OPT_ITERATIONS and all(len(e.best_point) == 3 for e in iters),
          f"optimisation: {len(iters)} progress events with the best point")
    done = [e.evaluations_done for e in iters]
    check(done == sorted(done) and done[-1] > 0, "optimisation: evaluations done increase")
    res = s.GetJob(pb.GetJobRequest(job_id=opt.job_id), timeout=RPC_TIMEOUT_S).job.result.optimisation
    check(res.iterations == OPT_ITERATIONS and res.optimum.objective < res.reference.objective,
          f"optimisation: {res.status}, optimum {res.optimum.objective:.1f} < reference {res.reference.objective:.1f} N")
    resumed = watch(s, opt.job_id, after=3)
    check([e.sequence for e in resumed] == seqs[3:], "WatchJob resumes after a sequence number")
    expect_code(grpc.StatusCode.FAILED_PRECONDITION, "CancelJob of a finished job",
                lambda: s.CancelJob(pb.CancelJobRequest(job_id=opt.job_id), timeout=RPC_TIMEOUT_S))

    # A small study.
    study_req = pb.StartStudyRequest(base_case=QUICK, outputs=["traction_force_rms_n"],
                                     variables=[pb.StudyVariable(name="guidance_stiffness_n_m", lower=1e7, upper=3e7, levels=2),
                                                pb.StudyVariable(name="coupling_damping_degree", lower=0.1, upper=0.2, levels=2)])
    study = s.StartStudy(study_req, timeout=RPC_TIMEOUT_S).job
    watch(s, study.job_id)
    sj = s.GetJob(pb.GetJobRequest(job_id=study.job_id), timeout=RPC_TIMEOUT_S).job
    check(sj.state == pb.JOB_STATE_SUCCEEDED and len(sj.result.study.rows) == 4 and sj.result.study.failed == 0,
          "StartStudy: a 2 x 2 grid")

    # A long job (time-domain study, one worker), two queued behind it, a third refused.
    long_req = pb.StartStudyRequest(base_case=pb.AnalysisCase(), outputs=["traction_force_rms_time_n"],
                                    variables=[pb.StudyVariable(name="guidance_stiffness_n_m", lower=1e7, upper=4e7,
                                                                levels=24)])
    long_job = s.StartStudy(long_req, timeout=RPC_TIMEOUT_S).job
    check(wait_for_event(s, long_job.job_id, lambda e: e.state == pb.JOB_STATE_RUNNING) is not None, "long job running")
    forced_req = pb.StartForcedRequest(case=pb.AnalysisCase(line_spacing_hz=0.5, duration_s=6, transient_s=2))
    f1 = s.StartForced(forced_req, timeout=RPC_TIMEOUT_S).job
    f2 = s.StartForced(forced_req, timeout=RPC_TIMEOUT_S).job
    expect_code(grpc.StatusCode.RESOURCE_EXHAUSTED, "StartForced with the queue full",
                lambda: s.StartForced(forced_req, timeout=RPC_TIMEOUT_S))
    c2 = s.CancelJob(pb.CancelJobRequest(job_id=f2.job_id), timeout=RPC_TIMEOUT_S).job
    check(c2.state == pb.JOB_STATE_CANCELLED, "CancelJob of a queued job: CANCELLED")
    expect_code(grpc.StatusCode.FAILED_PRECONDITION, "RerunJob of a running job",
                lambda: s.RerunJob(pb.RerunJobRequest(job_id=long_job.job_id), timeout=RPC_TIMEOUT_S))
    accepted = {opt.job_id, study.job_id, long_job.job_id, f1.job_id, f2.job_id}

    # SIGKILL mid-job (after the long job's first chunk of cases), then restart on the same store.
    check(wait_for_event(s, long_job.job_id, lambda e: e.evaluations_done > 0) is not None, "long job progressing")
    srv.close_channel()
    srv.proc.send_signal(signal.SIGKILL)
    srv.proc.wait(timeout=SHUTDOWN_TIMEOUT_S)
    srv = Server(store, log)
    s = srv.stub
    listed, token = [], ""
    while True:
        page = s.ListJobs(pb.ListJobsRequest(page_size=2, page_token=token), timeout=RPC_TIMEOUT_S)
        listed += page.jobs
        token = page.next_page_token
        if not token:
            break
    ids = {j.job_id for j in listed}
    check(ids == accepted, f"after SIGKILL and restart: every accepted job is there ({len(ids)} of {len(accepted)})")
    lj = s.GetJob(pb.GetJobRequest(job_id=long_job.job_id), timeout=RPC_TIMEOUT_S).job
    check(lj.state == pb.JOB_STATE_INTERRUPTED, f"the running job is INTERRUPTED ({pb.JobState.Name(lj.state)})")
    watch(s, f1.job_id)
    f1j = s.GetJob(pb.GetJobRequest(job_id=f1.job_id), timeout=RPC_TIMEOUT_S).job
    check(f1j.state == pb.JOB_STATE_SUCCEEDED and f1j.result.forced.values["traction_force_rms_time_n"] > 0,
          "the queued job ran after the restart (StartForced)")
    interrupted = s.ListJobs(pb.ListJobsRequest(state=pb.JOB_STATE_INTERRUPTED), timeout=RPC_TIMEOUT_S).jobs
    check([j.job_id for j in interrupted] == [long_job.job_id], "ListJobs filtered by state INTERRUPTED")

    # The interrupted job re-run, then cancelled while it runs.
    rerun = s.RerunJob(pb.RerunJobRequest(job_id=long_job.job_id), timeout=RPC_TIMEOUT_S).job
    check(rerun.rerun_of == long_job.job_id and rerun.request == lj.request, "RerunJob: the stored request again")
    check(wait_for_event(s, rerun.job_id, lambda e: e.state == pb.JOB_STATE_RUNNING) is not None, "re-run running")
    s.CancelJob(pb.CancelJobRequest(job_id=rerun.job_id), timeout=RPC_TIMEOUT_S)
    end = time.monotonic() + CANCEL_TIMEOUT_S
    state = None
    while time.monotonic() < end:
        state = s.GetJob(pb.GetJobRequest(job_id=rerun.job_id), timeout=RPC_TIMEOUT_S).job.state
        if state != pb.JOB_STATE_RUNNING:
            break
        time.sleep(0.1)
    check(state == pb.JOB_STATE_CANCELLED, f"CancelJob of a running job: CANCELLED ({pb.JobState.Name(state)})")

    # SIGTERM: a clean exit.
    srv.close_channel()
    srv.proc.send_signal(signal.SIGTERM)
    rc = srv.proc.wait(timeout=SHUTDOWN_TIMEOUT_S)
    check(rc == 0, f"SIGTERM: exit status 0 ({rc})")
    # Command line: --help, a bad option; a user's token.
    h = subprocess.run([SERVER, "--help"], capture_output=True, text=True, timeout=SHUTDOWN_TIMEOUT_S)
    check(h.returncode == 0 and "--store FILE" in h.stdout, "--help: usage, exit 0")
    h = subprocess.run([SERVER, "--store", store, "--workers", "0"], capture_output=True, text=True,
                       timeout=SHUTDOWN_TIMEOUT_S)
    check(h.returncode == 2 and "--workers" in h.stderr, "--workers 0: exit 2 naming the option")
    h = subprocess.run([SERVER, "--store", store, "--token", "t"], capture_output=True, text=True,
                       timeout=SHUTDOWN_TIMEOUT_S)
    check(h.returncode == 2 and "--token" in h.stderr, "--token (removed: tokens are users'): exit 2")
    token_store, token_file = os.path.join(work, "token.db"), os.path.join(work, "smoke.token")
    add = subprocess.run([SERVER, "users", "add", "smoke", "--role", "viewer", "--store", token_store,
                          "--token-out", token_file], capture_output=True, text=True, timeout=SHUTDOWN_TIMEOUT_S)
    check(add.returncode == 0, f"users add: exit 0 ({add.stderr.strip()})")
    token = open(token_file).read().strip()
    tsrv = Server(token_store, log)
    expect_code(grpc.StatusCode.UNAUTHENTICATED, "a user's server: a call without a token",
                lambda: tsrv.stub.GetModelInfo(pb.GetModelInfoRequest(), timeout=RPC_TIMEOUT_S))
    ok = tsrv.stub.GetModelInfo(pb.GetModelInfoRequest(), timeout=RPC_TIMEOUT_S,
                                metadata=(("authorization", "Bearer " + token),))
    check(ok.model_version == info.model_version, "a call with 'authorization: Bearer <token>'")
    for wrong in (token[:-1], token + "x", token[:-1] + "X"):  # a prefix, an extension, one byte off
        expect_code(grpc.StatusCode.UNAUTHENTICATED, f"the wrong token {wrong!r}",
                    lambda: tsrv.stub.GetModelInfo(pb.GetModelInfoRequest(), timeout=RPC_TIMEOUT_S,
                                                   metadata=(("authorization", "Bearer " + wrong),)))
    # The channel stays open and idle: SIGTERM must not wait out the 5 s grace for it.
    t0 = time.monotonic()
    tsrv.proc.send_signal(signal.SIGTERM)
    check(tsrv.proc.wait(timeout=SHUTDOWN_TIMEOUT_S) == 0, "token server: SIGTERM exit 0")
    idle_exit_s = time.monotonic() - t0
    check(idle_exit_s < IDLE_CLIENT_SHUTDOWN_MAX_S, f"SIGTERM with an idle client connected: exit in {idle_exit_s:.2f} s")
    tsrv.close_channel()

    rpc_lines = [ln for ln in open(log).read().splitlines() if '"event":"rpc"' in ln]
    check(len(rpc_lines) > 20, f"one JSON log line per RPC ({len(rpc_lines)})")
    return finish(work, t0, TOTAL_BUDGET_S)


if __name__ == "__main__":
    sys.exit(main())
