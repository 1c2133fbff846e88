"""The full vehicle over the paper's rough road (Figs. 9-10), in the time domain."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType

import numpy as np

from ... import road
from ...powertrain import yim2002_powertrain
from ...presets import yim2002_engine, yim2002_mount
from ...vehicle import (
    EngineDrive,
    EngineTorque,
    VehicleResponseData,
    default_full_vehicle,
    full_vehicle,
    simulate_linear,
    simulate_nonlinear,
)
from ...vehicle.plots import spectrum_plot
from ...warnings import limits_expected
from ..context import quiet
from ..figures import grid, legend_below, subplots, window_plot

__all__ = [
    "ENGINE_RPM",
    "TRANSIENT",
    "RideStats",
    "RoughRoadResult",
    "cavitating",
    "cavitating_times",
    "compute_rough_road",
    "powertrains",
    "rough_road_plots",
    "running_rms",
]

ENGINE_RPM = 1500.0
"""Engine speed during the road runs, rev/min: 18 mph in third gear of a typical five-speed
front-wheel-drive car (overall ratio about 5.6, tyre rolling radius 0.30 m) is about 1430 rpm;
the paper does not state it."""

TRANSIENT = 2.0
"""Seconds left out of the RMS values (start-up of the road fade-in and the Wk filter)."""

ROAD_BAND = (0.1, 2.83)
"""Spatial-frequency band of the paper's rough road, cycle/m (see
:func:`mountctl.road.paper_rough_road`): above 2.83 cycle/m x 8.05 m/s = 22.8 Hz the road
puts nothing in, so the spectra there hold only the engine orders and the mounts' harmonics."""

RMS_WINDOW = 0.5
"""Window of the running RMS of Figs. 9-10, s (25 cycles of the 50 Hz engine order, a few of
the body's 1-2 Hz modes)."""

ZOOM = 0.2
"""Length of the zoomed time window of Figs. 9-10, s (10 cycles of the 50 Hz engine order)."""


def powertrains():
    """The Table 4 powertrain on hydraulic and on rubber mounts.

    Returns
    -------
    hydraulic, rubber : Powertrain
    """
    return yim2002_powertrain("hydraulic"), yim2002_powertrain("rubber")


@dataclass(frozen=True)
class RideStats:
    """Ride statistics of one run, after :data:`TRANSIENT`.

    Attributes
    ----------
    a_engine_rms, a_engine_peak : float
        Engine vertical acceleration, m/s^2.
    a_body_rms, a_body_peak : float
        Body vertical acceleration at its CG, m/s^2.
    a_body_mount_engine_rms, a_body_mount_engine_peak : float
        Body acceleration at the engine-side mount, m/s^2.
    f_mount_rms, f_mount_peak : float
        Total vertical mount force on the body, N.
    a_body_wk : float
        ISO 2631-1 Wk-weighted RMS of the body acceleration, m/s^2.
    roll_rms : float
        Engine roll (its rotation about the crank axis relative to the body, what the mounts
        see), RMS, rad.
    mount_force_peak : float
        The largest vertical force of any one mount on the body, N.
    """

    a_engine_rms: float
    a_engine_peak: float
    a_body_rms: float
    a_body_peak: float
    a_body_mount_engine_rms: float
    a_body_mount_engine_peak: float
    f_mount_rms: float
    f_mount_peak: float
    a_body_wk: float
    roll_rms: float
    mount_force_peak: float

    @classmethod
    def of(cls, res: VehicleResponseData) -> RideStats:
        """The statistics of a time response.

        Parameters
        ----------
        res : VehicleResponseData
            A run with the outputs ``a_engine``, ``a_body``, ``a_body_mount_engine``,
            ``f_mount``, ``relative_crank_roll_engine`` and ``f_mount_<n>`` per mount.

        Returns
        -------
        RideStats
        """
        out = {}
        for name in ("a_engine", "a_body", "a_body_mount_engine", "f_mount"):
            out[f"{name}_rms"] = res.rms(name, transient=TRANSIENT)
            out[f"{name}_peak"] = res.peak(name, transient=TRANSIENT)
        out["a_body_wk"] = res.weighted_rms("a_body", "Wk", transient=TRANSIENT)
        out["roll_rms"] = res.rms("relative_crank_roll_engine", transient=TRANSIENT)
        per_mount = [k for k in res.output_labels if k.startswith("f_mount_")]
        out["mount_force_peak"] = max(res.peak(k, transient=TRANSIENT) for k in per_mount)
        return cls(**out)


@dataclass(frozen=True, eq=False)
class RoughRoadResult:
    """Time histories of the vehicles over the rough road, and their statistics.

    Attributes
    ----------
    duration : float
        Simulated time, s.
    dt : float
        Output time step, s.
    rpm : float or None
        Engine speed, rev/min; ``None``: engine off (road only).
    rubber : str
        Causal rubber model of the headline runs (``"viscous"`` or ``"prony"``).
    torque : EngineTorque or None
        The engine's torques about the crank axis fed to every run; ``None``: none.
    responses : mapping of str to VehicleResponseData
        By case: ``"hydraulic"`` (nonlinear track), ``"rubber"`` and, with the paper
        variant, ``"paper_hydraulic"`` and ``"paper_rubber"``.
    stats : mapping of str to RideStats
        The statistics of each case.
    """

    duration: float
    dt: float
    rpm: float | None
    rubber: str
    torque: EngineTorque | None
    responses: Mapping[str, VehicleResponseData]
    stats: Mapping[str, RideStats]


def _roads(duration, dt, wheelbase):
    t = np.arange(0.0, duration + 0.5 * dt, dt)
    length = max(200.0, road.PAPER_SPEED * duration + 20.0)  # one realization for all
    left = road.paper_rough_road(length)
    right = road.paper_rough_road(length, seed=2003)
    return t, road.road_inputs(left, t, road.PAPER_SPEED, wheelbase=wheelbase, right=right)


@limits_expected()
def compute_rough_road(
    duration: float = 20.0,
    dt: float = 1e-3,
    rpm: float | None = ENGINE_RPM,
    *,
    rubber: str = "viscous",
    paper_variant: bool = True,
    torque: EngineTorque | None = None,
    log=quiet,
) -> RoughRoadResult:
    """Figs. 9-10: the full vehicle over the paper's rough road at 18 mph.

    Parameters
    ----------
    duration : float
        Simulated time, s.
    dt : float
        Output time step, s.
    rpm : float or None
        Engine speed, rev/min; ``None`` or 0: engine off.
    rubber : {"viscous", "prony"}
        Causal rubber model of the headline runs (``"viscous"``, matched at 10 Hz, or
        ``"prony"``, the constant-loss ladder: slower, 164 states).
    paper_variant : bool
        Also run the paper's own vehicle models (eqs. 10-11, c = 0.24 N s/m, elastic rubber).
    torque : EngineTorque, optional
        The engine's torques about the crank axis (needs ``rpm``), fed to every run as the
        sampled input ``t_engine`` in the phase of the engine drive.
    log : callable
        Progress messages, ``log(str)``.

    Returns
    -------
    RoughRoadResult
    """
    veh = default_full_vehicle()
    pt_h, pt_r = powertrains()
    t, z = _roads(duration, dt, veh.wheelbase)
    drive = EngineDrive(yim2002_engine(), rpm) if rpm else None
    inputs = None if torque is None else torque.inputs(drive, t)
    mounts = {m.name: m.stiffness for m in pt_h.mounts}
    out = {}
    log("  rough road: hydraulic mount, nonlinear track (compiled Dormand-Prince)")
    out["hydraulic"] = simulate_nonlinear(
        full_vehicle(veh, pt_h, track="open", rubber=rubber),
        t,
        mounts=mounts,
        road=z,
        engine=drive,
        inputs=inputs,
    )
    log("  rough road: rubber mount" + (", paper variants" if paper_variant else ""))
    linear = {"rubber": (pt_r, {"rubber": rubber})}
    if paper_variant:
        linear["paper_hydraulic"] = (pt_h, {"track": "paper", "rubber": "elastic"})
        linear["paper_rubber"] = (pt_r, {"rubber": "elastic"})
    for case, (pt, models) in linear.items():
        out[case] = simulate_linear(
            full_vehicle(veh, pt, **models), t, road=z, engine=drive, inputs=inputs
        )
    return RoughRoadResult(
        duration=duration,
        dt=dt,
        rpm=rpm or None,
        rubber=rubber,
        torque=torque,
        responses=MappingProxyType(out),
        stats=MappingProxyType({k: RideStats.of(v) for k, v in out.items()}),
    )


def running_rms(t, y, window: float = RMS_WINDOW) -> np.ndarray:
    """Centred running RMS of a uniformly sampled signal.

    Parameters
    ----------
    t : array_like
        Times, s (uniform step).
    y : array_like
        The signal (any unit).
    window : float
        Window length, s.

    Returns
    -------
    ndarray
        RMS of ``y`` over the window centred on each sample (shorter at the ends), unit of ``y``.
    """
    t, y = np.asarray(t, float), np.asarray(y, float)
    n = max(1, round(window / (t[1] - t[0])))
    c = np.concatenate([[0.0], np.cumsum(y**2)])
    i = np.arange(y.size)
    lo, hi = np.maximum(i - n // 2, 0), np.minimum(i + n - n // 2, y.size)
    return np.sqrt((c[hi] - c[lo]) / (hi - lo))


def cavitating_times(res: VehicleResponseData, mount=None) -> np.ndarray:
    """Times at which any hydraulic mount's chamber falls below the vapour pressure.

    Parameters
    ----------
    res : VehicleResponseData
        The run, as for :func:`cavitating`.
    mount : HydraulicMount, optional
        Its static and vapour pressures (default: Table 3's mount).

    Returns
    -------
    ndarray
        The sample times, s (empty for a rubber-mounted run).
    """
    mask = np.zeros(res.time.shape, bool)
    for below in cavitating(res, mount).values():
        mask |= below
    return res.time[mask]


def cavitating(res: VehicleResponseData, mount=None) -> dict:
    """Where each hydraulic mount's chamber is below the vapour pressure in a run.

    Parameters
    ----------
    res : VehicleResponseData
        A run whose outputs include the chamber gauge pressures ``p_chamber*``, Pa.
    mount : HydraulicMount, optional
        Gives the static and the vapour pressure (default: Table 3's mount).

    Returns
    -------
    dict of str to ndarray of bool
        By chamber-pressure output name, a mask over the run's samples (empty for a
        rubber-mounted run).
    """
    mount = mount or yim2002_mount()
    return {
        name: mount.static_pressure + np.asarray(p) < mount.vapour_pressure
        for name, p in zip(res.output_labels, res.outputs, strict=True)
        if name.startswith("p_chamber")
    }


def _history(fig, axs, data, name, unit):
    """Running RMS (all four runs) over the whole run, and a zoomed window of the headline."""
    ax_rms, ax_zoom = axs
    for key, style, lab in (
        ("rubber", {"color": "k"}, "rubber mount"),
        ("hydraulic", {"color": "C3"}, "hydraulic mount"),
        ("paper_rubber", {"color": "k", "ls": "--", "lw": 0.8}, "rubber, paper variant"),
        ("paper_hydraulic", {"color": "C3", "ls": "--", "lw": 0.8}, "hydraulic, paper variant"),
    ):
        if key not in data:
            continue
        res = data[key]
        ax_rms.plot(res.time, running_rms(res.time, res.outputs[name]), label=lab, **style)
    ax_rms.axvspan(0.0, TRANSIENT, color="0.85", lw=0, label="start-up (left out of the RMS)")
    cav = cavitating_times(data["hydraulic"])
    if cav.size:
        ax_rms.plot(cav, np.zeros_like(cav), "|", color="C1", ms=10, mew=1.5,
                    label="hydraulic chamber cavitates (p < p_vapour)")  # fmt: skip
    ax_rms.set_ylabel(f"running RMS, {RMS_WINDOW:g} s ({unit})")
    ax_rms.set_xlabel("time (s)")
    ax_rms.set_ylim(bottom=0.0)
    ax_rms.set_title("whole run; the paper variant (no rubber loss) grows with run length",
                     fontsize="medium")  # fmt: skip
    t0 = TRANSIENT + 1.0
    for key, style in (("rubber", {"color": "k", "lw": 1.0}), ("hydraulic", {"color": "C3"})):
        window_plot(ax_zoom, data[key], name, t0, ZOOM, **style)
    inside = cav[(cav >= t0) & (cav <= t0 + ZOOM)]
    if inside.size:
        ax_zoom.plot(inside, np.zeros_like(inside), "|", color="C1", ms=10, mew=1.5)
    ax_zoom.set_xlim(t0, t0 + ZOOM)
    ax_zoom.set_ylabel(f"{name} ({unit})")
    ax_zoom.set_xlabel("time (s)")
    ax_zoom.set_title(f"zoom: {ZOOM:g} s of the headline runs (with losses)", fontsize="medium")
    grid(axs)
    legend_below(fig)


def rough_road_plots(result: RoughRoadResult) -> dict:
    """Figs. 9 and 10 (running RMS and a zoomed window) and the spectra of the headline runs.

    Parameters
    ----------
    result : RoughRoadResult
        From :func:`compute_rough_road` with the paper variant.

    Returns
    -------
    dict of str to matplotlib.figure.Figure
        Fig. 9 (engine), Fig. 10 (body), the Welch spectra, by file name.
    """
    data = result.responses
    figs = []
    for name, title in (
        ("a_engine", "Fig. 9: vertical acceleration of the engine"),
        ("a_body", "Fig. 10: vertical acceleration of the body (at its CG)"),
    ):
        fig, axs = subplots(2, 1, figsize=(7.0, 6.6))
        _history(fig, axs, data, name, "m/s$^2$")
        fig.suptitle(title)
        figs.append(fig)
    fig, axs = subplots(1, 2, figsize=(9.0, 4.4))
    top = ROAD_BAND[1] * road.PAPER_SPEED  # Hz: the shortest road wavelength at 18 mph
    order2 = 2 * (result.rpm or 0.0) / 60.0
    for i, (ax, name) in enumerate(zip(axs, ("a_engine", "a_body"), strict=True)):
        for key, style in (("rubber", {"color": "k"}), ("hydraulic", {"color": "C3", "ls": ":"})):
            lab = f"{key} mount" if i == 0 else None
            spectrum_plot(data[key], name, ax, transient=TRANSIENT, label=lab, **style)
        ax.axvspan(top, 60.0, color="0.92", lw=0, label="no road input" if i == 0 else None)
        if order2:
            ax.axvline(order2, color="C0", lw=0.8, ls="--",
                       label=f"engine order 2 ({order2:g} Hz)" if i == 0 else None)  # fmt: skip
        ax.set_xlim(0, 60)
        if ax.get_legend() is not None:
            ax.get_legend().remove()
    fig.suptitle(
        f"Spectra over the rough road (Welch PSD): the road holds {ROAD_BAND[0]:g}-"
        f"{ROAD_BAND[1]:g} cycle/m,\ni.e. up to {top:.1f} Hz at "
        f"{road.PAPER_SPEED:.2f} m/s (18 mph)"
    )
    legend_below(fig, ncols=4)
    figs.append(fig)
    names = (
        "vehicle_fig9_engine_acceleration.png",
        "vehicle_fig10_body_acceleration.png",
        "vehicle_spectra.png",
    )
    return dict(zip(names, figs, strict=True))
