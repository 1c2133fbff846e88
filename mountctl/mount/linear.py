"""Exact linear frequency response of the mounts (hysteretic rubber K (1 + i eta)).

The frequency domain is where the rubber's complex stiffness is exact; these functions use it
directly rather than a causal approximation. For the hydraulic mount with the base fixed and a
linear track damping c_t (chamber coordinates):

.. math::

    K^*(\\omega) = K_m^* + K_b^* \\frac{Z_f}{K_b^* + Z_f},\\qquad
    Z_f = -\\omega^2 M_e + i\\omega c_t,\\qquad
    \\frac{X_c}{X} = \\frac{K_b^*}{K_b^* + Z_f}

so that K*(0) = K_m^* and K*(omega -> infinity) = K_m^* + K_b^*.
"""

from __future__ import annotations

import math

import numpy as np

from .._validate import frequency_grid, positive
from .channels import mount_plant, nonlinear_channels
from .laws import track_damping
from .params import HydraulicMount, RubberMount
from .results import DynamicStiffnessResult, TransmissibilityResult
from .rubber import hysteretic_stiffness

__all__ = [
    "DynamicStiffnessResult",
    "TransmissibilityResult",
    "linear_dynamic_stiffness",
    "linear_two_port",
    "transmissibility",
]


def linear_two_port(mount, omega, *, track="small_amplitude"):
    """Exact linear responses of a mount with the base fixed, per unit top displacement.

    Parameters
    ----------
    mount : RubberMount or HydraulicMount
        The mount's parameters.
    omega : array_like
        Angular frequencies, rad/s.
    track : str or float
        A linear track damping, see :func:`mountctl.mount.laws.track_damping` (ignored for a
        rubber mount).

    Returns
    -------
    stiffness, chamber_gain, pressure_gain : ndarray, complex
        K* = F_base/X (N/m), X_c/X, P/X (Pa/m), shaped as ``omega``.
    """
    omega = np.asarray(omega, dtype=float)
    km = hysteretic_stiffness(mount.k_rubber, mount.eta_rubber, omega)
    if isinstance(mount, RubberMount):
        zero = np.zeros_like(km)
        return km, zero, zero
    if mount.decoupler is not None:
        return _decoupler_two_port(mount, omega, track)
    c = track_damping(mount, track)
    kb = hysteretic_stiffness(mount.k_bulge, mount.eta_bulge, omega)
    zf = -(omega**2) * mount.equivalent_fluid_mass + 1j * omega * c
    with np.errstate(divide="ignore", invalid="ignore"):
        gain = kb / (kb + zf)
        stiffness = km + kb * (1 - gain)
        pressure = -kb * (1 - gain) / mount.chamber_area
    _check_finite(stiffness, omega, "an undamped fluid resonance (no rubber or track loss)")
    return stiffness, gain, pressure


def _check_finite(values, omega, why):
    bad = ~np.isfinite(values)
    if np.any(bad):
        w = float(np.asarray(omega).ravel()[np.flatnonzero(np.asarray(bad).ravel())[0]])
        raise ValueError(f"the linear response is unbounded at {w / (2 * math.pi):g} Hz: {why}")


def _decoupler_two_port(mount, omega, track):
    """Linear two-port of a mount with a decoupler: the open block's exact gains (hysteretic
    rubber, see :class:`mountctl.lure.LurePlant`) closed with the small-signal laws: the
    track's linear damping and the plate on its membrane plus the cage's centre stiffness."""
    plant = mount_plant(mount)
    gains = np.array([c.small_signal_gain for c in nonlinear_channels(mount)])
    gains[0] = track_damping(mount, track)
    w = np.abs(omega.ravel())
    g_yw, g_yu, g_zw, g_zu = plant.gains(np.where(w == 0, 1e-9, w))  # DC: limit from above
    eye = np.eye(gains.size)
    y = np.linalg.solve(eye - g_yu * gains[None, None, :], g_yw[..., None])[..., 0]
    z = g_zw + np.einsum("nzc,nc->nz", g_zu, gains * y)
    shape = omega.shape
    # outputs of mount_plant: f_base, p_chamber, x_chamber (per unit x_top)
    return z[:, 0].reshape(shape), z[:, 2].reshape(shape), z[:, 1].reshape(shape)


def linear_dynamic_stiffness(mount, freq, *, track="small_amplitude") -> DynamicStiffnessResult:
    """Linear dynamic stiffness K* = F_base / X_top of a mount, exact hysteretic rubber.

    Parameters
    ----------
    mount : RubberMount or HydraulicMount
    freq : array_like
        Frequencies, Hz.
    track : str or float
        Linear track damping (default: the small-amplitude limit of the loss law).
    """
    f = frequency_grid(freq)
    k, g, p = linear_two_port(mount, 2 * math.pi * f, track=track)
    return DynamicStiffnessResult(
        mount=mount,
        freq=f,
        amplitude=np.zeros(1),
        stiffness=k[None, :],
        chamber_gain=g[None, :],
        pressure_gain=p[None, :],
        track=track,
    )


def transmissibility(mount, mass: float, freq, *, track="small_amplitude"):
    """Transmissibility T = K* / (K* - omega^2 m) of a mass ``mass`` (kg) on a mount.

    Equal to the displacement transmissibility for base excitation and to the force
    transmissibility (force on a fixed base over force on the mass). Uses the exact complex
    stiffness of :func:`linear_two_port`.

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

    Returns
    -------
    TransmissibilityResult

    Examples
    --------
    >>> from mountctl.mount.presets import yim2002_rubber_mount
    >>> t = transmissibility(yim2002_rubber_mount(), 75.0, [0.0])
    >>> round(float(abs(t.transmissibility[0])), 6)  # a static load passes unchanged
    1.0
    """
    m = positive("mass", mass)
    f = frequency_grid(freq)
    if isinstance(mount, HydraulicMount):
        track_damping(mount, track)  # validates the option
    elif not isinstance(mount, RubberMount):
        raise ValueError(f"mount must be a RubberMount or HydraulicMount, got {mount!r}")
    w = 2 * math.pi * f
    k, _, _ = linear_two_port(mount, w, track=track)
    with np.errstate(divide="ignore", invalid="ignore"):
        t = k / (k - w**2 * m)
    _check_finite(t, w, f"an undamped resonance of the {m:g} kg mass on the mount")
    return TransmissibilityResult(mount=mount, mass=m, freq=f, transmissibility=t, track=track)
