"""Beyond the paper: the engine's torques about the crank axis in the vehicle and the powertrain.

The paper excites its vehicle (Figs. 9-10) by the engine's vertical shaking force only. An
in-line four also rolls its powertrain about the crankshaft: the crank train's second-order
inertia torque (:func:`mountctl.engine.inertia_torque_coefficient`, 0.00696 omega^2 N m
with Table 4's rod) and the reaction of the firing torque's second order
(:class:`mountctl.engine.FiringTorque`, **assumed**: the paper has no gas-pressure data;
IMEP 4 bar, 2 L, amplitude 1.9 times the mean torque, phase -96 deg). At the road run's
1500 rpm the two partly cancel (they are nearly in antiphase; at the default they cancel near
1260 rpm).

Two comparisons, each with and without the torques:

* the full vehicle over the paper's rough road at 18 mph (the vehicle study's run,
  :func:`mountctl.studies.vehicle.compute_rough_road`'s models: the hydraulic mounts with
  their nonlinear track, the rubber mounts linear), the torque fed as the sampled input
  ``t_engine`` (:class:`mountctl.vehicle.EngineTorque`) in the phase of the engine drive;
* the powertrain on its mounts on a rigid base, its linear forced response over engine speed
  (:func:`mountctl.powertrain.order_response`) with the torques and with the shaking forces
  only.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType

import numpy as np

from ...engine import FiringTorque, inertia_torque_coefficient
from ...powertrain import OrderResponseResult, engine_excitation, order_response
from ...vehicle import EngineTorque, VehicleResponseData
from ...warnings import limits_expected
from ..figures import grid, subplots, window_plot
from ..markdown import change, figures
from ..vehicle.road import ENGINE_RPM, TRANSIENT, compute_rough_road, powertrains

__all__ = [
    "FIGURES",
    "EngineTorqueStudyResult",
    "TorqueRunStats",
    "compute",
    "plot",
    "report",
    "summary",
]

FIGURES = {
    "beyond_engine_torque_rough_road.png": "Engine roll and engine-side mount force over the "
    "rough road (Figs. 9-10 run), with and without the engine's torques, rubber and hydraulic",
    "beyond_engine_torque_order_response.png": "Powertrain on its mounts: second-order roll "
    "with the torques (the shaking force alone, at the CG, does not roll this layout) and the "
    "largest axial mount force with the torques and with the shaking forces only",
}
"""File name and caption of each figure of :func:`plot`."""

CASES = ("rubber", "hydraulic")
ZOOM = 0.1
"""Length of the zoomed time window of the rough-road figure, s (five 50 Hz cycles)."""

IDLE_RPM = 800.0
"""Idle speed of the forced-response table, rev/min (order 2 at 26.7 Hz)."""


@dataclass(frozen=True)
class TorqueRunStats:
    """Statistics of one rough-road run after the start-up transient.

    Attributes
    ----------
    roll_rms : float
        Engine roll (about the crank axis, relative to the body), RMS, rad.
    roll_order2 : float
        Amplitude of its second engine order, rad.
    mount_force_peak : float
        Largest vertical force of one mount on the body, N.
    mount_force_order2 : float
        Largest second-order amplitude of a mount's vertical force, N.
    a_engine_rms, a_body_rms : float
        Engine and body (CG) vertical acceleration, RMS, m/s^2.
    """

    roll_rms: float
    roll_order2: float
    mount_force_peak: float
    mount_force_order2: float
    a_engine_rms: float
    a_body_rms: float


@dataclass(frozen=True, eq=False)
class EngineTorqueStudyResult:
    """The rough-road runs and the powertrain's forced responses, with and without torques.

    Attributes
    ----------
    duration : float
        Simulated time of each rough-road run, s.
    rpm : float
        Engine speed of the runs, rev/min.
    torque : EngineTorque
        The torque on the powertrain (inertia and firing).
    responses : mapping of str to VehicleResponseData
        ``"<case>.<variant>"`` for case rubber, hydraulic and variant force_only, with_torque.
    stats : mapping of str to TorqueRunStats
        Their statistics, by the same keys.
    forced : mapping of str to OrderResponseResult
        The powertrain's order-2 forced response, by the same keys (hydraulic: its linear,
        small-amplitude limit).
    """

    duration: float
    rpm: float
    torque: EngineTorque
    responses: Mapping[str, VehicleResponseData]
    stats: Mapping[str, TorqueRunStats]
    forced: Mapping[str, OrderResponseResult]


def _order2(res: VehicleResponseData, name: str, rpm: float) -> float:
    """Amplitude of the second engine order of an output after TRANSIENT.

    A lock-in with a Hann window over whole cycles: the road's low-frequency motion, a
    thousand times larger, leaks in as 1/(n_cycles (f_2 - f))^3 instead of 1/(n_cycles ...).
    """
    t = res.time - res.time[0]
    period = 60.0 / (2 * rpm)
    n_cycles = int((t[-1] - TRANSIENT) / period)
    sel = (t >= TRANSIENT) & (t < TRANSIENT + n_cycles * period - 1e-9)
    theta = 2 * np.pi * rpm / 60.0 * t[sel]
    w = np.hanning(int(np.count_nonzero(sel)) + 2)[1:-1]
    return float(2 * abs(np.sum(w * res.outputs[name][sel] * np.exp(-2j * theta))) / np.sum(w))


def _stats(res: VehicleResponseData, rpm: float, mounts) -> TorqueRunStats:
    return TorqueRunStats(
        roll_rms=res.rms("relative_crank_roll_engine", transient=TRANSIENT),
        roll_order2=_order2(res, "relative_crank_roll_engine", rpm),
        mount_force_peak=max(res.peak(f"f_mount_{n}", transient=TRANSIENT) for n in mounts),
        mount_force_order2=max(_order2(res, f"f_mount_{n}", rpm) for n in mounts),
        a_engine_rms=res.rms("a_engine", transient=TRANSIENT),
        a_body_rms=res.rms("a_body", transient=TRANSIENT),
    )


@limits_expected()
def compute(quick: bool = True) -> EngineTorqueStudyResult:
    """The rough-road runs and the forced responses, with and without the engine's torques.

    Parameters
    ----------
    quick : bool
        3 s runs and 120 engine speeds 600-6000 rpm (about 6-10 s); otherwise 12 s runs and
        400 speeds.

    Returns
    -------
    EngineTorqueStudyResult
    """
    duration = 3.0 if quick else 12.0
    pt_h, pt_r = powertrains()
    torque = EngineTorque(pt_h.crank_train, FiringTorque())
    out = {}
    for variant, tq in (("force_only", None), ("with_torque", torque)):
        run = compute_rough_road(duration, paper_variant=False, torque=tq)
        for case in ("hydraulic", "rubber"):
            out[f"{case}.{variant}"] = run.responses[case]
    rpm = np.unique(np.append(np.linspace(600.0, 6000.0, 120 if quick else 400), IDLE_RPM))
    forced = {}
    for case, pt in zip(CASES, (pt_r, pt_h), strict=True):
        forced[f"{case}.with_torque"] = order_response(
            pt, rpm, engine_excitation(pt, firing=torque.firing)
        )
        forced[f"{case}.force_only"] = order_response(
            pt, rpm, engine_excitation(pt, inertia_torque=False)
        )
    names = [m.name for m in pt_h.mounts]
    return EngineTorqueStudyResult(
        duration=duration,
        rpm=ENGINE_RPM,
        torque=torque,
        responses=MappingProxyType(out),
        stats=MappingProxyType({k: _stats(v, ENGINE_RPM, names) for k, v in out.items()}),
        forced=MappingProxyType(forced),
    )


def _forced_curves(res: OrderResponseResult):
    """Order-2 roll amplitude (rad) and the largest axial mount force (N) against rpm."""
    roll = np.abs(res.displacement[0, :, 4])
    force = np.abs(res.mount_force[0, :, :, 2]).max(axis=1)
    return roll, force


def plot(result: EngineTorqueStudyResult) -> dict:
    """The study's two figures.

    Parameters
    ----------
    result : EngineTorqueStudyResult
        From :func:`compute`.

    Returns
    -------
    dict of str to matplotlib.figure.Figure
        Keyed by the file names of :data:`FIGURES`.
    """
    fig1, axs = subplots(2, 2, figsize=(10.0, 6.4), sharex=True)
    t0 = TRANSIENT + 0.5
    for j, case in enumerate(CASES):
        for variant, style in (("force_only", {"color": "k", "lw": 1.0}), ("with_torque",
                               {"color": "C3", "ls": "--"})):  # fmt: skip
            res = result.responses[f"{case}.{variant}"]
            lab = variant.replace("_", " ")
            window_plot(axs[0, j], res, "relative_crank_roll_engine", t0, ZOOM, scale=1e3,
                        label=lab, **style)  # fmt: skip
            window_plot(axs[1, j], res, "f_mount_engine", t0, ZOOM, label=lab, **style)
        axs[0, j].set_title(f"{case} mounts", fontsize="medium")
        axs[1, j].set_xlabel("time (s)")
    axs[0, 0].set_ylabel("engine roll rel. to body (mrad)")
    axs[1, 0].set_ylabel("engine-side mount force (N)")
    grid(axs)
    axs[0, 0].legend(fontsize="small")
    fig1.suptitle(
        f"Rough road at 18 mph, engine at {result.rpm:g} rpm: the shaking force only, and with "
        "the inertia and firing torques"
    )
    fig2, axs2 = subplots(1, 2, figsize=(10.0, 4.0))
    for case, color in zip(CASES, ("k", "C3"), strict=True):
        for variant, ls in (("force_only", "-"), ("with_torque", "--")):
            res = result.forced[f"{case}.{variant}"]
            roll, force = _forced_curves(res)
            lab = f"{case}, {variant.replace('_', ' ')}"
            if variant == "with_torque":  # the force alone does not roll it (round-off)
                axs2[0].semilogy(res.rpm, roll, color=color, ls=ls, label=lab)
            axs2[1].semilogy(res.rpm, force, color=color, ls=ls, label=lab)
    axs2[0].set_ylabel("order-2 roll about the crank axis (rad)")
    axs2[1].set_ylabel("largest order-2 axial mount force (N)")
    for ax in axs2:
        ax.set_xlabel("engine speed (rpm)")
        ax.legend(fontsize="small")
    grid(axs2, "both")
    fig2.suptitle("Powertrain on its mounts, rigid base (hydraulic: small-amplitude limit)")
    return dict(zip(FIGURES, (fig1, fig2), strict=True))


def summary(result: EngineTorqueStudyResult) -> dict:
    """Headline numbers, dotted keys ``beyond_paper.engine_torque.<name>`` (units in names).

    Parameters
    ----------
    result : EngineTorqueStudyResult
        From :func:`compute`.

    Returns
    -------
    dict
    """
    p = "beyond_paper.engine_torque"
    tq = result.torque
    out = {
        f"{p}.engine_rpm": result.rpm,
        f"{p}.duration_s": result.duration,
        f"{p}.inertia_torque_per_omega2_n_m_s2": abs(inertia_torque_coefficient(tq.crank_train)),
        f"{p}.mean_firing_torque_n_m": tq.firing.mean_torque,
        f"{p}.firing_torque_order2_n_m": tq.firing.amplitude,
        f"{p}.torque_order2_at_rpm_n_m": float(tq.amplitude(result.rpm)),
    }
    for key, st in result.stats.items():
        out[f"{p}.roll_rms_rad.{key}"] = st.roll_rms
        out[f"{p}.roll_order2_rad.{key}"] = st.roll_order2
        out[f"{p}.peak_mount_force_n.{key}"] = st.mount_force_peak
        out[f"{p}.mount_force_order2_n.{key}"] = st.mount_force_order2
        out[f"{p}.engine_acceleration_rms_m_s2.{key}"] = st.a_engine_rms
        out[f"{p}.body_acceleration_rms_m_s2.{key}"] = st.a_body_rms
    for key, res in result.forced.items():
        roll, force = _forced_curves(res)
        idle = int(np.argmin(np.abs(res.rpm - IDLE_RPM)))
        out[f"{p}.forced.peak_roll_rad.{key}"] = float(roll.max())
        out[f"{p}.forced.peak_mount_force_n.{key}"] = float(force.max())
        out[f"{p}.forced.idle_roll_rad.{key}"] = float(roll[idle])
        out[f"{p}.forced.idle_mount_force_n.{key}"] = float(force[idle])
    return {k: float(v) for k, v in out.items()}


def report(result: EngineTorqueStudyResult) -> list[str]:
    """The report: the torques, the rough-road table, the forced response, the figures.

    Parameters
    ----------
    result : EngineTorqueStudyResult
        From :func:`compute`.

    Returns
    -------
    list of str
        Markdown sections.
    """
    tq, s = result.torque, summary(result)
    p = "beyond_paper.engine_torque"
    intro = (
        "**The engine's torques about the crank axis.** Second-order inertia torque of the "
        f"crank train (Table 4 with the rod): {s[f'{p}.inertia_torque_per_omega2_n_m_s2']:.5f}"
        " omega^2 N m (closed form; Table 3's lumped M_p gives 2 M_p R^2 = 0.00661). Firing "
        f"torque (**assumed**: IMEP {tq.firing.imep / 1e5:g} bar, V_d "
        f"{tq.firing.displacement * 1e3:g} L): mean IMEP V_d / (4 pi) = "
        f"{tq.firing.mean_torque:.1f} N m (a static load, left out of the runs), second order "
        f"{tq.firing.amplitude:.1f} N m at {np.degrees(tq.firing.phase):.0f} deg. Their sum on "
        f"the powertrain at {result.rpm:g} rpm: {s[f'{p}.torque_order2_at_rpm_n_m']:.1f} N m "
        f"(the inertia torque alone {abs(tq.per_omega2) * (np.pi * result.rpm / 30) ** 2:.1f}"
        " N m: the gas torque's reaction nearly opposes it).\n"
    )
    rows = (
        ("engine roll rel. to body, RMS (mrad)", "roll_rms", 1e3),
        ("engine roll, order 2 (mrad)", "roll_order2", 1e3),
        ("largest mount force, peak (N)", "mount_force_peak", 1.0),
        ("largest mount force, order 2 (N)", "mount_force_order2", 1.0),
        ("engine acceleration, RMS (m/s^2)", "a_engine_rms", 1.0),
        ("body acceleration, RMS (m/s^2)", "a_body_rms", 1.0),
    )
    table = (
        f"Full vehicle, {result.duration:g} s over the paper's rough road at 18 mph, engine "
        f"at {result.rpm:g} rpm (statistics after {TRANSIENT:g} s):\n\n"
        "| quantity | rubber | rubber + torque | change | hydraulic | hydraulic + torque "
        "| change |\n|---|---|---|---|---|---|---|\n"
    )
    for label, attr, scale in rows:
        cells = []
        for case in CASES:
            a = getattr(result.stats[f"{case}.force_only"], attr)
            b = getattr(result.stats[f"{case}.with_torque"], attr)
            cells.append(f"{scale * a:.4g} | {scale * b:.4g} | {change(b, a):+.1f} %")
        table += f"| {label} | " + " | ".join(cells) + " |\n"
    lo, hi = result.forced["rubber.with_torque"].rpm[[0, -1]]
    forced = (
        f"Powertrain on its mounts (rigid base), order 2 over {lo:g}-{hi:g} rpm, and at "
        f"{IDLE_RPM:g} rpm (idle). The shaking force alone, at the CG, does not roll this "
        "layout (its roll is round-off); the torque's roll is the whole roll:\n\n"
        f"| mounts | roll at idle, with torque (mrad) | largest roll, {lo:g}-{hi:g} rpm (mrad) "
        "| axial mount force at idle, force only (N) | with torque (N) | largest axial mount "
        "force, force only (N) | with torque (N) |\n|---|---|---|---|---|---|---|\n"
    )
    for case in CASES:
        g = f"{p}.forced"
        forced += (
            f"| {case} | {1e3 * s[f'{g}.idle_roll_rad.{case}.with_torque']:.3g} | "
            f"{1e3 * s[f'{g}.peak_roll_rad.{case}.with_torque']:.3g} | "
            f"{s[f'{g}.idle_mount_force_n.{case}.force_only']:.4g} | "
            f"{s[f'{g}.idle_mount_force_n.{case}.with_torque']:.4g} | "
            f"{s[f'{g}.peak_mount_force_n.{case}.force_only']:.4g} | "
            f"{s[f'{g}.peak_mount_force_n.{case}.with_torque']:.4g} |\n"
        )
    st_h, st_hq = result.stats["hydraulic.force_only"], result.stats["hydraulic.with_torque"]
    table += (
        "\nOver the rough road the road dominates the roll and the mount forces: the torques "
        f"raise the second-order roll {st_hq.roll_order2 / st_h.roll_order2:.0f}-fold "
        "(hydraulic) but change the RMS roll, the peak mount forces and the accelerations by "
        "a few per cent at most; at 50 Hz the powertrain is far above its mount modes and "
        "its roll is mass-controlled.\n"
    )
    fig = figures(FIGURES)
    return [intro, table, fig[0], forced, fig[1]]
