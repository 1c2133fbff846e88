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
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from scipy import optimize

from .._validate import iteration_limit
from ..io.tables import StiffnessTable
from ..mount.params import HydraulicMount
from ..mount.stiffness import dynamic_stiffness
from ..nonlinear.harmonic_balance import HBOptions
from ..warnings import cavitation_expected
from .fit_statistics import BoundWarning, at_bound, held_statistics
from .model import check_free, mount_at
from .residuals import TableResiduals

__all__ = ["BoundWarning", "FitResult", "fit_mount"]

_SPREAD = 20.0  # default bounds: a factor 20 either side of the start
_LOSS_FACTORS = {"eta_rubber", "eta_bulge", "eta_horizontal"}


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
        Harmonics balanced.
    residuals : ndarray (2 n + n_p,)
        Model minus measurement: ln|K*| (first n), loss angle in rad (next n) and, with a
        fitted pressure, w_p times ln|P_1| at the n_p points of positive amplitude.
    jacobian : ndarray (2 n + n_p, p)
        d residuals / d ln p at the optimum.
    covariance : ndarray (p, p)
        Covariance of the fitted parameters, SI units squared (NaN rows for unidentifiable
        parameters and those at a bound).
    intervals : dict
        name -> (low, high), 95 %, SI units ((0, inf) for an unidentifiable parameter,
        (NaN, NaN) for one at a bound).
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
        Model evaluations (harmonic balances solved), including the Jacobians' (none more
        for an exact Jacobian, 2 p for central differences).
    options : HBOptions or None
        Harmonic-balance options.
    jacobian_method : str
        ``"exact"`` or ``"fd"``.
    pressure_weight : float
        w_p of the pressure residuals (0 or no pressure column: not fitted).
    at_bound : tuple of str
        Parameters that ended on a bound (within 1e-6 of ln(high / low)); their intervals
        are NaN and the others' statistics hold them fixed.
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

    def __repr__(self) -> str:
        params = []
        for name in self.free:
            low, high = self.intervals[name]
            params.append(f"{name}={getattr(self.mount, name):.6g} [{low:.4g}, {high:.4g}]")
        lines = [
            ", ".join(params),
            f"converged={self.converged}, rss={self.rss:.4g}, nfev={self.nfev}, "
            f"harmonics={self.harmonics}, points={len(self.data)}, "
            f"jacobian_method={self.jacobian_method!r}",
        ]
        if self.at_bound:
            lines.append(f"at_bound={self.at_bound}")
        if self.unidentifiable:
            lines.append(f"unidentifiable={self.unidentifiable}")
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
    def cavitation(self) -> np.ndarray:
        """Where the fitted mount's chamber falls below the vapour pressure (or, under
        ``cavitation="model"``, reaches its floor) at the table's points (bool, False for the
        linear rows): points the incompressible model fits beyond its validity. Computed on
        first use (a harmonic balance per amplitude) and kept."""
        out = np.zeros(len(self.data), bool)
        for amp in self.data.amplitudes:
            rows = self.data.amplitude == amp
            if amp > 0:
                with cavitation_expected():  # reported by the caller, point by point
                    res = dynamic_stiffness(
                        self.mount, self.data.freq[rows], [amp], self.harmonics,
                        options=self.options,
                    )  # fmt: skip
                out[rows] = res.cavitation[0]
        return out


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
    harmonics : int
        Harmonics balanced in the model (7 reproduces a time integration to about 2e-4).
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
    model = TableResiduals(initial, names, data, harmonics, options, jacobian, pressure_weight)

    theta0 = np.log([float(getattr(initial, n)) for n in names])
    sol = optimize.least_squares(
        model,
        theta0,
        jac=model.jacobian,
        bounds=(lo, hi),
        method="trf",
        x_scale=1.0,
        xtol=1e-10,
        ftol=1e-12,
        gtol=1e-10,
        max_nfev=max_iter,
    )
    at = at_bound(names, sol, lo, hi)
    cov, intervals, corr, sv, bad, rss = held_statistics(list(names), sol, at)
    return FitResult(
        mount=mount_at(initial, names, sol.x),
        initial=initial,
        free=names,
        data=data,
        harmonics=int(harmonics),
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
        nfev=model.count,
        options=options,
        jacobian_method=model.method,
        pressure_weight=model.weight if model.n_pressure else 0.0,
        at_bound=tuple(names[i] for i in at),
    )
