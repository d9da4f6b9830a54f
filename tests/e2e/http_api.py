#!/usr/bin/python3
"""The dashboard's JSON API and static files (issue 20, wheelset-server --http) end to end, over a
real socket, with the standard library's http.client only.

usage: http_api.py WHEELSET_SERVER WHEELSET PYTHON_STUBS_DIR DASHBOARD_SITE_DIR

Servers on free loopback ports (`--listen 127.0.0.1:0 --http 127.0.0.1:0`, the HTTP port read from
the `http_listening` log line), each with a fresh store:
- start-up: --http beyond loopback refused without TLS or --insecure (also for a host name that
  merely starts with "127."), an open store beyond loopback refused without --open,
  --max-http-clients out of 1..1024 refused; the flags from a --config file;
- every route's success and its codes: /api/health, /api/model-info (= gRPC GetModelInfo, the
  caller's name and role), /api/jobs (list, state filter by both spellings, paging, with_payload;
  start 201), /api/jobs/{id} GET and DELETE, /cancel, /rerun, /events, /result (= gRPC
  GetJobResult), /table, /table/sample, /study.csv, /api/rpc/{Method} (Evaluate = gRPC Evaluate,
  a streaming method refused naming its route); 400 naming the field (a bad case value, an unknown
  JSON field, a bad query parameter), malformed JSON, 401/403 with users, 404 (job, route, method),
  405 with Allow, 409 (table of an optimisation and of a running study, deleting a running job,
  cancelling a finished one), 413 (a body over 16 MiB), 415 (POST/DELETE without application/json),
  421 (a Host that is not loopback), 403 (a foreign Origin; no job started), 429 (a call over its
  work budget, a stream over --max-watchers); every error a JSON {"error":{code,http_status,...}};
- protobuf's JSON mapping: proto field names, enum names, int64 as strings, zeros printed;
- Server-Sent Events: `id: <sequence>`, `event: job`, `data: <JobEvent>`, then `event: end` and the
  stream closes; Last-Event-ID (and ?after) resume with no event repeated or lost; events arrive
  while the job runs; a cancel seen live; a stream left by its client frees its watcher;
- the study table against the study.csv of `wheelset job get --out-dir` (the CSV itself byte for
  byte): paging, stable sort both ways, inclusive filters, failed rows included/excluded/only,
  bad columns; the sample: at most max_rows, first and last matched rows included, in order;
- static files: index.html (no-cache), content types, `..` (raw and %-encoded) and a symlink out of
  the dashboard directory refused; the build tree's site by default; a missing directory 503 while
  the API works; the security headers on every response, no CORS answer, no cookies;
- users over HTTPS beyond loopback (--tls-cert): Bearer tokens, 401 without or with a wrong one,
  viewer/submitter/admin as the gRPC roles, the table's authorisation after its cache is warm, the
  HTTP log line naming the user and the path without its query; SIGTERM with a stream open.
"""
import http.client
import json
import os
import signal
import socket
import ssl
import subprocess
import sys
import tempfile
import time
import urllib.parse

SERVER, CLI, STUBS, DASHBOARD_SITE = sys.argv[1:5]
sys.path.insert(0, STUBS)
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import grpc  # noqa: E402
from google.protobuf import json_format  # noqa: E402
from wheelset.v1 import wheelset_pb2 as pb  # noqa: E402
from wheelset.v1 import wheelset_pb2_grpc as pb_grpc  # noqa: E402

from rpc_checks import check, csv_table, finish, logged_calls, start_server, stop_server  # noqa: E402
from tls_certs import CA  # noqa: E402

STARTUP_TIMEOUT_S = 10.0    # the server logs its ports
REFUSAL_TIMEOUT_S = 10.0    # a server refusing its options exits before listening
HTTP_TIMEOUT_S = 30.0       # one request (the gateway's deadline of a control call is 30 s)
RPC_TIMEOUT_S = 20.0        # a quick gRPC call
COMMAND_TIMEOUT_S = 30.0    # a CLI or users command
JOB_TIMEOUT_S = 40.0        # a quick job reaches its final state (jobs share 2 cores)
SSE_READ_TIMEOUT_S = 20.0   # the longest silence of a stream: a heartbeat every 15 s, plus slack
CANCEL_TIMEOUT_S = 15.0     # a cancelled running study stops at its next chunk of cases
# A stream its client left frees its watcher at its next write; a running study sends progress
# events several times a second, so well within this.
WATCHER_RELEASE_S = 5.0
SHUTDOWN_TIMEOUT_S = 15.0   # SIGTERM to exit (in-flight calls drained, streams ended)
POLL_S = 0.05               # job-state polling
TOTAL_BUDGET_S = 60.0       # the brief's bound for this test on 2 cores
MAX_BODY_BYTES = 16 << 20   # the spec's request-body bound (the gRPC receive limit)
MAX_TABLE_LIMIT = 1000      # the spec's table page bound
DEFAULT_TABLE_LIMIT = 100   # the spec's default page
MAX_SAMPLE_ROWS = 5000      # the spec's sample bound
MAX_WATCHERS = 2            # --max-watchers of the main server: a third stream is refused
MISSING_JOB = "job-0000000000000000"
CSP = "default-src 'self'; style-src 'self' 'unsafe-inline'; img-src 'self' data: blob:"
SECURITY_HEADERS = {"X-Content-Type-Options": "nosniff", "Content-Security-Policy": CSP,
                    "X-Frame-Options": "DENY", "Referrer-Policy": "no-referrer"}
FINAL_STATES = {"JOB_STATE_SUCCEEDED", "JOB_STATE_FAILED", "JOB_STATE_CANCELLED", "JOB_STATE_INTERRUPTED"}
SECRET = "wheelset-secret-beside-the-dashboard"  # a file outside the dashboard directory

# The quick optimisation: lines 0.5 Hz apart, 3 Ipopt iterations, no time-domain re-check.
OPTIMISATION = {"optimisation": {"reference_case_changes": {"line_spacing_hz": 0.5}, "max_iterations": 3,
                                 "time_recheck": False}}
# 15 speeds x 10 coupling dampings = 150 rows in a fraction of a second; the speeds above the
# motor's synchronous speed (22.5 m/s and up) fail (80 rows): failed rows and, in
# stationary_creepage (the same at every damping), ties for the stable sort. Levels 5 + 2.5 k are
# exact, so the inclusive filter bounds hit rows exactly. (The speed operating point needs a base
# speed; every row sets its own.)
TABLE_STUDY = {"study": {"base_case": {"operating_point": "OPERATING_POINT_SPEED", "speed_m_s": 20},
                         "variables": [{"name": "speed_m_s", "lower": 5, "upper": 40, "levels": 15},
                                       {"name": "coupling_damping_degree", "lower": 0.05, "upper": 0.3, "levels": 10}],
                         "outputs": ["traction_force_rms_n", "stationary_creepage"]}}
TABLE_ROWS = 150
# Far longer than the test (stopped by its cancel); progress events several times a second.
LONG_STUDY = {"study": {"variables": [{"name": "guidance_stiffness_n_m", "lower": 1e7, "upper": 4e7, "levels": 20000}],
                        "outputs": ["traction_force_rms_n"]}}
TINY_STUDY = {"study": {"variables": [{"name": "coupling_damping_degree", "lower": 0.1, "upper": 0.2, "levels": 2}],
                        "outputs": ["stationary_creepage"]}}
EVALUATE = {"case": {"line_spacing_hz": 0.5}, "outputs": ["traction_force_rms_n", "stationary_creepage"]}
# Refused before any work: about 220 core-seconds of time-domain integration per 1e5 s simulated,
# over the default 30 s call budget.
OVER_BUDGET = {"case": {"duration_s": 1e5}, "outputs": ["traction_force_rms_time_n"]}

replies = []  # every reply, for the security-header check


class Reply:
    def __init__(self, status, headers, body):
        self.status, self.headers, self.body = status, headers, body
        replies.append(self)

    @property
    def json(self):
        try:
            return json.loads(self.body)
        except ValueError:
            return None

    def error(self):
        doc = self.json
        return doc.get("error", {}) if isinstance(doc, dict) and isinstance(doc.get("error"), dict) else {}

    def brief(self):
        return f"{self.status} {self.body[:300]!r}"


class Api:
    """Requests to one server's HTTP side as the holder of `token` (None: none)."""

    def __init__(self, port, token=None, context=None):
        self.port, self.token, self.context = port, token, context
        self.origin = f"{'https' if context else 'http'}://127.0.0.1:{port}"

    def connection(self, timeout=HTTP_TIMEOUT_S):
        if self.context:
            return http.client.HTTPSConnection("127.0.0.1", self.port, timeout=timeout, context=self.context)
        return http.client.HTTPConnection("127.0.0.1", self.port, timeout=timeout)

    def headers(self, extra=None):
        h = {"Host": f"127.0.0.1:{self.port}"}
        if self.token:
            h["Authorization"] = "Bearer " + self.token
        h.update(extra or {})
        return {k: v for k, v in h.items() if v is not None}

    def call(self, method, path, body=None, headers=None, content_type="application/json"):
        """One request on its own connection. A dict body is sent as JSON; content_type None: no
        Content-Type header."""
        extra = dict(headers or {})
        if isinstance(body, (dict, list)):
            body = json.dumps(body).encode()
        if content_type and "Content-Type" not in extra and method in ("POST", "DELETE", "PUT", "PATCH"):
            extra["Content-Type"] = content_type
        c = self.connection()
        try:
            c.request(method, path, body=body, headers=self.headers(extra))
            r = c.getresponse()
            return Reply(r.status, r.headers, r.read())
        finally:
            c.close()

    def get(self, path, **kw):
        return self.call("GET", path, **kw)

    def post(self, path, body=None, **kw):
        return self.call("POST", path, body=b"{}" if body is None else body, **kw)

    def delete(self, path, **kw):
        return self.call("DELETE", path, **kw)


class EventStream:
    """A text/event-stream reply read event by event: each a dict of its fields (`data` joined),
    with `_order` the field names in the order they came."""

    def __init__(self, api, path, headers=None):
        self.connection = api.connection(timeout=SSE_READ_TIMEOUT_S)
        self.connection.request("GET", path, headers=api.headers({"Accept": "text/event-stream", **(headers or {})}))
        self.response = self.connection.getresponse()
        self.status, self.headers = self.response.status, self.response.headers
        self.comments = 0
        self.closed = False
        if self.status != 200:
            Reply(self.status, self.headers, self.response.read())
            self.close()
        else:
            Reply(self.status, self.headers, b"")  # for the header check

    def next(self):
        """The next event, or None when the stream has ended (closed, or silent beyond its timeout)."""
        event, data, order = {}, [], []
        while not self.closed:
            try:
                raw = self.response.readline()
            except (OSError, http.client.HTTPException):
                raw = b""
            if not raw:
                self.close()
                break
            line = raw.decode(errors="replace").rstrip("\n").rstrip("\r")
            if line == "":
                if order:
                    event["data"] = "\n".join(data)
                    event["_order"] = order
                    return event
                continue
            if line.startswith(":"):
                self.comments += 1
                continue
            name, _, value = line.partition(":")
            value = value[1:] if value.startswith(" ") else value
            order.append(name)
            if name == "data":
                data.append(value)
            else:
                event[name] = value
        return None

    def rest(self):
        events = []
        while (e := self.next()) is not None:
            events.append(e)
        return events

    def close(self):
        self.closed = True
        self.connection.close()


def load(text):
    """JSON text as a dict ({} when it is not)."""
    try:
        doc = json.loads(text)
    except (TypeError, ValueError):
        return {}
    return doc if isinstance(doc, dict) else {}


def num(text):
    """An int64 as protobuf's JSON writes it (a string), or -1."""
    try:
        return int(text)
    except (TypeError, ValueError):
        return -1


def parsed(doc, message):
    """`doc` parsed into `message` by protobuf's JSON mapping, or None when it does not parse."""
    try:
        return json_format.ParseDict(doc or {}, message)
    except json_format.ParseError as e:
        print(f"     (does not parse as {type(message).__name__}: {e})")
        return None


def check_error(reply, status, code, what, field=None, words=()):
    """A JSON error: the HTTP status, its gRPC code (None: any), http_status, the field (when
    given) and words of the message or field."""
    err = reply.error()
    text = f"{err.get('message', '')} {err.get('field', '')}"
    ok = (reply.status == status and (err.get("code") == code if code else bool(err.get("code")))
          and err.get("http_status") == status
          and (field is None or err.get("field") == field) and all(w in text for w in words)
          and (reply.headers.get("Content-Type") or "").startswith("application/json"))
    check(ok, f"{what}: {status} {code}" + (f" field {field}" if field else "") +
          (f" naming {list(words)}" if words else "") + f" ({reply.brief()})")
    return err


def read_log_events(log, offset, name):
    with open(log, "rb") as f:
        f.seek(offset)
        lines = f.read().decode(errors="replace").splitlines()
    out = []
    for line in lines:
        if line.startswith("{"):
            try:
                doc = json.loads(line)
            except ValueError:
                continue
            if doc.get("event") == name:
                out.append(doc)
    return out


def start_http_server(args, log):
    """A wheelset-server with --http: (process, gRPC port, the http_listening log line)."""
    offset = os.path.getsize(log) if os.path.exists(log) else 0
    proc, grpc_port = start_server(args, log, STARTUP_TIMEOUT_S)
    deadline = time.monotonic() + STARTUP_TIMEOUT_S
    while time.monotonic() < deadline and proc.poll() is None:
        found = read_log_events(log, offset, "http_listening")
        if found:
            return proc, grpc_port, found[0]
        time.sleep(POLL_S)
    stop_server(proc, SHUTDOWN_TIMEOUT_S)
    sys.exit(f"the server logged no http_listening line: {open(log).read()[-2000:]}")


def wait_job(api, job_id, states=FINAL_STATES, timeout_s=JOB_TIMEOUT_S):
    deadline = time.monotonic() + timeout_s
    job = {}
    while time.monotonic() < deadline:
        r = api.get(f"/api/jobs/{job_id}")
        job = (r.json or {}).get("job", {}) if r.status == 200 else {}
        if job.get("state") in states:
            return job
        time.sleep(POLL_S)
    return job


def started_job(api, request, what):
    r = api.post("/api/jobs", request)
    job = (r.json or {}).get("job", {}) if r.status == 201 else {}
    check(r.status == 201 and job.get("job_id", "").startswith("job-"), f"POST /api/jobs {what}: 201 and a job ({r.brief()})")
    return job.get("job_id", MISSING_JOB), job


# ---------------------------------------------------------------------------------------------
# Start-up


def refused(args, what, words):
    try:
        p = subprocess.run([SERVER, *args], capture_output=True, text=True, timeout=REFUSAL_TIMEOUT_S)
    except subprocess.TimeoutExpired:
        check(False, f"{what}: refused at start-up (it served instead)")
        return
    check(p.returncode == 2 and all(w in p.stderr for w in words),
          f"{what}: exit 2 naming {words} ({p.returncode}: {p.stderr.strip()[:240]})")


def check_start_up_refusals(work):
    store = os.path.join(work, "refused.db")
    base = ["--listen", "127.0.0.1:0", "--store", store]
    refused([*base, "--http", "0.0.0.0:0"], "--http 0.0.0.0:0 without TLS or --insecure", ["--http", "--insecure"])
    refused([*base, "--http", "127.0.0.1.example.org:0"], "--http on a name starting with '127.' (beyond loopback)",
            ["--http", "--insecure"])
    refused([*base, "--http", "0.0.0.0:0", "--insecure"], "--http 0.0.0.0:0 --insecure with a store without users",
            ["--open"])
    refused([*base, "--http", "127.0.0.1:0", "--max-http-clients", "0"], "--max-http-clients 0", ["--max-http-clients"])
    refused([*base, "--http", "127.0.0.1:0", "--max-http-clients", "1025"], "--max-http-clients 1025",
            ["--max-http-clients"])
    refused([*base, "--http"], "--http without an address", ["--http"])


# ---------------------------------------------------------------------------------------------
# The main server: an open store on loopback, its own dashboard directory


def make_site(work):
    """A dashboard directory of our own (exact bytes to compare), a secret beside it and a symlink
    from it to the secret."""
    site = os.path.join(work, "site")
    os.makedirs(os.path.join(site, "sub"))
    files = {"index.html": b"<!doctype html><title>test dashboard</title><script type=\"module\" src=\"app.js\"></script>\n",
             "app.js": b"export const answer = 42;\n", "style.css": b"body { color: black; }\n",
             "sub/data.json": b"{\"a\": 1}\n", "image.svg": b"<svg xmlns=\"http://www.w3.org/2000/svg\"/>\n"}
    for name, data in files.items():
        with open(os.path.join(site, name), "wb") as f:
            f.write(data)
    with open(os.path.join(work, "secret.txt"), "w") as f:
        f.write(SECRET + "\n")
    os.symlink(os.path.join(work, "secret.txt"), os.path.join(site, "link.txt"))
    return site, files


def check_static(api, files):
    r = api.get("/")
    check(r.status == 200 and r.body == files["index.html"] and (r.headers.get("Content-Type") or "").startswith("text/html")
          and "no-cache" in (r.headers.get("Cache-Control") or ""),
          f"GET /: index.html, text/html, Cache-Control no-cache ({r.status} {r.headers.get('Content-Type')} "
          f"{r.headers.get('Cache-Control')})")
    for path, kind in (("/index.html", "text/html"), ("/app.js", "javascript"), ("/style.css", "text/css"),
                       ("/sub/data.json", "application/json"), ("/image.svg", "image/svg+xml")):
        r = api.get(path)
        check(r.status == 200 and r.body == files[path[1:]] and kind in (r.headers.get("Content-Type") or ""),
              f"GET {path}: the file, {kind} ({r.status} {r.headers.get('Content-Type')})")
    r = api.get("/no-such-file.js")
    check(r.status == 404, f"GET /no-such-file.js: 404 ({r.status})")
    for path in ("/../secret.txt", "/sub/../../secret.txt", "/%2e%2e/secret.txt", "/%2E%2E%2Fsecret.txt",
                 "/sub/%2e%2e/%2e%2e/secret.txt", "/..%2fsecret.txt", "/link.txt", "/.."):
        r = api.get(path)
        check(r.status in (400, 403, 404) and SECRET.encode() not in r.body,
              f"GET {path}: refused, nothing outside the dashboard directory ({r.status})")
    # A raw request line too (no client-side normalisation at all).
    with socket.create_connection(("127.0.0.1", api.port), timeout=HTTP_TIMEOUT_S) as s:
        s.sendall(f"GET /../../secret.txt HTTP/1.1\r\nHost: 127.0.0.1:{api.port}\r\nConnection: close\r\n\r\n".encode())
        raw = b""
        while chunk := s.recv(65536):
            raw += chunk
    check(raw.startswith(b"HTTP/1.1 4") and SECRET.encode() not in raw,
          f"a raw GET /../../secret.txt: a 4xx, no secret ({raw[:40]!r})")


def check_request_guards(api, grpc_stub):
    port = api.port
    # DNS rebinding: on loopback the Host must be a loopback name.
    for host in ("localhost:%d" % port, "[::1]:%d" % port, "127.0.0.2:%d" % port):
        r = api.get("/api/health", headers={"Host": host})
        check(r.status == 200, f"Host {host}: served ({r.status})")
    for host in ("evil.example:%d" % port, "127.0.0.1.evil.example:%d" % port, "evil.example"):
        r = api.get("/api/health", headers={"Host": host})
        check(r.status == 421, f"Host {host}: 421 ({r.brief()})")
        r = api.get("/", headers={"Host": host})
        check(r.status == 421, f"GET / with Host {host}: 421 ({r.status})")
    # Cross-site requests: a foreign Origin is refused (and starts nothing); our own is served.
    before = len(grpc_stub.ListJobs(pb.ListJobsRequest(page_size=500), timeout=RPC_TIMEOUT_S).jobs)
    for origin in ("http://evil.example", "null", f"http://127.0.0.1:{port + 1}"):
        check_error(api.get("/api/jobs", headers={"Origin": origin}), 403, None, f"GET with Origin {origin}")
        check_error(api.post("/api/jobs", TINY_STUDY, headers={"Origin": origin}), 403, None,
                    f"POST /api/jobs with Origin {origin}")
    after = len(grpc_stub.ListJobs(pb.ListJobsRequest(page_size=500), timeout=RPC_TIMEOUT_S).jobs)
    check(after == before, f"... no job started by a cross-site POST ({before} -> {after} jobs)")
    r = api.get("/api/jobs", headers={"Origin": api.origin})
    check(r.status == 200, f"GET with the server's own Origin {api.origin}: 200 ({r.status})")
    r = api.call("OPTIONS", "/api/jobs", headers={"Origin": "http://evil.example", "Access-Control-Request-Method": "POST",
                                                  "Access-Control-Request-Headers": "content-type"})
    check(not any(k.lower().startswith("access-control-allow") for k in r.headers.keys()),
          f"a CORS preflight is never answered ({r.status}, {dict(r.headers)})")
    # CSRF: POST and DELETE need application/json.
    # What a cross-site form can send: text/plain, a urlencoded or a multipart form (a valid one).
    form = b'--x\r\nContent-Disposition: form-data; name="study"\r\n\r\n{}\r\n--x--\r\n'
    for ct, body in (("text/plain", json.dumps(TINY_STUDY).encode()), ("application/x-www-form-urlencoded", b"study=1"),
                     ("multipart/form-data; boundary=x", form), (None, json.dumps(TINY_STUDY).encode())):
        r = api.call("POST", "/api/jobs", body=body, content_type=ct)
        check_error(r, 415, None, f"POST /api/jobs with Content-Type {ct}")
    r = api.call("DELETE", f"/api/jobs/{MISSING_JOB}", content_type=None)
    check(r.status == 415, f"DELETE without Content-Type: 415 ({r.brief()})")
    after = len(grpc_stub.ListJobs(pb.ListJobsRequest(page_size=500), timeout=RPC_TIMEOUT_S).jobs)
    check(after == before, f"... no job started by a POST without application/json ({before} -> {after} jobs)")
    r = api.post("/api/rpc/Evaluate", EVALUATE, headers={"Content-Type": "application/json; charset=utf-8"})
    check(r.status == 200, f"Content-Type application/json; charset=utf-8: accepted ({r.brief()})")
    # Bodies over the limit.
    r = api.call("POST", "/api/jobs", body=b" " * (MAX_BODY_BYTES + 1))
    check_error(r, 413, None, "a body of 16 MiB + 1 byte")
    # Methods and routes.
    for method, path, allowed in (("PUT", "/api/jobs", {"GET", "POST"}), ("POST", "/api/health", {"GET"}),
                                  ("GET", f"/api/jobs/{MISSING_JOB}/cancel", {"POST"}),
                                  ("PATCH", f"/api/jobs/{MISSING_JOB}", {"GET", "DELETE"}),
                                  ("GET", "/api/rpc/Evaluate", {"POST"}), ("DELETE", "/api/model-info", {"GET"})):
        r = api.call(method, path, body=b"{}" if method != "GET" else None)
        allow = {m.strip() for m in (r.headers.get("Allow") or "").split(",")}
        check(r.status == 405 and allowed <= allow and r.error().get("http_status") == 405,
              f"{method} {path}: 405, Allow {sorted(allowed)} ({r.status}, Allow {r.headers.get('Allow')}, {r.body[:120]!r})")
    for path in ("/api/nope", "/api/jobs/x/y/z", "/api/"):
        check_error(api.get(path), 404, "NOT_FOUND", f"GET {path} (an unknown route)")
    check_error(api.post("/api/rpc/NoSuchMethod", {}), 404, "NOT_FOUND", "POST /api/rpc/NoSuchMethod", words=["NoSuchMethod"])


def check_rpc_route(api, stub, log):
    calls_before = logged_calls(log, "Evaluate")
    r = api.post("/api/rpc/Evaluate", EVALUATE)
    g = stub.Evaluate(json_format.ParseDict(EVALUATE, pb.EvaluateRequest()), timeout=RPC_TIMEOUT_S)
    if r.status == 200:
        h = parsed(r.json, pb.EvaluateResponse()) or pb.EvaluateResponse()
        check(dict(h.values) == dict(g.values) and h.case_json == g.case_json and h.model_version == g.model_version
              and h.static_friction == g.static_friction and h.speed_m_s == g.speed_m_s and len(h.values) == 2,
              f"POST /api/rpc/Evaluate: the gRPC Evaluate's values, case and model bit for bit ({dict(h.values)} / "
              f"{dict(g.values)})")
        check(isinstance(r.json.get("values", {}).get("traction_force_rms_n"), float) and "case_json" in r.json
              and "cached" in r.json, "... proto field names, numbers as JSON numbers")
    else:
        check(False, f"POST /api/rpc/Evaluate: 200 ({r.brief()})")
    check(logged_calls(log, "Evaluate") >= calls_before + 2, "... logged as an Evaluate RPC like the gRPC call")
    bad = {"case": {"line_spacing_hz": -1}, "outputs": ["traction_force_rms_n"]}
    check_error(api.post("/api/rpc/Evaluate", bad), 400, "INVALID_ARGUMENT", "Evaluate with line_spacing_hz -1",
                field="case.line_spacing_hz", words=["Invalid input", "-1"])
    check_error(api.post("/api/rpc/Evaluate", {"case": {"line_spacing": 0.5}, "outputs": ["traction_force_rms_n"]}), 400,
                "INVALID_ARGUMENT", "Evaluate with an unknown JSON field", words=["line_spacing"])
    check_error(api.post("/api/rpc/Evaluate", {"case": {"line_spacing_hz": "fast"}, "outputs": ["traction_force_rms_n"]}),
                400, "INVALID_ARGUMENT", "Evaluate with a string for a number", words=["line_spacing_hz"])
    check_error(api.post("/api/rpc/Evaluate", b'{"case": {"line_spacing_hz": 0.5'), 400, "INVALID_ARGUMENT",
                "Evaluate with malformed JSON")
    check_error(api.post("/api/rpc/Evaluate", {"outputs": ["no_such_output"]}), 400, "INVALID_ARGUMENT",
                "Evaluate of an unknown output", words=["no_such_output"])
    check_error(api.post("/api/rpc/Evaluate", OVER_BUDGET), 429, "RESOURCE_EXHAUSTED",
                "Evaluate over the call's work budget", words=["--max-call-seconds", "duration_s"])
    for method, route in (("WatchJob", "/events"), ("GetJobResult", "/result")):
        check_error(api.post(f"/api/rpc/{method}", {"job_id": MISSING_JOB}), 400, "INVALID_ARGUMENT",
                    f"POST /api/rpc/{method} (a streaming method)", words=[route])
    r = api.post("/api/rpc/GetModelInfo", {})
    info = stub.GetModelInfo(pb.GetModelInfoRequest(), timeout=RPC_TIMEOUT_S)
    check(r.status == 200 and parsed(r.json, pb.GetModelInfoResponse()) == info,
          f"POST /api/rpc/GetModelInfo: the gRPC answer ({r.status})")


def check_model_info(api, stub):
    r = api.get("/api/health")
    check(r.status == 200 and r.json == {"status": "SERVING"}, f"GET /api/health: SERVING ({r.brief()})")
    r = api.get("/api/model-info")
    info = stub.GetModelInfo(pb.GetModelInfoRequest(), timeout=RPC_TIMEOUT_S)
    doc = r.json or {}
    check(r.status == 200 and parsed(doc, pb.GetModelInfoResponse()) == info,
          f"GET /api/model-info: the gRPC GetModelInfo ({r.status})")
    check(doc.get("caller_name") == "" and doc.get("caller_role") == "admin",
          f"... an open store: caller_name '' (printed), caller_role admin ({doc.get('caller_name')!r}, {doc.get('caller_role')!r})")
    check("numeric_case_fields" in doc and "default_case_json" in doc and "limits" in doc
          and all("name" in o and "unit" in o for o in doc.get("outputs", [])), "... proto field names (snake_case)")
    return doc


def check_job_json(api, job_id):
    """Protobuf's JSON mapping as the spec fixes it, on a job just started."""
    r = api.get(f"/api/jobs/{job_id}")
    job = (r.json or {}).get("job", {})
    check(r.status == 200 and job.get("kind") == "JOB_KIND_OPTIMISATION" and job.get("state", "").startswith("JOB_STATE_"),
          f"GET /api/jobs/ID: enums as their names ({job.get('kind')}, {job.get('state')})")
    check(all(isinstance(job.get(k), str) and job[k].isdigit() for k in ("created_unix_ms", "started_unix_ms",
                                                                          "finished_unix_ms", "last_sequence"))
          and num(job["created_unix_ms"]) > 0,
          f"... int64 as JSON strings, zeros printed ({ {k: job.get(k) for k in ('created_unix_ms', 'finished_unix_ms')} })")
    check(job.get("error_message") == "" and job.get("rerun_of") == "" and "owner" in job and "request" in job
          and job["request"].get("optimisation", {}).get("max_iterations") == 3,
          "... empty strings printed, the request with proto field names")


# ---------------------------------------------------------------------------------------------
# Server-Sent Events


def check_stream_framing(events, job_id, what):
    """Job events 1..N with id = sequence, then `end`; returns the job events' data."""
    jobs = [e for e in events if e.get("event") == "job"]
    datas = [load(e.get("data")) for e in jobs]
    seqs = [num(d.get("sequence", "0")) for d in datas]
    check(bool(jobs) and all(e["_order"] == ["id", "event", "data"] for e in jobs)
          and all(e.get("id") == str(s) for e, s in zip(jobs, seqs)) and all(d.get("job_id") == job_id for d in datas)
          and all(isinstance(d.get("sequence"), str) for d in datas),
          f"{what}: each event `id: <sequence>`, `event: job`, `data: <JobEvent JSON>` ({len(jobs)} events, "
          f"first {jobs[0] if jobs else None})")
    check(events and events[-1].get("event") == "end" and events[-1].get("data") == "{}" and len(events) == len(jobs) + 1,
          f"{what}: `event: end`, `data: {{}}` after the job's events, nothing else ({[e.get('event') for e in events][-3:]})")
    check(datas and datas[-1].get("state") in FINAL_STATES, f"{what}: the last job event carries the final state "
                                                           f"({datas[-1].get('state') if datas else None})")
    return seqs


def check_events(api, job_id):
    """The finished optimisation's events: framing, contiguous sequences, resume."""
    s = EventStream(api, f"/api/jobs/{job_id}/events")
    check(s.status == 200 and (s.headers.get("Content-Type") or "").startswith("text/event-stream"),
          f"GET /events: 200 text/event-stream ({s.status} {s.headers.get('Content-Type')})")
    t0 = time.monotonic()
    events = s.rest()
    seqs = check_stream_framing(events, job_id, "the optimisation's stream")
    n = len(seqs)
    check(seqs == list(range(1, n + 1)) and n >= 3, f"... sequences 1..{n}, contiguous ({seqs})")
    check(s.closed and time.monotonic() - t0 < SSE_READ_TIMEOUT_S, "... the stream closes after `end`")
    k = max(1, n // 2)
    for what, path, headers in (("Last-Event-ID", f"/api/jobs/{job_id}/events", {"Last-Event-ID": str(k)}),
                                ("?after", f"/api/jobs/{job_id}/events?after={k}", None),
                                ("Last-Event-ID over ?after", f"/api/jobs/{job_id}/events?after=1",
                                 {"Last-Event-ID": str(k)})):
        r = EventStream(api, path, headers)
        again = r.rest()
        got = [num(e.get("id", "0")) for e in again if e.get("event") == "job"]
        check(r.status == 200 and got == list(range(k + 1, n + 1)) and again and again[-1].get("event") == "end",
              f"resume with {what} {k}: events {k + 1}..{n} exactly, then end ({r.status}: {got})")
    # At a finished job's last event WatchJob sends that event again (JobManager::waitEvents); the
    # gateway passes on only events after Last-Event-ID, so a reconnect sees none twice: just end.
    r = EventStream(api, f"/api/jobs/{job_id}/events", {"Last-Event-ID": str(n)})
    again = r.rest()
    repeated = [num(e.get("id")) for e in again if e.get("event") == "job"]
    check(r.status == 200 and repeated == [] and again and again[-1].get("event") == "end" and r.closed,
          f"resume after the last event of a finished job: no event again, then end, the stream "
          f"closes ({[e.get('event') for e in again]}, ids {repeated})")
    r = api.get(f"/api/jobs/{job_id}/events?after=abc")
    check(r.status == 400, f"GET /events?after=abc: 400 ({r.brief()})")
    r = api.get(f"/api/jobs/{MISSING_JOB}/events")
    check_error(r, 404, "NOT_FOUND", "GET /events of an unknown job (before the first byte: JSON)")
    return n


def check_live_cancel(api):
    """A long study: events while it runs, the watcher bound, 409s while it runs, a left stream
    freeing its watcher, the cancel seen live."""
    job_id, _ = started_job(api, LONG_STUDY, "a long study")
    a = EventStream(api, f"/api/jobs/{job_id}/events")
    first = None
    while (e := a.next()) is not None:
        d = load(e.get("data")) if e.get("event") == "job" else {}
        if num(d.get("evaluations_done", "0")) > 0:
            first = d
            break
    job = api.get(f"/api/jobs/{job_id}").json or {}
    check(first is not None and num(first.get("evaluations_total", "0")) == 20000
          and job.get("job", {}).get("state") == "JOB_STATE_RUNNING",
          f"a running study's progress arrives live (evaluations {first and first.get('evaluations_done')} of "
          f"{first and first.get('evaluations_total')}; the job {job.get('job', {}).get('state')})")
    b = EventStream(api, f"/api/jobs/{job_id}/events")
    check(b.status == 200 and b.next() is not None, f"a second stream ({MAX_WATCHERS} = --max-watchers): served")
    c = EventStream(api, f"/api/jobs/{job_id}/events")
    check(c.status == 429, f"a third stream over --max-watchers {MAX_WATCHERS}: 429 before the first byte ({c.status})")
    check_error(api.delete(f"/api/jobs/{job_id}"), 409, "FAILED_PRECONDITION", "DELETE of a running job")
    check_error(api.get(f"/api/jobs/{job_id}/table"), 409, "FAILED_PRECONDITION", "the table of a running study (no result)")
    check_error(api.post(f"/api/jobs/{job_id}/rerun"), 409, "FAILED_PRECONDITION", "rerun of a running job")
    r = api.get(f"/api/jobs/{job_id}/study.csv")
    check(r.status == 409, f"study.csv of a running study: 409 ({r.brief()})")
    # The client of b leaves: its watcher is freed at the stream's next write.
    b.close()
    deadline, d = time.monotonic() + WATCHER_RELEASE_S, None
    while time.monotonic() < deadline:
        d = EventStream(api, f"/api/jobs/{job_id}/events")
        if d.status == 200:
            break
        time.sleep(POLL_S * 4)
    check(d is not None and d.status == 200, f"a stream left by its client frees its watcher within {WATCHER_RELEASE_S} s "
                                             f"({d and d.status})")
    t0 = time.monotonic()
    r = api.post(f"/api/jobs/{job_id}/cancel")
    state = (r.json or {}).get("job", {}).get("state")
    check(r.status == 200 and state in ("JOB_STATE_RUNNING", "JOB_STATE_CANCELLED"),
          f"POST /cancel of a running study: 200, the job ({r.status} {state})")
    rest = a.rest()
    took = time.monotonic() - t0
    last = [load(e.get("data")) for e in rest if e.get("event") == "job"][-1:]
    check(last and last[0].get("state") == "JOB_STATE_CANCELLED" and rest[-1].get("event") == "end" and took < CANCEL_TIMEOUT_S,
          f"... the stream shows CANCELLED live, then end, in {took:.2f} s ({last[0].get('state') if last else None})")
    if d is not None and d.status == 200:
        tail = d.rest()
        check(tail and tail[-1].get("event") == "end", "... every open stream of the job ends")
    for s in (a, c):
        s.close()
    job = wait_job(api, job_id)
    rows = api.get(f"/api/jobs/{job_id}/table?limit=1")
    total = (rows.json or {}).get("total_rows", -1)
    check(job.get("state") == "JOB_STATE_CANCELLED" and rows.status == 200 and 0 < total < 20000,
          f"the cancelled study's table: its partial rows ({job.get('state')}, {total} rows)")
    r = api.delete(f"/api/jobs/{job_id}")
    doc = r.json or {}
    check(r.status == 200 and doc.get("job", {}).get("job_id") == job_id and num(doc.get("events_deleted", "0")) > 0
          and isinstance(doc.get("events_deleted"), str),
          f"DELETE of the cancelled study: 200, its events deleted ({r.brief()[:200]})")
    check_error(api.get(f"/api/jobs/{job_id}"), 404, "NOT_FOUND", "GET of the deleted job")
    check_error(api.delete(f"/api/jobs/{job_id}"), 404, "NOT_FOUND", "DELETE of the deleted job")


# ---------------------------------------------------------------------------------------------
# The study table against its CSV


def csv_rows(path):
    header, rows = csv_table(path)
    n_in = 2
    out = []
    for r in rows:
        out.append([float(c) if c != "" else None for c in r[:-1]] + [r[-1]])
    return header, out, n_in


def same_rows(json_rows, csv_rows_):
    """Table rows (JSON: numbers, null, the error text) equal to CSV rows; the CSV writes commas and
    newlines of an error as ';'."""
    if len(json_rows) != len(csv_rows_):
        return False
    for j, c in zip(json_rows, csv_rows_):
        if len(j) != len(c) or j[:-1] != c[:-1]:
            return False
        if (j[-1] or "").replace(",", ";").replace("\n", ";") != c[-1]:
            return False
    return True


def table(api, job_id, query, sample=False):
    path = f"/api/jobs/{job_id}/table" + ("/sample" if sample else "")
    r = api.get(path + ("?" + query if query else ""))
    return r, (r.json or {}) if r.status == 200 else {}


def check_table(api, job_id, csv_path, info):
    header, rows, n_in = csv_rows(csv_path)
    col = {name: i for i, name in enumerate(header)}
    check(len(rows) == TABLE_ROWS and sum(1 for r in rows if r[-1]) > 0 and sum(1 for r in rows if not r[-1]) > 0,
          f"the study's CSV: {TABLE_ROWS} rows, some failed ({len(rows)} rows)")
    r, doc = table(api, job_id, "")
    units = {o["name"]: o["unit"] for o in info.get("outputs", [])}
    columns = doc.get("columns", [])
    check(r.status == 200 and [c.get("name") for c in columns] == header
          and [c.get("role") for c in columns] == ["input"] * n_in + ["output"] * (len(header) - n_in - 1) + ["error"]
          and all(c.get("unit") == units[c["name"]] for c in columns if c.get("role") == "output"),
          f"GET /table: the CSV's columns, roles, the outputs' units ({r.status}: {columns})")
    check(doc.get("job_id") == job_id and doc.get("total_rows") == TABLE_ROWS and doc.get("matched_rows") == TABLE_ROWS
          and doc.get("offset") == 0 and same_rows(doc.get("rows", []), rows[:DEFAULT_TABLE_LIMIT]),
          f"... the first {DEFAULT_TABLE_LIMIT} rows, as the CSV's (job order, failed rows with null outputs) "
          f"({doc.get('total_rows')}, {doc.get('matched_rows')}, {len(doc.get('rows', []))} rows)")
    failed_row = next((j for j in doc.get("rows", []) if j and j[-1]), None)
    check(failed_row is not None and failed_row[n_in] is None and "Outside the model's domain" in failed_row[-1],
          f"... a failed row: null outputs, its error ({failed_row})")
    for query, expected, what in (
            ("offset=100", rows[100:], "offset 100: the rest"),
            ("offset=37&limit=11", rows[37:48], "offset 37, limit 11"),
            (f"limit={MAX_TABLE_LIMIT}", rows, f"limit {MAX_TABLE_LIMIT}"),
            ("offset=150", [], "offset at the end: no rows"),
            ("offset=1000", [], "offset past the end: no rows")):
        r, d = table(api, job_id, query)
        check(r.status == 200 and same_rows(d.get("rows", []), expected) and d.get("matched_rows") == TABLE_ROWS,
              f"/table?{query}: {what} ({r.status}, {len(d.get('rows', []))} rows)")

    def ok_rows(rs):
        return [x for x in rs if not x[-1]]

    def value(name):
        return lambda x: x[col[name]]

    # Sorts (stable: ties keep the job's order) against Python's stable sort.
    for name, order in (("traction_force_rms_n", "asc"), ("traction_force_rms_n", "desc"), ("stationary_creepage", "asc"),
                        ("stationary_creepage", "desc"), ("coupling_damping_degree", "desc"), ("speed_m_s", "desc")):
        expected = sorted(ok_rows(rows), key=value(name), reverse=order == "desc")
        r, d = table(api, job_id, f"sort={name}&order={order}&failed=exclude&limit={MAX_TABLE_LIMIT}")
        check(r.status == 200 and same_rows(d.get("rows", []), expected) and d.get("matched_rows") == len(expected),
              f"/table sorted by {name} {order}, failed rows excluded: Python's stable sort ({r.status}, "
              f"{len(d.get('rows', []))} rows)")
    # With the failed rows (null outputs): the others sorted, the nulls together at one end, in job order.
    r, d = table(api, job_id, f"sort=traction_force_rms_n&order=asc&limit={MAX_TABLE_LIMIT}")
    got = d.get("rows", [])
    nulls = [i for i, x in enumerate(got) if x[col["traction_force_rms_n"]] is None]
    failed = [x for x in rows if x[-1]]
    contiguous = nulls == list(range(len(got) - len(nulls), len(got))) or nulls == list(range(len(nulls)))
    check(r.status == 200 and len(got) == TABLE_ROWS and contiguous and same_rows([got[i] for i in nulls], failed)
          and same_rows([x for x in got if x[col["traction_force_rms_n"]] is not None],
                        sorted(ok_rows(rows), key=value("traction_force_rms_n"))),
          f"/table sorted by an output with failed rows: sorted, the nulls together at one end ({len(nulls)} nulls)")
    # Filters: inclusive bounds, an open side, two at once, on an output, with the failed switch.
    in_range = lambda name, lo, hi: lambda x: (x[col[name]] is not None and (lo is None or x[col[name]] >= lo)  # noqa: E731
                                               and (hi is None or x[col[name]] <= hi))
    cases = [("filter=speed_m_s:10:20", [in_range("speed_m_s", 10, 20)], None),
             ("filter=speed_m_s::15", [in_range("speed_m_s", None, 15)], None),
             ("filter=speed_m_s:30:", [in_range("speed_m_s", 30, None)], None),
             ("filter=speed_m_s:10:20&filter=coupling_damping_degree:0.1:0.2",
              [in_range("speed_m_s", 10, 20), in_range("coupling_damping_degree", 0.1, 0.2)], None),
             ("filter=traction_force_rms_n:100:", [in_range("traction_force_rms_n", 100, None)], None),
             ("failed=only", [lambda x: bool(x[-1])], None),
             ("failed=exclude", [lambda x: not x[-1]], None),
             ("failed=include", [], None),
             ("filter=speed_m_s:20:30&failed=only", [in_range("speed_m_s", 20, 30), lambda x: bool(x[-1])], None),
             ("filter=speed_m_s:5:20&sort=traction_force_rms_n&order=desc&offset=3&limit=4",
              [in_range("speed_m_s", 5, 20)], (value("traction_force_rms_n"), True, 3, 4))]
    for query, preds, how in cases:
        expected = [x for x in rows if all(p(x) for p in preds)]
        matched = len(expected)
        if how:
            key, reverse, off, lim = how
            expected = sorted(expected, key=key, reverse=reverse)[off:off + lim]
        r, d = table(api, job_id, query + ("" if how else f"&limit={MAX_TABLE_LIMIT}"))
        check(r.status == 200 and same_rows(d.get("rows", []), expected) and d.get("matched_rows") == matched
              and d.get("total_rows") == TABLE_ROWS and matched > 0,
              f"/table?{query}: {matched} matched, the CSV's rows ({r.status}, matched {d.get('matched_rows')}, "
              f"{len(d.get('rows', []))} rows)")
    # Bad queries: 400 naming the parameter or column.
    for query, words in (("sort=no_such_column", ["no_such_column"]), ("filter=no_such_column:1:2", ["no_such_column"]),
                         ("order=sideways&sort=speed_m_s", ["order"]), ("failed=maybe", ["failed"]),
                         ("limit=0", ["limit"]), (f"limit={MAX_TABLE_LIMIT + 1}", ["limit"]), ("offset=-1", ["offset"]),
                         ("limit=ten", ["limit"]), ("filter=speed_m_s", ["filter"]), ("filter=speed_m_s:a:b", ["filter"])):
        r, _ = table(api, job_id, query)
        check_error(r, 400, "INVALID_ARGUMENT", f"/table?{query}", words=words)
    # The sample: at most max_rows, evenly spaced over the matched rows, the first and last included.
    for query, matched in (("max_rows=10", rows), ("max_rows=7&failed=exclude", ok_rows(rows)),
                           ("max_rows=5&sort=traction_force_rms_n&order=desc&failed=exclude",
                            sorted(ok_rows(rows), key=value("traction_force_rms_n"), reverse=True)),
                           ("max_rows=2", rows), (f"max_rows={MAX_SAMPLE_ROWS}", rows), ("", rows)):
        r, d = table(api, job_id, query, sample=True)
        got = d.get("rows", [])
        limit = int(query.split("max_rows=")[1].split("&")[0]) if "max_rows=" in query else 2000
        positions, i = [], 0
        for x in got:  # a subsequence of the matched rows, in their order
            while i < len(matched) and not same_rows([x], [matched[i]]):
                i += 1
            positions.append(i)
            i += 1
        ok = (r.status == 200 and 0 < len(got) <= min(limit, len(matched)) and positions and positions[-1] < len(matched)
              and positions[0] == 0 and positions[-1] == len(matched) - 1 and "stride" in d
              and d.get("matched_rows") == len(matched))
        if len(matched) <= limit:
            ok = ok and len(got) == len(matched)
        check(ok, f"/table/sample?{query}: {len(got)} rows of {len(matched)}, first and last included, in order "
                  f"(stride {d.get('stride')}, positions {positions[:4]}...{positions[-2:]})")
    for query in ("max_rows=0", f"max_rows={MAX_SAMPLE_ROWS + 1}", "max_rows=x", "sort=nope"):
        r, _ = table(api, job_id, query, sample=True)
        check_error(r, 400, "INVALID_ARGUMENT", f"/table/sample?{query}")


def check_study_routes(api, stub, job_id, grpc_address, work, info):
    out = os.path.join(work, "job_get")
    g = subprocess.run([CLI, "job", "get", job_id, "--server", grpc_address, "--out-dir", out], capture_output=True,
                       text=True, timeout=COMMAND_TIMEOUT_S)
    csv_path = os.path.join(out, "study.csv")
    check(g.returncode == 0 and os.path.exists(csv_path), f"wheelset job get --out-dir: study.csv ({g.stderr.strip()[-200:]})")
    if not os.path.exists(csv_path):
        return
    with open(csv_path, "rb") as f:
        cli_csv = f.read()
    r = api.get(f"/api/jobs/{job_id}/study.csv")
    check(r.status == 200 and r.body == cli_csv, f"GET /study.csv: byte-identical to `wheelset job get --out-dir`'s "
                                                 f"({r.status}, {len(r.body)} / {len(cli_csv)} bytes)")
    check((r.headers.get("Content-Type") or "").startswith("text/csv")
          and r.headers.get("Content-Disposition") == f'attachment; filename="{job_id}-study.csv"'
          and (r.headers.get("Transfer-Encoding") or "").lower() == "chunked",
          f"... text/csv, attachment named {job_id}-study.csv, chunked ({r.headers.get('Content-Type')}, "
          f"{r.headers.get('Content-Disposition')}, {r.headers.get('Transfer-Encoding')})")
    check_table(api, job_id, csv_path, info)
    # The result as JSON against gRPC GetJobResult's chunks.
    data = b"".join(c.data for c in stub.GetJobResult(pb.GetJobResultRequest(job_id=job_id), timeout=RPC_TIMEOUT_S))
    grpc_result = pb.JobResult.FromString(data)
    r = api.get(f"/api/jobs/{job_id}/result")
    check(r.status == 200 and parsed(r.json, pb.JobResult()) == grpc_result
          and len(grpc_result.study.rows) == TABLE_ROWS,
          f"GET /result: the gRPC GetJobResult's JobResult ({r.status}, {len(r.body)} bytes)")
    r = api.get(f"/api/jobs/{job_id}")
    job = (r.json or {}).get("job", {})
    check(r.status == 200 and len(job.get("result", {}).get("study", {}).get("rows", [])) == TABLE_ROWS
          and num(job.get("result_bytes", "0")) == len(data),
          f"GET /api/jobs/ID of a small result: inline, result_bytes {len(data)} ({job.get('result_bytes')})")


def check_list(api, ids):
    r = api.get("/api/jobs")
    jobs = (r.json or {}).get("jobs", [])
    listed = [j.get("job_id") for j in jobs]
    check(r.status == 200 and set(ids) <= set(listed) and all("request" not in j for j in jobs)
          and all(isinstance(j.get("created_unix_ms"), str) for j in jobs),
          f"GET /api/jobs: every job, summaries, int64 as strings ({len(jobs)} jobs)")
    created = [num(j.get("created_unix_ms", "0")) for j in jobs]
    check(created == sorted(created, reverse=True), "... newest first")
    r = api.get("/api/jobs?with_payload=true")
    check(r.status == 200 and all("request" in j for j in (r.json or {}).get("jobs", [])), "?with_payload=true: requests")
    r1 = api.get("/api/jobs?page_size=1")
    d1 = r1.json or {}
    token = d1.get("next_page_token", "")
    r2 = api.get("/api/jobs?page_size=1&page_token=" + urllib.parse.quote(token))
    d2 = r2.json or {}
    check(r1.status == 200 and len(d1.get("jobs", [])) == 1 and token and r2.status == 200 and len(d2.get("jobs", [])) == 1
          and d2["jobs"][0]["job_id"] == listed[1] and d1["jobs"][0]["job_id"] == listed[0],
          f"?page_size=1 and its next_page_token: the first two jobs ({r1.brief()[:120]})")
    a, b = api.get("/api/jobs?state=succeeded"), api.get("/api/jobs?state=JOB_STATE_SUCCEEDED")
    sa = [j["job_id"] for j in (a.json or {}).get("jobs", [])]
    sb = [j["job_id"] for j in (b.json or {}).get("jobs", [])]
    states = {j.get("state") for j in (a.json or {}).get("jobs", [])}
    check(a.status == 200 and sa == sb and sa and states == {"JOB_STATE_SUCCEEDED"},
          f"?state=succeeded and ?state=JOB_STATE_SUCCEEDED: the same, only succeeded jobs ({len(sa)}, {states})")
    r = api.get("/api/jobs?state=")
    check(r.status == 200 and len((r.json or {}).get("jobs", [])) == len(jobs), "?state= (empty): every job")
    check_error(api.get("/api/jobs?state=done"), 400, "INVALID_ARGUMENT", "?state=done", words=["state"])
    check_error(api.get("/api/jobs?page_size=501"), 400, "INVALID_ARGUMENT", "?page_size=501", words=["page_size"])
    check_error(api.get("/api/jobs?with_payload=maybe"), 400, "INVALID_ARGUMENT", "?with_payload=maybe",
                words=["with_payload"])
    # kind and owner, filtered by the server (this store is open: every owner is "").
    kinds = {}
    for j in jobs:
        kinds.setdefault(j.get("kind"), []).append(j["job_id"])
    for short, full in (("study", "JOB_KIND_STUDY"), ("optimisation", "JOB_KIND_OPTIMISATION")):
        a, b = api.get(f"/api/jobs?kind={short}"), api.get(f"/api/jobs?kind={full}&page_size=1")
        ka = [j["job_id"] for j in (a.json or {}).get("jobs", [])]
        kb = [j["job_id"] for j in (b.json or {}).get("jobs", [])]
        check(a.status == 200 and ka == kinds.get(full, []) and ka and kb == ka[:1],
              f"?kind={short}: only its jobs, newest first, as ?kind={full} ({len(ka)} of {len(jobs)})")
    r = api.get("/api/jobs?kind=study&state=succeeded")
    both = {(j.get("kind"), j.get("state")) for j in (r.json or {}).get("jobs", [])}
    check(r.status == 200 and both <= {("JOB_KIND_STUDY", "JOB_STATE_SUCCEEDED")}, f"?kind=study&state=succeeded ({both})")
    r = api.get("/api/jobs?owner=nobody")
    check(r.status == 200 and (r.json or {}).get("jobs", []) == [], "?owner=nobody: no jobs")
    check_error(api.get("/api/jobs?kind=banana"), 400, "INVALID_ARGUMENT", "?kind=banana", words=["kind", "banana"])
    check_error(api.get("/api/jobs?owner=" + "x" * 65), 400, "INVALID_ARGUMENT", "?owner=<65 characters>",
                words=["owner", "64"])


def check_job_routes(api, opt_id, study_id):
    check_error(api.get(f"/api/jobs/{opt_id}/table"), 409, "FAILED_PRECONDITION", "the table of an optimisation",
                words=["study"])
    check_error(api.get(f"/api/jobs/{opt_id}/table/sample"), 409, "FAILED_PRECONDITION", "the sample of an optimisation")
    r = api.get(f"/api/jobs/{opt_id}/study.csv")
    check_error(r, 409, "FAILED_PRECONDITION", "study.csv of an optimisation")
    check_error(api.post(f"/api/jobs/{opt_id}/cancel"), 409, "FAILED_PRECONDITION", "cancel of a finished job")
    for method, path in (("GET", ""), ("GET", "/table"), ("GET", "/table/sample"), ("GET", "/study.csv"), ("GET", "/result"),
                         ("POST", "/cancel"), ("POST", "/rerun"), ("DELETE", "")):
        r = api.call(method, f"/api/jobs/{MISSING_JOB}{path}", body=b"{}" if method == "POST" else None)
        check_error(r, 404, "NOT_FOUND", f"{method} /api/jobs/<unknown>{path}")
    r = api.post(f"/api/jobs/{study_id}/rerun")
    job = (r.json or {}).get("job", {})
    check(r.status == 201 and job.get("rerun_of") == study_id and job.get("job_id") != study_id,
          f"POST /rerun: 201, a new job re-running it ({r.brief()[:200]})")
    # Bad job requests.
    check_error(api.post("/api/jobs", {"forced": {"case": {"line_spacing_hz": -1}}}), 400, "INVALID_ARGUMENT",
                "POST /api/jobs of a forced job with line_spacing_hz -1", field="case.line_spacing_hz")
    bad = json.loads(json.dumps(TINY_STUDY))
    bad["study"]["base_case"] = {"guidance_stiffness_n_m": -1}
    check_error(api.post("/api/jobs", bad), 400, "INVALID_ARGUMENT", "POST /api/jobs of a study with k_y -1",
                field="base_case.guidance_stiffness_n_m")
    check_error(api.post("/api/jobs", {"study": {"bogus_field": 1}}), 400, "INVALID_ARGUMENT",
                "POST /api/jobs with an unknown JSON field", words=["bogus_field"])
    check_error(api.post("/api/jobs", {"nonsense": {}}), 400, "INVALID_ARGUMENT", "POST /api/jobs of an unknown kind",
                words=["nonsense"])
    check_error(api.post("/api/jobs", b"{\"study\": "), 400, "INVALID_ARGUMENT", "POST /api/jobs with malformed JSON")
    check_error(api.post("/api/jobs", {}), 400, "INVALID_ARGUMENT", "POST /api/jobs of an empty JobRequest")
    r = api.post(f"/api/jobs/{opt_id}/cancel", b"")
    check(r.status in (400, 409), f"POST /cancel with an empty body: a 4xx, not a crash ({r.status})")


def check_main_server(work, site, files):
    log = os.path.join(work, "main.log")
    proc, grpc_port, listening = start_http_server(
        [SERVER, "--listen", "127.0.0.1:0", "--http", "127.0.0.1:0", "--store", os.path.join(work, "main.db"),
         "--dashboard-dir", site, "--workers", "2", "--threads", "1", "--max-watchers", str(MAX_WATCHERS)], log)
    port = listening.get("port", 0)
    check(port > 0 and listening.get("tls") is False and listening.get("dashboard_dir") == site
          and listening.get("address") == "127.0.0.1:0",
          f"http_listening: address, port, tls false, the dashboard directory ({listening})")
    api = Api(port)
    address = f"127.0.0.1:{grpc_port}"
    channel = grpc.insecure_channel(address)
    stub = pb_grpc.WheelsetServiceStub(channel)
    try:
        # The jobs first (they run while the rest is checked).
        opt_id, opt_start = started_job(api, OPTIMISATION, "the quick optimisation")
        check(opt_start.get("finished_unix_ms") == "0" and opt_start.get("state") in ("JOB_STATE_QUEUED", "JOB_STATE_RUNNING"),
              f"... the StartJobResponse: zeros printed, int64 as strings ({opt_start.get('state')}, "
              f"finished {opt_start.get('finished_unix_ms')!r})")
        study_id, _ = started_job(api, TABLE_STUDY, "the table study")
        check_job_json(api, opt_id)
        info = check_model_info(api, stub)
        check_static(api, files)
        check_request_guards(api, stub)
        check_rpc_route(api, stub, log)
        opt = wait_job(api, opt_id)
        study = wait_job(api, study_id)
        check(opt.get("state") == "JOB_STATE_SUCCEEDED" and study.get("state") == "JOB_STATE_SUCCEEDED",
              f"the optimisation and the study succeed ({opt.get('state')} {opt.get('error_message')}, "
              f"{study.get('state')} {study.get('error_message')})")
        check_events(api, opt_id)
        check_study_routes(api, stub, study_id, address, work, info)
        check_job_routes(api, opt_id, study_id)
        check_list(api, [opt_id, study_id])
        check_live_cancel(api)
        # The security headers on every reply so far; no cookie, no CORS answer.
        missing = [(r.status, k) for r in replies for k, v in SECURITY_HEADERS.items() if r.headers.get(k) != v]
        check(not missing and len(replies) > 100, f"the security headers on every reply ({len(replies)} replies; "
                                                  f"missing {missing[:5]})")
        check(not any(r.headers.get("Set-Cookie") or r.headers.get("Access-Control-Allow-Origin") for r in replies),
              "no reply sets a cookie or answers CORS")
        # One log line per request: method, path without the query, status, duration, bytes.
        api.get("/api/jobs?state=running&page_size=3")
        time.sleep(POLL_S)
        lines = read_log_events(log, 0, "http")
        mine = [x for x in lines if x.get("path") == "/api/jobs" and x.get("method") == "GET"]
        check(mine and all("?" not in x.get("path", "") for x in lines) and all(k in mine[-1] for k in
                                                                              ("status", "duration_ms", "bytes"))
              and any(x.get("status") == 404 and x.get("path") == "/api/nope" for x in lines)
              and len(lines) >= len(replies) // 2,
              f"the HTTP log: a line per request, the path without its query ({len(lines)} lines, {mine[-1:]})")
    finally:
        channel.close()
        stop_server(proc, SHUTDOWN_TIMEOUT_S)
    check(proc.returncode == 0, f"SIGTERM: exit 0 ({proc.returncode})")


# ---------------------------------------------------------------------------------------------
# Users over HTTPS beyond loopback; an open server beyond loopback with a missing dashboard


def check_users_server(work):
    store, log = os.path.join(work, "users.db"), os.path.join(work, "users.log")
    tokens = {}
    for name, role in (("vera", "viewer"), ("sam", "submitter"), ("ada", "admin")):
        path = os.path.join(work, name + ".token")
        a = subprocess.run([SERVER, "users", "add", name, "--role", role, "--store", store, "--token-out", path],
                           capture_output=True, text=True, timeout=COMMAND_TIMEOUT_S)
        check(a.returncode == 0, f"users add {name} --role {role} ({a.stderr.strip()})")
        tokens[name] = open(path).read().strip()
    ca = CA(work, "ca")
    cert, key = ca.issue("server", "localhost")
    context = ssl.create_default_context(cafile=ca.cert)
    proc, _, listening = start_http_server(
        [SERVER, "--listen", "127.0.0.1:0", "--http", "0.0.0.0:0", "--store", store, "--tls-cert", cert, "--tls-key", key],
        log)
    port = listening.get("port", 0)
    check(listening.get("tls") is True
          and os.path.realpath(listening.get("dashboard_dir") or "/nowhere") == os.path.realpath(DASHBOARD_SITE),
          f"--http 0.0.0.0:0 with TLS and users: served over TLS, the build tree's dashboard by default ({listening})")
    api = {name: Api(port, token, context) for name, token in tokens.items()}
    anonymous = Api(port, None, context)
    try:
        index = os.path.join(DASHBOARD_SITE, "index.html")
        r = anonymous.get("/")
        if os.path.exists(index):
            with open(index, "rb") as f:
                check(r.status == 200 and r.body == f.read(), f"GET / over HTTPS: the build tree's index.html ({r.status})")
        else:
            check(r.status == 503, f"GET / without the build tree's site: 503 ({r.status})")
        try:
            plain = Api(port).get("/api/health")
            check(plain.status != 200, f"plain HTTP to the HTTPS port: no answer ({plain.status})")
        except (OSError, http.client.HTTPException) as e:
            check(True, f"plain HTTP to the HTTPS port: refused ({type(e).__name__})")
        r = anonymous.get("/api/health")
        check(r.status == 200 and r.json == {"status": "SERVING"}, f"/api/health without a token: SERVING ({r.brief()})")
        check_error(anonymous.get("/api/jobs"), 401, "UNAUTHENTICATED", "GET /api/jobs without a token")
        check_error(Api(port, tokens["sam"][:-1] + "x", context).get("/api/jobs"), 401, "UNAUTHENTICATED", "a wrong token")
        check_error(anonymous.get("/api/jobs", headers={"Authorization": tokens["sam"]}), 401, "UNAUTHENTICATED",
                    "a token without 'Bearer '")
        check_error(anonymous.get("/api/jobs?access_token=" + tokens["ada"]), 401, "UNAUTHENTICATED",
                    "a token in the URL (not taken)")
        for name, role in (("vera", "viewer"), ("sam", "submitter"), ("ada", "admin")):
            doc = api[name].get("/api/model-info").json or {}
            check(doc.get("caller_name") == name and doc.get("caller_role") == role,
                  f"/api/model-info as {name}: caller {name}, role {role} ({doc.get('caller_name')}, {doc.get('caller_role')})")
        err = check_error(api["vera"].post("/api/jobs", TINY_STUDY), 403, "PERMISSION_DENIED", "a viewer starting a job",
                          words=["vera", "viewer"])
        check_error(api["vera"].post("/api/rpc/Evaluate", EVALUATE), 403, "PERMISSION_DENIED", "a viewer's Evaluate")
        job_id, job = started_job(api["sam"], TINY_STUDY, "as a submitter")
        check(job.get("owner") == "sam", f"... the job's owner is sam ({job.get('owner')!r})")
        done = wait_job(api["vera"], job_id)
        check(done.get("state") == "JOB_STATE_SUCCEEDED", f"a viewer follows the job ({done.get('state')})")
        s = EventStream(api["vera"], f"/api/jobs/{job_id}/events")
        events = s.rest()
        check(s.status == 200 and events and events[-1].get("event") == "end", "a viewer's event stream with its token")
        r = api["vera"].get(f"/api/jobs/{job_id}/table")
        check(r.status == 200 and (r.json or {}).get("total_rows") == 2, f"a viewer's table ({r.brief()[:120]})")
        check_error(anonymous.get(f"/api/jobs/{job_id}/table"), 401, "UNAUTHENTICATED",
                    "the table without a token once cached (GetJob first)")
        check_error(anonymous.get(f"/api/jobs/{job_id}/study.csv"), 401, "UNAUTHENTICATED", "study.csv without a token")
        check_error(anonymous.get(f"/api/jobs/{job_id}/events"), 401, "UNAUTHENTICATED", "events without a token")
        check_error(api["vera"].post(f"/api/jobs/{job_id}/rerun"), 403, "PERMISSION_DENIED", "a viewer's rerun")
        check_error(api["sam"].delete(f"/api/jobs/{job_id}"), 403, "PERMISSION_DENIED", "a submitter's DELETE",
                    words=["sam"])
        r = api["ada"].delete(f"/api/jobs/{job_id}")
        check(r.status == 200, f"the admin's DELETE: 200 ({r.brief()[:120]})")
        lines = read_log_events(log, 0, "http")
        check(any(x.get("status") == 401 for x in lines) and any(x.get("status") == 403 for x in lines),
              f"the HTTP log records the refusals ({len(lines)} lines)")
        users = {x.get("user") for x in lines if x.get("path", "").startswith("/api/jobs")}
        check({"vera", "sam", "ada"} <= users,
              f"the HTTP log lines name the user the calls ran as ({sorted(u for u in users if u)})")
        unauthenticated = [x for x in lines if x.get("status") == 401]
        check(unauthenticated and not any("user" in x for x in unauthenticated),
              f"... and none for an unauthenticated request ({len(unauthenticated)} lines)")
        events = [x for x in lines if x.get("path", "").endswith("/events") and x.get("status") == 200]
        check(events and all(x.get("user") == "vera" for x in events),
              f"... an event stream's line too ({[x.get('user') for x in events]})")
        check("vera" in err.get("message", ""), "... a refusal names the user")
        # SIGTERM with a stream open: the server ends it and exits.
        long_id, _ = started_job(api["sam"], LONG_STUDY, "a long study as sam")
        stream = EventStream(api["vera"], f"/api/jobs/{long_id}/events")
        first = stream.next()
        t0 = time.monotonic()
        proc.send_signal(signal.SIGTERM)
        stream.rest()
        try:
            proc.wait(timeout=SHUTDOWN_TIMEOUT_S)
        except subprocess.TimeoutExpired:
            pass
        took = time.monotonic() - t0
        check(first is not None and stream.closed and proc.poll() == 0 and took < SHUTDOWN_TIMEOUT_S,
              f"SIGTERM with an event stream open: the stream ends, exit 0 in {took:.1f} s ({proc.poll()})")
    finally:
        if proc.poll() is None:
            stop_server(proc, SHUTDOWN_TIMEOUT_S)


def check_open_server_from_config(work):
    """An open store beyond loopback with --insecure --open, the options from a --config file; a
    dashboard directory that does not exist: 503 at /, the API served."""
    missing = os.path.join(work, "no-dashboard-here")
    config = os.path.join(work, "server.conf")
    with open(config, "w") as f:
        f.write(f"store = {os.path.join(work, 'open.db')}\nlisten = 127.0.0.1:0\nhttp = 0.0.0.0:0\ninsecure\nopen\n"
                f"dashboard-dir = {missing}\nmax-http-clients = 4\n")
    log = os.path.join(work, "open.log")
    proc, _, listening = start_http_server([SERVER, "--config", config], log)
    try:
        api = Api(listening.get("port", 0))
        check(listening.get("address") == "0.0.0.0:0", f"--config with http, max-http-clients, dashboard-dir ({listening})")
        r = api.get("/")
        check(r.status == 503 and missing.encode() in r.body, f"a missing dashboard directory: 503 naming it ({r.brief()})")
        r = api.get("/api/health")
        check(r.status == 200, f"... the API still served ({r.status})")
        r = api.get("/api/health", headers={"Host": "dashboard.example.org"})
        check(r.status == 200, f"beyond loopback the Host is not restricted to loopback names ({r.status})")
    finally:
        stop_server(proc, SHUTDOWN_TIMEOUT_S)


def main():
    started = time.monotonic()
    work = tempfile.mkdtemp(prefix="wheelset_http_api_")
    site, files = make_site(work)
    check_start_up_refusals(work)
    check_main_server(work, site, files)
    check_users_server(work)
    check_open_server_from_config(work)
    return finish(work, started, TOTAL_BUDGET_S)


if __name__ == "__main__":
    sys.exit(main())
