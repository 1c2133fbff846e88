"""The model side of identification and tuning: a mount's predicted |K*| and loss angle at the
operating points of a table, and the map between a parameter vector and a mount.

Parameters are carried as their natural logarithms (every fitted field is positive), so that
one step size and one trust region suit a stiffness of 4e5 N/m and a track area of 9e-6 m^2
alike, and the Jacobian is the scaled (relative) sensitivity.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from .._fields import hints_silenced
from ..mount.params import HydraulicMount
from ..mount.stiffness import dynamic_stiffness
from ..nonlinear.harmonic_balance import HBOptions

__all__ = ["FD_STEP", "check_free", "mount_at", "predict"]

FD_STEP = 5e-4
"""Central-difference step in ln(parameter): (solver tolerance 1e-10)^(1/3), the step that
balances the O(h^2) truncation against the O(tol/h) solver noise (both about 2.5e-7)."""

_FIELDS = {f.name for f in dataclasses.fields(HydraulicMount)}
_NOT_FITTED = {"decoupler", "density", "viscosity", "static_pressure", "vapour_pressure"}


def check_free(initial: HydraulicMount, free) -> tuple[str, ...]:
    """The names of ``free`` as a tuple, each a positive number field of ``initial``.

    Parameters
    ----------
    initial : HydraulicMount
        The starting mount.
    free : sequence of str or str
        Field names (comma-separated in a string).

    Returns
    -------
    tuple of str
    """
    if not isinstance(initial, HydraulicMount):
        raise ValueError(f"initial must be a HydraulicMount, got {initial!r}")
    names = tuple(free.split(",")) if isinstance(free, str) else tuple(free)
    names = tuple(n.strip() for n in names)
    if not names:
        raise ValueError("free names no parameter")
    for n in names:
        if n not in _FIELDS:
            raise ValueError(f"unknown parameter {n!r}; HydraulicMount fields: {sorted(_FIELDS)}")
        if n in _NOT_FITTED:
            raise ValueError(f"{n!r} cannot be fitted here")
        v = getattr(initial, n)
        if isinstance(v, str):
            raise ValueError(f"{n!r} is the model {v!r}; give a constant number to fit it")
        if not v > 0:
            raise ValueError(f"{n!r} starts at {v!r}; a fitted parameter must start positive")
    if len(set(names)) != len(names):
        raise ValueError(f"free names a parameter twice: {names}")
    return names


def mount_at(initial: HydraulicMount, names, theta) -> HydraulicMount:
    """``initial`` with the fields ``names`` set to exp(theta).

    Parameters
    ----------
    initial : HydraulicMount
        The mount whose other fields are kept.
    names : sequence of str
        The fields set.
    theta : sequence of float
        Their natural logarithms (of the SI values).

    Returns
    -------
    HydraulicMount
    """
    values = {n: float(math.exp(t)) for n, t in zip(names, theta, strict=True)}
    with hints_silenced():  # values the optimizer chose, not a user's: no unit hints
        return dataclasses.replace(initial, **values)


def predict(
    mount, freq, amplitude, harmonics: int, options: HBOptions | None = None, *, pressure=False
):
    """ln|K*| and the loss angle (rad) of ``mount`` at the points (freq, amplitude).

    Points of zero amplitude take the linear (small-amplitude) response; the others one
    harmonic balance over the grid of their distinct amplitudes and frequencies.

    Parameters
    ----------
    mount : HydraulicMount
        The mount.
    freq : ndarray
        Frequencies, Hz (> 0 where the amplitude is > 0).
    amplitude : ndarray
        Zero-to-peak amplitudes, m (0: linear).
    harmonics : int
        Harmonics balanced.
    options : HBOptions, optional
        Harmonic-balance options.
    pressure : bool
        Also ln(|P_1| / Pa), the first harmonic of the chamber pressure (NaN at zero
        amplitude).

    Returns
    -------
    log_magnitude, loss_angle : ndarray
        ln(|K*| / (N/m)) and arg K*, rad, one per point (and log_pressure with
        ``pressure=True``).
    """
    freq = np.asarray(freq, float)
    amplitude = np.asarray(amplitude, float)
    k = np.empty(freq.size, complex)
    p1 = np.full(freq.size, np.nan)
    lin = amplitude == 0
    if lin.any():
        k[lin] = dynamic_stiffness(mount, freq[lin]).stiffness[0]
    nl = ~lin
    if nl.any():
        fu, fi = np.unique(freq[nl], return_inverse=True)
        au, ai = np.unique(amplitude[nl], return_inverse=True)
        res = dynamic_stiffness(mount, fu, au, harmonics=harmonics, options=options)
        k[nl] = res.stiffness[ai, fi]
        p1[nl] = np.abs(res.pressure_gain[ai, fi]) * amplitude[nl]
    if pressure:
        with np.errstate(divide="ignore"):
            return np.log(np.abs(k)), np.angle(k), np.log(p1)
    return np.log(np.abs(k)), np.angle(k)
