"""Plot twin of the engine on its mount. It returns the matplotlib Axes it drew on."""

from __future__ import annotations

import numpy as np

from .._plotting import _length_unit, _marks_legend, _point_marks, _point_masks, _quantity_axes

__all__ = ["engine_response_plot"]


def engine_response_plot(
    result, ax=None, *, quantity="both", label=None, legend=True, cavitation=False, unit="mm",
    stability=True, validity=False, **line_kw,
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
    stability : bool or ndarray of bool (n_rpm,)
        Ring (open circles) the speeds whose periodic orbit is unstable: True for the
        result's own ``stable``, or a boolean array; False draws none.
    validity : bool or sequence of str
        Mark (open markers, one legend entry per kind) the speeds where the result passes a
        limit of its model (``result.validity``): True for every kind but cavitation, or the
        kinds named (as :func:`~mountctl.mount.plots.dynamic_stiffness_plot`).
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
    mask, rings, marks = _point_masks(result, True if span else cavitation, stability, validity,
                                      result.rpm.shape)  # fmt: skip
    pairs = {
        "displacement": (result.displacement / scale, f"engine displacement ({unit}, 0-pk)"),
        "transmitted_force": (result.transmitted_force, "transmitted force (N, 0-pk)"),
    }
    axs = np.atleast_1d(axes)
    crossed = ringed = False
    for a_ax, q in zip(axs, wanted, strict=True):
        data, ylabel = pairs[q]
        (line,) = a_ax.plot(result.rpm, data, label=label, **line_kw)
        crossed_q, ringed_q = _point_marks(a_ax, result.rpm, data, line.get_color(), mask, rings,
                                           marks, cross_color="k")  # fmt: skip
        crossed, ringed = crossed or crossed_q, ringed or ringed_q
        if span and mask.any():
            lo, hi = result.rpm[mask].min(), result.rpm[mask].max()
            a_ax.axvspan(lo, hi, color="C3", alpha=0.08, lw=0)
        a_ax.set_ylabel(ylabel)
        a_ax.grid(True, alpha=0.3)
    _marks_legend(axs[0], result.mount, crossed, ringed, marks)
    if legend and (label or crossed or ringed or marks):
        axs[0].legend(fontsize="small")
    axs[-1].set_xlabel("engine speed (rpm)")
    return axes
