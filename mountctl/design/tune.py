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

The designs IPOPT and the checks try are built under :func:`~mountctl._fields.hints_silenced`:
their values are the optimizer's, and a value that looks like mm is hinted where the user
gave it (the initial mount, the spec), not at each trial point.

Whatever IPOPT reports, every target is then checked by an independent evaluation (a dense
frequency grid for a loss peak, a fresh |K*|, a finer speed grid for a force); a target it
misses is named in ``.violated`` and the result is marked infeasible (``.met = False``).

A target set that cannot be met inside the bounds has no solution to converge to, and IPOPT's
last iterate is then only where it stopped. The result is instead the least-violating design
found (no design meets the targets): among IPOPT's iterate of every stage, the initial design
and the designs of a grid over the bounds (each field at its low bound, its geometric mid-point
and its high bound, 3^n designs for n <= 3 fields, the 2^n corners for n <= 6), the one of
least violation, the sum over the targets of the checked miss in relative terms (|f_peak - f| /
f for a loss peak, (d - delta_max) / d for a smallest peak loss angle, ln(value / bound) for an
upper bound). ``.active_bounds`` names the fields that sit on a bound there and ``.best``
holds, per target, the check of the design that comes closest to that target alone: the best
value achievable within the bounds on the designs tried.
"""

from __future__ import annotations

import dataclasses
import itertools
import math
import warnings
from dataclasses import dataclass
from functools import cached_property

import casadi as ca
import numpy as np

from .._fields import hints_silenced
from .._results import runs
from .._validate import iteration_limit
from ..identify.fit import _bounds
from ..identify.model import FD_STEP, check_free, mount_at
from ..identify.residuals import resolve_jacobian
from ..mount.params import HydraulicMount
from ..mount.peaks import wide_peak
from ..mount.stiffness import _multiplier_text, _runs, _unstable_points, dynamic_stiffness
from ..nonlinear.harmonic_balance import HBOptions
from ..warnings import (
    UnstableOrbitWarning,
    limits_expected,
    warn_cavitation,
    warn_unstable,
    warn_validity,
)
from .target_gradients import exact_constraints
from .targets import LossPeakAt, MinPeakLossAngle, TransmittedForceBelow, _angles

__all__ = ["TuneResult", "tune_mount"]

_NONE_MEETS = "no design meets the targets"
# the verdict on a target set that no design tried meets

_CAVITATION_BAND = np.linspace(1.0, 40.0, 157)
# the frequencies (Hz) on which a tuned design's cavitation is checked


def _target_freq(target) -> np.ndarray:
    """The frequencies (Hz) at which a target of the mount's own stiffness is checked: a
    loss peak's and a stiffness bound's frequency, a peak loss angle's check grid."""
    if isinstance(target, MinPeakLossAngle):
        return target.check_freq
    return np.array([float(target.freq)])


def _amplitude(target) -> float:
    """A target's amplitude, m (0: the linear response)."""
    return float(getattr(target, "amplitude", 0.0) or 0.0)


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
    active_bounds : tuple of str
        The design fields on one of their bounds at ``mount``, each as
        ``"name at its lower bound 0.08"`` (SI units).
    best : tuple of TargetCheck
        Per target, the check of the design tried that comes closest to that target alone:
        the best value achievable within the bounds (``checks`` when every target is met).
    selected : str
        Where ``mount`` comes from: ``"ipopt"`` (the last stage's iterate), or, when the
        targets are not all met, the least-violation candidate (``"ipopt stage k"``,
        ``"initial"``, ``"bounds grid"``).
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
    active_bounds: tuple = ()
    best: tuple = ()
    selected: str = "ipopt"

    @cached_property
    def responses(self) -> tuple:
        """The tuned mount's responses the stability, validity and cavitation come from: per
        amplitude the targets name (0: the linear response), a
        :class:`~mountctl.mount.results.DynamicStiffnessResult` at the frequencies of its
        targets and, at a positive amplitude, on 1-40 Hz (0.25 Hz apart); per
        :class:`~mountctl.design.targets.TransmittedForceBelow`, the engine's response at
        the speeds of its check. Computed on first use (one harmonic balance each) and kept."""
        out = []
        own = [t for t in self.targets if not isinstance(t, TransmittedForceBelow)]
        with limits_expected():  # reported by tune_mount, once
            warnings.simplefilter("ignore", UnstableOrbitWarning)
            for amp in sorted({_amplitude(t) for t in own}):
                freq = [_target_freq(t) for t in own if _amplitude(t) == amp]
                freq = np.unique(np.concatenate([*freq, _CAVITATION_BAND if amp > 0 else []]))
                out.append(dynamic_stiffness(
                    self.mount, freq, [amp] if amp > 0 else None, self.harmonics,
                    options=self.options,
                ))  # fmt: skip
            out += [
                t.response(self.mount, self.harmonics, self.options)
                for t in self.targets
                if isinstance(t, TransmittedForceBelow)
            ]
        return tuple(out)

    @property
    def cavitation(self) -> dict:
        """amplitude (m) -> the frequencies (Hz) of 1-40 Hz (0.25 Hz apart) where the tuned
        mount's chamber falls below the vapour pressure (under ``cavitation="model"``: where
        its floor acts), at each positive amplitude the targets name (from
        :attr:`responses`)."""
        return {
            float(res.amplitude[0]): res.freq[
                np.asarray(res.cavitation[0], bool) & np.isin(res.freq, _CAVITATION_BAND)
            ]
            for res in self._stiffness
            if res.amplitude[0] > 0
        }

    @property
    def _stiffness(self) -> tuple:
        """The :attr:`responses` of the mount's own stiffness (not the engine's)."""
        return tuple(r for r in self.responses if hasattr(r, "stiffness"))

    @property
    def stable(self) -> bool:
        """Whether every periodic orbit of the tuned mount at its targets' points and over
        its cavitation band is stable (every Floquet multiplier inside the unit circle; the
        linear response is stable)."""
        return all(np.all(r.stable) for r in self.responses)

    @property
    def max_multiplier(self) -> float:
        """The largest Floquet multiplier modulus of the tuned mount's orbits at its targets'
        points and over its cavitation band (NaN when no orbit has them: linear targets
        only)."""
        top = np.concatenate([np.ravel(r.max_multiplier) for r in self.responses])
        return float(np.nanmax(top)) if np.isfinite(top).any() else math.nan

    @property
    def unstable(self) -> tuple:
        """The points of :attr:`responses` whose periodic orbit is unstable, as text in mm,
        Hz and rev/min: ``"X = 1 mm, 140 Hz (fold, multiplier 1.43)"``, ``"2500 rpm (fold,
        multiplier 1.2)"``."""
        out = []
        for r in self.responses:
            if hasattr(r, "stiffness"):
                out += _unstable_points(r)
                continue
            kind = r.instability
            out += [
                f"{r.rpm[j]:g} rpm ({kind[j]}, multiplier "
                f"{_multiplier_text(r.floquet_multipliers[j, 0])})"
                for j in np.flatnonzero(~r.stable)
            ]
        return tuple(out)

    @property
    def validity(self) -> dict:
        """kind -> where the tuned mount passes that limit of its model (the kinds of
        :attr:`mountctl.mount.results.DynamicStiffnessResult.validity` but cavitation, which
        :attr:`cavitation` holds) at its targets' points and over its cavitation band: a
        tuple of runs of neighbouring points in mm, Hz and rev/min (``"X = 1 mm at 9-14
        Hz"``, ``"9-14 Hz"`` for the linear response, ``"2500 rpm"``); only the kinds
        passed somewhere."""
        out = {}
        for r in self.responses:
            for kind, mask in r.validity.items():
                if kind == "cavitation" or not np.any(mask):
                    continue
                if hasattr(r, "stiffness"):
                    where = _runs(r, mask)
                else:
                    where = runs(r.rpm, mask, "rpm")
                out[kind] = (*out.get(kind, ()), *where)
        return out

    @property
    def stability_text(self) -> str:
        """One sentence on the tuned design's unstable orbits and the model limits it
        passes (user's units), or ''."""
        parts = []
        if not self.stable:
            shown = self.unstable
            more = f" and {len(shown) - 3} more" if len(shown) > 3 else ""
            parts.append(
                f"the tuned design's periodic orbit is unstable at {len(shown)} point(s): "
                f"{', '.join(shown[:3])}{more} (largest multiplier {self.max_multiplier:.3g})"
            )
        if self.validity:
            parts.append(
                "the tuned design goes beyond the model's limits (the answer there is "
                "outside the model's range): "
                + "; ".join(f"{k} at {', '.join(v)}" for k, v in self.validity.items())
            )
        return "; ".join(parts)

    @property
    def cavitation_text(self) -> str:
        """One sentence on the tuned design's cavitation (user's units: mm, Hz), or ''."""
        parts = [
            f"at X = {1e3 * a:g} mm from {f[0]:.4g} to {f[-1]:.4g} Hz ({f.size} of "
            f"{_CAVITATION_BAND.size} frequencies)"
            for a, f in self.cavitation.items()
            if f.size
        ]
        if not parts:
            return ""
        band = f"{_CAVITATION_BAND[0]:g}-{_CAVITATION_BAND[-1]:g} Hz"
        return (
            "the tuned design cavitates (chamber below the vapour pressure, beyond the "
            f"incompressible model) {'; '.join(parts)}, on {band}"
        )

    @property
    def met(self) -> bool:
        """Whether every target is met by the independent check (``feasible``)."""
        return self.feasible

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
        if not self.feasible:
            lines.append(f"{_NONE_MEETS}; the least-violating design found: {self.selected}")
            lines += [f"active bound: {b}" for b in self.active_bounds]
            lines += [f"best achievable: {c.summary}" for c in self.best]
        lines.append(
            f"stable={self.stable} (largest multiplier {self.max_multiplier:.3g}), "
            f"validity={list(self.validity)}"
        )
        return f"{type(self).__name__}(" + ",\n    ".join(lines) + ")"

    @property
    def values(self) -> dict:
        """name -> (initial, tuned) value, SI units."""
        return {
            n: (float(getattr(self.initial, n)), float(getattr(self.mount, n)))
            for n in self.design
        }

    @property
    def missed(self) -> int:
        """How many targets the independent check finds missed at ``mount``."""
        return sum(not c.satisfied for c in self.checks)

    @property
    def message(self) -> str:
        """One line: how many targets are met, or missed (each named), then the tuned
        design's unstable orbits and model limits (:attr:`stability_text`), if any."""
        n = len(self.targets)
        if self.feasible:
            text = f"{n} of {n} targets met (IPOPT: {self.status})"
        else:
            text = (
                f"{_NONE_MEETS}: {self.missed} of {n} targets missed by the least-violating "
                f"design found (IPOPT: {self.status}); missed: " + "; ".join(self.violated)
            )
        note = self.stability_text
        return f"{text}; {note}" if note else text


def _violation(check) -> float:
    """The relative miss of one checked target (0 when met; 1e3 when no value was found)."""
    t, v = check.target, check.value
    if check.satisfied:
        return 0.0
    if not math.isfinite(v):
        return 1e3
    if isinstance(t, LossPeakAt):
        return abs(v - t.freq) / t.freq
    if isinstance(t, MinPeakLossAngle):
        return max(0.0, (t.degrees - v) / abs(t.degrees)) if t.degrees else abs(v)
    bound = getattr(t, "bound", None)
    if bound and v > 0:
        return max(0.0, math.log(v / bound))
    return 1.0


def _grid(lo, hi):
    """ln p of the designs over the bounds: 3^n (low, mid, high) for n <= 3, else 2^n corners."""
    n = lo.size
    if n > 6:
        return []
    levels = [(a, 0.5 * (a + b), b) if n <= 3 else (a, b) for a, b in zip(lo, hi, strict=True)]
    return [np.array(x) for x in itertools.product(*levels)]


def _active(names, theta, lo, hi):
    out = []
    for n, x, a, b in zip(names, theta, lo, hi, strict=True):
        tol = 1e-6 * (b - a)
        if x - a <= tol:
            out.append(f"{n} at its lower bound {math.exp(a):.6g}")
        elif b - x <= tol:
            out.append(f"{n} at its upper bound {math.exp(b):.6g}")
    return tuple(out)


def _least_violation(candidates, initial, names, targets, harmonics, options):
    """The candidate of least summed violation and, per target, the best check found."""
    best_total, pick, pick_checks = math.inf, None, None
    per_target = [None] * len(targets)
    for label, theta in candidates:
        mount = mount_at(initial, names, theta)
        checks = [t.check(mount, harmonics, options) for t in targets]
        miss = [_violation(c) for c in checks]
        total = sum(miss)
        if total < best_total:
            best_total, pick, pick_checks = total, (label, theta), checks
        for i, (c, v) in enumerate(zip(checks, miss, strict=True)):
            if per_target[i] is None or v < per_target[i][0]:
                per_target[i] = (v, c)
    return pick, tuple(pick_checks), tuple(c for _, c in per_target)


def _stack(targets, mount, harmonics, options):
    parts = [t.constraints(mount, harmonics, options) for t in targets]
    return [np.concatenate([p[i] for p in parts]) for i in range(3)]


def _callbacks(ca, fun, jac, n, m, keep):
    """CasADi callbacks: ``fun(theta) -> g`` and its Jacobian ``jac(theta) -> (m, n)``.

    CasADi holds callbacks by a weak reference: every one created is appended to ``keep``,
    which the caller holds for the life of the solver."""

    class _Dense(ca.Callback):
        """``f(theta)`` as a dense ``shape`` matrix; inputs of ``sizes`` (theta first)."""

        def __init__(self, label, sizes, shape, f):
            ca.Callback.__init__(self)
            self._sizes, self._shape, self._f = sizes, shape, f
            self.construct(label, {})

        def get_n_in(self):
            return len(self._sizes)

        def get_n_out(self):
            return 1

        def get_sparsity_in(self, i):
            return ca.Sparsity.dense(self._sizes[i], 1)

        def get_sparsity_out(self, i):
            return ca.Sparsity.dense(*self._shape)

        def eval(self, arg):
            return [ca.DM(self._f(np.asarray(arg[0], float).ravel()))]

        def has_jacobian(self):
            return self._f is fun  # the constraints have one; their Jacobian has none

        def get_jacobian(self, name, inames, onames, opts):
            # inputs: theta and the nominal output g (unused)
            return _kept(_Dense("targets_jac", (n, m), (m, n), jac))

    def _kept(callback):
        keep.append(callback)
        return callback

    return _kept(_Dense("targets", (n,), (m, 1), fun))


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
        ``.mount``, ``.checks``, ``.feasible`` (``.met``), ``.violated``, ``.values``; when a
        target is missed, ``.mount`` is the least-violating design found (no design tried
        meets the targets, see the module docstring), with ``.active_bounds`` and ``.best``
        (the best value achievable per target); ``.cavitation`` where the tuned design
        cavitates; ``.stable``, ``.max_multiplier`` and ``.unstable``, the stability of its
        periodic orbits, and ``.validity``, the limits of its model it passes, both at its
        targets' points and over its cavitation band.

    Warns
    -----
    CavitationWarning
        Once, when the tuned design cavitates at a target's amplitude on 1-40 Hz (the
        designs IPOPT passes through are not warned about).
    UnstableOrbitWarning
        Once, naming the points, when a periodic orbit of the tuned design at its targets'
        points or over its cavitation band is unstable (a Floquet multiplier outside the
        unit circle: the mount does not stay on the orbit the targets were met on).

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
    iterates = []
    # designs on the way may cavitate or lose stability (the result is reported), and their
    # values are the optimizer's, not the user's: no unit hints for them
    with limits_expected(), hints_silenced():
        warnings.simplefilter("ignore", UnstableOrbitWarning)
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
            iterates.append(theta)
        mount = mount_at(initial, names, theta)
        checks = tuple(t.check(mount, harmonics, options) for t in targets)
        selected, best = "ipopt", checks
        if not all(c.satisfied for c in checks):
            candidates = [("ipopt", theta)]
            candidates += [(f"ipopt stage {k + 1}", x) for k, x in enumerate(iterates[:-1])]
            candidates += [("initial", theta0)] + [("bounds grid", x) for x in _grid(lo, hi)]
            (selected, theta), checks, best = _least_violation(
                candidates, initial, names, targets, harmonics, options
            )
            mount = mount_at(initial, names, theta)
    violated = tuple(c.text for c in checks if not c.satisfied)
    result = TuneResult(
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
        active_bounds=_active(names, theta, lo, hi),
        best=best,
        selected=selected,
    )
    hot = [f"X = {1e3 * a:g} mm, {f:g} Hz" for a, fs in result.cavitation.items() for f in fs]
    warn_cavitation(hot, "tune_mount (the tuned design)")
    for kind, where in result.validity.items():  # the other limits, as runs of points
        warn_validity(
            kind, where, "tune_mount (the tuned design)", runs=True, unit="run(s) of points"
        )
    warn_unstable(result.unstable, "tune_mount (the tuned design, at its targets' points)")
    return result
