"""The nonlinear channels of a hydraulic mount, for the harmonic-balance and time-domain solvers.

The open hydraulic block (``hydraulic_mount(params, track="open")``, read without
python-control as :func:`~mountctl.mount.block_matrices.hydraulic_matrices`) is the linear part
of a Lur'e system (:func:`mount_plant`); each :class:`Channel` names a block output it reads and a
block input it drives, with the static law between them:

* the inertia track: ``f_track = loss_force(v_chamber)`` (eq. 5 in chamber coordinates);
* the decoupler cage, if any: ``f_cage = cage_force(x_plate)``: zero inside the free gap,
  a stiff contact beyond it, switched smoothly (width ``Decoupler.smoothing``) so that Newton
  stays well-posed;
* the chamber's vapour-pressure floor under ``cavitation="model"``:
  ``dp_cavitation = law(p_linear)`` (:mod:`mountctl.mount.cavitation`; not odd).

Every law is a :class:`~mountctl.nonlinear.static_law.StaticLaw` (the friction model or the
cage as its structure, the mount's numbers as its parameters) and works on NumPy arrays and on
CasADi symbols.
"""

from __future__ import annotations

import dataclasses
from functools import lru_cache

from ..nonlinear.lure import Channel, LurePlant
from .block_matrices import hydraulic_matrices, rubber_matrices
from .cavitation import cavitation_channel
from .laws import cage_law, cage_small_signal_stiffness, track_damping, track_law
from .params import HydraulicMount, RubberMount
from .track_flow import track_elements

__all__ = [
    "Channel",
    "block_channels",
    "mount_plant",
    "nonlinear_channels",
]


def nonlinear_channels(mount: HydraulicMount) -> list[Channel]:
    """The nonlinear channels of a hydraulic mount's open block, in block input order.

    Parameters
    ----------
    mount : HydraulicMount
        The mount's parameters.

    Returns
    -------
    list of Channel
        The track (``f_track`` from ``v_chamber``, the loss force of eq. 5 in chamber
        coordinates, N), with a decoupler the cage (``f_cage`` from ``x_plate``, N) and, under
        ``cavitation="model"``, the chamber's vapour-pressure floor (``dp_cavitation`` from
        ``p_linear``, Pa, :mod:`mountctl.mount.cavitation`).
    """
    if not isinstance(mount, HydraulicMount):
        raise ValueError(f"mount must be a HydraulicMount, got {mount!r}")
    out = [Channel("f_track", "v_chamber", track_law(mount), track_damping(mount), True)]
    if mount.decoupler is not None:
        d = mount.decoupler
        out.append(Channel("f_cage", "x_plate", cage_law(d), cage_small_signal_stiffness(d), True))
    cavitation = cavitation_channel(mount)
    if cavitation is not None:
        out.append(cavitation)
    return out


def block_channels(mount, name: str) -> list[Channel]:
    """The nonlinear channels of a mount block named ``name`` inside an interconnection.

    Interconnections prefix a mount's open signals with its block name (``f_track_<name>``,
    ``v_chamber_<name>``, ``f_cage_<name>``, ``x_plate_<name>``); a rubber mount has none.

    Parameters
    ----------
    mount : RubberMount or HydraulicMount
        The mount's parameters.
    name : str
        The mount block's name in the interconnection.

    Returns
    -------
    list of Channel

    Examples
    --------
    >>> from mountctl.mount.presets import yim2002_mount
    >>> [c.input for c in block_channels(yim2002_mount(), "front")]
    ['f_track_front']
    """
    if not isinstance(mount, HydraulicMount):
        return []
    return [c.renamed(name) for c in nonlinear_channels(mount)]


def mount_plant(mount) -> LurePlant:
    """Lur'e plant of a mount driven at the top (x_top, v_top), base fixed.

    Plants are cached per parameter set (the last 64), since building one (three state-space
    builds and the affine check of :class:`LurePlant`) costs more than a one-term map.

    Parameters
    ----------
    mount : RubberMount or HydraulicMount
        The mount's parameters (SI units).

    Returns
    -------
    LurePlant
        Excited by the top displacement; performance outputs ``f_base`` (N) and, for a
        hydraulic mount, ``p_chamber`` (Pa) and ``x_chamber`` (m).
    """
    try:
        return _cached_plant(mount)
    except TypeError:  # an unhashable parameter set
        return _mount_plant(mount)


@lru_cache(maxsize=64)
def _cached_plant(mount) -> LurePlant:
    return _mount_plant(mount)


def _mount_plant(mount) -> LurePlant:
    if isinstance(mount, HydraulicMount):
        # an unsteady track: the plug-flow block and the exact impedance at every harmonic
        plug = dataclasses.replace(mount, track_flow="quasi_steady")
        return LurePlant(
            lambda f_ref: hydraulic_matrices(
                plug, track="open", rubber="viscous", reference_frequency=f_ref
            ),
            excitation={"x_top": 0, "v_top": 1},
            channels=nonlinear_channels(mount),
            outputs=["f_base", "p_chamber", "x_chamber"],
            elements=track_elements(mount),
        )
    if isinstance(mount, RubberMount):
        return LurePlant(
            lambda f_ref: rubber_matrices(mount, rubber="viscous", reference_frequency=f_ref),
            excitation={"x_top": 0, "v_top": 1},
            channels=[],
            outputs=["f_base"],
        )
    raise ValueError(f"mount must be a RubberMount or HydraulicMount, got {mount!r}")
