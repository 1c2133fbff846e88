"""Plot twin of identification: measured against fitted. It returns the matplotlib Axes."""

from __future__ import annotations

import numpy as np

from .._plotting import _label, _two_axes
from ..warnings import limits_expected
from .model import predict

__all__ = ["fit_plot"]

# behind the dots and the curves, translucent: the measured point stays visible in its cross
_CROSS_BEHIND = dict(marker="x", ls="none", ms=8, mew=0.9, alpha=0.5, zorder=1.5)


def fit_plot(result, ax=None, *, points: int = 120):
    """Measured points against the fitted curves, |K*| (N/mm) and loss angle (deg), per amplitude.

    The points where the fitted mount cavitates are crossed out (the curves' own balances
    are not warned about: the crosses say it).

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
        axes[0].plot(data.freq[sel], data.magnitude[sel] / 1e3, "o", color=color, ms=4)
        axes[1].plot(data.freq[sel], data.loss_angle[sel], "o", color=color, ms=4)
        # the cavitating points are crossed out below
        _stiffness_curve(axes, result, result.mount, f, amp, "-", color, _label(amp))
        cav = cavitation[sel]
        if cav.any():
            for a, y in zip(axes, (data.magnitude[sel] / 1e3, data.loss_angle[sel]), strict=True):
                a.plot(data.freq[sel][cav], y[cav], color="k", **_CROSS_BEHIND)
    if cavitation.any():
        axes[0].plot([], [], color="k", label="fitted mount cavitates", **_CROSS_BEHIND)
    return _finish_stiffness_axes(axes, title="fitted (lines), measured (dots)")


def _stiffness_curve(axes, result, mount, f, amp, style, color, label):
    """Draw a mount's predicted |K*| (N/mm) and loss angle (deg) at ``f`` (Hz) and amplitude
    ``amp`` (m), balanced with the result's harmonics and options, its limits not warned."""
    with limits_expected():
        lm, ang = predict(mount, f, np.full_like(f, amp), result.harmonics, result.options)
    axes[0].plot(f, np.exp(lm) / 1e3, style, color=color, label=label)
    axes[1].plot(f, np.degrees(ang), style, color=color)


def _finish_stiffness_axes(axes, **legend_kw):
    """Label a magnitude and loss-angle pair of Axes (N/mm, deg, Hz), add its legend and grid."""
    axes[0].set_ylabel("|K*| (N/mm)")
    axes[1].set_ylabel("loss angle (deg)")
    axes[1].set_xlabel("frequency (Hz)")
    axes[0].legend(fontsize="small", **legend_kw)
    for a in axes:
        a.grid(True, alpha=0.3)
    return axes
