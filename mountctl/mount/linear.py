"""Exact linear frequency response of the mounts (hysteretic rubber K (1 + i eta)).

The frequency domain is where the rubber's complex stiffness is exact; these functions use it
directly rather than a causal approximation. For the hydraulic mount with the base fixed and a
linear track damping c_t (chamber coordinates):

.. math::

    K^*(\\omega) = K_m^* + K_b^* \\frac{Z_f}{K_b^* + Z_f},\\qquad
    Z_f = -\\omega^2 M_e + i\\omega c_t,\\qquad
    \\frac{X_c}{X} = \\frac{K_b^*}{K_b^* + Z_f}

so that K*(0) = K_m^* and K*(omega -> infinity) = K_m^* + K_b^*. With
``track_flow="unsteady"`` the plug flow's -omega^2 M_e is the exact Womersley impedance
Z_f = i omega A_c^2 Z(omega) (:func:`mountctl.mount.track_flow.chamber_impedance`; with a
causal rubber its rational fit, as in the blocks), and c_t the track damping beyond it (zero in
the small-amplitude limit, where Z carries the laminar loss).
"""

from __future__ import annotations

import math

import numpy as np

from .._validate import frequency_grid, positive
from .laws import cage_small_signal_stiffness, track_damping
from .params import HydraulicMount, RubberMount
from .results import DynamicStiffnessResult, TransmissibilityResult, check_stiffness
from .rubber import check_rubber, rubber_stiffness
from .track_flow import chamber_impedance
from .two_port import MountNumbers, two_port

__all__ = [
    "DynamicStiffnessResult",
    "TransmissibilityResult",
    "linear_dynamic_stiffness",
    "linear_two_port_omega",
    "transmissibility",
]


def linear_two_port_omega(
    mount,
    omega,
    *,
    track="small_amplitude",
    rubber: str = "hysteretic",
    reference_frequency: float = 10.0,
):
    """Exact linear responses of a mount with the base fixed, per unit top displacement.

    With a decoupler (plate mass m_d, lever lambda = A_d / A_c, membrane k_d plus the cage's
    small-signal stiffness, damping c_d) the bulge force is

    .. math::

        \\frac{X_c}{X} = \\frac{K_b^*}{K_b^* + Z_f (1 + \\lambda^2 K_b^* / Z_d)},\\quad
        Z_d = k_d + k_c - \\omega^2 m_d + i\\omega c_d

    the bulge force F_b = Z_f X_c, K* = K_m^* + F_b / X and P = -F_b / A_c.

    Parameters
    ----------
    mount : RubberMount or HydraulicMount
        The mount's parameters.
    omega : array_like
        Angular frequencies, rad/s.
    track : str or float
        A linear track damping, see :func:`mountctl.mount.laws.track_damping` (ignored for a
        rubber mount).
    rubber : {"hysteretic", "prony", "viscous", "elastic"}
        Rubber model (:mod:`mountctl.mount.rubber`); the default ``"hysteretic"``
        K (1 + i eta) is exact in the frequency domain and not causal.
    reference_frequency : float
        Hz, where a causal rubber model equals K (1 + i eta).

    Returns
    -------
    stiffness, chamber_gain, pressure_gain : ndarray, complex
        K* = F_base/X (N/m), X_c/X, P/X (Pa/m), shaped as ``omega``.
    """
    check_rubber(rubber, hysteretic=True)
    omega = np.asarray(omega, dtype=float)

    def model(k, eta, w):
        return rubber_stiffness(k, eta, w, rubber, reference_frequency)

    if isinstance(mount, RubberMount):
        km = model(mount.k_rubber, mount.eta_rubber, omega)
        zero = np.zeros_like(km)
        return km, zero, zero
    c = track_damping(mount, track)
    dec = mount.decoupler
    with np.errstate(over="ignore"):
        inertia = omega**2 * max(mount.equivalent_fluid_mass, dec.mass if dec else 0.0)
    _check_finite(
        inertia + mount.k_rubber + mount.k_bulge, omega, "the frequency is too high: omega^2 "
        "times the fluid's mass overflows floating point"
    )  # fmt: skip
    # the unsteady track's exact impedance with the exact rubber; a causal rubber gives the
    # blocks' K* (its rational fit)
    fluid = (
        chamber_impedance(mount, omega, fit=rubber != "hysteretic")
        if mount.track_flow == "unsteady"
        else None
    )
    numbers = MountNumbers.of(mount, None if dec is None else cage_small_signal_stiffness(dec))
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        res = two_port(numbers, omega, rubber=model, fluid=fluid, track_damping=c, cage=True)
    stiffness = res.f_base["x_top"]
    _check_finite(stiffness, omega, "an undamped fluid resonance (no rubber or track loss)")
    return stiffness, res.x_chamber["x_top"], res.p_chamber["x_top"]


def _check_finite(values, omega, why):
    bad = ~np.isfinite(values)
    if np.any(bad):
        w = float(np.asarray(omega).ravel()[np.flatnonzero(np.asarray(bad).ravel())[0]])
        raise ValueError(f"the linear response is unbounded at {w / (2 * math.pi):g} Hz: {why}")


def linear_dynamic_stiffness(
    mount,
    freq,
    *,
    track="small_amplitude",
    rubber: str = "hysteretic",
    reference_frequency: float = 10.0,
) -> DynamicStiffnessResult:
    """Linear dynamic stiffness K* = F_base / X_top of a mount, base fixed.

    Parameters
    ----------
    mount : RubberMount or HydraulicMount
        The mount's parameters (SI units).
    freq : array_like
        Frequencies, Hz.
    track : str or float
        Linear track damping (default: the small-amplitude limit of the loss law).
    rubber : {"hysteretic", "prony", "viscous", "elastic"}
        Rubber model; the default hysteretic K (1 + i eta) is exact here and not causal (a
        causal name gives the K* of :func:`mountctl.mount.stiffness_tf` with that model).
    reference_frequency : float
        Hz, where a causal rubber model equals K (1 + i eta).

    Returns
    -------
    DynamicStiffnessResult
    """
    f = frequency_grid(freq)
    k, g, p = linear_two_port_omega(
        mount, 2 * math.pi * f, track=track, rubber=rubber, reference_frequency=reference_frequency
    )
    res = DynamicStiffnessResult(
        mount=mount,
        freq=f,
        amplitude=np.zeros(1),
        stiffness=k[None, :],
        chamber_gain=g[None, :],
        pressure_gain=p[None, :],
        track=track,
        rubber=rubber,
    )
    return check_stiffness(res, "dynamic_stiffness")


def transmissibility(
    mount,
    mass: float,
    freq,
    *,
    track="small_amplitude",
    rubber: str = "hysteretic",
    reference_frequency: float = 10.0,
):
    """Transmissibility T = K* / (K* - omega^2 m) of a mass ``mass`` (kg) on a mount.

    Equal to the displacement transmissibility for base excitation and to the force
    transmissibility (force on a fixed base over force on the mass). Uses the complex
    stiffness of :func:`linear_two_port_omega`.

    Parameters
    ----------
    mount : RubberMount or HydraulicMount
        The mount's parameters.
    mass : float
        The mass on the mount, kg (> 0).
    freq : array_like
        Frequencies, Hz.
    track : str or float
        Linear track damping (default: the small-amplitude limit of the loss law).
    rubber : {"hysteretic", "prony", "viscous", "elastic"}
        Rubber model; the default hysteretic K (1 + i eta) is exact here and not causal (a
        causal name gives the T of :func:`mountctl.mount.transmissibility_tf`).
    reference_frequency : float
        Hz, where a causal rubber model equals K (1 + i eta).

    Returns
    -------
    TransmissibilityResult

    Examples
    --------
    >>> from mountctl.mount.presets import yim2002_rubber_mount
    >>> t = transmissibility(yim2002_rubber_mount(), 75.0, [0.0])
    >>> round(float(abs(t.complex[0])), 6)  # a static load passes unchanged
    1.0
    """
    m = positive("mass", mass)
    f = frequency_grid(freq)
    if isinstance(mount, HydraulicMount):
        track_damping(mount, track)  # validates the option
    elif not isinstance(mount, RubberMount):
        raise ValueError(f"mount must be a RubberMount or HydraulicMount, got {mount!r}")
    w = 2 * math.pi * f
    k, _, _ = linear_two_port_omega(
        mount, w, track=track, rubber=rubber, reference_frequency=reference_frequency
    )
    with np.errstate(divide="ignore", invalid="ignore"):
        t = k / (k - w**2 * m)
    _check_finite(t, w, f"an undamped resonance of the {m:g} kg mass on the mount")
    return TransmissibilityResult(
        mount=mount, mass=m, freq=f, transmissibility=t, track=track, rubber=rubber
    )
