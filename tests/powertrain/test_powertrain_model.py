"""Powertrain model: independent M/K assembly, Table 4 reading, layout, bad input."""

import dataclasses
import math
import warnings

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import mountctl
from mountctl.engine import (
    yim2002_crank_train,
)
from mountctl.engine.params import Engine
from mountctl.powertrain import (
    Mount,
    Powertrain,
    mount_stiffness,
    static_deflection,
    stiffness_matrix,
    table4_inertia,
    yim2002_inertia,
    yim2002_powertrain,
)


def _assemble(mass, inertia, mounts):
    """Independent assembly: each spring k_a along unit e_a at r adds k_a g g^T,
    g = (e_a, r x e_a) (the deflection along e_a is e_a.x + theta.(r x e_a))."""
    m = np.zeros((6, 6))
    m[:3, :3] = mass * np.eye(3)
    m[3:, 3:] = inertia
    k = np.zeros((6, 6))
    for r, rot, ks in mounts:
        for a in range(3):
            e = rot[:, a]
            g = np.concatenate([e, np.cross(r, e)])
            k += ks[a] * np.outer(g, g)
    return m, k


def _random_layout(seed, n=4):
    rng = np.random.default_rng(seed)
    rots = Rotation.random(n, random_state=seed).as_matrix()
    pos = rng.uniform(-0.4, 0.4, (n, 3))
    ks = rng.uniform(5e4, 5e5, (n, 3))
    return [(pos[i], rots[i], ks[i]) for i in range(n)]


def test_mass_and_stiffness_match_independent_assembly():
    layout = _random_layout(3)
    inertia = yim2002_inertia()
    pt = Powertrain(
        mass=180.0,
        inertia=inertia,
        mounts=[Mount(r, k, orientation=rot) for r, rot, k in layout],
    )
    m_ref, k_ref = _assemble(180.0, inertia, layout)
    np.testing.assert_allclose(pt.mass_matrix(), m_ref, rtol=1e-14)
    np.testing.assert_allclose(pt.stiffness_matrix(), k_ref, rtol=1e-12, atol=1e-9)
    # complex stiffness at a frequency: loss factors multiply each spring
    pt2 = Powertrain(
        mass=180.0,
        inertia=inertia,
        mounts=[Mount(r, k, orientation=rot, loss_factor=0.1) for r, rot, k in layout],
    )
    np.testing.assert_allclose(stiffness_matrix(pt2, 12.0), k_ref * (1 + 0.1j), rtol=1e-12)


def test_foundation_mount_axes_hydraulic_along_w():
    hyd = mountctl.presets.yim2002_mount()
    rot = Rotation.from_euler("xyz", [0.3, -0.5, 0.2]).as_matrix()
    m = Mount((0.1, 0.2, 0.3), hyd, orientation=rot)
    np.testing.assert_allclose(m.static_stiffness, [116e3, 116e3, 393e3])
    k = mount_stiffness(m, [5.0, 20.0])
    ref = mountctl.dynamic_stiffness(hyd, [5.0, 20.0]).stiffness[0]
    np.testing.assert_allclose(k[:, 2], ref)
    np.testing.assert_allclose(k[:, 0], 116e3 * (1 + 0.05j))
    rub = Mount((0, 0, 0), mountctl.presets.yim2002_rubber_mount())
    np.testing.assert_allclose(mount_stiffness(rub, 7.0)[0, 2], 393e3 * (1 + 0.077j))


def test_table4_reading_reciprocating_mass():
    # the paper checks its own Table 4: 1.34 + 1.13 * 0.045 / 0.155 = 1.668 = Table 3's M_p
    ct = yim2002_crank_train()
    assert ct.reciprocating_mass == pytest.approx(1.34 + 1.13 * 0.045 / 0.155, rel=1e-14)
    assert ct.reciprocating_mass == pytest.approx(1.67, abs=0.005)
    eng = mountctl.presets.yim2002_engine()
    assert ct.reciprocating_mass == pytest.approx(eng.reciprocating_mass, abs=0.005)
    assert (ct.crank_radius, ct.rod_length) == (eng.crank_radius, eng.rod_length)
    assert ct.rod_cg_big_end + ct.rod_cg_small_end == pytest.approx(ct.rod_length)
    assert ct.mass is None and ct.piston_mass == pytest.approx(1.34, rel=1e-14)
    e = dataclasses.replace(ct, mass=75.0)
    assert e.shaking_force_amplitude(3000.0) == pytest.approx(
        4 * 1.668 * (2 * math.pi * 50) ** 2 * 0.0445**2 / 0.155, rel=1e-3
    )


def test_table4_inertia_products_and_axes():
    j = table4_inertia()
    assert np.diag(j).tolist() == [8.51, 24.18, 19.09]
    assert (-j[0, 1], -j[0, 2], -j[1, 2]) == (0.54, 5.39, 0.27)
    p_default = np.linalg.eigvalsh(j)
    p_cyclic = np.linalg.eigvalsh(table4_inertia("xy-yz-zx"))
    # the documented claim: the reading of the products moves a principal moment by > 30 %
    assert np.max(np.abs(p_cyclic / p_default - 1)) > 0.30
    np.testing.assert_allclose(p_default, [6.228, 21.352, 24.201], atol=1e-3)
    # vehicle axes: a proper rotation of Table 4's axes, crank moment 8.51 about y
    jv = yim2002_inertia()
    np.testing.assert_allclose(np.linalg.eigvalsh(jv), p_default, rtol=1e-12)
    assert jv[1, 1] == 8.51 and jv[0, 0] == 24.18 and jv[2, 2] == 19.09
    with pytest.raises(ValueError, match="products"):
        table4_inertia("xx")


def test_default_layout_shares_the_weight_equally():
    # three identical mounts, CG at their plan centroid: each carries Table 3's M_en = 75 kg
    for kind in ("rubber", "hydraulic"):
        pt = yim2002_powertrain(kind)
        q, forces = static_deflection(pt, 9.81)
        np.testing.assert_allclose(forces[:, 2], 75.0 * 9.81, rtol=1e-12)
        np.testing.assert_allclose(forces[:, :2], 0.0, atol=1e-9)
        assert q[2] == pytest.approx(-75.0 * 9.81 / 393e3, rel=1e-12)
    assert mountctl.presets.yim2002_powertrain().mount_names == ["engine", "transmission", "rear"]


def _mounts():
    return [Mount((x, y, 0.1), (1e5, 1e5, 2e5)) for x, y in [(0.3, 0.3), (0.3, -0.3), (-0.3, 0)]]


def test_bad_inertia_raises():
    with pytest.raises(ValueError, match="not symmetric"):
        Powertrain(200.0, [[10, 1, 0], [0, 10, 0], [0, 0, 10]], _mounts())
    with pytest.raises(ValueError, match="not positive definite"):
        Powertrain(200.0, [[10, 0, 0], [0, -10, 0], [0, 0, 10]], _mounts())
    with pytest.raises(ValueError, match="not positive definite"):
        Powertrain(200.0, [[10, 11, 0], [11, 10, 0], [0, 0, 10]], _mounts())
    with pytest.raises(ValueError, match=r"I1 \+ I2 >= I3"):
        Powertrain(200.0, np.diag([1.0, 1.0, 5.0]), _mounts())
    with pytest.raises(ValueError, match="3 x 3"):
        Powertrain(200.0, np.eye(2), _mounts())
    with pytest.raises(ValueError, match="mass"):
        Powertrain(-1.0, np.eye(3) * 10, _mounts())


def test_bad_orientation_raises():
    with pytest.raises(ValueError, match="not a rotation"):
        Mount((0, 0, 0), (1e5, 1e5, 1e5), orientation=np.diag([1.0, 2.0, 1.0]))
    with pytest.raises(ValueError, match="reflection"):
        Mount((0, 0, 0), (1e5, 1e5, 1e5), orientation=np.diag([1.0, 1.0, -1.0]))
    with pytest.raises(ValueError, match="position"):
        Mount((0, 0), (1e5, 1e5, 1e5))
    with pytest.raises(ValueError, match="stiffness along v"):
        Mount((0, 0, 0), (1e5, 0.0, 1e5))
    with pytest.raises(ValueError, match="loss_factor must be 0"):
        Mount((0, 0, 0), mountctl.presets.yim2002_mount(), loss_factor=0.1)
    with pytest.raises(ValueError, match="loss_factor along w"):
        Mount((0, 0, 0), (1e5, 1e5, 1e5), loss_factor=(0, 0, 1.5))
    with pytest.raises(ValueError, match="mount name"):
        Mount((0, 0, 0), (1e5, 1e5, 1e5), name="front left")


def test_rank_deficient_layout_raises():
    j = np.eye(3) * 10
    # all mounts at one point: no rotational stiffness at all
    same = [Mount((0.1, 0.2, 0.0), (1e5, 1e5, 1e5)) for _ in range(3)]
    with pytest.raises(ValueError, match="rank 3 < 6"):
        Powertrain(200.0, j, same)
    # mounts on a line along x: the body turns freely about that line
    line = [Mount((x, 0.0, 0.0), (1e5, 1e5, 1e5)) for x in (-0.3, 0.0, 0.3)]
    with pytest.raises(ValueError, match=r"rank 5 < 6.*rx [+-]1\.000"):
        Powertrain(200.0, j, line)
    with pytest.raises(ValueError, match="at least three mounts"):
        Powertrain(200.0, j, line[:1])
    with pytest.raises(ValueError, match="at least three mounts"):
        Powertrain(200.0, j, line[:2])
    with pytest.raises(ValueError, match="duplicate mount names"):
        Powertrain(200.0, j, [replace_name(m, "a") for m in _mounts()])
    with pytest.raises(ValueError, match="crank_axis"):
        Powertrain(200.0, j, _mounts(), crank_axis=(0, 0, 0))


def replace_name(m, name):
    import dataclasses

    return dataclasses.replace(m, name=name)


def test_bad_crank_train_raises():
    ok = dict(
        mass=None, reciprocating_mass=1.34 + 1.13 * 0.045 / 0.155, crank_radius=0.0445,
        rod_length=0.155, rod_mass=1.13, rod_inertia=0.00349, rod_cg_big_end=0.045,
    )  # fmt: skip
    assert Engine(**ok) == yim2002_crank_train()
    with pytest.raises(ValueError, match="exceeds rod_length"):
        Engine(**{**ok, "rod_cg_big_end": 0.2})
    with pytest.raises(ValueError, match="smaller than rod_length"):
        Engine(**{**ok, "crank_radius": 0.2, "rod_length": 0.155})
    with pytest.raises(ValueError, match="in-line four"):
        Engine(**ok, cylinders=6)
    with pytest.raises(ValueError, match="in-line four"):
        Engine(**ok, cylinders=4.0)
    with pytest.raises(ValueError, match="rod_inertia"):
        Engine(**{**ok, "rod_inertia": -1.0})
    with pytest.raises(ValueError, match="small-end share"):
        Engine(**{**ok, "reciprocating_mass": 0.3})
    with pytest.raises(ValueError, match="reciprocating_mass is required"):
        Engine(mass=75.0, crank_radius=0.0445, rod_length=0.155)
    with pytest.raises(ValueError, match="no mass on the mount"):
        mountctl.engine_response(mountctl.presets.yim2002_mount(), yim2002_crank_train(), [900.0])
    with pytest.raises(ValueError, match="crank_train must be an Engine"):
        Powertrain(200.0, np.eye(3) * 10, _mounts(), crank_train="I4")


def test_a_mount_position_in_mm_warns_naming_the_coordinate():
    with pytest.warns(
        UserWarning, match=r"mount 'front': position x = 120\.0 .*looks like mm"
    ) as got:
        Mount((120.0, 0.0, -5.0), (1e5, 1e5, 1e5), name="front")
    assert len(got) == 1  # -5 m is far, but not mm
    with pytest.warns(UserWarning, match=r"^mount: position z = -300\.0 "):
        Mount((0.1, 0.0, -300.0), (1e5, 1e5, 1e5))


def test_mount_positions_in_m_do_not_warn():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        Mount((9.9, -9.9, 0.3), (1e5, 1e5, 1e5))
        yim2002_powertrain()
