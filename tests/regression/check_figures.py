#!/usr/bin/python3
"""Regression check of the figures the README quotes, OpenFAST-style: each figure is computed
by the `wheelset` program (the README's own commands) and compared with its baseline in
reference_figures.json within a relative tolerance; NaN, infinity, a missing figure, a list of
another length or an empty one always fails, as does a computed figure with no baseline.
The baselines are this code's own results, kept on purpose: after an intended change, rerun
with --update and commit the new file with the reason.

Usage: check_figures.py PATH_TO_WHEELSET [--update]"""
import json
import math
import os
import subprocess
import sys
import tempfile

# The computations are deterministic; 1e-6 leaves room for libm/compiler differences only.
RELATIVE_TOLERANCE = 1e-6
BASELINE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "reference_figures.json")


def run(cli, *args):
    with tempfile.TemporaryDirectory() as d:
        p = subprocess.run([cli, *args, "--json"] + (["--out-dir", d] if "--out-dir" not in args and
                                                    args[0] not in ("modes",) else []),
                           capture_output=True, text=True, timeout=600)
    if p.returncode != 0:
        raise SystemExit(f"{args}: exit {p.returncode}: {p.stderr}")
    return json.loads(p.stdout)


def figures(cli):
    f = {}
    modes = run(cli, "modes")
    f["torsion_first_hz"] = modes["torsion"]["modes"][1]["frequency_hz"]
    f["torsion_second_hz"] = modes["torsion"]["modes"][2]["frequency_hz"]
    f["bending_symmetric_hz"] = modes["bending"]["modes"][2]["frequency_hz"]
    f["bending_antisymmetric_hz"] = modes["bending"]["modes"][3]["frequency_hz"]
    frf = run(cli, "frf", "--points", "50")
    spectra = run(cli, "spectra")
    forced = run(cli, "forced", "--method", "linear")
    for pads in ("rigid", "elastic"):
        p = frf["presets"][pads]
        for k in ("bogie_bounce_hz", "bogie_roll_hz", "wheelset_on_track_hz", "rail_antiresonance_hz"):
            f[f"{pads}_{k}"] = p[k]
        rms = spectra["presets"][pads]["rms"]
        f[f"{pads}_contact_force_rms_n"] = rms["contact_force_N"]
        f[f"{pads}_axle_box_acceleration_rms"] = rms["axle_box_acceleration_m/s^2"]
        for name, value in forced["presets"][pads]["linear"]["rms"].items():
            f[f"{pads}_forced_{name}_rms"] = value
    stab = run(cli, "stability", "--creepage-ratio", "1")
    for m in stab["regimes"][0]["stability"]["modes"]:
        if m["kind"] in ("rebound", "rotor-shaft"):
            f[f"adhesion_limit_{m['kind']}_hz"] = m["frequency_hz"]
    stationary = run(cli, "stationary")
    f["nominal_speed_regime_creepage"] = stationary["regimes"][0]["creepage"]
    f["hopf_point_coupling"] = run(cli, "hopf")["hopf_point"]
    # The converter-fed drive (issue 17). The motor family under U/f constant: one breakdown torque
    # (at the wheelset) and one slip frequency for every supply frequency up to the base one.
    motor = run(cli, "motor")
    f["motor_breakdown_wheelset_torque_nm"] = same(c["breakdown"]["torque_wheelset_nm"] for c in motor["curves"])
    f["motor_breakdown_slip_frequency_hz"] = same(c["breakdown"]["slip_frequency_hz"] for c in motor["curves"])
    # The wet rail at mu_s 0.30: the 6 f1 x first-torsion critical speed and its linearised
    # coupling-torque amplitude.
    wet = ("--condition", "wet", "--mu-s", "0.30")
    crossing = [c for c in run(cli, "campbell", *wet)["crossings"] if c["order"] == 6 and c["mode"] == "torsion 1"]
    f["wet_campbell_6f1_torsion1_speed_m_s"] = crossing[0]["speed_m_s"] if crossing else NAN
    f["wet_campbell_6f1_torsion1_coupling_nm"] = crossing[0]["coupling_amplitude_nm"] if crossing else NAN
    # The start-up 5 -> 70 km/h at 1.4 C_n on that rail: with anti-slip it reaches the target; without,
    # the wheels spin.
    start = ("start-up", *wet, "--set", "control.start_torque_ratio=1.4")
    held = run(cli, *start, "--anti-slip", "on")["outputs"]
    f["wet_start_up_time_to_target_s"] = held["time_to_target_s"] if held["target_reached"] else NAN
    f["wet_start_up_anti_slip_interventions"] = held["anti_slip_interventions"]
    f["wet_start_up_traction_force_peak_n"] = held["traction_force_peak_n"]
    spun = run(cli, *start, "--anti-slip", "off")["outputs"]
    f["wet_start_up_wheel_spin_speed_m_s"] = spun["final_speed_m_s"] if spun["wheel_spin"] else NAN
    return f


NAN = float("nan")  # a figure that does not exist: it fails against any baseline


def same(values):
    """The one value a list holds (equal within RELATIVE_TOLERANCE), else NaN."""
    v = list(values)
    if not v or any(abs(x - v[0]) > RELATIVE_TOLERANCE * abs(v[0]) for x in v):
        return NAN
    return v[0]


def flatten(value):
    return value if isinstance(value, list) else [value]


def is_number(x):
    return isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)


def matches(expected, got):
    """A figure matches its baseline when both are finite numbers (or non-empty lists of them of
    the same length) agreeing entry by entry within RELATIVE_TOLERANCE. NaN, infinities, text,
    a missing, short or empty list all fail."""
    e, g = flatten(expected), flatten(got)
    if not e or len(e) != len(g):
        return False
    if not all(is_number(x) for x in e + g):
        return False
    return all(abs(y - x) <= RELATIVE_TOLERANCE * abs(x) for x, y in zip(e, g))


def self_check():
    """The comparison must be able to fail: short, empty, non-finite and wrong values."""
    assert matches(1.0, 1.0) and matches([1.0, 2.0], [1.0, 2.0])
    assert not matches([1.0, 2.0], [1.0])
    assert not matches([1.0], [1.0, 2.0])
    assert not matches([], [])
    assert not matches(1.0, [])
    assert not matches(1.0, None)
    assert not matches(1.0, float("nan"))
    assert not matches(1.0, float("inf"))
    assert not matches(float("nan"), float("nan"))
    assert not matches(1.0, "1.0")
    assert not matches(1.0, True)
    assert not matches(1.0, 1.0 + 2 * RELATIVE_TOLERANCE)


def main():
    self_check()
    cli = sys.argv[1]
    current = figures(cli)
    if "--update" in sys.argv:
        bad = [k for k, v in current.items() if not matches(v, v)]
        if bad:
            raise SystemExit(f"not writing baselines: non-finite or empty figures {bad}")
        with open(BASELINE, "w") as out:
            json.dump(current, out, indent=2, sort_keys=True)
            out.write("\n")
        print(f"baselines written to {BASELINE}")
        return 0
    with open(BASELINE) as inp:
        baseline = json.load(inp)
    passed = failed = 0
    for key, expected in sorted(baseline.items()):
        got = current.get(key)
        ok = matches(expected, got)
        print(f"{'ok  ' if ok else 'FAIL'} {key}: {got} (baseline {expected})")
        passed += ok
        failed += not ok
    for key in sorted(set(current) - set(baseline)):
        print(f"FAIL {key}: {current[key]} has no baseline (run with --update and commit the reason)")
        failed += 1
    if not baseline:
        print("FAIL: the baseline file holds no figures")
        failed += 1
    print(f"{passed} passed, {failed} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
