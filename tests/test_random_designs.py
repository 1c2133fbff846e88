"""Seeded random mount designs: each converges (or says where it did not), finite, lossy.

Every parameter of the paper's hydraulic mount (Tables 2-3) is scaled by a log-uniform factor
in [1/3, 3] (loss factors in [0.01, 0.3]), the amplitude drawn in [0.05, 3] mm and two
frequencies in [1, 50] Hz. The harmonic balance must converge or raise the package's
ValueError naming the point, and every converged dynamic stiffness must be finite with a
positive imaginary part (a passive mount dissipates). 200 designs at H = 1 by default and
2000 under ``-m slow``.
"""

import dataclasses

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


def _check(n, harmonics, seed):
    rng = np.random.default_rng(seed)
    converged, failures = 0, []
    for i in range(n):
        mount, freq, amplitude = _design(rng)
        try:
            res = mountctl.dynamic_stiffness(mount, freq, amplitude, harmonics)
        except ValueError as exc:  # a named non-convergence is allowed, nothing else
            assert "did not converge at" in str(exc) and "Hz" in str(exc), (i, exc)
            failures.append(i)
            continue
        k = np.asarray(res.complex)
        assert np.all(np.isfinite(k)), (i, mount, freq, amplitude, k)
        assert np.all(k.imag > 0), (i, mount, freq, amplitude, k)
        converged += 1
    return converged, failures


def test_200_random_designs_converge_finite_and_dissipative():
    converged, failures = _check(200, 1, seed=20020101)
    assert converged >= 190, failures


@pytest.mark.slow
def test_2000_random_designs():
    converged, failures = _check(2000, 1, seed=13)
    assert converged >= 1900, failures
