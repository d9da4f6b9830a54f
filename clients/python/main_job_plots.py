"""Figures of the main job's files: every curve is a column of a CSV that scripts/main.sh writes
into out/ (the same method, speed, pads and duration), titles and reference lines come from the
JSON summaries written beside them (`<command>.json`, the command's --json document), and the
thesis's published values (MODEL.md section 6) are drawn as markers labelled "thesis".

    clients/python/wheelset_plots.py --from-dir out --out-dir out/plots

Each figure is a function fig_<name>(files) -> matplotlib Figure (FIGURES); a data curve carries
its key as the Line2D's gid ("data:<key>"), a thesis marker "thesis:<what>", a reference line of
ours "ours:<what>" (tests/e2e/main_job_plot_data.py compares every data curve with its CSV column).
Needs only numpy and matplotlib (no server, no stubs); the converter-fed drive's figures (motor,
Campbell diagram, start-up) are the Python client's (wheelset_client.plots, .converter_plots, which
import without the stubs) drawn from the files, with the thesis's values added.
"""
import json
import math
import os
import sys
import textwrap
from fractions import Fraction

import matplotlib

matplotlib.use("Agg")
import matplotlib.lines  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker as mticker  # noqa: E402
import matplotlib.transforms as mtransforms  # noqa: E402
import numpy as np  # noqa: E402

from wheelset_client import converter_plots  # noqa: E402
from wheelset_client import plots as client_plots  # noqa: E402

DPI = 110
PADS = ("rigid", "elastic")
# The thesis's published figures (MODEL.md section 6; solver/include/wheelset/parameters/published.hpp).
# tests/regression/reference_figures.json holds our model's values, not these.
THESIS = {
    "torsion_hz": (54.5, 494.6),
    "bending_hz": (80.3, 213.1),                 # symmetric, antisymmetric
    "suspended_mass_hz": (4.0, 5.0),             # bogie bounce and roll lie in 4-5 Hz
    "wheelset_on_track_hz": {"rigid": 40.0, "elastic": 36.0},
    "rail_antiresonance_hz": {"rigid": 200.0, "elastic": 150.0},
    "rebound_hz": 19.8,
    "rotor_shaft_hz": 22.5,                      # undamped, creep-free (k_a is calibrated to it)
    "fig47_supply_hz": (25.0, 45.0, 48.0, 50.0),  # Fig. 47: the converter-fed stand motor's family
    "nominal_speed_kmh": 71.4,
    "nominal_wheelset_torque_nm": 29443.0,
    "static_wheel_load_n": 100e3,
    # forced response at the adhesion limit, damping degrees 0.1 (N, N*m)
    "forced_rms": {"rigid": {"traction_force": 1337.0, "motor_torque": 351.0,
                             "friction_wheel1": 914.0, "friction_wheel2": 800.0},
                   "elastic": {"traction_force": 1445.0, "motor_torque": 374.0,
                               "friction_wheel1": 755.0, "friction_wheel2": 634.0}},
    # peaks of that response's spectra: 4-5 Hz, ~20 Hz, ~40/36 Hz, ~200/150 Hz (rigid/elastic)
    "drive_spectrum_peaks_hz": {"rigid": (20.0, 40.0, 200.0), "elastic": (20.0, 36.0, 150.0)},
}
# Where the README explains the deviations from the thesis (section names).
README_SECTIONS = {"modes": "The models > Torsion and bending", "track": "The models > Track",
                   "vertical": "The models > Vertical interaction",
                   "drive": "The models > Longitudinal drive", "calibrated": "The models > Calibrated set",
                   "converter": "The models > The drive on a converter"}
# A ratio of two line spectra is drawn only where its denominator (the linearised amplitude) is at
# least this fraction of that spectrum's largest line: below it both lines are tiny (the 0.25 Hz
# line carries no load, lines far above the modes are 1e-4 of the peak and less) and the ratio
# shows the integration's round-off, not the model.
RATIO_FLOOR_REL = 1e-3
# 1/3-octave bands (base 10, IEC 61260): centres 10^(k/10) Hz, edges centre * 10^(+-1/20).
THIRD_OCTAVE_EDGE = 10 ** (1 / 20)
STYLES = {"rigid": dict(color="C0", ls="-"), "elastic": dict(color="C1", ls="--")}
MARKERS = ("o", "s", "^", "v", "D")


class MainJobFiles:
    """The files of one main-job run (a directory), read once each."""

    def __init__(self, directory):
        self.dir = directory
        self._csv, self._json = {}, {}

    def path(self, name):
        return os.path.join(self.dir, name)

    def has(self, *names):
        return all(os.path.isfile(self.path(n)) for n in names)

    def csv(self, name):
        """{column: numpy array (or list of text)}, and the comment lines, of out/<name>."""
        if name not in self._csv:
            self._csv[name] = read_csv(self.path(name))
        return self._csv[name]

    def json(self, name):
        if name not in self._json:
            with open(self.path(name)) as f:
                self._json[name] = json.load(f)
        return self._json[name]


def read_csv(path):
    with open(path) as f:
        lines = f.read().splitlines()
    comments = [line[1:].strip() for line in lines if line.startswith("#")]
    rows = [line for line in lines if line and not line.startswith("#")]
    header = rows[0].split(",")
    cells = np.array([r.split(",") for r in rows[1:]], dtype=object).reshape(len(rows) - 1, len(header))
    cols = {}
    for i, name in enumerate(header):
        try:
            cols[name] = cells[:, i].astype(float)
        except ValueError:
            cols[name] = list(cells[:, i])
    return cols, comments


# ---------------------------------------------------------------------------------------------
# helpers

def _data(ax, x, y, key, label=None, **style):
    """A curve of the files' data; its gid names it for the test."""
    line, = ax.plot(x, y, gid="data:" + key, label=label, **style)
    return line


def _thesis_at(ax, f, label, color="k", where="bottom"):
    """A thesis frequency: a triangle on the axis edge at f (x in data units), labelled thesis."""
    trans = mtransforms.blended_transform_factory(ax.transData, ax.transAxes)
    y, marker = (0.03, "^") if where == "bottom" else (0.97, "v")
    line, = ax.plot([f], [y], marker, transform=trans, color=color, ms=8, mec="k", mew=0.6, clip_on=False,
                    gid=f"thesis:{label}", label=label, zorder=5)
    return line


def _thesis_band(ax, lo, hi, label):
    return ax.axvspan(lo, hi, color="0.85", zorder=0, label=label, gid=f"thesis:{label}")


def _ours_at(ax, f, color, label=None):
    return ax.axvline(f, color=color, ls=":", lw=1.0, gid=f"ours:{label or f}", label=label)


def _pi_axis(ax, label="phase (rad)"):
    """Phase axis ticks on multiples of pi/4 .. 2 pi: 3 to 8 ticks over the axis' range."""
    lo, hi = ax.get_ylim()
    base = np.pi / 2
    while (hi - lo) / base > 8:
        base *= 2
    while (hi - lo) / base < 3 and base > np.pi / 8:
        base /= 2
    ax.yaxis.set_major_locator(mticker.MultipleLocator(base))

    def fmt(v, _):
        k = Fraction(v / np.pi).limit_denominator(8)
        if k == 0:
            return "0"
        num = {1: "", -1: "−"}.get(k.numerator, f"{k.numerator}".replace("-", "−"))
        return f"{num}π" + (f"/{k.denominator}" if k.denominator != 1 else "")

    ax.yaxis.set_major_formatter(mticker.FuncFormatter(fmt))
    ax.set_ylabel(label)


PHASE_START_TOL = 1e-6  # rad: a phase this close to +pi at the first frequency starts at -pi


def unwrap(phase):
    """The plotted phase: the CSV's wrapped phase unwrapped along frequency (numpy.unwrap), shifted
    by -2 pi when it starts at +pi (so that curves starting at the same physical phase, +-pi, start
    together at -pi)."""
    u = np.unwrap(np.asarray(phase, dtype=float))
    return u - 2 * np.pi if u.size and u[0] >= np.pi - PHASE_START_TOL else u


def positive(a):
    """Zero lines (no excitation) left out of a log plot."""
    a = np.asarray(a, dtype=float)
    return np.where(a > 0, a, np.nan)


def third_octave_psd(f, amplitude):
    """Band-averaged one-sided PSD per 1/3-octave band from line amplitudes a_n (a line carries
    a_n^2 / 2 of mean square): (band centre, sum a_n^2 / 2 / band width) for every band that holds
    at least one line. Units: amplitude unit squared per Hz."""
    f, a = np.asarray(f, dtype=float), np.asarray(amplitude, dtype=float)
    sel = f > 0
    f, a = f[sel], a[sel]
    k = np.arange(math.floor(10 * np.log10(f.min())), math.ceil(10 * np.log10(f.max())) + 1)
    centres, psd = [], []
    for kk in k:
        fc = 10 ** (kk / 10)
        lo, hi = fc / THIRD_OCTAVE_EDGE, fc * THIRD_OCTAVE_EDGE
        inside = (f >= lo) & (f < hi)
        if inside.any() and lo >= f.min() - 1e-12 and hi <= f.max() + 1e-12:
            centres.append(fc)
            psd.append(np.sum(a[inside] ** 2) / 2 / (hi - lo))
    return np.array(centres), np.array(psd)


def _wrap(text, fig, fontsize=10):
    """Text wrapped to the figure's width (about 1.9 characters per point of width at 10 pt)."""
    width = int(fig.get_figwidth() * 72 / (0.55 * fontsize))
    return "\n".join(textwrap.fill(part, width) for part in text.split("\n"))


def _finish(fig, title, subtitle, rect=None):
    fig.suptitle(_wrap(f"{title}\n{subtitle}", fig), fontsize=10)
    fig.tight_layout(rect=rect)
    return fig


def _grid(*axes):
    for ax in axes:
        ax.grid(True, which="major", lw=0.4)
        ax.grid(True, which="minor", axis="x", lw=0.2)


def _legend(ax, **kw):
    kw.setdefault("fontsize", 7)
    kw.setdefault("framealpha", 0.9)
    return ax.legend(**kw)


def _fit_log_y(ax, margin=2.0):
    """A log y axis fitted to the data curves (gid data:...), not to markers on the axis edge."""
    ys = [np.asarray(line.get_ydata(), dtype=float) for line in ax.get_lines()
          if (line.get_gid() or "").startswith("data:")]
    ys = np.concatenate([y[np.isfinite(y) & (y > 0)] for y in ys]) if ys else np.array([])
    if ys.size:
        ax.set_ylim(ys.min() / margin, ys.max() * margin)


def _log_indices(f, n=150):
    """Indices of about n points spread evenly in log frequency (markers of a dense line spectrum)."""
    f = np.asarray(f, dtype=float)
    pos = np.flatnonzero(f > 0)
    targets = np.geomspace(f[pos[0]], f[pos[-1]], n)
    return sorted(set(int(pos[0] + i) for i in np.searchsorted(f[pos], targets).clip(0, pos.size - 1)))


def _short_log_axis(ax):
    """A log y axis spanning less than a decade: its minor ticks labelled too."""
    lo, hi = ax.get_ylim()
    if lo > 0 and hi / lo < 10:
        ax.yaxis.set_minor_formatter(mticker.FuncFormatter(lambda v, _: f"{v:.2g}"))
        ax.yaxis.set_major_formatter(mticker.FuncFormatter(lambda v, _: f"{v:.2g}"))


def _dedup_legend(ax, **kw):
    """A legend with one entry per distinct label."""
    seen = {}
    for h, lab in zip(*ax.get_legend_handles_labels()):
        seen.setdefault(lab, h)
    return _legend(ax, handles=list(seen.values()), labels=list(seen), **kw)


def _legend_outside(ax, **kw):
    """A legend right of the axes (it never covers a curve)."""
    return _legend(ax, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0, **kw)


def _pct(ours, thesis):
    return 100.0 * (ours / thesis - 1.0)


def speed_text(v_m_s):
    return f"{v_m_s * 3.6:.2f} km/h ({v_m_s:.2f} m/s)"


def vertical_case_text(summary):
    x = summary["excitation"]
    roughness = x["roughness"].split(" from ")[0].replace("1/3-octave bands ", "")
    return (f"{speed_text(x['speed_m_s'])}, roughness {roughness.replace('_dB', '')} + ERRI B176 long waves, "
            f"{x['df_hz']:g} Hz lines, seed {x['seed']}, {'equal' if x['equal_phases'] else 'independent'} "
            f"rail phases, {summary['case']['track_damping']} track damping")


def drive_case_text(p):
    """The operating point of a forced-response preset: speed, mu_s, creepage, branch."""
    r = p["regime"]
    return (f"{p['case']['operating_point']}, {p['case']['rail_condition']} rail, μ_s = {p['static_friction']:.4f}, "
            f"{speed_text(p['speed_m_s'])}, creepage {100 * r['creepage']:.3f} % [{r['branch']}]")


# ---------------------------------------------------------------------------------------------
# figures

def fig_receptance(d):
    """receptance_torsion.csv, receptance_bending.csv (modal, as main.sh asks), modes.json."""
    modes = d.json("modes.json")
    fig, ax = plt.subplots(2, 2, figsize=(13, 7.5), sharex="col")
    specs = (("torsion", "receptance_torsion.csv", "rad/(N·m)", "rad_per_Nm",
              (("wheel1", "wheel 1"), ("wheel2", "wheel 2"), ("crown", "crown"))),
             ("bending", "receptance_bending.csv", "m/N", "m_per_N",
              (("sym_wheel1", "symmetric, wheel 1"), ("sym_wheel2", "symmetric, wheel 2"),
               ("anti_wheel1", "antisymmetric, wheel 1"), ("anti_wheel2", "antisymmetric, wheel 2"))))
    text = []
    for col, (model, name, u, suffix, probes) in enumerate(specs):
        t, comments = d.csv(name)
        f = t["frequency_hz"]
        for i, (probe, label) in enumerate(probes):
            style = dict(color=f"C{i}", ls=("-", "--", "-.", ":")[i], marker=MARKERS[i], markevery=(0.015 * i, 0.07),
                         ms=4, lw=1.0)
            _data(ax[0, col], f, t[f"{probe}_amplitude_{suffix}"], f"{model}/{probe}/amplitude", label, **style)
            _data(ax[1, col], f, unwrap(t[f"{probe}_phase_rad"]), f"{model}/{probe}/phase", label, **style)
        ax[0, col].set_xscale("log")
        ax[0, col].set_yscale("log")
        ax[1, col].set_xscale("log")
        ax[0, col].set_ylabel(f"receptance amplitude ({u})")
        ax[1, col].set_xlabel("frequency (Hz)")
        _pi_axis(ax[1, col], "phase, unwrapped (rad)")
        elastic = [m for m in modes[model]["modes"] if m["kind"] == "elastic"]
        for k, (m, pub) in enumerate(zip(elastic, THESIS[f"{model}_hz"])):
            for a in ax[:, col]:
                _ours_at(a, m["frequency_hz"], "0.4", "natural frequency (ours, exact)" if k == 0 and a is ax[0, col]
                         else None)
            _thesis_at(ax[0, col], pub, "thesis natural frequency" if k == 0 else f"thesis {pub:g} Hz",
                       color="r")
            text.append(f"{model} {m['frequency_hz']:.1f} Hz vs thesis {pub:g} Hz ({_pct(m['frequency_hz'], pub):+.1f} %)")
        handles, labels = ax[0, col].get_legend_handles_labels()
        keep = [(h, lab) for h, lab in zip(handles, labels) if not lab.startswith("thesis ") or lab == "thesis natural frequency"]
        _legend(ax[0, col], handles=[h for h, _ in keep], labels=[lab for _, lab in keep], loc="lower left")
        title = ("torsion: rotation per unit torque at the crown" if model == "torsion" else
                 "bending: displacement per unit wheel force (sym Q1 = Q2, anti Q1 = −Q2)")
        ax[0, col].set_title(title, fontsize=9)
        ax[1, col].set_title((comments[0].split(";")[0] if comments else "").replace("zeta", "ζ"), fontsize=8)
        _grid(*ax[:, col])
    w = modes["wheelset"]
    return _finish(fig, f"Free wheelset receptances, modal superposition ({w['wear']} wheels, R = {w['wheel_radius_m']:g} m, "
                        f"crown at b = {w['crown_position_m']:g} m of {w['axle_length_m']:g} m)",
                   "; ".join(text) + f" (README: {README_SECTIONS['modes']})")


def fig_track_receptance(d):
    """rail_receptance_{rigid,elastic}.csv, track.json."""
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(10, 7), sharex=True)
    track = d.json("track.json")["presets"]
    notes = []
    for i, pads in enumerate(PADS):
        t, _ = d.csv(f"rail_receptance_{pads}.csv")
        p = track[pads]
        style = dict(STYLES[pads], marker=MARKERS[i], markevery=(0.02 * i, 0.06), ms=4, lw=1.0)
        _data(a1, t["frequency_hz"], t["amplitude_m_per_N"], f"{pads}/amplitude", f"{pads} pads", **style)
        _data(a2, t["frequency_hz"], unwrap(t["phase_rad"]), f"{pads}/phase", f"{pads} pads", **style)
        _ours_at(a1, p["sleeper_antiresonance_hz"], STYLES[pads]["color"], f"sleeper anti-resonance, {pads} (ours)")
        thesis = THESIS["rail_antiresonance_hz"][pads]
        _thesis_at(a1, thesis, f"thesis rail anti-resonance ≈{thesis:g} Hz ({pads})", STYLES[pads]["color"])
        notes.append(f"{pads}: anti-resonance {p['sleeper_antiresonance_hz']:.1f} Hz vs thesis ≈{thesis:g} Hz "
                     f"({_pct(p['sleeper_antiresonance_hz'], thesis):+.1f} %)")
    a1.set_xscale("log")
    a1.set_yscale("log")
    a1.set_ylabel("rail point receptance (m/N)")
    _short_log_axis(a1)
    a2.set_xlabel("frequency (Hz)")
    _pi_axis(a2, "phase, unwrapped (rad)")
    _legend_outside(a1)
    _legend_outside(a2)
    _grid(a1, a2)
    p = track["rigid"]
    return _finish(fig, f"Rail point receptance, each rail an infinite beam on pad - sleeper - ballast "
                        f"({p['damping']} damping)",
                   "; ".join(notes) + f" (README: {README_SECTIONS['track']})")


def fig_frf(d):
    """vertical_frf_{rigid,elastic}.csv, frf.json: contact force at wheel 1 per unit roughness."""
    frf = d.json("frf.json")["presets"]
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(11, 7.5), sharex=True, height_ratios=(3, 2))
    notes = []
    _thesis_band(a1, *THESIS["suspended_mass_hz"], "thesis: suspended mass 4-5 Hz")
    for i, pads in enumerate(PADS):
        t, _ = d.csv(f"vertical_frf_{pads}.csv")
        f = t["frequency_hz"]
        for j, ex in enumerate(("equal", "opposite")):
            stem = f"contact_force_{ex}_wheel1"
            style = dict(color=f"C{2 * i + j}", ls=("-", "--")[j], marker=MARKERS[2 * i + j],
                         markevery=(0.012 * (2 * i + j), 0.06), ms=4, lw=1.0)
            label = f"{pads} pads, {ex} roughness on both rails"
            _data(a1, f, t[stem + "_amplitude_N_per_m"], f"{pads}/{ex}/amplitude", label, **style)
            _data(a2, f, unwrap(t[stem + "_phase_rad"]), f"{pads}/{ex}/phase", label, **style)
        p = frf[pads]
        color = f"C{2 * i}"
        _ours_at(a1, p["wheelset_on_track_hz"], color, f"wheelset on track, {pads} (ours)")
        th = THESIS["wheelset_on_track_hz"][pads]
        _thesis_at(a1, th, f"thesis: wheelset on track ≈{th:g} Hz ({pads})", color, where="top")
        ar = THESIS["rail_antiresonance_hz"][pads]
        _thesis_at(a1, ar, f"thesis: rail anti-resonance ≈{ar:g} Hz ({pads})", color)
        notes.append(f"{pads}: wheelset on track {p['wheelset_on_track_hz']:.1f} Hz vs ≈{th:g} "
                     f"({_pct(p['wheelset_on_track_hz'], th):+.0f} %), anti-resonance {p['rail_antiresonance_hz']:.0f} "
                     f"vs ≈{ar:g} Hz ({_pct(p['rail_antiresonance_hz'], ar):+.0f} %)")
    a1.set_xscale("log")
    a1.set_yscale("log")
    a1.set_ylabel("contact force at wheel 1\nper unit roughness (N/m)")
    a2.set_xlabel("frequency (Hz)")
    _pi_axis(a2, "phase, unwrapped (rad)")
    _legend_outside(a1)
    _grid(a1, a2)
    p = frf["rigid"]
    return _finish(fig, f"Vertical FRF, wheelset - bogie - track (moving irregularity), at "
                        f"{speed_text(p['case']['speed_m_s'])}; bogie bounce {p['bogie_bounce_hz']:.2f} Hz, "
                        f"roll {p['bogie_roll_hz']:.2f} Hz",
                   "; ".join(notes) + f" (README: {README_SECTIONS['vertical']})")


def fig_spectra(d):
    """vertical_spectra_{rigid,elastic}.csv, spectra.json: roughness and contact-force line
    amplitudes, and their 1/3-octave band PSD."""
    spectra = d.json("spectra.json")["presets"]
    fig, ax = plt.subplots(2, 2, figsize=(14, 9.5), height_ratios=(2, 3))
    (r_amp, r_psd), (q_amp, q_psd) = ax
    t, _ = d.csv("vertical_spectra_rigid.csv")
    _data(r_amp, t["frequency_hz"], positive(t["roughness_amplitude_m"]), "roughness/amplitude", "roughness lines",
          color="k", lw=0.6)
    fc, psd = third_octave_psd(t["frequency_hz"], t["roughness_amplitude_m"])
    _data(r_psd, fc, psd, "roughness/psd", "roughness, 1/3-octave band PSD", color="k", marker="o", ms=4, lw=1.0)
    rms = []
    for i, pads in enumerate(PADS):
        t, _ = d.csv(f"vertical_spectra_{pads}.csv")
        f = t["frequency_hz"]
        s = spectra[pads]["rms"]["contact_force_N"]
        rms.append(f"{pads} {s[0] / 1e3:.2f} / {s[1] / 1e3:.2f} kN")
        # The line amplitudes of the two pads agree below ~30 Hz: elastic drawn over rigid, thinner.
        _data(q_amp, f, positive(t["contact_force_wheel1_amplitude_N"]), f"{pads}/wheel1/amplitude",
              f"{pads} pads, wheel 1 (RMS {s[0] / 1e3:.2f} kN)", color=STYLES[pads]["color"], lw=(0.9, 0.5)[i],
              alpha=(1.0, 0.8)[i])
        for j, wheel in enumerate(("wheel1", "wheel2")):
            fc, psd = third_octave_psd(f, t[f"contact_force_{wheel}_amplitude_N"])
            _data(q_psd, fc, psd, f"{pads}/{wheel}/psd", f"{pads} pads, wheel {j + 1} (RMS {s[j] / 1e3:.2f} kN)",
                  color=f"C{2 * i + j}", ls=("-", "--")[j], marker=MARKERS[2 * i + j], ms=4, lw=1.0)
        for a in (q_amp, q_psd):
            th = THESIS["wheelset_on_track_hz"][pads]
            ar = THESIS["rail_antiresonance_hz"][pads]
            _thesis_at(a, th, f"thesis peaks ≈{th:g}, ≈{ar:g} Hz ({pads} pads)", STYLES[pads]["color"])
            _thesis_at(a, ar, f"thesis peaks ≈{th:g}, ≈{ar:g} Hz ({pads} pads)", STYLES[pads]["color"])
    for a in (q_amp, q_psd):
        _thesis_band(a, *THESIS["suspended_mass_hz"], "thesis peak 4-5 Hz")
    for a in ax.flat:
        a.set_xscale("log")
        a.set_yscale("log")
        _fit_log_y(a)
        a.set_xlabel("frequency (Hz)")
    r_amp.set_ylabel("roughness line amplitude (m)")
    r_psd.set_ylabel("roughness PSD (m²/Hz)")
    q_amp.set_ylabel("contact-force line amplitude, wheel 1 (N)")
    q_amp.set_title("wheel 1, both pads (elastic drawn over rigid, translucent: grey where they coincide)", fontsize=9)
    q_psd.set_ylabel("contact-force PSD (N²/Hz)")
    r_amp.set_title(f"line amplitudes, {spectra['rigid']['excitation']['df_hz']:g} Hz apart", fontsize=9)
    r_psd.set_title("1/3-octave band PSD (band mean square / band width)", fontsize=9)
    _legend(r_amp, loc="lower left")
    _legend(r_psd, loc="lower left")
    for a in (q_amp, q_psd):
        _dedup_legend(a, loc="upper left", bbox_to_anchor=(0.0, -0.14), ncol=2)
    _grid(*ax.flat)
    x = spectra["rigid"]["excitation"]
    return _finish(fig, f"Vertical response to rail roughness (roughness RMS {x['roughness_rms_m'] * 1e3:.2f} mm); "
                        f"contact-force RMS wheel 1 / 2: {', '.join(rms)}",
                   vertical_case_text(spectra["rigid"]) + f" (README: {README_SECTIONS['vertical']})")


def fig_contact_forces(d, zoom_s=0.25):
    """contact_forces_{rigid,elastic}.csv, forces.json: Q1(t), Q2(t) over the record and zoomed."""
    forces = d.json("forces.json")["presets"]
    fig, ax = plt.subplots(3, 2, figsize=(14, 9), sharey="row")
    for c, pads in enumerate(PADS):
        t, _ = d.csv(f"contact_forces_{pads}.csv")
        w = forces[pads]["wheels"]
        for r, (col, wheel) in enumerate((("q1_n", 0), ("q2_n", 1))):
            a = ax[r, c]
            _data(a, t["time_s"], t[col] / 1e3, f"{pads}/{col}/record", f"Q{wheel + 1}, wheel {wheel + 1}",
                  color=f"C{wheel}", lw=0.3)
            mean, rms = w[wheel]["mean_n"] / 1e3, w[wheel]["rms_variation_n"] / 1e3
            a.axhline(mean, color="k", lw=0.8, gid="ours:mean", label="mean (ours)")
            for sgn in (1, -1):
                a.axhline(mean + sgn * rms, color="k", ls="--", lw=0.8, gid="ours:rms",
                          label="mean ± RMS variation (ours)" if sgn > 0 else None)
            a.axhline(THESIS["static_wheel_load_n"] / 1e3, color="r", ls="-.", lw=0.8, gid="thesis:static_load",
                      label="thesis: static wheel load 100 kN")
            a.set_title(f"{pads} pads, Q{wheel + 1} (wheel {wheel + 1}): mean {mean:.1f} kN, RMS variation {rms:.2f} kN, "
                        f"{w[wheel]['min_n'] / 1e3:.1f} .. {w[wheel]['max_n'] / 1e3:.1f} kN", fontsize=9)
            a.set_xlabel("time (s)")
            a.set_ylabel(f"contact force Q{wheel + 1} (kN)")
        a = ax[2, c]
        first = t["time_s"] <= zoom_s
        for wheel, col in enumerate(("q1_n", "q2_n")):
            _data(a, t["time_s"][first], t[col][first] / 1e3, f"{pads}/{col}/zoom", f"Q{wheel + 1}, wheel {wheel + 1}",
                  color=f"C{wheel}", ls=("-", "--")[wheel], lw=1.0)
        a.set_title(f"{pads} pads, the first {zoom_s:g} s (Q1 solid, Q2 dashed)", fontsize=9)
        a.set_xlabel("time (s)")
        a.set_ylabel("contact force (kN)")
    _grid(*ax.flat)
    handles = {}
    for a in (ax[0, 0], ax[1, 0]):
        for h, lab in zip(*a.get_legend_handles_labels()):
            if lab.startswith("Q"):  # the record's lines are too thin for a legend: a proxy
                h = matplotlib.lines.Line2D([], [], color=h.get_color(), lw=1.5)
            handles.setdefault(lab, h)
    fig.legend(list(handles.values()), list(handles), loc="lower center", ncol=6, fontsize=8)
    p = forces["rigid"]
    return _finish(fig, f"Contact forces Q1(t), Q2(t) synthesised from the line spectra: {p['duration_s']:g} s at "
                        f"{p['sample_rate_hz'] / 1e3:g} kHz",
                   vertical_case_text(p), rect=(0, 0.04, 1, 1))


def fig_nominal_torque_speed(d):
    """nominal_torque_speed.csv: the speed at which the motor develops its nominal torque, against mu_s."""
    t, _ = d.csv("nominal_torque_speed.csv")
    cond = np.array(t["condition"])
    fig, (a1, a2, a3) = plt.subplots(1, 3, figsize=(15, 4.8))
    for i, c in enumerate(("dry", "wet")):
        sel = cond == c
        ok = np.asarray(t["achievable"])[sel] > 0
        mu = t["mu_s"][sel]
        style = dict(color=f"C{i}", ls=("-", "--")[i], marker=MARKERS[i], ms=4)
        _data(a1, mu, np.where(ok, t["speed_kmh"][sel], np.nan), f"{c}/speed_kmh", f"{c} rail", **style)
        _data(a2, mu, t["adhesion_torque_nm"][sel] / 1e3, f"{c}/adhesion_torque", f"{c} rail", **style)
        _data(a3, mu, np.where(ok, 100 * t["creepage"][sel], np.nan), f"{c}/creepage", f"{c} rail", **style)
    a1.axhline(THESIS["nominal_speed_kmh"], color="r", ls="-.", lw=0.9, gid="thesis:nominal_speed",
               label="thesis: 71.4 km/h")
    a2.axhline(THESIS["nominal_wheelset_torque_nm"] / 1e3, color="r", ls="-.", lw=0.9, gid="thesis:nominal_torque",
               label="thesis nominal wheelset torque 29.443 kN·m")
    a1.set_ylabel("nominal-torque speed (km/h)")
    a2.set_ylabel("adhesion-limit torque at the wheelset (kN·m)")
    a3.set_ylabel("creepage at the nominal torque (%)")
    a1.set_title("speed where the motor develops its nominal torque\n(missing: the adhesion limit carries less)",
                 fontsize=9)
    a2.set_title("torque the adhesion limit carries", fontsize=9)
    a3.set_title("creepage of that regime (efficiency = 1 − creepage)", fontsize=9)
    for a, where in ((a1, "lower right"), (a2, "lower right"), (a3, "upper right")):
        a.set_xlabel("static friction coefficient μ_s (-)")
        _legend(a, loc=where)
    _grid(a1, a2, a3)
    return _finish(fig, "Stationary regimes of the drive at the nominal torque (constant supply, Kloss motor)",
                   f"speed, adhesion torque and creepage against μ_s, dry and wet Polach parameters "
                   f"(README: {README_SECTIONS['drive']})")


DRIVE_OUTPUTS = (("traction_force", "traction force (guidance)", "N"), ("motor_torque", "motor torque iC_m", "N*m"),
                 ("coupling_torque", "coupling torque iT_a", "N*m"), ("friction_wheel1", "friction force, wheel 1", "N"),
                 ("friction_wheel2", "friction force, wheel 2", "N"))


def _rms_note(p, name):
    """'RMS 924 N (time) vs thesis 1445 N (−36 %)' for an output of a forced preset."""
    ours = p["time"]["rms"][name] if "time" in p else p["linear"]["rms"][name]
    pub_name = "motor_torque" if name == "coupling_torque" else name
    pub = THESIS["forced_rms"][p["case"]["pads"]].get(pub_name)
    u = "N·m" if "torque" in name else "N"
    text = f"RMS {ours:.0f} {u}"
    if pub:
        text += f", thesis{' (motor torque)' if name == 'coupling_torque' else ''} {pub:.0f} {u} ({_pct(ours, pub):+.0f} %)"
    return text


def fig_drive_history(d):
    """drive_history_{rigid,elastic}.csv, forced.json: the time-domain forced response over the
    first seconds of its record (after the transient), with the mean +- RMS of the whole record
    (ours) and the mean +- the thesis's RMS."""
    forced = d.json("forced.json")["presets"]
    rows = (("traction_force_N", "traction_force", "traction force (kN)"),
            ("friction_wheel1_N", "friction_wheel1", "friction force,\nwheel 1 (kN)"),
            ("friction_wheel2_N", "friction_wheel2", "friction force,\nwheel 2 (kN)"),
            (("motor_torque_N*m", "coupling_torque_N*m"), ("motor_torque", "coupling_torque"),
             "torque at the\nwheelset (kN·m)"))
    names = {n: lab for n, lab, _ in DRIVE_OUTPUTS}
    fig, ax = plt.subplots(4, 2, figsize=(15, 12), sharex=True, sharey="row")
    for c, pads in enumerate(PADS):
        t, _ = d.csv(f"drive_history_{pads}.csv")
        p = forced[pads]
        for r, (cols, outs, ylabel) in enumerate(rows):
            a = ax[r, c]
            cols, outs = (cols, outs) if isinstance(cols, tuple) else ((cols,), (outs,))
            for k, (col, name) in enumerate(zip(cols, outs)):
                _data(a, t["time_s"], t[col] / 1e3, f"{pads}/{col}", names[name], color=f"C{k}",
                      ls=("-", "--")[k], lw=(0.7, 0.9)[k])
            name = outs[-1] if len(outs) > 1 else outs[0]  # the torque band: the coupling torque's
            mean = p["time"]["mean"][name] / 1e3 if "mean" in p["time"] else float(np.mean(t[cols[-1]])) / 1e3
            ours = p["time"]["rms"][name] / 1e3
            pub = THESIS["forced_rms"][pads].get("motor_torque" if name == "coupling_torque" else name)
            for sgn in (1, -1):
                a.axhline(mean + sgn * ours, color="k", ls=":", lw=0.9, gid="ours:rms",
                          label="mean ± RMS of the record (ours)" if sgn > 0 else None)
                if pub:
                    a.axhline(mean + sgn * pub / 1e3, color="r", ls="-.", lw=0.9, gid=f"thesis:{name}_rms",
                              label="mean ± thesis RMS" if sgn > 0 else None)
            a.set_ylabel(ylabel)
            a.set_title(f"{pads} pads: " + "\n".join(f"{names[n]} {_rms_note(p, n)}" for n in outs)
                        + (" (bands: coupling torque)" if len(outs) > 1 else ""), fontsize=8)
        ax[3, c].set_xlabel("time after the transient (s)")
    _grid(*ax.flat)
    handles = {}
    for a in ax[:, 0]:
        for h, lab in zip(*a.get_legend_handles_labels()):
            if lab not in handles and not (lab.startswith("friction") or lab.startswith("traction")):
                handles[lab] = h
    fig.legend(list(handles.values()), list(handles), loc="lower center", ncol=4, fontsize=8)
    p = forced["rigid"]
    method = p["time"]["method"].split(": ", 1)[-1].split(",")[0]
    return _finish(fig, f"Forced response to the rough-track contact forces in the time domain ({method}, "
                        f"{p['case']['transient_s']:g} s transient discarded, "
                        f"{p['case']['duration_s']:g} s case): the first seconds of the record",
                   drive_case_text(p) + f"; RMS over the whole record (time domain); thesis deviations: README "
                                        f"'{README_SECTIONS['drive']}', '{README_SECTIONS['calibrated']}'",
                   rect=(0, 0.03, 1, 1))


def _at_lines(f_time, df):
    """The time record's FFT bins that sit on the load lines n*df (the record is whole periods)."""
    n = f_time / df
    return np.abs(n - np.round(n)) < 1e-6


def fig_drive_spectra(d):
    """drive_spectra_{linear,time}_{rigid,elastic}.csv, forced.json: traction force and torques at
    the load lines, linearised against time domain; 1/3-octave PSD; their ratio (masked where the
    linearised line is tiny)."""
    forced = d.json("forced.json")["presets"]
    fig, ax = plt.subplots(4, 2, figsize=(15, 13), sharex=True, height_ratios=(3, 3, 3, 2))
    for c, pads in enumerate(PADS):
        lin, _ = d.csv(f"drive_spectra_linear_{pads}.csv")
        tim, _ = d.csv(f"drive_spectra_time_{pads}.csv")
        p = forced[pads]
        f = lin["frequency_hz"]
        df = f[1] - f[0]
        on = _at_lines(tim["frequency_hz"], df)
        a = ax[0, c]
        col = "traction_force_amplitude_N"
        _data(a, f, positive(lin[col]), f"{pads}/linear/traction_force", "linearised", color="C0", lw=0.8)
        _data(a, tim["frequency_hz"][on], positive(tim[col][on]), f"{pads}/time/traction_force",
              "time domain at the load lines (markers thinned)", color="C3", ls="none", marker="o", mfc="none",
              ms=3, mew=0.6, markevery=_log_indices(tim["frequency_hz"][on]))
        a.set_ylabel("traction force line amplitude (N)")
        a.set_title(f"{pads} pads — traction force: " + _rms_note(p, "traction_force")
                    + f" (linearised {p['linear']['rms']['traction_force']:.0f} N)", fontsize=9)
        a = ax[1, c]
        for k, (name, label, _) in enumerate(DRIVE_OUTPUTS[1:3]):
            _data(a, f, positive(lin[f"{name}_amplitude_N*m"]), f"{pads}/linear/{name}", f"{label}, linearised: "
                  + _rms_note(p, name), color=f"C{k + 1}", ls=("-", "--")[k], lw=0.8)
        a.set_ylabel("torque line amplitude (N·m)")
        a.set_title("torques at the wheelset, linearised (thesis 'motor torque' vs both readings)", fontsize=9)
        a = ax[2, c]
        for k, (name, label, _) in enumerate((DRIVE_OUTPUTS[0], DRIVE_OUTPUTS[3], DRIVE_OUTPUTS[4])):
            fc, psd = third_octave_psd(f, lin[f"{name}_amplitude_N"])
            _data(a, fc, psd, f"{pads}/linear/{name}/psd", f"{label}, linearised", color=f"C{(0, 3, 4)[k]}",
                  ls=("-", "--", "-.")[k], marker=MARKERS[k], ms=4, lw=1.0)
        # Bands holding no load line (below the first, and 0.56-0.71 Hz between 0.5 and 0.75) hold round-off only.
        above = tim["frequency_hz"] >= f[0] - 1e-9
        fc, psd = third_octave_psd(tim["frequency_hz"][above], tim["traction_force_amplitude_N"][above])
        with_lines = np.isin(np.round(fc, 9), np.round(third_octave_psd(f, np.ones_like(f))[0], 9))
        fc, psd = fc[with_lines], psd[with_lines]
        _data(a, fc, psd, f"{pads}/time/traction_force/psd", "traction force, time domain (every bin, bands with a load line)",
              color="k", ls="none", marker="x", ms=5)
        a.set_ylabel("1/3-octave band PSD (N²/Hz)")
        a.set_title("forces as 1/3-octave band PSD (band mean square / band width)", fontsize=9)
        a = ax[3, c]
        _, i_lin, i_tim = np.intersect1d(np.round(f / df), np.round(tim["frequency_hz"][on] / df), return_indices=True)
        ratio = ratio_of_lines(tim[col][on][i_tim], lin[col][i_lin])
        _data(a, f[i_lin], ratio, f"{pads}/ratio/traction_force", "time domain / linearised", color="k", lw=0.7)
        a.axhline(1.0, color="0.5", lw=0.6, gid="ours:one")
        a.set_ylabel("traction force,\ntime / linearised (-)")
        a.set_title(f"ratio drawn where the linearised line ≥ {RATIO_FLOOR_REL:g} × its largest line "
                    "(RATIO_FLOOR_REL); below, round-off", fontsize=9)
        a.set_xlabel("frequency (Hz)")
        for a in ax[:3, c]:
            _thesis_band(a, *THESIS["suspended_mass_hz"], "thesis peak 4-5 Hz")
            for fp in THESIS["drive_spectrum_peaks_hz"][pads]:
                _thesis_at(a, fp, f"thesis peak ≈{fp:g} Hz", "r")
            a.set_yscale("log")
            _fit_log_y(a)
        for a in ax[:, c]:
            a.set_xscale("log")
    for a in ax.flat:
        handles, labels = a.get_legend_handles_labels()
        seen = {}
        for h, lab in zip(handles, labels):
            key = "thesis peaks (MODEL.md §6)" if lab.startswith("thesis peak ≈") else lab
            seen.setdefault(key, h)
        _legend(a, handles=list(seen.values()), labels=list(seen), loc="lower left" if a in ax[:3] else "upper right")
    _grid(*ax.flat)
    p = forced["rigid"]
    return _finish(fig, "Forced response at the adhesion limit: spectra at the load lines, linearised and time domain",
                   drive_case_text(p) + f"; thesis deviations: README '{README_SECTIONS['drive']}', "
                                        f"'{README_SECTIONS['calibrated']}'")


def ratio_of_lines(numerator, denominator, floor_rel=RATIO_FLOOR_REL):
    """numerator / denominator where the denominator is at least floor_rel of its largest value, NaN elsewhere."""
    num, den = np.asarray(numerator, dtype=float), np.asarray(denominator, dtype=float)
    ok = den >= floor_rel * np.max(den)
    return np.where(ok, num / np.where(ok, den, 1.0), np.nan)


def _variable_text(key, value, name=True):
    """'guidance stiffness 5.00 MN/m' from a case field or parameter key with its unit suffix."""
    for suffix, scale, u in (("_n_m", 1e-6, "MN/m"), ("_m", 1.0, "m"), ("_degree", 1.0, "")):
        if key.endswith(suffix):
            words = key[: -len(suffix)].replace("_", " ") + (" degree" if suffix == "_degree" else "")
            text = f"{value * scale:.4g}" + (f" {u}" if u else "")
            return f"{words} {text}" if name else text
    return f"{key} {value:.4g}" if name else f"{value:.4g}"


def _linear(value):
    """An objective as optimise.json gives it: {"linear": x, "time": y} or a number."""
    return value.get("linear") if isinstance(value, dict) else value


def fig_optimisation(d):
    """optimise.json: the objective at each Ipopt iterate against the reference design."""
    o = d.json("optimise.json")
    hist = [h for h in o.get("history") or [] if h.get("objective") is not None]
    fig, (a, b) = plt.subplots(2, 1, figsize=(10, 6.5), sharex=True, gridspec_kw={"height_ratios": [2.2, 1]})
    its = [h["iteration"] for h in hist]
    _data(a, its, [h["objective"] for h in hist], "history/objective",
          "objective at the iterate (linearised)", color="C0", marker="o", ms=4)
    # The constraints' violation at each iterate, relative to each bound (the NLP sees them so):
    # an iterate below the optimum is an infeasible one on its way.
    viol = np.array([h.get("infeasibility") or 0.0 for h in hist], dtype=float)
    bad = viol > NLP_CONSTRAINT_TOL
    if bad.any():
        a.plot(np.array(its)[bad], np.array([h["objective"] for h in hist])[bad], "o", mfc="none", mec="C3", ms=9,
               gid="ours:infeasible", label="iterate violates a constraint")
    _data(b, its, np.where(viol > 0, viol, np.nan), "history/infeasibility", "largest constraint violation (a gap: none)",
          color="C3", marker="s", ms=3)
    b.axhline(NLP_CONSTRAINT_TOL, color="0.4", ls="--", lw=0.9, gid="ours:tolerance",
              label=f"feasible below {NLP_CONSTRAINT_TOL:g} (Ipopt's tolerance)")
    b.set_yscale("log")
    b.set_ylabel("constraint violation\n(relative to its bound)")
    b.set_xlabel("Ipopt iteration")
    _legend_outside(b)
    _grid(b)
    ref = _linear(o.get("reference", {}).get("objective"))
    if ref is not None:
        a.axhline(ref, color="0.4", ls="--", lw=0.9, gid="ours:reference", label=f"reference design {ref:.1f}")
    objective = o.get("objective")
    time = objective.get("time") if isinstance(objective, dict) else None
    if time is not None:
        a.axhline(time, color="C3", ls=":", lw=0.9, gid="ours:time", label=f"optimum, time-domain re-check {time:.1f}")
    name = o.get("objective_output", "objective")
    a.set_ylabel(name.replace("_rms_n", " RMS (N)").replace("_", " "))
    _legend_outside(a)
    _grid(a)
    a.xaxis.set_major_locator(mticker.MaxNLocator(integer=True))
    rv = o.get("reference", {}).get("variables", {})
    opt = "; ".join(f"{_variable_text(k, v)} (reference {_variable_text(k, rv[k], name=False) if k in rv else '?'})"
                    for k, v in sorted(o.get("variables", {}).items()))
    best = _linear(objective)
    result = f"objective {best:.1f}" if best is not None else "no objective"
    if best is not None and ref:
        result += f" vs reference {ref:.1f} ({_pct(best, ref):+.1f} %)"
    return _finish(fig, f"Design optimisation: {o.get('status', '?')} after {o.get('iterations', '?')} iterations, "
                        f"{o.get('evaluations', '?')} evaluations; {result}", "optimum: " + opt)


# Words and plotted units of the outputs and design variables a Pareto front names (a name not
# listed: its words from the name, its unit from the CSV header).
PARETO_OUTPUTS = {  # name -> (short words, axis label without the unit)
    "traction_force_rms_n": ("traction-force RMS", "linearised traction-force RMS"),
    "stability_margin_per_s": ("stability margin", "stability margin (largest real part of the eigenvalues)"),
}
PARETO_VARIABLES = {  # name -> (words, scale to the plotted unit, plotted unit)
    "guidance_stiffness_n_m": ("guidance stiffness k_y\nper axle box", 1e-6, "MN/m"),
    "coupling_damping_degree": ("coupling damping\ndegree ζ_a", 1.0, "-"),
    "crown_position_m": ("crown position b", 1.0, "m"),
}
README_PARETO = "Optimise and study > Trade-offs: wheelset pareto"
# The design problem's constraint tolerance (nlp.hpp constraint_tolerance, relative to each bound).
NLP_CONSTRAINT_TOL = 1e-6


def _column(t, name):
    """The CSV column of an output: 'name' or 'name [unit]'; (key, unit or '')."""
    for key in t:
        if key == name:
            return key, ""
        if key.startswith(name + " ["):
            return key, key[len(name) + 2:-1].replace("*", "·")
    raise KeyError(f"no column {name!r} in pareto.csv")


def _output_words(name, unit=None, where=""):
    """The short words of an output (unit None), or its axis label with where it is read and the unit."""
    if name in PARETO_OUTPUTS:
        short, words = PARETO_OUTPUTS[name]
    else:
        short = name
        for suffix in ("_per_s", "_m_s2", "_nm", "_hz", "_n", "_m"):
            if short.endswith(suffix):
                short = short[: -len(suffix)]
                break
        short = words = short.replace("_", " ")
    return short if unit is None else f"{words}{' at ' + where if where else ''} ({unit or '-'})"


def _num(v, fmt=".2f"):
    """A number as text with a true minus sign (as the axes' tick labels)."""
    return format(v, fmt).replace("-", "−")


def _variable_words(name):
    if name in PARETO_VARIABLES:
        return PARETO_VARIABLES[name]
    for suffix, scale, u in (("_n_m", 1e-6, "MN/m"), ("_degree", 1.0, "-"), ("_m", 1.0, "m"), ("_s", 1.0, "s"),
                             ("_hz", 1.0, "Hz")):
        if name.endswith(suffix):
            words = name[: -len(suffix)].replace("_", " ").replace(".", " ")
            return words + (" degree" if suffix == "_degree" else ""), scale, u
    return name.replace("_", " ").replace(".", " "), 1.0, "SI"


def _scenario_text(s):
    """'descending-branch (creepage ratio 2, μ_s = 0.2958, dry rail, rigid pads)' from a pareto.json scenario."""
    c = s["case"]
    op = {"creepage-ratio": f"creepage ratio {c.get('creepage_ratio'):g}" if c.get("creepage_ratio") else None,
          "speed": f"{speed_text(c['speed_m_s'])}" if c.get("speed_m_s") else None}.get(c["operating_point"])
    words = [op or c["operating_point"].replace("-", " ")]
    if c.get("static_friction"):
        words.append(f"μ_s = {c['static_friction']:.4f}")
    words.append(f"{c['rail_condition']} rail, {c['pads']} pads")
    return f"{s['name']} ({', '.join(words)})"


def _same_problem(pareto, optimise):
    """Whether optimise.json solved the problem the front was computed on: the same objective, the
    same scenarios (names and cases) and the same variables."""
    names = sorted(v["name"] for v in pareto.get("variables", []))
    return (optimise.get("objective_output") == pareto.get("objective")
            and [(s["name"], s["case"]) for s in optimise.get("scenarios", [])]
            == [(s["name"], s["case"]) for s in pareto.get("scenarios", [])]
            and sorted(optimise.get("variables", {})) == names)


def _design_points(pareto, optimise):
    """The reference design and the optimum of optimise.json as front points:
    [(what, label, versus, objective, variables)], and the problem's upper bound on the versus
    output at its scenario (None: no such constraint)."""
    versus, where = pareto["versus"], pareto["versus_scenario"]
    at = next((o for o in optimise.get("outputs", []) if o.get("scenario") == where), {})
    limit = next((c.get("upper") for c in optimise.get("constraints", [])
                  if c.get("output") == versus and c.get("scenario") == where), None)
    points = []
    ref = optimise.get("reference", {})
    if versus in at.get("reference", {}) and _linear(ref.get("objective")) is not None:
        points.append(("reference", "reference design", at["reference"][versus], _linear(ref["objective"]),
                       ref.get("variables", {})))
    if versus in at.get("optimum", {}) and _linear(optimise.get("objective")) is not None:
        status = optimise.get("status", "?")
        label = ("optimum of wheelset optimise" if status == "solved" else
                 f"last iterate of wheelset optimise ({status.replace('_', ' ')}: not an optimum)")
        points.append(("optimum", label, at["optimum"][versus], _linear(optimise["objective"]),
                       optimise.get("variables", {})))
    return points, limit


VARIABLE_COLOURS = ("C1", "C2", "C4", "C5", "C6")  # not C0 (the front) nor C3 (the optimum)
DESIGN_MARKERS = {"reference": dict(marker="s", color="0.3", ms=9, mfc="none", mew=1.6),
                  "optimum": dict(marker="*", color="C3", ms=13, mec="k", mew=0.6)}


def fig_pareto(d):
    """pareto.csv, pareto.json (and optimise.json beside them, when it solved the same problem):
    the objective against the traded output along the front, and each design variable along it,
    with the reference design, the optimum and the problem's bound on the traded output."""
    p = d.json("pareto.json")
    t, _ = d.csv("pareto.csv")
    ykey, yunit = _column(t, p["objective"])
    xkey, xunit = _column(t, p["versus"])
    x, y = t[xkey], t[ykey]
    variables = p.get("variables") or [{"name": n} for n in PARETO_VARIABLES if n in t]
    optimise = d.json("optimise.json") if d.has("optimise.json") else {}
    same = bool(optimise) and _same_problem(p, optimise)
    designs, limit = _design_points(p, optimise) if same else ([], None)
    n = len(variables)
    fig, ax = plt.subplots(1 + n, 1, figsize=(12, 5 + 1.7 * n), sharex=True, height_ratios=(3.2,) + (1.3,) * n)
    front, panels = ax[0], ax[1:]
    _data(front, x, y, "front/objective", f"Pareto front ({len(x)} points: each the lowest objective for its bound)",
          color="C0", marker="o", ms=5, lw=1.2)
    bad = np.array([s != "solved" for s in t.get("status", ["solved"] * len(x))]) \
        | np.array([v == "yes" for v in t.get("dominated", ["no"] * len(x))])
    if bad.any():
        front.plot(x[bad], y[bad], "x", color="r", ms=9, mew=1.5, gid="ours:not_solved",
                   label="point not solved or dominated (see pareto.csv status)")
    for i, v in enumerate(variables):
        words, scale, unit = _variable_words(v["name"])
        a = panels[i]
        _data(a, x, t[v["name"]] * scale, f"front/{v['name']}", words.replace("\n", " "),
              color=VARIABLE_COLOURS[i % len(VARIABLE_COLOURS)], ls=("-", "--", "-.", ":")[i % 4],
              marker=MARKERS[(i + 1) % len(MARKERS)], ms=4, lw=1.0)
        for side in ("lower", "upper"):
            if v.get(side) is not None:
                a.axhline(v[side] * scale, color="0.55", ls=(0, (4, 3)), lw=0.8, gid=f"ours:{side}_bound",
                          label="bounds of the variable" if side == "lower" else None)
        a.set_ylabel(f"{words} ({unit})", fontsize=9)
    notes = []
    for what, label, vx, vy, vv in designs:
        style = DESIGN_MARKERS[what]
        front.plot([vx], [vy], ls="none", gid=f"ours:{what}", zorder=6, **style,
                   label=f"{label}: {_num(vy, '.1f')} {yunit} at {_num(vx)} {xunit}")
        for i, v in enumerate(variables):
            if v["name"] in vv:
                panels[i].plot([vx], [vv[v["name"]] * _variable_words(v["name"])[1]], ls="none", gid=f"ours:{what}",
                               label=label, zorder=6, **style)
        notes.append(f"{label} {_num(vy, '.1f')} {yunit} at {_num(vx)} {xunit}")
    if limit is not None:
        for a in ax:
            a.axvline(limit, color="k", ls="-.", lw=1.0, gid="ours:limit",
                      label=f"the problem's limit: {_output_words(p['versus'])} ≤ {_num(limit, 'g')} {xunit}"
                      if a is front else None)
            # the side of the limit that violates it (the x axis is reversed: more stable to the right)
            a.axvspan(limit, max(np.nanmax(x), limit) + abs(limit) + 1.0, color="0.92", zorder=0, gid="ours:violates",
                      label="violates the limit" if a is front else None)
    # the x axis reversed (lower, better, to the right) over the front, the limit and the markers
    xs = np.concatenate([x[np.isfinite(x)], [vx for _, _, vx, _, _ in designs], [] if limit is None else [limit]])
    pad = 0.04 * (xs.max() - xs.min() or 1.0)
    front.set_xlim(xs.max() + pad, xs.min() - pad)
    front.set_ylabel(_output_words(p["objective"], yunit))
    scen = {s["name"]: s for s in p.get("scenarios", [])}
    versus_at = scen.get(p["versus_scenario"])
    margin = p["versus"] == "stability_margin_per_s"
    panels[-1].set_xlabel(_output_words(p["versus"], xunit, p["versus_scenario"] if versus_at else "")
                          + ("  —  axis reversed: more stable to the right →" if margin else
                             "  —  axis reversed: lower (better) to the right →"))
    front.set_title("each point one Ipopt solve: min objective s.t. the traded output ≤ a bound (ε-constraint)\n"
                    "below: the design along the front (dashed grey: each variable's bounds; markers as above)",
                    fontsize=9)
    _legend(front, loc="upper left")
    _grid(*ax)
    objective_scen = [s for s in p.get("scenarios", []) if s.get("in_objective")]
    aggregate = optimise.get("aggregation") if same else None  # pareto.json does not say
    case = ((f"objective: {aggregate + ' ' if aggregate else ''}over " if len(objective_scen) > 1 else "objective at ")
            + " and ".join(_scenario_text(s) for s in objective_scen)
            + (f"; {_output_words(p['versus'])} at {_scenario_text(versus_at)}" if versus_at else ""))
    if optimise and not same:
        notes.append("optimise.json solved another problem (objective, scenarios or variables differ): "
                     "its optimum and reference design not drawn")
    return _finish(fig, f"Trade-off: {_output_words(p['objective'])} against the {_output_words(p['versus'])} — "
                        f"Pareto front of the design problem, "
                        f"{len(x)} points ({'monotone' if p.get('monotone') else 'NOT monotone'}, "
                        f"{p.get('evaluations', '?')} case evaluations)",
                   case + ("; " + "; ".join(notes) if notes else "") + f" (README: '{README_PARETO}')")


def _thesis_at_y(ax, f, label, color="k"):
    """A thesis frequency on a frequency y axis: a triangle on the left edge at f (y in data units)."""
    trans = mtransforms.blended_transform_factory(ax.transAxes, ax.transData)
    line, = ax.plot([0.012], [f], ">", transform=trans, color=color, ms=7, mec="k", mew=0.6, clip_on=False,
                    gid=f"thesis:{label}", label=label, zorder=5)
    return line


def fig_motor_torque_speed(d):
    """motor_torque_speed.csv, motor.json: the client's torque-speed family (one curve per supply
    frequency), with the supply frequencies of the thesis's Fig. 47 at their synchronous speeds and
    the thesis's nominal wheelset torque."""
    s = d.json("motor.json")
    t, _ = d.csv("motor_torque_speed.csv")
    fig, ax, title, text = client_plots.draw_motor_torque_speed(t, s)
    fig.set_size_inches(12, 6.5)  # the legend beside the axes, the thesis's entries in it
    pole_pairs = s["supply_law"]["pole_pairs"]
    fig47 = THESIS["fig47_supply_hz"]
    label = f"thesis Fig. 47's f1 = {', '.join(f'{f:g}' for f in fig47)} Hz:\ntheir synchronous speeds"
    for f1 in fig47:
        _thesis_at(ax, 60 * f1 / pole_pairs, label, color="r")
    ax.plot([0.995], [THESIS["nominal_wheelset_torque_nm"] / 1e3], "<", color="r", ms=8, mec="k", mew=0.6,
            transform=mtransforms.blended_transform_factory(ax.transAxes, ax.transData), clip_on=False, zorder=5,
            gid="thesis:nominal_torque",
            label=f"thesis: nominal wheelset torque\n{THESIS['nominal_wheelset_torque_nm'] / 1e3:g} kN·m")
    _dedup_legend(ax, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0, fontsize=8)
    ours = sorted(c["supply_frequency_hz"] for c in s["curves"])
    missing = [f for f in fig47 if not any(abs(f - o) < 1e-9 for o in ours)]
    text += ("; every Fig. 47 frequency drawn" if not missing
             else f"; Fig. 47 frequencies not in the file: {', '.join(f'{f:g}' for f in missing)} Hz")
    return _finish(fig, title, text + f" (README: {README_SECTIONS['converter']})")


def fig_campbell(d):
    """campbell.csv, campbell_crossings.csv, campbell.json: the client's Campbell diagram, with the
    thesis's fixed-supply mode frequencies on the left edge and ours at the base speed beside them."""
    s = d.json("campbell.json")
    t, _ = d.csv("campbell.csv")
    x, _ = d.csv("campbell_crossings.csv")
    fig, (a1, _a2), title, text = converter_plots.draw_campbell_diagram(t, x, s)
    colors = {ln.get_gid(): ln.get_color() for ln in a1.get_lines()}
    v_base = s["traction_characteristic"]["base_speed_m_s"] * 3.6
    notes = []
    for mode, words, f, remark in (("rotor_shaft", "rotor-shaft", THESIS["rotor_shaft_hz"], " (undamped, creep-free)"),
                                   ("torsion_1", "torsion 1", THESIS["torsion_hz"][0], ""),
                                   ("rebound", "rebound", THESIS["rebound_hz"], "")):
        _thesis_at_y(a1, f, f"thesis, fixed supply: {words} {f:g} Hz", colors.get(f"data:mode/{mode}", "k"))
        ours = float(np.interp(v_base, t["speed_kmh"], t[mode + "_hz"]))
        notes.append(f"{words} {ours:.1f} Hz vs {f:g} Hz{remark}")
    _legend_outside(a1, fontsize=7.5)
    text += (f"\nthesis (fixed supply; ▶ on the left edge) against ours at the base speed {v_base:.1f} km/h: "
             + ", ".join(notes) + f" (README: {README_SECTIONS['converter']})")
    return _finish(fig, title, text)


def fig_start_up(d):
    """start_up_history.csv, start_up_events.csv, start_up.json: the client's start-up history (the
    thesis names a start-up at the adhesion limit as future work, §7.3: no published values)."""
    s = d.json("start_up.json")
    h, _ = d.csv("start_up_history.csv")
    ev, _ = d.csv("start_up_events.csv")
    fig, _, title, text = converter_plots.draw_start_up_history(h, ev, s)
    return _finish(fig, title, text + f"; the thesis has no start-up (future work, §7.3; README: "
                                      f"{README_SECTIONS['converter']})")


# name -> (function, files it reads)
FIGURES = {
    "receptance": (fig_receptance, ("receptance_torsion.csv", "receptance_bending.csv", "modes.json")),
    "track_receptance": (fig_track_receptance, ("rail_receptance_rigid.csv", "rail_receptance_elastic.csv",
                                                "track.json")),
    "frf": (fig_frf, ("vertical_frf_rigid.csv", "vertical_frf_elastic.csv", "frf.json")),
    "spectra": (fig_spectra, ("vertical_spectra_rigid.csv", "vertical_spectra_elastic.csv", "spectra.json")),
    "contact_forces": (fig_contact_forces, ("contact_forces_rigid.csv", "contact_forces_elastic.csv", "forces.json")),
    "nominal_torque_speed": (fig_nominal_torque_speed, ("nominal_torque_speed.csv",)),
    "traction_history": (fig_drive_history, ("drive_history_rigid.csv", "drive_history_elastic.csv", "forced.json")),
    "drive_spectra": (fig_drive_spectra, tuple(f"drive_spectra_{m}_{p}.csv" for m in ("linear", "time") for p in PADS)
                      + ("forced.json",)),
    "optimisation_history": (fig_optimisation, ("optimise.json",)),
    "pareto": (fig_pareto, ("pareto.csv", "pareto.json")),
    "motor_torque_speed": (fig_motor_torque_speed, ("motor_torque_speed.csv", "motor.json")),
    "campbell": (fig_campbell, ("campbell.csv", "campbell_crossings.csv", "campbell.json")),
    "start_up": (fig_start_up, ("start_up_history.csv", "start_up_events.csv", "start_up.json")),
}


def write_all(directory, plots_dir, names=None):
    """Every figure whose files are in `directory`, as <plots_dir>/<name>.png; returns (paths, failures)."""
    files = MainJobFiles(directory)
    os.makedirs(plots_dir, exist_ok=True)
    paths, failed = [], 0
    for name in names or FIGURES:
        fn, needs = FIGURES[name]
        missing = [n for n in needs if not files.has(n)]
        if missing:
            print(f"main_job_plots: {name}: missing {', '.join(missing)} in {directory}", file=sys.stderr)
            failed += 1
            continue
        try:
            fig = fn(files)
        except (KeyError, ValueError, IndexError) as e:
            print(f"main_job_plots: {name}: {type(e).__name__}: {e}", file=sys.stderr)
            failed += 1
            continue
        path = os.path.join(plots_dir, name + ".png")
        fig.savefig(path, dpi=DPI)
        plt.close(fig)
        paths.append(path)
    return paths, failed
