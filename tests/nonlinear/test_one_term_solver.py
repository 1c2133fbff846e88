"""The one-term (H = 1, eq. 7) balance V |1 - G N(V)| = |R|: its solution checked by the
balance evaluated here with the public describing function (the spline's own evaluation, not
the solver's), by a scalar root (brentq) per point, and by closed forms of a quadratic and a
saturating damper at resonance (the second far from the linear first guess)."""

import dataclasses
import math

import control as ct
import numpy as np
import pytest
from scipy.optimize import brentq

from mountctl.mount.channels import mount_plant, nonlinear_channels
from mountctl.mount.presets import yim2002_mount
from mountctl.nonlinear import Channel, LurePlant, describing_function, first_harmonic_gain
from mountctl.nonlinear.harmonic_balance import solve_periodic

AMPS = np.array([0.1e-3, 0.5e-3, 1e-3, 2e-3])  # m


def _one_term(mount, freq):
    plant = mount_plant(mount)
    forcing = np.zeros((AMPS.size, freq.size, 2), complex)
    forcing[..., 1] = -1j * AMPS[:, None]  # x_top = X sin(2 pi f t)
    sol = solve_periodic(plant, freq, forcing, 1)
    g_yw, g_yu, g_zw, g_zu = plant.gains(2 * math.pi * freq)
    r = g_yw[None, :, 0] * forcing[..., 1]
    return plant, sol, r, g_yu[None, :, 0, 0], g_zw, g_zu


@pytest.mark.parametrize("friction", ["churchill", "laminar", "blasius", 0.03])
def test_balance_holds_at_the_returned_solution(friction):
    mount = dataclasses.replace(yim2002_mount(), friction=friction)
    freq = np.linspace(1.0, 50.0, 25)
    plant, sol, r, g, _, _ = _one_term(mount, freq)
    y1 = sol.y[..., 1, 0]
    v = np.abs(y1)
    n = describing_function(plant.channels[0], v)  # g: (1, n_f), broadcast over amplitudes
    assert np.abs(v * np.abs(1 - g * n) - np.abs(r)).max() <= 1e-12 * np.abs(r).max()
    assert np.allclose(y1, r / (1 - g * n), rtol=1e-12, atol=0)
    assert np.allclose(sol.equivalent_gain, n, rtol=1e-12, atol=0)
    assert sol.residual.max() <= 1e-12


def test_map_against_a_scalar_root_per_point():
    mount = yim2002_mount()
    freq = np.array([1.0, 7.5, 11.0, 13.0, 24.0, 50.0])
    plant, sol, r, g, g_zw, g_zu = _one_term(mount, freq)
    ch = plant.channels[0]
    for i in range(AMPS.size):
        for j in range(freq.size):
            rr, gg = abs(r[i, j]), g[0, j]
            vj = brentq(
                lambda v, rr=rr, gg=gg: v * abs(1 - gg * describing_function(ch, v)) - rr,
                1e-3 * rr, rr, xtol=1e-18, rtol=1e-15,
            )  # fmt: skip
            assert abs(sol.y[i, j, 1, 0]) == pytest.approx(vj, rel=1e-11)
            y = r[i, j] / (1 - gg * describing_function(ch, vj))
            f_base = g_zw[j, 0] * (-1j * AMPS[i]) + g_zu[j, 0, 0] * describing_function(ch, vj) * y
            assert sol.z[i, j, 1, 0] == pytest.approx(f_base, rel=1e-10)


def _resonant_damper(law, gain, force):
    """A mass (1 kg) on a spring (1e4 N/m) with a light damper (2 N s/m) and a nonlinear
    damper force law(v), forced at its undamped resonance by ``force`` (N)."""
    k, m, c1 = 1.0e4, 1.0, 2.0
    sys = ct.ss([[0, 1], [-k / m, -c1 / m]], [[0, 0], [1 / m, -1 / m]], [[1, 0], [0, 1]], 0,
                inputs=["f", "f_damp"], outputs=["x", "v"])  # fmt: skip
    plant = LurePlant(
        sys, excitation={"f": 0}, channels=[Channel("f_damp", "v", law, gain, True)],
        outputs=["x"],
    )  # fmt: skip
    f0 = math.sqrt(k / m) / (2 * math.pi)
    sol = solve_periodic(plant, [f0], np.array([[[0.0, force]]]), harmonics=1)
    return abs(sol.y[0, 0, 1, 0]), c1  # velocity amplitude V, m/s


@pytest.mark.parametrize("force", [1.0, 1e8])  # V = 0.15 m/s, and 1500 m/s beyond the table
def test_quadratic_damper_closed_form(force):
    c = 50.0  # N s^2/m^2: N(V) = 8 c V / (3 pi), so (c1 + 8 c V / (3 pi)) V = F at resonance
    v, c1 = _resonant_damper(lambda u: c * np.abs(u) * u, 0.0, force)
    q = 8 * c / (3 * math.pi)
    assert v == pytest.approx((-c1 + math.sqrt(c1**2 + 4 * q * force)) / (2 * q), rel=1e-6)
    assert (v > 1e3) == (force > 1e3)


def test_saturating_damper_far_from_the_linear_guess():
    # u = c v0 tanh(v / v0): N falls from c to 4 c v0 / (pi V), so the linear guess
    # F / (c1 + c) is 100x too small and the first Newton steps leave the bracket
    c, v0, force = 200.0, 0.01, 100.0
    law = lambda u: c * v0 * np.tanh(u / v0)  # noqa: E731
    v, c1 = _resonant_damper(law, c, force)
    root = brentq(
        lambda x: (c1 + float(first_harmonic_gain(law, x, 4096))) * x - force, 1e-6, force / c1
    )
    assert v == pytest.approx(root, rel=1e-7)
    assert v > 10 * force / (c1 + c)


def test_unforced_points_stay_at_rest():
    plant = mount_plant(yim2002_mount())
    forcing = np.zeros((2, 3, 2), complex)
    forcing[1, :, 1] = -1e-3j
    sol = solve_periodic(plant, [5.0, 10.0, 20.0], forcing, 1)
    assert np.all(sol.y[0] == 0) and np.all(sol.z[0] == 0) and np.all(sol.residual[0] == 0)
    assert np.all(np.abs(sol.y[1, :, 1, 0]) > 0) and sol.residual[1].max() <= 1e-12


@pytest.mark.parametrize(
    ("friction", "track_flow"),
    [("churchill", "quasi_steady"), ("blasius", "quasi_steady"), ("laminar", "quasi_steady"),
     (0.04, "quasi_steady"), ("churchill", "unsteady"), ("laminar", "unsteady")],
)  # fmt: skip
def test_describing_function_of_every_design_against_the_quadrature(friction, track_flow):
    """The one table per friction model (its unit law) serves designs of any size: N(V) of
    the design's own law by an 8192-sample quadrature is the oracle."""
    rng = np.random.default_rng(11)
    v = np.exp(rng.uniform(math.log(1e-5), math.log(20.0), 400))
    base = yim2002_mount(friction=friction)
    for scale in (0.5, 1.0, 3.0):
        m = dataclasses.replace(
            base, track_flow=track_flow, track_diameter=base.track_diameter * scale,
            track_area=base.track_area * scale**2, viscosity=base.viscosity / scale,
        )  # fmt: skip
        (track,) = nonlinear_channels(m)
        exact = first_harmonic_gain(track.law, v, 8192)
        scale_n = np.abs(exact).max()
        assert np.abs(describing_function(track, v) - exact).max() <= 1e-7 * scale_n
