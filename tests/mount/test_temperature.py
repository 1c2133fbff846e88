"""Temperature: the fill's viscosity through the assumed coolant data, the rubber's WLF-shifted
master curve against its closed form solved independently (brentq on tau), and the mount's
dynamic stiffness at -30, 20 and 100 deg C."""

import math
import warnings

import numpy as np
import pytest
from scipy.optimize import brentq

import mountctl
from mountctl import presets
from mountctl.mount.params import fluid_at_temperature, mount_at_temperature
from mountctl.mount.rubber import ZENER_ORDER, ZENER_RATIO, rubber_at_temperature, wlf_shift
from mountctl.warnings import CavitationWarning


def test_fluid_follows_the_assumed_coolant_data():
    nu, rho = fluid_at_temperature(1.8e-6, 1040.0, [-30.0, 20.0, 100.0])
    mu = nu * rho / (1.8e-6 * 1040.0)  # dynamic viscosity against 20 deg C
    assert mu == pytest.approx([32.0 / 3.7, 1.0, 0.75 / 3.7], rel=1e-3)
    assert rho[0] > 1040.0 > rho[2]


def test_wlf_closed_form():
    c1, c2, ts = 8.86, 101.6, -20.0
    t = np.array([-40.0, 0.0, 60.0])
    ref = 10 ** (-c1 * (t - ts) / (c2 + t - ts) + c1 * (20 - ts) / (c2 + 20 - ts))
    assert wlf_shift(t) == pytest.approx(ref, rel=1e-12)


def test_master_curve_against_an_independent_calibration():
    k, eta, f = 393e3, 0.077, 10.0
    w, alpha, r = 2 * math.pi * f, ZENER_ORDER, ZENER_RATIO

    def zener(tau, omega):
        z = (1j * omega * tau) ** alpha
        return (1 + r * z) / (1 + z)

    # the rubbery-side tau where the loss factor is eta (below the loss peak)
    tau = brentq(lambda lt: np.angle(zener(10**lt, w)) - math.atan(eta), -12, -4)
    tau = 10**tau
    k0 = k / zener(tau, w).real
    for temp in (-30.0, 20.0, 100.0):
        kk = k0 * zener(tau, w * float(wlf_shift(temp)))
        k_t, eta_t = rubber_at_temperature(k, eta, temp, frequency=f)
        assert float(k_t) == pytest.approx(kk.real, rel=1e-9)
        assert float(eta_t) == pytest.approx(kk.imag / kk.real, rel=1e-9)


def test_dynamic_stiffness_at_three_temperatures():
    m = presets.yim2002_mount()
    hot, ref, cold = (mount_at_temperature(m, t) for t in (100.0, 20.0, -30.0))
    assert ref.k_rubber == pytest.approx(m.k_rubber) and ref.viscosity == pytest.approx(
        m.viscosity
    )
    f = np.linspace(2.0, 30.0, 15)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", CavitationWarning)
        k = [mountctl.dynamic_stiffness(x, f, 1e-3, 5).magnitude[0] for x in (hot, ref, cold)]
    # colder: a stiffer rubber and a more viscous fill, so a stiffer mount everywhere
    assert np.all(k[0] < k[1]) and np.all(k[1] < k[2])
