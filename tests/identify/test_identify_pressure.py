"""The chamber-pressure column of a measured table is fitted when present.

With a constant friction factor and no minor loss, scaling the chamber area and the track area
by s and the track length by 1/s leaves the equivalent fluid mass rho L_t A_c^2 / A_t, the area
ratio and the loss force A_c (f L_t / D_h) (rho / 2) |u| u unchanged, so |K*| and the loss
angle cannot tell the three apart; the chamber pressure -F_b / A_c scales by 1/s and can."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from mountctl.identify import fit_mount
from mountctl.identify.gradients import stiffness_sensitivity
from mountctl.identify.model import predict
from mountctl.io import StiffnessTable
from mountctl.mount.presets import yim2002_mount
from mountctl.mount.stiffness import dynamic_stiffness
from mountctl.nonlinear.harmonic_balance import HBOptions

TRUTH = dataclasses.replace(yim2002_mount(friction=0.03), minor_loss=0.0)
FREE = ("chamber_area", "track_area", "track_length")


def _tables(noise=0.01, seed=0):
    f = np.linspace(4.0, 20.0, 6)
    res = dynamic_stiffness(TRUTH, f, [0.5e-3, 1e-3], harmonics=3)
    aa, ff = np.meshgrid(res.amplitude, res.freq, indexing="ij")
    pres = (np.abs(res.pressure_gain) * res.amplitude[:, None]).ravel()  # |P_1|, Pa
    rng = np.random.default_rng(seed)
    mag = res.magnitude.ravel() * np.exp(noise * rng.standard_normal(ff.size))
    ang = res.loss_angle.ravel() + np.degrees(noise * rng.standard_normal(ff.size))
    pr = pres * np.exp(noise * rng.standard_normal(ff.size))
    without = StiffnessTable(ff.ravel(), aa.ravel(), mag, ang)
    return without, dataclasses.replace(without, pressure=pr), pres


START = dataclasses.replace(
    TRUTH, chamber_area=1.2 * TRUTH.chamber_area, track_area=1.1 * TRUTH.track_area,
    track_length=TRUTH.track_length / 1.2,
)  # fmt: skip


def test_pressure_fixes_the_direction_stiffness_cannot_see():
    without, with_p, pres = _tables()
    blind = fit_mount(without, START, FREE, harmonics=3, max_iter=2)  # blind everywhere
    assert set(blind.unidentifiable) == set(FREE)
    assert blind.predicted_pressure is None
    fit = fit_mount(with_p, START, FREE, harmonics=3)
    assert fit.converged and fit.unidentifiable == ()
    assert fit.residuals.size == 3 * len(with_p)  # ln|K|, angle, ln|P| (every amplitude > 0)
    for name in FREE:  # (seeds 0-11: 2 of the 36 intervals miss, as 95 % intervals should)
        low, high = fit.intervals[name]
        assert low < getattr(TRUTH, name) < high, (name, low, high)
    # the fitted pressure within the 1 % noise of the truth
    assert np.abs(np.log(fit.predicted_pressure / pres)).max() < 0.03
    # weight 0: the pressure is read but not fitted, and the direction is blind again
    off = fit_mount(with_p, START, FREE, harmonics=3, pressure_weight=0.0, max_iter=2)
    assert set(off.unidentifiable) == set(FREE) and off.residuals.size == 2 * len(with_p)


def test_pressure_derivative_equals_central_differences():
    f, a = np.array([6.0, 12.0]), np.array([1e-3, 0.5e-3])
    tight = HBOptions(tol=1e-13)
    s = stiffness_sensitivity(TRUTH, f, a, FREE, 3, tight)
    for j, n in enumerate(FREE):
        v, h = getattr(TRUTH, n), 1e-4
        up = predict(
            dataclasses.replace(TRUTH, **{n: v * math.exp(h)}), f, a, 3, tight, pressure=True
        )
        dn = predict(
            dataclasses.replace(TRUTH, **{n: v * math.exp(-h)}), f, a, 3, tight, pressure=True
        )
        fd = (up[2] - dn[2]) / (2 * h)
        assert np.allclose((s.d_pressure[:, j] / s.pressure).real, fd, rtol=1e-6, atol=1e-9)


def test_zero_pressure_at_an_amplitude_is_refused():
    _, with_p, _ = _tables()
    bad = dataclasses.replace(with_p, pressure=np.where(np.arange(len(with_p)) == 3, 0.0, 1e4))
    with pytest.raises(ValueError, match=r"row 3: the pressure is 0\.0 Pa"):
        fit_mount(bad, START, FREE, harmonics=3)
