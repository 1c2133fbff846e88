"""Plot twins of the compute functions. Each returns the matplotlib Axes it drew on.

The stiffness and engine figures cross out, on request, the points where the chamber
cavitates (``cavitation=True``): below the vapour pressure under the paper's linear chamber
(``cavitation="flag"``), or where the vapour floor acts (``cavitation="model"``).
"""

from __future__ import annotations

import control as ct
import numpy as np

from .._plotting import (
    _VALIDITY_MARKS,
    _amplitude_label,
    _axes,
    _length_unit,
    _marks_legend,
    _point_marks,
    _point_masks,
    _quantity_axes,
)
from .._validate import frequency_grid

__all__ = [
    "VALIDITY_MARKS",
    "dynamic_stiffness_plot",
    "stiffness_bode_plot",
    "transmissibility_plot",
]

VALIDITY_MARKS = _VALIDITY_MARKS
"""Marker and legend entry of each kind of a result's ``.validity`` but cavitation (crossed
out instead): open markers in the colour of the amplitude's line, which they do not hide."""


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
    stability=True,
    validity=False,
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
    stability : bool or ndarray of bool (n_amplitude, n_freq)
        Ring (open circles in the colour of each line) the points whose periodic orbit is
        unstable: True for the result's own ``stable`` (its Floquet multipliers), or the
        points of a boolean array; False draws none. One legend entry names the rings.
    validity : bool or sequence of str
        Mark (open markers in the colour of each line, :data:`VALIDITY_MARKS`) the points
        where the result passes a limit of its model (``result.validity``): True for every
        kind but cavitation (see ``cavitation``), or the kinds named. One legend entry per
        kind that has points.
    **line_kw
        Passed to ``Axes.plot``.

    Returns
    -------
    Axes or ndarray of Axes

    Examples
    --------
    >>> import mountctl
    >>> res = mountctl.dynamic_stiffness(mountctl.presets.yim2002_mount(), [5.0, 10.0], 2e-3)
    >>> axs = dynamic_stiffness_plot(res, cavitation=True, validity=True)
    >>> [ax.get_ylabel() for ax in axs]
    ['|K*| (N/mm)', 'loss angle (deg)']
    """
    axes, wanted = _quantity_axes(
        ax, quantity, ("magnitude", "loss_angle"), ("magnitude", "loss_angle", "loss_factor")
    )
    if not hasattr(result, "stiffness"):
        raise ValueError(f"dynamic_stiffness_plot needs a DynamicStiffnessResult, got {result!r}")
    scale = _length_unit(unit)
    mask, rings, marks = _point_masks(result, cavitation, stability, validity,
                                      result.stiffness.shape)  # fmt: skip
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
    crossed = ringed = False
    for a_ax, q in zip(axs, wanted, strict=True):
        data, ylabel = pairs[q]
        for i, amp in enumerate(result.amplitude):
            lab = _amplitude_label(amp, unit)
            if label:
                lab = f"{label}, {lab}"
            kw = line_kw if colors is None else line_kw | {"color": colors[i]}
            (line,) = a_ax.plot(result.freq, data[i], label=lab, **kw)
            crossed_i, ringed_i = _point_marks(  # in the colour of the amplitude's line
                a_ax, result.freq, data[i], line.get_color(),
                None if mask is None else mask[i], None if rings is None else rings[i],
                {kind: m[i] for kind, m in marks.items()},
            )  # fmt: skip
            crossed, ringed = crossed or crossed_i, ringed or ringed_i
        a_ax.set_ylabel(ylabel)
        a_ax.grid(True, alpha=0.3)
    _marks_legend(axs[0], result.mount, crossed, ringed, marks)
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


def stiffness_bode_plot(sys, freq, ax=None, *, label=None, **line_kw):
    """Bode plot of a dynamic stiffness K*(s): |K*| in N/mm and its phase, the loss angle.

    ``ct.bode_plot`` unwraps the phase from its first point, so a mount's K*(s), whose phase is
    the loss angle (0 to 90 deg for a passive mount well away from a notch), shows as
    -356..-285 deg there. Here the phase is the angle of K*(i omega) in (-180, 180] deg: the
    loss angle of :func:`~mountctl.mount.stiffness.dynamic_stiffness` for the same model.

    Parameters
    ----------
    sys : control.StateSpace or control.TransferFunction
        A SISO dynamic stiffness F / X in N/m, e.g. :func:`~mountctl.mount.transfer.stiffness_tf`.
    freq : array_like
        Frequencies, Hz (> 0).
    ax : array of two Axes, optional
        Magnitude and phase axes.
    label : str, optional
        Legend entry.
    **line_kw
        Passed to ``Axes.plot``.

    Returns
    -------
    ndarray of Axes

    Examples
    --------
    >>> import numpy as np
    >>> import mountctl
    >>> k = mountctl.stiffness_tf(mountctl.presets.yim2002_mount())
    >>> axs = stiffness_bode_plot(k, np.logspace(0, 2, 50))
    >>> axs[1].get_ylabel()
    'loss angle (deg)'
    """
    f = frequency_grid(freq)
    if np.any(f <= 0):
        i = int(np.flatnonzero(f <= 0)[0])
        raise ValueError(f"freq[{i}] = {float(f[i]):g} Hz: a Bode plot needs frequencies > 0")
    if sys.ninputs != 1 or sys.noutputs != 1:
        raise ValueError(
            f"stiffness_bode_plot needs a SISO K*(s), got {sys.noutputs}x{sys.ninputs}"
        )
    k = np.ravel(ct.frequency_response(sys, 2 * np.pi * f).complex)
    axes = _axes(ax, 2)
    axs = np.atleast_1d(axes)
    axs[0].semilogx(f, np.abs(k) / 1e3, label=label, **line_kw)
    axs[0].set_ylabel("|K*| (N/mm)")
    axs[1].semilogx(f, np.degrees(np.angle(k)), label=label, **line_kw)
    axs[1].set_ylabel("loss angle (deg)")
    axs[1].set_xlabel("frequency (Hz)")
    for a in axs:
        a.grid(True, which="both", alpha=0.3)
    if label:
        axs[0].legend(fontsize="small")
    return axes
