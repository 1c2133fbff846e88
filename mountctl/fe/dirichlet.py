"""The discrete system of one load case: the Dirichlet partition and its factorization.

The system matrix ``K(G, kappa) - omega^2 rho M`` of :mod:`~mountctl.fe.mixed` is split into
the held (prescribed) and the free unknowns and the free block factorized once; every load
case on the same mesh and harmonic is then one pair of triangular solves, its accuracy checked
by the residual.
"""

from __future__ import annotations

import math

import numpy as np
import scipy.sparse.linalg as spla

from .mixed import Discretization

__all__: list[str] = []


class _Solver:
    """Dirichlet partition and one factorization of the system matrix."""

    def __init__(self, disc: Discretization, material, frequency, fixed):
        self.disc = disc
        # the operator in units of its own size, A_phys = scale A: the shear modulus, plus the
        # inertia term over the unit-modulus stiffness with a frequency, so that a very soft
        # or very stiff rubber solves as well as any (the problem is linear in G and rho w^2)
        g_ref = material.shear_modulus
        G, kappa = 1.0, material.bulk_modulus / g_ref
        if frequency is None:
            self.scale = complex(g_ref, g_ref * material.loss_factor)
            w2rho = 0.0
        else:
            w2rho = (2 * math.pi * frequency) * (2 * math.pi * frequency) * material.density
            if not math.isfinite(w2rho):
                raise ValueError(
                    f"frequency = {frequency!r} Hz: the inertia term (2 pi f)^2 rho overflows"
                )
            ell2 = float(disc.mass.diagonal().sum()) / float(disc.stiffness.diagonal().sum())
            g_ref = g_ref + w2rho * ell2
            self.scale = g_ref
            G, kappa = material.complex_shear_modulus / g_ref, material.complex_bulk_modulus
            kappa = math.inf if math.isinf(abs(kappa)) else kappa / g_ref
            w2rho = w2rho / g_ref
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
        res = _norm(self.a_ff @ xf - rhs) if np.all(np.isfinite(xf)) else np.inf
        return xf, res, max(_norm(rhs), 1e-300)


def _norm(v: np.ndarray) -> float:
    """Euclidean norm, scaled so that its squares cannot overflow (a stiff rubber's forces)."""
    peak = float(np.abs(v).max()) if v.size else 0.0
    return peak * float(np.linalg.norm(v / peak)) if 0.0 < peak < math.inf else peak
