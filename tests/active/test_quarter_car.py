"""The active mount in the quarter car: the actuator switched off is the vehicle's own quarter
car with the piston as a plate; cancelling the mount's force cancels the body's order."""

from __future__ import annotations

import dataclasses

import control as ct
import numpy as np

from mountctl import vehicle
from mountctl.active import assumed_voice_coil
from mountctl.active.quarter_car import active_quarter_car, body_order_response
from mountctl.mount.params import Decoupler
from mountctl.mount.presets import yim2002_mount
from mountctl.presets import yim2002_engine
from mountctl.vehicle.params import default_quarter_car

QP = default_quarter_car()
ENGINE = yim2002_engine()
MOUNT = yim2002_mount()
ACT = assumed_voice_coil()


def test_actuator_without_force_is_the_vehicle_quarter_car_with_a_plate():
    act = dataclasses.replace(ACT, force_constant=0.0)
    plate = Decoupler(area=act.area, gap=1e-3, mass=act.mass, stiffness=act.stiffness,
                      damping=act.damping, cage_stiffness=1e6, smoothing=1e-5)  # fmt: skip
    ref = vehicle.quarter_car(**dataclasses.asdict(QP), engine=ENGINE.mass, track="open",
                              mount=dataclasses.replace(MOUNT, decoupler=plate))  # fmt: skip
    got = active_quarter_car(QP, ENGINE.mass, MOUNT, act, track="open")
    w = 2 * np.pi * np.logspace(0, 2.5, 80)
    for out in ("a_body", "f_mount", "z_engine"):
        for inp in ("f_engine", "z_road"):
            a = ct.frequency_response(got[out, inp], w).complex.ravel()
            b = ct.frequency_response(ref[out, inp], w).complex.ravel()
            assert np.max(np.abs(a - b)) <= 1e-10 * np.max(np.abs(b))


def test_cancelling_the_mount_force_cancels_the_body_order():
    qc = active_quarter_car(QP, ENGINE.mass, MOUNT, ACT)
    rpm = np.linspace(800.0, 6000.0, 30)
    force = 0.2 * ENGINE.shaking_force_amplitude(rpm)
    free = body_order_response(qc, rpm, force, np.inf)
    assert np.all(free.active < 1e-9 * free.off)
    # clipped along the optimal phasor: the body sees (1 - u_max / |W F|) of the passive order
    res = body_order_response(qc, rpm, force, 10.0)
    clip = np.minimum(1.0, 10.0 / res.voltage)
    np.testing.assert_allclose(res.active, res.off * (1 - clip), rtol=1e-6, atol=1e-12)
    assert np.any(clip < 1) and np.any(clip == 1)
