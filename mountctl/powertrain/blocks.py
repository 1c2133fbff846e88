"""LTI blocks of the powertrain: rigid body, three-directional mount, powertrain on mounts.

All blocks are python-control ``StateSpace`` systems with named signals, wired with
``ct.interconnect`` by signal name. Powertrain axes (ISO 8855: x forward, y left, z up); SI.

Signal names
------------
rigid body (:func:`rigid_body_block`, on :func:`mountctl.bodies.rigid_body`), per point ``p``:
    inputs ``fx_p, fy_p, fz_p`` (N, force on the body at p), at the CG ``fx, fy, fz`` (N)
    and ``mx, my, mz`` (N m), and ``g`` (m/s^2, the weight along -z); outputs ``x_p, y_p,
    z_p`` (m), ``vx_p, vy_p, vz_p`` (m/s) and ``ax_p, ay_p, az_p`` (m/s^2) of each point; the
    CG coordinates ``x, y, z, rx, ry, rz`` (m, rad), their rates ``dx .. drz`` (m/s, rad/s)
    and accelerations ``ddx .. ddrz`` (m/s^2, rad/s^2).
mount (:func:`mount_block_3d`):
    inputs ``x_top, y_top, z_top, vx_top, vy_top, vz_top`` and the same for ``_base``
    (absolute motion of the two bodies at the mount, powertrain axes); outputs
    ``fx_top, fy_top, fz_top`` (force on the top body, powertrain axes), ``fx_base,
    fy_base, fz_base`` (on the base) and ``fu, fv, fw``: the force on the base in mount axes
    (the transmitted force; the foundation's ``f_base`` along each axis). A hydraulic mount
    adds ``p_chamber, x_chamber, v_chamber`` (and ``x_plate``), and, with ``track="open"``,
    the inputs ``f_track`` (and ``f_cage``) of :func:`mountctl.mount.channels.nonlinear_channels`.
powertrain (:func:`powertrain_block`), mount ``n``:
    the CG inputs and outputs of the rigid body; base motions ``xb_n, yb_n, zb_n, vxb_n,
    vyb_n, vzb_n`` (with ``base="moving"``); outputs ``fu_n, fv_n, fw_n`` and, hydraulic,
    ``p_chamber_n, x_chamber_n, v_chamber_n`` (``x_plate_n``), inputs ``f_track_n``
    (``f_cage_n``) when open; see :func:`powertrain_channels`.

Rotations are small (linearized about rest); the crankshaft's gyroscopic coupling is
neglected.
"""

from __future__ import annotations

from collections.abc import Mapping

import control as ct
import numpy as np

from .._validate import inertia_tensor
from ..bodies import rigid_body
from ..mount.blocks import hydraulic_mount, rubber_mount
from ..mount.channels import Channel, block_channels
from ..mount.params import HydraulicMount, RubberMount
from ..mount.rubber import DEFAULT_RUBBER
from .geometry import COORDINATES, _rotation, _vector3, point_transform
from .model import Powertrain
from .mounts import Mount

__all__ = [
    "CG_INPUTS",
    "CG_OUTPUTS",
    "mount_block_3d",
    "powertrain_block",
    "powertrain_channels",
    "rigid_body_block",
]

CG_INPUTS = ["fx", "fy", "fz", "mx", "my", "mz"]
"""Rigid-body inputs at the CG: forces (N) and moments (N m)."""

CG_OUTPUTS = list(COORDINATES) + [f"d{q}" for q in COORDINATES] + [f"dd{q}" for q in COORDINATES]
"""Rigid-body outputs at the CG: coordinates, rates ``d{q}``, accelerations ``dd{q}`` (SI)."""

_XYZ = ("x", "y", "z")


def _static(d: np.ndarray, inputs, outputs, name) -> ct.StateSpace:
    """A state-less gain block (a rotation of signals)."""
    return ct.ss(
        np.zeros((0, 0)),
        np.zeros((0, len(inputs))),
        np.zeros((len(outputs), 0)),
        d,
        inputs=list(inputs),
        outputs=list(outputs),
        name=name,
    )


def rigid_body_block(mass, inertia, points: Mapping, *, name: str = "body") -> ct.StateSpace:
    """A free 6-DOF rigid body with named attachment points (linearized about rest).

    .. math:: M \\ddot q = \\sum_p T(r_p)^T f_p + Q_{cg} - m g\\, e_z,\\qquad u_p = T(r_p) q

    :func:`mountctl.bodies.rigid_body` with the six coordinates ``x .. rz``, the point
    Jacobians ``T(r_p)`` (:func:`~mountctl.powertrain.geometry.point_transform`) and the CG
    loads :data:`CG_INPUTS`.

    Parameters
    ----------
    mass : float
        kg.
    inertia : 3 x 3 array
        Inertia tensor about the CG, kg m^2 (off-diagonal: minus the products of inertia).
    points : mapping of str to 3 floats
        Attachment points relative to the CG, m; names are letters, digits, underscores.
    name : str
        System name.

    Returns
    -------
    control.StateSpace
        12 states ``x .. rz, dx .. drz``; inputs and outputs as in the module docstring.
    """
    j = inertia_tensor("inertia", inertia)
    if not isinstance(points, Mapping):
        raise ValueError(f"points must be a mapping name -> position, got {points!r}")
    jac = {p: point_transform(_vector3(f"point {p!r}", r)) for p, r in points.items()}
    return rigid_body(
        mass, j, COORDINATES, jac, directions="xyz", translations=3, loads=CG_INPUTS,
        vertical="z", name=name,
    )  # fmt: skip


def _port_names(hydraulic: bool, open_channel: bool, decoupler: bool, cavitation: bool = False):
    ins = [f"{p}{ax}_{side}" for side in ("top", "base") for p in ("", "v") for ax in _XYZ]
    outs = [f"f{ax}_{side}" for side in ("top", "base") for ax in _XYZ] + ["fu", "fv", "fw"]
    if hydraulic:
        outs += ["p_chamber", "x_chamber", "v_chamber"] + (["x_plate"] if decoupler else [])
        if open_channel:
            ins += ["f_track"] + (["f_cage"] if decoupler else [])
            ins += ["dp_cavitation"] if cavitation else []  # the chamber's vapour floor
            outs += ["p_linear"] if cavitation else []
    return ins, outs


def mount_block_3d(
    mount,
    orientation=None,
    *,
    name: str = "mount",
    track="small_amplitude",
    rubber: str = DEFAULT_RUBBER,
    reference_frequency: float = 10.0,
    rename: Mapping[str, str] | None = None,
    actuator=None,
) -> ct.StateSpace:
    """A mount acting in three directions, as an LTI two-port between two bodies.

    Its axial part (mount axis w) is the foundation's two-port
    (:func:`mountctl.hydraulic_mount` with its fluid and track, or
    :func:`mountctl.rubber_mount`); its transverse parts (u, v) are rubber
    (``k_horizontal (1 + i eta_horizontal)``, or the numeric stiffnesses of a
    :class:`Mount`). Displacements are rotated into mount axes and forces back, the pieces
    wired by ``ct.interconnect``.

    Parameters
    ----------
    mount : Mount, RubberMount or HydraulicMount
        A :class:`Mount` brings its own orientation (and numeric stiffnesses); a parameter
        set of the foundation is taken upright unless ``orientation`` is given.
    orientation : 3 x 3 array, optional
        Rotation from mount axes to powertrain axes (columns u, v, w); overrides the
        :class:`Mount`'s.
    name : str
        System name (sub-blocks are named ``<name>_u``, ``<name>_v``, ``<name>_w``).
    track : str or float
        Track of a hydraulic mount: ``"open"`` keeps the nonlinear channel open (input
        ``f_track``, output ``v_chamber``, closed by
        :func:`mountctl.mount.channels.nonlinear_channels`), otherwise a linear damping (see
        :func:`mountctl.hydraulic_mount`).
    rubber : {"prony", "viscous", "elastic"}
        Causal rubber model of all three directions (see :mod:`mountctl.mount.rubber`; the
        default, :data:`~mountctl.mount.rubber.DEFAULT_RUBBER`, is the four-state
        constant-loss ladder, ``"viscous"`` a one-frequency match).
    reference_frequency : float
        Hz, where the causal rubber matches K (1 + i eta).
    rename : mapping, optional
        New names for any of the ports.
    actuator : record, optional
        An actuator piston on a hydraulic mount's upper chamber (a
        :class:`mountctl.active.params.VoiceCoil`, passed to
        :func:`mountctl.hydraulic_mount`): adds the drive input ``u_act`` (V; ``i_act``, A,
        current-driven) and the outputs ``i_act`` (A, voltage-driven), ``x_act`` (m),
        ``v_act`` (m/s) of the axial part. None (the default): the passive mount.

    Returns
    -------
    control.StateSpace
        See the module docstring for the signals.
    """
    if isinstance(mount, Mount):
        given = mount.orientation if orientation is None else orientation
        rot = _rotation("orientation", given)
        params = mount.stiffness
        eta = mount.loss_factor
    elif isinstance(mount, RubberMount | HydraulicMount):
        rot = np.eye(3) if orientation is None else _rotation("orientation", orientation)
        params, eta = mount, None
    else:
        raise ValueError(f"mount must be a Mount, RubberMount or HydraulicMount, got {mount!r}")
    kw = {"rubber": rubber, "reference_frequency": reference_frequency}
    hydraulic = isinstance(params, HydraulicMount)
    open_channel = hydraulic and isinstance(track, str) and track == "open"
    decoupler = hydraulic and params.decoupler is not None

    def port(axis):
        return {
            "x_top": f"d{axis}_top",
            "v_top": f"v{axis}_top",
            "x_base": f"d{axis}_base",
            "v_base": f"v{axis}_base",
            "f_top": f"f{axis}_top",
            "f_base": f"f{axis}",
        }

    subs = []
    if isinstance(params, RubberMount | HydraulicMount):
        trans = RubberMount(
            k_rubber=params.k_horizontal,
            eta_rubber=params.eta_horizontal,
            k_horizontal=params.k_horizontal,
            eta_horizontal=params.eta_horizontal,
        )
        for axis in ("u", "v"):
            subs.append(rubber_mount(trans, name=f"{name}_{axis}", rename=port(axis), **kw))
        if hydraulic:
            subs.append(
                hydraulic_mount(
                    params,
                    name=f"{name}_w",
                    track=track,
                    rename=port("w"),
                    actuator=actuator,
                    **kw,
                )
            )
        else:
            subs.append(rubber_mount(params, name=f"{name}_w", rename=port("w"), **kw))
    else:
        for axis, k, e in zip("uvw", params, eta, strict=True):
            p = RubberMount(k_rubber=k, eta_rubber=e, k_horizontal=k, eta_horizontal=e)
            subs.append(rubber_mount(p, name=f"{name}_{axis}", rename=port(axis), **kw))
    # rotations: powertrain -> mount axes for motions, mount -> powertrain axes for forces
    blk = np.kron(np.eye(4), rot.T)
    ins_g = [f"{p}{ax}_{s}" for s in ("top", "base") for p in ("", "v") for ax in _XYZ]
    ins_l = [f"{p}{ax}_{s}" for s in ("top", "base") for p in ("d", "v") for ax in "uvw"]
    subs.append(_static(blk, ins_g, ins_l, f"{name}_in"))
    f_l = ["fu_top", "fv_top", "fw_top", "fu", "fv", "fw"]
    f_g = [f"f{ax}_{s}" for s in ("top", "base") for ax in _XYZ]
    subs.append(_static(np.kron(np.eye(2), rot), f_l, f_g, f"{name}_out"))
    cavitation = hydraulic and params.cavitation == "model"
    ins, outs = _port_names(hydraulic, open_channel, decoupler, cavitation)
    if actuator is not None:
        if not hydraulic:
            raise ValueError("actuator: only a hydraulic mount carries an actuator piston")
        volt = actuator.inductance is not None
        ins.append("u_act" if volt else "i_act")
        outs += ["i_act", "x_act", "v_act"] if volt else ["x_act", "v_act"]
    rename = dict(rename or {})
    unknown = set(rename) - set(ins) - set(outs)
    if unknown:
        raise ValueError(f"rename: unknown port(s) {sorted(unknown)}; ports: {ins + outs}")
    return ct.interconnect(
        subs,
        inplist=ins,
        outlist=outs,
        inputs=[rename.get(s, s) for s in ins],
        outputs=[rename.get(s, s) for s in outs],
        name=name,
    )


def _mount_rename(n: str, block_ins, block_outs) -> dict:
    ren = {}
    for ax in _XYZ:
        ren[f"{ax}_top"] = f"{ax}_{n}"
        ren[f"v{ax}_top"] = f"v{ax}_{n}"
        ren[f"{ax}_base"] = f"{ax}b_{n}"
        ren[f"v{ax}_base"] = f"v{ax}b_{n}"
        ren[f"f{ax}_top"] = f"f{ax}_{n}"
        ren[f"f{ax}_base"] = f"f{ax}b_{n}"
    for s in ("fu", "fv", "fw", "p_chamber", "x_chamber", "v_chamber", "x_plate", "p_linear"):
        ren[s] = f"{s}_{n}"
    for s in ("f_track", "f_cage", "dp_cavitation"):
        ren[s] = f"{s}_{n}"
    return {k: v for k, v in ren.items() if k in block_ins or k in block_outs}


def powertrain_block(
    powertrain: Powertrain,
    *,
    base: str = "fixed",
    track="small_amplitude",
    rubber: str = DEFAULT_RUBBER,
    reference_frequency: float = 10.0,
    name: str = "powertrain",
) -> ct.StateSpace:
    """The powertrain's rigid body on its mounts, over a fixed or moving base.

    Parameters
    ----------
    powertrain : Powertrain
        The powertrain on its mounts.
    base : {"fixed", "moving"}
        ``"moving"`` adds, for each mount ``n``, the base motion inputs ``xb_n, yb_n, zb_n``
        (m) and ``vxb_n, vyb_n, vzb_n`` (m/s), powertrain axes.
    track : str or float
        Track of every hydraulic mount (:func:`mount_block_3d`); ``"open"`` keeps the
        nonlinear channels open: see :func:`powertrain_channels`.
    rubber : {"prony", "viscous", "elastic"}
        Causal rubber model of every mount (default
        :data:`~mountctl.mount.rubber.DEFAULT_RUBBER`, see :func:`mount_block_3d`).
    reference_frequency : float
        Hz, where the causal rubber matches K (1 + i eta).
    name : str
        System name.

    Returns
    -------
    control.StateSpace
        Inputs: CG forces and moments ``fx, fy, fz, mx, my, mz``, then the base motions
        (moving base), then the open channels' inputs. Outputs: CG ``x .. rz``,
        ``dx .. drz``, ``ddx .. ddrz``; then per mount ``fu_n, fv_n, fw_n`` (N, force on the
        base in mount axes) and the hydraulic outputs ``p_chamber_n, x_chamber_n,
        v_chamber_n`` (``x_plate_n``).
    """
    if not isinstance(powertrain, Powertrain):
        raise ValueError(f"powertrain must be a Powertrain, got {powertrain!r}")
    if base not in ("fixed", "moving"):
        raise ValueError(f"base must be 'fixed' or 'moving', got {base!r}")
    body = rigid_body_block(
        powertrain.mass,
        np.asarray(powertrain.inertia),
        {m.name: m.position for m in powertrain.mounts},
        name=f"{name}_body",
    )
    subs = [body]
    inplist = list(CG_INPUTS)
    outlist = list(CG_OUTPUTS)
    base_inputs, chan_inputs, ignore = [], [], []
    for m in powertrain.mounts:
        n = m.name
        hydraulic = m.frequency_dependent
        ins, outs = _port_names(
            hydraulic,
            hydraulic and isinstance(track, str) and track == "open",
            hydraulic and m.stiffness.decoupler is not None,
            hydraulic and m.stiffness.cavitation == "model",
        )
        ren = _mount_rename(n, ins, outs)
        blk = mount_block_3d(
            m,
            name=f"{name}_{n}",
            track=track,
            rubber=rubber,
            reference_frequency=reference_frequency,
            rename=ren,
        )
        subs.append(blk)
        base_inputs += [ren[f"{p}{ax}_base"] for p in ("", "v") for ax in _XYZ]
        chan_inputs += [ren[s] for s in ("f_track", "f_cage", "dp_cavitation") if s in ren]
        outlist += [ren[s] for s in ("fu", "fv", "fw") if s in ren]
        outlist += [ren[s] for s in ("p_chamber", "x_chamber", "v_chamber", "x_plate") if s in ren]
        outlist += [ren[s] for s in ("p_linear",) if s in ren]
        ignore += [f"{name}_{n}.{ren[f'f{ax}_base']}" for ax in _XYZ]
        ignore += [f"{name}_body.a{ax}_{n}" for ax in _XYZ]
    ignore_inputs = [f"{name}_body.g"]  # about static equilibrium
    if base == "moving":
        inplist += base_inputs
    else:
        ignore_inputs += base_inputs
    inplist += chan_inputs
    return ct.interconnect(
        subs,
        inplist=inplist,
        outlist=outlist,
        inputs=inplist,
        outputs=outlist,
        ignore_inputs=ignore_inputs,
        ignore_outputs=ignore,
        name=name,
    )


def powertrain_channels(powertrain: Powertrain) -> list[tuple[str, Channel]]:
    """The nonlinear channels of an open :func:`powertrain_block` (``track="open"``).

    Parameters
    ----------
    powertrain : Powertrain
        The powertrain on its mounts.

    Returns
    -------
    list of (str, Channel)
        ``(mount name, channel)`` pairs, the channel's ``input``/``output`` renamed to the
        block's ``f_track_n``/``v_chamber_n`` (and ``f_cage_n``/``x_plate_n``).
    """
    if not isinstance(powertrain, Powertrain):
        raise ValueError(f"powertrain must be a Powertrain, got {powertrain!r}")
    return [
        (m.name, ch)
        for m in powertrain.mounts
        if m.frequency_dependent
        for ch in block_channels(m.stiffness, m.name)
    ]
