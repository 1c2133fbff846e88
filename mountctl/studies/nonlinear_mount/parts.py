"""The computations of the nonlinear mount study, each into a frozen result.

Four parts: the engine on the mount against engine speed
(Figs. 5-6, :func:`compute_engine`), the amplitude-dependent dynamic stiffness with the error of
the paper's one-term method (Figs. 7-8, :func:`compute_stiffness`), the cavitation map
(:func:`compute_cavitation`) and a mount with a decoupler (:func:`compute_decoupler`).

>>> part = compute_stiffness(n_freq=12, harmonics=3)
>>> bool(part.one.loss_angle.max(axis=1)[0] > part.one.loss_angle.max(axis=1)[-1])
True
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from ...engine.on_mount import engine_response
from ...engine.results import EngineResponseResult
from ...mount.params import HydraulicMount
from ...mount.results import DynamicStiffnessResult
from ...mount.stiffness import dynamic_stiffness
from ...presets import assumed_decoupler, yim2002_engine, yim2002_mount, yim2002_rubber_mount
from ...warnings import limits_expected
from ..context import quiet

__all__ = [
    "AMPLITUDES",
    "DECOUPLER_AMPLITUDES",
    "CavitationPart",
    "DecouplerPart",
    "EnginePart",
    "LinearLossPeaks",
    "NonlinearMountResult",
    "StiffnessPart",
    "compare_engine",
    "compute",
    "compute_cavitation",
    "compute_decoupler",
    "compute_engine",
    "compute_stiffness",
    "crossings",
    "crossover",
    "index_300",
    "rpm_grid",
    "settings",
]

AMPLITUDES = (0.1e-3, 0.5e-3, 1e-3, 2e-3)
"""Input amplitudes of Figs. 7-8, m: the paper shows "several input amplitudes" without values."""

DECOUPLER_AMPLITUDES = (0.05e-3, 0.1e-3, 0.5e-3, 2e-3)
"""Input amplitudes of the decoupler figure, m."""


def crossings(x, a, b) -> list[float]:
    """x where a - b changes sign (linear interpolation).

    Parameters
    ----------
    x : array_like
        Abscissae (any unit).
    a, b : array_like
        Two curves on ``x`` (the same unit).

    Returns
    -------
    list of float
        The crossings, in the unit of ``x``.
    """
    d = np.asarray(a) - np.asarray(b)
    idx = np.flatnonzero(np.sign(d[:-1]) * np.sign(d[1:]) < 0)
    return [float(x[i] - d[i] * (x[i + 1] - x[i]) / (d[i + 1] - d[i])) for i in idx]


class LinearLossPeaks:
    """The small-amplitude loss peak of each dynamic stiffness in a study result's ``linear``."""

    @property
    def peak_loss_angle(self) -> np.ndarray:
        """Peak small-amplitude loss angle per result of ``linear``, deg."""
        return np.array([r.loss_angle[0].max() for r in self.linear])

    @property
    def peak_loss_frequency(self) -> np.ndarray:
        """Frequency of the small-amplitude loss peak per result of ``linear``, Hz."""
        return np.array([r.freq[r.loss_angle[0].argmax()] for r in self.linear])


def index_300(rpm) -> int:
    """Index of 300 rpm, the paper's comparison point (Figs. 5-6), in a speed grid.

    Parameters
    ----------
    rpm : array_like
        Crank speeds that hold 300, rev/min.

    Returns
    -------
    int
    """
    return int(np.flatnonzero(np.asarray(rpm) == 300.0)[0])


def crossover(hydraulic, rubber) -> float | None:
    """First speed above 300 rpm where the two mounts transmit the same force.

    Parameters
    ----------
    hydraulic, rubber : EngineResponseResult
        The engine on each mount, on one speed grid.

    Returns
    -------
    float or None
        rev/min; ``None`` if the forces do not cross above 300 rpm.
    """
    forces = (hydraulic.transmitted_force, rubber.transmitted_force)
    above = [c for c in crossings(hydraulic.rpm, *forces) if c > 300]
    return above[0] if above else None


@limits_expected()
def compare_engine(rpm, harmonics: int = 1):
    """Engine response on the hydraulic and on the rubber mount (Figs. 5-6).

    Parameters
    ----------
    rpm : array_like
        Crank speeds, rev/min.
    harmonics : int
        Harmonics of the harmonic balance (1: the paper's method).

    Returns
    -------
    hydraulic, rubber : EngineResponseResult
    """
    eng = yim2002_engine()
    hyd = engine_response(yim2002_mount(), eng, rpm, harmonics)
    rub = engine_response(yim2002_rubber_mount(), eng, rpm, harmonics)
    return hyd, rub


@dataclass(frozen=True, eq=False)
class EnginePart:
    """The engine on the hydraulic and the rubber mount, 50-3000 rpm (Figs. 5-6).

    Attributes
    ----------
    hydraulic, rubber : EngineResponseResult
        One-term harmonic balance (the paper's method) on the speed grid, which holds 300 rpm.
    hydraulic_multi : EngineResponseResult
        The hydraulic mount with ``multi_harmonics`` harmonics, on its own speed grid.
    hydraulic_one : EngineResponseResult
        The one-term hydraulic response on the grid of ``hydraulic_multi``.
    multi_harmonics : int
        Harmonics of ``hydraulic_multi``.
    """

    hydraulic: EngineResponseResult
    rubber: EngineResponseResult
    hydraulic_multi: EngineResponseResult
    hydraulic_one: EngineResponseResult
    multi_harmonics: int

    @property
    def rpm(self) -> np.ndarray:
        """Speeds of the one-term responses, rev/min."""
        return self.hydraulic.rpm

    @property
    def i300(self) -> int:
        """Index of 300 rpm, the paper's comparison point."""
        return index_300(self.rpm)

    @property
    def force_crossings(self) -> list[float]:
        """Speeds where the two mounts transmit the same force, rev/min."""
        return crossings(self.rpm, self.hydraulic.transmitted_force, self.rubber.transmitted_force)

    @property
    def one_term_error(self) -> np.ndarray:
        """|F(H = 1) / F(H = multi_harmonics) - 1| of the transmitted force."""
        return np.abs(
            self.hydraulic_one.transmitted_force / self.hydraulic_multi.transmitted_force - 1
        )


@dataclass(frozen=True, eq=False)
class StiffnessPart:
    """Dynamic stiffness at the amplitudes of Figs. 7-8, one-term and multi-harmonic.

    Attributes
    ----------
    one : DynamicStiffnessResult
        The paper's one-term method (H = 1).
    many : DynamicStiffnessResult
        The multi-harmonic reference.
    """

    one: DynamicStiffnessResult
    many: DynamicStiffnessResult

    @property
    def peak_index(self) -> np.ndarray:
        """Frequency index of the peak loss angle at each amplitude."""
        return self.one.loss_angle.argmax(axis=1)

    @property
    def error(self) -> np.ndarray:
        """Complex relative error |K*(H=1) / K*(H) - 1|, shape (n_amplitude, n_freq)."""
        return np.abs(self.one.stiffness / self.many.stiffness - 1)


@dataclass(frozen=True, eq=False)
class CavitationPart:
    """Minimum chamber pressure over a frequency-amplitude grid.

    Attributes
    ----------
    map : DynamicStiffnessResult
        Multi-harmonic dynamic stiffness on the grid (``min_pressure`` in Pa).
    first_harmonic : DynamicStiffnessResult
        One-term solution at 1 and 2 mm, for the first-harmonic chamber pressure.
    """

    map: DynamicStiffnessResult
    first_harmonic: DynamicStiffnessResult

    @property
    def threshold(self) -> tuple[float | None, float | None]:
        """(first cavitating amplitude, the grid amplitude below it), m; ``None`` if none."""
        cav = self.map.cavitation
        if not cav.any():
            return None, None
        i = int(np.flatnonzero(cav.any(axis=1))[0])
        amps = self.map.amplitude
        return float(amps[i]), float(amps[i - 1]) if i > 0 else 0.0


@dataclass(frozen=True, eq=False)
class DecouplerPart:
    """Dynamic stiffness of the mount with a decoupler, and of the mount without one.

    Attributes
    ----------
    with_decoupler : DynamicStiffnessResult
        The mount with :func:`~mountctl.mount.presets.assumed_decoupler`, on a grid with 10 Hz.
    without : DynamicStiffnessResult
        The paper's mount at 2 mm, one-term.
    """

    with_decoupler: DynamicStiffnessResult
    without: DynamicStiffnessResult

    @property
    def i10(self) -> int:
        """Index of 10 Hz."""
        return int(np.flatnonzero(self.with_decoupler.freq == 10.0)[0])


@dataclass(frozen=True, eq=False)
class NonlinearMountResult:
    """The four parts of the nonlinear study.

    Attributes
    ----------
    engine : EnginePart
    stiffness : StiffnessPart
    cavitation : CavitationPart
    decoupler : DecouplerPart
    mount : HydraulicMount
        The paper's mount (Tables 2-3).
    """

    engine: EnginePart
    stiffness: StiffnessPart
    cavitation: CavitationPart
    decoupler: DecouplerPart
    mount: HydraulicMount


def rpm_grid(n: int) -> np.ndarray:
    """The speed grid of Figs. 5-6: ``n`` speeds over 50-3000 rpm and 300 rpm, rev/min.

    Parameters
    ----------
    n : int
        Evenly spaced speeds between 50 and 3000 rpm.

    Returns
    -------
    ndarray
    """
    return np.union1d(np.linspace(50.0, 3000.0, n), [300.0])


@limits_expected()
def compute_engine(n_rpm: int = 600, n_rpm_multi: int | None = None, harmonics: int = 7):
    """Figs. 5-6: the engine on both mounts, and the one-term method against ``harmonics``.

    Parameters
    ----------
    n_rpm : int
        Speeds between 50 and 3000 rpm (300 rpm is added).
    n_rpm_multi : int, optional
        Speeds of the multi-harmonic reference (default: the same grid).
    harmonics : int
        Harmonics of the reference.

    Returns
    -------
    EnginePart
    """
    rpm = rpm_grid(n_rpm)
    hyd, rub = compare_engine(rpm)
    rpm_m = rpm if n_rpm_multi is None else rpm_grid(n_rpm_multi)
    multi = engine_response(yim2002_mount(), yim2002_engine(), rpm_m, harmonics)
    one = (
        hyd
        if n_rpm_multi is None
        else engine_response(yim2002_mount(), yim2002_engine(), rpm_m, 1)
    )
    return EnginePart(hyd, rub, multi, one, harmonics)


@limits_expected()
def compute_stiffness(n_freq: int = 246, harmonics: int = 11) -> StiffnessPart:
    """Figs. 7-8: dynamic stiffness at :data:`AMPLITUDES`, 1-50 Hz, H = 1 and ``harmonics``.

    Parameters
    ----------
    n_freq : int
        Frequencies between 1 and 50 Hz.
    harmonics : int
        Harmonics of the multi-harmonic reference.

    Returns
    -------
    StiffnessPart
    """
    freq = np.linspace(1.0, 50.0, n_freq)
    mount = yim2002_mount()
    return StiffnessPart(
        one=dynamic_stiffness(mount, freq, AMPLITUDES, harmonics=1),
        many=dynamic_stiffness(mount, freq, AMPLITUDES, harmonics=harmonics),
    )


@limits_expected()
def compute_cavitation(n_freq: int = 120, n_amplitude: int = 30, harmonics: int = 7):
    """Cavitation map: minimum chamber pressure over 1-50 Hz and 0.1-3 mm.

    Parameters
    ----------
    n_freq : int
        Frequencies between 1 and 50 Hz.
    n_amplitude : int
        Amplitudes between 0.1 and 3 mm.
    harmonics : int
        Harmonics of the harmonic balance.

    Returns
    -------
    CavitationPart
    """
    mount = yim2002_mount()
    freq = np.linspace(1.0, 50.0, n_freq)
    amps = np.linspace(0.1e-3, 3e-3, n_amplitude)
    return CavitationPart(
        map=dynamic_stiffness(mount, freq, amps, harmonics=harmonics),
        first_harmonic=dynamic_stiffness(mount, freq, [1e-3, 2e-3], harmonics=1),
    )


@limits_expected()
def compute_decoupler(n_freq: int = 99, harmonics: int = 7) -> DecouplerPart:
    """Dynamic stiffness with the assumed decoupler at :data:`DECOUPLER_AMPLITUDES`.

    Parameters
    ----------
    n_freq : int
        Frequencies between 1 and 50 Hz (10 Hz is added).
    harmonics : int
        Harmonics of the harmonic balance.

    Returns
    -------
    DecouplerPart
    """
    mount = dataclasses.replace(yim2002_mount(), decoupler=assumed_decoupler())
    freq = np.union1d(np.linspace(1.0, 50.0, n_freq), [10.0])
    return DecouplerPart(
        with_decoupler=dynamic_stiffness(mount, freq, DECOUPLER_AMPLITUDES, harmonics=harmonics),
        without=dynamic_stiffness(yim2002_mount(), freq, [2e-3], harmonics=1),
    )


def settings(quick: bool) -> dict:
    """Keyword arguments of :func:`compute` for ``mountctl reproduce``.

    Parameters
    ----------
    quick : bool
        Coarse grids and fewer harmonics.

    Returns
    -------
    dict
    """
    if quick:
        return {
            "engine": {"n_rpm": 150, "n_rpm_multi": 60},
            "stiffness": {"n_freq": 60, "harmonics": 5},
            "cavitation": {"n_freq": 25, "n_amplitude": 8, "harmonics": 3},
            "decoupler": {"n_freq": 20, "harmonics": 3},
        }
    return {"engine": {}, "stiffness": {}, "cavitation": {}, "decoupler": {}}


@limits_expected()
def compute(
    engine=None, stiffness=None, cavitation=None, decoupler=None, *, log=quiet
) -> NonlinearMountResult:
    """All four parts.

    Parameters
    ----------
    engine, stiffness, cavitation, decoupler : dict, optional
        Keyword arguments of :func:`compute_engine`, :func:`compute_stiffness`,
        :func:`compute_cavitation` and :func:`compute_decoupler` (default: their defaults).
    log : callable
        Progress messages, ``log(str)``.

    Returns
    -------
    NonlinearMountResult
    """
    log("  engine response (Figs. 5-6)")
    e = compute_engine(**(engine or {}))
    log("  dynamic stiffness (Figs. 7-8)")
    s = compute_stiffness(**(stiffness or {}))
    log("  cavitation map")
    c = compute_cavitation(**(cavitation or {}))
    log("  decoupler")
    d = compute_decoupler(**(decoupler or {}))
    return NonlinearMountResult(e, s, c, d, yim2002_mount())
