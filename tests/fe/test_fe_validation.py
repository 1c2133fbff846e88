"""FE validation against closed forms.

Long-bush formulas hold away from the free ends, so the stiffness per unit length is taken
from the difference of two lengths, K(2L) - K(L), which cancels the two identical end zones.
The oracles are textbook elasticity, derived independently of the code:

* axial shear of a bonded bush: K = 2 pi L G / ln(b/a);
* torsion: K = 4 pi L G / (1/a^2 - 1/b^2) (no end effect: u_theta(r) leaves the ends free);
* radial (plane strain, Michell's n = 1 solution with u(a) = (1, -1), u(b) = 0):
  K / (G L) = 8 pi (1 - nu)(3 - 4 nu)(beta^2 + 1) /
  ((3 - 4 nu)^2 (beta^2 + 1) ln beta - (beta^2 - 1)), beta = b/a, which at nu = 1/2 is
  4 pi (beta^2 + 1) / ((beta^2 + 1) ln beta - (beta^2 - 1));
* Lame tube in plane strain, inner pressure p, outer surface free:
  u(a) = p a ((1 - 2 nu) a^2 + b^2) / (2 G (b^2 - a^2)), dV/dp = 2 pi a L u(a) / p;
* axial bush with inertia: u(r) = A J0(k r) + B Y0(k r), k^2 = rho omega^2 / G*.
"""

import math

import numpy as np
import pytest
from scipy.special import jv, yv

from mountctl.fe import AnnularBush, MainRubber, RubberMaterial, ThickTube, solve

G = 1.0e6
A, B = 0.010, 0.020  # bush radii, m: wall t = 10 mm


def rubber(nu=0.5, eta=0.1, rho=0.0):
    return RubberMaterial(shear_modulus=G, poisson_ratio=nu, density=rho, loss_factor=eta)


def per_length(case, material, length, h, **kw):
    """Stiffness per unit length from two lengths L and 2L."""
    k1 = solve(AnnularBush(A, B, length), material, case, mesh_size=h, **kw).stiffness
    k2 = solve(AnnularBush(A, B, 2 * length), material, case, mesh_size=h, **kw).stiffness
    return (k2 - k1) / length


def radial_closed_form(nu, beta=B / A):
    if nu == 0.5:
        return 4 * math.pi * (beta**2 + 1) / ((beta**2 + 1) * math.log(beta) - (beta**2 - 1))
    c = 3 - 4 * nu
    return (
        8
        * math.pi
        * (1 - nu)
        * c
        * (beta**2 + 1)
        / (c**2 * (beta**2 + 1) * math.log(beta) - (beta**2 - 1))
    )


def test_radial_closed_form_limit():
    # the compressible formula tends to the incompressible one
    assert radial_closed_form(0.5 - 1e-10) == pytest.approx(radial_closed_form(0.5), rel=1e-6)


def test_axial_bush_difference_of_lengths():
    k = per_length("axial", rubber(), 0.03, 0.002).real
    assert k == pytest.approx(2 * math.pi * G / math.log(B / A), rel=2e-4)
    # a single short bush is not the long-bush formula: the end effect is real
    short = solve(AnnularBush(A, B, 0.03), rubber(), "axial", mesh_size=0.002)
    assert abs(short.storage_stiffness / 0.03 / k - 1) > 0.01


def test_torsional_bush_closed_form():
    exact = 4 * math.pi * G / (1 / A**2 - 1 / B**2)
    res = solve(AnnularBush(A, B, 0.02), rubber(), "torsional", mesh_size=0.0025)
    assert res.storage_stiffness / 0.02 == pytest.approx(exact, rel=1e-4)
    assert res.units == "N m/rad"


def test_radial_bush_incompressible():
    # The incompressible end zone reaches several wall thicknesses t. Bound used: with
    # L = 12 t and 2L the difference is within 1e-4 of plane strain at h = t/4 and t/8;
    # L = 8 t leaves 0.3 % (checked while writing this test).
    k = per_length("radial", rubber(), 0.12, 0.0025).real
    assert k == pytest.approx(radial_closed_form(0.5) * G, rel=1e-3)


@pytest.mark.parametrize("nu", [0.45, 0.499, 0.4999, 0.5])
def test_locking_free_radial(nu):
    """The mixed formulation stays on the plane-strain solution as nu -> 0.5."""
    k = per_length("radial", rubber(nu), 0.12, 0.0025).real
    assert k == pytest.approx(radial_closed_form(nu) * G, rel=1e-3)


def test_displacement_formulation_locks():
    """The baseline: plain P1 displacements at nu = 0.4999 are far too stiff."""
    h, mat = 0.0025, rubber(0.4999)
    exact = radial_closed_form(0.4999) * G
    mixed = per_length("radial", mat, 0.12, h).real
    locked = per_length("radial", mat, 0.12, h, formulation="displacement", order=1).real
    assert abs(mixed / exact - 1) < 1e-3
    assert locked / exact > 3.0  # 7.5 when written


@pytest.mark.parametrize("nu", [0.3, 0.5])
def test_lame_thick_tube(nu):
    a, b, L = 0.01, 0.02, 0.004
    res = solve(ThickTube(a, b, L), rubber(nu), "pressure", mesh_size=0.001)
    ua = a * ((1 - 2 * nu) * a**2 + b**2) / (2 * G * (b**2 - a**2))
    exact = 2 * math.pi * a * L * ua
    assert res.compliance.real == pytest.approx(exact, rel=1e-4)
    assert res.compliance.imag / res.compliance.real == pytest.approx(-0.1, rel=1e-9)


def test_torsion_mesh_convergence_rate():
    """P2: the stiffness (an energy) converges as h^4 on a smooth solution."""
    exact = 4 * math.pi * 0.02 * G / (1 / A**2 - 1 / B**2)
    hs = [0.0025, 0.00125, 0.000625]  # t/4, t/8, t/16
    err = [
        solve(
            AnnularBush(A, B, 0.02), rubber(), "torsional", mesh_size=h, grading=0.0
        ).storage_stiffness
        / exact
        - 1
        for h in hs
    ]
    assert all(e > 0 for e in err)  # stiffness converges from above (displacement FE)
    rates = np.log2(np.array(err[:-1]) / np.array(err[1:]))
    assert rates == pytest.approx([4.0, 4.0], abs=0.3)


def test_bush_inertia_bessel():
    """Axial bush at 600 Hz with rho = 1000 kg/m^3: the annular shear wave (Bessel)."""
    mat = rubber(rho=1000.0)
    f = 600.0
    gs = mat.complex_shear_modulus
    k = 2 * math.pi * f * np.sqrt(mat.density / gs)
    # u = c1 J0 + c2 Y0 with u(a) = 1, u(b) = 0; force per length -2 pi a G* u'(a)
    m = np.array([[jv(0, k * A), yv(0, k * A)], [jv(0, k * B), yv(0, k * B)]])
    c1, c2 = np.linalg.solve(m, [1.0, 0.0])
    du = -k * (c1 * jv(1, k * A) + c2 * yv(1, k * A))
    exact = -2 * math.pi * A * gs * du
    static = 2 * math.pi * gs / math.log(B / A)
    assert abs(exact / static - 1) > 0.05  # the inertia matters at this frequency
    fe = per_length("axial", mat, 0.03, 0.001, frequency=f)
    assert fe.real == pytest.approx(exact.real, rel=3e-3)
    assert fe.imag == pytest.approx(exact.imag, rel=3e-3)


def test_no_inertia_loss_factor_is_the_material_one():
    """Complex solve at 0 Hz (no scaling shortcut): eta_eff = eta, K* = K (1 + i eta)."""
    mat = rubber(nu=0.5, eta=0.08, rho=920.0)
    g = MainRubber()
    for case in g.cases:
        scaled = solve(g, mat, case, mesh_size=0.004)
        direct = solve(g, mat, case, mesh_size=0.004, frequency=0.0)
        assert direct.loss_factor == pytest.approx(0.08, abs=1e-10)
        assert direct.stiffness == pytest.approx(scaled.stiffness, rel=1e-9)
    bush = solve(
        AnnularBush(A, B, 0.02),
        rubber(0.45, 0.2, 1100.0),
        "radial",
        frequency=0.0,
        mesh_size=0.0025,
    )
    assert bush.loss_factor == pytest.approx(0.2, abs=1e-10)


def test_main_rubber_with_inertia():
    mat = RubberMaterial(shear_modulus=9.8e5, poisson_ratio=0.5, density=920.0, loss_factor=0.08)
    low = solve(MainRubber(), mat, "vertical", mesh_size=0.004, frequency=1.0)
    high = solve(MainRubber(), mat, "vertical", mesh_size=0.004, frequency=300.0)
    assert low.loss_factor == pytest.approx(0.08, abs=1e-5)
    assert high.storage_stiffness < low.storage_stiffness  # mass line: K - omega^2 M


def test_reciprocity_core_force_equals_volume_gain():
    """Betti: core force per unit chamber pressure = chamber volume per core displacement."""
    mat = rubber(0.5, 0.08)
    g = MainRubber()
    vert = solve(g, mat, "vertical", mesh_size=0.003)
    bulge = solve(g, mat, "bulge", mesh_size=0.003)
    assert bulge.core_force == pytest.approx(vert.volume_gain, rel=1e-9)
    # and the area is far from the core face alone: the wetted rubber pumps most of it
    assert vert.piston_area > 3 * g.core_face_area


def test_main_rubber_mesh_convergence_rate():
    """Observed rate of the vertical stiffness on the default shape (corner singularities
    at the bond edges limit it to about h^1 under uniform refinement)."""
    mat = rubber(0.5, 0.0)
    hs = [0.004, 0.002, 0.001]
    k = [
        solve(MainRubber(), mat, "vertical", mesh_size=h, grading=0.0).storage_stiffness
        for h in hs
    ]
    d1, d2 = k[0] - k[1], k[1] - k[2]
    assert d1 > 0 and d2 > 0  # monotone, from above
    rate = math.log2(d1 / d2)
    assert 0.8 < rate < 2.5
    extrapolated = k[2] - d2 / (2**rate - 1)
    # the graded default mesh is within 0.5 % of the extrapolated value
    default = solve(MainRubber(), mat, "vertical").storage_stiffness
    assert default == pytest.approx(extrapolated, rel=5e-3)


@pytest.mark.parametrize("frequency", [None, 200.0])
def test_the_stiffness_is_linear_in_the_shear_modulus_over_200_decades(frequency):
    # the elastic problem scales with G at a fixed rho omega^2 / G: K(s G, s rho) = s K(G, rho)
    geom = MainRubber()
    base = solve(geom, rubber(rho=920.0), "vertical", mesh_size=4e-3, frequency=frequency)
    for s in (1e-106, 1e-3, 1e94):
        with pytest.warns(UserWarning, match="outside the plausible range"):  # no rubber's
            m = RubberMaterial(shear_modulus=s * G, poisson_ratio=0.5, density=s * 920.0,
                               loss_factor=0.1)  # fmt: skip
        r = solve(geom, m, "vertical", mesh_size=4e-3, frequency=frequency)
        assert r.stiffness / s == pytest.approx(base.stiffness, rel=1e-10)
        np.testing.assert_allclose(r.displacement, base.displacement, rtol=0, atol=1e-10)
