"""The engine's torques about the crankshaft: the crank train's inertia and the firing torque.

Inertia torque
--------------
One cylinder of the crank train, crank angle theta from top dead centre, lambda = R/L, mu =
lambda^2: the rod is exactly two point masses at its pins (m_rod d_small/L at the crank pin,
m_rod d_big/L at the piston pin, the latter part of M_p) plus the inertia defect
dI = I_rod - m_rod d_big d_small. The crank-pin share turns at constant speed and loads no
torque; the piston (x its position) and the rod's rotation (phi, sin phi = lambda sin theta)
load the block with T = (1/omega) dE/dt - dH/dt. Over an in-line four (throws 0, 180, 180,
0 deg) the odd orders cancel and the second order is, exactly,

.. math::

    T_2 = \\omega^2 \\left[M_p R^2 P(\\mu) - \\Delta I\\, Q(\\mu)\\right] \\sin 2\\theta,

    P = \\frac{8}{\\mu} - 4 - \\frac{8 (2 - \\mu)\\left(\\sqrt{1-\\mu} - 1 + \\mu\\right)}{\\mu^2}
      = 2 \\left(1 + \\frac{\\mu^2}{16} + \\dots\\right),

    Q = 8\\left[\\mu g - 1 - (g - 1)\\left(3 - \\frac{2}{\\mu}\\right)\\right]
      = 2 \\mu \\left(1 - \\frac{\\mu^2}{16} + \\dots\\right),
      \\quad g = \\frac{1}{\\sqrt{1-\\mu}},

from the crank-angle averages <s^n / (1 - mu s)> of s = sin^2 theta (G_0 = g,
G_n = (G_{n-1} - <s^{n-1}>)/mu). To leading order T_2 = 2 (M_p R^2 - dI lambda^2) omega^2
sin 2 theta: 2 M_p R^2 = 0.006614 omega^2 N m for Table 3's lumped M_p = 1.67 kg (the exact
series gives 0.006617 omega^2 for the four cylinders, mu^2/16 higher), 0.00696 omega^2 with
Table 4's rod (dI = 0.00349 - 1.13 x 0.045 x 0.11 = -0.00210 kg m^2).

Firing torque
-------------
The gas pressure p (above the crankcase's) on a piston of area A turns the crank with
p A (-dx/dtheta); the block takes the reaction. Over the four-stroke cycle (4 pi) its mean is
the indicated work over the cycle, IMEP V_d / (4 pi) (V_d the swept volume of all
cylinders); the in-line four fires every 180 deg, so only the orders 2, 4, ... remain, four
times each cylinder's. :class:`FiringTorque` holds the mean and the second order: from a
cylinder-pressure curve (:meth:`FiringTorque.from_pressure`), or given as an amplitude and a
phase (assumed: the paper gives no gas-pressure data).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .._fields import checked, field_spec, parameter_set
from .._validate import nonnegative, positive
from .params import Engine

__all__ = [
    "DEFAULT_DISPLACEMENT",
    "DEFAULT_IMEP",
    "FiringTorque",
    "inertia_torque_coefficient",
    "torque_polynomials",
]

DEFAULT_IMEP = 4.0e5
"""Indicated mean effective pressure of the default firing torque, Pa (**assumed**: a light
part load, 18 mph cruising at 1500 rpm)."""

DEFAULT_DISPLACEMENT = 2.0e-3
"""Swept volume of the four cylinders, m^3 (**assumed**: 2 L; Table 3's stroke 2R = 89 mm
with an 84.6 mm bore)."""

DEFAULT_AMPLITUDE_RATIO = 1.9
"""Second-order gas torque amplitude over the mean torque (**assumed**). An idealized part-load
cylinder pressure of a spark-ignition engine with Table 3's crank (compression ratio 10,
polytropic exponent 1.3, 0.6 bar intake, a Wiebe burn from 10 deg before to 40 deg after TDC,
peak 21.6 bar at 20 deg after TDC, IMEP 4.8 bar) gives 1.91 by
:meth:`FiringTorque.from_pressure`; a harder burn (peak 27 bar, IMEP 6.7 bar) 1.66."""

DEFAULT_PHASE = math.radians(-96.0)
"""Phase of the second-order gas torque on the crankshaft against cos 2 theta, rad
(**assumed**: the same curve gives -95.6 deg, -96.5 deg for the harder burn; the torque peaks
about 48 crank deg after each TDC). Against the inertia torque (sin 2 theta on the block) the
gas torque's reaction is nearly in antiphase: the two cancel near 1260 rpm at the default."""


def torque_polynomials(rod_ratio: float) -> tuple[float, float]:
    """The factors P(mu) and Q(mu) of the in-line four's second-order inertia torque.

    Parameters
    ----------
    rod_ratio : float
        lambda = R / L, in (0, 1).

    Returns
    -------
    (P, Q) : floats
        Dimensionless; P -> 2 and Q / mu -> 2 as lambda -> 0 (see the module); below
        mu = 1e-3 their series.
    """
    lam = positive("rod_ratio", rod_ratio)
    if lam >= 1.0:
        raise ValueError(f"rod_ratio must be below 1, got {rod_ratio!r}")
    mu = lam * lam
    if mu < 1e-3:  # the closed forms lose digits to cancellation there
        return 2.0 + mu**2 / 8, 2.0 * mu * (1.0 - mu**2 / 16)
    g = 1.0 / math.sqrt(1.0 - mu)
    p = 8.0 / mu - 4.0 - 8.0 * (2.0 - mu) * (math.sqrt(1.0 - mu) - 1.0 + mu) / mu**2
    q = 8.0 * (mu * g - 1.0 - (g - 1.0) * (3.0 - 2.0 / mu))
    return p, q


def inertia_torque_coefficient(crank_train: Engine) -> complex:
    """The in-line four's second-order inertia torque on the block per omega^2, closed form.

    .. math:: T_2 = \\mathrm{Re}\\left[c\\, \\omega^2 e^{2 i \\theta}\\right],\\quad
        c = -i \\left[M_p R^2 P(\\lambda^2) - \\Delta I\\, Q(\\lambda^2)\\right]

    Parameters
    ----------
    crank_train : Engine
        The crank train (a lumped Table 3 engine: massless rod, dI = 0).

    Returns
    -------
    complex
        N m s^2, phasor e^{+2 i theta} (the torque is c omega^2 sin 2 theta for real -ic).

    Examples
    --------
    >>> from mountctl.engine.presets import yim2002_crank_train, yim2002_engine
    >>> round(abs(inertia_torque_coefficient(yim2002_crank_train())), 5)  # Table 4
    0.00696
    >>> round(abs(inertia_torque_coefficient(yim2002_engine())), 5)  # Table 3, lumped
    0.00662
    """
    if not isinstance(crank_train, Engine):
        raise ValueError(f"crank_train must be an Engine, got {crank_train!r}")
    p, q = torque_polynomials(crank_train.rod_ratio)
    defect = crank_train.rod_inertia - crank_train.two_mass_inertia
    return -1j * (crank_train.reciprocating_mass * crank_train.crank_radius**2 * p - defect * q)


@parameter_set
@dataclass(frozen=True)
class FiringTorque:
    """The gas torque of the in-line four on its crankshaft: mean and second order.

    .. math::

        T_{gas}(t) = \\bar T + A \\cos(2\\theta + \\varphi),\\qquad
        \\bar T = \\frac{p_{mi} V_d}{4\\pi}

    The block (the powertrain) takes the reaction, -T_gas, about the crank axis.

    Examples
    --------
    >>> ft = FiringTorque()
    >>> round(ft.mean_torque, 2), round(ft.amplitude, 2)  # N m
    (63.66, 120.96)
    """

    imep: float = field_spec(
        "Pa",
        "Indicated mean effective pressure p_mi (4 bar, assumed).",
        "nonnegative",
        plausible=(1e3, 1e8),
        paper_unit="bar",
        default=DEFAULT_IMEP,
    )
    displacement: float = field_spec(
        "m^3",
        "Swept volume of all four cylinders V_d (2 L, assumed).",
        plausible=(1e-5, 0.05),
        paper_unit=("litres", "cm^3"),
        default=DEFAULT_DISPLACEMENT,
    )
    amplitude: float | None = field_spec(
        "N m",
        "Second-order amplitude A; None: ``DEFAULT_AMPLITUDE_RATIO`` times the mean "
        "torque (assumed).",
        "nonnegative",
        optional=True,
        default=None,
    )
    phase: float = field_spec(
        "rad",
        "Phase phi of the second order against cos 2 theta, theta = 0 at a TDC of cylinder 1 "
        "(``DEFAULT_PHASE``, -96 deg, assumed).",
        "finite",
        plausible=(0.0, 2 * math.pi),
        paper_unit="degrees",
        default=DEFAULT_PHASE,
    )
    source: str = field_spec(
        "-",
        "Where the second order comes from (set by :meth:`from_pressure`).",
        ("assumed", "pressure curve"),
        default="assumed",
    )

    def __post_init__(self):
        with checked(self):
            if self.amplitude is None:
                amp = DEFAULT_AMPLITUDE_RATIO * self.mean_torque
                object.__setattr__(self, "amplitude", amp)

    @property
    def mean_torque(self) -> float:
        """IMEP V_d / (4 pi), N m: the indicated work of a four-stroke cycle per 4 pi."""
        return self.imep * self.displacement / (4.0 * math.pi)

    @property
    def phasor(self) -> complex:
        """Second-order gas torque on the crankshaft, A e^{i phi}, N m (phasor e^{2 i theta})."""
        return self.amplitude * complex(math.cos(self.phase), math.sin(self.phase))

    @classmethod
    def from_pressure(
        cls,
        crank_angle,
        pressure,
        crank_train: Engine,
        displacement: float = DEFAULT_DISPLACEMENT,
        *,
        crankcase_pressure: float = 101325.0,
    ) -> FiringTorque:
        """The firing torque of a measured (or modelled) cylinder-pressure curve.

        Parameters
        ----------
        crank_angle : array_like
            Uniformly spaced crank angles of one four-stroke cycle of cylinder 1, rad,
            theta = 0 at a TDC, covering [theta_0, theta_0 + 4 pi) (the end point left out).
        pressure : array_like
            Absolute cylinder pressure at those angles, Pa.
        crank_train : Engine
            Its crank radius and rod length give the piston's motion x(theta).
        displacement : float
            Swept volume of the four cylinders, m^3 (the piston area is V_d / (8 R)).
        crankcase_pressure : float
            Absolute pressure under the pistons, Pa.

        Returns
        -------
        FiringTorque
            IMEP from the curve's indicated work (the loop integral of p dV over V_d / 4),
            the second order four times the single cylinder's (source ``"pressure curve"``).
        """
        if not isinstance(crank_train, Engine):
            raise ValueError(f"crank_train must be an Engine, got {crank_train!r}")
        th = np.asarray(crank_angle, dtype=float)
        p = np.asarray(pressure, dtype=float)
        if th.ndim != 1 or th.shape != p.shape or th.size < 64:
            raise ValueError(
                "crank_angle and pressure must be 1-D arrays of the same length >= 64, got "
                f"shapes {th.shape} and {p.shape}"
            )
        if not (np.all(np.isfinite(th)) and np.all(np.isfinite(p)) and np.all(p >= 0)):
            raise ValueError("crank_angle and pressure must be finite, the pressure >= 0 (Pa)")
        step = 4.0 * math.pi / th.size
        if np.max(np.abs(np.diff(th) - step)) > 1e-6 * step:
            raise ValueError(
                f"crank_angle must cover one cycle (4 pi) uniformly: step 4 pi / {th.size} "
                f"= {step:.6g} rad expected"
            )
        vd = positive("displacement", displacement)
        r, lam = crank_train.crank_radius, crank_train.rod_ratio
        area = vd / (crank_train.cylinders * 2.0 * r)
        sn, cs = np.sin(th), np.cos(th)
        dx = -r * sn - r * lam * sn * cs / np.sqrt(1.0 - (lam * sn) ** 2)  # dx/dtheta
        torque = (p - nonnegative("crankcase_pressure", crankcase_pressure)) * area * (-dx)
        work = float(np.sum(torque) * step)  # p dV over the cycle (the constant part: 0)
        coef = 2.0 * np.sum(torque * np.exp(-2j * th)) / th.size  # order 2: e^{2 i theta}
        amp4 = crank_train.cylinders * coef
        return cls(
            imep=max(work / (vd / crank_train.cylinders), 0.0),
            displacement=vd,
            amplitude=float(abs(amp4)),
            phase=float(np.angle(amp4)),
            source="pressure curve",
        )
