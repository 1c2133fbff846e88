"""Friction-factor models of the inertia track and the quadratic loss law (paper eq. 5).

The pressure drop across the inertia track at the mean flow velocity ``u`` (m/s) is

.. math::

    \\Delta p = \\left(f \\frac{L_t}{D_h} + K\\right) \\frac{\\rho}{2} |u| u \\qquad (5)

with the Darcy friction factor ``f`` given by one of these models:

``"laminar"``
    Hagen-Poiseuille, ``f = 64 / Re``; the loss becomes linear in ``u``. Note that the paper's
    track (9 mm^2 area, 3 mm hydraulic diameter) is a square duct, whose laminar ``f Re`` is
    about 56.9 rather than 64 (Shah and London, 1978): pass a custom constant if that matters.
``"blasius"``
    smooth turbulent pipe, ``f = 0.3164 Re^-0.25`` (valid about 4e3 < Re < 1e5). It has no
    laminar branch, so its small-amplitude limit is loss-free; use ``"churchill"`` for all regimes.
``"churchill"``
    Churchill (1977), smooth pipe, one formula over laminar, transitional and turbulent flow;
    tends to ``64/Re`` as ``Re -> 0``.
a number
    a constant friction factor, the paper's eq. (7) assumption.

Every model is written as one expression ``f(u) |u| u`` in ``u`` whose value and derivative
stay finite at ``u = 0`` (not ``f(Re(u))`` times ``|u| u``), so that the same code runs on
NumPy arrays and on CasADi symbols inside a Newton solve.
"""

from __future__ import annotations

import math
import numbers

import casadi as ca
import numpy as np

__all__ = [
    "FRICTION_MODELS",
    "check_friction",
    "friction_factor",
    "friction_loss",
    "loss_pressure",
    "reynolds_number",
]

FRICTION_MODELS = ("laminar", "blasius", "churchill")

# Velocity scale (m/s) below which |u| is smoothed in the Blasius and Churchill expressions;
# it only guards log(0) and 0**-0.25 and moves the loss by far less than round-off.
_U_EPS = 1e-12


def check_friction(name: str, value):
    """Validate a friction model: a known name or a finite non-negative constant.

    Parameters
    ----------
    name : str
        The field name, for the error message.
    value : str or float
        One of ``FRICTION_MODELS``, or a constant Darcy friction factor (>= 0).

    Returns
    -------
    str or float
        The model name, or the constant as a float.

    Examples
    --------
    >>> check_friction("friction", 0.04)
    0.04
    """
    if isinstance(value, str):
        if value not in FRICTION_MODELS:
            raise ValueError(
                f"{name} must be one of {FRICTION_MODELS} or a constant number, got {value!r}"
            )
        return value
    if isinstance(value, numbers.Real) and not isinstance(value, bool):
        v = float(value)
        if not math.isfinite(v) or v < 0:
            raise ValueError(f"{name} constant must be finite and non-negative, got {value!r}")
        return v
    raise ValueError(
        f"{name} must be one of {FRICTION_MODELS} or a constant number, got {value!r}"
    )


def _ops(u):
    """Return (sqrt, log, exp, fabs, logaddexp) for NumPy input or CasADi symbols."""
    if isinstance(u, np.ndarray | numbers.Real):
        return np.sqrt, np.log, np.exp, np.abs, np.logaddexp

    def logaddexp(a, b):
        m = ca.fmax(a, b)
        return m + ca.log(ca.exp(a - m) + ca.exp(b - m))

    return ca.sqrt, ca.log, ca.exp, ca.fabs, logaddexp


def reynolds_number(u, diameter: float, viscosity: float):
    """Reynolds number ``|u| D_h / nu`` of the track flow.

    Parameters
    ----------
    u : float or array
        Mean flow velocity in the track, m/s.
    diameter : float
        Hydraulic diameter D_h, m.
    viscosity : float
        Kinematic viscosity nu, m^2/s.
    """
    return np.abs(np.asarray(u, dtype=float)) * diameter / viscosity


def friction_loss(model, u, diameter: float, viscosity: float):
    """The friction part ``f(u) |u| u`` of the loss law, m^2/s^2.

    Works on floats, NumPy arrays and CasADi ``SX``/``MX`` symbols. Value and derivative are
    finite at ``u = 0`` for every model.

    Parameters
    ----------
    model : {"laminar", "blasius", "churchill"} or float
        Friction model, or a constant Darcy friction factor (dimensionless).
    u : float, array or CasADi symbol
        Mean flow velocity in the track, m/s.
    diameter : float
        Hydraulic diameter D_h, m.
    viscosity : float
        Kinematic viscosity nu, m^2/s.

    Returns
    -------
    float, array or CasADi symbol
        f(u) |u| u, m^2/s^2.
    """
    sqrt, log, exp, fabs, _ = _ops(u)
    if not isinstance(model, str):
        return model * fabs(u) * u
    if model == "laminar":
        return (64.0 * viscosity / diameter) * u
    s = sqrt(u * u + _U_EPS**2)  # smooth |u|, exact to round-off above 1e-12 m/s
    if model == "blasius":
        return 0.3164 * (viscosity / diameter) ** 0.25 * s**0.75 * u
    if model == "churchill":
        # f = 8 [(8/Re)^12 + (A + B)^-1.5]^(1/12), smooth pipe, with
        # A = (2.457 ln((Re/7)^0.9))^16 and B = (37530/Re)^16. Rewritten as
        # f |u| u = (64 nu/D) u (1 + T)^(1/12),
        # T = (Re/8)^12 (Re/37530)^24 (1 + A/B)^-1.5,  A/B = (2.2113 Re ln(Re/7) / 37530)^16,
        # with integer powers by repeated squaring: finite at Re -> 0 (T ~ Re^36), no
        # overflow below Re ~ 1e8, and few transcendental calls per sample.
        # |u| + tiny keeps log(Re/7) finite at u = 0, where T ~ Re^36 vanishes with all its
        # derivatives; (1 + T)^(1/12) as exp(log(1 + T)/12), whose derivative reuses the value
        re = (fabs(u) + 1e-300) * (diameter / viscosity)
        ratio = (2.457 * 0.9 / 37530.0) * re * log(re / 7.0)
        r2 = ratio * ratio
        r4 = r2 * r2
        r8 = r4 * r4
        q = 1.0 + r8 * r8
        x8 = re / 8.0
        x8_2 = x8 * x8
        x8_4 = x8_2 * x8_2
        x8_12 = x8_4 * x8_4 * x8_4
        xb = re / 37530.0
        xb2 = xb * xb
        xb4 = xb2 * xb2
        xb8 = xb4 * xb4
        xb24 = xb8 * xb8 * xb8
        t = x8_12 * xb24 / (q * sqrt(q))
        return (64.0 * viscosity / diameter) * u * exp(log(1.0 + t) / 12.0)
    raise ValueError(f"unknown friction model {model!r}; use one of {FRICTION_MODELS} or a number")


def friction_factor(model, u, diameter: float, viscosity: float):
    """Darcy friction factor ``f`` at track velocity ``u``; infinite at ``u = 0``.

    Parameters
    ----------
    model : {"laminar", "blasius", "churchill"} or float
        Friction model, or a constant Darcy friction factor (dimensionless).
    u : float or array
        Mean flow velocity in the track, m/s.
    diameter : float
        Hydraulic diameter D_h, m.
    viscosity : float
        Kinematic viscosity nu, m^2/s.

    Returns
    -------
    ndarray
        f (dimensionless).

    Examples
    --------
    Laminar flow has f = 64 / Re:

    >>> float(friction_factor("laminar", 0.1, 0.01, 1e-6))  # Re = 1000
    0.064
    """
    u = np.asarray(u, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        f = np.asarray(friction_loss(model, u, diameter, viscosity)) / (np.abs(u) * u)
    if not isinstance(model, str):
        return np.full_like(u, float(model))
    return np.where(u == 0, np.inf, f)


def loss_pressure(model, u, *, length, diameter, viscosity, density, minor_loss):
    """Pressure drop (Pa) across the track, eq. (5): ``(f L/D + K) (rho/2) |u| u``.

    Works on NumPy and CasADi input (see :func:`friction_loss`).

    Parameters
    ----------
    model : {"laminar", "blasius", "churchill"} or float
        Friction model, or a constant Darcy friction factor (dimensionless).
    u : float, array or CasADi symbol
        Mean flow velocity in the track, m/s.
    length : float
        Track length L_t, m.
    diameter : float
        Hydraulic diameter D_h, m.
    viscosity : float
        Kinematic viscosity nu, m^2/s.
    density : float
        Fluid density rho, kg/m^3.
    minor_loss : float
        Minor (entry and exit) loss coefficient K, dimensionless.

    Returns
    -------
    float, array or CasADi symbol
        Pa.
    """
    _, _, _, fabs, _ = _ops(u)
    phi = friction_loss(model, u, diameter, viscosity)
    return 0.5 * density * (length / diameter * phi + minor_loss * fabs(u) * u)
