#!/usr/bin/python3
"""End-to-end test of `wheelset identify`: a synthetic rail mobility (the model's own track
receptance for known pad parameters, written by `wheelset track --params`, with seeded noise) is
fitted back with `--json`; the fitted values, the JSON keys, the fitted parameter file and the
residual table are checked, and a bad measurement file is rejected naming file:line and the
column. Usage: cli_identify.py PATH_TO_WHEELSET"""
import csv
import json
import math
import os
import random
import subprocess
import sys
import tempfile
import unittest

WHEELSET = sys.argv.pop(1) if len(sys.argv) > 1 else "build/clients/cli/wheelset"
REFERENCE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "solver", "data", "lema_reference.csv")
PAD, ETA = "track.pad_stiffness_elastic", "track.pad_loss_factor_elastic"
TRUTH = {PAD: 180e6, ETA: 0.35}  # the reference set (the start) has 140e6 and 0.25
SIGMA_REL = 0.03  # noise of the synthetic mobility: 3 %, a good hammer test
SEED = 11
# The acceptance criterion, "inside about two reported standard deviations" (fixed seed, so
# deterministic), plus 1e-8 relative for the 10 significant digits of `wheelset track`'s CSV.
COVERAGE_SIGMAS = 2.0
# The reported std must be informative: 30 points at 3 % determine both to a few per cent.
MAX_RELATIVE_STD = 0.1


def run(*args, expect=0):
    p = subprocess.run([WHEELSET, *args], capture_output=True, text=True, timeout=120)
    if p.returncode != expect:
        raise AssertionError(f"{args}: exit {p.returncode}, stderr: {p.stderr}")
    return p


def rows(path):
    with open(path) as f:
        return list(csv.reader(line for line in f if not line.startswith("#")))


class Identify(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.mkdtemp(prefix="wheelset_identify_")
        # The true parameter set: the reference with the two pad values changed.
        truth = os.path.join(cls.dir, "truth.csv")
        with open(REFERENCE) as src, open(truth, "w") as dst:
            for line in src:
                key = line.split(",", 1)[0]
                if key in TRUTH:
                    cells = line.split(",")
                    cells[1] = repr(TRUTH[key])
                    line = ",".join(cells)
                dst.write(line)
        run("track", "--params", truth, "--pads", "elastic", "--out-dir", cls.dir)
        table = rows(os.path.join(cls.dir, "rail_receptance_elastic.csv"))
        assert table[0] == ["frequency_hz", "amplitude_m_per_N", "phase_rad"], table[0]
        points = [(float(f), float(a), float(p)) for f, a, p in table[1:] if 20 <= float(f) <= 600]
        points = points[:: max(1, len(points) // 30)]
        rng = random.Random(SEED)
        cls.measurement = os.path.join(cls.dir, "mobility.csv")
        with open(cls.measurement, "w") as f:
            f.write("# synthetic hammer test: elastic pads, pad 180 MN/m^2, loss factor 0.35\n")
            f.write("frequency_hz,mobility_m_per_n_s,sigma_rel\n")
            for freq, amp, _ in points:
                mobility = 2 * math.pi * freq * amp * math.exp(SIGMA_REL * rng.gauss(0, 1))
                f.write(f"{freq!r},{mobility!r},{SIGMA_REL}\n")
        cls.points = len(points)
        cls.fitted = os.path.join(cls.dir, "fitted.csv")
        cls.residuals = os.path.join(cls.dir, "residuals.csv")
        p = run("identify", "--pads", "elastic", "--measurement", f"rail={cls.measurement}", "--free", PAD,
                "--free", f"{ETA}=0.05:1", "--threads", "2", "--out", cls.fitted, "--residuals", cls.residuals, "--json")
        cls.result = json.loads(p.stdout)
        cls.stderr = p.stderr

    def test_fitted_values_within_two_std(self):
        r = self.result
        self.assertEqual(r["status"], "converged")
        for key, truth in TRUTH.items():
            p = r["parameters"][key]
            self.assertEqual(set(p) >= {"value", "std", "identifiable"}, True)
            self.assertTrue(p["identifiable"], key)
            self.assertLess(p["std"], MAX_RELATIVE_STD * p["value"], key)
            self.assertLessEqual(abs(p["value"] - truth), COVERAGE_SIGMAS * p["std"] + 1e-8 * truth,
                                 f"{key}: {p['value']} +- {p['std']}, truth {truth}")

    def test_json_keys(self):
        r = self.result
        for key in ("parameters", "correlation", "residuals", "cost", "case", "status", "cost_history"):
            self.assertIn(key, r)
        self.assertEqual(r["correlation"]["names"], [PAD, ETA])
        m = r["correlation"]["matrix"]
        self.assertEqual(len(m), 2)
        self.assertAlmostEqual(m[0][0], 1.0)
        self.assertTrue(-1 <= m[0][1] <= 1)
        self.assertEqual(len(r["residuals"]), self.points)
        self.assertTrue(all(math.isfinite(x["residual"]) for x in r["residuals"]))
        self.assertEqual(r["case"]["pads"], "elastic")
        self.assertAlmostEqual(r["case"]["overrides"][PAD], r["parameters"][PAD]["value"])
        self.assertLess(r["cost"], r["initial_cost"])
        self.assertIn("synthetic hammer test", r["measurements"][0]["description"])
        self.assertIn("evaluations", self.stderr)  # the progress line

    def test_fitted_parameter_file(self):
        table = {r[0]: r for r in rows(self.fitted)[1:]}
        for key in TRUTH:
            self.assertEqual(table[key][3], "fit")
            self.assertAlmostEqual(float(table[key][1]), self.result["parameters"][key]["value"], delta=0)
        self.assertEqual(table["rail.mass_per_length"][3], "public")
        # The fitted file is a valid parameter file: the program reads it back.
        run("params", "--params", self.fitted, "--json")

    def test_residual_table(self):
        table = rows(self.residuals)
        self.assertEqual(table[0], ["measurement", "quantity", "frequency_hz", "speed_m_s", "measured", "model", "residual"])
        self.assertEqual(len(table) - 1, self.points)

    def test_bad_file_names_line_and_column(self):
        bad = os.path.join(self.dir, "bad.csv")
        with open(bad, "w") as f:
            f.write("# broken\nfrequency_hz,mobility_m_per_n_s\n10,1e-6\n20,nan\n")
        p = run("identify", "--measurement", f"rail={bad}", "--free", PAD, expect=2)
        self.assertIn("bad.csv:4", p.stderr)
        self.assertIn("mobility_m_per_n_s", p.stderr)
        p = run("identify", "--measurement", f"hammer={bad}", "--free", PAD, expect=2)
        self.assertIn("rail-elastic", p.stderr)

    def test_help(self):
        p = run("identify", "--help")
        self.assertIn("--measurement", p.stdout)


if __name__ == "__main__":
    unittest.main(argv=[sys.argv[0], "-v"])
