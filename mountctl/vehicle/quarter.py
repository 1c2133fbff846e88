"""The quarter car, optionally with the engine on its mount (paper Section V, eqs. 10-11).

Blocks (:mod:`mountctl.vehicle.blocks`, :func:`mountctl.mount_block`) wired by signal name::

    road --tyre-- wheel --suspension-- body --mount-- engine <- f_engine

With ``engine=None`` it is the classic two-mass quarter car.
"""

from __future__ import annotations

import control as ct

from ..bodies import point_mass, spring_damper, tyre_spring
from ..engine.on_mount import engine_mass, engine_on_mount
from ..mount.blocks import mount_block
from ..mount.rubber import DEFAULT_RUBBER
from ._assembly import add_mount_signals, mount_list, mount_record, vehicle_system
from .params import QuarterCarParams

__all__ = ["engine_on_mount", "quarter_car"]


def quarter_car(
    sprung_mass: float,
    unsprung_mass: float,
    k_suspension: float,
    c_suspension: float,
    k_tyre: float,
    engine=None,
    mount=None,
    *,
    track="small_amplitude",
    rubber: str = DEFAULT_RUBBER,
    reference_frequency: float = 10.0,
    name: str = "quarter_car",
) -> ct.StateSpace:
    """Quarter car, with the engine on a mount on the body if ``engine`` is given.

    .. math::

        m_s \\ddot z_b = k_s (z_w - z_b) + c_s (\\dot z_w - \\dot z_b) + f_{mount} - m_s g,
        \\quad
        m_u \\ddot z_w = -k_s (z_w - z_b) - c_s (\\dot z_w - \\dot z_b) + k_t (z_r - z_w)
        - m_u g

    and, with an engine, M_en z_e'' = f_top + f_engine - M_en g, f_mount = -f_top from the
    mount two-port (eqs. 10-11 for ``track="paper"``, ``rubber="elastic"``).

    Parameters
    ----------
    sprung_mass : float
        Body mass of the corner, kg, **without** the engine.
    unsprung_mass : float
        kg.
    k_suspension : float
        N/m.
    c_suspension : float
        N s/m.
    k_tyre : float
        N/m.
    engine : Engine or float, optional
        The engine (its ``mass`` is used) or its mass, kg.
    mount : HydraulicMount or RubberMount, optional
        Required with an engine; rubber and hydraulic are interchangeable.
    track : str or float
        Track damping of a hydraulic mount, see :func:`mountctl.hydraulic_mount`;
        ``"open"`` exposes the nonlinear channels as the input ``f_track_mount`` and the
        output ``v_chamber_mount`` (with a decoupler also ``f_cage_mount``/``x_plate_mount``)
        for :func:`mountctl.vehicle.simulate_nonlinear`.
    rubber : {"prony", "viscous", "elastic"}
        Causal rubber model of the mount (:mod:`mountctl.mount.rubber`; the default,
        :data:`~mountctl.mount.rubber.DEFAULT_RUBBER`, is the four-state constant-loss ladder,
        ``"viscous"`` a one-frequency match).
    reference_frequency : float
        Hz, of the causal rubber model.
    name : str
        System name.

    Returns
    -------
    control.StateSpace
        Inputs ``z_road`` (m), ``gravity`` (m/s^2; 0 about static equilibrium) and, with an
        engine, ``f_engine`` (N, on the engine, + up). Outputs (m, m/s, m/s^2, N, Pa):
        ``z_body, v_body, a_body, z_wheel, v_wheel, a_wheel, suspension_travel``
        (z_body - z_wheel), ``tyre_deflection`` (z_wheel - z_road), ``f_tyre`` (on the
        wheel); with an engine also ``z_engine, v_engine, a_engine, f_mount`` (the mount's
        force on the body), ``mount_deflection`` (z_engine - z_body) and, for a hydraulic
        mount, ``p_chamber`` (and with a decoupler ``x_plate_mount``, m).
        ``params["mounts"]`` records the mount, ``{"mount": mount}`` (empty without an
        engine), for both time simulations (the track flow's validity, the open track's law).

    Examples
    --------
    >>> qc = quarter_car(300.0, 40.0, 24e3, 1800.0, 200e3)
    >>> qc.input_labels
    ['z_road', 'gravity']
    >>> qc.nstates
    4
    """
    if (engine is None) != (mount is None):
        raise ValueError("give both engine and mount, or neither (the classic quarter car)")
    # the parameter set's field specs check the numbers and hint at mm or N/mm
    p = QuarterCarParams(sprung_mass, unsprung_mass, k_suspension, c_suspension, k_tyre)
    sprung_mass, unsprung_mass = p.sprung_mass, p.unsprung_mass
    k_suspension, c_suspension, k_tyre = p.k_suspension, p.c_suspension, p.k_tyre
    body = point_mass(sprung_mass, name="body")
    wheel = point_mass(unsprung_mass, name="wheel")
    susp = spring_damper(k_suspension, c_suspension, name="suspension")
    tyre = tyre_spring(k_tyre, name="tyre")
    systems = [body, wheel, susp, tyre]
    body_forces = ["body.f", "suspension.f_top"]
    connections = [
        ["suspension.x_top", "body.z"],
        ["suspension.v_top", "body.v"],
        ["suspension.x_base", "wheel.z"],
        ["suspension.v_base", "wheel.v"],
        ["tyre.x_wheel", "wheel.z"],
        ["wheel.f", "suspension.f_base", "tyre.f_wheel"],
    ]
    gravity = ["body.g", "wheel.g"]
    inplist = [["tyre.x_road"]]
    inputs = ["z_road"]
    outlist = [
        "body.z",
        "body.v",
        "body.a",
        "wheel.z",
        "wheel.v",
        "wheel.a",
        "suspension.travel",
        "tyre.deflection",
        "tyre.f_wheel",
    ]
    outputs = [
        "z_body",
        "v_body",
        "a_body",
        "z_wheel",
        "v_wheel",
        "a_wheel",
        "suspension_travel",
        "tyre_deflection",
        "f_tyre",
    ]
    if engine is not None:
        (mount,) = mount_list(mount, 1)
        eng = point_mass(engine_mass(engine), name="engine")
        mnt = mount_block(
            mount,
            name="mount",
            track=track,
            rubber=rubber,
            reference_frequency=reference_frequency,
        )
        systems += [eng, mnt]
        connections += [
            ["mount.x_top", "engine.z"],
            ["mount.v_top", "engine.v"],
            ["mount.x_base", "body.z"],
            ["mount.v_base", "body.v"],
            ["engine.f", "mount.f_top"],
        ]
        body_forces.append("mount.f_base")
        gravity.append("engine.g")
        inplist.append(["engine.f"])
        inputs.append("f_engine")
        outlist += ["engine.z", "engine.v", "engine.a", "mount.f_base", ["engine.z", "-body.z"]]
        outputs += ["z_engine", "v_engine", "a_engine", "f_mount", "mount_deflection"]
    parts = {"inplist": inplist, "inputs": inputs, "outlist": outlist, "outputs": outputs}
    if engine is not None:
        add_mount_signals(parts, mnt, mount, track, pressure="p_chamber")
    connections.append(body_forces)
    inplist.insert(1, gravity)
    inputs.insert(1, "gravity")
    parts.update(systems=systems, connections=connections)
    recorded = mount_record({"mount": mount} if engine is not None else {})
    return vehicle_system(parts, name, recorded)
