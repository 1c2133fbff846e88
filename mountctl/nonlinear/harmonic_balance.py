"""Harmonic balance of Lur'e systems with mounts (the paper's eq. 9 method, and beyond).

The unknowns are the harmonics k = 0..H of the nonlinear channels' outputs (chamber velocity,
decoupler plate position), in cosine/sine form y(t) = a_0 + sum_k a_k cos k theta + b_k sin k theta
(phasor a_k - i b_k, convention e^{+i omega t}). With the linear part's gains G at each k omega
(:class:`mountctl.nonlinear.lure.LurePlant`, exact hysteretic rubber) the balance is

.. math::

    Y_k = G_{yw}(ik\\omega) W_k + G_{yu}(ik\\omega)\\, U_k(Y),\\qquad
    U = \\mathrm{DFT}\\, \\mathrm{law}(\\mathrm{IDFT}\\, Y)

(alternating frequency-time). ``harmonics=1`` is the paper's one-term equivalent-damping method:
for a single odd channel it reduces to the describing function U_1 = C_e(|Y_1|) Y_1 (eq. 7's C_e
for a constant friction factor) solved by a scalar Newton iteration on |Y_1|. ``harmonics > 1``
is one batched Newton over all points (:mod:`~mountctl.nonlinear.batched`): CasADi evaluates
the channel laws and their exact slopes in compiled kernels keyed by the laws' structure (a law
of many operations, Churchill's friction, through a table of its kernel checked to 1e-13 on
large maps), NumPy does the batched linear algebra, and every point's residual is checked on
the requested samples (failures are retried by amplitude continuation).
"""

from __future__ import annotations

import dataclasses
import math
import numbers
import warnings
from dataclasses import dataclass, field

import numpy as np

from .._validate import MAX_HARMONICS, frequency_grid, harmonics_count
from ..errors import ConvergenceError
from ..warnings import HarmonicTruncationWarning, _listed
from .aft import _law_harmonics, _solve_aft
from .describing import _solve_one_term
from .floquet import FLOQUET_SAMPLES, STABILITY_MARGIN, classify, floquet_multipliers
from .lure import LurePlant

__all__ = [
    "AUTO_TOLERANCE",
    "MAX_AUTO_HARMONICS",
    "HBOptions",
    "PeriodicSolution",
    "hb_options",
    "solve_periodic",
]

AUTO_TOLERANCE = 1e-4
"""Default relative change of the first harmonic from H - 2 to H at which ``harmonics="auto"``
stops raising H at a point."""
MAX_AUTO_HARMONICS = 31
"""Default largest H that ``harmonics="auto"`` tries."""


@dataclass(frozen=True)
class HBOptions:
    """Options of the harmonic-balance solver.

    Attributes
    ----------
    samples : int or None
        Time samples per period of the alternating frequency-time transform. ``None`` picks
        ``max(1024, 32 (2H + 1))``: |u| u has an infinite spectrum and Churchill's
        laminar-turbulent transition is sharp, so aliasing, not the cubic rule N = 4H + 1,
        sets N. Measured on the Table 3 mount (Churchill friction, 0.1-2 mm, 1-50 Hz,
        H = 11) against 4096 samples, the first-harmonic stiffness moves by 8.5e-7 at 256
        samples, 4.4e-8 at 512 and 1.6e-9 at 1024 (``samples=512`` halves the cost of a map
        for 5e-8); the tests check that doubling the default changes it by less than 1e-8.
        The balance converges on 64 samples first and then takes chord steps on these (two
        or three evaluations of the law per point).
    tol : float
        Convergence tolerance on the residual, relative to the forcing's size.
    max_iter : int
        Newton iterations.
    threads : int
        Worker threads of the compiled law kernels (CasADi ``map`` over blocks of samples;
        the per-point rootfinder maps its points over them).
    symmetry : bool
        Exploit half-wave symmetry when it holds: with odd channel laws (every loss law and
        the decoupler cage are odd) and an excitation with odd harmonics only, the periodic
        solution satisfies y(t + T/2) = -y(t), so its mean and even harmonics vanish
        identically; the solver then balances the odd harmonics on half a period (the same
        solution at about half the cost; the tests check it against ``symmetry=False``).
        An excitation with even harmonics (the exact crank-slider force) balances all.
    stability : bool
        Compute the Floquet multipliers of every orbit (:mod:`~mountctl.nonlinear.floquet`)
        when the plant has a causal state space; ``False`` skips them (``.stable`` is then
        unknown, ``None``).
    floquet_samples : int
        Sub-intervals of the period in the monodromy product (midpoint exponentials).
    harmonic_tolerance : float
        ``harmonics="auto"``: a point is converged when the first harmonic of the first
        performance output (the mount's base force, so K* = F_1 / X; the engine's
        displacement) changes from H - 2 to H by less than this, relative (default 1e-4).
    max_harmonics : int
        ``harmonics="auto"``: the largest H tried (odd, default 31).
    """

    samples: int | None = None
    tol: float = 1e-10
    max_iter: int = 60
    threads: int = 2
    symmetry: bool = True
    stability: bool = True
    floquet_samples: int = FLOQUET_SAMPLES
    harmonic_tolerance: float = AUTO_TOLERANCE
    max_harmonics: int = MAX_AUTO_HARMONICS

    def __post_init__(self):
        if self.samples is not None and (
            isinstance(self.samples, bool | np.bool_)
            or not isinstance(self.samples, numbers.Integral)
            or self.samples < 4
        ):
            raise ValueError(f"samples must be None or an integer >= 4, got {self.samples!r}")
        if (
            isinstance(self.tol, bool | np.bool_)
            or not isinstance(self.tol, numbers.Real)
            or not math.isfinite(self.tol)
            or self.tol <= 0
        ):
            raise ValueError(f"tol must be a finite number > 0, got {self.tol!r}")
        t = self.harmonic_tolerance
        if isinstance(t, bool | np.bool_) or not isinstance(t, numbers.Real) or not 0 < t < 1:
            raise ValueError(f"harmonic_tolerance must be a number in (0, 1), got {t!r}")
        h = self.max_harmonics
        if (
            isinstance(h, bool | np.bool_)
            or not isinstance(h, numbers.Integral)
            or not 3 <= h <= MAX_HARMONICS
            or h % 2 == 0
        ):
            raise ValueError(
                f"max_harmonics must be an odd integer in 3..{MAX_HARMONICS}, got {h!r}"
            )
        for name in ("max_iter", "threads", "floquet_samples"):
            v = getattr(self, name)
            if isinstance(v, bool | np.bool_) or not isinstance(v, numbers.Integral) or v < 1:
                raise ValueError(f"{name} must be an integer >= 1, got {v!r}")
        for name in ("symmetry", "stability"):
            if not isinstance(getattr(self, name), bool | np.bool_):
                raise ValueError(f"{name} must be a bool, got {getattr(self, name)!r}")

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
        H (under ``harmonics="auto"`` the largest of ``point_harmonics``; the phasors of a
        point solved with fewer are zero beyond its H).
    samples : int
        AFT samples per period (of the largest H).
    residual : ndarray (n_a, n_f)
        Final relative residual of the balance.
    equivalent_gain : ndarray or None
        H = 1 with one channel: the describing-function gain C_e (N s/m for the track).
    options : HBOptions
        The solver options the solution was computed with.
    floquet_multipliers : ndarray, complex (n_a, n_f, n_x), or None
        Floquet multipliers of each orbit, largest modulus first
        (:func:`~mountctl.nonlinear.floquet.floquet_multipliers`); ``None`` when the plant
        has no state space or ``options.stability`` is off.
    point_harmonics : ndarray of int (n_a, n_f) or None
        The H each point was balanced with (all ``harmonics`` for a fixed H).
    truncation : ndarray (n_a, n_f) or None
        ``harmonics="auto"``: the relative change of the first harmonic of the first
        performance output from H - 2 to the point's H, the estimate of its truncation error;
        None for a fixed H.
    """

    freq: np.ndarray
    y: np.ndarray
    u: np.ndarray
    z: np.ndarray
    harmonics: int
    samples: int
    residual: np.ndarray
    equivalent_gain: np.ndarray | None = None
    options: HBOptions = field(default_factory=HBOptions)
    floquet_multipliers: np.ndarray | None = None
    point_harmonics: np.ndarray | None = None
    truncation: np.ndarray | None = None

    @property
    def max_multiplier(self) -> np.ndarray | None:
        """Largest Floquet multiplier modulus per point, (n_a, n_f) (None when unknown)."""
        return _max_multiplier(self.floquet_multipliers)

    @property
    def stable(self) -> np.ndarray | None:
        """Where the orbit is asymptotically stable (every multiplier inside the unit circle,
        to :data:`~mountctl.nonlinear.floquet.STABILITY_MARGIN`), (n_a, n_f) (None when
        unknown)."""
        return _stable(self.floquet_multipliers)

    @property
    def instability(self) -> np.ndarray | None:
        """How each orbit loses stability: ``""``, ``"fold"``, ``"period doubling"`` or
        ``"Neimark-Sacker"`` (:func:`~mountctl.nonlinear.floquet.classify`)."""
        mu = self.floquet_multipliers
        return None if mu is None else classify(mu)

    def time_series(self, which: str = "z", index: int = 0, samples: int = 256):
        """Waveforms over one period, shape (n_a, n_f, samples), from the harmonics."""
        ph = getattr(self, which)[..., index]
        k = np.arange(ph.shape[-1])
        theta = 2 * math.pi * np.arange(samples) / samples
        return np.real(np.einsum("afk,kt->aft", ph, np.exp(1j * np.outer(k, theta))))


def hb_options(options) -> HBOptions:
    """The options a solve runs with: ``None`` gives the defaults; anything else but an
    :class:`HBOptions` is refused, naming it.

    Parameters
    ----------
    options : HBOptions or None

    Returns
    -------
    HBOptions
    """
    if options is None:
        return HBOptions()
    if not isinstance(options, HBOptions):
        raise ValueError(
            f"options must be an HBOptions (mountctl.nonlinear.harmonic_balance), got {options!r}"
        )
    return options


def solve_periodic(
    plant: LurePlant,
    freq,
    forcing,
    harmonics: int = 1,
    options: HBOptions | None = None,
    *,
    labels=None,
    describe=None,
    linear=None,
) -> PeriodicSolution:
    """Periodic steady state of a Lur'e plant under a periodic excitation.

    Parameters
    ----------
    plant : LurePlant
    freq : array_like (n_f,)
        Fundamental frequency, Hz (> 0).
    forcing : array_like, complex, shape (n_a, n_f, H_f + 1)
        Phasors W_k of the excitation's harmonics k = 0..H_f (missing ones are zero).
    harmonics : int or "auto"
        H: the mean and harmonics 1..H of the fundamental are balanced. ``"auto"`` chooses H
        per point: from H = 1, H rises in odd steps (3, 5, ...) at every point whose first
        harmonic of the first performance output still changes from H - 2 to H by
        ``options.harmonic_tolerance`` or more (relative), up to ``options.max_harmonics``;
        each point keeps the first H below the tolerance (the solution's ``point_harmonics``, the
        change in its ``truncation``). Only the unconverged points are
        solved again. A point whose balance does not converge at a higher H keeps its last
        converged H (its ``truncation`` the change that H had, NaN at H = 1), and a point
        still changing by the tolerance at ``options.max_harmonics`` keeps that H and its
        change: one :class:`~mountctl.warnings.HarmonicTruncationWarning` names both kinds
        of point, and the rest of the grid is returned.
    options : HBOptions, optional
    labels : array_like (n_a,), optional
        Amplitudes (m) named in error messages.
    describe : callable, optional
        ``describe(i_amplitude, i_freq) -> str`` names a point in error messages instead.
    linear : LurePlant, optional
        The causal state space of the same channels (by name, in order) for the orbits'
        Floquet multipliers: default ``plant`` itself when it is a
        :class:`~mountctl.nonlinear.lure.LurePlant`; a frequency-domain plant without one
        gives ``floquet_multipliers=None``.

    Returns
    -------
    PeriodicSolution
        Harmonics of channel outputs, inputs and performance outputs at every point, with
        the residual and the options used.

    Raises
    ------
    ConvergenceError
        If a point does not converge (a RuntimeError, and a ValueError as before): the message
        names the frequency, the amplitude label and the residual (under ``"auto"``: at H = 1).

    Examples
    --------
    A mass on a spring with a light linear damper c_1 and a quadratic damper c |v| v, forced
    at 1 N at the undamped resonance; the one-term balance gives the amplitude X with
    (c_1 + c_e) X omega = 1, c_e = 8 c X omega / (3 pi):

    >>> import math
    >>> import numpy as np
    >>> import control as ct
    >>> from mountctl.nonlinear import Channel, LurePlant
    >>> k, m, c1, c = 1.0e4, 1.0, 2.0, 50.0  # N/m, kg, N s/m, N s^2/m^2
    >>> sys = ct.ss([[0, 1], [-k / m, -c1 / m]], [[0, 0], [1 / m, -1 / m]], [[1, 0], [0, 1]], 0,
    ...             inputs=["f", "f_damp"], outputs=["x", "v"])
    >>> damper = Channel("f_damp", "v", lambda v: c * abs(v) * v, 0.0, True)
    >>> plant = LurePlant(sys, excitation={"f": 0}, channels=[damper], outputs=["x"])
    >>> f0 = math.sqrt(k / m) / (2 * math.pi)
    >>> sol = solve_periodic(plant, [f0], np.array([[[0.0, 1.0]]]), harmonics=1)
    >>> x = abs(sol.z[0, 0, 1, 0])
    >>> w = 2 * math.pi * f0
    >>> bool(np.isclose((c1 + 8 * c * x * w / (3 * math.pi)) * x * w, 1.0, rtol=1e-6))
    True
    """
    opts = hb_options(options)
    if isinstance(harmonics, str) and harmonics == "auto":
        return _solve_auto(plant, freq, forcing, opts, labels, describe, linear)
    return _solve_fixed(plant, freq, forcing, harmonics, opts, labels, describe, linear)


def _solve_fixed(plant, freq, forcing, harmonics, opts, labels, describe, linear, check=True):
    """:func:`solve_periodic` at one H; with ``check=False`` an unconverged point is left to
    the caller (its residual above the threshold of :func:`_check_converged`)."""
    h = harmonics_count(harmonics)
    f = frequency_grid(freq)
    if np.any(f <= 0):
        raise ValueError(f"freq must be positive for a periodic solve, got {f[f <= 0][0]!r} Hz")
    w_in = np.asarray(forcing, dtype=complex)
    n_a, n_f = w_in.shape[:2]
    w = np.zeros((n_a, n_f, h + 1), complex)
    kk = min(h + 1, w_in.shape[2])
    w[..., :kk] = w_in[..., :kk]
    nc, nz = plant.n_channels, len(plant.outputs)
    if h == 1 and nc == 1 and not np.any(w[..., 0]):
        # the one-term balance (eq. 7): the first harmonic alone (no mean is forced)
        g_yw, g_yu, g_zw, g_zu = plant.gains(2 * math.pi * f)
        with np.errstate(over="ignore", invalid="ignore", divide="ignore"):  # named below
            y1, gain, resid = _solve_one_term(
                plant.channels[0], g_yu[None, :, 0, 0], g_yw[None, :, 0] * w[..., 1], opts.tol,
                opts.max_iter,
            )  # fmt: skip
        if check:
            _check_converged(resid, opts, f, h, labels, describe)
        y = np.zeros((n_a, n_f, 2, 1), complex)
        y[..., 1, 0] = y1
        u = y * gain[..., None, None]
        z = np.zeros((n_a, n_f, 2, nz), complex)
        z[..., 1, :] = g_zw[None] * w[..., 1, None] + g_zu[None, :, :, 0] * u[..., 1, :]
        return PeriodicSolution(
            freq=f, y=y, u=u, z=z, harmonics=h, samples=opts.n_samples(h), residual=resid,
            equivalent_gain=gain, options=opts,
            floquet_multipliers=_multipliers(plant, linear, y, f, opts),
            point_harmonics=np.full((n_a, n_f), h),
        )  # fmt: skip
    omega = 2 * math.pi * f[:, None] * np.arange(h + 1)[None, :]
    g_yw, g_yu, g_zw, g_zu = plant.gains(omega.ravel())
    g_yw = g_yw.reshape(n_f, h + 1, nc)
    g_yu = g_yu.reshape(n_f, h + 1, nc, nc)
    g_zw = g_zw.reshape(n_f, h + 1, nz)
    g_zu = g_zu.reshape(n_f, h + 1, nz, nc)
    r = g_yw[None] * w[..., None]  # (n_a, n_f, h+1, nc)
    n_samp = opts.n_samples(h)
    # a point that overflows on its way is reported below by its residual, named
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        if nc == 0:
            y = np.zeros((n_a, n_f, h + 1, 0), complex)
            u = y.copy()
            resid = np.zeros((n_a, n_f))
        else:
            symmetric = (
                opts.symmetry
                and h > 1
                and all(c.odd for c in plant.channels)
                and not np.any(w[..., 0::2])
            )
            ks = tuple(range(1, h + 1, 2)) if symmetric else tuple(range(h + 1))
            y, resid, u = _solve_aft(plant, r, g_yu, ks, n_samp, opts)
            if u is None:
                u = _law_harmonics(plant.channels, y, n_samp)
    if check:
        _check_converged(resid, opts, f, h, labels, describe)
    z = g_zw[None] * w[..., None] + np.einsum("fkzc,afkc->afkz", g_zu, u)
    return PeriodicSolution(
        freq=f, y=y, u=u, z=z, harmonics=h, samples=n_samp, residual=resid, options=opts,
        floquet_multipliers=_multipliers(plant, linear, y, f, opts),
        point_harmonics=np.full((n_a, n_f), h),
    )  # fmt: skip


def _solve_auto(plant, freq, forcing, opts, labels, describe, linear) -> PeriodicSolution:
    """``harmonics="auto"`` (see :func:`solve_periodic`): H raised per point."""
    f = frequency_grid(freq)
    w_in = np.asarray(forcing, dtype=complex)
    n_a, n_f = w_in.shape[:2]
    quiet = dataclasses.replace(opts, stability=False)  # the multipliers once, at the end
    first = solve_periodic(plant, f, w_in, 1, quiet, labels=labels, describe=describe)
    cap, tol = opts.max_harmonics, opts.harmonic_tolerance
    nc, nz = plant.n_channels, first.z.shape[-1]
    y = np.zeros((n_a, n_f, cap + 1, nc), complex)
    u, z = np.zeros_like(y), np.zeros((n_a, n_f, cap + 1, nz), complex)
    y[..., :2, :], u[..., :2, :], z[..., :2, :] = first.y, first.u, first.z
    resid, h_used = first.residual.copy(), np.ones((n_a, n_f), int)
    trunc = np.full((n_a, n_f), np.nan)  # no estimate at H = 1
    ia, jf = (i.ravel() for i in np.indices((n_a, n_f)))
    prev = first.z[ia, jf, 1, 0]
    stuck = []  # (amplitude index, frequency index, the H that did not converge)
    for h in range(3, cap + 1, 2):
        sub = _solve_fixed(plant, f[jf], w_in[ia, jf][None], h, quiet, None, None, None,
                           check=False)  # fmt: skip
        ok = _converged(sub.residual[0], quiet)
        z1 = sub.z[0, :, 1, 0]
        scale = np.abs(z1)
        change = np.abs(z1 - prev) / np.where(scale > 0, scale, 1.0)
        i, j = ia[ok], jf[ok]
        y[i, j, : h + 1], u[i, j, : h + 1], z[i, j, : h + 1] = (
            sub.y[0, ok], sub.u[0, ok], sub.z[0, ok],
        )  # fmt: skip
        resid[i, j], h_used[i, j], trunc[i, j] = sub.residual[0, ok], h, change[ok]
        stuck += [(a, b, h) for a, b in zip(ia[~ok], jf[~ok], strict=True)]
        going = ok & ~(change < tol)
        ia, jf, prev = ia[going], jf[going], z1[going]
        if ia.size == 0:
            break
    _warn_truncation(f, labels, describe, stuck, list(zip(ia, jf, strict=True)), trunc, tol, cap)
    top = int(h_used.max())
    y, u, z = y[..., : top + 1, :], u[..., : top + 1, :], z[..., : top + 1, :]
    return PeriodicSolution(
        freq=f, y=y, u=u, z=z, harmonics=top, samples=opts.n_samples(top), residual=resid,
        options=opts, floquet_multipliers=_multipliers(plant, linear, y, f, opts),
        point_harmonics=h_used, truncation=trunc,
    )  # fmt: skip


def _warn_truncation(f, labels, describe, stuck, unsettled, trunc, tol, cap) -> None:
    """One :class:`~mountctl.warnings.HarmonicTruncationWarning` naming the points whose H
    could not be raised (the balance did not converge) and those still changing at the cap."""
    parts = []
    if stuck:
        named = [f"{_where(f, labels, describe, a, b)} (kept H = {h - 2})" for a, b, h in stuck]
        parts.append(
            f"the balance did not converge at a higher H at {len(stuck)} point(s): "
            + _listed(named)
        )
    if unsettled:
        named = [f"{_where(f, labels, describe, a, b)} (change {trunc[a, b]:.3g})"
                 for a, b in unsettled]  # fmt: skip
        parts.append(
            f"the first harmonic still changes by harmonic_tolerance = {tol:g} or more at "
            f"H = {cap} (max_harmonics) at {len(unsettled)} point(s): " + _listed(named)
        )
    if parts:
        warnings.warn(
            "harmonic balance (harmonics='auto'): " + "; ".join(parts)
            + " (their truncation field holds the last change, NaN where none)",
            HarmonicTruncationWarning, stacklevel=4,
        )  # fmt: skip


def _multipliers(plant, linear, y, f, opts):
    """Floquet multipliers (n_a, n_f, n_x) of the orbits, or None without a state space."""
    lin = linear if linear is not None else plant
    if not opts.stability or not hasattr(lin, "channel_matrices") or plant.n_channels == 0:
        return None
    names = [(c.input, c.output) for c in plant.channels]
    if [(c.input, c.output) for c in lin.channels] != names:
        raise ValueError(f"the linear part's channels differ from the plant's {names}")
    n_a, n_f = y.shape[:2]
    half = all(c.odd for c in plant.channels) and not np.any(y[..., 0::2, :])
    mu = floquet_multipliers(
        lin.channel_matrices, plant.channels, y.reshape(n_a * n_f, *y.shape[2:]), f,
        np.tile(np.arange(n_f), n_a), opts.floquet_samples, half_wave=bool(half),
    )  # fmt: skip
    return mu.reshape(n_a, n_f, -1)


def _max_multiplier(mu):
    """Largest multiplier modulus over the last axis (None stays None)."""
    if mu is None:
        return None
    return np.abs(mu[..., 0]) if mu.shape[-1] else np.zeros(mu.shape[:-1])


def _stable(mu):
    """Every multiplier inside the unit circle (None stays None)."""
    top = _max_multiplier(mu)
    return None if top is None else top <= 1 + STABILITY_MARGIN


def _converged(resid, opts) -> np.ndarray:
    """Where a balance's relative residual is at most ``max(1e3 tol, 1e-8)``: converged."""
    return resid <= max(opts.tol * 1e3, 1e-8)


def _check_converged(resid, opts, f, h, labels, describe):
    """Raise naming the first point that has not :func:`_converged`."""
    bad = ~_converged(resid, opts)
    if np.any(bad):
        ia, jf = np.argwhere(bad)[0]
        raise ConvergenceError(
            f"harmonic balance did not converge at {_where(f, labels, describe, ia, jf)} "
            f"(harmonics={h}): relative residual {resid[ia, jf]:.3g}"
        )


def _where(f, labels, describe, ia, jf) -> str:
    """A point named for an error message: ``describe(ia, jf)``, or its frequency and
    amplitude label."""
    if describe is not None:
        return describe(ia, jf)
    where = f"{float(f[jf]):g} Hz"
    if labels is not None:
        where += f", amplitude {float(np.asarray(labels)[ia]):g} m"
    return where
