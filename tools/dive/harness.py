"""The one process harness: start the dive services on a private DDS domain, secured with the keystore
(DIVE_KEYSTORE), watch the vehicle through `divectl watch --json`, read `divectl status --json`, wait on
conditions with timeouts (never fixed sleeps) and keep every service's log in one file.

  Services  processes + environment + divectl; what the integration tests drive (plant, autopilot)
  Vehicle   plant, autopilot, watchdog (and optionally the recorder) with a divectl watch; what the
            soak runner, the failover, security tests and the failover bench drive
  argument_parser, run_case  the command line every process-level test (tests/*/*_test.py) shares
"""
import argparse
import json
import os
import re
import signal
import subprocess
import sys
import threading
import time

from .domain import claim_domain

TRUE_WORDS = ("1", "true", "yes", "on")
# How long a divectl run may outlast its own --timeout-s (discovery, then the exit) before it counts as hung.
DIVECTL_GRACE_S = 60


def insecure(env):
    return env.get("DIVE_INSECURE", "").lower() in TRUE_WORDS


def credentials_problem(env):
    """Why the services would refuse to start (exit 2, each with the reason in its log), said once
    here; None when the environment has a keystore or asks for an unsecured run."""
    if env.get("DIVE_KEYSTORE") or insecure(env):
        return None
    return ("no DIVE_KEYSTORE: the services run secured; make one with `tools/dive-keystore init DIR` and "
            "export DIVE_KEYSTORE=DIR (or DIVE_INSECURE=1 to run unsecured)")


def service_env(config, domain=None, loopback=True, base=None):
    """Environment of every process of one vehicle: its DDS domain, its config directory and the shipped
    Cyclone configuration; loopback (the default) pins Cyclone to `lo` unless the caller's environment
    names an interface itself. Unpinned, Cyclone picks eth0 and sends every sample by multicast: traffic
    off the host, and each participant receives every packet of the domain (a 600 s calm soak took
    19.7 s of wall time that way against 13.2 s on lo, 2026-12-17)."""
    env = dict(os.environ if base is None else base, DIVE_DOMAIN=str(domain if domain is not None else claim_domain()),
               DIVE_CONFIG=config, CYCLONEDDS_URI="file://" + os.path.join(config, "cyclonedds.xml"))
    if loopback and not env.get("DIVE_DDS_INTERFACE"):
        env.update(DIVE_DDS_AUTODETERMINE="false", DIVE_DDS_INTERFACE="lo")
    return env


def wait_until(what, probe, timeout):
    """Calls probe() until it returns something truthy or `timeout` s pass. Each probe is expected to
    block on something (a divectl run waits for discovery and data), so there is no sleep here."""
    deadline, last = time.monotonic() + timeout, None
    while time.monotonic() < deadline:
        last = probe()
        if last:
            return last
    raise AssertionError(f"timed out after {timeout} s waiting for {what} (last: {last})")


def argument_parser(cases=None, required=(), description=None):
    """The command line of a process-level test: --bin-dir (the build tree's services/) and --config (the
    config directory), each option in `required` (a value it must be given) and, with `cases` (functions of
    the parsed arguments), a first argument naming the case to run. Further options: add_argument."""
    p = argparse.ArgumentParser(description=description)
    if cases is not None:
        p.add_argument("case", choices=[case.__name__ for case in cases])
    for option in ("--bin-dir", "--config", *required):
        p.add_argument(option, required=True)
    return p


def run_case(args, cases):
    """Runs the case of `cases` that args.case names and says it passed; returns the exit code 0 (a failed
    case raises: its AssertionError and traceback are the test's report)."""
    next(case for case in cases if case.__name__ == args.case)(args)
    print(f"{args.case}: passed")
    return 0


class LogWatcher:
    """Collects a process's output lines on a thread (echoed with its name); wait_for() blocks on a
    condition variable until a line matches, the process closes its output, or the timeout passes."""

    def __init__(self, stream, name, echo=sys.stdout):
        self.lines, self.closed, self.name, self.echo = [], False, name, echo
        self.cond = threading.Condition()
        self.thread = threading.Thread(target=self._pump, args=(stream,), daemon=True)
        self.thread.start()

    def _pump(self, stream):
        for line in stream:
            if self.echo:
                self.echo.write(f"[{self.name}] {line}")
            with self.cond:
                self.lines.append(line.rstrip("\n"))
                self.cond.notify_all()
        with self.cond:
            self.closed = True
            self.cond.notify_all()

    def find(self, pattern):
        with self.cond:
            return [m for m in (re.search(pattern, line) for line in self.lines) if m]

    def wait_for(self, pattern, timeout):
        rx = re.compile(pattern)
        with self.cond:
            self.cond.wait_for(lambda: self.closed or any(rx.search(line) for line in self.lines), timeout)
            return next((m for m in (rx.search(line) for line in self.lines) if m), None)

    def join(self, timeout):
        self.thread.join(timeout)


class Services:
    """Service processes of one vehicle sharing one environment. Logs go to log_dir/<name>[suffix].log
    (a restart appends, so one file tells a service's whole story) or, with capture, through a
    LogWatcher (self.logs[name] is then the watcher)."""

    def __init__(self, bin_dir, env, log_dir=None):
        self.bin, self.env = bin_dir, env
        self.log_dir = log_dir or "/tmp"
        self.procs, self.logs = {}, {}
        problem = credentials_problem(env)
        if problem:
            raise SystemExit(f"harness: {problem}")

    @property
    def domain(self):
        return int(self.env["DIVE_DOMAIN"])

    def exe(self, name):
        return os.path.join(self.bin, name, name)

    def log_path(self, name, suffix=""):
        default = f"{name}-{self.env['DIVE_DOMAIN']}" if self.log_dir == "/tmp" else name
        return os.path.join(self.log_dir, f"{default}{suffix}.log")

    def start(self, name, args=(), capture=False, inherit=False, log_suffix="", **popen):
        """Starts bin_dir/name/name; returns the Popen. Its output goes to its log file, or with
        capture=True (stdout and stderr merged: spdlog writes to stdout, Cyclone to stderr) into a
        LogWatcher, or with inherit=True to this process's own output (a ctest log)."""
        argv = [self.exe(name), *args]
        if capture:
            p = subprocess.Popen(argv, env=self.env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, **popen)
            self.logs[name] = LogWatcher(p.stdout, name)
        elif inherit:
            p = subprocess.Popen(argv, env=self.env, **popen)
        else:
            path = self.log_path(name, log_suffix)
            with open(path, "a" if self.logs.get(name) == path else "w") as log:  # the child keeps its own copy
                p = subprocess.Popen(argv, env=self.env, stdout=log, stderr=log, **popen)
            self.logs[name] = path
        self.procs[name] = p
        return p

    def divectl(self, *argv, timeout=200):
        return subprocess.run([self.exe("divectl"), *argv], env=self.env, capture_output=True, text=True,
                              timeout=timeout)

    def fly_to(self, depth_m, timeout_s, what="a manoeuvre"):
        """`divectl depth <depth_m> --wait --json`: asks for the depth and waits until the vehicle settles
        there (divectl's own deadline timeout_s); fails naming `what` unless it settled (exit 0). Returns
        divectl's result, whose last line is the manoeuvre's JSON figures."""
        r = self.divectl("depth", str(depth_m), "--wait", "--json", "--timeout-s", str(timeout_s),
                         timeout=timeout_s + DIVECTL_GRACE_S)
        assert r.returncode == 0, f"{what}: divectl depth {depth_m} exit {r.returncode}: {r.stdout} {r.stderr}"
        return r

    def status_with_rc(self, timeout=60):
        """`divectl status --json` as (exit code, dict or None)."""
        r = self.divectl("status", "--json", timeout=timeout)
        return r.returncode, (json.loads(r.stdout) if r.stdout.strip() else None)

    def status(self, timeout=60):
        """`divectl status --json` as a dict (None when divectl printed nothing)."""
        return self.status_with_rc(timeout)[1]

    def plant_status(self):
        """The plant's own PlantStatus (counters, command source) from divectl status, or None."""
        st = self.status_with_rc()[1]
        return st.get("plant_status") if st else None

    def state(self):
        """One VehicleState (divectl watch --once --json), as a dict."""
        r = self.divectl("watch", "--once", "--json", timeout=60)
        assert r.returncode == 0, (r.returncode, r.stderr)
        return json.loads(r.stdout.strip().splitlines()[-1])

    def alive(self):
        """{service name: still running} for every service started (a restarted one: its latest process)."""
        return {name: p.poll() is None for name, p in self.procs.items()}

    def assert_alive(self, when):
        """Fails, naming each service that has exited with its exit code and log, unless every service
        started is still running; `when` says at which point of the test. Returns alive()."""
        state = self.alive()
        dead = [f"{name} (exit {self.procs[name].returncode}, {self._log_place(name)})"
                for name, running in state.items() if not running]
        assert not dead, f"{when}: a service died: {', '.join(dead)}"
        return state

    def _log_place(self, name):
        log = self.logs.get(name)
        if isinstance(log, LogWatcher):
            return "its output above"
        return f"log {log}" if log else "its output in the test's own"

    def signal(self, name, sig):
        self.procs[name].send_signal(sig)

    def stop(self, names=None, timeout=10, check=False, one_by_one=False):
        """SIGTERM (after a SIGCONT, in case it is paused) to the named services (default: all, in start
        order), then waits for each; a service still running after `timeout` is killed. one_by_one waits
        for each exit before the next SIGTERM (the watchdog before the autopilot, so its stop is not
        judged a fault; the recorder after the plant, so the plant's last status is recorded).
        check=True asserts a clean exit 0."""
        names = list(self.procs) if names is None else names
        for group in ([[n] for n in names] if one_by_one else [names]):
            for name in group:
                p = self.procs[name]
                if p.poll() is None:
                    p.send_signal(signal.SIGCONT)
                    p.terminate()
            for name in group:
                self._reap(name, timeout, check)
        for log in self.logs.values():
            if isinstance(log, LogWatcher):
                log.join(10)

    def _reap(self, name, timeout, check):
        p = self.procs[name]
        try:
            rc = p.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            p.kill()
            p.wait(timeout=10)
            if check:
                raise
            return
        if check:
            assert rc == 0, f"{name} exited with {rc}"

    def kill_all(self):
        for p in self.procs.values():
            if p.poll() is None:
                p.kill()


class Vehicle(Services):
    """dive-plant, dive-autopilot and dive-watchdog (and dive-record with recorder_dir) on a private
    domain, and `divectl watch --json` at watch_rate_hz. wait_for() waits on the latest sample.
    keep_samples=False keeps only the latest one (hour-long soaks)."""

    def __init__(self, bin_dir, config, plant_args=(), domain=None, multiplier=5, mode="realtime",
                 recorder_dir=None, log_dir=None, watch_rate_hz=100, keep_samples=True, loopback=True, extra_env=None,
                 watch_autopilot=False):
        env = service_env(config, domain, loopback)
        env.update(extra_env or {})
        super().__init__(bin_dir, env, log_dir)
        self.config = config
        clock = ["--mode", "realtime", "--time-multiplier", str(multiplier)] if mode == "realtime" else ["--mode", mode]
        self.plant_args = [*clock, *plant_args]
        self.recorder_args = ["--out", recorder_dir] if recorder_dir else None
        # With the recorder, first, every service writes nothing before the recorder's readers match its
        # writers (node/recorder_wait.hpp): from the plant's first state, and from a restarted autopilot's or
        # watchdog's first answer, the recording holds every sample each writer wrote.
        wait = ["--wait-for-recorder"] if recorder_dir else []
        self.service_args = {"dive-record": self.recorder_args or [], "dive-plant": [*self.plant_args, *wait],
                             "dive-autopilot": wait, "dive-watchdog": wait}
        self.samples, self.latest, self.keep_samples = [], None, keep_samples  # samples: (wall_ns, state)
        self.cond = threading.Condition()
        try:
            for name in ["dive-record"] * bool(recorder_dir) + ["dive-plant", "dive-autopilot", "dive-watchdog"]:
                self.start(name, self.service_args[name])
            self.watch = subprocess.Popen([self.exe("divectl"), "watch", "--json", "--rate-hz", str(watch_rate_hz),
                                           *(["--autopilot"] if watch_autopilot else [])],
                                          env=self.env, stdout=subprocess.PIPE, text=True)
        except BaseException:
            self.kill_all()
            raise
        threading.Thread(target=self._read_watch, daemon=True).start()

    def start(self, name, args=None, **kwargs):
        """As Services.start; without args a service gets this vehicle's arguments for it (a restart included:
        a restarted service keeps its clock mode and waits for the recorder as the first one did)."""
        return super().start(name, self.service_args.get(name, []) if args is None else args, **kwargs)

    def _read_watch(self):
        for line in self.watch.stdout:
            try:
                s = json.loads(line)
            except ValueError:
                continue
            with self.cond:
                self.latest = s
                if self.keep_samples:
                    self.samples.append((time.time_ns(), s))
                self.cond.notify_all()

    def wait_for(self, predicate, timeout, what="a condition"):
        """Waits until predicate(latest sample) holds; returns that sample (wall_ns, state) when samples
        are kept, else the state."""
        deadline = time.monotonic() + timeout
        with self.cond:
            while True:
                if self.latest is not None and predicate(self.latest):
                    return self.samples[-1] if self.keep_samples else self.latest
                left = deadline - time.monotonic()
                if left <= 0:
                    raise AssertionError(f"timed out after {timeout} s waiting for {what}; last sample {self.latest}")
                self.cond.wait(left)

    def wait_mode(self, mode, timeout):
        return self.wait_for(lambda s: s.get("mode") == mode, timeout, f"mode {mode}")

    def samples_between(self, t0_ns, t1_ns):
        with self.cond:
            return [s for (t, s) in self.samples if t0_ns <= t <= t1_ns]

    def close(self, order=None, timeout=10, one_by_one=False):
        self.watch.terminate()
        self.stop(order, timeout, one_by_one=one_by_one)
        self.watch.wait(timeout=10)
