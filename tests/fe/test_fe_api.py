"""FE API: validation, errors, result objects, meshes and plots."""

import doctest
import math
import warnings

import numpy as np
import pytest

from mountctl import fe
from mountctl.fe import AnnularBush, MainRubber, RubberMaterial, ThickTube, solve

MAT = RubberMaterial(shear_modulus=1e6, poisson_ratio=0.5, density=1000.0, loss_factor=0.1)


@pytest.mark.parametrize(
    "module",
    ["material", "solve", "mount", "__init__"],
)
def test_doctests(module):
    import importlib

    mod = importlib.import_module(
        "mountctl.fe" if module == "__init__" else f"mountctl.fe.{module}"
    )
    res = doctest.testmod(mod)
    assert res.attempted > 0 and res.failed == 0


@pytest.mark.parametrize(
    "kwargs, word",
    [
        ({"shear_modulus": 0.0}, "shear_modulus"),
        ({"shear_modulus": math.nan}, "shear_modulus"),
        ({"poisson_ratio": 0.51}, "poisson_ratio"),
        ({"poisson_ratio": -0.1}, "poisson_ratio"),
        ({"density": -1.0}, "density"),
        ({"loss_factor": 1.0}, "loss_factor"),
    ],
)
def test_material_rejects_bad_values(kwargs, word):
    base = {"shear_modulus": 1e6, "poisson_ratio": 0.45, "density": 1.0, "loss_factor": 0.1}
    with pytest.raises(ValueError, match=word):
        RubberMaterial(**(base | kwargs))


def test_material_moduli():
    m = RubberMaterial(shear_modulus=1e6, poisson_ratio=0.3, density=0.0, loss_factor=0.0)
    # kappa = E / (3 (1 - 2 nu)), E = 2 G (1 + nu)
    assert m.youngs_modulus == pytest.approx(2.6e6)
    assert m.bulk_modulus == pytest.approx(2.6e6 / (3 * 0.4))


def test_geometry_rejects_bad_shapes():
    with pytest.raises(ValueError, match="outer_radius"):
        AnnularBush(0.02, 0.01, 0.05)
    with pytest.raises(ValueError, match="length"):
        ThickTube(0.01, 0.02, -1.0)
    with pytest.raises(ValueError, match="convex"):
        MainRubber(core_height=-0.05)
    with pytest.raises(ValueError, match="core_height"):
        MainRubber(core_height=math.inf)
    with pytest.raises(ValueError, match="bond_angle"):
        MainRubber.conical_ring(0.01, 0.02, 0.03, 2.0)


# the default shape in mm (the reviewer's numbers): a valid body, 1000 times too large
MM = dict(
    core_radius=9.7,
    core_top_radius=28.8,
    core_bond_length=9.3,
    core_height=28.5,
    can_radius=23.6,
    can_bond_length=9.3,
    can_top_radius=42.7,
)


@pytest.mark.parametrize(
    ("changes", "named"),
    [
        # convex sections (they passed before) with the core outside the can
        (
            {"core_radius": 50e-3, "core_top_radius": 60e-3},
            "core_radius = 0.05 m .* can_radius = 0.0236 m",
        ),
        ({"core_top_radius": 45e-3}, "core_top_radius = 0.045 m .* can_top_radius = 0.0427 m"),
        (
            {"core_top_radius": 50e-3, "can_top_radius": 48e-3},
            "core_top_radius = 0.05 m .* = 0.048 m",
        ),
    ],
)
def test_a_core_outside_the_can_is_rejected_naming_both_radii(changes, named):
    with pytest.raises(ValueError, match=f"{named}: the core must lie inside the can"):
        MainRubber(**changes)


def test_a_shape_in_mm_warns_naming_each_length():
    with pytest.warns(UserWarning) as got:  # one per length (each is over 1 m)
        g = MainRubber(**MM)
    assert {str(w.message).split(" = ")[0].removeprefix("MainRubber: ") for w in got} == set(MM)
    first = str(got[0].message)
    assert first.startswith("MainRubber: core_radius = 9.7 ") and "looks like mm" in first
    assert g.corner_angles == pytest.approx(MainRubber().corner_angles)  # the same shape
    # 30 x the default: only can_top_radius (30 x 42.7 mm = 1.281 m) is over 1 m
    with pytest.warns(UserWarning, match="can_top_radius = 1.281") as got:
        MainRubber(**{k: 30e-3 * v for k, v in MM.items()})
    assert len(got) == 1


def test_shapes_in_m_do_not_warn():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        MainRubber()
        MainRubber(**{k: 1e-3 * v for k, v in MM.items()})
        MainRubber.conical_ring(9.684e-3, 21.267e-3, 31.703e-3, math.radians(26.017))


def test_an_invalid_shape_in_mm_says_it_looks_like_mm():
    with pytest.raises(ValueError, match=r"(?s)core_radius = 50\.0 m must be less.*looks like mm"):
        MainRubber(**(MM | {"core_radius": 50.0}))


def _shoelace(c):
    x, y = c[:, 0], c[:, 1]
    return 0.5 * abs(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))


def test_mesh_covers_the_section_and_names_every_side():
    g = MainRubber()
    m = g.mesh(0.003)
    p = m.p[:, m.t]
    area = 0.5 * np.abs(
        (p[0, 1] - p[0, 0]) * (p[1, 2] - p[1, 0]) - (p[0, 2] - p[0, 0]) * (p[1, 1] - p[1, 0])
    )
    assert area.sum() == pytest.approx(_shoelace(g.corners), rel=1e-12)
    named = np.concatenate(list(m.boundaries.values()))
    assert sorted(named) == sorted(m.boundary_facets())  # every side once
    assert set(m.boundaries) == {"core", "can", "wetted", "free"}


def test_conical_ring_is_rectangular():
    g = MainRubber.conical_ring(0.01, 0.02, 0.03, math.radians(30))
    assert g.corner_angles == pytest.approx([90.0] * 4, abs=1e-9)
    assert g.core_bond_length == g.can_bond_length == pytest.approx(0.01)


def test_unknown_case_and_geometry():
    with pytest.raises(ValueError, match="valid: \\('vertical', 'bulge', 'horizontal'\\)"):
        solve(MainRubber(), MAT, "axial")
    with pytest.raises(ValueError, match="geometry must be"):
        solve("bush", MAT, "axial")
    with pytest.raises(ValueError, match="material"):
        solve(AnnularBush(0.01, 0.02, 0.02), {"G": 1e6}, "axial")
    with pytest.raises(ValueError, match="mesh_size"):
        solve(AnnularBush(0.01, 0.02, 0.02), MAT, "axial", mesh_size=-1.0)
    with pytest.raises(ValueError, match="frequency"):
        solve(AnnularBush(0.01, 0.02, 0.02), MAT, "axial", frequency=-5.0)
    with pytest.raises(ValueError, match=r"poisson_ratio < 0\.5"):
        solve(AnnularBush(0.01, 0.02, 0.02), MAT, "axial", formulation="displacement")
    with pytest.raises(ValueError, match="formulation"):
        solve(AnnularBush(0.01, 0.02, 0.02), MAT, "axial", formulation="hybrid")
    with pytest.raises(ValueError, match="grading"):
        solve(AnnularBush(0.01, 0.02, 0.02), MAT, "axial", grading=1.0)
    with pytest.raises(ValueError, match="MainRubberStiffness"):
        fe.fe_hydraulic_mount(None)


def test_hydraulic_mount_fields_checks_cases():
    r = solve(MainRubber(), MAT, "vertical", mesh_size=0.005)
    with pytest.raises(ValueError, match="bulge"):
        fe.hydraulic_mount_fields(r, r, r)


def test_result_object():
    r = solve(AnnularBush(0.01, 0.02, 0.02), MAT, "axial", mesh_size=0.005)
    assert r.displacement.shape == (2, r.mesh.p.shape[1])
    assert r.pressure.shape == (r.mesh.p.shape[1],)
    assert r.n_dofs > 0 and r.units == "N/m" and r.piston_area is None
    assert r.loss_factor == pytest.approx(0.1, abs=1e-12)
    assert fe.complex_stiffness(
        AnnularBush(0.01, 0.02, 0.02), MAT, "axial", mesh_size=0.005
    ) == pytest.approx(r.stiffness)


def test_plots_return_axes():
    import matplotlib.pyplot as plt

    res = fe.main_rubber_stiffness(MainRubber(), MAT, mesh_size=0.005)
    ax = fe.mesh_plot(MainRubber())
    assert ax.get_xlabel().startswith("x")
    for case in ("vertical", "bulge", "horizontal"):
        ax = fe.deformed_shape_plot(getattr(res, case))
        assert case in ax.get_title()
    tor = solve(AnnularBush(0.01, 0.02, 0.02), MAT, "torsional", mesh_size=0.005)
    fe.deformed_shape_plot(tor, quantity="displacement")
    with pytest.raises(ValueError, match="quantity"):
        fe.deformed_shape_plot(res.vertical, quantity="strain")
    with pytest.raises(ValueError, match="FEResult"):
        fe.deformed_shape_plot(MainRubber())
    plt.close("all")


def test_module_paths_keep_their_names():
    # the result object, the case table and the mesher live in their own modules; the
    # modules that held them still export them
    from mountctl.fe import cases, geometry, mesh, result
    from mountctl.fe.solve import CASES, FEResult

    assert CASES is cases.CASES is fe.CASES
    assert FEResult is result.FEResult is fe.FEResult
    assert geometry.mapped_quad_mesh is mesh.mapped_quad_mesh is fe.mapped_quad_mesh
    assert geometry.DEFAULT_GRADING == mesh.DEFAULT_GRADING == fe.DEFAULT_GRADING
    assert callable(fe.solve) and fe.solve.__module__ == "mountctl.fe.solve"


@pytest.mark.parametrize(
    ("field", "value", "unit", "si"),
    [
        ("shear_modulus", 0.5, "MPa", "500000 Pa"),  # 0.5 N/mm^2
        ("shear_modulus", 980.0, "kPa", "980000 Pa"),
        ("density", 1.1, "g/cm^3", "1100 kg/m^3"),
    ],
)
def test_a_modulus_or_density_in_another_unit_warns_naming_field_and_unit(field, value, unit, si):
    base = {"shear_modulus": 9.8e5, "poisson_ratio": 0.5, "density": 920.0, "loss_factor": 0.08}
    with pytest.warns(UserWarning) as got:
        m = RubberMaterial(**(base | {field: value}))
    (w,) = got
    text = str(w.message)
    assert text.startswith(f"RubberMaterial: {field} = {value!r}")
    assert f"it looks like {unit} ({value!r} {unit} = {si})" in text
    assert getattr(m, field) == value  # kept as given: a hint, not a conversion


@pytest.mark.parametrize(
    ("shear_modulus", "density"),
    [(3e5, 1100.0), (9.8e5, 920.0), (2e6, 1250.0), (1.5e7, 1900.0), (1e6, 0.0)],
)  # soft natural rubber to filled and polyurethane elastomers; no inertia
def test_rubbers_in_si_units_do_not_warn(shear_modulus, density):
    RubberMaterial(shear_modulus=shear_modulus, poisson_ratio=0.49, density=density,
                   loss_factor=0.1)  # fmt: skip  # warnings are errors
