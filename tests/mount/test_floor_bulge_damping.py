"""The vapour floor with a damped bulge: the floor limits the chamber pressure, bulge damping
included, and the bulge's viscous term acts on the chamber's volume rate. The block's law
(harmonic balance on the viscous block) against a DOP853 integration of that law written here.
"""

import dataclasses
import math

import numpy as np
from scipy.integrate import solve_ivp

from mountctl.mount.block_matrices import hydraulic_matrices
from mountctl.mount.channels import nonlinear_channels
from mountctl.nonlinear.harmonic_balance import solve_periodic
from mountctl.nonlinear.lure import LurePlant
from mountctl.presets import yim2002_mount

F_CONST = 0.03


def _g(s, w):
    if s <= 0.0:
        return 0.0
    return s if s >= w else s * s * (2.0 * w - s) / (w * w)


def _oracle(m, x_amp, freq, periods=14):
    """First harmonic of f_base / X, x_top = X sin(wt), base fixed, viscous rubbers matched at
    ``freq``: p_abs = p_v + g(p_s - (K_b x_b + c_b v_b) / A_c - p_v), x_b = x_top - x_c."""
    w = 2 * math.pi * freq
    km, kb, me, ac = m.k_rubber, m.k_bulge, m.equivalent_fluid_mass, m.chamber_area
    cb, cm = m.eta_bulge * kb / w, m.eta_rubber * km / w
    cq = (F_CONST * m.track_length / m.track_diameter + m.minor_loss) * 0.5 * m.density
    cq *= m.track_area * (ac / m.track_area) ** 3
    ps, wd = m.static_pressure, m.cavitation_smoothing
    pv = m.vapour_pressure + 1e-9 * ps  # the law's guard above p_v

    def bulge(xb, vb):  # the floored bulge force, -A_c times the gauge pressure
        return -ac * (pv + _g(ps - (kb * xb + cb * vb) / ac - pv, wd) - ps)

    def rhs(t, y):
        xr, vr = x_amp * math.sin(w * t), x_amp * w * math.cos(w * t)
        return [y[1], (bulge(xr - y[0], vr - y[1]) - cq * abs(y[1]) * y[1]) / me]

    period = 2 * math.pi / w
    sol = solve_ivp(rhs, (0, periods * period), [0.0, 0.0], method="DOP853", rtol=1e-10,
                    atol=1e-13, dense_output=True, max_step=period / 400)  # fmt: skip
    t = (periods - 1) * period + period * np.arange(2048) / 2048
    xc, vc = sol.sol(t)
    xr, vr = x_amp * np.sin(w * t), x_amp * w * np.cos(w * t)
    fb = np.array([bulge(a, b) for a, b in zip(xr - xc, vr - vc, strict=True)])
    f = km * xr + cm * vr + fb
    return 2 * np.mean(f * np.exp(-1j * w * t)) / (-1j * x_amp), float(np.min(ps - fb / ac))


def test_the_floor_holds_the_damped_bulges_pressure_as_the_time_integration():
    m = dataclasses.replace(yim2002_mount(friction=F_CONST), cavitation="model", eta_bulge=0.3)
    x_amp, freq = 3e-3, 11.0
    plant = LurePlant(
        lambda _: hydraulic_matrices(m, track="open", rubber="viscous",
                                     reference_frequency=freq, base="fixed"),
        excitation={"x_top": 0, "v_top": 1}, channels=nonlinear_channels(m),
        outputs=["f_base"],
    )  # fmt: skip
    forcing = np.zeros((1, 1, 2), complex)
    forcing[..., 1] = -1j * x_amp
    k_hb = solve_periodic(plant, np.array([freq]), forcing, 11).z[0, 0, 1, 0] / (-1j * x_amp)
    k_time, p_min = _oracle(m, x_amp, freq)
    assert p_min < m.vapour_pressure + 1.0  # the chamber sits on the floor
    assert abs(k_hb / k_time - 1) < 1e-5
