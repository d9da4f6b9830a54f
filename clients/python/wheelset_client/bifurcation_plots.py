"""Figures of the bifurcation analysis (`wheelset bifurcation`, the server's bifurcation job),
written as PNG like plots.py's (the same helpers, titles naming the case).

bifurcation_diagram: the limit cycles' amplitudes (traction force; coupling torque below) against
the continued parameter, the equilibrium branch at amplitude 0, stable branches solid and unstable
ones dashed, the special points marked and labelled (H Hopf, LP fold of cycles, PD period
doubling, NS Neimark-Sacker, LP(eq) fold of the regime). two_parameter_diagram: with a second
parameter, the curves of Hopf points and of folds of cycles in the (p1, p2) plane, the region
between them (a stable regime and a stable cycle coexist) shaded and labelled.

draw_* take the tables (column -> array or list) and the summary (the command's --json document,
or {} when only the CSV files are at hand), so that a server report and the CLI's files draw the
same figure (from_dir). Each data curve's gid is "data:<key>" (equilibria/stable,
equilibria/unstable, cycles/<branch>/<panel>, special/<kind>, hopf_curve/<k>, fold_curve/<k>,
coexistence)."""
import json
import os

import matplotlib.lines
import numpy as np

from .plots import COLORS, VERTICAL_ONLY, _finish, _grid, case_label, plt

KMH_PER_M_S = 3.6
# The amplitude panels: (the cycles table's column, the equilibria's value column, axis label).
PANELS = (("traction_force_amplitude_n", "traction-force amplitude\n(half peak-to-peak, N)"),
          ("coupling_torque_amplitude_nm", "coupling-torque amplitude\n(half peak-to-peak, N·m)"))
# Markers and labels of the special points.
SPECIAL = {"Hopf": ("o", "tab:red", "H", "Hopf point (H): a cycle is born"),
           "fold": ("s", "tab:purple", "LP", "fold of cycles (LP)"),
           "period doubling": ("D", "tab:orange", "PD", "period doubling (PD)"),
           "Neimark-Sacker": ("^", "tab:green", "NS", "Neimark-Sacker (NS): a torus is born"),
           "fold_eq": ("v", "tab:brown", "LP", "fold of the regime")}
# The cycles table's events marked (its "Hopf", a branch's zero-amplitude cycle, is the regime's H).
CYCLE_EVENTS = ("fold", "period doubling", "Neimark-Sacker")
# Units of the case fields a bifurcation may run in (parameter keys: their SI unit, `wheelset params`).
FIELD_UNITS = {"coupling_damping_degree": "1", "guidance_damping_degree": "1", "static_friction": "1",
               "creepage_ratio": "1", "stator_resistance_ratio": "1", "guidance_stiffness_n_m": "N/m",
               "crown_position_m": "m", "speed_m_s": "m/s"}


def parameter_label(name):
    """An axis label naming the parameter and its unit."""
    unit = FIELD_UNITS.get(name)
    if unit is None:
        for suffix, u in (("_n_m", "N/m"), ("_m_s", "m/s"), ("_hz", "Hz"), ("_nm", "N·m"), ("_m", "m"), ("_s", "s")):
            if name.endswith(suffix):
                unit = u
                break
    return f"{name} ({unit})" if unit else f"{name} (its SI unit, see `wheelset params`)"


def _column(t, name, n=None):
    v = t.get(name)
    if v is None:
        return np.full(n or 0, np.nan)
    return np.asarray(v, dtype=float)


def _text(t, name, n):
    v = t.get(name)
    return [""] * n if v is None else ["" if x is None else str(x) for x in v]


def _runs(mask):
    """(first, last) index pairs of the runs where `mask` is true."""
    mask = np.asarray(mask, dtype=bool)
    edges = np.flatnonzero(np.diff(np.concatenate(([0], mask.astype(int), [0]))))
    return list(zip(edges[::2], edges[1::2] - 1))


def _plot_by_stability(ax, x, y, stable, color, key, lw=1.6):
    """x, y in order along a branch: solid where stable, dashed where not. An unstable run takes
    in the points either side of it (the stability changes between them, at a located special
    point when there is one), so the curve has no gap and no stable stretch is drawn too long."""
    n = len(x)
    for first, last in _runs(np.asarray(stable) > 0.5):
        if last > first:
            ax.plot(x[first:last + 1], y[first:last + 1], color=color, ls="-", lw=lw, gid=f"data:{key}/stable")
    for first, last in _runs(np.asarray(stable) <= 0.5):
        lo, hi = max(first - 1, 0), min(last + 1, n - 1)
        ax.plot(x[lo:hi + 1], y[lo:hi + 1], color=color, ls="--", lw=lw, gid=f"data:{key}/unstable")


def _mark(ax, x, y, kind, text):
    marker, color, _, _ = SPECIAL[kind]
    ax.plot([x], [y], marker, ms=8, mfc=color, mec="k", mew=0.7, zorder=6, clip_on=False, gid=f"data:special/{kind}")
    ax.annotate(text, (x, y), xytext=(6, 7), textcoords="offset points", fontsize=8, color=color, fontweight="bold",
                zorder=7)


def draw_bifurcation_diagram(eq, cy, s):
    """bifurcation_diagram's figure from the bifurcation_equilibria table (eq), the
    bifurcation_cycles table (cy) and the summary: (figure, axes, title, text)."""
    request = s.get("request", {})
    p1 = s.get("parameter") or request.get("parameter") or "parameter"
    fig, axes = plt.subplots(2, 1, figsize=(11, 8.5), sharex=True)
    xe = _column(eq, "parameter")
    ne = len(xe)
    stable_eq = _column(eq, "stable", ne)
    events_eq = _text(eq, "event", ne)
    cn = len(_column(cy, "parameter"))
    branch = _column(cy, "branch", cn)
    origin = _text(cy, "origin", cn)
    events_cy = _text(cy, "event", cn)
    branches = sorted({int(b) for b in branch}) if cn else []
    colors = {b: COLORS[(k + 1) % len(COLORS)] for k, b in enumerate(branches)}
    hopf_numbers = {}
    for ax, (column, ylabel) in zip(axes, PANELS):
        if ne:
            _plot_by_stability(ax, xe, np.zeros(ne), stable_eq, "k", "equilibria", lw=2.2)
        for b in branches:
            idx = np.flatnonzero(branch == b)
            _plot_by_stability(ax, _column(cy, "parameter")[idx], _column(cy, column, cn)[idx],
                               _column(cy, "stable", cn)[idx], colors[b], f"cycles/{b}/{column}")
        # The special points: the regime's Hopf points and folds at amplitude 0, the cycles' on their branch.
        hopf = 0
        for i in range(ne):
            if events_eq[i] == "Hopf":
                hopf += 1
                hopf_numbers[hopf] = xe[i]
                _mark(ax, xe[i], 0.0, "Hopf", f"H{hopf}")
            elif events_eq[i] == "fold":
                _mark(ax, xe[i], 0.0, "fold_eq", "LP(eq)")
        for i in range(cn):
            if events_cy[i] in CYCLE_EVENTS:
                _mark(ax, _column(cy, "parameter")[i], _column(cy, column, cn)[i], events_cy[i], SPECIAL[events_cy[i]][2])
        ax.set_ylabel(ylabel)
        amplitudes = _column(cy, column, cn)
        top = np.nanmax(amplitudes) if cn and np.isfinite(amplitudes).any() else 0.0
        # Branches of very different size (a torsion cycle of 0.2 kN beside a stick-slip cycle of
        # 200 kN): a symmetric-log axis, linear below the smallest branch's size, keeps both and
        # the regime's zero in view.
        tops = [np.nanmax(amplitudes[branch == b]) for b in branches] if cn else []
        tops = [t for t in tops if np.isfinite(t) and t > 0]
        if tops and max(tops) > 100 * min(tops):
            ax.set_yscale("symlog", linthresh=0.5 * min(tops))
            ax.set_ylim(0, 2 * top)
        elif top > 0:  # amplitude 0 (the regime) just above the lower edge
            ax.set_ylim(-0.05 * top, 1.1 * top)
        _grid(ax)
    # The parameter runs from `from` to `to`: keep that direction left to right only when it increases.
    lo, hi = request.get("from"), request.get("to")
    if lo is not None and hi is not None:
        axes[0].set_xlim(min(lo, hi), max(lo, hi))
    axes[1].set_xlabel(parameter_label(p1))
    axes[0].set_title("limit cycles (amplitude > 0) and the stationary regime (amplitude 0)", fontsize=9)
    # Legend: what solid and dashed mean, one entry per branch and per kind of special point shown.
    handles = [matplotlib.lines.Line2D([], [], color="0.3", ls="-", lw=1.6, label="stable (solid)"),
               matplotlib.lines.Line2D([], [], color="0.3", ls="--", lw=1.6, label="unstable (dashed)"),
               matplotlib.lines.Line2D([], [], color="k", lw=2.2, label="stationary regime (amplitude 0)")]
    for b in branches:
        idx = np.flatnonzero(branch == b)
        freq = _column(cy, "frequency_hz", cn)[idx]
        freq = freq[np.isfinite(freq)]
        words = f"{np.median(freq):.1f} Hz " if freq.size else ""
        handles.append(matplotlib.lines.Line2D([], [], color=colors[b], lw=1.6,
                                               label=f"{words}cycles, branch {b} ({origin[int(idx[0])]})"))
    shown = {"Hopf" for e in events_eq if e == "Hopf"} | {"fold_eq" for e in events_eq if e == "fold"} | \
            {e for e in events_cy if e in CYCLE_EVENTS}
    for kind in SPECIAL:
        if kind in shown:
            marker, color, _, words = SPECIAL[kind]
            handles.append(matplotlib.lines.Line2D([], [], ls="", marker=marker, ms=8, mfc=color, mec="k", label=words))
    axes[0].legend(handles=handles, fontsize=7.5, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0)
    title = f"Bifurcation diagram of the drive in {p1}"
    if s.get("speed_kmh") is not None:
        title += f" at {s['speed_kmh']:.2f} km/h"
    text = case_label(s.get("case", {}), omit=VERTICAL_ONLY + (p1,)) if s.get("case") else ""
    notes = []
    for sp in s.get("special_points", []):
        if sp.get("kind") == "Hopf":
            notes.append(f"H{sp['number']} at {sp['parameter']:.4g}: {sp['frequency_hz']:.2f} Hz, "
                         f"l1 = {sp['first_lyapunov']:+.3g} ({sp['criticality']})")
    if not notes:
        notes = [f"H{k} at {v:.4g}" for k, v in hopf_numbers.items()]
    if not notes:
        notes = ["no Hopf point in the range"]
    text = (text + "\n" if text else "") + "; ".join(notes)
    return fig, axes, title, text


def bifurcation_diagram(rep, path):
    """The diagram of a bifurcation report (the server's job result) as a PNG at `path`."""
    fig, _, title, text = draw_bifurcation_diagram(rep.tables["bifurcation_equilibria"],
                                                   rep.tables.get("bifurcation_cycles", {}), rep.summary)
    return _finish(fig, title, text, path)


def _p2_of_p1(curve_p1, curve_p2, grid):
    """p1 along a curve as a function of p2 on `grid` (NaN outside the curve's p2 range); the
    curve's points sorted by p2 (a curve that turns in p2 keeps its first visit)."""
    order = np.argsort(curve_p2, kind="stable")
    p2, p1 = np.asarray(curve_p2)[order], np.asarray(curve_p1)[order]
    keep = np.concatenate(([True], np.diff(p2) > 0))
    p2, p1 = p2[keep], p1[keep]
    if len(p2) < 2:
        return np.full(len(grid), np.nan)
    return np.where((grid >= p2[0]) & (grid <= p2[-1]), np.interp(grid, p2, p1), np.nan)


def draw_two_parameter_diagram(hc, fc, s, eq=None):
    """two_parameter_diagram's figure from the bifurcation_hopf_curve (hc) and
    bifurcation_fold_curve (fc) tables and the summary: (figure, axes, title, text). With the
    equilibria table (eq), the one-parameter branch too, at its p2: solid where the regime is
    stable, dashed where not (which side of the Hopf curve is stable)."""
    request = s.get("request", {})
    p1 = s.get("parameter") or request.get("parameter") or "p1"
    p2 = s.get("second") or request.get("second") or "p2"
    fig, ax = plt.subplots(figsize=(10, 7))
    if eq and len(_column(eq, "parameter")):
        x = _column(eq, "parameter")
        _plot_by_stability(ax, x, _column(eq, "second", len(x)), _column(eq, "stable", len(x)), "0.35", "equilibria")
        ax.plot([], [], color="0.35", label="the continued regime at its p2: solid stable, dashed unstable")
    curves = []
    for table, kind, color, ls, words in ((hc, "hopf_curve", "tab:red", "-", "Hopf curve: the regime loses stability"),
                                          (fc, "fold_curve", "tab:purple", "--",
                                           "fold of cycles: the stable cycle disappears")):
        n = len(_column(table, "p1"))
        ids = _column(table, "curve", n)
        for k in sorted({int(c) for c in ids}) if n else []:
            idx = np.flatnonzero(ids == k)
            x, y = _column(table, "p1")[idx], _column(table, "p2")[idx]
            ax.plot(x, y, color=color, ls=ls, lw=1.8, label=words if k == 0 else None, gid=f"data:{kind}/{k}")
            curves.append((kind, x, y))
    # The coexistence region: between the first Hopf curve and the first fold curve, where both
    # are defined at the same p2.
    hopf = [c for c in curves if c[0] == "hopf_curve"]
    fold = [c for c in curves if c[0] == "fold_curve"]
    shaded = False
    if hopf and fold:
        lo = max(np.nanmin(hopf[0][2]), np.nanmin(fold[0][2]))
        hi = min(np.nanmax(hopf[0][2]), np.nanmax(fold[0][2]))
        if hi > lo:
            grid = np.linspace(lo, hi, 200)
            a, b = _p2_of_p1(hopf[0][1], hopf[0][2], grid), _p2_of_p1(fold[0][1], fold[0][2], grid)
            ok = np.isfinite(a) & np.isfinite(b)
            if ok.any():
                ax.fill_betweenx(grid[ok], a[ok], b[ok], color="tab:purple", alpha=0.18, lw=0,
                                 label="coexistence: stable regime and stable stick-slip cycle", gid="data:coexistence")
                mid = np.flatnonzero(ok)[len(np.flatnonzero(ok)) // 2]
                ax.text((a[mid] + b[mid]) / 2, grid[mid], "coexistence\n(bistable)", ha="center", va="center",
                        fontsize=9, color="indigo")
                shaded = True
    ax.set_xlabel(parameter_label(p1))
    ax.set_ylabel(parameter_label(p2))
    ax.legend(fontsize=8, loc="best")
    _grid(ax)
    title = f"Hopf and fold-of-cycles curves of the drive in ({p1}, {p2})"
    text = case_label(s.get("case", {}), omit=VERTICAL_ONLY + (p1, p2)) if s.get("case") else ""
    if not shaded:
        text = (text + "\n" if text else "") + ("no fold-of-cycles curve beside the Hopf curve: no coexistence region "
                                                "found (a supercritical Hopf bifurcation has none)")
    return fig, ax, title, text


def two_parameter_diagram(rep, path):
    """The two-parameter figure of a bifurcation report with a second parameter, at `path`."""
    fig, _, title, text = draw_two_parameter_diagram(rep.tables.get("bifurcation_hopf_curve", {}),
                                                     rep.tables.get("bifurcation_fold_curve", {}), rep.summary,
                                                     rep.tables.get("bifurcation_equilibria"))
    return _finish(fig, title, text, path)


def from_dir(directory, out_dir, summary_name="bifurcation.json"):
    """The figures from the CLI's files in `directory` (bifurcation_equilibria.csv,
    bifurcation_cycles.csv, and with a second parameter the two curve tables; the command's --json
    document as `summary_name` when present): the PNG paths written into out_dir."""
    from main_job_plots import read_csv  # the files' reader (numbers as arrays, text as lists)

    def table(name):
        path = os.path.join(directory, name + ".csv")
        return read_csv(path)[0] if os.path.isfile(path) else {}

    summary_path = os.path.join(directory, summary_name)
    summary = {}
    if os.path.isfile(summary_path):
        with open(summary_path) as f:
            summary = json.load(f)
    eq = table("bifurcation_equilibria")
    if not eq:
        raise ValueError(f"no bifurcation_equilibria.csv in {directory}")
    os.makedirs(out_dir, exist_ok=True)
    fig, _, title, text = draw_bifurcation_diagram(eq, table("bifurcation_cycles"), summary)
    paths = [_finish(fig, title, text, os.path.join(out_dir, "bifurcation.png"))]
    hc, fc = table("bifurcation_hopf_curve"), table("bifurcation_fold_curve")
    if hc or fc:
        fig, _, title, text = draw_two_parameter_diagram(hc, fc, summary, eq)
        paths.append(_finish(fig, title, text, os.path.join(out_dir, "bifurcation_two_parameter.png")))
    return paths
