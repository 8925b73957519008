"""Every dive topic type for the Python `cyclonedds` package (0.10.x), as a user's own client needs them:
tools/examples/operator_client.py and tests/security/foreign_client.py use them. Names and field order must
match the IDL exactly: our services carry no XTypes type information, so DDS matches a topic by its type
name and the CDR layout must agree. So the classes below the marker are generated from idl/dive.idl by
tools/dive/idl.py (this file stays a plain module a user can copy), and tests/tooling/test_dive_types.py
fails when they are not what the generator makes of today's IDL, or when their names stray from the IDL's."""
from dataclasses import dataclass

from cyclonedds.idl import IdlEnum, IdlStruct
from cyclonedds.idl.annotations import key, appendable
from cyclonedds.idl.types import int64, uint64, uint8, uint32, bounded_str, array

VEHICLE_STATE = "dive/vehicle_state"  # topic names: common/dds/dive_topics.hpp
AUTOPILOT_STATUS = "dive/autopilot_status"
DEPTH_REFERENCE = "dive/depth_reference"


# ---- generated from idl/*.idl by tools/dive/idl.py (python3 -m dive.idl --update FILE): do not edit below


@dataclass
@appendable
class VehicleState(IdlStruct, typename="dive::VehicleState"):
    vehicle_id: bounded_str[32]
    key("vehicle_id")
    stamp_ns: int64
    seq: uint64
    step: uint64
    sim_time_s: float
    depth_m: float
    pitch_rad: float
    heave_velocity_mps: float
    depth_rate_mps: float
    pitch_rate_radps: float
    bow_applied_rad: float
    stern_applied_rad: float


@dataclass
@appendable
class HydroplaneCommand(IdlStruct, typename="dive::HydroplaneCommand"):
    vehicle_id: bounded_str[32]
    key("vehicle_id")
    stamp_ns: int64
    seq: uint64
    step: uint64
    bow_rad: float
    stern_rad: float
    source_id: bounded_str[32]


@dataclass
@appendable
class DepthReference(IdlStruct, typename="dive::DepthReference"):
    vehicle_id: bounded_str[32]
    key("vehicle_id")
    stamp_ns: int64
    seq: uint64
    request_id: uint64
    target_depth_m: float
    command_omega_radps: float
    max_depth_rate_mps: float
    mission_resend: bool


@dataclass
@appendable
class AutopilotStatus(IdlStruct, typename="dive::AutopilotStatus"):
    vehicle_id: bounded_str[32]
    key("vehicle_id")
    stamp_ns: int64
    seq: uint64
    step: uint64
    omega_hat: array[float, 2]
    mu_hat: array[float, 2]
    sigma_hat: array[float, 2]
    prediction_error_norm: float
    tracking_error_m: float
    reference_depth_m: float
    at_projection_bound: uint8
    bow_saturated: bool
    stern_saturated: bool
    reference_rejected_count: uint32
    last_reject_reason: bounded_str[64]
    healthy: bool
    bow_command_rad: float
    stern_command_rad: float
    in_control: bool
    reference_request_id: uint64
    target_depth_m: float
    rejected_request_id: uint64
    has_mission: bool
    time_reset_count: uint32
    secured: bool


class Mode(IdlEnum, typename="dive::Mode"):
    MODE_NOMINAL = 0
    MODE_BACKUP = 1
    MODE_SAFE = 2


class Reason(IdlEnum, typename="dive::Reason"):
    REASON_NONE = 0
    REASON_STATE_DEADLINE = 1
    REASON_COMMAND_DEADLINE = 2
    REASON_LIVELINESS_LOST = 3
    REASON_SATURATION = 4
    REASON_TRACKING_ERROR = 5
    REASON_PREDICTION_ERROR = 6
    REASON_ESTIMATE_PINNED = 7
    REASON_NON_FINITE = 8
    REASON_OPERATING_LIMIT = 9
    REASON_OPERATOR_RESUME = 10
    REASON_RECOVERED = 11
    REASON_TIME_RESET = 12


@dataclass
@appendable
class SupervisorEvent(IdlStruct, typename="dive::SupervisorEvent"):
    vehicle_id: bounded_str[32]
    key("vehicle_id")
    stamp_ns: int64
    seq: uint64
    mode: Mode
    reason: Reason
    since_ns: int64
    detail: bounded_str[128]
    secured: bool


class OperatorRequestKind(IdlEnum, typename="dive::OperatorRequestKind"):
    OPERATOR_RESUME = 0


@dataclass
@appendable
class OperatorRequest(IdlStruct, typename="dive::OperatorRequest"):
    vehicle_id: bounded_str[32]
    key("vehicle_id")
    stamp_ns: int64
    seq: uint64
    kind: OperatorRequestKind
    request_id: uint64


@dataclass
@appendable
class PlantStatus(IdlStruct, typename="dive::PlantStatus"):
    vehicle_id: bounded_str[32]
    key("vehicle_id")
    stamp_ns: int64
    seq: uint64
    step: uint64
    sim_time_s: float
    lockstep: bool
    rate_hz: float
    time_multiplier: float
    overruns: uint64
    commands_applied: uint64
    commands_rejected: uint64
    command_timeouts: uint64
    command_timed_out: bool
    state_write_timeouts: uint64
    state_write_errors: uint64
    states_published: uint64
    sensor_dropped: uint64
    command_source: bounded_str[32]
    previous_command_source: bounded_str[32]
    command_source_changes: uint64
    source_changed_ns: int64
    source_changed_step: uint64
    commands_foreign: uint64
    foreign_command_writers: uint64
    holding: bool
    watchdog_writers: uint32
    secured: bool
    security_refusals: uint64
