r"""The active mounts in the full vehicle: engine orders and the rough road, passive to active.

The powertrain on its three mounts (:func:`mountctl.vehicle.full_vehicle`) with a voice coil
in every hydraulic mount, each mount's drive

.. math::

    u_n = K(s)\, y_n + u_{ff,n}

the same single-mount feedback K(s) closed at every mount on that mount's own signal y_n
(decentralised), plus a feedforward drive u_ff,n (:func:`active_vehicle`).

**Engine orders.** A converged filtered-x LMS at one engine order is a fixed complex gain
there (:mod:`mountctl.active.fxlms`), so its steady state is the linear plant's frequency
response. With the error signals e (the body's vertical acceleration at the three mounts),
the disturbance d = H_{e f} F + H_{e t} T of the engine's force and torque phasors and the
secondary paths S = H_{e u} (3 x 3), the multichannel filter converges to

.. math::

    u = -S^{-1} d \qquad (W = -P / S \text{ for one mount}),

which cancels the errors; where the largest drive passes the amplifier's rail the drive is
scaled to it, u_clip = u min(1, u_max / max_n |u_n|) (:func:`order_response`).

**Rough road.** The paper's rough road (:func:`mountctl.road.paper_rough_road`) is an ISO 8608
shape, G_d(n) = G_d(n_0) (n / n_0)^-2 on 0.1-2.83 cycle/m, scaled to a 5 cm range: its PSD
through the closed loop (:func:`mountctl.vehicle.road_psd_response`, two independent tracks)
gives the road's part of each output. A feedforward at the engine orders does not change it;
feedback does. With the engine running at one speed the order's line adds in power:

.. math::

    a_w = \Bigl(\int |W_k(f)|^2 S_a(f)\,df + \tfrac12 |W_k(f_o)|^2 |A_o|^2\Bigr)^{1/2}

(ISO 2631-1, :mod:`mountctl.vehicle.comfort`), the figure :func:`vehicle_comparison` reports
against engine speed for the passive, switchable and active mounts.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

import control as ct
import numpy as np

from .._plotting import _axes
from .._validate import speed_grid
from ..engine.drive import EngineDrive, EngineTorque
from ..engine.params import Engine
from ..mount.params import HydraulicMount
from ..mount.rubber import DEFAULT_RUBBER
from ..powertrain.model import Powertrain
from ..powertrain.presets import yim2002_powertrain
from ..road import PAPER_SPEED, iso8608_class_value, iso8608_road, paper_rough_road
from ..vehicle.comfort import weighted_rms_psd, weighting_magnitude
from ..vehicle.frequency import road_psd_response
from ..vehicle.full import full_vehicle
from ..vehicle.params import FullVehicleParams
from .feedback import check_stable
from .params import VoiceCoil
from .results import ActuatorLimitWarning, quantity_name
from .semi_active import SwitchableMount

__all__ = [
    "OrderResponse",
    "RoadResponse",
    "VehicleComparison",
    "active_vehicle",
    "order_response",
    "paper_road_class_value",
    "road_response",
    "vehicle_comparison",
    "vehicle_comparison_plot",
]

ROAD_BAND = (0.1, 2.83)
"""Spatial-frequency band of the paper's rough road, cycle/m (see
:func:`mountctl.road.paper_rough_road`)."""


def _hydraulic_mounts(powertrain: Powertrain) -> list[str]:
    return [m.name for m in powertrain.mounts if isinstance(m.stiffness, HydraulicMount)]


def active_vehicle(
    params: FullVehicleParams,
    powertrain: Powertrain,
    actuator: VoiceCoil,
    controller: ct.StateSpace | None = None,
    *,
    measurement: str = "f_mount",
    mounts=None,
    rubber: str = DEFAULT_RUBBER,
    name: str = "active_vehicle",
) -> ct.StateSpace:
    """The full vehicle with an actuator in every hydraulic mount and each mount's loop closed.

    Parameters
    ----------
    params : FullVehicleParams
        Body, axles and the powertrain's position.
    powertrain : Powertrain
        The powertrain on its mounts; every hydraulic mount gets the actuator.
    actuator : VoiceCoil
        The actuator of each mount (voltage- or current-driven).
    controller : control.StateSpace, optional
        SISO feedback K(s) from a mount's signal to its drive, closed at every mount on that
        mount's own signal (decentralised); None: no feedback (u = u_ff).
    measurement : str
        The per-mount signal K sees: ``"f_mount"`` (N, the mount's vertical force on the body)
        or ``"a_body_mount"`` (m/s^2, the body's vertical acceleration at the mount).
    mounts : sequence of str, optional
        The mounts that carry the actuator (default: every hydraulic mount).
    rubber : {"prony", "viscous", "elastic"}
        Causal rubber model of the mounts.
    name : str
        System name.

    Returns
    -------
    control.StateSpace
        The inputs of :func:`mountctl.vehicle.full_vehicle` and ``u_ff_{n}`` (V, or A
        current-driven: the feedforward drive of mount n); its outputs and ``u_act_{n}``
        (the total drive, V or A), ``i_act_{n}`` (A, voltage-driven), ``x_act_{n}`` (m).

    Raises
    ------
    UnstableLoopError
        If the decentralised loop is unstable.

    Examples
    --------
    >>> from mountctl.vehicle import default_full_vehicle
    >>> from mountctl.powertrain import yim2002_powertrain
    >>> from mountctl.active.presets import assumed_voice_coil
    >>> sys = active_vehicle(default_full_vehicle(), yim2002_powertrain(), assumed_voice_coil())
    >>> sys.input_labels[-3:]
    ['u_ff_engine', 'u_ff_transmission', 'u_ff_rear']
    """
    if not isinstance(actuator, VoiceCoil):
        raise ValueError(f"actuator must be a VoiceCoil, got {actuator!r}")
    if measurement not in ("f_mount", "a_body_mount"):
        raise ValueError(f"measurement must be 'f_mount' or 'a_body_mount', got {measurement!r}")
    hydraulic = _hydraulic_mounts(powertrain) if isinstance(powertrain, Powertrain) else []
    if not hydraulic:
        raise ValueError("active_vehicle needs a Powertrain with hydraulic mounts")
    names = hydraulic if mounts is None else list(mounts)
    if not names or any(n not in hydraulic for n in names):
        raise ValueError(f"mounts must name hydraulic mounts of {hydraulic}, got {mounts!r}")
    veh = full_vehicle(params, powertrain, rubber=rubber, actuators=dict.fromkeys(names, actuator))
    drive = actuator.drive_input
    k = ct.ss([], [], [], [[0.0]]) if controller is None else controller
    if not isinstance(k, ct.StateSpace) or k.ninputs != 1 or k.noutputs != 1:
        raise ValueError(f"controller must be a SISO control.StateSpace, got {controller!r}")
    a, b, c, d = (np.asarray(m, dtype=float) for m in (k.A, k.B, k.C, k.D))
    ctrls = [
        ct.ss(
            a,
            np.hstack([b, np.zeros((b.shape[0], 1))]),
            c,
            np.hstack([d, [[1.0]]]),
            inputs=["y", "u_ff"],
            outputs=["u"],
            name=f"ctrl_{n}",
        )
        for n in names
    ]
    meas = {n: f"{measurement}_{n}" for n in names}
    outs = [o for o in veh.output_labels]
    sys = ct.interconnect(
        [veh, *ctrls],
        connections=[
            *[[f"ctrl_{n}.y", f"{veh.name}.{meas[n]}"] for n in names],
            *[[f"{veh.name}.{drive}_{n}", f"ctrl_{n}.u"] for n in names],
        ],
        inplist=[
            *[[f"{veh.name}.{s}"] for s in veh.input_labels if not s.startswith(drive)],
            *[[f"ctrl_{n}.u_ff"] for n in names],
        ],
        inputs=[*[s for s in veh.input_labels if not s.startswith(drive)],
                *[f"u_ff_{n}" for n in names]],
        outlist=[*[f"{veh.name}.{o}" for o in outs], *[f"ctrl_{n}.u" for n in names]],
        outputs=[*outs, *[f"{drive}_{n}" for n in names]],
        name=name,
        check_unused=False,
        params=dict(veh.params),
    )  # fmt: skip
    if controller is not None:
        check_stable(sys, "decentralised loop of the active mounts in the vehicle")
    return sys


def _drive_names(system) -> list[str]:
    return [s[len("u_ff_") :] for s in system.input_labels if s.startswith("u_ff_")]


@dataclass(frozen=True, eq=False)
class OrderResponse:
    """The vehicle's steady state at one engine order against engine speed.

    Attributes
    ----------
    rpm : ndarray (n,)
        rev/min.
    freq : ndarray (n,)
        The order's frequency, Hz.
    mounts : tuple of str
        The actuated mounts.
    outputs : dict
        ``{output: complex phasors (n,)}`` (SI units of each output).
    drive : ndarray (n, n_m), complex
        Feedforward drive phasors u_ff (V), zeros without feedforward.
    current, stroke : ndarray (n, n_m), complex
        Coil current (A) and piston stroke (m) phasors of the actuated mounts.
    saturated : ndarray (n,) of bool
        Where the drive the filter asks for passes the rail (the drive is scaled to it).
    limits : dict
        ``{"voltage", "current", "stroke": bool array (n,)}``: where each amplitude reaches
        the actuator's limit.
    """

    rpm: np.ndarray
    freq: np.ndarray
    mounts: tuple
    outputs: dict
    drive: np.ndarray
    current: np.ndarray
    stroke: np.ndarray
    saturated: np.ndarray
    limits: dict

    def amplitude(self, output: str) -> np.ndarray:
        """|phasor| of an output against speed (its SI unit)."""
        return np.abs(self.outputs[output])


def _phasors(system, freq, inputs, outputs):
    w = 2 * math.pi * np.asarray(freq, dtype=float)
    sub = system[outputs, inputs]
    h = np.asarray(ct.frequency_response(sub, w).complex)
    return h.reshape(len(outputs), len(inputs), w.size)


def order_response(
    system: ct.StateSpace,
    rpm,
    engine: Engine,
    *,
    torque: EngineTorque | None = None,
    order: float = 2.0,
    feedforward: bool = True,
    error: str = "a_body_mount",
    actuator: VoiceCoil | None = None,
    outputs=("a_body", "z_engine"),
    warn: bool = True,
) -> OrderResponse:
    """Steady state at an engine order, with the converged multichannel feedforward or without.

    .. math::

        d = H_{e f} F + H_{e t} T,\\quad S = H_{e u},\\quad u = -S^{-1} d,\\quad
        u_{clip} = u \\min(1, u_{max} / \\max_n |u_n|),\\quad y = H_{y f} F + H_{y t} T +
        H_{y u} u_{clip}

    Parameters
    ----------
    system : control.StateSpace
        A vehicle with inputs ``f_engine`` (N) and, optionally, ``t_engine`` (N m) and
        ``u_ff_{n}`` (:func:`active_vehicle`; a passive :func:`mountctl.vehicle.full_vehicle`
        has none).
    rpm : array_like
        Crank speeds, rev/min.
    engine : Engine
        The engine force's phasor F = 4 M_p omega^2 R^2 / L (eq. 9, as
        :class:`mountctl.engine.EngineDrive` drives it).
    torque : EngineTorque, optional
        The engine's torque phasor T about the crank axis (on ``t_engine``).
    order : float
        Engine order (2: the in-line four's).
    feedforward : bool
        Converged filter on the ``u_ff`` inputs; False: u_ff = 0.
    error : str
        Per-mount error signal of the filter: ``"a_body_mount"`` (m/s^2) or ``"f_mount"`` (N).
    actuator : VoiceCoil, optional
        Its limits: the drive is scaled to ``max_voltage``; None: no limits.
    outputs : sequence of str
        Further outputs to report (the per-mount ``a_body_mount_{n}``, ``f_mount_{n}`` are
        always reported).
    warn : bool
        Warn (:class:`~mountctl.active.results.ActuatorLimitWarning`) at the speeds where a
        limit is reached.

    Returns
    -------
    OrderResponse
    """
    r = speed_grid(rpm)
    if not isinstance(engine, Engine):
        raise ValueError(f"engine must be an Engine, got {engine!r}")
    f = order * r / 60.0
    omega2 = (2 * math.pi * r / 60.0) ** 2
    drive_ = EngineDrive(engine, 0.0)
    loads = {"f_engine": drive_.force_coefficient * omega2 + 0j}
    if torque is not None:
        loads["t_engine"] = torque.per_omega2 * omega2 + torque.constant
    names = _drive_names(system)
    drives = [d for n in names for d in (f"u_act_{n}", f"i_act_{n}") if d in system.output_labels]
    act_out = [s for n in names for s in (f"i_act_{n}", f"x_act_{n}")]
    err = [f"{error}_{n}" for n in names]
    mount_outs = [
        f"{k}_{m}"
        for m in (names or _hydraulic_names(system))
        for k in ("a_body_mount", "f_mount")
    ]
    want = list(dict.fromkeys([*outputs, *mount_outs, *err, *act_out, *drives]))
    missing = [o for o in (*outputs, *err) if o not in system.output_labels]
    if missing:
        raise ValueError(f"system {system.name!r} has no output(s) {missing}")
    want = [o for o in want if o in system.output_labels]
    h_d = _phasors(system, f, list(loads), want)
    dist = sum(h_d[:, i, :] * v[None, :] for i, v in enumerate(loads.values()))
    u = np.zeros((r.size, len(names)), complex)
    saturated = np.zeros(r.size, bool)
    y = dist
    if names:
        h_u = _phasors(system, f, [f"u_ff_{n}" for n in names], want)
        if feedforward:
            ie = [want.index(e) for e in err]
            s = np.moveaxis(h_u[ie], -1, 0)  # (n_f, n_e, n_u)
            u = -np.linalg.solve(s, np.moveaxis(dist[ie], -1, 0)[..., None])[..., 0]
            if actuator is not None:
                peak = np.abs(u).max(axis=1)
                rail = actuator.drive_limit
                scale = np.minimum(1.0, rail / np.maximum(peak, 1e-300))
                saturated = scale < 1.0
                u = u * scale[:, None]
        y = dist + np.einsum("oif,fi->of", h_u, u)
    out = {o: y[want.index(o)] for o in want}

    def per_mount(prefix):
        rows = [out[f"{prefix}_{n}"] for n in names if f"{prefix}_{n}" in out]
        return np.stack(rows, axis=1) if rows else np.zeros((r.size, 0), complex)

    cur, stroke = per_mount("i_act"), per_mount("x_act")
    limits = {}
    if actuator is not None and names:
        total = per_mount(actuator.drive_input)
        amp = np.abs(total).max(axis=1, initial=0.0)
        limits = {
            "voltage": amp >= actuator.max_voltage * (1 - 1e-9),  # the rail
            "current": np.abs(cur).max(axis=1, initial=0.0) >= actuator.max_current,
            "stroke": np.abs(stroke).max(axis=1, initial=0.0) >= actuator.max_stroke,
        }
        if actuator.current_driven:  # the drive is the current
            limits["current"], limits["voltage"] = amp >= actuator.max_current, 0 * amp > 0
        if warn and any(v.any() for v in limits.values()):
            warnings.warn(
                "order_response: the actuator reaches its limits: "
                + "; ".join(
                    f"{quantity_name(k)} from {r[v][0]:.0f} rpm at {int(v.sum())} of {r.size} "
                    "speeds"
                    for k, v in limits.items()
                    if v.any()
                ),
                ActuatorLimitWarning,
                stacklevel=2,
            )
    return OrderResponse(r, f, tuple(names), out, u, cur, stroke, saturated, limits)


def _hydraulic_names(system) -> list[str]:
    pre = "f_mount_"
    return [s[len(pre) :] for s in system.output_labels if s.startswith(pre)]


def paper_road_class_value(length: float = 200.0, *, seed: int = 2002) -> float:
    """G_d(n_0) of the paper's rough road (:func:`mountctl.road.paper_rough_road`), m^3.

    The profile is the ISO 8608 class A shape on ``ROAD_BAND`` (0.1-2.83 cycle/m) scaled to a
    5 cm range; its class value is class A's times the square of that scale (the ratio of the two
    profiles' variances).

    Parameters
    ----------
    length : float
        Road length, m.
    seed : int
        Seed of the phases.

    Returns
    -------
    float
        m^3.

    Examples
    --------
    >>> round(paper_road_class_value() * 1e6)  # class D's geometric mean is 1024e-6 m^3
    766
    """
    road = paper_rough_road(length, seed=seed, band=ROAD_BAND)
    base = iso8608_road("A", length, seed=seed, band=ROAD_BAND, fade_in=5.0)
    return iso8608_class_value("A") * road.variance / base.variance


@dataclass(frozen=True, eq=False)
class RoadResponse:
    """Output PSDs over the paper's rough road at constant speed.

    Attributes
    ----------
    freq : ndarray
        Hz.
    psd : dict
        ``{output: one-sided PSD}`` ((unit)^2/Hz).
    rms : dict
        ``{output: RMS}`` (unit).
    body_wk : float
        ISO 2631-1 Wk-weighted RMS of ``a_body``, m/s^2.
    speed : float
        m/s.
    class_value : float
        G_d(n_0) of the road, m^3.
    """

    freq: np.ndarray
    psd: dict
    rms: dict
    body_wk: float
    speed: float
    class_value: float


def road_response(
    system: ct.StateSpace,
    outputs=("a_body",),
    freq=None,
    *,
    speed: float = PAPER_SPEED,
    class_value: float | None = None,
) -> RoadResponse:
    """PSD and RMS of outputs over the paper's rough road, two independent tracks.

    The road PSD G_d(n_0) (n / n_0)^-2 on ``ROAD_BAND`` (0.1-2.83 cycle/m) through
    :func:`mountctl.vehicle.road_psd_response` (computed for class A and scaled by
    G_d(n_0) / G_A: the output PSD is linear in it).

    Parameters
    ----------
    system : control.StateSpace
        A full vehicle (inputs ``z_road_fl ... rr``), e.g. :func:`active_vehicle`.
    outputs : sequence of str
        Outputs (``a_body`` is always included for the ISO 2631 figure).
    freq : array_like, optional
        Hz (default 1500 points over 0.3-30 Hz, covering the road's 0.8-23 Hz).
    speed : float
        m/s (default the paper's 18 mph).
    class_value : float, optional
        G_d(n_0), m^3 (default :func:`paper_road_class_value`).

    Returns
    -------
    RoadResponse
    """
    f = np.linspace(0.3, 30.0, 1500) if freq is None else np.asarray(freq, dtype=float)
    g0 = paper_road_class_value() if class_value is None else float(class_value)
    scale = g0 / iso8608_class_value("A")
    psd, rms = {}, {}
    want = list(dict.fromkeys(("a_body", *outputs)))
    roads = [s for s in system.input_labels if s.startswith("z_road_")]
    sub = system[want, roads]  # the road's inputs and the outputs wanted: one response each
    wheelbase = (getattr(system, "params", None) or {}).get("wheelbase")
    for o in want:
        ff, p = road_psd_response(
            sub, o, f, speed, "A", tracks="independent", band=ROAD_BAND, wheelbase=wheelbase
        )
        psd[o] = p * scale
        rms[o] = float(np.sqrt(np.trapezoid(psd[o], ff)))
    return RoadResponse(f, psd, rms, weighted_rms_psd(f, psd["a_body"], "Wk"), float(speed), g0)


@dataclass(frozen=True, eq=False)
class VehicleComparison:
    """Passive, switchable and active mounts in the full vehicle, the engine running.

    Attributes
    ----------
    rpm : ndarray (n,)
        Engine speeds, rev/min.
    cases : tuple of str
        ``"passive"``, ``"switchable"``, ``"active off"``, ``"FxLMS"``, ``"feedback"``,
        ``"feedback + FxLMS"``.
    orders : dict
        ``{case: OrderResponse}`` at the second order (the switchable case: the state of
        each speed, its ``outputs`` picked per speed).
    roads : dict
        ``{case: RoadResponse}``; the switchable case by state (``"switchable idle"``,
        ``"switchable drive"``).
    comfort : dict
        ``{case: ISO 2631 Wk-weighted body acceleration (n,), m/s^2}``, road and order.
    mount_rms : dict
        ``{case: (n, n_m) RMS of the body's vertical acceleration at each mount}``, m/s^2.
    mounts : tuple of str
    idle_state : ndarray (n,) of bool
        Where the switchable mount's bypass is open.
    """

    rpm: np.ndarray
    cases: tuple
    orders: dict
    roads: dict
    comfort: dict
    mount_rms: dict
    mounts: tuple
    idle_state: np.ndarray

    def order_wk(self, case: str) -> np.ndarray:
        """The order's Wk-weighted RMS body acceleration, m/s^2."""
        return _order_wk(self.orders[case])


def _order_wk(order: OrderResponse) -> np.ndarray:
    """Wk-weighted RMS (m/s^2) of an order's body acceleration line (a phasor amplitude)."""
    return np.abs(order.outputs["a_body"]) * weighting_magnitude("Wk", order.freq) / math.sqrt(2)


def _combine(road: RoadResponse, order: OrderResponse, mounts):
    """Wk figure and per-mount RMS from the road's PSD and the order's line (in power)."""
    wk = np.sqrt(road.body_wk**2 + _order_wk(order) ** 2)
    rms = np.stack(
        [
            np.sqrt(road.rms[f"a_body_mount_{m}"] ** 2
                    + 0.5 * np.abs(order.outputs[f"a_body_mount_{m}"]) ** 2)
            for m in mounts
        ],
        axis=1,
    )  # fmt: skip
    return wk, rms


def vehicle_comparison(
    params: FullVehicleParams,
    engine: Engine,
    mount: HydraulicMount,
    switchable: SwitchableMount,
    actuator: VoiceCoil,
    controller: ct.StateSpace,
    rpm,
    *,
    torque: EngineTorque | None = None,
    freq=None,
    rubber: str = DEFAULT_RUBBER,
) -> VehicleComparison:
    """Body acceleration and ride comfort: passive, switchable, active (FxLMS, feedback).

    Parameters
    ----------
    params : FullVehicleParams
    engine : Engine
        Its shaking force (eq. 9) at the powertrain's CG.
    mount : HydraulicMount
        The passive mount at the powertrain's three positions
        (:func:`mountctl.powertrain.yim2002_powertrain`).
    switchable : SwitchableMount
        Its bypass state chosen by speed.
    actuator : VoiceCoil
        In every mount of the active cases.
    controller : control.StateSpace
        The feedback K(s) from each mount's force on the body (``f_mount_{n}``, N) to its
        drive.
    rpm : array_like
        Engine speeds, rev/min.
    torque : EngineTorque, optional
        The engine's torque about the crank axis.
    freq : array_like, optional
        The road's frequency grid, Hz (see :func:`road_response`).
    rubber : {"prony", "viscous", "elastic"}
        Causal rubber model.

    Returns
    -------
    VehicleComparison
    """
    r = speed_grid(rpm)
    pt = yim2002_powertrain(mount)
    names = tuple(_hydraulic_mounts(pt))
    outs = tuple(f"a_body_mount_{m}" for m in names)
    systems = {
        "passive": full_vehicle(params, pt, rubber=rubber),
        "switchable idle": full_vehicle(
            params, yim2002_powertrain(switchable.idle), rubber=rubber
        ),
        "switchable drive": full_vehicle(
            params, yim2002_powertrain(switchable.drive), rubber=rubber
        ),
        "active": active_vehicle(params, pt, actuator, rubber=rubber),
        "feedback": active_vehicle(params, pt, actuator, controller, rubber=rubber),
    }
    g0 = paper_road_class_value()
    roads = {k: road_response(s, outs, freq, class_value=g0) for k, s in systems.items()}
    kw = {"torque": torque, "actuator": actuator}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ActuatorLimitWarning)  # in each result's limits
        orders = {
            "passive": order_response(systems["passive"], r, engine, torque=torque),
            "active off": order_response(systems["active"], r, engine, feedforward=False, **kw),
            "FxLMS": order_response(systems["active"], r, engine, **kw),
            "feedback": order_response(systems["feedback"], r, engine, feedforward=False, **kw),
            "feedback + FxLMS": order_response(systems["feedback"], r, engine, **kw),
        }
    idle = switchable.state(r)
    o_idle = order_response(systems["switchable idle"], r, engine, torque=torque)
    o_drive = order_response(systems["switchable drive"], r, engine, torque=torque)
    orders["switchable"] = OrderResponse(
        r, o_idle.freq, (),
        {k: np.where(idle, o_idle.outputs[k], o_drive.outputs[k]) for k in o_idle.outputs},
        o_idle.drive, o_idle.current, o_idle.stroke, o_idle.saturated, {},
    )  # fmt: skip
    road_of = {"passive": "passive", "active off": "active", "FxLMS": "active",
               "feedback": "feedback", "feedback + FxLMS": "feedback"}  # fmt: skip
    comfort, mount_rms = {}, {}
    for case, key in road_of.items():
        comfort[case], mount_rms[case] = _combine(roads[key], orders[case], names)
    wi, ri = _combine(roads["switchable idle"], orders["switchable"], names)
    wd, rd = _combine(roads["switchable drive"], orders["switchable"], names)
    comfort["switchable"] = np.where(idle, wi, wd)
    mount_rms["switchable"] = np.where(idle[:, None], ri, rd)
    cases = ("passive", "switchable", "active off", "FxLMS", "feedback", "feedback + FxLMS")
    return VehicleComparison(r, cases, orders, roads, comfort, mount_rms, names, idle)


_STYLE = {
    "passive": ("k", "-", 2.5),
    "switchable": ("C2", "-", 1.2),
    "active off": ("0.5", ":", 1.5),
    "FxLMS": ("C0", "-", 2.0),
    "feedback": ("C3", "--", 1.5),
    "feedback + FxLMS": ("C1", "-.", 1.5),
}


def vehicle_comparison_plot(result: VehicleComparison, ax=None, *, floor: float = 1e-4):
    """Body acceleration at the mounts (second order) and the ISO 2631 figure against speed.

    Parameters
    ----------
    result : VehicleComparison
    ax : sequence of two Axes, optional
    floor : float
        m/s^2: values below (a cancelled order) are drawn on it.

    Returns
    -------
    ndarray of Axes
        The order's amplitude at the engine-side mount (top), the Wk-weighted RMS body
        acceleration over the rough road with the engine running (bottom).
    """
    axs = _axes(ax, 2)
    m = result.mounts[0]
    for case in result.cases:
        color, ls, lw = _STYLE.get(case, ("C4", "-", 1.0))
        a = result.orders[case].amplitude(f"a_body_mount_{m}")
        axs[0].semilogy(result.rpm, np.maximum(a, floor), color=color, ls=ls, lw=lw, label=case)
        axs[1].plot(result.rpm, result.comfort[case], color=color, ls=ls, lw=lw, label=case)
    axs[0].set_ylim(floor, None)
    axs[0].set_ylabel(f"order-2 body accel.\nat {m} mount (m/s^2)")
    axs[1].set_ylabel("Wk-weighted RMS\nbody accel. (m/s^2)")
    axs[1].set_xlabel("engine speed (rpm)")
    for a in axs:
        a.grid(True, alpha=0.3)
    return axs
