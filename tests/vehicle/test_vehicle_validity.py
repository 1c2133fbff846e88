"""The track flow of a simulated vehicle against the mount model's limits.

The numbers are checked against formulas written here from the simulated signals (the chamber
states and the chamber-pressure output), the frequency against the engine order that drives
the flow, and the warnings for what they name and how often.
"""

import dataclasses
import math
import warnings

import numpy as np
import pytest

from mountctl import presets, road, vehicle
from mountctl.mount.stiffness import dynamic_stiffness
from mountctl.vehicle.results import flow_frequency
from mountctl.warnings import (
    CavitationWarning,
    FluidStrokeWarning,
    LaminarTransitionWarning,
    ModelValidityWarning,
    QuasiSteadyTrackWarning,
    StokesLayerWarning,
    limits_expected,
)

T = np.arange(0.0, 1.0, 1e-3)


def _quarter_car(mount, track="open"):
    kw = dataclasses.asdict(vehicle.default_quarter_car())
    return vehicle.quarter_car(**kw, engine=presets.yim2002_engine(), mount=mount, track=track)


def _bump(height):
    return road.road_inputs(road.Bump(height, 0.5), T, road.PAPER_SPEED)


def _model_warnings(fn):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        out = fn()
    return out, [w for w in caught if issubclass(w.category, ModelValidityWarning)]


@pytest.fixture(scope="module")
def laminar_mount():
    return dataclasses.replace(presets.yim2002_mount(), friction="laminar")


@pytest.fixture(scope="module")
def big_bump(laminar_mount):
    """A 2 cm bump under the laminar-friction mount: past every limit but the Stokes layer's."""
    with limits_expected():  # the simulation warns of its cavitation itself
        return vehicle.simulate_nonlinear(_quarter_car(laminar_mount), T, road=_bump(0.02))


def _chamber(res, block="mount"):
    x = np.asarray(res.states)
    labels = list(res.state_labels)
    return x[labels.index(f"{block}_x_chamber")], x[labels.index(f"{block}_v_chamber")]


def test_numbers_are_the_closed_forms_of_the_simulated_flow(big_bump, laminar_mount):
    m, res = laminar_mount, big_bump
    keep = res.time >= 0.6
    x_c, v_c = (s[keep] for s in _chamber(res))
    rec = res.track_flow(transient=0.6)["mount"]
    ratio = m.chamber_area / m.track_area
    u, x_t = ratio * v_c, ratio * x_c
    mu = m.density * m.viscosity  # dynamic viscosity, Pa s
    assert rec.start == pytest.approx(0.6)
    assert rec.reynolds == pytest.approx(m.density * np.max(np.abs(u)) * m.track_diameter / mu)
    assert rec.stroke_ratio == pytest.approx((x_t.max() - x_t.min()) / m.track_length)
    p = m.static_pressure + np.asarray(res.outputs["p_chamber"])[keep]
    assert rec.min_pressure == pytest.approx(p.min())
    assert rec.cavitation == bool(p.min() < m.vapour_pressure)
    omega = 2 * math.pi * rec.frequency
    delta = math.sqrt(2 * m.viscosity / omega)  # Stokes layer
    assert rec.stokes_reynolds == pytest.approx(np.max(np.abs(u)) * delta / m.viscosity)
    assert rec.womersley == pytest.approx(m.track_diameter / 2 * math.sqrt(omega / m.viscosity))
    # the mount's own small-amplitude estimate at that frequency (tested against the harmonic
    # balance of the unsteady track in tests/mount)
    with limits_expected():
        k = dynamic_stiffness(m, [rec.frequency])
    assert rec.quasi_steady_error == pytest.approx(k.quasi_steady_error[0, 0])
    # the first time past the transition is the first sample with Re > 2300
    re_t = np.abs(u) * m.track_diameter / m.viscosity
    assert rec.first_times["transition"] == pytest.approx(res.time[keep][re_t > 2300][0])
    assert rec.stokes_reynolds > 500 and math.isnan(rec.first_times["stokes_layer"])


def test_the_frequency_is_the_engine_order_driving_the_flow(mount):
    # the second engine order at 1500 rpm, 50 Hz, after the start-up transient
    res = vehicle.simulate_nonlinear(
        _quarter_car(mount), T, engine=vehicle.EngineDrive(presets.yim2002_engine(), 1500.0)
    )
    rec = res.track_flow(transient=0.5)["mount"]
    assert rec.frequency == pytest.approx(50.0, abs=0.1)
    t = np.arange(0.0, 0.4, 1e-3)
    assert flow_frequency(t, 3 * np.sin(2 * math.pi * 17.3 * t + 0.4)) == pytest.approx(17.3, 1e-3)
    assert flow_frequency(t, np.zeros_like(t)) == 0.0


def test_past_the_limits_warns_once_per_kind_naming_the_mount(big_bump):
    passed, caught = _model_warnings(lambda: big_bump.validity(transient=0.2))
    # the Stokes-layer limit is the unsteady track's (this one is quasi-steady)
    assert passed == {
        "womersley": ["mount"],
        "transition": ["mount"],
        "stokes_layer": [],
        "stroke": ["mount"],
        "cavitation": ["mount"],
    }
    kinds = [w.category for w in caught]
    want = [QuasiSteadyTrackWarning, LaminarTransitionWarning, FluidStrokeWarning]
    want.append(CavitationWarning)
    assert sorted(kinds, key=str) == sorted(want, key=str)  # one each, no Stokes layer here
    text = {w.category: str(w.message) for w in caught}
    rec = big_bump.track_flow(transient=0.2)["mount"]
    assert (
        f"mount 'mount' from t = {rec.first_times['transition']:.4g} s: peak Reynolds"
        in (text[LaminarTransitionWarning])
    )
    assert f"{rec.reynolds:.4g} > 2300" in text[LaminarTransitionWarning]
    assert "nonlinear simulation of 'quarter_car'" in text[FluidStrokeWarning]
    # limits_expected silences every kind (the numbers stay)
    with limits_expected(), warnings.catch_warnings(record=True) as caught:
        assert big_bump.validity(transient=0.2) == passed
    assert caught == []


def test_an_unsteady_track_past_its_stokes_layer_warns_of_it(mount):
    unsteady = dataclasses.replace(mount, track_flow="unsteady")
    with limits_expected():
        res = vehicle.simulate_nonlinear(_quarter_car(unsteady), T, road=_bump(0.02))
    passed, caught = _model_warnings(res.validity)
    assert passed["stokes_layer"] == ["mount"] and passed["womersley"] == []
    assert [w.category for w in caught].count(StokesLayerWarning) == 1
    assert res.track_flow()["mount"].quasi_steady_error == 0.0


def test_a_small_road_is_quiet(mount):
    # a 0.5 mm bump under the unsteady track: laminar, short stroke, no cavitation
    unsteady = dataclasses.replace(mount, track_flow="unsteady")
    res = vehicle.simulate_nonlinear(_quarter_car(unsteady), T, road=_bump(0.0005))
    passed, caught = _model_warnings(res.validity)
    assert caught == [] and all(v == [] for v in passed.values())
    rec = res.track_flow()["mount"]
    assert rec.stroke_ratio < 1 and rec.stokes_reynolds < 500 and not rec.cavitation


def test_linear_simulations_of_the_full_vehicle_name_the_powertrain_mounts():
    # the closed-track full vehicle records its powertrain's mounts (3-D blocks, axial part)
    pt = presets.yim2002_powertrain()
    fv = vehicle.full_vehicle(vehicle.default_full_vehicle(), pt)
    z = _bump(0.02)["z_road"]
    res = vehicle.simulate_linear(fv, T, road={"z_road_fl": z, "z_road_fr": z})
    assert list(res.mounts) == [m.name for m in pt.mounts]
    passed, caught = _model_warnings(lambda: res.validity(transient=0.2))
    assert passed["stroke"] == [m.name for m in pt.mounts]
    stroke = next(str(w.message) for w in caught if w.category is FluidStrokeWarning)
    assert "mount 'engine' from t = " in stroke and "mount 'rear' from t = " in stroke
    m = pt.mounts[0].stiffness
    x_c, _ = _chamber(res, "mount_engine_mount_engine_w")
    keep = res.time >= 0.2
    ratio = m.chamber_area / m.track_area
    rec = res.track_flow(transient=0.2)["engine"]
    assert rec.stroke_ratio == pytest.approx(ratio * np.ptp(x_c[keep]) / m.track_length)


def test_linear_quarter_car_takes_its_mounts_and_refuses_unknown_ones(mount):
    qc = _quarter_car(mount, track="small_amplitude")
    res = vehicle.simulate_linear(qc, T, road=_bump(0.0005))
    assert dict(res.mounts) == {} and res.validity() == {k: [] for k in res.validity()}
    res = vehicle.simulate_linear(qc, T, road=_bump(0.0005), mounts={"mount": mount})
    x_c, _ = _chamber(res)
    ratio = mount.chamber_area / mount.track_area
    assert res.track_flow()["mount"].stroke_ratio == pytest.approx(
        ratio * np.ptp(x_c) / mount.track_length
    )
    with pytest.raises(ValueError, match="mounts must map"):
        vehicle.simulate_linear(qc, T, mounts={"mount": 1.0})
    res = vehicle.simulate_linear(qc, T, road=_bump(0.0005), mounts={"front": mount})
    with pytest.raises(ValueError, match="mount 'front' has no chamber states"):
        res.track_flow()
    with pytest.raises(ValueError, match="transient"):
        res.validity(transient=5.0)
