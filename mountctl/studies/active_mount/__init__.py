"""Study: passive, switchable and active mounts side by side (assumed actuator and bypass).

The Table 3 mount (passive), the same mount with an idle bypass switched by engine speed
(:func:`mountctl.active.presets.assumed_switchable_mount`) and with a voice-coil actuator in
its upper chamber driven by a filtered-x LMS controller at the second engine order
(:func:`mountctl.active.presets.assumed_voice_coil`): transmitted force against engine
speed, a run-up with the filter converging against the nonlinear track, the filter under a
wrong secondary-path estimate, an LQG feedback design, and the closed-loop stiffness at
amplitude where the nonlinear track changes what the linear design promised.

>>> FORCE_SHARE  # the share of the engine's second-order force on this mount
0.2
>>> sorted(settings(quick=True))
['quick']
"""

from __future__ import annotations

import dataclasses
import math
import warnings
from dataclasses import dataclass

import control as ct
import numpy as np

from ...active.closed_loop import closed_loop_stiffness
from ...active.feedback import check_stable, closed_loop, loop_analysis, lqg_controller
from ...active.fxlms import FxLMSOptions, fxlms_analysis, simulate_fxlms
from ...active.params import VoiceCoil
from ...active.paths import ControlPaths, control_paths
from ...active.plots import (
    closed_loop_stiffness_plot,
    fxlms_stability_plot,
    paths_plot,
    run_up_plot,
    switchable_plot,
)
from ...active.presets import assumed_switchable_mount, assumed_voice_coil
from ...active.quarter_car import active_quarter_car, body_order_response
from ...active.results import ActuatorLimitWarning, FilterDivergenceWarning
from ...active.run_up import RunUpOptions, RunUpResult, order_amplitude, run_up
from ...active.semi_active import SwitchableMount, SwitchableResponse, switchable_response
from ...active.switching import SwitchedRun, switched_run
from ...active.vehicle import VehicleComparison, vehicle_comparison, vehicle_comparison_plot
from ...engine.on_mount import engine_response
from ...presets import yim2002_engine, yim2002_mount
from ...vehicle.comfort import weighting_magnitude
from ...vehicle.params import default_full_vehicle, default_quarter_car
from ...vehicle.quarter import quarter_car
from ...warnings import limits_expected
from ..context import figure_markdown, quiet

__all__ = [
    "FIGURES",
    "FORCE_SHARE",
    "ActiveMountStudyResult",
    "compute",
    "plot",
    "report",
    "settings",
    "summary",
]

FORCE_SHARE = 0.2
"""The assumed share of the engine's second-order shaking force (eq. 9) on this mount."""

FIGURES = {
    "active_mount_force.png": "Second-order force transmitted to the base against engine speed: "
    "passive, switchable, active (converged filter, voltage-limited) and the run-up",
    "active_mount_run_up.png": "Run-up with the filtered-x LMS against the nonlinear mount: "
    "order force, drive voltage, coil current, stroke and electrical power (limits dotted)",
    "active_mount_estimate_error.png": "Filtered-x LMS under a secondary-path estimate error: "
    "step-size bound (colour), the step used (white contour) and simulated runs",
    "active_mount_feedback.png": "Paths and feedback: primary and secondary paths, and the LQG "
    "loop's sensitivity S and complementary sensitivity T",
    "active_mount_closed_loop_stiffness.png": "Closed-loop dynamic stiffness: linear design "
    "against the harmonic balance with the nonlinear track at 0.1 and 1 mm",
    "active_mount_body.png": "Quarter car: ISO 2631 Wk-weighted body acceleration at the "
    "second order against engine speed, passive, switchable and active (12 V rail)",
    "active_mount_vehicle.png": "Full vehicle, powertrain on three mounts, 18 mph on the "
    "paper's rough road with the engine running: second-order body acceleration at the "
    "engine-side mount and the ISO 2631 Wk-weighted RMS body acceleration against engine speed",
    "active_mount_switch.png": "The switchable mount in a run-up through its 1000 rpm switch "
    "(time domain, nonlinear track): transmitted force, its second-order amplitude and the "
    "harmonic balance of each fixed state",
}
"""File name and caption of each figure of :func:`plot`."""

_PREFIX = "active_mount."
_STEP = 0.004  # normalised filtered-x LMS step per sample: below the exact bound from 800 rpm
VEHICLE_GAIN = -0.02
"""Force feedback of each vehicle mount, V/N (through the 30 Hz low-pass): the single-mount
loop's -0.05 V/N is unstable in the vehicle (the decentralised loop loses stability at about
-0.041 V/N, a powertrain mode near 16 Hz), so about half of that: a 6 dB gain margin."""


@dataclass(frozen=True, eq=False)
class ActiveMountStudyResult:
    """Passive, switchable and active mounts on the engine, and the controllers' analyses.

    Attributes
    ----------
    actuator : VoiceCoil
    switchable : SwitchableMount
    rpm : ndarray
        Engine speeds of the steady-state curves, rev/min.
    passive_force : ndarray
        Transmitted force of the passive mount (one-term balance), N.
    switched : SwitchableResponse
    active_force : ndarray
        The converged filter's residual (linear paths, drive clipped at the voltage limit), N.
    active_voltage : ndarray
        The drive amplitude the converged filter asks for, V.
    paths : ControlPaths
    run_on, run_off : RunUpResult
        The run-up with the filter and with the actuator off.
    run_up_reduction_db : float
        Median reduction of the order force over the run-up, dB.
    estimate_gain, estimate_phase : ndarray
        The estimate error grid (ratio, deg).
    step_bound : ndarray (n_gain, n_phase)
        Normalised step-size bound of the exact per-sample loop at 3000 rpm.
    trials : tuple of (float, float, str, float)
        Simulated runs at 3000 rpm: gain, phase (deg), the verdict from the error
        (``"converged"``, ``"not settled"``, ``"diverged"``) and the error over the last 0.1 s
        per the uncontrolled error.
    lqg_margins : tuple of float
        Gain margin (ratio), phase margin (deg), peak |S|, peak |T| of the LQG loop.
    lqg_unstable : int
        Open-loop unstable poles of the LQG loop (the Nyquist encirclements it needs).
    lqg_freq, lqg_open, lqg_closed, lqg_s, lqg_t : ndarray
        Hz, |f_mount / f_engine| open and closed, S and T of the LQG loop.
    stiffness : tuple of mountctl.active.closed_loop.ClosedLoopStiffness
        Linear and amplitude-dependent closed-loop stiffness.
    body_wk : dict
        ``{"passive", "switchable", "active"}``: Wk-weighted body acceleration at the second
        order on ``rpm`` in the default quarter car (linear, small-amplitude track), m/s^2.
    vehicle : VehicleComparison
        The full vehicle over the rough road with the engine running.
    switch_run : SwitchedRun
        The switchable mount through its switch in the time domain.
    switch_levels : tuple of ndarray
        (rpm, idle, drive): the harmonic balance's force of each fixed state, N.
    quick : bool
    """

    actuator: VoiceCoil
    switchable: SwitchableMount
    rpm: np.ndarray
    passive_force: np.ndarray
    switched: SwitchableResponse
    active_force: np.ndarray
    active_voltage: np.ndarray
    paths: ControlPaths
    run_on: RunUpResult
    run_off: RunUpResult
    run_up_reduction_db: float
    estimate_gain: np.ndarray
    estimate_phase: np.ndarray
    step_bound: np.ndarray
    trials: tuple
    lqg_margins: tuple
    lqg_unstable: int
    lqg_freq: np.ndarray
    lqg_open: np.ndarray
    lqg_closed: np.ndarray
    lqg_s: np.ndarray
    lqg_t: np.ndarray
    stiffness: tuple
    body_wk: dict
    vehicle: VehicleComparison
    switch_run: SwitchedRun
    switch_levels: tuple
    quick: bool


def settings(quick: bool) -> dict:
    """Keyword arguments of :func:`compute` for a quick or a full run.

    Parameters
    ----------
    quick : bool
        Coarse grids and a 4 s run-up (a few seconds) instead of 10 s and fine grids.

    Returns
    -------
    dict
    """
    return {"quick": bool(quick)}


def _stiffness_controller(gain: float = -0.05):
    """Force feedback through a first-order low-pass (30 Hz), ``gain`` V/N."""
    wc = 2 * math.pi * 30.0
    return ct.ss(ct.tf([gain * wc], [1, wc]), inputs=["f_base"], outputs=["u_act"])


def _trial(paths, gain, phase):
    """A 2 s run at 3000 rpm: (gain, phase, verdict, |e| over the last 0.1 s / uncontrolled).

    The verdict comes from the error: ``"diverged"`` (it grew past 10 x the uncontrolled
    error), ``"converged"`` (its last 0.1 s below a tenth of the uncontrolled error) or
    ``"not settled"``.
    """
    opts = FxLMSOptions(step_size=_STEP, normalised=True, estimate_gain=gain, estimate_phase=phase)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", FilterDivergenceWarning)
        run = simulate_fxlms(paths, 3000.0, [10.0], opts, duration=2.0, warn=False)
    p, _ = paths.at([100.0])
    ratio = float(np.abs(run.error[-400:]).max() / (abs(p[0]) * 10.0))
    verdict = "diverged" if run.diverged else ("converged" if ratio < 0.1 else "not settled")
    return (float(gain), float(phase), verdict, ratio)


@limits_expected()  # the passive comparisons pass the model's limits on purpose
def compute(quick: bool = True, *, log=quiet) -> ActiveMountStudyResult:
    """Compute the study.

    Parameters
    ----------
    quick : bool
        Coarse grids and a short run-up.
    log : callable
        Progress lines, ``log(str)``.

    Returns
    -------
    ActiveMountStudyResult
    """
    log("active_mount: passive, switchable, active; run-up, estimate error, feedback ...")
    mount, engine = yim2002_mount(), yim2002_engine()
    share = dataclasses.replace(engine, reciprocating_mass=FORCE_SHARE * engine.reciprocating_mass)
    act, sw = assumed_voice_coil(), assumed_switchable_mount()
    rpm = np.linspace(800.0, 6000.0, 40 if quick else 200)
    passive = engine_response(mount, share, rpm).transmitted_force
    switched = switchable_response(sw, share, rpm)
    paths = control_paths(engine.mass, mount, act, sample_rate=4000.0)
    p, s = paths.at(2 * rpm / 60)
    force = share.shaking_force_amplitude(rpm)
    volts = np.abs(p / s) * force
    clip = np.minimum(1.0, act.max_voltage / volts)
    active = np.abs(p) * force * (1.0 - clip)
    fx = FxLMSOptions(step_size=_STEP, normalised=True)
    ropts = RunUpOptions(duration=4.0 if quick else 10.0, force_share=FORCE_SHARE)
    on = run_up(mount, act, engine, fx, ropts, warn=False)
    off = run_up(mount, act, engine, None, ropts, warn=False)
    _, f_on = order_amplitude(on)
    _, f_off = order_amplitude(off)
    reduction = float(np.median(20 * np.log10(f_off / np.maximum(f_on, 1e-12))))
    gains = np.geomspace(0.5, 2.0, 7 if quick else 16)
    phases = np.linspace(0.0, 120.0, 13 if quick else 49)
    bound = np.array(
        [
            [
                fxlms_analysis(
                    paths, [3000.0], dataclasses.replace(fx, estimate_gain=g, estimate_phase=ph)
                ).exact_step_bound[0, 0]
                for ph in phases
            ]
            for g in gains
        ]
    )
    points = ((1.0, 0.0), (2.0, 60.0), (0.5, 80.0), (1.0, 100.0), (1.0, 120.0))
    trials = tuple(_trial(paths, g, ph) for g, ph in (points[::2] if quick else points))
    lqg = lqg_controller(paths.plant, r=1.0)
    loop = closed_loop(paths.plant, lqg.controller, inputs=["f_engine"], outputs=["f_mount"])
    check_stable(loop, "LQG loop")
    lf = np.geomspace(1.0, 1000.0, 300 if quick else 1000)
    la = loop_analysis(paths.plant["f_mount", "u_act"], lqg.controller, lf)
    w = 2 * np.pi * lf
    g_open = np.abs(ct.frequency_response(paths.primary, w).complex.ravel())
    g_closed = np.abs(ct.frequency_response(loop, w).complex.ravel())
    ctrl = _stiffness_controller()
    sf = np.linspace(1.0, 50.0, 50 if quick else 197)
    lin = closed_loop_stiffness(mount, act, ctrl, sf)
    with warnings.catch_warnings():  # the result's over_limit marks them in the figure
        warnings.simplefilter("ignore", ActuatorLimitWarning)
        amp = closed_loop_stiffness(
            mount, act, ctrl, sf, amplitude=[1e-4, 1e-3], harmonics=3 if quick else 7
        )
    qp = default_quarter_car()
    wk = weighting_magnitude("Wk", 2 * rpm / 60)

    def passive_body(m):
        qc = quarter_car(
            sprung_mass=qp.sprung_mass,
            unsprung_mass=qp.unsprung_mass,
            k_suspension=qp.k_suspension,
            c_suspension=qp.c_suspension,
            k_tyre=qp.k_tyre,
            engine=engine.mass,
            mount=m,
        )
        g = ct.frequency_response(qc["a_body", "f_engine"], 2 * np.pi * 2 * rpm / 60)
        return np.abs(g.complex.ravel()) * force * wk

    idle_state = sw.state(rpm)
    body = body_order_response(
        active_quarter_car(qp, engine.mass, mount, act), rpm, force, act.max_voltage
    )
    body_wk = {
        "passive": passive_body(mount),
        "switchable": np.where(idle_state, passive_body(sw.idle), passive_body(sw.drive)),
        "active": body.active_weighted,
    }
    vrpm = np.linspace(800.0, 3000.0, 12 if quick else 45)
    vehicle = vehicle_comparison(
        default_full_vehicle(), engine, mount, sw, act, _stiffness_controller(VEHICLE_GAIN), vrpm
    )
    sopts = RunUpOptions(rpm_start=800.0, rpm_end=1200.0, duration=4.0, force_share=FORCE_SHARE)
    srun = switched_run(sw, engine, sopts, rubber="viscous", reference_frequency=33.0)
    srpm = np.linspace(800.0, 1200.0, 21)
    levels = (
        srpm,
        engine_response(sw.idle, share, srpm, 3).transmitted_force,
        engine_response(sw.drive, share, srpm, 3).transmitted_force,
    )
    return ActiveMountStudyResult(
        act,
        sw,
        rpm,
        passive,
        switched,
        active,
        volts,
        paths,
        on,
        off,
        reduction,
        gains,
        phases,
        bound,
        trials,
        (la.gain_margin, la.phase_margin, la.sensitivity_peak, la.complementary_peak),
        la.open_loop_unstable,
        lf,
        g_open,
        g_closed,
        np.abs(la.sensitivity),
        np.abs(la.complementary),
        (lin, amp),
        body_wk,
        vehicle,
        srun,
        levels,
        bool(quick),
    )


def _force_figure(result, plt):
    fig, ax = plt.subplots(figsize=(6.8, 5.2), layout="constrained")
    floor = 0.1  # N: the converged filter's zero residual is drawn on the axis
    ax.semilogy(result.rpm, result.passive_force, "k-", lw=2.5, label="passive (Table 3)")
    switchable_plot(result.switched, ax)
    ax.semilogy(
        result.rpm,
        np.maximum(result.active_force, floor),
        "C0-",
        lw=2.0,
        label="active, converged, 12 V rail (0 N drawn on the axis)",
    )
    r, f = order_amplitude(result.run_on)
    ax.semilogy(r, f, "C0.", ms=3, label="active, run-up (nonlinear, time domain)")
    ax.set_ylim(floor, None)
    ax.get_legend().remove()
    fig.legend(
        *ax.get_legend_handles_labels(), loc="outside lower center", ncols=2, fontsize="small"
    )
    ax.set_title(
        f"Second-order force, {FORCE_SHARE:g} of the eq. (9) force on this mount",
        fontsize="medium",
    )
    return fig


def _run_up_figure(result, plt):
    fig, axs = plt.subplots(5, 1, sharex=True, figsize=(6.8, 8.6), layout="constrained")
    run_up_plot(result.run_on, axs, reference=result.run_off)
    axs[0].set_title(
        f"Run-up {result.run_on.options.rpm_start:.0f}-"
        f"{result.run_on.options.rpm_end:.0f} rpm in "
        f"{result.run_on.options.duration:g} s, 4 kHz controller",
        fontsize="medium",
    )
    return fig


def _estimate_figure(result, plt):
    fig, ax = plt.subplots(figsize=(6.4, 4.4), layout="constrained")
    fxlms_stability_plot(
        result.estimate_gain,
        result.estimate_phase,
        result.step_bound,
        ax,
        step_size=_STEP,
        trials=[(g, ph, v == "converged") for g, ph, v, _ in result.trials],
    )
    ax.set_yscale("log")
    ax.set_title("3000 rpm (100 Hz): the exact loop's step bound; 2 s runs", fontsize="medium")
    return fig


def _feedback_figure(result, plt):
    fig, axs = plt.subplots(4, 1, sharex=True, figsize=(6.8, 9.6), layout="constrained")
    paths_plot(result.paths, result.lqg_freq, axs[:2])
    axs[2].loglog(result.lqg_freq, result.lqg_open, "k--", label="|P|, open loop")
    axs[2].loglog(result.lqg_freq, result.lqg_closed, "C0", label="|f_mount/f_engine|, LQG")
    axs[2].set_ylabel("force ratio (N/N)")
    axs[3].loglog(result.lqg_freq, result.lqg_s, "C2", label="|S|")
    axs[3].loglog(result.lqg_freq, result.lqg_t, "C3", label="|T|")
    axs[3].axhline(1.0, color="0.5", lw=0.8)
    axs[3].set_ylabel("|S|, |T| (-)")
    for a in axs[2:]:
        a.legend(fontsize="small", ncols=2)
        a.grid(True, which="both", alpha=0.3)
    axs[1].set_xlabel("")
    axs[3].set_xlabel("frequency (Hz)")
    return fig


def _stiffness_figure(result, plt):
    fig, ax = plt.subplots(figsize=(6.8, 4.4), layout="constrained")
    closed_loop_stiffness_plot(result.stiffness, ax)
    ax.set_title(
        "Force feedback -0.05 V/N through a 30 Hz low-pass, base fixed", fontsize="medium"
    )
    return fig


def _body_figure(result, plt):
    fig, ax = plt.subplots(figsize=(6.8, 4.4), layout="constrained")
    floor = 1e-4
    for key, style, lw in (
        ("passive", "k-", 2.5),
        ("switchable", "C2-", 1.2),
        ("active", "C0-", 2.0),
    ):
        ax.semilogy(result.rpm, np.maximum(result.body_wk[key], floor), style, lw=lw, label=key)
    ax.set_ylim(floor, None)
    ax.set_xlabel("engine speed (rpm)")
    ax.set_ylabel("Wk-weighted body acceleration (m/s^2)")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small")
    ax.set_title(
        "Default quarter car, second order (active: 0 drawn on the axis)", fontsize="medium"
    )
    return fig


def _vehicle_figure(result, plt):
    fig, axs = plt.subplots(2, 1, sharex=True, figsize=(6.8, 6.4), layout="constrained")
    vehicle_comparison_plot(result.vehicle, axs)
    axs[0].set_title(
        "Full vehicle, 8.05 m/s (18 mph), paper's rough road, engine running\n"
        "(0 drawn on the axis)",
        fontsize="medium",
    )
    fig.legend(
        *axs[0].get_legend_handles_labels(), loc="outside lower center", ncols=3,
        fontsize="small",
    )  # fmt: skip
    return fig


def _switch_figure(result, plt):
    run = result.switch_run
    fig, axs = plt.subplots(2, 1, sharex=True, figsize=(6.8, 5.6), layout="constrained")
    axs[0].plot(run.rpm, run.force, color="C0", lw=0.3)
    axs[0].set_ylabel("f_mount (N)")
    r, a = order_amplitude(run, window=0.05)
    rpm, idle, drive = result.switch_levels
    axs[1].plot(r, a, "C0.", ms=3, label="time domain, switched")
    axs[1].plot(rpm, idle, "C2--", label="harmonic balance, bypass open")
    axs[1].plot(rpm, drive, "k--", label="harmonic balance, track")
    for ev in run.events:
        for a_ in axs:
            a_.axvline(ev.rpm, color="r", ls=":", lw=0.8)
    axs[1].set_ylabel("order-2 force (N)")
    axs[1].set_xlabel("engine speed (rpm)")
    axs[1].legend(fontsize="small")
    for a_ in axs:
        a_.grid(True, alpha=0.3)
    axs[0].set_title(
        f"Run-up {run.options.rpm_start:.0f}-{run.options.rpm_end:.0f} rpm in "
        f"{run.options.duration:g} s; the valve closes at the red line",
        fontsize="medium",
    )
    return fig


def plot(result: ActiveMountStudyResult) -> dict:
    """The study's figures.

    Parameters
    ----------
    result : ActiveMountStudyResult
        From :func:`compute`.

    Returns
    -------
    dict of str to matplotlib.figure.Figure
        Keyed by the file names of :data:`FIGURES`.
    """
    import matplotlib.pyplot as plt

    figs = (
        _force_figure(result, plt),
        _run_up_figure(result, plt),
        _estimate_figure(result, plt),
        _feedback_figure(result, plt),
        _stiffness_figure(result, plt),
        _body_figure(result, plt),
        _vehicle_figure(result, plt),
        _switch_figure(result, plt),
    )
    return dict(zip(FIGURES, figs, strict=True))


def _at(result, rpm):
    i = int(np.argmin(np.abs(result.rpm - rpm)))
    return (
        float(result.passive_force[i]),
        float(result.switched.transmitted_force[i]),
        float(result.active_force[i]),
    )


def summary(result: ActiveMountStudyResult) -> dict:
    """Headline numbers, dotted keys ``active_mount.<name>`` (units in the names).

    Parameters
    ----------
    result : ActiveMountStudyResult

    Returns
    -------
    dict
    """
    out = {}
    for rpm in (900.0, 3000.0):
        for name, v in zip(("passive", "switchable", "active"), _at(result, rpm), strict=True):
            out[f"force_{rpm:.0f}rpm_n.{name}"] = v
    ev = result.run_on.events
    out["run_up.reduction_db_median"] = result.run_up_reduction_db
    out["run_up.peak_voltage_v"] = ev.peaks["voltage"]
    out["run_up.peak_current_a"] = ev.peaks["current"]
    out["run_up.peak_stroke_m"] = ev.peaks["stroke"]
    out["run_up.peak_power_w"] = float(np.abs(result.run_on.power).max())
    t = ev.first_time["voltage"]
    out["run_up.voltage_limit_rpm"] = None if t is None else float(result.run_on.options.rpm(t))
    j0 = int(np.argmin(np.abs(result.estimate_gain - 1.0)))
    out["fxlms.step_bound_3000rpm"] = float(result.step_bound[j0, 0])
    out["fxlms.trials_converged"] = [v == "converged" for _, _, v, _ in result.trials]
    _, _, sp, tp = result.lqg_margins
    out["lqg.sensitivity_peak"] = sp
    out["lqg.complementary_peak"] = tp
    lin, amp = result.stiffness
    out["closed_loop.min_stiffness_linear_n_per_m"] = float(np.abs(lin.closed[0]).min())
    out["closed_loop.min_stiffness_1mm_n_per_m"] = float(np.abs(amp.closed[1]).min())
    i3 = int(np.argmin(np.abs(result.rpm - 3000.0)))
    for key, val in result.body_wk.items():
        out[f"body_wk_3000rpm_m_s2.{key}"] = float(val[i3])
    veh = result.vehicle
    j = int(np.argmin(np.abs(veh.rpm - 1500.0)))
    for case in veh.cases:
        key = case.replace(" + ", "_").replace(" ", "_")
        out[f"vehicle_wk_1500rpm_m_s2.{key}"] = float(veh.comfort[case][j])
        out[f"vehicle_order_mount_1500rpm_m_s2.{key}"] = float(
            veh.orders[case].amplitude(f"a_body_mount_{veh.mounts[0]}")[j]
        )
    sat = veh.orders["FxLMS"].saturated
    out["vehicle.fxlms_rail_from_rpm"] = float(veh.rpm[sat][0]) if sat.any() else None
    ev = result.switch_run.events
    out["switch.rpm"] = [e.rpm for e in ev]
    out["switch.peak_after_n"] = [e.peak_after for e in ev]
    out["switch.settled_s"] = [e.settled for e in ev]
    return {_PREFIX + k: v for k, v in out.items()}


def _assumed(result) -> str:
    a, sw = result.actuator, result.switchable
    rows = ["| quantity | value | note |", "|---|---|---|"]
    for name, val, note in (
        ("piston area A_a", f"{a.area * 1e6:g} mm^2", "upper chamber A_c = 1250 mm^2"),
        ("moving mass m_a", f"{a.mass:g} kg", ""),
        ("suspension k_a, c_a", f"{a.stiffness / 1e3:g} N/mm, {a.damping:g} N s/m", ""),
        ("force constant K_f", f"{a.force_constant:g} N/A", "= back-EMF constant"),
        (
            "coil R, L",
            f"{a.resistance:g} ohm, {a.inductance * 1e3:g} mH",
            f"corner {a.electrical_pole_hz:.0f} Hz",
        ),
        ("limits", f"{a.max_current:g} A, {a.max_voltage:g} V, {a.max_stroke * 1e3:g} mm", ""),
        (
            "idle bypass",
            f"{sw.idle.track_area * 1e6:g} mm^2, {sw.idle.track_length * 1e3:g} mm",
            f"fluid resonance {sw.idle.fluid_resonance_hz:.1f} Hz",
        ),
        ("valve switch", f"{sw.switch_rpm:g} rpm", "open below"),
        ("force share", f"{FORCE_SHARE:g}", "of the eq. (9) second-order force on this mount"),
        ("controller rate", f"{result.paths.sample_rate:g} Hz", "zero-order hold"),
        ("filtered-x LMS", f"normalised, step {_STEP:g} per sample", "order 2, no leakage"),
        ("stiffness loop", "-0.05 V/N through a 30 Hz low-pass", "force feedback"),
        ("LQG weights", "q = 1 /N^2, r = 1 /V^2, process 1e4 N^2 s, noise 1 N^2 s", ""),
        ("vehicle", "default_full_vehicle(), Table 4 powertrain", "three Table 3 mounts"),
        ("vehicle actuators", "the voice coil above in each of the three mounts", ""),
        (
            "vehicle FxLMS",
            "converged, order 2, errors: body accel. at the 3 mounts",
            "u = -S^-1 d, scaled to the 12 V rail",
        ),
        (
            "vehicle feedback",
            f"{VEHICLE_GAIN:g} V/N on each mount's force, 30 Hz low-pass",
            "decentralised; unstable past -0.041 V/N",
        ),
        (
            "vehicle engine",
            "the eq. (9) second-order force at the powertrain CG",
            "no engine torque (as the vehicle study)",
        ),
        (
            "road",
            f"paper's rough road, G_d(n0) = "
            f"{result.vehicle.roads['passive'].class_value * 1e6:.0f}e-6 m^3, 0.1-2.83 cycle/m",
            "two independent tracks, 18 mph (8.05 m/s)",
        ),
        (
            "switch run",
            "800-1200 rpm in 4 s, 4 kHz x 2 substeps, viscous rubber at 33 Hz",
            "valve closes at 1000 rpm",
        ),
    ):
        rows.append(f"| {name} | {val} | {note} |")
    return (
        "### Assumed parameters\n\nNo published set is reproduced; every value below is "
        "an assumption of realistic size.\n\n" + "\n".join(rows) + "\n"
    )


def report(result: ActiveMountStudyResult) -> list[str]:
    """The study's Markdown report.

    Parameters
    ----------
    result : ActiveMountStudyResult

    Returns
    -------
    list of str
    """
    p9, s9, a9 = _at(result, 900.0)
    p3, s3, a3 = _at(result, 3000.0)
    ev = result.run_on.events
    sat = ev.first_time["voltage"]
    sat_txt = (
        "never reaches the 12 V rail"
        if sat is None
        else f"reaches the {ev.limits['voltage']:g} V rail from "
        f"{result.run_on.options.rpm(sat):.0f} rpm ({100 * ev.fraction['voltage']:.1f} % "
        "of the samples)"
    )
    intro = (
        f"At 900 rpm (idle, 30 Hz) the passive mount transmits {p9:.1f} N, the switchable "
        f"mount with its bypass open {s9:.1f} N and the active mount {a9:.2g} N; at 3000 rpm "
        f"{p3:.1f} N, {s3:.1f} N and {a3:.2g} N. The active curve is the converged filter's "
        "residual with the drive clipped at the amplifier's rail (the filter cancels the order "
        "wherever the voltage it asks for is available).\n\n"
        + figure_markdown("active_mount_force.png", FIGURES["active_mount_force.png"])
    )
    run = (
        "### Run-up\n\n"
        f"Over the run-up the filter lowers the second-order force by a median "
        f"{result.run_up_reduction_db:.0f} dB against the actuator switched off; the drive "
        f"{sat_txt}; peak current {ev.peaks['current']:.2f} A, stroke "
        f"{ev.peaks['stroke'] * 1e3:.3f} mm, electrical power "
        f"{np.abs(result.run_on.power).max():.1f} W. The time integration carries the track's "
        "nonlinear loss law; the filter's secondary-path estimate is the linear sampled path.\n\n"
        + figure_markdown("active_mount_run_up.png", FIGURES["active_mount_run_up.png"])
    )
    conv = ", ".join(
        f"({g:g}, {ph:g} deg): {v}, |e| at the end {r:.2g} x the uncontrolled"
        for g, ph, v, r in result.trials
    )
    est = (
        "### Secondary-path error\n\n"
        "The exact per-sample loop (the discrete secondary path's states and the filter's two "
        "weights) converges for a step below the bound drawn, and for no step once the "
        "estimate's phase error passes about 90 deg; the averaged update's bound 2 Re(c) / "
        "|c|^2 ignores the path's dynamics and is about 80 times larger at 100 Hz. Simulated "
        f"2 s runs, step {_STEP:g}, the verdict from the error (gain, phase): {conv}.\n\n"
        + figure_markdown(
            "active_mount_estimate_error.png", FIGURES["active_mount_estimate_error.png"]
        )
    )
    gm, pm, sp, tp = result.lqg_margins
    fb = (
        "### Feedback\n\n"
        f"An LQG design on the transmitted force: peak |S| = {sp:.2f}, peak |T| = {tp:.2f} "
        f"(gain margin {gm:.2f}, phase margin {pm:.0f} deg on the grid{_pm_text(result)}). "
        "Feedback moves force "
        "between frequencies (|S| above 1 somewhere); the order-synchronous filter does not.\n\n"
        + figure_markdown("active_mount_feedback.png", FIGURES["active_mount_feedback.png"])
    )
    lin, amp = result.stiffness
    i = int(np.argmin(np.abs(lin.closed[0])))
    st = (
        "### Closed-loop stiffness at amplitude\n\n"
        f"The linear design's closed-loop stiffness dips to {abs(lin.closed[0, i]) / 1e3:.0f} "
        f"N/mm at {lin.freq[i]:.1f} Hz; with the nonlinear track in the loop (harmonic balance, "
        f"H = {amp.harmonics}) the minimum is {np.abs(amp.closed[0]).min() / 1e3:.0f} N/mm at "
        f"0.1 mm and {np.abs(amp.closed[1]).min() / 1e3:.0f} N/mm at 1 mm: the track's "
        "amplitude-dependent damping changes what the linear design promised. "
        f"{_limits_text(amp)}\n\n"
        + figure_markdown(
            "active_mount_closed_loop_stiffness.png",
            FIGURES["active_mount_closed_loop_stiffness.png"],
        )
    )
    i3 = int(np.argmin(np.abs(result.rpm - 3000.0)))
    bw = {k: v[i3] for k, v in result.body_wk.items()}
    body = (
        "### Body acceleration\n\n"
        "In the default quarter car (linear, small-amplitude track), the Wk-weighted body "
        f"acceleration at the second order at 3000 rpm is {bw['passive']:.3g} m/s^2 passive, "
        f"{bw['switchable']:.3g} switchable and {bw['active']:.2g} active: cancelling the "
        "mount's force cancels the engine's order at the body. The road's part of the ride "
        "(Figs. 9-10) is not changed by an order-synchronous filter.\n\n"
        + figure_markdown("active_mount_body.png", FIGURES["active_mount_body.png"])
    )
    return [intro, run, est, fb, st, body, _vehicle_section(result), _switch_section(result),
            _assumed(result)]  # fmt: skip


def _pm_text(result) -> str:
    """What a negative phase margin of the (stable) LQG loop means."""
    if result.lqg_margins[1] >= 0:
        return ""
    return (
        f"; the closed loop is stable (its poles), and the LQG controller has "
        f"{result.lqg_unstable} open-loop unstable poles, so by the Nyquist criterion the "
        "curve must encircle -1 that many times: the negative phase margin is the phase "
        "change at the crossover that would undo an encirclement, not an instability"
    )


def _limits_text(res) -> str:
    """Which amplitudes and frequencies ask the actuator past a limit (marked in the figure)."""
    parts = []
    for q, mask in res.over_limit.items():
        for i, x in enumerate(res.amplitude):
            if mask[i].any():
                f = res.freq[mask[i]]
                parts.append(f"{q} at {1e3 * x:g} mm, {f.min():g}-{f.max():g} Hz")
    if not parts:
        return "The drive, current and stroke stay within the actuator's limits."
    return ("The loop asks the actuator past its limits (red crosses in the figure: the "
            "rail would clip there, which the balance does not model): " + "; ".join(parts)
            + ".")  # fmt: skip


def _vehicle_section(result) -> str:
    veh = result.vehicle
    j = int(np.argmin(np.abs(veh.rpm - 1500.0)))
    m = veh.mounts[0]
    rows = ["| case | order-2 at the engine mount (m/s^2) | Wk-weighted RMS (m/s^2) |",
            "|---|---|---|"]  # fmt: skip
    for case in veh.cases:
        a = veh.orders[case].amplitude(f"a_body_mount_{m}")[j]
        rows.append(f"| {case} | {a:.3g} | {veh.comfort[case][j]:.3f} |")
    sat = veh.orders["FxLMS"].saturated
    rail = (
        f"the drive it asks for reaches the 12 V rail from {veh.rpm[sat][0]:.0f} rpm (drive "
        "scaled to the rail there: a residual remains)"
        if sat.any()
        else "the drive stays below the 12 V rail"
    )
    road = veh.roads
    return (
        "### Full vehicle over the rough road\n\n"
        "The powertrain of Table 4 on its three mounts in the default full vehicle at 18 mph "
        "over the paper's rough road, the engine's second-order force at its CG. The road "
        "part comes from the road PSD through each loop's frequency response (two "
        "independent tracks), the engine order from the steady state at each speed, added in "
        "power. At 1500 rpm (50 Hz):\n\n" + "\n".join(rows) + "\n\n"
        f"The converged filter cancels the order at the three mounts where its drive is "
        f"available; {rail}. The road dominates the comfort figure (road part "
        f"{road['passive'].body_wk:.3f} m/s^2 passive, {road['active'].body_wk:.3f} with the "
        f"actuators off, {road['feedback'].body_wk:.3f} with feedback): the Wk weighting is "
        "small at the engine orders, and the actuator's piston adds compliance to the chamber "
        "(the switched-off active mount is a little worse than the passive one over the road). "
        "The single-mount force feedback (-0.05 V/N) is unstable on the vehicle; at "
        f"{VEHICLE_GAIN:g} V/N it lowers the road part a little. The switchable mount's bypass "
        "(below 1000 rpm) softens the order at idle and worsens the road part.\n\n"
        + figure_markdown("active_mount_vehicle.png", FIGURES["active_mount_vehicle.png"])
    )


def _switch_section(result) -> str:
    run = result.switch_run
    text = "; ".join(
        f"at {e.time:.2f} s ({e.rpm:.0f} rpm) the valve {'opens' if e.opened else 'closes'}: "
        f"{e.force_before:.1f} N peak before, {e.peak_after:.1f} N peak within 0.5 s after, "
        + (
            f"settled within 5 % after {e.settled:.2f} s"
            if e.settled is not None
            else "not settled within 0.5 s"
        )
        for e in run.events
    )
    return (
        "### Switching in the time domain\n\n"
        "The switchable mount in a run-up through its switching speed, integrated with the "
        f"nonlinear track: {text}. Away from the switch the order amplitude follows the "
        "harmonic balance of the fixed state.\n\n"
        + figure_markdown("active_mount_switch.png", FIGURES["active_mount_switch.png"])
    )
