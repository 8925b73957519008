"""tools/dive/stats.py against published values and closed forms."""
import pytest

from dive import stats


def test_wilson_matches_the_published_example():
    # Newcombe (1998), Statistics in Medicine 17:857, Table I: 81 of 263 -> 0.2553 .. 0.3662 (method 3).
    low, high = stats.wilson_interval(81, 263)
    assert low == pytest.approx(0.2553, abs=5e-5)
    assert high == pytest.approx(0.3662, abs=5e-5)


def test_wilson_is_not_certain_at_the_ends():
    # 0 of 20: the upper bound is z^2 / (n + z^2) = 0.1611, not 0.
    low, high = stats.wilson_interval(0, 20)
    assert low == 0.0
    assert high == pytest.approx(stats.Z_95 ** 2 / (20 + stats.Z_95 ** 2), rel=1e-12)
    low, high = stats.wilson_interval(20, 20)
    assert high == 1.0 and low == pytest.approx(20 / (20 + stats.Z_95 ** 2), rel=1e-12)


def test_wilson_refuses_impossible_counts():
    for s, n in ((1, 0), (-1, 5), (6, 5)):
        with pytest.raises(ValueError):
            stats.wilson_interval(s, n)


def test_percentiles_interpolate_like_numpy():
    values = [5.0, 1.0, 3.0, 2.0, 4.0]
    assert stats.percentile(values, 50) == 3.0
    assert stats.percentile(values, 95) == pytest.approx(4.8)  # numpy.percentile([1..5], 95)
    assert stats.percentile(values, 0) == 1.0 and stats.percentile(values, 100) == 5.0
    assert stats.spread([7.0]) == {"p50": 7.0, "p95": 7.0, "p99": 7.0}


def test_crossing_interpolates_between_grid_points():
    assert stats.crossing([0, 2, 4, 6], [0.0, 0.1, 0.3, 0.9]) == pytest.approx(4 + 2 * (0.5 - 0.3) / 0.6)
    assert stats.crossing([0, 1], [0.0, 0.2]) is None
    assert stats.crossing([0, 1], [0.6, 0.9]) == 0


def test_binomial_cdf_closed_form():
    assert stats.binomial_cdf(1, 4, 0.5) == pytest.approx(5 / 16)
    assert stats.binomial_cdf(-1, 4, 0.5) == 0.0
    assert stats.binomial_cdf(4, 4, 0.3) == pytest.approx(1.0)


def test_median_interval_matches_the_order_statistic_tables():
    # Conover, Practical Nonparametric Statistics, the median's 95 % interval: n = 10 -> x(2) .. x(9)
    # (coverage 97.9 %), n = 50 -> x(18) .. x(33) (96.7 %).
    assert stats.quantile_interval(list(range(1, 11)), 50) == {"low": 2, "high": 9, "low_open": False, "high_open": False}
    i = stats.quantile_interval([float(v) for v in range(50, 0, -1)], 50)  # order does not matter
    assert (i["low"], i["high"]) == (18.0, 33.0)


def test_quantile_interval_says_when_too_few_values_bound_it():
    # 5 values: P(B = 0) = 1/32 > 2.5 %, so no order statistic bounds the median from below at 95 %.
    i = stats.quantile_interval([1, 2, 3, 4, 5], 50)
    assert i["low_open"] and i["high_open"] and (i["low"], i["high"]) == (1, 5)
