"""The mount's one linear model (mountctl.mount.two_port) against independent oracles: closed
forms written here (static K_m, high-frequency K_m + K_b, the fluid resonance, the decoupler's
elimination), the python-control block's state space (the same equations evaluated over
states, with causal rubber branches and the fit's states: its poles and its
C (i omega I - A)^-1 B + D against the phasor evaluation), and NumPy complex arithmetic for the
CasADi pairs. A fresh process builds the amplitude-dependent linear block by harmonic
balance."""

from __future__ import annotations

import dataclasses
import math
import subprocess
import sys

import casadi as ca
import numpy as np
import pytest

from mountctl.mount.algebra import CasadiComplex
from mountctl.mount.blocks import hydraulic_mount
from mountctl.mount.channels import MountPlant, mount_plant
from mountctl.mount.decoupler import CageNumbers, cage_law
from mountctl.mount.laws import track_damping
from mountctl.mount.linear import linear_two_port_omega
from mountctl.mount.presets import assumed_decoupler, yim2002_mount
from mountctl.mount.track_flow import chamber_impedance
from mountctl.mount.two_port import (
    MountNumbers,
    hysteretic,
    laminar_track_damping,
    two_port,
)

T3 = yim2002_mount()
DEC = dataclasses.replace(T3, decoupler=assumed_decoupler())
MOUNTS = {
    "table3": T3,
    "decoupler": DEC,
    "cavitation_model": dataclasses.replace(T3, cavitation="model"),
    "decoupler_cavitation": dataclasses.replace(DEC, cavitation="model"),
    "unsteady_track": dataclasses.replace(T3, track_flow="unsteady"),
}


def _elastic(m):
    return dataclasses.replace(m, eta_rubber=0.0, eta_bulge=0.0)


def test_static_and_high_frequency_stiffness_are_k_m_and_k_m_plus_k_b():
    for m in (_elastic(T3), _elastic(DEC)):
        k, _, _ = linear_two_port_omega(m, np.array([0.0, 1e7]), track=0.0)
        assert k[0] == pytest.approx(m.k_rubber, rel=1e-12)
        assert k[1].real == pytest.approx(m.k_rubber + m.k_bulge, rel=1e-6)


def test_plug_flow_stiffness_is_the_closed_form():
    """K* = K_m^* + K_b^* Z_f / (K_b^* + Z_f), Z_f = -omega^2 M_e + i omega c_t (base fixed)."""
    w = 2 * math.pi * np.array([0.5, 3.0, 11.0, 17.0, 80.0])
    c = track_damping(T3)
    km = T3.k_rubber * (1 + 1j * T3.eta_rubber)
    kb = T3.k_bulge * (1 + 1j * T3.eta_bulge)
    zf = -(w**2) * T3.equivalent_fluid_mass + 1j * w * c
    k, gain, p = linear_two_port_omega(T3, w)
    assert np.allclose(k, km + kb * zf / (kb + zf), rtol=1e-13, atol=0)
    assert np.allclose(gain, kb / (kb + zf), rtol=1e-13, atol=0)
    assert np.allclose(p, -kb * zf / (kb + zf) / T3.chamber_area, rtol=1e-13, atol=0)


def test_decoupler_stiffness_is_the_eliminated_plate():
    """The plate eliminated by hand: X_c / X = K_b / (K_b + Z_f (1 + lambda^2 K_b / Z_d))."""
    d = DEC.decoupler
    w = 2 * math.pi * np.array([2.0, 9.0, 31.0, 140.0])
    lam = d.area / DEC.chamber_area
    kb = DEC.k_bulge * (1 + 1j * DEC.eta_bulge)
    zf = -(w**2) * DEC.equivalent_fluid_mass + 1j * w * track_damping(DEC)
    zd = d.stiffness - w**2 * d.mass + 1j * w * d.damping  # the plate free in its gap
    numbers = MountNumbers.of(DEC, 0.0)
    res = two_port(numbers, w, track_damping=track_damping(DEC), cage=True)
    xc = kb / (kb + zf * (1 + lam**2 * kb / zd))
    assert np.allclose(res.x_chamber["x_top"], xc, rtol=1e-12, atol=0)
    km = DEC.k_rubber * (1 + 1j * DEC.eta_rubber)
    assert np.allclose(res.f_base["x_top"], km + zf * xc, rtol=1e-12, atol=0)


def test_fluid_resonance_is_a_pole_of_the_block_and_of_the_model():
    m = _elastic(T3)
    wf = math.sqrt(m.k_bulge / m.equivalent_fluid_mass)
    assert wf / (2 * math.pi) == pytest.approx(m.fluid_resonance_hz, rel=1e-14)
    block = hydraulic_mount(m, track=0.0, rubber="elastic", base="fixed")
    poles = np.linalg.eigvals(np.asarray(block.A))
    assert np.max(poles.imag) == pytest.approx(wf, rel=1e-12)
    res = two_port(MountNumbers.of(m), np.array([wf * (1 - 1e-9), wf * (1 + 1e-9)]))
    xc = res.x_chamber["x_top"]  # X_c / X = K_b / (K_b - omega^2 M_e) changes sign there
    assert xc[0].real > 1e8 and xc[1].real < -1e8


def _block_response(block, w):
    a, b, c, d = (np.asarray(x, float) for x in (block.A, block.B, block.C, block.D))
    return c @ np.linalg.solve(1j * w * np.eye(a.shape[0]) - a, b + 0j) + d


@pytest.mark.parametrize("key", sorted(MOUNTS))
def test_plant_gains_are_the_open_block_at_its_matched_frequency(key):
    """The python-control block with its viscous rubber matched at f is K (1 + i eta) at f;
    its state-space response there (an independent assembly of the same equations) gives the
    model's open gains (the unsteady track: the block's rational fit against the model with
    the same fit)."""
    mount = MOUNTS[key]
    plant = MountPlant(mount)
    for f in (0.7, 11.0, 47.0, 350.0):
        w = 2 * math.pi * f
        plug = dataclasses.replace(mount, track_flow="quasi_steady")
        block = hydraulic_mount(
            mount if mount.track_flow == "unsteady" else plug, track="open", rubber="viscous",
            reference_frequency=f, base="fixed",
        )  # fmt: skip
        g = _block_response(block, w)
        ins, outs = list(block.input_labels), list(block.output_labels)
        col = g[:, ins.index("x_top")] + 1j * w * g[:, ins.index("v_top")]
        if mount.track_flow == "unsteady":
            numbers = plant._numbers
            fluid = chamber_impedance(mount, np.array([w]), fit=True)
            # the block's fit carries the laminar loss; the plant's law channel does not
            model = two_port(numbers, np.array([w]), fluid=fluid, inputs=["x_top", "f_track"])
            gz = [getattr(model, n)["x_top"][0] for n in plant.outputs]
            assert np.allclose(gz, col[[outs.index(n) for n in plant.outputs]], rtol=1e-11)
            continue
        g_yw, g_yu, g_zw, g_zu = plant.gains([w])
        iy = [outs.index(c.output) for c in plant.channels]
        iu = [ins.index(c.input) for c in plant.channels]
        iz = [outs.index(n) for n in plant.outputs]
        for mine, theirs in ((g_yw[0], col[iy]), (g_zw[0], col[iz])):
            assert np.allclose(mine, theirs, rtol=1e-11, atol=1e-11 * np.abs(theirs).max())
        for mine, theirs in ((g_yu[0], g[np.ix_(iy, iu)]), (g_zu[0], g[np.ix_(iz, iu)])):
            assert np.allclose(mine, theirs, rtol=1e-11, atol=1e-11 * np.abs(theirs).max())


def test_closed_block_equals_the_frequency_response_with_a_causal_rubber():
    for mount in (T3, DEC, dataclasses.replace(T3, track_flow="unsteady")):
        w = 2 * math.pi * np.array([1.0, 8.0, 30.0])
        k, _, _ = linear_two_port_omega(mount, w, rubber="prony")
        block = hydraulic_mount(mount, rubber="prony", base="fixed")
        outs, ins = list(block.output_labels), list(block.input_labels)
        for wi, ki in zip(w, k, strict=True):
            g = _block_response(block, wi)
            kb = g[outs.index("f_base"), ins.index("x_top")]
            kb = kb + 1j * wi * g[outs.index("f_base"), ins.index("v_top")]
            assert kb == pytest.approx(ki, rel=1e-11)


def test_mean_gain_is_elastic():
    g_yw, _, g_zw, _ = mount_plant(T3).gains([0.0])
    assert g_zw[0, 0] == T3.k_rubber and g_yw[0, 0] == 0.0  # no hysteresis at the mean


def test_laminar_damping_is_poiseuille_in_chamber_coordinates():
    """32 mu L / D^2 per track velocity (f Re = 64), times (A_c/A_t)^2 and A_t."""
    mu = T3.density * T3.viscosity
    steady = 32 * mu * T3.track_length / T3.track_diameter**2 * T3.track_area
    assert laminar_track_damping(T3) == pytest.approx(steady * T3.area_ratio**2, rel=1e-14)
    laminar = dataclasses.replace(T3, friction="laminar")
    assert track_damping(laminar) == pytest.approx(laminar_track_damping(T3), rel=1e-15)


def test_casadi_pairs_are_complex_arithmetic():
    rng = np.random.default_rng(3)
    a, b = rng.normal(size=2) + 1j * rng.normal(size=2)
    ca_, cb = CasadiComplex(a.real, a.imag), CasadiComplex(b.real, b.imag)
    for mine, ref in (
        (ca_ + cb, a + b), (ca_ - cb, a - b), (ca_ * cb, a * b), (ca_ / cb, a / b),
        (2.0 - ca_, 2.0 - a), (3.0 / cb, 3.0 / b), (-ca_ * 2.0, -a * 2.0),
    ):  # fmt: skip
        assert complex(mine.re, mine.im) == pytest.approx(ref, rel=1e-15)


def test_the_model_on_casadi_symbols_is_the_model_on_numpy():
    numbers, p, dec = MountNumbers.symbols(True)
    w = ca.SX.sym("w")
    res = two_port(numbers, w, rubber=hysteretic(1.0), inputs=["x_top", "f_track", "f_cage"])
    out = [res.f_base[k] for k in ("x_top", "f_track", "f_cage")]
    fn = ca.Function("k", [w, p, dec], [ca.vertcat(*[ca.vertcat(z.re, z.im) for z in out])])
    ref_numbers = MountNumbers.of(DEC, 1234.0)
    ref = two_port(ref_numbers, np.array([70.0]), inputs=["x_top", "f_track", "f_cage"])
    got = np.asarray(fn(70.0, ref_numbers.vector(), ref_numbers.decoupler_vector())).ravel()
    want = [ref.f_base[k][0] for k in ("x_top", "f_track", "f_cage")]
    assert np.allclose(got[0::2] + 1j * got[1::2], want, rtol=1e-13)


def test_harmonic_balance_track_in_a_fresh_process():
    code = (
        "import mountctl\n"
        "m = mountctl.presets.yim2002_mount()\n"
        "sys_ = mountctl.hydraulic_mount(m, track='harmonic_balance', amplitude=1e-3, "
        "frequency=10)\n"
        "print(sys_.nstates)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert int(out.stdout.split()[-1]) >= 2


def test_the_cage_law_reads_its_numbers_by_name():
    d = assumed_decoupler()
    law = cage_law(d)
    assert law.params == CageNumbers(d.gap, d.smoothing, d.cage_stiffness)
    x = np.linspace(-3 * d.gap, 3 * d.gap, 13)

    def s(y):  # the smooth ramp of the dead zone, written here
        return 0.5 * (y + np.sqrt(y * y + d.smoothing**2))

    expected = d.cage_stiffness * (s(x - d.gap) - s(-x - d.gap))
    assert np.allclose(law(x), expected, rtol=1e-12, atol=1e-12 * d.cage_stiffness * d.gap)
    # rebuilt from its vector, as a compiled kernel does
    assert np.allclose(law.evaluate(x, law.values), expected, rtol=1e-12)
