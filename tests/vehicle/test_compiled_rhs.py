"""The compiled closed-loop right-hand side of the vehicle models: the factored dense rows
against the plain state-space product, the column groups, and the structure key."""

import dataclasses

import numpy as np
import pytest

import mountctl
from mountctl import vehicle
from mountctl.powertrain import yim2002_powertrain
from mountctl.vehicle import compiled_rhs, nonlinear_sim

ROADS = ["z_road_fl", "z_road_fr", "z_road_rl", "z_road_rr"]


def _full(pt=None):
    pt = pt or yim2002_powertrain("hydraulic")
    sys = vehicle.full_vehicle(vehicle.default_full_vehicle(), pt, track="open")
    mounts = {m.name: m.stiffness for m in pt.mounts}
    drive = vehicle.EngineDrive(mountctl.presets.yim2002_engine(), 1500.0)
    return nonlinear_sim._partition(sys, mounts, ROADS, drive.input)


def _plain(part, x, w):
    """dx = A x + B_w w + B_u phi(C_y x + D_yw w), the laws in NumPy."""
    y = part.c_y @ x + part.d_yw @ w
    phi = np.array([float(law(y[k])) for k, law in enumerate(part.laws)])
    return part.a @ x + part.b_w @ w + part.b_u @ phi


def test_the_factored_full_vehicle_equals_the_state_space_product():
    part = _full()
    _, theta = compiled_rhs.model_numbers(part, len(ROADS), True)
    f = compiled_rhs.rhs_function(part, len(ROADS), True)
    dense, groups = compiled_rhs._column_groups(compiled_rhs._matrices(part, 4, True)[1])
    assert dense.size >= 6 and any(len(cols) > 2 for cols, _ in groups)  # the powertrain rows
    rng = np.random.default_rng(3)
    for scale in (1e-4, 1e-2):  # the track laws laminar and turbulent
        x = scale * rng.standard_normal(part.a.shape[0])
        w = np.r_[0.02 * rng.standard_normal(4), 300.0]
        ref = _plain(part, x, w)
        out = np.asarray(f(x, w, theta)).ravel()
        np.testing.assert_allclose(out, ref, rtol=0, atol=1e-12 * np.max(np.abs(ref)))
        assert np.max(np.abs(out[dense] - ref[dense])) <= 1e-12 * np.max(np.abs(ref[dense]))


def test_parallel_columns_are_grouped_and_near_parallel_ones_are_not():
    rng = np.random.default_rng(0)
    d = rng.standard_normal(5)
    m = np.zeros((7, 30))
    m[:5, :14] = rng.standard_normal((5, 14))  # 5 dense rows of 14 general columns
    m[:5, 14:18] = np.outer(d, [1.0, -2.0, 0.5, 3e-3])  # parallel to d
    m[:5, 18] = d * (1 + np.r_[0, 0, 0, 0, 1e-9])  # parallel to 1e-9 only: its own group
    m[5:, 20:] = np.eye(2, 10)  # sparse rows stay as they are
    dense, groups = compiled_rhs._column_groups(m)
    assert dense.tolist() == [0, 1, 2, 3, 4]
    cols = sorted(c for c, _ in groups)
    assert (14, 15, 16, 17) in cols and (18,) in cols
    assert sum(len(c) for c in cols) == 19 and len(cols) == 16


def test_the_structure_key_is_shared_by_designs_and_not_by_structures():
    pt = yim2002_powertrain("hydraulic")
    heavy = dataclasses.replace(pt, mass=1.2 * pt.mass)
    key, theta = compiled_rhs.model_numbers(_full(pt), 4, True)
    key2, theta2 = compiled_rhs.model_numbers(_full(heavy), 4, True)
    assert key == key2 and not np.allclose(theta, theta2)
    key3, _ = compiled_rhs.model_numbers(_full(pt), 4, False)  # no engine: its column is 0
    assert key3 != key
    hash(key)


@pytest.mark.parametrize("has_engine", [True, False])
def test_without_an_engine_the_force_column_is_zero(has_engine):
    part = _full()
    _, theta = compiled_rhs.model_numbers(part, 4, has_engine)
    f = compiled_rhs.rhs_function(part, 4, has_engine)
    x = np.zeros(part.a.shape[0])
    w = np.r_[np.zeros(4), 1000.0]
    ref = _plain(part, x, w if has_engine else np.zeros(5))
    out = np.asarray(f(x, w, theta)).ravel()
    np.testing.assert_allclose(out, ref, rtol=0, atol=1e-12 * max(1.0, np.max(np.abs(ref))))
