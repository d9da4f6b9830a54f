#!/usr/bin/env python3
"""End-to-end: the `wheelset` program rejects input outside the models' validity domain with
exit code 2 and an error naming the option the user typed (ISSUE 7), and reports loss of
wheel-rail contact instead of returning NaN. Usage: cli_validity.py PATH/TO/wheelset"""
import json
import subprocess
import sys
import tempfile

CLI = sys.argv[1]
failures = []
checks = 0


def run(*args):
    return subprocess.run([CLI, *args], capture_output=True, text=True, timeout=300)


def expect_rejected(args, option, rule_fragment):
    global checks
    checks += 1
    r = run(*args)
    if r.returncode != 2:
        failures.append(f"{' '.join(args)}: exit {r.returncode}, expected 2 (stderr: {r.stderr.strip()})")
    elif option not in r.stderr or rule_fragment not in r.stderr:
        failures.append(f"{' '.join(args)}: error does not name {option!r} and {rule_fragment!r}: {r.stderr.strip()}")


expect_rejected(["stability", "--speed", "1e-300"], "--speed", "speed_m_s >= 1 m/s")
expect_rejected(["stability", "--speed", "nan"], "--speed", "")
# The vertical analyses run at the case's speed: the drive's minimum running speed applies too.
expect_rejected(["spectra", "--speed", "1e-4"], "--speed", "speed_m_s >= 1 m/s")
expect_rejected(["forces", "--speed", "300"], "--speed", "roughness table")
expect_rejected(["hopf", "--degrees", "0.5,0.1,0.3"], "--degrees[1]", "strictly increasing")
expect_rejected(["forced", "--time-step", "3e-4", "--method", "time"], "--time-step", "<= 0.00025")

with tempfile.TemporaryDirectory() as d:
    # A --case file with a number beyond double was an internal error (exit 1): fuzz finding.
    bad = f"{d}/big.json"
    with open(bad, "w") as f:
        f.write('{"speed_m_s": 1e400}')
    expect_rejected(["stability", "--case", bad], "--case", "number overflow")

with tempfile.TemporaryDirectory() as out:
    checks += 1
    # A step that does not divide the 4 s load period is rounded down, not an error.
    r = run("forced", "--time-step", "7e-5", "--method", "time", "--pads", "rigid", "--duration", "8",
            "--out-dir", out, "--json")
    if r.returncode != 0:
        failures.append(f"forced --time-step 7e-5: exit {r.returncode}: {r.stderr.strip()}")
    else:
        t = json.loads(r.stdout)["presets"]["rigid"]["time"]
        fractions = t["loss_of_contact_fraction"]
        if len(fractions) != 2 or any(f != 0.0 for f in fractions):
            failures.append(f"forced: the reference loads lose contact: {fractions}")
        if "fixed step 6.9999" not in t["method"]:
            failures.append(f"forced: effective step not stated in the method: {t['method']}")

for f in failures:
    print("FAIL:", f)
print(f"{checks - len(failures)} passed, {len(failures)} failed")
sys.exit(1 if failures else 0)
