"""The decoupler plate of a hydraulic mount: its parameter set (SI units) and its cage law.

The cage stops the plate at its gap (:func:`cage_force`, a smooth dead zone, as a
:class:`~mountctl.nonlinear.static_law.StaticLaw` for the solvers: :func:`cage_law`); the
plate's states live in :func:`mountctl.mount.blocks.hydraulic_mount`.
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass

import numpy as np

from .._fields import checked, field_spec, parameter_set
from ..nonlinear.static_law import StaticLaw

__all__ = ["CageNumbers", "Decoupler", "cage_force", "cage_law", "cage_small_signal_stiffness"]


@parameter_set
@dataclass(frozen=True)
class Decoupler:
    """A floating decoupler plate in parallel with the inertia track.

    The plate or membrane (area ``area``, mass ``mass``) moves within ``+-gap`` in its cage,
    held only by a soft centering stiffness ``stiffness`` (the paper calls the decoupler "a
    flexible membrane"; without it the plate position would be indeterminate, a pole at zero);
    the volume it sweeps passes between the chambers without going through the track. Beyond
    the gap the cage stops it with stiffness ``cage_stiffness`` (smoothly switched, see
    :func:`cage_force`). Its own flow path loses ``damping`` (N s/m).
    """

    area: float = field_spec(
        "m^2", "Plate area A_d (700 mm^2 assumed).", plausible=(1e-7, 0.1), paper_unit="mm^2"
    )
    gap: float = field_spec(
        "m", "Free travel to either side (0.5 mm).", plausible=(0.0, 0.01), paper_unit="mm"
    )
    mass: float = field_spec("kg", "Plate mass plus entrained fluid (10 g).")
    stiffness: float = field_spec(
        "N/m",
        "Centering (membrane) stiffness inside the gap (3 N/mm).",
        plausible=(100.0, 1e9),
        paper_unit="N/mm",
    )
    damping: float = field_spec(
        "N s/m", "Linear loss of the plate's flow path (on the plate).", "nonnegative"
    )
    cage_stiffness: float = field_spec(
        "N/m",
        "Contact stiffness of the cage once the gap is closed (500 N/mm).",
        plausible=(1e3, 1e10),
        paper_unit="N/mm",
    )
    smoothing: float = field_spec(
        "m",
        "Width of the smooth switch at the gap, a fraction of it (0.02 mm).",
        plausible=(0.0, 5e-3),
        paper_unit="mm",
    )

    def __post_init__(self):
        with checked(self):
            if self.smoothing >= self.gap:
                raise ValueError(
                    f"smoothing ({self.smoothing!r} m) must be a fraction of gap ({self.gap!r} m)"
                )


def _smooth_plus(x, width):
    """Smooth max(x, 0): 0.5 (x + sqrt(x^2 + w^2)); tends to 0 for x << -w and to x for x >> w."""
    sqrt = np.sqrt if isinstance(x, np.ndarray | numbers.Real) else _ca_sqrt
    return 0.5 * (x + sqrt(x * x + width * width))


def _ca_sqrt(x):
    import casadi as ca  # heavy; loaded only for symbolic arguments

    return ca.sqrt(x)


def cage_force(decoupler: Decoupler, x_plate):
    """Contact force of the decoupler cage on the plate, N (acts against the plate's motion).

    Parameters
    ----------
    decoupler : Decoupler
        The plate and its cage (gap g, smoothing w, contact stiffness k_c).
    x_plate : float, array or CasADi symbol
        Plate displacement from the centre of the gap, m.

    .. math::

        f = k_c [s(x - g) - s(-x - g)],\\qquad s(y) = \\tfrac12(y + \\sqrt{y^2 + w^2})

    with gap g, smoothing w and contact stiffness k_c: a smooth dead zone, odd and monotone.
    Inside the gap the force is at most about k_c w^2 |x| / (2 (g^2 - x^2)) (its slope at the
    centre, :func:`cage_small_signal_stiffness`, is k_c (1 - g / sqrt(g^2 + w^2))); beyond it
    the force tends to k_c (|x| - g) sign(x).
    """
    return cage_law(decoupler)(x_plate)


@dataclass(frozen=True)
class CageNumbers:
    """The numbers of the cage law (SI units; floats or CasADi scalars).

    Attributes
    ----------
    gap : float
        Half the plate's free travel g, m.
    smoothing : float
        Width w of the smooth contact, m.
    stiffness : float
        Contact stiffness k_c, N/m.
    """

    gap: object
    smoothing: object
    stiffness: object


def _cage_law(kind, x_plate, p: CageNumbers):
    """The cage force of :func:`cage_force` with the numbers of ``p``."""
    return p.stiffness * (
        _smooth_plus(x_plate - p.gap, p.smoothing) - _smooth_plus(-x_plate - p.gap, p.smoothing)
    )


def cage_law(decoupler: Decoupler) -> StaticLaw:
    """The cage force of :func:`cage_force` as a :class:`StaticLaw` (structure ``"cage"``).

    Parameters
    ----------
    decoupler : Decoupler
        The plate and its cage: parameters (gap g in m, smoothing w in m, k_c in N/m).

    Returns
    -------
    StaticLaw
        ``law(x_plate)`` in N, x_plate in m.
    """
    numbers = CageNumbers(decoupler.gap, decoupler.smoothing, decoupler.cage_stiffness)
    return StaticLaw(_cage_law, "cage", numbers)


def cage_small_signal_stiffness(decoupler: Decoupler) -> float:
    """Slope of :func:`cage_force` at the centre of the gap, N/m.

    Parameters
    ----------
    decoupler : Decoupler
        The plate and its cage.

    Returns
    -------
    float
        k_c (1 - g / sqrt(g^2 + w^2)), N/m.
    """
    g, w = decoupler.gap, decoupler.smoothing
    return decoupler.cage_stiffness * (1.0 - g / math.sqrt(g * g + w * w))
