"""Warnings and small records shared by the controlled mounts' computations.

A filter that diverges, an actuator past its rated current, voltage or stroke, and a closed
loop that is not stable are each named with the quantity that left its bounds.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np

__all__ = [
    "ActuatorLimitWarning",
    "DesignSpecWarning",
    "FilterDivergenceWarning",
    "LimitEvents",
    "UnstableLoopError",
    "UnstableLoopWarning",
    "amplitude_limits",
    "limit_events",
]


class FilterDivergenceWarning(UserWarning):
    """An adaptive filter's weights grew without bound (the message names order and phase)."""


class ActuatorLimitWarning(UserWarning):
    """An actuator reached its rated current, voltage or stroke (the message names which)."""


class UnstableLoopWarning(UserWarning):
    """A closed loop is unstable, so its classical margins mean nothing (the message says so)."""


class DesignSpecWarning(UserWarning):
    """A synthesis did not meet its weighted specification (the message names gamma)."""


class UnstableLoopError(ValueError):
    """A closed loop has a pole in the right half-plane (the message names it, in Hz)."""


@dataclass(frozen=True, eq=False)
class LimitEvents:
    """Where an actuator's signals reach their limits during a run.

    Attributes
    ----------
    limits : dict
        ``{signal: limit}``: ``"current"`` (A), ``"voltage"`` (V), ``"stroke"`` (m).
    peaks : dict
        ``{signal: max |value|}`` over the run.
    first_time : dict
        ``{signal: time (s) of the first sample at or past the limit, or None}``.
    fraction : dict
        ``{signal: fraction of samples at or past the limit}``.
    """

    limits: dict
    peaks: dict
    first_time: dict
    fraction: dict

    @property
    def any(self) -> bool:
        """True if any signal reached its limit."""
        return any(t is not None for t in self.first_time.values())

    def describe(self) -> str:
        """One line per signal that reached its limit."""
        return "; ".join(
            f"{quantity_name(k)} peak {quantity_value(k, self.peaks[k])} >= limit "
            f"{quantity_value(k, self.limits[k])} first at "
            f"{self.first_time[k]:.3g} s ({100 * self.fraction[k]:.1f} % of samples)"
            for k, t in self.first_time.items()
            if t is not None
        )


_QUANTITY = {"voltage": ("drive voltage", "V", 1.0), "current": ("coil current", "A", 1.0),
             "stroke": ("piston stroke", "mm", 1e3)}  # fmt: skip


def quantity_name(q: str) -> str:
    """``"stroke (piston stroke, mm)"``: an actuator signal named with the unit it is told in."""
    name, unit, _ = _QUANTITY.get(q, (q, "", 1.0))
    return f"{q} ({name}, {unit})" if unit else q


def quantity_value(q: str, value: float) -> str:
    """An actuator signal's value (SI) in the unit it is told in, ``"1.76"`` for 1.76 mm."""
    return f"{value * _QUANTITY.get(q, (q, '', 1.0))[2]:.3g}"


def limit_events(time, signals: dict, limits: dict) -> LimitEvents:
    """Where each signal reaches its limit (|value| >= limit).

    Parameters
    ----------
    time : array_like
        s.
    signals : dict
        ``{name: samples}`` (A, V, m).
    limits : dict
        ``{name: limit}`` in the same units (> 0).

    Returns
    -------
    LimitEvents

    Examples
    --------
    >>> ev = limit_events([0.0, 1.0, 2.0], {"voltage": [1.0, 12.0, 3.0]}, {"voltage": 12.0})
    >>> ev.any, ev.first_time["voltage"]
    (True, 1.0)
    """
    t = np.asarray(time, dtype=float)
    peaks, first, frac = {}, {}, {}
    for name, lim in limits.items():
        x = np.abs(np.asarray(signals[name], dtype=float))
        hit = x >= lim * (1 - 1e-12)
        peaks[name] = float(x.max(initial=0.0))
        first[name] = float(t[np.argmax(hit)]) if hit.any() else None
        frac[name] = float(hit.mean()) if x.size else 0.0
    return LimitEvents(dict(limits), peaks, first, frac)


def amplitude_limits(amplitudes: dict, actuator, where, caller: str, *, warn: bool = True):
    """Where steady harmonic amplitudes pass the actuator's limits; warn naming them.

    Parameters
    ----------
    amplitudes : dict
        ``{"voltage" | "current" | "stroke": array}`` of first-harmonic amplitudes (V, A, m),
        all of one shape.
    actuator : VoiceCoil
        Its ``max_voltage``, ``max_current`` and ``max_stroke``.
    where : callable
        ``where(index) -> str``: names the point of an array index (a tuple).
    caller : str
        Named in the warning.
    warn : bool
        Give an :class:`ActuatorLimitWarning` when any point passes a limit.

    Returns
    -------
    dict
        ``{quantity: bool array}``, True where the amplitude exceeds the limit.
    """
    lim = {"voltage": actuator.max_voltage, "current": actuator.max_current,
           "stroke": actuator.max_stroke}  # fmt: skip
    over = {q: np.abs(np.asarray(a)) > lim[q] for q, a in amplitudes.items()}
    lines = []
    for q, mask in over.items():
        if mask.any():
            idx = [tuple(i) for i in np.argwhere(mask)]
            peak = np.abs(np.asarray(amplitudes[q])).max()
            pts = ", ".join(where(i) for i in idx[:4]) + (" ..." if len(idx) > 4 else "")
            lines.append(f"{quantity_name(q)} up to {quantity_value(q, peak)} > limit "
                         f"{quantity_value(q, lim[q])} at {len(idx)} points: {pts}")  # fmt: skip
    if warn and lines:
        warnings.warn(
            f"{caller}: the steady state asks the actuator past its limits (the linear loop "
            f"ignores them): {'; '.join(lines)}",
            ActuatorLimitWarning,
            stacklevel=3,
        )
    return over
