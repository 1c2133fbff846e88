"""Plot twins of the compute functions. Each returns the matplotlib Axes it drew on.

The stiffness and engine figures cross out, on request, the points where the chamber
cavitates (``cavitation=True``): below the vapour pressure under the paper's linear chamber
(``cavitation="flag"``), or where the vapour floor acts (``cavitation="model"``).
"""

from __future__ import annotations

import numpy as np

__all__ = ["dynamic_stiffness_plot", "engine_response_plot", "transmissibility_plot"]

# --unit -> metres per unit of a length
_LENGTHS = {"mm": 1e-3, "m": 1.0}
_CROSS = dict(marker="x", ls="none", ms=4.5, mew=1.0, zorder=4)


def _axes(ax, nrows=1):
    if ax is not None:
        return ax
    # matplotlib loads with the first figure: computing a result does not pay for it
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


def _amplitude_label(a: float, unit: str = "mm") -> str:
    return "linear (X -> 0)" if a == 0 else f"X = {a / _LENGTHS[unit]:g} {unit}"


def _length_unit(unit) -> float:
    """Metres per ``unit`` ("mm" or "m"); another unit raises, naming the valid ones."""
    if unit not in _LENGTHS:
        raise ValueError(f"unit must be one of {tuple(_LENGTHS)}, got {unit!r}")
    return _LENGTHS[unit]


def _cavitation_mask(result, cavitation, shape) -> np.ndarray | None:
    """The points to cross out: None for ``cavitation=False``, the result's own
    ``cavitation`` for True, else the boolean array given (of the result's shape)."""
    if cavitation is False or cavitation is None:
        return None
    mask = result.cavitation if cavitation is True else cavitation
    mask = np.asarray(mask)
    if mask.dtype != bool or mask.shape != shape:
        raise ValueError(
            f"cavitation must be True, False or a boolean array of shape {shape}, got "
            f"{cavitation!r}"
        )
    return mask


def _cavitation_label(mount) -> str:
    """The legend entry of the crosses, after the mount's ``cavitation`` field."""
    if getattr(mount, "cavitation", "flag") == "model":
        return "vapour floor acts"
    return "chamber cavitates (p_min < p_vapour)"


def _cross(ax, x, y, mask, color) -> bool:
    """Cross out the points of one curve where ``mask``; whether there were any."""
    if not mask.any():
        return False
    ax.plot(np.asarray(x)[mask], np.asarray(y)[mask], color=color, **_CROSS)
    return True


def _cross_legend(ax, mount, color) -> None:
    """One legend entry for the crosses on ``ax`` (not repeated by later calls)."""
    label = _cavitation_label(mount)
    if label not in ax.get_legend_handles_labels()[1]:
        ax.plot([], [], label=label, color=color, **_CROSS)


def dynamic_stiffness_plot(
    result,
    ax=None,
    *,
    quantity="both",
    label=None,
    legend=True,
    cavitation=False,
    unit="mm",
    colors=None,
    **line_kw,
):
    """Plot |K*| and the loss angle (deg) against frequency, one line per amplitude.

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
    cavitation : bool or ndarray of bool (n_amplitude, n_freq)
        Cross out (in the colour of each line) the points where the chamber cavitates: True
        for the result's own ``cavitation`` (below the vapour pressure, or where the vapour
        floor acts under ``cavitation="model"``), or the points of a boolean array (e.g. the
        union of two results' flags). One legend entry names the crosses.
    unit : {"mm", "m"}
        Unit of lengths: |K*| in N/mm or N/m, amplitudes in mm or m.
    colors : sequence, optional
        One colour per amplitude (e.g. ``["C0", "C1"]``, so that two results drawn on the
        same Axes match by amplitude); by default ``color`` or the Axes' colour cycle.
    **line_kw
        Passed to ``Axes.plot``.

    Returns
    -------
    Axes or ndarray of Axes

    Examples
    --------
    >>> import mountctl
    >>> res = mountctl.dynamic_stiffness(mountctl.presets.yim2002_mount(), [5.0, 10.0], 2e-3)
    >>> axs = dynamic_stiffness_plot(res, cavitation=True)
    >>> [ax.get_ylabel() for ax in axs]
    ['|K*| (N/mm)', 'loss angle (deg)']
    """
    axes, wanted = _quantity_axes(
        ax, quantity, ("magnitude", "loss_angle"), ("magnitude", "loss_angle", "loss_factor")
    )
    if not hasattr(result, "stiffness"):
        raise ValueError(f"dynamic_stiffness_plot needs a DynamicStiffnessResult, got {result!r}")
    scale = _length_unit(unit)
    mask = _cavitation_mask(result, cavitation, result.stiffness.shape)
    pairs = {
        "magnitude": (result.magnitude * scale, f"|K*| (N/{unit})"),
        "loss_angle": (result.loss_angle, "loss angle (deg)"),
        "loss_factor": (result.loss_factor, "loss factor Im K*/Re K*"),
    }
    if colors is not None and len(colors) < result.amplitude.size:
        raise ValueError(
            f"colors has {len(colors)} entries, the result {result.amplitude.size} amplitudes"
        )
    axs = np.atleast_1d(axes)
    crossed = False
    for a_ax, q in zip(axs, wanted, strict=True):
        data, ylabel = pairs[q]
        for i, amp in enumerate(result.amplitude):
            lab = _amplitude_label(amp, unit)
            if label:
                lab = f"{label}, {lab}"
            kw = line_kw if colors is None else line_kw | {"color": colors[i]}
            (line,) = a_ax.plot(result.freq, data[i], label=lab, **kw)
            if mask is not None:  # in the colour of the amplitude's line
                crossed |= _cross(a_ax, result.freq, data[i], mask[i], line.get_color())
        a_ax.set_ylabel(ylabel)
        a_ax.grid(True, alpha=0.3)
    if crossed:
        _cross_legend(axs[0], result.mount, "k")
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


def engine_response_plot(
    result, ax=None, *, quantity="both", label=None, legend=True, cavitation=False, unit="mm",
    **line_kw,
):  # fmt: skip
    """Plot engine displacement and transmitted force (0-pk) against engine speed (rpm).

    Parameters
    ----------
    result : EngineResponseResult
    ax : Axes or array of two Axes, optional
        For ``quantity="both"`` two Axes (displacement, force); otherwise one.
    quantity : {"both", "displacement", "transmitted_force"}
    label : str, optional
        Legend entry of the curve.
    legend : bool
        Draw a legend on the first Axes (when there is a label).
    cavitation : bool, "span" or ndarray of bool (n_rpm,)
        Cross out (in black) the speeds where the chamber cavitates: True for the result's own
        ``cavitation``, or the speeds of a boolean array; ``"span"`` also shades the range of
        cavitating speeds. One legend entry names the crosses.
    unit : {"mm", "m"}
        Unit of the displacement.
    **line_kw
        Passed to ``Axes.plot``.

    Returns
    -------
    Axes or ndarray of Axes

    Examples
    --------
    >>> import mountctl
    >>> m, e = mountctl.presets.yim2002_mount(), mountctl.presets.yim2002_engine()
    >>> res = mountctl.engine_response(m, e, [300.0, 1000.0])
    >>> axs = engine_response_plot(res, cavitation="span")
    >>> axs[1].get_ylabel()
    'transmitted force (N, 0-pk)'
    """
    both = ("displacement", "transmitted_force")
    axes, wanted = _quantity_axes(ax, quantity, both, both)
    if not hasattr(result, "transmitted_force"):
        raise ValueError(f"engine_response_plot needs an EngineResponseResult, got {result!r}")
    scale = _length_unit(unit)
    span = isinstance(cavitation, str) and cavitation == "span"
    if isinstance(cavitation, str) and not span:
        raise ValueError(f"cavitation must be True, False, 'span' or a mask, got {cavitation!r}")
    mask = _cavitation_mask(result, True if span else cavitation, result.rpm.shape)
    pairs = {
        "displacement": (result.displacement / scale, f"engine displacement ({unit}, 0-pk)"),
        "transmitted_force": (result.transmitted_force, "transmitted force (N, 0-pk)"),
    }
    axs = np.atleast_1d(axes)
    crossed = False
    for a_ax, q in zip(axs, wanted, strict=True):
        data, ylabel = pairs[q]
        a_ax.plot(result.rpm, data, label=label, **line_kw)
        if mask is not None:
            crossed |= _cross(a_ax, result.rpm, data, mask, "k")
        if span and mask.any():
            lo, hi = result.rpm[mask].min(), result.rpm[mask].max()
            a_ax.axvspan(lo, hi, color="C3", alpha=0.08, lw=0)
        a_ax.set_ylabel(ylabel)
        a_ax.grid(True, alpha=0.3)
    if crossed:
        _cross_legend(axs[0], result.mount, "k")
    if legend and (label or crossed):
        axs[0].legend(fontsize="small")
    axs[-1].set_xlabel("engine speed (rpm)")
    return axes
