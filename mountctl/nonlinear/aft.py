"""Alternating frequency-time (AFT) harmonic balance on CasADi.

The unknowns are the cosine/sine coefficients of the channel outputs at the harmonics ``ks``
(all of 0..H, or the odd ones under half-wave symmetry, sampled over half a period). The
residual of the balance Y = R + G U(Y), U = DFT law(IDFT Y), is a CasADi MX graph with the
channel laws as vectorized SX functions; its Jacobian is assembled analytically (Toeplitz plus
Hankel in the Fourier sums of the laws' slopes) and handed to ``casadi.rootfinder`` through a
custom Jacobian. One solver is built per (laws, harmonics, samples, tolerance) and cached; the
build is serialized by a lock, because CasADi's symbolic layer is not thread-safe.
"""

from __future__ import annotations

import math
import threading
from functools import lru_cache

import casadi as ca
import numpy as np

from . import batched as _batched
from .describing import _law_key, _rebuild_law, _solve_one_term
from .fourier import _dft_matrices, _layout, _q_map, _to_coef, _to_phasor

__all__: list[str] = []

_BUILD_LOCK = threading.Lock()


def _g_map(ks, nc: int) -> np.ndarray:
    """Constant map from [gr; gi] (per harmonic of ``ks``, column-major nc x nc) to vec(Gbig).

    Gbig (nc m x nc m, channel-major) applies the linear part to coefficient vectors: for
    harmonic k its (i, c) block acts on (a_k, b_k) as [[gr, gi], [-gi, gr]] (phasor a - i b).
    """
    lay = _layout(ks)
    m = len(lay)
    n = nc * m
    ng = len(ks) * nc * nc
    pos = {}
    for idx, (k, kind) in enumerate(lay):
        pos[(k, kind)] = idx
    out = np.zeros((n * n, 2 * ng))
    for ik, k in enumerate(ks):
        for i in range(nc):
            for c in range(nc):
                g = ik * nc * nc + c * nc + i  # column-major index of (i, c)
                if k == 0:
                    out[(c * m + pos[(0, "a0")]) * n + i * m + pos[(0, "a0")], g] = 1.0
                    continue
                ra, rb = i * m + pos[(k, "a")], i * m + pos[(k, "b")]
                ca_, cb = c * m + pos[(k, "a")], c * m + pos[(k, "b")]
                out[ca_ * n + ra, g] += 1.0  # a <- gr a
                out[cb * n + ra, ng + g] += 1.0  # a <- gi b
                out[cb * n + rb, g] += 1.0  # b <- gr b
                out[ca_ * n + rb, ng + g] -= 1.0  # b <- -gi a
    return out


def _aft_solver(law_keys: tuple, ks: tuple, n: int, tol: float, max_iter: int, span: float):
    """The cached rootfinder of :func:`_build_aft_solver`, built under a lock."""
    with _BUILD_LOCK:
        return _build_aft_solver(law_keys, ks, n, tol, max_iter, span)


@lru_cache(maxsize=32)
def _build_aft_solver(law_keys: tuple, ks: tuple, n: int, tol: float, max_iter: int, span: float):
    """CasADi rootfinder of the AFT balance, with the analytic (Toeplitz-Hankel) Jacobian.

    An MX graph: dense DFT products and the channel laws as vectorized SX functions of the
    time samples. The Jacobian J = I - S^-1 G Q S is assembled from the Fourier sums of the
    laws' slopes (Toeplitz-plus-Hankel, O(N H) instead of AD's O(N H^2)) and given to CasADi
    as the inner function's ``custom_jacobian`` (with the exact derivative with respect to the
    parameters too); the rootfinder differentiates an outer call node, which with
    ``jac_penalty = 0`` uses it. Both are checked against finite differences in the tests.
    """
    laws = [_rebuild_law(k) for k in law_keys]
    nc = len(laws)
    m = len(_layout(ks))
    e, d = _dft_matrices(ks, n, span)
    theta = span * np.arange(n) / n
    kk = np.arange(2 * max(ks) + 1)
    fourier = ca.DM(np.vstack([np.cos(np.outer(kk, theta)), np.sin(np.outer(kk, theta))]) / n)
    qmap = ca.sparsify(ca.DM(_q_map(ks)))  # sparse constants: a few entries per row
    gmap = ca.sparsify(ca.DM(_g_map(ks, nc)))
    ydim = nc * m
    # the laws as vectorized SX functions over the n time samples (one call each, no per-sample
    # call overhead); the slope d law/d u sample by sample from the diagonal Jacobian
    s_sym = ca.SX.sym("s", n)
    law_m, dlaw_m = [], []
    for j in range(nc):
        expr = laws[j](s_sym)
        law_m.append(ca.Function(f"law{j}", [s_sym], [expr]))
        dlaw_m.append(ca.Function(f"dlaw{j}", [s_sym], [expr, ca.diag(ca.jacobian(expr, s_sym))]))

    yv = ca.MX.sym("y", ydim)
    pv = ca.MX.sym("p", nc + ydim + 2 * len(ks) * nc * nc)
    scale = pv[:nc]
    rr = pv[nc : nc + ydim]
    gvec = pv[nc + ydim :]
    svec = ca.repmat(scale.T, m, 1)
    svec = ca.reshape(svec, ydim, 1)  # channel-major scale per unknown
    yphys = yv * svec
    ymat = ca.reshape(yphys, m, nc)
    samples = ca.mtimes(ca.DM(e), ymat)  # n x nc
    ucols = [law_m[j](samples[:, j]) for j in range(nc)]
    ucoef = ca.reshape(ca.mtimes(ca.DM(d), ca.horzcat(*ucols)), ydim, 1)
    gbig = ca.reshape(ca.mtimes(gmap, gvec), ydim, ydim)
    res = (yphys - rr - ca.mtimes(gbig, ucoef)) / svec

    # analytic Jacobians (the rootfinder's AD of the call node uses them: jac_penalty = 0)
    qblocks, u2 = [], []
    for j in range(nc):
        uj, dl = dlaw_m[j](samples[:, j])
        u2.append(uj)
        qblocks.append(ca.reshape(ca.mtimes(qmap, ca.mtimes(fourier, dl)), m, m))
    ucoef2 = ca.reshape(ca.mtimes(ca.DM(d), ca.horzcat(*u2)), ydim, 1)
    qbig = ca.diagcat(*qblocks)
    inv_s = ca.diag(1.0 / svec)
    gq = ca.mtimes(gbig, qbig)
    jac_y = ca.MX.eye(ydim) - ca.mtimes(inv_s, ca.mtimes(gq, ca.diag(svec)))
    mask = ca.sparsify(ca.DM(np.kron(np.eye(nc), np.ones((m, 1)))))  # unknown i in channel c
    pred = rr + ca.mtimes(gbig, ucoef2)
    jac_scale = ca.mtimes(ca.diag(pred / (svec * svec)), mask) - ca.mtimes(
        inv_s, ca.mtimes(gq, ca.mtimes(ca.diag(yv), mask))
    )
    jac_r = -inv_s
    jac_g = -ca.mtimes(inv_s, ca.mtimes(ca.kron(ucoef2.T, ca.MX.eye(ydim)), gmap))
    jac_p = ca.horzcat(jac_scale, jac_r, jac_g)
    jac_f = ca.Function("jac_res", [yv, pv, ca.MX.sym("out", ydim)], [jac_y, jac_p])
    inner = ca.Function("res", [yv, pv], [res], {"custom_jacobian": jac_f, "jac_penalty": 0})
    y_o, p_o = ca.MX.sym("y", ydim), ca.MX.sym("p", pv.shape[0])
    resf = ca.Function("res_outer", [y_o, p_o], [inner(y_o, p_o)])
    rf = ca.rootfinder(
        "hb", "newton", resf, {"abstol": tol, "max_iter": max_iter, "error_on_fail": False}
    )
    return rf, resf


def _law_harmonics(channels, y_ph, n):
    """Harmonics 0..H of the channel inputs for given channel-output harmonics (NumPy)."""
    ks = tuple(range(y_ph.shape[-2]))
    e, d = _dft_matrices(ks, n)
    coef = _to_coef(np.moveaxis(y_ph, -1, -2), ks)  # (..., nc, 2h+1)
    samples = coef @ e.T  # (..., nc, n)
    u = np.stack([ch.law(samples[..., j, :]) for j, ch in enumerate(channels)], axis=-2)
    return np.moveaxis(_to_phasor(u @ d.T, ks), -2, -1)  # (..., h+1, nc)


def _initial_guess(plant, r, g_yu, ks, opts):
    """Normalized initial guesses (P, n_y) and scales (n_a, n_f, nc): the one-term (H = 1)
    answer for a single odd channel (from the coarse describing table, a hundredth of the
    cost of the exact one, which a design sweep would pay per design), padded with the
    linear closure at its equivalent gain; otherwise the small-signal linear closure."""
    n_a, n_f = r.shape[:2]
    nc = plant.n_channels
    g0 = np.array([c.small_signal_gain for c in plant.channels], dtype=float)
    gains = np.broadcast_to(g0, (n_a, n_f, nc)).copy()
    y1 = None
    if nc == 1 and np.all(r[..., 0, :] == 0):
        y1, n1, _ = _solve_one_term(
            plant.channels[0],
            g_yu[None, :, 1, 0, 0],
            r[..., 1, 0],
            opts.tol,
            opts.max_iter,
            coarse=True,
        )
        gains[..., 0] = n1
    eye = np.eye(nc)
    lin = np.linalg.solve(eye - g_yu[None] * gains[:, :, None, None, :], r[..., None])[..., 0]
    if y1 is not None:
        lin[..., 1, 0] = y1
    sel = list(ks)
    scale = np.maximum(np.abs(r).max(axis=2), 1e-30)  # (n_a, n_f, nc)
    y0 = _to_coef(np.moveaxis(lin[:, :, sel], -1, -2), ks) / scale[..., None]
    return y0.reshape(n_a * n_f, -1), scale


def _solve_aft(plant, r, g_yu, ks, n_samp, opts, method="batched"):
    """AFT Newton over the harmonics ``ks`` (all 0..H, or the odd ones under half-wave
    symmetry, sampled over half a period); returns phasors 0..H of the channel outputs and
    inputs, and the residual of every point.

    ``method="batched"`` (default): one NumPy Newton over all points with the laws in
    compiled CasADi kernels (:mod:`~mountctl.nonlinear.batched`); ``"batched-vm"`` the same
    with the kernels in CasADi's VM; ``"rootfinder"``: the per-point ``casadi.rootfinder`` of
    :func:`_build_aft_solver` (the reference).
    """
    n_a, n_f, hp1 = r.shape[:3]
    nc = plant.n_channels
    half = ks[0] != 0
    span, n_s = (math.pi, n_samp // 2) if half else (2 * math.pi, n_samp)
    x0, scale = _initial_guess(plant, r, g_yu, ks, opts)
    sel = list(ks)
    npts = n_a * n_f
    rcoef = _to_coef(np.moveaxis(r[:, :, sel], -1, -2), ks).reshape(npts, -1)
    g_sel = g_yu[:, sel]
    if method == "rootfinder":
        x, resid = _solve_rootfinder(plant, x0, scale, rcoef, g_sel, ks, n_s, span, opts)
        ucoef = None
    elif method in ("batched", "batched-vm"):
        from_f = np.tile(np.arange(n_f), n_a)
        x, resid, ucoef = _batched.solve_batched(
            plant.channels, x0, rcoef, _batched._g_blocks(g_sel, ks), from_f,
            scale.reshape(npts, nc), ks, n_s, opts, compiled=method == "batched",
        )  # fmt: skip
    else:
        raise ValueError(f"method must be 'batched', 'batched-vm' or 'rootfinder', got {method!r}")
    resid = resid.reshape(n_a, n_f)
    coef = x.reshape(n_a, n_f, nc, -1) * scale[..., None]
    y = np.zeros((n_a, n_f, hp1, nc), complex)
    y[:, :, sel] = np.moveaxis(_to_phasor(coef, ks), -1, -2)
    u = None
    if ucoef is not None:
        u = np.zeros_like(y)
        u[:, :, sel] = np.moveaxis(_to_phasor(ucoef.reshape(n_a, n_f, nc, -1), ks), -1, -2)
    return y, resid, u


def _solve_rootfinder(plant, x0, scale, rcoef, g_sel, ks, n_s, span, opts):
    """The per-point CasADi rootfinder, mapped over threads, with the continuation retry.

    The rootfinder is silent: CasADi would print a warning for every evaluation that meets a
    NaN (a diverging Newton step overflows the law) to the process's stderr, so a quiet twin
    of the cached one is wrapped around the same residual (cheap: the residual and its
    Jacobian are shared) with ``show_eval_warnings`` off. A failed point keeps its residual
    (which the caller turns into its one error naming the point) and is returned at zero.
    """
    nc = plant.n_channels
    keys = tuple(_law_key(c.law) for c in plant.channels)
    _, resf = _aft_solver(keys, ks, n_s, opts.tol, opts.max_iter, span)
    quiet = {"abstol": opts.tol, "max_iter": opts.max_iter, "error_on_fail": False}
    quiet.update(show_eval_warnings=False, verbose=False, print_time=False)
    with _BUILD_LOCK:  # CasADi's symbolic layer is not thread-safe
        rf = ca.rootfinder("hb", "newton", resf, quiet)
    npts, n_f = x0.shape[0], g_sel.shape[0]
    n_a = npts // n_f
    gr = np.moveaxis(g_sel.real, 2, 3).reshape(n_f, -1)  # column-major nc x nc per k
    gi = np.moveaxis(g_sel.imag, 2, 3).reshape(n_f, -1)
    p = np.concatenate(
        [
            scale.reshape(npts, nc),
            rcoef,
            np.broadcast_to(gr[None], (n_a, *gr.shape)).reshape(npts, -1),
            np.broadcast_to(gi[None], (n_a, *gi.shape)).reshape(npts, -1),
        ],
        axis=1,
    ).T
    x0 = x0.T
    mapped = rf.map(npts, "thread", max(1, opts.threads))
    x = np.array(mapped(x0, p))
    res = np.array(resf.map(npts)(x, p))
    resid = np.abs(res).max(axis=0)
    resid = np.where(np.isfinite(resid), resid, np.inf)
    tol_ok = max(opts.tol * 1e3, 1e-8)
    for j in np.flatnonzero(~(resid <= tol_ok)):
        for steps in (12, 48):
            x[:, j], resid[j] = _continuation(rf, resf, x0[:, j], p[:, j], nc, steps)
            if resid[j] <= tol_ok:
                break
    # a failed point's unknowns mean nothing and may be huge (the law of them would overflow):
    # it is returned at rest, its residual tells the caller that it failed
    x[:, ~(resid <= tol_ok)] = 0.0
    return x.T, resid


def _continuation(rf, resf, x0, p, nc, steps):
    """Retry one point by amplitude continuation: the forcing ramped from 1/steps to 1, each
    Newton solve started from the previous one (sharp laws, e.g. a decoupler hitting its cage,
    can send a plain Newton iteration astray from the linear initial guess)."""
    ydim = x0.size
    x = x0.copy()
    for alpha in np.linspace(1.0 / steps, 1.0, steps):
        pa = p.copy()
        pa[:nc] *= alpha  # scale (the unknowns stay normalized)
        pa[nc : nc + ydim] *= alpha  # forcing
        x = np.array(rf(x, pa)).ravel()
        if not np.all(np.isfinite(x)):
            break
    res = np.abs(np.array(resf(x, p)).ravel()).max()
    return x, (res if np.isfinite(res) else np.inf)
