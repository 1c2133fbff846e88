"""Loss-angle peaks located only inside their grid: a peak beyond a band is not reported at
the band's end, a target's check widens its search, and targets reject bad fields early."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

from mountctl.design import LossPeakAt, MinPeakLossAngle, StiffnessBelow
from mountctl.design.tune import _stages
from mountctl.mount.peaks import grid_peak
from mountctl.mount.presets import yim2002_mount
from mountctl.mount.stiffness import dynamic_stiffness
from mountctl.sweeps import loss_peak
from mountctl.warnings import CavitationWarning

M = yim2002_mount()


@pytest.fixture(scope="module")
def linear_peak():
    """Independent oracle: argmax of the linear loss angle on a 0.002 Hz grid, Hz."""
    f = np.arange(2.0, 30.0, 0.002)
    return f[np.argmax(dynamic_stiffness(M, f).loss_angle[0])]


def test_grid_peak_stays_inside_the_grid():
    f = np.linspace(0.0, 4.0, 5)
    # a parabola with its vertex at 1.3 (inside): found exactly
    assert grid_peak(f, -((f - 1.3) ** 2))[0] == pytest.approx(1.3, abs=1e-12)
    # still rising at the last point (vertex at 4.7, beyond the grid): no peak, the end value
    freq, top = grid_peak(f, -((f - 4.7) ** 2))
    assert math.isnan(freq) and top == pytest.approx(-(0.7**2))
    # rising at the first point: no peak
    assert math.isnan(grid_peak(f, -((f + 0.4) ** 2))[0])


@pytest.mark.parametrize("freq", [30.0, 5.0])
def test_loss_peak_at_check_finds_the_peak_outside_its_first_band(freq, linear_peak):
    """[15, 60] Hz and [2.5, 10] Hz hold no peak (10.47 Hz): the widened search finds it."""
    check = LossPeakAt(freq).check(M)
    assert not check.satisfied
    assert check.value == pytest.approx(linear_peak, abs=0.01)
    assert f"loss peak at {check.value:.3f} Hz (VIOLATED)" in check.text


def test_loss_peak_at_check_without_a_peak_says_so():
    """Below 4 Hz (0.5 Hz target, widened to [0.1, 4] Hz) the loss angle only rises."""
    f = np.linspace(0.1, 4.0, 50)
    assert np.all(np.diff(dynamic_stiffness(M, f).loss_angle[0]) > 0)
    check = LossPeakAt(0.5).check(M)
    assert math.isnan(check.value) and not check.satisfied
    assert "no loss peak in [0.1, 4] Hz (VIOLATED)" in check.text


def test_loss_peak_inside_its_band_unchanged(linear_peak):
    check = LossPeakAt(10.5).check(M)
    assert check.satisfied and check.value == pytest.approx(linear_peak, abs=0.01)


@pytest.mark.parametrize("band", [(2.0, 8.0), (12.0, 30.0)])
def test_loss_peak_outside_a_sweep_band_is_nan(band):
    out = loss_peak(M, freq=band, points=41)
    assert math.isnan(out["peak_freq_hz"]) and math.isnan(out["peak_loss_angle_deg"])
    assert out["static_stiffness_n_per_m"] == M.k_rubber


def test_loss_peak_inside_its_band(linear_peak):
    out = loss_peak(M, points=113)
    assert out["peak_freq_hz"] == pytest.approx(linear_peak, abs=0.02)


def test_min_peak_loss_angle_on_a_rising_band_is_the_end_value():
    """Over 2-8 Hz the loss angle rises: its largest value is the one at 8 Hz, not a parabola
    extrapolated beyond the band."""
    end = dynamic_stiffness(M, [8.0]).loss_angle[0, 0]
    target = MinPeakLossAngle(5.0, band=(2.0, 8.0))
    check = target.check(M)
    assert check.value == pytest.approx(end, rel=1e-12) and "at an end of the band" in check.text
    assert target.constraints(M)[0][0] == pytest.approx(end - 5.0, rel=1e-12)


@pytest.mark.parametrize(
    ("kw", "match"),
    [
        ({"points": 2}, "points must be an integer >= 3, got 2"),
        ({"points": 3.5}, "points must be an integer >= 3"),
        ({"band": (8.0, 2.0)}, "band must satisfy 0 < low < high"),
        ({"band": (0.0, 8.0)}, "band must satisfy 0 < low < high"),
        ({"band": (2.0, math.inf)}, "band must satisfy 0 < low < high"),
        ({"band": (2.0, 8.0, 9.0)}, "band must be \\(low, high\\)"),
    ],
)
def test_min_peak_loss_angle_fields_checked_at_construction(kw, match):
    with pytest.raises(ValueError, match="MinPeakLossAngle: " + match):
        MinPeakLossAngle(20.0, **kw)


def test_loss_peak_points_and_band_checked():
    with pytest.raises(ValueError, match="loss_peak: points must be an integer >= 3"):
        loss_peak(M, points=2)
    with pytest.raises(ValueError, match="loss_peak: freq must satisfy 0 < low < high"):
        loss_peak(M, freq=(30.0, 2.0))


def test_stiffness_below_amplitude_defaults_to_the_linear_response():
    t = StiffnessBelow(25.0, bound=6e5)
    assert t.amplitude is None
    k = dynamic_stiffness(M, [25.0]).magnitude[0, 0]
    assert t.check(M).value == pytest.approx(k, rel=1e-12)
    assert StiffnessBelow(25.0, None, 6e5) == t  # positional order unchanged
    with pytest.raises(ValueError, match="StiffnessBelow: bound \\(N/m\\) is required"):
        StiffnessBelow(25.0)


def test_tune_continuation_toward_a_peak_below_the_check_band_starts_at_the_designs_peak():
    """The 0.5 Hz target's check band holds no peak; the stages start at the design's own
    (10.47 Hz, found on a wide band) and step down by at most 0.5 Hz."""
    targets = (LossPeakAt(0.5),)
    stages = _stages(targets, M, 1, None, 0.5)
    freqs = [s[0].freq for s in stages]
    assert 9.9 < freqs[0] < 10.5 and freqs[-1] == 0.5
    assert np.all(np.diff(freqs) < 0) and np.all(np.abs(np.diff(freqs)) <= 0.5 + 1e-12)


def test_a_non_finite_sample_is_no_peak():
    f = np.linspace(1.0, 9.0, 9)
    ang = np.array([1.0, 2.0, 3.0, 4.0, np.nan, 4.0, 3.0, 2.0, 1.0])
    with pytest.raises(ValueError, match="sample 4 is nan"):
        grid_peak(f, ang)


def test_a_tolerance_and_an_iteration_limit_are_checked():
    from mountctl.design import tune_mount

    with pytest.raises(ValueError, match=r"LossPeakAt: tol must be > 0 Hz, got 0\.0"):
        LossPeakAt(10.0, tol=0.0)
    with pytest.raises(ValueError, match="max_iter must be an integer >= 1, got 0"):
        tune_mount(M, ["track_length"], targets=[LossPeakAt(10.0)], max_iter=0)


def test_loss_peak_reports_where_the_design_cavitates_without_warning():
    with warnings.catch_warnings():
        warnings.simplefilter("error", CavitationWarning)  # the sweep's column replaces it
        small = loss_peak(M, points=57)
        large = loss_peak(M, amplitude=1e-3, points=57)
    assert small["cavitation"] is False and math.isnan(small["cavitation_from_hz"])
    # the one-term balance at 1 mm: the chamber's absolute pressure over a cycle is
    # p_s + |P_1| cos(...), so it falls below p_v first where p_s - |P_1| < p_v
    f = np.linspace(2.0, 30.0, 57)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", CavitationWarning)
        res = dynamic_stiffness(M, f, [1e-3], harmonics=1)
    p_min = M.static_pressure - np.abs(res.chamber_pressure[0])
    assert large["cavitation"] is True
    assert large["cavitation_from_hz"] == f[np.flatnonzero(p_min < M.vapour_pressure)[0]]
