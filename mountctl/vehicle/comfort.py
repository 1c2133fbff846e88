"""Ride comfort: the ISO 2631 frequency weightings and weighted RMS accelerations.

Each weighting is the product of four filters (ISO 2631-1:1997 Annex A, ISO 8041:2005), with
s the Laplace variable and omega_i = 2 pi f_i:

.. math::

    H_h = \\frac{s^2}{s^2 + \\omega_1 s/Q_1 + \\omega_1^2},\\quad
    H_l = \\frac{\\omega_2^2}{s^2 + \\omega_2 s/Q_1 + \\omega_2^2},\\quad
    H_t = \\frac{1 + s/\\omega_3}{1 + s/(Q_4\\omega_4) + s^2/\\omega_4^2},\\quad
    H_s = \\frac{s^2 + \\omega_5 s/Q_5 + \\omega_5^2}{s^2 + \\omega_6 s/Q_6 + \\omega_6^2}

band limiting (high and low pass, Q_1 = 1/sqrt 2), the acceleration-velocity transition and the
upward step (from (f5/f6)^2 below f5 to 1 above f6), times a gain K:

======  =====  =====  =====  =====  ====  =====  ====  =====  ====  =====
name    f1 Hz  f2 Hz  f3 Hz  f4 Hz  Q4    f5 Hz  Q5    f6 Hz  Q6    K
======  =====  =====  =====  =====  ====  =====  ====  =====  ====  =====
Wk      0.4    100    12.5   12.5   0.63  2.37   0.91  3.35   0.91  1
Wd      0.4    100    2      2      0.63  --     --    --     --    1
Wb      0.4    100    16     16     0.55  2.5    0.9   4      0.95  1.024
======  =====  =====  =====  =====  ====  =====  ====  =====  ====  =====

Wk: vertical whole-body vibration of a seated person (ISO 2631-1); Wd: horizontal, with no
upward step (--); Wb: vertical, ISO 2631-4 / BS 6841.

A seat vibrating at 5 Hz with 1 m/s^2 amplitude (RMS 0.71 m/s^2): the weighted RMS is the
RMS times |Wk| at 5 Hz, where Wk is slightly above one (the band people feel most):

>>> import numpy as np
>>> from mountctl.vehicle import comfort
>>> t = np.linspace(0.0, 20.0, 4001)  # s
>>> a = np.sin(2 * np.pi * 5.0 * t)  # m/s^2
>>> round(comfort.rms(t, a), 3), round(float(comfort.weighting_magnitude("Wk", 5.0)[0]), 3)
(0.707, 1.039)
>>> round(comfort.weighted_rms(t, a, "Wk", transient=2.0), 2)  # m/s^2
0.73
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import control as ct
import numpy as np

from .._validate import finite_output, finite_values, frequency_grid

__all__ = [
    "WEIGHTINGS",
    "WeightingParameters",
    "rms",
    "weighted_rms",
    "weighted_rms_psd",
    "weighted_signal",
    "weighting",
    "weighting_magnitude",
]


@dataclass(frozen=True)
class WeightingParameters:
    """Parameters of an ISO 2631 / ISO 8041 frequency weighting.

    ``f5 = f6 = None`` means no upward step (see the module docstring for the filters).

    Attributes
    ----------
    f1, f2 : float
        Corner frequencies of the high pass and the low pass of the band limiting, Hz.
    f3, f4 : float
        Acceleration-velocity transition: zero at f3 and pole pair at f4, Hz.
    q4 : float
        Quality factor of the f4 pole pair (dimensionless).
    f5, f6 : float or None
        Upward step: zero pair at f5 and pole pair at f6, Hz.
    q5, q6 : float or None
        Quality factors of the f5 and f6 pairs (dimensionless).
    gain : float
        Overall gain K (dimensionless).
    standard : str
        The standard and direction the weighting belongs to.
    """

    f1: float
    f2: float
    f3: float
    f4: float
    q4: float
    f5: float | None
    q5: float | None
    f6: float | None
    q6: float | None
    gain: float
    standard: str


WEIGHTINGS = {
    "Wk": WeightingParameters(
        0.4, 100.0, 12.5, 12.5, 0.63, 2.37, 0.91, 3.35, 0.91, 1.0, "ISO 2631-1, vertical"
    ),
    "Wd": WeightingParameters(
        0.4, 100.0, 2.0, 2.0, 0.63, None, None, None, None, 1.0, "ISO 2631-1, horizontal"
    ),
    "Wb": WeightingParameters(
        0.4, 100.0, 16.0, 16.0, 0.55, 2.5, 0.9, 4.0, 0.95, 1.024, "ISO 2631-4 / BS 6841"
    ),
}
"""The weighting parameters by name (ISO 8041:2005 Table B.1 style)."""

_Q1 = 1.0 / math.sqrt(2.0)


def _parameters(name: str) -> WeightingParameters:
    """The weighting's parameters; the name is matched case-insensitively ("wk" is "Wk")."""
    if isinstance(name, str):
        for key in WEIGHTINGS:
            if key.lower() == name.lower():
                return WEIGHTINGS[key]
    raise ValueError(f"weighting name must be one of {sorted(WEIGHTINGS)}, got {name!r}")


@lru_cache(maxsize=8)
def _weighting(name: str) -> ct.TransferFunction:
    p = _parameters(name)
    w1, w2, w3, w4 = (2 * math.pi * f for f in (p.f1, p.f2, p.f3, p.f4))
    hh = ct.tf([1.0, 0.0, 0.0], [1.0, w1 / _Q1, w1**2])
    hl = ct.tf([w2**2], [1.0, w2 / _Q1, w2**2])
    ht = ct.tf([1.0 / w3, 1.0], [1.0 / w4**2, 1.0 / (p.q4 * w4), 1.0])
    h = hh * hl * ht
    if p.f5 is not None:
        w5, w6 = 2 * math.pi * p.f5, 2 * math.pi * p.f6
        hs = ct.tf([1.0, w5 / p.q5, w5**2], [1.0, w6 / p.q6, w6**2])
        h = h * hs
    h = h * p.gain
    return ct.tf(h.num, h.den, inputs=["a"], outputs=["a_w"], name=name)


def weighting(name: str) -> ct.TransferFunction:
    """The ISO frequency weighting ``name`` as a python-control transfer function.

    Parameters
    ----------
    name : {"Wk", "Wd", "Wb"}
        See the module docstring.

    Returns
    -------
    control.TransferFunction
        Input ``a`` (acceleration, m/s^2), output ``a_w`` (weighted acceleration, m/s^2).

    Examples
    --------
    >>> w = weighting("Wk")
    >>> round(float(abs(w(2j * math.pi * 1.0))), 3)
    0.482
    """
    return _weighting(name)


def weighting_magnitude(name: str, freq) -> np.ndarray:
    """|W(i 2 pi f)| of a weighting at the frequencies ``freq`` (Hz).

    Parameters
    ----------
    name : {"Wk", "Wd", "Wb"}
        The weighting, see :func:`weighting`.
    freq : float or array_like
        Frequencies, Hz (finite, non-negative).

    Returns
    -------
    ndarray
        Dimensionless gains, one per frequency.
    """
    f = frequency_grid(freq)
    w = weighting(name)
    with np.errstate(all="ignore"):
        mag = np.abs(np.asarray(w(2j * math.pi * f, warn_infinite=False)).ravel())
        # far above the band the polynomials overflow (or their ratio underflows to 0 too
        # early): there the factored form, k prod|s - z| / prod|s - p|, in logarithms
        den = np.asarray(w.den[0][0], dtype=float)
        reach = (den.size - 1) * np.log10(2 * math.pi * np.maximum(f, 1e-300))
        far = ~np.isfinite(mag) | (reach + np.log10(np.abs(den).max()) > 250)
        if far.any():
            s = 2j * math.pi * f[far, None]
            k = abs(w.num[0][0][0] / w.den[0][0][0])
            log = np.log(np.abs(s - w.zeros())).sum(-1) - np.log(np.abs(s - w.poles())).sum(-1)
            mag[far] = k * np.exp(log)
    return finite_output(mag, f"the {name} weighting", [("freq", f, "Hz")])


def time_grid(time, signal):
    t = finite_values(time, "time", "s")
    x = finite_values(signal, "signal", "(its units)")
    if t.ndim != 1 or t.size < 2:
        raise ValueError("time must be a 1-D array of at least two points (s)")
    if x.shape != t.shape:
        raise ValueError(f"signal must have the shape of time {t.shape}, got {x.shape}")
    with np.errstate(over="ignore"):
        dt = finite_output(np.diff(t), "the time step", [("time", t, "s")])
    if np.any(dt <= 0):
        raise ValueError("time must be strictly increasing")
    if np.ptp(dt) > 1e-6 * dt.mean():
        raise ValueError("time must be uniformly spaced")
    return t, x


def weighted_signal(time, signal, name: str) -> np.ndarray:
    """The frequency-weighted time history, m/s^2 (exact for a piecewise-linear input).

    ``signal`` is filtered through :func:`weighting` with python-control's
    ``forced_response`` from zero initial state.

    Parameters
    ----------
    time : array_like
        Uniformly spaced, increasing time points, s.
    signal : array_like
        Acceleration at ``time``, m/s^2.
    name : {"Wk", "Wd", "Wb"}
        The weighting.

    Returns
    -------
    ndarray
        Weighted acceleration at ``time``, m/s^2.
    """
    t, x = time_grid(time, signal)
    w = ct.ss(weighting(name))
    with np.errstate(over="ignore", invalid="ignore"):  # a step beyond double precision
        out = np.asarray(ct.forced_response(w, t - t[0], x).outputs).ravel()
    return finite_output(out, f"the {name}-weighted signal", [("time", t, "s")])


def rms(time, signal, *, transient: float = 0.0) -> float:
    """Root mean square of a uniformly sampled signal over ``time >= time[0] + transient``.

    Parameters
    ----------
    time : array_like
        Uniformly spaced, increasing time points, s.
    signal : array_like
        The signal at ``time`` (its RMS has the signal's units, e.g. m/s^2).
    transient : float
        Seconds at the start left out of the mean.

    Returns
    -------
    float
    """
    t, x = time_grid(time, signal)
    keep = t >= t[0] + transient
    if keep.sum() < 2:
        raise ValueError(f"transient = {transient!r} s leaves fewer than two samples")
    peak = np.abs(x[keep]).max()  # scaled, so that squares of large signals do not overflow
    return float(peak * np.sqrt(np.mean((x[keep] / peak) ** 2))) if peak > 0 else 0.0


def weighted_rms(time, signal, name: str = "Wk", *, transient: float = 0.0) -> float:
    """Frequency-weighted RMS acceleration a_w (ISO 2631-1 eq. 1), m/s^2.

    Parameters
    ----------
    time : array_like
        Uniformly spaced time points, s.
    signal : array_like
        Acceleration, m/s^2.
    name : {"Wk", "Wd", "Wb"}
        Weighting.
    transient : float
        Seconds at the start left out of the mean (the filter's start-up; the weighting's
        0.4 Hz high pass settles in about 2 s).

    Returns
    -------
    float
    """
    t = np.asarray(time, dtype=float)
    return rms(t, weighted_signal(t, signal, name), transient=transient)


def weighted_rms_psd(freq, psd, name: str = "Wk") -> float:
    """Frequency-weighted RMS from a one-sided acceleration PSD, m/s^2.

    .. math::

        a_w = \\left(\\int |W(f)|^2 S_a(f)\\, df\\right)^{1/2}

    by the trapezoidal rule on the given grid.

    Parameters
    ----------
    freq : array_like
        Increasing frequencies, Hz.
    psd : array_like
        One-sided PSD S_a(f), (m/s^2)^2/Hz.
    name : {"Wk", "Wd", "Wb"}
        The weighting.

    Returns
    -------
    float
    """
    f = frequency_grid(freq)
    s = finite_values(psd, "psd", "(m/s^2)^2/Hz")
    if s.shape != f.shape:
        raise ValueError(f"psd must have the shape of freq {f.shape}, got {s.shape}")
    if np.any(s < 0):
        raise ValueError(f"psd must be non-negative, got {s[s < 0][0]!r} (m/s^2)^2/Hz")
    if f.size < 2 or np.any(np.diff(f) <= 0):
        raise ValueError("freq must be strictly increasing with at least two points")
    w2 = weighting_magnitude(name, f) ** 2
    peak = s.max() if s.max() > 0 else 1.0  # scaled, so that large spectra do not overflow
    with np.errstate(over="ignore"):
        out = math.sqrt(peak) * np.sqrt(np.trapezoid(w2 * (s / peak), f))
    return float(finite_output(out, f"the {name}-weighted RMS", f"freq {f[0]:g} to {f[-1]:g} Hz"))
