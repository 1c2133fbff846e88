"""Intervals of a fit whose residual blocks scatter by different amounts (|K*| and loss angle):
each block's variance estimated on its own, the sandwich covariance; checked by the coverage of
the 95 % intervals over many noisy draws of a linear least-squares problem (exact Gaussian
theory: the coverage is 95 % when the covariance is right)."""

import math

import numpy as np
from scipy import optimize

from mountctl.identify.fit_statistics import _statistics, held_statistics

N = 40  # points per block
SIGMA = (0.02, 0.002)  # the two blocks' scatter: a rig's 2 % of |K*| and 0.1 deg of angle


def _design(rng):
    # parameter 0 seen mostly by the noisy block, parameter 1 mostly by the precise one
    a = np.column_stack([rng.uniform(0.5, 1.5, N), 0.1 * rng.uniform(-1, 1, N)])
    b = np.column_stack([0.1 * rng.uniform(-1, 1, N), rng.uniform(0.5, 1.5, N)])
    return np.vstack([a, b])


def _coverage(blocks, draws=1500):
    rng = np.random.default_rng(7)
    jac = _design(rng)
    theta = np.array([0.3, -0.2])
    scale = np.repeat(SIGMA, N)
    hits = np.zeros(2)
    for _ in range(draws):
        y = jac @ theta + scale * rng.standard_normal(2 * N)
        est, *_ = np.linalg.lstsq(jac, y, rcond=None)
        res = jac @ est - y
        _, iv, *_ = _statistics(["a", "b"], est, jac, res, blocks)
        for i, name in enumerate("ab"):
            lo, hi = iv[name]  # intervals of p = exp(theta)
            hits[i] += lo <= math.exp(theta[i]) <= hi
    return hits / draws


def test_block_variances_give_the_nominal_coverage():
    cov = _coverage((N, N))
    assert np.all(np.abs(cov - 0.95) < 0.02), cov


def test_one_pooled_variance_misses_the_noisy_blocks_parameter():
    cov = _coverage(())  # the old estimate: one s^2 for both blocks
    assert cov[0] < 0.85 and cov[1] > 0.99, cov


def test_held_statistics_passes_the_blocks_on():
    rng = np.random.default_rng(3)
    jac = _design(rng)
    y = jac @ np.array([0.1, 0.2]) + np.repeat(SIGMA, N) * rng.standard_normal(2 * N)
    sol = optimize.least_squares(lambda th: jac @ th - y, np.zeros(2))
    got = held_statistics(["a", "b"], sol, (), (N, N))[1]
    want = _statistics(["a", "b"], sol.x, sol.jac, sol.fun, (N, N))[1]
    assert got == want
