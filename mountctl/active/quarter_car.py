r"""The engine on the active mount in a quarter car: body acceleration against engine speed.

The quarter car of :func:`mountctl.vehicle.quarter_car` (body on a spring-damper, wheel on a
tyre spring) carries the engine on the active hydraulic mount
(:func:`mountctl.active.actuators.active_hydraulic_mount`, base on the body):

.. math::

    m_s \ddot z_b = k_s (z_w - z_b) + c_s (\dot z_w - \dot z_b) + f_{mount},\qquad
    M_{en} \ddot z_e = f_{top} + F_{en}.

:func:`body_order_response` gives the body acceleration at the engine's second order with a
converged feedforward filter that cancels the mount's force on the body (W = -P_f / S_f),
its drive clipped at the amplifier's rail, and its ISO 2631 Wk-weighted value.
"""

from __future__ import annotations

from dataclasses import dataclass

import control as ct
import numpy as np

from .._validate import speed_grid
from ..bodies import point_mass, spring_damper, tyre_spring
from ..mount.params import HydraulicMount
from ..mount.rubber import DEFAULT_RUBBER
from ..vehicle.comfort import weighting_magnitude
from ..vehicle.params import QuarterCarParams
from .actuators import active_hydraulic_mount
from .params import VoiceCoil

__all__ = ["BodyOrderResponse", "active_quarter_car", "body_order_response"]


def active_quarter_car(
    params: QuarterCarParams,
    engine_mass: float,
    mount: HydraulicMount,
    actuator: VoiceCoil,
    *,
    track="small_amplitude",
    rubber: str = DEFAULT_RUBBER,
    name: str = "active_quarter_car",
) -> ct.StateSpace:
    """The quarter car with the engine on the active mount.

    Parameters
    ----------
    params : QuarterCarParams
        The corner (SI units).
    engine_mass : float
        kg.
    mount : HydraulicMount
    actuator : VoiceCoil
    track : str or float
        Track option of the mount block.
    rubber : {"prony", "viscous", "elastic"}
        Causal rubber model.
    name : str
        System name.

    Returns
    -------
    control.StateSpace
        Inputs ``z_road`` (m), ``f_engine`` (N), the drive (``u_act``, V, or ``i_act``, A);
        outputs ``z_body`` (m), ``a_body`` (m/s^2), ``z_engine`` (m), ``f_mount`` (N, the
        mount's force on the body), ``x_act`` (m).

    Examples
    --------
    >>> from mountctl.mount.presets import yim2002_mount
    >>> from mountctl.vehicle.params import default_quarter_car
    >>> from mountctl.active.presets import assumed_voice_coil
    >>> qc = active_quarter_car(default_quarter_car(), 75.0, yim2002_mount(), assumed_voice_coil())
    >>> qc.input_labels
    ['z_road', 'f_engine', 'u_act']
    """
    if not isinstance(params, QuarterCarParams):
        raise ValueError(f"params must be a QuarterCarParams, got {params!r}")
    body = point_mass(params.sprung_mass, name="body")
    wheel = point_mass(params.unsprung_mass, name="wheel")
    susp = spring_damper(params.k_suspension, params.c_suspension, name="suspension")
    tyre = tyre_spring(params.k_tyre, name="tyre")
    eng = point_mass(engine_mass, name="engine")
    mnt = active_hydraulic_mount(mount, actuator, name="mount", track=track, rubber=rubber)
    drive = actuator.drive_input
    return ct.interconnect(
        [body, wheel, susp, tyre, eng, mnt],
        connections=[
            ["suspension.x_top", "body.z"], ["suspension.v_top", "body.v"],
            ["suspension.x_base", "wheel.z"], ["suspension.v_base", "wheel.v"],
            ["tyre.x_wheel", "wheel.z"],
            ["wheel.f", "suspension.f_base", "tyre.f_wheel"],
            ["mount.x_top", "engine.z"], ["mount.v_top", "engine.v"],
            ["mount.x_base", "body.z"], ["mount.v_base", "body.v"],
            ["engine.f", "mount.f_top"],
            ["body.f", "suspension.f_top", "mount.f_base"],
        ],
        inplist=[["tyre.x_road"], ["engine.f"], [f"mount.{drive}"]],
        inputs=["z_road", "f_engine", drive],
        outlist=["body.z", "body.a", "engine.z", "mount.f_base", "mount.x_act"],
        outputs=["z_body", "a_body", "z_engine", "f_mount", "x_act"],
        name=name,
        check_unused=False,
    )  # fmt: skip


@dataclass(frozen=True, eq=False)
class BodyOrderResponse:
    """Body acceleration at the engine's second order, passive (actuator off) and active.

    Attributes
    ----------
    rpm : ndarray
        rev/min.
    freq : ndarray
        Order frequency, Hz.
    off, active : ndarray
        Body acceleration amplitude with the actuator off and with the converged filter
        (drive clipped at the rail), m/s^2.
    off_weighted, active_weighted : ndarray
        The same, ISO 2631 Wk-weighted, m/s^2.
    voltage : ndarray
        The drive amplitude the filter asks for (before the clip), V.
    """

    rpm: np.ndarray
    freq: np.ndarray
    off: np.ndarray
    active: np.ndarray
    off_weighted: np.ndarray
    active_weighted: np.ndarray
    voltage: np.ndarray


def body_order_response(system: ct.StateSpace, rpm, force, max_drive: float):
    """Body acceleration at the second order with a filter cancelling the mount's force.

    .. math::

        W = -P_f / S_f,\\quad W_{clip} = W \\min(1, u_{max} / |W F|),\\quad
        A_{body} = (P_a + S_a W_{clip}) F

    with P, S the gains from the engine force and from the drive to ``f_mount`` (f) and
    ``a_body`` (a).

    Parameters
    ----------
    system : control.StateSpace
        :func:`active_quarter_car` (inputs ``f_engine`` and ``u_act``).
    rpm : array_like
        rev/min.
    force : array_like
        Engine-force amplitude at each speed, N.
    max_drive : float
        The drive's limit (V).

    Returns
    -------
    BodyOrderResponse
    """
    r = speed_grid(rpm)
    f = 2 * r / 60.0
    w = 2 * np.pi * f
    amp = np.broadcast_to(np.asarray(force, dtype=float), r.shape)
    drive = system.input_labels[2]

    def g(out, inp):
        return ct.frequency_response(system[out, inp], w).complex.ravel()

    p_f, s_f, p_a, s_a = g("f_mount", "f_engine"), g("f_mount", drive), g("a_body", "f_engine"), (
        g("a_body", drive))  # fmt: skip
    wopt = -p_f / s_f
    volts = np.abs(wopt) * amp
    clip = np.minimum(1.0, max_drive / np.maximum(volts, 1e-300))
    off = np.abs(p_a) * amp
    act = np.abs(p_a + s_a * wopt * clip) * amp
    wk = weighting_magnitude("Wk", f)
    return BodyOrderResponse(r, f, off, act, off * wk, act * wk, volts)
