"""Identification against a brute-force oracle: a table from a periodic orbit of the mount's
equations found by shooting with scipy's DOP853 (constant friction, lossless rubber), fitted
at H = 9, recovers the parameters to 1e-3."""

import dataclasses
import math

import numpy as np
import pytest
from scipy import integrate, optimize

from mountctl.identify import fit_mount
from mountctl.io import StiffnessTable
from mountctl.mount.presets import yim2002_mount

TRUTH = dataclasses.replace(yim2002_mount(friction=0.03), eta_rubber=0.0, eta_bulge=0.0)


def _rig(mount, freq, amp, samples=256):
    """|K*| (N/m) and loss angle (deg) of F1 / X1 on the periodic orbit, x = X sin(w t).

    M_e x_c'' + c_q |x_c'| x_c' + K_b (x_c - x) = 0,  F_base = K_m x + K_b (x - x_c).
    """
    m = mount
    me = m.density * m.track_length * m.chamber_area**2 / m.track_area
    f_d = m.friction * m.track_length / m.track_diameter + m.minor_loss
    cq = f_d * 0.5 * m.density * m.track_area * (m.chamber_area / m.track_area) ** 3
    w = 2 * math.pi * freq
    period = 2 * math.pi / w

    def rhs(t, y):
        x = amp * math.sin(w * t)
        return [y[1], -(cq * abs(y[1]) * y[1] + m.k_bulge * (y[0] - x)) / me]

    def flow(y0, t_eval=None):
        return integrate.solve_ivp(
            rhs, (0, period), y0, method="DOP853", rtol=1e-12, atol=1e-15, t_eval=t_eval
        )

    # start from the linear-undamped guess, shoot for y(T) = y(0)
    y0 = [0.0, m.k_bulge * amp * w / (m.k_bulge - me * w**2)]
    sol = optimize.root(lambda y: (flow(y).y[:, -1] - y) / [amp, amp * w], y0, tol=1e-13)
    assert np.max(abs(sol.fun)) < 1e-10, sol.message
    y0 = sol.x
    t = np.arange(samples) * period / samples
    xc = flow(y0, t).y[0]
    x = amp * np.sin(w * t)
    force = m.k_rubber * x + m.k_bulge * (x - xc)
    f1 = 2 / samples * np.sum(force * np.exp(-1j * w * t))
    k = f1 / (-1j * amp)
    return abs(k), math.degrees(math.atan2(k.imag, k.real))


def _oracle_table(freq, amps):
    rows = [(f, a, *_rig(TRUTH, f, a)) for a in amps for f in freq]
    return StiffnessTable(*np.array(rows).T)


def _check(freq, amps, free):
    data = _oracle_table(freq, amps)
    start = dataclasses.replace(TRUTH, **{n: 1.3 * getattr(TRUTH, n) for n in free})
    fit = fit_mount(data, start, free, harmonics=9)
    assert fit.converged
    for n in free:
        assert getattr(fit.mount, n) == pytest.approx(getattr(TRUTH, n), rel=1e-3), n


def test_oracle_recovered_at_few_points():
    _check([6.0, 10.0, 14.0], [1e-3], ("k_rubber", "k_bulge"))


@pytest.mark.slow
def test_oracle_table_recovered_to_1e3():
    free = ("k_rubber", "k_bulge", "track_length", "friction")
    _check(np.linspace(4.0, 20.0, 9), [0.3e-3, 1e-3, 2e-3], free)
