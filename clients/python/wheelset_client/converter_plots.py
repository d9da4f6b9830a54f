"""Figures of the drive on a converter (MODEL.md §5b): the Campbell diagram and the start-up's
history, written as PNG like plots.py's (the same helpers, titles naming the case).

draw_campbell_diagram and draw_start_up_history take the tables (column -> array or list) and the
summary (the command's --json document), so that a report from the server and the CSV and JSON
files the CLI writes draw the same figure (main_job_plots.py); each data curve's gid is
"data:<key>" (the Campbell diagram: mode/<mode>, order<k>/frequency, order<k>/traction_amplitude,
crossings; the start-up: speed, supply_frequency, motor_torque, demand, torque_factor,
mean_creepage, measured_creepage, adhesion_limit_creepage, traction_force, coupling_torque), every
other line's "ours:<what>"."""
import matplotlib.ticker
import numpy as np

from .plots import COLORS, VERTICAL_ONLY, _finish, _grid, case_label, plt

KMH_PER_M_S = 3.6
MODES = ("rotor_shaft", "torsion_1", "torsion_2", "rebound")       # the campbell table's column stems
MODE_NAMES = {"rotor_shaft": "rotor-shaft", "torsion_1": "torsion 1", "torsion_2": "torsion 2", "rebound": "rebound"}
ORDERS = (6, 12)
ORDER_STYLE = {6: ("k", "--"), 12: ("0.45", "--")}
LIMITED_COLOR = "#f4c7c3"   # adhesion-limited speeds / anti-slip action


def _runs(mask):
    """(first, last) index pairs of the runs where `mask` is true."""
    mask = np.asarray(mask, dtype=bool)
    edges = np.flatnonzero(np.diff(np.concatenate(([0], mask.astype(int), [0]))))
    return list(zip(edges[::2], edges[1::2] - 1))


def _shade_limited(ax, v, limited, label):
    for k, (a, b) in enumerate(_runs(limited > 0.5)):
        # Half a grid step either side: a single limited point shows as a band too.
        lo = v[a] - (v[a] - v[a - 1]) / 2 if a > 0 else v[a]
        hi = v[b] + (v[b + 1] - v[b]) / 2 if b + 1 < len(v) else v[b]
        ax.axvspan(lo, hi, color=LIMITED_COLOR, alpha=0.6, lw=0, label=label if k == 0 else None)


def campbell_diagram(rep, path):
    """Mode frequencies (solid, one colour per mode, gaps where a mode is not oscillatory) and the
    converter's orders 6 f1, 12 f1 (dashed) against speed; the crossings marked and annotated with
    the linearised response there; adhesion-limited speeds shaded. Below: the linearised
    traction-force amplitude the two orders cause, against speed."""
    fig, _, title, text = draw_campbell_diagram(rep.tables["campbell"], rep.tables.get("campbell_crossings", {}),
                                                rep.summary)
    return _finish(fig, title, text, path)


def draw_campbell_diagram(t, x, s):
    """campbell_diagram's figure from the campbell table, the campbell_crossings table (x) and the
    summary: (figure, (diagram axes, amplitude axes), title, text)."""
    v = t["speed_kmh"]
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(11, 8.5), sharex=True, height_ratios=(3, 1.3))
    limited_label = "adhesion-limited: demand above the adhesion limit, held just below it"
    for ax in (a1, a2):
        _shade_limited(ax, v, t["adhesion_limited"], limited_label if ax is a1 else None)
    for mode, color in zip(MODES, COLORS):
        a1.plot(v, t[mode + "_hz"], color=color, lw=1.6, label=f"{MODE_NAMES[mode]} mode (damped)",
                gid=f"data:mode/{mode}")
    for k in ORDERS:
        color, ls = ORDER_STYLE[k]
        a1.plot(v, t[f"order{k}_hz"], color=color, ls=ls, lw=1.0, label=f"{k} f1 (converter torque harmonic)",
                gid=f"data:order{k}/frequency")
        a2.plot(v, t[f"order{k}_traction_amplitude_n"], color=color, ls=ls, lw=1.0, label=f"{k} f1",
                gid=f"data:order{k}/traction_amplitude")
    a1.set_yscale("log")
    a1.set_ylim(5, 2000)
    a2.set_yscale("log")
    n = len(x.get("speed_kmh", []))
    if n:
        a1.plot(x["speed_kmh"], x["frequency_hz"], "o", ms=7, mfc="none", mec="r", mew=1.5,
                label="crossing: critical speed", gid="data:crossings")
        for i in range(n):
            text = (f"{x['mode'][i]} × {int(x['order'][i])} f1\n{x['speed_kmh'][i]:.1f} km/h, {x['frequency_hz'][i]:.1f} Hz\n"
                    f"traction {x['traction_amplitude_n'][i]:.3g} N, coupling {x['coupling_amplitude_nm'][i]:.3g} N·m")
            # Alternate above and below so that neighbours do not overlap; to the left in the
            # right third, so that the text stays inside the axes.
            dy = 28 if i % 2 == 0 else -40
            left = x["speed_kmh"][i] > v[0] + 0.66 * (v[-1] - v[0])
            a1.annotate(text, (x["speed_kmh"][i], x["frequency_hz"][i]), xytext=(-8 if left else 8, dy),
                        textcoords="offset points", ha="right" if left else "left", fontsize=7, color="darkred",
                        arrowprops={"arrowstyle": "-", "color": "darkred", "lw": 0.6})
            a2.axvline(x["speed_kmh"][i], color="r", lw=0.6, ls=":", gid="ours:crossing")
    a1.set_ylabel("frequency (Hz, log)")
    a1.legend(fontsize=7.5, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0)
    a1.set_title("drive modes of the linearised controlled regime against the converter's harmonic orders", fontsize=9)
    a2.set_ylabel("linearised traction-force\namplitude (N, log)", fontsize=8)
    a2.set_xlabel("train speed (km/h)")
    a2.legend(fontsize=7.5, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0, title="response to",
              title_fontsize=7.5)
    a2.set_title("linearised response to each order (crossings dotted)", fontsize=9)
    a2.set_xlim(v[0], v[-1])
    _grid(a1, a2)
    tc, h = s["traction_characteristic"], s["harmonics"]
    peak = s["peak"]
    text = (case_label(s.get("case", {}), omit=VERTICAL_ONLY + ("operating_point", "speed_m_s")) +
            f"; starting torque {tc['starting_torque_nm'] / 1e3:.1f} kN·m to {tc['base_speed_m_s'] * KMH_PER_M_S:.1f} km/h, "
            f"then {tc['nominal_power_w'] / 1e3:.0f} kW per wheelset; harmonics a6 = {h['order6_amplitude']:g}, "
            f"a12 = {h['order12_amplitude']:g}\n"
            f"{n} crossings; peak linearised traction amplitude {peak['traction_amplitude_n']:.3g} N "
            f"({peak['order']} f1 at {peak['speed_kmh']:.1f} km/h)")
    return fig, (a1, a2), "Campbell diagram of the converter-fed drive along its traction characteristic", text


# Events drawn as bands (start .. start + duration, or .. the event that ends them) and lines.
EVENT_BANDS = {"anti-slip": (LIMITED_COLOR, "anti-slip acting (torque reduced)"),
               "descending-branch": ("#c9daf8", "on the descending branch of the creep curve"),
               "stick-slip": ("#fce5cd", "stick-slip burst")}
EVENT_LINES = {"wheel-spin": ("r", "-", "wheel spin: the run stops"),
               "target-reached": ("g", "-", "target speed reached"),
               "duration-limit": ("0.3", "-", "duration limit")}
BAND_END = {"descending-branch": "ascending-branch", "anti-slip": "anti-slip-end"}


def _event_spans(events, t_end):
    """(kind, start, end) of every banded event."""
    if not events or not len(events.get("time_s", [])):
        return []
    kinds, times, durations = events["event"], events["time_s"], events["duration_s"]
    spans = []
    for i, kind in enumerate(kinds):
        if kind not in EVENT_BANDS:
            continue
        end = times[i] + durations[i] if durations[i] > 0 else None
        if end is None:
            ender = BAND_END.get(kind)
            later = [times[j] for j in range(i + 1, len(kinds)) if kinds[j] == ender]
            end = later[0] if later else t_end
        spans.append((kind, times[i], max(end, times[i])))
    return spans


def start_up_history(rep, path):
    """The start-up against time, speed on a top axis: speed and f1; demand and the anti-slip's
    torque factor; creepages against the adhesion limit and the anti-slip threshold; traction
    force; coupling torque. Events shaded (anti-slip, descending branch, stick-slip) or drawn as
    lines (wheel spin, target reached)."""
    fig, _, title, text = draw_start_up_history(rep.tables["start_up_history"], rep.tables.get("start_up_events", {}),
                                                rep.summary)
    return _finish(fig, title, text, path)


def draw_start_up_history(h, ev, s):
    """start_up_history's figure from the start_up_history table (h), the start_up_events table
    (ev) and the summary: (figure, the five panels, title, text)."""
    t = h["time_s"]
    kmh = h["speed_kmh"]
    fig, axes = plt.subplots(5, 1, figsize=(11, 12.5), sharex=True, height_ratios=(1, 1, 1.3, 1, 1))
    spans = _event_spans(ev, t[-1])
    shown = set()
    for ax in axes:
        for kind, a, b in spans:
            color, label = EVENT_BANDS[kind]
            ax.axvspan(a, b, color=color, alpha=0.45, lw=0, label=label if ax is axes[0] and kind not in shown else None)
            if ax is axes[0]:
                shown.add(kind)
        for kind, time in zip(ev.get("event", []), ev.get("time_s", [])):
            if kind in EVENT_LINES:
                color, ls, label = EVENT_LINES[kind]
                ax.axvline(time, color=color, ls=ls, lw=1.0, gid=f"ours:{kind}",
                           label=label if ax is axes[0] and kind not in shown else None)
                if ax is axes[0]:
                    shown.add(kind)

    a = axes[0]
    a.plot(t, kmh, color=COLORS[0], lw=1.2, label="train speed", gid="data:speed")
    a.set_ylabel("speed (km/h)", color=COLORS[0])
    b = a.twinx()
    b.plot(t, h["supply_frequency_hz"], color=COLORS[1], lw=1.0, gid="data:supply_frequency")
    b.set_ylabel("supply frequency f1 (Hz)", color=COLORS[1])
    a.legend(fontsize=7.5, loc="upper left", bbox_to_anchor=(1.11, 1.0), borderaxespad=0, title="events",
             title_fontsize=7.5)

    a = axes[1]
    a.plot(t, h["motor_torque_wheelset_nm"] / 1e3, color=COLORS[2], lw=0.4, alpha=0.6, gid="data:motor_torque",
           label="motor torque at the wheelset")
    a.plot(t, h["demand_wheelset_torque_nm"] / 1e3, color=COLORS[0], lw=1.2, gid="data:demand",
           label="demanded torque (after ramp and anti-slip)")
    a.set_ylabel("torque at the\nwheelset (kN·m)")
    b = a.twinx()
    b.plot(t, h["torque_factor"], color=COLORS[3], lw=1.0, ls="-.", gid="data:torque_factor")
    b.set_ylabel("anti-slip torque factor", color=COLORS[3])
    b.set_ylim(0, 1.1)
    a.legend(fontsize=7.5, loc="upper left", bbox_to_anchor=(1.11, 1.0), borderaxespad=0)

    a = axes[2]
    control = s.get("control", {})
    mean = (h["creepage_wheel1"] + h["creepage_wheel2"]) / 2
    a.plot(t, mean, color=COLORS[0], lw=0.6, label="mean creepage of the two wheels", gid="data:mean_creepage")
    a.plot(t, h["measured_creepage"], color=COLORS[1], lw=1.0, label="measured creepage (what the anti-slip reads)",
           gid="data:measured_creepage")
    a.plot(t, h["adhesion_limit_creepage"], color="k", lw=1.2, ls="--", gid="data:adhesion_limit_creepage",
           label="adhesion-limit creepage (creep-force peak)")
    if "anti_slip_creepage" in control:
        a.axhline(control["anti_slip_creepage"], color=COLORS[3], lw=1.0, ls=":", gid="ours:anti_slip_threshold",
                  label=f"anti-slip threshold {control['anti_slip_creepage']:g}"
                        + ("" if s["options"]["anti_slip"] else " (control off)"))
    # Wheel spin runs to creepage 0.5: a log axis keeps the ordinary creepages readable.
    a.set_yscale("symlog", linthresh=0.01)
    a.set_ylim(bottom=0)
    a.set_ylabel("creepage (-, log above 0.01)")
    a.legend(fontsize=7.5, loc="upper left", bbox_to_anchor=(1.11, 1.0), borderaxespad=0)

    a = axes[3]
    a.plot(t, h["traction_force_n"] / 1e3, color=COLORS[0], lw=0.4, gid="data:traction_force")
    a.set_ylabel("traction force\nper wheelset (kN)")
    a = axes[4]
    a.plot(t, h["coupling_torque_wheelset_nm"] / 1e3, color=COLORS[2], lw=0.4, gid="data:coupling_torque")
    a.set_ylabel("coupling torque at\nthe wheelset (kN·m)")
    a.set_xlabel("time from the start (s)")
    a.set_xlim(t[0], t[-1] + 0.01 * (t[-1] - t[0]))  # the last event's line stays visible
    _grid(*axes)

    # Speed on the top axis: the speed the train has at each time (monotone for the inverse).
    v_mono = np.maximum.accumulate(kmh)
    top = axes[0].secondary_xaxis("top", functions=(lambda x: np.interp(x, t, v_mono),
                                                     lambda y: np.interp(y, v_mono, t)))
    top.set_xlabel("train speed at that time (km/h)")
    ticks = matplotlib.ticker.MaxNLocator(8).tick_values(v_mono[0], v_mono[-1])
    top.set_xticks([v for v in ticks if v_mono[0] <= v <= v_mono[-1]])
    passed = [p for p in s.get("critical_speeds_passed", []) if p.get("time_s") is not None]
    for p in passed:
        for ax in axes:
            ax.axvline(p["time_s"], color="m", lw=0.6, ls=":", gid="ours:critical_speed")
        axes[0].annotate(f"{p['mode']} × {p['order']} f1\n{p['speed_kmh']:.1f} km/h", (p["time_s"], 1.0),
                         xycoords=("data", "axes fraction"), xytext=(2, -2), textcoords="offset points", va="top",
                         fontsize=7, color="m")

    o, opt = s["outputs"], s["options"]
    if o["target_reached"]:
        outcome = f"reached {o['final_speed_kmh']:.1f} km/h in {o['time_to_target_s']:.1f} s"
    elif o["wheel_spin"]:
        outcome = f"WHEEL SPIN at {o['final_speed_kmh']:.1f} km/h after {o['duration_s']:.2f} s"
    else:
        outcome = f"{o['final_speed_kmh']:.1f} km/h at the duration limit {o['duration_s']:.0f} s"
    text = (case_label(s.get("case", {}), omit=VERTICAL_ONLY + ("operating_point", "speed_m_s")) +
            f"; anti-slip {'on' if opt['anti_slip'] else 'off'}, harmonics {'on' if opt['harmonics'] else 'off'}, "
            f"rough rails {'on' if opt['rough_rails'] else 'off'}\n"
            f"{outcome}; traction peak {o['traction_force_peak_n'] / 1e3:.1f} kN, anti-slip {o['anti_slip_interventions']}x "
            f"({o['anti_slip_time_s']:.1f} s), stick-slip bursts {o['stick_slip_bursts']}; "
            "critical speeds passed: magenta dotted")
    return (fig, axes, f"Start-up from {opt['from_speed_m_s'] * KMH_PER_M_S:.0f} to "
                       f"{opt['to_speed_m_s'] * KMH_PER_M_S:.0f} km/h on the converter", text)


__all__ = ["campbell_diagram", "draw_campbell_diagram", "draw_start_up_history",
           "start_up_history"]
