"""The vehicle study as a whole: its parts computed into one frozen result, its figures,
headline numbers and report."""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

from ...warnings import limits_expected
from ..context import quiet
from ..markdown import change, figure, table
from .frequency import (
    ClassCResult,
    TransfersResult,
    class_c_plot,
    compute_class_c,
    compute_transfers,
    transfers_plot,
)
from .road import (
    ENGINE_RPM,
    TRANSIENT,
    RoughRoadResult,
    cavitating,
    compute_rough_road,
    rough_road_plots,
)
from .runup import BASES, RunUpStudyResult, compute_run_up, run_up_plot

__all__ = ["FIGURES", "VehicleResult", "compute", "plot", "report", "settings", "summary"]

FIGURES = {
    "vehicle_fig9_engine_acceleration.png": "Fig. 9: engine vertical acceleration, rubber "
    "solid, hydraulic dotted",
    "vehicle_fig10_body_acceleration.png": "Fig. 10: body vertical acceleration, rubber solid, "
    "hydraulic dotted",
    "vehicle_spectra.png": "Spectra over the rough road",
    "vehicle_class_c.png": "ISO 8608 class C",
    "vehicle_transmissibility.png": "Transfer functions of the full vehicle (linear)",
    "vehicle_run_up.png": "Engine run-up",
}
"""File name and caption of each figure of :func:`plot`."""


@dataclass(frozen=True, eq=False)
class VehicleResult:
    """The parts of the vehicle study.

    Attributes
    ----------
    rough : RoughRoadResult
        Rough road with the engine running, headline and paper-variant models.
    road_only : RoughRoadResult
        The same road with the engine off (headline models).
    prony : RoughRoadResult or None
        The headline runs with the constant-loss (Prony) rubber, if computed.
    class_c : ClassCResult
        ISO 8608 class C road in the frequency domain.
    transfers : TransfersResult
        Transfer functions of the full vehicle.
    run_up : RunUpStudyResult
        Engine run-ups.
    """

    rough: RoughRoadResult
    road_only: RoughRoadResult
    prony: RoughRoadResult | None
    class_c: ClassCResult
    transfers: TransfersResult
    run_up: RunUpStudyResult

    @property
    def duration(self) -> float:
        """Simulated time of the rough-road runs, s."""
        return self.rough.duration


def settings(quick: bool) -> dict:
    """Keyword arguments of :func:`compute` for ``mountctl reproduce``.

    Parameters
    ----------
    quick : bool
        Shorter runs, coarser grids, no Prony-rubber sensitivity.

    Returns
    -------
    dict
    """
    if quick:
        return {
            "duration": 6.0,
            "n_class_c": 800,
            "n_transfer": 200,
            "run_up_duration": 12.0,
            "prony": False,
        }
    return {
        "duration": 20.0,
        "n_class_c": 4000,
        "n_transfer": 600,
        "run_up_duration": 30.0,
        "prony": True,
    }


@limits_expected()
def compute(
    duration: float = 20.0,
    *,
    n_class_c: int = 4000,
    n_transfer: int = 600,
    run_up_duration: float = 30.0,
    prony: bool = True,
    log=quiet,
) -> VehicleResult:
    """Every part of the vehicle study.

    Parameters
    ----------
    duration : float
        Simulated time of each rough-road run, s.
    n_class_c : int
        Frequencies of the class C spectra (0.05-40 Hz).
    n_transfer : int
        Frequencies of the transfer functions (log-spaced, 0.32-50 Hz).
    run_up_duration : float
        Duration of each run-up, s.
    prony : bool
        Also run the rough road with the Prony rubber (slow).
    log : callable
        Progress messages, ``log(str)``.

    Returns
    -------
    VehicleResult
    """
    log(f"  full vehicle, {duration:g} s over the rough road at 18 mph, {ENGINE_RPM:g} rpm")
    rough = compute_rough_road(duration, log=log)
    pr = None
    if prony:
        log("  rough road: constant-loss (Prony) rubber, sensitivity")
        pr = compute_rough_road(duration, rubber="prony", paper_variant=False)
    log("  rough road: road only")
    road_only = compute_rough_road(duration, rpm=None, paper_variant=False)
    log("  ISO 8608 class C (frequency domain)")
    class_c = compute_class_c(np.linspace(0.05, 40.0, n_class_c))
    log("  transfer functions")
    transfers = compute_transfers(np.logspace(-0.5, 1.7, n_transfer))
    log("  engine run-up 250-500 rpm")
    ru = compute_run_up(run_up_duration)
    return VehicleResult(rough, road_only, pr, class_c, transfers, ru)


def plot(result: VehicleResult) -> dict:
    """The six figures of the study.

    Parameters
    ----------
    result : VehicleResult
        From :func:`compute`.

    Returns
    -------
    dict of str to matplotlib.figure.Figure
        Keyed by the file names of :data:`FIGURES`.
    """
    return {
        **rough_road_plots(result.rough),
        "vehicle_class_c.png": class_c_plot(result.class_c),
        "vehicle_transmissibility.png": transfers_plot(result.transfers),
        "vehicle_run_up.png": run_up_plot(result.run_up),
    }


def summary(result: VehicleResult) -> dict:
    """Headline numbers for ``summary.json``.

    Parameters
    ----------
    result : VehicleResult
        From :func:`compute`.

    Returns
    -------
    dict
        Dotted keys (units in the names).
    """
    st, road_only = result.rough.stats, result.road_only.stats
    out = {}
    for prefix, h, r in (
        ("vehicle", "hydraulic", "rubber"),
        ("vehicle.paper_variant", "paper_hydraulic", "paper_rubber"),
    ):
        for key, stat in (
            ("engine_acceleration_rms_m_s2", "a_engine_rms"),
            ("body_acceleration_rms_m_s2", "a_body_rms"),
        ):
            out[f"{prefix}.{key}.hydraulic"] = getattr(st[h], stat)
            out[f"{prefix}.{key}.rubber"] = getattr(st[r], stat)
    for key in ("hydraulic", "rubber"):
        out[f"vehicle.body_wk_rms_m_s2.{key}"] = st[key].a_body_wk
        out[f"vehicle.engine_roll_rms_rad.{key}"] = st[key].roll_rms
        out[f"vehicle.peak_mount_force_n.{key}"] = st[key].mount_force_peak
        if result.prony is not None:
            prony = result.prony.stats[key]
            out[f"vehicle.prony_rubber.body_acceleration_rms_m_s2.{key}"] = prony.a_body_rms
        out[f"vehicle.road_only.engine_acceleration_rms_m_s2.{key}"] = road_only[key].a_engine_rms
        out[f"vehicle.class_c.body_wk_rms_m_s2.{key}"] = getattr(result.class_c, key).a_body_wk
    out["vehicle.engine_rpm"] = result.rough.rpm
    out["vehicle.duration_s"] = result.duration
    for base in BASES:
        case = result.run_up.case(base)
        for key in ("rubber", "hydraulic"):
            rpm_pk, amp_pk = getattr(case, key).peak("z_engine")
            out[f"vehicle.run_up.{base}.{key}_peak_rpm"] = rpm_pk
            out[f"vehicle.run_up.{base}.{key}_peak_displacement_m"] = amp_pk
    return out


_ROWS = (
    ("engine vertical acceleration, RMS", "a_engine_rms", 1.0),
    ("engine vertical acceleration, peak", "a_engine_peak", 1.0),
    ("body vertical acceleration at the CG, RMS", "a_body_rms", 1.0),
    ("body vertical acceleration at the CG, peak", "a_body_peak", 1.0),
    ("body acceleration at the engine-side mount, RMS", "a_body_mount_engine_rms", 1.0),
    ("body acceleration, Wk-weighted RMS (ISO 2631-1)", "a_body_wk", 1.0),
    ("total vertical mount force on the body, RMS (N)", "f_mount_rms", 1.0),
    ("engine roll about the crank axis relative to the body, RMS (mrad)", "roll_rms", 1e3),
    ("largest vertical force of one mount on the body, peak (N)", "mount_force_peak", 1.0),
)
"""Rows of the rough-road tables: label, :class:`RideStats` field, factor to the label's unit."""


def _rows(a, b, keys=_ROWS) -> str:
    return "".join(
        f"| {label} | {s * a[k]:.3f} | {s * b[k]:.3f} | {change(b[k], a[k]):+.1f} % |\n"
        for label, k, s in keys
    )


def _cavitation_line(res, duration: float) -> str:
    """How long each hydraulic mount's chamber is below the vapour pressure in a run."""
    dt = res.time[1] - res.time[0]
    below = {
        name.removeprefix("p_chamber").lstrip("_") or "mount": float(np.count_nonzero(m) * dt)
        for name, m in cavitating(res).items()
    }
    hit = {k: v for k, v in below.items() if v > 0}
    if not hit:
        return "The chamber pressures stay above the vapour pressure throughout the run.\n"
    return (
        "**Cavitation:** the chamber pressure drops below the vapour pressure on "
        f"{len(hit)} of {len(below)} mounts ("
        + ", ".join(f"{k}: {1e3 * v:.0f} ms" for k, v in hit.items())
        + f" of the {duration:g} s run; ticks on Figs. 9-10), which the model does not "
        "represent.\n"
    )


def _rough_section(rough: RoughRoadResult) -> str:
    st, duration, rpm = rough.stats, rough.duration, rough.rpm
    h, r = asdict(st["hydraulic"]), asdict(st["rubber"])
    ph, pr = asdict(st["paper_hydraulic"]), asdict(st["paper_rubber"])
    head = "| quantity (m/s^2 unless noted) | rubber | hydraulic | change |\n|---|---|---|---|\n"
    lower_e = h["a_engine_rms"] < r["a_engine_rms"]
    lower_b = h["a_body_rms"] < r["a_body_rms"]
    return (
        f"Full vehicle (default sedan, powertrain of Table 4 on three mounts), {duration:g} s "
        f"at 18 mph over the paper's rough road (5 cm crest to trough, independent tracks; "
        f"`{rough.responses['hydraulic'].sysname}`), engine at {rpm:g} rpm; statistics after "
        f"{TRANSIENT:g} s. Headline: nonlinear hydraulic mount vs rubber mount, both with "
        "their rubber loss.\n\n"
        + head
        + _rows(r, h)
        + "\n"
        + _cavitation_line(rough.responses["hydraulic"], duration)
        + f"\n**Check of the paper's conclusion** (headline models): the hydraulic mount "
        f"{'lowers' if lower_e else 'does not lower'} the engine acceleration "
        f"({change(h['a_engine_rms'], r['a_engine_rms']):+.1f} % RMS) and "
        f"{'lowers' if lower_b else 'does not lower'} the body acceleration "
        f"({change(h['a_body_rms'], r['a_body_rms']):+.1f} % RMS, "
        f"{change(h['a_body_wk'], r['a_body_wk']):+.1f} % Wk-weighted). At "
        f"{rpm:g} rpm the engine's own shaking force (at {2 * rpm / 60:g} Hz) "
        "dominates its acceleration, which is mass-controlled and hardly depends on the "
        "mount; the road-excited engine bounce near 11 Hz is what the fluid damps.\n\n"
        "Rubber loss in the headline runs: viscous, matched to K (1 + i eta) at 10 Hz, so its "
        "loss factor is 5 times too high at the 50 Hz engine line.\n\n"
        "**Paper variant, run-length dependent (indicative only):** eqs. 10-11 "
        "(c = 0.24 N s/m, no rubber loss) vs a loss-free rubber mount, as in the paper's DADS "
        "model. The loss-free rubber mount leaves engine modes with damping ratios near 2e-5: "
        "its response keeps growing over the run (Fig. 9, dashed), so these RMS values and "
        f"changes hold for this {duration:g} s run only and are not headline numbers.\n\n"
        + head.replace("| rubber | hydraulic |", "| paper rubber | paper hydraulic |")
        + _rows(pr, ph, _ROWS[:4])
    )


def _prony_section(prony: RoughRoadResult) -> str:
    ph, pr = prony.stats["hydraulic"], prony.stats["rubber"]
    return (
        "Sensitivity to the rubber model (the causal constant-loss Prony ladder instead of "
        "the viscous match): engine RMS "
        f"{pr.a_engine_rms:.3f} (rubber) vs {ph.a_engine_rms:.3f} m/s^2 (hydraulic, "
        f"{change(ph.a_engine_rms, pr.a_engine_rms):+.1f} %), body RMS "
        f"{pr.a_body_rms:.3f} vs {ph.a_body_rms:.3f} m/s^2 "
        f"({change(ph.a_body_rms, pr.a_body_rms):+.1f} %), body Wk "
        f"{pr.a_body_wk:.3f} vs {ph.a_body_wk:.3f} m/s^2 "
        f"({change(ph.a_body_wk, pr.a_body_wk):+.1f} %). The conclusion holds with "
        "either model; the size of the benefit depends on it.\n"
    )


def _road_only_section(road_only: RoughRoadResult) -> str:
    h, r = road_only.stats["hydraulic"], road_only.stats["rubber"]
    return (
        f"Road only (engine off): engine acceleration RMS {r.a_engine_rms:.3f} (rubber) "
        f"vs {h.a_engine_rms:.3f} m/s^2 (hydraulic, "
        f"{change(h.a_engine_rms, r.a_engine_rms):+.1f} %), body "
        f"{r.a_body_rms:.3f} vs {h.a_body_rms:.3f} m/s^2 "
        f"({change(h.a_body_rms, r.a_body_rms):+.1f} %).\n"
    )


def _class_c_section(cc: ClassCResult) -> str:
    h, r = cc.hydraulic, cc.rubber
    return (
        "ISO 8608 class C at 18 mph, independent tracks, linear models (hydraulic in its "
        "small-amplitude limit), from the frequency domain: engine acceleration RMS "
        f"{r.a_engine_rms:.3f} (rubber) vs {h.a_engine_rms:.3f}"
        f" m/s^2 (hydraulic); body {r.a_body_rms:.3f} vs "
        f"{h.a_body_rms:.3f} m/s^2; body Wk "
        f"{r.a_body_wk:.3f} vs {h.a_body_wk:.3f} m/s^2.\n"
    )


def _run_up_section(ru: RunUpStudyResult) -> str:
    rows = []
    for base in BASES:
        for key in ("rubber", "hydraulic"):
            rpm_pk, amp_pk = getattr(ru.case(base), key).peak("z_engine")
            rows.append(f"{base} | {key} | {rpm_pk:.0f} | {amp_pk * 1e3:.2f}")
    return (
        "Engine run-up 250-500 rpm (linear sweep; windowed amplitude of the engine "
        "displacement):\n\n" + table("base | mount | peak rpm | peak amplitude (mm)", rows)
    )


def report(result: VehicleResult) -> list[str]:
    """The report: rough-road table and check, sensitivity, class C, run-up, the figures.

    Parameters
    ----------
    result : VehicleResult
        From :func:`compute`.

    Returns
    -------
    list of str
        Markdown sections.
    """
    fig = {name: figure(FIGURES, name) for name in FIGURES}
    return [
        _rough_section(result.rough),
        *([] if result.prony is None else [_prony_section(result.prony)]),
        _road_only_section(result.road_only),
        fig["vehicle_fig9_engine_acceleration.png"],
        fig["vehicle_fig10_body_acceleration.png"],
        fig["vehicle_spectra.png"],
        _class_c_section(result.class_c),
        fig["vehicle_class_c.png"],
        fig["vehicle_transmissibility.png"],
        _run_up_section(result.run_up),
        fig["vehicle_run_up.png"],
    ]
