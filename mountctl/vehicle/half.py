"""The pitch-plane half car (bicycle model) with the engine on its mounts.

Blocks wired by signal name::

    road front --tyre-- wheel --suspension--+                 +-- mount1 --+
                                             body (heave, pitch)-- mount2 -- engine (heave,
    road rear  --tyre-- wheel --suspension--+                 +-- mount3 --+  pitch) <- f_engine

Axes: x forward, z up, pitch positive nose down, so a point at x rises by z - x theta
(:mod:`mountctl.vehicle.blocks`). With a :class:`PitchPlaneEngine` each mount is vertical
and attaches to the body directly under its engine point. With a
:class:`~mountctl.powertrain.Powertrain` (the one the full vehicle takes,
:func:`mountctl.vehicle.full_vehicle`) the engine is its pitch-plane part: fore-aft, heave
and the rotation about the crank axis (y), on the powertrain's own three-directional mounts
(the same positions, orientations and parameters, :func:`mountctl.powertrain.mount_block_3d`),
their fore-aft and vertical axes connected; the out-of-plane motions (lateral, roll, yaw)
are held, which is exact for a layout symmetric about the x-z plane.
"""

from __future__ import annotations

import control as ct
import numpy as np

from ..bodies import rigid_body
from ..mount.blocks import mount_block
from ..mount.rubber import DEFAULT_RUBBER
from ..powertrain.blocks import mount_block_3d
from ..powertrain.geometry import _vector3
from ..powertrain.model import Powertrain
from ._assembly import (
    add_mount_signals,
    add_wheel_corner,
    mount_connections,
    mount_layout,
    mount_list,
    mount_record,
    vehicle_parts,
    vehicle_system,
)
from .params import HalfCarParams, PitchPlaneEngine, default_full_vehicle

__all__ = ["half_car", "mount_names"]


def mount_names(n: int) -> list[str]:
    """Names of the ``n`` mounts of the half car: ``mount1`` to ``mount{n}``.

    (The full vehicle uses the powertrain's own mount names, e.g. ``engine``, ``rear``.)

    Parameters
    ----------
    n : int
        Number of mounts (``len(engine.mount_positions)``).

    Returns
    -------
    list of str

    Examples
    --------
    >>> mount_names(3)
    ['mount1', 'mount2', 'mount3']
    """
    return [f"mount{i + 1}" for i in range(n)]


def half_car(
    params: HalfCarParams,
    engine: PitchPlaneEngine | Powertrain | None = None,
    mount=None,
    *,
    track="small_amplitude",
    rubber: str = DEFAULT_RUBBER,
    reference_frequency: float = 10.0,
    position=None,
    name: str = "half_car",
) -> ct.StateSpace:
    """Pitch-plane half car, with the engine (heave and pitch) on vertical mounts.

    .. math::

        m_b \\ddot z = \\sum_p f_p - m_b g,\\qquad I_b \\ddot\\theta = -\\sum_p x_p f_p

    for the body and alike for the engine, with the point forces of the suspensions (at
    x = +a front, -b rear) and the mounts (at the engine's position plus the mount offset).

    Parameters
    ----------
    params : HalfCarParams
        Body and axles; see :func:`mountctl.vehicle.default_half_car`.
    engine : PitchPlaneEngine or Powertrain, optional
        See :func:`mountctl.vehicle.default_half_car_engine`; or the full vehicle's
        powertrain on its mounts (e.g. :func:`mountctl.presets.yim2002_powertrain`, crank
        along +y), reduced to the pitch plane (see the module). Without it the classic 4-DOF
        half car.
    mount : mount parameters or sequence of them
        One for all mounts, or one per mount (in the order of ``engine.mount_positions``);
        ``None`` with a powertrain (its mounts carry their parameters).
    track, rubber, reference_frequency
        As :func:`mountctl.vehicle.quarter_car`; with ``track="open"`` mount i's channels
        are the input ``f_track_mount{i}`` and output ``v_chamber_mount{i}`` (with a
        powertrain ``f_track_{n}``, ``v_chamber_{n}`` by the mount's name n).
    position : sequence of 3 float, optional
        With a powertrain: its CG relative to the body CG, m (x forward, z up; y unused);
        default :func:`~mountctl.vehicle.default_full_vehicle`'s ``powertrain_position``.
    name : str
        System name.

    Returns
    -------
    control.StateSpace
        ``params["wheelbase"]`` holds the wheelbase (m), read by
        :func:`mountctl.vehicle.road_transfer` and :func:`mountctl.vehicle.road_psd_response`;
        ``params["mounts"]`` the mount parameter sets by block name (``mount{i}``, or the
        powertrain's mount names), for both time simulations.
        Inputs ``z_road_front, z_road_rear`` (m), ``gravity`` (m/s^2) and with an engine
        ``f_engine`` (N, vertical, at the engine CG). Outputs: ``z_body, pitch_body``
        (m, rad) with rates ``v_body, pitch_rate_body`` and accelerations ``a_body``
        (heave at the CG) and ``pitch_acc_body``; ``a_body_front, a_body_rear``;
        ``z_wheel_{ax}, a_wheel_{ax}, suspension_travel_{ax}, tyre_deflection_{ax},
        f_tyre_{ax}`` for ax in front, rear; with an engine ``z_engine, a_engine, pitch_engine``,
        ``f_mount`` (sum of the mount forces on the body), and per mount
        ``a_body_mount{i}`` (body at the attachment), ``f_mount{i}``, ``mount_deflection{i}``
        and, hydraulic, ``p_chamber_mount{i}``. With a powertrain: the inputs add
        ``t_engine`` (N m about the crank axis), the outputs are named as the full vehicle's
        (``a_body_mount_{n}, f_mount_{n}, mount_deflection_{n}, p_chamber_{n}``) and add
        ``ax_engine, crank_roll_engine, crank_roll_acc_engine, relative_crank_roll_engine``
        (as the full vehicle's); ``params["mount_layout"]`` records the mounts.
    """
    if not isinstance(params, HalfCarParams):
        raise ValueError(f"params must be a HalfCarParams, got {params!r}")
    if isinstance(engine, Powertrain):
        if mount is not None:
            raise ValueError("a Powertrain carries its mounts: give mount=None")
        return _half_car_powertrain(
            params, engine, track, rubber, reference_frequency, position, name
        )
    if (engine is None) != (mount is None):
        raise ValueError("give both engine and mount, or neither (the classic half car)")
    a, b = params.cg_to_front, params.cg_to_rear
    points = {"front": [1.0, -a], "rear": [1.0, b]}
    names: list[str] = []
    recorded = {}  # the mounts by block name
    if engine is not None:
        if not isinstance(engine, PitchPlaneEngine):
            raise ValueError(f"engine must be a PitchPlaneEngine, got {engine!r}")
        names = mount_names(len(engine.mount_positions))
        for n, x in zip(names, engine.mount_positions, strict=True):
            points[n] = [1.0, -(engine.position + x)]
    body = rigid_body(
        params.body_mass, [params.pitch_inertia], ["z", "pitch"], points, name="body"
    )
    parts = vehicle_parts(body)
    systems, connections, gravity = parts["systems"], parts["connections"], parts["gravity"]
    inplist, inputs, outlist, outputs = (
        parts[k] for k in ("inplist", "inputs", "outlist", "outputs")
    )
    for ax, corner in (("front", params.front), ("rear", params.rear)):
        add_wheel_corner(parts, corner, ax, z=f"body.z_{ax}", v=f"body.v_{ax}", f=f"body.f_{ax}")
    inplist.append(gravity)
    inputs.append("gravity")
    outlist[:0] = [  # the body's outputs first (in place: ``parts`` holds these lists)
        "body.z",
        "body.pitch",
        "body.dz",
        "body.dpitch",
        "body.ddz",
        "body.ddpitch",
        "body.a_front",
        "body.a_rear",
    ]
    outputs[:0] = [
        "z_body",
        "pitch_body",
        "v_body",
        "pitch_rate_body",
        "a_body",
        "pitch_acc_body",
        "a_body_front",
        "a_body_rear",
    ]
    if engine is not None:
        mounts = mount_list(mount, len(names))
        recorded = dict(zip(names, mounts, strict=True))
        epoints = {n: [1.0, -x] for n, x in zip(names, engine.mount_positions, strict=True)}
        epoints["cg"] = [1.0, 0.0]
        systems.append(
            rigid_body(engine.mass, [engine.pitch_inertia], ["z", "pitch"], epoints, name="engine")
        )
        gravity.append("engine.g")
        inplist.append(["engine.f_cg"])
        inputs.append("f_engine")
        outlist += ["engine.z", "engine.ddz", "engine.pitch", [f"{n}.f_base" for n in names]]
        outputs += ["z_engine", "a_engine", "pitch_engine", "f_mount"]
        for n, m in zip(names, mounts, strict=True):
            blk = mount_block(
                m, name=n, track=track, rubber=rubber, reference_frequency=reference_frequency
            )
            systems.append(blk)
            connections += mount_connections(n, "engine", n, "body", n)
            outlist += [f"body.a_{n}", f"{n}.f_base", [f"engine.z_{n}", f"-body.z_{n}"]]
            outputs += [f"a_body_{n}", f"f_{n}", f"mount_deflection{n[5:]}"]
            add_mount_signals(parts, blk, m, track, pressure=f"p_chamber_{n}")
    return vehicle_system(parts, name, {"wheelbase": params.wheelbase, **mount_record(recorded)})


def _half_car_powertrain(params, pt: Powertrain, track, rubber, f_ref, position, name):
    """The half car with the pitch-plane part of a powertrain on its own mounts."""
    if np.abs(np.asarray(pt.crank_axis) - np.array([0.0, 1.0, 0.0])).max() > 1e-9:
        raise ValueError(
            f"the half car's pitch plane needs the crank axis along +y, got {list(pt.crank_axis)}"
        )
    p0 = default_full_vehicle().powertrain_position if position is None else position
    p0 = _vector3("position", p0)
    a, b = params.cg_to_front, params.cg_to_rear
    points = {"front": [[0.0, 0.0], [1.0, -a]], "rear": [[0.0, 0.0], [1.0, b]]}
    epoints = {}
    for m in pt.mounts:
        x, _, z = p0 + np.asarray(m.position)
        points[f"mount_{m.name}"] = [[0.0, z], [1.0, -x]]  # fore-aft theta z, heave z - theta x
        epoints[m.name] = [[1.0, 0.0, m.position[2]], [0.0, 1.0, -m.position[0]]]
    body = rigid_body(
        params.body_mass, [params.pitch_inertia], ["z", "pitch"], points, directions="xz",
        name="body",
    )  # fmt: skip
    eng = rigid_body(
        pt.mass, [pt.inertia[1][1]], ["x", "z", "pitch"], epoints, directions="xz",
        translations=2, loads=["fx", "fz", "my"], vertical="z", name="engine",
    )  # fmt: skip
    parts = vehicle_parts(body)
    parts["systems"].append(eng)
    parts["gravity"].append("engine.g")
    parts["outlist"] += ["body.z", "body.pitch", "body.dz", "body.dpitch", "body.ddz"]
    parts["outputs"] += ["z_body", "pitch_body", "v_body", "pitch_rate_body", "a_body"]
    parts["outlist"] += ["body.ddpitch", "body.az_front", "body.az_rear"]
    parts["outputs"] += ["pitch_acc_body", "a_body_front", "a_body_rear"]
    for ax, corner in (("front", params.front), ("rear", params.rear)):
        add_wheel_corner(parts, corner, ax, z=f"body.z_{ax}", v=f"body.vz_{ax}", f=f"body.fz_{ax}")
    parts["inplist"] += [parts["gravity"], ["engine.fz"], ["engine.my"]]
    parts["inputs"] += ["gravity", "f_engine", "t_engine"]
    parts["outlist"] += ["engine.z", "engine.ddz", "engine.ddx", "engine.pitch", "engine.pitch"]
    parts["outlist"] += ["engine.ddpitch", ["engine.pitch", "-body.pitch"]]
    parts["outlist"].append([f"mount_{m.name}.fz_base" for m in pt.mounts])
    parts["outputs"] += ["z_engine", "a_engine", "ax_engine", "pitch_engine"]
    parts["outputs"] += ["crank_roll_engine", "crank_roll_acc_engine"]
    parts["outputs"] += ["relative_crank_roll_engine", "f_mount"]
    for m in pt.mounts:
        n, bn = m.name, f"mount_{m.name}"
        blk = mount_block_3d(m, name=bn, track=track, rubber=rubber, reference_frequency=f_ref)
        parts["systems"].append(blk)
        parts["connections"] += mount_connections(bn, "engine", n, "body", bn, axes="xz")
        parts["outlist"] += [f"body.az_{bn}", f"{bn}.fz_base", [f"engine.z_{n}", f"-body.z_{bn}"]]
        parts["outputs"] += [f"a_body_{bn}", f"f_mount_{n}", f"mount_deflection_{n}"]
        add_mount_signals(parts, blk, m.stiffness, track, pressure=f"p_chamber_{n}", suffix=n)
    return vehicle_system(
        parts,
        name,
        {
            "wheelbase": params.wheelbase,
            "mount_layout": mount_layout(pt),
            **mount_record({m.name: m.stiffness for m in pt.mounts}),
        },
    )
