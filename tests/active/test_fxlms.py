"""The filtered-x LMS against closed forms and a direct eigenvalue analysis of the averaged
update built from the sampled signals themselves."""

from __future__ import annotations

import functools
import math

import control as ct
import numpy as np
import pytest

from mountctl.active import assumed_voice_coil
from mountctl.active.fxlms import (
    FxLMSOptions,
    fxlms_analysis,
    optimal_filter,
    order_frequencies,
    simulate_fxlms,
)
from mountctl.active.paths import control_paths
from mountctl.active.results import ActuatorLimitWarning, FilterDivergenceWarning
from mountctl.mount.presets import yim2002_mount

PATHS = control_paths(75.0, yim2002_mount(), assumed_voice_coil(), sample_rate=4000.0)
RPM = 3000.0  # order 2 at 100 Hz: 40 samples per period


def _order_phasor(t, y, f):
    """Least-squares phasor of y at f over the samples (removes other frequencies)."""
    basis = np.stack([np.cos(2 * np.pi * f * t), -np.sin(2 * np.pi * f * t)], 1)
    re, im = np.linalg.lstsq(basis, y, rcond=None)[0]
    return re + 1j * im


def _closed_form(f):
    """P and S of the ZOH-sampled paths at f, straight from python-control."""
    w = 2 * np.pi * f
    p = ct.frequency_response(ct.c2d(PATHS.plant["f_mount", "f_engine"], 2.5e-4), w).complex
    s = ct.frequency_response(ct.c2d(PATHS.plant["f_mount", "u_act"], 2.5e-4), w).complex
    return complex(p.ravel()[0]), complex(s.ravel()[0])


@pytest.mark.parametrize("leakage", [0.0, 2e-3])
def test_converged_filter_and_residual_match_the_closed_form(leakage):
    opts = FxLMSOptions(step_size=0.01, normalised=True, leakage=leakage)
    force = 10.0  # N at the order
    run = simulate_fxlms(PATHS, RPM, [force], opts, duration=1.5)
    p, s = _closed_form(100.0)
    d = p * force
    # the averaged update's fixed point, derived by hand: nu = 1/|S|^2, c = gamma + nu/2 |S|^2
    c = leakage + 0.5
    w_expected = -(0.5 * np.conj(s) * d / abs(s) ** 2) / c
    assert abs(run.weights[-1, 0] - w_expected) < 2e-3 * abs(w_expected)
    if leakage == 0.0:
        assert abs(w_expected + d / s) < 1e-12 * abs(d / s)  # = -P F / S
    tail = slice(-400, None)  # the last 0.1 s
    e = _order_phasor(run.time[tail], run.error[tail], 100.0)
    expected = abs(d) * leakage / c
    assert abs(abs(e) - expected) < 2e-3 * abs(d) + 0.02 * expected


@functools.cache
def _filtered_references(f=100.0, periods=100):
    """cos and sin through the sampled secondary path (ct.forced_response), transients gone."""
    dt = 1.0 / PATHS.sample_rate
    n = round(periods / (f * dt))
    t = np.arange(2 * n) * dt
    sec = ct.c2d(PATHS.plant["f_mount", "u_act"], dt)
    s_c = ct.forced_response(sec, t, np.cos(2 * np.pi * f * t)).outputs[n:]
    s_s = ct.forced_response(sec, t, np.sin(2 * np.pi * f * t)).outputs[n:]
    return s_c, s_s


def _averaged_matrix(mu, gain, phase_deg, normalised=True):
    """The real 2 x 2 averaged update, from the reference sequences filtered by the sampled
    secondary path and the estimate built from them."""
    s_c, s_s = _filtered_references()
    phi = math.radians(phase_deg)
    r_a = gain * (math.cos(phi) * s_c - math.sin(phi) * s_s)
    r_b = gain * (math.sin(phi) * s_c + math.cos(phi) * s_s)
    r, s = np.stack([r_a, r_b]), np.stack([s_c, s_s])
    nu = 1.0 / np.mean(r_a**2 + r_b**2) if normalised else 1.0
    return np.eye(2) - mu * nu * (r @ s.T) / s.shape[1]


@pytest.mark.parametrize("phase", [0.0, 45.0, 85.0, 95.0, 120.0])
@pytest.mark.parametrize("gain", [0.5, 2.0])
def test_step_bound_and_phase_condition_against_eigenvalues(gain, phase):
    opts = FxLMSOptions(step_size=0.3, normalised=True, estimate_gain=gain, estimate_phase=phase)
    a = fxlms_analysis(PATHS, [RPM], opts)
    rho = max(abs(np.linalg.eigvals(_averaged_matrix(0.3, gain, phase))))
    assert abs(a.averaged_radius[0, 0] - rho) < 1e-3
    bound = a.averaged_step_bound[0, 0]
    assert (bound > 0) == (abs(phase) < 90)
    assert bool(a.averaged_radius[0, 0] < 1) == (0.3 < bound) == (rho < 1)
    if phase < 90:  # the eigenvalues cross the unit circle at the reported bound
        inside = max(abs(np.linalg.eigvals(_averaged_matrix(0.99 * bound, gain, phase))))
        outside = max(abs(np.linalg.eigvals(_averaged_matrix(1.01 * bound, gain, phase))))
        assert inside < 1 < outside
    else:  # past 90 deg no step converges
        assert bound == 0.0
        for mu in (1e-4, 1e-2, 1.0):
            assert max(abs(np.linalg.eigvals(_averaged_matrix(mu, gain, phase)))) > 1


def test_plain_lms_bound_scales_with_the_secondary_gain():
    a = fxlms_analysis(PATHS, [RPM], FxLMSOptions(step_size=1e-3))
    s = abs(_closed_form(100.0)[1])
    assert np.isclose(
        a.averaged_step_bound[0, 0], 4.0 / s**2, rtol=1e-9
    )  # 2 Re c / |c|^2, c = |S|^2/2
    rho = max(abs(np.linalg.eigvals(_averaged_matrix(1e-3, 1.0, 0.0, normalised=False))))
    assert abs(a.averaged_radius[0, 0] - rho) < 1e-4


def test_past_90_degrees_the_run_diverges_with_a_warning_naming_the_phase():
    opts = FxLMSOptions(step_size=0.02, normalised=True, estimate_phase=110.0)
    with pytest.warns(FilterDivergenceWarning, match="phase error .* 110.0 deg"):
        run = simulate_fxlms(PATHS, RPM, [10.0], opts, duration=3.0, warn=False)
    assert run.diverged and np.all(np.isfinite(run.error))
    p, _ = PATHS.at([100.0])  # caught by the error, 10 x the uncontrolled, before the rail
    assert np.abs(run.error).max() > 10 * abs(p[0]) * 10.0
    ok = simulate_fxlms(
        PATHS,
        RPM,
        [10.0],
        FxLMSOptions(step_size=0.02, normalised=True, estimate_phase=70.0),
        duration=1.5,
    )
    assert not ok.diverged


def test_two_orders_converge_together():
    opts = FxLMSOptions(orders=(2.0, 4.0), step_size=0.01, normalised=True)
    run = simulate_fxlms(PATHS, RPM, [10.0, 3.0], opts, duration=1.5)
    for j, (f, amp) in enumerate([(100.0, 10.0), (200.0, 3.0)]):
        p, s = _closed_form(f)
        assert abs(run.weights[-1, j] + p * amp / s) < 3e-3 * abs(p * amp / s)


def test_sample_rate_below_twice_the_order_frequency_raises():
    with pytest.raises(ValueError, match="order-4 frequency 400 Hz at 6000 rpm"):
        order_frequencies([1000.0, 6000.0], [2.0, 4.0], sample_rate=700.0)
    slow = control_paths(75.0, yim2002_mount(), assumed_voice_coil(), sample_rate=150.0)
    with pytest.raises(ValueError, match="not above twice"):
        fxlms_analysis(slow, [3000.0])


def test_the_drive_is_clipped_at_the_rail_and_the_limits_are_events_with_times():
    act = PATHS.actuator
    opts = FxLMSOptions(step_size=0.01, normalised=True)
    big = 20.0 * act.max_voltage / abs(optimal_filter(PATHS, [100.0])[0])  # N: 20 x the rail
    with pytest.warns(ActuatorLimitWarning, match=r"voltage \(drive voltage, V\)") as rec:
        run = simulate_fxlms(PATHS, RPM, [big], opts, duration=0.5)
    assert np.abs(run.drive).max() == pytest.approx(act.max_voltage)
    t_v = run.events.first_time["voltage"]
    assert t_v == run.time[np.argmax(np.abs(run.drive) >= act.max_voltage)]
    # the stroke's events against its own samples, and its warning names the quantity
    text = str(rec[0].message)
    if run.events.first_time["stroke"] is not None:
        assert "stroke (piston stroke, mm)" in text
    assert run.events.peaks["stroke"] == pytest.approx(np.abs(run.stroke).max())
    free = simulate_fxlms(PATHS, RPM, [big], opts, duration=0.5, saturate=False, warn=False)
    assert np.abs(free.drive).max() > 5 * act.max_voltage


def test_an_actuator_past_its_stroke_warns_naming_the_stroke():
    import dataclasses

    short = dataclasses.replace(assumed_voice_coil(), max_stroke=1e-5)
    paths = control_paths(75.0, yim2002_mount(), short)
    opts = FxLMSOptions(step_size=0.01, normalised=True)
    with pytest.warns(ActuatorLimitWarning, match=r"stroke \(piston stroke, mm\) peak"):
        run = simulate_fxlms(paths, RPM, [100.0], opts, duration=0.5)  # 0.5 V, 29 um
    t_s = run.events.first_time["stroke"]
    assert t_s == run.time[np.argmax(np.abs(run.stroke) >= 1e-5)]


def _brute_force_growth(mu, n=80000):
    """|W - W_end| growth of a few-line FxLMS on the ZOH secondary path from ct.c2d (no
    disturbance: W's deviation from the optimum, started at 1 V), ratio of the last to the
    middle 0.1 s of |W|."""
    sec = ct.c2d(PATHS.plant["f_mount", "u_act"], 1.0 / PATHS.sample_rate, "zoh")
    a, b, c, d = (np.asarray(m, dtype=float) for m in (sec.A, sec.B, sec.C, sec.D))
    th = 2 * np.pi * 100.0 / PATHS.sample_rate
    z1 = np.exp(1j * th)
    s_hat = (c @ np.linalg.solve(z1 * np.eye(a.shape[0]) - a, b) + d).item()
    nu = 1.0 / (1e-9 + abs(s_hat) ** 2)
    x, w, mags = np.zeros(a.shape[0]), 1.0 + 0j, []
    for k in range(n):
        z = np.exp(1j * th * k)
        u = (w * z).real
        e = c[0] @ x + d[0, 0] * u
        x = a @ x + b[:, 0] * u
        w = w - mu * nu * e * np.conj(s_hat * z)
        mags.append(abs(w))
    return max(mags[-400:]) / max(mags[n // 2 - 400 : n // 2])


def test_exact_step_bound_against_a_brute_force_filter():
    opts = FxLMSOptions(step_size=0.05, normalised=True)
    a = fxlms_analysis(PATHS, [RPM], opts)
    assert a.averaged_step_bound[0, 0] > 3.9  # the averaged update promises mu < 4
    bound = a.exact_step_bound[0, 0]
    assert 0.03 < bound < 0.06
    assert not a.converges[0, 0] and a.exact_radius[0, 0] > 1
    assert _brute_force_growth(0.92 * bound) < 1e-2  # decays on one side
    assert _brute_force_growth(1.08 * bound) > 1e2  # grows on the other


def test_a_diverging_filter_under_the_rail_is_caught_by_the_error():
    opts = FxLMSOptions(step_size=0.05, normalised=True)
    with pytest.warns(FilterDivergenceWarning, match=r"error f_mount \|e\|"):
        run = simulate_fxlms(PATHS, RPM, [10.0], opts, duration=5.0, warn=False)
    assert run.diverged and run.time[-1] < 4.9
    p, _ = PATHS.at([100.0])
    assert np.abs(run.error[-40:]).max() > 5 * abs(p[0]) * 10.0  # the error had grown
    ok = simulate_fxlms(PATHS, RPM, [10.0], FxLMSOptions(step_size=0.03, normalised=True),
                        duration=2.0, warn=False)  # fmt: skip
    assert not ok.diverged and np.abs(ok.error[-400:]).max() < 0.05 * abs(p[0]) * 10.0


def test_a_nan_force_is_refused_by_name():
    with pytest.raises(ValueError, match="force"):
        simulate_fxlms(PATHS, RPM, [np.nan], FxLMSOptions())
