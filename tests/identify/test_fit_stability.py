"""A fit says, per row of the table, whether the fitted mount's periodic orbit there is
stable, against an independent ``dynamic_stiffness`` call of the fitted mount at the rows."""

import dataclasses
import warnings

import numpy as np
import pytest

import mountctl
from mountctl.identify import fit_mount
from mountctl.io import StiffnessTable
from mountctl.mount.presets import assumed_decoupler, yim2002_mount
from mountctl.warnings import UnstableOrbitWarning

PLAIN = yim2002_mount()
DECOUPLER = dataclasses.replace(PLAIN, decoupler=assumed_decoupler())
# 1 mm rows (H = 3) and two linear ones; the decoupler's cage folds the 1 mm response above
# 136 Hz, where the balance's orbit is the unstable branch
FREQ = np.array([20.0, 60.0, 100.0, 140.0, 145.0, 20.0, 60.0])
AMP = np.array([1e-3] * 5 + [0.0] * 2)


def _quiet(*args, **kw):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return mountctl.dynamic_stiffness(*args, **kw)


def _table(mount):
    """The mount's own response at the rows (the measurement of a known mount)."""
    nl, lin = _quiet(mount, FREQ[:5], [1e-3], 3), _quiet(mount, FREQ[5:])
    mag = np.concatenate([nl.magnitude[0], lin.magnitude[0]])
    ang = np.concatenate([nl.loss_angle[0], lin.loss_angle[0]])
    return StiffnessTable(FREQ, AMP, mag, ang)


def _fit(mount):
    start = dataclasses.replace(mount, k_rubber=0.95 * mount.k_rubber)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        res = fit_mount(_table(mount), start, ["k_rubber"], harmonics=3, truncation_harmonics=0)
    return res, [w for w in caught if w.category is UnstableOrbitWarning]


def test_unstable_rows_of_the_fitted_model_are_named_once():
    res, caught = _fit(DECOUPLER)
    assert res.converged and res.mount.k_rubber == pytest.approx(DECOUPLER.k_rubber, rel=1e-6)
    direct = _quiet(res.mount, FREQ[:5], [1e-3], 3)
    mods = np.abs(direct.floquet_multipliers[0]).max(axis=1)
    expected = np.concatenate([mods <= 1 + 1e-6, [True, True]])
    np.testing.assert_array_equal(res.stable, expected)
    assert res.stable.tolist() == [True, True, True, False, False, True, True]
    np.testing.assert_allclose(res.max_multiplier[:5], mods, rtol=1e-9)
    assert np.isnan(res.max_multiplier[5:]).all()  # linear rows: no orbit to lose
    assert len(caught) == 1 and caught[0].filename == __file__
    msg = str(caught[0].message)
    assert msg.startswith("fit_mount") and "at 2 point(s)" in msg
    assert "X = 1 mm, 140 Hz (fold" in msg and "X = 1 mm, 145 Hz (fold" in msg
    assert "unstable periodic orbit at 2 of 7 rows" in repr(res)


def test_stable_fit_warns_nothing():
    res, caught = _fit(PLAIN)
    assert res.stable.all() and caught == [] and res.unstable == ()
    direct = _quiet(res.mount, FREQ[:5], [1e-3], 3)
    np.testing.assert_allclose(
        res.max_multiplier[:5], np.abs(direct.floquet_multipliers[0]).max(axis=1), rtol=1e-9
    )
    assert "unstable" not in repr(res)
    # the validity masks are those of the same direct evaluation, row by row
    for kind, mask in direct.validity.items():
        np.testing.assert_array_equal(res.validity[kind][:5], mask[0])
