r"""The semi-active mount in the time domain: the valve switched, the orifice varied, in a run.

The engine (eq. 9) on the hydraulic mount on a rigid base with the track's nonlinear loss law
in the loop (:func:`mountctl.engine.engine_on_mount` with ``track="open"``), its shaking force
that of a run-up (:class:`mountctl.active.run_up.RunUpOptions`). Two semi-active inputs act
during the run:

* the **valve** of a :class:`~mountctl.active.semi_active.SwitchableMount`: open (the idle
  bypass) or closed (the inertia track), by the speed threshold or a schedule of time and
  speed. Both states share the chamber, the rubber and their coordinates (x_c, v_c are the
  chamber's volume displacement and flow over A_c), so at a switch every state carries over
  (the chamber's volume and flow are continuous, the valve hands the flow to the other path)
  and the plant's matrices and loss law change: the transient that follows decays with the
  new state's modes.
* the **orifice**: the minor-loss coefficient K(t) of eq. (5) as a time-varying input. The
  loss law is affine in K,

  .. math::

      f_{track}(v; K) = f_{track}(v; 0) + K\,[f_{track}(v; 1) - f_{track}(v; 0)],

  so the run evaluates the two laws of each state and weighs them with K(t).

The plant advances in steps exact for the linear part (a zero-order hold at the step) with the
loss force held over the step, as the active run-up does.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from dataclasses import dataclass

import control as ct
import numpy as np

from ..engine.on_mount import engine_on_mount
from ..engine.params import Engine
from ..mount.channels import nonlinear_channels
from ..mount.params import HydraulicMount
from ..mount.rubber import DEFAULT_RUBBER
from .run_up import RunUpOptions
from .semi_active import SwitchableMount

__all__ = ["SwitchEvent", "SwitchedRun", "switched_run"]


@dataclass(frozen=True)
class SwitchEvent:
    """A change of the valve during a run.

    Attributes
    ----------
    time, rpm : float
        s and rev/min at the switch.
    opened : bool
        True: the bypass opened; False: it closed.
    force_before : float
        Peak |f_mount| over the order's last period before the switch, N.
    peak_after : float
        Peak |f_mount| over ``window`` s after it, N.
    settled : float or None
        s after the switch until the period-to-period peak stays within 5 % of the run's
        peak at the end of the window (None: not within the window).
    """

    time: float
    rpm: float
    opened: bool
    force_before: float
    peak_after: float
    settled: float | None


@dataclass(frozen=True, eq=False)
class SwitchedRun:
    """A run with the valve and the orifice as time-varying inputs.

    Attributes
    ----------
    time, rpm : ndarray (n,)
        s and rev/min, at the output rate (``options.sample_rate``).
    force : ndarray (n,)
        Transmitted force f_mount, N.
    engine_force : ndarray (n,)
        N.
    valve_open : ndarray (n,) of bool
        Where the bypass is open.
    minor_loss : ndarray (n,)
        The orifice's K(t) (dimensionless).
    events : tuple of SwitchEvent
    options : RunUpOptions
    """

    time: np.ndarray
    rpm: np.ndarray
    force: np.ndarray
    engine_force: np.ndarray
    valve_open: np.ndarray
    minor_loss: np.ndarray
    events: tuple
    options: RunUpOptions


def switched_plant(mount: HydraulicMount, engine: Engine, h: float, rubber, reference_frequency):
    """One valve state's discrete plant: the ZOH matrices at step h and its two loss laws.

    Parameters
    ----------
    mount : HydraulicMount
    engine : Engine
    h : float
        Step, s.
    rubber : str
    reference_frequency : float
        Hz.

    Returns
    -------
    dict
        ``ad, bd`` over the inputs ``f_engine, f_track_mount``; ``c, d`` of the outputs
        ``f_mount, v_chamber_mount``; ``law0, law1`` (N from m/s: K = 0 and K = 1); the
        continuous ``sys``.
    """
    sys = engine_on_mount(
        engine, mount, track="open", rubber=rubber, reference_frequency=reference_frequency
    )
    sub = sys[["f_mount", "v_chamber_mount"], ["f_engine", "f_track_mount"]]
    disc = ct.c2d(sub, h, "zoh")
    mats = {
        k: np.asarray(getattr(disc, k[0].upper()), dtype=float) for k in ("ad", "bd", "c", "d")
    }
    laws = [
        nonlinear_channels(dataclasses.replace(mount, minor_loss=k))[0].law for k in (0.0, 1.0)
    ]
    return {**mats, "law0": laws[0], "law1": laws[1], "sys": sub}


def _events(t, rpm, force, valve, period, window):
    out = []
    for k in np.nonzero(np.diff(valve.astype(int)))[0] + 1:
        ts = t[k]
        before = np.abs(force[(t >= ts - period) & (t < ts)]).max(initial=0.0)
        after = (t >= ts) & (t < ts + window)
        peak = np.abs(force[after]).max(initial=0.0)
        tt, ff = t[after], np.abs(force[after])
        n_p = max(round(period / (t[1] - t[0])), 1)
        m = (tt.size // n_p) * n_p
        settled = None
        if m >= 2 * n_p:
            peaks = ff[:m].reshape(-1, n_p).max(axis=1)
            bad = np.nonzero(np.abs(peaks - peaks[-1]) > 0.05 * peaks[-1])[0]
            settled = float((bad[-1] + 1) * period) if bad.size else 0.0
            settled = None if bad.size and bad[-1] == peaks.size - 1 else settled
        out.append(SwitchEvent(float(ts), float(rpm[k]), bool(valve[k]), before, peak, settled))
    return tuple(out)


def switched_run(
    mount: SwitchableMount | HydraulicMount,
    engine: Engine,
    options: RunUpOptions | None = None,
    *,
    schedule: Callable | None = None,
    minor_loss: Callable | None = None,
    rubber: str = DEFAULT_RUBBER,
    reference_frequency: float = 10.0,
    window: float = 0.5,
) -> SwitchedRun:
    """Simulate a run with the valve switched and the orifice's loss as time-varying inputs.

    Parameters
    ----------
    mount : SwitchableMount or HydraulicMount
        A hydraulic mount alone has no valve (always the one path).
    engine : Engine
        The engine (its mass on the mount and its crank train).
    options : RunUpOptions, optional
        Speeds, duration, ``sample_rate`` (output rate, Hz), ``substeps`` (plant steps per
        output sample) and ``force_share``.
    schedule : callable, optional
        ``schedule(t, rpm) -> bool array``, True where the bypass is open; default the
        mount's speed threshold (:meth:`SwitchableMount.state`).
    minor_loss : callable, optional
        ``minor_loss(t, rpm) -> K array`` (>= 0); default each state's own ``minor_loss``.
    rubber : {"prony", "viscous", "elastic"}
        Causal rubber model.
    reference_frequency : float
        Hz, where the causal rubber matches K (1 + i eta).
    window : float
        s after each switch over which its transient is reported.

    Returns
    -------
    SwitchedRun

    Examples
    --------
    >>> from mountctl.engine.presets import yim2002_engine
    >>> from mountctl.active.presets import assumed_switchable_mount
    >>> opts = RunUpOptions(rpm_start=800.0, rpm_end=1200.0, duration=2.0)
    >>> run = switched_run(assumed_switchable_mount(), yim2002_engine(), opts)
    >>> [(round(e.rpm), e.opened) for e in run.events]  # the valve closes at 1000 rpm
    [(1000, False)]
    """
    opts = options or RunUpOptions()
    if not isinstance(engine, Engine) or engine.mass is None:
        raise ValueError(f"engine must be an Engine with a mass on the mount, got {engine!r}")
    if isinstance(mount, SwitchableMount):
        states = (mount.drive, mount.idle)
        schedule = schedule or (lambda t, rpm: mount.state(rpm))
    elif isinstance(mount, HydraulicMount):
        states, schedule = (mount, mount), (lambda t, rpm: np.zeros(np.shape(t), bool))
    else:
        raise ValueError(f"mount must be a SwitchableMount or a HydraulicMount, got {mount!r}")
    m = opts.substeps
    h = 1.0 / (opts.sample_rate * m)
    plants = [switched_plant(s, engine, h, rubber, reference_frequency) for s in states]
    if plants[0]["ad"].shape != plants[1]["ad"].shape:
        raise ValueError("the two valve states must have the same states")
    n = round(opts.duration * opts.sample_rate)
    t = np.arange(n * m) * h
    rpm = opts.rpm(t)
    valve = np.asarray(schedule(t, rpm), dtype=bool)
    if valve.shape != t.shape:
        raise ValueError(f"schedule must return one bool per time, got shape {valve.shape}")
    loss = np.asarray(
        minor_loss(t, rpm) if minor_loss is not None else
        np.where(valve, states[1].minor_loss, states[0].minor_loss), dtype=float,
    )  # fmt: skip
    if loss.shape != t.shape or not np.all(np.isfinite(loss)) or np.any(loss < 0):
        raise ValueError("minor_loss must return one finite K >= 0 per time")
    k_f = 4.0 * engine.reciprocating_mass * engine.crank_radius**2 / engine.rod_length
    omega = 2 * math.pi * rpm / 60.0
    f_eng = opts.force_share * k_f * omega**2 * np.cos(2 * opts.crank_angle(t))
    x = np.zeros(plants[0]["ad"].shape[0])
    out = np.zeros(n)
    for j in range(n * m):
        p = plants[int(valve[j])]
        v = p["c"][1] @ x  # no feedthrough to the chamber's flow
        f0 = float(p["law0"](v))
        ft = f0 + loss[j] * (float(p["law1"](v)) - f0)
        if j % m == 0:
            out[j // m] = p["c"][0] @ x + p["d"][0, 0] * f_eng[j] + p["d"][0, 1] * ft
        x = p["ad"] @ x + p["bd"][:, 0] * f_eng[j] + p["bd"][:, 1] * ft
    ts, rs = t[::m], rpm[::m]
    period = 60.0 / (2.0 * max(float(rs.min()), 1.0))  # the second order's longest period
    events = _events(ts, rs, out, valve[::m], period, window)
    return SwitchedRun(ts, rs, out, f_eng[::m], valve[::m], loss[::m], events, opts)
