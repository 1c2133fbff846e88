"""Load cases, the linear solve and the complex stiffness of the rubber bodies.

Load cases (paper Fig. 3 for the main rubber), each for a unit input:

=================  ===========  =============================================================
geometry           case         input and output
=================  ===========  =============================================================
MainRubber         vertical     core moved 1 m up (z), can fixed, chamber pressure zero;
                                force on the core, and the equivalent piston area
                                A_c = |dV/dx_core| (chamber volume per core displacement)
MainRubber         bulge        chamber pressure 1 Pa, core and can held; chamber compliance
                                C = dV/dp and the bulge stiffness K_b = A_c^2 / C
MainRubber         horizontal   core moved 1 m along x (rotation held), can fixed; force F_x
AnnularBush        axial        inner cylinder moved along z, outer fixed
AnnularBush        radial       inner cylinder moved along x, outer fixed
AnnularBush        torsional    inner cylinder turned 1 rad about z; torque (N m/rad)
ThickTube          pressure     inner pressure 1 Pa, plane strain; volume stiffness 1/C
=================  ===========  =============================================================

Viscoelasticity. With ``frequency=None`` (quasi-static, no inertia) the problem is solved once
with the real moduli and the complex stiffness is ``K (1 + i eta)``: for a homogeneous material
whose moduli all carry the factor ``(1 + i eta)`` this is exact, not an approximation (every
stiffness is proportional to G at fixed Poisson's ratio). With a ``frequency`` (Hz) the complex
system ``K(G*, kappa*) - omega^2 rho M`` is solved, which adds the rubber's inertia.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse.linalg as spla

from .._validate import nonnegative
from .geometry import DEFAULT_GRADING, AnnularBush, MainRubber, ThickTube
from .material import RubberMaterial
from .mixed import Discretization, discretize

__all__ = ["CASES", "FEResult", "complex_stiffness", "solve"]

#: Load cases of each geometry and the Fourier harmonic each needs.
CASES = {
    MainRubber: {"vertical": "axisymmetric", "bulge": "axisymmetric", "horizontal": "fourier1"},
    AnnularBush: {"axial": "axisymmetric", "radial": "fourier1", "torsional": "torsion"},
    ThickTube: {"pressure": "axisymmetric"},
}

_UNITS = {
    "vertical": "N/m",
    "bulge": "N/m",
    "horizontal": "N/m",
    "axial": "N/m",
    "radial": "N/m",
    "torsional": "N m/rad",
    "pressure": "Pa/m^3",
}


@dataclass(frozen=True, eq=False)
class FEResult:
    """Finite element solution of one load case for a unit input.

    Attributes
    ----------
    geometry : MainRubber, AnnularBush or ThickTube
    material : RubberMaterial
    case : str
    stiffness : complex
        Complex stiffness ``K (1 + i eta_eff)``: N/m for translations, N m/rad for the
        torsional case, Pa/m^3 (pressure per volume) for the tube. For ``"bulge"`` it is
        ``K_b* = A_c^2 / C*`` with A_c the piston area of the vertical case.
    piston_area : float or None
        Equivalent piston area A_c = |dV/dx_core|, m^2 (``"vertical"`` and ``"bulge"``).
    volume_gain : complex or None
        dV/dx_core, m^2: chamber volume change per unit upward core displacement (vertical).
    compliance : complex or None
        dV/dp, m^3/Pa: chamber (tube) volume change per unit pressure (bulge, pressure).
    core_force : complex or None
        Bulge case: upward force on the held core (fluid plus rubber) per unit pressure, m^2
        (reciprocity: equals the vertical case's ``volume_gain``).
    mesh : skfem.MeshTri
        The meridian section mesh, m.
    components : tuple of str
        Names of the displacement components (``u_r``, ``u_theta``, ``u_z``).
    displacement : ndarray (n_components, n_vertices), complex
        Displacement at the mesh vertices per unit input, m (n = 1: amplitudes of cos(theta)
        for u_r and u_z, of sin(theta) for u_theta, in the plane theta = 0).
    pressure : ndarray (n_vertices,), complex, or None
        Hydrostatic pressure -tr(sigma)/3 at the vertices per unit input, Pa.
    n_dofs : int
        Unknowns of the discrete problem (before the Dirichlet conditions).
    mesh_size : float
        Requested element size, m.
    frequency : float or None
        Hz; ``None`` for the quasi-static solve (no inertia).
    formulation : str
        ``"taylor-hood"`` (P2/P1) or ``"displacement"``.
    harmonic : str
        ``"axisymmetric"``, ``"fourier1"`` or ``"torsion"``.
    solve_time : float
        Wall time of assembly and solve, s.
    """

    geometry: object
    material: RubberMaterial
    case: str
    stiffness: complex
    piston_area: float | None
    volume_gain: complex | None
    compliance: complex | None
    core_force: complex | None
    mesh: object = field(repr=False)
    components: tuple
    displacement: np.ndarray = field(repr=False)
    pressure: np.ndarray | None = field(repr=False)
    n_dofs: int
    mesh_size: float
    frequency: float | None
    formulation: str
    harmonic: str
    solve_time: float

    @property
    def storage_stiffness(self) -> float:
        """Re K*, in the units of :attr:`stiffness`."""
        return float(np.real(self.stiffness))

    @property
    def loss_factor(self) -> float:
        """eta_eff = Im K* / Re K*."""
        return float(np.imag(self.stiffness) / np.real(self.stiffness))

    @property
    def units(self) -> str:
        """Units of :attr:`stiffness`."""
        return _UNITS[self.case]


def _case_harmonic(geometry, case) -> str:
    cases = CASES.get(type(geometry))
    if cases is None:
        raise ValueError(
            f"geometry must be a MainRubber, AnnularBush or ThickTube, got {geometry!r}"
        )
    if case not in cases:
        raise ValueError(
            f"case {case!r} is not defined for {type(geometry).__name__}; valid: {tuple(cases)}"
        )
    return cases[case]


class _Solver:
    """Dirichlet partition and one factorization of the system matrix."""

    def __init__(self, disc: Discretization, material, frequency, fixed):
        self.disc = disc
        self.scale = 1.0
        G, kappa = material.shear_modulus, material.bulk_modulus
        if frequency is None:
            self.scale = complex(1.0, material.loss_factor)
            w2rho = 0.0
        else:
            G, kappa = material.complex_shear_modulus, material.complex_bulk_modulus
            w2rho = (2 * math.pi * frequency) ** 2 * material.density
            if math.isinf(abs(kappa)):
                kappa = math.inf
        self.A = disc.operator(G, kappa, w2rho)
        n = self.A.shape[0]
        self.fixed = np.unique(fixed)
        self.free = np.setdiff1d(np.arange(n), self.fixed)
        self.a_ff = self.A[self.free][:, self.free].tocsc()
        self.lu = self._factor(symmetric=True)

    def _factor(self, symmetric: bool):
        # The saddle-point matrix is structurally symmetric: a minimum-degree ordering of
        # A + A^T with diagonal pivots is several times faster than SuperLU's default column
        # ordering with partial pivoting. Its accuracy is checked on every solve, and the
        # default (partial pivoting) is the fallback.
        opts = (
            {
                "permc_spec": "MMD_AT_PLUS_A",
                "diag_pivot_thresh": 0.0,
                "options": {"SymmetricMode": True},
            }
            if symmetric
            else {}
        )
        self.symmetric = symmetric
        try:
            return spla.splu(self.a_ff, **opts)
        except RuntimeError as err:
            if symmetric:
                return self._factor(symmetric=False)
            raise RuntimeError(
                f"the FE system ({self.A.shape[0]} unknowns, {self.disc.formulation}, "
                f"{self.disc.harmonic}) is singular: {err}"
            ) from err

    def solve(self, prescribed: np.ndarray, load: np.ndarray | None = None) -> np.ndarray:
        """Full solution vector for prescribed values (on all DOFs; used on the fixed set)."""
        n = self.A.shape[0]
        x = np.zeros(n, dtype=self.A.dtype)
        x[self.fixed] = prescribed[self.fixed]
        b = -(self.A @ x)
        if load is not None:
            b = b + load
        rhs = b[self.free]
        xf, res, ref = self._solve_free(rhs)
        if self.symmetric and not res <= 1e-8 * ref:
            self.lu = self._factor(symmetric=False)
            xf, res, ref = self._solve_free(rhs)
        if not res <= 1e-8 * ref:
            raise RuntimeError(
                f"the direct solve did not converge: relative residual {res / ref:.3e} "
                f"({n} unknowns, {self.disc.formulation}, {self.disc.harmonic})"
            )
        x[self.free] = xf
        return x

    def _solve_free(self, rhs):
        xf = self.lu.solve(rhs)
        res = np.linalg.norm(self.a_ff @ xf - rhs) if np.all(np.isfinite(xf)) else np.inf
        return xf, res, max(np.linalg.norm(rhs), 1e-300)


def _vertex_fields(disc: Discretization, x: np.ndarray):
    bu = disc.basis_u
    nodal = np.atleast_2d(bu.nodal_dofs)
    disp = np.array([x[nodal[k]] for k in range(len(disc.components))], dtype=complex)
    pres = None
    if disc.basis_p is not None:
        pres = np.asarray(x[disc.n_u + disc.basis_p.nodal_dofs[0]], dtype=complex)
    return disp, pres


def _pattern(disc: Discretization, boundary: str, values: dict) -> np.ndarray:
    """Vector with the rigid motion ``values`` (component -> value or callable of r) on a
    boundary, zero elsewhere."""
    g = np.zeros(disc.n_dofs)
    r = disc.dof_coordinates()[0]
    for comp, val in values.items():
        idx = disc.boundary_dofs(boundary, comp)
        g[idx] = val(r[idx]) if callable(val) else val
    return g


def _all_dofs(disc: Discretization, boundaries) -> np.ndarray:
    return np.concatenate([disc.boundary_dofs(b) for b in boundaries])


def solve(
    geometry,
    material: RubberMaterial,
    case: str,
    *,
    mesh_size=None,
    frequency=None,
    formulation: str = "taylor-hood",
    order: int = 2,
    grading: float = DEFAULT_GRADING,
) -> FEResult:
    """Solve one load case of a rubber body by finite elements.

    Parameters
    ----------
    geometry : MainRubber, AnnularBush or ThickTube
    material : RubberMaterial
    case : str
        See :data:`CASES` (``"vertical"``, ``"bulge"``, ``"horizontal"`` for the main rubber).
    mesh_size : float, optional
        Element size, m (default: ``geometry.default_mesh_size``).
    frequency : float, optional
        Frequency, Hz, for a solve with the rubber's inertia; ``None`` (default) is the
        quasi-static solve, whose loss factor is exactly the material's.
    formulation : {"taylor-hood", "displacement"}
        The mixed P2/P1 formulation (default) or plain displacements (locking baseline; needs
        ``poisson_ratio < 0.5``).
    order : {1, 2}
        Displacement order of the ``"displacement"`` formulation.
    grading : float
        Mesh grading towards the corners of the section, in [0, 1).

    Returns
    -------
    FEResult

    Examples
    --------
    >>> import math
    >>> from mountctl.fe import AnnularBush, RubberMaterial, solve
    >>> rubber = RubberMaterial(shear_modulus=1e6, poisson_ratio=0.5, density=0.0,
    ...                         loss_factor=0.1)
    >>> res = solve(AnnularBush(0.01, 0.02, 0.03), rubber, "torsional", mesh_size=0.0025)
    >>> exact = 4 * math.pi * 0.03 * 1e6 / (1 / 0.01**2 - 1 / 0.02**2)
    >>> round(res.storage_stiffness / exact, 4), round(res.loss_factor, 12)
    (1.0, 0.1)
    """
    _case_harmonic(geometry, case)
    if mesh_size is None:
        mesh_size = geometry.default_mesh_size
    t0 = time.perf_counter()
    mesh = geometry.mesh(mesh_size, grading=grading)
    return _solve_on_mesh(
        geometry, material, (case,), mesh, mesh_size, frequency, formulation, order, t0
    )[case]


def _solve_on_mesh(
    geometry, material, cases, mesh, mesh_size, frequency, formulation, order, t0
) -> dict:
    """Solve several cases of one harmonic on one mesh (one factorization)."""
    harmonics = {_case_harmonic(geometry, c) for c in cases}
    if len(harmonics) != 1:
        raise ValueError(f"cases {cases} need different harmonics {harmonics}")
    harmonic = harmonics.pop()
    if not isinstance(material, RubberMaterial):
        raise ValueError(f"material must be a RubberMaterial, got {material!r}")
    if frequency is not None:
        frequency = nonnegative("frequency", frequency)
    disc = discretize(mesh, harmonic, formulation, order)
    if isinstance(geometry, MainRubber):
        raw = _main_rubber(geometry, disc, material, cases, frequency)
    elif isinstance(geometry, AnnularBush):
        raw = {cases[0]: _bush(disc, material, cases[0], frequency)}
    else:
        raw = {"pressure": _tube(disc, material, frequency)}
    elapsed = time.perf_counter() - t0
    out = {}
    for case, (x, scale_u, scale_p, fields) in raw.items():
        disp, pres = _vertex_fields(disc, x)
        out[case] = FEResult(
            geometry=geometry,
            material=material,
            case=case,
            mesh=mesh,
            components=disc.components,
            displacement=disp * scale_u,
            pressure=None if pres is None else pres * scale_p,
            n_dofs=int(disc.n_dofs),
            mesh_size=float(mesh_size),
            frequency=frequency,
            formulation=formulation,
            harmonic=harmonic,
            solve_time=elapsed,
            **fields,
        )
    return out


def _empty():
    return {"piston_area": None, "volume_gain": None, "compliance": None, "core_force": None}


def _main_rubber(geom: MainRubber, disc, material, cases, frequency) -> dict:
    solver = _Solver(disc, material, frequency, _all_dofs(disc, ("core", "can")))
    s = solver.scale
    if cases == ("horizontal",):
        g = _pattern(disc, "core", {"u_r": 1.0, "u_theta": -1.0, "u_z": 0.0})
        x = solver.solve(g)
        return {
            "horizontal": (x, 1.0, s, _empty() | {"stiffness": complex(g @ (solver.A @ x)) * s})
        }
    # vertical: core up by 1 m, chamber pressure zero. The chamber gains the volume swept by
    # the core face and loses what the wetted surface sweeps outward (into the chamber).
    g = _pattern(disc, "core", {"u_r": 0.0, "u_z": 1.0})
    xv = solver.solve(g)
    wet = np.zeros(disc.n_dofs)
    wet[: disc.n_u] = disc.surface_vector("wetted")
    gain = complex(geom.core_face_area - wet @ xv)
    area = abs(gain)
    base = {"piston_area": area, "volume_gain": gain, "compliance": None, "core_force": None}
    out = {"vertical": (xv, 1.0, s, base | {"stiffness": complex(g @ (solver.A @ xv)) * s})}
    if "bulge" in cases:
        # bulge: unit chamber pressure, load -p n on the wetted surface, core and can held
        load = -wet
        xb = solver.solve(np.zeros(disc.n_dofs), load)
        compliance = -complex(wet @ xb) / s  # chamber volume increase per Pa
        # upward force on the held core: fluid on its face plus the rubber's reaction
        core_force = complex(geom.core_face_area - g @ (solver.A @ xb - load))
        out["bulge"] = (
            xb,
            1.0 / s,
            1.0,
            base
            | {
                "compliance": compliance,
                "core_force": core_force,
                "stiffness": area**2 / compliance,
            },
        )
    return {c: out[c] for c in cases}


def _bush(disc, material, case, frequency):
    motion = {
        "axial": {"u_r": 0.0, "u_z": 1.0},
        "radial": {"u_r": 1.0, "u_theta": -1.0, "u_z": 0.0},
        "torsional": {"u_theta": lambda r: r},
    }[case]
    solver = _Solver(disc, material, frequency, _all_dofs(disc, ("inner", "outer")))
    g = _pattern(disc, "inner", motion)
    x = solver.solve(g)
    s = solver.scale
    return x, 1.0, s, _empty() | {"stiffness": complex(g @ (solver.A @ x)) * s}


def _tube(disc, material, frequency):
    ends = np.concatenate([disc.boundary_dofs("bottom", "u_z"), disc.boundary_dofs("top", "u_z")])
    solver = _Solver(disc, material, frequency, ends)
    inner = np.zeros(disc.n_dofs)
    inner[: disc.n_u] = disc.surface_vector("inner")
    x = solver.solve(np.zeros(disc.n_dofs), -inner)
    s = solver.scale
    compliance = -complex(inner @ x) / s
    return x, 1.0 / s, 1.0, _empty() | {"compliance": compliance, "stiffness": 1.0 / compliance}


def complex_stiffness(
    geometry, material: RubberMaterial, case: str, *, mesh_size=None, **kwargs
) -> complex:
    """Shorthand for ``solve(...).stiffness``: the complex stiffness, N/m (N m/rad).

    Keyword arguments are those of :func:`solve`.

    Examples
    --------
    >>> from mountctl.fe import MainRubber, complex_stiffness
    >>> from mountctl.presets import yim2002_rubber_material
    >>> k = complex_stiffness(MainRubber(), yim2002_rubber_material(), "vertical")
    >>> round(k.real / 1e3), round(k.imag / k.real, 3)  # N/mm, loss factor
    (393, 0.08)
    """
    return solve(geometry, material, case, mesh_size=mesh_size, **kwargs).stiffness
