"""Plot twins of the controlled mounts' results. Each returns the matplotlib Axes it drew on."""

from __future__ import annotations

import numpy as np

from .._plotting import _axes
from .run_up import order_amplitude

__all__ = [
    "closed_loop_stiffness_plot",
    "fxlms_stability_plot",
    "paths_plot",
    "run_up_plot",
    "switchable_plot",
]


def run_up_plot(result, ax=None, *, reference=None, order: float = 2.0):
    """The run-up against engine speed: order force, drive voltage, current, stroke, power.

    Parameters
    ----------
    result : RunUpResult
    ax : array of five Axes, optional
    reference : RunUpResult, optional
        The same run with the actuator off, drawn dashed on the force Axes.
    order : float
        Engine order of the tracked force.

    Returns
    -------
    ndarray of Axes
    """
    axs = _axes(ax, 5)
    r, f = order_amplitude(result, order)
    axs[0].semilogy(r, f, color="C0", label="active (filtered-x LMS)")
    if reference is not None:
        rr, fr = order_amplitude(reference, order)
        axs[0].semilogy(rr, fr, color="k", ls="--", label="actuator off")
    axs[0].set_ylabel(f"order-{order:g} force (N)")
    axs[0].legend(fontsize="small")
    ev = result.events
    rows = ((result.voltage, "voltage (V)", "voltage", 1.0),
            (result.current, "current (A)", "current", 1.0),
            (result.stroke * 1e3, "stroke (mm)", "stroke", 1e3),
            (result.power, "power u i (W)", None, 1.0))  # fmt: skip
    for a, (y, lab, key, scale) in zip(axs[1:], rows, strict=True):
        a.plot(result.rpm, y, color="C1", lw=0.4)
        if key is not None:
            for s in (1, -1):
                a.axhline(s * ev.limits[key] * scale, color="r", ls=":", lw=0.8)
        a.set_ylabel(lab)
    for a in axs:
        a.grid(True, alpha=0.3)
    axs[-1].set_xlabel("engine speed (rpm)")
    return axs


def fxlms_stability_plot(gain, phase, bound, ax=None, *, step_size=None, trials=None):
    """The step-size bound over a grid of secondary-path estimate errors.

    Parameters
    ----------
    gain, phase : ndarray
        Estimate gain errors (ratio) and phase errors (deg) of the grid.
    bound : ndarray (n_gain, n_phase)
        Step-size bounds (0: diverges for every step).
    ax : Axes, optional
    step_size : float, optional
        The step used: the contour where the bound equals it is drawn.
    trials : sequence of (gain, phase, converged), optional
        Simulated runs, drawn as white circles (converged) or red crosses (not converged),
        each with a black edge.

    Returns
    -------
    Axes
    """
    ax = _axes(ax)
    b = np.where(bound > 0, bound, np.nan)
    mesh = ax.pcolormesh(phase, gain, np.log10(b), shading="auto", cmap="viridis")
    ax.figure.colorbar(mesh, ax=ax, label="log10 step-size bound (white: none converges)")
    ax.axvline(90.0, color="r", ls="--", lw=1.0, label="90 deg")
    if step_size is not None:
        ax.contour(phase, gain, np.nan_to_num(bound), levels=[step_size], colors="m",
                   linewidths=1.5)  # fmt: skip
        ax.plot([], [], "m-", lw=1.5, label=f"bound = step used ({step_size:g})")
    marks = {True: ("o", "converged (run)"), False: ("X", "not converged (run)")}
    for ok in (True, False):
        pts = [(p, g) for g, p, o in trials or () if bool(o) == ok]
        if pts:
            m, lab = marks[ok]
            ax.plot(*np.transpose(pts), m, ls="none", mfc="w" if ok else "r", mec="k", ms=8,
                    mew=1.2, label=lab)  # fmt: skip
    ax.set_xlabel("phase error of the estimate (deg)")
    ax.set_ylabel("gain error of the estimate")
    ax.legend(fontsize="small", loc="upper left", framealpha=0.9)
    return ax


def closed_loop_stiffness_plot(results, ax=None, *, labels=None):
    """|K*| of the passive mount, the actuator off and in the loop, against frequency.

    Parameters
    ----------
    results : sequence of ClosedLoopStiffness
        Linear and amplitude results (each amplitude a curve); points past an actuator limit
        (``over_limit``) are marked with red crosses. The passive mount and the actuator off
        are drawn from the first result (at its first amplitude, which their labels name,
        or small-amplitude when it is linear).
    ax : Axes, optional
    labels : sequence of str, optional
        A label per result.

    Returns
    -------
    Axes
    """
    ax = _axes(ax)
    first = results[0]
    at = "" if first.amplitude is None else f", X = {first.amplitude[0] * 1e3:g} mm"
    ax.plot(first.freq, np.abs(first.passive[0]) / 1e3, "k-",
            label=f"passive{at or ', small amplitude'}")  # fmt: skip
    ax.plot(first.freq, np.abs(first.off[0]) / 1e3, "k:", label=f"actuator off{at}")
    for i, res in enumerate(results):
        for j in range(res.closed.shape[0]):
            amp = "linear design" if res.amplitude is None else (
                f"X = {res.amplitude[j] * 1e3:g} mm, H = {res.harmonics}")  # fmt: skip
            lab = labels[i] if labels else f"closed loop, {amp}"
            ax.plot(res.freq, np.abs(res.closed[j]) / 1e3, label=lab)
    marked = False
    for res in results:
        if getattr(res, "over_limit", None):
            hot = np.logical_or.reduce([m for m in res.over_limit.values()])
            for j in range(res.closed.shape[0]):
                if hot[j].any():
                    ax.plot(res.freq[hot[j]], np.abs(res.closed[j][hot[j]]) / 1e3, "rx", ms=5,
                            label=None if marked else "past an actuator limit")  # fmt: skip
                    marked = True
    ax.set_xlabel("frequency (Hz)")
    ax.set_ylabel("|K*| (N/mm)")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small")
    return ax


def paths_plot(paths, freq, ax=None):
    """Bode magnitude and phase of the primary and secondary paths, continuous and sampled.

    Parameters
    ----------
    paths : ControlPaths
    freq : array_like
        Hz.
    ax : array of two Axes, optional

    Returns
    -------
    ndarray of Axes
    """
    axs = _axes(ax, 2)
    f = np.asarray(freq, dtype=float)
    for sampled, ls in ((False, "-"), (True, "--")):
        p, s = paths.at(f, sampled=sampled)
        tag = "ZOH" if sampled else "continuous"
        axs[0].loglog(f, np.abs(p), "C0" + ls, label=f"P (N/N), {tag}")
        axs[0].loglog(f, np.abs(s), "C1" + ls, label=f"S (N/V), {tag}")
        axs[1].semilogx(f, np.degrees(np.unwrap(np.angle(p))), "C0" + ls)
        axs[1].semilogx(f, np.degrees(np.unwrap(np.angle(s))), "C1" + ls)
    axs[0].set_ylabel("magnitude")
    axs[1].set_ylabel("phase (deg)")
    axs[1].set_xlabel("frequency (Hz)")
    axs[0].legend(fontsize="small", ncols=2)
    for a in axs:
        a.grid(True, which="both", alpha=0.3)
    return axs


def switchable_plot(result, ax=None):
    """Transmitted force of a switchable mount against speed, both states and the switched one.

    Parameters
    ----------
    result : SwitchableResponse
    ax : Axes, optional

    Returns
    -------
    Axes
    """
    ax = _axes(ax)
    ax.semilogy(result.rpm, result.drive_force, "k--", lw=0.8, label="valve closed (track)")
    ax.semilogy(result.rpm, result.idle_force, "k:", lw=0.8, label="valve open (bypass)")
    ax.semilogy(result.rpm, result.transmitted_force, "C2", label="switched")
    ax.axvline(result.mount.switch_rpm, color="0.5", lw=0.8)
    ax.set_xlabel("engine speed (rpm)")
    ax.set_ylabel("transmitted force (N)")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small")
    return ax
