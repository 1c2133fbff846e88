"""Private helpers shared by the vehicle builders: mount blocks and their open channels."""

from __future__ import annotations

import control as ct

from ..mount.blocks import mount_block
from ..mount.channels import nonlinear_channels
from ..mount.params import Engine, HydraulicMount, RubberMount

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


def add_wheel_corner(parts: dict, corner, suffix: str, *, z: str, v: str, f: str) -> None:
    """Add an unsprung mass, its suspension and its tyre under a body point.

    ``parts`` holds the lists ``systems, connections, gravity, inplist, inputs, outlist,
    outputs`` of an interconnection being built; ``z``, ``v``, ``f`` are the body point's
    displacement and velocity outputs and its force input. Adds the input ``z_road_<suffix>``
    and the outputs ``z_wheel_, a_wheel_, suspension_travel_, tyre_deflection_, f_tyre_``
    with that suffix.
    """
    from .blocks import point_mass, spring_damper, tyre_spring

    w, s, t = f"wheel_{suffix}", f"susp_{suffix}", f"tyre_{suffix}"
    parts["systems"] += [
        point_mass(corner.unsprung_mass, name=w),
        spring_damper(corner.k_suspension, corner.c_suspension, name=s),
        tyre_spring(corner.k_tyre, name=t),
    ]
    parts["connections"] += [
        [f"{s}.x_top", z],
        [f"{s}.v_top", v],
        [f"{s}.x_base", f"{w}.z"],
        [f"{s}.v_base", f"{w}.v"],
        [f"{t}.x_wheel", f"{w}.z"],
        [f, f"{s}.f_top"],
        [f"{w}.f", f"{s}.f_base", f"{t}.f_wheel"],
    ]
    parts["gravity"].append(f"{w}.g")
    parts["inplist"].append([f"{t}.x_road"])
    parts["inputs"].append(f"z_road_{suffix}")
    parts["outlist"] += [f"{w}.z", f"{w}.a", f"{s}.travel", f"{t}.deflection", f"{t}.f_wheel"]
    parts["outputs"] += [
        f"z_wheel_{suffix}",
        f"a_wheel_{suffix}",
        f"suspension_travel_{suffix}",
        f"tyre_deflection_{suffix}",
        f"f_tyre_{suffix}",
    ]
