"""Decoupler, cavitation, the harmonic-balance linearization, the exact crank-slider force."""

import dataclasses
import math

import numpy as np
import pytest

import mountctl
from mountctl.engine.on_mount import shaking_force_harmonics
from mountctl.vehicle import engine_on_mount


@pytest.fixture
def decoupled(mount):
    return dataclasses.replace(mount, decoupler=mountctl.presets.assumed_decoupler())


def test_decoupler_switches_with_amplitude(mount, decoupled):
    f = np.array([8.0, 10.0, 13.0])
    small = mountctl.dynamic_stiffness(decoupled, f, 0.05e-3, harmonics=3)
    big = mountctl.dynamic_stiffness(decoupled, f, 2e-3, harmonics=3)
    plain_big = mountctl.dynamic_stiffness(mount, f, 2e-3, harmonics=3)
    # small amplitude: the plate short-circuits the track, |K*| stays near K_m, low loss
    plain_small = mountctl.dynamic_stiffness(mount, f, 0.05e-3, harmonics=3)
    assert np.all(np.abs(small.magnitude[0] / mount.k_rubber - 1) < 0.1)
    assert small.loss_angle.max() < 0.5 * plain_small.loss_angle.max()
    # large amplitude: the plate bottoms out, the track's damping takes over
    assert np.all(np.abs(big.magnitude / plain_big.magnitude - 1) < 0.1)
    assert big.loss_angle.max() > 2 * small.loss_angle.max()


def test_decoupler_linear_block_limit(decoupled):
    # inside the gap the cage force is ~0, so tiny amplitudes reproduce the closed block
    # (plate free on its membrane, laminar track) evaluated with the viscous-at-f rubber
    f = 6.0
    blk = mountctl.hydraulic_mount(decoupled, reference_frequency=f)
    w = 2 * math.pi * f
    g = blk(1j * w)
    i = blk.output_labels.index("f_base")
    k_lin = g[i, 0] + 1j * w * g[i, 1]
    k_hb = mountctl.dynamic_stiffness(decoupled, [f], 1e-7, harmonics=1).stiffness[0, 0]
    assert k_hb == pytest.approx(k_lin, rel=1e-4)


def test_cage_force_is_smooth_dead_zone():
    d = mountctl.presets.assumed_decoupler()
    x = np.linspace(-2 * d.gap, 2 * d.gap, 2001)
    f = mountctl.mount.laws.cage_force(d, x)
    assert np.allclose(f, -f[::-1])
    assert np.all(np.diff(f) >= 0)
    inside = np.abs(x) < 0.9 * d.gap
    xi = x[inside]
    bound = d.cage_stiffness * d.smoothing**2 * np.abs(xi) / (2 * (d.gap**2 - xi**2))
    assert np.all(np.abs(f[inside]) <= 1.01 * bound + 1e-12)
    far = np.abs(x) > 1.5 * d.gap
    expected = d.cage_stiffness * (np.abs(x[far]) - d.gap) * np.sign(x[far])
    assert np.allclose(f[far], expected, rtol=0.02)


def test_cavitation_flags_large_amplitude_near_track_resonance(mount):
    res = mountctl.dynamic_stiffness(mount, [3.0, 11.0], [0.1e-3, 2e-3], harmonics=3)
    assert not res.cavitation[0].any()
    assert res.cavitation[1, 1] and not res.cavitation[1, 0]
    # minimum absolute pressure = static - first-harmonic amplitude for a near-sinusoid
    one = mountctl.dynamic_stiffness(mount, [11.0], [2e-3], harmonics=1)
    assert one.min_pressure[0, 0] == pytest.approx(
        mount.static_pressure - one.chamber_pressure[0, 0], rel=1e-3
    )
    assert 100e3 < one.chamber_pressure[0, 0] < 300e3


def test_harmonic_balance_linearization_reproduces_operating_point(mount):
    for amp, f in ((0.3e-3, 8.0), (1e-3, 10.0), (2e-3, 14.0)):
        blk = mountctl.hydraulic_mount(
            mount, track="harmonic_balance", amplitude=amp, frequency=f, reference_frequency=f
        )
        w = 2 * math.pi * f
        g = blk(1j * w)
        i = blk.output_labels.index("f_base")
        k_lin = g[i, 0] + 1j * w * g[i, 1]
        k_hb = mountctl.dynamic_stiffness(mount, [f], amp).stiffness[0, 0]
        assert k_lin == pytest.approx(k_hb, rel=1e-9)


def test_exact_crank_slider_series(engine):
    lam = engine.crank_radius / engine.rod_length
    rpm = 3000.0
    f = shaking_force_harmonics(engine, [rpm], 3, "exact")[0]
    paper = engine.shaking_force_amplitude(rpm)
    # leading terms of the textbook series: A2 = lam + lam^3/4 + 15 lam^5/128 + O(lam^7)
    assert f[1].real / paper == pytest.approx(
        (lam + lam**3 / 4 + 15 * lam**5 / 128) / lam, rel=1e-4
    )
    assert f[2].real / paper == pytest.approx(-(lam**3 / 4) / lam, rel=0.1)
    # independent route: Fourier series of the piston *positions*, F_k = M_p (k w)^2 X_k
    n = 2048
    th = 2 * np.pi * np.arange(n) / n
    r, length = engine.crank_radius, engine.rod_length
    x = sum(
        r * np.cos(th + ph) + np.sqrt(length**2 - (r * np.sin(th + ph)) ** 2)
        for ph in (0, np.pi, np.pi, 0)
    )
    xk = 2 * np.fft.rfft(x) / n
    w = 2 * np.pi * rpm / 60
    for k in (1, 2, 3):
        order = 2 * k
        assert f[k] == pytest.approx(
            engine.reciprocating_mass * (order * w) ** 2 * xk[order], rel=1e-9, abs=1e-9 * paper
        )
    assert abs(f[0]) < 1e-9 * paper
    res = mountctl.engine_response(
        mountctl.presets.yim2002_mount(), engine, [300.0, 1500.0], harmonics=3, force="exact"
    )
    assert np.all(np.abs(res.force_harmonics[:, 2]) > 0)


def test_engine_on_mount_block_poles_match_rubber_closed_form(rubber, engine):
    sys = engine_on_mount(engine, rubber, rubber="elastic")
    w_n = math.sqrt(rubber.k_rubber / engine.mass)
    assert np.allclose(np.sort(np.abs(sys.poles())), [w_n, w_n])


def test_engine_response_plot(mount, engine):
    res = mountctl.engine_response(mount, engine, np.linspace(100, 1000, 10))
    axs = mountctl.engine_response_plot(res, label="hyd")
    assert axs[1].get_xlabel() == "engine speed (rpm)"
    with pytest.raises(ValueError, match="quantity"):
        mountctl.engine_response_plot(res, quantity="speed")


def test_linear_dynamic_stiffness_with_decoupler_matches_block(decoupled):
    # the exact linear answer with a decoupler equals the closed LTI block (viscous rubber
    # matched at each frequency), and the small-amplitude harmonic balance
    f = np.array([2.0, 6.0, 10.0, 25.0])
    lin = mountctl.dynamic_stiffness(decoupled, f)
    for j, fj in enumerate(f):
        blk = mountctl.hydraulic_mount(decoupled, reference_frequency=fj)
        w = 2 * math.pi * fj
        g = blk(1j * w)
        i = blk.output_labels.index("f_base")
        assert lin.stiffness[0, j] == pytest.approx(g[i, 0] + 1j * w * g[i, 1], rel=1e-9)
    hb = mountctl.dynamic_stiffness(decoupled, f, 1e-8, harmonics=1)
    assert np.allclose(hb.stiffness, lin.stiffness, rtol=1e-4)
    assert lin.stiffness[0, 0].real == pytest.approx(decoupled.k_rubber, rel=0.05)


def test_lure_plant_excitation_with_fixed_ratio(mount):
    # a displacement excitation written as x_top (order 0) and v_top = i w x_top (order 1)
    # equals the same with explicit gains; a gain of 2 doubles the response
    from mountctl.mount.blocks import hydraulic_mount
    from mountctl.mount.channels import mount_plant
    from mountctl.nonlinear.lure import LurePlant

    def build(f):
        return hydraulic_mount(
            mount, track="open", rubber="viscous", reference_frequency=f, base="fixed"
        )

    model = mount_plant(mount)
    base = LurePlant(
        build, excitation={"x_top": 0, "v_top": 1}, channels=model.channels,
        outputs=model.outputs,
    )  # fmt: skip
    pl2 = LurePlant(
        build,
        excitation={"x_top": (0, 2.0), "v_top": (1, 2.0)},
        channels=base.channels,
        outputs=base.outputs,
    )
    w = 2 * math.pi * np.array([5.0, 12.0])
    g1, g2 = base.gains(w), pl2.gains(w)
    assert np.allclose(g2[0], 2 * g1[0]) and np.allclose(g2[2], 2 * g1[2])
    assert np.allclose(g2[1], g1[1])
