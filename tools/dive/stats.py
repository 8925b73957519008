"""Statistics for campaigns of many seeds (issue 13): how often something happened, with how much certainty,
and the spread of a figure across runs. Pure functions on plain numbers."""
import math

Z_95 = 1.959963984540054  # the standard normal's 97.5 % quantile: a two-sided 95 % interval


def wilson_interval(successes, trials, z=Z_95):
    """The Wilson score interval for a binomial proportion: (low, high). Unlike the normal approximation it
    stays inside [0, 1] and is not zero-width at 0 or n successes (0 of 20 is not "never")."""
    if trials <= 0:
        raise ValueError("wilson_interval: no trials")
    if not 0 <= successes <= trials:
        raise ValueError(f"wilson_interval: {successes} successes of {trials} trials")
    p = successes / trials
    denominator = 1 + z * z / trials
    centre = (p + z * z / (2 * trials)) / denominator
    half = z * math.sqrt(p * (1 - p) / trials + z * z / (4 * trials * trials)) / denominator
    return max(0.0, centre - half), min(1.0, centre + half)


def percentile(values, q):
    """The q-th percentile (0..100) by linear interpolation between order statistics (numpy's default)."""
    if not values:
        raise ValueError("percentile of nothing")
    if not 0 <= q <= 100:
        raise ValueError(f"percentile {q} outside 0..100")
    ordered = sorted(values)
    rank = (len(ordered) - 1) * q / 100
    lo, hi = math.floor(rank), math.ceil(rank)
    return ordered[lo] + (ordered[hi] - ordered[lo]) * (rank - lo)


def spread(values, qs=(50, 95, 99)):
    """{"p50": ..., "p95": ..., "p99": ...} of values."""
    return {f"p{q:g}": percentile(values, q) for q in qs}


def binomial_cdf(k, n, p):
    """P(B <= k) for B ~ Binomial(n, p)."""
    if k < 0:
        return 0.0
    return min(1.0, sum(math.comb(n, i) * p ** i * (1 - p) ** (n - i) for i in range(min(k, n) + 1)))


def quantile_interval(values, q, confidence=0.95):
    """A distribution-free confidence interval for the q-th percentile (0..100) from order statistics: the
    r-th and s-th smallest values, r the largest and s the smallest rank with P(B < r) <= a/2 and
    P(B >= s) <= a/2, B ~ Binomial(n, q/100), a = 1 - confidence; coverage >= confidence. With too few
    values an end is open: it is returned as the sample's min or max and flagged (low_open, high_open)."""
    if not values:
        raise ValueError("quantile_interval of nothing")
    ordered, n, p, tail = sorted(values), len(values), q / 100, (1 - confidence) / 2
    r = max((r for r in range(1, n + 1) if binomial_cdf(r - 1, n, p) <= tail), default=0)
    s = min((s for s in range(1, n + 1) if 1 - binomial_cdf(s - 1, n, p) <= tail), default=n + 1)
    return {"low": ordered[max(r, 1) - 1], "high": ordered[min(s, n) - 1], "low_open": r < 1, "high_open": s > n}


def crossing(xs, probabilities, level=0.5):
    """Where a curve of P(event) against x first reaches `level`, by linear interpolation between the two
    grid points around it; None when it never does. xs ascending."""
    for (x0, p0), (x1, p1) in zip(zip(xs, probabilities), zip(xs[1:], probabilities[1:])):
        if p0 < level <= p1:
            return x0 + (x1 - x0) * (level - p0) / (p1 - p0)
    return xs[0] if probabilities and probabilities[0] >= level else None
