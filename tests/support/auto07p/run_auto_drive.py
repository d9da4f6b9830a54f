#!/usr/bin/env python3
"""AUTO-07p on the drive model: the independent check of the continuation library.

Runs the AUTO executable built from drive.c (AUTO's objects + our equations + the drive model's
right-hand side behind drive_rhs_shim.cpp) non-interactively in a temporary directory, as AUTO's
own driver would (constants in fort.2, restart solutions in fort.3; branches in fort.7,
solutions in fort.8, diagnostics in fort.9):

  1. equilibria of the case's stationary regime in PAR(1) = zeta_a from the start value (0.1,
     stable) down to 0: AUTO's Hopf points (HB), with their frequency from the period AUTO starts
     the cycles with;
  2. the periodic orbits from the first HB (IPS=2): period, amplitudes, stability (Floquet
     multipliers, fort.9) and AUTO's special points (LP: fold of cycles, PD, TR) along the branch,
     with user points (UZ) at round values of zeta_a for comparisons.

Amplitudes are half peak-to-peak over AUTO's piecewise-polynomial solution (its NCOL + 1 stored
points per mesh interval, Lagrange-interpolated on a fine grid): traction T = 2 k_y x + 2 c_y x'
(c_y = zeta_y sqrt(2 k_y m_w)), rebound x, twist u. Writes the cycle branch as CSV
(zeta_a, period_s, traction_amplitude_n, rebound_amplitude_m, stable, label, ...) and a JSON
summary beside it (the Hopf point, the special points, the run time).

Usage: run_auto_drive.py --auto-exe EXE --info-exe EXE --out CSV [--case reference|undamped]
       [--mu MU] [--kappa K] [--ntst N] [--mesh-check [--max-mesh-difference D]] [--keep DIR]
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
# Round values of zeta_a where AUTO stores a solution (UZR) for comparisons.
USER_POINTS = [0.012, 0.0115, 0.011, 0.0105, 0.01, 0.009, 0.008, 0.007, 0.006, 0.005, 0.004, 0.003, 0.002, 0.001]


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


def read_multipliers(path):
    """fort.9: Floquet multipliers per (branch, |point|), in AUTO's order (the trivial 1 included)."""
    out = {}
    pat = re.compile(r"^\s*(-?\d+)\s+(-?\d+)\s+Multiplier\s+\d+\s+(\S+)\s+(\S+)\s+Abs\. Val\.\s+(\S+)")
    with open(path) as f:
        for line in f:
            m = pat.match(line)
            if m:
                key = (abs(int(m.group(1))), abs(int(m.group(2))))
                out.setdefault(key, []).append(complex(number(m.group(3)), number(m.group(4))))
    # A point's multipliers may be printed more than once (steps retried): keep the last 9.
    return {k: v[-STATES:] for k, v in out.items()}


def lagrange_extrema(t, values, ncol, sub=16):
    """Max and min of AUTO's piecewise polynomial (degree ncol per mesh interval, ncol + 1 points)."""
    vmax, vmin = -math.inf, math.inf
    s = np.linspace(0.0, 1.0, sub * ncol + 1)
    nodes = np.linspace(0.0, 1.0, ncol + 1)
    # Lagrange basis on the nodes, evaluated at s: weights[i, j] = l_j(s_i).
    w = np.ones((len(s), ncol + 1))
    for j in range(ncol + 1):
        for m in range(ncol + 1):
            if m != j:
                w[:, j] *= (s - nodes[m]) / (nodes[j] - nodes[m])
    n_int = (len(t) - 1) // ncol
    for k in range(n_int):
        seg = values[k * ncol:k * ncol + ncol + 1]
        v = w @ seg
        vmax = max(vmax, float(v.max()))
        vmin = min(vmin, float(v.min()))
    return vmax, vmin


def cycle_row(sol, info, branch_row, multipliers):
    par = sol["par"]
    y0 = np.array(info["equilibrium"])
    scale = np.array(info["scale"])
    y = y0 + sol["u"] * scale
    k_y = info["guidance_stiffness_n_m"]
    c_y = par[1] * math.sqrt(2 * k_y * info["wheelset_mass_kg"])
    traction = 2 * k_y * y[:, 7] + 2 * c_y * y[:, 8]

    def amp(v):
        hi, lo = lagrange_extrema(sol["t"], v, sol["ncol"])
        return 0.5 * (hi - lo)

    mult = multipliers.get((abs(sol["br"]), abs(sol["pt"])), [])
    # The non-trivial multipliers: all but the one nearest 1.
    nontrivial = sorted(mult, key=lambda z: abs(z - 1))[1:] if mult else []
    stable = branch_row["pt"] < 0 if branch_row else (max(abs(z) for z in nontrivial) < 1 if nontrivial else None)
    label = TYPE_NAMES.get(sol["ty"], str(sol["ty"]))
    return {
        "zeta_a": par[0],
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


COLUMNS = ["zeta_a", "period_s", "traction_amplitude_n", "rebound_amplitude_m", "stable", "label", "auto_type",
           "auto_label", "frequency_hz", "twist_amplitude_rad", "max_nontrivial_multiplier_abs"]


def write_csv(path, rows):
    with open(path, "w") as f:
        f.write(",".join(COLUMNS) + "\n")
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
                 nmx=400, npr=5, uzr=None, uzstop=None):
    consts = constants(IPS=2, IRS=hopf_label, ICP=[par_index, 11, 12, 13], NTST=ntst, NMX=nmx, NPR=npr, DS=ds,
                       DSMAX=dsmax, UZR=uzr if uzr is not None else {1: USER_POINTS},
                       UZSTOP=uzstop if uzstop is not None else {1: [0.0, 0.5]})
    out, elapsed = run_auto(exe, workdir, consts, restart=eq_solutions, env=env)
    branch = read_branch(os.path.join(workdir, "fort.7"))
    sols = read_solutions(os.path.join(workdir, "fort.8"))
    mults = read_multipliers(os.path.join(workdir, "fort.9"))
    by_label = {r["lab"]: r for r in branch if r["lab"] > 0}
    rows = [cycle_row(s, info, by_label.get(s["lab"]), mults) for s in sols]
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
    ap.add_argument("--zeta-start", type=float, default=0.1, help="zeta_a of the equilibria's start")
    ap.add_argument("--ntst", type=int, default=200)
    ap.add_argument("--mesh-check", action="store_true", help="also run with NTST/2 and report the differences")
    ap.add_argument("--max-mesh-difference", type=float, default=None,
                    help="with --mesh-check: fail when a relative difference exceeds this")
    ap.add_argument("--keep", default=None, help="work in this directory and keep AUTO's files")
    a = ap.parse_args()

    undamped = 1 if a.case == "undamped" else 0
    mu = a.mu if a.mu is not None else (0.25 if undamped else 0.0)
    t_start = time.monotonic()
    info = json.loads(subprocess.run([a.info_exe, str(undamped), repr(mu), repr(a.kappa)], check=True,
                                     stdout=subprocess.PIPE, text=True).stdout)
    env = dict(os.environ, OMP_NUM_THREADS="1", WHEELSET_AUTO_UNDAMPED=str(undamped), WHEELSET_AUTO_MU=repr(mu),
               WHEELSET_AUTO_KAPPA=repr(a.kappa), WHEELSET_AUTO_ZETA_A=repr(a.zeta_start))
    workdir = a.keep or tempfile.mkdtemp(prefix="auto07p_drive_")
    os.makedirs(workdir, exist_ok=True)
    os.makedirs(os.path.dirname(os.path.abspath(a.out)), exist_ok=True)
    summary = {"case": a.case, "auto_dir": a.auto_dir, "ntst": a.ntst, "ncol": 4, "epsl": 1e-10, "epsu": 1e-10,
               "epss": 1e-8, "info": info}
    try:
        # 1. Equilibria in zeta_a, downward from the start.
        _, t_eq = run_auto(a.auto_exe, workdir, constants(NTST=a.ntst, DS=-0.001 if a.zeta_start > 0 else 0.001),
                           env=env)
        eq_branch = read_branch(os.path.join(workdir, "fort.7"))
        eq_sols = read_solutions(os.path.join(workdir, "fort.8"))
        shutil.copy(os.path.join(workdir, "fort.7"), os.path.join(workdir, "b.eq"))
        shutil.copy(os.path.join(workdir, "fort.8"), os.path.join(workdir, "s.eq"))
        shutil.copy(os.path.join(workdir, "fort.9"), os.path.join(workdir, "d.eq"))
        hopf = [s for s in eq_sols if s["ty"] == 3]
        summary["equilibria_seconds"] = t_eq
        summary["equilibrium_points"] = [{"zeta_a": s["par"][0], "type": TYPE_NAMES.get(s["ty"], str(s["ty"])),
                                          "label": s["lab"]} for s in eq_sols]
        if not hopf:
            print("run_auto_drive: no Hopf point on the equilibria from zeta_a = %g" % a.zeta_start)
            summary["hopf"] = []
            with open(os.path.splitext(a.out)[0] + ".json", "w") as f:
                json.dump(summary, f, indent=1)
            return 1
        summary["hopf"] = [{"zeta_a": s["par"][0], "period_s": s["par"][10],
                            "frequency_hz": 1.0 / s["par"][10] if s["par"][10] else None, "label": s["lab"]}
                           for s in hopf]
        for h in summary["hopf"]:
            print("HB: zeta_a = %.10g, frequency %.8g Hz (AUTO label %d)" % (h["zeta_a"], h["frequency_hz"], h["label"]))

        # 2. Cycles from the first Hopf point.
        h = hopf[0]
        rows, branch, _, t_cyc = cycle_branch(a.auto_exe, workdir, info, env, a.ntst, h["lab"],
                                              os.path.join(workdir, "s.eq"))
        for name in ("fort.7", "fort.8", "fort.9"):
            shutil.copy(os.path.join(workdir, name), os.path.join(workdir, name.replace("fort.", "cyc.")))
        hb_row = {"zeta_a": h["par"][0], "period_s": h["par"][10], "traction_amplitude_n": 0.0,
                  "rebound_amplitude_m": 0.0, "stable": None, "label": "HB", "auto_type": "HB",
                  "auto_label": h["lab"], "frequency_hz": 1.0 / h["par"][10], "twist_amplitude_rad": 0.0,
                  "max_nontrivial_multiplier_abs": float("nan")}
        # AUTO's first stored cycle is the Hopf point itself (amplitude 0): the HB row replaces it.
        rows = [hb_row] + [r for r in rows if r["traction_amplitude_n"] > 0]
        hb_row["stable"] = ""
        write_csv(a.out, rows)
        summary["cycles_seconds"] = t_cyc
        summary["special_points"] = [r for r in rows if r["label"] in ("LP", "PD", "TR", "BP")]
        # Direction of the branch: cycles below zeta_H (where the equilibrium is unstable) and
        # stable = supercritical (l1 < 0); above it and unstable = subcritical.
        first = rows[1] if len(rows) > 1 else None
        if first:
            below = first["zeta_a"] < h["par"][0]
            summary["branch_direction"] = "decreasing zeta_a" if below else "increasing zeta_a"
            summary["first_cycles_stable"] = first["stable"]
            summary["criticality"] = ("supercritical (l1 < 0)" if below and first["stable"] else
                                      "subcritical (l1 > 0)" if (not below) and not first["stable"] else
                                      "undetermined")
        summary["rows"] = len(rows)

        mesh_ok = True
        if a.mesh_check:
            coarse, _, _, t_c = cycle_branch(a.auto_exe, workdir, info, env, a.ntst // 2, h["lab"],
                                             os.path.join(workdir, "s.eq"))
            fine_uz = {round(r["zeta_a"], 12): r for r in rows if r["auto_type"] == "UZ"}
            diffs = []
            for r in coarse:
                f = fine_uz.get(round(r["zeta_a"], 12))
                if f is None or r["auto_type"] != "UZ":
                    continue
                diffs.append({"zeta_a": r["zeta_a"],
                              "period_rel": abs(r["period_s"] / f["period_s"] - 1),
                              "traction_rel": abs(r["traction_amplitude_n"] / f["traction_amplitude_n"] - 1),
                              "rebound_rel": abs(r["rebound_amplitude_m"] / f["rebound_amplitude_m"] - 1)})
            summary["mesh_check"] = {"ntst_coarse": a.ntst // 2, "seconds": t_c, "points": diffs}
            worst = max((max(d["period_rel"], d["traction_rel"], d["rebound_rel"]) for d in diffs), default=None)
            print("mesh check: NTST %d against %d, largest relative difference %s at %d user points" %
                  (a.ntst // 2, a.ntst, "%.3g" % worst if worst is not None else "n/a", len(diffs)))
            if a.max_mesh_difference is not None and (worst is None or worst > a.max_mesh_difference):
                print("run_auto_drive: the mesh check exceeds %g" % a.max_mesh_difference)
                mesh_ok = False
        summary["total_seconds"] = time.monotonic() - t_start
        with open(os.path.splitext(a.out)[0] + ".json", "w") as f:
            json.dump(summary, f, indent=1, default=str)

        print("cycles: %d rows, zeta_a %.6g .. %.6g, AUTO %.2f s + %.2f s (total %.2f s); %s" %
              (len(rows), min(r["zeta_a"] for r in rows), max(r["zeta_a"] for r in rows), t_eq, t_cyc,
               summary["total_seconds"], a.out))
        for r in summary["special_points"]:
            print("%s: zeta_a = %.10g, period %.10g s, traction amplitude %.8g N" %
                  (r["label"], r["zeta_a"], r["period_s"], r["traction_amplitude_n"]))
        print("criticality:", summary.get("criticality"))
        ok = len(rows) >= 3 and all(r["period_s"] > 0 and math.isfinite(r["traction_amplitude_n"]) for r in rows)
        return 0 if ok and mesh_ok else 1
    finally:
        if not a.keep:
            shutil.rmtree(workdir, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
