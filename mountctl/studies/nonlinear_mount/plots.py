"""Figures of the nonlinear mount study, drawn from its result."""

from __future__ import annotations

import numpy as np

from ...mount.plots import dynamic_stiffness_plot, engine_response_plot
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


def _engine(part, plt):
    fig, axs = plt.subplots(2, 1, sharex=True, figsize=(6.4, 6.4), layout="constrained")
    engine_response_plot(part.rubber, axs, label="rubber mount", color="k")
    engine_response_plot(
        part.hydraulic, axs, label="hydraulic mount (paper method, H = 1)", color="C0"
    )
    engine_response_plot(
        part.hydraulic_multi,
        axs,
        label=f"hydraulic mount (H = {part.multi_harmonics})",
        color="C1",
        ls=":",
    )
    for a in axs:
        a.set_yscale("log")
    axs[0].set_title("Figs. 5-6: engine on the mount, F = 4 M_p w^2 R^2/L cos 2wt")
    return fig


def _stiffness(part, plt):
    one, many = part.one, part.many
    fig, axs = plt.subplots(2, 1, sharex=True, figsize=(6.4, 6.4), layout="constrained")
    dynamic_stiffness_plot(one, axs[0], quantity="magnitude")
    dynamic_stiffness_plot(one, axs[1], quantity="loss_factor", legend=False)
    for i in range(len(AMPLITUDES)):
        axs[0].plot(one.freq, many.magnitude[i] / 1e3, "k:", lw=0.8)
        axs[1].plot(one.freq, many.loss_factor[i], "k:", lw=0.8)
    axs[0].set_xlabel("")
    axs[0].set_title(f"Figs. 7-8: one-term (lines) and H = {many.harmonics} (dotted)")
    return fig


def _error(part, plt):
    fig, ax = plt.subplots(figsize=(6.4, 3.8), layout="constrained")
    for i, a in enumerate(AMPLITUDES):
        ax.semilogy(part.one.freq, np.maximum(part.error[i], 1e-12), label=f"X = {a * 1e3:g} mm")
    ax.set_xlabel("frequency (Hz)")
    ax.set_ylabel(f"complex relative error |K*(H=1) / K*(H={part.many.harmonics}) - 1|")
    ax.set_title("Error of the paper's one-term method")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize="small")
    return fig


def _cavitation(part, plt):
    res = part.map
    amps_mm = res.amplitude * 1e3
    fig, ax = plt.subplots(figsize=(6.4, 4.2), layout="constrained")
    shown = np.clip(res.min_pressure, 0.0, None) / 1e3
    cs = ax.contourf(res.freq, amps_mm, shown, levels=20, cmap="viridis")
    fig.colorbar(cs, ax=ax, label="min. absolute chamber pressure (kPa, clipped at 0)")
    ax.contour(res.freq, amps_mm, res.min_pressure, levels=[res.mount.vapour_pressure], colors="r")
    ax.set_xlabel("frequency (Hz)")
    ax.set_ylabel("input amplitude (mm)")
    ax.set_title("Cavitation map (red: vapour pressure, static 101.3 kPa)")
    return fig


def _decoupler(part, plt):
    fig, axs = plt.subplots(2, 1, sharex=True, figsize=(6.4, 6.0), layout="constrained")
    dynamic_stiffness_plot(part.with_decoupler, axs)
    dynamic_stiffness_plot(part.without, axs, label="no decoupler", color="k", ls=":")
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
    import matplotlib.pyplot as plt

    figs = (
        _engine(result.engine, plt),
        _stiffness(result.stiffness, plt),
        _error(result.stiffness, plt),
        _cavitation(result.cavitation, plt),
        _decoupler(result.decoupler, plt),
    )
    return dict(zip(FIGURES, figs, strict=True))
