"""The closed loop with the nonlinear track: harmonic balance against a time integration of
the same loop, and the linear loop against its limits."""

from __future__ import annotations

import math
import warnings

import control as ct
import numpy as np
import pytest
from scipy.integrate import solve_ivp

from mountctl.active import assumed_voice_coil
from mountctl.active.closed_loop import (
    active_mount_loop,
    closed_loop_stiffness,
    feedforward_response,
)
from mountctl.active.fxlms import FxLMSOptions, optimal_filter
from mountctl.active.paths import control_paths
from mountctl.active.results import ActuatorLimitWarning, UnstableLoopError
from mountctl.active.run_up import RunUpOptions, run_up
from mountctl.engine.presets import yim2002_engine
from mountctl.mount.channels import nonlinear_channels
from mountctl.mount.presets import yim2002_mount
from mountctl.nonlinear.harmonic_balance import HBOptions

MOUNT = yim2002_mount()
ACT = assumed_voice_coil()
WC = 2 * math.pi * 30.0
CTRL = ct.ss(ct.tf([-0.05 * WC], [1, WC]), inputs=["f_base"], outputs=["u_act"])


def _time_integration(f, x_amp, periods=60):
    """First harmonic of f_base / X from a brute-force integration of the loop."""
    sys = active_mount_loop(
        MOUNT, ACT, CTRL, track="open", rubber="viscous", reference_frequency=f
    )
    a, b, c, d = (np.asarray(m, dtype=float) for m in (sys.A, sys.B, sys.C, sys.D))
    ins, outs = list(sys.input_labels), list(sys.output_labels)
    ix, iv, it = ins.index("x_top"), ins.index("v_top"), ins.index("f_track")
    iy, iz = outs.index("v_chamber"), outs.index("f_base")
    assert np.all(d[iy] == 0)
    law = nonlinear_channels(MOUNT)[0].law
    w = 2 * math.pi * f

    def inputs(t, x):
        u = np.zeros(len(ins))
        u[ix], u[iv] = x_amp * math.cos(w * t), -x_amp * w * math.sin(w * t)
        u[it] = float(law(c[iy] @ x))
        return u

    def rhs(t, x):
        return a @ x + b @ inputs(t, x)

    t_end = periods / f
    t = t_end - 1 / f + np.arange(512) / (512 * f)
    sol = solve_ivp(
        rhs,
        (0, t_end),
        np.zeros(a.shape[0]),
        t_eval=t,
        rtol=1e-10,
        atol=1e-14,
        method="LSODA",
        max_step=1 / (50 * f),
    )
    fb = np.array(
        [c[iz] @ sol.y[:, k] + d[iz] @ inputs(tk, sol.y[:, k]) for k, tk in enumerate(t)]
    )
    return 2 * np.mean(fb * np.exp(-1j * w * t)) / x_amp


@pytest.mark.parametrize("f", [10.0, 40.0])
def test_closed_loop_harmonic_balance_equals_the_time_integration(f):
    x_amp = 1e-3
    with warnings.catch_warnings():  # at 1 mm the linear drive passes the rail: flagged
        warnings.simplefilter("ignore", ActuatorLimitWarning)
        res = closed_loop_stiffness(
            MOUNT, ACT, CTRL, [f], amplitude=[x_amp], harmonics=7, options=HBOptions(samples=256)
        )
    ref = _time_integration(f, x_amp)
    assert abs(res.closed[0, 0] - ref) < 2e-3 * abs(ref)
    # the track's nonlinearity matters here: the linear design is off by more than that
    lin = closed_loop_stiffness(MOUNT, ACT, CTRL, [f])
    assert abs(lin.closed[0, 0] - ref) > 5 * abs(res.closed[0, 0] - ref)


def test_linear_loop_limits():
    f = np.array([1e-2, 2e4])
    res = closed_loop_stiffness(MOUNT, ACT, CTRL, f)
    # no static force through the actuator (the fluid escapes): K_cl(0) = K_off(0)
    assert abs(res.closed[0, 0] - res.off[0, 0]) < 1e-4 * abs(res.off[0, 0])
    # far above the piston's resonance its mass locks it: the passive mount again
    assert abs(res.off[0, 1] - res.passive[0, 1]) < 1e-4 * abs(res.passive[0, 1])


def test_unstable_linear_loop_raises_naming_the_pole():
    bad = ct.ss([], [], [], [[5.0]], inputs=["f_base"], outputs=["u_act"])
    with pytest.raises(UnstableLoopError, match="unstable: pole"):
        closed_loop_stiffness(MOUNT, ACT, bad, [10.0])


def test_filter_converged_in_time_cancels_in_the_balance():
    """The weight the filter converged to in the nonlinear run-up, fed as a fixed gain to the
    harmonic balance of the same loop, cancels the order there (measured 1.2e-5)."""
    engine = yim2002_engine()
    rpm, share = 1500.0, 0.05
    opts = RunUpOptions(rpm_start=rpm, rpm_end=rpm, duration=3.0, force_share=share)
    run = run_up(MOUNT, ACT, engine, FxLMSOptions(step_size=0.005, normalised=True), opts)
    amp = share * 4 * engine.reciprocating_mass * engine.crank_radius**2 / engine.rod_length
    amp *= (2 * np.pi * rpm / 60) ** 2
    f = 2 * rpm / 60
    # the run holds the drive over a sample (T) and the engine force over a substep (h): as
    # continuous phasors they carry the zero-order holds (1 - e^{-i w T}) / (i w T)
    zoh = lambda dt: (1 - np.exp(-2j * np.pi * f * dt)) / (2j * np.pi * f * dt)  # noqa: E731
    t_s, h = 1 / opts.sample_rate, 1 / (opts.sample_rate * opts.substeps)
    w_time = run.weights[-1, 0] * zoh(t_s) / (amp * zoh(h))
    hb = feedforward_response(
        engine.mass,
        MOUNT,
        ACT,
        [f],
        [amp * zoh(h)],
        [w_time],
        rubber="prony",
        options=HBOptions(samples=256),
    )
    off = feedforward_response(
        engine.mass, MOUNT, ACT, [f], [amp], [0.0], rubber="prony", options=HBOptions(samples=256)
    )
    assert abs(hb.transmitted[0]) < 1e-4 * abs(off.transmitted[0])
    # both orbits are stable (the run settled on the first), and their track flow is judged
    assert hb.stable.all() and off.stable.all() and np.all(hb.max_multiplier < 1.0)
    u_t = MOUNT.area_ratio * np.abs(off.track.chamber_velocity)
    reynolds = MOUNT.density * u_t * MOUNT.track_diameter / (MOUNT.density * MOUNT.viscosity)
    np.testing.assert_allclose(off.track.reynolds, reynolds, rtol=1e-12)
    assert sorted(off.validity) == sorted(hb.validity)


def test_a_missing_controller_is_named():
    with pytest.raises(ValueError, match=r"controller must be a control\.StateSpace"):
        closed_loop_stiffness(yim2002_mount(), assumed_voice_coil(), None, [10.0])


def test_primary_path_from_the_top_displacement_is_the_dynamic_stiffness():
    import dataclasses

    from mountctl import linear_dynamic_stiffness
    from mountctl.active.paths import displacement_paths
    from mountctl.active.presets import assumed_voice_coil
    from mountctl.mount.presets import yim2002_mount

    mount = yim2002_mount()
    # a piston of 1 mm^2 on a 1e8 N/m suspension: the mount is the passive one to ~1e-9
    blocked = dataclasses.replace(assumed_voice_coil(), area=1e-6, stiffness=1e8)
    f = np.array([0.5, 5.0, 11.0, 30.0, 120.0])
    paths = displacement_paths(mount, blocked, rubber="prony")
    p, _ = paths.at(f, sampled=False)
    k = linear_dynamic_stiffness(mount, f, rubber="prony").stiffness[0]
    np.testing.assert_allclose(p, k, rtol=1e-6)
    # with the real actuator: the block's two inputs, x_top and v_top = i w x_top
    act = assumed_voice_coil()
    paths = displacement_paths(mount, act, rubber="prony")
    p, _ = paths.at(f, sampled=False)
    g = paths.plant["f_base", ["x_top", "v_top"]]
    h = np.asarray(ct.frequency_response(g, 2 * np.pi * f).complex)[0]
    np.testing.assert_allclose(p, h[0] + 2j * np.pi * f * h[1], rtol=1e-9)
    assert np.abs(p - k).max() > 1e-3 * np.abs(k).max()  # the piston's compliance shows
    with pytest.raises(ValueError, match="improper"):
        displacement_paths(mount, act, rubber="viscous")


def test_the_passive_comparison_warns_once_under_closed_loop_stiffness():
    import warnings

    from mountctl.active.presets import assumed_voice_coil
    from mountctl.mount.presets import yim2002_mount
    from mountctl.warnings import CavitationWarning

    wc = 2 * math.pi * 30.0
    k = ct.ss(ct.tf([-0.05 * wc], [1, wc]), inputs=["f_base"], outputs=["u_act"])
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        closed_loop_stiffness(
            yim2002_mount(), assumed_voice_coil(), k, [5.0, 11.0], amplitude=[3e-3], harmonics=3
        )
    cav = [w for w in caught if issubclass(w.category, CavitationWarning)]
    assert len(cav) == 1 and str(cav[0].message).startswith("closed_loop_stiffness:")
    assert "X = 3 mm" in str(cav[0].message) and cav[0].filename == __file__
    assert not any("dynamic_stiffness" in str(w.message) for w in caught)


def test_frequency_domain_tools_flag_the_actuator_limits():
    mount, coil = yim2002_mount(), assumed_voice_coil()
    wc = 2 * np.pi * 30.0
    k = ct.ss(ct.tf([-0.05 * wc], [1, wc]), inputs=["f_base"], outputs=["u_act"])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        res = closed_loop_stiffness(mount, coil, k, [5.0, 10.0], amplitude=[1e-3], harmonics=1)
    # the oracle: the drive's own phasor against the 12 V rail
    np.testing.assert_array_equal(res.over_limit["voltage"], np.abs(res.drive) > 12.0)
    assert res.over_limit["voltage"].any()
    with pytest.warns(
        ActuatorLimitWarning, match=r"voltage \(drive voltage, V\) up to .* > limit 12"
    ):
        closed_loop_stiffness(mount, coil, k, [5.0], amplitude=[1e-3], harmonics=1)
    paths = control_paths(75.0, mount, coil)
    w = optimal_filter(paths, [100.0], sampled=False)
    with pytest.warns(ActuatorLimitWarning, match="feedforward_response.*voltage"):
        ff = feedforward_response(75.0, mount, coil, [100.0], [5000.0], w, harmonics=1)
    assert ff.over_limit["voltage"][0] and abs(w[0] * 5000.0) > 12.0


def test_lqg_controller_on_f_mount_is_accepted_as_the_base_force():
    mount, coil = yim2002_mount(), assumed_voice_coil()
    wc = 2 * np.pi * 30.0
    tf = ct.tf([-0.05 * wc], [1, wc])
    a = closed_loop_stiffness(mount, coil, ct.ss(tf, inputs=["f_base"], outputs=["u_act"]),
                              [20.0, 100.0])  # fmt: skip
    b = closed_loop_stiffness(mount, coil, ct.ss(tf, inputs=["f_mount"], outputs=["u_act"]),
                              [20.0, 100.0])  # fmt: skip
    np.testing.assert_allclose(a.closed, b.closed, rtol=1e-12)


def test_nan_inputs_are_refused_by_name():
    mount, coil = yim2002_mount(), assumed_voice_coil()
    nan_k = ct.ss([], [], [], [[np.nan]], inputs=["f_base"], outputs=["u_act"], name="k")
    with pytest.raises(ValueError, match=r"controller 'k'.*non-finite"):
        closed_loop_stiffness(mount, coil, nan_k, [10.0])
    with pytest.raises(ValueError, match="filter must be finite"):
        feedforward_response(75.0, mount, coil, [100.0], [10.0], [np.nan])
    with pytest.raises(ValueError, match="Nyquist"):
        optimal_filter(control_paths(75.0, mount, coil), [3000.0])
