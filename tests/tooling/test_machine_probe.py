"""tools/dive/machine_probe.py: cyclictest's spike lines, and which plant overrun a stall explains."""
from dive.machine_probe import SPIKE, explained_by_stall

CYCLICTEST_OUTPUT = """# /dev/cpu_dma_latency set to 0us
T: 0 (24856) P:99 I:1000 C: 296169 Min:      8 Act:   27 Avg:   54 Max:   24059
T: 1 (24857) P:99 I:1500 C: 197768 Min:      8 Act:   29 Avg:   61 Max:   24246

T: 0 Spike:   12705: TS:   1681521028
T: 1 Spike:   24246: TS:   1740720373
spikes = 2
"""


def test_spike_lines_give_cpu_latency_and_monotonic_stamp():
    assert SPIKE.findall(CYCLICTEST_OUTPUT) == [("0", "12705", "1681521028"), ("1", "24246", "1740720373")]


STALLS = [(1681.521028, 0.012705), (1740.720373, 0.024246)]


def test_an_overrun_beside_a_long_enough_stall_is_the_machines():
    # The plant woke 20.8 ms late 10 ms after the probe's 24.2 ms stall.
    assert explained_by_stall(1740.730, 0.0208, STALLS, window_s=0.04) == STALLS[1]


def test_a_stall_far_away_or_too_short_explains_nothing():
    assert explained_by_stall(1745.0, 0.0208, STALLS, window_s=0.04) is None  # 4.3 s away
    assert explained_by_stall(1681.53, 0.030, STALLS, window_s=0.04) is None  # 12.7 ms < half of 30 ms
