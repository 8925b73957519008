#!/usr/bin/env python3
"""Join the secured dive domain as an operator, print state and status for a few seconds, ask for a depth.
Needs cyclonedds-python built against a libddsc with DDS Security (docs/security.md, "A Python client")."""
import argparse, os, time
from cyclonedds.core import Policy, Qos
from cyclonedds.domain import DomainParticipant
from cyclonedds.pub import DataWriter
from cyclonedds.sub import DataReader
from cyclonedds.topic import Topic
from cyclonedds.util import duration
from dive_security import security_qos
from dive_types import AUTOPILOT_STATUS, DEPTH_REFERENCE, VEHICLE_STATE, AutopilotStatus, DepthReference, VehicleState

def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--keystore", default=os.environ.get("DIVE_KEYSTORE"), required="DIVE_KEYSTORE" not in os.environ)
    ap.add_argument("--enclave", default=os.environ.get("DIVE_ENCLAVE", "operator"))
    ap.add_argument("--domain", type=int, default=int(os.environ.get("DIVE_DOMAIN", "0")))
    ap.add_argument("--vehicle-id", default="sub1")  # config/services.yaml vehicle_id
    ap.add_argument("--depth-m", type=float, default=5.0)
    ap.add_argument("--watch-s", type=float, default=3.0)  # watch for this long, then as long for the reply
    a = ap.parse_args()
    dp = DomainParticipant(a.domain, qos=security_qos(os.path.join(a.keystore, "enclaves", a.enclave)))
    states = DataReader(dp, Topic(dp, VEHICLE_STATE, VehicleState))
    status = DataReader(dp, Topic(dp, AUTOPILOT_STATUS, AutopilotStatus))
    # The autopilot's reader asks for reliable, transient-local references (config/qos.yaml "reference").
    refs = DataWriter(dp, Topic(dp, DEPTH_REFERENCE, DepthReference), qos=Qos(
        Policy.Reliability.Reliable(duration(milliseconds=100)), Policy.Durability.TransientLocal))
    end = time.monotonic() + a.watch_s
    while time.monotonic() < end:
        for s in states.take(N=64)[-1:]:
            print(f"state t={s.sim_time_s:.2f} s depth {s.depth_m:.2f} m pitch {s.pitch_rad:+.3f} rad")
        for s in status.take(N=64)[-1:]:
            print(f"status in_control={s.in_control} healthy={s.healthy} target {s.target_depth_m:.2f} m")
        time.sleep(0.5)  # a print rate for people, not a synchronisation
    request_id = time.time_ns()  # like divectl: the autopilot echoes it in AutopilotStatus.reference_request_id
    refs.write(DepthReference(a.vehicle_id, time.time_ns(), 1, request_id, a.depth_m, 0.0, 0.0, False))
    end = time.monotonic() + a.watch_s
    while time.monotonic() < end:
        for s in status.take(N=256):
            if request_id in (s.reference_request_id, s.rejected_request_id):
                ok = s.reference_request_id == request_id
                print(f"depth {a.depth_m} m", "accepted" if ok else f"rejected: {s.last_reject_reason}")
                return 0 if ok else 1
        time.sleep(0.1)
    print("depth request not acknowledged (is the autopilot running on this domain?)")
    return 1


if __name__ == "__main__":
    raise SystemExit(main())
