"""Small validation helpers shared by the parameter sets and the solvers."""

from __future__ import annotations

import math
import numbers
from dataclasses import fields

import numpy as np

__all__: list[str] = []


def _number(name: str, value) -> float:
    """A real number (not a string, not a bool) as float."""
    if isinstance(value, bool | np.bool_) or not isinstance(value, numbers.Real):
        raise ValueError(f"{name} must be a real number (SI units), got {value!r}")
    return float(value)


def positive(name: str, value) -> float:
    """Return ``value`` as float; raise ``ValueError`` unless a finite real number > 0."""
    v = _number(name, value)
    if not math.isfinite(v) or v <= 0.0:
        raise ValueError(f"{name} must be finite and positive, got {value!r}")
    return v


def nonnegative(name: str, value) -> float:
    """Return ``value`` as float; raise ``ValueError`` unless a finite real number >= 0."""
    v = _number(name, value)
    if not math.isfinite(v) or v < 0.0:
        raise ValueError(f"{name} must be finite and non-negative, got {value!r}")
    return v


def loss_factor(name: str, value) -> float:
    """Return a loss factor; raise ``ValueError`` unless it lies in [0, 1)."""
    v = nonnegative(name, value)
    if v >= 1.0:
        raise ValueError(f"{name} must lie in [0, 1), got {value!r}")
    return v


def check_fields(obj, rules: dict) -> None:
    """Validate and normalize the fields of a frozen dataclass in place.

    ``rules`` maps a field name to a checker ``f(name, value) -> value``.
    """
    for f in fields(obj):
        rule = rules.get(f.name)
        if rule is not None:
            object.__setattr__(obj, f.name, rule(f.name, getattr(obj, f.name)))


def harmonics_count(value) -> int:
    """Validate the number of balanced harmonics: an integer >= 1."""
    if isinstance(value, bool | np.bool_) or not isinstance(value, numbers.Integral):
        raise ValueError(f"harmonics must be a positive integer, got {value!r}")
    if value < 1:
        raise ValueError(f"harmonics must be a positive integer, got {value!r}")
    return int(value)


def _float_array(value, name: str, unit: str) -> np.ndarray:
    if value is None:
        raise ValueError(f"{name} is None: give an array of values in {unit}")
    try:
        return np.atleast_1d(np.asarray(value, dtype=float))
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be numbers in {unit}, got {value!r}") from None


def frequency_grid(freq, name: str = "freq") -> np.ndarray:
    """Return a 1-D float array of frequencies (Hz); raise on empty, non-finite or negative."""
    f = _float_array(freq, name, "Hz")
    if f.ndim != 1:
        raise ValueError(f"{name} must be a scalar or a 1-D array, got shape {f.shape}")
    if f.size == 0:
        raise ValueError(f"{name} is empty: give at least one frequency (Hz)")
    bad = ~np.isfinite(f) | (f < 0)
    if bad.any():
        i = int(np.flatnonzero(bad)[0])
        raise ValueError(f"{name}[{i}] = {f[i]!r} Hz is not a finite non-negative frequency")
    return f


def _positive_grid(value, name: str, unit: str, what: str, hint: str = "") -> np.ndarray:
    v = _float_array(value, name, unit)
    if v.ndim != 1 or v.size == 0:
        raise ValueError(f"{name} must be a scalar or a non-empty 1-D array, got {value!r}")
    bad = ~np.isfinite(v) | (v <= 0)
    if bad.any():
        i = int(np.flatnonzero(bad)[0])
        extra = hint if v[i] == 0 else ""
        raise ValueError(f"{name}[{i}] = {v[i]!r} {unit} is not a finite positive {what}{extra}")
    return v


def amplitude_grid(amplitude, name: str = "amplitude") -> np.ndarray:
    """Return a 1-D float array of amplitudes (m); raise on empty, non-finite or non-positive."""
    hint = " (use amplitude=None for the linear small-amplitude limit)"
    return _positive_grid(amplitude, name, "m", "amplitude", hint)


def speed_grid(rpm, name: str = "rpm") -> np.ndarray:
    """Return a 1-D float array of engine speeds (rev/min); raise unless finite and > 0."""
    return _positive_grid(rpm, name, "rev/min", "speed")
