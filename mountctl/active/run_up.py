r"""An engine run-up with the filtered-x LMS in discrete time against the nonlinear mount.

The engine (eq. 9) on the active mount with the track's nonlinear loss law in the loop
(:func:`mountctl.active.paths.engine_on_active_mount` with ``track="open"``) runs up from
``rpm_start`` to ``rpm_end`` at a constant rate; its second-order shaking force is

.. math::

    F_{en}(t) = s\,\frac{4 M_p R^2}{L}\,\Omega(t)^2 \cos 2\theta(t),\qquad
    \dot\theta = \Omega(t),

with a share s of it on this mount. The controller samples the transmitted force at the
controller rate, updates the filter of :mod:`mountctl.active.fxlms` (the secondary-path
estimate tabulated against frequency from the linear sampled path, with the options' gain and
phase error) and holds its drive, clipped at the amplifier's voltage, until the next sample.
Between samples the plant advances in ``substeps`` steps, each exact for the linear part (a
zero-order hold at the substep) with the track's loss force held over the substep.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

import control as ct
import numpy as np
import scipy.linalg

from ..engine.params import Engine
from ..mount.channels import nonlinear_channels
from ..mount.params import HydraulicMount
from ..mount.rubber import DEFAULT_RUBBER
from .fxlms import FxLMSOptions, order_frequencies
from .params import VoiceCoil
from .paths import control_paths, engine_on_active_mount
from .results import (
    ActuatorLimitWarning,
    FilterDivergenceWarning,
    LimitEvents,
    limit_events,
)

__all__ = ["RunUpOptions", "RunUpResult", "order_amplitude", "run_up", "run_up_loop"]


@dataclass(frozen=True)
class RunUpOptions:
    """Options of a run-up.

    Attributes
    ----------
    rpm_start, rpm_end : float
        Crank speed at the start and the end, rev/min.
    duration : float
        s.
    sample_rate : float
        Controller rate, Hz.
    substeps : int
        Plant steps per controller sample.
    force_share : float
        s: the share of the engine's second-order force on this mount (0, 1].
    saturate : bool
        Clip the drive at the actuator's ``max_voltage`` (the amplifier's rail).
    divergence : float
        The filter is taken to diverge once the commanded drive exceeds this many times the
        actuator's voltage limit.
    error_growth : float
        The filter is taken to diverge once |f_mount| exceeds this many times the
        uncontrolled force's amplitude at the speed, |P| s F_en of the linear sampled primary
        path (the rail's clip bounds the drive, so a filter diverging under saturation shows
        in the error).
    """

    rpm_start: float = 800.0
    rpm_end: float = 6000.0
    duration: float = 10.0
    sample_rate: float = 4000.0
    substeps: int = 2
    force_share: float = 0.2
    saturate: bool = True
    divergence: float = 100.0
    error_growth: float = 10.0

    def __post_init__(self):
        for name in (
            "rpm_start",
            "rpm_end",
            "duration",
            "sample_rate",
            "force_share",
            "divergence",
            "error_growth",
        ):
            v = getattr(self, name)
            if (
                isinstance(v, bool)
                or not isinstance(v, int | float)
                or not math.isfinite(v)
                or (v <= 0)
            ):
                raise ValueError(f"{name} must be a finite number > 0, got {v!r}")
        if self.force_share > 1:
            raise ValueError(f"force_share must be in (0, 1], got {self.force_share!r}")
        if (
            not isinstance(self.substeps, int)
            or isinstance(self.substeps, bool)
            or (self.substeps < 1)
        ):
            raise ValueError(f"substeps must be an integer >= 1, got {self.substeps!r}")

    def rpm(self, t):
        """Crank speed at times t (s), rev/min."""
        return self.rpm_start + (self.rpm_end - self.rpm_start) * np.asarray(t) / self.duration

    def crank_angle(self, t):
        """Crank angle theta at times t (s), rad (theta(0) = 0)."""
        t = np.asarray(t, dtype=float)
        slope = (self.rpm_end - self.rpm_start) / self.duration
        return 2 * math.pi / 60.0 * (self.rpm_start * t + 0.5 * slope * t * t)


@dataclass(frozen=True, eq=False)
class RunUpResult:
    """A run-up: the signals at the controller's samples, and the actuator's limit events.

    Attributes
    ----------
    time, rpm : ndarray (n,)
        s and rev/min.
    force : ndarray (n,)
        Transmitted force f_mount, N.
    engine_force : ndarray (n,)
        The engine's shaking force on the mount, N.
    voltage, current, stroke : ndarray (n,)
        Drive (V, after the clip), coil current (A) and piston stroke (m) at the samples.
    power : ndarray (n,)
        Electrical power into the coil averaged over each sample, W: the held voltage times
        the exact integral of the current over the sample (each substep's ZOH solution), so
        ``sum(power) / sample_rate`` is the energy delivered.
    weights : ndarray (n, n_o), complex
        Filter weights W per order (zeros when uncontrolled).
    events : LimitEvents
        Current, voltage (the command reaching the rail) and stroke.
    diverged : bool
    options : RunUpOptions
    fxlms : FxLMSOptions or None
        None: the actuator switched off.
    """

    time: np.ndarray
    rpm: np.ndarray
    force: np.ndarray
    engine_force: np.ndarray
    voltage: np.ndarray
    current: np.ndarray
    stroke: np.ndarray
    power: np.ndarray
    weights: np.ndarray
    events: LimitEvents
    diverged: bool
    options: RunUpOptions
    fxlms: FxLMSOptions | None


def run_up_loop(mount, actuator, engine, options):
    """The run-up's discrete plant: (Ad, Bd, C, D, output and input indices, track law).

    Parameters
    ----------
    mount : HydraulicMount
    actuator : VoiceCoil
        Voltage-driven.
    engine : Engine
    options : RunUpOptions

    Returns
    -------
    dict
        ``ad, bd`` (the substep's ZOH matrices over the inputs ``f_engine, u_act,
        f_track_mount``), ``c, d`` (outputs ``f_mount, i_act, x_act, v_chamber_mount``),
        ``charge_x, charge_in`` (the coil's charge over a substep, the integral of i_act:
        ``charge_x @ x + charge_in @ inputs``, C) and ``law`` (the track's loss law, N from
        m/s).
    """
    if not isinstance(mount, HydraulicMount) or not isinstance(actuator, VoiceCoil):
        raise ValueError("run_up needs a HydraulicMount and a VoiceCoil")
    if actuator.current_driven:
        raise ValueError("run_up drives the coil's voltage: give a VoiceCoil with inductance")
    plant = engine_on_active_mount(
        engine.mass, mount, actuator, track="open", rubber=DEFAULT_RUBBER
    )
    outs = ["f_mount", "i_act", "x_act", "v_chamber_mount"]
    sub = plant[outs, ["f_engine", "u_act", "f_track_mount"]]
    h = 1.0 / (options.sample_rate * options.substeps)
    disc = ct.c2d(sub, h, "zoh")
    mats = {k: np.asarray(getattr(disc, k.upper()), dtype=float) for k in ("a", "b", "c", "d")}
    if np.any(mats["d"][3] != 0):
        raise ValueError("the chamber velocity must not feed through (an algebraic loop)")
    # the integral of the state over a substep under the hold: expm of [[0, I, 0], [0, A, B]]
    a, b = np.asarray(sub.A, dtype=float), np.asarray(sub.B, dtype=float)
    n, m = b.shape
    big = np.zeros((2 * n + m, 2 * n + m))
    big[:n, n : 2 * n] = np.eye(n)
    big[n : 2 * n, n : 2 * n], big[n : 2 * n, 2 * n :] = a, b
    integral = scipy.linalg.expm(big * h)[:n, n:]
    c_i, d_i = np.asarray(sub.C, dtype=float)[1], np.asarray(sub.D, dtype=float)[1]
    return {
        "charge_x": c_i @ integral[:, :n],
        "charge_in": c_i @ integral[:, n:] + d_i * h,
        "ad": mats["a"],
        "bd": mats["b"],
        "c": mats["c"],
        "d": mats["d"],
        "law": nonlinear_channels(mount)[0].law,
    }


def _estimate_table(mount, actuator, engine, fx, opts):
    """S_hat and P on a frequency grid covering the orders over the run, from the linear
    sampled paths."""
    f = order_frequencies([opts.rpm_start, opts.rpm_end], fx.orders, opts.sample_rate)
    grid = np.linspace(0.9 * f.min(), min(1.1 * f.max(), 0.499 * opts.sample_rate), 400)
    paths = control_paths(engine.mass, mount, actuator, sample_rate=opts.sample_rate)
    p, s = paths.at(grid)
    return grid, fx.estimate_error * s, np.abs(p)


def run_up(
    mount: HydraulicMount,
    actuator: VoiceCoil,
    engine: Engine,
    fxlms: FxLMSOptions | None = None,
    options: RunUpOptions | None = None,
    *,
    warn: bool = True,
) -> RunUpResult:
    """Simulate an engine run-up with the filtered-x LMS against the nonlinear mount.

    Parameters
    ----------
    mount : HydraulicMount
        The passive mount (its track's loss law is in the loop).
    actuator : VoiceCoil
        Voltage-driven actuator.
    engine : Engine
        The engine (its mass on the mount and its crank train).
    fxlms : FxLMSOptions, optional
        The controller; None: the actuator switched off (u = 0).
    options : RunUpOptions, optional
    warn : bool
        Warn (:class:`~mountctl.active.results.ActuatorLimitWarning`) when the actuator
        reaches a limit; the result's ``events`` hold them either way.

    Returns
    -------
    RunUpResult

    Raises
    ------
    ValueError
        If the sample rate is below twice an order's frequency over the run.

    Examples
    --------
    >>> from mountctl.mount.presets import yim2002_mount
    >>> from mountctl.engine.presets import yim2002_engine
    >>> from mountctl.active.presets import assumed_voice_coil
    >>> from mountctl.active.fxlms import FxLMSOptions
    >>> opts = RunUpOptions(rpm_start=2000.0, rpm_end=2400.0, duration=1.0, force_share=0.02)
    >>> parts = yim2002_mount(), assumed_voice_coil(), yim2002_engine()
    >>> on = run_up(*parts, FxLMSOptions(step_size=0.02, normalised=True), opts)
    >>> off = run_up(*parts, None, opts)
    >>> _, f_on = order_amplitude(on, window=0.1)  # N, at the second order
    >>> _, f_off = order_amplitude(off, window=0.1)
    >>> bool(f_on[-1] < 0.05 * f_off[-1])
    True
    """
    opts = options or RunUpOptions()
    if not isinstance(engine, Engine) or engine.mass is None:
        raise ValueError(f"engine must be an Engine with a mass on the mount, got {engine!r}")
    loop = run_up_loop(mount, actuator, engine, opts)
    ad, bd, c, d, law = loop["ad"], loop["bd"], loop["c"], loop["d"], loop["law"]
    b_f, b_u, b_t = bd[:, 0].copy(), bd[:, 1].copy(), bd[:, 2].copy()
    c_v = c[3].copy()
    n = round(opts.duration * opts.sample_rate)
    m = opts.substeps
    h = 1.0 / (opts.sample_rate * m)
    t_sub = np.arange(n * m + 1) * h
    theta = opts.crank_angle(t_sub)
    k_f = 4.0 * engine.reciprocating_mass * engine.crank_radius**2 / engine.rod_length
    omega = 2 * math.pi * opts.rpm(t_sub) / 60.0
    f_eng = opts.force_share * k_f * omega**2 * np.cos(2 * theta)
    theta_k, omega_k = theta[: n * m : m], omega[: n * m : m]
    if fxlms is not None:  # the references, the estimate and the step, at every sample
        grid, s_tab, p_tab = _estimate_table(mount, actuator, engine, fxlms, opts)
        orders = np.asarray(fxlms.orders)
        z_all = np.exp(1j * np.outer(theta_k, orders))
        fo = np.outer(omega_k, orders) / (2 * math.pi)
        s_hat = np.interp(fo, grid, s_tab.real) + 1j * np.interp(fo, grid, s_tab.imag)
        nu = 1.0 / (fxlms.regularisation + np.abs(s_hat) ** 2) if fxlms.normalised else 1.0
        grad = fxlms.step_size * nu * np.conj(s_hat * z_all)  # W -= e grad
        keep = 1.0 - fxlms.step_size * fxlms.leakage
        # the uncontrolled force's amplitude, second order only (the engine's force)
        amp = opts.force_share * k_f * omega_k**2
        uncontrolled = amp * np.interp(2 * omega_k / (2 * math.pi), grid, p_tab)
    else:
        orders = np.zeros(0)
    n_o = orders.size
    v_max = actuator.max_voltage
    x = np.zeros(ad.shape[0])
    w = np.zeros(n_o, complex)
    out = np.zeros((n, 4))
    volts, cmd, energy = np.zeros(n), np.zeros(n), np.zeros(n)
    q_x, q_in = loop["charge_x"], loop["charge_in"]
    wts = np.zeros((n, n_o), complex)
    diverged = False
    d_f, d_u, d_t = d[:, 0], d[:, 1], d[:, 2]
    for k in range(n):
        j0 = k * m
        u_cmd = float((w @ z_all[k]).real) if n_o else 0.0
        u = min(max(u_cmd, -v_max), v_max) if opts.saturate else u_cmd
        ft = float(law(c_v @ x))
        y = c @ x + d_f * f_eng[j0] + d_u * u + d_t * ft
        out[k], volts[k], cmd[k] = y, u, u_cmd
        for j in range(j0, j0 + m):
            if j > j0:
                ft = float(law(c_v @ x))
            energy[k] += u * (q_x @ x + q_in[0] * f_eng[j] + q_in[1] * u + q_in[2] * ft)
            x = ad @ x + b_f * f_eng[j] + b_u * u + b_t * ft
        if n_o:
            w = keep * w - y[0] * grad[k]
            wts[k] = w
            grown = abs(y[0]) > opts.error_growth * uncontrolled[k]
            if not math.isfinite(y[0]) or abs(u_cmd) > opts.divergence * v_max or grown:
                diverged = True
                what = (
                    f"transmitted force f_mount |e| = {abs(y[0]):.3g} N > "
                    f"{opts.error_growth:g} x the uncontrolled {uncontrolled[k]:.3g} N"
                    if grown
                    else f"commanded drive {u_cmd:.3g} V > {opts.divergence:g} x the "
                    f"{v_max:g} V limit"
                )
                warnings.warn(
                    f"the filtered-x LMS diverged at {k / opts.sample_rate:.4g} s "
                    f"({opts.rpm(k / opts.sample_rate):.0f} rpm): {what}; phase "
                    f"error of the secondary-path estimate {fxlms.estimate_phase:g} deg, "
                    f"step size {fxlms.step_size:g}",
                    FilterDivergenceWarning,
                    stacklevel=2,
                )
                n = k + 1
                out, volts, cmd, wts, energy = out[:n], volts[:n], cmd[:n], wts[:n], energy[:n]
                break
    t = np.arange(n) / opts.sample_rate
    events = limit_events(
        t,
        {"current": out[:, 1], "voltage": cmd, "stroke": out[:, 2]},
        {"current": actuator.max_current, "voltage": v_max, "stroke": actuator.max_stroke},
    )
    if warn and events.any:
        warnings.warn(
            f"the actuator reached its limits: {events.describe()}",
            ActuatorLimitWarning,
            stacklevel=2,
        )
    return RunUpResult(
        t,
        opts.rpm(t),
        out[:, 0],
        f_eng[: n * m : m],
        volts,
        out[:, 1],
        out[:, 2],
        energy * opts.sample_rate,
        wts,
        events,
        diverged,
        opts,
        fxlms,
    )


def order_amplitude(result: RunUpResult, order: float = 2.0, window: float = 0.05):
    """The transmitted force's amplitude at an engine order, tracked over windows.

    Each window's amplitude is |2 mean(f e^{-i n theta})|, the order's phasor.

    Parameters
    ----------
    result : RunUpResult
    order : float
        Engine order.
    window : float
        Window length, s.

    Returns
    -------
    rpm, amplitude : ndarray
        Mean speed (rev/min) and amplitude (N) per window.
    """
    fs = result.options.sample_rate
    nw = max(int(window * fs), 1)
    k = (result.time.size // nw) * nw
    theta = result.options.crank_angle(result.time[:k])
    ph = (result.force[:k] * np.exp(-1j * order * theta)).reshape(-1, nw).mean(axis=1)
    return result.rpm[:k].reshape(-1, nw).mean(axis=1), 2 * np.abs(ph)
