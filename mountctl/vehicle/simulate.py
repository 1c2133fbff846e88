"""Time simulation of the vehicle models: linear (python-control) and nonlinear (CasADi).

Both solvers take the same description of the excitation:

* sampled inputs (road heights under the wheels from :func:`mountctl.road.road_inputs`, any
  other named input), interpolated between the time points by the not-a-knot cubic spline
  through the samples (C2, so that the integrators need not restart at every sample; CasADi's
  ``bspline`` interpolant and ``scipy.interpolate.CubicSpline`` are the same spline);
* the engine's second-order shaking force :class:`EngineDrive`, generated exactly from the
  crank speed (constant, or a linear run-up), never sampled coarsely:
  F = 4 M_p omega^2 R^2/L cos(2 theta), theta' = omega (paper eq. 9).

Inputs not given are zero, so the motion is about static equilibrium (the ``gravity`` input
is 0). This is exact for the nonlinear mount too: its laws depend on the chamber velocity
and the decoupler plate position, which are both zero at static equilibrium.

:func:`simulate_linear`
    ``control.forced_response`` (exact for piecewise-linear inputs) on a grid refined so that
    every engine-force period has at least ``samples_per_period`` points and every sample
    interval at least ``input_refine`` points of the spline.
:func:`simulate_nonlinear`
    the system built with ``track="open"`` is a Lur'e system dx = A x + B u + B_n phi(C_n x):
    A, B, C, D come from python-control, the laws phi from :mod:`mountctl.channels`; CasADi
    builds the compiled right-hand side (SX virtual machine) and its exact Jacobian, and
    SUNDIALS CVODES (BDF) integrates it over the whole time grid in one call.
:func:`nonlinear_iosys`
    the same nonlinear model and excitation as a ``control.nlsys`` with a Python right-hand
    side, the reference for tests and benchmarks (``control.input_output_response``).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field

import control as ct
import numpy as np

from .._validate import nonnegative, positive
from ..comfort import rms, weighted_rms
from ..mount.channels import nonlinear_channels
from ..mount.params import Engine, HydraulicMount, RubberMount

__all__ = [
    "EngineDrive",
    "SimulationOptions",
    "TimeResponse",
    "nonlinear_iosys",
    "run_up_drive",
    "simulate_linear",
    "simulate_nonlinear",
]

_CHANNEL_PREFIXES = ("f_track_", "f_cage_")


@dataclass(frozen=True)
class EngineDrive:
    """The engine running at a crank speed that is constant or ramps linearly.

    .. math::

        n(t) = n_0 + \\dot n\\, t,\\qquad
        F(t) = \\frac{4 M_p \\omega^2 R^2}{L}\\cos(2\\theta + \\varphi_0),\\quad
        \\dot\\theta = \\omega = \\frac{2\\pi n}{60}

    Parameters
    ----------
    engine : Engine
        Its :meth:`~mountctl.params.Engine.shaking_force_amplitude` sets the force.
    rpm : float
        Crank speed at t = 0, rev/min.
    rpm_rate : float
        Ramp rate, rev/min per s (0: constant speed).
    phase : float
        Force phase at t = 0, rad.
    input : str
        The system input that receives the force, N.
    """

    engine: Engine
    rpm: float
    rpm_rate: float = 0.0
    phase: float = 0.0
    input: str = "f_engine"

    def __post_init__(self):
        if not isinstance(self.engine, Engine):
            raise ValueError(f"engine must be an Engine, got {self.engine!r}")
        object.__setattr__(self, "rpm", nonnegative("rpm", self.rpm))
        for name in ("rpm_rate", "phase"):
            v = float(getattr(self, name))
            if not math.isfinite(v):
                raise ValueError(f"{name} must be finite, got {getattr(self, name)!r}")
            object.__setattr__(self, name, v)

    @property
    def force_coefficient(self) -> float:
        """F / omega^2, N s^2 (4 M_p R^2 / L)."""
        return float(self.engine.shaking_force_amplitude(60.0 / (2 * math.pi)))

    @property
    def omega0(self) -> float:
        """Crank speed at t = 0, rad/s."""
        return 2 * math.pi * self.rpm / 60.0

    @property
    def alpha(self) -> float:
        """Crank angular acceleration, rad/s^2."""
        return 2 * math.pi * self.rpm_rate / 60.0

    def rpm_at(self, t) -> np.ndarray:
        """Crank speed at times ``t`` (s), rev/min; raises if it becomes negative."""
        n = self.rpm + self.rpm_rate * np.asarray(t, dtype=float)
        if np.any(n < 0):
            raise ValueError(
                f"the run-up reaches a negative speed ({n.min():.4g} rpm) within the time span"
            )
        return n

    def force(self, t) -> np.ndarray:
        """Shaking force at times ``t`` (s), N."""
        t = np.asarray(t, dtype=float)
        w = 2 * math.pi * self.rpm_at(t) / 60.0
        theta = self.omega0 * t + 0.5 * self.alpha * t**2
        return self.force_coefficient * w**2 * np.cos(2 * theta + self.phase)

    def max_frequency(self, t_end: float) -> float:
        """Highest force frequency (twice the crank's) on [0, t_end], Hz."""
        return 2 * float(np.max(self.rpm_at([0.0, t_end]))) / 60.0


def run_up_drive(engine: Engine, rpm_start: float, rpm_end: float, duration: float, **kw):
    """An :class:`EngineDrive` sweeping linearly from ``rpm_start`` to ``rpm_end`` in
    ``duration`` seconds."""
    duration = positive("duration", duration)
    return EngineDrive(engine, rpm_start, (float(rpm_end) - float(rpm_start)) / duration, **kw)


@dataclass(frozen=True)
class SimulationOptions:
    """Options of the nonlinear (CasADi) integrator.

    Attributes
    ----------
    integrator : {"cvodes", "idas"}
        SUNDIALS solver (both BDF with the exact Jacobian).
    reltol, abstol : float
        Tolerances (abstol in the state units: m, m/s, N for the road states...).
    max_num_steps : int
        Step limit between two output points.
    max_step : float or None
        Largest step, s; ``None`` takes the output interval, so that no sampled input
        (a short bump) is stepped over.
    """

    integrator: str = "cvodes"
    reltol: float = 1e-6
    abstol: float = 1e-9
    max_num_steps: int = 20000
    max_step: float | None = None

    def __post_init__(self):
        if self.integrator not in ("cvodes", "idas"):
            raise ValueError(f"integrator must be 'cvodes' or 'idas', got {self.integrator!r}")
        positive("reltol", self.reltol)
        positive("abstol", self.abstol)
        positive("max_num_steps", self.max_num_steps)
        if self.max_step is not None:
            positive("max_step", self.max_step)


@dataclass(frozen=True, eq=False)
class TimeResponse:
    """Time histories of a vehicle simulation.

    Attributes
    ----------
    time : ndarray
        s.
    outputs : dict of str to ndarray
        Every output of the system, SI units (see the builder's docstring).
    inputs : dict of str to ndarray
        The excitation actually applied: sampled inputs and the engine force.
    states : ndarray (n_states, n_time)
    state_labels : list of str
    method : str
        ``"linear"`` (python-control) or ``"nonlinear"`` (CasADi) or ``"nlsys"``.
    system : str
        Name of the simulated system.
    options : dict
        Solver and excitation details.
    """

    time: np.ndarray
    outputs: dict
    inputs: dict
    states: np.ndarray
    state_labels: list
    method: str
    system: str
    options: dict = field(default_factory=dict)

    def __getitem__(self, name: str) -> np.ndarray:
        if name not in self.outputs:
            raise KeyError(f"no output {name!r}; outputs are {sorted(self.outputs)}")
        return self.outputs[name]

    def _mask(self, transient: float):
        keep = self.time >= self.time[0] + nonnegative("transient", transient)
        if keep.sum() < 2:
            raise ValueError(f"transient = {transient!r} s leaves fewer than two samples")
        return keep

    def rms(self, name: str, *, transient: float = 0.0) -> float:
        """RMS of an output over ``t >= t0 + transient``."""
        return rms(self.time, self[name], transient=transient)

    def peak(self, name: str, *, transient: float = 0.0) -> float:
        """max |output| over ``t >= t0 + transient``."""
        return float(np.max(np.abs(self[name][self._mask(transient)])))

    def weighted_rms(self, name: str, weighting: str = "Wk", *, transient: float = 0.0):
        """ISO 2631 frequency-weighted RMS of an acceleration output, m/s^2."""
        return weighted_rms(self.time, self[name], weighting, transient=transient)

    def psd(self, name: str, *, transient: float = 0.0, segment: float = 4.0):
        """One-sided PSD (Welch, Hann windows of ``segment`` s, 50 % overlap): (freq, psd)."""
        from scipy.signal import welch

        keep = self._mask(transient)
        dt = float(self.time[1] - self.time[0])
        x = self[name][keep]
        nper = min(x.size, max(8, round(positive("segment", segment) / dt)))
        return welch(x, fs=1.0 / dt, nperseg=nper)


# ----------------------------------------------------------------------------------------
# Excitation handling
# ----------------------------------------------------------------------------------------


def _time(time) -> np.ndarray:
    t = np.asarray(time, dtype=float)
    if t.ndim != 1 or t.size < 2 or not np.all(np.isfinite(t)):
        raise ValueError("time must be a 1-D array of at least two finite points (s)")
    dt = np.diff(t)
    if np.any(dt <= 0):
        raise ValueError("time must be strictly increasing")
    if np.max(np.abs(dt - dt.mean())) > 1e-6 * dt.mean():
        raise ValueError("time must be uniformly spaced")
    return t


def _sampled(system, t, road, inputs, engine) -> dict:
    given = {}
    for src in (road or {}), (inputs or {}):
        for name, val in src.items():
            if name in given:
                raise ValueError(f"input {name!r} is given twice")
            arr = np.asarray(val, dtype=float)
            if arr.shape != t.shape:
                raise ValueError(
                    f"input {name!r} must have the shape of time {t.shape}, got {arr.shape}"
                )
            if not np.all(np.isfinite(arr)):
                raise ValueError(f"input {name!r} is not finite")
            given[name] = arr
    labels = system.input_labels
    for name in given:
        if name not in labels:
            raise ValueError(f"system {system.name!r} has no input {name!r}; inputs: {labels}")
    if engine is not None:
        if not isinstance(engine, EngineDrive):
            raise ValueError(f"engine must be an EngineDrive, got {engine!r}")
        if engine.input not in labels:
            raise ValueError(f"system {system.name!r} has no input {engine.input!r}")
        if engine.input in given:
            raise ValueError(f"input {engine.input!r} is given both sampled and as the engine")
        engine.rpm_at(t - t[0])  # validates the speed range
    return given


def _channel_inputs(system) -> list[str]:
    return [s for s in system.input_labels if s.startswith(_CHANNEL_PREFIXES)]


def _result(system, t, x, u_full, given, engine_force, method, options):
    y = system.C @ x + system.D @ u_full
    outputs = {name: y[i] for i, name in enumerate(system.output_labels)}
    inputs = dict(given)
    if engine_force is not None:
        inputs[engine_force[0]] = engine_force[1]
    return TimeResponse(
        time=t,
        outputs=outputs,
        inputs=inputs,
        states=x,
        state_labels=list(system.state_labels),
        method=method,
        system=system.name,
        options=options,
    )


def _splines(t, given):
    from scipy.interpolate import CubicSpline

    return {name: CubicSpline(t - t[0], arr) for name, arr in given.items()}


def simulate_linear(
    system,
    time,
    *,
    road: Mapping | None = None,
    engine: EngineDrive | None = None,
    inputs: Mapping | None = None,
    samples_per_period: int = 100,
    input_refine: int = 4,
) -> TimeResponse:
    """Linear time response with python-control (``control.forced_response``).

    Parameters
    ----------
    system : control.StateSpace
        A closed vehicle model (no open nonlinear channels), e.g.
        :func:`mountctl.vehicle.quarter_car`.
    time : array_like
        Uniformly spaced output times, s.
    road : mapping of str to array, optional
        Road heights (m) at the ``time`` points by input name, e.g. from
        :func:`mountctl.road.road_inputs`.
    engine : EngineDrive, optional
        The engine's shaking force, generated on the refined grid.
    inputs : mapping of str to array, optional
        Any other sampled inputs.
    samples_per_period : int
        Minimum samples per engine-force period of the internal grid (the linear
        interpolation of ``forced_response`` then changes the response by about
        (2 pi / n)^2 / 12, 3e-4 for 100).
    input_refine : int
        Minimum internal points per sample interval of the sampled inputs' spline.

    Returns
    -------
    TimeResponse
    """
    t = _time(time)
    given = _sampled(system, t, road, inputs, engine)
    open_ch = _channel_inputs(system)
    if open_ch:
        raise ValueError(
            f"system {system.name!r} has open nonlinear channels {open_ch}: build it with a "
            "closed track for a linear simulation, or use simulate_nonlinear"
        )
    labels = system.input_labels
    dt = t[1] - t[0]
    refine = int(positive("input_refine", input_refine)) if given else 1
    if engine is not None:
        f_max = engine.max_frequency(t[-1] - t[0])
        n_pp = positive("samples_per_period", samples_per_period)
        refine = max(refine, math.ceil(dt * f_max * n_pp))
    tf = dt / refine * np.arange((t.size - 1) * refine + 1)
    u = np.zeros((len(labels), tf.size))
    for name, spline in _splines(t, given).items():
        u[labels.index(name)] = spline(tf)
    force = None
    if engine is not None:
        fe = engine.force(tf)
        u[labels.index(engine.input)] = fe
        force = (engine.input, fe[::refine])
    resp = ct.forced_response(system, tf, u, return_x=True)
    x = np.atleast_2d(resp.states)[:, ::refine]
    return _result(
        system,
        t,
        x,
        u[:, ::refine],
        given,
        force,
        "linear",
        {"solver": "control.forced_response", "refine": refine},
    )


# ----------------------------------------------------------------------------------------
# The Lur'e structure shared by the nonlinear solvers
# ----------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class _Lure:
    """Partition of a vehicle with open channels: sampled (S), engine (E), channel (N) inputs."""

    a: np.ndarray
    b_s: np.ndarray
    b_e: np.ndarray
    b_n: np.ndarray
    c_n: np.ndarray
    d_ns: np.ndarray
    d_ne: np.ndarray
    laws: list
    sampled: list
    channel_inputs: list


def _lure(system, mounts, sampled_names, engine_input) -> _Lure:
    labels_in, labels_out = system.input_labels, system.output_labels
    if mounts is None:
        mounts = {}
    if not isinstance(mounts, Mapping):
        raise ValueError(f"mounts must map mount names to parameters, got {mounts!r}")
    laws, ch_in, ch_out = [], [], []
    for name, params in mounts.items():
        if isinstance(params, RubberMount):
            continue
        if not isinstance(params, HydraulicMount):
            raise ValueError(f"mounts[{name!r}] must be a mount parameter set, got {params!r}")
        for ch in nonlinear_channels(params):
            i_name, o_name = f"{ch.input}_{name}", f"{ch.output}_{name}"
            if i_name not in labels_in or o_name not in labels_out:
                raise ValueError(
                    f"system {system.name!r} has no open channel {i_name!r}/{o_name!r} for "
                    f"mount {name!r}: build it with track='open'"
                )
            laws.append(ch.law)
            ch_in.append(i_name)
            ch_out.append(o_name)
    missing = sorted(set(_channel_inputs(system)) - set(ch_in))
    if missing:
        raise ValueError(
            f"open channels {missing} have no mount parameters: give mounts={{name: params}}"
        )
    a = np.asarray(system.A, dtype=float)
    b = np.asarray(system.B, dtype=float)
    c = np.asarray(system.C, dtype=float)
    d = np.asarray(system.D, dtype=float)
    i_s = [labels_in.index(s) for s in sampled_names]
    i_e = [labels_in.index(engine_input)] if engine_input is not None else []
    i_n = [labels_in.index(s) for s in ch_in]
    o_n = [labels_out.index(s) for s in ch_out]
    if np.any(d[np.ix_(o_n, i_n)] != 0):
        raise ValueError("the channel outputs feed through directly from the channel inputs")
    return _Lure(
        a=a,
        b_s=b[:, i_s],
        b_e=b[:, i_e],
        b_n=b[:, i_n],
        c_n=c[o_n],
        d_ns=d[np.ix_(o_n, i_s)],
        d_ne=d[np.ix_(o_n, i_e)],
        laws=laws,
        sampled=list(sampled_names),
        channel_inputs=ch_in,
    )


def _full_inputs(system, lure, t, given, engine, x):
    """Input matrix (n_inputs, n_time) including the channel forces on the trajectory."""
    labels = system.input_labels
    u = np.zeros((len(labels), t.size))
    for name, arr in given.items():
        u[labels.index(name)] = arr
    force = None
    if engine is not None:
        fe = engine.force(t - t[0])
        u[labels.index(engine.input)] = fe
        force = (engine.input, fe)
    if lure.laws:
        y = lure.c_n @ x
        for k, name in enumerate(lure.sampled):
            y = y + np.outer(lure.d_ns[:, k], given[name])
        if engine is not None:
            y = y + lure.d_ne @ force[1][None, :]
        for k, law in enumerate(lure.laws):
            u[labels.index(lure.channel_inputs[k])] = np.asarray(law(y[k]), dtype=float)
    return u, force


def _casadi_integrator(lure: _Lure, t, given, engine, options):
    """CVODES over the grid ``t - t[0]``: states x (and crank angle, speed with an engine)."""
    import casadi as ca

    def sparse(m):
        return ca.sparsify(ca.DM(m))

    nx = lure.a.shape[0]
    x = ca.SX.sym("x", nx)
    time = ca.SX.sym("t")
    tg = list(t - t[0])
    if lure.sampled:
        # one multi-output spline (output index fastest): a single call per evaluation
        data = np.array([given[name] for name in lure.sampled])
        s = ca.interpolant("inputs", "bspline", [tg], data.T.ravel())(time)
    else:
        s = ca.SX(0, 1)
    rhs = ca.mtimes(sparse(lure.a), x) + ca.mtimes(sparse(lure.b_s), s)
    y = ca.mtimes(sparse(lure.c_n), x) + ca.mtimes(sparse(lure.d_ns), s)
    states, derivs = [x], [None]
    if engine is not None:
        # crank angle theta and speed omega: theta' = omega, omega' = alpha
        theta, omega = ca.SX.sym("theta"), ca.SX.sym("omega")
        force = engine.force_coefficient * omega**2 * ca.cos(2 * theta + engine.phase)
        rhs = rhs + ca.mtimes(sparse(lure.b_e), force)
        y = y + ca.mtimes(sparse(lure.d_ne), force)
        states += [theta, omega]
        derivs += [omega, ca.SX(engine.alpha)]
    if lure.laws:
        phi = ca.vertcat(*[law(y[k]) for k, law in enumerate(lure.laws)])
        rhs = rhs + ca.mtimes(sparse(lure.b_n), phi)
    derivs[0] = rhs
    dae = {"x": ca.vertcat(*states), "t": time, "ode": ca.vertcat(*derivs)}
    opts = {
        "abstol": options.abstol,
        "reltol": options.reltol,
        "max_num_steps": int(options.max_num_steps),
        "max_step_size": options.max_step or float(t[1] - t[0]),
    }
    return ca.integrator("vehicle", options.integrator, dae, 0.0, tg[1:], opts)


def simulate_nonlinear(
    system,
    time,
    *,
    mounts: Mapping,
    road: Mapping | None = None,
    engine: EngineDrive | None = None,
    inputs: Mapping | None = None,
    options: SimulationOptions | None = None,
) -> TimeResponse:
    """Nonlinear time response: the mounts' loss laws closed in a CasADi/CVODES integrator.

    .. math::

        \\dot x = A x + B_s s(t) + B_e F(t) + B_n \\varphi(C_n x + D_{ns} s + D_{ne} F)

    with the sampled inputs s (cubic spline), the engine force F (exact) and the channel laws
    phi (the track's loss force of eq. 5 in chamber coordinates, the decoupler cage).

    Parameters
    ----------
    system : control.StateSpace
        A vehicle built with ``track="open"`` (channels ``f_track_{mount}`` and
        ``v_chamber_{mount}``); a system without channels is integrated as it is.
    time : array_like
        Uniformly spaced output times, s.
    mounts : mapping of str to mount parameters
        The mount of each open channel by mount name (``{"mount": params}`` for the quarter
        car, ``mount1 ...`` for the half car, the powertrain's mount names for the full
        vehicle).
    road, engine, inputs
        As :func:`simulate_linear`.
    options : SimulationOptions, optional

    Returns
    -------
    TimeResponse
        ``options`` records the solver, the tolerances, the number of steps and right-hand
        side evaluations.
    """
    options = options or SimulationOptions()
    if not isinstance(options, SimulationOptions):
        raise ValueError(f"options must be SimulationOptions, got {options!r}")
    t = _time(time)
    given = _sampled(system, t, road, inputs, engine)
    lure = _lure(system, mounts, list(given), engine.input if engine else None)
    integ = _casadi_integrator(lure, t, given, engine, options)
    nx = lure.a.shape[0]
    x0 = np.zeros(nx)
    if engine is not None:
        x0 = np.concatenate([x0, [0.0, engine.omega0]])
    try:
        out = integ(x0=x0)
    except RuntimeError as exc:
        raise RuntimeError(
            f"the nonlinear simulation of {system.name!r} failed ({options}): {exc}"
        ) from exc
    x = np.hstack([np.zeros((nx, 1)), np.asarray(out["xf"])[:nx]])
    if not np.all(np.isfinite(x)):
        raise RuntimeError(f"the nonlinear simulation of {system.name!r} diverged")
    u_full, force = _full_inputs(system, lure, t, given, engine, x)
    stats = integ.stats()
    return _result(
        system,
        t,
        x,
        u_full,
        given,
        force,
        "nonlinear",
        {
            "solver": f"casadi {options.integrator}",
            "reltol": options.reltol,
            "abstol": options.abstol,
            "steps": stats.get("nsteps"),
            "rhs_evaluations": stats.get("nfevals"),
        },
    )


def nonlinear_iosys(
    system,
    time,
    *,
    mounts: Mapping,
    road: Mapping | None = None,
    engine: EngineDrive | None = None,
    inputs: Mapping | None = None,
    name: str | None = None,
) -> ct.NonlinearIOSystem:
    """The model of :func:`simulate_nonlinear` as a ``control.nlsys`` with a Python RHS.

    The same A, B, C, D, laws and excitation (the sampled inputs' cubic spline on ``time``
    and the engine force are generated inside the update function, so the system has no
    inputs): the reference for tests and benchmarks, simulated by
    ``control.input_output_response(sys, time - time[0])``.
    """
    t = _time(time)
    given = _sampled(system, t, road, inputs, engine)
    lure = _lure(system, mounts, list(given), engine.input if engine else None)
    splines = _splines(t, given)
    labels = system.input_labels
    i_s = [labels.index(s) for s in lure.sampled]
    i_e = labels.index(engine.input) if engine else None
    i_n = [labels.index(s) for s in lure.channel_inputs]
    c, d = np.asarray(system.C), np.asarray(system.D)
    b_e = lure.b_e[:, 0] if engine is not None else None
    d_ne = lure.d_ne[:, 0] if engine is not None else None

    def excitation(tt, x):
        s = np.array([float(splines[n](tt)) for n in lure.sampled])
        f = float(engine.force(tt)) if engine is not None else 0.0
        y = lure.c_n @ x + (lure.d_ns @ s if s.size else 0.0)
        if engine is not None:
            y = y + d_ne * f
        phi = np.array([float(law(y[k])) for k, law in enumerate(lure.laws)])
        return s, f, phi

    def updfcn(tt, x, u, params):
        s, f, phi = excitation(tt, x)
        dx = lure.a @ x
        if s.size:
            dx = dx + lure.b_s @ s
        if phi.size:
            dx = dx + lure.b_n @ phi
        if engine is not None:
            dx = dx + b_e * f
        return dx

    def outfcn(tt, x, u, params):
        s, f, phi = excitation(tt, x)
        full = np.zeros(len(labels))
        full[i_s] = s
        if engine is not None:
            full[i_e] = f
        full[i_n] = phi
        return c @ x + d @ full

    return ct.nlsys(
        updfcn,
        outfcn,
        inputs=0,
        outputs=list(system.output_labels),
        states=list(system.state_labels),
        name=name or f"{system.name}_nlsys",
    )
