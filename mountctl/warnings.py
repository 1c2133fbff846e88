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

__all__ = ["CavitationWarning", "cavitation_expected", "warn_cavitation"]


class CavitationWarning(UserWarning):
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
    _warn_points(
        points,
        f"{where}: the chamber pressure falls below the vapour pressure (the mount cavitates, "
        "which the model does not represent)",
        CavitationWarning,
        stacklevel + 1,
        count,
    )


def _warn_points(points, what: str, category, stacklevel: int, count: int | None) -> None:
    """Warn ``what`` at the points named (at most five, then their count); none: no warning."""
    points = list(points)
    if not points:
        return
    total = len(points) if count is None else int(count)
    shown = ", ".join(points[:5]) + (f" and {total - 5} more" if total > 5 else "")
    warnings.warn(f"{what} at {total} point(s): {shown}", category, stacklevel=stacklevel)


@contextlib.contextmanager
def cavitation_expected():
    """Ignore :class:`CavitationWarning` inside: a study that computes cavitating points on
    purpose (and marks them itself). A context manager, or a decorator of such a function.

    >>> with cavitation_expected():
    ...     warn_cavitation(["405 rpm"], "engine_response")  # nothing is shown
    """
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", CavitationWarning)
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
