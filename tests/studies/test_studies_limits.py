"""The studies' sentences and summary keys of model limits, against masks built by hand."""

import numpy as np
import pytest

from mountctl._results import run_bounds
from mountctl.mount.stiffness import dynamic_stiffness
from mountctl.presets import yim2002_mount
from mountctl.studies.limits import limits_sentence, limits_summary
from mountctl.warnings import limits_expected


def test_runs_are_the_neighbouring_points():
    x = np.array([1.0, 2.0, 3.0, 4.0, 5.0, 6.0])
    assert run_bounds(x, [False, True, True, False, True, True]) == [(2.0, 3.0), (5.0, 6.0)]
    assert run_bounds(x, [True] * 6) == [(1.0, 6.0)]
    assert run_bounds(x, [False] * 6) == []


@pytest.fixture(scope="module")
def stiffness():
    with limits_expected():
        return dynamic_stiffness(yim2002_mount(), np.linspace(2.0, 30.0, 15), [0.1e-3, 2e-3])


def test_summary_counts_and_spans_each_limit(stiffness):
    out = limits_summary(stiffness, "ds")
    freq, amps = stiffness.freq, stiffness.amplitude
    for kind, mask in stiffness.validity.items():
        assert out[f"ds.model_limits.{kind}_points"] == int(np.sum(mask))
        if mask.any():
            hit = np.tile(freq, (len(amps), 1))[mask]
            assert out[f"ds.model_limits.{kind}_hz"] == [hit.min(), hit.max()]
            rows = amps[np.any(mask, axis=1)]
            assert out[f"ds.model_limits.{kind}_amplitude_m"] == [rows.min(), rows.max()]
        else:
            assert out[f"ds.model_limits.{kind}_hz"] is None
    # the 2 mm stroke passes the track length at low frequency, where the fluid follows
    assert out["ds.model_limits.stroke_points"] > 0
    top = np.abs(stiffness.floquet_multipliers[..., 0]).max()
    assert out["ds.stability.max_multiplier"] == pytest.approx(top)
    assert out["ds.stability.all_stable"] is bool(top <= 1 + 1e-6)


def test_sentence_names_each_limit_where_it_is_passed(stiffness):
    text = limits_sentence(stiffness, "The mount")
    stroke = stiffness.validity["stroke"][1]  # at 2 mm
    first, last = run_bounds(stiffness.freq, stroke)[0]
    assert f"X = 2 mm at {first:.3g}-{last:.3g} Hz" in text
    assert "fluid stroke" in text and "every periodic orbit is stable" in text
    assert text.endswith(".")


def test_a_result_within_every_limit_says_so():
    with limits_expected():
        res = dynamic_stiffness(yim2002_mount(), [40.0, 50.0], [0.05e-3])
    assert not any(np.any(m) for m in res.validity.values())
    assert "stays within every model limit at its 2 points" in limits_sentence(res, "It")
