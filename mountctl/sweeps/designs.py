"""Design sets for sweeps: a full-factorial grid, a Latin hypercube, a seeded tolerance Monte
Carlo. Each returns a list of designs: ``base`` with the named fields replaced (a
:class:`~mountctl.mount.params.HydraulicMount` by :func:`dataclasses.replace`, so every design
is validated, and hints of values that look like mm or N/mm are warned once, for the ranges'
ends, not per design: :func:`~mountctl._fields.hints_silenced`), or plain dicts when ``base``
is ``None``."""

from __future__ import annotations

import dataclasses
import itertools
import math
import numbers
import warnings

import numpy as np
from scipy.stats import qmc

from .._fields import hints_are_silenced, hints_silenced, range_hints, specs, warn_hints
from ..mount.peaks import check_band, grid_peak
from ..mount.results import limit_names
from ..mount.stiffness import dynamic_stiffness
from ..warnings import UnstableOrbitWarning, limits_expected

__all__ = [
    "PEAK_ABOVE_BAND",
    "PEAK_BELOW_BAND",
    "PEAK_IN_BAND",
    "grid",
    "latin_hypercube",
    "loss_peak",
    "monte_carlo",
]


PEAK_IN_BAND = "in the band"
"""``loss_peak``'s ``peak``: the loss angle peaks inside the band searched."""

PEAK_BELOW_BAND = "below the band"
"""``loss_peak``'s ``peak``: the loss angle is largest at the band's low end (the peak, if
any, lies below it)."""

PEAK_ABOVE_BAND = "above the band"
"""``loss_peak``'s ``peak``: the loss angle is largest at the band's high end (the peak, if
any, lies above it)."""

_AMPLITUDE_HINT = r"amplitude = .* beyond a mount's travel"
# the start of the amplitude check's warning (mountctl._validate.amplitude_grid)

MAX_DESIGNS = 10_000_000
"""Most designs a design set may hold."""


def _count(value, name: str, low: int = 1) -> int:
    """A whole number >= ``low`` (not a bool, not a float such as 2.7); errors name it."""
    if isinstance(value, bool | np.bool_) or not isinstance(value, numbers.Integral):
        raise ValueError(f"{name} must be a whole number >= {low}, got {value!r}")
    if value < low or value > MAX_DESIGNS:
        raise ValueError(f"{name} must be from {low} to {MAX_DESIGNS}, got {value!r}")
    return int(value)


def _ranges(base, ranges) -> dict:
    out = {}
    for name, pair in dict(ranges).items():
        try:
            low, high = (float(v) for v in pair)
        except (TypeError, ValueError):
            raise ValueError(f"range of {name!r} must be [low, high], got {pair!r}") from None
        if not low <= high:
            raise ValueError(f"range of {name!r} must have low <= high, got {pair!r}")
        if base is not None and not hasattr(base, name):
            raise ValueError(f"{type(base).__name__} has no field {name!r}")
        out[name] = (low, high)
    if not out:
        raise ValueError("no design variables given")
    return out


def _hint_ranges(base, ranges) -> None:
    """Warn once per field whose range has an end outside the field's plausible SI range."""
    if base is None or not dataclasses.is_dataclass(base):
        return
    try:
        field_specs = specs(base)
    except ValueError:  # a dataclass without field specs: nothing to hint
        return
    hints = range_hints(field_specs, ranges, f"{type(base).__name__} design range")
    warn_hints(hints, stacklevel=3)  # 1 here, 2 grid or latin_hypercube, 3 its caller


def _make(base, names, rows) -> list:
    if base is None:
        return [dict(zip(names, map(float, r), strict=True)) for r in rows]
    with hints_silenced():  # each design's values come from the ranges, hinted once
        return [
            dataclasses.replace(base, **dict(zip(names, map(float, r), strict=True))) for r in rows
        ]


def grid(base, ranges, n: int) -> list:
    """A full-factorial grid: ``n`` evenly spaced values of each variable (n**d designs).

    Parameters
    ----------
    base : dataclass instance or None
        The design the variables replace fields of (e.g. a ``HydraulicMount``); ``None``
        gives dicts.
    ranges : dict
        name -> (low, high), SI units.
    n : int
        Values per variable (>= 1; 1 takes the middle of each range).

    Returns
    -------
    list
        Designs, the last variable varying fastest.
    """
    r = _ranges(base, ranges)
    n = _count(n, "n")
    _hint_ranges(base, r)
    if n ** len(r) > MAX_DESIGNS:
        raise ValueError(
            f"n = {n} values of {len(r)} variables give {n}**{len(r)} designs, over the limit "
            f"of {MAX_DESIGNS}"
        )
    axes = [np.linspace(lo, hi, n) if n > 1 else [(lo + hi) / 2] for lo, hi in r.values()]
    return _make(base, list(r), itertools.product(*axes))


def latin_hypercube(base, ranges, n: int, *, seed: int) -> list:
    """A Latin-hypercube sample of ``n`` designs in the box ``ranges`` (seeded).

    Parameters
    ----------
    base : dataclass instance or None
        The design the variables replace fields of; ``None`` gives dicts.
    ranges : dict
        name -> (low, high), SI units.
    n : int
        Designs (>= 1).
    seed : int
        Seed of the sample.

    Returns
    -------
    list
    """
    r = _ranges(base, ranges)
    lo, hi = np.array(list(r.values())).T
    n, seed = _count(n, "n"), _count(seed, "seed", 0)
    _hint_ranges(base, r)
    unit = qmc.LatinHypercube(len(r), rng=np.random.default_rng(seed)).random(n)
    return _make(base, list(r), lo + unit * (hi - lo))


def monte_carlo(base, tolerances, n: int, *, seed: int) -> list:
    """Production tolerances: ``n`` designs with each named field uniform in +-tol around
    its value in ``base`` (seeded).

    Parameters
    ----------
    base : dataclass instance
        The nominal design.
    tolerances : dict
        name -> relative tolerance (0.05 for +-5 %).
    n : int
        Designs (>= 1).
    seed : int
        Seed of the draw.

    Returns
    -------
    list
    """
    if base is None:
        raise ValueError("monte_carlo needs a nominal design")
    ranges = {}
    for name, tol in dict(tolerances).items():
        if not hasattr(base, name):
            raise ValueError(f"{type(base).__name__} has no field {name!r}")
        if not 0 <= float(tol) < 1:
            raise ValueError(f"tolerance of {name!r} must be in [0, 1), got {tol!r}")
        v = float(getattr(base, name))
        ranges[name] = (v * (1 - tol), v * (1 + tol))
    r = _ranges(base, ranges)
    n, seed = _count(n, "n"), _count(seed, "seed", 0)
    rng = np.random.default_rng(seed)
    lo, hi = np.array(list(r.values())).T
    return _make(base, list(r), lo + rng.random((n, len(r))) * (hi - lo))


def loss_peak(design, *, amplitude=None, freq=(2.0, 30.0), points: int = 113, harmonics=1):
    """The loss-angle peak of a mount: a ready picklable function for :func:`sweep`.

    Parameters
    ----------
    design : HydraulicMount
        The mount.
    amplitude : float or None
        Amplitude X, m; ``None`` for the linear response.
    freq : tuple of float
        Frequency band searched, Hz.
    points : int
        Frequencies on the band (>= 3; the peak is refined by a parabola through three, never
        beyond the band).
    harmonics : int
        Harmonics balanced (amplitude-dependent response only).

    Returns
    -------
    dict
        ``peak_freq_hz`` (Hz), ``peak_loss_angle_deg`` (deg), ``peak`` (where the peak is:
        :data:`PEAK_IN_BAND`, :data:`PEAK_BELOW_BAND` or :data:`PEAK_ABOVE_BAND`),
        ``static_stiffness_n_per_m``, ``cavitation`` (whether the chamber cavitates anywhere
        on the band: the design's own column, 0 or 1 in a sweep's table, instead of a warning
        from every worker)
        and ``cavitation_from_hz`` (the lowest cavitating frequency of the band, Hz; NaN when
        none); the stability of the design's periodic orbits on the band (instead of an
        :class:`~mountctl.warnings.UnstableOrbitWarning` from every worker): ``stable``
        (every orbit of the band stable; 0 or 1 in a sweep's table; a linear response is
        stable), ``max_multiplier`` (the largest Floquet multiplier modulus over the band;
        NaN for a linear response, which has none) and ``unstable_from_hz`` (the lowest
        frequency of an unstable orbit, Hz; NaN when none); and ``model_limits``, the kinds
        of the model's limits (``.validity`` of
        :class:`~mountctl.mount.results.DynamicStiffnessResult`, cavitation aside) that some
        point of the band passes, joined by ``;`` (``"womersley;stroke"``, ``""`` when
        none: :func:`~mountctl.mount.results.limit_names` over the band). When the loss
        angle is largest at an end of the band, the peak lies outside it:
        ``peak_freq_hz`` and ``peak_loss_angle_deg`` are then NaN (a sweep's column shows NaN
        for that design, not the band's end) and ``peak`` says on which side.

    Notes
    -----
    Inside :func:`~mountctl._fields.hints_silenced` (every design of :func:`sweep`), an
    amplitude that looks like mm is not warned: the spec that gives it warns once when read
    (:func:`~mountctl.design.spec.load_spec`).
    """
    check_band("loss_peak: freq", freq, "loss_peak: points", points)
    f = np.linspace(float(freq[0]), float(freq[1]), _count(points, "points", 3))
    amp = None if amplitude is None else [amplitude]
    with limits_expected():  # reported as the design's columns
        warnings.simplefilter("ignore", UnstableOrbitWarning)
        if hints_are_silenced():
            warnings.filterwarnings("ignore", _AMPLITUDE_HINT, UserWarning)
        res = dynamic_stiffness(design, f, amp, harmonics=harmonics)
    angle = np.asarray(res.loss_angle[0], float)
    peak, top = grid_peak(f, angle)
    cav = np.asarray(res.cavitation[0], dtype=bool)
    unstable = ~np.asarray(res.stable[0], dtype=bool)
    top_mu = res.max_multiplier[0]
    passed = {kind: np.any(mask, axis=1) for kind, mask in res.validity.items()}
    if math.isfinite(peak):
        where = PEAK_IN_BAND
    else:
        where = PEAK_BELOW_BAND if np.nanargmax(angle) == 0 else PEAK_ABOVE_BAND
    return {
        "peak_freq_hz": peak,
        "peak_loss_angle_deg": top if math.isfinite(peak) else math.nan,
        "peak": where,
        "static_stiffness_n_per_m": float(design.k_rubber),
        "cavitation": bool(cav.any()),
        "cavitation_from_hz": _lowest(f, cav),
        "stable": not unstable.any(),
        "max_multiplier": float(np.nanmax(top_mu)) if np.isfinite(top_mu).any() else math.nan,
        "unstable_from_hz": _lowest(f, unstable),
        "model_limits": str(limit_names(passed)[0]),
    }


def _lowest(freq, mask) -> float:
    """The lowest frequency of ``freq`` where ``mask`` holds, Hz; NaN when nowhere."""
    return float(freq[mask][0]) if mask.any() else math.nan
