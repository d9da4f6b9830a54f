#!/usr/bin/python3
"""Load check of wheelset-server (issue 9): concurrent clients on loopback issuing quick RPCs
while a job runs. A bounded run, not a test.

Starts the server on a free loopback port with a fresh store (--workers 1 --queue 2), starts a
long job (a time-domain study, or a many-start optimisation), fills the job queue to show that
RESOURCE_EXHAUSTED comes as intended (and goes once a queued job is cancelled), then runs
--clients threads, each on its own channel and TCP connection, for --duration seconds, each
issuing a random mix of Evaluate (a new guidance stiffness every call, or one of a few cases
already in the evaluation cache), GetModelInfo, health Check, GetJob and ListJobs. Reports
calls, throughput, client-side p50/p90/p99/max latency and the server's own handler time (from
its JSON log) per RPC, status codes, CPU used by client and server, and the machine. Exit 1 on
any status other than OK in the mix, an unexpected answer from the queue probe, a job that did
not run throughout, or an unclean SIGTERM exit.
"""
import argparse
import collections
import itertools
import json
import os
import random
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
QUEUE = 2               # the server's --queue: jobs waiting behind the running one
RPC_TIMEOUT_S = 30.0    # generous: 50 clients share 2 cores with a job
STARTUP_TIMEOUT_S = 10.0
STOP_TIMEOUT_S = 30.0   # a cancelled job or SIGTERM to take effect (a study stops after its chunk of cases)
OUTPUTS = ["traction_force_rms_n", "stability_margin_per_s"]  # linearised: milliseconds per case
K_Y = 2.0e7             # guidance stiffness, N/m, near the reference; varied per call
CACHED_CASES = 16       # evaluated once before the load, then answered from the store
# The mix, relative weights per call.
MIX = {"Evaluate": 3, "Evaluate (cached)": 2, "GetModelInfo": 1, "Health.Check": 2, "GetJob": 1, "ListJobs": 1}


def parse_args():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--server", default=os.path.join(ROOT, "build/server/wheelset-server"),
                   help="wheelset-server binary (copied to a temporary directory before it runs)")
    p.add_argument("--stubs", default=os.path.join(ROOT, "build/proto/python"), help="generated Python stubs")
    p.add_argument("--clients", type=int, default=50, help="concurrent clients (threads, one channel each)")
    p.add_argument("--duration", type=float, default=20.0, help="seconds of load")
    p.add_argument("--job", choices=("study", "optimisation"), default="study",
                   help="the job running meanwhile: time-domain study or linearised many-start optimisation")
    p.add_argument("--json", action="store_true", help="print the result as JSON")
    return p.parse_args()


args = parse_args()
sys.path.insert(0, args.stubs)
import grpc  # noqa: E402
from grpc_health.v1 import health_pb2, health_pb2_grpc  # noqa: E402
from wheelset.v1 import wheelset_pb2 as pb  # noqa: E402
from wheelset.v1 import wheelset_pb2_grpc as pb_grpc  # noqa: E402

ACTIVE = (pb.JOB_STATE_QUEUED, pb.JOB_STATE_RUNNING)
problems = []


def log(msg):
    print(msg, file=sys.stderr, flush=True)


def channel(port):
    # A local subchannel pool: else gRPC shares one TCP connection among equal channels.
    return grpc.insecure_channel(f"127.0.0.1:{port}", options=[("grpc.use_local_subchannel_pool", 1)])


def machine():
    model = next((ln.split(":", 1)[1].strip() for ln in open("/proc/cpuinfo") if ln.startswith("model name")), "?")
    return {"nproc": len(os.sched_getaffinity(0)), "cpu_model": model, "loadavg_before": [round(x, 2) for x in os.getloadavg()]}


def cpu_seconds(pid):
    fields = open(f"/proc/{pid}/stat").read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")  # utime + stime


def machine_busy_seconds():
    """CPU seconds the whole machine has been busy (every process: shows how shared the run was)."""
    ticks = [int(x) for x in open("/proc/stat").readline().split()[1:]]
    return (sum(ticks) - ticks[3] - ticks[4]) / os.sysconf("SC_CLK_TCK")  # minus idle and iowait


def threads(pid):
    return next(int(ln.split()[1]) for ln in open(f"/proc/{pid}/status") if ln.startswith("Threads:"))


def start_server(work):
    binary = os.path.join(work, "wheelset-server")  # a copy: others' rebuilds do not disturb the run
    with open(args.server, "rb") as src, open(binary, "wb") as dst:
        dst.write(src.read())
    os.chmod(binary, 0o755)
    log_path = os.path.join(work, "server.log")
    proc = subprocess.Popen([binary, "--listen", "127.0.0.1:0", "--store", os.path.join(work, "jobs.db"),
                             "--workers", "1", "--queue", str(QUEUE)],
                            stdout=subprocess.DEVNULL, stderr=open(log_path, "wb"))
    deadline = time.monotonic() + STARTUP_TIMEOUT_S
    while time.monotonic() < deadline and proc.poll() is None:
        for line in open(log_path).read().splitlines():
            if line.startswith("{") and json.loads(line).get("event") == "listening":
                return proc, json.loads(line)["port"], log_path
        time.sleep(0.05)
    sys.exit(f"the server did not start: {open(log_path).read()[-2000:]}")


def long_job(stub):
    if args.job == "study":  # 0.1-0.2 s per case and core: lasts far beyond the check; cancelled at the end
        req = pb.StartStudyRequest(outputs=["traction_force_rms_time_n"], variables=[
            pb.StudyVariable(name="guidance_stiffness_n_m", lower=1e7, upper=4e7, levels=10000)])
        job = stub.StartStudy(req, timeout=RPC_TIMEOUT_S).job
    else:
        req = pb.StartOptimisationRequest(starts=1000, max_iterations=100, time_recheck=False)
        job = stub.StartOptimisation(req, timeout=RPC_TIMEOUT_S).job
    deadline = time.monotonic() + STARTUP_TIMEOUT_S
    while stub.GetJob(pb.GetJobRequest(job_id=job.job_id), timeout=RPC_TIMEOUT_S).job.state != pb.JOB_STATE_RUNNING:
        if time.monotonic() > deadline:
            sys.exit("the long job did not start running")
        time.sleep(0.05)
    return job.job_id


def probe_queue(stub):
    """Fills the queue behind the running job: QUEUE accepted, then RESOURCE_EXHAUSTED; a cancelled
    queued job frees its place again."""
    tiny = pb.StartStudyRequest(outputs=OUTPUTS, variables=[pb.StudyVariable(name="guidance_stiffness_n_m",
                                                                             lower=K_Y, upper=K_Y, levels=1)])
    codes, queued = collections.Counter(), []

    def submit():
        try:
            queued.append(stub.StartStudy(tiny, timeout=RPC_TIMEOUT_S).job.job_id)
            return "OK"
        except grpc.RpcError as e:
            return e.code().name

    for _ in range(QUEUE + 3):
        codes[submit()] += 1
    if codes != {"OK": QUEUE, "RESOURCE_EXHAUSTED": 3}:
        problems.append(f"queue probe: {dict(codes)}, expected {QUEUE} OK and 3 RESOURCE_EXHAUSTED")
    stub.CancelJob(pb.CancelJobRequest(job_id=queued.pop(0)), timeout=RPC_TIMEOUT_S)
    after_cancel = submit()
    if after_cancel != "OK":
        problems.append(f"queue probe: a submission after cancelling a queued job got {after_cancel}, expected OK")
    return {"codes": dict(codes), "after_cancelling_one": after_cancel}, queued


def cached_k(i):
    return K_Y * (0.9 + 0.01 * i)


class Client(threading.Thread):
    ids = itertools.count(1)  # unique guidance stiffness per computed Evaluate, across clients

    def __init__(self, n, port, job_id, ready, stop):
        super().__init__(daemon=True)
        self.rng, self.port, self.job_id, self.ready, self.stop = random.Random(n), port, job_id, ready, stop
        self.latency = collections.defaultdict(list)   # rpc -> seconds
        self.codes = collections.Counter()              # (rpc, code) -> calls
        self.calls = self.errors = 0

    def call(self, rpc, stub, health):
        """One call; returns the name it is reported under (Evaluate by the answer's cached flag)."""
        if rpc.startswith("Evaluate"):
            k = K_Y * (1 + 1e-7 * next(self.ids)) if rpc == "Evaluate" else cached_k(self.rng.randrange(CACHED_CASES))
            r = stub.Evaluate(pb.EvaluateRequest(case=pb.AnalysisCase(guidance_stiffness_n_m=k), outputs=OUTPUTS),
                              timeout=RPC_TIMEOUT_S)
            return "Evaluate (cached)" if r.cached else "Evaluate (computed)"
        if rpc == "GetModelInfo":
            stub.GetModelInfo(pb.GetModelInfoRequest(), timeout=RPC_TIMEOUT_S)
        elif rpc == "Health.Check":
            r = health.Check(health_pb2.HealthCheckRequest(service="wheelset.v1.WheelsetService"), timeout=RPC_TIMEOUT_S)
            if r.status != health_pb2.HealthCheckResponse.SERVING:
                raise RuntimeError(health_pb2.HealthCheckResponse.ServingStatus.Name(r.status))
        elif rpc == "GetJob":
            stub.GetJob(pb.GetJobRequest(job_id=self.job_id), timeout=RPC_TIMEOUT_S)
        else:
            stub.ListJobs(pb.ListJobsRequest(page_size=20), timeout=RPC_TIMEOUT_S)
        return rpc

    def run(self):
        ch = channel(self.port)
        stub, health = pb_grpc.WheelsetServiceStub(ch), health_pb2_grpc.HealthStub(ch)
        grpc.channel_ready_future(ch).result(timeout=STARTUP_TIMEOUT_S)
        self.ready.wait()  # every client connected before the clock starts
        names, weights = list(MIX), list(MIX.values())
        while not self.stop.is_set():
            rpc = self.rng.choices(names, weights)[0]
            t0 = time.perf_counter()
            try:
                name, code = self.call(rpc, stub, health), "OK"
            except grpc.RpcError as e:
                name, code = rpc, e.code().name
            except RuntimeError as e:
                name, code = rpc, str(e)
            self.latency[name].append(time.perf_counter() - t0)
            self.codes[(name, code)] += 1
            self.calls += 1
            self.errors += code != "OK"
        ch.close()


def percentile(sorted_values, q):
    return sorted_values[min(len(sorted_values) - 1, int(q * len(sorted_values)))]  # nearest rank


def stats(seconds, window_s):
    s = sorted(seconds)
    row = {"calls": len(s), "per_s": len(s) / window_s}
    for q in (0.5, 0.9, 0.99):
        row[f"p{round(q * 100)}_ms"] = 1e3 * percentile(s, q)
    row["max_ms"] = 1e3 * s[-1]
    return row


def server_durations(log_path, t0_ms, t1_ms):
    """The server's handler time per RPC (its JSON log; the built-in health service logs nothing),
    within the load window."""
    out = collections.defaultdict(list)
    for line in open(log_path):
        r = json.loads(line) if line.startswith('{"') and line.endswith("}\n") else {}
        if r.get("event") == "rpc" and t0_ms <= r["ts_unix_ms"] <= t1_ms:
            name = r["rpc"] if r["rpc"] != "Evaluate" else "Evaluate (cached)" if r.get("cached") else "Evaluate (computed)"
            out[name].append(r["duration_ms"] / 1e3)
    return out


def stop_all(ch, proc, job_id, queued):
    """Cancels the queued probe jobs, then the running one (else a queued one would start), then
    SIGTERM (the channel closed first: an idle open connection holds the server for its 5 s grace)."""
    stub = pb_grpc.WheelsetServiceStub(ch)
    for j in queued:
        stub.CancelJob(pb.CancelJobRequest(job_id=j), timeout=RPC_TIMEOUT_S)
    t0 = time.monotonic()
    stub.CancelJob(pb.CancelJobRequest(job_id=job_id), timeout=RPC_TIMEOUT_S)
    while (state := stub.GetJob(pb.GetJobRequest(job_id=job_id), timeout=RPC_TIMEOUT_S).job.state) in ACTIVE:
        if time.monotonic() - t0 > STOP_TIMEOUT_S:
            break
        time.sleep(0.05)
    cancel_s = time.monotonic() - t0
    if state != pb.JOB_STATE_CANCELLED:
        problems.append(f"the cancelled job is {pb.JobState.Name(state)}")
    ch.close()
    t0 = time.monotonic()
    proc.send_signal(signal.SIGTERM)
    try:
        rc = proc.wait(timeout=STOP_TIMEOUT_S)
    except subprocess.TimeoutExpired:
        proc.kill()
        rc = "killed after SIGTERM timeout"
    if rc != 0:
        problems.append(f"SIGTERM: exit status {rc}")
    return {"job_cancel_s": round(cancel_s, 2), "exit_status": rc, "exit_s": round(time.monotonic() - t0, 2)}


def report_text(r):
    m = r["machine"]
    print(f"machine: {m['nproc']} cores, {m['cpu_model']}; load average before {m['loadavg_before']}, "
          f"after {m['loadavg_after']}")
    print(f"{r['clients']} clients for {r['window_s']:.1f} s while a {r['job']} job ran "
          f"(server --workers 1 --queue {QUEUE}); {r['total']['calls']} calls, {r['total']['per_s']:.0f} calls/s; "
          f"CPU used: client {r['cpu_cores']['client']:.2f} cores, server {r['cpu_cores']['server']:.2f} cores, "
          f"whole machine {r['cpu_cores']['machine']:.2f} cores; "
          f"server threads up to {r['server_threads_peak']}")
    print(f"queue probe: {r['probe']['codes']}; after cancelling a queued job: {r['probe']['after_cancelling_one']}")
    print("\n| RPC | calls | calls/s | p50 ms | p90 ms | p99 ms | max ms | server p50 ms | server p99 ms |")
    print("|---|---|---|---|---|---|---|---|---|")
    for name, s in sorted(r["rpcs"].items()) + [("all", r["total"])]:
        srv = " | ".join(f"{s[k]:.2f}" if k in s else "—" for k in ("server_p50_ms", "server_p99_ms"))
        print(f"| {name} | {s['calls']} | {s['per_s']:.1f} | {s['p50_ms']:.2f} | {s['p90_ms']:.2f} | "
              f"{s['p99_ms']:.2f} | {s['max_ms']:.1f} | {srv} |")
    print(f"\nstatus codes: {r['codes']}")
    print(f"stop: {r['stop']}")
    print("OK" if not r["problems"] else "FAILED: " + "; ".join(r["problems"]))


def main():
    info = machine()
    work = tempfile.mkdtemp(prefix="wheelset_load_check_")
    proc, port, log_path = start_server(work)
    ch = channel(port)
    stub = pb_grpc.WheelsetServiceStub(ch)
    job_id = long_job(stub)
    probe, queued = probe_queue(stub)
    for i in range(CACHED_CASES):  # warm the cached cases
        stub.Evaluate(pb.EvaluateRequest(case=pb.AnalysisCase(guidance_stiffness_n_m=cached_k(i)),
                                         outputs=OUTPUTS), timeout=RPC_TIMEOUT_S)

    stop, ready = threading.Event(), threading.Barrier(args.clients + 1)
    clients = [Client(n, port, job_id, ready, stop) for n in range(args.clients)]
    for c in clients:
        c.start()
    ready.wait()
    cpu0, srv0, all0 = os.times(), cpu_seconds(proc.pid), machine_busy_seconds()
    t0, t0_ms = time.monotonic(), time.time() * 1e3
    next_report, peak_threads = t0 + 2, 0
    while (now := time.monotonic()) < t0 + args.duration:
        time.sleep(min(0.1, t0 + args.duration - now))
        peak_threads = max(peak_threads, threads(proc.pid))  # the sync server grows a thread per busy call
        if time.monotonic() >= next_report:
            next_report += 2
            calls, errors = sum(c.calls for c in clients), sum(c.errors for c in clients)
            log(f"[{time.monotonic() - t0:5.1f} s] {calls} calls ({calls / (time.monotonic() - t0):.0f}/s), {errors} errors")
    stop.set()
    for c in clients:
        c.join()
    window = time.monotonic() - t0
    cpu1, srv1, all1, t1_ms = os.times(), cpu_seconds(proc.pid), machine_busy_seconds(), time.time() * 1e3
    job = stub.GetJob(pb.GetJobRequest(job_id=job_id), timeout=RPC_TIMEOUT_S).job
    if job.state != pb.JOB_STATE_RUNNING:
        problems.append(f"the long job was {pb.JobState.Name(job.state)} at the end of the load, not RUNNING")

    latency, codes = collections.defaultdict(list), collections.Counter()
    for c in clients:
        for k, v in c.latency.items():
            latency[k] += v
        codes.update(c.codes)
    bad = {f"{k[0]}: {k[1]}": n for k, n in codes.items() if k[1] != "OK"}
    if bad:
        problems.append(f"errors under load: {bad}")
    server = server_durations(log_path, t0_ms, t1_ms)
    rpcs = {}
    for name, v in latency.items():
        rpcs[name] = stats(v, window)
        if server.get(name):
            srv = sorted(server[name])
            rpcs[name].update(server_p50_ms=1e3 * percentile(srv, 0.5), server_p99_ms=1e3 * percentile(srv, 0.99))
    stop_info = stop_all(ch, proc, job_id, queued)
    info["loadavg_after"] = [round(x, 2) for x in os.getloadavg()]
    result = {
        "machine": info, "clients": args.clients, "job": args.job, "window_s": window, "probe": probe,
        "total": stats([x for v in latency.values() for x in v], window), "rpcs": rpcs,
        "codes": {f"{k[0]}: {k[1]}": n for k, n in sorted(codes.items())},
        "cpu_cores": {"client": (cpu1.user + cpu1.system - cpu0.user - cpu0.system) / window,
                      "server": (srv1 - srv0) / window, "machine": (all1 - all0) / window},
        "server_threads_peak": peak_threads, "stop": stop_info, "problems": problems,
    }
    if args.json:
        print(json.dumps(result, indent=2))
    else:
        report_text(result)
    if problems:
        log(f"server log kept: {log_path}")
    else:
        shutil.rmtree(work, ignore_errors=True)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
