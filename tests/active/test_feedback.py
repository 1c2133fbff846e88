"""Feedback designs against scipy's Riccati solver, eigenvalues of assembled matrices, the
closed loop's own responses and a dense singular-value sweep."""

from __future__ import annotations

import control as ct
import numpy as np
import pytest
import scipy.linalg

from mountctl.active import assumed_voice_coil
from mountctl.active.feedback import (
    check_stable,
    closed_loop,
    loop_analysis,
    lqg_controller,
    lqr_design,
    mixsyn_design,
)
from mountctl.active.paths import engine_on_active_mount
from mountctl.active.results import DesignSpecWarning, UnstableLoopError, UnstableLoopWarning
from mountctl.mount.presets import yim2002_mount

PLANT = engine_on_active_mount(75.0, yim2002_mount(), assumed_voice_coil())
A = np.asarray(PLANT.A)
B = np.asarray(PLANT["f_mount", "u_act"].B)
BW = np.asarray(PLANT["f_mount", "f_engine"].B)
C = np.asarray(PLANT["f_mount", "u_act"].C)


def test_lqr_gain_equals_the_scipy_riccati_solution():
    q, r, eps = 2.0, 1e-2, 1e-6
    d = lqr_design(PLANT, q=q, r=r, state_weight=eps)
    qm = q * C.T @ C + eps * np.eye(A.shape[0])
    x = scipy.linalg.solve_continuous_are(A, B, qm, np.array([[r]]))
    k = B.T @ x / r
    np.testing.assert_allclose(d.gain, k, rtol=1e-7, atol=1e-9 * np.abs(k).max())
    np.testing.assert_allclose(
        np.sort_complex(d.regulator_poles),
        np.sort_complex(np.linalg.eigvals(A - B @ k)),
        rtol=1e-7,
    )


def test_lqg_closed_loop_poles_are_those_of_the_assembled_matrices():
    d = lqg_controller(PLANT, r=1e-2)
    cl = closed_loop(PLANT, d.controller, inputs=["f_engine"], outputs=["f_mount"])
    k, lk = d.gain, d.kalman_gain
    big = np.block([[A, -B @ k], [lk @ C, A - B @ k - lk @ C]])
    got = np.sort_complex(np.linalg.eigvals(np.asarray(cl.A)))
    want = np.sort_complex(np.linalg.eigvals(big))
    sep = np.sort_complex(np.concatenate([np.linalg.eigvals(A - B @ k),
                                          np.linalg.eigvals(A - lk @ C)]))  # fmt: skip
    np.testing.assert_allclose(got, want, rtol=1e-6)
    np.testing.assert_allclose(got, sep, rtol=1e-6)
    assert np.all(check_stable(cl).real < 0)


def test_sensitivity_is_the_closed_over_open_disturbance_response():
    d = lqg_controller(PLANT, r=1e-2)
    f = np.logspace(0, 3, 200)
    la = loop_analysis(PLANT["f_mount", "u_act"], d.controller, f)
    cl = closed_loop(PLANT, d.controller, inputs=["f_engine"], outputs=["f_mount"])
    w = 2 * np.pi * f
    ratio = (
        ct.frequency_response(cl, w).complex.ravel()
        / ct.frequency_response(PLANT["f_mount", "f_engine"], w).complex.ravel()
    )
    np.testing.assert_allclose(la.sensitivity, ratio, rtol=1e-6)
    np.testing.assert_allclose(la.sensitivity + la.complementary, 1.0, atol=1e-12)
    assert la.sensitivity_peak == pytest.approx(np.abs(ratio).max(), rel=1e-6)


def test_an_unstable_loop_is_named():
    gain = ct.ss([], [], [], [[2.0]], inputs=["f_mount"], outputs=["u_act"], name="k")
    cl = closed_loop(PLANT, gain, inputs=["f_engine"], outputs=["f_mount"])
    with pytest.raises(UnstableLoopError, match=r"closed loop is unstable: pole .* Hz"):
        check_stable(cl)


def test_mixsyn_norm_against_a_dense_singular_value_sweep():
    pytest.importorskip("slycot")
    plant = engine_on_active_mount(75.0, yim2002_mount(), assumed_voice_coil(), rubber="elastic")
    g = plant["f_mount", "u_act"]
    w1 = ct.ss(0.5 * ct.tf([1, 2 * np.pi * 5], [1, 2 * np.pi * 0.05]))
    w2 = ct.ss(ct.tf([0.01], [1]))
    with pytest.warns(DesignSpecWarning):  # W1's DC gain 50 is out of reach: gamma = 50
        k, cl, gamma = mixsyn_design(g, w1, w2)
    f = np.logspace(-2, 4, 3000)
    sv = [np.linalg.svd(cl(2j * np.pi * x), compute_uv=False).max() for x in f]
    assert max(sv) <= gamma * (1 + 1e-9)
    assert max(sv) >= 0.95 * gamma
    loop = closed_loop(plant, ct.ss(k, inputs=["f_mount"], outputs=["u_act"], name="hinf"),
                       inputs=["f_engine"], outputs=["f_mount"])  # fmt: skip
    check_stable(loop)


def test_loop_analysis_reports_closed_loop_stability_and_no_margins_when_unstable():
    g = PLANT["f_mount", "u_act"]
    k_un = ct.ss(ct.tf(1, [1, -10]), inputs=["f_mount"], outputs=["u_act"], name="k")
    with pytest.raises(UnstableLoopError):  # the oracle: the interconnected loop's poles
        check_stable(closed_loop(PLANT, k_un, inputs=["f_engine"], outputs=["f_mount"]))
    with pytest.warns(UnstableLoopWarning, match="closed loop is unstable"):
        la = loop_analysis(g, k_un, np.logspace(0, 3, 200))
    assert not la.stable and la.max_real_pole > 0
    assert np.isnan(la.gain_margin) and np.isnan(la.phase_margin)


def test_lqg_loop_encircles_minus_one_as_often_as_its_open_loop_unstable_poles():
    lqg = lqg_controller(PLANT, r=1.0)
    g = PLANT["f_mount", "u_act"]
    la = loop_analysis(g, lqg.controller, np.logspace(0, 3, 300))
    assert la.stable and la.max_real_pole < 0
    unstable = int(np.sum(np.linalg.eigvals(np.asarray(lqg.controller.A)).real > 0))
    unstable += int(np.sum(np.linalg.eigvals(np.asarray(g.A)).real > 0))
    assert la.open_loop_unstable == unstable == 2
    # Nyquist: the winding number of 1 + L(i w) about 0 over the whole axis is P - Z = P
    wp = np.logspace(-4, 7, 100000)
    lp = ct.frequency_response(-lqg.controller * g, wp).complex.ravel()
    turns = np.unwrap(np.angle(1.0 + np.concatenate([np.conj(lp[::-1]), lp])))
    assert round((turns[-1] - turns[0]) / (2 * np.pi)) == la.open_loop_unstable


def test_mixsyn_names_its_signals_and_warns_on_a_failed_specification():
    pytest.importorskip("slycot")
    plant = engine_on_active_mount(75.0, yim2002_mount(), assumed_voice_coil(), rubber="elastic")
    g = plant["f_mount", "u_act"]
    w1 = ct.ss(0.5 * ct.tf([1, 2 * np.pi * 5], [1, 2 * np.pi * 0.05]))
    # |S(0)| < 1/50 is out of reach
    w2 = ct.ss(ct.tf([0.01], [1]))
    with pytest.warns(DesignSpecWarning, match=r"gamma = .* >= 1"):
        k, _, gamma = mixsyn_design(g, w1, w2)
    # the oracle: the weighted S at DC, W1(0) / |1 - K(0) G(0)| (u = K y), is above 1
    s0 = 1.0 / abs(1.0 - ct.dcgain(k) * ct.dcgain(g))
    assert gamma >= 50.0 * s0 * (1 - 1e-6) and 50.0 * s0 > 1
    assert k.input_labels == ["f_mount"] and k.output_labels == ["u_act"]
