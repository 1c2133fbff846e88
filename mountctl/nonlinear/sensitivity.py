"""Exact sensitivities of a harmonic-balance solution by the implicit function theorem.

The AFT balance of :mod:`~mountctl.nonlinear.aft` in cosine/sine coefficients,

.. math::

    R(Y, s) = Y - r(s) - G(s)\\, D\\, \\ell(E Y; \\theta(s)) = 0,

holds at the converged Y(s) for every design direction s (a parameter of the linear part G
and the forcing r, of the laws' numbers theta, or the frequency). Differentiating it,

.. math::

    R_Y \\dot Y = \\dot r + \\dot G U + G D (\\ell_\\theta \\dot\\theta), \\qquad
    R_Y = I - G\\, \\mathrm{blockdiag}(D\\, \\mathrm{diag}(\\ell_u) E),

so dY/ds = -R_Y^{-1} R_s with R_Y the Jacobian the Newton iteration forms, and
dU/ds = D (l_u E dY/ds + l_theta dtheta/ds). Differentiating once more along a second
direction (the first, e.g. the frequency, not entering the laws),

.. math::

    R_Y \\ddot Y_{12} = \\ddot r_{12} + \\ddot G_{12} U + \\dot G_1 \\dot U_2
        + \\dot G_2 \\dot U_1
        + G D [(\\ell_{uu} E \\dot Y_2 + \\ell_{u\\theta} \\dot\\theta_2) E \\dot Y_1].

The laws' derivatives l_u, l_theta, l_uu, l_u theta are exact: CasADi differentiates each
:class:`~mountctl.nonlinear.static_law.StaticLaw` symbolically in its sample and its numbers
(compiled once per structure, like the solvers' kernels). The converged solution is first
polished by Newton steps on this residual, so the derivatives are those of the discrete
balance to round-off.
"""

from __future__ import annotations

import threading

import casadi as ca
import numpy as np

from .fourier import _dft_matrices, _layout
from .kernels import compile_function, law_kernel
from .static_law import StaticLaw

__all__ = ["Balance", "law_derivatives"]

_BLOCK = 4096  # samples per call of a derivative kernel
_LOCK = threading.RLock()
_KERNELS: dict = {}


class _LawDerivatives:
    """CasADi kernels of one law structure: (l, l_u, l_theta) and (l_uu, l_u theta)."""

    def __init__(self, law: StaticLaw, compiled: bool = True):
        u = ca.SX.sym("u")
        npar = max(1, len(law.values))
        th = ca.SX.sym("th", npar)
        expr = law.evaluate(u, [th[i] for i in range(len(law.values))])
        lu = ca.jacobian(expr, u)
        lt = ca.jacobian(expr, th).T
        luu = ca.jacobian(lu, u)
        lut = ca.jacobian(lu, th).T
        tag = "".join(c if c.isalnum() else "_" for c in f"{law.fn.__name__}_{law.kind}")
        tag = tag.strip("_")
        self.npar = npar
        self._outs = {1: [expr, lu, lt], 2: [luu, lut]}
        self._values = law_kernel(law, compiled)  # the solver's kernel of (l, l_u)
        self._syms, self._tag, self._compiled = (u, th), tag, compiled
        self._f = {}

    def _function(self, order):
        """The block kernel of ``order`` and its zero-copy buffer, built on first use."""
        if order not in self._f:
            u, th = self._syms
            dense = [ca.densify(o) for o in self._outs[order]]  # buffers take dense results
            scalar = ca.Function(f"sens{order}", [u, th], dense)
            name = f"sens{order}_{self._tag}"
            blk = scalar.map(name, "serial", _BLOCK, [1], [])
            ext = compile_function(blk, name) if self._compiled else None
            f = ext if ext is not None else blk
            self._f[order] = (f, *f.buffer())
        return self._f[order]

    def __call__(self, samples, params, order=1):
        """Arrays over the flat ``samples``: order 0 (l, l_u), 1 (l, l_u, l_theta (n, npar)),
        2 (l_uu, l_u theta (n, npar))."""
        if order == 0:
            return list(self._values(np.asarray(samples, float).ravel(), params))
        s = np.asarray(samples, float).ravel()
        n = s.size
        total = -(-n // _BLOCK) * _BLOCK
        src = np.zeros(total)
        src[:n] = s
        th = np.zeros(self.npar)
        th[: len(params)] = params
        widths = (1, 1, self.npar) if order == 1 else (1, self.npar)
        outs = [np.empty((total, w)) for w in widths]
        with _LOCK:  # a buffer is one set of pointers
            _, buf, trigger = self._function(order)
            buf.set_arg(1, memoryview(th))
            for i in range(0, total, _BLOCK):
                buf.set_arg(0, memoryview(src[i : i + _BLOCK]))
                for j, o in enumerate(outs):
                    buf.set_res(j, memoryview(o[i : i + _BLOCK].reshape(-1)))
                trigger()
        res = [o[:n, 0] if j < len(widths) - 1 else o[:n] for j, o in enumerate(outs)]
        if order == 2:  # an odd law has l''(0) = 0; guard 0 * inf at a sample exactly at 0
            res = [np.where(np.isfinite(o), o, 0.0) for o in res]
        return res


def law_derivatives(law: StaticLaw, compiled: bool = True) -> _LawDerivatives:
    """The cached derivative kernels of ``law``'s structure.

    Parameters
    ----------
    law : StaticLaw
        A channel's law.
    compiled : bool
        Compile to C when a compiler is available (else CasADi's virtual machine).

    Returns
    -------
    callable
        ``kernel(samples, params, order=1)``: (l, l_u, l_theta) or, order 2,
        (l_uu, l_u theta), NumPy arrays over the flat samples.
    """
    if not isinstance(law, StaticLaw):
        raise ValueError(f"exact sensitivities need StaticLaw channel laws, got {law!r}")
    key = (law.structure, bool(compiled))
    with _LOCK:
        if key not in _KERNELS:
            _KERNELS[key] = _LawDerivatives(law, compiled)
        return _KERNELS[key]


class Balance:
    """The AFT balance at a set of points, polished, with its first and mixed sensitivities.

    Phasors follow :mod:`~mountctl.nonlinear.harmonic_balance` (a_k - i b_k, e^{+i omega t});
    ``P`` points, the harmonics ``ks`` (odd only under half-wave symmetry, then sampled over
    half a period), ``nc`` channels.

    Parameters
    ----------
    laws : sequence of StaticLaw
        The channels' laws.
    ks : tuple of int
        Harmonics balanced.
    samples : int
        Time samples over ``span``.
    g : ndarray, complex (P, len(ks), nc, nc)
        Linear gains from channel inputs to channel outputs at each harmonic.
    r : ndarray, complex (P, len(ks), nc)
        Forcing phasors of the channel outputs.
    y0 : ndarray, complex (P, len(ks), nc)
        The converged channel outputs (from the solver).
    polish : int
        Newton steps on this residual before differentiating (one takes a solution
        converged to 1e-10 to round-off).
    """

    def __init__(self, laws, ks, samples, g, r, y0, polish: int = 1):
        self.laws, self.ks = list(laws), tuple(ks)
        self.nc = len(self.laws)
        self.lay = _layout(self.ks)
        self.m = len(self.lay)
        span = np.pi if self.ks[0] != 0 else 2 * np.pi
        self.e, self.d = _dft_matrices(self.ks, int(samples), span)
        self.kernels = [law_derivatives(law) for law in self.laws]
        self.g = self.blocks(g)
        self.r = self.vec(r)
        y = self.vec(y0)
        for _ in range(int(polish)):
            res = self._linearize(y, theta=False)
            y = y - np.linalg.solve(self.jac, res[..., None])[..., 0]
        res = self._linearize(y)
        self.y = y
        scale = np.maximum(np.abs(self.r).max(axis=1), 1e-300)
        self.residual = np.abs(res).max(axis=1) / scale

    # --- layouts -----------------------------------------------------------------------
    def vec(self, ph):
        """Phasors (P, len(ks), nc, ...) -> coefficient vectors (P, nc m, ...)."""
        ph = np.asarray(ph)
        out = np.zeros((ph.shape[0], self.nc * self.m, *ph.shape[3:]))
        for c in range(self.nc):
            for j, (k, kind) in enumerate(self.lay):
                ik = self.ks.index(k)
                v = ph[:, ik, c]
                out[:, c * self.m + j] = v.real if kind in ("a0", "a") else -v.imag
        return out

    def phasor(self, v, k: int = 1):
        """Coefficient vectors (P, nc m, ...) -> phasors of harmonic ``k`` (P, nc, ...)."""
        ia = self.lay.index((k, "a"))
        ib = self.lay.index((k, "b"))
        return np.stack(
            [v[:, c * self.m + ia] - 1j * v[:, c * self.m + ib] for c in range(self.nc)], 1
        )

    def blocks(self, g):
        """Complex gains (P, len(ks), nc, nc, ...) -> real operators (P, nc m, nc m, ...)."""
        g = np.asarray(g)
        n, m = self.nc * self.m, self.m
        out = np.zeros((g.shape[0], n, n, *g.shape[4:]))
        for j, (k, kind) in enumerate(self.lay):
            if kind == "b":
                continue
            ik = self.ks.index(k)
            for i in range(self.nc):
                for c in range(self.nc):
                    gg = g[:, ik, i, c]
                    ra, ca_ = i * m + j, c * m + j
                    if kind == "a0":
                        out[:, ra, ca_] = gg.real
                        continue
                    out[:, ra, ca_] = gg.real
                    out[:, ra, ca_ + 1] = gg.imag
                    out[:, ra + 1, ca_ + 1] = gg.real
                    out[:, ra + 1, ca_] = -gg.imag
        return out

    # --- the balance ---------------------------------------------------------------------
    def _samples(self, v):
        """Coefficients (P, nc m, ...) -> samples (P, nc, n, ...)."""
        p = v.shape[0]
        vv = v.reshape(p, self.nc, self.m, *v.shape[2:])
        if v.ndim == 2:
            return vv @ self.e.T
        return np.einsum("nm,pcm...->pcn...", self.e, vv, optimize=True)

    def _coef(self, s):
        """Samples (P, nc, n, ...) -> coefficients (P, nc m, ...)."""
        if s.ndim == 3:
            c = s @ self.d.T
        else:
            c = np.einsum("mn,pcn...->pcm...", self.d, s, optimize=True)
        return c.reshape(c.shape[0], self.nc * self.m, *c.shape[3:])

    def _linearize(self, y, theta=True):
        s = self._samples(y)
        p, n = s.shape[0], s.shape[2]
        l_, lu, lt = [], [], []
        for j, law in enumerate(self.laws):
            out = self.kernels[j](s[:, j], law.values, order=1 if theta else 0)
            l_.append(out[0].reshape(p, n))
            lu.append(out[1].reshape(p, n))
            if theta:
                lt.append(out[2].reshape(p, n, -1))
        self.samples = s
        self.lu = np.stack(lu, 1)  # (P, nc, n)
        self.ltheta = lt  # per channel (P, n, n_theta)
        self.u = self._coef(np.stack(l_, 1))
        m = self.m
        q = (self.d[None] * self.lu.reshape(p * self.nc, 1, n)) @ self.e
        q = q.reshape(p, self.nc, m, m)
        qbig = np.zeros((p, self.nc * m, self.nc * m))
        for j in range(self.nc):
            qbig[:, j * m : (j + 1) * m, j * m : (j + 1) * m] = q[:, j]
        self.q = qbig
        self.jac = np.eye(self.nc * m)[None] - self.g @ qbig
        return y - self.r - (self.g @ self.u[..., None])[..., 0]

    def _theta_term(self, dtheta):
        """D (l_theta dtheta) as coefficients (P, nc m, nd); ``dtheta`` per channel (n_th, nd)."""
        parts = []
        for j in range(self.nc):
            lt = self.ltheta[j]
            dt = np.asarray(dtheta[j], float)
            parts.append(lt[..., : dt.shape[0]] @ dt)
        return self._coef(np.stack(parts, 1))

    def first(self, dg, dr, dtheta):
        """dY/ds and dU/ds along ``nd`` directions.

        Parameters
        ----------
        dg : ndarray, complex (P, len(ks), nc, nc, nd)
            dG/ds at each harmonic.
        dr : ndarray, complex (P, len(ks), nc, nd)
            dr/ds.
        dtheta : list of ndarray (n_theta_j, nd)
            d theta_j / ds of each channel's law numbers (the same at every point).

        Returns
        -------
        dy, du : ndarray (P, nc m, nd)
            Coefficient vectors.
        """
        dgb = self.blocks(dg)
        th = self._theta_term(dtheta)
        rhs = self.vec(dr) + np.einsum("pijd,pj->pid", dgb, self.u) + self.g @ th
        dy = np.linalg.solve(self.jac, rhs)
        du = self.q @ dy + th
        return dy, du

    def mixed(self, first1, first2, ddg, ddr, dtheta2):
        """Second derivatives along (direction 1, each direction 2); direction 1 (e.g. the
        frequency) must not move the laws' numbers.

        Parameters
        ----------
        first1 : tuple
            ``(dy1, du1, dg1)``: :meth:`first`'s answer (P, nc m, 1) along direction 1 and
            its dG (P, len(ks), nc, nc, 1).
        first2 : tuple
            ``(dy2, du2, dg2)`` along the ``nd`` directions 2.
        ddg : ndarray, complex (P, len(ks), nc, nc, nd)
            d^2 G / ds1 ds2.
        ddr : ndarray, complex (P, len(ks), nc, nd)
            d^2 r / ds1 ds2.
        dtheta2 : list of ndarray (n_theta_j, nd)
            d theta / ds2 per channel.

        Returns
        -------
        ddy, ddu : ndarray (P, nc m, nd)
        """
        dy1, du1, dg1 = first1
        dy2, du2, dg2 = first2
        s1 = self._samples(dy1)[..., 0]  # (P, nc, n)
        s2 = self._samples(dy2)  # (P, nc, n, nd)
        curv = []
        for j, law in enumerate(self.laws):
            luu, lut = self.kernels[j](self.samples[:, j], law.values, order=2)
            p, n = s1.shape[0], s1.shape[2]
            luu = luu.reshape(p, n)
            lut = lut.reshape(p, n, -1)
            dt = np.asarray(dtheta2[j], float)
            slope = luu[..., None] * s2[:, j] + np.einsum(
                "pnt,td->pnd", lut[..., : dt.shape[0]], dt
            )
            curv.append(slope * s1[:, j, :, None])
        extra = self._coef(np.stack(curv, 1))  # (P, nc m, nd)
        rhs = (
            self.vec(ddr)
            + np.einsum("pijd,pj->pid", self.blocks(ddg), self.u)
            + self.blocks(dg1)[..., 0] @ du2
            + np.einsum("pijd,pj->pid", self.blocks(dg2), du1[..., 0])
            + self.g @ extra
        )
        ddy = np.linalg.solve(self.jac, rhs)
        ddu = self.q @ ddy + extra
        return ddy, ddu
