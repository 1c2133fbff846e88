"""Dynamic stiffness of a mount: linear, one-term (eq. 7) and multi-harmonic (harmonic balance).

The amplitude-dependent results come from
:func:`~mountctl.nonlinear.harmonic_balance.solve_periodic` on the mount's Lur'e plant
(:func:`~mountctl.mount.channels.mount_plant`); the track linearization by harmonic balance
(:func:`harmonic_balance_track_damping`) is defined here, above that solver, and
:func:`linear_track` resolves every track method a linear block accepts.
"""

from __future__ import annotations

import dataclasses
import warnings
from functools import lru_cache

import numpy as np

from .._results import runs
from .._validate import amplitude_grid, frequency_grid, harmonics_count
from ..nonlinear.fourier import sampled_minimum
from ..nonlinear.harmonic_balance import (
    HBOptions,
    hb_options,
    solve_periodic,
)
from ..nonlinear.lure import LurePlant
from ..warnings import (
    HarmonicTruncationWarning,
    _listed,
    warn_cavitation,
    warn_unstable,
    warn_validity,
)
from .block_matrices import hydraulic_matrices
from .cavitation import solve_chamber
from .channels import mount_plant, nonlinear_channels
from .laws import TRACK_ARGUMENTS, TRACK_DAMPING_METHODS, equivalent_damping, track_damping
from .linear import linear_dynamic_stiffness
from .params import HydraulicMount, RubberMount
from .results import DynamicStiffnessResult, check_stiffness
from .rubber import check_rubber

__all__ = [
    "TRACK_METHODS",
    "causal_plant",
    "dynamic_stiffness",
    "harmonic_balance_track_damping",
    "linear_track",
    "min_pressure",
    "nonlinear_dynamic_stiffness",
]


def dynamic_stiffness(
    mount,
    freq,
    amplitude=None,
    harmonics: int | str = 1,
    *,
    rubber: str = "hysteretic",
    reference_frequency: float = 10.0,
    options: HBOptions | None = None,
    harmonic_tolerance: float | None = None,
) -> DynamicStiffnessResult:
    """Dynamic stiffness K* = F_base / X of a mount driven x_top = X sin(2 pi f t), base fixed.

    Parameters
    ----------
    mount : RubberMount or HydraulicMount
    freq : array_like
        Frequencies, Hz (finite, non-empty; > 0 with an amplitude, >= 0 for the linear
        answer).
    amplitude : float, array_like or None
        Input amplitudes X, m (> 0). ``None`` gives the linear answer: the exact hysteretic
        rubber and the small-amplitude limit of the track loss law (laminar Poiseuille
        damping for ``friction="laminar"`` or ``"churchill"``; loss-free for ``"blasius"`` and
        a constant friction factor, whose losses vanish faster than linearly).
    harmonics : int or "auto"
        Harmonics balanced for the nonlinear track (1: the paper's one-term method, eq. 7).
        A linear answer has only the first harmonic, whatever its value. ``"auto"`` raises H
        at each point (1, 3, 5, ... up to
        :data:`~mountctl.nonlinear.harmonic_balance.MAX_AUTO_HARMONICS`) until its
        first-harmonic stiffness changes from H - 2 to H by less than
        ``harmonic_tolerance`` (relative); the result's ``point_harmonics`` holds each
        point's H and ``truncation`` that change (under ``cavitation="model"`` one H for the
        whole grid, the smallest that settles every point).
    rubber : {"hysteretic", "prony", "viscous", "elastic"}
        Rubber model (:mod:`mountctl.mount.rubber`). The default hysteretic K (1 + i eta) is
        exact in the frequency domain and not causal; a causal name gives the linear K* of the
        blocks and of :func:`mountctl.mount.stiffness_tf` with that model (linear results
        only: the harmonic balance uses the hysteretic rubber).
    reference_frequency : float
        Hz, where a causal rubber model equals K (1 + i eta).
    options : HBOptions, optional
        Options of the harmonic-balance solver (amplitude-dependent results only).
    harmonic_tolerance : float, optional
        Relative change of K* from H - 2 to H at which ``harmonics="auto"`` stops (default
        ``options.harmonic_tolerance``, 1e-4 unless set there).

    Returns
    -------
    DynamicStiffnessResult
        ``.complex`` (alias ``.stiffness``) has shape (n_amplitude, n_freq).

    Raises
    ------
    ConvergenceError
        A point without a trustworthy answer (not converged, not finite, not resolved in
        double precision or not dissipative), named.

    Warns
    -----
    HarmonicTruncationWarning
        ``harmonics="auto"``: the points whose balance did not converge at a higher H (they
        keep their last converged H) or whose K* still changes at ``options.max_harmonics``
        (see :func:`~mountctl.nonlinear.harmonic_balance.solve_periodic`; with the vapour
        floor, ``cavitation="model"``, one H for the whole grid: the points still changing at
        ``max_harmonics``).
    ModelValidityWarning
        Once per call and kind of the result's ``.validity`` that any point passes, naming the
        (amplitude in mm, frequency in Hz) points, each kind its own subclass
        (:data:`mountctl.warnings.VALIDITY_WARNINGS`; silence one with
        ``warnings.filterwarnings("ignore", category=...)``): a quasi-steady track off by more
        than 5 % (``QuasiSteadyTrackWarning``, also on a linear result), laminar friction past
        the transition (``LaminarTransitionWarning``), an unsteady track past its Stokes-layer
        limit (``StokesLayerWarning``), a fluid stroke longer than the track
        (``FluidStrokeWarning``) and, under ``cavitation="flag"``, a chamber pressure below
        the vapour pressure (``CavitationWarning``; under ``cavitation="model"`` the chamber's
        pressure has a floor there, :mod:`mountctl.mount.cavitation`, and ``.cavitation``
        marks where it acts).

    Examples
    --------
    >>> from mountctl.mount.presets import yim2002_mount
    >>> m = yim2002_mount()
    >>> lin = dynamic_stiffness(m, [1.0, 10.0, 20.0])
    >>> lin.magnitude.shape, lin.method
    ((1, 3), 'linear')
    >>> hb = dynamic_stiffness(m, [10.0], amplitude=[0.1e-3, 1e-3], harmonics=7)
    >>> hb.method, hb.options.tol
    ('harmonic balance', 1e-10)
    >>> bool(hb.loss_angle[0, 0] > hb.loss_angle[1, 0])  # the larger motion is damped less
    True
    """
    if not isinstance(mount, RubberMount | HydraulicMount):
        raise ValueError(f"mount must be a RubberMount or HydraulicMount, got {mount!r}")
    auto = isinstance(harmonics, str) and harmonics == "auto"
    harmonics = 1 if auto else harmonics_count(harmonics)
    check_rubber(rubber, hysteretic=True)
    if amplitude is None:
        res = linear_dynamic_stiffness(
            mount, freq, rubber=rubber, reference_frequency=reference_frequency
        )
        _warn(res, "dynamic_stiffness")
        return res
    if rubber != "hysteretic":
        raise ValueError(
            f"amplitude-dependent results use the hysteretic rubber, got rubber={rubber!r}: "
            "compare a causal model at its operating point with "
            "stiffness_tf(mount, rubber=..., amplitude=..., frequency=...)"
        )
    if not auto:
        res = _nonlinear_stiffness(mount, freq, amplitude, harmonics, options)
    else:  # the options check the tolerance
        opts = hb_options(options)
        if harmonic_tolerance is not None:
            opts = dataclasses.replace(opts, harmonic_tolerance=harmonic_tolerance)
        if getattr(mount, "cavitation", "flag") == "model":
            res = _auto_harmonics(mount, freq, amplitude, opts)
        else:
            res = _nonlinear_stiffness(mount, freq, amplitude, "auto", opts)
    _warn(res, "dynamic_stiffness")
    return res


def _auto_harmonics(mount, freq, amplitude, options) -> DynamicStiffnessResult:
    """The smallest odd H whose K* changed from H - 2 by less than the options'
    ``harmonic_tolerance`` at every point, up to their ``max_harmonics`` (the chamber with its
    vapour floor, whose solver balances one H for the whole grid)."""
    tol, cap = options.harmonic_tolerance, options.max_harmonics
    prev = _nonlinear_stiffness(mount, freq, amplitude, 1, options)
    for h in range(3, cap + 1, 2):
        res = _nonlinear_stiffness(mount, freq, amplitude, h, options)
        change = np.abs(res.stiffness - prev.stiffness) / np.abs(res.stiffness)
        if np.all(change < tol):
            break
        prev = res
    else:
        ia, jf = np.nonzero(~(change < tol))
        named = [f"X = {1e3 * res.amplitude[i]:g} mm, {res.freq[j]:g} Hz (change "
                 f"{change[i, j]:.3g})" for i, j in zip(ia, jf, strict=True)]  # fmt: skip
        warnings.warn(
            f"dynamic_stiffness (harmonics='auto', the vapour floor's one H for the grid): K* "
            f"still changes by harmonic_tolerance = {tol:g} or more from H = {cap - 2} to "
            f"{cap} (max_harmonics) at {len(named)} point(s): {_listed(named)} (the result "
            "holds H = max_harmonics; its truncation field the change)",
            HarmonicTruncationWarning, stacklevel=3,
        )  # fmt: skip
    return dataclasses.replace(res, truncation=change)


def _warn(res: DynamicStiffnessResult, where: str) -> None:
    """One warning per kind of :attr:`~DynamicStiffnessResult.validity` passed (cavitation:
    under ``cavitation="flag"`` only; the floor models it) and the
    :class:`~mountctl.warnings.UnstableOrbitWarning` of unstable periodic orbits."""
    validity = res.validity
    if getattr(res.mount, "cavitation", "flag") != "flag":
        validity.pop("cavitation")
    for kind, mask in validity.items():
        count = int(np.count_nonzero(mask))
        if count:
            warn_validity(kind, _runs(res, mask), where, stacklevel=4, count=count, runs=True)
    unstable = ~res.stable
    if np.any(unstable):
        warn_unstable(_unstable_points(res, 5), where, stacklevel=4, count=int(unstable.sum()))


def _unstable_points(res: DynamicStiffnessResult, first: int | None = None) -> list[str]:
    """The (amplitude, frequency) points whose periodic orbit is unstable, as text.

    Parameters
    ----------
    res : DynamicStiffnessResult
        An amplitude-dependent result with its Floquet multipliers.
    first : int, optional
        Only the first this many.

    Returns
    -------
    list of str
        ``"X = 2 mm, 45 Hz (fold, multiplier 2.09)"`` per point, amplitude-major.
    """
    ia, jf = np.nonzero(~res.stable)
    ia, jf = ia[:first], jf[:first]
    kind, mu = res.instability, res.floquet_multipliers
    return [
        f"X = {1e3 * res.amplitude[i]:g} mm, {res.freq[j]:g} Hz ({kind[i, j]}, multiplier "
        f"{_multiplier_text(mu[i, j, 0])})"
        for i, j in zip(ia, jf, strict=True)
    ]


def _multiplier_text(mu: complex) -> str:
    """A multiplier as ``-1.31`` (real) or ``0.2+1.1j`` (complex)."""
    if abs(mu.imag) <= 1e-9 * max(abs(mu), 1.0):
        return f"{mu.real:.3g}"
    return f"{mu.real:.3g}{mu.imag:+.3g}j"


def _runs(res: DynamicStiffnessResult, mask, length: str = "mm", scale: float = 1e-3) -> list[str]:
    """The runs of neighbouring frequencies where ``mask``, per amplitude, as text:
    ``"X = 0.1 mm at 6.5-15.5 Hz"`` (``"at 8 Hz"`` for a single point; no amplitude for a
    linear result); the amplitudes in ``length``, ``scale`` metres each."""
    out = []
    for i, row in enumerate(np.asarray(mask, bool)):
        a = res.amplitude[i]
        amp = f"X = {a / scale:g} {length} at " if a > 0 else ""
        out += [amp + run for run in runs(res.freq, row, "Hz")]
    return out


def min_pressure(mount, p_ph, samples=512):
    """Minimum absolute chamber pressure over the cycle, Pa.

    Parameters
    ----------
    mount : HydraulicMount
        The mount (its static chamber pressure, Pa absolute).
    p_ph : array_like, complex, (..., H + 1)
        Phasors of the chamber gauge pressure at harmonics k = 0..H, Pa.
    samples : int
        Time samples over the period.

    Returns
    -------
    ndarray (...)
        Pa, absolute.
    """
    return mount.static_pressure + sampled_minimum(p_ph, samples)


def nonlinear_dynamic_stiffness(
    mount, freq, amplitude, harmonics: int = 1, options: HBOptions | None = None
) -> DynamicStiffnessResult:
    """Amplitude-dependent dynamic stiffness by harmonic balance (see :func:`dynamic_stiffness`).

    The top is driven x_top = X sin(2 pi f t) (phasor -i X), the base is fixed; the stiffness
    is the first harmonic of the force on the base over X.

    Parameters
    ----------
    mount : RubberMount or HydraulicMount
        The mount's parameters (SI units).
    freq : array_like
        Frequencies, Hz (> 0).
    amplitude : float or array_like
        Top displacement amplitudes X, m (> 0).
    harmonics : int
        Harmonics balanced (1: the paper's one-term method, eq. 7).
    options : HBOptions, optional
        Options of the harmonic-balance solver.

    Returns
    -------
    DynamicStiffnessResult

    Warns
    -----
    ModelValidityWarning
        Once per kind of the result's ``.validity`` passed, naming the points (as
        :func:`dynamic_stiffness`).
    """
    res = _nonlinear_stiffness(mount, freq, amplitude, harmonics, options)
    _warn(res, "nonlinear_dynamic_stiffness")
    return res


def _nonlinear_stiffness(mount, freq, amplitude, harmonics, options) -> DynamicStiffnessResult:
    """:func:`nonlinear_dynamic_stiffness` without the cavitation warning."""
    options = hb_options(options)
    f = frequency_grid(freq)
    a = amplitude_grid(amplitude)
    if np.any(f <= 0):
        i = int(np.flatnonzero(f <= 0)[0])
        raise ValueError(
            f"freq[{i}] = {float(f[i]):g} Hz: the harmonic balance needs frequencies > 0 "
            f"(0 Hz, the static stiffness, is the linear answer: amplitude=None)"
        )
    h = harmonics if harmonics == "auto" else harmonics_count(harmonics)
    plant = mount_plant(mount)
    forcing = np.zeros((a.size, f.size, 2), complex)
    forcing[..., 1] = -1j * a[:, None]
    floor = None
    where = lambda i, j: f"X = {1e3 * a[i]:g} mm, {f[j]:g} Hz"  # noqa: E731  (as the warnings)
    if isinstance(mount, HydraulicMount) and mount.cavitation == "model":
        floor = solve_chamber(
            mount_plant, mount, f, forcing, h, options, pressure=1, describe=where,
            linear_of=causal_plant if options.stability else None,
        )  # fmt: skip
        sol = floor
    else:
        linear = causal_plant(mount) if options.stability else None
        sol = solve_periodic(plant, f, forcing, h, options, describe=where, linear=linear)
    x1 = -1j * a[:, None]
    stiffness = sol.z[..., 1, 0] / x1
    if isinstance(mount, HydraulicMount):
        chamber = sol.z[..., 1, 2] / x1
        pressure = sol.z[..., 1, 1] / x1
        pmin = min_pressure(mount, sol.z[..., 1]) if floor is None else floor.min_pressure
    else:
        chamber = np.zeros_like(stiffness)
        pressure = np.zeros_like(stiffness)
        pmin = None
    res = DynamicStiffnessResult(
        mount=mount,
        freq=f,
        amplitude=a,
        stiffness=stiffness,
        chamber_gain=chamber,
        pressure_gain=pressure,
        harmonics=h if floor is not None else int(sol.harmonics),
        method=(
            "linear"
            if plant.n_channels == 0
            else "equivalent damping"
            if sol.equivalent_gain is not None
            else "harmonic balance"
        ),
        force_harmonics=sol.z[..., 0],
        min_pressure=pmin,
        options=sol.options,
        track="nonlinear",
        min_linear_pressure=None if floor is None else floor.min_linear_pressure,
        floquet_multipliers=sol.floquet_multipliers,
        truncation=sol.truncation if h == "auto" else None,
        point_harmonics=sol.point_harmonics if h == "auto" else None,
    )
    return check_stiffness(res, "dynamic_stiffness")


def causal_plant(mount) -> LurePlant | None:
    """The mount's Lur'e plant on its causal block, for the orbits' Floquet multipliers.

    The open block (``track="open"``, base fixed, driven by ``x_top``/``v_top``) with the
    viscous rubber matched at each fundamental frequency
    (:meth:`~mountctl.nonlinear.lure.LurePlant.channel_matrices`): K (1 + i eta) is exact at the
    fundamental, and an unsteady track enters through the blocks' rational fit of its
    Womersley impedance. Cached per parameter set (the last 64).

    Parameters
    ----------
    mount : RubberMount or HydraulicMount
        The mount's parameters.

    Returns
    -------
    LurePlant or None
        None for a rubber mount (linear, with no channel: always stable).
    """
    if not isinstance(mount, HydraulicMount):
        return None
    try:
        return _cached_causal_plant(mount)
    except TypeError:  # an unhashable parameter set
        return _causal_plant(mount)


def _causal_plant(mount: HydraulicMount) -> LurePlant:
    def build(f_ref):
        return hydraulic_matrices(
            mount, track="open", rubber="viscous", reference_frequency=f_ref, base="fixed"
        )

    return LurePlant(
        build, excitation={"x_top": 0, "v_top": 1}, channels=nonlinear_channels(mount),
        outputs=["f_base"],
    )  # fmt: skip


_cached_causal_plant = lru_cache(maxsize=64)(_causal_plant)


def harmonic_balance_track_damping(mount: HydraulicMount, *, amplitude, frequency) -> float:
    """Equivalent track damping of the one-term harmonic balance at one operating point.

    The mount is driven at the top, x_top = X sin(2 pi f t), base fixed; the one-term balance
    gives the chamber amplitude X_c, and eq. (7)'s C_e at X_c is the damping of the
    amplitude-dependent linear mount (``hydraulic_mount(mount, track="harmonic_balance", ...)``).

    Parameters
    ----------
    mount : HydraulicMount
        The mount, without a decoupler.
    amplitude : float
        Top displacement amplitude X, m (> 0).
    frequency : float
        Hz (> 0).

    Returns
    -------
    float
        N s/m, chamber coordinates. Where the chamber cavitates at that point (under
        ``cavitation="model"``: where its vapour floor acts) a :class:`CavitationWarning`
        says that the linear block keeps the chamber linear.
    """
    if amplitude is None or frequency is None:
        raise ValueError("method='harmonic_balance' needs amplitude (m) and frequency (Hz)")
    if mount.decoupler is not None:
        raise ValueError(
            "method='harmonic_balance' linearizes the track alone; a mount with a decoupler "
            "has no single linear equivalent (its plate bottoms out)"
        )
    res = _nonlinear_stiffness(mount, [frequency], [amplitude], 1, None)
    if res.cavitation[0, 0]:  # a linear track damping cannot hold the chamber's floor
        where = "track='harmonic_balance', a linear block"
        warn_cavitation([f"X = {amplitude * 1e3:g} mm, {frequency:g} Hz"], where, stacklevel=5)
    xc = abs(res.chamber_gain[0, 0]) * float(amplitude)
    return float(equivalent_damping(mount, xc, frequency))


TRACK_METHODS = ("open", *TRACK_DAMPING_METHODS, "harmonic_balance")
"""The track options of a linear block: the open channel and every linearization."""


def linear_track(
    mount: HydraulicMount,
    track="small_amplitude",
    *,
    chamber_amplitude: float | None = None,
    frequency: float | None = None,
    amplitude: float | None = None,
):
    """The track of a linear block: ``"open"``, or its linear damping in N s/m.

    Parameters
    ----------
    mount : HydraulicMount
        The mount.
    track : {"open", "small_amplitude", "paper", "equivalent", "harmonic_balance"} or float
        ``"harmonic_balance"``: :func:`harmonic_balance_track_damping` at ``amplitude`` (m) and
        ``frequency`` (Hz); the others: :func:`mountctl.mount.laws.track_damping`.
    chamber_amplitude, frequency, amplitude : float, optional
        The operating point the method reads (an argument it does not read is an error).

    Returns
    -------
    str or float
        ``"open"``, or N s/m in chamber coordinates.
    """
    if isinstance(track, str) and track == "open":
        for name, v in (("chamber_amplitude", chamber_amplitude), ("amplitude", amplitude)):
            if v is not None:
                raise ValueError(f"{name} is not used by track='open': leave it out")
        return "open"
    if isinstance(track, str) and track == "harmonic_balance":
        if chamber_amplitude is not None:
            raise ValueError(
                "chamber_amplitude is not used by track damping method 'harmonic_balance': "
                "leave it out"
            )
        return harmonic_balance_track_damping(mount, amplitude=amplitude, frequency=frequency)
    uses = TRACK_ARGUMENTS.get(track, ()) if isinstance(track, str) else ()
    return track_damping(
        mount,
        track,
        chamber_amplitude=chamber_amplitude,
        frequency=frequency if "frequency" in uses else None,
        amplitude=amplitude,
    )
