"""Warnings of the package's own: a result computed outside the model's validity.

>>> import warnings
>>> from mountctl.warnings import CavitationWarning, warn_cavitation
>>> with warnings.catch_warnings(record=True) as caught:
...     warnings.simplefilter("always")
...     warn_cavitation(["405 rpm", "420 rpm"], "engine_response")
>>> caught[0].category is CavitationWarning, str(caught[0].message)[:40]
(True, 'engine_response: the chamber pressure fa')
"""

from __future__ import annotations

import contextlib
import warnings

__all__ = [
    "VALIDITY_WARNINGS",
    "CavitationWarning",
    "FluidStrokeWarning",
    "LaminarTransitionWarning",
    "ModelValidityWarning",
    "QuasiSteadyTrackWarning",
    "StokesLayerWarning",
    "limits_expected",
    "warn_cavitation",
    "warn_validity",
]


class ModelValidityWarning(UserWarning):
    """A result passes a limit of the model that computed it (the common base of each kind).

    Each kind has its own subclass, so that ``warnings.filterwarnings("ignore",
    category=FluidStrokeWarning)`` silences that kind only and ``category=ModelValidityWarning``
    all of them. The result's ``.validity`` holds one mask per kind.
    """


class CavitationWarning(ModelValidityWarning):
    """The minimum chamber pressure of a result falls below the fluid's vapour pressure.

    The model keeps the fluid incompressible and single-phase, so at those points the real
    mount cavitates (the chamber pressure cannot go below the vapour pressure) and the computed
    force and stiffness are not what a mount would show. The result's ``.cavitation`` marks the
    points; filter the warning with ``warnings.simplefilter("ignore", CavitationWarning)``.
    """


def warn_cavitation(points, where: str, *, stacklevel: int = 3, count: int | None = None) -> None:
    """Warn with a :class:`CavitationWarning` that names the cavitating points.

    Parameters
    ----------
    points : sequence of str
        Descriptions of the cavitating points (``"X = 2 mm, 11.2 Hz"``); nothing is warned
        when it is empty. At most five are named, then their count.
    where : str
        The function that computed them, for the message.
    stacklevel : int
        Passed to :func:`warnings.warn` (3: the caller of the function that calls this).
    count : int, optional
        The number of cavitating points when ``points`` names only the first of them.
    """
    warn_validity("cavitation", points, where, stacklevel=stacklevel + 1, count=count)


def _warn_points(
    points, what: str, category, stacklevel: int, count: int | None, runs: bool = False,
    unit: str = "point(s)",
) -> None:  # fmt: skip
    """Warn ``what`` at the points named (at most five, then how many more); none: no warning.
    With ``runs`` the entries are runs of points (``"X = 1 mm at 9-14 Hz"``), all given, and
    ``count`` the number of points; ``unit`` names what is counted."""
    points = list(points)
    if not points:
        return
    total = len(points) if count is None else int(count)
    shown = _listed(points, len(points) if runs else total)
    warnings.warn(f"{what} at {total} {unit}: {shown}", category, stacklevel=stacklevel)


def _listed(points, total: int | None = None) -> str:
    """The first five of ``points`` joined, then how many more there are of ``total`` (default
    ``len(points)``): ``"a, b, c, d, e and 7 more"``, the listing of every warning."""
    points = list(points)
    more = (len(points) if total is None else int(total)) - 5
    return ", ".join(points[:5]) + (f" and {more} more" if more > 0 else "")


@contextlib.contextmanager
def limits_expected():
    """Ignore the model-limit warnings inside (:class:`ModelValidityWarning`: cavitation and
    every validity kind): code that computes points past the model's limits on purpose and
    reports them itself (a figure's marks, a table's column, one warning of its own). A
    context manager, or a decorator of such a function.

    >>> with limits_expected():
    ...     warn_cavitation(["405 rpm"], "engine_response")  # nothing is shown
    """
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ModelValidityWarning)
        yield


class UnstableOrbitWarning(UserWarning):
    """A periodic solution of a result is unstable: the mount does not stay on it.

    The harmonic balance finds periodic orbits whether they are stable or not. Where an
    orbit's largest Floquet multiplier lies outside the unit circle, a small disturbance grows
    and the mount settles elsewhere: on another periodic orbit (past a fold, multiplier
    through +1, the response jumps), on a period-2 orbit with a subharmonic at half the
    fundamental (period doubling, through -1) or on a quasi-periodic motion (a complex pair).
    The result's ``.stable`` and ``.floquet_multipliers`` mark the points; filter the warning
    with ``warnings.simplefilter("ignore", UnstableOrbitWarning)``.
    """


def warn_unstable(
    points, where: str, *, stacklevel: int = 3, count: int | None = None
) -> None:  # fmt: skip
    """Warn with an :class:`UnstableOrbitWarning` that names the unstable points.

    Parameters
    ----------
    points : sequence of str
        Descriptions of the points with their loss of stability
        (``"X = 2 mm, 45 Hz (period doubling, multiplier -1.3)"``); nothing is warned when it
        is empty. At most five are named, then their count.
    where : str
        The function that computed them, for the message.
    stacklevel : int
        Passed to :func:`warnings.warn`.
    count : int, optional
        The number of unstable points when ``points`` names only the first of them.

    Examples
    --------
    >>> with warnings.catch_warnings(record=True) as caught:
    ...     warnings.simplefilter("always")
    ...     warn_unstable(["X = 2 mm, 45 Hz (fold, multiplier 2.09)"], "dynamic_stiffness")
    >>> caught[0].category.__name__
    'UnstableOrbitWarning'
    """
    _warn_points(
        points,
        f"{where}: the periodic solution is unstable (a Floquet multiplier outside the unit "
        "circle: the mount does not stay on it)",
        UnstableOrbitWarning,
        stacklevel + 1,
        count,
    )


__all__ += ["UnstableOrbitWarning", "warn_unstable"]


class QuasiSteadyTrackWarning(ModelValidityWarning):
    """The quasi-steady track (``track_flow="quasi_steady"``) is off by more than its tolerance.

    The plug-flow track with the steady loss law ignores the oscillating laminar flow's
    impedance (Womersley): its resistance grows and its inertance falls from 4/3 of the plug's
    as the Womersley number a sqrt(omega / nu) grows. Where the first-order change of K* that
    the exact impedance brings exceeds
    :data:`~mountctl.mount.results.QUASI_STEADY_TOLERANCE` of |K*|, the result depends on
    what the model leaves out: compute it with ``track_flow="unsteady"``.
    """


class LaminarTransitionWarning(ModelValidityWarning):
    """Laminar friction (``friction="laminar"``) past the laminar-turbulent transition.

    The track Reynolds number of the first harmonic exceeds
    :data:`~mountctl.mount.results.TRANSITION_REYNOLDS`: the flow is no longer laminar and
    f = 64 / Re underestimates the loss (``friction="churchill"`` covers every regime).
    """


class StokesLayerWarning(LaminarTransitionWarning):
    """The unsteady laminar track (``track_flow="unsteady"``) past its Stokes-layer limit.

    The Stokes-layer Reynolds number U delta / nu exceeds
    :data:`~mountctl.mount.track_flow.STOKES_REYNOLDS_LIMIT`, where oscillating pipe flow
    becomes turbulent in the Stokes layer and Womersley's laminar impedance is doubtful. A
    :class:`LaminarTransitionWarning`: filtering that category silences both.
    """


class FluidStrokeWarning(ModelValidityWarning):
    """The fluid's stroke in the track exceeds the track's length.

    The peak-to-peak fluid displacement in the track, 2 (A_c / A_t) |X_c|, is longer than L_t:
    the fluid slug leaves the track every cycle, so the model's developed plug in a duct of
    length L_t (its mass rho L_t A_c^2 / A_t and its friction over L_t) no longer describes it;
    jets into the chambers and their entry and exit losses set the response.
    """


VALIDITY_WARNINGS = {
    "womersley": (
        QuasiSteadyTrackWarning,
        "the quasi-steady track is off: the oscillating laminar (Womersley) impedance "
        "would move K* by more than 5 % (track_flow='unsteady' computes it)",
    ),
    "transition": (
        LaminarTransitionWarning,
        "the track Reynolds number exceeds 2300 (laminar friction past the transition to "
        "turbulence)",
    ),
    "stokes_layer": (
        StokesLayerWarning,
        "the Stokes-layer Reynolds number exceeds 500 (the unsteady laminar track past its "
        "transition)",
    ),
    "stroke": (
        FluidStrokeWarning,
        "the fluid stroke in the track exceeds the track length (the fluid slug leaves the "
        "track: the plug-flow track does not hold)",
    ),
    "cavitation": (
        CavitationWarning,
        "the chamber pressure falls below the vapour pressure (the mount cavitates, which the "
        "model does not represent)",
    ),
}
"""Kind of a result's ``.validity`` -> (warning class, what passes the limit)."""


def warn_validity(
    kind: str, points, where: str, *, stacklevel: int = 3, count: int | None = None,
    runs: bool = False, unit: str = "point(s)",
) -> None:  # fmt: skip
    """Warn, with the kind's class of :data:`VALIDITY_WARNINGS`, naming the points.

    Parameters
    ----------
    kind : str
        A key of :data:`VALIDITY_WARNINGS` (a key of a result's ``.validity``).
    points : sequence of str
        Descriptions of the points (``"X = 2 mm, 11.2 Hz"``); nothing is warned when it is
        empty. At most five are named, then their count.
    where : str
        The function that computed them, for the message.
    stacklevel : int
        Passed to :func:`warnings.warn`.
    count : int, optional
        The number of points when ``points`` names only the first of them, or runs of them.
    runs : bool
        ``points`` are all the runs of neighbouring points (``"X = 1 mm at 9-14 Hz"``); the
        first five are named, then how many more runs.
    unit : str
        What ``count`` counts, after it in the message: ``"point(s)"``, or the points of a
        result of several mounts and orders, ``"(mount, speed, order) point(s)"``.

    Examples
    --------
    >>> with warnings.catch_warnings(record=True) as caught:
    ...     warnings.simplefilter("always")
    ...     warn_validity("stroke", ["X = 2 mm, 11 Hz"], "dynamic_stiffness")
    >>> caught[0].category.__name__, issubclass(caught[0].category, ModelValidityWarning)
    ('FluidStrokeWarning', True)
    """
    if kind not in VALIDITY_WARNINGS:
        raise ValueError(f"kind must be one of {tuple(VALIDITY_WARNINGS)}, got {kind!r}")
    category, what = VALIDITY_WARNINGS[kind]
    _warn_points(points, f"{where}: {what}", category, stacklevel + 1, count, runs, unit)


class HarmonicTruncationWarning(UserWarning):
    """``harmonics="auto"`` could not show a point's harmonic truncation below the tolerance:
    the balance did not converge at a higher H (the point keeps its last converged H), or the
    first harmonic still changed at ``max_harmonics``. The result's ``point_harmonics`` and
    ``truncation`` hold each point's H and last change (NaN where it has none)."""


__all__ += ["HarmonicTruncationWarning"]
