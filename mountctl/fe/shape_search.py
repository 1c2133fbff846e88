"""How the default main-rubber shape was chosen: fit the shape to Tables 2-3.

The paper gives the main rubber's material (Table 1) and its FE results (Table 2: vertical
393 N/mm, bulge 110 N/mm, horizontal 116 N/mm; Table 3: piston area 1250 mm^2) but not its
shape. The default :class:`~mountctl.fe.MainRubber` was found once, offline, in three steps
(Table 1's material, quasi-static):

1. **Cylindrical can** (``can_top_radius = can_radius``, six parameters): 400 random shapes
   (357 valid; radii 5-45 mm, bond lengths 3-30 mm) and Nelder-Mead from the best three.
   No such shape reaches the targets: the best drives the core radius to zero and still
   misses, vertical 8 % low and bulge 6 % high at the target piston area. A vertical bond
   to the can carries the vertical load in shear; the vertical-to-horizontal ratio
   393/116 = 3.4 at this size needs compression, i.e. bond faces inclined to the axis.
2. **General section** (both bonds conical, seven parameters; only the three ratios
   K / (G sqrt(A_c)) matter, the size then sets A_c): 300 random shapes, Nelder-Mead from
   the best four: all four reach the targets to 0.05 %, with four different shapes. The
   family is under-determined (seven parameters, four targets), so one more criterion is
   needed. Maximizing the smallest corner angle of the section (:func:`widest_shape`:
   SLSQP, the targets as equality constraints; no thin rubber wedges at the bond edges,
   which also keeps the mesh regular) led from all four starts to the same shape: a
   rectangle (all corners 90 deg).
3. **Rectangular section** (:meth:`MainRubber.conical_ring`, four parameters for four
   targets): :func:`fit_main_rubber` solves the four equations (least squares in log
   ratios) on successively finer meshes; at 24 x 24 cells (grading 0.5) the solution is
   core radius 9.684 mm, bond width 21.267 mm, wall length 31.703 mm, bond angle
   26.017 deg. The default rounds its corners to 0.1 mm.

What no shape of this family can match: the loss factors. A homogeneous hysteretic material
gives every quasi-static stiffness the material's loss factor, 0.08 for Table 1, while
Table 2 lists 0.077 (vertical, bulge) and 0.050 (horizontal). That needs a material model
the paper does not give (frequency-dependent or inhomogeneous rubber, or the ABAQUS run's
time-domain identification); it is reported, not fitted.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import least_squares, minimize

from .geometry import MainRubber
from .material import RubberMaterial, yim2002_rubber_material
from .mount import _GROUPS
from .solve import _solve_groups

__all__ = ["ShapeFit", "evaluate_shape", "fit_main_rubber", "widest_shape"]

#: Table 2-3 targets: vertical, bulge, horizontal stiffness (N/m) and piston area (m^2).
TABLE2_TARGETS = (393e3, 110e3, 116e3, 1250e-6)


@dataclass(frozen=True, eq=False)
class ShapeFit:
    """Result of :func:`fit_main_rubber`.

    Attributes
    ----------
    geometry : MainRubber
        The fitted shape (lengths in m).
    parameters : dict
        ``core_radius``, ``bond_width``, ``wall_length`` (m) and ``bond_angle`` (rad).
    achieved : ndarray (4,)
        Vertical, bulge, horizontal stiffness (N/m) and piston area (m^2) on the fit mesh.
    targets : ndarray (4,)
        The targets, in the units of ``achieved``.
    n_evaluations : int
        Shapes evaluated (three FE cases each).
    """

    geometry: MainRubber
    parameters: dict
    achieved: np.ndarray
    targets: np.ndarray
    n_evaluations: int

    @property
    def relative_error(self) -> np.ndarray:
        """achieved / targets - 1."""
        return self.achieved / self.targets - 1.0


def evaluate_shape(
    geometry: MainRubber, material: RubberMaterial, *, divisions=(16, 16), grading: float = 0.5
) -> np.ndarray:
    """Vertical, bulge, horizontal storage stiffness (N/m) and piston area (m^2).

    On a mesh of fixed ``divisions`` (cells along and across the wall), so that the result
    is a smooth function of the shape.

    Parameters
    ----------
    geometry : MainRubber
        The shape (lengths in m).
    material : RubberMaterial
        The rubber (moduli in Pa); quasi-static.
    divisions : (int, int)
        Cells from core to can and from the wetted to the free surface.
    grading : float
        Mesh grading towards the corners, in [0, 1).

    Returns
    -------
    ndarray (4,)
    """
    mesh = geometry.mesh(divisions=divisions, grading=grading)
    res = _solve_groups(geometry, material, _GROUPS, mesh=mesh, mesh_size=0.0)
    k = [res[case].storage_stiffness for case in ("vertical", "bulge", "horizontal")]
    return np.array([*k, res["vertical"].piston_area])


def _material_and_targets(material, targets):
    """Table 1 for a missing material; the targets as four positive floats."""
    material = yim2002_rubber_material() if material is None else material
    t = np.asarray(targets, dtype=float)
    if t.shape != (4,) or not np.all(np.isfinite(t) & (t > 0)):
        raise ValueError(f"targets must be four positive numbers, got {targets!r}")
    # an engine mount's main rubber: some 1e4..1e8 N/m, a piston of some 1e-5..1e-1 m^2
    for name, value in zip(("vertical", "bulge", "horizontal"), t[:3], strict=True):
        if value < 1e3:
            raise ValueError(
                f"targets: the {name} stiffness {value:g} N/m looks like N/mm (SI units: N/m)"
            )
    if t[3] > 0.1:
        raise ValueError(f"targets: the piston area {t[3]:g} m^2 looks like mm^2 (SI units: m^2)")
    return material, t


def fit_main_rubber(
    material: RubberMaterial | None = None,
    *,
    targets=TABLE2_TARGETS,
    start: dict | None = None,
    divisions=(16, 16),
    grading: float = 0.5,
) -> ShapeFit:
    """Fit a rectangular-section conical ring to the four targets of Tables 2-3.

    Solves ``log(achieved / target) = 0`` for the four parameters of
    :meth:`MainRubber.conical_ring` (``scipy.optimize.least_squares``).

    Parameters
    ----------
    material : RubberMaterial, optional
        Default Table 1.
    targets : sequence of 4 floats
        Vertical, bulge, horizontal stiffness (N/m) and piston area (m^2).
    start : dict, optional
        Initial ``core_radius``, ``bond_width``, ``wall_length`` (m), ``bond_angle`` (rad);
        default: the default shape's.
    divisions : (int, int)
        Cells of the mesh of every evaluation (see :func:`evaluate_shape`).
    grading : float
        Mesh grading towards the corners, in [0, 1).

    Returns
    -------
    ShapeFit
    """
    material, t = _material_and_targets(material, targets)
    names = ("core_radius", "bond_width", "wall_length", "bond_angle")
    p0 = dict(
        core_radius=9.684e-3,
        bond_width=21.267e-3,
        wall_length=31.703e-3,
        bond_angle=math.radians(26.017),
    )
    if start is not None:
        unknown = set(start) - set(names)
        if unknown:
            raise ValueError(f"unknown start parameter {sorted(unknown)[0]!r}; valid: {names}")
        p0 |= start
    count = [0]

    def residual(p):
        count[0] += 1
        try:
            g = MainRubber.conical_ring(*p)
        except ValueError:
            return np.full(4, 10.0)
        return np.log(evaluate_shape(g, material, divisions=divisions, grading=grading) / t)

    x0 = np.array([p0[n] for n in names])
    sol = least_squares(
        residual, x0, x_scale=np.array([1e-3, 1e-3, 1e-3, 1e-2]), diff_step=1e-4, xtol=1e-10
    )
    if not sol.success or np.max(np.abs(sol.fun)) > 1e-3:
        raise RuntimeError(
            f"the shape fit did not reach the targets: residuals {sol.fun} ({sol.message})"
        )
    geom = MainRubber.conical_ring(*sol.x)
    return ShapeFit(
        geometry=geom,
        parameters=dict(zip(names, (float(v) for v in sol.x), strict=True)),
        achieved=t * np.exp(sol.fun),
        targets=t,
        n_evaluations=count[0],
    )


def widest_shape(
    start: MainRubber,
    material: RubberMaterial | None = None,
    *,
    targets=TABLE2_TARGETS,
    divisions=(8, 8),
    grading: float = 0.3,
    maxiter: int = 60,
) -> MainRubber:
    """Step 2 of the search: the shape meeting the targets whose smallest corner is widest.

    SLSQP over the seven parameters of :class:`MainRubber` in units of ``can_radius``
    (only ratios matter; the shape is scaled afterwards to the target piston area): maximize
    t subject to every corner angle >= t and the three stiffness ratios K / (G sqrt(A_c)) of
    ``targets``.

    Parameters
    ----------
    start : MainRubber
        Initial shape (lengths in m; only its proportions matter).
    material : RubberMaterial, optional
        Default Table 1.
    targets : sequence of 4 floats
        Vertical, bulge, horizontal stiffness (N/m) and piston area (m^2).
    divisions : (int, int)
        Cells of the mesh of every evaluation (see :func:`evaluate_shape`).
    grading : float
        Mesh grading towards the corners, in [0, 1).
    maxiter : int
        Iterations of SLSQP.

    Returns
    -------
    MainRubber
        Scaled to the target piston area.
    """
    material, t = _material_and_targets(material, targets)
    G = material.shear_modulus
    ratio_target = t[:3] / (G * math.sqrt(t[3]))
    keys = (
        "core_radius",
        "core_top_radius",
        "core_bond_length",
        "core_height",
        "can_bond_length",
        "can_top_radius",
    )

    unit = start.can_radius  # lengths in units of the start's can radius (a size in m)

    def shape(x, scale=unit):
        return MainRubber(can_radius=scale, **{k: v * scale for k, v in zip(keys, x, strict=True)})

    cache = {}

    def evaluate(x):
        key = tuple(np.round(x, 12))
        if key not in cache:
            g = shape(x)
            y = evaluate_shape(g, material, divisions=divisions, grading=grading)
            cache[key] = (np.log(y[:3] / (G * math.sqrt(y[3])) / ratio_target), g.corner_angles)
        return cache[key]

    x0 = np.array([getattr(start, k) for k in keys]) / unit
    z0 = np.r_[x0, start.corner_angles.min()]
    cons = [
        {"type": "eq", "fun": lambda z: evaluate(z[:6])[0]},
        {"type": "ineq", "fun": lambda z: evaluate(z[:6])[1] - z[6]},
        {"type": "ineq", "fun": lambda z: z[5] - z[1]},  # the core inside the can, at the top
    ]
    bounds = [
        (0.2, 0.95),  # the core inside the can, at the bottom
        (0.2, 3.0),
        (0.15, 3.0),
        (-1.0, 3.0),
        (0.15, 3.0),
        (0.5, 3.0),
        (0.0, 90.0),
    ]
    sol = minimize(
        lambda z: -z[6],
        z0,
        constraints=cons,
        bounds=bounds,
        method="SLSQP",
        options={"maxiter": maxiter, "ftol": 1e-6},
    )
    if not sol.success:
        raise RuntimeError(f"the widest-shape search did not converge: {sol.message}")
    g = shape(sol.x[:6])
    area = evaluate_shape(g, material, divisions=divisions, grading=grading)[3]
    return shape(sol.x[:6], unit * math.sqrt(t[3] / area))
