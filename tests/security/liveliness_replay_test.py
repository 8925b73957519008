#!/usr/bin/env python3
"""A replayed liveliness assertion does not keep a dead autopilot alive. DDS Security never protects a
participant's announcement (SPDP), and Cyclone renews a peer's automatic lease on every one it receives, so an
attacker on the wire can replay a killed autopilot's announcement to keep its status writer's liveliness up.
The watchdog must see through it: its verdict on a dead autopilot is the status deadline, which needs samples
only the session keys make.

The secured vehicle (realtime 5x) runs until NOMINAL; the test listens on `lo` (AF_PACKET, root), restarts the
autopilot (kill -9, start) and keeps the RTPS announcements the new autopilot process sends (its UDP sockets,
from /proc). Then it kills the autopilot again and, for REPLAY_S, re-sends those announcements to the ports
they went to every REPLAY_PERIOD_S. Asserted: the watchdog goes BACKUP within DETECTION_LIMIT_S of the kill
and stays out of NOMINAL for the rest of the replay.

  liveliness_replay_test.py --bin-dir B --config C      (exits 77 without root: AF_PACKET needs CAP_NET_RAW)
"""
import os
import signal
import socket
import struct
import sys
import threading
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools"))
from dive.harness import Vehicle, argument_parser  # noqa: E402

SKIP = 77
REPLAY_S = 10.0
REPLAY_PERIOD_S = 0.02     # 25 replays per 0.5 s automatic lease of the status writer
# The status deadline (config/qos.yaml autopilot_status, 0.25 s) plus the watchdog's cycle and divectl watch's
# sample period, with room for a loaded machine; a verdict that waited for a replayed lease would never come.
DETECTION_LIMIT_S = 1.0
SPDP_WRITER = b"\x00\x01\x00\xc2"   # ENTITYID_SPDP_BUILTIN_PARTICIPANT_WRITER
SRTPS_PREFIX = 0x33                 # a protected (signed) RTPS message starts with this submessage


def udp_ports_of(pid):
    """The local UDP ports of the sockets process `pid` holds (/proc/net/udp{,6} inodes against its fds)."""
    inodes = set()
    for fd in os.listdir(f"/proc/{pid}/fd"):
        try:
            target = os.readlink(f"/proc/{pid}/fd/{fd}")
        except OSError:
            continue
        if target.startswith("socket:["):
            inodes.add(target[8:-1])
    ports = set()
    for table in ("/proc/net/udp", "/proc/net/udp6"):
        with open(table) as f:
            next(f)
            for line in f:
                fields = line.split()
                if fields[9] in inodes:
                    ports.add(int(fields[1].rsplit(":", 1)[1], 16))
    return ports


class Listener:
    """Every RTPS datagram on lo: (source port, destination port, payload), deduplicated (lo shows each twice)."""

    def __init__(self):
        self.sock = socket.socket(socket.AF_PACKET, socket.SOCK_RAW, socket.ntohs(0x0003))
        self.sock.bind(("lo", 0))
        self.sock.settimeout(0.1)
        self.seen, self.packets, self.running = set(), [], True
        self.lock = threading.Lock()
        self.thread = threading.Thread(target=self.run, daemon=True)
        self.thread.start()

    def run(self):
        while self.running:
            try:
                frame = self.sock.recv(65535)
            except socket.timeout:
                continue
            if frame[12:14] != b"\x08\x00":
                continue
            ip = frame[14:]
            ihl = (ip[0] & 0x0F) * 4
            if ip[9] != 17:
                continue
            sport, dport = struct.unpack("!HH", ip[ihl:ihl + 4])
            payload = bytes(ip[ihl + 8:])
            if payload[:4] != b"RTPS" or (sport, dport, payload) in self.seen:
                continue
            with self.lock:
                self.seen.add((sport, dport, payload))
                self.packets.append((sport, dport, payload))

    def close(self):
        self.running = False
        self.thread.join(timeout=5)
        self.sock.close()

    def announcements_from(self, ports):
        """The unprotected SPDP messages sent from `ports`: [(destination port, payload)]."""
        with self.lock:
            return [(d, p) for (s, d, p) in self.packets
                    if s in ports and len(p) > 20 and p[20] != SRTPS_PREFIX and SPDP_WRITER in p]


def main(a):
    if os.geteuid() != 0:
        print("SKIPPED liveliness_replay_test: needs root (a raw AF_PACKET socket on lo)")
        return SKIP
    v = Vehicle(a.bin_dir, a.config, mode="realtime", multiplier=5)
    listener = None
    try:
        v.wait_mode("NOMINAL", 90)
        listener = Listener()
        v.signal("dive-autopilot", signal.SIGKILL)
        v.procs["dive-autopilot"].wait(timeout=10)
        v.wait_mode("BACKUP", 30)
        autopilot = v.start("dive-autopilot")
        v.wait_mode("NOMINAL", 120)
        ports = udp_ports_of(autopilot.pid)
        announcements = listener.announcements_from(ports)
        prefixes = {p[8:20].hex() for _, p in announcements}
        print(f"restarted autopilot: UDP ports {sorted(ports)}, {len(announcements)} announcement(s) captured, "
              f"GUID prefix {prefixes}, to ports {sorted({d for d, _ in announcements})}")
        assert announcements and len(prefixes) == 1, "no announcement of the restarted autopilot captured"

        replay = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        sent = 0
        stop = threading.Event()

        def replaying():
            nonlocal sent
            while not stop.is_set():
                for port, payload in announcements:
                    replay.sendto(payload, ("127.0.0.1", port))
                    sent += 1
                stop.wait(REPLAY_PERIOD_S)

        t_kill = time.monotonic()
        v.signal("dive-autopilot", signal.SIGKILL)
        thread = threading.Thread(target=replaying, daemon=True)
        thread.start()
        try:
            v.wait_mode("BACKUP", REPLAY_S)
            detected_s = time.monotonic() - t_kill
            t_end = t_kill + REPLAY_S
            modes = set()
            while time.monotonic() < t_end:
                v.wait_for(lambda s: True, 5, "a watch sample")
                modes.add(v.latest.get("mode"))
        finally:
            stop.set()
            thread.join(timeout=5)
            replay.close()
        print(f"kill -9 with the announcement replayed ({sent} sent over {REPLAY_S} s): BACKUP after "
              f"{detected_s:.3f} s, modes during the replay {sorted(modes)}")
        assert sent > REPLAY_S / REPLAY_PERIOD_S / 2, f"the replay did not run: {sent} sent"
        assert detected_s <= DETECTION_LIMIT_S, f"detection took {detected_s:.3f} s with the replay"
        assert "NOMINAL" not in modes, f"the replay brought the dead autopilot back: {modes}"
        print("liveliness_replay_test: PASS")
        return 0
    finally:
        if listener:
            listener.close()
        v.close()


if __name__ == "__main__":
    sys.exit(main(argument_parser().parse_args()))
