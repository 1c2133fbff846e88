"""Bad input across the public API: each raises ValueError whose message names the field.

One row per kind of bad input: (id, callable, a word the message must contain). The word is the
name of the argument or field at fault, so a user can tell which value to fix.
"""

import dataclasses
import math

import numpy as np
import pytest

import mountctl
from mountctl import powertrain, presets, road, vehicle
from mountctl.powertrain import stiffness as pt_stiffness
from mountctl.vehicle import comfort

M = presets.yim2002_mount()
R = presets.yim2002_rubber_mount()
E = presets.yim2002_engine()
PT = powertrain.yim2002_powertrain()
NAN, INF = math.nan, math.inf
BUMP = road.Bump(0.05, 1.0)


def _replace(obj, **kw):
    return lambda: dataclasses.replace(obj, **kw)


def _ds(freq=(10.0,), amplitude=1e-3, harmonics=1, **kw):
    return lambda: mountctl.dynamic_stiffness(M, freq, amplitude, harmonics, **kw)


def _er(rpm=(1000.0,), harmonics=1, mount=M, **kw):
    return lambda: mountctl.engine_response(mount, E, rpm, harmonics, **kw)


CASES = [
    # parameter sets: every field by name
    ("mount k_rubber negative", _replace(M, k_rubber=-1.0), "k_rubber"),
    ("mount k_rubber nan", _replace(M, k_rubber=NAN), "k_rubber"),
    ("mount k_rubber text", _replace(M, k_rubber="393e3"), "k_rubber"),
    ("mount k_rubber bool", _replace(M, k_rubber=True), "k_rubber"),
    ("mount eta_rubber >= 1", _replace(M, eta_rubber=1.5), "eta_rubber"),
    ("mount k_bulge zero", _replace(M, k_bulge=0.0), "k_bulge"),
    ("mount eta_bulge negative", _replace(M, eta_bulge=-0.1), "eta_bulge"),
    ("mount chamber_area inf", _replace(M, chamber_area=INF), "chamber_area"),
    ("mount track_area zero", _replace(M, track_area=0.0), "track_area"),
    ("mount track_length complex", _replace(M, track_length=1j), "track_length"),
    ("mount track_diameter negative", _replace(M, track_diameter=-1e-3), "track_diameter"),
    ("mount density zero", _replace(M, density=0.0), "density"),
    ("mount viscosity nan", _replace(M, viscosity=NAN), "viscosity"),
    ("mount friction unknown", _replace(M, friction="nosuch"), "friction"),
    ("rubber k_rubber negative", _replace(R, k_rubber=-5.0), "k_rubber"),
    ("rubber eta_rubber text", _replace(R, eta_rubber="x"), "eta_rubber"),
    ("engine mass zero", _replace(E, mass=0.0), "mass"),
    ("engine crank_radius nan", _replace(E, crank_radius=NAN), "crank_radius"),
    ("engine rod_length negative", _replace(E, rod_length=-0.1), "rod_length"),
    ("engine cylinders float", _replace(E, cylinders=4.0), "cylinders"),
    ("engine cylinders six", _replace(E, cylinders=6), "cylinders"),
    # frequency grids
    ("freq text", _ds(freq="10"), "freq"),
    ("freq complex", _ds(freq=[10.0 + 1j]), "freq"),
    ("freq bool", _ds(freq=[True, False]), "freq"),
    ("freq None", _ds(freq=None), "freq"),
    ("freq empty", _ds(freq=[]), "freq"),
    ("freq nan", _ds(freq=[10.0, NAN]), "freq[1]"),
    ("freq negative", _ds(freq=[-1.0]), "freq[0]"),
    ("freq 2-D", _ds(freq=[[1.0, 2.0]]), "freq"),
    ("freq mixed list", _ds(freq=[1.0, "a"]), "freq"),
    ("linear freq inf", lambda: mountctl.linear_dynamic_stiffness(M, [INF]), "freq"),
    ("transmissibility mass zero", lambda: mountctl.transmissibility(M, 0.0, [1.0]), "mass"),
    ("transmissibility freq text", lambda: mountctl.transmissibility(M, 75.0, "x"), "freq"),
    # amplitudes and harmonics
    ("amplitude zero", _ds(amplitude=0.0), "amplitude"),
    ("amplitude text", _ds(amplitude="1e-3"), "amplitude"),
    ("amplitude complex", _ds(amplitude=[1e-3j]), "amplitude"),
    ("amplitude nan", _ds(amplitude=[NAN]), "amplitude"),
    ("harmonics zero", _ds(harmonics=0), "harmonics"),
    ("harmonics float", _ds(harmonics=3.0), "harmonics"),
    ("harmonics bool", _ds(harmonics=True), "harmonics"),
    ("harmonics over 64", _ds(harmonics=65), "harmonics"),
    ("harmonics huge", _ds(harmonics=10**12), "harmonics"),
    # engine speeds
    ("rpm over 30000", _er(rpm=[1e200]), "rpm"),
    ("rpm just over the limit", _er(rpm=[30_001.0]), "rpm"),
    ("rpm zero", _er(rpm=[0.0]), "rpm"),
    ("rpm text", _er(rpm="1000"), "rpm"),
    ("rpm bool", _er(rpm=[True]), "rpm"),
    ("rpm 2-D", _er(rpm=[[300.0, 400.0]]), "rpm"),
    ("rubber rpm huge", _er(rpm=[1e200], mount=R), "rpm"),
    ("rpm harmonics over 64", _er(harmonics=100), "harmonics"),
    ("powertrain rpm huge", lambda: powertrain.order_response(PT, [1e300]), "rpm"),
    ("powertrain rpm nan", lambda: powertrain.order_response(PT, [NAN]), "rpm"),
    ("powertrain rpm complex", lambda: powertrain.order_response(PT, [1e3j]), "rpm"),
    # powertrain
    (
        "powertrain mount loss_factor text",
        lambda: powertrain.Mount((0.0, 0.0, 0.0), (1e5, 1e5, 1e5), loss_factor="x"),
        "loss_factor",
    ),
    (
        "powertrain mount loss_factor two values",
        lambda: powertrain.Mount((0.0, 0.0, 0.0), (1e5, 1e5, 1e5), loss_factor=[0.1, 0.2]),
        "loss_factor",
    ),
    (
        "powertrain mount stiffness negative",
        lambda: powertrain.Mount((0.0, 0.0, 0.0), (1e5, -1e5, 1e5)),
        "stiffness",
    ),
    (
        "powertrain mount position nan",
        lambda: powertrain.Mount((0.0, NAN, 0.0), (1e5, 1e5, 1e5)),
        "position",
    ),
    ("stiffness_matrix freq list", lambda: pt_stiffness.stiffness_matrix(PT, [1.0, 2.0]), "freq"),
    ("stiffness_matrix freq nan", lambda: pt_stiffness.stiffness_matrix(PT, NAN), "freq"),
    (
        "stiffness_matrix not a powertrain",
        lambda: pt_stiffness.stiffness_matrix(M, 1.0),
        "powertrain",
    ),
    ("static_deflection gravity", lambda: powertrain.static_deflection(PT, -9.81), "gravity"),
    # vehicle
    (
        "quarter_car sprung_mass",
        lambda: vehicle.quarter_car(-1.0, 40.0, 2e4, 1e3, 2e5),
        "sprung_mass",
    ),
    (
        "quarter_car unsprung_mass",
        lambda: vehicle.quarter_car(300.0, 0.0, 2e4, 1e3, 2e5),
        "unsprung_mass",
    ),
    (
        "quarter_car k_suspension",
        lambda: vehicle.quarter_car(300.0, 40.0, NAN, 1e3, 2e5),
        "k_suspension",
    ),
    (
        "quarter_car c_suspension",
        lambda: vehicle.quarter_car(300.0, 40.0, 2e4, -1.0, 2e5),
        "c_suspension",
    ),
    ("quarter_car k_tyre", lambda: vehicle.quarter_car(300.0, 40.0, 2e4, 1e3, "2e5"), "k_tyre"),
    (
        "quarter_car engine without mount",
        lambda: vehicle.quarter_car(300.0, 40.0, 2e4, 1e3, 2e5, engine=E),
        "mount",
    ),
    # road
    ("Bump height zero", lambda: road.Bump(0.0, 1.0), "height"),
    ("Bump height text", lambda: road.Bump("a", 1.0), "height"),
    ("Bump length negative", lambda: road.Bump(0.05, -1.0), "length"),
    ("Bump position nan", lambda: road.Bump(0.05, 1.0, NAN), "position"),
    ("Bump position text", lambda: road.Bump(0.05, 1.0, "5"), "position"),
    ("Bump elevation nan", lambda: BUMP.elevation([NAN, INF]), "x"),
    ("Bump elevation complex", lambda: BUMP.elevation([1j]), "x"),
    ("Bump elevation text", lambda: BUMP.elevation("1.0"), "x"),
    ("iso8608 class unknown", lambda: road.iso8608_road("Z"), "road_class"),
    ("iso8608 length zero", lambda: road.iso8608_road("C", 0.0), "length"),
    ("iso8608 elevation nan", lambda: road.iso8608_road("C").elevation([NAN]), "x"),
    (
        "road_inputs start nan",
        lambda: road.road_inputs(BUMP, [0.0, 1.0], 10.0, start=NAN),
        "start",
    ),
    ("road_inputs start text", lambda: road.road_inputs(BUMP, [0.0], 10.0, start="0"), "start"),
    ("road_inputs time nan", lambda: road.road_inputs(BUMP, [0.0, NAN], 10.0), "time"),
    ("road_inputs time bool", lambda: road.road_inputs(BUMP, [True], 10.0), "time"),
    ("road_inputs speed zero", lambda: road.road_inputs(BUMP, [0.0], 0.0), "speed"),
    (
        "road_inputs wheelbase negative",
        lambda: road.road_inputs(BUMP, [0.0], 10.0, wheelbase=-2.0),
        "wheelbase",
    ),
    (
        "road_inputs right without wheelbase",
        lambda: road.road_inputs(BUMP, [0.0], 10.0, right="identical"),
        "wheelbase",
    ),
    (
        "road_inputs right unknown",
        lambda: road.road_inputs(BUMP, [0.0], 10.0, wheelbase=2.5, right="left"),
        "right",
    ),
    ("road_inputs not a road", lambda: road.road_inputs(5.0, [0.0], 10.0), "road"),
    ("axle_delay speed negative", lambda: road.axle_delay(2.5, -1.0), "speed"),
    # comfort
    ("weighting unknown", lambda: comfort.weighting("nosuch"), "weighting"),
    ("rms signal nan", lambda: comfort.rms([0.0, 1.0], [1.0, NAN]), "signal[1]"),
    ("rms time overflow", lambda: comfort.rms([-1.7e308, 1.7e308], [1.0, 1.0]), "time"),
    ("weighted psd negative", lambda: comfort.weighted_rms_psd([1.0, 2.0], [1.0, -1.0]), "psd"),
    # operating-point arguments a track damping method would ignore
    (
        "track paper frequency",
        lambda: mountctl.track_damping(M, "paper", frequency=10.0),
        "frequency",
    ),
    (
        "track default chamber_amplitude",
        lambda: mountctl.track_damping(M, chamber_amplitude=1e-3),
        "chamber_amplitude",
    ),
    (
        "track equivalent amplitude",
        lambda: mountctl.track_damping(
            M, "equivalent", chamber_amplitude=1e-3, frequency=10.0, amplitude=1e-3
        ),
        "amplitude",
    ),
    (
        "track number frequency",
        lambda: mountctl.track_damping(M, 500.0, frequency=10.0),
        "frequency",
    ),
    (
        "block paper chamber_amplitude",
        lambda: mountctl.hydraulic_mount(M, track="paper", chamber_amplitude=1e-3),
        "chamber_amplitude",
    ),
    (
        "stiffness_tf paper amplitude",
        lambda: mountctl.stiffness_tf(M, track="paper", amplitude=1e-3, frequency=10.0),
        "amplitude",
    ),
]


@pytest.mark.parametrize(("case", "call", "field"), CASES, ids=[c[0] for c in CASES])
def test_bad_input_raises_naming_the_field(case, call, field):
    with pytest.raises(ValueError) as info:
        call()
    assert field in str(info.value), f"{case}: {info.value}"


def test_there_are_at_least_60_kinds():
    assert len(CASES) >= 60 and len({c[0] for c in CASES}) == len(CASES)


def test_non_finite_outputs_never_pass_silently():
    """Extreme but valid inputs give finite numbers or an error naming the point."""
    for f in ([1e-6], [1e4]):
        k = mountctl.linear_dynamic_stiffness(M, f).complex
        assert np.all(np.isfinite(k))
    r = mountctl.engine_response(R, E, [30_000.0])
    assert np.all(np.isfinite(r.transmitted_force))
