"""Harmonic balance of Lur'e systems with mounts (the paper's eq. 9 method, and beyond).

The unknowns are the harmonics k = 0..H of the nonlinear channels' outputs (chamber velocity,
decoupler plate position), in cosine/sine form y(t) = a_0 + sum_k a_k cos k theta + b_k sin k theta
(phasor a_k - i b_k, convention e^{+i omega t}). With the linear part's gains G at each k omega
(:class:`mountctl.lure.LurePlant`, exact hysteretic rubber) the balance is

.. math::

    Y_k = G_{yw}(ik\\omega) W_k + G_{yu}(ik\\omega)\\, U_k(Y),\\qquad
    U = \\mathrm{DFT}\\, \\mathrm{law}(\\mathrm{IDFT}\\, Y)

(alternating frequency-time). ``harmonics=1`` is the paper's one-term equivalent-damping method:
for a single odd channel it reduces to the describing function U_1 = C_e(|Y_1|) Y_1 (eq. 7's C_e
for a constant friction factor) solved by a scalar Newton iteration on |Y_1|. ``harmonics > 1``
uses CasADi: exact Jacobians, ``casadi.rootfinder`` Newton, points mapped over threads, and an
explicit residual check after every solve.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache, partial

import numpy as np

from ._validate import amplitude_grid, frequency_grid, harmonics_count
from .channels import Channel, first_harmonic_gain, nonlinear_channels
from .frequency import DynamicStiffnessResult
from .lure import LurePlant
from .params import HydraulicMount, RubberMount

__all__ = [
    "HBOptions",
    "PeriodicSolution",
    "describing_function",
    "mount_plant",
    "nonlinear_dynamic_stiffness",
    "solve_periodic",
]


@dataclass(frozen=True)
class HBOptions:
    """Options of the harmonic-balance solver.

    Attributes
    ----------
    samples : int or None
        Time samples per period of the alternating frequency-time transform. ``None`` picks
        ``max(1024, 32 (2H + 1))``: |u| u has an infinite spectrum whose harmonics decay as
        k^-3, so aliasing, not the cubic rule N = 4H + 1, sets N (doubling 1024 changes the
        first-harmonic force by less than 1e-8; see the tests).
    tol : float
        Convergence tolerance on the residual, relative to the forcing's size.
    max_iter : int
        Newton iterations.
    threads : int
        Worker threads for ``Function.map``.
    symmetry : bool
        Exploit half-wave symmetry when it holds: with odd channel laws (every loss law and
        the decoupler cage are odd) and an excitation with odd harmonics only, the periodic
        solution satisfies y(t + T/2) = -y(t), so its mean and even harmonics vanish
        identically; the solver then balances the odd harmonics on half a period (the same
        solution at about half the cost; the tests check it against ``symmetry=False``).
        An excitation with even harmonics (the exact crank-slider force) balances all.
    """

    samples: int | None = None
    tol: float = 1e-10
    max_iter: int = 60
    threads: int = 2
    symmetry: bool = True

    def n_samples(self, harmonics: int) -> int:
        """Number of AFT samples used for ``harmonics``."""
        if self.samples is not None:
            if self.samples < 2 * harmonics + 2:
                raise ValueError(f"samples = {self.samples} is too few for {harmonics} harmonics")
            return int(self.samples)
        return max(1024, 32 * (2 * harmonics + 1))


@dataclass(frozen=True)
class PeriodicSolution:
    """Periodic steady state of a Lur'e plant at each point (amplitude, frequency).

    Attributes
    ----------
    freq : ndarray (n_f,)
        Fundamental frequencies, Hz.
    y, u, z : ndarray, complex
        Phasors of harmonics k = 0..H of channel outputs (n_a, n_f, H+1, n_c), channel inputs
        (same) and performance outputs (n_a, n_f, H+1, n_z).
    harmonics : int
    samples : int
    residual : ndarray (n_a, n_f)
        Final relative residual of the balance.
    equivalent_gain : ndarray or None
        H = 1 with one channel: the describing-function gain C_e (N s/m for the track).
    """

    freq: np.ndarray
    y: np.ndarray
    u: np.ndarray
    z: np.ndarray
    harmonics: int
    samples: int
    residual: np.ndarray
    equivalent_gain: np.ndarray | None = None

    def time_series(self, which: str = "z", index: int = 0, samples: int = 256):
        """Waveforms over one period, shape (n_a, n_f, samples), from the harmonics."""
        ph = getattr(self, which)[..., index]
        k = np.arange(ph.shape[-1])
        theta = 2 * math.pi * np.arange(samples) / samples
        return np.real(np.einsum("afk,kt->aft", ph, np.exp(1j * np.outer(k, theta))))


# --- describing function (H = 1, one odd channel) ------------------------------------------


def _law_key(law):
    if isinstance(law, partial):
        return (law.func, law.args, tuple(sorted(law.keywords.items())))
    return law


@lru_cache(maxsize=32)
def _describing_table(law_key):
    """Cubic spline of the describing function against log V over 1e-9..1e3."""
    from scipy.interpolate import CubicSpline

    logv = np.linspace(math.log(1e-9), math.log(1e3), 1201)
    return CubicSpline(logv, first_harmonic_gain(_rebuild_law(law_key), np.exp(logv)))


def _rebuild_law(key):
    if isinstance(key, tuple) and len(key) == 3 and callable(key[0]):
        return partial(key[0], *key[1], **dict(key[2]))
    return key


def describing_function(channel: Channel, amplitude):
    """First-harmonic gain of an odd static law for an input amplitude ``amplitude``.

    ``N(V) = (1/(pi V)) int law(V sin t) sin t dt``: for the track loss law this is the
    equivalent damping C_e of eq. (7) (N s/m) at chamber-velocity amplitude V (m/s).
    """
    spline = _describing_table(_law_key(channel.law))
    v = np.asarray(amplitude, dtype=float)
    lv = np.log(np.clip(v, 1e-9, 1e3))
    out = spline(lv)
    out = np.where(v <= 1e-9, spline(math.log(1e-9)), out)
    big = v > 1e3
    if np.any(big):
        out = np.where(big, first_harmonic_gain(channel.law, np.where(big, v, 1.0)), out)
    return out


def _df_derivative(channel: Channel, v):
    spline = _describing_table(_law_key(channel.law))
    lv = np.log(np.clip(v, 1e-9, 1e3))
    return np.where((v > 1e-9) & (v < 1e3), spline(lv, 1) / np.maximum(v, 1e-300), 0.0)


def _solve_one_term(channel, g_yu, r, tol, max_iter):
    """Solve V |1 - G N(V)| = |R| for V = |Y_1| (vectorized safeguarded Newton)."""
    rabs = np.abs(r)
    v = rabs / np.abs(1.0 - g_yu * describing_function(channel, 1e-9))
    lo, hi = np.zeros_like(rabs), rabs * (1 + 1e-12) + 1e-300  # passivity: V <= |R|
    for _ in range(max_iter):
        n = describing_function(channel, v)
        dn = _df_derivative(channel, v)
        m = 1.0 - g_yu * n
        phi = v * np.abs(m) - rabs
        lo = np.where(phi < 0, v, lo)
        hi = np.where(phi > 0, v, hi)
        dphi = np.abs(m) + v * np.real(np.conj(m) * (-g_yu * dn)) / np.maximum(np.abs(m), 1e-300)
        step = np.where(dphi > 0, phi / np.where(dphi > 0, dphi, 1.0), 0.0)
        v_new = v - step
        bad = (v_new <= lo) | (v_new >= hi) | ~np.isfinite(v_new)
        v_new = np.where(bad, 0.5 * (lo + hi), v_new)
        if np.all(np.abs(v_new - v) <= tol * np.maximum(rabs, 1e-300)):
            v = v_new
            break
        v = v_new
    n = describing_function(channel, v)
    y = r / (1.0 - g_yu * n)
    resid = np.abs(np.abs(y) * np.abs(1 - g_yu * n) - rabs) / np.maximum(rabs, 1e-300)
    resid = np.where(rabs == 0, 0.0, resid)
    return y, n, resid


# --- CasADi alternating frequency-time solver ------------------------------------------------


def _layout(ks):
    """Coefficient layout of a harmonic list: [(k, "a0" | "a" | "b"), ...]."""
    out = []
    for k in ks:
        out += [(0, "a0")] if k == 0 else [(k, "a"), (k, "b")]
    return out


def _dft_matrices(ks, n: int, span: float = 2 * math.pi):
    """Coefficients -> samples (E) and samples -> coefficients (D) over ``n`` samples of
    ``span`` (2 pi, or pi for half-wave symmetric signals of odd harmonics only)."""
    theta = span * np.arange(n) / n
    cols = []
    for k, kind in _layout(ks):
        cols.append(
            np.ones(n) if kind == "a0" else np.cos(k * theta) if kind == "a" else np.sin(k * theta)
        )
    e = np.column_stack(cols)
    d = e.T * (2.0 / n)
    if ks[0] == 0:
        d[0] *= 0.5
    return e, d


def _q_map(ks) -> np.ndarray:
    """Constant map from the Fourier sums [Lc_0..Lc_2K, Ls_0..Ls_2K] of l' to vec(Q).

    Q = D diag(l') E is the AFT Jacobian of one channel in the coefficient layout of ``ks``;
    its entries are sums and differences of the Fourier sums of l' (products of cosines and
    sines), so Q is Toeplitz-plus-Hankel. vec is column-major.
    """
    lay = _layout(ks)
    m = len(lay)
    nl = 2 * max(ks) + 1
    out = np.zeros((m * m, 2 * nl))

    def put(r, q, kind, idx, coef):
        out[q * m + r, (0 if kind == "c" else nl) + idx] += coef

    for r, (rk, rkind) in enumerate(lay):
        rs = rkind == "b"
        for q, (qk, qkind) in enumerate(lay):
            qs = qkind == "b"
            if rkind == "a0":
                put(r, q, "s" if qs else "c", qk, 1.0)
            elif qkind == "a0":
                put(r, q, "s" if rs else "c", rk, 2.0)
            else:
                dk, sk = abs(rk - qk), rk + qk
                if not rs and not qs:
                    put(r, q, "c", dk, 1.0)
                    put(r, q, "c", sk, 1.0)
                elif not rs and qs:
                    put(r, q, "s", sk, 1.0)
                    put(r, q, "s", dk, float(np.sign(qk - rk)))
                elif rs and not qs:
                    put(r, q, "s", sk, 1.0)
                    put(r, q, "s", dk, float(np.sign(rk - qk)))
                else:
                    put(r, q, "c", dk, 1.0)
                    put(r, q, "c", sk, -1.0)
    return out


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


@lru_cache(maxsize=32)
def _aft_solver(law_keys: tuple, ks: tuple, n: int, tol: float, max_iter: int, span: float):
    """CasADi rootfinder of the AFT balance, with the analytic (Toeplitz-Hankel) Jacobian.

    An MX graph: dense DFT products and the channel laws as vectorized SX functions of the
    time samples. The Jacobian J = I - S^-1 G Q S is assembled from the Fourier sums of the
    laws' slopes (Toeplitz-plus-Hankel, O(N H) instead of AD's O(N H^2)) and given to CasADi
    as the inner function's ``custom_jacobian`` (with the exact derivative with respect to the
    parameters too); the rootfinder differentiates an outer call node, which with
    ``jac_penalty = 0`` uses it. Both are checked against finite differences in the tests.
    """
    import casadi as ca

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


def _to_coef(ph, ks):
    """Phasors (..., len(ks)) of the harmonics ``ks`` -> coefficients in their layout."""
    cols = []
    for i, k in enumerate(ks):
        cols += [ph[..., i].real] if k == 0 else [ph[..., i].real, -ph[..., i].imag]
    return np.stack(cols, axis=-1)


def _to_phasor(co, ks):
    """Coefficients in the layout of ``ks`` -> phasors (..., len(ks))."""
    out, j = [], 0
    for k in ks:
        if k == 0:
            out.append(co[..., j] + 0j)
            j += 1
        else:
            out.append(co[..., j] - 1j * co[..., j + 1])
            j += 2
    return np.stack(out, axis=-1)


def _law_harmonics(channels, y_ph, n):
    """Harmonics 0..H of the channel inputs for given channel-output harmonics (NumPy)."""
    ks = tuple(range(y_ph.shape[-2]))
    e, d = _dft_matrices(ks, n)
    coef = _to_coef(np.moveaxis(y_ph, -1, -2), ks)  # (..., nc, 2h+1)
    samples = coef @ e.T  # (..., nc, n)
    u = np.stack([ch.law(samples[..., j, :]) for j, ch in enumerate(channels)], axis=-2)
    return np.moveaxis(_to_phasor(u @ d.T, ks), -2, -1)  # (..., h+1, nc)


def solve_periodic(
    plant: LurePlant,
    freq,
    forcing,
    harmonics: int = 1,
    options: HBOptions | None = None,
    *,
    labels=None,
    describe=None,
) -> PeriodicSolution:
    """Periodic steady state of a Lur'e plant under a periodic excitation.

    Parameters
    ----------
    plant : LurePlant
    freq : array_like (n_f,)
        Fundamental frequency, Hz (> 0).
    forcing : array_like, complex, shape (n_a, n_f, H_f + 1)
        Phasors W_k of the excitation's harmonics k = 0..H_f (missing ones are zero).
    harmonics : int
        H: the mean and harmonics 1..H of the fundamental are balanced.
    options : HBOptions, optional
    labels : array_like (n_a,), optional
        Amplitudes (m) named in error messages.
    describe : callable, optional
        ``describe(i_amplitude, i_freq) -> str`` names a point in error messages instead.

    Raises
    ------
    ValueError
        If a point does not converge: the message names the frequency, the amplitude label and
        the residual.
    """
    opts = options or HBOptions()
    h = harmonics_count(harmonics)
    f = frequency_grid(freq)
    if np.any(f <= 0):
        raise ValueError(f"freq must be positive for a periodic solve, got {f[f <= 0][0]!r} Hz")
    w_in = np.asarray(forcing, dtype=complex)
    n_a, n_f = w_in.shape[:2]
    w = np.zeros((n_a, n_f, h + 1), complex)
    kk = min(h + 1, w_in.shape[2])
    w[..., :kk] = w_in[..., :kk]
    omega = 2 * math.pi * f[:, None] * np.arange(h + 1)[None, :]
    g_yw, g_yu, g_zw, g_zu = plant.gains(omega.ravel())
    nc, nz = plant.n_channels, len(plant.outputs)
    g_yw = g_yw.reshape(n_f, h + 1, nc)
    g_yu = g_yu.reshape(n_f, h + 1, nc, nc)
    g_zw = g_zw.reshape(n_f, h + 1, nz)
    g_zu = g_zu.reshape(n_f, h + 1, nz, nc)
    r = g_yw[None] * w[..., None]  # (n_a, n_f, h+1, nc)
    n_samp = opts.n_samples(h)
    gain = None
    if nc == 0:
        y = np.zeros((n_a, n_f, h + 1, 0), complex)
        u = y.copy()
        resid = np.zeros((n_a, n_f))
    elif h == 1 and nc == 1 and np.all(w[..., 0] == 0):
        y1, gain, resid = _solve_one_term(
            plant.channels[0], g_yu[None, :, 1, 0, 0], r[..., 1, 0], opts.tol, opts.max_iter
        )
        y = np.zeros((n_a, n_f, 2, 1), complex)
        y[..., 1, 0] = y1
        u = y * gain[..., None, None]
    else:
        symmetric = (
            opts.symmetry
            and h > 1
            and all(c.odd for c in plant.channels)
            and not np.any(w[..., 0::2])
        )
        ks = tuple(range(1, h + 1, 2)) if symmetric else tuple(range(h + 1))
        y, resid = _solve_aft(plant, r, g_yu, ks, n_samp, opts)
        u = _law_harmonics(plant.channels, y, n_samp)
    bad = ~(resid <= max(opts.tol * 1e3, 1e-8))
    if np.any(bad):
        ia, jf = np.argwhere(bad)[0]
        if describe is not None:
            where = describe(ia, jf)
        else:
            where = f"{float(f[jf]):g} Hz"
            if labels is not None:
                where += f", amplitude {float(np.asarray(labels)[ia]):g} m"
        raise ValueError(
            f"harmonic balance did not converge at {where} (harmonics={h}): "
            f"relative residual {resid[ia, jf]:.3g}"
        )
    z = g_zw[None] * w[..., None] + np.einsum("fkzc,afkc->afkz", g_zu, u)
    return PeriodicSolution(
        freq=f, y=y, u=u, z=z, harmonics=h, samples=n_samp, residual=resid, equivalent_gain=gain
    )


def _solve_aft(plant, r, g_yu, ks, n_samp, opts):
    """AFT Newton over the harmonics ``ks`` (all 0..H, or the odd ones under half-wave
    symmetry, sampled over half a period); returns phasors 0..H and the residual."""
    n_a, n_f, hp1 = r.shape[:3]
    nc = plant.n_channels
    keys = tuple(_law_key(c.law) for c in plant.channels)
    half = ks[0] != 0
    span, n_s = (math.pi, n_samp // 2) if half else (2 * math.pi, n_samp)
    rf, resf = _aft_solver(keys, ks, n_s, opts.tol, opts.max_iter, span)
    # initial guess: the one-term (H = 1) answer for a single odd channel, padded with the
    # linear closure at its equivalent gain; otherwise the small-signal linear closure
    g0 = np.array([c.small_signal_gain for c in plant.channels], dtype=float)
    gains = np.broadcast_to(g0, (n_a, n_f, nc)).copy()
    y1 = None
    if nc == 1 and np.all(r[..., 0, :] == 0):
        y1, n1, _ = _solve_one_term(
            plant.channels[0], g_yu[None, :, 1, 0, 0], r[..., 1, 0], opts.tol, opts.max_iter
        )
        gains[..., 0] = n1
    eye = np.eye(nc)
    lin = np.linalg.solve(eye - g_yu[None] * gains[:, :, None, None, :], r[..., None])[..., 0]
    if y1 is not None:
        lin[..., 1, 0] = y1
    sel = list(ks)
    scale = np.maximum(np.abs(r).max(axis=2), 1e-30)  # (n_a, n_f, nc)
    y0 = _to_coef(np.moveaxis(lin[:, :, sel], -1, -2), ks) / scale[..., None]
    g_sel = g_yu[:, sel]
    gr = np.moveaxis(g_sel.real, 2, 3).reshape(n_f, -1)  # column-major nc x nc per k
    gi = np.moveaxis(g_sel.imag, 2, 3).reshape(n_f, -1)
    npts = n_a * n_f
    p = np.concatenate(
        [
            scale.reshape(npts, nc),
            _to_coef(np.moveaxis(r[:, :, sel], -1, -2), ks).reshape(npts, -1),
            np.broadcast_to(gr[None], (n_a, *gr.shape)).reshape(npts, -1),
            np.broadcast_to(gi[None], (n_a, *gi.shape)).reshape(npts, -1),
        ],
        axis=1,
    ).T
    x0 = y0.reshape(npts, -1).T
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
    resid = resid.reshape(n_a, n_f)
    coef = x.T.reshape(n_a, n_f, nc, -1) * scale[..., None]
    y = np.zeros((n_a, n_f, hp1, nc), complex)
    y[:, :, sel] = np.moveaxis(_to_phasor(coef, ks), -1, -2)
    return y, resid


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


# --- mounts -----------------------------------------------------------------------------------


def mount_plant(mount) -> LurePlant:
    """Lur'e plant of a mount driven at the top (x_top, v_top), base fixed.

    Performance outputs: ``f_base`` and, for a hydraulic mount, ``p_chamber`` and
    ``x_chamber``.
    """
    from .blocks import hydraulic_mount, rubber_mount

    if isinstance(mount, HydraulicMount):
        return LurePlant(
            lambda f_ref: hydraulic_mount(
                mount, track="open", rubber="viscous", reference_frequency=f_ref
            ),
            excitation={"x_top": 0, "v_top": 1},
            channels=nonlinear_channels(mount),
            outputs=["f_base", "p_chamber", "x_chamber"],
        )
    if isinstance(mount, RubberMount):
        return LurePlant(
            lambda f_ref: rubber_mount(mount, rubber="viscous", reference_frequency=f_ref),
            excitation={"x_top": 0, "v_top": 1},
            channels=[],
            outputs=["f_base"],
        )
    raise ValueError(f"mount must be a RubberMount or HydraulicMount, got {mount!r}")


def _min_pressure(mount, p_ph, samples=512):
    """Minimum absolute chamber pressure over the cycle, Pa."""
    k = np.arange(p_ph.shape[-1])
    theta = 2 * math.pi * np.arange(samples) / samples
    wave = np.real(np.einsum("...k,kt->...t", p_ph, np.exp(1j * np.outer(k, theta))))
    return mount.static_pressure + wave.min(axis=-1)


def nonlinear_dynamic_stiffness(
    mount, freq, amplitude, harmonics: int = 1, options: HBOptions | None = None
) -> DynamicStiffnessResult:
    """Amplitude-dependent dynamic stiffness by harmonic balance (see :func:`dynamic_stiffness`).

    The top is driven x_top = X sin(2 pi f t) (phasor -i X), the base is fixed; the stiffness
    is the first harmonic of the force on the base over X.
    """
    f = frequency_grid(freq)
    a = amplitude_grid(amplitude)
    if np.any(f <= 0):
        raise ValueError(f"freq must be positive, got {f[f <= 0][0]!r} Hz")
    h = harmonics_count(harmonics)
    plant = mount_plant(mount)
    forcing = np.zeros((a.size, f.size, 2), complex)
    forcing[..., 1] = -1j * a[:, None]
    sol = solve_periodic(plant, f, forcing, h, options, labels=a)
    x1 = -1j * a[:, None]
    stiffness = sol.z[..., 1, 0] / x1
    if isinstance(mount, HydraulicMount):
        chamber = sol.z[..., 1, 2] / x1
        pressure = sol.z[..., 1, 1] / x1
        pmin = _min_pressure(mount, sol.z[..., 1])
    else:
        chamber = np.zeros_like(stiffness)
        pressure = np.zeros_like(stiffness)
        pmin = None
    return DynamicStiffnessResult(
        mount=mount,
        freq=f,
        amplitude=a,
        stiffness=stiffness,
        chamber_gain=chamber,
        pressure_gain=pressure,
        harmonics=h,
        method=(
            "linear"
            if plant.n_channels == 0
            else "equivalent damping"
            if sol.equivalent_gain is not None
            else "harmonic balance"
        ),
        force_harmonics=sol.z[..., 0],
        min_pressure=pmin,
    )
