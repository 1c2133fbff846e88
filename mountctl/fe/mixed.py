"""Weak forms and assembled operators of the axisymmetric rubber body (scikit-fem).

The body is a solid of revolution; its displacement is expanded in Fourier harmonics of the
angle theta, and each harmonic is a 2-D problem on the meridian section (r, z):

* ``"axisymmetric"`` (n = 0): ``u = (u_r(r, z), u_z(r, z))``;
* ``"fourier1"`` (n = 1): ``u_r = U_r cos(theta)``, ``u_theta = U_theta sin(theta)``,
  ``u_z = U_z cos(theta)``, pressure ``P cos(theta)``: the lateral (x) load case;
* ``"torsion"`` (n = 0): ``u_theta(r, z)`` alone, isochoric, no pressure.

The n = 1 strains (amplitudes of cos(theta) for the normal and rz components, of sin(theta)
for the r-theta and theta-z shears) are

.. math::

    \\varepsilon_{rr} = \\partial_r U_r,\\quad
    \\varepsilon_{\\theta\\theta} = (U_r + U_\\theta)/r,\\quad
    \\varepsilon_{zz} = \\partial_z U_z,\\quad
    \\gamma_{rz} = \\partial_z U_r + \\partial_r U_z,

    \\gamma_{r\\theta} = \\partial_r U_\\theta - (U_r + U_\\theta)/r,\\quad
    \\gamma_{\\theta z} = \\partial_z U_\\theta - U_z/r,

and the integral over theta of a product of two such fields is pi times the product of the
amplitudes (2 pi for n = 0): that weight, times r, sits inside every form (as in scikit-fem's
axisymmetric example ``ex50``). A lateral rigid translation X of the core is
``U_r = X, U_theta = -X, U_z = 0``; its virtual work with these weights is the force F_x.

Why the n = 1 harmonic for the horizontal case rather than a 3-D model: body, bonds and
material are axisymmetric and the load (a lateral translation of the core, its rotation
held) is exactly the first cos/sin harmonic, so the n = 1 field *is* the 3-D solution, not
an approximation of it. It costs one 2-D solve with three components on the same mesh as
the vertical case (about 1.4 times the unknowns) instead of a 3-D mesh of the same resolution
with hundreds of times more unknowns, and its accuracy follows the same mesh study.

Formulations (mixed displacement-pressure, locking-free, Taylor-Hood):

.. math::

    \\int 2G\\, \\mathrm{dev}\\,\\varepsilon(u) : \\varepsilon(v) - p\\, \\mathrm{div}\\, v
    = \\ell(v),\\qquad
    -\\int q\\,(\\mathrm{div}\\, u + p/\\kappa) = 0,

with P2 displacements and P1 pressure (the pressure block is ``-C/kappa``, zero at nu = 0.5).
The plain displacement formulation ``2G dev eps : eps + kappa div u div v`` (P1 or P2, nu <
0.5 only) is kept as the locking baseline of the benchmark. The operators are assembled for
G = 1 and kappa = 1 and scaled by the material at solve time (:meth:`Discretization.operator`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

__all__ = ["FORMULATIONS", "HARMONICS", "Discretization", "discretize"]

HARMONICS = {
    "axisymmetric": ("u_r", "u_z"),
    "fourier1": ("u_r", "u_theta", "u_z"),
    "torsion": ("u_theta",),
}
FORMULATIONS = ("taylor-hood", "displacement")
_WEIGHT = {"axisymmetric": 2 * math.pi, "fourier1": math.pi, "torsion": 2 * math.pi}


def _strains(u, r, harmonic):
    """Normal strains and engineering shears (lists of arrays) of a field ``u``."""
    g, v = u.grad, np.asarray(u)
    if harmonic == "axisymmetric":
        normal = [g[0][0], v[0] / r, g[1][1]]
        shear = [g[0][1] + g[1][0]]
    elif harmonic == "fourier1":
        ur, ut, uz = v
        normal = [g[0][0], (ur + ut) / r, g[2][1]]
        shear = [g[0][1] + g[2][0], g[1][0] - (ur + ut) / r, g[1][1] - uz / r]
    else:  # torsion: the scalar u_theta
        normal = []
        shear = [g[0] - v / r, g[1]]
    return normal, shear


def _div(u, r, harmonic):
    n, _ = _strains(u, r, harmonic)
    return n[0] + n[1] + n[2]


def _forms(harmonic):
    from skfem import BilinearForm

    wt = _WEIGHT[harmonic]

    @BilinearForm
    def deviatoric(u, v, w):
        r = w.x[0]
        nu_, su = _strains(u, r, harmonic)
        nv, sv = _strains(v, r, harmonic)
        e = sum(a * b for a, b in zip(nu_, nv, strict=True))
        e = e + 0.5 * sum(a * b for a, b in zip(su, sv, strict=True))
        if nu_:
            e = e - (nu_[0] + nu_[1] + nu_[2]) * (nv[0] + nv[1] + nv[2]) / 3.0
        return 2.0 * e * wt * r

    @BilinearForm
    def dilatation(u, v, w):
        r = w.x[0]
        return _div(u, r, harmonic) * _div(v, r, harmonic) * wt * r

    @BilinearForm
    def divergence(u, q, w):
        r = w.x[0]
        return -q * _div(u, r, harmonic) * wt * r

    @BilinearForm
    def pressure_mass(p, q, w):
        return p * q * wt * w.x[0]

    @BilinearForm
    def mass(u, v, w):
        val = np.asarray(u) * np.asarray(v)
        if val.ndim == 3:
            val = val.sum(axis=0)
        return val * wt * w.x[0]

    return deviatoric, dilatation, divergence, pressure_mass, mass


@dataclass(frozen=True, eq=False)
class Discretization:
    """Assembled operators of one harmonic on one mesh, for unit moduli.

    Attributes
    ----------
    mesh : skfem.MeshTri
    harmonic : str
        ``"axisymmetric"``, ``"fourier1"`` or ``"torsion"``.
    formulation : str
        ``"taylor-hood"`` (P2/P1 mixed) or ``"displacement"``.
    order : int
        Polynomial order of the displacement.
    basis_u, basis_p : skfem.Basis
        Displacement and pressure bases (``basis_p`` is None without a pressure field).
    stiffness : sparse matrix
        ``int 2 dev eps(u) : eps(v)`` (G = 1), (n_u, n_u).
    dilatation : sparse matrix or None
        ``int div u div v`` (kappa = 1), for the displacement formulation.
    divergence : sparse matrix or None
        ``-int q div u``, (n_p, n_u).
    pressure_mass : sparse matrix or None
        ``int p q``, (n_p, n_p).
    mass : sparse matrix
        ``int u . v`` (rho = 1), (n_u, n_u).
    """

    mesh: object
    harmonic: str
    formulation: str
    order: int
    basis_u: object
    basis_p: object
    stiffness: sp.spmatrix
    dilatation: sp.spmatrix | None
    divergence: sp.spmatrix | None
    pressure_mass: sp.spmatrix | None
    mass: sp.spmatrix

    @property
    def components(self) -> tuple[str, ...]:
        """Names of the displacement components."""
        return HARMONICS[self.harmonic]

    @property
    def n_u(self) -> int:
        """Number of displacement unknowns."""
        return self.basis_u.N

    @property
    def n_p(self) -> int:
        """Number of pressure unknowns (0 without a pressure field)."""
        return 0 if self.basis_p is None else self.basis_p.N

    @property
    def n_dofs(self) -> int:
        """Total number of unknowns (before the Dirichlet conditions)."""
        return self.n_u + self.n_p

    def component_dofs(self, component: str) -> np.ndarray:
        """Global indices of the DOFs of one displacement component."""
        if component not in self.components:
            raise ValueError(f"component must be one of {self.components}, got {component!r}")
        if len(self.components) == 1:
            return np.arange(self.n_u)
        return self.basis_u.split_indices()[self.components.index(component)]

    def boundary_dofs(self, boundary: str, component: str | None = None) -> np.ndarray:
        """Global DOF indices on a named boundary (one component, or all of them)."""
        names = self.mesh.boundaries
        if boundary not in names:
            raise ValueError(f"boundary must be one of {sorted(names)}, got {boundary!r}")
        dofs = np.asarray(self.basis_u.get_dofs(names[boundary]).all(), dtype=np.int64)
        if component is None:
            return dofs
        return np.intersect1d(dofs, self.component_dofs(component))

    def dof_coordinates(self) -> np.ndarray:
        """Coordinates (2, n_u) of the displacement DOFs, m."""
        return self.basis_u.doflocs

    def surface_vector(self, boundary: str) -> np.ndarray:
        """Vector s with ``s @ u = int_boundary u . n 2 pi r ds`` (n the outward normal).

        Axisymmetric harmonic only. ``s @ u`` is the volume swept outward by the boundary
        (m^3 per unit of ``u``); a uniform pressure p on the boundary loads the body by
        ``-p s``.
        """
        if self.harmonic != "axisymmetric":
            raise ValueError(
                f"surface_vector needs the axisymmetric harmonic, not {self.harmonic!r}"
            )
        from skfem import FacetBasis, LinearForm

        fb = FacetBasis(
            self.mesh,
            self.basis_u.elem,
            facets=self.mesh.boundaries[boundary],
            intorder=2 * self.order + 1,
        )

        @LinearForm
        def flux(v, w):
            return (v[0] * w.n[0] + v[1] * w.n[1]) * 2 * math.pi * w.x[0]

        return flux.assemble(fb)

    def operator(self, shear_modulus, bulk_modulus, omega2_rho=0.0) -> sp.csc_matrix:
        """System matrix for moduli G, kappa (Pa, real or complex) and omega^2 rho.

        Taylor-Hood: ``[[G A - omega^2 rho M, B^T], [B, -C / kappa]]`` (the pressure block
        vanishes for ``kappa = inf``); displacement: ``G A + kappa D - omega^2 rho M``;
        torsion: ``G A - omega^2 rho M``.
        """
        k_uu = shear_modulus * self.stiffness
        if omega2_rho != 0.0:
            k_uu = k_uu - omega2_rho * self.mass
        if self.formulation == "displacement" and self.harmonic != "torsion":
            if math.isinf(abs(bulk_modulus)):
                raise ValueError(
                    "the displacement formulation needs a finite bulk modulus "
                    "(poisson_ratio < 0.5); use formulation='taylor-hood'"
                )
            return (k_uu + bulk_modulus * self.dilatation).tocsc()
        if self.basis_p is None:
            return k_uu.tocsc()
        c = self.pressure_mass * (0.0 if math.isinf(abs(bulk_modulus)) else -1.0 / bulk_modulus)
        return sp.bmat([[k_uu, self.divergence.T], [self.divergence, c]], format="csc")


def discretize(mesh, harmonic: str, formulation: str = "taylor-hood", order: int = 2):
    """Assemble the unit-modulus operators of ``harmonic`` on ``mesh``.

    Parameters
    ----------
    mesh : skfem.MeshTri
        Meridian section, coordinates (r, z) in m, r > 0 everywhere.
    harmonic : {"axisymmetric", "fourier1", "torsion"}
    formulation : {"taylor-hood", "displacement"}
        Taylor-Hood needs ``order = 2`` (P2/P1).
    order : {1, 2}
        Displacement polynomial order.

    Returns
    -------
    Discretization
    """
    from skfem import Basis, ElementTriP1, ElementTriP2, ElementVector, asm

    if harmonic not in HARMONICS:
        raise ValueError(f"harmonic must be one of {tuple(HARMONICS)}, got {harmonic!r}")
    if formulation not in FORMULATIONS:
        raise ValueError(f"formulation must be one of {FORMULATIONS}, got {formulation!r}")
    if order not in (1, 2):
        raise ValueError(f"order must be 1 or 2, got {order!r}")
    if formulation == "taylor-hood" and order != 2:
        raise ValueError("the Taylor-Hood formulation is P2/P1: order must be 2")
    if np.min(mesh.p[0]) <= 0.0:
        raise ValueError(
            f"the section must lie at r > 0 (min r = {np.min(mesh.p[0])!r} m): the axis is "
            "not part of these bodies"
        )
    scalar = ElementTriP2() if order == 2 else ElementTriP1()
    ncomp = len(HARMONICS[harmonic])
    elem = scalar if ncomp == 1 else ElementVector(scalar, dim=ncomp)
    basis_u = Basis(mesh, elem, intorder=2 * order + 1)
    deviatoric, dilatation, divergence, pressure_mass, mass = _forms(harmonic)
    a = asm(deviatoric, basis_u)
    m = asm(mass, basis_u)
    basis_p = d = b = c = None
    if harmonic != "torsion":
        if formulation == "taylor-hood":
            basis_p = basis_u.with_element(ElementTriP1())
            b = asm(divergence, basis_u, basis_p)
            c = asm(pressure_mass, basis_p)
        else:
            d = asm(dilatation, basis_u)
    return Discretization(
        mesh=mesh,
        harmonic=harmonic,
        formulation=formulation,
        order=order,
        basis_u=basis_u,
        basis_p=basis_p,
        stiffness=a,
        dilatation=d,
        divergence=b,
        pressure_mass=c,
        mass=m,
    )
