r"""Floquet stability of a periodic solution: the monodromy matrix of the linearised system.

A periodic orbit x*(t) of the Lur'e system (:mod:`~mountctl.nonlinear.lure`)
x' = A x + B_w w + B_u u, y = C_y x + D_yw w + D_yu u, u = phi(y) is perturbed by dx; to first
order

.. math::

    \delta\dot x = J(t)\,\delta x,\qquad
    J(t) = A + B_u \left(I - L(t) D_{yu}\right)^{-1} L(t)\, C_y,\qquad
    L(t) = \mathrm{diag}\,\varphi_j'(y_j^*(t)),

a linear system with T-periodic coefficients. Its monodromy matrix Phi(T) (the state
transition over one period) has the Floquet multipliers as eigenvalues: the orbit is
asymptotically stable when all lie inside the unit circle. A multiplier leaving it through +1
is a fold (saddle-node: the branch turns back, a jump), through -1 a period doubling (the
response bifurcates to a period-2 orbit, a subharmonic at half the fundamental), as a complex
pair a Neimark-Sacker bifurcation (a quasi-periodic response).

The monodromy is the ordered product of the exact exponentials of J on M equal sub-intervals,
J taken at each sub-interval's midpoint from the harmonic-balance orbit (the exponential
midpoint rule, second order in T/M; the fast linear dynamics inside each sub-interval are
exact, so M does not grow with the ratio of the plant's resonances to the fundamental). The
2 x 2 exponentials are one power series in the discriminant, summed after halving and squared
back (closed forms for very stiff ones), their product and eigenvalues kept as entries;
larger ones are balanced by a diagonal similarity, scaled, expanded in Taylor series and
squared. The time origin is the first channel's first-harmonic crest; a one-term orbit of one
odd channel then has slopes even about the quarter period, and its half-period product is
(E_0 ... E_{q-1}) (E_{q-1} ... E_0) = S^-1 Q^T S Q from a quarter of the exponentials, with
Q = E_{q-1} ... E_0 and a symmetric S for which S J S^-1 = J^T along the whole orbit
(:func:`floquet_multipliers`). The laws' slopes come from :func:`law_slopes`. An orbit whose
law turns within a small part of the period (a decoupler's cage) is computed again on 4 M,
16 M, ... sub-intervals until its largest multiplier settles (:data:`FLOQUET_MAX_SAMPLES`,
:data:`FLOQUET_TOLERANCE`); smooth laws never need it. Measured on the
Table 3 mount's 4 x 200 map, the multipliers take about 0.65 ms at H = 1 and 1.3 ms at H = 7
(2.9 and 3.2 ms before these shortcuts); their largest modulus agrees with DOP853 on the
variational equation to 2e-4. The linear part is the causal state space of the plant (its
rubber matched at the fundamental frequency,
:meth:`~mountctl.nonlinear.lure.LurePlant.state_matrices`): the frequency-independent
hysteresis of the balance has no time-domain form.
"""

from __future__ import annotations

import math

import numpy as np

from .kernels import law_kernel, law_params
from .law_table import cached_table
from .static_law import StaticLaw

__all__ = [
    "FLOQUET_MAX_SAMPLES",
    "FLOQUET_SAMPLES",
    "FLOQUET_TOLERANCE",
    "STABILITY_MARGIN",
    "classify",
    "floquet_multipliers",
    "law_slopes",
    "monodromy",
]

FLOQUET_SAMPLES = 64
"""Sub-intervals M of the period in the monodromy product (midpoint exponentials)."""

STABILITY_MARGIN = 1e-6
"""An orbit is called unstable when its largest multiplier modulus exceeds 1 + this."""

FLOQUET_MAX_SAMPLES = 1024
"""The most sub-intervals an orbit with a steep law is refined to
(:func:`floquet_multipliers`)."""

FLOQUET_TOLERANCE = 1e-3
"""Refinement stops when the largest multiplier modulus changes by less than this."""

_STEEP = 1.0  # an exponent jump h |Delta J| (balanced) above this between sub-intervals: refine


_SERIES_TERMS = 7  # d2^n / (2n)!, n < 7, at |d2| <= 1/16: the remainder is below 1e-19
_SERIES_MAX = 4096.0  # |d2| up to here by the series and doublings (r <= 64); beyond, closed form


def _expm2(a, b, c, d):
    """exp of the 2 x 2 matrices [[a, b], [c, d]] (arrays), real.

    exp(M) = e^tau (C I + S N), tau = tr M / 2, N = M - tau I, N^2 = delta^2 I with
    delta^2 = ((a - d)/2)^2 + b c, and C = sum delta^{2n} / (2n)!, S = sum delta^{2n} / (2n+1)!
    (cosh delta and sinh(delta)/delta, or cos and sin/|delta| when delta^2 < 0: one power
    series in delta^2, no branch). N is halved k times until |delta^2| / 4^k <= 1/16, the
    series summed there, and the halvings undone by squaring, exp(2 N') = (C^2 + delta'^2 S^2)
    I + C S (2 N'). Where some |delta^2| exceeds ``_SERIES_MAX``, the closed forms
    (:func:`_expm2_closed`) instead, which do not overflow.
    """
    tau = 0.5 * (a + d)
    hd = 0.5 * (a - d)
    d2 = hd * hd + b * c
    big = float(np.abs(d2).max(initial=0.0))
    if not big <= _SERIES_MAX:
        return _expm2_closed(tau, hd, d2, b, c)
    k = max(0, math.ceil(0.5 * math.log2(max(big, 1e-300) * 16.0))) if big > 1 / 16 else 0
    x = d2 * 4.0**-k
    ch = np.full_like(x, 1.0 / math.factorial(2 * _SERIES_TERMS - 2))
    sh = np.full_like(x, 1.0 / math.factorial(2 * _SERIES_TERMS - 1))
    for n in range(_SERIES_TERMS - 2, -1, -1):
        ch = ch * x + 1.0 / math.factorial(2 * n)
        sh = sh * x + 1.0 / math.factorial(2 * n + 1)
    for _ in range(k):
        ch, sh = ch * ch + x * (sh * sh), ch * sh
        x = 4.0 * x
    et = np.exp(tau)
    ch, sh = et * ch, et * sh
    shd = sh * hd
    return ch + shd, sh * b, sh * c, ch - shd


def _expm2_closed(tau, hd, d2, b, c):
    """:func:`_expm2` from the closed forms: C = cos r, S = sin(r) / r, r = |delta|, when
    delta^2 <= 0; when delta^2 > 0, e^tau C = e^(tau + r) (1 + e^(-2r)) / 2 and
    e^tau S = -e^(tau + r) expm1(-2r) / (2r), which neither overflow nor cancel."""
    r = np.sqrt(np.abs(d2))
    hyp = d2 > 0
    rh = np.where(hyp, r, 1.0)
    scale = np.exp(tau + rh)
    ch_h = 0.5 * scale * (1.0 + np.exp(-2.0 * rh))
    sh_h = -0.5 * scale * np.expm1(-2.0 * rh) / rh
    et = np.exp(tau)
    ch = et * np.cos(np.where(hyp, 0.0, r))
    sh = et * np.where(r == 0, 1.0, np.sin(np.where(hyp, 0.0, r)) / np.where(r == 0, 1.0, r))
    ch, sh = np.where(hyp, ch_h, ch), np.where(hyp, sh_h, sh)
    shd = sh * hd
    return ch + shd, sh * b, sh * c, ch - shd


def _expm(m):
    """exp of a stack of square matrices (..., n, n): scaling, Taylor series, squaring."""
    n = m.shape[-1]
    if n == 2:
        out = _expm2(m[..., 0, 0], m[..., 0, 1], m[..., 1, 0], m[..., 1, 1])
        return np.stack([np.stack(out[:2], -1), np.stack(out[2:], -1)], -2)
    norm = np.abs(m).sum(-2).max(-1)
    s = int(max(0, math.ceil(math.log2(max(float(norm.max(initial=0.0)), 1e-300) / 0.25))))
    s = min(s, 60)
    x = m / 2.0**s
    eye = np.broadcast_to(np.eye(n), m.shape)
    out = eye + x
    term = x
    for k in range(2, 11):  # |x| <= 1/4: the Taylor remainder after k = 10 is below 1e-16
        term = term @ x / k
        out = out + term
    for _ in range(s):
        out = out @ out
    return out


def _product(e):
    """Ordered product e[..., M-1, :, :] ... e[..., 0, :, :] by pairwise reduction."""
    while e.shape[-3] > 1:
        if e.shape[-3] % 2:
            last = e[..., -1:, :, :]
            e = e[..., :-1, :, :]
            e = np.concatenate([e[..., 1::2, :, :] @ e[..., 0::2, :, :], last], axis=-3)
        else:
            e = e[..., 1::2, :, :] @ e[..., 0::2, :, :]
    return e[..., 0, :, :]


def _product2(p, q, r, s):
    """:func:`_product` for 2 x 2 matrices stored as four arrays (M, ...), the sub-intervals
    first: the ordered product's four entries (...)."""
    while p.shape[0] > 1:
        n = p.shape[0] - p.shape[0] % 2
        later = tuple(x[1:n:2] for x in (p, q, r, s))
        prod = _mul2(later, tuple(x[0:n:2] for x in (p, q, r, s)))
        if n < p.shape[0]:
            prod = tuple(np.concatenate([x, t[-1:]]) for x, t in zip(prod, (p, q, r, s),
                                                                    strict=True))  # fmt: skip
        p, q, r, s = prod
    return p[0], q[0], r[0], s[0]


def _mul2(x, y):
    """The product x y of 2 x 2 matrices stored as four arrays each (row-major entries)."""
    a, b, c, d = x
    e, f, g, h = y
    return a * e + b * g, a * f + b * h, c * e + d * g, c * f + d * h


def _stack2(p, q, r, s):
    """Four entry arrays as matrices (..., 2, 2)."""
    return np.stack([np.stack([p, q], -1), np.stack([r, s], -1)], -2)


def monodromy(jac, period):
    """Monodromy matrix of x' = J(t) x from J at the midpoints of M equal sub-intervals.

    Parameters
    ----------
    jac : ndarray (..., M, n, n)
        J at t_i = (i + 1/2) T / M, i = 0..M-1, 1/s.
    period : array_like (...)
        T, s.

    Returns
    -------
    ndarray (..., n, n)
        Phi(T) = exp(J_{M-1} h) ... exp(J_0 h), h = T / M.

    Examples
    --------
    A damped oscillator x'' + 2 zeta w x' + w^2 x = 0 with constant coefficients: the
    multipliers are exp(lambda T) exactly, whatever M:

    >>> import numpy as np
    >>> w, zeta, t = 2 * np.pi * 3.0, 0.05, 1.0
    >>> j = np.broadcast_to([[0.0, 1.0], [-w * w, -2 * zeta * w]], (8, 2, 2))
    >>> mu = np.linalg.eigvals(monodromy(j, t))
    >>> bool(np.allclose(np.abs(mu), np.exp(-zeta * w * t)))
    True
    """
    jac = np.asarray(jac, dtype=float)
    m, n = jac.shape[-3], jac.shape[-1]
    h = np.asarray(period, dtype=float)[..., None, None, None] / m
    x = jac * h
    if n == 2:
        x = np.moveaxis(x, -3, 0)
        return _stack2(*_product2(*_expm2(x[..., 0, 0], x[..., 0, 1], x[..., 1, 0], x[..., 1, 1])))
    return _product(_expm(x))


def orbit_slopes(channels, y, samples: int = FLOQUET_SAMPLES, span: float = 2 * math.pi):
    """Slopes of the channel laws along the orbit at the sub-intervals' midpoints.

    Parameters
    ----------
    channels : sequence of Channel
        The channels (their laws phi_j).
    y : ndarray, complex (..., H + 1, n_c)
        Phasors of the channel outputs, harmonics 0..H (y(t) = Re sum Y_k e^{ik omega t}).
    samples : int
        Sub-intervals M of ``span``.
    span : float
        The phase omega t covered, rad (2 pi: a period; pi: half of it).

    Returns
    -------
    ndarray (..., M, n_c)
        phi_j'(y_j(t_i)), input units per output unit.
    """
    k = np.arange(y.shape[-2])
    theta = span * (np.arange(samples) + 0.5) / samples
    waves = np.real(np.einsum("...kc,kt->...tc", y, np.exp(1j * np.outer(k, theta))))
    return law_slopes(channels, waves)


def law_slopes(channels, waves):
    """The channel laws' slopes phi_j'(y_j) at samples of their outputs.

    A :class:`~mountctl.nonlinear.static_law.StaticLaw` with a similarity
    phi(u) = g phi_1(s u) + q |u| u + l u has phi'(u) = g s phi_1'(s u) + 2 q |u| + l, its
    unit law's slope phi_1' read from that law's table (built once per structure, every
    design sharing it: :mod:`~mountctl.nonlinear.law_table`, values to 1e-13, slopes to about
    1e-10); another StaticLaw has its compiled kernel's exact slope, and a NumPy law central
    differences (step 1e-6 of the samples' range).

    Parameters
    ----------
    channels : sequence of Channel
        The channels.
    waves : ndarray (..., n_c)
        Samples of the channel outputs (each channel's units).

    Returns
    -------
    ndarray (..., n_c)
        phi_j'(y_j), input units per output unit.
    """
    out = np.empty(waves.shape)
    for j, ch in enumerate(channels):
        s = waves[..., j]
        law = ch.law
        sim = law.similarity if isinstance(law, StaticLaw) else None
        unit = None
        if sim is not None and sim.unit is not None:
            table = cached_table(law_kernel(sim.unit), law_params(sim.unit), bool(ch.odd))
            unit = table(sim.scale * s)
        if sim is not None and (sim.unit is None or unit is not None):
            d = 2.0 * sim.quadratic * np.abs(s) + sim.linear
            out[..., j] = d if unit is None else d + (sim.gain * sim.scale) * unit[1]
        elif isinstance(law, StaticLaw):  # the exact slope of its compiled kernel
            _, out[..., j] = law_kernel(law)(s, law_params(law), slope=True)
        else:  # a NumPy law: central differences, step 1e-6 of the orbit's range
            h = 1e-6 * max(float(np.abs(s).max(initial=0.0)), 1e-300)
            out[..., j] = (np.asarray(law(s + h), float) - np.asarray(law(s - h), float)) / (2 * h)
    return out


def _aligned(y):
    """The phasors with the time origin moved to the first channel's first-harmonic crest,
    Y_k e^{-i k phi} (phi = arg Y_1 of channel 0): the monodromy from another starting time
    is similar to the one from t = 0, so the multipliers are the same."""
    if y.shape[-2] < 2:
        return y
    y1 = y[..., 1, 0]
    rot = np.where(y1 != 0, np.conj(y1) / np.where(y1 != 0, np.abs(y1), 1.0), 1.0)
    k = np.arange(y.shape[-2])
    return y * (rot[..., None] ** k)[..., None]


def _eig2(p, q, r, s):
    """Eigenvalues of the 2 x 2 matrices [[p, q], [r, s]] (arrays), largest modulus first.

    A real pair mu_1 = tau + sign(tau) sqrt(delta^2), mu_2 = det / mu_1 (no cancellation);
    a complex pair tau +- i sqrt(-delta^2), positive imaginary part first.
    """
    tau = 0.5 * (p + s)
    d2 = (0.5 * (p - s)) ** 2 + q * r
    root = np.sqrt(np.abs(d2))
    real = d2 >= 0
    big = tau + np.copysign(root, tau)
    det = p * s - q * r
    small = np.where(big != 0, det / np.where(big != 0, big, 1.0), 0.0)
    mu = np.empty((*p.shape, 2), complex)
    mu[..., 0] = np.where(real, big, tau + 1j * root)
    mu[..., 1] = np.where(real, small, tau - 1j * root)
    return mu


def floquet_multipliers(
    linear,
    channels,
    y,
    freq,
    f_index,
    samples: int = FLOQUET_SAMPLES,
    half_wave: bool = False,
    max_samples: int = FLOQUET_MAX_SAMPLES,
    tolerance: float = FLOQUET_TOLERANCE,
):
    """Floquet multipliers of harmonic-balance orbits (see the module's equations).

    The time origin is put at the first channel's first-harmonic crest (the multipliers do not
    depend on it). A half-wave symmetric orbit of one channel with its first harmonic alone
    (H = 1), y(t) = |Y_1| cos(omega t), is moreover even about the quarter period, so are the
    slopes: of the M/2 exponentials of the half period, E_{M/2-1-i} = E_i, and
    Phi(T/2) = (E_0 ... E_{M/4-1}) (E_{M/4-1} ... E_0) from a quarter of the law evaluations and
    exponentials (the same product as the half period's, to rounding).

    Parameters
    ----------
    linear : callable
        ``linear(f_hz) -> (A, B_u, C_y, D_yu)`` for an array of fundamental frequencies f
        (n_f,): the causal linear part at each, stacked (n_f, n_x, n_x), (n_f, n_x, n_c),
        (n_f, n_c, n_x), (n_f, n_c, n_c) (state units per input unit, SI), channels in the
        order of ``channels``.
    channels : sequence of Channel
        The nonlinear channels.
    y : ndarray, complex (P, H + 1, n_c)
        Phasors of the orbits' channel outputs.
    freq : ndarray (n_f,)
        Fundamental frequencies, Hz.
    f_index : ndarray of int (P,)
        The frequency of each orbit.
    samples : int
        Sub-intervals M of the period.
    half_wave : bool
        The orbits are half-wave symmetric, y(t + T/2) = -y(t), with odd laws (even slopes):
        J is then T/2-periodic and Phi(T) = Phi(T/2)^2, from M/2 sub-intervals of T/2 (the
        same resolution at half the cost).
    max_samples : int
        An orbit whose laws are steep on the scale of one sub-interval (a decoupler's cage: the
        exponent h J, in balanced coordinates, jumps by more than 1 between neighbouring
        sub-intervals, so the midpoint rule misses where the slope turns) is computed again
        with 4 M, 16 M, ... sub-intervals up to ``max_samples``, until its largest multiplier
        modulus changes by less than ``tolerance``. Smooth laws (the track's loss law) never
        trigger it. For the decoupler preset at 140 Hz, 1 mm, H = 3 the largest multiplier is
        1.427 at M = 64, 1.4672 at 256, 1.4720 at 1024 and 1.4723 from an implicit (Radau)
        integration of the variational equation.
    tolerance : float
        See ``max_samples``.

    Returns
    -------
    ndarray, complex (P, n_x)
        The multipliers of each orbit, largest modulus first.
    """
    y = _aligned(np.asarray(y, dtype=complex))
    f_index = np.asarray(f_index)
    mats = tuple(np.asarray(x, dtype=float) for x in linear(np.asarray(freq)))
    period = 1.0 / np.asarray(freq, dtype=float)
    mu, steep = _multipliers(mats, channels, y, period, f_index, samples, half_wave)
    todo, m = np.flatnonzero(steep > _STEEP), samples
    while todo.size and m < max_samples:
        m = min(4 * m, max_samples)
        finer, _ = _multipliers(mats, channels, y[todo], period, f_index[todo], m, half_wave)
        change = np.abs(np.abs(finer[:, 0]) - np.abs(mu[todo, 0]))
        mu[todo] = finer
        todo = todo[~(change < tolerance)]
    return mu


def _steepness(jac, h, d, cyclic: bool = True):
    """The largest jump h |J_{i+1} - J_i| (entries, in the coordinates D^-1 x of
    :func:`_balance`'s scalings ``d`` (P, n)) between neighbouring sub-intervals of each orbit
    (across the period's end too when ``cyclic``), (P,); ``jac`` (P, M, n, n), ``h`` (P,)."""
    if jac.shape[1] < 2:
        return np.zeros(jac.shape[0])
    nxt = np.roll(jac, -1, axis=1) if cyclic else jac[:, 1:]
    jump = np.abs(nxt - jac[:, : nxt.shape[1]]) * (d[:, None, None, :] / d[:, None, :, None])
    return np.asarray(h) * jump.max(axis=(1, 2, 3))


def _multipliers(mats, channels, y, period, f_index, samples, half_wave):
    """The multipliers (P, n_x) at ``samples`` sub-intervals, and each orbit's
    :func:`_steepness` (P,), of the aligned phasors ``y``."""
    m = max(1, samples // 2) if half_wave else samples
    span = math.pi if half_wave else 2 * math.pi
    p = y.shape[0]
    nc = y.shape[-1]
    quarter = half_wave and m % 2 == 0 and nc == 1 and not np.any(y[..., 2:, :])
    if quarter:  # y = |Y_1| cos(theta): the slopes of the first quarter of the period
        theta = span * (np.arange(m // 2) + 0.5) / m
        slopes = law_slopes(channels, (y[:, 1, 0].real[:, None] * np.cos(theta))[..., None])
    else:
        slopes = orbit_slopes(channels, y, m, span)  # (P, M, nc)
    a, bu, cy, dyu = (x[f_index] for x in mats)
    n = a.shape[-1]
    if n == 0:
        return np.zeros((p, 0), complex), np.zeros(p)
    h = period[f_index] * (span / (2 * math.pi)) / m
    mu = np.full((p, n), np.nan + 0j)
    with np.errstate(over="ignore", invalid="ignore"):
        if n == 2 and not np.any(dyu != 0):
            phi, steep = _monodromy2(a, bu, cy, slopes, h, quarter)
            if half_wave:
                phi = _mul2(phi, phi)
            ok = np.isfinite(phi[0]) & np.isfinite(phi[1]) & np.isfinite(phi[2])
            ok &= np.isfinite(phi[3])
            mu[ok] = _eig2(*(x[ok] for x in phi))
            return mu, steep
        phi, steep = _monodromy(a, bu, cy, dyu, slopes, h, quarter)
        if half_wave:
            phi = phi @ phi
    ok = np.all(np.isfinite(phi), axis=(-2, -1))
    if n == 2:
        mu[ok] = _eig2(phi[ok, 0, 0], phi[ok, 0, 1], phi[ok, 1, 0], phi[ok, 1, 1])
        return mu, steep
    if np.any(ok):
        mu[ok] = np.linalg.eigvals(phi[ok])
    order = np.argsort(-np.abs(np.nan_to_num(mu, nan=np.inf)), axis=-1)
    return np.take_along_axis(mu, order, axis=-1), steep


def _monodromy2(a, bu, cy, slopes, h, quarter):
    """Phi of 2 x 2 plants without feedthrough, J = A + sum_c l_c b_c c_c^T entrywise (the
    sub-intervals first, (M, P), in the exponentials and their product): its four entries,
    and each orbit's :func:`_steepness`."""
    s = np.moveaxis(slopes, -2, 0)  # (M, P, nc)
    x = []
    for i in range(2):
        for j in range(2):
            o = bu[:, i, :] * cy[:, :, j]  # (P, nc)
            ls = s[..., 0] * o[:, 0] if o.shape[1] == 1 else np.einsum("mpc,pc->mp", s, o)
            x.append((ls + a[:, i, j]) * h)
    outer = bu.transpose(0, 2, 1)[..., :, None] * cy[..., :, None, :]  # (P, nc, 2, 2)
    steep = _steepness2(a, outer, s, h, cyclic=not quarter)
    e = _expm2(*x)
    q = _product2(*e)  # E_{M-1} ... E_0 (quarter: E_{q-1} ... E_0)
    if not quarter:
        return q, steep
    sym = _transposer(a, outer[:, 0]) if bu.shape[-1] == 1 else None
    if sym is None:  # (E_0 ... E_{q-1}) (E_{q-1} ... E_0)
        return _mul2(_product2(*(z[::-1] for z in e)), q), steep
    # S J_i S^-1 = J_i^T for every i, so E_0 ... E_{q-1} = S^-1 Q^T S
    s1, s2, s3, det = sym
    adj = (s3 / det, -s2 / det, -s2 / det, s1 / det)
    qt = (q[0], q[2], q[1], q[3])
    return _mul2(_mul2(adj, _mul2(qt, (s1, s2, s2, s3))), q), steep


def _steepness2(a, outer, slopes, h, cyclic: bool):
    """:func:`_steepness` of 2 x 2 plants J = A + sum_c l_c o_c (``outer`` (P, nc, 2, 2) the
    o_c = b_c c_c^T, ``slopes`` (M, P, nc)) from the slopes alone: h max_i sum_c
    |l_{c,i+1} - l_{c,i}| max |o_c|, the entries of o_c scaled as those of the mean J
    balanced in closed form, d_1 / d_0 = sqrt(|m_10| / |m_01|) (the same as the entries' jump
    for one channel, a bound for several)."""
    if slopes.shape[0] < 2:
        return np.zeros(slopes.shape[1])
    ends = np.concatenate([slopes, slopes[:1]]) if cyclic else slopes
    jump = np.abs(np.diff(ends, axis=0)).max(axis=0)  # (P, nc)
    mean = a + np.einsum("pc,pcij->pij", slopes.mean(axis=0), outer)
    m01, m10 = np.abs(mean[:, 0, 1]), np.abs(mean[:, 1, 0])
    ok = (m01 > 0) & (m10 > 0)
    r = np.sqrt(np.where(ok, m10, 1.0) / np.where(ok, m01, 1.0))[:, None]
    o = np.abs(outer)
    g = np.maximum(np.maximum(o[..., 0, 0], o[..., 1, 1]),
                   np.maximum(o[..., 0, 1] * r, o[..., 1, 0] / r))  # fmt: skip
    return h * (jump * g).sum(axis=-1)


def _transposer(a, b):
    """The entries s_1, s_2, s_3 (and det) of a symmetric S with S A and S B symmetric (P, 2,
    2), so that S J S^-1 = J^T for every J = A + l B; None where one is singular (relative
    determinant below 1e-8).

    S M is symmetric when s_1 m_01 + s_2 (m_11 - m_00) - s_3 m_10 = 0; S = (s_1, s_2, s_3)
    is the cross product of the two equations' coefficients."""
    va = np.stack([a[:, 0, 1], a[:, 1, 1] - a[:, 0, 0], -a[:, 1, 0]], -1)
    vb = np.stack([b[:, 0, 1], b[:, 1, 1] - b[:, 0, 0], -b[:, 1, 0]], -1)
    s1, s2, s3 = np.moveaxis(np.cross(va, vb), -1, 0)
    det = s1 * s3 - s2 * s2
    if not np.all(np.abs(det) > 1e-8 * (s1 * s1 + 2 * s2 * s2 + s3 * s3)):
        return None
    return s1, s2, s3, det


def _balance(m, sweeps: int = 4):
    """Diagonal scalings d (P, n), powers of 2, that balance the off-diagonal row and column
    sums of D^-1 M D for each matrix M (P, n, n) (Osborne's iteration, all indices at once):
    exact similarity transforms that shrink the norm the exponentials scale by."""
    n = m.shape[-1]
    off = np.abs(m) * (1.0 - np.eye(n))
    d = np.ones(m.shape[:-1])
    for _ in range(sweeps):
        x = off * (d[:, None, :] / d[:, :, None])
        c, r = x.sum(-2), x.sum(-1)
        ok = (c > 0) & (r > 0)
        d *= np.exp2(np.round(0.5 * np.log2(np.where(ok, r, 1.0) / np.where(ok, c, 1.0))))
    return d


def _monodromy(a, bu, cy, dyu, slopes, h, quarter):
    """Phi of any plant from J at each sub-interval (see the module's equations), in the
    coordinates D^-1 x of :func:`_balance` (a similarity: the same multipliers), and each
    orbit's :func:`_steepness`."""
    nc = slopes.shape[-1]
    if np.any(dyu != 0):
        lmat = slopes[..., :, None] * np.eye(nc)  # (P, M, nc, nc)
        lmat = np.linalg.solve(np.eye(nc) - lmat @ dyu[:, None], lmat)
        jac = a[:, None] + bu[:, None] @ lmat @ cy[:, None]
    else:  # J = A + sum_j l_j b_j c_j^T
        outer = bu.transpose(0, 2, 1)[..., :, None] * cy[..., :, None, :]  # (P, nc, n, n)
        jac = a[:, None] + np.einsum("pmc,pcij->pmij", slopes, outer)
    d = _balance(jac.mean(axis=1))
    e = _expm(jac * (h[:, None] * d)[:, None, None, :] / d[:, None, :, None])
    steep = _steepness(jac, h, d, cyclic=not quarter)
    if not quarter:
        return _product(e), steep
    return _product(e[:, ::-1]) @ _product(e), steep


def classify(multipliers, margin: float = STABILITY_MARGIN):
    """How each orbit loses stability, from its multipliers.

    Parameters
    ----------
    multipliers : ndarray, complex (..., n_x)
        Floquet multipliers, largest modulus first.
    margin : float
        Tolerance on the unit circle.

    Returns
    -------
    ndarray of str (...)
        ``""`` (stable), ``"fold"`` (a real multiplier beyond +1), ``"period doubling"``
        (beyond -1), ``"Neimark-Sacker"`` (a complex pair) or ``"unknown"`` (not finite).

    Examples
    --------
    >>> classify(np.array([[0.9, 0.1], [-1.3, 0.2], [2.0, 0.5], [1.1j, -1.1j]])).tolist()
    ['', 'period doubling', 'fold', 'Neimark-Sacker']
    """
    mu = np.asarray(multipliers, dtype=complex)
    out = np.full(mu.shape[:-1], "", dtype=object)
    if mu.shape[-1] == 0:
        return out.astype(str)
    lead = mu[..., 0]
    finite = np.all(np.isfinite(mu), axis=-1)
    unstable = ~(np.abs(lead) <= 1 + margin)
    real = np.abs(lead.imag) <= 1e-9 * np.maximum(np.abs(lead), 1.0)
    out[unstable & real & (lead.real > 0)] = "fold"
    out[unstable & real & (lead.real < 0)] = "period doubling"
    out[unstable & ~real] = "Neimark-Sacker"
    out[~finite] = "unknown"
    return out.astype(str)
