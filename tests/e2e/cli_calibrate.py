#!/usr/bin/python3
"""End-to-end test of `wheelset calibrate`: the frequency stages (--stage 1, a few seconds; the
full run with the forced-response stage writes the shipped solver/data/lema_calibrated.csv) run
into a temporary directory with --json; the written parameter file reads back with
`wheelset params --params FILE`, carries provenance 'fit' for the fitted keys and every key of
the reference set, and the residual table is complete and finite. The shipped calibrated file is
read back too. Usage: cli_calibrate.py PATH_TO_WHEELSET"""
import csv
import json
import math
import os
import subprocess
import sys
import tempfile
import unittest

WHEELSET = sys.argv.pop(1) if len(sys.argv) > 1 else "build/clients/cli/wheelset"
DATA = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "solver", "data")
STAGE1_FREE = ["axle.bending_diameter", "track.pad_stiffness_elastic", "track.pad_stiffness_rigid",
               "track.ballast_stiffness", "track.sleeper_mass_per_length"]
STAGE1_QUANTITIES = {"bending_1", "bending_2", "wheelset_on_track_rigid", "wheelset_on_track_elastic",
                     "rail_antiresonance_rigid", "rail_antiresonance_elastic"}
# The track targets (4 figures, 4 parameters) are met exactly: to the located-frequency tolerance
# and the fit's convergence, far below 0.01 % of 36-200 Hz.
TRACK_EXACT_PERCENT = 0.01
# The bending pair cannot be matched by the bending diameter (the model's ratio f2/f1 is ~2.11,
# the published 2.65): the fit splits the misfit, about 12 % either way; 15 % flags a regression.
BENDING_MAX_PERCENT = 15.0
TIMEOUT_S = 120  # stage 1 takes ~10 s on one core


def run(*args, expect=0):
    p = subprocess.run([WHEELSET, *args], capture_output=True, text=True, timeout=TIMEOUT_S)
    if p.returncode != expect:
        raise AssertionError(f"{args}: exit {p.returncode}, stderr: {p.stderr}")
    return p


def params(path):
    return json.loads(run("params", "--params", path, "--json").stdout)["parameters"]


class Calibrate(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.out = json.loads(run("calibrate", "--stage", "1", "--out-dir", cls.tmp.name, "--json").stdout)
        cls.param_file = os.path.join(cls.tmp.name, "lema_calibrated.csv")
        cls.table_file = os.path.join(cls.tmp.name, "lema_calibrated_residuals.csv")

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_json(self):
        self.assertEqual(self.out["status"], "converged")
        self.assertEqual([s["name"] for s in self.out["stages"]], ["1a-bending", "1b-track"])
        free = [k for s in self.out["stages"] for k in s["parameters"]]
        self.assertEqual(sorted(free), sorted(STAGE1_FREE))
        for s in self.out["stages"]:
            for k, p in s["parameters"].items():
                self.assertTrue(p["identifiable"], k)
                self.assertTrue(math.isfinite(p["value"]) and p["value"] > 0, k)
        self.assertEqual(self.out["parameters_file"], self.param_file)

    def test_residuals_finite_and_as_stated(self):
        rows = self.out["residuals"]
        self.assertEqual({r["quantity"] for r in rows}, STAGE1_QUANTITIES)
        for r in rows:
            for k in ("measured", "model_reference", "model_stage_start", "model_calibrated", "deviation_percent",
                      "residual"):
                self.assertTrue(math.isfinite(r[k]), (r["quantity"], k))
            limit = BENDING_MAX_PERCENT if r["quantity"].startswith("bending") else TRACK_EXACT_PERCENT
            self.assertLess(abs(r["deviation_percent"]), limit, r["quantity"])
        worst = max(rows, key=lambda r: abs(r["deviation_percent"]))
        self.assertEqual(self.out["largest_deviation"]["quantity"], worst["quantity"])
        with open(self.table_file) as f:
            table = list(csv.DictReader(f))
        self.assertEqual(len(table), len(rows))
        for r in table:
            self.assertTrue(all(math.isfinite(float(r[k])) for k in ("measured", "model_calibrated", "residual")))

    def test_file_reads_back(self):
        ref = params(os.path.join(DATA, "lema_reference.csv"))
        cal = params(self.param_file)
        self.assertEqual(set(cal), set(ref))
        entries = cal
        fitted = {k for k, e in entries.items() if e["source"] == "fit" and ref[k]["source"] != "fit"}
        self.assertEqual(fitted, set(STAGE1_FREE))
        for s in self.out["stages"]:
            for k, p in s["parameters"].items():
                self.assertEqual(entries[k]["value"], p["value"], k)

    def test_shipped_file_reads_back(self):
        shipped = os.path.join(DATA, "lema_calibrated.csv")
        entries = params(shipped)
        self.assertIn("fit", {e["source"] for e in entries.values()})

    def test_bad_stage(self):
        p = run("calibrate", "--stage", "3", "--out-dir", self.tmp.name, expect=2)
        self.assertIn("--stage", p.stderr)

    def test_bad_motor_torque_reading(self):
        p = run("calibrate", "--motor-torque-reading", "shaft", "--out-dir", self.tmp.name, expect=2)
        self.assertIn("--motor-torque-reading", p.stderr)
        self.assertIn("default coupling", run("calibrate", "--help").stdout)


if __name__ == "__main__":
    unittest.main()
