"""The engine on the mount from the mount's one model (EnginePlant) against the python-control
interconnection of the engine and the mount block, and its orbits' Floquet multipliers on the
unsteady track's causal block against a DOP853 integration of the variational equation."""

import dataclasses
import math
import warnings

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from mountctl.engine.on_mount import (
    EnginePlant,
    engine_on_mount,
    engine_plant,
    engine_response,
    shaking_force_harmonics,
)
from mountctl.engine.presets import yim2002_engine
from mountctl.mount.channels import block_channels
from mountctl.mount.presets import assumed_decoupler, yim2002_mount, yim2002_rubber_mount
from mountctl.mount.track_flow import track_elements
from mountctl.nonlinear import LurePlant, solve_periodic
from mountctl.warnings import CavitationWarning

ENGINE = yim2002_engine()


def _mounts():
    m = yim2002_mount()
    return {
        "plug flow": m,
        "unsteady track": dataclasses.replace(m, track_flow="unsteady"),
        "decoupler": dataclasses.replace(m, decoupler=assumed_decoupler()),
        "cavitation model": dataclasses.replace(m, cavitation="model"),
        "rubber mount": yim2002_rubber_mount(),
    }


def _interconnected(mount, track_flow=None):
    """The Lur'e plant on engine_on_mount's python-control system (viscous rubber matched at
    each harmonic); an unsteady track as the plug-flow block plus its exact impedance."""
    hyd = hasattr(mount, "track_flow")
    block = dataclasses.replace(mount, track_flow="quasi_steady") if hyd else mount
    return LurePlant(
        lambda f: engine_on_mount(ENGINE, block, track="open" if hyd else "small_amplitude",
                                  rubber="viscous", reference_frequency=f),
        excitation={"f_engine": 0},
        channels=block_channels(mount, "mount"),
        outputs=["z_engine", "f_mount", *(["p_chamber"] if hyd else [])],
        elements=track_elements(mount, "mount") if hyd else (),
    )  # fmt: skip


@pytest.mark.parametrize("name", list(_mounts()))
def test_gains_equal_the_interconnected_system(name):
    mount = _mounts()[name]
    omega = 2 * math.pi * np.array([0.0, 3.0, 11.1, 19.7, 47.0, 150.0, 400.0])
    fast = EnginePlant(mount, ENGINE).gains(omega)
    ref = _interconnected(mount).gains(omega)
    for g, r in zip(fast, ref, strict=True):
        assert g.shape == r.shape
        if r.size:
            assert np.abs(g - r).max() <= 1e-10 * np.abs(r).max()


def test_default_build_is_the_one_model_and_cached():
    m = yim2002_mount()
    assert isinstance(engine_plant(m, ENGINE), EnginePlant)
    assert engine_plant(m, ENGINE) is engine_plant(m, ENGINE)


@pytest.mark.parametrize("name", ["unsteady track", "decoupler"])
def test_causal_matrices_equal_the_interconnected_block(name):
    """A, B_u, C_y, D_yu against engine_on_mount(track="open", rubber="viscous") with the
    track's rational fit, through their transfer functions (state order aside)."""
    mount = _mounts()[name]
    plant = EnginePlant(mount, ENGINE)
    f_ref = 23.0
    a, bu, cy, dyu = plant.channel_matrices(f_ref)
    sys = engine_on_mount(ENGINE, mount, track="open", rubber="viscous", reference_frequency=f_ref)
    ins, outs = list(sys.input_labels), list(sys.output_labels)
    iu = [ins.index(c.input) for c in plant.channels]
    iy = [outs.index(c.output) for c in plant.channels]
    ra, rb, rc, rd = (np.asarray(x, float) for x in (sys.A, sys.B, sys.C, sys.D))
    assert a.shape == ra.shape
    ev = np.sort_complex(np.linalg.eigvals(a))
    assert np.allclose(ev, np.sort_complex(np.linalg.eigvals(ra)), rtol=1e-9, atol=1e-9)
    for s in (2j * math.pi * 5.0, 2j * math.pi * 60.0, -3.0 + 40j):
        g = cy @ np.linalg.solve(s * np.eye(a.shape[0]) - a, bu) + dyu
        r = rc[iy] @ np.linalg.solve(s * np.eye(ra.shape[0]) - ra, rb[:, iu]) + rd[np.ix_(iy, iu)]
        assert np.allclose(g, r, rtol=1e-9, atol=1e-12 * np.abs(r).max(initial=1.0))


def test_unsteady_multipliers_against_variational_integration():
    """engine_response's multipliers on an unsteady track (its causal block: the Womersley
    fit's states, not the plug-flow block's) against DOP853 on dx' = J(t) dx, J from the
    python-control system of the engine on the fitted block and central differences of the
    law along the balance's orbit."""
    mount = dataclasses.replace(yim2002_mount(), track_flow="unsteady")
    rpm, h = 1500.0, 5
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", CavitationWarning)
        res = engine_response(mount, ENGINE, [rpm], h)
    f = 2 * rpm / 60
    w_in = shaking_force_harmonics(ENGINE, np.array([rpm]), h, "paper")[None]
    sol = solve_periodic(engine_plant(mount, ENGINE), [f], w_in, h)
    sys = engine_on_mount(ENGINE, mount, track="open", rubber="viscous", reference_frequency=f)
    ins, outs = list(sys.input_labels), list(sys.output_labels)
    a, b, c, d = (np.asarray(x, float) for x in (sys.A, sys.B, sys.C, sys.D))
    ch = block_channels(mount, "mount")[0]
    bu, cy = b[:, ins.index(ch.input)], c[outs.index(ch.output)]
    assert d[outs.index(ch.output), ins.index(ch.input)] == 0
    y = sol.y[0, 0, :, 0]
    k = np.arange(y.size)
    n = a.shape[0]
    assert n == res.floquet_multipliers.shape[-1] == 8  # 2 mount, 4 fit, 2 engine states

    def rhs(t, s):
        v = float(np.real(np.exp(2j * math.pi * f * k * t) @ y))
        dv = 1e-7 * abs(v) + 1e-12
        slope = (ch.law(v + dv) - ch.law(v - dv)) / (2 * dv)
        return ((a + slope * np.outer(bu, cy)) @ s.reshape(n, n)).ravel()

    s = solve_ivp(rhs, (0, 1 / f), np.eye(n).ravel(), "DOP853", rtol=1e-11, atol=1e-13)
    ref = np.linalg.eigvals(s.y[:, -1].reshape(n, n))
    ref = ref[np.argsort(-np.abs(ref))]
    mu = res.floquet_multipliers[0]
    assert res.stable[0]
    assert np.abs(mu[:6]) == pytest.approx(np.abs(ref[:6]), rel=0, abs=1e-4)
