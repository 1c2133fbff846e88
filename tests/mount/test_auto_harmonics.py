"""harmonics="auto": each point raises its own H until its K* moves from H - 2 by less than
the tolerance; checked point by point against balances at fixed H and against a balance at
many more harmonics (the converged answer)."""

import dataclasses
import warnings

import numpy as np
import pytest

import mountctl
from mountctl import presets
from mountctl.nonlinear import HBOptions
from mountctl.warnings import HarmonicTruncationWarning, ModelValidityWarning

F = np.linspace(2.0, 40.0, 12)
A = [0.1e-3, 1e-3, 2e-3]


def _k(h, mount=None, **kw):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ModelValidityWarning)
        return mountctl.dynamic_stiffness(mount or presets.yim2002_mount(), F, A, h, **kw)


def test_each_point_stops_at_the_first_h_that_settles_it():
    auto = _k("auto", harmonic_tolerance=1e-4)
    hs = auto.point_harmonics
    assert hs.shape == auto.stiffness.shape and auto.harmonics == hs.max()
    assert len(np.unique(hs)) > 1  # the points need different H
    fixed = {h: _k(h).stiffness for h in range(1, int(hs.max()) + 1, 2)}
    for (i, j), h in np.ndenumerate(hs):
        k_h, k_prev = fixed[h][i, j], fixed[h - 2][i, j]
        change = abs(k_h - k_prev) / abs(k_h)
        assert auto.stiffness[i, j] == pytest.approx(k_h, rel=1e-9)
        assert auto.truncation[i, j] == pytest.approx(change, rel=1e-6, abs=1e-15)
        assert change < 1e-4
        if h > 3:  # and H - 2 was not enough there
            assert abs(k_prev - fixed[h - 4][i, j]) / abs(k_prev) >= 1e-4
    ref = _k(31)
    assert np.abs(auto.stiffness - ref.stiffness).max() / np.abs(ref.stiffness).min() < 2e-4


def test_auto_names_the_points_still_changing_at_the_cap():
    cap = r"1e-15 or more at H = 31 \(max_harmonics\) at [0-9]+ point\(s\): X = "
    with pytest.warns(
        HarmonicTruncationWarning, match=r"still changes by harmonic_tolerance = " + cap
    ):
        res = _k("auto", harmonic_tolerance=1e-15)
    assert res.point_harmonics.max() == 31 and np.all(np.isfinite(res.stiffness))


def test_the_vapour_floor_balances_one_h_for_the_grid():
    m = dataclasses.replace(presets.yim2002_mount(), cavitation="model")
    auto = _k("auto", m, harmonic_tolerance=1e-4)
    assert auto.point_harmonics is None and auto.truncation.max() < 1e-4
    ref = _k(auto.harmonics, m)
    assert np.allclose(auto.stiffness, ref.stiffness, rtol=1e-12)


def test_the_options_tolerance_is_honoured():
    """``HBOptions(harmonic_tolerance=)`` sets the auto mode's tolerance as the keyword does
    (the keyword, given, wins)."""
    via_options = _k("auto", options=HBOptions(harmonic_tolerance=1e-2))
    via_keyword = _k("auto", harmonic_tolerance=1e-2)
    default = _k("auto")
    assert np.array_equal(via_options.point_harmonics, via_keyword.point_harmonics)
    assert via_options.point_harmonics.sum() < default.point_harmonics.sum()
    both = _k("auto", options=HBOptions(harmonic_tolerance=1e-2), harmonic_tolerance=1e-4)
    assert np.array_equal(both.point_harmonics, default.point_harmonics)


def test_the_vapour_floor_keeps_its_grid_past_max_harmonics():
    m = dataclasses.replace(presets.yim2002_mount(), cavitation="model")
    with pytest.warns(HarmonicTruncationWarning, match=r"vapour floor.*from H = 3 to 5 "
                      r"\(max_harmonics\) at [0-9]+ point\(s\): X = "):  # fmt: skip
        res = _k("auto", m, options=HBOptions(max_harmonics=5), harmonic_tolerance=1e-12)
    ref = _k(5, m)
    assert res.harmonics == 5 and np.allclose(res.stiffness, ref.stiffness, rtol=1e-12)
    assert np.all(res.truncation > 0)
