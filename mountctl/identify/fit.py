"""Identification: the mount parameters that reproduce a measured dynamic-stiffness table.

Least squares with equal weights on ln|K*| and on the loss angle in radians (and, when the
table has the chamber pressure, on the log pressure amplitude with the weight w_p, see
:mod:`~mountctl.identify.residuals`), over the fields named ``free`` in log-parameters
theta = ln p:

.. math::

    \\min_\\theta \\sum_j \\left(\\ln|K^*_j(\\theta)| - \\ln|K^*_j|_{meas}\\right)^2
        + \\left(\\delta_j(\\theta) - \\delta_{j,meas}\\right)^2
        + w_p^2 \\left(\\ln|P_{1,j}(\\theta)| - \\ln|P_{1,j}|_{meas}\\right)^2

solved by a bounded trust-region Gauss-Newton / Levenberg-Marquardt iteration
(:func:`scipy.optimize.least_squares`, ``method="trf"``) on the multi-harmonic balance, with
the exact Jacobian through the balance (``jacobian="exact"``, taken by the default ``"auto"``
where it covers the mount's model: the implicit
function theorem on the balance residual, :mod:`~mountctl.identify.gradients`, the laws'
derivatives by CasADi) or central differences in ln p (``jacobian="fd"``, 2 p more balances
per Jacobian, kept for comparison). scipy's least squares rather than a CasADi Gauss-Newton:
the balance is a NumPy Newton outside CasADi's graph, so CasADi could only call it back, while
``least_squares`` takes the exact Jacobian directly and brings the bounds, the trust region and
the termination tests; the problem is a small, dense, well-scaled least squares whose
Gauss-Newton Hessian J^T J is also what the covariance needs.

The statistics (:mod:`~mountctl.identify.fit_statistics`): the covariance of theta is
s^2 (J^T J)^-1 with s^2 = RSS / (n - p) (n residuals, p parameters); the 95 % intervals are
exp(theta +- t sigma), Student's t with n - p degrees of freedom. Directions whose singular
value of J is below 1e-6 of the largest cannot be fixed by the data; the parameters that take
part in them are named in ``.unidentifiable`` and get no interval. A parameter that ends on
one of its bounds (within 1e-6 of ln(high / low)) is no stationary point of the least
squares, so the Gaussian interval says nothing about it: it is named in ``.at_bound`` with a
:class:`~mountctl.identify.fit_statistics.BoundWarning`, gets a NaN interval, and the
statistics of the others are those with it held fixed on the bound.

On data without scatter the residual is the model's own truncation (the harmonics left out of
the balance), and the intervals above are then far too narrow: the fit is repeated at a
higher H' (2 H + 1 by default) from its optimum, and each interval is widened by the shift
of its parameter (:func:`~mountctl.identify.fit_statistics.widen_intervals`); the statistical
intervals are kept in ``.statistical_intervals``. The misfit is given in the user's terms
(RMS % of |K*| and degrees of loss angle) and compared with the data's scatter about a smooth
curve (a :class:`~mountctl.identify.fit_statistics.MisfitWarning` when it is more than twice
that), and the monomials of the parameters that the data determine are named from the
Jacobian's singular vectors (``.combinations``, e.g. ``track_length / track_area`` when
only their ratio is fixed).
"""

from __future__ import annotations

import dataclasses
import math
import warnings
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from scipy import optimize

from .._validate import MAX_HARMONICS, harmonics_count, iteration_limit
from ..io.tables import StiffnessTable
from ..mount.channels import mount_plant
from ..mount.params import HydraulicMount
from ..mount.stiffness import _unstable_points, dynamic_stiffness
from ..nonlinear.harmonic_balance import HBOptions, hb_options, solve_periodic
from ..warnings import UnstableOrbitWarning, limits_expected, warn_unstable, warn_validity
from .fit_statistics import (
    BoundWarning,
    MisfitWarning,
    at_bound,
    data_scatter,
    held_statistics,
    identifiable_combinations,
    misfit,
    widen_intervals,
)
from .model import check_free, mount_at
from .residuals import TableResiduals

__all__ = [
    "AUTO_ROUNDS",
    "BoundWarning",
    "FitResult",
    "MisfitWarning",
    "fit_mount",
    "row_harmonics",
]

_SPREAD = 20.0  # default bounds: a factor 20 either side of the start
_LOSS_FACTORS = {"eta_rubber", "eta_bulge", "eta_horizontal"}
_MISFIT = 2.0  # a misfit beyond this many times the data's scatter is warned about


@dataclass(frozen=True, eq=False)
class FitResult:
    """A fitted mount with its statistics.

    Parameters
    ----------
    mount : HydraulicMount
        The fitted mount (the fields not in ``free`` as in ``initial``).
    initial : HydraulicMount
        The starting mount.
    free : tuple of str
        The fitted fields.
    data : StiffnessTable
        The measured table (SI units).
    harmonics : int
        Harmonics balanced (``harmonics="auto"``: the largest of ``point_harmonics``).
    residuals : ndarray (2 n + n_p,)
        Model minus measurement: ln|K*| (first n), loss angle in rad (next n) and, with a
        fitted pressure, w_p times ln|P_1| at the n_p points of positive amplitude.
    jacobian : ndarray (2 n + n_p, p)
        d residuals / d ln p at the optimum.
    covariance : ndarray (p, p)
        Covariance of the fitted parameters, SI units squared (NaN rows for unidentifiable
        parameters and those at a bound).
    intervals : dict
        name -> (low, high), 95 %, SI units, the model's truncation included (the
        statistical half-width in ln p plus the shift at ``truncation_harmonics``); (0, inf)
        for an unidentifiable parameter, (NaN, NaN) for one at a bound.
    correlation : ndarray (p, p)
        Correlation matrix of the parameters (NaN rows as ``covariance``).
    singular_values : ndarray (p - len(at_bound),)
        Singular values of the scaled Jacobian (d residuals / d ln p) of the parameters off
        their bounds, descending.
    unidentifiable : tuple of str
        Parameters in the directions the data cannot fix.
    rss : float
        Residual sum of squares.
    converged : bool
        Whether the bounded least-squares iteration met its tolerance (an optimum on a bound
        counts; see ``at_bound``).
    message : str
        The iteration's termination message.
    nfev : int
        Model evaluations (harmonic balances solved), the truncation refit's and the
        Jacobians' included (none more for an exact Jacobian, 2 p for central differences).
    options : HBOptions or None
        Harmonic-balance options.
    jacobian_method : str
        ``"exact"`` or ``"fd"``.
    pressure_weight : float
        w_p of the pressure residuals (0 or no pressure column: not fitted).
    at_bound : tuple of str
        Parameters that ended on a bound (within 1e-6 of ln(high / low)); their intervals
        are NaN and the others' statistics hold them fixed.
    statistical_intervals : dict
        name -> (low, high), 95 %, from the residual alone (without the truncation).
    truncation_harmonics : int
        H' of the refit that measures the truncation (0: not measured).
    truncation_shift : dict
        name -> ln p_H' - ln p_H (about the relative change of the parameter).
    truncation_exceeds : tuple of str
        The parameters whose truncation shift exceeds their statistical interval's
        half-width (their interval is mostly the truncation).
    rms_stiffness_percent : float
        RMS misfit of |K*|, % (from ln|K*|).
    rms_loss_angle_deg : float
        RMS misfit of the loss angle, degrees.
    scatter_stiffness_percent, scatter_loss_angle_deg : float
        The data's scatter about a smooth curve (NaN when it cannot be estimated).
    misfit_exceeds_scatter : bool
        Whether a misfit is more than twice the data's scatter (a
        :class:`~mountctl.identify.fit_statistics.MisfitWarning` was issued).
    combinations : tuple of (str, float, (float, float))
        Monomials of the unidentifiable or strongly correlated parameters that the data
        determine, e.g. ``track_length / track_area``, with value and 95 % interval
        (:func:`~mountctl.identify.fit_statistics.identifiable_combinations`).
    point_harmonics : ndarray of int (n,) or None
        ``harmonics="auto"``: the H each table row was fitted with (1 for the linear rows),
        chosen per point on the fitted mount; None for a fixed H.
    """

    mount: HydraulicMount
    initial: HydraulicMount
    free: tuple
    data: StiffnessTable
    harmonics: int
    residuals: np.ndarray
    jacobian: np.ndarray
    covariance: np.ndarray
    intervals: dict
    correlation: np.ndarray
    singular_values: np.ndarray
    unidentifiable: tuple
    rss: float
    converged: bool
    message: str
    nfev: int
    options: HBOptions | None = None
    jacobian_method: str = "exact"
    pressure_weight: float = 0.0
    at_bound: tuple = ()
    statistical_intervals: dict | None = None
    truncation_harmonics: int = 0
    truncation_shift: dict | None = None
    truncation_exceeds: tuple = ()
    rms_stiffness_percent: float = math.nan
    rms_loss_angle_deg: float = math.nan
    scatter_stiffness_percent: float = math.nan
    scatter_loss_angle_deg: float = math.nan
    misfit_exceeds_scatter: bool = False
    combinations: tuple = ()
    point_harmonics: np.ndarray | None = None

    def __repr__(self) -> str:
        params = []
        for name in self.free:
            low, high = self.intervals[name]
            value = getattr(self.mount, name)
            digits = interval_digits(value, low, high)
            params.append(
                f"{name}={value:.{max(6, digits)}g} [{low:.{digits}g}, {high:.{digits}g}]"
            )
        lines = [
            ", ".join(params),
            f"converged={self.converged}, rss={self.rss:.4g}, nfev={self.nfev}, "
            f"harmonics={self.harmonics}, points={len(self.data)}, "
            f"jacobian_method={self.jacobian_method!r}",
            f"rms misfit {self.rms_stiffness_percent:.3g} % of |K*|, "
            f"{self.rms_loss_angle_deg:.3g} deg of loss angle",
        ]
        if self.truncation_exceeds:
            lines.append(
                f"truncation (H = {self.truncation_harmonics}) exceeds the statistical "
                f"interval of {self.truncation_exceeds}"
            )
        for text, value, (low, high) in self.combinations:
            digits = interval_digits(value, low, high)
            lines.append(f"determined: {text} = {value:.{digits}g} [{low:.{digits}g}, "
                         f"{high:.{digits}g}]")  # fmt: skip
        if self.at_bound:
            lines.append(f"at_bound={self.at_bound}")
        if self.unidentifiable:
            lines.append(f"unidentifiable={self.unidentifiable}")
        if not self.stable.all():
            lines.append(
                f"unstable periodic orbit at {int((~self.stable).sum())} of {len(self.data)} "
                f"rows (largest multiplier {np.nanmax(self.max_multiplier):.3g})"
            )
        return f"{type(self).__name__}(" + ",\n    ".join(lines) + ")"

    @property
    def values(self) -> dict:
        """name -> fitted value, SI units."""
        return {n: float(getattr(self.mount, n)) for n in self.free}

    @property
    def predicted_magnitude(self) -> np.ndarray:
        """The fitted |K*| at the table's points, N/m."""
        n = len(self.data)
        return self.data.magnitude * np.exp(self.residuals[:n])

    @property
    def predicted_loss_angle(self) -> np.ndarray:
        """The fitted loss angle at the table's points, degrees."""
        n = len(self.data)
        return self.data.loss_angle + np.degrees(self.residuals[n : 2 * n])

    @property
    def predicted_pressure(self) -> np.ndarray | None:
        """The fitted first-harmonic pressure amplitude, Pa (NaN where not fitted), or None."""
        n = len(self.data)
        if self.data.pressure is None or self.residuals.size == 2 * n:
            return None
        out = np.full(n, np.nan)
        rows = self.data.amplitude > 0
        out[rows] = self.data.pressure[rows] * np.exp(
            self.residuals[2 * n :] / self.pressure_weight
        )
        return out

    @cached_property
    def responses(self) -> tuple:
        """The fitted mount's response at the table's points: per amplitude of the table
        (0: the linear rows), the rows (bool mask over the table) and the
        :class:`~mountctl.mount.results.DynamicStiffnessResult` at their frequencies.
        Computed on first use (one balance per amplitude) and kept."""
        out = []
        with limits_expected():  # reported by fit_mount, row by row
            warnings.simplefilter("ignore", UnstableOrbitWarning)
            for amp in self.data.amplitudes:
                rows = self.data.amplitude == amp
                res = dynamic_stiffness(
                    self.mount, self.data.freq[rows], None if amp == 0 else [amp],
                    self.harmonics, options=self.options,
                )  # fmt: skip
                out.append((rows, res))
        return tuple(out)

    def _per_row(self, values) -> np.ndarray:
        """One value per table row from each response's first (only) amplitude:
        ``values(result)`` of shape (1, n_rows_of_that_amplitude)."""
        parts = [(rows, np.asarray(values(res))[0]) for rows, res in self.responses]
        out = np.empty(len(self.data), dtype=parts[0][1].dtype)
        for rows, v in parts:
            out[rows] = v
        return out

    @property
    def validity(self) -> dict:
        """Where the fitted mount passes a limit of its model at the table's points: one mask
        per kind of :attr:`mountctl.mount.DynamicStiffnessResult.validity` (bool per row;
        the linear rows can pass only the quasi-steady track's limit), from
        :attr:`responses`."""
        kinds = self.responses[0][1].validity
        return {k: self._per_row(lambda r, k=k: r.validity[k]).astype(bool) for k in kinds}

    @property
    def stable(self) -> np.ndarray:
        """Whether the fitted mount's periodic orbit at each table row is stable (bool per
        row: every Floquet multiplier inside the unit circle; True for the linear rows),
        from :attr:`responses`."""
        return self._per_row(lambda r: r.stable).astype(bool)

    @property
    def max_multiplier(self) -> np.ndarray:
        """The largest Floquet multiplier modulus of the fitted mount's orbit at each table
        row (NaN for the linear rows, which have none)."""
        return self._per_row(lambda r: r.max_multiplier).astype(float)

    @property
    def unstable(self) -> tuple:
        """The rows whose fitted orbit is unstable, as text in mm and Hz (``"X = 1 mm, 140 Hz
        (fold, multiplier 1.43)"``), in the order of the table's amplitudes."""
        return tuple(p for _, res in self.responses for p in _unstable_points(res))

    @property
    def cavitation(self) -> np.ndarray:
        """Where the fitted mount's chamber falls below the vapour pressure (or, under
        ``cavitation="model"``, reaches its floor) at the table's points (bool, False for the
        linear rows): points the incompressible model fits beyond its validity
        (``validity["cavitation"]``)."""
        return self.validity["cavitation"]


def interval_digits(value, low, high) -> int:
    """Significant digits that show an interval's ends apart (4 at least, 12 at most).

    Parameters
    ----------
    value, low, high : float
        The value and its interval.

    Returns
    -------
    int
    """
    width = abs(high - low)
    if not (math.isfinite(width) and width > 0 and math.isfinite(value) and value != 0):
        return 4
    return int(min(12, max(4, math.ceil(math.log10(abs(value) / width)) + 2)))


def _bounds(initial, names, bounds):
    bounds = dict(bounds or {})
    unknown = [k for k in bounds if k not in names]
    if unknown:
        raise ValueError(f"bounds for {unknown[0]!r}, which is not free {names}")
    lo, hi = [], []
    for n in names:
        p0 = float(getattr(initial, n))
        low, high = bounds.get(n, (p0 / _SPREAD, p0 * _SPREAD))
        if n in _LOSS_FACTORS:
            high = min(high, 0.999)
        if not 0 < low < high:
            raise ValueError(f"bounds of {n!r} must satisfy 0 < low < high, got {(low, high)}")
        if not low <= p0 <= high:
            raise ValueError(f"{n!r} starts at {p0!r}, outside its bounds {(low, high)}")
        lo.append(math.log(low))
        hi.append(math.log(high))
    return np.array(lo), np.array(hi)


def fit_mount(
    data: StiffnessTable,
    initial: HydraulicMount,
    free,
    bounds=None,
    harmonics: int = 7,
    *,
    options: HBOptions | None = None,
    max_iter: int = 50,
    jacobian: str = "auto",
    pressure_weight: float = 1.0,
    truncation_harmonics: int | None = None,
) -> FitResult:
    """Fit the ``free`` fields of a hydraulic mount to a measured dynamic-stiffness table.

    Parameters
    ----------
    data : StiffnessTable
        The measured table (from :func:`mountctl.io.read_stiffness_csv`): frequency (Hz),
        zero-to-peak amplitude (m; 0 for the small-amplitude linear limit), |K*| = |F1/X1|
        (N/m), loss angle (degrees).
    initial : HydraulicMount
        The start; the fields not in ``free`` stay at its values.
    free : sequence of str or str
        The fitted fields (comma-separated in a string), e.g. ``k_rubber``, ``eta_rubber``,
        ``k_bulge``, ``track_length``, ``track_area``, ``minor_loss``, and ``friction`` when it
        is a constant number. Each must start positive.
    bounds : dict, optional
        name -> (low, high), SI units; by default a factor 20 either side of the start (loss
        factors below 0.999).
    harmonics : int or "auto"
        Harmonics balanced in the model (7 reproduces a time integration to about 2e-4).
        ``"auto"``: each row at its own H, the first odd H at which its K* changes from
        H - 2 by less than ``options.harmonic_tolerance``
        (:func:`~mountctl.nonlinear.harmonic_balance.solve_periodic`), chosen on the start and
        chosen again on the optimum (refitted while a row's H grows, at most
        :data:`AUTO_ROUNDS` times); the truncation refit then takes 2 H + 1 per row.
    options : HBOptions, optional
        Harmonic-balance options.
    max_iter : int
        Largest number of model evaluations of the least-squares iteration (>= 1).
    jacobian : {"auto", "exact", "fd"}
        The exact Jacobian through the harmonic balance (for the quasi-steady track with
        flagged cavitation and the fields of :data:`~mountctl.mount.two_port.NUMBER_FIELDS`), or
        central differences in ln p; ``"auto"`` (the default) takes the exact one where it
        covers the mount and the free fields, differences otherwise (the method used is
        the result's ``jacobian_method``).
    pressure_weight : float
        Weight w_p of the log pressure residuals when ``data`` has the chamber pressure (1:
        a 1 % pressure error counts as a 1 % stiffness error; 0: the pressure is not
        fitted). Only points of positive amplitude carry a pressure.
    truncation_harmonics : int, optional
        H' > ``harmonics`` of the refit that measures the model's truncation error, which
        widens the intervals; by default 2 H + 1 (at most 64, the limit of balanced
        harmonics; none at H = 64); 0 for none (the intervals are then the statistical ones).

    Returns
    -------
    FitResult
        ``.mount``, ``.residuals``, ``.covariance``, ``.intervals`` (95 %), ``.correlation``,
        ``.singular_values``, ``.unidentifiable``, ``.at_bound``.

    Warns
    -----
    BoundWarning
        For each parameter that ends on one of its bounds (named with the bound; its interval
        is NaN).
    MisfitWarning
        When the RMS misfit of |K*| or of the loss angle is more than twice the data's scatter
        about a smooth curve.
    ModelValidityWarning
        Once per kind, when the fitted mount passes a limit of its model at points of the
        table (named in mm and Hz): ``CavitationWarning`` where it cavitates (under
        ``cavitation="flag"``), ``FluidStrokeWarning``, ``QuasiSteadyTrackWarning`` and the
        others of :data:`mountctl.warnings.VALIDITY_WARNINGS` (the result's ``.validity``).
    UnstableOrbitWarning
        Once, naming the rows (mm, Hz), when the fitted mount's periodic orbit at a row of
        the table is unstable (the result's ``.stable`` per row, ``.max_multiplier``).

    Examples
    --------
    Fit the rubber and bulge stiffnesses of a mount to its own small-amplitude response
    (amplitude 0: the linear limit) from a start 30 % off:

    >>> import dataclasses, numpy as np
    >>> from mountctl.io import StiffnessTable
    >>> from mountctl.mount.presets import yim2002_mount
    >>> from mountctl.mount.stiffness import dynamic_stiffness
    >>> true = yim2002_mount()
    >>> f = np.linspace(2.0, 30.0, 15)
    >>> k = dynamic_stiffness(true, f)
    >>> data = StiffnessTable(f, 0 * f, k.magnitude[0], k.loss_angle[0])
    >>> start = dataclasses.replace(true, k_rubber=5e5, k_bulge=8e4)
    >>> fit = fit_mount(data, start, ["k_rubber", "k_bulge"])
    >>> fit.converged, round(fit.mount.k_rubber), round(fit.mount.k_bulge)
    (True, 393000, 110000)
    >>> fit.unidentifiable
    ()
    """
    if not isinstance(data, StiffnessTable):
        raise ValueError(f"data must be a StiffnessTable (read_stiffness_csv), got {data!r}")
    max_iter = iteration_limit(max_iter)
    names = check_free(initial, free)
    if 2 * len(data) <= len(names):
        raise ValueError(
            f"{len(data)} points give {2 * len(data)} residuals, too few for "
            f"{len(names)} parameters"
        )
    lo, hi = _bounds(initial, names, bounds)
    if np.any(data.magnitude <= 0):
        raise ValueError("measured |K*| must be positive")
    auto = isinstance(harmonics, str) and harmonics == "auto"
    if auto:
        if truncation_harmonics not in (None, 0) or isinstance(truncation_harmonics, bool):
            raise ValueError(
                "truncation_harmonics is 2 H + 1 per row under harmonics='auto' (or 0 for "
                f"none), got {truncation_harmonics!r}"
            )
        hrow = row_harmonics(initial, data, options)
        harmonics = int(hrow.max())
        h_check = 0 if truncation_harmonics == 0 else 1  # per row, below
    else:
        hrow = None
        harmonics = harmonics_count(harmonics)
    if auto:
        pass  # per row (2 H + 1), or none
    elif truncation_harmonics is None:  # 2 H + 1 within the limit; none at the limit itself
        h_check = min(2 * harmonics + 1, MAX_HARMONICS) if harmonics < MAX_HARMONICS else 0
    elif truncation_harmonics == 0 and not isinstance(truncation_harmonics, bool):
        h_check = 0
    else:
        h_check = harmonics_count(truncation_harmonics, "truncation_harmonics")
        if h_check <= harmonics:
            raise ValueError(
                f"truncation_harmonics must exceed harmonics = {harmonics} (or be 0), got "
                f"{truncation_harmonics!r}"
            )

    def residuals(h, method):
        if hrow is None:
            return TableResiduals(initial, names, data, h, options, method, pressure_weight)
        return _RowGroups(initial, names, data, h, options, method, pressure_weight)

    model = residuals(harmonics if hrow is None else hrow, jacobian)
    theta0 = np.log([float(getattr(initial, n)) for n in names])
    with limits_expected():  # the fitted mount's cavitation is warned about once, below
        sol = _least_squares(model, theta0, lo, hi, max_iter)
        extra = 0
        for _ in range(AUTO_ROUNDS - 1 if auto else 0):  # the optimum's H per row, again
            again = np.maximum(hrow, row_harmonics(mount_at(initial, names, sol.x), data,
                                                   options))  # fmt: skip
            if np.array_equal(again, hrow):
                break
            hrow, extra = again, extra + model.count
            model = residuals(hrow, model.method)
            sol = _least_squares(model, sol.x, lo, hi, max_iter)
        theta_high = sol.x
        if h_check:
            check = int(h_check) if hrow is None else np.minimum(2 * hrow + 1, MAX_HARMONICS)
            high = residuals(check, model.method)
            theta_high = _least_squares(high, sol.x, lo, hi, max(10, max_iter // 2)).x
            extra += high.count
    at = at_bound(names, sol, lo, hi)
    n = len(data)
    cov, stat_intervals, corr, sv, bad, rss = held_statistics(list(names), sol, at, (n, n))
    skip = set(bad) | {names[i] for i in at}
    intervals, shift, exceeds = widen_intervals(names, sol.x, theta_high, stat_intervals, skip)
    if not h_check:
        intervals, exceeds = dict(stat_intervals), ()
    rms_k, rms_d = misfit(sol.fun, n)
    scat_k, scat_d = data_scatter(data.freq, data.amplitude, np.log(data.magnitude),
                                  data.loss_angle)  # fmt: skip
    bad_fit = (rms_k > _MISFIT * scat_k) or (rms_d > _MISFIT * scat_d)  # NaN: False
    if bad_fit:
        warnings.warn(
            f"fit_mount: the fitted model misses the data by {rms_k:.3g} % of |K*| and "
            f"{rms_d:.3g} deg of loss angle (RMS), more than twice their scatter about a smooth "
            f"curve ({scat_k:.3g} %, {scat_d:.3g} deg): the model's laws or its fixed fields "
            "do not describe this mount, and the intervals assume they do",
            MisfitWarning,
            stacklevel=2,
        )
    off = [i for i in range(len(names)) if i not in at]
    combos = identifiable_combinations(
        [names[i] for i in off], sol.jac[:, off], sol.x[off], sol.fun, bad, shift, (n, n)
    )
    result = FitResult(
        mount=mount_at(initial, names, sol.x),
        initial=initial,
        free=names,
        data=data,
        harmonics=int(harmonics if hrow is None else hrow.max()),
        residuals=sol.fun,
        jacobian=sol.jac,
        covariance=cov,
        intervals=intervals,
        correlation=corr,
        singular_values=sv,
        unidentifiable=bad,
        rss=rss,
        converged=bool(sol.status > 0),
        message=str(sol.message),
        nfev=model.count + extra,
        options=options,
        jacobian_method=model.method,
        pressure_weight=model.weight if model.n_pressure else 0.0,
        at_bound=tuple(names[i] for i in at),
        statistical_intervals=stat_intervals,
        truncation_harmonics=int(
            0
            if not h_check
            else h_check
            if hrow is None
            else np.minimum(2 * hrow + 1, MAX_HARMONICS).max()
        ),
        truncation_shift=shift if h_check else {},
        truncation_exceeds=exceeds,
        rms_stiffness_percent=rms_k,
        rms_loss_angle_deg=rms_d,
        scatter_stiffness_percent=scat_k,
        scatter_loss_angle_deg=scat_d,
        misfit_exceeds_scatter=bool(bad_fit),
        combinations=combos,
        point_harmonics=hrow,
    )
    for kind, mask in result.validity.items():
        if kind == "cavitation" and initial.cavitation != "flag":
            continue  # the floor models it
        warn_validity(
            kind,
            [f"X = {1e3 * a:g} mm, {f:g} Hz" for f, a in zip(data.freq[mask],
                                                             data.amplitude[mask], strict=True)],
            "fit_mount (the fitted mount, at the table's points)",
        )  # fmt: skip
    warn_unstable(result.unstable, "fit_mount (the fitted mount, at the table's points)")
    return result


AUTO_ROUNDS = 3
"""Fits of ``fit_mount(harmonics="auto")`` at most: the start's H per row, then again while the
optimum needs a larger H somewhere."""


def row_harmonics(mount, data: StiffnessTable, options=None) -> np.ndarray:
    """Each table row's H by per-point harmonic convergence on ``mount`` (1: a linear row).

    Parameters
    ----------
    mount : HydraulicMount
    data : StiffnessTable
    options : HBOptions, optional
        Its ``harmonic_tolerance`` and ``max_harmonics`` apply.

    Returns
    -------
    ndarray of int (n,)
    """
    opts = dataclasses.replace(hb_options(options), stability=False)
    out = np.ones(len(data), int)
    rows = np.flatnonzero(data.amplitude > 0)
    if rows.size:
        w = np.zeros((1, rows.size, 2), complex)
        w[0, :, 1] = -1j * data.amplitude[rows]

        def where(_, j):
            return f"{data.freq[rows[j]]:g} Hz, X = {1e3 * data.amplitude[rows[j]]:g} mm"

        with limits_expected():
            sol = solve_periodic(mount_plant(mount), data.freq[rows], w, "auto", opts,
                                 describe=where)  # fmt: skip
        out[rows] = sol.point_harmonics[0]
    return out


class _RowGroups:
    """The residuals of a table whose rows are balanced with their own H: one
    :class:`~mountctl.identify.residuals.TableResiduals` per H, in the layout of one (ln|K*|
    of every row, the loss angles, the pressures of the positive-amplitude rows)."""

    def __init__(self, initial, names, data, hrow, options, jacobian, weight):
        self.parts = []
        n = len(data)
        pos = np.cumsum(data.amplitude > 0) - 1  # a pressure row's place among them
        has_p = data.pressure is not None and weight > 0
        for h in np.unique(hrow):
            idx = np.flatnonzero(hrow == h)
            sub = dataclasses.replace(data, **{
                k: getattr(data, k)[idx] for k in ("freq", "amplitude", "magnitude", "loss_angle")
            }, pressure=None if data.pressure is None else data.pressure[idx])  # fmt: skip
            model = TableResiduals(initial, names, sub, int(h), options, jacobian, weight)
            prow = idx[model.pressure_rows]
            place = np.concatenate([idx, n + idx, *([2 * n + pos[prow]] if has_p else [])])
            self.parts.append((model, place))
        self.size = 2 * n + (int(np.count_nonzero(data.amplitude > 0)) if has_p else 0)
        first = self.parts[0][0]
        self.method, self.weight = first.method, first.weight
        self.n_pressure = sum(m.n_pressure for m, _ in self.parts)

    @property
    def count(self) -> int:
        """Harmonic balances solved (one per group and evaluation)."""
        return sum(m.count for m, _ in self.parts)

    def __call__(self, theta):
        out = np.empty(self.size)
        for model, place in self.parts:
            out[place] = model(theta)
        return out

    def jacobian(self, theta):
        out = np.empty((self.size, np.size(theta)))
        for model, place in self.parts:
            out[place] = model.jacobian(theta)
        return out


def _least_squares(model, theta, lo, hi, max_iter):
    """The bounded trust-region least squares of ``model`` from ``theta``."""
    return optimize.least_squares(
        model,
        theta,
        jac=model.jacobian,
        bounds=(lo, hi),
        method="trf",
        x_scale=1.0,
        xtol=1e-10,
        ftol=1e-12,
        gtol=1e-10,
        max_nfev=max_iter,
    )
