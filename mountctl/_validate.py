"""Small validation helpers shared by the parameter sets and the solvers."""

from __future__ import annotations

import math
from dataclasses import fields

import numpy as np

__all__: list[str] = []


def positive(name: str, value) -> float:
    """Return ``value`` as float; raise ``ValueError`` unless finite and > 0."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number, got {value!r}") from None
    if not math.isfinite(v) or v <= 0.0:
        raise ValueError(f"{name} must be finite and positive, got {value!r}")
    return v


def nonnegative(name: str, value) -> float:
    """Return ``value`` as float; raise ``ValueError`` unless finite and >= 0."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number, got {value!r}") from None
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


def frequency_grid(freq, name: str = "freq") -> np.ndarray:
    """Return a 1-D float array of frequencies (Hz); raise on empty, non-finite or negative."""
    f = np.atleast_1d(np.asarray(freq, dtype=float))
    if f.ndim != 1:
        raise ValueError(f"{name} must be a scalar or a 1-D array, got shape {f.shape}")
    if f.size == 0:
        raise ValueError(f"{name} is empty: give at least one frequency (Hz)")
    bad = ~np.isfinite(f) | (f < 0)
    if bad.any():
        i = int(np.flatnonzero(bad)[0])
        raise ValueError(f"{name}[{i}] = {f[i]!r} Hz is not a finite non-negative frequency")
    return f


def amplitude_grid(amplitude, name: str = "amplitude") -> np.ndarray:
    """Return a 1-D float array of amplitudes (m); raise on empty, non-finite or negative."""
    a = np.atleast_1d(np.asarray(amplitude, dtype=float))
    if a.ndim != 1 or a.size == 0:
        raise ValueError(f"{name} must be a scalar or a non-empty 1-D array, got {amplitude!r}")
    bad = ~np.isfinite(a) | (a <= 0)
    if bad.any():
        i = int(np.flatnonzero(bad)[0])
        raise ValueError(f"{name}[{i}] = {a[i]!r} m is not a finite positive amplitude")
    return a
