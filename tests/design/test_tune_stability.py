"""A tuned design says whether its periodic orbits at its targets' points and over its
cavitation band are stable, and which limits of its model it passes, against independent
``dynamic_stiffness`` calls on the tuned mount."""

import dataclasses
import math
import warnings

import numpy as np
import pytest

import mountctl
from mountctl.design import LossPeakAt, StiffnessBelow, TransmittedForceBelow, tune_mount
from mountctl.engine.presets import yim2002_engine
from mountctl.mount.presets import assumed_decoupler, yim2002_mount
from mountctl.warnings import VALIDITY_WARNINGS, UnstableOrbitWarning

PLAIN = yim2002_mount()
DECOUPLER = dataclasses.replace(PLAIN, decoupler=assumed_decoupler())
BAND = np.linspace(1.0, 40.0, 157)  # the cavitation band of a tuned design


def _direct(mount, freq, amp, h=3):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return mountctl.dynamic_stiffness(mount, freq, [amp], h)


def _tune(mount, targets):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        res = tune_mount(mount, ["k_rubber"], targets=targets, harmonics=3)
    return res, [w for w in caught if w.category is UnstableOrbitWarning]


def test_unstable_tuned_design_is_named_once():
    """The decoupler's cage folds the 1 mm response above 136 Hz (H = 3): a stiffness bound
    met there is met on the unstable branch; one warning names the point."""
    res, caught = _tune(DECOUPLER, [StiffnessBelow(140.0, 1e-3, bound=1e7)])
    assert res.met and not res.stable
    direct = _direct(res.mount, [140.0], 1e-3)
    mu = direct.floquet_multipliers[0, 0]
    assert abs(mu[0]) > 1 and res.max_multiplier == pytest.approx(np.abs(mu).max(), rel=1e-9)
    band = _direct(res.mount, BAND, 1e-3)
    assert np.abs(band.floquet_multipliers).max() < 1  # 1-40 Hz stable: 140 Hz only
    assert len(caught) == 1 and caught[0].filename == __file__
    assert "X = 1 mm, 140 Hz (fold" in str(caught[0].message)
    assert res.unstable == (f"X = 1 mm, 140 Hz (fold, multiplier {mu[0].real:.3g})",)
    assert "unstable at 1 point(s): X = 1 mm, 140 Hz" in res.message
    assert "stable=False" in repr(res)


def test_tuned_design_model_limits_in_users_units():
    """The validity of the tuned design: the kinds an independent evaluation of the band and
    the target's point passes, each as its run of frequencies in mm and Hz."""
    res, _ = _tune(DECOUPLER, [StiffnessBelow(140.0, 1e-3, bound=1e7)])
    band = _direct(res.mount, np.append(BAND, 140.0), 1e-3)
    expected = {}
    for kind, mask in band.validity.items():
        f = band.freq[mask[0]]
        if kind != "cavitation" and f.size:
            assert np.all(np.diff(f) == 0.25)  # one run
            expected[kind] = (f"X = 1 mm at {f[0]:.3g}-{f[-1]:.3g} Hz",)
    assert expected and res.validity == expected
    for kind, (where,) in expected.items():
        assert f"{kind} at {where}" in res.message
    # and one warning per kind names its runs, as dynamic_stiffness's do
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        tune_mount(DECOUPLER, ["k_rubber"], targets=[StiffnessBelow(140.0, 1e-3, bound=1e7)],
                   harmonics=3)  # fmt: skip
    for kind, (where,) in expected.items():
        category = VALIDITY_WARNINGS[kind][0]
        hits = [w for w in caught if w.category is category]
        assert len(hits) == 1 and where in str(hits[0].message), kind
        assert "tune_mount (the tuned design)" in str(hits[0].message)


def test_stable_tuned_design_warns_nothing():
    """The plain hydraulic mount: every orbit stable at 1 mm on 1-40 Hz, no warning."""
    res, caught = _tune(PLAIN, [StiffnessBelow(20.0, 1e-3, bound=1e7)])
    assert res.stable and caught == [] and res.unstable == ()
    direct = _direct(res.mount, np.append(BAND, 20.0), 1e-3)
    assert res.max_multiplier == pytest.approx(np.abs(direct.floquet_multipliers).max())
    assert res.max_multiplier < 1 and "unstable" not in res.message


def test_linear_targets_are_stable_without_multipliers():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", mountctl.warnings.CavitationWarning)
        res = tune_mount(PLAIN, ["track_length"], targets=[LossPeakAt(10.0)])
    assert res.stable and math.isnan(res.max_multiplier) and res.cavitation == {}
    direct = mountctl.dynamic_stiffness(res.mount, [10.0])
    kinds = {k for k, m in direct.validity.items() if k != "cavitation" and m.any()}
    assert set(res.validity) == kinds


def test_engine_target_stability_is_the_engine_responses():
    """A transmitted-force bound: its speeds' orbits of the engine on the tuned mount count."""
    from_engine = TransmittedForceBelow(yim2002_engine(), (1000.0, 3000.0), bound=1e4, points=3)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        res = tune_mount(PLAIN, ["k_rubber"], targets=[from_engine], harmonics=3)
    assert res.met and res.stable
    assert not [w for w in caught if w.category is UnstableOrbitWarning]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        direct = mountctl.engine_response(res.mount, yim2002_engine(), np.linspace(1e3, 3e3, 9), 3)
    assert res.max_multiplier == pytest.approx(np.abs(direct.floquet_multipliers).max())
    assert 0 < res.max_multiplier < 1
