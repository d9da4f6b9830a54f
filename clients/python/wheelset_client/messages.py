"""Plain Python data <-> wheelset.v1 messages.

Requests are built from dicts named like the proto fields; enum values may be given short and
in the CLI's spelling ("elastic", "half-worn", "adhesion-limit", "latin-hypercube").
"""
import json
from dataclasses import dataclass, field

from google.protobuf.descriptor import FieldDescriptor
from google.protobuf.message import Message

try:
    import numpy as _np
except ImportError:  # tables then hold lists
    _np = None


def enum_value(enum_type, value):
    """The number of an enum value given as a number, its full name or its short name."""
    if isinstance(value, int):
        return value
    prefix = enum_type.values[0].name[: -len("UNSPECIFIED")]  # every enum starts with <PREFIX>_UNSPECIFIED
    name = str(value).upper().replace("-", "_")
    for candidate in (name, prefix + name):
        if candidate in enum_type.values_by_name:
            return enum_type.values_by_name[candidate].number
    names = ", ".join(v.name[len(prefix):].lower() for v in enum_type.values[1:])
    raise ValueError(f"{enum_type.name}: unknown value {value!r} (one of {names})")


def enum_name(enum_type, number):
    """The short lower-case name of an enum value ("succeeded", "study")."""
    prefix = enum_type.values[0].name[: -len("UNSPECIFIED")]
    return enum_type.values_by_number[number].name[len(prefix):].lower()


def fill(msg, data):
    """Sets the fields of `msg` from a dict (nested dicts for messages, lists for repeated)."""
    if data is None:
        return msg
    if isinstance(data, Message):
        msg.CopyFrom(data)
        return msg
    for key, value in data.items():
        fd = msg.DESCRIPTOR.fields_by_name.get(key)
        if fd is None:
            raise ValueError(f"{msg.DESCRIPTOR.name} has no field {key!r}")
        if value is None:
            continue
        if fd.message_type is not None and fd.message_type.GetOptions().map_entry:
            getattr(msg, key).update(value)
        elif fd.label == FieldDescriptor.LABEL_REPEATED:
            target = getattr(msg, key)
            for v in value:
                if fd.message_type is not None:
                    fill(target.add(), v)
                else:
                    target.append(enum_value(fd.enum_type, v) if fd.enum_type else v)
        elif fd.message_type is not None:
            fill(getattr(msg, key), value)
        elif fd.enum_type is not None:
            setattr(msg, key, enum_value(fd.enum_type, value))
        else:
            setattr(msg, key, value)
    return msg


def option_text(value):
    """An analysis option as the text the server parses."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (list, tuple)):
        return ",".join(option_text(v) for v in value)
    return str(value)


@dataclass
class Report:
    """An AnalysisReport: the summary (the CLI's --json document), tables as name -> {column:
    numpy array (numbers) or list (text)}, each table's comment lines, warnings, and the files it
    carries verbatim as name -> text (e.g. identify's fitted_parameters.csv)."""
    analysis: str
    summary: dict
    tables: dict
    comments: dict = field(default_factory=dict)
    warnings: list = field(default_factory=list)
    model_version: str = ""
    files: dict = field(default_factory=dict)

    @property
    def case(self):
        """The resolved case that produced the report."""
        return self.summary.get("case", {})

    def table(self, prefix):
        """The one table whose name starts with `prefix` (e.g. "receptance_")."""
        found = [name for name in self.tables if name.startswith(prefix)]
        if len(found) != 1:
            raise KeyError(f"{self.analysis} report: {len(found)} tables named {prefix}* (has {list(self.tables)})")
        return self.tables[found[0]]


def report(msg):
    tables, comments = {}, {}
    for t in msg.tables:
        cols = {}
        for c in t.columns:
            if c.text:
                cols[c.name] = list(c.text)
            else:
                cols[c.name] = _np.array(c.values, dtype=float) if _np is not None else list(c.values)
        tables[t.name] = cols
        comments[t.name] = list(t.comments)
    return Report(msg.analysis, json.loads(msg.summary_json or "{}"), tables, comments, list(msg.warnings),
                  msg.model_version, {f.name: f.text for f in msg.files})


def _point(p):
    return {"variables": dict(p.variables), "objective": p.objective, "objective_time": p.objective_time,
            "scenario_objectives": list(p.scenario_objectives)}


def _case_result(r):
    return {"ok": r.ok, "error": r.error, "values": dict(r.values),
            "case": json.loads(r.case_json) if r.case_json else {}, "cached": r.cached}


def job_result(job):
    """The job's result as plain data: a Report, or a dict; None when there is none."""
    kind = job.result.WhichOneof("kind")
    if kind == "analysis":
        return report(job.result.analysis)
    if kind == "study":
        names = [v.name for v in job.request.study.variables]
        rows = [dict(_case_result(r.result), inputs=dict(zip(names, r.inputs))) for r in job.result.study.rows]
        return {"variables": names, "outputs": list(job.request.study.outputs), "rows": rows,
                "failed": job.result.study.failed}
    if kind == "optimisation":
        o = job.result.optimisation
        return {"status": o.status, "message": o.message, "optimum": _point(o.optimum),
                "reference": _point(o.reference), "iterations": o.iterations, "evaluations": o.evaluations}
    if kind == "forced":
        f = job.result.forced
        return {"values": dict(f.values), "static_friction": f.static_friction, "speed_m_s": f.speed_m_s,
                "case": json.loads(f.case_json) if f.case_json else {}}
    return None


def job(msg, pb):
    """A Job as a dict; `request` in the proto's JSON form (field names kept)."""
    from google.protobuf import json_format
    return {"job_id": msg.job_id, "kind": enum_name(pb.JobKind.DESCRIPTOR, msg.kind),
            "state": enum_name(pb.JobState.DESCRIPTOR, msg.state), "error_message": msg.error_message,
            "created_unix_ms": msg.created_unix_ms, "started_unix_ms": msg.started_unix_ms,
            "finished_unix_ms": msg.finished_unix_ms, "last_sequence": msg.last_sequence,
            "rerun_of": msg.rerun_of, "model_version": msg.model_version, "result_bytes": msg.result_bytes,
            "owner": msg.owner,
            "request": json_format.MessageToDict(msg.request, preserving_proto_field_name=True),
            "result": job_result(msg)}


def event(e, pb):
    d = {f: getattr(e, f) for f in ("job_id", "sequence", "unix_ms", "iteration", "start", "objective",
                                     "infeasibility", "best_objective", "evaluations_done",
                                     "evaluations_total", "message")}
    d.update(state=enum_name(pb.JobState.DESCRIPTOR, e.state), current_point=dict(e.current_point),
             best_point=dict(e.best_point))
    return d


FINAL_STATES = ("succeeded", "failed", "cancelled", "interrupted")
