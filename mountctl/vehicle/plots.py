"""Plot twins of the vehicle computations. Each returns the matplotlib Axes it drew on.

Transmissibility-type plots of a :class:`~mountctl.vehicle.frequency.FrequencyResponseResult`
go through the package's :func:`mountctl.mount.plots.transmissibility_plot` (it has ``freq``
and ``magnitude``).
"""

from __future__ import annotations

import numpy as np

from .._plotting import _axes
from ..mount.plots import transmissibility_plot
from .comfort import weighting_magnitude

__all__ = [
    "run_up_plot",
    "spectrum_plot",
    "time_response_plot",
    "transfer_plot",
    "transmissibility_plot",
    "weighting_plot",
]

_UNITS = {
    "a": "m/s^2",
    "f": "N",
    "z": "m",
    "v": "m/s",
    "suspension": "m",
    "tyre": "m",
    "mount": "m",
}
"""SI unit of an output by the first word of its name (``a_body``: m/s^2,
``suspension_travel_fl``: m); the body's angles (``pitch_body``, ``roll_rate_body``, ...) are
in rad, rad/s and rad/s^2."""

_ANGLES = {"rate": "rad/s", "acc": "rad/s^2"}


def _unit(output: str) -> str | None:
    words = output.split("_")
    if len(words) < 2:
        return None
    if words[0] in ("pitch", "roll"):
        return _ANGLES.get(words[1], "rad")
    return _UNITS.get(words[0])


def transfer_plot(result, ax=None, *, label=None, phase: bool = False, **line_kw):
    """Bode plot of a :class:`~mountctl.vehicle.frequency.FrequencyResponseResult`.

    Parameters
    ----------
    result : FrequencyResponseResult
        The frequency response (Hz, SI units of output per input).
    ax : matplotlib Axes or array of two, optional
        Where to draw (new axes if omitted).
    label : str, optional
        Legend label.
    phase : bool
        Also draw the phase (deg) below the magnitude (``ax`` is then two Axes).
    **line_kw
        Passed to ``Axes.plot``.

    Returns
    -------
    Axes or ndarray of Axes
    """
    axes = _axes(ax, 2 if phase else 1)
    axs = np.atleast_1d(axes)
    axs[0].loglog(result.freq, result.magnitude, label=label, **line_kw)
    axs[0].set_ylabel(f"|{result.output} / {result.input}|")
    axs[0].grid(True, which="both", alpha=0.3)
    if phase:
        axs[1].semilogx(result.freq, result.phase, label=label, **line_kw)
        axs[1].set_ylabel("phase (deg)")
        axs[1].grid(True, which="both", alpha=0.3)
    axs[-1].set_xlabel("frequency (Hz)")
    if label:
        axs[0].legend(fontsize="small")
    return axes


def time_response_plot(response, output: str, ax=None, *, label=None, **line_kw):
    """Plot one output of a :class:`~mountctl.vehicle.results.VehicleResponseData` against time.

    Parameters
    ----------
    response : VehicleResponseData
        The simulation (time in s).
    output : str
        Output name (SI units).
    ax : matplotlib Axes, optional
        Where to draw (new axes if omitted).
    label : str, optional
        Legend label.
    **line_kw
        Passed to ``Axes.plot``.

    Returns
    -------
    Axes
    """
    ax = _axes(ax)
    ax.plot(response.time, response.outputs[output], label=label, **line_kw)
    ax.set_xlabel("time (s)")
    unit = _unit(output)
    ax.set_ylabel(f"{output} ({unit})" if unit else output)
    ax.grid(True, alpha=0.3)
    if label:
        ax.legend(fontsize="small")
    return ax


def spectrum_plot(
    response, output: str, ax=None, *, transient: float = 0.0, label=None, **line_kw
):
    """Welch PSD of one output (semilog-y) of a VehicleResponseData.

    The y axis spans eight decades below the largest value drawn so far (numerical floor
    values of the PSD would otherwise stretch it over twenty).

    Parameters
    ----------
    response : VehicleResponseData
        The simulation.
    output : str
        Output name; the PSD is in its SI unit squared per Hz.
    ax : matplotlib Axes, optional
        Where to draw (new axes if omitted).
    transient : float
        Time skipped at the start, s.
    label : str, optional
        Legend label.
    **line_kw
        Passed to ``Axes.semilogy``.

    Returns
    -------
    Axes
    """
    ax = _axes(ax)
    f, p = response.psd(output, transient=transient)
    ax.semilogy(f[1:], p[1:], label=label, **line_kw)
    top = max(float(np.max(line.get_ydata())) for line in ax.get_lines())
    ax.set_ylim(top * 1e-8, top * 3.0)
    ax.set_xlabel("frequency (Hz)")
    unit = _unit(output)
    squared = "SI unit" if unit is None else f"({unit})" if "/" in unit else unit
    ax.set_ylabel(f"PSD of {output} ({squared}^2/Hz)")
    ax.grid(True, which="both", alpha=0.3)
    if label:
        ax.legend(fontsize="small")
    return ax


def run_up_plot(
    result, output: str, ax=None, *, label=None, scale: float = 1.0, unit=None, **line_kw
):
    """Windowed zero-to-peak amplitude (half the peak-to-peak value) of ``output`` against
    crank speed along a run-up.

    Parameters
    ----------
    result : RunUpResult
        The run-up (speeds in rev/min).
    output : str
        One of the outputs whose amplitudes the run-up measured.
    ax : matplotlib Axes, optional
        Where to draw (new axes if omitted).
    label : str, optional
        Legend label.
    scale : float
        Factor on the amplitude (e.g. 1e3 for mm), dimensionless.
    unit : str, optional
        The unit of the scaled amplitude, for the label (default: the output's SI unit when
        ``scale`` is 1, e.g. ``"m"`` for ``z_engine``; give ``"mm"`` with ``scale=1e3``).
    **line_kw
        Passed to ``Axes.plot``.

    Returns
    -------
    Axes
    """
    ax = _axes(ax)
    ax.plot(result.rpm, scale * result.amplitude[output], label=label, **line_kw)
    ax.set_xlabel("engine speed (rpm)")
    unit = unit or (_unit(output) if scale == 1.0 else None)
    ax.set_ylabel(f"amplitude of {output} ({unit + ', ' if unit else ''}0-pk)")
    ax.grid(True, alpha=0.3)
    if label:
        ax.legend(fontsize="small")
    return ax


def weighting_plot(names=("Wk", "Wd", "Wb"), ax=None, freq=None):
    """Magnitudes of the ISO 2631 weightings (:func:`mountctl.vehicle.comfort.weighting`).

    Parameters
    ----------
    names : sequence of str
        Weightings to draw (``"Wk"``, ``"Wd"``, ``"Wb"``, ...).
    ax : matplotlib Axes, optional
        Where to draw (new axes if omitted).
    freq : array_like, optional
        Frequencies, Hz (default 0.1-316 Hz, logarithmic).

    Returns
    -------
    Axes
    """
    ax = _axes(ax)
    f = np.logspace(-1, 2.5, 300) if freq is None else np.asarray(freq, dtype=float)
    for n in names:
        ax.loglog(f, weighting_magnitude(n, f), label=n)
    ax.set_xlabel("frequency (Hz)")
    ax.set_ylabel("|W|")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize="small")
    return ax
