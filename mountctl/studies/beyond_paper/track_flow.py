"""Beyond the paper: unsteady laminar (Womersley) flow in the inertia track, Figs. 5-8 both ways.

The paper's track is a plug of fluid with a steady loss law (``track_flow="quasi_steady"``).
At the track resonance the Womersley number is about 9, so the laminar resistance and the
fluid's effective mass depend on frequency: ``track_flow="unsteady"`` uses the exact impedance
(:mod:`mountctl.mount.track_flow`) in the frequency domain and its four-state rational fit in
the time domain. This study recomputes the small-amplitude curves, Figs. 7-8 and the engine
headline of Figs. 5-6 both ways.

>>> res = compute(quick=True)
>>> bool(res.peak_loss_angle[1] < res.peak_loss_angle[0])  # the unsteady peak is lower
True
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from ...engine.on_mount import engine_response
from ...engine.results import EngineResponseResult
from ...mount.plots import dynamic_stiffness_plot
from ...mount.stiffness import dynamic_stiffness
from ...mount.track_flow import (
    STOKES_REYNOLDS_LIMIT,
    impedance_ratios,
    laminar_breakdown,
    stokes_reynolds_number,
    womersley_number,
)
from ...presets import yim2002_engine, yim2002_mount, yim2002_rubber_mount
from ...warnings import limits_expected
from ..figures import engine_figure, grid, legend_below, subplots
from ..limits import limits_sentence
from ..markdown import figure, table
from ..nonlinear_mount.parts import AMPLITUDES, LinearLossPeaks, crossover, index_300

__all__ = ["FIGURES", "MODELS", "TrackFlowStudyResult", "compute", "plot", "report", "summary"]

MODELS = ("quasi_steady", "unsteady")
"""The two track models, in the order of the result's pairs."""

FIGURES = {
    "beyond_track_flow_stiffness.png": "Figs. 7-8 both ways: stiffness magnitude and loss angle, "
    "quasi-steady (dashed) against unsteady (solid) track flow, small amplitude and 0.1-2 mm",
    "beyond_track_flow_impedance.png": "Womersley impedance: resistance and inertance against "
    "their steady values, by Womersley number",
    "beyond_track_flow_engine.png": "Figs. 5-6 both ways: engine displacement and transmitted "
    "force, quasi-steady against unsteady track flow",
}
"""File name and caption of each figure of :func:`plot`."""

_PREFIX = "beyond_paper.track_flow."


@dataclass(frozen=True, eq=False)
class TrackFlowStudyResult(LinearLossPeaks):
    """The paper's mount with quasi-steady and with unsteady track flow.

    Attributes
    ----------
    mounts : tuple of HydraulicMount
        Table 3's mount with ``track_flow`` = :data:`MODELS`.
    linear : tuple of DynamicStiffnessResult
        Small-amplitude (linear, exact hysteretic) K* on 1-50 Hz in 0.01 Hz steps, per model.
    nonlinear : tuple of DynamicStiffnessResult
        K* at ``mountctl.studies.nonlinear_mount.parts.AMPLITUDES`` by harmonic balance.
    stokes_reynolds : ndarray (n_amplitude, n_freq)
        U delta / nu of the unsteady solution (flag: above ``STOKES_REYNOLDS_LIMIT``).
    womersley : ndarray
        Womersley numbers of the impedance curves.
    resistance_ratio, inertance_ratio : ndarray
        Re Z / (8 mu L / (A a^2)) and (Im Z / omega) / (rho L / A) on ``womersley``.
    engine : tuple of EngineResponseResult
        The engine on the hydraulic mount per model (one-term, Figs. 5-6).
    engine_rubber : EngineResponseResult
        The engine on the rubber mount.
    """

    mounts: tuple
    linear: tuple
    nonlinear: tuple
    stokes_reynolds: np.ndarray
    womersley: np.ndarray
    resistance_ratio: np.ndarray
    inertance_ratio: np.ndarray
    engine: tuple
    engine_rubber: EngineResponseResult

    @property
    def womersley_at_resonance(self) -> float:
        """Womersley number at the track resonance sqrt(K_b / M_e) / (2 pi)."""
        m = self.mounts[0]
        return float(womersley_number(m, m.fluid_resonance_hz))

    def engine_headline(self, i: int) -> dict:
        """Engine numbers of model ``i``: 300 rpm displacement (m) and force (N), peak, crossover.

        Parameters
        ----------
        i : int
            Index into :data:`MODELS`.

        Returns
        -------
        dict
        """
        e, j = self.engine[i], index_300(self.engine[i].rpm)
        cross = crossover(e, self.engine_rubber)
        return {
            "displacement_300rpm_m": float(e.displacement[j]),
            "force_300rpm_n": float(e.transmitted_force[j]),
            "peak_rpm": float(e.rpm[np.argmax(e.displacement)]),
            "crossover_rpm": math.nan if cross is None else cross,
        }


@limits_expected()
def compute(quick: bool = True) -> TrackFlowStudyResult:
    """Compute the study: Figs. 7-8 and 5-6 with quasi-steady and unsteady track flow.

    Parameters
    ----------
    quick : bool
        Coarse grids and the one-term balance (about 3 s); otherwise 246 frequencies and 7
        harmonics.

    Returns
    -------
    TrackFlowStudyResult
    """
    base = yim2002_mount()
    mounts = tuple(dataclasses.replace(base, track_flow=t) for t in MODELS)
    freq = np.linspace(1.0, 50.0, 99 if quick else 246)
    harmonics = 1 if quick else 7
    fine = np.linspace(1.0, 50.0, 4901)  # 0.01 Hz: the linear peaks, cheap
    linear = tuple(dynamic_stiffness(m, fine) for m in mounts)
    amps = np.array(AMPLITUDES)
    nonlinear = tuple(dynamic_stiffness(m, freq, amps, harmonics) for m in mounts)
    v_c = np.abs(nonlinear[1].chamber_gain) * amps[:, None] * 2 * math.pi * freq[None, :]
    wo = np.geomspace(0.1, 100.0, 60 if quick else 200)
    res_ratio, ine_ratio = impedance_ratios(wo)
    rpm = np.unique(np.r_[np.geomspace(50.0, 3000.0, 150 if quick else 600), 300.0])
    eng = yim2002_engine()
    return TrackFlowStudyResult(
        mounts=mounts,
        linear=linear,
        nonlinear=nonlinear,
        stokes_reynolds=stokes_reynolds_number(mounts[1], v_c, freq[None, :]),
        womersley=wo,
        resistance_ratio=res_ratio,
        inertance_ratio=ine_ratio,
        engine=tuple(engine_response(m, eng, rpm) for m in mounts),
        engine_rubber=engine_response(yim2002_rubber_mount(), eng, rpm),
    )


def _stiffness_figure(result):
    fig, axs = subplots(2, 1, sharex=True, figsize=(6.8, 7.0))
    for k, ls in ((1, "-"), (0, "--")):  # the legend names the solid lines only
        hidden = None if k == 1 else "_quasi-steady"  # "_...": not in the legend
        dynamic_stiffness_plot(result.linear[k], axs, label=hidden, legend=False, color="k",
                               ls=ls)  # fmt: skip
        dynamic_stiffness_plot(result.nonlinear[k], axs, label=hidden, legend=False, ls=ls,
                               colors=[f"C{i}" for i in range(len(AMPLITUDES))],
                               validity=True)  # fmt: skip
    q, u = result.peak_loss_angle
    axs[0].set_title(
        f"Unsteady (solid) vs quasi-steady (dashed): small-amplitude peak {u:.1f} vs {q:.1f} deg",
        fontsize="medium",
    )
    legend_below(fig, axs[0])
    return fig


def _impedance_figure(result):
    fig, axs = subplots(2, 1, sharex=True, figsize=(6.4, 5.6))
    wo = result.womersley
    axs[0].loglog(wo, result.resistance_ratio, color="C0")
    axs[0].set_ylabel("R / (8 mu L / (A a^2))")
    axs[1].semilogx(wo, result.inertance_ratio, color="C1")
    axs[1].axhline(4 / 3, color="C2", ls=":", label="4/3: Poiseuille profile (Wo -> 0)")
    axs[1].axhline(1.0, color="C3", ls=":", label="1: plug flow (Wo -> infinity)")
    axs[1].set_ylabel("inertance / (rho L / A)")
    axs[1].set_xlabel("Womersley number a sqrt(omega / nu)")
    for ax in axs:
        ax.axvline(result.womersley_at_resonance, color="k", ls="--", lw=0.8)
    grid(axs, "both")
    axs[1].margins(y=0.1)  # the limit at 1 stays clear of the frame
    axs[1].legend(fontsize="small", title="limits of the inertance", loc="center left")
    axs[0].set_title(
        f"Track impedance; dashed: the track resonance (Wo = {result.womersley_at_resonance:.1f})",
        fontsize="medium",
    )
    return fig


def _engine_figure(result):
    runs = ((result.engine_rubber, "rubber mount", {"color": "k"}),
            (result.engine[0], "hydraulic, quasi-steady track",
             {"color": "C0", "ls": "--", "validity": True}),
            (result.engine[1], "hydraulic, unsteady track",
             {"color": "C1", "validity": True}))  # fmt: skip
    fig, axs = engine_figure(runs, figsize=(6.8, 6.4))
    legend_below(fig, axs[0])
    return fig


def plot(result: TrackFlowStudyResult) -> dict:
    """The study's figures.

    Parameters
    ----------
    result : TrackFlowStudyResult
        From :func:`compute`.

    Returns
    -------
    dict of str to matplotlib.figure.Figure
        Keyed by the file names of :data:`FIGURES`.
    """
    figs = (_stiffness_figure(result), _impedance_figure(result), _engine_figure(result))
    return dict(zip(FIGURES, figs, strict=True))


def summary(result: TrackFlowStudyResult) -> dict:
    """Headline numbers, dotted keys ``beyond_paper.track_flow.<name>`` (units in the names).

    Parameters
    ----------
    result : TrackFlowStudyResult
        From :func:`compute`.

    Returns
    -------
    dict
        Finite numbers (a missing crossover is left out).
    """
    out = {"womersley_at_track_resonance": result.womersley_at_resonance}
    out["stokes_reynolds_max"] = float(result.stokes_reynolds.max())
    out["stokes_reynolds_flagged_points"] = int(
        (result.stokes_reynolds > STOKES_REYNOLDS_LIMIT).sum()
    )
    for i, name in enumerate(MODELS):
        out[f"{name}.peak_loss_angle_deg"] = float(result.peak_loss_angle[i])
        out[f"{name}.peak_loss_frequency_hz"] = float(result.peak_loss_frequency[i])
        nl = result.nonlinear[i]
        for j, a in enumerate(AMPLITUDES):
            out[f"{name}.peak_loss_angle_{a * 1e3:g}mm_deg"] = float(nl.loss_angle[j].max())
        for key, val in result.engine_headline(i).items():
            if math.isfinite(val):
                out[f"{name}.engine.{key}"] = val
    return {_PREFIX + k: v for k, v in out.items()}


def report(result: TrackFlowStudyResult) -> list[str]:
    """The study's Markdown report, with the differences in numbers.

    Parameters
    ----------
    result : TrackFlowStudyResult
        From :func:`compute`.

    Returns
    -------
    list of str
        Markdown sections.
    """
    q, u = result.peak_loss_angle
    fq, fu = result.peak_loss_frequency
    wo_r = result.womersley_at_resonance
    ri, ii = (
        np.interp(wo_r, result.womersley, result.resistance_ratio),
        np.interp(wo_r, result.womersley, result.inertance_ratio),
    )
    intro = (
        "## Unsteady laminar track flow\n\n"
        f"At the track resonance ({result.mounts[0].fluid_resonance_hz:.2f} Hz) the Womersley "
        f"number is {wo_r:.2f}: the exact laminar resistance is {ri:.2f} times Poiseuille's and "
        f"the effective fluid mass {ii:.3f} times the plug-flow mass. With the exact impedance "
        f"the small-amplitude loss peak falls from {q:.1f} deg at {fq:.1f} Hz (quasi-steady) to "
        f"{u:.1f} deg at {fu:.1f} Hz (unsteady).\n\n"
        + figure(FIGURES, "beyond_track_flow_impedance.png")
    )
    rows = [f"small | {q:.1f} deg | {u:.1f} deg"]
    for j, a in enumerate(AMPLITUDES):
        pk = [r.loss_angle[j].max() for r in result.nonlinear]
        rows.append(f"{a * 1e3:g} mm | {pk[0]:.1f} deg | {pk[1]:.1f} deg")
    re_max = float(result.stokes_reynolds.max())
    flags = laminar_breakdown(result.nonlinear[1])
    n_flag = int(flags.sum())
    flagged = ", ".join(
        f"{a * 1e3:g}" for a, f in zip(AMPLITUDES, flags.any(axis=1), strict=True) if f
    )
    stiff = (
        "### Figs. 7-8 both ways\n\n"
        f"Harmonic balance with H = {result.nonlinear[0].harmonics}.\n\n"
        + table("amplitude | peak loss angle, quasi-steady | unsteady", rows)
        + "\nThe larger amplitudes are dominated by the quadratic loss, so the two models close "
        f"in there. The Stokes-layer Reynolds number U delta / nu reaches {re_max:.0f} "
        f"({n_flag} point(s) above {STOKES_REYNOLDS_LIMIT:.0f}, at X = {flagged or 'none'} mm, "
        "near the resonance: there the Stokes layer may turn turbulent and the laminar "
        "impedance is doubtful).\n\n" + figure(FIGURES, "beyond_track_flow_stiffness.png")
    )
    heads = [result.engine_headline(i) for i in range(2)]
    eng = []
    for key, lab, scale, fmt in (
        ("displacement_300rpm_m", "displacement at 300 rpm (mm)", 1e3, ".3f"),
        ("force_300rpm_n", "transmitted force at 300 rpm (N)", 1.0, ".1f"),
        ("peak_rpm", "displacement peak (rpm)", 1.0, ".0f"),
        ("crossover_rpm", "force crossover with the rubber mount (rpm)", 1.0, ".0f"),
    ):
        eng.append(f"{lab} | {heads[0][key] * scale:{fmt}} | {heads[1][key] * scale:{fmt}}")
    engine = (
        "### Figs. 5-6 both ways\n\n"
        + table("engine (Figs. 5-6) | quasi-steady | unsteady", eng)
        + "\n"
        "The engine runs use the one-term balance; the unsteady track enters with its exact "
        "impedance at the excitation frequency.\n\n"
        + figure(FIGURES, "beyond_track_flow_engine.png")
    )
    names = ("quasi-steady", "unsteady")
    limits = " ".join(
        [
            limits_sentence(r, f"The {n} track at amplitude")
            for n, r in zip(names, result.nonlinear, strict=True)
        ]
        + [
            limits_sentence(r, f"The engine on the {n} track")
            for n, r in zip(names, result.engine, strict=True)
        ]
    )
    return [intro, stiff, engine, limits + " The figures mark them.\n"]
