#!/usr/bin/python3
"""Jobs in worker processes, end to end (server/README.md, Jobs).

usage: server_workers.py WHEELSET_SERVER PYTHON_STUBS_DIR

Checks: the workers sit next to the server and keep Ipopt and Ceres apart (ldd); two
optimisations run at once (both RUNNING together, in two worker processes) and reach the optimum
of one alone, bit for bit; CancelJob of a running study keeps the rows done so far; a worker that
crashes (the test hook WHEELSET_WORKER_TEST_HOOK=abort) fails its job naming the signal while the
server keeps answering; a worker over its memory limit (hook "allocate") fails its job "out of
memory"; SIGKILL of the server leaves no worker behind.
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
from wheelset.v1 import wheelset_pb2 as pb  # noqa: E402
from wheelset.v1 import wheelset_pb2_grpc as pb_grpc  # noqa: E402

from rpc_checks import check, finish, start_server  # noqa: E402

STARTUP_TIMEOUT_S = 10.0  # the server logs its port
RPC_TIMEOUT_S = 20.0      # a quick call
JOB_TIMEOUT_S = 60.0      # a job reaches its final state (two optimisations share 2 cores)
POLL_S = 0.02             # GetJob polling while waiting for a state
WORKER_GONE_S = 3.0       # a worker follows its killed server (PR_SET_PDEATHSIG: at once)
TOTAL_BUDGET_S = 120.0    # the whole test
# An optimisation long enough to be seen running twice at once: the reference problem on lines
# 0.5 Hz apart (as server_smoke.py), at most 20 Ipopt iterations from each of 3 starts (about a
# second on one core), no time-domain re-check.
OPT_ITERATIONS = 20
OPT_STARTS = 3
# A linearised study far longer than the test (stopped by its cancel).
LONG_STUDY_LEVELS = 20000

WORKERS = {"wheelset-job-worker": ("libcholmod", "libipopt"),          # Ceres's side: no Ipopt
           "wheelset-optimise-worker": ("libipopt", "libcholmod")}     # Ipopt's side: no SuiteSparse
FORBIDDEN_TOO = {"wheelset-optimise-worker": ("libspqr",)}


class Server:
    def __init__(self, store, log, env_extra=None, extra=()):
        env = dict(os.environ, **(env_extra or {}))
        saved = os.environ.copy()
        os.environ.clear()
        os.environ.update(env)  # start_server inherits this process's environment
        try:
            self.proc, self.port = start_server([SERVER, "--listen", "127.0.0.1:0", "--store", store, *extra],
                                                log, STARTUP_TIMEOUT_S)
        finally:
            os.environ.clear()
            os.environ.update(saved)
        self.channel = grpc.insecure_channel(f"127.0.0.1:{self.port}")
        grpc.channel_ready_future(self.channel).result(timeout=STARTUP_TIMEOUT_S)
        self.stub = pb_grpc.WheelsetServiceStub(self.channel)

    def stop(self):
        self.channel.close()
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
            self.proc.wait(timeout=30)


def optimisation():
    return pb.StartOptimisationRequest(reference_case_changes=pb.AnalysisCase(line_spacing_hz=0.5),
                                       max_iterations=OPT_ITERATIONS, starts=OPT_STARTS, time_recheck=False)


def long_study():
    return pb.StartStudyRequest(outputs=["traction_force_rms_n"],
                                variables=[pb.StudyVariable(name="guidance_stiffness_n_m", lower=1e7, upper=4e7,
                                                            levels=LONG_STUDY_LEVELS)])


def short_forced():
    return pb.StartForcedRequest(case=pb.AnalysisCase(line_spacing_hz=0.5, duration_s=3, transient_s=1))


def wait_state(stub, job_id, states, timeout_s=JOB_TIMEOUT_S):
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        j = stub.GetJob(pb.GetJobRequest(job_id=job_id), timeout=RPC_TIMEOUT_S).job
        if j.state in states:
            return j
        time.sleep(POLL_S)
    return stub.GetJob(pb.GetJobRequest(job_id=job_id), timeout=RPC_TIMEOUT_S).job


FINAL = (pb.JOB_STATE_SUCCEEDED, pb.JOB_STATE_FAILED, pb.JOB_STATE_CANCELLED, pb.JOB_STATE_INTERRUPTED)


def children(pid):
    """The pids whose parent is `pid` (from /proc)."""
    out = []
    for d in os.listdir("/proc"):
        if d.isdigit():
            try:
                with open(f"/proc/{d}/stat") as f:
                    fields = f.read().rsplit(")", 1)[1].split()
                if int(fields[1]) == pid:
                    out.append(int(d))
            except (OSError, IndexError, ValueError):
                pass
    return out


def alive(pid):
    """Running (a zombie left unreaped by a container's init counts as gone)."""
    try:
        with open(f"/proc/{pid}/stat") as f:
            return f.read().rsplit(")", 1)[1].split()[0] != "Z"
    except OSError:
        return False


def check_libraries():
    here = os.path.dirname(os.path.abspath(SERVER))
    for worker, (needed, forbidden) in WORKERS.items():
        path = os.path.join(here, worker)
        ldd = subprocess.run(["ldd", path], capture_output=True, text=True).stdout if os.path.exists(path) else ""
        names = [line.split()[0] for line in ldd.splitlines() if line.strip()]
        bad = [n for n in names if any(n.startswith(f) for f in (forbidden,) + FORBIDDEN_TOO.get(worker, ()))]
        check(any(n.startswith(needed) for n in names) and not bad,
              f"ldd {worker}: links {needed}, not {forbidden} ({bad or 'none of them'})")


def two_optimisations(work):
    srv = Server(os.path.join(work, "opt.db"), os.path.join(work, "opt.log"), extra=("--workers", "2", "--threads", "1"))
    s = srv.stub
    alone = s.StartOptimisation(optimisation(), timeout=RPC_TIMEOUT_S).job
    alone = wait_state(s, alone.job_id, FINAL)
    check(alone.state == pb.JOB_STATE_SUCCEEDED, f"one optimisation alone: {pb.JobState.Name(alone.state)} {alone.error_message}")
    t0 = time.monotonic()
    ids = [s.StartOptimisation(optimisation(), timeout=RPC_TIMEOUT_S).job.job_id for _ in range(2)]
    together, worker_pids = False, set()
    deadline = time.monotonic() + JOB_TIMEOUT_S
    while time.monotonic() < deadline:
        states = [s.GetJob(pb.GetJobRequest(job_id=i), timeout=RPC_TIMEOUT_S).job.state for i in ids]
        if all(st == pb.JOB_STATE_RUNNING for st in states):
            together = True
            worker_pids.update(children(srv.proc.pid))
        if all(st in FINAL for st in states):
            break
        time.sleep(POLL_S)
    took = time.monotonic() - t0
    check(together and len(worker_pids) >= 2,
          f"two optimisations RUNNING at once, in {len(worker_pids)} worker processes ({took:.1f} s for both)")
    ref = alone.result.optimisation.optimum
    for i in ids:
        j = s.GetJob(pb.GetJobRequest(job_id=i), timeout=RPC_TIMEOUT_S).job
        o = j.result.optimisation.optimum
        check(j.state == pb.JOB_STATE_SUCCEEDED and o.objective == ref.objective and dict(o.variables) == dict(ref.variables),
              f"... {i}: {pb.JobState.Name(j.state)}, optimum {o.objective!r} == alone {ref.objective!r}, same point")
    srv.stop()


def cancelled_study_keeps_rows(work):
    srv = Server(os.path.join(work, "study.db"), os.path.join(work, "study.log"), extra=("--threads", "1"))
    s = srv.stub
    job = s.StartStudy(long_study(), timeout=RPC_TIMEOUT_S).job
    done = 0
    for e in s.WatchJob(pb.WatchJobRequest(job_id=job.job_id), timeout=JOB_TIMEOUT_S):
        if e.evaluations_done > 0:
            done = e.evaluations_done
            break
    t0 = time.monotonic()
    c = s.CancelJob(pb.CancelJobRequest(job_id=job.job_id), timeout=RPC_TIMEOUT_S).job
    took = time.monotonic() - t0
    j = wait_state(s, job.job_id, FINAL)
    rows = j.result.study.rows
    check(j.state == pb.JOB_STATE_CANCELLED and done <= len(rows) < LONG_STUDY_LEVELS and all(r.result.ok for r in rows),
          f"CancelJob of a running study: {pb.JobState.Name(j.state)} in {took:.2f} s "
          f"(answered {pb.JobState.Name(c.state)}), {len(rows)} rows kept of {LONG_STUDY_LEVELS}")
    # The rows computed went to the cache: the same study's first rows are now `cached`.
    again = s.StartStudy(pb.StartStudyRequest(outputs=["traction_force_rms_n"],
                                              variables=[pb.StudyVariable(name="guidance_stiffness_n_m", lower=1e7,
                                                                          upper=4e7, levels=LONG_STUDY_LEVELS)]),
                         timeout=RPC_TIMEOUT_S).job
    first = None
    for e in s.WatchJob(pb.WatchJobRequest(job_id=again.job_id), timeout=JOB_TIMEOUT_S):
        if e.evaluations_done > 0:
            first = e
            break
    s.CancelJob(pb.CancelJobRequest(job_id=again.job_id), timeout=RPC_TIMEOUT_S)
    rerun = wait_state(s, again.job_id, FINAL).result.study.rows
    same = [a.result.values == b.result.values for a, b in zip(rows, rerun)]
    check(first is not None and len(rerun) > 0 and all(r.result.cached for r in rerun[:len(rows)]) and all(same),
          f"... the same study again: its first {min(len(rows), len(rerun))} rows cached, values equal")
    # SIGKILL of the server with a job running: its worker dies with it.
    long = s.StartStudy(long_study(), timeout=RPC_TIMEOUT_S).job
    wait_state(s, long.job_id, (pb.JOB_STATE_RUNNING,))
    pids = []
    deadline = time.monotonic() + RPC_TIMEOUT_S
    while not pids and time.monotonic() < deadline:
        pids = children(srv.proc.pid)
        time.sleep(POLL_S)
    srv.channel.close()
    srv.proc.kill()
    srv.proc.wait()
    deadline = time.monotonic() + WORKER_GONE_S
    while any(alive(p) for p in pids) and time.monotonic() < deadline:
        time.sleep(POLL_S)
    check(pids and not any(alive(p) for p in pids), f"SIGKILL of the server: its worker {pids} is gone")


def failing_workers(work):
    for hook, expected in (("abort", "was killed by signal 6"), ("allocate", "out of memory: the job needed more than its limit of")):
        srv = Server(os.path.join(work, f"{hook}.db"), os.path.join(work, f"{hook}.log"),
                     env_extra={"WHEELSET_WORKER_TEST_HOOK": hook})
        s = srv.stub
        j = s.StartForced(short_forced(), timeout=RPC_TIMEOUT_S).job
        j = wait_state(s, j.job_id, FINAL)
        check(j.state == pb.JOB_STATE_FAILED and expected in j.error_message,
              f"test hook '{hook}': {pb.JobState.Name(j.state)}, '{j.error_message}'")
        info = s.GetModelInfo(pb.GetModelInfoRequest(), timeout=RPC_TIMEOUT_S)
        ev = s.Evaluate(pb.EvaluateRequest(case=pb.AnalysisCase(), outputs=["traction_force_rms_n"]), timeout=RPC_TIMEOUT_S)
        again = wait_state(s, s.StartForced(short_forced(), timeout=RPC_TIMEOUT_S).job.job_id, FINAL)
        check(srv.proc.poll() is None and info.model_version and ev.values and again.state == pb.JOB_STATE_FAILED,
              f"... the server keeps serving (GetModelInfo, Evaluate, the next job {pb.JobState.Name(again.state)})")
        srv.stop()


def main():
    started = time.monotonic()
    work = tempfile.mkdtemp(prefix="wheelset_workers_")
    check_libraries()
    two_optimisations(work)
    cancelled_study_keeps_rows(work)
    failing_workers(work)
    return finish(work, started, TOTAL_BUDGET_S)


if __name__ == "__main__":
    sys.exit(main())
