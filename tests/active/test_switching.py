"""The valve switched and the orifice varied during a run, against the balance and solve_ivp."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from mountctl.active.presets import assumed_switchable_mount
from mountctl.active.run_up import RunUpOptions, order_amplitude
from mountctl.active.switching import switched_run
from mountctl.engine.on_mount import engine_on_mount, engine_response
from mountctl.mount.channels import nonlinear_channels
from mountctl.presets import yim2002_engine

RPM = 900.0
F = 2 * RPM / 60  # Hz, the second order
SW, ENGINE = assumed_switchable_mount(), yim2002_engine()


def _options(duration, substeps=4):
    return RunUpOptions(
        rpm_start=RPM, rpm_end=RPM * (1 + 1e-12), duration=duration, sample_rate=4000.0,
        substeps=substeps, force_share=1.0,
    )  # fmt: skip


def test_away_from_the_switch_each_state_is_its_harmonic_balance():
    run = switched_run(
        SW, ENGINE, _options(3.0), schedule=lambda t, r: t < 1.5, rubber="viscous",
        reference_frequency=F,
    )  # fmt: skip
    (ev,) = run.events
    assert ev.time == pytest.approx(1.5) and not ev.opened
    _, amp = order_amplitude(run, window=0.1)
    idle = engine_response(SW.idle, ENGINE, [RPM], 5).transmitted_force[0]
    drive = engine_response(SW.drive, ENGINE, [RPM], 5).transmitted_force[0]
    assert amp[12:15] == pytest.approx(idle, rel=0.01)  # 1.2-1.5 s, valve open
    assert amp[-5:] == pytest.approx(drive, rel=2e-3)  # 2.5-3 s, closed
    assert ev.peak_after > 1.5 * drive  # the transient at the switch shows
    assert ev.settled is not None and 0.05 < ev.settled < 0.5


def test_the_switched_run_matches_solve_ivp_of_the_switched_ode():
    t_s, t_end = 0.3, 0.5
    runs = [
        switched_run(
            SW,
            ENGINE,
            _options(t_end, substeps=m),
            schedule=lambda t, r: t < t_s,
            rubber="viscous",
            reference_frequency=F,
        )
        for m in (8, 16)
    ]
    run = runs[0]
    k_f = 4.0 * ENGINE.reciprocating_mass * ENGINE.crank_radius**2 / ENGINE.rod_length
    w = 2 * math.pi * RPM / 60

    def parts(m):
        s = engine_on_mount(ENGINE, m, track="open", rubber="viscous", reference_frequency=F)
        s = s[["f_mount", "v_chamber_mount"], ["f_engine", "f_track_mount"]]
        mats = [np.asarray(x, dtype=float) for x in (s.A, s.B, s.C, s.D)]
        return (*mats, nonlinear_channels(m)[0].law)

    idle, drive = parts(SW.idle), parts(SW.drive)

    def inputs(t, x, p):
        return [k_f * w * w * math.cos(2 * w * t), float(p[4](p[2][1] @ x))]

    def rhs(p):
        return lambda t, x: p[0] @ x + p[1] @ inputs(t, x, p)

    tol = {"rtol": 1e-10, "atol": 1e-14, "method": "DOP853", "dense_output": True}
    s1 = solve_ivp(rhs(idle), (0.0, t_s), np.zeros(idle[0].shape[0]), **tol)
    s2 = solve_ivp(rhs(drive), (t_s, t_end), s1.y[:, -1], **tol)
    force = []
    for t in run.time:
        p, sol = (idle, s1) if t < t_s else (drive, s2)
        x = sol.sol(t)
        force.append(p[2][0] @ x + p[3][0] @ inputs(t, x, p))
    force = np.array(force)
    err = [np.abs(force - r.force).max() / np.abs(force).max() for r in runs]
    # the held inputs make the steps first order: halving the step halves the error
    assert err[1] < 2.5e-3 and err[0] / err[1] == pytest.approx(2.0, rel=0.15), err


def test_the_orifice_loss_as_a_time_varying_input():
    k_hi = 40.0
    run = switched_run(
        SW.drive, ENGINE, _options(2.5), minor_loss=lambda t, r: np.where(t < 1.0, 0.0, k_hi),
        rubber="viscous", reference_frequency=F,
    )  # fmt: skip
    assert run.minor_loss[0] == 0.0 and run.minor_loss[-1] == k_hi and not run.events
    _, amp = order_amplitude(run, window=0.1)
    hi = dataclasses.replace(SW.drive, minor_loss=k_hi)
    lo = dataclasses.replace(SW.drive, minor_loss=0.0)
    assert amp[7:10] == pytest.approx(
        engine_response(lo, ENGINE, [RPM], 5).transmitted_force[0], rel=0.01
    )
    assert amp[-4:] == pytest.approx(
        engine_response(hi, ENGINE, [RPM], 5).transmitted_force[0], rel=3e-3
    )
    # the law is affine in K: the run's weighting of the two laws is exact
    v = np.linspace(-2.0, 2.0, 9)
    laws = [
        nonlinear_channels(dataclasses.replace(SW.drive, minor_loss=k))[0].law
        for k in (0.0, 1.0, k_hi)
    ]
    np.testing.assert_allclose(
        laws[2](v), laws[0](v) + k_hi * (laws[1](v) - laws[0](v)), rtol=1e-12, atol=1e-12
    )


def test_bad_input_is_named():
    with pytest.raises(ValueError, match="schedule must return"):
        switched_run(SW, ENGINE, _options(0.1), schedule=lambda t, r: True)
    with pytest.raises(ValueError, match="minor_loss must return"):
        switched_run(SW, ENGINE, _options(0.1), minor_loss=lambda t, r: -np.ones_like(t))
