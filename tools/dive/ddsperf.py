"""Cyclone's ddsperf as the benches read it: its printed latencies are half a round trip.

ddsperf's pong handler records (now - ping's source timestamp) / 2 (process_pong in Cyclone's
src/tools/ddsperf/ddsperf.c), a one-way estimate. Measured here the same way: back-to-back, one ping
outstanding, 'cnt' 24 314 round trips in one second with 'mean 20.494us', i.e. 41.1 us per round trip.
dds_loop_latency and the lockstep plant time the whole round trip (state out, command back), so every
comparison doubles ddsperf's printed figure: round trip against round trip.
"""

PRINTS_HALF_ROUND_TRIP = 2.0


def round_trip_us(printed_us):
    """The round trip, in us, of a latency ddsperf printed (half of one)."""
    return PRINTS_HALF_ROUND_TRIP * float(printed_us)
