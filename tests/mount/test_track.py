import math

import numpy as np
import pytest
from scipy.integrate import quad

import mountctl
from mountctl.mount.laws import equivalent_damping, loss_force, track_damping


def test_eq7_constant_friction(mount):
    m = mountctl.presets.yim2002_mount(friction=0.035)
    xc, f = 0.4e-3, 12.0
    w = 2 * math.pi * f
    # eq. (7) as printed in the paper
    ce = 4 / (3 * math.pi) * (0.035 * 125 / 3 + 1.5) * 1040 * 9e-6 * (1250 / 9) ** 3 * xc * w
    assert equivalent_damping(m, xc, f) == pytest.approx(ce, rel=1e-12)


def test_describing_function_against_quadrature(mount):
    xc, f = 0.3e-3, 8.0
    v = xc * 2 * math.pi * f
    first, _ = quad(
        lambda t: loss_force(mount, v * math.sin(t)) * math.sin(t), 0, 2 * math.pi, limit=200
    )
    assert equivalent_damping(mount, xc, f) == pytest.approx(first / (math.pi * v), rel=1e-6)


def test_small_amplitude_limit_is_poiseuille(mount):
    # laminar Hagen-Poiseuille drop dp = 32 rho nu L u / D^2, in chamber coordinates
    c_track = 32 * 1040 * 1.8e-6 * 0.125 / 3e-3**2 * 9e-6  # N s/m on the track fluid
    assert track_damping(mount) == pytest.approx(c_track * (1250 / 9) ** 2, rel=1e-12)
    assert equivalent_damping(mount, 1e-9, 10.0) == pytest.approx(track_damping(mount), rel=1e-4)


def test_paper_damping_overdamps_fluid_mode(mount):
    c = track_damping(mount, "paper")
    assert c == pytest.approx(4630, rel=1e-3)
    zeta = c / (2 * math.sqrt(mount.k_bulge * mount.equivalent_fluid_mass))
    assert zeta == pytest.approx(1.47, abs=0.01)


def test_velocity_for_paper_damping(mount):
    u = mountctl.track_velocity_for_damping(mount)
    ratio = mount.area_ratio
    xc = u / ratio / (2 * math.pi * 10.0)
    assert equivalent_damping(mount, xc, 10.0) == pytest.approx(4630, rel=1e-3)
    m = mountctl.presets.yim2002_mount(friction=0.04)
    u_closed = 4630.0 * 3 * math.pi / (8 * m.quadratic_loss_coefficient) * ratio
    assert mountctl.track_velocity_for_damping(m) == pytest.approx(u_closed, rel=1e-3)


def test_bad_inputs(mount):
    with pytest.raises(ValueError, match="chamber_amplitude"):
        equivalent_damping(mount, -1e-3, 10)
    with pytest.raises(ValueError, match="frequency"):
        equivalent_damping(mount, 1e-3, np.nan)
    with pytest.raises(ValueError, match="method"):
        track_damping(mount, "turbulent")
    with pytest.raises(ValueError, match="needs"):
        track_damping(mount, "equivalent")


def test_equivalent_damping_beyond_any_flow_is_an_error_not_an_overflow():
    with pytest.raises(ValueError, match=r"chamber_amplitude=.*frequency="):
        equivalent_damping(mountctl.presets.yim2002_mount(), 1e100, 1e100)
