"""The figure scaffolding the studies share: new figures, one legend below, speed axes.

Each study draws its curves with the library's ``*_plot`` functions; what is left (a figure
with constrained layout, one legend under the Axes, logarithmic axes ticked at round speeds,
the light grid) is written here once. matplotlib loads with the first figure, not with the
studies.
"""

from __future__ import annotations

import numpy as np

from ..engine.plots import engine_response_plot

__all__ = [
    "engine_figure",
    "grid",
    "legend_below",
    "log_axes",
    "speed_ticks",
    "subplots",
    "window_plot",
]


def subplots(nrows: int = 1, ncols: int = 1, **kw):
    """A new figure with constrained layout and its Axes.

    Parameters
    ----------
    nrows, ncols : int
        Rows and columns of Axes.
    **kw
        Passed to ``matplotlib.pyplot.subplots`` (``figsize`` in inches, ``sharex``, ...).

    Returns
    -------
    fig : matplotlib.figure.Figure
    axs : Axes or ndarray of Axes
    """
    import matplotlib.pyplot as plt

    return plt.subplots(nrows, ncols, layout="constrained", **kw)


def legend_below(fig, ax=None, *, ncols: int = 3) -> None:
    """One legend for the whole figure, below its Axes, in small type.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure.
    ax : Axes, optional
        Whose entries the legend shows (default: those of every Axes of the figure); a label
        shown twice (the marks of several curves) is shown once.
    ncols : int
        Columns of the legend.
    """
    axes = fig.axes if ax is None else [ax]
    entries = {}  # one entry per label: each curve adds the entries of its marks
    for a in axes:
        for handle, label in zip(*a.get_legend_handles_labels(), strict=True):
            entries.setdefault(label, handle)
    fig.legend(
        list(entries.values()), list(entries), loc="outside lower center", ncols=ncols,
        fontsize="small",
    )  # fmt: skip


def log_axes(axs) -> None:
    """Logarithmic x and y axes.

    Parameters
    ----------
    axs : Axes or array of Axes
    """
    for ax in np.ravel(axs):
        ax.set_xscale("log")
        ax.set_yscale("log")


def grid(axs, which: str = "major") -> None:
    """The light grid of the studies' figures.

    Parameters
    ----------
    axs : Axes or array of Axes
    which : {"major", "minor", "both"}
        The ticks the grid lines follow.
    """
    for ax in np.ravel(axs):
        ax.grid(True, which=which, alpha=0.3)


def speed_ticks(ax, ticks) -> None:
    """Ticks at round engine speeds (rev/min) on a logarithmic axis, no minor ticks.

    Parameters
    ----------
    ax : Axes
    ticks : sequence of int
        The speeds, rev/min.
    """
    ax.set_xticks(ticks, [str(t) for t in ticks])
    ax.minorticks_off()


def engine_figure(curves, *, figsize=(6.8, 7.0), mark_300: bool = True):
    """Figs. 5-6 of several runs: engine displacement over transmitted force, log-log.

    Parameters
    ----------
    curves : iterable of (EngineResponseResult, str, dict)
        Each run, its legend label and the keywords of
        :func:`~mountctl.engine.plots.engine_response_plot` (line style, ``cavitation``).
    figsize : (float, float)
        Figure size, inches.
    mark_300 : bool
        A dashed vertical line at 300 rpm, the paper's comparison point.

    Returns
    -------
    fig : matplotlib.figure.Figure
    axs : ndarray of two Axes
        Displacement and transmitted force; no legend yet (see :func:`legend_below`).
    """
    fig, axs = subplots(2, 1, sharex=True, figsize=figsize)
    for res, label, style in curves:
        engine_response_plot(res, axs, label=label, legend=False, **style)
    log_axes(axs)
    if mark_300:
        for ax in axs:
            ax.axvline(300.0, color="0.5", lw=0.8, ls="--")
    return fig, axs


def window_plot(ax, response, output: str, start: float, length: float, *, scale=1.0, **line_kw):
    """One output of a time response over a window of its run, as a line.

    Parameters
    ----------
    ax : Axes
        Where to draw.
    response : VehicleResponseData
        The run (time in s).
    output : str
        The output's name.
    start, length : float
        Start and length of the window, s.
    scale : float
        Factor on the output (e.g. 1e3 for mrad), dimensionless.
    **line_kw
        Passed to ``Axes.plot`` (``label``, style).
    """
    sel = (response.time >= start) & (response.time <= start + length)
    ax.plot(response.time[sel], scale * response.outputs[output][sel], **line_kw)
