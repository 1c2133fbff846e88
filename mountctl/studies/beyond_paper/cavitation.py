"""Cavitation as a chamber law against the paper's flag: the force waveform, Figs. 5-6 and 7-8.

The paper's chamber stays linear below the vapour pressure (``cavitation="flag"``); with
``cavitation="model"`` its pressure has a floor at p_v (:mod:`mountctl.mount.cavitation`). The
study recomputes, both ways, the force and chamber pressure over one period at a large
amplitude near the track resonance, the engine on the mount (the paper's headline, Figs. 5-6)
and the amplitude-dependent dynamic stiffness (Figs. 7-8).

:func:`compute` returns a frozen :class:`CavitationStudyResult`; :func:`plot`,
:func:`summary` and :func:`report` draw, summarize and describe it.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from ...engine.on_mount import engine_response
from ...engine.results import EngineResponseResult
from ...mount.cavitation import chamber_pressure, solve_chamber
from ...mount.channels import mount_plant
from ...mount.plots import dynamic_stiffness_plot
from ...mount.stiffness import dynamic_stiffness
from ...presets import yim2002_engine, yim2002_mount, yim2002_rubber_mount
from ...warnings import limits_expected
from ..figures import engine_figure, grid, legend_below, subplots
from ..limits import limits_sentence
from ..markdown import figure, table
from ..nonlinear_mount.parts import AMPLITUDES, crossover, index_300, rpm_grid

__all__ = ["AMPLITUDES", "FIGURES", "CavitationStudyResult", "compute", "plot", "report",
           "summary"]  # fmt: skip

FIGURES = {
    "beyond_cavitation_waveform.png": "Force on the base and chamber pressure over one period, "
    "vapour floor against the paper's linear chamber",
    "beyond_cavitation_engine.png": "Figs. 5-6 with the vapour floor: engine displacement and "
    "transmitted force",
    "beyond_cavitation_stiffness.png": "Figs. 7-8 with the vapour floor: stiffness magnitude and "
    "loss angle",
}
"""File name and caption of each figure of :func:`plot`."""

_PREFIX = "beyond_paper.cavitation."
_ENGINE_KEYS = ("flag", "model", "model_multi")  # the engine responses in the summary


@dataclass(frozen=True, eq=False)
class CavitationStudyResult:
    """Both chamber laws on the paper's mount (Table 3) and engine.

    Attributes
    ----------
    engine : dict of str to EngineResponseResult
        ``"flag"``, ``"model"`` (H = 1, the paper's method), ``"flag_multi"``,
        ``"model_multi"`` (``harmonics`` harmonics) and ``"rubber"`` (the rubber mount, H = 1).
    stiffness : dict of str to DynamicStiffnessResult
        ``"flag"`` and ``"model"``: :data:`AMPLITUDES`, 1-50 Hz, ``harmonics`` harmonics.
    harmonics : int
        Harmonics of the multi-harmonic results.
    time : ndarray (n,)
        One period of the waveform point, s.
    force : dict of str to ndarray (n,)
        Force on the base over that period, N, ``"flag"`` and ``"model"``.
    pressure : dict of str to ndarray (n,)
        Absolute chamber pressure over that period, Pa (the model's after its floor).
    waveform_point : tuple of float
        (amplitude in m, frequency in Hz, harmonics) of the waveform.
    quick : bool
        Coarse grids.
    """

    engine: dict
    stiffness: dict
    harmonics: int
    time: np.ndarray
    force: dict
    pressure: dict
    waveform_point: tuple
    quick: bool

    @property
    def mount(self):
        """The paper's mount under ``cavitation="model"``."""
        return self.stiffness["model"].mount


def _laws():
    base = yim2002_mount()
    return {"flag": base, "model": dataclasses.replace(base, cavitation="model")}


def _waveform(amplitude: float, frequency: float, harmonics: int, n: int = 512):
    """Force on the base and absolute chamber pressure over one period, both laws."""
    theta = 2 * math.pi * np.arange(n + 1) / n
    basis = np.exp(1j * np.outer(np.arange(harmonics + 1), theta))
    force, pressure = {}, {}
    forcing = np.zeros((1, 1, 2), complex)
    forcing[..., 1] = -1j * amplitude  # x_top = X sin(omega t)
    for name, m in _laws().items():
        sol = solve_chamber(mount_plant, m, [frequency], forcing, harmonics, pressure=1)
        force[name] = np.real(sol.z[0, 0, :, 0] @ basis)
        p_lin = np.real(sol.p_linear[0, 0] @ basis)
        pressure[name] = (
            chamber_pressure(m, p_lin) if name == "model" else m.static_pressure + p_lin
        )
    return theta / (2 * math.pi * frequency), force, pressure


@limits_expected()
def compute(quick: bool = True) -> CavitationStudyResult:
    """Both chamber laws: the waveform point, the engine (Figs. 5-6), the stiffness (Figs. 7-8).

    Parameters
    ----------
    quick : bool
        Coarse grids (150 speeds, 60 frequencies, 5 harmonics) instead of 600 speeds, 246
        frequencies and 11 harmonics.

    Returns
    -------
    CavitationStudyResult
    """
    h = 5 if quick else 11
    rpm = rpm_grid(150 if quick else 600)
    freq = np.linspace(1.0, 50.0, 60 if quick else 246)
    eng = yim2002_engine()
    engine, stiffness = {}, {}
    for name, m in _laws().items():
        engine[name] = engine_response(m, eng, rpm, 1)
        engine[f"{name}_multi"] = engine_response(m, eng, rpm, h)
        stiffness[name] = dynamic_stiffness(m, freq, AMPLITUDES, harmonics=h)
    engine["rubber"] = engine_response(yim2002_rubber_mount(), eng, rpm, 1)
    f_w = float(round(yim2002_mount().fluid_resonance_hz))  # 11 Hz: near the track resonance
    point = (3e-3, f_w, 21 if quick else 41)
    time, force, pressure = _waveform(*point)
    return CavitationStudyResult(engine, stiffness, h, time, force, pressure, point, quick)


# --- figures ------------------------------------------------------------------------------


def _plot_waveform(res):
    fig, axs = subplots(2, 1, sharex=True, figsize=(6.8, 6.4))
    t_ms = 1e3 * res.time
    styles = {"flag": ("C0", "--", "paper's linear chamber (flag)"),
              "model": ("C3", "-", "vapour floor (model)")}  # fmt: skip
    for name, (color, ls, lab) in styles.items():
        axs[0].plot(t_ms, res.force[name], color=color, ls=ls, label=lab)
        axs[1].plot(t_ms, res.pressure[name] / 1e3, color=color, ls=ls, label=lab)
    pv = res.mount.vapour_pressure / 1e3
    axs[1].axhline(pv, color="k", lw=0.8, ls=":", label=f"vapour pressure {pv:g} kPa")
    axs[1].axhline(0.0, color="0.5", lw=0.6)
    a, f, h = res.waveform_point
    axs[0].set_title(f"X = {a * 1e3:g} mm at {f:g} Hz, base fixed, H = {h}", fontsize="medium")
    axs[0].set_ylabel("force on the base (N)")
    axs[1].set_ylabel("chamber pressure (kPa, absolute)")
    axs[1].set_xlabel("time over one period (ms)")
    grid(axs)
    axs[1].legend(fontsize="small")
    return fig


def _plot_engine(res):
    h = res.harmonics
    curves = (("rubber", "rubber mount", {"color": "k", "lw": 0.9}),
              ("flag", "hydraulic, flag (paper, H = 1)", {"color": "C0", "ls": "--"}),
              ("model", "hydraulic, vapour floor (H = 1)", {"color": "C3"}),
              ("model_multi", f"vapour floor (H = {h})", {"color": "C1", "ls": ":"}))  # fmt: skip
    # crosses: the speeds where the floor acts (H = 1)
    fig, axs = engine_figure(
        ((res.engine[key], lab, {"cavitation": key == "model", "validity": True, **style})
         for key, lab, style in curves),
        mark_300=False,
    )  # fmt: skip
    axs[1].set_xlabel("engine speed (rpm); x: the floor acts")
    legend_below(fig, axs[0], ncols=2)
    return fig


def _plot_stiffness(res):
    fig, axs = subplots(2, 1, sharex=True, figsize=(6.8, 7.0))
    for name, ls in (("flag", "--"), ("model", "-")):  # crosses: where the floor acts
        r = res.stiffness[name]
        colors = [f"C{i}" for i in range(r.amplitude.size)]  # matched by amplitude
        dynamic_stiffness_plot(r, axs, label=name, legend=False, cavitation=name == "model",
                               ls=ls, colors=colors, validity=True)  # fmt: skip
    axs[0].set_title(f"solid: vapour floor, dashed: flag (H = {res.harmonics})", fontsize="medium")
    legend_below(fig, axs[0], ncols=3)  # each mark's entry once, below the curves
    return fig


def plot(result: CavitationStudyResult) -> dict:
    """The study's figures, keyed by the file names of :data:`FIGURES`.

    Parameters
    ----------
    result : CavitationStudyResult
        From :func:`compute`.

    Returns
    -------
    dict of str to matplotlib.figure.Figure
    """
    figs = (_plot_waveform(result), _plot_engine(result), _plot_stiffness(result))
    return dict(zip(FIGURES, figs, strict=True))


# --- numbers and report -------------------------------------------------------------------


def _engine_numbers(e: EngineResponseResult, rubber: EngineResponseResult) -> dict:
    rpm, i300 = e.rpm, index_300(e.rpm)
    out = {
        "peak_rpm": float(rpm[np.argmax(e.displacement)]),
        "peak_displacement_m": float(e.displacement.max()),
        "peak_force_n": float(e.transmitted_force.max()),
        "force_at_300rpm_n": float(e.transmitted_force[i300]),
        "displacement_at_300rpm_m": float(e.displacement[i300]),
        "min_pressure_pa": float(e.min_pressure.min()),
    }
    cross = crossover(e, rubber)
    if cross is not None:
        out["crossover_rpm"] = cross
    return out


def _numbers(res: CavitationStudyResult) -> dict:
    """All headline numbers, nested by part."""
    e = res.engine
    cav = e["model"].cavitation
    ratio = e["model"].transmitted_force / e["flag"].transmitted_force - 1
    ratio_m = e["model_multi"].transmitted_force / e["flag_multi"].transmitted_force - 1
    sf, sm = res.stiffness["flag"], res.stiffness["model"]
    a, f, h = res.waveform_point
    return {
        "engine": {k: _engine_numbers(e[k], e["rubber"]) for k in _ENGINE_KEYS},
        "stiffness": {
            "amplitudes_m": list(AMPLITUDES),
            "harmonics": res.harmonics,
            "flag_peak_loss_angle_deg": sf.loss_angle.max(axis=1).tolist(),
            "model_peak_loss_angle_deg": sm.loss_angle.max(axis=1).tolist(),
            "flag_peak_loss_frequency_hz": sf.freq[sf.loss_angle.argmax(axis=1)].tolist(),
            "model_peak_loss_frequency_hz": sm.freq[sm.loss_angle.argmax(axis=1)].tolist(),
            "max_magnitude_change": np.abs(sm.magnitude / sf.magnitude - 1).max(axis=1).tolist(),
            "floor_points": int(sm.cavitation.sum()),
        },
        "waveform": {
            "amplitude_m": a, "frequency_hz": f, "harmonics": h,
            **{f"{k}_force_pk_pk_n": float(np.ptp(res.force[k])) for k in ("flag", "model")},
            "model_mean_force_n": float(np.mean(res.force["model"][:-1])),
            **{f"{k}_{q}_pressure_pa": float(fn(res.pressure[k][:-1]))
               for k in ("flag", "model") for q, fn in (("min", np.min), ("max", np.max),
                                                         ("mean", np.mean))},
        },
        "floor_band_rpm": [float(e["model"].rpm[cav].min()), float(e["model"].rpm[cav].max())]
        if cav.any() else [],
        "max_force_change": float(np.abs(ratio).max()),
        "max_force_change_rpm": float(e["model"].rpm[np.argmax(np.abs(ratio))]),
        "max_force_change_multi": float(np.abs(ratio_m).max()),
    }  # fmt: skip


def _flatten(d: dict, prefix: str) -> dict:
    out = {}
    for k, v in d.items():
        out.update(_flatten(v, f"{prefix}{k}.") if isinstance(v, dict) else {prefix + k: v})
    return out


def summary(result: CavitationStudyResult) -> dict:
    """Headline numbers, dotted keys ``beyond_paper.cavitation.<part>.<name>`` (SI units).

    Parameters
    ----------
    result : CavitationStudyResult
        From :func:`compute`.

    Returns
    -------
    dict of str to float, int or list
    """
    return _flatten(_numbers(result), _PREFIX)


def report(result: CavitationStudyResult) -> list[str]:
    """Markdown sections: the law, the waveform, the engine headline and Figs. 7-8 both ways.

    Parameters
    ----------
    result : CavitationStudyResult
        From :func:`compute`.

    Returns
    -------
    list of str
    """
    n = _numbers(result)
    m, w, ef, em = result.mount, n["waveform"], n["engine"]["flag"], n["engine"]["model"]
    band, emm, h = n["floor_band_rpm"], n["engine"]["model_multi"], result.harmonics
    law = (
        '**Cavitation as a chamber law.** With `cavitation="model"` the upper chamber\'s '
        f"pressure is linear above p_v + w (p_v = {m.vapour_pressure / 1e3:g} kPa, w = "
        f"{m.cavitation_smoothing / 1e3:g} kPa), floored at p_v below it (a vapour volume that "
        "grows at nearly constant pressure; no gas release), with a one-sided C1 smoothing in "
        "between (`mountctl.mount.cavitation`). The law is not odd: the balance carries the "
        "mean and every harmonic. Where the linear pressure stays above p_v + w the results "
        'are the paper\'s (`"flag"`, the default) exactly.\n'
    )
    wave = (
        figure(FIGURES, "beyond_cavitation_waveform.png")
        + f"\nAt X = {w['amplitude_m'] * 1e3:g} mm and {w['frequency_hz']:g} Hz the paper's "
        f"chamber reaches {w['flag_min_pressure_pa'] / 1e3:.1f} kPa absolute (a tension no "
        f"liquid holds); with the floor it stops at {w['model_min_pressure_pa'] / 1e3:.2f} kPa "
        f"and its positive peak goes from {w['flag_max_pressure_pa'] / 1e3:.0f} to "
        f"{w['model_max_pressure_pa'] / 1e3:.0f} kPa (mean {w['model_mean_pressure_pa'] / 1e3:.0f}"
        f" kPa against {w['flag_mean_pressure_pa'] / 1e3:.0f} kPa). The force clips: "
        f"peak-to-peak {w['flag_force_pk_pk_n']:.0f} N (flag) against "
        f"{w['model_force_pk_pk_n']:.0f} N, with a mean of {w['model_mean_force_n']:.1f} N and "
        "even harmonics that the linear chamber cannot produce.\n"
    )
    rows = (
        f"{label} | {ef[k] * s:.{p}f} | {em[k] * s:.{p}f} | {emm[k] * s:.{p}f}"
        for label, k, s, p in (("peak speed (rpm)", "peak_rpm", 1, 0),
                               ("peak displacement (mm)", "peak_displacement_m", 1e3, 3),
                               ("peak transmitted force (N)", "peak_force_n", 1, 1),
                               ("displ. at 300 rpm (mm)", "displacement_at_300rpm_m", 1e3, 3),
                               ("force at 300 rpm (N)", "force_at_300rpm_n", 1, 1),
                               ("min. chamber pressure (kPa abs.)", "min_pressure_pa", 1e-3, 1))
    )  # fmt: skip
    cross = (
        f" The force crossover with the rubber mount moves from {ef['crossover_rpm']:.0f} to "
        f"{em['crossover_rpm']:.0f} rpm."
        if "crossover_rpm" in ef and "crossover_rpm" in em
        else ""
    )
    engine = (
        figure(FIGURES, "beyond_cavitation_engine.png")
        + "\n"
        + table(f"engine on the mount | flag (paper, H = 1) | floor, H = 1 | floor, H = {h}", rows)
        + (f"\nThe floor acts from {band[0]:.0f} to {band[1]:.0f} rpm (grid points). " if band
           else "\nThe floor never acts. ")
        + f"There the transmitted force changes by up to {n['max_force_change'] * 100:.1f} % "
        f"(at {n['max_force_change_rpm']:.0f} rpm; {n['max_force_change_multi'] * 100:.1f} % "
        f"with H = {h}).{cross} Outside the band both laws give the same numbers. Inside it "
        "the one-term balance (mean and first harmonic) of the clipped chamber is coarse: "
        f"read the H = {h} column.\n"
    )  # fmt: skip
    s = n["stiffness"]
    srows = (
        f"{a * 1e3:g} mm | {s['flag_peak_loss_angle_deg'][i]:.1f} deg at "
        f"{s['flag_peak_loss_frequency_hz'][i]:.1f} Hz | {s['model_peak_loss_angle_deg'][i]:.1f} "
        f"deg at {s['model_peak_loss_frequency_hz'][i]:.1f} Hz | "
        f"{s['max_magnitude_change'][i] * 100:.1f} %"
        for i, a in enumerate(AMPLITUDES)
    )
    stiff = (
        figure(FIGURES, "beyond_cavitation_stiffness.png")
        + "\n"
        + table("amplitude | peak loss angle, flag | with the floor | max. change of the "
                "stiffness magnitude", srows)
        + f"\n{s['floor_points']} of the {len(AMPLITUDES)} x {result.stiffness['model'].freq.size}"
        f" points (H = {result.harmonics}) reach the floor; the small amplitudes are untouched.\n"
    )  # fmt: skip
    h = result.harmonics
    mounts = {"flag": "the hydraulic mount (cavitation flagged, H = 1)",
              "flag_multi": f"the hydraulic mount (cavitation flagged, H = {h})",
              "model": "the mount with the vapour floor (H = 1)",
              "model_multi": f"the mount with the vapour floor (H = {h})",
              "rubber": "the rubber mount"}  # fmt: skip
    stiffness = {"flag": f"The dynamic stiffness with cavitation flagged (H = {h})",
                 "model": f"The dynamic stiffness with the vapour floor (H = {h})"}  # fmt: skip
    limits = " ".join(
        [limits_sentence(r, f"The engine on {mounts.get(k, k)}") for k, r in result.engine.items()]
        + [limits_sentence(r, stiffness.get(k, k)) for k, r in result.stiffness.items()]
    )
    return [law, wave, engine, stiff, limits + " The figures mark them.\n"]
