#!/usr/bin/env python3
"""No foreign participant can crash a service. Two legs, one ctest each (foreign_client.cmake):

--leg client: the test makes its own venv with PyPI `cyclonedds==11.0.1` (the release whose TypeLookup
replies crashed libddsc 0.10.2, docs/security.md "Foreign participants and the type-lookup crash"), starts
the vehicle in lockstep (plant, autopilot, watchdog; secured with DIVE_KEYSTORE when given, else
DIVE_INSECURE=1), flies it to TARGET_M, then runs tests/security/foreign_client.py -- every dive topic read
and written, types written from the IDL -- for CLIENT_S and asserts:
  - every service process is still alive afterwards (the crash killed them within a second);
  - secured: the client (no credentials) matched none of our endpoints on any topic, and the vehicle did
    not move, the mode stayed NOMINAL and the plant applied only "l1";
  - insecure: the client matched and exchanged data (the services decode its samples and survive), and the
    plant refused its 1000-strength commands (plant_status.commands_foreign > 0).

--leg operator (secured only): an authenticated operator. The PyPI wheel's libddsc is built without DDS
Security, so this client is cyclonedds-python OPERATOR_PACKAGE built from its sdist against Debian's libddsc
0.10.2 (which has security) in its own venv (--venv; about 8 s of pip on this machine). It runs
tools/examples/operator_client.py with the keystore's operator enclave and asserts: it printed state and
status, the autopilot accepted its depth request, the vehicle went there, and every service is alive.

A leg whose venv cannot be built (no PyPI; for the operator also no Debian libddsc or no compiler) prints
"SKIPPED: <reason>" and exits 77 (ctest SKIP_RETURN_CODE); tools/ci-skips.py fails CI when that happened
although PyPI answered.

  foreign_client_test.py --leg client --bin-dir B --config C --venv DIR [--keystore K]
  foreign_client_test.py --leg operator --bin-dir B --config C --venv DIR --keystore K
"""
import json
import os
import subprocess
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools"))
from dive.harness import Vehicle, argument_parser  # noqa: E402

SKIP = 77
PACKAGE = "cyclonedds==11.0.1"
TARGET_M = 10.0
CLIENT_S = 5.0
DEPTH_BAND_M = 0.5  # the vehicle holds its target to centimetres; following the client's planes leaves this at once
CLIENT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "foreign_client.py")
OPERATOR_PACKAGE = "cyclonedds==0.10.2"  # the sdist of the binding that matches Debian's libddsc 0.10.2
OPERATOR_CLIENT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools", "examples",
                               "operator_client.py")
OPERATOR_TARGET_M = 12.0
DEBIAN_LIBDIR = "/usr/lib/x86_64-linux-gnu"  # Debian's multiarch libddsc.so; the sdist looks in <home>/lib


def make_venv(venv):
    py = os.path.join(venv, "bin", "python")
    if os.path.exists(py) and subprocess.run([py, "-c", "import cyclonedds"], capture_output=True).returncode == 0:
        return py
    r = subprocess.run([sys.executable, "-m", "venv", venv], capture_output=True, text=True)
    if r.returncode == 0:
        r = subprocess.run([py, "-m", "pip", "install", "--quiet", PACKAGE], capture_output=True, text=True,
                           timeout=600)
    if r.returncode != 0:
        skip(f"could not install {PACKAGE} into {venv}: {r.stderr.strip()[-800:]}")
    return py


def skip(reason):
    print(f"SKIPPED: {reason}")
    sys.exit(SKIP)


def make_operator_venv(venv):
    """A venv with cyclonedds-python built from its sdist against the system libddsc, or (None, reason).
    Its setup.py wants CYCLONEDDS_HOME/{include,bin,lib/libddsc.so}: a prefix of symlinks inside the venv
    (the built binding records <prefix>/lib/libddsc.so, so the prefix lives as long as the venv)."""
    py = os.path.join(venv, "bin", "python")
    probe = "import cyclonedds.__library__ as l, sys; sys.exit(0 if l.library_path.startswith(sys.argv[1]) else 1)"
    if os.path.exists(py) and subprocess.run([py, "-c", probe, venv], capture_output=True).returncode == 0:
        return py, None
    if not os.path.exists(os.path.join(DEBIAN_LIBDIR, "libddsc.so")):
        return None, f"no {DEBIAN_LIBDIR}/libddsc.so (Debian's cyclonedds-dev)"
    r = subprocess.run([sys.executable, "-m", "venv", "--clear", venv], capture_output=True, text=True)
    if r.returncode != 0:
        return None, f"python -m venv: {r.stderr.strip()[-400:]}"
    home = os.path.join(venv, "cyclonedds-home")
    os.makedirs(home, exist_ok=True)
    for name, target in (("include", "/usr/include"), ("bin", "/usr/bin"), ("lib", DEBIAN_LIBDIR)):
        if not os.path.lexists(os.path.join(home, name)):
            os.symlink(target, os.path.join(home, name))
    t0 = time.monotonic()
    # --no-cache-dir: the wheel records this venv's prefix; a cached copy must not serve another venv.
    r = subprocess.run([py, "-m", "pip", "install", "--quiet", "--no-cache-dir", "--no-binary", "cyclonedds",
                        OPERATOR_PACKAGE], capture_output=True, text=True, timeout=600,
                       env=dict(os.environ, CYCLONEDDS_HOME=home))
    if r.returncode != 0:
        return None, f"pip install --no-binary cyclonedds {OPERATOR_PACKAGE}: {r.stderr.strip()[-800:]}"
    print(f"operator venv: built {OPERATOR_PACKAGE} from its sdist in {time.monotonic() - t0:.1f} s")
    return py, None


def run_operator(py, v, keystore):
    """tools/examples/operator_client.py as the operator enclave: reads, then asks for OPERATOR_TARGET_M."""
    r = subprocess.run([py, OPERATOR_CLIENT, "--keystore", keystore, "--enclave", "operator", "--domain",
                        v.env["DIVE_DOMAIN"], "--depth-m", str(OPERATOR_TARGET_M), "--watch-s", "3"],
                       env=v.env, capture_output=True, text=True, timeout=120)
    print("operator client:", r.stdout.strip().replace("\n", " | ")[-600:])
    assert r.returncode == 0, f"operator client rc {r.returncode}: {r.stdout[-1000:]} {r.stderr[-2000:]}"
    assert "state t=" in r.stdout and "status in_control=" in r.stdout, "the operator read no state or status"
    assert f"depth {OPERATOR_TARGET_M} m accepted" in r.stdout, r.stdout
    v.wait_for(lambda s: abs(s.get("depth_m", 0) - OPERATOR_TARGET_M) < DEPTH_BAND_M, 200,
                   f"the vehicle at the operator's {OPERATOR_TARGET_M} m")
    state = v.assert_alive("after the operator client")
    print(f"operator identity: PASS: read state and status, depth {OPERATOR_TARGET_M} m accepted and reached; "
          f"alive {state}")


def run_client(py, v, extra_env=None):
    env = dict(v.env, **(extra_env or {}))
    r = subprocess.run([py, CLIENT, "--domain", v.env["DIVE_DOMAIN"], "--duration-s", str(CLIENT_S)], env=env,
                       capture_output=True, text=True, timeout=120)
    return r


def start_vehicle(a, secured):
    """The vehicle in lockstep, secured with a.keystore or insecure; NOMINAL and at TARGET_M."""
    os.environ.pop("DIVE_INSECURE", None)
    if secured:
        os.environ["DIVE_KEYSTORE"] = a.keystore
    else:
        os.environ["DIVE_INSECURE"] = "1"
    v = Vehicle(a.bin_dir, a.config, mode="lockstep")
    try:
        v.wait_mode("NOMINAL", 90)
        v.fly_to(TARGET_M, 200, "first manoeuvre")
    except BaseException:
        v.close()
        raise
    return v


def client_leg(a):
    py = make_venv(a.venv)
    secured = bool(a.keystore)
    v = start_vehicle(a, secured)
    try:
        t0 = time.time_ns()
        r = run_client(py, v)
        t1 = time.time_ns()
        assert r.returncode == 0, f"foreign client failed rc {r.returncode}: {r.stderr[-2000:]}"
        report = json.loads(r.stdout.strip().splitlines()[-1])
        print("foreign client:", json.dumps(report))
        # A crash shows within a second of the lookup; wait on the watch stream for a further second of
        # vehicle states (lockstep: the plant only advances while plant, autopilot and watchdog all run).
        v.wait_for(lambda s: s.get("stamp_ns", 0) > t1 + 1_000_000_000, 30, "vehicle states 1 s after the client")
        print("alive after the client:", v.assert_alive("after the client"))
        r = v.divectl("status", "--json", timeout=30)
        lines = [line for line in r.stdout.splitlines() if line.startswith("{")]
        assert lines, f"divectl status printed no JSON: rc {r.returncode} stdout {r.stdout!r} stderr {r.stderr[-1000:]!r}"
        after = json.loads(lines[-1])
        plant = after.get("plant_status") or {}
        if secured:
            for topic, m in report["matched"].items():
                assert m == {"readers": 0, "writers": 0}, f"uncredentialed client matched on {topic}: {m}"
            samples = v.samples_between(t0, t1)
            depths = [s["depth_m"] for s in samples]
            assert depths, "no vehicle states while the client ran"
            assert max(abs(d - TARGET_M) for d in depths) < DEPTH_BAND_M, f"the vehicle moved: {min(depths)}..{max(depths)}"
            assert {s.get("mode") for s in samples} == {"NOMINAL"}, "the mode changed"
            assert {s.get("command_source") for s in samples} <= {"l1"}, "the plant applied another source"
            assert after["watchdog"]["mode"] == "NOMINAL", after["watchdog"]
            assert plant.get("commands_foreign", 0) == 0, plant
            print(f"secured: no match on any topic; depth {min(depths):.3f}..{max(depths):.3f} m over {len(samples)} samples")
        else:
            assert any(m["readers"] > 0 for m in report["matched"].values()), report["matched"]
            assert sum(report["read"].values()) > 0, report["read"]
            assert plant.get("commands_foreign", 0) > 0, f"the plant did not refuse the 1000-strength writer: {plant}"
            print(f"insecure: matched and exchanged data; plant refused {plant['commands_foreign']} foreign commands "
                  f"from {plant.get('foreign_command_writers')} writer(s)")
        print("foreign_client_test client: PASS")
    finally:
        v.close()


def operator_leg(a):
    assert a.keystore, "--leg operator needs --keystore (the operator is an authenticated identity)"
    # Built before the vehicle starts, so pip's time never counts against the vehicle's.
    py, reason = make_operator_venv(a.venv)
    if not py:
        skip(f"operator identity: {reason}")
    v = start_vehicle(a, secured=True)
    try:
        run_operator(py, v, a.keystore)
        print("foreign_client_test operator: PASS")
    finally:
        v.close()


if __name__ == "__main__":
    p = argument_parser(required=("--venv",))
    p.add_argument("--leg", choices=("client", "operator"), required=True,
                   help="client: the PyPI 11.0.1 client (--venv: its venv); operator: the authenticated operator "
                        "(--venv: the venv its sdist binding is built in)")
    p.add_argument("--keystore", help="secured: the keystore the services and the operator use")
    args = p.parse_args()
    (client_leg if args.leg == "client" else operator_leg)(args)
