"""Plot twin of tuning: the design before against after. It returns the matplotlib Axes."""

from __future__ import annotations

import numpy as np

from .._plotting import _label, _two_axes
from ..identify.plots import _finish_stiffness_axes, _stiffness_curve

__all__ = ["tune_plot"]


def tune_plot(result, ax=None, *, freq=None, points: int = 200):
    """Before and after tuning: |K*| (N/mm) and loss angle (deg) of the initial and tuned mount
    at each amplitude the targets name, the target frequencies marked.

    The band where the tuned design cavitates is shaded (``result.cavitation``); when a
    target is missed, the title says so and gives the best value achievable within the
    bounds and the active bounds (``result.best``, ``result.active_bounds``).

    Parameters
    ----------
    result : TuneResult
        From :func:`~mountctl.design.tune.tune_mount`.
    ax : array of two Axes, optional
        Magnitude and loss-angle Axes; new ones by default.
    freq : tuple of float, optional
        Frequency band, Hz; by default 1-40 Hz.
    points : int
        Frequencies on each curve.

    Returns
    -------
    ndarray of Axes
    """
    if not hasattr(result, "design") or not hasattr(result, "checks"):
        raise ValueError(f"tune_plot needs a TuneResult, got {result!r}")
    axes = _two_axes(ax)
    lo, hi = freq or (1.0, 40.0)
    f = np.linspace(lo, hi, points)
    amps = sorted({float(getattr(t, "amplitude", 0.0) or 0.0) for t in result.targets})
    for i, amp in enumerate(amps or [0.0]):
        color = f"C{i % 10}"
        for mount, style, when in ((result.initial, "--", "before"), (result.mount, "-", "after")):
            # the tuned design's band is shaded below
            _stiffness_curve(axes, result, mount, f, amp, style, color, f"{_label(amp)}, {when}")
    for t in result.targets:
        if hasattr(t, "freq"):
            for a in axes:
                a.axvline(t.freq, color="0.5", lw=0.8, ls=":")
    shaded = False
    for amp, fc in getattr(result, "cavitation", {}).items():
        fc = fc[(fc >= lo) & (fc <= hi)]
        if fc.size:
            for a in axes:
                a.axvspan(fc[0], fc[-1], color="tab:red", alpha=0.08, lw=0, zorder=0)
            label = f"tuned design cavitates ({_label(amp)}, {fc[0]:.3g}-{fc[-1]:.3g} Hz)"
            axes[0].plot([], [], color="tab:red", alpha=0.25, lw=6, label=label)
            shaded = True
    if not result.feasible:
        best = "; ".join(c.summary for c in result.best)
        bounds = ", ".join(b.split(" at its ")[0] + " " + b.split(" at its ")[1].split()[0]
                           for b in result.active_bounds) or "none"  # fmt: skip
        axes[0].set_title(
            f"target not met: best achievable {best}\nbounds active: {bounds}",
            fontsize="small",
            color="tab:red",
        )
    elif shaded:
        axes[0].set_title("all targets met", fontsize="small")
    return _finish_stiffness_axes(axes, loc="best")
