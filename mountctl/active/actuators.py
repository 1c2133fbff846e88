r"""Actuators as python-control blocks with named signals.

:func:`active_hydraulic_mount` is the hydraulic mount with a voice-coil piston in its upper
chamber: the mount's one linear model (:func:`mountctl.mount.two_port.mount_equations`) with
the piston's volume and the coil's circuit,

.. math::

    m_a \ddot x_a = \lambda_a (F_b - A_c\,\delta p) - k_a x_a - c_a \dot x_a + K_f i,\qquad
    L \dot i = u - R i - K_f \dot x_a,

evaluated over the block's states; it keeps the passive block's ports and channels and adds
the drive ``u_act`` (V) and the outputs ``i_act`` (A), ``x_act`` (m), ``v_act`` (m/s).
:func:`inertial_actuator` is a proof mass on its own suspension that pushes on any body
(engine, vehicle body at a mount, powertrain). :func:`with_power` adds the electrical input
power ``p_elec = u_act i_act`` (W), a product of signals, as an output of a nonlinear block.
"""

from __future__ import annotations

from collections.abc import Mapping

import control as ct
import numpy as np

from ..mount.blocks import hydraulic_mount
from ..mount.params import HydraulicMount
from ..mount.rubber import DEFAULT_RUBBER
from .params import InertialActuator, VoiceCoil

__all__ = [
    "active_hydraulic_mount",
    "electrical_power",
    "inertial_actuator",
    "with_power",
]


def active_hydraulic_mount(
    mount: HydraulicMount,
    actuator: VoiceCoil,
    *,
    name: str = "mount",
    track="small_amplitude",
    rubber: str = DEFAULT_RUBBER,
    reference_frequency: float | None = None,
    frequency: float | None = None,
    amplitude: float | None = None,
    base: str = "free",
    rename: Mapping[str, str] | None = None,
) -> ct.StateSpace:
    """The hydraulic mount with a voice-coil actuator on its upper chamber, as an LTI block.

    Parameters
    ----------
    mount : HydraulicMount
        The passive mount (SI units).
    actuator : VoiceCoil
        The actuator; ``inductance=None`` makes it current-driven.
    name : str
        System name for ``ct.interconnect``.
    track : str or float
        The track option of :func:`mountctl.mount.blocks.hydraulic_mount` (``"open"`` keeps
        the nonlinear channel ``f_track``/``v_chamber`` open).
    rubber : {"prony", "viscous", "elastic"}
        Causal rubber model.
    reference_frequency, frequency, amplitude : float, optional
        As for :func:`~mountctl.mount.blocks.hydraulic_mount` (Hz, Hz, m).
    base : {"free", "fixed"}
        ``"fixed"``: the base is no input.
    rename : mapping, optional
        New names for any of the signals.

    Returns
    -------
    control.StateSpace
        The passive block's inputs, then ``u_act`` (V; ``i_act`` in A, current-driven); its
        outputs, then ``i_act`` (A; voltage-driven only), ``x_act`` (m), ``v_act`` (m/s); its
        states, then ``x_act, v_act`` and ``i_act``.

    Examples
    --------
    With the base fixed, a constant voltage drives i = u / R and strokes the piston by
    K_f u / (R k_a) while the fluid escapes through the track (no static force):

    >>> import control as ct
    >>> from mountctl.mount.presets import yim2002_mount
    >>> from mountctl.active.presets import assumed_voice_coil
    >>> a = assumed_voice_coil()
    >>> m = active_hydraulic_mount(yim2002_mount(), a, base="fixed", rubber="elastic")
    >>> m.input_labels, m.output_labels[-3:]
    (['x_top', 'v_top', 'u_act'], ['i_act', 'x_act', 'v_act'])
    >>> g = ct.dcgain(m[["i_act", "x_act", "f_base"], "u_act"]).ravel()
    >>> [round(float(x), 9) for x in g]  # A/V, m/V, N/V
    [0.25, 0.0001, 0.0]
    """
    if not isinstance(actuator, VoiceCoil):
        raise ValueError(f"actuator must be a VoiceCoil, got {actuator!r}")
    if actuator.area >= mount.chamber_area:
        raise ValueError(
            f"actuator.area ({actuator.area!r} m^2) must be smaller than the mount's "
            f"chamber_area A_c ({mount.chamber_area!r} m^2): the piston sits in the chamber's "
            "wall"
        )
    return hydraulic_mount(
        mount, name=name, track=track, rubber=rubber, reference_frequency=reference_frequency,
        frequency=frequency, amplitude=amplitude, base=base, rename=rename, actuator=actuator,
    )  # fmt: skip


def inertial_actuator(actuator: InertialActuator, *, name: str = "inertial") -> ct.StateSpace:
    r"""An inertial (proof-mass) actuator fixed to a body, as an LTI block.

    .. math::

        m_p \ddot x_p = -k_p s - c_p \dot s + K_f i,\quad
        f_{body} = k_p s + c_p \dot s - K_f i,\quad s = x_p - x_{body},\quad
        L \dot i = u - R i - K_f \dot s

    Parameters
    ----------
    actuator : InertialActuator
        The actuator (``inductance=None``: current-driven, input ``i_act``).
    name : str
        System name.

    Returns
    -------
    control.StateSpace
        Inputs ``x_body, v_body`` (m, m/s) and ``u_act`` (V) or ``i_act`` (A); outputs
        ``f_body`` (N, the force on the body), ``i_act`` (A, voltage-driven only),
        ``x_act`` (m, the stroke s), ``v_act`` (m/s); states ``x_mass, v_mass`` and ``i_act``.

    Examples
    --------
    On a fixed body, well above its suspension frequency, the force on the body is -K_f i:

    >>> import numpy as np
    >>> from mountctl.active.presets import assumed_inertial_actuator
    >>> a = assumed_inertial_actuator()
    >>> sys = inertial_actuator(a)
    >>> g = sys(2j * np.pi * 1000.0)
    >>> r = g[0, 2] / g[1, 2]  # f_body per A
    >>> round(float(abs(r)) / a.force_constant, 2)
    1.0
    """
    if not isinstance(actuator, InertialActuator):
        raise ValueError(f"actuator must be an InertialActuator, got {actuator!r}")
    k, c, m, kf = actuator.stiffness, actuator.damping, actuator.mass, actuator.force_constant
    volt = actuator.inductance is not None
    states = ["x_mass", "v_mass", *(["i_act"] if volt else [])]
    inputs = ["x_body", "v_body", actuator.drive_input]
    n = len(states)
    a, b = np.zeros((n, n)), np.zeros((n, 3))
    a[0, 1] = 1.0
    # m_p a_p = -k (x_p - x_b) - c (v_p - v_b) + K_f i
    a[1, :2] = [-k / m, -c / m]
    b[1, :2] = [k / m, c / m]
    # rows of s, ds/dt, i over (states, inputs)
    rows = {
        "x_act": ([1.0, 0.0], [-1.0, 0.0, 0.0]),
        "v_act": ([0.0, 1.0], [0.0, -1.0, 0.0]),
    }
    if volt:
        a[1, 2] = kf / m
        L, R = actuator.inductance, actuator.resistance
        a[2, :] = [0.0, -kf / L, -R / L]
        b[2] = [0.0, kf / L, 1.0 / L]
    else:
        b[1, 2] = kf / m
    c_rows, d_rows = [], []
    f_x = np.array([k, c] + ([-kf] if volt else []))
    f_u = np.array([-k, -c, 0.0 if volt else -kf])
    c_rows.append(f_x)
    d_rows.append(f_u)
    outputs = ["f_body"]
    if volt:
        c_rows.append(np.array([0.0, 0.0, 1.0]))
        d_rows.append(np.zeros(3))
        outputs.append("i_act")
    for key, (cx, du) in rows.items():
        c_rows.append(np.array(cx + ([0.0] if volt else [])))
        d_rows.append(np.array(du))
        outputs.append(key)
    return ct.ss(
        a, b, np.array(c_rows), np.array(d_rows), name=name, inputs=inputs, outputs=outputs,
        states=states,
    )  # fmt: skip


def electrical_power(voltage, current):
    """The coil's electrical input power p_elec = u i, W.

    Parameters
    ----------
    voltage : array_like
        Coil voltage u, V.
    current : array_like
        Coil current i, A.

    Returns
    -------
    ndarray
        W.

    Examples
    --------
    >>> float(electrical_power(12.0, 2.0))
    24.0
    """
    return np.asarray(voltage, dtype=float) * np.asarray(current, dtype=float)


def with_power(block: ct.StateSpace, *, name: str | None = None) -> ct.NonlinearIOSystem:
    """A voltage-driven actuator block with the electrical input power as an output.

    The power ``p_elec = u_act i_act`` (W) is a product of an input and a state, so the
    result is a ``control.NonlinearIOSystem`` with the block's signals and ``p_elec``
    appended to its outputs.

    Parameters
    ----------
    block : control.StateSpace
        A block with the input ``u_act`` and the output ``i_act`` (and no feedthrough to
        ``i_act``), e.g. :func:`active_hydraulic_mount`.
    name : str, optional
        System name; default the block's.

    Returns
    -------
    control.NonlinearIOSystem

    Examples
    --------
    >>> from mountctl.active.presets import assumed_inertial_actuator
    >>> sys = with_power(inertial_actuator(assumed_inertial_actuator()))
    >>> sys.output_labels[-1]
    'p_elec'
    """
    ins, outs = list(block.input_labels), list(block.output_labels)
    if "u_act" not in ins or "i_act" not in outs:
        raise ValueError(
            f"with_power needs the input u_act and the output i_act, got {ins}, {outs}"
        )
    a, b, c, d = (np.asarray(x, dtype=float) for x in (block.A, block.B, block.C, block.D))
    iu, ii = ins.index("u_act"), outs.index("i_act")

    def update(t, x, u, params):
        return a @ x + b @ u

    def output(t, x, u, params):
        y = c @ x + d @ u
        return np.append(y, u[iu] * y[ii])

    return ct.nlsys(
        update, output, inputs=ins, outputs=[*outs, "p_elec"], states=list(block.state_labels),
        name=block.name if name is None else name,
    )  # fmt: skip
