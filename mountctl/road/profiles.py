"""Road profiles as pure functions of distance: random roads and a single bump.

A road is an object with ``elevation(x)``: the height (m, +z up) of the road surface at the
distance ``x`` (m) along it. :class:`HarmonicRoad` is a finite sum of cosines, which
:func:`iso8608_road` fills with the PSD of :mod:`~mountctl.road.iso8608` and random phases
(seeded, repeatable) and :func:`paper_rough_road` scales to the paper's 5 cm; :class:`Bump`
is one raised-cosine bump.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field

import numpy as np

from .._fields import checked, field_spec, parameter_set, spec
from .._validate import _number, finite_values, positive
from .iso8608 import _ISO_BAND, _nearest_class, iso8608_class_value, iso8608_psd

__all__ = ["PAPER_ROUGH_ROAD_RANGE", "Bump", "HarmonicRoad", "iso8608_road", "paper_rough_road"]

PAPER_ROUGH_ROAD_RANGE = 0.05
"""The paper's "rough road profile of 5 cm", read as the elevation range (max - min), m."""

MAX_PLAUSIBLE_RANGE = 1.0
"""Elevation ranges above this (m) warn: a 1 m crest-to-trough road is not driven."""

MAX_ROUGH_ROAD_LENGTH = 100_000.0
"""Longest :func:`paper_rough_road`, m (10 million samples of its 1 cm scaling grid)."""

_CHUNK = 2**20  # elements per block when summing cosines (memory bound, ~8 MB)
_BLOCK = 256  # points per block of the uniform-grid evaluation


def _height(name: str, value) -> float:
    h = _number(name, value)
    if not math.isfinite(h) or h == 0:
        raise ValueError(f"{name} must be finite and non-zero (m), got {value!r}")
    return h


def _uniform(x: np.ndarray) -> bool:
    d = np.diff(x)
    return bool(d[0] > 0 and np.max(np.abs(d - d[0])) <= 1e-9 * d[0])


def _fade(x, fade_in: float):
    """Raised-cosine ramp: 0 for x <= 0, 1 for x >= fade_in."""
    x = np.asarray(x, dtype=float)
    if fade_in == 0.0:
        return (x >= 0).astype(float)
    s = np.clip(x / fade_in, 0.0, 1.0)
    return 0.5 * (1.0 - np.cos(math.pi * s))


@dataclass(frozen=True, eq=False)
class HarmonicRoad:
    """A road profile as a finite sum of cosines, faded in from x = 0.

    .. math::

        z(x) = r(x) \\sum_i a_i \\cos(2\\pi n_i x + \\varphi_i)

    with the raised-cosine ramp r(x) (0 for x < 0, 1 beyond ``fade_in``).

    Attributes
    ----------
    wavenumber : ndarray
        Spatial frequencies n_i, cycle/m.
    amplitude : ndarray
        Amplitudes a_i, m.
    phase : ndarray
        Phases phi_i, rad.
    fade_in : float
        Length of the ramp, m.
    description : str
        How the profile was made (generator, class, seed).
    """

    wavenumber: np.ndarray = field(metadata=spec("cycle/m", "Spatial frequencies n_i.", None))
    amplitude: np.ndarray = field(metadata=spec("m", "Amplitudes a_i.", None))
    phase: np.ndarray = field(metadata=spec("rad", "Phases phi_i.", None))
    fade_in: float = field_spec("m", "Length of the ramp.", "nonnegative", default=0.0)
    description: str = field_spec(
        "-", "How the profile was made (generator, class, seed).", None, default=""
    )

    def __post_init__(self):
        with checked(self):
            self._check_arrays()

    def _check_arrays(self):
        n = finite_values(self.wavenumber, "wavenumber", "cycle/m").ravel()
        a = finite_values(self.amplitude, "amplitude", "m").ravel()
        p = finite_values(self.phase, "phase", "rad").ravel()
        if not (n.shape == a.shape == p.shape) or n.size == 0:
            raise ValueError(
                f"wavenumber, amplitude and phase must be non-empty and of equal length, "
                f"got {n.size}, {a.size}, {p.size}"
            )
        if np.any(n < 0) or np.any(a < 0):
            raise ValueError("wavenumber and amplitude must be non-negative")
        with np.errstate(over="ignore"):
            if not np.isfinite(a.sum()):  # the largest elevation, sum a_i, would overflow
                raise ValueError(
                    f"amplitude sums to {float(a.sum())!r} m (beyond double precision)"
                )
        object.__setattr__(self, "wavenumber", n)
        object.__setattr__(self, "amplitude", a)
        object.__setattr__(self, "phase", p)

    @property
    def variance(self) -> float:
        """Variance of the profile beyond the ramp, sum a_i^2 / 2, m^2."""
        return float(np.sum(self.amplitude**2) / 2)

    def elevation(self, x) -> np.ndarray:
        """Road height z(x), m, at distance(s) ``x`` (m)."""
        x = finite_values(x, "x", "m")
        flat = x.ravel()
        k = 2 * math.pi * self.wavenumber
        if flat.size > 2 * _BLOCK and _uniform(flat):
            out = self._uniform_sum(flat[0], flat[1] - flat[0], flat.size, k)
        else:
            out = np.empty_like(flat)
            step = max(1, _CHUNK // self.wavenumber.size)
            for i in range(0, flat.size, step):
                xs = flat[i : i + step]
                out[i : i + step] = np.cos(np.outer(xs, k) + self.phase) @ self.amplitude
        return (out * _fade(flat, self.fade_in)).reshape(x.shape)

    def _uniform_sum(self, x0, dx, n, k):
        """sum_i a_i cos(k_i x_j + phi_i) on x_j = x0 + j dx, by blocks of exact phasors."""
        steps = np.exp(1j * np.outer(np.arange(_BLOCK) * dx, k))  # (B, n_k)
        coef = self.amplitude * np.exp(1j * self.phase)
        out = np.empty(n)
        for start in range(0, n, _BLOCK):
            m = min(_BLOCK, n - start)
            base = coef * np.exp(1j * k * (x0 + start * dx))
            out[start : start + m] = (steps[:m] @ base).real
        return out

    def scaled(self, factor: float, description: str | None = None) -> HarmonicRoad:
        """The same profile with every amplitude multiplied by ``factor``.

        Parameters
        ----------
        factor : float
            Amplitude factor (> 0, dimensionless).
        description : str, optional
            The new profile's description (default: this one's).
        """
        return HarmonicRoad(
            self.wavenumber,
            self.amplitude * positive("factor", factor),
            self.phase,
            self.fade_in,
            self.description if description is None else description,
        )


@parameter_set
@dataclass(frozen=True)
class Bump:
    """A single raised-cosine bump on a flat road.

    .. math::

        z(x) = \\frac{h}{2}\\left(1 - \\cos\\frac{2\\pi (x - x_0)}{\\ell}\\right),
        \\quad x_0 \\le x \\le x_0 + \\ell, \\qquad 0 \\text{ elsewhere}
    """

    height: float = field_spec(
        "m",
        "Bump height h (negative for a pothole).",
        _height,
        domain="finite, non-zero",
        plausible=(0.0, 1.0),
        paper_unit="mm",
    )
    length: float = field_spec(
        "m", "Bump length l along the road.", plausible=(0.0, 100.0), paper_unit="mm"
    )
    position: float = field_spec("m", "Start of the bump x_0.", "finite", default=5.0)

    def __post_init__(self):
        with checked(self):
            pass

    def elevation(self, x) -> np.ndarray:
        """Road height z(x), m, at distance(s) ``x`` (m); non-finite distances raise.

        Parameters
        ----------
        x : float or array_like
            Distances along the road, m.

        Returns
        -------
        ndarray
            Heights, m, of the shape of ``x``.
        """
        x = finite_values(x, "x", "m")
        s = (x - self.position) / self.length
        inside = (s >= 0) & (s <= 1)
        return np.where(inside, 0.5 * self.height * (1 - np.cos(2 * math.pi * s)), 0.0)


def iso8608_road(
    road_class: str,
    length: float = 200.0,
    *,
    seed: int = 0,
    band=_ISO_BAND,
    waviness: float = 2.0,
    fade_in: float = 5.0,
) -> HarmonicRoad:
    """ISO 8608 random road of a class: a sum of cosines with random phases.

    .. math::

        z(x) = \\sum_i \\sqrt{2 G_d(n_i) \\Delta n} \\cos(2\\pi n_i x + \\varphi_i),
        \\qquad n_i = i \\Delta n,\\ \\Delta n = 1/\\text{length}

    over the spatial frequencies n_i in ``band``, phases phi_i uniform on [0, 2 pi) drawn
    from ``numpy.random.default_rng(seed)``. Each cosine carries the PSD's power in its bin,
    so the one-sided PSD of the profile is G_d(n) and its variance
    G_d(n_0) n_0^2 (1/n_lo - 1/n_hi) for w = 2. The profile repeats after ``length``.

    Parameters
    ----------
    road_class : str
        ``"A"`` (very good) to ``"H"`` (very poor), see :func:`iso8608_class_value`.
    length : float
        Road length, m: sets the frequency spacing 1/length (use at least the distance driven).
    seed : int
        Seed of the random phases.
    band : (float, float)
        Spatial-frequency band, cycle/m. Default: ISO 8608's classification band 0.011-2.83
        cycle/m (wavelengths 91 m to 0.35 m; at 18 mph, 0.09 to 23 Hz).
    waviness : float
        PSD exponent w (ISO 8608: 2).
    fade_in : float
        Ramp length at the start, m.

    Returns
    -------
    HarmonicRoad
    """
    length = positive("length", length)
    lo, hi = (positive("band[0]", band[0]), positive("band[1]", band[1]))
    if hi <= lo:
        raise ValueError(f"band must be increasing (cycle/m), got {band!r}")
    dn = 1.0 / length
    i = np.arange(math.ceil(lo / dn), math.floor(hi / dn) + 1)
    if i.size < 2:
        raise ValueError(f"length {length} m is too short for the band {band!r} cycle/m")
    n = i * dn
    amp = np.sqrt(2.0 * iso8608_psd(n, road_class, waviness) * dn)
    rng = np.random.default_rng(seed)
    phase = rng.uniform(0.0, 2 * math.pi, n.size)
    return HarmonicRoad(
        n,
        amp,
        phase,
        fade_in,
        f"ISO 8608 class {road_class.upper()}, w = {waviness:g}, band {lo:g}-{hi:g} cycle/m, "
        f"length {length:g} m, seed {seed}",
    )


def paper_rough_road(
    length: float = 200.0,
    *,
    seed: int = 2002,
    elevation_range: float = PAPER_ROUGH_ROAD_RANGE,
    band=(0.1, _ISO_BAND[1]),
    fade_in: float = 5.0,
) -> HarmonicRoad:
    """The paper's "typical rough road profile of 5 cm" (Yim et al., Section V), made definite.

    The paper gives only "5 cm" and the speed (18 mph). We read the 5 cm as the **elevation
    range** of the profile, crest to trough (max - min over ``length``): the number one reads
    off a plotted profile, and the only reading that fixes a random road's severity with one
    length. The profile is an ISO 8608 random road (waviness 2) restricted to the wavelengths
    that excite a car at 18 mph, 10 m to 0.35 m (0.1-2.83 cycle/m, 0.8-23 Hz: body bounce,
    engine bounce on the mounts near 11 Hz, wheel hop), so that the 5 cm is not spent on
    undulations too long to shake anything; it is scaled so that max - min over
    ``0 <= x <= length`` equals ``elevation_range`` exactly. For the default seed this is an
    ISO class D (poor) road by its G_d(n_0) (``HarmonicRoad.description`` gives the value).

    Parameters
    ----------
    length : float
        Road length, m (200 m: 25 s at 18 mph).
    seed : int
        Seed of the phases.
    elevation_range : float
        Max - min of the profile, m (0.05); over ``MAX_PLAUSIBLE_RANGE`` it warns (a
        value in mm or cm).
    band : (float, float)
        Spatial-frequency band, cycle/m.
    fade_in : float
        Ramp length, m.

    Returns
    -------
    HarmonicRoad
    """
    rng_value = positive("elevation_range", elevation_range)
    if rng_value > MAX_PLAUSIBLE_RANGE:
        warnings.warn(
            f"paper_rough_road: elevation_range = {elevation_range!r} m is over "
            f"{MAX_PLAUSIBLE_RANGE:g} m, not a road: it looks like mm ({elevation_range!r} mm "
            f"= {rng_value * 1e-3:g} m) or cm ({rng_value * 1e-2:g} m); the paper's road is "
            "0.05 m",
            UserWarning,
            stacklevel=2,
        )
    if positive("length", length) > MAX_ROUGH_ROAD_LENGTH:
        raise ValueError(
            f"length = {length!r} m is over the limit of {MAX_ROUGH_ROAD_LENGTH:g} m "
            "(the profile is scaled on a 1 cm grid over its length)"
        )
    base = iso8608_road("A", length, seed=seed, band=band, fade_in=fade_in)
    x = np.linspace(0.0, length, int(length / 0.01) + 1)
    z = base.elevation(x)
    factor = rng_value / (z.max() - z.min())
    g0 = iso8608_class_value("A") * factor**2
    cls = _nearest_class(g0)
    return base.scaled(
        factor,
        f"paper rough road: range {elevation_range * 100:g} cm over {length:g} m, ISO 8608 "
        f"shape w = 2, band {band[0]:g}-{band[1]:g} cycle/m, G_d(n0) = {g0 * 1e6:.0f}e-6 m^3 "
        f"(class {cls}), seed {seed}",
    )
