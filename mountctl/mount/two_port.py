r"""The hydraulic mount's linear dynamics, written once for NumPy arrays and CasADi symbols.

With the base fixed, the top driven at the phasor X, and at one angular frequency omega, the
chamber displacement X_c (chamber coordinates, paper eq. 4) and the decoupler plate's X_d solve

.. math::

    \begin{pmatrix} K_b^* + Z_f & \lambda K_b^* \\ \lambda K_b^* & \lambda^2 K_b^* + Z_d
    \end{pmatrix}
    \begin{pmatrix} X_c \\ X_d \end{pmatrix}
    = K_b^* X \begin{pmatrix} 1 \\ \lambda \end{pmatrix}
    - \begin{pmatrix} U_t \\ U_c \end{pmatrix}
    - A_c\,\delta p \begin{pmatrix} 1 \\ \lambda \end{pmatrix}

with the main rubber K_m^* and the bulge compliance K_b^* (eq. 6) under their rubber model, the
fluid's impedance Z_f = -omega^2 M_e + i omega c_t (plug flow, M_e = rho L_t A_c^2 / A_t, eq.
7, with a linearised track damping c_t; or the Womersley impedance of
:mod:`mountctl.mount.track_flow`), the plate Z_d = k_d + k_c - omega^2 m_d + i omega c_d
(lambda = A_d / A_c; no decoupler: the first row alone), and the open channels' forces: the
track's loss force U_t (eq. 5 in chamber coordinates), the cage force U_c and the cavitation
law's pressure correction delta p (:mod:`mountctl.mount.cavitation`). The bulge force is
F_b = K_b^* (X - X_c - lambda X_d), and

.. math::

    f_{base} = K_m^* X + F_b - A_c\,\delta p, \qquad p_{chamber} = -(F_b - A_c\,\delta p) / A_c,
    \qquad p_{linear} = -F_b / A_c.

Closed channels (U_t = c_t i omega X_c, U_c = k_c X_d) give K*(omega) = f_base / X: K_m at
omega = 0 (with an elastic rubber) and K_m + K_b as omega -> infinity.

The equations are written once, in the time domain, by :func:`mount_equations` over linear
forms (:mod:`mountctl.mount.algebra`) and an evaluator of the kinematics and the elements.
:func:`two_port` evaluates them at the phasors of each frequency, on NumPy complex arrays or
on CasADi pairs, from the named numbers of :class:`MountNumbers`: the frequency response, the
harmonic balance's gains at each harmonic and the exact derivatives of the fit and the tuning.
:func:`mountctl.mount.block_matrices.hydraulic_matrices` evaluates them over the states of
the python-control block.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import casadi as ca
import numpy as np

from .algebra import Form, complex_pair
from .params import HydraulicMount

__all__ = [
    "NUMBER_FIELDS",
    "MountNumbers",
    "TwoPortResponse",
    "hysteretic",
    "laminar_track_damping",
    "mount_equations",
    "two_port",
]


def laminar_track_damping(p):
    """The laminar (Poiseuille) track damping in chamber coordinates, N s/m.

    .. math::

        c_t = \\frac{32 \\rho \\nu L_t A_c^2}{D_h^2 A_t}

    the slope of eq. (5)'s loss force at zero flow for f = 64 / Re, times (A_c/A_t)^2.

    Parameters
    ----------
    p : HydraulicMount or MountNumbers
        Any record with ``density`` (kg/m^3), ``viscosity`` (m^2/s), ``track_length`` (m),
        ``chamber_area``, ``track_area`` (m^2) and ``track_diameter`` (m); floats or CasADi
        symbols.

    Returns
    -------
    float or CasADi symbol
        N s/m.

    Examples
    --------
    >>> from mountctl.mount.presets import yim2002_mount
    >>> round(laminar_track_damping(yim2002_mount()), 3)
    144.444
    """
    mu_l = p.density * p.viscosity * p.track_length
    return 32.0 * mu_l * p.chamber_area**2 / (p.track_diameter**2 * p.track_area)


@dataclass(frozen=True)
class MountNumbers:
    """The named numbers of a hydraulic mount's linear dynamics (SI units).

    Fields are floats or CasADi scalars, so that :func:`two_port` runs on either. The
    decoupler's fields are None without a decoupler.

    Attributes
    ----------
    k_rubber, k_bulge : float
        Main-rubber and bulge stiffness K_m, K_b, N/m.
    eta_rubber, eta_bulge : float
        Their loss factors.
    chamber_area, track_area : float
        A_c, A_t, m^2.
    track_length, track_diameter : float
        L_t, D_h, m.
    minor_loss : float
        Minor loss coefficient K of eq. (5).
    density, viscosity : float
        rho (kg/m^3), nu (m^2/s).
    friction : float
        A constant Darcy friction factor (0 for a friction model given by name).
    decoupler_area, decoupler_mass, decoupler_stiffness, decoupler_damping : float or None
        A_d (m^2), m_d (kg), k_d (N/m), c_d (N s/m).
    cage_stiffness : float or None
        The cage's small-signal stiffness k_c, N/m (the closed channel's slope).
    actuator_area, actuator_mass, actuator_stiffness, actuator_damping : float or None
        An actuator piston on the upper chamber: A_a (m^2), m_a (kg), its suspension k_a
        (N/m) and c_a (N s/m); None without an actuator.
    force_constant : float or None
        The coil's force constant K_f, N/A (equal to its back-EMF constant, V s/m).
    coil_resistance, coil_inductance : float or None
        R (ohm) and L (H) of a voltage-driven coil; None for a current-driven coil.
    """

    k_rubber: object
    eta_rubber: object
    k_bulge: object
    eta_bulge: object
    chamber_area: object
    track_area: object
    track_length: object
    track_diameter: object
    minor_loss: object
    density: object
    viscosity: object
    friction: object
    decoupler_area: object = None
    decoupler_mass: object = None
    decoupler_stiffness: object = None
    decoupler_damping: object = None
    cage_stiffness: object = None
    actuator_area: object = None
    actuator_mass: object = None
    actuator_stiffness: object = None
    actuator_damping: object = None
    force_constant: object = None
    coil_resistance: object = None
    coil_inductance: object = None

    @classmethod
    def of(cls, mount: HydraulicMount, cage_stiffness=None, actuator=None) -> MountNumbers:
        """The numbers of a mount (``cage_stiffness``: the cage's slope, N/m, if any).

        ``actuator`` is any record with ``area`` (m^2), ``mass`` (kg), ``stiffness`` (N/m),
        ``damping`` (N s/m), ``force_constant`` (N/A), ``resistance`` (ohm) and
        ``inductance`` (H, or None for a current-driven coil), or None.
        """
        kw = {name: getattr(mount, name) for name in NUMBER_FIELDS}
        if actuator is not None:
            kw.update({
                f: getattr(actuator, a) for f, a in zip(_ACTUATOR_FIELDS, _ACTUATOR_ATTRS,
                                                        strict=True)
            })  # fmt: skip
            if actuator.inductance is None:
                kw.update(coil_resistance=None, coil_inductance=None)
        if isinstance(kw["friction"], str):
            kw["friction"] = 0.0
        d = mount.decoupler
        if d is not None:
            kw.update(
                decoupler_area=d.area,
                decoupler_mass=d.mass,
                decoupler_stiffness=d.stiffness,
                decoupler_damping=d.damping,
                cage_stiffness=cage_stiffness,
            )
        return cls(**kw)

    @classmethod
    def symbols(cls, decoupler: bool) -> tuple[MountNumbers, ca.SX, ca.SX | None]:
        """Symbolic numbers: (record, SX vector of :data:`NUMBER_FIELDS`, SX of the
        decoupler's five fields or None)."""
        p = ca.SX.sym("p", len(NUMBER_FIELDS))
        kw = {name: p[i] for i, name in enumerate(NUMBER_FIELDS)}
        dec = None
        if decoupler:
            dec = ca.SX.sym("d", len(_DECOUPLER_FIELDS))
            kw.update({name: dec[i] for i, name in enumerate(_DECOUPLER_FIELDS)})
        return cls(**kw), p, dec

    def vector(self) -> np.ndarray:
        """The values of :data:`NUMBER_FIELDS`, in that order (float)."""
        return np.array([float(getattr(self, n)) for n in NUMBER_FIELDS])

    def decoupler_vector(self) -> np.ndarray | None:
        """The decoupler's five values (A_d, m_d, k_d, c_d, k_c), or None."""
        if self.decoupler_area is None:
            return None
        return np.array([float(getattr(self, n)) for n in _DECOUPLER_FIELDS])

    fluid_mass = property(
        HydraulicMount.equivalent_fluid_mass.fget,
        doc="M_e = rho L_t A_c^2 / A_t, kg (eq. 7): the parameter set's own formula.",
    )


_DECOUPLER_FIELDS = ("decoupler_area", "decoupler_mass", "decoupler_stiffness",
                     "decoupler_damping", "cage_stiffness")  # fmt: skip
_ACTUATOR_FIELDS = ("actuator_area", "actuator_mass", "actuator_stiffness", "actuator_damping",
                    "force_constant", "coil_resistance", "coil_inductance")  # fmt: skip
_ACTUATOR_ATTRS = ("area", "mass", "stiffness", "damping", "force_constant", "resistance",
                   "inductance")  # fmt: skip
NUMBER_FIELDS = tuple(
    f.name
    for f in dataclasses.fields(MountNumbers)
    if f.name not in _DECOUPLER_FIELDS + _ACTUATOR_FIELDS
)
"""The mount's own numbers of :class:`MountNumbers` (the decoupler's aside), in vector order."""


def hysteretic(hyst=1.0):
    """The hysteretic rubber K (1 + i eta hyst) as a rubber model of :func:`two_port`.

    Parameters
    ----------
    hyst : float, array or CasADi symbol
        1 where the rubber is hysteretic (omega > 0), 0 where it is elastic (the mean).

    Returns
    -------
    callable
        ``rubber(k, eta, omega)`` -> complex stiffness, N/m.
    """

    def rubber(k, eta, omega):
        return complex_pair(k + 0.0 * omega, k * eta * hyst + 0.0 * omega)

    return rubber


def mount_equations(p: MountNumbers, ev) -> dict:
    r"""The module's equations, once: accelerations and outputs as linear forms.

    .. math::

        M_e \ddot x_c = F_b - A_c\,\delta p - c_t \dot x_c - f_{fluid} - U_t,\qquad
        m_d \ddot x_d = \lambda (F_b - A_c\,\delta p) - (k_d + k_c) x_d - c_d \dot x_d - U_c

    with F_b the bulge element on the deformation x_r - x_c - lambda x_d (eqs. 4-7) and
    f_fluid the track's unsteady force beyond the plug-flow mass (none for plug flow). An
    actuator piston (area A_a, lambda_a = A_a / A_c, stroke x_a positive into the chamber)
    sweeps the volume A_a x_a as the plate does, driven by its coil's force K_f i:

    .. math::

        m_a \ddot x_a = \lambda_a (F_b - A_c\,\delta p) - k_a x_a - c_a \dot x_a + K_f i,
        \qquad L \dot i = u - R i - K_f \dot x_a

    (the coil's back-EMF constant equals its force constant; a current-driven coil has the
    current i as its input).

    Parameters
    ----------
    p : MountNumbers
        The mount's numbers.
    ev : evaluator
        Supplies the kinematics and the elements: ``ev.top()`` -> (x_r, v_r), ``ev.coordinate
        (name)`` -> (x, v) of ``"chamber"`` or ``"plate"``, ``ev.rubber(k, eta, x, v, prefix)``
        -> the element's force, ``ev.input(name)`` -> an open channel's input (an empty form
        when closed), ``ev.fluid(x_c, v_c)`` -> f_fluid, and ``ev.track_damping`` (N s/m),
        ``ev.cage`` (close the cage with ``p.cage_stiffness``); with a voltage-driven
        actuator ``ev.current(name)`` -> the coil current (a first-order unknown, A).

    Returns
    -------
    dict
        ``"chamber"`` and ``"plate"`` (the accelerations, m/s^2; no plate without a
        decoupler), ``"f_base"`` (N), ``"p_chamber"``, ``"p_linear"`` (Pa), ``"x_chamber"``,
        ``"v_chamber"``, ``"x_plate"`` (m, m/s); with an actuator ``"act"`` (its piston's
        acceleration, m/s^2), ``"x_act"``, ``"v_act"`` (m, m/s), ``"i_act"`` (A) and, for a
        voltage-driven coil, ``"coil"`` (di/dt, A/s) and ``"u_act"`` (the drive, V).
    """
    x_r, v_r = ev.top()
    x_c, v_c = ev.coordinate("chamber")
    f_m = ev.rubber(p.k_rubber, p.eta_rubber, x_r, v_r, "rubber")
    bulge_x, bulge_v = x_r - x_c, v_r - v_c
    plate = p.decoupler_area is not None
    if plate:
        lam = p.decoupler_area / p.chamber_area
        x_d, v_d = ev.coordinate("plate")
        bulge_x, bulge_v = bulge_x - x_d * lam, bulge_v - v_d * lam
    actuator = p.actuator_area is not None
    if actuator:
        lam_a = p.actuator_area / p.chamber_area
        x_a, v_a = ev.coordinate("act")
        bulge_x, bulge_v = bulge_x - x_a * lam_a, bulge_v - v_a * lam_a
    f_b = ev.rubber(p.k_bulge, p.eta_bulge, bulge_x, bulge_v, "bulge")
    f_eff = f_b - ev.input("dp_cavitation") * p.chamber_area
    track = v_c * ev.track_damping + ev.fluid(x_c, v_c) + ev.input("f_track")
    out = {
        "chamber": (f_eff - track) / p.fluid_mass,
        "f_base": f_m + f_eff,
        "p_chamber": f_eff * (-1.0 / p.chamber_area),
        "p_linear": f_b * (-1.0 / p.chamber_area),
        "x_chamber": x_c,
        "v_chamber": v_c,
    }
    if plate:
        k_plate = p.decoupler_stiffness + (p.cage_stiffness if ev.cage else 0.0)
        force = f_eff * lam - x_d * k_plate - v_d * p.decoupler_damping - ev.input("f_cage")
        out.update(plate=force / p.decoupler_mass, x_plate=x_d)
    if actuator:
        if p.coil_inductance is None:  # an ideal current amplifier: the current is the input
            i_a = ev.input("i_act")
        else:
            i_a = ev.current("i_act")
            u_a = ev.input("u_act")
            emf = u_a - i_a * p.coil_resistance - v_a * p.force_constant
            out.update(coil=emf / p.coil_inductance, u_act=u_a)
        force = (
            f_eff * lam_a - x_a * p.actuator_stiffness - v_a * p.actuator_damping
            + i_a * p.force_constant
        )  # fmt: skip
        out.update(act=force / p.actuator_mass, x_act=x_a, v_act=v_a, i_act=i_a)
    return out


class _Phasors:
    """The evaluator of :func:`mount_equations` at the phasors of one frequency omega: the
    unknowns X_chamber, X_plate, every element its complex stiffness."""

    def __init__(self, omega, rubber, fluid, track_damping, cage, inputs):
        self.omega, self.iw = omega, complex_pair(0.0 * omega, omega)
        self._rubber, self._fluid, self.inputs = rubber, fluid, inputs
        self.track_damping, self.cage = track_damping, cage

    def top(self):
        return Form(x_top=1.0), Form(x_top=self.iw)

    def coordinate(self, name):
        return Form({name: 1.0}), Form({name: self.iw})

    def current(self, name):
        return Form({name: 1.0})

    def rubber(self, k, eta, x, v, prefix):
        return x * self._rubber(k, eta, self.omega)

    def input(self, name):
        return Form({name: 1.0}) if name in self.inputs else Form()

    def fluid(self, x_c, v_c):
        return Form() if self._fluid is None else x_c * self._fluid

    def solve(self, eq):
        """X_chamber, X_plate per input: -omega^2 X = acceleration, solved."""
        w2 = self.omega * self.omega
        names = ["chamber", "plate"] if "plate" in eq else ["chamber"]
        res = [eq[n] + Form({n: w2}) for n in names]  # = 0
        if "act" in eq:  # the actuator's piston and, voltage-driven, its coil current
            names.append("act")
            res.append(eq["act"] + Form(act=w2))
            if "coil" in eq:  # i omega I = di/dt
                names.append("i_act")
                res.append(eq["coil"] - Form(i_act=self.iw))
            return names, self._eliminate(names, res)
        m = [[r.get(n, 0.0) for n in names] for r in res]
        if len(names) == 2:
            det = m[0][0] * m[1][1] - m[0][1] * m[1][0]
            inv = [[m[1][1] / det, -m[0][1] / det], [-m[1][0] / det, m[0][0] / det]]
        else:
            inv = [[1.0 / m[0][0]]]
        sol = {}
        for u in self.inputs:
            b = [-r.get(u, 0.0) for r in res]
            sol[u] = [sum(i * x for i, x in zip(row, b, strict=True)) for row in inv]
        return names, sol

    def _eliminate(self, names, res):
        """Gaussian elimination of the residuals (no pivoting: each diagonal holds a mass,
        stiffness or resistance term), on any number type."""
        n = len(names)
        m = [[r.get(c, 0.0) for c in names] for r in res]
        rhs = [[-r.get(u, 0.0) for u in self.inputs] for r in res]
        for k in range(n):
            for i in range(k + 1, n):
                f = m[i][k] / m[k][k]
                m[i] = [a - f * b for a, b in zip(m[i], m[k], strict=True)]
                rhs[i] = [a - f * b for a, b in zip(rhs[i], rhs[k], strict=True)]
        x = [None] * n
        for k in reversed(range(n)):
            acc = rhs[k]
            for j in range(k + 1, n):
                acc = [a - m[k][j] * b for a, b in zip(acc, x[j], strict=True)]
            x[k] = [a / m[k][k] for a in acc]
        return {u: [x[k][j] for k in range(n)] for j, u in enumerate(self.inputs)}


@dataclass(frozen=True, eq=False)
class TwoPortResponse:
    """The responses of :func:`two_port` to each of its inputs (complex; per unit input).

    Each attribute maps an input name (``"x_top"`` per m; ``"f_track"``, ``"f_cage"`` per N;
    ``"dp_cavitation"`` per Pa) to the response of one output.

    Attributes
    ----------
    x_chamber, v_chamber, x_plate : dict
        X_c (m), i omega X_c (m/s), X_d (m; absent without a decoupler).
    f_base, p_chamber, p_linear : dict
        f_base (N), p_chamber and p_linear (Pa).
    x_act, v_act, i_act : dict
        The actuator's stroke (m), velocity (m/s) and coil current (A); empty without one
        (responses per V of ``"u_act"`` or per A of ``"i_act"``).
    """

    x_chamber: dict
    v_chamber: dict
    x_plate: dict
    f_base: dict
    p_chamber: dict
    p_linear: dict
    x_act: dict = dataclasses.field(default_factory=dict)
    v_act: dict = dataclasses.field(default_factory=dict)
    i_act: dict = dataclasses.field(default_factory=dict)


def two_port(
    p: MountNumbers,
    omega,
    *,
    rubber=None,
    fluid=None,
    track_damping=0.0,
    cage: bool = False,
    inputs=("x_top",),
) -> TwoPortResponse:
    """The module's equations at angular frequencies ``omega``: responses to each input.

    Parameters
    ----------
    p : MountNumbers
        The mount's numbers (floats, or CasADi symbols for exact derivatives).
    omega : float, ndarray or CasADi symbol
        Angular frequency, rad/s.
    rubber : callable, optional
        ``rubber(k, eta, omega)`` -> K^* (N/m) of the main rubber and the bulge; default
        :func:`hysteretic`.
    fluid : complex ndarray, optional
        Z_f (N/m) of the track's fluid; default plug flow -omega^2 M_e.
    track_damping : float
        A linear track damping c_t closing the track (N s/m, chamber coordinates); 0 for the
        open channel.
    cage : bool
        Close the cage with its small-signal stiffness (``p.cage_stiffness``).
    inputs : sequence of str
        Inputs to respond to: ``"x_top"``, ``"f_track"``, ``"f_cage"``, ``"dp_cavitation"``
        and, with an actuator, ``"u_act"`` (V, voltage-driven) or ``"i_act"`` (A).

    Returns
    -------
    TwoPortResponse

    Examples
    --------
    Static and high-frequency stiffness of the Table 3 mount with an elastic rubber:

    >>> import numpy as np
    >>> from mountctl.mount.presets import yim2002_mount
    >>> m = yim2002_mount()
    >>> k = two_port(MountNumbers.of(m), np.array([0.0, 1e8]), rubber=hysteretic(0.0))
    >>> k_static, k_high = k.f_base["x_top"].real
    >>> bool(k_static == m.k_rubber), bool(np.isclose(k_high, m.k_rubber + m.k_bulge))
    (True, True)
    """
    ev = _Phasors(
        omega, hysteretic() if rubber is None else rubber,
        None if fluid is None else fluid + (omega * omega) * p.fluid_mass, track_damping,
        cage, list(inputs),
    )  # fmt: skip
    eq = mount_equations(p, ev)
    names, sol = ev.solve(eq)
    out = {}
    keys = ("x_chamber", "v_chamber", "x_plate", "f_base", "p_chamber", "p_linear", "x_act",
            "v_act", "i_act")  # fmt: skip
    for key in keys:
        form = eq.get(key)
        out[key] = {}
        if form is None:
            continue
        for u in ev.inputs:
            val = form.get(u, 0.0)
            for n, x in zip(names, sol[u], strict=True):
                val = val + form.get(n, 0.0) * x
            out[key][u] = val
    return TwoPortResponse(**out)
