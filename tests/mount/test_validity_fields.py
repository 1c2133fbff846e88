"""The validity numbers of a result against their closed forms (the preset's Table 3 track)."""

import dataclasses
import math
import warnings

import numpy as np
import pytest

import mountctl
from mountctl import presets
from mountctl.warnings import ModelValidityWarning


def _res(mount, h=7):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ModelValidityWarning)
        return mountctl.dynamic_stiffness(mount, [1.0, 1.5, 11.0, 30.0], [0.1e-3, 1e-3, 3e-3], h)


def test_closed_forms():
    m = presets.yim2002_mount()
    r = _res(m)
    w = 2 * math.pi * r.freq
    a = m.track_diameter / 2
    assert r.womersley[0] == pytest.approx(a * np.sqrt(w / m.viscosity), rel=1e-12)
    u = m.chamber_area / m.track_area * np.abs(r.chamber_gain) * r.amplitude[:, None] * w
    delta = np.sqrt(2 * m.viscosity / w)
    assert r.stokes_reynolds == pytest.approx(u * delta / m.viscosity, rel=1e-12)
    assert r.reynolds == pytest.approx(u * m.track_diameter / m.viscosity, rel=1e-12)
    stroke = 2 * (u / w) / m.track_length
    assert r.stroke_ratio == pytest.approx(stroke, rel=1e-12)


def test_limits_of_the_model_in_use():
    m = presets.yim2002_mount()
    r = _res(m)
    v = r.validity
    # the quasi-steady track: off by more than 5 % near the track resonance at small amplitude
    assert v["womersley"][0, 2] and not v["womersley"][:, [0, 1, 3]].any()
    assert not v["womersley"][2].any()  # 3 mm: the turbulent loss dwarfs the laminar excess
    assert not v["transition"].any() and not v["stokes_layer"].any()  # not the models in use
    assert v["stroke"][2, 0] and not v["stroke"][0, 3]
    lam = _res(dataclasses.replace(m, friction="laminar")).validity
    assert lam["transition"][0, 2]  # 0.1 mm at the track resonance passes Re = 2300
    uns = _res(dataclasses.replace(m, track_flow="unsteady")).validity
    assert not uns["womersley"].any() and uns["stokes_layer"][1, 2]
    assert not uns["stokes_layer"][0].any()  # 0.1 mm stays below 500
