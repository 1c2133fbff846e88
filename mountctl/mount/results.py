"""Result objects of the single-mount computations: small, frozen, carrying their provenance
(parameters, harmonics, :class:`~mountctl.nonlinear.harmonic_balance.HBOptions`, method), each
with ``.plot()``, ``.to_csv()``, a one-screen repr and, in frequency, ``.to_frd()``."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .._results import _friction, _Result, frd, harmonics_text, orbit_summary, span, write_csv
from ..errors import ConvergenceError
from ..nonlinear.floquet import STABILITY_MARGIN, classify
from ..nonlinear.harmonic_balance import HBOptions
from .params import HydraulicMount, RubberMount
from .plots import dynamic_stiffness_plot, transmissibility_plot
from .track_flow import (
    laminar_breakdown,
    quasi_steady_error,
    stokes_reynolds_number,
    stroke_ratio,
    womersley_number,
)

__all__ = [
    "QUASI_STEADY_TOLERANCE",
    "RESOLUTION",
    "STROKE_LIMIT",
    "TRANSITION_REYNOLDS",
    "VALIDITY_KINDS",
    "DynamicStiffnessResult",
    "TransmissibilityResult",
    "ValidityNumbers",
    "check_stiffness",
    "limit_columns",
    "limit_names",
    "model_limits",
    "stability_columns",
    "write_csv",
]


def max_multiplier(mu, shape) -> np.ndarray:
    """Largest Floquet multiplier modulus per point, NaN where unknown.

    Parameters
    ----------
    mu : ndarray, complex (..., n_x), or None
        Floquet multipliers, largest modulus first.
    shape : tuple of int
        The shape of the answer when they are unknown.

    Returns
    -------
    ndarray (shape)
    """
    if mu is None:
        return np.full(shape, np.nan)
    return np.abs(mu[..., 0]) if mu.shape[-1] else np.zeros(mu.shape[:-1])


def stable_points(mu, shape) -> np.ndarray:
    """Where every Floquet multiplier lies inside the unit circle (True where unknown).

    Parameters
    ----------
    mu : ndarray, complex (..., n_x), or None
        Floquet multipliers.
    shape : tuple of int
        The shape of the answer when they are unknown.

    Returns
    -------
    ndarray of bool
    """
    top = max_multiplier(mu, shape)
    return ~(top > 1 + STABILITY_MARGIN)


QUASI_STEADY_TOLERANCE = 0.05
"""The quasi-steady track holds while the oscillating laminar (Womersley) impedance would move
K* by at most this fraction of |K*| (first-order estimate |(X_c/X)^2 Delta Z_f| / |K*|,
:func:`~mountctl.mount.track_flow.quasi_steady_excess`). Womersley's resistance alone is no
measure: on the Table 3 track it is twice the steady one from 10 Hz (Womersley number 8.8) and
four times at 50 Hz, where the chamber hardly moves and K* changes by 0.1 %."""
TRANSITION_REYNOLDS = 2300.0
"""Reynolds number of the laminar-turbulent transition in a duct."""
STROKE_LIMIT = 1.0
"""The largest peak-to-peak fluid stroke in the track, in track lengths, of a plug in the
track (:attr:`DynamicStiffnessResult.stroke_ratio`)."""
VALIDITY_KINDS = ("womersley", "transition", "stokes_layer", "stroke", "cavitation")
"""The keys of :attr:`DynamicStiffnessResult.validity`, one per limit (and warning class of
:data:`mountctl.warnings.VALIDITY_WARNINGS`)."""

RESOLUTION = 1e-6
"""Largest relative rounding error of K* a result may carry (see :func:`check_stiffness`)."""


def check_stiffness(result, where: str = "dynamic_stiffness"):
    """Refuse a dynamic stiffness that is not finite, not resolved or not dissipative.

    Three checks per point:

    * finite: K* and the chamber gain are finite numbers;
    * resolved in double precision: the bulge branch carries the force
      F_b = K_b^* (x_r - x_c), so its rounding error is about eps |K_b^*| (1 + |x_c / X|) per
      unit X; above :data:`RESOLUTION` |K*| the digits of K* are lost to cancellation (a bulge
      far stiffer than the rest of the mount);
    * dissipative: a passive mount (non-negative loss factors and loss laws) has
      Im K* >= 0 (the energy per cycle pi X^2 Im K* goes into the mount), to the resolution.

    Parameters
    ----------
    result : DynamicStiffnessResult
        The result to check.
    where : str
        The function that computed it, for the message.

    Returns
    -------
    DynamicStiffnessResult
        ``result`` itself.

    Raises
    ------
    ConvergenceError
        Naming the first point that fails and why.
    """
    k = result.stiffness
    mag = np.abs(k)
    err = np.zeros(k.shape)
    m = result.mount
    if isinstance(m, HydraulicMount):
        kb = m.k_bulge * math.hypot(1.0, m.eta_bulge)
        with np.errstate(invalid="ignore", over="ignore"):
            err = np.finfo(float).eps * kb * (1 + np.abs(result.chamber_gain))
    finite = np.isfinite(k) & np.isfinite(result.chamber_gain)
    problems = (
        (~finite, "K* is not finite"),
        (finite & ~(err <= RESOLUTION * mag),
         "K* is not resolved in double precision (the bulge stiffness's rounding error "
         "exceeds 1e-6 |K*|)"),
        (finite & ~(k.imag >= -np.maximum(1e-9 * mag, err)),
         "Im K* < 0: the passive mount would deliver energy"),
    )  # fmt: skip
    for bad, why in problems:
        if np.any(bad):
            ia, jf = np.argwhere(bad)[0]
            amp = result.amplitude[ia]
            point = f"{result.freq[jf]:g} Hz" + (f", X = {1e3 * amp:g} mm" if amp > 0 else "")
            raise ConvergenceError(
                f"{where}: no trustworthy answer at {point}: {why} (K* = {k[ia, jf]:.6g} N/m)"
            )
    return result


def cavitating(result, shape) -> np.ndarray:
    """Where a result's chamber cavitates, shape ``shape``.

    Under ``cavitation="flag"``: the minimum absolute chamber pressure falls below the vapour
    pressure p_v. Under ``"model"``: the floor acts, i.e. the linear chamber law's pressure
    goes below p_v + w during the cycle (``min_linear_pressure``), which is exactly where the
    floor's correction is non-zero somewhere on the cycle.

    Parameters
    ----------
    result : DynamicStiffnessResult, EngineResponseResult or ValidityNumbers
        The result (its mount, ``min_pressure`` and ``min_linear_pressure``).
    shape : tuple of int
        The shape of the answer when nothing is known (all False).

    Returns
    -------
    ndarray of bool
    """
    m = result.mount
    if not isinstance(m, HydraulicMount) or result.min_pressure is None:
        return np.zeros(shape, dtype=bool)
    if result.min_linear_pressure is not None:
        return result.min_linear_pressure < m.vapour_pressure + m.cavitation_smoothing
    return result.min_pressure < m.vapour_pressure


def model_limits(result) -> dict:
    """Where a result of a mount passes a limit of the model in use, one mask per kind.

    The one rule for every result that carries the validity numbers (``quasi_steady_error``,
    ``reynolds``, ``laminar_breakdown``, ``stroke_ratio``, ``cavitation`` and ``mount``): the
    dynamic stiffness, the engine on its mount and, through its :class:`ValidityNumbers`,
    each hydraulic mount of a powertrain.

    Parameters
    ----------
    result : DynamicStiffnessResult, EngineResponseResult or ValidityNumbers
        The result.

    Returns
    -------
    dict of str to ndarray of bool
        Keyed by :data:`VALIDITY_KINDS`, each of the shape of ``result.cavitation``.
    """
    cavitation = np.asarray(result.cavitation, dtype=bool)
    none = np.zeros(cavitation.shape, dtype=bool)
    m = result.mount
    if not isinstance(m, HydraulicMount):
        return dict.fromkeys(VALIDITY_KINDS, none)
    laminar = isinstance(m.friction, str) and m.friction == "laminar"
    return {
        "womersley": result.quasi_steady_error > QUASI_STEADY_TOLERANCE,
        "transition": (result.reynolds > TRANSITION_REYNOLDS) if laminar else none,
        "stokes_layer": result.laminar_breakdown,
        "stroke": result.stroke_ratio > STROKE_LIMIT,
        "cavitation": cavitation,
    }


def limit_names(validity) -> np.ndarray:
    """The kinds of model limit (cavitation aside, which has its own column) each point
    passes, joined by ``;`` (``"womersley;stroke"``, ``""`` where none): a CSV column.

    Parameters
    ----------
    validity : dict of str to ndarray of bool
        A result's ``.validity`` (:func:`model_limits`).

    Returns
    -------
    ndarray of str (object), the masks' shape
    """
    passed = {k: np.asarray(m, bool) for k, m in validity.items() if k != "cavitation"}
    shape = next(iter(passed.values())).shape
    out = np.empty(shape, dtype=object)
    for i in np.ndindex(shape):
        out[i] = ";".join(k for k, m in passed.items() if m[i])
    return out


def limit_columns(result, name: str | None = None) -> dict:
    """The CSV columns of a result's chamber pressure and model limits.

    ``min_pressure_kpa`` and ``cavitation`` (0/1) where the minimum pressure is known,
    ``min_linear_pressure_kpa`` under ``cavitation="model"`` and, for a hydraulic mount,
    ``model_limits`` (:func:`limit_names`); with ``name`` each column carries the mount's name
    before its unit (``min_pressure_front_kpa``, ``model_limits_front``).

    Parameters
    ----------
    result : DynamicStiffnessResult, EngineResponseResult or ValidityNumbers
        The result (its ``mount``, ``min_pressure``, ``min_linear_pressure``, ``cavitation``
        and ``validity``).
    name : str, optional
        The mount's name in a result of several mounts.

    Returns
    -------
    dict of str to ndarray
    """
    tag = "" if name is None else f"_{name}"
    cols = {}
    if result.min_pressure is not None:
        cols[f"min_pressure{tag}_kpa"] = 1e-3 * result.min_pressure
        cols[f"cavitation{tag}"] = result.cavitation
    if result.min_linear_pressure is not None:
        cols[f"min_linear_pressure{tag}_kpa"] = 1e-3 * result.min_linear_pressure
    if isinstance(result.mount, HydraulicMount):
        cols[f"model_limits{tag}"] = limit_names(result.validity)
    return cols


def stability_columns(result) -> dict:
    """The CSV columns of a result's orbit stability and harmonic truncation, where computed.

    ``stable`` (0/1) and ``max_multiplier`` (the largest Floquet multiplier modulus) where the
    result has its Floquet multipliers, ``harmonics`` (the H each point was balanced at) where
    it has ``point_harmonics`` and ``truncation`` (the relative change of the first harmonic
    from H - 2 to H) where that was measured (``harmonics="auto"``). A linear result has no
    periodic orbit to be unstable and no harmonics: none of the columns.

    Parameters
    ----------
    result : DynamicStiffnessResult, EngineResponseResult or OrderResponseResult
        The result (its ``floquet_multipliers``, ``stable``, ``max_multiplier`` and, when it
        has them, ``point_harmonics`` and ``truncation``).

    Returns
    -------
    dict of str to ndarray
    """
    cols = {}
    if result.floquet_multipliers is not None:
        cols["stable"] = result.stable
        cols["max_multiplier"] = result.max_multiplier
    per_point = getattr(result, "point_harmonics", None)
    if per_point is not None:
        cols["harmonics"] = np.asarray(per_point, dtype=int)
    truncation = getattr(result, "truncation", None)
    if truncation is not None:
        cols["truncation"] = truncation
    return cols


@dataclass(frozen=True, repr=False)
class ValidityNumbers:
    r"""The validity numbers of a hydraulic mount's first harmonic, from its chamber velocity.

    The numbers of :class:`DynamicStiffnessResult` (there from the chamber gain) for a mount
    inside a larger system, where its top moves with the system's response: the engine on its
    mount, each hydraulic mount of a powertrain. With v_c the first-harmonic chamber velocity
    (chamber coordinates, the track's channel input), U = (A_c / A_t) |v_c| the track velocity
    and |x_c| = |v_c| / omega:

    .. math::

        Re = \frac{\rho U D_h}{\mu},\qquad
        \frac{2 (A_c / A_t) |x_c|}{L_t},\qquad
        Re_\delta = \frac{U \delta}{\nu},\ \delta = \sqrt{2 \nu / \omega},\qquad
        \frac{|x_c|^2 |\Delta Z_f|}{|X| |F|}

    (Reynolds number, stroke ratio, Stokes-layer Reynolds number, quasi-steady error with
    K* = F / X, :func:`~mountctl.mount.track_flow.quasi_steady_error`). Every number is zero
    where omega = 0 (no motion at the mean).

    Attributes
    ----------
    mount : HydraulicMount
        The mount.
    freq : ndarray
        Frequency of the first harmonic, Hz (>= 0), broadcastable to ``chamber_velocity``.
    chamber_velocity : ndarray, complex
        First-harmonic chamber velocity v_c, m/s, per point.
    displacement : ndarray
        First-harmonic deflection X of the mount's top over its base along its axis, m
        (complex or its modulus), the shape of ``chamber_velocity``.
    force : ndarray
        First-harmonic force F the mount puts on its base along its axis, N (complex or its
        modulus).
    min_pressure : ndarray or None
        Minimum absolute chamber pressure over the cycle, Pa (after the vapour floor under
        ``cavitation="model"``).
    min_linear_pressure : ndarray or None
        Under ``cavitation="model"``: the minimum of the linear chamber law's absolute
        pressure, Pa; None otherwise.
    """

    mount: HydraulicMount
    freq: np.ndarray
    chamber_velocity: np.ndarray
    displacement: np.ndarray
    force: np.ndarray
    min_pressure: np.ndarray | None = None
    min_linear_pressure: np.ndarray | None = None

    def __post_init__(self):
        if not isinstance(self.mount, HydraulicMount):
            raise ValueError(f"mount must be a HydraulicMount, got {self.mount!r}")

    @property
    def _shape(self) -> tuple:
        return np.shape(self.chamber_velocity)

    @property
    def _freq(self) -> np.ndarray:
        return np.broadcast_to(np.asarray(self.freq, dtype=float), self._shape)

    @property
    def omega(self) -> np.ndarray:
        """Angular frequency of the first harmonic, rad/s, per point."""
        return 2 * math.pi * self._freq

    @property
    def chamber_displacement(self) -> np.ndarray:
        """First-harmonic chamber displacement amplitude |x_c| = |v_c| / omega, m (0 at 0 Hz)."""
        w = self.omega
        return np.where(w > 0, np.abs(self.chamber_velocity) / np.where(w > 0, w, 1.0), 0.0)

    @property
    def reynolds(self) -> np.ndarray:
        """Track Reynolds number of the first harmonic, rho U D_h / mu."""
        m = self.mount
        return m.reynolds_number(m.area_ratio * np.abs(self.chamber_velocity))

    @property
    def stroke_ratio(self) -> np.ndarray:
        """Peak-to-peak fluid stroke in the track over its length, 2 (A_c/A_t) |x_c| / L_t."""
        return stroke_ratio(self.mount, self.chamber_displacement)

    @property
    def stokes_reynolds(self) -> np.ndarray:
        """Stokes-layer Reynolds number U delta / nu of the first harmonic
        (:func:`~mountctl.mount.track_flow.stokes_reynolds_number`)."""
        f = self._freq
        safe = np.where(f > 0, f, 1.0)
        re = stokes_reynolds_number(self.mount, np.abs(self.chamber_velocity), safe)
        return np.where(f > 0, re, 0.0)

    @property
    def laminar_breakdown(self) -> np.ndarray:
        """Where an unsteady track's laminar solution is doubtful
        (:func:`~mountctl.mount.track_flow.laminar_breakdown`); all False for a quasi-steady
        track."""
        if self.mount.track_flow != "unsteady":
            return np.zeros(self._shape, dtype=bool)
        return laminar_breakdown(self)

    @property
    def quasi_steady_error(self) -> np.ndarray:
        """First-order relative change of the mount's force that the track's oscillating
        laminar (Womersley) impedance would bring, |x_c|^2 |Delta Z_f| / (|X| |F|)
        (:func:`~mountctl.mount.track_flow.quasi_steady_error` with K* = F / X); zero for
        ``track_flow="unsteady"`` and where X or F vanish."""
        if self.mount.track_flow != "quasi_steady":
            return np.zeros(self._shape)
        x, f = np.abs(self.displacement), np.abs(self.force)
        moving = (x > 0) & (f > 0)
        x_safe = np.where(moving, x, 1.0)
        gain = self.chamber_displacement / x_safe
        err = quasi_steady_error(self.mount, self.omega, gain, np.where(moving, f, 1.0) / x_safe)
        return np.where(moving, err, 0.0)

    @property
    def cavitation(self) -> np.ndarray:
        """Where the chamber cavitates (see ``mountctl.mount.results.cavitating``)."""
        return cavitating(self, self._shape)

    @property
    def validity(self) -> dict:
        """Where the mount passes a limit of its model, one mask per kind
        (:func:`model_limits`)."""
        return model_limits(self)


@dataclass(frozen=True, repr=False)
class DynamicStiffnessResult(_Result):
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
        Minimum absolute chamber pressure over the cycle, Pa; under ``cavitation="model"``
        the pressure after the vapour-pressure floor (>= p_v,
        :func:`~mountctl.mount.cavitation.min_floor_pressure`).
    options : HBOptions or None
        The harmonic-balance options of an amplitude-dependent result (None when linear).
    track : str or float
        The linear track damping of a linear result (a method of
        :func:`~mountctl.mount.laws.track_damping` or N s/m); ``"nonlinear"`` when the loss
        law itself was balanced.
    rubber : str
        The rubber model (:mod:`mountctl.mount.rubber`; ``"hysteretic"`` for the harmonic
        balance).
    min_linear_pressure : ndarray (n_amplitude, n_freq) or None
        Under ``cavitation="model"``: the minimum over the cycle of the linear chamber law's
        absolute pressure p_s + p_linear, Pa (below p_v where the floor holds the chamber);
        ``None`` otherwise.
    floquet_multipliers : ndarray, complex (n_amplitude, n_freq, n_x), or None
        Floquet multipliers of each periodic orbit of the harmonic balance, largest modulus
        first (:mod:`mountctl.nonlinear.floquet`); None for a linear result (a passive linear
        mount is stable) or when not computed.
    truncation : ndarray (n_amplitude, n_freq) or None
        The relative change |K*_H - K*_{H-2}| / |K*_H| of the first-harmonic stiffness from
        H - 2 to H harmonics where it was measured (``harmonics="auto"``); None otherwise
        (:attr:`harmonic_tail` is the estimate every harmonic-balance result has).
    point_harmonics : ndarray of int (n_amplitude, n_freq) or None
        The H each point was balanced at under ``harmonics="auto"`` (each point raises its own
        H until K* settles; ``harmonics`` is then the largest); None otherwise.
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
    rubber: str = "hysteretic"
    min_linear_pressure: np.ndarray | None = None
    floquet_multipliers: np.ndarray | None = None
    truncation: np.ndarray | None = None
    point_harmonics: np.ndarray | None = None

    @property
    def harmonic_tail(self) -> np.ndarray:
        """|F_H| / |F_1|: the last balanced harmonic of the base force against the first (at
        each point's own H under ``harmonics="auto"``), an estimate of the harmonic
        truncation every harmonic-balance result has (zero for a linear or one-term result,
        which balances the first harmonic only)."""
        f = self.force_harmonics
        if f is None or f.shape[-1] < 3:
            return np.zeros(self.stiffness.shape)
        if self.point_harmonics is None:
            last = f[..., -1]
        else:
            h = np.asarray(self.point_harmonics)[..., None]
            last = np.take_along_axis(f, h, axis=-1)[..., 0]
        tail = np.abs(last) / np.abs(f[..., 1])
        if self.point_harmonics is not None:
            tail = np.where(np.asarray(self.point_harmonics) > 1, tail, 0.0)
        return tail

    @property
    def max_multiplier(self) -> np.ndarray:
        """Largest Floquet multiplier modulus per point; NaN for a linear result (a
        small-amplitude answer has no periodic orbit, hence no multiplier) and where not
        computed."""
        return max_multiplier(self.floquet_multipliers, self.stiffness.shape)

    @property
    def stable(self) -> np.ndarray:
        """Where the periodic orbit is stable (every multiplier inside the unit circle); True
        for a linear result, whose small-amplitude answer has no orbit to be unstable (its
        :attr:`max_multiplier` is NaN), and where not computed."""
        return stable_points(self.floquet_multipliers, self.stiffness.shape)

    @property
    def instability(self) -> np.ndarray:
        """``""``, ``"fold"``, ``"period doubling"`` or ``"Neimark-Sacker"`` per point."""
        mu = self.floquet_multipliers
        if mu is None:
            return np.full(self.stiffness.shape, "")
        return classify(mu)

    @property
    def complex(self) -> np.ndarray:
        """K*, N/m, (n_amplitude, n_freq) (python-control's name; alias ``stiffness``)."""
        return self.stiffness

    friction = property(_friction, doc="The track friction law (None for a rubber mount).")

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
        xc = np.abs(self.chamber_gain) * self.amplitude[:, None]
        return self.mount.reynolds_number(self.mount.area_ratio * self.omega * xc)

    @property
    def cavitation(self) -> np.ndarray:
        """Where the chamber cavitates (see ``mountctl.mount.results.cavitating``)."""
        if not isinstance(self.mount, HydraulicMount):
            return np.zeros(self.stiffness.shape, dtype=bool)
        return cavitating(self, self.stiffness.shape)

    @property
    def womersley(self) -> np.ndarray:
        """Womersley number of the track a sqrt(omega / nu), a its ``womersley_radius`` (D_h / 2
        by default), per point (zero for a rubber mount;
        :func:`~mountctl.mount.track_flow.womersley_number`)."""
        if not isinstance(self.mount, HydraulicMount):
            return np.zeros(self.stiffness.shape)
        return np.broadcast_to(womersley_number(self.mount, self.freq), self.stiffness.shape)

    @property
    def stokes_reynolds(self) -> np.ndarray:
        """Stokes-layer Reynolds number U delta / nu of the first harmonic, delta =
        sqrt(2 nu / omega) (:func:`~mountctl.mount.track_flow.stokes_reynolds_number`)."""
        if not isinstance(self.mount, HydraulicMount):
            return np.zeros(self.stiffness.shape)
        v_c = np.abs(self.chamber_gain) * self.amplitude[:, None] * self.omega
        f = np.where(self.freq > 0, self.freq, 1.0)[None, :]
        return np.where(self.freq > 0, stokes_reynolds_number(self.mount, v_c, f), 0.0)

    @property
    def stroke_ratio(self) -> np.ndarray:
        """Peak-to-peak fluid stroke in the track over its length, 2 (A_c/A_t) |x_c| / L_t, of
        the first harmonic (above 1 the fluid leaves the track each cycle: its entry and exit
        losses, not a developed duct flow, set the loss)."""
        if not isinstance(self.mount, HydraulicMount):
            return np.zeros(self.stiffness.shape)
        return stroke_ratio(self.mount, np.abs(self.chamber_gain) * self.amplitude[:, None])

    @property
    def quasi_steady_error(self) -> np.ndarray:
        """First-order relative change of K* that the track's oscillating laminar (Womersley)
        impedance would bring, |(X_c / X)^2 Delta Z_f| / |K*| per point, with Delta Z_f of
        :func:`~mountctl.mount.track_flow.quasi_steady_excess` (zero for a rubber mount and for
        ``track_flow="unsteady"``, which has that impedance).

        Against the full harmonic balance of the unsteady track (Table 3, 1-50 Hz, 0.1-2 mm,
        H = 1) the estimate's largest value per amplitude is 0.220, 0.055, 0.030 and 0.016
        where the computed change is 0.218, 0.053, 0.029 and 0.016."""
        m = self.mount
        if not isinstance(m, HydraulicMount) or m.track_flow != "quasi_steady":
            return np.zeros(self.stiffness.shape)
        return quasi_steady_error(m, self.omega[None, :], self.chamber_gain, self.stiffness)

    @property
    def validity(self) -> dict:
        """Where the result passes a limit of the model in use, one mask per kind.

        ``"womersley"``: a quasi-steady track (``track_flow="quasi_steady"``) whose
        :attr:`quasi_steady_error` exceeds :data:`QUASI_STEADY_TOLERANCE`; ``"transition"``:
        laminar friction (``friction="laminar"``) past :data:`TRANSITION_REYNOLDS` (in
        :attr:`reynolds`); ``"stokes_layer"``: an unsteady (laminar) track past the
        Stokes-layer limit (:data:`~mountctl.mount.track_flow.STOKES_REYNOLDS_LIMIT`);
        ``"stroke"``: a peak-to-peak fluid stroke longer than the track
        (:attr:`stroke_ratio` > :data:`STROKE_LIMIT`); ``"cavitation"``: :attr:`cavitation`.
        Each kind warns with its class of :data:`mountctl.warnings.VALIDITY_WARNINGS` (the
        amplitude-dependent results of :func:`~mountctl.mount.stiffness.dynamic_stiffness`).

        Returns
        -------
        dict of str to ndarray of bool (n_amplitude, n_freq)
            Keyed by :data:`VALIDITY_KINDS`.
        """
        return model_limits(self)

    @property
    def laminar_breakdown(self) -> np.ndarray:
        """Where an unsteady track's laminar solution is doubtful (Stokes-layer Reynolds number
        over :data:`mountctl.mount.track_flow.STOKES_REYNOLDS_LIMIT`; see
        :func:`~mountctl.mount.track_flow.laminar_breakdown`); all False for a quasi-steady
        track, which makes no laminar assumption."""
        m = self.mount
        if not isinstance(m, HydraulicMount) or m.track_flow != "unsteady":
            return np.zeros(self.stiffness.shape, dtype=bool)
        return laminar_breakdown(self)

    _plotter = staticmethod(dynamic_stiffness_plot)

    def _summary(self):
        cav = [] if self.min_pressure is None else [f"cavitating points {self.cavitation.sum()}"]
        if isinstance(self.mount, HydraulicMount) and self.mount.track_flow == "unsteady":
            cav.append(f"points beyond the laminar track flow {self.laminar_breakdown.sum()}")
        cav += orbit_summary(self)
        return [
            f"{type(self.mount).__name__}, method={self.method!r}, {harmonics_text(self)}, "
            f"rubber={self.rubber!r}, track={self.track!r}",
            f"freq: {span(self.freq, 'Hz')}; amplitude: {span(self.amplitude, 'mm', 1e3)}",
            f"|K*|: {span(self.magnitude, 'N/mm', 1e-3)}; "
            f"loss angle: {span(self.loss_angle, 'deg')}",
            *cav,
        ]

    def _columns(self):
        """``freq_hz, amplitude_mm, stiffness_n_per_mm`` (|K*|), ``loss_angle_deg`` (read by
        :func:`mountctl.io.read_stiffness_csv`), ``pressure_kpa`` (hydraulic, amplitudes > 0)
        and, from the harmonic balance, ``min_pressure_kpa`` and ``cavitation`` (0/1),
        and ``min_linear_pressure_kpa`` under ``cavitation="model"``; for a hydraulic mount
        ``model_limits``, the kinds of :attr:`validity` a point passes (``"stroke;womersley"``,
        empty where none); where computed, ``stable`` (0/1), ``max_multiplier``,
        ``harmonics`` (each point's H) and ``truncation`` (:func:`stability_columns`; none of
        them for a linear result)."""
        shape = self.stiffness.shape
        cols = {
            "freq_hz": np.broadcast_to(self.freq[None, :], shape),
            "amplitude_mm": np.broadcast_to(1e3 * self.amplitude[:, None], shape),
            "stiffness_n_per_mm": 1e-3 * self.magnitude,
            "loss_angle_deg": self.loss_angle,
        }
        if isinstance(self.mount, HydraulicMount) and np.any(self.amplitude > 0):
            cols["pressure_kpa"] = 1e-3 * self.chamber_pressure
        return cols | limit_columns(self) | stability_columns(self)

    def to_frd(self):
        """K* as ``ct.FrequencyResponseData`` in rad/s (``x_top`` to ``f_base``, N/m): one for a
        single amplitude, else a list, one per amplitude."""
        out = [
            frd(k, self.omega, ["x_top"], ["f_base"], f"stiffness_{1e3 * a:g}mm".replace(".", "p"))
            for k, a in zip(self.stiffness, self.amplitude, strict=True)
        ]
        return out[0] if len(out) == 1 else out


@dataclass(frozen=True, repr=False)
class TransmissibilityResult(_Result):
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
    rubber : str
        The rubber model (:mod:`mountctl.mount.rubber`).
    """

    mount: RubberMount | HydraulicMount
    mass: float
    freq: np.ndarray
    transmissibility: np.ndarray
    track: str | float = "small_amplitude"
    rubber: str = "hysteretic"

    @property
    def complex(self) -> np.ndarray:
        """T, dimensionless (python-control's name; alias ``transmissibility``)."""
        return self.transmissibility

    @property
    def magnitude(self) -> np.ndarray:
        """|T|."""
        return np.abs(self.transmissibility)

    @property
    def phase(self) -> np.ndarray:
        """arg T, degrees."""
        return np.degrees(np.angle(self.transmissibility))

    @property
    def omega(self) -> np.ndarray:
        """Angular frequency, rad/s."""
        return 2 * math.pi * self.freq

    _plotter = staticmethod(transmissibility_plot)

    def _summary(self):
        return [
            f"{type(self.mount).__name__}, mass={self.mass:g} kg, rubber={self.rubber!r}, "
            f"track={self.track!r}",
            f"freq: {span(self.freq, 'Hz')}; |T|: {span(self.magnitude, '')}",
        ]

    def _columns(self):
        t = self.transmissibility
        return {"freq_hz": self.freq, "magnitude": np.abs(t), "phase_deg": self.phase}

    def to_frd(self):
        """T as ``ct.FrequencyResponseData`` in rad/s (``x_base`` to ``x_top``)."""
        return frd(self.transmissibility, self.omega, ["x_base"], ["x_top"], "transmissibility")
