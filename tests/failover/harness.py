"""Starts plant, autopilot and watchdog on a private DDS domain and records the vehicle through
`divectl watch --json`. Waits are conditions with timeouts, never fixed sleeps."""
import json
import math
import os
import signal
import subprocess
import threading
import time
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools"))
from dds_domain import claim_domain  # noqa: E402


class Vehicle:
    def __init__(self, bin_dir, config, plant_args=(), domain=None, multiplier=5):
        self.bin, self.config = bin_dir, config
        self.env = dict(os.environ, DIVE_DOMAIN=str(domain if domain is not None else claim_domain()),
                        DIVE_CONFIG=config, CYCLONEDDS_URI="file://" + os.path.join(config, "cyclonedds.xml"))
        self.logs = {}
        self.procs = {}
        self.start("dive-plant", ["--mode", "realtime", "--time-multiplier", str(multiplier), *plant_args])
        self.start("dive-autopilot")
        self.start("dive-watchdog")
        self.samples = []  # (wall_ns, state dict with mode)
        self.cond = threading.Condition()
        self.watch = subprocess.Popen([self.exe("divectl"), "watch", "--json", "--rate-hz", "100"], env=self.env,
                                      stdout=subprocess.PIPE, text=True)
        threading.Thread(target=self._read_watch, daemon=True).start()

    def exe(self, name):
        return os.path.join(self.bin, name, name)

    def start(self, name, args=()):
        log = open(f"/tmp/{name}-{self.env['DIVE_DOMAIN']}.log", "w")
        self.logs[name] = log.name
        self.procs[name] = subprocess.Popen([self.exe(name), *args], env=self.env, stdout=log, stderr=log)

    def _read_watch(self):
        for line in self.watch.stdout:
            try:
                s = json.loads(line)
            except ValueError:
                continue
            with self.cond:
                self.samples.append((time.time_ns(), s))
                self.cond.notify_all()

    def wait_for(self, predicate, timeout, what):
        """Waits until predicate(latest sample) holds; returns that sample."""
        deadline = time.monotonic() + timeout
        with self.cond:
            while True:
                if self.samples and predicate(self.samples[-1][1]):
                    return self.samples[-1]
                left = deadline - time.monotonic()
                if left <= 0:
                    last = self.samples[-1][1] if self.samples else None
                    raise AssertionError(f"timed out after {timeout} s waiting for {what}; last sample {last}")
                self.cond.wait(left)

    def divectl(self, *argv, timeout=200):
        return subprocess.run([self.exe("divectl"), *argv], env=self.env, capture_output=True, text=True,
                              timeout=timeout)

    def status(self):
        r = self.divectl("status", "--json", timeout=30)
        return json.loads(r.stdout)

    def wait_mode(self, mode, timeout):
        return self.wait_for(lambda s: s.get("mode") == mode, timeout, f"mode {mode}")

    def signal(self, name, sig):
        self.procs[name].send_signal(sig)

    def close(self):
        self.watch.terminate()
        for name, p in self.procs.items():
            if p.poll() is None:
                p.send_signal(signal.SIGCONT)
                p.terminate()
        for p in self.procs.values():
            try:
                p.wait(timeout=10)
            except subprocess.TimeoutExpired:
                p.kill()
        self.watch.wait(timeout=10)

    def samples_between(self, t0_ns, t1_ns):
        with self.cond:
            return [s for (t, s) in self.samples if t0_ns <= t <= t1_ns]


def reference_response(t, h0, h1, w=0.1):
    """The L1 reference chain's ideal depth response (s + w)^-6 from h0 to h1 (ft)."""
    if t <= 0:
        return h0
    x = w * t
    return h0 + (h1 - h0) * (1 - math.exp(-x) * sum(x ** k / math.factorial(k) for k in range(6)))
