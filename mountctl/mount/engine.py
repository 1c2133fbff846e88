"""The engine on the mount: reciprocating excitation (eq. 9) and its periodic response.

Crank-slider kinematics of one cylinder, crank angle theta = omega t, crank radius R, rod
length L: the piston rises x(theta) = R cos(theta) + sqrt(L^2 - R^2 sin^2(theta)) above the crank
axis. The inertia force of the reciprocating mass M_p on the block, -M_p d^2x/dt^2, summed over
an in-line four (crank angles 0, 180, 180, 0 deg), has no first order; its series is

.. math::

    F(t) = 4 M_p R \\omega^2 \\left[A_2 \\cos 2\\omega t + A_4 \\cos 4\\omega t + \\dots\\right],
    \\quad A_2 = \\lambda + \\tfrac{\\lambda^3}{4} + \\tfrac{15\\lambda^5}{128} + \\dots,
    \\ \\lambda = R/L

whose leading term is the paper's F_en = 4 M_p omega^2 R^2/L cos 2 omega t (eq. 9). The exact
series is computed here numerically from the kinematics, not truncated.
"""

from __future__ import annotations

import math

import control as ct
import numpy as np

from .._validate import harmonics_count, speed_grid
from ..bodies import point_mass
from ..nonlinear.harmonic_balance import HBOptions, solve_periodic
from ..nonlinear.lure import LurePlant
from .blocks import mount_block
from .channels import block_channels, nonlinear_channels
from .params import Engine, HydraulicMount, RubberMount
from .results import EngineResponseResult
from .stiffness import min_pressure

__all__ = [
    "EngineResponseResult",
    "engine_mass",
    "engine_on_mount",
    "engine_plant",
    "engine_response",
    "shaking_force_harmonics",
]

FORCE_MODELS = ("paper", "exact")


def shaking_force_harmonics(engine: Engine, rpm, harmonics: int, model: str = "paper"):
    """Phasors of the vertical shaking force at harmonics k = 0..H of 2 x crank frequency, N.

    ``model="paper"``: only k = 1, 4 M_p omega^2 R^2 / L (eq. 9). ``"exact"``: the exact
    crank-slider series of the in-line four (orders 2, 4, 6, ... of the crank speed).
    Returns an array of shape (n_rpm, H + 1), phasor convention F = Re sum F_k e^{i k 2 omega t}.
    """
    rpm = speed_grid(rpm)
    harmonics = harmonics_count(harmonics)
    amp = engine.shaking_force_amplitude(rpm)
    out = np.zeros((rpm.size, harmonics + 1), complex)
    if model == "paper":
        out[:, 1] = amp
        return out
    if model != "exact":
        raise ValueError(f"force model must be one of {FORCE_MODELS}, got {model!r}")
    n = 4096
    theta = 2 * math.pi * np.arange(n) / n
    r, length = engine.crank_radius, engine.rod_length
    total = np.zeros(n)
    for phase in (0.0, math.pi, math.pi, 0.0):
        th = theta + phase
        s = r * np.sin(th)
        root = np.sqrt(length**2 - s**2)
        # d^2x/dtheta^2 of x = R cos + sqrt(L^2 - R^2 sin^2)
        acc = (
            -r * np.cos(th)
            - (r**2 * np.cos(2 * th)) / root
            - (r**4 * np.sin(2 * th) ** 2) / (4 * root**3)
        )
        total -= acc  # force on the block per unit M_p omega^2
    coef = np.fft.rfft(total) / n
    k2 = 2 * np.arange(harmonics + 1)  # orders 0, 2, 4, ... of the crank angle
    series = 2 * coef[k2]
    series[0] = coef[0]
    omega = 2 * math.pi * rpm / 60
    return engine.reciprocating_mass * omega[:, None] ** 2 * series[None, :]


def engine_on_mount(
    engine,
    mount,
    *,
    track="small_amplitude",
    rubber: str = "viscous",
    reference_frequency: float = 10.0,
    name: str = "engine_on_mount",
) -> ct.StateSpace:
    """The paper's eq. (9) system: the engine on one mount on a rigid base.

    .. math::

        M_{en} \\ddot x_{en} = F_{en}(t) + f_{top} - M_{en} g

    Parameters
    ----------
    engine : Engine or float
        The engine, or its mass on the mount, kg.
    mount : RubberMount or HydraulicMount
        The mount's parameters.
    track : str or float
        The track's linear damping (see :func:`~mountctl.mount.laws.track_damping`), or
        ``"open"`` to leave its nonlinear channel open.
    rubber : {"viscous", "prony", "elastic"}
        Causal model of the rubber losses.
    reference_frequency : float
        Hz, where the causal rubber matches K (1 + i eta).
    name : str
        System name.

    Returns
    -------
    control.StateSpace
        Inputs ``f_engine`` (N), ``gravity`` (m/s^2) and, when open, the channel inputs
        ``f_track_mount`` (and ``f_cage_mount``); outputs ``z_engine, v_engine, a_engine``
        (m, m/s, m/s^2), ``f_mount`` (the force transmitted to the base, N), ``p_chamber``
        (Pa) for a hydraulic mount and, when open, ``v_chamber_mount`` (and ``x_plate_mount``).

    Examples
    --------
    >>> from mountctl.mount.presets import yim2002_engine, yim2002_mount
    >>> sys = engine_on_mount(yim2002_engine(), yim2002_mount(), track="open")
    >>> sys.input_labels
    ['f_engine', 'gravity', 'f_track_mount']
    """
    if not isinstance(mount, HydraulicMount | RubberMount):
        raise ValueError(f"mount must be a HydraulicMount or RubberMount, got {mount!r}")
    eng = point_mass(engine_mass(engine), name="engine")
    mnt = mount_block(
        mount, name="mount", track=track, rubber=rubber, reference_frequency=reference_frequency
    )
    inplist = [["engine.f"], ["engine.g"]]
    inputs = ["f_engine", "gravity"]
    outlist = ["engine.z", "engine.v", "engine.a", "mount.f_base"]
    outputs = ["z_engine", "v_engine", "a_engine", "f_mount"]
    if "p_chamber" in mnt.output_labels:
        outlist.append("mount.p_chamber")
        outputs.append("p_chamber")
    is_open = isinstance(mount, HydraulicMount) and isinstance(track, str) and track == "open"
    chans = nonlinear_channels(mount) if is_open else []
    named = [c.renamed("mount") for c in chans]
    return ct.interconnect(
        [eng, mnt],
        connections=[
            ["mount.x_top", "engine.z"],
            ["mount.v_top", "engine.v"],
            ["engine.f", "mount.f_top"],
        ],
        inplist=inplist + [[f"mount.{c.input}"] for c in chans],
        inputs=inputs + [c.input for c in named],
        outlist=outlist + [f"mount.{c.output}" for c in chans],
        outputs=outputs + [c.output for c in named],
        name=name,
        check_unused=False,
    )


def engine_mass(engine) -> float:
    """The mass on the mount of an engine, kg.

    Parameters
    ----------
    engine : Engine or float
        An :class:`~mountctl.mount.params.Engine`, or the mass itself (kg, > 0).

    Returns
    -------
    float
        kg.
    """
    if isinstance(engine, Engine):
        return engine.mass
    if isinstance(engine, int | float) and not isinstance(engine, bool) and engine > 0:
        return float(engine)
    raise ValueError(f"engine must be an Engine or a positive mass (kg), got {engine!r}")


def engine_plant(mount, engine: Engine) -> LurePlant:
    """Lur'e plant of the engine on the mount (:func:`engine_on_mount`, eq. 9).

    Parameters
    ----------
    mount : RubberMount or HydraulicMount
        The mount's parameters.
    engine : Engine
        The engine on it.

    Returns
    -------
    LurePlant
        Excited by ``f_engine`` (N); outputs ``z_engine`` (m), ``f_mount`` (N) and, for a
        hydraulic mount, ``p_chamber`` (Pa); its open channels are named ``<channel>_mount``.
    """
    hyd = isinstance(mount, HydraulicMount)
    return LurePlant(
        lambda f_ref: engine_on_mount(
            engine,
            mount,
            track="open" if hyd else "small_amplitude",
            rubber="viscous",
            reference_frequency=f_ref,
        ),
        excitation={"f_engine": 0},
        channels=block_channels(mount, "mount"),
        outputs=["z_engine", "f_mount", *(["p_chamber"] if hyd else [])],
    )


def engine_response(
    mount,
    engine: Engine,
    rpm,
    harmonics: int = 1,
    *,
    force: str = "paper",
    options: HBOptions | None = None,
) -> EngineResponseResult:
    """Engine displacement and transmitted force against engine speed (eq. 9, Figs. 5-6).

    Parameters
    ----------
    mount : HydraulicMount or RubberMount
    engine : Engine
    rpm : array_like
        Crankshaft speeds, rev/min (> 0).
    harmonics : int
        Harmonics of the excitation frequency 2 omega balanced (1: the paper's method, with
        C_e evaluated at 2 omega).
    force : {"paper", "exact"}
        The paper's second-order force, or the exact crank-slider series (all even orders).
    options : HBOptions, optional
    """
    if not isinstance(engine, Engine):
        raise ValueError(f"engine must be an Engine, got {engine!r}")
    if not isinstance(mount, HydraulicMount | RubberMount):
        raise ValueError(f"mount must be a RubberMount or HydraulicMount, got {mount!r}")
    r = speed_grid(rpm)
    h = harmonics_count(harmonics)
    forcing = shaking_force_harmonics(engine, r, h, force)[None]
    plant = engine_plant(mount, engine)
    sol = solve_periodic(
        plant,
        2 * r / 60.0,
        forcing,
        h,
        options,
        describe=lambda ia, jf: f"{r[jf]:g} rpm (excitation {2 * r[jf] / 60:g} Hz)",
    )
    z = sol.z[0]
    hyd = isinstance(mount, HydraulicMount)
    return EngineResponseResult(
        mount=mount,
        engine=engine,
        rpm=r,
        harmonics=h,
        force_model=force,
        displacement=np.abs(z[:, 1, 0]),
        transmitted_force=np.abs(z[:, 1, 1]),
        displacement_harmonics=z[:, :, 0],
        force_harmonics=z[:, :, 1],
        excitation=forcing[0],
        chamber_pressure=np.abs(z[:, 1, 2]) if hyd else np.zeros(r.size),
        min_pressure=min_pressure(mount, z[:, :, 2]) if hyd else None,
        options=sol.options,
    )
