"""Tuning a mount to targets: the optimum checked by an independent evaluation, an infeasible
set of targets named."""

from __future__ import annotations

import dataclasses
import math
import warnings

import matplotlib

matplotlib.use("Agg")

import numpy as np
import pytest

from mountctl.design import (
    LossPeakAt,
    MinPeakLossAngle,
    StiffnessBelow,
    TransmittedForceBelow,
    target_from_dict,
    tune_mount,
    tune_plot,
)
from mountctl.engine.presets import yim2002_engine
from mountctl.mount.presets import yim2002_mount
from mountctl.mount.stiffness import dynamic_stiffness


def _peak(mount, amplitude, harmonics, lo=6.0, hi=12.0):
    """Independent oracle: argmax of the loss angle on a 0.005 Hz grid."""
    f = np.arange(lo, hi, 0.005)
    amp = None if amplitude is None else [amplitude]
    ang = dynamic_stiffness(mount, f, amp, harmonics=harmonics).loss_angle[0]
    return f[np.argmax(ang)]


def test_linear_loss_peak_moves_to_9_hz_by_track():
    """Fast twin: the small-amplitude loss peak moved to 9 Hz with track length and area."""
    m = yim2002_mount()
    res = tune_mount(m, ["track_length", "track_area"], targets=[LossPeakAt(9.0)])
    assert res.feasible and res.converged, res.message
    assert abs(_peak(res.mount, None, 1) - 9.0) < 0.1
    assert abs(_peak(m, None, 1) - 9.0) > 1.0  # it did move
    # the other fields untouched
    assert (
        dataclasses.replace(res.mount, track_length=m.track_length, track_area=m.track_area) == m
    )


@pytest.mark.slow
def test_1mm_loss_peak_moves_to_9_hz_by_track():
    """The 1 mm loss peak of the Table 3 mount moved to 9 Hz (H = 3), checked independently."""
    m = yim2002_mount()
    assert abs(_peak(m, 1e-3, 3) - 9.0) > 0.4
    res = tune_mount(
        m, ["track_length", "track_area"], targets=[LossPeakAt(9.0, 1e-3)], harmonics=3
    )
    assert res.feasible, res.message
    assert abs(_peak(res.mount, 1e-3, 3) - 9.0) < 0.1
    assert abs(res.checks[0].value - 9.0) < 0.1


def test_infeasible_targets_are_named():
    """A peak at 9 Hz and |K*| below the rubber's own stiffness cannot both hold."""
    m = yim2002_mount()
    bound = 2e5  # N/m, about half of K_r
    targets = [LossPeakAt(9.0), StiffnessBelow(9.0, None, bound)]
    bounds = {"track_length": (0.08, 0.2), "track_area": (6e-6, 1.4e-5)}
    res = tune_mount(m, ["track_length", "track_area"], bounds, targets, max_iter=30)
    assert not res.feasible
    assert any("StiffnessBelow" in v for v in res.violated)
    assert "StiffnessBelow" in res.message and "no design meets the targets" in res.message
    assert f"{res.missed} of 2 targets missed" in res.message and res.missed >= 1
    k = dynamic_stiffness(res.mount, [9.0]).magnitude[0, 0]
    assert k > bound  # the independent evaluation agrees


def test_inequality_targets_met_and_checked():
    """StiffnessBelow, MinPeakLossAngle and TransmittedForceBelow, met where they are."""
    m = yim2002_mount()
    k9 = dynamic_stiffness(m, [25.0]).magnitude[0, 0]
    eng = yim2002_engine()
    targets = [
        LossPeakAt(10.0),
        StiffnessBelow(25.0, None, 1.05 * k9),
        MinPeakLossAngle(20.0),
        TransmittedForceBelow(eng, (600.0, 900.0), 1e6, points=3),
    ]
    res = tune_mount(m, ["track_length"], targets=targets, harmonics=1)
    assert res.feasible, res.message
    assert [c.satisfied for c in res.checks] == [True] * 4


def test_tune_plot_and_spec_targets():
    m = yim2002_mount()
    res = tune_mount(m, "track_length", targets=[LossPeakAt(10.0)])
    text = repr(res)
    assert len(text) < 400 and text.startswith("TuneResult(track_length=0.125 -> ")
    assert f"-> {res.mount.track_length:.6g}" in text and "feasible=True (1 of 1" in text
    axes = tune_plot(res, points=20)
    assert len(axes) == 2 and len(axes[1].lines) >= 2
    t = target_from_dict({"kind": "stiffness_below", "freq": 25.0, "amplitude": 0.0, "bound": 1e6})
    assert t == StiffnessBelow(25.0, 0.0, 1e6)
    with pytest.raises(ValueError, match="kind"):
        target_from_dict({"kind": "nope"})
    with pytest.raises(ValueError, match="at least one target"):
        tune_mount(m, "track_length")


def test_the_continuation_starts_at_the_initial_peak_outside_the_targets_check_band():
    # a 30 Hz target checks [15, 60] Hz; the Table 3 mount's 1 mm peak (about 8 Hz) lies below
    from mountctl.design import tune

    m = yim2002_mount()
    target = LossPeakAt(30.0, 1e-3)
    f0 = _peak(m, 1e-3, 1, lo=2.0, hi=20.0)
    stages = tune._stages([target], m, 1, None, 0.75)
    first = stages[0][0].freq
    assert abs(first - f0) <= 0.76 and len(stages) == math.ceil((30.0 - f0) / 0.75)
    assert stages[-1] == [target]


@pytest.mark.slow
def test_a_far_loss_peak_is_reached_through_the_stages():
    m = yim2002_mount()
    res = tune_mount(m, ["track_length", "track_area"], targets=[LossPeakAt(30.0, 1e-3)])
    assert res.feasible, res.violated
    assert abs(_peak(res.mount, 1e-3, 1, lo=25.0, hi=35.0) - 30.0) < 0.1


def test_the_optimizers_trial_points_do_not_warn_unit_hints():
    """A 3 Hz peak pulls the track to its bound of 2.5 m (factor 20), past the plausible
    1 m of a track: the trial points are the optimizer's values, so no hint is warned while
    tuning; the same design built by hand warns (the hint is not lost, only not repeated)."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        res = tune_mount(yim2002_mount(), ["track_length"], targets=[LossPeakAt(3.0)], max_iter=20)
    assert res.mount.track_length > 1.0
    assert [str(w.message) for w in caught if "plausible" in str(w.message)] == []
    with pytest.warns(UserWarning, match="track_length = 2.5 m is outside the plausible"):
        dataclasses.replace(yim2002_mount(), track_length=2.5)
