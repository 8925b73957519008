"""tools/dive/replay.py: the first step at which two recorded trajectories part."""
from dive.replay import TRAJECTORY, compared_range, first_difference, trajectory_by_step

HEADER = "recv_ns,writer,vehicle_id,seq,stamp_ns,step,sim_time_s,depth_m,pitch_rad,heave_velocity_mps," \
         "depth_rate_mps,pitch_rate_radps,bow_applied_rad,stern_applied_rad\n"


def write(tmp_path, name, rows):
    path = tmp_path / name
    path.write_text(HEADER + "".join(f"{i},1,sub1,{i},{i},{r}\n" for i, r in enumerate(rows)))
    return str(path)


def test_identical_trajectories_have_no_difference(tmp_path):
    rows = ["0,0,20,0,0,0,0,0,0", "1,0.02,20.01,0,0.001,0.002,0,-0.07,0.12"]
    a = trajectory_by_step(write(tmp_path, "a.csv", rows))
    assert first_difference(a, trajectory_by_step(write(tmp_path, "b.csv", rows))) is None


def test_a_resent_state_counts_once_and_the_first_differing_field_is_named(tmp_path):
    a = trajectory_by_step(write(tmp_path, "a.csv", ["0,0,20,0,0,0,0,0,0", "0,0,20,0,0,0,0,0,0",  # re-sent step 0
                                                      "1,0.02,20.01,0,0.001,0.002,0,-0.07,0.12"]))
    b = trajectory_by_step(write(tmp_path, "b.csv", ["0,0,20,0,0,0,0,0,0", "1,0.02,20.01,0,0.001,0.002,0,-0.07,0.13"]))
    assert len(a) == 2
    assert first_difference(a, b) == {"step": 1, "field": TRAJECTORY[-1], "recorded": "0.12", "replayed": "0.13",
                                      "sim_time_s": "0.02"}


def test_a_step_missing_inside_the_common_span_is_a_difference(tmp_path):
    a = trajectory_by_step(write(tmp_path, "a.csv", ["0,0,20,0,0,0,0,0,0", "1,0.02,20,0,0,0,0,0,0",
                                                      "2,0.04,20,0,0,0,0,0,0"]))
    b = trajectory_by_step(write(tmp_path, "b.csv", ["0,0,20,0,0,0,0,0,0", "2,0.04,20,0,0,0,0,0,0"]))
    assert first_difference(a, b) == {"step": 1, "field": "present", "recorded": True, "replayed": False}


def test_steps_before_one_recorder_joined_or_after_one_run_ended_are_not_compared(tmp_path):
    a = trajectory_by_step(write(tmp_path, "a.csv", ["1,0.02,20,0,0,0,0,0,0", "2,0.04,20,0,0,0,0,0,0"]))
    b = trajectory_by_step(write(tmp_path, "b.csv", ["0,0,20,0,0,0,0,0,0", "1,0.02,20,0,0,0,0,0,0",
                                                      "2,0.04,20,0,0,0,0,0,0", "3,0.06,20,0,0,0,0,0,0"]))
    assert compared_range(a, b) == (1, 2)
    assert first_difference(a, b) is None
