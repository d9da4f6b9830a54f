#!/usr/bin/python3
"""The model hash (solver/model_hash.cmake) follows the model's sources and data (issue 19).

usage: model_hash.py CMAKE MODEL_HASH_SCRIPT GENERATED_MODEL_HASH_CPP WHEELSET

On a small copy of a source tree (src/, include/, data/, a CMakeLists.txt): the same files give
the same hash, in another directory too (relative paths), and the generated file is not rewritten;
one byte changed in any file, a file added or renamed changes it, the original bytes restore it.
And the build's own: `wheelset --version` names the first 12 hex digits of the hash generated
into the build tree, so the evaluation cache (keyed by modelVersion()) is keyed by the sources.
"""
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from rpc_checks import check, finish  # noqa: E402

COMMAND_TIMEOUT_S = 60.0
TEST_BUDGET_S = 20.0  # a dozen runs of a small cmake script
ROOTS = "src|include|data|CMakeLists.txt"
HASH = re.compile(r'modelSourceHash\(\) \{ return "([0-9a-f]{64})"; \}')
FILES = {"src/a/model.cpp": "double k() { return 1.5; }\n", "include/m/model.hpp": "double k();\n",
         "data/reference.csv": "key,value\nk,1.5\n", "CMakeLists.txt": "add_library(m src/a/model.cpp)\n"}


def model_hash(cmake, script, base, out):
    r = subprocess.run([cmake, f"-DBASE={base}", f"-DROOTS={ROOTS}", f"-DOUTPUT={out}", "-P", script],
                       capture_output=True, text=True, timeout=COMMAND_TIMEOUT_S)
    check(r.returncode == 0, f"model_hash.cmake on {os.path.basename(base)}: exit 0 ({r.stderr.strip()[-300:]})")
    with open(out) as f:
        m = HASH.search(f.read())
    return m.group(1) if m else None


def write(base, rel, text):
    os.makedirs(os.path.dirname(os.path.join(base, rel)), exist_ok=True)
    with open(os.path.join(base, rel), "w") as f:
        f.write(text)


def main():
    started = time.monotonic()
    cmake, script, generated, wheelset = sys.argv[1:5]
    work = tempfile.mkdtemp(prefix="wheelset_model_hash_")
    tree, copy, out = os.path.join(work, "tree"), os.path.join(work, "copy"), os.path.join(work, "model_hash.cpp")
    for rel, text in FILES.items():
        write(tree, rel, text)
    shutil.copytree(tree, copy)
    first = model_hash(cmake, script, tree, out)
    check(first is not None, "the generated source holds a SHA-256")
    mtime = os.stat(out).st_mtime_ns
    time.sleep(0.01)
    check(model_hash(cmake, script, tree, out) == first and os.stat(out).st_mtime_ns == mtime,
          "the same files: the same hash, the generated source not rewritten")
    check(model_hash(cmake, script, copy, os.path.join(work, "copy.cpp")) == first, "another directory: the same hash")
    for rel, text in FILES.items():
        changed = text[:-2] + chr(ord(text[-2]) ^ 1) + text[-1]  # one bit of the last character before the newline
        write(tree, rel, changed)
        check(model_hash(cmake, script, tree, out) != first, f"one byte of {rel} changed: another hash")
        write(tree, rel, text)
    check(model_hash(cmake, script, tree, out) == first, "the original bytes: the original hash")
    write(tree, "data/extra.csv", "x\n")
    check(model_hash(cmake, script, tree, out) != first, "a file added: another hash")
    os.remove(os.path.join(tree, "data/extra.csv"))
    os.rename(os.path.join(tree, "src/a/model.cpp"), os.path.join(tree, "src/a/model2.cpp"))
    check(model_hash(cmake, script, tree, out) != first, "a file renamed: another hash")

    with open(generated) as f:
        m = HASH.search(f.read())
    r = subprocess.run([wheelset, "--version"], capture_output=True, text=True, timeout=COMMAND_TIMEOUT_S)
    line = next((l for l in r.stdout.splitlines() if l.startswith("model: ")), "")
    check(m is not None and line.endswith("+" + m.group(1)[:12]),
          f"wheelset --version names the build's model hash ({line!r}, {m.group(1)[:12] if m else None})")
    return finish(work, started, TEST_BUDGET_S)


if __name__ == "__main__":
    sys.exit(main())
