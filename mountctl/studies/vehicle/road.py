"""The full vehicle over the paper's rough road (Figs. 9-10), in the time domain."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType

import numpy as np

from ... import road
from ...powertrain import yim2002_powertrain
from ...presets import yim2002_engine
from ...vehicle import (
    EngineDrive,
    TimeResponse,
    default_full_vehicle,
    full_vehicle,
    simulate_linear,
    simulate_nonlinear,
)
from ...vehicle.plots import spectrum_plot

__all__ = [
    "ENGINE_RPM",
    "TRANSIENT",
    "RideStats",
    "RoughRoadResult",
    "compute_rough_road",
    "powertrains",
    "rough_road_plots",
]

ENGINE_RPM = 1500.0
"""Engine speed during the road runs, rev/min: 18 mph in third gear of a typical five-speed
front-wheel-drive car (overall ratio about 5.6, tyre rolling radius 0.30 m) is about 1430 rpm;
the paper does not state it."""

TRANSIENT = 2.0
"""Seconds left out of the RMS values (start-up of the road fade-in and the Wk filter)."""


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

    @classmethod
    def of(cls, res: TimeResponse) -> RideStats:
        """The statistics of a time response.

        Parameters
        ----------
        res : TimeResponse
            A run with the outputs ``a_engine``, ``a_body``, ``a_body_mount_engine`` and
            ``f_mount``.

        Returns
        -------
        RideStats
        """
        out = {}
        for name in ("a_engine", "a_body", "a_body_mount_engine", "f_mount"):
            out[f"{name}_rms"] = res.rms(name, transient=TRANSIENT)
            out[f"{name}_peak"] = res.peak(name, transient=TRANSIENT)
        out["a_body_wk"] = res.weighted_rms("a_body", "Wk", transient=TRANSIENT)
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
    responses : mapping of str to TimeResponse
        By case: ``"hydraulic"`` (nonlinear track), ``"rubber"`` and, with the paper
        variant, ``"paper_hydraulic"`` and ``"paper_rubber"``.
    stats : mapping of str to RideStats
        The statistics of each case.
    """

    duration: float
    dt: float
    rpm: float | None
    rubber: str
    responses: Mapping[str, TimeResponse]
    stats: Mapping[str, RideStats]


def _roads(duration, dt, wheelbase):
    t = np.arange(0.0, duration + 0.5 * dt, dt)
    length = max(200.0, road.PAPER_SPEED * duration + 20.0)  # one realization for all
    left = road.paper_rough_road(length)
    right = road.paper_rough_road(length, seed=2003)
    return t, road.road_inputs(left, t, road.PAPER_SPEED, wheelbase=wheelbase, right=right)


def compute_rough_road(
    duration: float = 20.0,
    dt: float = 1e-3,
    rpm: float | None = ENGINE_RPM,
    *,
    rubber: str = "viscous",
    paper_variant: bool = True,
    log=None,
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
    log : callable, optional
        Progress messages, ``log(str)``.

    Returns
    -------
    RoughRoadResult
    """
    log = log or (lambda message: None)
    veh = default_full_vehicle()
    pt_h, pt_r = powertrains()
    t, z = _roads(duration, dt, veh.wheelbase)
    drive = EngineDrive(yim2002_engine(), rpm) if rpm else None
    mounts = {m.name: m.stiffness for m in pt_h.mounts}
    out = {}
    log("  rough road: hydraulic mount, nonlinear track (CasADi/CVODES)")
    out["hydraulic"] = simulate_nonlinear(
        full_vehicle(veh, pt_h, track="open", rubber=rubber),
        t,
        mounts=mounts,
        road=z,
        engine=drive,
    )
    log("  rough road: rubber mount" + (", paper variants" if paper_variant else ""))
    out["rubber"] = simulate_linear(
        full_vehicle(veh, pt_r, rubber=rubber), t, road=z, engine=drive
    )
    if paper_variant:
        out["paper_hydraulic"] = simulate_linear(
            full_vehicle(veh, pt_h, track="paper", rubber="elastic"), t, road=z, engine=drive
        )
        out["paper_rubber"] = simulate_linear(
            full_vehicle(veh, pt_r, rubber="elastic"), t, road=z, engine=drive
        )
    return RoughRoadResult(
        duration=duration,
        dt=dt,
        rpm=rpm or None,
        rubber=rubber,
        responses=MappingProxyType(out),
        stats=MappingProxyType({k: RideStats.of(v) for k, v in out.items()}),
    )


def rough_road_plots(result: RoughRoadResult) -> dict:
    """Figs. 9 and 10 (headline and paper variant) and the spectra of the headline runs.

    Parameters
    ----------
    result : RoughRoadResult
        From :func:`compute_rough_road` with the paper variant.

    Returns
    -------
    dict of str to matplotlib.figure.Figure
        Fig. 9 (engine), Fig. 10 (body), the Welch spectra, by file name.
    """
    import matplotlib.pyplot as plt

    data = result.responses
    figs = []
    for name, title in (
        ("a_engine", "Fig. 9: vertical acceleration of the engine"),
        ("a_body", "Fig. 10: vertical acceleration of the body (at its CG)"),
    ):
        fig, axs = plt.subplots(2, 1, sharex=True, figsize=(7.0, 6.0), layout="constrained")
        for ax, (h, r, lab) in zip(
            axs,
            (
                ("hydraulic", "rubber", "nonlinear hydraulic vs rubber (with losses)"),
                ("paper_hydraulic", "paper_rubber", "paper variant (eqs. 10-11, no rubber loss)"),
            ),
            strict=True,
        ):
            ax.plot(data[r].time, data[r][name], "k-", lw=0.6, label="rubber mount")
            ax.plot(data[h].time, data[h][name], "C3:", lw=0.9, label="hydraulic mount")
            ax.set_ylabel(f"{name} (m/s$^2$)")
            ax.set_title(lab, fontsize="medium")
            ax.grid(True, alpha=0.3)
            ax.legend(fontsize="small", loc="upper right")
        axs[-1].set_xlabel("time (s)")
        fig.suptitle(title)
        figs.append(fig)
    fig, axs = plt.subplots(1, 2, figsize=(9.0, 3.8), layout="constrained")
    for ax, name in zip(axs, ("a_engine", "a_body"), strict=True):
        for key, style in (("rubber", {"color": "k"}), ("hydraulic", {"color": "C3", "ls": ":"})):
            spectrum_plot(data[key], name, ax, transient=TRANSIENT, label=f"{key} mount", **style)
        ax.set_xlim(0, 60)
    fig.suptitle("Spectra over the rough road (Welch PSD)")
    figs.append(fig)
    names = (
        "vehicle_fig9_engine_acceleration.png",
        "vehicle_fig10_body_acceleration.png",
        "vehicle_spectra.png",
    )
    return dict(zip(names, figs, strict=True))
