#!/usr/bin/python3
"""Plots the service's results to PNG: receptances, FRFs, spectra, contact forces, the traction
force in the time domain, creep curves, the converter-fed motor's torque-speed family, the drive's
Campbell diagram and a start-up on the converter, a Hopf diagram, a bifurcation diagram (limit
cycles by continuation), a design study and an optimisation.

    clients/python/wheelset_plots.py --local --all --out-dir plots
    clients/python/wheelset_plots.py --server 127.0.0.1:50051 receptance creep --pads elastic
    clients/python/wheelset_plots.py --from-dir out --out-dir out/plots     # the main job's files
    clients/python/wheelset_plots.py --from-dir out --out-dir out bifurcation  # `wheelset bifurcation`'s

--from-dir draws every figure from the CSV and JSON files scripts/main.sh wrote (main_job_plots.py:
the same method, speed, pads and duration as the files beside the PNGs; no server). Named
bifurcation, it draws `wheelset bifurcation --out-dir DIR`'s CSV files instead (and DIR/
bifurcation.json, the command's --json document, when saved there: titles and Hopf notes).

Each plot is a function fetch(client, out_dir, settings) -> {"paths": [...], "data": {...}}
(PLOTS); the test calls them with --quick settings.
"""
import argparse
import json
import os
import sys
from dataclasses import dataclass, field

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import main_job_plots  # noqa: E402

try:  # the server modes need the generated stubs; --from-dir does not
    from wheelset_client import Client, ServerError, local_server  # noqa: E402
    from wheelset_client import bifurcation_plots, converter_plots, plots  # noqa: E402
except ImportError as _client_error:  # noqa: F841
    CLIENT_IMPORT_ERROR = _client_error
    ServerError = RuntimeError
else:
    CLIENT_IMPORT_ERROR = None


@dataclass
class Settings:
    quick: bool = False          # small grids and short runs (tests, a first look)
    pads: str = "rigid"          # pad preset of the one-case plots
    case: dict = field(default_factory=dict)  # AnalysisCase fields applied to every case

    def of(self, **fields):
        """The base case with `fields` (pads included unless given)."""
        return {"pads": self.pads, **self.case, **fields}

    def pick(self, full, quick):
        return quick if self.quick else full


def _path(out, name):
    return os.path.join(out, name + ".png")


def receptance(c, out, s):
    # Exact (every mode, hysteretic loss factor 2 zeta): the 1 kHz range holds more than two modes.
    points = s.pick(2000, 400)
    modes = c.analyse("modes", s.of(), modes=8)
    torsion, bending = (c.analyse("receptance", s.of(), model=m, method="exact", fmin=1, fmax=1000, points=points)
                        for m in ("torsion", "bending"))
    track = [c.analyse("track", s.of(pads=p), fmin=1, fmax=1000, points=points) for p in ("rigid", "elastic")]
    return {"paths": [plots.receptance(torsion, bending, _path(out, "receptance"), modes),
                      plots.track_receptance(track, _path(out, "track_receptance"))],
            "data": {"modes": modes, "torsion": torsion, "bending": bending, "track": track}}


def frf(c, out, s):
    reps = [c.analyse("frf", s.of(pads=p), fmin=0.5, fmax=700, points=s.pick(4000, 500)) for p in ("rigid", "elastic")]
    return {"paths": [plots.frf(reps, _path(out, "frf"))], "data": {"frf": reps}}


def spectra(c, out, s):
    reps = [c.analyse("spectra", s.of(pads=p)) for p in ("rigid", "elastic")]
    return {"paths": [plots.spectra(reps, _path(out, "spectra"))], "data": {"spectra": reps}}


def forces(c, out, s):
    # One whole period of the load lines (1/df): the series then averages to the static load.
    df = c.analyse("spectra", s.of()).summary["excitation"]["df_hz"]
    rep = c.analyse("forces", s.of(), duration=1 / df, sample_rate=4000)
    return {"paths": [plots.contact_forces(rep, _path(out, "contact_forces"))], "data": {"forces": rep}}


def traction(c, out, s):
    case = s.of(**s.pick({}, {"duration_s": 6, "transient_s": 2, "line_spacing_hz": 0.5}))
    job = c.wait(c.start_analysis("forced", case, method="time"))
    if job["state"] != "succeeded":
        raise ServerError("FAILED", f"forced job {job['job_id']}: {job['state']} {job['error_message']}")
    rep, linear = job["result"], c.analyse("forced", case)
    paths = [plots.drive_spectra(rep, linear, _path(out, "drive_spectra"))]
    if any(n.startswith("drive_history_") for n in rep.tables):
        paths.insert(0, plots.drive_history(rep, _path(out, "traction_history")))
    else:
        print(f"traction: the server's forced report has no drive_history table ({list(rep.tables)})", file=sys.stderr)
    return {"paths": paths, "data": {"forced": rep, "linear": linear}}


def creep(c, out, s):
    reps = [c.analyse("creep", s.of(rail_condition=r)) for r in ("dry", "wet")]
    return {"paths": [plots.creep_curve(reps, _path(out, "creep_curve"))], "data": {"creep": reps}}


def motor(c, out, s):
    # Fig. 47's supply frequencies and the nominal one (the analysis's default); the case's motor
    # (--case '{"motor": "circuit", "stator_resistance_ratio": 0.2}' shows the low-f1 fall).
    rep = c.analyse("motor", s.of(), points=s.pick(301, 101))
    return {"paths": [plots.motor_torque_speed(rep, _path(out, "motor_torque_speed"))], "data": {"motor": rep}}


# The converter plots' rail: wet at mu_s 0.30 (the adhesion limit then binds over part of the
# traction characteristic), unless --case gives the rail.
CONVERTER_RAIL = {"rail_condition": "wet", "static_friction": 0.30}


def campbell(c, out, s):
    # From 1.1 m/s (the creep model's lowest speed is 1 m/s) to 120 km/h: the low-speed crossings too.
    rep = c.analyse("campbell", {**CONVERTER_RAIL, **s.of()}, speeds=s.pick("1.1:33.34:400", "1.1:33.34:80"))
    return {"paths": [converter_plots.campbell_diagram(rep, _path(out, "campbell"))], "data": {"campbell": rep}}


def start_up(c, out, s):
    # A starting torque of 1.4 C_n on the wet rail: above the adhesion limit at low speed, with the
    # anti-slip control and without it (the wheels spin). --quick: to 20 km/h.
    overrides = {**s.case.get("overrides", {}), "control.start_torque_ratio": 1.4}
    case = {**CONVERTER_RAIL, **s.of(), "overrides": overrides}
    to_speed = s.pick(70 / 3.6, 20 / 3.6)
    paths, data = [], {}
    for anti_slip in ("on", "off"):
        job = c.wait(c.start_analysis("start-up", case, to_speed=to_speed, anti_slip=anti_slip,
                                      output_rate=s.pick(500, 200)))
        if job["state"] != "succeeded":
            raise ServerError("FAILED", f"start-up job {job['job_id']}: {job['state']} {job['error_message']}")
        name = "start_up" if anti_slip == "on" else "start_up_no_anti_slip"
        paths.append(converter_plots.start_up_history(job["result"], _path(out, name)))
        data[name] = job["result"]
    return {"paths": paths, "data": data}


def hopf(c, out, s):
    degrees = s.pick("0,0.005,0.01,0.015,0.02,0.03,0.05", "0,0.01,0.02,0.03")
    job = c.wait(c.start_analysis("hopf", s.of(), parameter="coupling", degrees=degrees))
    if job["state"] != "succeeded":
        raise ServerError("FAILED", f"hopf job {job['job_id']}: {job['state']} {job['error_message']}")
    return {"paths": [plots.hopf(job["result"], _path(out, "hopf_coupling"))], "data": {"hopf": job["result"]}}


def bifurcation(c, out, s):
    # `wheelset hopf`'s regime: 2 x the adhesion-limit creepage at the reference case's mu_s (the
    # adhesion limit carries the nominal torque: the static_friction the case's evaluation uses),
    # continued in the coupling damping degree from 0.05 down to 0: the Hopf point (the sweep's
    # 0.012) and the cycles born there. --quick: fewer points, a coarser shooting.
    mu = s.case.get("static_friction") or c.evaluate(["static_friction"], s.of(operating_point="adhesion-limit"))["static_friction"]
    case = {**s.of(), "operating_point": "creepage-ratio", "creepage_ratio": 2.0, "static_friction": mu}
    case.pop("speed_m_s", None)
    options = dict(parameter="coupling_damping_degree", to=0, points=s.pick(400, 40), steps_per_period=s.pick(400, 200))
    options["from"] = 0.05
    job = c.wait(c.start_analysis("bifurcation", case, **options))
    if job["state"] != "succeeded":
        raise ServerError("FAILED", f"bifurcation job {job['job_id']}: {job['state']} {job['error_message']}")
    rep = job["result"]
    paths = [bifurcation_plots.bifurcation_diagram(rep, _path(out, "bifurcation"))]
    if "bifurcation_hopf_curve" in rep.tables:
        paths.append(bifurcation_plots.two_parameter_diagram(rep, _path(out, "bifurcation_two_parameter")))
    return {"paths": paths, "data": {"bifurcation": rep}}


def study(c, out, s):
    variables = [{"name": "guidance_stiffness_n_m", "lower": 5e6, "upper": 4e7, "levels": s.pick(8, 3)}]
    if not s.quick:
        variables.append({"name": "guidance_damping_degree", "lower": 0.05, "upper": 0.25, "levels": 3})
    outputs = ["traction_force_rms_n"]
    job = c.wait(c.start_job("study", base_case=s.of(**s.pick({}, {"line_spacing_hz": 0.5})),
                             variables=variables, outputs=outputs))
    units = {k: v["unit"] for k, v in c.model_info()["outputs"].items()}
    return {"paths": [plots.study(job["result"], _path(out, "study"), units)], "data": {"study": job["result"]}}


def optimisation(c, out, s):
    # The reference problem (k_y, coupling damping, crown position; the traction RMS with rigid
    # and elastic pads at the adhesion limit, the margin on the descending branch and the static
    # guidance deflection as constraints), without the time-domain re-check; --quick: on 0.5 Hz
    # lines (it converges in about 15 iterations, 1 s).
    changes = {**s.case, **s.pick({}, {"line_spacing_hz": 0.5})}
    events = []
    job = c.wait(c.start_job("optimisation", reference_case_changes=changes, time_recheck=False,
                             max_iterations=30), on_event=events.append)
    objective = "traction_force_rms_n"
    unit = c.model_info()["outputs"][objective]["unit"]
    text = "reference problem: rigid and elastic pads, adhesion limit" + "".join(f", {k} = {v}" for k, v in changes.items())
    path = plots.optimisation_history(events, job["result"], _path(out, "optimisation_history"), objective, unit, text)
    return {"paths": [path], "data": {"events": events, "result": job["result"]}}


PLOTS = {"receptance": receptance, "frf": frf, "spectra": spectra, "forces": forces, "traction": traction,
         "creep": creep, "motor": motor, "campbell": campbell, "start-up": start_up, "hopf": hopf, "bifurcation": bifurcation,
         "study": study,
         "optimisation": optimisation}


def _bifurcation_files(directory, out_dir):
    # Imported here: the drawing module needs no stubs, but the package's client names do.
    from wheelset_client import bifurcation_plots as bp
    return bp.from_dir(directory, out_dir)


# Figures drawn from one CLI command's files (--from-dir DIR NAME): `wheelset bifurcation --out-dir
# DIR` (and its --json document saved as DIR/bifurcation.json, for the titles and the Hopf notes).
FILE_FIGURES = {"bifurcation": _bifurcation_files}


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter,
                                epilog="plots: " + ", ".join(PLOTS) + ". WHEELSET_PROTO_PYTHON: the generated "
                                       "stubs (default <repo>/build/proto/python); WHEELSET_SERVER: the binary "
                                       "--local starts (default <repo>/build/server/wheelset-server).")
    where = p.add_mutually_exclusive_group(required=True)
    where.add_argument("--server", metavar="HOST:PORT", help="a running wheelset-server")
    where.add_argument("--local", action="store_true",
                       help="start a server of its own (free loopback port, temporary store)")
    where.add_argument("--from-dir", metavar="DIR",
                       help="draw the main job's files in DIR (scripts/main.sh's out/): "
                            + ", ".join(main_job_plots.FIGURES) + "; PLOT names a subset")
    p.add_argument("--token-file", metavar="FILE",
                   help="a file whose first line is your token (default $WHEELSET_TOKEN_FILE)")
    p.add_argument("--tls-ca", metavar="FILE", help="connect over TLS, trusting the CA certificates (PEM) of FILE")
    p.add_argument("--tls-cert", metavar="FILE", help="this client's certificate (PEM), for mutual TLS; with --tls-key")
    p.add_argument("--tls-key", metavar="FILE", help="its private key (PEM)")
    p.add_argument("--tls-server-name", metavar="NAME", help="the name the server's certificate must carry")
    p.add_argument("--out-dir", metavar="DIR",
                   help="where the PNGs go (default: next to the files of --from-dir DIR, else .)")
    p.add_argument("--pads", choices=("rigid", "elastic"), default="rigid", help="pad preset of the one-case plots")
    p.add_argument("--case", default="{}", metavar="JSON",
                   help='AnalysisCase fields for every case, e.g. \'{"wear": "worn"}\'')
    p.add_argument("--quick", action="store_true", help="small grids and short runs")
    p.add_argument("--all", action="store_true", help="every plot")
    p.add_argument("plots", nargs="*", metavar="PLOT", help="plots to write (see below)")
    a = p.parse_args(argv)
    a.out_dir = a.out_dir or a.from_dir or "."
    if a.from_dir:
        unknown = [n for n in a.plots if n not in main_job_plots.FIGURES and n not in FILE_FIGURES]
        if unknown:
            p.error(f"unknown figure {unknown[0]!r} (one of {', '.join([*main_job_plots.FIGURES, *FILE_FIGURES])})")
        paths, failed = [], 0
        for name in (n for n in a.plots if n in FILE_FIGURES):  # a CLI command's files, not the main job's
            try:
                paths += FILE_FIGURES[name](a.from_dir, a.out_dir)
            except (KeyError, ValueError, IndexError, OSError) as e:
                print(f"wheelset_plots: {name}: {type(e).__name__}: {e}", file=sys.stderr)
                failed += 1
        main = [n for n in a.plots if n not in FILE_FIGURES]
        if main or not a.plots:
            more, failed_main = main_job_plots.write_all(a.from_dir, a.out_dir, main or None)
            paths, failed = paths + more, failed + failed_main
        for path in paths:
            print(path, flush=True)
        return 1 if failed else 0
    if CLIENT_IMPORT_ERROR is not None:
        p.error(f"the server modes need the client: {CLIENT_IMPORT_ERROR}")
    if not a.all and not a.plots:
        p.error("name the plots or give --all")
    unknown = [n for n in a.plots if n not in PLOTS]
    if unknown:
        p.error(f"unknown plot {unknown[0]!r} (one of {', '.join(PLOTS)})")
    try:
        settings = Settings(a.quick, a.pads, json.loads(a.case))
    except json.JSONDecodeError as e:
        p.error(f"--case: {e}")
    os.makedirs(a.out_dir, exist_ok=True)

    def run(client):
        failed = 0
        for name in list(PLOTS) if a.all else a.plots:
            try:
                for path in PLOTS[name](client, a.out_dir, settings)["paths"]:
                    print(path, flush=True)
            except (ServerError, ValueError) as e:  # the other plots go on
                print(f"wheelset_plots: {name}: {e}", file=sys.stderr)
                failed += 1
        return 1 if failed else 0

    if a.local:
        with local_server() as srv:  # its own store has no users: open
            return run(srv.client)
    try:
        client = Client(a.server, token_file=a.token_file, tls_ca=a.tls_ca, tls_cert=a.tls_cert, tls_key=a.tls_key,
                        tls_server_name=a.tls_server_name)
    except (OSError, ValueError) as e:
        p.error(f"--token-file or --tls-*: {e}")
    with client:
        return run(client)


if __name__ == "__main__":
    sys.exit(main())
