"""Finite elements of the main rubber: complex vertical, bulge and horizontal stiffness.

The main rubber (paper Section III, Figs. 2-3, Tables 1-2) is an axisymmetric rubber body
bonded to the core and the can. It is discretized on its meridian section with scikit-fem:
mixed Taylor-Hood P2/P1 elements (locking-free up to nu = 0.5), the axisymmetric harmonic for
the vertical and bulge cases and the Fourier n = 1 harmonic for the horizontal one
(:mod:`~mountctl.fe.mixed`). The data flow: :class:`RubberMaterial` and a geometry
(:class:`MainRubber`; :class:`AnnularBush` and :class:`ThickTube` for validation), then
:func:`solve` (one case) or :func:`main_rubber_stiffness` (all three), then
:func:`fe_hydraulic_mount` for the mount model.

>>> from mountctl import fe, presets
>>> res = fe.main_rubber_stiffness(fe.MainRubber(), presets.yim2002_rubber_material())
>>> round(res.vertical.storage_stiffness / 1e3), round(res.chamber_area * 1e6)
(393, 1251)
>>> mount = fe.fe_hydraulic_mount(res)
>>> round(mount.k_bulge / 1e3), round(mount.eta_bulge, 6)
(110, 0.08)
"""

from .geometry import DEFAULT_GRADING, AnnularBush, MainRubber, ThickTube, mapped_quad_mesh
from .material import RubberMaterial
from .mixed import Discretization, discretize
from .mount import (
    MainRubberStiffness,
    fe_hydraulic_mount,
    hydraulic_mount_fields,
    main_rubber_stiffness,
)
from .plots import deformed_shape_plot, mesh_plot
from .shape_search import ShapeFit, fit_main_rubber
from .solve import CASES, FEResult, complex_stiffness, solve

__all__ = [
    "CASES",
    "DEFAULT_GRADING",
    "AnnularBush",
    "Discretization",
    "FEResult",
    "MainRubber",
    "MainRubberStiffness",
    "RubberMaterial",
    "ShapeFit",
    "ThickTube",
    "complex_stiffness",
    "deformed_shape_plot",
    "discretize",
    "fe_hydraulic_mount",
    "fit_main_rubber",
    "hydraulic_mount_fields",
    "main_rubber_stiffness",
    "mapped_quad_mesh",
    "mesh_plot",
    "solve",
]
