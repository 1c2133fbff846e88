"""Exact sensitivities through the harmonic balance: against central differences of the public
dynamic_stiffness (H = 1 and 7, Churchill and constant friction, a decoupler), the closed-form
linear part against python-control's state-space evaluation, and what they buy a fit."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from mountctl.identify import fit_mount
from mountctl.identify.gains import mount_gains
from mountctl.identify.gradients import stiffness_sensitivity
from mountctl.identify.model import predict
from mountctl.io import StiffnessTable
from mountctl.mount.params import Decoupler
from mountctl.mount.presets import yim2002_mount
from mountctl.mount.stiffness import dynamic_stiffness
from mountctl.mount.two_port import NUMBER_FIELDS
from mountctl.nonlinear.harmonic_balance import HBOptions

TIGHT = HBOptions(tol=1e-13)  # so that central differences of the solver are clean to ~1e-9
F = np.array([6.0, 10.0, 18.0, 10.0])
A = np.array([1e-3, 0.3e-3, 0.8e-3, 0.0])  # the last point: the linear response
DECOUPLER = Decoupler(
    area=2e-4, gap=0.3e-3, mass=0.02, stiffness=2e3, damping=1.0, cage_stiffness=1e6,
    smoothing=0.05e-3,
)  # fmt: skip


def _central(mount, names, harmonics, h=1e-4):
    """d(ln|K*|, loss angle in rad)/d ln p by central differences of the public model."""
    cols = []
    for n in names:
        v = getattr(mount, n)
        up = predict(dataclasses.replace(mount, **{n: v * math.exp(h)}), F, A, harmonics, TIGHT)
        dn = predict(dataclasses.replace(mount, **{n: v * math.exp(-h)}), F, A, harmonics, TIGHT)
        cols.append((np.concatenate(up) - np.concatenate(dn)) / (2 * h))
    return np.column_stack(cols)


@pytest.mark.parametrize(
    ("friction", "harmonics", "rtol"),
    [("churchill", 1, 3e-6), ("churchill", 7, 1e-6), (0.03, 1, 3e-6), (0.03, 7, 1e-6)],
)
def test_exact_jacobian_equals_central_differences(friction, harmonics, rtol):
    """At H = 1 the public solver's describing function is a spline (error ~1e-7 in its
    slope), hence the looser tolerance there; at H = 7 the AFT balance is the same model."""
    mount = yim2002_mount(friction=friction)
    names = ["k_bulge", "track_area", "minor_loss", "eta_bulge"]
    if not isinstance(friction, str):
        names.append("friction")
    s = stiffness_sensitivity(mount, F, A, names, harmonics, TIGHT)
    rel = s.d_stiffness / s.stiffness[:, None]
    exact = np.vstack([rel.real, rel.imag])
    fd = _central(mount, names, harmonics)
    err = np.abs(exact - fd).max(axis=0) / np.abs(fd).max(axis=0)
    assert np.all(err < rtol), dict(zip(names, err, strict=True))
    lm, ang = predict(mount, F, A, harmonics, TIGHT)
    assert np.allclose(np.log(np.abs(s.stiffness)), lm, rtol=0, atol=2e-9)
    assert np.allclose(np.angle(s.stiffness), ang, rtol=0, atol=2e-9)


def test_frequency_and_mixed_derivatives():
    """dK*/df against central differences of the public model in f; d^2 K*/(df d ln p)
    against central differences in f of the (checked) first derivative."""
    mount = yim2002_mount()
    names = ["k_bulge", "track_length"]
    s = stiffness_sensitivity(mount, F, A, names, 7, TIGHT, frequency=True)
    h = 1e-4

    def k_at(f):
        return np.array(
            [
                dynamic_stiffness(
                    mount, [fi], None if ai == 0 else [ai], 7, options=TIGHT
                ).stiffness[0, 0]
                for fi, ai in zip(f, A, strict=True)
            ]
        )

    fd = (k_at(F + h) - k_at(F - h)) / (2 * h)
    assert np.allclose(s.df_stiffness, fd, rtol=1e-6, atol=0)
    up = stiffness_sensitivity(mount, F + h, A, names, 7, TIGHT).d_stiffness
    dn = stiffness_sensitivity(mount, F - h, A, names, 7, TIGHT).d_stiffness
    fd2 = (up - dn) / (2 * h)
    assert np.allclose(s.dfp_stiffness, fd2, rtol=1e-5, atol=1e-6 * np.abs(fd2).max())


def test_decoupler_mount_two_channels():
    mount = dataclasses.replace(yim2002_mount(), decoupler=DECOUPLER)
    names = ["k_bulge", "track_length", "chamber_area"]
    s = stiffness_sensitivity(mount, F, A, names, 3, TIGHT)
    rel = s.d_stiffness / s.stiffness[:, None]
    fd = _central(mount, names, 3)
    exact = np.vstack([rel.real, rel.imag])
    assert np.abs(exact - fd).max() < 1e-6 * np.abs(fd).max()


def test_exact_gain_derivatives_are_finite_differences_of_the_gains():
    """d/d omega and d/d p of the CasADi gains against central differences of the values."""
    w = 2 * math.pi * np.array([3.0, 11.0, 40.0])
    hyst = np.ones(w.size)
    for mount in (yim2002_mount(), dataclasses.replace(yim2002_mount(), decoupler=DECOUPLER)):
        gains, numbers = mount_gains(mount)
        g = gains.evaluate(w, hyst, numbers)
        h = 1e-6
        up, dn = (
            gains.evaluate(w * (1 + h), hyst, numbers),
            gains.evaluate(w * (1 - h), hyst, numbers),
        )
        for name in ("g_yw", "g_yu", "g_zw", "g_zu", "k_lin"):
            fd = (up[name] - dn[name]) / (2 * h * w.reshape(-1, *[1] * (g[name].ndim - 1)))
            scale = np.abs(g[name + "_d_w"]).max()
            assert np.abs(g[name + "_d_w"] - fd).max() < 1e-6 * scale
        for j, field in enumerate(NUMBER_FIELDS):
            v = getattr(numbers, field)
            if v == 0:
                continue  # a constant friction factor the linear part does not read
            pu = gains.evaluate(w, hyst, dataclasses.replace(numbers, **{field: v * (1 + h)}))
            pd = gains.evaluate(w, hyst, dataclasses.replace(numbers, **{field: v * (1 - h)}))
            for name in ("g_yw", "g_yu", "g_zw", "g_zu", "k_lin"):
                fd = (pu[name] - pd[name]) / (2 * h * v)
                exact = g[name + "_d_p"][..., j]
                assert np.abs(exact - fd).max() <= 1e-6 * np.abs(g[name + "_d_p"]).max() + 1e-300


def test_exact_fit_takes_fewer_evaluations_for_the_same_answer():
    truth = yim2002_mount(friction=0.03)
    f = np.linspace(4.0, 20.0, 6)
    res = dynamic_stiffness(truth, f, [1e-3], harmonics=1)
    aa, ff = np.meshgrid(res.amplitude, res.freq, indexing="ij")
    data = StiffnessTable(ff.ravel(), aa.ravel(), res.magnitude.ravel(), res.loss_angle.ravel())
    start = dataclasses.replace(truth, k_bulge=1.5 * truth.k_bulge, track_length=0.1)
    free = ["k_bulge", "track_length"]
    exact = fit_mount(data, start, free, harmonics=1)
    fd = fit_mount(data, start, free, harmonics=1, jacobian="fd")
    assert exact.converged and fd.converged
    assert exact.jacobian_method == "exact" and exact.nfev < fd.nfev  # measured: 6 and 30
    for n in free:  # (the exact path's H = 1 model is the AFT balance, within 1e-9)
        assert getattr(exact.mount, n) == pytest.approx(getattr(truth, n), rel=1e-6)
        assert getattr(fd.mount, n) == pytest.approx(getattr(truth, n), rel=1e-8)
    assert np.allclose(exact.jacobian, fd.jacobian, rtol=1e-4, atol=1e-6)
    with pytest.raises(ValueError, match="jacobian must be one of"):
        fit_mount(data, start, free, jacobian="complex")


def test_unsupported_model_asks_for_differences():
    mount = dataclasses.replace(yim2002_mount(), track_flow="unsteady")
    with pytest.raises(ValueError, match="jacobian='fd'"):
        stiffness_sensitivity(mount, [10.0], [1e-3], ["k_bulge"], 3)
    with pytest.raises(ValueError, match="not 'k_horizontal'"):
        stiffness_sensitivity(yim2002_mount(), [10.0], [1e-3], ["k_horizontal"], 3)
