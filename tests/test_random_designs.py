"""Seeded random mount designs: each converges (or says where it did not), finite, lossy.

Every parameter of the paper's hydraulic mount (Tables 2-3) is scaled by a log-uniform factor
in [1/3, 3] (loss factors in [0.01, 0.3]), the amplitude drawn in [0.05, 3] mm and two
frequencies in [1, 50] Hz. The harmonic balance must converge or raise the package's
ValueError naming the point, and every converged dynamic stiffness must be finite with a
positive imaginary part (a passive mount dissipates). 200 designs at H = 1 by default and
2000 under ``-m slow``, solved in two worker processes (each design builds its own
describing-function table, which is most of the cost).
"""

import dataclasses
from concurrent.futures import ProcessPoolExecutor

import numpy as np
import pytest

import mountctl
from mountctl import presets

M = presets.yim2002_mount()
SCALED = (
    "k_rubber",
    "k_bulge",
    "chamber_area",
    "track_length",
    "track_diameter",
    "minor_loss",
    "density",
    "viscosity",
)


def _design(rng):
    kw = {f: getattr(M, f) * 3.0 ** rng.uniform(-1, 1) for f in SCALED}
    kw["eta_rubber"] = 10 ** rng.uniform(-2, np.log10(0.3))
    kw["eta_bulge"] = 10 ** rng.uniform(-2, np.log10(0.3))
    # the track area follows its diameter, below the chamber area
    kw["track_area"] = min(np.pi / 4 * kw["track_diameter"] ** 2, 0.5 * kw["chamber_area"])
    freq = np.sort(10 ** rng.uniform(0, np.log10(50), 2))
    amplitude = 10 ** rng.uniform(np.log10(5e-5), np.log10(3e-3))
    return dataclasses.replace(M, **kw), freq, amplitude


def _solve(job):
    """One design: None when it converged (finite, dissipative), else what was wrong."""
    i, mount, freq, amplitude, harmonics = job
    try:
        res = mountctl.dynamic_stiffness(mount, freq, amplitude, harmonics)
    except ValueError as exc:  # a named non-convergence is allowed, nothing else
        ok = "did not converge at" in str(exc) and "Hz" in str(exc)
        return (i, "failed", str(exc)) if ok else (i, "bad error", str(exc))
    k = np.asarray(res.complex)
    if not np.all(np.isfinite(k)):
        return (i, "not finite", repr((mount, freq, amplitude, k)))
    if not np.all(k.imag > 0):
        return (i, "not dissipative", repr((mount, freq, amplitude, k)))
    return None


def _check(n, harmonics, seed):
    """The designs in two worker processes (one per core): ``mountctl.sweep``'s pool."""
    rng = np.random.default_rng(seed)
    jobs = [(i, *_design(rng), harmonics) for i in range(n)]
    with ProcessPoolExecutor(2) as pool:
        outcomes = [o for o in pool.map(_solve, jobs, chunksize=max(1, n // 8)) if o]
    wrong = [o for o in outcomes if o[1] != "failed"]
    assert not wrong, wrong
    return n - len(outcomes), [o[0] for o in outcomes]


def test_200_random_designs_converge_finite_and_dissipative():
    converged, failures = _check(200, 1, seed=20020101)
    assert converged >= 190, failures


@pytest.mark.slow
def test_2000_random_designs():
    converged, failures = _check(2000, 1, seed=13)
    assert converged >= 1900, failures
