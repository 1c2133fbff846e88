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
    points = list(points)
    if not points:
        return
    total = len(points) if count is None else int(count)
    shown = ", ".join(points[:5]) + (f" and {total - 5} more" if total > 5 else "")
    warnings.warn(
        f"{where}: the chamber pressure falls below the vapour pressure (the mount cavitates, "
        f"which the model does not represent) at {total} point(s): {shown}",
        CavitationWarning,
        stacklevel=stacklevel,
    )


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
