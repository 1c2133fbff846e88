"""Active mounts in the full vehicle: the order's steady state, the feedforward, the road."""

from __future__ import annotations

import math
import warnings

import control as ct
import numpy as np
import pytest

from mountctl import road
from mountctl.active.presets import assumed_voice_coil
from mountctl.active.results import ActuatorLimitWarning
from mountctl.active.vehicle import (
    active_vehicle,
    order_response,
    road_response,
)
from mountctl.powertrain import yim2002_powertrain
from mountctl.presets import yim2002_engine
from mountctl.vehicle import EngineDrive, default_full_vehicle, full_vehicle, simulate_linear
from mountctl.vehicle.comfort import weighting_magnitude
from mountctl.vehicle.runup import linear_steady_state

MOUNTS = ("engine", "transmission", "rear")


def _feedback():
    wc = 2 * math.pi * 30.0
    return ct.ss(ct.tf([-0.02 * wc], [1, wc]))


def _evaluate(sys, out, inp, f):
    """C (i w I - A)^-1 B + D from the matrices, by a dense solve."""
    s = sys[out, inp]
    a, b, c, d = (np.asarray(m, dtype=complex) for m in (s.A, s.B, s.C, s.D))
    w = 2j * math.pi * f
    return (c @ np.linalg.solve(w * np.eye(a.shape[0]) - a, b) + d).item()


def test_single_mount_feedforward_is_minus_p_over_s():
    veh, pt = default_full_vehicle(), yim2002_powertrain()
    sys = active_vehicle(veh, pt, assumed_voice_coil(), mounts=["engine"], rubber="viscous")
    engine = yim2002_engine()
    rpm = np.array([900.0, 2400.0])
    res = order_response(sys, rpm, engine)
    force = EngineDrive(engine, 0.0).force_coefficient * (2 * math.pi * rpm / 60) ** 2
    for k, f in enumerate(2 * rpm / 60):
        p = _evaluate(sys, "a_body_mount_engine", "f_engine", f)
        s = _evaluate(sys, "a_body_mount_engine", "u_ff_engine", f)
        w = -p / s  # V per N, the closed form
        assert res.drive[k, 0] == pytest.approx(w * force[k], rel=1e-9)
        assert abs(res.outputs["a_body_mount_engine"][k]) < 1e-9 * abs(p * force[k])


def test_passive_order_matches_the_vehicle_steady_state():
    veh, pt, engine = default_full_vehicle(), yim2002_powertrain(), yim2002_engine()
    sys = full_vehicle(veh, pt, rubber="viscous")
    rpm = [800.0, 1500.0, 3000.0]
    res = order_response(sys, rpm, engine)
    ref = linear_steady_state(sys, engine, rpm, "a_body")
    np.testing.assert_allclose(res.amplitude("a_body"), ref, rtol=1e-10)


def test_closed_loop_order_steady_state_matches_a_time_simulation():
    veh, pt, engine = default_full_vehicle(), yim2002_powertrain(), yim2002_engine()
    act = assumed_voice_coil()
    sys = active_vehicle(veh, pt, act, _feedback(), rubber="viscous")
    rpm = 1500.0
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ActuatorLimitWarning)
        res = order_response(sys, [rpm], engine, actuator=act)
    f = 2 * rpm / 60
    force = EngineDrive(engine, 0.0).force_coefficient * (2 * math.pi * rpm / 60) ** 2
    outs = [*(f"a_body_mount_{m}" for m in MOUNTS), "a_body", "u_act_engine"]
    ins = ["f_engine", *(f"u_ff_{m}" for m in MOUNTS)]
    dt = 1.0 / (f * 80)
    t = np.arange(0.0, 8.0, dt)
    z = np.exp(2j * math.pi * f * t)
    u = np.vstack([force * z.real, *[(res.drive[0, j] * z).real for j in range(3)]])
    y = ct.forced_response(sys[outs, ins], t, u).outputs
    last = t >= t[-1] - 20 / f  # twenty periods of the settled response
    ph = 2 * (y[:, last] * np.conj(z[last])).mean(axis=1)
    passive = np.abs(res.outputs["a_body"][0])
    for i, o in enumerate(outs):
        scale = abs(res.outputs[o][0]) if o.startswith("u_act") else passive
        assert abs(ph[i] - res.outputs[o][0]) < 2e-3 * max(scale, 1e-12), o
    drive = order_response(sys, [rpm], engine, feedforward=False)
    assert np.abs(drive.outputs["a_body_mount_engine"][0]) > 10 * abs(ph[0])


def test_comfort_figure_of_the_passive_vehicle_matches_the_time_simulation():
    veh, pt, engine = default_full_vehicle(), yim2002_powertrain(), yim2002_engine()
    sys = full_vehicle(veh, pt)
    dt, rpm = 1e-3, 1500.0
    t = np.arange(0.0, 24.0 + dt / 2, dt)
    left, right = road.paper_rough_road(200.0), road.paper_rough_road(200.0, seed=2003)
    z = road.road_inputs(left, t, road.PAPER_SPEED, wheelbase=veh.wheelbase, right=right)
    sim = simulate_linear(sys, t, road=z, engine=EngineDrive(engine, rpm))
    wk_time = sim.weighted_rms("a_body", "Wk", transient=2.0)
    rd = road_response(sys, ())
    o = order_response(sys, [rpm], engine)
    line = abs(o.outputs["a_body"][0]) * weighting_magnitude("Wk", 50.0)[0]
    wk_freq = math.sqrt(rd.body_wk**2 + 0.5 * line**2)
    assert wk_freq == pytest.approx(wk_time, rel=0.01)


def test_limits_are_reported_by_speed_and_warned():
    veh, pt, engine = default_full_vehicle(), yim2002_powertrain(), yim2002_engine()
    act = assumed_voice_coil()
    sys = active_vehicle(veh, pt, act, rubber="viscous")
    with pytest.warns(ActuatorLimitWarning, match=r"voltage \(drive voltage, V\) from"):
        res = order_response(sys, [800.0, 3000.0], engine, actuator=act)
    assert res.saturated.tolist() == [False, True]
    assert np.abs(res.drive[1]).max() == pytest.approx(act.max_voltage)
    assert res.limits["voltage"].tolist() == [False, True]


def test_bad_input_is_named():
    veh, pt = default_full_vehicle(), yim2002_powertrain()
    with pytest.raises(ValueError, match="measurement"):
        active_vehicle(veh, pt, assumed_voice_coil(), measurement="x")
    with pytest.raises(ValueError, match="mounts must name"):
        active_vehicle(veh, pt, assumed_voice_coil(), mounts=["front"])
    with pytest.raises(ValueError, match="actuators: no mount"):
        full_vehicle(veh, pt, actuators={"front": assumed_voice_coil()})
