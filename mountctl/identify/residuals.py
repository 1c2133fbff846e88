"""The residuals of a fit to a measured table and their Jacobian in ln p, exact or by differences.

The residual vector stacks, over the table's n points,

.. math::

    \\ln|K^*_j| - \\ln|K^*_j|_{meas}, \\qquad \\delta_j - \\delta_{j,meas}\\ (\\mathrm{rad}),
    \\qquad w_p \\left(\\ln|P_{1,j}| - \\ln|P_{1,j}|_{meas}\\right)

the last for the points of positive amplitude when the table has the chamber pressure: the
pressure amplitude in log (relative) form, so that with the default weight w_p = 1 a 1 %
pressure error counts as much as a 1 % stiffness error or 0.01 rad of loss angle.

``jacobian="exact"`` differentiates through the harmonic balance
(:func:`~mountctl.identify.gradients.stiffness_sensitivity`: one balance gives the residuals
and their Jacobian, the values those of the balance polished to round-off: at H = 1 the
AFT balance on the solver's samples, within about 1e-9 of the public solver's spline of the
describing function); ``"fd"`` takes central differences in ln p of the public
:func:`~mountctl.identify.model.predict` with the step :data:`~mountctl.identify.model.FD_STEP`
(2 p more balances per Jacobian), for comparison.
"""

from __future__ import annotations

import numpy as np

from .gradients import exact_coverage, stiffness_sensitivity
from .model import FD_STEP, mount_at, predict

__all__ = ["JACOBIANS", "TableResiduals", "resolve_jacobian"]

JACOBIANS = ("auto", "exact", "fd")


def resolve_jacobian(jacobian: str, mount, names) -> str:
    """The Jacobian method used for ``mount`` and ``names``: ``"exact"`` or ``"fd"``.

    Parameters
    ----------
    jacobian : {"auto", "exact", "fd"}
        ``"auto"``: exact where the sensitivities cover the mount's model and parameters
        (``mountctl.identify.gradients.exact_coverage``), central differences otherwise;
        ``"exact"`` raises where they do not.
    mount : HydraulicMount
        The starting mount.
    names : sequence of str
        The free parameters.

    Returns
    -------
    str
    """
    if jacobian not in JACOBIANS:
        raise ValueError(f"jacobian must be one of {JACOBIANS}, got {jacobian!r}")
    if jacobian == "fd":
        return "fd"
    reason = exact_coverage(mount, names)
    if reason is None:
        return "exact"
    if jacobian == "auto":
        return "fd"
    raise ValueError(f"jacobian='exact' is not available: {reason}")


class TableResiduals:
    """Residuals of the mounts ``mount_at(initial, names, theta)`` against a table.

    Parameters
    ----------
    initial : HydraulicMount
        The mount whose other fields are kept.
    names : tuple of str
        The fitted fields (theta = their logarithms).
    data : StiffnessTable
        The measured table.
    harmonics : int
        Harmonics balanced.
    options : HBOptions or None
        Harmonic-balance options.
    jacobian : {"auto", "exact", "fd"}
        How the Jacobian is taken (see :func:`resolve_jacobian`).
    pressure_weight : float
        w_p, the weight of the log pressure residuals (0: the pressure is not fitted).

    Attributes
    ----------
    count : int
        Harmonic balances solved (the model evaluations), Jacobians' included.
    """

    def __init__(self, initial, names, data, harmonics, options, jacobian, pressure_weight):
        jacobian = resolve_jacobian(jacobian, initial, names)
        if not (np.isfinite(pressure_weight) and pressure_weight >= 0):
            raise ValueError(f"pressure_weight must be >= 0, got {pressure_weight!r}")
        self.initial, self.names, self.data = initial, tuple(names), data
        self.harmonics, self.options, self.method = harmonics, options, jacobian
        self.weight = float(pressure_weight)
        self.count = 0
        self._cache = {}
        self.pressure_rows = np.zeros(len(data), bool)
        meas = [np.log(data.magnitude), np.radians(data.loss_angle)]
        if data.pressure is not None and self.weight > 0:
            rows = data.amplitude > 0
            zero = np.flatnonzero(rows & ~(data.pressure > 0))
            if zero.size:
                j = zero[0]
                raise ValueError(
                    f"row {j}: the pressure is {float(data.pressure[j])!r} Pa at amplitude "
                    f"{float(data.amplitude[j])!r} m; a fitted pressure amplitude must be positive"
                )
            self.pressure_rows = rows
            meas.append(self.weight * np.log(data.pressure[rows]))
        self.meas = np.concatenate(meas)

    @property
    def n_pressure(self) -> int:
        """Number of pressure residuals."""
        return int(self.pressure_rows.sum())

    def _mount(self, theta):
        try:
            return mount_at(self.initial, self.names, theta)
        except ValueError as exc:
            raise ValueError(f"the fit left the valid parameter set: {exc}") from None

    def _fd_values(self, theta):
        self.count += 1
        d = self.data
        lm, ang, lp = predict(
            self._mount(theta), d.freq, d.amplitude, self.harmonics, self.options, pressure=True
        )
        parts = [lm, ang]
        if self.n_pressure:
            parts.append(self.weight * lp[self.pressure_rows])
        return np.concatenate(parts) - self.meas

    def _exact(self, theta):
        key = np.asarray(theta, float).tobytes()
        if key not in self._cache:
            self.count += 1
            d = self.data
            s = stiffness_sensitivity(
                self._mount(theta), d.freq, d.amplitude, self.names, self.harmonics,
                self.options,
            )  # fmt: skip
            rel = s.d_stiffness / s.stiffness[:, None]
            vals = [np.log(np.abs(s.stiffness)), np.angle(s.stiffness)]
            jacs = [rel.real, rel.imag]
            if self.n_pressure:
                pr = s.pressure[self.pressure_rows]
                vals.append(self.weight * np.log(np.abs(pr)))
                jacs.append(self.weight * (s.d_pressure[self.pressure_rows] / pr[:, None]).real)
            self._cache = {key: (np.concatenate(vals) - self.meas, np.vstack(jacs))}
        return self._cache[key]

    def __call__(self, theta):
        """The residual vector at ``theta``."""
        if self.method == "exact":
            return self._exact(theta)[0]
        return self._fd_values(theta)

    def jacobian(self, theta):
        """d residuals / d theta at ``theta`` (rows as the residuals, one column per name)."""
        if self.method == "exact":
            return self._exact(theta)[1]
        theta = np.asarray(theta, float)
        cols = []
        for i in range(theta.size):
            step = np.zeros_like(theta)
            step[i] = FD_STEP
            cols.append(
                (self._fd_values(theta + step) - self._fd_values(theta - step)) / (2 * FD_STEP)
            )
        return np.column_stack(cols)
