"""Plot twins of identification and tuning. Each returns the matplotlib Axes it drew on."""

from __future__ import annotations

import numpy as np

from .model import predict

__all__ = ["fit_plot", "tune_plot"]


def _two_axes(ax):
    if ax is not None:
        axes = np.atleast_1d(ax)
        if axes.size != 2:
            raise ValueError(f"give two Axes (magnitude, loss angle), got {axes.size}")
        return axes
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, 1, sharex=True, figsize=(6.4, 6.0))
    fig.set_layout_engine("constrained")
    return axes


def _label(a: float) -> str:
    return "linear (X -> 0)" if a == 0 else f"X = {a * 1e3:g} mm"


def fit_plot(result, ax=None, *, points: int = 120):
    """Measured points against the fitted curves, |K*| (N/mm) and loss angle (deg), per amplitude.

    The points where the fitted mount cavitates are crossed out.

    Parameters
    ----------
    result : FitResult
        From :func:`~mountctl.identify.fit.fit_mount`.
    ax : array of two Axes, optional
        Magnitude and loss-angle Axes; new ones by default.
    points : int
        Frequencies on each fitted curve.

    Returns
    -------
    ndarray of Axes
    """
    if not hasattr(result, "free") or not hasattr(result, "data"):
        raise ValueError(f"fit_plot needs a FitResult, got {result!r}")
    axes = _two_axes(ax)
    data = result.data
    cavitation = result.cavitation
    for i, amp in enumerate(data.amplitudes):
        color = f"C{i % 10}"
        sel = data.amplitude == amp
        f = np.linspace(data.freq[sel].min(), data.freq[sel].max(), points)
        lm, ang = predict(result.mount, f, np.full_like(f, amp), result.harmonics, result.options)
        axes[0].plot(data.freq[sel], data.magnitude[sel] / 1e3, "o", color=color, ms=4)
        axes[0].plot(f, np.exp(lm) / 1e3, "-", color=color, label=_label(amp))
        axes[1].plot(data.freq[sel], data.loss_angle[sel], "o", color=color, ms=4)
        axes[1].plot(f, np.degrees(ang), "-", color=color)
        cav = cavitation[sel]
        if cav.any():
            for a, y in zip(axes, (data.magnitude[sel] / 1e3, data.loss_angle[sel]), strict=True):
                a.plot(data.freq[sel][cav], y[cav], "x", color="k", ms=7)
    if cavitation.any():
        axes[0].plot([], [], "x", color="k", label="fitted mount cavitates")
    axes[0].set_ylabel("|K*| (N/mm)")
    axes[1].set_ylabel("loss angle (deg)")
    axes[1].set_xlabel("frequency (Hz)")
    axes[0].legend(fontsize="small", title="fitted (lines), measured (dots)")
    for a in axes:
        a.grid(True, alpha=0.3)
    return axes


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
