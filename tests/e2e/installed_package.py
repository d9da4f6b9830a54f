#!/usr/bin/python3
"""The Debian package (server/packaging/package.cmake): built once, its fields and contents, its
systemd unit, and installed on this machine with dpkg.

usage: installed_package.py build BUILD_DIR OUT_DIR   CPack's .deb of BUILD_DIR into OUT_DIR (the
                                                      fixture the other two use)
       installed_package.py fields OUT_DIR            dpkg-deb --info / --contents, the unit
                                                      (systemd-analyze verify and security), lintian
       installed_package.py dpkg OUT_DIR              as root: dpkg -i, the installed server started
                                                      by hand, then shared with TLS and users (issue
                                                      19's acceptance), dpkg -r and purge

Exit 77 (ctest's SKIP_RETURN_CODE) with the reason when a tool is missing or the machine is not one
to install on (not root, a wheelset package already installed). The steps are functions so that
further checks of the installed package (TLS, users) can be added to `installed()`.
"""
import glob
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import installed_checks  # noqa: E402
import tls_certs  # noqa: E402
from rpc_checks import check, failures, start_server, stop_server  # noqa: E402

SKIP = 77
PACKAGE = "wheelset"
UNIT = "/lib/systemd/system/wheelset-server.service"
CONFFILE = "/etc/wheelset/server.conf"
CPACK_TIMEOUT_S = 180.0   # strip and compress ~100 MB of programs
DPKG_TIMEOUT_S = 120.0    # dpkg -i / -r / -P, a wait for the dpkg lock included
TOOL_TIMEOUT_S = 120.0    # dpkg-deb, systemd-analyze, lintian
DPKG_LOCK_RETRY_S = 2.0   # another apt or dpkg run holds the lock: try again after this
SMOKE_TIMEOUT_S = 120.0   # the CI one-liner: one linearised forced response through the server
REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
# The unit's `systemd-analyze security` exposure (0 = fully sandboxed, 10 = not at all): 1.2 when
# written (README, Install and package); a change that loosens the sandbox beyond this fails.
MAX_EXPOSURE = 1.5
# What the package must hold (dpkg-deb --contents), beside the unit and the conffile.
CONTENTS = [
    "./usr/bin/wheelset", "./usr/bin/wheelset-server", "./usr/bin/wheelset-mpi-study",
    "./usr/libexec/wheelset/wheelset-job-worker", "./usr/libexec/wheelset/wheelset-optimise-worker",
    "./usr/libexec/wheelset/wheelset-health-probe",
    "./usr/lib/python3/dist-packages/wheelset_client/client.py",
    "./usr/lib/python3/dist-packages/wheelset_client/_generated/wheelset/v1/wheelset_pb2.py",
    "./usr/share/wheelset/data/lema_reference.csv", "./usr/share/wheelset/python/wheelset_plots.py",
    "./usr/share/doc/wheelset/copyright", "./usr/share/doc/wheelset/LICENSE", "./usr/share/doc/wheelset/NOTICE",
    "./usr/share/doc/wheelset/README.md", "./usr/share/man/man1/wheelset-server.1.gz",
    "./usr/share/lintian/overrides/wheelset", "." + UNIT, "." + CONFFILE,
]
# Paths a test install may leave behind when removal fails to clean up (compared before and after).
TRACES = ["/etc/wheelset", "/usr/libexec/wheelset", "/usr/share/wheelset", "/usr/share/doc/wheelset",
          "/usr/lib/python3/dist-packages/wheelset_client", "/var/lib/wheelset", "/var/lib/private/wheelset",
          "/usr/bin/wheelset*", UNIT, "/var/lib/systemd/deb-systemd-helper-enabled/*wheelset*",
          "/etc/systemd/system/*/wheelset-server.service"]


def run(args, timeout=TOOL_TIMEOUT_S, **kw):
    return subprocess.run(args, capture_output=True, text=True, timeout=timeout, **kw)


def skip(reason):
    print(f"SKIP: {reason}")
    sys.exit(SKIP)


def need(*tools):
    for tool in tools:
        if shutil.which(tool) is None:
            skip(f"{tool} is not installed (scripts/install_deps.sh installs it)")


def deb_path(out_dir):
    debs = sorted(glob.glob(os.path.join(out_dir, f"{PACKAGE}_*.deb")))
    if len(debs) != 1:
        sys.exit(f"expected one {PACKAGE}_*.deb in {out_dir} (the package.deb_build fixture), found {debs}")
    return debs[0]


# ---- build: the fixture ------------------------------------------------------------------------

def build(build_dir, out_dir):
    need("cpack", "dpkg-shlibdeps", "dpkg-deb")
    shutil.rmtree(out_dir, ignore_errors=True)
    os.makedirs(out_dir)
    p = run(["cpack", "--config", os.path.join(build_dir, "CPackConfig.cmake"), "-G", "DEB", "-B", out_dir],
            timeout=CPACK_TIMEOUT_S, cwd=build_dir)
    print(p.stdout[-2000:], p.stderr[-2000:])
    check(p.returncode == 0, f"cpack -G DEB: exit 0 ({p.returncode})")
    debs = glob.glob(os.path.join(out_dir, f"{PACKAGE}_*_*.deb"))
    check(len(debs) == 1, f"one {PACKAGE}_<version>_<arch>.deb ({debs})")
    shutil.rmtree(os.path.join(out_dir, "_CPack_Packages"), ignore_errors=True)  # the staging tree


# ---- fields: what the .deb says -----------------------------------------------------------------

def field(info, name):
    m = re.search(rf"^ {name}: (.*)$", info, re.M)
    return m.group(1).strip() if m else ""


def check_info(deb):
    info = run(["dpkg-deb", "--info", deb]).stdout
    version = field(info, "Version")
    check(os.path.basename(deb) == f"{PACKAGE}_{version}_{field(info, 'Architecture')}.deb",
          f"the file name is {PACKAGE}_<version>_<arch>.deb ({os.path.basename(deb)}, Version {version})")
    depends = field(info, "Depends")
    for dep in ("python3", "python3-grpcio", "python3-protobuf", "libgrpc++", "libprotobuf", "libsqlite3"):
        check(re.search(rf"(^|, ){re.escape(dep)}", depends) is not None,
              f"Depends names {dep} (shlibdeps and the client's): {depends[:300]}")
    check("python3-matplotlib" in field(info, "Recommends"), "Recommends python3-matplotlib")
    for name in ("Maintainer", "Description", "Section", "Priority", "Installed-Size"):
        check(field(info, name) != "", f"control field {name}: {field(info, name)[:80]}")
    conffiles = run(["dpkg-deb", "--info", deb, "conffiles"]).stdout.split()
    check(conffiles == [CONFFILE], f"conffiles: {CONFFILE} ({conffiles})")
    for script in ("postinst", "prerm", "postrm"):
        check(run(["dpkg-deb", "--info", deb, script]).returncode == 0, f"maintainer script {script}")
    return version


def check_contents(deb):
    listing = run(["dpkg-deb", "--contents", deb]).stdout.splitlines()
    paths = {line.split()[-1] if " -> " not in line else line.split()[-3] for line in listing if line}
    missing = [c for c in CONTENTS if c not in paths]
    check(not missing, f"dpkg-deb --contents: every expected path (missing: {missing})")
    stray = [p for p in paths if "__pycache__" in p or p.endswith(".pyc") or "/build/" in p]
    check(not stray, f"no byte code or build paths ({stray[:5]})")
    owners = {" ".join(line.split()[1:2]) for line in listing if line}
    check(owners == {"root/root"}, f"every file owned by root/root ({owners})")


def check_unit(deb):
    """systemd-analyze verify against the unit extracted with its ExecStart binary (a temporary
    root), and its exposure score."""
    root = tempfile.mkdtemp(prefix="wheelset-deb-root-")
    try:
        check(run(["dpkg-deb", "-x", deb, root]).returncode == 0, "dpkg-deb -x")
        unit = root + UNIT
        # The targets the unit orders itself after and is wanted by, from this machine's systemd.
        for target in glob.glob("/lib/systemd/system/*.target"):
            shutil.copy(target, os.path.dirname(unit))
        # --man=no: man(1) looks up Documentation=man:wheelset-server(1) on this machine, not in the
        # root (the installed test checks it).
        v = run(["systemd-analyze", "verify", f"--root={root}", "--man=no", UNIT])
        check(v.returncode == 0 and not v.stderr.strip(),
              f"systemd-analyze verify --root (exit {v.returncode}: {v.stderr.strip()[-500:]})")
        s = run(["systemd-analyze", "security", "--offline=true", unit])
        m = re.search(r"Overall exposure level for \S+: ([0-9.]+)", s.stdout)
        score = float(m.group(1)) if m else 99.0
        check(score <= MAX_EXPOSURE, f"systemd-analyze security: exposure {score} <= {MAX_EXPOSURE}")
    finally:
        shutil.rmtree(root, ignore_errors=True)


def check_lintian(deb):
    if shutil.which("lintian") is None:
        print("lintian is not installed (scripts/install_deps.sh installs it): lintian not run")
        return
    p = run(["lintian", "--fail-on", "error,warning", "--no-tag-display-limit", deb])
    check(p.returncode == 0, f"lintian: no error or warning beyond the overrides ({p.stdout.strip()[-1500:]})")


def fields(out_dir):
    need("dpkg-deb", "systemd-analyze")
    deb = deb_path(out_dir)
    check_info(deb)
    check_contents(deb)
    check_unit(deb)
    check_lintian(deb)


# ---- dpkg: installed on this machine -------------------------------------------------------------

def dpkg(*args):
    """dpkg with its arguments, retried while another apt or dpkg run holds its lock."""
    deadline = time.monotonic() + DPKG_TIMEOUT_S
    while True:
        p = run(["dpkg", *args], timeout=DPKG_TIMEOUT_S)
        if p.returncode == 0 or "lock" not in p.stderr or time.monotonic() > deadline:
            return p
        time.sleep(DPKG_LOCK_RETRY_S)


def installed_status():
    p = run(["dpkg-query", "-W", "-f=${Status}", PACKAGE])
    return p.stdout.strip() if p.returncode == 0 else ""


def traces():
    return sorted(p for pattern in TRACES for p in glob.glob(pattern))


def installed(work):
    """Checks of the installed package, the server started by hand against a temporary store with
    the conffile (its listen and store overridden on the command line)."""
    for path in ("/usr/bin/wheelset-server", "/usr/libexec/wheelset/wheelset-job-worker", CONFFILE, UNIT):
        check(os.path.exists(path), f"installed: {path}")
    v = run(["systemd-analyze", "verify", UNIT])
    check(v.returncode == 0 and not v.stderr.strip(), f"systemd-analyze verify {UNIT} ({v.stderr.strip()[-500:]})")
    installed_checks.check_versions("/usr/bin")
    installed_checks.check_python_import(None, "/usr/lib/python3/dist-packages/wheelset_client")
    installed_checks.check_local_server(None, "/usr/bin")
    installed_checks.check_running_server("/usr/bin", "/usr/libexec/wheelset/wheelset-health-probe", None,
                                          "/usr/libexec/wheelset", work, extra=["--config", CONFFILE])


def shared_server(work):
    """Issue 19's acceptance on the installed package: the installed server shared beyond loopback
    (0.0.0.0) with a TLS certificate and users in its store; the CI one-liner
    (scripts/ci_smoke.sh --server) passes with a submitter's token over TLS; a viewer's token cannot
    start a job; a plain-text connection is refused."""
    ca = tls_certs.CA(work, "acceptance-ca")
    cert, key = ca.issue("server", "localhost")
    store = os.path.join(work, "shared.sqlite")
    tokens = {}
    for user, role in (("sam", "submitter"), ("vera", "viewer")):
        tokens[role] = os.path.join(work, role + ".token")
        p = run(["/usr/bin/wheelset-server", "users", "add", user, "--role", role, "--store", store,
                 "--token-out", tokens[role]])
        check(p.returncode == 0 and "wst_" not in p.stdout,
              f"users add {user} --role {role} --token-out: exit 0, no token printed ({p.returncode}: {p.stderr[-300:]})")
    log = os.path.join(work, "shared.log")
    os.environ.pop("WHEELSET_WORKER_DIR", None)  # the installed workers, found by the server itself
    proc, port = start_server(["/usr/bin/wheelset-server", "--config", CONFFILE, "--listen", "0.0.0.0:0",
                               "--store", store, "--tls-cert", cert, "--tls-key", key], log,
                              installed_checks.STARTUP_TIMEOUT_S)
    address = f"127.0.0.1:{port}"
    try:
        # The CI one-liner with the installed `wheelset` (no build tree: WHEELSET_BUILD_DIR is empty).
        env = dict(os.environ, WHEELSET_BUILD_DIR=os.path.join(work, "no-build"))
        p = run([os.path.join(REPO, "scripts", "ci_smoke.sh"), "--server", address, "--tls-ca", ca.cert,
                 "--token-file", tokens["submitter"], "--out-dir", os.path.join(work, "smoke")],
                timeout=SMOKE_TIMEOUT_S, env=env, cwd=work)
        check(p.returncode == 0 and ": pass" in p.stdout,
              f"ci_smoke.sh --server over TLS with a submitter's token: pass ({p.returncode}: {p.stdout.strip()} "
              f"{p.stderr.strip()[-300:]})")
        tls = ["--server", address, "--tls-ca", ca.cert]
        study = ["job", "start", "study", "--variable", "guidance_stiffness_n_m=1e7:4e7:2", *tls]
        p = run(["/usr/bin/wheelset", *study, "--token-file", tokens["viewer"]], timeout=SMOKE_TIMEOUT_S)
        check(p.returncode == 2 and "'vera' (role viewer) may not call StartStudy" in p.stderr,
              f"a viewer's token cannot start a job: exit 2, naming the user, role and call ({p.returncode}: "
              f"{p.stderr.strip()[-300:]})")
        p = run(["/usr/bin/wheelset", *study, "--token-file", tokens["submitter"]], timeout=SMOKE_TIMEOUT_S)
        job_id = p.stdout.strip()
        check(p.returncode == 0 and job_id != "", f"the submitter starts a study job ({p.returncode}: {job_id} "
              f"{p.stderr.strip()[-300:]})")
        p = run(["/usr/bin/wheelset", "job", "list", *tls, "--token-file", tokens["viewer"]], timeout=SMOKE_TIMEOUT_S)
        check(p.returncode == 0 and job_id in p.stdout and "owner sam" in p.stdout,
              f"the viewer lists the jobs: the study, owned by sam ({p.returncode}: {p.stdout.strip()[-300:]})")
        p = run(["/usr/bin/wheelset", "job", "cancel", job_id, *tls, "--token-file", tokens["viewer"]],
                timeout=SMOKE_TIMEOUT_S)
        check(p.returncode == 2 and "may not call CancelJob" in p.stderr,
              f"nor cancel it ({p.returncode}: {p.stderr.strip()[-300:]})")
        p = run(["/usr/bin/wheelset", "receptance", "--model", "bending", "--points", "20", "--server", address,
                 "--token-file", tokens["submitter"]], timeout=SMOKE_TIMEOUT_S)
        check(p.returncode == 4, f"a plain-text connection is refused: exit 4 ({p.returncode}: {p.stderr.strip()[-300:]})")
    finally:
        stop_server(proc, installed_checks.SHUTDOWN_TIMEOUT_S)
    check(proc.returncode == 0, f"the shared server exits 0 on SIGTERM ({proc.returncode})")
    if failures:
        with open(log) as f:
            sys.stderr.write("the shared server's log (end):\n" + f.read()[-3000:])


def install_and_remove(out_dir):
    need("dpkg", "dpkg-query", "systemd-analyze")
    if os.geteuid() != 0:
        skip("dpkg -i needs root")
    if installed_status():
        skip(f"a {PACKAGE} package is on this machine ({installed_status()}): a test does not replace it")
    deb = deb_path(out_dir)
    before = traces()
    work = tempfile.mkdtemp(prefix="wheelset-dpkg-")
    try:
        p = dpkg("-i", deb)
        check(p.returncode == 0, f"dpkg -i {os.path.basename(deb)} ({p.stderr.strip()[-800:]})")
        if p.returncode == 0:
            installed(work)
            shared_server(work)
    finally:
        r = dpkg("-r", PACKAGE)
        check(r.returncode == 0 and "warning" not in r.stderr,
              f"dpkg -r {PACKAGE}: clean ({r.returncode}: {r.stderr.strip()[-500:]})")
        check(os.path.exists(CONFFILE) or p.returncode != 0, f"dpkg -r keeps the conffile {CONFFILE}")
        purge = dpkg("-P", PACKAGE)
        check(purge.returncode == 0, f"dpkg -P {PACKAGE} ({purge.stderr.strip()[-500:]})")
        left = [t for t in traces() if t not in before]
        check(not left and installed_status() in ("", "unknown ok not-installed"),
              f"the machine as found: nothing left ({left}, status '{installed_status()}')")
        shutil.rmtree(work, ignore_errors=True)


def main():
    started = time.monotonic()
    mode = sys.argv[1] if len(sys.argv) > 1 else ""
    if mode == "build" and len(sys.argv) == 4:
        build(sys.argv[2], sys.argv[3])
    elif mode == "fields" and len(sys.argv) == 3:
        fields(sys.argv[2])
    elif mode == "dpkg" and len(sys.argv) == 3:
        install_and_remove(sys.argv[2])
    else:
        sys.exit(__doc__)
    print(f"{len(failures)} failures ({time.monotonic() - started:.1f} s)")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
