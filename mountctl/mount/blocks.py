"""Linear mount blocks: python-control ``StateSpace`` two-ports with named signals (eqs. 10-11).

Conventions used everywhere in mountctl:

* +z up; ``x_top``/``v_top`` and ``x_base``/``v_base`` are the absolute displacements (m) and
  velocities (m/s) of the two bodies the mount connects, along the mount axis. Velocities are
  inputs because a viscous element k + c s is improper and cannot be a state-space block
  otherwise.
* ``f_top``/``f_base`` are the forces (N, +z up) the mount applies to those bodies;
  ``f_base = -f_top`` (paper eq. 11).
* the dynamic stiffness is K* = f_base / x_top with the base fixed, phasors e^{+i omega t};
  a dissipative mount has a positive loss angle.

The hydraulic block's fluid states are the chamber displacement ``x_chamber`` and velocity
``v_chamber`` (chamber coordinates, relative to the base, see :mod:`mountctl.mount.laws`). Its
nonlinear channel is the input ``f_track`` (the track's loss force in chamber coordinates) and the
output ``v_chamber``; the solvers close the loss law around it. With a linear damping
(``track=...``, see :func:`mountctl.mount.stiffness.linear_track`) the builder closes it
internally.

The state-space matrices are assembled by :mod:`mountctl.mount.block_matrices`, which also
builds the rubber mount (:func:`rubber_mount`, re-exported here: it has no track to resolve);
the hydraulic builder here resolves the track option
(:func:`mountctl.mount.stiffness.linear_track`, the harmonic balance's linearization included)
first.
"""

from __future__ import annotations

from collections.abc import Mapping

import control as ct

from .block_matrices import hydraulic_matrices, rubber_mount
from .params import HydraulicMount, RubberMount
from .rubber import DEFAULT_RUBBER
from .stiffness import linear_track

__all__ = [
    "PORT_INPUTS",
    "PORT_OUTPUTS",
    "hydraulic_mount",
    "mount_block",
    "port_block",
    "rubber_mount",
]


def hydraulic_mount(
    params: HydraulicMount,
    *,
    name: str = "mount",
    track="small_amplitude",
    chamber_amplitude: float | None = None,
    frequency: float | None = None,
    amplitude: float | None = None,
    rubber: str = DEFAULT_RUBBER,
    reference_frequency: float | None = None,
    base: str = "free",
    rename: Mapping[str, str] | None = None,
    actuator=None,
    static_stiffness: float | None = None,
) -> ct.StateSpace:
    """Hydraulic mount (paper Fig. 4, eqs. 4-7 and 10-11) as an LTI two-port.

    .. math::

        M_e \\ddot x_c = F_b - f_{track},\\quad F_b = K_b^*(x_r - x_c),\\quad
        f_{base} = -f_{top} = K_m^* x_r + F_b,\\quad p = -F_b / A_c

    with x_r = x_top - x_base and the rubber K^* replaced by its causal model (``rubber``).
    With ``rubber="elastic"`` and ``track="paper"`` this is exactly the paper's eqs. (10)-(11)
    in chamber coordinates (x_c = (A_t/A_c) x_i).

    Parameters
    ----------
    params : HydraulicMount
    name : str
        System name for ``ct.interconnect``.
    track : "open", "small_amplitude", "paper", "equivalent", "harmonic_balance" or float
        ``"open"`` keeps the nonlinear channel open: input ``f_track`` (N, loss force on the
        fluid in chamber coordinates). Otherwise the channel is closed with the linear damping
        the method gives (N s/m, chamber coordinates; :func:`mountctl.mount.stiffness.linear_track`
        resolves the name, :func:`mountctl.mount.laws.track_damping` for all but
        ``"harmonic_balance"``); the default is the small-amplitude (laminar) limit of the loss
        law.
    chamber_amplitude, frequency : float, optional
        m and Hz, for ``track="equivalent"``.
    amplitude : float, optional
        Top displacement amplitude (m) for ``track="harmonic_balance"`` (with ``frequency``):
        the damping of the one-term harmonic balance at that operating point.
    rubber : {"prony", "viscous", "elastic"}
        Causal model of the rubber and bulge losses, see :mod:`mountctl.mount.rubber` (the
        default four-state ladder's static stiffness is below K_m, see :func:`rubber_mount`).
    reference_frequency : float, optional
        Hz, where the causal rubber equals K (1 + i eta): default ``frequency`` when given
        (so an operating-point block matches :func:`mountctl.mount.dynamic_stiffness` there),
        else 10 Hz.
    base : {"free", "fixed"}
        ``"fixed"``: the base does not move and is no input (inputs ``x_top, v_top`` only).
    rename : mapping, optional
        New names for any of the signals.
    actuator : record, optional
        An actuator piston on the upper chamber (a
        :class:`mountctl.active.params.VoiceCoil`): adds its states, its drive input
        ``u_act`` (V; ``i_act``, A, current-driven) and outputs ``i_act``, ``x_act``,
        ``v_act`` (see :func:`mountctl.mount.block_matrices.hydraulic_matrices`).
    static_stiffness : float, optional
        N/m, the main rubber's stiffness at 0 Hz, the block's static stiffness (``rubber=
        "prony"`` only; see :func:`rubber_mount`).

    Returns
    -------
    control.StateSpace
        Inputs ``x_top, v_top, x_base, v_base`` (``x_top, v_top`` with the base fixed; and
        ``f_track`` when open, and ``dp_cavitation`` (Pa) open under ``cavitation="model"``,
        see :mod:`mountctl.mount.cavitation`); outputs
        ``f_top, f_base`` (N), ``p_chamber`` (Pa, gauge, eq. 6; compression raises it),
        ``x_chamber`` (m), ``v_chamber`` (m/s) (open under ``cavitation="model"``, first
        ``p_linear``, Pa, the bulge law's gauge pressure); states ``x_chamber, v_chamber``, Prony
        branches. With a decoupler (:class:`mountctl.mount.params.Decoupler`) also the plate states
        ``x_plate, v_plate`` (m, m/s), the output ``x_plate`` and, when open, the input
        ``f_cage`` (N, the cage's contact force on the plate, see
        :func:`mountctl.mount.laws.cage_force`); closed, the plate floats on its membrane with
        the cage's small-signal stiffness (the small-amplitude limit inside the gap).

    Notes
    -----
    An unsteady track (``track_flow="unsteady"``) enters the block through the four-state
    rational fit of its Womersley impedance (:mod:`mountctl.mount.track_flow`): within 0.93 %
    of the exact impedance, it moves the block's K* by up to 2.66 % in |K*| and 1.08 deg in the
    loss angle near the track resonance (9.7 Hz for Table 3, Prony rubber).

    The decoupler plate (area A_d, mass m_d) sweeps a volume A_d x_d that bypasses the track:
    the bulge deformation becomes x_r - x_c - (A_d/A_c) x_d and the plate obeys
    m_d a_d = (A_d/A_c) F_b - k_d x_d - c_d v_d - f_cage (the chamber pressure -F_b/A_c
    pushes on it).

    Examples
    --------
    The block's static stiffness is the main rubber's, K_m (the fluid carries no static load):

    >>> import control as ct
    >>> from mountctl.mount.presets import yim2002_mount
    >>> block = hydraulic_mount(yim2002_mount(), rubber="elastic", base="fixed")
    >>> block.input_labels
    ['x_top', 'v_top']
    >>> block.output_labels[:3]
    ['f_top', 'f_base', 'p_chamber']
    >>> k_static = ct.dcgain(block)[1, 0]  # f_base per x_top, N/m
    >>> round(float(k_static) / 1e3)  # N/mm
    393
    """
    if not isinstance(params, HydraulicMount):
        raise ValueError(f"params must be a HydraulicMount, got {params!r}")
    resolved = linear_track(
        params, track, chamber_amplitude=chamber_amplitude, frequency=frequency,
        amplitude=amplitude,
    )  # fmt: skip
    return hydraulic_matrices(
        params, name=name, track=resolved, rubber=rubber, base=base, rename=rename,
        reference_frequency=frequency if reference_frequency is None else reference_frequency,
        actuator=actuator, static_stiffness=static_stiffness,
    )  # fmt: skip


def mount_block(params, **kwargs) -> ct.StateSpace:
    """The LTI two-port of either mount type (dispatch to the two builders).

    Parameters
    ----------
    params : RubberMount or HydraulicMount
        The mount's parameters.
    **kwargs
        Options of :func:`hydraulic_mount` or :func:`rubber_mount` (the track options are
        dropped for a rubber mount).

    Returns
    -------
    control.StateSpace
    """
    if isinstance(params, HydraulicMount):
        return hydraulic_mount(params, **kwargs)
    if isinstance(params, RubberMount):
        for key in ("track", "chamber_amplitude", "frequency", "amplitude"):
            kwargs.pop(key, None)
        return rubber_mount(params, **kwargs)
    raise ValueError(f"not a mount parameter set: {params!r}")


PORT_INPUTS = ("x_top", "v_top", "x_base", "v_base")
"""The two-port's inputs: absolute displacements (m) and velocities (m/s) of its two bodies."""
PORT_OUTPUTS = ("f_top", "f_base")
"""The two-port's outputs: the forces on its two bodies, N."""


def port_block(block: ct.StateSpace) -> ct.StateSpace:
    """A mount block with its two-port signals only, for a closed interconnection.

    The hydraulic block also outputs its chamber signals (``p_chamber``, ``x_chamber``,
    ``v_chamber``, ...) and may have more inputs; ``ct.interconnect`` warns about every output
    a study leaves unconnected. This keeps the inputs ``x_top, v_top, x_base, v_base`` and the
    outputs ``f_top, f_base`` (python-control's ``sys[outputs, inputs]``, labels and name kept).

    Parameters
    ----------
    block : control.StateSpace
        A mount block (:func:`hydraulic_mount`, :func:`rubber_mount`, :func:`mount_block`)
        with its nonlinear channels closed.

    Returns
    -------
    control.StateSpace
        The same states, 4 inputs and 2 outputs.

    Examples
    --------
    >>> import mountctl
    >>> ports = port_block(hydraulic_mount(mountctl.presets.yim2002_mount()))
    >>> ports.input_labels, ports.output_labels
    (['x_top', 'v_top', 'x_base', 'v_base'], ['f_top', 'f_base'])
    """
    missing = [s for s in (*PORT_INPUTS, *PORT_OUTPUTS)
               if s not in (*block.input_labels, *block.output_labels)]  # fmt: skip
    if missing:
        raise ValueError(f"{block.name!r} is not a mount two-port: it has no {missing}")
    extra = [s for s in block.input_labels if s not in PORT_INPUTS]
    if extra:
        raise ValueError(
            f"{block.name!r} has inputs beyond the two-port ({extra}): close its nonlinear "
            "channels first (track='small_amplitude', 'equivalent', ... or a damping)"
        )
    rows = [block.output_labels.index(s) for s in PORT_OUTPUTS]
    cols = [block.input_labels.index(s) for s in PORT_INPUTS]
    sub = block[rows, cols]
    return ct.ss(sub.A, sub.B, sub.C, sub.D, inputs=list(PORT_INPUTS),
                 outputs=list(PORT_OUTPUTS), states=list(block.state_labels),
                 name=block.name)  # fmt: skip
