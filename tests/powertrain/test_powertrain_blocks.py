"""LTI blocks of the powertrain: poles, static gains, frequency responses, channels."""

import dataclasses
import math

import control as ct
import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import mountctl
from mountctl.mount.channels import nonlinear_channels
from mountctl.powertrain import (
    Mount,
    Powertrain,
    engine_excitation,
    modes,
    mount_block_3d,
    order_response,
    powertrain_block,
    powertrain_channels,
    rigid_body_block,
    yim2002_inertia,
    yim2002_powertrain,
)

TWO_PI = 2 * math.pi


def _general_powertrain(loss=0.0):
    rots = Rotation.random(4, random_state=11).as_matrix()
    pos = [(0.3, -0.35, 0.2), (0.25, 0.4, 0.15), (-0.3, 0.05, -0.1), (-0.1, -0.2, -0.15)]
    ks = [(1.2e5, 0.8e5, 2.5e5), (1e5, 1e5, 3e5), (2e5, 0.6e5, 1.5e5), (0.5e5, 0.7e5, 0.9e5)]
    mounts = [
        Mount(p, k, orientation=r, loss_factor=loss) for p, k, r in zip(pos, ks, rots, strict=True)
    ]
    return Powertrain(mass=190.0, inertia=yim2002_inertia(), mounts=mounts)


def _cg_gain(sys, s):
    g = sys(s)
    rows = [sys.output_labels.index(c) for c in ("x", "y", "z", "rx", "ry", "rz")]
    cols = [sys.input_labels.index(c) for c in ("fx", "fy", "fz", "mx", "my", "mz")]
    return g[np.ix_(rows, cols)]


def test_undamped_block_poles_are_the_modal_frequencies():
    for pt in (_general_powertrain(), yim2002_powertrain(
        dataclasses.replace(mountctl.presets.yim2002_rubber_mount(), eta_rubber=0.0,
                            eta_horizontal=0.0))):  # fmt: skip
        sys = powertrain_block(pt, rubber="elastic")
        poles = ct.poles(sys)
        assert sys.nstates == 12
        assert np.abs(poles.real).max() < 1e-9 * np.abs(poles).max()
        w = np.sort(np.abs(poles.imag))[::2] / TWO_PI
        np.testing.assert_allclose(w, modes(pt).frequencies, rtol=1e-10)


def test_static_gain_is_the_inverse_stiffness():
    pt = _general_powertrain()
    # independent assembly of K
    k = np.zeros((6, 6))
    for m in pt.mounts:
        for a in range(3):
            e = np.asarray(m.orientation)[:, a]
            g = np.concatenate([e, np.cross(m.position, e)])
            k += m.static_stiffness[a] * np.outer(g, g)
    sys = powertrain_block(pt)
    np.testing.assert_allclose(_cg_gain(sys, 0.0).real, np.linalg.inv(k), rtol=1e-9, atol=1e-14)
    # mount forces at DC: diag(k) R^T T q, and they balance the applied load
    q = np.linalg.solve(k, np.array([0, 0, 1.0, 0, 0, 0]))
    g = sys(0.0)
    col = sys.input_labels.index("fz")
    for m in pt.mounts:
        rows = [sys.output_labels.index(f"f{a}_{m.name}") for a in "uvw"]
        np.testing.assert_allclose(g[rows, col].real, m.static_stiffness * (m.transform @ q),
                                   rtol=1e-9, atol=1e-9)  # fmt: skip


@pytest.mark.parametrize("kind", ["rubber", "hydraulic"])
def test_forced_response_matches_the_block_at_its_reference_frequency(kind):
    # the causal "viscous" rubber equals K (1 + i eta) exactly at the reference frequency
    pt = yim2002_powertrain(kind)
    exc = engine_excitation(pt, crank_position=(0.05, 0.0, -0.1), firing_torque=50.0)
    res = order_response(pt, [300.0], exc)  # order 2 at 300 rpm = 10 Hz
    sys = powertrain_block(pt, reference_frequency=10.0)
    g = sys(1j * TWO_PI * 10.0)
    y = g[:, :6] @ res.load[0, 0]
    q = res.displacement[0, 0]
    np.testing.assert_allclose(y[:6], q, rtol=1e-10, atol=1e-12 * np.abs(q).max())
    for i, n in enumerate(pt.mount_names):
        rows = [sys.output_labels.index(f"f{a}_{n}") for a in "uvw"]
        np.testing.assert_allclose(y[rows], res.mount_force[0, 0, i], rtol=1e-9, atol=1e-9)


def test_forced_response_of_a_symmetric_layout_is_the_one_dof_closed_form():
    k, eta, m = 2.0e5, 0.1, 150.0
    mounts = [Mount((sx * 0.3, sy * 0.2, 0.0), (k, k, k), loss_factor=eta)
              for sx in (1, -1) for sy in (1, -1)]  # fmt: skip
    crank = mountctl.engine.yim2002_crank_train()
    pt = Powertrain(m, np.diag([9.0, 14.0, 12.0]), mounts, crank_train=crank)
    rpm = np.array([300.0, 900.0, 2000.0])
    res = order_response(pt, rpm)
    f2 = mountctl.engine.crank_train_series(crank).coefficient(2)
    w = TWO_PI * 2 * rpm / 60
    z = f2 * (w / 2) ** 2 / (4 * k * (1 + 1j * eta) - w**2 * m)
    np.testing.assert_allclose(res.displacement[0, :, 2], z, rtol=1e-12)
    # the crank torque pitches the body about y alone: 4 k a^2 - w^2 J_yy
    t2 = mountctl.engine.crank_train_series(crank).coefficient(2, "torque")
    ry = t2 * (w / 2) ** 2 / (4 * k * (1 + 1j * eta) * 0.3**2 - w**2 * 14.0)
    np.testing.assert_allclose(res.displacement[0, :, 4], ry, rtol=1e-12)
    np.testing.assert_allclose(res.displacement[0, :, [0, 1, 3, 5]], 0.0, atol=1e-15)
    front = k * (1 + 1j * eta) * (z - ry * 0.3)  # mount at x = +0.3: w = z - ry x
    np.testing.assert_allclose(res.mount_force[0, :, 0, 2], front, rtol=1e-12)
    np.testing.assert_allclose(res.total_transmitted_force[0, :, 2],
                               np.abs(4 * k * (1 + 1j * eta) * z), rtol=1e-12)  # fmt: skip
    np.testing.assert_allclose(res.acceleration[0, :, 2], -(w**2) * z)


def test_mount_block_3d_rotates_its_stiffness():
    rot = Rotation.from_euler("xyz", [20, -35, 50], degrees=True).as_matrix()
    m = Mount((0.0, 0.0, 0.0), (1e5, 2e5, 4e5), orientation=rot)
    blk = mount_block_3d(m, rubber="elastic")
    g = blk(0.0).real
    ins = [blk.input_labels.index(f"{a}_top") for a in "xyz"]
    insb = [blk.input_labels.index(f"{a}_base") for a in "xyz"]
    top = [blk.output_labels.index(f"f{a}_top") for a in "xyz"]
    base = [blk.output_labels.index(f"f{a}_base") for a in "xyz"]
    local = [blk.output_labels.index(f) for f in ("fu", "fv", "fw")]
    kg = rot @ np.diag([1e5, 2e5, 4e5]) @ rot.T
    np.testing.assert_allclose(g[np.ix_(top, ins)], -kg, rtol=1e-12, atol=1e-6)
    np.testing.assert_allclose(g[np.ix_(base, ins)], kg, rtol=1e-12, atol=1e-6)
    np.testing.assert_allclose(g[np.ix_(top, insb)], kg, rtol=1e-12, atol=1e-6)
    np.testing.assert_allclose(g[np.ix_(local, ins)], np.diag([1e5, 2e5, 4e5]) @ rot.T,
                               rtol=1e-12, atol=1e-6)  # fmt: skip
    # a foundation mount given an orientation: hydraulic along w, horizontal across
    hyd = mountctl.presets.yim2002_mount()
    blk = mount_block_3d(hyd, rot, rubber="elastic")
    k_w = blk(0.0)[blk.output_labels.index("fw"), :][:3] @ rot[:, 2]
    assert k_w.real == pytest.approx(hyd.k_rubber, rel=1e-9)


def test_open_channel_closed_by_its_small_signal_gain_is_the_closed_block():
    hyd = mountctl.presets.yim2002_mount()
    rot = Rotation.from_euler("y", 30, degrees=True).as_matrix()
    open_ = mount_block_3d(hyd, rot, track="open", name="m")
    assert "f_track" in open_.input_labels and "v_chamber" in open_.output_labels
    (chan,) = nonlinear_channels(hyd)
    law = ct.ss([], [], [], [[chan.small_signal_gain]], inputs=["v_chamber"],
                outputs=["f_track"], name="law")  # fmt: skip
    ports = [s for s in open_.input_labels if s != "f_track"]
    outs = ["fx_top", "fy_top", "fz_top", "fu", "fv", "fw", "p_chamber"]
    closed_loop = ct.interconnect([open_, law], inplist=ports, outlist=outs, inputs=ports,
                                  outputs=outs, check_unused=False)  # fmt: skip
    closed = mount_block_3d(hyd, rot, track="small_amplitude")
    for f in (2.0, 11.0, 40.0):
        a = closed_loop(1j * TWO_PI * f)
        b = closed(1j * TWO_PI * f)
        rows = [closed.output_labels.index(s) for s in outs]
        cols = [closed.input_labels.index(s) for s in ports]
        np.testing.assert_allclose(a, b[np.ix_(rows, cols)], rtol=1e-10, atol=1e-8)


def test_open_powertrain_block_and_its_channels():
    pt = yim2002_powertrain()
    sys = powertrain_block(pt, track="open", base="moving")
    chans = powertrain_channels(pt)
    assert [n for n, _ in chans] == pt.mount_names
    for _, ch in chans:
        assert ch.input in sys.input_labels and ch.output in sys.output_labels
    # a rigid translation of every base point is followed exactly at DC (closed channel)
    closed = powertrain_block(pt, base="moving")
    g = closed(0.0).real
    cols = [closed.input_labels.index(f"zb_{n}") for n in pt.mount_names]
    assert g[closed.output_labels.index("z"), cols].sum() == pytest.approx(1.0, rel=1e-9)
    assert abs(g[closed.output_labels.index("rx"), cols].sum()) < 1e-9


def test_rigid_body_point_kinematics():
    rng = np.random.default_rng(5)
    pts = {"a": rng.normal(size=3), "b_2": rng.normal(size=3)}
    body = rigid_body_block(100.0, yim2002_inertia(), pts)
    c, d = body.C, body.D
    q = rng.normal(size=6)
    x = np.concatenate([q, np.zeros(6)])
    for p, r in pts.items():
        rows = [body.output_labels.index(f"{a}_{p}") for a in "xyz"]
        np.testing.assert_allclose(c[rows] @ x, q[:3] + np.cross(q[3:], r), rtol=1e-12)
    # a force at a point acts as the force plus its moment r x f at the CG
    f = rng.normal(size=3)
    u_point = np.zeros(body.ninputs)
    u_point[[body.input_labels.index(f"f{a}_a") for a in "xyz"]] = f
    u_cg = np.zeros(body.ninputs)
    u_cg[[body.input_labels.index(s) for s in ("fx", "fy", "fz")]] = f
    u_cg[[body.input_labels.index(s) for s in ("mx", "my", "mz")]] = np.cross(pts["a"], f)
    np.testing.assert_allclose(d @ u_point, d @ u_cg, rtol=1e-12, atol=1e-15)


def test_block_bad_input():
    with pytest.raises(ValueError, match="point name"):
        rigid_body_block(100.0, np.eye(3), {"front left": (0, 0, 0)})
    with pytest.raises(ValueError, match="not positive definite"):
        rigid_body_block(100.0, -np.eye(3), {})
    with pytest.raises(ValueError, match="not a rotation"):
        mount_block_3d(mountctl.presets.yim2002_mount(), np.ones((3, 3)))
    with pytest.raises(ValueError, match="Mount, RubberMount or HydraulicMount"):
        mount_block_3d((1e5, 1e5, 1e5))
    with pytest.raises(ValueError, match="rename"):
        mount_block_3d(mountctl.presets.yim2002_mount(), rename={"nope": "x"})
    with pytest.raises(ValueError, match="base"):
        powertrain_block(yim2002_powertrain(), base="wobbly")


def test_amplitude_dependent_response_is_the_single_mount_harmonic_balance():
    from mountctl.powertrain import EngineExcitation

    hyd = mountctl.presets.yim2002_mount()
    eng = mountctl.presets.yim2002_engine()
    # four hydraulic mounts under a 300 kg body, symmetric about the CG, pure vertical load:
    # each mount carries a 75 kg engine and a quarter of the force, the paper's eq. (9) model
    mounts = [Mount((sx * 0.3, sy * 0.2, 0.0), hyd) for sx in (1, -1) for sy in (1, -1)]
    pt = Powertrain(4 * eng.mass, np.diag([9.0, 14.0, 12.0]), mounts)
    fz = 4 * 4 * eng.reciprocating_mass * eng.crank_radius**2 / eng.rod_length
    exc = EngineExcitation(
        orders=np.array([2]),
        per_omega2=np.array([[0, 0, fz, 0, 0, 0]], dtype=complex),
        constant=np.zeros((1, 6), dtype=complex),
    )
    rpm = np.array([250.0, 330.0, 400.0, 900.0])
    res = order_response(pt, rpm, exc, amplitude_dependent=True)
    ref = mountctl.engine_response(hyd, eng, rpm, harmonics=1)
    np.testing.assert_allclose(np.abs(res.displacement[0, :, 2]), ref.displacement, rtol=1e-7)
    np.testing.assert_allclose(np.abs(res.mount_force[0, :, 0, 2]), ref.transmitted_force,
                               rtol=1e-7)  # fmt: skip
    assert res.amplitude_dependent and len(res.solutions) == 1 and res.harmonics == 1
    assert res.options == mountctl.nonlinear.harmonic_balance.HBOptions()
    # a vanishing load recovers the linear (laminar) response
    small = EngineExcitation(exc.orders, exc.per_omega2 * 1e-6, exc.constant)
    lin = order_response(pt, rpm, small)
    nl = order_response(pt, rpm, small, amplitude_dependent=True)
    np.testing.assert_allclose(nl.displacement, lin.displacement, rtol=1e-3,
                               atol=1e-12 * np.abs(lin.displacement).max())  # fmt: skip
    with pytest.raises(ValueError, match="rpm > 0"):
        order_response(pt, [0.0, 300.0], exc, amplitude_dependent=True)


def test_order_response_frd_is_named_after_the_order_response():
    pt = mountctl.presets.yim2002_powertrain("rubber")
    res = mountctl.powertrain.order_response(
        pt, [1000.0, 2000.0], mountctl.powertrain.engine_excitation(pt, orders=(2,))
    )
    frd = res.to_frd()
    assert frd.name == "order_response_order_2"
    # the FRD holds the order's displacement response at the order frequency 2 x rpm / 60
    assert np.allclose(frd.omega, 2 * np.pi * 2 * np.array([1000.0, 2000.0]) / 60)
