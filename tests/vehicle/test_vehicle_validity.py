"""The track flow of a simulated vehicle against the mount model's limits.

The numbers are checked against formulas written here from the simulated signals (the chamber
states and the chamber-pressure output), the frequency against the engine order that drives
the flow, and the warnings for what they name and how often.
"""

import dataclasses
import math
import warnings

import control as ct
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
def big_bump_run(laminar_mount):
    """A 2 cm bump under the laminar-friction mount: past every limit but the Stokes layer's;
    the response and the model-limit warnings of the simulation."""
    qc = _quarter_car(laminar_mount)
    return _model_warnings(lambda: vehicle.simulate_nonlinear(qc, T, road=_bump(0.02)))


@pytest.fixture(scope="module")
def big_bump(big_bump_run):
    return big_bump_run[0]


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
    # the simulation warned of the cavitation already (test_one_cavitation_warning_per_run)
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
    assert sorted(kinds, key=str) == sorted(want, key=str)  # one each, no Stokes layer here
    text = {w.category: str(w.message) for w in caught}
    rec = big_bump.track_flow(transient=0.2)["mount"]
    assert (
        f"mount 'mount' from t = {rec.first_times['transition']:.4g} s: peak Reynolds"
        in (text[LaminarTransitionWarning])
    )
    assert f"{rec.reynolds:.4g} > 2300" in text[LaminarTransitionWarning]
    assert "nonlinear simulation of 'quarter_car'" in text[FluidStrokeWarning]
    # the quasi-steady error is the spectrum's, of the record after the 0.2 s left out
    assert (
        f"mount 'mount' at the flow's dominant frequency {rec.frequency:.3g} Hz over "
        f"t = 0.2-{T[-1]:.4g} s: quasi-steady error {rec.quasi_steady_error:.3g} > 0.05"
    ) in text[QuasiSteadyTrackWarning]
    assert "from t =" not in text[QuasiSteadyTrackWarning]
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
    rec = res.track_flow()["mount"]
    assert rec.quasi_steady_error == 0.0
    # the first time the instantaneous velocity passes, and the frequency of the layer
    (line,) = (str(w.message) for w in caught if w.category is StokesLayerWarning)
    assert line.endswith(
        f"mount 'mount' from t = {rec.first_times['stokes_layer']:.4g} s: Stokes-layer "
        f"Reynolds {rec.stokes_reynolds:.4g} > 500 (the Stokes layer of the flow's dominant "
        f"frequency {rec.frequency:.3g} Hz over t = 0-{T[-1]:.4g} s)"
    )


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
    assert dict(res.mounts) == {"mount": mount}  # the builder's record
    with limits_expected():  # the quasi-steady track is off at the flow's frequency
        passed = res.validity()
    assert passed == {k: ["mount"] if k == "womersley" else [] for k in passed}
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


T2 = np.arange(0.0, 2.0, 1e-3)


def test_closed_track_linear_quarter_car_judges_its_recorded_mount(mount):
    # the builder records its mount: the same numbers as with mounts= given, and the
    # closed forms of the simulated chamber states
    qc = _quarter_car(mount, track="small_amplitude")
    z = road.road_inputs(road.Bump(0.02, 0.5), T2, road.PAPER_SPEED)
    res = vehicle.simulate_linear(qc, T2, road=z)
    given = vehicle.simulate_linear(qc, T2, road=z, mounts={"mount": mount})
    assert dict(res.mounts) == {"mount": mount}
    (rec,) = res.track_flow().values()
    want = given.track_flow()["mount"]
    assert dataclasses.replace(rec, first_times={}) == dataclasses.replace(want, first_times={})
    np.testing.assert_array_equal([*rec.first_times.values()], [*want.first_times.values()])
    x_c, v_c = _chamber(res)
    ratio = mount.chamber_area / mount.track_area
    peak_re = ratio * np.max(np.abs(v_c)) * mount.track_diameter / mount.viscosity
    assert rec.reynolds == pytest.approx(peak_re) and rec.reynolds > 4e4
    assert rec.stroke_ratio == pytest.approx(ratio * np.ptp(x_c) / mount.track_length)
    assert rec.stroke_ratio > 6
    p_min = mount.static_pressure + np.min(res.outputs["p_chamber"])
    assert rec.min_pressure == pytest.approx(p_min) and p_min < mount.vapour_pressure
    passed, caught = _model_warnings(res.validity)
    assert passed == {
        "womersley": ["mount"],
        "transition": [],
        "stokes_layer": [],
        "stroke": ["mount"],
        "cavitation": ["mount"],
    }
    # the linear simulation warns of nothing itself: validity() reports its cavitation once
    want = [QuasiSteadyTrackWarning, FluidStrokeWarning, CavitationWarning]
    assert sorted((w.category for w in caught), key=str) == sorted(want, key=str)


def _half_car(mount, track):
    hc = vehicle.default_half_car()
    return vehicle.half_car(hc, vehicle.default_half_car_engine(), mount, track=track)


@pytest.mark.parametrize("track", ["small_amplitude", "open"])
def test_every_builder_records_its_mounts(mount, track):
    rubber = presets.yim2002_rubber_mount()
    pt = presets.yim2002_powertrain()
    names = vehicle.mount_names(3)
    assert _quarter_car(mount, track).params["mounts"] == {"mount": mount}
    assert _half_car(mount, track).params["mounts"] == dict.fromkeys(names, mount)
    mixed = vehicle.half_car(
        vehicle.default_half_car(), vehicle.default_half_car_engine(), [mount, rubber, mount]
    )
    assert mixed.params["mounts"] == dict(zip(names, [mount, rubber, mount], strict=True))
    want = {m.name: m.stiffness for m in pt.mounts}
    assert vehicle.half_car(vehicle.default_half_car(), pt, track=track).params["mounts"] == want
    fv = vehicle.full_vehicle(vehicle.default_full_vehicle(), pt, track=track)
    assert fv.params["mounts"] == want
    classic = vehicle.full_vehicle(vehicle.default_full_vehicle(), None)
    assert classic.params["mounts"] == {}
    assert vehicle.quarter_car(300.0, 40.0, 24e3, 1800.0, 200e3).params["mounts"] == {}


def test_a_closed_half_car_judges_each_of_its_mounts(mount):
    hc = _half_car(mount, "small_amplitude")
    z = _bump(0.005)["z_road"]
    res = vehicle.simulate_linear(hc, T, road={"z_road_front": z})
    flow = res.track_flow()
    assert list(flow) == vehicle.mount_names(3)
    ratio = mount.chamber_area / mount.track_area
    for name, rec in flow.items():
        x_c, _ = _chamber(res, name)
        assert rec.stroke_ratio == pytest.approx(ratio * np.ptp(x_c) / mount.track_length)


def test_chamber_states_of_an_unrecorded_mount_are_an_error(mount):
    # the engine on its mount records its mount too; a system that has lost the record is
    # refused, naming the block
    eng = presets.yim2002_engine()
    sys = vehicle.engine_on_mount(eng, mount)
    assert sys.params["mounts"] == {"mount": mount}
    drive = vehicle.EngineDrive(eng, 1500.0)
    found = vehicle.simulate_linear(sys, T, engine=drive)
    given = vehicle.simulate_linear(sys, T, engine=drive, mounts={"mount": mount})
    assert list(given.track_flow()) == list(found.track_flow()) == ["mount"]
    assert given.track_flow()["mount"] == found.track_flow()["mount"]
    bare = ct.ss(sys.A, sys.B, sys.C, sys.D, inputs=sys.input_labels, outputs=sys.output_labels,
                 states=sys.state_labels, name="engine_on_mount")  # fmt: skip
    res = vehicle.simulate_linear(bare, T, engine=drive)
    unrecorded = r"'engine_on_mount' has the chamber states .*\['mount'\]"
    for judge in (res.track_flow, res.validity):
        with pytest.raises(ValueError, match=unrecorded):
            judge()
    # mounts given for part of a half car's blocks: the others are named
    hc = _half_car(mount, "small_amplitude")
    res = vehicle.simulate_linear(hc, T[:100], mounts={"mount1": mount})
    with pytest.raises(ValueError, match=r"block\(s\) \['mount2', 'mount3'\]"):
        res.track_flow()


def test_one_cavitation_warning_per_run(big_bump_run):
    res, caught = big_bump_run
    # the simulation warns of its cavitation, with the line validity() would give ...
    (warned,) = caught
    assert warned.category is CavitationWarning and res.cavitation_warned == ("mount",)
    rec = res.track_flow()["mount"]
    assert str(warned.message).endswith(rec.describe("cavitation"))
    assert "nonlinear simulation of 'quarter_car'" in str(warned.message)
    p = res.mounts["mount"].static_pressure + np.asarray(res.outputs["p_chamber"])
    t_cav = res.time[p < res.mounts["mount"].vapour_pressure][0]
    assert f"mount 'mount' from t = {t_cav:.4g} s: minimum pressure" in str(warned.message)
    # ... and validity() lists it but does not warn of it again, call after call
    for _ in range(2):
        passed, again = _model_warnings(res.validity)
        assert passed["cavitation"] == ["mount"]
        assert CavitationWarning not in [w.category for w in again]


def test_nonlinear_simulation_of_a_closed_track_judges_its_recorded_mount(mount):
    # no channel to close: the compiled integration of the linear system, against
    # python-control's, and its cavitation warned of once
    qc = _quarter_car(mount, track="small_amplitude")
    z = _bump(0.02)
    res, caught = _model_warnings(lambda: vehicle.simulate_nonlinear(qc, T, road=z))
    assert dict(res.mounts) == {"mount": mount} and res.cavitation_warned == ("mount",)
    assert [w.category for w in caught] == [CavitationWarning]
    with limits_expected():
        lin = vehicle.simulate_linear(qc, T, road=z).track_flow()["mount"]
    rec = res.track_flow()["mount"]
    assert rec.stroke_ratio == pytest.approx(lin.stroke_ratio, rel=1e-4)
    assert rec.reynolds == pytest.approx(lin.reynolds, rel=1e-4)
