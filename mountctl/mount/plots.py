"""Plot twins of the compute functions. Each returns the matplotlib Axes it drew on."""

from __future__ import annotations

import numpy as np

__all__ = ["dynamic_stiffness_plot", "engine_response_plot", "transmissibility_plot"]


def _axes(ax, nrows=1):
    if ax is not None:
        return ax
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(nrows, 1, sharex=True, figsize=(6.4, 2.6 + 2.2 * nrows))
    fig.set_layout_engine("constrained")
    return axes


def _quantity_axes(ax, quantity, both, singles):
    """Validate ``quantity`` ("both" or one of ``singles``); return (axes, quantities drawn)."""
    valid = ("both", *singles)
    if quantity not in valid:
        raise ValueError(f"quantity must be one of {valid}, got {quantity!r}")
    wanted = list(both) if quantity == "both" else [quantity]
    axes = _axes(ax, len(wanted))
    got = np.atleast_1d(axes).size
    if got != len(wanted):
        raise ValueError(
            f"quantity={quantity!r} draws on {len(wanted)} Axes, got {got}; with a single "
            "Axes pass one quantity"
        )
    return axes, wanted


def _amplitude_label(a: float) -> str:
    return "linear (X -> 0)" if a == 0 else f"X = {a * 1e3:g} mm"


def dynamic_stiffness_plot(
    result, ax=None, *, quantity="both", label=None, legend=True, **line_kw
):
    """Plot |K*| (N/mm) and the loss angle (deg) against frequency, one line per amplitude.

    Parameters
    ----------
    result : DynamicStiffnessResult
    ax : Axes or array of two Axes, optional
        For ``quantity="both"`` two Axes (magnitude, loss angle); otherwise one.
    quantity : {"both", "magnitude", "loss_angle", "loss_factor"}
    label : str, optional
        Prefix of the legend entries.
    legend : bool
        Draw a legend on the first Axes.

    Returns
    -------
    Axes or ndarray of Axes
    """
    axes, wanted = _quantity_axes(
        ax, quantity, ("magnitude", "loss_angle"), ("magnitude", "loss_angle", "loss_factor")
    )
    if not hasattr(result, "stiffness"):
        raise ValueError(f"dynamic_stiffness_plot needs a DynamicStiffnessResult, got {result!r}")
    pairs = {
        "magnitude": (result.magnitude / 1e3, "|K*| (N/mm)"),
        "loss_angle": (result.loss_angle, "loss angle (deg)"),
        "loss_factor": (result.loss_factor, "loss factor Im K*/Re K*"),
    }
    axs = np.atleast_1d(axes)
    for a_ax, q in zip(axs, wanted, strict=True):
        data, ylabel = pairs[q]
        for i, amp in enumerate(result.amplitude):
            lab = _amplitude_label(amp)
            if label:
                lab = f"{label}, {lab}"
            a_ax.plot(result.freq, data[i], label=lab, **line_kw)
        a_ax.set_ylabel(ylabel)
        a_ax.grid(True, alpha=0.3)
    if legend:
        axs[0].legend(fontsize="small")
    axs[-1].set_xlabel("frequency (Hz)")
    return axes


def transmissibility_plot(result, ax=None, *, label=None, **line_kw):
    """Plot |T| (log scale) against frequency; returns the Axes.

    Parameters
    ----------
    result : TransmissibilityResult
        From :func:`~mountctl.mount.linear.transmissibility`.
    ax : matplotlib Axes, optional
        Where to draw (a new figure if None).
    label : str, optional
        Legend label of the curve.
    **line_kw
        Passed to ``Axes.semilogy``.

    Returns
    -------
    matplotlib Axes
    """
    if not (hasattr(result, "freq") and hasattr(result, "magnitude")) or hasattr(
        result, "stiffness"
    ):
        raise ValueError(
            f"transmissibility_plot needs a result with .freq and .magnitude (a "
            f"TransmissibilityResult), got {type(result).__name__}"
        )
    ax = _axes(ax)
    ax.semilogy(result.freq, result.magnitude, label=label, **line_kw)
    ax.axhline(1.0, color="0.6", lw=0.8)
    ax.set_xlabel("frequency (Hz)")
    ax.set_ylabel("transmissibility |T|")
    ax.grid(True, which="both", alpha=0.3)
    if label:
        ax.legend(fontsize="small")
    return ax


def engine_response_plot(result, ax=None, *, quantity="both", label=None, **line_kw):
    """Plot engine displacement (mm) and transmitted force (N) against engine speed (rpm).

    Parameters
    ----------
    result : EngineResponseResult
    ax : Axes or array of two Axes, optional
    quantity : {"both", "displacement", "transmitted_force"}
    label : str, optional

    Returns
    -------
    Axes or ndarray of Axes
    """
    both = ("displacement", "transmitted_force")
    axes, wanted = _quantity_axes(ax, quantity, both, both)
    if not hasattr(result, "transmitted_force"):
        raise ValueError(f"engine_response_plot needs an EngineResponseResult, got {result!r}")
    pairs = {
        "displacement": (result.displacement * 1e3, "engine displacement amplitude (mm)"),
        "transmitted_force": (result.transmitted_force, "transmitted force amplitude (N)"),
    }
    axs = np.atleast_1d(axes)
    for a_ax, q in zip(axs, wanted, strict=True):
        data, ylabel = pairs[q]
        a_ax.plot(result.rpm, data, label=label, **line_kw)
        a_ax.set_ylabel(ylabel)
        a_ax.grid(True, alpha=0.3)
    if label:
        axs[0].legend(fontsize="small")
    axs[-1].set_xlabel("engine speed (rpm)")
    return axes
