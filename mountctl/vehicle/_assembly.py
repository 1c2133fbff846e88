"""Private helpers shared by the vehicle builders and solvers: wheel corners, open channels.

A mount block named ``name`` with ``track="open"`` leaves its nonlinear channels
(:func:`mountctl.mount.channels.block_channels`) as the vehicle's input ``f_track_<name>`` and
output ``v_chamber_<name>`` (with a decoupler also ``f_cage_<name>`` and ``x_plate_<name>``).
"""

from __future__ import annotations

from collections.abc import Sequence
from types import MappingProxyType

import control as ct
import numpy as np

from ..bodies import point_mass, spring_damper, tyre_spring
from ..mount.channels import block_channels, nonlinear_channels
from ..mount.params import HydraulicMount, RubberMount

__all__: list[str] = []

_TRACK_INPUT = "f_track"  # the track channel's block input, present on every open mount
_CHANNEL_INPUTS = (_TRACK_INPUT, "f_cage", "dp_cavitation")  # block inputs of open channels


def crank_axis_block(axis, *, name: str = "crank") -> ct.StateSpace:
    """Static block between a torque about the crank axis n and a 6-DOF body's CG.

    Inputs ``torque`` (N m), the body's rotations ``rx, ry, rz`` (rad), their accelerations
    ``ddrx, ddry, ddrz`` (rad/s^2) and the roll and pitch of the body it sits on,
    ``roll_base, pitch_base`` (rad); outputs the moments ``mx, my, mz = n torque`` (N m),
    ``roll = n . r`` (rad, the rotation about the crank axis), ``roll_acc`` (rad/s^2) and
    ``relative_roll = n . (r - r_base)`` (rad, what the mounts see).
    """
    n = np.asarray(axis, dtype=float)
    d = np.zeros((6, 9))
    d[:3, 0] = n
    d[3, 1:4] = n
    d[4, 4:7] = n
    d[5, 1:4] = n
    d[5, 7:9] = -n[:2]
    return ct.ss(
        np.zeros((0, 0)), np.zeros((0, 9)), np.zeros((6, 0)), d,
        inputs=["torque", "rx", "ry", "rz", "ddrx", "ddry", "ddrz", "roll_base", "pitch_base"],
        outputs=["mx", "my", "mz", "roll", "roll_acc", "relative_roll"], name=name,
    )  # fmt: skip


def mount_layout(powertrain) -> MappingProxyType:
    """The mounts of a powertrain as the vehicle builders record them.

    ``{name: (position, orientation, parameters)}``: the position relative to the powertrain
    CG (m), the rotation from mount to vehicle axes, the mount's stiffness or parameter set.
    """
    return MappingProxyType(
        {m.name: (m.position, m.orientation, m.stiffness) for m in powertrain.mounts}
    )


def mount_list(mount, n: int, what: str = "mount") -> list:
    """``n`` mount parameter sets: ``mount`` repeated, or a sequence of ``n`` of them."""
    if isinstance(mount, Sequence) and not isinstance(mount, str):
        mounts = list(mount)
        if len(mounts) != n:
            raise ValueError(f"{what}: {n} mounts needed, got {len(mounts)}")
        labels = [f"{what}[{i}]" for i in range(n)]
    else:
        mounts, labels = [mount] * n, [what] * n
    for m, label in zip(mounts, labels, strict=True):
        if not isinstance(m, HydraulicMount | RubberMount):
            raise ValueError(f"{label} must be a HydraulicMount or RubberMount, got {m!r}")
    return mounts


def is_open(mount, track) -> bool:
    """Whether a mount block built with ``track`` leaves its nonlinear channels open."""
    return isinstance(mount, HydraulicMount) and isinstance(track, str) and track == "open"


def open_signals(mount, name: str, track, suffix: str | None = None):
    """(inplist, inputs, outlist, outputs) exposing a mount's open nonlinear channels.

    Channel ``c`` of the block ``name`` becomes the vehicle input and output of
    ``c.renamed(suffix)`` (``suffix`` defaults to the block name: e.g. ``f_track_mount`` and
    ``v_chamber_mount``).
    """
    if not is_open(mount, track):
        return [], [], [], []
    chans = nonlinear_channels(mount)
    named = block_channels(mount, name if suffix is None else suffix)
    return (
        [f"{name}.{c.input}" for c in chans],
        [c.input for c in named],
        [f"{name}.{c.output}" for c in chans],
        [c.output for c in named],
    )


def add_mount_signals(
    parts: dict, block, mount, track, *, pressure: str, suffix: str | None = None
) -> None:
    """Expose a mount block's own outputs and open channels in an interconnection being built.

    ``parts`` holds the lists ``inplist, inputs, outlist, outputs``; ``block`` is the mount's
    system, named as in the interconnection, and ``suffix`` (default: that name) names its
    signals. Adds the chamber pressure as the output ``pressure`` (hydraulic mounts, Pa), the
    decoupler plate position as ``x_plate_<suffix>`` (a closed cage, m) and the open channels
    of :func:`open_signals`.
    """
    name, labels = block.name, block.output_labels
    suffix = name if suffix is None else suffix
    if "p_chamber" in labels:
        parts["outlist"].append(f"{name}.p_chamber")
        parts["outputs"].append(pressure)
    ch_in, ch_inputs, ch_out, ch_outputs = open_signals(mount, name, track, suffix)
    if "x_plate" in labels and not ch_out:
        parts["outlist"].append(f"{name}.x_plate")
        parts["outputs"].append(f"x_plate_{suffix}")
    parts["inplist"] += [[s] for s in ch_in]
    parts["inputs"] += ch_inputs
    parts["outlist"] += ch_out
    parts["outputs"] += ch_outputs


def open_channel_inputs(system) -> list[str]:
    """The inputs of ``system`` that are open mount channels (``f_track_<mount>`` ...)."""
    prefixes = tuple(f"{p}_" for p in _CHANNEL_INPUTS)
    return [s for s in system.input_labels if s.startswith(prefixes)]


def open_mount_names(system) -> list[str]:
    """Names of the mount blocks whose channels ``system`` leaves open, in input order."""
    prefix = f"{_TRACK_INPUT}_"
    return [s[len(prefix) :] for s in system.input_labels if s.startswith(prefix)]


def mount_record(mounts: dict) -> dict:
    """``{"mounts": ...}`` for a vehicle's ``params``: its mount parameter sets by block name.

    Every builder records the mounts it puts into a system, whatever the track, so that both
    time simulations find them: the nonlinear laws of the open mounts and the track flow of
    every hydraulic one (:meth:`~mountctl.vehicle.VehicleResponseData.track_flow`). A
    powertrain mount given by its numeric stiffnesses has no parameter set and is left out.
    """
    return {
        "mounts": {n: m for n, m in mounts.items() if isinstance(m, HydraulicMount | RubberMount)}
    }


def vehicle_parts(body) -> dict:
    """The lists of an interconnection being built around the body block ``body``.

    ``systems`` (the body), ``connections``, ``gravity`` (the body's ``g``), ``inplist``,
    ``inputs``, ``outlist`` and ``outputs``: filled in place by the builders,
    :func:`add_wheel_corner` and :func:`add_mount_signals`, closed by :func:`vehicle_system`.
    """
    parts = {k: [] for k in ("systems", "connections", "gravity", "inplist", "inputs")}
    parts.update(outlist=[], outputs=[])
    parts["systems"].append(body)
    parts["gravity"].append(f"{body.name}.g")
    return parts


def vehicle_system(parts: dict, name: str, params: dict) -> ct.StateSpace:
    """The vehicle's interconnection of the blocks and signals gathered in ``parts``.

    ``parts`` holds the lists ``systems, connections, inplist, inputs, outlist, outputs`` of
    ``ct.interconnect``; the blocks' outputs that no connection uses are left unused on
    purpose (``check_unused=False``). ``params`` is recorded as the system's ``params``.
    """
    return ct.interconnect(
        parts["systems"],
        connections=parts["connections"],
        inplist=parts["inplist"],
        inputs=parts["inputs"],
        outlist=parts["outlist"],
        outputs=parts["outputs"],
        name=name,
        check_unused=False,
        params=params,
    )


def mount_connections(
    block: str, top: str, top_point: str, base: str, base_point: str, axes=None
) -> list:
    """The connections of a mount block between a point of one body and a point of another.

    Parameters
    ----------
    block : str
        The mount block's name.
    top, base : str
        The names of the bodies on the mount's top and base.
    top_point, base_point : str
        The point names on those bodies.
    axes : sequence of str, optional
        ``None`` for a one-axis mount (signals ``x_top, v_top, f_top``, ...) between vertical
        points (``z_p, v_p, f_p``); otherwise the axes of a multi-axis mount (``"xyz"``:
        signals ``{ax}_top, v{ax}_top, f{ax}_top`` and body points ``{ax}_p, v{ax}_p, f{ax}_p``).

    Returns
    -------
    list of list of str
        Displacement and velocity of each body point into the mount, the mount's forces into
        each body.
    """
    if axes is None:
        names = [("x", "v", "f", "z", "v", "f")]
    else:
        names = [(ax, f"v{ax}", f"f{ax}", ax, f"v{ax}", f"f{ax}") for ax in axes]
    out = []
    for mx, mv, mf, bx, bv, bf in names:
        out += [
            [f"{block}.{mx}_top", f"{top}.{bx}_{top_point}"],
            [f"{block}.{mv}_top", f"{top}.{bv}_{top_point}"],
            [f"{block}.{mx}_base", f"{base}.{bx}_{base_point}"],
            [f"{block}.{mv}_base", f"{base}.{bv}_{base_point}"],
            [f"{top}.{bf}_{top_point}", f"{block}.{mf}_top"],
            [f"{base}.{bf}_{base_point}", f"{block}.{mf}_base"],
        ]
    return out


def add_wheel_corner(parts: dict, corner, suffix: str, *, z: str, v: str, f: str) -> None:
    """Add an unsprung mass, its suspension and its tyre under a body point.

    ``parts`` holds the lists ``systems, connections, gravity, inplist, inputs, outlist,
    outputs`` of an interconnection being built; ``z``, ``v``, ``f`` are the body point's
    displacement and velocity outputs and its force input. Adds the input ``z_road_<suffix>``
    and the outputs ``z_wheel_, a_wheel_, suspension_travel_, tyre_deflection_, f_tyre_``
    with that suffix.
    """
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
