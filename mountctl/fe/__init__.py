"""Finite elements of the main rubber: complex vertical, bulge and horizontal stiffness.

The main rubber (paper Section III, Figs. 2-3, Tables 1-2) is an axisymmetric rubber body
bonded to the core and the can. It is discretized on its meridian section with scikit-fem:
mixed Taylor-Hood P2/P1 elements (locking-free up to nu = 0.5), the axisymmetric harmonic for
the vertical and bulge cases and the Fourier n = 1 harmonic for the horizontal one. The
modules follow the data flow:

1. :mod:`~mountctl.fe.material`: :class:`RubberMaterial`, the viscoelastic rubber;
2. :mod:`~mountctl.fe.geometry`: the bodies, :class:`MainRubber` (and :class:`AnnularBush`,
   :class:`ThickTube` for the closed-form checks), meshed by :mod:`~mountctl.fe.mesh`;
3. :mod:`~mountctl.fe.mixed`: the weak forms with the ``2 pi r`` weight inside them;
4. :mod:`~mountctl.fe.cases`: the load cases (:data:`CASES`);
5. :mod:`~mountctl.fe.solve`: :func:`solve` (one case; the factorization in
   :mod:`~mountctl.fe.dirichlet`), returning an :class:`FEResult` (:mod:`~mountctl.fe.result`);
6. :mod:`~mountctl.fe.mount`: :func:`main_rubber_stiffness` (all three cases) and
   :func:`fe_hydraulic_mount`, the mount model;
7. :mod:`~mountctl.fe.plots`: the mesh and the deformed shapes.

>>> from mountctl import fe, presets
>>> res = fe.main_rubber_stiffness(fe.MainRubber(), presets.yim2002_rubber_material())
>>> round(res.vertical.storage_stiffness / 1e3), round(res.chamber_area * 1e6)
(393, 1251)
>>> mount = fe.fe_hydraulic_mount(res)
>>> round(mount.k_bulge / 1e3), round(mount.eta_bulge, 6)
(110, 0.08)
"""

from .cases import CASES
from .geometry import AnnularBush, MainRubber, ThickTube
from .material import RubberMaterial
from .mesh import DEFAULT_GRADING, mapped_quad_mesh
from .mixed import Discretization, discretize
from .mount import (
    MainRubberStiffness,
    fe_hydraulic_mount,
    hydraulic_mount_fields,
    main_rubber_stiffness,
)
from .plots import deformed_shape_plot, mesh_plot
from .result import FEResult
from .shape_search import ShapeFit, fit_main_rubber
from .solve import complex_stiffness, solve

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
