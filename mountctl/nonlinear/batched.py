"""One batched AFT Newton over every point of a map: CasADi laws, NumPy linear algebra.

The balance of :mod:`~mountctl.nonlinear.aft`, Y = R + G U(Y) with U = D law(E Y), solved for
all points at once. CasADi evaluates the nonlinear part, the channel laws and their exact
slopes, through compiled kernels keyed by the laws' structure
(:mod:`~mountctl.nonlinear.kernels`, the mount's numbers are their input); NumPy does the
linear algebra around them as batched BLAS products: the samples E Y, the coefficients
D law, the Jacobian J = I - G blockdiag(D diag(l') E) from the Fourier sums of l'
(Toeplitz-plus-Hankel, :func:`~mountctl.nonlinear.fourier._q_map`) and ``np.linalg.solve`` on the
stack of (n_y, n_y) systems.

Two stages: Newton on a coarse sample grid from the initial guess (until its step is below
:data:`_COARSE_STEP`), then chord steps on the requested samples from the coarse answer with
the inverse of the coarse Jacobian (each step evaluates the law's values only; the answer does
not depend on the Jacobian), switching a point to Newton with the Jacobian on the requested
samples where the chord stops contracting. A point is accepted only when its residual,
evaluated on the requested samples at the returned unknowns, is below the tolerance; points
that fail are retried by amplitude continuation (the forcing ramped from 1/steps to 1, all
failed points together). A law of many operations per sample (Churchill's friction factor)
is evaluated from a :class:`~mountctl.nonlinear.law_table.LawTable` built from its kernel and
checked against it to 1e-13, on maps of at least ``TABLE_MIN_SAMPLES`` point-samples. The
grid is processed in chunks, so memory does not grow with the number of points beyond the
results.
"""

from __future__ import annotations

import copy
import math
from concurrent.futures import ThreadPoolExecutor

import numpy as np

from .fourier import _dft_matrices, _layout, _q_map
from .kernels import law_kernel, law_params
from .law_table import cached_table

__all__: list[str] = []

CHUNK = 2048  # points per chunk
TABLE_COST = 40  # a law of more SX operations per sample is tabulated (law_table)
TABLE_MIN_SAMPLES = 100_000  # points x samples from which a map tabulates its laws
_COARSE = 64  # samples of the coarse stage (half-wave: over half a period)
_COARSE_STEP = 1e-5  # coarse stage: last step (normalized; Newton leaves an error ~1e-10)


def _g_blocks(g_sel, ks):
    """Real (n_f, n_y, n_y) matrices of the linear part on coefficient vectors.

    For harmonic k the (i, c) block acts on (a_k, b_k) as [[gr, gi], [-gi, gr]] (phasor
    a - i b); channel-major unknowns, the layout of ``ks`` within a channel.
    """
    n_f, _, nc, _ = g_sel.shape
    lay = _layout(ks)
    m = len(lay)
    out = np.zeros((n_f, nc * m, nc * m))
    pos = {key: j for j, key in enumerate(lay)}
    for ik, k in enumerate(ks):
        for i in range(nc):
            for c in range(nc):
                g = g_sel[:, ik, i, c]
                if k == 0:
                    out[:, i * m + pos[(0, "a0")], c * m + pos[(0, "a0")]] = g.real
                    continue
                ra, rb = i * m + pos[(k, "a")], i * m + pos[(k, "b")]
                ca_, cb = c * m + pos[(k, "a")], c * m + pos[(k, "b")]
                out[:, ra, ca_] = g.real
                out[:, ra, cb] = g.imag
                out[:, rb, cb] = g.real
                out[:, rb, ca_] = -g.imag
    return out


class _Grid:
    """DFT matrices and the Jacobian map of one sample grid."""

    def __init__(self, ks, n, span):
        self.e, self.d = _dft_matrices(ks, n, span)
        theta = span * np.arange(n) / n
        kk = np.arange(2 * max(ks) + 1)
        self.fourier = np.vstack([np.cos(np.outer(kk, theta)), np.sin(np.outer(kk, theta))]) / n
        self.qmap = _q_map(ks)
        self.m = len(_layout(ks))


class _Problem:
    """The balance at a set of points: laws, parameters, forcing, linear part, threads."""

    def __init__(self, channels, ks, span, threads, compiled, tables=True):
        self.kernels = [law_kernel(c.law, compiled) for c in channels]
        self.params = [law_params(c.law) for c in channels]
        self.tables = [
            cached_table(k, p, c.odd) if k.cost > TABLE_COST and tables else None
            for k, p, c in zip(self.kernels, self.params, channels, strict=True)
        ]
        self.ks, self.span, self.threads = ks, span, threads
        self.nc = len(channels)
        self._grids = {}
        self.chord = None  # (Jacobians, fresh mask) of the coarse stage, for the fine one

    def grid(self, n):
        if n not in self._grids:
            self._grids[n] = _Grid(self.ks, n, self.span)
        return self._grids[n]

    def evaluate(self, y, r, g, n, slope=True):
        """Residual (P, n_y) (and Jacobian (P, n_y, n_y)) at physical unknowns ``y``."""
        gr = self.grid(n)
        p, m, nc = y.shape[0], gr.m, self.nc
        samples = y.reshape(p, nc, m) @ gr.e.T  # (P, nc, n)
        u = np.empty_like(samples)
        dl = np.empty_like(samples) if slope else None
        for j, (ker, par) in enumerate(zip(self.kernels, self.params, strict=True)):
            tab = self.tables[j]
            out = None if tab is None else tab(samples[:, j], slope, self.threads)
            if out is None:
                self.tables[j] = None  # refused (not accurate enough): the kernel from now on
                out = ker(samples[:, j], par, slope=slope, threads=self.threads)
            if slope:
                u[:, j], dl[:, j] = out
            else:
                u[:, j] = out
        ucoef = (u @ gr.d.T).reshape(p, nc * m)
        res = y - r - (g @ ucoef[..., None])[..., 0]
        if not slope:
            return res, ucoef, None
        sums = dl @ gr.fourier.T  # (P, nc, 2 (2K + 1))
        q = (sums @ gr.qmap.T).reshape(p, nc, m, m).transpose(0, 1, 3, 2)  # column-major vec
        qbig = np.zeros((p, nc * m, nc * m))
        for j in range(nc):
            qbig[:, j * m : (j + 1) * m, j * m : (j + 1) * m] = q[:, j]
        jac = np.eye(nc * m)[None] - g @ qbig
        return res, ucoef, jac


def _newton(prob, x, r, g, svec, n, tol, max_iter, accept):
    """Newton on the ``n``-sample grid for normalized unknowns ``x`` (P, n_y), in place.

    ``accept=False`` (the coarse stage): Newton steps until a point's step is below
    :data:`_COARSE_STEP`; the last Jacobian of each point is left in ``prob.chord`` for the
    fine stage. ``accept=True``: :func:`_accept` with the chord of ``prob.chord`` (if any).
    Returns (residual, coefficients of U, done mask).
    """
    if accept:
        jac, fresh = prob.chord if prob.chord is not None else (None, None)
        prob.chord = None
        return _accept(prob, x, r, g, svec, n, tol, max_iter, jac, fresh)
    p = x.shape[0]
    active = np.arange(p)
    jac_all = np.zeros((p, x.shape[1], x.shape[1]))
    resid = np.full(p, np.inf)
    ucoef = np.zeros_like(x)
    for _ in range(max_iter):
        if active.size == 0:
            break
        res, uc, jac = prob.evaluate(x[active] * svec[active], r[active], g[active], n, True)
        jac_all[active], ucoef[active] = jac, uc
        resid[active] = np.abs(res / svec[active]).max(axis=1)
        dx = _solve(jac, res) / svec[active]
        x[active] -= dx
        step = np.abs(dx).max(axis=1)
        active = active[np.isfinite(step) & (step > _COARSE_STEP)]
    good = np.all(np.isfinite(x), axis=1) & np.all(np.isfinite(jac_all), axis=(1, 2))
    prob.chord = (jac_all, ~good)  # Newton on the fine samples where the coarse stage failed
    return resid, ucoef, good


def _solve(jac, res):
    try:
        return np.linalg.solve(jac, res[..., None])[..., 0]
    except np.linalg.LinAlgError:
        return np.stack([_lstsq(a, b) for a, b in zip(jac, res, strict=True)])


def _accept(prob, x, r, g, svec, n, tol, max_iter, jac=None, fresh=None):
    """Newton on the ``n``-sample grid until each point's residual is at most ``tol``.

    The residual is evaluated on the ``n`` samples at the current unknowns (the law's values
    only); the step is a chord with ``jac`` (the coarse stage's Jacobian, which the answer
    does not depend on; inverted once) while the residual falls by at least
    :data:`_CHORD_RATE` per step, else with the Jacobian on the ``n`` samples (also where
    ``fresh``). Returns (residual, coefficients of U, done).
    """
    p, ny = x.shape
    resid = np.full(p, np.inf)
    ucoef = np.zeros_like(x)
    done = np.zeros(p, bool)
    if jac is None:
        jinv, fresh = np.zeros((p, ny, ny)), np.ones(p, bool)
    else:
        jinv, fresh = _inverse(jac), fresh.copy()
    active = np.arange(p)
    for it in range(max_iter + 1):
        if active.size == 0:
            break
        res, uc = np.empty((active.size, ny)), np.empty((active.size, ny))
        xa = x[active] * svec[active]
        need = fresh[active]
        for sel, slope in ((np.flatnonzero(~need), False), (np.flatnonzero(need), True)):
            if sel.size:
                res[sel], uc[sel], jac_s = prob.evaluate(
                    xa[sel], r[active[sel]], g[active[sel]], n, slope
                )
                if slope:
                    jinv[active[sel]] = _inverse(jac_s)
        rn = np.abs(res / svec[active]).max(axis=1)
        rn = np.where(np.isfinite(rn), rn, np.inf)
        slow = ~(rn <= _CHORD_RATE * resid[active])  # the chord stalls: Newton next time
        resid[active], ucoef[active] = rn, uc
        ok = rn <= tol
        done[active[ok]] = True
        if it == max_iter or np.all(ok):
            break
        keep = ~ok
        act, res = active[keep], res[keep]
        dx = (jinv[act] @ res[..., None])[..., 0] / svec[act]
        x[act] -= dx
        fresh[act] = slow[keep] & (it > 0)
        active = act[np.all(np.isfinite(dx), axis=1)]
    return resid, ucoef, done


def _inverse(jac):
    """Inverses of a stack of Jacobians (least squares where one is singular)."""
    try:
        return np.linalg.inv(jac)
    except np.linalg.LinAlgError:
        eye = np.eye(jac.shape[-1])
        return np.stack([np.column_stack([_lstsq(a, c) for c in eye.T]) for a in jac])


_CHORD_RATE = 0.05


def _lstsq(a, b):
    if not np.all(np.isfinite(a)) or not np.all(np.isfinite(b)):
        return np.full(b.shape, np.nan)
    return np.linalg.lstsq(a, b, rcond=None)[0]


def solve_chunk(prob, x0, r, g, svec, n, tol, max_iter):
    """Solve the points of one chunk: coarse stage, fine stage, continuation for failures.

    ``x0`` (P, n_y) normalized initial guesses, ``r`` (P, n_y) physical forcing
    coefficients, ``g`` (P, n_y, n_y), ``svec`` (P, n_y) scales. Returns
    (x, residual, coefficients of U).
    """
    x = x0.copy()
    n_c = min(n, max(_COARSE, 8 * (max(prob.ks) + 1)))
    prob.chord = None
    if n_c < n:
        xc = x.copy()
        _, _, good = _newton(prob, xc, r, g, svec, n_c, tol, max_iter, accept=False)
        x[good] = xc[good]
    resid, ucoef, done = _newton(prob, x, r, g, svec, n, tol, max_iter, accept=True)
    for steps in (12, 48):
        bad = np.flatnonzero(~done)
        if bad.size == 0:
            break
        xb = x0[bad].copy()
        for alpha in np.linspace(1.0 / steps, 1.0, steps):  # the last solve (alpha = 1) counts
            rb, ub, db = _newton(prob, xb, alpha * r[bad], g[bad], alpha * svec[bad], n, tol,
                                 max_iter, accept=True)  # fmt: skip
        better = rb < resid[bad]
        sel = bad[better]
        x[sel], resid[sel], ucoef[sel], done[sel] = xb[better], rb[better], ub[better], db[better]
    return x, resid, ucoef


def solve_batched(channels, x0, r, g_blocks, f_index, scale, ks, n, opts, compiled=True):
    """Batched Newton over all points (flattened), chunk by chunk.

    Parameters are in the layout of :func:`~mountctl.nonlinear.aft._solve_aft`: ``x0``
    (P, n_y) normalized guesses, ``r`` (P, n_y) forcing coefficients, ``g_blocks``
    (n_f, n_y, n_y) with ``f_index`` (P,) the frequency of each point, ``scale`` (P, nc).
    With ``opts.threads > 1`` and a grid of several chunks, the chunks are solved by that
    many threads at once (NumPy and the compiled kernels release the GIL), each with one
    thread inside. Returns (x, residual (P,), U coefficients (P, n_y)), physical U.
    """
    half = ks[0] != 0
    span = math.pi if half else 2 * math.pi
    tables = x0.shape[0] * n >= TABLE_MIN_SAMPLES  # else building it costs more than it saves
    p = x0.shape[0]
    threads = max(1, opts.threads)
    parallel = threads > 1 and p > CHUNK
    prob = _Problem(channels, ks, span, 1 if parallel else threads, compiled, tables)
    m = len(_layout(ks))
    x = np.empty_like(x0)
    resid = np.empty(p)
    ucoef = np.empty_like(x0)

    def run(s):
        sl = slice(s, min(p, s + CHUNK))
        svec = np.repeat(scale[sl], m, axis=1)
        x[sl], resid[sl], ucoef[sl] = solve_chunk(
            copy.copy(prob), x0[sl], r[sl], g_blocks[f_index[sl]], svec, n, opts.tol,
            opts.max_iter,
        )  # fmt: skip

    starts = range(0, p, CHUNK)
    if parallel:
        with ThreadPoolExecutor(threads, thread_name_prefix="mountctl-hb") as pool:
            list(pool.map(run, starts))
    else:
        for s in starts:
            run(s)
    return x, resid, ucoef
