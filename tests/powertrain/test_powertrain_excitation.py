"""Crank-slider excitation of the in-line four against independent quadratures."""

import dataclasses
import math

import numpy as np
import pytest
from scipy.integrate import quad

import mountctl
from mountctl.engine import crank_train_series
from mountctl.engine.presets import yim2002_crank_train
from mountctl.powertrain import engine_excitation, yim2002_powertrain

THROWS = (0.0, math.pi, math.pi, 0.0)


def _fourier(fun, k):
    """Complex coefficient c_k of a 2 pi periodic real function, f = Re sum c_k e^{ik theta}."""
    kw = {"limit": 200, "epsabs": 1e-13, "epsrel": 1e-12}
    re = quad(lambda t: fun(t) * math.cos(k * t), 0, 2 * math.pi, **kw)[0]
    im = quad(lambda t: fun(t) * math.sin(k * t), 0, 2 * math.pi, **kw)[0]
    return (re - 1j * im) / math.pi


def test_shaking_force_is_the_exact_series():
    ct = yim2002_crank_train()
    lam, length, d = ct.rod_ratio, ct.rod_length, ct.rod_cg_big_end
    s = crank_train_series(ct)
    for k in (2, 4, 6):
        # cos phi = sum A_k cos k theta; F = -4 (m_p L + m_r d) d^2/dtheta^2 cos phi
        a_k = _fourier(lambda t: math.sqrt(1 - (lam * math.sin(t)) ** 2), k).real
        expected = 4 * (ct.piston_mass * length + ct.rod_mass * d) * k**2 * a_k
        assert s.coefficient(k) == pytest.approx(expected, rel=1e-9, abs=1e-13)
    # first and odd orders cancel in the in-line four, and so does the lateral force
    f_scale, t_scale = abs(s.coefficient(2)), abs(s.coefficient(2, "torque"))
    assert np.abs(s.force[s.orders % 2 == 1]).max() < 1e-11 * f_scale
    assert np.abs(s.lateral_force).max() < 1e-11 * f_scale
    assert np.abs(s.torque[s.orders % 2 == 1]).max() < 1e-11 * t_scale


def test_second_order_force_matches_paper_eq9_to_leading_order():
    ct = yim2002_crank_train()
    lam = ct.rod_ratio
    eng = mountctl.presets.yim2002_engine()
    rpm = 3000.0
    w = 2 * math.pi * rpm / 60
    f2 = abs(crank_train_series(ct).coefficient(2)) * w**2
    paper = 4 * ct.reciprocating_mass * w**2 * ct.crank_radius**2 / ct.rod_length
    # 4 A_2 / lambda^2 = 1 + lambda^2/4 + 15 lambda^4/128 + O(lambda^6)
    assert f2 / paper == pytest.approx(1 + lam**2 / 4 + 15 * lam**4 / 128, abs=2 * lam**6)
    assert paper == pytest.approx(
        eng.shaking_force_amplitude(rpm) * ct.reciprocating_mass / 1.67, rel=1e-12
    )


def _piston_derivatives(ct, t):
    """x' and x'' of the piston position x = R cos t + L sqrt(1 - lambda^2 sin^2 t)."""
    r, length, lam = ct.crank_radius, ct.rod_length, ct.rod_ratio
    s, c = math.sin(t), math.cos(t)
    root = math.sqrt(1 - (lam * s) ** 2)
    x1 = -r * s - length * lam**2 * s * c / root
    x2 = -r * c - length * lam**2 * ((c * c - s * s) / root + lam**2 * s * s * c * c / root**3)
    return x1, x2


def test_torque_of_two_mass_rod_is_the_classical_inertia_torque():
    # a rod with I = m d_big d_small is two point masses at its pins: the block torque is
    # (1/omega) dE/dt = M_p x' x'' summed over the cylinders (per omega^2)
    ct0 = yim2002_crank_train()
    ct = dataclasses.replace(ct0, rod_inertia=ct0.two_mass_inertia)

    def torque(t):
        tot = 0.0
        for th in THROWS:
            v, a = _piston_derivatives(ct, t + th)
            tot += ct.reciprocating_mass * v * a
        return tot

    s = crank_train_series(ct)
    for k in (2, 4):
        assert s.coefficient(k, "torque") == pytest.approx(_fourier(torque, k), rel=1e-7)
    # leading order: 2 M_p R^2 sin 2 theta  ->  phasor -2i M_p R^2
    t2 = s.coefficient(2, "torque")
    assert abs(t2.real) < 1e-12
    assert -t2.imag == pytest.approx(2 * ct.reciprocating_mass * ct.crank_radius**2, rel=0.05)


def test_rod_inertia_correction():
    # same mass and CG, inertia differing by dI: extra torque dI (alpha' alpha'' - alpha'')
    # with the rod angle alpha = -asin(lambda sin theta)
    ct = yim2002_crank_train()
    lam = ct.rod_ratio
    d_inertia = ct.rod_inertia - ct.two_mass_inertia
    assert d_inertia < 0  # the real rod is less inert than its two-mass model

    def extra(t):
        tot = 0.0
        for th in THROWS:
            s, c = math.sin(t + th), math.cos(t + th)
            root = math.sqrt(1 - (lam * s) ** 2)
            a1 = -lam * c / root
            a2 = lam * s / root - lam**3 * s * c * c / root**3
            tot += a1 * a2 - a2
        return d_inertia * tot

    full = crank_train_series(ct)
    two = crank_train_series(dataclasses.replace(ct, rod_inertia=ct.two_mass_inertia))
    for k in (2, 4):
        diff = full.coefficient(k, "torque") - two.coefficient(k, "torque")
        assert diff == pytest.approx(_fourier(extra, k), rel=1e-6, abs=1e-12)
        # the force does not see the rod's inertia
        assert full.coefficient(k) == pytest.approx(two.coefficient(k), rel=1e-13)


def test_series_converges_spectrally():
    ct = yim2002_crank_train()
    a, b = crank_train_series(ct, n_samples=64), crank_train_series(ct, n_samples=512)
    np.testing.assert_allclose(a.force[:8], b.force[:8], atol=1e-13)
    np.testing.assert_allclose(a.torque[:8], b.torque[:8], atol=1e-13)
    with pytest.raises(ValueError, match="n_samples"):
        crank_train_series(ct, n_samples=33)


def test_engine_excitation_generalized_load():
    pt = yim2002_powertrain()
    s = crank_train_series(pt.crank_train)
    rc = np.array([0.05, 0.1, -0.12])
    exc = engine_excitation(pt, orders=(2, 4), crank_position=rc, firing_torque=80.0,
                            firing_phase=0.3)  # fmt: skip
    assert exc.orders.tolist() == [2, 4]
    rpm = np.array([600.0, 2400.0])
    load = exc.load(rpm)
    w2 = (2 * math.pi * rpm / 60) ** 2
    f2 = s.coefficient(2)
    np.testing.assert_allclose(load[0, :, 2], f2 * w2)
    np.testing.assert_allclose(load[0, :, :2], 0.0, atol=1e-12)
    # moments: crank torque about y, minus the firing torque's reaction, plus r x F
    my = s.coefficient(2, "torque") * w2 - 80.0 * np.exp(0.3j) + (rc[2] * 0 - rc[0] * f2 * w2)
    np.testing.assert_allclose(load[0, :, 4], my)
    np.testing.assert_allclose(load[0, :, 3], rc[1] * f2 * w2)
    np.testing.assert_allclose(load[1, :, 4], s.coefficient(4, "torque") * w2 - rc[0] * 0
                               - rc[0] * s.coefficient(4) * w2)  # fmt: skip
    np.testing.assert_allclose(exc.frequencies(rpm), [[20, 80], [40, 160]])


def test_engine_excitation_bad_input():
    pt = yim2002_powertrain()
    with pytest.raises(ValueError, match="perpendicular"):
        engine_excitation(pt, cylinder_axis=(0, 1, 1))
    with pytest.raises(ValueError, match="orders"):
        engine_excitation(pt, orders=(0,))
    with pytest.raises(ValueError, match="firing_torque"):
        engine_excitation(pt, firing_torque=-1.0)
    with pytest.raises(ValueError, match="crank_train"):
        engine_excitation(dataclasses.replace(pt, crank_train=None))
    with pytest.raises(ValueError, match="rpm"):
        engine_excitation(pt).load([-5.0])
