r"""Filtered-x LMS at engine orders: the averaged update, its bound and its steady state.

At each engine order n the reference is the order's cosine and sine at the crank angle theta,
x = (cos n theta, sin n theta); the filter's two weights (a, b) drive y = a cos + b sin =
Re(W e^{i n theta}) with the complex weight W = a - i b. The filtered reference is the
reference through the secondary-path estimate, r = (Re(S_hat z), Im(S_hat z)), z =
e^{i n theta}, and the update with leakage gamma is w <- (1 - mu gamma) w - mu nu e r, i.e.

.. math::

    W \leftarrow (1 - \mu\gamma) W - \mu \nu\, e\, \overline{\hat S z},\qquad
    \nu = 1 \;\text{(LMS)}\;\text{or}\; \nu = 1 / (\epsilon + |\hat S|^2)\;\text{(normalised:
    }\; r^T r = |\hat S|^2).

Averaged over a period of the order (slow adaptation), with the error phasor E = D + S W
(D = P F, the disturbance at the error), the update is W <- (1 - mu c) W - mu (nu/2)
conj(S_hat) D with

.. math::

    c = \gamma + \tfrac{\nu}{2}\,\overline{\hat S}\,S,

so the filter converges iff ``|1 - mu c| < 1``, i.e. ``mu < 2 Re(c) / |c|^2``: with no leakage the
estimate's phase error angle(S_hat / S) must lie within +-90 deg. It converges to
W_inf = -(nu/2) conj(S_hat) D / c: the optimal W = -P F / S without leakage, and leaves the
residual E_inf = gamma D / c.

The averaging assumes the filter adapts slowly against the plant's own dynamics: on the
engine and its mount (bounce modes near 8-13 Hz, decaying over a few tenths of a second) a
normalised step of 0.02 per sample at 4 kHz already leaves a wandering residual at 50 Hz
although the averaged bound is 4; steps of 0.01 and below converge as the averaged update
predicts.
"""

from __future__ import annotations

import fractions
import math
import numbers
import warnings
from dataclasses import dataclass

import control as ct
import numpy as np

from .paths import ControlPaths
from .results import ActuatorLimitWarning, FilterDivergenceWarning, LimitEvents, limit_events

__all__ = [
    "FxLMSAnalysis",
    "FxLMSOptions",
    "FxLMSRun",
    "fxlms_analysis",
    "fxlms_loop_radius",
    "optimal_filter",
    "order_frequencies",
    "simulate_fxlms",
]


def _real(name, value, low=None, strict=True):
    if isinstance(value, bool) or not isinstance(value, numbers.Real) or not math.isfinite(value):
        raise ValueError(f"{name} must be a finite number, got {value!r}")
    if low is not None and (value <= low if strict else value < low):
        raise ValueError(f"{name} must be {'>' if strict else '>='} {low}, got {value!r}")
    return float(value)


@dataclass(frozen=True)
class FxLMSOptions:
    """Options of the filtered-x LMS controller.

    Attributes
    ----------
    orders : tuple of float
        Engine orders controlled (per crank revolution; 2 is the in-line four's second order).
    step_size : float
        mu: V^2/N^2 per update for LMS on a voltage drive and a force error; dimensionless
        (per update) when ``normalised``.
    normalised : bool
        Normalise the step by the filtered reference's power ``epsilon + |S_hat|^2``.
    leakage : float
        gamma, per update (>= 0): trades residual for robustness.
    regularisation : float
        epsilon of the normalisation, N^2/V^2.
    estimate_gain, estimate_phase : float
        The secondary-path estimate S_hat = g e^{i phi} S: its gain error g (> 0) and phase
        error phi (deg).
    """

    orders: tuple = (2.0,)
    step_size: float = 1e-3
    normalised: bool = False
    leakage: float = 0.0
    regularisation: float = 1e-9
    estimate_gain: float = 1.0
    estimate_phase: float = 0.0

    def __post_init__(self):
        orders = tuple(np.atleast_1d(np.asarray(self.orders, dtype=float)).tolist())
        if not orders or any(not (math.isfinite(o) and o > 0) for o in orders):
            raise ValueError(f"orders must be positive engine orders, got {self.orders!r}")
        object.__setattr__(self, "orders", orders)
        _real("step_size", self.step_size, 0.0)
        _real("leakage", self.leakage, 0.0, strict=False)
        _real("regularisation", self.regularisation, 0.0, strict=False)
        _real("estimate_gain", self.estimate_gain, 0.0)
        _real("estimate_phase", self.estimate_phase)
        if not isinstance(self.normalised, bool):
            raise ValueError(f"normalised must be a bool, got {self.normalised!r}")

    @property
    def estimate_error(self) -> complex:
        """S_hat / S = g e^{i phi}."""
        return self.estimate_gain * complex(np.exp(1j * math.radians(self.estimate_phase)))


def order_frequencies(rpm, orders, sample_rate: float | None = None) -> np.ndarray:
    """Frequencies of engine orders, Hz: n rpm / 60, shape (n_rpm, n_orders).

    Parameters
    ----------
    rpm : array_like
        Crank speed, rev/min.
    orders : sequence of float
        Engine orders.
    sample_rate : float, optional
        Controller sample rate, Hz: an order at or above its Nyquist frequency
        (sample_rate / 2) raises, naming the order and the speed.

    Returns
    -------
    ndarray

    Examples
    --------
    >>> order_frequencies([3000.0], [2, 4]).tolist()
    [[100.0, 200.0]]
    """
    r = np.atleast_1d(np.asarray(rpm, dtype=float))
    if not np.all(np.isfinite(r)) or np.any(r <= 0):
        raise ValueError(f"rpm must be finite and > 0, got {r[~(np.isfinite(r) & (r > 0))][0]!r}")
    f = r[:, None] * np.asarray(orders, dtype=float)[None] / 60.0
    if sample_rate is not None and np.any(f >= sample_rate / 2):
        i, j = np.argwhere(f >= sample_rate / 2)[0]
        raise ValueError(
            f"sample rate {sample_rate:g} Hz is not above twice the order-{orders[j]:g} frequency "
            f"{f[i, j]:g} Hz at {r[i]:g} rpm (Nyquist {sample_rate / 2:g} Hz)"
        )
    return f


def optimal_filter(paths: ControlPaths, freq, *, sampled: bool = True) -> np.ndarray:
    """The optimal feedforward W = -P / S at frequencies ``freq`` (Hz), V per N of force.

    Parameters
    ----------
    paths : ControlPaths
    freq : array_like
        Hz.
    sampled : bool
        Use the zero-order-hold paths (the digital loop) or the continuous ones.

    Returns
    -------
    ndarray, complex
        The drive phasor per unit engine-force phasor that cancels the error.

    Examples
    --------
    >>> from mountctl.mount.presets import yim2002_mount
    >>> from mountctl.active.paths import control_paths
    >>> from mountctl.active.presets import assumed_voice_coil
    >>> paths = control_paths(75.0, yim2002_mount(), assumed_voice_coil())
    >>> p, s = paths.at([100.0])
    >>> bool(abs(p[0] + s[0] * optimal_filter(paths, [100.0])[0]) < 1e-12)
    True
    """
    f = np.atleast_1d(np.asarray(freq, dtype=float))
    if sampled and np.any(f >= paths.sample_rate / 2):
        bad = f[f >= paths.sample_rate / 2][0]
        raise ValueError(
            f"freq {bad:g} Hz is at or above the Nyquist frequency {paths.sample_rate / 2:g} Hz "
            f"of the {paths.sample_rate:g} Hz controller (sampled=True)"
        )
    p, s = paths.at(f, sampled=sampled)
    return -p / s


@dataclass(frozen=True, eq=False)
class FxLMSAnalysis:
    """The averaged filtered-x LMS update at each speed and order.

    Attributes
    ----------
    rpm : ndarray (n,)
        rev/min.
    freq : ndarray (n, n_o)
        Order frequencies, Hz.
    options : FxLMSOptions
    secondary, estimate : ndarray (n, n_o), complex
        S and S_hat at the order frequencies (N/V).
    phase_error : ndarray (n, n_o)
        angle(S_hat / S), deg: the filter can converge only within +-90 deg (no leakage).
    rate : ndarray (n, n_o), complex
        c of the averaged update W <- (1 - mu c) W + ... (per update).
    averaged_step_bound : ndarray (n, n_o)
        The averaged update's bound ``2 Re(c) / |c|^2`` (0 where Re(c) <= 0, to round-off):
        it ignores the secondary path's dynamics within a period and over-predicts.
    averaged_radius : ndarray (n, n_o)
        ``|1 - mu c|`` at the options' step size (per update, averaged).
    exact_step_bound : ndarray (n, n_o)
        The largest step below which the exact per-sample loop (the discrete secondary path's
        states and the two weights, :func:`fxlms_loop_radius`) is stable (0: none is).
    exact_radius : ndarray (n, n_o)
        The exact loop's spectral radius per sample at the options' step size.
    converges : ndarray of bool (n, n_o)
        ``exact_radius < 1``.
    optimal, steady_filter : ndarray (n, n_o), complex
        W = -P/S and the converged W_inf, V per N of engine force.
    residual_ratio : ndarray (n, n_o), complex
        E_inf / D = gamma / c: the residual error per uncontrolled error at the order.
    """

    rpm: np.ndarray
    freq: np.ndarray
    options: FxLMSOptions
    secondary: np.ndarray
    estimate: np.ndarray
    phase_error: np.ndarray
    rate: np.ndarray
    averaged_step_bound: np.ndarray
    averaged_radius: np.ndarray
    exact_step_bound: np.ndarray
    exact_radius: np.ndarray
    converges: np.ndarray
    optimal: np.ndarray
    steady_filter: np.ndarray
    residual_ratio: np.ndarray


def _weights(options, s_hat):
    return 1.0 / (options.regularisation + np.abs(s_hat) ** 2) if options.normalised else 1.0


_MAX_PERIOD = 1000  # samples: the longest order period analysed exactly


def _loop_radius(sec, ratio, h, keep):
    """Spectral radius per sample of the exact loop, batched over the gains h = mu nu conj(S_hat)
    (complex, shape (m,)) and keep = 1 - mu gamma (shape (m,)).

    ``sec`` holds the discrete secondary path's (A, B, C, D); ``ratio`` = f / f_s, replaced by
    the nearest q / P with P <= _MAX_PERIOD (a relative frequency change below 1 / (q
    _MAX_PERIOD)).
    """
    a, b, c, d = sec
    n = a.shape[0]
    h, keep = np.atleast_1d(h), np.atleast_1d(keep)
    frac = fractions.Fraction(ratio).limit_denominator(_MAX_PERIOD)
    period, ratio = frac.denominator, float(frac)
    phi = np.broadcast_to(np.eye(n + 2), (h.size, n + 2, n + 2)).copy()
    m = np.zeros((h.size, n + 2, n + 2))
    m[:, :n, :n] = a
    for k in range(period):
        z = np.exp(2j * math.pi * ratio * k)
        q = h * np.conj(z)  # W <- keep W - q e, W = a - i b
        ce = np.concatenate([c[0], [d[0, 0] * z.real, d[0, 0] * z.imag]])
        m[:, :n, n], m[:, :n, n + 1] = b[:, 0] * z.real, b[:, 0] * z.imag
        m[:, n, :] = -q.real[:, None] * ce
        m[:, n + 1, :] = q.imag[:, None] * ce
        m[:, n, n] += keep
        m[:, n + 1, n + 1] += keep
        phi = m @ phi
    return np.abs(np.linalg.eigvals(phi)).max(axis=1) ** (1.0 / period)


def _exact_bound(sec, ratio, nu_s, leakage, c_avg):
    """The first step mu where the exact loop's radius reaches 1 (0: below the grid's first)."""
    grid = np.geomspace(1e-6, 1.0, 61) * 4.0 / abs(c_avg)
    rho = _loop_radius(sec, ratio, grid * nu_s, 1.0 - grid * leakage)
    out = np.flatnonzero(rho >= 1.0)
    if out.size == 0:
        return float(grid[-1])
    if out[0] == 0:
        return 0.0
    lo, hi = grid[out[0] - 1], grid[out[0]]
    for _ in range(3):  # 16 points a round: the bound to 1e-4 of its value
        mid = np.geomspace(lo, hi, 18)[1:-1]
        inside = _loop_radius(sec, ratio, mid * nu_s, 1.0 - mid * leakage) < 1.0
        first = int(np.argmin(inside)) if not inside.all() else mid.size
        lo = mid[first - 1] if first > 0 else lo
        hi = mid[first] if first < mid.size else hi
    return float(lo)


def fxlms_loop_radius(paths: ControlPaths, freq: float, options: FxLMSOptions) -> float:
    r"""Spectral radius per sample of the exact filtered-x LMS loop at one order frequency.

    The loop's state is the discrete (ZOH) secondary path's state x and the two weights
    (a, b), W = a - i b; with z_k = e^{i 2 pi f k / f_s},

    .. math::

        x_{k+1} = A x_k + B\,\operatorname{Re}(W_k z_k),\quad
        e_k = C x_k + D\,\operatorname{Re}(W_k z_k),\quad
        W_{k+1} = (1 - \mu\gamma) W_k - \mu\nu\, e_k\, \overline{\hat S z_k},

    a linear periodic system (the disturbance only adds a forcing). Over the order's period of
    P whole samples (f / f_s = q / P) the radius is that of the monodromy matrix,
    ``rho(Phi_P)^(1/P)``. A frequency whose period is not a whole number of samples is
    replaced by the nearest q / P with P <= 1000 (a relative change below 1 / (1000 q);
    brute-force runs at 3000 and 3000.0003 rpm cross the bound at the same step). The loop in
    the reference's rotating frame with the double-frequency term of the update averaged is
    not exact: it puts the bound at 100 Hz 17 % low.

    Parameters
    ----------
    paths : ControlPaths
    freq : float
        Order frequency, Hz (below the Nyquist frequency ``paths.sample_rate / 2``).
    options : FxLMSOptions

    Returns
    -------
    float
        < 1: the filter converges (each order alone).

    Examples
    --------
    >>> from mountctl.mount.presets import yim2002_mount
    >>> from mountctl.active.paths import control_paths
    >>> from mountctl.active.presets import assumed_voice_coil
    >>> paths = control_paths(75.0, yim2002_mount(), assumed_voice_coil())
    >>> opts = FxLMSOptions(step_size=0.01, normalised=True)
    >>> bool(fxlms_loop_radius(paths, 100.0, opts) < 1.0)
    True
    """
    f = _real("freq", freq, 0.0)
    order_frequencies([60.0 * f], [1.0], paths.sample_rate)
    _, s = paths.at([f])
    s_hat = options.estimate_error * s[0]
    nu = _weights(options, s_hat)
    return float(
        _loop_radius(
            _discrete(paths), f / paths.sample_rate,
            options.step_size * nu * np.conj(s_hat), 1.0 - options.step_size * options.leakage,
        )[0]
    )  # fmt: skip


def _discrete(paths):
    sec = paths.secondary_d
    return tuple(np.asarray(m, dtype=float) for m in (sec.A, sec.B, sec.C, sec.D))


def fxlms_analysis(
    paths: ControlPaths, rpm, options: FxLMSOptions | None = None, *, sampled: bool = True
) -> FxLMSAnalysis:
    """The filtered-x LMS at each speed and order: the averaged update and the exact loop.

    The averaged update (module equations) gives the rate c, the steady filter and the
    averaged bound ``2 Re(c) / |c|^2``; it treats the secondary path as its gain at the order
    and over-predicts the bound (4 for the normalised filter at 100 Hz, where the exact loop
    is unstable above about 0.044). The exact per-sample loop (:func:`fxlms_loop_radius`,
    with the secondary path's dynamics and delay) gives ``exact_step_bound``,
    ``exact_radius`` and ``converges``, each order alone.

    Parameters
    ----------
    paths : ControlPaths
    rpm : array_like
        Crank speeds, rev/min.
    options : FxLMSOptions, optional
    sampled : bool
        Average the digital loop (zero-order-hold paths) or the continuous one; the exact
        loop is always the digital one, so the orders must lie below the Nyquist frequency.

    Returns
    -------
    FxLMSAnalysis

    Examples
    --------
    A 100 deg phase error in the estimate: no step size converges.

    >>> from mountctl.mount.presets import yim2002_mount
    >>> from mountctl.active.paths import control_paths
    >>> from mountctl.active.presets import assumed_voice_coil
    >>> paths = control_paths(75.0, yim2002_mount(), assumed_voice_coil())
    >>> a = fxlms_analysis(paths, [3000.0], FxLMSOptions(estimate_phase=100.0))
    >>> float(a.averaged_step_bound[0, 0]), float(a.exact_step_bound[0, 0])
    (0.0, 0.0)
    >>> a = fxlms_analysis(paths, [3000.0], FxLMSOptions(step_size=0.01, normalised=True))
    >>> round(float(a.averaged_step_bound[0, 0]), 3), bool(a.exact_step_bound[0, 0] < 0.05)
    (4.0, True)
    """
    opts = options or FxLMSOptions()
    r = np.atleast_1d(np.asarray(rpm, dtype=float))
    f = order_frequencies(r, opts.orders, paths.sample_rate)
    p, s = paths.at(f.ravel(), sampled=sampled)
    p, s = p.reshape(f.shape), s.reshape(f.shape)
    s_hat = opts.estimate_error * s
    nu = _weights(opts, s_hat)
    c = opts.leakage + 0.5 * nu * np.conj(s_hat) * s
    # Re(c) at round-off (a 90 deg phase error exactly) converges for no step either
    bound = np.where(c.real > 1e-12 * np.abs(c), 2 * c.real / np.abs(c) ** 2, 0.0)
    rho = np.abs(1 - opts.step_size * c)
    w_inf = -(0.5 * nu * np.conj(s_hat) * p) / c
    # the exact loop on the digital path, with the sampled estimate
    _, s_d = paths.at(f.ravel())
    sh_d = (opts.estimate_error * s_d).reshape(f.shape)
    nu_d = np.broadcast_to(_weights(opts, sh_d), f.shape)
    c_d = opts.leakage + 0.5 * nu_d * np.conj(sh_d) * s_d.reshape(f.shape)
    sec = _discrete(paths)
    keep = 1.0 - opts.step_size * opts.leakage
    exact, radius = np.zeros(f.shape), np.zeros(f.shape)
    for i, j in np.ndindex(f.shape):
        ratio, nu_s = f[i, j] / paths.sample_rate, nu_d[i, j] * np.conj(sh_d[i, j])
        radius[i, j] = _loop_radius(sec, ratio, opts.step_size * nu_s, keep)[0]
        exact[i, j] = _exact_bound(sec, ratio, nu_s, opts.leakage, c_d[i, j])
    return FxLMSAnalysis(
        r, f, opts, s, s_hat, np.degrees(np.angle(s_hat / s)), c, bound, rho, exact, radius,
        radius < 1, -p / s, w_inf, opts.leakage / c,
    )  # fmt: skip


@dataclass(frozen=True, eq=False)
class FxLMSRun:
    """A sampled-data run of the filtered-x LMS on the linear discrete loop.

    Attributes
    ----------
    time : ndarray (n,)
        s, at the controller's samples.
    error : ndarray (n,)
        The error signal (N for ``f_mount``).
    drive : ndarray (n,)
        The actuator drive (V or A).
    weights : ndarray (n, n_o), complex
        The filter's W = a - i b per order after each update.
    diverged : bool
        The run stopped early because the filter diverged (a warning was given): the error
        grew past ``error_growth`` times the uncontrolled error, or |W| past ``divergence``
        times the optimal filter.
    options : FxLMSOptions
    events : LimitEvents or None
        Where the drive (the command reaching the rail), the coil current and the stroke
        reach the actuator's limits (None: the paths carry no actuator).
    current, stroke : ndarray (n,) or None
        Coil current (A, voltage-driven) and piston stroke (m) at the samples.
    """

    time: np.ndarray
    error: np.ndarray
    drive: np.ndarray
    weights: np.ndarray
    diverged: bool
    options: FxLMSOptions
    events: LimitEvents | None = None
    current: np.ndarray | None = None
    stroke: np.ndarray | None = None


def simulate_fxlms(
    paths: ControlPaths,
    rpm: float,
    force,
    options: FxLMSOptions | None = None,
    *,
    duration: float = 1.0,
    divergence: float = 1e3,
    error_growth: float = 10.0,
    saturate: bool = True,
    warn: bool = True,
) -> FxLMSRun:
    """Run the filtered-x LMS at constant speed on the linear ZOH-sampled loop.

    The engine force f = sum_n Re(F_n e^{i n theta}) is held between samples (as the
    discretised primary path assumes); the estimate is the options' S_hat at each order.

    Parameters
    ----------
    paths : ControlPaths
    rpm : float
        Crank speed, rev/min.
    force : array_like, complex (n_o,)
        Engine-force phasors F_n per order, N.
    options : FxLMSOptions, optional
    duration : float
        s.
    divergence : float
        The filter is taken to diverge once |W| exceeds ``divergence`` times the optimal
        |W| (or the error is not finite): the run stops with a
        :class:`~mountctl.active.results.FilterDivergenceWarning`. The rail's clip bounds
        the drive, so a filter diverging under saturation is caught by the error instead:
    error_growth : float
        The filter is taken to diverge once |e| exceeds ``error_growth`` times the
        uncontrolled error's amplitude sum_n |P_n F_n| (the run stops with the warning,
        naming the error signal).
    saturate : bool
        Clip the drive at the actuator's ``max_voltage`` (``max_current`` current-driven),
        the amplifier's rail, when the paths carry the actuator.
    warn : bool
        Warn (:class:`~mountctl.active.results.ActuatorLimitWarning`, naming the quantity)
        when the drive, the current or the stroke reaches its limit; the result's ``events``
        hold them either way.

    Returns
    -------
    FxLMSRun

    Examples
    --------
    >>> from mountctl.mount.presets import yim2002_mount
    >>> from mountctl.active.paths import control_paths
    >>> from mountctl.active.presets import assumed_voice_coil
    >>> paths = control_paths(75.0, yim2002_mount(), assumed_voice_coil())
    >>> opts = FxLMSOptions(step_size=0.01, normalised=True)
    >>> run = simulate_fxlms(paths, 3000.0, [10.0], opts, duration=1.0)
    >>> w_opt = 10.0 * optimal_filter(paths, [100.0])[0]  # V, the closed form
    >>> bool(abs(run.weights[-1, 0] - w_opt) < 1e-3 * abs(w_opt))
    True
    """
    opts = options or FxLMSOptions()
    ana = fxlms_analysis(paths, [rpm], opts)
    fphase = np.atleast_1d(np.asarray(force, dtype=complex))
    if fphase.shape != (len(opts.orders),):
        raise ValueError(f"force must hold one phasor per order {opts.orders}, got {force!r}")
    if not np.all(np.isfinite(fphase)):
        raise ValueError(f"force must be finite phasors (N), got {force!r}")
    _real("error_growth", error_growth, 1.0)
    p_d, _ = paths.at(ana.freq[0])
    uncontrolled = float(np.abs(p_d * fphase).sum())  # the error's amplitude, u = 0
    dt = 1.0 / paths.sample_rate
    act = paths.actuator
    watch = [s for s in ("i_act", "x_act") if act is not None and s in paths.plant.output_labels]
    loop = ct.c2d(paths.plant[[paths.error, *watch], ["f_engine", paths.drive]], dt, "zoh")
    a, b, c, d = (np.asarray(m, dtype=float) for m in (loop.A, loop.B, loop.C, loop.D))
    n = round(duration * paths.sample_rate)
    t = np.arange(n) * dt
    orders = np.asarray(opts.orders)
    s_hat = ana.estimate[0]
    mu_nu = opts.step_size * _weights(opts, s_hat)
    keep = 1.0 - opts.step_size * opts.leakage
    limit = divergence * max(float(np.abs(ana.optimal[0] * fphase).max()), 1e-30)
    w = np.zeros(len(orders), complex)
    x = np.zeros(a.shape[0])
    err, drv, wts = np.zeros(n), np.zeros(n), np.zeros((n, len(orders)), complex)
    cmd, seen = np.zeros(n), np.zeros((n, len(watch)))
    rail = math.inf
    if act is not None and saturate:
        rail = act.drive_limit
    omega = 2 * math.pi * rpm / 60.0
    diverged = False
    for k in range(n):
        z = np.exp(1j * orders * omega * t[k])
        fk = float(np.real(fphase @ z))
        cmd[k] = float(np.real(w @ z))
        uk = min(max(cmd[k], -rail), rail)
        y = c @ x + d[:, 0] * fk + d[:, 1] * uk
        ek = y[0]
        x = a @ x + b[:, 0] * fk + b[:, 1] * uk
        w = keep * w - mu_nu * ek * np.conj(s_hat * z)
        err[k], drv[k], wts[k], seen[k] = ek, uk, w, y[1:]
        if (
            not math.isfinite(ek)
            or np.abs(w).max() > limit
            or (abs(ek) > error_growth * uncontrolled)
        ):
            diverged = True
            j = int(np.argmax(np.abs(w)))
            what = (
                f"error {paths.error} |e| = {abs(ek):.3g} > {error_growth:g} x the "
                f"uncontrolled {uncontrolled:.3g}"
                if abs(ek) > error_growth * uncontrolled
                else f"filter weight |W| = {abs(w[j]):.3g} > {limit:.3g}"
            )
            warnings.warn(
                f"the filtered-x LMS diverged at {t[k]:.4g} s: order {orders[j]:g} "
                f"({ana.freq[0, j]:g} Hz), {what}; phase error of the secondary-path "
                f"estimate {ana.phase_error[0, j]:.1f} deg, step size {opts.step_size:g} "
                f"(exact bound {ana.exact_step_bound[0, j]:.3g}, averaged "
                f"{ana.averaged_step_bound[0, j]:.3g})",
                FilterDivergenceWarning,
                stacklevel=2,
            )
            err, drv, wts, t = err[: k + 1], drv[: k + 1], wts[: k + 1], t[: k + 1]
            cmd, seen = cmd[: k + 1], seen[: k + 1]
            break
    if act is None:
        return FxLMSRun(t, err, drv, wts, diverged, opts)
    sig = {"voltage" if not act.current_driven else "current": cmd}
    sig.update(
        {("current" if s == "i_act" else "stroke"): seen[:, i] for i, s in enumerate(watch)}
    )
    lim = {"voltage": act.max_voltage, "current": act.max_current, "stroke": act.max_stroke}
    events = limit_events(t, sig, {q: lim[q] for q in sig})
    if warn and events.any:
        warnings.warn(
            f"simulate_fxlms: the actuator reached its limits: {events.describe()}",
            ActuatorLimitWarning,
            stacklevel=2,
        )
    cur = seen[:, watch.index("i_act")] if "i_act" in watch else (drv if act.current_driven
                                                                   else None)  # fmt: skip
    return FxLMSRun(t, err, drv, wts, diverged, opts, events, cur, seen[:, watch.index("x_act")])
