"""Client: the wheelset.v1 service as calls returning plain Python data."""
import os
import time

import grpc

from . import messages as m
from ._stubs import pb, pb_grpc

# Analysis name (the `wheelset` command) -> quick RPC.
ANALYSIS_RPCS = {"modes": "Modes", "receptance": "Receptance", "track": "TrackReceptance",
                 "frf": "VerticalFrf", "spectra": "VerticalSpectra", "forces": "ContactForces",
                 "creep": "CreepCurve", "stationary": "StationaryRegimes", "stability": "Stability",
                 "forced": "LinearForcedResponse", "params": "Parameters", "motor": "MotorCharacteristic",
                 "campbell": "Campbell"}
# start_job kind -> (RPC, request message).
JOB_RPCS = {"study": ("StartStudy", pb.StartStudyRequest),
            "optimisation": ("StartOptimisation", pb.StartOptimisationRequest),
            "forced": ("StartForced", pb.StartForcedRequest),
            "analysis": ("StartAnalysis", pb.StartAnalysisRequest)}


# The server's message-size limit; its reports are bounded below it, and a job's result of any
# size comes in chunks below it (GetJobResult).
MAX_MESSAGE_BYTES = 16 * 1024 * 1024
# A job's result streamed: bounded by its size only (144 MB takes seconds on loopback).
RESULT_STREAM_TIMEOUT_S = 600.0

class ServerError(Exception):
    """A call the server refused or failed: `code` is the gRPC status name (e.g.
    "INVALID_ARGUMENT"), `details` its message."""

    def __init__(self, code, details):
        super().__init__(f"{code}: {details}")
        self.code, self.details = code, details


def _options(options):
    # Python keyword names use "_" where the CLI's option names have "-" (sample_rate -> sample-rate).
    return {k.replace("_", "-"): m.option_text(v) for k, v in options.items() if v is not None}


# A token is "wst_" + 64 hex digits; a longer first line is not one (nor read forever).
MAX_TOKEN_LINE_CHARS = 4096


def read_token_file(path):
    """A token file's first line, stripped (`wheelset-server users add --token-out` writes one);
    ValueError naming the file when it is empty, OSError when it cannot be read."""
    with open(path, encoding="utf-8", errors="replace") as f:
        token = f.readline(MAX_TOKEN_LINE_CHARS + 1).strip()
    if not token:
        raise ValueError(f"token_file {path!r} is empty: its first line is the token")
    if len(token) > MAX_TOKEN_LINE_CHARS or not all(" " <= ch <= "~" for ch in token):
        raise ValueError(f"token_file {path!r}: its first line is no token (a token is 'wst_' and 64 hex digits, "
                         f"printable ASCII, at most {MAX_TOKEN_LINE_CHARS} characters)")
    return token


def _read_pem(name, path):
    if path is None:
        return None
    with open(path, "rb") as f:
        data = f.read()
    if b"-----BEGIN " not in data:
        raise ValueError(f"{name} {path!r} holds no PEM block")
    return data


def _tls_credentials(tls_ca, tls_cert, tls_key, tls_server_name):
    """grpc.ssl_channel_credentials from the PEM files, or None for plaintext (none given)."""
    if (tls_cert is None) != (tls_key is None):
        raise ValueError("tls_cert and tls_key go together (a client certificate and its private key)")
    if tls_ca is None and tls_cert is None:
        if tls_server_name:
            raise ValueError("tls_server_name needs TLS: give tls_ca (or a client certificate)")
        return None
    return grpc.ssl_channel_credentials(root_certificates=_read_pem("tls_ca", tls_ca),
                                        private_key=_read_pem("tls_key", tls_key),
                                        certificate_chain=_read_pem("tls_cert", tls_cert))


class Client:
    """A connection to wheelset-server at `address` ("host:port"). The user's token: from
    `token_file` (default $WHEELSET_TOKEN_FILE; its first line), or `token` itself (for programs;
    never put a token on a command line); none on a server without users. `timeout`: the
    deadline of each unary call in seconds. TLS: `tls_ca` (a PEM file of the CA the server's
    certificate chains to) or a client certificate (`tls_cert` and `tls_key`, PEM files, for a
    server that requires one: mutual TLS) switch to TLS; `tls_server_name` the name the server's
    certificate must carry when it is not the host of `address`."""

    def __init__(self, address, token_file=None, tls_ca=None, tls_cert=None, tls_key=None, tls_server_name=None,
                 token=None, timeout=120.0):
        self.address, self.timeout = address, timeout
        token_file = token_file or (None if token else os.environ.get("WHEELSET_TOKEN_FILE"))
        if token_file:
            token = read_token_file(token_file)
        self._metadata = (("authorization", "Bearer " + token),) if token else ()
        # A report may be up to the server's 16 MiB message limit (the default here is 4 MiB).
        options = [("grpc.max_receive_message_length", MAX_MESSAGE_BYTES)]
        credentials = _tls_credentials(tls_ca, tls_cert, tls_key, tls_server_name)
        if credentials:
            if tls_server_name:
                options.append(("grpc.ssl_target_name_override", tls_server_name))
            self._channel = grpc.secure_channel(address, credentials, options=options)
        else:
            self._channel = grpc.insecure_channel(address, options=options)
        self._stub = pb_grpc.WheelsetServiceStub(self._channel)

    def close(self):
        self._channel.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def _call(self, rpc, request, timeout=None):
        try:
            return getattr(self._stub, rpc)(request, timeout=timeout or self.timeout, metadata=self._metadata)
        except grpc.RpcError as e:
            raise ServerError(e.code().name, e.details()) from None

    def wait_ready(self, timeout=10.0):
        grpc.channel_ready_future(self._channel).result(timeout=timeout)

    # Quick calls.
    def model_info(self):
        r = self._call("GetModelInfo", pb.GetModelInfoRequest())
        return {"model_version": r.model_version, "server_version": r.server_version, "git_revision": r.git_revision,
                "project_version": r.project_version, "library_versions": dict(r.library_versions),
                "outputs": {o.name: {"unit": o.unit, "meaning": o.meaning, "cost": o.cost} for o in r.outputs},
                "numeric_case_fields": list(r.numeric_case_fields), "default_case_json": r.default_case_json}

    def evaluate(self, outputs, case=None):
        """Named outputs of one case -> {"values": {...}, "static_friction", "speed_m_s", "cached"}."""
        r = self._call("Evaluate", pb.EvaluateRequest(case=m.fill(pb.AnalysisCase(), case), outputs=list(outputs)))
        return {"values": dict(r.values), "static_friction": r.static_friction, "speed_m_s": r.speed_m_s,
                "cached": r.cached, "model_version": r.model_version}

    def analyse(self, name, case=None, **options):
        """A quick analysis (modes, receptance, track, frf, spectra, forces, creep, stationary,
        stability, forced = linearised, params, motor, campbell) of one case -> Report. `case`: a dict of AnalysisCase
        fields (or the message); options as in the CLI, e.g. model="bending", sample_rate=4000."""
        if name not in ANALYSIS_RPCS:
            raise ValueError(f"unknown analysis {name!r} (one of {', '.join(ANALYSIS_RPCS)})")
        req = pb.AnalysisRequest(case=m.fill(pb.AnalysisCase(), case), options=_options(options))
        return m.report(self._call(ANALYSIS_RPCS[name], req))

    # Jobs.
    def start_job(self, kind, **request):
        """Starts a job -> its id. kind: study, optimisation, forced (StartForced) or analysis;
        `request` the fields of the Start...Request as plain data, e.g.
        start_job("study", base_case={...}, variables=[{"name": ..., "lower": ..., "upper": ...,
        "levels": 3}], outputs=["traction_force_rms_n"])."""
        if kind not in JOB_RPCS:
            raise ValueError(f"unknown job kind {kind!r} (one of {', '.join(JOB_RPCS)})")
        rpc, message = JOB_RPCS[kind]
        return self._call(rpc, m.fill(message(), request)).job.job_id

    def start_analysis(self, name, case=None, **options):
        """Any analysis as a job (e.g. "forced" with method="time", "hopf") -> its id."""
        return self.start_job("analysis", analysis=name,
                              request={"case": m.fill(pb.AnalysisCase(), case), "options": _options(options)})

    def start_identification(self, measurements, free, case=None, **options):
        """A parameter identification (Ceres) as a job -> its id. measurements: [(kind, name,
        csv_text)] as `wheelset identify --measurement KIND=FILE` (the text travels, the server reads
        no files); free: ["KEY", "KEY=LO:HI", ...]; options: loss, loss_scale, max_iterations, ...
        The result's Report has the fitted parameter file in files["fitted_parameters.csv"]."""
        opts = _options(options)
        opts["free"] = ",".join(free)
        files = [{"kind": k, "origin": name, "text": text} for k, name, text in measurements]
        return self.start_job("analysis", analysis="identify",
                              request={"case": m.fill(pb.AnalysisCase(), case), "options": opts, "measurements": files})

    def get_job(self, job_id):
        """The job as a dict; its result as a Report (analysis) or a dict (study, optimisation, forced).
        A result too large for GetJob (result_bytes set, result left out) is streamed with
        GetJobResult and put in place, so the result is there whatever its size."""
        job = self._call("GetJob", pb.GetJobRequest(job_id=job_id)).job
        if job.result_bytes > 0 and not job.HasField("result"):
            job.result.CopyFrom(self.get_job_result(job_id))
        return m.job(job, pb)

    def get_job_result(self, job_id, max_chunk_bytes=0):
        """The job's JobResult message, streamed in chunks (GetJobResult; max_chunk_bytes 0 = the
        server's default 1 MiB) and checked: every chunk continues the last, the total adds up."""
        data, total = bytearray(), None
        try:
            stream = self._stub.GetJobResult(pb.GetJobResultRequest(job_id=job_id, max_chunk_bytes=max_chunk_bytes),
                                             timeout=RESULT_STREAM_TIMEOUT_S, metadata=self._metadata)
            for c in stream:
                total = c.total_bytes if total is None else total
                if c.offset != len(data) or c.total_bytes != total or len(data) + len(c.data) > total:
                    raise ServerError("DATA_LOSS", f"result of {job_id}: chunk at {c.offset} of {len(c.data)} bytes "
                                                   f"(total {c.total_bytes}) after {len(data)} bytes of {total}")
                data += c.data
                if c.last:
                    break
        except grpc.RpcError as e:
            raise ServerError(e.code().name, e.details()) from None
        if total is None or len(data) != total:
            raise ServerError("DATA_LOSS", f"result of {job_id}: {len(data)} bytes of {total}")
        result = pb.JobResult()
        result.ParseFromString(bytes(data))
        return result

    def delete_job(self, job_id):
        """Deletes a finished job with its events and result -> the job as it was (without
        request and result). ServerError FAILED_PRECONDITION for a queued or running job,
        NOT_FOUND for an unknown one."""
        r = self._call("DeleteJob", pb.DeleteJobRequest(job_id=job_id))
        return dict(m.job(r.job, pb), events_deleted=r.events_deleted)

    def cancel(self, job_id):
        return m.job(self._call("CancelJob", pb.CancelJobRequest(job_id=job_id)).job, pb)

    def rerun(self, job_id):
        return self._call("RerunJob", pb.RerunJobRequest(job_id=job_id)).job.job_id

    def list_jobs(self, state=None, kind=None, owner=None, page_size=100, with_payload=False):
        """Every job (newest first), all pages; optionally only those in one state ("running", ...),
        of one kind ("study", "optimisation", "forced", "analysis") or started by one user (owner,
        a user's name), filtered by the server. Summaries unless with_payload: then requests and
        results up to 2 MiB (a larger result is None with result_bytes set: get_job fetches it)."""
        jobs, token = [], ""
        st = m.enum_value(pb.JobState.DESCRIPTOR, state) if state else 0
        kd = m.enum_value(pb.JobKind.DESCRIPTOR, kind) if kind else 0
        while True:
            r = self._call("ListJobs", pb.ListJobsRequest(state=st, kind=kd, owner=owner or "", page_size=page_size,
                                                          page_token=token, with_payload=with_payload))
            jobs += [m.job(j, pb) for j in r.jobs]
            token = r.next_page_token
            if not token:
                return jobs

    def watch(self, job_id, on_event=None, after_sequence=0, reconnect_s=30.0, timeout=None):
        """Streams the job's events after `after_sequence` until its final state -> the list of
        event dicts; on_event(event) is called for each. When the stream breaks (UNAVAILABLE: the
        server restarting, a network cut) it reconnects for up to `reconnect_s` seconds, resuming
        after the last sequence received. `timeout`: seconds for the whole watch (None: no limit)."""
        events, last, broken_since = [], after_sequence, None
        end = time.monotonic() + timeout if timeout else None
        while True:
            try:
                left = max(end - time.monotonic(), 0.001) if end else None
                stream = self._stub.WatchJob(pb.WatchJobRequest(job_id=job_id, after_sequence=last),
                                             timeout=left, metadata=self._metadata)
                for e in stream:
                    d = m.event(e, pb)
                    events.append(d)
                    last, broken_since = d["sequence"], None
                    if on_event:
                        on_event(d)
                    if d["state"] in m.FINAL_STATES:
                        stream.cancel()
                        return events
                return events  # ended without a final event: the job was final before `last`
            except grpc.RpcError as e:
                if e.code() != grpc.StatusCode.UNAVAILABLE:
                    raise ServerError(e.code().name, e.details()) from None
                broken_since = broken_since or time.monotonic()
                if time.monotonic() - broken_since > reconnect_s:
                    raise ServerError("UNAVAILABLE", f"lost the watch of {job_id} for {reconnect_s} s") from None
                time.sleep(0.2)

    def wait(self, job_id, on_event=None, timeout=None):
        """Watches a job to its final state -> get_job(job_id)."""
        self.watch(job_id, on_event, timeout=timeout)
        return self.get_job(job_id)
