"""The result of one finite element load case: the complex stiffness and the fields.

A :class:`FEResult` holds the solve's inputs (geometry, material, case, mesh, formulation,
frequency) beside its outputs, so that a stiffness always travels with what produced it.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..mount.results import _Result
from .cases import _UNITS
from .material import RubberMaterial
from .plots import deformed_shape_plot

__all__ = ["FEResult"]


@dataclass(frozen=True, eq=False, repr=False)
class FEResult(_Result):
    """Finite element solution of one load case for a unit input.

    Attributes
    ----------
    geometry : MainRubber, AnnularBush or ThickTube
        The body solved (lengths in m).
    material : RubberMaterial
        The rubber (moduli in Pa, density in kg/m^3).
    case : str
        The load case, see :data:`~mountctl.fe.CASES`.
    stiffness : complex
        Complex stiffness ``K (1 + i eta_eff)``: N/m for translations, N m/rad for the
        torsional case, Pa/m^3 (pressure per volume) for the tube. For ``"bulge"`` it is
        ``K_b* = A_c^2 / C*`` with A_c the piston area of the vertical case.
    piston_area : float or None
        Equivalent piston area A_c = ``|dV/dx_core|``, m^2 (``"vertical"`` and ``"bulge"``).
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

    _plotter = staticmethod(deformed_shape_plot)

    @property
    def complex(self) -> complex:
        """K*, in :attr:`units` (python-control's name; alias ``stiffness``)."""
        return self.stiffness

    def _summary(self):
        f = "quasi-static" if self.frequency is None else f"{self.frequency:g} Hz"
        return [
            f"{type(self.geometry).__name__}, case={self.case!r}, {self.formulation}, "
            f"{self.harmonic}, {f}",
            f"K* = {self.storage_stiffness:.6g} {self.units} (1 + {self.loss_factor:.4g} i); "
            f"{self.n_dofs} dofs, mesh size {self.mesh_size:g} m, {self.solve_time:.2g} s",
        ]

    def _columns(self):
        """One row per mesh vertex: ``r_m, z_m``, the displacement per unit input
        (``{component}_real_m, {component}_imag_m``) and ``pressure_real_pa, pressure_imag_pa``."""
        r, z = np.asarray(self.mesh.p)
        cols = {"r_m": r, "z_m": z}
        for name, u in zip(self.components, self.displacement, strict=True):
            cols[f"{name}_real_m"], cols[f"{name}_imag_m"] = u.real, u.imag
        if self.pressure is not None:
            cols["pressure_real_pa"] = self.pressure.real
            cols["pressure_imag_pa"] = self.pressure.imag
        return cols

    @property
    def storage_stiffness(self) -> float:
        """Re K*, in the units of ``stiffness``."""
        return float(np.real(self.stiffness))

    @property
    def loss_factor(self) -> float:
        """eta_eff = Im K* / Re K*."""
        return float(np.imag(self.stiffness) / np.real(self.stiffness))

    @property
    def units(self) -> str:
        """Units of ``stiffness``."""
        return _UNITS[self.case]
