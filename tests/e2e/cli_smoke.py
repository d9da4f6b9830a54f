#!/usr/bin/python3
"""End-to-end smoke test of the `wheelset` program: every subcommand runs on the embedded
reference set, prints valid JSON with --json, writes its CSV, and rejects bad input with exit
status 2 and a message naming the field. Usage: cli_smoke.py PATH_TO_WHEELSET"""
import csv
import json
import math
import subprocess
import sys
import tempfile
import unittest

WHEELSET = sys.argv.pop(1) if len(sys.argv) > 1 else "build/clients/cli/wheelset"
PUBLISHED_TORSION_HZ = (54.5, 494.6)
PUBLISHED_REL_TOL = 0.01  # the reference set was fitted to the published torsion frequencies
# Time domain against linearised at full excitation: at most 0.02 % measured on this 8 s case
# with 0.5 Hz lines; the bound is the README's 0.3 %, which the unit test
# ForcedResponse.LinearisedAndTimeDomainAgreeAtFullExcitation asserts on the 30 s reference
# case (0.22 % measured there).
FULL_EXCITATION_REL_TOL = 0.003


def finite(x):
    return isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)


def run(*args, expect=0):
    p = subprocess.run([WHEELSET, *args], capture_output=True, text=True, timeout=120)
    if p.returncode != expect:
        raise AssertionError(f"{args}: exit {p.returncode}, stderr: {p.stderr}")
    return p


def run_json(*args):
    return json.loads(run(*args, "--json").stdout)


def csv_rows(path):
    with open(path) as f:
        return [r for r in csv.reader(line for line in f if not line.startswith("#"))]


class CliSmoke(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.dir = self.tmp.name

    def tearDown(self):
        self.tmp.cleanup()

    def test_modes_reports_the_published_torsion_frequencies(self):
        j = run_json("modes")
        elastic = [m for m in j["torsion"]["modes"] if m["kind"] == "elastic"]
        self.assertEqual(len(elastic), len(PUBLISHED_TORSION_HZ))  # --modes 2 by default
        for m, pub in zip(elastic, PUBLISHED_TORSION_HZ):
            self.assertTrue(finite(m["frequency_hz"]))
            self.assertAlmostEqual(m["frequency_hz"] / pub, 1.0, delta=PUBLISHED_REL_TOL)
        self.assertEqual(len(j["bending"]["modes"]), 4)

    def test_receptance_writes_the_table(self):
        out = f"{self.dir}/r.csv"
        j = run_json("receptance", "--model", "bending", "--points", "300", "--out", out)
        rows = csv_rows(out)
        self.assertEqual(len(rows), 301)  # header + points
        self.assertEqual(len(j["receptance"]["frequency_hz"]), 300)
        self.assertTrue(all(finite(f) for f in j["receptance"]["frequency_hz"]))
        self.assertIn("sym_wheel1_amplitude_m_per_N", rows[0])

    def test_track_and_frf_report_both_pad_presets(self):
        t = run_json("track", "--out-dir", self.dir)
        self.assertGreater(t["presets"]["rigid"]["sleeper_antiresonance_hz"],
                           t["presets"]["elastic"]["sleeper_antiresonance_hz"])
        f = run_json("frf", "--points", "200", "--out-dir", self.dir)
        for preset in ("rigid", "elastic"):
            p = f["presets"][preset]
            self.assertTrue(3.5 < p["bogie_bounce_hz"] < 5.5)
            self.assertEqual(len(csv_rows(p["csv"])), 201)

    def test_spectra_and_forces_are_consistent(self):
        s = run_json("spectra", "--pads", "rigid", "--df", "0.5", "--out-dir", self.dir)
        q = run_json("forces", "--pads", "rigid", "--df", "0.5", "--duration", "2", "--sample-rate", "4096",
                     "--out-dir", self.dir)
        rms_both = s["presets"]["rigid"]["rms"]["contact_force_N"]
        self.assertEqual(len(rms_both), 2)
        self.assertTrue(all(finite(r) and r > 0 for r in rms_both))
        rms_spectrum = rms_both[0]
        self.assertEqual(len(q["presets"]["rigid"]["wheels"]), 2)
        wheel = q["presets"]["rigid"]["wheels"][0]
        self.assertAlmostEqual(wheel["mean_n"] / 100e3, 1.0, places=9)
        # lines on the FFT bins of the 2 s record: Parseval holds to round-off
        self.assertAlmostEqual(wheel["rms_variation_n"] / rms_spectrum, 1.0, places=6)

    def test_drive_analyses_run_and_agree(self):
        st = run_json("stationary", "--out-dir", self.dir)
        self.assertEqual(len(st["regimes"]), 1)  # constant supply at V_n: one regime
        self.assertEqual(st["regimes"][0]["branch"], "ascending")
        self.assertTrue(st["adhesion_limit"]["found"])
        self.assertTrue(finite(st["adhesion_limit"]["creepage"]))
        self.assertGreater(st["adhesion_limit"]["creepage"], st["regimes"][0]["creepage"])
        self.assertLess(abs(st["regimes"][0]["torque_residual_nm"]), 1e-6)
        stab = run_json("stability", "--creepage-ratio", "2", "--undamped")
        self.assertEqual(stab["regimes"][-1]["stability"]["classification"], "unstable")
        creep = run_json("creep", "--condition", "wet", "--out-dir", self.dir)
        self.assertTrue(creep["adhesion_limit_found"])  # wet friction falls with slip: a maximum exists
        self.assertTrue(finite(creep["adhesion_force_n"]))
        self.assertGreater(creep["adhesion_force_n"], 0)
        forced = run_json("forced", "--pads", "rigid", "--method", "both", "--duration", "8", "--transient", "4",
                          "--df", "0.5", "--out-dir", self.dir)
        p = forced["presets"]["rigid"]
        self.assertEqual(sorted(p["linear"]["rms"]), sorted(p["time"]["rms"]))
        self.assertEqual(len(p["linear"]["rms"]), 5)  # traction, motor torque, two friction forces, coupling torque
        for name, lin in p["linear"]["rms"].items():
            self.assertTrue(finite(lin) and lin > 0, name)
            self.assertTrue(finite(p["time"]["rms"][name]), name)
            self.assertAlmostEqual(p["time"]["rms"][name] / lin, 1.0, delta=FULL_EXCITATION_REL_TOL)

    def test_a_user_parameter_file_is_honoured(self):
        # params --json round-trips to a parameter file; a changed value changes the result
        params = run_json("params")["parameters"]
        path = f"{self.dir}/user.csv"
        with open(path, "w") as f:
            f.write("key,value,unit,source,meaning\n")
            for key, e in params.items():
                value = 60e6 if key == "drive.guidance_stiffness" else e["value"]
                f.write(f"{key},{value},{e['unit']},{e['source']},{e['meaning']}\n")
        args = ("forced", "--pads", "rigid", "--method", "linear", "--df", "0.5", "--out-dir", self.dir)
        stiff = run_json(*args, "--params", path)["presets"]["rigid"]["linear"]["rms"]["traction_force"]
        flag = run_json(*args, "--guidance-stiffness", "60e6")["presets"]["rigid"]["linear"]["rms"]["traction_force"]
        default = run_json(*args)["presets"]["rigid"]["linear"]["rms"]["traction_force"]
        self.assertAlmostEqual(stiff / flag, 1.0, places=12)
        self.assertGreater(abs(stiff / default - 1.0), 0.1)
        with open(path, "a") as f:
            f.write("drive.guidance_stifness,1,N/m,user,misspelt\n")
        p = run("modes", "--params", path, expect=2)
        self.assertIn("drive.guidance_stifness", p.stderr)

    def test_bad_input_names_the_field(self):
        for args, field in ((["modes", "--wear", "x"], "--wear"),
                            (["modes", "--crown-position", "nan"], "--crown-position"),
                            (["receptance", "--fmin", "-1"], "--fmin"),
                            (["spectra", "--speed", "0"], "--speed"),
                            (["frf", "--pads", "soft"], "--pads"),
                            (["modes", "--bogus", "1"], "option"),
                            (["stability", "--condition", "icy"], "--condition"),
                            (["forced", "--method", "fast"], "--method"),
                            (["hopf", "--degrees", "0,x"], "--degrees")):
            p = run(*args, expect=2)
            self.assertIn(field, p.stderr)
            self.assertIn("Violated constraint", p.stderr)


if __name__ == "__main__":
    unittest.main(verbosity=2)
