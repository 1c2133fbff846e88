"""The full vehicle: body heave, roll and pitch on four wheels, the 6-DOF powertrain on mounts.

Blocks wired by signal name (ISO 8855 axes, x forward, y left, z up)::

    road fl/fr/rl/rr --tyre-- wheel --suspension-- body (heave, roll, pitch)
                                                    |  mounts (3-D two-ports,
                                                    |  :func:`mountctl.powertrain.mount_block_3d`)
                                                  powertrain (6-DOF rigid body,
                                                  :func:`mountctl.powertrain.rigid_body_block`)
                                                    <- f_engine (vertical, at its CG)
                                                    <- t_engine (about the crank axis)

The body is a ride model: its longitudinal, lateral and yaw motions are held; a point at
r = (x, y, z) from its CG moves by (theta z, -phi z, w + phi y - theta x) for heave w, roll
phi and pitch theta (the small-rotation cross product), so the mounts' horizontal forces act
on the body's roll and pitch through their height. Each mount's base is the body point at
the mount's position (powertrain position plus the mount's offset).
"""

from __future__ import annotations

import warnings

import control as ct
import numpy as np

from ..bodies import rigid_body
from ..mount.rubber import DEFAULT_RUBBER
from ..powertrain.blocks import mount_block_3d, rigid_body_block
from ..powertrain.model import Powertrain
from ._assembly import (
    add_mount_signals,
    add_wheel_corner,
    crank_axis_block,
    mount_connections,
    mount_layout,
    mount_record,
    vehicle_parts,
    vehicle_system,
)
from .params import FullVehicleParams

__all__ = ["CORNERS", "full_vehicle"]

CORNERS = ("fl", "fr", "rl", "rr")
"""Wheel stations: front left, front right, rear left, rear right."""

_XYZ = ("x", "y", "z")


def _body_jacobian(r) -> np.ndarray:
    """3 x 3 map from (heave, roll, pitch) to the displacement of the body point r."""
    x, y, z = r
    return np.array([[0.0, 0.0, z], [0.0, -z, 0.0], [1.0, y, -x]])


_NOT_GIVEN = object()


def full_vehicle(
    params: FullVehicleParams,
    powertrain=_NOT_GIVEN,
    *,
    track="small_amplitude",
    rubber: str = DEFAULT_RUBBER,
    reference_frequency: float = 10.0,
    name: str = "full_vehicle",
    actuators=None,
) -> ct.StateSpace:
    """Full vehicle ride model with the powertrain as a 6-DOF rigid body on its mounts.

    Parameters
    ----------
    params : FullVehicleParams
        Body, axles and the powertrain's position; see
        :func:`mountctl.vehicle.default_full_vehicle`.
    powertrain : mountctl.powertrain.Powertrain, optional
        Mass, inertia tensor and mounts (positions relative to its CG, orientations, rubber
        or hydraulic), e.g. :func:`mountctl.presets.yim2002_powertrain`; its CG sits at
        ``params.powertrain_position``. ``powertrain=None`` builds the classic 7-DOF ride
        model without an engine; leaving the argument out does the same but warns
        (``UserWarning``), since the engine, its mounts and ``f_engine`` are then missing.
        The same powertrain gives the half car (:func:`mountctl.vehicle.half_car`) its
        pitch-plane engine on the same mounts.
    track : str or float
        Track of every hydraulic mount (:func:`mountctl.powertrain.mount_block_3d`); with
        ``track="open"`` mount n's channels are the input ``f_track_{n}`` and the output
        ``v_chamber_{n}``.
    rubber : {"prony", "viscous", "elastic"}
        Causal rubber model of every mount (:mod:`mountctl.mount.rubber`; the default is the
        four-state constant-loss ladder, ``"viscous"`` a one-frequency match).
    reference_frequency : float
        Hz, where the causal rubber matches K (1 + i eta).
    name : str
        System name.
    actuators : mapping of str to record, optional
        An actuator piston in the upper chamber of hydraulic mounts, by mount name (a
        :class:`mountctl.active.params.VoiceCoil`, see :func:`mountctl.powertrain.mount_block_3d`).
        Mount n with an actuator adds the input ``u_act_{n}`` (V; ``i_act_{n}``, A,
        current-driven) and the outputs ``i_act_{n}`` (A, voltage-driven), ``x_act_{n}`` (m,
        the piston's stroke). None (the default): passive mounts.

    Returns
    -------
    control.StateSpace
        ``params["wheelbase"]`` holds the wheelbase (m), read by
        :func:`mountctl.vehicle.road_transfer` and :func:`mountctl.vehicle.road_psd_response`.
        ``params["mount_layout"]`` the mounts by name: (position relative to the powertrain
        CG in m, orientation, stiffness or mount parameters), as the half car records them;
        ``params["mounts"]`` the mount parameter sets by mount name (a mount given by numeric
        stiffnesses has none), for both time simulations.
        Inputs ``z_road_fl, z_road_fr, z_road_rl, z_road_rr`` (m), ``gravity`` (m/s^2) and,
        with a powertrain, ``f_engine`` (N, vertical at its CG) and ``t_engine`` (N m, the
        engine's torque on the powertrain about its crank axis, e.g.
        :class:`mountctl.vehicle.EngineTorque`). Outputs: ``z_body,
        roll_body, pitch_body, v_body, a_body`` (heave at the CG), ``roll_acc_body,
        pitch_acc_body``, ``a_body_{c}`` (vertical, at each wheel station c); per corner
        ``z_wheel_{c}, a_wheel_{c}, suspension_travel_{c}, tyre_deflection_{c}, f_tyre_{c}``;
        with a powertrain ``z_engine, a_engine`` (vertical at its CG), ``ax_engine,
        ay_engine, roll_engine, pitch_engine, yaw_engine``, ``crank_roll_engine`` (rad, the
        engine roll: its rotation about the crank axis), ``crank_roll_acc_engine`` (rad/s^2),
        ``relative_crank_roll_engine`` (rad, relative to the body: what the mounts see),
        ``f_mount`` (total vertical
        mount force on the body) and per mount n ``a_body_mount_{n}`` (body, vertical, at
        the attachment), ``f_mount_{n}`` (vertical force on the body), ``mount_deflection_{n}``
        (vertical) and, hydraulic, ``p_chamber_{n}``.
    """
    if not isinstance(params, FullVehicleParams):
        raise ValueError(f"params must be a FullVehicleParams, got {params!r}")
    if powertrain is _NOT_GIVEN:
        warnings.warn(
            "full_vehicle without a powertrain: the 7-DOF ride model, no engine, no mounts and "
            "no f_engine input (pass powertrain=None to build it on purpose)",
            UserWarning,
            stacklevel=2,
        )
        powertrain = None
    a, b = params.cg_to_front, params.cg_to_rear
    tf, tr = params.track_front / 2, params.track_rear / 2
    corner_pos = {"fl": (a, tf, 0.0), "fr": (a, -tf, 0.0), "rl": (-b, tr, 0.0)}
    corner_pos["rr"] = (-b, -tr, 0.0)
    points = {c: _body_jacobian(r) for c, r in corner_pos.items()}
    mounts = []
    actuators = dict(actuators or {})
    if powertrain is not None:
        if not isinstance(powertrain, Powertrain):
            raise ValueError(f"powertrain must be a Powertrain, got {powertrain!r}")
        mounts = list(powertrain.mounts)
        unknown = sorted(set(actuators) - {m.name for m in mounts})
        if unknown:
            raise ValueError(
                f"actuators: no mount named {unknown}; mounts: {[m.name for m in mounts]}"
            )
        p0 = np.array(params.powertrain_position)
        for m in mounts:
            points[f"mount_{m.name}"] = _body_jacobian(p0 + np.asarray(m.position))
    elif actuators:
        raise ValueError("actuators need a powertrain (its mounts carry them)")
    body = rigid_body(
        params.body_mass,
        [params.roll_inertia, params.pitch_inertia],
        ["z", "roll", "pitch"],
        points,
        directions="xyz",
        name="body",
    )
    parts = vehicle_parts(body)
    systems, connections, gravity = parts["systems"], parts["connections"], parts["gravity"]
    inplist, inputs, outlist, outputs = (
        parts[k] for k in ("inplist", "inputs", "outlist", "outputs")
    )
    outlist += ["body.z", "body.roll", "body.pitch", "body.dz", "body.ddz", "body.ddroll"]
    outlist += ["body.ddpitch"] + [f"body.az_{c}" for c in CORNERS]
    outputs += ["z_body", "roll_body", "pitch_body", "v_body", "a_body", "roll_acc_body"]
    outputs += ["pitch_acc_body"] + [f"a_body_{c}" for c in CORNERS]
    for c in CORNERS:
        corner = params.front if c[0] == "f" else params.rear
        add_wheel_corner(parts, corner, c, z=f"body.z_{c}", v=f"body.vz_{c}", f=f"body.fz_{c}")
    if powertrain is not None:
        pt = rigid_body_block(
            powertrain.mass,
            np.asarray(powertrain.inertia),
            {m.name: m.position for m in mounts},
            name="powertrain",
        )
        systems += [pt, crank_axis_block(powertrain.crank_axis, name="crank")]
        connections += [[f"powertrain.m{ax}", f"crank.m{ax}"] for ax in _XYZ]
        connections += [[f"crank.r{ax}", f"powertrain.r{ax}"] for ax in _XYZ]
        connections += [[f"crank.ddr{ax}", f"powertrain.ddr{ax}"] for ax in _XYZ]
        connections += [["crank.roll_base", "body.roll"], ["crank.pitch_base", "body.pitch"]]
        gravity.append("powertrain.g")
        inplist += [["powertrain.fz"], ["crank.torque"]]
        inputs += ["f_engine", "t_engine"]
        outlist += ["powertrain.z", "powertrain.ddz", "powertrain.ddx", "powertrain.ddy"]
        outlist += ["powertrain.rx", "powertrain.ry", "powertrain.rz", "crank.roll"]
        outlist += ["crank.roll_acc", "crank.relative_roll"]
        outlist.append([f"mount_{m.name}.fz_base" for m in mounts])
        outputs += ["z_engine", "a_engine", "ax_engine", "ay_engine"]
        outputs += ["roll_engine", "pitch_engine", "yaw_engine", "crank_roll_engine"]
        outputs += ["crank_roll_acc_engine", "relative_crank_roll_engine", "f_mount"]
        for m in mounts:
            n, bn = m.name, f"mount_{m.name}"
            act = actuators.get(n)
            blk = mount_block_3d(
                m, name=bn, track=track, rubber=rubber, reference_frequency=reference_frequency,
                actuator=act,
            )  # fmt: skip
            systems.append(blk)
            if act is not None:
                drive = "u_act" if act.inductance is not None else "i_act"
                inplist.append([f"{bn}.{drive}"])
                inputs.append(f"{drive}_{n}")
                coil = ["i_act"] if act.inductance is not None else []
                outlist += [f"{bn}.{s}" for s in (*coil, "x_act")]
                outputs += [f"{s}_{n}" for s in (*coil, "x_act")]
            connections += mount_connections(bn, "powertrain", n, "body", bn, axes=_XYZ)
            outlist += [f"body.az_{bn}", f"{bn}.fz_base", [f"powertrain.z_{n}", f"-body.z_{bn}"]]
            outputs += [f"a_body_{bn}", f"f_mount_{n}", f"mount_deflection_{n}"]
            add_mount_signals(parts, blk, m.stiffness, track, pressure=f"p_chamber_{n}", suffix=n)
    inplist.insert(4, gravity)
    inputs.insert(4, "gravity")
    return vehicle_system(
        parts,
        name,
        {
            "wheelbase": params.wheelbase,
            **({"mount_layout": mount_layout(powertrain)} if powertrain is not None else {}),
            **mount_record({m.name: m.stiffness for m in mounts}),
        },
    )
