"""Exact gradients of the transmitted force: the engine-on-mount gains in closed form against
the public plant, F_1 and d ln|F_1| / d ln p against central differences of the public
engine_response, the TransmittedForceBelow constraint against differences of its FD path,
the tuner on a binding force bound, and the variants left to jacobian='fd'."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from mountctl.design import TransmittedForceBelow, tune_mount
from mountctl.design.engine_gradients import engine_gains, transmitted_force_sensitivity
from mountctl.design.target_gradients import exact_constraints
from mountctl.engine.on_mount import engine_plant, engine_response
from mountctl.engine.presets import yim2002_engine
from mountctl.mount.presets import assumed_decoupler, yim2002_mount
from mountctl.nonlinear.harmonic_balance import HBOptions

TIGHT = HBOptions(tol=1e-13)
NAMES = ("k_rubber", "k_bulge", "track_length", "minor_loss")
RPM = [600.0, 1500.0, 3000.0]


def _decoupled():
    return dataclasses.replace(yim2002_mount(), decoupler=assumed_decoupler())


@pytest.mark.parametrize("mount", [yim2002_mount(), _decoupled()], ids=["track", "decoupler"])
def test_engine_gains_equal_the_plant(mount):
    """g = G_yx / D, G_yu - G_yx G_fu / D, ... (D = G_fx - m w^2) against the state space."""
    w = 2 * math.pi * np.array([0.0, 7.0, 13.3, 40.0, 120.0])
    eng = yim2002_engine()
    mine = engine_gains(mount, eng, w)
    refs = engine_plant(mount, eng).gains(w)
    for key, ref in zip(("g_yw", "g_yu", "g_zw", "g_zu"), refs, strict=True):
        assert np.abs(mine[key] - ref).max() <= 1e-12 * np.abs(ref).max(), key


def _log_force(mount, harmonics, name, step):
    m = dataclasses.replace(mount, **{name: getattr(mount, name) * math.exp(step)})
    res = engine_response(m, yim2002_engine(), RPM, harmonics, options=TIGHT)
    return np.log(res.transmitted_force)


@pytest.mark.parametrize(
    ("mount", "harmonics"),
    [(yim2002_mount(), 1), (yim2002_mount(), 3), (_decoupled(), 3)],
    ids=["H1", "H3", "H3-decoupler"],
)
def test_force_gradient_equals_differences_of_engine_response(mount, harmonics):
    eng = yim2002_engine()
    s = transmitted_force_sensitivity(mount, eng, RPM, NAMES, harmonics, TIGHT)
    ref = engine_response(mount, eng, RPM, harmonics, options=TIGHT).transmitted_force
    assert np.allclose(s.amplitude, ref, rtol=1e-9, atol=0.0)
    h = 1e-4
    for j, name in enumerate(NAMES):
        fd = (_log_force(mount, harmonics, name, h) - _log_force(mount, harmonics, name, -h)) / (
            2 * h
        )
        assert np.allclose(s.d_log_amplitude[:, j], fd, rtol=1e-5, atol=1e-7), (name, fd)


def test_force_constraint_exact_equals_its_fd_path():
    """exact_constraints' values are TransmittedForceBelow.constraints; its Jacobian their
    central differences in ln p."""
    m = yim2002_mount()
    t = TransmittedForceBelow(yim2002_engine(), (1400.0, 2600.0), 900.0, points=3)
    names = ("k_rubber", "track_area")
    v, jac, lo, hi = exact_constraints(t, m, names, 3, TIGHT)
    ref, rlo, rhi = t.constraints(m, 3, TIGHT)
    assert np.allclose(v, ref, rtol=0.0, atol=1e-10)
    assert np.array_equal(lo, rlo) and np.array_equal(hi, rhi)
    h = 1e-4
    for j, n in enumerate(names):
        up = t.constraints(dataclasses.replace(m, **{n: getattr(m, n) * math.exp(h)}), 3, TIGHT)
        dn = t.constraints(dataclasses.replace(m, **{n: getattr(m, n) * math.exp(-h)}), 3, TIGHT)
        assert np.allclose(jac[:, j], (up[0] - dn[0]) / (2 * h), rtol=1e-5, atol=1e-7)


def test_tuning_a_binding_force_bound_exact_equals_fd():
    """The rubber softened until the largest force over the band is the bound, both ways."""
    m = yim2002_mount()
    eng = yim2002_engine()
    top = engine_response(m, eng, [1500.0, 2000.0, 2500.0]).transmitted_force.max()
    t = TransmittedForceBelow(eng, (1500.0, 2500.0), 0.9 * top, points=3)
    kw = dict(design=["k_rubber"], targets=[t], harmonics=1)
    exact = tune_mount(m, **kw)
    fd = tune_mount(m, jacobian="fd", **kw)
    assert exact.feasible and fd.feasible, (exact.message, fd.message)
    assert exact.mount.k_rubber < m.k_rubber
    assert exact.evaluations < fd.evaluations
    assert exact.mount.k_rubber == pytest.approx(fd.mount.k_rubber, rel=1e-5)
    assert exact.checks[0].value == pytest.approx(t.bound, rel=2e-3)


@pytest.mark.parametrize(
    ("change", "field"),
    [({"track_flow": "unsteady"}, "track_flow"), ({"cavitation": "model"}, "cavitation")],
)
def test_unsupported_variants_ask_for_fd(change, field):
    m = dataclasses.replace(yim2002_mount(), **change)
    t = TransmittedForceBelow(yim2002_engine(), (1500.0, 2500.0), 900.0, points=3)
    with pytest.raises(ValueError, match=f"{field}.*jacobian='fd'"):
        exact_constraints(t, m, ("k_rubber",), 1)
    with pytest.raises(ValueError, match="jacobian='fd'"):
        exact_constraints(t, yim2002_mount(), ("decoupler",), 1)
