"""The nonlinear track in the loop: the loop's own periodic orbit, its Floquet multipliers and
its track flow, against a brute-force time integration of the closed loop (DOP853)."""

import math
import warnings

import control as ct
import numpy as np
import pytest
from scipy.integrate import solve_ivp

from mountctl.active.closed_loop import _balanced, active_mount_loop, closed_loop_stiffness
from mountctl.active.presets import assumed_voice_coil
from mountctl.mount.channels import nonlinear_channels
from mountctl.mount.presets import yim2002_mount
from mountctl.nonlinear import LurePlant
from mountctl.warnings import FluidStrokeWarning, UnstableOrbitWarning, limits_expected

MOUNT, COIL = yim2002_mount(), assumed_voice_coil()
GAIN = ct.ss([], [], [], [[1e-3]], inputs=["f_base"], outputs=["u_act"])  # V/N, force feedback


def _loop_plant(f_ref):
    sys = active_mount_loop(MOUNT, COIL, GAIN, track="open", rubber="viscous",
                            reference_frequency=f_ref)  # fmt: skip
    return LurePlant(sys, excitation={"x_top": 0, "v_top": 1},
                     channels=nonlinear_channels(MOUNT), outputs=["f_base"])  # fmt: skip


def _simulate(f, x_amp, periods=40, n=64):
    """DOP853 of the causal loop (rubber matched at f) driven x_top = Re(X e^{i omega t})
    from rest; the states and the track channel's output at n samples per period."""
    plant = _loop_plant(f)
    a, b, c, d = plant.state_matrices(f)
    iw, iu, iy = plant._iw, plant._iu, plant._iy
    law = plant.channels[0].law
    w = 2 * math.pi * f

    def ex(t):
        return np.array([x_amp * np.cos(w * t), -x_amp * w * np.sin(w * t)])

    def rhs(t, s):
        y = c[iy] @ s + d[np.ix_(iy, iw)] @ ex(t)
        return a @ s + b[:, iw] @ ex(t) + b[:, iu] @ np.atleast_1d(law(y[0]))

    t = np.arange(periods * n + 1) / (n * f)
    sol = solve_ivp(rhs, (0, t[-1]), np.zeros(a.shape[0]), "DOP853", t_eval=t, rtol=1e-9,
                    atol=1e-13)  # fmt: skip
    y = c[iy] @ sol.y + d[np.ix_(iy, iw)] @ np.vstack([ex(tt) for tt in t]).T
    return plant, sol.y, y[0]


@pytest.mark.parametrize(
    ("f", "x"), [pytest.param(12.0, 1e-3, marks=pytest.mark.slow), (30.0, 0.5e-3)]
)
def test_the_loops_orbit_and_multipliers_are_the_time_integrations(f, x):
    f_arr, x_arr = np.array([f]), np.array([x])
    *_, mu, flow = _balanced(MOUNT, COIL, GAIN, f_arr, x_arr, 7, None)
    plant, states, v_c = _simulate(f, x)
    n = 64
    strobe = states[:, ::n][:, -4:]
    span = np.abs(states[:, -n:]).max(axis=1, keepdims=True)  # each state's own scale
    assert np.all(np.abs(strobe - strobe[:, -1:]) <= 1e-4 * span)  # settled: period 1
    last = v_c[-n - 1 : -1]
    v1 = 2 * np.mean(last * np.exp(-2j * math.pi * np.arange(n) / n))
    assert flow.chamber_velocity[0, 0] == pytest.approx(v1, rel=2e-3)
    # the multipliers: the perturbation of the settled orbit over one period, by finite
    # differences of the integrated flow (the monodromy of the loop's causal block)
    a, b, c, d = plant.state_matrices(f)
    iw, iu, iy = plant._iw, plant._iu, plant._iy
    law = plant.channels[0].law
    w = 2 * math.pi * f

    def rhs(t, s):
        e = np.array([x * np.cos(w * t), -x * w * np.sin(w * t)])
        y = c[iy] @ s + d[np.ix_(iy, iw)] @ e
        return a @ s + b[:, iw] @ e + b[:, iu] @ np.atleast_1d(law(y[0]))

    s0, nx = states[:, -1], a.shape[0]
    scale = np.maximum(np.abs(states[:, -n:]).max(axis=1), 1e-12)
    cols = []
    for i in range(nx):
        ends = []
        for sign in (1, -1):
            p = s0.copy()
            p[i] += sign * 1e-6 * scale[i]
            ends.append(solve_ivp(rhs, (0, 1 / f), p, "DOP853", rtol=1e-11, atol=1e-14).y[:, -1])
        cols.append((ends[0] - ends[1]) / (2e-6 * scale[i]))
    ref = np.sort(np.abs(np.linalg.eigvals(np.array(cols).T)))[::-1]
    assert np.abs(mu[0, 0, 0]) == pytest.approx(ref[0], abs=5e-3)


@pytest.mark.filterwarnings("ignore::mountctl.active.results.ActuatorLimitWarning")
def test_the_loop_warns_of_its_own_limits_and_orbits():
    """Large motion in the loop: the warnings name the loop's points, the masks are its own
    track flow's (not the passive mount's), and the loop's orbits are stable."""
    f = np.array([10.0, 20.0])
    with pytest.warns(FluidStrokeWarning, match=r"closed_loop_stiffness.*X = 2 mm, 10 Hz "
                      r"\(in the loop\)"):  # fmt: skip
        res = closed_loop_stiffness(MOUNT, COIL, GAIN, f, amplitude=[2e-3], harmonics=3)
    assert res.floquet_multipliers.shape[:2] == (1, 2) and res.stable.all()
    assert np.all(res.max_multiplier < 1.0)
    stroke = 2 * MOUNT.area_ratio * np.abs(res.track.chamber_velocity) / (2 * math.pi * f)
    assert np.array_equal(res.validity["stroke"], stroke / MOUNT.track_length > 1.0)
    with warnings.catch_warnings():
        warnings.simplefilter("error", UnstableOrbitWarning)
        with limits_expected():
            closed_loop_stiffness(MOUNT, COIL, GAIN, f, amplitude=[2e-3], harmonics=3)


def test_a_linear_loop_has_no_orbit_to_judge():
    res = closed_loop_stiffness(MOUNT, COIL, GAIN, [10.0, 20.0])
    assert res.floquet_multipliers is None and res.track is None
    assert res.stable.all() and np.isnan(res.max_multiplier).all()
    assert not any(m.any() for m in res.validity.values())
