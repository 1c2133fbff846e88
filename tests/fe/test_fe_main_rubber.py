"""The main rubber against the paper (Tables 1-3) and the mount it feeds."""

import math

import numpy as np
import pytest

import mountctl
from mountctl import fe
from mountctl.fe import MainRubber, main_rubber_stiffness, solve
from mountctl.presets import yim2002_mount, yim2002_rubber_material

TABLE2 = {"vertical": 393e3, "bulge": 110e3, "horizontal": 116e3}


@pytest.fixture(scope="module")
def default_result():
    return main_rubber_stiffness(MainRubber(), yim2002_rubber_material())


def test_preset_is_table1():
    m = yim2002_rubber_material()
    assert (m.shear_modulus, m.poisson_ratio, m.density, m.loss_factor) == (
        9.8e5,
        0.5,
        920.0,
        0.08,
    )
    assert m.incompressible and math.isinf(m.bulk_modulus)


def test_default_shape_matches_table2(default_result):
    """Table 1's material on the default shape: Table 2's stiffnesses, Table 3's area."""
    for case, k in TABLE2.items():
        assert getattr(default_result, case).storage_stiffness == pytest.approx(k, rel=5e-3)
    assert default_result.chamber_area == pytest.approx(1250e-6, rel=5e-3)


def test_loss_factors_are_the_materials_not_table2(default_result):
    """Homogeneous eta = 0.08: Table 2's 0.077 and 0.050 cannot come out."""
    for case in TABLE2:
        assert getattr(default_result, case).loss_factor == pytest.approx(0.08, abs=1e-12)
    paper = yim2002_mount()
    assert paper.eta_rubber == 0.077 and paper.eta_horizontal == 0.050


def test_mount_fields_and_mount(default_result):
    f = default_result.mount_fields()
    assert set(f) == {
        "k_rubber",
        "eta_rubber",
        "k_bulge",
        "eta_bulge",
        "k_horizontal",
        "eta_horizontal",
        "chamber_area",
    }
    assert f["k_bulge"] == default_result.bulge.storage_stiffness
    mount = fe.fe_hydraulic_mount(default_result)
    paper = yim2002_mount()
    assert mount.track_length == paper.track_length and mount.density == paper.density
    assert mount.k_rubber == f["k_rubber"] and mount.chamber_area == f["chamber_area"]
    # the FE mount's fluid resonance sits where the paper's does (A_c and K_b match)
    assert mount.fluid_resonance_hz == pytest.approx(paper.fluid_resonance_hz, rel=5e-3)
    res = mountctl.dynamic_stiffness(mount, [0.0])
    assert res.stiffness[0, 0] == pytest.approx(f["k_rubber"] * (1 + 0.08j), rel=1e-9)


def test_bulge_stiffness_definition(default_result):
    """K_b = A_c^2 / (dV/dp); A_c = |dV/dx_core|, more than the core face alone."""
    b, v = default_result.bulge, default_result.vertical
    assert b.stiffness == pytest.approx(v.piston_area**2 / b.compliance, rel=1e-12)
    assert b.compliance.real > 0
    assert v.volume_gain.real > MainRubber().core_face_area


def test_vertical_bulge_share_the_piston_area(default_result):
    alone = solve(MainRubber(), yim2002_rubber_material(), "vertical")
    assert alone.piston_area == pytest.approx(default_result.chamber_area, rel=1e-12)
    assert alone.stiffness == pytest.approx(default_result.vertical.stiffness, rel=1e-12)


def test_horizontal_is_a_lateral_translation(default_result):
    """n = 1 core motion (U_r, U_theta) = (1, -1): u_x = 1, u_y = 0 at every theta."""
    h = default_result.horizontal
    mesh = h.mesh
    core = np.unique(mesh.facets[:, mesh.boundaries["core"]])
    u = dict(zip(h.components, h.displacement, strict=True))
    assert np.allclose(u["u_r"][core], 1.0) and np.allclose(u["u_theta"][core], -1.0)
    assert np.allclose(u["u_z"][core], 0.0)


def test_stiffness_scales_with_shear_modulus_and_size():
    """Dimensional analysis, K ~ G L: an independent check of units and scaling."""
    mat = yim2002_rubber_material()
    g = MainRubber()
    k = solve(g, mat, "horizontal", mesh_size=0.004).stiffness
    big = MainRubber(**{f: 2 * getattr(g, f) for f in g.__dataclass_fields__})
    stiff = fe.RubberMaterial(2 * mat.shear_modulus, 0.5, 920.0, 0.08)
    assert solve(big, mat, "horizontal", mesh_size=0.008).stiffness == pytest.approx(2 * k)
    assert solve(g, stiff, "horizontal", mesh_size=0.004).stiffness == pytest.approx(2 * k)


@pytest.mark.slow
def test_default_shape_converged_values():
    """Fine graded meshes and Richardson: within 0.5 % of Tables 2-3."""
    mat = yim2002_rubber_material()
    vals = []
    for h in (0.002, 0.001, 0.0005):
        r = main_rubber_stiffness(MainRubber(), mat, mesh_size=h, grading=0.7)
        vals.append(
            [
                r.vertical.storage_stiffness,
                r.bulge.storage_stiffness,
                r.horizontal.storage_stiffness,
                r.chamber_area,
            ]
        )
    v = np.array(vals)
    d1, d2 = v[1] - v[0], v[2] - v[1]
    rate = np.log2(d1 / d2)
    ext = v[2] + d2 / (2**rate - 1)
    target = np.array([393e3, 110e3, 116e3, 1250e-6])
    assert np.all(np.abs(ext / target - 1) < 5e-3)


@pytest.mark.slow
def test_fit_recovers_default_from_perturbed_start():
    start = {
        "core_radius": 10.5e-3,
        "bond_width": 20e-3,
        "wall_length": 33e-3,
        "bond_angle": math.radians(24.0),
    }
    fit = fe.fit_main_rubber(start=start, divisions=(8, 8), grading=0.5)
    assert np.all(np.abs(fit.relative_error) < 1e-3)
    assert fit.parameters["core_radius"] == pytest.approx(9.684e-3, rel=0.03)
    assert fit.parameters["bond_angle"] == pytest.approx(math.radians(26.017), rel=0.03)
    assert fit.geometry.corner_angles == pytest.approx([90.0] * 4, abs=1e-6)


@pytest.mark.parametrize(
    ("targets", "message"),
    [
        ((393.0, 110.0, 116.0, 1250.0), "vertical stiffness 393 N/m looks like N/mm"),
        ((393e3, 110e3, 116e3, 1250.0), "piston area 1250 m\\^2 looks like mm\\^2"),
        ((393e3, 110e3, -1.0, 1.25e-3), "four positive numbers"),
    ],
)
def test_shape_fit_targets_in_the_papers_units_are_named(targets, message):
    with pytest.raises(ValueError, match=message):
        fe.fit_main_rubber(targets=targets)


def test_widest_shape_search_works_in_metres():
    """The SLSQP search of step 2 evaluates shapes at the start's size (in m: no length over
    1 m warns) and keeps the default, a rectangular section, where it is."""
    g = fe.shape_search.widest_shape(MainRubber(), maxiter=15)
    assert g.corner_angles == pytest.approx([90.0] * 4, abs=1e-4)
    assert g.can_radius == pytest.approx(MainRubber().can_radius, rel=0.01)
