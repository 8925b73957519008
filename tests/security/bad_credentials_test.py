"""Issue 10: a program refuses bad DDS Security credentials with exit 2 and a message naming the file
and the reason, and --insecure is an explicit, loudly logged opt-out.

  bad_credentials_test.py --bin-dir BUILD/services --keystore-tool tools/dive-keystore --config config

Each case breaks one thing in a private keystore (tools/dive-keystore make-bad, or openssl for the
kinds the tool does not make) and runs dive-plant and divectl against it. Exit 0 when every case
passes; the failing cases are listed otherwise."""
import os
import shutil
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools"))
from dive.harness import argument_parser, service_env  # noqa: E402

EXIT_BAD_CREDENTIALS = 2
RUN_TIMEOUT_S = 60  # a refused start takes milliseconds; this only bounds a hung one
PLANT_STEPS = "5"   # a started plant stops by itself after this many steps


def parse_args():
    return argument_parser(required=("--keystore-tool",)).parse_args()


class Case:
    def __init__(self, args, work):
        self.args, self.work = args, work
        self.ks = os.path.join(work, "ks")
        # No credentials of the caller's: each case gives its own.
        caller = {k: v for k, v in os.environ.items() if k not in ("DIVE_KEYSTORE", "DIVE_ENCLAVE", "DIVE_INSECURE")}
        self.env = service_env(args.config, loopback=True, base=caller)

    def tool(self, *argv):
        r = subprocess.run([self.args.keystore_tool, *argv], capture_output=True, text=True, timeout=RUN_TIMEOUT_S)
        if r.returncode != 0:
            raise RuntimeError(f"dive-keystore {' '.join(argv)}: exit {r.returncode}: {r.stderr}")

    def run(self, program, *argv, env=None):
        exe = os.path.join(self.args.bin_dir, program, program)
        extra = ["--max-steps", PLANT_STEPS] if program == "dive-plant" else ["status"]
        return subprocess.run([exe, *argv, *extra], env=env or self.env, capture_output=True, text=True,
                              timeout=RUN_TIMEOUT_S)

    def enclave(self, name):
        return os.path.join(self.ks, "enclaves", name)


def openssl(*argv):
    subprocess.run(["openssl", *argv], check=True, capture_output=True, timeout=RUN_TIMEOUT_S)


def expect_refused(c, program, argv, file_part, reason_part, env=None):
    r = c.run(program, *argv, env=env)
    problems = []
    if r.returncode != EXIT_BAD_CREDENTIALS:
        problems.append(f"exit {r.returncode}, expected {EXIT_BAD_CREDENTIALS}")
    if file_part not in r.stderr:
        problems.append(f"stderr does not name {file_part!r}")
    if reason_part not in r.stderr:
        problems.append(f"stderr does not give the reason {reason_part!r}")
    if problems:
        raise AssertionError(f"{program} {' '.join(argv)}: {'; '.join(problems)}\nstderr: {r.stderr}\nstdout: {r.stdout}")


def both(c, enclave, file_name, reason):
    """dive-plant and divectl each refuse `enclave`, naming <enclave dir>/<file_name> and `reason`."""
    file_part = os.path.join(c.enclave(enclave), file_name)
    for program in ("dive-plant", "divectl"):
        expect_refused(c, program, ["--keystore", c.ks, "--enclave", enclave], file_part, reason)


# --- the cases -----------------------------------------------------------------------------------------

def case_missing_keystore(c):
    msg = "no DDS Security keystore: give --keystore DIR / DIVE_KEYSTORE"
    for program in ("dive-plant", "divectl"):
        expect_refused(c, program, [], "--keystore", msg)
    # A keystore directory that is not there names the enclave directory it looked for.
    missing = os.path.join(c.work, "no-such-keystore")
    for program in ("dive-plant", "divectl"):
        expect_refused(c, program, ["--keystore", missing], os.path.join(missing, "enclaves"), "no such enclave directory")


def case_missing_file(c):
    c.tool("make-bad", c.ks, "missing-key", "nokey", "--role", "operator")
    both(c, "nokey", "key.pem", "missing")
    shutil.copytree(c.enclave("plant"), c.enclave("noperm"))
    os.remove(os.path.join(c.enclave("noperm"), "permissions.p7s"))
    both(c, "noperm", "permissions.p7s", "missing")


def case_expired(c):
    c.tool("make-bad", c.ks, "expired", "old", "--role", "operator")
    both(c, "old", "cert.pem", "certificate has expired")
    c.tool("make-bad", c.ks, "not-yet-valid", "early", "--role", "operator")
    both(c, "early", "cert.pem", "certificate is not yet valid")


def case_wrong_ca(c):
    c.tool("make-bad", c.ks, "wrong-ca", "stranger", "--role", "operator")
    both(c, "stranger", "cert.pem", "not signed by the identity CA")
    # Permissions signed by a CA that is not the keystore's permissions CA (made here with openssl).
    shutil.copytree(c.enclave("operator"), c.enclave("forged"))
    d = c.enclave("forged")
    rogue_key, rogue_cert = os.path.join(c.work, "rogue.key.pem"), os.path.join(c.work, "rogue.cert.pem")
    openssl("req", "-x509", "-newkey", "ec", "-pkeyopt", "ec_paramgen_curve:prime256v1", "-nodes", "-days", "30",
            "-subj", "/CN=rogue permissions CA/O=elsewhere", "-keyout", rogue_key, "-out", rogue_cert)
    openssl("smime", "-sign", "-in", os.path.join(d, "permissions.xml"), "-text", "-out",
            os.path.join(d, "permissions.p7s"), "-signer", rogue_cert, "-inkey", rogue_key)
    both(c, "forged", "permissions.p7s", "not signed by the permissions CA")


def case_foreign_permissions(c):
    c.tool("make-bad", c.ks, "foreign-permissions", "impostor", "--role", "operator")
    both(c, "impostor", "permissions.p7s", "permissions are for subject")
    # The key of another identity next to this certificate.
    shutil.copytree(c.enclave("plant"), c.enclave("wrongkey"))
    shutil.copy(os.path.join(c.enclave("autopilot"), "key.pem"), os.path.join(c.enclave("wrongkey"), "key.pem"))
    both(c, "wrongkey", "key.pem", "private key does not match the certificate")


def case_cyclone_refuses(c):
    """A document our checks pass but Cyclone cannot use (permissions where the governance goes, both
    properly signed): exit 2, and Cyclone's own reason is reported."""
    shutil.copytree(c.enclave("plant"), c.enclave("badgov"))
    shutil.copy(os.path.join(c.enclave("plant"), "permissions.p7s"), os.path.join(c.enclave("badgov"), "governance.p7s"))
    r = c.run("dive-plant", "--keystore", c.ks, "--enclave", "badgov")
    out = r.stdout + r.stderr
    if r.returncode != EXIT_BAD_CREDENTIALS or "dds_create_participant" not in out or "governance" not in out:
        raise AssertionError(f"dive-plant with a non-governance governance.p7s: exit {r.returncode}\n{out}")


def case_insecure(c):
    """--insecure, DIVE_INSECURE=1 and services.yaml security.insecure start the plant, and it warns."""
    env_flag = dict(c.env, DIVE_INSECURE="1")
    config = os.path.join(c.work, "config-insecure")
    shutil.copytree(c.args.config, config)
    text = open(os.path.join(config, "services.yaml")).read().replace("insecure: false", "insecure: true", 1)
    open(os.path.join(config, "services.yaml"), "w").write(text)
    env_file = dict(c.env, DIVE_CONFIG=config)
    for how, argv, env in (("--insecure", ["--insecure"], None), ("DIVE_INSECURE=1", [], env_flag),
                           ("security.insecure: true", [], env_file)):
        r = c.run("dive-plant", *argv, env=env)
        out = r.stdout + r.stderr
        if r.returncode != 0 or "INSECURE: DDS Security is OFF" not in out:
            raise AssertionError(f"dive-plant {how}: exit {r.returncode}, warning missing\n{out}")
    # DIVE_INSECURE=0 outranks the file's insecure: true: no keystore, so refused.
    expect_refused(c, "dive-plant", [], "--keystore", "no DDS Security keystore", env=dict(env_file, DIVE_INSECURE="0"))


def case_valid_starts(c):
    """The control: the same program with a good enclave starts secured (flag, env and config key)."""
    config = os.path.join(c.work, "config-keystore")
    shutil.copytree(c.args.config, config)
    text = open(os.path.join(config, "services.yaml")).read().replace('keystore: ""', f'keystore: "{c.ks}"', 1)
    open(os.path.join(config, "services.yaml"), "w").write(text)
    for how, argv, env in (("--keystore", ["--keystore", c.ks], None), ("DIVE_KEYSTORE", [], dict(c.env, DIVE_KEYSTORE=c.ks)),
                           ("security.keystore", [], dict(c.env, DIVE_CONFIG=config))):
        r = c.run("dive-plant", *argv, env=env)
        out = r.stdout + r.stderr
        if r.returncode != 0 or "DDS Security on" not in out or "INSECURE" in out:
            raise AssertionError(f"dive-plant {how} (good plant enclave): exit {r.returncode}\n{out}")


def case_bad_config_key(c):
    """A mistyped services.yaml 'security' value names the file and the key (exit 2), before any DDS."""
    config = os.path.join(c.work, "config-typo")
    shutil.copytree(c.args.config, config)
    path = os.path.join(config, "services.yaml")
    text = open(path).read().replace("insecure: false", "insecure: maybe", 1)
    open(path, "w").write(text)
    expect_refused(c, "dive-plant", [], path, "security.insecure: 'maybe' must be true or false", env=dict(c.env, DIVE_CONFIG=config))


def case_expired_holds_with_the_reason_in_the_healthcheck(c):
    """Under compose (DIVE_HOLD_ON_CREDENTIAL_ERROR=1) an expired identity does not exit into a restart loop: the
    service names the file, leaves the reason in its heartbeat file, so that dive-health is unhealthy and says
    why, and waits; SIGTERM (docker stop) then ends it with exit 2."""
    c.tool("make-bad", c.ks, "expired", "lapsed", "--role", "operator")
    beat = os.path.join(c.work, "lapsed-heartbeat")
    exe = os.path.join(c.args.bin_dir, "dive-plant", "dive-plant")
    p = subprocess.Popen([exe, "--keystore", c.ks, "--enclave", "lapsed", "--max-steps", PLANT_STEPS],
                         env=dict(c.env, DIVE_HOLD_ON_CREDENTIAL_ERROR="1", DIVE_HEARTBEAT_FILE=beat),
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        health = os.path.join(c.args.bin_dir, "dive-health", "dive-health")
        deadline = time.monotonic() + RUN_TIMEOUT_S
        while not os.path.exists(beat):  # the file is written before the hold begins
            assert p.poll() is None, f"dive-plant exited {p.returncode} instead of holding: {p.communicate()}"
            assert time.monotonic() < deadline, "no refusal in the heartbeat file"
            try:  # wakes at once if it exits; else looks at the file again
                p.wait(timeout=0.05)
            except subprocess.TimeoutExpired:
                pass
        h = subprocess.run([health, beat, "--max-age-s", "2"], capture_output=True, text=True, timeout=RUN_TIMEOUT_S)
        assert h.returncode == 1, f"dive-health exit {h.returncode}: {h.stdout}"
        file_part = os.path.join(c.enclave("lapsed"), "cert.pem")
        assert "refused to start" in h.stdout and file_part in h.stdout and "expired" in h.stdout, h.stdout
        assert p.poll() is None, "dive-plant must hold, not exit"
        p.terminate()
        _, err = p.communicate(timeout=RUN_TIMEOUT_S)
        assert p.returncode == EXIT_BAD_CREDENTIALS, f"exit {p.returncode} after SIGTERM"
        assert file_part in err and "expired" in err, err
    finally:
        if p.poll() is None:
            p.kill()
            p.wait()


CASES = [case_bad_config_key, case_missing_keystore, case_missing_file, case_expired, case_wrong_ca, case_foreign_permissions,
         case_cyclone_refuses, case_insecure, case_valid_starts, case_expired_holds_with_the_reason_in_the_healthcheck]


def main():
    args = parse_args()
    failed = []
    with tempfile.TemporaryDirectory(prefix="dive-badcred-") as work:
        c = Case(args, work)
        c.tool("init", c.ks)
        for case in CASES:
            try:
                case(c)
                print(f"PASS {case.__name__}")
            except Exception as e:  # noqa: BLE001 -- report every case, not only the first
                print(f"FAIL {case.__name__}: {e}")
                failed.append(case.__name__)
    print(f"{len(CASES) - len(failed)}/{len(CASES)} passed" + (f"; failed: {', '.join(failed)}" if failed else ""))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
