r"""The primary and secondary paths of an active mount, from the interconnected model.

The engine (a mass M on the mount, eq. 9) sits on the active hydraulic mount
(:func:`mountctl.active.actuators.active_hydraulic_mount`) on a rigid base. The error signal
is the force transmitted to the base, ``f_mount``; the primary path P(s) runs from the engine's
shaking force to it, the secondary path S(s) from the actuator's drive ``u_act``:

.. math::

    F_{mount}(s) = P(s)\,F_{engine}(s) + S(s)\,U_{act}(s).

:func:`control_paths` returns both, continuous and discretised with a zero-order hold at a
controller sample rate (``ct.c2d``), as python-control systems with named signals.

:func:`displacement_paths` gives the primary path from a prescribed top displacement instead
(the mount on a shaker, or between an engine and a body whose motion is known): with the
base fixed, P(s) = F_base(s) / X_top(s) is the active mount's dynamic stiffness with the
drive at zero, K*(s) = G_x(s) + s G_v(s) of the block's displacement and velocity inputs.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import control as ct
import numpy as np

from ..bodies import point_mass
from ..engine.on_mount import _engine_on_block
from ..mount.channels import nonlinear_channels
from ..mount.params import HydraulicMount
from ..mount.rubber import DEFAULT_RUBBER
from .actuators import active_hydraulic_mount
from .params import VoiceCoil

__all__ = ["ControlPaths", "control_paths", "displacement_paths", "engine_on_active_mount"]


def engine_on_active_mount(
    engine_mass: float,
    mount: HydraulicMount,
    actuator: VoiceCoil,
    *,
    track="small_amplitude",
    rubber: str = DEFAULT_RUBBER,
    reference_frequency: float = 10.0,
    name: str = "engine_on_active_mount",
) -> ct.StateSpace:
    """The engine on the active mount on a rigid base (eq. 9 with the actuator's drive).

    .. math::

        M \\ddot x_{en} = F_{en}(t) + f_{top}

    Parameters
    ----------
    engine_mass : float
        The engine's mass on the mount M, kg.
    mount : HydraulicMount
        The passive mount.
    actuator : VoiceCoil
        Its actuator (voltage- or current-driven).
    track : str or float
        Track option of the mount block; ``"open"`` leaves ``f_track_mount`` and
        ``v_chamber_mount`` open for the nonlinear loss law.
    rubber : {"prony", "viscous", "elastic"}
        Causal rubber model.
    reference_frequency : float
        Hz, where the causal rubber matches K (1 + i eta).
    name : str
        System name.

    Returns
    -------
    control.StateSpace
        Inputs ``f_engine`` (N), ``u_act`` (V; ``i_act``, A, current-driven) and, open,
        ``f_track_mount`` (N); outputs ``z_engine, v_engine, a_engine`` (m, m/s, m/s^2),
        ``f_mount`` (N), ``p_chamber`` (Pa), ``i_act`` (A, voltage-driven), ``x_act`` (m),
        ``v_act`` (m/s) and, open, ``v_chamber_mount`` (m/s).

    Examples
    --------
    >>> from mountctl.mount.presets import yim2002_mount
    >>> from mountctl.active.presets import assumed_voice_coil
    >>> sys = engine_on_active_mount(75.0, yim2002_mount(), assumed_voice_coil())
    >>> sys.input_labels
    ['f_engine', 'u_act']
    """
    if not isinstance(mount, HydraulicMount):
        raise ValueError(f"mount must be a HydraulicMount, got {mount!r}")
    eng = point_mass(engine_mass, name="engine")
    mnt = active_hydraulic_mount(
        mount, actuator, name="mount", track=track, rubber=rubber,
        reference_frequency=reference_frequency, base="fixed",
    )  # fmt: skip
    drive = actuator.drive_input
    is_open = isinstance(track, str) and track == "open"
    chans = nonlinear_channels(mount)[:1] if is_open else []  # the track
    act_out = ["x_act", "v_act"] if actuator.current_driven else ["i_act", "x_act", "v_act"]
    return _engine_on_block(
        eng, mnt,
        inplist=[["engine.f"], [f"mount.{drive}"], *[[f"mount.{c.input}"] for c in chans]],
        inputs=["f_engine", drive, *[f"{c.input}_mount" for c in chans]],
        outlist=[
            "engine.z", "engine.v", "engine.a", "mount.f_base", "mount.p_chamber",
            *[f"mount.{s}" for s in act_out], *[f"mount.{c.output}" for c in chans],
        ],
        outputs=[
            "z_engine", "v_engine", "a_engine", "f_mount", "p_chamber", *act_out,
            *[f"{c.output}_mount" for c in chans],
        ],
        name=name,
    )  # fmt: skip


@dataclass(frozen=True, eq=False)
class ControlPaths:
    """The primary and secondary paths of an active mount, continuous and sampled.

    Attributes
    ----------
    plant : control.StateSpace
        The interconnected model (:func:`engine_on_active_mount`).
    primary, secondary : control.StateSpace
        P(s): ``f_engine`` (N) -> ``error`` (N/N); S(s): ``u_act`` (V) -> ``error`` (N/V).
    primary_d, secondary_d : control.StateSpace
        Their zero-order-hold discretisations at ``sample_rate``.
    sample_rate : float
        Controller sample rate, Hz.
    error : str
        The error signal (an output of ``plant``).
    drive : str
        ``"u_act"`` (V) or ``"i_act"`` (A, current-driven).
    actuator : VoiceCoil or None
        The actuator, whose limits the simulations apply and report.
    """

    plant: ct.StateSpace
    primary: ct.StateSpace
    secondary: ct.StateSpace
    primary_d: ct.StateSpace
    secondary_d: ct.StateSpace
    sample_rate: float
    error: str
    drive: str
    actuator: VoiceCoil | None = None

    def at(self, freq, *, sampled: bool = True):
        """P and S at frequencies ``freq`` (Hz): (P, S), complex arrays (N/N, N/V).

        ``sampled``: of the zero-order-hold discretisations at e^{i omega T} (what a digital
        controller with held signals sees); else of the continuous paths.
        """
        w = 2 * math.pi * np.atleast_1d(np.asarray(freq, dtype=float))
        pri, sec = (self.primary_d, self.secondary_d) if sampled else (
            self.primary, self.secondary)  # fmt: skip
        p = ct.frequency_response(pri, w).complex.ravel()
        s = ct.frequency_response(sec, w).complex.ravel()
        return p, s


def _check_design(sample_rate, track, where: str) -> None:
    """A controller rate > 0 Hz and a linear track: the design model's two conditions."""
    if not (isinstance(sample_rate, int | float) and math.isfinite(sample_rate)) or (
        sample_rate <= 0
    ):
        raise ValueError(f"sample_rate must be a finite number > 0 Hz, got {sample_rate!r}")
    if isinstance(track, str) and track == "open":
        raise ValueError(f"{where} needs a linear track (a damping), not 'open'")


def _sampled(plant, primary, secondary, sample_rate, error, drive, actuator) -> ControlPaths:
    """The paths with their zero-order-hold discretisations at the controller's rate."""
    dt = 1.0 / sample_rate
    return ControlPaths(
        plant, primary, secondary, ct.c2d(primary, dt, "zoh"), ct.c2d(secondary, dt, "zoh"),
        float(sample_rate), error, drive, actuator,
    )  # fmt: skip


def control_paths(
    engine_mass: float,
    mount: HydraulicMount,
    actuator: VoiceCoil,
    *,
    sample_rate: float = 4000.0,
    error: str = "f_mount",
    track="small_amplitude",
    rubber: str = DEFAULT_RUBBER,
) -> ControlPaths:
    """Primary and secondary paths from the interconnected model, continuous and ZOH-sampled.

    Parameters
    ----------
    engine_mass : float
        kg.
    mount : HydraulicMount
    actuator : VoiceCoil
    sample_rate : float
        Controller sample rate, Hz (> 0).
    error : str
        Error signal: ``"f_mount"`` (N), ``"a_engine"`` (m/s^2), ``"p_chamber"`` (Pa).
    track : str or float
        The track's linear damping (the linear design model); not ``"open"``.
    rubber : {"prony", "viscous", "elastic"}
        Causal rubber model.

    Returns
    -------
    ControlPaths

    Examples
    --------
    >>> from mountctl.mount.presets import yim2002_mount
    >>> from mountctl.active.presets import assumed_voice_coil
    >>> paths = control_paths(75.0, yim2002_mount(), assumed_voice_coil())
    >>> paths.secondary.input_labels, paths.secondary.output_labels
    (['u_act'], ['f_mount'])
    >>> paths.secondary_d.dt
    0.00025
    """
    _check_design(sample_rate, track, "control_paths")
    plant = engine_on_active_mount(engine_mass, mount, actuator, track=track, rubber=rubber)
    if error not in plant.output_labels:
        raise ValueError(f"error must be one of {plant.output_labels}, got {error!r}")
    drive = actuator.drive_input
    primary, secondary = plant[error, "f_engine"], plant[error, drive]
    return _sampled(plant, primary, secondary, sample_rate, error, drive, actuator)


def _displacement_input(block: ct.StateSpace, output: str) -> ct.StateSpace:
    """``output`` per top displacement x_top of a block with the inputs x_top and v_top.

    With v_top = s x_top and no feedthrough from v_top: z = x - B_v x_top gives
    z' = A z + (B_x + A B_v) x_top and y = C z + (D_x + C B_v) x_top, a proper realisation
    of G_x(s) + s G_v(s).
    """
    sub = block[output, ["x_top", "v_top"]]
    a, b, c, d = (np.asarray(m, dtype=float) for m in (sub.A, sub.B, sub.C, sub.D))
    if d[0, 1] != 0.0:
        raise ValueError(
            f"the path from the top displacement to {output!r} is improper (the velocity "
            "feeds through: a viscous rubber); use rubber='prony' or 'elastic'"
        )
    return ct.ss(
        a, (b[:, 0] + a @ b[:, 1])[:, None], c, [[d[0, 0] + (c @ b[:, 1]).item()]],
        inputs=["x_top"], outputs=[output], name="primary",
    )  # fmt: skip


def displacement_paths(
    mount: HydraulicMount,
    actuator: VoiceCoil,
    *,
    sample_rate: float = 4000.0,
    error: str = "f_base",
    track="small_amplitude",
    rubber: str = DEFAULT_RUBBER,
    reference_frequency: float = 10.0,
) -> ControlPaths:
    r"""Primary path from a prescribed top displacement, and the secondary path, base fixed.

    .. math::

        F_{base}(s) = P(s)\,X_{top}(s) + S(s)\,U_{act}(s),\qquad
        P(s) = G_{f x}(s) + s\,G_{f v}(s) = K^*(s)\;(u = 0)

    Parameters
    ----------
    mount : HydraulicMount
    actuator : VoiceCoil
    sample_rate : float
        Controller sample rate, Hz (> 0).
    error : str
        Error signal: ``"f_base"`` (N, the force on the base) or ``"p_chamber"`` (Pa).
    track : str or float
        The track's linear damping; not ``"open"``.
    rubber : {"prony", "elastic"}
        Causal rubber model (a viscous rubber makes P improper).
    reference_frequency : float
        Hz, where the causal rubber matches K (1 + i eta).

    Returns
    -------
    ControlPaths
        ``primary``: ``x_top`` (m) -> ``error`` (N/m: the dynamic stiffness); ``secondary``:
        the drive -> ``error``; ``plant``: the active mount block (base fixed).

    Examples
    --------
    >>> import numpy as np
    >>> from mountctl.mount.presets import yim2002_mount
    >>> from mountctl.active.presets import assumed_voice_coil
    >>> paths = displacement_paths(yim2002_mount(), assumed_voice_coil())
    >>> p, s = paths.at([0.0], sampled=False)  # the static stiffness, N/m
    >>> paths.primary.input_labels, bool(p[0].real > 0)
    (['x_top'], True)
    """
    _check_design(sample_rate, track, "displacement_paths")
    plant = active_hydraulic_mount(
        mount, actuator, track=track, rubber=rubber, reference_frequency=reference_frequency,
        base="fixed",
    )  # fmt: skip
    if error not in ("f_base", "p_chamber"):
        raise ValueError(f"error must be 'f_base' or 'p_chamber', got {error!r}")
    drive = actuator.drive_input
    primary, secondary = _displacement_input(plant, error), plant[error, drive]
    return _sampled(plant, primary, secondary, sample_rate, error, drive, actuator)
