"""The runs of neighbouring points a validity warning names, and what its count counts."""

import warnings

import pytest

from mountctl._results import runs, short
from mountctl.warnings import FluidStrokeWarning, warn_validity


def test_runs_of_a_known_mask():
    rpm = [100.0, 196.99, 206.689, 296.2, 400.0, 450.0, 500.0, 6123.0]
    mask = [False, True, True, True, False, True, False, True]
    assert runs(rpm, mask, "rpm") == ["197-296 rpm", "450 rpm", "6120 rpm"]
    assert runs(rpm, [True] * 8, "rpm") == ["100-6120 rpm"]
    assert runs(rpm, [False] * 8, "rpm") == []
    assert runs([6.5, 9.0, 15.5], [1, 1, 1], "Hz") == ["6.5-15.5 Hz"]
    assert [short(x) for x in (0.000123456, 1234.5, 15.5, 1e5)] == ["0.000123", "1230", "15.5",
                                                                    "100000"]  # fmt: skip


def _message(*args, **kw):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        warn_validity("stroke", *args, **kw)
    assert [w.category for w in caught] == [FluidStrokeWarning]
    return str(caught[0].message)


@pytest.mark.parametrize(
    ("kw", "tail"),
    [
        ({}, "at 2 point(s): 300 rpm, 405 rpm"),
        ({"count": 9, "runs": True}, "at 9 point(s): 300 rpm, 405 rpm"),
        ({"count": 3, "runs": True, "unit": "(mount, speed, order) point(s)"},
         "at 3 (mount, speed, order) point(s): 300 rpm, 405 rpm"),
    ],
)  # fmt: skip
def test_the_count_and_what_it_counts(kw, tail):
    assert _message(["300 rpm", "405 rpm"], "engine_response", **kw).endswith(tail)


def test_the_first_five_points_of_more_then_their_count():
    entries = [f"{100 * k} rpm" for k in range(1, 6)]
    text = _message(entries, "engine_response", count=9)
    assert text.endswith("at 9 point(s): 100 rpm, 200 rpm, 300 rpm, 400 rpm, 500 rpm and 4 more")


def test_runs_past_five_say_how_many_more_runs():
    entries = [f"{100 * k} rpm" for k in range(1, 8)]
    text = _message(entries, "engine_response", count=7, runs=True)
    assert text.endswith("at 7 point(s): 100 rpm, 200 rpm, 300 rpm, 400 rpm, 500 rpm and 2 more")
