"""Result objects of the single-mount computations: small, frozen, carrying their provenance.

Each result holds the parameters it was computed from and the options of the solve (the
number of harmonics, the :class:`~mountctl.nonlinear.harmonic_balance.HBOptions`, the method),
so a figure or a table made from it can say what it shows.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..nonlinear.harmonic_balance import HBOptions
from .params import Engine, HydraulicMount, RubberMount

__all__ = ["DynamicStiffnessResult", "EngineResponseResult", "TransmissibilityResult"]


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
    options : HBOptions or None
        The harmonic-balance options of an amplitude-dependent result (None when linear).
    track : str or float
        The linear track damping of a linear result (a method of
        :func:`~mountctl.mount.laws.track_damping` or N s/m); ``"nonlinear"`` when the loss
        law itself was balanced.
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
    options: HBOptions | None = None
    track: str | float = "small_amplitude"

    @property
    def friction(self):
        """The track friction law the result was computed with (None for a rubber mount)."""
        return getattr(self.mount, "friction", None)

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


@dataclass(frozen=True)
class TransmissibilityResult:
    """Transmissibility of a mass on a mount: T = X_mass / X_base = F_base / F_applied.

    Attributes
    ----------
    mount : RubberMount or HydraulicMount
        The mount.
    mass : float
        The mass on it, kg.
    freq : ndarray
        Hz.
    transmissibility : ndarray, complex
        T, dimensionless.
    track : str or float
        The linear track damping used (method name or N s/m).
    """

    mount: RubberMount | HydraulicMount
    mass: float
    freq: np.ndarray
    transmissibility: np.ndarray
    track: str | float = "small_amplitude"

    @property
    def magnitude(self) -> np.ndarray:
        """|T|."""
        return np.abs(self.transmissibility)

    @property
    def phase(self) -> np.ndarray:
        """arg T, degrees."""
        return np.degrees(np.angle(self.transmissibility))


@dataclass(frozen=True)
class EngineResponseResult:
    """Engine on the mount against engine speed (paper Figs. 5-6).

    Attributes
    ----------
    mount : RubberMount or HydraulicMount
        The mount the engine sits on.
    engine : Engine
        The engine and its crank train.
    rpm : ndarray
        Crankshaft speed, rev/min; the excitation is at 2 x rpm / 60 Hz.
    harmonics : int
        Harmonics of the excitation frequency balanced (1: the paper's one-term method).
    force_model : str
        ``"paper"`` (eq. 9's second order) or ``"exact"`` (the crank-slider series).
    displacement : ndarray
        First-harmonic amplitude of the engine displacement, m.
    transmitted_force : ndarray
        First-harmonic amplitude of the force on the base, N (the paper's
        (K_m + K_b) x_en - K_b x_c).
    displacement_harmonics, force_harmonics : ndarray, complex, (n_rpm, H + 1)
        Phasors of all balanced harmonics k = 0..H of the excitation frequency (m, N).
    excitation : ndarray, complex, (n_rpm, H + 1)
        Phasors of the shaking force applied to the engine, N.
    chamber_pressure : ndarray
        First-harmonic chamber pressure amplitude, Pa (zero for a rubber mount).
    min_pressure : ndarray or None
        Minimum absolute chamber pressure over the cycle, Pa.
    options : HBOptions
        The harmonic-balance options of the solve.
    """

    mount: RubberMount | HydraulicMount
    engine: Engine
    rpm: np.ndarray
    harmonics: int
    force_model: str
    displacement: np.ndarray
    transmitted_force: np.ndarray
    displacement_harmonics: np.ndarray
    force_harmonics: np.ndarray
    excitation: np.ndarray
    chamber_pressure: np.ndarray
    min_pressure: np.ndarray | None
    options: HBOptions = field(default_factory=HBOptions)

    @property
    def friction(self):
        """The track friction law the result was computed with (None for a rubber mount)."""
        return getattr(self.mount, "friction", None)

    @property
    def frequency(self) -> np.ndarray:
        """Excitation (second-order) frequency, Hz."""
        return 2 * self.rpm / 60.0

    @property
    def cavitation(self) -> np.ndarray:
        """True where the minimum absolute chamber pressure is below the vapour pressure."""
        if self.min_pressure is None:
            return np.zeros(self.rpm.shape, bool)
        return self.min_pressure < self.mount.vapour_pressure
