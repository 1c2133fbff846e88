r"""Explicit integration of the vehicle models: compiled Dormand–Prince 5(4) on the output grid.

The Lur'e system of a vehicle with its mounts' laws closed,

.. math::

    \dot x = A x + B_s s(t) + B_e F(t) + B_u \varphi(C_y x + D_{ys} s + D_{ye} F),

is stepped by the Dormand–Prince pair (fifth-order solution, fourth-order embedded estimate,
first stage same as last) on substeps of the output interval. Every substep's local error is
tested as an adaptive code tests it (Hairer, Norsett and Wanner, *Solving ODEs I*, II.4): the
weighted RMS of the estimate, with the weights ``abstol + reltol max(|x_n|, |x_{n+1}|)``, must
not exceed 1. The steps are restricted to the output interval divided by 2^L: an output
interval whose substeps fail the test is refined (L raised by the amount the fifth-power law
of the local error asks for) and its block of intervals is integrated again from the block's
start, so every accepted step passes the test. Where the model is smooth at the output
interval (the rough road at 1 kHz, the engine's second order up to some 100 Hz) nearly all
intervals take one step: six right-hand sides per output point.

The excitation is known at every stage time before the run: the sampled inputs through the
same not-a-knot cubic spline the implicit solver uses, the engine force from the crank angle
in closed form. A block of ``BLOCK`` substeps (the step, the error test and the
first-same-as-last stage) is one CasADi function generated to C and compiled once per model
structure (cached on disk by :func:`mountctl.nonlinear.kernels.compile_function`; the CasADi
virtual machine without a C compiler), called through CasADi's buffer interface on NumPy
memory. Its right-hand side is :func:`mountctl.vehicle.compiled_rhs.rhs_function`: the model's
numbers are an input, so other designs of the structure reuse the block.

The library alternatives are ``scipy.integrate.solve_ivp`` (RK45, the same Dormand–Prince pair,
through ``control.input_output_response`` of :func:`mountctl.vehicle.nonlinear_iosys`) and
CasADi's CVODES (``integrator="cvodes"``). They stay options and references, not the default,
because this integrator is measurably faster at the same accuracy: ``benchmarks/vehicle.py``
(the 80-state full vehicle on three hydraulic mounts, 5 s of rough road and the engine at
1500 rpm, output at 1 kHz, on this 2-core machine) gives 0.027 s warm (0.08 s on the first
call) against 0.32 s for compiled CVODES and 2.35 s for python-control's RK45 at rtol 1e-6,
with an RMS error of 1.5e-7 against CVODES at rtol 1e-10: 88 times python-control, 12 times
CVODES. A Python right-hand side per stage is what costs ``solve_ivp`` the difference.
"""

from __future__ import annotations

import math
import threading
from dataclasses import dataclass

import casadi as ca
import numpy as np
from scipy.interpolate import CubicSpline

from ..nonlinear.kernels import compile_function
from .compiled_rhs import model_numbers, rhs_function

__all__ = ["ExplicitRun", "integrate_explicit"]

_A = (
    (),
    (1 / 5,),
    (3 / 40, 9 / 40),
    (44 / 45, -56 / 15, 32 / 9),
    (19372 / 6561, -25360 / 2187, 64448 / 6561, -212 / 729),
    (9017 / 3168, -355 / 33, 46732 / 5247, 49 / 176, -5103 / 18656),
)
_B = (35 / 384, 0.0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84)
_B_EMBEDDED = (5179 / 57600, 0.0, 7571 / 16695, 393 / 640, -92097 / 339200, 187 / 2100, 1 / 40)
_C = (1 / 5, 3 / 10, 4 / 5, 8 / 9, 1.0)  # stage times of stages 2..6 (and 7 = 1)
_E = tuple(b - e for b, e in zip((*_B, 0.0), _B_EMBEDDED, strict=True))

BLOCK = 128
"""Substeps per call of the compiled block."""

_SPAN, _RETRY_SPAN = (
    2048,
    16,
)  # substeps per run (at least one output interval); after a refinement

MAX_LEVEL = 12
"""Largest refinement: an output interval is divided into at most 2^12 substeps."""

MAX_BUILT = 32
"""Compiled blocks kept in a process, the least recently used dropped first."""

_BUILT: dict = {}  # structure -> (f, block), in order of use
_LOCK = threading.Lock()


@dataclass(frozen=True)
class ExplicitRun:
    """The states of an explicit run at the output times and the run's statistics.

    Attributes
    ----------
    states : ndarray (n_states, n_time)
        The states at the output times (units of each state: m, m/s, N, ...).
    substeps : int
        Accepted substeps.
    rhs_evaluations : int
        Right-hand side evaluations, repeated blocks included.
    repeated_blocks : int
        Runs cut short at an output interval that failed the error test and was refined.
    max_substeps : int
        The largest number of substeps of one output interval.
    error_estimate : float
        The largest weighted RMS local error estimate of the accepted substeps (at most 1).
    """

    states: np.ndarray
    substeps: int
    rhs_evaluations: int
    repeated_blocks: int
    max_substeps: int
    error_estimate: float


def _block(f: ca.Function, nx: int, nw: int, n_theta: int):
    """The compiled block of ``BLOCK`` substeps, acc = (x, f(x), local error estimate).

    Per substep the parameters are (h, reltol, abstol) and the excitation at the five stage
    times t + c h of stages 2..6 (stage 7, t + h, shares stage 6's time); the model's numbers
    theta are one more input, the same for every substep.
    """
    acc = ca.MX.sym("acc", 2 * nx + 1)
    stages = ca.MX.sym("w", nw, len(_C))
    par = ca.MX.sym("p", 3)
    theta = ca.MX.sym("theta", n_theta)
    h, rtol, atol = par[0], par[1], par[2]
    x, k = acc[:nx], [acc[nx : 2 * nx]]
    for i in range(1, 6):
        inc = sum(a * k[j] for j, a in enumerate(_A[i]) if a != 0.0)
        k.append(f(x + h * inc, stages[:, i - 1], theta))
    x_new = x + h * sum(b * k[j] for j, b in enumerate(_B) if b != 0.0)
    k7 = f(x_new, stages[:, len(_C) - 1], theta)
    err = h * (sum(e * k[j] for j, e in enumerate(_E[:6]) if e != 0.0) + _E[6] * k7)
    scale = atol + rtol * ca.fmax(ca.fabs(x), ca.fabs(x_new))
    wrms = ca.sqrt(ca.sumsqr(err / scale) / nx)
    step = ca.Function("dp5_substep", [acc, stages, par, theta], [ca.vertcat(x_new, k7, wrms)])
    mapped = step.mapaccum(BLOCK)
    a0 = ca.MX.sym("acc0", 2 * nx + 1)
    ws, ps = ca.MX.sym("ws", nw, len(_C) * BLOCK), ca.MX.sym("ps", 3, BLOCK)
    block = ca.Function("vehicle_dp5_block", [a0, ws, ps, theta], [mapped(a0, ws, ps, theta)])
    return compile_function(block, "vehicle_dp5_block") or block


def _functions(part, n_sampled: int, has_engine: bool, key):
    """(f, block) of a model's structure ``key`` (:func:`model_numbers`), built once per
    structure under a lock: another design of the same structure (other masses, stiffnesses,
    friction numbers) reuses them."""
    with _LOCK:
        if key is not None and key in _BUILT:
            _BUILT[key] = _BUILT.pop(key)  # the most recently used last
            return _BUILT[key]
        f = rhs_function(part, n_sampled, has_engine)
        n_theta = int(f.size1_in(2))
        out = (f, _block(f, part.a.shape[0], n_sampled + 1, n_theta))
        if key is not None:
            _BUILT[key] = out
            while len(_BUILT) > MAX_BUILT:
                del _BUILT[next(iter(_BUILT))]
        return out


class _Excitation:
    """The excitation w(t) = (sampled inputs, engine force) at any times from the grid start.

    The sampled inputs share one not-a-knot cubic spline with a column per input (the same
    spline as :func:`mountctl.vehicle.sampled_inputs._input_splines`, evaluated in one call).
    """

    def __init__(self, t, given, engine):
        self.n = len(given)
        self.spline = None
        if given:
            self.spline = CubicSpline(t - t[0], np.array(list(given.values())).T)
        self.engine = engine

    def __call__(self, tt: np.ndarray) -> np.ndarray:
        out = np.empty((*tt.shape, self.n + 1))
        if self.spline is not None:
            out[..., : self.n] = self.spline(tt)
        out[..., -1] = 0.0 if self.engine is None else self.engine.force(tt)
        return out


def _run_block(block, acc, times, h, stages, tol, theta, count):
    """The accumulators after each substep of ``times`` (start times), from ``acc``.

    ``block`` is the (buffer, evaluate) pair of the compiled block; ``count`` accumulates the
    right-hand side evaluations.
    """
    n = times.size
    calls = -(-n // BLOCK)
    ws = np.empty((calls * BLOCK, len(_C), stages.shape[-1]))
    ws[:n] = stages
    ws[n:] = stages[-1, -1]  # padding: zero steps at the last time keep f(x) valid
    ps = np.zeros((calls * BLOCK, 3))
    ps[:n, 0] = h
    ps[:, 1:] = tol
    out = np.empty((calls * BLOCK, acc.size))
    buf, evaluate = block
    for c in range(calls):
        sl = slice(c * BLOCK, (c + 1) * BLOCK)
        w_c, p_c = np.ascontiguousarray(ws[sl]).ravel(), np.ascontiguousarray(ps[sl]).ravel()
        res = out[sl]
        buf.set_arg(0, memoryview(acc))
        buf.set_arg(1, memoryview(w_c))
        buf.set_arg(2, memoryview(p_c))
        buf.set_arg(3, memoryview(theta))
        buf.set_res(0, memoryview(res.reshape(-1)))
        evaluate()
        acc = np.ascontiguousarray(res[-1])
    count[0] += 6 * n
    return out[:n]


def integrate_explicit(part, t, given, engine, options, *, max_substeps: int) -> ExplicitRun:
    """The states at the output times ``t`` by the refined Dormand–Prince 5(4) scheme.

    Parameters
    ----------
    part : LurePartition
        The vehicle's Lur'e partition, excitation ``(*given, engine input)``.
    t : ndarray
        Uniform output times, s.
    given : dict of str to ndarray
        The sampled inputs at ``t`` (SI units of each input).
    engine : EngineDrive or None
        The engine's shaking force.
    options : SimulationOptions
        ``reltol`` and ``abstol`` of the error test; ``max_step`` (s) bounds the substep.
    max_substeps : int
        Most substeps of one output interval; an interval that needs more raises.

    Returns
    -------
    ExplicitRun

    Raises
    ------
    RuntimeError
        Where an output interval needs more than ``max_substeps`` substeps (the model is
        stiff at this output interval, or diverges), naming the time.
    """
    nx, ns = part.a.shape[0], len(given)
    key, theta = model_numbers(part, ns, engine is not None)
    f, block = _functions(part, ns, engine is not None, key)
    dt, n = float(t[1] - t[0]), t.size - 1
    base = 0 if options.max_step is None else max(0, math.ceil(math.log2(dt / options.max_step)))
    cap = min(int(max_substeps), 2**MAX_LEVEL)
    if 2**base > cap:
        raise RuntimeError(
            f"max_step = {options.max_step:g} s asks for {2**base} substeps per output interval "
            f"of {dt:g} s, more than the explicit scheme's {cap}"
        )
    exc = _Excitation(t, given, engine)
    block, tol = block.buffer(), (options.reltol, options.abstol)
    x = np.zeros((nx, t.size))
    acc = np.zeros(2 * nx + 1)
    theta = np.ascontiguousarray(theta)
    acc[nx : 2 * nx] = np.asarray(f(acc[:nx], exc(np.zeros(1))[0], theta)).ravel()
    count, stats = [6], {"substeps": 0, "repeated": 0, "worst": 0.0, "top": 1}
    pos, level, span = 0, base, _SPAN
    while pos < n:
        hi = min(n, pos + max(1, span // 2**level))  # at most `span` substeps per run
        k = 2**level
        h = dt / k
        start = (pos * k + np.arange((hi - pos) * k)) * h
        stages = exc(start[:, None] + np.asarray(_C)[None, :] * h)
        out = _run_block(block, acc, start, h, stages, tol, theta, count)
        est = np.nan_to_num(out[:, -1], nan=np.inf).reshape(hi - pos, k).max(axis=1)
        bad = np.flatnonzero(~(est <= 1.0))
        good = hi - pos if bad.size == 0 else int(bad[0])
        if good:
            x[:, pos + 1 : pos + good + 1] = out[k - 1 : good * k : k, :nx].T
            acc = np.ascontiguousarray(out[good * k - 1])
            stats["substeps"] += good * k
            stats["worst"] = max(stats["worst"], float(est[:good].max()))
            stats["top"] = max(stats["top"], k)
            pos += good
        if bad.size == 0:
            # the local error goes as h^5: a halved step count that still passes is taken
            if level > base and est.max() * 32.0 <= 0.8:
                level -= 1
            span = min(2 * span, _SPAN)
            continue
        e = float(est[good])
        # e > 1 fails; the step that passes is (2 e)^(1/5) smaller, at most 16 times per retry
        # (a huge estimate is an unstable step, not the asymptotic error; non-finite: 4 times)
        level += min(4, max(1, math.ceil(0.2 * (1.0 + math.log2(e))))) if math.isfinite(e) else 2
        span, stats["repeated"] = _RETRY_SPAN, stats["repeated"] + 1
        if 2**level > cap:
            raise RuntimeError(
                f"the explicit integration needs more than {cap} substeps in the output "
                f"interval from t = {t[pos]:.6g} s (local error estimate {e:.3g} of the "
                f"tolerances): the model is stiff at this output interval, or diverges"
            )
    return ExplicitRun(
        x, stats["substeps"], count[0], stats["repeated"], stats["top"], stats["worst"]
    )
