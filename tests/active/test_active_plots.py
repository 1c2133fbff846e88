"""The controlled mounts' figures draw their results: each plot's lines and points against the
arrays of the result it was given (Agg backend)."""

from __future__ import annotations

import dataclasses
import warnings

import control as ct
import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np
import pytest

from mountctl.active import assumed_voice_coil
from mountctl.active.closed_loop import closed_loop_stiffness
from mountctl.active.fxlms import FxLMSOptions, fxlms_analysis
from mountctl.active.paths import control_paths
from mountctl.active.plots import (
    closed_loop_stiffness_plot,
    fxlms_stability_plot,
    paths_plot,
    switchable_plot,
)
from mountctl.active.presets import assumed_switchable_mount
from mountctl.active.results import ActuatorLimitWarning
from mountctl.active.semi_active import switchable_response
from mountctl.engine.presets import yim2002_engine
from mountctl.mount.presets import yim2002_mount

MOUNT, ACT = yim2002_mount(), assumed_voice_coil()
# force feedback, a static -0.1 V/N (past the rail at 1 mm somewhere on 5-40 Hz)
CTRL = ct.ss([], [], [], [[-0.1]], inputs=["f_base"], outputs=["u_act"])


@pytest.fixture(autouse=True)
def _close():
    yield
    plt.close("all")


def _line(ax, label):
    (line,) = [ln for ln in ax.get_lines() if ln.get_label() == label]
    return line.get_xdata(), line.get_ydata()


def test_fxlms_stability_plot_draws_the_bound_and_the_runs():
    paths = control_paths(75.0, MOUNT, ACT)
    fx = FxLMSOptions(step_size=0.01, normalised=True)
    gains, phases = np.array([0.5, 1.0, 2.0]), np.array([0.0, 45.0, 80.0, 100.0, 120.0])
    bound = np.array([
        [fxlms_analysis(paths, [3000.0], dataclasses.replace(
            fx, estimate_gain=g, estimate_phase=ph)).exact_step_bound[0, 0] for ph in phases]
        for g in gains
    ])  # fmt: skip
    assert (bound[:, -2:] == 0).all() and (bound[:, 0] > 0.01).all()  # past 90 deg: none
    trials = [(1.0, 0.0, True), (1.0, 100.0, False)]
    ax = fxlms_stability_plot(gains, phases, bound, step_size=0.01, trials=trials)
    assert isinstance(ax, matplotlib.axes.Axes)
    mesh = ax.collections[0].get_array()
    shown = np.ma.masked_invalid(np.log10(np.where(bound > 0, bound, np.nan)))
    np.testing.assert_array_equal(mesh.mask.reshape(bound.shape), shown.mask)
    np.testing.assert_allclose(mesh.compressed(), shown.compressed())
    assert _line(ax, "converged (run)") == ([0.0], [1.0])
    assert _line(ax, "not converged (run)") == ([100.0], [1.0])
    assert "bound = step used (0.01)" in [t.get_text() for t in ax.get_legend().get_texts()]


def test_closed_loop_stiffness_plot_draws_each_loop_and_the_limit_crosses():
    f = np.array([5.0, 10.0, 20.0, 40.0])
    lin = closed_loop_stiffness(MOUNT, ACT, CTRL, f)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ActuatorLimitWarning)
        amp = closed_loop_stiffness(MOUNT, ACT, CTRL, f, amplitude=[1e-3])
    assert any(m.any() for m in amp.over_limit.values())  # 1 mm passes the rail somewhere
    ax = closed_loop_stiffness_plot([lin, amp])
    assert isinstance(ax, matplotlib.axes.Axes)
    x, y = _line(ax, "passive, small amplitude")
    np.testing.assert_allclose(y, np.abs(lin.passive[0]) / 1e3)
    np.testing.assert_allclose(x, f)
    np.testing.assert_allclose(_line(ax, "actuator off")[1], np.abs(lin.off[0]) / 1e3)
    np.testing.assert_allclose(_line(ax, "closed loop, linear design")[1],
                               np.abs(lin.closed[0]) / 1e3)  # fmt: skip
    np.testing.assert_allclose(_line(ax, "closed loop, X = 1 mm, H = 1")[1],
                               np.abs(amp.closed[0]) / 1e3)  # fmt: skip
    hot = np.logical_or.reduce(list(amp.over_limit.values()))[0]
    xs, ys = _line(ax, "past an actuator limit")
    np.testing.assert_allclose(xs, f[hot])
    np.testing.assert_allclose(ys, np.abs(amp.closed[0][hot]) / 1e3)


def test_closed_loop_stiffness_plot_names_the_amplitude_of_its_passive_curve():
    """With an amplitude result first, the passive and off curves are at its amplitude."""
    f = np.array([5.0, 20.0])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ActuatorLimitWarning)
        amp = closed_loop_stiffness(MOUNT, ACT, CTRL, f, amplitude=[1e-3])
    ax = closed_loop_stiffness_plot([amp])
    np.testing.assert_allclose(_line(ax, "passive, X = 1 mm")[1], np.abs(amp.passive[0]) / 1e3)
    np.testing.assert_allclose(_line(ax, "actuator off, X = 1 mm")[1], np.abs(amp.off[0]) / 1e3)


def test_paths_plot_draws_both_paths_continuous_and_sampled():
    paths = control_paths(75.0, MOUNT, ACT)
    f = np.geomspace(1.0, 1000.0, 40)
    axs = paths_plot(paths, f)
    assert len(axs) == 2 and all(isinstance(a, matplotlib.axes.Axes) for a in axs)
    for sampled, tag in ((False, "continuous"), (True, "ZOH")):
        p, s = paths.at(f, sampled=sampled)
        for name, g in (("P (N/N)", p), ("S (N/V)", s)):
            x, y = _line(axs[0], f"{name}, {tag}")
            np.testing.assert_allclose(x, f)
            np.testing.assert_allclose(y, np.abs(g))
    # the phases, in the same order (continuous P, S, then sampled P, S)
    ref = [paths.at(f, sampled=s)[k] for s in (False, True) for k in (0, 1)]
    drawn = [ln.get_ydata() for ln in axs[1].get_lines()]
    assert len(drawn) == 4
    for y, g in zip(drawn, ref, strict=True):
        np.testing.assert_allclose(y, np.degrees(np.unwrap(np.angle(g))))


def test_switchable_plot_draws_both_states_and_the_switched_force():
    rpm = np.linspace(700.0, 3000.0, 12)
    res = switchable_response(assumed_switchable_mount(), yim2002_engine(), rpm)
    assert res.idle_state.any() and not res.idle_state.all()
    ax = switchable_plot(res)
    assert isinstance(ax, matplotlib.axes.Axes)
    for label, y in (("valve closed (track)", res.drive_force),
                     ("valve open (bypass)", res.idle_force),
                     ("switched", res.transmitted_force)):  # fmt: skip
        x, drawn = _line(ax, label)
        np.testing.assert_allclose(x, rpm)
        np.testing.assert_allclose(drawn, y)
    # the switched force is the open valve's below the switch speed, the closed one's above
    np.testing.assert_allclose(
        res.transmitted_force, np.where(res.idle_state, res.idle_force, res.drive_force)
    )
    vlines = [ln for ln in ax.get_lines() if np.ptp(ln.get_xdata()) == 0]
    assert [ln.get_xdata()[0] for ln in vlines] == [res.mount.switch_rpm]
