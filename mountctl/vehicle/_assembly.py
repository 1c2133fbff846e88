"""Private helpers shared by the vehicle builders: mount blocks and their open channels."""

from __future__ import annotations

import control as ct

from ..blocks import mount_block
from ..channels import nonlinear_channels
from ..params import Engine, HydraulicMount, RubberMount

__all__: list[str] = []


def engine_mass(engine) -> float:
    """The mass (kg) of an :class:`~mountctl.params.Engine` or a plain number."""
    if isinstance(engine, Engine):
        return engine.mass
    if isinstance(engine, int | float) and not isinstance(engine, bool) and engine > 0:
        return float(engine)
    raise ValueError(f"engine must be an Engine or a positive mass (kg), got {engine!r}")


def check_mount(mount, what: str = "mount"):
    if not isinstance(mount, HydraulicMount | RubberMount):
        raise ValueError(f"{what} must be a HydraulicMount or RubberMount, got {mount!r}")
    return mount


def mount_system(mount, name: str, *, track, rubber, reference_frequency) -> ct.StateSpace:
    """The LTI two-port of a mount, named ``name``."""
    check_mount(mount)
    kwargs = {"name": name, "rubber": rubber, "reference_frequency": reference_frequency}
    if isinstance(mount, HydraulicMount):
        kwargs["track"] = track
    return mount_block(mount, **kwargs)


def is_open(mount, track) -> bool:
    return isinstance(mount, HydraulicMount) and isinstance(track, str) and track == "open"


def open_signals(mount, name: str, track):
    """(inplist, inputs, outlist, outputs) exposing a mount's open nonlinear channels.

    Channel ``c`` of mount ``name`` becomes the vehicle input ``{c.input}_{name}`` and output
    ``{c.output}_{name}`` (e.g. ``f_track_mount`` and ``v_chamber_mount``).
    """
    if not is_open(mount, track):
        return [], [], [], []
    chans = nonlinear_channels(mount)
    return (
        [f"{name}.{c.input}" for c in chans],
        [f"{c.input}_{name}" for c in chans],
        [f"{name}.{c.output}" for c in chans],
        [f"{c.output}_{name}" for c in chans],
    )
