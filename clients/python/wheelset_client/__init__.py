"""Python client of wheelset-server (wheelset.v1), on /usr/bin/python3 with Debian's grpcio.

    from wheelset_client import Client, local_server
    with local_server() as srv:                       # or Client("127.0.0.1:50051")
        r = srv.client.analyse("receptance", {"pads": "elastic"}, model="bending")
        r.table("receptance_")["frequency_hz"]

The generated stubs come from $WHEELSET_PROTO_PYTHON (default <repo>/build/proto/python). The
client's names load on first use, so the drawing modules (wheelset_client.plots,
wheelset_client.converter_plots) import without grpc, protobuf or the stubs (main_job_plots.py
draws the main job's files with them).
"""
import importlib

# name -> the submodule that defines it
_NAMES = {"ANALYSIS_RPCS": "client", "Client": "client", "ServerError": "client", "FINAL_STATES": "messages",
          "Report": "messages", "LocalServer": "server", "local_server": "server"}

__all__ = sorted(_NAMES)


def __getattr__(name):
    if name not in _NAMES:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(f".{_NAMES[name]}", __name__), name)
    globals()[name] = value
    return value
