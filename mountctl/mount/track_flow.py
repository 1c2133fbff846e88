r"""Unsteady laminar (Womersley) flow in the inertia track: its exact impedance and a fit.

Oscillating laminar flow in a circular duct of radius a and flow area A has the exact linear
impedance (pressure drop per volume flow, Pa s/m^3; Womersley's solution) below. The track is
modelled as such a duct with A = A_t (its area sets the plug-flow mass) and the radius
a = ``HydraulicMount.womersley_radius``: ``track_radius`` when given, else D_h / 2 (its hydraulic
diameter then sets the Stokes layer and the steady resistance 8 mu L / (A a^2), i.e. f Re = 64).
That default is an assumption, not a real duct unless A_t = pi D_h^2 / 4: the paper's 3 mm
track has A_t = 9 mm^2 against pi (1.5 mm)^2 = 7.07 mm^2, as a square 3 mm x 3 mm duct, whose
exact f Re is 56.9, not 64 (its laminar resistance is about 11 % lower than the model's). A
round track of area A_t is ``track_radius = sqrt(A_t / pi)``.

.. math::

    Z(\omega) = \frac{i\omega\rho L}{A\,(1 - 2 J_1(ka) / (ka J_0(ka)))},\qquad
    k = \sqrt{-i\omega/\nu}

(1 - 2 J_1(ka) / (ka J_0(ka)) = -J_2(ka) / J_0(ka) by the recurrence; with J_n(i x) = i^n
I_n(x) evaluated as below by ``scipy.special.ive``, exponentially scaled, so no overflow at
large |k a|). Its steady limit is Poiseuille's
resistance 8 mu L / (A a^2) (f Re = 64) with the inertance (4/3) rho L / A; its high-frequency
limit the plug-flow inertance rho L / A. In chamber coordinates (paper eq. 4) the fluid's force
per chamber displacement is Z_f = i omega A_c^2 Z(omega); plug flow gives Z_f = -omega^2 M_e.

Z depends on the design only through scalings: with R_0 = 8 mu L / (A a^2) and the dimensionless
frequency sigma = omega a^2 / nu (the Womersley number squared), Z = R_0 zeta(i sigma) with

.. math::

    \zeta(\tilde s) = \frac{\tilde s\, I_0(\sqrt{\tilde s})}{8\, I_2(\sqrt{\tilde s})}
    \approx 1 + \frac{\tilde s}{8} + \sum_{j=1}^{4} \frac{c_j \tilde s}{\tilde s + q_j}.

The rational fit (right) keeps the steady resistance and the plug-flow mass exact and adds four
Maxwell branches (passive: c_j, q_j > 0), four states in the time domain. It was fitted once,
by least squares of the relative errors of the real and the imaginary part on 500 log-spaced
points of sigma in [0.02, 6000] (30 random starts, then Lawson reweighting towards the
minimax): both parts are within 0.94 % for every sigma <= 6000 (Womersley number <= 77;
0.1-200 Hz of the Table 3 mount is sigma = 0.79-1571). Every design uses the same constants.
In the blocks the fit's 0.85 % (real part) and 0.93 % (imaginary part) in the impedance become
up to 2.66 % in |K*| (at 9.72 Hz) and 1.08 deg in the loss angle (at 8.82 Hz) for Table 3 with
the default Prony rubber (2.70 % and 1.15 deg with the viscous rubber, 4.5 % and 1.9 deg with
the elastic one), against the same block with the exact impedance, 0.1-200 Hz: near the track
resonance K* is most sensitive to the fluid's damping. The harmonic balance and the frequency
response with the hysteretic rubber use the exact impedance.
"""

from __future__ import annotations

import dataclasses
import math
from functools import partial

import numpy as np
from scipy.special import ive

from ..nonlinear.lure import FrequencyElement
from .params import HydraulicMount
from .two_port import laminar_track_damping

__all__ = [
    "FIT_POLES",
    "FIT_RESIDUES",
    "FIT_SIGMA_MAX",
    "STOKES_REYNOLDS_LIMIT",
    "chamber_impedance",
    "fit_force",
    "fit_impedance",
    "impedance_ratios",
    "laminar_breakdown",
    "plug_flow_block",
    "quasi_steady_error",
    "quasi_steady_excess",
    "stokes_reynolds_number",
    "stroke_ratio",
    "track_elements",
    "track_impedance",
    "womersley_number",
]

FIT_RESIDUES = (0.7219, 1.7286, 4.0, 11.8475)
"""c_j of the rational fit of zeta (dimensionless)."""
FIT_POLES = (30.6667, 168.3657, 909.4182, 5271.3475)
"""q_j of the rational fit of zeta, in units of nu / a^2 (rad/s per (nu / a^2))."""
FIT_SIGMA_MAX = 6000.0
"""Largest dimensionless frequency omega a^2 / nu where the fit holds to 1 %."""
STOKES_REYNOLDS_LIMIT = 500.0
"""Stokes-layer Reynolds number U delta / nu above which the laminar solution is doubtful."""

_SERIES_SIGMA = 1e-3  # below: the series of zeta in s~ (exact at 0)


def _check_omega(omega) -> np.ndarray:
    w = np.asarray(omega, dtype=float)
    bad = ~np.isfinite(w) | (w < 0)
    if np.any(bad):
        raise ValueError(f"omega must be finite and >= 0 rad/s, got {w[bad].ravel()[0]!r}")
    return w


def _check_mount(mount) -> HydraulicMount:
    if not isinstance(mount, HydraulicMount):
        raise ValueError(f"mount must be a HydraulicMount, got {mount!r}")
    return mount


def _zeta(sigma):
    """Z / R_0 at the dimensionless frequency sigma = omega a^2 / nu (>= 0), complex.

    s~ I_0(sqrt(s~)) / (8 I_2(sqrt(s~))) with the exponentially scaled ``scipy.special.ive``
    (the scalings cancel: no overflow at large sigma); below sigma = 1e-3, where I_2 ~ s~/8
    would underflow towards sigma = 0, its series 1 + s~/6 - s~^2/1152 (next term below
    1e-13).
    """
    sigma = np.asarray(sigma, dtype=float)
    small = sigma <= _SERIES_SIGMA
    s = 1j * np.where(small, 1.0, sigma)
    z = np.sqrt(s)
    with np.errstate(invalid="ignore"):
        out = s * ive(0, z) / (8.0 * ive(2, z))
    t = 1j * sigma
    return np.where(small, 1.0 + t / 6.0 - t * t / 1152.0, out)


def womersley_number(mount: HydraulicMount, freq):
    """Womersley number of the track, a sqrt(omega / nu), at ``freq`` (Hz).

    Parameters
    ----------
    mount : HydraulicMount
        The mount (a = its ``womersley_radius``, nu = viscosity).
    freq : float or array_like
        Hz (>= 0).

    Returns
    -------
    float or ndarray
        Dimensionless.

    Examples
    --------
    >>> from mountctl.mount.presets import yim2002_mount
    >>> m = yim2002_mount()
    >>> round(float(womersley_number(m, m.fluid_resonance_hz)), 2)
    9.34
    """
    w = _check_omega(2 * math.pi * np.asarray(freq, dtype=float))
    return _check_mount(mount).womersley_radius * np.sqrt(w / mount.viscosity)


def _scales(mount: HydraulicMount) -> tuple[float, float]:
    """(R_0 = 8 mu L / (A a^2) in Pa s/m^3, tau = a^2 / nu in s), a the ``womersley_radius``
    (with a = D_h / 2, R_0 A_c^2 is the laminar track damping of
    :func:`~mountctl.mount.two_port.laminar_track_damping`)."""
    a2 = mount.womersley_radius**2
    r0 = 8.0 * mount.density * mount.viscosity * mount.track_length / (mount.track_area * a2)
    return r0, a2 / mount.viscosity


def track_impedance(mount: HydraulicMount, omega):
    """Exact impedance Z(omega) of oscillating laminar flow in the track, Pa s/m^3.

    Parameters
    ----------
    mount : HydraulicMount
        The mount (track length, area and hydraulic diameter, fluid).
    omega : float or array_like
        Angular frequency, rad/s (>= 0; 0 gives Poiseuille's resistance).

    Returns
    -------
    complex ndarray
        Pressure drop per volume flow, shaped as ``omega``.

    Examples
    --------
    >>> from mountctl.mount.presets import yim2002_mount
    >>> m = yim2002_mount()
    >>> r0 = 8 * m.density * m.viscosity * m.track_length / (m.track_area * 0.0015**2)
    >>> bool(abs(track_impedance(m, 0.0) / r0 - 1) < 1e-14)
    True
    """
    w = _check_omega(omega)
    r0, tau = _scales(_check_mount(mount))
    return r0 * _zeta(w * tau)


def fit_impedance(mount: HydraulicMount, omega):
    """The rational fit of :func:`track_impedance` (the time-domain model), Pa s/m^3.

    Parameters
    ----------
    mount : HydraulicMount
        The mount.
    omega : float or array_like
        Angular frequency, rad/s (>= 0).

    Returns
    -------
    complex ndarray
        R_0 (1 + s~/8 + sum_j c_j s~ / (s~ + q_j)), s~ = i omega a^2 / nu.
    """
    w = _check_omega(omega)
    r0, tau = _scales(_check_mount(mount))
    s = 1j * w * tau
    return r0 * (
        1 + s / 8 + sum(c * s / (s + q) for c, q in zip(FIT_RESIDUES, FIT_POLES, strict=True))
    )


def chamber_impedance(mount: HydraulicMount, omega, *, fit: bool = False):
    """Z_f = i omega A_c^2 Z(omega): the fluid's force per chamber displacement, N/m.

    Parameters
    ----------
    mount : HydraulicMount
        The mount.
    omega : float or array_like
        Angular frequency, rad/s (>= 0).
    fit : bool
        Use the rational fit (:func:`fit_impedance`, the blocks' time-domain model) instead
        of the exact impedance.

    Returns
    -------
    complex ndarray
        N/m; plug flow would give -omega^2 M_e.
    """
    w = _check_omega(omega)
    z = fit_impedance(mount, w) if fit else track_impedance(mount, w)
    return 1j * w * mount.chamber_area**2 * z


def impedance_ratios(womersley):
    """Resistance and inertance of the exact impedance against their steady values.

    Parameters
    ----------
    womersley : float or array_like
        Womersley number a sqrt(omega / nu) (>= 0).

    Returns
    -------
    resistance, inertance : ndarray
        Re Z / (8 mu L / (A a^2)) (1 at 0) and (Im Z / omega) / (rho L / A) (4/3 at 0, 1 at
        infinity).
    """
    wo = _check_omega(womersley)
    sigma = wo * wo
    zeta = _zeta(sigma)
    with np.errstate(divide="ignore", invalid="ignore"):
        inertance = np.where(sigma > 0, 8 * zeta.imag / np.where(sigma > 0, sigma, 1), 4 / 3)
    return zeta.real, inertance


def quasi_steady_excess(mount: HydraulicMount, omega):
    r"""What the quasi-steady track leaves out of the fluid's impedance, N/m (chamber coordinates).

    The unsteady track's Z_f = i omega A_c^2 Z(omega) (:func:`chamber_impedance`) replaces
    the quasi-steady plug's -omega^2 M_e and the steady loss law's laminar slope c_0 (the
    Poiseuille damping 32 rho nu L_t A_c^2 / (D_h^2 A_t) for ``friction="laminar"`` or
    ``"churchill"``, zero for the other laws, which have no laminar branch); the rest of the
    loss law is common to both. Their difference

    .. math::

        \Delta Z_f = i\omega A_c^2 Z(\omega) + \omega^2 M_e - i\omega c_0

    moves the dynamic stiffness by about (X_c / X)^2 Delta Z_f (the derivative of K* with
    respect to the chamber's impedance, for any linear mount with a symmetric impedance
    matrix: the square of the chamber gain).

    Parameters
    ----------
    mount : HydraulicMount
        The mount (its track and fluid).
    omega : float or array_like
        Angular frequency, rad/s (>= 0).

    Returns
    -------
    complex ndarray
        N/m, shaped as ``omega`` (zero at omega = 0 when the track's radius is D_h / 2).
    """
    w = _check_omega(omega)
    m = _check_mount(mount)
    c0 = laminar_track_damping(m) if m.friction in ("laminar", "churchill") else 0.0
    return chamber_impedance(m, w) + w * w * m.equivalent_fluid_mass - 1j * w * c0


def stokes_reynolds_number(mount: HydraulicMount, chamber_velocity, freq):
    """Stokes-layer Reynolds number U delta / nu, delta = sqrt(2 nu / omega).

    Parameters
    ----------
    mount : HydraulicMount
        The mount.
    chamber_velocity : float or array_like
        Chamber velocity amplitude |v_c|, m/s (the track velocity is U = (A_c/A_t) |v_c|).
    freq : float or array_like
        Hz (> 0).

    Returns
    -------
    ndarray
        Dimensionless; the laminar solution holds below about ``STOKES_REYNOLDS_LIMIT``.
    """
    f = np.asarray(freq, dtype=float)
    if np.any(~np.isfinite(f) | (f <= 0)):
        raise ValueError(f"freq must be finite and positive, got {f!r} Hz")
    u = _check_mount(mount).area_ratio * np.abs(np.asarray(chamber_velocity, dtype=float))
    delta = np.sqrt(mount.viscosity / (math.pi * f))  # sqrt(2 nu / omega)
    return u * delta / mount.viscosity


def laminar_breakdown(result) -> np.ndarray:
    """Points of a result beyond the laminar solution's validity.

    Parameters
    ----------
    result : DynamicStiffnessResult, EngineResponseResult or ValidityNumbers
        Of a hydraulic mount, with its first harmonic's Stokes-layer Reynolds number
        ``stokes_reynolds`` (:func:`stokes_reynolds_number`).

    Returns
    -------
    ndarray of bool, the shape of ``result.stokes_reynolds``
        True where it exceeds ``STOKES_REYNOLDS_LIMIT`` (never for a linear result, whose
        amplitude is zero).
    """
    return np.asarray(result.stokes_reynolds) > STOKES_REYNOLDS_LIMIT


def stroke_ratio(mount: HydraulicMount, chamber_displacement):
    """Peak-to-peak fluid stroke in the track over its length, 2 (A_c / A_t) |x_c| / L_t.

    Above 1 the fluid leaves the track each cycle: its entry and exit losses, not a developed
    duct flow, set the loss.

    Parameters
    ----------
    mount : HydraulicMount
        The mount.
    chamber_displacement : float or array_like
        Chamber displacement amplitude |x_c| of the first harmonic, m (chamber coordinates).

    Returns
    -------
    ndarray
        Dimensionless.
    """
    m = _check_mount(mount)
    return 2 * m.area_ratio * np.abs(np.asarray(chamber_displacement)) / m.track_length


def quasi_steady_error(mount: HydraulicMount, omega, chamber_gain, stiffness):
    """First-order relative change of K* that the track's oscillating laminar (Womersley)
    impedance would bring to a quasi-steady track, |(X_c / X)^2 Delta Z_f| / |K*|
    (:func:`quasi_steady_excess`).

    Parameters
    ----------
    mount : HydraulicMount
        The mount.
    omega : array_like
        Angular frequency, rad/s.
    chamber_gain : array_like, complex
        X_c / X of the first harmonic (chamber over top displacement).
    stiffness : array_like, complex
        K* = F_1 / X_1, N/m (the same shape as ``chamber_gain``).

    Returns
    -------
    ndarray
        Dimensionless.
    """
    dz = quasi_steady_excess(mount, omega)
    return np.abs(np.asarray(chamber_gain) ** 2 * dz) / np.abs(stiffness)


def _excess_gain(mount: HydraulicMount, omega):
    """A_c^2 Z(omega) - i omega M_e: the track force per chamber velocity beyond the plug mass."""
    w = np.asarray(omega, dtype=float)
    return mount.chamber_area**2 * track_impedance(mount, w) - 1j * w * mount.equivalent_fluid_mass


def plug_flow_block(mount):
    """The mount whose block carries an unsteady track as plug flow (``track_flow=
    "quasi_steady"``): with :func:`track_elements` on that block's ``f_track``/``v_chamber``
    the balance holds the exact Womersley impedance at every harmonic. Any other mount (a
    quasi-steady track, a rubber mount, numeric stiffnesses) is returned as it is.

    Parameters
    ----------
    mount : HydraulicMount, RubberMount or other
        The mount (or a powertrain mount's stiffnesses).

    Returns
    -------
    HydraulicMount, RubberMount or other
        The mount, its track as plug flow where it was unsteady.
    """
    if isinstance(mount, HydraulicMount) and mount.track_flow == "unsteady":
        return dataclasses.replace(mount, track_flow="quasi_steady")
    return mount


def track_elements(mount: HydraulicMount, name: str | None = None) -> list[FrequencyElement]:
    """Frequency elements of an unsteady track on the open block's ``f_track``/``v_chamber``.

    The open block carries the plug-flow mass M_e; the element adds A_c^2 Z - i omega M_e
    (N s/m) at every harmonic, so the linear part holds the exact impedance.

    Parameters
    ----------
    mount : HydraulicMount
        The mount; none for ``track_flow="quasi_steady"``.
    name : str, optional
        The mount block's name in an interconnection (signals ``f_track_<name>``, ...).

    Returns
    -------
    list of FrequencyElement
    """
    if _check_mount(mount).track_flow != "unsteady":
        return []
    sfx = "" if name is None else f"_{name}"
    return [FrequencyElement(f"f_track{sfx}", f"v_chamber{sfx}", partial(_excess_gain, mount))]


def fit_force(asm, mount: HydraulicMount, v_chamber):
    """The rational fit's force on the fluid, with its four states, in a block being assembled.

    Each state w_j (m, the chamber displacement filtered at q_j nu / a^2) obeys
    w_j' = v_c - (q_j / tau) w_j, and the fluid feels the track force beyond the plug-flow
    mass A_c^2 R_0 [(1 + sum c_j) v_c - sum c_j (q_j / tau) w_j] (N), tau = a^2 / nu.

    Parameters
    ----------
    asm : block_matrices._Assembler
        The block's assembler (``add_state``, rows of linear forms).
    mount : HydraulicMount
        The mount.
    v_chamber : Form
        The chamber velocity v_c (m/s) as a linear form of the states.

    Returns
    -------
    Form
        The force, N.
    """
    r0, tau = _scales(mount)
    gain = mount.chamber_area**2 * r0  # N s/m
    force = v_chamber * (gain * (1 + sum(FIT_RESIDUES)))
    for j, (c, q) in enumerate(zip(FIT_RESIDUES, FIT_POLES, strict=True)):
        w = asm.add_state(f"x_track_fit{j}")
        asm.rows_a[-1] = v_chamber - w * (q / tau)
        force = force - w * (gain * c * q / tau)
    return force
