"""The machine's own wake-up latency, beside a timing test: `cyclictest` (rt-tests) at SCHED_FIFO 99, one
thread per CPU, a 1 ms period, every wake-up later than `spike_us` recorded with its CLOCK_MONOTONIC stamp.

A thread at the highest real-time priority that does nothing but sleep can only wake late when the machine
itself stalls (the hypervisor takes the vCPU away, the kernel runs a long non-preemptible section). On the
2-vCPU VM of this project it measured up to 24 ms with compiles beside it (docs/fleet.md). A deadline miss
of the plant at the same instant is therefore the machine's, not the code's; one with no stall beside it is
the code's. Without cyclictest or the right to run SCHED_FIFO the probe is unavailable and says why."""
import re
import shutil
import subprocess

SPIKE = re.compile(r"T:\s*(\d+)\s+Spike:\s*(\d+):\s*TS:\s*(\d+)")


class MachineStallProbe:
    def __init__(self, duration_s, spike_us):
        self.proc, self.why_unavailable, self.output = None, None, ""
        exe = shutil.which("cyclictest")
        if exe is None:
            self.why_unavailable = "cyclictest not installed (package rt-tests)"
            return
        self.proc = subprocess.Popen(
            [exe, "--smp", "--priority=99", "--interval=1000", f"--duration={int(duration_s)}", "--quiet",
             f"--spike={int(spike_us)}"], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)

    def stalls(self, timeout_s=30):
        """[(CLOCK_MONOTONIC s, latency s)] of every recorded spike, once cyclictest ended."""
        if self.proc is None:
            return []
        try:
            self.output, _ = self.proc.communicate(timeout=timeout_s)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.output, _ = self.proc.communicate()
        if self.proc.returncode != 0:
            self.why_unavailable = f"cyclictest exit {self.proc.returncode}: {self.output.strip()[-300:]}"
            return []
        return [(int(ts) * 1e-6, int(lat) * 1e-6) for _, lat, ts in SPIKE.findall(self.output)]

    def available(self):
        return self.why_unavailable is None


def explained_by_stall(event_monotonic_s, late_s, stalls, window_s):
    """The stall of the machine that explains a wake-up `late_s` after its deadline at `event_monotonic_s`:
    one seen by the probe within `window_s` of it and at least half as long; None when there is none."""
    for at_s, latency_s in stalls:
        if abs(at_s - event_monotonic_s) <= window_s and latency_s >= 0.5 * late_s:
            return at_s, latency_s
    return None
