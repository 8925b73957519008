"""Certificates that do not silently expire: a keystore made with `--days 10` is 10 days from its end, inside
the 30-day warning of config/services.yaml (security.expiry_warning_s). The warning must show where an
operator looks: the program's start-up log, the container healthcheck (dive-health on the heartbeat file)
and `divectl status`. `dive-keystore renew` then re-issues the identities, and the warning is gone; an
insecure program says INSECURE in the same places.

  expiry_test.py --bin-dir BUILD/services --keystore-tool tools/dive-keystore --config config
"""
import json
import os
import re
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools"))
from dive.harness import argument_parser, service_env  # noqa: E402

RUN_TIMEOUT_S = 60
PLANT_STEPS = "25"       # a realtime plant at 50 Hz: half a second, then it stops by itself
HEARTBEAT_MAX_AGE_S = "3600"  # the plant has stopped: the file is judged for its content, not its age
EXIT_NO_AUTOPILOT = 3    # divectl status with no vehicle on the domain
KEYSTORE_DAYS = 10
RENEWED_DAYS = 365
DAYS_RE = re.compile(r"in (\d+(?:\.\d+)?) days")


def run(argv, env):
    return subprocess.run(argv, env=env, capture_output=True, text=True, timeout=RUN_TIMEOUT_S)


class Vehicle:
    def __init__(self, args, work):
        self.args, self.work = args, work
        caller = {k: v for k, v in os.environ.items() if k not in ("DIVE_KEYSTORE", "DIVE_ENCLAVE", "DIVE_INSECURE")}
        self.env = service_env(args.config, loopback=True, base=caller)

    def exe(self, program):
        return os.path.join(self.args.bin_dir, program, program)

    def plant_health(self, *security):
        """Runs dive-plant with a heartbeat file; returns (its stderr, dive-health's exit and output)."""
        beat = os.path.join(self.work, "heartbeat")
        if os.path.exists(beat):
            os.remove(beat)
        plant = run([self.exe("dive-plant"), *security, "--max-steps", PLANT_STEPS, "--heartbeat-file", beat], self.env)
        assert plant.returncode == 0, f"dive-plant exit {plant.returncode}: {plant.stderr}"
        health = run([self.exe("dive-health"), beat, "--max-age-s", HEARTBEAT_MAX_AGE_S], self.env)
        return plant.stderr, health.returncode, health.stdout

    def divectl_identity(self, *security):
        r = run([self.exe("divectl"), *security, "status", "--json"], self.env)
        assert r.returncode == EXIT_NO_AUTOPILOT, f"divectl status exit {r.returncode}: {r.stderr}"
        return json.loads(r.stdout)["identity"], r.stderr


def days_in(text):
    m = DAYS_RE.search(text)
    assert m, f"no 'in N days' in {text!r}"
    return float(m.group(1))


def main():
    args = argument_parser(required=("--keystore-tool",)).parse_args()
    with tempfile.TemporaryDirectory(prefix="dive-expiry-") as work:
        ks = os.path.join(work, "ks")
        subprocess.run([args.keystore_tool, "init", ks, "--days", str(KEYSTORE_DAYS)], check=True, capture_output=True,
                       timeout=RUN_TIMEOUT_S)
        v = Vehicle(args, work)
        secured = ("--keystore", ks)

        log, health_rc, health = v.plant_health(*secured)
        print(f"10-day keystore: plant log: {log.splitlines()[0]}\n  dive-health: {health.strip()}")
        assert "WARNING: identity plant expires" in log, log
        assert health_rc == 0, "a warning is not unhealthy"
        assert "WARNING: identity plant expires" in health, health
        assert KEYSTORE_DAYS - 1 < days_in(health) <= KEYSTORE_DAYS, health

        identity, err = v.divectl_identity(*secured)
        print(f"  divectl status identity: {identity}")
        assert identity["enclave"] == "operator" and identity["warning"] is True, identity
        assert KEYSTORE_DAYS - 1 < identity["days_left"] <= KEYSTORE_DAYS, identity
        assert "WARNING: identity operator expires" in err, err

        subprocess.run([args.keystore_tool, "renew", ks, "--days", str(RENEWED_DAYS)], check=True, capture_output=True,
                       timeout=RUN_TIMEOUT_S)
        log, health_rc, health = v.plant_health(*secured)
        identity, _ = v.divectl_identity(*secured)
        print(f"renewed: dive-health: {health.strip()}\n  divectl status identity: {identity}")
        assert health_rc == 0 and "WARNING" not in health and "WARNING" not in log, health
        assert RENEWED_DAYS - 1 < days_in(health) <= RENEWED_DAYS, health
        assert identity["warning"] is False and RENEWED_DAYS - 1 < identity["days_left"] <= RENEWED_DAYS, identity

        log, health_rc, health = v.plant_health("--insecure")
        identity, _ = v.divectl_identity("--insecure")
        print(f"insecure: dive-health: {health.strip()}\n  divectl status identity: {identity}")
        assert health_rc == 0 and "INSECURE" in health, health
        assert identity["insecure"] is True and "INSECURE" in identity["text"], identity
    print("expiry: passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
