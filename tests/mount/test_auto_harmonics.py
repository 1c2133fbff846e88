"""harmonics="auto": the smallest odd H whose K* moved from H - 2 by less than the tolerance,
checked against a balance at many more harmonics (the converged answer)."""

import warnings

import numpy as np
import pytest

import mountctl
from mountctl import ConvergenceError, presets
from mountctl.warnings import CavitationWarning

F = np.linspace(2.0, 40.0, 12)
A = [0.1e-3, 1e-3, 2e-3]


def _k(h, **kw):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", CavitationWarning)
        return mountctl.dynamic_stiffness(presets.yim2002_mount(), F, A, h, **kw)


def test_auto_converges_to_the_many_harmonic_answer():
    auto = _k("auto", harmonic_tolerance=1e-4)
    h = auto.harmonics
    prev = _k(h - 2)
    change = np.abs(auto.stiffness - prev.stiffness) / np.abs(auto.stiffness)
    assert np.allclose(auto.truncation, change, rtol=1e-9, atol=1e-15)
    assert change.max() < 1e-4
    if h > 3:  # and H - 2 was not enough
        before = np.abs(prev.stiffness - _k(h - 4).stiffness) / np.abs(prev.stiffness)
        assert before.max() >= 1e-4
    ref = _k(31)
    assert np.abs(auto.stiffness - ref.stiffness).max() / np.abs(ref.stiffness).min() < 2e-4


def test_auto_gives_up_naming_the_point():
    with pytest.raises(ConvergenceError, match=r"still changes by .* from H = 29 to 31"):
        _k("auto", harmonic_tolerance=1e-15)


def test_every_result_has_a_tail_estimate():
    r7 = _k(7)
    assert r7.truncation is None
    assert r7.harmonic_tail.shape == r7.stiffness.shape and r7.harmonic_tail.max() < 1e-2
    assert (mountctl.dynamic_stiffness(presets.yim2002_mount(), F).harmonic_tail == 0).all()
