"""The actuators against independent oracles: the passive limit, the energy balance, closed
forms at zero and infinite frequency, and the two evaluators of the one mount model."""

from __future__ import annotations

import dataclasses

import control as ct
import numpy as np
import pytest
from scipy.integrate import solve_ivp

from mountctl.active import (
    active_hydraulic_mount,
    assumed_current_driven_voice_coil,
    assumed_inertial_actuator,
    assumed_voice_coil,
    inertial_actuator,
    with_power,
)
from mountctl.mount import hydraulic_mount
from mountctl.mount.params import Decoupler
from mountctl.mount.presets import assumed_decoupler, yim2002_mount
from mountctl.mount.two_port import MountNumbers, hysteretic, two_port

MOUNT = yim2002_mount()
ACT = assumed_voice_coil()
OMEGA = 2 * np.pi * np.logspace(0, 3, 60)


def _fr(sys, out, inp, omega=OMEGA):
    return ct.frequency_response(sys[out, inp], omega).complex.ravel()


def test_zero_force_constant_is_the_passive_mount_with_the_piston_as_a_plate():
    """K_f = 0: the ports equal a passive mount whose plate is the piston (A_a, m_a, k_a, c_a),
    built by the decoupler's own code, and the drive reaches no port."""
    act = dataclasses.replace(ACT, force_constant=0.0)
    plate = Decoupler(
        area=act.area, gap=1e-3, mass=act.mass, stiffness=act.stiffness, damping=act.damping,
        cage_stiffness=1e6, smoothing=1e-5,
    )  # fmt: skip
    passive = hydraulic_mount(
        dataclasses.replace(MOUNT, decoupler=plate), track="open", rubber="prony", base="fixed"
    )
    active = active_hydraulic_mount(MOUNT, act, track="open", rubber="prony", base="fixed")
    for out in ("f_base", "p_chamber", "v_chamber"):
        for inp in ("x_top", "v_top", "f_track"):
            ref, got = _fr(passive, out, inp), _fr(active, out, inp)
            assert np.max(np.abs(got - ref)) <= 1e-12 * np.max(np.abs(ref))
        assert np.max(np.abs(_fr(active, out, "u_act"))) == 0.0
    # without an actuator the block is the passive one, unchanged
    assert hydraulic_mount(MOUNT).input_labels == ["x_top", "v_top", "x_base", "v_base"]


def test_energy_balance_over_a_time_integration():
    """int u i dt = coil loss + suspension and track losses + the stored energy's change,
    with the energies written from the physics (elastic rubber, linear track, top fixed)."""
    c_t = 300.0  # N s/m, chamber coordinates
    sys = active_hydraulic_mount(MOUNT, ACT, track=c_t, rubber="elastic", base="fixed")
    a, b = np.asarray(sys.A), np.asarray(sys.B)
    st = list(sys.state_labels)
    iu = list(sys.input_labels).index("u_act")

    def volts(t):
        return 6.0 * np.sin(2 * np.pi * 80.0 * t) + 1.5 * (1 + np.tanh((t - 0.02) / 2e-3))

    def rhs(t, x):
        return a @ x + b[:, iu] * volts(t)

    t = np.linspace(0.0, 0.1, 20001)
    sol = solve_ivp(rhs, (0, t[-1]), np.zeros(len(st)), t_eval=t, rtol=1e-11, atol=1e-14,
                    method="LSODA")  # fmt: skip
    x = dict(zip(st, sol.y, strict=True))
    i, xa, va, xc, vc = x["i_act"], x["x_act"], x["v_act"], x["x_chamber"], x["v_chamber"]
    lam = ACT.area / MOUNT.chamber_area
    stored = (
        0.5 * ACT.inductance * i**2 + 0.5 * ACT.mass * va**2 + 0.5 * ACT.stiffness * xa**2
        + 0.5 * MOUNT.equivalent_fluid_mass * vc**2 + 0.5 * MOUNT.k_bulge * (xc + lam * xa) ** 2
    )  # fmt: skip
    loss = ACT.resistance * i**2 + ACT.damping * va**2 + c_t * vc**2
    p_in = volts(t) * i
    integ = lambda y: np.trapezoid(y, t)  # noqa: E731
    e_in = integ(p_in)
    balance = e_in - (integ(loss) + stored[-1] - stored[0])
    assert e_in > 0.1  # J: a test with energy in it
    assert abs(balance) < 1e-6 * e_in
    # mechanical work of the coil = K_f i v_a, the rest of the input is coil loss + magnetic
    mech = integ(ACT.force_constant * i * va)
    coil = integ(ACT.resistance * i**2) + 0.5 * ACT.inductance * i[-1] ** 2
    assert abs(e_in - coil - mech) < 1e-6 * e_in


def test_static_and_high_frequency_gains_in_closed_form():
    k_f, r, k_a, m_a = ACT.force_constant, ACT.resistance, ACT.stiffness, ACT.mass
    lam = ACT.area / MOUNT.chamber_area
    volt = active_hydraulic_mount(MOUNT, ACT, rubber="elastic", base="fixed")
    g0 = ct.dcgain(volt[["i_act", "x_act", "f_base", "x_chamber"], "u_act"]).ravel()
    np.testing.assert_allclose(g0[:2], [1 / r, k_f / (r * k_a)], rtol=1e-12)
    assert abs(g0[2]) < 1e-12 and np.isclose(g0[3], -lam * k_f / (r * k_a), rtol=1e-12)
    cur = active_hydraulic_mount(MOUNT, assumed_current_driven_voice_coil(), rubber="elastic",
                                 base="fixed")  # fmt: skip
    assert "i_act" in cur.input_labels and "i_act" not in cur.output_labels
    w = 2 * np.pi * 1e5
    # far above every resonance the piston is mass-controlled and the fluid stands still:
    # f_base = lambda K_b K_f i / (m_a omega^2); with the coil, i = u / (i omega L)
    hf = w**2 * cur(1j * w)[cur.output_labels.index("f_base"), cur.input_labels.index("i_act")]
    assert np.isclose(hf, lam * MOUNT.k_bulge * k_f / m_a, rtol=1e-3)  # c_a / (m_a w) = 3e-4
    w = 2 * np.pi * 1e6  # R / (omega L) = 3e-4
    hv = (1j * w) ** 3 * volt(1j * w)[1, volt.input_labels.index("u_act")]
    assert np.isclose(hv, -lam * MOUNT.k_bulge * k_f / (m_a * ACT.inductance), rtol=1e-3)


@pytest.mark.parametrize("decoupler", [None, assumed_decoupler()])
def test_phasor_evaluator_equals_the_block(decoupler):
    """The one model's two evaluators: the phasor solve (Gaussian elimination over the piston,
    the coil and the plate) and the block's matrices."""
    mount = dataclasses.replace(MOUNT, decoupler=decoupler)
    sys = active_hydraulic_mount(mount, ACT, track="open", rubber="elastic", base="fixed")
    num = MountNumbers.of(mount, None if decoupler is None else 0.0, ACT)
    res = two_port(num, OMEGA, rubber=hysteretic(0.0), inputs=["x_top", "u_act", "f_track"])
    for out in ("f_base", "x_act", "i_act", "x_chamber"):
        for inp in ("u_act", "f_track"):
            ref = _fr(sys, out, inp)
            got = getattr(res, out)[inp]
            assert np.max(np.abs(got - ref)) <= 1e-9 * np.max(np.abs(ref))
    if decoupler is None:  # x_top needs v_top in the block: i omega X
        ref = _fr(sys, "f_base", "x_top") + 1j * OMEGA * _fr(sys, "f_base", "v_top")
        np.testing.assert_allclose(res.f_base["x_top"], ref, rtol=1e-9)


def test_inertial_actuator_limits():
    a = assumed_inertial_actuator()
    sys = inertial_actuator(a)
    fb, ia = sys.output_labels.index("f_body"), sys.output_labels.index("i_act")
    g0 = ct.dcgain(sys)
    assert abs(g0[fb, 2]) < 1e-12  # the spring carries the coil's static force
    np.testing.assert_allclose(g0[ia, 2], 1 / a.resistance, rtol=1e-12)
    w = 2 * np.pi * 2e3
    g = sys(1j * w)
    assert np.isclose(g[fb, 2] / g[ia, 2], -a.force_constant, rtol=1e-3)
    # a body driven with the mass locked in place: f_body = -k_p x_body statically
    assert np.isclose(g0[fb, 0], 0.0, atol=1e-9)  # the mass follows the body statically
    cur = inertial_actuator(dataclasses.replace(a, inductance=None))
    assert cur.input_labels == ["x_body", "v_body", "i_act"]
    assert np.isclose(cur(1j * w)[0, 2], -a.force_constant, rtol=1e-3)


def test_power_output_is_u_times_i():
    sys = with_power(active_hydraulic_mount(MOUNT, ACT, base="fixed"))
    t = np.linspace(0, 0.05, 2001)
    u = np.zeros((3, t.size))
    u[2] = 5.0 * np.sin(2 * np.pi * 60 * t)
    res = ct.input_output_response(sys, t, u)
    p = res.outputs[list(sys.output_labels).index("p_elec")]
    i = res.outputs[list(sys.output_labels).index("i_act")]
    np.testing.assert_allclose(p, u[2] * i, rtol=1e-12, atol=1e-15)
    with pytest.raises(ValueError, match="u_act"):
        with_power(hydraulic_mount(MOUNT))


def test_bad_actuator_parameters_name_the_field():
    with pytest.raises(ValueError, match="resistance"):
        dataclasses.replace(ACT, resistance=-1.0)
    with pytest.raises(ValueError, match="VoiceCoil"):
        active_hydraulic_mount(MOUNT, assumed_inertial_actuator())


def test_inertial_actuator_on_a_body_in_a_loop():
    """A current-driven proof mass on a sprung body with velocity feedback i = g v_body,
    joined by ct.interconnect: the closed-loop poles equal those of the matrices written by
    hand from m_b a_b = -k_b x_b + f_body, m_p a_p = -k_p s - c_p s' + K_f i."""
    a = dataclasses.replace(assumed_inertial_actuator(), inductance=None)
    m_b, k_b, g = 50.0, 2e5, 20.0  # kg, N/m, A per m/s
    body = ct.ss([[0, 1], [-k_b / m_b, 0]], [[0], [1 / m_b]], [[1, 0], [0, 1]], 0,
                 inputs=["f"], outputs=["x", "v"], name="body")  # fmt: skip
    act = inertial_actuator(a, name="act")
    fb = ct.ss([], [], [], [[g]], inputs=["v"], outputs=["i"], name="fb")
    loop = ct.interconnect(
        [body, act, fb],
        connections=[["act.x_body", "body.x"], ["act.v_body", "body.v"], ["body.f", "act.f_body"],
                     ["fb.v", "body.v"], ["act.i_act", "fb.i"]],
        inplist=["body.f"], inputs=["f_ext"], outlist=["body.x"], outputs=["x"],
        check_unused=False,
    )  # fmt: skip
    k, c, m, kf = a.stiffness, a.damping, a.mass, a.force_constant
    # states x_b, v_b, x_p, v_p; i = g v_b
    hand = np.array([
        [0, 1, 0, 0],
        [-(k_b + k) / m_b, (-c - kf * g) / m_b, k / m_b, c / m_b],
        [0, 0, 0, 1],
        [k / m, (c + kf * g) / m, -k / m, -c / m],
    ])  # fmt: skip
    got = np.sort_complex(np.linalg.eigvals(np.asarray(loop.A)))
    np.testing.assert_allclose(got, np.sort_complex(np.linalg.eigvals(hand)), rtol=1e-10)


def test_a_piston_larger_than_the_chamber_is_refused_naming_both_areas():
    mount = yim2002_mount()
    big = dataclasses.replace(assumed_voice_coil(), area=1.01 * mount.chamber_area)
    with pytest.raises(ValueError, match=r"actuator.area .* chamber_area A_c"):
        active_hydraulic_mount(mount, big)


def test_drive_signal_and_rail_follow_the_amplifier():
    """Voltage-driven coils take u_act up to max_voltage; current-driven ones i_act up to
    max_current, the last input of the mount's block (the block's own wiring)."""
    for act in (ACT, assumed_current_driven_voice_coil()):
        block = active_hydraulic_mount(MOUNT, act, base="fixed")
        volt = act.inductance is not None
        assert act.drive_input == ("u_act" if volt else "i_act") == block.input_labels[-1]
        assert act.drive_limit == (act.max_voltage if volt else act.max_current)
    inertial = assumed_inertial_actuator()
    for a in (inertial, dataclasses.replace(inertial, inductance=None)):
        assert a.drive_input == inertial_actuator(a).input_labels[-1]
