#!/usr/bin/env python3
"""AUTO-07p on the drive model: the independent check of the continuation library.

Runs the AUTO executable built from drive.c (AUTO's objects + our equations + the drive model's
right-hand side behind drive_rhs_shim.cpp) non-interactively in a temporary directory, as AUTO's
own driver would (constants in fort.2, restart solutions in fort.3; branches in fort.7,
solutions in fort.8, diagnostics in fort.9):

  1. equilibria of the case's stationary regime in a damping parameter (--parameter: PAR(1) =
     zeta_a by default, from 0.1, stable, down to 0; from 0 upwards when it starts at 0): AUTO's
     Hopf points (HB), with their frequency from the period AUTO starts the cycles with;
  2. the periodic orbits from the first HB (IPS=2): period, amplitudes, stability (Floquet
     multipliers, fort.9) and AUTO's special points (LP: fold of cycles, PD, TR) along the branch,
     with user points (UZ) at the multiples of 0.0005 below the Hopf point, for comparisons.
     --stop (AUTO's STOP, e.g. LP1) ends it at a special point. --mesh-check repeats it with NTST/2
     and compares the user points and the special points (their parameter too).
The Hopf point's criticality follows from AUTO's branch: the cycles on the side where the critical
pair is unstable (fewer stable eigenvalues of the equilibrium) mean supercritical (l1 < 0).

Amplitudes are half peak-to-peak over AUTO's piecewise-polynomial solution (its NCOL + 1 stored
points per mesh interval, Lagrange-interpolated on a fine grid): traction T = 2 k_y x + 2 c_y x'
(c_y = zeta_y sqrt(2 k_y m_w)), rebound x, twist u. Writes the cycle branch as CSV
(zeta_a, period_s, traction_amplitude_n, rebound_amplitude_m, stable, label, ...; the first column
is named after --parameter) and a JSON summary beside it (the Hopf point, the special points,
the run time).

Usage: run_auto_drive.py --auto-exe EXE --info-exe EXE --out CSV [--case reference|undamped]
       [--parameter zeta_a|zeta_y|zeta_t] [--start Z] [--mu MU] [--kappa K] [--ntst N]
       [--mesh-check [--max-mesh-difference D]] [--epss E] [--stop LABEL...] [--keep DIR]
Exit status 0 when the branch is found and plausible (the checks printed), 1 otherwise.
"""

import argparse
import json
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

import numpy as np

STATES = 9
PAR_NAMES = {1: "zeta_a", 2: "zeta_y", 3: "zeta_t", 4: "mu_s", 5: "V", 11: "T", 12: "ampx", 13: "ampu"}
STATE_NAMES = {1: "u", 2: "wm", 3: "q1", 4: "q2", 5: "v0", 6: "v1", 7: "v2", 8: "x", 9: "xd"}
# AUTO's point types (fort.7 TY, fort.8 ITP mod 10).
TYPE_NAMES = {1: "BP", 2: "LP", 3: "HB", 4: "", -4: "UZ", 5: "LP", 6: "BP", 7: "PD", 8: "TR", 9: "EP", -9: "MX"}
PARAMETERS = {"zeta_a": 1, "zeta_y": 2, "zeta_t": 3}
# Spacing of the round parameter values where AUTO stores a cycle (UZR) for comparisons.
USER_POINT_STEP = 0.0005


def user_points(hopf_value):
    n = int(math.floor(hopf_value / USER_POINT_STEP - 1e-9))
    return [round(k * USER_POINT_STEP, 10) for k in range(n, 0, -1)]


def constants(**kw):
    """An AUTO-07p constants file (the key = value form AUTO's executables read as fort.2)."""
    base = dict(NDIM=STATES, IPS=1, IRS=0, ILP=1, ICP=[1], NTST=200, NCOL=4, IAD=3, ISP=2, ISW=1, IPLT=0, NBC=0,
                NINT=0, NMX=500, NPR=1000, MXBF=10, IID=2, ITMX=8, ITNW=7, NWTN=3, JAC=1, EPSL=1e-10, EPSU=1e-10,
                EPSS=1e-8, DS=-0.001, DSMIN=1e-7, DSMAX=0.005, IADS=1, NPAR=13, THL={11: 0.0}, THU={},
                UZSTOP={1: [0.0, 0.5]})
    base.update(kw)
    lines = ["unames = %r" % STATE_NAMES, "parnames = %r" % PAR_NAMES]
    for k, v in base.items():
        lines.append("%s = %r" % (k, v))
    return "\n".join(lines) + "\n"


def run_auto(exe, workdir, consts, restart=None, env=None):
    with open(os.path.join(workdir, "fort.2"), "w") as f:
        f.write(consts)
    for name in ("fort.3", "fort.7", "fort.8", "fort.9"):
        p = os.path.join(workdir, name)
        if os.path.exists(p):
            os.remove(p)
    if restart:
        shutil.copy(restart, os.path.join(workdir, "fort.3"))
    t0 = time.monotonic()
    r = subprocess.run([exe], cwd=workdir, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    elapsed = time.monotonic() - t0
    if r.returncode != 0:
        sys.stdout.write(r.stdout)
        raise RuntimeError("AUTO exited with %d" % r.returncode)
    return r.stdout, elapsed


def number(text):
    """A Fortran number (AUTO writes 1.0E+000, and may drop the E of a 3-digit exponent)."""
    try:
        return float(text)
    except ValueError:
        return float(re.sub(r"(?<=\d)([+-]\d{3})$", r"E\1", text))


def read_branch(path):
    """fort.7: rows of (BR, PT, TY, LAB, values...) of the branch lines (BR != 0)."""
    rows = []
    with open(path) as f:
        for line in f:
            parts = line.split()
            if len(parts) < 5 or parts[0] == "0":
                continue
            try:
                br, pt, ty, lab = (int(p) for p in parts[:4])
            except ValueError:
                continue
            rows.append({"br": br, "pt": pt, "ty": ty, "lab": lab, "values": [number(p) for p in parts[4:]]})
    return rows


def read_solutions(path):
    """fort.8: per stored solution its header, the profile (t and the states at NTPL points) and PAR."""
    sols = []
    with open(path) as f:
        lines = f.readlines()
    k = 0
    while k < len(lines):
        h = [int(p) for p in lines[k].split()]
        ibr, ntot, itp, lab, nfpr, isw, ntpl, nar, nrowpr, ntst, ncol, npar = h[:12]
        body = " ".join(lines[k + 1:k + 1 + nrowpr]).split()
        k += 1 + nrowpr
        vals = [number(p) for p in body]
        profile = np.array(vals[:ntpl * nar]).reshape(ntpl, nar)
        sols.append({"br": ibr, "pt": ntot, "ty": itp % 10 if itp >= 0 else -((-itp) % 10), "lab": lab,
                     "ntst": ntst, "ncol": ncol, "t": profile[:, 0], "u": profile[:, 1:],
                     "par": vals[len(vals) - npar:]})
    return sols


def matching_lines(path, pattern):
    """The matches of a regular expression on the lines of an AUTO file."""
    pat = re.compile(pattern)
    with open(path) as f:
        for line in f:
            m = pat.match(line)
            if m:
                yield m


def read_multipliers(path):
    """fort.9: Floquet multipliers per (branch, |point|), in AUTO's order (the trivial 1 included)."""
    out = {}
    for m in matching_lines(path, r"^\s*(-?\d+)\s+(-?\d+)\s+Multiplier\s+\d+\s+(\S+)\s+(\S+)\s+Abs\. Val\."):
        key = (abs(int(m.group(1))), abs(int(m.group(2))))
        out.setdefault(key, []).append(complex(number(m.group(3)), number(m.group(4))))
    # A point's multipliers may be printed more than once (steps retried): keep the last 9.
    return {k: v[-STATES:] for k, v in out.items()}


def read_stable_counts(path):
    """fort.9 of an equilibrium run: the number of stable eigenvalues per |point| (the last print)."""
    return {abs(int(m.group(1))): int(m.group(2))
            for m in matching_lines(path, r"^\s*-?\d+\s+(-?\d+)\s+Eigenvalues\s*:\s*Stable:\s*(\d+)")}


def lagrange_extrema(values, ncol, sub=16):
    """Max and min of AUTO's piecewise polynomial (degree ncol per mesh interval, its ncol + 1
    stored points equally spaced in the interval), evaluated sub times finer."""
    s = np.linspace(0.0, 1.0, sub * ncol + 1)
    nodes = np.linspace(0.0, 1.0, ncol + 1)
    # Lagrange basis on the nodes at s: w[i, j] = l_j(s_i).
    w = np.ones((len(s), ncol + 1))
    for j in range(ncol + 1):
        for m in range(ncol + 1):
            if m != j:
                w[:, j] *= (s - nodes[m]) / (nodes[j] - nodes[m])
    n_int = (len(values) - 1) // ncol
    segments = np.array([values[k * ncol:k * ncol + ncol + 1] for k in range(n_int)])
    v = segments @ w.T
    return float(v.max()), float(v.min())


def cycle_row(sol, info, branch_row, multipliers, par_index=1):
    par = sol["par"]
    y0 = np.array(info["equilibrium"])
    scale = np.array(info["scale"])
    y = y0 + sol["u"] * scale
    k_y = info["guidance_stiffness_n_m"]
    c_y = par[1] * math.sqrt(2 * k_y * info["wheelset_mass_kg"])
    traction = 2 * k_y * y[:, 7] + 2 * c_y * y[:, 8]

    def amp(v):
        hi, lo = lagrange_extrema(v, sol["ncol"])
        return 0.5 * (hi - lo)

    mult = multipliers.get((abs(sol["br"]), abs(sol["pt"])), [])
    # The non-trivial multipliers: all but the one nearest 1.
    nontrivial = sorted(mult, key=lambda z: abs(z - 1))[1:] if mult else []
    stable = branch_row["pt"] < 0 if branch_row else (max(abs(z) for z in nontrivial) < 1 if nontrivial else None)
    label = TYPE_NAMES.get(sol["ty"], str(sol["ty"]))
    return {
        "p": par[par_index - 1],
        "period_s": par[10],
        "traction_amplitude_n": amp(traction),
        "rebound_amplitude_m": amp(y[:, 7]),
        "stable": stable,
        "label": label if label in ("LP", "PD", "TR", "HB", "BP") else "",
        "auto_type": label,
        "auto_label": sol["lab"],
        "frequency_hz": 1.0 / par[10],
        "twist_amplitude_rad": amp(y[:, 0]),
        "max_nontrivial_multiplier_abs": max(abs(z) for z in nontrivial) if nontrivial else float("nan"),
        "zeta_y": par[1], "zeta_t": par[2], "mu_s": par[3], "speed_m_s": par[4],
    }


COLUMNS = ["p", "period_s", "traction_amplitude_n", "rebound_amplitude_m", "stable", "label", "auto_type",
           "auto_label", "frequency_hz", "twist_amplitude_rad", "max_nontrivial_multiplier_abs"]


def write_csv(path, rows, parameter="zeta_a"):
    with open(path, "w") as f:
        f.write(",".join(parameter if c == "p" else c for c in COLUMNS) + "\n")
        for r in rows:
            cells = []
            for c in COLUMNS:
                v = r[c]
                if isinstance(v, bool):
                    cells.append("1" if v else "0")
                elif isinstance(v, float):
                    cells.append("%.10g" % v)
                else:
                    cells.append(str(v))
            f.write(",".join(cells) + "\n")


def cycle_branch(exe, workdir, info, env, ntst, hopf_label, eq_solutions, par_index=1, ds=0.0005, dsmax=0.01,
                 nmx=1500, npr=5, uzr=None, uzstop=None, stop=None, epss=1e-8):
    extra = {"STOP": list(stop)} if stop else {}
    consts = constants(IPS=2, IRS=hopf_label, ICP=[par_index, 11, 12, 13], NTST=ntst, NMX=nmx, NPR=npr, DS=ds,
                       DSMAX=dsmax, UZR=uzr or {}, UZSTOP=uzstop if uzstop is not None else {par_index: [0.0, 0.5]},
                       EPSS=epss, **extra)
    out, elapsed = run_auto(exe, workdir, consts, restart=eq_solutions, env=env)
    branch = read_branch(os.path.join(workdir, "fort.7"))
    sols = read_solutions(os.path.join(workdir, "fort.8"))
    mults = read_multipliers(os.path.join(workdir, "fort.9"))
    by_label = {r["lab"]: r for r in branch if r["lab"] > 0}
    rows = [cycle_row(s, info, by_label.get(s["lab"]), mults, par_index) for s in sols]
    return rows, branch, out, elapsed


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--auto-exe", required=True)
    ap.add_argument("--info-exe", required=True)
    ap.add_argument("--auto-dir", default="/usr/lib/auto-07p", help="(recorded in the summary)")
    ap.add_argument("--out", required=True, help="CSV of the cycle branch; the summary goes to the same name .json")
    ap.add_argument("--case", choices=["reference", "undamped"], default="reference")
    ap.add_argument("--mu", type=float, default=None, help="static friction (default: nominal adhesion limit)")
    ap.add_argument("--kappa", type=float, default=2.0)
    ap.add_argument("--parameter", choices=sorted(PARAMETERS), default="zeta_a", help="the continuation parameter")
    ap.add_argument("--start", type=float, default=None,
                    help="the parameter at the equilibria's start (default: the case's, 0.1 or 0 undamped)")
    ap.add_argument("--ntst", type=int, default=200)
    ap.add_argument("--mesh-check", action="store_true", help="also run with NTST/2 and report the differences")
    ap.add_argument("--max-mesh-difference", type=float, default=None,
                    help="with --mesh-check: fail when a relative difference exceeds this")
    ap.add_argument("--epss", type=float, default=1e-8,
                    help="AUTO's EPSS: the tolerance of its special points (HB, LP) on both runs")
    ap.add_argument("--stop", nargs="+", default=None, metavar="LABEL",
                    help="AUTO's STOP for the cycles, e.g. LP1: end the branch at its first fold of cycles")
    ap.add_argument("--keep", default=None, help="work in this directory and keep AUTO's files")
    a = ap.parse_args()

    undamped = 1 if a.case == "undamped" else 0
    mu = a.mu if a.mu is not None else (0.25 if undamped else 0.0)
    pi = PARAMETERS[a.parameter]
    name = a.parameter
    t_start = time.monotonic()
    info = json.loads(subprocess.run([a.info_exe, str(undamped), repr(mu), repr(a.kappa)], check=True,
                                     stdout=subprocess.PIPE, text=True).stdout)
    start = a.start if a.start is not None else info["par"][pi - 1]
    env = dict(os.environ, OMP_NUM_THREADS="1", WHEELSET_AUTO_UNDAMPED=str(undamped), WHEELSET_AUTO_MU=repr(mu),
               WHEELSET_AUTO_KAPPA=repr(a.kappa))
    env["WHEELSET_AUTO_" + name.upper()] = repr(start)
    workdir = a.keep or tempfile.mkdtemp(prefix="auto07p_drive_")
    os.makedirs(workdir, exist_ok=True)
    os.makedirs(os.path.dirname(os.path.abspath(a.out)), exist_ok=True)
    summary = {"case": a.case, "parameter": name, "start": start, "auto_dir": a.auto_dir, "ntst": a.ntst, "ncol": 4,
               "epsl": 1e-10, "epsu": 1e-10, "epss": a.epss, "info": info}
    summary_path = os.path.splitext(a.out)[0] + ".json"
    try:
        # 1. Equilibria in the parameter: down from a positive start, up from 0.
        _, t_eq = run_auto(a.auto_exe, workdir, constants(ICP=[pi], NTST=a.ntst, DS=-0.001 if start > 0 else 0.001,
                                                          EPSS=a.epss, UZSTOP={pi: [0.0, 0.5]}), env=env)
        eq_sols = read_solutions(os.path.join(workdir, "fort.8"))
        eq_branch = read_branch(os.path.join(workdir, "fort.7"))
        stable_counts = read_stable_counts(os.path.join(workdir, "fort.9"))
        for ext in ("7", "8", "9"):
            shutil.copy(os.path.join(workdir, "fort." + ext), os.path.join(workdir, "eq." + ext))
        hopf = [s for s in eq_sols if s["ty"] == 3]
        summary["equilibria_seconds"] = t_eq
        summary["equilibrium_points"] = [{name: s["par"][pi - 1], "type": TYPE_NAMES.get(s["ty"], str(s["ty"])),
                                          "label": s["lab"]} for s in eq_sols]
        if not hopf:
            print("run_auto_drive: no Hopf point on the equilibria from %s = %g" % (name, start))
            summary["hopf"] = []
            with open(summary_path, "w") as f:
                json.dump(summary, f, indent=1)
            return 1
        summary["hopf"] = []
        for s in hopf:
            # The critical pair's unstable side: the neighbouring point with fewer stable eigenvalues.
            pt = next(abs(r["pt"]) for r in eq_branch if r["lab"] == s["lab"])
            before, after = stable_counts.get(pt - 1), stable_counts.get(pt + 1)
            pts = {abs(r["pt"]): r["values"][0] for r in eq_branch}
            side = None
            if before is not None and after is not None and before != after and pt - 1 in pts:
                fewer_before = before < after
                before_lower = pts[pt - 1] < s["par"][pi - 1]
                side = "below" if fewer_before == before_lower else "above"
            summary["hopf"].append({name: s["par"][pi - 1], "period_s": s["par"][10],
                                    "frequency_hz": 1.0 / s["par"][10] if s["par"][10] else None, "label": s["lab"],
                                    "critical_pair_unstable": side})
        for h in summary["hopf"]:
            print("HB: %s = %.10g, frequency %.8g Hz (AUTO label %d); the critical pair is unstable %s it" %
                  (name, h[name], h["frequency_hz"], h["label"], h["critical_pair_unstable"]))

        # 2. Cycles from the first Hopf point.
        h = hopf[0]
        hopf_value = h["par"][pi - 1]
        uzr = {pi: user_points(hopf_value)}
        rows, branch, _, t_cyc = cycle_branch(a.auto_exe, workdir, info, env, a.ntst, h["lab"],
                                              os.path.join(workdir, "eq.8"), par_index=pi, uzr=uzr, stop=a.stop,
                                              epss=a.epss)
        for ext in ("7", "8", "9"):
            shutil.copy(os.path.join(workdir, "fort." + ext), os.path.join(workdir, "cyc." + ext))
        hb_row = {"p": hopf_value, "period_s": h["par"][10], "traction_amplitude_n": 0.0,
                  "rebound_amplitude_m": 0.0, "stable": "", "label": "HB", "auto_type": "HB",
                  "auto_label": h["lab"], "frequency_hz": 1.0 / h["par"][10], "twist_amplitude_rad": 0.0,
                  "max_nontrivial_multiplier_abs": float("nan")}
        # AUTO's first stored cycle is the Hopf point itself (amplitude 0): the HB row replaces it.
        rows = [hb_row] + [r for r in rows if r["traction_amplitude_n"] > 0]
        write_csv(a.out, rows, name)
        summary["cycles_seconds"] = t_cyc
        summary["special_points"] = [dict(r, **{name: r["p"]}) for r in rows if r["label"] in ("LP", "PD", "TR", "BP")]
        first = rows[1] if len(rows) > 1 else None
        if first:
            below = first["p"] < hopf_value
            summary["branch_direction"] = "decreasing " + name if below else "increasing " + name
            summary["first_cycles_stable"] = first["stable"]
            side = summary["hopf"][0]["critical_pair_unstable"]
            summary["criticality"] = ("undetermined" if side is None else
                                      "supercritical (l1 < 0)" if (side == "below") == below else "subcritical (l1 > 0)")
        summary["rows"] = len(rows)

        mesh_ok = True
        if a.mesh_check:
            coarse, _, _, t_c = cycle_branch(a.auto_exe, workdir, info, env, a.ntst // 2, h["lab"],
                                             os.path.join(workdir, "eq.8"), par_index=pi, uzr=uzr, stop=a.stop,
                                             epss=a.epss)
            fine_uz = {round(r["p"], 9): r for r in rows if r["auto_type"] == "UZ"}
            diffs = []
            for r in coarse:
                f = fine_uz.get(round(r["p"], 9))
                if f is None or r["auto_type"] != "UZ":
                    continue
                diffs.append({name: r["p"], "period_rel": abs(r["period_s"] / f["period_s"] - 1),
                              "traction_rel": abs(r["traction_amplitude_n"] / f["traction_amplitude_n"] - 1),
                              "rebound_rel": abs(r["rebound_amplitude_m"] / f["rebound_amplitude_m"] - 1)})
            # The special points (LP, PD, TR, BP) in their order along the branch: the parameter too.
            fine_special = [r for r in rows if r["label"] in ("LP", "PD", "TR", "BP")]
            coarse_special = [r for r in coarse if r["label"] in ("LP", "PD", "TR", "BP")]
            for f, r in zip(fine_special, coarse_special):
                if f["label"] != r["label"]:
                    break
                diffs.append({name: r["p"], "label": r["label"], "parameter_rel": abs(r["p"] / f["p"] - 1),
                              "period_rel": abs(r["period_s"] / f["period_s"] - 1),
                              "traction_rel": abs(r["traction_amplitude_n"] / f["traction_amplitude_n"] - 1),
                              "rebound_rel": abs(r["rebound_amplitude_m"] / f["rebound_amplitude_m"] - 1)})
                print("mesh check %s: NTST %d against %d, relative differences %s %.3g, period %.3g, traction %.3g" %
                      (r["label"], a.ntst // 2, a.ntst, name, diffs[-1]["parameter_rel"], diffs[-1]["period_rel"],
                       diffs[-1]["traction_rel"]))
            summary["mesh_check"] = {"ntst_coarse": a.ntst // 2, "seconds": t_c, "points": diffs}
            worst = max((max(d.get("parameter_rel", 0.0), d["period_rel"], d["traction_rel"], d["rebound_rel"])
                         for d in diffs), default=None)
            print("mesh check: NTST %d against %d, largest relative difference %s at %d user and special points" %
                  (a.ntst // 2, a.ntst, "%.3g" % worst if worst is not None else "n/a", len(diffs)))
            if a.max_mesh_difference is not None and (worst is None or worst > a.max_mesh_difference):
                print("run_auto_drive: the mesh check exceeds %g" % a.max_mesh_difference)
                mesh_ok = False
        summary["total_seconds"] = time.monotonic() - t_start
        with open(summary_path, "w") as f:
            json.dump(summary, f, indent=1, default=str)

        print("cycles: %d rows, AUTO %.2f s + %.2f s (total %.2f s); %s" %
              (len(rows), t_eq, t_cyc, summary["total_seconds"], a.out))
        for r in summary["special_points"]:
            print("%s: %s = %.10g, period %.10g s, traction amplitude %.8g N" %
                  (r["label"], name, r[name], r["period_s"], r["traction_amplitude_n"]))
        print("criticality:", summary.get("criticality"))
        ok = len(rows) >= 3 and all(r["period_s"] > 0 and math.isfinite(r["traction_amplitude_n"]) for r in rows)
        return 0 if ok and mesh_ok else 1
    finally:
        if not a.keep:
            shutil.rmtree(workdir, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
