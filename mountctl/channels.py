"""The nonlinear channels of a hydraulic mount, for the harmonic-balance and time-domain solvers.

The open hydraulic block (``hydraulic_mount(params, track="open")``) is the linear part of a
Lur'e system; each :class:`Channel` names a block output it reads and a block input it drives,
with the static law between them:

* the inertia track: ``f_track = loss_force(v_chamber)`` (eq. 5 in chamber coordinates);
* the decoupler cage, if any: ``f_cage = cage_force(x_plate)``: zero inside the free gap,
  a stiff contact beyond it, switched smoothly (width ``Decoupler.smoothing``) so that Newton
  stays well-posed.

Every law works on NumPy arrays and on CasADi symbols.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from functools import partial

import numpy as np

from .params import Decoupler, HydraulicMount
from .track import loss_force, track_damping

__all__ = [
    "Channel",
    "cage_force",
    "cage_small_signal_stiffness",
    "first_harmonic_gain",
    "nonlinear_channels",
]


@dataclass(frozen=True)
class Channel:
    """One nonlinear feedback channel: ``block.<input> = law(block.<output>)``.

    Attributes
    ----------
    input : str
        Block input driven by the law (``"f_track"``, ``"f_cage"``), N.
    output : str
        Block output the law reads (``"v_chamber"`` in m/s, ``"x_plate"`` in m).
    law : callable
        The static law, NumPy or CasADi.
    small_signal_gain : float
        d law / d output at zero (the linear closure of the closed blocks).
    odd : bool
        The law is odd, law(-y) = -law(y) (enables the half-wave symmetric solver).
    """

    input: str
    output: str
    law: Callable
    small_signal_gain: float
    odd: bool = False


def first_harmonic_gain(law, amplitude, samples: int = 1024):
    """First-harmonic gain of an odd static law, (1/(pi V)) int law(V sin t) sin t dt.

    Periodic trapezoid over ``samples`` points, broadcast over the amplitudes ``V``.
    """
    v = np.asarray(amplitude, dtype=float)
    s = np.sin(2 * math.pi * np.arange(samples) / samples)
    return 2.0 * np.mean(law(v[..., None] * s) * s, axis=-1) / v


def _smooth_plus(x, width):
    """Smooth max(x, 0): 0.5 (x + sqrt(x^2 + w^2)); tends to 0 for x << -w and to x for x >> w."""
    sqrt = np.sqrt if isinstance(x, np.ndarray | float | int) else _ca_sqrt
    return 0.5 * (x + sqrt(x * x + width * width))


def _ca_sqrt(x):
    import casadi as ca

    return ca.sqrt(x)


def cage_force(decoupler: Decoupler, x_plate):
    """Contact force of the decoupler cage on the plate, N (acts against the plate's motion).

    .. math::

        f = k_c [s(x - g) - s(-x - g)],\\qquad s(y) = \\tfrac12(y + \\sqrt{y^2 + w^2})

    with gap g, smoothing w and contact stiffness k_c: a smooth dead zone, odd and monotone.
    Inside the gap the force is at most about k_c w^2 |x| / (2 (g^2 - x^2)) (its slope at the
    centre, :func:`cage_small_signal_stiffness`, is k_c (1 - g / sqrt(g^2 + w^2))); beyond it
    the force tends to k_c (|x| - g) sign(x).
    """
    g, w, k = decoupler.gap, decoupler.smoothing, decoupler.cage_stiffness
    return k * (_smooth_plus(x_plate - g, w) - _smooth_plus(-x_plate - g, w))


def cage_small_signal_stiffness(decoupler: Decoupler) -> float:
    """Slope of :func:`cage_force` at the centre of the gap, N/m."""
    g, w = decoupler.gap, decoupler.smoothing
    return decoupler.cage_stiffness * (1.0 - g / math.sqrt(g * g + w * w))


def nonlinear_channels(mount: HydraulicMount) -> list[Channel]:
    """The nonlinear channels of a hydraulic mount's open block, in block input order."""
    if not isinstance(mount, HydraulicMount):
        raise ValueError(f"mount must be a HydraulicMount, got {mount!r}")
    out = [Channel("f_track", "v_chamber", partial(loss_force, mount), track_damping(mount), True)]
    if mount.decoupler is not None:
        d = mount.decoupler
        out.append(
            Channel(
                "f_cage", "x_plate", partial(cage_force, d), cage_small_signal_stiffness(d), True
            )
        )
    return out
