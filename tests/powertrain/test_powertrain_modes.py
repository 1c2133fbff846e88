"""Powertrain modes: closed forms, TRA, invariance, consistency with the mounts' stiffness."""

import dataclasses
import math

import control as ct
import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import mountctl
from mountctl.powertrain import (
    Mount,
    Powertrain,
    elastic_centre,
    modes,
    powertrain_block,
    rigid_body_block,
    torque_roll_axis,
    yim2002_inertia,
    yim2002_powertrain,
)

TWO_PI = 2 * math.pi


def _symmetric(a=0.35, b=0.25, h=0.0, k=(8e4, 1.2e5, 2.5e5), j=(9.0, 14.0, 12.0), m=150.0):
    mounts = [Mount((sx * a, sy * b, h), k) for sx in (1, -1) for sy in (1, -1)]
    return Powertrain(mass=m, inertia=np.diag(j), mounts=mounts)


def test_symmetric_layout_closed_forms_all_six():
    a, b, (kx, ky, kz), (jx, jy, jz), m = 0.35, 0.25, (8e4, 1.2e5, 2.5e5), (9.0, 14.0, 12.0), 150
    res = modes(_symmetric())
    expected = {
        "x": math.sqrt(4 * kx / m),
        "y": math.sqrt(4 * ky / m),
        "z": math.sqrt(4 * kz / m),
        "rx": math.sqrt(4 * kz * b**2 / jx),
        "ry": math.sqrt(4 * kz * a**2 / jy),
        "rz": math.sqrt(4 * (kx * b**2 + ky * a**2) / jz),
    }
    got = dict(zip(res.dominant, res.frequencies, strict=True))
    assert sorted(got) == sorted(expected)  # each coordinate owns one mode
    for c, w in expected.items():
        assert got[c] == pytest.approx(w / TWO_PI, rel=1e-12), c
    np.testing.assert_allclose(res.energy_fraction_max, 1.0, atol=1e-12)
    assert res.decoupling_index == pytest.approx(1.0)
    assert np.all(np.diff(res.frequencies) > 0)


def test_mounts_above_cg_couple_x_with_ry_in_closed_form():
    a, b, h, (kx, ky, kz), (jx, jy, jz), m = (
        0.35,
        0.25,
        0.15,
        (8e4, 1.2e5, 2.5e5),
        (9, 14, 12),
        150,
    )
    res = modes(_symmetric(h=h))
    # 2 x 2 blocks: (x, ry) and (y, rx); z and rz stay alone
    pairs = {
        "x-ry": ([[4 * kx, 4 * kx * h], [4 * kx * h, 4 * (kz * a**2 + kx * h**2)]], [m, jy]),
        "y-rx": ([[4 * ky, -4 * ky * h], [-4 * ky * h, 4 * (kz * b**2 + ky * h**2)]], [m, jx]),
    }
    expected = [math.sqrt(4 * kz / m), math.sqrt(4 * (kx * b**2 + ky * a**2) / jz)]
    for kk, mm in pairs.values():
        (k11, k12), (_, k22) = kk
        m1, m2 = mm
        # det(K - w^2 M) = 0: m1 m2 w^4 - (k11 m2 + k22 m1) w^2 + k11 k22 - k12^2 = 0
        p, q = (k11 * m2 + k22 * m1) / (m1 * m2), (k11 * k22 - k12**2) / (m1 * m2)
        disc = math.sqrt(p**2 / 4 - q)
        expected += [math.sqrt(p / 2 - disc), math.sqrt(p / 2 + disc)]
    np.testing.assert_allclose(res.frequencies, np.sort(expected) / TWO_PI, rtol=1e-12)


def test_energy_and_shapes_are_consistent():
    res = modes(yim2002_powertrain("rubber"))
    m = res.powertrain.mass_matrix()
    np.testing.assert_allclose(res.energy.sum(axis=0), 1.0, atol=1e-12)
    np.testing.assert_allclose(res.shapes.T @ m @ res.shapes, np.eye(6), atol=1e-12)
    k = res.powertrain.stiffness_matrix()
    np.testing.assert_allclose(
        k @ res.shapes, m @ res.shapes * (TWO_PI * res.frequencies) ** 2, rtol=1e-9, atol=1e-6
    )
    # energy entry (j, k) = phi_jk (M phi_k)_j: independent recomputation
    for kk in range(6):
        phi = res.shapes[:, kk]
        np.testing.assert_allclose(res.energy[:, kk], phi * (m @ phi), atol=1e-12)


def test_torque_roll_axis_is_the_free_body_rotation_under_crank_torque():
    pt = yim2002_powertrain()
    tra = torque_roll_axis(pt)
    ref = np.linalg.inv(np.asarray(pt.inertia)) @ np.array([0.0, 1.0, 0.0])
    np.testing.assert_allclose(tra, ref / np.linalg.norm(ref), rtol=1e-12)
    # independently: a free rigid body's angular acceleration under a torque about the crank
    body = rigid_body_block(pt.mass, np.asarray(pt.inertia), {})
    d = body.D[[body.output_labels.index(s) for s in ("ddrx", "ddry", "ddrz")]]
    alpha = d[:, body.input_labels.index("my")]
    np.testing.assert_allclose(alpha / np.linalg.norm(alpha), tra, rtol=1e-12)
    assert tra @ np.asarray(pt.crank_axis) > 0
    np.testing.assert_allclose(modes(pt).torque_roll_axis, tra)


def test_rotating_the_whole_system_leaves_frequencies_unchanged():
    q = Rotation.from_euler("zyx", [40, -25, 70], degrees=True).as_matrix()
    base = yim2002_powertrain("rubber")
    tilted = [
        Mount(m.position, (1.1e5, 0.9e5, 3e5), orientation=Rotation.from_rotvec(v).as_matrix())
        for m, v in zip(base.mounts, [(0.2, 0, 0), (0, 0.4, 0.1), (0.1, -0.2, 0.3)], strict=True)
    ]
    for mounts in (base.mounts, tilted):
        pt = Powertrain(base.mass, np.asarray(base.inertia), mounts, crank_axis=base.crank_axis)
        rot = Powertrain(
            base.mass,
            q @ np.asarray(base.inertia) @ q.T,
            [
                dataclasses.replace(m, position=q @ m.position, orientation=q @ m.orientation)
                for m in mounts
            ],
            crank_axis=q @ np.asarray(base.crank_axis),
        )
        r0, r1 = modes(pt), modes(rot)
        np.testing.assert_allclose(r1.frequencies, r0.frequencies, rtol=1e-10)
        np.testing.assert_allclose(r1.torque_roll_axis, q @ r0.torque_roll_axis, atol=1e-12)
        np.testing.assert_allclose(r1.elastic_centre, q @ r0.elastic_centre, atol=1e-10)
        np.testing.assert_allclose(r1.energy_fraction_max.sum(), 6 * r1.decoupling_index)


def test_elastic_centre_of_isotropic_mounts_is_their_centroid():
    rng = np.random.default_rng(7)
    pos = rng.uniform(-0.4, 0.4, (4, 3))
    pt = Powertrain(200.0, yim2002_inertia(), [Mount(p, (2e5, 2e5, 2e5)) for p in pos])
    np.testing.assert_allclose(elastic_centre(pt), pos.mean(axis=0), atol=1e-12)
    # referred to the elastic centre the stiffness decouples exactly
    e = elastic_centre(pt)
    k = pt.stiffness_matrix()
    sk = np.array([[0, -e[2], e[1]], [e[2], 0, -e[0]], [-e[1], e[0], 0]])
    np.testing.assert_allclose(k[:3, 3:] + k[:3, :3] @ sk, 0.0, atol=1e-8)


def _lossless_hydraulic():
    m = mountctl.presets.yim2002_mount()
    return dataclasses.replace(m, eta_rubber=0.0, eta_bulge=0.0, eta_horizontal=0.0)


def test_consistent_modes_are_the_undamped_poles_with_the_fluid():
    # no damping anywhere: det(K(w) - w^2 M) = 0 is exactly the LTI pole condition, so every
    # consistent root (the modes and their alternatives) is a pole of the block with fluid
    pt = yim2002_powertrain(_lossless_hydraulic())
    res = modes(pt, track=0.0)
    roots = np.sort(np.concatenate([res.frequencies, [f for a in res.alternatives for f in a]]))
    sys = powertrain_block(pt, rubber="elastic", track=0.0)
    poles = ct.poles(sys)
    assert np.abs(poles.real).max() < 1e-8
    w = np.sort(np.abs(poles.imag))[::2] / TWO_PI
    assert w.size == 9  # 6 rigid-body + 3 fluid columns
    np.testing.assert_allclose(roots, w, rtol=1e-9)


def test_each_consistent_mode_solves_its_own_eigenproblem():
    pt = yim2002_powertrain()
    res = modes(pt)
    m = pt.mass_matrix()
    mount = mountctl.presets.yim2002_mount()
    for k, f in enumerate(res.frequencies):
        kw = mountctl.dynamic_stiffness(mount, [f]).stiffness[0, 0].real
        # independent assembly with the storage stiffness at the mode's own frequency
        kk = np.zeros((6, 6))
        for mt in pt.mounts:
            for a, ka in enumerate([116e3, 116e3, kw]):
                e = np.eye(3)[:, a]
                g = np.concatenate([e, np.cross(mt.position, e)])
                kk += ka * np.outer(g, g)
        lam = np.linalg.eigvals(np.linalg.solve(m, kk)).real
        assert np.min(np.abs(np.sqrt(lam) / TWO_PI - f)) < 1e-7 * f, k
    assert res.iterations.min() > 0
    # the hydraulic mount stiffens above its fluid resonance: bounce moves up from 11.5 Hz
    rub = modes(yim2002_powertrain("rubber"))
    assert res.frequencies[res.dominant.index("z")] > rub.frequencies[rub.dominant.index("z")]


def test_modes_bad_input_and_non_convergence():
    pt = yim2002_powertrain()
    with pytest.raises(ValueError, match="amplitude"):
        modes(pt, amplitude=-1e-3)
    with pytest.raises(RuntimeError, match="did not converge"):
        modes(pt, max_iter=2)
    with pytest.raises(ValueError, match="Powertrain"):
        mountctl.powertrain.modes("engine")


def test_amplitude_dependent_modes():
    pt = yim2002_powertrain()
    lin = modes(pt)
    tiny = modes(pt, amplitude=1e-6)
    # amplitude -> 0 recovers the linear (laminar) modes
    np.testing.assert_allclose(tiny.frequencies, lin.frequencies, rtol=2e-3)
    big = modes(pt, amplitude=1e-3)
    assert big.amplitude == 1e-3
    # consistency at the mode's own frequency and amplitudes, checked independently
    mount = mountctl.presets.yim2002_mount()
    m = pt.mass_matrix()
    k = int(np.argmax([e[2] for e in big.energy.T]))  # the bounce mode
    f, phi = big.frequencies[k], big.shapes[:, k]
    defl = np.array([abs((mt.transform @ phi)[2]) for mt in pt.mounts])
    amps = 1e-3 * defl / defl.max()
    kk = np.zeros((6, 6))
    for mt, a in zip(pt.mounts, amps, strict=True):
        kw = mountctl.dynamic_stiffness(mount, [f], amplitude=max(a, 1e-6)).stiffness[0, 0].real
        for ax, ka in enumerate([116e3, 116e3, kw]):
            e = np.eye(3)[:, ax]
            g = np.concatenate([e, np.cross(mt.position, e)])
            kk += ka * np.outer(g, g)
    lam = np.linalg.eigvals(np.linalg.solve(m, kk)).real
    assert np.min(np.abs(np.sqrt(lam) / TWO_PI - f)) < 1e-4 * f
