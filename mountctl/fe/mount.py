"""From the main rubber's FE results to the hydraulic mount's parameters (paper Tables 2-3).

The three complex stiffnesses K_m*, K_b*, K_h* (eqs. 1-3) and the equivalent piston area A_c
of the upper chamber are exactly the main-rubber fields of :class:`mountctl.HydraulicMount`;
:func:`hydraulic_mount_fields` maps them and :func:`fe_hydraulic_mount` puts them into a mount
whose fluid and track are taken from another parameter set (Table 3 by default).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

from ..mount.params import HydraulicMount
from ..mount.presets import yim2002_mount
from .geometry import DEFAULT_GRADING, MainRubber
from .material import RubberMaterial, yim2002_rubber_material
from .result import FEResult
from .solve import _solve_groups

__all__ = [
    "MainRubberStiffness",
    "fe_hydraulic_mount",
    "hydraulic_mount_fields",
    "main_rubber_stiffness",
]

#: The main rubber's cases by harmonic: vertical and bulge share one factorization.
_GROUPS = (("vertical", "bulge"), ("horizontal",))


@dataclass(frozen=True, eq=False)
class MainRubberStiffness:
    """The main rubber's three load cases on one mesh.

    Attributes
    ----------
    geometry : MainRubber
        The main rubber's section (lengths in m).
    material : RubberMaterial
        The rubber (moduli in Pa, density in kg/m^3).
    vertical, bulge, horizontal : FEResult
        The three load cases (stiffnesses in N/m), see :mod:`~mountctl.fe.cases`.
    """

    geometry: MainRubber
    material: RubberMaterial
    vertical: FEResult
    bulge: FEResult
    horizontal: FEResult

    @property
    def chamber_area(self) -> float:
        """Equivalent piston area A_c = ``|dV/dx_core|``, m^2."""
        return self.vertical.piston_area

    @property
    def solve_time(self) -> float:
        """Wall time of the three cases, s."""
        return self.vertical.solve_time + self.horizontal.solve_time

    def mount_fields(self) -> dict:
        """The :class:`~mountctl.HydraulicMount` fields, see :func:`hydraulic_mount_fields`."""
        return hydraulic_mount_fields(self.vertical, self.bulge, self.horizontal)


def main_rubber_stiffness(
    geometry: MainRubber | None = None,
    material: RubberMaterial | None = None,
    *,
    mesh_size=None,
    frequency=None,
    grading: float = DEFAULT_GRADING,
    formulation: str = "taylor-hood",
    order: int = 2,
) -> MainRubberStiffness:
    """Vertical, bulge and horizontal complex stiffness of the main rubber (paper Table 2).

    The vertical and bulge cases share one axisymmetric factorization; the horizontal case is
    the Fourier n = 1 harmonic on the same mesh.

    Parameters
    ----------
    geometry : MainRubber, optional
        The section (lengths in m); default ``MainRubber()``.
    material : RubberMaterial, optional
        The rubber (Pa, kg/m^3); default Table 1,
        :func:`mountctl.presets.yim2002_rubber_material`.
    mesh_size : float, optional
        Element size, m (default ``geometry.default_mesh_size``).
    frequency : float, optional
        Hz, to include the rubber's inertia; ``None``: quasi-static.
    grading : float
        Mesh grading towards the corners, in [0, 1).
    formulation : {"taylor-hood", "displacement"}
        See :func:`~mountctl.fe.solve` (``"displacement"`` is the locking baseline).
    order : {1, 2}
        Displacement order of the ``"displacement"`` formulation.

    Returns
    -------
    MainRubberStiffness

    Examples
    --------
    >>> from mountctl.fe import main_rubber_stiffness
    >>> res = main_rubber_stiffness()
    >>> f = res.mount_fields()
    >>> [round(f[k] / 1e3) for k in ("k_rubber", "k_bulge", "k_horizontal")]  # N/mm
    [393, 110, 116]
    >>> round(f["chamber_area"] * 1e6), round(f["eta_rubber"], 6)  # mm^2; Table 1 loss factor
    (1251, 0.08)
    """
    geometry = MainRubber() if geometry is None else geometry
    if not isinstance(geometry, MainRubber):
        raise ValueError(f"geometry must be a MainRubber, got {geometry!r}")
    material = yim2002_rubber_material() if material is None else material
    options = {"frequency": frequency, "formulation": formulation, "order": order}
    res = _solve_groups(
        geometry, material, _GROUPS, mesh_size=mesh_size, grading=grading, **options
    )
    return MainRubberStiffness(geometry=geometry, material=material, **res)


def hydraulic_mount_fields(vertical: FEResult, bulge: FEResult, horizontal: FEResult) -> dict:
    """Main-rubber fields of :class:`~mountctl.HydraulicMount` from the three FE cases.

    ``k_* = Re K*`` and ``eta_* = Im K* / Re K*`` (eqs. 1-3); ``chamber_area`` is the vertical
    case's equivalent piston area A_c.

    Parameters
    ----------
    vertical : FEResult
        Case ``"vertical"``: K_m* (N/m) and the piston area (m^2).
    bulge : FEResult
        Case ``"bulge"``: K_b* (N/m).
    horizontal : FEResult
        Case ``"horizontal"``: K_h* (N/m).

    Returns
    -------
    dict
        ``k_rubber``, ``eta_rubber``, ``k_bulge``, ``eta_bulge``, ``k_horizontal``,
        ``eta_horizontal`` (N/m and dimensionless) and ``chamber_area`` (m^2).
    """
    for name, res, case in (
        ("vertical", vertical, "vertical"),
        ("bulge", bulge, "bulge"),
        ("horizontal", horizontal, "horizontal"),
    ):
        if not isinstance(res, FEResult) or res.case != case:
            raise ValueError(f"{name} must be the FEResult of case {case!r}, got {res!r}")
    return {
        "k_rubber": vertical.storage_stiffness,
        "eta_rubber": vertical.loss_factor,
        "k_bulge": bulge.storage_stiffness,
        "eta_bulge": bulge.loss_factor,
        "k_horizontal": horizontal.storage_stiffness,
        "eta_horizontal": horizontal.loss_factor,
        "chamber_area": vertical.piston_area,
    }


def fe_hydraulic_mount(
    stiffness: MainRubberStiffness, base: HydraulicMount | None = None
) -> HydraulicMount:
    """A hydraulic mount with the FE main rubber and the fluid and track of ``base``.

    Parameters
    ----------
    stiffness : MainRubberStiffness
        The FE main rubber (N/m, m^2), from :func:`main_rubber_stiffness`.
    base : HydraulicMount, optional
        Supplies the track, the fluid and the rest (default: Table 3,
        :func:`mountctl.presets.yim2002_mount`).

    Returns
    -------
    HydraulicMount
    """
    if not isinstance(stiffness, MainRubberStiffness):
        raise ValueError(f"stiffness must be a MainRubberStiffness, got {stiffness!r}")
    base = yim2002_mount() if base is None else base
    return replace(base, **stiffness.mount_fields())
