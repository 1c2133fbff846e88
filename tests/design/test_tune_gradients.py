"""Tuning with exact gradients: the targets' constraint gradients against central differences,
the loss peak's exact frequency slope against differences of the public model, fewer
evaluations than differencing, and how MinPeakLossAngle reads (peak >= bound)."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from mountctl.design import LossPeakAt, MinPeakLossAngle, StiffnessBelow, tune_mount
from mountctl.design.target_gradients import exact_constraints
from mountctl.mount.presets import yim2002_mount
from mountctl.mount.stiffness import dynamic_stiffness
from mountctl.nonlinear.harmonic_balance import HBOptions

TIGHT = HBOptions(tol=1e-13)
NAMES = ("track_length", "k_bulge")


def _values(target, mount, harmonics):
    return exact_constraints(target, mount, NAMES, harmonics, TIGHT)[0]


@pytest.mark.parametrize(
    ("target", "harmonics"),
    [
        (LossPeakAt(10.0), 1),
        (LossPeakAt(9.0, 1e-3), 3),
        (StiffnessBelow(25.0, 1e-3, 6e5), 3),
        (MinPeakLossAngle(20.0, 1e-3, band=(6.0, 14.0), points=9), 3),
    ],
)
def test_exact_constraint_gradients_equal_central_differences(target, harmonics):
    m = yim2002_mount()
    _, jac, _, _ = exact_constraints(target, m, NAMES, harmonics, TIGHT)
    h = 1e-4
    for j, n in enumerate(NAMES):
        v = getattr(m, n)
        up = _values(target, dataclasses.replace(m, **{n: v * math.exp(h)}), harmonics)
        dn = _values(target, dataclasses.replace(m, **{n: v * math.exp(-h)}), harmonics)
        fd = (up - dn) / (2 * h)
        assert np.allclose(jac[:, j], fd, rtol=1e-5, atol=1e-7 * np.abs(fd).max()), (n, jac, fd)


def test_loss_peak_slope_is_the_exact_frequency_derivative():
    """s = (d delta/df) / delta against central differences of the public dynamic_stiffness."""
    m = yim2002_mount()
    slope = _values(LossPeakAt(9.0, 1e-3), m, 3)[0]
    h = 1e-4
    ang = dynamic_stiffness(m, [9.0 - h, 9.0, 9.0 + h], [1e-3], 3, options=TIGHT).loss_angle[0]
    assert slope == pytest.approx((ang[2] - ang[0]) / (2 * h * ang[1]), rel=1e-6)


def test_exact_tuning_needs_fewer_evaluations():
    m = yim2002_mount()
    kw = dict(design=["track_length", "track_area"], targets=[LossPeakAt(9.0)])
    exact = tune_mount(m, **kw)
    fd = tune_mount(m, jacobian="fd", **kw)
    assert exact.feasible and fd.feasible
    assert exact.evaluations < fd.evaluations
    assert exact.mount.track_length == pytest.approx(fd.mount.track_length, rel=1e-4)
    with pytest.raises(ValueError, match="jacobian must be one of"):
        tune_mount(m, jacobian="ad", **kw)


def test_min_peak_loss_angle_is_a_lower_bound_on_the_peak():
    """MinPeakLossAngle(d) asks for max_f delta(f) >= d: met below the peak, violated above;
    its value is the peak found by an independent dense grid."""
    m = yim2002_mount()
    f = np.arange(2.0, 30.0, 0.002)
    peak = dynamic_stiffness(m, f).loss_angle[0].max()
    below, above = MinPeakLossAngle(peak - 1.0), MinPeakLossAngle(peak + 1.0)
    assert below.check(m).satisfied and not above.check(m).satisfied
    assert below.check(m).value == pytest.approx(peak, abs=0.02)
    assert _values(below, m, 1)[0] == pytest.approx(1.0, abs=0.1)  # peak - bound, >= 0
    assert _values(above, m, 1)[0] == pytest.approx(-1.0, abs=0.1)
