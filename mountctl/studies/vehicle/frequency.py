"""The full vehicle in the frequency domain: ISO 8608 class C road and transfer functions."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType

import numpy as np

from ... import road
from ...mount.plots import transmissibility_plot
from ...vehicle import (
    comfort,
    default_full_vehicle,
    full_vehicle,
    road_psd_response,
    vehicle_transfers,
)
from ..figures import grid, legend_below, subplots
from .road import powertrains

__all__ = [
    "ClassCCase",
    "ClassCResult",
    "TransfersResult",
    "class_c_plot",
    "compute_class_c",
    "compute_transfers",
    "transfers_plot",
]

ISO_BAND = (0.011, 2.83)
"""Spatial frequency band of ISO 8608, cycle/m."""

TRANSFERS = {
    "road_to_body_acceleration": "road to body acceleration (1/s$^2$)",
    "road_to_engine_acceleration": "road to engine acceleration (1/s$^2$)",
    "engine_force_to_body_force": "engine force to body force",
}
"""The transfer functions of :func:`transfers_plot` and their panel titles."""


@dataclass(frozen=True, eq=False)
class ClassCCase:
    """Output spectra and RMS of one vehicle on the class C road.

    Attributes
    ----------
    a_engine_psd, a_body_psd : ndarray
        PSD of the engine and body vertical acceleration, (m/s^2)^2/Hz.
    a_engine_rms, a_body_rms : float
        Their RMS over the frequency grid, m/s^2.
    a_body_wk : float
        ISO 2631-1 Wk-weighted RMS of the body acceleration, m/s^2.
    """

    a_engine_psd: np.ndarray
    a_body_psd: np.ndarray
    a_engine_rms: float
    a_body_rms: float
    a_body_wk: float


@dataclass(frozen=True, eq=False)
class ClassCResult:
    """ISO 8608 class C road, independent tracks, linear models.

    Attributes
    ----------
    freq : ndarray
        Frequencies, Hz.
    speed : float
        Vehicle speed, m/s.
    hydraulic, rubber : ClassCCase
        The vehicle on hydraulic mounts (small-amplitude limit) and on rubber mounts.
    """

    freq: np.ndarray
    speed: float
    hydraulic: ClassCCase
    rubber: ClassCCase


@dataclass(frozen=True, eq=False)
class TransfersResult:
    """Road-to-acceleration and engine-force transfer functions of the full vehicle.

    Attributes
    ----------
    freq : ndarray
        Frequencies, Hz.
    speed : float
        Vehicle speed (for the wheelbase delay), m/s.
    hydraulic, rubber : mapping of str to FrequencyResponseResult
        :func:`mountctl.vehicle.vehicle_transfers` of each vehicle.
    """

    freq: np.ndarray
    speed: float
    hydraulic: Mapping
    rubber: Mapping


def compute_class_c(freq=None, speed: float = road.PAPER_SPEED) -> ClassCResult:
    """ISO 8608 class C road, independent tracks: output PSDs and RMS, linear models.

    The hydraulic mount in its small-amplitude (laminar) limit; frequency domain
    (:func:`mountctl.vehicle.road_psd_response`) over ISO 8608's band 0.011-2.83 cycle/m.

    Parameters
    ----------
    freq : array_like, optional
        Frequencies, Hz (default 4000 points over 0.05-40 Hz).
    speed : float
        Vehicle speed, m/s.

    Returns
    -------
    ClassCResult
    """
    veh = default_full_vehicle()
    f = np.linspace(0.05, 40.0, 4000) if freq is None else np.asarray(freq, dtype=float)
    road_kw = {"wheelbase": veh.wheelbase, "tracks": "independent", "band": ISO_BAND}
    cases = {}
    for key, pt in zip(("hydraulic", "rubber"), powertrains(), strict=True):
        sys = full_vehicle(veh, pt)
        row = {}
        for name in ("a_engine", "a_body"):
            ff, psd = road_psd_response(sys, name, f, speed, "C", **road_kw)
            row[f"{name}_psd"] = psd
            row[f"{name}_rms"] = float(np.sqrt(np.trapezoid(psd, ff)))
        row["a_body_wk"] = comfort.weighted_rms_psd(ff, row["a_body_psd"], "Wk")
        cases[key] = ClassCCase(**row)
    return ClassCResult(freq=f, speed=speed, **cases)


def compute_transfers(freq=None, speed: float = road.PAPER_SPEED) -> TransfersResult:
    """Road-to-acceleration and engine-force transfer functions of the full vehicle.

    Parameters
    ----------
    freq : array_like, optional
        Frequencies, Hz (default 600 points, log-spaced over 0.32-50 Hz).
    speed : float
        Vehicle speed, m/s.

    Returns
    -------
    TransfersResult
    """
    veh = default_full_vehicle()
    f = np.logspace(-0.5, 1.7, 600) if freq is None else np.asarray(freq, dtype=float)
    cases = {
        key: MappingProxyType(
            vehicle_transfers(full_vehicle(veh, pt), f, speed, wheelbase=veh.wheelbase)
        )
        for key, pt in zip(("hydraulic", "rubber"), powertrains(), strict=True)
    }
    return TransfersResult(freq=f, speed=speed, **cases)


def transfers_plot(result: TransfersResult):
    """The three transfer functions, rubber against hydraulic.

    Parameters
    ----------
    result : TransfersResult
        From :func:`compute_transfers`.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, axs = subplots(1, 3, figsize=(12.0, 3.8))
    for ax, (key, title) in zip(axs, TRANSFERS.items(), strict=True):
        transmissibility_plot(result.rubber[key], ax, label="rubber", color="k")
        transmissibility_plot(result.hydraulic[key], ax, label="hydraulic (laminar)", ls=":")
        ax.set_xscale("log")
        ax.set_ylabel("|H|")
        ax.set_title(title, fontsize="medium")
    return fig


def class_c_plot(result: ClassCResult):
    """Engine and body acceleration PSDs on the class C road.

    ISO 8608's band ends at 2.83 cycle/m, so at the result's speed the road puts nothing in
    above 2.83 cycle/m x speed (22.8 Hz at 18 mph): that band is shaded and the title says
    where the spectra end and why.

    Parameters
    ----------
    result : ClassCResult
        From :func:`compute_class_c`.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, axs = subplots(1, 2, figsize=(9.0, 4.2))
    top = ISO_BAND[1] * result.speed  # Hz: the shortest wavelength of the band at this speed
    for i, (ax, name) in enumerate(zip(axs, ("a_engine", "a_body"), strict=True)):
        for key, style in (("rubber", "k-"), ("hydraulic", "C3:")):
            psd = getattr(getattr(result, key), f"{name}_psd")
            ax.semilogy(result.freq, psd, style, label=f"{key} mount" if i == 0 else None)
        ax.axvspan(top, 40.0, color="0.92", lw=0, label="no road input" if i == 0 else None)
        ax.set_xlabel("frequency (Hz)")
        ax.set_ylabel(f"PSD of {name} ((m/s$^2$)$^2$/Hz)")
        ax.set_xlim(0, 40)
        grid(ax, "both")
    mph = result.speed / road.MPH
    fig.suptitle(
        f"ISO 8608 class C road at {result.speed:.2f} m/s ({mph:.0f} mph), independent tracks "
        "(frequency domain):\n"
        f"the road holds {ISO_BAND[0]:g}-{ISO_BAND[1]:g} cycle/m, i.e. up to {top:.1f} Hz; "
        "nothing above"
    )
    legend_below(fig)
    return fig
