"""tools/dive/holds.py: a profile's commands and faults as the plant steps a sequenced soak holds at."""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools"))
from dive.holds import hold_schedule, hold_times_arg, step_of  # noqa: E402

PROFILE = {"commands": {"period_s": 600, "sequence": [{"at_s": 0, "depth_m": 29.144}, {"at_s": 300, "depth_m": 20.0}]},
           "faults": {"period_s": 1800, "events": [
               {"at_s": 100, "action": "kill", "target": "dive-autopilot", "for_s": 20},
               {"at_s": 1050, "action": "pause", "target": "dive-plant", "for_wall_s": 3}]}}


def test_the_faults_profile_over_600_s_holds_at_each_event_step():
    s = hold_schedule(PROFILE, 600.0, 20.0, 0.02)
    # start, t0 with the first command, the kill at 120 s, the restart at 140 s, the second command at
    # 320 s, the end at 620 s; the plant pause (1050 s) is beyond the run
    assert [step for step, _ in s] == [0, 1000, 6000, 7000, 16000, 31000]
    assert [a[0] for a in s[1][1]] == ["t0", "depth"] and s[1][1][1] == ("depth", 29.144)
    assert s[2][1][0][0] == "fault" and s[2][1][0][1]["target"] == "dive-autopilot"
    assert s[3][1][0][0] == "heal"
    assert s[-1][1] == [("end",)]


def test_actions_at_one_step_come_in_a_fixed_order_and_times_are_exact_steps():
    profile = {"commands": {"sequence": [{"at_s": 5, "depth_m": 10.0}]},
               "faults": {"events": [{"at_s": 5, "action": "kill", "target": "dive-watchdog", "for_s": 0.001}]}}
    s = hold_schedule(profile, 10.0, 0.0, 0.02)
    assert s[0] == (0, [("start",), ("t0",)])
    # the heal 1 ms after the fault rounds to the same step: fault, heal, then the command
    assert [a[0] for a in s[1][1]] == ["fault", "heal", "depth"]
    assert step_of(0.029, 0.02) == 1
    assert hold_times_arg([(0, []), (1000, []), (6001, [])], 0.02) == "0.0,20.0,120.02"
