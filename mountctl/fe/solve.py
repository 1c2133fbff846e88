"""The linear solve of one load case and the complex stiffness it yields.

The load cases are those of :mod:`~mountctl.fe.cases`; each is one direct solve of the mixed
system of :mod:`~mountctl.fe.mixed` for a unit input, and its result an
:class:`~mountctl.fe.result.FEResult`.

Viscoelasticity. With ``frequency=None`` (quasi-static, no inertia) the problem is solved once
with the real moduli and the complex stiffness is ``K (1 + i eta)``: for a homogeneous material
whose moduli all carry the factor ``(1 + i eta)`` this is exact, not an approximation (every
stiffness is proportional to G at fixed Poisson's ratio). With a ``frequency`` (Hz) the complex
system ``K(G*, kappa*) - omega^2 rho M`` is solved, which adds the rubber's inertia.

A displacement-driven case prescribes a unit rigid motion g on the driven boundary; its
stiffness is the generalized reaction ``g . (A x)``. A pressure case loads a surface with a
unit pressure; its compliance is the volume the surface encloses more, ``dV/dp``.
"""

from __future__ import annotations

import time
from typing import NamedTuple

import numpy as np

from .._validate import finite_output, nonnegative
from .cases import _DRIVEN, _HELD, CASES, _case_harmonic
from .dirichlet import _Solver
from .geometry import DEFAULT_GRADING, AnnularBush, MainRubber
from .material import RubberMaterial
from .mixed import Discretization, discretize
from .result import FEResult

__all__ = ["CASES", "FEResult", "complex_stiffness", "solve"]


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
        The rubber body (lengths in m).
    material : RubberMaterial
        The rubber (moduli in Pa, density in kg/m^3).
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
    options = {"frequency": frequency, "formulation": formulation, "order": order}
    return _solve_groups(
        geometry, material, ((case,),), mesh_size=mesh_size, grading=grading, **options
    )[case]


def _solve_groups(
    geometry, material, groups, *, mesh=None, mesh_size=None, grading=DEFAULT_GRADING, **options
) -> dict:
    """Solve groups of cases on one mesh, one factorization per group (of one harmonic).

    Without ``mesh``, the geometry is meshed with ``mesh_size`` (m; default
    ``geometry.default_mesh_size``) and ``grading``. ``options`` are those of
    :func:`_solve_on_mesh`. Returns ``{case: FEResult}``; each group's ``solve_time`` counts
    from the end of the previous group (the first from before the meshing).
    """
    if mesh_size is None:
        mesh_size = geometry.default_mesh_size
    t0 = time.perf_counter()
    if mesh is None:
        mesh = geometry.mesh(mesh_size, grading=grading)
    out = {}
    for group in groups:
        out |= _solve_on_mesh(
            geometry, material, group, mesh, mesh_size=mesh_size, t0=t0, **options
        )
        t0 = time.perf_counter()
    return out


def _solve_on_mesh(
    geometry,
    material,
    cases,
    mesh,
    *,
    mesh_size: float,
    frequency=None,
    formulation: str = "taylor-hood",
    order: int = 2,
    t0: float | None = None,
) -> dict:
    """Solve several cases of one harmonic on one mesh (one factorization).

    ``t0`` is the :func:`time.perf_counter` reading the results' ``solve_time`` counts from
    (default: now).
    """
    t0 = time.perf_counter() if t0 is None else t0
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
        solver = _Solver(disc, material, frequency, _held(disc, geometry))
        raw = {cases[0]: _driven(disc, solver, cases[0])[1]}
    else:
        raw = {"pressure": _tube(disc, material, frequency)}
    elapsed = time.perf_counter() - t0
    out = {}
    for case, (x, scale_u, scale_p, fields) in raw.items():
        where = f"G = {material.shear_modulus:g} Pa, frequency = {frequency} Hz"
        finite_output(
            {k: v for k, v in fields.items() if v is not None}, f"the {case} case's", where
        )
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


class _Raw(NamedTuple):
    """A solved case before it becomes an :class:`FEResult`: the solution vector, the
    factors that turn its displacement and pressure into complex fields, and the fields."""

    x: np.ndarray
    displacement_scale: complex
    pressure_scale: complex
    fields: dict


def _held(disc: Discretization, geometry) -> np.ndarray:
    return np.concatenate([disc.boundary_dofs(b) for b in _HELD[type(geometry)]])


def _fields(**values) -> dict:
    """The case-specific fields of :class:`FEResult` (those not given are ``None``)."""
    return {
        "piston_area": None,
        "volume_gain": None,
        "compliance": None,
        "core_force": None,
    } | values


def _driven(disc: Discretization, solver: _Solver, case: str):
    """Unit rigid motion of the driven boundary: the motion g and the raw result."""
    boundary, motion = _DRIVEN[case]
    g = _pattern(disc, boundary, motion)
    x = solver.solve(g)
    stiffness = complex(g @ (solver.A @ x)) * solver.scale
    return g, _Raw(x, 1.0, solver.scale, _fields(stiffness=stiffness))


def _surface(disc: Discretization, name: str) -> np.ndarray:
    """Volume a surface sweeps out of the rubber, per unit of each DOF: dV = v . x, m^2."""
    v = np.zeros(disc.n_dofs)
    v[: disc.n_u] = disc.surface_vector(name)
    return v


def _pressurized(solver: _Solver, surface: np.ndarray):
    """Unit pressure on a surface: the solution and the growth of the volume the pressure
    acts in, dV/dp (m^3/Pa)."""
    x = solver.solve(np.zeros(surface.size), -surface)
    return x, -complex(surface @ x) / solver.scale


def _main_rubber(geom: MainRubber, disc, material, cases, frequency) -> dict:
    solver = _Solver(disc, material, frequency, _held(disc, geom))
    if cases == ("horizontal",):
        return {"horizontal": _driven(disc, solver, "horizontal")[1]}
    # vertical: core up by 1 m, chamber pressure zero. The chamber gains the volume swept by
    # the core face and loses what the wetted surface sweeps outward (into the chamber).
    g, vertical = _driven(disc, solver, "vertical")
    wet = _surface(disc, "wetted")
    gain = complex(geom.core_face_area - wet @ vertical.x)
    area = abs(gain)
    vertical.fields.update(piston_area=area, volume_gain=gain)
    out = {"vertical": vertical}
    if "bulge" in cases:
        # bulge: unit chamber pressure, load -p n on the wetted surface, core and can held
        xb, compliance = _pressurized(solver, wet)
        # upward force on the held core: fluid on its face plus the rubber's reaction
        core_force = complex(geom.core_face_area - g @ (solver.A @ xb + wet))
        out["bulge"] = _Raw(
            xb,
            1.0 / solver.scale,
            1.0,
            _fields(
                piston_area=area,
                volume_gain=gain,
                compliance=compliance,
                core_force=core_force,
                stiffness=area**2 / compliance,
            ),
        )
    return {c: out[c] for c in cases}


def _tube(disc, material, frequency):
    ends = np.concatenate([disc.boundary_dofs("bottom", "u_z"), disc.boundary_dofs("top", "u_z")])
    solver = _Solver(disc, material, frequency, ends)
    x, compliance = _pressurized(solver, _surface(disc, "inner"))
    return _Raw(
        x, 1.0 / solver.scale, 1.0, _fields(compliance=compliance, stiffness=1.0 / compliance)
    )


def complex_stiffness(
    geometry, material: RubberMaterial, case: str, *, mesh_size=None, **kwargs
) -> complex:
    """Shorthand for ``solve(...).stiffness``: the complex stiffness, N/m (N m/rad).

    Parameters
    ----------
    geometry, material, case, mesh_size
        As for :func:`solve`: the body (m), the rubber (Pa, kg/m^3), the load case and the
        element size (m).
    **kwargs
        The other keywords of :func:`solve` (``frequency`` in Hz, ``formulation``,
        ``order``, ``grading``).

    Returns
    -------
    complex
        In the units of :attr:`FEResult.units`.

    Examples
    --------
    >>> from mountctl.fe import MainRubber, complex_stiffness
    >>> from mountctl.presets import yim2002_rubber_material
    >>> k = complex_stiffness(MainRubber(), yim2002_rubber_material(), "vertical")
    >>> round(k.real / 1e3), round(k.imag / k.real, 3)  # N/mm, loss factor
    (393, 0.08)
    """
    return solve(geometry, material, case, mesh_size=mesh_size, **kwargs).stiffness
