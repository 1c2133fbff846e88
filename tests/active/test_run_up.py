"""The run-up's sampled-data stepping against the harmonic balance of the same nonlinear
loop, the filter's convergence on the nonlinear mount, and its warnings."""

from __future__ import annotations

import numpy as np
import pytest

from mountctl.active import assumed_voice_coil
from mountctl.active.fxlms import FxLMSOptions
from mountctl.active.paths import engine_on_active_mount
from mountctl.active.results import ActuatorLimitWarning, FilterDivergenceWarning
from mountctl.active.run_up import RunUpOptions, order_amplitude, run_up
from mountctl.engine.presets import yim2002_engine
from mountctl.mount.channels import nonlinear_channels
from mountctl.mount.presets import yim2002_mount
from mountctl.nonlinear.harmonic_balance import HBOptions, solve_periodic
from mountctl.nonlinear.lure import LurePlant

PARTS = (yim2002_mount(), assumed_voice_coil(), yim2002_engine())


def _hb_force(rpm, share):
    """|f_mount| at the second order from the harmonic balance of the loop, actuator off."""
    m, a, e = PARTS
    plant = engine_on_active_mount(e.mass, m, a, track="open", rubber="prony")
    lp = LurePlant(
        plant,
        excitation={"f_engine": 0},
        outputs=["f_mount"],
        channels=[nonlinear_channels(m)[0].renamed("mount")],
    )
    amp = share * 4 * e.reciprocating_mass * e.crank_radius**2 / e.rod_length
    amp *= (2 * np.pi * rpm / 60) ** 2
    sol = solve_periodic(lp, [2 * rpm / 60], np.array([[[0.0, amp]]]), 7, HBOptions(samples=256))
    return abs(sol.z[0, 0, 1, 0])


def test_constant_speed_run_equals_the_harmonic_balance():
    rpm, share = 2100.0, 0.05
    hb = _hb_force(rpm, share)
    err = []
    for sub in (1, 2):
        opts = RunUpOptions(
            rpm_start=rpm, rpm_end=rpm, duration=3.0, force_share=share, substeps=sub
        )
        _, amp = order_amplitude(run_up(*PARTS, None, opts), window=1.0)
        err.append(abs(amp[-1] - hb) / hb)
    assert err[1] < 2e-4  # measured 1.2e-4
    assert err[1] < 0.4 * err[0]  # the held track force: second order in the substep


def test_filter_cancels_the_order_on_the_nonlinear_mount():
    opts = RunUpOptions(rpm_start=1500.0, rpm_end=1500.0, duration=3.0, force_share=0.05)
    on = run_up(*PARTS, FxLMSOptions(step_size=0.005, normalised=True), opts)
    _, f_on = order_amplitude(on, window=0.5)
    hb = _hb_force(1500.0, 0.05)
    assert f_on[-1] < 1e-3 * hb  # measured 1e-4 N of 7.7 N
    assert not on.events.any and not on.diverged


def test_the_power_closes_the_coil_energy_balance():
    """u i delivered = R i^2 + K_f i v_a + d(L i^2 / 2): the coil's circuit, the right side
    from the sampled current and the stroke's finite-difference velocity (trapezoids)."""
    opts = RunUpOptions(rpm_start=2000.0, rpm_end=2400.0, duration=1.0, force_share=0.2,
                        substeps=4)  # fmt: skip
    res = run_up(*PARTS, FxLMSOptions(step_size=0.01, normalised=True), opts, warn=False)
    coil, dt = PARTS[1], 1.0 / opts.sample_rate
    e_in = res.power.sum() * dt
    i, v_a = res.current, np.gradient(res.stroke, dt)
    e_out = (
        np.trapezoid(coil.resistance * i**2, dx=dt)
        + np.trapezoid(coil.force_constant * i * v_a, dx=dt)
        + 0.5 * coil.inductance * (i[-1] ** 2 - i[0] ** 2)
    )
    assert abs(e_in - e_out) < 0.01 * e_out  # u_k i_k at the samples: 6 % off


def test_saturation_is_reported_naming_the_voltage():
    opts = RunUpOptions(rpm_start=3000.0, rpm_end=3300.0, duration=0.5, force_share=1.0)
    with pytest.warns(
        ActuatorLimitWarning, match=r"voltage \(drive voltage, V\) peak .* >= limit 12"
    ):
        res = run_up(*PARTS, FxLMSOptions(step_size=0.02, normalised=True), opts)
    assert res.events.first_time["voltage"] is not None
    assert np.abs(res.voltage).max() <= 12.0
    quiet = run_up(*PARTS, FxLMSOptions(step_size=0.02, normalised=True), opts, warn=False)
    assert quiet.events.any


def test_a_wrong_estimate_diverges_with_a_warning():
    opts = RunUpOptions(rpm_start=2000.0, rpm_end=2000.0, duration=3.0, force_share=0.05)
    fx = FxLMSOptions(step_size=0.05, normalised=True, estimate_phase=150.0)
    with pytest.warns(FilterDivergenceWarning, match="150 deg"):
        res = run_up(*PARTS, fx, opts, warn=False)
    assert res.diverged and np.all(np.isfinite(res.force))


def test_sample_rate_below_twice_the_order_raises():
    opts = RunUpOptions(rpm_end=6000.0, sample_rate=300.0, duration=0.1)
    with pytest.raises(ValueError, match="not above twice the order-2 frequency 200 Hz"):
        run_up(*PARTS, FxLMSOptions(), opts)


@pytest.mark.slow
def test_full_run_up_converges_through_the_sweep():
    res = run_up(*PARTS, FxLMSOptions(step_size=0.01, normalised=True), RunUpOptions(), warn=False)
    off = run_up(*PARTS, None, RunUpOptions(), warn=False)
    r, f_on = order_amplitude(res)
    _, f_off = order_amplitude(off)
    band = (r > 2000) & (r < 5000)
    assert np.all(f_on[band] < 0.05 * f_off[band])
