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
from dataclasses import dataclass

import numpy as np

from ._validate import frequency_grid, positive
from .params import HydraulicMount, RubberMount
from .rubber import hysteretic_stiffness
from .track import track_damping

__all__ = [
    "DynamicStiffnessResult",
    "TransmissibilityResult",
    "linear_dynamic_stiffness",
    "linear_two_port",
    "transmissibility",
]


@dataclass(frozen=True)
class DynamicStiffnessResult:
    """Dynamic stiffness of a mount, first harmonic, for each amplitude and frequency.

    Attributes
    ----------
    mount : RubberMount or HydraulicMount
    freq : ndarray (n_freq,)
        Hz.
    amplitude : ndarray (n_amplitude,)
        Input displacement amplitudes X, m. A linear result (``amplitude=None`` in
        :func:`mountctl.dynamic_stiffness`) holds ``[0.0]``, the small-amplitude limit; its
        ``chamber_pressure`` and ``reynolds`` are then zero (per-unit values are in
        ``pressure_gain`` and ``chamber_gain``).
    stiffness : ndarray (n_amplitude, n_freq), complex
        First harmonic of the force on the base over X, N/m (phasors e^{+i omega t}).
    chamber_gain : ndarray (n_amplitude, n_freq), complex
        First-harmonic chamber displacement over X (zero for a rubber mount).
    pressure_gain : ndarray (n_amplitude, n_freq), complex
        First-harmonic chamber gauge pressure over X, Pa/m.
    harmonics : int
        Number of harmonics balanced (1: the paper's one-term method; linear results say 1).
    method : str
        ``"linear"``, ``"equivalent damping"`` or ``"harmonic balance"``.
    force_harmonics : ndarray (n_amplitude, n_freq, harmonics + 1), complex, or None
        Harmonics k = 0..H of the force on the base, N (``F_k`` with f = Re sum F_k e^{ik wt});
        None for a linear result.
    min_pressure : ndarray (n_amplitude, n_freq) or None
        Minimum absolute chamber pressure over the cycle, Pa.
    """

    mount: RubberMount | HydraulicMount
    freq: np.ndarray
    amplitude: np.ndarray
    stiffness: np.ndarray
    chamber_gain: np.ndarray
    pressure_gain: np.ndarray
    harmonics: int = 1
    method: str = "linear"
    force_harmonics: np.ndarray | None = None
    min_pressure: np.ndarray | None = None

    @property
    def omega(self) -> np.ndarray:
        """Angular frequency, rad/s."""
        return 2 * math.pi * self.freq

    @property
    def magnitude(self) -> np.ndarray:
        """|K*|, N/m."""
        return np.abs(self.stiffness)

    @property
    def loss_angle(self) -> np.ndarray:
        """Loss angle arg K*, degrees (positive for a dissipative mount)."""
        return np.degrees(np.angle(self.stiffness))

    @property
    def loss_factor(self) -> np.ndarray:
        """Im K* / Re K* (the paper's dynamic loss factor, Fig. 8)."""
        return self.stiffness.imag / self.stiffness.real

    @property
    def chamber_pressure(self) -> np.ndarray:
        """First-harmonic chamber gauge pressure amplitude, Pa."""
        return np.abs(self.pressure_gain) * self.amplitude[:, None]

    @property
    def reynolds(self) -> np.ndarray:
        """Track Reynolds number at the first-harmonic velocity amplitude."""
        if not isinstance(self.mount, HydraulicMount):
            return np.zeros_like(self.magnitude)
        u = (
            self.mount.area_ratio
            * self.omega
            * np.abs(self.chamber_gain)
            * self.amplitude[:, None]
        )
        return self.mount.reynolds_number(u)

    @property
    def cavitation(self) -> np.ndarray:
        """True where the minimum absolute chamber pressure falls below the vapour pressure."""
        if self.min_pressure is None or not isinstance(self.mount, HydraulicMount):
            return np.zeros(self.stiffness.shape, dtype=bool)
        return self.min_pressure < self.mount.vapour_pressure


def linear_two_port(mount, omega, *, track="small_amplitude"):
    """Exact linear responses of a mount with the base fixed, per unit top displacement.

    Returns ``(stiffness, chamber_gain, pressure_gain)`` at angular frequencies ``omega``
    (rad/s): K* = F_base/X (N/m), X_c/X, P/X (Pa/m). ``track`` is a linear track damping, see
    :func:`mountctl.track.track_damping` (ignored for a rubber mount).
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
    from .channels import nonlinear_channels
    from .harmonic_balance import mount_plant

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
    )


@dataclass(frozen=True)
class TransmissibilityResult:
    """Transmissibility of a mass on a mount: T = X_mass / X_base = F_base / F_applied.

    Attributes
    ----------
    freq : ndarray
        Hz.
    mass : float
        kg.
    transmissibility : ndarray, complex
    """

    mount: RubberMount | HydraulicMount
    mass: float
    freq: np.ndarray
    transmissibility: np.ndarray

    @property
    def magnitude(self) -> np.ndarray:
        """|T|."""
        return np.abs(self.transmissibility)

    @property
    def phase(self) -> np.ndarray:
        """arg T, degrees."""
        return np.degrees(np.angle(self.transmissibility))


def transmissibility(mount, mass: float, freq, *, track="small_amplitude"):
    """Transmissibility T = K* / (K* - omega^2 m) of a mass ``mass`` (kg) on a mount.

    Equal to the displacement transmissibility for base excitation and to the force
    transmissibility (force on a fixed base over force on the mass). Uses the exact complex
    stiffness of :func:`linear_two_port`.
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
    return TransmissibilityResult(mount=mount, mass=m, freq=f, transmissibility=t)
