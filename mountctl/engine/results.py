"""The result of the engine on its mount against engine speed (paper Figs. 5-6)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .._results import _friction, _Result, harmonics_text, orbit_summary, span
from ..mount.params import HydraulicMount, RubberMount
from ..mount.results import (
    ValidityNumbers,
    cavitating,
    limit_columns,
    max_multiplier,
    model_limits,
    stability_columns,
    stable_points,
)
from ..nonlinear.floquet import classify
from ..nonlinear.harmonic_balance import HBOptions
from .params import Engine
from .plots import engine_response_plot

__all__ = ["EngineResponseResult"]


@dataclass(frozen=True, repr=False)
class EngineResponseResult(_Result):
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
        Minimum absolute chamber pressure over the cycle, Pa (under ``cavitation="model"``
        after the vapour-pressure floor, >= p_v).
    options : HBOptions
        The harmonic-balance options of the solve.
    min_linear_pressure : ndarray or None
        Under ``cavitation="model"``: the minimum over the cycle of the linear chamber law's
        absolute pressure, Pa; ``None`` otherwise.
    floquet_multipliers : ndarray, complex (n_rpm, n_x), or None
        Floquet multipliers of each periodic orbit, largest modulus first
        (:mod:`mountctl.nonlinear.floquet`, on the causal block: an unsteady track through its
        rational fit, as the mount's own), or None when not computed.
    point_harmonics : ndarray of int (n_rpm,) or None
        The H each speed was balanced with (``harmonics="auto"``: its own; the harmonics of
        a speed balanced with fewer than ``harmonics`` are zero beyond its H).
    truncation : ndarray (n_rpm,) or None
        ``harmonics="auto"``: the relative change of the first-harmonic engine displacement
        from H - 2 to each speed's H, the estimate of its truncation error; None otherwise.
    chamber_velocity : ndarray, complex (n_rpm,) or None
        First harmonic of the chamber velocity v_c (m/s, chamber coordinates: the track's
        channel input) for a hydraulic mount; the validity numbers (:attr:`reynolds`,
        :attr:`stroke_ratio`, :attr:`stokes_reynolds`, :attr:`quasi_steady_error`,
        :attr:`validity`) are computed from it as those of
        :class:`~mountctl.mount.DynamicStiffnessResult` are from its chamber gain.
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
    min_linear_pressure: np.ndarray | None = None
    floquet_multipliers: np.ndarray | None = None
    point_harmonics: np.ndarray | None = None
    truncation: np.ndarray | None = None
    chamber_velocity: np.ndarray | None = None

    @property
    def harmonic_tail(self) -> np.ndarray:
        """|F_H| / |F_1|: the last balanced harmonic (each speed's own H) of the transmitted
        force against the first, per speed, an estimate of the harmonic truncation (zero at
        H = 1)."""
        f = self.force_harmonics
        if f.shape[-1] < 3:
            return np.zeros(self.rpm.shape)
        h = np.full(self.rpm.shape, f.shape[-1] - 1)
        if self.point_harmonics is not None:
            h = np.asarray(self.point_harmonics)
        tail = np.abs(np.take_along_axis(f, h[:, None], axis=1)[:, 0]) / np.abs(f[:, 1])
        return np.where(h >= 2, tail, 0.0)

    @property
    def max_multiplier(self) -> np.ndarray:
        """Largest Floquet multiplier modulus per speed; NaN on a rubber mount (a linear
        response: no nonlinear channel, no multiplier) and where not computed."""
        return max_multiplier(self.floquet_multipliers, self.rpm.shape)

    @property
    def stable(self) -> np.ndarray:
        """Where the periodic orbit is stable (every multiplier inside the unit circle); True
        on a rubber mount, whose linear response has no orbit to be unstable (its
        :attr:`max_multiplier` is NaN), and where not computed."""
        return stable_points(self.floquet_multipliers, self.rpm.shape)

    @property
    def instability(self) -> np.ndarray:
        """``""``, ``"fold"``, ``"period doubling"`` or ``"Neimark-Sacker"`` per speed."""
        mu = self.floquet_multipliers
        return np.full(self.rpm.shape, "") if mu is None else classify(mu)

    friction = property(_friction, doc="The track friction law (None for a rubber mount).")

    @property
    def frequency(self) -> np.ndarray:
        """Excitation (second-order) frequency, Hz."""
        return 2 * self.rpm / 60.0

    @property
    def cavitation(self) -> np.ndarray:
        """Where the chamber cavitates (see ``mountctl.mount.results.cavitating``)."""
        return cavitating(self, self.rpm.shape)

    @property
    def omega(self) -> np.ndarray:
        """Excitation (second-order) angular frequency, rad/s."""
        return 2 * np.pi * self.frequency

    def _numbers(self, name: str, dtype=float) -> np.ndarray:
        """One of the mount's :class:`~mountctl.mount.results.ValidityNumbers` per speed
        (zero, or False, for a rubber mount)."""
        if not isinstance(self.mount, HydraulicMount):
            return np.zeros(self.rpm.shape, dtype=dtype)
        v_c = np.zeros(self.rpm.shape) if self.chamber_velocity is None else self.chamber_velocity
        numbers = ValidityNumbers(
            self.mount, self.frequency, v_c, self.displacement, self.transmitted_force
        )
        return getattr(numbers, name)

    @property
    def reynolds(self) -> np.ndarray:
        """Track Reynolds number at the first-harmonic velocity amplitude (0 for a rubber
        mount)."""
        return self._numbers("reynolds")

    @property
    def stroke_ratio(self) -> np.ndarray:
        """Peak-to-peak fluid stroke in the track over its length, 2 (A_c/A_t) |x_c| / L_t,
        of the first harmonic."""
        return self._numbers("stroke_ratio")

    @property
    def stokes_reynolds(self) -> np.ndarray:
        """Stokes-layer Reynolds number of the first harmonic
        (:func:`~mountctl.mount.track_flow.stokes_reynolds_number`)."""
        return self._numbers("stokes_reynolds")

    @property
    def laminar_breakdown(self) -> np.ndarray:
        """Where an unsteady track's laminar solution is doubtful
        (:func:`~mountctl.mount.track_flow.laminar_breakdown`); all False otherwise."""
        return self._numbers("laminar_breakdown", bool)

    @property
    def quasi_steady_error(self) -> np.ndarray:
        """First-order relative change of the mount's force that the track's oscillating
        laminar (Womersley) impedance would bring, |x_c|^2 |Delta Z_f| / (|X| |F|), X the
        engine displacement and F the transmitted force of the first harmonic (as
        :attr:`mountctl.mount.DynamicStiffnessResult.quasi_steady_error` with K* = F / X);
        zero for a rubber mount and for ``track_flow="unsteady"``."""
        return self._numbers("quasi_steady_error")

    @property
    def validity(self) -> dict:
        """Where the response passes a limit of the model in use, one mask per kind
        (:func:`mountctl.mount.results.model_limits`; each kind warns once per call of
        :func:`~mountctl.engine.on_mount.engine_response`, naming the speeds)."""
        return model_limits(self)

    _plotter = staticmethod(engine_response_plot)

    def _summary(self):
        cav = [] if self.min_pressure is None else [f"cavitating points {self.cavitation.sum()}"]
        cav += orbit_summary(self)
        return [
            f"{type(self.mount).__name__}, engine {self.engine.mass:g} kg, "
            f"{harmonics_text(self)}, force_model={self.force_model!r}",
            f"rpm: {span(self.rpm, 'rpm')}; displacement: {span(self.displacement, 'mm', 1e3)}; "
            f"force: {span(self.transmitted_force, 'N')}",
            *cav,
        ]

    def _columns(self):
        """``rpm, freq_hz`` (the excitation), ``displacement_mm, force_n`` (first-harmonic
        amplitudes), ``chamber_pressure_kpa``, the chamber's and model limits' columns
        (:func:`~mountctl.mount.results.limit_columns`) and, where computed, ``stable`` (0/1),
        ``max_multiplier``, ``harmonics`` (each speed's H) and ``truncation``
        (:func:`~mountctl.mount.results.stability_columns`)."""
        cols = {
            "rpm": self.rpm,
            "freq_hz": self.frequency,
            "displacement_mm": 1e3 * self.displacement,
            "force_n": self.transmitted_force,
            "chamber_pressure_kpa": 1e-3 * self.chamber_pressure,
        }
        return cols | limit_columns(self) | stability_columns(self)
