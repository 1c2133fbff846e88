"""The crank train's inertia loads: the exact crank-slider series and the paper's force (eq. 9).

One cylinder, crank angle theta = omega t from top dead centre, crank radius R, rod length L,
lambda = R/L: the piston pin rises x = R cos(theta) + L cos(phi), sin(phi) = lambda sin(theta);
the rod's CG lies d_big from the crank pin, the rod turns by -phi. Every inertia load on the
block scales with omega^2; :func:`crank_train_series` gives them per omega^2 by engine order k
(cycles per revolution), phasors e^{+i k omega t}:

.. math::

    F = -\\frac{d^2}{dt^2} \\sum m\\, r_{cg}, \\qquad
    T_n = \\frac{1}{\\omega}\\frac{dE_k}{dt} - \\frac{dH_n}{dt}

with E_k the kinetic energy and H_n the angular momentum about the crank axis of the pistons
and rods, sampled exactly (analytic derivatives) and Fourier-transformed. Over an in-line four
(throws 0, 180, 180, 0 deg) the odd orders cancel and the force along the cylinder axis is M_p
times the piston's acceleration (the rod's translation splits exactly into its pin shares):

.. math::

    F(t) = 4 M_p R \\omega^2 \\left[A_2 \\cos 2\\omega t + A_4 \\cos 4\\omega t + \\dots\\right],
    \\quad A_2 = \\lambda + \\tfrac{\\lambda^3}{4} + \\tfrac{15\\lambda^5}{128} + \\dots

whose leading term is the paper's F_en = 4 M_p omega^2 R^2/L cos 2 omega t (eq. 9).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .._validate import harmonics_count, speed_grid
from .params import Engine

__all__ = ["FORCE_MODELS", "CrankSeries", "crank_train_series", "shaking_force_harmonics"]

FORCE_MODELS = ("paper", "exact")
_THROWS_I4 = (0.0, math.pi, math.pi, 0.0)


@dataclass(frozen=True)
class CrankSeries:
    """Inertia loads of the whole crank train on the block per omega^2, by engine order.

    Attributes
    ----------
    crank_train : Engine
        The engine whose crank train the loads are of.
    orders : ndarray of int
        Engine orders 1..n_max.
    force : ndarray, complex
        Shaking force along the cylinder axis, N s^2 (times omega^2 in rad/s).
    lateral_force : ndarray, complex
        Force along s = n x u, crank axis n, cylinder axis u (zero for the in-line four up to
        round-off), N s^2.
    torque : ndarray, complex
        Inertia torque about the crank axis on the block, N m s^2.
    """

    crank_train: Engine
    orders: np.ndarray
    force: np.ndarray
    lateral_force: np.ndarray
    torque: np.ndarray

    def coefficient(self, order: int, quantity: str = "force") -> complex:
        """The coefficient (N s^2, N m s^2) of engine ``order`` of ``quantity``.

        Parameters
        ----------
        order : int
            Engine order (cycles per crank revolution).
        quantity : {"force", "lateral_force", "torque"}
            Which load.
        """
        if quantity not in ("force", "lateral_force", "torque"):
            raise ValueError(f"quantity must be force, lateral_force or torque, not {quantity!r}")
        idx = np.flatnonzero(self.orders == order)
        if idx.size == 0:
            raise ValueError(f"order {order!r} not in the series (1..{self.orders.max()})")
        return complex(getattr(self, quantity)[idx[0]])


def crank_train_series(crank_train: Engine, *, n_samples: int = 256) -> CrankSeries:
    """Exact inertia loads of an in-line four's crank train, as engine-order coefficients.

    Parameters
    ----------
    crank_train : Engine
        The engine's crank train (a lumped Table 3 engine has a massless rod).
    n_samples : int
        Samples per revolution (even, >= 32); the coefficients converge spectrally (256
        gives round-off for lambda < 0.4).

    Returns
    -------
    CrankSeries
        Orders 1..n_samples/4.

    Examples
    --------
    >>> from mountctl.engine.presets import yim2002_engine
    >>> s = crank_train_series(yim2002_engine())  # A_2 / lambda = 1 + lambda^2/4 + ...
    >>> round(s.coefficient(2).real / (4 * 1.67 * 0.0445 * (0.0445 / 0.155)), 4)
    1.0214
    """
    engine = crank_train
    if not isinstance(engine, Engine):
        raise ValueError(f"crank_train must be an Engine, got {engine!r}")
    if int(n_samples) != n_samples or n_samples < 32 or n_samples % 2:
        raise ValueError(f"n_samples must be an even integer >= 32, got {n_samples!r}")
    n = int(n_samples)
    r, length, lam = engine.crank_radius, engine.rod_length, engine.rod_ratio
    m_p, m_r, i_r = engine.piston_mass, engine.rod_mass, engine.rod_inertia
    big, small = engine.rod_cg_big_end / length, engine.rod_cg_small_end / length
    theta = 2 * math.pi * np.arange(n) / n
    force_u, force_s, torque = np.zeros(n), np.zeros(n), np.zeros(n)  # per omega^2
    for throw in _THROWS_I4[: engine.cylinders]:
        sn, cs = np.sin(theta + throw), np.cos(theta + throw)
        root = np.sqrt(1.0 - (lam * sn) ** 2)  # cos(phi)
        # piston pin x and its derivatives in theta; the rod angle's alpha', alpha''
        x1 = -r * sn - length * lam**2 * sn * cs / root
        x2 = -r * cs - length * lam**2 * ((cs**2 - sn**2) / root + (lam * sn * cs) ** 2 / root**3)
        a1 = -lam * cs / root
        a2 = lam * sn / root - lam**3 * sn * cs**2 / root**3
        # the rod's CG: small/L of the crank pin plus big/L of the piston pin along u
        u = small * r * cs + big * (r * cs + length * root)
        u1, u2 = -small * r * sn + big * x1, -small * r * cs + big * x2
        v, v1, v2 = small * r * sn, small * r * cs, -small * r * sn
        force_u -= m_p * x2 + m_r * u2
        force_s -= m_r * v2
        # (1/omega) dE/dt - dH/dt, H = m_r (u v' - v u') + I alpha' about the crank axis
        torque += m_p * x1 * x2 + m_r * (u1 * u2 + v1 * v2) + i_r * a1 * a2
        torque -= m_r * (u * v2 - v * u2) + i_r * a2
    kmax = n // 4

    def coef(x):
        return 2.0 * np.fft.fft(x)[1 : kmax + 1] / n

    return CrankSeries(engine, np.arange(1, kmax + 1), coef(force_u), coef(force_s), coef(torque))


def shaking_force_harmonics(engine: Engine, rpm, harmonics: int, model: str = "paper"):
    """Phasors of the vertical shaking force at harmonics k = 0..H of 2 x crank frequency, N.

    Parameters
    ----------
    engine : Engine
        The engine (its reciprocating mass and crank geometry).
    rpm : array_like
        Crankshaft speeds, rev/min (> 0).
    harmonics : int
        H: harmonics of twice the crank frequency returned (orders 2, 4, ..., 2H).
    model : {"paper", "exact"}
        ``"paper"``: only k = 1, 4 M_p omega^2 R^2 / L (eq. 9). ``"exact"``: the exact
        crank-slider series of the in-line four (:func:`crank_train_series`, orders 2, 4,
        6, ... of the crank speed).

    Returns
    -------
    ndarray, complex
        Shape (n_rpm, H + 1), N, phasor convention F = Re sum F_k e^{i k 2 omega t}.
    """
    rpm = speed_grid(rpm)
    harmonics = harmonics_count(harmonics)
    out = np.zeros((rpm.size, harmonics + 1), complex)
    if model == "paper":
        out[:, 1] = engine.shaking_force_amplitude(rpm)
        return out
    if model != "exact":
        raise ValueError(f"force model must be one of {FORCE_MODELS}, got {model!r}")
    n = max(256, 2 ** math.ceil(math.log2(8 * harmonics + 8)))  # orders up to 2H <= n/4
    series = crank_train_series(engine, n_samples=n)
    out[:, 1:] = series.force[1 : 2 * harmonics : 2][None, :]  # orders 2, 4, ..., 2H
    omega = 2 * math.pi * rpm / 60
    return omega[:, None] ** 2 * out
