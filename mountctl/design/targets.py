"""Design targets for :func:`~mountctl.design.tune.tune_mount`.

Each target turns a mount into smooth constraint values with their bounds
(``constraints``), computed from the public
:func:`~mountctl.mount.stiffness.dynamic_stiffness` and
:func:`~mountctl.engine.on_mount.engine_response`, and checks a mount independently
(``check``: a dense evaluation, not the constraint formula). Targets read from a TOML
``[[target]]`` table with :func:`~mountctl.design.spec.target_from_dict`.
"""

from __future__ import annotations

import inspect
import math
from dataclasses import dataclass

import numpy as np

from .._fields import FieldSpec, unit_hints, warn_hints
from .._validate import MAX_PLAUSIBLE_AMPLITUDE, nonnegative
from ..engine.on_mount import engine_response
from ..engine.params import Engine
from ..mount.peaks import check_band, grid_peak, search_peak
from ..mount.stiffness import dynamic_stiffness

__all__ = [
    "LossPeakAt",
    "MinPeakLossAngle",
    "StiffnessBelow",
    "TargetCheck",
    "TransmittedForceBelow",
]

_FD_HZ = 0.05  # frequency step of the slope and curvature of the loss angle, Hz
_RTOL = 1e-3  # an inequality counts as met within this relative margin


def _angles(mount, freq, amplitude, harmonics, options):
    amp = None if not amplitude else [float(amplitude)]
    return dynamic_stiffness(mount, freq, amp, harmonics=harmonics, options=options)


_AMPLITUDE = FieldSpec(
    "m",
    "Zero-to-peak amplitude; None or 0 for the linear response.",
    nonnegative,
    ">= 0",
    plausible=(1e-7, MAX_PLAUSIBLE_AMPLITUDE),
    paper_units=("mm",),
    optional=True,
)
"""The amplitude of a target: 0.1 um to 20 mm (a mount's travel) is plausible; a value over
it (1 for 1 mm) warns, naming the target, the field and mm."""


def _check_amplitude(target) -> None:
    """Validate a target's ``amplitude`` (None, or finite >= 0 m) and hint at mm."""
    where = type(target).__name__
    if target.amplitude is None:
        return
    value = _AMPLITUDE.check(f"{where}: amplitude", target.amplitude)
    object.__setattr__(target, "amplitude", value)
    hints = unit_hints({"amplitude": _AMPLITUDE}, {"amplitude": value}, where)
    warn_hints(hints, stacklevel=4)  # 1 here, 2 __post_init__, 3 __init__, 4 who built it


_PARAMETERS = """
Parameters
----------
mount : HydraulicMount
    The mount.
harmonics : int
    Harmonics balanced.
options : HBOptions, optional
    Harmonic-balance options.

Returns
-------
"""


def _documented(returns: str):
    def document(summary: str):
        def decorate(method):
            method.__doc__ = inspect.cleandoc(summary) + "\n" + _PARAMETERS + returns
            return method

        return decorate

    return document


_constraints_doc = _documented(
    "values, lower, upper : ndarray\n    The constraint values and their bounds.\n"
)
"""The docstring of a target's ``constraints``: its summary, then the shared sections."""
_check_doc = _documented("TargetCheck\n")
"""The docstring of a target's ``check``: its summary, then the shared sections."""


@dataclass(frozen=True)
class TargetCheck:
    """An independent check of one target at a mount.

    Parameters
    ----------
    target : object
        The target checked.
    value : float
        What the mount achieves (units in ``text``).
    satisfied : bool
        Whether the target is met.
    text : str
        One line: the target, what was achieved and the verdict.
    """

    target: object
    value: float
    satisfied: bool
    text: str

    @property
    def summary(self) -> str:
        """The value reached and the target, short: ``loss peak 13.4 Hz (target 25 Hz)``."""
        t, v = self.target, self.value
        if hasattr(t, "freq") and not hasattr(t, "bound"):
            reached = f"{v:.4g} Hz" if math.isfinite(v) else "not found"
            return f"loss peak {reached} (target {t.freq:g} Hz)"
        if hasattr(t, "degrees"):
            return f"peak loss angle {v:.4g} deg (target >= {t.degrees:g} deg)"
        return f"{type(t).__name__} {v:.4g} (bound {t.bound:g})"


@dataclass(frozen=True)
class LossPeakAt:
    """The loss-angle peak at ``freq``: d(loss angle)/df = 0 there with negative curvature.

    An argmax cannot be differentiated, so the target is imposed as the stationarity of the
    logarithm of the loss angle (central differences over +-0.05 Hz) with a non-positive second
    difference; the check finds the peak on a dense grid over [freq / 2, 2 freq], widened to
    [0.1 Hz, 8 freq] when the loss angle still rises at an end of that band.

    Parameters
    ----------
    freq : float
        Frequency of the peak, Hz.
    amplitude : float or None
        Zero-to-peak amplitude, m (>= 0); ``None`` or 0 for the linear response. Over 20 mm
        it warns (``UserWarning``): most likely a value in mm.
    tol : float
        Largest distance of the checked peak from ``freq``, Hz.
    """

    freq: float
    amplitude: float | None = None
    tol: float = 0.1

    def __post_init__(self):
        if not (math.isfinite(self.freq) and self.freq > 2 * _FD_HZ):
            raise ValueError(f"LossPeakAt: freq must be > {2 * _FD_HZ} Hz, got {self.freq!r}")
        if not (math.isfinite(self.tol) and self.tol > 0):
            raise ValueError(f"LossPeakAt: tol must be > 0 Hz, got {self.tol!r}")
        _check_amplitude(self)

    @_constraints_doc(
        "Relative slope (1/Hz, = 0) and curvature (1/Hz^2, <= 0) of the loss angle at ``freq``."
    )
    def constraints(self, mount, harmonics=1, options=None):
        f = self.freq + _FD_HZ * np.array([-1.0, 0.0, 1.0])
        y0, y1, y2 = _angles(mount, f, self.amplitude, harmonics, options).loss_angle[0]
        slope = (y2 - y0) / (2 * _FD_HZ * abs(y1))
        curv = (y2 - 2 * y1 + y0) / (_FD_HZ**2 * abs(y1))
        return np.array([slope, curv]), np.array([0.0, -np.inf]), np.array([0.0, 0.0])

    @_check_doc(
        """The peak found on a dense grid (0.01 Hz), against ``freq`` +- ``tol``.

        The grid spans [freq / 2, 2 freq] (from 0.1 Hz at least); when the loss angle is
        largest at an end of it, the search is widened to [0.1 Hz, 8 freq]
        (:func:`~mountctl.mount.peaks.search_peak`). With no peak there either, the value
        is NaN, the text says "no loss peak in [a, b] Hz" and the target is violated."""
    )
    def check(self, mount, harmonics=1, options=None) -> TargetCheck:

        def angle(f):
            return _angles(mount, f, self.amplitude, harmonics, options).loss_angle[0]

        peak, band = search_peak(angle, max(0.5 * self.freq, 0.1), 2 * self.freq, self.freq)
        if not math.isfinite(peak):
            text = f"{self}: no loss peak in [{band[0]:g}, {band[1]:g}] Hz ({_verdict(False)})"
            return TargetCheck(self, math.nan, False, text)
        ok = abs(peak - self.freq) <= self.tol
        return TargetCheck(
            self, peak, bool(ok), f"{self}: loss peak at {peak:.3f} Hz ({_verdict(ok)})"
        )


@dataclass(frozen=True)
class MinPeakLossAngle:
    """A lower bound on the peak loss angle: max over ``band`` of the loss angle >= ``degrees``.

    At least this much damping at the resonance (not a bound on the smallest loss angle).

    Parameters
    ----------
    degrees : float
        Smallest peak loss angle, degrees.
    amplitude : float or None
        Zero-to-peak amplitude, m (>= 0); ``None`` or 0 for the linear response. Over 20 mm
        it warns (``UserWarning``): most likely a value in mm.
    band : tuple of float
        Frequencies searched, Hz.
    points : int
        Frequencies on the band (>= 3; the largest loss angle refined by a parabola through
        three, never beyond the band: at an end of the band, the value there).
    """

    degrees: float
    amplitude: float | None = None
    band: tuple = (2.0, 30.0)
    points: int = 57

    def __post_init__(self):
        if not math.isfinite(self.degrees):
            raise ValueError(f"MinPeakLossAngle: degrees must be finite, got {self.degrees!r}")
        check_band("MinPeakLossAngle: band", self.band, "MinPeakLossAngle: points", self.points)
        _check_amplitude(self)

    def _peak(self, mount, harmonics, options, points):
        f = np.linspace(self.band[0], self.band[1], int(points))
        return grid_peak(f, _angles(mount, f, self.amplitude, harmonics, options).loss_angle[0])

    @property
    def check_freq(self) -> np.ndarray:
        """The frequencies of :meth:`check`, Hz: ``band`` at four times ``points``."""
        return np.linspace(self.band[0], self.band[1], 4 * self.points)

    @_constraints_doc("Peak loss angle minus ``degrees`` (deg, >= 0).")
    def constraints(self, mount, harmonics=1, options=None):
        _, top = self._peak(mount, harmonics, options, self.points)
        return np.array([top - self.degrees]), np.array([0.0]), np.array([np.inf])

    @_check_doc(
        "The peak loss angle on a grid four times finer (the text says when it is the value "
        "at an end of the band)."
    )
    def check(self, mount, harmonics=1, options=None) -> TargetCheck:
        freq, top = self._peak(mount, harmonics, options, self.check_freq.size)
        ok = top >= self.degrees * (1 - _RTOL)
        where = "" if math.isfinite(freq) else " at an end of the band (the peak lies outside)"
        text = f"{self}: peak {top:.3f} deg{where} ({_verdict(ok)})"
        return TargetCheck(self, top, bool(ok), text)


@dataclass(frozen=True)
class StiffnessBelow:
    """|K*| at one operating point (e.g. the idle firing order) at most ``bound``.

    Parameters
    ----------
    freq : float
        Frequency, Hz.
    amplitude : float or None
        Zero-to-peak amplitude, m (>= 0); ``None`` (the default) or 0 for the linear response.
        Over 20 mm it warns (``UserWarning``): most likely a value in mm.
    bound : float
        Largest |K*|, N/m (required; by keyword when ``amplitude`` is left out).
    """

    freq: float
    amplitude: float | None = None
    bound: float | None = None

    def __post_init__(self):
        if self.bound is None:
            raise ValueError("StiffnessBelow: bound (N/m) is required")
        if not self.bound > 0:
            raise ValueError(f"StiffnessBelow: bound must be > 0 N/m, got {self.bound!r}")
        _check_amplitude(self)

    def _k(self, mount, harmonics, options):
        res = _angles(mount, [self.freq], self.amplitude, harmonics, options)
        return float(res.magnitude[0, 0])

    @_constraints_doc("ln(|K*| / bound) (<= 0).")
    def constraints(self, mount, harmonics=1, options=None):
        v = math.log(self._k(mount, harmonics, options) / self.bound)
        return np.array([v]), np.array([-np.inf]), np.array([0.0])

    @_check_doc("|K*| by a fresh evaluation, against ``bound``.")
    def check(self, mount, harmonics=1, options=None) -> TargetCheck:
        k = self._k(mount, harmonics, options)
        ok = k <= self.bound * (1 + _RTOL)
        return TargetCheck(self, k, bool(ok), f"{self}: |K*| = {k:.6g} N/m ({_verdict(ok)})")


@dataclass(frozen=True)
class TransmittedForceBelow:
    """The force the engine transmits through the mount at most ``bound`` over ``rpm_band``.

    Parameters
    ----------
    engine : Engine
        The engine on the mount (rigid base).
    rpm_band : tuple of float
        Engine speeds, rev/min (low, high).
    bound : float
        Largest first-harmonic transmitted force, N.
    points : int
        Speeds on the band where the constraint is imposed (the check uses four times more).
    """

    engine: Engine
    rpm_band: tuple
    bound: float
    points: int = 5

    def __post_init__(self):
        if not isinstance(self.engine, Engine):
            raise ValueError(
                f"TransmittedForceBelow: engine must be an Engine, not {self.engine!r}"
            )
        if not self.bound > 0:
            raise ValueError(f"TransmittedForceBelow: bound must be > 0 N, got {self.bound!r}")

    def _response(self, mount, harmonics, options, points):
        rpm = np.linspace(float(self.rpm_band[0]), float(self.rpm_band[1]), points)
        return engine_response(mount, self.engine, rpm, harmonics, options=options)

    @_documented("EngineResponseResult\n")(
        "The engine on the mount at the speeds of :meth:`check` (4 ``points`` - 3 over "
        "``rpm_band``)."
    )
    def response(self, mount, harmonics=1, options=None):
        return self._response(mount, harmonics, options, 4 * self.points - 3)

    @_constraints_doc("ln(force / bound) at each speed (<= 0).")
    def constraints(self, mount, harmonics=1, options=None):
        force = self._response(mount, harmonics, options, self.points).transmitted_force
        v = np.log(force / self.bound)
        return v, np.full(v.size, -np.inf), np.zeros(v.size)

    @_check_doc("The largest force on a grid four times finer, against ``bound``.")
    def check(self, mount, harmonics=1, options=None) -> TargetCheck:
        top = float(self.response(mount, harmonics, options).transmitted_force.max())
        ok = top <= self.bound * (1 + _RTOL)
        band = f"{self.rpm_band[0]:g}-{self.rpm_band[1]:g} rpm"
        text = f"TransmittedForceBelow({band}, bound={self.bound:g} N): max {top:.4g} N"
        return TargetCheck(self, top, bool(ok), f"{text} ({_verdict(ok)})")


def _verdict(ok: bool) -> str:
    return "met" if ok else "VIOLATED"
