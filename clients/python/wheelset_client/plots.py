"""Figures of the service's results, written as PNG with matplotlib's Agg backend.

Each function takes the client's plain data (Reports, job results, events) and a path, writes the
figure and returns the path. Titles name what is shown and the case (case_label).
"""
import matplotlib
import matplotlib.ticker

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

DPI = 110
COLORS = plt.rcParams["axes.prop_cycle"].by_key()["color"]
UNITS = {"n": "N", "nm": "N·m", "n*m": "N·m", "m": "m", "rad": "rad", "1": "-", "m/s^2": "m/s²",
         "rad_per_nm": "rad/(N·m)", "m_per_n": "m/N", "n/m": "N/m"}
# Case fields shown in a title when set (unit suffix in the name).
OPTIONAL_FIELDS = ("crown_position_m", "guidance_stiffness_n_m", "coupling_damping_degree",
                   "guidance_damping_degree", "static_friction", "creepage_ratio", "speed_m_s")
# Fields only the vertical model reads, and only the drive reads (left out of titles they do not concern).
VERTICAL_ONLY = ("pads", "track_damping")
DRIVE_ONLY = ("rail_condition", "operating_point")


def unit(text):
    """A unit as printed ("N*m" -> "N·m") from a column's unit suffix."""
    return UNITS.get(text.lower(), text)


def case_label(case, omit=()):
    """A short description of a resolved case (the summary's "case")."""
    c = {k: v for k, v in case.items() if k not in omit}
    parts = [f"{c[k]} {what}" for k, what in (("pads", "pads"), ("wear", "wheels"), ("rail_condition", "rail"),
                                              ("operating_point", "operating point"),
                                              ("track_damping", "track damping")) if k in c]
    parts += [f"{k} = {c[k]:g}" for k in OPTIONAL_FIELDS if c.get(k) is not None]
    if c.get("line_spacing_hz") not in (None, 0.25):
        parts.append(f"lines {c['line_spacing_hz']:g} Hz apart")
    if c.get("seed") not in (None, 1):
        parts.append(f"seed {c['seed']}")
    parts += [f"{k} = {v:g}" for k, v in c.get("overrides", {}).items()]
    return ", ".join(parts)


def _finish(fig, title, case_text, path):
    fig.suptitle(f"{title}\n{case_text}", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return path


def _grid(*axes):
    for ax in axes:
        ax.grid(True, which="major", lw=0.4)
        ax.grid(True, which="minor", axis="x", lw=0.2)


PHASE_SLACK = 0.1  # rad beyond +-pi a phase curve may run before it is wrapped


def _phase(phi):
    """The phase unwrapped along frequency, shifted by the whole turns that leave the fewest points
    beyond +-(pi + PHASE_SLACK); those are wrapped back, the line broken (NaN) where they jump."""
    u = np.unwrap(np.asarray(phi, dtype=float))
    lim = np.pi + PHASE_SLACK
    base = np.round(np.median(u) / (2 * np.pi))
    outside = {k: np.count_nonzero(np.abs(u - 2 * np.pi * k) > lim) for k in (base - 1, base, base + 1)}
    u = u - 2 * np.pi * min(outside, key=lambda k: (outside[k], abs(k - base)))
    u = np.where(np.abs(u) > lim, (u + np.pi) % (2 * np.pi) - np.pi, u)
    return np.where(np.abs(np.diff(u, prepend=u[:1])) > np.pi, np.nan, u)


def _half_pi(x, _):
    k = int(round(x / (np.pi / 2)))
    return {0: "0", 1: "π/2", -1: "−π/2", 2: "π", -2: "−π"}.get(k, f"{k / 2:g}π".replace("-", "−"))


def _positive(a):
    """Zeros (lines without excitation) left out of a log plot."""
    a = np.asarray(a, dtype=float)
    return np.where(a > 0, a, np.nan)


def _phase_axis(ax):
    ax.set_ylabel("phase (rad)")
    ax.set_xlabel("frequency (Hz)")
    ax.yaxis.set_major_locator(matplotlib.ticker.MultipleLocator(np.pi / 2))
    ax.yaxis.set_major_formatter(matplotlib.ticker.FuncFormatter(_half_pi))
    ax.yaxis.set_minor_locator(matplotlib.ticker.MultipleLocator(np.pi / 4))


def _amplitude_phase_axes(a_amp, a_phase, ylabel):
    a_amp.set_ylabel(ylabel)
    _phase_axis(a_phase)
    a_amp.legend(fontsize=7)
    _grid(a_amp, a_phase)


def receptance(torsion, bending, path, modes=None):
    """Torsion and bending receptances of the free wheelset, amplitude and phase; the natural
    frequencies from a Modes report as dotted lines."""
    fig, ax = plt.subplots(2, 2, figsize=(11, 6.5), sharex="col")
    for col, (rep, model, u) in enumerate(((torsion, "torsion", "rad/(N·m)"), (bending, "bending", "m/N"))):
        t = rep.table("receptance_")
        f = t["frequency_hz"]
        for name, amp in t.items():
            if "_amplitude_" in name:
                stem = name.split("_amplitude_")[0]
                ax[0, col].loglog(f, amp, label=stem.replace("_", " "))
                ax[1, col].semilogx(f, _phase(t[stem + "_phase_rad"]), lw=0.8)
        _amplitude_phase_axes(ax[0, col], ax[1, col], f"amplitude ({u})")
        ax[0, col].set_title("torsion: rotation per unit torque at the crown" if model == "torsion" else
                             "bending: sym Q1 = Q2 = 1 N, anti Q1 = -Q2 = 1 N", fontsize=9)
        for mode in modes.summary[model]["modes"] if modes else []:
            if mode["kind"] == "elastic" and mode["frequency_hz"] <= f[-1]:
                for a in ax[:, col]:
                    a.axvline(mode["frequency_hz"], color="gray", ls=":", lw=0.8)
    b = torsion.summary["wheelset"]["crown_position_m"]
    text = case_label(torsion.case, omit=VERTICAL_ONLY + DRIVE_ONLY) + f", crown at b = {b:g} m"
    method = torsion.comments[next(iter(torsion.tables))][0].split(":")[0]
    return _finish(fig, f"Free wheelset receptances, {method} (dotted: natural frequencies)", text, path)


def track_receptance(reports, path):
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    for rep, color in zip(reports, COLORS):
        t = rep.table("rail_receptance_")
        a1.loglog(t["frequency_hz"], t["amplitude_m_per_N"], color=color, label=f"{rep.case['pads']} pads")
        a2.semilogx(t["frequency_hz"], _phase(t["phase_rad"]), color=color, lw=0.8)
        a1.axvline(rep.summary["sleeper_antiresonance_hz"], color=color, ls=":", lw=0.8)
    _amplitude_phase_axes(a1, a2, "amplitude (m/N)")
    return _finish(fig, "Rail point receptance (dotted: sleeper anti-resonance)",
                   case_label(reports[0].case, omit=("pads", "wear") + DRIVE_ONLY), path)


def frf(reports, path):
    """Contact-force FRF per unit roughness at wheel 1, equal and opposite roughness on the rails."""
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(8, 6.5), sharex=True)
    for rep, color in zip(reports, COLORS):
        t = rep.table("vertical_frf_")
        f = t["frequency_hz"]
        for ex, ls in (("equal", "-"), ("opposite", "--")):
            stem = f"contact_force_{ex}_wheel1"
            a1.loglog(f, t[stem + "_amplitude_N_per_m"], ls=ls, color=color, label=f"{rep.case['pads']} pads, {ex}")
            a2.semilogx(f, _phase(t[stem + "_phase_rad"]), ls=ls, lw=0.8, color=color)
        a1.axvline(rep.summary["wheelset_on_track_hz"], color=color, ls=":", lw=0.8)
    _amplitude_phase_axes(a1, a2, "contact force / roughness (N/m)")
    return _finish(fig, "Vertical FRF: wheel 1 contact force per unit roughness (dotted: wheelset on track)",
                   case_label(reports[0].case, omit=("pads",) + DRIVE_ONLY), path)


def spectra(reports, path):
    """Roughness and contact-force line amplitudes at the case's running speed."""
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(8, 6.5), sharex=True)
    first = reports[0].table("vertical_spectra_")
    a1.loglog(first["frequency_hz"], _positive(first["roughness_amplitude_m"]), color="k", lw=0.6)
    for rep in reports:
        t = rep.table("vertical_spectra_")
        rms = rep.summary["rms"]["contact_force_N"][0]
        a2.loglog(t["frequency_hz"], _positive(t["contact_force_wheel1_amplitude_N"]), lw=0.6,
                  label=f"{rep.case['pads']} pads (RMS {rms / 1e3:.2f} kN)")
    a1.set_ylabel("roughness amplitude (m)")
    a2.set_ylabel("contact force, wheel 1 (N)")
    a2.set_xlabel("frequency (Hz)")
    a2.legend(fontsize=8)
    _grid(a1, a2)
    x = reports[0].summary["excitation"]
    return _finish(fig, f"Vertical spectra: line amplitudes at {x['speed_kmh']:.1f} km/h ({x['df_hz']:g} Hz lines)",
                   case_label(reports[0].case, omit=("pads",)), path)


def contact_forces(rep, path, zoom_s=0.2):
    """Q1(t), Q2(t) over the record and over its first zoom_s seconds, with their means."""
    t = rep.table("contact_forces_")
    fig, axes = plt.subplots(2, 1, figsize=(9, 6))
    first = t["time_s"] <= zoom_s
    for ax, sel, lw in zip(axes, (slice(None), first), (0.5, 1.0)):
        for col, name, wheel in (("q1_n", "Q1, wheel 1", 0), ("q2_n", "Q2, wheel 2", 1)):
            line, = ax.plot(t["time_s"][sel], t[col][sel] / 1e3, lw=lw, label=name)
            ax.axhline(rep.summary["wheels"][wheel]["mean_n"] / 1e3, color=line.get_color(), ls="--", lw=0.8)
        ax.set_xlabel("time (s)")
        ax.set_ylabel("contact force (kN)")
        _grid(ax)
    axes[0].legend(fontsize=8, loc="upper right")
    axes[1].set_title(f"first {zoom_s:g} s (dashed: means)", fontsize=9)
    x = rep.summary["excitation"]
    return _finish(fig, f"Contact forces synthesised at {rep.summary['sample_rate_hz']:g} Hz, "
                        f"{x['speed_kmh']:.1f} km/h",
                   case_label(rep.case), path)


def drive_history(rep, path):
    """The time-domain drive outputs over the first seconds of the record: the traction force,
    the friction forces of both wheels, the torques, one panel each."""
    t = rep.table("drive_history_")
    groups = {}
    for col in t:
        if col != "time_s":
            stem, u = col.rsplit("_", 1)
            groups.setdefault((unit(u), stem.split("_wheel")[0] if unit(u) == "N" else "torques"), []).append(col)
    order = sorted(groups, key=lambda k: (k[1] != "traction_force", k[0], k[1]))
    fig, axes = plt.subplots(len(groups), 1, figsize=(9, 2.3 * len(groups) + 1), sharex=True, squeeze=False)
    for ax, key in zip(axes[:, 0], order):
        scale, prefix = (1e3, "k") if key[0] in ("N", "N·m") else (1, "")
        for col in groups[key]:
            ax.plot(t["time_s"], t[col] / scale, lw=0.6, label=col.rsplit("_", 1)[0].replace("_", " "))
        ax.set_ylabel(f"{key[1].replace('_', ' ')} ({prefix}{key[0]})", fontsize=8)
        ax.legend(fontsize=8, loc="upper right")
        _grid(ax)
    axes[-1, 0].set_xlabel("time after the transient (s)")
    return _finish(fig, "Forced response in the time domain: traction force and drive outputs",
                   case_label(rep.case), path)


def drive_spectra(time_rep, linear_rep, path, output="traction_force"):
    """One drive output's amplitude at the load lines: time domain against the linearised model."""
    lin, tim = linear_rep.table("drive_spectra_linear_"), time_rep.table("drive_spectra_time_")
    col = next(c for c in lin if c.startswith(output + "_amplitude_"))
    df = lin["frequency_hz"][1] - lin["frequency_hz"][0]
    # The record is whole periods of the lines: its FFT bins at n df hold the line amplitudes.
    n = tim["frequency_hz"] / df
    at_lines = np.abs(n - np.round(n)) < 1e-6
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(9, 6.5), sharex=True, height_ratios=(2, 1))
    a1.loglog(lin["frequency_hz"], _positive(lin[col]), lw=0.6, label="linearised")
    a1.loglog(tim["frequency_hz"][at_lines], _positive(tim[col][at_lines]), lw=0.6, label="time domain")
    _, i_lin, i_tim = np.intersect1d(np.round(lin["frequency_hz"] / df), np.round(n[at_lines]),
                                            return_indices=True)
    a2.semilogx(lin["frequency_hz"][i_lin], tim[col][at_lines][i_tim] / _positive(lin[col][i_lin]), lw=0.6, color="k")
    a1.set_ylabel(f"{output.replace('_', ' ')} amplitude ({unit(col.split('_amplitude_')[1])})")
    a2.set_ylabel("time domain / linearised")
    a2.set_xlabel("frequency (Hz)")
    a1.legend(fontsize=8)
    _grid(a1, a2)
    return _finish(fig, f"Drive spectra at the load lines: {output.replace('_', ' ')}", case_label(time_rep.case), path)


def creep_curve(reports, path):
    """Creep force against creepage and friction coefficient against slip velocity, per rail condition."""
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4.5))
    for rep, color in zip(reports, COLORS):
        t, s = rep.table("creep_curve_"), rep.summary
        a1.semilogx(t["creepage"], t["force_n"] / 1e3, color=color,
                    label=f"{s['condition']} ({s['speed_m_s'] * 3.6:.1f} km/h)")
        a1.plot(s["adhesion_creepage"], s["adhesion_force_n"] / 1e3, "o", color=color)
        a2.semilogx(t["slip_velocity_m_s"], t["friction_coefficient"], color=color, label=s["condition"])
    a1.set_xlabel("creepage (-)")
    a1.set_ylabel("creep force (kN)")
    a1.set_title("creep force (dot: adhesion limit)", fontsize=9)
    a2.set_xlabel("slip velocity (m/s)")
    a2.set_ylabel("friction coefficient (-)")
    for a in (a1, a2):
        a.legend(fontsize=8)
        _grid(a)
    return _finish(fig, "Creep curves, dry and wet rail",
                   case_label(reports[0].case, omit=("rail_condition",) + VERTICAL_ONLY), path)


def motor_torque_speed(rep, path):
    """The converter-fed motor's torque at the wheelset against rotor speed, one curve per supply
    frequency (the V/f law's U1), the breakdown points marked; train speed at ideal rolling on top."""
    fig, _, title, text = draw_motor_torque_speed(rep.table("motor_torque_speed"), rep.summary)
    return _finish(fig, title, text, path)


def draw_motor_torque_speed(t, s):
    """motor_torque_speed's figure from the table (column -> array, motor_torque_speed.csv) and the
    summary (`wheelset motor --json`): (figure, axes, title, text). Each curve's gid is
    "data:f1_<f1 (Hz), 6 digits>_hz/torque_wheelset"; breakdown points and synchronous speeds "ours:..."."""
    law, gear, radius = s["supply_law"], s["gear_ratio"], s["reference_wheel_radius_m"]
    kmh_per_rpm = 2 * np.pi / 60 * radius / gear * 3.6
    fig, ax = plt.subplots(figsize=(10, 6))
    f = t["supply_frequency_hz"]
    for curve, color in zip(s["curves"], COLORS * 4):
        sel = f == curve["supply_frequency_hz"]
        b = curve["breakdown"]
        ax.plot(t["rotor_speed_rpm"][sel], t["torque_wheelset_nm"][sel] / 1e3, color=color,
                gid=f"data:f1_{curve['supply_frequency_hz']:.6g}_hz/torque_wheelset",
                label=f"f1 = {curve['supply_frequency_hz']:.4g} Hz, U1 = {curve['supply_voltage_v']:.0f} V")
        ax.plot(b["rotor_speed_rpm"], b["torque_wheelset_nm"] / 1e3, "o", color=color, ms=5, gid="ours:breakdown")
        ax.axvline(curve["synchronous_speed_rpm"], color=color, lw=0.6, ls=":", gid="ours:synchronous_speed")
    ax.axhline(0, color="k", lw=0.8, gid="ours:zero")
    ax.axhline(s["nominal_wheelset_torque_nm"] / 1e3, color="0.4", lw=0.8, ls="--", gid="ours:nominal_torque")
    ax.annotate(f"nominal torque {s['nominal_wheelset_torque_nm'] / 1e3:.1f} kN·m", (0.01, s["nominal_wheelset_torque_nm"] / 1e3),
                xycoords=("axes fraction", "data"), xytext=(0, 3), textcoords="offset points", fontsize=8, color="0.3")
    ax.plot([], [], "o", color="0.3", ms=5, label="breakdown (maximum torque)")
    ax.plot([], [], ":", color="0.3", lw=0.8, label="synchronous speed (torque 0)")
    ax.set_xlim(left=0)
    ax.set_xlabel("rotor speed (rpm)")
    ax.set_ylabel("torque at the wheelset (kN·m)  [< 0: generating]")
    top = ax.secondary_xaxis("top", functions=(lambda x: x * kmh_per_rpm, lambda v: v / kmh_per_rpm))
    top.set_xlabel("train speed at ideal rolling, new wheels (km/h)")
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0)
    _grid(ax)
    text = (f"V/f law: U1 = U_b (b + (1 - b) f1 / f_b) up to f_b = {law['base_frequency_hz']:.2f} Hz, U_b = "
            f"{law['base_phase_voltage_v']:.0f} V above (field weakening)\n"
            f"p = {law['pole_pairs']}, boost b = {law['voltage_boost']:g}, R1/X = {law['stator_resistance_ratio']:g}, "
            f"gear ratio {gear:g}; cf. thesis §6.2 Fig. 47 (25, 45, 48, 50 Hz, converter-fed stand):\n"
            "the shapes compare, not the values (the stand's motor is not the locomotive's)")
    return fig, ax, "Torque-speed family of the converter-fed traction motor", text


# Marker and colour per state of the free motion; None: any other state.
HOPF_MARKERS = {"limit cycle": ("o", COLORS[0]), "grows": ("^", COLORS[1]), "decays": ("v", COLORS[2]),
                None: ("s", COLORS[3])}


def hopf(rep, path):
    """Stability margin and the free motion's amplitudes at the end of its record (a limit
    cycle's, or a growing or decaying one's) against the swept damping degree."""
    t = rep.table("hopf_")
    d = t["damping_degree"]
    amps = [c for c in t if "amplitude" in c]
    fig, axes = plt.subplots(1 + len(amps), 1, figsize=(8, 2.2 * (1 + len(amps)) + 1.2), sharex=True, squeeze=False)
    axes = axes[:, 0]
    axes[0].plot(d, t["max_real_part_per_s"], "o-")
    axes[0].axhline(0, color="k", lw=0.8)
    axes[0].set_ylabel("max Re λ (1/s)")
    point = rep.summary.get("hopf_point", -1)
    states = np.array(t.get("state", ["?"] * len(d)))
    for ax, col in zip(axes[1:], amps):
        name, _, u = col.partition("_amplitude")
        ax.plot(d, t[col], "-", color="gray", lw=0.8)
        for state, (marker, color) in HOPF_MARKERS.items():
            sel = states == state if state else ~np.isin(states, list(HOPF_MARKERS))
            if sel.any():
                ax.plot(d[sel], t[col][sel], marker, color=color, label=state or "other", ms=6,
                        fillstyle="full" if state == "limit cycle" else "none")
        ax.set_ylabel(f"{name.replace('_', ' ')} amplitude ({unit(u.strip('_'))})", fontsize=8)
    if amps:
        axes[1].legend(fontsize=8, title="free motion", title_fontsize=8)
        axes[1].set_title("amplitudes of the free motion at the end of its record", fontsize=9)
    for ax in axes:
        if point is not None and point >= 0:
            ax.axvline(point, color="r", ls="--", lw=0.8)
        _grid(ax)
    parameter = rep.summary.get("parameter") or next(n for n in rep.tables if n.startswith("hopf_"))[len("hopf_"):]
    axes[-1].set_xlabel(f"{parameter} damping degree (-)")
    where = (f"{rep.summary.get('crossing') or 'Hopf'} point {point:.4f} (dashed)" if point is not None and point >= 0
             else "no Hopf point in the range")
    ratio = rep.summary.get("creepage_ratio")
    text = case_label(rep.case, omit=VERTICAL_ONLY + ("operating_point",))
    if ratio:
        text += f", regime at {ratio:g} x the adhesion-limit creepage"
    return _finish(fig, f"Hopf diagram over the {parameter} damping degree: {where}", text, path)


def _axis_scale(name):
    """Scale and label of a variable's axis (N/m shown as MN/m)."""
    return (1e-6, f"{name} (MN/m)") if name.endswith("_n_m") else (1.0, name)


def study(result, path, units):
    """Each output against the first variable, one line per value of the second (if any)."""
    names, outputs, rows = result["variables"], result["outputs"], [r for r in result["rows"] if r["ok"]]
    fig, axes = plt.subplots(len(outputs), 1, figsize=(8, 3.5 * len(outputs) + 0.8), squeeze=False)
    x, series = names[0], names[1] if len(names) > 1 else None
    scale, xlabel = _axis_scale(x)
    for ax, out in zip(axes[:, 0], outputs):
        for level in sorted({r["inputs"][series] for r in rows}) if series else [None]:
            sel = sorted((r for r in rows if series is None or r["inputs"][series] == level),
                         key=lambda r: r["inputs"][x])
            ax.plot([r["inputs"][x] * scale for r in sel], [r["values"][out] for r in sel], "o-",
                    label=f"{series} = {level:g}" if series else None)
        ax.set_ylabel(f"{out} ({units.get(out, '?')})", fontsize=8)
        ax.set_xlabel(xlabel)
        _grid(ax)
        if series:
            ax.legend(fontsize=8)
    base = case_label(rows[0]["case"], omit=tuple(names)) if rows else ""
    return _finish(fig, f"Design study over {' x '.join(names)} ({len(result['rows'])} cases, "
                        f"{result['failed']} failed)", base, path)


def optimisation_history(events, result, path, objective, objective_unit, case_text):
    """Objective and best objective against the Ipopt iteration, from WatchJob events."""
    its = [e for e in events if e["current_point"]]
    fig, ax = plt.subplots(figsize=(8, 4.5))
    ax.plot([e["iteration"] for e in its], [e["objective"] for e in its], "o-", label="iterate")
    ax.step([e["iteration"] for e in its], [e["best_objective"] for e in its], where="post", label="best so far")
    ax.axhline(result["reference"]["objective"], color="gray", ls="--", lw=0.8, label="reference design")
    ax.set_xlabel("Ipopt iteration")
    ax.set_ylabel(f"{objective} ({objective_unit})")
    ax.legend(fontsize=8)
    _grid(ax)
    opt = ", ".join(f"{k} = {v:.4g}" for k, v in sorted(result["optimum"]["variables"].items()))
    return _finish(fig, f"Optimisation history ({result['status']}, {result['iterations']} iterations, "
                        f"{result['evaluations']} evaluations)\noptimum: {opt}", case_text, path)
