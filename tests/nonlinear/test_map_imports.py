"""The harmonic-balance map runs without python-control: the plant reads the blocks' matrices
from :mod:`mountctl.mount.block_matrices`, which must equal those of the python-control blocks
(:func:`mountctl.mount.blocks.hydraulic_mount`, the independent builder of the same equations,
``ct.ss`` on the assembled rows) exactly. The describing tables' spline equals
``scipy.interpolate.CubicSpline`` bit for bit."""

from __future__ import annotations

import dataclasses

import control as ct
import numpy as np
import pytest
import scipy.interpolate

import mountctl.mount as mount_pkg
from mountctl.mount import channels
from mountctl.mount.block_matrices import NamedStateSpace, hydraulic_matrices, rubber_matrices
from mountctl.mount.blocks import hydraulic_mount, rubber_mount
from mountctl.nonlinear.lure import LurePlant
from mountctl.nonlinear.spline import CubicSpline
from mountctl.presets import assumed_decoupler, yim2002_mount, yim2002_rubber_mount

MOUNTS = {
    "table3": yim2002_mount(),
    "decoupler": dataclasses.replace(yim2002_mount(), decoupler=assumed_decoupler()),
    "cavitation_model": dataclasses.replace(yim2002_mount(), cavitation="model"),
    "unsteady_track": dataclasses.replace(yim2002_mount(), track_flow="unsteady"),
}
OPTIONS = [
    {"track": "open", "rubber": "viscous", "reference_frequency": 17.0, "base": "fixed"},
    {"track": "open"},
    {"track": "paper", "rubber": "elastic"},
    {"track": "equivalent", "chamber_amplitude": 2e-4, "frequency": 12.0, "base": "fixed"},
    {"rename": {"x_top": "z_engine", "f_base": "f_frame"}, "name": "front"},
]


def _same(record, system):
    for attr in ("A", "B", "C", "D"):
        np.testing.assert_array_equal(getattr(record, attr), np.asarray(getattr(system, attr)))
    assert list(record.input_labels) == list(system.input_labels)
    assert list(record.output_labels) == list(system.output_labels)
    assert list(record.state_labels) == list(system.state_labels)
    assert record.name == system.name


@pytest.mark.parametrize("options", OPTIONS, ids=lambda o: "-".join(map(str, o.values())))
@pytest.mark.parametrize("key", sorted(MOUNTS))
def test_control_free_matrices_equal_the_python_control_block(key, options):
    mount = MOUNTS[key]
    _same(hydraulic_matrices(mount, **options), hydraulic_mount(mount, **options))


@pytest.mark.parametrize("rubber", ["prony", "viscous", "elastic"])
def test_control_free_rubber_matrices_equal_the_python_control_block(rubber):
    mount = yim2002_rubber_mount()
    for base in ("free", "fixed"):
        _same(
            rubber_matrices(mount, rubber=rubber, base=base),
            rubber_mount(mount, rubber=rubber, base=base),
        )


@pytest.mark.parametrize("key", sorted(MOUNTS))
def test_the_plant_gives_the_same_gains_from_either_system(key):
    """The mount's plant (built on the records) against one built on the python-control
    blocks of the same mount: the same gains, bit for bit."""
    mount = MOUNTS[key]
    plant = channels.mount_plant(mount)
    plug = dataclasses.replace(mount, track_flow="quasi_steady")
    via_ct = LurePlant(
        lambda f: hydraulic_mount(plug, track="open", rubber="viscous", reference_frequency=f),
        excitation=plant.excitation,
        channels=plant.channels,
        outputs=plant.outputs,
        elements=plant.elements,
    )
    assert isinstance(plant.system, NamedStateSpace)
    assert isinstance(via_ct.system, ct.StateSpace)
    omega = 2 * np.pi * np.array([0.0, 1.0, 11.0, 50.0, 350.0])
    for g, g_ct in zip(plant.gains(omega), via_ct.gains(omega), strict=True):
        np.testing.assert_array_equal(g, g_ct)


def test_the_record_is_frozen_and_checks_its_shapes():
    sys_ = hydraulic_matrices(yim2002_mount(), track="open")
    with pytest.raises(dataclasses.FrozenInstanceError):
        sys_.A = sys_.A  # type: ignore[misc]
    with pytest.raises(ValueError, match="assignment destination is read-only"):
        sys_.A[0, 0] = 1.0
    with pytest.raises(ValueError, match="B: shape"):
        NamedStateSpace([[0.0]], [[1.0, 2.0]], [[1.0]], [[0.0]], ["u"], ["y"], ["x"], "s")
    with pytest.raises(ValueError, match="input_labels: repeated"):
        NamedStateSpace([[0.0]], [[1.0, 2.0]], [[1.0]], [[0.0, 0.0]], "uu", ["y"], ["x"], "s")
    with pytest.raises(ValueError, match="A: not finite"):
        NamedStateSpace([[np.nan]], [[1.0]], [[1.0]], [[0.0]], ["u"], ["y"], ["x"], "s")


def test_every_name_of_the_mount_package_is_exported():
    names = set(mount_pkg.__all__)
    space: dict = {}
    exec("from mountctl.mount import *", space)
    assert names <= set(space)
    assert mount_pkg.dynamic_stiffness is mount_pkg.stiffness.dynamic_stiffness
    assert mount_pkg.hydraulic_mount is mount_pkg.blocks.hydraulic_mount


def _spline_cases():
    rng = np.random.default_rng(7)
    logv = np.linspace(np.log(1e-9), np.log(1e3), 241)  # a describing table's knots
    yield logv, np.cumsum(rng.normal(size=logv.size)) + np.exp(logv / 5)
    yield np.array([0.0, 1.0, 1.001, 5.0, 5.1, 9.0]), rng.normal(size=6)  # row interchanges
    for _ in range(200):
        n = int(rng.integers(4, 12))
        yield np.cumsum(rng.uniform(0.0, 1.0, n) ** 4 + 1e-6), rng.normal(size=n)


def test_the_spline_is_scipys_not_a_knot_spline_bit_for_bit():
    rng = np.random.default_rng(8)
    for x, y in _spline_cases():
        ours, ref = CubicSpline(x, y), scipy.interpolate.CubicSpline(x, y)
        np.testing.assert_array_equal(ours.c, ref.c)
        v = np.concatenate([x, rng.uniform(x[0] - 1.0, x[-1] + 1.0, 200)])
        np.testing.assert_array_equal(ours(v), ref(v))
    cubic = CubicSpline(np.arange(5.0), np.arange(5.0) ** 3)  # exact for a cubic
    np.testing.assert_allclose(cubic([-1.0, 0.3, 2.5, 6.0]), [-1.0, 0.027, 15.625, 216.0])


def test_the_spline_rejects_bad_knots():
    with pytest.raises(ValueError, match="at least 4 knots"):
        CubicSpline([0.0, 1.0, 2.0], [0.0, 1.0, 2.0])
    with pytest.raises(ValueError, match="strictly increasing"):
        CubicSpline([0.0, 1.0, 1.0, 2.0], [0.0, 1.0, 2.0, 3.0])
    with pytest.raises(ValueError, match=r"not finite at x = 2\.0"):
        CubicSpline([0.0, 1.0, 2.0, 3.0], [0.0, 1.0, np.nan, 3.0])
