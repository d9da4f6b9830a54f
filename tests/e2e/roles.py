#!/usr/bin/python3
"""Users and roles end to end, over a real socket.

usage: roles.py WHEELSET_SERVER WHEELSET PYTHON_STUBS_DIR

`wheelset-server users add|list|revoke` on a store, then a server on it with a viewer, two
submitters and an admin: each role against EVERY RPC of wheelset.v1.WheelsetService (from the
proto's descriptor, so a new RPC is covered): an allowed call succeeds or fails for another
reason (NOT_FOUND, INVALID_ARGUMENT: cheap requests), a forbidden one is PERMISSION_DENIED naming
the user, the role and the call. A store without users beyond loopback is refused (unless
--open), one with users serves there over TLS; under mutual TLS the certificate's common name
is the user (with another user's token: UNAUTHENTICATED). Jobs record their owner (Start*, RerunJob;
GetJob, ListJobs); a submitter cannot cancel another submitter's job, but its own, and the admin
anyone's; no token or a wrong one is UNAUTHENTICATED; a user revoked while the server runs is
refused from its next call (a watcher within a poll), and one added is accepted. The CLI with --token-file (and without, and with a missing file),
and the Python client with token_file=.
"""
import json
import os
import subprocess
import sys
import tempfile
import time

SERVER, CLI, STUBS = sys.argv[1], sys.argv[2], sys.argv[3]
sys.path.insert(0, STUBS)

import grpc  # noqa: E402
from wheelset.v1 import wheelset_pb2 as pb  # noqa: E402
from wheelset.v1 import wheelset_pb2_grpc as pb_grpc  # noqa: E402

from rpc_checks import check, expect_code, finish, start_server, stop_server  # noqa: E402
from tls_certs import CA  # noqa: E402

STARTUP_TIMEOUT_S = 10.0   # the server logs its port
RPC_TIMEOUT_S = 20.0       # a quick call (every request here is cheap or refused before any work)
COMMAND_TIMEOUT_S = 30.0   # a users or CLI command
SHUTDOWN_TIMEOUT_S = 15.0  # SIGTERM to exit
TOTAL_BUDGET_S = 40.0      # the brief's bound for this test
# A revoked watcher's stream ends at the server's next poll (250 ms, WheelsetService::kWatchPoll),
# plus the users command's own start-up and a loaded machine's scheduling.
REVOKED_WATCH_END_S = 2.0
MISSING_JOB = "job-0000000000000000"
ROLE_ORDER = ["viewer", "submitter", "admin"]
# Requests that are refused before any work (or find nothing), so that every role can try each.
BAD_CASE = pb.AnalysisCase(line_spacing_hz=-1.0)
CHEAP_REQUESTS = {
    "Evaluate": pb.EvaluateRequest(case=BAD_CASE, outputs=["traction_force_rms_n"]),
    "BatchEvaluate": pb.BatchEvaluateRequest(cases=[BAD_CASE], outputs=["no_such_output"]),
    "StartStudy": pb.StartStudyRequest(base_case=BAD_CASE, outputs=["traction_force_rms_n"]),
    "StartOptimisation": pb.StartOptimisationRequest(starts=-1),
    "StartForced": pb.StartForcedRequest(case=BAD_CASE),
    "StartAnalysis": pb.StartAnalysisRequest(analysis="no-such-analysis"),
    "GetJob": pb.GetJobRequest(job_id=MISSING_JOB),
    "GetJobResult": pb.GetJobResultRequest(job_id=MISSING_JOB),
    "CancelJob": pb.CancelJobRequest(job_id=MISSING_JOB),
    "WatchJob": pb.WatchJobRequest(job_id=MISSING_JOB),
    "RerunJob": pb.RerunJobRequest(job_id=MISSING_JOB),
    "DeleteJob": pb.DeleteJobRequest(job_id=MISSING_JOB),
}
VIEWER_RPCS = {"GetModelInfo", "GetJob", "ListJobs", "WatchJob", "GetJobResult"}  # read and watch
ADMIN_RPCS = {"DeleteJob"}


def least_role(rpc):
    return "viewer" if rpc in VIEWER_RPCS else "admin" if rpc in ADMIN_RPCS else "submitter"


def users(*args):
    return subprocess.run([SERVER, "users", *args], capture_output=True, text=True, timeout=COMMAND_TIMEOUT_S)


def call(stub, method, token, request=None):
    """One call of `method` (a MethodDescriptor) as the holder of `token`; a stream's first message."""
    request = request or CHEAP_REQUESTS.get(method.name) or getattr(pb, method.input_type.name)()
    metadata = (("authorization", "Bearer " + token),) if token else ()
    r = getattr(stub, method.name)(request, timeout=RPC_TIMEOUT_S, metadata=metadata)
    if method.server_streaming:
        for first in r:
            return first
    return r


def code_of(fn):
    try:
        fn()
    except grpc.RpcError as e:
        return e.code(), e.details() or ""
    return grpc.StatusCode.OK, ""


def main():
    t0 = time.monotonic()
    work = tempfile.mkdtemp(prefix="wheelset_roles_")
    store, log = os.path.join(work, "jobs.db"), os.path.join(work, "server.log")
    tokens = {}
    for name, role in [("vera", "viewer"), ("sam", "submitter"), ("sue", "submitter"), ("ada", "admin"),
                       ("gone", "viewer")]:
        path = os.path.join(work, name + ".token")
        a = users("add", name, "--role", role, "--store", store, "--token-out", path)
        check(a.returncode == 0 and "wst_" not in a.stdout, f"users add {name} --role {role} --token-out: exit 0, "
              f"no token on stdout ({a.returncode}: {a.stderr.strip()})")
        check(os.stat(path).st_mode & 0o777 == 0o600, f"{name}'s token file is mode 0600")
        tokens[name] = open(path).read().strip()
    check(all(len(t) == 68 and t.startswith("wst_") for t in tokens.values()), "tokens are wst_ + 64 hex digits")
    # The command's own errors.
    a = users("add", "eve", "--role", "admin", "--store", store, "--token-out", os.path.join(work, "vera.token"))
    check(a.returncode != 0 and "new file only" in a.stderr and "eve" not in users("list", "--store", store).stdout,
          f"--token-out of an existing file: refused, no user added ({a.returncode}: {a.stderr.strip()[:200]})")
    a = users("add", "sam", "--role", "admin", "--store", store)
    check(a.returncode == 1 and "'sam' exists already" in a.stderr, f"users add of an active name: exit 1 ({a.stderr.strip()})")
    a = users("add", "bad name", "--role", "viewer", "--store", store)
    check(a.returncode == 2 and "name" in a.stderr and "'bad name'" in a.stderr,
          f"users add with a bad name: exit 2 naming the field and value ({a.stderr.strip()[:200]})")
    a = users("add", "x", "--role", "root", "--store", store)
    check(a.returncode == 2 and "--role" in a.stderr and "'root'" in a.stderr, "users add --role root: exit 2 naming it")
    a = users("revoke", "nobody", "--store", store)
    check(a.returncode == 1 and "'nobody'" in a.stderr, f"users revoke of an unknown name: exit 1 ({a.stderr.strip()})")
    a = users("add", "--help")
    check(a.returncode == 0 and "--token-out" in a.stdout, "users add --help: exit 0")
    # The printed token (without --token-out): stdout, once.
    a = users("add", "printed", "--role", "viewer", "--store", store)
    check(a.returncode == 0 and a.stdout.strip().startswith("wst_") and len(a.stdout.strip()) == 68,
          "users add without --token-out prints the token on stdout")

    # Beyond loopback (with TLS): a store without users (an open server: every caller an admin) is
    # refused unless --open; the store with users serves.
    ca = CA(work, "ca")
    cert, key = ca.issue("server", "localhost")
    tls = ["--listen", "0.0.0.0:0", "--tls-cert", cert, "--tls-key", key]
    p = subprocess.run([SERVER, "--store", os.path.join(work, "open.db"), *tls], capture_output=True, text=True,
                       timeout=COMMAND_TIMEOUT_S)
    check(p.returncode == 2 and "no users" in p.stderr and "--open" in p.stderr,
          f"an open store beyond loopback: refused, exit 2 naming the rule ({p.returncode}: {p.stderr.splitlines()[:1]})")
    tproc, _ = start_server([SERVER, "--store", store, *tls], log, STARTUP_TIMEOUT_S)
    stop_server(tproc, SHUTDOWN_TIMEOUT_S)
    check(tproc.returncode == 0, "the store with users beyond loopback over TLS: serves")

    # Mutual TLS: the client certificate's common name is the user; a token of another user with it
    # is refused; a certificate naming no user identifies nobody (a token still may).
    mproc, mport = start_server([SERVER, "--store", store, "--listen", "127.0.0.1:0", "--tls-cert", cert, "--tls-key", key,
                                 "--tls-client-ca", ca.cert], log, STARTUP_TIMEOUT_S)
    with open(ca.cert, "rb") as f:
        root = f.read()

    def mtls_code(cn, token, rpc):
        c_cert, c_key = ca.issue("client-" + cn, cn, client=True)
        creds = grpc.ssl_channel_credentials(root_certificates=root, private_key=open(c_key, "rb").read(),
                                             certificate_chain=open(c_cert, "rb").read())
        with grpc.secure_channel(f"127.0.0.1:{mport}", creds) as ch:
            s = pb_grpc.WheelsetServiceStub(ch)
            md = (("authorization", "Bearer " + tokens[token]),) if token else ()
            request = pb.GetModelInfoRequest() if rpc == "GetModelInfo" else CHEAP_REQUESTS[rpc]
            return code_of(lambda: getattr(s, rpc)(request, timeout=RPC_TIMEOUT_S, metadata=md))

    for cn, token, rpc, want, what in [
            ("sam", None, "GetModelInfo", grpc.StatusCode.OK, "sam's certificate alone"),
            ("sam", "sam", "GetModelInfo", grpc.StatusCode.OK, "sam's certificate and sam's token"),
            ("sam", "ada", "GetModelInfo", grpc.StatusCode.UNAUTHENTICATED, "sam's certificate with ada's token"),
            ("nobody", None, "GetModelInfo", grpc.StatusCode.UNAUTHENTICATED, "a certificate naming no user"),
            ("nobody", "vera", "GetModelInfo", grpc.StatusCode.OK, "a certificate naming no user, vera's token"),
            ("vera", None, "StartForced", grpc.StatusCode.PERMISSION_DENIED, "vera's certificate (a viewer) starting a job")]:
        code, details = mtls_code(cn, token, rpc)
        check(code == want, f"mTLS: {what}: {want.name} ({code.name}: {details[:100]})")
    stop_server(mproc, SHUTDOWN_TIMEOUT_S)

    proc, port = start_server([SERVER, "--listen", "127.0.0.1:0", "--store", store, "--workers", "1", "--queue", "4"],
                              log, STARTUP_TIMEOUT_S)
    address = f"127.0.0.1:{port}"
    channel = grpc.insecure_channel(address)
    stub = pb_grpc.WheelsetServiceStub(channel)
    listing = users("list", "--store", store)  # beside the running server: no lock needed
    check(listing.returncode == 0 and "sam\tsubmitter" in listing.stdout and "ada\tadmin" in listing.stdout
          and not any(t in listing.stdout for t in tokens.values()) and "wst_" not in listing.stdout,
          f"users list while the server runs: names and roles, no token ({listing.returncode}: {listing.stderr.strip()})")

    # Each role against each RPC.
    service = pb.DESCRIPTOR.services_by_name["WheelsetService"]
    role_user = {"viewer": "vera", "submitter": "sam", "admin": "ada"}
    for method in service.methods:
        least = least_role(method.name)
        for role in ROLE_ORDER:
            user = role_user[role]
            code, details = code_of(lambda: call(stub, method, tokens[user]))
            if ROLE_ORDER.index(role) >= ROLE_ORDER.index(least):
                check(code not in (grpc.StatusCode.PERMISSION_DENIED, grpc.StatusCode.UNAUTHENTICATED),
                      f"{method.name} as {role}: allowed ({code.name}: {details[:100]})")
            else:
                check(code == grpc.StatusCode.PERMISSION_DENIED and f"user '{user}' (role {role})" in details
                      and method.name in details,
                      f"{method.name} as {role}: PERMISSION_DENIED naming user, role and call ({code.name}: {details[:160]})")
        code, _ = code_of(lambda: call(stub, method, None))
        check(code == grpc.StatusCode.UNAUTHENTICATED, f"{method.name} without a token: UNAUTHENTICATED ({code.name})")

    # Owners, and who may cancel what. One worker: the first job runs, the second waits.
    auth = {u: (("authorization", "Bearer " + t),) for u, t in tokens.items()}
    long_forced = pb.StartForcedRequest(case=pb.AnalysisCase(duration_s=2000.0, pads=pb.PADS_ELASTIC),
                                        outputs=["traction_force_rms_time_n"])
    running = stub.StartForced(long_forced, timeout=RPC_TIMEOUT_S, metadata=auth["sam"]).job
    queued = stub.StartForced(long_forced, timeout=RPC_TIMEOUT_S, metadata=auth["sam"]).job
    check(running.owner == "sam" and queued.owner == "sam", f"StartForced: the job's owner is its user ({running.owner!r})")
    got = stub.GetJob(pb.GetJobRequest(job_id=running.job_id), timeout=RPC_TIMEOUT_S, metadata=auth["vera"]).job
    check(got.owner == "sam", f"GetJob returns the owner ({got.owner!r})")
    listed = stub.ListJobs(pb.ListJobsRequest(), timeout=RPC_TIMEOUT_S, metadata=auth["vera"]).jobs
    check({j.job_id: j.owner for j in listed}.get(queued.job_id) == "sam", "ListJobs returns the owner")
    details = expect_code(grpc.StatusCode.PERMISSION_DENIED, "CancelJob of another submitter's job",
                          lambda: stub.CancelJob(pb.CancelJobRequest(job_id=running.job_id), timeout=RPC_TIMEOUT_S,
                                                 metadata=auth["sue"]))
    check("user 'sue' (role submitter)" in details and "of user 'sam'" in details and "CancelJob" in details,
          f"... naming the user, the role, the call and the owner ({details})")
    own = stub.CancelJob(pb.CancelJobRequest(job_id=queued.job_id), timeout=RPC_TIMEOUT_S, metadata=auth["sam"]).job
    check(own.state == pb.JOB_STATE_CANCELLED, f"CancelJob of its own job by a submitter ({pb.JobState.Name(own.state)})")
    by_admin = stub.CancelJob(pb.CancelJobRequest(job_id=running.job_id), timeout=RPC_TIMEOUT_S, metadata=auth["ada"]).job
    check(by_admin.state == pb.JOB_STATE_CANCELLED,
          f"CancelJob of a submitter's job by the admin ({pb.JobState.Name(by_admin.state)})")
    rerun = stub.RerunJob(pb.RerunJobRequest(job_id=queued.job_id), timeout=RPC_TIMEOUT_S, metadata=auth["sue"]).job
    check(rerun.owner == "sue" and rerun.rerun_of == queued.job_id, f"RerunJob: the new job is its user's ({rerun.owner!r})")
    stub.CancelJob(pb.CancelJobRequest(job_id=rerun.job_id), timeout=RPC_TIMEOUT_S, metadata=auth["sue"])
    expect_code(grpc.StatusCode.PERMISSION_DENIED, "DeleteJob of its own job by a submitter",
                lambda: stub.DeleteJob(pb.DeleteJobRequest(job_id=queued.job_id), timeout=RPC_TIMEOUT_S,
                                       metadata=auth["sam"]))
    deleted = stub.DeleteJob(pb.DeleteJobRequest(job_id=queued.job_id), timeout=RPC_TIMEOUT_S, metadata=auth["ada"])
    check(deleted.job.job_id == queued.job_id, "DeleteJob by the admin")

    # Bad credentials; users revoked and added while the server runs.
    info = pb.GetModelInfoRequest()
    for what, md in [("a wrong token", (("authorization", "Bearer " + tokens["sam"][:-1] + "x"),)),
                     ("a token without 'Bearer '", (("authorization", tokens["sam"]),))]:
        expect_code(grpc.StatusCode.UNAUTHENTICATED, what, lambda: stub.GetModelInfo(info, timeout=RPC_TIMEOUT_S, metadata=md))
    stub.GetModelInfo(info, timeout=RPC_TIMEOUT_S, metadata=auth["gone"])
    r = users("revoke", "gone", "--store", store)
    check(r.returncode == 0, f"users revoke while the server runs: exit 0 ({r.stderr.strip()})")
    details = expect_code(grpc.StatusCode.UNAUTHENTICATED, "a revoked token, the next call",
                          lambda: stub.GetModelInfo(info, timeout=RPC_TIMEOUT_S, metadata=auth["gone"]))
    check("revoked" in details, f"... saying so ({details})")
    late = os.path.join(work, "late.token")
    users("add", "late", "--role", "viewer", "--store", store, "--token-out", late)
    late_md = (("authorization", "Bearer " + open(late).read().strip()),)
    stub.GetModelInfo(info, timeout=RPC_TIMEOUT_S, metadata=late_md)
    check(True, "a user added while the server runs: accepted at once")
    # A watcher revoked while it watches: its stream ends UNAUTHENTICATED within a poll or two.
    watched = stub.StartForced(long_forced, timeout=RPC_TIMEOUT_S, metadata=auth["sam"]).job
    stream = stub.WatchJob(pb.WatchJobRequest(job_id=watched.job_id), timeout=RPC_TIMEOUT_S, metadata=late_md)
    next(stream)  # the stream is open
    t_revoke = time.monotonic()
    users("revoke", "late", "--store", store)
    code, details = code_of(lambda: [e for e in stream])
    ended_s = time.monotonic() - t_revoke
    check(code == grpc.StatusCode.UNAUTHENTICATED and ended_s < REVOKED_WATCH_END_S,
          f"a watcher revoked mid-stream: UNAUTHENTICATED in {ended_s:.2f} s ({code.name}: {details[:80]})")
    stub.CancelJob(pb.CancelJobRequest(job_id=watched.job_id), timeout=RPC_TIMEOUT_S, metadata=auth["sam"])

    # The CLI: --token-file, $WHEELSET_TOKEN_FILE, none, a missing file.
    env = {k: v for k, v in os.environ.items() if k != "WHEELSET_TOKEN_FILE"}
    vera = os.path.join(work, "vera.token")
    c = subprocess.run([CLI, "job", "list", "--server", address, "--token-file", vera], capture_output=True, text=True,
                       timeout=COMMAND_TIMEOUT_S, env=env)
    check(c.returncode == 0 and running.job_id in c.stdout and "owner sam" in c.stdout,
          f"wheelset job list --token-file: the jobs with their owners ({c.returncode}: {c.stderr.strip()[:200]})")
    c = subprocess.run([CLI, "job", "get", running.job_id, "--server", address, "--json"], capture_output=True,
                       text=True, timeout=COMMAND_TIMEOUT_S, env={**env, "WHEELSET_TOKEN_FILE": vera})
    check(c.returncode == 0 and '"owner": "sam"' in c.stdout.replace('":"', '": "'),
          f"wheelset job get --json with $WHEELSET_TOKEN_FILE: the owner ({c.returncode}: {c.stderr.strip()[:200]})")
    c = subprocess.run([CLI, "job", "list", "--server", address], capture_output=True, text=True,
                       timeout=COMMAND_TIMEOUT_S, env=env)
    check(c.returncode == 2 and "Bearer" in c.stderr, f"wheelset job list without a token: exit 2 ({c.stderr.strip()[:200]})")
    c = subprocess.run([CLI, "job", "cancel", running.job_id, "--server", address, "--token-file", vera],
                       capture_output=True, text=True, timeout=COMMAND_TIMEOUT_S, env=env)
    check(c.returncode == 2 and "may not call CancelJob" in c.stderr,
          f"wheelset job cancel as a viewer: exit 2, PERMISSION_DENIED ({c.stderr.strip()[:200]})")
    missing = os.path.join(work, "no-such.token")
    c = subprocess.run([CLI, "job", "list", "--server", address, "--token-file", missing], capture_output=True,
                       text=True, timeout=COMMAND_TIMEOUT_S, env=env)
    check(c.returncode == 2 and missing in c.stderr, f"--token-file of a missing file: exit 2 naming it ({c.stderr.strip()})")
    binary = os.path.join(work, "binary.token")
    with open(binary, "wb") as f:
        f.write(b"\xef\xbb\xbfwst_\x00\n")
    c = subprocess.run([CLI, "job", "list", "--server", address, "--token-file", binary], capture_output=True,
                       text=True, timeout=COMMAND_TIMEOUT_S, env=env)
    check(c.returncode == 2 and "not printable ASCII" in c.stderr,
          f"--token-file with a byte-order mark and a NUL: exit 2 naming the rule ({c.returncode}: {c.stderr.strip()[:200]})")
    c = subprocess.run([CLI, "job", "list", "--server", address, "--token-file", "/dev/zero"], capture_output=True,
                       text=True, timeout=COMMAND_TIMEOUT_S, env=env)
    check(c.returncode == 2 and "longer than" in c.stderr,
          f"--token-file /dev/zero: exit 2, not read forever ({c.returncode}: {c.stderr.strip()[:200]})")
    c = subprocess.run([CLI, "job", "list", "--server", address, "--token", tokens["vera"]], capture_output=True,
                       text=True, timeout=COMMAND_TIMEOUT_S, env=env)
    check(c.returncode == 2, f"--token on the command line (removed): exit 2 ({c.stderr.strip()[:120]})")

    # The Python client: token_file=, $WHEELSET_TOKEN_FILE, an empty file.
    os.environ["WHEELSET_PROTO_PYTHON"] = STUBS
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "clients", "python"))
    from wheelset_client import Client, ServerError, local_server  # noqa: E402
    os.environ.pop("WHEELSET_TOKEN_FILE", None)
    with Client(address, token_file=vera) as pc:
        owners = {j["job_id"]: j["owner"] for j in pc.list_jobs()}
        check(owners.get(running.job_id) == "sam" and owners.get(rerun.job_id) == "sue",
              f"Python Client(token_file=): list_jobs with owners ({owners})")
        # ListJobs' filters, on the server: owner, kind, both.
        sues = [j["job_id"] for j in pc.list_jobs(owner="sue")]
        check(sues == [rerun.job_id], f"list_jobs(owner='sue'): sue's one job, the re-run ({sues})")
        sams = pc.list_jobs(owner="sam", page_size=1)  # one a page: the filter holds across pages
        check({running.job_id, watched.job_id} <= {j["job_id"] for j in sams} and all(j["owner"] == "sam" for j in sams),
              f"list_jobs(owner='sam', page_size=1): sam's jobs only ({[(j['job_id'], j['owner']) for j in sams]})")
        check(pc.list_jobs(kind="study") == [] and len(pc.list_jobs(kind="forced")) == len(owners),
              "list_jobs(kind=...): no studies, every job forced")
        check([j["job_id"] for j in pc.list_jobs(kind="forced", owner="sue")] == [rerun.job_id],
              "list_jobs(kind='forced', owner='sue'): the re-run")
        check(pc.list_jobs(owner="nobody") == [], "list_jobs(owner='nobody'): none")
        try:
            pc.list_jobs(owner="x" * 65)
            check(False, "list_jobs(owner=<65 characters>) refused")
        except ServerError as e:
            check(e.code == "INVALID_ARGUMENT" and "owner" in e.details,
                  f"list_jobs(owner=<65 characters>): INVALID_ARGUMENT naming owner ({e.code}: {e.details[:120]})")
        try:
            pc.start_job("forced", case={"line_spacing_hz": 0.5})
            check(False, "Python client as a viewer: start_job refused")
        except ServerError as e:
            check(e.code == "PERMISSION_DENIED", f"Python client as a viewer: start_job PERMISSION_DENIED ({e.code})")
    c = subprocess.run([CLI, "job", "list", "--server", address, "--token-file", vera, "--owner", "sue", "--kind", "forced",
                        "--json"], capture_output=True, text=True, timeout=COMMAND_TIMEOUT_S, env=env)
    listed = [j["job_id"] for j in json.loads(c.stdout)["jobs"]] if c.returncode == 0 else c.stderr
    check(listed == [rerun.job_id], f"job list --owner sue --kind forced: the re-run ({listed})")
    c = subprocess.run([CLI, "job", "list", "--server", address, "--token-file", vera, "--kind", "banana"],
                       capture_output=True, text=True, timeout=COMMAND_TIMEOUT_S, env=env)
    check(c.returncode == 2 and "--kind" in c.stderr and "banana" in c.stderr,
          f"job list --kind banana: exit 2 naming the option and the value ({c.returncode}: {c.stderr.strip()[:160]})")
    os.environ["WHEELSET_TOKEN_FILE"] = vera
    with Client(address) as pc:
        check(pc.get_job(running.job_id)["owner"] == "sam", "Python Client with $WHEELSET_TOKEN_FILE")
    os.environ.pop("WHEELSET_TOKEN_FILE")
    empty = os.path.join(work, "empty.token")
    open(empty, "w").close()
    try:
        Client(address, token_file=empty)
        check(False, "Python Client(token_file=<empty file>) refused")
    except ValueError as e:
        check(empty in str(e), f"Python Client(token_file=<empty file>): ValueError naming it ({e})")

    # local_server(role=...): a store with one user, its client through that user's token file.
    with local_server(binary=SERVER, workers=1, role="viewer") as srv:
        check(srv.client.list_jobs() == [] and os.path.exists(srv.token_file),
              "local_server(role='viewer'): its client lists jobs with the user's token file")
        try:
            srv.client.start_job("forced", case={"line_spacing_hz": 0.5})
            check(False, "local_server(role='viewer'): start_job refused")
        except ServerError as e:
            check(e.code == "PERMISSION_DENIED", f"local_server(role='viewer'): start_job PERMISSION_DENIED ({e.code})")

    with open(log) as f:
        rpc_users = [ln for ln in f if '"event":"rpc"' in ln and '"user":"ada"' in ln]
    check(len(rpc_users) > 0, "the RPC log lines name the user")
    channel.close()
    stop_server(proc, SHUTDOWN_TIMEOUT_S)
    check(proc.returncode == 0, f"SIGTERM: exit 0 ({proc.returncode})")
    return finish(work, t0, TOTAL_BUDGET_S)


if __name__ == "__main__":
    sys.exit(main())
