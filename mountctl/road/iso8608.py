"""ISO 8608 road roughness: the displacement PSD and the road classes A to H.

ISO 8608:2016 describes a road by the one-sided PSD of its elevation against spatial frequency
n (cycle/m),

.. math::

    G_d(n) = G_d(n_0) \\left(\\frac{n}{n_0}\\right)^{-w}, \\qquad n_0 = 0.1\\ \\text{cycle/m},

with waviness w = 2 and a class value G_d(n_0) that grows fourfold from class to class: the
geometric mean of class k (0 for A, ..., 7 for H) is 16e-6 4^k m^3 (Table 1). A road is
classified over the band 0.011-2.83 cycle/m (wavelengths 91 m to 0.35 m).
"""

from __future__ import annotations

import math

import numpy as np

from .._validate import finite_output, finite_values, positive

__all__ = ["ISO8608_CLASSES", "ISO8608_N0", "iso8608_class_value", "iso8608_psd"]

ISO8608_N0 = 0.1
"""ISO 8608 reference spatial frequency n_0, cycle/m."""

ISO8608_CLASSES = "ABCDEFGH"
"""ISO 8608 road classes, A (very good) to H (very poor)."""

_CLASS_A = 16e-6  # geometric-mean G_d(n_0) of class A, m^3; each class is 4 x the previous
_ISO_BAND = (0.011, 2.83)  # the spatial-frequency band of ISO 8608's classification, cycle/m


def iso8608_class_value(road_class: str) -> float:
    """Geometric-mean displacement PSD G_d(n_0) of an ISO 8608 class, m^3 (= m^2/(cycle/m)).

    ``16e-6 * 4**k`` with k = 0 for class A, 1 for B, ..., 7 for H (ISO 8608:2016, Table 1).

    Parameters
    ----------
    road_class : str
        ``"A"`` (very good) to ``"H"`` (very poor), in either case.

    Returns
    -------
    float

    Examples
    --------
    >>> iso8608_class_value("C") * 1e6
    256.0
    """
    if (
        not isinstance(road_class, str)
        or len(road_class) != 1
        or road_class.upper() not in (ISO8608_CLASSES)
    ):
        raise ValueError(f"road_class must be one of {list(ISO8608_CLASSES)}, got {road_class!r}")
    return _CLASS_A * 4.0 ** ISO8608_CLASSES.index(road_class.upper())


def _nearest_class(class_value: float) -> str:
    """The class whose geometric mean is nearest ``class_value`` (m^3) on a log scale."""
    k = math.log(class_value / _CLASS_A, 4)
    return ISO8608_CLASSES[min(7, max(0, round(k)))]


def iso8608_psd(n, road_class: str, waviness: float = 2.0):
    """ISO 8608 displacement PSD G_d(n) = G_d(n_0) (n/n_0)^{-w}, m^3, at spatial frequency n.

    Parameters
    ----------
    n : float or array
        Spatial frequency, cycle/m (> 0).
    road_class : str
        ``"A"`` to ``"H"``.
    waviness : float
        Exponent w (ISO 8608: 2).

    Returns
    -------
    float or ndarray
        G_d(n), m^3 (= m^2/(cycle/m)).
    """
    n = finite_values(n, "n", "cycle/m")
    if np.any(n <= 0):
        raise ValueError(f"n must be finite and positive (cycle/m), got {n!r}")
    w = positive("waviness", waviness)
    g0 = iso8608_class_value(road_class)
    with np.errstate(over="ignore"):
        g = g0 * (n / ISO8608_N0) ** (-w)
    return finite_output(g, "the ISO 8608 PSD", [("n", n, "cycle/m")])
