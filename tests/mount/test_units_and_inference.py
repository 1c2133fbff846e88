"""Conveniences that keep units and wiring from going wrong: an amplitude that looks like mm
warns, and the nonlinear time simulation finds the mounts its vehicle was built with."""

import numpy as np
import pytest

import mountctl
from mountctl import vehicle


def test_an_amplitude_in_mm_warns_naming_the_argument(mount):
    with pytest.warns(UserWarning, match=r"amplitude = 1\.0 m is over 20 mm.*looks like mm"):
        mountctl.dynamic_stiffness(mount, [10.0], 1.0)


def test_simulate_nonlinear_finds_the_mounts_of_the_vehicle(mount, engine):
    qc = vehicle.quarter_car(300.0, 40.0, 24e3, 1800.0, 200e3, engine, mount, track="open")
    assert qc.params["mounts"] == {"mount": mount}
    t = np.arange(0.0, 0.2, 1e-3)
    drive = vehicle.EngineDrive(engine, 1500.0)
    inferred = vehicle.simulate_nonlinear(qc, t, engine=drive)
    explicit = vehicle.simulate_nonlinear(qc, t, engine=drive, mounts={"mount": mount})
    np.testing.assert_array_equal(inferred.outputs["a_engine"], explicit.outputs["a_engine"])
    closed = vehicle.quarter_car(300.0, 40.0, 24e3, 1800.0, 200e3, engine, mount)
    assert closed.params["mounts"] == {"mount": mount}  # recorded whatever the track
    pt = mountctl.presets.yim2002_powertrain()
    full = vehicle.full_vehicle(vehicle.default_full_vehicle(), pt, track="open")
    assert full.params["mounts"] == {m.name: m.stiffness for m in pt.mounts}
