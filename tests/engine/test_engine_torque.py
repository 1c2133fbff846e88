"""The engine's torques about the crank axis, checked against oracles built in the tests.

* the second-order inertia torque's closed form against the slider-crank's kinetic energy and
  angular momentum, sampled from the linkage's geometry and differentiated spectrally here;
* the firing torque: its mean against IMEP V_d / (4 pi) with the indicated work integrated
  over the cylinder volume here, its second order against the four cylinders' gas torques
  summed here;
* the powertrain's roll on linear mounts against a modal solution (eigenvectors of M^-1 K,
  M and K assembled here from the layout geometry, modal superposition);
* the half car and the full vehicle built on the same powertrain: the same mounts (positions,
  stiffnesses) in both, seen through their static responses;
* the torque in the time simulation against the frequency response.
"""

import math

import numpy as np
import pytest

from mountctl import vehicle
from mountctl.engine import (
    FiringTorque,
    inertia_torque_coefficient,
)
from mountctl.engine.presets import yim2002_crank_train, yim2002_engine
from mountctl.powertrain import (
    DEFAULT_LAYOUT,
    Mount,
    Powertrain,
    engine_excitation,
    order_response,
    yim2002_inertia,
    yim2002_powertrain,
)

N = 2048
THETA = 2 * np.pi * np.arange(N) / N


def _d(y, period=2 * np.pi):
    """Spectral derivative of samples of a smooth periodic function over ``period``."""
    k = np.fft.fftfreq(y.size, d=period / y.size) * 2 * np.pi
    return np.real(np.fft.ifft(1j * k * np.fft.fft(y)))


def _inertia_torque_by_energy(e):
    """Torque on the block per omega^2, (1/omega) dE/dt - dH/dt, from the linkage's geometry."""
    r, length = e.crank_radius, e.rod_length
    big = e.rod_cg_big_end
    total = np.zeros(N)
    for throw in (0.0, np.pi, np.pi, 0.0):
        th = THETA + throw
        crank = np.array([r * np.cos(th), r * np.sin(th)])  # u along the cylinder, s lateral
        pin = np.array([r * np.cos(th) + np.sqrt(length**2 - (r * np.sin(th)) ** 2), 0 * th])
        cg = crank + big / length * (pin - crank)
        beta = np.arctan2(pin[1] - crank[1], pin[0] - crank[0])  # the rod's angle about n
        vel = {"pin": _d(pin[0]), "cgx": _d(cg[0]), "cgy": _d(cg[1]), "beta": _d(beta)}
        energy = 0.5 * (
            e.piston_mass * vel["pin"] ** 2
            + e.rod_mass * (vel["cgx"] ** 2 + vel["cgy"] ** 2)
            + e.rod_inertia * vel["beta"] ** 2
        )  # per omega^2 (d/dtheta)
        momentum = e.rod_mass * (cg[0] * vel["cgy"] - cg[1] * vel["cgx"])
        momentum += e.rod_inertia * vel["beta"]  # per omega; the piston moves through the axis
        total += _d(energy) - _d(momentum)
    return 2 * np.fft.fft(total)[2] / N  # order 2, phasor e^{2 i theta}


@pytest.mark.parametrize("engine", [yim2002_crank_train(), yim2002_engine()])
def test_inertia_torque_closed_form_against_the_linkage(engine):
    numeric = _inertia_torque_by_energy(engine)
    closed = inertia_torque_coefficient(engine)
    assert abs(closed - numeric) < 1e-10 * abs(numeric)


def test_inertia_torque_values_of_tables_3_and_4():
    # Table 4's crank train with the rod: 0.00696 omega^2 N m
    assert abs(inertia_torque_coefficient(yim2002_crank_train())) == pytest.approx(
        0.00696, rel=1e-3
    )
    # Table 3's lumped M_p = 1.67 kg: 2 M_p R^2 = 0.00661 to leading order in lambda
    lumped = yim2002_engine()
    lead = 2 * lumped.reciprocating_mass * lumped.crank_radius**2
    assert lead == pytest.approx(0.00661, rel=1e-3)
    assert abs(inertia_torque_coefficient(lumped)) == pytest.approx(lead, rel=1e-3)


def _pressure_curve(e, vd):
    """A smooth cylinder pressure over 4 pi (compression, a burn after TDC), and V(theta)."""
    th = 4 * np.pi * np.arange(2 * N) / (2 * N) - np.pi
    r, length = e.crank_radius, e.rod_length
    area = vd / (4 * 2 * r)
    x = r * np.cos(th) + np.sqrt(length**2 - (r * np.sin(th)) ** 2)
    vol = vd / 4 / 9.0 + area * (r + length - x)
    burn = 1.2e6 * np.exp(-(((th - 0.35) / 0.3) ** 2))
    p = 0.6e5 * (vol.max() / vol) ** 1.3 + burn
    p = np.where(th > np.pi, 1.02e5, p)  # exhaust and intake strokes
    return th, p, vol, area


def test_firing_torque_mean_and_second_order_from_a_pressure_curve():
    e, vd, pc = yim2002_engine(), 2.0e-3, 1.0e5
    th, p, vol, area = _pressure_curve(e, vd)
    ft = FiringTorque.from_pressure(th, p, e, vd, crankcase_pressure=pc)
    # the indicated work, the loop integral of p dV (trapezoid over the volume)
    vv = np.append(vol, vol[0])
    pp = np.append(p, p[0])
    work = float(np.sum(0.5 * (pp[1:] + pp[:-1]) * np.diff(vv)))
    imep = work / (vd / 4)
    assert ft.imep == pytest.approx(imep, rel=1e-4)
    assert ft.mean_torque == pytest.approx(imep * vd / (4 * math.pi), rel=1e-4)
    # the four cylinders (firing every 180 deg), each p A (-dx/dtheta), summed over a cycle
    dx = -_d(vol, period=4 * np.pi) / area  # x = const - V / A
    one = (p - pc) * area * (-dx)
    m = th.size // 4
    total = sum(np.roll(one, k * m) for k in range(4))
    assert total.mean() == pytest.approx(ft.mean_torque, rel=1e-4)
    order2 = 2 * np.sum(total * np.exp(-2j * th)) / th.size
    assert abs(ft.phasor - order2) < 1e-6 * abs(order2)
    assert ft.source == "pressure curve"


def test_firing_torque_defaults_are_stated_and_validated():
    ft = FiringTorque()
    assert ft.mean_torque == pytest.approx(4.0e5 * 2.0e-3 / (4 * math.pi))
    assert ft.source == "assumed" and ft.amplitude > ft.mean_torque
    with pytest.raises(ValueError, match="imep"):
        FiringTorque(imep=-1.0)
    with pytest.raises(ValueError, match="amplitude"):
        FiringTorque(amplitude=float("nan"))


def _linear_powertrain(eta=0.1):
    """Table 4's powertrain on three numeric mounts with one loss factor (proportional)."""
    k = {"engine": (1.2e5, 0.9e5, 3.9e5), "transmission": (1.0e5, 1.1e5, 3.5e5)}
    k["rear"] = (2.0e5, 0.8e5, 2.5e5)
    mounts = [Mount(r, k[n], loss_factor=eta, name=n) for n, r in DEFAULT_LAYOUT.items()]
    pt = yim2002_powertrain("rubber")
    return Powertrain(225.0, yim2002_inertia(), mounts, crank_train=pt.crank_train), k


def test_roll_response_against_modal_superposition():
    eta = 0.1
    pt, k = _linear_powertrain(eta)
    # M and K from the geometry: point map u = x + theta x r
    mass = np.zeros((6, 6))
    mass[:3, :3] = 225.0 * np.eye(3)
    mass[3:, 3:] = yim2002_inertia()
    stiff = np.zeros((6, 6))
    for name, (x, y, z) in DEFAULT_LAYOUT.items():
        t = np.hstack([np.eye(3), -np.array([[0, -z, y], [z, 0, -x], [-y, x, 0]])])
        stiff += t.T @ np.diag(k[name]) @ t
    _, phi = np.linalg.eig(np.linalg.solve(mass, stiff))
    phi = np.real(phi)
    m_r = np.einsum("ir,ij,jr->r", phi, mass, phi)
    k_r = np.einsum("ir,ij,jr->r", phi, stiff, phi)
    rpm = np.array([150.0, 190.0, 260.0, 800.0, 1500.0])
    exc = engine_excitation(pt, firing=FiringTorque())
    res = order_response(pt, rpm, exc)
    omega = 2 * np.pi * 2 * rpm / 60.0
    for j, w in enumerate(omega):
        load = exc.load(rpm[j])[0, 0]
        q = phi @ ((phi.T @ load) / (k_r * (1 + 1j * eta) - w**2 * m_r))
        np.testing.assert_allclose(res.displacement[0, j], q, rtol=1e-9, atol=1e-15)
    # the load about the crank axis (y) is the inertia torque less the firing torque
    w = omega / 2
    want = inertia_torque_coefficient(pt.crank_train) * w**2 - FiringTorque().phasor
    np.testing.assert_allclose(res.load[0, :, 4], want, rtol=1e-12)
    # the torque rolls the powertrain: without it the roll is the force's lever arm only
    no_torque = order_response(pt, rpm, engine_excitation(pt, inertia_torque=False))
    assert np.all(np.abs(res.displacement[0, :, 4]) > 2 * np.abs(no_torque.displacement[0, :, 4]))


def _static_gains(sys, outputs, inputs):
    a, b, c, d = (np.asarray(m) for m in (sys.A, sys.B, sys.C, sys.D))
    g = d - c @ np.linalg.solve(a, b)
    return np.array(
        [
            [g[sys.output_labels.index(o), sys.input_labels.index(i)] for i in inputs]
            for o in outputs
        ]
    )


@pytest.mark.parametrize("kind", ["rubber", "hydraulic"])
def test_half_car_and_full_vehicle_share_the_mount_layout(kind):
    pt = yim2002_powertrain(kind)
    half = vehicle.half_car(vehicle.default_half_car(), pt)
    full = vehicle.full_vehicle(vehicle.default_full_vehicle(), pt)
    assert dict(half.params["mount_layout"]) == dict(full.params["mount_layout"])
    assert list(half.params["mount_layout"]) == list(DEFAULT_LAYOUT)
    names = list(DEFAULT_LAYOUT)
    outs = [f"mount_deflection_{n}" for n in names] + [f"f_mount_{n}" for n in names]
    outs += ["relative_crank_roll_engine"]
    ins = ["f_engine", "t_engine"]
    g_half, g_full = _static_gains(half, outs, ins), _static_gains(full, outs, ins)
    np.testing.assert_allclose(g_half, g_full, rtol=1e-9, atol=1e-15)
    # statically each mount carries a third of the engine force (Table 3's 75 kg of 225 kg)
    np.testing.assert_allclose(g_full[3:6, 0], 1 / 3, rtol=1e-9)
    # the vertical-only pitch-plane engine has the same fore-aft mount positions
    e = vehicle.default_half_car_engine()
    assert e.mount_positions == tuple(r[0] for r in DEFAULT_LAYOUT.values())


def test_torque_in_time_simulation_against_the_frequency_response():
    pt = yim2002_powertrain("rubber")
    sys = vehicle.half_car(vehicle.default_half_car(), pt, rubber="viscous")
    drive = vehicle.EngineDrive(yim2002_engine(), 1500.0)
    torque = vehicle.EngineTorque(pt.crank_train, FiringTorque())
    t = np.arange(0.0, 0.8 + 5e-4, 5e-4)
    res = vehicle.simulate_linear(sys, t, inputs=torque.inputs(drive, t))
    sel = t >= 0.4  # 20 cycles of the 50 Hz order
    theta = drive.omega0 * t[sel]
    y = res.outputs["crank_roll_acc_engine"][sel]
    got = 2 * np.mean(y * np.exp(-2j * theta))
    h = vehicle.frequency_response(sys, "t_engine", "crank_roll_acc_engine", [50.0]).complex[0]
    want = h * (torque.per_omega2 * drive.omega0**2 + torque.constant)
    assert abs(got - want) < 3e-3 * abs(want)


@pytest.mark.slow
def test_engine_torque_study_quick():
    import matplotlib.pyplot as plt

    from mountctl.studies.beyond_paper import engine_torque as study

    res = study.compute(quick=True)
    s = study.summary(res)
    assert all(k.startswith("beyond_paper.engine_torque.") for k in s)
    assert all(math.isfinite(v) for v in s.values())
    assert s["beyond_paper.engine_torque.inertia_torque_per_omega2_n_m_s2"] == pytest.approx(
        0.00696, rel=1e-3
    )
    # the rubber run is linear: its order-2 roll is the frequency response to force and torque
    pt = yim2002_powertrain("rubber")
    sys = vehicle.full_vehicle(vehicle.default_full_vehicle(), pt, rubber="viscous")
    drive = vehicle.EngineDrive(yim2002_engine(), res.rpm)
    f2 = 2 * res.rpm / 60.0
    out = "relative_crank_roll_engine"
    h_f = vehicle.frequency_response(sys, "f_engine", out, [f2]).complex[0]
    h_t = vehicle.frequency_response(sys, "t_engine", out, [f2]).complex[0]
    force = drive.force_coefficient * drive.omega0**2
    torque = res.torque.per_omega2 * drive.omega0**2 + res.torque.constant
    cases = {"force_only": h_f * force, "with_torque": h_f * force + h_t * torque}
    for variant, want in cases.items():
        got = res.stats[f"rubber.{variant}"].roll_order2
        assert got == pytest.approx(abs(want), rel=0.02)
    figs = study.plot(res)
    assert set(figs) == set(study.FIGURES)
    plt.close("all")
    text = "\n".join(study.report(res))
    assert all(f"]({name})" in text for name in study.FIGURES)


@pytest.mark.parametrize(
    ("fields", "unit"),
    [({"imep": 4.0}, "bar"), ({"displacement": 2.0}, "litres"), ({"phase": -96.0}, "degrees")],
)
def test_firing_torque_in_workshop_units_warns(fields, unit):
    with pytest.warns(UserWarning, match=f"looks like {unit}"):
        FiringTorque(**fields)


def test_torque_sampled_below_twenty_points_per_period_warns():
    drive = vehicle.EngineDrive(yim2002_engine(), 1500.0)  # second order at 50 Hz
    torque = vehicle.EngineTorque(yim2002_crank_train())
    torque.inputs(drive, np.arange(0.0, 0.2, 1e-3))  # 20 per period: quiet
    with pytest.warns(UserWarning, match="4 samples per period"):
        torque.inputs(drive, np.arange(0.0, 0.2, 5e-3))
