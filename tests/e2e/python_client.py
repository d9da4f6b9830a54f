#!/usr/bin/python3
"""End-to-end test of the Python client (clients/python) and its plots.

usage: python_client.py [WHEELSET_SERVER [PYTHON_STUBS_DIR]]   (default: $WHEELSET_SERVER,
$WHEELSET_PROTO_PYTHON, else the build tree). The plots go to $WHEELSET_PLOTS_DIR (kept), else to
a temporary directory removed when every test passed.

One local_server() for the whole test; every plot of wheelset_plots.py with --quick settings:
the PNG is written, is a PNG, is not small and has coloured (data) pixels; one physics or
behaviour check per data set; the client's API (errors, watch resume, jobs) and the script's
command line.
"""
import os
import shutil
import subprocess
import sys
import tempfile
import time
import unittest
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
if len(sys.argv) > 1:
    os.environ["WHEELSET_SERVER"] = sys.argv[1]
if len(sys.argv) > 2:
    os.environ["WHEELSET_PROTO_PYTHON"] = sys.argv[2]
sys.path.insert(0, str(REPO / "clients" / "python"))

import matplotlib.image  # noqa: E402
import numpy as np  # noqa: E402

import wheelset_plots  # noqa: E402
from wheelset_client import ServerError, local_server  # noqa: E402

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
# An empty figure with these axes and titles is ~28 kB (axes, text, grid), a plotted one 55 kB and more.
MIN_PNG_BYTES = 30_000
MIN_PNG_PIXELS = (400, 600)  # height, width: the smallest figure is 8 x 4.3 in at 110 dpi
# Axes, text and grid are black or gray; only data are drawn in colour.
MIN_COLOURED_FRACTION = 0.003
COLOURED_CHROMA = 0.3  # max(rgb) - min(rgb) of a coloured pixel
# The receptance peak is the grid point nearest the resonance (modal damping 1 % moves it by
# f zeta^2, far less than a step); one grid step either side.
PEAK_GRID_STEPS = 1
# The wheelset-on-track resonance is damped by the track: its contact-force peak lies within a
# few per cent of the undamped frequency (0.5 % seen).
ON_TRACK_PEAK_REL_TOL = 0.05
# At 1 Hz the track is quasi-static (sleeper-on-ballast resonance ~80 Hz: amplification ~1e-4).
TRACK_STATIC_REL_TOL = 0.01
# The same sum of squared line amplitudes as the server's, in another order.
ROUNDOFF_REL_TOL = 1e-9
# A one-parameter fit of one closed-form frequency meets it to the solver's tolerance; 1e-6 Hz
# is far above that and far below anything physical.
FIT_TOLERANCE_HZ = 1e-6
# Over one whole period of the load lines every cosine averages to zero: the mean is Q0 to round-off.
STATIC_LOAD_REL_TOL = 1e-9
STATIC_LOAD_N = 95e3  # not the reference 100 kN, to see the override reach the model
# On the creep grid (401 points, 1e-5..0.1 log-spaced) the largest force is within 0.5 % of the
# adhesion limit's (the curve is flat there).
ADHESION_FORCE_REL_TOL = 0.005
# The motor's breakdown (closed form) against its sampled curve: never below the samples but for
# round-off; --quick's 101 speeds put a sample within s_k / 10 of the peak at the nominal supply
# (s_k = 0.0575), where Kloss is down by (0.1)^2 / 2 = 0.5 %.
MOTOR_PEAK_ROUND_OFF = 1e-12
MOTOR_PEAK_GRID_REL_TOL = 0.01
# At the reference load scale the drive responds nearly linearly (0.2 % seen at 30 s).
TIME_VS_LINEAR_REL_TOL = 0.03
# Over the history the guidance carries on average the sum of the creep forces (the wheelset's
# longitudinal inertia averages out over 2 s).
FORCE_BALANCE_REL_TOL = 0.01
# A converged optimum is the best feasible iterate, with the variables clamped onto their bounds
# (Ipopt's iterates stay ~1e-6 relative inside them) and re-evaluated: 4e-6 relative seen.
OPTIMUM_VS_BEST_REL_TOL = 1e-4
# The whole test on 2 busy cores (the brief's bound).
TOTAL_BUDGET_S = 60.0


class PythonClient(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.t0 = time.monotonic()
        cls.out = os.environ.get("WHEELSET_PLOTS_DIR") or tempfile.mkdtemp(prefix="wheelset_python_client_")
        os.makedirs(cls.out, exist_ok=True)
        cls.server_cm = local_server(workers=2)
        cls.server = cls.server_cm.__enter__()
        cls.client = cls.server.client
        cls.quick = wheelset_plots.Settings(quick=True)

    @classmethod
    def tearDownClass(cls):
        cls.server_cm.__exit__(None, None, None)
        assert cls.server.process.returncode == 0, f"SIGTERM: exit status {cls.server.process.returncode}"
        elapsed = time.monotonic() - cls.t0
        print(f"python_client: {elapsed:.1f} s, plots in {cls.out}", file=sys.stderr)
        assert elapsed < TOTAL_BUDGET_S, f"{elapsed:.1f} s > {TOTAL_BUDGET_S} s"

    def plot(self, name, settings=None):
        r = wheelset_plots.PLOTS[name](self.client, self.out, settings or self.quick)
        for path in r["paths"]:
            self.check_png(path)
        return r["data"]

    def check_png(self, path):
        with open(path, "rb") as f:
            head = f.read(8)
        self.assertEqual(head, PNG_SIGNATURE, path)
        self.assertGreater(os.path.getsize(path), MIN_PNG_BYTES, path)
        img = matplotlib.image.imread(path)[..., :3]
        self.assertTrue(all(n >= m for n, m in zip(img.shape[:2], MIN_PNG_PIXELS)), f"{path}: {img.shape}")
        chroma = img.max(axis=2) - img.min(axis=2)
        self.assertGreater(np.mean(chroma > COLOURED_CHROMA), MIN_COLOURED_FRACTION, f"{path}: no data drawn")

    def assertPeakAt(self, f, amplitude, f0, band=0.2):
        sel = (f > (1 - band) * f0) & (f < (1 + band) * f0)
        peak = f[sel][np.argmax(amplitude[sel])]
        self.assertLessEqual(abs(peak - f0), PEAK_GRID_STEPS * (f[1] - f[0]) + 1e-9, f"peak {peak} Hz, mode {f0} Hz")

    def test_receptance(self):
        d = self.plot("receptance")
        modes = d["modes"].summary
        torsion = next(m["frequency_hz"] for m in modes["torsion"]["modes"] if m["kind"] == "elastic")
        t = d["torsion"].table("receptance_")
        self.assertPeakAt(t["frequency_hz"], t["crown_amplitude_rad_per_Nm"], torsion)
        # Q1 = -Q2 excites the antisymmetric mode (the wheels sit near the nodes of the symmetric one).
        anti = next(m["frequency_hz"] for m in modes["bending"]["modes"]
                    if m["kind"] == "elastic" and m["symmetry_index"] < 0)
        b = d["bending"].table("receptance_")
        self.assertPeakAt(b["frequency_hz"], b["anti_wheel1_amplitude_m_per_N"], anti)
        for rep in d["track"]:
            t = rep.table("rail_receptance_")
            self.assertEqual(t["frequency_hz"][0], 1.0)
            self.assertLess(abs(t["amplitude_m_per_N"][0] / rep.summary["static_receptance_m_per_N"] - 1),
                            TRACK_STATIC_REL_TOL, rep.case["pads"])

    def test_frf(self):
        for rep in self.plot("frf")["frf"]:
            t = rep.table("vertical_frf_")
            f, a = t["frequency_hz"], t["contact_force_equal_wheel1_amplitude_N_per_m"]
            f0 = rep.summary["wheelset_on_track_hz"]
            sel = (f > 0.5 * f0) & (f < 2 * f0)
            self.assertLess(abs(f[sel][np.argmax(a[sel])] / f0 - 1), ON_TRACK_PEAK_REL_TOL, rep.case["pads"])

    def test_spectra(self):
        for rep in self.plot("spectra")["spectra"]:
            t = rep.table("vertical_spectra_")
            for wheel in (0, 1):
                rms = np.sqrt(np.sum(t[f"contact_force_wheel{wheel + 1}_amplitude_N"] ** 2) / 2)
                expected = rep.summary["rms"]["contact_force_N"][wheel]
                self.assertLess(abs(rms / expected - 1), ROUNDOFF_REL_TOL)

    def test_contact_forces(self):
        s = wheelset_plots.Settings(quick=True, case={"overrides": {"contact.static_wheel_load": STATIC_LOAD_N}})
        rep = self.plot("forces", s)["forces"]
        q0 = rep.case["overrides"]["contact.static_wheel_load"]
        self.assertEqual(q0, STATIC_LOAD_N)
        t = rep.table("contact_forces_")
        for col in ("q1_n", "q2_n"):
            self.assertLess(abs(np.mean(t[col]) / q0 - 1), STATIC_LOAD_REL_TOL, col)

    def test_traction(self):
        d = self.plot("traction")
        rep, linear = d["forced"], d["linear"]
        self.assertIn("drive_history_" + rep.case["pads"], rep.tables, "the forced report's time histories")
        time_rms = rep.summary["time"]["rms"]["traction_force"]
        self.assertLess(abs(time_rms / linear.summary["linear"]["rms"]["traction_force"] - 1), TIME_VS_LINEAR_REL_TOL)
        h = rep.table("drive_history_")
        friction = np.mean(h["friction_wheel1_N"] + h["friction_wheel2_N"])
        self.assertLess(abs(np.mean(h["traction_force_N"]) / friction - 1), FORCE_BALANCE_REL_TOL)

    def test_creep(self):
        dry, wet = self.plot("creep")["creep"]
        t = dry.table("creep_curve_")
        k = int(np.argmax(t["force_n"]))
        self.assertTrue(0 < k < len(t["force_n"]) - 1, "dry: the creep force rises, then falls")
        self.assertLess(abs(t["force_n"][k] / dry.summary["adhesion_force_n"] - 1), ADHESION_FORCE_REL_TOL)
        self.assertGreater(wet.summary["adhesion_creepage"], dry.summary["adhesion_creepage"],
                           "wet rail reaches its adhesion limit at a larger creepage")

    def test_motor(self):
        rep = self.plot("motor")["motor"]
        t = rep.table("motor_torque_speed")
        for c in rep.summary["curves"]:
            sel = t["supply_frequency_hz"] == c["supply_frequency_hz"]
            peak, ck = np.max(t["torque_wheelset_nm"][sel]), c["breakdown"]["torque_wheelset_nm"]
            self.assertLessEqual(peak, ck * (1 + MOTOR_PEAK_ROUND_OFF), "the closed-form breakdown is the maximum")
            self.assertGreater(peak, ck * (1 - MOTOR_PEAK_GRID_REL_TOL), "the sampled curve reaches its breakdown")
            self.assertLess(t["torque_wheelset_nm"][sel][-1], 0, "each curve ends generating")

    def test_hopf(self):
        rep = self.plot("hopf")["hopf"]
        t = rep.table("hopf_")
        d, re = t["damping_degree"], t["max_real_part_per_s"]
        self.assertTrue(np.all(np.diff(re) < 0), f"more coupling damping, more stable: {re}")
        last_unstable, first_stable = d[re > 0][-1], d[re < 0][0]
        self.assertTrue(last_unstable < rep.summary["hopf_point"] < first_stable, rep.summary["hopf_point"])

    def test_study(self):
        s = self.plot("study")["study"]
        self.assertEqual((len(s["rows"]), s["failed"]), (3, 0))
        rows = sorted(s["rows"], key=lambda r: r["inputs"]["guidance_stiffness_n_m"])
        rms = [r["values"]["traction_force_rms_n"] for r in rows]
        self.assertTrue(np.all(np.diff(rms) > 0), f"a stiffer guidance, a larger traction RMS: {rms}")

    def test_optimisation(self):
        d = self.plot("optimisation")
        events, res = d["events"], d["result"]
        self.assertEqual([e["sequence"] for e in events], list(range(1, len(events) + 1)))
        self.assertIn(res["status"], ("solved", "acceptable"), res["message"])
        best = [e["best_objective"] for e in events if e["current_point"]]
        self.assertTrue(np.all(np.diff(best) <= 0), "the best objective never rises")
        self.assertLess(abs(res["optimum"]["objective"] / best[-1] - 1), OPTIMUM_VS_BEST_REL_TOL,
                        "the optimum is the best iterate")
        self.assertLess(res["optimum"]["objective"], res["reference"]["objective"])

    def test_api(self):
        c = self.client
        with self.assertRaises(ServerError) as e:
            c.analyse("track", {"line_spacing_hz": -1})
        self.assertEqual(e.exception.code, "INVALID_ARGUMENT")
        self.assertIn("case.line_spacing_hz = -1", e.exception.details)
        with self.assertRaises(ServerError) as e:
            c.analyse("receptance", model="shear")
        self.assertIn("options.model", e.exception.details)
        with self.assertRaises(ValueError):
            c.analyse("track", {"pads": "soft"})
        with self.assertRaises(ServerError) as e:
            c.get_job("job-0000000000000000")
        self.assertEqual(e.exception.code, "NOT_FOUND")
        info = c.model_info()
        self.assertTrue(info["git_revision"])
        self.assertEqual(info["outputs"]["static_guidance_deflection_m"]["cost"], "stationary regime")
        self.assertEqual(info["outputs"]["traction_force_rms_time_n"]["cost"], "time-domain integration")
        job = c.start_job("study", base_case={"line_spacing_hz": 0.5}, outputs=["traction_force_rms_n"],
                          variables=[{"name": "guidance_stiffness_n_m", "lower": 1e7, "upper": 2e7, "levels": 2}])
        seen = []
        events = c.watch(job, on_event=seen.append)
        self.assertEqual((events, events[-1]["state"]), (seen, "succeeded"))
        self.assertEqual(c.watch(job, after_sequence=2), events[2:], "watch resumes after a sequence")
        self.assertEqual(c.get_job(job)["result"]["rows"][1]["inputs"], {"guidance_stiffness_n_m": 2e7})
        self.assertIn(job, [j["job_id"] for j in c.list_jobs(state="succeeded")])
        with self.assertRaises(ServerError) as e:
            c.cancel(job)
        self.assertEqual(e.exception.code, "FAILED_PRECONDITION")
        # The result streamed (GetJobResult) is the one GetJob carries inline for a small result.
        streamed = c.get_job_result(job)
        self.assertEqual([list(r.inputs) for r in streamed.study.rows], [[1e7], [2e7]])
        self.assertEqual(c.get_job(job)["result_bytes"], streamed.ByteSize())
        self.assertEqual(c.list_jobs(with_payload=True)[0]["result"]["rows"][1]["inputs"], {"guidance_stiffness_n_m": 2e7})
        gone = c.delete_job(job)
        self.assertEqual((gone["job_id"], gone["state"], gone["events_deleted"]), (job, "succeeded", len(events)))
        self.assertNotIn(job, [j["job_id"] for j in c.list_jobs()])
        with self.assertRaises(ServerError) as e:
            c.delete_job(job)
        self.assertEqual(e.exception.code, "NOT_FOUND")
        # An identification: a closed-form frequency the model meets exactly at one ballast stiffness.
        fit = c.start_identification([("frequencies", "lab.csv", "quantity,value_hz,sigma_hz\n"
                                       "sleeper_antiresonance_elastic,150,3\n")], ["track.ballast_stiffness=1e7:1e10"],
                                     {"pads": "elastic"})
        done = c.wait(fit)
        self.assertEqual(done["state"], "succeeded")
        r = done["result"]
        self.assertEqual(r.summary["status"], "converged")
        self.assertAlmostEqual(r.summary["residuals"][0]["model"], 150.0, delta=FIT_TOLERANCE_HZ)
        self.assertIn("track.ballast_stiffness,", r.files["fitted_parameters.csv"])

    def test_command_line(self):
        script = str(REPO / "clients" / "python" / "wheelset_plots.py")
        h = subprocess.run([sys.executable, script, "--help"], capture_output=True, text=True, timeout=30)
        self.assertEqual(h.returncode, 0)
        self.assertIn("--out-dir", h.stdout)
        out = os.path.join(self.out, "cli")
        r = subprocess.run([sys.executable, script, "--server", self.server.address, "--out-dir", out, "creep"],
                           capture_output=True, text=True, timeout=60)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.check_png(os.path.join(out, "creep_curve.png"))
        bad = subprocess.run([sys.executable, script, "--server", self.server.address, "nope"],
                             capture_output=True, text=True, timeout=30)
        self.assertEqual(bad.returncode, 2)


if __name__ == "__main__":
    result = unittest.main(argv=sys.argv[:1], verbosity=2, exit=False).result
    if result.wasSuccessful() and not os.environ.get("WHEELSET_PLOTS_DIR"):
        shutil.rmtree(PythonClient.out, ignore_errors=True)
    sys.exit(0 if result.wasSuccessful() else 1)
