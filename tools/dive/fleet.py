"""A fleet of vehicles on one DDS domain (issue 12): which process serves which vehicles, the processes'
CPU and memory, and the fleet's own account of itself (`divectl watch --fleet --duration-s S --json`).

A layout is a list of (service, vehicles, process name): e.g. the fault-isolation test runs the plant and
the watchdog for ten vehicles in one process each, the autopilot for nine of them in one process and the
victim's autopilot in its own. `per_service_layout` and `per_vehicle_layout` are the two designs measured
in docs/fleet.md.
"""
import json
import os
import subprocess
import time

from .harness import DIVECTL_GRACE_S, Services, service_env

SERVICES = ("dive-plant", "dive-autopilot", "dive-watchdog")
CLOCK_TICKS_PER_S = os.sysconf("SC_CLK_TCK")
PAGE_BYTES = os.sysconf("SC_PAGE_SIZE")


def vehicle_ids(n, prefix="sub"):
    """sub1..subN, the ids `--vehicles sub1..subN` names."""
    return [f"{prefix}{i}" for i in range(1, n + 1)]


def vehicles_arg(ids):
    """The --vehicles value for `ids` (a list; a contiguous subN range is written as one)."""
    return ",".join(ids)


def per_service_layout(ids, own_autopilot=()):
    """One process per service for every vehicle; each id in own_autopilot gets an autopilot of its own."""
    shared = [v for v in ids if v not in own_autopilot]
    layout = [("dive-plant", ids, "plant"), ("dive-watchdog", ids, "watchdog")]
    if shared:
        layout.append(("dive-autopilot", shared, "autopilot"))
    layout += [("dive-autopilot", [v], f"autopilot-{v}") for v in own_autopilot]
    return layout


def per_vehicle_layout(ids):
    """The design before issue 12: every vehicle its own plant, autopilot and watchdog process."""
    return [(service, [v], f"{service.removeprefix('dive-')}-{v}") for v in ids for service in SERVICES]


def process_times(pid):
    """(CPU seconds used so far, resident bytes) of a live process, from /proc."""
    with open(f"/proc/{pid}/stat") as f:
        fields = f.read().rsplit(")", 1)[1].split()
    cpu_s = (int(fields[11]) + int(fields[12])) / CLOCK_TICKS_PER_S  # utime, stime (fields 14, 15)
    with open(f"/proc/{pid}/statm") as f:
        rss_bytes = int(f.read().split()[1]) * PAGE_BYTES
    return cpu_s, rss_bytes


class Fleet(Services):
    """The processes of a layout on a private domain, realtime (plant_args choose the clock)."""

    def __init__(self, bin_dir, config, layout, plant_args=(), log_dir=None, loopback=True, extra_env=None):
        env = service_env(config, None, loopback)
        env.update(extra_env or {})
        super().__init__(bin_dir, env, log_dir)
        self.config, self.layout, self.plant_args = config, layout, list(plant_args)
        self.names = {}
        try:
            for service, ids, name in layout:
                self.start_process(service, ids, name)
        except BaseException:
            self.kill_all()
            raise

    def start_process(self, service, ids, name):
        args = ["--vehicles", vehicles_arg(ids)]
        if service == "dive-plant":
            args += self.plant_args
        path = os.path.join(self.log_dir, f"{name}.log")
        with open(path, "a") as log:
            p = subprocess.Popen([self.exe(service), *args], env=self.env, stdout=log, stderr=log)
        self.procs[name], self.logs[name], self.names[name] = p, path, (service, ids)
        return p

    def restart(self, name):
        service, ids = self.names[name]
        return self.start_process(service, ids, name)

    def divectl_vehicle(self, vehicle, *argv, timeout=120):
        return self.divectl("--vehicle", vehicle, *argv, timeout=timeout)

    def fleet_summary(self, duration_s, vehicles=None):
        """`divectl watch --fleet --duration-s S --json`: the fleet's final account, as a dict."""
        argv = ["watch", "--fleet", "--duration-s", str(duration_s), "--json"]
        if vehicles:
            argv += ["--vehicles", vehicles_arg(vehicles)]
        r = self.divectl(*argv, timeout=duration_s + DIVECTL_GRACE_S)
        assert r.returncode == 0, f"divectl watch --fleet: exit {r.returncode}: {r.stderr[-2000:]}"
        return json.loads(r.stdout.strip().splitlines()[-1])

    def start_fleet_watch(self, duration_s, vehicles=None):
        """The same in the background (Popen; read its stdout when it exits) while the test acts."""
        argv = [self.exe("divectl"), "watch", "--fleet", "--duration-s", str(duration_s), "--json"]
        if vehicles:
            argv += ["--vehicles", vehicles_arg(vehicles)]
        return subprocess.Popen(argv, env=self.env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)

    def usage(self, window_s):
        """{process name: {cpu_pct_of_core, rss_mib}} over window_s of wall time (processes alive throughout)."""
        live = {name: p.pid for name, p in self.procs.items() if p.poll() is None}
        first = {name: process_times(pid) for name, pid in live.items()}
        t0 = time.monotonic()
        time.sleep(window_s)  # a measurement window, not synchronisation
        wall_s = time.monotonic() - t0
        out = {}
        for name, pid in live.items():
            cpu_s, rss = process_times(pid)
            out[name] = {"cpu_pct_of_core": 100.0 * (cpu_s - first[name][0]) / wall_s, "rss_mib": rss / 2**20}
        return out

    def status_for(self, vehicle, timeout=60):
        """`divectl --vehicle V status --json` as a dict (None when divectl printed nothing)."""
        r = self.divectl_vehicle(vehicle, "status", "--json", timeout=timeout)
        return json.loads(r.stdout) if r.stdout.strip() else None
