#!/usr/bin/env python3
"""End-to-end: the `wheelset` program rejects input outside the models' validity domain with
exit code 2 and an error naming the option the user typed (ISSUE 7), and reports loss of
wheel-rail contact instead of returning NaN. A case the model cannot solve exits 1 saying so, a
study row records it and the study goes on, and no library field name reaches the user for an
option they typed (ISSUE 15). Usage: cli_validity.py PATH/TO/wheelset"""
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



def expect_exit(args, code, fragments, absent=()):
    """`args` exits `code` with every fragment in its stderr and none of `absent`."""
    global checks
    checks += 1
    r = run(*args)
    if r.returncode != code:
        failures.append(f"{' '.join(args)}: exit {r.returncode}, expected {code} (stderr: {r.stderr.strip()[:500]})")
        return r
    for f in fragments:
        if f not in r.stderr:
            failures.append(f"{' '.join(args)}: error does not say {f!r}: {r.stderr.strip()[:500]}")
    for f in absent:
        if f in r.stderr:
            failures.append(f"{' '.join(args)}: error says {f!r}: {r.stderr.strip()[:500]}")
    return r


# Issue 15. A case the model cannot solve is a numerical failure, exit 1, not invalid input:
# k_y = 1e30 N/m is a valid stiffness the RK4 step cannot follow (the RMS comes out NaN).
SOLVE = "The model could not solve this case"
expect_exit(["forced", "--method", "time", "--pads", "rigid", "--guidance-stiffness", "1e30", "--df", "0.5",
             "--duration", "3", "--transient", "1"], 1, [SOLVE, "RK4, fixed step"], ["Invalid input"])
# A case outside the model's domain (no driving regime above synchronous speed) names the option.
expect_exit(["stability", "--speed", "100"], 2, ["Outside the model's domain", "--speed"], ["drive.speed"])
# Library field names reached through options: the option and the case field, with its rule.
expect_exit(["spectra", "--fmax", "1e12", "--pads", "rigid"], 2,
            ["--fmax (case.max_frequency_hz)", "case.max_frequency_hz / case.line_spacing_hz"], ["lines.df"])
expect_exit(["forces", "--sample-rate", "0", "--pads", "rigid"], 2, ["--sample-rate = 0", "--sample-rate > 0"],
            ["time.sample_rate"])
expect_exit(["receptance", "--fmax", "1e6"], 2, ["--fmax = 1e+06", "<= 20000 Hz"], ["frequency_grid"])
expect_exit(["stability", "--motor", "circuit", "--stator-resistance-ratio", "5"], 2,
            ["--stator-resistance-ratio (case.stator_resistance_ratio) = 5"], ["motor.circuit"])
# Checked before anything runs: a study level its field cannot take, hopf's degree range.
expect_exit(["study", "--variable", "seed=1:2:3", "--outputs", "efficiency"], 2, ["--variable[0].levels", "= 1.5"])
expect_exit(["hopf", "--degrees", "0,1.5"], 2, ["--degrees[1]", "< 1"])

with tempfile.TemporaryDirectory() as d:
    # identify's free keys are resolved before the fit: an unknown one names --free and the key.
    freq = f"{d}/freq.csv"
    with open(freq, "w") as f:
        f.write("quantity,value_hz,sigma_hz\nsleeper_antiresonance_elastic,120,2\n")
    expect_exit(["identify", "--pads", "elastic", "--measurement", f"frequencies={freq}", "--free", "track.no_such_key"],
                2, ["--free", "'track.no_such_key'"])

with tempfile.TemporaryDirectory() as out:
    # The reproduction: at 19.8333 m/s the torsion mode is overdamped. Every row records a
    # numerical error (was "Invalid input") and the study finishes.
    checks += 1
    r = run("study", "--outputs", "torsion_frequency_hz", "--speed", "19.8333", "--variable",
            "guidance_stiffness_n_m=5e6:60e6:2", "--out-dir", out, "--json")
    if r.returncode != 0:
        failures.append(f"study at 19.8333 m/s: exit {r.returncode}: {r.stderr.strip()[:500]}")
    else:
        rows = json.loads(r.stdout)["rows"]
        errors = [row.get("error", "") for row in rows]
        if len(rows) != 2 or not all(e.startswith(SOLVE) and "torsion_frequency_hz" in e for e in errors):
            failures.append(f"study at 19.8333 m/s: rows without the numerical error: {errors}")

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
