"""The time simulation's stages and their public names; the mounts shortcut of the
nonlinear solver; the builders wired from the mount wing's blocks."""

import dataclasses

import control as ct
import numpy as np
import pytest

from mountctl import road, vehicle
from mountctl.engine import drive
from mountctl.vehicle import linear_sim, nonlinear_sim, results, simulate

SIMULATE_NAMES = [
    "EngineDrive",
    "EngineTorque",
    "SimulationOptions",
    "VehicleResponseData",
    "nonlinear_iosys",
    "run_up_drive",
    "simulate_linear",
    "simulate_nonlinear",
]


@pytest.mark.parametrize("name", SIMULATE_NAMES)
def test_simulate_module_keeps_its_names(name):
    obj = getattr(simulate, name)
    assert getattr(vehicle, name) is obj
    home = {
        "EngineDrive": drive,
        "EngineTorque": drive,
        "run_up_drive": drive,
        "SimulationOptions": results,
        "VehicleResponseData": results,
        "simulate_linear": linear_sim,
        "simulate_nonlinear": nonlinear_sim,
        "nonlinear_iosys": nonlinear_sim,
    }[name]
    assert obj.__module__ == home.__name__
    assert sorted(simulate.__all__) == sorted(SIMULATE_NAMES)


@pytest.fixture
def open_half_car(mount):
    p, e = vehicle.default_half_car(), vehicle.default_half_car_engine()
    return p, vehicle.half_car(p, e, mount, track="open")


def test_one_mount_parameter_set_closes_every_open_mount(open_half_car, mount):
    p, sys = open_half_car
    t = np.arange(0.0, 0.3, 1e-3)
    z = road.road_inputs(road.Bump(0.02, 0.5), t, road.PAPER_SPEED, wheelbase=p.wheelbase)
    names = vehicle.mount_names(3)
    by_name = vehicle.simulate_nonlinear(sys, t, mounts=dict.fromkeys(names, mount), road=z)
    one = vehicle.simulate_nonlinear(sys, t, mounts=mount, road=z)
    for out in ("a_engine", "f_mount1", "v_chamber_mount3"):
        assert np.array_equal(one.outputs[out], by_name.outputs[out]), out


def test_missing_mounts_name_the_open_mounts(open_half_car):
    _, sys = open_half_car
    t = np.arange(0.0, 0.01, 1e-3)
    vehicle.simulate_nonlinear(sys, t)  # the half car recorded its mounts
    bare = ct.ss(sys.A, sys.B, sys.C, sys.D, inputs=sys.input_labels, outputs=sys.output_labels)
    with pytest.raises(ValueError, match=r"open mounts \['mount1', 'mount2', 'mount3'\]"):
        vehicle.simulate_nonlinear(bare, t)
    with pytest.raises(ValueError, match="must map mount names"):
        vehicle.simulate_nonlinear(sys, t, mounts=["mount1"])


def test_a_closed_system_needs_no_mounts(rubber, engine):
    # without open channels the CasADi integration is the linear simulation
    qc = dataclasses.asdict(vehicle.default_quarter_car())
    sys = vehicle.quarter_car(**qc, engine=engine, mount=rubber)
    t = np.arange(0.0, 1.0, 1e-3)
    z = road.road_inputs(road.Bump(0.02, 0.5), t, road.PAPER_SPEED)
    opts = vehicle.SimulationOptions(reltol=1e-9, abstol=1e-12)
    nl = vehicle.simulate_nonlinear(sys, t, road=z, options=opts)
    lin = vehicle.simulate_linear(sys, t, road=z, input_refine=16)
    assert np.max(np.abs(nl.outputs["a_body"] - lin.outputs["a_body"])) < 1e-3 * lin.peak("a_body")


def test_builders_use_the_mount_wing_blocks(mount, rubber, engine):
    qc = dataclasses.asdict(vehicle.default_quarter_car())
    sys = vehicle.quarter_car(**qc, engine=engine.mass, mount=rubber, track="open")
    assert "f_track_mount" not in sys.input_labels  # a rubber mount has no channels
    with pytest.raises(ValueError, match="positive mass"):
        vehicle.quarter_car(**qc, engine=-1.0, mount=mount)
    with pytest.raises(ValueError, match=r"mount\[1\] must be a HydraulicMount or RubberMount"):
        vehicle.half_car(
            vehicle.default_half_car(), vehicle.default_half_car_engine(), [mount, "soft", mount]
        )
