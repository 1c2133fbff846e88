"""CavitationWarning: raised once per call, naming the cavitating points, and not otherwise."""

import dataclasses
import warnings

import numpy as np
import pytest

from mountctl.engine.on_mount import engine_response
from mountctl.mount.stiffness import dynamic_stiffness, nonlinear_dynamic_stiffness
from mountctl.mount.transfer import stiffness_tf
from mountctl.presets import yim2002_engine, yim2002_mount
from mountctl.warnings import CavitationWarning, limits_expected


def _caught(fn, *args, **kwargs):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        res = fn(*args, **kwargs)
    return res, [w for w in caught if issubclass(w.category, CavitationWarning)]


def test_2mm_near_12hz_warns_once_naming_the_points():
    with pytest.warns(
        CavitationWarning, match=r"dynamic_stiffness: .* 3 point\(s\): X = 2 mm at 11-13 Hz"
    ):
        dynamic_stiffness(yim2002_mount(), [11.0, 12.0, 13.0], [2e-3])
    res, caught = _caught(dynamic_stiffness, yim2002_mount(), [11.0, 12.0, 13.0], [2e-3])
    assert len(caught) == 1 and res.cavitation.any()
    assert caught[0].filename == __file__  # points at the caller
    with pytest.warns(CavitationWarning, match=r"nonlinear_dynamic_stiffness: .*X = 2 mm"):
        nonlinear_dynamic_stiffness(yim2002_mount(), [12.0], [2e-3])


def test_01mm_does_not_warn():
    res, caught = _caught(dynamic_stiffness, yim2002_mount(), [11.0, 12.0, 13.0], [0.1e-3])
    assert not caught and not res.cavitation.any()


def test_engine_near_400rpm_warns_naming_the_speed():
    with pytest.warns(CavitationWarning, match=r"engine_response: .*400 rpm"):
        res = engine_response(yim2002_mount(), yim2002_engine(), [400.0, 3000.0])
    assert res.cavitation.tolist() == [True, False]
    _, caught = _caught(engine_response, yim2002_mount(), yim2002_engine(), [3000.0])
    assert not caught


def test_limits_expected_silences_and_keeps_the_numbers():
    loud, _ = _caught(dynamic_stiffness, yim2002_mount(), [12.0], [2e-3])
    with limits_expected():
        quiet, _ = _caught(dynamic_stiffness, yim2002_mount(), [12.0], [2e-3])
    # record=True inside resets the filters; outside, the context manager ignores them:
    with warnings.catch_warnings():
        warnings.simplefilter("error", CavitationWarning)
        with limits_expected():
            dynamic_stiffness(yim2002_mount(), [12.0], [2e-3])
    assert np.array_equal(loud.stiffness, quiet.stiffness)


def test_the_chamber_law_does_not_warn_and_marks_where_the_floor_acts():
    model = dataclasses.replace(yim2002_mount(), cavitation="model")
    res, caught = _caught(dynamic_stiffness, model, [11.0, 12.0, 13.0], [0.1e-3, 2e-3])
    assert not caught
    assert res.cavitation.tolist() == [[False] * 3, [True] * 3]
    # the floor acts where the linear pressure goes below p_v + w; the pressure stays above p_v
    w = model.vapour_pressure + model.cavitation_smoothing
    assert np.array_equal(res.cavitation, res.min_linear_pressure < w)
    assert np.all(res.min_pressure >= model.vapour_pressure)
    eng, caught = _caught(engine_response, model, yim2002_engine(), [400.0, 3000.0])
    assert not caught and eng.cavitation.tolist() == [True, False]


def test_a_linear_block_at_a_floored_operating_point_warns():
    mount = dataclasses.replace(yim2002_mount(), cavitation="model")
    with pytest.warns(CavitationWarning, match="a linear block.*X = 2 mm, 10 Hz"):
        stiffness_tf(mount, track="harmonic_balance", amplitude=2e-3, frequency=10.0)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # below the floor: no warning
        stiffness_tf(mount, track="harmonic_balance", amplitude=1e-4, frequency=10.0)
