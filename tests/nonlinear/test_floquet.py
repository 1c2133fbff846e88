"""Floquet multipliers of harmonic-balance orbits against time integrations (scipy DOP853)."""

import math

import control as ct
import numpy as np
import pytest
from scipy.integrate import solve_ivp

from mountctl.nonlinear import Channel, LurePlant, solve_periodic
from mountctl.nonlinear.floquet import classify, monodromy
from mountctl.nonlinear.harmonic_balance import HBOptions

M, K, C, BETA, GAMMA, W = 1.0, 1.0, 0.1, 1.0, 1.0, 2.0  # kg, N/m, N s/m, N/m^2, N/m^3, rad/s


def _oscillator(gamma=GAMMA):
    """A mass on a spring and damper with an asymmetric spring channel -beta x^2 - gamma x^3,
    forced at twice its natural frequency (the principal parametric resonance of its
    linearisation: a period-doubling instability at large forcing)."""
    sys = ct.ss(
        [[0, 1], [-K / M, -C / M]], [[0, 0], [1 / M, 1 / M]], [[1, 0], [0, 1]], 0,
        inputs=["f", "f_nl"], outputs=["x", "v"],
    )  # fmt: skip
    law = lambda x: -BETA * x * x - gamma * x * x * x  # noqa: E731
    plant = LurePlant(sys, excitation={"f": 0}, channels=[Channel("f_nl", "x", law, 0.0)],
                      outputs=["x"])  # fmt: skip

    def rhs(t, s, force):
        x, v = s
        return [v, (force * math.cos(W * t) - K * x - C * v - BETA * x * x - gamma * x**3) / M]

    return plant, rhs


def _orbit_start(sol):
    """State (x, v) of the harmonic-balance orbit at t = 0."""
    y = sol.y[0, 0, :, 0]
    k = np.arange(y.size)
    return float(np.real(y.sum())), float(np.real((1j * k * W * y).sum()))


def test_constant_coefficients_exact():
    a = np.array([[0.0, 1.0, 0.0], [-40.0, -0.3, 2.0], [0.0, -1.0, -5.0]])
    phi = monodromy(np.broadcast_to(a, (5, 3, 3)), 0.7)
    mu = np.sort_complex(np.linalg.eigvals(phi))
    assert np.allclose(mu, np.sort_complex(np.exp(0.7 * np.linalg.eigvals(a))), rtol=1e-12)


def test_period_doubling_against_time_integration():
    """The multiplier of the unstable period-1 orbit equals the growth per period of a small
    perturbation in a time integration of the nonlinear system started on the orbit."""
    plant, rhs = _oscillator()
    force = 1.2
    sol = solve_periodic(plant, [W / (2 * math.pi)], np.array([[[0, force]]]), 15)
    mu = sol.floquet_multipliers[0, 0]
    assert sol.instability[0, 0] == "period doubling" and not sol.stable[0, 0]
    # Liouville: the product of the multipliers is exp(trace(J) T) = exp(-C T / M)
    t = 2 * math.pi / W
    assert np.prod(mu).real == pytest.approx(math.exp(-C * t / M), rel=1e-6)
    x0, v0 = _orbit_start(sol)
    eps = 1e-7
    s = solve_ivp(rhs, (0, 14 * t), [x0 + eps, v0], "DOP853", t_eval=np.arange(15) * t,
                  rtol=1e-12, atol=1e-14, args=(force,))  # fmt: skip
    d = s.y[0] - x0
    ratio = d[-1] / d[-2]
    assert mu[0].real == pytest.approx(ratio, rel=2e-3)


def test_settles_on_period_two_orbit():
    """From rest the oscillator settles on a period-2 orbit where the balance's period-1 orbit
    is unstable through -1, and on the balance's orbit where it is stable."""
    plant, rhs = _oscillator()
    t = 2 * math.pi / W
    for force, stable in ((0.1, True), (0.9, False)):
        sol = solve_periodic(plant, [W / (2 * math.pi)], np.array([[[0, force]]]), 15)
        assert bool(sol.stable[0, 0]) is stable
        s = solve_ivp(rhs, (0, 300 * t), [0.0, 0.0], "DOP853", t_eval=np.arange(301) * t,
                      rtol=1e-10, atol=1e-12, args=(force,))  # fmt: skip
        strobe = s.y[0, -4:]
        x0, _ = _orbit_start(sol)
        if stable:
            assert np.allclose(strobe, x0, atol=1e-6)
        else:
            assert abs(strobe[0] - strobe[1]) > 0.1  # two alternating states
            assert strobe[0] == pytest.approx(strobe[2], abs=1e-6)


def test_samples_converge():
    plant, _ = _oscillator()
    mus = [
        solve_periodic(plant, [W / (2 * math.pi)], np.array([[[0, 1.2]]]), 15,
                       HBOptions(floquet_samples=n)).floquet_multipliers[0, 0, 0].real
        for n in (64, 1024)
    ]  # fmt: skip
    assert mus[0] == pytest.approx(mus[1], rel=1e-3)


def test_stability_off():
    plant, _ = _oscillator()
    sol = solve_periodic(plant, [0.3], np.array([[[0, 0.1]]]), 5, HBOptions(stability=False))
    assert sol.floquet_multipliers is None and sol.stable is None


def test_classify():
    mu = np.array([[0.5, 0.1], [1.2, 0.1], [-1.01, 0.2], [0.9 + 0.9j, 0.9 - 0.9j], [np.nan, 0]])
    assert classify(mu).tolist() == ["", "fold", "period doubling", "Neimark-Sacker", "unknown"]
