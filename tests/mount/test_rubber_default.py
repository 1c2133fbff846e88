"""The causal default rubber: a four-state ladder fitted to the constant-loss model."""

import math

import numpy as np
import pytest

from mountctl.mount import DEFAULT_RUBBER, presets, rubber_mount, stiffness_tf
from mountctl.mount.rubber import (
    causal_rubber,
    check_rubber,
    constant_loss_stiffness,
    hysteretic_stiffness,
)

BAND = np.logspace(0, math.log10(200.0), 400)  # Hz


def _closed_form(k, eta, f, f_ref=10.0):
    """K (i w / w_ref)^a / cos(pi a / 2), a = (2/pi) atan(eta), written out independently."""
    a = 2 / math.pi * math.atan(eta)
    mag = k / math.cos(math.pi * a / 2) * (f / f_ref) ** a
    return mag * np.exp(1j * math.pi * a / 2)


def test_default_is_the_ladder():
    assert DEFAULT_RUBBER == "prony"
    assert rubber_mount(presets.yim2002_rubber_mount()).nstates == 4


@pytest.mark.parametrize("eta", [0.01, 0.05, 0.077, 0.08, 0.1, 0.15])
def test_ladder_within_the_bounds_over_1_to_200_hz(eta):
    k = 393e3
    el = causal_rubber(k, eta)
    assert el.n_states <= 4
    assert all(x > 0 for x in (el.k0, *el.k_branch, *el.tau_branch))  # passive, stable
    got = el.complex_stiffness(2 * math.pi * BAND)
    want = _closed_form(k, eta, BAND)
    assert np.max(np.abs(np.degrees(np.angle(got)) - math.degrees(math.atan(eta)))) < 0.3
    assert np.max(np.abs(np.abs(got) / np.abs(want) - 1)) < 0.01
    # exactly K (1 + i eta) at the reference frequency
    assert complex(el.complex_stiffness(2 * math.pi * 10.0)) == pytest.approx(
        k * (1 + 1j * eta), rel=1e-12
    )


def test_fit_errors_at_the_papers_loss_factor():
    k, eta = 393e3, 0.077
    el = causal_rubber(k, eta)
    got = el.complex_stiffness(2 * math.pi * BAND)
    phase = np.max(np.abs(np.degrees(np.angle(got)) - math.degrees(math.atan(eta))))
    mag = np.max(np.abs(np.abs(got) / np.abs(_closed_form(k, eta, BAND)) - 1))
    assert phase < 0.13 and mag < 0.004
    assert el.static_stiffness / k == pytest.approx(0.8225, abs=1e-3)  # 323 N/mm


def test_constant_loss_model_against_hysteretic_and_closed_form():
    k, eta = 393e3, 0.077
    w = 2 * math.pi * BAND
    np.testing.assert_allclose(constant_loss_stiffness(k, eta, w), _closed_form(k, eta, BAND))
    ratio = np.abs(constant_loss_stiffness(k, eta, w) / hysteretic_stiffness(k, eta, w))
    assert ratio[0] - 1 == pytest.approx(-0.107, abs=2e-3)  # 1 Hz: -11 %
    assert ratio[-1] - 1 == pytest.approx(0.158, abs=2e-3)  # 200 Hz: +16 %


def test_reference_frequency_moves_the_fit():
    el = causal_rubber(1.0, 0.077, reference_frequency=50.0)
    assert complex(el.complex_stiffness(2 * math.pi * 50.0)) == pytest.approx(1 + 0.077j)


def test_viscous_is_a_one_frequency_match():
    el = causal_rubber(1.0, 0.077, "viscous")
    k100 = complex(el.complex_stiffness(2 * math.pi * 100.0))
    assert k100.imag / k100.real == pytest.approx(0.77)


def test_model_names():
    with pytest.raises(ValueError, match="not causal"):
        check_rubber("hysteretic")
    assert check_rubber("hysteretic", hysteretic=True) == "hysteretic"
    with pytest.raises(ValueError, match="not causal"):
        stiffness_tf(presets.yim2002_mount(), rubber="hysteretic")
    with pytest.raises(ValueError, match="one of"):
        causal_rubber(1.0, 0.1, "maxwell")
