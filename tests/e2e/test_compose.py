"""End-to-end test of the compose stack (issue 5): images built here, the real services on a Docker bridge
network, driven and observed with divectl from a container on that network. Run in order (pytest keeps
the file's order), one module-scoped stack:

  1 build     tools/build-base-image.sh (a no-op when the base image is present), then the service image
  2 up        `compose up -d`: plant (realtime, time multiplier), autopilot, watchdog healthy; watchdog NOMINAL
  3 table3    `divectl depth 10 --unit ft --wait --json` through the compose network: the paper's Table 3
              (common/sim/paper_tables.hpp) within 0.5 % (settling time) and 2 % (plane peaks)
  4 kill      `docker kill` the autopilot -> BACKUP; restart (restart policy, else `docker start`) -> NOMINAL
  4b pause    `docker pause` the autopilot (a hung process) -> BACKUP, held; `docker unpause` -> NOMINAL
  5 netcut    `docker network disconnect` the autopilot -> BACKUP, held; `docker network connect` -> NOMINAL
  6 loss      packet loss on the autopilot's interface (netem, else an nftables egress drop): ends NOMINAL,
              the depth inside divectl's settle band throughout, no container restarted
  6b intruder `divectl --insecure` (no credentials) asks for 250 m and resumes: not matched, nothing changes
  7 down      `compose down -v` leaves no container, network or volume of the project

Faults 4-5 are one helper, fault_phase(inject, heal). Without a usable Docker Engine the module is skipped
("e2e: SKIPPED ...", exit 77). The last line is "e2e: N passed, M failed" (conftest.py).

Environment: DIVE_E2E_PROJECT (dive-e2e), DIVE_IMAGE (dive-autopilot:latest), DIVE_BASE_IMAGE
(debian:bookworm-slim), DIVE_E2E_TIME_MULTIPLIER (5), DIVE_E2E_LOSS_PCT (20), DIVE_E2E_LOSS_S (60),
DIVE_E2E_CUT_S (5), DIVE_E2E_PAUSE_S (5), DIVE_E2E_TABLE3_ATTEMPTS (2), DIVE_E2E_ARTIFACTS (a new
/tmp/dive-e2e.XXXXXX), DIVE_CONFIG_DIR (config/, relative to docker/), DIVE_E2E_FROM_SCRATCH=1 (remove the
images and prune the build cache first), DIVE_E2E_LOCK_WAIT_S (1200).
Needs root (or passwordless sudo) for nsenter/tc/nft into the container's network namespace.
"""
import fcntl
import os
import shutil
import subprocess
import sys
import tempfile
import threading
import time

import pytest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "tools"))
from dive import config, paper, trace  # noqa: E402

COMPOSE_FILE = os.path.join(ROOT, "docker", "docker-compose.yml")
PROJECT = os.environ.get("DIVE_E2E_PROJECT", "dive-e2e")
IMAGE = os.environ.get("DIVE_IMAGE", "dive-autopilot:latest")
BASE_IMAGE = os.environ.get("DIVE_BASE_IMAGE", "debian:bookworm-slim")
MULT = os.environ.get("DIVE_E2E_TIME_MULTIPLIER", "5")
LOSS_PCT = int(os.environ.get("DIVE_E2E_LOSS_PCT", "20"))
LOSS_S = float(os.environ.get("DIVE_E2E_LOSS_S", "60"))
CUT_S = float(os.environ.get("DIVE_E2E_CUT_S", "5"))
PAUSE_S = float(os.environ.get("DIVE_E2E_PAUSE_S", "5"))
TABLE3_ATTEMPTS = int(os.environ.get("DIVE_E2E_TABLE3_ATTEMPTS", "2"))
FROM_SCRATCH = os.environ.get("DIVE_E2E_FROM_SCRATCH", "") == "1"
LOCK_WAIT_S = float(os.environ.get("DIVE_E2E_LOCK_WAIT_S", "1200"))
CONFIG_DIR = os.path.normpath(os.path.join(ROOT, "docker", os.environ.get("DIVE_CONFIG_DIR", "../config")))
TARGET_FT = 10
TARGET_M = TARGET_FT * 0.3048
BAND = config.section("services.yaml", "cli", CONFIG_DIR)["settle_band"]  # divectl's settle band
MODES = config.section("watchdog.yaml", "modes", CONFIG_DIR)
POLL_INTERVAL_S = 0.5  # container health and restart state: docker inspect, twice a second
SERVICES = ("plant", "autopilot", "watchdog")
T0_NS = time.time_ns()
ARTIFACTS = ("predown.log", "base-image.log", "build.log", "up.log", "status.log", "depth.json", "depth.err",
             "depth.attempt1.json", "depth.attempt2.json", "resume.log", "watch.jsonl", "watch.err", "intruder.out",
             "compose.log", "stop.log", "down.log")


def docker_problem():
    if not shutil.which("docker"):
        return "no docker CLI on this machine (the compose e2e test needs a Docker Engine)"
    r = subprocess.run(["docker", "info"], capture_output=True, text=True)
    if r.returncode != 0:
        return f"no usable Docker Engine (docker info failed: {(r.stderr.strip().splitlines() or ['?'])[-1]})"
    return None


PROBLEM = docker_problem()
if PROBLEM:
    pytest.skip(f"e2e: SKIPPED: {PROBLEM}", allow_module_level=True)


def compose_command():
    for cmd in (["docker-compose"], ["docker", "compose"]):
        if subprocess.run([*cmd, "version"], capture_output=True).returncode == 0:
            return cmd
    raise RuntimeError("a Docker Engine is present but neither docker-compose nor 'docker compose' is installed")


COMPOSE = compose_command()
SUDO = [] if os.getuid() == 0 else ["sudo", "-n"]


def now_ns():
    return time.time_ns()


def secs(a_ns, b_ns):
    return f"{(b_ns - a_ns) / 1e9:.1f}"


def say(msg):
    print(f"[e2e +{(now_ns() - T0_NS) / 1e9:6.1f}s] {msg}", flush=True)


def run(argv, **kw):
    return subprocess.run(argv, capture_output=True, text=True, **kw)


def docker(*argv):
    """docker ARGV; its stdout stripped ("" when it failed)."""
    r = run(["docker", *argv])
    return r.stdout.strip() if r.returncode == 0 else ""


class Status:
    """What `divectl status --json` says, in the words the checks need."""

    def __init__(self, d, cli_running=True):
        wd = (d or {}).get("watchdog") or {}
        self.mode = wd.get("mode", "NONE") if cli_running or d else "GONE"
        self.reason = wd.get("reason", "NONE") if cli_running or d else "cli_container_not_running"
        self.since_ns = int(wd.get("since_ns", 0))
        self.depth = (((d or {}).get("plant") or {}).get("state") or {}).get("depth_m", float("nan"))
        self.autopilot_seen = 1 if (d or {}).get("autopilot") else 0
        self.raw = d or {}

    def __str__(self):
        return f"{self.mode} {self.reason} {self.since_ns} {self.depth:.6f} {self.autopilot_seen}"


class Stack:
    """The compose project under test, its artifacts, and the divectl container on its network."""

    def __init__(self, art):
        self.art = art
        self.env = dict(os.environ, DIVE_TIME_MULTIPLIER=MULT, DIVE_CONFIG_DIR=CONFIG_DIR)
        self.ids = {}
        self.cli_name = f"{PROJECT}_e2e_cli"
        self.cli = ""
        self.watch = None
        self.loss_off = None
        self.built = self.up = self.down_done = False
        self.last_resume_ns = 0
        self.s = Status(None)

    def dc(self, *argv, log=None, append=True, timeout=None):
        """docker-compose -p PROJECT -f docker/docker-compose.yml ARGV, output to art/LOG when given."""
        cmd = [*COMPOSE, "-p", PROJECT, "-f", COMPOSE_FILE, *argv]
        if log is None:
            return subprocess.run(cmd, env=self.env, capture_output=True, text=True, timeout=timeout)
        with open(self.path(log), "a" if append else "w") as f:
            return subprocess.run(cmd, env=self.env, stdout=f, stderr=subprocess.STDOUT, text=True, timeout=timeout)

    def path(self, name):
        return os.path.join(self.art, name)

    # -------------------------------------------------------------------------------------------- observe
    def status_json(self):
        r = run(["docker", "exec", self.cli, "divectl", "status", "--json"])
        return trace.last_json_object(r.stdout)

    def poll(self):
        d = self.status_json()
        self.s = Status(d, cli_running=d is not None or docker("inspect", "-f", "{{.State.Running}}", self.cli) == "true")
        with open(self.path("status.log"), "a") as f:
            f.write(f"{now_ns()} {self.s}\n")
        return self.s

    def wait_mode(self, want, after_ns, timeout_s):
        """Until the watchdog reports `want` entered at or after after_ns; False on timeout (or GONE)."""
        deadline, last = time.monotonic() + timeout_s, ""
        while time.monotonic() < deadline:
            s = self.poll()
            if f"{s.mode}/{s.reason}" != last:
                say(f"  watchdog {s.mode} ({s.reason}), depth {s.depth} m, autopilot seen {s.autopilot_seen}")
                last = f"{s.mode}/{s.reason}"
            if s.mode == want and s.since_ns >= after_ns:
                return True
            if s.mode == "GONE":
                return False
        return False

    def hold_backup(self, from_ns, seconds):
        """Polls until from_ns + seconds; True if the watchdog stayed in BACKUP the whole time (a fault held
        open must not be handed back to the autopilot)."""
        held = True
        while now_ns() < from_ns + seconds * 1e9:
            s = self.poll()
            held &= s.mode == "BACKUP"
            if s.mode == "GONE":
                break
        return held

    def health(self, cid):
        return docker("inspect", "-f", "{{if .State.Health}}{{.State.Health.Status}}{{else}}{{.State.Status}}{{end}}", cid)

    def wait_healthy(self, timeout_s, *cids):
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            if all(self.health(c) == "healthy" for c in cids):
                return True
            threading.Event().wait(POLL_INTERVAL_S)
        return False

    def depth_ok(self, depth_m):
        return trace.within_band(depth_m, TARGET_M, BAND)

    def plant_status(self):
        """The plant's own PlantStatus (counters, command source and the wall stamp of its last change)."""
        return (self.status_json() or {}).get("plant_status") or {}

    def takeover_after(self, t_ns):
        """Seconds from t_ns to the plant applying 'backup' commands, if it did since t_ns (else None)."""
        ps = self.plant_status()
        if ps.get("command_source") == "backup" and ps.get("source_changed_ns", 0) >= t_ns:
            return (ps["source_changed_ns"] - t_ns) / 1e9
        return None

    def watch_samples(self):
        return trace.read_jsonl(self.path("watch.jsonl"))

    def recover_nominal(self, after_ns, timeout_s):
        """NOMINAL entered at/after after_ns within timeout_s. The watchdog latches BACKUP after more than
        modes.max_auto_recoveries faults (or on every fault with modes.require_operator_ack) until an
        operator resume: send `divectl resume`, as the operator would, only then. Returns (ok, note)."""
        note = ""
        n = max(trace.backup_entries(self.watch_samples(), self.last_resume_ns),
                self.logged_fault_entries(self.last_resume_ns))
        max_rec = MODES.get("max_auto_recoveries")
        if MODES.get("require_operator_ack") or (max_rec is not None and n > max_rec):
            note = (" (modes.require_operator_ack: operator divectl resume)" if MODES.get("require_operator_ack")
                    else f" (latched after {n} faults > modes.max_auto_recoveries {max_rec}: operator divectl resume)")
            say(f"watchdog latched BACKUP{note}")
            with open(self.path("resume.log"), "a") as f:
                subprocess.run(["docker", "exec", self.cli, "divectl", "resume"], stdout=f, stderr=subprocess.STDOUT)
            self.last_resume_ns = now_ns()
        return self.wait_mode("NOMINAL", after_ns, timeout_s), note

    # Reasons of a logged BACKUP/SAFE entry that are not an autopilot fault (start-up, operator, plant restart).
    NOT_FAULTS = ("(NONE)", "(OPERATOR_RESUME)", "(TIME_RESET)", "(RECOVERED)")

    def logged_fault_entries(self, since_ns):
        """BACKUP/SAFE entries the watchdog logged since since_ns (it logs every transition once). The sampled
        watch can miss a NOMINAL of a few ms between two faults (a CI run: NOMINAL for 12 ms under packet
        loss, so 2 entries counted where the watchdog's latch counted 3 and held BACKUP). 0 when unreadable."""
        r = run(["docker", "logs", "--since", f"{since_ns / 1e9:.3f}", self.ids.get("watchdog", "")])
        if r.returncode != 0:
            return 0
        return sum(1 for line in (r.stdout + r.stderr).splitlines()
                   if ("] mode BACKUP (" in line or "] mode SAFE (" in line)
                   and not any(reason in line for reason in self.NOT_FAULTS))

    def require_nominal(self):
        """The phase starts from NOMINAL (30 s grace, an operator resume if latched)."""
        if self.poll().mode == "NOMINAL":
            return
        ok, note = self.recover_nominal(0, 30)
        assert ok, f"not NOMINAL at the start (mode {self.s.mode} {self.s.reason})"
        if note:
            say(f"phase starts after an operator resume{note}")

    def crash_note(self):
        """" [crashed and restarted by the policy: ...]" when a service process died on its own."""
        out = [f"{n} x{c}" for n in SERVICES
               if (c := int(docker("inspect", "-f", "{{.RestartCount}}", self.ids.get(n, "")) or 0)) > 0]
        return f" [crashed and restarted by the policy: {', '.join(out)}; see {self.path('compose.log')}]" if out else ""

    def started(self, cid):
        return docker("inspect", "-f", "{{.State.StartedAt}} restarts={{.RestartCount}} running={{.State.Running}}", cid)

    def require_up(self):
        if not self.up:
            pytest.fail("not run: the stack did not come up")

    # -------------------------------------------------------------------------------------------- teardown
    def stop_watch(self):
        if self.watch:
            self.watch.terminate()
            self.watch.wait(timeout=10)
            self.watch = None

    def cleanup(self):
        self.stop_watch()
        if self.loss_off:
            self.loss_off()
        if self.ids.get("autopilot"):
            run(["docker", "unpause", self.ids["autopilot"]])  # a paused container would block down
        if not self.down_done:
            say(f"cleanup: {' '.join(COMPOSE)} -p {PROJECT} down -v --remove-orphans")
            self.dc("logs", "--no-color", "--timestamps", log="compose.log", append=False)
            self.dc("down", "-v", "--remove-orphans", "--timeout", "5", log="down.log")


def take_lock():
    """One run per project at a time: a second run would tear down this one's stack in its first `down`."""
    fd = os.open(os.path.join(tempfile.gettempdir(), f"dive-e2e-{PROJECT}.lock"), os.O_CREAT | os.O_RDWR, 0o666)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        return fd
    except BlockingIOError:
        say(f"another e2e run holds the lock of project '{PROJECT}'; waiting up to {LOCK_WAIT_S:.0f} s")
    got = threading.Event()
    threading.Thread(target=lambda: (fcntl.flock(fd, fcntl.LOCK_EX), got.set()), daemon=True).start()
    if not got.wait(LOCK_WAIT_S):
        pytest.fail("still locked; giving up")
    return fd


@pytest.fixture(scope="module")
def stack():
    lock = take_lock()
    art = os.environ.get("DIVE_E2E_ARTIFACTS") or tempfile.mkdtemp(prefix="dive-e2e.")
    os.makedirs(art, exist_ok=True)
    for name in ARTIFACTS:  # a reused directory (ctest sets one): this test's files of the last run, nothing else
        if os.path.exists(os.path.join(art, name)):
            os.remove(os.path.join(art, name))
    say(f"project '{PROJECT}', compose file docker/docker-compose.yml, {' '.join(COMPOSE)}, image {IMAGE}, "
        f"time multiplier {MULT}x, loss {LOSS_PCT}% for {LOSS_S:.0f} s, artifacts {art}")
    say(f"load average {' '.join(open('/proc/loadavg').read().split()[:3])} on {os.cpu_count()} CPUs "
        f"(a realtime test: heavy load can make the watchdog miss deadlines)")
    st = Stack(art)
    try:
        yield st
    finally:
        st.cleanup()
        os.close(lock)


def fault_phase(stack, name, inject, heal, hold_s=0.0):
    """From NOMINAL: inject() -> the watchdog enters BACKUP within 15 s; with hold_s it stays in BACKUP that
    long (wall, from the injection); heal() -> NOMINAL within 60 s of the heal (after an operator resume if
    the latch engaged), the depth inside divectl's settle band. heal() returns how it healed (text) and runs
    even when the phase failed, so the next phase meets a healed stack. Returns the phase's report."""
    stack.require_nominal()
    t_fault, healed = now_ns(), False
    inject()
    try:
        assert stack.wait_mode("BACKUP", t_fault, 15), \
            f"watchdog did not enter BACKUP within 15 s of the {name} (mode {stack.s.mode} {stack.s.reason}){stack.crash_note()}"
        det, reason = secs(t_fault, stack.s.since_ns), stack.s.reason
        takeover = stack.takeover_after(t_fault)
        say(f"BACKUP ({reason}) {det} s after the {name}"
            + (f"; plant on the backup commands {takeover:.3f} s after it" if takeover is not None else ""))
        held = stack.hold_backup(t_fault, hold_s) if hold_s > 0 else True
        t_heal = now_ns()
        how = heal()
        healed = True
        ok, note = stack.recover_nominal(t_heal, 60)
        assert ok, f"not NOMINAL within 60 s of the heal (mode {stack.s.mode} {stack.s.reason}){stack.crash_note()}"
        assert held, f"left BACKUP while the {name} lasted{stack.crash_note()}"
        assert stack.depth_ok(stack.s.depth), \
            f"NOMINAL again but depth {stack.s.depth} m is outside {BAND} of {TARGET_M} m{stack.crash_note()}"
        report = (f"BACKUP ({reason}) after {det} s; {how} at {secs(t_fault, t_heal)} s; NOMINAL ({stack.s.reason}) "
                  f"{secs(t_heal, stack.s.since_ns)} s after it{note}; depth {stack.s.depth} m")
        say(f"PASS {name}: {report}")
        return report
    finally:
        if not healed:
            try:
                heal()
            except AssertionError as e:  # the phase's own failure is the one to report
                say(f"heal after the failed {name}: {e}")


# ======================================================================================================= phases
def test_1_build(stack):
    stack.dc("down", "-v", "--remove-orphans", "--timeout", "5", log="predown.log")  # leftovers of an interrupted run
    if FROM_SCRATCH:
        say(f"removing {IMAGE} and {BASE_IMAGE}, pruning dangling images and the build cache")
        for argv in (["image", "rm", "-f", IMAGE, BASE_IMAGE], ["image", "prune", "-f"], ["builder", "prune", "-f"]):
            run(["docker", *argv])
    t = now_ns()
    with open(stack.path("base-image.log"), "w") as f:
        r = subprocess.run(["bash", os.path.join(ROOT, "tools", "build-base-image.sh")], stdout=f, stderr=subprocess.STDOUT)
    assert r.returncode == 0, f"base image failed: see {stack.path('base-image.log')}"
    t_base = secs(t, now_ns())
    t = now_ns()
    # One build: every service uses the same image; building "plant" tags it. --force-rm: a failed step
    # leaves no intermediate container behind.
    r = stack.dc("build", "--force-rm", "plant", log="build.log", append=False)
    assert r.returncode == 0, f"service image failed: see {stack.path('build.log')}"
    log = open(stack.path("build.log")).read()
    size_mb = int(docker("image", "inspect", "-f", "{{.Size}}", IMAGE) or 0) / 1e6
    say(f"service image: {IMAGE} {docker('image', 'inspect', '-f', '{{.Id}}', IMAGE)[7:19]}, {size_mb:.0f} MB "
        f"[{secs(t, now_ns())} s, {log.count(chr(10) + 'Step ')} Dockerfile steps, {log.count('Using cache')} cached]")
    stack.built = True
    say(f"PASS build: base {t_base} s, service image {secs(t, now_ns())} s")


def test_2_up(stack):
    if not stack.built:
        pytest.fail("not run: no image")
    r = stack.dc("up", "-d", "--no-build", log="up.log")
    assert r.returncode == 0, f"compose up failed (see {stack.path('up.log')})"
    stack.ids = {n: stack.dc("ps", "-q", n).stdout.strip() for n in SERVICES}
    assert all(stack.ids.values()) and stack.wait_healthy(60, *stack.ids.values()), \
        "services not healthy within 60 s: " + ", ".join(f"{n} {stack.health(c)}" for n, c in stack.ids.items())
    say("healthy: " + ", ".join(f"{n} {stack.health(c)}" for n, c in stack.ids.items()))
    # A long-lived divectl container on the network: status polls by `docker exec`, and a state/mode log.
    r = stack.dc("run", "-d", "--name", stack.cli_name, "--entrypoint", "sleep", "cli", "infinity", log="up.log")
    assert r.returncode == 0, f"cannot start the cli container (see {stack.path('up.log')})"
    stack.cli = docker("inspect", "-f", "{{.Id}}", stack.cli_name)
    stack.watch = subprocess.Popen(["docker", "exec", stack.cli, "divectl", "watch", "--json", "--rate-hz", "10"],
                                   stdout=open(stack.path("watch.jsonl"), "w"), stderr=open(stack.path("watch.err"), "w"))
    t_up = now_ns()
    assert stack.wait_mode("NOMINAL", 0, 60), f"watchdog not NOMINAL within 60 s (mode {stack.s.mode} {stack.s.reason})"
    stack.up = True
    say(f"PASS up: all healthy, watchdog NOMINAL ({stack.s.reason}) {secs(t_up, now_ns())} s after the cli came up")


def test_3_table3(stack):
    """The figures are the L1 law's only if it drove the planes throughout: a watchdog BACKUP episode during
    the manoeuvre (on a loaded machine the 0.25 s status deadline can be missed) invalidates the attempt,
    which is then repeated from a restarted stack. Figures out of tolerance without such an episode fail."""
    stack.require_up()
    timeout_s = int(280 / float(MULT) + 60)
    for attempt in range(1, TABLE3_ATTEMPTS + 1):
        t = now_ns()
        r = stack.dc("run", "--rm", "-T", "cli", "depth", str(TARGET_FT), "--unit", "ft", "--wait", "--json",
                     "--timeout-s", str(timeout_s))
        t_end = now_ns()
        open(stack.path("depth.json"), "w").write(r.stdout)
        open(stack.path("depth.err"), "w").write(r.stderr)
        episodes = trace.backup_entries(stack.watch_samples(), t)
        result = trace.last_json_object(r.stdout) or {}
        say(f"divectl exit {r.returncode} after {secs(t, t_end)} s wall, watchdog BACKUP episodes during it: "
            f"{episodes}: {r.stdout.strip()}")
        rows = paper.table3_deviations(result, TARGET_FT) if result.get("settled") else []
        for key, got, want, dev, limit, ok in rows:
            say(f"  {key:16s} {got if got is not None else float('nan'):10.4f}   paper {want:9.4f}   "
                f"{(dev or 0) * 100:+7.3f} %  (limit +-{limit * 100:.1f} %)  {'ok' if ok else 'OUT OF TOLERANCE'}")
        if r.returncode == 0 and rows and all(row[-1] for row in rows):
            say(f"PASS table3: Ts {result['settling_time_s']:.4f} s, bow {result['max_bow_deg']:.4f} deg, stern "
                f"{result['max_stern_deg']:.4f} deg, {secs(t, t_end)} s wall at {MULT}x"
                + (f", attempt {attempt}" if attempt > 1 else ""))
            return
        os.replace(stack.path("depth.json"), stack.path(f"depth.attempt{attempt}.json"))
        assert episodes > 0 and attempt < TABLE3_ATTEMPTS, \
            f"divectl exit {r.returncode}, BACKUP episodes {episodes}: {result or r.stderr.strip()[-300:]}{stack.crash_note()}"
        say(f"attempt {attempt} invalidated by {episodes} watchdog BACKUP episode(s): restarting plant, autopilot, watchdog")
        t_rs = now_ns()
        stack.dc("restart", "--timeout", "5", *SERVICES, log="up.log")
        assert stack.wait_healthy(60, *stack.ids.values()) and stack.wait_mode("NOMINAL", t_rs, 60), \
            f"stack not NOMINAL again after the restart (mode {stack.s.mode} {stack.s.reason}){stack.crash_note()}"
        stack.last_resume_ns = stack.s.since_ns  # a new watchdog process: its fault count starts at its first NOMINAL


def test_4_kill(stack):
    stack.require_up()
    ap = stack.ids["autopilot"]

    def restart():
        # The restart policy first (unless-stopped does not restart a container stopped by `docker kill`).
        deadline, how = time.monotonic() + 3, "docker start"
        while time.monotonic() < deadline:
            if docker("inspect", "-f", "{{.State.Running}}", ap) == "true":
                how = "restart policy"
                break
            threading.Event().wait(0.2)  # poll interval
        if how == "docker start":
            run(["docker", "start", ap])
        assert stack.wait_healthy(30, ap), f"autopilot not healthy within 30 s of the restart ({stack.health(ap)})"
        return f"restarted by {how}"

    fault_phase(stack, "docker kill", lambda: run(["docker", "kill", ap]), restart)


def test_4b_pause(stack):
    stack.require_up()
    ap = stack.ids["autopilot"]

    def unpause():
        run(["docker", "unpause", ap])
        return "unpaused"

    fault_phase(stack, "docker pause", lambda: run(["docker", "pause", ap]), unpause, hold_s=PAUSE_S)


def test_5_netcut(stack):
    stack.require_up()
    ap = stack.ids["autopilot"]
    net = docker("inspect", "-f", "{{range $k, $v := .NetworkSettings.Networks}}{{$k}} {{end}}", ap).split()[0]
    aliases = docker("inspect", "-f", f'{{{{with index .NetworkSettings.Networks "{net}"}}}}{{{{join .Aliases " "}}}}{{{{end}}}}', ap).split()
    ip = f'{{{{with index .NetworkSettings.Networks "{net}"}}}}{{{{.IPAddress}}}}{{{{end}}}}'
    ip_before = docker("inspect", "-f", ip, ap)
    say(f"autopilot on {net} at {ip_before}, aliases: {' '.join(aliases)}")

    def reconnect():
        run(["docker", "network", "connect", *[x for a in aliases for x in ("--alias", a)], net, ap])
        ip_after = docker("inspect", "-f", ip, ap)
        return f"reconnected at {ip_after}" + (f" (WAS {ip_before})" if ip_after != ip_before else "")

    fault_phase(stack, "network cut", lambda: run(["docker", "network", "disconnect", net, ap]), reconnect, hold_s=CUT_S)


def inject_loss(stack, nspid):
    """LOSS_PCT % loss on the autopilot's default interface (netem, else an nftables egress drop); returns
    (what, remove) or raises AssertionError when neither works."""
    netns = [*SUDO, "nsenter", "-t", nspid, "-n"]
    route = run([*netns, "ip", "-o", "-4", "route", "show", "default"]).stdout.split()
    dev = route[route.index("dev") + 1]
    r = run([*netns, "tc", "qdisc", "add", "dev", dev, "root", "netem", "loss", f"{LOSS_PCT}%"])
    if r.returncode == 0:
        say(f"tc qdisc add dev {dev} root netem loss {LOSS_PCT}% (autopilot netns, pid {nspid})")
        return "netem", lambda: run([*netns, "tc", "qdisc", "del", "dev", dev, "root"])
    netem_err = (r.stderr.strip().splitlines() or ["?"])[0]
    say(f"netem unavailable ({netem_err}): same loss with an nftables netdev egress rule on {dev}")
    rules = (f'table netdev dive_e2e_loss {{\n  chain egress {{\n    type filter hook egress device "{dev}" priority 0; '
             f'policy accept;\n    numgen random mod 100 < {LOSS_PCT} counter drop\n  }}\n}}\n')
    r = run([*netns, "nft", "-f", "-"], input=rules)
    assert r.returncode == 0, f"cannot inject packet loss: {netem_err}; {r.stderr.strip()}"

    def remove():
        counters = run([*netns, "nft", "list", "table", "netdev", "dive_e2e_loss"]).stdout
        say("dropped: " + " ".join(w for w in counters.split("counter")[-1].split()[:4]))
        run([*netns, "nft", "delete", "table", "netdev", "dive_e2e_loss"])
    return "nftables netdev egress drop, no netem in this kernel", remove


def test_6_loss(stack):
    stack.require_up()
    stack.require_nominal()
    before = [stack.started(c) for c in stack.ids.values()]
    t_on = now_ns()
    used, stack.loss_off = inject_loss(stack, docker("inspect", "-f", "{{.State.Pid}}", stack.ids["autopilot"]))
    not_nominal, next_report = 0, t_on + 10e9
    while now_ns() < t_on + LOSS_S * 1e9:
        s = stack.poll()
        if s.mode == "GONE":
            break
        not_nominal += s.mode != "NOMINAL"
        if now_ns() >= next_report:
            say(f"  +{secs(t_on, now_ns())} s under loss: watchdog {s.mode} ({s.reason}), depth {s.depth} m")
            next_report += 10e9
    stack.loss_off()
    stack.loss_off = None
    t_off = now_ns()
    say(f"loss removed after {secs(t_on, t_off)} s; status samples not NOMINAL during the loss: {not_nominal}")
    note = ""
    if stack.poll().mode != "NOMINAL":
        _, note = stack.recover_nominal(t_off, 60)
    ok, window = trace.depth_window(stack.watch_samples(), t_on, now_ns(), TARGET_M, BAND)
    after = [stack.started(c) for c in stack.ids.values()]
    say(f"depth during and after the loss: {window}")
    assert stack.s.mode == "NOMINAL", f"watchdog ends {stack.s.mode} ({stack.s.reason}), not NOMINAL{stack.crash_note()}"
    assert ok and stack.depth_ok(stack.s.depth), f"depth left {BAND} of target: {window}; now {stack.s.depth} m{stack.crash_note()}"
    assert before == after and not any("running=false" in a for a in after), \
        f"a container restarted or stopped: before {before} after {after}{stack.crash_note()}"
    say(f"PASS loss: {LOSS_PCT}% loss ({used}) for {LOSS_S:.0f} s: ends NOMINAL ({stack.s.reason}){note}, "
        f"non-NOMINAL samples {not_nominal}; {window}; no restarts")


def test_6b_intruder(stack):
    """A participant without credentials (the same image, divectl --insecure) on the compose network asks for
    250 m and sends a resume: the secured services never match it (issue 10)."""
    stack.require_up()

    def target():
        return ((stack.status_json() or {}).get("autopilot") or {}).get("target_depth_m")

    stack.poll()
    before = target()
    r_depth = stack.dc("run", "--rm", "-T", "cli", "--insecure", "depth", "250", "--timeout-s", "10")
    r_resume = stack.dc("run", "--rm", "-T", "cli", "--insecure", "resume")
    open(stack.path("intruder.out"), "w").write(r_depth.stdout + r_depth.stderr + r_resume.stdout + r_resume.stderr)
    s = stack.poll()
    after = target()
    say(f"intruder: depth 250 exit {r_depth.returncode}, resume exit {r_resume.returncode}; autopilot target "
        f"{before} -> {after} m, watchdog {s.mode} ({s.reason}), depth {s.depth} m")
    assert r_depth.returncode != 0, "an uncredentialed divectl had its 250 m request acknowledged"
    assert before is not None and before == after, f"the mission changed: {before} -> {after} m{stack.crash_note()}"
    assert s.mode == "NOMINAL" and stack.depth_ok(s.depth), \
        f"the vehicle reacted: watchdog {s.mode} ({s.reason}), depth {s.depth} m{stack.crash_note()}"


def test_7_down(stack):
    stack.stop_watch()
    if stack.cli:  # the plant's counters from its status topic while it still runs
        ps = stack.plant_status()
        if ps:
            say("plant: step {step} ({sim_time_s:.1f} s simulated), {overruns} overruns, {commands_applied} commands "
                "applied, {commands_rejected} rejected, {command_timeouts} command timeouts, {state_write_errors} state "
                "write errors, {command_source_changes} command source changes (now {command_source})".format(**ps))
    stack.dc("stop", "--timeout", "10", log="stop.log", append=False)
    stack.dc("logs", "--no-color", "--timestamps", log="compose.log", append=False)
    if stack.ids:
        say("restarts by the policy (a service died on its own): " + ", ".join(
            f"{n} {docker('inspect', '-f', '{{.RestartCount}}', c)}" for n, c in stack.ids.items()))
    errors = [line for line in open(stack.path("compose.log"), errors="replace")
              if ("[error]" in line or "[critical]" in line) and "e2e_cli" not in line][:5]
    if errors:
        say("errors logged by the services (first 5):\n" + "".join("    " + e for e in errors))
    t = now_ns()
    r = stack.dc("down", "-v", "--remove-orphans", "--timeout", "10", log="down.log", append=False)
    stack.down_done = True
    label = f"label=com.docker.compose.project={PROJECT}"
    left = {kind: len(docker(*cmd, "-q", "--filter", label).split())
            for kind, cmd in (("containers", ["ps", "-a"]), ("networks", ["network", "ls"]), ("volumes", ["volume", "ls"]))}
    assert r.returncode == 0 and not any(left.values()), f"down exit {r.returncode}; left: {left}"
    say(f"PASS down: down in {secs(t, now_ns())} s; 0 containers, 0 networks, 0 volumes left")
