"""Headline numbers and the Markdown report of the nonlinear mount study, from its result."""

from __future__ import annotations

import numpy as np

from ...mount.track_flow import womersley_number
from ..limits import limits_sentence, limits_summary
from ..markdown import figure
from .parts import AMPLITUDES, DECOUPLER_AMPLITUDES, crossover
from .plots import FIGURES

__all__ = ["report", "summary"]


def summary(result) -> dict:
    """Headline numbers for ``summary.json``.

    Parameters
    ----------
    result : NonlinearMountResult
        From :func:`~mountctl.studies.nonlinear_mount.compute`.

    Returns
    -------
    dict
        Dotted keys (units in the names).
    """
    e, s = result.engine, result.stiffness
    rpm, i = e.rpm, e.i300
    out = {
        "engine_response.rubber_peak_rpm": float(rpm[np.argmax(e.rubber.displacement)]),
        "engine_response.hydraulic_peak_rpm": float(rpm[np.argmax(e.hydraulic.displacement)]),
        "engine_response.crossover_rpm": crossover(e.hydraulic, e.rubber),
    }
    for name, res in (("hydraulic", e.hydraulic), ("rubber", e.rubber)):
        out[f"engine_response.at_300rpm.{name}.displacement_m"] = res.displacement[i]
        out[f"engine_response.at_300rpm.{name}.force_n"] = res.transmitted_force[i]
    out["dynamic_stiffness.amplitudes_m"] = list(AMPLITUDES)
    out["dynamic_stiffness.peak_loss_angle_deg"] = s.one.loss_angle.max(axis=1)
    out["dynamic_stiffness.peak_loss_frequency_hz"] = s.one.freq[s.peak_index]
    out["dynamic_stiffness.one_term_max_error"] = s.error.max(axis=1)
    out["cavitation.amplitude_threshold_m"] = result.cavitation.threshold[0]
    d = result.decoupler
    out["decoupler.stiffness_10hz_n_per_m"] = d.with_decoupler.magnitude[:, d.i10]
    h = e.hydraulic
    out["engine_response.at_300rpm.hydraulic.stroke_ratio"] = h.stroke_ratio[i]
    out["engine_response.at_300rpm.hydraulic.quasi_steady_error"] = h.quasi_steady_error[i]
    out["engine_response.at_300rpm.hydraulic.model_limits"] = [
        k for k, m in h.validity.items() if m[i]
    ]
    for prefix, res in (
        ("engine_response.hydraulic", h),
        ("engine_response.hydraulic_multi", e.hydraulic_multi),
        ("dynamic_stiffness.one_term", s.one),
        ("dynamic_stiffness.multi_harmonic", s.many),
        ("cavitation.map", result.cavitation.map),
        ("decoupler.with_decoupler", d.with_decoupler),
        ("decoupler.without", d.without),
    ):
        out |= limits_summary(res, prefix)
    return out


def _engine_limits(e) -> str:
    """The limits the headline at 300 rpm and both hydraulic responses pass; their stability."""
    h, i = e.hydraulic, e.i300
    passed = [k for k in ("stroke", "womersley") if h.validity[k][i]]
    at_300 = (
        "At 300 rpm the hydraulic headline itself is past the model's limits: the fluid stroke "
        f"is {h.stroke_ratio[i]:.2f} track lengths (limit 1) and the quasi-steady track would be "
        f"off by {100 * h.quasi_steady_error[i]:.1f} % (limit 5 %), so read it as the model's "
        "answer, not a mount's. "
        if passed
        else f"At 300 rpm the hydraulic response is within the model's limits (fluid stroke "
        f"{h.stroke_ratio[i]:.2f} track lengths, quasi-steady error "
        f"{100 * h.quasi_steady_error[i]:.1f} %). "
    )
    return (
        at_300
        + limits_sentence(h, "The one-term hydraulic response (Figs. 5-6)")
        + " "
        + limits_sentence(e.hydraulic_multi, f"The H = {e.multi_harmonics} hydraulic response")
        + " Marked in the figure (open markers per limit, crosses: cavitation, rings: unstable "
        "orbits).\n"
    )


def _engine(e) -> str:
    rpm, i = e.rpm, e.i300
    hyd, rub = e.hydraulic, e.rubber
    cross = crossover(hyd, rub)
    lower = [c for c in e.force_crossings if c < 300]
    err = e.one_term_error
    return (
        figure(FIGURES, "fig5_6_engine_response.png")
        + "\n| at 300 rpm | hydraulic | rubber |\n|---|---|---|\n"
        f"| engine displacement | {hyd.displacement[i] * 1e3:.3f} mm | "
        f"{rub.displacement[i] * 1e3:.3f} mm |\n"
        f"| transmitted force | {hyd.transmitted_force[i]:.1f} N | "
        f"{rub.transmitted_force[i]:.1f} N |\n\n"
        f"The paper: *for the hydraulic engine mount, the displacement of the engine and the "
        f"transmitted force are decreased near the 300 rpm*. Reproduced: the rubber mount "
        f"resonates at {rpm[np.argmax(rub.displacement)]:.0f} rpm (sqrt(K_m/M_en) as an order-2 "
        f"excitation), the hydraulic mount at {rpm[np.argmax(hyd.displacement)]:.0f} rpm. The "
        f"hydraulic mount transmits less force between "
        f"{lower[-1] if lower else rpm[0]:.0f} and {rpm[-1] if cross is None else cross:.0f} rpm "
        "and more above that crossover, where its dynamic stiffness is higher (up to K_m + K_b "
        "once the track fluid is blocked); it also transmits slightly more at the lowest speeds, "
        f"where the forces are small. The one-term method's force error against "
        f"H = {e.multi_harmonics} is at most {err.max() * 100:.2f} % (at "
        f"{e.hydraulic_multi.rpm[np.argmax(err)]:.0f} rpm).\n\n"
        + _engine_cavitation(e)
        + "\n"
        + _engine_limits(e)
    )


def _engine_cavitation(e) -> str:
    """The band of speeds where the hydraulic mount's chamber cavitates, beside the headline."""
    cav = e.hydraulic.cavitation
    if not cav.any():
        return "The chamber pressure stays above the vapour pressure at every speed.\n"
    lo, hi = e.rpm[cav].min(), e.rpm[cav].max()
    peak = e.rpm[np.argmax(e.hydraulic.displacement)]
    inside = [c for c in e.force_crossings if lo <= c <= hi]
    return (
        f"**Cavitation band: {lo:.0f}-{hi:.0f} rpm** (grid points; the one-term solution's "
        "minimum absolute chamber pressure is below the vapour pressure there, crosses in the "
        f"figure). The hydraulic peak ({peak:.0f} rpm)"
        + (f" and the force crossover ({inside[0]:.0f} rpm)" if inside else "")
        + " lie inside it: the model keeps the fluid continuous, so near the peak the real "
        "mount would cavitate and its response differ; read those numbers as the model's, not "
        "a mount's.\n"
    )


def _stiffness(s, mount) -> list[str]:
    one, freq, peak, err = s.one, s.one.freq, s.peak_index, s.error
    rows = "".join(
        f"| {a * 1e3:g} mm | {one.loss_angle[i].max():.1f} deg at {freq[peak[i]]:.1f} Hz | "
        f"{one.magnitude[i].min() / 1e3:.0f}-{one.magnitude[i].max() / 1e3:.0f} N/mm |\n"
        for i, a in enumerate(AMPLITUDES)
    )
    worst = int(err.max(axis=1).argmax())
    wo = [float(womersley_number(mount, f)) for f in (11.1, 5.0, 50.0)]
    return [
        f"Track friction: `{mount.friction}` (Churchill 1977, smooth pipe; the paper names no "
        "friction-factor model). It is **quasi-steady**: the steady-flow friction factor at "
        "the instantaneous Reynolds number. At the track resonance the Womersley number "
        f"(D_h / 2) sqrt(omega / nu) is about {wo[0]:.0f} ({wo[1]:.0f}-{wo[2]:.0f} over 5-50 Hz), "
        "where the "
        "oscillating flow's velocity profile is far from Poiseuille's and the wall shear "
        "differs from the steady value: a limit of the model (and of the paper's). Input "
        "amplitudes 0.1, 0.5, 1 and 2 mm are this package's choice: the paper shows several "
        "amplitudes without giving them.\n",
        figure(FIGURES, "fig7_8_dynamic_stiffness.png")
        + "\n| amplitude | peak loss angle | |K*| range |\n|---|---|---|\n"
        + rows
        + "\nThe paper: *the damping significantly affects the dynamic stiffness and the "
        "dynamic loss factor between 5 and 15 Hz*. Reproduced: the loss peak falls from "
        f"{freq[peak[0]]:.1f} Hz to {freq[peak[-1]]:.1f} Hz and flattens as the amplitude grows "
        "(C_e grows with X_c omega, eq. 7).\n",
        limits_sentence(s.one, "The one-term dynamic stiffness (Figs. 7-8)")
        + " "
        + limits_sentence(s.many, f"The H = {s.many.harmonics} dynamic stiffness")
        + " The figure marks the one-term points past each limit.\n",
        figure(FIGURES, "one_term_error.png")
        + f"\nThe one-term method's complex relative error is at most {err.max() * 100:.2f} % "
        f"(largest at {AMPLITUDES[worst] * 1e3:g} mm, {freq[int(err[worst].argmax())]:.1f} Hz).\n",
    ]


def _cavitation(c) -> str:
    first, below = c.threshold
    p1 = c.first_harmonic.chamber_pressure.max(axis=1)
    return (
        figure(FIGURES, "cavitation_map.png")
        + f"\nFirst-harmonic chamber pressure at 1 and 2 mm peaks at {p1[0] / 1e3:.0f} and "
        f"{p1[1] / 1e3:.0f} kPa near the track resonance, so the absolute pressure would fall "
        "below the vapour pressure: "
        + (
            f"cavitation starts between {below * 1e3:.2f} and {first * 1e3:.2f} mm (grid "
            "spacing), **inside the paper's own Figs. 7-8** (the model, like the paper's, keeps "
            "the fluid incompressible and continuous there, so its answers at those points are "
            "optimistic; the map clips the unphysical negative absolute pressures at 0).\n"
            if first is not None
            else "no operating point of the map cavitates.\n"
        )
        + "\n"
        + limits_sentence(c.map, "The map")
        + " The figure draws the boundaries of the stroke and quasi-steady limits.\n"
    )


def _decoupler(d) -> str:
    res, i10 = d.with_decoupler, d.i10
    return (
        figure(FIGURES, "decoupler.png")
        + "\nAt 10 Hz |K*| is "
        + ", ".join(
            f"{res.magnitude[i, i10] / 1e3:.0f} N/mm at {a * 1e3:g} mm"
            for i, a in enumerate(DECOUPLER_AMPLITUDES)
        )
        + ": at small amplitude the plate short-circuits the track (stiffness near K_m, no "
        "track resonance), at large amplitude it bottoms out and the track takes over. The "
        "plate's parameters are assumed (see `mountctl.presets.assumed_decoupler`); the paper "
        "describes the decoupler but does not model it.\n\n"
        + limits_sentence(res, "The mount with the decoupler")
        + " "
        + limits_sentence(d.without, "The mount without it (2 mm, one-term)")
        + "\n"
    )


def report(result) -> list[str]:
    """The report: Figs. 5-8 with their tables, the one-term error, cavitation, decoupler.

    Parameters
    ----------
    result : NonlinearMountResult
        From :func:`~mountctl.studies.nonlinear_mount.compute`.

    Returns
    -------
    list of str
        Markdown sections.
    """
    return [
        _engine(result.engine),
        *_stiffness(result.stiffness, result.mount),
        _cavitation(result.cavitation),
        _decoupler(result.decoupler),
    ]
