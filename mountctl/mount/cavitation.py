"""Cavitation as a chamber law: the upper chamber's pressure has a floor at the vapour pressure.

Under ``HydraulicMount(cavitation="model")`` the upper chamber's pressure-volume relation is
linear (the bulge compliance, eq. 6) above the vapour pressure p_v and has a floor at p_v below
it: a vapour volume grows at nearly constant pressure (no gas release, which takes seconds).
With the absolute linear pressure p_lin,abs = p_s + p_lin (static pressure p_s, gauge pressure
of the bulge law p_lin = -F_b / A_c) and its excess over the vapour pressure
s = p_lin,abs - p_v, the chamber's absolute pressure is

.. math::

    p_{abs} = p_v + g(s),\\qquad
    g(s) = \\begin{cases} 0 & s \\le 0 \\\\ s^2 (2w - s) / w^2 & 0 < s < w \\\\
    s & s \\ge w \\end{cases}

a one-sided C1 smoothing of width w (``cavitation_smoothing``): g is exactly linear above
p_v + w, exactly p_v below p_v, monotone, and g(s) <= s (so p_abs >= p_v everywhere). (The
law's floor is set 1e-9 p_s, 0.1 mPa, above p_v, so that a floored pressure summed from its
parts in floating point never rounds below p_v.)

Lur'e form. The open block (:func:`~mountctl.mount.blocks.hydraulic_mount`, ``track="open"``)
outputs the linear gauge pressure ``p_linear`` and takes the law's correction
``dp_cavitation`` = p_abs - p_lin,abs = g(s) - s (Pa; zero above p_v + w, -s below p_v). The
correction enters wherever the bulge force enters (the fluid's acceleration, the decoupler
plate, ``f_base`` and ``p_chamber``):

.. math::

    F_{b,eff} = F_b - A_c \\delta p, \\quad p_{chamber} = -F_{b,eff} / A_c = p_{lin} + \\delta p

The floor limits the chamber's pressure, the bulge's damping included: F_b is the whole bulge
element (stiffness and loss, the loss acting on the chamber's volume rate A_c (v_r - v_c)), and
p_lin = -F_b / A_c is floored as one; the bulge's velocity is not limited. Against a DOP853
integration of that law with a viscous bulge (eta_bulge = 0.3, 3 mm, 11 Hz, on the floor) the
balance of the viscous block agrees to 1.0e-6 (H = 21). A finer model, the bulge wall as its own
coordinate relaxing at p_v while a vapour volume lies between it and the liquid, moves K* by
4.0e-3 there (+0.37 % in |K*|, -0.10 deg) and by 3.1e-4 with Table 3's eta_bulge = 0.077.

The law is not odd, so the harmonic balance carries the mean and every harmonic 0..H
(``harmonics=1``: the mean and the first harmonic). Against a DOP853 integration of the same
law (Table 3 with eta_bulge = 0, 1 and 3 mm, 8, 11 and 14 Hz) the first-harmonic
stiffness errs by at most 7.3e-6 at H = 11, 6.5e-5 at H = 7, 2.1e-3 at H = 3 and 2.0e-2 at
H = 1 (the clipped pressure is far from a sinusoid); the narrow smoothing leaves a sampling
error of about 5e-7 at the default 1024 samples (against four times as many).

>>> import numpy as np
>>> from mountctl.mount.presets import yim2002_mount
>>> law = cavitation_law(yim2002_mount())
>>> p_gauge = np.array([-120e3, -99.025e3, 0.0])  # linear gauge pressures, Pa
>>> (yim2002_mount().static_pressure + p_gauge + law(p_gauge)).round(3).tolist()  # Pa abs
[2300.0, 2300.0, 101325.0]
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from ..nonlinear.fourier import sampled_minimum
from ..nonlinear.harmonic_balance import HBOptions, solve_periodic
from ..nonlinear.lure import Channel
from ..nonlinear.static_law import StaticLaw
from .params import HydraulicMount

__all__ = [
    "CAVITATION_INPUT",
    "CAVITATION_OUTPUT",
    "ChamberSolution",
    "FloorNumbers",
    "cavitation_channel",
    "cavitation_law",
    "chamber_pressure",
    "floor_active",
    "floor_pressure_series",
    "min_floor_pressure",
    "min_linear_pressure",
    "solve_chamber",
]

CAVITATION_INPUT = "dp_cavitation"
"""The open block's input of the floor's pressure correction, Pa."""

CAVITATION_OUTPUT = "p_linear"
"""The open block's output of the linear (bulge-compliance) gauge chamber pressure, Pa."""

_GUARD = 1e-9
"""The floor sits this fraction of the static pressure above p_v (0.1 mPa at 1 atm), so that
a floored pressure summed from its parts in floating point never rounds below p_v."""


def _relu(x):
    """max(x, 0) as 0.5 (x + |x|): exact, and the same code on NumPy and CasADi symbols."""
    return 0.5 * (x + abs(x))


@dataclass(frozen=True)
class FloorNumbers:
    """The numbers of the vapour-pressure floor (Pa; floats or CasADi scalars).

    Attributes
    ----------
    static_pressure : float
        p_s, absolute.
    floor : float
        The floor p_v (plus its guard), absolute.
    smoothing : float
        The width w of the smoothing.
    """

    static_pressure: object
    floor: object
    smoothing: object


def _floor_law(kind, p_linear, p: FloorNumbers):
    """The correction g(s) - s of the module's law with the :class:`FloorNumbers` ``p``.

    With r = max(w - s, 0), r_1 = min(r, w): g(s) - s = max(r - w, 0) - (w - r_1) r_1^2 / w^2,
    which is exactly zero for s >= w (r = 0) and exactly -s for s <= 0.
    """
    w = p.smoothing
    r = _relu(p.floor + w - p.static_pressure - p_linear)
    over = _relu(r - w)
    r1 = r - over
    return over - (w - r1) * r1 * r1 / (w * w)


def cavitation_law(mount: HydraulicMount) -> StaticLaw:
    """The floor's correction dp(p_linear) as a :class:`StaticLaw` (structure ``"vapour_floor"``).

    Parameters
    ----------
    mount : HydraulicMount
        Its ``static_pressure`` p_s, ``vapour_pressure`` p_v (Pa, absolute) and
        ``cavitation_smoothing`` w (Pa) give the law's :class:`FloorNumbers`.

    Returns
    -------
    StaticLaw
        ``law(p_linear)``: Pa from the linear gauge pressure p_linear (Pa); NumPy or CasADi.

    Examples
    --------
    >>> from mountctl.mount.presets import yim2002_mount
    >>> law = cavitation_law(yim2002_mount())
    >>> float(law(-50e3)), float(law(-150e3))  # above p_v + w: none; below p_v: to the floor
    (0.0, 50975.0)
    """
    if not isinstance(mount, HydraulicMount):
        raise ValueError(f"mount must be a HydraulicMount, got {mount!r}")
    floor = mount.vapour_pressure + _GUARD * mount.static_pressure
    return StaticLaw(
        _floor_law,
        "vapour_floor",
        FloorNumbers(mount.static_pressure, floor, mount.cavitation_smoothing),
    )


def chamber_pressure(mount: HydraulicMount, p_linear):
    """Absolute chamber pressure of the law, p_v + g(s), Pa, from the linear gauge pressure.

    Parameters
    ----------
    mount : HydraulicMount
        The mount (static and vapour pressure, smoothing width).
    p_linear : float or array_like
        Linear (bulge-compliance) gauge chamber pressure -F_b / A_c, Pa.

    Returns
    -------
    ndarray
        Pa, absolute, >= ``mount.vapour_pressure``.
    """
    p = np.asarray(p_linear, dtype=float)
    return mount.static_pressure + p + cavitation_law(mount)(p)


def cavitation_channel(mount: HydraulicMount) -> Channel | None:
    """The floor's channel ``dp_cavitation = law(p_linear)`` under ``cavitation="model"``.

    Parameters
    ----------
    mount : HydraulicMount
        The mount.

    Returns
    -------
    Channel or None
        Not odd, small-signal gain 0 (the law is exactly linear about the static pressure);
        ``None`` under ``cavitation="flag"``.
    """
    if mount.cavitation != "model":
        return None
    return Channel(CAVITATION_INPUT, CAVITATION_OUTPUT, cavitation_law(mount), 0.0, False)


def min_linear_pressure(mount: HydraulicMount, p_linear_phasors) -> np.ndarray:
    """Minimum over the cycle of the linear law's absolute pressure p_s + p_lin, Pa.

    Parameters
    ----------
    mount : HydraulicMount
        The mount (its static pressure, Pa absolute).
    p_linear_phasors : array_like, complex, (..., H + 1)
        Phasors of ``p_linear`` at harmonics k = 0..H, Pa.

    Returns
    -------
    ndarray (...)
        Pa, absolute (below the vapour pressure where the floor holds the chamber).
    """
    return mount.static_pressure + sampled_minimum(p_linear_phasors)


def min_floor_pressure(mount: HydraulicMount, p_linear_phasors) -> np.ndarray:
    """Minimum over the cycle of the chamber's absolute pressure under the floor, Pa.

    The law applied to the balanced linear pressure's waveform,
    min_t [p_s + p_lin(t) + dp(p_lin(t))]: the pressure the balance evaluates, >= p_v
    (a truncated Fourier series of the clipped pressure itself would undershoot the floor).

    Parameters
    ----------
    mount : HydraulicMount
        The mount (static and vapour pressure, smoothing width).
    p_linear_phasors : array_like, complex, (..., H + 1)
        Phasors of ``p_linear`` at harmonics k = 0..H, Pa.

    Returns
    -------
    ndarray (...)
        Pa, absolute.
    """
    return mount.static_pressure + sampled_minimum(p_linear_phasors, law=cavitation_law(mount))


def floor_pressure_series(mount: HydraulicMount, p_linear_phasors, samples: int = 256):
    """The chamber's absolute pressure over one period under the floor, Pa.

    The floor law applied sample by sample to the balanced linear pressure's waveform,
    p_s + p_lin(t) + dp(p_lin(t)) (:func:`chamber_pressure`), >= p_v: the waveform the
    balance evaluates. The truncated Fourier series of the floored pressure itself (its
    harmonics 0..H, e.g. ``PeriodicSolution.time_series`` of ``p_chamber``) rings about the
    floor's corner (Gibbs) and dips below p_v.

    Parameters
    ----------
    mount : HydraulicMount
        The mount (static and vapour pressure, smoothing width).
    p_linear_phasors : array_like, complex, (..., H + 1)
        Phasors of ``p_linear`` at harmonics k = 0..H, Pa (``ChamberSolution.p_linear``).
    samples : int
        Time samples over the period, at theta = 2 pi j / samples.

    Returns
    -------
    ndarray (..., samples)
        Pa, absolute.
    """
    ph = np.asarray(p_linear_phasors, dtype=complex)
    k = np.arange(ph.shape[-1])
    theta = 2 * np.pi * np.arange(int(samples)) / int(samples)
    p_lin = np.real(ph @ np.exp(1j * np.outer(k, theta)))
    return chamber_pressure(mount, p_lin)


def floor_active(mount: HydraulicMount, min_linear) -> np.ndarray:
    """Where the floor acts: the linear pressure goes below p_v + w during the cycle.

    That is exactly where the law departs from the linear chamber (its correction is
    non-zero somewhere on the cycle).

    Parameters
    ----------
    mount : HydraulicMount
        The mount (vapour pressure and smoothing width, Pa).
    min_linear : array_like
        :func:`min_linear_pressure`, Pa absolute.

    Returns
    -------
    ndarray of bool
    """
    threshold = mount.vapour_pressure + mount.cavitation_smoothing
    return np.asarray(min_linear) < threshold


@dataclass(frozen=True, eq=False)
class ChamberSolution:
    """The periodic steady state of a plant with a hydraulic mount, and its chamber pressure.

    Attributes
    ----------
    z : ndarray, complex, (n_a, n_f, H + 1, n_z)
        Phasors of the performance outputs (the plant's, in its order).
    p_linear : ndarray, complex, (n_a, n_f, H + 1)
        Phasors of the linear gauge chamber pressure, Pa (the chamber pressure under
        ``cavitation="flag"``).
    min_pressure : ndarray (n_a, n_f)
        Minimum absolute chamber pressure over the cycle, Pa: :func:`min_floor_pressure`
        under ``"model"``, the linear pressure's under ``"flag"``.
    min_linear_pressure : ndarray (n_a, n_f) or None
        :func:`min_linear_pressure` under ``"model"``, Pa absolute; ``None`` under ``"flag"``.
    floor : ndarray of bool (n_a, n_f)
        Under ``"model"``, :func:`floor_active`: the points solved with the floor's channel.
    options : HBOptions
        The solver options.
    equivalent_gain : ndarray or None
        The one-term describing-function gain, where the whole grid was solved with it.
    floquet_multipliers : ndarray, complex (n_a, n_f, n_x), or None
        Floquet multipliers of each orbit, largest modulus first (None when unknown).
    track_velocity : ndarray, complex (n_a, n_f) or None
        First harmonic of the track channel's input ``v_chamber`` (the chamber velocity,
        m/s, chamber coordinates) for a hydraulic mount; None for a rubber mount.
    """

    z: np.ndarray
    p_linear: np.ndarray
    min_pressure: np.ndarray
    min_linear_pressure: np.ndarray | None
    floor: np.ndarray
    options: HBOptions
    equivalent_gain: np.ndarray | None
    floquet_multipliers: np.ndarray | None = None
    track_velocity: np.ndarray | None = None


def solve_chamber(
    plant_of, mount: HydraulicMount, freq, forcing, harmonics: int, options=None, *,
    pressure: int, describe=None, linear_of=None,
) -> ChamberSolution:  # fmt: skip
    """Harmonic balance of a plant with a hydraulic mount, with its chamber's pressure law.

    Under ``cavitation="flag"`` one :func:`~mountctl.nonlinear.harmonic_balance.solve_periodic`.
    Under ``"model"``: where the linear chamber's pressure stays above p_v + w over the cycle
    the floor's correction vanishes identically, so the solution without the floor's channel
    (the plant of the ``"flag"`` mount) is the exact solution with it. The grid is solved
    that way first, and only the points where that solution goes below p_v + w are solved
    again with the floor's channel (mean and all harmonics 0..H, its law not being odd).

    Parameters
    ----------
    plant_of : callable
        ``plant_of(mount) -> LurePlant`` (the plant's channels follow ``mount.cavitation``).
    mount : HydraulicMount or RubberMount
        The mount (a rubber mount has no chamber: its fields are ``None``).
    freq : ndarray (n_f,)
        Fundamental frequencies, Hz (> 0).
    forcing : ndarray, complex, (n_a, n_f, H_f + 1)
        Excitation phasors, as :func:`~mountctl.nonlinear.harmonic_balance.solve_periodic`.
    harmonics : int
        H.
    options : HBOptions, optional
        Solver options.
    pressure : int
        Index of the chamber pressure ``p_chamber`` among the plant's performance outputs.
    describe : callable, optional
        ``describe(i_amplitude, i_freq) -> str`` names a point in error messages.
    linear_of : callable, optional
        ``linear_of(mount) -> LurePlant or None``: the causal state space of the plant for
        the Floquet multipliers (default the plant itself).

    Returns
    -------
    ChamberSolution
    """
    f = np.asarray(freq, dtype=float)
    w = np.asarray(forcing, dtype=complex)
    where = describe or (lambda ia, jf: f"{f[jf]:g} Hz, point {ia}")
    model = isinstance(mount, HydraulicMount) and mount.cavitation == "model"
    flag = dataclasses.replace(mount, cavitation="flag") if model else mount
    lin = (lambda m: None) if linear_of is None else linear_of
    base = solve_periodic(plant_of(flag), f, w, harmonics, options, describe=where,
                          linear=lin(flag))  # fmt: skip
    z, mu = base.z, base.floquet_multipliers
    v_c = base.y[..., 1, 0] if base.y.shape[-1] else None  # the track channel comes first
    if not isinstance(mount, HydraulicMount):  # a rubber mount: no chamber
        none = np.zeros(z.shape[:2], bool)
        return ChamberSolution(
            z, None, None, None, none, base.options, base.equivalent_gain, mu
        )  # fmt: skip
    p_lin = z[..., pressure]
    if not model:
        p_min = mount.static_pressure + sampled_minimum(p_lin)
        return ChamberSolution(
            z, p_lin, p_min, None, np.zeros(p_min.shape, bool), base.options,
            base.equivalent_gain, mu, v_c,
        )  # fmt: skip
    z, p_lin = z.copy(), p_lin.copy()
    floor = floor_active(mount, min_linear_pressure(mount, p_lin))
    ia, jf = np.nonzero(floor)
    if ia.size:
        plant = plant_of(mount)
        cav = [i for i, c in enumerate(plant.channels) if c.input.startswith(CAVITATION_INPUT)]
        sub = solve_periodic(
            plant, f[jf], w[ia, jf][None], harmonics, base.options,
            describe=lambda _, j: where(ia[j], jf[j]), linear=lin(mount),
        )  # fmt: skip
        z[ia, jf] = sub.z[0]
        p_lin[ia, jf] = sub.y[0, :, :, cav[0]]
        v_c = v_c.copy()
        v_c[ia, jf] = sub.y[0, :, 1, 0]
        if mu is not None and sub.floquet_multipliers is not None:
            mu = mu.copy()
            mu[ia, jf] = sub.floquet_multipliers[0]
        else:
            mu = None
    p_min_lin = min_linear_pressure(mount, p_lin)
    return ChamberSolution(
        z=z,
        p_linear=p_lin,
        min_pressure=min_floor_pressure(mount, p_lin),
        min_linear_pressure=p_min_lin,
        floor=floor_active(mount, p_min_lin) | floor,
        options=base.options,
        equivalent_gain=None if ia.size else base.equivalent_gain,
        floquet_multipliers=mu,
        track_velocity=v_c,
    )
