"""Figures of the nonlinear mount study, drawn from its result."""

from __future__ import annotations

import numpy as np

from ...mount.plots import dynamic_stiffness_plot
from ..figures import engine_figure, grid, legend_below, speed_ticks, subplots
from .parts import AMPLITUDES

__all__ = ["FIGURES", "plot"]

FIGURES = {
    "fig5_6_engine_response.png": "Figs. 5-6: engine displacement and transmitted force, "
    "hydraulic against rubber mount",
    "fig7_8_dynamic_stiffness.png": "Figs. 7-8: dynamic stiffness and loss factor for input "
    "amplitudes 0.1, 0.5, 1, 2 mm",
    "one_term_error.png": "One-term (eq. 7) error against multi-harmonic",
    "cavitation_map.png": "Minimum chamber pressure over the cycle",
    "decoupler.png": "Dynamic stiffness with a decoupler",
}
"""File name and caption of each figure of :func:`plot`."""


def _engine(part):
    curves = (
        (part.rubber, "rubber mount", {"color": "k"}),
        (part.hydraulic, "hydraulic mount (paper method, H = 1)", {"color": "C0"}),
        (part.hydraulic_multi, f"hydraulic mount (H = {part.multi_harmonics})",
         {"color": "C1", "ls": ":"}),
    )  # fmt: skip
    fig, axs = engine_figure(
        (res, lab, {"cavitation": True, "validity": True, **st}) for res, lab, st in curves
    )
    i = part.i300
    for ax, q, scale in zip(axs, ("displacement", "transmitted_force"), (1e3, 1.0), strict=True):
        for res, _, style in curves[:2]:
            y = getattr(res, q) * scale
            ax.plot(res.rpm[i], y[i], "o", mfc="none", color=style["color"], ms=7)
    speed_ticks(axs[1], [50, 100, 200, 300, 500, 1000, 2000, 3000])
    axs[1].set_xlabel("engine speed (rpm, log scale); dashed: 300 rpm, the paper's point")
    h, r = part.hydraulic, part.rubber
    axs[0].set_title(
        f"Figs. 5-6: at 300 rpm {h.displacement[i] * 1e3:.2f} mm / {h.transmitted_force[i]:.0f} N "
        f"(hydraulic) vs {r.displacement[i] * 1e3:.2f} mm / {r.transmitted_force[i]:.0f} N "
        "(rubber)" + _limits_at(h, i),
        fontsize="medium",
    )
    axs[0].plot([], [], "o", mfc="none", color="0.3", label="300 rpm")
    legend_below(fig, axs[0], ncols=2)
    return fig


def _limits_at(res, i) -> str:
    """A second title line naming the limits the hydraulic response passes at point ``i``."""
    passed = [k for k in ("stroke", "womersley") if res.validity[k][i]]
    if not passed:
        return ""
    text = {
        "stroke": f"stroke {res.stroke_ratio[i]:.2f} L_t",
        "womersley": f"quasi-steady error {100 * res.quasi_steady_error[i]:.1f} %",
    }
    return "\nhydraulic there past the model's limits: " + ", ".join(text[k] for k in passed)


def _stiffness(part):
    one, many = part.one, part.many
    fig, axs = subplots(2, 1, sharex=True, figsize=(6.8, 7.0))
    cav = many.cavitation | one.cavitation  # crossed where either method cavitates
    for ax, q in zip(axs, ("magnitude", "loss_factor"), strict=True):
        dynamic_stiffness_plot(one, ax, quantity=q, legend=False, cavitation=cav, validity=True)
        # label "_...": the multi-harmonic lines stay out of the legend, one entry names them
        dynamic_stiffness_plot(many, ax, quantity=q, legend=False, label="_H", color="k",
                               ls=":", lw=0.8)  # fmt: skip
    axs[0].plot([], [], "k:", lw=0.8, label=f"H = {many.harmonics}")
    axs[0].set_xlabel("")
    axs[0].set_title(f"Figs. 7-8: one-term (lines) and H = {many.harmonics} (dotted)")
    legend_below(fig, axs[0])
    return fig


def _error(part):
    fig, ax = subplots(figsize=(6.4, 4.2))
    for i, a in enumerate(AMPLITUDES):
        ax.semilogy(part.one.freq, np.maximum(part.error[i], 1e-12), label=f"X = {a * 1e3:g} mm")
    ax.set_xlabel("frequency (Hz)")
    # two lines: on one the label is longer than the axis and is clipped
    ax.set_ylabel(f"complex relative error\n|K*(H=1) / K*(H={part.many.harmonics}) - 1|")
    ax.set_title("Error of the paper's one-term method")
    grid(ax, "both")
    legend_below(fig, ncols=len(AMPLITUDES))
    return fig


def _cavitation(part):
    res = part.map
    amps_mm = res.amplitude * 1e3
    fig, ax = subplots(figsize=(6.4, 4.2))
    shown = np.clip(res.min_pressure, 0.0, None) / 1e3
    cs = ax.contourf(res.freq, amps_mm, shown, levels=20, cmap="viridis")
    fig.colorbar(cs, ax=ax, label="min. absolute chamber pressure (kPa, clipped at 0)")
    ax.contour(res.freq, amps_mm, res.min_pressure, levels=[res.mount.vapour_pressure], colors="r")
    # the other limits the map passes, as the boundaries of their regions
    limits = (
        (res.stroke_ratio, 1.0, "C6", "--", "fluid stroke = track length"),
        (res.quasi_steady_error, 0.05, "orange", ":", "quasi-steady track off by 5 % (Womersley)"),
    )
    for field, level, color, ls, label in limits:
        if field.min() < level < field.max():
            ax.contour(res.freq, amps_mm, field, levels=[level], colors=color, linestyles=ls)
            ax.plot([], [], color=color, ls=ls, label=label)
    ax.plot([], [], color="r", label="vapour pressure")
    legend_below(fig, ax, ncols=2)
    ax.set_xlabel("frequency (Hz)")
    ax.set_ylabel("input amplitude (mm)")
    ax.set_title("Cavitation map and the model's limits (static pressure 101.3 kPa)")
    return fig


def _decoupler(part):
    fig, axs = subplots(2, 1, sharex=True, figsize=(6.4, 6.0))
    dynamic_stiffness_plot(part.with_decoupler, axs, legend=False, cavitation=True, validity=True)
    dynamic_stiffness_plot(part.without, axs, label="no decoupler", color="k", ls=":",
                           legend=False, cavitation=True, validity=True)  # fmt: skip
    legend_below(fig, axs[0])
    axs[0].set_title("Decoupler (assumed plate, gap +-0.5 mm): amplitude switching")
    return fig


def plot(result) -> dict:
    """The five figures of the study.

    Parameters
    ----------
    result : NonlinearMountResult
        From :func:`~mountctl.studies.nonlinear_mount.compute`.

    Returns
    -------
    dict of str to matplotlib.figure.Figure
        Keyed by the file names of :data:`FIGURES`.
    """
    figs = (
        _engine(result.engine),
        _stiffness(result.stiffness),
        _error(result.stiffness),
        _cavitation(result.cavitation),
        _decoupler(result.decoupler),
    )
    return dict(zip(FIGURES, figs, strict=True))
