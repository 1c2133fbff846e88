"""An unreachable target: the best feasible design found, its active bounds and the best value
achievable, against a brute-force search of the bounds and the closed-form track resonance."""

from __future__ import annotations

import math
import warnings

import matplotlib

matplotlib.use("Agg")

import numpy as np
import pytest

from mountctl.design import LossPeakAt, tune_mount, tune_plot
from mountctl.mount.presets import yim2002_mount
from mountctl.mount.stiffness import dynamic_stiffness
from mountctl.warnings import CavitationWarning

BOUNDS = {"track_length": (0.08, 0.20), "track_area": (6e-6, 1.4e-5)}


def _brute_peak(mount, length, area):
    """Oracle: argmax of the linear loss angle on a 0.01 Hz grid, 1-60 Hz."""
    f = np.arange(1.0, 60.0, 0.01)
    m = mount.__class__(**{**mount.__dict__, "track_length": length, "track_area": area})
    return f[np.argmax(dynamic_stiffness(m, f).loss_angle[0])]


@pytest.fixture(scope="module")
def unreachable():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", CavitationWarning)
        return tune_mount(
            yim2002_mount(), list(BOUNDS), BOUNDS, [LossPeakAt(25.0)], harmonics=1, max_iter=20
        )


def test_unreachable_peak_returns_best_feasible_design(unreachable):
    """The linear loss peak rises as the track's inertance rho L / A falls (the track
    resonance), so the best design in the box is the corner of shortest, widest track: a
    5 x 5 brute-force grid over the bounds finds no higher peak than the one returned."""
    res = unreachable
    assert res.met is False and res.feasible is False
    lo_l, hi_l = BOUNDS["track_length"]
    lo_a, hi_a = BOUNDS["track_area"]
    assert math.isclose(res.mount.track_length, lo_l, rel_tol=1e-6)
    assert math.isclose(res.mount.track_area, hi_a, rel_tol=1e-6)
    grid = [
        _brute_peak(res.initial, length, area)
        for length in np.geomspace(lo_l, hi_l, 5)
        for area in np.geomspace(lo_a, hi_a, 5)
    ]
    best = res.best[0].value
    assert best >= max(grid) - 0.02
    assert best < 25.0 - 1.0  # unreachable indeed
    assert abs(res.checks[0].value - best) < 1e-9  # one target: the design is its best
    names = " ".join(res.active_bounds)
    assert "track_length at its lower bound" in names
    assert "track_area at its upper bound" in names
    text = repr(res)
    assert "best achievable: loss peak" in text and "active bound" in text
    assert "no design meets the targets" in text and "best feasible" not in text
    assert res.message.startswith("no design meets the targets: 1 of 1 targets missed")


def test_unreachable_plot_says_so(unreachable):
    axes = tune_plot(unreachable)
    title = axes[0].get_title()
    assert "not met" in title and "best achievable" in title and "track_length" in title


def test_reachable_target_keeps_ipopt_iterate():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", CavitationWarning)
        res = tune_mount(yim2002_mount(), ["track_length"], targets=[LossPeakAt(10.0)])
    assert res.met and res.selected == "ipopt" and res.best == res.checks
    assert res.message.startswith("1 of 1 targets met") and res.missed == 0


def test_tuned_design_cavitation_warned_once():
    """The 1 mm target's tuned design cavitates: one warning, naming tune_mount, in mm and Hz;
    its frequencies are where a direct evaluation of the tuned mount cavitates."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        res = tune_mount(
            yim2002_mount(),
            list(BOUNDS),
            BOUNDS,
            [LossPeakAt(9.0, 1e-3)],
            harmonics=1,
        )
    cav = [w for w in caught if issubclass(w.category, CavitationWarning)]
    assert len(cav) == 1, [str(w.message) for w in cav]
    msg = str(cav[0].message)
    assert msg.startswith("tune_mount") and " mm, " in msg and "Hz" in msg
    assert cav[0].filename == __file__
    (freq,) = res.cavitation.values()
    f = np.array([freq[0], freq[-1]])
    direct = dynamic_stiffness(res.mount, f, [1e-3], harmonics=1)
    assert direct.cavitation.all()
    assert "cavitates" in res.cavitation_text
