"""The road under the wheels: the time histories a vehicle at constant speed meets.

The front axle is at ``start + speed t``; the rear axle sees the front axle's input delayed by
wheelbase/speed (:func:`axle_delay`). The left and right tracks are either identical (fully
coherent: no roll excitation) or two independent realizations (incoherent at every
wavelength; real roads lie in between, with a coherence that falls with wavenumber, which
ISO 8608 does not specify).
"""

from __future__ import annotations

import numpy as np

from .._validate import _number, finite_output, finite_values, positive

__all__ = ["MPH", "PAPER_SPEED", "axle_delay", "road_inputs"]

MPH = 0.44704
"""One mile per hour in m/s."""

PAPER_SPEED = 18 * MPH
"""The paper's vehicle speed, 18 mph = 8.047 m/s (Section V)."""


def _is_road(obj) -> bool:
    return callable(getattr(obj, "elevation", None))


def axle_delay(wheelbase: float, speed: float) -> float:
    """Time (s) between the front and the rear axle passing the same point: wheelbase/speed.

    Parameters
    ----------
    wheelbase : float
        Distance from the front to the rear axle, m (> 0).
    speed : float
        Vehicle speed, m/s (> 0).

    Returns
    -------
    float
    """
    delay = positive("wheelbase", wheelbase) / positive("speed", speed)
    return finite_output(
        delay, "the axle delay", f"wheelbase {wheelbase!r} m, speed {speed!r} m/s"
    )


def road_inputs(road, time, speed: float, *, wheelbase=None, right=None, start: float = 0.0):
    """Road heights under the wheels of a vehicle at constant speed, m.

    The front axle is at distance ``start + speed t``; the rear axle ``wheelbase`` behind it
    (the same input delayed by :func:`axle_delay`).

    Parameters
    ----------
    road : object with ``elevation(x)``
        The (left) track, e.g. :func:`iso8608_road`, :func:`paper_rough_road`, :class:`Bump`.
    time : array_like
        Time points, s.
    speed : float
        m/s (> 0).
    wheelbase : float, optional
        m. Without it: one input (a quarter car).
    right : "identical" or road, optional
        The right track for a four-wheel vehicle: ``"identical"`` (the same profile: no roll
        input) or an independent road. Needs ``wheelbase``.
    start : float
        Front-axle position at t = 0, m.

    Returns
    -------
    dict of str to ndarray
        ``{"z_road": ...}`` (quarter car), ``{"z_road_front", "z_road_rear"}`` (half car) or
        ``{"z_road_fl", "z_road_fr", "z_road_rl", "z_road_rr"}`` (full vehicle).
    """
    if not _is_road(road):
        raise ValueError(f"road must have an elevation(x) method, got {road!r}")
    t = finite_values(time, "time", "s")
    if t.ndim != 1 or t.size == 0:
        raise ValueError(f"time must be a non-empty 1-D array of times (s), got shape {t.shape}")
    v = positive("speed", speed)
    x0 = _number("start", start)
    if not np.isfinite(x0):
        raise ValueError(f"start must be a finite position (m), got {start!r}")
    with np.errstate(over="ignore"):
        x = x0 + v * t
    finite_output(x, "the front axle's position start + speed time", [("time", t, "s")])
    if wheelbase is None:
        if right is not None:
            raise ValueError("right needs a wheelbase (a four-wheel vehicle): give wheelbase=")
        return {"z_road": road.elevation(x)}
    wb = positive("wheelbase", wheelbase)

    def axles(track):
        return track.elevation(x), track.elevation(x - wb)

    front, rear = axles(road)
    if right is None:
        return {"z_road_front": front, "z_road_rear": rear}
    if isinstance(right, str) and right == "identical":
        rf, rr = front, rear
    elif not isinstance(right, str) and _is_road(right):
        rf, rr = axles(right)
    else:
        raise ValueError(f"right must be 'identical' or a road, got {right!r}")
    return {"z_road_fl": front, "z_road_fr": rf, "z_road_rl": rear, "z_road_rr": rr}
