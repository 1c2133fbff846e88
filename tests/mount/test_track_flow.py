"""Unsteady laminar (Womersley) track flow: the impedance, its fit, the blocks and the balance.

Oracles: the limits of Womersley's solution (Poiseuille's resistance and 4/3 of the plug
inertance at low Womersley number, the plug inertance and the Stokes-layer resistance at high),
Bessel functions from their integral representation (written here), an a-priori bound of the
fit's error through the stiffness formula, and the small-amplitude limit of the balance.
"""

import dataclasses
import math
import warnings

import control as ct
import numpy as np
import pytest
import scipy.special
from scipy.integrate import solve_ivp

from mountctl.mount.blocks import hydraulic_mount
from mountctl.mount.channels import nonlinear_channels
from mountctl.mount.laws import track_damping, track_law
from mountctl.mount.presets import yim2002_mount
from mountctl.mount.stiffness import dynamic_stiffness
from mountctl.mount.track_flow import (
    FIT_SIGMA_MAX,
    chamber_impedance,
    fit_impedance,
    impedance_ratios,
    laminar_breakdown,
    stokes_reynolds_number,
    track_impedance,
    womersley_number,
)
from mountctl.nonlinear.harmonic_balance import solve_periodic
from mountctl.nonlinear.lure import Channel, FrequencyElement, LurePlant, lure_partition
from mountctl.studies.beyond_paper import track_flow as study
from mountctl.warnings import CavitationWarning

QUASI = yim2002_mount()
UNSTEADY = dataclasses.replace(QUASI, track_flow="unsteady")
A = 0.5 * QUASI.track_diameter
R0 = 8 * QUASI.density * QUASI.viscosity * QUASI.track_length / (QUASI.track_area * A**2)
L_PLUG = QUASI.density * QUASI.track_length / QUASI.track_area


def _bessel(n, z, samples=256):
    """J_n(z) = (1/2 pi) int_0^2pi cos(n t - z sin t) dt, periodic trapezoid (complex z)."""
    t = 2 * np.pi * np.arange(samples) / samples
    return np.mean(np.cos(n * t[:, None] - np.outer(np.sin(t), np.atleast_1d(z))), axis=0)


def _womersley_z(mount, omega):
    """Womersley's Z = i omega rho L / (A (1 - 2 J1(ka) / (ka J0(ka)))), from _bessel."""
    ka = np.sqrt(-1j * omega / mount.viscosity) * 0.5 * mount.track_diameter
    f = 1 - 2 * _bessel(1, ka) / (ka * _bessel(0, ka))
    return 1j * omega * mount.density * mount.track_length / (mount.track_area * f)


def _omega(wo):
    return np.asarray(wo) ** 2 * QUASI.viscosity / A**2


def test_low_womersley_limits():
    w = _omega([1e-3, 1e-2])
    z = track_impedance(QUASI, w)
    assert np.allclose(z.real, R0, rtol=1e-9)
    assert np.allclose(z.imag / w, 4 / 3 * L_PLUG, rtol=1e-4)
    assert track_impedance(QUASI, 0.0) == pytest.approx(R0, rel=1e-14)


def test_high_womersley_limits():
    # Stokes layer: Z ~ i omega rho L / A (1 + 2 / (k a)): inertance 1 + sqrt(2)/Wo, and the
    # resistance Wo / (4 sqrt 2) of Poiseuille's
    wo = np.array([300.0, 3000.0])
    z = track_impedance(QUASI, _omega(wo))
    inert = z.imag / _omega(wo) / L_PLUG
    assert np.allclose(inert - 1, np.sqrt(2) / wo, rtol=0.02)
    assert np.allclose(z.real / R0, wo / (4 * np.sqrt(2)), rtol=0.02)
    assert np.all(np.isfinite(track_impedance(QUASI, _omega(1e6))))  # no overflow


@pytest.mark.parametrize("wo", [2.0, 5.0, 9.0, 14.0])
def test_intermediate_womersley_against_bessel_integral(wo):
    w = _omega(wo)
    assert track_impedance(QUASI, w) == pytest.approx(_womersley_z(QUASI, w)[0], rel=1e-10)


def test_impedance_ratios_and_womersley_number():
    r, i = impedance_ratios([0.0, 1e-3, 1e4])
    assert r[0] == 1.0 and i[0] == pytest.approx(4 / 3) and i[1] == pytest.approx(4 / 3)
    assert i[2] == pytest.approx(1.0, abs=2e-4)
    f = 11.0
    assert womersley_number(QUASI, f) == pytest.approx(A * math.sqrt(2 * math.pi * f / 1.8e-6))
    with pytest.raises(ValueError, match="omega"):
        track_impedance(QUASI, -1.0)


def test_rational_fit_within_one_percent():
    # the Table 3 band, and the fit's whole dimensionless range for other designs
    for w in (
        2 * np.pi * np.geomspace(0.1, 200.0, 1000),
        np.geomspace(1e-3, FIT_SIGMA_MAX, 1000) * QUASI.viscosity / A**2,
    ):
        exact, fit = _womersley_z(QUASI, w), fit_impedance(QUASI, w)
        assert np.max(np.abs(fit.real / exact.real - 1)) < 0.01
        assert np.max(np.abs(fit.imag / exact.imag - 1)) < 0.01


def test_linear_stiffness_is_the_exact_formula():
    f = np.array([2.0, 9.0, 11.0, 30.0])
    w = 2 * np.pi * f
    zf = 1j * w * QUASI.chamber_area**2 * _womersley_z(QUASI, w)
    km = QUASI.k_rubber * (1 + 1j * QUASI.eta_rubber)
    kb = QUASI.k_bulge * (1 + 1j * QUASI.eta_bulge)
    k = dynamic_stiffness(UNSTEADY, f).complex[0]
    assert np.allclose(k, km + kb * zf / (kb + zf), rtol=1e-10)
    assert np.allclose(chamber_impedance(UNSTEADY, w), zf, rtol=1e-10)


def test_block_state_space_realizes_the_fit():
    f = np.geomspace(0.5, 200.0, 40)
    w = 2 * np.pi * f
    block = hydraulic_mount(UNSTEADY, rubber="elastic", base="fixed")
    assert len([s for s in block.state_labels if s.startswith("x_track_fit")]) == 4
    k_block = ct.frequency_response(block, w).complex[1, 0]
    kb, km = UNSTEADY.k_bulge, UNSTEADY.k_rubber
    zfit = 1j * w * UNSTEADY.chamber_area**2 * fit_impedance(UNSTEADY, w)
    assert np.allclose(k_block, km + kb * zfit / (kb + zfit), rtol=1e-10)
    # against the exact K*: the a-priori bound |dK/dZ_f| |dZ_f| with |dZ_f| <= 1 % (|Re| + |Im|)
    zf = 1j * w * UNSTEADY.chamber_area**2 * _womersley_z(UNSTEADY, w)
    exact = km + kb * zf / (kb + zf)
    bound = np.abs(kb**2 / (kb + zf) ** 2) * 0.01 * (np.abs(zf.real) + np.abs(zf.imag))
    assert np.all(np.abs(k_block - exact) <= bound)
    assert np.max(np.abs(k_block / exact - 1)[f > 20]) < 1e-3


@pytest.mark.parametrize("harmonics", [1, 3])
def test_balance_at_small_amplitude_is_the_exact_linear_stiffness(harmonics):
    f = np.array([5.0, 9.5, 11.0, 20.0])
    hb = dynamic_stiffness(UNSTEADY, f, amplitude=1e-12, harmonics=harmonics).complex[0]
    lin = dynamic_stiffness(UNSTEADY, f).complex[0]
    assert np.max(np.abs(hb / lin - 1)) < 1e-6


def test_unsteady_loss_law_drops_the_laminar_part():
    lam = (
        32
        * QUASI.density
        * QUASI.viscosity
        * QUASI.track_length
        * QUASI.chamber_area**2
        / (QUASI.track_diameter**2 * QUASI.track_area)
    )
    v = np.array([-0.05, 1e-4, 0.02, 0.2])
    assert np.allclose(track_law(UNSTEADY)(v), track_law(QUASI)(v) - lam * v, rtol=1e-12)
    assert track_damping(QUASI) == pytest.approx(lam)
    assert track_damping(UNSTEADY) == 0.0
    const = dataclasses.replace(UNSTEADY, friction=0.04)  # a constant f stays as it is
    assert np.allclose(
        track_law(const)(v), track_law(dataclasses.replace(QUASI, friction=0.04))(v)
    )


def test_large_amplitude_exact_element_against_the_fit_block():
    # the balance with the exact impedance (frequency element on the plug-flow block) against
    # the balance of the block carrying the fit's states: the same physics to the fit's 1 %
    f = np.array([6.0, 9.0, 11.0, 15.0])
    fit_plant = LurePlant(
        lambda f_ref: hydraulic_mount(
            UNSTEADY, track="open", rubber="viscous", reference_frequency=f_ref
        ),
        excitation={"x_top": 0, "v_top": 1},
        channels=nonlinear_channels(UNSTEADY),
        outputs=["f_base"],
    )
    x = 1e-3
    forcing = np.zeros((1, f.size, 2), complex)
    forcing[..., 1] = -1j * x
    k_fit = solve_periodic(fit_plant, f, forcing, 3).z[0, :, 1, 0] / (-1j * x)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", CavitationWarning)
        k_exact = dynamic_stiffness(UNSTEADY, f, amplitude=x, harmonics=3).complex[0]
        k_quasi = dynamic_stiffness(QUASI, f, amplitude=x, harmonics=3).complex[0]
    assert np.max(np.abs(k_fit / k_exact - 1)) < 0.01
    assert np.max(np.abs(k_quasi / k_exact - 1)) > 0.01  # the effect is larger than that


def test_frequency_element_equals_a_state_space_damper():
    # a mass on a spring; a damper c closed as an element equals the damper in the matrices
    k, m, c = 100.0, 1.0, 3.0
    sys = ct.ss([[0, 1], [-k / m, 0]], [[0, 0], [1 / m, -1 / m]], [[1, 0], [0, 1]], 0,
                inputs=["f", "f_d"], outputs=["x", "v"])  # fmt: skip
    damped = ct.ss([[0, 1], [-k / m, -c / m]], [[0], [1 / m]], [[1, 0]], 0)
    el = FrequencyElement("f_d", "v", lambda w: np.full(w.shape, c, complex))
    plant = LurePlant(sys, excitation={"f": 0}, channels=[], outputs=["x"], elements=[el])
    w = np.array([0.0, 3.0, 7.0, 40.0])
    _, _, g_zw, _ = plant.gains(w)
    assert np.allclose(g_zw[:, 0], np.ravel(ct.frequency_response(damped, w).complex), rtol=1e-12)
    with pytest.raises(ValueError, match="FrequencyElement"):
        LurePlant(sys, excitation={"f": 0}, channels=[], outputs=["x"],
                  elements=[FrequencyElement("nope", "v", abs)])  # fmt: skip
    nl = Channel("f_d", "v", lambda v: 0.0 * v, 0.0, True)
    LurePlant(sys, excitation={"f": 0}, channels=[nl], outputs=["x"], elements=[el])


def test_stokes_reynolds_number_closed_form():
    v, f = 0.01, 10.0
    u = QUASI.area_ratio * v
    delta = math.sqrt(2 * QUASI.viscosity / (2 * math.pi * f))
    assert stokes_reynolds_number(QUASI, v, f) == pytest.approx(u * delta / QUASI.viscosity)


def test_quasi_steady_default_unchanged():
    assert QUASI.track_flow == "quasi_steady"
    f = np.array([5.0, 11.0])
    w = 2 * np.pi * f
    zf = -(w**2) * QUASI.equivalent_fluid_mass + 1j * w * track_damping(QUASI)
    km = QUASI.k_rubber * (1 + 1j * QUASI.eta_rubber)
    kb = QUASI.k_bulge * (1 + 1j * QUASI.eta_bulge)
    k = dynamic_stiffness(QUASI, f).complex[0]
    assert np.allclose(k, km + kb * zf / (kb + zf), rtol=1e-12)
    assert "x_track_fit0" not in hydraulic_mount(QUASI).state_labels


def test_study_quick():
    res = study.compute(quick=True)
    q, u = res.peak_loss_angle
    assert q == pytest.approx(74.9, abs=0.05)  # today's small-amplitude peak
    assert u < q - 10
    assert res.womersley_at_resonance == pytest.approx(9.34, abs=0.01)
    out = study.summary(res)
    assert all(k.startswith("beyond_paper.track_flow.") for k in out)
    assert all(math.isfinite(v) for v in out.values())
    text = "\n".join(study.report(res))
    assert all(name in text for name in study.FIGURES)


def test_laminar_breakdown_flags():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", CavitationWarning)
        res = dynamic_stiffness(UNSTEADY, [3.0, 11.0], amplitude=[1e-5, 2e-3])
    flags = laminar_breakdown(res)
    v_c = abs(res.chamber_gain[1, 1]) * 2e-3 * 2 * math.pi * 11.0
    u, delta = QUASI.area_ratio * v_c, math.sqrt(QUASI.viscosity / (math.pi * 11.0))
    assert flags[1, 1] == (u * delta / QUASI.viscosity > 500)
    assert flags[1, 1] and not flags[0].any()
    assert not laminar_breakdown(dynamic_stiffness(UNSTEADY, [11.0])).any()


def test_causal_linear_stiffness_is_the_blocks():
    f = np.array([3.0, 10.0, 40.0])
    lin = dynamic_stiffness(UNSTEADY, f, rubber="elastic").complex[0]
    block = hydraulic_mount(UNSTEADY, rubber="elastic", base="fixed")
    k_block = ct.frequency_response(block, 2 * np.pi * f).complex[1, 0]
    assert np.allclose(lin, k_block, rtol=1e-10)


@pytest.mark.slow
def test_time_integration_of_the_fit_block_against_the_balance():
    # brute force: the fit block with the nonlinear law integrated over 20 periods (elastic
    # rubber, so both sides have the same linear part), its last period's first harmonic
    # against the balance of the same block (to the integration's accuracy) and of the exact
    # impedance (to the fit's)
    mount = dataclasses.replace(UNSTEADY, eta_rubber=0.0, eta_bulge=0.0)
    f, x = 10.0, 1e-3
    w = 2 * np.pi * f
    block = hydraulic_mount(mount, track="open", rubber="elastic", base="fixed")
    chans = nonlinear_channels(mount)
    part = lure_partition(block, excitation=["x_top", "v_top"], channels=chans, outputs=["f_base"])
    law = chans[0].law

    def rhs(t, s):
        exc = np.array([x * np.sin(w * t), x * w * np.cos(w * t)])
        u = law(part.c_y @ s + part.d_yw @ exc)
        return part.a @ s + part.b_w @ exc + part.b_u @ np.atleast_1d(u)

    n_per, n = 20, 256
    t_end = n_per / f
    t = t_end - 1 / f + np.arange(n) / (n * f)
    sol = solve_ivp(rhs, (0, t_end), np.zeros(part.a.shape[0]), t_eval=t, rtol=1e-10,
                    atol=1e-14, method="DOP853")  # fmt: skip
    exc = np.vstack([x * np.sin(w * t), x * w * np.cos(w * t)])
    u = law(part.c_y @ sol.y + part.d_yw @ exc)
    force = part.c_z @ sol.y + part.d_zw @ exc + part.d_zu @ np.atleast_2d(u)
    k_time = 2 * np.mean(force[0] * np.exp(-1j * w * t)) / (-1j * x)
    fit_plant = LurePlant(block, excitation={"x_top": 0, "v_top": 1}, channels=chans,
                          outputs=["f_base"])  # fmt: skip
    forcing = np.zeros((1, 1, 2), complex)
    forcing[..., 1] = -1j * x
    k_fit = solve_periodic(fit_plant, [f], forcing, 11).z[0, 0, 1, 0] / (-1j * x)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", CavitationWarning)
        k_exact = dynamic_stiffness(mount, [f], amplitude=x, harmonics=11).complex[0, 0]
    assert abs(k_time / k_fit - 1) < 1e-4
    assert abs(k_time / k_exact - 1) < 0.01


def test_far_stokes_layer_asymptote_and_the_small_frequency_seam():
    # I_0 / I_2 = (1 - 1/z)^-2 (1 + O(z^-3)) for large z = sqrt(i sigma), so
    # zeta = s/8 + z/4 + 3/8 + O(1/z): relative 1e-11 at sigma = 1e8
    sigma = np.array([1e8, 1e10, 1e12])
    s = 1j * sigma
    z = np.sqrt(s)
    got = track_impedance(QUASI, sigma * QUASI.viscosity / A**2) / R0
    assert np.allclose(got, s / 8 + z / 4 + 3 / 8, rtol=1e-9, atol=0)
    # the small-sigma series at its seam (sigma = 1e-3) against the Bessel functions' ratio
    s = 1e-3j
    bessel = s * scipy.special.iv(0, np.sqrt(s)) / (8 * scipy.special.iv(2, np.sqrt(s)))
    series = track_impedance(QUASI, 1e-3 * QUASI.viscosity / A**2) / R0
    assert abs(series / bessel - 1) < 1e-13
