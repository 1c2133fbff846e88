"""Plot twin of tuning: the design before against after. It returns the matplotlib Axes."""

from __future__ import annotations

import numpy as np

from .._plotting import _label, _two_axes
from ..identify.model import predict

__all__ = ["tune_plot"]


def tune_plot(result, ax=None, *, freq=None, points: int = 200):
    """Before and after tuning: |K*| (N/mm) and loss angle (deg) of the initial and tuned mount
    at each amplitude the targets name, the target frequencies marked.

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
            lm, ang = predict(mount, f, np.full_like(f, amp), result.harmonics, result.options)
            axes[0].plot(f, np.exp(lm) / 1e3, style, color=color, label=f"{_label(amp)}, {when}")
            axes[1].plot(f, np.degrees(ang), style, color=color)
    for t in result.targets:
        if hasattr(t, "freq"):
            for a in axes:
                a.axvline(t.freq, color="0.5", lw=0.8, ls=":")
    axes[0].set_ylabel("|K*| (N/mm)")
    axes[1].set_ylabel("loss angle (deg)")
    axes[1].set_xlabel("frequency (Hz)")
    axes[0].legend(fontsize="small")
    for a in axes:
        a.grid(True, alpha=0.3)
    return axes
