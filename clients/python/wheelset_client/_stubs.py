"""Imports the protobuf/gRPC stubs that the build generates (target wheelset_proto_python).

They are looked up in $WHEELSET_PROTO_PYTHON, else in the package's own _generated folder (where
`cmake --install` puts them: server/packaging/install.cmake), else in <repo>/build/proto/python.
"""
import os
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[3]
INSTALLED_STUBS_DIR = Path(__file__).resolve().parent / "_generated"
STUBS_DIR = Path(os.environ.get("WHEELSET_PROTO_PYTHON")
                 or (INSTALLED_STUBS_DIR if INSTALLED_STUBS_DIR.is_dir() else REPO / "build" / "proto" / "python"))

if not (STUBS_DIR / "wheelset" / "v1" / "wheelset_pb2.py").is_file():
    raise ImportError(f"no generated stubs in {STUBS_DIR}: build the target wheelset_proto_python "
                      "or set WHEELSET_PROTO_PYTHON to the directory holding wheelset/v1/wheelset_pb2.py")
if str(STUBS_DIR) not in sys.path:
    sys.path.insert(0, str(STUBS_DIR))

from wheelset.v1 import wheelset_pb2 as pb  # noqa: E402,F401
from wheelset.v1 import wheelset_pb2_grpc as pb_grpc  # noqa: E402,F401
