"""The plant's gains from one eigen-decomposition (mountctl.nonlinear.modal) against a direct
LU solve written here at each frequency, and against closed-form resolvents of a defective
and a nearly defective A, where the modal form must fall back to the solve."""

import dataclasses
import math

import control as ct
import numpy as np
import pytest

from mountctl.engine.on_mount import engine_on_mount
from mountctl.engine.presets import yim2002_engine
from mountctl.mount.blocks import hydraulic_mount
from mountctl.mount.channels import block_channels, nonlinear_channels
from mountctl.mount.presets import assumed_decoupler, yim2002_mount
from mountctl.nonlinear import modal
from mountctl.nonlinear.lure import Channel, LurePlant


def _direct_gains(plant, omega):
    """Each frequency's system rebuilt with the rubber matched there (none at 0) and
    C (i omega I - A)^-1 B + D by np.linalg.solve, then the plant's rows and columns."""
    out = []
    for w in omega:
        sys = plant._build(w / (2 * math.pi) if w > 0 else 1e12)
        a, b, c, d = (np.asarray(m, dtype=float) for m in (sys.A, sys.B, sys.C, sys.D))
        g = c @ np.linalg.solve(1j * w * np.eye(a.shape[0]) - a, b + 0j) + d
        ins, outs = list(sys.input_labels), list(sys.output_labels)
        iw = [ins.index(n) for n in plant.excitation]
        spec = [v if isinstance(v, tuple) else (v, 1.0) for v in plant.excitation.values()]
        col = sum(g[:, i] * k * (1j * w) ** o for i, (o, k) in zip(iw, spec, strict=True))
        iu = [ins.index(ch.input) for ch in plant.channels]
        iy = [outs.index(ch.output) for ch in plant.channels]
        iz = [outs.index(n) for n in plant.outputs]
        out.append((col[iy], g[np.ix_(iy, iu)], col[iz], g[np.ix_(iz, iu)]))
    return [np.array(x) for x in zip(*out, strict=True)]


def _block_plant(mount):
    """The Lur'e plant on the mount's python-control block (open channels, base fixed)."""
    return LurePlant(
        lambda f: hydraulic_mount(
            mount, track="open", rubber="viscous", reference_frequency=f, base="fixed"
        ),
        excitation={"x_top": 0, "v_top": 1},
        channels=nonlinear_channels(mount),
        outputs=["f_base", "p_chamber", "x_chamber"],
    )


def _engine_block_plant(mount, engine):
    """The Lur'e plant on the python-control system of the engine on the mount."""
    return LurePlant(
        lambda f: engine_on_mount(
            engine, mount, track="open", rubber="viscous", reference_frequency=f
        ),
        excitation={"f_engine": 0},
        channels=block_channels(mount, "mount"),
        outputs=["z_engine", "f_mount", "p_chamber"],
    )


def _plants():
    hyd = yim2002_mount()
    dec = dataclasses.replace(hyd, decoupler=assumed_decoupler())
    return {
        "hydraulic (2 states, rank-1 rubber)": _block_plant(hyd),
        "decoupler (4 states)": _block_plant(dec),
        "engine on a decoupler mount (6 states, rank-2 rubber)": _engine_block_plant(
            dec, yim2002_engine()
        ),
    }


@pytest.mark.parametrize("name", list(_plants()))
def test_modal_gains_equal_the_direct_solve(name):
    plant = _plants()[name]
    assert plant._reduced()["family"].modal is not None  # the modal path is the one tested
    omega = 2 * math.pi * np.array([0.0, 0.7, 3.0, 11.1, 19.7, 47.0, 150.0])
    fast, ref = plant.gains(omega), _direct_gains(plant, omega)
    for g, r in zip(fast, ref, strict=True):
        assert np.abs(g - r).max() <= 1e-12 * np.abs(r).max()


def test_frequencies_failing_the_backward_error_are_solved_directly(monkeypatch):
    plant = _block_plant(yim2002_mount())
    omega = 2 * math.pi * np.linspace(1.0, 50.0, 9)
    calls = []
    direct = modal._direct

    def counted(*args):
        calls.append(args[4].size)
        return direct(*args)

    monkeypatch.setattr(modal, "_direct", counted)
    plant.gains(omega)
    assert calls == []  # well conditioned: no frequency redone
    monkeypatch.setattr(modal, "BACKWARD_TOL", 0.0)
    redone = plant.gains(omega)
    assert calls == [omega.size]
    for g, r in zip(redone, _direct_gains(plant, omega), strict=True):
        assert np.abs(g - r).max() <= 1e-12 * np.abs(r).max()


@pytest.mark.parametrize("eps", [0.0, 1e-10])
def test_defective_state_matrix_falls_back_to_the_solve(eps):
    # A = [[-1, 1], [0, -1 - eps]]: a Jordan block (eps = 0) or nearly one, whose eigenvector
    # matrix is singular or has cond ~ 1/eps; the resolvent is upper triangular in closed form
    a = np.array([[-1.0, 1.0], [0.0, -1.0 - eps]])
    sys = ct.ss(a, np.eye(2), np.eye(2), 0, inputs=["f", "u"], outputs=["x", "y"])
    plant = LurePlant(
        sys, excitation={"f": 0}, channels=[Channel("u", "y", lambda y: y, 1.0)], outputs=["x"]
    )
    assert plant._reduced()["family"].modal is None
    omega = np.array([0.0, 0.5, 2.0, 30.0])
    s = 1j * omega
    g_yw, g_yu, g_zw, g_zu = plant.gains(omega)
    p, q = 1.0 / (s + 1.0), 1.0 / (s + 1.0 + eps)
    assert np.allclose(g_zw[:, 0], p, rtol=1e-14, atol=0)  # x per f: (sI - A)^-1_00
    assert np.allclose(g_zu[:, 0, 0], p * q, rtol=1e-14, atol=0)  # x per u: (sI - A)^-1_01
    assert np.allclose(g_yu[:, 0, 0], q, rtol=1e-14, atol=0)  # y per u: (sI - A)^-1_11
    assert np.all(g_yw == 0)


@pytest.mark.parametrize("rank", [0, 1, 2])
def test_affine_family_solve_against_lu(rank):
    rng = np.random.default_rng(7 + rank)
    nx, nb = 5, 3
    a0 = rng.normal(size=(nx, nx)) - 3 * np.eye(nx)
    a1 = rng.normal(size=(nx, rank)) @ rng.normal(size=(rank, nx))
    b0, b1 = rng.normal(size=(nx, nb)), rng.normal(size=(nx, nb))
    form = modal.affine_modal(a0, a1, b0, b1)
    assert form is not None and form.u.shape[1] == rank
    omega = np.linspace(0.0, 20.0, 11)
    d = np.linspace(-0.3, 0.4, 11)
    x = modal.solve_shifted(form, a0, a1, b0, b1, omega, d)
    for n in range(omega.size):
        m = 1j * omega[n] * np.eye(nx) - (a0 + d[n] * a1)
        ref = np.linalg.solve(m, b0 + d[n] * b1 + 0j)
        assert np.abs(x[:, n] - ref).max() <= 1e-12 * np.abs(ref).max()


def test_full_rank_variation_and_no_states_use_the_solve():
    rng = np.random.default_rng(3)
    a0, a1 = rng.normal(size=(3, 3)), rng.normal(size=(3, 3))
    b = rng.normal(size=(3, 2))
    assert modal.affine_modal(a0, a1, b, b) is None  # full rank: Woodbury saves nothing
    assert modal.affine_modal(np.zeros((0, 0)), np.zeros((0, 0)), b[:0], b[:0]) is None


def test_pole_on_the_imaginary_axis_is_named():
    sys = ct.ss([[0.0, 1.0], [-4.0, 0.0]], [[0.0], [1.0]], [[1.0, 0.0]], 0, inputs=["f"],
                outputs=["x"])  # fmt: skip
    plant = LurePlant(sys, excitation={"f": 0}, channels=[], outputs=["x"])
    with pytest.raises(ValueError, match="singular at one of the harmonic frequencies"):
        plant.gains([1.0, 2.0])
