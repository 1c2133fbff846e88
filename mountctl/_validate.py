"""Small validation helpers shared by the parameter sets and the solvers."""

from __future__ import annotations

import math
import numbers
import warnings
from collections.abc import Mapping

import numpy as np

__all__: list[str] = []  # private: the limits and checkers are used across the package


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


def finite(name: str, value) -> float:
    """Return ``value`` as float; raise ``ValueError`` unless a finite real number."""
    v = _number(name, value)
    if not math.isfinite(v):
        raise ValueError(f"{name} must be finite, got {value!r}")
    return v


def loss_factor(name: str, value) -> float:
    """Return a loss factor; raise ``ValueError`` unless it lies in [0, 1)."""
    v = nonnegative(name, value)
    if v >= 1.0:
        raise ValueError(f"{name} must lie in [0, 1), got {value!r}")
    return v


def one_of(choices: tuple):
    """A checker ``f(name, value) -> value`` accepting exactly one of the strings ``choices``."""

    def check(name: str, value):
        if not isinstance(value, str) or value not in choices:
            raise ValueError(f"{name} must be one of {choices}, got {value!r}")
        return value

    return check


def check_derived(params, derived: dict) -> None:
    """Raise if the fields, each valid, combine into a non-finite or zero derived quantity.

    ``derived`` maps a property name of ``params`` to the fields it is computed from (named in
    the error).
    """
    for name, fields_used in derived.items():
        try:
            value = float(getattr(params, name))
        except (OverflowError, ZeroDivisionError) as exc:
            value = exc
        if not (isinstance(value, float) and math.isfinite(value) and value > 0):
            raise ValueError(
                f"{type(params).__name__}: {fields_used} give {name} = {value!r}, not a "
                "finite positive number; check their units and magnitudes"
            )


MAX_HARMONICS = 64
"""Largest number of balanced harmonics: beyond it a point costs minutes and the memory grows
with the square of the count, while the mount's spectra have converged long before."""

MAX_RPM = 30_000.0
"""Largest crankshaft speed, rev/min: well above any road engine (and far from overflow)."""


def harmonics_count(value, name: str = "harmonics") -> int:
    """Validate the number of balanced harmonics: an integer from 1 to :data:`MAX_HARMONICS`."""
    if isinstance(value, bool | np.bool_) or not isinstance(value, numbers.Integral):
        raise ValueError(f"{name} must be a positive integer, got {value!r}")
    if value < 1:
        raise ValueError(f"{name} must be a positive integer, got {value!r}")
    if value > MAX_HARMONICS:
        raise ValueError(
            f"{name} = {value!r} exceeds the limit of {MAX_HARMONICS} balanced harmonics"
        )
    return int(value)


def iteration_limit(value, name: str = "max_iter") -> int:
    """Validate an iteration limit: an integer >= 1 (not a bool)."""
    if isinstance(value, bool | np.bool_) or not isinstance(value, numbers.Integral) or value < 1:
        raise ValueError(f"{name} must be an integer >= 1, got {value!r}")
    return int(value)


def _float_array(value, name: str, unit: str) -> np.ndarray:
    """``value`` as a float array: real numbers only, never complex, bool or text."""
    if value is None:
        raise ValueError(f"{name} is None: give an array of values in {unit}")
    if isinstance(value, str | bytes):
        raise ValueError(f"{name} must be real numbers in {unit}, not text: got {value!r}")
    try:
        raw = np.asarray(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be real numbers in {unit}, got {value!r}") from None
    kind = raw.dtype.kind
    if kind == "O":  # a ragged or mixed list: check the items one by one
        items = list(np.ravel(raw))
        if all(isinstance(x, numbers.Real) and not isinstance(x, bool | np.bool_) for x in items):
            kind = "f"
        else:
            bad = next(
                x
                for x in items
                if not isinstance(x, numbers.Real) or isinstance(x, bool | np.bool_)
            )
            raise ValueError(f"{name} must be real numbers in {unit}, got the item {bad!r}")
    if kind not in "iuf":
        what = {"c": "complex", "b": "boolean", "U": "text", "S": "text"}.get(kind, raw.dtype)
        raise ValueError(f"{name} must be real numbers in {unit}, got {what} values {value!r}")
    try:
        return np.atleast_1d(raw.astype(float))
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be real numbers in {unit}, got {value!r}") from None


def finite_values(value, name: str, unit: str) -> np.ndarray:
    """Return real finite values (any shape, a scalar stays 0-d) as a float array.

    Parameters
    ----------
    value : float or array_like
        The values: real numbers, not complex, bool or text.
    name : str
        The argument's name, for the error message.
    unit : str
        Their unit, for the error message.

    Returns
    -------
    ndarray
        Float array of the shape of ``value``.
    """
    v = _float_array(value, name, unit).reshape(np.shape(value))
    bad = ~np.isfinite(v)
    if bad.any():
        i = np.unravel_index(int(np.flatnonzero(bad)[0]), v.shape) if v.ndim else ()
        idx = "[" + ", ".join(map(str, i)) + "]" if v.ndim else ""
        raise ValueError(f"{name}{idx} = {float(v[i])!r} {unit} is not finite")
    return v


def frequency_grid(freq, name: str = "freq") -> np.ndarray:
    """Return a 1-D float array of frequencies (Hz); raise on empty, non-finite or negative."""
    f = _float_array(freq, name, "Hz")
    if f.ndim != 1:
        raise ValueError(f"{name} must be a scalar or a 1-D array, got shape {f.shape}")
    if f.size == 0:
        raise ValueError(f"{name} is empty: give at least one frequency (Hz)")
    return _nonnegative(f, name, "Hz", "frequency")


def _nonnegative(v: np.ndarray, name: str, unit: str, what: str) -> np.ndarray:
    bad = ~np.isfinite(v) | (v < 0)
    if bad.any():
        i = int(np.flatnonzero(bad)[0])
        raise ValueError(
            f"{name}[{i}] = {float(v[i])!r} {unit} is not a finite non-negative {what}"
        )
    return v


def _positive_grid(
    value, name: str, unit: str, what: str, hint: str = "", *, allow_zero: bool = False
) -> np.ndarray:
    v = _float_array(value, name, unit)
    if v.ndim != 1 or v.size == 0:
        raise ValueError(f"{name} must be a scalar or a non-empty 1-D array, got {value!r}")
    if allow_zero:
        return _nonnegative(v, name, unit, what)
    bad = ~np.isfinite(v) | (v <= 0)
    if bad.any():
        i = int(np.flatnonzero(bad)[0])
        extra = hint if v[i] == 0 else ""
        raise ValueError(
            f"{name}[{i}] = {float(v[i])!r} {unit} is not a finite positive {what}{extra}"
        )
    return v


MAX_PLAUSIBLE_AMPLITUDE = 0.02
"""Amplitudes above this (m) warn: 20 mm is beyond the travel of any engine mount."""


def amplitude_grid(amplitude, name: str = "amplitude") -> np.ndarray:
    """Return a 1-D float array of amplitudes (m); raise on empty, non-finite or non-positive.

    An amplitude over :data:`MAX_PLAUSIBLE_AMPLITUDE` (20 mm, beyond any engine mount's travel)
    warns (``UserWarning``): it is most likely a value in mm.

    Parameters
    ----------
    amplitude : float or array_like
        Zero-to-peak amplitudes, m.
    name : str
        The argument's name, for the messages.
    """
    hint = " (use amplitude=None for the linear small-amplitude limit)"
    out = _positive_grid(amplitude, name, "m", "amplitude", hint)
    if np.any(out > MAX_PLAUSIBLE_AMPLITUDE):
        warnings.warn(
            f"{name} = {float(out.max())!r} m is over {MAX_PLAUSIBLE_AMPLITUDE * 1e3:g} mm, "
            "beyond a mount's travel: it looks like mm (amplitudes are in m, 1e-3 for 1 mm)",
            UserWarning,
            stacklevel=3,
        )
    return out


def speed_grid(rpm, name: str = "rpm", *, allow_zero: bool = False) -> np.ndarray:
    """Return a 1-D float array of engine speeds (rev/min); raise unless finite and > 0.

    The one validator of crank speeds: the single mount's engine, the powertrain's excitation
    and its forced response all use it.

    Parameters
    ----------
    rpm : float or array_like
        Crankshaft speeds, rev/min (a scalar or a non-empty 1-D array), at most
        :data:`MAX_RPM`.
    name : str
        The argument's name, for the error message.
    allow_zero : bool
        Accept 0 rev/min (an engine at rest, whose inertia loads vanish).

    Returns
    -------
    ndarray
        1-D float array, rev/min.
    """
    r = _positive_grid(rpm, name, "rev/min", "speed", allow_zero=allow_zero)
    if (r > MAX_RPM).any():
        i = int(np.flatnonzero(r > MAX_RPM)[0])
        raise ValueError(
            f"{name}[{i}] = {float(r[i])!r} rev/min exceeds the limit of {MAX_RPM:.0f} rev/min"
        )
    return r


def inertia_tensor(name: str, value, size: int = 3) -> np.ndarray:
    """Return a validated inertia matrix (kg m^2): symmetric, positive definite, physical.

    Parameters
    ----------
    name : str
        The argument's name, for the error message.
    value : array_like
        The matrix, kg m^2: an inertia tensor is the tensor itself, its off-diagonal entries
        minus the products of inertia.
    size : int
        Its expected size; a 3 x 3 tensor must also obey the triangle inequality of the
        principal moments, I1 + I2 >= I3.

    Returns
    -------
    ndarray
        The symmetrized matrix, kg m^2.
    """
    try:
        j = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(
            f"{name} must be a {size} x {size} inertia tensor, got {value!r}"
        ) from None
    if j.shape != (size, size) or not np.all(np.isfinite(j)):
        raise ValueError(f"{name} must be a finite {size} x {size} tensor (kg m^2), got {value!r}")
    asym = np.abs(j - j.T).max()
    if asym > 1e-9 * np.abs(j).max():
        raise ValueError(f"{name} is not symmetric: max |J - J^T| = {asym:.3g} kg m^2")
    j = 0.5 * (j + j.T)
    p = np.linalg.eigvalsh(j)
    if p[0] <= 0:
        raise ValueError(
            f"{name} is not positive definite: principal moments {np.round(p, 6).tolist()} "
            "kg m^2 (off-diagonal entries are minus the products of inertia)"
        )
    if size == 3 and p[0] + p[1] < p[2] * (1 - 1e-9):
        raise ValueError(
            f"{name} is not the inertia of a body: principal moments "
            f"{np.round(p, 6).tolist()} kg m^2 violate I1 + I2 >= I3"
        )
    return j


def finite_output(value, name: str, points=()):
    """Return ``value`` if it is finite everywhere; else raise ``ValueError`` naming the first
    point where it is not (an overflow or 0/0 that would otherwise pass on as NaN or inf).

    Parameters
    ----------
    value : array_like or mapping of str to array_like
        A computed output, real or complex; a mapping (e.g. a simulation's outputs by signal
        name) is checked entry by entry.
    name : str
        What the output is, for the message (e.g. ``"transmitted force"``).
    points : str or sequence of (str, array_like, str)
        Where it was computed: a description of the one point (a string), or one
        ``(label, values, unit)`` per leading axis of ``value``, e.g.
        ``[("rpm", rpm, "rev/min")]`` (or names, e.g. ``("state", labels, "")``), so that the
        message gives the point's coordinates.

    Returns
    -------
    array_like or mapping
        ``value``, unchanged.
    """
    if isinstance(value, Mapping):
        for key, item in value.items():
            finite_output(item, f"{name} {key!r}", points)
        return value
    a = np.asarray(value)
    if a.dtype.kind not in "fc" or np.all(np.isfinite(a)):
        return value
    idx = np.unravel_index(int(np.flatnonzero(~np.isfinite(a))[0]), a.shape) if a.ndim else ()
    if isinstance(points, str):
        where = [points] if points else []
    else:
        where = [
            f"{label} = {_point(np.ravel(np.asarray(values, dtype=object))[i])} {unit}".rstrip()
            for (label, values, unit), i in zip(points, idx, strict=False)
        ]
    if len(idx) > (0 if isinstance(points, str) else len(where)):
        where.append(f"index {list(map(int, idx))}")
    raise ValueError(
        f"{name} is not finite ({a[idx].item()!r}) at {', '.join(where) or 'these inputs'}: "
        "the computation overflows there (or divides 0 by 0) in double precision"
    )


def _point(value) -> str:
    return f"{float(value):g}" if isinstance(value, numbers.Real) else str(value)


def time_grid(time) -> np.ndarray:
    """The output times as a validated 1-D array: at least two points, uniform, increasing."""
    t = np.asarray(time, dtype=float)
    if t.ndim != 1 or t.size < 2 or not np.all(np.isfinite(t)):
        raise ValueError("time must be a 1-D array of at least two finite points (s)")
    dt = np.diff(t)
    if np.any(dt <= 0):
        raise ValueError("time must be strictly increasing")
    if np.max(np.abs(dt - dt.mean())) > 1e-6 * dt.mean():
        raise ValueError("time must be uniformly spaced")
    return t
