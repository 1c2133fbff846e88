"""Tuning: the smallest change of a mount's design that meets a set of targets.

In log-parameters theta = ln p of the fields named ``design``:

.. math::

    \\min_\\theta \\|\\theta - \\theta_0\\|^2 \\quad \\text{s.t.} \\quad
    g_{lo} \\le g(\\theta) \\le g_{hi}, \\quad \\ln p_{lo} \\le \\theta \\le \\ln p_{hi}

with g the stacked constraint values of the targets (:mod:`~mountctl.design.targets`),
solved by IPOPT through CasADi (``casadi.nlpsol("ipopt")``). The objective is an exact CasADi
expression; the constraints enter as a ``casadi.Callback`` whose Jacobian callback returns
the exact gradients through the harmonic balance (``jacobian="exact"``, taken by the default
``"auto"`` where they cover the mount's model:
:mod:`~mountctl.design.target_gradients`, the implicit function theorem on the balance,
with the exact frequency derivative for a loss peak), or central differences in ln p (step
:data:`~mountctl.identify.model.FD_STEP`, ``jacobian="fd"``, kept for comparison; a
:class:`~mountctl.design.targets.TransmittedForceBelow` differentiates the engine on the
mount, :mod:`~mountctl.design.engine_gradients`). The
Hessian of the Lagrangian is IPOPT's limited-memory (L-BFGS) approximation.

Whatever IPOPT reports, every target is then checked by an independent evaluation (a dense
frequency grid for a loss peak, a fresh |K*|, a finer speed grid for a force); a target it
misses is named in ``.violated`` and the result is marked infeasible.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import casadi as ca
import numpy as np

from .._validate import iteration_limit
from ..identify.fit import _bounds
from ..identify.model import FD_STEP, check_free, mount_at
from ..identify.residuals import resolve_jacobian
from ..mount.params import HydraulicMount
from ..mount.peaks import wide_peak
from ..nonlinear.harmonic_balance import HBOptions
from .target_gradients import exact_constraints
from .targets import LossPeakAt, _angles

__all__ = ["TuneResult", "tune_mount"]


@dataclass(frozen=True, eq=False)
class TuneResult:
    """A tuned mount and the independent check of its targets.

    Parameters
    ----------
    mount : HydraulicMount
        The tuned mount (fields not in ``design`` as in ``initial``).
    initial : HydraulicMount
        The starting mount.
    design : tuple of str
        The tuned fields.
    targets : tuple
        The targets.
    checks : tuple of TargetCheck
        One independent check per target, at ``mount``.
    feasible : bool
        Whether every target is met by the check.
    violated : tuple of str
        The checks' lines of the targets missed.
    converged : bool
        Whether IPOPT reported success in the last stage (the targets themselves; the
        continuation's intermediate stages only lead there).
    status : str
        IPOPT's return status of the last stage.
    iterations : int
        IPOPT iterations, summed over the continuation's stages (each at most ``max_iter``).
    evaluations : int
        Target evaluations (each a set of harmonic balances, its exact gradient included),
        finite differences included.
    harmonics : int
        Harmonics balanced.
    options : HBOptions or None
        Harmonic-balance options.
    """

    mount: HydraulicMount
    initial: HydraulicMount
    design: tuple
    targets: tuple
    checks: tuple
    feasible: bool
    violated: tuple
    converged: bool
    status: str
    iterations: int
    evaluations: int
    harmonics: int
    options: HBOptions | None = None

    def __repr__(self) -> str:
        fields = ", ".join(f"{n}={a:.6g} -> {b:.6g}" for n, (a, b) in self.values.items())
        met = sum(c.satisfied for c in self.checks)
        lines = [
            fields,
            f"feasible={self.feasible} ({met} of {len(self.checks)} targets met), "
            f"converged={self.converged}, status={self.status!r}, "
            f"iterations={self.iterations}, evaluations={self.evaluations}",
            *(f"violated: {v}" for v in self.violated),
        ]
        return f"{type(self).__name__}(" + ",\n    ".join(lines) + ")"

    @property
    def values(self) -> dict:
        """name -> (initial, tuned) value, SI units."""
        return {
            n: (float(getattr(self.initial, n)), float(getattr(self.mount, n)))
            for n in self.design
        }

    @property
    def message(self) -> str:
        """One line: feasible, or the violated targets named."""
        if self.feasible:
            return f"all {len(self.targets)} targets met (IPOPT: {self.status})"
        return f"infeasible (IPOPT: {self.status}); violated: " + "; ".join(self.violated)


def _stack(targets, mount, harmonics, options):
    parts = [t.constraints(mount, harmonics, options) for t in targets]
    return [np.concatenate([p[i] for p in parts]) for i in range(3)]


def _callbacks(ca, fun, jac, n, m, keep):
    """CasADi callbacks: ``fun(theta) -> g`` and its Jacobian ``jac(theta) -> (m, n)``.

    CasADi holds callbacks by a weak reference: every one created is appended to ``keep``,
    which the caller holds for the life of the solver."""

    class _Jac(ca.Callback):
        def __init__(self):
            ca.Callback.__init__(self)
            self.construct("targets_jac", {})

        def get_n_in(self):
            return 2

        def get_n_out(self):
            return 1

        def get_sparsity_in(self, i):
            return ca.Sparsity.dense(n, 1) if i == 0 else ca.Sparsity.dense(m, 1)

        def get_sparsity_out(self, i):
            return ca.Sparsity.dense(m, n)

        def eval(self, arg):
            return [ca.DM(jac(np.asarray(arg[0], float).ravel()))]

    class _G(ca.Callback):
        def __init__(self):
            ca.Callback.__init__(self)
            self.construct("targets", {})

        def get_n_in(self):
            return 1

        def get_n_out(self):
            return 1

        def get_sparsity_in(self, i):
            return ca.Sparsity.dense(n, 1)

        def get_sparsity_out(self, i):
            return ca.Sparsity.dense(m, 1)

        def eval(self, arg):
            return [ca.DM(fun(np.asarray(arg[0], float).ravel()))]

        def has_jacobian(self):
            return True

        def get_jacobian(self, name, inames, onames, opts):
            jac = _Jac()
            keep.append(jac)
            return jac

    g = _G()
    keep.append(g)
    return g


def _stages(targets, initial, harmonics, options, step):
    """Target sets of the continuation: intermediate loss peaks, then ``targets`` itself.

    The stages start at the initial design's own loss peak, found on a wide band (not the
    target's check band, which need not hold it); a target whose design has no peak there
    gets no intermediate stages."""
    peaks = [t for t in targets if isinstance(t, LossPeakAt)]
    if not peaks or not step:
        return [targets]
    start = []
    for t in peaks:

        def angle(f, t=t):
            return _angles(initial, f, t.amplitude, harmonics, options).loss_angle[0]

        f0 = wide_peak(angle, 0.1, max(8.0 * t.freq, 100.0))
        start.append(f0 if math.isfinite(f0) else t.freq)
    n = max(math.ceil(abs(t.freq - f0) / float(step)) for t, f0 in zip(peaks, start, strict=True))
    stages = []
    for k in range(1, n):
        stages.append(
            tuple(
                dataclasses.replace(t, freq=f0 + k / n * (t.freq - f0))
                for t, f0 in zip(peaks, start, strict=True)
            )
        )
    return [*stages, targets]


def _fd_columns(fun, theta):
    """Central differences of ``fun`` in ln p (step FD_STEP), one column per parameter."""
    cols = []
    for i in range(theta.size):
        step = np.zeros(theta.size)
        step[i] = FD_STEP
        cols.append((fun(theta + step) - fun(theta - step)) / (2 * FD_STEP))
    return np.column_stack(cols)


def _evaluator(initial, names, targets, count, harmonics, options, method):
    """``(g(theta), jac(theta))``: the stacked constraints and their Jacobian, cached."""
    cache = {}

    def values(t, theta):
        count[0] += 1
        return t.constraints(mount_at(initial, names, theta), harmonics, options)[0]

    def both(theta):
        theta = np.asarray(theta, float)
        key = theta.tobytes()
        if key not in cache:
            mount = mount_at(initial, names, theta)
            gs, js = [], []
            for t in targets:
                ex = None
                if method == "exact":
                    count[0] += 1
                    ex = exact_constraints(t, mount, names, harmonics, options)
                if ex is None:
                    gs.append(values(t, theta))
                    js.append(_fd_columns(lambda th, t=t: values(t, th), theta))
                else:
                    gs.append(ex[0])
                    js.append(ex[1])
            cache.clear()
            cache[key] = (np.concatenate(gs), np.vstack(js))
        return cache[key]

    return (lambda th: both(th)[0]), (lambda th: both(th)[1])


def _solve(ca, initial, names, targets, box, count, settings):
    """One IPOPT solve from ``box[0]``; the objective ||theta - box[1]||^2."""
    harmonics, options, max_iter, tol, method = settings
    start, theta0, lo, hi = box
    _, glo, ghi = _stack(targets, initial, harmonics, options)
    fun, jac = _evaluator(initial, names, targets, count, harmonics, options, method)

    keep = []  # the callbacks, alive until the solve ends
    g_cb = _callbacks(ca, fun, jac, len(names), glo.size, keep)
    x = ca.MX.sym("theta", len(names))
    nlp = {"x": x, "f": ca.sumsqr(x - ca.DM(theta0)), "g": g_cb(x)}
    opts = {
        "ipopt.print_level": 0,
        "ipopt.sb": "yes",
        "print_time": False,
        "ipopt.hessian_approximation": "limited-memory",
        "ipopt.max_iter": int(max_iter),
        "ipopt.tol": float(tol),
        "ipopt.constr_viol_tol": 1e-6,
    }
    solver = ca.nlpsol("tune", "ipopt", nlp, opts)
    sol = solver(x0=start, lbx=lo, ubx=hi, lbg=glo, ubg=ghi)
    return np.clip(np.asarray(sol["x"], float).ravel(), lo, hi), solver.stats()


def tune_mount(
    initial: HydraulicMount,
    design,
    bounds=None,
    targets=(),
    *,
    harmonics: int = 1,
    options: HBOptions | None = None,
    max_iter: int = 60,
    tol: float = 1e-8,
    continuation: float = 0.75,
    jacobian: str = "auto",
) -> TuneResult:
    """Tune the ``design`` fields of a hydraulic mount, changing them least, to meet ``targets``.

    Solved by IPOPT through CasADi with the targets' exact gradients through the harmonic
    balance (or central differences in ln p, see the module docstring). The optimum is
    checked by an independent evaluation of every target; missed targets are named in
    ``.violated``.

    Parameters
    ----------
    initial : HydraulicMount
        The starting design; the fields not in ``design`` stay at its values.
    design : sequence of str or str
        The tuned fields (comma-separated in a string), e.g. ``track_length``,
        ``track_area``, ``k_bulge``; each must start positive.
    bounds : dict, optional
        name -> (low, high), SI units; by default a factor 20 either side of the start.
    targets : sequence
        :class:`~mountctl.design.targets.LossPeakAt`, ``MinPeakLossAngle``,
        ``StiffnessBelow``, ``TransmittedForceBelow``.
    harmonics : int
        Harmonics balanced in every evaluation.
    options : HBOptions, optional
        Harmonic-balance options.
    max_iter : int
        Largest number of IPOPT iterations.
    tol : float
        IPOPT's convergence tolerance (dimensionless).
    continuation : float or None
        Largest move of a loss peak per stage, Hz: a :class:`LossPeakAt` farther than this
        from the initial design's own peak (found on 0.1 Hz .. max(8 f, 100 Hz)) is reached
        through intermediate targets, each solve started from the last (the loss angle's
        slope at a fixed frequency is not monotone in the design while a sharp peak sweeps
        past it). ``None``: one stage.
    jacobian : {"auto", "exact", "fd"}
        The constraints' exact gradients (:mod:`~mountctl.design.target_gradients`, for
        every target), or central differences for all; ``"auto"`` (the default) takes the
        exact ones where they cover the mount's model and the design fields
        (:func:`~mountctl.identify.residuals.resolve_jacobian`), differences otherwise.

    Returns
    -------
    TuneResult
        ``.mount``, ``.checks``, ``.feasible``, ``.violated``, ``.values``.

    Examples
    --------
    Move the linear loss peak of the Table 3 mount from 10.5 Hz to 10 Hz with the track length:

    >>> from mountctl.design import LossPeakAt
    >>> from mountctl.mount.presets import yim2002_mount
    >>> res = tune_mount(yim2002_mount(), ["track_length"], targets=[LossPeakAt(10.0)])
    >>> res.feasible, round(res.checks[0].value, 1), round(res.mount.track_length, 4)
    (True, 10.0, 0.137)
    """
    max_iter = iteration_limit(max_iter)
    names = check_free(initial, design)
    jacobian = resolve_jacobian(jacobian, initial, names)
    targets = tuple(targets)
    if not targets:
        raise ValueError("tune_mount needs at least one target")
    for t in targets:
        if not (hasattr(t, "constraints") and hasattr(t, "check")):
            raise ValueError(f"not a target: {t!r}")
    lo, hi = _bounds(initial, names, bounds)
    theta0 = np.log([float(getattr(initial, n)) for n in names])
    count = [0]
    theta, iterations = theta0, 0
    for stage in _stages(targets, initial, harmonics, options, continuation):
        theta, stats = _solve(
            ca,
            initial,
            names,
            stage,
            (theta, theta0, lo, hi),
            count,
            (harmonics, options, max_iter, tol, jacobian),
        )
        iterations += int(stats.get("iter_count", 0))
    mount = mount_at(initial, names, theta)
    checks = tuple(t.check(mount, harmonics, options) for t in targets)
    violated = tuple(c.text for c in checks if not c.satisfied)
    return TuneResult(
        mount=mount,
        initial=initial,
        design=names,
        targets=targets,
        checks=checks,
        feasible=not violated,
        violated=violated,
        converged=bool(stats.get("success", False)),
        status=str(stats.get("return_status", "unknown")),
        iterations=iterations,
        evaluations=count[0],
        harmonics=int(harmonics),
        options=options,
    )
