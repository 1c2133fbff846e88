"""The decoupler plate of a hydraulic mount: a frozen, validated parameter set in SI units.

The cage law that stops the plate at its gap is :func:`mountctl.mount.laws.cage_force`; the
plate's states live in :func:`mountctl.mount.blocks.hydraulic_mount`.
"""

from __future__ import annotations

from dataclasses import dataclass

from .._validate import check_fields, field_rules, nonnegative, positive

__all__ = ["Decoupler"]


@dataclass(frozen=True)
class Decoupler:
    """A floating decoupler plate in parallel with the inertia track.

    The plate or membrane (area ``area``, mass ``mass``) moves within ``+-gap`` in its cage,
    held only by a soft centering stiffness ``stiffness`` (the paper calls the decoupler "a
    flexible membrane"; without it the plate position would be indeterminate, a pole at zero);
    the volume it sweeps passes between the chambers without going through the track. Beyond
    the gap the cage stops it with stiffness ``cage_stiffness`` (smoothly switched, see
    :func:`mountctl.channels.cage_force`). Its own flow path loses ``damping`` (N s/m).

    Parameters
    ----------
    area : float
        Plate area A_d, m^2.
    gap : float
        Free travel to either side, m.
    mass : float
        Plate mass plus entrained fluid, kg.
    stiffness : float
        Centering (membrane) stiffness inside the gap, N/m.
    damping : float
        Linear loss of the plate's flow path, N s/m (on the plate).
    cage_stiffness : float
        Contact stiffness of the cage once the gap is closed, N/m.
    smoothing : float
        Width of the smooth switch at the gap, m (a fraction of ``gap``).
    """

    area: float
    gap: float
    mass: float
    stiffness: float
    damping: float
    cage_stiffness: float
    smoothing: float

    def __post_init__(self):
        rules = field_rules(positive, "area gap mass stiffness cage_stiffness smoothing")
        check_fields(self, {**rules, "damping": nonnegative})
        if self.smoothing >= self.gap:
            raise ValueError(
                f"smoothing ({self.smoothing!r} m) must be a fraction of gap ({self.gap!r} m)"
            )
