#!/usr/bin/python3
"""The users'-CI one-liner (scripts/ci_smoke.sh) passes a design within its limit and fails one
above it, through a server it starts and stops itself.

usage: ci_smoke.py BUILD_DIR
"""
import os
import subprocess
import sys
import tempfile

BUILD = sys.argv[1]
SCRIPT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts", "ci_smoke.sh")
TIMEOUT_S = 120.0  # server start, one linearised forced response, server stop
# The reference design's traction-force RMS at the adhesion limit, elastic pads, is 926 N
# (README); limits on either side of it.
LIMIT_ABOVE_N, LIMIT_BELOW_N = 1000, 900


def smoke(limit, out):
    return subprocess.run([SCRIPT, "--max-traction-rms", str(limit), "--out-dir", out], capture_output=True, text=True,
                          timeout=TIMEOUT_S, env={**os.environ, "WHEELSET_BUILD_DIR": BUILD})


failures = []
with tempfile.TemporaryDirectory() as tmp:
    ok = smoke(LIMIT_ABOVE_N, os.path.join(tmp, "a"))
    if ok.returncode != 0 or "pass" not in ok.stdout:
        failures.append(f"within the limit: exit {ok.returncode}: {ok.stdout} {ok.stderr}")
    bad = smoke(LIMIT_BELOW_N, os.path.join(tmp, "b"))
    if bad.returncode != 1 or "FAIL" not in bad.stdout:
        failures.append(f"above the limit: exit {bad.returncode} (expected 1): {bad.stdout} {bad.stderr}")
    if not os.path.exists(os.path.join(tmp, "a", "smoke.json")):
        failures.append("the result smoke.json was not kept")
for f in failures:
    print("FAIL", f)
print(f"{len(failures)} failure(s)")
sys.exit(1 if failures else 0)
