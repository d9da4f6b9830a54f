#!/usr/bin/python3
"""The main job's plots show the main job's files: every curve equals its CSV column.

usage: main_job_plot_data.py [PATH_TO_WHEELSET]   (default build/clients/cli/wheelset)

Runs the `wheelset` program locally (no server) as scripts/main.sh does, shorter (a 2 s contact-
force record, a 6 s forced response on 0.5 Hz lines, 2 optimiser iterations, a 4-point Pareto
front; the converter-fed drive's motor, Campbell diagram and start-up as main.sh runs them, about
a second), into a temporary directory; draws every figure of clients/python/main_job_plots.py
from it (matplotlib Agg) and compares the x/y data of every data curve (Line2D gid "data:<key>")
of every axis with the CSV column this test expects for that key (its own table, its own CSV
reader and 1/3-octave bands): a curve drawn from a wrong column, or a column left out, fails.
Also: no empty axes, no axis label that is an identifier, the case in the titles, the thesis's
values where drawn (the Campbell diagram's fixed-supply mode frequencies, the motor's Fig. 47
supply frequencies), the command line's --from-dir writing every PNG without the gRPC stubs, and
the Pareto plot's reference design, optimum and margin limit where optimise.json puts them. A
last test plots a copy of the files with two columns swapped and checks that the comparison then
fails.
"""
import csv
import json
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
import unittest
from pathlib import Path

os.environ.setdefault("MPLBACKEND", "Agg")
REPO = Path(__file__).resolve().parents[2]
WHEELSET = sys.argv.pop(1) if len(sys.argv) > 1 else str(REPO / "build" / "clients" / "cli" / "wheelset")
sys.path.insert(0, str(REPO / "clients" / "python"))

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import main_job_plots as mjp  # noqa: E402

# A plotted value is the CSV's number parsed the same way, divided by 1e3, multiplied by 100, or a
# band sum of squares (summation order may differ): equal to a few ulps.
REL_TOL = 1e-12
ZOOM_S = 0.25  # fig_contact_forces' zoom
PADS = ("rigid", "elastic")
# MODEL.md section 6 (the thesis's published figures).
THESIS_TORSION_HZ = (54.5, 494.6)
THESIS_BENDING_HZ = (80.3, 213.1)
THESIS_ON_TRACK_HZ = {"rigid": 40.0, "elastic": 36.0}
THESIS_ANTIRESONANCE_HZ = {"rigid": 200.0, "elastic": 150.0}
THESIS_NOMINAL_SPEED_KMH = 71.4
THESIS_NOMINAL_TORQUE_KNM = 29.443
THESIS_FIG47_HZ = (25.0, 45.0, 48.0, 50.0)             # §6.2 Fig. 47, the converter-fed stand motor
THESIS_FIXED_SUPPLY_MODES_HZ = (22.5, 54.5, 19.8)      # rotor-shaft, torsion, rebound
CAMPBELL_MODES = ("rotor_shaft", "torsion_1", "torsion_2", "rebound")
# the start-up's curves: key -> (columns of start_up_history.csv summed, factor)
START_UP_CURVES = {"speed": (("speed_kmh",), 1.0), "supply_frequency": (("supply_frequency_hz",), 1.0),
                   "motor_torque": (("motor_torque_wheelset_nm",), 1e-3),
                   "demand": (("demand_wheelset_torque_nm",), 1e-3), "torque_factor": (("torque_factor",), 1.0),
                   "mean_creepage": (("creepage_wheel1", "creepage_wheel2"), 0.5),
                   "measured_creepage": (("measured_creepage",), 1.0),
                   "adhesion_limit_creepage": (("adhesion_limit_creepage",), 1.0),
                   "traction_force": (("traction_force_n",), 1e-3),
                   "coupling_torque": (("coupling_torque_wheelset_nm",), 1e-3)}
IDENTIFIER = re.compile(r"[a-z0-9]+_[a-z0-9]+_[a-z0-9]+")  # e.g. traction_force_rms_n


def run(*args, stdout=None, ok=(0,)):
    p = subprocess.run([WHEELSET, *args], stdout=stdout or subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                       timeout=120)
    if p.returncode not in ok:
        raise AssertionError(f"wheelset {' '.join(args)}: exit {p.returncode}: {p.stderr}")


def make_main_job_files(d):
    """The files scripts/main.sh writes (same commands and defaults, shorter time records)."""
    def to_json(name, *args):
        with open(os.path.join(d, name + ".json"), "w") as f:
            run(*args, "--json", stdout=f)
    to_json("modes", "modes")
    for model in ("torsion", "bending"):
        run("receptance", "--model", model, "--method", "modal", "--out", os.path.join(d, f"receptance_{model}.csv"))
    for name in ("track", "frf", "spectra"):
        to_json(name, name, "--out-dir", d)
    to_json("forces", "forces", "--duration", "2", "--out-dir", d)
    run("stationary", "--out-dir", d)
    to_json("forced", "forced", "--method", "both", "--duration", "6", "--transient", "2", "--df", "0.5",
            "--out-dir", d)
    # 2 iterations do not converge: exit 3, the file written all the same
    run("optimise", "--max-iterations", "2", "--no-time-check", "--out", os.path.join(d, "optimise.json"), ok=(0, 3))
    # 4 points instead of 12 (~4 s), on optimise's problem and case so that its reference design and
    # optimum are drawn (--df 0.5 would change the objective's case, and saves nothing: 4.0 s)
    run("pareto", "--points", "4", "--out-dir", d)
    # the drive on a converter, as main.sh runs it (each under a second)
    to_json("motor", "motor", "--out-dir", d)
    to_json("campbell", "campbell", "--condition", "wet", "--mu-s", "0.30", "--out-dir", d)
    to_json("start_up", "start-up", "--condition", "wet", "--mu-s", "0.30", "--set", "control.start_torque_ratio=1.4",
            "--out-dir", d)


def read(path):
    """{column: float array, or list of text}: the test's own reader (csv module)."""
    with open(path, newline="") as f:
        rows = list(csv.reader(line for line in f if not line.startswith("#")))
    cols = {}
    for i, name in enumerate(rows[0]):
        values = [r[i] for r in rows[1:]]
        try:
            cols[name] = np.array([float(v) for v in values])
        except ValueError:
            cols[name] = values
    return cols


def no_zeros(a):
    return np.where(a > 0, a, np.nan)


def phase(p):
    u = np.unwrap(p)  # numpy's unwrap, started at -pi rather than +pi
    return u - 2 * math.pi if u[0] >= math.pi - 1e-6 else u


def bands(f, a):
    """1/3-octave (base 10) band PSD from line amplitudes: (centre, sum(a^2/2)/width) per band
    inside [min f, max f] of the positive lines holding at least one line."""
    f, a = np.asarray(f), np.asarray(a)
    f, a = f[f > 0], a[f > 0]
    out = []
    for k in range(-40, 40):
        c = 10.0 ** (k / 10.0)
        lo, hi = c * 10.0 ** (-0.05), c * 10.0 ** 0.05
        sel = (f >= lo) & (f < hi)
        if sel.any() and lo >= f.min() - 1e-12 and hi <= f.max() + 1e-12:
            out.append((c, float(np.sum(a[sel] ** 2)) / 2 / (hi - lo)))
    return np.array([c for c, _ in out]), np.array([p for _, p in out])


def expected(d):
    """figure name -> {curve key: (x, y)} from the CSV columns."""
    e = {}
    r = e["receptance"] = {}
    for model, suffix, probes in (("torsion", "rad_per_Nm", ("wheel1", "wheel2", "crown")),
                                  ("bending", "m_per_N", ("sym_wheel1", "sym_wheel2", "anti_wheel1", "anti_wheel2"))):
        t = read(os.path.join(d, f"receptance_{model}.csv"))
        for p in probes:
            r[f"{model}/{p}/amplitude"] = (t["frequency_hz"], t[f"{p}_amplitude_{suffix}"])
            r[f"{model}/{p}/phase"] = (t["frequency_hz"], phase(t[f"{p}_phase_rad"]))
    tr, fr, sp, cf, dh, ds = ({} for _ in range(6))
    e.update(track_receptance=tr, frf=fr, spectra=sp, contact_forces=cf, traction_history=dh, drive_spectra=ds)
    for pads in PADS:
        t = read(os.path.join(d, f"rail_receptance_{pads}.csv"))
        tr[f"{pads}/amplitude"] = (t["frequency_hz"], t["amplitude_m_per_N"])
        tr[f"{pads}/phase"] = (t["frequency_hz"], phase(t["phase_rad"]))
        t = read(os.path.join(d, f"vertical_frf_{pads}.csv"))
        for ex in ("equal", "opposite"):
            fr[f"{pads}/{ex}/amplitude"] = (t["frequency_hz"], t[f"contact_force_{ex}_wheel1_amplitude_N_per_m"])
            fr[f"{pads}/{ex}/phase"] = (t["frequency_hz"], phase(t[f"contact_force_{ex}_wheel1_phase_rad"]))
        t = read(os.path.join(d, f"vertical_spectra_{pads}.csv"))
        if pads == "rigid":
            sp["roughness/amplitude"] = (t["frequency_hz"], no_zeros(t["roughness_amplitude_m"]))
            sp["roughness/psd"] = bands(t["frequency_hz"], t["roughness_amplitude_m"])
        sp[f"{pads}/wheel1/amplitude"] = (t["frequency_hz"], no_zeros(t["contact_force_wheel1_amplitude_N"]))
        for w in ("wheel1", "wheel2"):
            sp[f"{pads}/{w}/psd"] = bands(t["frequency_hz"], t[f"contact_force_{w}_amplitude_N"])
        t = read(os.path.join(d, f"contact_forces_{pads}.csv"))
        zoom = t["time_s"] <= ZOOM_S
        for q in ("q1_n", "q2_n"):
            cf[f"{pads}/{q}/record"] = (t["time_s"], t[q] / 1e3)
            cf[f"{pads}/{q}/zoom"] = (t["time_s"][zoom], t[q][zoom] / 1e3)
        t = read(os.path.join(d, f"drive_history_{pads}.csv"))
        for col in ("traction_force_N", "friction_wheel1_N", "friction_wheel2_N", "motor_torque_N*m",
                    "coupling_torque_N*m"):
            dh[f"{pads}/{col}"] = (t["time_s"], t[col] / 1e3)
        lin = read(os.path.join(d, f"drive_spectra_linear_{pads}.csv"))
        tim = read(os.path.join(d, f"drive_spectra_time_{pads}.csv"))
        f, ft = lin["frequency_hz"], tim["frequency_hz"]
        df = f[1] - f[0]
        on = np.abs(ft / df - np.round(ft / df)) < 1e-6
        ds[f"{pads}/linear/traction_force"] = (f, no_zeros(lin["traction_force_amplitude_N"]))
        ds[f"{pads}/time/traction_force"] = (ft[on], no_zeros(tim["traction_force_amplitude_N"][on]))
        for name in ("motor_torque", "coupling_torque"):
            ds[f"{pads}/linear/{name}"] = (f, no_zeros(lin[f"{name}_amplitude_N*m"]))
        for name in ("traction_force", "friction_wheel1", "friction_wheel2"):
            ds[f"{pads}/linear/{name}/psd"] = bands(f, lin[f"{name}_amplitude_N"])
        fc, psd = bands(ft[ft >= f[0] - 1e-9], tim["traction_force_amplitude_N"][ft >= f[0] - 1e-9])
        keep = np.isin(np.round(fc, 9), np.round(bands(f, np.ones_like(f))[0], 9))
        ds[f"{pads}/time/traction_force/psd"] = (fc[keep], psd[keep])
        # The ratio at the lines both files hold, NaN where the linearised line is below the floor.
        lines = np.intersect1d(np.round(f / df), np.round(ft[on] / df))
        lin_a = lin["traction_force_amplitude_N"][np.isin(np.round(f / df), lines)]
        tim_a = tim["traction_force_amplitude_N"][on][np.isin(np.round(ft[on] / df), lines)]
        floor = mjp.RATIO_FLOOR_REL * lin_a.max()
        ds[f"{pads}/ratio/traction_force"] = (lines * df, np.where(lin_a >= floor, tim_a / np.where(lin_a > 0, lin_a, 1),
                                                                   np.nan))
    t = read(os.path.join(d, "nominal_torque_speed.csv"))
    cond = np.array(t["condition"])
    nt = e["nominal_torque_speed"] = {}
    for c in ("dry", "wet"):
        s = cond == c
        ok = t["achievable"][s] > 0
        nt[f"{c}/speed_kmh"] = (t["mu_s"][s], np.where(ok, t["speed_kmh"][s], np.nan))
        nt[f"{c}/adhesion_torque"] = (t["mu_s"][s], t["adhesion_torque_nm"][s] / 1e3)
        nt[f"{c}/creepage"] = (t["mu_s"][s], np.where(ok, 100 * t["creepage"][s], np.nan))
    with open(os.path.join(d, "optimise.json")) as fh:
        h = json.load(fh)["history"]
    its = np.array([x["iteration"] for x in h], dtype=float)
    viol = np.array([x.get("infeasibility") or 0.0 for x in h], dtype=float)
    e["optimisation_history"] = {"history/objective": (its, np.array([x["objective"] for x in h])),
                                 "history/infeasibility": (its, np.where(viol > 0, viol, np.nan))}
    t = read(os.path.join(d, "pareto.csv"))
    margin = t["stability_margin_per_s [1/s]"]
    e["pareto"] = {"front/objective": (margin, t["traction_force_rms_n [N]"]),
                   "front/guidance_stiffness_n_m": (margin, t["guidance_stiffness_n_m"] / 1e6),
                   "front/coupling_damping_degree": (margin, t["coupling_damping_degree"]),
                   "front/crown_position_m": (margin, t["crown_position_m"])}
    t = read(os.path.join(d, "motor_torque_speed.csv"))
    e["motor_torque_speed"] = {}
    for f1 in sorted(set(t["supply_frequency_hz"])):
        s = t["supply_frequency_hz"] == f1
        e["motor_torque_speed"][f"f1_{f1:.6g}_hz/torque_wheelset"] = (t["rotor_speed_rpm"][s],
                                                                      t["torque_wheelset_nm"][s] / 1e3)
    t = read(os.path.join(d, "campbell.csv"))
    x = read(os.path.join(d, "campbell_crossings.csv"))
    cd = e["campbell"] = {f"mode/{m}": (t["speed_kmh"], t[f"{m}_hz"]) for m in CAMPBELL_MODES}
    for k in (6, 12):
        cd[f"order{k}/frequency"] = (t["speed_kmh"], t[f"order{k}_hz"])
        cd[f"order{k}/traction_amplitude"] = (t["speed_kmh"], t[f"order{k}_traction_amplitude_n"])
    cd["crossings"] = (x["speed_kmh"], x["frequency_hz"])
    t = read(os.path.join(d, "start_up_history.csv"))
    e["start_up"] = {k: (t["time_s"], factor * sum(t[c] for c in cols))
                     for k, (cols, factor) in START_UP_CURVES.items()}
    return e


def curves(fig):
    """{key: (x, y)} of the figure's data curves, and the axes without one."""
    found, empty = {}, []
    for i, ax in enumerate(fig.axes):
        lines = [ln for ln in ax.get_lines() if (ln.get_gid() or "").startswith("data:")]
        if not lines:
            empty.append(i)
        for ln in lines:
            key = ln.get_gid()[len("data:"):]
            assert key not in found, f"curve {key} drawn twice"
            found[key] = (np.asarray(ln.get_xdata(), dtype=float), np.asarray(ln.get_ydata(), dtype=float))
    return found, empty


def mismatches(fig, want):
    """What differs between the figure's curves and the expected columns (empty: none)."""
    got, _ = curves(fig)
    bad = [f"{k}: not plotted" for k in sorted(set(want) - set(got))]
    bad += [f"{k}: plotted, not expected" for k in sorted(set(got) - set(want))]
    for k in sorted(set(want) & set(got)):
        for axis, g, w in zip("xy", got[k], want[k]):
            w = np.asarray(w, dtype=float)
            if g.shape != w.shape:
                bad.append(f"{k}: {axis} has {g.size} points, the file {w.size}")
            elif not np.array_equal(np.isnan(g), np.isnan(w)):
                bad.append(f"{k}: {axis} NaN at {np.count_nonzero(np.isnan(g))} points, expected at "
                           f"{np.count_nonzero(np.isnan(w))}")
            elif not np.allclose(g[~np.isnan(g)], w[~np.isnan(w)], rtol=REL_TOL, atol=0):
                i = int(np.nanargmax(np.abs(g - w) / np.maximum(np.abs(w), 1e-300)))
                bad.append(f"{k}: {axis}[{i}] = {g[i]!r}, the file's {w[i]!r}")
    return bad


class MainJobPlots(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.dir = cls.tmp.name
        make_main_job_files(cls.dir)
        cls.files = mjp.MainJobFiles(cls.dir)
        cls.want = expected(cls.dir)
        cls.figs = {name: fn(cls.files) for name, (fn, _) in mjp.FIGURES.items()}

    @classmethod
    def tearDownClass(cls):
        for fig in cls.figs.values():
            plt.close(fig)
        cls.tmp.cleanup()

    def test_every_curve_equals_its_csv_column(self):
        self.assertEqual(set(self.figs), set(self.want))
        for name, fig in self.figs.items():
            with self.subTest(figure=name):
                self.assertEqual(mismatches(fig, self.want[name]), [])

    def test_no_empty_axes_and_labels_in_words(self):
        for name, fig in self.figs.items():
            with self.subTest(figure=name):
                self.assertEqual(curves(fig)[1], [], "axes without a data curve")
                for ax in fig.axes:  # an x label may be left to the bottom panel of a shared axis
                    self.assertTrue(ax.get_ylabel(), "an axis without a label")
                    for label in (ax.get_xlabel(), ax.get_ylabel()):
                        self.assertIsNone(IDENTIFIER.search(label), f"identifier in the label {label!r}")
                # the bottom panel (a twin axis, added last, shares its parent's place)
                low = min(ax.get_position().y0 for ax in fig.axes)
                self.assertTrue(any(ax.get_xlabel() for ax in fig.axes if ax.get_position().y0 == low))

    def test_titles_state_the_case(self):
        for name in ("frf", "spectra", "contact_forces", "traction_history", "drive_spectra"):
            title = self.figs[name]._suptitle.get_text()
            with self.subTest(figure=name):
                self.assertRegex(title, r"km/h \(\d+\.\d+ m/s\)")
        for name in ("traction_history", "drive_spectra"):
            text = self.figs[name]._suptitle.get_text() + " ".join(a.get_title() for a in self.figs[name].axes)
            self.assertIn("μ_s = 0.2958", text)
            self.assertIn("RMS", text)
            self.assertIn("README", text)
        self.assertIn("RMS", self.figs["spectra"]._suptitle.get_text())

    def thesis(self, name):
        """{gid: [Line2D, ...]} of the figure's thesis markers and lines."""
        found = {}
        for ax in self.figs[name].axes:
            for ln in ax.get_lines():
                if (ln.get_gid() or "").startswith("thesis:"):
                    found.setdefault(ln.get_gid(), []).append(ln)
        return found

    def thesis_x(self, name):
        return {float(ln.get_xdata()[0]) for lines in self.thesis(name).values() for ln in lines}

    def thesis_y(self, name):
        return {float(ln.get_ydata()[0]) for lines in self.thesis(name).values() for ln in lines}

    def test_thesis_values_drawn(self):
        self.assertEqual(self.thesis_x("receptance"), set(THESIS_TORSION_HZ + THESIS_BENDING_HZ))
        self.assertEqual(self.thesis_x("frf"), set(THESIS_ON_TRACK_HZ.values()) | set(THESIS_ANTIRESONANCE_HZ.values()))
        speed = self.thesis("nominal_torque_speed")["thesis:nominal_speed"][0]
        self.assertEqual(float(speed.get_ydata()[0]), THESIS_NOMINAL_SPEED_KMH)
        with open(os.path.join(self.dir, "forced.json")) as f:
            forced = json.load(f)["presets"]
        for pads in PADS:  # the plotter's thesis RMS are the ones the CLI reports as published
            for k, v in forced[pads]["published_rms"].items():
                self.assertEqual(mjp.THESIS["forced_rms"][pads][k], v)
        self.assertIn("thesis:traction_force_rms", self.thesis("traction_history"))
        # the converter-fed drive: Fig. 47's supply frequencies at their synchronous speeds (60 f1 / p
        # rpm), each with a curve of ours; the nominal torque; the fixed-supply mode frequencies
        with open(os.path.join(self.dir, "motor.json")) as f:
            pole_pairs = json.load(f)["supply_law"]["pole_pairs"]
        motor = self.thesis("motor_torque_speed")
        self.assertEqual({float(ln.get_xdata()[0]) for gid, lines in motor.items() if "Fig. 47" in gid for ln in lines},
                         {60 * f / pole_pairs for f in THESIS_FIG47_HZ})
        self.assertEqual(float(motor["thesis:nominal_torque"][0].get_ydata()[0]), THESIS_NOMINAL_TORQUE_KNM)
        drawn = curves(self.figs["motor_torque_speed"])[0]
        for f1 in THESIS_FIG47_HZ:
            self.assertIn(f"f1_{f1:g}_hz/torque_wheelset", drawn)
        self.assertEqual(self.thesis_y("campbell"), set(THESIS_FIXED_SUPPLY_MODES_HZ))

    def test_converter_titles(self):
        """The converter figures' titles: the case (wet rail, mu_s 0.30, the starting torque), the
        crossings and the thesis comparison, the README section."""
        campbell, start_up = (self.figs[n]._suptitle.get_text() for n in ("campbell", "start_up"))
        for text in ("wet rail", "static_friction = 0.3", "3 crossings", "vs 54.5 Hz", "README"):
            self.assertIn(text, campbell)
        for text in ("wet rail", "control.start_torque_ratio = 1.4", "anti-slip on", "reached 70.0 km/h", "README"):
            self.assertIn(text, start_up)
        self.assertIn("Fig. 47", self.figs["motor_torque_speed"]._suptitle.get_text())

    def test_command_line_writes_every_png(self):
        out = os.path.join(self.dir, "plots")
        p = subprocess.run([sys.executable, str(REPO / "clients" / "python" / "wheelset_plots.py"), "--from-dir",
                            self.dir, "--out-dir", out, "nominal_torque_speed", "optimisation_history", "pareto",
                            "motor_torque_speed", "campbell", "start_up"],
                           capture_output=True, text=True, timeout=120,
                           env=dict(os.environ, WHEELSET_PROTO_PYTHON="/nonexistent"))  # no stubs needed
        self.assertEqual(p.returncode, 0, p.stderr)
        for name in ("nominal_torque_speed", "optimisation_history", "pareto", "motor_torque_speed", "campbell",
                     "start_up"):
            with open(os.path.join(out, name + ".png"), "rb") as f:
                self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")

    def test_pareto_design_markers_and_limit(self):
        """The reference design and optimise.json's optimum drawn where optimise.json puts them (the
        objective, linearised; the margin at the descending branch), on the front and on each
        variable's panel; the problem's margin limit as a line on every panel; the x axis reversed
        (more stable to the right); the case in the title."""
        with open(os.path.join(self.dir, "optimise.json")) as f:
            o = json.load(f)
        margin = next(c for c in o["constraints"] if c["output"] == "stability_margin_per_s")
        self.assertEqual(margin["scenario"], "descending-branch")
        want = {"reference": (margin["reference_value"], o["reference"]["objective"]["linear"],
                              o["reference"]["variables"]),
                "optimum": (margin["value"], o["objective"]["linear"], o["variables"])}
        fig = self.figs["pareto"]
        front, panels = fig.axes[0], fig.axes[1:]
        scale = {"guidance_stiffness_n_m": 1e-6, "coupling_damping_degree": 1.0, "crown_position_m": 1.0}
        for what, (x, y, variables) in want.items():
            with self.subTest(marker=what):
                drawn = [ln for ln in front.get_lines() if ln.get_gid() == f"ours:{what}"]
                self.assertEqual(len(drawn), 1)
                self.assertTrue(np.allclose([drawn[0].get_xdata()[0], drawn[0].get_ydata()[0]], [x, y], rtol=1e-9))
                for ax in panels:
                    key = next(ln.get_gid() for ln in ax.get_lines() if (ln.get_gid() or "").startswith("data:"))
                    name = key.split("/")[-1]
                    marker = [ln for ln in ax.get_lines() if ln.get_gid() == f"ours:{what}"]
                    self.assertEqual(len(marker), 1, name)
                    self.assertTrue(np.isclose(marker[0].get_ydata()[0], variables[name] * scale[name], rtol=1e-9))
        for ax in fig.axes:
            limit = [ln for ln in ax.get_lines() if ln.get_gid() == "ours:limit"]
            self.assertEqual([float(ln.get_xdata()[0]) for ln in limit], [margin["upper"]])
            self.assertTrue(ax.xaxis_inverted())
        title = fig._suptitle.get_text()
        for text in ("creepage ratio 2", "μ_s = 0.2958", "descending-branch", "rigid pads", "elastic pads", "README"):
            self.assertIn(text, title)

    def test_a_swapped_column_fails(self):
        """The comparison can fail: Q1 and Q2 swapped in a copy of a file, the traction force with
        the friction force of wheel 1 in another, the coupling damping with the crown position along
        the Pareto front in a third; the motor's torque at the wheelset with the motor's own, the
        first torsion mode with the rebound in the Campbell diagram, the measured creepage with the
        adhesion-limit creepage in the start-up."""
        bad = os.path.join(self.dir, "swapped")
        os.makedirs(bad)
        for n in os.listdir(self.dir):
            if os.path.isfile(os.path.join(self.dir, n)):
                shutil.copy(os.path.join(self.dir, n), bad)
        for name, a, b in (("contact_forces_rigid.csv", "q1_n", "q2_n"),
                           ("drive_spectra_linear_elastic.csv", "traction_force_amplitude_N",
                            "friction_wheel1_amplitude_N"),
                           ("pareto.csv", "coupling_damping_degree", "crown_position_m"),
                           ("motor_torque_speed.csv", "torque_wheelset_nm", "torque_motor_nm"),
                           ("campbell.csv", "torsion_1_hz", "rebound_hz"),
                           ("start_up_history.csv", "measured_creepage", "adhesion_limit_creepage")):
            path = os.path.join(bad, name)
            with open(path) as f:
                text = f.read().replace(a, "@").replace(b, a).replace("@", b)
            with open(path, "w") as f:
                f.write(text)
        files = mjp.MainJobFiles(bad)
        for fig_name, key in (("contact_forces", "rigid/q1_n/record"),
                              ("drive_spectra", "elastic/linear/traction_force"),
                              ("pareto", "front/coupling_damping_degree"),
                              ("motor_torque_speed", "f1_25_hz/torque_wheelset"),
                              ("campbell", "mode/torsion_1"), ("start_up", "measured_creepage")):
            fig = mjp.FIGURES[fig_name][0](files)
            found = mismatches(fig, self.want[fig_name])
            plt.close(fig)
            self.assertTrue(any(m.startswith(key + ":") for m in found), found)


if __name__ == "__main__":
    unittest.main(verbosity=2)
