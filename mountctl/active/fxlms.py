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
            f"sample rate {sample_rate:g} Hz is below twice the order-{orders[j]:g} frequency "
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
    p, s = paths.at(freq, sampled=sampled)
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
    step_size_bound : ndarray (n, n_o)
        ``mu_max = 2 Re(c) / |c|^2`` (0 where Re(c) <= 0, to round-off: no step converges).
    spectral_radius : ndarray (n, n_o)
        ``|1 - mu c|`` at the options' step size.
    converges : ndarray of bool (n, n_o)
        spectral_radius < 1.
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
    step_size_bound: np.ndarray
    spectral_radius: np.ndarray
    converges: np.ndarray
    optimal: np.ndarray
    steady_filter: np.ndarray
    residual_ratio: np.ndarray


def _weights(options, s_hat):
    return 1.0 / (options.regularisation + np.abs(s_hat) ** 2) if options.normalised else 1.0


def fxlms_analysis(
    paths: ControlPaths, rpm, options: FxLMSOptions | None = None, *, sampled: bool = True
) -> FxLMSAnalysis:
    """The averaged update of the filtered-x LMS at each speed and order (module equations).

    Parameters
    ----------
    paths : ControlPaths
    rpm : array_like
        Crank speeds, rev/min.
    options : FxLMSOptions, optional
    sampled : bool
        Analyse the digital loop (zero-order-hold paths) or the continuous one.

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
    >>> float(a.step_size_bound[0, 0]), bool(a.converges[0, 0])
    (0.0, False)
    """
    opts = options or FxLMSOptions()
    r = np.atleast_1d(np.asarray(rpm, dtype=float))
    f = order_frequencies(r, opts.orders, paths.sample_rate if sampled else None)
    p, s = paths.at(f.ravel(), sampled=sampled)
    p, s = p.reshape(f.shape), s.reshape(f.shape)
    s_hat = opts.estimate_error * s
    nu = _weights(opts, s_hat)
    c = opts.leakage + 0.5 * nu * np.conj(s_hat) * s
    # Re(c) at round-off (a 90 deg phase error exactly) converges for no step either
    bound = np.where(c.real > 1e-12 * np.abs(c), 2 * c.real / np.abs(c) ** 2, 0.0)
    rho = np.abs(1 - opts.step_size * c)
    w_inf = -(0.5 * nu * np.conj(s_hat) * p) / c
    return FxLMSAnalysis(
        r, f, opts, s, s_hat, np.degrees(np.angle(s_hat / s)), c, bound, rho, rho < 1,
        -p / s, w_inf, opts.leakage / c,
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
        The run stopped early because the filter diverged (a warning was given).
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
        :class:`~mountctl.active.results.FilterDivergenceWarning`.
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
        rail = act.max_current if act.current_driven else act.max_voltage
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
        if not math.isfinite(ek) or np.abs(w).max() > limit:
            diverged = True
            j = int(np.argmax(np.abs(w)))
            warnings.warn(
                f"the filtered-x LMS diverged at {t[k]:.4g} s: order {orders[j]:g} "
                f"({ana.freq[0, j]:g} Hz), filter weight |W| = {abs(w[j]):.3g} > "
                f"{limit:.3g}; phase error of the secondary-path estimate "
                f"{ana.phase_error[0, j]:.1f} deg, step size {opts.step_size:g} "
                f"(bound {ana.step_size_bound[0, j]:.3g})",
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
