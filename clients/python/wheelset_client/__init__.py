"""Python client of wheelset-server (wheelset.v1), on /usr/bin/python3 with Debian's grpcio.

    from wheelset_client import Client, local_server
    with local_server() as srv:                       # or Client("127.0.0.1:50051")
        r = srv.client.analyse("receptance", {"pads": "elastic"}, model="bending")
        r.table("receptance_")["frequency_hz"]

The generated stubs come from $WHEELSET_PROTO_PYTHON (default <repo>/build/proto/python).
"""
from .client import ANALYSIS_RPCS, Client, ServerError
from .messages import FINAL_STATES, Report
from .server import LocalServer, local_server

__all__ = ["ANALYSIS_RPCS", "Client", "FINAL_STATES", "LocalServer", "Report", "ServerError", "local_server"]
