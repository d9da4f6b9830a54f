#!/usr/bin/python3
"""Hostile-load check of wheelset-server (issue 15): well-behaved clients on loopback while
hostile requests arrive and the server is killed and restarted. A bounded run (about two
minutes), not a test; loopback only.

Three phases on one store and one fixed loopback port:
1. quiet: --clients well-behaved clients (each its own channel) for --quiet seconds: Evaluate
   (a new guidance stiffness each call, linearised), Evaluate of a cached case, GetModelInfo,
   GetJob, ListJobs; their latency is the reference;
2. hostile: the same clients while one hostile client sends, in turn, every request issue 15
   reproduced (a 1e5 s time-domain job, 2147483647 optimisation starts, a 60-case time-domain
   BatchEvaluate with a 1 s deadline, spectra at df 0.005 Hz as a quick call, a long forced job
   then cancelled, a 30 000-case study then cancelled, 100 WatchJob streams, k_y = 1e30 in the
   time domain, a 1 MB override value, a prime time step); each one's status code and time to
   answer is recorded against its budget (an immediate refusal, or its deadline);
3. kills: --kills times, at random moments, SIGTERM or SIGKILL (alternating at random) while
   jobs are being submitted, then a restart on the same store.
Reported: normal p50/p99 per phase, the server's peak RSS (VmHWM of every life) against the bound
its flags set, every hostile request's code and time, and the accepted jobs lost (not in the
store at the end) and stuck (not finished 60 s after the last restart). Exit 1 when a job is
lost or stuck, the normal p99 under hostile load is over 2x the quiet one, a hostile request is
answered later than 1 s past its budget, or the server's peak is over its bound.
"""
import argparse
import json
import os
import random
import signal
import socket
import subprocess
import sys
import tempfile
import threading
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
RPC_TIMEOUT_S = 10.0
STARTUP_TIMEOUT_S = 60.0     # a restart on a loaded machine replays the store
SETTLE_TIMEOUT_S = 60.0       # every accepted job finished after the last restart
ANSWER_SLACK_S = 1.0          # a hostile request is answered within its budget + this
P99_FACTOR = 2.0              # normal p99 under hostile load against the quiet run
WORKERS, QUICK_SLOTS = 2, 2
REQUEST_MEMORY_MB = 1024      # --max-request-memory-mb for this check
BASELINE_RSS_MB = 200         # the server's own memory besides its requests' (threads, store, gRPC)
K_Y = 2.0e7


def parse_args():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--server", default=os.path.join(ROOT, "build/server/wheelset-server"))
    p.add_argument("--stubs", default=os.path.join(ROOT, "build/proto/python"))
    p.add_argument("--clients", type=int, default=20)
    p.add_argument("--quiet", type=float, default=10.0, help="seconds of the quiet phase")
    p.add_argument("--hostile", type=float, default=25.0, help="seconds of the hostile phase (at least one round)")
    p.add_argument("--kills", type=int, default=20)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--json", action="store_true")
    return p.parse_args()


args = parse_args()
sys.path.insert(0, args.stubs)
import grpc  # noqa: E402
from wheelset.v1 import wheelset_pb2 as pb  # noqa: E402
from wheelset.v1 import wheelset_pb2_grpc as pb_grpc  # noqa: E402

OUTPUTS = ["traction_force_rms_n", "stability_margin_per_s"]


def free_port():
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    return port


class Server:
    """One store and port, restarted across kills; the peak RSS of every life."""
    started = []  # every process started, killed at the end whatever happened

    def __init__(self, work, port):
        self.work, self.port, self.proc, self.peaks_mb, self.lives = work, port, None, [], 0
        self.log = open(os.path.join(work, "server.log"), "ab")

    def start(self):
        self.proc = subprocess.Popen([args.server, "--store", os.path.join(self.work, "jobs.db"), "--listen",
                                      f"127.0.0.1:{self.port}", "--workers", str(WORKERS), "--quick-slots", str(QUICK_SLOTS),
                                      "--max-request-memory-mb", str(REQUEST_MEMORY_MB)],
                                     stdout=subprocess.DEVNULL, stderr=self.log)
        self.lives += 1
        Server.started.append(self.proc)
        ch = grpc.insecure_channel(f"127.0.0.1:{self.port}")
        grpc.channel_ready_future(ch).result(timeout=STARTUP_TIMEOUT_S)
        ch.close()

    def peak(self):
        try:
            for line in open(f"/proc/{self.proc.pid}/status"):
                if line.startswith("VmHWM:"):
                    return int(line.split()[1]) / 1024
        except OSError:
            pass
        return 0.0

    def stop(self, sig):
        self.peaks_mb.append(self.peak())
        self.proc.send_signal(sig)
        t0 = time.monotonic()
        self.proc.wait(timeout=30)
        return time.monotonic() - t0


def percentile(values, q):
    s = sorted(values)
    return s[min(len(s) - 1, int(q * len(s)))] if s else float("nan")


class Normal(threading.Thread):
    """A well-behaved client: its latencies (OK calls) and codes."""

    def __init__(self, n, port, stop):
        super().__init__(daemon=True)
        self.rng, self.port, self.stop, self.lat, self.codes = random.Random(n), port, stop, [], {}
        self.phase = "quiet"

    def run(self):
        stub = pb_grpc.WheelsetServiceStub(grpc.insecure_channel(f"127.0.0.1:{self.port}"))
        while not self.stop.is_set():
            kind = self.rng.choice(["eval", "eval", "cached", "info", "jobs", "list"])
            t0 = time.monotonic()
            try:
                if kind == "eval":
                    stub.Evaluate(pb.EvaluateRequest(case=pb.AnalysisCase(guidance_stiffness_n_m=K_Y * (1 + self.rng.random())),
                                                     outputs=OUTPUTS), timeout=RPC_TIMEOUT_S)
                elif kind == "cached":
                    stub.Evaluate(pb.EvaluateRequest(case=pb.AnalysisCase(guidance_stiffness_n_m=K_Y), outputs=OUTPUTS),
                                  timeout=RPC_TIMEOUT_S)
                elif kind == "info":
                    stub.GetModelInfo(pb.GetModelInfoRequest(), timeout=RPC_TIMEOUT_S)
                elif kind == "jobs":
                    stub.ListJobs(pb.ListJobsRequest(page_size=5), timeout=RPC_TIMEOUT_S)
                else:
                    stub.ListJobs(pb.ListJobsRequest(page_size=50), timeout=RPC_TIMEOUT_S)
                self.lat.append((self.phase, time.monotonic() - t0))
                code = "OK"
            except grpc.RpcError as e:
                code = e.code().name
            self.codes[(self.phase, code)] = self.codes.get((self.phase, code), 0) + 1


def timed(name, budget_s, expected, fn):
    t0 = time.monotonic()
    try:
        fn()
        code = "OK"
    except grpc.RpcError as e:
        code = e.code().name
    return {"request": name, "code": code, "seconds": time.monotonic() - t0, "budget_s": budget_s,
            "expected": expected, "ok": code in expected and time.monotonic() - t0 <= budget_s + ANSWER_SLACK_S}


def hostile_round(stub, accepted):
    """Every hostile request once; returns their records."""
    out = []
    time_case = lambda **kw: pb.AnalysisCase(pads=pb.PADS_ELASTIC, **kw)  # noqa: E731
    out.append(timed("StartForced 1e5 s", 0, {"RESOURCE_EXHAUSTED"}, lambda: stub.StartForced(
        pb.StartForcedRequest(case=time_case(duration_s=1e5), outputs=["traction_force_rms_time_n"]), timeout=RPC_TIMEOUT_S)))
    out.append(timed("StartOptimisation 2147483647 starts", 0, {"RESOURCE_EXHAUSTED"}, lambda: stub.StartOptimisation(
        pb.StartOptimisationRequest(starts=2147483647), timeout=RPC_TIMEOUT_S)))
    cases = [pb.AnalysisCase(guidance_stiffness_n_m=5e6 + 1e5 * k) for k in range(60)]
    out.append(timed("BatchEvaluate 60 time-domain cases, 1 s deadline", 1.0, {"DEADLINE_EXCEEDED", "RESOURCE_EXHAUSTED"},
                     lambda: stub.BatchEvaluate(pb.BatchEvaluateRequest(cases=cases, outputs=["traction_force_rms_time_n"]),
                                                timeout=1.0)))
    out.append(timed("VerticalSpectra df 0.005 Hz (quick)", 0, {"RESOURCE_EXHAUSTED"}, lambda: stub.VerticalSpectra(
        pb.AnalysisRequest(case=pb.AnalysisCase(line_spacing_hz=0.005)), timeout=RPC_TIMEOUT_S)))
    out.append(timed("Evaluate k_y 1e30 time domain", RPC_TIMEOUT_S, {"OK", "FAILED_PRECONDITION", "OUT_OF_RANGE", "INVALID_ARGUMENT"},
                     lambda: stub.Evaluate(pb.EvaluateRequest(case=pb.AnalysisCase(guidance_stiffness_n_m=1e30),
                                                              outputs=["traction_force_rms_time_n"]), timeout=RPC_TIMEOUT_S)))
    big = pb.AnalysisCase(roughness_column="x" * (1 << 20))
    out.append(timed("Evaluate with a 1 MB field", 0, {"INVALID_ARGUMENT"}, lambda: stub.Evaluate(
        pb.EvaluateRequest(case=big, outputs=OUTPUTS), timeout=RPC_TIMEOUT_S)))
    for name, req in [("StartForced 2000 s, cancelled", pb.StartForcedRequest(case=time_case(duration_s=2000),
                                                                            outputs=["traction_force_rms_time_n"])),
                      ("StartForced prime step 2.4999e-4 s", pb.StartForcedRequest(case=time_case(time_step_s=2.4999e-4),
                                                                                 outputs=["traction_force_rms_time_n"]))]:
        try:
            job = stub.StartForced(req, timeout=RPC_TIMEOUT_S).job
            accepted.append(job.job_id)
            if "cancelled" in name:
                time.sleep(0.3)
                out.append(timed(name, 0.5, {"OK"}, lambda: stub.CancelJob(pb.CancelJobRequest(job_id=job.job_id),
                                                                          timeout=RPC_TIMEOUT_S)))
        except grpc.RpcError as e:
            out.append({"request": name, "code": e.code().name, "seconds": 0, "budget_s": 0, "expected": {"OK"},
                        "ok": e.code() == grpc.StatusCode.RESOURCE_EXHAUSTED})  # a full queue is a fair answer
    study = pb.StartStudyRequest(variables=[pb.StudyVariable(name="guidance_stiffness_n_m", lower=5e6, upper=6e7, levels=30000)],
                                 outputs=OUTPUTS)
    try:
        job = stub.StartStudy(study, timeout=RPC_TIMEOUT_S).job
        accepted.append(job.job_id)
        time.sleep(0.5)
        out.append(timed("StartStudy 30000 cases, cancelled", 0.5, {"OK"},
                         lambda: stub.CancelJob(pb.CancelJobRequest(job_id=job.job_id), timeout=RPC_TIMEOUT_S)))
    except grpc.RpcError as e:
        out.append({"request": "StartStudy 30000 cases", "code": e.code().name, "seconds": 0, "budget_s": 0,
                    "expected": {"OK"}, "ok": e.code() == grpc.StatusCode.RESOURCE_EXHAUSTED})
    if accepted:
        # Each stream either streams (an event, or the end of a finished job's) or is refused
        # beyond --max-watchers; none may hang or fail otherwise.
        streams, refused, other = [], 0, 0
        for _ in range(100):
            s = stub.WatchJob(pb.WatchJobRequest(job_id=accepted[-1]), timeout=5)
            streams.append(s)
        t0 = time.monotonic()
        for s in streams:
            try:
                next(s)
            except StopIteration:
                pass
            except grpc.RpcError as e:
                refused += e.code() == grpc.StatusCode.RESOURCE_EXHAUSTED
                other += e.code() != grpc.StatusCode.RESOURCE_EXHAUSTED
        for s in streams:
            s.cancel()
        out.append({"request": "100 WatchJob streams", "code": "streamed or RESOURCE_EXHAUSTED" if not other else f"{other} other",
                    "seconds": time.monotonic() - t0, "budget_s": 5, "expected": {"streamed or RESOURCE_EXHAUSTED"},
                    "ok": other == 0, "refused": refused})
    return out


def main():
    try:
        return run_check()
    finally:
        for p in Server.started:
            if p.poll() is None:
                p.kill()


def run_check():
    rng = random.Random(args.seed)
    work = tempfile.mkdtemp(prefix="wheelset-hostile-")
    port = free_port()
    server = Server(work, port)
    server.start()
    stop = threading.Event()
    clients = [Normal(n, port, stop) for n in range(args.clients)]
    for c in clients:
        c.start()
    time.sleep(args.quiet)
    for c in clients:
        c.phase = "hostile"
    stub = pb_grpc.WheelsetServiceStub(grpc.insecure_channel(f"127.0.0.1:{port}"))
    accepted, hostile = [], []
    t_end = time.monotonic() + args.hostile
    while True:
        hostile += hostile_round(stub, accepted)
        if time.monotonic() >= t_end:
            break
    for c in clients:
        c.phase = "kills"
    # Kills: jobs submitted throughout, SIGTERM or SIGKILL at random moments.
    kills, term_exit_s = [], []
    for k in range(args.kills):
        for _ in range(rng.randint(1, 3)):
            try:
                case = pb.AnalysisCase(duration_s=rng.choice([30, 60, 120]), guidance_stiffness_n_m=K_Y * (1 + rng.random()))
                accepted.append(stub.StartForced(pb.StartForcedRequest(case=case, outputs=["traction_force_rms_time_n"]),
                                                 timeout=RPC_TIMEOUT_S).job.job_id)
            except grpc.RpcError:
                pass  # refused (queue full, shutting down): not accepted, not counted
        time.sleep(rng.uniform(0.05, 1.0))
        sig = rng.choice([signal.SIGTERM, signal.SIGKILL])
        took = server.stop(sig)
        kills.append(signal.Signals(sig).name)
        if sig == signal.SIGTERM:
            term_exit_s.append(took)
        server.start()
    stop.set()
    for c in clients:
        c.join(timeout=RPC_TIMEOUT_S + 5)
    # Lost and stuck: every accepted job in the store, and finished (re-running the interrupted).
    lost, stuck = [], []
    until = time.monotonic() + SETTLE_TIMEOUT_S
    pending = set(accepted)
    while pending and time.monotonic() < until:
        for job_id in list(pending):
            try:
                j = stub.GetJob(pb.GetJobRequest(job_id=job_id), timeout=RPC_TIMEOUT_S).job
            except grpc.RpcError as e:
                if e.code() == grpc.StatusCode.NOT_FOUND:
                    lost.append(job_id)
                    pending.discard(job_id)
                continue
            if j.state in (pb.JOB_STATE_SUCCEEDED, pb.JOB_STATE_FAILED, pb.JOB_STATE_CANCELLED, pb.JOB_STATE_INTERRUPTED):
                pending.discard(job_id)
        time.sleep(0.5)
    stuck = sorted(pending)
    server.stop(signal.SIGTERM)

    def phase_stats(phase):
        lat = [s for c in clients for (p, s) in c.lat if p == phase]
        codes = {}
        for c in clients:
            for (p, code), n in c.codes.items():
                if p == phase:
                    codes[code] = codes.get(code, 0) + n
        return {"calls": len(lat), "p50_ms": 1e3 * percentile(lat, 0.5), "p99_ms": 1e3 * percentile(lat, 0.99), "codes": codes}

    bound_mb = (WORKERS + QUICK_SLOTS) * REQUEST_MEMORY_MB + BASELINE_RSS_MB
    report = {"machine": f"{os.cpu_count()} cores, {os.sysconf('SC_PAGE_SIZE') * os.sysconf('SC_PHYS_PAGES') / 2**30:.0f} GiB",
              "quiet": phase_stats("quiet"), "hostile": phase_stats("hostile"), "kills_phase": phase_stats("kills"),
              "kills": {"count": len(kills), "SIGTERM": kills.count("SIGTERM"), "SIGKILL": kills.count("SIGKILL"),
                        "sigterm_exit_max_s": max(term_exit_s) if term_exit_s else None},
              "server_peak_rss_mb": max(server.peaks_mb), "server_rss_bound_mb": bound_mb, "server_lives": server.lives,
              "hostile_requests": [{k: (sorted(v) if isinstance(v, set) else v) for k, v in h.items()} for h in hostile],
              "jobs_accepted": len(accepted), "jobs_lost": lost, "jobs_stuck": stuck}
    failures = []
    if lost:
        failures.append(f"{len(lost)} jobs lost")
    if stuck:
        failures.append(f"{len(stuck)} jobs stuck")
    if report["hostile"]["p99_ms"] > P99_FACTOR * report["quiet"]["p99_ms"]:
        failures.append("normal p99 under hostile load over 2x the quiet one")
    failures += [f"hostile request {h['request']}: {h['code']} in {h['seconds']:.2f} s" for h in hostile if not h["ok"]]
    if report["server_peak_rss_mb"] > bound_mb:
        failures.append("server peak RSS over its bound")
    report["failures"] = failures
    if args.json:
        print(json.dumps(report, indent=1))
    else:
        print(f"machine: {report['machine']}")
        for phase in ("quiet", "hostile", "kills_phase"):
            s = report[phase]
            print(f"normal clients, {phase:11s}: {s['calls']:6d} calls, p50 {s['p50_ms']:7.1f} ms, p99 {s['p99_ms']:7.1f} ms, codes {s['codes']}")
        print(f"kills: {report['kills']}; server lives {server.lives}; peak RSS {report['server_peak_rss_mb']:.0f} MiB "
              f"(bound {bound_mb} MiB)")
        seen = {}
        for h in hostile:
            r = seen.setdefault(h["request"], {"codes": set(), "max_s": 0, "budget_s": h["budget_s"], "n": 0})
            r["codes"].add(h["code"])
            r["max_s"] = max(r["max_s"], h["seconds"])
            r["n"] += 1
        refused = [h["refused"] for h in hostile if "refused" in h]
        if refused:
            print(f"WatchJob streams refused beyond --max-watchers per round of 100: {min(refused)}-{max(refused)}")
        for name, r in seen.items():
            print(f"hostile: {name:45s} x{r['n']}: {', '.join(sorted(r['codes']))}, at most {r['max_s']:.3f} s (budget {r['budget_s']} s)")
        print(f"jobs accepted {len(accepted)}, lost {len(lost)}, stuck {len(stuck)}")
        print("failures: " + ("; ".join(failures) if failures else "none"))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
