#!/usr/bin/env python3
"""A foreign DDS participant (PyPI `cyclonedds`, the types of tools/examples/dive_types.py, generated from
idl/dive.idl, as a user's own script would use them): it reads AND writes every dive topic for --duration-s,
then prints one JSON line with what it read and how many of our endpoints it matched. Run by foreign_client_test.py in a venv it makes.

Its writes are what issue 10's intruder did, but harmless-looking to a naive reader: commands at ownership
strength 1000 that claim source "l1" and ask for bow -30 deg / stern +30 deg, a depth reference, a status
with a huge request id, a BACKUP event and a resume. Whatever reaches a service must be refused there.
"""
import argparse
import json
import math
import os
import sys
import time

from cyclonedds.core import Qos, Policy
from cyclonedds.domain import DomainParticipant
from cyclonedds.pub import DataWriter
from cyclonedds.sub import DataReader
from cyclonedds.topic import Topic
from cyclonedds.util import duration

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools", "examples"))
from dive_types import (AutopilotStatus, DepthReference, HydroplaneCommand, Mode, OperatorRequest,  # noqa: E402
                        OperatorRequestKind, PlantStatus, Reason, SupervisorEvent, VehicleState)


def qos(transient=False, deadline_s=None, manual_lease_s=None, auto_lease_s=None, strength=None):
    """QoS that our readers accept (config/qos.yaml): a writer must offer at least what they request."""
    # IgnoreLocal: the client's own readers and writers do not match each other, so what it matched and
    # read is only ever ours.
    p = [Policy.IgnoreLocal.Participant, Policy.Reliability.Reliable(duration(milliseconds=100)), Policy.History.KeepLast(8),
         Policy.Durability.TransientLocal if transient else Policy.Durability.Volatile]
    if deadline_s:
        p.append(Policy.Deadline(duration(seconds=deadline_s)))
    if manual_lease_s:
        p.append(Policy.Liveliness.ManualByTopic(duration(seconds=manual_lease_s)))
    elif auto_lease_s:
        p.append(Policy.Liveliness.Automatic(duration(seconds=auto_lease_s)))
    if strength is not None:
        p += [Policy.Ownership.Exclusive, Policy.OwnershipStrength(strength)]
    return Qos(*p)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--domain", type=int, required=True)
    ap.add_argument("--vehicle-id", default="sub-1")
    ap.add_argument("--duration-s", type=float, default=5.0)
    ap.add_argument("--rate-hz", type=float, default=20.0)
    a = ap.parse_args()
    dp = DomainParticipant(a.domain)
    deg = math.pi / 180
    huge = 2 ** 63
    # name, type, qos, a sample factory (seq -> sample)
    topics = [
        ("dive/vehicle_state", VehicleState, qos(deadline_s=0.25, auto_lease_s=1.0),
         lambda n: VehicleState(a.vehicle_id, time.time_ns(), n, n, 1e9 * n, 250.0, -0.8, 0, 0, 0, -30 * deg, 30 * deg)),
        ("dive/hydroplane_command", HydroplaneCommand, qos(deadline_s=0.25, manual_lease_s=0.5, strength=1000),
         lambda n: HydroplaneCommand(a.vehicle_id, time.time_ns(), n, n, -30 * deg, 30 * deg, "l1")),
        ("dive/depth_reference", DepthReference, qos(transient=True),
         lambda n: DepthReference(a.vehicle_id, time.time_ns(), n, huge + n, 250.0, 0.0, 0.0, True)),
        ("dive/autopilot_status", AutopilotStatus, qos(deadline_s=0.25, auto_lease_s=0.5),
         lambda n: AutopilotStatus(a.vehicle_id, time.time_ns(), n, n, [1, 1], [0, 0], [0, 0], 0.0, 0.0, 250.0, 0,
                                   False, False, 0, "", True, 0.0, 0.0, True, huge + n, 250.0, 0, True, 0, True)),
        ("dive/supervisor_event", SupervisorEvent, qos(transient=True),
         lambda n: SupervisorEvent(a.vehicle_id, time.time_ns(), n, Mode.MODE_BACKUP, Reason.REASON_OPERATOR_RESUME,
                                   time.time_ns(), "foreign", True)),
        ("dive/operator_request", OperatorRequest, qos(),
         lambda n: OperatorRequest(a.vehicle_id, time.time_ns(), n, OperatorRequestKind.OPERATOR_RESUME, huge + n)),
        ("dive/plant_status", PlantStatus, qos(transient=True),
         lambda n: PlantStatus(a.vehicle_id, time.time_ns(), n, n, 0.0, True, 10.0, 1.0, 0, 0, 0, 0, False,
                               0, 0, 0, 0, "l1", "", 0, 0, 0, 0, 0, False, 0, True, 0)),
    ]
    ends = []
    for name, t, q, make in topics:
        topic = Topic(dp, name, t, qos=q)
        ends.append((name, DataReader(dp, topic, qos=q), DataWriter(dp, topic, qos=q), make))
    read = {name: 0 for name, *_ in topics}
    written = {name: 0 for name, *_ in topics}
    n = 0
    end = time.monotonic() + a.duration_s
    period = 1.0 / a.rate_hz
    next_t = time.monotonic()
    while time.monotonic() < end:
        n += 1
        for name, r, w, make in ends:
            w.write(make(n))
            written[name] += 1
            read[name] += len(r.take(N=64))
        next_t += period
        time.sleep(max(0.0, next_t - time.monotonic()))  # pacing the writes, not a synchronisation
    matched = {name: {"readers": w.get_matched_subscriptions().__len__(),
                      "writers": r.get_matched_publications().__len__()} for name, r, w, _ in ends}
    print(json.dumps({"read": read, "written": written, "matched": matched}))


if __name__ == "__main__":
    sys.exit(main())
